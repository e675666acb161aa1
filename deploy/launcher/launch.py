"""Starts one swarm run from a manifest: the world, the monitor and every agent, each on the host
the manifest names (this machine, over ssh, or behind any command prefix), and stops them all
cleanly when the run ends, on Ctrl-C, or when a process fails to start. Before it starts anything, it
removes the stale Fast DDS files in /dev/shm of every host (deploy/lib/shm_clean.sh, from the host's root).

Manifest (YAML; see deploy/swarm.example.yaml):
  scenario: deploy/configs/paper.yaml   # relative to the repository; the same file on every host
  approach: rb                          # optional overrides of the scenario
  seed: 1
  domain: 5
  discovery_server: HOST_NAME:11811     # optional: a discovery server on that host (name from hosts:)
  dds_profile: deploy/dds/udp_only.xml  # optional, relative to the repository
  shared_memory: false                  # true: Fast DDS's shared memory between processes of one host
                                        # (faster, but a peer killed holding a lock can stall the others)
  root: /opt/swarmsweep                 # the repository on remote hosts (default: this one's path)
  hosts:
    ground: {}                          # this machine
    cc1: {ssh: pi@192.168.1.21}         # over ssh (key-based, non-interactive)
    ns1: {prefix: [ip, netns, exec, ns1], address: 10.77.0.2}   # behind a command prefix
  world: ground
  monitor: ground
  agents: {cc1: "0-12", ns1: "13-24"}   # ids as "a-b,c,..." per host
  vehicles:                             # optional: agents that fly real autopilots (hardware in the loop);
    3: {mavlink: "serial:///dev/ttyACM0:921600", autopilot: px4, step_log: true}
                                        # exactly the ids of the scenario's hil.vehicles (see
                                        # deploy/lab_hil.example.yaml); step_log (default true) writes
                                        # <run folder>/steps_<id>.jsonl on the agent's host
  land_wait_s: 90                       # on stopping, how long the real vehicles get to land (default 90)

The scenario is relative to the repository (then found under `root` on remote hosts), or an absolute
path that must exist on every host.
"""
import argparse
import contextlib
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
KEYS = {"scenario", "approach", "seed", "domain", "discovery_server", "dds_profile", "shared_memory", "root", "hosts",
        "world", "monitor", "agents", "vehicles", "land_wait_s"}
VEHICLE_KEYS = {"mavlink", "autopilot", "step_log"}
APPROACHES = ["rb", "ldr-random", "ldr-repulsive", "pm", "sons-bs", "sons-rw", "sons-arw"]
MAX_AGENT_ID = 999  # the agent's own limit (agent --id)
LINK_SCHEMES = ("udp://", "udpout://", "tcp://", "serial://")
AUTOPILOTS = ("px4", "ardupilot")
OTHERS_WAIT_S = 3  # on stopping, how long every process but a real vehicle's agent gets before SIGKILL


class ManifestError(Exception):
    pass


def parse_ids(text, where):
    ids = []
    for part in str(text).split(","):
        part = part.strip()
        m = re.fullmatch(r"(\d+)(?:-(\d+))?", part)
        if not m:
            raise ManifestError(f"{where}: '{part}' is not an id or a range a-b")
        lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
        if hi < lo:
            raise ManifestError(f"{where}: range {part} runs backwards")
        if hi > MAX_AGENT_ID:
            raise ManifestError(f"{where}: agent ids run from 0 to {MAX_AGENT_ID}, got {hi}")
        ids.extend(range(lo, hi + 1))
    return ids


