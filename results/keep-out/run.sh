#!/usr/bin/env bash
# HGV-A1 maximum downrange around keep-out zones: the bundled problem's side
# combinations, and what zone a's radius costs.
# Usage (from the repository root, after building):
#   bash results/keep-out/run.sh build/hgvopt
# Writes results/keep-out/json/keep-out.json, sweeps/radius/ and table.md.
set -u
bin=${1:-build/hgvopt}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export OMP_NUM_THREADS=1
mkdir -p "$here/json"
rm -rf "$here/sweeps"
"$bin" solve "$root/problems/hgv-a1-keep-out.ini" --quiet --json "$here/json/keep-out.json"
"$bin" solve "$root/problems/hgv-a1-max-range.ini" --quiet --json "$here/json/no-zones.json"
"$bin" sweep "$root/problems/hgv-a1-keep-out.ini" --vary 'zone.a.radius=100:500:5 km' \
    --out "$here/sweeps/radius" --quiet --no-plots
{
    free=$(jq -r '.objective_value' "$here/json/no-zones.json")
    echo "| zone a pass (taken) | zone b pass (taken) | status | downrange km | lost km | clearance a, b km | iterations | kept |"
    echo "|---|---|---|---|---|---|---|---|"
    jq -r --argjson free "$free" '.sides[] | "| \(.pass.a) (\(.side.a)) | \(.pass.b) (\(.side.b)) | \(.status) | \(.objective_value / 1e3 * 100 | round / 100) | \(($free - .objective_value) / 1e3 * 100 | round / 100) | \(.clearance_km.a * 100 | round / 100), \(.clearance_km.b * 10 | round / 10) | \(.iterations) | \(.chosen) |"' \
        "$here/json/keep-out.json"
    echo
    echo "| zone a radius km | status | downrange km | lost km | iterations |"
    echo "|---|---|---|---|---|"
    tail -n +2 "$here/sweeps/radius/table.csv" | while IFS=, read -r _ r st obj it _; do
        awk -v r="$r" -v st="$st" -v obj="$obj" -v it="$it" -v free="$free" \
            'BEGIN { printf "| %.0f | %s | %.2f | %.2f | %s |\n", r / 1e3, st, obj / 1e3, (free - obj) / 1e3, it }'
    done
} | tee "$here/table.md"
