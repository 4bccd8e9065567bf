#!/usr/bin/env bash
# End-to-end: every command that draws writes its figures, and the
# footprint's failed points are kept and marked.
#   usage: bash tests/e2e_figures.sh HGVOPT_BIN SOURCE_DIR
# Checks (HGV-A1 at N = 20 without the recheck, a few seconds):
#  - sweep (objective, slope, active), footprint by directions and by
#    slices (footprint), compare (corridor, states, path, groundtrack) and
#    merge (the same figures again from the records) each write valid,
#    non-trivial 1200 x 900 PNGs (signature, IHDR, IEND, > 20 kB);
#  - simulate --plot and plot --format svg of a problem with [final]
#    longitude and latitude bounds draw the target on the ground track (its
#    legend entry is in the SVG);
#  - a slice beyond the reachable downrange (20000 km: the largest is
#    8672 km on this mesh) fails, and is kept: its row in table.csv has its
#    status and boundary 'failed', summary.json counts and lists it, the
#    polygon is made of the rest (simple), and the figure is drawn;
#  - --slices with --directions, and a --slices without a unit, are bad
#    usage (exit 2).
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1
P=$SRC/problems/hgv-a1-max-range.ini
FAST=(--intervals 20 --no-recheck --quiet)

# pngs DIR NAME...: each DIR/NAME.png a whole 1200 x 900 PNG with content
pngs() {
    python3 - "$@" <<'EOF' || fail "figures in $1: $*"
import os, struct, sys
d = sys.argv[1]
for name in sys.argv[2:]:
    b = open(os.path.join(d, name + ".png"), "rb").read()
    assert b[:8] == b"\x89PNG\r\n\x1a\n" and b[12:16] == b"IHDR", name
    assert struct.unpack(">II", b[16:24]) == (1200, 900), name
    assert b[-8:-4] == b"IEND" and len(b) > 20000, (name, len(b))
EOF
}

"$BIN" sweep "$P" --vary 'limits.heat_flux=2.1:1.8:3 MW/m2' --chain 0 "${FAST[@]}" --out "$WORK/sweep" ||
    fail "sweep exited $?"
pngs "$WORK/sweep" objective slope active

"$BIN" footprint "$P" --directions 5 "${FAST[@]}" --out "$WORK/fp" || fail "footprint exited $?"
pngs "$WORK/fp" footprint

"$BIN" footprint "$P" --slices '1000,4000,20000 km' "${FAST[@]}" --out "$WORK/sl" || fail "footprint --slices exited $?"
pngs "$WORK/sl" footprint
python3 - "$WORK/sl" <<'EOF' || fail "the failed slice"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/table.csv")))
assert len(rows) == 5, len(rows)  # direction 0, three slices (symmetric: maxima only), direction 180
far = [r for r in rows if r["slice_downrange_km"] == "20000"]
assert len(far) == 1 and far[0]["status"] != "ok" and far[0]["boundary"] == "failed", far
assert all(r["boundary"] == "vertex" for r in rows if r is not far[0]), rows
s = json.load(open(d + "/summary.json"))
assert s["failed"] == 1 and s["failed_points"] == [int(far[0]["index"])], s["failed_points"]
assert s["simple"] is True and s["left_out"] == 0
poly = [(float(r["downrange_km"]), float(r["crossrange_km"])) for r in csv.DictReader(open(d + "/footprint.csv"))]
# 4 solved points and their mirror images, direction 0's on the axis once, closed
assert poly[0] == poly[-1] and len(poly) == 2 * 3 + 1 + 1, poly
assert max(x for x, _ in poly) < 10000
EOF

"$BIN" compare "$P" "${FAST[@]}" --out "$WORK/cmp" || fail "compare exited $?"
pngs "$WORK/cmp" corridor states path groundtrack

rm "$WORK"/sweep/*.png "$WORK"/sl/*.png
"$BIN" merge --out "$WORK/sweep" "$WORK/sweep" --quiet || fail "merge (sweep) exited $?"
"$BIN" merge --out "$WORK/sl" "$WORK/sl" --quiet || fail "merge (footprint) exited $?"
pngs "$WORK/sweep" objective slope active
pngs "$WORK/sl" footprint

# the target: [final] longitude and latitude bounds of a copy of the heuristics problem
sed 's/^\[limits\]/[final]\nlongitude_min = 25 deg\nlongitude_max = 35 deg\nlatitude_min = -0.3 deg\nlatitude_max = 0.3 deg\n\n[limits]/' \
    "$SRC/problems/hgv-a1-heuristics.ini" >"$WORK/target.ini"
"$BIN" simulate "$WORK/target.ini" --json "$WORK/sim.json" --csv "$WORK/csv" --plot "$WORK/sim" --quiet ||
    fail "simulate --plot exited $?"
pngs "$WORK/sim" corridor states path groundtrack
"$BIN" plot "$WORK/sim.json" --out "$WORK/svg" --format svg --quiet || fail "plot --format svg exited $?"
python3 - "$WORK/svg/groundtrack.svg" <<'EOF' || fail "no target on the ground track"
import html, sys
assert "target (final position)" in html.unescape(open(sys.argv[1]).read())  # the legend entry
EOF

# bad usage
set +e
"$BIN" footprint "$P" --slices '1000 km' --directions 5 --out "$WORK/x" >/dev/null 2>"$WORK/err"
rc1=$?
"$BIN" footprint "$P" --slices '1000,2000' --out "$WORK/x" >/dev/null 2>"$WORK/err2"
rc2=$?
set -e
[ "$rc1" -eq 2 ] || fail "--slices with --directions exited $rc1"
[ "$rc2" -eq 2 ] || fail "--slices without a unit exited $rc2"
grep -q -- "--slices" "$WORK/err2" || fail "the message does not name --slices: $(cat "$WORK/err2")"
echo "e2e_figures: ok"
