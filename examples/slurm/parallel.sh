#!/usr/bin/env bash
# usage: examples/slurm/parallel.sh sweep|footprint [PARALLEL_OPTION...]
# The shards of STUDY.sbatch with GNU parallel instead of Slurm, then the
# merge: on this machine (-j J: J shards at a time, CPUS workers each), or on
# other hosts (--sshloginfile FILE --workdir $PWD, with this directory and
# hgvopt at the same paths there: a shared filesystem). The settings are the
# environment's, as for submit.sh. Exits as the merge does.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
study=${1:-}
case $study in
sweep | footprint) shift ;;
*)
    echo "usage: $0 sweep|footprint [PARALLEL_OPTION...]" >&2
    exit 2
    ;;
esac
export OUT=${OUT:-$study} SHARDS=${SHARDS:-4}
vars=(HGVOPT PROBLEM VARY DIRECTIONS CHAIN SHARDS OUT HGVOPT_ARGS CPUS)
envs=()
for v in "${vars[@]}"; do
    if [ -n "${!v+x}" ]; then
        export "${v?}"
        envs+=(--env "$v")
    fi
done
rc=0
parallel --halt never "${envs[@]}" "$@" -q bash "$here/$study.sbatch" {} ::: $(seq "$SHARDS") || rc=$?
[ "$rc" = 0 ] || echo "parallel.sh: $rc shard(s) failed; rerun to resume them" >&2
bash "$here/merge.sbatch"
