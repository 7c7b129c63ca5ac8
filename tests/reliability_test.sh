#!/usr/bin/env bash
# The README's reliability promises, each as a user would test it: no input reaches a
# shell; output is all-or-nothing (SIGKILL at each step of publishing, SIGINT/SIGTERM,
# concurrent runs, planted symbolic links, stale files); every write is checked; bad
# files and values are refused in one line; a run that blew up says so.
# Usage: reliability_test.sh path/to/hopslope path/to/scenario_fuzz
set -u
bin=$1
fuzz=$2
. "$(dirname "$0")/shell_harness.sh"
short=(--set duration_s=0.05)
engines=$("$bin" engines | awk '{print $1}')
has_engine() { echo "$engines" | grep -qx "$1"; }
asan=0
ldd "$bin" 2>/dev/null | grep -q libasan && asan=1

# Stand-ins for python3: they see the argument vector the plot step gets.
cat > "$tmp/fakeplot" <<'SH'
#!/bin/bash
case "$1" in  # report.html's helper: report_html.py DIR ...
  */report_html.py) printf '%s\n' "$@" >> "$(dirname "$0")/plot.args"; : > "$2/report.html"; exit 0 ;;
esac
out=""; prev=""
for a in "$@"; do [ "$prev" = "--out" ] && out=$a; prev=$a; done
printf '%s\n' "$@" > "$(dirname "$0")/plot.args"
echo "noise from the plot step on its stdout"
: > "$out/paths.png"; : > "$out/drift.png"
SH
cat > "$tmp/slowplot" <<'SH'
#!/bin/bash
echo $$ > "$(dirname "$0")/slow.pid"
sleep "${SLOW_S:-30}"
case "$1" in */report_html.py) : > "$2/report.html"; exit 0 ;; esac
out=""; prev=""
for a in "$@"; do [ "$prev" = "--out" ] && out=$a; prev=$a; done
: > "$out/paths.png"; : > "$out/drift.png"
SH
printf '#!/bin/bash\nkill -9 $$\n' > "$tmp/killedplot"
chmod +x "$tmp/fakeplot" "$tmp/slowplot" "$tmp/killedplot"
wait_for_file() { for _ in $(seq 200); do [ -e "$1" ] && return 0; sleep 0.05; done; return 1; }

# A complete `run` result with this tilt: run.json, trajectory.csv, the marker, nothing else
# (plus the two PNGs and report.html when plots were made).
run_result_is() {  # DIR TILT [pngs]
  $py - "$@" <<'PY'
import json, os, sys
d, tilt = sys.argv[1], float(sys.argv[2])
want = {"run.json", "trajectory.csv", ".hopslope-result"} | ({"paths.png", "drift.png", "report.html"} if len(sys.argv) > 3 else set())
names = set(os.listdir(d))
assert names == want, names
j = json.load(open(os.path.join(d, "run.json")))
assert j["params"]["tilt_deg"] == tilt, j["params"]["tilt_deg"]
rows = [l for l in open(os.path.join(d, "trajectory.csv")).read().splitlines() if l[0] != "#"]
assert rows[0].startswith("t_s,") and len(rows) == j["steps"] // 100 + 2, (len(rows), j["steps"])
PY
}
leftovers() { ls -A "$1" | grep -c 'hopslope-' ; }  # temporary folders and locks beside a result

# ---- No shell: a path with quotes and a command in it is only a path. ----
weird="$tmp/x'; touch $tmp/PWNED; echo '"
HOPSLOPE_PYTHON="$tmp/fakeplot" "$bin" run "${short[@]}" --json --out "$weird" > "$tmp/q.json" 2> /dev/null
check "quoted path: exit 0" test $? -eq 0
check "what the plot step prints does not reach stdout" $py -c "import json, sys; json.load(open(sys.argv[1]))" "$tmp/q.json"
check "quoted path: no command ran" test ! -e "$tmp/PWNED"
check "quoted path: the result is in the folder of that name" run_result_is "$weird" 0.006 pngs
check "plot script found beside the binary" grep -qx "$(cd "$(dirname "$bin")/.." && pwd)/share/hopslope/plot.py" "$tmp/plot.args"
builddir=$(cd "$(dirname "$bin")/.." && pwd)
if cmake --install "$builddir" --prefix "$tmp/inst" > /dev/null 2>&1; then
  HOPSLOPE_PYTHON="$tmp/fakeplot" "$tmp/inst/bin/hopslope" run "${short[@]}" --out "$tmp/inst_out" > /dev/null 2>&1
  check "installed binary: plots run" test $? -eq 0
  check "installed binary: its own plot script" grep -qx "$tmp/inst/share/hopslope/plot.py" "$tmp/plot.args"
