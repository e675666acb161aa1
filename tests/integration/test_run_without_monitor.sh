#!/usr/bin/env bash
# No monitor at all: the world given --out writes the whole run folder itself and exits 0.
source "$(dirname "$0")/common.sh"
DOMAIN=156
RUN_DIR="${OUT}/run"
config="${OUT}/short.yaml"
printf 'agents: 8\nworld:\n  max_time_s: 60\nlockstep:\n  linger_s: 0\n' > "${config}"

start_world --config "${config}" --out "${RUN_DIR}"
start_agents 8 --config "${config}"
wait "${WORLD_PID}" || fail "worldsim exited non-zero"
for f in metrics.json visits.csv coverage.csv recording.bin.gz heatmap.png coverage.png; do
  [ -s "${RUN_DIR}/$f" ] || fail "the run folder lacks $f"
done
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["agents"]')" = "8" ] || fail "wrong agent count"
[ "$(json_field "${RUN_DIR}/metrics.json" 'len(m["failed_agents"])')" = "0" ] || fail "agents failed"
[ "$(json_field "${RUN_DIR}/metrics.json" 'm["steps"]')" = "600" ] || fail "the run should take its 600 steps"
echo "PASS: the world wrote the run folder with no monitor"
