#!/bin/bash
# NLP size and solve time for 4, 6 and 8 correct digits of an optimum, by
# transcription: each method solves the problem (default settings but
# --method and --intervals) on a ladder of meshes; k digits means
# |J - J*| / |J*| <= 10^-k with the recheck passed, J* the objective of
# Hermite-Simpson on REF_N intervals. For each method and k: the smallest
# mesh reaching k digits from there on up the ladder and its NLP size, and
# of those meshes the fastest (one timed run each; the coarse start makes a
# larger mesh faster at times), with the least solve_time_s and
# whole-process wall time of RUNS more runs.
#   bash tests/bench/digits.sh [-n RUNS] [-r REF_N] HGVOPT PROBLEM.ini [METHOD ...]
set -u
runs=3 ref_n=1600
while getopts n:r: o; do case $o in n) runs=$OPTARG ;; r) ref_n=$OPTARG ;; *) exit 2 ;; esac; done
shift $((OPTIND - 1))
[ $# -ge 2 ] || { echo "usage: digits.sh [-n RUNS] [-r REF_N] HGVOPT PROBLEM.ini [METHOD ...]" >&2; exit 2; }
hgv=$1 prob=$2; shift 2
methods=${*:-hermite-simpson radau-3 radau-4 radau-6 radau-8}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1

solve() { # method N -> "rc J nvars ncons iterations solve_s wall_s"
    local t0 t1 rc
    t0=$(date +%s.%N)
    rm -f "$tmp/s.json"
    timeout 900 "$hgv" solve "$prob" --method "$1" --intervals "$2" --quiet --json "$tmp/s.json" >/dev/null 2>&1
    rc=$?
    t1=$(date +%s.%N)
    jq -r --arg rc $rc --arg w "$(echo "$t1 - $t0" | bc -l)" \
        '[$rc, .objective_value // "nan", .nlp.variables // 0, .nlp.constraints // 0, .iterations_total // 0,
          .timing.solve_time_s // "nan", $w] | map(tostring) | join(" ")' "$tmp/s.json" 2>/dev/null ||
        echo "$rc nan 0 0 0 nan nan"
}
ladder() { # points per interval -> intervals giving ~40 .. 3200 collocation points
    local np=$1
    for p in 40 50 60 80 100 120 160 200 240 320 400 480 640 800 960 1280 1600 2000 2400 3200; do
        echo $(((p + np - 1) / np))
    done | uniq
}
points() { case $1 in trapezoidal) echo 1 ;; hermite-simpson*) echo 2 ;; radau) echo 4 ;; radau-*) echo "${1#radau-}" ;; esac; }

read -r rc ref _ < <(solve hermite-simpson "$ref_n")
[ "$rc" = 0 ] || { echo "digits.sh: the reference solve (hermite-simpson, $ref_n intervals) failed (exit $rc)" >&2; exit 1; }
echo "# $(basename "$prob"): J* = $ref (hermite-simpson, $ref_n intervals); $(date -u '+%F %T UTC'), load $(cut -d' ' -f1 /proc/loadavg)"
echo
echo "| method | digits | smallest mesh: intervals | NLP variables | fastest mesh: intervals | NLP variables | iterations | solve_time_s (min of $runs) | whole process [s] (min of $runs) |"
echo "|---|---|---|---|---|---|---|---|---|"
for m in $methods; do
    np=$(points "$m")
    : >"$tmp/l"
    for N in $(ladder "$np"); do # digits reached at each mesh
        read -r rc J nv nc it st wt < <(solve "$m" "$N")
        d=$(echo "$J $ref" | awk '$1 == "nan" {print 0; exit} {e = ($1 - $2) / $2; if (e < 0) e = -e; printf "%.2f", (e > 0 ? -log(e) / log(10) : 16)}')
        [ "$rc" = 0 ] || d=0
        echo "$N $d $nv $nc $it $st" >>"$tmp/l"
    done
    for k in 4 6 8; do # the meshes from which every larger one keeps k digits
        tac "$tmp/l" | awk -v k=$k '$2 + 0 >= k {print; next} {exit}' >"$tmp/ok"
        if [ ! -s "$tmp/ok" ]; then
            echo "| $m | $k | not reached by $(tail -1 "$tmp/l" | cut -d' ' -f1) intervals | | | | | | |"
            continue
        fi
        read -r N0 _ nv0 _ <<<"$(tail -1 "$tmp/ok")"
        read -r N d nv nc it _ <<<"$(sort -g -k6 "$tmp/ok" | head -1)"
        bs=999 bw=999
        for ((i = 0; i < runs; i++)); do
            read -r rc J _ _ _ st wt < <(solve "$m" "$N")
            bs=$(echo "$st $bs" | awk '{print ($1 < $2 ? $1 : $2)}')
            bw=$(echo "$wt $bw" | awk '{print ($1 < $2 ? $1 : $2)}')
        done
        echo "| $m | $k ($d) | $N0 | $nv0 | $N | $nv | $it | $(printf %.3f "$bs") | $(printf %.3f "$bw") |"
    done
done
