# The harness of the tests that build a plugin against an installed hopslope (sourced, not
# run): the shell harness, the arguments BUILD_DIR SOURCE_DIR CXX_COMPILER BUILD_TYPE
# "CXX_FLAGS" as $build $src $cxx $type $flags, and `cmake --install` of BUILD_DIR into a
# temporary prefix, $prefix (checked).
build=$1
src=$2
cxx=$3
type=$4
flags=$5
. "$(dirname "${BASH_SOURCE[0]}")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
prefix="$tmp/prefix"

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1
check "cmake --install exits 0" test $? -eq 0 || cat "$tmp/install.log"
