#!/usr/bin/env bash
# --trajectory-format hdf5: the HDF5 trajectories of run, compare and paper hold the CSV's
# columns bit for bit (both formats written from the same inputs), each dataset with its
# unit, the run's provenance as file attributes (as its JSON has it), the files validate
# against docs/schema/hopslope-trajectory-hdf5-1 and the folder is the CSV folder with .h5
# for .csv; the plots and `hopslope plot` read them; bad values are refused in one line,
# exit 2, nothing written. In a build without HDF5 only the refusal is checked.
# Usage: hdf5_trajectory_test.sh path/to/hopslope path/to/docs/schema
set -u
bin=$1
schemas=$2
. "$(dirname "$0")/shell_harness.sh"
validate="$(dirname "$0")/validate_outputs.py"
short=(--set duration_s=0.2 --set decimation=10 --no-plots)

# refused NAME ARGS...: exit 2, one line on stderr naming --trajectory-format, no folder.
refused() {
  local name=$1; shift
  rm -rf "$tmp/refused"
  "$bin" "$@" --out "$tmp/refused" > "$tmp/out.txt" 2> "$tmp/err.txt"
  local rc=$?
  check "$name: exit 2 (got $rc)" test $rc -eq 2
  check "$name: one line on stderr" test "$(wc -l < "$tmp/err.txt")" -eq 1
  check "$name: names --trajectory-format" grep -q -- "--trajectory-format" "$tmp/err.txt"
  check "$name: nothing written" test ! -e "$tmp/refused"
}
refused "run --trajectory-format xml" run --engine core "${short[@]}" --trajectory-format xml
refused "compare --trajectory-format HDF5 (the names are lower case)" compare --engines core "${short[@]}" --trajectory-format HDF5

if "$bin" run --help | grep -q "this build has no HDF5"; then
  refused "run --trajectory-format hdf5 in a build without HDF5" run --engine core "${short[@]}" --trajectory-format hdf5
  check "the refusal says this build has no HDF5" grep -q "this build of hopslope has no HDF5" "$tmp/err.txt"
  echo "hdf5_trajectory (a build without HDF5: the refusal only): $pass passed, $fail failed"
  test "$fail" -eq 0
  exit
fi
if ! $py -c "import h5py" 2> /dev/null; then
  echo "hdf5_trajectory: skipped, $py has no h5py (Debian python3-h5py; ./setup.sh installs it)"
  exit 77
fi

# The same runs in both formats: a compare (core and ODE, a 3-D scenario, so the y columns
# are not all 0), a run, a paper.
both() {  # both NAME ARGS...: NAME.csv/ and NAME.h5/
  local name=$1; shift
  "$bin" "$@" --out "$tmp/$name.csv" > /dev/null 2>&1
  check "$name --trajectory-format csv (the default) exits 0" test $? -eq 0
  "$bin" "$@" --trajectory-format hdf5 --out "$tmp/$name.h5" > "$tmp/$name.stdout" 2>&1
  check "$name --trajectory-format hdf5 exits 0" test $? -eq 0
}
both cmp compare --engines core,ode --tilts 0 --scenario slope30_3d "${short[@]}"
both run run --engine core "${short[@]}"
both paper paper --engine core --tilts 0 "${short[@]}"
check "compare names the .h5 files it wrote" grep -q "traj_\*.h5" "$tmp/cmp.stdout"
check "run names trajectory.h5" grep -q "trajectory.h5" "$tmp/run.stdout"

$py - "$tmp" <<'PY'
import csv, glob, json, os, struct, sys
import h5py
tmp = sys.argv[1]
bad = []
def bits(x):
    return struct.pack("<d", float(x))
def unit_of(col):  # from the column's name, as docs/schema/README.md gives the units
    if col == "stance":
        return "1"
    for suffix, unit in (("_m_s", "m/s"), ("_deg", "deg"), ("_N", "N"), ("_m", "m"), ("_s", "s")):
        if col.endswith(suffix):
            return unit
    return None
