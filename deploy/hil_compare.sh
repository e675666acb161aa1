#!/usr/bin/env bash
# What a real autopilot changes: mixed runs with K ArduCopter SITL vehicles among simulated UAVs,
# their coverage metrics and tracks against all-simulated runs, and the CPU of each SITL vehicle
# (see --help). Sets up (packages, build) first if needed; a finished run is not run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/check_and_set_up.sh"
check_and_set_up "${root}/deploy/experiment/hil_compare.py" "$@"
exec /usr/bin/python3 "${root}/deploy/experiment/hil_compare.py" "$@"
