#!/usr/bin/env bash
# test_mavlink_signing.sh BUILD_DIR
# MAVLink 2 signing between the agent (our codec) and the fake autopilot (an independent signer
# and verifier, itself checked against node-mavlink's): with the same key the agent takes control
# and flies; with another key neither side accepts the other's frames, and neither answers a peer
# it cannot verify (the agent dialling the listening fake, then the fake dialling the listening agent).
source "$(dirname "$0")/common.sh"
fake_dir="${here}/../fake_autopilot"
[ -d "${fake_dir}/node_modules/node-mavlink" ] || fail "node-mavlink is not installed: run deploy/setup.sh"
DOMAIN=193  # fixed: it runs beside the other wall-clock tests (tests/CMakeLists.txt)
RUN_DIR="${OUT}"  # fail() shows the tails of ${OUT}/logs/*.log
mkdir -p "${OUT}/logs"
echo "swarmsweep signing test" > "${OUT}/right.key"
echo "another key" > "${OUT}/wrong.key"

next_port=$((14600 + (RANDOM % 300)))
# fly NAME KEY_FILE [dial]: the fake connects to the listening agent, or with `dial` the agent
# sends to the listening fake.
fly() {
  next_port=$((next_port + 1))  # a port per case: an earlier case's fake may still be sending to its own
  local name="$1" key_file="$2" port="${next_port}"
  local fake_link=(--connect "127.0.0.1:${port}") agent_url="udp://127.0.0.1:${port}"
  if [ "${3:-}" = dial ]; then
    fake_link=(--listen "${port}")
    agent_url="udpout://127.0.0.1:${port}"
  fi
  printf 'vehicle:\n  signing_key_file: %s\n' "${key_file}" > "${OUT}/${name}.yaml"
  node "${fake_dir}/fake_autopilot.js" --profile px4 "${fake_link[@]}" --signing-key "swarmsweep signing test" \
    --log "${OUT}/logs/${name}.fake.log" > "${OUT}/${name}.fake.out" 2>&1 &
  AGENT_PIDS+=($!)
  "$(bin_of agent)" --backend mavlink --config "${OUT}/${name}.yaml" --mavlink "${agent_url}" --approach rb \
    --agents 1 --id 0 --domain "${DOMAIN}" --log-file "${OUT}/logs/${name}.agent.log" > "${OUT}/${name}.agent.out" 2>&1 &
  agent_pid=$!
  AGENT_PIDS+=("${agent_pid}")
}

fly right "${OUT}/right.key"
wait_for_log "${OUT}/logs/right.agent.log" "the controller is in command" 40 || fail "with the right key the agent never flew"
kill -INT "${agent_pid}"
wait "${agent_pid}" || true
grep -q "bad signature 0" "${OUT}/logs/right.agent.log" || fail "the agent refused some of the autopilot's signed frames"
if grep -q '"bad_signature"' "${OUT}/logs/right.fake.log"; then fail "the fake refused some of the agent's signed frames"; fi
echo "ok   the same key: signed both ways, the agent took control and flew"

fly wrong "${OUT}/wrong.key" dial
sleep 6
grep -q "autopilot found" "${OUT}/logs/wrong.agent.log" && fail "with the wrong key the agent accepted the autopilot's frames"
kill -INT "${agent_pid}"
wait "${agent_pid}" || true
grep -q '"bad_signature"' "${OUT}/logs/wrong.fake.log" || fail "the fake did not report the agent's badly signed frames"
if grep -q '"event":"armed"' "${OUT}/logs/wrong.fake.log"; then fail "a wrongly signed agent armed the vehicle"; fi
echo "ok   another key, the agent dialling: the fake refuses its frames (and, listening, answers no one), nothing is armed"

fly silent "${OUT}/wrong.key"
sleep 4
kill -INT "${agent_pid}"
wait "${agent_pid}" || true
grep -Eq "bad signature [1-9]" "${OUT}/logs/silent.agent.log" || fail "the listening agent got no frames from the fake"
if grep -q '"bad_signature"' "${OUT}/logs/silent.fake.log"; then fail "a listening agent sent frames to a peer it could not verify"; fi
echo "ok   another key, the agent listening: it refuses the fake's frames and sends nothing to a peer it cannot verify"
echo "PASS"
