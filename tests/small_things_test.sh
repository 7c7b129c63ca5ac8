#!/usr/bin/env bash
# The small things a user hits: `sweep --dry-run` prints the plan (cases, engines,
# controllers, samples, an estimated time from a calibration run per engine) and writes
# nothing, also with --out; --json gives one object; a bad spec is still exit 2.
# Usage: small_things_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
export HOPSLOPE_PYTHON=/bin/true

cat > "$tmp/spec.json" <<JSON
{"name": "dry", "scenario": "slope30", "set": {"duration_s": 0.05},
 "engines": ["core"], "controls": ["both", "none"], "axes": [{"key": "slope_deg", "values": [10, 20, 30]}]}
JSON
cd "$tmp" || exit 1
"$bin" sweep "$tmp/spec.json" --dry-run --out "$tmp/would" > "$tmp/dry.txt" 2> "$tmp/dry.err"
check "sweep --dry-run exits 0 (got $?)" test $? -eq 0 || cat "$tmp/dry.err"
check "... writes nothing: no --out folder" test ! -e "$tmp/would"
check "... writes nothing: the working folder holds only the test's files" \
  test "$(ls -A "$tmp" | sort | tr '\n' ' ')" = "dry.err dry.txt spec.json "
check "... names 6 cases" grep -q '^  cases        6 (6 distinct)' "$tmp/dry.txt"
check "... names the engine with its cases and samples" grep -Eq '^    core +6 cases +60000 samples' "$tmp/dry.txt"
check "... names the controllers" grep -q '^  controllers  paper' "$tmp/dry.txt"
check "... gives an estimated time" grep -Eq '^  estimated    [0-9.e+-]+ s wall' "$tmp/dry.txt"
"$bin" sweep "$tmp/spec.json" --dry-run --json --jobs 2 > "$tmp/dry.json" 2> /dev/null
check "sweep --dry-run --json: one object with the plan and an estimate" $py -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['cases'] == 6 and j['distinct_cases'] == 6 and j['samples'] == 60000 and j['jobs'] == 2, j
assert j['engines']['core']['cases'] == 6 and j['engines']['core']['calibration_steps_per_s'] > 0, j
assert j['estimated_wall_s'] > 0 and j['controllers'] == ['paper'], j" "$tmp/dry.json"
"$bin" sweep "$tmp/spec.json" --dry-run --shard 2/3 --json > "$tmp/dry2.json" 2> /dev/null
check "sweep --dry-run --shard 2/3: this shard's 2 cases" $py -c "
import json, sys
j = json.load(open(sys.argv[1])); assert j['shard_cases'] == 2 and j['shard'] == '2/3', j" "$tmp/dry2.json"
printf '{"name": "dry", "engines": ["core"], "axes": [{"key": "slope_dg", "values": [1]}]}' > "$tmp/bad.json"
"$bin" sweep "$tmp/bad.json" --dry-run > /dev/null 2> "$tmp/bad.err"
check "sweep --dry-run of a bad spec: exit 2, one line (got $?)" test $? -eq 2 -a "$(wc -l < "$tmp/bad.err")" -eq 1

# bench --quick --repeat 3: a short first look with the spread of the three timings.
"$bin" bench --quick --engines core --repeat 3 --out "$tmp/bench" > "$tmp/bench.txt" 2> "$tmp/bench.err"
check "bench --quick --repeat 3 exits 0 (got $?)" test $? -eq 0 || cat "$tmp/bench.err"
check "... says it is --quick, with 0.5 s runs" grep -q '0.5 s runs (--quick: a first look)' "$tmp/bench.txt"
check "... prints the spread" grep -q 'min / median / max steps/s' "$tmp/bench.txt"
check "throughput.csv: provenance lines, then min <= median <= max and 3 repeats in every row" $py -c "
import csv, sys
lines = open(sys.argv[1], newline='').readlines()
assert lines[0] == '# schema: hopslope-bench-throughput-1\\n', lines[0]
rows = list(csv.DictReader(l for l in lines if not l.startswith('#')))
assert rows, 'no rows'
for r in rows:
    lo, med, hi, best = (float(r[k]) for k in ('steps_per_s_min', 'steps_per_s_median', 'steps_per_s_max', 'steps_per_s'))
    assert 0 < lo <= med <= hi and best == hi and r['repeats'] == '3', r" "$tmp/bench/throughput.csv"
check "machine.csv opens with its provenance" test "$(head -1 "$tmp/bench/machine.csv")" = "# schema: hopslope-bench-machine-1"

echo "small_things: $pass passed, $fail failed"
test "$fail" -eq 0
