#!/usr/bin/env bash
# test_mavlink_faults.sh BUILD_DIR
# The MAVLink backend's fault handling against the fake autopilot:
#  - a refused arm command is retried, and the flight goes on once it is accepted (PX4);
#  - an arm refused more often than vehicle.command_attempts ends the agent with a clear error;
#  - a pilot taking over (the autopilot leaves GUIDED) stops the agent commanding (ArduPilot);
#  - with vehicle.on_link_lost: land, a silent autopilot is told to land (ArduPilot).
source "$(dirname "$0")/common.sh"
fake_dir="${here}/../fake_autopilot"
[ -d "${fake_dir}/node_modules/node-mavlink" ] || fail "node-mavlink is not installed: run deploy/setup.sh"
DOMAIN="$(free_domain)"
RUN_DIR="${OUT}"  # fail() shows the tails of ${OUT}/logs/*.log
mkdir -p "${OUT}/logs"

# fly NAME PROFILE FAKE_ARGS...: starts the fake and the agent; the agent's pid is in $agent_pid.
fly() {
  local name="$1" profile="$2"
  shift 2
  local port=$((14600 + (RANDOM % 400)))
  node "${fake_dir}/fake_autopilot.js" --profile "${profile}" --connect "127.0.0.1:${port}" --log "${OUT}/logs/${name}.fake.log" "$@" \
    > "${OUT}/${name}.fake.out" 2>&1 &
  AGENT_PIDS+=($!)
  "$(bin_of agent)" --backend mavlink ${AGENT_CONFIG:+--config "${AGENT_CONFIG}"} --mavlink "udp://127.0.0.1:${port}" --autopilot "${profile}" --approach rb \
    --agents 1 --id 0 --domain "${DOMAIN}" --log-file "${OUT}/logs/${name}.agent.log" > "${OUT}/${name}.agent.out" 2>&1 &
  agent_pid=$!
  AGENT_PIDS+=("${agent_pid}")
}

fly retried px4 --deny-arm 2
wait_for_log "${OUT}/logs/retried.agent.log" "the controller is in command" 40 || fail "after two refused arm commands the agent never flew"
[ "$(grep -c "refused COMPONENT_ARM_DISARM (temporarily rejected" "${OUT}/logs/retried.agent.log")" = 2 ] \
  || fail "expected two logged arm refusals"
grep -q "COMPONENT_ARM_DISARM again (attempt 3 of 3)" "${OUT}/logs/retried.agent.log" || fail "no third arm attempt logged"
kill -INT "${agent_pid}"
wait "${agent_pid}" || true
echo "ok   a refused arm is retried and the flight goes on"

fly refused px4 --deny-arm 10
status=0
timeout 60 tail --pid="${agent_pid}" -f /dev/null || fail "the agent did not give up on the refused arm"
wait "${agent_pid}" || status=$?
[ "${status}" = 1 ] || fail "an agent whose arm command is always refused exited with ${status}, expected 1"
grep -q "COMPONENT_ARM_DISARM not accepted after 3 attempts (refused): giving up" "${OUT}/logs/refused.agent.log" \
  || fail "the agent did not say why it gave up"
echo "ok   an arm refused three times ends the agent with exit 1 and a clear error"

fly takeover ardupilot --takeover-after-s 3
wait_for_log "${OUT}/logs/takeover.agent.log" "a pilot took over" 40 || fail "the agent did not notice the pilot taking over"
sleep 1.5
kill -INT "${agent_pid}"
status=0
wait "${agent_pid}" || status=$?
[ "${status}" = 130 ] || fail "after a takeover the agent exited with ${status}, expected 130"
"${PYTHON}" - "${OUT}/logs/takeover.fake.log" <<'PY' || fail "setpoints kept coming after the takeover"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
t_over = next(r["t"] for r in rows if r["kind"] == "event" and r["event"] == "takeover")
counts = [r["setpoints"] for r in rows if r["kind"] == "state" and r["t"] > t_over + 0.5]
print(f"setpoints received after the takeover: {counts[-1] - counts[0]} over {len(counts) / 10:.1f} s")
sys.exit(0 if counts and counts[-1] == counts[0] else 1)
PY
echo "ok   after a takeover the agent sends no more setpoints"

printf 'vehicle:\n  on_link_lost: land\n' > "${OUT}/land.yaml"
AGENT_CONFIG="${OUT}/land.yaml" fly land ardupilot --silent-after-s 6
wait_for_log "${OUT}/logs/land.agent.log" "controller stopped, landing" 40 || fail "the agent did not react to the silent autopilot"
wait_for_log "${OUT}/logs/land.fake.log" '"event":"disarmed"' 20 || fail "the vehicle did not land and disarm"
grep -q '"to":"LAND"' "${OUT}/logs/land.fake.log" || fail "the autopilot was not switched to LAND"
kill -INT "${agent_pid}"
wait "${agent_pid}" || true
echo "ok   with on_link_lost: land, the silent autopilot is told to land, and lands"
echo "PASS"
