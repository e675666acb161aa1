"""Summarises deploy/bench.sh's measurements: a table on stdout, the figures as JSON, a PNG.

Usage: bench_report.py FIGURES.jsonl --json OUT.json --png OUT.png [--steps N]
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def seconds(hms: str) -> float:
    t = datetime.strptime(hms, "%H:%M:%S.%f")
    return t.hour * 3600 + t.minute * 60 + t.second + t.microsecond / 1e6


def machine() -> dict:
    model = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=False).stdout.strip()
    except OSError:
        rev = ""
    return {"cpu": model, "cores": os.cpu_count(), "kernel": platform.release(), "git_revision": rev,
            "date": datetime.now().isoformat(timespec="seconds")}


def median_rate(floor_runs: list[dict]) -> float:
    """The median steps/s of a floor's runs, 0 if it has none."""
    return statistics.median(f["result"]["steps_per_s"] for f in floor_runs) if floor_runs else 0


def summarise(rows: list[dict]) -> dict:
    floors_of, udp_floors_of, runs_of, inproc = {}, {}, {}, []
    for r in rows:
        if r["kind"] == "pipe_floor":
            floors_of.setdefault(r["agents"], []).append(r)
        elif r["kind"] == "udp_floor":
            udp_floors_of.setdefault(r["agents"], []).append(r)
        elif r["kind"] == "dds":
            # Rows from before lockstep.transport existed were all over DDS.
            runs_of.setdefault((r["agents"], r.get("transport", "dds")), []).append(r)
        elif r["kind"] == "inprocess":
            inproc.append(r)
    sizes = []
    for (n, transport) in sorted(runs_of, key=lambda k: (k[0], k[1] != "dds")):
        runs, floors = runs_of[(n, transport)], floors_of.get(n, [])
        ok = [r for r in runs if r["exit"] == 0 and r["joined"] == n]
        rates = [r["steps_per_s"] for r in ok]
        floor = median_rate(floors)
        udp_floor = median_rate(udp_floors_of.get(n, []))  # none in benchmarks from before it was measured
        joins = [seconds(r["lockstep_start"]) - seconds(r["world_start"]) for r in ok if r["lockstep_start"]]
        rate = statistics.median(rates) if rates else 0
        sizes.append({
            "agents": n, "transport": transport, "runs": len(runs), "runs_all_joined": len(ok),
            "over_local_link": [r.get("over_local_link", 0) for r in runs],
            "dds_steps_per_s": rate, "dds_steps_per_s_runs": [r["steps_per_s"] for r in runs],
            "pipe_floor_steps_per_s": floor, "ratio_to_floor": rate / floor if floor else 0,
            # The UDP floor bounds the steps that cross UDP, not the local link's pipes.
            "udp_floor_steps_per_s": udp_floor,
            "ratio_to_udp_floor": rate / udp_floor if udp_floor and transport == "dds" else None,
            "join_s": statistics.median(joins) if joins else None,
            "world_rss_mb": max((r["world_rss_kb"] for r in runs), default=0) / 1024,
            "agent_rss_mb": max((r["agent_rss_kb"] for r in runs), default=0) / 1024,
            # Rows from before PSS was sampled have none.
            "agent_pss_mb": max((r.get("agent_pss_kb", 0) for r in runs), default=0) / 1024,
            "swarm_pss_mb": max((r.get("swarm_pss_kb", 0) for r in runs), default=0) / 1024,
        })
    # In-process: the median of the runs of one size, approach and recording (a VM's rate varies).
    groups = {}
    for r in inproc:
        groups.setdefault((r["agents"], r["approach"], r["recording"]), []).append(r)
    inprocess = [{"agents": n, "approach": a, "recording": rec, "runs": len(g),
                  "steps_per_s": statistics.median(r["steps_per_s"] for r in g),
                  "steps_per_s_runs": [r["steps_per_s"] for r in g],
                  "rss_mb": max(r["rss_kb"] for r in g) / 1024} for (n, a, rec), g in groups.items()]
    return {"machine": machine(), "dds": sizes, "inprocess": inprocess}


