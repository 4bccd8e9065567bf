#!/bin/bash
# A sweep as a Slurm job array: task K runs shard K of SHARDS into $OUT-K.
#   examples/slurm/submit.sh sweep            the array, then merge.sbatch into $OUT
#   bash examples/slurm/sweep.sbatch K        shard K without Slurm (parallel.sh)
# Settings come from the environment (sbatch passes it on); the defaults are
# a 40-point heat-flux sweep of HGV-A1 in chains of 5: 2 chains per task.
#SBATCH --job-name=hgv-sweep
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=500M
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
HGVOPT=${HGVOPT:-hgvopt}                        # the hgvopt command
PROBLEM=${PROBLEM:-problems/hgv-a1-max-range.ini}
VARY=${VARY:-limits.heat_flux=1:10:40 MW/m2}    # ';' between the axes of a grid
CHAIN=${CHAIN:-5}
SHARDS=${SHARDS:-4}                             # the top of --array
OUT=${OUT:-sweep}                               # shards write $OUT-1 .. $OUT-$SHARDS
HGVOPT_ARGS=${HGVOPT_ARGS:-}                    # more options, e.g. '--intervals 200'
export OMP_NUM_THREADS=1 SCOTCH_PTHREAD_NUMBER=1
k=${1:-${SLURM_ARRAY_TASK_ID:-}}
[[ $k =~ ^[0-9]+$ && $k -ge 1 && $k -le $SHARDS ]] || {
    echo "sweep.sbatch: shard '$k' is not in 1..$SHARDS (submit with --array=1-$SHARDS)" >&2
    exit 2
}
vary=()
IFS=';' read -ra axes <<<"$VARY"
for a in "${axes[@]}"; do vary+=(--vary "$a"); done
read -ra extra <<<"$HGVOPT_ARGS"
exec "$HGVOPT" sweep "$PROBLEM" "${vary[@]}" --chain "$CHAIN" --shard "$k/$SHARDS" \
    -j "${SLURM_CPUS_PER_TASK:-${CPUS:-1}}" --out "$OUT-$k" ${extra[@]+"${extra[@]}"}
