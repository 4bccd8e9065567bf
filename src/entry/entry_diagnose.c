/* Failure diagnosis of the re-entry optimiser (entry.h, "Failure
 * diagnosis"): what can be found before Ipopt runs, and the sentence that
 * names the constraint, the time and the size of a failure after it. */
#include "entry/entry_diagnose.h"
#include "base/alloc.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define GRID 64        /* lift-control samples of a minimum over the controls */
#define GOLDEN_ITER 60 /* golden-section steps refining it (bracket shrinks 0.618^60 ~ 3e-13) */
#define REL_SLACK 1e-9 /* a check fails only beyond this relative margin (rounding) */

/* ---- quantities, units, words ------------------------------------------------------- */

typedef enum { Q_NONE, Q_LENGTH, Q_ANGLE, Q_SPEED, Q_HEAT, Q_PRESSURE, Q_LOAD, Q_TIME, Q_ENERGY } qkind;

static const char *si_unit(qkind k)
{
    static const char *u[] = {"", "m", "rad", "m/s", "W/m2", "Pa", "g", "s", "J/kg"};
    return u[k];
}

/* v (SI) as people read it: "80 km", "-2 deg", "5 MW/m2", "80 kPa", ... */
static const char *show(qkind k, double v, char *buf, size_t n)
{
    switch (k) {
    case Q_LENGTH:
        if (fabs(v) >= 1e3)
            snprintf(buf, n, "%.6g km", v / 1e3);
        else
            snprintf(buf, n, "%.4g m", v);
        break;
    case Q_ANGLE:
        snprintf(buf, n, "%.6g deg", v / DEG);
        break;
    case Q_SPEED:
        snprintf(buf, n, "%.6g m/s", v);
        break;
    case Q_HEAT:
        snprintf(buf, n, "%.4g MW/m2", v / 1e6);
        break;
    case Q_PRESSURE:
        snprintf(buf, n, "%.4g kPa", v / 1e3);
        break;
    case Q_LOAD:
        snprintf(buf, n, "%.4g g", v);
        break;
    case Q_TIME:
        snprintf(buf, n, "%.6g s", v);
        break;
    case Q_ENERGY:
        snprintf(buf, n, "%.6g MJ/kg", v / 1e6);
        break;
    case Q_NONE:
        snprintf(buf, n, "%.6g", v);
        break;
    }
    return buf;
}

