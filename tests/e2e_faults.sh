#!/usr/bin/env bash
# End-to-end: studies and outputs under faults (full disks, kills, damaged
# records, concurrent runs, bad options) lose nothing and hang nothing.
#   usage: bash tests/e2e_faults.sh HGVOPT_BIN SOURCE_DIR
# Sections that need root (a small tmpfs) say so and are skipped without it.
set -euo pipefail

BIN=$1
SRC=$2
WORK=$(mktemp -d)
MNT=""
cleanup() {
    [ -z "$MNT" ] || umount "$MNT" 2>/dev/null || true
    rm -rf "$WORK"
}
trap cleanup EXIT
export OMP_NUM_THREADS=1
P=$SRC/problems/hgv-a1-max-range.ini
VARY='limits.heat_flux=1:4:4 MW/m2'
QUICK=(--intervals 30 --no-recheck --chain 2)

# want N: run item N's section (FAULT_ITEMS="3 4" runs only those; default all)
want() { [ -z "${FAULT_ITEMS:-}" ] || [[ " $FAULT_ITEMS " == *" $1 "* ]]; }
fail() { echo "e2e_faults: FAIL: $*" >&2; exit 1; }
# run CODE CMD...: run CMD (stdout and stderr to $WORK/out, $WORK/err), expect exit CODE
run() {
    local code=$1 got=0
    shift
    "$@" >"$WORK/out" 2>"$WORK/err" || got=$?
    [ "$got" -eq "$code" ] || { cat "$WORK/err" >&2; fail "exit $got, expected $code: $*"; }
}
said() { grep -q -- "$1" "$WORK/err" || { cat "$WORK/err" >&2; fail "stderr does not say '$1'"; }; }
no_tmp() { ! find "$1" -name '*.tmp' | grep -q . || fail "temporary files left in $1: $(find "$1" -name '*.tmp')"; }

# A small tmpfs at $WORK/mnt (root only): 0 when mounted.
mount_small() {
    MNT=$WORK/mnt
    mkdir -p "$MNT"
    if [ "$(id -u)" -ne 0 ] || ! mount -t tmpfs -o size=2m tmpfs "$MNT" 2>/dev/null; then
        MNT=""
        return 1
    fi
}
# Fill the tmpfs until only $1 bytes are free.
fill_to() {
    rm -f "$MNT/filler"
    local free
    free=$(df -B1 --output=avail "$MNT" | tail -1)
    [ "$free" -gt "$1" ] && head -c $((free - $1)) /dev/zero >"$MNT/filler" || true
}

# ---- item 3: figures are written whole or not at all --------------------------------
if ! want 3; then
    :
elif mount_small; then
    run 0 "$BIN" sweep "$P" --vary "$VARY" "${QUICK[@]}" --out "$MNT/sw" --quiet
    cp "$MNT/sw/active.png" "$WORK/active.png"
    fill_to 12000 # the tables fit, a figure (~40 kB) does not
    run 3 "$BIN" sweep "$P" --vary "$VARY" "${QUICK[@]}" --out "$MNT/sw" --quiet
    said "cannot write $MNT/sw/.*png"
    cmp -s "$MNT/sw/active.png" "$WORK/active.png" || fail "the earlier active.png was changed by a failed write"
    no_tmp "$MNT/sw"
    umount "$MNT"
    MNT=""
else
    echo "e2e_faults: skip item 3 (full disk): needs root for a tmpfs mount"
fi

# ---- item 4: a bad --guess on a study is bad input: exit 2, nothing written -----------
for cmd in sweep footprint compare; do
    want 4 || break
    extra=()
    [ $cmd = sweep ] && extra=(--vary "$VARY")
    run 2 "$BIN" $cmd "$P" "${extra[@]}" --guess no-such-law --intervals 20 --out "$WORK/guess-$cmd" --quiet
    said "hgvopt $cmd: --guess takes straight-line or a law"
    [ ! -e "$WORK/guess-$cmd" ] || fail "$cmd with a bad --guess wrote $WORK/guess-$cmd"
done

# ---- item 5: merge --out refuses a directory holding another study ------------------
if want 5; then
    run 0 "$BIN" sweep "$P" --vary 'limits.heat_flux=2:3:2 MW/m2' --intervals 20 --no-recheck --no-plots \
        --out "$WORK/m-a" --quiet
    run 0 "$BIN" sweep "$P" --vary 'limits.heat_flux=5:6:2 MW/m2' --intervals 20 --no-recheck --no-plots \
        --out "$WORK/m-b" --quiet
    (cd "$WORK/m-b" && find . -type f -exec md5sum {} + | sort) >"$WORK/m-b.sum"
    run 2 "$BIN" merge --out "$WORK/m-b" "$WORK/m-a" --no-plots --quiet
    said "$WORK/m-b holds another study"
    (cd "$WORK/m-b" && find . -type f -exec md5sum {} + | sort) | cmp -s - "$WORK/m-b.sum" ||
        fail "merge changed the other study's directory"
    echo '{"not": "a manifest"}' >"$WORK/m-c.json"
    mkdir -p "$WORK/m-c" && cp "$WORK/m-c.json" "$WORK/m-c/study.json"
    run 2 "$BIN" merge --out "$WORK/m-c" "$WORK/m-a" --no-plots --quiet
    said "$WORK/m-c holds a manifest that is not this study's"
    cmp -s "$WORK/m-c/study.json" "$WORK/m-c.json" || fail "merge replaced a foreign study.json"
    run 0 "$BIN" merge --out "$WORK/m-a" "$WORK/m-a" --no-plots --quiet # its own directory: fine
fi

# ---- item 12: a FIFO at a record's path does not block the resume -------------------
if want 12; then
    run 0 "$BIN" sweep "$P" --vary 'limits.heat_flux=2:3:2 MW/m2' --intervals 20 --no-recheck --no-plots \
        --out "$WORK/fifo" --quiet
    rm "$WORK/fifo/points/0001.json"
    mkfifo "$WORK/fifo/points/0001.json"
    run 0 timeout 60 "$BIN" sweep "$P" --vary 'limits.heat_flux=2:3:2 MW/m2' --intervals 20 --no-recheck \
        --no-plots --out "$WORK/fifo"
    said "solved 1, kept 1"
    [ -f "$WORK/fifo/points/0001.json" ] || fail "the FIFO was not replaced by the re-solved record"
    rm "$WORK/fifo/points/0001.json"
    mkfifo "$WORK/fifo/points/0001.json"
    run 1 timeout 60 "$BIN" merge --out "$WORK/fifo-m" "$WORK/fifo" --no-plots # merge: the point is missing
    said "1 of 2 points have no record: 1"
fi

# ---- item 13: a failed simulate names the case, its line and law -------------------
if want 13; then
    sed 's/^scale_height = .*/scale_height = 1 m/' "$SRC/problems/hgv-a1-heuristics.ini" >"$WORK/h1m.ini"
    line=$(grep -n '^\[case skip\]' "$WORK/h1m.ini" | cut -d: -f1)
    run 5 "$BIN" simulate "$WORK/h1m.ini"
    said "$WORK/h1m.ini:$line: case skip: the control law failed or the 3-DOF state became non-finite near t = .* (law skip)"
fi

echo "e2e_faults: ok"
