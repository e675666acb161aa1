#!/usr/bin/env bash
# The paper's evaluation: N seeded runs per approach, then Table I and the figures (see --help).
# Sets up (packages, build) first if needed. Interrupt with Ctrl-C; the same command resumes.
# --suite arenas runs the arena suite instead (deploy/experiment/suite.py; --suite arenas --help).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/check_and_set_up.sh"
check_and_set_up "${root}/deploy/experiment/experiment.py" "$@"
bash "${root}/deploy/lib/shm_clean.sh" --quiet || true  # Fast DDS files left in /dev/shm by killed processes
# Debian's python3, which has Debian's matplotlib and yaml (a python3 earlier on PATH may not).
exec /usr/bin/python3 "${root}/deploy/experiment/experiment.py" "$@"
