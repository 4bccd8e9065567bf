#!/usr/bin/env bash
# Start-up cost of the hgvopt command: for each HGVOPT given (default
# build/hgvopt), the shared libraries it loads (ldd), the dynamic loader's
# relocations (LD_DEBUG=statistics), and the wall time of `--help`,
# `check` and a Shuttle `solve` as whole processes, the minimum and the
# median of RUNS runs each (date +%s%N around each run; pinned to CPU 0
# with taskset when there is one). Several HGVOPTs are run in turn, run by
# run, so that a drift of the machine's load hits them alike.
#   usage: bash tests/bench/startup.sh [-n RUNS] [HGVOPT ...]   (from the repository root)
set -euo pipefail
runs=20
if [ "${1:-}" = -n ]; then runs=$2; shift 2; fi
[ $# -gt 0 ] || set -- build/hgvopt
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)
export OMP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for bin in "$@"; do
    libs=$(ldd "$bin" | grep -c '=>')
    relocs=$(LD_DEBUG=statistics "$bin" --help 2>&1 >/dev/null | awk '/number of relocations:/ { print $NF; exit }')
    echo "$bin: $libs shared libraries, $relocs relocations at start-up"
done

# one LABEL ARGS...: RUNS runs of each HGVOPT with ARGS, interleaved; prints min and median [ms].
one() {
    local label=$1 i k
    shift
    for ((i = 0; i < runs; i++)); do
        k=0
        for bin in "${BINS[@]}"; do
            local t0 t1
            t0=$(date +%s%N)
            "${pin[@]}" "$bin" "$@" >/dev/null 2>&1 || true
            t1=$(date +%s%N)
            echo $(((t1 - t0) / 1000)) >>"$tmp/$label.$k"
            k=$((k + 1))
        done
    done
    k=0
    for bin in "${BINS[@]}"; do
        sort -n "$tmp/$label.$k" | awk -v b="$bin" -v l="$label" '{ v[NR] = $1 }
            END { printf "%-8s %-40s min %8.1f ms  median %8.1f ms  (%d runs)\n", l, b, v[1] / 1e3, v[int((NR + 1) / 2)] / 1e3, NR }'
        k=$((k + 1))
    done
}
BINS=("$@")
one help --help
one check check problems/shuttle-max-crossrange.ini
one solve solve problems/shuttle-max-crossrange.ini --quiet
