"""deploy/experiment/ablation.py: sons-arw's ablation table from the experiment runner's summaries."""
import csv
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path
from unittest import mock

from experiment_util import BUILD, PYTHON, ROOT

sys.path.insert(0, str(ROOT / "deploy" / "experiment"))
import ablation  # noqa: E402


class Ablation(unittest.TestCase):
    def test_every_override_file_exists(self):
        for _, override in ablation.VARIANTS:
            if override is not None:
                self.assertTrue((ablation.CONFIGS / override).is_file(), override)

    def test_zero_runs_is_refused_in_one_line(self):
        r = subprocess.run([PYTHON, str(ROOT / "deploy" / "experiment" / "ablation.py"), "--runs", "0"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--runs must be at least 1", r.stderr)

    def test_two_variants_make_a_table_of_two_rows(self):
        variants = [("all rules", None), ("without edge_strips", "without_edge_strips.yaml")]
        with tempfile.TemporaryDirectory() as tmp, mock.patch.object(ablation, "VARIANTS", variants):
            out, published = Path(tmp) / "out", Path(tmp) / "docs"
            self.assertEqual(ablation.main(["--runs", "1", "--out", str(out), "--build-dir", str(BUILD),
                                            "--publish", str(published)]), 0)
            rows = list(csv.DictReader(open(published / "ablation.csv")))
            self.assertEqual([r["variant"] for r in rows], ["all rules", "without edge_strips"])
            for r in rows:
                self.assertEqual(r["runs"], "1")
            self.assertGreater(float(rows[0]["cct_s_mean"]), 50)  # seed 1 completes (about 109 s)
            table = (published / "ablation.md").read_text().splitlines()
            self.assertEqual(len(table), 4)  # header, rule, two rows
            self.assertTrue(table[2].startswith("| all rules | 1/1 |"))


if __name__ == "__main__":
    unittest.main()