static const char *const path_name[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
static const qkind path_kind[HGV_NP] = {Q_HEAT, Q_PRESSURE, Q_LOAD};
static const char *const state_name[HGV_NX] = {"altitude", "longitude",         "latitude",
                                               "speed",    "flight-path angle", "heading"};
static const char *const rate_name[HGV_NX] = {"dh/dt", "dtheta/dt", "dphi/dt",
                                              "dV/dt", "dgamma/dt", "dpsi/dt"};

static qkind state_kind(int i)
{
    return i == HGV_X_H ? Q_LENGTH : i == HGV_X_V ? Q_SPEED : Q_ANGLE;
}

static qkind control_kind(const hgv_problem *p, int j)
{
    return j == HGV_U_BANK || hgv_aero_control_is_alpha(&p->model.vehicle.aero) ? Q_ANGLE : Q_NONE;
}

const char *hgv_entry_diag_stage_name(hgv_diag_stage s)
{
    static const char *n[] = {"none", "precheck", "solve", "mesh", "recheck"};
    return (int)s >= 0 && s <= HGV_DIAG_RECHECK ? n[s] : "none";
}

/* ---- the record ----------------------------------------------------------------------- */

typedef struct {
    hgv_diag_stage stage;
    char constraint[64];
    double time, value, limit, excess;
    qkind unit;
} diag_fields;

static diag_fields fields(hgv_diag_stage stage, const char *constraint, double time, double value,
                          double limit, double excess, qkind unit)
{
    diag_fields f = {stage, "", time, value, limit, excess, unit};
    snprintf(f.constraint, sizeof f.constraint, "%s", constraint);
    return f;
}

/* Fill d (may be NULL) and err with st and the sentence. */
static hgv_status report(hgv_entry_diagnosis *d, hgv_error *err, hgv_status st, const diag_fields *f,
                         const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static hgv_status report(hgv_entry_diagnosis *d, hgv_error *err, hgv_status st, const diag_fields *f,
                         const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (d) {
        d->stage = f->stage;
        snprintf(d->constraint, sizeof d->constraint, "%s", f->constraint);
        d->time = f->time, d->value = f->value, d->limit = f->limit, d->excess = f->excess;
        snprintf(d->unit, sizeof d->unit, "%s", si_unit(f->unit));
        snprintf(d->message, sizeof d->message, "%s", msg);
    }
    return hgv_error_set(err, st, "hgv_entry_solve", "%s", msg);
}

/* ---- precheck: path limits for the best control ----------------------------------------- */

static double path_at(const hgv_problem *p, const double *x, double lift, int q)
{
    double u[HGV_NU] = {lift, 0.0}, f[HGV_NX], path[HGV_NP];
    hgv_dynamics_eval_d(&p->model, x, u, f, path);
    return path[q];
}

/* The smallest path quantity q at state x over the lift controls within
 * their bounds (bank does not enter q, qbar or n): a grid, then golden
 * section in the best grid cell. *arg gets the minimising control. */
static double min_over_lift(const hgv_problem *p, const double *x, int q, double *arg)
{
    double lo = p->lift_min, hi = p->lift_max, best = INFINITY, ub = lo;
    for (int k = 0; k <= GRID; k++) {
        double u = lo + (hi - lo) * k / GRID, v = path_at(p, x, u, q);
        if (!(v >= best)) best = v, ub = u; /* NaN wins: it must be reported */
    }
    double a = fmax(lo, ub - (hi - lo) / GRID), b = fmin(hi, ub + (hi - lo) / GRID),
           r = 0.5 * (sqrt(5.0) - 1.0);
    for (int it = 0; it < GOLDEN_ITER && isfinite(best); it++) {
        double c = b - r * (b - a), e = a + r * (b - a), vc = path_at(p, x, c, q), ve = path_at(p, x, e, q);
        if (vc < ve)
            b = e;
        else
            a = c;
        double m = vc < ve ? vc : ve;
        if (m < best) best = m, ub = vc < ve ? c : e;
    }
    *arg = ub;
    return best;
}

static const char *lift_range(const hgv_problem *p, char *buf, size_t n)
{
    char a[32], b[32];
    qkind k = control_kind(p, HGV_U_LIFT);
    snprintf(buf, n, "%s control in [%s, %s]", k == Q_ANGLE ? "angle-of-attack" : "lift-coefficient",
             show(k, p->lift_min, a, sizeof a), show(k, p->lift_max, b, sizeof b));
    return buf;
}

/* The entry state already above a limit, for every control in bounds. */
static hgv_status entry_limits(const hgv_problem *p, hgv_entry_diagnosis *d, hgv_error *err)
{
    for (int q = 0; q < HGV_NP; q++) {
        double lim = hgv_problem_leg_limit(p, 0, q), u; /* the first leg's */
        if (!isfinite(lim)) continue;
        double v = min_over_lift(p, p->x0, q, &u);
        char sv[32], sl[32], sh[32], sV[32], range[96];
        if (!isfinite(v)) {
            diag_fields f = fields(HGV_DIAG_PRECHECK, path_name[q], 0.0, v, lim, NAN, path_kind[q]);
            return report(d, err, HGV_ERR_EVAL, &f,
                          "the model gives a non-finite %s at the entry state (t = 0)", path_name[q]);
        }
        if (v <= lim * (1.0 + REL_SLACK)) continue;
        diag_fields f = fields(HGV_DIAG_PRECHECK, path_name[q], 0.0, v, lim, v - lim, path_kind[q]);
        return report(
            d, err, HGV_ERR_INFEASIBLE, &f,
            "the entry state already exceeds the %s limit: %s at t = 0 (h = %s, V = %s) against %s, "
            "and no %s brings it lower",
            path_name[q], show(path_kind[q], v, sv, sizeof sv), show(Q_LENGTH, p->x0[HGV_X_H], sh, sizeof sh),
            show(Q_SPEED, p->x0[HGV_X_V], sV, sizeof sV), show(path_kind[q], lim, sl, sizeof sl),
            lift_range(p, range, sizeof range));
    }
    return HGV_OK;
}

/* Final conditions that force a limit: every path quantity grows with the
 * density (falls with altitude) and with speed, so its least value over
 * the final box is at the highest altitude and the lowest speed. */
static hgv_status final_limits(const hgv_problem *p, const hgv_ocp *o, hgv_entry_diagnosis *d, hgv_error *err)
{
    double x[HGV_NX], u;
    memcpy(x, p->x0, sizeof x);
    x[HGV_X_H] = fmin(o->xf_hi[HGV_X_H], o->x_hi[HGV_X_H]);
    x[HGV_X_V] = fmax(o->xf_lo[HGV_X_V], o->x_lo[HGV_X_V]);
    if (!isfinite(x[HGV_X_H])) return HGV_OK;
    for (int q = 0; q < HGV_NP; q++) {
        double lim = hgv_problem_leg_limit(p, hgv_problem_nlegs(p) - 1, q); /* the last leg's */
        if (!isfinite(lim)) continue;
        double v = min_over_lift(p, x, q, &u);
        if (!isfinite(v) || !(v > lim * (1.0 + REL_SLACK)))
            continue; /* non-finite: the guess check names it */
        char sv[32], sl[32], sh[32], sV[32];
        diag_fields f = fields(HGV_DIAG_PRECHECK, path_name[q], NAN, v, lim, v - lim, path_kind[q]);
        return report(
            d, err, HGV_ERR_INFEASIBLE, &f,
            "the final conditions force the %s above its limit: at the end (altitude <= %s, speed >= "
            "%s) it is at least %s against %s, whatever the control",
            path_name[q], show(Q_LENGTH, x[HGV_X_H], sh, sizeof sh), show(Q_SPEED, x[HGV_X_V], sV, sizeof sV),
            show(path_kind[q], v, sv, sizeof sv), show(path_kind[q], lim, sl, sizeof sl));
    }
    return HGV_OK;
}

/* ---- precheck: energy and time ------------------------------------------------------------ */

/* 1 when C_D >= 0 for every lift control in bounds (sampled), so that drag
 * only removes energy: dE/dt = -D V / m <= 0 for E = V^2/2 + potential. */
static int drag_dissipates(const hgv_problem *p)
{
    const hgv_aero *a = &p->model.vehicle.aero;
    int nm = a->kind == HGV_AERO_TABLE ? a->table.nm : 1; /* a table: at each of its Mach values */
    for (int i = 0; i < nm; i++)
        for (int k = 0; k <= GRID; k++) {
            hgv_jet cl, cd;
            hgv_aero_coefficients(a, hgv_jet_const(p->lift_min + (p->lift_max - p->lift_min) * k / GRID),
                                  hgv_jet_const(a->kind == HGV_AERO_TABLE ? a->table.mach[i] : 0.0), &cl, &cd);
            if (!(cd.v >= 0.0)) return 0;
        }
    return 1;
}

static double energy_at(const hgv_problem *p, double h, double v)
{
    double x[HGV_NX];
    memcpy(x, p->x0, sizeof x);
    x[HGV_X_H] = h;
    x[HGV_X_V] = v;
    return hgv_specific_energy(&p->model, x);
}

/* The least final energy the final and path bounds allow (energy grows
 * with altitude and speed) against the entry energy. */
static hgv_status energy_reach(const hgv_problem *p, const hgv_ocp *o, hgv_entry_diagnosis *d, hgv_error *err)
{
    double h = fmax(o->xf_lo[HGV_X_H], o->x_lo[HGV_X_H]), v = fmax(o->xf_lo[HGV_X_V], o->x_lo[HGV_X_V]);
    double e0 = hgv_specific_energy(&p->model, p->x0), ef = energy_at(p, h, v);
    if (!(ef > e0 + REL_SLACK * fabs(e0))) return HGV_OK;
    char a[32], b[32], c[32], s0[32], sh[32], sv[32], se[32];
    diag_fields f = fields(HGV_DIAG_PRECHECK, "final specific energy", NAN, ef, e0, ef - e0, Q_ENERGY);
    return report(
        d, err, HGV_ERR_INFEASIBLE, &f,
        "the final state cannot be reached: with altitude >= %s and speed >= %s its specific energy is at "
        "least %s, above the entry state's %s (h = %s, V = %s) by %s, and drag only takes energy away",
        show(Q_LENGTH, h, a, sizeof a), show(Q_SPEED, v, b, sizeof b), show(Q_ENERGY, ef, c, sizeof c),
        show(Q_ENERGY, e0, s0, sizeof s0), show(Q_LENGTH, p->x0[HGV_X_H], sh, sizeof sh),
        show(Q_SPEED, p->x0[HGV_X_V], sv, sizeof sv), show(Q_ENERGY, ef - e0, se, sizeof se));
}

/* The altitude change to the final range cannot be flown within tf_hi at
 * the fastest speed the entry energy allows: V^2 <= 2 (E0 - potential at
 * the altitude floor), and |dh/dt| <= V. */
static hgv_status time_reach(const hgv_problem *p, const hgv_ocp *o, hgv_entry_diagnosis *d, hgv_error *err)
{
    double h0 = p->x0[HGV_X_H], flo = fmax(o->xf_lo[HGV_X_H], o->x_lo[HGV_X_H]);
    double fhi = fmin(o->xf_hi[HGV_X_H], o->x_hi[HGV_X_H]), dh = fmax(fmax(flo - h0, h0 - fhi), 0.0);
    double vmax =
        sqrt(fmax(2.0 * (hgv_specific_energy(&p->model, p->x0) - energy_at(p, o->x_lo[HGV_X_H], 0.0)), 0.0));
    vmax = fmin(vmax, o->x_hi[HGV_X_V]);
    if (!(dh > 0.0) || !(vmax > 0.0) || !isfinite(o->tf_hi)) return HGV_OK;
    double tmin = dh / vmax;
    if (!(tmin > o->tf_hi * (1.0 + REL_SLACK))) return HGV_OK;
    char a[32], b[32], c[32], e[32], g[32];
    diag_fields f =
        fields(HGV_DIAG_PRECHECK, "final-time upper bound", NAN, tmin, o->tf_hi, tmin - o->tf_hi, Q_TIME);
    return report(
        d, err, HGV_ERR_INFEASIBLE, &f,
        "the final altitude cannot be reached within final_time_max = %s: from %s it is %s away, at least "
        "%s at no more than %s (the fastest the entry energy allows)",
        show(Q_TIME, o->tf_hi, a, sizeof a), show(Q_LENGTH, h0, g, sizeof g), show(Q_LENGTH, dh, b, sizeof b),
        show(Q_TIME, tmin, e, sizeof e), show(Q_SPEED, vmax, c, sizeof c));
}

/* ---- precheck: bounds --------------------------------------------------------------------- */

/* "= v", ">= lo", "<= hi" or "lo .. hi" */
static void range_text(qkind k, double lo, double hi, char *buf, size_t n)
{
    char a[32], b[32];
    if (lo == hi)
        snprintf(buf, n, "= %s", show(k, lo, a, sizeof a));
    else if (!isfinite(hi))
        snprintf(buf, n, ">= %s", show(k, lo, a, sizeof a));
    else if (!isfinite(lo))
        snprintf(buf, n, "<= %s", show(k, hi, b, sizeof b));
    else
        snprintf(buf, n, "%s .. %s", show(k, lo, a, sizeof a), show(k, hi, b, sizeof b));
}

/* The initial state and the final range against the path bounds the solver
 * enforces ([bounds] within the safety bounds of entry.c); the parser has
 * already checked them against [bounds] alone. */
static hgv_status bounds_meet(const hgv_problem *p, const hgv_ocp *o, hgv_entry_diagnosis *d, hgv_error *err)
{
    for (int i = 0; i < HGV_NX; i++) {
        double lo = o->x_lo[i], hi = o->x_hi[i], flo = fmax(o->xf_lo[i], lo), fhi = fmin(o->xf_hi[i], hi);
        qkind k = state_kind(i);
        char a[32], b[32], c[32], e[32];
        const char *what = !(lo <= hi)                        ? "path"
                           : (p->x0[i] < lo || p->x0[i] > hi) ? "initial"
                           : flo > fhi                        ? "final"
                                                              : NULL;
        if (!what) continue;
        double v = what[0] == 'f'   ? (o->xf_lo[i] > hi ? o->xf_lo[i] : o->xf_hi[i])
                   : what[0] == 'i' ? p->x0[i]
                                    : lo;
        double lim = v > hi ? hi : lo;
        diag_fields f =
            fields(HGV_DIAG_PRECHECK, state_name[i], what[0] == 'i' ? 0.0 : NAN, v, lim, fabs(v - lim), k);
        if (what[0] == 'p')
            return report(
                d, err, HGV_ERR_INFEASIBLE, &f,
                "the path bounds of the %s are empty: [bounds] %s .. %s within the solver's safety bounds",
                state_name[i], show(k, p->xpath[i].lo, a, sizeof a), show(k, p->xpath[i].hi, b, sizeof b));
        char range[80];
        if (what[0] == 'i')
            range_text(k, p->x0[i], p->x0[i], range, sizeof range);
        else
            range_text(k, o->xf_lo[i], o->xf_hi[i], range, sizeof range);
        return report(
            d, err, HGV_ERR_INFEASIBLE, &f,
            "the %s %s %s lies outside the bounds the solver keeps along the path, %s .. %s ([bounds] "
            "within the safety bounds of entry.h)",
            what, state_name[i], range, show(k, lo, c, sizeof c), show(k, hi, e, sizeof e));
    }
    return HGV_OK;
}

hgv_status hgv_entry_precheck(const hgv_problem *p, hgv_entry_diagnosis *d, hgv_error *err)
{
    if (d) memset(d, 0, sizeof *d);
    if (!p) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "p is NULL");
    if (!p->has_solve)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, "solve",
                                "the problem has no [solve] section (objective = ...)");
    hgv_ocp o;
    hgv_ocp_init(&o, HGV_NX, HGV_NU, 0, 0);
    hgv_entry_state_bounds(p, &o);
    hgv_status st = bounds_meet(p, &o, d, err);
    if (!st) st = entry_limits(p, d, err);
    if (!st && drag_dissipates(p)) st = energy_reach(p, &o, d, err);
    if (!st && drag_dissipates(p)) st = time_reach(p, &o, d, err);
    if (!st) st = final_limits(p, &o, d, err);
    return st;
}

