"""Runs the arena suite: every arena of the suite's index (deploy/configs/arenas/suite.yaml), each
approach and, for the SoNS approaches, each start kind, over N seeds; then suite_summary.csv,
suite_families.csv, suite_summary.md and suite.png.

The results are <out>/<arena>/<start>/runs/<approach>/seed-NNN/, where start is decentralised
(RB and the other decentralised approaches: the strip along edge 0), formed (the SoNS line along
edge 0) or scattered (the SoNS self-organising from the strip; its scenario is written beside).
Interrupt at any time; the same command resumes and redoes no finished run.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import shutil
import sys
import threading
import time
from pathlib import Path

import summary
import suite_summary
from experiment import APPROACHES, UsageError, clock, prepare_results
from runner import ROOT, RunFailed, Runner, RunSpec, git_revision, is_done, load_metrics, report_failures

DEFAULT_INDEX = ROOT / "deploy" / "configs" / "arenas" / "suite.yaml"
DEFAULT_APPROACHES = ["rb", "sons-bs", "sons-rw", "sons-arw"]
STARTS = ["formed", "scattered"]
SPLITS = ["train", "report", "all"]
INDEX_KEYS = ("name", "family", "split", "area_m2", "agents", "file")
SUMMARY_FILES = ["suite_summary.csv", "suite_families.csv", "suite_summary.md", "suite.png", "suite.json"]


def parse_args(argv):
    p = argparse.ArgumentParser(prog="deploy/experiment.sh --suite arenas", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--index", type=Path, default=DEFAULT_INDEX,
                   help=f"the suite's index (default {DEFAULT_INDEX.relative_to(ROOT)})")
    p.add_argument("--split", default="all", help="train, report or all (default all)")
    p.add_argument("--arenas", help="comma-separated arena names of the index (default: every arena of --split)")
    p.add_argument("--approaches", default=",".join(DEFAULT_APPROACHES),
                   help=f"comma-separated, from {', '.join(APPROACHES)} (default {','.join(DEFAULT_APPROACHES)})")
    p.add_argument("--starts", default=",".join(STARTS),
                   help="the SoNS approaches' start kinds, comma-separated: formed, scattered (default both)")
    p.add_argument("--runs", type=int, default=30, help="seeded runs per arena, approach and start (default 30)")
    p.add_argument("--first-seed", type=int, default=101,
                   help="first seed (default 101: the report; tuning uses seeds 1-30 on the train arenas)")
    p.add_argument("--jobs", type=int, default=0, help="runs in parallel (default 0 = one per core)")
    p.add_argument("--run-timeout-s", type=float, default=1800.0, help="stop a run still going after this")
    p.add_argument("--overlay", type=Path,
                   help="a scenario YAML merged over every arena's scenario (an ablation: one rule off, say); "
                        "the scenarios are written beside the runs")
    p.add_argument("--max-time-s", type=float,
                   help="override every arena's world.max_time_s (short test runs); the scenarios are written beside the runs")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "suite",
                   help="results folder (default runs/suite; rerun with the same folder to resume)")
    p.add_argument("--build-dir", type=Path, default=ROOT / "build", help="where the executables are")
    p.add_argument("--summary-only", action="store_true", help="only summarise the runs already in --out")
    p.add_argument("--publish", type=Path, help="also copy the summary and figure into this folder (e.g. docs/results/suite)")
    p.add_argument("--check-only", action="store_true", help="check the command line and exit")
    return p.parse_args(argv)


def names(text):
    return [x.strip() for x in text.split(",") if x.strip()]


def check_options(args):
    """The command line's values that need no index."""
    if args.split not in SPLITS:
        raise UsageError(f"split: expected train, report or all, got '{args.split}'")
    approaches = names(args.approaches)
    if not approaches:
        raise UsageError("approaches: expected at least one")
    for a in approaches:
        if a not in APPROACHES:
            raise UsageError(f"approaches: unknown approach '{a}' (known: {', '.join(APPROACHES)})")
    starts = names(args.starts)
    if not starts:
        raise UsageError("starts: expected formed, scattered or both")
    for s in starts:
        if s not in STARTS:
            raise UsageError(f"starts: unknown start '{s}' (known: {', '.join(STARTS)})")
    for key, low in (("runs", 1), ("first_seed", 0), ("jobs", 0)):
        if getattr(args, key) < low:
            raise UsageError(f"{key.replace('_', '-')}: expected an integer >= {low}, got {getattr(args, key)}")
    for key in ("run_timeout_s", "max_time_s"):
        value = getattr(args, key)
        if value is not None and not 0 < value <= 1e7:  # NaN fails too
            raise UsageError(f"{key.replace('_', '-')}: expected seconds in (0, 1e7], got {value:g}")
    if args.arenas is not None and not names(args.arenas):
        raise UsageError("arenas: expected at least one name")
    return approaches, [s for s in STARTS if s in starts]


