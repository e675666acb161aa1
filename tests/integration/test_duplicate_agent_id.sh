#!/usr/bin/env bash
# Two agent processes started with one --id. In the join (agent 2 missing, so that the join cannot
# complete before both are heard), the world refuses in one line naming both processes, exits 1,
# writes no run folder, and ends its agents. In a free-running run, where a late agent takes the
# world whatever the step, a second process answering for agent 1 mid-run ends the run with exit 1.
source "$(dirname "$0")/common.sh"
DOMAIN=150
RUN_DIR="${OUT}/join"
config="${OUT}/three.yaml"
printf 'agents: 3\nlockstep:\n  join_timeout_s: 90\n  linger_s: 0\n' > "${config}"

start_world --config "${config}" --out "${RUN_DIR}/folder"
for id in 0 1 1; do
  "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" --config "${config}" --wait-world-s 60 \
    --log-file "${RUN_DIR}/logs/agent_${id}_$((${#AGENT_PIDS[@]})).log" > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
status=0
timeout 80 tail --pid="${WORLD_PID}" -f /dev/null || fail "the world neither refused nor started (agent 2 never comes)"
wait "${WORLD_PID}" || status=$?
[ "${status}" = 1 ] || fail "the world exited with ${status}, expected 1"
grep -Eq "two agent processes say they are agent 1 \(pid [0-9]+ on [^,]+, pid [0-9]+ on .+\): give every agent its own --id" \
  "${RUN_DIR}/logs/worldsim.stderr" || fail "the world did not say why: $(tail -n 1 "${RUN_DIR}/logs/worldsim.stderr")"
[ ! -e "${RUN_DIR}/folder" ] || fail "the refusing world wrote a run folder"
for p in "${AGENT_PIDS[@]}"; do
  timeout 30 tail --pid="$p" -f /dev/null || fail "an agent of the refused run still waits 30 s after the refusal"
done
echo "ok   in the join: $(grep -o 'two agent processes.*' "${RUN_DIR}/logs/worldsim.stderr" | tail -n 1)"

stop_all
AGENT_PIDS=()
RUN_DIR="${OUT}/free"
free="${OUT}/free.yaml"
printf 'agents: 3\nworld:\n  max_time_s: 120\nlockstep:\n  free_running: true\n  linger_s: 0\n' > "${free}"
start_world --config "${free}" --out "${RUN_DIR}/folder"
start_agents 3 --config "${free}"
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 3 agents" 60 || fail "the free-running run never started"
"$(bin_of agent)" --id 1 --domain "${DOMAIN}" --config "${free}" --log-file "${RUN_DIR}/logs/second_1.log" > /dev/null 2>&1 &
AGENT_PIDS+=($!)
status=0
timeout 60 tail --pid="${WORLD_PID}" -f /dev/null || fail "the free-running run went on with two processes flying agent 1"
wait "${WORLD_PID}" || status=$?
[ "${status}" = 1 ] || fail "the free-running world exited with ${status}, expected 1"
grep -Eq "two agent processes say they are agent 1 .*: give every agent its own --id" "${RUN_DIR}/logs/worldsim.stderr" \
  || fail "the free-running world did not say why: $(tail -n 1 "${RUN_DIR}/logs/worldsim.stderr")"
steps=$(json_field "${RUN_DIR}/folder/metrics.json" 'm["steps"]')
((steps < 1200)) || fail "the free-running run ran to its end (${steps} steps)"
[ "$(json_field "${RUN_DIR}/folder/metrics.json" '"give every agent its own --id" in m["ended_early"]')" = True ] \
  || fail "the run folder does not say the run ended early"
grep -q "INCOMPLETE (ended early)" "${RUN_DIR}/logs/worldsim.log" || fail "the summary line blames the time limit"
echo "PASS: a second process answering as agent 1 mid-run ended the run at step ${steps}"
