#!/usr/bin/env bash
# The paper's comparisons as the paper makes them (hopslope paper): step 1 against no
# control, both steps against step 1 (the paper's "99.9% less than if only step 1 is
# applied"), both against none only as an extra, labelled row; each percentage is the one
# its own drifts give.
# Usage: claims_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"

# One run of the paper's cases: the JSON on stdout, the same report's text in the folder.
"$bin" paper --tilts 0.006 --json --out "$tmp/paper" --no-plots > "$tmp/paper.json" 2> /dev/null
check "paper --json --out exits 0" test $? -eq 0
cp "$tmp/paper/paper.txt" "$tmp/paper.txt"
check "the text has the both-vs-step1 row with the paper's words" grep -q 'both vs step1 .*99.9% less than if only step 1 is applied' "$tmp/paper.txt"
check "the text has the step1-vs-none row with the paper's words" grep -q 'step1 vs none .*a 97% decrease' "$tmp/paper.txt"
check "the text labels both vs none as an extra row" grep -q 'both vs none .*extra row' "$tmp/paper.txt"
$py - "$tmp/paper.json" "$tmp/paper.txt" > "$tmp/py.out" 2>&1 <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); text = open(sys.argv[2]).read()
runs = {r["label"]: r for r in j["runs"]}
red = {r["comparison"]: r for r in j["reductions"]}
def pct(d, b): return 100.0 * (abs(d) - abs(b)) / abs(b)
fails = []
def expect(name, cond):
    if not cond: fails.append(name)
expect("three comparisons, in the paper's order then the extra",
       [r["comparison"] for r in j["reductions"]] == ["step1 vs none", "both vs step1", "both vs none"])
expect("only both vs none is extra", [r["extra"] for r in j["reductions"]] == [False, False, True])
for name, (a, b, pa, pb) in {"step1 vs none": ("step1", "none", "(b)", "(a)"),
                              "both vs step1": ("both", "step1", "(c)", "(b)"),
                              "both vs none": ("both", "none", "(c)", "(a)")}.items():
    r = red[name]
    expect(name + ": rows named", r["rows"] == a + " vs " + b and r["paper_rows"] == pa + " vs " + pb)
    expect(name + ": paper percentage from the paper's drifts",
           abs(r["paper_pct"] - pct(runs[a]["paper_drift_m"], runs[b]["paper_drift_m"])) < 1e-9)
    expect(name + ": hopslope percentage from the runs' drifts",
           abs(r["hopslope_pct"] - pct(runs[a]["drift_m"], runs[b]["drift_m"])) < 1e-9)
    # a baseline drift of 0 ((a): alpha0 = 0 hops in place) has no percentage
    if runs[pb]["drift_m"] == 0:
        expect(name + ": n/a against a zero drift", r["hopslope_paper_rows_pct"] is None)
    else:
        expect(name + ": paper-row percentage", abs(r["hopslope_paper_rows_pct"] - pct(runs[pa]["drift_m"], runs[pb]["drift_m"])) < 1e-9)
# The paper's own numbers: 2.25 cm / 79 cm is its "97 %", 13 um / 2.25 cm its "99.9 %".
expect("paper step1 vs none rounds to -97 %", round(red["step1 vs none"]["paper_pct"]) == -97)
expect("paper both vs step1 rounds to -99.9 %", round(red["both vs step1"]["paper_pct"], 1) == -99.9)
expect("the text prints the paper's both-vs-step1 as computed", ("%+.3f %%" % red["both vs step1"]["paper_pct"]) in text)
expect("the text prints hopslope's both-vs-step1 as computed", ("%+.2f %%" % red["both vs step1"]["hopslope_pct"]) in text)
# The claim itself, on core over 3 s: both is below step1, step1 below none.
expect("core both below step1", red["both vs step1"]["hopslope_pct"] < 0)
expect("core step1 below none", red["step1 vs none"]["hopslope_pct"] < 0)
print("\n".join("FAIL: " + f for f in fails)); sys.exit(1 if fails else 0)
PY
check "paper reductions are the paper's comparisons, each from its own drifts" test $? -eq 0
grep FAIL "$tmp/py.out"

# The tolerance finder on core (short runs: 1.5 s at dt = 20 us).
short=(--set duration_s=1.5 --set dt_s=2e-5)
# A deterministic knob (latency alone): one run per level, bisected to the resolution; the
# bracket it reports is checked with plain runs at both ends.
"$bin" tolerance actuator_delay_s --engines core --controls both --lo 0 --hi 0.02 --scale linear --resolution 0.002 \
  "${short[@]}" --out "$tmp/lat" --no-plots > "$tmp/lat.txt" 2> "$tmp/lat.err"
