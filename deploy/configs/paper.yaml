# The paper's setup (Jamshidpey & Liu), every key with its default. Copy and edit for your own
# scenario; a key left out keeps its default. SI units and seconds throughout (SPEC section 7).
approach: rb            # rb | ldr-random | ldr-repulsive | pm | sons-bs | sons-rw | sons-arw (beyond the paper)
agents: 25
seed: 1

control:
  rate_hz: 10           # control steps per second
  paper_step_s: 0.026   # length of one of the paper's ARGoS steps, for converting its numbers

world:
  arena:
    size_m: 40          # square centred on (0, 0)
    polygon: []         # or a convex polygon, counter-clockwise: [[x, y], ...]
  cell_m: 1.0           # sampling cell size
  region_m: 10.0        # LCU region size
  substep_s: 0.01       # integration sub-step inside a control step
  max_time_s: 3000      # stop an incomplete run here
  uav:
    max_speed_m_s: 3.0
    max_accel_m_s2: 2.0
    max_climb_m_s: 1.0
    max_yaw_rate_deg_s: 90
  sampling:             # when a cell visit counts
    altitude_m: 1.5
    altitude_tolerance_m: 0.1
    max_speed_m_s: 1.0
    speed_tolerance: 0.01   # fraction of max_speed_m_s
  camera:
    fov_deg: 90         # full angle; footprint half-width = altitude * tan(fov / 2)
    noise_m: 0          # SD of the edge-distance noise
  obstacles:
    range_m: 2.5
    altitude_band_m: 0.5
  relative_positioning:
    range_m: 10
    noise_m: 0
  radio:
    max_range_m: 10
    loss_probability: 0
    sender_position: auto   # does a received message carry the sender's relative position?
                            # auto = only for ldr-repulsive (the paper grants it to that method)
  pheromone:            # virtual pheromone (PM; simulation only)
    enabled: auto       # auto = only for pm
    deposit_units: 5000 # added to a cell on every counted visit
    evaporation_units_per_paper_step: 1   # linear; per second: this / control.paper_step_s
    probe_distance_m: 1.0   # the sensor reads the cells this far ahead, left and right
    probe_angle_deg: 45     # left = +45 deg, right = -45 deg from the heading
  # Starts are placed relative to the arena, not in absolute coordinates. An edge is named by the
  # way it faces (south: its outward normal points most nearly to -y), longest, or its index
  # (0 = from the polygon's first vertex to its second; the square's are south, east, north, west).
  start:                # decentralised start: uniform over a strip along an edge, at least min_spacing_m apart
    edge: south
    offset: 0.5         # the strip's centre along the edge, as a fraction of it from its first vertex
    width_m: 20         # along the edge (only its part inside the arena is used)
    depth_m: 3          # inward
    inset_m: 0          # between the edge and the strip
    altitude_m: 1.5
    min_spacing_m: 1.5
    heading_min_deg: 0  # from the edge's direction (first vertex to second), ccw: 90 = straight in
    heading_max_deg: 180
  sons_start:           # where SoNS-BS, SoNS-RW and sons-arw start
    kind: formed        # formed = spawned in formation along the edge below (the paper's);
                        # scattered = the decentralised start strip above, to self-organise
    edge: south         # SoNS-BS, sons-arw: the line along this edge, facing in, every node inset_m inside
                        # every edge, at the end of the edge it does not shift towards (the paper's
                        # brain at (10, -19.5)); a line that does not fit is refused
    inset_m: 0.5        # the centre of the edge's cell row
    rw_brain: corner    # SoNS-RW: corner = the brain at the corner where the edge ends (the paper's, half
                        # the line outside and not checked); inside = moved in along the corner's bisector until
                        # every node is inset_m inside
    rw_heading_min_deg: 90  # SoNS-RW's random heading, from the edge's direction
    rw_heading_max_deg: 180

