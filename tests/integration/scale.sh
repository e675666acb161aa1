#!/usr/bin/env bash
# scale.sh BUILD_DIR MODE AGENTS DOMAIN: one agent process per UAV at a swarm size beyond the
# paper's, in the arena deploy/lib/scaled_scenario.py gives it.
#   equal  60 s of RB over DDS equal, bit for bit, the in-process run of the same seed.
#   join   every agent joins (through the run's discovery server) and the lockstep runs 50 steps.
TEST_NAME="scale.$2.$3"
source "$(dirname "$0")/common.sh"
mode="$2" agents="$3"
DOMAIN="$4"
RUN_DIR="${OUT}/dds"
config="${OUT}/scenario.yaml"
case "${mode}" in
  equal) "${PYTHON}" "${here}/../../deploy/lib/scaled_scenario.py" "${agents}" --max-time-s 60 --out "${config}" ;;
  join) "${PYTHON}" "${here}/../../deploy/lib/scaled_scenario.py" "${agents}" --max-time-s 5 --linger-s 0 --out "${config}" ;;
  *) fail "unknown mode ${mode}" ;;
esac
scenario=(--config "${config}" --seed 3 --approach rb)

start_world "${scenario[@]}" --out "${RUN_DIR}"
start_agents "${agents}" "${scenario[@]}"
[ "${mode}" = join ] || { run_monitor --timeout-s 280 > "${OUT}/monitor.out" || fail "monitor failed"; }
wait "${WORLD_PID}" || fail "worldsim exited non-zero"
wait_agents || fail "an agent exited non-zero"

log="${RUN_DIR}/logs/worldsim.log"
grep -q "lockstep starts with ${agents} agents" "${log}" || fail "not every agent joined: $(grep -o 'lockstep starts with [0-9]* agents' "${log}")"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["agents"]')" = "${agents}" ] || fail "wrong agent count"
[ -s "${RUN_DIR}/logs/discovery_server.log" ] || fail "the run had no discovery server of its own"
if [ "${mode}" = join ]; then
  steps=$(grep -o 'lockstep: [0-9]* steps' "${log}" | grep -o '[0-9]*')
  [ "${steps}" = 50 ] || fail "the lockstep ran ${steps} steps, not 50"
  echo "PASS: ${agents} agents joined $(grep -h 'lockstep starts' "${log}" | cut -c2-13) (world up $(head -n 1 "${log}" | cut -c2-13)), 50 steps"
else
  "$(bin_of inproc_run)" "${scenario[@]}" --quiet --out "${OUT}/inprocess" > "${OUT}/inproc.out" || fail "inproc_run failed"
  "${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "DDS and in-process runs differ"
  echo "PASS: ${agents} agents over DDS equal the in-process run"
fi