else
  check "cmake --install works" false
fi
HOPSLOPE_PYTHON=/bin/false "$bin" run "${short[@]}" --out "$tmp/plotfail" > /dev/null 2> "$tmp/stderr"
# A picture never costs the data: the folder is published with its data and a note, exit 1.
check "failed plot: exit 1" test $? -eq 1
check "failed plot: says how it failed" grep -q "exited with status 1" "$tmp/stderr"
check "failed plot: the data are published" test -s "$tmp/plotfail/run.json" -a -s "$tmp/plotfail/trajectory.csv"
check "failed plot: PLOTS-FAILED.txt names the plots and report.html" \
  sh -c "grep -q '^- plots: .*exited with status 1' '$tmp/plotfail/PLOTS-FAILED.txt' && grep -q '^- report.html: ' '$tmp/plotfail/PLOTS-FAILED.txt'"
HOPSLOPE_PYTHON="$tmp/killedplot" "$bin" run "${short[@]}" --out "$tmp/plotkilled" > /dev/null 2> "$tmp/stderr"
check "killed plot: exit 1" test $? -eq 1
check "killed plot: says it was killed" grep -q "killed by signal 9" "$tmp/stderr"
check "killed plot: the data are published, with the note" test -s "$tmp/plotkilled/run.json" -a -s "$tmp/plotkilled/PLOTS-FAILED.txt"
printf '#!/bin/bash\necho "Traceback: matplotlib is broken" >&2\nexit 1\n' > "$tmp/brokenplot"
chmod +x "$tmp/brokenplot"
HOPSLOPE_PYTHON="$tmp/brokenplot" "$bin" run "${short[@]}" --out "$tmp/plotbroken" > /dev/null 2> "$tmp/stderr"
check "broken plot: exit 1" test $? -eq 1
check "broken plot: what it printed reaches stderr" grep -q "matplotlib is broken" "$tmp/stderr"
check "broken plot: and the note" grep -q "    Traceback: matplotlib is broken" "$tmp/plotbroken/PLOTS-FAILED.txt"

# ---- SIGKILL at each step of publishing: the old result or the new one, whole; at most
# one temporary folder, removed by the next run. ----
for point in staged file files exchanged; do
  d="$tmp/kill_$point/res"
  mkdir -p "$tmp/kill_$point"
  "$bin" run "${short[@]}" --set tilt_deg=0.001 --no-plots --out "$d" > /dev/null
  # (through sh, so that the shell running this test does not print "Killed")
  HOPSLOPE_TEST_KILL_AT=$point sh -c '"$@" > /dev/null 2>&1; exit $?' sh "$bin" run "${short[@]}" --set tilt_deg=0.002 \
    --no-plots --out "$d"
  rc=$?
  check "kill at $point: killed (137, got $rc)" test $rc -eq 137
  if [ "$point" = exchanged ]; then
    check "kill at $point: the new result, whole" run_result_is "$d" 0.002
  else
    check "kill at $point: the old result, whole" run_result_is "$d" 0.001
  fi
  check "kill at $point: at most one temporary folder" test "$(ls -A "$tmp/kill_$point" | grep -c 'hopslope-new')" -le 1
  "$bin" run "${short[@]}" --set tilt_deg=0.003 --no-plots --out "$d" > /dev/null 2>&1
  check "kill at $point: the next run publishes" run_result_is "$d" 0.003
  check "kill at $point: and cleans up" test "$(leftovers "$tmp/kill_$point")" -eq 0
done

# ---- SIGINT / SIGTERM: stop, clean up, 130 / 143, the old result untouched. ----
d="$tmp/int/res"
mkdir -p "$tmp/int"
"$bin" run "${short[@]}" --set tilt_deg=0.001 --no-plots --out "$d" > /dev/null
long_engine=core
has_engine ode && long_engine=ode
env --default-signal=INT "$bin" compare --engines "$long_engine" --tilts 0 --set duration_s=30 --no-plots --out "$d" \
  > /dev/null 2> "$tmp/stderr" &
