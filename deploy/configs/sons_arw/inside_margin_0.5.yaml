# Ablation on the arena suite: the old inside margin, 0.5 m (the centre of the edge's cell row).
controllers:
  sons_arw:
    inside_margin_m: 0.5
