#!/usr/bin/env bash
# Every output kind against its JSON Schema (docs/schema/, python3-jsonschema): run.json,
# runs.json, paper.json, sweep.json, summary.csv, the trajectory CSVs of short runs, bench's
# CSVs, tolerance.json and tolerance.csv, and a Monte Carlo sweep's monte_carlo.csv; the
# provenance block of each JSON (schema id, version, commit, date, host, command line); and
# the schemas bite: a file with one required key (or CSV column) removed, or a boolean in
# another encoding, fails.
# Usage: schema_test.sh path/to/hopslope path/to/docs/schema
set -u
bin=$1
schemas=$2
. "$(dirname "$0")/shell_harness.sh"
validate="$(dirname "$0")/validate_outputs.py"
valid() { $py "$validate" "$schemas" "$@" > "$tmp/validate.txt" 2>&1 || { cat "$tmp/validate.txt"; return 1; }; }
invalid() { ! $py "$validate" "$schemas" "$@" > "$tmp/validate.txt" 2>&1; }
short=(--set duration_s=0.2 --set decimation=100 --no-plots)

"$bin" run --engine core "${short[@]}" --out "$tmp/run" > /dev/null 2>&1
check "run --out exits 0" test $? -eq 0
check "run: run.json and trajectory.csv validate" valid "$tmp/run/run.json" "$tmp/run/trajectory.csv"
"$bin" compare --engines core --tilts 0 "${short[@]}" --out "$tmp/cmp" > /dev/null 2>&1
check "compare --out exits 0" test $? -eq 0
check "compare: runs.json, summary.csv, every traj_*.csv validate" valid "$tmp/cmp/runs.json" "$tmp/cmp/summary.csv" "$tmp/cmp"/traj_*.csv
"$bin" paper --engine core --tilts 0 "${short[@]}" --out "$tmp/paper" > /dev/null 2>&1
check "paper --out exits 0" test $? -eq 0
check "paper: paper.json, summary.csv, every traj_*.csv validate" valid "$tmp/paper/paper.json" "$tmp/paper/summary.csv" "$tmp/paper"/traj_*.csv
printf '{"name": "s", "engines": ["core"], "controls": ["both"], "set": {"duration_s": 0.1},\n "axes": [{"key": "slope_deg", "values": [20, 30]}]}\n' > "$tmp/s.json"
"$bin" sweep "$tmp/s.json" --jobs 1 --no-plots --out "$tmp/sweep" > /dev/null 2>&1
check "sweep --out exits 0" test $? -eq 0
check "sweep: sweep.json (the folder's and results/) validates" valid "$tmp/sweep/sweep.json" "$tmp/sweep/results/sweep.json"
check "sweep: results.csv validates" valid "$tmp/sweep/results/results.csv"

"$bin" bench --quick --engines core --set duration_s=0.05 --accuracy --dts 1e-5,2e-5 --out "$tmp/bench" > /dev/null 2>&1
check "bench --out exits 0" test $? -eq 0
check "bench: throughput.csv, machine.csv, accuracy.csv validate" valid "$tmp/bench/throughput.csv" "$tmp/bench/machine.csv" "$tmp/bench/accuracy.csv"
# A random knob (levels, search and held-out blocks filled in), on seeds few enough for a test.
"$bin" tolerance sense_pos_noise_m --engines core --controls both --lo 1e-4 --hi 0.05 --seeds 4 --max-seeds 4 \
  --validation-seeds 4 --criterion 'fall<=0.6' --confidence 0.6 --set duration_s=0.5 --set dt_s=2e-5 \
  --out "$tmp/tol" --no-plots > /dev/null 2>&1
