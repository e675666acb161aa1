#!/usr/bin/python3
"""Verdicts and the summary table of the fault campaign (tests/faults/campaign.sh).

  campaign_report.py evaluate RUN_DIR   reads RUN_DIR/fault.json (written by campaign.sh: the kind,
                                        the victims, exit statuses), the world's run folder
                                        RUN_DIR/world and the logs; writes RUN_DIR/result.json and
                                        prints one line
  campaign_report.py table OUT          gathers OUT/run_*/result.json into OUT/campaign.json and
                                        OUT/campaign.txt and prints the table; exits 1 if a run failed,
                                        a run folder has no result (could not be evaluated), or the
                                        table's run count is not campaign_config.json's "runs"

python3 standard library only.
"""
import json
import os
import re
import sys

KINDS = ["kill", "stop", "brain", "monitor", "netcut", "world"]
RUN_FOLDER_FILES = ["metrics.json", "visits.csv", "coverage.csv"]
# Fault kinds whose runs may end at their time limit, each with why. None may: every fault the
# campaign injects leaves a swarm that is meant to complete (issue 34).
TIME_LIMIT_ALLOWED = {}
# Known bugs, by (fault kind, approach): such a run that reaches its time limit is counted as KNOWN,
# not as passed and not as a failure of the campaign; one that passes fails, so that the entry is
# removed once the bug is fixed.
KNOWN_FAILURES = {
    ("brain", "sons-bs"): "issue 34: after its brain is killed, SoNS-BS's new brain does not finish the "
                          "sweep (80-88 % covered at the time limit); the cause is not found yet",
}
# A stopped agent must be declared failed when stopped deadline_s + this or longer, and must not be
# when stopped deadline_s - this or shorter; in between either is right (the step it was stopped in
# had already waited for part of its deadline, and SIGCONT's agent takes a moment to answer).
STOP_MARGIN_S = 1.0


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def tail_lines(path, offset=0, n=3, end=None):
    """The last n non-empty lines of PATH between byte OFFSET and END (default: its end)."""
    try:
        with open(path, "rb") as f:
            f.seek(offset)
            text = f.read(-1 if end is None else max(0, end - offset)).decode("utf-8", "replace")
    except OSError:
        return []
    return [line for line in text.splitlines() if line.strip()][-n:]


def grep(path, pattern):
    try:
        with open(path, errors="replace") as f:
            return [line.rstrip("\n") for line in f if re.search(pattern, line)]
    except OSError:
        return []


def last_lines_summary(run_dir):
    """Each process's last log line, timestamps and ids masked, grouped: what the run ended on."""
    groups = {}
    logs = os.path.join(run_dir, "logs")
    for name in sorted(os.listdir(logs)) if os.path.isdir(logs) else []:
        if not name.endswith(".log"):
            continue
        last = tail_lines(os.path.join(logs, name), 0, 1)
        text = re.sub(r"^\[[0-9:.]+\] ", "", last[0]) if last else "(empty log)"
        text = re.sub(r"\[agent-\d+\]", "[agent-N]", text)
        text = re.sub(r"agent \d+ \(", "agent N (", text)
        groups.setdefault(text, []).append(name[:-4])
    out = ["last log lines: %s: %s" % (", ".join(names), text) for text, names in groups.items()]
    if os.path.isfile(os.path.join(run_dir, "world_diagnosis.txt")):
        out.append("the world's state and backtrace: %s" % os.path.join(run_dir, "world_diagnosis.txt"))
    return out


