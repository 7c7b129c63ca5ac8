#!/usr/bin/env bash
# The installed SDK as a plugin author meets it: `cmake --install` into a temporary prefix,
# the example plugin (examples/core-plugin) configured and built out of tree against that
# prefix only (find_package(hopslope CONFIG)), installed beside it, then loaded by the
# installed hopslope: by name from <prefix>/lib/hopslope/plugins, through conformance and
# a short compare.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER BUILD_TYPE "CXX_FLAGS"
set -u
. "$(dirname "$0")/sdk_harness.sh"  # $build $src $cxx $type $flags, $prefix installed
for f in bin/hopslope share/hopslope/plot.py share/hopslope/plot_accuracy.py include/hopslope/engine.hpp \
         include/hopslope/plugin.hpp include/hopslope/version.hpp include/hopslope/hopper.hpp \
         include/hopslope/model.hpp include/hopslope/params.hpp include/hopslope/conformance.hpp \
         include/hopslope/conformance_tolerances.hpp lib/libhopslope_core.a lib/libhopslope_engine_iface.a \
         lib/cmake/hopslope/hopslopeConfig.cmake lib/cmake/hopslope/HopslopeEnginePlugin.cmake; do
  check "installed $f" test -e "$prefix/$f"
done

# Out of tree: a copy of the example folder, nothing of the source or build tree on any path.
cp -r "$src/examples/core-plugin" "$tmp/plugin-src"
cmake -S "$tmp/plugin-src" -B "$tmp/plugin-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE="$type" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_INSTALL_PREFIX="$prefix" > "$tmp/configure.log" 2>&1
check "the example configures against the installed package" test $? -eq 0 || cat "$tmp/configure.log"
cmake --build "$tmp/plugin-build" > "$tmp/build.log" 2>&1
check "the example builds" test $? -eq 0 || cat "$tmp/build.log"
check "its build used no header of the source tree" bash -c "! grep -rqF -- '$src/' '$tmp/plugin-build/build.ninja'"
cmake --install "$tmp/plugin-build" > "$tmp/install2.log" 2>&1
check "the example installs" test -e "$prefix/lib/hopslope/plugins/libhopslope_core_plugin.so"

hopslope="$prefix/bin/hopslope"
"$hopslope" conformance --engine core_plugin > "$tmp/conf.txt" 2> "$tmp/conf.err"
check "installed hopslope: conformance --engine core_plugin exits 0" test $? -eq 0 || cat "$tmp/conf.txt" "$tmp/conf.err"
check "installed hopslope: 17 of 17 checks passed" grep -q "^17 of 17 checks passed" "$tmp/conf.txt"
check "loaded from the install's plugin folder" grep -q "plugin $prefix/bin/../lib/hopslope/plugins/libhopslope_core_plugin.so\|plugin .*prefix/lib/hopslope/plugins/libhopslope_core_plugin.so" "$tmp/conf.txt"
"$hopslope" compare --engines core,core_plugin --tilts 0 --set duration_s=0.2 --out "$tmp/cmp" > "$tmp/cmp.txt" 2>&1
check "installed hopslope: compare with the plugin exits 0" test $? -eq 0 || cat "$tmp/cmp.txt"
check "compare wrote the plugin's runs" test -s "$tmp/cmp/traj_core_plugin_both.csv"
check "compare's plots ran from the installed share/hopslope" test -s "$tmp/cmp/paths.png"

echo "install: $pass passed, $fail failed"
test "$fail" -eq 0
