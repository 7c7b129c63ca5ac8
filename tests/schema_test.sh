#!/usr/bin/env bash
# Every output kind against its JSON Schema (docs/schema/, python3-jsonschema): run.json,
# runs.json, paper.json, sweep.json, summary.csv and the trajectory CSVs of short runs; the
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

echo "schema: $pass passed, $fail failed"
test "$fail" -eq 0
