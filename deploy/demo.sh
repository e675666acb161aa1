#!/usr/bin/env bash
# The main job: a lockstep coverage run with the world simulator, one agent process per UAV and
# the monitor, all over DDS on this machine. Sets up (packages, build) first if needed.
#
# Usage: deploy/demo.sh [--approach rb] [--seed 1] [--agents 25] [--config FILE] [--out DIR] [--domain D]
#   --approach  rb | ldr-random | ldr-repulsive | pm | sons-bs | sons-rw | sons-arw (beyond the paper)
#   --seed      run seed (same seed => same result, bit for bit)
#   --agents    number of UAVs (default from the config: 25)
#   --config    scenario YAML (default: the paper's setup, deploy/configs/paper.yaml)
#   --out       run folder (default runs/<date-time>-<approach>-<seed>)
#   --domain    DDS domain (default: a free one picked at random)
#   --http PORT the live web view's port (default 8080, or any free port if 8080 is taken)
#   --no-http   no web view
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case " $* " in *" -h "* | *" --help "*) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
args=() http=yes
for a in "$@"; do
  case "${a}" in
    --no-http) http=no ;;
    --http) http=given; args+=("${a}") ;;
    *) args+=("${a}") ;;
  esac
done
# Bad options are refused before the set-up, which can take minutes.
SWARMSWEEP_SCRIPT_NAME=demo.sh "${root}/deploy/lib/dds_run.sh" --check-only "${args[@]}"
if [ "${http}" = yes ]; then
  port=8080
  (exec 3<> /dev/tcp/127.0.0.1/8080) 2> /dev/null && port=0  # 8080 is taken: any free port
  args+=(--http "${port}")
fi
"${root}/deploy/setup.sh"
bash "${root}/deploy/lib/shm_clean.sh" --quiet || true  # Fast DDS files left in /dev/shm by killed processes
SWARMSWEEP_SCRIPT_NAME=demo.sh exec "${root}/deploy/lib/dds_run.sh" "${args[@]}"