check "tolerance (latency) exits 0" test $? -eq 0
check "tolerance publishes its table, JSON and CSV" test -s "$tmp/lat/tolerance.txt" -a -s "$tmp/lat/tolerance.json" -a -s "$tmp/lat/tolerance.csv"
check "tolerance says the knob is deterministic" grep -q deterministic "$tmp/lat/tolerance.txt"
read -r lat_status lat_limit lat_next < <($py -c '
import json, sys; r = json.load(open(sys.argv[1]))["results"][0]; print(r["status"], r["limit"], r["next"])' "$tmp/lat/tolerance.json")
check "latency: a limit found (got $lat_status)" test "$lat_status" = found
check "latency: bracket within the resolution ($lat_limit, $lat_next)" $py -c "import sys; sys.exit(0 if 0 < $lat_next - $lat_limit <= 0.002 + 1e-12 else 1)"
held() { "$bin" run --engine core --control both "${short[@]}" --set actuator_delay_s="$1" --json 2>/dev/null |
  $py -c 'import json, sys; j = json.load(sys.stdin); sys.exit(0 if j["status"] == "ok" and not j["fell"] else 1)'; }
check "latency: a plain run at the limit holds" held "$lat_limit"
not_held() { ! held "$1"; }
check "latency: a plain run at the next level falls" not_held "$lat_next"

# A knob harsher at low levels (the actuator's bandwidth). Both bounds hold: "not reached",
# and the limit is the bound --harsher names (the upper one unless told). One bound fails:
# the measurement says which side is the harsh one, whatever --harsher says.
bw_short=(--set duration_s=3 --set dt_s=2e-5)  # a slow lag fells the hopper only after 1.5 s
tol_bw=(actuator_bandwidth_Hz --engines core --controls both "${bw_short[@]}" --no-plots)
limit_of() { $py -c 'import json, sys; r = json.load(open(sys.argv[1]))["results"][0]; print(r["status"], r["limit"], r["harsher"])' "$1"; }
"$bin" tolerance "${tol_bw[@]}" --lo 5 --hi 50 --harsher low --out "$tmp/bw_low" > /dev/null 2> "$tmp/bw.err"
check "bandwidth [5, 50] --harsher low exits 0" test $? -eq 0
check "bandwidth [5, 50] --harsher low: not reached, limit 5, harsher lower (got $(limit_of "$tmp/bw_low/tolerance.json"))" \
  test "$(limit_of "$tmp/bw_low/tolerance.json")" = "not reached 5.0 lower levels"
"$bin" tolerance "${tol_bw[@]}" --lo 5 --hi 50 --out "$tmp/bw_high" > /dev/null 2> "$tmp/bw.err"
check "bandwidth [5, 50] by default: not reached, limit 50 (got $(limit_of "$tmp/bw_high/tolerance.json"))" \
  test "$(limit_of "$tmp/bw_high/tolerance.json")" = "not reached 50.0 higher levels"
"$bin" tolerance "${tol_bw[@]}" --lo 0.3 --hi 50 --out "$tmp/bw_found" > /dev/null 2> "$tmp/bw.err"
read -r bw_status bw_limit bw_harsher < <(limit_of "$tmp/bw_found/tolerance.json")
check "bandwidth [0.3, 50]: found, the lower levels harsher (got $bw_status $bw_limit $bw_harsher)" \
  test "$bw_status $bw_harsher" = "found lower levels"
check "bandwidth [0.3, 50] with --harsher high: the finder says the measurement disagrees" grep -q "said otherwise" "$tmp/bw.err"
bw_held() { "$bin" run --engine core --control both "${bw_short[@]}" --set actuator_bandwidth_Hz="$1" --json 2>/dev/null |
  $py -c 'import json, sys; j = json.load(sys.stdin); sys.exit(0 if j["status"] == "ok" and not j["fell"] else 1)'; }
check "bandwidth: a plain run at the limit ($bw_limit Hz) holds" bw_held "$bw_limit"
"$bin" tolerance "${tol_bw[@]}" --lo 5 --hi 50 --harsher sideways --out "$tmp/bw_bad" > /dev/null 2> "$tmp/bad.err"
check "--harsher sideways exits 2 and names --harsher" bash -c "test $? -eq 2 && grep -q -- --harsher '$tmp/bad.err'"

# A random knob: seed blocks at each level, more seeds near the boundary, a held-out block.
tol_base=(sense_pos_noise_m --engines core --controls both --lo 1e-5 --hi 5e-3 --seeds 20 --max-seeds 40
  --validation-seeds 20 --rounds 4 "${short[@]}")
tol_args=("${tol_base[@]}" --criterion 'fall<=0.2' --validation-seed 5001)
"$bin" tolerance "${tol_args[@]}" --out "$tmp/pos" --no-plots > "$tmp/pos.txt" 2> "$tmp/pos.err"
check "tolerance (position noise) exits 0" test $? -eq 0
$py - "$tmp/pos/tolerance.json" > "$tmp/py.out" 2>&1 <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1])); r = j["results"][0]
fails = []
def expect(name, cond):
    if not cond: fails.append(name)
