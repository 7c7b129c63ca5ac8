#!/usr/bin/env bash
# hopslope sweep as a user meets it: bad specs (exit 2, one line naming what is wrong,
# nothing written); GNU parallel running 4 shards whose merge equals the unsharded run byte
# for byte; kill -9 at a random point and --resume, for 1, 2 and 4 shards and --jobs 1 and
# 2, merging to the same bytes; merge reporting missing and duplicate cases.
# Usage: sweep_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"

# A small sweep: 16 short cases (core, and ODE when it is built: one rigid case per worker).
engines=core
"$bin" engines | grep -q '^ode ' && engines='core", "ode'
cat > "$tmp/small.json" <<SPEC
// A small sweep for the tests.
{
  "name": "small",
  "engines": ["$engines"],
  "controls": ["none", "both"],
  "set": {"duration_s": 0.45, "dt_s": 2e-5},
  "axes": [
    {"key": "slope_deg", "values": [20, 30]},
    {"key": "tilt_deg", "log": {"from": 0.006, "to": 2, "count": 2}}
  ]
}
SPEC

# --help is complete.
"$bin" sweep --help > "$tmp/help.txt" 2>&1
check "sweep --help exits 0" test $? -eq 0
for opt in --engines --jobs --shard --out --resume --json --yes --no-plots --x --y merge plot; do
  check "sweep --help lists $opt" grep -q -- "$opt" "$tmp/help.txt"
done
"$bin" sweep merge --help > /dev/null 2>&1
check "sweep merge --help exits 0" test $? -eq 0

# ---- Bad specs. ----
bad_spec() {  # bad_spec NAME EXPECTED_WORD [extra args]; the spec is in $tmp/bad.json
  local name=$1 word=$2; shift 2
  "$bin" sweep "$tmp/bad.json" --out "$tmp/bad_out" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  check "$name: exit 2 (got $rc)" test $rc -eq 2
  check "$name: one line on stderr" test "$(wc -l < "$tmp/stderr")" -eq 1
  check "$name: names what is wrong ($word)" grep -q -- "$word" "$tmp/stderr"
  check "$name: writes nothing" test ! -e "$tmp/bad_out"
  [ $rc -eq 2 ] || cat "$tmp/stderr"
}
printf '{"name": "b", "axes": [{"key": "slope_deg", "values": [1]}], "colour": 1}' > "$tmp/bad.json"
bad_spec "unknown top-level key" "unknown key 'colour'"
printf '{"name": "b", "axes": [{"key": "slope_deg", "values": [1], "step": 2}]}' > "$tmp/bad.json"
bad_spec "unknown axis key" "unknown key 'step'"
printf '{"name": "b", "axes": [{"key": "slope_deg", "values": []}]}' > "$tmp/bad.json"
bad_spec "empty axis" "empty"
printf '{"name": "b", "axes": [{"key": "slope_deg", "lin": {"from": 0, "to": 1, "count": 0}}]}' > "$tmp/bad.json"
bad_spec "empty range" "empty"
printf '{"name": "b", "axes": [{"key": "colour_of_robot", "values": [1, 2]}]}' > "$tmp/bad.json"
bad_spec "axis over a non-parameter" "'colour_of_robot' is not a parameter"
printf '{"name": "b", "axes": [{"key": "nosuchengine.erp", "values": [1, 2]}]}' > "$tmp/bad.json"
bad_spec "axis over a setting of no engine" "no engine 'nosuchengine'"
printf '{"name": "b",\n  "axes": [{"key": "slope_deg" "values": [1]}]}' > "$tmp/bad.json"
bad_spec "malformed file" "line 2, column"
printf '{"name": "b", "axes": [{"key": "slope_deg", "values": [95]}]}' > "$tmp/bad.json"
bad_spec "a case out of range" "slope_deg"
printf '{"name": "b", "engines": ["core"], "axes": [{"key": "slope_deg", "lin": {"from": 0, "to": 40, "count": 1001}}, {"key": "tilt_deg", "lin": {"from": 0, "to": 1, "count": 1000}}]}' > "$tmp/bad.json"
bad_spec "more than 1e6 cases without --yes" "add --yes"
printf '{"name": "b", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10]}]}' > "$tmp/bad.json"
bad_spec "a bad shard" "--shard" --shard 3/2

