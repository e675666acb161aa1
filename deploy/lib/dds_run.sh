#!/usr/bin/env bash
# One lockstep coverage run over DDS on this machine: the world simulator, one agent process per
# UAV and the monitor (used by deploy/demo.sh and deploy/experiment.sh; needs a built tree).
#
# Usage: deploy/lib/dds_run.sh [--approach rb] [--seed 1] [--agents 25] [--config FILE] [--out DIR]
#                              [--domain D] [--http PORT] [--no-plots] [--quiet]
#   --approach  rb | ldr-random | ldr-repulsive | pm | sons-bs | sons-rw | sons-arw (beyond the paper)
#   --seed      run seed (same seed => same result, bit for bit)
#   --agents    number of UAVs (default from the config: 25)
#   --config    scenario YAML (default: the paper's setup, deploy/configs/paper.yaml)
#   --out       run folder (default runs/<date-time>-<approach>-<seed>)
#   --domain    DDS domain (default: a free one picked at random)
#   --http      serve the live web view on this port (0 = any free port); the URL is printed
#   --no-plots  write the data files of the run folder, not its PNGs
#   --quiet     only the summary line, no progress
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
source "${root}/deploy/lib/launch.sh"
me="${SWARMSWEEP_SCRIPT_NAME:-dds_run.sh}"

usage() { sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
approach="" seed="" agents="" config="${root}/deploy/configs/paper.yaml" out="" domain=""
monitor_args=()
world_args=()
quiet=0 check_only=0 http=""
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --check-only) check_only=1; shift ;;  # demo.sh: check the options before it sets up
    --approach | --seed | --agents | --config | --out | --domain | --http)
      (($# >= 2)) || { echo "${me}: $1 needs a value (see --help)" >&2; exit 2; } ;;&
    --approach) approach="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --http) http="$2"; shift 2 ;;
    --no-plots) world_args+=(--no-plots); shift ;;
    --quiet) quiet=1; monitor_args+=(--every-s 1e9); shift ;;
    *) echo "${me}: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -r "${config}" ] || { echo "${me}: cannot read the config '${config}'" >&2; exit 2; }
[ -z "${domain}" ] || whole_in "${domain}" 232 || { echo "${me}: --domain: expected 0..232, got '${domain}'" >&2; exit 2; }
[ -z "${http}" ] || whole_in "${http}" 65535 || { echo "${me}: --http: expected a port 0..65535, got '${http}'" >&2; exit 2; }
[ -z "${domain}" ] || domain=$((10#${domain}))  # 08 is 8, not a bad octal number
[ -z "${http}" ] || monitor_args+=(--http "$((10#${http}))" --http-linger-s "${SWARMSWEEP_HTTP_LINGER_S:-5}")
((check_only)) && exit 0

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
trap 'echo; echo "${me}: stopping"; stop_all; exit 130' INT TERM

((quiet)) || echo "${me}: ${approach_name}, ${n_agents} agent processes, seed ${seed_value}, DDS domain ${DOMAIN}"
((quiet)) || echo "${me}: run folder ${RUN_DIR}"
# The world writes the run folder itself, so that the run outlives its monitor; the monitor, which
# would write the same files, leaves the plots to it.
start_world "${scenario[@]}" --out "${RUN_DIR}" "${world_args[@]}"
start_agents "${n_agents}" "${scenario[@]}"
monitor_status=0
run_monitor --no-plots "${monitor_args[@]}" || monitor_status=$?
world_status=0
wait "${WORLD_PID}" || world_status=$?
wait_agents || true
if ((world_status != 0)); then
  echo "${me}: the world simulator failed (exit ${world_status}): $(tail -n 1 "${RUN_DIR}/logs/worldsim.stderr" 2>/dev/null); logs in ${RUN_DIR}/logs" >&2
  exit 1
fi
if ((monitor_status != 0)); then
  echo "${me}: the monitor failed (exit ${monitor_status}), but the world wrote the run folder; logs in ${RUN_DIR}/logs" >&2
fi
((quiet)) || echo "${me}: heatmap ${RUN_DIR}/heatmap.png, metrics ${RUN_DIR}/metrics.json"
