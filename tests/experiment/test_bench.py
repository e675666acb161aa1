"""The benchmark's parts: the scaled scenario, the pipe-floor tool, the report, and bench.sh's
refusal of bad input (the measurements themselves are benchmarks, not tests)."""
import json
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from experiment_util import BUILD, PYTHON, ROOT

sys.path.insert(0, str(ROOT / "deploy" / "lib"))
import scaled_scenario  # noqa: E402

BENCH = ROOT / "deploy" / "bench.sh"
REPORT = ROOT / "deploy" / "lib" / "bench_report.py"


def numbers(text, key):
    return [float(x) for x in re.findall(key + r": ([-0-9.]+)", text)]


class ScaledScenario(unittest.TestCase):
    def test_25_uavs_get_the_papers_40_m_arena(self):
        self.assertEqual(numbers(scaled_scenario.scenario(25, None, None), "size_m"), [40.0])

    def test_the_strip_holds_4_square_metres_per_uav_inside_the_arena(self):
        for n in (25, 100, 1000, 4000):
            text = scaled_scenario.scenario(n, 10, 0)
            side = numbers(text, "size_m")[0]
            (width,), (depth,), (inset,) = (numbers(text, k) for k in ("width_m", "depth_m", "inset_m"))
            self.assertAlmostEqual(width * depth, 4.0 * n, delta=0.01 * n)
            self.assertTrue(width < side and inset + depth < side, text)

    def test_the_sons_formation_has_one_node_per_uav(self):
        for n in (10, 25, 50):
            text = scaled_scenario.scenario(n, 10, 0)
            self.assertEqual(5 * (1 + numbers(text, "sampling_per_supervisor")[0]), n, text)
        self.assertNotIn("sons", scaled_scenario.scenario(100, 10, 0))  # a 94 m line in an 80 m arena
        self.assertNotIn("sons", scaled_scenario.scenario(1000, 10, 0))  # beyond the formation's limits

    def test_the_world_places_its_formed_sons_start(self):
        for n in (10, 25, 50):
            with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
                f.write(scaled_scenario.scenario(n, 10, 0))
                f.flush()
                for approach in ("sons-bs", "sons-arw"):
                    out = subprocess.run([str(BUILD / "worldsim" / "worldsim"), "--config", f.name, "--approach", approach,
                                          "--print", "agents"], capture_output=True, text=True, timeout=60)
                    self.assertEqual(out.returncode, 0, out.stderr)

    def test_the_world_accepts_it_at_every_size(self):
        for n in (25, 1000):
            with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
                f.write(scaled_scenario.scenario(n, 10, 0))
                f.flush()
                out = subprocess.run([str(BUILD / "worldsim" / "worldsim"), "--config", f.name, "--print", "agents"],
                                     capture_output=True, text=True, timeout=60)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertEqual(out.stdout.strip(), str(n))


    def test_a_transport_goes_into_the_lockstep_section_with_the_linger(self):
        text = scaled_scenario.scenario(25, 10, 0, "local")
        self.assertIn("lockstep:\n  linger_s: 0\n  transport: local\n", text)
        self.assertNotIn("transport", scaled_scenario.scenario(25, 10, 0))


