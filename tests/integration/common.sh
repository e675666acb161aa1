# Shared set-up of the integration scenarios: sourced with the build directory as $1.
set -euo pipefail
BUILD_DIR="$(cd "$1" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "${here}/../../deploy/lib/launch.sh"
PYTHON=/usr/bin/python3
test_name="${TEST_NAME:-$(basename "$0" .sh)}"
OUT="${BUILD_DIR}/test-output/${test_name}"
rm -rf "${OUT}"
mkdir -p "${OUT}"
trap stop_all EXIT

fail() {
  echo "FAIL: $*" >&2
  for f in "${RUN_DIR:-/nonexistent}"/logs/*.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 5 "$f" >&2; }
  done
  exit 1
}

# json_field FILE EXPR: evaluates a Python expression over the JSON document `m`.
json_field() {
  "${PYTHON}" -c "import json,sys; m=json.load(open(sys.argv[1])); print($2)" "$1"
}

# expect_exit CODE WITHIN_S WHAT: waits for the agent ($agent_pid) to exit by itself with CODE.
expect_exit() {
  local status=0
  timeout "$2" tail --pid="${agent_pid}" -f /dev/null || fail "$3: the agent did not exit within $2 s"
  wait "${agent_pid}" || status=$?
  [ "${status}" = "$1" ] || fail "$3: the agent exited with ${status}, expected $1"
}
