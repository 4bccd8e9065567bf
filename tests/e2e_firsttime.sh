#!/usr/bin/env bash
# End-to-end: problems written from problems/README.md alone, with no solver
# settings (tests/data/firsttime/*.ini), solve and pass the RK4 recheck by
# default (entry.h, "Recovery"). cavh-max-range.ini fails its recheck on the
# default N = 100 (the re-flown dynamic pressure 2.3 % over its limit) and
# passes on N = 200: the summary and the JSON's "recovery" say so. With
# --intervals given, the same problem is left as it is (exit 1).
# cavh-min-time.ini passes on no mesh (its bank swings between the points
# on the limit arcs) and passes once the defaults add the control-rate
# penalty: the recovery says so and the JSON reports the penalty apart.
#   usage: bash tests/e2e_firsttime.sh HGVOPT_BIN SOURCE_DIR
set -euo pipefail

BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1

fail() { echo "e2e_firsttime: FAIL: $*" >&2; exit 1; }

for f in "$SRC"/tests/data/firsttime/*.ini; do
    name=$(basename "$f" .ini)
    "$BIN" solve "$f" --json "$WORK/$name.json" --csv "$WORK/$name.csv" >"$WORK/$name.out" 2>"$WORK/err" ||
        { cat "$WORK/err" >&2; fail "$f: did not solve and pass the recheck by default"; }
    python3 - "$WORK/$name.json" <<'PY' || fail "$f: JSON"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["status"] == "ok", doc["status"]
assert doc["recheck"]["passed"], doc["recheck"]
PY
done

grep -q "defaults   recheck failed on N = 100; refined to N = 200; recheck passed" "$WORK/cavh-max-range.out" ||
    { cat "$WORK/cavh-max-range.out" >&2; fail "cavh-max-range: the summary does not say what the defaults did"; }
python3 - "$WORK/cavh-max-range.json" <<'PY' || fail "cavh-max-range: JSON recovery"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["intervals"] == 200, doc["intervals"]
assert doc["recovery"].endswith("recheck passed"), doc["recovery"]
PY

grep -q "defaults   .*; added a control-rate penalty (control_rate_weight = 1e-05);.*; recheck passed" \
    "$WORK/cavh-min-time.out" ||
    { cat "$WORK/cavh-min-time.out" >&2; fail "cavh-min-time: the summary does not say that the defaults added the penalty"; }
python3 - "$WORK/cavh-min-time.json" <<'PY' || fail "cavh-min-time: JSON penalty"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["control_rate_penalty"] > 0, doc["control_rate_penalty"]
# the objective excludes the penalty: tf itself
assert abs(doc["objective_value"] - doc["final"]["time_s"]) <= 1e-9 * doc["final"]["time_s"], doc["objective_value"]
PY

set +e
p=$SRC/tests/data/firsttime/cavh-max-range.ini
"$BIN" solve "$p" --intervals 100 --quiet >/dev/null 2>"$WORK/err"
got=$?
set -e
[ "$got" -eq 1 ] && grep -q "dynamic pressure" "$WORK/err" || { cat "$WORK/err" >&2; fail "--intervals 100: exit $got, expected 1"; }
echo "e2e_firsttime: ok"
