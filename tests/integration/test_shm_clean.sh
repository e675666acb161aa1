#!/usr/bin/env bash
# test_shm_clean.sh BUILD_DIR
# deploy/lib/shm_clean.sh removes stale Fast DDS files from /dev/shm and nothing else: a file a live
# process holds open, or has mapped with its descriptor closed, stays; files of other names stay;
# --dry-run removes nothing. When it cannot inspect every process (run as nobody), it removes only
# its own user's files older than 60 s. It handles 1000 files quickly. Its own files only
# (fast_datasharing_swarmsweeptest_<pid>_* and the like); the machine's real stale files may go too.
source "$(dirname "$0")/common.sh"
root="$(cd "${here}/../.." && pwd)"
clean="${root}/deploy/lib/shm_clean.sh"
tag="swarmsweeptest_$$"
shm=/dev/shm
holders=()
cleanup() {
  for p in "${holders[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -f "${shm}"/*"${tag}"*
  stop_all
}
trap cleanup EXIT

make_file() {  # make_file PATH [touch -d DATE]: 4 KiB, last modified 5 minutes ago unless given
  head -c 4096 /dev/zero > "$1"
  touch -d "${2:--5 min}" "$1"
}
exists() { [ -e "$1" ]; }

stale=("${shm}/fast_datasharing_${tag}_0.0.1.3" "${shm}/fastrtps_${tag}" "${shm}/fastrtps_${tag}_el"
       "${shm}/fastrtps_port${tag}" "${shm}/sem.fastrtps_port${tag}_mutex" "${shm}/fastdds_${tag}" "${shm}/sem.fastdds_${tag}")
held_fd="${shm}/fast_datasharing_${tag}_held_open"
held_map="${shm}/sem.fastrtps_${tag}_held_mapped"
others=("${shm}/${tag}_not_fast_dds" "${shm}/sem.${tag}_other" "${shm}/fastrtpsX${tag}" "${shm}/my_fastrtps_${tag}")
for f in "${stale[@]}" "${held_fd}" "${held_map}" "${others[@]}"; do make_file "$f"; done

# One file held by an open descriptor, one mapped by a process that closed its descriptor.
sleep 1000 3< "${held_fd}" &
holders+=($!)
"${PYTHON}" -c 'import ctypes, os, sys, time  # not mmap.mmap: it keeps a descriptor of its own
libc = ctypes.CDLL(None)
libc.mmap.restype = ctypes.c_void_p
libc.mmap.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_long]
fd = os.open(sys.argv[1], os.O_RDWR)
if libc.mmap(None, 4096, 3, 1, fd, 0) in (None, ctypes.c_void_p(-1).value): sys.exit("mmap failed")
os.close(fd)
time.sleep(1000)' "${held_map}" &
holders+=($!)
for _ in $(seq 50); do grep -q "${held_map}" "/proc/${holders[1]}/maps" 2>/dev/null && break; sleep 0.1; done
grep -q "${held_map}" "/proc/${holders[1]}/maps" || fail "the mapping process never mapped ${held_map}"
! find "/proc/${holders[1]}/fd" -lname "${held_map}" | grep -q . || fail "the mapping process still has ${held_map} open"

# --dry-run lists exactly the stale ones of ours, and removes nothing.
bash "${clean}" --dry-run > "${OUT}/dry_run.out" || fail "--dry-run failed"
listed=$(grep -F "${tag}" "${OUT}/dry_run.out" | sort)
[ "${listed}" = "$(printf '%s\n' "${stale[@]}" | sort)" ] || fail "--dry-run listed: ${listed}"
grep -q '^shm_clean.sh: would remove [0-9]* stale Fast DDS files' "${OUT}/dry_run.out" || fail "no summary: $(tail -1 "${OUT}/dry_run.out")"
for f in "${stale[@]}" "${held_fd}" "${held_map}" "${others[@]}"; do exists "$f" || fail "--dry-run removed $f"; done
echo "ok   --dry-run lists the stale files and removes nothing"

# The real run.
bash "${clean}" > "${OUT}/run.out" 2>&1 || fail "the cleaner failed: $(cat "${OUT}/run.out")"
[ "$(wc -l < "${OUT}/run.out")" = 1 ] || fail "expected one line, got: $(cat "${OUT}/run.out")"
grep -qE '^shm_clean.sh: removed [0-9]+ stale Fast DDS files from /dev/shm \([0-9]+ bytes, [0-9.]+ MiB\); kept [0-9]+ in use' \
  "${OUT}/run.out" || fail "unexpected summary: $(cat "${OUT}/run.out")"