check "tolerance --out exits 0" test $? -eq 0
check "tolerance: tolerance.json and tolerance.csv validate" valid "$tmp/tol/tolerance.json" "$tmp/tol/tolerance.csv"
check "tolerance.csv has a held-out block (confirmed is 0 or 1)" $py -c "
import csv, sys
r = list(csv.DictReader(l for l in open(sys.argv[1]) if l[0] != '#'))
assert len(r) == 1 and r[0]['confirmed'] in ('0', '1') and r[0]['validation_runs'] == '4', r" "$tmp/tol/tolerance.csv"
printf '{"name": "mc", "engines": ["core"], "controls": ["both"], "set": {"duration_s": 0.1, "sense_pos_noise_m": 1e-4},\n "axes": [{"key": "seed", "values": [1, 2, 3]}]}\n' > "$tmp/mc.json"
"$bin" sweep "$tmp/mc.json" --jobs 1 --no-plots --out "$tmp/mc" > /dev/null 2>&1
check "Monte Carlo sweep --out exits 0" test $? -eq 0
if /usr/bin/python3 -c 'import matplotlib' 2> /dev/null; then
  "$bin" sweep plot "$tmp/mc" > /dev/null 2>&1
  check "sweep plot exits 0" test $? -eq 0
  check "sweep plot: monte_carlo.csv validates" valid "$tmp/mc/results/monte_carlo.csv"
fi

# The provenance: this binary, this command line, a date.
$py - "$tmp/run/run.json" "$bin" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))["provenance"]
assert p["schema"] == "hopslope-run-1", p
assert p["command"][0] == sys.argv[2] and p["command"][1] == "run" and "--out" in p["command"], p
assert p["date_utc"].startswith("20"), p
PY
check "run.json's provenance names the schema, the binary and its arguments" test $? -eq 0

# The schemas bite.
mutate() {  # mutate IN OUT PYTHON-EXPRESSION-ON-d (a JSON file)
  $py -c "import json,sys; d=json.load(open(sys.argv[1])); $3; json.dump(d, open(sys.argv[2], 'w'))" "$1" "$2"
}
mkdir -p "$tmp/bad"
mutate "$tmp/run/run.json" "$tmp/bad/run.json" "del d['drift_m']"
check "run.json without drift_m fails" invalid "$tmp/bad/run.json"
mutate "$tmp/run/run.json" "$tmp/bad/run.json" "del d['provenance']['commit']"
check "run.json without provenance.commit fails" invalid "$tmp/bad/run.json"
mutate "$tmp/run/run.json" "$tmp/bad/run.json" "d['fell'] = 0"
check "run.json with fell = 0 (not a boolean) fails" invalid "$tmp/bad/run.json"
mutate "$tmp/cmp/runs.json" "$tmp/bad/runs.json" "del d[1]['label']"
check "runs.json with a run without its label fails" invalid "$tmp/bad/runs.json"
mutate "$tmp/paper/paper.json" "$tmp/bad/paper.json" "del d['runs'][0]['sensitivity']"
check "paper.json without a run's sensitivity fails" invalid "$tmp/bad/paper.json"
mutate "$tmp/sweep/sweep.json" "$tmp/bad/sweep.json" "del d['cases']"
check "sweep.json without cases fails" invalid "$tmp/bad/sweep.json"
cut -d, -f1-9,11- "$tmp/cmp/summary.csv" > "$tmp/bad/summary.csv"   # column 10 is fell
check "summary.csv without its fell column fails" invalid "$tmp/bad/summary.csv"
spell() {  # spell IN OUT COLUMN: the CSV IN, provenance lines kept, with COLUMN's 0/1 of row 1 as true/false
  $py -c "
import csv, sys
lines = open(sys.argv[1], newline='').readlines()
head = [l for l in lines if l.startswith('#')]
rows = list(csv.DictReader(lines[len(head):]))
rows[0][sys.argv[3]] = 'true' if rows[0][sys.argv[3]] == '1' else 'false'
out = open(sys.argv[2], 'w', newline='')
out.write(''.join(head))
w = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator='\n')
w.writeheader(); w.writerows(rows)" "$@"
}
spell "$tmp/cmp/summary.csv" "$tmp/bad/summary.csv" fell
check "summary.csv with fell spelled true/false fails" invalid "$tmp/bad/summary.csv"
mkdir -p "$tmp/bad/sw"
spell "$tmp/sweep/results/results.csv" "$tmp/bad/sw/results.csv" fell
check "results.csv with fell spelled true/false fails" invalid "$tmp/bad/sw/results.csv"
spell "$tmp/run/trajectory.csv" "$tmp/bad/trajectory.csv" stance
check "trajectory.csv with stance spelled true/false fails" invalid "$tmp/bad/trajectory.csv"
# Every CSV that these runs wrote: no field reads true or false (one encoding, 0/1).
check "no CSV written here spells a boolean true/false" sh -c "! grep -v '^#' '$tmp/run'/*.csv '$tmp/cmp'/*.csv '$tmp/paper'/*.csv '$tmp/sweep/results'/*.csv | grep -Eiq '(^|:|,)(true|false)(,|\$)'"
# Provenance: every CSV opens with it; one without it, or naming another schema, fails.
grep -v '^# commit: ' "$tmp/run/trajectory.csv" > "$tmp/bad/trajectory.csv"
check "trajectory.csv without its '# commit:' line fails" invalid "$tmp/bad/trajectory.csv"
grep -v '^#' "$tmp/cmp/summary.csv" > "$tmp/bad/summary.csv"
check "summary.csv without provenance lines fails" invalid "$tmp/bad/summary.csv"
sed '1s/.*/# schema: hopslope-summary-1/' "$tmp/sweep/results/results.csv" > "$tmp/bad/sw/results.csv"
check "results.csv naming another schema fails" invalid "$tmp/bad/sw/results.csv"
cut -d, -f1-8,10- "$tmp/run/trajectory.csv" > "$tmp/bad/trajectory.csv"   # column 9 is stance
check "trajectory.csv without its stance column fails" invalid "$tmp/bad/trajectory.csv"

