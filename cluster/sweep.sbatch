#!/bin/bash
# One shard of the sweep: task K of the job array runs `octoftc sweep --shard K/N`.
# Submitted by submit.sh, which sets the variables below and gives --array, --cpus-per-task
# and --output; sbatch copies this file at submission and exports the submitter's environment.
#SBATCH --job-name=octoftc-sweep
#SBATCH --mem=1G                  # measured: 54 MB resident with 2 worker threads
#SBATCH --time=00:10:00           # 1 000 runs per shard at ~60 ms CPU each: ~15 s on 4 CPUs
set -euo pipefail

DIR=${OCTOFTC_DIR:?submit with cluster/submit.sh}   # the runner and the two FMUs
OUT=${OCTOFTC_OUT:?submit with cluster/submit.sh}   # shared filesystem, visible to the merge job
N=${OCTOFTC_SHARDS:?submit with cluster/submit.sh}
RUNS=${OCTOFTC_RUNS:?submit with cluster/submit.sh}

# What is swept: $OCTOFTC_SWEEP, the sweep's own arguments (split at spaces, so no space
# inside one), else the octorotor study below. A system file's Monte-Carlo sweep through its
# generated FMUs (docs/cluster.md; the generic binaries in $DIR/lipsys-binaries):
#   OCTOFTC_SWEEP="--system $DIR/my_system.toml --gains $DIR/my_gains.toml --param fa.u=0:1"
if [ -n "${OCTOFTC_SWEEP:-}" ]; then
    read -r -a sweep <<< "$OCTOFTC_SWEEP"
else
    sweep=(--plant-fmu "$DIR/octorotor_plant.fmu" --controller-fmu "$DIR/octorotor_ftc.fmu"
        --scenario actuator_sensor --controller proposed
        --param 'loe[2]=0.0:0.95' --param 'sensor_bias[4]=0.0:0.5' --param fault_time=2:15)
fi

# The same command line in every task: only --shard differs. Results go to a per-shard
# directory, written complete or not at all (a rerun of a failed task replaces it with --force).
"$DIR/octoftc" sweep "${sweep[@]}" \
    --runs "$RUNS" --seed 2024 \
    --shard "$SLURM_ARRAY_TASK_ID/$N" --jobs "$SLURM_CPUS_PER_TASK" --quiet \
    --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" --force
