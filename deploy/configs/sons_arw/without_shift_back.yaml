# Ablation on the arena suite's training arenas: sons-arw without shift_back (docs/ARENA_SUITE.md).
controllers:
  sons_arw:
    shift_back: false
