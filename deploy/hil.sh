#!/usr/bin/env bash
# Hardware in the loop on this machine: K vehicles on ArduCopter SITL, each flown by its own agent
# on the MAVLink backend, and N-K simulated agents, all in the world simulator's virtual arena
# (free-running, on the wall clock), watched by the monitor with its web view. When the run ends
# every real vehicle lands; Ctrl-C stops everything and lands them too.
#
# Usage: deploy/hil.sh --sitl K [--approach rb] [--seed 1] [--agents N] [--config FILE] [--out DIR]
#                      [--real-ids 0,1,...] [--domain D] [--first-instance I] [--http PORT | --no-http]
#                      [--no-setup] [--step-logs] [--sitl-arg ARG]...
#   --sitl K          real vehicles on ArduCopter SITL (0 = all simulated, free-running)
#   --config          scenario YAML (default deploy/configs/hil.yaml: 10 UAVs, 16 m arena); its hil
#                     section may give the real vehicles' start poses
#   --real-ids LIST   which agents fly on SITL (default 0..K-1); those missing from the config's
#                     hil section start where the simulator would start them
#   --first-instance  the first SITL instance number (ports 5760+10*I, deploy/sitl.sh)
#   --http PORT       the web view's port (default 8080, or any free port if taken); --no-http: none
#   --no-setup        do not run deploy/setup.sh first (a built tree in $BUILD_DIR or build/)
#   --step-logs       simulated agents write step logs too (real ones always do): steps_<id>.jsonl
#   --sitl-arg ARG    passed on to deploy/sitl.sh (repeat it: --sitl-arg --param --sitl-arg NAME=V)
# The run folder holds the usual files, tracks.csv (the real vehicles' tracks in the arena), each
# real agent's step log (steps_<id>.jsonl) and the SITL folders (sitl/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "hil.sh: $1" >&2; exit 2; }

sitl_count="" approach="" seed="" agents="" config="${root}/deploy/configs/hil.yaml" out="" domain=""
real_ids="" first_instance=0 http=yes http_port="" setup=1 step_logs=0
sitl_args=()
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --sitl | --approach | --seed | --agents | --config | --out | --domain | --real-ids | --first-instance | --http | --sitl-arg)
      (($# >= 2)) || die "$1 needs a value (see --help)" ;;&
    --sitl) sitl_count="$2"; shift 2 ;;
    --approach) approach="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --real-ids) real_ids="$2"; shift 2 ;;
    --first-instance) first_instance="$2"; shift 2 ;;
    --http) http=given; http_port="$2"; shift 2 ;;
    --no-http) http=no; shift ;;
    --no-setup) setup=0; shift ;;
    --step-logs) step_logs=1; shift ;;
    --sitl-arg) sitl_args+=("$2"); shift 2 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "${sitl_count}" ] || die "--sitl K is required (the number of SITL vehicles; 0 = none)"
[[ "${sitl_count}" =~ ^[0-9]+$ ]] && ((sitl_count <= 20)) || die "--sitl: '${sitl_count}' is not 0-20"
[[ "${first_instance}" =~ ^[0-9]+$ ]] || die "--first-instance: '${first_instance}' is not a number"
[ -r "${config}" ] || die "cannot read the config '${config}'"
if [ -z "${real_ids}" ]; then
  real_ids="$(seq -s, 0 $((sitl_count - 1)) 2>/dev/null || true)"
