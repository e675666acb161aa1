#!/usr/bin/env bash
# sitl_faults.sh BUILD_DIR [DOMAIN]
# Faults against the real flight stacks (ArduCopter SITL and PX4 SITL with SIH), each where it
# applies, with a ground station of the test's own (tests/sitl/gcs.js) acting as the pilot:
#  - a parameter that makes a pre-arm check fail (ArduPilot BATT_ARM_VOLT, PX4 SYS_HAS_NUM_DIST):
#    one clear error within vehicle.ready_timeout_s, exit 1, never armed;
#  - the ground station switches the flying vehicle to LOITER (ArduPilot) / HOLD (PX4): the agent
#    reports a takeover, asks for no mode (nor a landing) any more, and exits 130 on Ctrl-C;
#  - the flight stack is killed in flight: the agent reports the lost link within
#    vehicle.heartbeat_timeout_s and keeps the controller stopped; it exits 130 on Ctrl-C.
# Skipped (exit 77) when neither flight stack is there.
source "$(dirname "$0")/common.sh"
source "${here}/sitl_common.sh"
DOMAIN="${2:-$(free_domain)}"
RUN_DIR="${OUT}"
mkdir -p "${OUT}/logs"
profiles=()
for p in ardupilot px4; do sitl_available "$p" && profiles+=("$p"); done
((${#profiles[@]})) || exit 77

# fly_sitl NAME PROFILE INSTANCE [sitl.sh args...]: a SITL, its ground station and an RB agent.
fly_sitl() {
  local name="$1" profile="$2" instance="$3"
  shift 3
  if [ "${profile}" = ardupilot ]; then
    start_sitl ardupilot "${instance}" --speedup 10 "$@"
    start_gcs "${name}" --speedup-until-boot-s 32
  else
    start_sitl px4 "${instance}" "$@"
    start_gcs "${name}"
  fi
  start_agent "${name}" "${profile}" ${AGENT_CONFIG:+--config "${AGENT_CONFIG}"}
}

# Pre-arm failures, both stacks at once (nothing flies).
printf 'vehicle:\n  ready_timeout_s: 15\n' > "${OUT}/ready15.yaml"
declare -A prearm_pid
for profile in "${profiles[@]}"; do
  param=$([ "${profile}" = ardupilot ] && echo BATT_ARM_VOLT=20 || echo SYS_HAS_NUM_DIST=2)
  AGENT_CONFIG="${OUT}/ready15.yaml" fly_sitl "prearm_${profile}" "${profile}" 2 --param "${param}"
  prearm_pid[${profile}]="${agent_pid}"
done
for profile in "${profiles[@]}"; do
  agent_pid="${prearm_pid[${profile}]}"
  expect_exit 1 45 "${profile} with a failing pre-arm check"
  log="${OUT}/logs/prearm_${profile}.agent.log"
  errors="$(grep -c "\[error\]" "${log}" || true)"
  [ "${errors}" -le 2 ] || fail "${profile}: ${errors} error lines for one failed pre-arm check"
  grep -q "not ready to arm within vehicle.ready_timeout_s = 15 s: no pre-arm checks to pass" "${log}" \
    || fail "${profile}: the error does not say that the pre-arm checks did not pass"
  ! grep -q "autopilot armed" "${log}" || fail "${profile}: the vehicle was armed"
  ! grep -q '"event":"armed"' "${OUT}/prearm_${profile}.gcs.jsonl" || fail "${profile}: the autopilot reports it armed"
  if [ "${profile}" = ardupilot ]; then
    grep -q 'autopilot.s last warning: "PreArm: Battery 1 below minimum arming voltage"' "${log}" \
      || fail "ardupilot: the error does not quote the autopilot's reason"
  fi
  echo "ok   ${profile}: $(grep -o 'the agent stops: .*' "${log}")"
done
stop_sitl

for profile in "${profiles[@]}"; do
  # A pilot takes over. ArduCopter LOITER is custom mode 5; PX4 HOLD is AUTO (4) . LOITER (3).
  fly_sitl "takeover_${profile}" "${profile}" 3
  wait_for_log "${OUT}/logs/takeover_${profile}.agent.log" "the controller is in command" 120 || fail "${profile}: never took control"
  sleep 3
  hold_main=$([ "${profile}" = ardupilot ] && echo 5 || echo 4)
  hold_sub=$([ "${profile}" = ardupilot ] && echo 0 || echo 3)
  echo "mode ${hold_main} ${hold_sub}" >> "${OUT}/takeover_${profile}.cmd"
  wait_for_log "${OUT}/logs/takeover_${profile}.agent.log" "a pilot took over" 10 || fail "${profile}: the takeover was not reported"
  sleep 4
  kill -INT "${agent_pid}"
  expect_exit 130 10 "${profile}: Ctrl-C after a takeover"
  sleep 1
  "${PYTHON}" - "${OUT}/takeover_${profile}.gcs.jsonl" "${OUT}/logs/takeover_${profile}.agent.log" "$(control_mode_of "${profile}")" <<'PY' \
    || fail "${profile}: the agent did not leave the vehicle to the pilot"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
log = open(sys.argv[2]).read()
control = int(sys.argv[3])
asked = next(r["wall"] for r in rows if r["kind"] == "event" and r["event"] == "mode_asked")
modes = [r["to"] for r in rows if r["kind"] == "event" and r["event"] == "mode" and r["wall"] >= asked]
last = [r for r in rows if r["kind"] == "state"][-1]
after = log.split("a pilot took over", 1)[1]
print(f"modes after the takeover: {modes}; at the end armed={last['armed']} alt={last['alt']:.2f} mode={last['mode']}")
# (ArduCopter's LOITER with the throttle stick of a SITL without RC input lands the vehicle by
# itself: the altitude is the pilot's business, the modes are not the agent's.)
ok = modes and control not in modes and 9 not in modes[:-1] and last["mode"] == modes[-1]
ok = ok and "switching mode" not in after and "landing" not in after
sys.exit(0 if ok else 1)
PY
  echo "ok   ${profile}: a takeover by the ground station is reported, and the vehicle stays the pilot's"
  stop_sitl

  # The flight stack dies in flight.
  fly_sitl "killed_${profile}" "${profile}" 4
  wait_for_log "${OUT}/logs/killed_${profile}.agent.log" "the controller is in command" 120 || fail "${profile}: never took control"
  sleep 3
  pkill -KILL -f "${OUT}/sitl-${profile}-4/" || fail "${profile}: no flight stack to kill"
  wait_for_log "${OUT}/logs/killed_${profile}.agent.log" "heartbeat lost" 5 || fail "${profile}: the lost link was not reported"
  sleep 2
  kill -INT "${agent_pid}"
  expect_exit 130 10 "${profile}: Ctrl-C after the flight stack died"
  grep -q "heartbeat lost for .* while flying: controller stopped, hovering" "${OUT}/logs/killed_${profile}.agent.log" \
    || fail "${profile}: the agent did not say that it stopped the controller"
  echo "ok   ${profile}: the flight stack killed in flight: lost link reported, controller stopped, exit 130"
  stop_sitl
done
echo "PASS"
