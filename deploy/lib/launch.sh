# Bash functions that start one lockstep run's processes on this machine (sourced by
# deploy/demo.sh and the integration tests). Every process logs into "$RUN_DIR/logs".
#   BUILD_DIR  where the executables are (default: <repo>/build)
#   RUN_DIR    the run folder
#   DOMAIN     the DDS domain of the run

SWARMSWEEP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-${SWARMSWEEP_ROOT}/build}"
WORLD_PID=""
MONITOR_PID=""
declare -a AGENT_PIDS=()

bin_of() {
  case "$1" in
    worldsim) echo "${BUILD_DIR}/worldsim/worldsim" ;;
    agent) echo "${BUILD_DIR}/agent/agent" ;;
    monitor) echo "${BUILD_DIR}/monitor/monitor" ;;
    inproc_run) echo "${BUILD_DIR}/worldsim/inproc_run" ;;
    perception_publish) echo "${BUILD_DIR}/agent/perception_publish" ;;
    agent_replay) echo "${BUILD_DIR}/agent/agent_replay" ;;
    command_injector) echo "${BUILD_DIR}/tests/command_injector" ;;
  esac
}

# start_world ARGS...: the world simulator in the background.
start_world() {
  mkdir -p "${RUN_DIR}/logs"
  "$(bin_of worldsim)" --domain "${DOMAIN}" --log-file "${RUN_DIR}/logs/worldsim.log" "$@" \
    >/dev/null 2>"${RUN_DIR}/logs/worldsim.stderr" &
  WORLD_PID=$!
}

# start_agents N ARGS...: agents 0..N-1 in the background, one process each.
start_agents() {
  local n="$1"
  shift
  mkdir -p "${RUN_DIR}/logs"
  local id
  for ((id = 0; id < n; id++)); do
    "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" \
      --log-file "${RUN_DIR}/logs/agent_$(printf %02d "${id}").log" "$@" \
      >/dev/null 2>"${RUN_DIR}/logs/agent_$(printf %02d "${id}").stderr" &
    AGENT_PIDS[id]=$!
  done
}

# run_monitor ARGS...: the monitor in the foreground (it prints progress and the summary).
run_monitor() {
  mkdir -p "${RUN_DIR}/logs"
  "$(bin_of monitor)" --domain "${DOMAIN}" --out "${RUN_DIR}" --log-file "${RUN_DIR}/logs/monitor.log" "$@"
}

# stop_all: ends every process this run started (used on Ctrl-C and on exit).
stop_all() {
  local pids=("${AGENT_PIDS[@]}" ${WORLD_PID} ${MONITOR_PID})
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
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

# free_domain: a DDS domain unlikely to be used by another run on this machine.
free_domain() {
  echo $((100 + (RANDOM + $$) % 100))
}