def load_manifest(path):
    if Path(path).exists() and not Path(path).is_file():  # a FIFO's read would block for ever
        raise ManifestError(f"{path}: not a regular file")
    try:
        m = yaml.safe_load(Path(path).read_text()) or {}
    except OSError as e:
        raise ManifestError(f"cannot read {path}: {e.strerror}")
    except UnicodeDecodeError:
        raise ManifestError(f"{path}: not UTF-8 text")
    except yaml.YAMLError as e:
        raise ManifestError(f"{path}: not valid YAML ({str(e).splitlines()[0]})")
    if not isinstance(m, dict):
        raise ManifestError(f"{path}: expected a mapping")
    unknown = sorted(set(m) - KEYS)
    if unknown:
        raise ManifestError(f"{path}: unknown key '{unknown[0]}' (known: {', '.join(sorted(KEYS))})")
    hosts = m.get("hosts") or {}
    if not isinstance(hosts, dict) or not hosts:
        raise ManifestError(f"{path}: hosts: expected at least one host")
    for name, h in hosts.items():
        h = hosts[name] = h or {}
        if not isinstance(h, dict):
            raise ManifestError(f"{path}: hosts.{name}: expected a mapping (ssh, prefix, address), got '{h}'")
        if set(h) - {"ssh", "prefix", "address"}:
            raise ManifestError(f"{path}: hosts.{name}: unknown key '{sorted(set(h) - {'ssh', 'prefix', 'address'})[0]}'")
        if "ssh" in h and "prefix" in h:
            raise ManifestError(f"{path}: hosts.{name}: give ssh or prefix, not both")
        if isinstance(h.get("prefix"), str):  # "ip netns exec ns1", as a shell would split it
            try:
                h["prefix"] = shlex.split(h["prefix"])
            except ValueError as e:
                raise ManifestError(f"{path}: hosts.{name}: prefix: {e}")
        if isinstance(h.get("prefix"), list):  # [nice, -n, 10]: YAML reads 10 as a number
            h["prefix"] = [str(w) if isinstance(w, (int, float)) and not isinstance(w, bool) else w for w in h["prefix"]]
        if "prefix" in h and not (isinstance(h["prefix"], list) and all(isinstance(w, str) for w in h["prefix"])):
            raise ManifestError(f"{path}: hosts.{name}: prefix: expected a command, as a list of words or one string")
        for key in ("ssh", "address"):
            if key in h and not isinstance(h[key], str):
                raise ManifestError(f"{path}: hosts.{name}: {key}: expected a string, got '{h[key]}'")
    for role in ("world", "monitor"):
        if not isinstance(m.get(role), str) or m.get(role) not in hosts:
            raise ManifestError(f"{path}: {role}: expected one of the hosts ({', '.join(hosts)})")
    agents = m.get("agents") or {}
    if not isinstance(agents, dict) or not agents:
        raise ManifestError(f"{path}: agents: expected host: ids")
    placed = {}
    for host, ids in agents.items():
        if host not in hosts:
            raise ManifestError(f"{path}: agents: unknown host '{host}'")
        for i in parse_ids(ids, f"{path}: agents.{host}"):
            if i in placed:
                raise ManifestError(f"{path}: agent {i} is placed on both {placed[i]} and {host}")
            placed[i] = host
    m["placed"] = dict(sorted(placed.items()))
    if sorted(placed) != list(range(len(placed))):
        raise ManifestError(f"{path}: agents: ids must be 0..N-1 without gaps")
    if m.get("discovery_server"):
        host, _, port = str(m["discovery_server"]).partition(":")
        if host not in hosts or not port.isdigit():
            raise ManifestError(f"{path}: discovery_server: expected HOST:PORT with HOST one of the hosts")
    if not isinstance(m.get("scenario", ""), str):
        raise ManifestError(f"{path}: scenario: expected a file name, got '{m['scenario']}'")
    domain = m.get("domain")
    if domain is not None and (isinstance(domain, bool) or not isinstance(domain, int) or not 0 <= domain <= 232):
        raise ManifestError(f"{path}: domain: expected 0..232, got '{domain}'")
    seed = m.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64):
        raise ManifestError(f"{path}: seed: expected a whole number from 0 to 2^64 - 1, got '{seed}'")
    if m.get("approach") is not None and m["approach"] not in APPROACHES:
        raise ManifestError(f"{path}: approach: unknown approach '{m['approach']}' (known: {', '.join(APPROACHES)})")
    scenario = ROOT / m.get("scenario", "deploy/configs/paper.yaml")
    if not scenario.is_file():
        raise ManifestError(f"{path}: scenario: cannot read {scenario}")
    m["scenario_path"] = scenario
    try:
        top = yaml.safe_load(scenario.read_text()) or {}
    except UnicodeDecodeError:
        raise ManifestError(f"{path}: scenario: {scenario} is not UTF-8 text")
    except yaml.YAMLError as e:
        raise ManifestError(f"{path}: scenario: {scenario} is not valid YAML ({str(e).splitlines()[0]})")
    if not isinstance(top, dict):
        raise ManifestError(f"{path}: scenario: {scenario} is not a mapping")
    if m.get("domain") is None:  # the scenario's own domain, so that the monitor watches the same one
        try:
            m["domain"] = int((top.get("lockstep") or {}).get("domain", 0))
        except (ValueError, TypeError, AttributeError) as e:
            raise ManifestError(f"{path}: cannot read the domain of {scenario}: {e}")
    m["vehicles"] = load_vehicles(path, m.get("vehicles"), placed, hil_ids(path, scenario, top))
    wait = m.setdefault("land_wait_s", 90)
    if isinstance(wait, bool) or not isinstance(wait, (int, float)) or not wait > 0:
        raise ManifestError(f"{path}: land_wait_s: expected a positive number of seconds, got '{wait}'")
    return m