def print_table(s: dict) -> None:
    m = s["machine"]
    print(f"bench on {m['cpu']} ({m['cores']} cores), kernel {m['kernel']}, revision {m['git_revision']}")
    if s["dds"]:
        print(f"{'agents':>7} {'transport':>9} {'steps/s':>8} {'pipe floor':>11} {'ratio':>6} {'UDP floor':>10} "
              f"{'ratio':>6} {'join s':>7} "
              f"{'world MB':>9} {'agent MB':>9} {'agent PSS':>9} {'all PSS':>8} {'runs ok':>8}")
        for d in s["dds"]:
            join = f"{d['join_s']:.1f}" if d["join_s"] is not None else "-"
            udp_ratio = f"{d['ratio_to_udp_floor']:.0%}" if d["ratio_to_udp_floor"] is not None else "-"
            print(f"{d['agents']:>7} {d['transport']:>9} {d['dds_steps_per_s']:>8.0f} {d['pipe_floor_steps_per_s']:>11.0f} "
                  f"{d['ratio_to_floor']:>6.0%} {d['udp_floor_steps_per_s']:>10.0f} {udp_ratio:>6} "
                  f"{join:>7} {d['world_rss_mb']:>9.1f} {d['agent_rss_mb']:>9.1f} "
                  f"{d['agent_pss_mb']:>9.1f} {d['swarm_pss_mb']:>8.0f} {d['runs_all_joined']:>4}/{d['runs']}")
    if s["inprocess"]:
        print(f"{'UAVs':>7} {'in-process':>22} {'steps/s':>10} {'RSS MB':>7}")
        for r in s["inprocess"]:
            what = r["approach"] + (", recording" if r["recording"] else "")
            print(f"{r['agents']:>7} {what:>22} {r['steps_per_s']:>10.0f} {r['rss_mb']:>7.1f}")


def plot(s: dict, png: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    floor = {d["agents"]: d["pipe_floor_steps_per_s"] for d in s["dds"]}
    if floor:
        n = sorted(floor)
        ax.plot(n, [floor[k] for k in n], "k--o", label="pipe floor (OS, same run)")
    udp = {d["agents"]: d["udp_floor_steps_per_s"] for d in s["dds"] if d["udp_floor_steps_per_s"]}
    if udp:
        n = sorted(udp)
        ax.plot(n, [udp[k] for k in n], ":", color="0.4", marker="v", label="UDP floor (DDS's transport, same run)")
    labels = {"dds": ("C0-o", "lockstep, steps over DDS"), "local": ("C1-^", "lockstep, steps over the local link")}
    for transport, (style, label) in labels.items():
        mine = [d for d in s["dds"] if d["transport"] == transport]
        if mine:
            ax.plot([d["agents"] for d in mine], [max(d["dds_steps_per_s"], 1e-3) for d in mine], style, label=label)
    rb = sorted((r for r in s["inprocess"] if r["approach"] == "rb" and not r["recording"]), key=lambda r: r["agents"])
    if rb:
        ax.plot([r["agents"] for r in rb], [r["steps_per_s"] for r in rb], "C2-s", label="in-process, RB")
    ax.set_xscale("log")
    ax.set_yscale("log")
    sizes = sorted({d["agents"] for d in s["dds"]} | {r["agents"] for r in rb})
    if sizes:
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_xlabel("UAVs (one process each, or in one process)" if s["inprocess"] and s["dds"]
                  else "UAVs (one process each)" if s["dds"] else "UAVs (in one process)")
    ax.set_ylabel("control steps per second")
    m = s["machine"]
    ax.set_title(f"swarmsweep lockstep throughput, {m['cores']} cores ({m['git_revision']})", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main(argv):
    p = argparse.ArgumentParser(prog="bench_report.py", description=__doc__.splitlines()[0])
    p.add_argument("figures", type=Path)
    p.add_argument("--json", type=Path, required=True)
    p.add_argument("--png", type=Path, required=True)
    p.add_argument("--steps", type=int, default=0)
    a = p.parse_args(argv)
    rows = [json.loads(line) for line in a.figures.read_text().splitlines() if line.strip()]
    s = summarise(rows)
    s["steps_per_run"] = a.steps
    s["raw"] = rows
    print_table(s)
    a.json.write_text(json.dumps(s, indent=2) + "\n")
    plot(s, a.png)
    print(f"bench: figures {a.json}, plot {a.png}")


if __name__ == "__main__":
    main(sys.argv[1:])
