"""Per-approach statistics of an experiment's runs, as CSV and as a Markdown table.

A run's record is its metrics.json (the keys the world writes). CCT statistics are over the runs
that completed; TCU and LCU over every run, as the world measures them at the end of each run;
max_outside_m_max is the largest max_outside_m of any run (blank if no run records it).
"""
import csv
import math
import statistics

# The paper's Table I, with sons-arw (SoNS-ARW, the adaptive SoNS random walk, beyond the paper)
# after the SoNS-RW it adapts.
APPROACH_ORDER = ["sons-bs", "sons-rw", "sons-arw", "pm", "ldr-repulsive", "ldr-random", "rb"]
PAPER_NAMES = {"sons-bs": "SoNS-BS", "sons-rw": "SoNS-RW", "sons-arw": "SoNS-ARW", "pm": "PM",
               "ldr-repulsive": "LDR-RP", "ldr-random": "LDR-R", "rb": "RB"}

COLUMNS = ["approach", "runs", "completed",
           "cct_s_mean", "cct_s_sd", "cct_steps_mean", "cct_steps_sd",
           "cct_paper_steps_mean", "cct_paper_steps_sd", "cct_ratio_rb",
           "tcu_mean", "tcu_sd", "lcu_mean", "lcu_sd", "tcu_lcu_ratio",
           "max_outside_m_max"]  # new columns go at the end, to keep the earlier ones in place


def mean_sd(values):
    """Mean and sample SD (n - 1); NaN where undefined (no values; SD of one value)."""
    values = list(values)
    if not values:
        return math.nan, math.nan
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else math.nan
    return mean, sd


def ratio(a, b):
    return a / b if b and not math.isnan(a) and not math.isnan(b) else math.nan


def summarise(records_by_approach):
    """records_by_approach: {approach: [metrics dict, ...]} -> list of rows (dicts with COLUMNS)."""
    rows = []
    for approach in ordered(records_by_approach):
        runs = records_by_approach[approach]
        done = [r for r in runs if r.get("completed") and r.get("cct_s") is not None]
        row = {"approach": approach, "runs": len(runs), "completed": len(done)}
        row["cct_s_mean"], row["cct_s_sd"] = mean_sd(r["cct_s"] for r in done)
        row["cct_steps_mean"], row["cct_steps_sd"] = mean_sd(r["cct_steps"] for r in done)
        row["cct_paper_steps_mean"], row["cct_paper_steps_sd"] = mean_sd(r["cct_paper_steps"] for r in done)
        row["tcu_mean"], row["tcu_sd"] = mean_sd(r["tcu"] for r in runs)
        row["lcu_mean"], row["lcu_sd"] = mean_sd(r["lcu"] for r in runs)
        # The paper compares methods by the ratio of the mean TCU to the mean LCU.
        row["tcu_lcu_ratio"] = ratio(row["tcu_mean"], row["lcu_mean"])
        outside = [r["max_outside_m"] for r in runs if r.get("max_outside_m") is not None]
        row["max_outside_m_max"] = float(max(outside)) if outside else math.nan
        rows.append(row)
    rb = next((r for r in rows if r["approach"] == "rb"), None)
    for row in rows:
        row["cct_ratio_rb"] = ratio(row["cct_s_mean"], rb["cct_s_mean"]) if rb else math.nan
    return rows


def ordered(approaches):
    known = [a for a in APPROACH_ORDER if a in approaches]
    return known + sorted(a for a in approaches if a not in APPROACH_ORDER)


def _cell(value, digits):
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.{digits}f}"
    return str(value)


def write_csv(rows, path, columns=COLUMNS):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for row in rows:
            w.writerow({k: _cell(row[k], 6) for k in columns})


def markdown_table(rows):
    head = ["approach", "runs (complete)", "CCT s mean", "SD", "CCT paper steps", "SD", "CCT / RB",
            "TCU mean", "SD", "LCU mean", "SD", "TCU/LCU", "max outside (m)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [PAPER_NAMES.get(r["approach"], r["approach"]), f"{r['runs']} ({r['completed']})",
                 _cell(r["cct_s_mean"], 1), _cell(r["cct_s_sd"], 1),
                 _cell(r["cct_paper_steps_mean"], 0), _cell(r["cct_paper_steps_sd"], 0), _cell(r["cct_ratio_rb"], 3),
                 _cell(r["tcu_mean"], 3), _cell(r["tcu_sd"], 3), _cell(r["lcu_mean"], 3), _cell(r["lcu_sd"], 3),
                 _cell(r["tcu_lcu_ratio"], 3), _cell(r["max_outside_m_max"], 2)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
