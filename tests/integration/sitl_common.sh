# Shared set-up of the SITL scenarios (sourced after common.sh): finding the flight stacks, starting
# one SITL instance with deploy/sitl.sh (which also finds them: ARDUPILOT_SITL, PX4_SITL_DIR, as
# deploy/test.sh sets them, else ../shared/sitl/), the test ground station (tests/sitl/gcs.js) and an agent.
# A test whose flight stack is absent exits 77, which ctest reports as skipped; a broken one fails.
SITL_SCRIPT="${SITL_SCRIPT:-${here}/../../deploy/sitl.sh}"  # a test of this file may point it elsewhere
GCS_JS="${here}/../sitl/gcs.js"

# sitl_available PROFILE: deploy/sitl.sh finds that flight stack (0); it is absent, said why (1);
# any other outcome of --check (a broken flight stack or script) fails the test.
sitl_available() {
  local reason status=0
  reason="$("${SITL_SCRIPT}" --autopilot "$1" --check 2>&1)" || status=$?
  case "${status}" in
    0) return 0 ;;
    3) echo "SKIPPED: ${reason#sitl.sh: }"; return 1 ;;
    *) fail "deploy/sitl.sh --autopilot $1 --check failed with exit ${status}: ${reason}" ;;
  esac
}

# stop_sitl: stops every SITL this test started (deploy/sitl.sh stops its flight stacks on
# SIGTERM; whatever is left of its process group after 5 s is killed).
declare -a SITL_PIDS=()
stop_sitl() {
  local p
  for p in "${SITL_PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${SITL_PIDS[@]}"; do timeout 5 tail --pid="$p" -f /dev/null 2>/dev/null || true; done
  for p in "${SITL_PIDS[@]}"; do kill -KILL -- "-$p" 2>/dev/null || true; done
  SITL_PIDS=()
}
trap 'stop_sitl; stop_all' EXIT

# start_sitl PROFILE INSTANCE [sitl.sh args...]: sets SITL_URL (the agent's) and GCS_URL.
start_sitl() {
  local profile="$1" instance="$2"
  shift 2
  rm -rf "${OUT}/sitl-${profile}-${instance}"
  # In a process group of its own, so that stop_sitl can end the flight stack with it.
  setsid "${SITL_SCRIPT}" --autopilot "${profile}" --count 1 --first-instance "${instance}" --out "${OUT}/sitl-${profile}-${instance}" "$@" \
    > "${OUT}/logs/sitl-${profile}-${instance}.log" 2>&1 &
  SITL_PIDS+=($!)
  wait_for_log "${OUT}/sitl-${profile}-${instance}/urls.txt" "^${instance} " 10 || fail "deploy/sitl.sh did not start ${profile}"
  SITL_URL="$(awk -v i="${instance}" '$1 == i {print $2}' "${OUT}/sitl-${profile}-${instance}/urls.txt")"
  if [ "${profile}" = ardupilot ]; then GCS_URL="tcp://127.0.0.1:$((5762 + 10 * instance))"
  else GCS_URL="udpout://127.0.0.1:$((18570 + instance))"; fi
}

# start_gcs NAME [gcs.js args...]: the judge, logging to ${OUT}/NAME.gcs.jsonl; commands in ${OUT}/NAME.cmd.
start_gcs() {
  local name="$1"
  shift
  : > "${OUT}/${name}.cmd"
  node "${GCS_JS}" --connect "${GCS_URL}" --log "${OUT}/${name}.gcs.jsonl" --commands "${OUT}/${name}.cmd" "$@" \
    > "${OUT}/logs/${name}.gcs.log" 2>&1 &
  AGENT_PIDS+=($!)
}

# start_agent NAME PROFILE [agent args...]: an RB agent on the SITL; its pid in $agent_pid.
start_agent() {
  local name="$1" profile="$2"
  shift 2
  "$(bin_of agent)" --backend mavlink --mavlink "${SITL_URL}" --autopilot "${profile}" --approach rb --agents 1 --id 0 \
    --domain "${DOMAIN}" --log-file "${OUT}/logs/${name}.agent.log" "$@" > "${OUT}/${name}.agent.out" 2>&1 &
  agent_pid=$!
  AGENT_PIDS+=("${agent_pid}")
}

# The profile's control mode as the heartbeat shows it (custom_mode), and a hold mode for a takeover.
control_mode_of() { [ "$1" = ardupilot ] && echo 4 || echo $((6 << 16)); }
