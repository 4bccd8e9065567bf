#!/usr/bin/env bash
# End-to-end: `hgvopt solve`.
#   usage: bash tests/e2e_solve.sh HGVOPT_BIN SOURCE_DIR
# Checks:
# - the Shuttle benchmark solves (exit 0), its summary JSON has the schema's
#   keys and Betts' optimum (34.1412 deg, 2008.59 s; the tolerance of
#   test_shuttle.c), the values of results/answers (tests/answers.py),
#   its CSV one row per collocation point (2N + 1 for
#   Hermite-Simpson) with the unit-suffixed header, and the progress lines
#   go to stderr (every 10 iterations when stderr is not a terminal);
# - HGV-A1 on N = 25 converges but misses the recheck tolerance (its
#   relative error is 3e-2, test_entry.c): exit 1, the reason printed, no
#   summary, the JSON written with status "recheck-failed", its diagnosis
#   and the solution (README "Outputs"), the CSV written, its first line
#   the mark (e2e_failures.sh has every failure class, e2e_outputs.sh the
#   rest of the outputs);
# - the coarse start (mesh.h): the Shuttle's summary line and JSON show the
#   25-interval solve it started from and the totals; --coarse 0 solves
#   cold to the same optimum (latitude within 1e-6 deg: both are Ipopt's
#   1e-8 solution of the same NLP) and --coarse 1 is refused like
#   solve.coarse_intervals = 1 in the file;
# - --mesh-tolerance refines the Shuttle: the JSON's "mesh" lists the passes
#   (the last within the tolerance), the terminal shows the table;
# - --quiet prints nothing on stdout or stderr when all is well;
# - bad input exits 2 and writes nothing: a bad problem file, a problem
#   without [solve], a bad --method, --intervals or --guess; --intervals is
#   checked as solve.intervals is in the file (2 .. 100000: 1 and 1000000 fail,
#   the message naming the key).
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1

expect_exit() { # CODE CMD...
    local want=$1
    shift
    set +e
    "$@" >"$WORK/out" 2>"$WORK/err"
    local got=$?
    set -e
    [ "$got" -eq "$want" ] || { cat "$WORK/out" "$WORK/err" >&2; fail "exit $got, expected $want: $*"; }
}

# ---- the Shuttle benchmark --------------------------------------------------------
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --json "$WORK/s.json" --csv "$WORK/s.csv"
cp "$WORK/out" "$WORK/s.out"
cp "$WORK/err" "$WORK/s.err"
grep -q "latitude 34.14" "$WORK/out" || fail "summary does not show the final latitude"
grep -q "recheck" "$WORK/out" || fail "summary does not show the recheck"
grep -q "iter   10" "$WORK/err" || fail "no progress line on stderr"
[ ! -e "$WORK/s.json.tmp" ] && [ ! -e "$WORK/s.csv.tmp" ] || fail "temporary file left behind"
# the numbers that matter against results/answers (tolerances: tests/answers.py)
python3 "$SRC/tests/answers.py" compare "$SRC/results/answers/shuttle-max-crossrange.solve.json" "$WORK/s.json" \
    >"$WORK/cmp" || fail "Shuttle values differ from results/answers: $(head -3 "$WORK/cmp")"
python3 - "$WORK/s.json" "$WORK/s.csv" <<'EOF' || fail "Shuttle JSON / CSV check"
import csv, json, math, sys
doc = json.load(open(sys.argv[1]))
for k in ("problem", "method", "intervals", "status", "ipopt_status", "iterations", "objective_value"):
    assert k in doc, k
assert doc["status"] == "ok" and doc["ipopt_status"] == "Solve_Succeeded"
assert doc["problem"] == "shuttle-max-crossrange" and doc["method"] == "hermite-simpson"
assert doc["intervals"] == 100
f = doc["final"]
for k in ("time_s", "altitude_m", "velocity_m_s", "flight_path_angle_deg", "heading_deg",
          "latitude_deg", "longitude_deg", "downrange_m", "crossrange_m"):
    assert isinstance(f[k], float), k
assert abs(f["latitude_deg"] - 34.1412) < 5e-4, f["latitude_deg"]
assert abs(f["time_s"] - 2008.59) < 0.2, f["time_s"]
assert abs(doc["objective_value"] - f["crossrange_m"]) < 1e-6 * f["crossrange_m"]
for k in ("heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"):
    assert doc["peak"][k] > 0, k
r = doc["recheck"]
assert r["passed"] is True
for k in ("downrange_error_m", "crossrange_error_m", "altitude_error_m", "velocity_error_m_s",
          "max_path_violation"):
    assert isinstance(r[k], float), k