def load_yaml(path, what):
    import yaml  # Debian's, installed by the set-up
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as e:
        raise UsageError(f"cannot read the {what} {path}: {e.strerror}")
    except (yaml.YAMLError, UnicodeDecodeError) as e:
        raise UsageError(f"{what} {path}: not valid YAML ({str(e).splitlines()[0]})")


def load_index(path):
    index = load_yaml(path, "suite index")
    arenas = index.get("arenas") if isinstance(index, dict) else None
    if not isinstance(arenas, list) or not arenas:
        raise UsageError(f"suite index {path}: expected a list 'arenas'")
    for k, a in enumerate(arenas):
        missing = [key for key in INDEX_KEYS if not isinstance(a, dict) or key not in a]
        if missing:
            raise UsageError(f"suite index {path}: arena {k + 1} has no '{missing[0]}'")
        a["path"] = (path.resolve().parent / a["file"]).resolve()
        if not a["path"].is_file():
            raise UsageError(f"suite index {path}: arena {a['name']}: cannot read {a['path']}")
    return arenas


def select_arenas(arenas, split, wanted):
    by_name = {a["name"]: a for a in arenas}
    if wanted is None:
        return [a for a in arenas if split == "all" or a["split"] == split]
    for name in wanted:
        if name not in by_name:
            raise UsageError(f"arenas: unknown arena '{name}' (known: {', '.join(by_name)})")
        if split != "all" and by_name[name]["split"] != split:
            raise UsageError(f"arenas: {name} is a {by_name[name]['split']} arena, not in --split {split}")
    return [a for a in arenas if a["name"] in wanted]


def starts_of(approach, starts):
    # SoNS-BS's sweep assumes the paper's start, the line in the outermost strip: scattered, it is
    # no method (it flew kilometres outside in a trial), so it runs formed only.
    if approach == "sons-bs":
        return [s for s in starts if s == "formed"]
    return starts if approach.startswith("sons") else ["decentralised"]


def groups_of(arenas, approaches, starts):
    """[(arena, start, [approaches])], one per results sub-folder, in the index's order."""
    out = []
    for arena in arenas:
        for start in ["decentralised"] + starts:
            mine = [a for a in approaches if start in starts_of(a, starts)]
            if mine:
                out.append((arena, start, mine))
    return out


def merged(base, overlay):
    """overlay's keys over base's, section by section."""
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            merged(base[key], value)
        else:
            base[key] = value
    return base


def scenario_for(arena, start, out, max_time_s, overlay=None):
    """The arena's scenario file, or, for the scattered start, a max time override or an overlay,
    a variant of it written into <out>/<arena>/<start>.yaml."""
    if start != "scattered" and max_time_s is None and overlay is None:
        return arena["path"]
    import yaml
    data = load_yaml(arena["path"], "arena scenario")
    changes = []
    if overlay is not None:
        merged(data, overlay["data"])
        changes.append(f"{overlay['path']} over it")
    world = data.setdefault("world", {})
    if start == "scattered":
        world.setdefault("sons_start", {})["kind"] = "scattered"
        changes.append("world.sons_start.kind: scattered")
    if max_time_s is not None:
        world["max_time_s"] = max_time_s
        changes.append(f"world.max_time_s: {max_time_s:g}")
    shown = arena["path"].relative_to(ROOT) if arena["path"].is_relative_to(ROOT) else arena["path"]
    text = (f"# {shown} with {', '.join(changes)} (written by deploy/experiment/suite.py)\n"
            + yaml.safe_dump(data, sort_keys=False, default_flow_style=None))
    path = out / arena["name"] / f"{start}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path