/* ---- evaluation failures ------------------------------------------------------------------- */

/* Path function j is a zone's side constraint (entry.h, "Holding a side"). */
static int side_path(const hgv_entry *e, int j)
{
    for (int z = 0; z < e->nzones; z++)
        if (e->zone[z].side && e->zone[z].side_path == j) return 1;
    return 0;
}

static void function_name(const hgv_entry *e, const hgv_colloc_eval_failure *f, char *buf, size_t n)
{
    switch (f->kind) {
    case HGV_EVALF_DYNAMICS:
        snprintf(buf, n, "%s", f->index >= 0 ? rate_name[f->index] : "state rate (the dynamics failed)");
        break;
    case HGV_EVALF_PATH:
        snprintf(buf, n, "%s", f->index < e->npath ? path_name[e->path_quantity[f->index]]
                               : f->index == e->path_equilibrium ? "equilibrium glide residual"
                               : side_path(e, f->index)           ? "keep-out zone side constraint"
                                                                  : "keep-out zone constraint");
        break;
    case HGV_EVALF_LAGRANGE:
        snprintf(buf, n, "heat-load integrand");
        break;
    case HGV_EVALF_MAYER:
        snprintf(buf, n, "objective");
        break;
    case HGV_EVALF_ENDPOINT:
        snprintf(buf, n, "end-point function %d", f->index);
        break;
    case HGV_EVALF_NONE:
        snprintf(buf, n, "nothing");
        break;
    }
}

