#!/usr/bin/env bash
# mavlink_backend.sh BUILD_DIR PROFILE DOMAIN
# An agent running RB on the MAVLink backend against the node-mavlink fake autopilot (PROFILE px4
# or ardupilot), with scripted perception over DDS: it takes control (mode, arming), takes off to
# 1.5 m, flies its setpoints, turns at a scripted boundary detection, and when the autopilot goes
# silent it stops the controller and hovers. The web view of real vehicles (monitor --vehicles)
# shows it flying, armed, in the control mode at 1.5 m with a healthy link, then the lost link.
TEST_NAME="mavlink_backend.$2"
source "$(dirname "$0")/common.sh"
profile="$2"
DOMAIN="$3"
fake_dir="${here}/../fake_autopilot"
[ -d "${fake_dir}/node_modules/node-mavlink" ] || fail "node-mavlink is not installed: run deploy/setup.sh"
port=$((14600 + (RANDOM % 400)))

cat > "${OUT}/script.yaml" <<'YAML'
# 2 s after the controller takes command: the arena edge 2 cm ahead, for 1 s.
- {at_s: 2, until_s: 3, boundary: [[0.02, -1.0, 0.0]]}
YAML

node "${fake_dir}/fake_autopilot.js" --profile "${profile}" --connect "127.0.0.1:${port}" --log "${OUT}/fake.jsonl" \
  --silent-after-s 14 > "${OUT}/fake.out" 2>&1 &
fake_pid=$!
"$(bin_of agent)" --backend mavlink --mavlink "udp://127.0.0.1:${port}" --autopilot "${profile}" --approach rb \
  --agents 1 --id 0 --domain "${DOMAIN}" --step-log "${OUT}/steps.jsonl" --log-file "${OUT}/agent.log" \
  > "${OUT}/agent.out" 2>&1 &
agent_pid=$!
AGENT_PIDS=("${agent_pid}" "${fake_pid}")

"$(bin_of monitor)" --vehicles 1 --domain "${DOMAIN}" --http 0 --http-host 127.0.0.1 --log-file "${OUT}/monitor.log" \
  > "${OUT}/monitor.out" 2>&1 &
AGENT_PIDS+=($!)
wait_for_log "${OUT}/agent.log" "the controller is in command" 40 || fail "the agent never took control"
wait_for_log "${OUT}/monitor.out" "web view: " 10 || fail "the vehicle monitor gave no URL"
url="$(sed -n 's/^web view: //p' "${OUT}/monitor.out")"
# vehicle_field EXPR: evaluates EXPR over the web view's row for vehicle 0 (`v`).
vehicle_field() {
  curl -sf "${url}api/state" | "${PYTHON}" -c "import json,sys; v=json.load(sys.stdin)['vehicles']['vehicles'][0]; print($1)"
}
sleep 1.5
[ "$(vehicle_field 'v["phase"], v["armed"], v["in_control_mode"]')" = "flying True True" ] \
  || fail "the web view does not show the vehicle flying: $(vehicle_field 'v')"
vehicle_field 'abs(v["altitude"] - 1.5) < 0.15 and 0 <= v["heartbeat_age_s"] < 1.5 and v["silent_s"] < 1' | grep -q True \
  || fail "the web view shows a wrong altitude or link: $(vehicle_field 'v')"
echo "ok   the web view shows vehicle 0 flying, armed, in control at $(vehicle_field 'round(v["altitude"], 2)') m, link ok"
"$(bin_of perception_publish)" --domain "${DOMAIN}" --agent 0 --script "${OUT}/script.yaml" \
  --log-file "${OUT}/perception.log" > "${OUT}/perception.out" 2>&1 &
AGENT_PIDS+=($!)
wait_for_log "${OUT}/agent.log" "heartbeat lost" 40 || fail "the agent did not notice the silent autopilot"
sleep 2
[ "$(vehicle_field 'v["phase"]')" = "link lost" ] || fail "the web view does not show the lost link: $(vehicle_field 'v')"
echo "ok   the web view shows the lost link"
kill -INT "${agent_pid}"
status=0
wait "${agent_pid}" || status=$?
[ "${status}" = 130 ] || fail "the agent exited with ${status}, expected 130 (stopped after a fault)"
kill -TERM "${fake_pid}" 2>/dev/null || true
wait "${fake_pid}" 2>/dev/null || true

