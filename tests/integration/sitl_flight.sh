#!/usr/bin/env bash
# sitl_flight.sh BUILD_DIR PROFILE [DOMAIN]
# An RB agent on the MAVLink backend flies a real flight stack (PROFILE ardupilot: ArduCopter SITL
# over tcp://; px4: PX4 SITL with SIH over udp://), started with it, with scripted perception:
#  - it waits until the autopilot is ready, takes control and takes off, with no refused arm;
#  - it flies at least 30 s in GUIDED / OFFBOARD at 1.5 +- 0.2 m (PX4 SIH: 0.8 m, median 0.25 m);
#  - the autopilot's own setpoint is never faster than 1 m/s, and the vehicle's estimate of its
#    speed never above 1.05 m/s (PX4 SIH: 1.10 m/s);
#  - it turns at a scripted boundary detection;
#  - on Ctrl-C it lands and disarms, then exits 130.
# Everything about the flight is judged on the autopilot's own telemetry, read by a ground station
# of the test's own (tests/sitl/gcs.js). Prints the start-up times and the tracking it measured.
# Skipped (exit 77) when the flight stack is not there.
TEST_NAME="sitl_flight.$2"
source "$(dirname "$0")/common.sh"
source "${here}/sitl_common.sh"
profile="$2"
sitl_available "${profile}" || exit 77
DOMAIN="${3:-$(free_domain)}"
RUN_DIR="${OUT}"
mkdir -p "${OUT}/logs"
instance=1

if [ "${profile}" = ardupilot ]; then
  # ArduCopter's EKF takes about 42 s of its own time to use GPS: run that part 10 times faster,
  # then fly at the wall clock's pace (the agent's control loop runs on the wall clock).
  start_sitl ardupilot "${instance}" --speedup 10
  start_gcs flight --speedup-until-boot-s 32
else
  start_sitl px4 "${instance}"
  start_gcs flight
fi
start_agent flight "${profile}" --step-log "${OUT}/steps.jsonl"
started=$(date +%s.%N)
wait_for_log "${OUT}/logs/flight.agent.log" "the controller is in command" 120 || fail "the agent never took control"
cat > "${OUT}/script.yaml" <<'YAML'
# 12 s after the controller takes command: the arena edge 2 cm ahead, for 1 s.
- {at_s: 12, until_s: 13, boundary: [[0.02, -1.0, 0.0]]}
YAML
"$(bin_of perception_publish)" --domain "${DOMAIN}" --agent 0 --script "${OUT}/script.yaml" \
  --log-file "${OUT}/logs/perception.log" > "${OUT}/perception.out" 2>&1 &
AGENT_PIDS+=($!)
sleep 33
kill -INT "${agent_pid}"
expect_exit 130 60 "Ctrl-C in flight"
sleep 1

"${PYTHON}" - "${OUT}" "${profile}" "$(control_mode_of "${profile}")" "${started}" <<'PY' || fail "the flight does not meet the expectations (see above)"
import datetime, json, math, re, statistics, sys
out, profile, control_mode, started = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
rows = [json.loads(l) for l in open(f"{out}/flight.gcs.jsonl")]
states = [r for r in rows if r["kind"] == "state"]
events = [r for r in rows if r["kind"] == "event"]
log = open(f"{out}/logs/flight.agent.log").read().splitlines()
problems = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok: problems.append(what)
def when(pattern):
    """Wall time (epoch s) of the agent's first log line matching pattern."""
    for line in log:
        if re.search(pattern, line):
            hms = line[1:13]
            day = datetime.date.fromtimestamp(started)
            t = datetime.datetime.combine(day, datetime.datetime.strptime(hms, "%H:%M:%S.%f").time()).timestamp()
            return t + 86400 if t < started - 60 else t
    return None
t_found, t_ready, t_armed = when("autopilot found"), when("autopilot ready after"), when("autopilot armed")
t_command, t_stop = when("the controller is in command"), when("stop requested")
check(None not in (t_found, t_ready, t_armed, t_command, t_stop), "the agent found the autopilot, saw it ready, armed, took command, was stopped")
if problems: sys.exit(1)
check(not any("refused COMPONENT_ARM_DISARM" in l for l in log), "no arm request was refused (the agent waited until ready)")
flight = [s for s in states if t_command <= s["wall"] <= t_stop]
check(t_stop - t_command >= 30, f"the controller was in command for {t_stop - t_command:.1f} s")
in_mode = [s for s in flight if s["mode"] == control_mode and s["armed"]]
check(len(in_mode) == len(flight) and len(flight) > 250, f"all {len(flight)} samples of the flight in the control mode, armed")
# Altitude above the take-off point: the estimate's z on the ground (the 2 s before arming) is its
# zero (PX4's local z starts off the ground by up to 0.3 m and jitters before take-off).
t_arm_gcs = next(e["wall"] for e in events if e["event"] == "armed")
ground = statistics.median([s["alt"] for s in states if t_arm_gcs - 2 <= s["wall"] <= t_arm_gcs] or [0.0])
alt_err = [abs(s["alt"] - ground - 1.5) for s in flight]
# PX4 SIH does not hold its own altitude estimate to +-0.2 m (its vertical velocity and position
# estimates disagree by up to 0.4 m/s in flight) and converges slowly to the commanded speed
# (README, "Real flight stacks"): its bounds are wider, and the median is bounded too.
# PX4 SIH's velocity loop also reaches 1 m/s slowly, from below, over 10-20 s, and its estimate
# then wanders a few per cent above it, more on a loaded machine (1.053 m/s in one CI run, while
# its setpoint stayed at 1.000): its bound on the flown speed is wider. The agent's part, never
# asking for more than 1 m/s, is judged on the setpoint the autopilot reports it is following.
alt_tol, alt_median_tol, speed_min, speed_max = (0.2, 0.1, 0.9, 1.05) if profile == "ardupilot" else (0.8, 0.25, 0.75, 1.10)
speeds = [s["speed"] for s in flight]
targets = [s["target_speed"] for s in flight if isinstance(s.get("target_speed"), (float, int))]
check(max(alt_err) <= alt_tol and statistics.median(alt_err) <= alt_median_tol,
      f"altitude within 1.5 +- {alt_tol} m throughout, median error at most {alt_median_tol} m "
      f"(worst {max(alt_err):.3f} m, median {statistics.median(alt_err):.3f} m)")
