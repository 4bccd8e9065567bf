#!/usr/bin/env bash
# End-to-end test of `hgvopt check`: usage: e2e_check.sh HGVOPT_BIN SOURCE_DIR
#  - every tests/data/bad/*.ini exits 2, and stderr begins with
#    "hgvopt: FILE:LINE: KEY: " as its first line "; expect: LINE KEY" says
#    (LINE 0: "hgvopt: FILE: KEY: "; KEY "-": no key);
#  - `simulate` rejects every one of them as bad input too (exit 2): check
#    runs the commands' own input checks, so neither is more lenient;
#  - a missing file exits 3; tests/data/good.ini and every problems/*.ini exit 0;
#  - good.ini is valid for every command: simulate exits 0, solve is not
#    rejected as bad input (exit 2) — it solves in ~2 s;
#  - a valid file whose solve the precheck stops (infeasible: exit 6 of
#    solve) passes check (exit 0) with the finding in its paragraph.
# Exits non-zero on any mismatch.
set -u
bin=${1:?usage: e2e_check.sh HGVOPT_BIN SOURCE_DIR}
src=${2:?usage: e2e_check.sh HGVOPT_BIN SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
HGV_KEEP_GOING=1 # count failures, report at the end
tmp=$HGV_TMP

# run FILE...: sets rc, out, err
run() {
    "$bin" check "$@" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    out=$(cat "$tmp/out")
    err=$(cat "$tmp/err")
}

check_bad() {
    local f=$1 header line key want
    header=$(head -n 1 "$f")
    if [[ ! $header =~ ^\;\ expect:\ ([0-9]+)\ (.+)$ ]]; then
        fail "$f: first line must be '; expect: LINE KEY', got '$header'"
        return
    fi
    line=${BASH_REMATCH[1]}
    key=${BASH_REMATCH[2]}
    if [[ $line == 0 ]]; then want="hgvopt: $f: "; else want="hgvopt: $f:$line: "; fi
    [[ $key != - ]] && want+="$key: "
    run "$f"
    [[ $rc == 2 ]] || fail "$f: exit code $rc, want 2 (stderr: $err)"
    [[ $err == "$want"* ]] || fail "$f: stderr '$err' does not begin with '$want'"
    [[ -z $out ]] || fail "$f: unexpected stdout '$out'"
    [[ $(printf '%s\n' "$err" | wc -l) == 1 ]] || fail "$f: want one line on stderr, got '$err'"
    "$bin" simulate --quiet "$f" >/dev/null 2>&1
    local src_rc=$?
    [[ $src_rc == 2 ]] || fail "$f: check rejects it, but simulate exits $src_rc, want 2"
}

nbad=0
for f in "$src"/tests/data/bad/*.ini; do
    [[ -e $f ]] || continue
    check_bad "$f"
    nbad=$((nbad + 1))
done
((nbad >= 20)) || fail "only $nbad bad-input fixtures found under $src/tests/data/bad"

# a file that cannot be opened: exit 3, the message names it
missing="$tmp/no-such-problem.ini"
run "$missing"
[[ $rc == 3 ]] || fail "missing file: exit code $rc, want 3"
[[ $err == "hgvopt: $missing: "* ]] || fail "missing file: stderr '$err'"

# valid files: exit 0, a paragraph on stdout, nothing on stderr
for f in "$src"/tests/data/good.ini "$src"/problems/*.ini; do
    [[ -e $f ]] || continue
    run "$f"
    [[ $rc == 0 ]] || fail "$f: exit code $rc, want 0 (stderr: $err)"
    [[ $out == "$f: valid."* ]] || fail "$f: stdout '$out'"
    [[ -z $err ]] || fail "$f: unexpected stderr '$err'"
done

# good.ini runs: every command accepts it
"$bin" simulate --quiet "$src/tests/data/good.ini" >"$tmp/out" 2>&1
rc=$?
[[ $rc == 0 ]] || fail "simulate good.ini: exit $rc, want 0 ($(cat "$tmp/out"))"
"$bin" solve --quiet "$src/tests/data/good.ini" >"$tmp/out" 2>&1
rc=$?
[[ $rc != 2 ]] || fail "solve good.ini: exit 2 (bad input): $(cat "$tmp/out")"

# a valid but infeasible solve: check accepts it and says why solve would stop
# (Sutton-Graves q = k sqrt(rho / R_n) V^3 at 80 km, 6500 m/s is ~0.38 MW/m2,
# far above 1 kW/m2 for every C_L)
sed 's|^heat_flux = .*|heat_flux = 1 kW/m2|' "$src/tests/data/good.ini" >"$tmp/infeasible.ini"
run "$tmp/infeasible.ini"
[[ $rc == 0 ]] || fail "infeasible.ini: check exit $rc, want 0 ($err)"
[[ ${out//$'\n'/ } == *"would stop before Ipopt runs (the problem is infeasible)"* ]] ||
    fail "infeasible.ini: no precheck finding in '$out'"
"$bin" solve --quiet "$tmp/infeasible.ini" >/dev/null 2>&1
rc=$?
[[ $rc == 6 ]] || fail "infeasible.ini: solve exit $rc, want 6"

# several files: every one is reported, the first failure's code is returned
run "$src/tests/data/good.ini" "$missing" "$src/tests/data/bad/nonpositive_mass.ini"
[[ $rc == 3 ]] || fail "good+missing+bad: exit code $rc, want 3"
[[ $(printf '%s\n' "$err" | wc -l) == 2 ]] || fail "good+missing+bad: want two errors, got '$err'"

# usage
"$bin" check --help >"$tmp/out" 2>&1
rc=$?
[[ $rc == 0 ]] && grep -q '^usage: hgvopt check' "$tmp/out" || fail "check --help: exit $rc, '$(cat "$tmp/out")'"
"$bin" check >"$tmp/out" 2>&1
rc=$?
[[ $rc == 2 ]] || fail "check without a file: exit $rc, want 2"
"$bin" check --bogus "$src/tests/data/good.ini" >"$tmp/out" 2>&1
rc=$?
[[ $rc == 2 ]] || fail "check --bogus: exit $rc, want 2"

if ((failures)); then
    echo "e2e_check: $failures failure(s)" >&2
    exit 1
fi
echo "e2e_check: $nbad bad-input fixtures, all checks passed"
