#!/usr/bin/env bash
# End-to-end test of hostile input that a '; expect:' fixture cannot hold:
# usage: e2e_hostile.sh HGVOPT_BIN SOURCE_DIR
#  - an empty file, /dev/null, a directory, a 10 MB file, a 900 kB line,
#    a deep stack of sections: `hgvopt check` and `hgvopt simulate` exit 2
#    with one line on stderr naming the file, within 20 s;
#  - every bad fixture (tests/data/bad) also makes `simulate` (and `solve`,
#    when the command exists) exit 2 with one line: every command reads
#    problems through the same parser;
#  - every fuzz seed (tests/fuzz/corpus) makes `check` exit 0 or 2, never
#    crash (exit >= 128) nor hang.
# Exits non-zero on any mismatch.
set -u
bin=${1:?usage: e2e_hostile.sh HGVOPT_BIN SOURCE_DIR}
src=${2:?usage: e2e_hostile.sh HGVOPT_BIN SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
HGV_KEEP_GOING=1 # count failures, report at the end
tmp=$HGV_TMP
limit=20 # seconds: parsing any of these takes milliseconds

# run COMMAND FILE: sets rc and err (stdout is discarded)
run() {
    timeout "$limit" "$bin" "$1" "$2" >/dev/null 2>"$tmp/err"
    rc=$?
    err=$(head -c 2000 "$tmp/err")
}

# expect_bad COMMAND FILE PREFIX: exit 2, one line on stderr starting with
# "hgvopt: FILE" (check) or "hgvopt COMMAND: FILE" (the others) then PREFIX
expect_bad() {
    local cmd=$1 f=$2 prefix=$3 who="hgvopt"
    [[ $cmd != check ]] && who="hgvopt $cmd"
    run "$cmd" "$f"
    ((rc == 124)) && { fail "$cmd $f: no answer within $limit s"; return; }
    ((rc == 2)) || fail "$cmd $f: exit code $rc, want 2 (stderr: $err)"
    [[ $err == "$who: $f"*"$prefix"* ]] || fail "$cmd $f: stderr '$err' does not begin '$who: $f' / contain '$prefix'"
    [[ $(printf '%s\n' "$err" | wc -l) == 1 ]] || fail "$cmd $f: want one line on stderr, got '$err'"
}

commands=(check simulate)
"$bin" solve --help >/dev/null 2>&1 && commands+=(solve)

# ---- files no fixture can be --------------------------------------------
: >"$tmp/empty.ini"
mkdir "$tmp/directory.ini"
head -c $((10 * 1024 * 1024)) /dev/zero | tr '\0' 'x' >"$tmp/ten-megabytes.ini" # one 10 MB line
{ printf '[problem]\nname = '; head -c $((900 * 1024)) /dev/zero | tr '\0' 'n'; printf '\n'; } >"$tmp/long-line.ini"
for ((i = 0; i < 20000; i++)); do printf '[limits]\n'; done >"$tmp/many-sections.ini"
for cmd in "${commands[@]}"; do
    expect_bad "$cmd" "$tmp/empty.ini" ": no [section] and no key = value"
    expect_bad "$cmd" /dev/null ": no [section] and no key = value"
    expect_bad "$cmd" "$tmp/directory.ini" ": is a directory"
    expect_bad "$cmd" "$tmp/ten-megabytes.ini" ": larger than 1048576 bytes"
    expect_bad "$cmd" "$tmp/long-line.ini" ":2: line too long"
    expect_bad "$cmd" "$tmp/many-sections.ini" ":2: limits: section [limits] appears twice"
done

# ---- the bad fixtures through every command ------------------------------
nbad=0
for f in "$src"/tests/data/bad/*.ini; do
    for cmd in "${commands[@]}"; do
        [[ $cmd == check ]] && continue # e2e_check checks those in detail
        expect_bad "$cmd" "$f" ""
    done
    nbad=$((nbad + 1))
done
((nbad >= 45)) || fail "only $nbad bad-input fixtures under $src/tests/data/bad"

# ---- every fuzz seed: a verdict, never a crash ----------------------------
nseed=0
for f in "$src"/tests/fuzz/corpus/*; do
    [[ -f $f ]] || continue
    run check "$f"
    ((rc == 0 || rc == 2)) || fail "check $f: exit code $rc, want 0 or 2 (stderr: $err)"
    nseed=$((nseed + 1))
done
((nseed >= 50)) || fail "only $nseed fuzz seeds under $src/tests/fuzz/corpus"

if ((failures)); then
    echo "e2e_hostile: $failures failure(s)" >&2
    exit 1
fi
echo "e2e_hostile: ${#commands[@]} commands, $nbad fixtures, $nseed fuzz seeds, all checks passed"
