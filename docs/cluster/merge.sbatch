#!/usr/bin/env bash
# Joins the shares compare.sbatch's array wrote into the whole comparison: the JSON and
# the curves as CSV, as one `bernstein compare` writes them (add --png FILE for the figure).
#SBATCH --job-name=bernstein-merge
#SBATCH --time=00:10:00
#SBATCH --output=bernstein-merge-%j.log
set -euo pipefail
BERNSTEIN=${BERNSTEIN:-bernstein}
OUT=${OUT:-$PWD/shares}
"$BERNSTEIN" compare-merge "$OUT"/share-*.json --json "$OUT/compare.json" --csv "$OUT/compare.csv"