# ---- One uninterrupted, unsharded run: the reference. ----
"$bin" sweep "$tmp/small.json" --out "$tmp/ref" --jobs 1 --no-plots > /dev/null 2> "$tmp/stderr"
check "reference sweep exits 0" test $? -eq 0
check "reference has results.csv" test -s "$tmp/ref/results/results.csv"
check "reference has results.jsonl" test -s "$tmp/ref/results/results.jsonl"
check "progress line on stderr" grep -q 'cases/s' "$tmp/stderr"
n_cases=$(($(grep -vc '^#' "$tmp/ref/results/results.csv") - 1))
check "16 or 8 cases" test "$n_cases" -eq 16 -o "$n_cases" -eq 8
same_results() {  # same_results NAME DIR: DIR's results equal the reference byte for byte
  check "$1: results.csv byte-identical" cmp -s "$tmp/ref/results/results.csv" "$2/results.csv"
  check "$1: results.jsonl byte-identical" cmp -s "$tmp/ref/results/results.jsonl" "$2/results.jsonl"
}

# A second run into the same folder without --resume is refused.
"$bin" sweep "$tmp/small.json" --out "$tmp/ref" --no-plots > /dev/null 2> "$tmp/stderr"
check "rerun without --resume: exit 2" test $? -eq 2

# ---- GNU parallel, 4 shards, merged. ----
if command -v parallel > /dev/null; then
  parallel --will-cite -j 2 "$bin" sweep "$tmp/small.json" --shard {}/4 --out "$tmp/par{}" --jobs 1 --no-plots \
    ::: 1 2 3 4 > /dev/null 2>&1
  check "parallel: 4 shards exit 0" test $? -eq 0
  "$bin" sweep merge "$tmp"/par1 "$tmp"/par2 "$tmp"/par3 "$tmp"/par4 --out "$tmp/par_merged" --no-plots \
    > /dev/null 2> "$tmp/stderr"
  check "parallel: merge exits 0" test $? -eq 0
  same_results "parallel 4 shards" "$tmp/par_merged"
  # Missing shards are reported and nothing is written; duplicates are counted.
  "$bin" sweep merge "$tmp"/par1 "$tmp"/par2 --out "$tmp/half" --no-plots > /dev/null 2> "$tmp/stderr"
  check "merge of 2 of 4 shards: exit 1" test $? -eq 1
  check "merge reports missing cases" grep -q 'missing cases' "$tmp/stderr"
  check "merge with missing writes nothing" test ! -e "$tmp/half"
  "$bin" sweep merge "$tmp"/par1 "$tmp"/par1 "$tmp"/par2 "$tmp"/par3 "$tmp"/par4 --out "$tmp/dup" --no-plots \
    > /dev/null 2> "$tmp/stderr"
  check "merge counts duplicates" grep -Eq '[1-9][0-9]* duplicates' "$tmp/stderr"
  same_results "merge with duplicates" "$tmp/dup"
else
  echo "sweep_test: SKIPPED the GNU parallel part: 'parallel' is not installed (./setup.sh deps installs it)"
fi

# ---- kill -9 at a random point, then --resume: the same bytes. ----
RANDOM=7
killed_then_resumed() {  # killed_then_resumed NAME SHARDS JOBS
  local name=$1 shards=$2 jobs=$3 dirs=() k
  for k in $(seq 1 "$shards"); do
    local d="$tmp/kill_${shards}_${jobs}_$k"
    dirs+=("$d")
    "$bin" sweep "$tmp/small.json" --shard "$k/$shards" --out "$d" --jobs "$jobs" --no-plots > /dev/null 2>&1 &
    local pid=$!
    sleep "0.$((RANDOM % 6))$((RANDOM % 10))"
    kill -9 "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
    echo "sweep_test: $name: shard $k killed with $(cat "$d"/records-*.jsonl 2> /dev/null | wc -l) records written"
    "$bin" sweep "$tmp/small.json" --shard "$k/$shards" --out "$d" --jobs "$jobs" --resume --no-plots \
      > /dev/null 2> "$tmp/stderr"
    check "$name: shard $k resumes (exit 0)" test $? -eq 0
  done
  "$bin" sweep merge "${dirs[@]}" --out "$tmp/kill_${shards}_${jobs}_merged" --no-plots > /dev/null 2>&1
  check "$name: merge exits 0" test $? -eq 0
  same_results "$name" "$tmp/kill_${shards}_${jobs}_merged"
}
killed_then_resumed "kill+resume, 1 shard, --jobs 2" 1 2
killed_then_resumed "kill+resume, 2 shards, --jobs 1" 2 1
killed_then_resumed "kill+resume, 4 shards, --jobs 2" 4 2

