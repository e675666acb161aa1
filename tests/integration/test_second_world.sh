#!/usr/bin/env bash
# A second run (its world and its 5 agents) started on the domain of a run that is going: the
# second world refuses in one line with exit 1 and writes no run folder; its agents answer no step
# of the first run (a run already going is not theirs); the first run goes on with its 5 agents and
# equals the in-process run. SWARMSWEEP_DISCOVERY=simple (test_second_world_simple.sh): the same
# with multicast discovery, where the worlds find each other directly.
source "$(dirname "$0")/common.sh"
DOMAIN="${SECOND_WORLD_DOMAIN:-158}"
RUN_DIR="${OUT}/run"
config="${OUT}/long.yaml"
# Never covered (a 400 m arena), and long enough to outlive the second world even on an idle machine.
printf 'agents: 5\nworld:\n  arena: {size_m: 400}\n  max_time_s: 8000\n' > "${config}"

start_world --config "${config}"
start_agents 5 --config "${config}"
run_monitor --timeout-s 240 > "${OUT}/monitor.out" 2>&1 &
MONITOR_PID=$!
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 5 agents" 60 || fail "the first run never started"

second=()
for id in 0 1 2 3 4; do
  "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" --config "${config}" --wait-world-s 20 \
    --log-file "${OUT}/second_agent_${id}.log" > /dev/null 2>&1 &
  second+=($!)
  AGENT_PIDS+=($!)  # stop_all ends them too if the test fails
done
status=0
timeout 60 "$(bin_of worldsim)" --config "${config}" --domain "${DOMAIN}" --out "${OUT}/second_run" \
  --log-file "${OUT}/second.log" > /dev/null 2> "${OUT}/second.stderr" || status=$?
[ "${status}" = 1 ] || fail "the second world exited with ${status}, expected 1 (124: it hung)"
grep -q "another world simulator is running on DDS domain ${DOMAIN}" "${OUT}/second.stderr" \
  || fail "the second world did not say why: $(tail -n 1 "${OUT}/second.stderr")"
[ ! -e "${OUT}/second_run" ] || fail "the second world wrote a run folder"
for p in "${second[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
for id in 0 1 2 3 4; do
  ! grep -q "run finished" "${OUT}/second_agent_${id}.log" || fail "second agent ${id} took part in the first run"
  grep -q "steps from another world simulator on DDS domain ${DOMAIN} ignored" "${OUT}/second_agent_${id}.log" \
    || fail "second agent ${id} never heard the first run's steps (the test proves nothing)"
done

wait "${MONITOR_PID}" || fail "the monitor failed"
wait "${WORLD_PID}" || fail "the first world exited non-zero"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "the first run lost agents"
"$(bin_of inproc_run)" --config "${config}" --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "the first run differs from the in-process run"
echo "PASS: the second world refused ($(tail -n 1 "${OUT}/second.stderr" | cut -c16-)); the first run equals the in-process run"
