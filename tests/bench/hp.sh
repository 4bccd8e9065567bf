#!/bin/bash
# hp against h mesh refinement (mesh.h): each Radau METHOD refines PROBLEM
# from 25 intervals to each mesh tolerance, once with intervals only split
# (--mesh-max-degree 0) and once with degrees raised up to MAX_DEGREE
# before a split. Per run: the final mesh (intervals, collocation points,
# NLP variables), passes, Ipopt iterations over every solve, the least
# solve_time_s of RUNS runs, and the digits of the objective against J*,
# Hermite-Simpson on REF_N intervals (|J - J*| / |J*| = 10^-digits).
#   bash tests/bench/hp.sh [-n RUNS] [-r REF_N] [-d MAX_DEGREE] HGVOPT PROBLEM.ini [METHOD ...]
set -u
runs=3 ref_n=1600 dmax=10 tols="1e-5 1e-6 1e-7"
while getopts n:r:d: o; do case $o in n) runs=$OPTARG ;; r) ref_n=$OPTARG ;; d) dmax=$OPTARG ;; *) exit 2 ;; esac; done
shift $((OPTIND - 1))
[ $# -ge 2 ] || { echo "usage: hp.sh [-n RUNS] [-r REF_N] [-d MAX_DEGREE] HGVOPT PROBLEM.ini [METHOD ...]" >&2; exit 2; }
hgv=$1 prob=$2; shift 2
methods=${*:-radau-3 radau-4}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1

"$hgv" solve "$prob" --intervals "$ref_n" --quiet --json "$tmp/ref.json" >/dev/null 2>&1 ||
    { echo "hp.sh: the reference solve (hermite-simpson, $ref_n intervals) failed" >&2; exit 1; }
ref=$(jq -r .objective_value "$tmp/ref.json")
echo "# $(basename "$prob"): J* = $ref (hermite-simpson, $ref_n intervals); $(date -u '+%F %T UTC'), load $(cut -d' ' -f1 /proc/loadavg)"
echo
echo "| method | tolerance | refinement | status | intervals | points | NLP variables | passes | iterations | solve_time_s (min of $runs) | digits |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for m in $methods; do
    for tol in $tols; do
        for d in 0 "$dmax"; do
            best=nan
            for _ in $(seq "$runs"); do
                rm -f "$tmp/s.json"
                timeout 900 "$hgv" solve "$prob" --method "$m" --intervals 25 --mesh-tolerance "$tol" \
                    --mesh-max-degree "$d" --quiet --json "$tmp/s.json" >/dev/null 2>&1
                t=$(jq -r '.timing.solve_time_s // "nan"' "$tmp/s.json" 2>/dev/null)
                best=$(echo "$best $t" | awk '{if ($1 == "nan" || $2 + 0 < $1 + 0) print $2; else print $1}')
            done
            jq -r --arg m "$m" --arg tol "$tol" --arg r "$([ "$d" = 0 ] && echo h || echo "hp <= $d")" \
                --arg best "$best" --argjson ref "$ref" '
                def digits: if .objective_value == null then "-" else
                    ((.objective_value - $ref) / $ref | fabs) as $e |
                    (if $e > 0 then (-($e | log10) * 100 | round) / 100 else 16 end | tostring) end;
                "| \($m) | \($tol) | \($r) | \(.status) | \(.intervals) | \(.mesh[-1].points) | \(.nlp.variables) | \(.mesh | length) | \(.iterations_total) | \($best) | \(digits) |"' \
                "$tmp/s.json"
        done
    done
done
