#!/usr/bin/env bash
# test_systemd_stop.sh BUILD_DIR
# `systemctl stop` of deploy/systemd/swarmsweep-agent@.service in flight, played by a small
# supervisor that follows systemd's rules with the unit's own KillSignal, TimeoutStopSec and
# Restart (systemd is not PID 1 where the tests run: docs/SAFETY.md). The agent flies the fake
# autopilot's longest landing, NAV_LAND and the land mode both unanswered until their default
# time-outs, then its own descent: it must land, disarm and exit by itself before TimeoutStopSec,
# and its exit must not be restarted.
source "$(dirname "$0")/common.sh"
DOMAIN=195  # fixed: it runs beside the other wall-clock tests (tests/CMakeLists.txt)
source "${here}/fake_flight.sh"
unit="${here}/../../deploy/systemd/swarmsweep-agent@.service"

# service_key KEY: its value in [Service], the last assignment winning as in systemd.
service_key() { sed -n '/^\[Service\]/,/^\[/p' "${unit}" | sed -n "s/^$1=//p" | tail -n 1; }
signal="$(service_key KillSignal)" stop_s="$(service_key TimeoutStopSec)" restart="$(service_key Restart)"
[[ "${stop_s}" =~ ^[0-9]+s?$ ]] || fail "TimeoutStopSec '${stop_s}' is not whole seconds"
stop_s="${stop_s%s}"
[[ "${signal}" =~ ^SIG(INT|TERM)$ ]] || fail "KillSignal '${signal}' is not one the agent lands on"

fly longest px4 --ready-after-s 1 --refuse-land unanswered --refuse-land-mode unanswered
wait_for_log "${OUT}/logs/longest.agent.log" "the controller is in command" 40 || fail "the agent never took control"
sleep 2
start_ns=$(date +%s%N)
kill "-${signal#SIG}" "${agent_pid}"
if ! timeout "${stop_s}" tail --pid="${agent_pid}" -f /dev/null; then
  kill -KILL "${agent_pid}"
  fail "the agent still ran ${stop_s} s (TimeoutStopSec) after ${signal}: systemd would SIGKILL it mid-landing"
fi
took_s=$(((($(date +%s%N) - start_ns) / 1000000 + 500) / 1000))
status=0
wait "${agent_pid}" || status=$?
[ "${status}" = 130 ] || fail "the agent exited with ${status} after ${signal} in flight, expected 130"
grep -q "landing (own descent)" "${OUT}/logs/longest.agent.log" || fail "the landing did not go down to the own descent"
"${PYTHON}" - "${OUT}/logs/longest.fake.log" <<'PY' || fail "the vehicle did not land and disarm"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
disarmed = next((r["t"] for r in rows if r["kind"] == "event" and r["event"] == "disarmed"), None)
lost = [r["t"] for r in rows if r["kind"] == "event" and r["event"] == "offboard_lost" and (disarmed is None or r["t"] <= disarmed)]
last = [r for r in rows if r["kind"] == "state"][-1]
print(f"disarmed at {disarmed}, offboard lost before that: {lost}, last alt {last['alt']:.2f} m, armed {last['armed']}")
sys.exit(0 if disarmed is not None and not lost and not last["armed"] and last["alt"] < 0.05 else 1)
PY
echo "ok   ${signal}: landed through all three stages and exited 130 after ${took_s} s, within TimeoutStopSec=${stop_s}"

# systemd restarts a service that exited only if Restart= is other than no (on-failure, the old
# value, restarts any non-zero exit such as this 130 or a landed agent's 1).
case "${restart:-no}" in
  no) echo "ok   Restart=${restart:-no (default)}: the agent that exited ${status} is not started again" ;;
  *) fail "Restart=${restart} would start the agent again after its exit ${status}: it would arm and take off" ;;
esac
echo "PASS"
