#!/usr/bin/env bash
# campaign.sh BUILD_DIR [--runs N] [--seed S] [--kinds k1,k2,...] [--out DIR] [--agents N]
#                       [--kill-agents MAX] [--approaches a1,a2,...] [--domain-base D] [--run-timeout S]
#                       [--require-complete] [--long]
# A fault campaign: N lockstep coverage runs over DDS (the world, one agent process per UAV and the
# monitor, each run on its own DDS domain), each with ONE fault injected at a random step:
#   kill     SIGKILL of 1..MAX (default 3) random agents: failed_agents must name exactly them
#   stop     SIGSTOP of one agent for 2-10 s, then SIGCONT: failed_agents must be a subset of {it},
#            and name it when it was stopped longer than the lockstep's deadline_s (5 s), not when shorter
#   brain    SoNS (sons-bs, sons-rw): SIGKILL of agent 0, the brain at start: failed_agents = [0]
#   monitor  the monitor SIGKILLed and started again: the restarted one must get the result
#   netcut   the victims (1..MAX agents) on their own emulated host (network namespace), whose
#            link is cut: failed_agents must name exactly them (needs root; skipped otherwise)
#   world    the world SIGKILLed: every agent and the monitor must exit by themselves within 5 s,
#            non-zero, saying so in their log
# Every run but `world` must complete with the world exiting 0 and writing a complete run folder
# (--out RUN_DIR/world: metrics.json, visits.csv, coverage.csv); a run that reaches its time limit
# fails unless its kind allows it (campaign_report.py TIME_LIMIT_ALLOWED, with why: none does).
# Kinds go round-robin (default: kill,stop,brain,monitor,world,netcut), approaches round-robin per
# kind; victims, steps and stop lengths come from --seed. Default: 30 runs, 10 agents, seed 1,
# OUT = BUILD_DIR/test-output/faults.campaign. Prints the table and writes OUT/campaign.txt and
# OUT/campaign.json; exits 1 if a run failed its checks (a `world` run included), could not be
# evaluated, or the table does not hold N runs.
# --require-complete: a run that reaches its time limit counts as lost too. --long: a long test,
# skipped (exit 77) unless SWARMSWEEP_LONG_TESTS=1 (how ctest keeps faults.campaign out of the
# default suite).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PYTHON=/usr/bin/python3
REPORT="${here}/campaign_report.py"

usage() { sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; }
[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h | --help) usage; exit 0 ;; esac
[ -d "$1" ] || { echo "campaign.sh: no build directory '$1'" >&2; exit 2; }
BUILD_DIR="$(cd "$1" && pwd)"
shift
runs=30 seed=1 kinds="kill,stop,brain,monitor,world,netcut" out="" agents=10 kill_max=3
approaches="rb,ldr-random,ldr-repulsive,pm,sons-bs,sons-rw" domain_base=200 run_timeout=240
grace_s=5 observe_s=35 arena_m=40 max_time_s=2500 deadline_s=5 require_complete=false long=0
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --runs) runs="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --kinds) kinds="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --kill-agents) kill_max="$2"; shift 2 ;;
    --approaches) approaches="$2"; shift 2 ;;
    --domain-base) domain_base="$2"; shift 2 ;;
    --run-timeout) run_timeout="$2"; shift 2 ;;
    --require-complete) require_complete=true; shift ;;
    --long) long=1; shift ;;
    *) echo "campaign.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if ((long)) && [ "${SWARMSWEEP_LONG_TESTS:-}" != 1 ]; then
  echo "SKIP: a long fault test (${runs} runs); run it with SWARMSWEEP_LONG_TESTS=1 (e.g. SWARMSWEEP_LONG_TESTS=1 ctest -L faults)"
  exit 77
fi
IFS=, read -r -a KINDS <<<"${kinds}"
IFS=, read -r -a APPROACHES <<<"${approaches}"
for k in "${KINDS[@]}"; do
  case "$k" in kill | stop | brain | monitor | netcut | world) ;; *) echo "campaign.sh: unknown kind '$k'" >&2; exit 2 ;; esac
