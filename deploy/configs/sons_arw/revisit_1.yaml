# Ablation on the arena suite: ground swept once worth as much as ground never swept (the old rule).
controllers:
  sons_arw:
    revisit_value: 1
