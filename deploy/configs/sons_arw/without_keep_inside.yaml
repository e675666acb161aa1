# Ablation: sons-arw with one rule off (deploy/sons_arw_ablation.sh).
controllers:
  sons_arw:
    keep_inside: false
