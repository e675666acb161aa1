#!/usr/bin/env bash
# test_mavlink_start_checks.sh BUILD_DIR
# The MAVLink backend refuses, at start-up and with one line, what it cannot fly: a controller
# needing a device the vehicle lacks, a method that needs simulation-only sensing, a bad link URL.
source "$(dirname "$0")/common.sh"

# refused EXPECTED_TEXT ARGS...: the agent must exit 2 with one line containing EXPECTED_TEXT.
refused() {
  local expected="$1"
  shift
  local status=0
  timeout 10 "$(bin_of agent)" --id 0 --agents 1 --backend mavlink "$@" > "${OUT}/out" 2> "${OUT}/err" || status=$?
  [ "${status}" = 2 ] || fail "agent $* exited with ${status}, expected 2"
  [ "$(wc -l < "${OUT}/err")" -le 1 ] || fail "agent $*: more than one line of error: $(cat "${OUT}/err")"
  grep -qF "${expected}" "${OUT}/err" || fail "agent $*: expected '${expected}', got '$(cat "${OUT}/err")'"
  echo "ok   $*: $(cat "${OUT}/err")"
}

printf 'vehicle:\n  devices:\n    boundary_camera: none\n' > "${OUT}/no_camera.yaml"
printf 'vehicle:\n  devices:\n    radio: none\n' > "${OUT}/no_radio.yaml"
refused "has no boundary camera, which RB needs" --approach rb --config "${OUT}/no_camera.yaml"
refused "has no radio" --approach sons-rw --config "${OUT}/no_radio.yaml"
refused "no pheromone sensor" --approach pm
refused "cannot tell a sender's relative position" --approach ldr-repulsive
refused "unknown scheme 'tcpin'" --approach rb --mavlink tcpin://127.0.0.1:5760
refused "tcp needs a host" --approach rb --mavlink tcp://:5760
refused "not 1-65535" --approach rb --mavlink udp://:99999
printf 'vehicle:\n  on_link_lost: crash\n' > "${OUT}/bad_fault.yaml"
refused "vehicle.on_link_lost: expected hover or land" --approach rb --config "${OUT}/bad_fault.yaml"
echo "PASS"
