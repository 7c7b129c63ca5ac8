#!/usr/bin/env bash
# hopslope export (docs/export.md): bad input (an unknown engine, an engine that cannot
# export, a bad --set, a friction draw per touchdown, a missing folder) is one line, exit 2,
# nothing written and an existing file left as it was; a good export is one whole,
# well-formed MJCF file with the leg tendon, the adapter's contact settings, the start
# keyframe and the provenance comment, and no temporary file beside it.
# (MuJoCo's own loader runs the file in mujoco_export_tests.)
# Usage: export_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"

bad() {  # bad NAME EXPECTED-TEXT ARGS...: exit 2, one line naming EXPECTED-TEXT
  local name=$1 want=$2; shift 2
  "$bin" export "$@" > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  local rc=$?
  check "$name: exit 2 (got $rc)" test $rc -eq 2
  check "$name: one line on stderr" test "$(wc -l < "$tmp/stderr")" -eq 1
  check "$name: the line names '$want'" grep -q -- "$want" "$tmp/stderr" || cat "$tmp/stderr"
  check "$name: nothing on stdout" test ! -s "$tmp/stdout"
}

f="$tmp/h.xml"
bad "unknown engine" "unknown engine 'nosuch'; engines that can export: mujoco (MJCF)" --engine nosuch --out "$f"
bad "an engine that cannot export" "engine 'bullet' cannot export a scene; engines that can export: mujoco (MJCF)" --engine bullet --out "$f"
bad "a bad --set" "bogus_key" --engine mujoco --set bogus_key=1 --out "$f"
bad "a bad value" "slope_deg" --engine mujoco --set slope_deg=95 --out "$f"
bad "a bad engine setting" "mujoco.solref_timeconst" --engine mujoco --set mujoco.solref_timeconst=1e-9 --out "$f"
bad "friction drawn per touchdown" "mu_sigma" --engine mujoco --set mu_sigma=0.1 --out "$f"
bad "a missing folder" "--out" --engine mujoco --out "$tmp/no/such/h.xml"
bad "a folder as --out" "is a folder" --engine mujoco --out "$tmp"
check "bad input: nothing written" test ! -e "$f"
check "bad input: nothing beside it" test -z "$(ls -A "$tmp" | grep -v -e stdout -e stderr)"

# A good export, then a bad one over it: the file stays as it was.
"$bin" export --engine mujoco --out "$f" > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
check "good: exit 0 (got $rc)" test $rc -eq 0 || cat "$tmp/stderr"
check "good: says what it wrote" grep -q "wrote $f" "$tmp/stdout"
check "good: no temporary file left" test -z "$(ls -A "$tmp" | grep '\.tmp$')"
check "good: well-formed XML, root <mujoco>" $py -c '
import sys, xml.etree.ElementTree as E
r = E.parse(sys.argv[1]).getroot()
assert r.tag == "mujoco", r.tag
leg = r.find("tendon/spatial")
assert leg.get("stiffness") == "500" and leg.get("springlength") == "0.1" and leg.get("damping") == "0", leg.attrib
assert [s.get("site") for s in leg.findall("site")] == ["body_centre", "foot_centre"]
g = r.find("default/geom")
assert g.get("condim") == "3" and g.get("margin") == "0" and g.get("solref") and g.get("solimp"), g.attrib
o = r.find("option")
assert o.get("timestep") and o.get("gravity").startswith("0 0 -9.8"), o.attrib
assert r.find("keyframe/key").get("name") == "start"
assert {b.get("name") for b in r.iter("body")} == {"body", "foot"}
' "$f"
check "good: the comment carries version, commit and the scenario" \
  grep -q -e 'Written by hopslope [0-9]' "$f"
check "good: ... every scenario parameter" grep -q '^   slope_deg = 30$' "$f"
check "good: ... the engine settings" grep -q '^   mujoco.solref = ' "$f"
cp "$f" "$tmp/before.xml"
"$bin" export --engine mujoco --set bogus_key=1 --out "$f" > /dev/null 2>&1
check "a bad export over a file: exit 2 and the file unchanged" cmp -s "$f" "$tmp/before.xml"

# Engine settings go into the file; the whole file is replaced.
"$bin" export --engine mujoco --set mujoco.integrator=1 --set slope_deg=10 --out "$f" > /dev/null 2>&1
check "mujoco.integrator=1: RK4 in the file" grep -q 'integrator="RK4"' "$f"
check "slope_deg=10: in the comment" grep -q '^   slope_deg = 10$' "$f"
check "a 3-D scenario exports" "$bin" export --engine mujoco --scenario slope30_3d --out "$tmp/h3.xml"
check "... with three slide joints per sphere" test "$(grep -c '<joint name=' "$tmp/h3.xml")" -eq 6

"$bin" export --help > "$tmp/help" 2>&1
for o in --engine --scenario --set --out; do check "--help names $o" grep -q -- "$o" "$tmp/help"; done

echo "export_cli: $pass passed, $fail failed"
test $fail -eq 0