done
((agents >= 4)) || { echo "campaign.sh: --agents must be at least 4" >&2; exit 2; }
((kill_max >= 1 && kill_max < agents)) || { echo "campaign.sh: --kill-agents must be in [1, agents)" >&2; exit 2; }
OUT="${out:-${BUILD_DIR}/test-output/faults.campaign}"
# OUT is emptied: only a campaign's own folder (or an empty or new one).
if [ -d "${OUT}" ] && [ -n "$(ls -A "${OUT}")" ] && [ ! -f "${OUT}/campaign_config.json" ]; then
  echo "campaign.sh: ${OUT} is not empty and not a campaign's folder: give another --out" >&2
  exit 2
fi
rm -rf "${OUT}"
mkdir -p "${OUT}"
OUT="$(cd "${OUT}" && pwd)"

source "${here}/../../deploy/lib/launch.sh"
# netns_hosts.sh wants fail(); its make_hosts is only called after the checks in netcut_possible.
fail() { echo "campaign.sh: $*" >&2; exit 1; }
source "${here}/../integration/netns_hosts.sh"
for b in worldsim agent monitor; do
  [ -x "$(bin_of "$b")" ] || { echo "campaign.sh: $(bin_of "$b") is not built" >&2; exit 2; }
done

declare -a EXTRA_PIDS=() STOPPED=()
cleanup_run() {
  local p
  for p in "${STOPPED[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  for p in "${EXTRA_PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  stop_all
  netns_cleanup
  NS_HOSTS=()
  WORLD_PID="" MONITOR_PID="" AGENT_PIDS=() EXTRA_PIDS=() STOPPED=()
  release_domain
}
# Fast DDS leaves its shared-memory files behind for every process killed with SIGKILL: removed
# (only those no live process uses) before and after the campaign.
shm_clean() { [ -f "${here}/../../deploy/lib/shm_clean.sh" ] && bash "${here}/../../deploy/lib/shm_clean.sh" --quiet || true; }
trap 'cleanup_run; shm_clean' EXIT
trap 'exit 130' INT TERM
shm_clean

# The scenario: N agents in the paper's 40 m arena, a time limit, a progress line every 100 steps
# (the fault's step is read from it). A smaller arena makes a 10-agent run last ~1 s of wall time
# at ~2000 lockstep steps/s on this machine, too short to hit mid-run. SoNS: a formed start of 5
# supervisors when N is a multiple of 5, otherwise the brain alone with N-1 sampling UAVs.
if ((agents % 5 == 0 && agents >= 10)); then sup=5 per=$((agents / 5 - 1)); else sup=1 per=$((agents - 1)); fi
config="${OUT}/scenario.yaml"
cat > "${config}" <<EOF
# Generated by tests/faults/campaign.sh
agents: ${agents}
world:
  arena:
    size_m: ${arena_m}
  max_time_s: ${max_time_s}
controllers:
  sons:
    brain_id: 0
    supervisors: ${sup}
    sampling_per_supervisor: ${per}
lockstep:
  deadline_s: ${deadline_s}
  linger_s: 15
  progress_every_steps: 10
EOF
"$(bin_of worldsim)" --config "${config}" --print agents > /dev/null || { echo "campaign.sh: bad scenario ${config}" >&2; exit 2; }

RANDOM=${seed}
# rand LO HI: R = an integer in [LO, HI]. (Not in $(...): bash reseeds RANDOM in a subshell.)
rand() { R=$(($1 + RANDOM % ($2 - $1 + 1))); }

# json_str TEXT: TEXT as a JSON string.
json_str() {
  local s="${1//\\/\\\\}"
  s="${s//\"/\\\"}"
  s="${s//$'\n'/ }"
  printf '"%s"' "${s}"
}
json_list() { local IFS=,; echo "[$*]"; }
now() { date +%s.%N; }
since() { "${PYTHON}" -c "import sys; print(round(float(sys.argv[2]) - float(sys.argv[1]), 2))" "$1" "$(now)"; }

alive() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat="${stat##*) }"
  [ "${stat%% *}" != Z ]
}

