/* Cross-checks of a problem: values that are each valid but not together
 * (pairs, bounds, altitudes, step counts, the model at the initial state). */
#include "problem/problem_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Line of key i (0 when unset or when lines is NULL). */
static int line_of(const int *lines, int i)
{
    return lines ? lines[i] : 0;
}

hgv_status hgv_problem_cross_at(const hgv_problem *p, hgv_error *err, const int *lines, int i, const char *fmt,
                           ...)
{
    char msg[512], fk[KEYBUF];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(fk, sizeof fk, "%s.%s", hgv_problem_sec_names[hgv_problem_keys[i].sec], hgv_problem_keys[i].key);
    return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, line_of(lines, i), fk, "%s",
                            msg);
}

/* "30000 m", "-90 deg", "0.6": a value of key d for messages. */
const char *hgv_problem_show(const hgv_problem *p, const key_def *d, double v, char *buf, size_t size)
{
    int dim = hgv_problem_key_dim(p, d->dim);
    if (dim == HGV_DIM_ANGLE)
        snprintf(buf, size, "%.9g deg", v / DEG);
    else
        snprintf(buf, size, "%.9g%s%s", v, dim == HGV_DIM_NONE ? "" : " ", hgv_units_si((hgv_dim)dim));
    return buf;
}

/* Every KEY_min <= KEY_max of the table (vehicle lift and bank, [final],
 * [bounds], solve.final_time). */
static hgv_status check_pairs(const hgv_problem *p, const int *lines, hgv_error *err)
{
    for (int i = 0; i < hgv_problem_nkeys; i++) {
        size_t n = strlen(hgv_problem_keys[i].key);
        if (hgv_problem_keys[i].kind != K_NUM || SEC_NAMED(hgv_problem_keys[i].sec) || n < 5 || strcmp(hgv_problem_keys[i].key + n - 4, "_min"))
            continue;
        char hi_key[HGV_NAME_LEN];
        snprintf(hi_key, sizeof hi_key, "%.*s_max", (int)(n - 4), hgv_problem_keys[i].key);
        int j = hgv_problem_key_find(hgv_problem_keys[i].sec, hi_key);
        if (j < 0) continue;
        double lo = num_get(p, &hgv_problem_keys[i]), hi = num_get(p, &hgv_problem_keys[j]);
        if (!(lo > hi)) continue;
        int at =
            line_of(lines, i) || !line_of(lines, j) ? i : j; /* KEY_min, unless only KEY_max was written */
        char a[64], b[64];
        return hgv_problem_cross_at(p, err, lines, at, "%s = %s must not exceed %s = %s", hgv_problem_keys[i].key,
                        hgv_problem_show(p, &hgv_problem_keys[i], lo, a, sizeof a), hgv_problem_keys[j].key, hgv_problem_show(p, &hgv_problem_keys[j], hi, b, sizeof b));
    }
    return HGV_OK;
}

/* The initial state must lie within [bounds], and the [final] range must
 * meet it. */
