#!/usr/bin/env bash
# The main job: a lockstep coverage run with the world simulator, one agent process per UAV and
# the monitor, all over DDS on this machine. Sets up (packages, build) first if needed.
#
# Usage: deploy/demo.sh [--approach rb] [--seed 1] [--agents 25] [--config FILE] [--out DIR] [--domain D]
#   --approach  rb | ldr-random | ldr-repulsive | pm | sons-bs | sons-rw
#   --seed      run seed (same seed => same result, bit for bit)
#   --agents    number of UAVs (default from the config: 25)
#   --config    scenario YAML (default: the paper's setup, deploy/configs/paper.yaml)
#   --out       run folder (default runs/<date-time>-<approach>-<seed>)
#   --domain    DDS domain (default: a free one picked at random)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${1:-}" in -h | --help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
"${root}/deploy/setup.sh"
SWARMSWEEP_SCRIPT_NAME=demo.sh exec "${root}/deploy/lib/dds_run.sh" "$@"
