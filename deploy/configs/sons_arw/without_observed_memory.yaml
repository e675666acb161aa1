# Ablation on the arena suite's training arenas: sons-arw without observed_memory (docs/ARENA_SUITE.md).
controllers:
  sons_arw:
    observed_memory: false
