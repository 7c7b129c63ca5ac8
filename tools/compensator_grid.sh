#!/usr/bin/env bash
# The compensator over a grid of operating points, every engine: step1 and both at
# slopes 10/20/30 deg x mu_static 0.6/0.8/1.0 x dt 5/20/50 us x control rate
# every sample/10 kHz/1 kHz (81 points per engine and mode), 3 s each. Prints one CSV row per
# point and a summary: does `both` stand, and is it no worse than `step1`?
# (A stop-gap until a sweep command exists; docs/results.md has the measured table.)
#
#   tools/compensator_grid.sh path/to/hopslope [engine ...] > grid.csv
#
# Environment: DURATION=S runs S seconds instead of 3 (the 30-s column of docs/results.md
# section 2a: DURATION=30); CORNERS=1 runs only the grid's corners (slopes 10/30 deg x
# mu_static 0.6/1.0 x dt 5/20 us, control every sample: 8 points per engine and mode);
# MODES="both" runs only those modes (default "step1 both"; a mode not run is an empty field).
set -euo pipefail
bin=${1:?usage: compensator_grid.sh path/to/hopslope [engine ...]}
shift
engines=("$@")
[ ${#engines[@]} -gt 0 ] || mapfile -t engines < <("$bin" engines | awk '{print $1}')
py=/usr/bin/python3
duration=${DURATION:-3}
modes=${MODES:-step1 both}
one() {  # engine slope mu dt rate -> CSV row
  local e=$1 sl=$2 mu=$3 dt=$4 rate=$5 row="$1,$2,$3,$4,$5"
  for m in step1 both; do
    case " $modes " in *" $m "*) ;; *) row+=",,,,,,"; continue ;; esac
    row+=,$("$bin" run --engine "$e" --control "$m" --set slope_deg="$sl" --set mu_static="$mu" --set dt_s="$dt" \
      --set control_rate_hz="$rate" --set duration_s="$duration" --json 2>/dev/null | $py -c '
import json, sys
j = json.load(sys.stdin)
d = j["drift_m"] if j["status"] == "ok" else j["status"]
print("%s,%d,%d,%d,%r,%r" % (d if isinstance(d, str) else repr(d), j["fell"], j["hops"], j["bounces"], j["longest_bounce_s"],
                             j["foot_slip_path_m"]))')
  done
  echo "$row"
}
export -f one
export bin py duration modes
if [ "${CORNERS:-0}" = 1 ]; then slopes="10 30" mus="0.6 1.0" dts="5e-6 2e-5" rates="0"
else slopes="10 20 30" mus="0.6 0.8 1.0" dts="5e-6 2e-5 5e-5" rates="0 10000 1000"; fi
echo "engine,slope_deg,mu_static,dt_s,rate_hz,step1_drift_m,step1_fell,step1_hops,step1_bounces,step1_longest_bounce_s,step1_foot_slip_path_m,both_drift_m,both_fell,both_hops,both_bounces,both_longest_bounce_s,both_foot_slip_path_m"
for e in "${engines[@]}"; do for sl in $slopes; do for mu in $mus; do for dt in $dts; do
  for rate in $rates; do echo "$e $sl $mu $dt $rate"; done; done; done; done; done |
  xargs -P "$(nproc)" -L 1 bash -c 'one "$@"' _ | sort -t, -k1,1 -k2,2n -k3,3n -k4,4g -k5,5n > "${TMPDIR:-/tmp}/grid.$$"
cat "${TMPDIR:-/tmp}/grid.$$"
$py - "${TMPDIR:-/tmp}/grid.$$" >&2 <<'PY'
import csv, sys
cols = "engine,slope_deg,mu_static,dt_s,rate_hz,s_d,s_f,s_h,s_b,s_lb,s_slip,b_d,b_f,b_h,b_b,b_lb,b_slip".split(",")
rows = [dict(zip(cols, r)) for r in csv.reader(open(sys.argv[1]))]
for e in sorted({r["engine"] for r in rows}):
    rs = [r for r in rows if r["engine"] == e]
    def num(v):
        try: return abs(float(v))
        except ValueError: return None  # a mode not run, or a run that did not end healthy
    for m, d, f, lb in (("step1", "s_d", "s_f", "s_lb"), ("both", "b_d", "b_f", "b_lb")):
        run = [r for r in rs if r[f] != ""]
        if not run: continue
        fell = [r for r in run if r[f] == "1"]
        bad = [r for r in run if num(r[d]) is None]
        vals = [num(r[d]) for r in run if num(r[d]) is not None]
        print(f"{e} {m}: {len(run)} points; fell {len(fell)}"
              + "".join(f" ({r['slope_deg']} deg, mu {r['mu_static']}, dt {r['dt_s']}, rate {r['rate_hz']})" for r in fell)
              + f", not healthy {len(bad)}; max |drift| {max(vals) if vals else float('nan'):.3g} m, "
              f"longest bounce {max(float(r[lb]) for r in run):.3g} s")
    both = [r for r in rs if r["b_f"] != "" and r["s_f"] != "" and num(r["b_d"]) is not None and num(r["s_d"]) is not None]
    if both:
        print(f"{e}: both worse than step1 at {sum(num(r['b_d']) > num(r['s_d']) for r in both)} of {len(both)} points")
PY
rm -f "${TMPDIR:-/tmp}/grid.$$"
