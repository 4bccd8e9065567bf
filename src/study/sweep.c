/* Constraint-boundary sweeps (study.h): a grid of values of one or more
 * problem keys, solved as warm-started chains along the last axis, and the
 * table of how the optimum and its active constraints move.
 *
 * Slope of the optimum O (the objective in its natural sign) with respect
 * to a varied key K at point i:
 *  - from the multipliers, when K has one: a path limit (limits.*:
 *    dJ/dK = sum over the collocation points of path_mult, the limit being
 *    shared by all of them), an initial value (initial.*: the bound
 *    multiplier of the fixed x(0), i.e. the costate lambda(0)), a final
 *    value or bound (final.*: the bound multiplier of x(tf); an inactive
 *    final bound has slope 0). dO/dK = -dJ/dK when O is maximised.
 *  - from the neighbouring points along K's axis: the central difference
 *    (O+ - O-) / (K+ - K-), one-sided at the ends of the axis.
 * FD error estimate e: central with the points two steps away usable too:
 * |D_h - D_2h| / 3, Richardson's estimate of the O(h^2) error of the
 * central difference D_h (D_2h: the central difference over +-2 steps; for
 * a smooth O, D_2h - D_h = 3 c h^2 while D_h's error is c h^2); central
 * without them: |s+ - s-| / 2, half the spread of the two one-sided slopes
 * (O(h |O''|), above the O(h^2) error); one-sided at the ends of the axis:
 * |s1 - s2|, the change to the next slope out. All three are large across
 * a kink, where a constraint switches on or off between the points used. Plus the solver's noise: each
 * objective is good to about 1e-8 relative (Ipopt tol 1e-8), so 1e-8 (|O_a| + |O_b|) / |K_b - K_a|. The
 * slopes disagree when |mult - fd| > max(5 % of the larger, 2 e, e_m), e_m = 1e-5 |O| / |K|: the multipliers
 * of an inactive limit are not 0 but ~ mu / slack at every point (Ipopt's barrier mu ~ 1e-9 at tol 1e-8,
 * slacks ~ 0.3 of the scaled limit), which sums over ~200 points to
 * ~ 1e-6 |O| / |K| (measured: 3e-7 .. 8e-7 m per W/m2 on HGV-A1, whose
 * elasticity dO/dK K / O is then ~ 1e-6); below the slope that moves O by
 * 1e-5 of itself for a 100 % change of K both slopes are 0. */
#include "base/alloc.h"
#include "study/study_impl.h"
#include "hgvopt/sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_POINTS 1000000
#define SLOPE_REL 0.05    /* agreement: 5 % ... */
#define SLOPE_FD_MULT 2.0 /* ... or twice the FD error estimate */
#define OBJ_REL 1e-8      /* relative accuracy of one optimum (Ipopt tol) */
#define MULT_REL 1e-5     /* slopes below 1e-5 |O| / |K| are 0 (see above) */
#define BOUND_REL 1e-6    /* a final state within this of a bound sits on it */

static const char *const state_name[HGV_NX] = {"altitude", "longitude",         "latitude",
                                               "velocity", "flight_path_angle", "heading"};

/* ---- building ------------------------------------------------------------------------ */

static double axis_value(const hgv_sweep_axis *a, int k)
{
    if (a->steps == 1) return a->from;
    if (k == a->steps - 1) return a->to; /* exactly, not from + (to - from) * 1 */
    return a->from + (a->to - a->from) * k / (a->steps - 1);
}

/* Every value of every axis must be accepted by the problem on its own. */
static hgv_status check_axes(const hgv_problem *p, const hgv_sweep_axis *axes, int naxes, hgv_error *err)
{
    if (naxes < 1 || naxes > HGV_SWEEP_MAX_AXES)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep_build", "a sweep takes 1 .. %d keys, got %d",
                             HGV_SWEEP_MAX_AXES, naxes);
    hgv_problem *q = hgv_malloc(sizeof *q);
    if (!q) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_sweep_build", "no memory");
    hgv_status st = HGV_OK;
    long total = 1;
    for (int a = 0; a < naxes && st == HGV_OK; a++) {
        total *= axes[a].steps;
        if (axes[a].steps < 1 || total > MAX_POINTS)
            st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep_build", "%s: 1 .. %d points in all",
                               axes[a].key, MAX_POINTS);
        for (int b = 0; b < a && st == HGV_OK; b++)
            if (!strcmp(axes[a].key, axes[b].key))
                st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep_build", "%s is varied twice", axes[a].key);
        for (int k = 0; k < axes[a].steps && st == HGV_OK; k++) {
            *q = *p;
            st = hgv_problem_set_number(q, axes[a].key, axis_value(&axes[a], k), err);
        }
    }
    hgv_free(q);
    return st;
}

