# Bash functions that start one lockstep run's processes on this machine (sourced by
# deploy/demo.sh and the integration tests). Every process logs into "$RUN_DIR/logs".
#   BUILD_DIR  where the executables are (default: <repo>/build)
#   RUN_DIR    the run folder
#   DOMAIN     the DDS domain of the run
#   SWARMSWEEP_DISCOVERY  server (default): the run's processes find each other through a Fast DDS
#              discovery server of its own, on loopback port 11811 + DOMAIN; simple: multicast
#              discovery (it never converged here with 100 agents). A run whose SWARMSWEEP_DDS_PROFILE
#              is already set (another machine's server, DDS Security) keeps its profile.

SWARMSWEEP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-${SWARMSWEEP_ROOT}/build}"
WORLD_PID=""
MONITOR_PID=""
DISCOVERY_PID=""
DISCOVERY_PROFILE=""
declare -a AGENT_PIDS=()

bin_of() {
  case "$1" in
    worldsim) echo "${BUILD_DIR}/worldsim/worldsim" ;;
    agent) echo "${BUILD_DIR}/agent/agent" ;;
    monitor) echo "${BUILD_DIR}/monitor/monitor" ;;
    inproc_run) echo "${BUILD_DIR}/worldsim/inproc_run" ;;
    pipe_floor) echo "${BUILD_DIR}/worldsim/pipe_floor" ;;
    perception_publish) echo "${BUILD_DIR}/agent/perception_publish" ;;
    agent_replay) echo "${BUILD_DIR}/agent/agent_replay" ;;
    command_injector) echo "${BUILD_DIR}/tests/command_injector" ;;
  esac
}

# start_discovery: this run's discovery server, once, and its client profile for every process
# started after it (exported). start_world and start_agents call it.
start_discovery() {
  [ -z "${DISCOVERY_PID}" ] || return 0
  [ "${SWARMSWEEP_DISCOVERY:-server}" = server ] || return 0
  [ -z "${SWARMSWEEP_DDS_PROFILE:-}" ] || return 0
  mkdir -p "${RUN_DIR}/logs"
  local port=$((11811 + DOMAIN)) tools="${SWARMSWEEP_ROOT}/deploy/dds/make_discovery_profile.sh"
  # A server that cannot bind its port says so only in its log, and the run would wait for ever.
  if ss -Hlun "sport = :${port}" 2>/dev/null | grep -q .; then
    echo "launch: UDP port ${port}, the discovery server's (11811 + domain ${DOMAIN}), is in use: pick another --domain" >&2
    return 1
  fi
  bash "${tools}" "127.0.0.1:${port}" --server --out "${RUN_DIR}/logs/discovery_server.xml"
  bash "${tools}" "127.0.0.1:${port}" --out "${RUN_DIR}/logs/discovery_client.xml"
  fast-discovery-server -x "${RUN_DIR}/logs/discovery_server.xml" -i 0 -l 127.0.0.1 -p "${port}" \
    >"${RUN_DIR}/logs/discovery_server.log" 2>&1 &
  DISCOVERY_PID=$!
  export SWARMSWEEP_DDS_PROFILE="${RUN_DIR}/logs/discovery_client.xml"
  DISCOVERY_PROFILE="${SWARMSWEEP_DDS_PROFILE}"
}

# start_world ARGS...: the world simulator in the background.
start_world() {
  start_discovery
  mkdir -p "${RUN_DIR}/logs"
  "$(bin_of worldsim)" --domain "${DOMAIN}" --log-file "${RUN_DIR}/logs/worldsim.log" "$@" \
    >/dev/null 2>"${RUN_DIR}/logs/worldsim.stderr" &
  WORLD_PID=$!
}

# start_agents N ARGS...: agents 0..N-1 in the background, one process each.
start_agents() {
  local n="$1"
  shift
  start_discovery
  mkdir -p "${RUN_DIR}/logs"
  local id batch="${SWARMSWEEP_START_BATCH:-25}"
  for ((id = 0; id < n; id++)); do
    # A discovery server flooded by hundreds of new clients at once dropped datagrams and fell
    # behind; in batches it keeps up.
    ((id == 0 || id % batch != 0)) || sleep "${SWARMSWEEP_START_BATCH_GAP_S:-1}"
    "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" \
      --log-file "${RUN_DIR}/logs/agent_$(printf %02d "${id}").log" "$@" \
      >/dev/null 2>"${RUN_DIR}/logs/agent_$(printf %02d "${id}").stderr" &
    AGENT_PIDS[id]=$!
  done
}

# wait_agents: waits until every agent has exited, then ends the discovery server.
wait_agents() {
  local p status=0
  for p in "${AGENT_PIDS[@]}"; do wait "${p}" 2>/dev/null || status=$?; done
  stop_discovery
  return "${status}"
}

# run_monitor ARGS...: the monitor in the foreground (it prints progress and the summary).
run_monitor() {
  mkdir -p "${RUN_DIR}/logs"
  "$(bin_of monitor)" --domain "${DOMAIN}" --out "${RUN_DIR}" --log-file "${RUN_DIR}/logs/monitor.log" "$@"
}

# stop_all: ends every process this run started (used on Ctrl-C and on exit), the discovery
# server last.
stop_all() {
  local pids=("${AGENT_PIDS[@]}" ${WORLD_PID} ${MONITOR_PID})
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  stop_discovery
  wait 2>/dev/null || true
}

# stop_discovery: ends this run's discovery server (after the run: the others need it to leave).
stop_discovery() {
  [ -n "${DISCOVERY_PID}" ] || return 0
  kill -TERM "${DISCOVERY_PID}" 2>/dev/null || true
  wait "${DISCOVERY_PID}" 2>/dev/null || true
  DISCOVERY_PID=""
  # The next run (bench.sh runs several) gets a server, and a profile, of its own.
  [ "${SWARMSWEEP_DDS_PROFILE:-}" != "${DISCOVERY_PROFILE}" ] || unset SWARMSWEEP_DDS_PROFILE
  DISCOVERY_PROFILE=""
}

# wait_for_log FILE PATTERN TIMEOUT_S: waits until FILE contains PATTERN; fails on timeout.
wait_for_log() {
  local file="$1" pattern="$2" timeout="$3" waited=0
  until grep -q "${pattern}" "${file}" 2>/dev/null; do
    sleep 0.1
    waited=$((waited + 1))
    if ((waited > timeout * 10)); then
      echo "timed out after ${timeout} s waiting for '${pattern}' in ${file}" >&2
      return 1
    fi
  done
}

# whole_in VALUE MAX: VALUE is a whole number 0..MAX, read as decimal (08 is 8).
whole_in() { [[ "$1" =~ ^[0-9]{1,5}$ ]] && ((10#$1 <= $2)); }

# free_domain: a DDS domain unlikely to be used by another run on this machine.
free_domain() {
  echo $((100 + (RANDOM + $$) % 100))
}