class PipeFloor(unittest.TestCase):
    def test_it_times_a_lockstep_of_plain_pipes(self):
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--agents", "3", "--steps", "200", "--json"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(out.returncode, 0, out.stderr)
        r = json.loads(out.stdout)
        self.assertEqual((r["agents"], r["steps"]), (3, 200))
        self.assertGreater(r["steps_per_s"], 0)

    def test_it_refuses_no_processes(self):
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--agents", "0"], capture_output=True, text=True)
        self.assertNotEqual(out.returncode, 0)

    def test_it_times_a_lockstep_of_loopback_datagrams_of_given_sizes(self):
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--transport", "udp", "--agents", "3", "--steps", "200",
                              "--down-bytes", "8056", "--up-bytes", "448", "--json"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(out.returncode, 0, out.stderr)
        r = json.loads(out.stdout)
        self.assertEqual((r["transport"], r["agents"], r["steps"], r["down_bytes"], r["up_bytes"]), ("udp", 3, 200, 8056, 448))
        self.assertGreater(r["steps_per_s"], 0)

    def test_pipes_carry_steps_larger_than_a_pipe_writes_at_once(self):
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--agents", "2", "--steps", "50",
                              "--down-bytes", "65000", "--up-bytes", "65000", "--json"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertEqual(json.loads(out.stdout)["transport"], "pipes")

    def test_a_receive_buffer_too_small_for_a_step_is_refused_in_one_line_before_it_runs(self):
        # 10000 answers of 65000 bytes need about 660 MB of socket buffer; the kernel grants twice
        # net.core.rmem_max at most, and no one raises that so far.
        rmem_max = int(Path("/proc/sys/net/core/rmem_max").read_text())
        if 2 * rmem_max >= 10000 * (65536 + 512):
            self.skipTest(f"net.core.rmem_max is {rmem_max}")
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--transport", "udp", "--agents", "10000",
                              "--up-bytes", "65000", "--steps", "1"], capture_output=True, text=True, timeout=60)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertEqual(len(out.stderr.strip().splitlines()), 1, out.stderr)
        self.assertIn("raise net.core.rmem_max", out.stderr)

    def test_an_unknown_transport_is_refused_in_one_line(self):
        out = subprocess.run([str(BUILD / "worldsim" / "pipe_floor"), "--transport", "tcp"], capture_output=True, text=True)
        self.assertEqual(out.returncode, 2)
        self.assertEqual(len(out.stderr.strip().splitlines()), 1, out.stderr)


