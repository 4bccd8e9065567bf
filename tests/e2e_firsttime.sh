#!/usr/bin/env bash
# End-to-end: problems written from problems/README.md alone, with no solver
# settings (tests/data/firsttime/*.ini), solve and pass the RK4 recheck by
# default (entry.h, "Recovery"). cavh-max-range.ini fails its recheck on the
# default N = 100 (the re-flown dynamic pressure 2.3 % over its limit) and
# passes on N = 200: the summary and the JSON's "recovery" say so. With
# --intervals given, the same problem is left as it is (exit 1).
#   usage: bash tests/e2e_firsttime.sh HGVOPT_BIN SOURCE_DIR
set -euo pipefail

BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1

fail() { echo "e2e_firsttime: FAIL: $*" >&2; exit 1; }

for f in "$SRC"/tests/data/firsttime/*.ini; do
    "$BIN" solve "$f" --json "$WORK/t.json" --csv "$WORK/t.csv" >"$WORK/out" 2>"$WORK/err" ||
        { cat "$WORK/err" >&2; fail "$f: did not solve and pass the recheck by default"; }
    python3 - "$WORK/t.json" <<'PY' || fail "$f: JSON"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["status"] == "ok", doc["status"]
assert doc["recheck"]["passed"], doc["recheck"]
PY
done

p=$SRC/tests/data/firsttime/cavh-max-range.ini
"$BIN" solve "$p" --json "$WORK/t.json" >"$WORK/out" 2>/dev/null || fail "cavh-max-range: exit $?"
grep -q "defaults   recheck failed on N = 100; refined to N = 200; recheck passed" "$WORK/out" ||
    { cat "$WORK/out" >&2; fail "cavh-max-range: the summary does not say what the defaults did"; }
python3 - "$WORK/t.json" <<'PY' || fail "cavh-max-range: JSON recovery"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["intervals"] == 200, doc["intervals"]
assert doc["recovery"].endswith("recheck passed"), doc["recovery"]
PY

set +e
"$BIN" solve "$p" --intervals 100 --quiet >/dev/null 2>"$WORK/err"
got=$?
set -e
[ "$got" -eq 1 ] && grep -q "dynamic pressure" "$WORK/err" || { cat "$WORK/err" >&2; fail "--intervals 100: exit $got, expected 1"; }
echo "e2e_firsttime: ok"