def check_world_folder(res, fault):
    """The world's run folder: exit status, metrics, completeness. Returns the metrics or None."""
    run_dir = fault["run_dir"]
    folder = os.path.join(run_dir, "world")
    missing = [f for f in RUN_FOLDER_FILES if not os.path.isfile(os.path.join(folder, f))
               or os.path.getsize(os.path.join(folder, f)) == 0]
    res["folder_missing"] = missing
    m = load_json(os.path.join(folder, "metrics.json"))
    world_rc = fault.get("world_rc")
    res["world_rc"] = world_rc
    if world_rc is None:
        res["problems"].append("the world did not exit within %s s (killed by the campaign)" % fault.get("run_timeout_s"))
        res["notes"] += last_lines_summary(run_dir)
    elif world_rc != 0:
        res["problems"].append("the world exited with %s" % world_rc)
    if m is None:
        res["problems"].append("no readable %s/world/metrics.json" % os.path.basename(run_dir))
        return None
    if missing:
        res["problems"].append("run folder incomplete, missing: %s" % ", ".join(missing))
    res["completed"] = bool(m.get("completed"))
    max_time = fault.get("max_time_s")
    # time_s and steps count from the end of the set-up (SoNS formation); the limit counts it too.
    total_s = (m.get("steps", 0) + m.get("setup_steps", 0)) * m.get("control_period_s", 0.1)
    res["time_limit"] = not res["completed"] and max_time is not None and total_s >= max_time - 1e-6
    res["steps"] = m.get("steps")
    res["covered_fraction"] = m.get("covered_fraction")
    res["failed_agents"] = [f.get("id") for f in m.get("failed_agents", [])]
    res["failed_agents_detail"] = m.get("failed_agents", [])
    if fault.get("require_complete") and not res["completed"]:
        res["problems"].append("the run did not complete (time_s %s, covered %s)" % (m.get("time_s"), m.get("covered_fraction")))
    elif res["time_limit"]:
        why = TIME_LIMIT_ALLOWED.get(fault["kind"])
        if why:
            res["notes"].append("reached its time limit, which a %s fault allows: %s" % (fault["kind"], why))
        else:
            res["problems"].append("the run reached its time limit (%s s, covered %s): a %s fault does not allow it"
                                   % (max_time, m.get("covered_fraction"), fault["kind"]))
    elif not res["completed"]:
        res["problems"].append("the run neither completed nor reached its time limit (time_s %s, covered %s)"
                               % (m.get("time_s"), m.get("covered_fraction")))
    return m


def check_failed_agents(res, fault):
    kind = fault["kind"]
    victims = sorted(fault.get("victims", []))
    got = res.get("failed_agents")
    if got is None:
        res["failed_agents_exact"] = None
        return
    if kind in ("kill", "brain", "netcut"):
        exact = sorted(got) == victims
    elif kind == "stop":
        exact = set(got) <= set(victims)
        res["stop_victim_declared_failed"] = bool(set(got) & set(victims))
        res["notes"].append("victim %s stopped %.1f s: %s" % (
            victims, fault.get("stop_s", 0),
            "declared failed" if res["stop_victim_declared_failed"] else "not declared failed"))
        check_stop_deadline(res, fault)
    else:  # monitor: nobody is to fail
        exact = got == []
    res["failed_agents_exact"] = exact
    if not exact:
        want = ("a subset of %s" % victims) if kind == "stop" else str(victims)
        res["problems"].append("failed_agents %s, expected %s" % (sorted(got), want))
    for f in res.get("failed_agents_detail", []):
        if fault.get("inject_step") is not None and f.get("step", 0) < fault["inject_step"] - 200:
            res["notes"].append("agent %s failed at step %s, before the fault (step %s)"
                                % (f.get("id"), f.get("step"), fault["inject_step"]))


def check_stop_deadline(res, fault):
    """A victim stopped longer than the lockstep's deadline_s is declared failed; shorter, it is not."""
    deadline, stop_s = fault.get("deadline_s"), fault.get("stop_s")
    if deadline is None or stop_s is None:
        res["problems"].append("fault.json has no deadline_s or stop_s: the deadline rule cannot be checked")
        return
    declared = res["stop_victim_declared_failed"]
    if stop_s >= deadline + STOP_MARGIN_S and not declared:
        res["problems"].append("the victim stopped %.1f s, longer than deadline_s %.1f s, was not declared failed"
                               % (stop_s, deadline))
    elif stop_s <= deadline - STOP_MARGIN_S and declared:
        res["problems"].append("the victim stopped %.1f s, shorter than deadline_s %.1f s, was declared failed"
                               % (stop_s, deadline))


def check_monitor(res, fault, world_metrics):
    run_dir = fault["run_dir"]
    if fault["kind"] == "monitor":
        m2 = load_json(os.path.join(run_dir, "monitor2", "metrics.json"))
        rc = fault.get("monitor2_rc")
        res["monitor2_rc"] = rc
        ok = rc == 0 and m2 is not None
        if ok and world_metrics is not None and m2.get("steps") != world_metrics.get("steps"):
            ok = False
            res["problems"].append("the restarted monitor's metrics say %s steps, the world's %s"
                                   % (m2.get("steps"), world_metrics.get("steps")))
        elif not ok:
            last = tail_lines(os.path.join(run_dir, "logs", "monitor2.log"), 0, 2)
            res["problems"].append("the restarted monitor got no result (exit %s; log: %s)" % (rc, " | ".join(last)))
        res["monitor_result"] = ok
    else:
        rc = fault.get("monitor_rc")
        ok = rc == 0 and os.path.isfile(os.path.join(run_dir, "metrics.json"))
        res["monitor_result"] = ok
        if not ok:
            last = tail_lines(os.path.join(run_dir, "logs", "monitor.log"), 0, 2)
            res["warnings"].append("the monitor got no result (exit %s; log: %s)" % (rc, " | ".join(last)))


