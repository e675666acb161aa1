"""What a real autopilot changes: mixed runs with K ArduCopter SITL vehicles among the simulated UAVs
(deploy/hil.sh), for each approach, K and seed; then the coverage metrics, the real vehicles'
tracks against the simulated ones, and the CPU that each SITL vehicle costs.

usage: deploy/hil_compare.sh [--k 0,1,3] [--approaches rb,sons-rw] [--seeds 1,2,3]
                             [--config deploy/configs/hil.yaml] [--out DIR] [--lanes 2] [--fast-boot]
  --lanes N    runs side by side (each its own DDS domain and SITL instances)
  --fast-boot  ArduCopter's EKF warm-up at 10x, set back to 1x at 32 s of its time by a ground
               station (tests/sitl/gcs.js, needs the test set-up's node-mavlink), which also logs
               every SITL vehicle's own telemetry (gcs_<id>.jsonl in the run folder)
Writes DIR/hil_compare.json, DIR/hil_compare.csv and DIR/hil_compare.png; a run whose folder
already has metrics.json is not run again.
"""
import argparse
import csv
import json
import math
import statistics
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from experiment import APPROACHES

ROOT = Path(__file__).resolve().parents[2]
GCS_JS = ROOT / "tests" / "sitl" / "gcs.js"