static hgv_status set_meta(hgv_study *s, const hgv_problem *p, const hgv_sweep_axis *axes, int naxes,
                           int chain, hgv_error *err)
{
    json_t *ax = json_array();
    for (int a = 0; a < naxes; a++)
        json_array_append_new(ax, json_pack("{s:s, s:f, s:f, s:i, s:s, s:f, s:s}", "key", axes[a].key, "from",
                                            axes[a].from, "to", axes[a].to, "steps", axes[a].steps, "unit",
                                            axes[a].unit, "unit_scale", axes[a].unit_scale, "si_unit",
                                            axes[a].si_unit));
    json_t *m =
        json_pack("{s:o, s:i, s:s, s:s, s:s}", "axes", ax, "chain", chain, "problem", p->name, "objective",
                  hgv_objective_name(p->objective), "objective_unit", hgv_entry_objective_unit(p->objective));
    char *text = m ? json_dumps(m, JSON_COMPACT | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(m);
    hgv_status st = text ? hgv_study_set_meta(s, text, err)
                         : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_sweep_build", "no memory");
    free(text);
    return st;
}

hgv_status hgv_sweep_build(hgv_study *s, const hgv_problem *p, const hgv_sweep_axis *axes, int naxes,
                           int chain, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    hgv_status st = check_axes(p, axes, naxes, err);
    if (st == HGV_OK) st = hgv_study_init(s, "sweep", p, err);
    s->warm_multipliers = 1; /* chains: the neighbour's multipliers too (study.h) */
    s->infer = HGV_STUDY_INFER_OPTIMUM;
    long total = 1;
    for (int a = 0; st == HGV_OK && a < naxes; a++)
        total *= axes[a].steps;
    int inner = axes[naxes - 1].steps;
    for (long i = 0; st == HGV_OK && i < total; i++) {
        hgv_study_point pt;
        hgv_study_point_init(&pt);
        long rest = i;
        for (int a = naxes - 1; a >= 0 && st == HGV_OK; a--) { /* row-major: the last axis varies fastest */
            int k = (int)(rest % axes[a].steps);
            rest /= axes[a].steps;
            pt.ov[a].value = axis_value(&axes[a], k);
            snprintf(pt.ov[a].key, sizeof pt.ov[a].key, "%s", axes[a].key);
        }
        pt.noverrides = naxes;
        int k_in = (int)(i % inner);
        pt.chain_start = chain > 0 ? k_in % chain == 0 : k_in == 0;
        st = hgv_study_add(s, &pt, err);
    }
    if (st == HGV_OK) st = set_meta(s, p, axes, naxes, chain, err);
    if (st) hgv_study_free(s);
    return st;
}

/* ---- reading the meta back ---------------------------------------------------------------- */

typedef hgv_sweep_info sweep_meta;

hgv_status hgv_sweep_info_get(const hgv_study *s, hgv_sweep_info *m, hgv_error *err)
{
    memset(m, 0, sizeof *m);
    json_t *root = hgv_study_meta(s), *ax = json_object_get(root, "axes");
    const char *obj = "", *unit = "", *prob = "";
    json_unpack(root, "{s?s, s?s, s?s}", "objective", &obj, "objective_unit", &unit, "problem", &prob);
    snprintf(m->objective, sizeof m->objective, "%s", obj);
    snprintf(m->objective_unit, sizeof m->objective_unit, "%s", unit);
    snprintf(m->problem, sizeof m->problem, "%s", prob);
    m->naxes = (int)json_array_size(ax);
    hgv_status st = m->naxes >= 1 && m->naxes <= HGV_SWEEP_MAX_AXES
                        ? HGV_OK
                        : hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep", "the study has no sweep axes");
    for (int a = 0; a < m->naxes && st == HGV_OK; a++) {
        hgv_sweep_axis *x = &m->axes[a];
        const char *key, *u = "", *si = "";
        if (json_unpack(json_array_get(ax, a), "{s:s, s:F, s:F, s:i, s?s, s?F, s?s}", "key", &key, "from",
                        &x->from, "to", &x->to, "steps", &x->steps, "unit", &u, "unit_scale", &x->unit_scale,
                        "si_unit", &si) ||
            x->steps < 1)
            st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep", "sweep axis %d is malformed", a);
        snprintf(x->key, sizeof x->key, "%s", st == HGV_OK ? key : "");
        snprintf(x->unit, sizeof x->unit, "%s", u);
        snprintf(x->si_unit, sizeof x->si_unit, "%s", si);
    }
    long stride = 1, total = 1;
    for (int a = m->naxes - 1; a >= 0 && st == HGV_OK; a--) {
        m->stride[a] = stride;
        stride *= m->axes[a].steps;
        total *= m->axes[a].steps;
    }
    if (st == HGV_OK && total != s->npoints)
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_sweep", "the axes make %ld points, the study has %d",
                           total, s->npoints);
    json_decref(root);
    return st;
}

