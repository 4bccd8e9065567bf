#!/usr/bin/env bash
# End-to-end: what `hgvopt` writes (README "Outputs").
#   usage: bash tests/e2e_outputs.sh HGVOPT_BIN SOURCE_DIR
# Checks:
#  A. a failed recheck loses no solution: HGV-A1 on N = 25 converges but
#     misses the 1e-3 recheck (relative error 3e-2, test_entry.c): exit 1,
#     this run's JSON (has_solution, recheck_passed false, the reason, the
#     solution's numbers) and CSVs replace the stale ones, each CSV's first
#     line the mark; the marked CSV's last row is the JSON's final state
#     (12 digits in both: 1e-9 relative), hgvopt plot reads it; a sweep's
#     point trajectories carry the same mark;
#  B. every output path of every writing command is checked first: a file
#     under a missing directory, a directory where a file goes, a file where
#     a directory goes, a read-only directory (a read-only tmpfs as root,
#     else chmod) exit 3 at once, one line naming the option and the path,
#     nothing computed (no progress line) and nothing written;
#  C. --guess RESULT.csv|json: the Shuttle's N = 100 CSV starts N = 150 and a
#     trapezoidal N = 300: each reaches the optimum of its own cold solve
#     (latitude within 1e-6 deg: both are Ipopt's 1e-8 solution of the same
#     NLP, as e2e_solve.sh's coarse-start check) and Betts' 34.1412 deg
#     within the 5e-4 deg of e2e_solve.sh, in at most a quarter of the cold
#     solve's Ipopt iterations (README: from a nearby optimum a mesh takes a
#     handful, 7, against the 52 of the straight line); the JSON start is
#     the same start (the same objective to the bit); no coarse start; bad
#     guess files exit 2 naming the file (line, column) and write nothing;
#     a sweep's first point starts from the file (fewer iterations, the
#     same optimum to the 1e-6 of tests/answers.py), and a footprint's
#     likewise; a rerun of the sweep keeps its
#     points, and a new result at the path makes another study, which the
#     directory refuses (exit 2) as after an edit of the problem file;
#  D. --flown: every RK4 step of the recheck (ceil(tf / step) + 1 rows), its
#     last row the recheck's final state (the JSON's final + recheck errors,
#     12 digits: 1e-9 relative, 1e-6 m absolute) and its trapezoidal heat
#     load the recheck's (the same sum over the same steps: 1e-9); the JSON
#     names its CSVs (relative beside it, absolute elsewhere); the heat load
#     in the solve, sweep record and summary JSONs;
#  E. the documented units of the CSV's multiplier and costate columns:
#     on the Shuttle with q <= 70 BTU/ft2/s the summed heat-flux multiplier
#     is dJ/d(limit) in metres per W/m2, a central difference over
#     +-1 % of the limit within 1e-3 (truncation O(1 %^2) ~ 1e-4, solver
#     noise 1e-8 R / 3e4 m ~ 2e-6); costate_flight_path_angle at t = 0 is
#     dJ/d(gamma0) per radian, a central difference over +-0.01 deg within
#     5 % (the node value is extrapolated from the first two interval
#     midpoints, colloc.h: first order in h = tf / N = 22 s; per degree
#     would be a factor 57 off);
#  F. several problem files: solved one after the other, --out DIR names
#     DIR/NAME.json, NAME.csv (NAME.flown.csv with --out-flown), one closing
#     line each, the exit code the largest; --json with several files and
#     two files of one NAME are bad input (exit 2, nothing written).
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1
SHUTTLE=$SRC/problems/shuttle-max-crossrange.ini
HEAT=$SRC/problems/shuttle-max-crossrange-heat.ini
A1=$SRC/problems/hgv-a1-max-range.ini
MNT=""
cleanup() {
    [ -z "$MNT" ] || umount "$MNT" 2>/dev/null || true
    rm -rf "$HGV_TMP"
}
trap cleanup EXIT

# run CODE CMD...: stdout, stderr to $WORK/out, $WORK/err; exit CODE expected
run() {
    local code=$1 got=0
    shift
    "$@" >"$WORK/out" 2>"$WORK/err" || got=$?
    [ "$got" -eq "$code" ] || { cat "$WORK/err" >&2; fail "exit $got, expected $code: $*"; }
}
said() { grep -q -- "$1" "$WORK/err" || { cat "$WORK/err" >&2; fail "stderr does not say '$1'"; }; }

