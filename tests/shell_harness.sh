# The harness the shell tests share (sourced, not run): Debian's python for JSON checks, a
# temporary folder removed on exit, and `check NAME CONDITION...`, which counts passes and
# failures and names each failure. Each test ends by printing "<name>: N passed, N failed".
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name"; fi
}
