"""sons-arw's ablation: the full rule set, then one rule off at a time, and its turn tip speed.

Each variant is a scenario override in deploy/configs/sons_arw/ run with the experiment runner
(same seeds as the paper's evaluation); the table of means is printed and written as ablation.md
and ablation.csv. Interrupt at any time; the same command resumes.
"""
import argparse
import csv
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "deploy" / "configs" / "sons_arw"
# (name in the table, override file or None for the defaults)
VARIANTS = [
    ("all rules (turn tip 1.25 m/s)", None),
    ("without keep_inside (legs end and turns as SoNS-RW's)", "without_keep_inside.yaml"),
    ("without pivot_turns (turns about the brain, after backing off)", "without_pivot_turns.yaml"),
    ("without edge_strips", "without_edge_strips.yaml"),
    ("without fresh_heading (uniform random heading)", "without_fresh_heading.yaml"),
    ("without sample_near_pivot", "without_sample_near_pivot.yaml"),
    ("turn tip 1.0 m/s (no pause)", "tip_speed_1.0.yaml"),
    ("turn tip 1.5 m/s", "tip_speed_1.5.yaml"),
    ("turn tip 2.0 m/s (the default before the arena suite)", "tip_speed_2.0.yaml"),
    ("turn tip 2.5 m/s", "tip_speed_2.5.yaml"),
    ("turn tip 3.0 m/s (SoNS-RW's preparation speed)", "tip_speed_3.0.yaml"),
    ("without crab_legs (and so without corner sweeps)", "without_crab_legs.yaml"),
    ("without observed_memory (the formation's places marked swept)", "without_observed_memory.yaml"),
    ("without restrip (no tail strips)", "without_restrip.yaml"),
    ("without shift_back", "without_shift_back.yaml"),
    ("revisit_value 1 (swept ground as fresh as new after the horizon)", "revisit_1.yaml"),
    ("inside_margin_m 0.5", "inside_margin_0.5.yaml"),
    ("with fresh_targets (aimed legs in the tail; off by default)", "fresh_targets.yaml"),
    ("scattered start", "scattered.yaml"),
]


def parse_args(argv):
    p = argparse.ArgumentParser(prog="deploy/sons_arw_ablation.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=30, help="seeded runs per variant (default 30)")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "sons-arw-ablation", help="results folder")
    p.add_argument("--build-dir", type=Path, default=ROOT / "build", help="where the executables are")
    p.add_argument("--publish", type=Path, help="also copy ablation.md and ablation.csv here")
    p.add_argument("--check-only", action="store_true", help="check the options and exit (sons_arw_ablation.sh does it before its set-up)")
    args = p.parse_args(argv)
    if args.runs < 1:
        print(f"ablation: --runs must be at least 1, got {args.runs}", file=sys.stderr)
        sys.exit(2)
    return args


def slug(override):
    return "defaults" if override is None else Path(override).stem


def run_variant(args, override):
    out = args.out / slug(override)
    cmd = [sys.executable, str(ROOT / "deploy" / "experiment" / "experiment.py"), "--approaches", "sons-arw",
           "--runs", str(args.runs), "--out", str(out), "--build-dir", str(args.build_dir)]
    if override is not None:
        cmd += ["--scenario", str(CONFIGS / override)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out / "summary.csv") as f:
        return next(r for r in csv.DictReader(f) if r["approach"] == "sons-arw")


def fmt(value, digits):
    try:
        return f"{float(value):.{digits}f}"
    except ValueError:
        return "-"


def main(argv):
    args = parse_args(argv)
    if args.check_only:
        return 0
    rows = []
    for i, (name, override) in enumerate(VARIANTS, 1):
        print(f"ablation: [{i}/{len(VARIANTS)}] {name}", flush=True)
        r = run_variant(args, override)
        rows.append({"variant": name, "override": override or "", **{k: r[k] for k in
                     ("runs", "completed", "cct_s_mean", "cct_s_sd", "tcu_mean", "lcu_mean", "max_outside_m_max")}})
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "ablation.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| sons-arw variant | completed | CCT s mean | SD | TCU | LCU | max outside m |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['completed']}/{r['runs']} | {fmt(r['cct_s_mean'], 1)} | "
                     f"{fmt(r['cct_s_sd'], 1)} | {fmt(r['tcu_mean'], 3)} | {fmt(r['lcu_mean'], 3)} | "
                     f"{fmt(r['max_outside_m_max'], 2)} |")
    table = "\n".join(lines) + "\n"
    (args.out / "ablation.md").write_text(table)
    print(table, end="")
    if args.publish:
        args.publish.mkdir(parents=True, exist_ok=True)
        for name in ("ablation.md", "ablation.csv"):
            (args.publish / name).write_bytes((args.out / name).read_bytes())
    print(f"ablation: wrote ablation.md and ablation.csv in {args.out}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except subprocess.CalledProcessError as e:
        print(f"ablation: a variant's experiment failed (exit {e.returncode})", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        print("ablation: interrupted; the same command resumes", file=sys.stderr)
        sys.exit(130)
