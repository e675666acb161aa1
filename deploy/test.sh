#!/usr/bin/env bash
# Sets up (packages, build), then runs the GoogleTest suites and integration scenarios via ctest.
# Usage: deploy/test.sh [--unit] [extra ctest arguments]
#   --unit   skip the multi-process scenarios (ctest label "integration")
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
args=()
if [ "${1:-}" = "--unit" ]; then
  args+=(-LE integration)
  shift
fi
"${root}/deploy/setup.sh" --tests
# The real flight stacks of the SITL tests: the copies in ../shared/sitl/ unless given.
shared_sitl="${root}/../shared/sitl"
if [ -d "${shared_sitl}" ]; then
  export ARDUPILOT_SITL="${ARDUPILOT_SITL:-${shared_sitl}/arducopter}"
  export PX4_SITL_DIR="${PX4_SITL_DIR:-${shared_sitl}/px4}"
fi
echo "test.sh: SITL flight stacks: ArduCopter ${ARDUPILOT_SITL:-none}, PX4 ${PX4_SITL_DIR:-none} (none: those tests are skipped)"
bash "${root}/deploy/lib/shm_clean.sh" --quiet || true  # Fast DDS files left in /dev/shm by killed processes
cd "${root}/build"
# Every CPU-bound test takes two slots and the heavy scenarios run one at a time (tests/CMakeLists.txt),
# so on 2 cores the 5 slots hold a heavy scenario beside one unit test and one wall-clock flight, or
# beside three flights, which mostly wait.
ctest --output-on-failure --timeout 600 -j "$(($(nproc) + 3))" "${args[@]}" "$@"