def check_world_kill(res, fault):
    """kind world: every agent and the monitor exit by themselves within the grace, non-zero, saying why."""
    procs = []
    grace = fault.get("grace_s", 5)
    for p in fault.get("processes", []):
        # What it wrote between the kill and the end of the grace (later come the campaign's own
        # SIGTERM's traces). The log file and stderr carry the same lines: each once.
        after = []
        for key in ("log", "stderr"):
            if p.get(key):
                for line in tail_lines(p[key], p.get(key + "_offset", 0), 3, p.get(key + "_end")):
                    if line not in after:
                        after.append(line)
        message = [line for line in after if re.search(r"world", line, re.I)]
        entry = {"name": p["name"], "exited": p["exited"], "exit_s": p.get("exit_s"), "rc": p.get("rc"),
                 "message": message[-1] if message else None, "last_lines": after[-2:]}
        entry["late"] = not p["exited"] and p.get("exit_s") is not None
        problems = []
        if not p["exited"]:
            problems.append("still running %s s after the world was killed" % grace)
        elif p.get("rc") == 0:
            problems.append("exited 0")
        if p.get("exit_s") is not None and not message:
            problems.append("no message about the world in its log")
        entry["problems"] = problems
        procs.append(entry)
    res["processes"] = procs
    alive = [p["name"] for p in procs if not p["exited"]]
    res["alive_after_grace"] = alive
    late = ["%s (%.1f s)" % (p["name"], p["exit_s"]) for p in procs if p["late"]]
    never = [p["name"] for p in procs if p["exit_s"] is None]
    if late:
        res["notes"].append("exited after the %s s grace: %s" % (grace, ", ".join(late)))
    if never:
        res["notes"].append("still running %s s after the world was killed (then SIGTERMed by the campaign): %s"
                            % (fault.get("observe_s"), ", ".join(never)))
    zero = [p["name"] for p in procs if p["exit_s"] is not None and p["rc"] == 0]
    silent = [p["name"] for p in procs if p["exit_s"] is not None and not p["message"]]
    if alive:
        res["problems"].append("%d of %d processes still running %s s after the world was killed: %s"
                               % (len(alive), len(procs), grace, ", ".join(alive)))
    if zero:
        res["problems"].append("exited 0: %s" % ", ".join(zero))
    if silent:
        res["problems"].append("no message about the world in the log of: %s" % ", ".join(silent))
    res["world_kill_ok"] = not res["problems"]


def evaluate(run_dir):
    """Writes RUN_DIR/result.json. A run that cannot be evaluated has none, and fails the table."""
    try:
        return evaluate_run(run_dir)
    except Exception as e:  # a malformed fault.json or metrics.json: said, never a silent pass
        print("campaign_report.py: cannot evaluate %s: %s: %s" % (run_dir, type(e).__name__, e), file=sys.stderr)
        return 2


def evaluate_run(run_dir):
    fault = load_json(os.path.join(run_dir, "fault.json"))
    if fault is None:
        print("campaign_report.py: no readable %s/fault.json" % run_dir, file=sys.stderr)
        return 2
    fault["run_dir"] = run_dir
    res = {k: fault.get(k) for k in ("run", "kind", "approach", "seed", "domain", "victims", "inject_step",
                                     "inject_step_seen", "stop_s", "wall_s")}
    res["run_dir"] = run_dir
    res["problems"], res["notes"], res["warnings"] = [], [], []
    if fault.get("skip_reason"):
        res["status"] = "skipped"
        res["skip_reason"] = fault["skip_reason"]
    elif fault.get("setup_error"):
        res["problems"].append(fault["setup_error"])
        res["setup_failed"] = True
        res["notes"] += last_lines_summary(run_dir)
        res["lost"] = fault["kind"] != "world"
        res["status"] = "fail"
    elif fault.get("inject_step_seen") is None:
        res["problems"].append("the fault was never injected: %s" % fault.get("inject_error", "?"))
        res["status"] = "fail"
    elif fault["kind"] == "world":
        check_world_kill(res, fault)
        res["status"] = "ok" if not res["problems"] else "fail"
    else:
        m = check_world_folder(res, fault)
        res["lost"] = bool(res["problems"])
        check_failed_agents(res, fault)
        check_monitor(res, fault, m)
        if fault.get("agents_left"):
            res["warnings"].append("agents still running 10 s after the world exited: %s" % fault["agents_left"])
        removal = grep(os.path.join(run_dir, "logs", "worldsim.log"), r"its UAV is removed|declared failed")
        res["world_log_failures"] = removal[:6]
        res["status"] = "ok" if not res["problems"] else "fail"
        apply_known_failure(res)
    with open(os.path.join(run_dir, "result.json"), "w") as f:
        json.dump(res, f, indent=1)
    print(one_line(res))
    return 0


