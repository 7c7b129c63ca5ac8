#!/usr/bin/env bash
# The second reliability round's findings, one check (or a few) each, through the CLI:
# special files planted in a sweep folder; one parser policy for scenario files and sweep
# specs (line and column, 1e400, duplicate keys, NUL and trailing bytes); the run/compare
# checks applied to specs; --plugin NAME; records that prove what they are (a checksum per
# record, the plugin's file hash in the case id, --resume and merge verify); the exit
# statuses (--out "", a run shorter than one sample, a read-only destination, CLI11's
# errors, --jobs -1). Each refusal: one line, the right status, nothing written.
# Usage: records_test.sh path/to/hopslope TEST_PLUGIN_DIR
set -u
bin=$1
dir=$2
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH

refused() {  # refused NAME STATUS PATTERN COMMAND...: exit STATUS, one line on stderr matching PATTERN
  local name=$1 want=$2 pat=$3; shift 3
  "$@" > "$tmp/r.out" 2> "$tmp/r.err" < /dev/null
  local rc=$?
  check "$name: exit $want (got $rc)" test $rc -eq "$want"
  check "$name: one line on stderr (got $(wc -l < "$tmp/r.err"))" test "$(wc -l < "$tmp/r.err")" -eq 1
  check "$name: says '$pat'" grep -q -- "$pat" "$tmp/r.err" || cat "$tmp/r.err"
}