def hil_ids(path, scenario, top):
    """The agent ids of the scenario's hil.vehicles (the real vehicles), in their order."""
    hil = top.get("hil") or {}
    vehicles = hil.get("vehicles") if isinstance(hil, dict) else None
    if not isinstance(hil, dict) or not isinstance(vehicles, (list, type(None))):
        raise ManifestError(f"{path}: scenario: {scenario}: hil.vehicles: expected a list of {{id, x, y, heading_deg}}")
    ids = []
    for v in vehicles or []:
        if not isinstance(v, dict) or isinstance(v.get("id"), bool) or not isinstance(v.get("id"), int):
            raise ManifestError(f"{path}: scenario: {scenario}: hil.vehicles: '{v}' has no agent id")
        ids.append(v["id"])
    return ids


def load_vehicles(path, vehicles, placed, hil):
    """{id: {mavlink, autopilot or None, step_log}} from the manifest's vehicles:, checked against the
    placed agents and the scenario's hil.vehicles (the same ids, both ways)."""
    if vehicles is None:
        vehicles = {}
    if not isinstance(vehicles, dict):
        raise ManifestError(f"{path}: vehicles: expected AGENT_ID: {{mavlink: URL, autopilot: px4|ardupilot}}")
    out = {}
    for key, v in vehicles.items():
        if isinstance(key, bool) or not (isinstance(key, int) or (isinstance(key, str) and key.strip().isdigit())):
            raise ManifestError(f"{path}: vehicles: '{key}' is not an agent id")
        i = int(key)
        if i in out:
            raise ManifestError(f"{path}: vehicles: agent {i} is listed twice")
        if i not in placed:
            raise ManifestError(f"{path}: vehicles: agent {i} is not one of the placed agents (0-{len(placed) - 1})")
        if not isinstance(v, dict):
            raise ManifestError(f"{path}: vehicles.{i}: expected {{mavlink: URL, autopilot: px4|ardupilot, step_log: true|false}}")
        unknown = sorted(set(v) - VEHICLE_KEYS, key=str)
        if unknown:
            raise ManifestError(f"{path}: vehicles.{i}: unknown key '{unknown[0]}' (known: {', '.join(sorted(VEHICLE_KEYS))})")
        url = v.get("mavlink")
        if url is None:
            raise ManifestError(f"{path}: vehicles.{i}: mavlink: required (the autopilot's link, e.g. serial:///dev/ttyACM0:921600)")
        if not isinstance(url, str) or not url.startswith(LINK_SCHEMES):
            raise ManifestError(f"{path}: vehicles.{i}: mavlink: '{url}' does not start with {', '.join(LINK_SCHEMES[:-1])} "
                                f"or {LINK_SCHEMES[-1]}")
        autopilot = v.get("autopilot")
        if autopilot is not None and autopilot not in AUTOPILOTS:
            raise ManifestError(f"{path}: vehicles.{i}: autopilot: expected px4 or ardupilot, got '{autopilot}'")
        step_log = v.get("step_log", True)
        if not isinstance(step_log, bool):
            raise ManifestError(f"{path}: vehicles.{i}: step_log: expected true or false, got '{step_log}'")
        out[i] = {"mavlink": url, "autopilot": autopilot, "step_log": step_log}
    listed = ", ".join(map(str, hil)) or "none"
    for i in out:
        if i not in hil:
            raise ManifestError(f"{path}: vehicles: agent {i} is not in the scenario's hil.vehicles ({listed})")
    for i in hil:
        if i not in out:
            raise ManifestError(f"{path}: vehicles: the scenario's hil.vehicles names agent {i}, which has no entry here "
                                f"(a real vehicle needs its mavlink link)")
    return dict(sorted(out.items()))


