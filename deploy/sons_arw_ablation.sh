#!/usr/bin/env bash
# sons-arw's ablation and sensitivity table (beyond the paper; see --help). Sets up first if needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "${root}/deploy/lib/check_and_set_up.sh"
check_and_set_up "${root}/deploy/experiment/ablation.py" "$@"
exec /usr/bin/python3 "${root}/deploy/experiment/ablation.py" "$@"