/* ---- slopes --------------------------------------------------------------------------------- */

static int converged(const hgv_study_record *r)
{
    return r->present && (r->status == HGV_OK || r->status == HGV_ERR_RECHECK) &&
           isfinite(r->objective_value);
}

static int state_of(const char *name)
{
    for (int k = 0; k < HGV_NX; k++)
        if (!strcmp(name, state_name[k])) return k;
    return -1;
}

/* dJ/dK from the multipliers (sweep.c header), or NAN. */
static double dJ_dkey(const char *key, const hgv_study_record *r, double value)
{
    for (int q = 0; q < HGV_NP; q++) {
        char k[64];
        snprintf(k, sizeof k, "limits.%s", hgv_study_path_key[q]);
        if (!strcmp(key, k)) return isfinite(r->c[q].limit) ? r->c[q].dJ_dlimit : NAN;
    }
    if (!strncmp(key, "initial.", 8)) {
        int k = state_of(key + 8);
        return k >= 0 ? r->dJ_dinitial[k] : NAN;
    }
    if (strncmp(key, "final.", 6)) return NAN;
    char name[64];
    snprintf(name, sizeof name, "%s", key + 6);
    size_t n = strlen(name);
    int bound = n > 4 && (!strcmp(name + n - 4, "_min") || !strcmp(name + n - 4, "_max"));
    if (bound) name[n - 4] = '\0';
    int k = state_of(name);
    if (k < 0) return NAN;
    double xf = r->final_state[k];
    if (bound && !(fabs(xf - value) <= BOUND_REL * fmax(fabs(value), 1.0)))
        return 0.0; /* not on this bound */
    return r->dJ_dfinal[k];
}

/* Neighbour of point i at offset d along axis a (or -1). */
static int neighbour(const sweep_meta *m, int a, int i, int d)
{
    long k = (i / m->stride[a]) % m->axes[a].steps + d;
    return k >= 0 && k < m->axes[a].steps ? (int)(i + d * m->stride[a]) : -1;
}

static double value_of(const hgv_study *s, int i, int a)
{
    return s->points[i].ov[a].value;
}

/* Difference quotient between points i and j (both converged). */
static double quotient(const hgv_study *s, const hgv_study_record *recs, int a, int i, int j, double *noise)
{
    double dv = value_of(s, j, a) - value_of(s, i, a);
    *noise = OBJ_REL * (fabs(recs[i].objective_value) + fabs(recs[j].objective_value)) / fabs(dv);
    return (recs[j].objective_value - recs[i].objective_value) / dv;
}

static int usable(const hgv_study_record *recs, int j)
{
    return j >= 0 && converged(&recs[j]);
}

