#!/usr/bin/env bash
# Engine plugins as a user meets them: the example plugin through conformance, run and
# compare; the search path; and each refusal of the loader (a missing file, a file that is
# not a shared library, no entry point, another ABI, another layout, a factory that
# throws, a name that clashes with a built-in engine): one message, exit 2, nothing written.
# Usage: plugin_test.sh path/to/hopslope BROKEN_PLUGIN_DIR path/to/libhopslope_core_plugin.so
set -u
bin=$1
dir=$2
good=$3
. "$(dirname "$0")/shell_harness.sh"
# The ABI this hopslope has, from its header; the broken-ABI plugin is built for one more.
abi=$(sed -n 's/^#define HOPSLOPE_PLUGIN_ABI_VERSION \([0-9]*\)u$/\1/p' "$(dirname "$0")/../engines/include/hopslope/plugin.hpp")
check "the ABI version is read from plugin.hpp (got '$abi')" test -n "$abi"
export -n HOPSLOPE_PLUGIN_PATH 2>/dev/null; unset HOPSLOPE_PLUGIN_PATH

"$bin" conformance --help > "$tmp/help.txt" 2>&1
check "conformance --help exits 0" test $? -eq 0
for opt in --engine --plugin --json --check; do
  check "conformance --help lists $opt" grep -q -- "$opt" "$tmp/help.txt"
done
for sub in run compare bench engines paper; do
  "$bin" "$sub" --help > "$tmp/help.txt" 2>&1
  check "$sub --help lists --plugin" grep -q -- "--plugin" "$tmp/help.txt"
done

# The example plugin passes the conformance suite, with core's tolerances, in text and JSON.
"$bin" conformance --plugin "$good" > "$tmp/conf.txt" 2> "$tmp/conf.err"
check "conformance of the example plugin exits 0 (got $?)" test $? -eq 0
check "conformance prints 17 of 17 (3 in space skipped: no 3-D scene)" grep -q "^17 of 17 checks passed" "$tmp/conf.txt"
check "conformance prints each tolerance" grep -q "flight_com_error_m .* tolerance 1e-12 .*ok" "$tmp/conf.txt"
check "conformance names the plugin file" grep -q "plugin .*libhopslope_core_plugin.so" "$tmp/conf.txt"
"$bin" conformance --plugin "$good" --json > "$tmp/conf.json" 2> /dev/null
check "conformance --json exits 0" test $? -eq 0
check "conformance --json: every check passed, each measure with its tolerance" "$py" -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['engine'] == 'core_plugin' and j['passed'] and j['checks_run'] == 17 and j['checks_skipped'] == 3, j
for c in j['checks']:
    assert c['passed'] and not c['failures'], c
    for m in c['measures']:
        assert abs(m['value']) <= m['tolerance'] and m['passed'], m
" "$tmp/conf.json"
# By name: the binary's own plugin folder (<bindir>/../lib/hopslope/plugins) holds it.
"$bin" conformance --engine core_plugin --check MatchesCoreBeforeFirstTouchdown > "$tmp/conf1.txt" 2> /dev/null
check "conformance --engine core_plugin finds it in the plugin folder" grep -q "^1 of 1 checks passed" "$tmp/conf1.txt"
"$bin" conformance --engine core --check NoSuchCheck > /dev/null 2> "$tmp/err"
check "an unknown --check exits 2" test $? -eq 2
check "an unknown --check names it" grep -q -- "--check: unknown check 'NoSuchCheck'" "$tmp/err"

# A plugin that loads but does not conform: exit 1, its failures printed.
"$bin" conformance --plugin "$dir/libhopslope_frozen.so" > "$tmp/frozen.txt" 2> /dev/null
check "a non-conforming plugin exits 1 (got $?)" test $? -eq 1
check "its failed checks are printed" grep -q "^FAIL FreeFlightCentreOfMassOnTheParabola" "$tmp/frozen.txt"

# The plugin's engine beside the built-in one in compare: the same physics, the same bits.
"$bin" compare --plugin "$good" --engines core,core_plugin --tilts 0 --set duration_s=0.3 --json \
  > "$tmp/cmp.json" 2> /dev/null
check "compare with a plugin exits 0" test $? -eq 0
check "compare: core_plugin's results equal core's, bitwise" "$py" -c "
import json, sys
runs = json.load(open(sys.argv[1]))
by = {}
for r in runs:
    r = dict(r); e = r.pop('engine'); r.pop('engine_settings', None); r.pop('wall_s', None); r.pop('steps_per_s', None)
    by.setdefault(e, []).append(json.dumps(r, sort_keys=True))
assert len(by['core']) == len(by['core_plugin']) == 4, by.keys()
assert by['core'] == by['core_plugin']
" "$tmp/cmp.json"
"$bin" run --plugin "$good" --engine core_plugin --set duration_s=0.2 --out "$tmp/run_ok" --no-plots > /dev/null 2>&1
check "run --plugin writes its result" test -s "$tmp/run_ok/run.json"
check "run.json lists the plugin's engine settings" grep -q "core_plugin.model" "$tmp/run_ok/run.json"
"$bin" engines --plugin "$good" > "$tmp/engines.txt"
check "engines lists the plugin and its file" grep -q "^core_plugin .*\[plugin .*libhopslope_core_plugin.so\]" "$tmp/engines.txt"