files = 0
for name in ("cmp", "run", "paper"):
    cdir, hdir = f"{tmp}/{name}.csv", f"{tmp}/{name}.h5"
    cl = sorted(os.listdir(cdir))
    hl = sorted(os.listdir(hdir))
    want = sorted(n[:-4] + ".h5" if n.endswith(".csv") and (n.startswith("traj_") or n == "trajectory.csv") else n for n in cl)
    if hl != want:
        bad.append(f"{name}: the hdf5 folder holds {hl}, the csv folder {cl}")
    record = json.load(open(f"{hdir}/" + {"cmp": "runs.json", "run": "run.json", "paper": "paper.json"}[name]))
    prov = (record[0] if isinstance(record, list) else record)["provenance"]
    runs = record if isinstance(record, list) else [record] if name == "run" else []
    for c in sorted(glob.glob(f"{cdir}/traj_*.csv") + glob.glob(f"{cdir}/trajectory.csv")):
        h = f"{hdir}/{os.path.basename(c)[:-4]}.h5"
        files += 1
        with open(c, newline="") as f:
            lines = list(f)
        lines = lines[next(i for i, l in enumerate(lines) if not l.startswith("#")):]  # after the provenance lines
        if True:
            r = csv.reader(lines)
            head = next(r)
            rows = [row for row in r if row]
        with h5py.File(h, "r") as f:
            if sorted(f.keys()) != sorted(head):
                bad.append(f"{h}: datasets {sorted(f.keys())}, CSV columns {sorted(head)}")
                continue
            for i, col in enumerate(head):
                d = f[col]
                want_type = "int8" if col == "stance" else "float64"
                if str(d.dtype) != want_type:
                    bad.append(f"{h}:{col}: dtype {d.dtype}, not {want_type}")
                v = d[()]
                if len(v) != len(rows):
                    bad.append(f"{h}:{col}: {len(v)} rows, the CSV {len(rows)}")
                    continue
                if col == "stance":
                    diff = [k for k in range(len(rows)) if int(v[k]) != int(rows[k][i])]
                else:
                    diff = [k for k in range(len(rows)) if bits(v[k]) != bits(rows[k][i])]
                if diff:
                    k = diff[0]
                    bad.append(f"{h}:{col}: {len(diff)} values differ from the CSV, first row {k}: {v[k]!r} vs {rows[k][i]}")
                u = d.attrs.get("unit")
                u = u.decode() if isinstance(u, bytes) else u
                if u != unit_of(col):
                    bad.append(f"{h}:{col}: unit {u!r}, not {unit_of(col)!r}")
            a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
            for k in ("hopslope_version", "commit", "host"):
                if a.get(k) != prov[k]:
                    bad.append(f"{h}: attribute {k} = {a.get(k)!r}, the JSON's provenance has {prov[k]!r}")
            if [str(x) for x in a.get("command", [])] != prov["command"]:
                bad.append(f"{h}: command {a.get('command')!r}, the JSON's {prov['command']!r}")
            if a.get("schema") != "hopslope-trajectory-hdf5-1":
                bad.append(f"{h}: schema {a.get('schema')!r}")
            # The run's identity, as its run object says (compare: by label; run: the one run).
            rec = None
            if name == "run":
                rec = runs[0]
            elif name == "cmp":
                rec = next((x for x in runs if x.get("label") == a.get("label") and x.get("engine") == a.get("engine")), None)
            if name != "paper":
                if rec is None:
                    bad.append(f"{h}: no run object labelled {a.get('label')!r}")
                else:
                    for k, jk in (("engine", "engine"), ("controller", "controller"), ("mode", "control"),
                                  ("status", "status"), ("scenario", "scenario")):
                        if a.get(k) != rec.get(jk):
                            bad.append(f"{h}: attribute {k} = {a.get(k)!r}, the run's {jk} {rec.get(jk)!r}")
            if a.get("engine") not in ("core", "ode"):
                bad.append(f"{h}: engine {a.get('engine')!r}")
# The 3-D compare has y columns that are not all 0 (the comparison covers them).
with h5py.File(f"{tmp}/cmp.h5/traj_ode_both.h5", "r") as f:
    if not any(abs(x) > 0 for x in f["body_y_m"][()]):
        bad.append("traj_ode_both.h5: body_y_m is all 0 on slope30_3d")
    if f.attrs["scenario"] != "slope30_3d":
        bad.append(f"traj_ode_both.h5: scenario {f.attrs['scenario']!r}")
for b in bad:
    print(b)
print(f"compared {files} trajectory files")
sys.exit(1 if bad or files < 8 else 0)
PY
check "every HDF5 trajectory equals its CSV bit for bit, with units and provenance" test $? -eq 0

valid() { $py "$validate" "$schemas" "$@" > "$tmp/validate.txt" 2>&1 || { cat "$tmp/validate.txt"; return 1; }; }
check "the HDF5 trajectories validate (hopslope-trajectory-hdf5-1)" \
  valid "$tmp"/cmp.h5/traj_*.h5 "$tmp/run.h5/trajectory.h5" "$tmp"/paper.h5/traj_*.h5
mkdir -p "$tmp/bad"
$py - "$tmp/run.h5/trajectory.h5" "$tmp/bad" <<'PY'
import shutil, sys
import h5py
src, out = sys.argv[1], sys.argv[2]
for what in ("unit", "dataset", "commit"):
    dst = f"{out}/traj_{what}.h5"
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as f:
        if what == "unit":
            del f["drift_m"].attrs["unit"]
        elif what == "dataset":
            del f["stance"]
        else:
            del f.attrs["commit"]
PY
for what in unit dataset commit; do
  check "an HDF5 trajectory without its $what fails validation" \
    bash -c '! "$0" "$1" "$2" "$3" > /dev/null 2>&1' "$py" "$validate" "$schemas" "$tmp/bad/traj_$what.h5"
done

# The plots and report.html read HDF5; `hopslope plot` redraws an HDF5 folder.
"$bin" run --engine core --set duration_s=0.2 --set decimation=10 --trajectory-format hdf5 --out "$tmp/plotted" > /dev/null 2>&1
check "run --trajectory-format hdf5 with plots exits 0" test $? -eq 0
check "its plots and report.html are drawn from trajectory.h5" \
  test -s "$tmp/plotted/paths.png" -a -s "$tmp/plotted/drift.png" -a -s "$tmp/plotted/report.html" -a ! -e "$tmp/plotted/PLOTS-FAILED.txt"
check "report.html animates the HDF5 run" grep -q "trajectory.h5" "$tmp/plotted/report.html"
"$bin" plot "$tmp/cmp.h5" > /dev/null 2>&1
check "hopslope plot on a compare of HDF5 trajectories exits 0" test $? -eq 0
check "... and draws its plots" test -s "$tmp/cmp.h5/paths.png" -a -s "$tmp/cmp.h5/report.html" -a ! -e "$tmp/cmp.h5/PLOTS-FAILED.txt"

echo "hdf5_trajectory: $pass passed, $fail failed"
test "$fail" -eq 0