# The new kinds bite too.
cut -d, -f1-5,7- "$tmp/bench/throughput.csv" > "$tmp/bad/throughput.csv"   # column 6 is steps_per_s
check "throughput.csv without its steps_per_s column fails" invalid "$tmp/bad/throughput.csv"
spell "$tmp/bench/accuracy.csv" "$tmp/bad/accuracy.csv" fell
check "accuracy.csv with fell spelled true/false fails" invalid "$tmp/bad/accuracy.csv"
mutate "$tmp/tol/tolerance.json" "$tmp/bad/tolerance.json" "del d['provenance']"
check "tolerance.json without provenance fails" invalid "$tmp/bad/tolerance.json"
mutate "$tmp/tol/tolerance.json" "$tmp/bad/tolerance.json" "del d['results'][0]['levels']"
check "tolerance.json without a result's levels fails" invalid "$tmp/bad/tolerance.json"
spell "$tmp/tol/tolerance.csv" "$tmp/bad/tolerance.csv" confirmed
check "tolerance.csv with confirmed spelled true/false fails" invalid "$tmp/bad/tolerance.csv"
if test -f "$tmp/mc/results/monte_carlo.csv"; then
  mkdir -p "$tmp/bad/mc"
  $py -c "
import sys
lines = open(sys.argv[1]).readlines()
k = next(i for i, l in enumerate(lines) if not l.startswith('#'))
col = lines[k].rstrip('\\n').split(',').index('p_fall')
out = lines[:k] + [','.join(x for j, x in enumerate(l.rstrip('\\n').split(',')) if j != col) + '\\n' for l in lines[k:]]
open(sys.argv[2], 'w').write(''.join(out))" "$tmp/mc/results/monte_carlo.csv" "$tmp/bad/mc/monte_carlo.csv"
  check "monte_carlo.csv without its p_fall column fails" invalid "$tmp/bad/mc/monte_carlo.csv"
fi

echo "schema: $pass passed, $fail failed"
test "$fail" -eq 0
