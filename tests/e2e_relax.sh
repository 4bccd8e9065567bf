#!/usr/bin/env bash
# End-to-end: an infeasible problem names the constraint to relax, in the
# problem file's keys and units (entry.h, "Relaxations"), one fixture per
# kind (tests/data/fail/relax-*.ini): a path limit, a final condition, a
# state bound. For each: exit 6, the relaxation leading the message on
# stderr, and the JSON's diagnosis.relaxations with the key, the value
# needed (SI) within the bracket its fixture's header gives, and the unit.
#   usage: bash tests/e2e_relax.sh HGVOPT_BIN SOURCE_DIR
set -euo pipefail

BIN=$1
SRC=$2
FAIL=$SRC/tests/data/fail
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1

fail() { echo "e2e_relax: FAIL: $*" >&2; exit 1; }

# check PROBLEM KEY PATTERN LO HI: the relaxation of KEY needs a value in [LO, HI] (SI)
check() {
    local problem=$1 key=$2 pattern=$3 lo=$4 hi=$5
    set +e
    "$BIN" solve "$problem" --quiet --json "$WORK/t.json" >"$WORK/out" 2>"$WORK/err"
    local got=$?
    set -e
    [ "$got" -eq 6 ] || { cat "$WORK/err" >&2; fail "$problem: exit $got, expected 6"; }
    grep -q -- "to make it feasible: $pattern" "$WORK/err" || { cat "$WORK/err" >&2; fail "$problem: stderr does not say '$pattern'"; }
    python3 - "$WORK/t.json" "$key" "$lo" "$hi" <<'PY' || fail "$problem: JSON"
import json, sys
doc = json.load(open(sys.argv[1]))
key, lo, hi = sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
r = doc["diagnosis"]["relaxations"]
assert r and r[0]["key"] == key, r
assert lo <= r[0]["value"] <= hi, r[0]
assert r[0]["text"] in doc["diagnosis"]["message"], doc["diagnosis"]
PY
}

# path limit: 7.2 MW/m2 solves (tests/data/firsttime), 4 MW/m2 does not
check "$FAIL/relax-heat-flux.ini" limits.heat_flux "limits.heat_flux must be at least [67]\.[0-9]* MW/m2 (now 4 MW/m2; binding near t = " \
    6.0e6 7.2e6
# final condition: the vehicle, entering at -1 deg, never climbs above its 80 km start
check "$FAIL/relax-final-altitude.ini" final.altitude "final.altitude cannot be above [78][0-9.]* km (now 90 km)" 75e3 80.5e3
# state bound: the speed, bounded by its initial 6000 m/s, grows in the first seconds of a -15 deg dive
check "$FAIL/relax-velocity-bound.ini" bounds.velocity_max "bounds.velocity_max must be at least 60[0-9][0-9] m/s (now 6000 m/s; binding near t = " \
    6000.5 6100
echo "e2e_relax: ok"