lockstep:
  domain: 0             # DDS domain of the run (one per run)
  join_timeout_s: 60    # agents missing after this are declared failed
  deadline_s: 5.0       # an agent silent this long within one step is declared failed
  liveliness_lease_s: 4 # an agent whose DDS liveliness lapses this long is declared failed
  rejoin_after_s: 20    # an agent that has no world matched both ways after this long joins
                        # again with a new DDS participant (stalled discovery or handshake)
  world_lease_s: 3      # the world's DDS participant lease: agents and monitors exit
                        # this long after the world's process is gone
  resend_s: 0.05        # re-send a step to an agent that has not answered after this
  linger_s: 10          # keep the result available for a late monitor this long
  progress_every_steps: 50
  view_hz: 20           # live view (monitor --http): UAV states per wall-clock second, 0 = off
  view_heatmap_hz: 2    # and coverage heatmaps; neither changes the run
  free_running: false   # true: the world steps on the wall clock (demos, hardware in the loop);
                        # late agents keep their last setpoint, so runs are not reproducible
  transport: dds        # dds: every step over DDS; local: the agents on the world's machine
                        # (and network namespace) step over pipes, 4-7x faster here (README,
                        # Benchmark), the others over DDS. Same results. A secured run ignores it

vehicle:                # the real backend: agent --backend mavlink flies a PX4 or ArduPilot vehicle
  autopilot: px4        # px4 | ardupilot (--autopilot overrides)
  mavlink: udp://:14540 # udp://[HOST]:PORT | udpout://HOST:PORT | serial:///dev/X[:BAUD] (--mavlink overrides)
  takeoff_altitude_m: 1.5
  max_speed_m_s: 1.5    # setpoints are clamped to these
  max_climb_m_s: 0.5
  max_yaw_rate_deg_s: 90
  altitude_gain: 1.0    # 1/s: the altitude is held through vz = gain * error
  min_altitude_m: 0.5   # commanded altitudes are clamped into [min, max]
  max_altitude_m: 10
  heartbeat_timeout_s: 1.5   # autopilot unheard this long: controller stopped, hover or land
  telemetry_max_age_s: 0.5
  stream_before_mode_s: 1.0  # PX4: setpoints streamed this long before asking for OFFBOARD
  command_timeout_s: 1.0     # a refused or unanswered command is resent after this
  max_accel_m_s2: 1.0        # horizontal setpoint changes are ramped at this rate (no overshoot)
  connect_timeout_s: 60      # no autopilot heartbeat this long after start: exit 1
  ready_timeout_s: 120       # from the first heartbeat until armed in OFFBOARD/GUIDED: exit 1
  mode_timeout_s: 30         # each phase's own limit; refused commands are retried until then
  arm_timeout_s: 30
  takeoff_timeout_s: 30      # not at takeoff_altitude_m by then: land, exit 1
  land_command_timeout_s: 5  # landing: NAV_LAND not shown as the land mode by then (or refused): ask for the land mode
  land_mode_timeout_s: 5     # the land mode not shown by then (or refused): descend on our own setpoints
  land_descent_timeout_s: 40 # our own descent still armed by then: exit 1 (docs/SAFETY.md)
  land_timeout_s: 60         # the whole landing, at least the three above: still armed by then, exit 1
  on_link_lost: hover   # hover | land
  on_stop: land         # Ctrl-C or the end of a run in flight: land and disarm | hover (the autopilot's failsafe takes over)
  streams:              # telemetry asked of the autopilot (SET_MESSAGE_INTERVAL), Hz; 0 = not asked
    attitude_hz: 50
    local_position_hz: 30
    distance_sensor_hz: 10
    altitude_hz: 10
    sys_status_hz: 2
    extended_sys_state_hz: 5
    ekf_status_hz: 2    # ArduPilot's EKF_STATUS_REPORT (PX4 refuses it)
  signing_key_file: ""  # MAVLink 2 signing key (64 hex digits or a passphrase); empty = unsigned
  accept_unsigned: false
  perception_max_age_s: 0.5  # perception older than this counts as nothing seen
  devices:              # where each device comes from: dds (perception topics, radio) | none
    boundary_camera: dds
    obstacle_sensor: dds
    relative_positioning: dds
    radio: dds

