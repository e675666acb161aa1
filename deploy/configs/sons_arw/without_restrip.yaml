# Ablation on the arena suite's training arenas: sons-arw without restrip (docs/ARENA_SUITE.md).
controllers:
  sons_arw:
    restrip: false