fi
IFS=, read -r -a real <<< "${real_ids}"
((${#real[@]} == sitl_count)) || die "--real-ids '${real_ids}' names ${#real[@]} agents, not --sitl ${sitl_count}"
for id in "${real[@]}"; do [[ "${id}" =~ ^[0-9]+$ ]] || die "--real-ids: '${id}' is not an agent id"; done
source "${root}/deploy/lib/launch.sh"
[ -z "${domain}" ] || whole_in "${domain}" 232 || die "--domain: expected 0..232, got '${domain}'"
[ -z "${http_port}" ] || whole_in "${http_port}" 65535 || die "--http: expected a port 0..65535, got '${http_port}'"
[ -z "${domain}" ] || domain=$((10#${domain}))
[ -z "${http_port}" ] || http_port=$((10#${http_port}))

((setup)) && "${root}/deploy/setup.sh"
bash "${root}/deploy/lib/shm_clean.sh" --quiet || true
if ((sitl_count > 0)); then
  reason="$("${root}/deploy/sitl.sh" --autopilot ardupilot --check 2>&1)" || { echo "hil.sh: ${reason#sitl.sh: }" >&2; exit 1; }
fi

# The run's scenario: the config, with the real vehicles (--real-ids) added to its hil section.
scenario=(--config "${config}")
[ -n "${approach}" ] && scenario+=(--approach "${approach}")
[ -n "${seed}" ] && scenario+=(--seed "${seed}")
[ -n "${agents}" ] && scenario+=(--agents "${agents}")
((sitl_count > 0)) && scenario+=(--real-ids "${real_ids}")
n_agents=$("$(bin_of worldsim)" "${scenario[@]}" --print agents) || exit 2
approach_name=$("$(bin_of worldsim)" "${scenario[@]}" --print approach)
seed_value=$("$(bin_of worldsim)" "${scenario[@]}" --print seed)
for id in "${real[@]}"; do ((10#${id} < n_agents)) || die "--real-ids: agent ${id} is not below the ${n_agents} agents"; done

DOMAIN="${domain:-$(free_domain)}"
RUN_DIR="${out:-${root}/runs/$(date +%Y%m%d-%H%M%S)-hil-${approach_name}-${seed_value}}"
mkdir -p "${RUN_DIR}/logs"
cp "${config}" "${RUN_DIR}/scenario.yaml"
echo "${scenario[*]:2}" > "${RUN_DIR}/scenario_args.txt"

SITL_PID=""
declare -A REAL_PID=()
land_real() {  # SIGINT lands a flying vehicle (vehicle.on_stop); waits for every real agent to exit
  local p
  for p in "${REAL_PID[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${REAL_PID[@]}"; do timeout 90 tail --pid="$p" -f /dev/null 2>/dev/null || true; done
}
stop_sitl() {
  [ -n "${SITL_PID}" ] || return 0
  kill -TERM "${SITL_PID}" 2>/dev/null || true
  timeout 10 tail --pid="${SITL_PID}" -f /dev/null 2>/dev/null || true
  kill -KILL -- "-${SITL_PID}" 2>/dev/null || true
  SITL_PID=""
}
on_interrupt() {
  trap '' INT TERM
  echo
  echo "hil.sh: stopping: the real vehicles land first"
  land_real
  stop_sitl
  stop_all
  exit 130
}
trap on_interrupt INT TERM

echo "hil.sh: ${approach_name}, ${n_agents} agents (${sitl_count} on ArduCopter SITL: ${real_ids:-none}), seed ${seed_value}, DDS domain ${DOMAIN}"
echo "hil.sh: run folder ${RUN_DIR}"
if ((sitl_count > 0)); then
  # In a process group of its own, so that stop_sitl can end the flight stacks with it.
  setsid "${root}/deploy/sitl.sh" --autopilot ardupilot --count "${sitl_count}" --first-instance "${first_instance}" \
    --out "${RUN_DIR}/sitl" "${sitl_args[@]}" > "${RUN_DIR}/logs/sitl.log" 2>&1 &
  SITL_PID=$!
  wait_for_log "${RUN_DIR}/sitl/urls.txt" "^$((first_instance + sitl_count - 1)) " 20 || { stop_sitl; die "deploy/sitl.sh did not start (see ${RUN_DIR}/logs/sitl.log)"; }
fi
start_world "${scenario[@]}" --free-run --out "${RUN_DIR}"
k=0
for ((id = 0; id < n_agents; id++)); do
  name="agent_$(printf %02d "${id}")"
  if [[ ",${real_ids}," == *",${id},"* ]]; then
    url="$(awk -v i="$((first_instance + k))" '$1 == i {print $2}' "${RUN_DIR}/sitl/urls.txt")"
    k=$((k + 1))
    "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" "${scenario[@]}" --backend mavlink --autopilot ardupilot \
      --mavlink "${url}" --step-log "${RUN_DIR}/steps_${id}.jsonl" --log-file "${RUN_DIR}/logs/${name}.log" \
      > /dev/null 2> "${RUN_DIR}/logs/${name}.stderr" &
    REAL_PID[${id}]=$!
    echo "hil.sh: agent ${id} flies the SITL vehicle at ${url}"
  else
    sim_log=()
    ((step_logs)) && sim_log=(--step-log "${RUN_DIR}/steps_${id}.jsonl")
    "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" "${scenario[@]}" "${sim_log[@]}" --log-file "${RUN_DIR}/logs/${name}.log" \
      > /dev/null 2> "${RUN_DIR}/logs/${name}.stderr" &
    AGENT_PIDS[id]=$!
  fi
done
((sitl_count == 0)) || echo "hil.sh: the world waits until every real vehicle is in the air (about 50 s for ArduCopter SITL)"

monitor_args=(--no-plots)
if [ "${http}" != no ]; then
  if [ "${http}" = yes ]; then
    http_port=8080
    (exec 3<> /dev/tcp/127.0.0.1/8080) 2> /dev/null && http_port=0
  fi
  monitor_args+=(--http "${http_port}" --http-linger-s "${SWARMSWEEP_HTTP_LINGER_S:-5}")
fi
monitor_status=0
run_monitor "${monitor_args[@]}" || monitor_status=$?
world_status=0
wait "${WORLD_PID}" || world_status=$?
# The agents of real vehicles land on the world's end of run by themselves; make sure of it.
for id in "${!REAL_PID[@]}"; do
  status=0
  timeout 90 tail --pid="${REAL_PID[${id}]}" -f /dev/null 2>/dev/null || { kill -INT "${REAL_PID[${id}]}" 2>/dev/null || true; }
  wait "${REAL_PID[${id}]}" || status=$?
  echo "hil.sh: real vehicle ${id}: agent exit ${status}, $(grep -o 'landed and disarmed[^"]*' "${RUN_DIR}/logs/agent_$(printf %02d "${id}").log" | tail -n 1 || echo 'no landing logged')"
done
REAL_PID=()
stop_sitl
wait_agents || true
wait 2>/dev/null || true
if ((world_status != 0)); then
  echo "hil.sh: the world simulator failed (exit ${world_status}): $(tail -n 1 "${RUN_DIR}/logs/worldsim.stderr" 2>/dev/null); logs in ${RUN_DIR}/logs" >&2
  exit 1
fi
((monitor_status == 0)) || echo "hil.sh: the monitor failed (exit ${monitor_status}), but the world wrote the run folder" >&2
echo "hil.sh: metrics ${RUN_DIR}/metrics.json, real vehicles' tracks ${RUN_DIR}/tracks.csv"
