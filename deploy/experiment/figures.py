"""The experiment's figures, like the paper's: mean coverage over time, violin plots of CCT, TCU
and LCU, and a mean visit-count heatmap per approach (PNG, Debian's matplotlib)."""
import concurrent.futures
import math
import multiprocessing
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from summary import PAPER_NAMES, ordered  # noqa: E402


def _label(approach):
    return PAPER_NAMES.get(approach, approach)


def read_columns(path, names):
    """The named columns of a CSV file with a header line, as float arrays (numpy's C parser:
    about 10x Python's csv module on the 180 runs' files)."""
    with open(path) as f, warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # a header alone: no rows, said as a warning
        header = f.readline().strip().split(",")
        index = [header.index(n) for n in names]
        table = np.loadtxt(f, delimiter=",", usecols=index, ndmin=2, dtype=float)
    return tuple(table[:, k] for k in range(len(names)))


def read_coverage(path):
    return read_columns(path, ("t_s", "covered_fraction"))


def read_visits(path):
    return read_columns(path, ("x", "y", "visits"))


def coverage_over_time(folders_by_approach, path):
    """Mean covered fraction against time; a finished run keeps its last value."""
    curves = {a: [read_coverage(f / "coverage.csv") for f in fs] for a, fs in folders_by_approach.items()}
    t_end = max((t[-1] for runs in curves.values() for t, _ in runs if len(t)), default=1.0)
    grid = np.linspace(0, t_end, 600)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for approach in ordered(curves):
        runs = [np.interp(grid, t, c, right=c[-1]) for t, c in curves[approach] if len(t)]
        if runs:
            ax.plot(grid, 100 * np.mean(runs, axis=0), label=f"{_label(approach)} ({len(runs)} runs)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("mean coverage completeness (%)")
    ax.set_ylim(0, 101)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def violins(records_by_approach, path):
    """One panel each for CCT (s, completed runs only), TCU and LCU."""
    approaches = ordered(records_by_approach)
    panels = [("CCT (s)", lambda r: r["cct_s"] if r.get("completed") else None),
              ("TCU", lambda r: r["tcu"]), ("LCU", lambda r: r["lcu"])]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, (title, value) in zip(axes, panels):
        data, labels = [], []
        for a in approaches:
            vals = [v for v in (value(r) for r in records_by_approach[a]) if v is not None and not math.isnan(v)]
            if vals:
                data.append(vals)
                labels.append(_label(a))
        positions = list(range(1, len(data) + 1))
        # A violin needs spread; SoNS-BS has none, so it is drawn as points only.
        spread = [i for i, d in enumerate(data) if np.ptp(d) > 0]
        if spread:
            ax.violinplot([data[i] for i in spread], positions=[positions[i] for i in spread], showmedians=True)
        for p, d in zip(positions, data):
            ax.scatter([p] * len(d), d, s=6, color="k", alpha=0.5, zorder=3)
        ax.set_xticks(positions, labels, rotation=30)
        ax.set_title(title)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def heatmaps(folders_by_approach, path):
    """Mean visits per cell over an approach's runs, one panel per approach, a shared scale."""
    approaches = ordered(folders_by_approach)
    means = {}
    for a in approaches:
        grids = [read_visits(f / "visits.csv") for f in folders_by_approach[a]]
        if grids:
            xs, ys, _ = grids[0]
            means[a] = (xs, ys, np.mean([v for _, _, v in grids], axis=0))
    if not means:
        return
    vmax = max(float(v.max()) for _, _, v in means.values()) or 1.0
    cols = min(3, len(means))
    rows = math.ceil(len(means) / cols)
    width, height = 4.2 * cols + 1, 4 * rows
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), squeeze=False)
    # Margins in inches: constrained_layout measured every tick label, half of this figure's time.
    fig.subplots_adjust(left=0.6 / width, right=1 - 1.1 / width, bottom=0.5 / height, top=1 - 0.35 / height,
                        wspace=0.28, hspace=0.3)
    image = None
    for k, (ax, a) in enumerate(zip(axes.flat, means)):
        xs, ys, v = means[a]
        ux, uy = np.unique(xs), np.unique(ys)
        grid = np.full((len(uy), len(ux)), np.nan)
        grid[np.searchsorted(uy, ys), np.searchsorted(ux, xs)] = v
        step = (ux[1] - ux[0]) if len(ux) > 1 else 1.0
        extent = [ux[0] - step / 2, ux[-1] + step / 2, uy[0] - step / 2, uy[-1] + step / 2]
        image = ax.imshow(grid, origin="lower", extent=extent, vmin=0, vmax=vmax, cmap="viridis")
        ax.set_title(f"{_label(a)}: mean visits per cell")
        ax.set_xlabel("x (m)")
        if k % cols == 0:
            ax.set_ylabel("y (m)")
    for ax in list(axes.flat)[len(means):]:
        ax.axis("off")
    fig.colorbar(image, cax=fig.add_axes([1 - 0.85 / width, 0.15, 0.18 / width, 0.7]), label="visits")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_all(records_by_approach, folders_by_approach, out):
    """The three figures into out/, two at a time: each takes matplotlib about half a second to a
    second, and a forked process needs no imports again."""
    jobs = [(heatmaps, folders_by_approach, out / "heatmaps.png"),
            (coverage_over_time, folders_by_approach, out / "coverage_over_time.png"),
            (violins, records_by_approach, out / "violins.png")]
    try:
        with concurrent.futures.ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("fork")) as pool:
            for done in [pool.submit(draw, data, path) for draw, data, path in jobs]:
                done.result()  # a figure's error is raised here
    except (OSError, concurrent.futures.process.BrokenProcessPool):  # no POSIX semaphores here, say
        for draw, data, path in jobs:
            draw(data, path)
