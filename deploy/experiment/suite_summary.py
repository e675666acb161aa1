"""The arena suite's tables: a row per arena, start kind and approach, and per family, as CSV and
Markdown.

A run's record is its metrics.json. CCT statistics are over the runs that completed, TCU and LCU
over every run (as summary.py does). "/ RB" is the mean CCT over RB's mean CCT in the same arena;
RB starts from the decentralised strip, and its runs are the reference for every start kind.
"""
import math

from summary import PAPER_NAMES, _cell, mean_sd, ordered, ratio


START_ORDER = ["decentralised", "formed", "scattered"]

COLUMNS = ["arena", "family", "split", "area_m2", "agents", "start", "approach", "runs", "completed",
           "cct_s_mean", "cct_s_sd", "cct_ratio_rb", "tcu_mean", "tcu_sd", "lcu_mean", "lcu_sd",
           "lcu_better_than_rb", "max_outside_m"]
FAMILY_COLUMNS = ["split", "family", "start", "approach", "arenas", "arenas_with_ratio", "ratio_mean",
                  "ratio_worst", "worst_arena", "runs", "completed"]


def arena_rows(arenas, records):
    """arenas: the index's entries, in order; records: {(arena, start, approach): [metrics, ...]}
    (an empty list for a planned row with no finished run). Returns the rows (dicts with COLUMNS), in the index's order, RB first in each arena."""
    rows = []
    for arena in arenas:
        name = arena["name"]
        keys = [k for k in records if k[0] == name]
        approaches = ordered({k[2] for k in keys})
        approaches = [a for a in approaches if a == "rb"] + [a for a in approaches if a != "rb"]
        mine = []
        for approach in approaches:
            for start in START_ORDER:
                if (name, start, approach) in records:
                    mine.append(row_of(arena, start, approach, records[(name, start, approach)]))
        rb = next((r for r in mine if r["approach"] == "rb"), None)
        for r in mine:
            r["cct_ratio_rb"] = ratio(r["cct_s_mean"], rb["cct_s_mean"]) if rb else math.nan
            r["lcu_better_than_rb"] = lcu_versus(r, rb)
        rows += mine
    return rows


def lcu_versus(row, rb):
    """yes or no (LCU is better nearer 0); 'incomplete' when a run of either did not complete (the
    LCU of a run that stopped short, or never began, says little); blank for RB or with no RB."""
    if rb is None or row is rb or math.isnan(row["lcu_mean"]) or math.isnan(rb["lcu_mean"]):
        return ""
    if row["completed"] < row["runs"] or rb["completed"] < rb["runs"]:
        return "incomplete"
    return "yes" if row["lcu_mean"] > rb["lcu_mean"] else "no"


def row_of(arena, start, approach, runs):
    done = [r for r in runs if r.get("completed") and r.get("cct_s") is not None]
    row = {"arena": arena["name"], "family": arena["family"], "split": arena["split"],
           "area_m2": float(arena["area_m2"]), "agents": arena["agents"], "start": start, "approach": approach,
           "runs": len(runs), "completed": len(done)}
    row["cct_s_mean"], row["cct_s_sd"] = mean_sd(r["cct_s"] for r in done)
    row["tcu_mean"], row["tcu_sd"] = mean_sd(r["tcu"] for r in runs)
    row["lcu_mean"], row["lcu_sd"] = mean_sd(r["lcu"] for r in runs)
    outside = [r["max_outside_m"] for r in runs if r.get("max_outside_m") is not None]
    row["max_outside_m"] = float(max(outside)) if outside else math.nan
    return row


def family_rows(rows):
    """Per split (train, report), family (and 'all') and approach with its start: the mean and the
    worst of the arenas' CCT / RB (over the arenas that have one), and the runs completed."""
    out = []
    families = list(dict.fromkeys(r["family"] for r in rows))
    methods = {(r["start"], r["approach"]) for r in rows if r["approach"] != "rb"}
    approaches = ordered({a for _, a in methods})
    methods = sorted(methods, key=lambda m: (approaches.index(m[1]), START_ORDER.index(m[0])))
    for split in ("train", "report"):
        for family in families + ["all"]:
            for start, approach in methods:
                mine = [r for r in rows if r["split"] == split and (family == "all" or r["family"] == family)
                        and r["start"] == start and r["approach"] == approach]
                if not mine:
                    continue
                rated = [r for r in mine if not math.isnan(r["cct_ratio_rb"])]
                worst = max(rated, key=lambda r: r["cct_ratio_rb"], default=None)
                out.append({"split": split, "family": family, "start": start, "approach": approach,
                            "arenas": len(mine), "arenas_with_ratio": len(rated),
                            "ratio_mean": sum(r["cct_ratio_rb"] for r in rated) / len(rated) if rated else math.nan,
                            "ratio_worst": worst["cct_ratio_rb"] if worst else math.nan,
                            "worst_arena": worst["arena"] if worst else "",
                            "runs": sum(r["runs"] for r in mine), "completed": sum(r["completed"] for r in mine)})
    return out


def _name(approach):
    return PAPER_NAMES.get(approach, approach)


def arena_markdown(rows, planned_runs, seeds):
    head = ["arena", "family", "split", "area m²", "UAVs", "start", "approach", "completed / runs", "CCT s mean",
            "SD", "CCT / RB", "TCU mean", "LCU mean", "LCU vs RB", "max outside m"]
    lines = [f"Seeds {seeds}, {planned_runs} runs planned per row. CCT over the completed runs; "
             "TCU and LCU over every run. train = a tuning arena (tuned on seeds 1-30); report = not tuned on.",
             "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        vs = {"yes": "better", "no": "worse", "incomplete": "(incomplete)"}.get(r["lcu_better_than_rb"], "")
        cells = [r["arena"], r["family"], r["split"], f"{r['area_m2']:.0f}", str(r["agents"]), r["start"],
                 _name(r["approach"]), f"{r['completed']}/{r['runs']}", _cell(r["cct_s_mean"], 1),
                 _cell(r["cct_s_sd"], 1), _cell(r["cct_ratio_rb"], 3), _cell(r["tcu_mean"], 3),
                 _cell(r["lcu_mean"], 3), vs, _cell(r["max_outside_m"], 2)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def family_markdown(families):
    lines = []
    for split in ("train", "report"):
        mine = [f for f in families if f["split"] == split]
        if not mine:
            continue
        lines += ["", f"Per family, {split} arenas: the mean and the worst of the arenas' CCT / RB "
                  "(arenas with no completed run, or no RB, have none), and the runs completed.", "",
                  "| family | start | approach | arenas (with a ratio) | mean CCT / RB | worst CCT / RB | worst arena "
                  "| completed / runs |", "|---|---|---|---|---|---|---|---|"]
        for f in mine:
            lines.append(f"| {f['family']} | {f['start']} | {_name(f['approach'])} | {f['arenas']} ({f['arenas_with_ratio']}) "
                         f"| {_cell(f['ratio_mean'], 3)} | {_cell(f['ratio_worst'], 3)} | {f['worst_arena']} "
                         f"| {f['completed']}/{f['runs']} |")
    return "\n".join(lines) + "\n"
