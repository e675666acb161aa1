"""The arena suite's figure (suite.png): for every approach but RB, a panel of its mean CCT over
RB's in each arena, a bar per start kind; arenas grouped by family, training arenas shaded,
incomplete runs marked; below, each arena's outline with its start edge (edge 0) in red."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter  # noqa: E402

from suite_summary import START_ORDER  # noqa: E402
from summary import PAPER_NAMES, ordered  # noqa: E402

START_COLOURS = {"formed": "tab:blue", "scattered": "tab:orange", "decentralised": "tab:green"}
MISSING = "tab:red"


def draw(rows, arenas, path):
    """rows: suite_summary.arena_rows; arenas: the index's entries (with 'polygon'), in order."""
    shown = [a for a in arenas if any(r["arena"] == a["name"] for r in rows)]
    x_of = {a["name"]: i for i, a in enumerate(shown)}
    approaches = [a for a in ordered({r["approach"] for r in rows}) if a != "rb"]
    panels = approaches or ["rb"]  # RB alone: its CCT in seconds
    n = max(1, len(shown))
    width = max(9.0, 0.45 * n + 2.2)
    heights = [2.6] * len(panels) + [0.9]
    height = sum(heights) + 2.5
    fig, axes = plt.subplots(len(heights), 1, figsize=(width, height), sharex=True,
                             gridspec_kw={"height_ratios": heights})
    fig.subplots_adjust(left=1.0 / width, right=1 - 0.3 / width, top=1 - 1.0 / height, bottom=1.45 / height,
                        hspace=0.16)
    for ax, approach in zip(axes, panels):
        _panel(ax, approach, [r for r in rows if r["approach"] == approach], shown, x_of)
    _family_labels(axes[0], shown)
    _thumbnails(fig, axes[-1], shown)
    axes[-1].set_xticks(range(len(shown)), [a["name"] for a in shown], rotation=60, ha="right", fontsize=8)
    starts = [s for s in START_ORDER if any(r["start"] == s and r["approach"] in panels for r in rows)]
    handles = [mpatches.Patch(color=START_COLOURS[s], label=f"{s} start") for s in starts]
    handles += [mpatches.Patch(facecolor="0.88", label="train arena"),
                mpatches.Patch(facecolor="white", edgecolor="k", hatch="///", label="some runs incomplete"),
                plt.Line2D([], [], color="k", marker="x", linestyle="", label="no run completed (or finished)")]
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 1 - 0.05 / height))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _panel(ax, approach, rows, shown, x_of):
    ratio = approach != "rb"
    key = "cct_ratio_rb" if ratio else "cct_s_mean"
    starts = [s for s in START_ORDER if any(r["start"] == s for r in rows)]
    bar = 0.8 / max(1, len(starts))
    for i, a in enumerate(shown):
        if a["split"] == "train":
            ax.axvspan(i - 0.5, i + 0.5, color="0.88", zorder=0, linewidth=0)
    values = [r[key] for r in rows if not math.isnan(r[key]) and r[key] > 0]
    top = max(values + [2.0 if ratio else 1.0]) * 1.6
    bottom = min(values + [0.5 if ratio else 1.0]) / 1.6
    for r in rows:
        k = starts.index(r["start"])
        x = x_of[r["arena"]] - 0.4 + bar * (k + 0.5)
        colour = START_COLOURS.get(r["start"], "0.5")
        incomplete = r["completed"] < r["runs"]
        if math.isnan(r[key]):
            ax.plot([x], [top / 1.25], marker="x", color=colour, markersize=6, markeredgewidth=1.5, zorder=3)
            continue
        ax.bar([x], [r[key] - bottom], bottom=bottom, width=bar * 0.92, color=colour, zorder=2,
               hatch="///" if incomplete else None, edgecolor="k" if incomplete else colour, linewidth=0.4)
        if incomplete:
            ax.text(x, r[key] * 1.08, f"{r['completed']}/{r['runs']}", color=MISSING, fontsize=6, rotation=90,
                    ha="center", va="bottom", zorder=3)
    ax.set_yscale("log")
    ax.set_ylim(bottom, top)
    ticks = [t * 10.0 ** e for e in range(-3, 6) for t in (1, 2, 5) if bottom <= t * 10.0 ** e <= top]
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    if ratio:
        ax.axhline(1.0, color="k", linewidth=0.8, zorder=1)
    ax.set_ylabel("CCT / RB's" if ratio else "CCT (s)")
    ax.set_title(f"{PAPER_NAMES.get(approach, approach)}: " + ("mean CCT over RB's mean CCT in each arena" if ratio
                 else "mean CCT in each arena"), fontsize=10, loc="left")
    ax.grid(alpha=0.3, axis="y", which="both")
    _family_lines(ax, shown)
    ax.set_xlim(-0.5, len(shown) - 0.5)


def _groups(shown):
    """[(family, first index, last index)] of the consecutive arenas of each family."""
    groups = []
    for i, a in enumerate(shown):
        if groups and groups[-1][0] == a["family"]:
            groups[-1][2] = i
        else:
            groups.append([a["family"], i, i])
    return groups


def _family_lines(ax, shown):
    for _, first, _ in _groups(shown)[1:]:
        ax.axvline(first - 0.5, color="k", linewidth=0.8, linestyle="--", zorder=1)


def _family_labels(ax, shown):
    for family, first, last in _groups(shown):
        ax.annotate(family, ((first + last) / 2, 1.0), xycoords=ax.get_xaxis_transform(), xytext=(0, 16),
                    textcoords="offset points", ha="center", va="bottom", fontsize=9, fontweight="bold")


def _thumbnails(fig, ax, shown):
    """Each arena's outline, drawn to fit its slot with its own aspect, edge 0 in red."""
    ax.set_ylim(0, 1)
    ax.set_yticks([])
    for side in ("left", "right", "top"):
        ax.spines[side].set_visible(False)
    ax.set_xlim(-0.5, len(shown) - 0.5)
    box = ax.get_position()
    fig_w, fig_h = fig.get_size_inches()
    x_unit = box.width * fig_w / len(shown) if shown else 1.0  # inches per x unit
    y_unit = box.height * fig_h  # inches per y unit
    for i, a in enumerate(shown):
        poly = a.get("polygon") or []
        if len(poly) < 3:
            continue
        xs, ys = [p[0] for p in poly], [p[1] for p in poly]
        cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
        scale = min(0.82 * x_unit / max(max(xs) - min(xs), 1e-9), 0.86 * y_unit / max(max(ys) - min(ys), 1e-9))
        px = [i + (x - cx) * scale / x_unit for x in xs]
        py = [0.5 + (y - cy) * scale / y_unit for y in ys]
        ax.fill(px, py, facecolor="0.92" if a["split"] == "train" else "white", edgecolor="k", linewidth=0.7)
        ax.plot(px[:2], py[:2], color="tab:red", linewidth=1.8, solid_capstyle="butt")