def wilson(k, n, z):
    p = k / n; c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)); return max(0, c - h), min(1, c + h)
expect("z is the two-sided 95 % normal quantile", abs(j["z"] - 1.959963984540054) < 1e-12)
expect("random knob", j["deterministic"] is False)
expect("found", r["status"] == "found")
for l in r["levels"]:
    lo, hi = wilson(l["falls"], l["runs"], j["z"])
    expect("Wilson interval at %g" % l["level"], abs(lo - l["lo"]) < 1e-12 and abs(hi - l["hi"]) < 1e-12)
    verdict = "pass" if hi <= 0.2 else "fail" if lo > 0.2 else "unresolved"
    expect("verdict at %g" % l["level"], verdict == l["verdict"])
    expect("seed blocks of 20, doubled up to 40 only when unresolved at 20",
           l["runs"] == 20 or (l["runs"] == 40))
lim = [l for l in r["levels"] if l["level"] == r["limit"]]
expect("the limit passes on the search seeds", len(lim) == 1 and lim[0]["verdict"] == "pass")
nxt = [l for l in r["levels"] if l["level"] == r["next"]]
expect("the next level up does not pass", len(nxt) == 1 and nxt[0]["verdict"] != "pass")
expect("every passing level is below every other", max(l["level"] for l in r["levels"] if l["verdict"] == "pass") <
       min(l["level"] for l in r["levels"] if l["verdict"] != "pass"))
v = r["validation"]
expect("held-out block is seeds 5001-5020", v["seeds"] == [5001, 5020] and v["runs"] == 20)
expect("held-out seeds are disjoint from the search's", all(l["seeds"][1] < 5001 for l in r["levels"]))
expect("confirmed = point estimate <= criterion", v["confirmed"] == (v["falls"] <= 0.2 * v["runs"]))
print("\n".join("FAIL: " + f for f in fails)); sys.exit(1 if fails else 0)
PY
check "tolerance: intervals, verdicts, seed blocks and the held-out block" test $? -eq 0
grep FAIL "$tmp/py.out"
# Resumable: the same command again reuses every sweep (no case runs) and gives the same result.
"$bin" tolerance "${tol_args[@]}" --work "$tmp/pos.sweeps" --out "$tmp/pos2" --no-plots > /dev/null 2> "$tmp/pos2.err"
check "tolerance rerun exits 0" test $? -eq 0
check "tolerance rerun runs no case again" bash -c "! grep -q '[1-9][0-9]* to run' '$tmp/pos2.err'"
# (all but the provenance block, which names each command line and time)
check "tolerance rerun gives the same JSON" $py -c "
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a.pop('provenance')['command'][-2:] != b.pop('provenance')['command'][-2:] and a == b" "$tmp/pos/tolerance.json" "$tmp/pos2/tolerance.json"
# Bad input: one line, exit 2, nothing written.
"$bin" tolerance "${tol_base[@]}" --criterion 'fall<=2' --out "$tmp/bad1" > /dev/null 2> "$tmp/bad.err"
check "criterion out of range exits 2" test $? -eq 2
check "criterion out of range names --criterion" grep -q -- --criterion "$tmp/bad.err"
check "criterion out of range writes nothing" test ! -e "$tmp/bad1" -a ! -e "$tmp/bad1.sweeps"
"$bin" tolerance "${tol_base[@]}" --criterion 'fall<=0.2' --validation-seed 30 --out "$tmp/bad2" > /dev/null 2> "$tmp/bad.err"
check "a held-out block overlapping the search seeds exits 2" test $? -eq 2
check "... and names --validation-seed" grep -q -- --validation-seed "$tmp/bad.err"
"$bin" tolerance no_such_knob --lo 1 --hi 2 --out "$tmp/bad3" > /dev/null 2> "$tmp/bad.err"
check "an unknown knob exits 2" test $? -eq 2
check "an unknown knob writes nothing" test ! -e "$tmp/bad3" -a ! -e "$tmp/bad3.sweeps"

echo "claims_cli: $pass passed, $fail failed"
test "$fail" -eq 0
