#!/usr/bin/env bash
# Controllers as a user meets them on the command line: 'hopslope controllers' (with the
# example controller plugin's settings), --controller on run / compare / sweep, the
# controller table of compare --controllers, a sweep's controller axis, a controller that
# throws (status controller_error, exit 1, never a crash), and every refusal: an unknown
# controller or setting, a value out of range, a setting of a controller not in the run, a
# controller named like an engine, controller plugins built for other headers or providing
# nothing. Each refusal: one line naming the thing, exit 2, nothing written.
# Usage: controller_cli_test.sh path/to/hopslope TEST_PLUGIN_DIR path/to/libhopslope_leg_hold.so DOCS_SCHEMA_DIR
set -u
bin=$1
dir=$2
example=$3
schemas=$4
. "$(dirname "$0")/shell_harness.sh"
export -n HOPSLOPE_PLUGIN_PATH 2>/dev/null; unset HOPSLOPE_PLUGIN_PATH
zero=(--plugin "$dir/libhopslope_zero.so")
hold=(--plugin "$example")
short=(--set duration_s=0.2)

refused() {  # refused NAME PATTERN COMMAND...: exit 2, one line on stderr matching PATTERN, --out not written
  local name=$1 pat=$2; shift 2
  rm -rf "$tmp/out"
  "$@" > "$tmp/r.out" 2> "$tmp/r.err" < /dev/null
  local rc=$?
  check "$name: exit 2 (got $rc)" test $rc -eq 2
  check "$name: one line on stderr (got $(wc -l < "$tmp/r.err"))" test "$(wc -l < "$tmp/r.err")" -eq 1
  check "$name: says '$pat'" grep -q -- "$pat" "$tmp/r.err" || cat "$tmp/r.err"
  check "$name: nothing written" test ! -e "$tmp/out"
}

# ---- The listing and the help. ----
"$bin" controllers > "$tmp/list.txt" 2>&1
check "controllers exits 0" test $? -eq 0
check "controllers lists paper" grep -q "^paper  *the paper's slope compensator" "$tmp/list.txt"
"$bin" controllers "${hold[@]}" > "$tmp/list.txt" 2>&1
check "controllers --plugin lists the example with its origin" grep -q "^leg_hold .*\[plugin .*libhopslope_leg_hold.so\]" "$tmp/list.txt"
check "controllers lists each setting: key, unit, default, bounds, meaning" \
  grep -q "^leg_hold.bandwidth_hz  *Hz  *10  *must be in (0, 1000\] Hz  *natural frequency of the servo" "$tmp/list.txt"
check "controllers lists leg_hold.target_deg and leg_hold.rate_hz" \
  sh -c "grep -q '^leg_hold.target_deg ' '$tmp/list.txt' && grep -q '^leg_hold.rate_hz ' '$tmp/list.txt'"
"$bin" --help > "$tmp/help.txt" 2>&1
check "--help lists the controllers command" grep -q "controllers" "$tmp/help.txt"
for sub in run compare sweep; do
  "$bin" "$sub" --help > "$tmp/help.txt" 2>&1
  check "$sub --help lists --controller" grep -q -- "--controller " "$tmp/help.txt"
done
"$bin" compare --help > "$tmp/help.txt" 2>&1
check "compare --help lists --controllers and --slopes" sh -c "grep -q -- '--controllers' '$tmp/help.txt' && grep -q -- '--slopes' '$tmp/help.txt'"
"$bin" params > "$tmp/params.txt" 2>&1
check "params lists the controller key" grep -q "^controller .*paper" "$tmp/params.txt"

# ---- Refusals. ----
refused "an unknown controller" "controller: unknown controller 'nosuch' (known: paper, raibert" \
  "$bin" run --controller nosuch "${short[@]}" --out "$tmp/out"
refused "an unknown controller in a scenario setting" "controller: unknown controller 'nosuch'" \
  "$bin" run --set controller=nosuch "${short[@]}" --out "$tmp/out"
refused "a controller name that is no name" "controller: 'No-Name' is not a controller name" \
  "$bin" run --controller No-Name "${short[@]}" --out "$tmp/out"
refused "an engine as the controller" "controller: 'core' is an engine, not a controller" \
  "$bin" run --controller core "${short[@]}" --out "$tmp/out"
refused "an unknown controller setting" "zero.gain: unknown zero setting (known: zero.rate_hz)" \
  "$bin" run "${zero[@]}" --controller zero --set zero.gain=1 "${short[@]}" --out "$tmp/out"
refused "a setting out of range" "leg_hold.bandwidth_hz: must be in (0, 1000\] Hz" \
  "$bin" run "${hold[@]}" --controller leg_hold --set leg_hold.bandwidth_hz=0 "${short[@]}" --out "$tmp/out"
refused "a setting of a controller not in the run" "leg_hold.target_deg: is a setting of controller 'leg_hold', which is not in this run" \
  "$bin" run "${hold[@]}" --set leg_hold.target_deg=5 "${short[@]}" --out "$tmp/out"
