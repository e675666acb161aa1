#!/usr/bin/env bash
# test_mavlink_landing.sh BUILD_DIR
# A landing that always gets down (docs/SAFETY.md), against the fake autopilot made to refuse each
# way down before the one tested; Ctrl-C in flight each time, and the agent must exit 130 with the
# vehicle disarmed on the ground:
#  - PX4 answers NAV_LAND with UNSUPPORTED: the agent asks for AUTO.LAND, which lands it;
#  - PX4 also denies AUTO.LAND: the agent descends on its own setpoints in OFFBOARD, then disarms;
#  - ArduPilot answers neither NAV_LAND nor LAND (over tcp://): the same after both time-outs.
# In every case the setpoints never pause long enough for the fake's offboard-loss failsafe
# (0.5 s, as PX4's COM_OF_LOSS_T) until the autopilot shows its land mode or disarms.
source "$(dirname "$0")/common.sh"
DOMAIN=194  # fixed: it runs beside the other wall-clock tests (tests/CMakeLists.txt)
source "${here}/fake_flight.sh"

# land NAME EXPECT_LAND_MODE: Ctrl-C 2 s into the flight, then the checks on the fake's log.
land() {
  wait_for_log "${OUT}/logs/$1.agent.log" "the controller is in command" 40 || fail "$1: the agent never took control"
  sleep 2
  kill -INT "${agent_pid}"
  expect_exit 130 45 "$1: Ctrl-C in flight"
  "${PYTHON}" - "${OUT}/logs/$1.fake.log" "$2" <<'PY' || fail "$1: the landing went wrong (see above)"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
expect_land_mode = sys.argv[2] == "yes"
events = [r for r in rows if r["kind"] == "event"]
states = [r for r in rows if r["kind"] == "state"]
problems = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok: problems.append(what)
asked = next((e["t"] for e in events if e["event"] == "refused" and e["command"] == 21), None)
check(asked is not None, "NAV_LAND was asked and refused")
land_mode = next((e["t"] for e in events if e["event"] == "mode" and e["to"] == "LAND"), None)
disarmed = next((e for e in events if e["event"] == "disarmed"), None)
check(disarmed is not None, f"disarmed ({disarmed['reason'] if disarmed else 'never'})")
check((land_mode is not None) == expect_land_mode, f"the autopilot's LAND mode {'entered' if land_mode else 'never entered'}")
if asked is not None and disarmed is not None:
    # Until the autopilot has taken over (its LAND mode, or disarmed on the ground) no failsafe, no
    # other mode, and setpoints all the time. (Once disarmed the fake's offboard loss may follow.)
    until = min(t for t in (land_mode, disarmed["t"]) if t is not None)
    check(not [e for e in events if e["event"] == "offboard_lost" and e["t"] <= until], "no offboard-loss failsafe")
    modes = [e["to"] for e in events if e["event"] == "mode" and asked <= e["t"] <= until]
    check(set(modes) <= {"LAND"}, f"no mode but LAND after Ctrl-C ({modes})")
    counts = [(r["t"], r["setpoints"]) for r in states if asked - 0.5 <= r["t"] <= until]
    last_new, gap = counts[0][0], 0.0
    for (t0, c0), (t1, c1) in zip(counts, counts[1:]):
        if c1 > c0: last_new = t1
        gap = max(gap, t1 - last_new)
    check(gap < 0.5, f"setpoints every step from Ctrl-C until the autopilot took over (longest pause {gap:.2f} s)")
last = states[-1]
check(not last["armed"] and last["alt"] < 0.05, f"on the ground, disarmed (alt {last['alt']:.2f} m)")
sys.exit(1 if problems else 0)
PY
}

fly px4_refused px4 --ready-after-s 1 --refuse-land unsupported
land px4_refused yes
grep -q "landing (land mode): NAV_LAND refused (unsupported, result 3): asking for the autopilot's AUTO.LAND mode" \
  "${OUT}/logs/px4_refused.agent.log" || fail "the fallback to AUTO.LAND was not logged"
echo "ok   px4: NAV_LAND refused, AUTO.LAND asked for and landed, setpoints until then"

fly px4_descent px4 --ready-after-s 1 --refuse-land unsupported --refuse-land-mode denied
land px4_descent no
grep -q "landing (own descent): AUTO.LAND mode refused (denied, result 2): descending on our own setpoints" \
  "${OUT}/logs/px4_descent.agent.log" || fail "the fallback to the own descent was not logged"
grep -q '"event":"disarmed","reason":"command"' "${OUT}/logs/px4_descent.fake.log" || fail "the agent did not disarm on the ground"
echo "ok   px4: NAV_LAND and AUTO.LAND refused, descended on its own setpoints and disarmed"

printf 'vehicle:\n  land_command_timeout_s: 2\n  land_mode_timeout_s: 2\n' > "${OUT}/short.yaml"
AGENT_CONFIG="${OUT}/short.yaml" LINK=tcp fly apm_unanswered ardupilot --ready-after-s 1 --refuse-land unanswered \
  --refuse-land-mode unanswered
land apm_unanswered no
for line in "NAV_LAND did not land it within vehicle.land_command_timeout_s = 2 s (unanswered)" \
  "LAND mode not shown within vehicle.land_mode_timeout_s = 2 s (unanswered): descending"; do
  grep -qF "${line}" "${OUT}/logs/apm_unanswered.agent.log" || fail "not logged: ${line}"
done
echo "ok   ardupilot: NAV_LAND and LAND unanswered, each given up after its time-out, descended and disarmed"
echo "PASS"
