#!/usr/bin/env bash
# sons-arw's ablation and sensitivity table (beyond the paper; see --help). Sets up first if needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case " $* " in
  *" -h "* | *" --help "*) ;;
  *) "${root}/deploy/setup.sh" ;;
esac
exec /usr/bin/python3 "${root}/deploy/experiment/ablation.py" "$@"
