#!/usr/bin/env bash
# End-to-end test of [waypoint NAME] and [phase NAME] (problems/README.md,
# "Waypoints and phases"):   usage: e2e_waypoints.sh HGVOPT_BIN SOURCE_DIR
#  - problems/cavh-waypoints.ini solves with default settings (exit 0, the
#    RK4 recheck passed) with both waypoints' constraints active: the miss at
#    the leg's end point within capture_radius (1 + 1e-6) (the constraint is
#    the chord^2 scaled to 1, Ipopt's tol 1e-8, so 1e-6 is slack) and at
#    least 0.99 capture_radius (an active constraint, not a guess that
#    happened to be near); the re-flown closest approach within
#    capture_radius (1 + recheck_path_tolerance) + 100 m (entry_phases.h);
#    the leg end times increasing; each miss equal, within 1 mm, to the
#    haversine distance (an independent formula) of the CSV node at the
#    waypoint's time;
#  - without its zone, a [phase] per leg with heat_flux = 7 MW/m2 in the first leg (8 in
#    [limits]): every point of leg 1 within 7 MW/m2 (1 + 1e-6), while the
#    problem without it peaks at 8 MW/m2 there (so the override is what holds);
#  - its zone: every CSV point at least the 1 km margin outside (haversine),
#    passed on the left as asked, the re-flown track outside, and the side
#    constraint never near binding (entry.h, "Holding a side": 0.84 or more);
#  - the CSV's phase column numbers the legs 1, 2, 3 in time order, each
#    leg's last row at its waypoint's JSON time_s within 1e-9 s (both
#    print the same double with 12 significant digits: equal);
#  - hgvopt plot of the JSON (problem file, waypoints and legs from it)
#    draws the four figures naming both waypoints, the corridor and the
#    time axes with a "phase boundary" legend entry, the ground track with
#    a "waypoint" one;
#  - with every leg's limits ([phase]) below [limits]'s and a recheck held to
#    1e-9 of them (exit 1), the diagnosis names the leg's limit, and its value
#    over that limit is the recheck's violation (1e-9);
#  - hgvopt sensitivity refuses the multi-leg problem (exit 2) before solving.
set -u
bin=${1:?usage: e2e_waypoints.sh HGVOPT_BIN SOURCE_DIR}
src=${2:?usage: e2e_waypoints.sh HGVOPT_BIN SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
HGV_KEEP_GOING=1
cd "$src"
export OMP_NUM_THREADS=1 SCOTCH_PTHREAD_NUMBER=1
p=problems/cavh-waypoints.ini

"$bin" solve "$p" --quiet --json "$HGV_TMP/w.json" --csv "$HGV_TMP/w.csv" || fail "hgvopt solve $p exited $?"
check() { # JSON CSV LEG1_HEAT_LIMIT ZONES
python3 - "$@" <<'PY' || fail "$1: waypoint checks failed"
import csv, json, math, sys
d = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))
R = 6371e3
ok = True
def bad(msg):
    global ok
    print("  " + msg, file=sys.stderr)
    ok = False
if d["status"] != "ok" or not d["recheck"]["passed"]:
    bad("status %s, recheck passed %s" % (d["status"], d["recheck"]["passed"]))
wps = d["waypoints"]
if len(wps) != 2: bad("%d waypoints, want 2" % len(wps))
prev = 0.0
for w in wps:
    r = w["capture_radius_km"]
    if not (0.99 * r <= w["miss_km"] <= r * (1 + 1e-6)): bad("%s miss %.9f km, want 0.99 .. 1 x %g" % (w["name"], w["miss_km"], r))
    if not w["flown_miss_km"] <= r * 1.01 + 0.1: bad("%s re-flown miss %.6f km" % (w["name"], w["flown_miss_km"]))
    if not w["time_s"] > prev: bad("%s time %g not after %g" % (w["name"], w["time_s"], prev))
    prev = w["time_s"]
    row = min(rows, key=lambda q: abs(float(q["time_s"]) - w["time_s"]))
    if abs(float(row["time_s"]) - w["time_s"]) > 1e-6: bad("%s: no CSV point at t = %g" % (w["name"], w["time_s"]))
    la1, lo1 = math.radians(float(row["latitude_deg"])), math.radians(float(row["longitude_deg"]))
    la2, lo2 = math.radians(w["latitude_deg"]), math.radians(w["longitude_deg"])
    h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
    hav = 2 * R * math.asin(math.sqrt(h)) / 1e3
    if abs(hav - w["miss_km"]) > 1e-6: bad("%s haversine %.9f km, JSON %.9f km" % (w["name"], hav, w["miss_km"]))
# zone delta, passed on its left (north, travelling east): every CSV point 1 km
# (its margin) or more outside by haversine (the constraint is exact at the
# points, so 1e-6 km is slack), the nearest point north of the centre, and the
# re-flown track outside
zs = d["zones"]
if len(zs) != int(sys.argv[4]): bad("%d zones, want %s" % (len(zs), sys.argv[4]))
for z in zs:
    la2, lo2 = math.radians(z["latitude_deg"]), math.radians(z["longitude_deg"])
    best, near = float("inf"), None
    for q in rows:
        la1, lo1 = math.radians(float(q["latitude_deg"])), math.radians(float(q["longitude_deg"]))
        h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
        dist = 2 * R * math.asin(math.sqrt(h)) / 1e3 - z["radius_km"]
        if dist < best: best, near = dist, q
    if not best >= 1.0 - 1e-6: bad("zone %s: a point %.6f km from its edge, want 1 km or more" % (z["name"], best))
    if not (z["side"] == z["pass"] == "left" and float(near["latitude_deg"]) > z["latitude_deg"]):
        bad("zone %s passed %s (nearest point at latitude %s)" % (z["name"], z["side"], near["latitude_deg"]))
    if not z["recheck_clearance_km"] >= 0.0: bad("zone %s: re-flown clearance %g km" % (z["name"], z["recheck_clearance_km"]))
    if not z["side_constraint_min"] >= 0.84: bad("zone %s: side constraint down to %g" % (z["name"], z["side_constraint_min"]))