# SIGINT: the sweep stops (130, or 0 if it had finished), its finished cases stay recorded.
"$bin" sweep "$tmp/small.json" --out "$tmp/int" --jobs 2 --no-plots > /dev/null 2> "$tmp/int.err" &
pid=$!
sleep 0.3
kill -INT "$pid" 2> /dev/null
wait "$pid"
rc=$?
check "SIGINT: exit 130 or 0 (got $rc)" test $rc -eq 130 -o $rc -eq 0
"$bin" sweep "$tmp/small.json" --out "$tmp/int" --resume --no-plots > /dev/null 2> "$tmp/stderr"
check "SIGINT: resume exits 0" test $? -eq 0
same_results "SIGINT then resume" "$tmp/int/results"

# A torn last record (a kill inside a write) is cut off and that case runs again.
cp -r "$tmp/ref" "$tmp/torn"
rm -rf "$tmp/torn/results"
head -c -40 "$tmp/ref/records-1-of-1.jsonl" > "$tmp/torn/records-1-of-1.jsonl"
"$bin" sweep "$tmp/small.json" --out "$tmp/torn" --resume --no-plots > /dev/null 2> "$tmp/stderr"
check "torn record: resume exits 0" test $? -eq 0
check "torn record: one case ran again" grep -q ', 1 to run' "$tmp/stderr"
same_results "torn record resumed" "$tmp/torn/results"

# The maps: the plot step through /usr/bin/python3 writes the three PNGs and the report.
if /usr/bin/python3 -c 'import matplotlib' 2> /dev/null; then
  "$bin" sweep plot "$tmp/ref" > /dev/null 2> "$tmp/stderr"
  check "sweep plot exits 0" test $? -eq 0
  for f in drift_maps.png hold_fall_boundary.png engine_disagreement.png report.md; do
    check "sweep plot writes $f" test -s "$tmp/ref/results/$f"
  done
  same_results "after sweep plot" "$tmp/ref/results"
fi

# ---- Monte Carlo: 100 seeds of one case, on 1 and 2 jobs and across 3 shards: identical. ----
# Position noise (the core's batch lanes) and friction drawn per touchdown (core runs one at
# a time), short runs.
cat > "$tmp/mc.json" <<SPEC
{
  "name": "mc",
  "engines": ["core"],
  "controls": ["both"],
  "set": {"duration_s": 0.3, "dt_s": 2e-5, "drop_height_m": 0.2},
  "axes": [
    {"key": "sense_pos_noise_m", "values": [1e-4]},
    {"key": "mu_sigma", "values": [0, 0.2]},
    {"key": "seed", "lin": {"from": 1, "to": 100, "count": 100}}
  ]
}
SPEC
"$bin" sweep "$tmp/mc.json" --out "$tmp/mc1" --jobs 1 --no-plots > /dev/null 2>&1
check "monte carlo --jobs 1 exits 0" test $? -eq 0
"$bin" sweep "$tmp/mc.json" --out "$tmp/mc2" --jobs 2 --no-plots > /dev/null 2>&1
check "monte carlo --jobs 2 exits 0" test $? -eq 0
for k in 1 2 3; do "$bin" sweep "$tmp/mc.json" --shard "$k/3" --out "$tmp/mcs$k" --jobs 2 --no-plots > /dev/null 2>&1; done
"$bin" sweep merge "$tmp"/mcs1 "$tmp"/mcs2 "$tmp"/mcs3 --out "$tmp/mcs_merged" --no-plots > /dev/null 2>&1
check "monte carlo 3 shards merged: exit 0" test $? -eq 0
check "monte carlo: 200 cases" test "$(($(grep -vc '^#' "$tmp/mc1/results/results.csv") - 1))" -eq 200
for f in results.csv results.jsonl; do
  check "monte carlo $f: --jobs 1 = --jobs 2" cmp -s "$tmp/mc1/results/$f" "$tmp/mc2/results/$f"
  check "monte carlo $f: --jobs 1 = 3 shards merged" cmp -s "$tmp/mc1/results/$f" "$tmp/mcs_merged/$f"
done
check "monte carlo: the seeds differ (not one result 100 times)" \
  test "$(grep -o '"drift_m":[^,]*' "$tmp/mc1/results/results.jsonl" | sort -u | wc -l)" -gt 100
if /usr/bin/python3 -c 'import matplotlib' 2> /dev/null; then
  "$bin" sweep plot "$tmp/mc1" > /dev/null 2>&1
  check "monte carlo plot exits 0" test $? -eq 0
  check "monte_carlo.csv: one row per level" test "$(grep -vc '^#' "$tmp/mc1/results/monte_carlo.csv")" -eq 3
  check "monte_carlo.csv: n = 100 per level" test "$(cut -d, -f5 "$tmp/mc1/results/monte_carlo.csv" | grep -c '^100$')" -eq 2
  check "monte_carlo.png written" test -s "$tmp/mc1/results/monte_carlo.png"
fi

echo "sweep_test: $pass passed, $fail failed"
test "$fail" -eq 0
