#!/usr/bin/env bash
# The hopslope command as a user meets it: help, bad input, JSON, output files.
# Usage: cli_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"

# --help is complete for every subcommand.
for sub in run paper compare params engines; do
  "$bin" "$sub" --help > "$tmp/help.txt" 2>&1
  check "help $sub exits 0" test $? -eq 0
done
"$bin" run --help > "$tmp/help.txt"
for opt in --engine --control --scenario --set --json --out --no-plots; do
  check "run --help lists $opt" grep -q -- "$opt" "$tmp/help.txt"
done
"$bin" compare --help > "$tmp/help.txt"
for opt in --engines --tilts --scenario --set --json --out; do
  check "compare --help lists $opt" grep -q -- "$opt" "$tmp/help.txt"
done
"$bin" params > "$tmp/params.txt"
check "params lists slope_deg" grep -q '^slope_deg ' "$tmp/params.txt"
check "params lists a parameter with its range" grep -q '^body_mass_kg .* in \[1e-04, 1000\] kg ' "$tmp/params.txt"
check "params lists an engine setting with its bounds" grep -q '^ode\.erp .* must be in \[0, 1\]' "$tmp/params.txt"
# Every built-in engine's settings are listed, and each listed key with a numeric default is
# one that engine accepts (set to that default, a short run succeeds).
for e in $("$bin" engines | awk '{print $1}'); do
  check "params lists $e's settings (or says it has none)" grep -q "^$e\.\|^$e: no settings" "$tmp/params.txt"
done
n_keys=0
while read -r key unit default rest; do
  case "$default" in *[!0-9.e+-]*|'') continue ;; esac
  "$bin" run --engine "${key%%.*}" --set "$key=$default" --set duration_s=0.002 > /dev/null 2> "$tmp/stderr"
  check "$key=$default (its listed default) is accepted" test $? -eq 0
  n_keys=$((n_keys + 1))
done < <(grep '^[a-z_]*\.[a-z_]* ' "$tmp/params.txt" | awk '$2 ~ /^[0-9]/ {print $1, "-", $2} $2 !~ /^[0-9]/ {print $1, $2, $3}')
check "at least 20 engine settings were tried (got $n_keys)" test "$n_keys" -ge 20

# Bad input: exit 2, one message naming the parameter, nothing written.
bad() {  # bad KEY VALUE EXPECTED_WORD
  local out="$tmp/bad_$1"
  "$bin" run --set "$1=$2" --out "$out" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  check "$1=$2 exits 2 (got $rc)" test $rc -eq 2
  check "$1=$2 names the parameter" grep -q -- "$1" "$tmp/stderr"
  check "$1=$2 says why" grep -qi -- "$3" "$tmp/stderr"
  check "$1=$2 writes nothing" test ! -e "$out"
  check "$1=$2 prints nothing on stdout" test ! -s "$tmp/stdout"
}
bad body_mass_kg -0.1 "must be in \[1e-04, 1000\] kg (got -0.1)"
bad dt_s 0 "must be in \[1e-08, 0.01\] s (got 0)"
bad mu_static -0.5 "must be in \[0, 10\] (got -0.5)"
bad slope_deg 90 "90"
bad slope_deg nan "finite"
bad tilt_deg NaN "finite"
bad no_such_key 1 "unknown parameter"
"$bin" run --set slope_dg=20 > /dev/null 2> "$tmp/stderr"
check "a misspelt key: exit 2" test $? -eq 2
check "a misspelt key: did you mean slope_deg?" grep -q "did you mean 'slope_deg'?" "$tmp/stderr"
"$bin" run --set colour_of_robot=1 > /dev/null 2> "$tmp/stderr"
check "a key far from every key: no guess" sh -c "! grep -q 'did you mean' '$tmp/stderr'"
bad core.no_such_setting 1 "unknown"
bad nosuchengine.erp 1 "no engine"
"$bin" run --engine warp > /dev/null 2> "$tmp/stderr"
check "unknown engine exits 2" test $? -eq 2
check "unknown engine lists the built ones" grep -q "core" "$tmp/stderr"
"$bin" run --scenario /nonexistent.json > /dev/null 2> "$tmp/stderr"
check "missing scenario file exits 2" test $? -eq 2
"$bin" run --control sometimes > /dev/null 2> "$tmp/stderr"
check "bad control mode exits 2" test $? -eq 2
# A destination the file system refuses (here /proc) is a failure to write, exit 1, not bad
# input; it still fails before the run.
"$bin" run --out /proc/hopslope_no_such_dir > /dev/null 2> "$tmp/stderr"
check "unwritable --out exits 1 before running" test $? -eq 1
check "unwritable --out names --out" grep -q -- "--out" "$tmp/stderr"
"$bin" run --bogus-flag > /dev/null 2>&1
check "unknown flag exits 2" test $? -eq 2

