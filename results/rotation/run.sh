#!/usr/bin/env bash
# HGV-A1 maximum downrange and maximum cross-range with and without Earth
# rotation, launched east, west and north at 0 and 45 deg latitude.
# Usage (from the repository root, after building):
#   bash results/rotation/run.sh build/hgvopt
# Writes results/rotation/problems/*.ini (the bundled HGV-A1 files with the
# start and [planet] rotation_rate edited), json/*.json (one solve each) and
# prints the table of README.md (also written to table.md).
set -u
bin=${1:-build/hgvopt}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$here/problems" "$here/json"
omega=7.292115e-5
for obj in range crossrange; do
    base=$root/problems/hgv-a1-max-$obj.ini
    for lat in 0 45; do
        for dir in east west north; do
            case $dir in east) psi=0 ;; north) psi=90 ;; west) psi=180 ;; esac
            for rot in 0 1; do
                name=a1-$obj-lat$lat-$dir-rot$rot
                f=$here/problems/$name.ini
                w=0
                [[ $rot == 1 ]] && w=$omega
                sed -e "s/^name = .*/name = $name/" -e "s/^heading = 0 deg/heading = $psi deg/" \
                    -e "s/^latitude = 0 deg/latitude = $lat deg/" \
                    -e "s|^mu = 3.986004418e14 m3/s2|&\nrotation_rate = $w rad/s|" "$base" >"$f"
                "$bin" solve "$f" --quiet --json "$here/json/$name.json"
                echo "$name exit $?" >&2
            done
        done
    done
done
{
    echo "| objective | latitude | launch | rotation | status | downrange km | cross-range km | t_f s | peak q MW/m2 | heat load MJ/m2 | recheck |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    for j in "$here"/json/*.json; do
        n=$(basename "$j" .json)
        IFS=- read -r _ obj lat dir rot <<<"$n"
        jq -r --arg o "$obj" --arg l "${lat#lat}" --arg d "$dir" --arg r "${rot#rot}" \
            '"| \($o) | \($l) | \($d) | \(if $r == "1" then "yes" else "no" end) | \(.status) | \(if .final then (.final.downrange_m/1e3*10|round/10) else "-" end) | \(if .final then (.final.crossrange_m/1e3*10|round/10) else "-" end) | \(if .final then (.final.time_s*10|round/10) else "-" end) | \(if .peak then (.peak.heat_flux_W_m2/1e4|round/100) else "-" end) | \(if .heat_load_J_m2 then (.heat_load_J_m2/1e5|round/10) else "-" end) | \(if .recheck then (if .recheck.passed then "passed" else "FAILED" end) else "-" end) |"' "$j"
    done
} | tee "$here/table.md"
