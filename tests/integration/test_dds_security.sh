#!/usr/bin/env bash
# test_dds_security.sh BUILD_DIR
# DDS Security from deploy/security/make_security.sh (authentication, access control, encryption):
# a secured run completes with the same results as without security; a participant with no
# certificate sees none of the swarm's data and cannot inject commands (while the same impostor
# hijacks a UAV when security is off); agent 3's certificate cannot publish as agent 7, nor an
# agent's as the world; a tampered permissions file is refused at start-up with a clear error.
# The secured run asks for lockstep.transport local, which a secured run must ignore (its steps
# would bypass the permissions): every step goes over DDS.
source "$(dirname "$0")/common.sh"
root="$(cd "${here}/../.." && pwd)"
sec="${OUT}/security"
"${root}/deploy/security/make_security.sh" "${sec}" --agents 8 > "${OUT}/make.out" || fail "make_security.sh failed"
config="${root}/tests/experiment/short_arena.yaml"
DOMAIN=184  # fixed: it runs beside the wall-clock scenarios, whose domains are fixed too
RUN_DIR="${OUT}/secure"
mkdir -p "${RUN_DIR}/logs"
printf '%s\nlockstep:\n  transport: local\n' "$(cat "${config}")" > "${OUT}/secure.yaml"
scenario=(--config "${OUT}/secure.yaml" --agents 3 --domain "${DOMAIN}")

"$(bin_of worldsim)" "${scenario[@]}" --dds-profile "${sec}/profile_world.xml" --log-file "${RUN_DIR}/logs/worldsim.log" \
  > /dev/null 2>&1 &
WORLD_PID=$!
for id in 0 1 2; do
  "$(bin_of agent)" --id "${id}" "${scenario[@]}" --dds-profile "${sec}/profile_agent_${id}.xml" \
    --log-file "${RUN_DIR}/logs/agent_${id}.log" > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
# An eavesdropper and an impostor for agent 0, both without a certificate, while the run lasts.
"$(bin_of monitor)" --domain "${DOMAIN}" --out "${OUT}/eavesdropper" --no-plots --timeout-s 40 \
  > "${OUT}/eavesdropper.out" 2>&1 &
eavesdropper=$!
"$(bin_of command_injector)" --domain "${DOMAIN}" --as 0 --seconds 40 > "${OUT}/impostor.out" 2> "${OUT}/impostor.err" &
impostor=$!
"$(bin_of monitor)" --domain "${DOMAIN}" --dds-profile "${sec}/profile_monitor.xml" --out "${RUN_DIR}" --no-plots \
  --timeout-s 150 --log-file "${RUN_DIR}/logs/monitor.log" > "${OUT}/monitor.out" 2>&1 || fail "the secured run gave no result"
status=0
wait "${eavesdropper}" || status=$?
[ "${status}" != 0 ] || fail "a participant without a certificate received the run's result"
[ ! -f "${OUT}/eavesdropper/metrics.json" ] || fail "the eavesdropper wrote a run folder"
kill -INT "${impostor}" 2> /dev/null || true
wait "${impostor}" || fail "the impostor failed: $(tail -1 "${OUT}/impostor.err")"
grep -q "^steps_seen 0 commands_sent 0 max_matched_readers 0$" "${OUT}/impostor.out" \
  || fail "the impostor without a certificate reached the swarm: $(cat "${OUT}/impostor.out")"
"$(bin_of inproc_run)" --config "${config}" --agents 3 --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "the secured run differs from the in-process run"
grep -q "lockstep starts with 3 agents (0 over the local link)" "${RUN_DIR}/logs/worldsim.log" ||
  fail "a secured run stepped agents over the local link: $(grep -h 'lockstep starts' "${RUN_DIR}/logs/worldsim.log")"
grep -q "lockstep.transport local is ignored: this run is secured" "${RUN_DIR}/logs/worldsim.log" ||
  fail "the world did not say it ignores transport local in a secured run"
echo "ok   secured run complete, same results as in-process, every step over DDS; participants without a certificate saw nothing and sent nothing"

# The control: without security the same impostor takes agent 2's place, and a forger on agent 1's
# topics claiming to be agent 2 is dropped by the world.
printf '%s\nlockstep:\n  join_timeout_s: 10\n' "$(cat "${config}")" > "${OUT}/open.yaml"
CONTROL_DIR="${OUT}/open"
mkdir -p "${CONTROL_DIR}/logs"
open_scenario=(--config "${OUT}/open.yaml" --agents 3 --domain "${DOMAIN}")
"$(bin_of worldsim)" "${open_scenario[@]}" --log-file "${CONTROL_DIR}/logs/worldsim.log" > /dev/null 2>&1 &
WORLD_PID=$!
for id in 0 1; do
  "$(bin_of agent)" --id "${id}" "${open_scenario[@]}" --log-file "${CONTROL_DIR}/logs/agent_${id}.log" > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