def cpu_seconds(pid):
    """utime + stime of a live process, s."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / 100.0
    except (OSError, IndexError, ValueError):
        return None


def cmdline(pid):
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return []


class CpuWatch(threading.Thread):
    """Keeps the last CPU time of every process of one run (by its DDS domain or SITL folder)."""

    def __init__(self, run_dir, domain):
        super().__init__(daemon=True)
        self.run_dir, self.domain = str(run_dir).encode(), str(domain).encode()
        self.last, self.kind = {}, {}
        self.done = threading.Event()

    def classify(self, argv):
        if not argv or not any(self.run_dir in a for a in argv) and self.domain not in argv:
            return None
        name = Path(argv[0].decode(errors="replace")).name
        if name == "arducopter":
            return "sitl"
        if name == "agent":
            return "real_agent" if b"mavlink" in argv else "sim_agent"
        if name in ("worldsim", "monitor"):
            return name
        return None

    def run(self):
        while not self.done.is_set():
            for p in Path("/proc").iterdir():
                if not p.name.isdigit():
                    continue
                pid = int(p.name)
                kind = self.kind.get(pid) or self.classify(cmdline(pid))
                if kind is None:
                    continue
                self.kind[pid] = kind
                cpu = cpu_seconds(pid)
                if cpu is not None:
                    self.last[pid] = cpu
            self.done.wait(1.0)

    def totals(self):
        out = {}
        for pid, cpu in self.last.items():
            out[self.kind[pid]] = out.get(self.kind[pid], 0.0) + cpu
        return out


def run_one(args, approach, k, seed, lane):
    name = f"{approach}-k{k}-s{seed}"
    run_dir = args.out / name
    if (run_dir / "metrics.json").is_file():
        return name
    domain = 120 + lane
    instance = 20 + 5 * lane
    real = list(range(k))
    gcs = []
    run_dir.mkdir(parents=True, exist_ok=True)
    watch = CpuWatch(run_dir, domain)
    watch.start()
    cmd = ["bash", str(ROOT / "deploy" / "hil.sh"), "--sitl", str(k), "--approach", approach, "--seed", str(seed),
           "--config", str(args.config), "--out", str(run_dir), "--domain", str(domain), "--first-instance",
           str(instance), "--no-setup", "--no-http", "--step-logs"]
    if args.fast_boot and k:
        cmd += ["--sitl-arg", "--speedup", "--sitl-arg", "10"]
        for j, vid in enumerate(real):
            gcs.append(subprocess.Popen(["node", str(GCS_JS), "--connect", f"tcp://127.0.0.1:{5762 + 10 * (instance + j)}",
                                         "--log", str(run_dir / f"gcs_{vid}.jsonl"), "--speedup-until-boot-s", "32"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    started = time.monotonic()
    with open(run_dir / "hil_compare.log", "w") as log:
        status = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    wall = time.monotonic() - started
    for g in gcs:
        g.terminate()
    watch.done.set()
    watch.join()
    (run_dir / "cpu.json").write_text(json.dumps({"wall_s": wall, "cpu_s": watch.totals(), "exit": status}))
    print(f"hil_compare: {name}: exit {status} after {wall:.0f} s", flush=True)
    return name


def coverage_at(run_dir, t):
    best = 0.0
    with open(run_dir / "coverage.csv") as f:
        for row in csv.DictReader(f):
            if float(row["t_s"]) <= t:
                best = float(row["covered_fraction"])
    return best


def track_stats(run_dir, real_ids, n_agents):
    """Per-UAV path length (tracks.csv for real vehicles; the rest from the run's total)."""
    m = json.loads((run_dir / "metrics.json").read_text())
    real_len = {}
    if real_ids and (run_dir / "tracks.csv").is_file():
        prev = {}
        with open(run_dir / "tracks.csv") as f:
            for row in csv.DictReader(f):
                i, p = int(row["id"]), (float(row["x"]), float(row["y"]))
                if row["alive"] == "1" and i in prev:
                    real_len[i] = real_len.get(i, 0.0) + math.dist(p, prev[i])
                prev[i] = p
    total = m["distance_flown_m"]
    sims = n_agents - len(real_ids)
    sim_mean = (total - sum(real_len.values())) / sims if sims else None
    return real_len, sim_mean


def formation_errors(run_dir, ids):
    errors = []
    for i in ids:
        path = run_dir / f"steps_{i}.jsonl"
        if not path.is_file():
            continue
        with open(path) as f:
            for line in f:
                e = json.loads(line).get("formation_error_m")
                if e is not None:
                    errors.append(e)
    return errors


def pct(xs, q):
    return sorted(xs)[min(len(xs) - 1, int(q * len(xs)))] if xs else None


def summarise(args):
    rows = []
    for approach in args.approaches:
        for k in args.k:
            for seed in args.seeds:
                run_dir = args.out / f"{approach}-k{k}-s{seed}"
                if not (run_dir / "metrics.json").is_file():
                    continue
                m = json.loads((run_dir / "metrics.json").read_text())
                cpu = json.loads((run_dir / "cpu.json").read_text()) if (run_dir / "cpu.json").is_file() else {}
                real = list(range(k))
                real_len, sim_len = track_stats(run_dir, real, m["agents"])
                vehicles = (m.get("hil") or {}).get("vehicles", [])
                sons = approach.startswith("sons")
                real_err = formation_errors(run_dir, real) if sons else []
                sim_err = formation_errors(run_dir, [i for i in range(m["agents"]) if i not in real]) if sons else []
                cpu_s = cpu.get("cpu_s", {})
                wall = cpu.get("wall_s") or 1
                rows.append({
                    "approach": approach, "k": k, "seed": seed, "completed": m["completed"], "cct_s": m["cct_s"],
                    "tcu": m["tcu"], "lcu": m["lcu"], "covered": m["covered_fraction"],
                    "covered_60s": coverage_at(run_dir, 60), "covered_120s": coverage_at(run_dir, 120),
                    "covered_240s": coverage_at(run_dir, 240), "max_outside_m": m.get("max_outside_m"),
                    "failed": [f["id"] for f in m["failed_agents"]],
                    "real_path_m_per_100s": (statistics.mean(real_len.values()) * 100 / max(m["time_s"], 1)) if real_len else None,
                    "sim_path_m_per_100s": (sim_len * 100 / max(m["time_s"], 1)) if sim_len is not None else None,
                    "real_visits": [v["cell_visits"] for v in vehicles],
                    "real_max_outside_m": max([v["max_outside_m"] for v in vehicles], default=None),
                    "real_formation_error_median_m": statistics.median(real_err) if real_err else None,
                    "real_formation_error_p95_m": pct(real_err, 0.95),
                    "sim_formation_error_median_m": statistics.median(sim_err) if sim_err else None,
                    "sim_formation_error_p95_m": pct(sim_err, 0.95),
                    "wall_s": wall,
                    "cpu_pct_sitl_per_vehicle": 100 * cpu_s.get("sitl", 0) / wall / k if k else None,
                    "cpu_pct_real_agent_per_vehicle": 100 * cpu_s.get("real_agent", 0) / wall / k if k else None,
                    "cpu_pct_sim_agent_per_uav": 100 * cpu_s.get("sim_agent", 0) / wall / max(m["agents"] - k, 1),
                    "cpu_pct_world": 100 * cpu_s.get("worldsim", 0) / wall,
                })
    return rows


def figure(args, rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(args.approaches) + 1, figsize=(5 * (len(args.approaches) + 1), 4))
    colours = {0: "tab:blue", 1: "tab:orange", 3: "tab:red"}
    for ax, approach in zip(axes, args.approaches):
        for k in args.k:
            for seed in args.seeds:
                run_dir = args.out / f"{approach}-k{k}-s{seed}"
                if not (run_dir / "coverage.csv").is_file():
                    continue
                t, c = [], []
                with open(run_dir / "coverage.csv") as f:
                    for row in csv.DictReader(f):
                        t.append(float(row["t_s"]))
                        c.append(100 * float(row["covered_fraction"]))
                ax.plot(t, c, color=colours.get(k, "k"), alpha=0.8, label=f"K={k}" if seed == args.seeds[0] else None)
        ax.set_title(f"{approach}: coverage, K SITL vehicles of 10")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("covered (%)")
        ax.grid(alpha=0.3)
        ax.legend()
    ax = axes[-1]
    shown = False
    for approach in args.approaches:
        run_dir = args.out / f"{approach}-k1-s{args.seeds[0]}"
        if shown or not (run_dir / "tracks.csv").is_file():
            continue
        xs, ys = [], []
        with open(run_dir / "tracks.csv") as f:
            for row in csv.DictReader(f):
                if row["alive"] == "1":
                    xs.append(float(row["x"]))
                    ys.append(float(row["y"]))
        ax.plot(xs, ys, color="tab:orange", lw=1, label=f"SITL vehicle 0 ({approach}, seed {args.seeds[0]})")
        shown = True
    half = 8
    ax.plot([-half, half, half, -half, -half], [-half, -half, half, half, -half], color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_title("a real vehicle's track in the arena")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(args.out / "hil_compare.png", dpi=110)


def main(argv):
    p = argparse.ArgumentParser(prog="deploy/hil_compare.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--k", default="0,1,3")
    p.add_argument("--approaches", default="rb,sons-rw")
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--config", type=Path, default=ROOT / "deploy" / "configs" / "hil.yaml")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "hil_compare")
    p.add_argument("--lanes", type=int, default=2)
    p.add_argument("--fast-boot", action="store_true")
    p.add_argument("--check-only", action="store_true", help="check the options and exit (hil_compare.sh does it before its set-up)")
    args = p.parse_args(argv)
    try:
        args.k = [int(x) for x in args.k.split(",")]
        args.seeds = [int(x) for x in args.seeds.split(",")]
    except ValueError:
        print("hil_compare: --k and --seeds take comma-separated integers", file=sys.stderr)
        return 2
    args.approaches = args.approaches.split(",")
    unknown = [a for a in args.approaches if a not in APPROACHES]
    if unknown:
        print(f"hil_compare: --approaches: unknown approach '{unknown[0]}' (known: {', '.join(APPROACHES)})", file=sys.stderr)
        return 2
    if min(args.k) < 0 or min(args.seeds) < 0 or args.lanes < 1:
        print("hil_compare: --k and --seeds take integers >= 0, --lanes an integer >= 1", file=sys.stderr)
        return 2
    if not args.config.is_file():
        print(f"hil_compare: cannot read the config {args.config}", file=sys.stderr)
        return 2
    if args.check_only:
        return 0
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        print(f"hil_compare: cannot make {args.out}: {e.strerror}", file=sys.stderr)
        return 2
    jobs = [(a, k, s) for a in args.approaches for s in args.seeds for k in args.k]
    # One lane per approach keeps long and short runs apart; each lane has its own domain and SITL ports.
    lanes = max(1, min(args.lanes, len(jobs)))
    with ThreadPoolExecutor(lanes) as pool:
        futures = [pool.submit(lambda j=j: [run_one(args, *job, lane=j) for job in jobs[j::lanes]]) for j in range(lanes)]
        for f in futures:
            f.result()
    rows = summarise(args)
    (args.out / "hil_compare.json").write_text(json.dumps(rows, indent=1))
    if rows:
        with open(args.out / "hil_compare.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        figure(args, rows)
    for r in rows:
        print(f"{r['approach']:8} K={r['k']} seed {r['seed']}: covered {100 * r['covered']:.1f} % (120 s {100 * r['covered_120s']:.1f} %), "
              f"CCT {r['cct_s']}, TCU {r['tcu']:.3f}, LCU {r['lcu']:.3f}, failed {r['failed']}")
    print(f"hil_compare: {args.out / 'hil_compare.json'}, {args.out / 'hil_compare.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
