"""deploy/launch refuses a bad swarm manifest with one line and exit 2, before starting anything."""
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GOOD = """
hosts: {a: {}, b: {prefix: [env]}}
world: a
monitor: a
agents: {a: "0-2", b: "3"}
"""


def launch(text, *args):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "swarm.yaml"
        path.write_text(text)
        return subprocess.run(["/usr/bin/python3", str(ROOT / "deploy" / "launcher" / "launch.py"), str(path), *args],
                              capture_output=True, text=True, timeout=60)


class ManifestErrors(unittest.TestCase):
    def refused(self, text, expected):
        r = launch(text, "--dry-run")
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(expected, r.stderr)

    def test_a_good_manifest_plans_every_process(self):
        r = launch(GOOD, "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        self.assertEqual(len(lines), 1 + 4 + 1)  # world, 4 agents, monitor
        self.assertIn("agent 3 @ b: env", r.stdout)
        self.assertIn("--agents 4", r.stdout)

    def test_errors(self):
        self.refused(GOOD.replace('b: "3"', 'b: "2-3"'), "agent 2 is placed on both a and b")
        self.refused(GOOD.replace('b: "3"', 'b: "5"'), "ids must be 0..N-1 without gaps")
        self.refused(GOOD.replace('b: "3"', 'c: "3"'), "unknown host 'c'")
        self.refused(GOOD.replace("world: a", "world: z"), "world: expected one of the hosts")
        self.refused(GOOD + "colour: red\n", "unknown key 'colour'")
        self.refused(GOOD.replace('"0-2"', '"2-0"'), "runs backwards")
        self.refused(GOOD + "discovery_server: nowhere:11811\n", "discovery_server: expected HOST:PORT")
        self.refused(GOOD.replace("b: {prefix: [env]}", "b: {prefix: [env], ssh: x@y}"), "give ssh or prefix, not both")


if __name__ == "__main__":
    unittest.main()
