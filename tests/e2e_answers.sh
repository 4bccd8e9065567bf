#!/usr/bin/env bash
# End-to-end values: every bundled solve and simulate against its answer
# file (results/answers/NAME.KIND.json, made by results/answers/generate.sh).
#   usage: bash tests/e2e_answers.sh HGVOPT_BIN SOURCE_DIR
# Each problems/*.ini with [solve] is solved and each other one with
# [case]s simulated, as the answer file says, and the numbers that matter
# (objective, final state and time, peak heat flux, dynamic pressure and
# load factor, per case the stop reason and steps) compared value by value
# to the tolerances tests/answers.py states and justifies (solve: objective
# 1e-6 relative, the rest 1e-5; simulate: 1e-9). Every bundled problem must
# have its answer file, and every answer file its problem.
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
HGV_KEEP_GOING=1
BIN=$1
SRC=$2
cd "$SRC"
export OMP_NUM_THREADS=1
n=0
for p in problems/*.ini; do
    name=$(basename "$p" .ini)
    if grep -q '^\[solve\]' "$p"; then kind=solve
    elif grep -q '^\[case ' "$p"; then kind=simulate
    else continue; fi
    answer=results/answers/$name.$kind.json
    [ -f "$answer" ] || { fail "$p has no answer file $answer"; continue; }
    [ "$(json_get "$answer" problem)" = "$p" ] || fail "$answer is not for $p"
    "$BIN" "$kind" "$p" --json "$HGV_TMP/$name.json" --quiet || { fail "hgvopt $kind $p exited $?"; continue; }
    python3 tests/answers.py compare "$answer" "$HGV_TMP/$name.json" || fail "$p differs from $answer"
    n=$((n + 1))
done
for answer in results/answers/*.json; do
    [ -f "$(json_get "$answer" problem)" ] || fail "$answer: no problem $(json_get "$answer" problem)"
done
[ "$n" -eq 12 ] || fail "$n bundled problems checked, want 12 (10 solves, 2 simulate files)"
if ((failures)); then
    echo "$HGV_NAME: $failures failure(s)" >&2
    exit 1
fi
echo "$HGV_NAME: $n problems, all values within tolerance"
