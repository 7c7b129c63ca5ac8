#!/usr/bin/env bash
# The health margins of docs/results.md section 6: every engine x control mode on slope30
# (alpha0 = 0.006 deg, 3 s) and with one setting changed at a time. Prints one line per run:
# its status, the largest (E - E0 - W) / E_scale and penetration / foot radius. Not a ctest
# (about 6 minutes on one core): run it by hand after changing an engine or the monitor.
# Usage: health_sweep.sh path/to/hopslope
set -u
bin=$1
for v in "" "slope_deg=10" "slope_deg=20" "slope_deg=35" "mu_static=0.8" "mu_static=1.0" "dt_s=1e-5" "dt_s=2e-5" \
         "dt_s=5e-5"; do
  for e in $("$bin" engines | awk '{print $1}'); do
    for c in none step1 both; do
      set_arg=()
      [ -n "$v" ] && set_arg=(--set "$v")
      "$bin" run --engine "$e" --control "$c" "${set_arg[@]}" --set tilt_deg=0.006 --json 2> /dev/null |
        /usr/bin/python3 -c "
import json, sys
j = json.load(sys.stdin); h = j['health']
print(f\"{sys.argv[1]:7s} {sys.argv[2]:6s} {sys.argv[3] or 'default':14s} {j['status']:12s} \"
      f\"excess/E_scale={h['max_energy_excess_J'] / h['energy_allowance_J']:.3e} \"
      f\"penetration/radius={h['max_penetration_m'] / h['penetration_limit_m']:.3e}\")" "$e" "$c" "$v"
    done
  done
done
