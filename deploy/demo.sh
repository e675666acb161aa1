#!/usr/bin/env bash
# The main job: a lockstep coverage run with the world simulator, one agent process per UAV and
# the monitor, all over DDS on this machine. Sets up (packages, build) first if needed.
#
# Usage: deploy/demo.sh [--approach rb] [--seed 1] [--agents 25] [--config FILE] [--out DIR] [--domain D]
#   --approach  rb | ldr-random | ldr-repulsive | pm   (sons-bs and sons-rw are not built yet)
#   --seed      run seed (same seed => same result, bit for bit)
#   --agents    number of UAVs (default from the config: 25)
#   --config    scenario YAML (default: the paper's setup, deploy/configs/paper.yaml)
#   --out       run folder (default runs/<date-time>-<approach>-<seed>)
#   --domain    DDS domain (default: a free one picked at random)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/launch.sh"

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
approach="" seed="" agents="" config="${root}/deploy/configs/paper.yaml" out="" domain=""
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --approach) approach="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    *) echo "demo.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -r "${config}" ] || { echo "demo.sh: cannot read the config '${config}'" >&2; exit 2; }

"${root}/deploy/setup.sh"

scenario=(--config "${config}")
[ -n "${approach}" ] && scenario+=(--approach "${approach}")
[ -n "${seed}" ] && scenario+=(--seed "${seed}")
[ -n "${agents}" ] && scenario+=(--agents "${agents}")
# Ask the world to check the scenario and say how many agents it expects, before launching anything.
n_agents=$("$(bin_of worldsim)" "${scenario[@]}" --print agents) || exit 2
approach_name=$("$(bin_of worldsim)" "${scenario[@]}" --print approach)
seed_value=$("$(bin_of worldsim)" "${scenario[@]}" --print seed)

DOMAIN="${domain:-$(free_domain)}"
RUN_DIR="${out:-${root}/runs/$(date +%Y%m%d-%H%M%S)-${approach_name}-${seed_value}}"
mkdir -p "${RUN_DIR}/logs"
cp "${config}" "${RUN_DIR}/scenario.yaml"
trap 'echo; echo "demo.sh: stopping"; stop_all; exit 130' INT TERM

echo "demo: ${approach_name}, ${n_agents} agent processes, seed ${seed_value}, DDS domain ${DOMAIN}"
echo "demo: run folder ${RUN_DIR}"
start_world "${scenario[@]}"
start_agents "${n_agents}" "${scenario[@]}"
status=0
run_monitor || status=$?
wait "${WORLD_PID}" || true
wait || true
if ((status != 0)); then
  echo "demo.sh: the monitor failed (exit ${status}); logs in ${RUN_DIR}/logs" >&2
  exit "${status}"
fi
echo "demo: heatmap ${RUN_DIR}/heatmap.png, metrics ${RUN_DIR}/metrics.json"
