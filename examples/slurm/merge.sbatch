#!/bin/bash
# Joins $OUT-1 .. $OUT-$SHARDS (the shards of sweep.sbatch or footprint.sbatch,
# same environment) into $OUT. Exits 1, listing them, when points are missing:
# rerun their tasks (they resume), then this again. submit.sh starts it after
# the array with --dependency=afterok.
#SBATCH --job-name=hgv-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=500M
#SBATCH --time=00:30:00
#SBATCH --output=%x-%j.out
set -euo pipefail
HGVOPT=${HGVOPT:-hgvopt}
SHARDS=${SHARDS:-4}
OUT=${OUT:?set OUT as for the array job (sweep, footprint, ...)}
MERGE_ARGS=${MERGE_ARGS:-}                      # e.g. '--no-plots'
export OMP_NUM_THREADS=1
dirs=()
for k in $(seq "$SHARDS"); do dirs+=("$OUT-$k"); done
read -ra extra <<<"$MERGE_ARGS"
exec "$HGVOPT" merge --out "$OUT" "${dirs[@]}" ${extra[@]+"${extra[@]}"}