# wait_gone PID TIMEOUT_S: waits for PID to end; 1 if it is still running after TIMEOUT_S.
wait_gone() {
  local deadline
  deadline=$(($(date +%s%N) + ${2%.*} * 1000000000))
  while alive "$1"; do
    (($(date +%s%N) > deadline)) && return 1
    sleep 0.05
  done
  return 0
}

# pick_domain N: DOMAIN = a DDS domain of domain_base..232 that no one on this machine uses, tried
# from domain_base + N on: the unit tests' lock on it (tests/support/test_domain.hpp: an exclusive
# flock of /tmp/swarmsweep-test-domain-D.lock) is taken and held in DOMAIN_LOCK_FD for the run, and
# its discovery ports (7400 + 250 D multicast, 7410 + 250 D, and the run's discovery server's
# 11811 + D, see deploy/lib/launch.sh) are bound by no socket.
DOMAIN_LOCK_FD=""
domain_ports_bound() {
  ss -Hlun "( sport = :$((7400 + 250 * $1)) or sport = :$((7410 + 250 * $1)) or sport = :$((11811 + $1)) )" 2>/dev/null |
    grep -q .
}
pick_domain() {
  local i d lock fd span=$((233 - domain_base)) waited=0
  while true; do
    for ((i = 0; i < span; i++)); do
      d=$((domain_base + ($1 + i) % span))
      domain_ports_bound "$d" && continue
      lock="/tmp/swarmsweep-test-domain-${d}.lock"
      # Read-only when it exists: where fs.protected_regular is set, O_CREAT on another user's file in /tmp fails.
      if [ -e "${lock}" ]; then exec {fd}< "${lock}" || continue; else exec {fd}>> "${lock}" || continue; fi
      if flock -n "${fd}"; then DOMAIN="$d" DOMAIN_LOCK_FD="${fd}"; return 0; fi
      exec {fd}>&-
    done
    ((waited++ > 600)) && { echo "campaign.sh: every DDS domain ${domain_base}..232 is in use" >&2; return 1; }
    sleep 0.1
  done
}
release_domain() {
  [ -n "${DOMAIN_LOCK_FD}" ] && exec {DOMAIN_LOCK_FD}>&-
  DOMAIN_LOCK_FD=""
}

# current_step: the last step the world logged.
current_step() { grep -oE 'step +[0-9]+  t' "${RUN_DIR}/logs/worldsim.log" 2>/dev/null | tail -n 1 | awk '{print $2}'; }

# wait_step TARGET TIMEOUT_S: waits until the world logged step >= TARGET; sets `seen` to that
# step. Fails (setting inject_error) if the run ended, or the world died, before.
wait_step() {
  local deadline s
  deadline=$(($(date +%s) + $2))
  while true; do
    s=$(current_step)
    if [ -n "$s" ] && ((s >= $1)); then seen="$s"; return 0; fi
    if grep -q 'lockstep: ' "${RUN_DIR}/logs/worldsim.log" 2>/dev/null; then inject_error="the run ended at step ${s:-?}, before step $1"; return 1; fi
    alive "${WORLD_PID}" || { inject_error="the world died before step $1 (last step ${s:-?})"; return 1; }
    (($(date +%s) > deadline)) && { inject_error="step $1 not reached within $2 s (last step ${s:-?})"; return 1; }
    sleep 0.02
  done
}

# wait_log FILE PATTERN TIMEOUT_S: waits (on the clock) until FILE contains PATTERN.
wait_log() {
  local deadline=$(($(date +%s) + $3))
  until grep -q "$2" "$1" 2>/dev/null; do
    (($(date +%s) >= deadline)) && return 1
    sleep 0.1
  done
}

