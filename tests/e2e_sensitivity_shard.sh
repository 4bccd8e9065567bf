#!/usr/bin/env bash
# End-to-end test of the re-solve points of `hgvopt sensitivity` (-j N,
# --shard K/N, resume): usage: e2e_sensitivity_shard.sh HGVOPT_BIN SOURCE_DIR
# HGV-A1 max-range at N = 20, three parameters, --check-fd and --resolve:
# 3 x (4 FD + 2 +-20 %) = 18 re-solve points, each its own chain re-solved
# warm from the base optimum, so its result cannot depend on the process
# or the machine that ran it. Checked:
#  1. -j 1, -j 2, three shards into one DIR then an assembling run, and two
#     shards in their own DIRs whose records are copied into a third: the
#     table (sensitivity.csv without its time_s column) is byte-identical
#     (exact: the same computation from the same start, OMP_NUM_THREADS=1);
#  2. a shard run writes its records and no table; the assembling run
#     re-solves nothing (kept 18);
#  3. an interrupted run (HGVOPT_STOP_AFTER=7) exits 1 with 7 records and
#     no table; the rerun solves the other 11, keeps the 7 byte for byte
#     and gives the same table;
#  4. a DIR of other settings (--fd-step) is refused (exit 2), and -j
#     without --out is a usage error (exit 2).
set -u
bin=${1:?usage: e2e_sensitivity_shard.sh HGVOPT_BIN SOURCE_DIR}
src=${2:?usage: e2e_sensitivity_shard.sh HGVOPT_BIN SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
HGV_KEEP_GOING=1 # count failures, report at the end
tmp=$HGV_TMP
export OMP_NUM_THREADS=1
args=("$src/problems/hgv-a1-max-range.ini" --intervals 20
    --params vehicle.cd0,vehicle.mass,atmosphere.scale_height --check-fd --resolve)

# sens DIR [ARGS...]: sets rc and err
sens() {
    local dir=$1
    shift
    "$bin" sensitivity "${args[@]}" --quiet --out "$dir" "$@" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    err=$(cat "$tmp/err")
}

# The table without its timing column.
table() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "time_s") t = i }
        { s = ""; for (i = 1; i <= NF; i++) if (i != t) s = s (s == "" ? "" : ",") $i; print s }' "$1/sensitivity.csv"
}

records() { ls "$1/points" 2>/dev/null | grep -c '\.json$'; }

same_table() {
    [[ -s $2/sensitivity.csv ]] || { fail "$3: no table"; return; }
    cmp -s <(table "$1") <(table "$2") || fail "$3: table differs from -j 1's"
}

sens "$tmp/j1" -j 1
[[ $rc == 0 ]] || fail "-j 1: exit $rc ($err)"
[[ $(records "$tmp/j1") == 18 ]] || fail "-j 1: $(records "$tmp/j1") records, want 18"
rows=$(($(wc -l <"$tmp/j1/sensitivity.csv") - 1))
[[ $rows == 3 ]] || fail "-j 1: $rows table rows, want 3"
fd=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "fd_dV_dp_extrapolated") c = i; next }
    $1 == "vehicle.cd0" { print $c }' "$tmp/j1/sensitivity.csv")
[[ -n $fd ]] || fail "-j 1: no FD slope for vehicle.cd0"

sens "$tmp/j2" -j 2
[[ $rc == 0 ]] || fail "-j 2: exit $rc ($err)"
same_table "$tmp/j1" "$tmp/j2" "-j 2"

for k in 1 2 3; do
    sens "$tmp/sh" --shard "$k/3"
    [[ $rc == 0 ]] || fail "shard $k/3: exit $rc ($err)"
done
[[ -e $tmp/sh/sensitivity.csv ]] && fail "a shard run wrote the table"
[[ $(records "$tmp/sh") == 18 ]] || fail "3 shards: $(records "$tmp/sh") records, want 18"
"$bin" sensitivity "${args[@]}" --out "$tmp/sh" >/dev/null 2>"$tmp/err"
rc=$?
[[ $rc == 0 ]] || fail "assembly: exit $rc"
grep -q "solved 0, kept 18" "$tmp/err" || fail "assembly re-solved points: $(cat "$tmp/err")"
same_table "$tmp/j1" "$tmp/sh" "3 shards + assembly"

# two machines: shard DIRs of their own, records gathered into one DIR
sens "$tmp/m1" --shard 1/2
sens "$tmp/m2" --shard 2/2
mkdir -p "$tmp/m/points"
cp "$tmp"/m1/points/*.json "$tmp"/m2/points/*.json "$tmp/m/points/" 2>/dev/null
"$bin" sensitivity "${args[@]}" --out "$tmp/m" >/dev/null 2>"$tmp/err"
grep -q "solved 0, kept 18" "$tmp/err" || fail "gathered shards re-solved points: $(cat "$tmp/err")"
same_table "$tmp/j1" "$tmp/m" "2 shard DIRs gathered"

HGVOPT_STOP_AFTER=7 "$bin" sensitivity "${args[@]}" --quiet --out "$tmp/r" >/dev/null 2>&1
rc=$?
[[ $rc == 1 ]] || fail "interrupted run: exit $rc, want 1"
[[ $(records "$tmp/r") == 7 ]] || fail "interrupted run: $(records "$tmp/r") records, want 7"
[[ -e $tmp/r/sensitivity.csv ]] && fail "interrupted run wrote the table"
cp -r "$tmp/r/points" "$tmp/r-before"
"$bin" sensitivity "${args[@]}" --out "$tmp/r" >/dev/null 2>"$tmp/err"
rc=$?
[[ $rc == 0 ]] || fail "resumed run: exit $rc"
grep -q "solved 11, kept 7" "$tmp/err" || fail "resume did not keep the 7 points: $(cat "$tmp/err")"
for f in "$tmp"/r-before/*.json; do
    cmp -s "$f" "$tmp/r/points/${f##*/}" || fail "resume rewrote ${f##*/}"
done
same_table "$tmp/j1" "$tmp/r" "interrupted + resumed"

sens "$tmp/j1" --fd-step 2e-3
[[ $rc == 2 ]] || fail "other settings in a used DIR: exit $rc, want 2"
[[ $err == *"another study"* ]] || fail "other settings: message: $err"

"$bin" sensitivity "${args[@]}" -j 2 >/dev/null 2>"$tmp/err"
rc=$?
[[ $rc == 2 ]] || fail "-j without --out: exit $rc, want 2"

if ((failures > 0)); then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "e2e_sensitivity_shard: all checks passed"
