#!/usr/bin/env bash
# hil_sons.sh BUILD_DIR DOMAIN
# Hardware in the loop with SoNS: SoNS-RW, 10 UAVs in a 16 m arena, agent 1 (a supervisor of the
# formed start, next to the brain) on ArduCopter SITL, 150 s of wall time, with deploy/hil.sh.
#  - The formation forms (set-up steps before the first sampling) and sweeps (coverage grows to at
#    least 50 %); the SITL vehicle stays in the run and in the hierarchy (it has a parent).
#  - It keeps its place: its formation error (its distance from its place relative to its parent,
#    as its controller computes it each step) has a median of at most 0.75 m and a 95th
#    percentile of at most 3 m. Measured (2026-12-16, seed 1): median 0.34 m and 95th percentile
#    1.76 m in one run, 0.39 m and 2.35 m in another (a fresh clone's CI run); the simulated nodes of
#    the same runs: medians 0.00-1.36 m, 95th percentiles 0.10-2.26 m. The large errors come in the
#    Preparation rotations, where a sampling node may not exceed 1.005 m/s (sons.speed_m_s and its
#    margin) and falls behind its place, simulated or not; the real one was commanded 1.0 m/s in
#    those steps and flew 0.99 m/s. The SoNS-RW line turns outside the arena by design
#    (controllers.sons_rw.overshoot_m plus the formation's width: every node went up to 3.0 m out
#    in that run, the SITL vehicle 2.5 m), so the leave margin here is 4 m.
#  - It lands and disarms at the end; the run folder is complete.
# Skipped (exit 77) without ArduCopter SITL.
TEST_NAME="hil_sons"
source "$(dirname "$0")/hil_common.sh"
config="${OUT}/hil_sons.yaml"
cat > "${config}" <<'YAML'
approach: sons-rw
agents: 10
world:
  arena: {size_m: 16}
  region_m: 8.0
  max_time_s: 150
  start: {width_m: 8, depth_m: 2}
lockstep: {join_timeout_s: 180}
hil: {leave_margin_m: 4.0}
vehicle: {autopilot: ardupilot, max_accel_m_s2: 2.0}
controllers:
  sons: {supervisors: 5, sampling_per_supervisor: 1}
YAML
run_hil "${config}" 7 1 --step-logs

check_run_folder
m="${RUN_DIR}/metrics.json"
[ "$(json_field "$m" 'm["failed_agents"]')" = "[]" ] || fail "agents left the run: $(json_field "$m" 'm["failed_agents"]')"
[ "$(json_field "$m" 'm["setup_steps"] > 0')" = "True" ] || fail "no set-up steps: the formation never formed"
[ "$(json_field "$m" 'm["covered_fraction"] >= 0.5')" = "True" ] || fail "the formation did not sweep: $(json_field "$m" 'm["covered_fraction"]')"
"${PYTHON}" - "${RUN_DIR}" <<'PY' || fail "the SITL vehicle did not keep its place (see above)"
import json, statistics, sys
run = sys.argv[1]
def errors(i):
    rows = [json.loads(l) for l in open(f"{run}/steps_{i}.jsonl")][1:]
    return rows, [r["formation_error_m"] for r in rows if "formation_error_m" in r]
rows, real = errors(1)
parents = sum(1 for r in rows if r["command"]["parent"] >= 0)
q = lambda xs, f: sorted(xs)[min(len(xs) - 1, int(f * len(xs)))]
sims = [e for i in range(2, 10) for e in [errors(i)[1]] if e]
print(f"measure: SITL vehicle 1: formation error median {statistics.median(real):.2f} m, 95th percentile {q(real, 0.95):.2f} m "
      f"over {len(real)} steps; with a parent in {parents} of {len(rows)} steps")
print("measure: simulated nodes: medians " + " ".join(f"{statistics.median(e):.2f}" for e in sims) +
      " m; 95th percentiles " + " ".join(f"{q(e, 0.95):.2f}" for e in sims) + " m")
ok = len(real) > 0.8 * len(rows) and parents > 0.9 * len(rows) and statistics.median(real) <= 0.75 and q(real, 0.95) <= 3.0
sys.exit(0 if ok else 1)
PY
judged="$("${PYTHON}" "${here}/hil_judge.py" "${RUN_DIR}" "${OUT}/gcs_1.jsonl" 1 16)" || fail "could not judge the flight"
echo "${judged}" | head -n 1
"${PYTHON}" -c "import json,sys; sys.exit(0 if json.loads(sys.argv[1])['disarmed_at_end'] else 1)" "$(echo "${judged}" | tail -n 1)" ||
  fail "the SITL vehicle did not land and disarm at the end"
echo "PASS: SoNS-RW with a SITL supervisor; covered $(json_field "$m" 'round(100 * m["covered_fraction"], 1)') % in 150 s"