"${PYTHON}" - "${OUT}" "${profile}" <<'PY' || fail "the flight does not meet the expectations (see above)"
import json, math, sys
out, profile = sys.argv[1], sys.argv[2]
fake = [json.loads(l) for l in open(f"{out}/fake.jsonl")]
states = [r for r in fake if r["kind"] == "state"]
events = [r for r in fake if r["kind"] == "event"]
steps = [json.loads(l) for l in open(f"{out}/steps.jsonl")][1:]
agent_log = open(f"{out}/agent.log").read()
problems = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok: problems.append(what)

control = "OFFBOARD" if profile == "px4" else "GUIDED"
check(any(e["event"] == "mode" and e.get("to") == control for e in events), f"the autopilot was switched to {control}")
check(any(e["event"] == "armed" for e in events), "the vehicle was armed")
flying = [s for s in states if s["armed"] and s["mode"] == control and s["alt"] > 1.3]
check(len(flying) > 20, "it flew in the control mode above 1.3 m")
alts = [s["alt"] for s in flying]
check(alts and abs(sorted(alts)[len(alts) // 2] - 1.5) < 0.1, f"it held 1.5 m (median {sorted(alts)[len(alts)//2] if alts else 'n/a'})")
check(len(steps) > 30, f"the controller ran ({len(steps)} steps)")
first_edge = next((i for i, s in enumerate(steps) if s["bundle"]["edges"]), None)
check(first_edge is not None, "the scripted boundary detection reached the controller")
if first_edge is not None:
    before = steps[:first_edge]
    check(all(abs(s["command"]["yaw_rate"]) < 1e-9 and abs(s["command"]["body_vx"] - 1.0) < 1e-6 for s in before[5:]),
          "before the boundary RB flew straight ahead at 1 m/s")
    check(any(abs(s["command"]["yaw_rate"]) > 0.5 for s in steps[first_edge:first_edge + 30]), "at the boundary RB turned")
    speeds = [math.hypot(s["vx"], s["vy"]) for s in flying]
    check(speeds and 0.95 <= max(speeds) <= 1.001,
          f"the vehicle flew the 1 m/s setpoints, never faster (top speed {max(speeds) if speeds else 'n/a'})")
    # Over windows of at least 1 s of the fake's time (a late control step under load moves a
    # step of the ramp, not its slope): at most 1.5 x the 1 m/s^2 ramp.
    times = [s["t"] for s in flying]
    rates = [(speeds[j] - speeds[i]) / (times[j] - times[i]) for i in range(len(times))
             for j in range(i + 1, len(times)) if 1.0 <= times[j] - times[i] < 1.1]
    check(rates and max(rates) <= 1.5, f"speed changes ramped at about 1 m/s^2 (steepest over 1 s: {max(rates) if rates else 0:.2f} m/s^2)")
    yaws = [s["yaw"] for s in states if s["armed"]]
    check(max(abs(y) for y in yaws) > 0.5, "the vehicle turned (yaw changed by more than 0.5 rad)")
check("heartbeat lost" in agent_log and "controller stopped" in agent_log, "the agent reported the lost autopilot")
silent = [s for s in states if s.get("silent")]
check(len(silent) > 5, "the fake went silent")
late = silent[len(silent) // 2:]
check(late and all(math.hypot(s["vx"], s["vy"]) < 0.05 and abs(s["yaw_rate"]) < 1e-6 for s in late),
      "after the fault the agent sent hover setpoints")
sys.exit(1 if problems else 0)
PY
# The step log replays into the same controller offline with identical commands; a changed
# bundle is caught.
"$(bin_of agent_replay)" --approach rb "${OUT}/steps.jsonl" > "${OUT}/replay.out" || fail "replay differs: $(cat "${OUT}/replay.out")"
"${PYTHON}" - "${OUT}/steps.jsonl" "${OUT}/tampered.jsonl" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
record = json.loads(lines[10])
record["bundle"]["edges"] = [[0.01, -1.0, 0.0]]  # a boundary the controller did not see
lines[10] = json.dumps(record)
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
PY
if "$(bin_of agent_replay)" --approach rb "${OUT}/tampered.jsonl" > "${OUT}/tampered.out"; then
  fail "a tampered step log replayed as identical"
fi
grep -q "differs at step" "${OUT}/tampered.out" || fail "the replay did not say where it differs"
echo "PASS: ${profile} ($(cat "${OUT}/replay.out"))"