# ---- A. a failed recheck keeps its solution, marked ---------------------------------
mkdir -p "$WORK/a"
for f in h.json h.csv hf.csv; do echo "stale output of an earlier run" >"$WORK/a/$f"; done
run 1 "$BIN" solve "$A1" --intervals 25 --json "$WORK/a/h.json" --csv "$WORK/a/h.csv" --flown "$WORK/a/hf.csv"
said "the RK4 recheck of the solution missed its tolerance: the re-flown final state"
said "the converged solution is kept, marked as failed: the trajectory CSV $WORK/a/h.csv"
[ ! -s "$WORK/out" ] || fail "a failed recheck printed a summary"
for f in h.csv hf.csv; do
    head -1 "$WORK/a/$f" | grep -q '^# hgvopt: recheck-failed: a converged solution that failed a later check: the re-flown' ||
        fail "$f is not this run's marked CSV: $(head -1 "$WORK/a/$f")"
done
python3 - "$WORK/a" <<'EOF' || fail "A: the kept solution"
import csv, json, sys
d = sys.argv[1]
doc = json.load(open(d + "/h.json"))
assert doc["status"] == "recheck-failed" and doc["has_solution"] is True and doc["recheck_passed"] is False
assert doc["reason"] == doc["diagnosis"]["message"] and doc["reason"].startswith("the re-flown final state")
assert doc["csv"] == "h.csv" and doc["flown_csv"] == "hf.csv", (doc["csv"], doc["flown_csv"])
assert "last_iterate" not in doc and doc["recheck"]["passed"] is False
f = doc["final"]
rows = list(csv.DictReader(l for l in open(d + "/h.csv") if not l.startswith("#")))
assert len(rows) == 2 * 25 + 1, len(rows)
for col, key in (("time_s", "time_s"), ("downrange_m", "downrange_m"), ("velocity_m_s", "velocity_m_s")):
    assert abs(float(rows[-1][col]) - f[key]) <= 1e-9 * abs(f[key]), (col, rows[-1][col], f[key])
assert abs(doc["objective_value"] - f["downrange_m"]) <= 1e-9 * f["downrange_m"]
assert doc["heat_load_J_m2"] > 0 and doc["recheck"]["heat_load_J_m2"] > 0
EOF
run 0 "$BIN" plot "$WORK/a/h.csv" --out "$WORK/a/plots" --quiet
[ -s "$WORK/a/plots/corridor.png" ] || fail "hgvopt plot did not read the marked CSV"
# a study's point trajectories: the same mark on the points that failed their recheck (N = 25 as above)
run 0 "$BIN" sweep "$A1" --vary 'limits.heat_flux=4:5:2 MW/m2' --intervals 25 --chain 2 --trajectories --no-plots \
    --out "$WORK/a/sw" --quiet
python3 - "$WORK/a/sw" <<'EOF' || fail "A: sweep point trajectories"
import json, sys
d = sys.argv[1]
for i in (0, 1):
    rec = json.load(open(f"{d}/points/{i:04d}.json"))
    first = open(f"{d}/points/{i:04d}.csv").readline()
    if rec["status"] == "ok":
        assert first.startswith("time_s,"), first
    else:
        assert first.startswith("# hgvopt: " + rec["status"] + ": "), (rec["status"], first)
    assert rec["heat_load_J_m2"] > 0, rec.get("heat_load_J_m2")
assert any(json.load(open(f"{d}/points/{i:04d}.json"))["status"] == "recheck-failed" for i in (0, 1))
EOF

