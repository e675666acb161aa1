#!/usr/bin/env bash
# libm_same.sh PROBE: a process computes what a CPU without FMA would (config/same_libm.hpp).
# Its sin and exp equal those of the probe run with glibc told outright not to use FMA, its
# arguments arrive whole, and a user's own tunables (a glibc.cpu.hwcaps list too) are kept.
set -euo pipefail
probe="$1"
fail() { echo "FAIL: $*" >&2; exit 1; }
generic="$(GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-FMA4 "${probe}")"
pinned="$(env -u GLIBC_TUNABLES "${probe}" "two words" --x)"
[ "${pinned}" = "${generic} two words --x" ] || fail "pinned '${pinned}', generic '${generic}'"
for own in glibc.malloc.check=0 glibc.cpu.hwcaps=-AVX2 "glibc.cpu.hwcaps=-AVX2:glibc.malloc.check=0"; do
  kept="$(GLIBC_TUNABLES="${own}" "${probe}")"
  [ "${kept}" = "${generic}" ] || fail "with GLIBC_TUNABLES=${own}: '${kept}', generic '${generic}'"
done
echo "PASS: '${pinned}' (the FMA-free libm's results)"
# Where the CPU has FMA, the probe's inputs must tell the variants apart, or the above proves nothing.
if grep -qw fma /proc/cpuinfo; then
  native="$(env -u GLIBC_TUNABLES "${probe}" --native)"
  echo "this CPU has FMA; its FMA libm gives '${native% --native}'"
  native="${native% --native}"
  [ "${native}" != "${generic}" ] || fail "the probe's inputs no longer tell glibc's FMA and FMA-free variants apart"
fi