/* fd slope and its error at point i along axis a (sweep.c header). */
static void fd_slope(const hgv_study *s, const sweep_meta *m, const hgv_study_record *recs, int a, int i,
                     hgv_sweep_slope *out)
{
    int lo = neighbour(m, a, i, -1), hi = neighbour(m, a, i, 1);
    double n1, n2;
    out->fd = out->fd_error = NAN;
    if (usable(recs, lo) && usable(recs, hi)) {
        out->fd = quotient(s, recs, a, lo, hi, &n1);
        int lo2 = neighbour(m, a, i, -2), hi2 = neighbour(m, a, i, 2);
        if (usable(recs, lo2) && usable(recs, hi2)) { /* Richardson: D_h - D_2h = 3/4 of D_2h's error */
            out->fd_error = fabs(out->fd - quotient(s, recs, a, lo2, hi2, &n2)) / 3.0 + n1;
            return;
        }
        double sm = quotient(s, recs, a, lo, i, &n2), sp = quotient(s, recs, a, i, hi, &n2);
        out->fd_error = 0.5 * fabs(sp - sm) + n1;
        return;
    }
    int d = usable(recs, hi) ? 1 : usable(recs, lo) ? -1 : 0;
    if (!d) return;
    int j = d > 0 ? hi : lo, k = neighbour(m, a, j, d);
    out->fd = quotient(s, recs, a, i, j, &n1);
    if (usable(recs, k)) out->fd_error = fabs(quotient(s, recs, a, j, k, &n2) - out->fd) + n1;
}

hgv_status hgv_sweep_slopes(const hgv_study *s, const hgv_study_record *recs, hgv_sweep_slope *slopes,
                            hgv_error *err)
{
    sweep_meta m;
    hgv_status st = hgv_sweep_info_get(s, &m, err);
    if (st) return st;
    for (int i = 0; i < s->npoints; i++)
        for (int a = 0; a < m.naxes; a++) {
            hgv_sweep_slope *o = &slopes[(size_t)i * m.naxes + a];
            memset(o, 0, sizeof *o);
            o->multiplier = o->fd = o->fd_error = NAN;
            if (!converged(&recs[i])) continue;
            double sign = recs[i].minimise ? 1.0 : -1.0; /* O = J or -J */
            o->multiplier = sign * dJ_dkey(m.axes[a].key, &recs[i], value_of(s, i, a)) + 0.0;
            fd_slope(s, &m, recs, a, i, o);
            o->checked = isfinite(o->multiplier) && isfinite(o->fd) && isfinite(o->fd_error);
            double v = value_of(s, i, a),
                   floor = MULT_REL * fabs(recs[i].objective_value) / fmax(fabs(v), 1e-300);
            double tol = fmax(
                fmax(SLOPE_REL * fmax(fabs(o->multiplier), fabs(o->fd)), SLOPE_FD_MULT * o->fd_error), floor);
            o->agree = o->checked && fabs(o->multiplier - o->fd) <= tol;
        }
    return HGV_OK;
}

/* ---- the table ---------------------------------------------------------------------------------- */

/* "_W_m2" for "W/m2" (column names), "" for a dimensionless key. */
static void unit_suffix(const char *u, char *buf, size_t size)
{
    snprintf(buf, size, "%s%s", *u ? "_" : "", u);
    for (char *c = buf; *c; c++)
        if (*c == '/' || *c == ' ' || *c == '^') *c = '_';
}

static void header(FILE *f, const sweep_meta *m)
{
    fprintf(f, "index");
    for (int a = 0; a < m->naxes; a++) {
        char u[24];
        unit_suffix(m->axes[a].si_unit, u, sizeof u);
        fprintf(f, ",%s%s", m->axes[a].key, u);
    }
    fprintf(f,
            ",status,objective_%s,iterations,warm_from,implied_by,downrange_m,crossrange_m,final_time_s,recheck_error,"
            "recheck_path_excess",
            m->objective_unit);
    for (int q = 0; q < HGV_NP; q++) {
        const char *k = hgv_study_path_key[q], *u = hgv_study_path_unit[q];
        fprintf(f, ",%s_limit_%s,%s_peak_%s,%s_active_points,%s_active_start_s,%s_active_end_s", k, u, k, u,
                k, k, k);
    }
    for (int a = 0; a < m->naxes; a++) {
        const char *k = m->axes[a].key;
        fprintf(f, ",slope_multiplier_%s,slope_neighbours_%s,slope_neighbours_error_%s,slope_check_%s", k, k,
                k, k);
    }
    fprintf(f, ",solve_time_s,total_time_s\n");
}

