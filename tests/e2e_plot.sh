#!/usr/bin/env bash
# End-to-end: figures from `hgvopt simulate --plot` and `hgvopt plot`.
#   usage: bash tests/e2e_plot.sh HGVOPT_BIN SOURCE_DIR
# Checks: simulate --plot writes the four standard PNGs and its JSON names
# each case's CSV (relative to the JSON, so the outputs can be moved);
# hgvopt plot redraws them from the JSON (also after moving it), from CSVs
# with --problem, and from a solve's JSON + CSV, as PNG, PDF and SVG, each
# file valid for its format and non-trivial; the SVG ground track's axes
# are those of the data (its tick labels span the CSVs' longitudes and
# latitudes in degrees to within one tick, no wider than twice the data
# plus a tick: catches a wrong column, radians, or a default axis); nothing is printed on stderr
# when all goes well; bad input exits 2, missing files 3, naming the file.
set -euo pipefail

BIN=$1
SRC=$2
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # fail, HGV_TMP, json_get, check_near
WORK=$HGV_TMP

FIGS="corridor states path groundtrack"

# check_figs DIR EXT MIN_SERIES: the standard set in DIR, valid and drawn.
# Floors: an empty 1200x900 PNG is ~4 kB, axes and one flight >20 kB; the
# SVG driver writes one <polyline> per drawn line (>= 1 per series).
check_figs() {
    python3 - "$@" <<'EOF' || fail "figures in $1"
import os, struct, sys
d, ext, nseries = sys.argv[1], sys.argv[2], int(sys.argv[3])
for name in ("corridor", "states", "path", "groundtrack"):
    p = os.path.join(d, name + "." + ext)
    b = open(p, "rb").read()
    assert not os.path.exists(p + ".tmp"), p + ".tmp left behind"
    if ext == "png":
        assert b[:8] == b"\x89PNG\r\n\x1a\n" and b[12:16] == b"IHDR", p
        assert struct.unpack(">II", b[16:24]) == (1200, 900), p
        assert b[-8:-4] == b"IEND" and len(b) > 20000, (p, len(b))
    elif ext == "pdf":
        assert b[:5] == b"%PDF-" and b"%%EOF" in b[-64:] and len(b) > 5000, p
    else:
        t = b.decode()
        assert t.startswith("<?xml") and "</svg>" in t, p
        assert t.count("<polyline") >= nseries, (p, t.count("<polyline"))
EOF
}

# 1. simulate --plot, with the JSON naming its CSVs
PROB=$SRC/problems/hgv-a1-heuristics.ini
NCASES=$(grep -c '^\[case ' "$PROB")
mkdir -p "$WORK/run"
"$BIN" simulate "$PROB" --json "$WORK/run/sim.json" --csv "$WORK/run/csv" --plot "$WORK/run/fig" \
    --quiet 2>"$WORK/err" || fail "simulate --plot exited $?"
[ -s "$WORK/err" ] && fail "simulate --plot printed on stderr: $(cat "$WORK/err")"
check_figs "$WORK/run/fig" png "$NCASES"
python3 - "$WORK/run/sim.json" <<'EOF' || fail "csv paths in the summary JSON"
import json, os, sys
path = sys.argv[1]
doc = json.load(open(path))
for c in doc["cases"]:
    assert c["csv"] == "csv/%s.csv" % c["name"], c["csv"]   # relative to the JSON's directory
    assert os.path.isfile(os.path.join(os.path.dirname(path), c["csv"]))
EOF

# 2. hgvopt plot from the JSON, after moving the whole output elsewhere
mv "$WORK/run" "$WORK/moved"
(cd "$SRC" && "$BIN" plot "$WORK/moved/sim.json" --out "$WORK/svg" --format svg --quiet) 2>"$WORK/err" \
    || fail "plot JSON (svg) exited $?"
[ -s "$WORK/err" ] && fail "plot printed on stderr: $(cat "$WORK/err")"
check_figs "$WORK/svg" svg "$NCASES"
# the JSON names the problem file, so the corridor gets its limit lines and
# their legend entries ("kPa", as the SVG driver escapes it)
grep -q "&#x6b;&#x50;&#x61;" "$WORK/svg/corridor.svg" || fail "corridor.svg has no dynamic-pressure limit entry"

