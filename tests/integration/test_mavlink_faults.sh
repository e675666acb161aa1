#!/usr/bin/env bash
# test_mavlink_faults.sh BUILD_DIR
# The MAVLink backend's start-up and fault handling against the fake autopilot, which behaves as
# ArduCopter SITL and PX4 SITL did (tests/fake_autopilot/README.md):
#  - the agent asks for its telemetry (nothing streams unasked), waits until the autopilot is
#    ready, and never asks to arm before then (both profiles; ArduPilot's pre-arm bit turns
#    healthy before its position estimate does);
#  - a stream that stops is asked for again;
#  - a refused arm is retried until it is accepted (PX4), or until vehicle.arm_timeout_s, then a
#    one-line error and exit 1;
#  - a pre-arm check that never passes: one clear error within vehicle.ready_timeout_s, exit 1;
#  - a pilot taking over (the autopilot leaves GUIDED) stops the agent commanding (ArduPilot);
#  - with vehicle.on_link_lost: land, a silent autopilot is told to land (ArduPilot);
#  - Ctrl-C in flight lands and disarms the vehicle, and the agent exits 130 (both, one over tcp://).
source "$(dirname "$0")/common.sh"
DOMAIN=192  # fixed: it runs beside the other wall-clock tests (tests/CMakeLists.txt)

source "${here}/fake_flight.sh"

# stop_in_flight NAME: Ctrl-C while flying; the fake must see the vehicle land and disarm, and the
# agent must exit 130 once it has.
stop_in_flight() {
  kill -INT "${agent_pid}"
  expect_exit 130 40 "$1: Ctrl-C in flight"
  "${PYTHON}" - "${OUT}/logs/$1.fake.log" <<'PY' || fail "$1: the vehicle did not land and disarm after Ctrl-C"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
events = [r for r in rows if r["kind"] == "event"]
modes = [e["to"] for e in events if e["event"] == "mode"]
disarmed = [e for e in events if e["event"] == "disarmed"]
last = [r for r in rows if r["kind"] == "state"][-1]
print(f"modes {modes}, disarmed {[d['reason'] for d in disarmed]}, last state armed={last['armed']} alt={last['alt']:.2f}")
sys.exit(0 if "LAND" in modes and disarmed and not last["armed"] and last["alt"] < 0.05 else 1)
PY
}

# Readiness and streams, both profiles. The fake refuses arming for 5 s (px4) / 8 s (ardupilot).
for profile in px4 ardupilot; do
  name="ready_${profile}"
  LINK=$([ "${profile}" = ardupilot ] && echo tcp || echo udp) fly "${name}" "${profile}" --stop-streams-after-s 8
  wait_for_log "${OUT}/logs/${name}.agent.log" "the controller is in command" 60 || fail "${profile}: the agent never took control"
  wait_for_log "${OUT}/logs/${name}.agent.log" "stopped (.* without it): asking again" 20 \
    || fail "${profile}: the agent did not ask again for a stream that stopped"
  sleep 2
  "${PYTHON}" - "${OUT}/logs/${name}.fake.log" "${profile}" <<'PY' || fail "${profile}: readiness or streams wrong (see above)"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
profile = sys.argv[2]
events = [r for r in rows if r["kind"] == "event"]
problems = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok: problems.append(what)
ready = next(e["t"] for e in events if e["event"] == "ready" and e["what"] == "position")
accepted = {e["msgid"] for e in events if e["event"] == "stream" and e["result"] == 0}
check({30, 32, 1, 245} <= accepted, f"the agent asked for ATTITUDE, LOCAL_POSITION_NED, SYS_STATUS, EXTENDED_SYS_STATE (accepted: {sorted(accepted)})")
arm_refusals = [e for e in events if e["event"] == "refused" and e["command"] == 400]
mode_refusals = [e for e in events if e["event"] == "refused" and e["command"] in (176, 11)]
check(not arm_refusals, f"the agent never asked to arm before the autopilot was ready ({len(arm_refusals)} refusals)")
check(not mode_refusals or profile == "px4", f"no GUIDED request before the position estimate ({len(mode_refusals)} refusals)")
armed = next(e["t"] for e in events if e["event"] == "armed")
check(armed >= ready, f"armed at {armed:.1f} s, after ready at {ready:.1f} s")
stopped = next((e["t"] for e in events if e["event"] == "streams_stopped"), None)
check(stopped is not None, "the fake stopped its streams")
if stopped is not None:
    again = {e["msgid"] for e in events if e["event"] == "stream" and e["result"] == 0 and e["t"] > stopped}
    check({30, 32} <= again, f"after that the agent asked again for ATTITUDE and LOCAL_POSITION_NED ({sorted(again)})")
sys.exit(1 if problems else 0)
PY
  stop_in_flight "${name}"
  echo "ok   ${profile}: waited until ready, asked for its streams and again after they stopped, landed on Ctrl-C"
done

fly retried px4 --deny-arm 2
wait_for_log "${OUT}/logs/retried.agent.log" "the controller is in command" 40 || fail "after two refused arm commands the agent never flew"
grep -q "refused COMPONENT_ARM_DISARM (temporarily rejected, result 1), attempt 1" "${OUT}/logs/retried.agent.log" \
  || fail "the first arm refusal was not logged"
