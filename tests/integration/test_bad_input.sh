#!/usr/bin/env bash
# test_bad_input.sh BUILD_DIR
# Bad input to the executables gives one line on stderr and exit 2, never a crash, a hang or a run:
#  - --help prints the usage and exits 0;
#  - a bad option or value (a negative seed, NaN, an unknown option) is refused by name;
#  - a bad scenario (a repeated key, infinity, a star arena, a FIFO) is refused by key.
# Nothing here opens DDS: every case stops at the command line or the scenario.
source "$(dirname "$0")/common.sh"
B="${BUILD_DIR}"
CFG="${OUT}/cfg"
mkdir -p "${CFG}"

# refused PATTERN COMMAND...: exit 2 within 20 s, one stderr line containing PATTERN.
refused() {
  local pattern="$1" status=0
  shift
  timeout 20 "$@" > "${OUT}/stdout" 2> "${OUT}/stderr" < /dev/null || status=$?
  [ "${status}" = 2 ] || fail "$*: exit ${status}, expected 2 ($(head -c 300 "${OUT}/stderr"))"
  [ "$(wc -l < "${OUT}/stderr")" = 1 ] || fail "$*: $(wc -l < "${OUT}/stderr") lines on stderr, expected 1: $(cat "${OUT}/stderr")"
  grep -qF -- "${pattern}" "${OUT}/stderr" || fail "$*: no '${pattern}' in: $(cat "${OUT}/stderr")"
  echo "refused: $* -> $(cat "${OUT}/stderr")"
}

for exe in worldsim/worldsim worldsim/inproc_run agent/agent monitor/monitor agent/agent_replay agent/perception_publish; do
  timeout 20 "${B}/${exe}" --help > "${OUT}/help" 2>&1 || fail "${exe} --help did not exit 0"
  grep -q "Usage" "${OUT}/help" || fail "${exe} --help printed no usage"
done

run=("${B}/worldsim/inproc_run" --approach rb --out "${OUT}/run" --quiet --no-plots)
refused "--seed: must be a whole number from 0 to 18446744073709551615, got '-1'" "${run[@]}" --seed -1
refused "--seed: must be a whole number" "${run[@]}" --seed 99999999999999999999999
refused "not expected: --bogus" "${run[@]}" --bogus
refused "--wait-world-s: must be a positive number, got 'nan'" "${B}/agent/agent" --id 0 --wait-world-s nan
refused "--wait-world-s: must be a positive number, got '-1'" "${B}/agent/agent" --id 0 --wait-world-s -1
refused "--id is required" "${B}/agent/agent"
refused "--log-level: unknown level 'loud'" "${B}/worldsim/worldsim" --print agents --log-level loud
refused "--timeout-s: must be a number >= 0, got 'inf'" "${B}/monitor/monitor" --timeout-s inf
refused "--replay-speed: must be a finite number, got 'nan'" "${B}/monitor/monitor" --replay-speed nan
refused "--every-s: must be a positive number, got '0'" "${B}/monitor/monitor" --every-s 0
: > "${CFG}/empty.yaml"
refused "--rate-hz: must be a positive number" "${B}/agent/perception_publish" --script "${CFG}/empty.yaml" --rate-hz nan
refused "--agents: must be a whole number from 1 to 10000, got 'ten'" "${run[@]}" --agents ten
refused "--domain: must be a whole number from 0 to 232, got '0x10'" "${B}/worldsim/worldsim" --domain 0x10 --print domain
refused "pipe_floor: --agents: must be a whole number from 1 to 10000, got '0'" "${B}/worldsim/pipe_floor" --agents 0
# CLI11 alone read a leading 0 as octal: --domain 010 was domain 8.
[ "$("${B}/worldsim/worldsim" --domain 010 --print domain)" = 10 ] || fail "--domain 010 is not domain 10"

printf 'agents: 25\nagents: 3\n' > "${CFG}/repeated.yaml"
refused "config: duplicate key 'agents'" "${run[@]}" --config "${CFG}/repeated.yaml"
printf 'world:\n  max_time_s: .inf\n' > "${CFG}/infinite.yaml"
refused "world.max_time_s: expected a finite number, got '.inf'" "${run[@]}" --config "${CFG}/infinite.yaml"
printf 'world:\n  arena:\n    polygon: [[20,0],[-16.2,11.8],[6.2,-19],[6.2,19],[-16.2,-11.8]]\n' > "${CFG}/star.yaml"
refused "world.arena.polygon: must be convex: its edges cross each other" "${run[@]}" --config "${CFG}/star.yaml"
printf 'world:\n  substep_s: 0.000000001\n' > "${CFG}/substeps.yaml"
refused "world.substep_s: gives 100000000 sub-steps per control step" "${run[@]}" --config "${CFG}/substeps.yaml"
mkfifo "${CFG}/fifo.yaml"
refused "is not a regular file" "${run[@]}" --config "${CFG}/fifo.yaml"
refused "is not a regular file" "${B}/worldsim/worldsim" --config "${CFG}/fifo.yaml" --print agents
refused "step_log: '${CFG}/fifo.yaml' is not a regular file" "${B}/agent/agent_replay" "${CFG}/fifo.yaml"
refused "--script: '${CFG}/fifo.yaml' is not a regular file" "${B}/agent/perception_publish" --script "${CFG}/fifo.yaml"

