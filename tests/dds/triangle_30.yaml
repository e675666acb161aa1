# A triangle with a 30-degree corner (30-75-75 degrees, 1600 m^2), 25 UAVs, the line along its base:
# sons_arw_arenas_test's arena with an acute corner.
agents: 25
world:
  arena:
    polygon: [[-20.71, -38.64], [20.71, -38.64], [0, 38.64]]
  max_time_s: 3000
  start: {edge: 0, width_m: 20, depth_m: 5}
  sons_start: {edge: 0, rw_brain: inside}