python3 - "$WORK/svg/groundtrack.svg" "$WORK"/moved/csv/*.csv <<'EOF' || fail "groundtrack.svg axes do not fit the data"
import csv, html, re, sys
text = open(sys.argv[1]).read()
labels = [html.unescape(re.sub(r"<[^>]*>", "", t)) for t in re.findall(r"<text[^>]*>(.*?)</text>", text, re.S)]
nums = []
for t in labels:
    try:
        nums.append(float(t))
    except ValueError:
        pass
# tick labels come axis by axis, each an arithmetic progression: split where the step changes
axes, cur = [], nums[:2]
for v in nums[2:]:
    if len(cur) < 2 or abs((v - cur[-1]) - (cur[1] - cur[0])) < 1e-9 * max(1.0, abs(v)):
        cur.append(v)
    else:
        axes.append(cur)
        cur = [v]
axes.append(cur)
assert len(axes) == 2 and all(len(a) >= 3 for a in axes), axes
data = {"longitude_deg": [], "latitude_deg": []}
for path in sys.argv[2:]:
    for r in csv.DictReader(open(path)):
        for k in data:
            data[k].append(float(r[k]))
for ticks, (col, vals) in zip(axes, data.items()):
    step, lo, hi = ticks[1] - ticks[0], min(vals), max(vals)
    assert ticks[0] - step <= lo and hi <= ticks[-1] + step, (col, ticks, lo, hi)
    assert ticks[-1] - ticks[0] <= 2 * (hi - lo) + 2 * step, (col, ticks, lo, hi)
EOF

# 3. from CSVs with --problem, as PDF; "wrote" lines on stdout
"$BIN" plot "$WORK/moved/csv/glide.csv" "$WORK/moved/csv/skip.csv" --problem "$PROB" --out "$WORK/pdf" \
    --format pdf >"$WORK/out" 2>"$WORK/err" || fail "plot CSVs (pdf) exited $?"
[ -s "$WORK/err" ] && fail "plot printed on stderr: $(cat "$WORK/err")"
[ "$(grep -c '^wrote ' "$WORK/out")" -eq 4 ] || fail "expected 4 'wrote' lines: $(cat "$WORK/out")"
check_figs "$WORK/pdf" pdf 2

# 4. a solve's JSON (limits) and CSV (trajectory), overlaid with a heuristic flight
SOLVE=$SRC/problems/hgv-a1-max-range.ini
# (N = 100, the file's own mesh: a solve whose recheck fails writes no CSV)
if "$BIN" solve "$SOLVE" --json "$WORK/opt.json" --csv "$WORK/opt.csv" --quiet 2>/dev/null; then
    "$BIN" plot "$WORK/opt.json" "$WORK/opt.csv" "$WORK/moved/csv/glide-damped.csv" --out "$WORK/opt" -q \
        2>"$WORK/err" || fail "plot solve output exited $?"
    [ -s "$WORK/err" ] && fail "plot printed on stderr: $(cat "$WORK/err")"
    check_figs "$WORK/opt" png 2
else
    fail "hgvopt solve of $SOLVE failed"
fi

# 5. errors: exit code and the file named
expect() { # CODE PATTERN ARGS...
    local code=$1 pat=$2
    shift 2
    set +e
    "$BIN" plot "$@" >/dev/null 2>"$WORK/err"
    local rc=$?
    set -e
    [ "$rc" -eq "$code" ] || fail "plot $* exited $rc, expected $code"
    grep -q -- "$pat" "$WORK/err" || fail "plot $*: message lacks '$pat': $(cat "$WORK/err")"
}
printf 'time_s,altitude_m\n0,1\n1\n' >"$WORK/short.csv"
printf 'time_s,altitude_m\n0,1\n' >"$WORK/cols.csv"
echo '{"cases": [{"name": "x"}]}' >"$WORK/nocsv.json"
expect 3 "$WORK/none.csv" "$WORK/none.csv"
expect 2 "short.csv:3" "$WORK/short.csv"
expect 2 "no column longitude_deg" "$WORK/cols.csv"
expect 2 "records no trajectory CSV" "$WORK/nocsv.json"
expect 2 "not a text" "$WORK/moved/fig/path.png"
expect 2 "--format" "$WORK/moved/csv/glide.csv" --format gif
expect 3 "not a directory" "$WORK/moved/csv/glide.csv" --out "$WORK/moved/sim.json"
echo "e2e_plot: ok"
