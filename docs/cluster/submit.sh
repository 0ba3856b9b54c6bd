#!/usr/bin/env bash
# Submits the comparison's array and, after every task of it succeeded, the merge.
set -euo pipefail
cd "$(dirname "$0")"
array=$(sbatch --parsable compare.sbatch)
sbatch --dependency=afterok:"${array%%;*}" merge.sbatch
