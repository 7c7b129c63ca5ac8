#!/usr/bin/env bash
# Design rules that a compiler does not check:
#  1. an engine SDK's headers are included only inside that engine's folder;
#  2. no engine is named in the engine-agnostic code (core/, scenarios/, run/, tools/, the
#     engine interface), so adding an engine touches only its folder and one registry line;
#  3. the arrows point down: core <- engines <- run <- tools; no engine includes a bench/
#     header, bench/ includes no tools/ header, and neither run/ nor tools/ reaches into a
#     src/ folder for its includes.
# Usage: layout_test.sh SOURCE_DIR
set -u
root=$1
cd "$root" || exit 1
pass=0
fail=0
check() { local name=$1; shift; if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name"; fi; }

std_or_project='^(hopslope/|gtest/|gmock/|benchmark/|CLI/|nlohmann/|[a-z_0-9]+$|[a-z_0-9]+\.h$|sys/|bits/|experimental/)'
for dir in engines/*/; do
  name=$(basename "$dir")
  case "$name" in include|src|core) continue ;; esac
  # The SDK headers this adapter includes (anything not standard or the project's own).
  mapfile -t sdk < <(grep -rhoE '^#include <[^>]+>' "$dir" --include='*.cpp' --include='*.hpp' --include='*.h' \
                     | sed -E 's/#include <(.*)>/\1/' | grep -vE "$std_or_project" | sort -u)
  check "$name: adapter includes its SDK" test ${#sdk[@]} -gt 0
  for h in "${sdk[@]}"; do
    outside=$(grep -rlF "#include <$h>" core engines run scenarios tools tests bench --include='*.cpp' --include='*.hpp' \
              --include='*.h' 2>/dev/null | grep -v "^engines/$name/")
    check "$name: <$h> included only in engines/$name/ (also in: $outside)" test -z "$outside"
  done
  # The engine's name does not appear in the engine-agnostic sources.
  # (in code, not in comments: `//` comments are stripped first)
  named=""
  while IFS= read -r f; do
    sed 's://.*$::' "$f" | grep -qiw -- "$name" && named="$named $f"
  done < <(find core scenarios run tools bench engines/include engines/src -name '*.cpp' -o -name '*.hpp' -o -name '*.in')
  check "$name: not named in engine-agnostic code (named in: $named)" test -z "$named"
  # Exactly one registry line.
  lines=$(grep -cE "^hopslope_engine\($name " engines/CMakeLists.txt)
  check "$name: one hopslope_engine() line" test "$lines" -eq 1
done
# 3. The arrows.
mapfile -t bench_headers < <(cd bench && ls *.hpp 2>/dev/null)
for h in "${bench_headers[@]}"; do
  up=$(grep -rlE "#include [\"<](bench/)?$h[\">]" engines --include='*.cpp' --include='*.hpp' 2>/dev/null)
  check "engines/ includes no bench/ header ($h in: $up)" test -z "$up"
done
mapfile -t tools_headers < <(cd tools/include && ls hopslope/*.hpp 2>/dev/null)
for h in "${tools_headers[@]}"; do
  up=$(grep -rlF "#include \"$h\"" bench core engines run --include='*.cpp' --include='*.hpp' 2>/dev/null)
  check "no tools/ header below tools ($h in: $up)" test -z "$up"
done
mapfile -t run_headers < <(cd run/include && ls hopslope/*.hpp 2>/dev/null)
for h in "${run_headers[@]}"; do
  up=$(grep -rlF "#include \"$h\"" core engines/include engines/src --include='*.cpp' --include='*.hpp' 2>/dev/null)
  check "no run/ header in core/ or the engine interface ($h in: $up)" test -z "$up"
done
for cm in run/CMakeLists.txt tools/CMakeLists.txt; do
  into_src=$(grep -nE 'include_directories\(.*/src' "$cm")
  check "$cm: no include path into a src/ folder ($into_src)" test -z "$into_src"
done
echo "layout: $pass passed, $fail failed"
test "$fail" -eq 0
