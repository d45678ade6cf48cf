#!/bin/bash
# Submits the sweep's job array and the merge that depends on all of it (afterok); prints
# "array JOBID merge JOBID". Settings, from the environment:
#   OCTOFTC_OUT     output directory on a filesystem every node sees (required)
#   OCTOFTC_DIR     where the runner and the two FMUs were copied   [$HOME/octoftc]
#   OCTOFTC_SHARDS  N, the number of shards                          [100]
#   OCTOFTC_RUNS    Monte-Carlo runs of the whole sweep              [100000]
#   OCTOFTC_CPUS    CPUs of each shard task                          [4]
#   OCTOFTC_TASKS   which tasks to submit, sbatch --array syntax     [0-(N-1), all of them]
# Rerunning failed tasks: the same settings with OCTOFTC_TASKS=17,42 (a new merge comes along).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

export OCTOFTC_OUT=${OCTOFTC_OUT:?set OCTOFTC_OUT to a directory every node sees}
export OCTOFTC_DIR=${OCTOFTC_DIR:-$HOME/octoftc}
export OCTOFTC_SHARDS=${OCTOFTC_SHARDS:-100}
export OCTOFTC_RUNS=${OCTOFTC_RUNS:-100000}
cpus=${OCTOFTC_CPUS:-4}
tasks=${OCTOFTC_TASKS:-0-$((OCTOFTC_SHARDS - 1))}

mkdir -p "$OCTOFTC_OUT/logs"
array=$(sbatch --parsable --array="$tasks" --cpus-per-task="$cpus" \
    --output="$OCTOFTC_OUT/logs/shard-%a.out" "$here/sweep.sbatch")
array=${array%%;*}   # --parsable prints "id" or "id;cluster"
merge=$(sbatch --parsable --dependency="afterok:$array" \
    --output="$OCTOFTC_OUT/logs/merge.out" "$here/merge.sbatch")
echo "array ${array} merge ${merge%%;*}"
