#!/usr/bin/env bash
# The compensator over a grid of operating points, every engine: step1 and both at
# slopes 10/20/30 deg x mu_static 0.6/0.8/1.0 x dt 5/20/50 us x control rate
# every sample/10 kHz/1 kHz (81 points per engine and mode), 3 s each. Prints one CSV row per
# point and a summary: does `both` stand, and is it no worse than `step1`?
# (A stop-gap until a sweep command exists; docs/results.md has the measured table.)
#
#   tools/compensator_grid.sh path/to/hopslope [engine ...] > grid.csv
set -euo pipefail
bin=${1:?usage: compensator_grid.sh path/to/hopslope [engine ...]}
shift
engines=("$@")
[ ${#engines[@]} -gt 0 ] || mapfile -t engines < <("$bin" engines | awk '{print $1}')
py=/usr/bin/python3
one() {  # engine slope mu dt rate -> CSV row
  local e=$1 sl=$2 mu=$3 dt=$4 rate=$5 row="$1,$2,$3,$4,$5"
  for m in step1 both; do
    row+=,$("$bin" run --engine "$e" --control "$m" --set slope_deg="$sl" --set mu_static="$mu" --set dt_s="$dt" \
      --set control_rate_hz="$rate" --json 2>/dev/null | $py -c '
import json, sys
j = json.load(sys.stdin)
print("%r,%d,%d,%d,%r" % (j["drift_m"], j["fell"], j["hops"], j["bounces"], j["longest_bounce_s"]))')
  done
  echo "$row"
}
export -f one
export bin py
echo "engine,slope_deg,mu_static,dt_s,rate_hz,step1_drift_m,step1_fell,step1_hops,step1_bounces,step1_longest_bounce_s,both_drift_m,both_fell,both_hops,both_bounces,both_longest_bounce_s"
for e in "${engines[@]}"; do for sl in 10 20 30; do for mu in 0.6 0.8 1.0; do for dt in 5e-6 2e-5 5e-5; do
  for rate in 0 10000 1000; do echo "$e $sl $mu $dt $rate"; done; done; done; done; done |
  xargs -P "$(nproc)" -L 1 bash -c 'one "$@"' _ | sort -t, -k1,1 -k2,2n -k3,3n -k4,4g -k5,5n > "${TMPDIR:-/tmp}/grid.$$"
cat "${TMPDIR:-/tmp}/grid.$$"
$py - "${TMPDIR:-/tmp}/grid.$$" >&2 <<'PY'
import csv, sys
cols = "engine,slope_deg,mu_static,dt_s,rate_hz,s_d,s_f,s_h,s_b,s_lb,b_d,b_f,b_h,b_b,b_lb".split(",")
rows = [dict(zip(cols, r)) for r in csv.reader(open(sys.argv[1]))]
for e in sorted({r["engine"] for r in rows}):
    rs = [r for r in rows if r["engine"] == e]
    fell = sum(r["b_f"] == "1" for r in rs)
    worse = sum(abs(float(r["b_d"])) > abs(float(r["s_d"])) for r in rs)
    print(f"{e}: {len(rs)} points; both fell {fell}, both worse than step1 {worse}; "
          f"max |both| {max(abs(float(r['b_d'])) for r in rs):.3g} m, max |step1| {max(abs(float(r['s_d'])) for r in rs):.3g} m, "
          f"longest bounce {max(float(r['b_lb']) for r in rs):.3g} s")
PY
rm -f "${TMPDIR:-/tmp}/grid.$$"