static hgv_status check_in_bounds(const hgv_problem *p, const int *lines, hgv_error *err)
{
    for (int i = 0; i < hgv_problem_nkeys; i++) {
        const key_def *d = &hgv_problem_keys[i];
        int is_state = d->off >= offsetof(hgv_problem, x0) && d->off < offsetof(hgv_problem, x0) + sizeof p->x0;
        if (d->sec == SEC_INITIAL && is_state) { /* not [initial] lift / bank (problem_read.c) */
            int x = (int)((d->off - offsetof(hgv_problem, x0)) / sizeof(double));
            const hgv_bound *b = &p->xpath[x];
            char v[64], lo[64], hi[64];
            if (p->x0[x] < b->lo || p->x0[x] > b->hi)
                return hgv_problem_cross_at(p, err, lines, i, "%s lies outside [bounds] %s_min .. %s_max = %s .. %s",
                                hgv_problem_show(p, d, p->x0[x], v, sizeof v), d->key, d->key,
                                hgv_problem_show(p, d, b->lo, lo, sizeof lo), hgv_problem_show(p, d, b->hi, hi, sizeof hi));
        } else if (d->sec == SEC_FINAL && d->kind == K_FIXED) {
            int x = (int)((d->off - offsetof(hgv_problem, xf)) / sizeof(hgv_bound));
            const hgv_bound *f = &p->xf[x], *b = &p->xpath[x];
            if (f->lo <= b->hi && f->hi >= b->lo) continue;
            /* name KEY when it was written (or is fixed), else the bound at fault */
            int at = line_of(lines, i) || (!lines && f->lo == f->hi) ? i : f->lo > b->hi ? i + 1 : i + 2;
            char flo[64], fhi[64], lo[64], hi[64];
            return hgv_problem_cross_at(p, err, lines, at,
                            "final %s .. %s lies outside [bounds] %s_min .. %s_max = %s .. %s",
                            hgv_problem_show(p, d, f->lo, flo, sizeof flo), hgv_problem_show(p, d, f->hi, fhi, sizeof fhi), d->key,
                            d->key, hgv_problem_show(p, d, b->lo, lo, sizeof lo), hgv_problem_show(p, d, b->hi, hi, sizeof hi));
        }
    }
    return HGV_OK;
}

/* A flight of span / step RK4 steps ([simulate] max_time / step, [solve]
 * final_time_max / recheck_step) may take at most HGV_MAX_STEPS steps: no
 * problem file can ask for an endless simulation (or a step below the
 * resolution of t, where t + step == t). */
static hgv_status check_steps(const hgv_problem *p, const int *lines, hgv_error *err, int sec,
                              const char *span_key, const char *step_key)
{
    int i = hgv_problem_key_find(sec, span_key), j = hgv_problem_key_find(sec, step_key);
    double span = num_get(p, &hgv_problem_keys[i]), step = num_get(p, &hgv_problem_keys[j]);
    if (span / step <= HGV_MAX_STEPS) return HGV_OK;
    int at = line_of(lines, j) || !line_of(lines, i) ? j : i; /* the step, unless only the span was written */
    return hgv_problem_cross_at(p, err, lines, at,
                    "%s / %s = %.9g s / %.9g s is %.3g RK4 steps, more than %d: raise %s or lower %s",
                    span_key, step_key, span, step, span / step, HGV_MAX_STEPS, step_key, span_key);
}

/* r = R + h > 0: the start, and a fixed or bounded final altitude, lie
 * above the planet's centre. */
static hgv_status check_altitudes(const hgv_problem *p, const int *lines, hgv_error *err)
{
    double R = p->model.planet.radius;
    char h[64], r[64];
    int i = hgv_problem_key_find(SEC_INITIAL, "altitude");
    if (!(p->x0[HGV_X_H] > -R))
        return hgv_problem_cross_at(p, err, lines, i, "%s puts the start at or below the planet's centre (radius %s)",
                        hgv_problem_show(p, &hgv_problem_keys[i], p->x0[HGV_X_H], h, sizeof h), hgv_problem_show(p, &hgv_problem_keys[i], R, r, sizeof r));
    const hgv_bound *f = &p->xf[HGV_X_H];
    if (f->hi > -R) return HGV_OK;
    int fixed = hgv_problem_key_find(SEC_FINAL, "altitude"), at = line_of(lines, fixed) || !lines ? fixed : fixed + 2;
    return hgv_problem_cross_at(p, err, lines, at,
                    "a final altitude of at most %s lies at or below the planet's centre (radius %s)",
                    hgv_problem_show(p, &hgv_problem_keys[fixed], f->hi, h, sizeof h), hgv_problem_show(p, &hgv_problem_keys[fixed], R, r, sizeof r));
}

/* The model must give finite rates and path quantities at the initial
 * state, with the lift control at either bound and zero bank: a file whose
 * values are each finite but together absurd (V = 1e300 m/s, m = 1e-300 kg)
 * is bad input, reported here rather than as a non-finite evaluation at the
 * simulator's or optimiser's first step. */
