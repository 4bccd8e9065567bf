#!/usr/bin/env bash
# usage: examples/slurm/submit.sh sweep|footprint [SBATCH_OPTION...]
# Submits the array job examples/slurm/STUDY.sbatch (the options are its own,
# e.g. --array=3 to rerun task 3, --partition=P) and merge.sbatch, which
# starts once every task of it has succeeded (--dependency=afterok) and is
# cancelled when one fails. Settings from the environment, as the scripts
# say; OUT defaults to the study's name, --array to 1-$SHARDS (default 4).
# Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
study=${1:-}
case $study in
sweep | footprint) shift ;;
*)
    echo "usage: $0 sweep|footprint [SBATCH_OPTION...]" >&2
    exit 2
    ;;
esac
export OUT=${OUT:-$study} SHARDS=${SHARDS:-4}
array=$(sbatch --parsable --array="1-$SHARDS" "$@" "$here/$study.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --job-name="hgv-$study-merge" "$here/merge.sbatch")
merge=${merge%%;*}
echo "$array $merge"
