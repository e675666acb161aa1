"""Runs deploy/experiment/experiment.py for the tests, with the build directory from the environment."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("SWARMSWEEP_BUILD_DIR", ROOT / "build"))
SCRIPT = ROOT / "deploy" / "experiment" / "experiment.py"
SHORT = Path(__file__).resolve().parent / "short_arena.yaml"
PYTHON = "/usr/bin/python3"


def experiment_command(out, *args):
    return [PYTHON, str(SCRIPT), "--build-dir", str(BUILD), "--out", str(out), *args]


def run_experiment(out, *args):
    return subprocess.run(experiment_command(out, *args), capture_output=True, text=True, timeout=600)


def progress_lines(stdout):
    return [line for line in stdout.splitlines() if line.startswith("[")]
