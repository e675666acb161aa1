"""Judges a real vehicle of a mixed run on its autopilot's own telemetry (tests/sitl/gcs.js log).

The ground station's LOCAL_POSITION_NED is mapped into the arena here, independently of the
world's HilFrame: the pose at arming goes onto the start pose that the world reports in
metrics.json (hil.vehicles[].start), as README "Hardware in the loop" defines the map.

usage: hil_judge.py RUN_DIR GCS_LOG ID ARENA_SIZE_M
Prints "measure ..." lines and, as JSON on the last line, what it measured.
"""
import json
import math
import statistics
import sys


def load(run_dir, gcs_log, vehicle_id):
    metrics = json.load(open(f"{run_dir}/metrics.json"))
    vehicle = next(v for v in metrics["hil"]["vehicles"] if v["id"] == vehicle_id)
    rows = [json.loads(line) for line in open(gcs_log)]
    states = [r for r in rows if r["kind"] == "state" and r.get("x") is not None]
    events = [r for r in rows if r["kind"] == "event"]
    return metrics, vehicle, states, events


def arena_track(vehicle, states, events):
    """(wall, x, y, heading, alt, speed) of every sample while armed, in the arena frame."""
    armed_at = next(e["wall"] for e in events if e["event"] == "armed")
    before = [s for s in states if s["wall"] <= armed_at] or states[:1]
    n0, e0, yaw0 = before[-1]["x"], before[-1]["y"], before[-1]["yaw"]
    start = vehicle["start"]
    turn = math.radians(start["heading_deg"]) + yaw0
    c, s = math.cos(turn), math.sin(turn)
    track = []
    for r in states:
        if r["wall"] < armed_at or not r["armed"]:
            continue
        dn, de = r["x"] - n0, -(r["y"] - e0)  # NED mirrored: x north, y west, counter-clockwise
        x = start["x"] + c * dn - s * de
        y = start["y"] + s * dn + c * de
        heading = math.remainder(turn - r["yaw"], 2 * math.pi)
        track.append((r["wall"], x, y, heading, r["alt"], r["speed"]))
    return track


def outside(x, y, half):
    return max(0.0, abs(x) - half, abs(y) - half)


def turns_at_edges(track, half, near_m=1.5, min_turn_deg=45):
    """Turns of at least min_turn_deg that began within near_m of an edge (0.5 s of heading change)."""
    turns, k = 0, 0
    while k + 5 < len(track):
        dh = abs(math.remainder(track[k + 5][3] - track[k][3], 2 * math.pi))
        edge_gap = half - max(abs(track[k][1]), abs(track[k][2]))
        if dh > math.radians(min_turn_deg) / 2 and edge_gap < near_m:
            turns += 1
            k += 30  # one turn, however long it takes
        else:
            k += 1
    return turns


def main():
    run_dir, gcs_log, vehicle_id, size = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
    metrics, vehicle, states, events = load(run_dir, gcs_log, vehicle_id)
    track = arena_track(vehicle, states, events)
    half = size / 2
    start_wall = track[0][0]
    run = [t for t in track if t[0] - start_wall > 3]  # after the take-off
    worst = max(outside(t[1], t[2], half) for t in run)
    turns = turns_at_edges(run, half)
    alts = [t[4] for t in run]
    speeds = [t[5] for t in run]
    in_rule = sum(1 for t in run if abs(t[4] - 1.5) <= 0.1 and t[5] <= 1.01) / len(run)
    out = {"samples": len(run), "max_outside_m": worst, "edge_turns": turns, "median_alt_m": statistics.median(alts),
           "top_speed_m_s": max(speeds), "sampling_rule_share": in_rule,
           "disarmed_at_end": any(e["event"] == "disarmed" for e in events if e["wall"] > start_wall)}
    print(f"measure vehicle {vehicle_id}: {len(run)} telemetry samples in the arena frame; at most {worst:.2f} m outside the "
          f"{size:g} m arena; {turns} turns begun within 1.5 m of an edge; median altitude {out['median_alt_m']:.2f} m; "
          f"top speed {out['top_speed_m_s']:.2f} m/s; {100 * in_rule:.0f} % of samples meet the sampling rule")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
