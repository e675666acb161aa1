#!/usr/bin/env bash
# kill_loop.sh BUILD_DIR [--runs N] [--seed S] [--out DIR] [--long]
# The SIGKILL test (tests/integration/test_agent_killed_mid_run.sh) in a loop under CPU load: N
# (default 20) lockstep runs of 10 agents (RB, LDR, PM in turn) while `stress-ng --cpu 2` runs,
# each with one agent SIGKILLed at a random step. Every run must complete (not merely reach its
# time limit), with failed_agents naming exactly the killed agent. Exits 77 (skipped) without
# stress-ng. The runs are tests/faults/campaign.sh --kinds kill; its table goes to OUT
# (default BUILD_DIR/test-output/faults.kill_loop). --long: skipped unless SWARMSWEEP_LONG_TESTS=1.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; }
[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h | --help) usage; exit 0 ;; esac
build="$1"
shift
runs=20 seed=1 out="${build}/test-output/faults.kill_loop" long=()
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --runs) runs="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --long) long=(--long); shift ;;
    *) echo "kill_loop.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if ((${#long[@]})) && [ "${SWARMSWEEP_LONG_TESTS:-}" != 1 ]; then
  echo "SKIP: a long fault test (${runs} runs under load); run it with SWARMSWEEP_LONG_TESTS=1"
  exit 77
fi
command -v stress-ng > /dev/null || { echo "SKIP: stress-ng is not installed (apt-get install stress-ng)"; exit 77; }

stress-ng --cpu 2 --timeout 7200s --quiet &
stress_pid=$!
trap 'kill -TERM "${stress_pid}" 2>/dev/null; wait "${stress_pid}" 2>/dev/null' EXIT
trap 'exit 130' INT TERM
sleep 1
kill -0 "${stress_pid}" 2>/dev/null || { echo "FAIL: stress-ng did not start" >&2; exit 1; }
echo "kill_loop: stress-ng --cpu 2 running (pid ${stress_pid})"
# DDS domains from 215 on (campaign.sh locks each as the unit tests do). Under load a run is
# slower: a longer watchdog.
bash "${here}/campaign.sh" "${build}" --kinds kill --kill-agents 1 --runs "${runs}" --seed "${seed}" \
  --approaches rb,ldr-random,ldr-repulsive,pm --require-complete --domain-base 215 --run-timeout 400 --out "${out}"
