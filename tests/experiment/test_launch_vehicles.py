"""deploy/launch with real vehicles (hardware in the loop): a vehicle agent's command line, the lab
example manifest, and stopping: a vehicle agent gets land_wait_s to land before it is killed, the
others 3 s; a vehicle behind ssh gets its SIGINT from its remote terminal, not a hang-up."""
import contextlib
import importlib.util
import io
import shlex
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "deploy" / "launcher" / "launch.py"
PYTHON = "/usr/bin/python3"

spec = importlib.util.spec_from_file_location("launch", SCRIPT)
launch = importlib.util.module_from_spec(spec)
spec.loader.exec_module(launch)

SCENARIO = """
agents: 5
hil:
  vehicles: [{id: 1, x: -2, y: -7, heading_deg: 90}, {id: 3}, {id: 4}]
"""
MANIFEST = """
scenario: {dir}/hil.yaml
root: /opt/swarmsweep
hosts: {ground: {}, cc1: {ssh: pi@192.168.1.21}, ns: {prefix: [env]}}
world: ground
monitor: ground
agents: {ground: "0-1", cc1: "2-3", ns: "4"}
vehicles:
  1: {mavlink: "udp://:14540", autopilot: px4}
  3: {mavlink: "serial:///dev/ttyUSB0:57600", autopilot: ardupilot}
  4: {mavlink: "tcp://127.0.0.1:5760", step_log: false}
"""
# A fake agent: writes its ready file, then on SIGINT (or at once with `ignore`) carries on for
# `after` s and exits 0; `after` None: runs until killed.
FAKE = """
import signal, sys, time
from pathlib import Path
after = {after!r}
signal.signal(signal.SIGINT, {handler})
Path({ready!r}).write_text("ready")
if after is None:
    while True:
        time.sleep(1)
time.sleep(after if {ignore!r} else 3600)
sys.exit(0)
"""


def on_sigint_after(after):  # the handler's source: finish `after` s after SIGINT (130: a vehicle landed)
    return f"lambda *a: (time.sleep({after}), sys.exit(130))"