class StepBytes(unittest.TestCase):
    def test_the_world_prints_the_serialised_sizes_of_a_step_and_its_answer(self):
        out = subprocess.run([str(BUILD / "worldsim" / "worldsim"), "--print", "step-bytes"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(out.returncode, 0, out.stderr)
        sensor, command = (int(v) for v in out.stdout.split())
        # A step carries the neighbours, radio and camera of a UAV; its answer a setpoint and a broadcast.
        self.assertGreater(sensor, command)
        self.assertGreater(command, 0)


def report(rows):
    """Runs bench_report.py on these measurements: its summary, its stdout, the PNG's size."""
    with tempfile.TemporaryDirectory() as d:
        jsonl, out, png = Path(d) / "f.jsonl", Path(d) / "b.json", Path(d) / "b.png"
        jsonl.write_text("".join(json.dumps(r) + "\n" for r in rows))
        r = subprocess.run([PYTHON, str(REPORT), str(jsonl), "--json", str(out), "--png", str(png)],
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise AssertionError(r.stderr)
        return json.loads(out.read_text()), r.stdout, png.stat().st_size


class Report(unittest.TestCase):
    def test_it_summarises_runs_into_json_and_a_png(self):
        rows = [
            {"kind": "pipe_floor", "agents": 25, "run": 1, "result": {"steps_per_s": 3000.0}},
            {"kind": "pipe_floor", "agents": 25, "run": 2, "result": {"steps_per_s": 2000.0}},
            {"kind": "udp_floor", "agents": 25, "run": 1, "result": {"steps_per_s": 1500.0}},
            {"kind": "dds", "agents": 25, "run": 1, "exit": 0, "steps_per_s": 600, "joined": 25,
             "world_start": "10:00:00.000", "lockstep_start": "10:00:02.500", "world_rss_kb": 20480, "agent_rss_kb": 10240,
             "agent_pss_kb": 4096, "swarm_pss_kb": 25 * 4096 + 12288},
            {"kind": "dds", "agents": 25, "run": 2, "exit": 1, "steps_per_s": 0, "joined": 0,
             "world_start": "10:01:00.000", "lockstep_start": "", "world_rss_kb": 0, "agent_rss_kb": 0},
            {"kind": "inprocess", "agents": 25, "approach": "rb", "recording": False, "steps_per_s": 50000.0, "rss_kb": 6000},
            {"kind": "inprocess", "agents": 25, "approach": "rb", "recording": False, "steps_per_s": 30000.0, "rss_kb": 7000},
            {"kind": "inprocess", "agents": 25, "approach": "rb", "recording": False, "steps_per_s": 70000.0, "rss_kb": 6500},
            {"kind": "inprocess", "agents": 25, "approach": "rb", "recording": True, "steps_per_s": 20000.0, "rss_kb": 9000},
        ]
        s, stdout, png_size = report(rows)
        self.assertGreater(png_size, 1000)
        dds = s["dds"][0]
        self.assertEqual((dds["runs"], dds["runs_all_joined"]), (2, 1))  # the failed run is not in the median
        self.assertEqual(dds["dds_steps_per_s"], 600)
        self.assertEqual(dds["pipe_floor_steps_per_s"], 2500)
        self.assertAlmostEqual(dds["ratio_to_floor"], 0.24)
        self.assertEqual(dds["udp_floor_steps_per_s"], 1500)
        self.assertAlmostEqual(dds["ratio_to_udp_floor"], 0.4)
        self.assertAlmostEqual(dds["join_s"], 2.5)
        self.assertEqual((dds["agent_rss_mb"], dds["agent_pss_mb"], dds["swarm_pss_mb"]), (10.0, 4.0, 112.0))
        plain, recording = s["inprocess"]  # one entry per size, approach and recording: the runs' median
        self.assertEqual((plain["runs"], plain["steps_per_s"], plain["rss_mb"]), (3, 50000.0, 7000 / 1024))
        self.assertEqual((recording["runs"], recording["recording"], recording["steps_per_s"]), (1, True, 20000.0))
        self.assertIn("25", stdout)

    def test_each_transport_gets_its_own_line_against_the_same_floor(self):
        run = {"exit": 0, "joined": 2, "world_start": "10:00:00.000", "lockstep_start": "10:00:01.000",
               "world_rss_kb": 1024, "agent_rss_kb": 1024}
        rows = [
            {"kind": "pipe_floor", "agents": 2, "run": 1, "result": {"steps_per_s": 1000.0}},
            {"kind": "dds", "agents": 2, "run": 1, "steps_per_s": 100, **run},  # from before transports
            {"kind": "dds", "transport": "local", "agents": 2, "run": 1, "steps_per_s": 600, "over_local_link": 2, **run},
        ]
        s, stdout, _ = report(rows)
        by = {d["transport"]: d for d in s["dds"]}
        self.assertEqual(sorted(by), ["dds", "local"])
        self.assertAlmostEqual(by["dds"]["ratio_to_floor"], 0.1)
        self.assertAlmostEqual(by["local"]["ratio_to_floor"], 0.6)
        self.assertEqual(by["dds"]["udp_floor_steps_per_s"], 0)  # rows from before the UDP floor
        self.assertIsNone(by["dds"]["ratio_to_udp_floor"])
        self.assertIsNone(by["local"]["ratio_to_udp_floor"])  # its steps never cross UDP
        self.assertEqual(by["local"]["over_local_link"], [2])
        self.assertEqual(by["local"]["swarm_pss_mb"], 0)  # rows without PSS, from before it was sampled
        self.assertEqual(len([line for line in stdout.splitlines() if line.split()[:1] == ["2"]]), 2, stdout)


class BadInput(unittest.TestCase):
    def check_refused(self, *args):
        r = subprocess.run(["bash", str(BENCH), "--no-setup", *args], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("bench.sh:", r.stderr)

    def test_bad_sizes_options_and_counts_are_refused_in_one_line(self):
        self.check_refused("--agents", "25,x")
        self.check_refused("--inprocess", "-3")
        self.check_refused("--repeat", "0")
        self.check_refused("--steps", "many")
        self.check_refused("--frobnicate")
        self.check_refused("--transports", "dds,shm")

    def test_a_missing_value_a_zero_size_nothing_to_do_or_a_folder_as_output_are_refused(self):
        self.check_refused("--repeat")
        self.check_refused("--inprocess", "0")
        self.check_refused("--agents", "", "--inprocess", "")
        with tempfile.TemporaryDirectory() as d:
            self.check_refused("--json", d)


if __name__ == "__main__":
    unittest.main()