/* "a non-finite dV/dt (nan) at t = 12 s of the initial guess (point 5 of
 * 201: h = ..., V = ..., gamma = ...; lift ..., bank ...)" */
static hgv_status eval_report(const hgv_problem *p, const hgv_entry *e, const hgv_colloc_eval_failure *f,
                              int npoints, const char *where, hgv_diag_stage stage, const char *prefix,
                              hgv_entry_diagnosis *d, hgv_error *err)
{
    char fn[64], sh[32], sv[32], sg[32], sl[32], sb[32];
    double u[HGV_NU];
    hgv_entry_controls(e, f->x, f->u, u);
    function_name(e, f, fn, sizeof fn);
    diag_fields fd = fields(stage, fn, f->t, f->value, NAN, NAN, Q_NONE);
    return report(
        d, err, HGV_ERR_EVAL, &fd,
        "%sthe model gives a non-finite %s%s (%g) at t = %.6g s of %s (collocation point %d of %d: h = %s, "
        "V = %s, gamma = %s; lift control %s, bank %s)",
        prefix, f->derivative ? "derivative of " : "", fn, f->value, f->t, where,
        f->point >= 0 ? f->point : npoints - 1, npoints, show(Q_LENGTH, f->x[HGV_X_H], sh, sizeof sh),
        show(Q_SPEED, f->x[HGV_X_V], sv, sizeof sv), show(Q_ANGLE, f->x[HGV_X_GAMMA], sg, sizeof sg),
        show(control_kind(p, HGV_U_LIFT), u[HGV_U_LIFT], sl, sizeof sl), show(Q_ANGLE, u[HGV_U_BANK], sb, sizeof sb));
}

