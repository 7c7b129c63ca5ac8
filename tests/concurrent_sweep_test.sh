#!/usr/bin/env bash
# Two sweeps started together into one new folder, 16 times (the second 0, 1, 2 or 5 ms
# after the first): one publishes the complete results (exit 0); the other, the loser,
# says one of two things in one line: the record log is being written by another
# hopslope sweep (exit 1, nothing run), or, when the winner had already finished, the folder
# already holds every record of the shard (exit 2, add --resume). Never "No such file or
# directory", never "neither empty nor a sweep folder" (a manifest that appeared while the
# folder was being looked at), never "already holds" fewer records than the plan (the
# records of a sweep still running).
# Usage: concurrent_sweep_test.sh path/to/hopslope
set -u
bin=$1
. "$(dirname "$0")/shell_harness.sh"
unset HOPSLOPE_PLUGIN_PATH

cat > "$tmp/small.json" <<JSON
{"name": "small", "scenario": "slope30", "set": {"duration_s": 0.02},
 "engines": ["core"], "axes": [{"key": "slope_deg", "values": [10, 20, 30]}]}
JSON
"$bin" sweep "$tmp/small.json" --out "$tmp/ref" --no-plots > /dev/null 2>&1
check "reference sweep: exit 0" test $? -eq 0

lock_msg="^hopslope: error: '$tmp/race[0-9]*/records-1-of-1.jsonl' is being written by another hopslope sweep (the same shard); nothing run\$"
done_msg="^hopslope: bad input: --out: '$tmp/race[0-9]*' already holds 3 records of this shard; add --resume to run only the missing cases\$"
bad=0
kinds=""
for i in $(seq 16); do
  delays=(0 0.001 0.002 0.005)
  "$bin" sweep "$tmp/small.json" --out "$tmp/race$i" --no-plots > /dev/null 2> "$tmp/a$i" &
  pa=$!
  sleep "${delays[$((i % 4))]}"
  "$bin" sweep "$tmp/small.json" --out "$tmp/race$i" --no-plots > /dev/null 2> "$tmp/b$i" &
  pb=$!
  wait $pa; ra=$?
  wait $pb; rb=$?
  # The winner: exit 0 and the reference results; the loser: the other file.
  if [ $ra -eq 0 ] && [ $rb -ne 0 ]; then lrc=$rb; lerr="$tmp/b$i"
  elif [ $rb -eq 0 ] && [ $ra -ne 0 ]; then lrc=$ra; lerr="$tmp/a$i"
  else
    bad=$((bad + 1)); echo "  try $i: exits $ra and $rb (want one 0, one not)"; continue
  fi
  cmp -s "$tmp/race$i/results/results.csv" "$tmp/ref/results/results.csv" ||
    { bad=$((bad + 1)); echo "  try $i: the winner's results differ from the reference"; }
  lines=$(grep -c '^hopslope' "$lerr")
  if [ "$lrc" -eq 1 ] && [ "$lines" -eq 1 ] && grep -q "$lock_msg" "$lerr"; then kinds="$kinds lock"
  elif [ "$lrc" -eq 2 ] && [ "$(wc -l < "$lerr")" -eq 1 ] && grep -q "$done_msg" "$lerr"; then kinds="$kinds done"
  else
    bad=$((bad + 1)); echo "  try $i: the loser exited $lrc saying: $(grep '^hopslope' "$lerr")"
  fi
done
echo "losers:$kinds"
check "16 pairs of concurrent sweeps: a complete winner, a loser with the lock's message or every record done" test $bad -eq 0

echo "concurrent_sweep: $pass passed, $fail failed"
test "$fail" -eq 0
