#!/usr/bin/env bash
# sons_self_healing.sh BUILD_DIR VICTIM DOMAIN [APPROACH]
# SoNS-RW (or APPROACH: sons-arw) over DDS, formed start; once under way, the agent process of node VICTIM (1 = the
# supervisor S2, 0 = the brain) is killed at step 500. The orphans must be recruited again (a new brain
# emerging if the brain died) and coverage must still complete.
TEST_NAME="sons_self_healing.${4:-sons-rw}.$2"
source "$(dirname "$0")/common.sh"
victim="$2"
DOMAIN="$3"
RUN_DIR="${OUT}/run"
scenario=(--seed 4 --approach "${4:-sons-rw}")

start_world "${scenario[@]}"
start_agents 25 "${scenario[@]}"
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 25 agents" 60 || fail "lockstep never started"
run_monitor --timeout-s 280 > "${OUT}/monitor.out" &
MONITOR_PID=$!
# Killed at a step, not after a time: sons-arw completes in about 1100 steps, 1.5 s on an idle machine.
wait_for_log "${RUN_DIR}/logs/worldsim.log" "step  *500 " 120 || fail "the run never reached step 500"
kill -KILL "${AGENT_PIDS[victim]}"
wait "${MONITOR_PID}" || fail "monitor failed"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"

m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["completed"]')" = "True" ] || fail "coverage did not complete after losing agent ${victim}"
[ "$(json_field "$m" '[f["id"] for f in m["failed_agents"]]')" = "[${victim}]" ] || fail "failed_agents: $(json_field "$m" 'm["failed_agents"]')"
orphans=$(grep -l "lost its parent" "${RUN_DIR}"/logs/agent_*.log | wc -l)
((orphans > 0)) || fail "no orphan noticed the loss of agent ${victim}"
echo "PASS: agent ${victim} killed, ${orphans} orphans re-organised, CCT $(json_field "$m" 'm["cct_s"]') s"
