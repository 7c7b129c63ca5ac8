#!/usr/bin/env bash
# Case isolation (docs/sweeps.md, "Isolation"): plugins that segfault, abort, exit(0) or
# hang in step() in one case of ten (tests/plugins/broken_plugin.cpp: slope_deg in
# [4.5, 5.5)) cost that case, not the sweep; run and compare report the status in one line
# with exit 1; a hang is timed_out after --case-timeout; SIGINT stops a hung sweep or run
# within 1 s, its worker included; isolation changes no result of a built-in engine.
# Usage: isolation_test.sh path/to/hopslope TEST_PLUGIN_DIR
set -u
bin=$1
dir=$2
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
# In the sanitizer build, ASan's own SIGSEGV handler would turn the plugin's segfault into a
# report and exit status 1, and LeakSanitizer would give exit(0) in step() another status:
# the test is about what the worker's death looks like, so both are left to the kernel.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}handle_segv=0:detect_leaks=0"

spec() {  # spec ENGINE FILE: ten cases, slope 0..9 degrees, 0.02 s each
  cat > "$2" <<JSON
{"name": "ten_$1", "scenario": "slope30", "set": {"duration_s": 0.02},
 "engines": ["$1"], "axes": [{"key": "slope_deg", "lin": {"from": 0, "to": 9, "count": 10}}]}
JSON
}
statuses() {  # statuses RESULTS_CSV: "status count" lines
  "$py" -c "
import csv, sys, collections
c = collections.Counter(r['status'] for r in csv.DictReader(l for l in open(sys.argv[1]) if l[0] != '#'))
print(' '.join(f'{k}={v}' for k, v in sorted(c.items())))" "$1"
}

# A segfault in one case of ten: 9 records of the healthy cases, 1 crashed, exit 0.
spec segv "$tmp/segv.json"
"$bin" sweep "$tmp/segv.json" --plugin "$dir/libhopslope_segv_step.so" --out "$tmp/s1" --jobs 2 --no-plots \
  > "$tmp/s1.txt" 2> "$tmp/s1.err"
check "segfaulting plugin: the sweep exits 0 (got $?)" test $? -eq 0 || cat "$tmp/s1.err"
got=$(statuses "$tmp/s1/results/results.csv")
check "segfaulting plugin: 9 ok and 1 crashed records (got $got)" test "$got" = "crashed=1 ok=9"
check "the crashed record names the signal" grep -q '"signal":11,"status":"crashed"' "$tmp/s1/records-1-of-1.jsonl"
check "the crashed case is slope 5" "$py" -c "
import csv, sys
r = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if l[0] != '#') if r['status'] == 'crashed']
assert len(r) == 1 and float(r[0]['slope_deg']) == 5, r" "$tmp/s1/results/results.csv"
# Interrupted after 3 records (the log cut to them), then --resume: the same bytes.
spec segv "$tmp/segv.json"
"$bin" sweep "$tmp/segv.json" --plugin "$dir/libhopslope_segv_step.so" --out "$tmp/s2" --jobs 1 --no-plots \
  > /dev/null 2>&1
head -n 3 "$tmp/s2/records-1-of-1.jsonl" > "$tmp/r3" && cat "$tmp/r3" > "$tmp/s2/records-1-of-1.jsonl"
rm -rf "$tmp/s2/results"
"$bin" sweep "$tmp/segv.json" --plugin "$dir/libhopslope_segv_step.so" --out "$tmp/s2" --resume --jobs 2 --no-plots \
  > /dev/null 2> "$tmp/s2.err"
check "--resume after 3 records exits 0" test $? -eq 0 || cat "$tmp/s2.err"
check "... and runs the 7 others" grep -q "7 to run" "$tmp/s2.err"
check "... results.csv byte-identical to the uninterrupted sweep" cmp -s "$tmp/s1/results/results.csv" "$tmp/s2/results/results.csv"
check "... results.jsonl byte-identical" cmp -s "$tmp/s1/results/results.jsonl" "$tmp/s2/results/results.jsonl"