t = doc["timing"]
assert 0 < t["eval_time_s"] < t["solve_time_s"]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 2 * 100 + 1, len(rows)
need = ["time_s", "altitude_m", "longitude_deg", "latitude_deg", "velocity_m_s",
        "flight_path_angle_deg", "heading_deg", "angle_of_attack_deg", "bank_deg",
        "heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g", "heat_flux_multiplier",
        "costate_altitude", "costate_heading"]
for k in need:
    assert k in rows[0], k
assert float(rows[0]["time_s"]) == 0.0
assert abs(float(rows[-1]["time_s"]) - f["time_s"]) < 1e-6
assert abs(float(rows[-1]["latitude_deg"]) - f["latitude_deg"]) < 1e-9
times = [float(r["time_s"]) for r in rows]
assert all(b > a for a, b in zip(times, times[1:]))
EOF

# ---- a recheck failure -------------------------------------------------------------
expect_exit 1 "$BIN" solve "$SRC/problems/hgv-a1-max-range.ini" --intervals 25 --json "$WORK/h.json" --csv "$WORK/h.csv"
grep -q "re-flown final state at tf = " "$WORK/err" || fail "recheck failure does not say why"
grep -q '"status": "recheck-failed"' "$WORK/h.json" || fail "JSON status of a failed recheck"
grep -q '"stage": "recheck"' "$WORK/h.json" || fail "JSON diagnosis of a failed recheck"
grep -q '"recheck_passed": false' "$WORK/h.json" || fail "JSON of a failed recheck: recheck_passed"
[ ! -s "$WORK/out" ] || fail "a failed recheck printed a summary"
head -1 "$WORK/h.csv" | grep -q '^# hgvopt: recheck-failed: ' || fail "a failed recheck's CSV is not marked"

# ---- coarse start -------------------------------------------------------------------
grep -q "coarse     25 intervals: [0-9]* iterations, .* s; N = 100 started from its solution" "$WORK/s.out" ||
    fail "no coarse line in the summary"
grep -q "N    25  iter   10" "$WORK/s.err" || fail "the progress lines do not show the coarse mesh"
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --coarse 0 --json "$WORK/c0.json"
! grep -q "^  coarse" "$WORK/out" || fail "--coarse 0 printed a coarse line"
python3 - "$WORK/s.json" "$WORK/c0.json" <<'EOF' || fail "coarse start JSON"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
c = a["coarse_start"]
assert c["used"] is True and [s["intervals"] for s in c["stages"]] == [25], c
assert c["stages"][0]["status"] == "ok" and c["stages"][0]["iterations"] > 0
assert a["iterations_total"] == a["iterations"] + c["stages"][0]["iterations"]
assert b["coarse_start"] == {"used": False, "stages": []}, b["coarse_start"]
assert b["iterations_total"] == b["iterations"] > a["iterations"]
assert abs(a["final"]["latitude_deg"] - b["final"]["latitude_deg"]) < 1e-6
EOF
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --coarse 1 --json "$WORK/c1.json"
grep -q "solve.coarse_intervals: must be 0 (no coarse start) or an integer from 2 to 100000, got 1" "$WORK/err" ||
    fail "--coarse 1 not refused by its key"
[ ! -e "$WORK/c1.json" ] || fail "--coarse 1 wrote a JSON"

# ---- mesh refinement ----------------------------------------------------------------
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --mesh-tolerance 1e-6 --json "$WORK/r.json" \
    --csv "$WORK/r.csv"
grep -q "tolerance 1e-06: met" "$WORK/out" || fail "no mesh table on the terminal"
python3 - "$WORK/r.json" "$WORK/r.csv" <<'EOF' || fail "refined Shuttle JSON / CSV"
import json, sys
doc = json.load(open(sys.argv[1]))
m = doc["mesh"]
assert doc["mesh_tolerance"] == 1e-6 and len(m) >= 2, m
assert [p["pass"] for p in m] == list(range(1, len(m) + 1))
assert m[0]["intervals"] == 100 and m[-1]["intervals"] == doc["intervals"] > 100
assert m[-1]["max_error"] <= 1e-6 < m[0]["max_error"]
assert all(p["iterations"] > 0 and p["time_s"] > 0 and p["status"] == "ok" for p in m)
assert abs(doc["final"]["latitude_deg"] - 34.1412) < 1e-4 and abs(doc["final"]["time_s"] - 2008.59) < 0.01
assert sum(1 for _ in open(sys.argv[2])) == 2 * doc["intervals"] + 2
EOF
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --mesh-tolerance abc

