#!/bin/bash
# The merge: joins every shard's directory into the sweep's result. Submitted by submit.sh with
# --dependency=afterok on the job array, so it starts only when every task succeeded.
#SBATCH --job-name=octoftc-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:10:00
set -euo pipefail

DIR=${OCTOFTC_DIR:?submit with cluster/submit.sh}
OUT=${OCTOFTC_OUT:?submit with cluster/submit.sh}

"$DIR/octoftc" merge --out "$OUT/merged" --force "$OUT"/shard-*
