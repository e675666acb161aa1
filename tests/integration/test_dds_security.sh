#!/usr/bin/env bash
# test_dds_security.sh BUILD_DIR
# DDS Security from deploy/security/make_security.sh (authentication, access control, encryption):
# a secured run completes with the same results as without security; a participant with no
# certificate sees none of the swarm's data; a certificate used for another role cannot publish
# that role's topics; a tampered permissions file is refused at start-up with a clear error.
source "$(dirname "$0")/common.sh"
root="$(cd "${here}/../.." && pwd)"
sec="${OUT}/security"
"${root}/deploy/security/make_security.sh" "${sec}" --agents 3 > "${OUT}/make.out" || fail "make_security.sh failed"
config="${root}/tests/experiment/short_arena.yaml"
DOMAIN="$(free_domain)"
RUN_DIR="${OUT}/secure"
mkdir -p "${RUN_DIR}/logs"
scenario=(--config "${config}" --agents 3 --domain "${DOMAIN}")

"$(bin_of worldsim)" "${scenario[@]}" --dds-profile "${sec}/profile_world.xml" --log-file "${RUN_DIR}/logs/worldsim.log" \
  > /dev/null 2>&1 &
WORLD_PID=$!
for id in 0 1 2; do
  "$(bin_of agent)" --id "${id}" "${scenario[@]}" --dds-profile "${sec}/profile_agent_${id}.xml" \
    --log-file "${RUN_DIR}/logs/agent_${id}.log" > /dev/null 2>&1 &
  AGENT_PIDS+=($!)
done
# An eavesdropper without a certificate, for as long as the run lasts.
"$(bin_of monitor)" --domain "${DOMAIN}" --out "${OUT}/eavesdropper" --no-plots --timeout-s 40 \
  > "${OUT}/eavesdropper.out" 2>&1 &
eavesdropper=$!
"$(bin_of monitor)" --domain "${DOMAIN}" --dds-profile "${sec}/profile_monitor.xml" --out "${RUN_DIR}" --no-plots \
  --timeout-s 150 --log-file "${RUN_DIR}/logs/monitor.log" > "${OUT}/monitor.out" 2>&1 || fail "the secured run gave no result"
status=0
wait "${eavesdropper}" || status=$?
[ "${status}" != 0 ] || fail "a participant without a certificate received the run's result"
[ ! -f "${OUT}/eavesdropper/metrics.json" ] || fail "the eavesdropper wrote a run folder"
"$(bin_of inproc_run)" --config "${config}" --agents 3 --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${RUN_DIR}" "${OUT}/inprocess" || fail "the secured run differs from the in-process run"
echo "ok   secured run complete, same results as in-process; a participant without a certificate saw nothing"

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
