#!/usr/bin/env bash
# A monitor started after the run is over still gets the whole result (durable QoS), while the
# world lingers; the world then exits as soon as the monitor acknowledges.
source "$(dirname "$0")/common.sh"
DOMAIN=153
RUN_DIR="${OUT}/run"
config="${OUT}/short.yaml"
printf 'agents: 6\nworld:\n  max_time_s: 60\nlockstep:\n  linger_s: 60\n' > "${config}"

start_world --config "${config}"
start_agents 6 --config "${config}"
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep: " 120 || fail "the run did not end"
kill -0 "${WORLD_PID}" 2>/dev/null || fail "the world did not linger"
start=$(date +%s)
run_monitor --timeout-s 30 > "${OUT}/monitor.out" || fail "late monitor got no result"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"
(( $(date +%s) - start < 20 )) || fail "the world did not exit on the monitor's acknowledgement"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["steps"]')" = "600" ] || fail "result incomplete"
[ "$(wc -l < "${RUN_DIR}/coverage.csv")" = "602" ] || fail "coverage.csv should have 601 samples"
echo "PASS: late monitor wrote the run folder"