def folder_of(out, arena, start):
    return out / arena["name"] / start


def specs_of(approaches, runs, first_seed):
    return [RunSpec(a, s) for a in approaches for s in range(first_seed, first_seed + runs)]


def run_all(plan, groups, revision):
    """Runs every run not yet done, through one pool; returns the failures. Ctrl-C stops cleanly."""
    jobs, runners, total = [], [], 0
    for arena, start, approaches in groups:
        folder = folder_of(plan["out"], arena, start)
        scenario = scenario_for(arena, start, plan["out"], plan["max_time_s"], plan["overlay"])
        prepare_results({"out": folder, "scenario": scenario, "backend": "inprocess", "approaches": approaches,
                         "runs": plan["runs"], "first_seed": plan["first_seed"]}, revision)
        runner = Runner(folder, scenario, "inprocess", plan["build_dir"], plan["run_timeout_s"], revision)
        runners.append(runner)
        for spec in specs_of(approaches, plan["runs"], plan["first_seed"]):
            total += 1
            if not is_done(spec, folder):
                jobs.append((runner, spec, arena, start))
    already = total - len(jobs)
    print(f"suite: {total} runs ({len({g[0]['name'] for g in groups})} arenas, {plan['runs']} seeds from "
          f"{plan['first_seed']}), {already} already done, {len(jobs)} to run, {plan['jobs']} in parallel", flush=True)
    print(f"suite: results in {plan['out']}", flush=True)
    # The ETA weighs each run by its arena's area: a run's cost grows about with it.
    def weight(arena):
        return float(arena["area_m2"]) + 100.0

    left = sum(weight(arena) for _, _, arena, _ in jobs)
    lock = threading.Lock()
    done, done_weight, failures, begin = 0, 0.0, [], time.monotonic()
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=plan["jobs"])
    futures = {pool.submit(runner.run, spec, 0): (spec, arena, start) for runner, spec, arena, start in jobs}
    try:
        for future in concurrent.futures.as_completed(futures):
            spec, arena, start = futures[future]
            with lock:
                done += 1
                done_weight += weight(arena)
                elapsed = time.monotonic() - begin
                eta = elapsed / done_weight * (left - done_weight)
                try:
                    m = future.result()
                    cct = f"CCT {m['cct_s']:.1f} s" if m.get("completed") else "INCOMPLETE"
                    what = f"{cct}, TCU {m['tcu']:.3f}, LCU {m['lcu']:.3f}"
                except RunFailed as e:
                    failures.append(f"{arena['name']} {start} {e}")
                    what = f"FAILED: {e}"
                print(f"[{already + done:5d}/{total}] {arena['name']} {start} {spec.approach} seed {spec.seed}: {what}  "
                      f"(elapsed {clock(elapsed)}, ETA {clock(eta)})", flush=True)
    except KeyboardInterrupt:
        for runner in runners:
            runner.stop()
        for f in futures:
            f.cancel()
        pool.shutdown(wait=True)
        finished = sum(is_done(spec, folder_of(plan["out"], a, s)) for a, s, ap in groups
                       for spec in specs_of(ap, plan["runs"], plan["first_seed"]))
        print(f"\nsuite: interrupted with {finished}/{total} runs done; run the same command to resume", file=sys.stderr)
        sys.exit(130)
    pool.shutdown(wait=True)
    return failures


def polygon_of(arena):
    data = load_yaml(arena["path"], "arena scenario") or {}
    return ((data.get("world") or {}).get("arena") or {}).get("polygon") or []