# diagnose_world WHY: what the world process is doing, into RUN_DIR/world_diagnosis.txt (its state,
# every thread's kernel wait channel, a gdb backtrace of every thread, the domain's sockets).
diagnose_world() {
  local f="${RUN_DIR}/world_diagnosis.txt" pid="${WORLD_PID}"
  {
    echo "$1 ($(date +%T.%N | cut -c1-12)); world pid ${pid}"
    if ! alive "${pid}"; then echo "the world process is gone"; return; fi
    ps -o pid,stat,etime,time,wchan:32,cmd -p "${pid}"
    grep -E '^(State|Threads|voluntary|nonvoluntary)' "/proc/${pid}/status"
    echo "threads (tid comm state wchan):"
    local t
    for t in /proc/"${pid}"/task/*; do
      echo "  ${t##*/} $(cat "$t/comm") $(awk '{print $3}' "$t/stat" 2>/dev/null) $(cat "$t/wchan" 2>/dev/null)"
    done
    echo "UDP sockets of the world:"
    ss -uanp 2>/dev/null | grep "pid=${pid}," | head -n 20
    if command -v gdb > /dev/null; then
      echo "gdb backtrace:"
      timeout 60 gdb -p "${pid}" -batch -ex "set pagination off" -ex "thread apply all bt 25" 2>&1 | grep -v '^\[New LWP' | head -n 400
    fi
  } > "$f" 2>&1
}

# status_of PID: ST = its exit status once it ended (empty if it did not). Not in $(...): only
# this shell can wait for its children.
status_of() {
  ST=""
  alive "$1" && return 0
  ST=0
  wait "$1" 2>/dev/null || ST=$?
}

netcut_checked="" netcut_reason=""
netcut_possible() {
  if [ -z "${netcut_checked}" ]; then
    netcut_checked=1
    local probe="ss$$probe" err
    if [ "$(id -u)" != 0 ]; then netcut_reason="not root: network namespaces need root"
    elif ! command -v ip > /dev/null; then netcut_reason="no 'ip' command (iproute2)"
    elif ! command -v fastdds > /dev/null; then netcut_reason="no 'fastdds' tool for the discovery server"
    elif ! err=$(ip netns add "${probe}" 2>&1); then netcut_reason="cannot create a network namespace: ${err}"
    elif ! err=$(ip -n "${probe}" link add "${probe}a" type veth peer name "${probe}b" 2>&1 \
                 && ip -n "${probe}" link add br0 type bridge 2>&1); then
      netcut_reason="cannot create veth/bridge links in a namespace: ${err}"
    fi
    ip netns del "${probe}" 2>/dev/null || true
  fi
  [ -z "${netcut_reason}" ]
}