[ "$(grep -c '"event":"armed"' "${OUT}/logs/retried.fake.log")" = 1 ] || fail "the vehicle was not armed once"
stop_in_flight retried
echo "ok   a refused arm is retried and the flight goes on"

printf 'vehicle:\n  arm_timeout_s: 4\n' > "${OUT}/arm4.yaml"
AGENT_CONFIG="${OUT}/arm4.yaml" fly refused px4 --deny-arm 1000 --ready-after-s 1
expect_exit 1 40 "an arm that is always refused"
grep -q "the autopilot did not arm within vehicle.arm_timeout_s = 4 s" "${OUT}/logs/refused.agent.log" \
  || fail "the agent did not say why it gave up"
refusals="$(grep -c '"event":"refused","command":400' "${OUT}/logs/refused.fake.log" || true)"
[ "${refusals}" -ge 3 ] || fail "the arm was asked only ${refusals} times in 4 s"
echo "ok   an arm refused for vehicle.arm_timeout_s ends the agent with exit 1 and a clear error (${refusals} attempts)"

printf 'vehicle:\n  ready_timeout_s: 6\n' > "${OUT}/ready6.yaml"
AGENT_CONFIG="${OUT}/ready6.yaml" fly prearm ardupilot --prearm-fail "Battery 1 below minimum arming voltage" --ready-after-s 2
expect_exit 1 30 "a pre-arm check that never passes"
[ "$(grep -c "error" "${OUT}/logs/prearm.agent.log")" -le 2 ] || fail "more than one error for a failed pre-arm check"
grep -q "not ready to arm within vehicle.ready_timeout_s = 6 s: no pre-arm checks to pass" "${OUT}/logs/prearm.agent.log" \
  || fail "the agent did not say that the pre-arm checks failed"
grep -q "PreArm: Battery 1 below minimum arming voltage" "${OUT}/logs/prearm.agent.log" || fail "the autopilot's reason was not logged"
! grep -q '"event":"armed"' "${OUT}/logs/prearm.fake.log" || fail "the vehicle was armed"
echo "ok   a failing pre-arm check: $(grep -o 'not ready to arm.*' "${OUT}/logs/prearm.agent.log" | head -1)"

fly takeover ardupilot --takeover-after-s 3 --ready-after-s 1
wait_for_log "${OUT}/logs/takeover.agent.log" "a pilot took over" 40 || fail "the agent did not notice the pilot taking over"
sleep 1.5
kill -INT "${agent_pid}"
expect_exit 130 10 "after a takeover"
"${PYTHON}" - "${OUT}/logs/takeover.fake.log" <<'PY' || fail "setpoints or commands kept coming after the takeover"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
t_over = next(r["t"] for r in rows if r["kind"] == "event" and r["event"] == "takeover")
# The agent learns of the takeover from the next heartbeat (1 Hz, as PX4's and ArduPilot's), up to
# a second later: the setpoints it sent until then are not late. From that heartbeat on, 0.5 s
# covers the ones in flight.
t_told = next((r["t"] for r in rows if r["kind"] == "event" and r["event"] == "heartbeat_mode" and r["t"] >= t_over), None)
if t_told is None:
    print("no heartbeat of the fake autopilot showed the takeover's mode")
    sys.exit(1)
counts = [r["setpoints"] for r in rows if r["kind"] == "state" and r["t"] > t_told + 0.5]
# The takeover's own mode change is logged just before its takeover event: only later ones count.
modes = [r["to"] for r in rows if r["kind"] == "event" and r["event"] == "mode" and r["t"] > t_over]
last_mode = [r["mode"] for r in rows if r["kind"] == "state"][-1]
print(f"the takeover's heartbeat {t_told - t_over:.2f} s after it; setpoints received from 0.5 s after that heartbeat: "
      f"{counts[-1] - counts[0]} over {len(counts) / 10:.1f} s; "
      f"mode changes after: {modes}; last mode {last_mode}")
sys.exit(0 if counts and counts[-1] == counts[0] and not modes and last_mode == "LOITER" else 1)
PY
echo "ok   after a takeover the agent sends no more setpoints, and does not land a vehicle the pilot has"

printf 'vehicle:\n  on_link_lost: land\n' > "${OUT}/land.yaml"
AGENT_CONFIG="${OUT}/land.yaml" fly land ardupilot --silent-after-s 6 --ready-after-s 1
wait_for_log "${OUT}/logs/land.agent.log" "controller stopped, landing" 40 || fail "the agent did not react to the silent autopilot"
wait_for_log "${OUT}/logs/land.fake.log" '"event":"disarmed"' 20 || fail "the vehicle did not land and disarm"
grep -q '"to":"LAND"' "${OUT}/logs/land.fake.log" || fail "the autopilot was not switched to LAND"
kill -INT "${agent_pid}"
expect_exit 130 10 "after a lost link"
echo "ok   with on_link_lost: land, the silent autopilot is told to land, and lands"
echo "PASS"