def summarise(plan, groups, arenas):
    records = {}
    for arena, start, approaches in groups:
        folder = folder_of(plan["out"], arena, start)
        for spec in specs_of(approaches, plan["runs"], plan["first_seed"]):
            runs = records.setdefault((arena["name"], start, spec.approach), [])
            if is_done(spec, folder):
                runs.append(load_metrics(spec, folder))
    if not any(records.values()):
        return False
    rows = suite_summary.arena_rows(arenas, records)
    families = suite_summary.family_rows(rows)
    out = plan["out"]
    summary.write_csv(rows, out / "suite_summary.csv", suite_summary.COLUMNS)
    summary.write_csv(families, out / "suite_families.csv", suite_summary.FAMILY_COLUMNS)
    seeds = f"{plan['first_seed']}-{plan['first_seed'] + plan['runs'] - 1}"
    per_family = suite_summary.family_markdown(families)
    (out / "suite_summary.md").write_text(suite_summary.arena_markdown(rows, plan["runs"], seeds) + per_family)
    import suite_figure  # matplotlib, installed by the set-up
    suite_figure.draw(rows, [dict(a, polygon=polygon_of(a)) for a in arenas], out / "suite.png")
    print(per_family)
    print(f"suite: wrote {', '.join(SUMMARY_FILES[:-1])} in {out}")
    return True


def write_record(plan, index, approaches, starts, arenas, revision):
    record = {"index": str(index.relative_to(ROOT) if index.is_relative_to(ROOT) else index),
              "index_sha256": hashlib.sha256(index.read_bytes()).hexdigest(),
              "arenas": [a["name"] for a in arenas], "approaches": approaches, "starts": starts,
              "runs": plan["runs"], "first_seed": plan["first_seed"], "max_time_s": plan["max_time_s"],
              "overlay": plan["overlay"]["path"] if plan["overlay"] else None,
              "git_revision": revision}
    plan["out"].mkdir(parents=True, exist_ok=True)
    (plan["out"] / "suite.json").write_text(json.dumps(record, indent=2) + "\n")


def publish(plan, folder):
    folder.mkdir(parents=True, exist_ok=True)
    for name in SUMMARY_FILES:
        shutil.copyfile(plan["out"] / name, folder / name)
    print(f"suite: copied the summary and figure to {folder}")


def main(argv):
    args = parse_args(argv)
    try:
        approaches, starts = check_options(args)
        if args.check_only:
            try:
                import yaml  # noqa: F401
            except ImportError:  # before the set-up: the index is checked when the suite runs
                return 0
        index = args.index.resolve()
        arenas = select_arenas(load_index(index), args.split, names(args.arenas) if args.arenas else None)
        if args.check_only:
            return 0
        plan = {"out": args.out.resolve(), "runs": args.runs, "first_seed": args.first_seed,
                "jobs": args.jobs or os.cpu_count() or 1, "run_timeout_s": args.run_timeout_s,
                "max_time_s": args.max_time_s, "build_dir": args.build_dir.resolve(), "overlay": None}
        if args.overlay is not None:
            data = load_yaml(args.overlay, "overlay")
            if not isinstance(data, dict):
                raise UsageError(f"overlay {args.overlay}: expected a mapping of scenario keys")
            plan["overlay"] = {"path": str(args.overlay), "data": data}
        groups = groups_of(arenas, approaches, starts)
        failures = []
        if not args.summary_only:
            exe = plan["build_dir"] / "worldsim" / "inproc_run"
            if not exe.is_file():
                raise UsageError(f"no {exe}: build first (deploy/setup.sh)")
            revision = git_revision()
            write_record(plan, index, approaches, starts, arenas, revision)
            failures = run_all(plan, groups, revision)
        if not (plan["out"] / "suite.json").is_file():
            raise UsageError(f"no suite in {plan['out']} to summarise")
        if not summarise(plan, groups, arenas):
            if not failures:  # with every run failed, the failures below are the news
                raise UsageError(f"no finished runs in {plan['out']} to summarise")
        elif args.publish:
            publish(plan, args.publish.resolve())
    except UsageError as e:
        print(f"suite: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"suite: {e.strerror or e}: {e.filename or ''}", file=sys.stderr)
        return 1
    return report_failures("suite", failures)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