static const char *check_word(const hgv_sweep_slope *sl)
{
    return !sl->checked ? "" : sl->agree ? "agree" : "DISAGREE";
}

static void row(FILE *f, const hgv_study *s, const sweep_meta *m, const hgv_study_record *r,
                const hgv_sweep_slope *sl)
{
    fprintf(f, "%d", r->index);
    for (int a = 0; a < m->naxes; a++)
        fprintf(f, ",%.10g", value_of(s, r->index, a));
    fprintf(f, ",%s,", r->present ? hgv_study_status_token(r->status) : "missing");
    hgv_study_csv_num(f, r->objective_value);
    fprintf(f, ",%d,%d,%d", r->iterations, r->warm_from, r->implied_by);
    const double v[] = {r->downrange, r->crossrange, r->final_time, r->recheck_error, r->recheck_path_excess};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
        fputc(',', f), hgv_study_csv_num(f, v[k]);
    for (int q = 0; q < HGV_NP; q++) {
        const hgv_study_constraint *c = &r->c[q];
        fputc(',', f), hgv_study_csv_num(f, c->limit);
        fputc(',', f), hgv_study_csv_num(f, c->peak);
        fprintf(f, ",%d,", c->active_points);
        hgv_study_csv_num(f, c->active_start);
        fputc(',', f), hgv_study_csv_num(f, c->active_end);
    }
    for (int a = 0; a < m->naxes; a++) {
        fputc(',', f), hgv_study_csv_num(f, sl[a].multiplier);
        fputc(',', f), hgv_study_csv_num(f, sl[a].fd);
        fputc(',', f), hgv_study_csv_num(f, sl[a].fd_error);
        fprintf(f, ",%s", check_word(&sl[a]));
    }
    fputc(',', f), hgv_study_csv_num(f, r->solve_time_s);
    fputc(',', f), hgv_study_csv_num(f, r->total_time_s);
    fputc('\n', f);
}

static hgv_status write_table(const char *out, const hgv_study *s, const sweep_meta *m,
                              const hgv_study_record *recs, const hgv_sweep_slope *slopes, hgv_error *err)
{
    char path[1100];
    hgv_study_text t;
    hgv_status st = hgv_study_path(path, sizeof path, out, "table.csv", err);
    if (st == HGV_OK) st = hgv_study_text_open(&t, err);
    if (st) return st;
    header(t.f, m);
    for (int i = 0; i < s->npoints; i++)
        row(t.f, s, m, &recs[i], slopes + (size_t)i * m->naxes);
    return hgv_study_text_commit(&t, path, err);
}

/* ---- the summary ------------------------------------------------------------------------------------ */

static json_t *active_json(const hgv_study_record *r)
{
    json_t *a = json_array();
    for (int q = 0; q < HGV_NP; q++)
        if (r->c[q].active_points > 0)
            json_array_append_new(a, json_pack("{s:s, s:i, s:o, s:o}", "constraint", hgv_study_path_key[q],
                                               "points", r->c[q].active_points, "start_s",
                                               hgv_study_json_num(r->c[q].active_start), "end_s",
                                               hgv_study_json_num(r->c[q].active_end)));
    return a;
}

static json_t *slopes_json(const sweep_meta *m, const hgv_sweep_slope *sl)
{
    json_t *o = json_object();
    for (int a = 0; a < m->naxes; a++) {
        json_t *k =
            json_pack("{s:o, s:o, s:o, s:b, s:b}", "multiplier", hgv_study_json_num(sl[a].multiplier),
                      "neighbours", hgv_study_json_num(sl[a].fd), "neighbours_error",
                      hgv_study_json_num(sl[a].fd_error), "checked", sl[a].checked, "agree", sl[a].agree);
        if (sl[a].checked && !sl[a].agree)
            json_object_set_new(k, "note",
                                json_string("the multiplier and neighbour slopes disagree by more than "
                                            "max(5 %, 2x the neighbour error estimate, 1e-5 |O / K|)"));
        json_object_set_new(o, m->axes[a].key, k);
    }
    return o;
}