class Launcher:
    def __init__(self, manifest, out, build):
        self.m, self.out, self.build = manifest, out, build
        self.remote_root = Path(manifest.get("root") or ROOT)
        self.children = []  # (label, Popen), in start order
        self.vehicle_labels = {f"agent {i}" for i in manifest.get("vehicles") or {}}
        self.land_wait_s = float(manifest.get("land_wait_s", 90))

    def is_remote(self, host):
        return "ssh" in self.m["hosts"][host]

    def root_on(self, host):
        return self.remote_root if self.is_remote(host) else ROOT

    def out_on(self, host):
        """The run folder as `host` names it: this one's, or runs/<its name> under a remote host's root."""
        return self.remote_root / "runs" / self.out.name if self.is_remote(host) else self.out

    def env(self, host):
        env = {}
        if self.m.get("discovery_server"):
            server, _, port = str(self.m["discovery_server"]).partition(":")
            env["ROS_DISCOVERY_SERVER"] = f"{self.address(server)}:{port}"
        if self.m.get("dds_profile"):
            env["SWARMSWEEP_DDS_PROFILE"] = str(self.root_on(host) / self.m["dds_profile"])
        if self.m.get("shared_memory"):
            env["SWARMSWEEP_DDS_SHARED_MEMORY"] = "1"
        return env

    def address(self, host):
        h = self.m["hosts"][host]
        if "address" in h:
            return h["address"]
        if "ssh" in h:
            return h["ssh"].split("@")[-1]
        return "127.0.0.1"

    def scenario_args(self, host):
        scenario = self.m["scenario_path"]
        if scenario.is_relative_to(ROOT):
            scenario = self.root_on(host) / scenario.relative_to(ROOT)
        args = ["--config", str(scenario), "--agents", str(len(self.m["placed"]))]
        for key in ("approach", "seed", "domain"):
            if self.m.get(key) is not None:
                args += [f"--{key}", str(self.m[key])]
        return args

    def command(self, host, argv):
        """The argv that runs `argv` (with the run's environment) on `host`."""
        env = [f"{k}={v}" for k, v in self.env(host).items()]
        h = self.m["hosts"][host]
        if "ssh" in h:
            # exec: the process itself holds the remote terminal, with no shell between that a
            # Ctrl-C typed there (interrupt()) would end first, hanging it up.
            remote = " ".join(["exec", *(shlex.quote(a) for a in ["env", *env, *argv])])
            return ["ssh", "-o", "BatchMode=yes", "-tt", h["ssh"], remote]
        return [*(h.get("prefix") or []), "env", *env, *argv]

    def exe(self, host, name):
        sub = {"worldsim": "worldsim", "monitor": "monitor", "agent": "agent"}[name]
        if not self.is_remote(host):
            return str(self.build / sub / name)
        return str(self.remote_root / "build" / sub / name)

    def log_args(self, host, name):
        # A remote process's log file would land on its own disk: its output comes back over ssh instead.
        return [] if self.is_remote(host) else ["--log-file", str(self.out / "logs" / f"{name}.log")]

    def vehicle_args(self, host, i):
        """A real vehicle's agent: the MAVLink backend on its link, and its step log in the run folder."""
        v = (self.m.get("vehicles") or {}).get(i)
        if v is None:
            return []
        args = ["--backend", "mavlink", "--mavlink", v["mavlink"]]
        if v.get("autopilot"):
            args += ["--autopilot", v["autopilot"]]
        if v.get("step_log", True):
            args += ["--step-log", str(self.out_on(host) / f"steps_{i}.jsonl")]
        return args

    def plan(self):
        """(label, host, argv) for every process, in start order."""
        steps = []
        if self.m.get("discovery_server"):
            host, _, port = str(self.m["discovery_server"]).partition(":")
            steps.append(("discovery server", host, ["fastdds", "discovery", "-i", "0", "-l", self.address(host), "-p", port]))
        w = self.m["world"]
        steps.append(("world", w, [self.exe(w, "worldsim"), *self.scenario_args(w), *self.log_args(w, "worldsim")]))
        for i, host in self.m["placed"].items():
            steps.append((f"agent {i}", host, [self.exe(host, "agent"), "--id", str(i), *self.scenario_args(host),
                                               *self.vehicle_args(host, i), *self.log_args(host, f"agent_{i:02d}")]))
        domain = str(self.m.get("domain", 0))
        mon = self.m["monitor"]
        steps.append(("monitor", mon, [self.exe(mon, "monitor"), "--domain", domain, "--out", str(self.out_on(mon)),
                                       *self.log_args(mon, "monitor")]))
        return steps

    def clean_shm(self, steps):
        """Removes the Fast DDS files that killed processes left in /dev/shm (deploy/lib/shm_clean.sh), on
        every host of the run, all at once and before anything starts. A host where it fails is reported
        and the run goes on: the files only take memory."""
        cleaners = []
        for host in dict.fromkeys(host for _, host, _ in steps):
            script = self.root_on(host) / "deploy" / "lib" / "shm_clean.sh"
            cmd = self.command(host, ["bash", str(script), "--quiet"])
            try:
                cleaners.append((host, subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                                        stderr=subprocess.STDOUT, text=True)))
            except OSError as e:
                print(f"launch: cannot clean /dev/shm on {host}: {e.strerror}", file=sys.stderr)
        for host, child in cleaners:
            try:
                out, _ = child.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                child.kill()
                child.communicate()
                out = "no answer within 30 s"
            if child.returncode != 0:
                last = (out or "").strip().splitlines()[-1:] or [f"exit {child.returncode}"]
                print(f"launch: cleaning /dev/shm on {host} failed: {last[0]}", file=sys.stderr)

    def make_step_log_dirs(self):
        """A remote real vehicle's step log goes to runs/<run name>/ under the host's root, which the
        agent does not create: make it first. A host where that fails is reported and the run goes on
        (its agent then says it cannot write the step log)."""
        for host in dict.fromkeys(self.m["placed"][i] for i, v in self.m["vehicles"].items() if v["step_log"]):
            if not self.is_remote(host):
                continue
            failed = None
            try:
                r = subprocess.run(self.command(host, ["mkdir", "-p", str(self.out_on(host))]), stdin=subprocess.DEVNULL,
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=30)
                if r.returncode != 0:
                    failed = ((r.stdout or "").strip().splitlines()[-1:] or [f"exit {r.returncode}"])[0]
            except OSError as e:
                failed = e.strerror
            except subprocess.TimeoutExpired:
                failed = "no answer within 30 s"
            if failed:
                print(f"launch: cannot make the step log folder {self.out_on(host)} on {host}: {failed}", file=sys.stderr)

    def start(self, label, host, argv, foreground=False):
        cmd = self.command(host, argv)
        if foreground:
            return subprocess.Popen(cmd, start_new_session=True)
        # Over ssh, stdin is the remote terminal's: interrupt() types Ctrl-C there (see below).
        stdin = subprocess.PIPE if self.is_remote(host) else subprocess.DEVNULL
        with open(self.out / "logs" / f"{label.replace(' ', '_')}.stdout", "w") as log:
            child = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=stdin, start_new_session=True)
        self.children.append((label, child))
        return child

    @staticmethod
    def interrupt(child):
        """SIGINT to a child's process group; for a process behind `ssh -tt`, a Ctrl-C typed into its
        remote terminal instead, which the remote tty turns into SIGINT for it. (A signal to the local
        ssh would end the connection, and the remote process would get SIGHUP: a real vehicle's agent
        would die in the air instead of landing.)"""
        if child.stdin is not None:
            try:
                child.stdin.write(b"\x03")
                child.stdin.flush()
                return
            except (BrokenPipeError, OSError, ValueError):
                pass
        try:
            os.killpg(child.pid, signal.SIGINT)
        except ProcessLookupError:
            pass

    def stop_all(self):
        """SIGINT to every process; SIGKILL to those still running after OTHERS_WAIT_S, but a real
        vehicle's agent gets land_wait_s to land first. A second Ctrl-C (or SIGTERM) ends the wait."""
        running = lambda labels=None: [(label, c) for label, c in self.children
                                       if c.poll() is None and (labels is None or label in labels)]
        for _, child in running():
            self.interrupt(child)
        start, told = time.monotonic(), False
        others = {label for label, _ in self.children} - self.vehicle_labels
        try:
            while running():
                now = time.monotonic() - start
                if now >= OTHERS_WAIT_S:
                    self.kill(running(others))
                    vehicles = running(self.vehicle_labels)
                    if not vehicles or now >= self.land_wait_s:
                        break
                    if not told:
                        told = True
                        print(f"launch: waiting for {len(vehicles)} real vehicle{'s' * (len(vehicles) != 1)} to land "
                              f"(up to {self.land_wait_s:g} s; Ctrl-C again to stop waiting)", file=sys.stderr, flush=True)
                time.sleep(0.05)
        except KeyboardInterrupt:
            print("\nlaunch: not waiting for the real vehicles to land", file=sys.stderr, flush=True)
        left = running()
        if any(label in self.vehicle_labels for label, _ in left):
            print(f"launch: killing {', '.join(label for label, _ in left if label in self.vehicle_labels)}, still running "
                  f"after {time.monotonic() - start:.0f} s: check that the vehicle is on the ground", file=sys.stderr, flush=True)
        self.kill(left)
        deadline = time.monotonic() + OTHERS_WAIT_S
        while time.monotonic() < deadline and running():
            time.sleep(0.05)
        for _, child in self.children:
            if child.stdin is not None:
                with contextlib.suppress(OSError):
                    child.stdin.close()

    @staticmethod
    def kill(children):
        for _, child in children:
            try:
                os.killpg(child.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

    def run(self):
        (self.out / "logs").mkdir(parents=True, exist_ok=True)
        steps = self.plan()
        monitor = steps.pop()
        try:
            self.clean_shm([*steps, monitor])
            self.make_step_log_dirs()
            for label, host, argv in steps:
                self.start(label, host, argv)
                if label == "discovery server":
                    time.sleep(1)  # let it bind before the clients look for it
            time.sleep(0.5)
            dead = [label for label, c in self.children if c.poll() not in (None, 0)]
            if dead:
                print(f"launch: {dead[0]} failed to start (see {self.out / 'logs'})", file=sys.stderr)
                return 1
            real = f" ({len(self.vehicle_labels)} on real vehicles)" if self.vehicle_labels else ""
            print(f"launch: {len(self.m['placed'])} agents{real} on {len(set(self.m['placed'].values()))} hosts; "
                  f"logs in {self.out / 'logs'}", flush=True)
            child = self.start(*monitor, foreground=True)
            self.children.append(("monitor", child))
            return child.wait()
        except KeyboardInterrupt:
            landing = " (the real vehicles land)" if self.vehicle_labels else ""
            print(f"\nlaunch: stopping every process{landing}", file=sys.stderr, flush=True)
            return 130
        finally:
            self.stop_all()


def main(argv):
    p = argparse.ArgumentParser(prog="deploy/launch", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("manifest", type=Path, help="swarm manifest (YAML)")
    p.add_argument("--out", type=Path, help="run folder (default runs/launch-<date-time>)")
    p.add_argument("--build-dir", type=Path, default=ROOT / "build", help="where the executables are")
    p.add_argument("--dry-run", action="store_true", help="print the commands, start nothing")
    args = p.parse_args(argv)
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    try:
        manifest = load_manifest(args.manifest)
    except ManifestError as e:
        print(f"launch: {e}", file=sys.stderr)
        return 2
    out = (args.out or ROOT / "runs" / time.strftime("launch-%Y%m%d-%H%M%S")).resolve()
    launcher = Launcher(manifest, out, args.build_dir.resolve())
    if args.dry_run:
        for label, host, argv in launcher.plan():
            print(f"{label:>16} @ {host}: {shlex.join(launcher.command(host, argv))}")
        return 0
    # Ctrl-C and SIGTERM stop the run (a shell starts background jobs with SIGINT ignored: undo that).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return launcher.run()
    except OSError as e:  # the run folder cannot be made or written, say
        print(f"launch: {e.strerror or e}: {e.filename or out}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
