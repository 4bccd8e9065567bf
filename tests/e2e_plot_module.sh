#!/usr/bin/env bash
# End-to-end: the drawing code is a module loaded only by commands that draw.
#   usage: bash tests/e2e_plot_module.sh HGVOPT_BIN SOURCE_DIR
# Checks: the hgvopt program does not need PLplot (nor does libhgvopt.so,
# when built beside it), the module does; a command that draws nothing
# (check, simulate without --plot) maps no PLplot library; with the module
# missing (HGVOPT_PLOT_MODULE at no file) or not a plot module, plot,
# simulate --plot, sweep and merge exit 3 before computing anything, naming
# the module, and write nothing; with --no-plots a study still runs.
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP
WORK=$HGV_TMP
DIR=$(dirname "$BIN")

needs() { readelf -d "$1" | grep -q "NEEDED.*\[$2"; }
needs "$BIN" libplplot && fail "$BIN needs libplplot"
[ -f "$DIR/libhgvopt.so.0" ] && needs "$DIR/libhgvopt.so.0" libplplot && fail "libhgvopt.so.0 needs libplplot"
[ -f "$DIR/hgvopt-plot.so" ] || fail "no hgvopt-plot.so beside $BIN"
needs "$DIR/hgvopt-plot.so" libplplot || fail "hgvopt-plot.so does not need libplplot"

# A command that draws nothing loads no PLplot (the loader's list of objects).
LD_DEBUG=files "$BIN" check "$SRC/problems/hgv-a1-max-range.ini" >/dev/null 2>"$WORK/ld.log" || fail "check exited $?"
grep -q 'libipopt' "$WORK/ld.log" || fail "LD_DEBUG=files lists no libraries (cannot check)"
grep -q 'plplot\|hgvopt-plot' "$WORK/ld.log" && fail "check loaded PLplot"
LD_DEBUG=files "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --quiet --json "$WORK/sim.json" \
    >/dev/null 2>"$WORK/ld.log" || fail "simulate exited $?"
grep -q 'plplot\|hgvopt-plot' "$WORK/ld.log" && fail "simulate without --plot loaded PLplot"

# expect_no_module NAME CMD...: exit 3, the module named on stderr, nothing written to $WORK/out.
expect_no_module() {
    local name=$1 rc=0
    shift
    rm -rf "$WORK/out"
    "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" || rc=$?
    [ "$rc" = 3 ] || { cat "$WORK/$name.err"; fail "$name without the module exited $rc, want 3"; }
    grep -q 'cannot draw figures: cannot load the plot module' "$WORK/$name.err" ||
        { cat "$WORK/$name.err"; fail "$name: no clear message"; }
    grep -q 'nothing was computed' "$WORK/$name.err" || fail "$name: does not say nothing was computed"
    [ ! -e "$WORK/out" ] || fail "$name wrote $WORK/out without the module"
}

"$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --quiet --json "$WORK/run.json" --csv "$WORK/csv" ||
    fail "simulate --csv exited $?"
for module in "$WORK/none.so" /bin/true; do # no file; a file that is not a plot module
    export HGVOPT_PLOT_MODULE=$module
    expect_no_module plot "$BIN" plot "$WORK/run.json" --out "$WORK/out"
    expect_no_module simulate "$BIN" simulate "$SRC/problems/hgv-a1-heuristics.ini" --quiet --plot "$WORK/out"
    expect_no_module sweep "$BIN" sweep "$SRC/problems/hgv-a1-max-range.ini" --vary 'limits.heat_flux=2:3:2 MW/m2' \
        --quiet --out "$WORK/out"
    expect_no_module merge "$BIN" merge --out "$WORK/out" "$WORK/csv"
done
export HGVOPT_PLOT_MODULE=$WORK/none.so
"$BIN" plot "$WORK/run.json" --out "$WORK/out" 2>"$WORK/plot.err" && fail "plot without the module succeeded"
grep -q "HGVOPT_PLOT_MODULE=$WORK/none.so: no such file" "$WORK/plot.err" || { cat "$WORK/plot.err"; fail "plot: path not named"; }

# --no-plots: the study runs and draws nothing.
"$BIN" sweep "$SRC/problems/hgv-a1-max-range.ini" --vary 'limits.heat_flux=2:3:2 MW/m2' --quiet --no-plots \
    --out "$WORK/sweep" || fail "sweep --no-plots without the module exited $?"
[ -s "$WORK/sweep/table.csv" ] || fail "sweep --no-plots wrote no table"
ls "$WORK/sweep"/*.png >/dev/null 2>&1 && fail "sweep --no-plots drew figures"

# With the module (found beside the program), the same plot draws.
unset HGVOPT_PLOT_MODULE
"$BIN" plot "$WORK/run.json" --out "$WORK/figs" >/dev/null || fail "plot with the module exited $?"
for f in corridor states path groundtrack; do [ -s "$WORK/figs/$f.png" ] || fail "no $f.png"; done
echo "$HGV_NAME: ok"
