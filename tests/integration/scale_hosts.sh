#!/usr/bin/env bash
# scale_hosts.sh BUILD_DIR AGENTS: one agent process per UAV at a swarm size beyond the paper's,
# split over two emulated hosts (network namespaces, no multicast, shared memory off), with the
# world and a Fast DDS discovery server on a third. Every agent joins, and the lockstep runs 50
# steps. A long test: skipped (exit 77) unless SWARMSWEEP_LONG_TESTS=1.
TEST_NAME="scale.hosts.$2"
if [ "${SWARMSWEEP_LONG_TESTS:-}" != 1 ]; then
  echo "SKIP: $2 agents over emulated hosts; run it with SWARMSWEEP_LONG_TESTS=1 (e.g. SWARMSWEEP_LONG_TESTS=1 ctest -R scale.hosts)"
  exit 77
fi
source "$(dirname "$0")/common.sh"
source "${here}/netns_hosts.sh"
agents="$2"
make_hosts world hosta hostb
discovery_server_on world

RUN_DIR="${OUT}/run"
mkdir -p "${RUN_DIR}/logs"
config="${OUT}/scenario.yaml"
"${PYTHON}" "${here}/../../deploy/lib/scaled_scenario.py" "${agents}" --max-time-s 5 --linger-s 0 --out "${config}"
scenario=(--config "${config}" --seed 3 --approach rb --domain 4)
log="${RUN_DIR}/logs/worldsim.log"
on world "$(bin_of worldsim)" "${scenario[@]}" --out "${RUN_DIR}" --log-file "${log}" > /dev/null 2>&1 &
WORLD_PID=$!
# In batches, as deploy/lib/launch.sh starts them: a discovery server flooded by hundreds of new
# clients at once falls behind.
for ((id = 0; id < agents; id++)); do
  ((id == 0 || id % 25 != 0)) || sleep 1
  host=hosta
  ((id % 2)) && host=hostb
  on "${host}" "$(bin_of agent)" --id "${id}" "${scenario[@]}" --log-file "${RUN_DIR}/logs/agent_$(printf %03d "${id}").log" \
    > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
wait "${WORLD_PID}" || fail "worldsim exited non-zero"

grep -q "lockstep starts with ${agents} agents" "${log}" || fail "not every agent joined: $(grep -o 'lockstep starts with [0-9]* agents' "${log}")"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed"
steps=$(grep -o 'lockstep: [0-9]* steps' "${log}" | grep -o '[0-9]*')
[ "${steps}" = 50 ] || fail "the lockstep ran ${steps} steps, not 50"
echo "PASS: ${agents} agents on two emulated hosts joined $(grep -h 'lockstep starts' "${log}" | cut -c2-13) (world up $(head -n 1 "${log}" | cut -c2-13)), 50 steps"
