#!/usr/bin/env bash
# test_launch_manifest.sh BUILD_DIR
# deploy/launch starts a whole run from a swarm manifest on three emulated hosts (network
# namespaces reached through a command prefix, as ssh would reach real ones): the run completes
# with the in-process results; and Ctrl-C stops every process it started, on every host.
source "$(dirname "$0")/common.sh"
source "${here}/netns_hosts.sh"
make_hosts world hosta hostb
root="$(cd "${here}/../.." && pwd)"

manifest() {
  cat <<YAML
scenario: deploy/configs/paper.yaml
approach: rb
seed: 5
domain: 4
discovery_server: world:11811
dds_profile: deploy/dds/udp_only.xml
shared_memory: false
hosts:
  world: {prefix: [ip, netns, exec, ${NS_PREFIX}-world], address: ${NS_ADDR[world]}}
  hosta: {prefix: [ip, netns, exec, ${NS_PREFIX}-hosta], address: ${NS_ADDR[hosta]}}
  hostb: {prefix: [ip, netns, exec, ${NS_PREFIX}-hostb], address: ${NS_ADDR[hostb]}}
world: world
monitor: world
agents: {hosta: "0-11", hostb: "12-24"}
YAML
}
manifest > "${OUT}/swarm.yaml"

"${root}/deploy/launch" "${OUT}/swarm.yaml" --build-dir "${BUILD_DIR}" --out "${OUT}/run" > "${OUT}/launch.out" 2>&1 \
  || fail "deploy/launch failed: $(tail -3 "${OUT}/launch.out")"
RUN_DIR="${OUT}/run"
[ "$(json_field "${OUT}/run/metrics.json" 'm["completed"]')" = "True" ] || fail "the launched run did not complete"
"$(bin_of inproc_run)" --seed 5 --approach rb --quiet --no-plots --out "${OUT}/inprocess" > /dev/null || fail "inproc_run failed"
"${PYTHON}" "${here}/compare_runs.py" "${OUT}/run" "${OUT}/inprocess" || fail "the launched run differs from the in-process run"
for h in world hosta hostb; do
  [ -z "$(ip netns pids "${NS_PREFIX}-${h}")" ] || fail "processes left on ${h} after the run"
done
echo "ok   a manifest run over three hosts completed with the in-process results, nothing left running"

"${root}/deploy/launch" "${OUT}/swarm.yaml" --build-dir "${BUILD_DIR}" --out "${OUT}/interrupted" > "${OUT}/interrupted.out" 2>&1 &
launch_pid=$!
wait_for_log "${OUT}/interrupted/logs/worldsim.log" "lockstep starts" 60 || fail "the second run never started"
kill -INT "${launch_pid}"
status=0
wait "${launch_pid}" || status=$?
[ "${status}" = 130 ] || fail "an interrupted launch exited with ${status}, expected 130"
sleep 1
for h in world hosta hostb; do
  [ -z "$(ip netns pids "${NS_PREFIX}-${h}")" ] || fail "processes left on ${h} after Ctrl-C: $(ip netns pids "${NS_PREFIX}-${h}" | xargs -r ps -o comm= -p | sort | uniq -c | tr '\n' ' ')"
done
echo "ok   Ctrl-C stopped every process on every host"
echo "PASS"