hgv_status hgv_entry_check_guess(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                 hgv_entry_diagnosis *d, hgv_error *err)
{
    hgv_colloc_eval_failure f;
    hgv_colloc_sizes sz;
    hgv_colloc_find_eval_failure(c, NULL, &f);
    if (f.kind == HGV_EVALF_NONE) return HGV_OK;
    hgv_colloc_get_sizes(c, &sz);
    return eval_report(p, e, &f, sz.npoints, "the initial guess", HGV_DIAG_PRECHECK, "", d, err);
}

/* ---- Ipopt's last point -------------------------------------------------------------------- */

/* The violated bound of v: the lower one when below it. */
static double violated_bound(const hgv_colloc_violation *v)
{
    return v->value < v->lo ? v->lo : v->hi;
}

static const char *side(const hgv_colloc_violation *v)
{
    return v->value < v->lo ? "below" : "above";
}

/* name, unit and the sentence of violation v of the entry OCP. */
static void describe(const hgv_problem *p, const hgv_entry *e, const hgv_ocp *o, int npoints,
                     const hgv_colloc_violation *v, diag_fields *f, char *buf, size_t n)
{
    char *name = f->constraint, a[32], b[32], c[32];
    const char *where = v->point == 0 ? "initial " : v->point == npoints - 1 ? "final " : "";
    f->time = v->t, f->value = v->value, f->limit = violated_bound(v), f->excess = v->excess;
    switch (v->kind) {
    case HGV_VIOL_DEFECT:
        f->unit = state_kind(v->index), f->limit = 0.0;
        snprintf(name, sizeof f->constraint, "dynamics of %s", state_name[v->index]);
        snprintf(buf, n, "the %s do not hold on mesh interval %d (t = %.6g .. %.6g s): its %s defect is %s",
                 name, v->interval, v->t, v->t_end,
                 p->method == HGV_METHOD_TRAPEZOIDAL ? "trapezoidal"
                 : hgv_method_degree(p->method)      ? "Radau"
                 : v->midpoint                       ? "interpolation"
                                                     : "Simpson",
                 show(f->unit, v->value, a, sizeof a));
        break;
    case HGV_VIOL_PATH:
        if (v->index >= e->npath) { /* equilibrium glide (in g0) or a zone (its cosine residual) */
            f->unit = Q_NONE;
            snprintf(name, sizeof f->constraint, "%s", o->path_name[v->index]);
            snprintf(buf, n, "%s constraint at t = %.6g s is %s its bound by %.3g (%s)", name, v->t, side(v),
                     v->excess, v->index == e->path_equilibrium ? "in g0"
                     : side_path(e, v->index)         ? "in sin(cross-track angle)"
                                                      : "in cos(central angle)");
            break;
        }
        f->unit = path_kind[e->path_quantity[v->index]];
        snprintf(name, sizeof f->constraint, "%s", path_name[e->path_quantity[v->index]]);
        snprintf(buf, n, "%s %s at t = %.6g s is %s its limit %s by %s (%.3g%%)", name,
                 show(f->unit, v->value, a, sizeof a), v->t, side(v), show(f->unit, f->limit, b, sizeof b),
                 show(f->unit, v->excess, c, sizeof c), 100.0 * v->excess / fabs(f->limit));
        break;
    case HGV_VIOL_STATE:
    case HGV_VIOL_CONTROL:
        f->unit = v->kind == HGV_VIOL_STATE ? state_kind(v->index) : control_kind(p, v->index);
        snprintf(name, sizeof f->constraint, "%s%s", where,
                 v->kind == HGV_VIOL_STATE ? state_name[v->index] : o->u_name[v->index]);
        snprintf(buf, n, "%s %s at t = %.6g s is %s its bound %s by %s", name,
                 show(f->unit, v->value, a, sizeof a), v->t, side(v), show(f->unit, f->limit, b, sizeof b),
                 show(f->unit, v->excess, c, sizeof c));
        break;
    case HGV_VIOL_TIME:
        f->unit = Q_TIME;
        snprintf(name, sizeof f->constraint, "final time");
        snprintf(buf, n, "the final time %.6g s is %s its bound %.6g s by %.3g s", v->value, side(v),
                 f->limit, v->excess);
        break;
    case HGV_VIOL_END:
        f->unit = Q_NONE;
        snprintf(name, sizeof f->constraint, "end-point function %d", v->index);
        snprintf(buf, n, "%s = %g is %s its bound %g by %g", name, v->value, side(v), f->limit, v->excess);
        break;
    case HGV_VIOL_NONE:
        f->unit = Q_NONE, f->time = f->value = f->limit = f->excess = NAN;
        snprintf(name, sizeof f->constraint, "none");
        snprintf(buf, n, "none: every constraint and bound holds at Ipopt's last point");
        break;
    }
}

