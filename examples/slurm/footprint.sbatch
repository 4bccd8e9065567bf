#!/bin/bash
# A footprint as a Slurm job array: task K runs shard K of SHARDS into $OUT-K.
#   examples/slurm/submit.sh footprint        the array, then merge.sbatch into $OUT
#   bash examples/slurm/footprint.sbatch K    shard K without Slurm (parallel.sh)
# Settings come from the environment (sbatch passes it on); the defaults are
# HGV-A1's footprint on 24 directions in chains of 3: 2 chains per task.
#SBATCH --job-name=hgv-footprint
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=500M
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
HGVOPT=${HGVOPT:-hgvopt}                        # the hgvopt command
PROBLEM=${PROBLEM:-problems/hgv-a1-max-range.ini}
DIRECTIONS=${DIRECTIONS:-24}
CHAIN=${CHAIN:-3}
SHARDS=${SHARDS:-4}                             # the top of --array
OUT=${OUT:-footprint}                           # shards write $OUT-1 .. $OUT-$SHARDS
HGVOPT_ARGS=${HGVOPT_ARGS:-}                    # more options, e.g. '--intervals 200'
export OMP_NUM_THREADS=1 SCOTCH_PTHREAD_NUMBER=1
k=${1:-${SLURM_ARRAY_TASK_ID:-}}
[[ $k =~ ^[0-9]+$ && $k -ge 1 && $k -le $SHARDS ]] || {
    echo "footprint.sbatch: shard '$k' is not in 1..$SHARDS (submit with --array=1-$SHARDS)" >&2
    exit 2
}
read -ra extra <<<"$HGVOPT_ARGS"
exec "$HGVOPT" footprint "$PROBLEM" --directions "$DIRECTIONS" --chain "$CHAIN" --shard "$k/$SHARDS" \
    -j "${SLURM_CPUS_PER_TASK:-${CPUS:-1}}" --out "$OUT-$k" ${extra[@]+"${extra[@]}"}
