#!/usr/bin/env bash
# Benchmark: lockstep steps per second with one agent process per UAV over DDS, against the OS
# floors measured in the same run (plain pipes; loopback UDP datagrams of the lockstep's own sizes,
# the floor of DDS's transport), and the in-process runner, at several swarm sizes.
# The arena and start strip grow with the swarm (deploy/lib/scaled_scenario.py). Prints a table,
# writes the figures as JSON and a log-log PNG. Never fails on a slow machine.
# Usage: deploy/bench.sh [--agents 25,50,100,200] [--inprocess 25,100,1000,4000] [--repeat 3]
#                        [--transports dds,local] [--steps 2000] [--json FILE] [--png FILE] [--no-setup]
#   (the raw measurements go to FILE's .jsonl beside it as they are made)
#   --agents     swarm sizes of one process per agent (default 25; "" for none)
#   --transports how their steps travel, lockstep.transport (default dds,local: both, alternating)
#   --inprocess  in-process swarm sizes, RB (default 25,100,1000; "" for none); at 25 also RB with
#                its recording and SoNS-RW
#   --repeat     runs per size, DDS and in-process, median reported (default 3)
#   --steps      lockstep steps per run (default 2000)
#   --json, --png  outputs (default runs/bench-<date-time>.json and .png)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/launch.sh"
py=/usr/bin/python3  # Debian's, which has Debian's matplotlib (a python3 earlier on PATH may not)
agents="25" inprocess="25,100,1000" repeat=3 steps=2000 json="" png="" setup=yes transports="dds,local"
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --agents | --inprocess | --repeat | --steps | --transports | --json | --png)
      (($# >= 2)) || { echo "bench.sh: $1 needs a value (see --help)" >&2; exit 2; } ;;&
    --agents) agents="${2-}"; shift 2 ;;
    --inprocess) inprocess="${2-}"; shift 2 ;;
    --repeat) repeat="${2-}"; shift 2 ;;
    --steps) steps="${2-}"; shift 2 ;;
    --transports) transports="${2-}"; shift 2 ;;
    --json) json="${2-}"; shift 2 ;;
    --png) png="${2-}"; shift 2 ;;
    --no-setup) setup=no; shift ;;
    *) echo "bench.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
sizes_ok() { [[ -z "$1" || "$1" =~ ^[1-9][0-9]*(,[1-9][0-9]*)*$ ]]; }
sizes_ok "${agents}" || { echo "bench.sh: --agents needs a comma-separated list of sizes, got '${agents}'" >&2; exit 2; }
sizes_ok "${inprocess}" || { echo "bench.sh: --inprocess needs a comma-separated list of sizes, got '${inprocess}'" >&2; exit 2; }
[[ "${transports}" =~ ^(dds|local)(,(dds|local))*$ ]] || { echo "bench.sh: --transports needs a comma-separated list of dds and local, got '${transports}'" >&2; exit 2; }
[[ "${repeat}" =~ ^[1-9][0-9]*$ ]] || { echo "bench.sh: --repeat needs a positive integer" >&2; exit 2; }
[[ "${steps}" =~ ^[1-9][0-9]*$ ]] || { echo "bench.sh: --steps needs a positive integer" >&2; exit 2; }
[ -n "${agents}${inprocess}" ] || { echo "bench.sh: nothing to measure: --agents and --inprocess are both empty" >&2; exit 2; }
for f in "${json}" "${png}"; do
  [ -z "${f}" ] || [ ! -d "${f}" ] || { echo "bench.sh: --json and --png need file names, got the folder '${f}'" >&2; exit 2; }
done
stamp="$(date +%Y%m%d-%H%M%S)"
json="${json:-${root}/runs/bench-${stamp}.json}"
png="${png:-${json%.json}.png}"
mkdir -p "$(dirname "${json}")" "$(dirname "${png}")"
[ "${setup}" = no ] || "${root}/deploy/setup.sh" >/dev/null
work="$(mktemp -d)"
trap 'stop_all; rm -rf "${work}"' EXIT
trap 'echo; echo "bench.sh: interrupted"; exit 130' INT TERM
figures="${json%.json}.jsonl"  # every measurement as it is made, kept even if the report fails
: > "${figures}"
sim_s=$(awk -v s="${steps}" 'BEGIN { print s / 10 }')  # the paper's 10 Hz control
# A step's datagrams over DDS: the samples' serialised bytes plus 132 of RTPS (header, timestamp,
# data submessage; strace of a 25-agent run on 2026-12-22: 8056 and 448 bytes).
step_datagram="" answer_datagram=""
if [ -n "${agents}" ] && sizes=$("$(bin_of worldsim)" --print step-bytes) &&
  read -r sensor_bytes command_bytes <<<"${sizes}" && [[ "${sensor_bytes}" =~ ^[0-9]+$ && "${command_bytes}" =~ ^[0-9]+$ ]]; then
  step_datagram=$((sensor_bytes + 132)) answer_datagram=$((command_bytes + 132))