t1 = wps[0]["time_s"]
q1 = max(float(q["heat_flux_W_m2"]) for q in rows if float(q["time_s"]) <= t1)
lim = float(sys.argv[3])
if lim > 0 and q1 > lim * (1 + 1e-6): bad("leg 1 heat flux %.6g W/m2 above its phase limit %g" % (q1, lim))
if lim < 0 and not q1 > 7.9e6: bad("leg 1 heat flux peaks at %.6g W/m2 only: the phase test would prove nothing" % q1)
sys.exit(0 if ok else 1)
PY
}
check "$HGV_TMP/w.json" "$HGV_TMP/w.csv" -1 1

python3 - "$HGV_TMP/w.json" "$HGV_TMP/w.csv" <<'PY' || fail "the CSV's phase column"
import csv, json, sys
d = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))
legs = [int(r["phase"]) for r in rows]
assert legs[0] == 1 and all(b - a in (0, 1) for a, b in zip(legs, legs[1:])) and legs[-1] == 3, "phases not 1, 2, 3 in order"
for k, w in enumerate(d["waypoints"]):
    end = max(float(r["time_s"]) for r in rows if int(r["phase"]) == k + 1)
    assert abs(end - w["time_s"]) <= 1e-9, (w["name"], end, w["time_s"])
PY
"$bin" plot "$HGV_TMP/w.json" --out "$HGV_TMP/fig" --format svg --quiet || fail "hgvopt plot of the waypoint solve exited $?"
python3 - "$HGV_TMP/fig" <<'PY' || fail "the waypoint solve's figures"
import html, sys
for name in ("corridor", "states", "path", "groundtrack"):
    t = html.unescape(open("%s/%s.svg" % (sys.argv[1], name)).read())
    assert ">alpha<" in t and ">bravo<" in t, name + ": no waypoint names"
    assert (">waypoint<" if name == "groundtrack" else ">phase boundary<") in t, name + ": no legend entry"
PY

# (without the zone: the per-leg limit is the point here)
{ sed '/^\[zone delta\]/,$d' "$p"; printf '\n[phase first]\nheat_flux = 7 MW/m2\n[phase second]\n[phase third]\n'; } |
    sed 's|\.\./data/|'"$src"'/data/|' >"$HGV_TMP/phases.ini"
"$bin" solve "$HGV_TMP/phases.ini" --quiet --json "$HGV_TMP/p.json" --csv "$HGV_TMP/p.csv" ||
    fail "hgvopt solve with [phase]s exited $?"
check "$HGV_TMP/p.json" "$HGV_TMP/p.csv" 7e6 0

# a recheck that fails on a path limit names the leg's limit ([phase]), not [limits]'s
legs='heat_flux = 7.9 MW/m2\ndynamic_pressure = 99 kPa\nload_factor = 2.45 g\n'
{ sed '/^\[zone delta\]/,$d' "$p"; printf "\n[phase first]\n$legs[phase second]\n$legs[phase third]\n$legs"; } |
    sed 's|\.\./data/|'"$src"'/data/|; s|^recheck_path_tolerance = .*|recheck_path_tolerance = 1e-9|' >"$HGV_TMP/legs.ini"
"$bin" solve "$HGV_TMP/legs.ini" --intervals 200 --quiet --json "$HGV_TMP/l.json" 2>"$HGV_TMP/l.err"
rc=$?
[ $rc -eq 1 ] || fail "a recheck held to 1e-9 of the path limits exited $rc, want 1"
python3 - "$HGV_TMP/l.json" <<'PY' || fail "the failed recheck's diagnosis does not name the leg's limit"
import json, sys
j = json.load(open(sys.argv[1]))
d, rc = j["diagnosis"], j["recheck"]
leg = {"heat flux": (7.9e6, "heat_flux_relative"), "dynamic pressure": (99e3, "dynamic_pressure_relative"),
       "load factor": (2.45, "load_factor_relative")}
limit, key = leg[d["constraint"]]
assert d["stage"] == "recheck" and d["limit"] == limit, d
# the value and the excess are those of the step judged against it: value / limit - 1 is the violation
assert abs(d["value"] / d["limit"] - 1 - rc["path_violation"][key]) <= 1e-9, (d, rc["path_violation"])
assert d["excess"] > 0 and abs(d["value"] - d["limit"] - d["excess"]) <= 1e-9 * d["limit"], d
PY

"$bin" sensitivity "$p" --quiet >/dev/null 2>"$HGV_TMP/err"
rc=$?
[ $rc -eq 2 ] || fail "sensitivity of $p exited $rc, want 2"
grep -q "one-phase problem" "$HGV_TMP/err" || fail "sensitivity's message: $(cat "$HGV_TMP/err")"

if ((failures)); then
    echo "$HGV_NAME: $failures failure(s)" >&2
    exit 1
fi
echo "$HGV_NAME: waypoints hit, phase limit held, sensitivity refused"
