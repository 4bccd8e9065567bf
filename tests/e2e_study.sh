#!/usr/bin/env bash
# End-to-end: `hgvopt footprint` and `hgvopt compare` on HGV-A1, N = 20.
#   usage: bash tests/e2e_study.sh HGVOPT_BIN SOURCE_DIR
# Checks:
#  footprint: the polygon is closed, mirrored for this symmetric problem
#    (every vertex's mirror image is a vertex), and its 0 and 90 deg
#    vertices are the maximum downrange and the maximum cross-range of their
#    own problem files on the same mesh (1e-6 relative: Ipopt optima at tol
#    1e-8 of the same NLP, written once as cos(a) downrange + sin(a)
#    crossrange and once as the plain objective);
#  compare (the file's N = 100, where the RK4 recheck passes): one row per
#    law plus the optimum; the optimum has status ok, meets every limit, is
#    the bundled solve's answer (results/answers, 1e-6 relative: the
#    objective's tolerance in tests/answers.py; the table prints 10 digits)
#    and flies at least as far as every heuristic that meets them all; the
#    excess columns agree with peak / limit - 1.
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1
P=$SRC/problems/hgv-a1-max-range.ini

"$BIN" footprint "$P" --directions 5 --intervals 20 --no-recheck --no-plots --out "$WORK/fp" --quiet || fail "footprint"
# the plain optima on the same mesh: max-downrange and max-crossrange (one-point sweeps)
for obj in range crossrange; do
    "$BIN" sweep "$SRC/problems/hgv-a1-max-$obj.ini" --vary 'limits.heat_flux=5:5:1 MW/m2' --intervals 20 \
        --no-recheck --no-plots --out "$WORK/$obj" --quiet || fail "max-$obj"
done
python3 - "$WORK/fp" "$WORK/range/summary.json" "$WORK/crossrange/summary.json" <<'EOF' || fail "footprint check"
import csv, json, sys
d = sys.argv[1]
poly = [(float(r["downrange_km"]), float(r["crossrange_km"])) for r in csv.DictReader(open(d + "/footprint.csv"))]
summ = json.load(open(d + "/summary.json"))
assert summ["mirrored"] is True and summ["converged"] == 5, summ
assert poly[0] == poly[-1], "not closed"
verts = set(poly[:-1])
for x, y in verts:
    assert (x, -y) in verts, ("no mirror image of", x, y)
rows = list(csv.DictReader(open(d + "/table.csv")))
assert len(rows) == 5 and float(rows[0]["direction_deg"]) == 0.0 and float(rows[-1]["direction_deg"]) == 180.0
for k, col, path in ((0, "downrange_km", sys.argv[2]), (2, "crossrange_km", sys.argv[3])):  # 0 and 90 deg
    best = json.load(open(path))["points"][0]["objective_value"] / 1e3
    assert abs(float(rows[k][col]) - best) <= 1e-6 * best, (k, rows[k][col], best)
# cross-range grows from direction 0 to 90 deg, downrange falls from 0 to 180 deg
cr = [float(r["crossrange_km"]) for r in rows]
dr = [float(r["downrange_km"]) for r in rows]
assert cr[0] < cr[1] < cr[2] and dr == sorted(dr, reverse=True), (cr, dr)
EOF

"$BIN" compare "$P" --no-plots --out "$WORK/cmp" --quiet || fail "compare"
python3 - "$WORK/cmp" "$SRC/results/answers/hgv-a1-max-range.solve.json" <<'EOF' || fail "compare check"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/table.csv")))
laws = [r for r in rows if r["kind"] == "heuristic"]
opt = [r for r in rows if r["kind"] == "optimal"]
assert len(laws) == 7 and len(opt) == 1, len(rows)
opt = opt[0]
assert opt["status"] == "ok", opt["status"]
assert opt["violates"] == "none", opt["violates"]
best = json.load(open(sys.argv[2]))["values"]["objective_value"] / 1e3
assert abs(float(opt["downrange_km"]) - best) <= 1e-6 * best, (opt["downrange_km"], best)
limits = json.load(open(sys.argv[1] + "/summary.json"))["cases"][0]["limits"]
for r in laws:
    if r["violates"] == "none":
        assert float(r["downrange_km"]) <= float(opt["downrange_km"]), r["case"]
    for col, key, scale in (("heat_flux", "heat_flux_W_m2", 1e6), ("dynamic_pressure", "dynamic_pressure_Pa", 1e3),
                            ("load_factor", "load_factor_g", 1.0)):
        peak = float(r["peak_" + col + {"heat_flux": "_MW_m2", "dynamic_pressure": "_kPa", "load_factor": "_g"}[col]]) * scale
        want = max(0.0, 100.0 * (peak / limits[key] - 1.0))
        assert abs(float(r[col + "_excess_percent"]) - want) <= 1e-6 * max(1.0, want), (r["case"], col)
        assert (want > 1e-4) == (col in r["violates"]), (r["case"], col, r["violates"])
EOF
echo "e2e_study: OK"
