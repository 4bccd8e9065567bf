#!/usr/bin/env bash
# HGV-A1 maximum downrange around keep-out zones: the bundled problem's side
# combinations, what zone a's radius costs; and problems/cavh-waypoints.ini
# with and without its zone.
# Usage (from the repository root, after building):
#   bash results/keep-out/run.sh build/hgvopt
# Writes results/keep-out/json/*.json, sweeps/radius/ and table.md.
set -u
bin=${1:-build/hgvopt}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export OMP_NUM_THREADS=1
mkdir -p "$here/json"
rm -rf "$here/sweeps"
"$bin" solve "$root/problems/hgv-a1-keep-out.ini" --quiet --json "$here/json/keep-out.json"
"$bin" solve "$root/problems/hgv-a1-max-range.ini" --quiet --json "$here/json/no-zones.json"
sed -e '/^\[zone delta\]/,$d' -e "s|\.\./data/|$root/data/|" "$root/problems/cavh-waypoints.ini" >"$here/json/cavh-no-zone.ini"
"$bin" solve "$root/problems/cavh-waypoints.ini" --quiet --json "$here/json/cavh-waypoints.json"
"$bin" solve "$here/json/cavh-no-zone.ini" --quiet --json "$here/json/cavh-no-zone.json"
"$bin" sweep "$root/problems/hgv-a1-keep-out.ini" --vary 'zone.a.radius=100:500:5 km' \
    --out "$here/sweeps/radius" --quiet --no-plots
{
    free=$(jq -r '.objective_value' "$here/json/no-zones.json")
    echo "| zone a pass (taken) | zone b pass (taken) | status | downrange km | lost km | clearance a, b km | iterations | kept |"
    echo "|---|---|---|---|---|---|---|---|"
    jq -r --argjson free "$free" '.sides[] | "| \(.pass.a) (\(.side.a)) | \(.pass.b) (\(.side.b)) | \(.status) | \(.objective_value / 1e3 * 100 | round / 100) | \(($free - .objective_value) / 1e3 * 100 | round / 100) | \(.clearance_km.a * 100 | round / 100), \(.clearance_km.b * 10 | round / 10) | \(.iterations) | \(.chosen) |"' \
        "$here/json/keep-out.json"
    echo
    echo "| cavh-waypoints | status | final speed m/s | iterations | zone delta side | clearance (re-flown) km | time s |"
    echo "|---|---|---|---|---|---|---|"
    for f in cavh-no-zone cavh-waypoints; do
        jq -r --arg f "$f" '"| \($f) | \(.status) | \(.objective_value * 100 | round / 100) | \(.iterations_total // .iterations) | \(.zones[0].side // "-") | \(if .zones[0] then (.zones[0].recheck_clearance_km * 1000 | round / 1000) else "-" end) | \(.timing.solve_time_s * 10 | round / 10) |"' "$here/json/$f.json"
    done
    echo
    echo "| zone a radius km | status | downrange km | lost km | iterations |"
    echo "|---|---|---|---|---|"
    tail -n +2 "$here/sweeps/radius/table.csv" | while IFS=, read -r _ r st obj it _; do
        awk -v r="$r" -v st="$st" -v obj="$obj" -v it="$it" -v free="$free" \
            'BEGIN { printf "| %.0f | %s | %.2f | %.2f | %s |\n", r / 1e3, st, obj / 1e3, (free - obj) / 1e3, it }'
    done
} | tee "$here/table.md"
