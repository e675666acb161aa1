# Sensitivity: sons-arw's turn tip speed (default 1.25).
controllers:
  sons_arw:
    turn_tip_speed_m_s: 3.0
