#!/usr/bin/env bash
# test_local_link_two_hosts.sh BUILD_DIR
# lockstep.transport local with agents on two emulated hosts (network namespaces): the 10 agents
# on the world's host step over the local link; the 15 on the other cannot see its socket (an
# abstract name is per network namespace) and step over DDS, in the same run. The run equals the
# in-process run of the same seed.
source "$(dirname "$0")/common.sh"
source "${here}/netns_hosts.sh"
make_hosts world hosta
discovery_server_on world

RUN_DIR="${OUT}/mixed"
mkdir -p "${RUN_DIR}/logs"
printf 'lockstep:\n  transport: local\n' > "${OUT}/local.yaml"
scenario=(--seed 4 --approach rb --domain 5 --config "${OUT}/local.yaml")
on world "$(bin_of worldsim)" "${scenario[@]}" --log-file "${RUN_DIR}/logs/worldsim.log" > /dev/null 2>&1 &
WORLD_PID=$!
for ((id = 0; id < 25; id++)); do
  host=hosta
  ((id < 10)) && host=world
  on "${host}" "$(bin_of agent)" --id "${id}" "${scenario[@]}" --log-file "${RUN_DIR}/logs/agent_$(printf %02d "${id}").log" \
    > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
on world "$(bin_of monitor)" --domain 5 --out "${RUN_DIR}" --no-plots --timeout-s 240 \
  --log-file "${RUN_DIR}/logs/monitor.log" > "${RUN_DIR}/monitor.out" 2>&1 || fail "the monitor failed"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"

grep -q "lockstep starts with 25 agents (10 over the local link)" "${RUN_DIR}/logs/worldsim.log" ||
  fail "not 10 of 25 over the local link: $(grep -h 'lockstep starts' "${RUN_DIR}/logs/worldsim.log")"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["completed"]')" = "True" ] || fail "the run did not complete"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed"
"$(bin_of inproc_run)" --seed 4 --approach rb --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "the mixed run differs from the in-process run"
echo "PASS: 10 agents over the local link and 15 over DDS from another host: same results as in one process"