def apply_known_failure(res):
    why = KNOWN_FAILURES.get((res["kind"], res["approach"]))
    if why is None:
        return
    if res["status"] == "ok":
        res["status"] = "fail"
        res["problems"].append("a known failure now passes (%s): remove it from KNOWN_FAILURES" % why)
    elif res.get("time_limit") and len(res["problems"]) == 1:
        res["status"] = "known"
        res["notes"].append("KNOWN FAILURE, " + why + ": " + res["problems"].pop())


def one_line(r):
    head = "run %02d %-7s %-13s seed %-3s" % (r["run"], r["kind"], r["approach"], r["seed"])
    if r["status"] == "skipped":
        return "%s SKIPPED: %s" % (head, r["skip_reason"])
    fault = ""
    if r.get("victims"):
        fault = "victims %s" % r["victims"]
    if r["kind"] == "stop" and r.get("stop_s") is not None:
        fault += " for %.1f s" % r["stop_s"]
    if r.get("inject_step_seen") is not None:
        fault += " at step %s" % r["inject_step_seen"]
    if r["kind"] == "monitor":
        fault = "monitor killed" + fault
    if r["kind"] == "world":
        fault = "world killed" + fault
    if r.get("setup_failed"):
        fault, outcome = "", "the run never started, no fault injected"
    elif r["kind"] == "world":
        n = len(r.get("processes", []))
        done = sum(1 for p in r.get("processes", []) if p["exited"])
        outcome = "%d/%d exited within the grace" % (done, n)
    elif "completed" in r:
        outcome = "completed" if r["completed"] else ("time limit" if r.get("time_limit") else "INCOMPLETE")
        if not r["completed"] and r.get("covered_fraction") is not None:
            outcome += " (covered %.1f %%)" % (100 * r["covered_fraction"])
        outcome += ", failed_agents %s" % sorted(r.get("failed_agents") or [])
    else:
        outcome = "no result"
    line = "%s %-4s %s" % (head, r["status"].upper(), (fault.strip() + ": " if fault.strip() else "") + outcome)
    if r["problems"]:
        line += " -- " + "; ".join(r["problems"])
    return line


def unevaluated(out, name):
    """A failed entry for the run folder NAME, which has no readable result.json."""
    m = re.match(r"run_(\d+)-(\w+)$", name)
    return {"run": int(m.group(1)) if m else -1, "kind": m.group(2) if m else "?", "approach": "?", "seed": "?",
            "status": "fail", "run_dir": os.path.join(out, name), "notes": [], "warnings": [],
            "problems": ["could not be evaluated: no readable %s/result.json" % name]}


