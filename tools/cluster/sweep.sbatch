#!/usr/bin/env bash
# A hopslope sweep on a Slurm cluster: one shard per array task, then one merge job.
#
#   tools/cluster/submit_sweep.sh SPEC OUT SHARDS      # submits both (below), prints the job ids
#
# or by hand:
#   jid=$(sbatch --parsable --array=1-SHARDS tools/cluster/sweep.sbatch run SPEC OUT SHARDS)
#   sbatch --dependency=afterok:$jid tools/cluster/sweep.sbatch merge SPEC OUT SHARDS
#
# Array task K runs `hopslope sweep SPEC --shard K/SHARDS --out OUT/shard-K` (cases whose
# index is K-1 modulo SHARDS; resumable: a requeued task continues with --resume), on
# $SLURM_CPUS_PER_TASK cores. The merge job runs `hopslope sweep merge OUT/shard-* --out
# OUT/results` only after every array task succeeded (afterok). $HOPSLOPE names the binary
# (default: hopslope on PATH). OUT must be on a file system every node sees.
#SBATCH --job-name=hopslope-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=hopslope-sweep-%A_%a.out
set -euo pipefail
mode=${1:?usage: sweep.sbatch run|merge SPEC OUT SHARDS}
spec=${2:?spec}
out=${3:?out}
shards=${4:?shards}
bin=${HOPSLOPE:-hopslope}
case "$mode" in
  run)
    k=${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=1-$shards}
    resume=()
    [ -e "$out/shard-$k/sweep.json" ] && resume=(--resume)  # a requeued or restarted task
    exec "$bin" sweep "$spec" --shard "$k/$shards" --out "$out/shard-$k" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
      --no-plots "${resume[@]}"
    ;;
  merge)
    dirs=()
    for k in $(seq 1 "$shards"); do dirs+=("$out/shard-$k"); done
    exec "$bin" sweep merge "${dirs[@]}" --out "$out/results"
    ;;
  *)
    echo "sweep.sbatch: mode must be run or merge (got '$mode')" >&2
    exit 2
    ;;
esac
