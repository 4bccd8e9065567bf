#!/bin/bash
# Two hgvopt builds on one problem, run in turn (A B A B ...) pinned to one
# CPU: the least and the median of timing.eval_time_s (hgvopt's callbacks)
# and timing.solve_time_s of each, and the ratio A / B of the medians.
#   bash tests/bench/evalpair.sh [-n RUNS] [-c CPU] HGVOPT_A HGVOPT_B PROBLEM.ini [SOLVE ARGS ...]
set -u
runs=8 cpu=0
while getopts n:c: o; do case $o in n) runs=$OPTARG ;; c) cpu=$OPTARG ;; *) exit 2 ;; esac; done
shift $((OPTIND - 1))
[ $# -ge 3 ] || { echo "usage: evalpair.sh [-n RUNS] [-c CPU] HGVOPT_A HGVOPT_B PROBLEM.ini [SOLVE ARGS ...]" >&2; exit 2; }
a=$1 b=$2 prob=$3; shift 3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
for _ in $(seq "$runs"); do
    for k in A B; do
        bin=$a; [ $k = B ] && bin=$b
        rm -f "$tmp/s.json"
        taskset -c "$cpu" "$bin" solve "$prob" "$@" --quiet --json "$tmp/s.json" >/dev/null 2>&1
        jq -r --arg k $k '"\($k) \(.timing.eval_time_s) \(.timing.solve_time_s) \(.iterations_total) \(.objective_value)"' "$tmp/s.json" ||
            { echo "evalpair.sh: $bin failed on $prob" >&2; exit 1; }
    done
done | python3 -c '
import sys, statistics as st
d = {}
for line in sys.stdin:
    k, e, s, it, obj = line.split()
    d.setdefault(k, []).append((float(e), float(s), it, obj))
for k in ("A", "B"):
    e = [r[0] for r in d[k]]; s = [r[1] for r in d[k]]
    print("%s: eval_time_s least %.4f median %.4f; solve_time_s least %.4f median %.4f; iterations %s, objective %s"
          % (k, min(e), st.median(e), min(s), st.median(s), d[k][0][2], d[k][0][3]))
print("A / B, medians: eval %.2f, solve %.2f" % (st.median(r[0] for r in d["A"]) / st.median(r[0] for r in d["B"]),
                                                st.median(r[1] for r in d["A"]) / st.median(r[1] for r in d["B"])))
'
