/* Which constraint to relax (entry.h, "Relaxations"): after an infeasible
 * or stalled solve, each path limit, final condition and [bounds] bound is
 * relaxed alone and the least relaxation that makes the problem feasible
 * is found by a solve of its own, started from Ipopt's last point. */
#include "entry/entry_diagnose.h"
#include "base/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define RELAX_MAX_ITER 1000 /* per relaxed solve, unless [ipopt] max_iter says otherwise */
#define NEGLIGIBLE 1e-6     /* a relaxation below this (relative) is none: the problem is feasible */

typedef enum { R_LIMIT, R_BOUND, R_FINAL } relax_kind;

/* One candidate: the key and what relaxing it means for the OCP. */
typedef struct {
    relax_kind kind;
    int index;  /* R_LIMIT: HGV_P_*; R_BOUND / R_FINAL: HGV_X_* */
    int upper;  /* R_BOUND / R_FINAL: 1 for the _max bound (fixed: 1 and lower) */
    int fixed;  /* R_FINAL: final.KEY = v */
    double current;
} candidate;

/* The callbacks' context: the entry OCP's own callbacks and what to relax. */
typedef struct {
    hgv_ocp base;
    candidate c;
    int path_j;   /* R_LIMIT: the OCP path function of the limit; R_BOUND: the added one */
    double scale; /* of the slack state: the limit, or the state's scale */
} relax_ctx;

static const char *const limit_key[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};
static const char *const state_key[HGV_NX] = {"altitude", "longitude", "latitude",
                                              "velocity", "flight_path_angle", "heading"};

/* ---- the relaxed OCP -------------------------------------------------------------------- */

/* The entry dynamics; the slack state (index HGV_NX) is constant and
 * loosens its constraint: q - lim s <= lim, x + scale s >= lo, x - scale s <= hi. */
static int relax_dynamics(void *ctx, const hgv_jet *x, const hgv_jet *u, hgv_jet *f, hgv_jet *path,
                          hgv_jet *lagrange)
{
    const relax_ctx *r = ctx;
    (void)lagrange;
    int rc = r->base.dynamics(r->base.ctx, x, u, f, path, NULL);
    if (rc || r->c.kind == R_FINAL) return rc;
    f[HGV_NX] = hgv_jet_scale(x[HGV_NX], 0.0);
    if (!path) return 0;
    hgv_jet s = hgv_jet_scale(x[HGV_NX], r->scale);
    if (r->c.kind == R_LIMIT)
        path[r->path_j] = hgv_jet_sub(path[r->path_j], s);
    else
        path[r->path_j] = r->c.upper ? hgv_jet_sub(x[r->c.index], s) : hgv_jet_add(x[r->c.index], s);
    return 0;
}

/* Minimise the slack, or the distance of the freed final state to its target. */
static int relax_mayer(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out)
{
    const relax_ctx *r = ctx;
    (void)tf;
    if (r->c.kind == R_FINAL)
        out[0] = hgv_jet_sq(hgv_jet_scale(hgv_jet_addc(xf[r->c.index], -r->c.current), 1.0 / r->scale));
    else
        out[0] = xf[HGV_NX];
    return 0;
}

