#!/usr/bin/env bash
# The exit-status contract (README "Exit status", every --help), per subcommand, from a
# table: for EVERY subcommand `hopslope --help` lists (and those of `sweep --help`), a
# row with a bad-input invocation (exit 2, one line starting "hopslope:", nothing written
# into its --out: the folder does not exist after), a good minimal one (exit 0) and, for a
# subcommand that writes a folder, the same into a read-only file system (exit 1, one
# "hopslope:" line naming the error, nothing published). A subcommand listed without a row fails.
# The read-only file system is a tmpfs mounted read-only in a private mount namespace
# (unshare -rm); where user namespaces are not allowed, those rows are skipped, with a
# line saying so.
# Usage: exit_status_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH
export HOPSLOPE_PYTHON=/bin/true  # the plot steps "succeed" at once; plots are tested elsewhere
short="--set duration_s=0.01"

# ---- Fixtures: a small sweep spec, a run result, a sweep folder. ----
cat > "$tmp/spec.json" <<JSON
{"name": "es", "scenario": "slope30", "set": {"duration_s": 0.01},
 "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10, 20]}]}
JSON
printf '{"name": "es", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10]}], "bogus": 1}' > "$tmp/badspec.json"
mkdir -p "$tmp/fix"
"$bin" run $short --no-plots --out "$tmp/fix/runres" > /dev/null 2>&1
check "fixture: a run result" test -s "$tmp/fix/runres/run.json"
"$bin" sweep "$tmp/spec.json" --no-plots --out "$tmp/fix/sw" > /dev/null 2>&1
check "fixture: a sweep folder" test -s "$tmp/fix/sw/results/results.csv"

# ---- Read-only destinations: a private mount namespace. ----
ro_ok=0
if unshare -rm true 2> /dev/null; then ro_ok=1; fi
# in_ro_tmpfs DIR CMD...: CMD with a read-only (empty) tmpfs on DIR.
in_ro_tmpfs() {
  local d=$1; shift
  mkdir -p "$d"
  unshare -rm sh -c 'mount -t tmpfs -o ro,size=64k tmpfs "$0" && exec "$@"' "$d" "$@"
}
# in_ro_bind DIR CMD...: CMD with DIR (and what it holds) bind-mounted read-only on itself.
in_ro_bind() {
  local d=$1; shift
  unshare -rm sh -c 'mount --bind "$0" "$0" && mount -o remount,ro,bind "$0" && exec "$@"' "$d" "$@"
}

# ---- The table: NAME | bad input (args) | good (args) | read-only form. ----
# OUT in an argument is replaced by a fresh folder path (which must not exist after a bad
# input); RO by a path inside the read-only tmpfs; ROBIND by a result folder whose parent
# is read-only. "-" in the read-only column: the subcommand writes no folder.
rows=(
  "run|run $short --set bogus_key=1 --out OUT|run $short --no-plots --out OUT|run $short --no-plots --out RO"
  "paper|paper --tilts 0 $short --set duration_s=-1 --out OUT|paper --tilts 0 $short --no-plots --out OUT|paper --tilts 0 $short --no-plots --out RO"
  "compare|compare --engines core,nosuch --tilts 0 $short --out OUT|compare --engines core --tilts 0 $short --no-plots --out OUT|compare --engines core --tilts 0 $short --no-plots --out RO"
  "bench|bench --engines core $short --repeat 0 --out OUT|bench --engines core $short --no-plots --out OUT|bench --engines core $short --no-plots --out RO"
  "conformance|conformance --engine nosuch|conformance --engine core --check FreeFlightCentreOfMassOnTheParabola|-"
  "plot|plot $tmp/no_such_result|plot FIXRUN|plot ROBIND"
  "params|params --plugin nosuch|params|-"
  "engines|engines --plugin nosuch|engines|-"
  "controllers|controllers --plugin nosuch|controllers|-"
  "sweep|sweep $tmp/badspec.json --out OUT|sweep $tmp/spec.json --no-plots --out OUT|sweep $tmp/spec.json --no-plots --out RO"
  "sweep merge|sweep merge $tmp/no_such_sweep --out OUT|sweep merge $tmp/fix/sw --no-plots --out OUT|sweep merge $tmp/fix/sw --no-plots --out RO"
  "sweep plot|sweep plot $tmp/no_such_sweep|sweep plot FIXSWEEP|sweep plot ROSWEEP"
  "export|export --engine bullet --out OUT|export --engine mujoco --out $tmp/export_good.xml|export --engine mujoco --out RO"
  "tolerance|tolerance no_such_knob --lo 0 --hi 1 --out OUT|tolerance actuator_delay_s --lo 1e-4 --hi 1e-3 $short --rounds 1 --validation-seeds 1 --jobs 1 --no-plots --out OUT|tolerance actuator_delay_s --lo 1e-4 --hi 1e-3 $short --rounds 1 --validation-seeds 1 --jobs 1 --no-plots --out RO"
)

# Every subcommand the help lists has a row (a new subcommand without one fails here).
listed() {  # the names under "Subcommands:" of a --help text
  awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^[^ ]/ {on = 0}'
}
names=$("$bin" --help | listed)
check "the help lists subcommands" test -n "$names"
for s in $("$bin" sweep --help | listed); do names="$names"$'\n'"sweep $s"; done
while IFS= read -r n; do
  [ -n "$n" ] || continue
  have=0
  for r in "${rows[@]}"; do [ "${r%%|*}" = "$n" ] && have=1; done
  check "subcommand '$n' (listed by --help) has a row in this table" test $have -eq 1
done <<< "$names"

k=0
for r in "${rows[@]}"; do
  IFS='|' read -r name bad good ro <<< "$r"
  k=$((k + 1))
  # -- bad input: exit 2, one line "hopslope: ...", nothing written into --out. --
  out="$tmp/bad$k/out"
  # shellcheck disable=SC2086
  "$bin" ${bad//OUT/$out} > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  rc=$?
  check "$name: bad input exits 2 (got $rc)" test $rc -eq 2
  check "$name: bad input: one line on stderr (got $(wc -l < "$tmp/stderr"))" test "$(wc -l < "$tmp/stderr")" -eq 1
  check "$name: bad input: the line starts 'hopslope:'" grep -q '^hopslope: ' "$tmp/stderr"
  check "$name: bad input: nothing on stdout" test ! -s "$tmp/stdout"
  check "$name: bad input: --out not created (nor anything beside it)" test ! -e "$tmp/bad$k"
  # -- good minimal invocation: exit 0 (and the folder published). --
  out="$tmp/good$k/out"
  mkdir -p "$tmp/good$k"
  g=${good//OUT/$out}
  if [[ $g == *FIXRUN* ]]; then cp -r "$tmp/fix/runres" "$tmp/good$k/runres"; g=${g//FIXRUN/$tmp/good$k/runres}; fi
  if [[ $g == *FIXSWEEP* ]]; then cp -r "$tmp/fix/sw" "$tmp/good$k/sw"; g=${g//FIXSWEEP/$tmp/good$k/sw/results}; fi
  # shellcheck disable=SC2086
  "$bin" $g > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  rc=$?
  check "$name: a good minimal invocation exits 0 (got $rc)" test $rc -eq 0 || head -3 "$tmp/stderr"
  if [[ $good == *OUT* ]]; then check "$name: ... and publishes --out" test -d "$out"; fi
  # -- read-only destination: exit 1, one line naming the error, nothing published. --
  [ "$ro" = "-" ] && continue
  if [ $ro_ok -eq 0 ]; then
    echo "SKIP: $name into a read-only file system: no user namespaces here (unshare -rm failed)"
    continue
  fi
  rodir="$tmp/ro$k"
  case $ro in
    *ROBIND*)
      mkdir -p "$rodir" && cp -r "$tmp/fix/runres" "$rodir/runres"
      before=$(cd "$rodir" && find . -type f | sort | xargs md5sum)
      # shellcheck disable=SC2086
      in_ro_bind "$rodir" "$bin" ${ro//ROBIND/$rodir/runres} > /dev/null 2> "$tmp/stderr" < /dev/null
      rc=$? ;;
    *ROSWEEP*)
      mkdir -p "$rodir" && cp -r "$tmp/fix/sw" "$rodir/sw"
      before=$(cd "$rodir" && find . -type f | sort | xargs md5sum)
      # shellcheck disable=SC2086
      in_ro_bind "$rodir" "$bin" ${ro//ROSWEEP/$rodir/sw/results} > /dev/null 2> "$tmp/stderr" < /dev/null
      rc=$? ;;
    *)
      before=""
      # shellcheck disable=SC2086
      in_ro_tmpfs "$rodir" "$bin" ${ro//RO/$rodir/out} > /dev/null 2> "$tmp/stderr" < /dev/null
      rc=$? ;;
  esac
  check "$name: a read-only destination exits 1 (got $rc)" test $rc -eq 1
  # (a command's own progress lines may come first: sweep merge counts the records it read)
  check "$name: read-only: one 'hopslope:' line (got $(grep -c '^hopslope' "$tmp/stderr"))" \
    test "$(grep -c '^hopslope' "$tmp/stderr")" -eq 1
  check "$name: read-only: it names the error and says nothing was written" \
    grep -q '^hopslope: .*Read-only file system.*nothing written' "$tmp/stderr" || cat "$tmp/stderr"
  after=$(cd "$rodir" && find . -type f | sort | xargs -r md5sum)
  check "$name: read-only: nothing changed there" test "$before" = "$after"
done

echo "exit_status: $pass passed, $fail failed"
test "$fail" -eq 0
