#!/usr/bin/env bash
# test_sitl_check.sh BUILD_DIR
# The SITL tests skip only when the flight stack is truly absent: `deploy/sitl.sh --check` exits 3
# for "absent", 1 for a flight stack that is there but broken, 2 for bad options; and
# sitl_common.sh's sitl_available skips (returns 1) on 3 alone and fails the test on anything else.
# Flight stacks faked with files in ${OUT}; nothing is started.
source "$(dirname "$0")/common.sh"
sitl="${here}/../../deploy/sitl.sh"

# check_exit CODE WHAT ENV... : runs `sitl.sh --check` with ENV and the given autopilot.
check_exit() {
  local want="$1" what="$2" autopilot="$3" status=0
  shift 3
  env "$@" "${sitl}" --autopilot "${autopilot}" --check > "${OUT}/check.out" 2>&1 || status=$?
  [ "${status}" = "${want}" ] || fail "${what}: --check exited ${status}, expected ${want} ($(cat "${OUT}/check.out"))"
  echo "ok   ${what}: exit ${status}: $(head -1 "${OUT}/check.out")"
}

mkdir -p "${OUT}/px4_ok/bin" "${OUT}/px4_ok/etc" "${OUT}/px4_no_etc/bin" "${OUT}/a_folder"
printf '#!/bin/sh\n' > "${OUT}/px4_ok/bin/px4"
cp "${OUT}/px4_ok/bin/px4" "${OUT}/px4_no_etc/bin/px4"
chmod +x "${OUT}/px4_ok/bin/px4" "${OUT}/px4_no_etc/bin/px4"
printf 'not a binary\n' > "${OUT}/arducopter_not_executable"
cp "${OUT}/px4_ok/bin/px4" "${OUT}/arducopter"

check_exit 0 "ardupilot present" ardupilot ARDUPILOT_SITL="${OUT}/arducopter"
grep -qx "${OUT}/arducopter" "${OUT}/check.out" || fail "--check did not print the flight stack it found"
check_exit 3 "ardupilot absent" ardupilot ARDUPILOT_SITL="${OUT}/no_such_file"
check_exit 1 "ardupilot not executable" ardupilot ARDUPILOT_SITL="${OUT}/arducopter_not_executable"
check_exit 1 "ardupilot a folder" ardupilot ARDUPILOT_SITL="${OUT}/a_folder"
check_exit 0 "px4 present" px4 PX4_SITL_DIR="${OUT}/px4_ok"
check_exit 3 "px4 absent" px4 PX4_SITL_DIR="${OUT}/no_such_folder"
check_exit 1 "px4 without etc/" px4 PX4_SITL_DIR="${OUT}/px4_no_etc"
check_exit 1 "px4 without bin/px4" px4 PX4_SITL_DIR="${OUT}/a_folder"
status=0
"${sitl}" --autopilot px4 --check --count 0 > /dev/null 2>&1 || status=$?
[ "${status}" = 2 ] || fail "a bad option with --check exited ${status}, expected 2"
"${sitl}" --help | grep -q "exit 3 when it is absent" || fail "--help does not document exit 3"
echo "ok   bad options exit 2; --help documents exit 3"

# outcome SITL_SCRIPT [ENV...]: what sitl_available makes of that script, one word: AVAILABLE,
# SKIPPED (returned 1 and said why) or FAILED (the test would fail).
outcome() {
  local script="$1"
  shift
  (
    export "$@"
    SITL_SCRIPT="${script}"
    source "${here}/sitl_common.sh"
    if sitl_available ardupilot > "${OUT}/available.out" 2>&1; then echo AVAILABLE; else
      grep -q "^SKIPPED: " "${OUT}/available.out" && echo SKIPPED || echo "SKIPPED without a reason"
    fi
  ) 2> "${OUT}/available.err" || echo FAILED
}
stub() {  # stub NAME EXIT_CODE: a --check that says something and exits so
  printf '#!/bin/sh\necho "sitl.sh: stub %s" >&2\nexit %s\n' "$1" "$2" > "${OUT}/$1"
  chmod +x "${OUT}/$1"
}
stub exit0 0
stub exit1 1
stub exit2 2
stub exit3 3
printf '#!/bin/sh\nif then\n' > "${OUT}/syntax_error" && chmod +x "${OUT}/syntax_error"
expect_outcome() {
  local want="$1" what="$2" got
  shift 2
  got="$(outcome "$@" ARDUPILOT_SITL="${ARDUPILOT_SITL:-}")"
  [ "${got}" = "${want}" ] || fail "sitl_available with ${what}: ${got}, expected ${want} ($(cat "${OUT}/available.err" "${OUT}/available.out" 2>/dev/null))"
  echo "ok   sitl_available with ${what}: ${got}"
}
expect_outcome AVAILABLE "a check that passes" "${OUT}/exit0"
expect_outcome SKIPPED "a check that says absent (3)" "${OUT}/exit3"
expect_outcome FAILED "a check that says broken (1)" "${OUT}/exit1"
expect_outcome FAILED "a check that exits 2" "${OUT}/exit2"
expect_outcome FAILED "a script with a syntax error" "${OUT}/syntax_error"
expect_outcome FAILED "a script that is not there" "${OUT}/no_such_script"
ARDUPILOT_SITL="${OUT}/no_such_file" expect_outcome SKIPPED "the real sitl.sh, ArduCopter absent" "${sitl}"
ARDUPILOT_SITL="${OUT}/arducopter_not_executable" expect_outcome FAILED "the real sitl.sh, ArduCopter broken" "${sitl}"
grep -q "failed with exit 1: sitl.sh: '${OUT}/arducopter_not_executable' is not an executable file" "${OUT}/available.out" \
  || fail "the failure does not say why: $(cat "${OUT}/available.out")"
echo "PASS"
