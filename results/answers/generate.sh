#!/usr/bin/env bash
# Writes the answer files of results/answers/: for every bundled problem
# with a [solve] section NAME.solve.json (hgvopt solve), for every other
# one with [case] sections NAME.simulate.json (hgvopt simulate), each the
# numbers that matter of the command's summary JSON (tests/answers.py
# extract). tests/e2e_answers.sh reruns them and compares value by value.
#   usage: bash results/answers/generate.sh [HGVOPT_BIN]   (default build/hgvopt)
# Rerun it, and review the diff, only when a change of results is intended.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/hgvopt}
out=results/answers
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
for p in problems/*.ini; do
    name=$(basename "$p" .ini)
    if grep -q '^\[solve\]' "$p"; then kind=solve
    elif grep -q '^\[case ' "$p"; then kind=simulate
    else continue; fi
    "$bin" "$kind" "$p" --json "$tmp/$name.json" --quiet
    python3 tests/answers.py extract "$kind" "$p" "$tmp/$name.json" >"$out/$name.$kind.json"
    echo "wrote $out/$name.$kind.json"
done
