#!/usr/bin/env bash
# A second world simulator started on a domain where a run is going: it refuses in one line with
# a non-zero exit and writes no run folder, and the first run's agents and steps go on untouched.
source "$(dirname "$0")/common.sh"
DOMAIN=158
RUN_DIR="${OUT}/run"
config="${OUT}/long.yaml"
printf 'agents: 5\nworld:\n  arena: {size_m: 400}\n  max_time_s: 100000\n' > "${config}"   # never covered: it outlives the second world

start_world --config "${config}"
start_agents 5 --config "${config}"
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 5 agents" 60 || fail "the first run never started"

status=0
timeout 60 "$(bin_of worldsim)" --config "${config}" --domain "${DOMAIN}" --out "${OUT}/second_run" \
  --log-file "${OUT}/second.log" > /dev/null 2> "${OUT}/second.stderr" || status=$?
[ "${status}" = 1 ] || fail "the second world exited with ${status}, expected 1 (124: it hung)"
grep -q "another world simulator is running on DDS domain ${DOMAIN}" "${OUT}/second.stderr" \
  || fail "the second world did not say why: $(tail -n 1 "${OUT}/second.stderr")"
[ ! -e "${OUT}/second_run" ] || fail "the second world wrote a run folder"

# The first run still steps after the second world has gone, with every agent alive.
steps_then=$(grep -c "\] step " "${RUN_DIR}/logs/worldsim.log" || true)
for ((i = 0; i < 300; i++)); do
  (( $(grep -c "\] step " "${RUN_DIR}/logs/worldsim.log" || true) > steps_then )) && break
  sleep 0.1
done
(( $(grep -c "\] step " "${RUN_DIR}/logs/worldsim.log" || true) > steps_then )) || fail "the first run stopped stepping"
tail -n 1 "$(ls "${RUN_DIR}"/logs/worldsim.log)" | grep -q " 5 live" || fail "the first run lost agents: $(tail -n 1 "${RUN_DIR}/logs/worldsim.log")"
! grep -l "\[error\]" "${RUN_DIR}"/logs/agent_*.log || fail "an agent logged an error"

kill -INT "${WORLD_PID}"
for p in "${AGENT_PIDS[@]}"; do
  timeout 20 tail -s 0.1 --pid="$p" -f /dev/null || fail "agent $p still runs 20 s after its world ended"
  status=0
  wait "$p" || status=$?
  [ "${status}" = 0 ] || fail "agent $p exited with ${status} at the end of its run"
done
echo "PASS: the second world refused ($(tail -n 1 "${OUT}/second.stderr" | cut -c16-)); the first run went on with 5 agents"
