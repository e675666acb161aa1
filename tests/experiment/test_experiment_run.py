"""A small experiment end to end (2 approaches x 3 runs, short arena): every file is written, and
resuming after an interruption redoes no finished run."""
import csv
import json
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

from experiment_util import SHORT, experiment_command, progress_lines, run_experiment

RUN_FILES = ["metrics.json", "visits.csv", "coverage.csv", "run.json", "run.log"]
TOP_FILES = ["experiment.json", "scenario.yaml", "summary.csv", "summary.md", "coverage_over_time.png",
             "violins.png", "heatmaps.png"]


class SmallExperiment(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="experiment-"))
        cls.out = cls.tmp / "small"
        cls.first = run_experiment(cls.out, "--scenario", str(SHORT), "--approaches", "rb,pm", "--runs", "3")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def folder(self, approach, seed):
        return self.out / "runs" / approach / f"seed-{seed:03d}"

    def test_runs_every_run_and_writes_every_file(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr)
        self.assertEqual(len(progress_lines(self.first.stdout)), 6, self.first.stdout)
        for name in TOP_FILES:
            self.assertGreater((self.out / name).stat().st_size, 0, name)
        for approach in ("rb", "pm"):
            for seed in (1, 2, 3):
                for name in RUN_FILES:
                    self.assertTrue((self.folder(approach, seed) / name).is_file(), f"{approach} {seed} {name}")
                record = json.loads((self.folder(approach, seed) / "run.json").read_text())
                self.assertEqual((record["approach"], record["seed"], record["backend"]), (approach, seed, "inprocess"))
                self.assertTrue(record["git_revision"])
                metrics = json.loads((self.folder(approach, seed) / "metrics.json").read_text())
                self.assertEqual((metrics["approach"], metrics["seed"], metrics["agents"]), (approach, seed, 8))

    def test_summary_rows_match_the_runs(self):
        with open(self.out / "summary.csv") as f:
            rows = {r["approach"]: r for r in csv.DictReader(f)}
        self.assertEqual(set(rows), {"rb", "pm"})
        cct = [json.loads((self.folder("pm", s) / "metrics.json").read_text())["cct_s"] for s in (1, 2, 3)]
        self.assertEqual(rows["pm"]["runs"], "3")
        self.assertAlmostEqual(float(rows["pm"]["cct_s_mean"]), sum(cct) / 3, places=5)
        self.assertAlmostEqual(float(rows["rb"]["cct_ratio_rb"]), 1.0, places=9)
        self.assertIn("| PM | 3 (3) |", self.first.stdout)

    def test_rerun_redoes_nothing_and_a_lost_run_is_redone(self):
        before = {p: p.read_bytes() for p in self.out.glob("runs/*/*/run.json")}
        again = run_experiment(self.out, "--scenario", str(SHORT), "--approaches", "rb,pm", "--runs", "3")
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(progress_lines(again.stdout), [])
        self.assertIn("6 already done, 0 to run", again.stdout)
        self.assertEqual({p: p.read_bytes() for p in self.out.glob("runs/*/*/run.json")}, before)
        # A run folder half written (as an interrupted run leaves it) is redone.
        shutil.rmtree(self.folder("pm", 2))
        self.folder("pm", 2).with_name("seed-002.partial").mkdir()
        third = run_experiment(self.out, "--scenario", str(SHORT), "--approaches", "rb,pm", "--runs", "3")
        self.assertEqual(third.returncode, 0, third.stderr)
        self.assertEqual([line.split("]")[1].split(":")[0].strip() for line in progress_lines(third.stdout)],
                         ["pm seed 2"])
        self.assertFalse(self.folder("pm", 2).with_name("seed-002.partial").exists())

    def test_summary_only_publishes_the_summary_and_figures(self):
        published = self.tmp / "published"
        r = run_experiment(self.out, "--scenario", str(SHORT), "--approaches", "rb,pm", "--runs", "3",
                           "--summary-only", "--publish", str(published))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(progress_lines(r.stdout), [])
        for name in ["summary.csv", "summary.md", "coverage_over_time.png", "violins.png", "heatmaps.png"]:
            self.assertEqual((published / name).read_bytes(), (self.out / name).read_bytes(), name)

    def test_another_scenario_in_the_same_folder_is_refused(self):
        other = self.tmp / "other.yaml"
        other.write_text(SHORT.read_text() + "seed: 99\n")
        r = run_experiment(self.out, "--scenario", str(other), "--approaches", "rb", "--runs", "1")
        self.assertEqual(r.returncode, 2)
        self.assertIn("another scenario", r.stderr)