# start_run KIND APPROACH SEED [VICTIMS...]: the world, the agents and the monitor of this run.
start_run() {
  local kind="$1" approach="$2" s="$3"
  shift 3
  local scenario=(--config "${config}" --approach "${approach}" --seed "${s}")
  mkdir -p "${RUN_DIR}/logs"
  if [ "${kind}" != netcut ]; then
    start_world "${scenario[@]}" --out "${RUN_DIR}/world"
    start_agents "${agents}" "${scenario[@]}"
    "$(bin_of monitor)" --domain "${DOMAIN}" --out "${RUN_DIR}" --no-plots --timeout-s "${run_timeout}" \
      --log-file "${RUN_DIR}/logs/monitor.log" > "${RUN_DIR}/monitor.out" 2>&1 &
    MONITOR_PID=$!
    return
  fi
  # netcut: three emulated hosts as in tests/integration/test_three_hosts.sh: the world, the
  # monitor and a discovery server on one, the victims alone on hostb, the other agents on hosta.
  make_hosts world hosta hostb
  trap 'cleanup_run; shm_clean' EXIT
  local env=(env ROS_DISCOVERY_SERVER="${NS_ADDR[world]}:11811"
             SWARMSWEEP_DDS_PROFILE="${here}/../../deploy/dds/udp_only.xml")
  on world fastdds discovery -i 0 -l "${NS_ADDR[world]}" -p 11811 > "${RUN_DIR}/logs/discovery.out" 2>&1 &
  EXTRA_PIDS+=($!)
  sleep 1
  on world "${env[@]}" "$(bin_of worldsim)" --domain "${DOMAIN}" "${scenario[@]}" --out "${RUN_DIR}/world" \
    --log-file "${RUN_DIR}/logs/worldsim.log" > /dev/null 2> "${RUN_DIR}/logs/worldsim.stderr" &
  WORLD_PID=$!
  local id host name
  for ((id = 0; id < agents; id++)); do
    host=hosta
    [[ " $* " == *" ${id} "* ]] && host=hostb
    name="agent_$(printf %02d "${id}")"
    on "${host}" "${env[@]}" "$(bin_of agent)" --id "${id}" --domain "${DOMAIN}" "${scenario[@]}" \
      --log-file "${RUN_DIR}/logs/${name}.log" > /dev/null 2> "${RUN_DIR}/logs/${name}.stderr" &
    AGENT_PIDS[id]=$!
  done
  on world "${env[@]}" "$(bin_of monitor)" --domain "${DOMAIN}" --out "${RUN_DIR}" --no-plots \
    --timeout-s "${run_timeout}" --log-file "${RUN_DIR}/logs/monitor.log" > "${RUN_DIR}/monitor.out" 2>&1 &
  MONITOR_PID=$!
}

