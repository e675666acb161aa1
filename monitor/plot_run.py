#!/usr/bin/env python3
"""Draws heatmap.png (visits per cell) and coverage.png (covered fraction over time) for a run folder."""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(run_dir: Path) -> None:
    metrics = json.loads((run_dir / "metrics.json").read_text())
    cells = read_csv(run_dir / "visits.csv")
    xs = sorted({float(c["x"]) for c in cells})
    ys = sorted({float(c["y"]) for c in cells})
    col = {x: i for i, x in enumerate(xs)}
    row = {y: i for i, y in enumerate(ys)}
    grid = [[float("nan")] * len(xs) for _ in ys]
    for c in cells:
        grid[row[float(c["y"])]][col[float(c["x"])]] = int(c["visits"])
    step = xs[1] - xs[0] if len(xs) > 1 else 1.0
    extent = [xs[0] - step / 2, xs[-1] + step / 2, ys[0] - step / 2, ys[-1] + step / 2]

    title = f"{metrics['approach']}, seed {metrics['seed']}, {metrics['agents']} UAVs"
    cct = metrics.get("cct_s")
    subtitle = (f"CCT {cct:.1f} s, TCU {metrics['tcu']:.3f}, LCU {metrics['lcu']:.3f}" if cct is not None
                else f"incomplete: {100 * metrics['covered_fraction']:.1f} % covered")

    fig, ax = plt.subplots(figsize=(6, 5.2))
    im = ax.imshow(grid, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
    fig.colorbar(im, ax=ax, label="visits per cell")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{title}\n{subtitle}", fontsize=10)
    fig.tight_layout()
    fig.savefig(run_dir / "heatmap.png", dpi=110)
    plt.close(fig)

    cov = read_csv(run_dir / "coverage.csv")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([float(r["t_s"]) for r in cov], [100 * float(r["covered_fraction"]) for r in cov])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("cells covered (%)")
    ax.set_ylim(0, 101)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(run_dir / "coverage.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print("usage: plot_run.py RUN_DIR   (draws RUN_DIR/heatmap.png and RUN_DIR/coverage.png)")
        sys.exit(0 if len(sys.argv) == 2 else 2)
    main(Path(sys.argv[1]))