hgv_status hgv_entry_diagnose_solve(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                    const hgv_colloc_result *r, hgv_status st, hgv_entry_diagnosis *d,
                                    hgv_error *err)
{
    char ipopt[512], what[300];
    snprintf(ipopt, sizeof ipopt, "%s", err ? err->message : "");
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    if (st == HGV_ERR_EVAL) {
        hgv_colloc_eval_failure f;
        hgv_colloc_find_eval_failure(c, r->z && r->npoints > 0 ? r->z : NULL, &f);
        const char *where = r->z && r->npoints > 0 ? "Ipopt's last point" : "the initial guess";
        if (f.kind == HGV_EVALF_NONE) hgv_colloc_find_eval_failure(c, NULL, &f), where = "the initial guess";
        snprintf(what, sizeof what, "%.250s; ", ipopt);
        if (f.kind != HGV_EVALF_NONE)
            return eval_report(p, e, &f, sz.npoints, where, HGV_DIAG_SOLVE, what, d, err);
    }
    hgv_colloc_violation v;
    diag_fields f = fields(HGV_DIAG_SOLVE, "none", NAN, NAN, NAN, NAN, Q_NONE);
    hgv_status vs = r->z && r->npoints > 0 ? hgv_colloc_worst_violation(c, r->z, &v) : HGV_ERR_EVAL;
    if (vs == HGV_ERR_NOMEM)
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the diagnosis");
    if (vs != HGV_OK) return report(d, err, st, &f, "%s", ipopt);
    describe(p, e, hgv_colloc_get_ocp(c), sz.npoints, &v, &f, what, sizeof what);
    return report(d, err, st, &f, "%.250s; the largest remaining violation: %s", ipopt, what);
}