class Dir:
    def __init__(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = Path(self.tmp.name)

    def manifest(self, text=MANIFEST, scenario=SCENARIO):
        (self.path / "hil.yaml").write_text(scenario)
        m = self.path / "swarm.yaml"
        m.write_text(text.replace("{dir}", str(self.path)))
        return m


def dry_run(manifest, *args):
    r = subprocess.run([PYTHON, str(SCRIPT), str(manifest), "--dry-run", *args], capture_output=True, text=True, timeout=60)
    return r, {line.split(" @ ")[0].strip(): line.split(": ", 1)[1] for line in r.stdout.splitlines()}


class VehicleArgv(unittest.TestCase):
    def setUp(self):
        self.dir = Dir()
        self.addCleanup(self.dir.tmp.cleanup)

    def test_a_vehicle_agent_flies_on_its_link(self):
        out = self.dir.path / "run7"
        r, plan = dry_run(self.dir.manifest(), "--out", str(out))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(plan), 1 + 5 + 1, r.stdout)
        local = shlex.split(plan["agent 1"])
        self.assertEqual(local[local.index("--backend") + 1], "mavlink")
        self.assertEqual(local[local.index("--mavlink") + 1], "udp://:14540")
        self.assertEqual(local[local.index("--autopilot") + 1], "px4")
        self.assertEqual(local[local.index("--step-log") + 1], str(out / "steps_1.jsonl"))
        self.assertEqual(local[local.index("--config") + 1], str(self.dir.path / "hil.yaml"))
        # Over ssh: the step log goes where the monitor's out would on that host.
        remote = shlex.split(shlex.split(plan["agent 3"])[-1])
        self.assertEqual(remote[0], "exec")
        self.assertEqual(remote[remote.index("--mavlink") + 1], "serial:///dev/ttyUSB0:57600")
        self.assertEqual(remote[remote.index("--autopilot") + 1], "ardupilot")
        self.assertEqual(remote[remote.index("--step-log") + 1], "/opt/swarmsweep/runs/run7/steps_3.jsonl")
        # step_log: false, and no autopilot: the scenario's vehicle.autopilot.
        prefixed = shlex.split(plan["agent 4"])
        self.assertEqual(prefixed[prefixed.index("--mavlink") + 1], "tcp://127.0.0.1:5760")
        self.assertNotIn("--step-log", prefixed)
        self.assertNotIn("--autopilot", prefixed)
        # Simulated agents, on any host, keep the simulator's backend.
        for sim in ("agent 0", "agent 2"):
            self.assertNotIn("--backend", plan[sim])
            self.assertNotIn("--step-log", plan[sim])

    def test_the_lab_example_loads_with_its_scenario(self):
        example = (ROOT / "deploy" / "lab_hil.example.yaml").read_text()
        self.assertIn("scenario: deploy/configs/lab_hil.yaml", example)
        # The scenario the example's comment tells the user to make: hil.yaml with vehicles in its hil section.
        scenario = (ROOT / "deploy" / "configs" / "hil.yaml").read_text().replace("\nhil:\n", (
            "\nhil:\n  vehicles:\n    - {id: 0, x: -2.0, y: -7.0, heading_deg: 90}\n"
            "    - {id: 1, x: 2.0, y: -7.0, heading_deg: 90}\n"), 1)
        self.assertIn("id: 1, x: 2.0", scenario)
        manifest = self.dir.manifest(example.replace("scenario: deploy/configs/lab_hil.yaml", "scenario: {dir}/hil.yaml"),
                                     scenario)
        r, plan = dry_run(manifest, "--out", str(self.dir.path / "lab"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(plan), 1 + 1 + 10 + 1, r.stdout)  # discovery server, world, 10 agents, monitor
        self.assertIn("--agents 10", plan["world"])
        px4 = shlex.split(shlex.split(plan["agent 0"])[-1])
        self.assertEqual(px4[px4.index("--mavlink") + 1:px4.index("--mavlink") + 4],
                         ["serial:///dev/ttyACM0:921600", "--autopilot", "px4"])
        self.assertIn("/opt/swarmsweep/runs/lab/steps_0.jsonl", px4)
        ardupilot = shlex.split(shlex.split(plan["agent 1"])[-1])
        self.assertEqual(ardupilot[ardupilot.index("--mavlink") + 1:ardupilot.index("--mavlink") + 4],
                         ["serial:///dev/ttyUSB0:57600", "--autopilot", "ardupilot"])
        for i in range(2, 10):
            self.assertTrue(plan[f"agent {i}"].startswith("env "), plan[f"agent {i}"])
            self.assertNotIn("--backend", plan[f"agent {i}"])
        # As shipped, it names the scenario that the user makes first, and says so.
        r = subprocess.run([PYTHON, str(SCRIPT), str(ROOT / "deploy" / "lab_hil.example.yaml"), "--dry-run"],
                           capture_output=True, text=True, timeout=60)
        if not (ROOT / "deploy" / "configs" / "lab_hil.yaml").exists():
            self.assertEqual(r.returncode, 2)
            self.assertIn("scenario: cannot read", r.stderr)


class StopAll(unittest.TestCase):
    """stop_all() on fake agents of a launcher whose agents 1, 3 and 4 fly real vehicles."""

    def setUp(self):
        self.dir = Dir()
        self.addCleanup(self.dir.tmp.cleanup)

    def launcher(self, extra=""):
        m = launch.load_manifest(self.dir.manifest(MANIFEST + extra))
        out = self.dir.path / "run"
        (out / "logs").mkdir(parents=True)
        return launch.Launcher(m, out, ROOT / "build")

    def start(self, launcher, label, host, after, ignore=True, handler=None):
        ready = self.dir.path / f"{label.replace(' ', '_')}.ready"
        code = FAKE.format(after=after, ready=str(ready), ignore=ignore,
                           handler=handler or ("signal.SIG_IGN" if ignore else "signal.SIG_DFL"))
        child = launcher.start(label, host, [PYTHON, "-c", code])
        self.addCleanup(lambda: child.poll() is None and child.kill())
        return child, ready

    @staticmethod
    def wait_ready(*readies):
        deadline = time.monotonic() + 10
        while not all(r.exists() for r in readies):
            if time.monotonic() > deadline:
                raise AssertionError("the fake agents did not start")
            time.sleep(0.02)

    @staticmethod
    def watch(children):
        """Records when each child ends, from a thread (stop_all reaps them)."""
        ended = {}

        def poll():
            while len(ended) < len(children):
                for label, c in children.items():
                    if label not in ended and c.poll() is not None:
                        ended[label] = time.monotonic()
                time.sleep(0.01)

        t = threading.Thread(target=poll, daemon=True)
        t.start()
        return ended, t

    def test_vehicles_get_land_wait_s_and_the_others_3_s(self):
        launcher = self.launcher("land_wait_s: 5.5\n")
        landing, r1 = self.start(launcher, "agent 1", "ground", after=4)  # ignores SIGINT 4 s, then exits
        stuck, r4 = self.start(launcher, "agent 4", "ns", after=None)  # never ends
        world, r0 = self.start(launcher, "world", "ground", after=None)  # a simulated process, stuck
        quick, r2 = self.start(launcher, "agent 0", "ground", after=0, ignore=False)  # ends on SIGINT at once
        self.wait_ready(r1, r4, r0, r2)
        ended, thread = self.watch({"agent 1": landing, "agent 4": stuck, "world": world, "agent 0": quick})
        err = io.StringIO()
        start = time.monotonic()
        with contextlib.redirect_stderr(err):
            launcher.stop_all()
        total = time.monotonic() - start
        thread.join(5)
        self.assertEqual(landing.returncode, 0, "a landing vehicle agent was killed")
        self.assertEqual(stuck.returncode, -signal.SIGKILL)
        self.assertEqual(world.returncode, -signal.SIGKILL)
        self.assertEqual(quick.returncode, -signal.SIGINT)
        self.assertLess(ended["agent 0"] - start, 1.0)
        self.assertTrue(2.9 <= ended["world"] - start < 3.6, ended["world"] - start)
        self.assertTrue(3.3 <= ended["agent 1"] - start < 4.8, ended["agent 1"] - start)
        self.assertTrue(5.4 <= ended["agent 4"] - start < 6.2, ended["agent 4"] - start)
        self.assertLess(total, 7)
        lines = err.getvalue().splitlines()
        waiting = [line for line in lines if "waiting for" in line]
        self.assertEqual(len(waiting), 1, err.getvalue())
        self.assertIn("launch: waiting for 2 real vehicles to land", waiting[0])
        self.assertTrue(any("killing agent 4" in line for line in lines), err.getvalue())

    def test_no_wait_when_the_vehicles_are_down(self):
        launcher = self.launcher()
        world, r0 = self.start(launcher, "world", "ground", after=None, ignore=False)
        vehicle, r1 = self.start(launcher, "agent 1", "ground", after=None, ignore=False, handler=on_sigint_after(0.5))
        self.wait_ready(r0, r1)
        err = io.StringIO()
        start = time.monotonic()
        with contextlib.redirect_stderr(err):
            launcher.stop_all()
        self.assertLess(time.monotonic() - start, 1.5)  # lands within 3 s: no wait for the others' 3 s either
        self.assertEqual(vehicle.returncode, 130)
        self.assertEqual(world.returncode, -signal.SIGINT)
        self.assertNotIn("waiting for", err.getvalue())

    @unittest.skipUnless(shutil.which("script"), "needs script(1) for a pseudo-terminal")
    def test_a_vehicle_behind_ssh_gets_sigint_from_its_terminal(self):
        # ssh -tt gives the remote process a terminal; script(1) does the same here. A signal to the
        # local ssh would hang the remote terminal up; stop_all types Ctrl-C into it instead.
        launcher = self.launcher()
        launcher.command = lambda host, argv: ["script", "-qfec", shlex.join(argv), "/dev/null"]
        vehicle, ready = self.start(launcher, "agent 3", "cc1", after=None, ignore=False, handler=on_sigint_after(1))
        self.assertIsNotNone(vehicle.stdin)
        self.wait_ready(ready)
        start = time.monotonic()
        with contextlib.redirect_stderr(io.StringIO()):
            launcher.stop_all()
        self.assertEqual(vehicle.returncode, 130, "the remote agent did not get SIGINT")
        self.assertTrue(0.9 <= time.monotonic() - start < 3, time.monotonic() - start)


# Fake executables for a whole deploy/launch run (--build-dir): each writes its argv beside the run
# folder and waits for SIGINT; the agent of a real vehicle then takes LAND_S to land.
LAND_S = 3.5
FAKE_EXE = """#!/usr/bin/python3
import json, signal, sys, time
from pathlib import Path
name = Path(sys.argv[0]).name
real = "--backend" in sys.argv
tag = name + ("_" + sys.argv[sys.argv.index("--id") + 1] if "--id" in sys.argv else "")
here = Path({here!r})
(here / (tag + ".argv")).write_text(json.dumps(sys.argv[1:]))
def stop(*_):
    if real:
        time.sleep({land})
        (here / (tag + ".landed")).write_text("")
    sys.exit(130 if real else 0)
signal.signal(signal.SIGINT, stop)
while True:
    time.sleep(1)
"""


class WholeLaunch(unittest.TestCase):
    def test_ctrl_c_lets_the_vehicles_land(self):
        d = Dir()
        self.addCleanup(d.tmp.cleanup)
        build = d.path / "build"
        for sub, name in (("worldsim", "worldsim"), ("agent", "agent"), ("monitor", "monitor")):
            (build / sub).mkdir(parents=True)
            exe = build / sub / name
            exe.write_text(FAKE_EXE.format(here=str(d.path), land=LAND_S))
            exe.chmod(0o755)
        manifest = d.manifest(MANIFEST.replace("cc1: {ssh: pi@192.168.1.21}", "cc1: {}").replace(
            '  3: {mavlink: "serial:///dev/ttyUSB0:57600", autopilot: ardupilot}\n', "").replace(
            '  4: {mavlink: "tcp://127.0.0.1:5760", step_log: false}\n', ""), scenario=SCENARIO.replace(", {id: 3}, {id: 4}", ""))
        out = d.path / "run"
        child = subprocess.Popen([PYTHON, str(SCRIPT), str(manifest), "--build-dir", str(build), "--out", str(out)],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.addCleanup(lambda: child.poll() is None and child.kill())
        deadline = time.monotonic() + 20
        while not (d.path / "monitor.argv").exists():
            self.assertIsNone(child.poll(), child.stderr.read() if child.poll() is not None else "")
            self.assertLess(time.monotonic(), deadline, "the launcher never started the monitor")
            time.sleep(0.05)
        time.sleep(0.2)
        start = time.monotonic()
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=30)
        took = time.monotonic() - start
        self.assertEqual(child.returncode, 130, stderr)
        self.assertTrue((d.path / "agent_1.landed").exists(), f"the vehicle agent was killed before it landed: {stderr}")
        self.assertGreaterEqual(took, LAND_S - 0.1)
        self.assertLess(took, LAND_S + 2)
        self.assertIn("launch: waiting for 1 real vehicle to land", stderr)
        self.assertIn("5 agents (1 on real vehicles)", stdout)
        argv = __import__("json").loads((d.path / "agent_1.argv").read_text())
        self.assertEqual(argv[argv.index("--step-log") + 1], str(out / "steps_1.jsonl"))
        self.assertNotIn("--backend", (d.path / "agent_0.argv").read_text())


if __name__ == "__main__":
    unittest.main()
