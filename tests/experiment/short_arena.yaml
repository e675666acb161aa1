# A short scenario for the experiment tests: a 16 m arena, 8 UAVs in its southern strip.
agents: 8
world:
  arena:
    size_m: 16
  region_m: 8.0
  start:
    width_m: 12
    depth_m: 2
