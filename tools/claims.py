#!/usr/bin/env python3
"""The source paper's claims, checked (issue 15): runs hgvopt, writes
results/claims/ (every command's output, claims.json with every number and
its command, the figures) and results/claims.md.

    python3 tools/claims.py                 # from the repository root, after building
    python3 tools/claims.py --quick --out DIR --check results/claims/claims.json
    python3 tools/claims.py --render-only   # claims.md from the committed claims.json

--quick skips the footprint (the slowest study); --check compares the
numbers with a reference claims.json at the tolerances of TOL below and
exits 1 on a difference. Python 3 standard library; the figures need
matplotlib (Debian: python3-matplotlib) and are skipped without it.
"""
import argparse
import csv
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

OMEGA = 7.292115e-5          # Earth's rotation rate [rad/s] (design.md)
G0 = 9.80665
LIMITS = {"q": 5e6, "qbar": 80e3, "n": 8.0}   # the paper's HGV-A1 limits
L_REF = "4 m"                # the paper's reference length (A5)
ROT_KEY = "rotation_rate"

# Relative tolerances of --check. Simulations and gas properties are
# deterministic RK4 / closed-form arithmetic: 1e-9 covers the printing of
# 10 significant digits and libm differences. Optima are Ipopt solutions at
# tol 1e-8 whose iterates may differ across BLAS / CPU (results/README.md:
# 3340.203 vs 3340.205 km from two starts): 1e-5.
TOL = {"sim": 1e-9, "gas": 1e-9, "opt": 1e-5, "arith": 1e-12}


class Run:
    def __init__(self, hgvopt, out):
        self.hgvopt, self.out = hgvopt, out
        self.facts, self.cmds = {}, []

    def cmd(self, *args, ok=(0,)):
        """Run hgvopt ARGS; returns (exit code, stdout). The command is recorded
        as typed from the repository root."""
        argv = [self.hgvopt] + [str(a) for a in args]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        p = subprocess.run(argv, capture_output=True, text=True, env=env)
        text = "./build/hgvopt " + " ".join(shlex.quote(str(a)) for a in args)
        if text not in self.cmds:
            self.cmds.append(text)
        if p.returncode not in ok:
            sys.exit(f"claims.py: {text} exited {p.returncode}:\n{p.stderr}")
        return p.returncode, p.stdout, text

    def fact(self, key, value, cmd, kind):
        self.facts[key] = {"value": value, "cmd": cmd, "kind": kind}
        return value


def rel(path):
    return os.path.relpath(path)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def case(js, name):
    return next(c for c in js["cases"] if c["name"] == name)


def local_extrema(rows, key):
    mins, maxs = [], []
    for a, b, c in zip(rows, rows[1:], rows[2:]):
        if b[key] < a[key] and b[key] <= c[key]:
            mins.append(b[key])
        if b[key] > a[key] and b[key] >= c[key]:
            maxs.append(b[key])
    return mins, maxs


def max_rate(rows, key):
    """Largest |d key/dt| by finite differences between samples."""
    return max(abs(b[key] - a[key]) / (b["time_s"] - a["time_s"])
               for a, b in zip(rows, rows[1:]) if b["time_s"] > a["time_s"])


def coriolis_drift(rows, lat):
    """Lateral displacement of a flat-Earth vehicle under the lateral Coriolis
    acceleration a(t) = 2 Omega V(t) sin(lat): y = int_0^tf (tf - t) a(t) dt."""
    tf = rows[-1]["time_s"]
    y = 0.0
    for a, b in zip(rows, rows[1:]):
        fa = (tf - a["time_s"]) * 2 * OMEGA * a["velocity_m_s"] * math.sin(lat)
        fb = (tf - b["time_s"]) * 2 * OMEGA * b["velocity_m_s"] * math.sin(lat)
        y += 0.5 * (fa + fb) * (b["time_s"] - a["time_s"])
    return y