/* Set up the relaxed OCP of candidate cd into ocp (ctx r, entry e). */
static hgv_status relaxed_ocp(const hgv_problem *p, const hgv_entry_options *o, const candidate *cd,
                              hgv_problem *q, hgv_entry *e, relax_ctx *r, hgv_ocp *ocp, hgv_error *err)
{
    memcpy(q, p, sizeof *q);
    if (cd->kind == R_BOUND) {
        q->xpath[cd->index].lo = -INFINITY;
        q->xpath[cd->index].hi = INFINITY;
    } else if (cd->kind == R_FINAL) {
        q->xf[cd->index].lo = -INFINITY;
        q->xf[cd->index].hi = INFINITY;
    }
    hgv_status st = hgv_entry_setup(q, o->scaling, e, ocp, err);
    if (st) return st;
    memset(r, 0, sizeof *r);
    r->base = *ocp;
    r->c = *cd;
    ocp->ctx = r;
    ocp->dynamics = relax_dynamics;
    ocp->mayer = relax_mayer;
    ocp->has_lagrange = 0;
    ocp->obj_scale = 1.0;
    if (cd->kind == R_FINAL) {
        r->scale = ocp->x_scale[cd->index];
        return hgv_ocp_check(ocp, err);
    }
    int s = HGV_NX;
    ocp->nx = HGV_NX + 1;
    ocp->x_lo[s] = ocp->x0_lo[s] = 0.0;
    ocp->x_hi[s] = ocp->x0_hi[s] = INFINITY;
    ocp->xf_lo[s] = -INFINITY;
    ocp->xf_hi[s] = INFINITY;
    ocp->x_scale[s] = 1.0;
    snprintf(ocp->x_name[s], HGV_OCP_NAME_LEN, "slack");
    if (cd->kind == R_LIMIT) {
        for (int j = 0; j < e->npath; j++)
            if (e->path_quantity[j] == cd->index) r->path_j = j;
        r->scale = p->limit[cd->index];
    } else {
        int j = r->path_j = ocp->npath++;
        r->scale = ocp->x_scale[cd->index];
        ocp->path_lo[j] = cd->upper ? -INFINITY : cd->current;
        ocp->path_hi[j] = cd->upper ? cd->current : INFINITY;
        ocp->path_scale[j] = r->scale;
        snprintf(ocp->path_name[j], HGV_OCP_NAME_LEN, "relaxed %s", state_key[cd->index]);
    }
    return hgv_ocp_check(ocp, err);
}

/* The slack that the failed point r needs (a start for the slack state). */
static double start_slack(const hgv_colloc_result *f, const relax_ctx *r)
{
    double s = 0.0;
    for (int k = 0; k < f->npoints; k++) {
        const double *x = f->x + (size_t)k * f->nx;
        double need = 0.0;
        if (r->c.kind == R_LIMIT && f->path && f->npath > r->path_j)
            need = f->path[(size_t)k * f->npath + r->path_j] / r->scale - 1.0;
        else if (r->c.kind == R_BOUND)
            need = (r->c.upper ? x[r->c.index] - r->c.current : r->c.current - x[r->c.index]) / r->scale;
        if (need > s) s = need;
    }
    return s;
}

/* Guess from the failed point f, with the slack column when there is one. */
static hgv_status relaxed_guess(hgv_colloc *c, const hgv_colloc_result *f, const relax_ctx *r, int nx,
                                hgv_error *err)
{
    if (nx == f->nx) return hgv_colloc_set_guess(c, f->tf, f->npoints, f->tau, f->x, f->u, err);
    double *x = hgv_malloc(sizeof(double) * (size_t)f->npoints * (size_t)nx), s = start_slack(f, r);
    if (!x) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the relaxed guess");
    for (int k = 0; k < f->npoints; k++) {
        memcpy(x + (size_t)k * nx, f->x + (size_t)k * f->nx, sizeof(double) * (size_t)f->nx);
        x[(size_t)k * nx + f->nx] = s;
    }
    hgv_status st = hgv_colloc_set_guess(c, f->tf, f->npoints, f->tau, x, f->u, err);
    hgv_free(x);
    return st;
}

/* ---- reporting ---------------------------------------------------------------------------- */

typedef struct {
    const char *unit; /* SI, as hgv_entry_diagnosis writes it */
    const char *shown;
    double factor;    /* SI per shown unit */
} unit_show;

static unit_show unit_of(const candidate *c)
{
    if (c->kind == R_LIMIT) {
        static const unit_show u[HGV_NP] = {{"W/m2", "MW/m2", 1e6}, {"Pa", "kPa", 1e3}, {"g", "g", 1.0}};
        return u[c->index];
    }
    if (c->index == HGV_X_H) return (unit_show){"m", "km", 1e3};
    if (c->index == HGV_X_V) return (unit_show){"m/s", "m/s", 1.0};
    return (unit_show){"rad", "deg", DEG};
}