# ---- B. every output path checked before anything is computed -----------------------
mkdir -p "$WORK/b"
echo "a regular file" >"$WORK/b/file"
# fast_fail OPTION PATH CMD...: exit 3 at once, one line naming them, nothing written
fast_fail() {
    local opt=$1 path=$2
    shift 2
    run 3 "$@"
    said "$opt $path: cannot write"
    said "(nothing was computed)"
    [ "$(wc -l <"$WORK/err")" -eq 1 ] || { cat "$WORK/err" >&2; fail "more than the one line: $*"; }
    [ ! -s "$WORK/out" ] || fail "printed on stdout: $*"
}
NODIR=$WORK/b/no/such/dir
fast_fail --json "$NODIR/s.json" "$BIN" solve "$SHUTTLE" --json "$NODIR/s.json"
said "directory $NODIR does not exist"
fast_fail --csv "$WORK/b" "$BIN" solve "$SHUTTLE" --json "$WORK/b/s.json" --csv "$WORK/b"
said "it is a directory"
fast_fail --flown "$WORK/b/file/f.csv" "$BIN" solve "$SHUTTLE" --flown "$WORK/b/file/f.csv"
said "$WORK/b/file is not a directory"
fast_fail --out "$WORK/b/file" "$BIN" solve "$SHUTTLE" "$HEAT" --out "$WORK/b/file"
fast_fail --json "$NODIR/x.json" "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --json "$NODIR/x.json"
fast_fail --csv "$WORK/b/file" "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --csv "$WORK/b/file"
fast_fail --plot "$WORK/b/file/p" "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --plot "$WORK/b/file/p"
fast_fail --out "$WORK/b/file" "$BIN" sweep "$A1" --vary 'limits.heat_flux=4:5:2 MW/m2' --out "$WORK/b/file"
fast_fail --out "$WORK/b/file" "$BIN" footprint "$A1" --out "$WORK/b/file"
fast_fail --out "$WORK/b/file" "$BIN" compare "$A1" --out "$WORK/b/file"
fast_fail --out "$WORK/b/file" "$BIN" sensitivity "$A1" --out "$WORK/b/file"
fast_fail --out "$WORK/b/file" "$BIN" merge --out "$WORK/b/file" "$WORK/a/sw"
fast_fail --out "$WORK/b/file" "$BIN" plot "$WORK/a/h.csv" --out "$WORK/b/file"
fast_fail --csv "$NODIR/g.csv" "$BIN" gas "$A1" --altitude '0:80:5 km' --csv "$NODIR/g.csv"
[ "$(ls "$WORK/b")" = file ] || fail "a refused command wrote into $WORK/b: $(ls "$WORK/b")"
# a directory nothing can be created in: a read-only tmpfs (root: permissions do not stop root), else chmod
RO=$WORK/b/ro
mkdir -p "$RO"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o ro tmpfs "$RO" 2>/dev/null; then
    MNT=$RO
elif [ "$(id -u)" -ne 0 ]; then
    chmod 555 "$RO"
else
    RO=""
    echo "e2e_outputs: skip the read-only directory: no tmpfs mount"
fi
if [ -n "$RO" ]; then
    fast_fail --json "$RO/s.json" "$BIN" solve "$SHUTTLE" --json "$RO/s.json"
    said "cannot create a file in $RO"
    fast_fail --out "$RO/sw" "$BIN" sweep "$A1" --vary 'limits.heat_flux=4:5:2 MW/m2' --out "$RO/sw"
    [ -z "$MNT" ] || { umount "$MNT"; MNT=""; }
    chmod 755 "$RO"
fi

# ---- C. a warm start from an earlier result -----------------------------------------
mkdir -p "$WORK/c"
run 0 "$BIN" solve "$SHUTTLE" --json "$WORK/c/s.json" --csv "$WORK/c/s.csv" --quiet
run 0 "$BIN" solve "$SHUTTLE" --intervals 150 --json "$WORK/c/cold150.json" --quiet
run 0 "$BIN" solve "$SHUTTLE" --intervals 150 --guess "$WORK/c/s.csv" --json "$WORK/c/csv150.json" --quiet
run 0 "$BIN" solve "$SHUTTLE" --intervals 150 --guess "$WORK/c/s.json" --json "$WORK/c/json150.json" --quiet
run 0 "$BIN" solve "$SHUTTLE" --method trapezoidal --intervals 300 --json "$WORK/c/cold300.json" --quiet
run 0 "$BIN" solve "$SHUTTLE" --method trapezoidal --intervals 300 --guess "$WORK/c/s.csv" --json "$WORK/c/csv300.json" \
    --quiet
python3 - "$WORK/c" <<'EOF' || fail "C: warm start from a file"
import json, sys
d = sys.argv[1]
j = {n: json.load(open(f"{d}/{n}.json")) for n in ("cold150", "csv150", "json150", "cold300", "csv300")}
for cold, warm in (("cold150", "csv150"), ("cold300", "csv300")):
    c, w = j[cold], j[warm]
    assert w["status"] == "ok" and w["intervals"] == c["intervals"] and w["method"] == c["method"]
    lat_c, lat_w = c["final"]["latitude_deg"], w["final"]["latitude_deg"]
    assert abs(lat_w - lat_c) < 1e-6, (warm, lat_w, lat_c)
    assert abs(lat_w - 34.1412) < 5e-4, (warm, lat_w)
    assert w["coarse_start"] == {"used": False, "stages": []}, w["coarse_start"]
    assert 4 * w["iterations_total"] <= c["iterations_total"], (warm, w["iterations_total"], c["iterations_total"])
