# Ablation on the arena suite's training arenas: sons-arw with the aimed legs of the tail (docs/ARENA_SUITE.md)
controllers:
  sons_arw:
    fresh_targets: true