static json_t *point_summary(const hgv_study *s, const sweep_meta *m, const hgv_study_record *r,
                             const hgv_sweep_slope *sl)
{
    json_t *vals = json_object();
    for (int a = 0; a < m->naxes; a++)
        json_object_set_new(vals, m->axes[a].key, json_real(value_of(s, r->index, a)));
    json_t *o = json_pack("{s:i, s:o, s:s, s:o, s:i, s:i}", "index", r->index, "values", vals, "status",
                          r->present ? hgv_study_status_token(r->status) : "missing", "objective_value",
                          hgv_study_json_num(r->objective_value), "iterations", r->iterations, "warm_from",
                          r->warm_from);
    json_object_set_new(o, "heat_load_J_m2", hgv_study_json_num(r->heat_load));
    if (r->implied_by >= 0) json_object_set_new(o, "implied_by", json_integer(r->implied_by));
    if (r->message[0]) json_object_set_new(o, "message", json_string(r->message));
    json_object_set_new(o, "recheck",
                        json_pack("{s:b, s:o, s:o}", "passed", r->recheck_passed, "relative_error",
                                  hgv_study_json_num(r->recheck_error), "max_path_violation",
                                  hgv_study_json_num(r->recheck_path_excess)));
    json_object_set_new(o, "active", active_json(r));
    json_object_set_new(o, "slopes", slopes_json(m, sl));
    json_object_set_new(o, "time_s", hgv_study_json_num(r->total_time_s));
    return o;
}

static json_t *summary_json(const hgv_study *s, const sweep_meta *m, const hgv_study_record *recs,
                            const hgv_sweep_slope *slopes)
{
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h);
    json_t *pts = json_array(), *counts = json_object();
    int missing = 0, disagree = 0, implied = 0;
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        const char *tok = r->present ? hgv_study_status_token(r->status) : "missing";
        json_object_set_new(counts, tok, json_integer(json_integer_value(json_object_get(counts, tok)) + 1));
        missing += !r->present;
        implied += r->present && r->implied_by >= 0;
        for (int a = 0; a < m->naxes; a++)
            disagree += slopes[(size_t)i * m->naxes + a].checked && !slopes[(size_t)i * m->naxes + a].agree;
        json_array_append_new(pts, point_summary(s, m, r, slopes + (size_t)i * m->naxes));
    }
    json_t *meta = hgv_study_meta(s), *axes = json_incref(json_object_get(meta, "axes"));
    json_decref(meta);
    json_t *root = json_pack(
        "{s:s, s:s, s:s, s:s, s:s, s:s, s:o, s:i, s:i, s:o, s:i, s:s, s:o}", "kind", "sweep", "problem",
        m->problem, "file", s->problem_file, "study_hash", h, "objective", m->objective, "objective_unit",
        m->objective_unit, "axes", axes, "npoints", s->npoints, "missing", missing, "status_counts", counts,
        "slope_disagreements", disagree, "slope_test",
        "multiplier vs neighbour slope: disagree when they differ by more than max(5 % of the larger, "
        "2x the neighbour error estimate, 1e-5 |objective / value|)",
        "points", pts);
    if (root) json_object_set_new(root, "implied", json_integer(implied)); /* points not solved (implied_by) */
    return root;
}

hgv_status hgv_sweep_write(const hgv_study *s, const hgv_study_record *recs, const char *out, hgv_error *err)
{
    sweep_meta m;
    hgv_status st = hgv_sweep_info_get(s, &m, err);
    if (st) return st;
    hgv_sweep_slope *slopes = hgv_malloc(sizeof *slopes * (size_t)s->npoints * m.naxes);
    if (!slopes) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    st = hgv_sweep_slopes(s, recs, slopes, err);
    if (st == HGV_OK) st = write_table(out, s, &m, recs, slopes, err);
    char path[1100];
    if (st == HGV_OK) st = hgv_study_path(path, sizeof path, out, "summary.json", err);
    if (st == HGV_OK) {
        json_t *root = summary_json(s, &m, recs, slopes);
        st = hgv_study_write_json(path, root, err);
        json_decref(root);
    }
    hgv_free(slopes);
    return st;
}