"$(bin_of command_injector)" --domain "${DOMAIN}" --as 2 --seconds 60 > "${OUT}/open_impostor.out" 2>&1 &
impostor=$!
"$(bin_of command_injector)" --domain "${DOMAIN}" --as 1 --claim 2 --seconds 60 > "${OUT}/forger.out" 2>&1 &
AGENT_PIDS+=($!)
"$(bin_of monitor)" --domain "${DOMAIN}" --out "${CONTROL_DIR}" --no-plots --timeout-s 120 > /dev/null 2>&1 \
  || fail "the run without security gave no result"
wait "${impostor}" || true
[ "$(json_field "${CONTROL_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] \
  || fail "without security the impostor should have passed for agent 2: $(json_field "${CONTROL_DIR}/metrics.json" 'm["failed_agents"]')"
grep -Eq "^steps_seen [1-9][0-9]* commands_sent [1-9]" "${OUT}/open_impostor.out" \
  || fail "the impostor answered no step without security: $(cat "${OUT}/open_impostor.out")"
grep -q "on agent 1's topic claim to be agent 2's: dropped" "${CONTROL_DIR}/logs/worldsim.log" \
  || fail "the world did not drop samples naming another agent than their topic's"
echo "ok   without security the impostor flies agent 2 ($(cut -d' ' -f1-4 "${OUT}/open_impostor.out")); a forged agent id is dropped"

for pair in "3 7" "1 2"; do
  read -r cert target <<< "${pair}"
  status=0
  timeout 20 "$(bin_of command_injector)" --domain "${DOMAIN}" --as "${target}" --seconds 1 \
    --dds-profile "${sec}/profile_agent_${cert}.xml" > /dev/null 2> "${OUT}/as_${target}.err" || status=$?
  [ "${status}" = 1 ] || fail "agent ${cert}'s certificate published as agent ${target} (exit ${status})"
  grep -q "cannot create a DDS writer on 'swarmsweep/commands/${target}'" "${OUT}/as_${target}.err" \
    || fail "no clear refusal: $(tail -1 "${OUT}/as_${target}.err")"
done
timeout 20 "$(bin_of command_injector)" --domain "${DOMAIN}" --as 3 --seconds 1 --dds-profile "${sec}/profile_agent_3.xml" \
  > /dev/null 2> "${OUT}/as_3.err" || fail "agent 3's certificate cannot publish its own commands: $(tail -1 "${OUT}/as_3.err")"
echo "ok   agent 3's certificate publishes agent 3's commands and cannot publish as agent 7 (nor agent 1's as agent 2)"

status=0
timeout 20 "$(bin_of worldsim)" "${scenario[@]}" --dds-profile "${sec}/profile_agent_0.xml" > /dev/null 2> "${OUT}/as_world.err" || status=$?
[ "${status}" != 0 ] || fail "agent 0's certificate ran a world"
grep -q "cannot create a DDS writer on 'swarmsweep/sensors/0'" "${OUT}/as_world.err" || fail "no clear refusal: $(tail -1 "${OUT}/as_world.err")"
echo "ok   agent 0's certificate cannot publish the world's sensor topics"

sed 's|swarmsweep/radio|swarmsweep/radix|' "${sec}/permissions_agent_1.smime" > "${sec}/tampered.smime"
sed "s|permissions_agent_1.smime|tampered.smime|" "${sec}/profile_agent_1.xml" > "${sec}/profile_tampered.xml"
status=0
timeout 20 "$(bin_of agent)" --id 1 "${scenario[@]}" --dds-profile "${sec}/profile_tampered.xml" --wait-world-s 3 \
  > /dev/null 2> "${OUT}/tampered.err" || status=$?
[ "${status}" = 1 ] || fail "an agent with tampered permissions exited with ${status}, expected 1"
grep -q "DDS Security refused its identity, permissions or governance" "${OUT}/tampered.err" \
  || fail "no clear error for tampered permissions: $(tail -1 "${OUT}/tampered.err")"
echo "ok   tampered permissions are refused at start-up: $(grep -o 'cannot create.*' "${OUT}/tampered.err" | head -1)"
echo "PASS"
