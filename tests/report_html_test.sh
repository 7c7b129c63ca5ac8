#!/usr/bin/env bash
# report.html in a real browser: a compare, a run in space (slope30_3d) and a sweep, each
# opened in headless Chromium with the network off (a network namespace of its own when
# `unshare -n` works here, else Chromium's own resolver and proxy pointed at nothing; the
# page's Content-Security-Policy allows no fetch either way). For each page: it holds no
# http(s) reference, it says it rendered every run of the folder (data-rendered = data-runs
# = the number of trajectories), every inlined plot decoded, no script error; and a
# screenshot shows the player's canvases drawn (the canvas background the script paints,
# and each engine's colour inside it), which a blank or failed canvas does not.
# Usage: report_html_test.sh path/to/hopslope   (exit 77, skipped, when chromium is missing)
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "report_html: SKIPPED: chromium is not installed (./setup.sh test installs it)"
  exit 77
fi
netns=()
if unshare -n true 2> /dev/null; then netns=(unshare -n); fi

browse() {  # browse PAGE MODE OUT: MODE dump (the DOM after the scripts ran) or shot (a PNG)
  local profile
  profile=$(mktemp -d "$tmp/profile.XXXXXX")
  local args=(--headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$profile"
              --host-resolver-rules="MAP * ~NOTFOUND" --proxy-server="socks5://127.0.0.1:9"
              --virtual-time-budget=5000 --window-size=1400,1100)
  if [ "$2" = dump ]; then
    timeout 120 "${netns[@]}" "$chromium" "${args[@]}" --dump-dom "file://$1" > "$3" 2> "$tmp/chromium.err"
  else
    timeout 120 "${netns[@]}" "$chromium" "${args[@]}" --screenshot="$3" "file://$1" > /dev/null 2> "$tmp/chromium.err"
  fi
}

page_checks() {  # page_checks NAME DIR RUNS: RUNS is how many trajectories the player must show
  local name=$1 dir=$2 runs=$3
  check "$name: report.html written" test -s "$dir/report.html"
  check "$name: report.html references nothing on the network" \
    sh -c "! grep -Eiq '(src|href)=\"?(https?:)?//|url\\((https?:)?//' '$dir/report.html'"
  browse "$dir/report.html" dump "$tmp/$name.dom"
  check "$name: chromium dumped the page" test -s "$tmp/$name.dom"
  $py - "$tmp/$name.dom" "$runs" <<'PY'
import re, sys
dom = open(sys.argv[1]).read()
runs = int(sys.argv[2])
body = re.search(r"<body([^>]*)>", dom).group(1)
attr = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body))
assert "error" not in attr, attr
assert attr.get("runs") == str(runs), (attr, runs)
assert attr.get("rendered") == str(runs), (attr, runs)
assert int(attr.get("images", "0")) >= 1 and attr.get("images") == attr.get("images-loaded"), attr
status = re.search(r'id="render-status">([^<]*)<', dom).group(1)
assert status == "rendered %d of %d runs" % (runs, runs) or (runs == 0 and status.startswith("rendered 0 of 0")), status
PY
  check "$name: the page rendered all $runs runs and decoded every plot" test $? -eq 0
  if [ "$runs" -gt 0 ]; then
    browse "$dir/report.html" shot "$tmp/$name.png"
    $py - "$tmp/$name.png" "$dir/report.html" <<'PY'
import json, re, sys
from PIL import Image
im = Image.open(sys.argv[1]).convert("RGB")
px = im.load()
w, h = im.size
page = open(sys.argv[2]).read()
data = json.loads(re.search(r'id="hop-data">(.*?)</script>', page, re.S).group(1).replace("<\\/", "</"))
colors = {tuple(int(r["color"][i:i + 2], 16) for i in (1, 3, 5)) for r in data["runs"]}
bg = (243, 246, 250)  # the canvas background the player paints
n_bg = 0
n_col = {c: 0 for c in colors}
for y in range(0, h):
    for x in range(0, w):
        p = px[x, y]
        if p == bg:
            n_bg += 1
        elif p in n_col:
            n_col[p] += 1
# At least one whole canvas (380 x 300) of painted background, minus what is drawn on it,
# and each engine's body disc (radius 9 px) in its colour.
assert n_bg > 60000, ("canvas background pixels", n_bg)
assert all(v >= 100 for v in n_col.values()), ("engine colour pixels", n_col)
PY
    check "$name: the screenshot shows the canvases drawn" test $? -eq 0
  fi
}

engines=core
"$bin" engines | grep -q '^ode ' && engines=core,ode
n_engines=$(echo "$engines" | tr ',' '\n' | wc -l)

"$bin" compare --engines "$engines" --tilts 0 --set duration_s=0.4 --set decimation=20 --out "$tmp/compare" > /dev/null 2> "$tmp/stderr"
check "compare --out exits 0" test $? -eq 0
page_checks compare "$tmp/compare" $((3 * n_engines))
# report.md links the plots that were drawn, and each one it links is in the folder.
links=$(sed -n 's/^!\[[^]]*\](\([^)]*\))$/\1/p' "$tmp/compare/report.md")
check "compare: report.md links paths.png and drift.png (got: $links)" test "$(echo $links)" = "paths.png drift.png"
for l in $links; do check "compare: report.md's $l is in the folder" test -s "$tmp/compare/$l"; done

"$bin" run --engine core --scenario slope30_3d --control both --set duration_s=0.4 --set decimation=20 --out "$tmp/run3d" > /dev/null 2> "$tmp/stderr"
check "run slope30_3d --out exits 0" test $? -eq 0
page_checks run3d "$tmp/run3d" 1
check "run3d: the player knows the run is in space" grep -q '"in_space":true' "$tmp/run3d/report.html"

cat > "$tmp/small.json" <<'SPEC'
{
  "name": "small",
  "engines": ["core"],
  "controls": ["none", "both"],
  "set": {"duration_s": 0.3, "dt_s": 2e-5},
  "axes": [{"key": "slope_deg", "values": [20, 30]}, {"key": "tilt_deg", "values": [0.006, 1]}]
}
SPEC
"$bin" sweep "$tmp/small.json" --jobs 1 --out "$tmp/sweep" > /dev/null 2> "$tmp/stderr"
check "sweep --out exits 0" test $? -eq 0
page_checks sweep "$tmp/sweep/results" 0
check "sweep: the page holds the results table" grep -q '<h2>results.csv (8 rows)</h2>' "$tmp/sweep/results/report.html"

echo "report_html: $pass passed, $fail failed"
test "$fail" -eq 0
