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
cd "${root}/build"
ctest --output-on-failure --timeout 600 -j "$(nproc)" "${args[@]}" "$@"