bad_targets = [s for s in flight if s.get("target_speed") == "nan"]
check(len(targets) > 250 and not bad_targets and max(targets) <= 1.0 + 1e-4,
      f"the autopilot's setpoint never faster than 1 m/s horizontally ({len(targets)} fresh samples of "
      f"POSITION_TARGET_LOCAL_NED, {len(bad_targets)} not finite, top {max(targets, default=float('nan')):.4f} m/s)")
check(max(speeds) <= speed_max, f"never faster than {speed_max:.2f} m/s horizontally (top {max(speeds):.3f} m/s)")
t_edge = t_command + 12  # the perception publisher started about when the controller took command
yaw_before = [s["yaw"] for s in flight if s["wall"] < t_edge - 1]
yaw_after = [s["yaw"] for s in flight if s["wall"] > t_edge + 5]
turn = abs(math.remainder(statistics.median(yaw_after) - statistics.median(yaw_before), 2 * math.pi)) if yaw_before and yaw_after else 0
check(turn > 0.5, f"it turned at the scripted boundary ({math.degrees(turn):.0f} deg)")
straight = [s["speed"] for s in flight if t_command + 3 <= s["wall"] <= t_edge - 0.5]
check(straight and statistics.median(straight) > speed_min, f"it flew the 1 m/s setpoints (median {statistics.median(straight) if straight else 0:.3f} m/s before the boundary)")
after = [s for s in states if s["wall"] > t_stop]
modes_after = [e["to"] for e in events if e["event"] == "mode" and e["wall"] > t_stop]
# On the ground by the autopilot's landing detector (EXTENDED_SYS_STATE ON_GROUND): PX4's height
# estimate drifts by tenths of a metre once landed.
landed = after and not after[-1]["armed"] and after[-1]["landed"] == 1
check(any(e["event"] == "disarmed" and e["wall"] > t_stop for e in events) and landed,
      f"it landed and disarmed after Ctrl-C (modes after the stop: {modes_after}; landed state "
      f"{after[-1]['landed'] if after else 'n/a'}, altitude estimate {after[-1]['alt'] - ground if after else float('nan'):.2f} m)")
t_disarmed = next((e["wall"] for e in events if e["event"] == "disarmed" and e["wall"] > t_stop), None)
q = lambda xs, f: sorted(xs)[min(len(xs) - 1, int(f * len(xs)))]
print(f"measure {profile}: found {t_found - started:.1f} s, ready {t_ready - started:.1f} s, armed {t_armed - started:.1f} s, "
      f"in command {t_command - started:.1f} s after start; landed and disarmed {t_disarmed - t_stop if t_disarmed else float('nan'):.1f} s after Ctrl-C")
print(f"measure {profile}: altitude error median {statistics.median(alt_err):.3f} m, 95th pct {q(alt_err, 0.95):.3f} m, worst {max(alt_err):.3f} m; "
      f"horizontal speed on straight legs median {statistics.median(straight):.3f} m/s ({min(straight):.3f}-{max(straight):.3f}), top {max(speeds):.3f} m/s, setpoint top {max(targets, default=float('nan')):.4f} m/s; "
      f"sampling-valid (|alt-1.5|<=0.1, speed<=1.01) {100 * sum(1 for e, s in zip(alt_err, flight) if e <= 0.1 and s['speed'] <= 1.01) / len(flight):.0f} % of the flight")
sys.exit(1 if problems else 0)
PY
grep -o "MAVLink frames.*" "${OUT}/logs/flight.agent.log" | sed 's/^/measure link: /'
bad_crc="$(grep -o 'bad CRC [0-9]*' "${OUT}/logs/flight.agent.log" | awk '{print $3}')"
[ "${bad_crc}" = 0 ] || fail "the agent's link counted ${bad_crc} frames with a bad CRC"
echo "PASS: ${profile}"
