#!/usr/bin/env bash
# What rate limits cost, and the guidance laws' own rates.
# Usage (from the repository root, after building):
#   bash results/rate-limits/run.sh build/hgvopt
# Writes results/rate-limits/problems/*.ini (the bundled rate-limited
# Shuttle with the limit edited), json/*.json, sweeps/ (two sweeps) and
# the tables of README.md (table.md).
set -u
bin=${1:-build/hgvopt}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
base=$root/problems/shuttle-max-crossrange-rate.ini
mkdir -p "$here/problems" "$here/json"
export OMP_NUM_THREADS=1
# 1. Wings-level entry, bank rate limited to R deg/s, refined meshes; and the free start.
for r in free 2.5 5 10 20; do
    f=$here/problems/shuttle-rate-$r.ini
    if [[ $r == free ]]; then
        sed -e "s/^name = .*/name = shuttle-rate-free/" -e "/^bank = 0 deg$/d" "$base" >"$f"
    else
        sed -e "s/^name = .*/name = shuttle-rate-$r/" -e "s|^bank_rate_max = 5 deg/s|bank_rate_max = $r deg/s|" "$base" >"$f"
    fi
    "$bin" solve "$f" --mesh-tolerance 1e-5 --quiet --json "$here/json/shuttle-rate-$r.json"
    echo "shuttle-rate-$r exit $?" >&2
done
"$bin" solve "$root/problems/shuttle-max-crossrange.ini" --mesh-tolerance 1e-5 --quiet \
    --json "$here/json/shuttle-unlimited.json"
# 2. Free start: where the limits begin to cost (default N = 100).
rm -rf "$here/sweeps"
"$bin" sweep "$here/problems/shuttle-rate-free.ini" --vary 'vehicle.bank_rate_max=0.01:0.1:10 deg/s' \
    --out "$here/sweeps/bank" --quiet --no-plots
"$bin" sweep "$here/problems/shuttle-rate-free.ini" --vary 'vehicle.lift_rate_max=0.005:0.05:10 deg/s' \
    --out "$here/sweeps/alpha" --quiet --no-plots
# 3. The guidance laws' peak rates (simulate), unlimited.
"$bin" simulate "$root/problems/paper-reference.ini" --json "$here/json/paper-reference.json" >/dev/null
"$bin" simulate "$root/problems/hgv-a1-heuristics.ini" --json "$here/json/hgv-a1-heuristics.json" >/dev/null
{
    lat() { jq -r '.final.latitude_deg' "$here/json/$1.json"; }
    free=$(lat shuttle-rate-free)
    echo "| bank rate limit | start | status | final latitude deg | loss deg | cross-range km | N | iterations | re-flown peak bank rate deg/s |"
    echo "|---|---|---|---|---|---|---|---|---|"
    for r in free 2.5 5 10 20; do
        j=$here/json/shuttle-rate-$r.json
        start="wings level"; lim="$r deg/s"
        [[ $r == free ]] && start=free && lim="5 deg/s"
        jq -r --arg lim "$lim" --arg start "$start" --argjson free "$free" \
            '"| \($lim) | \($start) | \(.status) | \(.final.latitude_deg * 1e5 | round / 1e5) | \(($free - .final.latitude_deg) * 1e5 | round / 1e5) | \(.final.crossrange_m / 1e3 * 1000 | round / 1000) | \(.intervals) | \(.iterations_total) | \(.recheck.peak_rate.bank_deg_s * 1000 | round / 1000) |"' "$j"
    done
    jq -r --argjson free "$free" \
        '"| none (shuttle-max-crossrange.ini) | free | \(.status) | \(.final.latitude_deg * 1e5 | round / 1e5) | \(($free - .final.latitude_deg) * 1e5 | round / 1e5) | \(.final.crossrange_m / 1e3 * 1000 | round / 1000) | \(.intervals) | \(.iterations_total) | \(.recheck.peak_rate.bank_deg_s * 1000 | round / 1000) |"' \
        "$here/json/shuttle-unlimited.json"
    echo
    for s in bank alpha; do
        echo "| $s rate limit deg/s | status | cross-range km | iterations |"
        echo "|---|---|---|---|"
        tail -n +2 "$here/sweeps/$s/table.csv" | while IFS=, read -r _ v st obj it _; do
            awk -v v="$v" -v st="$st" -v obj="$obj" -v it="$it" \
                'BEGIN { printf "| %.3f | %s | %.3f | %s |\n", v * 57.29577951308232, st, obj / 1000, it }'
        done
        echo
    done
    echo "| file | case | law | model | t_f s | peak bank rate deg/s | peak lift-control rate |"
    echo "|---|---|---|---|---|---|---|"
    for f in paper-reference hgv-a1-heuristics; do
        jq -r --arg f "$f" '.cases[] | "| \($f) | \(.name) | \(.law) | \(.model) | \(.final.time_s * 10 | round / 10) | \(.peak_rate.bank_deg_s * 1000 | round / 1000) | \(.peak_rate | to_entries | map(select(.key != "bank_deg_s")) | .[0] | "\(.value * 10000 | round / 10000) \(.key)") |"' "$here/json/$f.json"
    done
} | tee "$here/table.md"
