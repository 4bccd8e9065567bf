#!/usr/bin/env bash
# End-to-end: `hgvopt solve` on problems that fail, one per failure class
# (tests/data/fail/*.ini, each saying in its header how it fails).
#   usage: bash tests/e2e_failures.sh HGVOPT_BIN SOURCE_DIR
# For each: the exit code of status.h, a diagnosis on stderr that names the
# constraint (and where, and how much), nothing on stdout (no summary that
# reads like a solution), the JSON written with its status and "diagnosis".
# Without a solution (precheck, solve stages): null final / peak /
# objective_value, has_solution false, and the CSV not written — a file
# already at its path removed, so no stale trajectory survives. With one
# (mesh, recheck stages: Ipopt converged, a later check failed; README
# "Outputs"): the JSON keeps final / objective_value with has_solution true
# and the reason, and this run's CSV replaces the stale one, its first line
# the '#' mark with the status token.
set -euo pipefail

BIN=$1
SRC=$2
FAIL=$SRC/tests/data/fail
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1

# check CODE STATUS STAGE CONSTRAINT PATTERN PROBLEM [ARGS...]
check() {
    local code=$1 status=$2 stage=$3 constraint=$4 pattern=$5 problem=$6
    shift 6
    echo "stale trajectory from an earlier run" >"$WORK/t.csv"
    rm -f "$WORK/t.json"
    set +e
    "$BIN" solve "$problem" --json "$WORK/t.json" --csv "$WORK/t.csv" "$@" >"$WORK/out" 2>"$WORK/err"
    local got=$?
    set -e
    [ "$got" -eq "$code" ] || { cat "$WORK/err" >&2; fail "$problem: exit $got, expected $code"; }
    grep -q -- "$pattern" "$WORK/err" || { cat "$WORK/err" >&2; fail "$problem: stderr does not say '$pattern'"; }
    [ ! -s "$WORK/out" ] || { cat "$WORK/out" >&2; fail "$problem: printed a summary on stdout"; }
    if [ "$stage" = mesh ] || [ "$stage" = recheck ]; then
        grep -q "solution is kept, marked as failed: the trajectory CSV $WORK/t.csv" "$WORK/err" ||
            fail "$problem: the kept CSV is not reported"
        head -1 "$WORK/t.csv" | grep -q "^# hgvopt: $status: a converged solution that failed a later check: " ||
            fail "$problem: the CSV is not this run's, marked: $(head -1 "$WORK/t.csv")"
    else
        grep -q "trajectory CSV $WORK/t.csv was not written" "$WORK/err" || fail "$problem: CSV not reported as unwritten"
        [ ! -e "$WORK/t.csv" ] || fail "$problem: the stale CSV survived"
    fi
    python3 - "$WORK/t.json" "$status" "$stage" "$constraint" "$WORK/t.csv" <<'EOF' || fail "$problem: JSON"
import csv, json, sys
doc = json.load(open(sys.argv[1]))
status, stage, constraint = sys.argv[2:5]
assert doc["status"] == status, doc["status"]
d = doc["diagnosis"]
assert d["stage"] == stage and d["constraint"] == constraint, d
assert d["message"] and d["message"] in open(sys.argv[1]).read()
assert doc["reason"] == d["message"], doc["reason"]
if stage in ("mesh", "recheck"):  # a converged solution, kept and marked
    assert doc["has_solution"] is True and "last_iterate" not in doc
    assert doc["final"]["time_s"] > 0 and doc["objective_value"] is not None
    assert doc["recheck_passed"] is (False if stage == "recheck" else None), doc["recheck_passed"]
    assert doc["csv"] == "t.csv", doc["csv"]
    lines = open(sys.argv[5]).read().splitlines()
    rows = list(csv.DictReader(lines[1:]))  # after the mark
    # the JSON's final time and the CSV's last row: one double, 12 significant digits in both
    assert abs(float(rows[-1]["time_s"]) - doc["final"]["time_s"]) <= 1e-9 * doc["final"]["time_s"]
else:
    assert doc["has_solution"] is False and doc["csv"] is None
    assert doc["final"] is None and doc["peak"] is None and doc["objective_value"] is None
    if stage == "precheck":
        assert doc["ipopt_status"] == "Not_Run" and doc["last_iterate"] is None and doc["mesh"] == []
    else:
        assert doc["last_iterate"]["final"]["time_s"] > 0, doc["last_iterate"]
EOF
}

check 6 infeasible precheck "heat flux" "entry state already exceeds the heat flux limit: 0.3798 MW/m2 at t = 0" \
    "$FAIL/heat-at-entry.ini"
check 6 infeasible precheck "final specific energy" "final state cannot be reached" "$FAIL/unreachable-energy.ini"
check 6 infeasible precheck "flight-path angle" "final flight-path angle >= 89.5 deg" "$FAIL/safety-bounds.ini"
check 5 evaluation-error precheck "load factor" "non-finite load factor (inf) at t = .* of the initial guess" \
    "$FAIL/nan-guess.ini"
check 7 iteration-limit solve "dynamics of flight-path angle" \
    "iteration limit.*largest remaining violation: the dynamics of flight-path angle do not hold on mesh interval" \
    "$FAIL/iteration-limit.ini"
check 6 infeasible solve "dynamics of speed" "Infeasible_Problem_Detected.*largest remaining violation: " \
    "$FAIL/unreachable-range.ini"
check 1 not-converged mesh "mesh error" "mesh refinement stopped (mesh_max_passes reached) after 1 passes" \
    "$FAIL/mesh-not-met.ini"
check 1 recheck-failed recheck "re-flown final state" "re-flown final state at tf = .* worst in altitude" \
    "$SRC/problems/hgv-a1-max-range.ini" --intervals 25

# --quiet keeps the diagnosis (an error) and drops nothing else that matters
set +e
"$BIN" solve "$FAIL/heat-at-entry.ini" --quiet >"$WORK/out" 2>"$WORK/err"
got=$?
set -e
[ "$got" -eq 6 ] && grep -q "heat flux limit" "$WORK/err" && [ ! -s "$WORK/out" ] || fail "--quiet failure"

# bad input still writes nothing and leaves an existing CSV alone (exit 2)
echo keep >"$WORK/keep.csv"
set +e
"$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --mesh-tolerance -1 --csv "$WORK/keep.csv" 2>"$WORK/err"
got=$?
set -e
[ "$got" -eq 2 ] && grep -q "mesh-tolerance" "$WORK/err" && [ "$(cat "$WORK/keep.csv")" = keep ] || fail "bad --mesh-tolerance"

echo "e2e_failures: ok"
