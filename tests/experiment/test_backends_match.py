"""The experiment's in-process and DDS backends give the same per-run results for the same seeds
(RB, two runs, 25 agent processes each over DDS, the two DDS runs in parallel on two domains)."""
import json
import shutil
import tempfile
import unittest
from pathlib import Path

from experiment_util import progress_lines, run_experiment


def results(folder):
    metrics = json.loads((folder / "metrics.json").read_text())
    metrics.pop("timing")
    return metrics, (folder / "visits.csv").read_bytes(), (folder / "coverage.csv").read_bytes()


class BackendsMatch(unittest.TestCase):
    def test_same_seeds_same_results(self):
        tmp = Path(tempfile.mkdtemp(prefix="experiment-backends-"))
        try:
            common = ["--approaches", "rb", "--runs", "2", "--jobs", "2"]
            dds = run_experiment(tmp / "dds", *common, "--backend", "dds", "--dds-first-domain", "172")
            self.assertEqual(dds.returncode, 0, dds.stdout + dds.stderr)
            inproc = run_experiment(tmp / "inprocess", *common)
            self.assertEqual(inproc.returncode, 0, inproc.stdout + inproc.stderr)
            self.assertEqual(len(progress_lines(dds.stdout)), 2)
            for seed in (1, 2):
                name = f"runs/rb/seed-{seed:03d}"
                a, b = results(tmp / "dds" / name), results(tmp / "inprocess" / name)
                self.assertTrue(a[0]["completed"])
                self.assertEqual(a[0], b[0], f"seed {seed}: metrics differ")
                self.assertEqual(a[1], b[1], f"seed {seed}: visits.csv differs")
                self.assertEqual(a[2], b[2], f"seed {seed}: coverage.csv differs")
                record = json.loads((tmp / "dds" / name / "run.json").read_text())
                self.assertEqual(record["backend"], "dds")
                print(f"seed {seed}: DDS run took {record['wall_s']:.1f} s")
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
