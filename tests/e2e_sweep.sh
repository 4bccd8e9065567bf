#!/usr/bin/env bash
# End-to-end: `hgvopt sweep` / `merge` on HGV-A1 maximum range, heat-flux
# limit 1.6 .. 2.6 MW/m^2 (it binds below the unconstrained peak, 1.97
# MW/m^2 at N = 30), N = 30.
#   usage: bash tests/e2e_sweep.sh HGVOPT_BIN SOURCE_DIR
# Checks:
#  1. sharded 3 ways + merged = the unsharded sweep, byte for byte in
#     table.csv without its two timing columns; -j 2 gives the same table;
#  2. an interrupted sweep (HGVOPT_STOP_AFTER=2) resumes without redoing the
#     finished points (solve count on stderr, record mtimes) and gives the
#     same table; a sweep killed with SIGKILL leaves only whole files under
#     their names and the rerun keeps exactly its finished points;
#  3. where the heat-flux limit is active, the slope of the optimum from the
#     multipliers agrees with a re-solve at limit +- 0.5 % within 1 %
#     (central difference error ~h^2 O'''/6 ~ 1e-4 relative here, solver
#     noise 1e-8 x 8600 km / 2e4 W/m2 ~ 1e-5 relative of the 0.3 m/(W/m2)
#     slope; 1 % leaves room for the touch point of the active limit moving
#     between collocation points, which makes O piecewise smooth);
#  4. swept down into the infeasible end with --imply-infeasible, the
#     points past the first infeasible one are recorded infeasible without
#     a solve, and --solve-every-point solves them (Ipopt: infeasible too);
#  5. bad input exits 2 and writes nothing.
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1
P=$SRC/problems/hgv-a1-max-range.ini
VARY='limits.heat_flux=1.6:2.6:6 MW/m2'
COMMON=(--intervals 30 --no-recheck --chain 2 --no-plots)

# table.csv without the last two (timing) columns
untimed() { awk -F, -v OFS=, '{NF -= 2; print}' "$1"; }

# ---- 1. shards + merge, -j ---------------------------------------------------------
"$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" --out "$WORK/all" --quiet || fail "unsharded sweep"
for k in 1 2 3; do
    "$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" --shard $k/3 --out "$WORK/s$k" --quiet || fail "shard $k"
    n=$(ls "$WORK/s$k/points" | grep -c '\.json$')
    [ "$n" = 2 ] || fail "shard $k/3 holds $n points, not 2"
done
"$BIN" merge --out "$WORK/merged" "$WORK/s1" "$WORK/s2" "$WORK/s3" --quiet --no-plots || fail "merge"
cmp <(untimed "$WORK/all/table.csv") <(untimed "$WORK/merged/table.csv") || fail "merged shards differ from the unsharded sweep"
"$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" -j 2 --out "$WORK/j2" --quiet || fail "-j 2"
cmp <(untimed "$WORK/all/table.csv") <(untimed "$WORK/j2/table.csv") || fail "-j 2 differs from one process"
# merging two shards only: exit 1, the missing rows say so
rc=0
"$BIN" merge --out "$WORK/part" "$WORK/s1" "$WORK/s3" --quiet --no-plots 2>"$WORK/part.err" || rc=$?
[ "$rc" = 1 ] || fail "incomplete merge exited $rc, not 1"
grep -q "2 of 6 points have no record" "$WORK/part.err" || fail "incomplete merge does not say what is missing"
[ "$(grep -c ',missing,' "$WORK/part/table.csv")" = 2 ] || fail "missing rows not marked"

