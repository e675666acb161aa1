# Sensitivity: sons-arw's turn tip speed (default 2.0).
controllers:
  sons_arw:
    turn_tip_speed_m_s: 1.0