refused "a setting of neither an engine nor a controller" "nobody.x: no engine 'nobody' or controller of that name" \
  "$bin" run --set nobody.x=1 "${short[@]}" --out "$tmp/out"
refused "compare: an unknown controller" "--controllers: unknown controller 'nosuch' (known: paper" \
  "$bin" compare --controllers paper,nosuch --engines core "${short[@]}" --out "$tmp/out"
refused "compare: a controller named twice" "--controllers: 'paper' is named twice" \
  "$bin" compare --controllers paper,paper --engines core "${short[@]}" --out "$tmp/out"
refused "compare: a setting of a controller not in the table" "leg_hold.target_deg: is a setting of controller 'leg_hold', which is not in this run (controllers: paper)" \
  "$bin" compare "${hold[@]}" --controllers paper --engines core --set leg_hold.target_deg=5 "${short[@]}" --out "$tmp/out"
refused "compare: an unknown setting of a controller in the table" "zero.gain: unknown zero setting" \
  "$bin" compare "${zero[@]}" --controllers paper,zero --engines core --set zero.gain=1 "${short[@]}" --out "$tmp/out"
refused "a controller plugin built for other controller headers" "controller layout fingerprint differs" \
  "$bin" controllers --plugin "$dir/libhopslope_ctl_layout.so"
refused "a controller plugin named like an engine" "'core' is both an engine and a controller" \
  "$bin" run --plugin "$dir/libhopslope_ctl_clash.so" "${short[@]}" --out "$tmp/out"
refused "a plugin with neither an engine nor a controller" "gives neither an engine nor a controller" \
  "$bin" engines --plugin "$dir/libhopslope_ctl_neither.so"
printf '{"name": "c", "engines": ["core"], "set": {"duration_s": 0.05}, "axes": [{"key": "controller", "values": ["paper", "nosuch"]}]}\n' > "$tmp/bad.json"
refused "sweep: an unknown controller on the axis" "unknown controller 'nosuch'" "$bin" sweep "$tmp/bad.json" --out "$tmp/out"
printf '{"name": "c", "engines": ["core"], "set": {"duration_s": 0.05, "zero.rate_hz": 100}, "axes": [{"key": "slope_deg", "values": [10, 20]}]}\n' > "$tmp/notin.json"
refused "sweep: a setting of a controller no case runs" "'zero.rate_hz' is a setting of controller 'zero', which is not in this sweep" \
  "$bin" sweep "$tmp/notin.json" "${zero[@]}" --out "$tmp/out"
refused "sweep: --controller with a controller axis" "--controller: the spec has a 'controller' axis" \
  "$bin" sweep "$tmp/bad.json" --controller paper --out "$tmp/out"

# ---- A plugin providing an engine and a controller. ----
"$bin" engines --plugin "$dir/libhopslope_ctl_both.so" > "$tmp/both.txt" 2>&1
check "one plugin gives an engine ..." grep -q "^core_plugin .*libhopslope_ctl_both.so" "$tmp/both.txt"
"$bin" controllers --plugin "$dir/libhopslope_ctl_both.so" > "$tmp/both.txt" 2>&1
check "... and a controller" grep -q "^zero_both .*libhopslope_ctl_both.so" "$tmp/both.txt"
"$bin" run --plugin "$dir/libhopslope_ctl_both.so" --engine core_plugin --controller zero_both "${short[@]}" --json > "$tmp/both.json" 2> /dev/null
check "its engine runs its controller (exit $?)" "$py" -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['engine'] == 'core_plugin' and j['controller'] == 'zero_both' and j['status'] == 'ok', j
" "$tmp/both.json"

# ---- A run with another controller: its name, settings and telemetry in the output. ----
"$bin" run "${hold[@]}" --controller leg_hold --set leg_hold.target_deg=2 --set duration_s=0.5 --no-plots --out "$tmp/hold" > "$tmp/hold.txt" 2>&1
check "run --controller leg_hold exits 0" test $? -eq 0
check "run.json validates against its schema" $py "$(dirname "$0")/validate_outputs.py" "$schemas" "$tmp/hold/run.json" "$tmp/hold/trajectory.csv"
check "run.json: the controller, its settings and its telemetry under its name; no compensator object" "$py" -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['controller'] == 'leg_hold' and j['params']['controller'] == 'leg_hold', j['controller']
assert j['controller_settings']['leg_hold.target_deg']['value'] == '2', j['controller_settings']
assert set(j['controller_settings']) == {'leg_hold.target_deg', 'leg_hold.bandwidth_hz', 'leg_hold.rate_hz'}
t = j['controller_telemetry']['leg_hold']
assert t['ticks'] == (j['steps'] + 199) // 200 and 0 < t['flight_ticks'] <= t['ticks'] and t['peak_force_N'] > 0, (t, j['steps'])  # 1 kHz at 200 kHz
assert 'compensator' not in j
assert j['params']['leg_hold.target_deg'] == 2
" "$tmp/hold/run.json"
check "the text names the controller and its settings" sh -c "grep -q 'controller leg_hold' '$tmp/hold.txt' && grep -q 'leg_hold.target_deg = 2' '$tmp/hold.txt'"

