#!/usr/bin/env bash
# End-to-end: results/claims.md (the source paper's claims, checked) cannot
# go stale.
#   usage: bash tests/e2e_claims.sh HGVOPT_BIN SOURCE_DIR
# Checks: (1) the committed report is exactly what the committed numbers
# (results/claims/claims.json) render to; (2) every command of the report
# but the footprint study, rerun now with this build, gives the committed
# numbers at tools/claims.py's tolerances (1e-9 relative for simulations and
# gas properties, 1e-5 for optima); (3) hgvopt gas rejects a bad grid with
# exit 2. About 15 s.
set -euo pipefail

BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "e2e_claims: FAIL: $*" >&2; exit 1; }
cd "$SRC"

python3 tools/claims.py --render-only --out results/claims --report "$WORK/claims.md" >/dev/null ||
    fail "render of results/claims/claims.json"
cmp -s "$WORK/claims.md" results/claims.md ||
    fail "results/claims.md is not what results/claims/claims.json renders to: rerun python3 tools/claims.py"

python3 tools/claims.py --hgvopt "$BIN" --quick --out "$WORK/claims" --check results/claims/claims.json ||
    fail "fresh runs differ from results/claims/claims.json: rerun python3 tools/claims.py and review the diff"

set +e
"$BIN" gas problems/paper-reference.ini --altitude '80:20' > "$WORK/out" 2> "$WORK/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "gas --altitude '80:20' exited $rc, expected 2"
grep -q -- "--altitude" "$WORK/err" || fail "gas: the message does not name --altitude"
echo "e2e_claims: ok"
