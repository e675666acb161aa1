# A mixed run for deploy/hil.sh: 10 UAVs in a 16 m arena, some of them real vehicles (ArduCopter
# SITL here, Pixhawks in a lab) and the rest simulated. Every other key keeps the defaults of
# deploy/configs/paper.yaml. deploy/hil.sh --sitl K names agents 0..K-1 (--real-ids) as the
# real vehicles, each starting where the simulator would start it.
agents: 10
world:
  arena: {size_m: 16}
  region_m: 8.0
  max_time_s: 360       # wall-clock seconds here: a mixed run is free-running
  start: {width_m: 8, depth_m: 2}   # along the south edge, as the paper's strip is
lockstep:
  join_timeout_s: 240   # ArduCopter SITL is ready to arm about 42 s of its own time after start
  deadline_s: 5.0
hil:
  leave_margin_m: 4.0   # SoNS-RW's line turns outside the arena by design (sons_rw.overshoot_m plus
                        # the formation's width): its simulated nodes go up to 3 m out in this arena
vehicle:
  autopilot: ardupilot
  mavlink: tcp://127.0.0.1:5760
  max_accel_m_s2: 2.0   # as world.uav.max_accel_m_s2: real and simulated UAVs brake alike at an edge
controllers:
  sons: {supervisors: 5, sampling_per_supervisor: 1}   # a 10-node formation