def table(out):
    runs = []
    for name in sorted(os.listdir(out)):
        if name.startswith("run_") and os.path.isdir(os.path.join(out, name)):
            r = load_json(os.path.join(out, name, "result.json"))
            runs.append(r if isinstance(r, dict) and "status" in r else unevaluated(out, name))
    meta = load_json(os.path.join(out, "campaign_config.json")) or {}
    campaign_problems = []
    if meta.get("runs") != len(runs):
        campaign_problems.append("the table has %d runs, the campaign was configured for %s (%s)"
                                 % (len(runs), meta.get("runs", "?"), "campaign_config.json" if meta else
                                    "no readable campaign_config.json"))
    summary = {}
    for kind in KINDS + sorted({r["kind"] for r in runs} - set(KINDS)):
        rs = [r for r in runs if r["kind"] == kind]
        if not rs:
            continue
        done = [r for r in rs if r["status"] != "skipped"]
        s = {"runs": len(rs), "skipped": len(rs) - len(done),
             "passed": sum(r["status"] == "ok" for r in done), "failed": sum(r["status"] == "fail" for r in done),
             "known": sum(r["status"] == "known" for r in done)}
        if kind == "world":
            s["all_exited_within_grace"] = sum(1 for r in done if r.get("processes") and not r.get("alive_after_grace"))
            s["processes_left_alive"] = sum(len(r.get("alive_after_grace") or []) for r in done)
        else:
            s["completed"] = sum(1 for r in done if r.get("completed"))
            s["time_limit"] = sum(1 for r in done if r.get("time_limit"))
            s["lost"] = sum(1 for r in done if r.get("lost"))
            s["failed_agents_exact_yes"] = sum(1 for r in done if r.get("failed_agents_exact") is True)
            s["failed_agents_exact_no"] = sum(1 for r in done if r.get("failed_agents_exact") is False)
            if kind == "stop":
                s["victim_declared_failed"] = sum(1 for r in done if r.get("stop_victim_declared_failed"))
            if kind == "monitor":
                s["restarted_monitor_got_result"] = sum(1 for r in done if r.get("monitor_result"))
        skip = sorted({r["skip_reason"] for r in rs if r["status"] == "skipped"})
        if skip:
            s["skip_reasons"] = skip
        summary[kind] = s

    lines = []
    hdr = "%-8s %5s %9s %10s %5s %13s %7s %7s %7s  %s" % (
        "kind", "runs", "completed", "time-limit", "lost", "f_agents y/n", "skipped", "passed", "failed", "notes")
    lines.append(hdr)
    lines.append("-" * len(hdr))
    for kind, s in summary.items():
        notes = []
        if kind == "world":
            cells = ("-", "-", "-", "-")
            notes.append("all exited <= %ss: %d/%d, processes left alive: %d" % (
                meta.get("grace_s", 5), s["all_exited_within_grace"], s["runs"] - s["skipped"], s["processes_left_alive"]))
        else:
            cells = (s["completed"], s["time_limit"], s["lost"],
                     "%d/%d" % (s["failed_agents_exact_yes"], s["failed_agents_exact_no"]))
            if kind == "stop":
                notes.append("victim declared failed in %d" % s["victim_declared_failed"])
            if kind == "monitor":
                notes.append("restarted monitor got the result in %d" % s["restarted_monitor_got_result"])
        if s.get("skip_reasons"):
            notes.append("skipped: " + "; ".join(s["skip_reasons"]))
        if s["known"]:
            notes.append("known failures: %d" % s["known"])
        lines.append("%-8s %5d %9s %10s %5s %13s %7d %7d %7d  %s" % (
            (kind, s["runs"]) + cells + (s["skipped"], s["passed"], s["failed"], ", ".join(notes))))
    total_failed = sum(s["failed"] for s in summary.values())
    lines.append("-" * len(hdr))
    lines.append("%d runs, %d passed, %d failed, %d known failures, %d skipped" % (
        len(runs), sum(s["passed"] for s in summary.values()), total_failed, sum(s["known"] for s in summary.values()),
        sum(s["skipped"] for s in summary.values())))
    lines += ["CAMPAIGN FAILED: " + p for p in campaign_problems]
    lines.append("")
    lines.append("runs:")
    lines += ["  " + one_line(r) for r in runs]
    warn = [(r, w) for r in runs for w in r.get("warnings", [])]
    if warn:
        lines.append("")
        lines.append("warnings (not counted as failures):")
        lines += ["  run %02d %s: %s" % (r["run"], r["kind"], w) for r, w in warn]
    notes = [(r, n) for r in runs for n in r.get("notes", [])]
    if notes:
        lines.append("")
        lines.append("notes:")
        lines += ["  run %02d %s: %s" % (r["run"], r["kind"], n) for r, n in notes]
    world_runs = [r for r in runs if r["kind"] == "world" and r["status"] == "fail"]
    for r in world_runs:
        lines.append("")
        lines.append("run %02d world kill, per process:" % r["run"])
        for p in r.get("processes", []):
            if p["exit_s"] is None:
                state = "running after %ss" % meta.get("observe_s", "?") if meta.get("observe_s") else "STILL RUNNING"
            else:
                state = "exit %s after %.1f s%s" % (p["rc"], p["exit_s"], "" if p["exited"] else " (late)")
            lines.append("  %-9s %-22s %s" % (p["name"], state, p["message"] or ("last log: " + " | ".join(p["last_lines"]) if p["last_lines"] else "nothing logged after the kill")))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "campaign.txt"), "w") as f:
        f.write(text)
    with open(os.path.join(out, "campaign.json"), "w") as f:
        json.dump({"config": meta, "summary": summary, "failed": total_failed, "campaign_problems": campaign_problems,
                   "runs": runs}, f, indent=1)
    sys.stdout.write(text)
    return 1 if total_failed or campaign_problems else 0


def main(argv):
    if len(argv) == 3 and argv[1] == "evaluate":
        return evaluate(argv[2])
    if len(argv) == 3 and argv[1] == "table":
        return table(argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