# abort() and exit(0) in step(): the sweep exits 0 with 9 ok records and the one case
# recorded with its status and the signal or exit status.
misbehaving_sweep() {  # misbehaving_sweep ENGINE WHAT EXPECTED_STATUSES RECORD_FIELD
  local out="$tmp/sweep_$1"
  spec "$1" "$tmp/$1.json"
  "$bin" sweep "$tmp/$1.json" --plugin "$dir/libhopslope_$1_step.so" --out "$out" --no-plots > /dev/null 2>&1
  check "$2 plugin: exit 0" test $? -eq 0
  got=$(statuses "$out/results/results.csv")
  check "$2 plugin: $3 (got $got)" test "$got" = "$3"
  check "... $4 recorded" grep -q "$4" "$out/records-1-of-1.jsonl"
}
misbehaving_sweep abort aborting "crashed=1 ok=9" '"signal":6'
misbehaving_sweep exit0 "exit(0)" "exited=1 ok=9" '"exit_status":0'

# A hang: timed_out after --case-timeout 1, the sweep goes on.
spec hang "$tmp/hang.json"
t0=$(date +%s.%N)
"$bin" sweep "$tmp/hang.json" --plugin "$dir/libhopslope_hang_step.so" --out "$tmp/h" --case-timeout 1 --jobs 2 \
  --no-plots > /dev/null 2> "$tmp/h.err"
rc=$?
t1=$(date +%s.%N)
check "hanging plugin with --case-timeout 1: exit 0 (got $rc)" test $rc -eq 0 || cat "$tmp/h.err"
got=$(statuses "$tmp/h/results/results.csv")
check "hanging plugin: 9 ok, 1 timed_out (got $got)" test "$got" = "ok=9 timed_out=1"
check "... within 1 to 5 s ($t0 .. $t1)" "$py" -c "import sys; d = float(sys.argv[2]) - float(sys.argv[1]); assert 1 <= d < 5, d" "$t0" "$t1"
check "... the limit is in the record" grep -q '"case_timeout_s":1' "$tmp/h/records-1-of-1.jsonl"

# SIGINT stops a sweep whose worker hangs (default limit: minutes) within 1 s, worker included.
sigint_within_1s() {  # sigint_within_1s NAME RC_FILE COMMAND...
  local name=$1 err=$2; shift 2
  "$@" > /dev/null 2> "$err" &
  local pid=$!
  sleep 2
  local workers
  workers=$(ps -o pid= --ppid "$pid" | tr -d ' ')
  local s0
  s0=$(date +%s.%N)
  kill -INT "$pid"
  wait "$pid"
  local rc=$?
  local s1
  s1=$(date +%s.%N)
  check "$name: SIGINT exits 130 (got $rc)" test $rc -eq 130
  check "$name: ... within 1 s" "$py" -c "import sys; d = float(sys.argv[2]) - float(sys.argv[1]); assert d < 1, d" "$s0" "$s1"
  check "$name: a worker was running (got '$workers')" test -n "$workers"
  local w alive=0
  for w in $workers; do kill -0 "$w" 2> /dev/null && alive=1; done
  check "$name: ... and is gone" test $alive -eq 0
}
sigint_within_1s "hung sweep" "$tmp/hi.err" "$bin" sweep "$tmp/hang.json" --plugin "$dir/libhopslope_hang_step.so" \
  --out "$tmp/hi" --jobs 1 --no-plots
check "hung sweep: the finished cases stay recorded" test -s "$tmp/hi/records-1-of-1.jsonl"
sigint_within_1s "hung run" "$tmp/ri.err" "$bin" run --plugin "$dir/libhopslope_hang_step.so" --engine hang \
  --set slope_deg=5 --json
check "hung run: one line" test "$(wc -l < "$tmp/ri.err")" -eq 1

