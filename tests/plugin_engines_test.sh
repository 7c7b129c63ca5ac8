#!/usr/bin/env bash
# The engines built as plugins (HOPSLOPE_ENGINE_<NAME>=PLUGIN: siconos and simbody by
# default) as a researcher meets them after ./setup.sh: not linked into hopslope (their SDKs'
# LAPACK and OpenBLAS are not in the binary), listed by `engines --all` from the build's
# lib/hopslope/plugins, and run by compare when named, with their settings in the output.
# Usage: plugin_engines_test.sh path/to/hopslope NAME... (skips, 77, with no name: no SDK found)
set -u
bin=$1
shift
[ $# -gt 0 ] || { echo "plugin_engines: SKIPPED: no engine was built as a plugin (SDKs not found)"; exit 77; }
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
plugin_dir=$(cd "$(dirname "$bin")/../lib/hopslope/plugins" && pwd)

needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
check "readelf lists the binary's libraries" test -n "$needed"
bad=$(echo "$needed" | grep -Ei 'blas|lapack|simtk|siconos')
check "hopslope links none of the plugin engines' SDKs (found: $bad)" test -z "$bad"

"$bin" engines > "$tmp/engines.txt"
"$bin" engines --all > "$tmp/all.txt"
check "engines --all exits 0" test $? -eq 0
list=core
for e in "$@"; do
  check "$e: not in the built-in list" bash -c "! grep -q '^$e ' '$tmp/engines.txt'"
  check "$e: engines --all lists it from $plugin_dir" grep -q "^$e .*\[plugin $plugin_dir/libhopslope_$e.so\]" "$tmp/all.txt"
  list=$list,$e
done

# compare names them: each loaded by name, run, and its settings written into the output.
"$bin" compare --engines "$list" --set duration_s=0.3 --no-plots --out "$tmp/cmp" > "$tmp/cmp.txt" 2> "$tmp/cmp.err"
check "compare --engines $list exits 0 ($(head -c 300 "$tmp/cmp.err"))" test $? -eq 0
$py - "$tmp/cmp/runs.json" "$@" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))
runs = runs["runs"] if isinstance(runs, dict) else runs
for e in sys.argv[2:]:
    mine = [r for r in runs if r["engine"] == e]
    assert {r["control"] for r in mine} >= {"none", "step1", "both"}, (e, [r["control"] for r in mine])
    assert all(r["status"] == "ok" for r in mine), (e, [r["status"] for r in mine])
    assert all(any(k.startswith(e + ".") for k in r["engine_settings"]) for r in mine), e
PY
check "compare: every mode of each plugin engine ran, ok, with its <engine>.* settings recorded" test $? -eq 0
for e in "$@"; do
  check "$e: a row of the printed table" grep -q "^  $e  *both " "$tmp/cmp.txt"
done
check "compare --no-plots: report.md links no plot" bash -c "! grep -q '^!\[' '$tmp/cmp/report.md'"

echo "plugin_engines: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
