#!/usr/bin/env bash
# A destination that fills up: `sweep --out` and `run --out` into small tmpfs file systems
# (64 KiB filled up, then 4 KiB to 64 KiB, so that the disk fills at each step: the
# manifest, the record log, the results/ folder, the run's files). Every outcome is exit 0
# with a complete result, or exit 1 with one "hopslope:" line naming ENOSPC and no
# half-written result: no results/ folder unless complete, no temporary folder or lock,
# no sweep folder holding no record (what a full disk left before: an empty folder), and a
# sweep folder that is left holds its manifest and records only, from which --resume, once
# there is room again, gives the bytes of an uninterrupted sweep.
# The file systems are tmpfs mounts in a private mount namespace: the script runs itself
# again under `unshare -rm` (user namespaces, no privileges needed). Where that is refused it
# exits 77 (ctest SKIP_RETURN_CODE) with a line saying why.
# Usage: full_disk_test.sh path/to/hopslope
set -u
bin=$1
if [ "${HOPSLOPE_FULL_DISK_NS:-}" != 1 ]; then
  if ! unshare -rm true 2> /dev/null; then
    echo "SKIP: full_disk: no private mount namespace here (unshare -rm failed: user namespaces not allowed)"
    exit 77
  fi
  HOPSLOPE_FULL_DISK_NS=1 exec unshare -rm bash "$0" "$@"
fi
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
mnt="$tmp/fs"
mkdir -p "$mnt"
trap 'umount "$mnt" 2> /dev/null; rm -rf "$tmp"' EXIT

cat > "$tmp/spec.json" <<JSON
{"name": "fd", "scenario": "slope30", "set": {"duration_s": 0.01},
 "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10, 20, 30]}]}
JSON
"$bin" sweep "$tmp/spec.json" --no-plots --jobs 2 --out "$tmp/ref" > /dev/null 2>&1
check "reference sweep: exit 0" test $? -eq 0

enospc_line() {  # FILE: exactly one "hopslope:" line, naming ENOSPC
  test "$(grep -c '^hopslope' "$1")" -eq 1 && grep -q '^hopslope: .*No space left on device' "$1"
}
no_leftovers() {  # DIR: no temporary folder or lock anywhere under DIR
  test "$(find "$1" -name '*hopslope-new*' -o -name '*hopslope-lock*' -o -name '*hopslope-old*' -o -name '*.tmp' | wc -l)" -eq 0
}
sweep_folder_ok() {  # DIR: absent, or a complete sweep, or its manifest and >= 1 record and nothing else
  local d=$1
  [ -e "$d" ] || return 0
  [ -d "$d/results" ] && { cmp -s "$d/results/results.csv" "$tmp/ref/results/results.csv" || return 1; return 0; }
  [ -s "$d/sweep.json" ] || return 1
  [ "$(ls -A "$d" | grep -vcx 'sweep.json\|records-1-of-1.jsonl')" -eq 0 ] || return 1
  grep -q '^{"check":' "$d/records-1-of-1.jsonl"
}

# ---- A full disk: nothing at all is left (the folder and its missing parents too). ----
mount -t tmpfs -o size=64k tmpfs "$mnt"
cat /dev/zero > "$mnt/filler" 2> /dev/null
"$bin" sweep "$tmp/spec.json" --no-plots --out "$mnt/a/b/sw" > /dev/null 2> "$tmp/stderr"
rc=$?
check "full disk: sweep exits 1 (got $rc)" test $rc -eq 1
check "full disk: sweep: one line naming ENOSPC" enospc_line "$tmp/stderr" || cat "$tmp/stderr"
check "full disk: sweep: no folder left (nor its parents)" test "$(ls -A "$mnt")" = filler
"$bin" run --set duration_s=0.01 --no-plots --out "$mnt/a/r" > /dev/null 2> "$tmp/stderr"
rc=$?
check "full disk: run exits 1 (got $rc)" test $rc -eq 1
check "full disk: run: one line naming ENOSPC" enospc_line "$tmp/stderr" || cat "$tmp/stderr"
check "full disk: run: nothing left" test "$(ls -A "$mnt")" = filler
umount "$mnt"

# ---- A disk that fills up on the way, at each step; then room again and --resume. ----
outcomes=""
for kb in 4 8 12 16 20 24 28 32 36 40 48 56 64; do
  mount -t tmpfs -o size=${kb}k tmpfs "$mnt"
  "$bin" sweep "$tmp/spec.json" --no-plots --jobs 2 --out "$mnt/sw" > /dev/null 2> "$tmp/stderr"
  rc=$?
  outcomes="$outcomes $kb:$rc"
  if [ $rc -eq 0 ]; then
    check "${kb} KiB: sweep exit 0: the complete results" cmp -s "$mnt/sw/results/results.csv" "$tmp/ref/results/results.csv"
  else
    check "${kb} KiB: sweep exits 1 (got $rc)" test $rc -eq 1
    check "${kb} KiB: sweep: one line naming ENOSPC" enospc_line "$tmp/stderr" || cat "$tmp/stderr"
    check "${kb} KiB: sweep: no results/ folder" test ! -e "$mnt/sw/results"
    check "${kb} KiB: sweep: no folder, or its manifest and records only (at least one)" sweep_folder_ok "$mnt/sw" ||
      ls -la "$mnt/sw"
  fi
  check "${kb} KiB: sweep: no temporary folder or lock" no_leftovers "$mnt"
  # Room again: --resume (or a new sweep, where nothing was left) completes, bitwise equal.
  mount -o remount,size=1m "$mnt"
  if [ -e "$mnt/sw/sweep.json" ]; then resume=--resume; else resume=; fi
  "$bin" sweep "$tmp/spec.json" --no-plots --jobs 2 --out "$mnt/sw" $resume > /dev/null 2> "$tmp/stderr"
  check "${kb} KiB then room: exit 0" test $? -eq 0 || cat "$tmp/stderr"
  check "${kb} KiB then room: results.csv and results.jsonl equal an uninterrupted sweep's" \
    sh -c "cmp -s '$mnt/sw/results/results.csv' '$tmp/ref/results/results.csv' && cmp -s '$mnt/sw/results/results.jsonl' '$tmp/ref/results/results.jsonl'"
  umount "$mnt"

  mount -t tmpfs -o size=${kb}k tmpfs "$mnt"
  "$bin" run --set duration_s=0.01 --no-plots --out "$mnt/r" > /dev/null 2> "$tmp/stderr"
  rc=$?
  outcomes="$outcomes/run:$rc"
  if [ $rc -eq 0 ]; then
    check "${kb} KiB: run exit 0: a complete result" test -s "$mnt/r/run.json" -a -e "$mnt/r/.hopslope-result"
  else
    check "${kb} KiB: run exits 1 (got $rc)" test $rc -eq 1
    check "${kb} KiB: run: one line naming ENOSPC" enospc_line "$tmp/stderr" || cat "$tmp/stderr"
    check "${kb} KiB: run: nothing left" test -z "$(ls -A "$mnt")"
  fi
  umount "$mnt"
done
echo "outcomes (KiB:sweep exit/run:exit):$outcomes"
# The sizes must meet the disk filling at several steps, or the loop tests nothing.
check "some sizes fail and some complete" sh -c "echo '$outcomes' | grep -q ':1' && echo '$outcomes' | grep -q ' [0-9]*:0'"

echo "full_disk: $pass passed, $fail failed"
test "$fail" -eq 0