/* "limits.heat_flux must be at least 4.6 MW/m2 (now 4 MW/m2; binding near t = 120 s)" */
static void relaxation_text(const candidate *c, hgv_entry_relaxation *x)
{
    unit_show u = unit_of(c);
    const char *suffix = c->kind == R_LIMIT || c->fixed ? "" : c->upper ? "_max" : "_min";
    snprintf(x->key, sizeof x->key, "%s.%s%s", c->kind == R_LIMIT ? "limits" : c->kind == R_BOUND ? "bounds" : "final",
             c->kind == R_LIMIT ? limit_key[c->index] : state_key[c->index], suffix);
    snprintf(x->unit, sizeof x->unit, "%s", u.unit);
    const char *verb = c->fixed ? (x->value > c->current ? "cannot be below" : "cannot be above")
                       : c->kind == R_LIMIT || c->upper ? "must be at least"
                                                        : "must be at most";
    char when[64] = "";
    if (isfinite(x->time)) snprintf(when, sizeof when, "; binding near t = %.4g s", x->time);
    char key[sizeof x->key];
    memcpy(key, x->key, sizeof key);
    snprintf(x->text, sizeof x->text, "%s %s %.4g %s (now %.4g %s%s)", key, verb, x->value / u.factor, u.shown,
             c->current / u.factor, u.shown, when);
}

/* Solve candidate cd from the failed point f: 1 with x filled when relaxing
 * it works, 0 when not (or when it is not needed: *feasible = 1), -1 for
 * want of memory. */
static int try_candidate(const hgv_problem *p, const hgv_entry_options *o, const hgv_colloc_result *f,
                         const candidate *cd, hgv_entry_relaxation *x, int *feasible)
{
    hgv_problem *q = hgv_malloc(sizeof *q);
    hgv_entry *e = hgv_malloc(sizeof *e);
    relax_ctx *r = hgv_malloc(sizeof *r);
    hgv_solver_option *opts = hgv_malloc(sizeof *opts * (size_t)(p->nsolver_options + 1));
    hgv_colloc *c = NULL;
    hgv_colloc_result res;
    memset(&res, 0, sizeof res);
    hgv_error err;
    hgv_ocp ocp;
    int found = -1;
    if (!q || !e || !r || !opts) goto done;
    int nopts = p->nsolver_options, has_max_iter = 0;
    for (int k = 0; k < nopts; k++) {
        opts[k] = p->solver_options[k];
        has_max_iter |= !strcmp(opts[k].name, "max_iter");
    }
    if (!has_max_iter) {
        memset(&opts[nopts], 0, sizeof opts[nopts]);
        snprintf(opts[nopts].name, sizeof opts[nopts].name, "max_iter");
        opts[nopts].type = HGV_OPT_INT;
        opts[nopts].ival = RELAX_MAX_ITER;
        opts[nopts++].nval = RELAX_MAX_ITER;
    }
    found = 0;
    hgv_status st = relaxed_ocp(p, o, cd, q, e, r, &ocp, &err);
    if (!st) st = hgv_colloc_create(&ocp, o->method, f->intervals, NULL, &c, &err);
    if (!st) st = relaxed_guess(c, f, r, ocp.nx, &err);
    if (!st) st = hgv_colloc_solve(c, opts, nopts, &res, &err);
    if (st == HGV_ERR_NOMEM) found = -1;
    if (st) goto done;
    int last = res.npoints - 1, nx = res.nx;
    x->current = cd->current;
    x->time = NAN;
    if (cd->kind == R_FINAL) {
        x->value = res.x[(size_t)last * nx + cd->index];
        double scale = r->scale > 0.0 ? r->scale : 1.0;
        if (fabs(x->value - cd->current) <= NEGLIGIBLE * scale) {
            *feasible = 1;
            goto done;
        }
        /* a one-sided bound that the freed state meets was not the obstacle */
        if (!cd->fixed && (cd->upper ? x->value <= cd->current : x->value >= cd->current)) goto done;
    } else {
        double s = res.x[(size_t)last * nx + HGV_NX];
        if (s <= NEGLIGIBLE) {
            *feasible = 1;
            goto done;
        }
        int kbest = 0;
        double best = -INFINITY;
        for (int k = 0; k < res.npoints; k++) {
            double v = cd->kind == R_LIMIT ? res.path[(size_t)k * res.npath + r->path_j]
                                           : (cd->upper ? 1.0 : -1.0) * res.x[(size_t)k * nx + cd->index];
            if (v > best) best = v, kbest = k;
        }
        x->time = res.t[kbest];
        x->value = cd->kind == R_LIMIT ? cd->current * (1.0 + s)
                   : cd->upper         ? cd->current + s * r->scale
                                       : cd->current - s * r->scale;
    }
    relaxation_text(cd, x);
    found = 1;
done:
    hgv_colloc_result_free(&res);
    hgv_colloc_free(&c);
    hgv_free(opts);
    hgv_free(r);
    hgv_free(e);
    hgv_free(q);
    return found;
}

