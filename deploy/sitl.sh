#!/usr/bin/env bash
# Starts K simulated vehicles on real flight stacks (ArduCopter SITL or PX4 SITL with SIH), each in
# its own scratch folder with its own instance number, and prints the agent's --mavlink URL for
# each. Runs until Ctrl-C or SIGTERM (a background job: SIGTERM, since it ignores SIGINT), then
# stops them all; exits 1 if one of them dies first.
#
# Usage: deploy/sitl.sh --autopilot ardupilot|px4 [--count K] [--sitl PATH] [--out DIR]
#                       [--first-instance N] [--speedup S] [--param NAME=VALUE]...
#   --sitl PATH       ardupilot: the arducopter binary; px4: the folder holding bin/px4 and etc/
#                     (default: $ARDUPILOT_SITL or $PX4_SITL_DIR, else ../shared/sitl/ beside the repo)
#   --out DIR         scratch folders DIR/<autopilot>-<N> (default: a new folder under /tmp)
#   --first-instance  the first instance number (default 0): ports move up with it
#   --speedup S       ardupilot only: physics S times faster than the wall clock (default 1)
#   --param N=V       a parameter at start (ardupilot: added to the defaults file; px4: PX4_PARAM_N)
#   --check           start nothing: print the flight stack that would run (exit 0), or say why not:
#                     exit 3 when it is absent (nothing at its path), exit 1 when it is there but broken
#                     (not an executable file; a PX4 folder without an executable bin/px4 or etc/)
# The URLs are also written to DIR/urls.txt, one line per instance: "N URL FOLDER".
# Exit codes: 2 bad options (or, without --check, no usable flight stack); 1 a SITL instance died.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "sitl.sh: $1" >&2; exit 2; }

autopilot="" count=1 sitl="" out="" first=0 speedup=1 check=0
params=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --check) check=1; shift ;;
    --autopilot | --count | --sitl | --out | --first-instance | --speedup | --param)
      [ $# -ge 2 ] || die "$1 needs a value"
      case "$1" in
        --autopilot) autopilot="$2" ;;
        --count) count="$2" ;;
        --sitl) sitl="$2" ;;
        --out) out="$2" ;;
        --first-instance) first="$2" ;;
        --speedup) speedup="$2" ;;
        --param) params+=("$2") ;;
      esac
      shift 2 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
done
case "${autopilot}" in ardupilot | px4) ;; "") die "--autopilot ardupilot|px4 is required" ;; *) die "--autopilot: '${autopilot}' is not ardupilot or px4" ;; esac
[[ "${count}" =~ ^[0-9]+$ ]] && [ "${count}" -ge 1 ] && [ "${count}" -le 20 ] || die "--count: '${count}' is not 1-20"
[[ "${first}" =~ ^[0-9]+$ ]] && [ "${first}" -le 200 ] || die "--first-instance: '${first}' is not 0-200"
[[ "${speedup}" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--speedup: '${speedup}' is not a positive number"
for p in "${params[@]}"; do [[ "${p}" =~ ^[A-Z0-9_]+=[-+0-9.eE]+$ ]] || die "--param: '${p}' is not NAME=NUMBER"; done

shared="${root}/../shared/sitl"
# absent MESSAGE: no flight stack at all (--check: 3, which the SITL tests take as "skip").
# broken MESSAGE: one is there but cannot run (--check: 1, which fails those tests).
absent() {
  echo "sitl.sh: $1" >&2
  exit $((check ? 3 : 2))
}
broken() {
  echo "sitl.sh: $1" >&2
  exit $((check ? 1 : 2))
}
if [ "${autopilot}" = ardupilot ]; then
  sitl="${sitl:-${ARDUPILOT_SITL:-${shared}/arducopter}}"
  [ -e "${sitl}" ] || absent "no ArduCopter SITL binary at '${sitl}' (set ARDUPILOT_SITL or --sitl; see the README)"
  [ -f "${sitl}" ] && [ -x "${sitl}" ] || broken "'${sitl}' is not an executable file (ArduCopter SITL; ARDUPILOT_SITL or --sitl)"
  defaults="$(dirname "${sitl}")/copter.parm"
else
  sitl="${sitl:-${PX4_SITL_DIR:-${shared}/px4}}"
  [ -e "${sitl}" ] || absent "no PX4 SITL at '${sitl}' (bin/px4 and etc/; set PX4_SITL_DIR or --sitl; see the README)"
  [ -f "${sitl}/bin/px4" ] && [ -x "${sitl}/bin/px4" ] && [ -d "${sitl}/etc" ] \
    || broken "'${sitl}' is not a PX4 SITL folder (an executable bin/px4 and etc/; PX4_SITL_DIR or --sitl)"
fi
sitl="$(cd "$(dirname "${sitl}")" && pwd)/$(basename "${sitl}")"
if ((check)); then
  echo "${sitl}"
  exit 0
fi
out="${out:-$(mktemp -d /tmp/swarmsweep-sitl.XXXXXX)}"
mkdir -p "${out}"
out="$(cd "${out}" && pwd)"
: > "${out}/urls.txt"

pids=()
stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "${alive}" = 0 ] && break
    sleep 0.3
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}
trap 'stop; exit 130' INT TERM