pid=$!
sleep 1.5
check "SIGINT: still running when signalled" kill -0 $pid
t0=$(date +%s)
kill -INT $pid
wait $pid
rc=$?
check "SIGINT: exit 130 (got $rc)" test $rc -eq 130
check "SIGINT: stops within 5 s" test $(( $(date +%s) - t0 )) -le 5
check "SIGINT: says so" grep -q "interrupted by SIGINT" "$tmp/stderr"
check "SIGINT: old result untouched" run_result_is "$d" 0.001
check "SIGINT: no temporary folder" test "$(leftovers "$tmp/int")" -eq 0
rm -f "$tmp/slow.pid"
HOPSLOPE_PYTHON="$tmp/slowplot" env --default-signal=TERM "$bin" run "${short[@]}" --out "$tmp/term/res" > /dev/null 2>&1 &
pid=$!
wait_for_file "$tmp/slow.pid"
child=$(cat "$tmp/slow.pid" 2> /dev/null)
kill -TERM $pid
wait $pid
rc=$?
check "SIGTERM during the plots: exit 143 (got $rc)" test $rc -eq 143
check "SIGTERM during the plots: nothing published" test ! -e "$tmp/term/res"
check "SIGTERM during the plots: nothing left" test ! -e "$tmp/term" -o "$(ls -A "$tmp/term" 2> /dev/null | wc -l)" -eq 0
sleep 0.2
check "SIGTERM during the plots: the plot process is stopped too" test -n "$child" && ! kill -0 "$child" 2> /dev/null

# ---- Concurrent runs into one folder: one complete result; the other fails at once. ----
d="$tmp/conc/res"
rm -f "$tmp/slow.pid"
SLOW_S=3 HOPSLOPE_PYTHON="$tmp/slowplot" "$bin" run "${short[@]}" --set tilt_deg=0.001 --out "$d" > /dev/null 2>&1 &
p1=$!
wait_for_file "$tmp/slow.pid"
"$bin" run "${short[@]}" --set tilt_deg=0.002 --no-plots --out "$d" > /dev/null 2> "$tmp/stderr"
rc2=$?
wait $p1
rc1=$?
check "concurrent: the first publishes (got $rc1)" test $rc1 -eq 0
check "concurrent: the second fails (exit 1, got $rc2)" test $rc2 -eq 1
check "concurrent: and says why" grep -q "being written by another hopslope run" "$tmp/stderr"
check "concurrent: one complete result" run_result_is "$d" 0.001 pngs
pids=()
for t in 0.001 0.002 0.003 0.004; do
  "$bin" run "${short[@]}" --set tilt_deg=$t --no-plots --out "$tmp/conc4/res" > /dev/null 2>&1 &
  pids+=($!)
done
zero=0
for p in "${pids[@]}"; do wait "$p" && zero=$((zero + 1)); done
check "four at once: at least one publishes" test $zero -ge 1
check "four at once: a complete result" $py -c "
import json, os, sys
d = sys.argv[1]
assert set(os.listdir(d)) == {'run.json', 'trajectory.csv', '.hopslope-result'}
json.load(open(d + '/run.json'))" "$tmp/conc4/res"
check "four at once: nothing left over" test "$(leftovers "$tmp/conc4")" -eq 0

# ---- Planted symbolic links are never followed. ----
d="$tmp/link/res"
mkdir -p "$tmp/link"
"$bin" run "${short[@]}" --no-plots --out "$d" > /dev/null
echo keep > "$tmp/victim"
mkdir "$tmp/victimdir" && echo keep > "$tmp/victimdir/f"
ln -s "$tmp/victim" "$d/.run.json.tmp"
ln -s "$tmp/victimdir" "$tmp/link/.res.hopslope-new"
"$bin" run "${short[@]}" --set tilt_deg=0.002 --no-plots --out "$d" > /dev/null 2>&1
check "planted links: exit 0" test $? -eq 0
check "planted links: the file a link pointed at is untouched" test "$(cat "$tmp/victim")" = keep
check "planted links: the folder a link pointed at is untouched" test "$(ls "$tmp/victimdir")" = f -a "$(cat "$tmp/victimdir/f")" = keep
check "planted links: the new result" run_result_is "$d" 0.002
ln -s "$tmp/victim" "$tmp/link/.res.hopslope-lock"
"$bin" run "${short[@]}" --no-plots --out "$d" > /dev/null 2> "$tmp/stderr"
check "planted lock link: refused (exit 2)" test $? -eq 2
check "planted lock link: victim untouched" test "$(cat "$tmp/victim")" = keep
rm -f "$tmp/link/.res.hopslope-lock"
mkdir -p "$tmp/foreign" && echo mine > "$tmp/foreign/notes.txt"
"$bin" run "${short[@]}" --no-plots --out "$tmp/foreign" > /dev/null 2> "$tmp/stderr"
check "a folder of other files is not replaced (exit 2)" test $? -eq 2
check "a folder of other files keeps them" test "$(cat "$tmp/foreign/notes.txt")" = mine
ln -s "$tmp/foreign" "$tmp/outlink"
"$bin" run "${short[@]}" --no-plots --out "$tmp/outlink" > /dev/null 2>&1
check "--out a symbolic link: refused (exit 2)" test $? -eq 2

