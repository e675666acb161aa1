#!/usr/bin/env bash
# Hardware in the loop without a flight stack: agent 0 on the MAVLink backend flies the node-mavlink
# fake autopilot (PX4 profile) among 2 simulated UAVs in a 12 m arena, RB, free-running.
#  1. It starts inside the arena: it joins, the world senses for it (and the simulated UAVs sense
#     it), its cells count, it never leaves the run, and it lands and exits 0 when the run ends.
#  2. It starts 2 m outside the arena (hil.leave_margin_m 1.5): its agent makes it hover at once,
#     the world records why and goes on with the other two, and it still lands at the end.
source "$(dirname "$0")/common.sh"
DOMAIN=157
fake_dir="${here}/../fake_autopilot"
[ -d "${fake_dir}/node_modules/node-mavlink" ] || fail "node-mavlink is not installed: run deploy/setup.sh"

# mixed_run NAME START_X: the run of one case into ${OUT}/NAME; the real agent's exit code in $real_status.
mixed_run() {
  local name="$1" x="$2"
  RUN_DIR="${OUT}/${name}"
  mkdir -p "${RUN_DIR}/logs"
  cat > "${RUN_DIR}/scenario.yaml" <<YAML
approach: rb
agents: 3
world:
  arena: {size_m: 12}
  region_m: 6.0
  max_time_s: 20
  start: {offset: 0.75, width_m: 4, depth_m: 2, inset_m: 0.5}
lockstep: {join_timeout_s: 60, linger_s: 0}
hil:
  vehicles: [{id: 0, x: ${x}, y: 0, heading_deg: 90}]
YAML
  local port=$((14600 + (RANDOM % 400)))
  node "${fake_dir}/fake_autopilot.js" --profile px4 --connect "127.0.0.1:${port}" --ready-after-s 1 \
    --log "${RUN_DIR}/fake.jsonl" > "${RUN_DIR}/logs/fake.out" 2>&1 &
  local fake_pid=$!
  start_world --config "${RUN_DIR}/scenario.yaml" --out "${RUN_DIR}" --no-plots
  AGENT_PIDS=()
  local id
  for id in 1 2; do
    "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" --config "${RUN_DIR}/scenario.yaml" \
      --log-file "${RUN_DIR}/logs/agent_0${id}.log" > /dev/null 2>&1 &
    AGENT_PIDS+=($!)
  done
  "$(bin_of agent)" --id 0 --domain "${DOMAIN}" --config "${RUN_DIR}/scenario.yaml" --backend mavlink \
    --mavlink "udp://127.0.0.1:${port}" --autopilot px4 --step-log "${RUN_DIR}/steps_0.jsonl" \
    --log-file "${RUN_DIR}/logs/agent_00.log" > /dev/null 2>&1 &
  agent_pid=$!
  AGENT_PIDS+=("${agent_pid}" "${fake_pid}")
  local status=0
  timeout 120 tail --pid="${WORLD_PID}" -f /dev/null || fail "${name}: the world did not finish within 120 s"
  wait "${WORLD_PID}" || status=$?
  ((status == 0)) || fail "${name}: the world exited with ${status}"
  real_status=0
  timeout 60 tail --pid="${agent_pid}" -f /dev/null || fail "${name}: the real agent did not land and exit within 60 s"
  wait "${agent_pid}" || real_status=$?
  kill "${fake_pid}" 2>/dev/null || true
  wait_agents || true
  wait 2>/dev/null || true
}

mixed_run inside 0
m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["failed_agents"]')" = "[]" ] || fail "inside: agents left the run: $(json_field "$m" 'm["failed_agents"]')"
v='m["hil"]["vehicles"][0]'
for key in cell_visits steps_sensing_neighbours steps_sensed_as_neighbour telemetry_samples; do
  [ "$(json_field "$m" "${v}[\"${key}\"] > 0")" = "True" ] || fail "inside: hil.vehicles[0].${key} is $(json_field "$m" "${v}[\"${key}\"]")"
done
[ -s "${RUN_DIR}/tracks.csv" ] || fail "inside: no tracks.csv"
grep -q "landed and disarmed" "${RUN_DIR}/logs/agent_00.log" || fail "inside: the real vehicle did not land at the end"
((real_status == 0)) || fail "inside: the real agent exited with ${real_status}, not 0"
echo "ok   inside: $(json_field "$m" "${v}[\"cell_visits\"]") cell visits, sensed by the others in $(json_field "$m" "${v}[\"steps_sensed_as_neighbour\"]") steps, landed, exit 0"

mixed_run outside -8
m="${RUN_DIR}/metrics.json"
reason="$(json_field "$m" '[f["reason"] for f in m["failed_agents"] if f["id"] == 0]')"
[[ "${reason}" == *"left the arena (by 2.0"* ]] || fail "outside: the run does not record why vehicle 0 left: ${reason}"
[ "$(json_field "$m" 'len(m["failed_agents"])')" = "1" ] || fail "outside: others left too: $(json_field "$m" 'm["failed_agents"]')"
grep -q "outside the virtual arena" "${RUN_DIR}/logs/agent_00.log" || fail "outside: the agent did not say why it hovers"
grep -q "landed and disarmed" "${RUN_DIR}/logs/agent_00.log" || fail "outside: the real vehicle did not land at the end"
((real_status == 0)) || fail "outside: the real agent exited with ${real_status}, not 0"
echo "PASS: a real vehicle (fake PX4) in the loop; one outside the arena hovers and the run records ${reason}"
