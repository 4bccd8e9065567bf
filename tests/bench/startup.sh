#!/usr/bin/env bash
# Start-up cost of the hgvopt command: for each HGVOPT given (default
# build/hgvopt), the shared libraries it loads (ldd), the dynamic loader's
# relocations (LD_DEBUG=statistics), and the whole-process wall and CPU
# time of `--help`, `check` and a Shuttle `solve`: minimum and median of
# RUNS runs each (build/bench_startup, a fork/exec/wait4 timer), pinned to
# CPU 0 with taskset when there is one. /bin/true first: an empty process.
#   usage: bash tests/bench/startup.sh [-n RUNS] [HGVOPT ...]   (from the repository root, after a build)
set -euo pipefail
runs=20
if [ "${1:-}" = -n ]; then runs=$2; shift 2; fi
[ $# -gt 0 ] || set -- build/hgvopt
timer=${BENCH_STARTUP:-build/bench_startup}
[ -x "$timer" ] || { echo "startup.sh: no $timer (cmake --build build)" >&2; exit 2; }
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)
export OMP_NUM_THREADS=1

for bin in "$@"; do
    libs=$(ldd "$bin" | grep -c '=>')
    relocs=$(LD_DEBUG=statistics "$bin" --help 2>&1 >/dev/null | awk '/number of relocations:/ { print $NF; exit }')
    echo "$bin: $libs shared libraries, $relocs relocations at start-up"
done
"${pin[@]}" "$timer" "$runs" /bin/true
for args in "--help" "check problems/shuttle-max-crossrange.ini" "solve problems/shuttle-max-crossrange.ini --quiet"; do
    for bin in "$@"; do
        echo "== $bin $args"
        # shellcheck disable=SC2086
        "${pin[@]}" "$timer" "$runs" "$bin" $args | tail -n +2
    done
done
