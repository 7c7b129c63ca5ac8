#!/usr/bin/env bash
# Mutated sweep specs through the binary: `spec_fuzz --write` makes N mutations of its small
# built-in spec (bytes flipped, inserted, deleted, JSON tokens spliced in; 0.01 s runs, so a
# spec that loads runs at once), and each is run as `hopslope sweep SPEC --json --jobs 1`.
# Every exit must be 0 (it ran) or 2 with exactly one line on stderr, "hopslope: bad
# input: ..."; nothing else (1, a signal, a second line). A run still going after 20 s is
# stopped with SIGINT and counted apart (it says nothing about its exit); at most a few may.
# Usage: spec_fuzz_cli.sh path/to/hopslope path/to/spec_fuzz [N]
set -u
bin=$1
fuzz=$2
n=${3:-150}
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
ldd "$bin" 2> /dev/null | grep -q libasan && n=$((n / 3))  # each start costs ~0.3 s under ASan
mkdir -p "$tmp/specs"
"$fuzz" --write "$tmp/specs" "$n" --seed 29 > /dev/null
check "spec_fuzz wrote $n specs" test "$(ls "$tmp/specs" | wc -l)" -eq "$n"
ran=0 refused=0 slow=0 bad=0
for f in "$tmp/specs"/*.json; do
  timeout -s INT 20 "$bin" sweep "$f" --json --jobs 1 > /dev/null 2> "$tmp/stderr" < /dev/null
  rc=$?
  case $rc in
    0) ran=$((ran + 1)) ;;
    2)
      if [ "$(wc -l < "$tmp/stderr")" -eq 1 ] && grep -q '^hopslope: bad input: ' "$tmp/stderr"; then
        refused=$((refused + 1))
      else
        bad=$((bad + 1)); echo "  $f: exit 2 but not one 'hopslope: bad input' line:"; head -3 "$tmp/stderr"
      fi ;;
    124|130) slow=$((slow + 1)) ;;
    *) bad=$((bad + 1)); echo "  $f: exit $rc: $(head -2 "$tmp/stderr")" ;;
  esac
done
echo "  $n mutated specs: $ran ran (exit 0), $refused refused in one line (exit 2), $slow stopped after 20 s, $bad other"
check "$n mutated specs through the binary: exits only 0 or 2, every 2 one line" test $bad -eq 0
check "... both outcomes met (the mutations reach the parser and past it)" test $ran -gt 0 -a $refused -gt 0
check "... at most 3 stopped for time" test $slow -le 3

echo "spec_fuzz_cli: $pass passed, $fail failed"
test "$fail" -eq 0