# A Fast DDS profile that does not parse is refused: Fast DDS itself would go on with its defaults,
# which for a DDS-Security profile means no security.
printf '<?xml version="1.0"?>\n<dds><profiles><participant profile_name="p" is_default_profile="true"><rtps><bogus>1</bogus></rtps></participant></profiles></dds>\n' > "${CFG}/bad_profile.xml"
status=0
timeout 20 "${B}/worldsim/worldsim" --domain 230 --dds-profile "${CFG}/bad_profile.xml" > "${OUT}/stdout" 2> "${OUT}/stderr" || status=$?
[ "${status}" = 1 ] || fail "a bad DDS profile: exit ${status}, expected 1 ($(cat "${OUT}/stderr"))"
grep -q "bad_profile.xml' is not valid" "${OUT}/stderr" || fail "a bad DDS profile: $(cat "${OUT}/stderr")"

# The scripts check their options before they set anything up.
ROOT="${here}/../.."
timeout 20 bash "${ROOT}/deploy/setup.sh" --help > "${OUT}/help" 2>&1 || fail "setup.sh --help did not exit 0"
grep -q "Usage" "${OUT}/help" || fail "setup.sh --help printed no usage"
refused "setup: unknown option '--bogus'" bash "${ROOT}/deploy/setup.sh" --bogus
refused "demo.sh: --domain: expected 0..232, got 'abc'" bash "${ROOT}/deploy/demo.sh" --domain abc
refused "demo.sh: --domain: expected 0..232, got '500'" bash "${ROOT}/deploy/demo.sh" --no-http --domain 500
refused "demo.sh: --http: expected a port 0..65535, got 'abc'" bash "${ROOT}/deploy/demo.sh" --http abc
refused "demo.sh: unknown option '--bogus'" bash "${ROOT}/deploy/demo.sh" --bogus
refused "hil.sh: --http: expected a port 0..65535, got 'abc'" bash "${ROOT}/deploy/hil.sh" --sitl 0 --no-setup --http abc
refused "hil_compare: --approaches: unknown approach 'zigzag'" "${PYTHON}" "${ROOT}/deploy/experiment/hil_compare.py" --approaches zigzag
refused "hil_compare: --k and --seeds take integers >= 0" "${PYTHON}" "${ROOT}/deploy/experiment/hil_compare.py" --seeds -1
refused "launch: ${CFG}/fifo.yaml: not a regular file" bash "${ROOT}/deploy/launch" "${CFG}/fifo.yaml" --dry-run
refused "experiment: plan ${CFG}/fifo.yaml: not a regular file" "${PYTHON}" "${ROOT}/deploy/experiment/experiment.py" --plan "${CFG}/fifo.yaml"
# The wrappers of the Python entry points check before deploy/setup.sh (which says "setup: ...").
refused_before_setup() {
  refused "$@"
  ! grep -q "^setup:" "${OUT}/stdout" || fail "${*:2}: set up before refusing"
}
refused_before_setup "experiment: runs: expected an integer >= 1, got 0" bash "${ROOT}/deploy/experiment.sh" --runs 0
refused_before_setup "experiment: approaches: unknown approach 'zigzag'" bash "${ROOT}/deploy/experiment.sh" --approaches zigzag
refused_before_setup "hil_compare: --k and --seeds take comma-separated integers" bash "${ROOT}/deploy/hil_compare.sh" --k a
refused_before_setup "ablation: --runs must be at least 1, got 0" bash "${ROOT}/deploy/sons_arw_ablation.sh" --runs 0

# A domain whose discovery port is taken is refused at once (the run used to wait for ever).
"${PYTHON}" -c "import socket, time; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(('127.0.0.1', 11811 + 231)); time.sleep(60)" &
holder=$!
for _ in $(seq 100); do ss -Hlun "sport = :12042" | grep -q . && break; sleep 0.1; done
ss -Hlun "sport = :12042" | grep -q . || fail "the port holder did not bind UDP 12042 within 10 s"
status=0
timeout 30 bash "${ROOT}/deploy/lib/dds_run.sh" --config "${ROOT}/tests/experiment/short_arena.yaml" --agents 2 --domain 231 \
  --out "${OUT}/busy" --quiet > "${OUT}/stdout" 2> "${OUT}/stderr" || status=$?
kill "${holder}"
((status != 0 && status != 124)) || fail "a busy discovery port: exit ${status} ($(cat "${OUT}/stderr"))"
grep -q "UDP port 12042, the discovery server's (11811 + domain 231), is in use" "${OUT}/stderr" || fail "a busy discovery port: $(cat "${OUT}/stderr")"
echo "PASS: bad input is refused in one line with exit 2"