def gather(r, quick):
    o = r.out
    w = f"{o}/work"  # trajectory CSVs: rerun, not committed (.gitignore)
    os.makedirs(w, exist_ok=True)
    F = r.fact
    # ---- the laws: paper mode, 3-DOF ----
    _, _, c_pap = r.cmd("simulate", "problems/paper-reference.ini", "--json", rel(f"{o}/paper-reference.json"),
                        "--csv", rel(f"{w}/paper-reference"))
    _, _, c_3d = r.cmd("simulate", "problems/hgv-a1-heuristics.ini", "--json", rel(f"{o}/hgv-a1-heuristics.json"),
                       "--csv", rel(f"{w}/hgv-a1-heuristics"))
    _, _, c_pm = r.cmd("simulate", "results/sensitivity/hgv-a1-heuristics-pm20.ini", "--json",
                       rel(f"{o}/hgv-a1-heuristics-pm20.json"))
    pap = json.load(open(f"{o}/paper-reference.json"))
    d3 = json.load(open(f"{o}/hgv-a1-heuristics.json"))
    pm = json.load(open(f"{o}/hgv-a1-heuristics-pm20.json"))
    laws = ["ballistic", "glide", "skip", "bank-constant", "bank-sine", "bank-step"]
    for model, js, c in (("paper", pap, c_pap), ("3dof", d3, c_3d)):
        for n in laws + (["glide-damped"] if model == "3dof" else []):
            k = case(js, n)
            F(f"{model}.{n}.downrange_km", k["final"]["downrange_m"] / 1e3, c, "sim")
            F(f"{model}.{n}.crossrange_km", k["final"]["crossrange_m"] / 1e3, c, "sim")
            F(f"{model}.{n}.time_s", k["final"]["time_s"], c, "sim")
            F(f"{model}.{n}.q_MW", k["peak"]["heat_flux_W_m2"] / 1e6, c, "sim")
            F(f"{model}.{n}.qbar_kPa", k["peak"]["dynamic_pressure_Pa"] / 1e3, c, "sim")
            F(f"{model}.{n}.n_g", k["peak"]["load_factor_g"], c, "sim")
            F(f"{model}.{n}.end_velocity", k["final"]["velocity_m_s"], c, "sim")
            F(f"{model}.{n}.end_altitude_km", k["final"]["altitude_m"] / 1e3, c, "sim")
    # ±20 % cases: paper mode (paper-reference.ini), 3-DOF (pm20 file)
    for model, js, c, base in (("paper", pap, c_pap, ["glide", "skip", "bank-constant"]),
                               ("3dof", pm, c_pm, ["glide", "skip", "bank-constant", "glide-damped"])):
        for b in base:
            try:
                k0 = case(js, b)
            except StopIteration:
                continue
            for suf in ("ld3.0", "ld2.0", "rn0.6", "rn0.4", "h9000", "h6000"):
                try:
                    k = case(js, f"{b}-{suf}")
                except StopIteration:
                    continue
                F(f"{model}.pm20.{b}.{suf}.downrange_pct",
                  100 * (k["final"]["downrange_m"] / k0["final"]["downrange_m"] - 1), c, "sim")
                if abs(k0["final"]["crossrange_m"]) > 0:
                    F(f"{model}.pm20.{b}.{suf}.crossrange_pct",
                      100 * (k["final"]["crossrange_m"] / k0["final"]["crossrange_m"] - 1), c, "sim")
                F(f"{model}.pm20.{b}.{suf}.q_pct",
                  100 * (k["peak"]["heat_flux_W_m2"] / k0["peak"]["heat_flux_W_m2"] - 1), c, "sim")

    # ---- optima under the paper's limits ----
    opt = {}
    for name, prob in (("max-crossrange", "problems/hgv-a1-max-crossrange.ini"),
                       ("max-range", "problems/hgv-a1-max-range.ini")):
        _, _, c = r.cmd("solve", prob, "--json", rel(f"{o}/{name}.json"), "--csv", rel(f"{w}/{name}.csv"))
        js = json.load(open(f"{o}/{name}.json"))
        opt[name] = (js, c)
        F(f"opt.{name}.downrange_km", js["final"]["downrange_m"] / 1e3, c, "opt")
        F(f"opt.{name}.crossrange_km", js["final"]["crossrange_m"] / 1e3, c, "opt")
        F(f"opt.{name}.time_s", js["final"]["time_s"], c, "opt")
        F(f"opt.{name}.q_MW", js["peak"]["heat_flux_W_m2"] / 1e6, c, "opt")
        F(f"opt.{name}.qbar_kPa", js["peak"]["dynamic_pressure_Pa"] / 1e3, c, "opt")
        F(f"opt.{name}.n_g", js["peak"]["load_factor_g"], c, "opt")
    if not quick:
        shutil.rmtree(f"{o}/footprint", ignore_errors=True)  # solve afresh, no resumed points
        _, _, c = r.cmd("footprint", "problems/hgv-a1-max-range.ini", "--directions", 19, "--chain", 10, "-j", 2,
                        "--quiet", "--out", rel(f"{o}/footprint"))
        fp = json.load(open(f"{o}/footprint/summary.json"))
        F("footprint.crossrange_max_km", fp["crossrange_max_m"] / 1e3, c, "opt")
        F("footprint.downrange_max_km", fp["downrange_max_m"] / 1e3, c, "opt")
        F("footprint.downrange_min_km", fp["downrange_min_m"] / 1e3, c, "opt")
        F("footprint.area_km2", fp["area_km2"], c, "opt")
        F("footprint.converged", fp["converged"], c, "opt")
        F("footprint.directions", fp["directions"], c, "opt")
    for name in ("max-range", "max-crossrange"):
        prob = f"problems/hgv-a1-{name}.ini"
        _, _, c = r.cmd("sensitivity", prob, "--params", "vehicle.lift_to_drag,vehicle.nose_radius,atmosphere.scale_height",
                        "--quiet", "--out", rel(f"{o}/sensitivity-{name}"))
        for row in csv.DictReader(open(f"{o}/sensitivity-{name}/sensitivity.csv")):
            F(f"sens.{name}.{row['key']}.elasticity", float(row["elasticity"]), c, "opt")

    # ---- gas properties ----
    _, _, c_grid = r.cmd("gas", "problems/paper-reference.ini", "--altitude", "20:80:601 km", "--csv",
                         rel(f"{o}/gas-20-80km.csv"))
    g = read_csv(f"{o}/gas-20-80km.csv")
    err = [(100 * (x["density_ratio"] - 1), x["altitude_m"]) for x in g]
    F("gas.density_err_max_pct", max(err)[0], c_grid, "gas")
    F("gas.density_err_max_at_km", max(err)[1] / 1e3, c_grid, "gas")
    F("gas.density_err_min_pct", min(err)[0], c_grid, "gas")
    F("gas.density_err_min_at_km", min(err)[1] / 1e3, c_grid, "gas")
    F("gas.density_err_within14_km", sum(1 for e, _ in err if abs(e) < 14) * 0.1, c_grid, "gas")
    # the best single exponential over 20-80 km (least squares in ln rho)
    xs = [x["altitude_m"] for x in g]
    ys = [math.log(x["density_kg_m3"]) for x in g]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    slope = sum((a - mx) * (b - my) for a, b in zip(xs, ys)) / sum((a - mx) ** 2 for a in xs)
    fit = [math.exp(my + slope * (a - mx) - b) - 1 for a, b in zip(xs, ys)]
    F("gas.fit_scale_height_m", -1 / slope, c_grid, "gas")
    F("gas.fit_err_max_pct", 100 * max(abs(e) for e in fit), c_grid, "gas")
    at80 = g[-1]
    F("gas.mfp_80km_m", at80["mean_free_path_m"], c_grid, "gas")
    F("gas.kn_80km", at80["knudsen"], c_grid, "gas")
    F("gas.kn_80km_exp", at80["model_knudsen"], c_grid, "gas")
    # Re at the entry speed (the fastest any of these flights goes), 0-80 km
    _, _, c_re = r.cmd("gas", "problems/paper-reference.ini", "--altitude", "0:80:801 km", "--velocity",
                       "6500 m/s", "--csv", rel(f"{o}/gas-re-6500.csv"))
    gr = read_csv(f"{o}/gas-re-6500.csv")
    F("gas.re_1e6_altitude_km", max(x["altitude_m"] for x in gr if x["reynolds"] >= 1e6) / 1e3, c_re, "gas")
    F("gas.re_65km_6500", next(x["reynolds"] for x in gr if abs(x["altitude_m"] - 65e3) < 1), c_re, "gas")
    # Re along every trajectory, below 65 km
    trajs = [("paper", n, f"{w}/paper-reference/{n}.csv") for n in laws] + \
            [("3dof", n, f"{w}/hgv-a1-heuristics/{n}.csv") for n in laws + ["glide-damped"]] + \
            [("opt", n, f"{w}/{n}.csv") for n in ("max-range", "max-crossrange")]
    worst = None
    for model, n, path in trajs:
        prob = "problems/paper-reference.ini" if model == "paper" else "problems/hgv-a1-heuristics.ini"
        out = f"{w}/gas/{model}-{n}.csv"
        os.makedirs(os.path.dirname(out), exist_ok=True)
        _, _, c = r.cmd("gas", prob, "--trajectory", rel(path), "--csv", rel(out))
        rows = [x for x in read_csv(out) if x["altitude_m"] < 65e3]
        if not rows:
            continue
        lo = min(rows, key=lambda x: x["reynolds"])
        F(f"re.{model}.{n}.min_below_65km", lo["reynolds"], c, "sim" if model != "opt" else "opt")
        F(f"re.{model}.{n}.min_at_km", lo["altitude_m"] / 1e3, c, "sim" if model != "opt" else "opt")
        F(f"re.{model}.{n}.share_below_1e6_pct",
          100 * sum(1 for x in rows if x["reynolds"] < 1e6) / len(rows), c, "sim" if model != "opt" else "opt")
        if worst is None or lo["reynolds"] < worst[0]:
            worst = (lo["reynolds"], model, n)
        if model == "opt" and n == "max-range":
            band = [x for x in read_csv(out) if 30e3 <= x["altitude_m"] <= 60e3 and 5 <= x["mach"] <= 15]
            if band:
                F("band.opt.q_min_MW", min(x["model_heat_flux_W_m2"] for x in band) / 1e6, c, "opt")
                F("band.opt.q_max_MW", max(x["model_heat_flux_W_m2"] for x in band) / 1e6, c, "opt")
                F("band.opt.qbar_min_kPa", min(x["model_dynamic_pressure_Pa"] for x in band) / 1e3, c, "opt")
                F("band.opt.qbar_max_kPa", max(x["model_dynamic_pressure_Pa"] for x in band) / 1e3, c, "opt")
    # claim 10: the 30-60 km, Mach 5-15 band, corners and edges
    qs, qbs = [], []
    for m in (5, 15):
        _, _, c = r.cmd("gas", "problems/hgv-a1-heuristics.ini", "--altitude", "30:60:31 km", "--mach", m, "--csv",
                        rel(f"{o}/gas-band-mach{m}.csv"))
        for x in read_csv(f"{o}/gas-band-mach{m}.csv"):
            qs.append((x["heat_flux_W_m2"] / 1e6, c))
            qbs.append((x["dynamic_pressure_Pa"] / 1e3, c))
    F("band.q_min_MW", *min(qs), "gas")
    F("band.q_max_MW", *max(qs), "gas")
    F("band.qbar_min_kPa", *min(qbs), "gas")
    F("band.qbar_max_kPa", *max(qbs), "gas")

    # ---- claim 3: Coriolis ----
    lat = math.radians(45)
    src = "tools/claims.py (2 Omega V sin(lat), Omega = 7.292115e-5 rad/s)"
    F("cor.a_lateral", 2 * OMEGA * 5000 * math.sin(lat), src, "arith")
    F("cor.a_total", 2 * OMEGA * 5000, src, "arith")
    F("cor.y_bound_km", 0.5 * 2 * OMEGA * 5000 * math.sin(lat) * 1800 ** 2 / 1e3, src, "arith")
    F("cor.y_bound_paper_a_km", 0.5 * 0.73 * 1800 ** 2 / 1e3, src, "arith")
    F("cor.a_for_65km", 2 * 65e3 / 1800 ** 2, src, "arith")
    for model, n, path, c in (("3dof", "glide-damped", f"{w}/hgv-a1-heuristics/glide-damped.csv", c_3d),
                              ("opt", "max-crossrange", f"{w}/max-crossrange.csv", opt["max-crossrange"][1]),
                              ("opt", "max-range", f"{w}/max-range.csv", opt["max-range"][1])):
        F(f"cor.drift.{model}.{n}_km", coriolis_drift(read_csv(path), lat) / 1e3,
          c + "  +  tools/claims.py (int (tf - t) 2 Omega V sin 45deg dt)", "sim" if model != "opt" else "opt")
    rotation(r, quick)

    # ---- claim 6: bank rates (finite differences of the bank column) ----
    for model, d, c in (("paper", "paper-reference", c_pap), ("3dof", "hgv-a1-heuristics", c_3d)):
        for n in ("bank-sine", "bank-step", "bank-constant"):
            rows = read_csv(f"{w}/{d}/{n}.csv")
            F(f"rate.{model}.{n}", max_rate(rows, "bank_deg"), c + "  +  max |d bank / dt| of the CSV", "sim")
    F("rate.sine_analytic", 45 * 2 * math.pi / 360, "tools/claims.py (45 deg * 2 pi / 360 s)", "arith")
    rows = read_csv(f"{w}/max-crossrange.csv")
    F("rate.opt.max-crossrange", max_rate(rows, "bank_deg"),
      opt["max-crossrange"][1] + "  +  max |d bank / dt| between collocation points", "opt")

    # ---- claim 7: the paper's Newtonian aerodynamics (its Eqs. 8a-8c) ----
    a = math.radians(10)
    s, co = math.sin(a), math.cos(a)
    src = "tools/claims.py (the paper's Eqs. 8a-8c at alpha = 10 deg)"
    F("aero.cl_newton", 2 * s * s * co, src, "arith")
    F("aero.ld_inviscid", co / s, src, "arith")
    for ld in (2.42, 2.5, 2.61):
        # C_f giving this L/D from 8a/8b (L/D = cos a / (sin a + C_f / (2 sin^2 a))) and from 8c as printed
        F(f"aero.cf_8ab.{ld}", (co / ld - s) * 2 * s * s, src, "arith")
        F(f"aero.cf_8c.{ld}", (co / ld - s) * s * s, src, "arith")
    cf = (co / 2.5 - s) * 2 * s * s
    F("aero.cl_8ab_at_cf", 2 * s * s * co, src, "arith")
    F("aero.ld_8c_at_cf", co / (s + cf / (s * s)), src, "arith")
    F("aero.mach_exponent", -0.2 * 1 + 0.2, "C_f ~ Re^-0.2 M^0.2 with Re ~ V ~ M at fixed altitude", "arith")

    # ---- claim 8: skip altitudes (paper mode) ----
    for model, d, c in (("paper", "paper-reference", c_pap), ("3dof", "hgv-a1-heuristics", c_3d)):
        rows = read_csv(f"{w}/{d}/skip.csv")
        mins, maxs = local_extrema(rows, "altitude_m")
        F(f"skip.{model}.h_min_km", min(x["altitude_m"] for x in rows) / 1e3, c, "sim")
        F(f"skip.{model}.troughs", len(mins), c, "sim")
        F(f"skip.{model}.trough_lo_km", min(mins) / 1e3 if mins else float("nan"), c, "sim")
        F(f"skip.{model}.trough_hi_km", max(mins) / 1e3 if mins else float("nan"), c, "sim")
        F(f"skip.{model}.crest_lo_km", min(maxs) / 1e3 if maxs else float("nan"), c, "sim")
        F(f"skip.{model}.crest_hi_km", max(maxs) / 1e3 if maxs else float("nan"), c, "sim")


