#!/usr/bin/env bash
# A standard output that does not take the output: exit 1 and a message that names the
# real error (never "failed: Success", which is what errno said once later calls had
# overwritten it), and with --out the order the README gives: a stdout known not to take
# the output (/dev/full, a pipe whose reader is gone) fails the command before it runs, so
# nothing is published; one that fails only when written (a file on a full file system)
# fails after the folder was published, and the message says so. Without --out, a pipe
# whose reader went away (before the run or in the middle of the output) exits 141 in
# silence, as `hopslope run --json | head -1` should.
# The full file system is a small tmpfs in a private mount namespace (unshare -rm); where
# user namespaces are not allowed, those checks are skipped with a line saying so.
# Usage: stdout_failure_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
short="--set duration_s=0.01"

no_success() {  # the message never ends in the errno-0 text
  ! grep -q "Success" "$1"
}

# ---- /dev/full: ENOSPC, known before the command runs. ----
for cmd in "run $short --json" "run $short" "compare --engines core --tilts 0 $short --json" "params" "engines" \
           "sweep-spec"; do
  args=$cmd
  if [ "$cmd" = sweep-spec ]; then
    printf '{"name": "s", "set": {"duration_s": 0.01}, "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10]}]}' > "$tmp/spec.json"
    args="sweep $tmp/spec.json --json"
  fi
  # shellcheck disable=SC2086
  "$bin" $args > /dev/full 2> "$tmp/stderr"
  rc=$?
  check "$cmd > /dev/full: exit 1 (got $rc)" test $rc -eq 1
  check "$cmd > /dev/full: names ENOSPC" grep -q "writing standard output failed: No space left on device" "$tmp/stderr"
  check "$cmd > /dev/full: never 'Success'" no_success "$tmp/stderr"
  check "$cmd > /dev/full: one line" test "$(wc -l < "$tmp/stderr")" -eq 1
done

# ---- With --out: /dev/full is known before the run, so nothing is published. ----
"$bin" run $short --json --no-plots --out "$tmp/devfull/res" > /dev/full 2> "$tmp/stderr"
rc=$?
check "run --out > /dev/full: exit 1 (got $rc)" test $rc -eq 1
check "run --out > /dev/full: says it was known before the command ran" \
  grep -q "No space left on device (known before the command ran); nothing run" "$tmp/stderr"
check "run --out > /dev/full: nothing published" test ! -e "$tmp/devfull"
printf '{"name": "s", "set": {"duration_s": 0.01}, "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10]}]}' > "$tmp/spec.json"
"$bin" sweep "$tmp/spec.json" --json --no-plots --out "$tmp/devfull_sw" > /dev/full 2> "$tmp/stderr"
check "sweep --out > /dev/full: exit 1, nothing written" test $? -eq 1 -a ! -e "$tmp/devfull_sw"

# ---- A pipe whose reader is gone: EPIPE, known before the command runs. ----
mkfifo "$tmp/pipe"
# The reader opens the FIFO and exits at once; the writer's open waits for it, so by the
# time hopslope runs, its stdout is a pipe with no reader.
( exec 3< "$tmp/pipe"; exec 3<&- ) &
reader=$!
{ wait $reader; "$bin" run $short --json --no-plots --out "$tmp/epipe/res" 2> "$tmp/stderr"; echo $? > "$tmp/rc"; } > "$tmp/pipe"
rc=$(cat "$tmp/rc")
check "run --out into a pipe with no reader: exit 1 (got $rc)" test "$rc" -eq 1
check "... names EPIPE" grep -q "writing standard output failed: Broken pipe" "$tmp/stderr"
check "... never 'Success'" no_success "$tmp/stderr"
check "... nothing published" test ! -e "$tmp/epipe"

# ---- Without --out the same pipe is the reader's choice, not an error: exit 141 (as a filter
# killed by SIGPIPE), no message, nothing run. ----
for cmd in "run $short --json" "run $short" "params" "engines" "controllers" \
           "compare --engines core --tilts 0 $short --json"; do
  ( exec 3< "$tmp/pipe"; exec 3<&- ) &
  reader=$!
  # shellcheck disable=SC2086
  { wait $reader; "$bin" $cmd 2> "$tmp/stderr"; echo $? > "$tmp/rc"; } > "$tmp/pipe"
  rc=$(cat "$tmp/rc")
  check "$cmd into a pipe with no reader, no --out: exit 141 (got $rc)" test "$rc" -eq 141
  check "... silent" test ! -s "$tmp/stderr"
done
# The reader leaves in the middle (head -c 1 of more than a pipe buffer's 64 KiB: 64 runs'
# JSON, about 88 KB): the same.
"$bin" compare --engines core --tilts 0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0,1.1,1.2,1.3,1.4,1.5 $short --json 2> "$tmp/stderr" |
  head -c 1 > /dev/null
rc=${PIPESTATUS[0]}
check "compare --json | head -c 1 (reader leaves mid-output): exit 141 (got $rc)" test "$rc" -eq 141
check "... silent" test ! -s "$tmp/stderr"

# ---- A file on a full file system: the failure is met only when written, after the
# folder was published; the message names ENOSPC and says the folder was published. ----
if unshare -rm true 2> /dev/null; then
  mkdir -p "$tmp/full"
  # In the namespace: a 64 KiB tmpfs filled up, stdout a file on it.
  full() {  # full CMD...: CMD with its stdout a file on a full tmpfs (tmp/full)
    unshare -rm sh -c 'mount -t tmpfs -o size=64k tmpfs "$0" && { cat /dev/zero > "$0/filler" 2> /dev/null; : > "$0/stdout"; } &&
      exec "$@" > "$0/stdout"' "$tmp/full" "$@"
  }
  full "$bin" run $short --json 2> "$tmp/stderr"
  rc=$?
  check "run --json into a file on a full disk: exit 1 (got $rc)" test $rc -eq 1
  check "... names ENOSPC" grep -q "writing standard output failed: No space left on device" "$tmp/stderr"
  check "... never 'Success'" no_success "$tmp/stderr"
  check "... one line" test "$(wc -l < "$tmp/stderr")" -eq 1
  full "$bin" run $short --json --no-plots --out "$tmp/late/res" 2> "$tmp/stderr"
  rc=$?
  check "run --json --out, stdout a file on a full disk: exit 1 (got $rc)" test $rc -eq 1
  check "... names ENOSPC and says the folder was published whole before" \
    grep -q "writing standard output failed: No space left on device (the --out folder was published whole before)" "$tmp/stderr"
  check "... never 'Success'" no_success "$tmp/stderr"
  check "... the folder is published whole" $py -c "
import json, os, sys
d = sys.argv[1]
assert set(os.listdir(d)) == {'run.json', 'trajectory.csv', '.hopslope-result'}, os.listdir(d)
json.load(open(d + '/run.json'))" "$tmp/late/res"
else
  echo "SKIP: stdout on a full file system: no user namespaces here (unshare -rm failed)"
fi

echo "stdout_failure: $pass passed, $fail failed"
test "$fail" -eq 0