/* Every path limit, finite final condition and finite [bounds] bound. */
static int candidates(const hgv_problem *p, candidate *out, int max)
{
    int n = 0;
    for (int q = 0; q < HGV_NP && n < max; q++)
        if (isfinite(p->limit[q])) out[n++] = (candidate){R_LIMIT, q, 1, 0, p->limit[q]};
    for (int i = 0; i < HGV_NX && n < max; i++) {
        hgv_bound b = p->xf[i];
        if (b.lo == b.hi && isfinite(b.lo))
            out[n++] = (candidate){R_FINAL, i, 1, 1, b.lo};
        else {
            if (isfinite(b.lo) && n < max) out[n++] = (candidate){R_FINAL, i, 0, 0, b.lo};
            if (isfinite(b.hi) && n < max) out[n++] = (candidate){R_FINAL, i, 1, 0, b.hi};
        }
    }
    for (int i = 0; i < HGV_NX && n < max; i++) {
        if (isfinite(p->xpath[i].lo) && n < max) out[n++] = (candidate){R_BOUND, i, 0, 0, p->xpath[i].lo};
        if (isfinite(p->xpath[i].hi) && n < max) out[n++] = (candidate){R_BOUND, i, 1, 0, p->xpath[i].hi};
    }
    return n;
}

static double relative_change(const hgv_entry_relaxation *x)
{
    return fabs(x->value - x->current) / fmax(fabs(x->current), 1.0);
}

#define MAX_CANDIDATES (HGV_NP + 4 * HGV_NX)

hgv_status hgv_entry_relax(const hgv_problem *p, const hgv_entry_options *o, const hgv_colloc_result *f,
                           hgv_entry_diagnosis *d, hgv_error *err)
{
    if (!f || f->npoints < 2 || f->nx != HGV_NX || !f->x || !f->u || !f->tau) return HGV_OK;
    candidate cand[MAX_CANDIDATES];
    int n = candidates(p, cand, MAX_CANDIDATES), feasible = 0;
    hgv_entry_relaxation found[MAX_CANDIDATES];
    int nfound = 0;
    for (int k = 0; k < n; k++) {
        int rc = try_candidate(p, o, f, &cand[k], &found[nfound], &feasible);
        if (rc < 0) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the relaxed solves");
        nfound += rc;
    }
    for (int a = 1; a < nfound; a++) /* smallest relative change first */
        for (int b = a; b > 0 && relative_change(&found[b]) < relative_change(&found[b - 1]); b--) {
            hgv_entry_relaxation t = found[b];
            found[b] = found[b - 1];
            found[b - 1] = t;
        }
    d->nrelax = nfound < HGV_ENTRY_MAX_RELAX ? nfound : HGV_ENTRY_MAX_RELAX;
    memcpy(d->relax, found, sizeof found[0] * (size_t)d->nrelax);
    char add[400];
    size_t m = 0;
    add[0] = '\0';
    if (d->nrelax)
        for (int k = 0; k < d->nrelax && m < sizeof add; k++)
            m += (size_t)snprintf(add + m, sizeof add - m, "%s%s", k ? "; or " : "", d->relax[k].text);
    else if (feasible)
        snprintf(add, sizeof add, "yet a trajectory that meets every constraint exists (found by relaxing one "
                                  "and needing none of it): Ipopt stalled from this start; try another guess");
    else if (n)
        snprintf(add, sizeof add, "no single path limit, final condition or bound, relaxed alone, makes it feasible");
    if (!add[0]) return HGV_OK;
    /* the relaxations lead; the earlier sentence follows, shortened to fit */
    char msg[sizeof add + sizeof d->message + 32];
    snprintf(msg, sizeof msg, "%s%s. %s", d->nrelax ? "to make it feasible: " : "", add, d->message);
    msg[sizeof d->message - 1] = '\0';
    memcpy(d->message, msg, sizeof d->message);
    if (err) memcpy(err->message, msg, sizeof err->message < sizeof d->message ? sizeof err->message : sizeof d->message);
    return HGV_OK;
}
