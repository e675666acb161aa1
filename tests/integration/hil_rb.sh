#!/usr/bin/env bash
# hil_rb.sh BUILD_DIR DOMAIN
# Hardware in the loop: 1 ArduCopter SITL vehicle (agent 0) and 4 simulated UAVs in a 12 m arena,
# RB, 90 s of wall time, started with deploy/hil.sh.
#  - On the autopilot's own telemetry (the test's ground station): the vehicle turns at the
#    virtual boundaries and stays within 1.5 m of the arena; it lands and disarms at the end.
#  - The world counted its cells; the simulated UAVs sensed it as an obstacle and a neighbour,
#    and it sensed them; it never left the run.
#  - The run folder is complete, with its track.
# Skipped (exit 77) without ArduCopter SITL.
TEST_NAME="hil_rb"
source "$(dirname "$0")/hil_common.sh"
config="${OUT}/hil_rb.yaml"
cat > "${config}" <<'YAML'
approach: rb
agents: 5
world:
  arena: {size_m: 12}
  region_m: 6.0
  max_time_s: 90
  start: {width_m: 8, depth_m: 2, inset_m: 0.5}
lockstep: {join_timeout_s: 180}
vehicle: {autopilot: ardupilot, max_accel_m_s2: 2.0}
YAML
run_hil "${config}" 5 0

check_run_folder
m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["steps"] + m["setup_steps"]')" = "900" ] || fail "expected 900 world steps (90 s at 10 Hz): $(json_field "$m" 'm["steps"]')"
[ "$(json_field "$m" 'm["failed_agents"]')" = "[]" ] || fail "agents left the run: $(json_field "$m" 'm["failed_agents"]')"
v='m["hil"]["vehicles"][0]'
for key in cell_visits steps_sensing_obstacles steps_sensing_neighbours steps_sensed_as_obstacle steps_sensed_as_neighbour; do
  [ "$(json_field "$m" "${v}[\"${key}\"] > 0")" = "True" ] || fail "hil.vehicles[0].${key} is $(json_field "$m" "${v}[\"${key}\"]")"
done
echo "measure world: $(json_field "$m" "{k: ${v}[k] for k in ('cell_visits', 'steps_sensing_obstacles', 'steps_sensing_neighbours', 'steps_sensed_as_obstacle', 'steps_sensed_as_neighbour', 'max_telemetry_gap_s', 'max_outside_m')}")"
[ "$(awk -F, 'NR > 1 && $1 == 0 && $9 == 1' "${RUN_DIR}/tracks.csv" | wc -l)" -ge 800 ] || fail "tracks.csv holds too little of vehicle 0"

judged="$("${PYTHON}" "${here}/hil_judge.py" "${RUN_DIR}" "${OUT}/gcs_0.jsonl" 0 12)" || fail "could not judge the flight"
echo "${judged}" | head -n 1
result="$(echo "${judged}" | tail -n 1)"
py() { "${PYTHON}" -c "import json,sys; r=json.loads(sys.argv[1]); sys.exit(0 if ($1) else 1)" "${result}"; }
py 'r["max_outside_m"] <= 1.5' || fail "the SITL vehicle went more than 1.5 m outside the arena"
py 'r["edge_turns"] >= 2' || fail "the SITL vehicle did not turn at the boundaries"
py 'r["disarmed_at_end"]' || fail "the SITL vehicle did not land and disarm at the end"
grep -q "real vehicle 0: agent exit 0" "${OUT}/hil.out" || fail "the SITL agent did not exit 0 after landing"
echo "PASS: 1 SITL + 4 simulated UAVs, RB; covered $(json_field "$m" 'round(100 * m["covered_fraction"], 1)') % in 90 s"
