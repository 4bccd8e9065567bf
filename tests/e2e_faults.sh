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
# AddressSanitizer reserves terabytes of address space at start-up, so an
# address-space limit (ulimit -v) cannot be tested on such a build.
ASAN=0
case "$(ldd "$BIN" 2>/dev/null || true)" in
*libasan*)
    ASAN=1
    echo "e2e_faults: the ulimit -v cases are skipped: $BIN is built with AddressSanitizer"
    ;;
esac

# want N: run item N's section (FAULT_ITEMS="3 4" runs only those; default all)
want() { [ -z "${FAULT_ITEMS:-}" ] || [[ " $FAULT_ITEMS " == *" $1 "* ]]; }
# table.csv without the last two (timing) columns
untimed() { awk -F, -v OFS=, '{NF -= 2; print}' "$1"; }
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
    said "hgvopt $cmd: --guess takes straight-line, a law"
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

# ---- item 9: command-line numbers follow the problem-file rules ---------------------
if want 9; then
    for bad in "--mesh-tolerance 1e-400" "--mesh-tolerance 1e-320" "--mesh-tolerance 0x1p-20" \
        "--intervals 0x20" "--intervals  30" "--intervals 1e2" "--coarse 2.0"; do
        opt=${bad%% *} val=${bad#* }
        run 2 "$BIN" solve "$P" "$opt" "$val" --json "$WORK/n.json" --quiet
        said "hgvopt solve: $opt takes .*'$val'"
        [ ! -e "$WORK/n.json" ] || fail "$bad: wrote the JSON"
    done
    # the file form of the same value gives the same verdict: one parser
    sed 's/^\[solve\]/[solve]\nmesh_tolerance = 1e-400/' "$P" >"$WORK/tol.ini"
    run 2 "$BIN" check "$WORK/tol.ini"
    said "outside the range of a double"
    run 2 "$BIN" sweep "$P" --vary "$VARY" --intervals 0x20 --out "$WORK/n-sweep" --quiet
    said "--intervals takes an integer in decimal digits"
    run 2 "$BIN" sweep "$P" --vary "$VARY" -j 0x2 --out "$WORK/n-sweep" --quiet
    said "-j takes an integer from 1 to 64, not '0x2'"
    [ ! -e "$WORK/n-sweep" ] || fail "a bad number wrote $WORK/n-sweep"
fi

# ---- item 10: --vary messages name the option and what is wrong ----------------------
if want 10; then
    for v in 'limits.heat_flux=1:4:1e7 MW/m2' 'limits.heat_flux=1:4:2.5 MW/m2'; do
        run 2 "$BIN" sweep "$P" --vary "$v" --out "$WORK/v" --quiet
        said "hgvopt sweep: --vary '$v': STEPS must be a whole number"
    done
    run 2 "$BIN" sweep "$P" --vary 'limits.heat_flux=1:x:3 MW/m2' --out "$WORK/v" --quiet
    said "hgvopt sweep: --vary 'limits.heat_flux=1:x:3 MW/m2': TO: expected a heat flux"
    run 2 "$BIN" sweep "$P" --vary 'limits.heat_flux=1:4:3 km' --out "$WORK/v" --quiet
    said "--vary 'limits.heat_flux=1:4:3 km': FROM: expected a heat flux .*got 'km', which is a length"
    run 2 "$BIN" sweep "$P" --vary 'limits.nope=1:4:3' --out "$WORK/v" --quiet
    said "--vary 'limits.nope=1:4:3': 'limits.nope' is not a numeric problem key"
    ! grep -q "$(basename "$P")" "$WORK/err" || fail "--vary message blames the problem file"
    [ ! -e "$WORK/v" ] || fail "a bad --vary wrote $WORK/v"
fi

# ---- item 6: after a failure no earlier result stays at the paths named --------------
if want 6; then
    # a --json that cannot be written is refused before the solve (exit 3, README "Commands"),
    # and the old CSV at the other path goes anyway
    echo "stale trajectory" >"$WORK/s6.csv"
    run 3 "$BIN" solve "$SRC/tests/data/fail/heat-at-entry.ini" --json "$WORK/no-such-dir/s6.json" \
        --csv "$WORK/s6.csv" --quiet
    said "--json $WORK/no-such-dir/s6.json: cannot write .*(nothing was computed)"
    [ ! -e "$WORK/s6.csv" ] || fail "a solve with an unwritable --json left the old CSV"
    # out of memory (exit 4) after a good run at the same paths: both earlier files go
    run 0 "$BIN" solve "$P" --intervals 100 --json "$WORK/s6.json" --csv "$WORK/s6.csv" --quiet
    [ -s "$WORK/s6.json" ] && [ -s "$WORK/s6.csv" ] || fail "the good run wrote no JSON / CSV"
    if [ "$ASAN" -eq 0 ]; then
        code=0
        (ulimit -v 300000 && exec "$BIN" solve "$P" --intervals 20000 --json "$WORK/s6.json" --csv "$WORK/s6.csv" \
            --quiet) 2>"$WORK/err" || code=$?
        [ "$code" -eq 4 ] || { cat "$WORK/err" >&2; fail "out of memory: exit $code, expected 4"; }
        [ ! -e "$WORK/s6.json" ] || fail "exit 4 left the earlier JSON (status ok)"
        [ ! -e "$WORK/s6.csv" ] || fail "exit 4 left the earlier CSV"
    fi
    # a CSV that cannot be written: refused first, and no JSON claiming success is left
    run 0 "$BIN" solve "$P" --intervals 100 --json "$WORK/s6.json" --quiet
    run 3 "$BIN" solve "$P" --intervals 100 --json "$WORK/s6.json" --csv "$WORK/no-such-dir/s6.csv" --quiet
    [ ! -e "$WORK/s6.json" ] || fail "a refused CSV path left the JSON"
    # a CSV write that fails after the solve (a full disk; root: tmpfs): nothing of either run stays
    if mount_small; then
        run 0 "$BIN" solve "$P" --intervals 100 --json "$MNT/s6.json" --csv "$MNT/s6.csv" --quiet
        fill_to 20000 # the JSON (3 kB) fits, the CSV (60 kB) does not
        run 3 "$BIN" solve "$P" --intervals 100 --json "$MNT/s6.json" --csv "$MNT/s6.csv" --quiet
        said "cannot write $MNT/s6.csv"
        [ ! -e "$MNT/s6.json" ] && [ ! -e "$MNT/s6.csv" ] || fail "a CSV write failing on a full disk left a result"
        no_tmp "$MNT"
        umount "$MNT"
        MNT=""
    else
        echo "e2e_faults: skip item 6's full disk: needs root for a tmpfs mount"
    fi
    # a device at the paths is written in place and never removed or replaced (root: mknod)
    if [ "$(id -u)" -eq 0 ] && mknod "$WORK/null" c 1 3 2>/dev/null; then
        run 0 "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --json "$WORK/null" --quiet
        run 6 "$BIN" solve "$SRC/tests/data/fail/heat-at-entry.ini" --json "$WORK/null" --csv "$WORK/null" --quiet
        [ -c "$WORK/null" ] || fail "an output path that is a device was replaced or removed"
    fi
fi

# ---- item 8: two runs of the same points in one directory: the second refuses --------
if want 8; then
    V8="limits.heat_flux=2:6:8 MW/m2" # every point solved
    VL="limits.heat_flux=2:6:12 MW/m2" # a run long enough for the second to meet it
    "$BIN" sweep "$P" --vary "$VL" --intervals 60 --no-recheck --no-plots --solve-every-point --out "$WORK/lk" 2>"$WORK/lk1.err" >/dev/null &
    pid=$!
    for _ in $(seq 600); do grep -q "\[1/12\]" "$WORK/lk1.err" && break; sleep 0.1; done
    kill -0 $pid 2>/dev/null || fail "the first run ended before the second started (make it longer)"
    run 2 "$BIN" sweep "$P" --vary "$VL" --intervals 60 --no-recheck --no-plots --solve-every-point --out "$WORK/lk" --quiet
    said "$WORK/lk is in use: another hgvopt run (pid $pid) is working on these points"
    code=0
    wait $pid || code=$?
    [ $code -eq 0 ] || { cat "$WORK/lk1.err" >&2; fail "the first run: exit $code"; }
    # a run killed with -9 leaves no lock behind
    rm -rf "$WORK/lk"
    "$BIN" sweep "$P" --vary "$V8" --intervals 60 --no-recheck --no-plots --solve-every-point --out "$WORK/lk" 2>"$WORK/lk1.err" >/dev/null &
    pid=$!
    for _ in $(seq 600); do grep -q "\[1/8\]" "$WORK/lk1.err" && break; sleep 0.1; done
    kill -9 $pid
    wait $pid 2>/dev/null || true
    run 0 "$BIN" sweep "$P" --vary "$V8" --intervals 60 --no-recheck --no-plots --solve-every-point --out "$WORK/lk" --quiet
    # disjoint shards may still share the directory
    run 0 "$BIN" sweep "$P" --vary "$V8" --intervals 60 --no-recheck --no-plots --solve-every-point --shard 1/2 --out "$WORK/lk" --quiet
fi

# ---- item 11: leftovers are cleaned, a record must prove it is whole ----------------
if want 11; then
    run 0 "$BIN" sweep "$P" --vary "$VARY" "${QUICK[@]}" --no-plots --out "$WORK/tr" --quiet
    untimed "$WORK/tr/table.csv" >"$WORK/tr.ref"
    dead=$(sh -c 'echo $$') # a process that has ended
    echo partial >"$WORK/tr/points/0001.json.$dead.tmp"
    echo partial >"$WORK/tr/table.csv.$dead.tmp"
    echo live >"$WORK/tr/points/0003.json.$$.tmp" # this shell is alive: another process's write in flight
    python3 - "$WORK/tr/points" <<'PY'
import json, sys
d = sys.argv[1]
r = json.load(open(d + "/0000.json"))
json.dump({"index": r["index"], "hash": r["hash"]}, open(d + "/0000.json", "w"))  # only index and hash
r = json.load(open(d + "/0002.json"))
r["objective_value"] *= 1.01  # an edited objective
json.dump(r, open(d + "/0002.json", "w"), indent=2)
PY
    run 0 "$BIN" sweep "$P" --vary "$VARY" "${QUICK[@]}" --no-plots --out "$WORK/tr"
    said "solved 2, kept 2"
    untimed "$WORK/tr/table.csv" | cmp -s - "$WORK/tr.ref" || fail "the redone records differ from the originals"
    [ ! -e "$WORK/tr/points/0001.json.$dead.tmp" ] && [ ! -e "$WORK/tr/table.csv.$dead.tmp" ] ||
        fail "a killed run's temporaries survived the rerun"
    [ -e "$WORK/tr/points/0003.json.$$.tmp" ] || fail "a live process's temporary was removed"
    rm "$WORK/tr/points/0003.json.$$.tmp"
fi

# ---- item 1: a repaired chain point starts from its chain predecessor ----------------
if want 1; then
    V1='limits.heat_flux=2:5:6 MW/m2'
    C1=(--intervals 30 --no-recheck --chain 3 --no-plots --solve-every-point) # each point solved, from its predecessor
    run 0 "$BIN" sweep "$P" --vary "$V1" "${C1[@]}" --out "$WORK/ch" --quiet
    untimed "$WORK/ch/table.csv" >"$WORK/ch.ref"
    ! ls "$WORK/ch/points/"*.warm >/dev/null 2>&1 || fail "a finished chain kept its warm files"
    rm "$WORK/ch/points/0001.json"                                 # deleted: 2nd of chain 0
    head -c 200 "$WORK/ch/points/0005.json" >"$WORK/ch/points/0005.x" # truncated: 3rd of chain 1
    mv "$WORK/ch/points/0005.x" "$WORK/ch/points/0005.json"
    run 0 "$BIN" sweep "$P" --vary "$V1" "${C1[@]}" --out "$WORK/ch"
    said "solved 2, kept 4"
    untimed "$WORK/ch/table.csv" | cmp -s - "$WORK/ch.ref" ||
        { diff <(untimed "$WORK/ch/table.csv") "$WORK/ch.ref" >&2; fail "the repaired table differs from the uninterrupted one"; }
    python3 -c 'import json,sys; r=[json.load(open(sys.argv[1]+"/%04d.json" % i))["warm_from"] for i in (1, 5)]; assert r == [0, 4], r' \
        "$WORK/ch/points" || fail "repaired points do not start from their predecessors"
fi

# ---- item 2: a solve under a memory limit ends with exit 4, in bounded time ----------
if want 2 && [ "$ASAN" -eq 0 ]; then
    for lim in 150000 200000 250000; do # kB of address space: where the BLAS used to spin
        code=0
        (ulimit -v $lim && exec timeout 60 "$BIN" solve "$SRC/problems/shuttle-max-crossrange.ini" --intervals 2000 \
            --json "$WORK/m2.json" --quiet) 2>"$WORK/err" || code=$?
        [ $code -eq 4 ] || { cat "$WORK/err" >&2; fail "ulimit -v $lim: exit $code, expected 4 (124: it hung)"; }
        grep -qE "no memory|out of memory|cannot allocate" "$WORK/err" || fail "ulimit -v $lim: no message"
    done
fi

# ---- item 7: a shard's warm-started points are the single process's, to the bit -------
if want 7; then
    V7='limits.heat_flux=2:5:6 MW/m2' # 2 chains of 3; at 300 intervals later chains used to differ
    C7=(--intervals 300 --chain 3 --no-recheck --no-plots --quiet)
    run 0 "$BIN" sweep "$P" --vary "$V7" "${C7[@]}" --out "$WORK/b1"
    run 0 "$BIN" sweep "$P" --vary "$V7" "${C7[@]}" --shard 2/2 --out "$WORK/b2"
    python3 - "$WORK/b1/points" "$WORK/b2/points" <<'PY' || fail "shard 2/2 differs from the single process"
import json, sys
for i in (3, 4, 5):  # every field but the timing (and the checksum that covers it)
    a, b = (json.load(open("%s/%04d.json" % (d, i))) for d in sys.argv[1:3])
    for r in (a, b):
        del r["timing"], r["checksum"]
    assert a == b, (i, [k for k in a if a[k] != b[k]])
PY
fi

echo "e2e_faults: ok"