def rotation(r, quick):
    """Claim 3 with the rotating Earth: max cross-range from 45 deg N, with
    and without rotation. Runs only when hgvopt accepts [planet] rotation_rate."""
    o = r.out
    base = open("problems/hgv-a1-max-crossrange.ini").read()
    base = base.replace("latitude = 0 deg", "latitude = 45 deg")
    files, texts = {}, {}
    for tag, extra in (("still", ""), ("rotating", f"{ROT_KEY} = {OMEGA} rad/s\n")):
        text = base.replace("[planet]\n", "[planet]\n" + extra, 1).replace(
            "name = hgv-a1-max-crossrange", f"name = claims-crossrange-45n-{tag}")
        files[tag] = f"{o}/crossrange-45n-{tag}.ini"
        with tempfile.NamedTemporaryFile("w", suffix=".ini", delete=False) as t:
            t.write(text)
        rc, _, _ = r.cmd("check", t.name, ok=(0, 2))
        r.cmds.pop()  # the probe is not a result
        os.unlink(t.name)
        if rc != 0:
            r.fact("rot.available", 0, f"./build/hgvopt check (a file with [planet] {ROT_KEY})", "arith")
            return
        texts[tag] = text
    for tag, text in texts.items():
        with open(files[tag], "w") as f:
            f.write(text)
    r.fact("rot.available", 1, f"./build/hgvopt check {rel(files['rotating'])}", "arith")
    for tag in ("still", "rotating"):
        _, _, c = r.cmd("solve", rel(files[tag]), "--json", rel(f"{o}/crossrange-45n-{tag}.json"), ok=range(10))
        js = json.load(open(f"{o}/crossrange-45n-{tag}.json"))
        fin = js.get("final") or {}  # null when the solve failed: the report shows nan
        r.fact(f"rot.{tag}.crossrange_km", fin.get("crossrange_m", float("nan")) / 1e3, c, "opt")
        r.fact(f"rot.{tag}.downrange_km", fin.get("downrange_m", float("nan")) / 1e3, c, "opt")
    # the paper's glide law (which knows nothing of rotation) launched east at 45 deg: its lateral drift
    laws = open("problems/hgv-a1-heuristics.ini").read().replace("latitude = 0 deg", "latitude = 45 deg")
    cross = {}
    for tag, extra in (("still", ""), ("rotating", f"{ROT_KEY} = {OMEGA} rad/s\n")):
        path = f"{o}/heuristics-45n-{tag}.ini"
        with open(path, "w") as f:
            f.write(laws.replace("[planet]\n", "[planet]\n" + extra, 1))
        _, _, c = r.cmd("simulate", rel(path), "--json", rel(f"{o}/heuristics-45n-{tag}.json"))
        js = json.load(open(f"{o}/heuristics-45n-{tag}.json"))
        cross[tag] = ({k["name"]: k for k in js["cases"]}["glide"]["final"]["crossrange_m"], c)
    r.fact("rot.glide_drift_km", abs(cross["rotating"][0] - cross["still"][0]) / 1e3,
           cross["still"][1] + "  +  " + cross["rotating"][1], "sim")


