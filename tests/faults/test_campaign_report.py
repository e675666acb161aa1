"""The fault campaign's checks (campaign_report.py), each shown to fail on a run folder made to break it.

Run folders are crafted as campaign.sh writes them: fault.json, the world's run folder, the logs.
python3 standard library only: python3 -m unittest -v test_campaign_report
"""
import contextlib
import io
import json
import os
import tempfile
import unittest

import campaign_report


def write_json(path, value):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(value, f)


class CampaignReportTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def make_run(self, run, kind, completed=True, steps=1000, failed_agents=(), **fault):
        """A run folder of a run that went as asked; returns its path."""
        run_dir = os.path.join(self.out, "run_%02d-%s" % (run, kind))
        f = {"run": run, "kind": kind, "approach": "rb", "seed": 1 + run, "domain": 200, "victims": [3],
             "inject_step": 200, "inject_step_seen": 210, "stop_s": None, "wall_s": 10, "max_time_s": 2500,
             "run_timeout_s": 240, "grace_s": 5, "observe_s": 35, "deadline_s": 5, "require_complete": False,
             "world_rc": 0, "monitor_rc": 0, "monitor2_rc": None, "agents_left": "", "skip_reason": "",
             "setup_error": "", "inject_error": "", "processes": []}
        f.update(fault)
        write_json(os.path.join(run_dir, "fault.json"), f)
        write_json(os.path.join(run_dir, "world", "metrics.json"), {
            "completed": completed, "steps": steps, "setup_steps": 0, "control_period_s": 0.1, "time_s": steps / 10,
            "covered_fraction": 1.0 if completed else 0.8,
            "failed_agents": [{"id": i, "step": 300} for i in failed_agents]})
        for name in ("visits.csv", "coverage.csv"):
            with open(os.path.join(run_dir, "world", name), "w") as out:
                out.write("x\n")
        write_json(os.path.join(run_dir, "metrics.json"), {"steps": steps})
        return run_dir

    def evaluate(self, run_dir):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()) as err:
            rc = campaign_report.evaluate(run_dir)
        self.stderr = err.getvalue()
        return rc, campaign_report.load_json(os.path.join(run_dir, "result.json"))

    def table(self, runs_configured):
        write_json(os.path.join(self.out, "campaign_config.json"), {"runs": runs_configured, "grace_s": 5})
        with contextlib.redirect_stdout(io.StringIO()) as text:
            rc = campaign_report.table(self.out)
        return rc, text.getvalue()

    # A run that reaches its time limit.
    def test_a_completed_run_passes(self):
        _, r = self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        self.assertEqual(r["status"], "ok", r["problems"])

    def test_a_run_at_its_time_limit_fails_and_says_why(self):
        _, r = self.evaluate(self.make_run(0, "kill", completed=False, steps=25000, failed_agents=[3]))
        self.assertTrue(r["time_limit"])
        self.assertEqual(r["status"], "fail")
        self.assertIn("reached its time limit (2500 s, covered 0.8): a kill fault does not allow it", r["problems"][0])

    def test_a_kind_that_allows_the_time_limit_passes_and_says_why(self):
        saved = dict(campaign_report.TIME_LIMIT_ALLOWED)
        campaign_report.TIME_LIMIT_ALLOWED["kill"] = "a crafted reason"
        try:
            _, r = self.evaluate(self.make_run(0, "kill", completed=False, steps=25000, failed_agents=[3]))
        finally:
            campaign_report.TIME_LIMIT_ALLOWED.clear()
            campaign_report.TIME_LIMIT_ALLOWED.update(saved)
        self.assertEqual(r["status"], "ok", r["problems"])
        self.assertTrue(any("a crafted reason" in n for n in r["notes"]), r["notes"])

    def test_no_kind_allows_the_time_limit_today(self):
        self.assertEqual(campaign_report.TIME_LIMIT_ALLOWED, {})

    # A known bug (KNOWN_FAILURES): counted apart while it fails, a failure once it passes.
    def test_a_known_failure_at_its_time_limit_is_known_and_does_not_fail_the_table(self):
        self.make_run(0, "brain", approach="sons-bs", completed=False, steps=25000, failed_agents=[3])
        _, r = self.evaluate(os.path.join(self.out, "run_00-brain"))
        self.assertEqual(r["status"], "known", r["problems"])
        self.assertTrue(any("KNOWN FAILURE" in n for n in r["notes"]), r["notes"])
        rc, text = self.table(1)
        self.assertEqual(rc, 0, text)
        self.assertIn("0 failed, 1 known failures", text)

    def test_a_known_failure_that_passes_fails(self):
        _, r = self.evaluate(self.make_run(0, "brain", approach="sons-bs", failed_agents=[3]))
        self.assertEqual(r["status"], "fail")
        self.assertIn("a known failure now passes", r["problems"][0])

    def test_the_same_fault_on_another_approach_is_not_known(self):
        _, r = self.evaluate(self.make_run(0, "brain", approach="sons-rw", completed=False, steps=25000, failed_agents=[3]))
        self.assertEqual(r["status"], "fail")

    # A stopped agent and deadline_s.
    def stop_run(self, stop_s, declared):
        return self.evaluate(self.make_run(1, "stop", stop_s=stop_s, failed_agents=[3] if declared else []))[1]

    def test_stopped_longer_than_the_deadline_and_declared_failed_passes(self):
        self.assertEqual(self.stop_run(8, True)["status"], "ok")

    def test_stopped_longer_than_the_deadline_and_not_declared_failed_fails(self):
        r = self.stop_run(8, False)
        self.assertEqual(r["status"], "fail")
        self.assertIn("stopped 8.0 s, longer than deadline_s 5.0 s, was not declared failed", r["problems"][0])

    def test_stopped_shorter_than_the_deadline_and_declared_failed_fails(self):
        r = self.stop_run(2, True)
        self.assertEqual(r["status"], "fail")
        self.assertIn("stopped 2.0 s, shorter than deadline_s 5.0 s, was declared failed", r["problems"][0])

    def test_stopped_shorter_than_the_deadline_and_not_declared_failed_passes(self):
        self.assertEqual(self.stop_run(2, False)["status"], "ok")

    def test_stopped_about_the_deadline_passes_either_way(self):
        self.assertEqual(self.stop_run(5, True)["status"], "ok")
        self.assertEqual(self.stop_run(5, False)["status"], "ok")

    def test_a_stop_without_deadline_s_fails(self):
        _, r = self.evaluate(self.make_run(1, "stop", stop_s=8, deadline_s=None, failed_agents=[3]))
        self.assertEqual(r["status"], "fail")
        self.assertIn("the deadline rule cannot be checked", r["problems"][0])

    # A run that cannot be evaluated, and the run count.
    def test_the_table_passes_when_every_configured_run_passed(self):
        self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        self.evaluate(self.make_run(1, "stop", stop_s=2))
        rc, text = self.table(2)
        self.assertEqual(rc, 0, text)
        self.assertIn("2 runs, 2 passed, 0 failed", text)

    def test_a_run_that_cannot_be_evaluated_fails_the_campaign(self):
        self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        broken = self.make_run(1, "kill", failed_agents=[3])
        write_json(os.path.join(broken, "world", "metrics.json"), {"completed": False, "steps": "many"})
        rc, result = self.evaluate(broken)
        self.assertEqual(rc, 2)
        self.assertIsNone(result)
        self.assertIn("cannot evaluate", self.stderr)
        rc, text = self.table(2)
        self.assertEqual(rc, 1, text)
        self.assertIn("2 runs, 1 passed, 1 failed", text)
        self.assertIn("run 01 kill", text)
        self.assertIn("could not be evaluated: no readable run_01-kill/result.json", text)

    def test_a_run_without_fault_json_fails_the_campaign(self):
        self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        os.makedirs(os.path.join(self.out, "run_01-stop"))
        rc, text = self.table(2)
        self.assertEqual(rc, 1, text)
        self.assertIn("could not be evaluated", text)

    def test_fewer_runs_than_configured_fail_the_campaign(self):
        self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        self.evaluate(self.make_run(1, "stop", stop_s=2))
        rc, text = self.table(3)
        self.assertEqual(rc, 1, text)
        self.assertIn("CAMPAIGN FAILED: the table has 2 runs, the campaign was configured for 3", text)
        with open(os.path.join(self.out, "campaign.json")) as f:
            self.assertEqual(len(json.load(f)["campaign_problems"]), 1)

    def test_a_campaign_without_its_config_fails(self):
        self.evaluate(self.make_run(0, "kill", failed_agents=[3]))
        with contextlib.redirect_stdout(io.StringIO()) as text:
            rc = campaign_report.table(self.out)
        self.assertEqual(rc, 1)
        self.assertIn("no readable campaign_config.json", text.getvalue())


if __name__ == "__main__":
    unittest.main()
