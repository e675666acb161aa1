#!/usr/bin/env bash
# Free-running mode: the world steps on the wall clock at the control rate (10 Hz) instead of
# waiting for every agent, and still records the run.
source "$(dirname "$0")/common.sh"
DOMAIN=154
RUN_DIR="${OUT}/run"
config="${OUT}/free.yaml"
printf 'agents: 6\nworld:\n  max_time_s: 3\nlockstep:\n  linger_s: 0\n' > "${config}"

start_agents 6 --config "${config}"
start_world --config "${config}" --free-run --out "${RUN_DIR}"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"
m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["steps"]')" = "30" ] || fail "expected 30 steps"
wall=$(json_field "$m" 'm["timing"]["wall_s"]')
"${PYTHON}" -c "import sys; w=float(sys.argv[1]); sys.exit(0 if 2.8 <= w <= 6 else 1)" "${wall}" ||
  fail "30 steps at 10 Hz took ${wall} s of wall time"
[ "$(json_field "$m" 'm["covered_fraction"] > 0')" = "True" ] || fail "nothing was covered"
echo "PASS: 30 free-running steps in ${wall} s"