# pick_victims K: victims = K distinct random agent ids, sorted.
pick_victims() {
  local -a v=()
  local c
  while ((${#v[@]} < $1)); do
    c=$((RANDOM % agents))
    [[ " ${v[*]} " == *" ${c} "* ]] || v+=("${c}")
  done
  mapfile -t victims < <(printf '%s\n' "${v[@]}" | sort -n)
}

echo "fault campaign: ${runs} runs, kinds ${kinds}, ${agents} agents, seed ${seed}, out ${OUT}"
cat > "${OUT}/campaign_config.json" <<EOF
{"runs": ${runs}, "seed": ${seed}, "kinds": $(json_str "${kinds}"), "agents": ${agents}, "kill_agents_max": ${kill_max},
 "approaches": $(json_str "${approaches}"), "arena_m": ${arena_m}, "max_time_s": ${max_time_s}, "grace_s": ${grace_s},
 "observe_s": ${observe_s}, "run_timeout_s": ${run_timeout}, "deadline_s": ${deadline_s}, "scenario": $(json_str "${config}"), "build_dir": $(json_str "${BUILD_DIR}")}
EOF
# run_one: the run number ${run}. Called with its stderr into the run folder, which also takes
# bash's notices of the processes the campaign killed.
run_one() {
  j="${occurrence[${kind}]:-0}"
  occurrence[${kind}]=$((j + 1))
  if [ "${kind}" = brain ]; then
    approach=sons-bs
    ((j % 2)) && approach=sons-rw
  else
    approach="${APPROACHES[(j + kind_index) % ${#APPROACHES[@]}]}"
  fi
  run_seed=$((seed + run))
  mkdir -p "${RUN_DIR}/logs"
  pick_domain "${run}" || exit 1
  victims=() stop_s="" skip_reason="" setup_error="" inject_error="" seen="" world_rc="" monitor_rc="" monitor2_rc=""
  agents_left="" procs_json=""
  case "${kind}" in
    kill | netcut) rand 1 "${kill_max}"; pick_victims "${R}" ;;
    stop) pick_victims 1; rand 2 10; stop_s="${R}" ;;
    brain) victims=(0) ;;
  esac
  # The fault's step: early enough that the run is still going (SoNS-BS sweeps are short).
  if [ "${approach}" = sons-bs ]; then hi=$((15000 / agents)); ((hi < 300)) && hi=300
  else hi=$((40000 / agents)); ((hi < 600)) && hi=600; fi
  rand 150 "${hi}"
  target="${R}"
  rand 5 20
  restart_after_s=$(awk -v r="${R}" 'BEGIN { print r / 10 }')
  start=$(now)
  if [ "${kind}" = netcut ] && ! netcut_possible; then
    skip_reason="${netcut_reason}"
  else
    start_run "${kind}" "${approach}" "${run_seed}" "${victims[@]}"
    if ! wait_log "${RUN_DIR}/logs/worldsim.log" "lockstep starts with ${agents} agents" 90; then
      local world_state="the world process is gone"
      alive "${WORLD_PID}" && world_state="the world process is still running"
      setup_error="the lockstep never started with ${agents} agents within 90 s (${world_state}); the world's last log line: $(tail -n 1 "${RUN_DIR}/logs/worldsim.log" 2>/dev/null)"
      diagnose_world "the lockstep never started"
    elif wait_step "${target}" "${run_timeout}"; then
      case "${kind}" in
        kill | brain)
          for v in "${victims[@]}"; do kill -KILL "${AGENT_PIDS[v]}"; done ;;
        stop)
          kill -STOP "${AGENT_PIDS[victims[0]]}"
          STOPPED=("${AGENT_PIDS[victims[0]]}")
          sleep "${stop_s}"
          kill -CONT "${AGENT_PIDS[victims[0]]}"
          STOPPED=() ;;
        netcut) cut_link hostb ;;
        monitor)
          kill -KILL "${MONITOR_PID}"
          wait "${MONITOR_PID}" 2>/dev/null
          monitor_rc=137
          sleep "${restart_after_s}"
          "$(bin_of monitor)" --domain "${DOMAIN}" --out "${RUN_DIR}/monitor2" --no-plots --timeout-s "${run_timeout}" \
            --log-file "${RUN_DIR}/logs/monitor2.log" > "${RUN_DIR}/monitor2.out" 2>&1 &
          MONITOR_PID=$! ;;
        world)
          names=() pids=() logs=() errs=()
          for ((id = 0; id < agents; id++)); do
            names+=("agent_$(printf %02d "${id}")"); pids+=("${AGENT_PIDS[id]}")
            logs+=("${RUN_DIR}/logs/agent_$(printf %02d "${id}").log"); errs+=("${RUN_DIR}/logs/agent_$(printf %02d "${id}").stderr")
          done
          names+=(monitor); pids+=("${MONITOR_PID}"); logs+=("${RUN_DIR}/logs/monitor.log"); errs+=("${RUN_DIR}/monitor.out")
          offs=() eoffs=()
          for ((i = 0; i < ${#pids[@]}; i++)); do
            offs+=("$(stat -c %s "${logs[i]}" 2>/dev/null || echo 0)"); eoffs+=("$(stat -c %s "${errs[i]}" 2>/dev/null || echo 0)")
          done
          kill -KILL "${WORLD_PID}"
          killed_at=$(date +%s%N)
          declare -A gone_at=()
          while true; do
            left=0
            for ((i = 0; i < ${#pids[@]}; i++)); do
              [ -n "${gone_at[$i]:-}" ] && continue
              if alive "${pids[i]}"; then left=$((left + 1)); else gone_at[$i]=$(date +%s%N); fi
            done
            ((left == 0)) && break
            # Judged at grace_s; watched up to observe_s (beyond the agents' 30 s world_silent_s)
            # to say when, and how, the late ones do exit.
            (($(date +%s%N) - killed_at > observe_s * 1000000000)) && break
            sleep 0.05
          done
          eends=() ends=()
          for ((i = 0; i < ${#pids[@]}; i++)); do
            ends+=("$(stat -c %s "${logs[i]}" 2>/dev/null || echo 0)"); eends+=("$(stat -c %s "${errs[i]}" 2>/dev/null || echo 0)")
          done
          items=()
          for ((i = 0; i < ${#pids[@]}; i++)); do
            if [ -n "${gone_at[$i]:-}" ]; then
              status_of "${pids[i]}"
              rc="${ST}"
              exit_s=$("${PYTHON}" -c "print(round((${gone_at[$i]} - ${killed_at}) / 1e9, 2))")
              exited=$("${PYTHON}" -c "print('true' if ${exit_s} <= ${grace_s} else 'false')")
            else
              rc=null exited=false exit_s=null
            fi
            items+=("{\"name\": \"${names[i]}\", \"exited\": ${exited}, \"exit_s\": ${exit_s}, \"rc\": ${rc:-null}, \"log\": $(json_str "${logs[i]}"), \"log_offset\": ${offs[i]}, \"log_end\": ${ends[i]}, \"stderr\": $(json_str "${errs[i]}"), \"stderr_offset\": ${eoffs[i]}, \"stderr_end\": ${eends[i]}}")
          done
          unset gone_at
          procs_json=$(IFS=,; echo "${items[*]}") ;;
      esac
    fi
    if [ -z "${setup_error}" ] && [ "${kind}" != world ]; then
      # The run goes on to its end; the world lingers until the monitor acknowledges the result.
      if wait_gone "${WORLD_PID}" "${run_timeout}"; then status_of "${WORLD_PID}"; world_rc="${ST}"
      else diagnose_world "the world did not exit within ${run_timeout} s"; fi
      if wait_gone "${MONITOR_PID}" 30; then
        status_of "${MONITOR_PID}"
        if [ "${kind}" = monitor ] && [ -n "${seen}" ]; then monitor2_rc="${ST}"; else monitor_rc="${ST}"; fi
      fi
      left=()
      for ((id = 0; id < agents; id++)); do
        # A netcut victim cannot hear that the run is over.
        [ "${kind}" = netcut ] && [[ " ${victims[*]} " == *" ${id} "* ]] && continue
        alive "${AGENT_PIDS[id]}" && left+=("${id}")
      done
      if ((${#left[@]})); then
        sleep 10
        still=()
        for id in "${left[@]}"; do alive "${AGENT_PIDS[id]}" && still+=("${id}"); done
        agents_left="${still[*]}"
      fi
    fi
    cleanup_run
  fi
  wall=$(since "${start}")
  cat > "${RUN_DIR}/fault.json" <<EOF
{"run": ${run}, "kind": "${kind}", "approach": "${approach}", "seed": ${run_seed}, "domain": ${DOMAIN},
 "victims": $(json_list "${victims[@]}"), "inject_step": ${target}, "inject_step_seen": ${seen:-null},
 "stop_s": ${stop_s:-null}, "wall_s": ${wall}, "max_time_s": ${max_time_s}, "run_timeout_s": ${run_timeout},
 "grace_s": ${grace_s}, "observe_s": ${observe_s}, "deadline_s": ${deadline_s}, "require_complete": ${require_complete}, "world_rc": ${world_rc:-null}, "monitor_rc": ${monitor_rc:-null},
 "monitor2_rc": ${monitor2_rc:-null}, "agents_left": $(json_str "${agents_left}"),
 "skip_reason": $(json_str "${skip_reason}"), "setup_error": $(json_str "${setup_error}"),
 "inject_error": $(json_str "${inject_error}"), "processes": [${procs_json}]}
EOF
}

declare -A occurrence=()
for ((run = 0; run < runs; run++)); do
  kind_index=$((run % ${#KINDS[@]}))
  kind="${KINDS[kind_index]}"
  RUN_DIR="${OUT}/run_$(printf %02d "${run}")-${kind}"
  mkdir -p "${RUN_DIR}"
  run_one 2>> "${RUN_DIR}/campaign.stderr"
  "${PYTHON}" "${REPORT}" evaluate "${RUN_DIR}" || echo "campaign.sh: could not evaluate ${RUN_DIR}" >&2
done
echo
"${PYTHON}" "${REPORT}" table "${OUT}"
