# Ablation on the arena suite's training arenas: sons-arw without crab_legs (docs/ARENA_SUITE.md).
controllers:
  sons_arw:
    crab_legs: false