# PX4 runs its shell commands (px4-param, ...) as links to its own binary found next to it. A copy
# of the build folder without its symbolic links (files holding "px4") has none: make them.
px4_bin_folder() {
  local dir="$1/bin"
  mkdir -p "${dir}"
  for f in "${sitl}"/bin/*; do
    local name
    name="$(basename "$f")"
    if [ "$(head -c 4 "$f" 2>/dev/null)" = "px4" ] || [ "${name}" = px4 ]; then
      ln -sfn "${sitl}/bin/px4" "${dir}/${name}"
    else
      ln -sfn "$f" "${dir}/${name}"
    fi
  done
}

for ((i = first; i < first + count; i++)); do
  dir="${out}/${autopilot}-${i}"
  mkdir -p "${dir}"
  if [ "${autopilot}" = ardupilot ]; then
    cp "${defaults}" "${dir}/defaults.parm"
    for p in "${params[@]}"; do echo "${p%%=*} ${p#*=}" >> "${dir}/defaults.parm"; done
    # SERIAL0 as a TCP server that boots without waiting for its client (tcp:0); -I moves it by 10 per instance.
    (cd "${dir}" && exec "${sitl}" -w --model quad --speedup "${speedup}" --defaults "${dir}/defaults.parm" -I "${i}" \
      --home 50.0,8.0,100,0 --serial0 tcp:0) > "${dir}/sitl.log" 2>&1 &
    url="tcp://127.0.0.1:$((5760 + 10 * i))"
    extra="GCS: tcp://127.0.0.1:$((5762 + 10 * i))"
  else
    px4_bin_folder "${dir}"
    env_params=(PX4_SIM_MODEL=sihsim_quadx PX4_PARAM_SDLOG_MODE=-1)
    for p in "${params[@]}"; do env_params+=("PX4_PARAM_${p}"); done
    (cd "${dir}" && exec env "${env_params[@]}" "${dir}/bin/px4" -i "${i}" -d "${sitl}/etc") > "${dir}/sitl.log" 2>&1 &
    url="udp://:$((14540 + i))"
    extra="GCS: udpout://127.0.0.1:$((18570 + i))"
  fi
  pids+=($!)
  echo "${i} ${url} ${dir}" >> "${out}/urls.txt"
  echo "instance ${i}: --mavlink ${url}   (${extra}; log ${dir}/sitl.log)"
done
echo "sitl.sh: ${count} ${autopilot} SITL instance(s) running; Ctrl-C stops them"

while :; do
  for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null; then
      echo "sitl.sh: a SITL instance (pid $p) exited; stopping the others (logs in ${out})" >&2
      stop
      exit 1
    fi
  done
  sleep 1
done