# Refusals: exit 2, one line naming --plugin (or the file) and why, nothing written.
refused() {  # refused LABEL EXPECTED_TEXT PLUGIN [more arguments for every command]
  local label=$1 want=$2 plugin=$3
  shift 3
  local cmd
  for cmd in run compare conformance; do
    local out="$tmp/out_${cmd}_$label"
    local args=("$cmd" --plugin "$plugin" "$@")
    case $cmd in
      run) args+=(--out "$out" --set duration_s=0.01 ${run_engine:+--engine "$run_engine"}) ;;
      compare) args+=(--out "$out" --tilts 0 --set duration_s=0.01) ;;
    esac
    "$bin" "${args[@]}" > "$tmp/stdout" 2> "$tmp/stderr"
    local rc=$?
    check "$label ($cmd) exits 2 (got $rc)" test $rc -eq 2
    check "$label ($cmd) says: $want" grep -q -- "$want" "$tmp/stderr"
    check "$label ($cmd) is one line" test "$(wc -l < "$tmp/stderr")" -eq 1
    check "$label ($cmd) prints nothing on stdout" test ! -s "$tmp/stdout"
    check "$label ($cmd) writes nothing" test ! -e "$out"
  done
}
printf 'not an ELF file\n' > "$tmp/libhopslope_text.so"
refused missing "No such file or directory" "$tmp/no_such_plugin.so"
refused not_a_library "is not a loadable shared library" "$tmp/libhopslope_text.so"
refused directory "not a regular file\|Is a directory" "$tmp"
refused no_entry "it has no entry point 'hopslope_engine_plugin'" "$dir/libhopslope_no_entry.so"
refused abi "was built for hopslope plugin ABI $((abi + 1)), this hopslope .* has ABI $abi" "$dir/libhopslope_broken_abi.so"
refused layout "layout fingerprint differs" "$dir/libhopslope_broken_layout.so"
refused clash "engine 'core' (from .*libhopslope_clash.so) clashes with the built-in engine" "$dir/libhopslope_clash.so"
run_engine=broken refused throwing "engine 'broken' from .*: its factory failed: simulated failure" "$dir/libhopslope_throwing.so"
refused twice "is loaded twice" "$good" --plugin "$good"
refused unknown_name "no plugin 'no_such_engine'" no_such_engine

# A plugin path with shell metacharacters is only a file name: nothing runs it.
evil="$tmp/x'; touch PWNED; echo '.so"
cp "$good" "$evil"
(cd "$tmp" && "$bin" conformance --plugin "$evil" --check ReportsItsSettings > /dev/null 2>&1)
check "a path with shell metacharacters loads as a file" test $? -eq 0
check "and runs nothing" test ! -e "$tmp/PWNED"

# The search path: HOPSLOPE_PLUGIN_PATH comes before the binary's plugin folder.
mkdir -p "$tmp/pp"
cp "$dir/libhopslope_broken_abi.so" "$tmp/pp/libhopslope_core_plugin.so"
HOPSLOPE_PLUGIN_PATH="$tmp/pp" "$bin" conformance --engine core_plugin > /dev/null 2> "$tmp/err"
check "HOPSLOPE_PLUGIN_PATH is searched first (exit 2)" test $? -eq 2
check "HOPSLOPE_PLUGIN_PATH is searched first (its file)" grep -q "pp/libhopslope_core_plugin.so' was built for hopslope plugin ABI $((abi + 1))" "$tmp/err"
cp "$good" "$tmp/pp/libhopslope_core_plugin.so"
HOPSLOPE_PLUGIN_PATH="/nonexistent:$tmp/pp" "$bin" run --engine core_plugin --set duration_s=0.05 > "$tmp/run.txt" 2>&1
check "run --engine finds a plugin in HOPSLOPE_PLUGIN_PATH" test $? -eq 0

# sweep --plugin: the plugin's engine on the engine axis of the spec and through --engines;
# core_plugin's results equal core's (the same physics); without the plugin the spec is
# refused (exit 2, one line naming --plugin, nothing written).
cat > "$tmp/sweep.json" <<'EOF'
{"name": "plugin_smoke", "engines": ["core", "core_plugin"], "controls": ["both"], "set": {"duration_s": 0.05},
 "axes": [{"key": "slope_deg", "values": [20, 30]}]}
EOF
"$bin" sweep "$tmp/sweep.json" --plugin "$good" --jobs 2 --out "$tmp/sw" --no-plots > "$tmp/sw.txt" 2>&1
check "sweep --plugin exits 0" test $? -eq 0 || cat "$tmp/sw.txt"
check "sweep --plugin: core_plugin's drifts equal core's, case by case" "$py" - "$tmp/sw/results/results.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[0] != '#'))
by = {(r["engine"], r["slope_deg"]): r["drift_m"] for r in rows}
ok = len(rows) == 4 and all(by[("core", s)] == by[("core_plugin", s)] for s in ("20", "30"))
sys.exit(0 if ok else 1)
EOF
"$bin" sweep "$tmp/sweep.json" --engines core_plugin --plugin "$good" --jobs 1 --json > "$tmp/sw2.json" 2>&1
check "sweep --engines <plugin engine> --plugin exits 0" test $? -eq 0
"$bin" sweep "$tmp/sweep.json" --jobs 1 --out "$tmp/sw3" > "$tmp/sw3.out" 2> "$tmp/sw3.err"
check "sweep without the plugin: exit 2" test $? -eq 2
check "... one line naming --plugin" bash -c "[ \$(wc -l < '$tmp/sw3.err') -eq 1 ] && grep -q -- '--plugin' '$tmp/sw3.err'"
check "... nothing written" test ! -e "$tmp/sw3"

echo "plugin_cli: $pass passed, $fail failed"
test "$fail" -eq 0
