#!/usr/bin/env bash
# Lockstep throughput: steps per second with one agent process per UAV over DDS, and with the
# in-process runner, on this machine. Prints figures; never fails on a slow machine.
# Usage: deploy/bench.sh [--agents 25] [--repeat 3] [--sim-s 400]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/launch.sh"
agents=25 repeat=3 sim_s=400
while (($#)); do
  case "$1" in
    -h | --help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --agents) agents="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --sim-s) sim_s="$2"; shift 2 ;;
    *) echo "bench.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
"${root}/deploy/setup.sh" >/dev/null
work="$(mktemp -d)"
trap 'stop_all; rm -rf "${work}"' EXIT
config="${work}/bench.yaml"
printf 'agents: %s\nworld:\n  max_time_s: %s\nlockstep:\n  linger_s: 0\n' "${agents}" "${sim_s}" > "${config}"

inproc=$("$(bin_of inproc_run)" --config "${config}" --quiet --out "${work}/inproc" | head -n 1)
ips=$(/usr/bin/python3 -c "import json;print(round(json.load(open('${work}/inproc/metrics.json'))['timing']['steps_per_s']))")
echo "in-process runner, ${agents} UAVs: ${ips} steps/s"

rates=()
for ((r = 1; r <= repeat; r++)); do
  RUN_DIR="${work}/dds${r}"
  DOMAIN=$(free_domain)
  start_world --config "${config}"
  start_agents "${agents}" --config "${config}"
  wait "${WORLD_PID}"
  wait
  line=$(grep -h 'lockstep: ' "${RUN_DIR}/logs/worldsim.log" | tail -n 1)
  rate=$(sed -E 's/.* = ([0-9]+) steps\/s.*/\1/' <<<"${line}")
  rates+=("${rate}")
  echo "lockstep over DDS, ${agents} agent processes, run ${r}: ${line#*lockstep: }"
done
median=$(printf '%s\n' "${rates[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
echo "lockstep over DDS, ${agents} agent processes: median ${median} steps/s over ${repeat} runs ($(nproc) cores)"