/* ---- mesh and recheck ----------------------------------------------------------------------- */

void hgv_entry_diagnose_mesh(const hgv_mesh_history *hist, const hgv_colloc_result *r, hgv_status st,
                             hgv_entry_diagnosis *d, hgv_error *err)
{
    const hgv_mesh_pass *ps = &hist->pass[hist->npasses - 1];
    int k = ps->worst >= 0 ? ps->worst : 0;
    char msg[512];
    snprintf(msg, sizeof msg, "%s", err ? err->message : "mesh refinement failed");
    diag_fields f = fields(HGV_DIAG_MESH, "mesh error", r->t[hgv_colloc_result_point(r, k)], ps->max_error, hist->tolerance,
                           ps->max_error - hist->tolerance, Q_NONE);
    if (st != HGV_ERR_NOT_CONVERGED) /* the estimate or the next pass's set-up failed: err says where */
        f = fields(HGV_DIAG_MESH, "mesh refinement", NAN, NAN, NAN, NAN, Q_NONE);
    report(d, err, st, &f, "%s", msg);
}

void hgv_entry_diagnose_recheck(const hgv_problem *p, const hgv_recheck *rc, hgv_entry_diagnosis *d,
                                hgv_error *err)
{
    char msg[512];
    hgv_recheck_explain(p, rc, msg, sizeof msg);
    diag_fields f = fields(HGV_DIAG_RECHECK, "re-flown final state", rc->final.t, rc->relative_error,
                           p->recheck_tolerance, rc->relative_error - p->recheck_tolerance, Q_NONE);
    if (rc->reason != HGV_STOP_TIME) {
        snprintf(f.constraint, sizeof f.constraint, "re-flown trajectory");
        f.value = f.limit = f.excess = NAN;
    } else if (rc->relative_error <= p->recheck_tolerance && rc->zone_violation > p->recheck_path_tolerance &&
               rc->zone_violation >= rc->max_path_violation) {
        int z = 0;
        for (int j = 1; j < rc->nzones; j++)
            if (rc->zone_clearance[j] / p->zones[j].radius < rc->zone_clearance[z] / p->zones[z].radius) z = j;
        double lim = -p->recheck_path_tolerance * p->zones[z].radius; /* the clearance allowed */
        f = fields(HGV_DIAG_RECHECK, "keep-out zone", rc->zone_clearance_time[z], rc->zone_clearance[z], lim,
                   lim - rc->zone_clearance[z], Q_LENGTH);
        snprintf(f.constraint, sizeof f.constraint, "zone %s", p->zones[z].name);
    } else if (rc->relative_error <= p->recheck_tolerance) {
        int q = 0;
        for (int j = 1; j < HGV_NP; j++)
            if (rc->path_violation[j] > rc->path_violation[q]) q = j;
        double lim = rc->path_limit[q];
        f = fields(HGV_DIAG_RECHECK, path_name[q], rc->path_worst_time[q], rc->path_worst[q], lim,
                   rc->path_worst[q] - lim, path_kind[q]);
    }
    report(d, err, HGV_ERR_RECHECK, &f, "%s", msg);
}
