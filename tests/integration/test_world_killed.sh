#!/usr/bin/env bash
# The world killed mid-run: every agent and the monitor notice within 5 s (the world's DDS
# participant lease is 3 s), say so, and exit non-zero; none waits out its own time-out.
# WORLD_KILLED_TRANSPORT=local (test_world_killed_local_link.sh): the agents step over the local
# link and see the world's death as the link closing.
source "$(dirname "$0")/common.sh"
transport="${WORLD_KILLED_TRANSPORT:-dds}"
DOMAIN="${WORLD_KILLED_DOMAIN:-155}"
RUN_DIR="${OUT}/run"
config="${OUT}/long.yaml"
printf 'agents: 10\nworld:\n  max_time_s: 100000\nlockstep:\n  transport: %s\n' "${transport}" > "${config}"   # long enough to be killed

start_world --config "${config}"
start_agents 10 --config "${config}"
run_monitor --timeout-s 120 > "${OUT}/monitor.out" 2>&1 &
MONITOR_PID=$!
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 10 agents" 60 || fail "lockstep never started"
linked=$([ "${transport}" = local ] && echo 10 || echo 0)
grep -q "(${linked} over the local link)" "${RUN_DIR}/logs/worldsim.log" || fail "not ${linked} agents over the local link"
wait_for_log "${RUN_DIR}/logs/monitor.log" "step " 30 || fail "the monitor saw no progress"
kill -KILL "${WORLD_PID}"
killed_at=$(date +%s.%N)
pids=("${AGENT_PIDS[@]}" "${MONITOR_PID}")
for p in "${pids[@]}"; do
  timeout 10 tail -s 0.1 --pid="$p" -f /dev/null || fail "process $p still runs 10 s after the world was killed"
done
took=$(/usr/bin/python3 -c "import time; print(round(time.time() - ${killed_at}, 2))")
/usr/bin/python3 -c "import sys; sys.exit(0 if ${took} <= 5 else 1)" || fail "the last process left ${took} s after the world was killed (more than 5 s)"
for p in "${pids[@]}"; do
  status=0
  wait "$p" || status=$?
  [ "${status}" != 0 ] || fail "process $p exited 0 after losing the world"
done
grep -q "lost the world simulator" "${RUN_DIR}/logs/monitor.log" || fail "the monitor did not say it lost the world"
for id in 00 01 02 03 04 05 06 07 08 09; do
  grep -q "lost the world simulator" "${RUN_DIR}/logs/agent_${id}.log" || fail "agent ${id} did not say it lost the world"
done
echo "PASS: all 10 agents and the monitor left within ${took} s of the world's death, non-zero"