def figures(o, facts):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("claims.py: matplotlib missing (Debian: python3-matplotlib): figures skipped", file=sys.stderr)
        return
    g = read_csv(f"{o}/gas-20-80km.csv")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot([x["altitude_m"] / 1e3 for x in g], [100 * (x["density_ratio"] - 1) for x in g],
            label="exponential (1.225 kg/m³, H = 7.5 km) vs USSA76")
    ax.axhspan(-14, 14, color="tab:green", alpha=0.15, label="the paper's claim: |error| < 14 %")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("altitude [km]")
    ax.set_ylabel("density error [%]")
    ax.set_title("Exponential atmosphere against US Standard Atmosphere 1976")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{o}/density-error.png", dpi=110)
    plt.close(fig)
    if not os.path.exists(f"{o}/footprint/footprint.csv"):
        return
    fp = read_csv(f"{o}/footprint/footprint.csv")
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    ax.fill([x["downrange_km"] for x in fp], [x["crossrange_km"] for x in fp], alpha=0.25, color="tab:blue")
    ax.plot([x["downrange_km"] for x in fp], [x["crossrange_km"] for x in fp], color="tab:blue",
            label="optimal footprint (q ≤ 5 MW/m², q̄ ≤ 80 kPa, n ≤ 8 g)")
    ax.axhline(800, color="tab:red", ls="--", label="the paper's ±800 km")
    ax.axhline(-800, color="tab:red", ls="--")
    for model, mk, lab in (("3dof", "o", "the paper's bank laws, 3-DOF"), ("paper", "x", "paper mode R·φ (not a distance)")):
        xs = [facts[f"{model}.{n}.downrange_km"]["value"] for n in ("bank-constant", "bank-sine", "bank-step")]
        ys = [facts[f"{model}.{n}.crossrange_km"]["value"] for n in ("bank-constant", "bank-sine", "bank-step")]
        ax.plot(xs, ys, mk, color="k" if model == "3dof" else "tab:orange", label=lab)
    ax.set_xlabel("downrange [km]")
    ax.set_ylabel("cross-range [km]")
    ax.set_title("HGV-A1 from 80 km, 6500 m/s, −2° to 25 km, 1500 m/s")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(f"{o}/footprint.png", dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------- report
def render(data):
    f = data["facts"]
    cmds = data["commands"]

    def v(k, fmt="{:.1f}"):
        return fmt.format(f[k]["value"]) if k in f else "—"

    def ref(*keys):
        ids = sorted({cmds.index(f[k]["cmd"].split("  +  ")[0]) + 1 for k in keys
                      if k in f and f[k]["cmd"].split("  +  ")[0] in cmds})
        extra = sorted({f[k]["cmd"].split("  +  ")[1] for k in keys if k in f and "  +  " in f[k]["cmd"]} |
                       {f[k]["cmd"] for k in keys if k in f and f[k]["cmd"].startswith(("tools/", "C_f"))})
        return ", ".join([f"[{i}]" for i in ids] + extra)

    def val(k):
        return f[k]["value"] if k in f else float("nan")

    L = []
    add = L.append
    add("# The source paper's claims, checked\n")
    add("Written by `python3 tools/claims.py` (run from the repository root after building; about a "
        "minute on two cores). Every number below comes from a numbered command at the end of this file "
        "(outputs in `results/claims/`, every number with its command in `results/claims/claims.json`); "
        "`tests/e2e_claims.sh` reruns them at reduced cost and fails when a number moves.\n")
    add("Models: **paper** = the paper's own simplified simulator as printed (`problems/paper-reference.ini`, "
        "`simulate.model = paper`); **3-DOF** = the same laws in the correct point-mass model "
        "(`problems/hgv-a1-heuristics.ini`: drag polar, inverse-square gravity, true heading); "
        "**optimum** = Ipopt's optimum of HGV-A1 under the paper's own limits q ≤ 5 MW/m², q̄ ≤ 80 kPa, "
        "n ≤ 8 g, from 80 km / 6500 m/s / −2° to 25 km / 1500 m/s (`problems/hgv-a1-max-*.ini`). "
        "Gas properties are the US Standard Atmosphere 1976's (`hgvopt gas`, `include/hgvopt/gas.h`).\n")
    V = {}

    # claim 1
    bank = ("bank-constant", "bank-sine", "bank-step")
    pap_x = max(abs(val(f"paper.{n}.crossrange_km")) for n in bank)
    d3_x = max(abs(val(f"3dof.{n}.crossrange_km")) for n in bank)
    opt_x = val("opt.max-crossrange.crossrange_km")
    pap_q = min(val(f"paper.{n}.q_MW") for n in bank)
    viol = sum(1 for m in ("paper", "3dof") for n in bank if val(f"{m}.{n}.q_MW") > 5)
    V[1] = ("does not hold" if pap_x < 800 and d3_x < 800 else "holds only in the paper's simplified model",
            f"the paper's bank laws give at most {pap_x:.0f} km of R·φ (a heading angle, not a distance) in its own "
            f"simulator and {d3_x:.0f} km of real cross-range in 3-DOF, and {viol} of their 6 flights exceed 5 MW/m²; "
            f"the optimum under the same limits reaches ±{opt_x:.0f} km, so 600–1000 km is achievable but "
            f"understated {opt_x / 1000:.1f}×")
    # claim 2
    emax, emin = val("gas.density_err_max_pct"), val("gas.density_err_min_pct")
    V[2] = ("holds" if max(abs(emax), abs(emin)) < 14 else "does not hold",
            f"the error reaches {emax:+.0f} % at {val('gas.density_err_max_at_km'):.0f} km (range "
            f"{emin:+.1f} … {emax:+.1f} %); even the best single exponential over 20–80 km "
            f"(H = {val('gas.fit_scale_height_m'):.0f} m) errs by {val('gas.fit_err_max_pct'):.0f} %")
    # claim 3
    rot_ok = f.get("rot.available", {}).get("value")
    drift, dx = (val("rot.glide_drift_km"), val("rot.rotating.crossrange_km") / val("rot.still.crossrange_km") - 1) \
        if rot_ok else (float("nan"), float("nan"))
    v3 = "holds" if rot_ok and abs(drift - 65) < 0.2 * 65 and abs(dx) < 0.08 else "does not hold"
    V[3] = (v3,
            (f"in the rotating 3-DOF model the paper's glide law launched east at 45° drifts {drift:.1f} km "
             f"sideways (its ≈ 65 km) and the optimal cross-range moves by {100 * dx:+.1f} % (within its 6–8 %; "
             f"−6.4 … +5.9 % over other launches, results/rotation) — but not by its arithmetic: " if rot_ok else "") +
            f"2ΩV sin 45° = {val('cor.a_lateral'):.3f} m/s² laterally (0.73 m/s² is 2ΩV, the whole Coriolis "
            f"vector of an eastbound flight); 65 km needs {val('cor.a_for_65km'):.3f} m/s² over 1800 s, while "
            f"½at² with the paper's own 0.73 m/s² is {val('cor.y_bound_paper_a_km'):.0f} km; the paper's "
            f"trajectories last {min(val(f'paper.{n}.time_s') for n in laws_all(False)):.0f}–"
            f"{max(val(f'paper.{n}.time_s') for n in laws_all(False)):.0f} s, not 1800 s; the flat-Earth drift estimate along the max-cross-range optimum is "
            f"{val('cor.drift.opt.max-crossrange_km'):.0f} km "
            f"({100 * val('cor.drift.opt.max-crossrange_km') / opt_x:.0f} % of it, not 6–8 %)" +
            ("; A4 is silent on downrange, which rotation moves by −12 … +19 % with the launch direction "
             "(results/rotation)" if rot_ok else "; the rotating-Earth optimum is pending"))
    # claim 4
    kn = val("gas.kn_80km")
    V[4] = ("holds" if kn < 0.01 else "does not hold",
            f"Kn(80 km, L = 4 m) = {kn:.2e} < 0.01 (USSA76 mean free path {val('gas.mfp_80km_m') * 1e3:.2f} mm); "
            f"the paper's \"Kn ~ 0.004\" is {0.004 / kn:.1f}× too large (it is the mean free path in metres, i.e. L = 1 m)")
    # claim 5
    re_alt = val("gas.re_1e6_altitude_km")
    worst = min((val(k), k) for k in f if k.startswith("re.") and k.endswith("min_below_65km"))
    V[5] = ("holds" if worst[0] > 1e6 else "does not hold",
            f"at the entry speed 6500 m/s Re = 10⁶ (L = 4 m) is reached only below {re_alt:.1f} km "
            f"(Re(65 km) = {val('gas.re_65km_6500'):.2g}); below 65 km Re falls to {worst[0]:.2g} on "
            f"{worst[1].split('.')[1]} {worst[1].split('.')[2]}")
    # claim 6
    step = max(val("rate.paper.bank-step"), val("rate.3dof.bank-step"))
    step_why = (f"the step law's reversals (600 s, 1200 s) never happen: its flights end at "
                f"{val('paper.bank-step.time_s'):.0f} s (paper) and {val('3dof.bank-step.time_s'):.0f} s (3-DOF), "
                f"so its bank rate is 0" if step == 0 else
                f"the step law is a discontinuity ({step:.0f} °/s at dt = 0.5 s, unbounded as dt → 0)")
    V[6] = ("does not hold",
            f"the printed sine law 45° sin(2πt/360 s) turns at most {val('rate.sine_analytic'):.3f} °/s "
            f"(flown: {val('rate.paper.bank-sine'):.3f} °/s), not 5 °/s; {step_why}, not 8 °/s")
    # claim 7
    V[7] = ("does not hold",
            f"Eq. 8c does not follow from 8a/8b (C_L/C_D = cos α / (sin α + C_f/(2 sin²α)): 8c drops the 2); "
            f"Newtonian C_L at 10° is {val('aero.cl_newton'):.4f}, not 0.25 ({0.25 / val('aero.cl_newton'):.1f}×); "
            f"C_f ~ Re^−0.2 M^0.2 with Re ∝ M gives C_f ∝ M^{val('aero.mach_exponent'):.0f}: no Mach trend at fixed altitude")
    # claim 8
    pq = {n: val(f"paper.{n}.q_MW") for n in ("ballistic", "glide", "skip")}
    tq = {n: val(f"3dof.{n}.q_MW") for n in ("ballistic", "glide", "skip")}
    pen_p = 100 * (val("paper.skip.downrange_km") / val("paper.glide.downrange_km") - 1)
    V[8] = ("does not hold",
            f"paper mode: ballistic exceeds 5 MW/m² ({pq['ballistic']:.2f}), the glide has the largest peak "
            f"({pq['glide']:.1f} MW/m², a dive into the ground), skip flies {pen_p:+.0f} % farther than the glide "
            f"(not −15 %) and its troughs span {val('skip.paper.trough_lo_km'):.0f}–{val('skip.paper.trough_hi_km'):.0f} km, "
            f"crests {val('skip.paper.crest_lo_km'):.0f}–{val('skip.paper.crest_hi_km'):.0f} km (not 30–50 km)")
    # claim 9
    gl = max(abs(val("paper.pm20.glide.ld3.0.downrange_pct")), abs(val("paper.pm20.glide.ld2.0.downrange_pct")))
    bk = max(abs(val("paper.pm20.bank-constant.ld3.0.downrange_pct")), abs(val("paper.pm20.bank-constant.ld2.0.downrange_pct")))
    e_ld = val("sens.max-range.vehicle.lift_to_drag.elasticity")
    e_h = val("sens.max-range.atmosphere.scale_height.elasticity")
    V[9] = ("holds only in the paper's simplified model" if gl < 0.5 and bk < 0.5 and abs(e_ld) > abs(e_h) else "does not hold",
            f"true of its diving laws (L/D ±20 %: ≤ {max(gl, bk):.2f} % of range in paper mode, as for the same laws in 3-DOF; H: ±25 %), but on a "
            f"real glide L/D is the parameter: the optimum's range elasticity is {e_ld:.2f} for L/D and {e_h:+.3f} for H; "
            f"R_n moves only the heat flux in every model while the heat limit is slack")
    # claim 10
    V[10] = ("does not hold",
             f"30–60 km at Mach 5–15 (USSA76) spans q = {val('band.q_min_MW'):.2f}–{val('band.q_max_MW'):.1f} MW/m² "
             f"and q̄ = {val('band.qbar_min_kPa'):.1f}–{val('band.qbar_max_kPa'):.0f} kPa, not a band a vehicle "
             f"must accept; the optimum crosses it at q ≤ {val('band.opt.q_max_MW'):.2f} MW/m², "
             f"q̄ ≤ {val('band.opt.qbar_max_kPa'):.0f} kPa")
    # claim 11
    best_law = max(("ballistic", "glide", "skip"), key=lambda n: val(f"paper.{n}.downrange_km"))
    V[11] = ("does not hold",
             f"the ballistic entry is the shortest ({val('paper.ballistic.downrange_km'):.0f} km paper, "
             f"{val('3dof.ballistic.downrange_km'):.0f} km 3-DOF), the paper's {best_law} outflies its glide; the "
             f"maximum range ({val('opt.max-range.downrange_km'):.0f} km) is a damped skipping glide at (L/D)max, "
             f"{100 * (val('opt.max-range.downrange_km') / val('3dof.glide-damped.downrange_km') - 1):.0f} % beyond "
             f"the best feasible law")

    add("## Verdicts\n")
    add("| # | claim | verdict | why |")
    add("|---:|---|---|---|")
    names = {1: "±800 km cross-range within the limits; 600–1000 km achievable", 2: "exponential density error < 14 %, 20–80 km",
             3: "Coriolis 0.73 m/s², 65 km over 1800 s", 4: "Kn < 0.01 below 80 km; Kn ~ 0.004 at 80 km",
             5: "Re > 10⁶ below 65 km", 6: "bank rates 5 °/s (sine), 8 °/s (step)",
             7: "Newtonian L/D, C_L = 0.25, C_f Mach trend", 8: "ballistic closest to q limit by 30 %; glide lowest q; skip −15 %; 30–50 km",
             9: "H dominant; R_n only q; L/D < 0.5 %", 10: "1–6 MW/m², 10–40 kPa in 30–60 km, M 5–15",
             11: "glide maximises range; ballistic maximises range"}
    for i in range(1, 12):
        add(f"| {i} | {names[i]} | **{V[i][0]}** | {V[i][1]} |")
    add("")

    def table(title, head, rows):
        add(f"### {title}\n")
        add("| " + " | ".join(head) + " |")
        add("|" + "|".join("---" if j == 0 else "---:" for j in range(len(head))) + "|")
        for row in rows:
            add("| " + " | ".join(row) + " |")
        add("")

    add("## Claim by claim\n")
    table("1. Cross-range (Abstract, §6, conclusion 3): ±800 km; 600–1000 km achievable",
          ["quantity", "paper", "hgvopt paper mode", "3-DOF, same laws", "optimum under the limits", "commands"],
          [[f"{n}: cross-range [km] (peak q [MW/m²])", "±800" if n == "bank-constant" else "",
            f"{v(f'paper.{n}.crossrange_km')} ({v(f'paper.{n}.q_MW', '{:.1f}')})",
            f"{v(f'3dof.{n}.crossrange_km')} ({v(f'3dof.{n}.q_MW', '{:.2f}')})", "", ref(f"paper.{n}.crossrange_km", f"3dof.{n}.crossrange_km")]
           for n in bank] +
          [["maximum cross-range [km] (peaks q, q̄, n)", "600–1000", "", "",
            f"{v('opt.max-crossrange.crossrange_km')} ({v('opt.max-crossrange.q_MW', '{:.2f}')} MW/m², "
            f"{v('opt.max-crossrange.qbar_kPa', '{:.0f}')} kPa, {v('opt.max-crossrange.n_g', '{:.2f}')} g)",
            ref("opt.max-crossrange.crossrange_km")],
           ["footprint: cross-range ± [km], downrange [km], area [km²]", "", "", "",
            f"±{v('footprint.crossrange_max_km')}, {v('footprint.downrange_min_km')}–{v('footprint.downrange_max_km')}, "
            f"{v('footprint.area_km2', '{:.3g}')} ({v('footprint.converged', '{:.0f}')}/{v('footprint.directions', '{:.0f}')} directions converged)",
            ref("footprint.crossrange_max_km")]])
    add("Paper mode's R·φ integrates the paper's Eq. 5, a heading rate: it is R times a heading angle, not a "
        "lateral distance (results/README.md §1). Figure: `results/claims/footprint.png`.\n")
    add("![footprint](claims/footprint.png)\n")

    table("2. Exponential atmosphere vs USSA76 (§2.3, A3): < 14 % for 20–80 km",
          ["quantity", "paper", "hgvopt", "commands"],
          [["largest error, exp(−h/7.5 km) vs USSA76", "< 14 %", f"{v('gas.density_err_max_pct', '{:+.1f}')} % at {v('gas.density_err_max_at_km')} km", ref("gas.density_err_max_pct")],
           ["smallest (most negative) error", "> −14 %", f"{v('gas.density_err_min_pct', '{:+.1f}')} % at {v('gas.density_err_min_at_km')} km", ref("gas.density_err_min_pct")],
           ["length of 20–80 km where |error| < 14 %", "60 km", f"{v('gas.density_err_within14_km')} km", ref("gas.density_err_within14_km")],
           ["best single exponential (least squares in ln ρ, 20–80 km): H, largest error", "", f"{v('gas.fit_scale_height_m', '{:.0f}')} m, {v('gas.fit_err_max_pct')} %", ref("gas.fit_err_max_pct")]])
    add("![density error](claims/density-error.png)\n")

    rot = f.get("rot.available", {}).get("value", 0)
    table("3. Coriolis (A4): 0.73 m/s² at 5000 m/s, 45°; 65 km over 1800 s; 6–8 % of cross-range",
          ["quantity", "paper", "hgvopt / physics", "commands"],
          [["lateral Coriolis 2ΩV sin 45° [m/s²]", "0.73", v("cor.a_lateral", "{:.3f}"), ref("cor.a_lateral")],
           ["whole vector 2ΩV (eastbound) [m/s²]", "", v("cor.a_total", "{:.3f}"), ref("cor.a_total")],
           ["½ a t², a = 2ΩV sin 45°, t = 1800 s [km]", "65", v("cor.y_bound_km", "{:.0f}"), ref("cor.y_bound_km")],
           ["½ a t² with the paper's 0.73 m/s² [km]", "65", v("cor.y_bound_paper_a_km", "{:.0f}"), ref("cor.y_bound_paper_a_km")],
           ["acceleration that gives 65 km in 1800 s [m/s²]", "0.73", v("cor.a_for_65km", "{:.4f}"), ref("cor.a_for_65km")],
           ["∫(t_f − t) 2ΩV(t) sin 45° dt along 3-DOF glide-damped [km]", "", v("cor.drift.3dof.glide-damped_km", "{:.0f}"), ref("cor.drift.3dof.glide-damped_km")],
           ["same along the max-cross-range optimum [km]", "", v("cor.drift.opt.max-crossrange_km", "{:.0f}"), ref("cor.drift.opt.max-crossrange_km")],
           ["same along the max-range optimum [km]", "", v("cor.drift.opt.max-range_km", "{:.0f}"), ref("cor.drift.opt.max-range_km")],
           ["rotating Earth: max cross-range from 45° N, without / with rotation [km]", "",
            f"{v('rot.still.crossrange_km')} / {v('rot.rotating.crossrange_km')}" if rot else
            "**pending**: needs `[planet] rotation_rate` (not in this build; the script runs it once `hgvopt check` accepts the key)",
            ref("rot.still.crossrange_km", "rot.rotating.crossrange_km") if rot else ""]])
    add("The flat-Earth drift rows integrate the lateral Coriolis acceleration twice along the flown speed "
        "history (heading fixed): an estimate of the size of the effect, not the rotating-Earth optimum.\n")

    table("4. Knudsen number (A5): Kn < 0.01 for h < 80 km, L = 4 m; Kn ~ 0.004 at 80 km",
          ["quantity", "paper", "USSA76", "paper's exponential density", "commands"],
          [["mean free path at 80 km [m]", "", v("gas.mfp_80km_m", "{:.3e}"), "", ref("gas.mfp_80km_m")],
           ["Kn at 80 km, L = 4 m", "~0.004", v("gas.kn_80km", "{:.2e}"), v("gas.kn_80km_exp", "{:.2e}"), ref("gas.kn_80km")]])

    re_rows = []
    for model, label, names_ in (("paper", "paper mode", laws_all(False)), ("3dof", "3-DOF", laws_all(True)), ("opt", "optimum", ["max-range", "max-crossrange"])):
        for n in names_:
            k = f"re.{model}.{n}.min_below_65km"
            if k in f:
                re_rows.append([f"{label}: {n}", "> 10⁶", f"{val(k):.3g} at {v(f're.{model}.{n}.min_at_km')} km",
                                v(f"re.{model}.{n}.share_below_1e6_pct", "{:.0f}") + " %", ref(k)])
    table("5. Reynolds number (A7): Re > 10⁶ for all h < 65 km in the simulations (L = 4 m, USSA76 ρ and μ)",
          ["trajectory", "paper", "smallest Re below 65 km", "share of samples below 65 km with Re < 10⁶", "commands"],
          [["any speed ≤ 6500 m/s: altitude above which Re < 10⁶", "65 km", f"{v('gas.re_1e6_altitude_km')} km", "", ref("gas.re_1e6_altitude_km")]] + re_rows)

    table("6. Bank-angle rate (A8): 5 °/s sinusoidal, 8 °/s step",
          ["law", "paper", "paper mode", "3-DOF", "commands"],
          [["bank-sine, max |dσ/dt| [°/s] (law: 45°·2π/360 s = " + v("rate.sine_analytic", "{:.3f}") + ")", "5",
            v("rate.paper.bank-sine", "{:.3f}"), v("rate.3dof.bank-sine", "{:.3f}"), ref("rate.paper.bank-sine", "rate.3dof.bank-sine", "rate.sine_analytic")],
           ["bank-step, max |Δσ/Δt| at dt = 0.5 s [°/s] (t_f paper " + v("paper.bank-step.time_s", "{:.0f}") + " s, 3-DOF " + v("3dof.bank-step.time_s", "{:.0f}") + " s)", "8", v("rate.paper.bank-step", "{:.0f}"), v("rate.3dof.bank-step", "{:.0f}"), ref("rate.paper.bank-step")],
           ["max-cross-range optimum, between collocation points [°/s]", "", "", v("rate.opt.max-crossrange", "{:.2f}"), ref("rate.opt.max-crossrange")]])
    add("The laws are functions of time alone, so both models give the same rates. The optimum's rate comes from its "
        "collocation points; the solver's own rate reporting (and a rate limit) is pending another change.\n")

    table("7. Aerodynamics (§4.1.3, Table 2, Eqs. 8a–8c, Table 1)",
          ["quantity", "paper", "from the paper's own equations", "commands"],
          [["Newtonian C_L = 2 sin²α cos α at α = 10°", "0.25", v("aero.cl_newton", "{:.4f}"), ref("aero.cl_newton")],
           ["inviscid Newtonian L/D = cot α", "", v("aero.ld_inviscid", "{:.2f}"), ref("aero.ld_inviscid")],
           ["C_f for L/D = 2.42 / 2.5 / 2.61 from 8a/8b", "", " / ".join(v(f"aero.cf_8ab.{x}", "{:.4f}") for x in (2.42, 2.5, 2.61)), ref("aero.cf_8ab.2.5")],
           ["same from 8c as printed", "", " / ".join(v(f"aero.cf_8c.{x}", "{:.4f}") for x in (2.42, 2.5, 2.61)), ref("aero.cf_8c.2.5")],
           ["L/D of 8c at the C_f that gives 2.5 by 8a/8b", "2.5", v("aero.ld_8c_at_cf", "{:.3f}"), ref("aero.ld_8c_at_cf")],
           ["Mach exponent of C_f ~ Re^−0.2 M^0.2 at fixed altitude", "trend 2.42–2.61", v("aero.mach_exponent", "{:.0f}"), ref("aero.mach_exponent")]])
    add("hgvopt's HGV-A1 polar C_D = 0.05 + 0.8 C_L² is chosen to reproduce Table 1 ((L/D)max = 2.5 at C_L = 0.25); "
        "it is not Newtonian at any single α.\n")

    table("8. The three laws (§5, Fig. 5)",
          ["quantity", "paper", "hgvopt paper mode", "3-DOF", "commands"],
          [[f"{n}: peak q [MW/m²] (vs 5)", "ballistic closest, 30 % margin" if n == "ballistic" else ("smallest" if n == "glide" else ""),
            v(f"paper.{n}.q_MW", "{:.2f}"), v(f"3dof.{n}.q_MW", "{:.2f}"), ref(f"paper.{n}.q_MW", f"3dof.{n}.q_MW")] for n in ("ballistic", "glide", "skip")] +
          [["skip downrange vs glide", "−15 %", f"{pen_p:+.1f} %",
            f"{100 * (val('3dof.skip.downrange_km') / val('3dof.glide.downrange_km') - 1):+.1f} % (vs glide-damped "
            f"{100 * (val('3dof.skip.downrange_km') / val('3dof.glide-damped.downrange_km') - 1):+.1f} %)", ref("paper.skip.downrange_km", "3dof.skip.downrange_km")],
           ["skip: altitude troughs / crests [km]", "30–50",
            f"{v('skip.paper.trough_lo_km')}–{v('skip.paper.trough_hi_km')} / {v('skip.paper.crest_lo_km')}–{v('skip.paper.crest_hi_km')}",
            f"{v('skip.3dof.trough_lo_km')}–{v('skip.3dof.trough_hi_km')} / {v('skip.3dof.crest_lo_km')}–{v('skip.3dof.crest_hi_km')}", ref("skip.paper.trough_lo_km", "skip.3dof.trough_lo_km")]])
    add(f"In the 3-DOF model the glide law's {tq['glide']:.2f} MW/m² is the lowest of the three — but still over "
        f"the 5 MW/m² limit, with q̄ = {v('3dof.glide.qbar_kPa', '{:.0f}')} kPa.\n")

    rows9 = []
    for model, b, label in (("paper", "glide", "paper mode, glide"), ("paper", "skip", "paper mode, skip"),
                            ("paper", "bank-constant", "paper mode, bank-constant"),
                            ("3dof", "glide", "3-DOF, glide"), ("3dof", "glide-damped", "3-DOF, glide-damped"),
                            ("3dof", "bank-constant", "3-DOF, bank-constant")):
        cells = []
        for a_, b_ in (("ld2.0", "ld3.0"), ("rn0.4", "rn0.6"), ("h6000", "h9000")):
            ka, kb = f"{model}.pm20.{b}.{a_}.downrange_pct", f"{model}.pm20.{b}.{b_}.downrange_pct"
            cells.append(f"{val(ka):+.2f} / {val(kb):+.2f}" if ka in f else "—")
        rows9.append([label] + cells + [ref(f"{model}.pm20.{b}.ld3.0.downrange_pct")])
    for name, what in (("max-range", "downrange"), ("max-crossrange", "cross-range")):
        e = [val(f"sens.{name}.{k}.elasticity") for k in ("vehicle.lift_to_drag", "vehicle.nose_radius", "atmosphere.scale_height")]
        rows9.append([f"optimum, max {what}: ±20 % × elasticity (first order)"] +
                     [f"{-20 * x:+.2f} / {20 * x:+.2f}" for x in e] + [ref(f"sens.{name}.vehicle.lift_to_drag.elasticity")])
    table("9. Sensitivities (§4.5): H dominant; R_n only the heat flux; L/D < 0.5 % on glide and bank", 
          ["trajectory: range change [%] for −20 % / +20 %", "L/D", "R_n", "H", "commands"], rows9)

    table("10. Conclusion 1: 30–60 km at Mach 5–15 means 1–6 MW/m² and 10–40 kPa",
          ["quantity", "paper", "USSA76, HGV-A1 nose (R_n 0.5 m)", "max-range optimum inside the band", "commands"],
          [["heat flux [MW/m²]", "1–6", f"{v('band.q_min_MW', '{:.3f}')}–{v('band.q_max_MW', '{:.2f}')}",
            f"{v('band.opt.q_min_MW', '{:.2f}')}–{v('band.opt.q_max_MW', '{:.2f}')}", ref("band.q_min_MW", "band.opt.q_max_MW")],
           ["dynamic pressure [kPa]", "10–40", f"{v('band.qbar_min_kPa', '{:.2f}')}–{v('band.qbar_max_kPa', '{:.0f}')}",
            f"{v('band.opt.qbar_min_kPa', '{:.1f}')}–{v('band.opt.qbar_max_kPa', '{:.1f}')}", ref("band.qbar_min_kPa")]])

    table("11. Conclusion 2, §1: the glide maximises range; ballistic maximises range trivially",
          ["trajectory", "hgvopt paper mode [km]", "3-DOF [km]", "optimum [km]", "commands"],
          [[n, v(f"paper.{n}.downrange_km"), v(f"3dof.{n}.downrange_km"), "", ref(f"paper.{n}.downrange_km", f"3dof.{n}.downrange_km")]
           for n in ("ballistic", "glide", "skip")] +
          [["glide-damped (feasible)", "", v("3dof.glide-damped.downrange_km"), "", ref("3dof.glide-damped.downrange_km")],
           ["maximum range under the limits", "", "", f"{v('opt.max-range.downrange_km')} (t_f {v('opt.max-range.time_s', '{:.0f}')} s)", ref("opt.max-range.downrange_km")]])
    add("The heuristic laws fly to the paper's floors (h ≤ 0 or V ≤ 500 m/s); the optimum ends at 25 km and "
        "1500 m/s, so the comparison favours the laws.\n")

    add("## Commands\n")
    add("Run from the repository root after building, with `OMP_NUM_THREADS=1`; `tools/claims.py` runs them all "
        "and does the arithmetic named in the tables.\n")
    for i, c in enumerate(cmds, 1):
        add(f"{i}. `{c}`")
    add("")
    return "\n".join(L)


def laws_all(d3):
    return ["ballistic", "glide", "skip", "bank-constant", "bank-sine", "bank-step"] + (["glide-damped"] if d3 else [])


def check(new, ref_path):
    ref = json.load(open(ref_path))["facts"]
    bad = 0
    for k, e in ref.items():
        if k not in new:
            continue  # e.g. the footprint in --quick
        a, b = new[k]["value"], e["value"]
        tol = TOL[e["kind"]]
        if not (a == b or (math.isnan(a) and math.isnan(b)) or abs(a - b) <= tol * max(abs(b), 1e-300)):
            print(f"claims.py: {k}: {a!r} != committed {b!r} (tolerance {tol:g} relative)", file=sys.stderr)
            bad += 1
    missing = [k for k in new if k not in ref]
    for k in missing:
        print(f"claims.py: {k}: not in {ref_path}", file=sys.stderr)
    print(f"claims.py: {len([k for k in ref if k in new])} numbers compared with {ref_path}: "
          f"{bad} differ, {len(missing)} new")
    return bad == 0 and not missing


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hgvopt", default="build/hgvopt")
    ap.add_argument("--out", default="results/claims")
    ap.add_argument("--report", default=None, help="default: OUT/../claims.md")
    ap.add_argument("--quick", action="store_true", help="skip the footprint")
    ap.add_argument("--check", metavar="CLAIMS_JSON")
    ap.add_argument("--render-only", action="store_true")
    a = ap.parse_args()
    report = a.report or os.path.join(os.path.dirname(os.path.abspath(a.out)), "claims.md")
    if a.render_only:
        data = json.load(open(os.path.join(a.out, "claims.json")))
    else:
        os.makedirs(a.out, exist_ok=True)
        r = Run(os.path.abspath(a.hgvopt), a.out)
        gather(r, a.quick)
        data = {"facts": r.facts, "commands": r.cmds}
        with open(os.path.join(a.out, "claims.json"), "w") as fh:
            json.dump(data, fh, indent=1, sort_keys=True)
            fh.write("\n")
        if not a.quick:
            figures(a.out, r.facts)
    if a.check:
        sys.exit(0 if check(data["facts"], a.check) else 1)
    with open(report, "w") as fh:
        fh.write(render(data))
    print(f"claims.py: wrote {report}")


if __name__ == "__main__":
    main()