# hp (mesh.h): the file's Hermite-Simpson made radau-4 on the command line, degrees raised up to 10; the
# JSON's interval degrees add up to its points, and the CSV has a row per point; with the file's own
# method the degree is not used, and the terminal says so; a 13th degree is refused by its key
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --method radau-4 --intervals 25 \
    --mesh-tolerance 1e-6 --mesh-max-degree 10 --json "$WORK/hp.json" --csv "$WORK/hp.csv"
grep -q "  mesh       pass  intervals  points" "$WORK/out" || fail "no points column in the mesh table"
python3 - "$WORK/hp.json" "$WORK/hp.csv" <<'EOF' || fail "hp-refined Shuttle JSON / CSV"
import json, sys
doc = json.load(open(sys.argv[1]))
d, m = doc["interval_degrees"], doc["mesh"]
assert doc["method"] == "radau-4" and len(d) == doc["intervals"] and max(d) > 4 and min(d) >= 4, d
assert m[-1]["points"] == sum(d) + 1 and m[0]["points"] == 4 * m[0]["intervals"] + 1, m
assert abs(doc["final"]["latitude_deg"] - 34.1412) < 1e-4
assert sum(1 for _ in open(sys.argv[2])) == sum(d) + 2  # header and a row per point
EOF
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --mesh-tolerance 1e-6 --mesh-max-degree 10 \
    --json "$WORK/hs.json"
grep -q "mesh_max_degree 10 not used: hp refinement is for Radau methods" "$WORK/out" ||
    fail "--mesh-max-degree with Hermite-Simpson not reported"
! grep -q interval_degrees "$WORK/hs.json" || fail "a Hermite-Simpson JSON lists interval degrees"
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --mesh-max-degree 13
grep -q "solve.mesh_max_degree" "$WORK/err" || fail "--mesh-max-degree 13 not refused by its key"

# ---- --quiet, another method -------------------------------------------------------
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange-heat.ini" --quiet --method hermite-simpson-mean \
    --intervals 100 --json "$WORK/m.json"
[ ! -s "$WORK/out" ] && [ ! -s "$WORK/err" ] || fail "--quiet printed something"
grep -q '"method": "hermite-simpson-mean"' "$WORK/m.json" || fail "--method not applied"
# Radau of degree 4 on 20 intervals (81 points) has the optimum to 7 digits (results/bench/radau.md),
# so Betts' 34.1412 deg within 5e-5 deg, half his last digit; its CSV has a row a point
expect_exit 0 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --quiet --method radau-4 --intervals 20 \
    --json "$WORK/r.json" --csv "$WORK/r.csv"
python3 - "$WORK/r.json" "$WORK/r.csv" <<'EOF'
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["method"] == "radau-4" and doc["intervals"] == 20 and doc["recheck"]["passed"], doc["method"]
assert abs(doc["final"]["latitude_deg"] - 34.1412) < 5e-5, doc["final"]["latitude_deg"]
assert sum(1 for _ in open(sys.argv[2])) == 4 * 20 + 2
EOF

# ---- bad input: exit 2, nothing written -------------------------------------------
rm -f "$WORK"/*.json "$WORK"/*.csv
printf '[problem]\nname = x\n[vehicle]\nmass = 3 furlongs\n' >"$WORK/bad.ini"
expect_exit 2 "$BIN" solve "$WORK/bad.ini" --json "$WORK/b.json" --csv "$WORK/b.csv"
grep -q "bad.ini:4" "$WORK/err" || fail "bad file error does not name file and line"
expect_exit 2 "$BIN" solve "$SRC/problems/hgv-a1-heuristics.ini" --json "$WORK/b.json" --csv "$WORK/b.csv"
grep -q "\[solve\]" "$WORK/err" || fail "missing [solve] not explained"
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --method simpson --json "$WORK/b.json"
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --method radau-13 --json "$WORK/b.json"
grep -q "radau-1 .. radau-12" "$WORK/err" || fail "--method radau-13: the message does not give the degrees"
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --intervals 0 --json "$WORK/b.json"
# --intervals is solve.intervals: the problem file's range 2 .. 100000 applies, and the message names the key
for n in 1 1000000; do
    expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --intervals $n --json "$WORK/b.json"
    grep -q "solve.intervals: must be an integer from 2 to 100000, got $n (--intervals $n)" "$WORK/err" ||
        fail "--intervals $n: the message does not name solve.intervals: $(cat "$WORK/err")"
done
expect_exit 2 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --guess no-such-law --json "$WORK/b.json"
expect_exit 2 "$BIN" solve
[ -z "$(ls "$WORK" | grep -E '\.(json|csv|tmp)$' || true)" ] || fail "bad input wrote a file"

echo "e2e_solve: ok"
