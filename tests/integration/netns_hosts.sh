# Emulated hosts for the multi-machine tests, sourced after common.sh: network namespaces joined
# by veth links to a bridge in a switch namespace, 10.77.0.0/24. Needs root; cleans up on exit.
#   make_hosts NAME...     creates one namespace per NAME (addresses 10.77.0.1, .2, ...)
#   on NAME CMD...         runs CMD in that host
#   cut_link NAME          takes that host's link down (at the switch)
#   discovery_server_on NAME  a Fast DDS discovery server on that host, port 11811, for every
#                          process started after it (ROS_DISCOVERY_SERVER), over UDP only
NS_PREFIX="ss$$"
declare -a NS_HOSTS=()
declare -A NS_ADDR=()

netns_cleanup() {
  local h
  for h in "${NS_HOSTS[@]}" sw; do ip netns pids "${NS_PREFIX}-${h}" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true; done
  for h in "${NS_HOSTS[@]}" sw; do ip netns del "${NS_PREFIX}-${h}" 2>/dev/null || true; done
}

make_hosts() {
  [ "$(id -u)" = 0 ] || fail "the multi-machine tests need root (network namespaces)"
  trap 'stop_all; netns_cleanup' EXIT
  ip netns add "${NS_PREFIX}-sw" || fail "cannot create a network namespace"
  ip -n "${NS_PREFIX}-sw" link add br0 type bridge
  ip -n "${NS_PREFIX}-sw" link set br0 up
  local i=1 h
  for h in "$@"; do
    NS_HOSTS+=("${h}")
    NS_ADDR[${h}]="10.77.0.${i}"
    ip netns add "${NS_PREFIX}-${h}"
    ip link add "${NS_PREFIX}${i}h" netns "${NS_PREFIX}-${h}" type veth peer name "${NS_PREFIX}${i}s" netns "${NS_PREFIX}-sw"
    ip -n "${NS_PREFIX}-${h}" link set lo up
    ip -n "${NS_PREFIX}-${h}" link set "${NS_PREFIX}${i}h" name eth0
    ip -n "${NS_PREFIX}-${h}" addr add "10.77.0.${i}/24" dev eth0
    # No multicast on the links, as on many lab networks (the bridge floods none either): discovery
    # must go through the server. Without ROS_DISCOVERY_SERVER the run fails (checked by hand).
    ip -n "${NS_PREFIX}-${h}" link set eth0 multicast off
    ip -n "${NS_PREFIX}-${h}" link set eth0 up
    ip -n "${NS_PREFIX}-sw" link set "${NS_PREFIX}${i}s" master br0
    bridge -n "${NS_PREFIX}-sw" link set dev "${NS_PREFIX}${i}s" mcast_flood off
    ip -n "${NS_PREFIX}-sw" link set "${NS_PREFIX}${i}s" up
    i=$((i + 1))
  done
}

on() {
  local h="$1"
  shift
  ip netns exec "${NS_PREFIX}-${h}" "$@"
}

cut_link() {
  local i=1 h
  for h in "${NS_HOSTS[@]}"; do
    [ "${h}" = "$1" ] && ip -n "${NS_PREFIX}-sw" link set "${NS_PREFIX}${i}s" down
    i=$((i + 1))
  done
}

discovery_server_on() {
  export ROS_DISCOVERY_SERVER="${NS_ADDR[$1]}:11811"
  export SWARMSWEEP_DDS_PROFILE="${here}/../../deploy/dds/udp_only.xml"
  on "$1" fastdds discovery -i 0 -l "${NS_ADDR[$1]}" -p 11811 > "${OUT}/discovery.out" 2>&1 &
  AGENT_PIDS+=($!)
  sleep 1
}