assert j["json150"]["objective_value"] == j["csv150"]["objective_value"]
EOF
# bad guess files: exit 2 naming the file (and line, column), nothing written
head -5 "$WORK/c/s.csv" | awk -F, -v OFS=, 'NR == 4 { $3 = "nan" } { print }' >"$WORK/c/nan.csv" # altitude_m
run 2 "$BIN" solve "$SHUTTLE" --guess "$WORK/c/nan.csv" --json "$WORK/c/bad.json"
said "$WORK/c/nan.csv:4: altitude_m: as a guess: not a finite number"
run 2 "$BIN" solve "$SHUTTLE" --guess "$WORK/c/none.csv" --json "$WORK/c/bad.json"
said "$WORK/c/none.csv: the guess CSV does not exist"
run 2 "$BIN" solve "$A1" --guess "$WORK/c/s.csv" --json "$WORK/c/bad.json"
said "$WORK/c/s.csv: lift_coefficient: as a guess: no column lift_coefficient"
run 2 "$BIN" solve "$SHUTTLE" --guess "$WORK/c/cold150.json" --json "$WORK/c/bad.json"
said "cold150.json: csv: names no trajectory CSV"
run 2 "$BIN" sweep "$A1" --vary 'limits.heat_flux=4:5:2 MW/m2' --guess "$WORK/c/s.csv" --out "$WORK/c/badsw"
said "no column lift_coefficient"
[ ! -e "$WORK/c/bad.json" ] && [ ! -e "$WORK/c/badsw" ] || fail "a bad guess file wrote an output"
# a sweep's first point from the file: HGV-A1's N = 100 optimum (limit 5 MW/m2) starts N = 40 at 2 MW/m2
run 0 "$BIN" solve "$A1" --json "$WORK/c/a1.json" --csv "$WORK/c/a1.csv" --quiet
SW=(sweep "$A1" --vary 'limits.heat_flux=2:3:2 MW/m2' --intervals 40 --no-recheck --no-plots --chain 2)
run 0 "$BIN" "${SW[@]}" --out "$WORK/c/sw-cold" --quiet
run 0 "$BIN" "${SW[@]}" --guess "$WORK/c/a1.json" --out "$WORK/c/sw-file" --quiet
python3 - "$WORK/c" <<'EOF' || fail "C: sweep from a file"
import json, sys
d = sys.argv[1]
cold, warm = (json.load(open(f"{d}/{s}/points/0000.json")) for s in ("sw-cold", "sw-file"))
assert cold["status"] == warm["status"] == "ok" and warm["warm_from"] == -1
assert abs(warm["objective_value"] - cold["objective_value"]) <= 1e-6 * cold["objective_value"]
assert 2 * warm["iterations"] <= cold["iterations"], (warm["iterations"], cold["iterations"])
m = json.load(open(f"{d}/sw-file/study.json"))["solve"]
assert m["guess"].endswith("/a1.csv") and m["guess"].startswith("/") and len(m["guess_hash"]) == 16, m
EOF
run 0 "$BIN" "${SW[@]}" --guess "$WORK/c/a1.json" --out "$WORK/c/sw-file"
said "solved 0, kept 2"
# a footprint's first direction (0 deg: downrange, the file's own objective) from the file likewise
FP=(footprint "$A1" --directions 3 --intervals 40 --no-recheck --no-plots --chain 3)
run 0 "$BIN" "${FP[@]}" --out "$WORK/c/fp-cold" --quiet
run 0 "$BIN" "${FP[@]}" --guess "$WORK/c/a1.csv" --out "$WORK/c/fp-file" --quiet
python3 - "$WORK/c" <<'EOF' || fail "C: footprint from a file"
import json, sys
d = sys.argv[1]
cold, warm = (json.load(open(f"{d}/{s}/points/0000.json")) for s in ("fp-cold", "fp-file"))
assert cold["status"] == warm["status"] == "ok" and warm["warm_from"] == -1
assert abs(warm["downrange_m"] - cold["downrange_m"]) <= 1e-6 * cold["downrange_m"]
assert 2 * warm["iterations"] <= cold["iterations"], (warm["iterations"], cold["iterations"])
EOF
run 1 "$BIN" solve "$A1" --intervals 60 --csv "$WORK/c/a1.csv" --quiet # a new result at the path (recheck missed)
run 2 "$BIN" "${SW[@]}" --guess "$WORK/c/a1.json" --out "$WORK/c/sw-file"
said "$WORK/c/sw-file holds another study"