class BadInput(unittest.TestCase):
    def check_refused(self, expected, *args, plan_text=None):
        with tempfile.TemporaryDirectory() as d:
            if plan_text is not None:
                plan = Path(d) / "plan.yaml"
                plan.write_text(plan_text)
                args = ("--plan", str(plan), *args)
            r = run_experiment(Path(d) / "out", *args)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertIn(expected, r.stderr)
            self.assertFalse((Path(d) / "out").exists())

    def test_unknown_approach(self):
        self.check_refused("unknown approach 'rw'", "--approaches", "rb,rw")

    def test_no_runs(self):
        self.check_refused("runs: expected an integer >= 1", "--runs", "0")

    def test_unknown_plan_key(self):
        self.check_refused("unknown key 'rounds'", plan_text="rounds: 3\n")

    def test_a_time_limit_that_is_not_a_number_of_seconds(self):
        for value in ("nan", "inf", "1e300", "0"):
            self.check_refused("run_timeout_s: expected a number of seconds in (0, 1e7]", "--run-timeout-s", value)

    def test_a_path_that_is_not_a_string(self):
        self.check_refused("scenario: expected a path, got 5", plan_text="scenario: 5\n")

    def test_missing_scenario(self):
        self.check_refused("scenario: cannot read", "--scenario", "/nonexistent.yaml")


class TimedOut(unittest.TestCase):
    def test_a_run_past_its_time_limit_is_stopped_and_reported(self):
        with tempfile.TemporaryDirectory() as d:
            # Ten hours of flight in a 400 m arena take a second or more, so no run can be over before
            # the runner first looks at it, however late a loaded machine lets it look. (A run of the
            # short arena, quicker than that delay under load, once came back complete.)
            scenario = Path(d) / "long.yaml"
            scenario.write_text("agents: 8\nworld:\n  arena:\n    size_m: 400\n  max_time_s: 36000\n  start:\n"
                                "    width_m: 12\n    depth_m: 2\n")
            r = run_experiment(Path(d) / "out", "--scenario", str(scenario), "--approaches", "rb", "--runs", "2",
                               "--run-timeout-s", "0.001")
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn("2 runs failed", r.stderr)
            self.assertEqual(r.stderr.count("timed out after 0.001 s"), 2, r.stderr)
            self.assertEqual(list((Path(d) / "out").glob("runs/*/*/run.json")), [])


class Interrupted(unittest.TestCase):
    def test_ctrl_c_then_resume_redoes_no_finished_run(self):
        with tempfile.TemporaryDirectory() as d:
            out = Path(d) / "interrupted"
            # The paper's arena and one job, so that the runs last long enough to interrupt.
            args = ["--approaches", "rb,pm", "--runs", "3", "--jobs", "1"]
            child = subprocess.Popen(experiment_command(out, *args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True)
            deadline = time.monotonic() + 120
            while not list(out.glob("runs/*/*/run.json")) and time.monotonic() < deadline:
                time.sleep(0.01)
            child.send_signal(signal.SIGINT)
            stdout, stderr = child.communicate(timeout=60)
            self.assertEqual(child.returncode, 130, stdout + stderr)
            self.assertIn("run the same command to resume", stderr)
            finished = {p.parent: p.read_bytes() for p in out.glob("runs/*/*/run.json")}
            self.assertGreaterEqual(len(finished), 1)
            self.assertLess(len(finished), 6)

            resumed = run_experiment(out, *args)
            self.assertEqual(resumed.returncode, 0, resumed.stderr)
            self.assertEqual(len(progress_lines(resumed.stdout)), 6 - len(finished), resumed.stdout)
            for folder, record in finished.items():
                self.assertEqual((folder / "run.json").read_bytes(), record, f"{folder} was redone")
            self.assertEqual(len(list(out.glob("runs/*/*/run.json"))), 6)
            self.assertEqual(list(out.glob("runs/*/*.partial")), [])


if __name__ == "__main__":
    unittest.main()
