"""Summary statistics of deploy/experiment/summary.py against values computed by hand."""
import csv
import math
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "deploy" / "experiment"))
import summary  # noqa: E402


def run(cct_s, tcu, lcu, completed=True):
    return {"completed": completed, "cct_s": cct_s if completed else None,
            "cct_steps": round(cct_s * 10) if completed else None,
            "cct_paper_steps": cct_s / 0.026 if completed else None, "tcu": tcu, "lcu": lcu}


class MeanSd(unittest.TestCase):
    def test_sample_sd_uses_n_minus_one(self):
        # 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squared deviations sum 32, 32 / 7 = 4.5714...
        mean, sd = summary.mean_sd([2, 4, 4, 4, 5, 5, 7, 9])
        self.assertEqual(mean, 5.0)
        self.assertAlmostEqual(sd, math.sqrt(32 / 7), places=12)

    def test_one_value_has_no_sd_and_none_has_no_mean(self):
        self.assertEqual(summary.mean_sd([3.5])[0], 3.5)
        self.assertTrue(math.isnan(summary.mean_sd([3.5])[1]))
        self.assertTrue(all(math.isnan(v) for v in summary.mean_sd([])))


class Summarise(unittest.TestCase):
    def setUp(self):
        self.rows = {r["approach"]: r for r in summary.summarise({
            "rb": [run(400, -2.0, -1.0), run(600, -3.0, -2.0)],
            "pm": [run(800, -1.0, -0.5), run(1000, -2.0, -1.5), run(0, -4.0, -3.0, completed=False)],
        })}

    def test_cct_over_completed_runs_and_ratio_to_rb(self):
        pm, rb = self.rows["pm"], self.rows["rb"]
        self.assertEqual((rb["runs"], rb["completed"]), (2, 2))
        self.assertEqual((pm["runs"], pm["completed"]), (3, 2))
        self.assertEqual(rb["cct_s_mean"], 500.0)
        self.assertAlmostEqual(rb["cct_s_sd"], math.sqrt(2 * 100 ** 2), places=9)  # 141.42
        self.assertEqual(pm["cct_s_mean"], 900.0)
        self.assertAlmostEqual(pm["cct_ratio_rb"], 1.8, places=12)
        self.assertEqual(rb["cct_ratio_rb"], 1.0)
        self.assertEqual(rb["cct_steps_mean"], 5000.0)
        self.assertAlmostEqual(rb["cct_paper_steps_mean"], 500 / 0.026, places=6)

    def test_uniformity_over_every_run_and_the_ratio_of_means(self):
        pm = self.rows["pm"]
        self.assertAlmostEqual(pm["tcu_mean"], -7 / 3, places=12)
        # deviations from -7/3: 4/3, 1/3, -5/3 -> squares 16/9 + 1/9 + 25/9 = 42/9, / 2 = 7/3
        self.assertAlmostEqual(pm["tcu_sd"], math.sqrt(7 / 3), places=12)
        self.assertAlmostEqual(pm["lcu_mean"], -5 / 3, places=12)
        self.assertAlmostEqual(pm["tcu_lcu_ratio"], 7 / 5, places=12)

    def test_rows_follow_the_papers_table_order(self):
        rows = summary.summarise({"rb": [run(1, -1, -1)], "sons-rw": [run(1, -1, -1)], "pm": [run(1, -1, -1)]})
        self.assertEqual([r["approach"] for r in rows], ["sons-rw", "pm", "rb"])

    def test_sons_arw_beyond_the_paper_follows_sons_rw_and_is_named(self):
        rows = summary.summarise({a: [run(1, -1, -1)] for a in ("rb", "pm", "sons-arw", "sons-rw", "sons-bs")})
        self.assertEqual([r["approach"] for r in rows], ["sons-bs", "sons-rw", "sons-arw", "pm", "rb"])
        self.assertEqual(summary.PAPER_NAMES["sons-arw"], "SoNS-ARW")
        table = summary.markdown_table(rows)
        self.assertIn("| SoNS-ARW | 1 (1) |", table)

    def test_max_outside_is_the_largest_over_the_runs_and_blank_without_it(self):
        runs = [{**run(400, -2.0, -1.0), "max_outside_m": 0.25}, {**run(600, -3.0, -2.0), "max_outside_m": 1.5},
                {**run(0, -4.0, -3.0, completed=False), "max_outside_m": 0.5}]
        rows = summary.summarise({"sons-arw": runs, "rb": [run(400, -2.0, -1.0)]})
        by = {r["approach"]: r for r in rows}
        self.assertEqual(by["sons-arw"]["max_outside_m_max"], 1.5)  # over every run, completed or not
        self.assertTrue(math.isnan(by["rb"]["max_outside_m_max"]))
        lines = summary.markdown_table(rows).strip().splitlines()
        self.assertTrue(lines[0].endswith("| max outside (m) |"), lines[0])
        self.assertTrue(lines[2].startswith("| SoNS-ARW |") and lines[2].endswith("| 1.50 |"), lines[2])
        self.assertTrue(lines[3].endswith("|  |"), lines[3])
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "summary.csv"
            summary.write_csv(rows, path)
            with open(path) as f:
                reader = csv.DictReader(f)
                csv_rows = {r["approach"]: r for r in reader}
                header = reader.fieldnames
        self.assertEqual(header[-1], "max_outside_m_max")
        self.assertEqual(header[:-1], ["approach", "runs", "completed", "cct_s_mean", "cct_s_sd", "cct_steps_mean",
                                       "cct_steps_sd", "cct_paper_steps_mean", "cct_paper_steps_sd", "cct_ratio_rb",
                                       "tcu_mean", "tcu_sd", "lcu_mean", "lcu_sd", "tcu_lcu_ratio"])
        self.assertEqual(csv_rows["sons-arw"]["max_outside_m_max"], "1.500000")
        self.assertEqual(csv_rows["rb"]["max_outside_m_max"], "")

    def test_without_rb_the_ratio_is_empty(self):
        rows = summary.summarise({"pm": [run(1, -1, -1)]})
        self.assertTrue(math.isnan(rows[0]["cct_ratio_rb"]))

    def test_csv_has_the_named_columns_and_blank_cells_for_undefined(self):
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "summary.csv"
            summary.write_csv(summary.summarise({"rb": [run(400, -2.0, -1.0)]}), path)
            with open(path) as f:
                rows = list(csv.DictReader(f))
        for column in ["approach", "cct_s_mean", "cct_s_sd", "cct_ratio_rb", "tcu_mean", "tcu_sd", "lcu_mean", "lcu_sd"]:
            self.assertIn(column, rows[0])
        self.assertEqual(rows[0]["cct_s_mean"], "400.000000")
        self.assertEqual(rows[0]["cct_s_sd"], "")

    def test_markdown_table_has_one_line_per_approach(self):
        table = summary.markdown_table(list(self.rows.values()))
        lines = table.strip().splitlines()
        self.assertEqual(len(lines), 2 + 2)
        self.assertTrue(any(line.startswith("| PM | 3 (2) | 900.0 |") for line in lines), table)


if __name__ == "__main__":
    unittest.main()
