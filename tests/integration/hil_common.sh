# Shared part of the hardware-in-the-loop scenarios:
# a mixed run with deploy/hil.sh, ArduCopter SITL vehicles among simulated UAVs, and a ground
# station of the test's own on each SITL vehicle (tests/sitl/gcs.js) that records the autopilot's
# own telemetry. SITL boots at 10 times the wall clock; the ground station sets SIM_SPEEDUP back
# to 1 at 32 s of the autopilot's time, before its EKF lets it arm.
# Sourced first by a scenario run as `SCRIPT BUILD_DIR DOMAIN`: skips it (exit 77) without ArduCopter SITL.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
source "${here}/sitl_common.sh"
sitl_available ardupilot || exit 77
DOMAIN="$2"
RUN_DIR="${OUT}/run"

# run_hil CONFIG INSTANCE REAL_IDS [hil.sh args...]: runs deploy/hil.sh to the end into ${RUN_DIR};
# the ground station of real agent REAL_IDS[k] logs to ${OUT}/gcs_<id>.jsonl.
run_hil() {
  local config="$1" instance="$2" ids="$3"
  shift 3
  local -a gcs=()
  local k=0 id
  for id in ${ids//,/ }; do
    node "${GCS_JS}" --connect "tcp://127.0.0.1:$((5762 + 10 * (instance + k)))" --log "${OUT}/gcs_${id}.jsonl" \
      --speedup-until-boot-s 32 > "${OUT}/gcs_${id}.log" 2>&1 &
    gcs+=($!)
    k=$((k + 1))
  done
  local status=0
  BUILD_DIR="${BUILD_DIR}" bash "${here}/../../deploy/hil.sh" --sitl "${k}" --real-ids "${ids}" --config "${config}" \
    --out "${RUN_DIR}" --domain "${DOMAIN}" --first-instance "${instance}" --no-setup --no-http \
    --sitl-arg --speedup --sitl-arg 10 "$@" > "${OUT}/hil.out" 2>&1 || status=$?
  sleep 1
  kill "${gcs[@]}" 2>/dev/null || true
  wait "${gcs[@]}" 2>/dev/null || true
  cat "${OUT}/hil.out"
  ((status == 0)) || fail "deploy/hil.sh exited with ${status}"
}

# The run folder of a mixed run is complete.
check_run_folder() {
  local f
  for f in metrics.json visits.csv coverage.csv recording.bin.gz tracks.csv heatmap.png coverage.png scenario.yaml; do
    [ -s "${RUN_DIR}/${f}" ] || fail "the run folder has no ${f}"
  done
}
