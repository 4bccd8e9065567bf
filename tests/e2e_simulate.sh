#!/usr/bin/env bash
# End-to-end: `hgvopt simulate` on the two shipped problem files.
#   usage: bash tests/e2e_simulate.sh HGVOPT_BIN SOURCE_DIR
# Checks: exit 0; the summary JSON parses and lists every [case] of the file
# with the schema's keys (crossrange_note in paper mode, limits in 3-DOF);
# one CSV per case with the unit-suffixed header; the values: the JSON's
# numbers those of results/answers (tests/answers.py compare: 1e-9
# relative, deterministic RK4), and each CSV's last row and column maxima
# the JSON's final state and peaks (2e-11 relative: the same doubles
# printed to 12 significant digits in both; every step is a CSV row, so
# the peak over the steps is the column's maximum); and that a bad problem
# file exits 2, names the file, line and key, and writes no output.
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP

# Case names of a problem file, in file order.
cases_of() { sed -n 's/^\[case \([^]]*\)\]/\1/p' "$1"; }

check_json() { # FILE MODE CASES...
    local json=$1 mode=$2
    shift 2
    python3 - "$json" "$mode" "$@" <<'EOF' || fail "JSON check of $1"
import json, sys
path, mode, names = sys.argv[1], sys.argv[2], sys.argv[3:]
doc = json.load(open(path))
got = [c["name"] for c in doc["cases"]]
assert got == names, f"cases {got} != {names}"
assert doc["model"] == mode
if mode == "paper":
    assert "not a physical cross-range" in doc["crossrange_note"]
for c in doc["cases"]:
    assert c["model"] == mode and c["law"]
    for k in ("lift_to_drag", "nose_radius_m", "scale_height_m"):
        assert k in c["parameters"], k
    for k in ("time_s", "altitude_m", "velocity_m_s", "downrange_m", "crossrange_m"):
        assert isinstance(c["final"][k], float), k
    for k in ("heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"):
        assert c["peak"][k] > 0, k
    if mode == "3dof":
        for k in ("heat_flux", "dynamic_pressure", "load_factor"):
            lim = c["limits"][k]
            assert lim["satisfied"] == (lim["peak"] <= lim["limit"]), k
    # every flight ends on a stop event: a floor, or the time limit
    assert c["stop_reason"] in ("altitude floor", "speed floor", "time limit")
EOF
}

check_csvs() { # DIR MODE CASES...
    local dir=$1 mode=$2
    shift 2
    local head3="time_s,altitude_m,longitude_deg,latitude_deg,velocity_m_s,flight_path_angle_deg,heading_deg,lift_coefficient,bank_deg,heat_flux_W_m2,dynamic_pressure_Pa,load_factor_g,downrange_m,crossrange_m"
    local headp="time_s,altitude_m,theta_deg,phi_deg,velocity_m_s,flight_path_angle_deg,lift_coefficient,bank_deg,heat_flux_W_m2,dynamic_pressure_Pa,load_factor_g,downrange_m,crossrange_m"
    local want=$head3
    [ "$mode" = paper ] && want=$headp
    for c in "$@"; do
        [ -f "$dir/$c.csv" ] || fail "missing $dir/$c.csv"
        [ "$(head -n 1 "$dir/$c.csv")" = "$want" ] || fail "header of $c.csv: $(head -n 1 "$dir/$c.csv")"
        [ "$(wc -l <"$dir/$c.csv")" -gt 10 ] || fail "$c.csv has almost no rows"
    done
    [ -z "$(ls "$dir" | grep '\.tmp$' || true)" ] || fail "temporary files left in $dir"
}

check_values() { # NAME: the JSON against its answer file, each CSV against the JSON
    local answers="$SRC/results/answers/$1.simulate.json"
    python3 "$SRC/tests/answers.py" compare "$answers" "$WORK/$1.json" >"$WORK/$1.cmp" ||
        fail "$1: values differ from $answers: $(head -3 "$WORK/$1.cmp")"
    python3 - "$WORK/$1.json" "$WORK/$1" <<'EOF' || fail "$1: CSV values differ from the JSON"
import csv, json, sys
doc = json.load(open(sys.argv[1]))
def near(a, b, what):
    assert abs(a - b) <= 2e-11 * max(abs(a), abs(b)) + 1e-9, (what, a, b)
for c in doc["cases"]:
    rows = list(csv.DictReader(open(f"{sys.argv[2]}/{c['name']}.csv")))
    assert len(rows) == c["steps"] + 1, (c["name"], len(rows), c["steps"])  # the start and every step
    last = rows[-1]
    for k, v in c["final"].items():
        near(float(last[k]), v, (c["name"], "final", k))
    for k, v in c["peak"].items():
        near(max(float(r[k]) for r in rows), v, (c["name"], "peak", k))
EOF
}

run_problem() { # NAME MODE
    local ini=$SRC/problems/$1.ini mode=$2
    mapfile -t names < <(cases_of "$ini")
    [ "${#names[@]}" -gt 0 ] || fail "no cases in $ini"
    "$BIN" simulate "$ini" --json "$WORK/$1.json" --csv "$WORK/$1" >"$WORK/$1.out" ||
        fail "simulate $1 exited $?"
    check_json "$WORK/$1.json" "$mode" "${names[@]}"
    check_csvs "$WORK/$1" "$mode" "${names[@]}"
    check_values "$1"
    for c in "${names[@]}"; do grep -q "^$c " "$WORK/$1.out" || fail "table lacks case $c"; done
}

run_problem paper-reference paper
# (the note is wrapped: join the lines before looking for it)
tr -s ' \n' ' ' <"$WORK/paper-reference.out" | grep -q "not a physical cross-range" ||
    fail "paper table lacks the cross-range note"
run_problem hgv-a1-heuristics 3dof
grep -q "VIOLATED" "$WORK/hgv-a1-heuristics.out" || fail "3-DOF table shows no limit verdicts"

# --quiet prints nothing; --list-laws lists the seven laws
[ -z "$("$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --quiet)" ] || fail "--quiet printed"
[ "$("$BIN" simulate --list-laws | wc -l)" -eq 7 ] || fail "--list-laws"

# A bad file: exit 2, message with file:line and key, no output written.
sed 's/^mass = 1500 kg/mass = 1500 s/' "$SRC/problems/hgv-a1-heuristics.ini" >"$WORK/bad.ini"
grep -q "mass = 1500 s" "$WORK/bad.ini" || fail "could not build the bad file"
set +e
"$BIN" simulate "$WORK/bad.ini" --json "$WORK/bad.json" --csv "$WORK/badcsv" 2>"$WORK/bad.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad file exited $rc, want 2"
grep -q "bad.ini:[0-9]" "$WORK/bad.err" || fail "message lacks file:line: $(cat "$WORK/bad.err")"
grep -q "mass" "$WORK/bad.err" || fail "message lacks the key: $(cat "$WORK/bad.err")"
[ ! -e "$WORK/bad.json" ] && [ ! -e "$WORK/badcsv" ] || fail "output written for a bad file"

# A usage error is exit 2 as well.
set +e
"$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --bogus >/dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "unknown option exited $rc, want 2"

echo "e2e_simulate: OK"