hil:                    # hardware in the loop: agents flown by real autopilots in the virtual arena
  vehicles: []          # e.g. [{id: 0, x: -2, y: -4, heading_deg: 90}]: the agent ids on real
                        # vehicles and where each stands in the arena (m, deg ccw from +x) when it
                        # arms; {id: 0} alone = where the simulator would start agent 0.
                        # Any vehicle here makes the run free-running (on the wall clock).
  leave_margin_m: 1.5   # a real vehicle this far outside the arena hovers until the end (a real
                        # autopilot brakes later than a simulated UAV: ArduCopter SITL overshoots
                        # a boundary by up to about 1 m at vehicle.max_accel_m_s2 1)
  telemetry_timeout_s: 2.0   # world: a real vehicle whose telemetry stops this long leaves the run
  perception_timeout_s: 1.0  # agent: no virtual perception from the world this long: hover

controllers:
  rb:
    speed_m_s: 1.0      # target sampling velocity
    altitude_m: 1.5
    turn_rate_deg_s: 90
    heading_tolerance_deg: 0.5
    boundary_distance_m: 0.05
    reverse_exclusion_deg: 5
    short_range_m: 1.0
    short_cone_deg: 90
    short_turn_min_deg: 10
    short_turn_max_deg: 30
    medium_range_m: 2.5
    medium_cone_deg: 60
    medium_turn_min_deg: 5
    medium_turn_max_deg: 70
  # The LDR and PM windows are in the paper's steps (converted with control.paper_step_s and
  # rounded up to control steps); each starts when the reaction's rotation is over.
  ldr_random:           # RB + local density reduction with random reactions
    beacon_range_m: 10  # every UAV broadcasts its id this far, every step
    density_threshold: 5   # distinct ids heard in one step = high density: notify neighbours
    notify_range_m: 10
    turn_min_deg: 70    # a notified UAV turns clockwise by a random angle in this range
    turn_max_deg: 90
    inhibit_after_notification_paper_steps: 50
    inhibit_after_obstacle_paper_steps: 350
    inhibit_after_boundary_paper_steps: 350
  ldr_repulsive:        # RB + local density reduction with repulsive reactions
    beacon_range_m: 5
    density_threshold: 3
    notify_range_m: 5
    inhibit_after_rotation_paper_steps: 350   # after turning away from the neighbours' mean
    inhibit_after_obstacle_paper_steps: 350
    inhibit_after_boundary_paper_steps: 0     # the paper names rotations and obstacles only
  pm:                   # RB + pheromone-based mobility
    turn_deg: 45
    inhibit_after_pheromone_paper_steps: 25
    inhibit_after_rb_reaction_paper_steps: 50  # after a boundary or obstacle reaction
  sons:                 # every SoNS node (both SoNS methods)
    brain_id: 0         # this agent gets the highest rank and becomes the brain; -1 = random ranks decide
    supervisors: 5      # the caterpillar's spine S1-S2-brain-S3-S4 (odd, brain in the middle)
    sampling_per_supervisor: 4
    spacing_m: 1.0      # between sampling UAVs, across the direction of travel (2 for 2 m cells)
    supervisor_altitude_m: 4.0
    sampling_altitude_m: 1.5
    speed_m_s: 1.0      # the brain's speed: the target sampling velocity
    sampling_speed_margin: 0.005  # sampling UAVs never fly faster than speed * (1 + margin)
    max_speed_m_s: 3.0
    position_gain: 1.0  # formation keeping: 1/s on the position error relative to the parent
    yaw_gain: 1.0
    max_yaw_rate_deg_s: 90
    parent_timeout_steps: 5   # a parent unheard or unseen this many control steps is dropped
    child_timeout_steps: 5
    start_timeout_s: 60       # the brain sets off then even if the formation is incomplete
    settle_tolerance_m: 0.1   # the brain sets off once every node is this close to its target
    independence_steps: 50    # a brain hearing no higher-ranked SoNS this long may set off alone
  sons_bs:
    exit_margin_m: 0.5  # leave the boundary by this much, then shift by the formation's length
    shift_left: true    # shift towards the brain's left (west, from the paper's start)
  sons_rw:
    overshoot_m: 0.95   # cross the boundary by more than this before turning
    reverse_exclusion_deg: 30
    preparation_speed_m_s: 3.0  # farthest node's speed while rotating with sampling paused
  sons_arw:             # beyond the paper: the adaptive SoNS random walk (docs/REPRODUCTION.md)
    keep_inside: true   # every node reports the edges it sees; legs end and turns keep the whole line inside
    inside_margin_m: 0.2     # ... no node closer than this to an edge (near enough to sweep a corner's cells;
                        # 0.5, the centre of the edge's cell row, left acute corners' cells unswept)
    pivot_turns: true   # turn about either end of the line too (the end at the edge stays put)
    turn_tip_speed_m_s: 1.25 # speed of the node farthest from the pivot; above speed_m_s the turn pauses sampling
                        # (1.25: the fastest whose lagging ends stayed within 1 m of the arena on the
                        # suite's training arenas, seeds 1-4; 2.0 took them 1.8 m out)
    pause_lead_steps: 4 # hold still this long before a paused turn
    sample_near_pivot: true  # in a paused turn, nodes slow enough for the sampling rule keep sampling
    edge_strips: true   # at an edge not swept along yet, the next leg runs along it, one end at the edge
    fresh_heading: true # of the random headings, take the leg that sweeps the most fresh ground per second
    heading_candidates: 12
    reverse_exclusion_deg: 30   # no new heading this close to the way back
    memory_cell_m: 1.0  # the brain's memory of where the line has been (its odometry frame)
    memory_horizon_s: 300   # ground swept this long ago is fresh again...
    revisit_value: 0.2  # ... worth this much of ground never swept (1: as much)
    restrip: true       # in the tail (the memory grows less than 2 % in memory_horizon_s), every edge is
                        # due for its strip again
    observed_memory: true   # the brain remembers where it saw its sampling UAVs, not their places in the formation
    shift_back: true    # a candidate leg: shift along the edge met by the line's length, then sweep back beside
    crab_legs: true     # a leg may fly with the line parallel to an edge met (into a corner along the other edge)
    crab_max_deg: 60    # ... its travel at most this far off the line's normal (the swath narrows by its cosine)
    fresh_targets: false  # in the tail, legs aimed at the corners' tips and the nearest unswept cells (shift, turn,
                        # sweep on); off by default: mixed on the training arenas (docs/ARENA_SUITE.md)
    target_candidates: 6  # ... this many cells aimed at, a quarter of the line apart at least
    corner_margin_m: 0.05 # ... a corner's tip visited this near both its edges
    lookahead_lines: 2  # a leg's fresh ground is counted this many line lengths ahead at most, or as far
                        # as the longest leg flown so far (no length of the arena is a parameter)
    min_leg_m: 2.0      # a heading whose leg would end sooner is not taken
    overshoot_m: 0.95   # keep_inside false: end a leg as SoNS-RW does, the brain this far out
    edge_match_deg: 3   # two sightings this close in angle and line are one edge (a polygon's adjacent
                        # edges may differ by less than 10 degrees)
    edge_match_m: 1.5
    max_accel_m_s2: 2.0 # the formation's braking, to end a leg in time
    max_backoff_lines: 0.75  # a line with no room to turn backs off (out of a corner along its bisector,
                        # else the way it came), this many line lengths at most, in 2 m steps