# ---- 2. interrupted and resumed -----------------------------------------------------
rc=0
HGVOPT_STOP_AFTER=2 "$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" --out "$WORK/r" 2>"$WORK/r1.err" >/dev/null || rc=$?
[ "$rc" = 1 ] || fail "stopped sweep exited $rc, not 1"
[ "$(ls "$WORK/r/points" | grep -c '\.json$')" = 2 ] || fail "the stopped sweep did not leave 2 records"
ls "$WORK/r/points" | grep -q '\.tmp$' && fail "a temporary file was left behind"
m0=$(stat -c %Y.%y "$WORK/r/points/0000.json")
m1=$(stat -c %Y.%y "$WORK/r/points/0001.json")
sleep 1
"$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" --out "$WORK/r" 2>"$WORK/r2.err" >/dev/null || fail "resumed sweep"
# the 4 others solved or implied (a limit that does not cut the optimum its chain starts from)
line=$(grep "points: solved" "$WORK/r2.err")
[[ $line =~ solved\ ([0-9]+),\ kept\ 2\ \(already\ done\)(,\ implied\ ([0-9]+))? ]] &&
    [ $((BASH_REMATCH[1] + ${BASH_REMATCH[3]:-0})) = 4 ] || fail "resume did not keep the 2 finished points: $line"
[ "$(stat -c %Y.%y "$WORK/r/points/0000.json")" = "$m0" ] || fail "point 0 was rewritten"
[ "$(stat -c %Y.%y "$WORK/r/points/0001.json")" = "$m1" ] || fail "point 1 was rewritten"
ls "$WORK/r/points" | grep -q '\.warm$' && fail "warm-start files left after the study finished"
cmp <(untimed "$WORK/all/table.csv") <(untimed "$WORK/r/table.csv") || fail "the resumed sweep differs"
"$BIN" sweep "$P" --vary "$VARY" "${COMMON[@]}" --out "$WORK/r" 2>"$WORK/r3.err" >/dev/null || fail "rerun"
grep -q "solved 0, kept 6" "$WORK/r3.err" || fail "a finished sweep was redone"

# killed for real (SIGKILL as soon as the first record exists): every file
# under its final name is whole, and the rerun keeps exactly those points
"$BIN" sweep "$P" --vary "$VARY" --intervals 30 --chain 2 --no-plots --out "$WORK/k" --quiet &
pid=$!
for _ in $(seq 600); do
    ls "$WORK/k/points" 2>/dev/null | grep -q '\.json$' && break
    sleep 0.05