cat > "$tmp/small.json" <<JSON
{"name": "small", "scenario": "slope30", "set": {"duration_s": 0.02},
 "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10, 20, 30]}]}
JSON

# ---- Special files in a sweep folder (a FIFO as a record log or as sweep.json). ----
"$bin" sweep "$tmp/small.json" --out "$tmp/f1" --no-plots > /dev/null 2>&1
check "a small sweep exits 0" test $? -eq 0
rm "$tmp/f1/records-1-of-1.jsonl" && mkfifo "$tmp/f1/records-1-of-1.jsonl"
refused "FIFO as a record log, --resume" 2 "not a regular file" timeout -s KILL 10 "$bin" sweep "$tmp/small.json" --out "$tmp/f1" --resume --no-plots
refused "FIFO as a record log, merge" 2 "not a regular file" timeout -s KILL 10 "$bin" sweep merge "$tmp/f1" --out "$tmp/f1m" --no-plots
check "... merge wrote nothing" test ! -e "$tmp/f1m"
"$bin" sweep "$tmp/small.json" --out "$tmp/f2" --no-plots > /dev/null 2>&1
rm "$tmp/f2/sweep.json" && mkfifo "$tmp/f2/sweep.json"
refused "FIFO as sweep.json, --resume" 2 "not a regular file" timeout -s KILL 10 "$bin" sweep "$tmp/small.json" --out "$tmp/f2" --resume --no-plots
refused "FIFO as sweep.json, merge" 2 "not a regular file" timeout -s KILL 10 "$bin" sweep merge "$tmp/f2" --out "$tmp/f2m" --no-plots
ln -s /etc/passwd "$tmp/f3" 2> /dev/null
"$bin" sweep "$tmp/small.json" --out "$tmp/f4" --no-plots > /dev/null 2>&1
rm "$tmp/f4/records-1-of-1.jsonl" && ln -s /etc/passwd "$tmp/f4/records-1-of-1.jsonl"
refused "a link as a record log, merge" 2 "not a regular file" "$bin" sweep merge "$tmp/f4" --out "$tmp/f4m" --no-plots

# ---- One parser policy. ----
printf '{"name": "x", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1e400]}]}' > "$tmp/big.json"
refused "spec with 1e400" 2 "line 1, column .*number out of range of a double: 1e400" "$bin" sweep "$tmp/big.json"
printf '{"name": "x",\n "name": "y", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]}' > "$tmp/dupkey.json"
refused "spec with a duplicate key" 2 "the key 'name' appears twice" "$bin" sweep "$tmp/dupkey.json"
printf '{"params": {"slope_deg": 10, "slope_deg": 20}}' > "$tmp/dup_sc.json"
refused "scenario with a duplicate key" 2 "the key 'slope_deg' appears twice" "$bin" run --scenario "$tmp/dup_sc.json"
printf '{"params": {"duration_s": 0.01}}\0{"params":{"slope_deg":89}}' > "$tmp/nul_sc.json"
refused "scenario with a NUL byte" 2 "line 1, column 33: unexpected byte 0x00" "$bin" run --scenario "$tmp/nul_sc.json"
printf '{"name": "x", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]}\0{"name": "y"}' > "$tmp/nul.json"
refused "spec with a NUL byte" 2 "unexpected byte 0x00" "$bin" sweep "$tmp/nul.json"
printf '{"name": "x", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]} {"name": "y"}' > "$tmp/trail.json"
refused "spec with a second value after the first" 2 "line 1, column" "$bin" sweep "$tmp/trail.json"
printf '{"name": "x", "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]}\n// a comment after the value is fine\n' > "$tmp/comment.json"
"$bin" sweep "$tmp/comment.json" --no-plots > /dev/null 2>&1
check "a spec with a comment after its value runs" test $? -eq 0

# ---- The run/compare checks, applied to specs. ----
mk() { printf '%s' "$2" > "$tmp/$1.json"; }
mk foreign '{"name": "x", "set": {"ode.erp": 0.5}, "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]}'
refused "spec: a setting of an engine not in the sweep" 2 "'ode.erp' is a setting of engine 'ode', which is not in this sweep" "$bin" sweep "$tmp/foreign.json"
mk dupeng '{"name": "x", "engines": ["core", "core"], "axes": [{"key": "slope_deg", "values": [1]}]}'
refused "spec: an engine named twice" 2 "engines: 'core' is named twice" "$bin" sweep "$tmp/dupeng.json"
refused "--engines core,core" 2 "'core' is named twice" "$bin" sweep "$tmp/small.json" --engines core,core
mk dupctl '{"name": "x", "engines": ["core"], "controls": ["both", "both"], "axes": [{"key": "slope_deg", "values": [1]}]}'
refused "spec: a control mode named twice" 2 "controls: 'both' is named twice" "$bin" sweep "$tmp/dupctl.json"
mk alsoself '{"name": "x", "engines": ["core"], "axes": [{"key": "mu_static", "values": [0.5], "also": {"mu_static": 2}}]}'
refused "spec: also sets its own axis" 2 "also sets 'mu_static', which is the axis itself" "$bin" sweep "$tmp/alsoself.json"
mk alsoother '{"name": "x", "engines": ["core"], "axes": [{"key": "mu_static", "values": [0.5], "also": {"slope_deg": 2}}, {"key": "slope_deg", "values": [1]}]}'
refused "spec: also sets another axis" 2 "also sets 'slope_deg', which is another axis" "$bin" sweep "$tmp/alsoother.json"

# ---- --plugin NAME: a bare name is never a file of the current folder. ----
mkdir -p "$tmp/cwd" && cp "$dir/libhopslope_frozen.so" "$tmp/cwd/planted"
(cd "$tmp/cwd" && refused "--plugin NAME with a file NAME in the current folder" 2 "no plugin 'planted'" "$bin" engines --plugin planted)
(cd "$tmp/cwd" && "$bin" engines --plugin ./planted > "$tmp/pl.txt" 2>&1)
check "--plugin ./NAME loads it" grep -q "^frozen" "$tmp/pl.txt"

# ---- Records that prove what they are. ----
"$bin" sweep "$tmp/small.json" --out "$tmp/r1" --no-plots > /dev/null 2>&1
check "every record carries a check" test "$(grep -c '^{"check":"[0-9a-f]\{16\}","id":' "$tmp/r1/records-1-of-1.jsonl")" -eq 3
cp -r "$tmp/r1" "$tmp/r2" && rm -rf "$tmp/r2/results"
sed -i '2s/"hops":[0-9]*/"hops":99/' "$tmp/r2/records-1-of-1.jsonl"
refused "--resume with an edited record" 2 "records-1-of-1.jsonl:2: the record does not match its check" "$bin" sweep "$tmp/small.json" --out "$tmp/r2" --resume --no-plots
refused "merge with an edited record" 2 "records-1-of-1.jsonl:2: the record does not match its check" "$bin" sweep merge "$tmp/r2" --out "$tmp/r2m" --no-plots
check "... nothing written" test ! -e "$tmp/r2m"
# A conflicting duplicate: a valid record of case 0 under case 1's id, appended.
cp -r "$tmp/r1" "$tmp/r3" && rm -rf "$tmp/r3/results"
"$py" - "$tmp/r3/records-1-of-1.jsonl" <<'PY'
import json, sys
sys.path.insert(0, '')
lines = open(sys.argv[1]).read().splitlines()
a, b = json.loads(lines[0]), json.loads(lines[1])
body = json.dumps({"id": b["id"], "result": a["result"]}, separators=(",", ":"), sort_keys=True, ensure_ascii=False)
h = 14695981039346656037
for ch in body.encode():
    h = ((h ^ ch) * 1099511628211) % (1 << 64)
open(sys.argv[1], "a").write('{"check":"%016x",' % h + body[1:] + "\n")
PY
refused "--resume with two different records of one case" 2 "hold two different records" "$bin" sweep "$tmp/small.json" --out "$tmp/r3" --resume --no-plots
refused "merge with two different records of one case" 1 "hold two different records" "$bin" sweep merge "$tmp/r3" --out "$tmp/r3m" --no-plots
cp -r "$tmp/r1" "$tmp/r4" && rm -rf "$tmp/r4/results"
sed -i 's/"slope_deg"\],\[\[0,"\([0-9a-f]*\)",\["core","10"\]\]/"slope_deg"],[[0,"\1",["core","11"]]/' "$tmp/r4/sweep.json"
sed -i 's/\["core","10"\]/["core","11"]/' "$tmp/r4/sweep.json"
refused "--resume with an edited sweep.json" 2 "sweep.json: its cases do not hash to its plan_id" "$bin" sweep "$tmp/small.json" --out "$tmp/r4" --resume --no-plots
refused "merge with an edited sweep.json" 2 "sweep.json: its cases do not hash to its plan_id" "$bin" sweep merge "$tmp/r4" --out "$tmp/r4m" --no-plots
cp -r "$tmp/r1" "$tmp/r5" && rm -rf "$tmp/r5/results"
sed 's/"name": "small"/"name": "small2"/' "$tmp/small.json" > "$tmp/small2.json"
refused "--resume with a spec that differs from sweep.json" 2 "sweep.json: disagrees with this spec's plan (name differs)" "$bin" sweep "$tmp/small2.json" --out "$tmp/r5" --resume --no-plots
# The plugin's identity is in the case id: a rebuilt plugin (other bytes) gives other ids.
cat > "$tmp/pl.json" <<JSON
{"name": "pl", "scenario": "slope30", "set": {"duration_s": 0.02}, "engines": ["frozen"],
 "axes": [{"key": "slope_deg", "values": [10, 20]}]}
JSON
cp "$dir/libhopslope_frozen.so" "$tmp/libhopslope_frozen.so"
"$bin" sweep "$tmp/pl.json" --plugin "$tmp/libhopslope_frozen.so" --out "$tmp/p1" --no-plots > /dev/null 2>&1
check "plugin sweep exits 0" test $? -eq 0
printf '\0' >> "$tmp/libhopslope_frozen.so"  # another build: one byte more
"$bin" sweep "$tmp/pl.json" --plugin "$tmp/libhopslope_frozen.so" --out "$tmp/p1" --resume --no-plots > /dev/null 2> "$tmp/p1.err"
check "--resume with a rebuilt plugin: refused as another plan (exit 2)" test $? -eq 2
check "... 'holds another sweep'" grep -q "holds another sweep" "$tmp/p1.err"

# ---- Exit statuses. ----
refused "run --out ''" 2 "--out: empty value" "$bin" run --out ""
refused "sweep --out ''" 2 "--out: empty value" "$bin" sweep "$tmp/small.json" --out ""
refused "run shorter than one sample" 2 "duration_s: is shorter than one sample" "$bin" run --set duration_s=1e-6
mk short '{"name": "x", "set": {"duration_s": 1e-6}, "engines": ["core"], "axes": [{"key": "slope_deg", "values": [1]}]}'
refused "spec: a run shorter than one sample" 2 "shorter than one sample" "$bin" sweep "$tmp/short.json"
refused "run --out on a read-only file system (/proc)" 1 "--out: cannot create" "$bin" run --out /proc/hopslope_ro/x
refused "sweep --out on a read-only file system (/proc)" 1 "--out: cannot create" "$bin" sweep "$tmp/small.json" --out /proc/hopslope_ro --no-plots
refused "an unknown option (CLI11's error, one line)" 2 "hopslope: bad input: .*--frobnicate" "$bin" run --frobnicate
refused "--jobs -1 (no DBL_MAX)" 2 "a whole number from 0 to 1000000" "$bin" sweep "$tmp/small.json" --jobs -1
check "--jobs -1: the message is short" test "$(wc -c < "$tmp/r.err")" -lt 200
refused "--repeat 0" 2 "a whole number from 1 to 1000000" "$bin" bench --repeat 0

# ---- Two sweeps started together into one new folder: the loser meets the lock (or finds
# the records), never "No such file or directory". ----
enoent=0
for i in 1 2 3 4 5 6 7 8; do
  "$bin" sweep "$tmp/small.json" --out "$tmp/race$i" --no-plots > /dev/null 2> "$tmp/race$i.a" &
  pa=$!
  "$bin" sweep "$tmp/small.json" --out "$tmp/race$i" --no-plots > /dev/null 2> "$tmp/race$i.b" &
  pb=$!
  wait $pa; wait $pb
  grep -q "No such file" "$tmp/race$i.a" "$tmp/race$i.b" && enoent=$((enoent + 1))
done
check "concurrent sweeps into one folder: no 'No such file or directory' ($enoent of 8)" test $enoent -eq 0

# ---- Denormals are refused (every parameter, engine settings, scenario files, specs). ----
for kv in body_mass_kg=5e-324 tilt_deg=5e-324 slope_deg=-4.9e-324 ode.erp=5e-324 dt_s=1e-310; do
  refused "--set $kv" 2 "is a denormal number" "$bin" run --set "$kv" --engine core
done
printf '{"params": {"tilt_deg": 5e-324}}' > "$tmp/denorm_sc.json"
refused "scenario file with a denormal" 2 "tilt_deg: is a denormal number" "$bin" run --scenario "$tmp/denorm_sc.json"
mk denorm '{"name": "x", "engines": ["core"], "axes": [{"key": "tilt_deg", "values": [5e-324]}]}'
refused "spec axis with a denormal" 2 "is a denormal number" "$bin" sweep "$tmp/denorm.json"
"$bin" run --set tilt_deg=2.2250738585072014e-308 --set duration_s=0.01 --json > /dev/null 2>&1
check "the smallest normal double is accepted" test $? -eq 0

echo "records: $pass passed, $fail failed"
test "$fail" -eq 0