# run and compare: the status in one line, exit 1, nothing on stdout, nothing written.
one_line_exit1() {  # one_line_exit1 NAME PATTERN COMMAND...
  local name=$1 pat=$2; shift 2
  "$@" > "$tmp/o.txt" 2> "$tmp/o.err"
  local rc=$?
  check "$name: exit 1 (got $rc)" test $rc -eq 1
  check "$name: one line on stderr" test "$(wc -l < "$tmp/o.err")" -eq 1
  check "$name: it says '$pat'" grep -q -- "$pat" "$tmp/o.err" || cat "$tmp/o.err"
  check "$name: nothing on stdout" test ! -s "$tmp/o.txt"
}
one_line_exit1 "run, segfault" "crashed (signal 11" "$bin" run --plugin "$dir/libhopslope_segv_step.so" \
  --engine segv --set slope_deg=5 --set duration_s=0.02 --json
one_line_exit1 "run, abort" "crashed (signal 6" "$bin" run --plugin "$dir/libhopslope_abort_step.so" \
  --engine abort --set slope_deg=5 --set duration_s=0.02
one_line_exit1 "run --json, exit(0)" "exited (status 0)" "$bin" run --plugin "$dir/libhopslope_exit0_step.so" \
  --engine exit0 --set slope_deg=5 --set duration_s=0.02 --json
one_line_exit1 "run --out, segfault" "crashed" "$bin" run --plugin "$dir/libhopslope_segv_step.so" \
  --engine segv --set slope_deg=5 --set duration_s=0.02 --out "$tmp/run_out" --no-plots
check "run --out, segfault: no folder" test ! -e "$tmp/run_out"
one_line_exit1 "run, hang, --case-timeout 1" "timed_out" "$bin" run --plugin "$dir/libhopslope_hang_step.so" \
  --engine hang --set slope_deg=5 --case-timeout 1
# compare records a run whose worker crashed as a sweep records a case: that row's status
# crashed, every other row made, exit 1, one line naming the runs (the segv engine crashes in
# every run at slope 5 degrees; core's runs are healthy).
for jobs in 1 2; do
  "$bin" compare --plugin "$dir/libhopslope_segv_step.so" --engines core,segv --set slope_deg=5 --set duration_s=0.02 \
    --tilts 0 --jobs $jobs --json > "$tmp/cmp.json" 2> "$tmp/cmp.err"
  rc=$?
  check "compare --jobs $jobs, segfault: exit 1 (got $rc)" test $rc -eq 1
  check "compare --jobs $jobs, segfault: one line on stderr" test "$(wc -l < "$tmp/cmp.err")" -eq 1
  check "compare --jobs $jobs, segfault: it names the runs and the signal" \
    grep -q "^hopslope: compare: runs 'segv none a0=0.006' crashed (signal 11, Segmentation fault), .*'segv none a0=0' crashed (signal 11.*printed with status crashed for those rows" "$tmp/cmp.err" || cat "$tmp/cmp.err"
  check "compare --jobs $jobs, segfault: core's rows ok and made, segv's rows crashed" "$py" -c "
import json, sys
rows = json.load(open(sys.argv[1]))
core = [r for r in rows if r['engine'] == 'core']
segv = [r for r in rows if r['engine'] == 'segv']
assert len(core) == 4 and len(segv) == 4, (len(core), len(segv))
assert all(r['status'] == 'ok' and r['steps'] == 4000 for r in core), core
assert all(r['status'] == 'crashed' and r['drift_m'] is None and 'signal 11' in r['status_reason'] for r in segv), segv" "$tmp/cmp.json"
done
# The healthy rows equal those of a compare of core alone.
"$bin" compare --engines core --set slope_deg=5 --set duration_s=0.02 --tilts 0 --json > "$tmp/cmp_core.json" 2> /dev/null
check "compare, segfault: core's rows equal a compare of core alone" "$py" -c "
import json, sys
a = [r for r in json.load(open(sys.argv[1])) if r['engine'] == 'core']
b = json.load(open(sys.argv[2]))
for j in a + b:
    j.pop('wall_s', None); j.pop('steps_per_s', None)
