#!/usr/bin/env bash
# Submits a sharded hopslope sweep to Slurm: a job array of SHARDS tasks and a merge job
# that starts only after all of them succeeded (--dependency=afterok). Prints both job ids.
# Usage: tools/cluster/submit_sweep.sh SPEC OUT SHARDS [extra sbatch options for both jobs]
set -euo pipefail
spec=${1:?usage: submit_sweep.sh SPEC OUT SHARDS [sbatch options]}
out=${2:?out}
shards=${3:?shards}
shift 3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
array=$(sbatch --parsable "$@" --array=1-"$shards" --chdir="$out" "$here/sweep.sbatch" run "$spec" "$out" "$shards")
array=${array%%;*}
merge=$(sbatch --parsable "$@" --dependency=afterok:"$array" --chdir="$out" "$here/sweep.sbatch" merge "$spec" "$out" "$shards")
merge=${merge%%;*}
echo "array $array merge $merge"