# ---- A result replaces the previous one whole: no stale files. ----
if has_engine ode; then
  d="$tmp/stale/res"
  "$bin" compare --engines core,ode --tilts 0 "${short[@]}" --no-plots --out "$d" > /dev/null 2>&1
  check "two-engine compare wrote ode trajectories" test -e "$d/traj_ode_none.csv"
  "$bin" compare --engines core --tilts 0 "${short[@]}" --no-plots --out "$d" > /dev/null 2>&1
  check "core-only compare: no stale ode files" test "$(ls "$d" | grep -c ode)" -eq 0
fi
"$bin" compare --engines core,core --tilts 0 "${short[@]}" --no-plots --out "$tmp/dup" > /dev/null 2> "$tmp/stderr"
check "--engines core,core: exit 2" test $? -eq 2
check "--engines core,core: nothing written" test ! -e "$tmp/dup"

# ---- Every write is checked. ----
for cmd in "run ${short[*]} --json" "run ${short[*]}" "compare --engines core --tilts 0 ${short[*]}" \
           "paper --tilts 0 ${short[*]}" "params" "engines" "run --help" "bench --engines core ${short[*]}"; do
  # shellcheck disable=SC2086
  "$bin" $cmd > /dev/full 2> "$tmp/stderr"
  rc=$?
  check "$cmd > /dev/full: exit 1 (got $rc)" test $rc -eq 1
  check "$cmd > /dev/full: says so" grep -q "writing standard output failed" "$tmp/stderr"
  # shellcheck disable=SC2086
  "$bin" $cmd >&- 2> "$tmp/stderr"
  check "$cmd with stdout closed: exit 1" test $? -eq 1
done

# ---- Input: files, values, settings. ----
mkfifo "$tmp/fifo.json"
printf '{"params": {"tilt_deg": 1e400}}' > "$tmp/big_number.json"
printf '{"name": 5}' > "$tmp/wrong_type.json"
printf '{\n  "params": {"tilt_deg": 0.1,}\n}' > "$tmp/syntax.json"
head -c 2000000 /dev/zero | tr '\0' ' ' > "$tmp/huge.json"
for f in /dev/zero "$tmp/fifo.json" "$tmp" "$tmp/huge.json" "$tmp/big_number.json" "$tmp/wrong_type.json" "$tmp/syntax.json"; do
  timeout 20 "$bin" run --scenario "$f" > "$tmp/stdout" 2> "$tmp/stderr"
  rc=$?
  check "--scenario $f: exit 2 (got $rc)" test $rc -eq 2
  check "--scenario $f: one line" test "$(wc -l < "$tmp/stderr")" -eq 1
  check "--scenario $f: no library text" test "$(grep -c 'json.exception' "$tmp/stderr")" -eq 0
done
check "syntax error: line and column" grep -q "scenario $tmp/syntax.json: line 2, column 30: unexpected character '}'" "$tmp/stderr"
"$bin" run --scenario "$tmp/big_number.json" 2>&1 | grep -q "line 1, column 25: number out of range"
check "1e400: line and column" test $? -eq 0
"$bin" run --scenario "$tmp/wrong_type.json" 2>&1 | grep -q "bad input: name: must be a string"
check "wrong type: names the key" test $? -eq 0
if has_engine bullet; then
  "$bin" run --engine core --set bullet.bogus=1 > /dev/null 2> "$tmp/stderr"
  check "foreign engine setting: exit 2" test $? -eq 2
  check "foreign engine setting: named" grep -q "bullet.bogus: is a setting of engine 'bullet'" "$tmp/stderr"