# ---- D. --flown, the names in the JSON, the heat load -------------------------------
mkdir -p "$WORK/d/elsewhere"
run 0 "$BIN" solve "$SHUTTLE" --json "$WORK/d/s.json" --csv "$WORK/d/elsewhere/s.csv" --flown "$WORK/d/f.csv" --quiet
python3 - "$WORK/d" <<'EOF' || fail "D: the flown CSV"
import csv, json, math, os, sys
d = sys.argv[1]
doc = json.load(open(d + "/s.json"))
assert doc["csv"] == "elsewhere/s.csv" and doc["flown_csv"] == "f.csv", (doc["csv"], doc["flown_csv"])
rows = list(csv.DictReader(open(d + "/f.csv")))
f, rc = doc["final"], doc["recheck"]
tf, step = f["time_s"], rc["step_s"]
assert len(rows) == math.ceil(tf / step) + 1, (len(rows), tf / step)
for col in ("time_s", "altitude_m", "longitude_deg", "latitude_deg", "velocity_m_s", "flight_path_angle_deg",
            "heading_deg", "angle_of_attack_deg", "bank_deg", "heat_flux_W_m2", "dynamic_pressure_Pa",
            "load_factor_g", "downrange_m", "crossrange_m"):
    assert col in rows[0], col
t = [float(r["time_s"]) for r in rows]
assert t[0] == 0.0 and abs(t[-1] - tf) <= 1e-9 * tf and all(b > a for a, b in zip(t, t[1:]))
last = rows[-1]
for col, key, err in (("altitude_m", "altitude_m", "altitude_error_m"), ("velocity_m_s", "velocity_m_s", "velocity_error_m_s"),
                      ("downrange_m", "downrange_m", "downrange_error_m"), ("crossrange_m", "crossrange_m", "crossrange_error_m")):
    want = f[key] + rc[err]  # re-flown = collocation + (re-flown - collocation)
    assert abs(float(last[col]) - want) <= 1e-9 * abs(want) + 1e-6, (col, last[col], want)
q = [float(r["heat_flux_W_m2"]) for r in rows]
load = sum(0.5 * (t[k + 1] - t[k]) * (q[k] + q[k + 1]) for k in range(len(t) - 1))
assert abs(load - rc["heat_load_J_m2"]) <= 1e-9 * rc["heat_load_J_m2"], (load, rc["heat_load_J_m2"])
assert doc["heat_load_J_m2"] > 0
EOF
python3 - "$WORK/c/sw-cold" <<'EOF' || fail "D: heat load in the sweep's JSONs"
import json, sys
d = sys.argv[1]
summary = json.load(open(d + "/summary.json"))
for p in summary["points"]:
    rec = json.load(open(f"{d}/points/{p['index']:04d}.json"))
    # the summary prints 12 digits, the record 17
    assert p["heat_load_J_m2"] > 0 and abs(p["heat_load_J_m2"] - rec["heat_load_J_m2"]) <= 1e-11 * rec["heat_load_J_m2"]
EOF
# a CSV outside the JSON's directory is named by its absolute path
mkdir -p "$WORK/d/j"
run 0 "$BIN" solve "$SHUTTLE" --json "$WORK/d/j/s.json" --csv "$WORK/d/s2.csv" --quiet
[ "$(json_get "$WORK/d/j/s.json" csv)" = "$(realpath "$WORK/d/s2.csv")" ] || fail "D: the CSV elsewhere is not named absolutely"

