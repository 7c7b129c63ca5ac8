#!/usr/bin/env bash
# ./setup.sh test-cluster: a one-node Slurm cluster on this machine (munged, slurmctld and
# slurmd, as root, every file in a temporary folder), a small sweep submitted as a job array
# of 4 shards plus a merge job with --dependency=afterok, the merged results compared byte
# for byte with an unsharded run, and every daemon this script started stopped by its pid.
# In a container: ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroups).
# Usage: tools/cluster/test_cluster.sh path/to/hopslope
set -u
bin=$(readlink -f "${1:?usage: test_cluster.sh path/to/hopslope}")
here=$(cd "$(dirname "$0")" && pwd)
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" > /dev/null || { echo "test-cluster: $tool is missing (./setup.sh deps installs slurm-wlm and munge)" >&2; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "test-cluster: must run as root (munged and slurmd run as root here)" >&2; exit 1; }

t=$(mktemp -d /tmp/hopslope-cluster.XXXXXX)
chmod 755 "$t"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2> /dev/null
    wait "$p" 2> /dev/null
  done
  if [ ${#pids[@]} -gt 0 ]; then
    local left=()
    for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null && left+=("$p"); done
    echo "test-cluster: stopped the daemons it started (pids ${pids[*]}); still running: ${left[*]:-none}"
  fi
  rm -rf "$t"
}
trap cleanup EXIT
fail() {
  echo "test-cluster: FAIL: $*" >&2
  for f in "$t"/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -15 "$f" >&2; }; done
  exit 1
}

# munge: a fresh key and a private socket.
mkdir -p "$t/munge"
chmod 711 "$t/munge"
mungekey --create --keyfile="$t/munge/munge.key" > /dev/null 2>&1 || fail "mungekey"
chmod 400 "$t/munge/munge.key"
munged --foreground --force --key-file="$t/munge/munge.key" --socket="$t/munge/munge.socket" \
  --pid-file="$t/munge/munged.pid" --log-file="$t/munged.log" --seed-file="$t/munge/munge.seed" \
  > "$t/munged.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do [ -S "$t/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$t/munge/munge.socket" ] || fail "munged did not start"

# Slurm: one node (this machine, as localhost), ports picked from this script's pid.
port=$((20000 + ($$ % 20000)))
cpus=$(nproc)
mkdir -p "$t/state" "$t/spool"
cat > "$t/slurm.conf" <<CONF
ClusterName=hopslope-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$t/slurm.conf
slurmctld -D -i -f "$t/slurm.conf" > "$t/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$t/slurm.conf" > "$t/slurmd.out.log" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 1 100); do
  if sinfo -h -o '%T' 2> /dev/null | grep -Eq '^(idle|mixed|allocated)'; then up=1; break; fi
  sleep 0.2
done
[ "$up" -eq 1 ] || fail "the node did not come up ($(sinfo -h 2>&1 | head -1))"
echo "test-cluster: slurmctld, slurmd and munged up (pids ${pids[*]}), node $(sinfo -h -o '%N %T %c CPUs')"

# The sweep: 16 short cases, 4 shards as a job array, then the merge after afterok.
cat > "$t/spec.json" <<'SPEC'
// The test-cluster sweep.
{
  "name": "cluster",
  "engines": ["core"],
  "controls": ["none", "step1", "both"],
  "set": {"duration_s": 0.8, "dt_s": 1e-5},
  "axes": [
    {"key": "slope_deg", "values": [10, 20, 30]},
    {"key": "tilt_deg", "values": [0.006, 1]}
  ]
}
SPEC
mkdir -p "$t/out"
chmod -R a+rwX "$t/out"
ids=$(HOPSLOPE="$bin" "$here/submit_sweep.sh" "$t/spec.json" "$t/out" 4) || fail "sbatch"
echo "test-cluster: submitted: $ids"
merge_id=${ids##* }
state=""
for _ in $(seq 1 600); do
  state=$(scontrol show job "$merge_id" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case "$state" in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) break ;; esac
  sleep 0.2
done
echo "test-cluster: merge job $merge_id: $state"
[ "$state" = COMPLETED ] || { cat "$t"/out/*.out >&2 2> /dev/null; fail "the merge job ended $state"; }
for k in 1 2 3 4; do
  [ -s "$t/out/shard-$k/records-$k-of-4.jsonl" ] || fail "shard $k wrote no records"
done

# The same sweep unsharded, on this machine: the merged results must be the same bytes.
"$bin" sweep "$t/spec.json" --out "$t/ref" --no-plots > /dev/null 2> "$t/ref.log" || fail "the unsharded run"
for f in results.csv results.jsonl; do
  cmp "$t/ref/results/$f" "$t/out/results/$f" || fail "$f of the cluster run differs from the unsharded run"
done
for f in drift_maps.png hold_fall_boundary.png engine_disagreement.png report.md; do
  [ -s "$t/out/results/$f" ] || fail "the merge job did not write $f"
done
echo "test-cluster: PASS: 4 array tasks + merge (afterok); results.csv ($(wc -l < "$t/out/results/results.csv") lines) and results.jsonl equal the unsharded run byte for byte"