# --json: exactly one JSON object with the documented keys.
"$bin" run --engine core --control both --set duration_s=0.5 --json > "$tmp/run.json"
check "run --json exits 0" test $? -eq 0
$py - "$tmp/run.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
keys = ["engine", "scenario", "control", "drift_m", "hops", "fell", "steps", "sim_time_s", "wall_s",
        "steps_per_s", "params", "engine_settings", "foot_slip_path_m", "foot_slip_net_m", "stances", "bounces",
        "longest_bounce_s", "foot_travel_m", "compensator", "peak_penetration_m", "peak_force_N",
        "peak_couple_N_m", "actuator_work_J", "apex_heights_m", "stance_durations_s", "energy_final_J"]
missing = [k for k in keys if k not in j]
assert not missing, missing
assert j["engine"] == "core" and j["control"] == "both" and j["steps"] == 100000, j
assert j["params"]["slope_deg"] == 30
PY
check "run --json has the keys" test $? -eq 0

# --out writes the JSON and the trajectory, and the same inputs give the same bytes.
"$bin" run --set duration_s=0.5 --set decimation=50 --out "$tmp/o1" --no-plots > /dev/null
"$bin" run --set duration_s=0.5 --set decimation=50 --out "$tmp/o2" --no-plots > /dev/null
check "trajectory.csv written" test -s "$tmp/o1/trajectory.csv"
check "run.json written" test -s "$tmp/o1/run.json"
check "trajectory rows = samples/decimation + 1 + header" test "$(grep -vc '^#' "$tmp/o1/trajectory.csv")" -eq 2002
# The leading "# key: value" provenance lines differ by date and output folder; the data do not.
check "same inputs, same trajectory bytes (past the provenance lines)" \
  cmp -s <(grep -v '^#' "$tmp/o1/trajectory.csv") <(grep -v '^#' "$tmp/o2/trajectory.csv")
check "trajectory.csv opens with its provenance: the schema first" test "$(head -1 "$tmp/o1/trajectory.csv")" = "# schema: hopslope-trajectory-1"
check "trajectory.csv's provenance holds the command line" grep -q '^# command: \[.*"--out"' "$tmp/o1/trajectory.csv"

# compare --json prints one array of run objects.
"$bin" compare --engines core --tilts 0 --set duration_s=0.3 --json > "$tmp/cmp.json" 2> /dev/null
check "compare --json exits 0" test $? -eq 0
$py -c "import json,sys; a=json.load(open(sys.argv[1])); assert isinstance(a,list) and len(a)==4 and all('drift_m' in r for r in a)" "$tmp/cmp.json"
check "compare --json is an array of runs" test $? -eq 0

# bench --json prints one array of objects with the documented keys (a speed number is
# not asserted: benchmarks never fail a test because the machine is slow).
"$bin" bench --engines core --json > "$tmp/bench.json" 2> /dev/null
check "bench --json exits 0" test $? -eq 0
$py -c "
import json, sys
a = json.load(open(sys.argv[1]))
assert isinstance(a, list) and a, a
for r in a:
    for k in ('engine', 'case', 'steps_per_s', 'realtime_factor'):
        assert k in r, (k, r)
    assert r['steps_per_s'] > 0
" "$tmp/bench.json"
check "bench --json is an array with engine/case/steps_per_s/realtime_factor" test $? -eq 0
for sub in bench; do
  "$bin" "$sub" --help > /dev/null 2>&1
  check "help $sub exits 0" test $? -eq 0
done

echo "cli: $pass passed, $fail failed"
test "$fail" -eq 0
