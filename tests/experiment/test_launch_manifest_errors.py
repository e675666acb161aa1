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
# Hardware in the loop: agent 3 flies a real vehicle. {dir} is the manifest's folder.
HIL_SCENARIO = """
agents: 4
hil:
  vehicles: [{id: 3, x: 0, y: -7, heading_deg: 90}]
"""
HIL = GOOD + """scenario: {dir}/hil.yaml
vehicles:
  3: {mavlink: "serial:///dev/ttyACM0:921600", autopilot: px4}
"""


def launch(text, *args, scenario=HIL_SCENARIO):
    """deploy/launch on the manifest `text`, with `scenario` as {dir}/hil.yaml beside it."""
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "swarm.yaml"
        path.write_text(text.replace("{dir}", d))
        (Path(d) / "hil.yaml").write_text(scenario)
        return subprocess.run(["/usr/bin/python3", str(ROOT / "deploy" / "launcher" / "launch.py"), str(path), *args],
                              capture_output=True, text=True, timeout=60)


class ManifestErrors(unittest.TestCase):
    def refused(self, text, expected, scenario=HIL_SCENARIO):
        r = launch(text, "--dry-run", scenario=scenario)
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

    def test_wrong_types_and_sizes(self):
        self.refused(GOOD.replace("b: {prefix: [env]}", "b: 5"), "hosts.b: expected a mapping (ssh, prefix, address)")
        self.refused(GOOD.replace("b: {prefix: [env]}", "b: {prefix: 5}"), "hosts.b: prefix: expected a command")
        self.refused(GOOD.replace("b: {prefix: [env]}", "b: {ssh: 5}"), "hosts.b: ssh: expected a string")
        self.refused(GOOD.replace("world: a", "world: [a]"), "world: expected one of the hosts")
        self.refused(GOOD + "scenario: 5\n", "scenario: expected a file name")
        self.refused(GOOD.replace('"0-2"', '"0-99999999"'), "agent ids run from 0 to 999, got 99999999")
        self.refused(GOOD + "approach: zigzag\n", "unknown approach 'zigzag'")
        self.refused(GOOD + "domain: 999\n", "domain: expected 0..232, got '999'")
        self.refused(GOOD + "domain: abc\n", "domain: expected 0..232, got 'abc'")
        self.refused(GOOD + "seed: -1\n", "seed: expected a whole number from 0 to 2^64 - 1, got '-1'")

    def test_a_prefix_given_as_one_string_is_split_as_a_shell_would(self):
        r = launch(GOOD.replace("b: {prefix: [env]}", 'b: {prefix: "env A=1"}'), "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("agent 3 @ b: env A=1 env", r.stdout)
        r = launch(GOOD.replace("b: {prefix: [env]}", "b: {prefix: [nice, -n, 10]}"), "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("agent 3 @ b: nice -n 10 env", r.stdout)
        self.refused(GOOD.replace("b: {prefix: [env]}", "b: {prefix: \"ip netns exec 'ns1\"}"), "hosts.b: prefix: No closing quotation")

    def test_a_good_hil_manifest_plans_every_process(self):
        r = launch(HIL, "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(r.stdout.splitlines()), 1 + 4 + 1)

    def test_vehicle_errors(self):
        link = '{mavlink: "serial:///dev/ttyACM0:921600", autopilot: px4}'
        self.refused(HIL.replace(f"3: {link}", f"7: {link}"), "vehicles: agent 7 is not one of the placed agents (0-3)")
        self.refused(HIL.replace(f"3: {link}", f"x: {link}"), "vehicles: 'x' is not an agent id")
        self.refused(HIL.replace(f"3: {link}", f"3: {link}\n  '3': {link}"), "vehicles: agent 3 is listed twice")
        self.refused(HIL.replace(link, "serial:///dev/ttyACM0"), "vehicles.3: expected {mavlink: URL")
        self.refused(HIL.replace(link, "{autopilot: px4}"), "vehicles.3: mavlink: required")
        self.refused(HIL.replace("serial:///dev/ttyACM0:921600", "/dev/ttyACM0"),
                     "vehicles.3: mavlink: '/dev/ttyACM0' does not start with udp://, udpout://, tcp:// or serial://")
        self.refused(HIL.replace("serial:///dev/ttyACM0:921600", "http://x:1"), "does not start with udp://")
        self.refused(HIL.replace("autopilot: px4", "autopilot: inav"), "vehicles.3: autopilot: expected px4 or ardupilot, got 'inav'")
        self.refused(HIL.replace("autopilot: px4", "baud: 57600"), "vehicles.3: unknown key 'baud' (known: autopilot, mavlink, step_log)")
        self.refused(HIL.replace("autopilot: px4", "step_log: maybe"), "vehicles.3: step_log: expected true or false")
        self.refused(HIL + "land_wait_s: 0\n", "land_wait_s: expected a positive number of seconds")
        self.refused(HIL + "land_wait_s: soon\n", "land_wait_s: expected a positive number of seconds")
        self.refused(HIL + "vehicles: [3]\n", "vehicles: expected AGENT_ID:")

    def test_vehicles_must_be_the_scenarios_hil_vehicles(self):
        link = '{mavlink: "udp://:14540"}'
        # A vehicle the scenario does not name, with and without a hil section.
        self.refused(HIL + f"  2: {link}\n", "vehicles: agent 2 is not in the scenario's hil.vehicles (3)")
        self.refused(HIL, "vehicles: agent 3 is not in the scenario's hil.vehicles (none)", scenario="agents: 4\n")
        # A real vehicle of the scenario without a link, with and without a vehicles: key.
        two = HIL_SCENARIO.replace("[{id: 3, x: 0, y: -7, heading_deg: 90}]", "[{id: 3}, {id: 1}]")
        self.refused(HIL, "vehicles: the scenario's hil.vehicles names agent 1, which has no entry here", scenario=two)
        self.refused(GOOD + "scenario: {dir}/hil.yaml\n", "the scenario's hil.vehicles names agent 3, which has no entry here")
        self.refused(GOOD + "scenario: {dir}/hil.yaml\n", "hil.vehicles: expected a list", scenario="hil: {vehicles: 3}\n")
        self.refused(GOOD + "scenario: {dir}/hil.yaml\n", "is not valid YAML", scenario="hil: [\n")


if __name__ == "__main__":
    unittest.main()