# ---- E. units of the multiplier and costate columns ---------------------------------
mkdir -p "$WORK/e"
run 0 "$BIN" solve "$HEAT" --json "$WORK/e/h.json" --csv "$WORK/e/h.csv" --quiet
# perturbed copies of the problem, each started from its optimum
perturb() { # NAME SED-EXPRESSION
    sed "$2" "$HEAT" >"$WORK/e/$1.ini"
    cmp -s "$HEAT" "$WORK/e/$1.ini" && fail "E: $1: the edit '$2' changed nothing"
    run 0 "$BIN" solve "$WORK/e/$1.ini" --guess "$WORK/e/h.csv" --json "$WORK/e/$1.json" --quiet
}
perturb qhi 's|^heat_flux = 70 BTU/ft2/s|heat_flux = 70.7 BTU/ft2/s|'
perturb qlo 's|^heat_flux = 70 BTU/ft2/s|heat_flux = 69.3 BTU/ft2/s|'
perturb ghi 's|^flight_path_angle = -1 deg|flight_path_angle = -0.99 deg|'
perturb glo 's|^flight_path_angle = -1 deg|flight_path_angle = -1.01 deg|'
python3 - "$WORK/e" <<'EOF' || fail "E: the units of the multipliers and costates"
import csv, json, math, sys
d = sys.argv[1]
J = lambda n: -json.load(open(f"{d}/{n}.json"))["objective_value"]  # max-crossrange: J = -crossrange [m]
rows = list(csv.DictReader(open(d + "/h.csv")))
btu = 11356.52668  # W/m2 per BTU/ft2/s (problems/README.md)
mult = sum(float(r["heat_flux_multiplier"]) for r in rows)  # documented: m per W/m2
fd = (J("qhi") - J("qlo")) / (1.4 * btu)
assert mult < 0 and abs(mult - fd) <= 1e-3 * abs(fd), (mult, fd)
lam = float(rows[0]["costate_flight_path_angle"])  # documented: m per rad
fd = (J("ghi") - J("glo")) / (0.02 * math.pi / 180)
assert abs(lam - fd) <= 5e-2 * abs(fd), (lam, fd)
EOF

# ---- F. several problem files ---------------------------------------------------------
mkdir -p "$WORK/f"
MESH=$SRC/tests/data/fail/mesh-not-met.ini # converges, misses its mesh tolerance: exit 1, solution kept
run 1 "$BIN" solve "$SHUTTLE" "$MESH" --out "$WORK/f/out" --out-flown
for n in shuttle-max-crossrange mesh-not-met; do
    for f in "$n.json" "$n.csv" "$n.flown.csv"; do [ -s "$WORK/f/out/$f" ] || fail "F: no $f"; done
    [ "$(json_get "$WORK/f/out/$n.json" csv)" = "$n.csv" ] || fail "F: $n.json does not name its CSV"
done
grep -q "^hgvopt solve: 2 problems, exit 1 (the largest of theirs)$" "$WORK/out" || fail "F: no closing header"
grep -q "^  $SHUTTLE: exit 0 (solved and rechecked), cross-range 3796.4[0-9]* km, [0-9]* iterations" "$WORK/out" ||
    fail "F: no closing line of the Shuttle: $(cat "$WORK/out")"
grep -q "^  $MESH: exit 1 (.*), downrange [0-9.]* km (kept, marked)" "$WORK/out" || fail "F: no closing line of the mesh failure"
[ "$(grep -c '^  .*: exit [0-9] (' "$WORK/out")" = 2 ] || fail "F: not one closing line per problem"
head -1 "$WORK/f/out/mesh-not-met.csv" | grep -q '^# hgvopt: not-converged: ' || fail "F: the mesh failure's CSV is not marked"
printf '[problem]\nname = x\n' >"$WORK/f/bad.ini"
run 2 "$BIN" solve "$SHUTTLE" "$WORK/f/bad.ini" --quiet # a bad file among good ones: its exit code, the largest
run 2 "$BIN" solve "$SHUTTLE" "$HEAT" --json "$WORK/f/one.json"
said "--json names one file, and 2 problem files are given: use --out DIR"
cp "$SHUTTLE" "$WORK/f/shuttle-max-crossrange.ini"
run 2 "$BIN" solve "$SHUTTLE" "$WORK/f/shuttle-max-crossrange.ini" --out "$WORK/f/twice"
said "would both write $WORK/f/twice/shuttle-max-crossrange.json"
run 2 "$BIN" solve "$SHUTTLE" --out "$WORK/f/mixed" --csv "$WORK/f/mixed.csv"
[ ! -e "$WORK/f/one.json" ] && [ ! -e "$WORK/f/twice" ] && [ ! -e "$WORK/f/mixed" ] || fail "F: bad input wrote an output"

echo "e2e_outputs: ok"
