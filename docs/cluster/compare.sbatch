#!/usr/bin/env bash
# One share of a comparison per task of a Slurm job array: task K of N runs every N-th
# (learner, seed) unit, from the K-th, and writes its JSON; merge.sbatch, run after the
# array (sbatch --dependency=afterok:JOB), joins the shares into the whole comparison.
# submit.sh submits both. Settings by environment: BUDGET, SEEDS, EXTRA (any other
# options of `bernstein compare`, e.g. "--plant-error mass=+20% --learners ilc,pi2"),
# OUT (the shares' folder), BERNSTEIN (the command line).
#SBATCH --job-name=bernstein-compare
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=bernstein-compare-%A_%a.log
set -euo pipefail
BERNSTEIN=${BERNSTEIN:-bernstein}
OUT=${OUT:-$PWD/shares}
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch compare.sbatch}
K=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch compare.sbatch}
mkdir -p "$OUT"
# shellcheck disable=SC2086 # EXTRA is a list of options
"$BERNSTEIN" compare --budget "${BUDGET:-10000}" --seeds "${SEEDS:-20}" ${EXTRA:-} \
    --shard "$K/$N" --json "$OUT/share-$K.json"
