#!/usr/bin/env bash
# Removes Fast DDS's stale shared-memory files from /dev/shm: those no live process has open or mapped.
#
# Usage: bash deploy/lib/shm_clean.sh [--dry-run] [--quiet] [--help]
#   --dry-run  list the files it would remove (one path a line), remove nothing
#   --quiet    no summary line (errors are still printed)
#
# Fast DDS files: fast_datasharing_*, fastrtps_*, fastdds_*, sem.fastrtps_*, sem.fastdds_*. Nothing
# else in /dev/shm is touched. A file is in use when a process has it open (/proc/PID/fd) or mapped
# (/proc/PID/maps; named semaphores are mapped files too). Every fd table is read before every map, so
# a segment that is being created (opened, then mapped, then closed) is seen in one or the other.
# A port's mutex (sem.fastrtps_portN_mutex, mapped only while a process opens the port) is in use
# while its port is.
# When some process cannot be inspected (another user's, as non-root; a non-dumpable one; /proc
# mounted with hidepid), only files owned by this user and unmodified for 60 s are removed. Another
# user's files may be in use by a process we cannot see; ours were made by our processes, which we
# do see, and Fast DDS makes them mode 0644: no other non-root user can be writing into them.
# The summary's bytes are the memory the removed files held (allocated blocks, not their sizes).
set -euo pipefail
me="shm_clean.sh"
shm=/dev/shm
blind_min_age_s=60

dry_run=0 quiet=0
for a in "$@"; do
  case "${a}" in
    --dry-run) dry_run=1 ;;
    --quiet) quiet=1 ;;
    -h | --help) sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "${me}: unknown option '${a}' (see --help)" >&2; exit 2 ;;
  esac
done
[ -d "${shm}" ] || { ((quiet)) || echo "${me}: no ${shm}, nothing to clean"; exit 0; }
[ -r /proc/self/maps ] || { echo "${me}: /proc is not mounted, cannot tell which files are in use" >&2; exit 1; }

# 1. The candidates, listed before the processes are inspected: uid, mtime, allocated blocks, path.
declare -a names=() owners=() mtimes=() blocks=()
while IFS=$'\t' read -r -d '' uid mtime nblocks path; do
  names+=("${path}") owners+=("${uid}") mtimes+=("${mtime%.*}") blocks+=("${nblocks}")
done < <(find "${shm}" -mindepth 1 -maxdepth 1 -type f \( -name 'fast_datasharing_*' -o -name 'fastrtps_*' \
           -o -name 'fastdds_*' -o -name 'sem.fastrtps_*' -o -name 'sem.fastdds_*' \) -printf '%U\t%T@\t%b\t%p\0' 2>/dev/null)

# 2. Every path under /dev/shm that a live process has open, then every one it has mapped, into one set.
# A process that cannot be read makes the run "blind"; one that exited meanwhile does not.
declare -A in_use=()
blind=0
errors=""
if ((${#names[@]})); then
  err=$(mktemp)
  trap 'rm -f "${err}"' EXIT
  while IFS= read -r -d '' target; do
    in_use["${target}"]=1
  done < <(find /proc/[0-9]*/fd -mindepth 1 -maxdepth 1 -lname "${shm}/*" -printf '%l\0' 2>"${err}")
  errors+=$(<"${err}")
  while IFS= read -r line; do
    target="${shm}/${line#* "${shm}"/}"
    [[ "${target}" == *" (deleted)" ]] && continue  # an older file of that name, not this one
    in_use["${target}"]=1
  done < <(grep -h -F " ${shm}/" /proc/[0-9]*/maps 2>"${err}" || true)
  errors+=$'\n'$(<"${err}")
  grep -q -e 'Permission denied' -e 'Operation not permitted' <<<"${errors}" && blind=1
fi
if [ "$(id -u)" != 0 ] && grep -qE '^proc /proc proc .*hidepid=([12]|invisible|noaccess)' /proc/mounts 2>/dev/null; then
  blind=1
fi

# 3. Decide, then remove in one go.
me_uid=$(id -u)
now=$(date +%s)
declare -a doomed=()
removed_blocks=0 kept=0 unknown=0
for i in "${!names[@]}"; do
  path="${names[i]}"
  companion="${path}"
  # A port's named mutex is mapped only while a process opens the port: it goes with the port.
  [[ "${path}" == "${shm}/sem."*_mutex ]] && { companion="${path#"${shm}"/sem.}"; companion="${shm}/${companion%_mutex}"; }
  if [ -n "${in_use[${path}]:-}" ] || [ -n "${in_use[${companion}]:-}" ]; then
    kept=$((kept + 1))
  elif ((blind)) && { [ "${owners[i]}" != "${me_uid}" ] || ((now - mtimes[i] < blind_min_age_s)); }; then
    unknown=$((unknown + 1))
  else
    doomed+=("${path}")
    removed_blocks=$((removed_blocks + blocks[i]))
  fi
done

if ((dry_run)); then
  ((${#doomed[@]})) && printf '%s\n' "${doomed[@]}"
  verb="would remove"
else
  ((${#doomed[@]})) && rm -f -- "${doomed[@]}" 2>/dev/null || true
  failed=0
  for path in "${doomed[@]}"; do
    if [ -e "${path}" ]; then
      failed=$((failed + 1))
      removed_blocks=$((removed_blocks - $(stat -c %b "${path}" 2>/dev/null || echo 0)))
    fi
  done
  verb="removed"
fi

if ! ((quiet)); then
  n=${#doomed[@]}
  ((dry_run)) || n=$((n - failed))
  bytes=$((removed_blocks * 512))
  line="${me}: ${verb} ${n} stale Fast DDS files from ${shm} (${bytes} bytes, $((bytes / 1048576)).$(((bytes % 1048576) * 10 / 1048576)) MiB); kept ${kept} in use"
  ((unknown)) && line+="; left ${unknown} of other users or younger than ${blind_min_age_s} s (some processes cannot be inspected)"
  ((${failed:-0})) && line+="; ${failed} could not be removed (permission)"
  echo "${line}"
fi
exit 0
