#!/usr/bin/env bash
# End-to-end: the same problem file gives the same outputs, run after run.
#   usage: bash tests/e2e_determinism.sh HGVOPT_BIN SOURCE_DIR
# Runs each command twice in directories of the same layout and compares:
# - `hgvopt solve` summary JSON, with the timing fields removed ("timing",
#   and "time_s" of each "mesh" pass and "coarse_start" stage: wall-clock times), value for value and
#   key order for key order — jansson prints a number the same way every
#   time, so this is the file byte for byte outside those fields — and the
#   trajectory CSV byte for byte; on a plain solve, a refined solve (the
#   Shuttle with its heat limit to 1e-6: three transcriptions, two warm
#   starts) and a failure (the iteration-limit fixture, JSON only);
# - `hgvopt simulate` summary JSON and every case CSV byte for byte.
# OMP_NUM_THREADS=1, as ctest sets it (design.md: it made Ipopt's runs
# deterministic and no slower).
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP
export OMP_NUM_THREADS=1

same_json() { # A B: equal outside the timing fields, in value and order
    python3 - "$1" "$2" <<'EOF' || fail "JSON differs: $1 $2"
import json, sys
from collections import OrderedDict
def load(p):
    d = json.load(open(p), object_pairs_hook=OrderedDict)
    d.pop("timing", None)
    for m in (d.get("mesh") or []) + ((d.get("coarse_start") or {}).get("stages") or []):
        m.pop("time_s", None)
    return json.dumps(d)
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b:
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            print("first difference at", i, a[max(0, i - 80):i + 80], "|", b[max(0, i - 80):i + 80])
            break
    sys.exit(1)
EOF
}

solve_twice() { # NAME EXPECTED_EXIT ARGS...
    local name=$1 code=$2
    shift 2
    for run in 1 2; do
        mkdir -p "$WORK/$run"
        set +e
        "$BIN" solve "$@" --json "$WORK/$run/$name.json" --csv "$WORK/$run/$name.csv" --quiet 2>/dev/null
        local got=$?
        set -e
        [ "$got" -eq "$code" ] || fail "$name run $run: exit $got, expected $code"
    done
    same_json "$WORK/1/$name.json" "$WORK/2/$name.json"
    if [ "$code" -eq 0 ]; then
        cmp -s "$WORK/1/$name.csv" "$WORK/2/$name.csv" || fail "$name: CSV differs"
        [ "$(wc -l <"$WORK/1/$name.csv")" -gt 100 ] || fail "$name: CSV too short"
    fi
}

solve_twice plain 0 "$SRC/problems/hgv-a1-max-range.ini"
solve_twice refined 0 "$SRC/problems/shuttle-max-crossrange-heat.ini" --mesh-tolerance 1e-6
python3 - "$WORK/1/refined.json" <<'EOF' || fail "the refined solve did not refine"
import json, sys
m = json.load(open(sys.argv[1]))["mesh"]
assert len(m) >= 2 and m[-1]["max_error"] <= 1e-6, m
EOF
solve_twice failure 7 "$SRC/tests/data/fail/iteration-limit.ini"

for run in 1 2; do
    (cd "$WORK/$run" && "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --json sim.json --csv sim --quiet) ||
        fail "simulate run $run"
done
cmp -s "$WORK/1/sim.json" "$WORK/2/sim.json" || fail "simulate JSON differs"
n=0
for f in "$WORK"/1/sim/*.csv; do
    cmp -s "$f" "$WORK/2/sim/$(basename "$f")" || fail "simulate CSV $(basename "$f") differs"
    n=$((n + 1))
done
[ "$n" -eq "$(grep -c '^\[case ' "$SRC/problems/hgv-a1-heuristics.ini")" ] || fail "simulate wrote $n CSVs"

echo "e2e_determinism: ok"
