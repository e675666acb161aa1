#!/usr/bin/env bash
# Agents start before the world (late world). Killing one agent process mid-run removes its UAV;
# the run still completes with 24 UAVs and the failure is recorded in the metrics. The monitor
# starts after the kill -9, and still finds the others (with Fast DDS's shared memory, such a
# monitor was once seen to discover nobody).
# KILLED_TRANSPORT=local (test_agent_killed_local_link.sh): the same with the steps over the
# local link, where the world sees the death at once, as the link closing.
source "$(dirname "$0")/common.sh"
transport="${KILLED_TRANSPORT:-dds}"
DOMAIN="${KILLED_DOMAIN:-152}"
RUN_DIR="${OUT}/run"
printf 'lockstep:\n  transport: %s\n' "${transport}" > "${OUT}/transport.yaml"
scenario=(--seed 5 --approach rb --config "${OUT}/transport.yaml")

start_agents 25 "${scenario[@]}"
sleep 1
start_world "${scenario[@]}"
wait_for_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with 25 agents" 60 || fail "lockstep never started"
linked=$([ "${transport}" = local ] && echo 25 || echo 0)
grep -q "(${linked} over the local link)" "${RUN_DIR}/logs/worldsim.log" || fail "not ${linked} agents over the local link"
# At a step, not after a sleep: over the local link the whole run takes about a second.
wait_for_log "${RUN_DIR}/logs/worldsim.log" "step  *500 " 120 || fail "the run never reached step 500"
kill -KILL "${AGENT_PIDS[7]}"
run_monitor --timeout-s 240 > "${OUT}/monitor.out" || fail "monitor failed"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"

m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["completed"]')" = "True" ] || fail "run did not complete"
[ "$(json_field "$m" '[f["id"] for f in m["failed_agents"]]')" = "[7]" ] || fail "failed_agents is not [7]: $(json_field "$m" 'm["failed_agents"]')"
[ "$(json_field "$m" 'm["failed_agents"][0]["step"] > 0')" = "True" ] || fail "the failure was not mid-run"
grep -q "agent 7 .*its UAV is removed" "${RUN_DIR}/logs/worldsim.log" || fail "the world did not log the removal"
if [ "${transport}" = local ]; then
  [ "$(json_field "$m" 'm["failed_agents"][0]["reason"]')" = "local link closed" ] ||
    fail "agent 7 was not removed for its closed link: $(json_field "$m" 'm["failed_agents"][0]["reason"]')"
fi
echo "PASS: agent 7 failed at step $(json_field "$m" 'm["failed_agents"][0]["step"]') ($(json_field "$m" 'm["failed_agents"][0]["reason"]')), run completed"