done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
done_before=$(ls "$WORK/k/points" | grep -c '\.json$' || true)
[ "$done_before" -ge 1 ] || fail "no record before the kill"
for f in "$WORK"/k/points/*.json "$WORK/k/study.json"; do
    python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$f" || fail "$f is not whole after SIGKILL"
done
"$BIN" sweep "$P" --vary "$VARY" --intervals 30 --chain 2 --no-plots --out "$WORK/k" 2>"$WORK/k.err" >/dev/null ||
    fail "sweep after SIGKILL"
grep -q "kept $done_before (already done)" "$WORK/k.err" || fail "after SIGKILL: $(tail -1 "$WORK/k.err"), not kept $done_before"

# ---- 3. multiplier slope against re-solves --------------------------------------------
"$BIN" sweep "$P" --vary 'limits.heat_flux=1.791:1.809:3 MW/m2' --intervals 30 --no-recheck --no-plots \
    --out "$WORK/fd" --quiet || fail "slope sweep"
python3 - "$WORK/all/summary.json" "$WORK/fd/summary.json" "$WORK/all/table.csv" <<'EOF' || fail "slope check"
import csv, json, sys
fd = json.load(open(sys.argv[2]))["points"]
assert all(p["status"] == "ok" for p in fd), [p["status"] for p in fd]
mid = fd[1]
assert any(a["constraint"] == "heat_flux" for a in mid["active"]), "heat-flux limit not active at 1.8 MW/m2"
v = [p["values"]["limits.heat_flux"] for p in fd]
o = [p["objective_value"] for p in fd]
resolve = (o[2] - o[0]) / (v[2] - v[0])
mult = mid["slopes"]["limits.heat_flux"]["multiplier"]
assert resolve > 0, resolve  # a looser heat limit flies farther
assert abs(mult - resolve) <= 0.01 * abs(resolve), (mult, resolve)
# the 1.6 .. 2.6 sweep: the limit is active exactly where it is below the
# unconstrained peak (the loosest limit's, 1.97 MW/m2 at N = 30), and no
# disagreement is flagged where it is active
rows = list(csv.DictReader(open(sys.argv[3])))
free_peak = float(rows[-1]["heat_flux_peak_W_m2"])
assert float(rows[-1]["heat_flux_limit_W_m2"]) > free_peak
for p, r in zip(json.load(open(sys.argv[1]))["points"], rows):
    active = any(a["constraint"] == "heat_flux" for a in p["active"])
    assert active == (p["values"]["limits.heat_flux"] < free_peak), (p["index"], active)
    assert active == (int(r["heat_flux_active_points"]) > 0)
    s = p["slopes"]["limits.heat_flux"]
    if active and s["checked"]:
        assert s["agree"], (p["index"], s)
print(f"e2e_sweep: slope from multipliers {mult:.6g} m per W/m2, re-solve {resolve:.6g}")
EOF

# ---- 4. the infeasible end, swept down into it ----------------------------------------------
# 1.2, 1.1, 1.0 MW/m2 on 20 intervals: Ipopt finds no trajectory that meets 1.2 MW/m2; with
# --imply-infeasible the tighter two are recorded infeasible without a solve; solving every
# point, Ipopt finds each infeasible too; the directory of one way refuses the other
IMP=(--vary 'limits.heat_flux=1.2:1.0:3 MW/m2' --intervals 20 --no-recheck --chain 0 --no-plots)
"$BIN" sweep "$P" "${IMP[@]}" --imply-infeasible --out "$WORK/implied" > "$WORK/implied.txt" \
    2> "$WORK/implied.err" || fail "sweep into the infeasible end"
grep -q 'point 2 infeasible (implied by point 0, not solved)' "$WORK/implied.err" ||
    fail "the progress line does not say the point is implied: $(cat "$WORK/implied.err")"
grep -q 'not solved: point 0 infeasible' "$WORK/implied.txt" || fail "the implied points are not marked in the table"
grep -q '"implied_by": 0' "$WORK/implied/summary.json" || fail "summary.json does not name the implying point"
"$BIN" sweep "$P" "${IMP[@]}" --solve-every-point --out "$WORK/every" --quiet || fail "--solve-every-point"
python3 - "$WORK/implied" "$WORK/every" <<'EOF'
import json, sys
imp, every = sys.argv[1:]
first = json.load(open(f"{imp}/points/0000.json"))
assert first["status"] == "infeasible" and first["iterations"] > 0 and "implied_by" not in first, first["status"]
for i in (1, 2):
    r = json.load(open(f"{imp}/points/{i:04d}.json"))
    assert r["status"] == "infeasible" and r["iterations"] == 0 and r["implied_by"] == 0, (i, r["status"])
    r = json.load(open(f"{every}/points/{i:04d}.json"))
    assert r["status"] == "infeasible" and r["iterations"] > 0 and "implied_by" not in r, (i, r["status"])
counts = [json.load(open(f"{d}/summary.json"))["implied"] for d in (imp, every)]
assert counts == [2, 0], counts
EOF
rc=0
"$BIN" sweep "$P" "${IMP[@]}" --solve-every-point --out "$WORK/implied" --quiet 2>"$WORK/other.err" || rc=$?
[ "$rc" = 2 ] || fail "a directory made with --imply-infeasible was resumed without it (exit $rc)"
grep -q -- '--imply-infeasible' "$WORK/other.err" || fail "the refusal does not name the flag: $(cat "$WORK/other.err")"

# ---- 5. bad input --------------------------------------------------------------------------
# a bare value for a dimensional key is bad input, as in a problem file
for bad in 'limits.nonsense=1:2:3' 'limits.heat_flux=1:2' 'limits.heat_flux=0:2:3 MW/m2' 'limits.heat_flux=1:2:3 km' \
    'limits.heat_flux=1e6:2e6:3'; do
    rc=0
    "$BIN" sweep "$P" --vary "$bad" --out "$WORK/bad" --quiet 2>/dev/null || rc=$?
    [ "$rc" = 2 ] || fail "--vary '$bad' exited $rc, not 2"
    [ ! -e "$WORK/bad" ] || fail "--vary '$bad' wrote output"
done
echo "e2e_sweep: OK"