# ---- A controller that throws: status controller_error with its message, exit 1. ----
"$bin" run --plugin "$dir/libhopslope_thrower.so" --controller thrower "${short[@]}" --json > "$tmp/thr.json" 2> "$tmp/thr.err"
check "a throwing controller exits 1 (got $?)" test $? -eq 1
check "... saying so in one line" grep -q "the run ended controller_error at t = 0.05 s (sample 10001): thrower: gave up at t = 0.05 s" "$tmp/thr.err"
check "... with status controller_error, no drift, the metrics at the last healthy sample" "$py" -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['status'] == 'controller_error' and j['status_reason'] == 'thrower: gave up at t = 0.05 s', j['status']
assert j['drift_m'] is None and j['steps'] == 10000 and j['status_sample'] == 10001, (j['drift_m'], j['steps'])
assert j['controller_telemetry']['thrower']['ticks'] == 10001
" "$tmp/thr.json"

# ---- compare --controllers: the controller x engine x slope table. ----
"$bin" compare "${zero[@]}" --controllers paper,zero --engines core --slopes 20,30 --set duration_s=0.6 --json > "$tmp/cmp.json" 2> /dev/null
check "compare --controllers exits 0" test $? -eq 0
"$bin" run --engine core --control both --set slope_deg=30 --set duration_s=0.6 --json > "$tmp/paper30.json" 2> /dev/null
"$bin" run --engine core --control none --set slope_deg=20 --set duration_s=0.6 --json > "$tmp/none20.json" 2> /dev/null
check "compare --controllers: 4 runs; paper (mode both) and zero (= mode none) as single runs, bit for bit" "$py" -c "
import json, sys
runs = json.load(open(sys.argv[1]))
labels = [r['label'] for r in runs]
assert labels == ['paper core 20deg', 'paper core 30deg', 'zero core 20deg', 'zero core 30deg'], labels
p30, z20 = runs[1], runs[2]
both = json.load(open(sys.argv[2])); none = json.load(open(sys.argv[3]))
assert p30['controller'] == 'paper' and p30['control'] == 'both' and 'compensator' in p30
for k in ('drift_m', 'max_abs_drift_m', 'hops', 'steps', 'energy_final_J'):
    assert p30[k] == both[k], (k, p30[k], both[k])
    assert z20[k] == none[k], (k, z20[k], none[k])
assert z20['controller'] == 'zero' and z20['controller_telemetry']['zero']['ticks'] == 120000
" "$tmp/cmp.json" "$tmp/paper30.json" "$tmp/none20.json"
"$bin" compare "${zero[@]}" --controllers paper,zero --engines core --set duration_s=0.3 --no-plots --out "$tmp/cmpout" > "$tmp/cmp.txt" 2> /dev/null
check "compare --controllers --out exits 0" test $? -eq 0
check "the table has a row per controller and engine" sh -c "grep -q '^  paper  *core  *30 ' '$tmp/cmp.txt' && grep -q '^  zero  *core  *30 ' '$tmp/cmp.txt'"
check "runs.json and summary.csv validate" $py "$(dirname "$0")/validate_outputs.py" "$schemas" "$tmp/cmpout/runs.json" "$tmp/cmpout/summary.csv"
check "one trajectory per row" test -f "$tmp/cmpout/traj_zero_core_s30.csv"

# ---- A sweep over the controller axis. ----
printf '{"name": "c", "engines": ["core"], "set": {"duration_s": 0.3}, "axes": [{"key": "controller", "values": ["paper", "zero"]}, {"key": "zero.rate_hz", "values": [0, 100]}]}\n' > "$tmp/ctl.json"
"$bin" sweep "$tmp/ctl.json" "${zero[@]}" --json > "$tmp/sweep.json" 2> /dev/null
check "sweep over controllers exits 0" test $? -eq 0
check "sweep: zero's rate reaches its cases only; paper's two cases are one run" "$py" -c "
import json, sys
j = json.load(open(sys.argv[1]))
res = j['results']
assert len(res) == 4, len(res)
by = {(r['axes']['controller'], r['axes']['zero.rate_hz']): r for r in res}
assert by[('paper', '0')]['id'] == by[('paper', '100')]['id']
assert by[('zero', '0')]['id'] != by[('zero', '100')]['id']
assert by[('zero', '100')]['result']['controller_telemetry']['zero']['ticks'] == 30
assert by[('zero', '0')]['result']['controller_telemetry']['zero']['ticks'] == 60000
assert by[('paper', '0')]['result']['controller'] == 'paper'
" "$tmp/sweep.json"

"$bin" sweep "$tmp/ctl.json" "${zero[@]}" --no-plots --out "$tmp/sweepout" > /dev/null 2>&1
check "sweep over controllers --out exits 0" test $? -eq 0
check "its report.md lists the controller settings seen" grep -q '^| zero | `zero.rate_hz` | 0, 100 |$' "$tmp/sweepout/results/report.md"

echo "controller_cli: $pass passed, $fail failed"
test "$fail" -eq 0