fi
if has_engine ode; then
  "$bin" run --engine core --set ode.erp=5 > /dev/null 2>&1
  check "foreign ode.erp=5: exit 2" test $? -eq 2
  "$bin" compare --engines core,ode --tilts 0 "${short[@]}" --set ode.erp=0.5 --json > /dev/null 2>&1
  check "compare: a setting of an engine in the run is fine" test $? -eq 0
  "$bin" compare --engines core --tilts 0 "${short[@]}" --set ode.erp=0.5 --json > /dev/null 2>&1
  check "compare: a setting of an engine not in the run: exit 2" test $? -eq 2
  "$bin" run --engine ode --set body_mass_kg=1e308 > /dev/null 2> "$tmp/stderr"
  check "ode body_mass_kg=1e308: exit 2, no abort" test $? -eq 2
  check "ode body_mass_kg=1e308: names the bound" grep -q "body_mass_kg: must be in \[1e-04, 1000\] kg" "$tmp/stderr"
fi
"$bin" run --set min_horizon_s=1e308 > /dev/null 2> "$tmp/stderr"
check "min_horizon_s=1e308: exit 2" test $? -eq 2
"$bin" run --set duration_s=1e-6 > /dev/null 2> "$tmp/stderr"
check "0 samples: exit 2" test $? -eq 2
check "0 samples: says so" grep -q "duration_s: is shorter than one sample" "$tmp/stderr"
"$bin" run --set duration_s=1000 > /dev/null 2> "$tmp/stderr"
check "2e8 samples without --yes: exit 2" test $? -eq 2
check "2e8 samples without --yes: names --yes" grep -q -- "--yes" "$tmp/stderr"
env --default-signal=TERM "$bin" run --control both --set duration_s=1000 --yes > /dev/null 2>&1 &
pid=$!
sleep 1
check "2e8 samples with --yes: runs" kill -0 $pid
kill -TERM $pid
wait $pid
check "SIGTERM mid-run: exit 143" test $? -eq 143
timeout 5 "$bin" bench --engines core --out /proc/hopslope_no_such_dir > /dev/null 2> "$tmp/stderr"
check "bench checks --out before its runs: exit 1 (a refusing file system) at once" test $? -eq 1
"$bin" bench --jobs 2 > /dev/null 2>&1
check "bench --jobs is not offered (exit 2)" test $? -eq 2
printf '{"name": "a,b\\nc\\"d", "params": {"duration_s": 0.05}}' > "$tmp/csv_name.json"
"$bin" compare --engines core --tilts 0 --scenario "$tmp/csv_name.json" --no-plots --out "$tmp/csv" > /dev/null 2>&1
check "scenario name with comma, newline, quote: compare exit 0" test $? -eq 0
$py - "$tmp/csv/summary.csv" <<'PY'
import csv, sys
rows = list(csv.reader(l for l in open(sys.argv[1], newline="") if l[0] != "#"))
assert len(rows) == 5, len(rows)
assert all(len(r) == len(rows[0]) for r in rows), [len(r) for r in rows]
assert all(r[2] == 'a,b\nc"d' for r in rows[1:]), rows[1]
PY
check "summary.csv is RFC 4180 (python's csv reads every field)" test $? -eq 0

# ---- A run that blew up says so; engines print nothing on stdout. ----
for e in $engines; do
  # Not simbody: it integrates a 10 ms sample in 5 us steps (simbody.max_step_s), and its
  # slope30 landing slides, so the run falls at 0.37 s (as at 5 us) before the held spring
  # force can blow up: a fall, correctly reported (engines/simbody/ENGINE.md).
  [ "$e" = simbody ] && continue
  "$bin" run --engine "$e" --set dt_s=1e-2 --json > "$tmp/blow.json" 2> "$tmp/stderr"
  rc=$?
  check "$e dt_s=1e-2: exit 1 (got $rc)" test $rc -eq 1
  $py -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['status'] == 'diverged' and j['drift_m'] is None and j['status_reason'], j['status']
assert not j['fell']" "$tmp/blow.json"
  check "$e dt_s=1e-2: diverged, no drift, not a fall" test $? -eq 0
