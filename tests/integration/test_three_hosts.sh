#!/usr/bin/env bash
# test_three_hosts.sh BUILD_DIR
# Three emulated hosts (network namespaces, veth links, shared memory and data sharing off, so that
# all traffic crosses the links): the world, the monitor and a Fast DDS discovery server on one,
# 13 and 12 agents on the two others. A lockstep RB run completes with the same results as the
# in-process run of the same seed (discovery through ROS_DISCOVERY_SERVER). Then again, with the
# discovery server in a profile from deploy/dds/make_discovery_profile.sh instead, and with the
# second agent host's link cut mid-run: its agents are declared failed and the run completes.
source "$(dirname "$0")/common.sh"
source "${here}/netns_hosts.sh"
make_hosts world hosta hostb
discovery_server_on world
server="${ROS_DISCOVERY_SERVER}"

# run NAME SEED [CUT_AFTER_STEP]: one lockstep run across the hosts into ${OUT}/NAME.
run() {
  local name="$1" seed="$2" cut="${3:-}"
  RUN_DIR="${OUT}/${name}"
  mkdir -p "${RUN_DIR}/logs"
  local scenario=(--seed "${seed}" --approach rb --domain 3)
  on world "$(bin_of worldsim)" "${scenario[@]}" --log-file "${RUN_DIR}/logs/worldsim.log" > /dev/null 2>&1 &
  WORLD_PID=$!
  local id host
  for ((id = 0; id < 25; id++)); do
    host=hosta
    ((id >= 13)) && host=hostb
    on "${host}" "$(bin_of agent)" --id "${id}" "${scenario[@]}" --log-file "${RUN_DIR}/logs/agent_$(printf %02d "${id}").log" \
      > /dev/null 2>&1 &
    AGENT_PIDS+=($!)
  done
  if [ -n "${cut}" ]; then
    ( wait_for_log "${RUN_DIR}/logs/worldsim.log" "step  *${cut} " 120 && cut_link hostb && echo "cut hostb at step ${cut}" ) \
      > "${RUN_DIR}/cut.out" 2>&1 &
  fi
  on world "$(bin_of monitor)" --domain 3 --out "${RUN_DIR}" --no-plots --timeout-s 240 \
    --log-file "${RUN_DIR}/logs/monitor.log" > "${RUN_DIR}/monitor.out" 2>&1 || fail "${name}: the monitor failed"
  wait "${WORLD_PID}" || true
}

run split 3
[ "$(json_field "${OUT}/split/metrics.json" 'm["completed"]')" = "True" ] || fail "the split run did not complete"
[ "$(json_field "${OUT}/split/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed in the split run"
"$(bin_of inproc_run)" --seed 3 --approach rb --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${OUT}/split" "${OUT}/inprocess" || fail "the three-host run differs from the in-process run"
echo "ok   25 agents on two emulated hosts: same results as in one process"

"${here}/../../deploy/dds/make_discovery_profile.sh" "${server}" --out "${OUT}/discovery_client.xml"
unset ROS_DISCOVERY_SERVER
export SWARMSWEEP_DDS_PROFILE="${OUT}/discovery_client.xml"
run cut 3 1000
grep -q "cut hostb" "${OUT}/cut/cut.out" || fail "the link was never cut"
[ "$(json_field "${OUT}/cut/metrics.json" 'm["completed"]')" = "True" ] || fail "the run with a cut link did not complete"
failed=$(json_field "${OUT}/cut/metrics.json" 'sorted(f["id"] for f in m["failed_agents"])')
[ "${failed}" = "$(python3 -c 'print(list(range(13, 25)))')" ] || fail "expected agents 13-24 failed, got ${failed}"
echo "ok   discovery from a profile file; cutting host b's link mid-run: agents 13-24 declared failed, the run completed with 13"
echo "PASS"