elif [ -n "${agents}" ]; then
  echo "bench.sh: worldsim --print step-bytes gave no sizes: no UDP floor in this run" >&2
fi
record() { echo "$1" >> "${figures}"; }

# peak_rss_kb PID...: the largest VmHWM among these processes (0 if all are gone). One awk for
# all of them: a process per agent per sample would take CPU from the lockstep being measured.
peak_rss_kb() {
  local files=() p
  for p in "$@"; do [ -r "/proc/${p}/status" ] && files+=("/proc/${p}/status"); done
  ((${#files[@]})) || { echo 0; return; }
  awk '/^VmHWM:/ { if ($2 > m) m = $2 } END { print m + 0 }' "${files[@]}" 2>/dev/null || echo 0
}

# pss_kb WORLD_PID AGENT_PID...: "LARGEST_AGENT TOTAL", proportional set sizes in kB. Most of an
# agent's RSS is shared library pages (Fast DDS, libstdc++) that every agent maps once for all: PSS
# charges each process its share, so the total is what the swarm costs the machine. One pass.
pss_kb() {
  local world="/proc/$1/smaps_rollup" files=() p
  for p in "$@"; do [ -r "/proc/${p}/smaps_rollup" ] && files+=("/proc/${p}/smaps_rollup"); done
  ((${#files[@]})) || { echo "0 0"; return; }
  awk -v world="${world}" '/^Pss:/ { t += $2; if (FILENAME != world && $2 > m) m = $2 } END { print m + 0, t + 0 }' \
    "${files[@]}" 2>/dev/null || echo "0 0"
}

IFS=',' read -r -a dds_sizes <<< "${agents}"
IFS=',' read -r -a transport_list <<< "${transports}"
dds_run() {  # dds_run N RUN TRANSPORT
  local n="$1" r="$2" transport="$3" config="${work}/scenario_${1}_${3}.yaml"
  "${py}" "${root}/deploy/lib/scaled_scenario.py" "${n}" --max-time-s "${sim_s}" --linger-s 0 --transport "${transport}" \
    --out "${config}"
  RUN_DIR="${work}/dds_${n}_${r}_${transport}"
  DOMAIN=$(free_domain)
  AGENT_PIDS=()
  start_world --config "${config}"
  start_agents "${n}" --config "${config}"
  local world_rss=0 agent_rss=0 agent_pss=0 swarm_pss=0 w a ap sp sample=0
  while kill -0 "${WORLD_PID}" 2>/dev/null; do
    w=$(peak_rss_kb "${WORLD_PID}"); ((w > world_rss)) && world_rss=${w}
    a=$(peak_rss_kb "${AGENT_PIDS[@]}"); ((a > agent_rss)) && agent_rss=${a}
    # Reading smaps walks each process's page tables (about 0.9 ms per process here): every
    # n / 6 samples, so that it takes about 1-2 % of one core at any size.
    if ((sample++ % (n / 6 + 1) == 0)); then
      read -r ap sp <<<"$(pss_kb "${WORLD_PID}" "${AGENT_PIDS[@]}")"
      ((ap > agent_pss)) && agent_pss=${ap}
      ((sp > swarm_pss)) && swarm_pss=${sp}
    fi
    sleep 0.5
  done
  local status=0
  wait "${WORLD_PID}" || status=$?
  wait_agents || true
  local log="${RUN_DIR}/logs/worldsim.log" line rate start_t go_t joined linked
  line=$(grep -h 'lockstep: ' "${log}" | tail -n 1 || true)
  rate=$(sed -nE 's/.* = ([0-9]+) steps\/s.*/\1/p' <<<"${line}")
  start_t=$(head -n 1 "${log}" | sed -E 's/^\[([0-9:.]+)\].*/\1/')
  go_t=$(grep -h 'lockstep starts' "${log}" | head -n 1 | sed -E 's/^\[([0-9:.]+)\].*/\1/')
  joined=$(grep -ho 'lockstep starts with [0-9]*' "${log}" | grep -o '[0-9]*$' || echo 0)
  linked=$(grep -ho '([0-9]* over the local link)' "${log}" | grep -o '[0-9]*' || echo 0)
  record "{\"kind\": \"dds\", \"transport\": \"${transport}\", \"agents\": ${n}, \"run\": ${r}, \"exit\": ${status}, \"steps_per_s\": ${rate:-0}, \"joined\": ${joined:-0}, \"over_local_link\": ${linked:-0}, \"world_start\": \"${start_t}\", \"lockstep_start\": \"${go_t}\", \"world_rss_kb\": ${world_rss}, \"agent_rss_kb\": ${agent_rss}, \"agent_pss_kb\": ${agent_pss}, \"swarm_pss_kb\": ${swarm_pss}}"
  echo "bench.sh: ${n} agent processes, ${transport}, run ${r}/${repeat}: ${line#*lockstep: }, ${joined} joined, ${linked:-0} over the local link"
}
# measure_floor N RUN KIND WHAT ARGS...: one pipe_floor run of N processes with ARGS, recorded as
# KIND and printed; fails if pipe_floor does.
measure_floor() {
  local n="$1" r="$2" kind="$3" what="$4" result
  shift 4
  result=$("$(bin_of pipe_floor)" --agents "${n}" --steps "${steps}" "$@" --json) || return 1
  record "{\"kind\": \"${kind}\", \"agents\": ${n}, \"run\": ${r}, \"result\": ${result}}"
  echo "bench.sh: ${n} processes over ${what}, run ${r}/${repeat}: $(sed -E 's/.*"steps_per_s": ([0-9.]+).*/\1/' <<<"${result}") steps/s"
}
for n in "${dds_sizes[@]}"; do
  for ((r = 1; r <= repeat; r++)); do
    measure_floor "${n}" "${r}" pipe_floor "pipes (the floor)"
    # The same lockstep over loopback datagrams of the sizes Fast DDS sends: what the DDS steps'
    # transport costs without the middleware. A failure here costs the figure, not the benchmark.
    [ -z "${step_datagram}" ] || measure_floor "${n}" "${r}" udp_floor "loopback UDP (DDS's transport)" --transport udp \
      --down-bytes "${step_datagram}" --up-bytes "${answer_datagram}" || true
    for transport in "${transport_list[@]}"; do dds_run "${n}" "${r}" "${transport}"; done
  done
done

IFS=',' read -r -a inproc_sizes <<< "${inprocess}"
inproc_run() {  # inproc_run N APPROACH RECORDING
  local n="$1" approach="$2" recording="$3" config="${work}/inproc_${1}.yaml" out="${work}/inproc_${1}_${2}_${3}"
  "${py}" "${root}/deploy/lib/scaled_scenario.py" "${n}" --max-time-s "${sim_s}" --out "${config}"
  local flags=(--no-plots --quiet)
  [ "${recording}" = yes ] || flags+=(--no-recording)
  /usr/bin/time -f '%M' -o "${out}.rss" "$(bin_of inproc_run)" --config "${config}" --approach "${approach}" \
    --out "${out}" "${flags[@]}" > /dev/null
  local rate
  rate=$("${py}" -c "import json,sys; print(json.load(open(sys.argv[1]))['timing']['steps_per_s'])" "${out}/metrics.json")
  record "{\"kind\": \"inprocess\", \"agents\": ${n}, \"approach\": \"${approach}\", \"recording\": $([ "${recording}" = yes ] && echo true || echo false), \"steps_per_s\": ${rate}, \"rss_kb\": $(cat "${out}.rss")}"
  echo "bench.sh: in-process, ${n} UAVs, ${approach}$([ "${recording}" = yes ] && echo ', recording'): $(printf '%.0f' "${rate}") steps/s"
}
for n in "${inproc_sizes[@]}"; do
  for ((r = 1; r <= repeat; r++)); do
    inproc_run "${n}" rb no
    if ((n == 25)); then
      inproc_run "${n}" rb yes
      inproc_run "${n}" sons-rw no
    fi
  done
done

"${py}" "${root}/deploy/lib/bench_report.py" "${figures}" --json "${json}" --png "${png}" --steps "${steps}"
