"""Runs N seeded coverage runs per approach and summarises them as the paper's Table I and figures.

Interrupt it at any time; the same command resumes and redoes no finished run.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import queue
import shutil
import sys
import threading
import time
from pathlib import Path

import summary
from runner import ROOT, RunFailed, Runner, RunSpec, git_revision, is_done, load_metrics, report_failures

PAPER_APPROACHES = ["rb", "ldr-random", "ldr-repulsive", "pm", "sons-bs", "sons-rw"]  # the default plan
APPROACHES = PAPER_APPROACHES + ["sons-arw"]  # every known one; sons-arw (SoNS-ARW) is beyond the paper
DEFAULT_PLAN = ROOT / "deploy" / "configs" / "experiment.yaml"
PLAN_KEYS = {"scenario", "approaches", "runs", "first_seed", "backend", "jobs", "run_timeout_s",
             "dds_first_domain", "out"}


class UsageError(Exception):
    pass


def parse_args(argv):
    p = argparse.ArgumentParser(prog="deploy/experiment.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plan", type=Path, default=DEFAULT_PLAN, help=f"experiment YAML (default {DEFAULT_PLAN.relative_to(ROOT)})")
    p.add_argument("--scenario", type=Path, help="scenario YAML for every run (default: the plan's)")
    p.add_argument("--approaches", help="comma-separated, from " + ", ".join(APPROACHES) +
                   " (sons-arw is beyond the paper and not in the default plan)")
    p.add_argument("--runs", type=int, help="seeded runs per approach")
    p.add_argument("--first-seed", type=int, help="first seed")
    p.add_argument("--backend", choices=["inprocess", "dds"])
    p.add_argument("--jobs", type=int, help="runs in parallel (0 = automatic)")
    p.add_argument("--run-timeout-s", type=float, help="stop a run still going after this")
    p.add_argument("--dds-first-domain", type=int, help="first DDS domain of the parallel runs")
    p.add_argument("--out", type=Path, help="results folder (rerun with the same folder to resume)")
    p.add_argument("--build-dir", type=Path, default=ROOT / "build", help="where the executables are")
    p.add_argument("--summary-only", action="store_true", help="only summarise the runs already in --out")
    p.add_argument("--publish", type=Path, help="also copy the summary and figures into this folder (e.g. docs/results)")
    p.add_argument("--check-only", action="store_true",
                   help="check the command line's values (not the plan file's) and exit; experiment.sh does it before its set-up")
    p.add_argument("--suite", choices=SUITES, help="run a suite instead, with its own options: arenas = the arena "
                   "suite (deploy/experiment/suite.py; see --suite arenas --help)")
    return p.parse_args(argv)


SUITES = ["arenas"]


def suite_of(argv):
    """(the suite named by --suite NAME or --suite=NAME, the other arguments), or (None, argv)."""
    for k, arg in enumerate(argv):
        if arg == "--suite" and k + 1 < len(argv):
            return argv[k + 1], argv[:k] + argv[k + 2:]
        if arg.startswith("--suite="):
            return arg.split("=", 1)[1], argv[:k] + argv[k + 1:]
    return None, argv


def refuse_a_plan_that_is_no_file(args):
    if args.plan.exists() and not args.plan.is_file():  # a FIFO's read would block for ever
        raise UsageError(f"plan {args.plan}: not a regular file")


def command_line_values(args):
    """The plan keys given on the command line."""
    given = {"scenario": args.scenario, "runs": args.runs, "first_seed": args.first_seed, "backend": args.backend,
             "jobs": args.jobs, "run_timeout_s": args.run_timeout_s, "dds_first_domain": args.dds_first_domain,
             "out": args.out}
    if args.approaches is not None:
        given["approaches"] = [a.strip() for a in args.approaches.split(",") if a.strip()]
    return {k: v for k, v in given.items() if v is not None}


def check_command_line(args):
    """What can be checked before the set-up has installed YAML: the values given on the command line."""
    refuse_a_plan_that_is_no_file(args)
    if not args.plan.is_file():
        raise UsageError(f"cannot read the plan {args.plan}")
    validate(command_line_values(args))


def load_plan(args):
    import yaml  # Debian's, installed by the set-up (--check-only runs before it)
    refuse_a_plan_that_is_no_file(args)
    try:
        with open(args.plan) as f:
            plan = yaml.safe_load(f) or {}
    except OSError as e:
        raise UsageError(f"cannot read the plan {args.plan}: {e.strerror}")
    except UnicodeDecodeError:
        raise UsageError(f"plan {args.plan}: not UTF-8 text")
    except yaml.YAMLError as e:
        raise UsageError(f"plan {args.plan}: not valid YAML ({str(e).splitlines()[0]})")
    if not isinstance(plan, dict):
        raise UsageError(f"plan {args.plan}: expected a mapping of keys")
    unknown = sorted(set(plan) - PLAN_KEYS)
    if unknown:
        raise UsageError(f"plan {args.plan}: unknown key '{unknown[0]}' (known: {', '.join(sorted(PLAN_KEYS))})")
    base = args.plan.resolve().parent
    for key in ("scenario", "out"):
        if plan.get(key) is not None and not isinstance(plan[key], str):
            raise UsageError(f"plan {args.plan}: {key}: expected a path, got {plan[key]!r}")
    if plan.get("scenario") is not None:
        plan["scenario"] = base / plan["scenario"]
    if plan.get("out") is not None:
        plan["out"] = ROOT / plan["out"]
    plan.update(command_line_values(args))
    return validate(plan)


def validate(plan):
    defaults = {"scenario": ROOT / "deploy" / "configs" / "paper.yaml", "approaches": PAPER_APPROACHES, "runs": 30,
                "first_seed": 1, "backend": "inprocess", "jobs": 0, "run_timeout_s": 1800.0,
                "dds_first_domain": 120, "out": ROOT / "runs" / "experiment"}
    plan = {**defaults, **plan}
    approaches = plan["approaches"]
    if not isinstance(approaches, list) or not approaches:
        raise UsageError("approaches: expected a non-empty list")
    for a in approaches:
        if a not in APPROACHES:
            raise UsageError(f"approaches: unknown approach '{a}' (known: {', '.join(APPROACHES)})")
    for key, low in (("runs", 1), ("first_seed", 0), ("jobs", 0), ("dds_first_domain", 0)):
        if not isinstance(plan[key], int) or isinstance(plan[key], bool) or plan[key] < low:
            raise UsageError(f"{key}: expected an integer >= {low}, got {plan[key]!r}")
    if plan["backend"] not in ("inprocess", "dds"):
        raise UsageError(f"backend: expected inprocess or dds, got {plan['backend']!r}")
    timeout = plan["run_timeout_s"]
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not 0 < timeout <= 1e7:  # NaN fails too
        raise UsageError(f"run_timeout_s: expected a number of seconds in (0, 1e7], got {timeout!r}")
    plan["scenario"] = Path(plan["scenario"]).resolve()
    plan["out"] = Path(plan["out"]).resolve()
    if not plan["scenario"].is_file():
        raise UsageError(f"scenario: cannot read {plan['scenario']}")
    if plan["jobs"] == 0:
        plan["jobs"] = (os.cpu_count() or 1) if plan["backend"] == "inprocess" else 2
    if plan["backend"] == "dds" and plan["dds_first_domain"] + plan["jobs"] > 232:
        raise UsageError("dds_first_domain + jobs must stay within the DDS domains 0-232")
    return plan


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def prepare_results(plan, revision):
    """Creates the results folder, or checks that it holds the same experiment, to resume it."""
    out = plan["out"]
    out.mkdir(parents=True, exist_ok=True)
    record_path = out / "experiment.json"
    digest = sha256(plan["scenario"])
    if record_path.is_file():
        with open(record_path) as f:
            old = json.load(f)
        if old.get("scenario_sha256") != digest or old.get("backend") != plan["backend"]:
            raise UsageError(f"{out} holds an experiment with another scenario or backend; choose another --out")
    scenario = plan["scenario"]
    shown = scenario.relative_to(ROOT) if scenario.is_relative_to(ROOT) else scenario
    record = {"scenario": str(shown), "scenario_sha256": digest, "backend": plan["backend"],
              "approaches": plan["approaches"], "runs": plan["runs"], "first_seed": plan["first_seed"],
              "git_revision": revision}
    with open(record_path, "w") as f:
        json.dump(record, f, indent=2)
    shutil.copyfile(plan["scenario"], out / "scenario.yaml")


def specs_of(plan):
    seeds = range(plan["first_seed"], plan["first_seed"] + plan["runs"])
    return [RunSpec(a, s) for a in plan["approaches"] for s in seeds]


def clock(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}h{seconds // 60 % 60:02d}m{seconds % 60:02d}s" if seconds >= 3600 else \
        f"{seconds // 60}m{seconds % 60:02d}s"


def run_all(plan, revision, specs):
    """Runs every spec not yet done; returns the failures (messages). Ctrl-C stops cleanly."""
    todo = [s for s in specs if not is_done(s, plan["out"])]
    total, already = len(specs), len(specs) - len(todo)
    print(f"experiment: {total} runs ({len(plan['approaches'])} approaches x {plan['runs']}), {already} already done, "
          f"{len(todo)} to run, backend {plan['backend']}, {plan['jobs']} in parallel", flush=True)
    print(f"experiment: results in {plan['out']}", flush=True)
    runner = Runner(plan["out"], plan["scenario"], plan["backend"], plan["build_dir"], plan["run_timeout_s"], revision)
    domains = queue.Queue()
    for k in range(plan["jobs"]):
        domains.put(plan["dds_first_domain"] + k)
    lock = threading.Lock()
    done, failures, start = 0, [], time.monotonic()

    def one(spec):
        domain = domains.get()
        try:
            return runner.run(spec, domain)
        finally:
            domains.put(domain)

    pool = concurrent.futures.ThreadPoolExecutor(max_workers=plan["jobs"])
    futures = {pool.submit(one, s): s for s in todo}
    try:
        for future in concurrent.futures.as_completed(futures):
            spec = futures[future]
            with lock:
                done += 1
                if done == max(0, len(todo) - plan["jobs"]) + 1:
                    preload_figures()  # no run waits now: a core comes free for matplotlib's import
                elapsed = time.monotonic() - start
                eta = elapsed / done * (len(todo) - done)
                try:
                    m = future.result()
                    cct = f"CCT {m['cct_s']:.1f} s" if m.get("completed") else "INCOMPLETE"
                    what = f"{cct}, TCU {m['tcu']:.3f}, LCU {m['lcu']:.3f}"
                except RunFailed as e:
                    failures.append(str(e))
                    what = f"FAILED: {e}"
                print(f"[{already + done:4d}/{total}] {spec.approach} seed {spec.seed}: {what}  "
                      f"(elapsed {clock(elapsed)}, ETA {clock(eta)})", flush=True)
    except KeyboardInterrupt:
        runner.stop()
        for f in futures:
            f.cancel()
        pool.shutdown(wait=True)
        finished = sum(is_done(s, plan["out"]) for s in specs)
        print(f"\nexperiment: interrupted with {finished}/{total} runs done; run the same command to resume",
              file=sys.stderr)
        sys.exit(130)
    pool.shutdown(wait=True)
    return failures


_preloader = None


def preload_figures():
    """Imports matplotlib (half a second) beside the last runs; summarise() waits for it."""
    def load():
        try:
            import figures  # noqa: F401
        except Exception:  # summarise() imports it again and reports what is wrong
            pass
    global _preloader
    _preloader = threading.Thread(target=load, daemon=True)
    _preloader.start()


SUMMARY_FILES = ["summary.csv", "summary.md", "coverage_over_time.png", "violins.png", "heatmaps.png"]


def summarise(plan, specs):
    done = [s for s in specs if is_done(s, plan["out"])]
    records, folders = {}, {}
    for s in done:
        records.setdefault(s.approach, []).append(load_metrics(s, plan["out"]))
        folders.setdefault(s.approach, []).append(s.folder(plan["out"]))
    if not done:
        raise UsageError(f"no finished runs in {plan['out']} to summarise")
    rows = summary.summarise(records)
    out = plan["out"]
    summary.write_csv(rows, out / "summary.csv")
    table = summary.markdown_table(rows)
    (out / "summary.md").write_text(table)
    if _preloader:
        _preloader.join()  # before draw_all forks its figure processes
    import figures  # matplotlib, installed by the set-up
    figures.draw_all(records, folders, out)
    print("\n" + table)
    print(f"experiment: wrote {', '.join(SUMMARY_FILES)} in {out}")


def publish(plan, folder):
    folder.mkdir(parents=True, exist_ok=True)
    for name in SUMMARY_FILES + ["experiment.json"]:
        shutil.copyfile(plan["out"] / name, folder / name)
    print(f"experiment: copied the summary and figures to {folder}")


def main(argv):
    name, rest = suite_of(argv)
    if name is not None:
        if name not in SUITES:
            print(f"experiment: --suite: unknown suite '{name}' (known: {', '.join(SUITES)})", file=sys.stderr)
            return 2
        import suite
        return suite.main(rest)
    args = parse_args(argv)
    try:
        if args.check_only:
            check_command_line(args)
            return 0
        plan = load_plan(args)
        plan["build_dir"] = args.build_dir.resolve()
        specs = specs_of(plan)
        failures = []
        if not args.summary_only:
            exe = plan["build_dir"] / "worldsim" / "inproc_run"
            if not exe.is_file():
                raise UsageError(f"no {exe}: build first (deploy/setup.sh)")
            revision = git_revision()
            prepare_results(plan, revision)
            failures = run_all(plan, revision, specs)
        every_run_failed = failures and not any(is_done(s, plan["out"]) for s in specs)
        if not every_run_failed:  # with nothing to summarise, the failures below are the news
            summarise(plan, specs)
            if args.publish:
                publish(plan, args.publish.resolve())
    except UsageError as e:
        print(f"experiment: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a results folder that cannot be made or written, say
        print(f"experiment: {e.strerror or e}: {e.filename or ''}", file=sys.stderr)
        return 1
    return report_failures("experiment", failures)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
