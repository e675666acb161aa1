"""Runs one seeded coverage run into its folder, in-process or over DDS, and knows which are done.

A run's folder is <results>/runs/<approach>/seed-<NNN>/. It is written as <folder>.partial and
renamed once the run has finished and its run.json (seed, approach, backend, config, git revision,
wall time) is written, so a folder without .partial is a finished run and is never redone.
"""
import dataclasses
import json
import os
import select
import shutil
import signal
import threading
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


@dataclasses.dataclass(frozen=True)
class RunSpec:
    approach: str
    seed: int

    def folder(self, results: Path) -> Path:
        return results / "runs" / self.approach / f"seed-{self.seed:03d}"


class RunFailed(Exception):
    pass


def is_done(spec: RunSpec, results: Path) -> bool:
    return (spec.folder(results) / "run.json").is_file()


def load_metrics(spec: RunSpec, results: Path) -> dict:
    with open(spec.folder(results) / "metrics.json") as f:
        return json.load(f)


def report_failures(prog: str, failures: list) -> int:
    """The exit code of a command whose runs are done: 1 with the failed runs listed, else 0."""
    if not failures:
        return 0
    print(f"{prog}: {len(failures)} runs failed (rerun to retry them):", file=sys.stderr)
    for f in failures:
        print(f"  {f}", file=sys.stderr)
    return 1


def git_revision() -> str:
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
                             check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def command(spec: RunSpec, config: Path, backend: str, build: Path, out: Path, domain: int) -> list:
    scenario = ["--config", str(config), "--approach", spec.approach, "--seed", str(spec.seed)]
    if backend == "inprocess":
        return [str(build / "worldsim" / "inproc_run"), *scenario, "--out", str(out), "--quiet", "--no-plots"]
    return [str(ROOT / "deploy" / "lib" / "dds_run.sh"), *scenario, "--out", str(out), "--domain", str(domain),
            "--no-plots", "--quiet"]


def wait_for_exit(child: subprocess.Popen, timeout_s: float):
    """The child's exit code, or None once timeout_s has passed. Popen.wait(timeout) polls with
    sleeps of up to 50 ms, which cost a short run about 30 ms after its end (measured); a pidfd
    wakes us as the child exits."""
    try:
        pidfd = os.pidfd_open(child.pid)
    except (AttributeError, OSError):  # no pidfd (an old kernel): poll after all
        try:
            return child.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return None
    try:
        if child.poll() is not None:  # reaped already (by stop()): the pid may be another process's now
            return child.returncode
        poller = select.poll()
        poller.register(pidfd, select.POLLIN)
        deadline, ready = time.monotonic() + timeout_s, False
        while not ready and (left := deadline - time.monotonic()) > 0:
            ready = bool(poller.poll(min(left, 86400.0) * 1000))  # poll() takes at most 2^31 ms
    finally:
        os.close(pidfd)
    return child.wait() if ready else None


class Runner:
    """Starts runs as child processes (each in its own process group, so that an interrupt stops
    a DDS run's world, monitor and agents too)."""

    def __init__(self, results: Path, config: Path, backend: str, build: Path, timeout_s: float, revision: str):
        self.results, self.config, self.backend, self.build = results, config, backend, build
        self.timeout_s, self.revision = timeout_s, revision
        self.children = set()
        self.stopping = False
        self.lock = threading.Lock()  # no run starts once stop() has begun

    def run(self, spec: RunSpec, domain: int) -> dict:
        final = spec.folder(self.results)
        partial = final.with_name(final.name + ".partial")
        shutil.rmtree(partial, ignore_errors=True)
        partial.mkdir(parents=True)
        env = dict(os.environ, BUILD_DIR=str(self.build))
        # Our binaries re-execute themselves with this unless it is set (agent/config/src/same_libm.cpp):
        # set here, each run starts once instead of twice (3-4 ms a run).
        env.setdefault("GLIBC_TUNABLES", "glibc.cpu.hwcaps=-FMA,-FMA4")
        start = time.monotonic()
        with open(partial / "run.log", "w") as log:
            with self.lock:
                if self.stopping:
                    raise RunFailed(f"{spec.approach} seed {spec.seed}: interrupted")
                child = subprocess.Popen(command(spec, self.config, self.backend, self.build, partial, domain),
                                         stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
                self.children.add(child)
            try:
                code = wait_for_exit(child, self.timeout_s)
                if code is None:
                    self._kill(child)
            finally:
                self.children.discard(child)
        wall = time.monotonic() - start
        if self.stopping:
            raise RunFailed(f"{spec.approach} seed {spec.seed}: interrupted")
        if code != 0 or not (partial / "metrics.json").is_file():
            why = f"timed out after {self.timeout_s:g} s" if code is None else f"exit code {code}"
            raise RunFailed(f"{spec.approach} seed {spec.seed}: {why} (see {partial / 'run.log'})")
        record = {"approach": spec.approach, "seed": spec.seed, "backend": self.backend,
                  "config": str(self.config), "git_revision": self.revision, "wall_s": wall}
        with open(partial / "run.json", "w") as f:
            json.dump(record, f, indent=2)
        shutil.rmtree(final, ignore_errors=True)
        partial.rename(final)
        return load_metrics(spec, self.results)

    def stop(self):
        with self.lock:
            self.stopping = True
            children = list(self.children)
        for child in children:
            self._kill(child)

    @staticmethod
    def _kill(child):
        for sig in (signal.SIGINT, signal.SIGKILL):
            try:
                os.killpg(child.pid, sig)
            except ProcessLookupError:
                return
            try:
                child.wait(timeout=3)
                return
            except subprocess.TimeoutExpired:
                continue
