#!/usr/bin/env bash
# The installed Python package as a user meets it: `cmake --install` into a temporary
# prefix, then Debian's python3 with only PYTHONPATH=<prefix>/lib/python3/dist-packages
# (docs/python.md), from a folder outside the source and build trees, imports hopslope from
# the prefix and runs a short run, whose metrics must equal the installed binary's
# `hopslope run --json` bit for bit.
# Usage: python_install_test.sh BUILD_DIR
set -u
build=$1
. "$(dirname "$0")/shell_harness.sh"
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1
check "cmake --install exits 0" test $? -eq 0 || cat "$tmp/install.log"
site="$prefix/lib/python3/dist-packages"
check "installed the package in lib/python3/dist-packages/hopslope" test -f "$site/hopslope/__init__.py"
check "installed the extension beside it" bash -c "ls '$site'/hopslope/_hopslope*.so > /dev/null"

cat > "$tmp/use.py" <<'PY'
import json, os, struct, subprocess, sys
import hopslope
prefix = sys.argv[1]
assert hopslope.__file__.startswith(prefix + "/"), hopslope.__file__
sc = hopslope.Scenario("slope30").set("duration_s", 0.4)
r = hopslope.run(sc, "core", control="both")
assert r.status == "ok", r.status
ref = json.loads(subprocess.run([prefix + "/bin/hopslope", "run", "--json", "--control", "both",
                                 "--set", "duration_s=0.4"], check=True, stdout=subprocess.PIPE).stdout)
timing = set(hopslope.TIMING_KEYS)
def same(a, b):
    if isinstance(a, float):
        return isinstance(b, float) and struct.pack("<d", a) == struct.pack("<d", b)
    if isinstance(a, dict):
        return isinstance(b, dict) and list(a) == list(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b
assert same({k: v for k, v in r.metrics.items() if k not in timing},
            {k: v for k, v in ref.items() if k not in timing}), "metrics differ from the installed binary's"
print("drift_m", r.drift_m)
PY
mkdir "$tmp/elsewhere"
(cd "$tmp/elsewhere" && env -u PYTHONHOME PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 "$py" "$tmp/use.py" "$prefix") \
  > "$tmp/use.txt" 2>&1
check "python3 with PYTHONPATH=<prefix>/lib/python3/dist-packages runs hopslope from the prefix" test $? -eq 0 \
  || cat "$tmp/use.txt"
check "it printed the drift" grep -q "^drift_m " "$tmp/use.txt"

echo "python_install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
