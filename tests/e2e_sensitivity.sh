#!/usr/bin/env bash
# End-to-end test of `hgvopt sensitivity`: usage: e2e_sensitivity.sh HGVOPT_BIN SOURCE_DIR
#  - HGV-A1 max-range at N = 20 with the heat-flux limit lowered to 1.5 MW/m2
#    (so that it is active), two parameters, --check-fd: exit 0, the three
#    files written, one table row per parameter, and in the table the KKT
#    slope of the heat limit equal to the sum of its path multipliers
#    (1e-6 relative: above the table's 12 digits and the 1e-7 that
#    test_sensitivity.c derives for the same identity) and to the
#    extrapolated finite difference (1e-6 relative: its O(h^4) remainder
#    and noise, 1e-7 |dV| in test_sensitivity.c, with a factor 10 for the
#    coarser N = 20);
#  - an unknown parameter, a malformed --set and a --set value without the
#    unit of its dimensional key exit 2 naming what is
#    wrong; a missing problem file exits 3.
# Exits non-zero on any mismatch.
set -u
bin=${1:?usage: e2e_sensitivity.sh HGVOPT_BIN SOURCE_DIR}
src=${2:?usage: e2e_sensitivity.sh HGVOPT_BIN SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
HGV_KEEP_GOING=1 # count failures, report at the end
tmp=$HGV_TMP
problem="$src/problems/hgv-a1-max-range.ini"

# run ARGS...: sets rc, out, err
run() {
    "$bin" sensitivity "$@" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    out=$(cat "$tmp/out")
    err=$(cat "$tmp/err")
}

# column NAME of the table row whose key is KEY
cell() {
    awk -F, -v key="$1" -v col="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
        $1 == key { print $c }' "$tmp/s/sensitivity.csv"
}

# |a - b| <= tol |b|
close_to() {
    awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(d <= t * m && m > 0) }'
}

run "$problem" --intervals 20 --set "limits.heat_flux=1.5 MW/m2" --params limits.heat_flux,vehicle.cd0 --check-fd \
    --out "$tmp/s"
[[ $rc == 0 ]] || fail "sensitivity exit code $rc, want 0 (stderr: $err)"
for f in sensitivity.csv sensitivity.json sensitivity-trajectory.csv; do
    [[ -s $tmp/s/$f ]] || fail "$f not written"
done
if [[ -s $tmp/s/sensitivity.csv ]]; then
    rows=$(($(wc -l <"$tmp/s/sensitivity.csv") - 1))
    [[ $rows == 2 ]] || fail "table has $rows rows, want 2"
    dv=$(cell limits.heat_flux dV_dp)
    ms=$(cell limits.heat_flux multiplier_sum)
    fd=$(cell limits.heat_flux fd_dV_dp_extrapolated)
    close_to "$dv" "$ms" 1e-6 || fail "heat limit: KKT slope $dv, multiplier sum $ms"
    close_to "$dv" "$fd" 1e-6 || fail "heat limit: KKT slope $dv, finite difference $fd"
    awk -v v="$dv" 'BEGIN { exit !(v > 0) }' || fail "heat limit: slope $dv should be > 0 (more range)"
    # 41 collocation points (HS, N = 20) per parameter, plus the header
    lines=$(wc -l <"$tmp/s/sensitivity-trajectory.csv")
    [[ $lines == 83 ]] || fail "trajectory CSV has $lines lines, want 83"
fi
grep -q '"parameters"' "$tmp/s/sensitivity.json" 2>/dev/null || fail "JSON has no parameters"
[[ $out == *"KKT-FD"* ]] || fail "the table does not show the FD check"

run "$problem" --intervals 10 --params vehicle.wings
[[ $rc == 2 ]] || fail "unknown parameter: exit code $rc, want 2"
[[ $err == *vehicle.wings* ]] || fail "unknown parameter: message does not name it: $err"

run "$problem" --set limits.heat_flux
[[ $rc == 2 ]] || fail "malformed --set: exit code $rc, want 2"
[[ $err == *KEY=VALUE* ]] || fail "malformed --set: message: $err"

run "$problem" --intervals 10 --set limits.heat_flux=1.5e6
[[ $rc == 2 ]] || fail "bare --set value of a dimensional key: exit code $rc, want 2"
[[ $err == *limits.heat_flux* && $err == *"needs a unit"* && $err == *MW/m2* ]] ||
    fail "bare --set value: message: $err"

run "$tmp/no-such-file.ini"
[[ $rc == 3 ]] || fail "missing file: exit code $rc, want 3"

if ((failures > 0)); then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "e2e_sensitivity: all checks passed"