assert a == b" "$tmp/cmp.json" "$tmp/cmp_core.json"
"$bin" compare --plugin "$dir/libhopslope_segv_step.so" --engines core,segv --set slope_deg=5 --set duration_s=0.02 \
  --tilts 0 --no-plots --out "$tmp/cmp_out" > /dev/null 2> "$tmp/cmp.err"
check "compare --out, segfault: exit 1" test $? -eq 1
check "compare --out, segfault: the line says it was published" grep -q "published with status crashed for those rows" "$tmp/cmp.err"
check "compare --out, segfault: published whole, with the crashed rows" "$py" -c "
import csv, json, os, sys
d = sys.argv[1]
assert os.path.exists(d + '/.hopslope-result')
st = sorted((r['engine'], r['status']) for r in csv.DictReader(l for l in open(d + '/summary.csv') if l[0] != '#'))
assert st == [('core', 'ok')] * 4 + [('segv', 'crashed')] * 4, st" "$tmp/cmp_out"
# paper keeps the whole-command report: one line, exit 1, nothing printed or written.
one_line_exit1 "paper, segfault" "crashed (signal 11" "$bin" paper --plugin "$dir/libhopslope_segv_step.so" \
  --engine segv --set slope_deg=5 --set duration_s=0.02 --tilts 0 --jobs 1 --json

# A healthy plugin case gives the same bytes isolated and not.
"$bin" run --plugin "$dir/libhopslope_segv_step.so" --engine segv --set duration_s=0.02 --json > "$tmp/iso.json" 2> /dev/null
check "healthy plugin case, isolated: exit 0" test $? -eq 0
"$bin" run --plugin "$dir/libhopslope_segv_step.so" --engine segv --set duration_s=0.02 --json --isolate none \
  > "$tmp/noiso.json" 2> /dev/null
check "... equals the run in process" "$py" -c "
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for j in (a, b):
    j.pop('wall_s', None); j.pop('steps_per_s', None)
assert a == b" "$tmp/iso.json" "$tmp/noiso.json"

# Built-in engines: --isolate all gives results byte-identical to the default (in process).
cat > "$tmp/builtin.json" <<JSON
{"name": "iso_builtin", "scenario": "slope30", "set": {"duration_s": 0.05},
 "engines": ["core", "ode"], "controls": ["none", "both"],
 "axes": [{"key": "slope_deg", "values": [10, 30]}]}
JSON
"$bin" sweep "$tmp/builtin.json" --out "$tmp/b0" --jobs 2 --no-plots > /dev/null 2>&1
check "built-in sweep, default: exit 0" test $? -eq 0
"$bin" sweep "$tmp/builtin.json" --out "$tmp/b1" --jobs 2 --no-plots --isolate all > /dev/null 2>&1
check "built-in sweep, --isolate all: exit 0" test $? -eq 0
check "... results.jsonl byte-identical" cmp -s "$tmp/b0/results/results.jsonl" "$tmp/b1/results/results.jsonl"
check "... results.csv byte-identical" cmp -s "$tmp/b0/results/results.csv" "$tmp/b1/results/results.csv"

# Bad values of the new options: one line, exit 2.
for bad in "--isolate some" "--case-timeout -1" "--case-timeout nan" "--case-timeout 1e400"; do
  # shellcheck disable=SC2086
  "$bin" sweep "$tmp/builtin.json" $bad > /dev/null 2> "$tmp/bad.err"
  check "sweep $bad: exit 2" test $? -eq 2
  check "sweep $bad: one line" test "$(wc -l < "$tmp/bad.err")" -eq 1
done

echo "isolation: $pass passed, $fail failed"
test "$fail" -eq 0
