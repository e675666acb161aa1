"""The figures' CSV reading (deploy/experiment/figures.py) against Python's csv module."""
import csv
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "deploy" / "experiment"))
import figures  # noqa: E402


class ReadColumns(unittest.TestCase):
    def write(self, text):
        f = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False)
        f.write(text)
        f.close()
        self.addCleanup(Path(f.name).unlink)
        return f.name

    def test_named_columns_in_any_order_as_csv_reads_them(self):
        rows = [(0.1 * k, k, k / 7) for k in range(50)]
        path = self.write("t_s,step,covered_fraction\n" + "".join(f"{t!r},{s},{c!r}\n" for t, s, c in rows))
        t, c = figures.read_coverage(path)
        with open(path) as f:
            expected = [(float(r["t_s"]), float(r["covered_fraction"])) for r in csv.DictReader(f)]
        self.assertEqual(list(zip(t.tolist(), c.tolist())), expected)
        fraction, step, time = figures.read_columns(path, ("covered_fraction", "step", "t_s"))
        self.assertEqual(step.tolist(), [float(s) for _, s, _ in rows])
        self.assertEqual(time.tolist(), t.tolist())
        self.assertEqual(fraction.tolist(), c.tolist())

    def test_one_row_and_no_row(self):
        t, c = figures.read_coverage(self.write("t_s,step,covered_fraction\n0,0,0.5\n"))
        self.assertEqual((t.tolist(), c.tolist()), ([0.0], [0.5]))
        t, c = figures.read_coverage(self.write("t_s,step,covered_fraction\n"))
        self.assertEqual((len(t), len(c)), (0, 0))

    def test_a_missing_column_is_an_error(self):
        with self.assertRaises(ValueError):
            figures.read_visits(self.write("x,y\n1,2\n"))


if __name__ == "__main__":
    unittest.main()