removed=$(sed -E 's/.*removed ([0-9]+) .*/\1/' "${OUT}/run.out")
kept=$(sed -E 's/.*kept ([0-9]+) in use.*/\1/' "${OUT}/run.out")
((removed >= ${#stale[@]})) || fail "removed only ${removed} files, ${#stale[@]} of them ours"
((kept >= 2)) || fail "kept only ${kept} in use"
for f in "${stale[@]}"; do ! exists "$f" || fail "the stale $f is still there"; done
exists "${held_fd}" || fail "removed ${held_fd}, which a live process has open"
exists "${held_map}" || fail "removed ${held_map}, which a live process has mapped"
for f in "${others[@]}"; do exists "$f" || fail "removed $f, not a Fast DDS file"; done
echo "ok   stale files removed; the open and the mapped one kept; other names untouched ($(cat "${OUT}/run.out"))"

# --quiet says nothing; a bad option is one line and a non-zero exit; files let go of then go.
[ -z "$(bash "${clean}" --quiet 2>&1)" ] || fail "--quiet printed something"
status=0
bash "${clean}" --frobnicate > "${OUT}/bad.out" 2> "${OUT}/bad.err" || status=$?
((status != 0)) || fail "a bad option exited 0"
[ "$(wc -l < "${OUT}/bad.err")" = 1 ] && grep -q "unknown option '--frobnicate'" "${OUT}/bad.err" \
  || fail "a bad option gave: $(cat "${OUT}/bad.err")"
[ ! -s "${OUT}/bad.out" ] || fail "a bad option printed on stdout"
for p in "${holders[@]}"; do kill "$p"; wait "$p" 2>/dev/null || true; done
holders=()
bash "${clean}" --quiet || fail "the cleaner failed"
if exists "${held_fd}" || exists "${held_map}"; then fail "the files let go of were not removed"; fi
echo "ok   --quiet is silent; a bad option is refused in one line; files let go of are removed"

# Unable to inspect every process (as nobody, root's processes are not readable): only its own files
# older than 60 s go.
if [ "$(id -u)" = 0 ] && command -v setpriv > /dev/null && id nobody > /dev/null 2>&1; then
  as_nobody() { setpriv --reuid=nobody --regid=nogroup --clear-groups "$@"; }
  root_stale="${shm}/fastrtps_${tag}_roots"
  own_stale="${shm}/fastrtps_${tag}_nobodys_old"
  own_young="${shm}/fastrtps_${tag}_nobodys_young"
  make_file "${root_stale}"
  as_nobody bash -c "head -c 4096 /dev/zero > '${own_stale}' && touch -d '-5 min' '${own_stale}' && head -c 4096 /dev/zero > '${own_young}'" \
    || fail "cannot make files as nobody"
  as_nobody bash "${clean}" > "${OUT}/blind.out" 2>&1 || fail "the cleaner failed as nobody: $(cat "${OUT}/blind.out")"
  grep -q 'some processes cannot be inspected' "${OUT}/blind.out" || fail "as nobody it did not say it is blind: $(cat "${OUT}/blind.out")"
  ! exists "${own_stale}" || fail "as nobody it kept its own stale file"
  exists "${own_young}" || fail "as nobody it removed its own file younger than 60 s"
  exists "${root_stale}" || fail "as nobody it removed root's file"
  echo "ok   unable to inspect root's processes, it removes only its own files older than 60 s ($(cat "${OUT}/blind.out"))"
else
  echo "--   (not root, or no setpriv: the check as another user is skipped)"
fi

# 1000 files: well under a second (it reads every process's fds and maps once, not once per file).
for i in $(seq 1000); do : > "${shm}/fast_datasharing_${tag}_many_${i}"; done
touch -d '-5 min' "${shm}/fast_datasharing_${tag}_many_"*
start=$(date +%s%N)
bash "${clean}" > "${OUT}/many.out" || fail "the cleaner failed on 1000 files"
ms=$((($(date +%s%N) - start) / 1000000))
! compgen -G "${shm}/*${tag}_many_*" > /dev/null || fail "some of the 1000 stale files are still there"
((ms < 1000)) || fail "1000 files took ${ms} ms"
echo "ok   1000 stale files removed in ${ms} ms ($(cat "${OUT}/many.out"))"
echo "PASS"