done
if has_engine mujoco; then
  mkdir -p "$tmp/cwd"
  (cd "$tmp/cwd" && "$bin" run --engine mujoco --set mujoco.solref_dampratio=1e-5 --set duration_s=0.5 --json \
     > "$tmp/mj.json" 2> /dev/null)
  check "mujoco undamped contact: stdout is one JSON value" $py -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['status'] == 'diverged' and j['drift_m'] is None" "$tmp/mj.json"
  check "mujoco writes no MUJOCO_LOG.TXT" test ! -e "$tmp/cwd/MUJOCO_LOG.TXT"
  "$bin" compare --engines core,mujoco --tilts 0 --set mujoco.solref_dampratio=1e-5 --set duration_s=0.5 --json \
    > "$tmp/cmp.json" 2> /dev/null
  check "compare with a diverged engine: exit 0" test $? -eq 0
  $py -c "
import json, sys
a = json.load(open(sys.argv[1]))
core = [r for r in a if r['engine'] == 'core']
mj = [r for r in a if r['engine'] == 'mujoco']
assert core and all(r['status'] == 'ok' and isinstance(r['drift_m'], float) for r in core)
assert any(r['status'] == 'diverged' and r['drift_m'] is None for r in mj)" "$tmp/cmp.json"
  check "compare with a diverged engine: the other runs published, that one with its status" test $? -eq 0
fi

# ---- Out of memory: a complete result, or one message, exit 1 and nothing published;
# never a crash. A range of address-space limits meets the allocations at different
# points (Bullet's collision configuration among them). Not under ASan. ----
# The limits start at the smallest one (in 5 MB steps) under which the binary loads at all
# (its shared libraries mapped: with Siconos, OpenBLAS and LAPACK, about 75 MB), so that
# each one meets the run's own allocations, not the dynamic loader's.
if [ $asan -eq 0 ]; then
  floor=15000
  until (ulimit -v $floor; "$bin" --version > /dev/null 2>&1) || [ $floor -ge 400000 ]; do floor=$((floor + 5000)); done
  check "the binary loads under some limit up to 400 MB (from $floor kB)" test $floor -lt 400000
  # core in 500 kB steps: a stream that ran out of memory cut a trajectory.csv short (92 of
  # 102 rows, exit 0) under one limit only, with 500 kB either side complete.
  core_extras=$(seq 0 500 20000)
  for e in $engines; do
    extras="0 2500 5000 7500 10000 12500 15000 25000"
    [ "$e" = core ] && extras=$core_extras
    for extra in $extras; do
      limit=$((floor + extra))
      o="$tmp/oom_${e}_$limit"
      (ulimit -v $limit; "$bin" run --engine "$e" "${short[@]}" --no-plots --out "$o" > /dev/null 2> "$tmp/stderr")
      rc=$?
      if [ $rc -eq 0 ]; then
        check "$e under ${limit} kB: a complete result" run_result_is "$o" 0.006
      else
        check "$e under ${limit} kB: exit 1 (got $rc)" test $rc -eq 1
        check "$e under ${limit} kB: one line" test "$(wc -l < "$tmp/stderr")" -eq 1
        check "$e under ${limit} kB: nothing published" test ! -e "$o"
      fi
    done
  done
fi

# ---- Fuzzed scenario files through the binary: exit 0 or 2, every 2 one line (100 files;
# 25 under ASan, where each start costs ~0.3 s). ----
mkdir -p "$tmp/fz"
nfuzz=100
[ $asan -eq 1 ] && nfuzz=25
"$fuzz" --write "$tmp/fz" $nfuzz > /dev/null
bad=0
for f in "$tmp/fz"/*.json; do
  timeout 60 "$bin" run --scenario "$f" --set duration_s=0.001 --json > /dev/null 2> "$tmp/stderr"
  rc=$?
  if [ $rc -eq 2 ]; then
    [ "$(wc -l < "$tmp/stderr")" -eq 1 ] && grep -q "^hopslope: bad input: " "$tmp/stderr" || { bad=$((bad + 1)); echo "  $f: $(cat "$tmp/stderr")"; }
  elif [ $rc -ne 0 ]; then
    bad=$((bad + 1)); echo "  $f: exit $rc"
  fi
done
check "$nfuzz fuzzed scenario files: exit 0 or 2 with one line" test $bad -eq 0

echo "reliability: $pass passed, $fail failed"
test "$fail" -eq 0