static hgv_status check_initial_model(const hgv_problem *p, hgv_error *err)
{
    static const char *const xname[HGV_NX] = {"dh/dt", "dtheta/dt", "dphi/dt",
                                              "dV/dt", "dgamma/dt", "dpsi/dt"};
    static const char *const pname[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    const double lift[2] = {p->lift_min, p->lift_max};
    for (int b = 0; b < 2; b++) {
        double u[HGV_NU] = {lift[b], 0.0}, xdot[HGV_NX], path[HGV_NP];
        hgv_dynamics_eval_d(&p->model, p->x0, u, xdot, path);
        const char *bad = NULL;
        for (int i = 0; i < HGV_NX && !bad; i++)
            if (!isfinite(xdot[i])) bad = xname[i];
        for (int i = 0; i < HGV_NP && !bad; i++)
            if (!isfinite(path[i])) bad = pname[i];
        if (bad)
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, 0, "initial",
                                    "the model gives a non-finite %s at the initial state (lift control %s = "
                                    "%.9g, bank 0): some value is far outside any physical range",
                                    bad, b ? "lift_max" : "lift_min", lift[b]);
    }
    return HGV_OK;
}

/* Zones: smaller than a hemisphere's quarter (a circle of radius < pi R / 2,
 * so that its two sides are distinct), and the start outside every zone
 * below its ceiling (the path constraint would hold at no start). Messages
 * name the zone's header line. */
static hgv_status check_zones(const hgv_problem *p, hgv_error *err)
{
    double R = p->model.planet.radius;
    for (int z = 0; z < p->nzones; z++) {
        const hgv_zone *zn = &p->zones[z];
        char key[KEYBUF];
        snprintf(key, sizeof key, "zone.%s.radius", zn->name);
        if (!(zn->radius > 0.0) || !(zn->radius < 0.5 * M_PI * R))
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, zn->line, key,
                                    "must be > 0 and below a quarter of the planet's circumference (%.9g m), got %.9g m",
                                    0.5 * M_PI * R, zn->radius);
        snprintf(key, sizeof key, "zone.%s.latitude", zn->name);
        if (!(fabs(zn->latitude) <= 90.0 * DEG))
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, zn->line, key,
                                    "must lie between -90 deg and 90 deg, got %.9g deg", zn->latitude / DEG);
        double c = hgv_zone_clearance(R, zn, p->x0[HGV_X_THETA], p->x0[HGV_X_PHI]);
        if (c < 0.0 && p->x0[HGV_X_H] < zn->ceiling) {
            snprintf(key, sizeof key, "zone.%s", zn->name);
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, zn->line, key,
                                    "the initial position lies %.6g km inside the zone, below its ceiling",
                                    -c / 1e3);
        }
    }
    return HGV_OK;
}

double hgv_zone_cos_angle(const hgv_zone *z, double theta, double phi)
{
    return cos(phi) * cos(z->latitude) * cos(theta - z->longitude) + sin(phi) * sin(z->latitude);
}

double hgv_zone_clearance(double radius, const hgv_zone *z, double theta, double phi)
{
    double c = hgv_zone_cos_angle(z, theta, phi);
    return radius * acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c) - z->radius;
}

hgv_status hgv_problem_check_values(const hgv_problem *p, const int *lines, hgv_error *err)
{
    hgv_status st = check_pairs(p, lines, err);
    if (!st) st = check_in_bounds(p, lines, err);
    if (!st) st = check_altitudes(p, lines, err);
    if (!st) st = check_steps(p, lines, err, SEC_SIMULATE, "max_time", "step");
    if (!st) st = check_steps(p, lines, err, SEC_SOLVE, "final_time_max", "recheck_step");
    if (!st) st = check_initial_model(p, err);
    if (!st) st = check_zones(p, err);
    return st;
}
