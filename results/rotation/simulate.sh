#!/usr/bin/env bash
# The same guidance laws (problems/hgv-a1-heuristics.ini) flown with and
# without Earth rotation, launched east, west and north at 0 and 45 deg
# latitude: how far rotation alone displaces a glide laterally.
# Usage (from the repository root): bash results/rotation/simulate.sh build/hgvopt
set -u
bin=${1:-build/hgvopt}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$here/problems" "$here/json"
for lat in 0 45; do
    for dir in east west north; do
        case $dir in east) psi=0 ;; north) psi=90 ;; west) psi=180 ;; esac
        for rot in 0 1; do
            w=0
            [[ $rot == 1 ]] && w=7.292115e-5
            name=a1-laws-lat$lat-$dir-rot$rot
            sed -e "s/^name = .*/name = $name/" -e "s/^heading = 0 deg/heading = $psi deg/" \
                -e "s/^latitude = 0 deg/latitude = $lat deg/" \
                -e "s|^mu = 3.986004418e14 m3/s2|&\nrotation_rate = $w rad/s|" \
                "$root/problems/hgv-a1-heuristics.ini" >"$here/problems/$name.ini"
            "$bin" simulate "$here/problems/$name.ini" --json "$here/json/$name.json" >/dev/null || exit 1
        done
    done
done
{
    echo "| law | latitude | launch | downrange km (no rotation) | downrange km (rotation) | change | cross-range km (no rotation) | cross-range km (rotation) | lateral displacement km |"
    echo "|---|---|---|---|---|---|---|---|---|"
    for lat in 0 45; do
        for dir in east west north; do
            a=$here/json/a1-laws-lat$lat-$dir-rot0.json b=$here/json/a1-laws-lat$lat-$dir-rot1.json
            jq -r -n --slurpfile a "$a" --slurpfile b "$b" --arg l "$lat" --arg d "$dir" '
              [$a[0].cases, $b[0].cases] | transpose[] | select(.[0].name == "glide" or .[0].name == "bank-constant" or .[0].name == "bank-sine")
              | "| \(.[0].name) | \($l) | \($d) | \(.[0].final.downrange_m/1e2|round/10) | \(.[1].final.downrange_m/1e2|round/10) | \((.[1].final.downrange_m/.[0].final.downrange_m-1)*1000|round/10) % | \(.[0].final.crossrange_m/1e2|round/10) | \(.[1].final.crossrange_m/1e2|round/10) | \((.[1].final.crossrange_m-.[0].final.crossrange_m)/1e2|round/10) |"'
        done
    done
} | tee "$here/simulate-table.md"
