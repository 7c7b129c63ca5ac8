#!/usr/bin/env bash
# The DART engine plugin (examples/dart-plugin) as its author builds it: hopslope installed
# into a temporary prefix, the example copied out of the tree and configured with only
# find_package(hopslope) and find_package(DART), built, installed into the prefix, then run
# by the installed hopslope: `conformance` (every check must pass), and `compare`, `bench`
# and `sweep`, each with --plugin, as a plugin needs no change to the tree to appear there.
# Skips (exit 77, ctest SKIP_RETURN_CODE) when DART's CMake package is not installed
# (Debian libdart-dev; setup.sh installs it, so CI runs this test).
# Usage: dart_plugin_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER BUILD_TYPE "CXX_FLAGS"
set -u
. "$(dirname "$0")/sdk_harness.sh"  # $build $src $cxx $type $flags, $prefix installed

cp -r "$src/examples/dart-plugin" "$tmp/dart-src"
cmake -S "$tmp/dart-src" -B "$tmp/dart-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE="$type" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_INSTALL_PREFIX="$prefix" > "$tmp/configure.log" 2>&1
configured=$?
if [ $configured -ne 0 ] && grep -q 'provided by "DART"' "$tmp/configure.log"; then
  echo "SKIPPED: DART's CMake package (DARTConfig.cmake, Debian libdart-dev 6.12) is not installed;"
  echo "         ./setup.sh deps installs it (with libdart-external-ikfast-dev)"
  exit 77
fi
check "the DART example configures against the installed hopslope and DART" test $configured -eq 0 ||
  cat "$tmp/configure.log"
start=$(date +%s)
cmake --build "$tmp/dart-build" > "$tmp/build.log" 2>&1
check "the DART example builds" test $? -eq 0 || cat "$tmp/build.log"
echo "dart plugin: compiled and linked in $(( $(date +%s) - start )) s"
check "its build used no header of the source tree" bash -c "! grep -rqF -- '$src/' '$tmp/dart-build/build.ninja'"
cmake --install "$tmp/dart-build" > "$tmp/install2.log" 2>&1
plugin="$prefix/lib/hopslope/plugins/libhopslope_dart.so"
check "the DART example installs" test -e "$plugin"
check "the plugin exports only the entry point" \
  bash -c "[ \"\$(nm -D --defined-only '$plugin' | awk '\$2 ~ /^[TDBRV]\$/ {print \$3}' | grep -v '^_' | sort -u)\" = hopslope_engine_plugin ]"

hopslope="$prefix/bin/hopslope"
"$hopslope" engines --plugin "$plugin" > "$tmp/engines.txt" 2>&1
check "engines lists dart from the plugin" grep -q "^dart .*\[plugin $plugin\]\|dart.*plugin" "$tmp/engines.txt" ||
  cat "$tmp/engines.txt"

"$hopslope" params --plugin "$plugin" > "$tmp/params.txt" 2>&1
check "params --plugin lists dart's option table" bash -c "[ \$(grep -cE '^dart\.(use_kinetic_mu|collision_detector|lcp_solver|pgs_iterations|box_half_extent) ' '$tmp/params.txt') -eq 5 ]" ||
  cat "$tmp/params.txt"

# Conformance: found by name in the install's plugin folder; every check passes with the
# tolerances the plugin declares (examples/dart-plugin/ENGINE.md gives each measure).
start=$(date +%s)
"$hopslope" conformance --engine dart --json > "$tmp/conf.json" 2> "$tmp/conf.err"
rc=$?
echo "dart plugin: conformance in $(( $(date +%s) - start )) s"
check "conformance --engine dart exits 0" test $rc -eq 0 || { cat "$tmp/conf.err"; head -c 4000 "$tmp/conf.json"; }
check "conformance: every check passed, each measure within its tolerance" "$py" - "$tmp/conf.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
checks = d["checks"]
ok = len(checks) >= 14 and all(c["passed"] for c in checks)
for c in checks:
    for m in c.get("measures", []):
        if abs(m["value"]) > m["tolerance"] or not m["passed"]:
            ok = False
            print("measure out of tolerance:", c["name"], m)
    if not c["passed"]:
        print("failed:", c["name"], c.get("failures"))
sys.exit(0 if ok else 1)
EOF

# compare: the plugin beside a built-in engine; its run objects carry its settings.
"$hopslope" compare --plugin "$plugin" --engines core,dart --tilts 0 --set duration_s=0.2 --out "$tmp/cmp" --no-plots \
  > "$tmp/cmp.txt" 2>&1
check "compare --plugin exits 0" test $? -eq 0 || cat "$tmp/cmp.txt"
check "compare wrote dart's runs" test -s "$tmp/cmp/traj_dart_both.csv"
check "compare's runs of dart are healthy and carry dart.* settings" "$py" - "$tmp/cmp/runs.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
runs = [r for r in d if r.get("engine") == "dart"]
keys = {k for r in runs for k in r.get("engine_settings", {})}
need = {"dart.collision_detector", "dart.lcp_solver", "dart.use_kinetic_mu", "dart.version"}
sys.exit(0 if len(runs) >= 3 and need <= keys and all(r.get("status") == "ok" for r in runs) else 1)
EOF

# bench and sweep: --plugin, nothing else.
"$hopslope" bench --plugin "$plugin" --engines dart --set duration_s=0.05 > "$tmp/bench.txt" 2>&1
check "bench --plugin exits 0 and reports dart's steps/s for its 4 cases" \
  bash -c "[ \$(grep -cE '^ *dart +(flight|whole)/(none|both) +10000 +[0-9.]+ +[0-9.]+e\+0[4-9] ' '$tmp/bench.txt') -eq 4 ]" ||
  cat "$tmp/bench.txt"
cat > "$tmp/sweep.json" <<'EOF'
{"name": "dart_smoke", "engines": ["dart"], "controls": ["both"], "set": {"duration_s": 0.05},
 "axes": [{"key": "dart.lcp_solver", "values": [0, 1]}]}
EOF
"$hopslope" sweep "$tmp/sweep.json" --plugin "$plugin" --jobs 2 --out "$tmp/sweep" --no-plots > "$tmp/sweep.txt" 2>&1
check "sweep --plugin exits 0" test $? -eq 0 || cat "$tmp/sweep.txt"
check "sweep ran both dart cases" bash -c "[ \$(grep -vc '^#' '$tmp/sweep/results/results.csv') -eq 3 ]"
"$hopslope" sweep "$tmp/sweep.json" --jobs 1 > "$tmp/sweep_noplugin.txt" 2> "$tmp/sweep_noplugin.err"
check "sweep without --plugin refuses the spec's engine dart (exit 2)" test $? -eq 2
check "... naming --plugin" grep -q "plugin" "$tmp/sweep_noplugin.err"

echo "dart_plugin: $pass passed, $fail failed"
test "$fail" -eq 0
