#!/usr/bin/env bash
# libm_same.sh PROBE: a process computes what a CPU without FMA would (config/same_libm.hpp).
# Its sin and exp equal those of the probe run with glibc told outright not to use FMA, its
# arguments arrive whole, and a user's own glibc.cpu.hwcaps choice is left alone.
set -euo pipefail
probe="$1"
fail() { echo "FAIL: $*" >&2; exit 1; }
generic="$(env -u SWARMSWEEP_GENERIC_LIBM GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-FMA4 "${probe}")"
pinned="$(env -u SWARMSWEEP_GENERIC_LIBM -u GLIBC_TUNABLES "${probe}" "two words" --x)"
[ "${pinned}" = "${generic} two words --x" ] || fail "pinned '${pinned}', generic '${generic}'"
# Other tunables of the user's are kept beside it.
kept="$(env -u SWARMSWEEP_GENERIC_LIBM GLIBC_TUNABLES=glibc.malloc.check=0 "${probe}")"
[ "${kept}" = "${generic}" ] || fail "with another tunable: '${kept}', generic '${generic}'"
echo "PASS: '${pinned}' (the FMA-free libm's results)"
if grep -qw fma /proc/cpuinfo; then
  native="$(env -u SWARMSWEEP_GENERIC_LIBM GLIBC_TUNABLES=glibc.cpu.hwcaps=FMA "${probe}")"
  echo "this CPU has FMA; with it, libm gives '${native}'"
fi
