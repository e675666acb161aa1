#!/usr/bin/env bash
# dds_matches_inprocess.sh BUILD_DIR APPROACH SEED DOMAIN [TRANSPORT [ARENA_SCENARIO]]
# 25 agent processes run APPROACH to full coverage in lockstep with the world over DDS, and the
# in-process runner with the same seed gives the same per-cell visits, coverage curve and metrics.
# TRANSPORT local (lockstep.transport): the steps go over the local link instead, all 25 of them.
# ARENA_SCENARIO: a scenario with its own arena and agents (an arena of the suite, say) instead of
# the paper's square.
transport="${5:-dds}" arena_scenario="${6:-}"
TEST_NAME="dds_matches_inprocess.$2.${transport}${arena_scenario:+.$(basename "${arena_scenario}" .yaml)}"
source "$(dirname "$0")/common.sh"
approach="$2" seed="$3"
DOMAIN="$4"
RUN_DIR="${OUT}/dds"
{ [ -n "${arena_scenario}" ] && cat "${arena_scenario}"; printf 'lockstep:\n  transport: %s\n' "${transport}"; } > "${OUT}/transport.yaml"
scenario=(--seed "${seed}" --approach "${approach}" --config "${OUT}/transport.yaml")
agents=$("$(bin_of worldsim)" "${scenario[@]}" --print agents) || fail "the scenario is refused"

start_world "${scenario[@]}"
start_agents "${agents}" "${scenario[@]}"
run_monitor --timeout-s 240 > "${OUT}/monitor.out" || fail "monitor failed"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"

[ "$(json_field "${RUN_DIR}/metrics.json" 'm["approach"]')" = "${approach}" ] || fail "wrong approach"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["completed"]')" = "True" ] || fail "run did not complete"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["agents"]')" = "${agents}" ] || fail "wrong agent count"
for f in metrics.json visits.csv coverage.csv heatmap.png logs/worldsim.log logs/monitor.log "logs/agent_$((agents - 1)).log"; do
  [ -s "${RUN_DIR}/$f" ] || fail "run folder lacks $f"
done
[ -n "${arena_scenario}" ] || [ "$(wc -l < "${RUN_DIR}/visits.csv")" = "1601" ] || fail "visits.csv should have 1600 cells"
linked=$([ "${transport}" = local ] && echo "${agents}" || echo 0)
grep -q "lockstep starts with ${agents} agents (${linked} over the local link)" "${RUN_DIR}/logs/worldsim.log" ||
  fail "not ${linked} agents over the local link: $(grep -h 'lockstep starts' "${RUN_DIR}/logs/worldsim.log")"

"$(bin_of inproc_run)" "${scenario[@]}" --quiet --out "${OUT}/inprocess" > "${OUT}/inproc.out" || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "DDS and in-process runs differ"
echo "PASS: $(tail -n 2 "${OUT}/monitor.out" | head -n 1)"
