/* Post-optimal sensitivities of a solved re-entry problem (sensitivity.h):
 * the base transcription and its KKT factorisation once, then per
 * parameter the transcriptions at p (1 -+ h) with the base scales, one KKT
 * solve, and the summary in physical units (objective, final time, h(t),
 * path quantities and their peaks). */
#include "base/alloc.h"
#include "base/clock.h"
#include "core/colloc_impl.h"
#include "entry/sensitivity_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

void hgv_sens_options_default(hgv_sens_options *o)
{
    memset(o, 0, sizeof *o);
    o->rel_step = 1e-6;    /* sensitivity.h: truncation and rounding both below 1e-9 relative */
    o->frac = 0.2;         /* the source paper's +-20 % */
    o->polish_tol = 1e-11; /* see polish() */
    hgv_kkt_options_default(&o->kkt);
}

/* Everything one parameter needs, built once. */
typedef struct {
    const hgv_problem *p;
    const hgv_entry_solution *s;
    hgv_sens_options opt;
    hgv_entry_scaling scaling;
    hgv_sens_build *base;
    hgv_kkt *kkt;
    hgv_problem *plus, *minus;  /* perturbed problems */
    double *dz, *dlambda;       /* [nvars], [ncons] */
    hgv_colloc_result pol;      /* the polished optimum (when res->polished) */
    const hgv_colloc_result *r; /* the optimum differentiated: &pol or &s->r */
} sens_ctx;

static void free_param(hgv_sens_param *sp)
{
    hgv_free(sp->dx), hgv_free(sp->du), hgv_free(sp->dpath), hgv_free(sp->dh_fixed_t);
    sp->dx = sp->du = sp->dpath = sp->dh_fixed_t = NULL;
}

void hgv_sens_result_free(hgv_sens_result *res)
{
    if (!res) return;
    for (int i = 0; i < res->nparams; i++)
        free_param(&res->param[i]);
    hgv_free(res->t), hgv_free(res->tau), hgv_free(res->is_node);
    res->t = res->tau = NULL;
    res->is_node = NULL;
    res->nparams = 0;
}

/* ---- per-point summaries ------------------------------------------------------- */

/* Physical dx, du per point from dz (HS-mean midpoints: mean of the nodes;
 * a control flown as a state: its state's). */
static void point_derivatives(const hgv_entry *e, const hgv_colloc *c, const double *dz, hgv_sens_param *sp)
{
    const hgv_ocp *o = &c->ocp;
    for (int k = 0; k < c->P; k++) {
        for (int i = 0; i < HGV_NX; i++)
            sp->dx[k * HGV_NX + i] = o->x_scale[i] * dz[c->xcol[k] + i];
        for (int j = 0; j < HGV_NU; j++) {
            int cs = e->control_state[j];
            double d = cs >= 0 ? dz[c->xcol[k] + cs]
                       : c->ucol[k] >= 0 ? dz[c->ucol[k] + j]
                                         : 0.5 * (dz[c->ucol[k - 1] + j] + dz[c->ucol[k + 1] + j]);
            sp->du[k * HGV_NU + j] = (cs >= 0 ? o->x_scale[cs] : o->u_scale[j]) * d;
        }
    }
    sp->dtf = o->t_scale * dz[c->tfcol];
}

/* Path quantities along x* + e dx, u* + e du in the model at p + e, as a
 * central difference over e = -+ step/2; d h/dp at fixed time t = tf tau:
 * dh|t = dh|tau - hdot tau dtf/dp. */
static void path_derivatives(const sens_ctx *x, double step, hgv_sens_param *sp)
{
    const hgv_colloc_result *r = x->r;
    for (int k = 0; k < r->npoints; k++) {
        const double *xs = r->x + (size_t)k * r->nx;
        double xp[HGV_NX], xm[HGV_NX], us[HGV_NU], up[HGV_NU], um[HGV_NU], f[HGV_NX], qp[HGV_NP], qm[HGV_NP];
        hgv_entry_controls(&x->base->e, xs, r->u + (size_t)k * HGV_NU, us);
        for (int i = 0; i < HGV_NX; i++)
            xp[i] = xs[i] + 0.5 * step * sp->dx[k * HGV_NX + i];
        for (int i = 0; i < HGV_NX; i++)
            xm[i] = xs[i] - 0.5 * step * sp->dx[k * HGV_NX + i];
        for (int j = 0; j < HGV_NU; j++)
            up[j] = us[j] + 0.5 * step * sp->du[k * HGV_NU + j];
        for (int j = 0; j < HGV_NU; j++)
            um[j] = us[j] - 0.5 * step * sp->du[k * HGV_NU + j];
        hgv_dynamics_eval_d(&x->plus->model, xp, up, f, qp);
        hgv_dynamics_eval_d(&x->minus->model, xm, um, f, qm);
        for (int q = 0; q < HGV_NP; q++)
            sp->dpath[k * HGV_NP + q] = (qp[q] - qm[q]) / step;
        hgv_dynamics_eval_d(&x->p->model, xs, us, f, NULL);
        sp->dh_fixed_t[k] = sp->dx[k * HGV_NX + HGV_X_H] - f[HGV_X_H] * r->tau[k] * sp->dtf;
    }
}

/* d h(t)/dp at the points nearest 25, 50, 75 % of tf; d peak/dp at the
 * point where each path quantity peaks. */
static void samples_and_peaks(const sens_ctx *x, hgv_sens_param *sp)
{
    const hgv_colloc_result *r = x->r;
    for (int j = 0; j < HGV_SENS_NTIMES; j++) {
        double target = 0.25 * (j + 1);
        int best = 0;
        for (int k = 1; k < r->npoints; k++)
            if (fabs(r->tau[k] - target) < fabs(r->tau[best] - target)) best = k;
        sp->t_sample[j] = r->t[best];
        sp->dh_t[j] = sp->dh_fixed_t[best];
    }
    for (int q = 0; q < HGV_NP; q++) {
        int best = 0;
        for (int k = 1; k < r->npoints; k++)
            if (x->s->path[k * HGV_NP + q] > x->s->path[best * HGV_NP + q]) best = k;
        sp->dpeak[q] = sp->dpath[best * HGV_NP + q];
    }
}

/* Sum of the limit's path multipliers (dJ/d(limit), ocp.h) in natural sign. */
static double multiplier_sum(const sens_ctx *x, int quantity)
{
    const hgv_entry_solution *s = x->s;
    double sum = 0.0;
    for (int j = 0; j < s->npath; j++)
        if (s->path_quantity[j] == quantity)
            for (int k = 0; k < x->r->npoints; k++)
                sum += x->r->path_mult[(size_t)k * x->r->npath + j];
    return hgv_sens_natural_sign(s->objective) * sum;
}

/* No trustworthy dz: every trajectory derivative NAN. */
static void invalidate(int P, hgv_sens_param *sp)
{
    sp->dtf = NAN;
    for (int j = 0; j < HGV_SENS_NTIMES; j++)
        sp->t_sample[j] = sp->dh_t[j] = NAN;
    for (int q = 0; q < HGV_NP; q++)
        sp->dpeak[q] = NAN;
    for (int k = 0; k < P * HGV_NX; k++)
        sp->dx[k] = NAN;
    for (int k = 0; k < P * HGV_NU; k++)
        sp->du[k] = NAN;
    for (int k = 0; k < P * HGV_NP; k++)
        sp->dpath[k] = NAN;
    for (int k = 0; k < P; k++)
        sp->dh_fixed_t[k] = NAN;
}

static void summarise(const sens_ctx *x, const hgv_sens_pdef *d, const hgv_kkt_derivative *der, double step,
                      hgv_sens_param *sp)
{
    double nat = hgv_sens_natural_sign(x->s->objective), V = nat * x->r->objective, p0 = d->value;
    snprintf(sp->key, sizeof sp->key, "%s", d->key);
    sp->unit = d->unit;
    sp->value = p0;
    sp->limit = d->limit;
    sp->dV = nat * der->dJ;
    sp->dV_chain = nat * der->dJ_chain;
    sp->elasticity = V != 0.0 ? p0 * sp->dV / V : NAN;
    sp->V_lo = V - sp->dV * x->opt.frac * p0;
    sp->V_hi = V + sp->dV * x->opt.frac * p0;
    sp->mult_sum = d->limit >= 0 ? multiplier_sum(x, d->limit) : NAN;
    /* dz is trusted when solved and consistent: the chain rule through it
     * reproduces the envelope value (they differ by the KKT residual and
     * the barrier's leftover multipliers, 1e-9 relative measured when K is
     * well conditioned) to 1e-4 of the slope plus an elasticity of 1e-8
     * (inactive limits: the envelope is the barrier's 1e-10). */
    sp->trajectory_ok =
        der->has_dz && fabs(sp->dV_chain - sp->dV) <= 1e-4 * fabs(sp->dV) + 1e-8 * fabs(V / p0);
    if (!sp->trajectory_ok) {
        invalidate(x->r->npoints, sp);
        return;
    }
    point_derivatives(&x->base->e, x->base->c, x->dz, sp);
    path_derivatives(x, step, sp);
    samples_and_peaks(x, sp);
}

/* ---- one parameter ------------------------------------------------------------- */

static hgv_status alloc_param(hgv_sens_param *sp, int P)
{
    sp->dx = hgv_calloc((size_t)P * HGV_NX, sizeof(double));
    sp->du = hgv_calloc((size_t)P * HGV_NU, sizeof(double));
    sp->dpath = hgv_calloc((size_t)P * HGV_NP, sizeof(double));
    sp->dh_fixed_t = hgv_calloc((size_t)P, sizeof(double));
    return sp->dx && sp->du && sp->dpath && sp->dh_fixed_t ? HGV_OK : HGV_ERR_NOMEM;
}

/* Transcriptions at p0 (1 -+ h) with the base scales, the KKT solve, the summary. */
static hgv_status one_param(sens_ctx *x, const char *key, hgv_sens_param *sp, hgv_error *err)
{
    double t0 = hgv_clock_s(), h = x->opt.rel_step;
    hgv_sens_pdef d;
    hgv_sens_build *bp = NULL, *bm = NULL;
    hgv_status st = hgv_sens_pdef_find(x->p, key, &d, err);
    if (!st && alloc_param(sp, x->r->npoints))
        st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_sensitivity", "no memory");
    if (!st) st = hgv_sens_pdef_apply(x->p, &d, d.value * (1.0 + h), x->plus, err);
    if (!st) st = hgv_sens_pdef_apply(x->p, &d, d.value * (1.0 - h), x->minus, err);
    const hgv_ocp *sc = &x->base->ocp;
    if (!st) st = hgv_sens_build_create(x->plus, x->scaling, sc, &x->s->r, &bp, err);
    if (!st) st = hgv_sens_build_create(x->minus, x->scaling, sc, &x->s->r, &bm, err);
    hgv_kkt_derivative der;
    double step = 2.0 * h * d.value;
    if (!st) st = hgv_kkt_parameter(x->kkt, bp->c, bm->c, step, &der, x->dz, x->dlambda, err);
    if (!st) summarise(x, &d, &der, step, sp);
    hgv_sens_build_free(&bp);
    hgv_sens_build_free(&bm);
    sp->time_s = hgv_clock_s() - t0;
    if (st && err && !err->key[0]) snprintf(err->key, sizeof err->key, "%s", key);
    return st;
}

/* ---- driver --------------------------------------------------------------------- */

static hgv_status check_args(const hgv_problem *p, const hgv_entry_solution *s, const char *const *keys,
                             int nkeys, hgv_sens_result *res, hgv_error *err)
{
    static const char *f = "hgv_entry_sensitivity";
    if (!p || !s || !res || (nkeys > 0 && !keys))
        return hgv_error_set(err, HGV_ERR_INPUT, f, "p, s, res and keys are required");
    if (nkeys < 0 || nkeys > HGV_SENS_MAX_PARAMS)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "%d parameters: at most %d", nkeys, HGV_SENS_MAX_PARAMS);
    if (s->r.npoints < 1 || !s->r.z || !s->path)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "no solution to differentiate");
    if (s->solve_status != HGV_OK)
        return hgv_error_set(err, HGV_ERR_INPUT, f,
                             "the solve did not converge: there is no optimum to differentiate");
    return HGV_OK;
}

static hgv_status fill_header(const hgv_problem *p, const hgv_entry_solution *s, hgv_entry_scaling scaling,
                              const hgv_sens_options *o, hgv_sens_result *res, hgv_error *err)
{
    int P = s->r.npoints;
    snprintf(res->problem, sizeof res->problem, "%s", p->name);
    res->objective = s->objective;
    res->objective_value = s->objective_value;
    res->tf = s->r.tf;
    res->scaling = scaling;
    res->method = s->r.method;
    res->intervals = s->r.intervals;
    res->npoints = P;
    res->frac = o->frac;
    res->t = hgv_malloc(sizeof(double) * (size_t)P);
    res->tau = hgv_malloc(sizeof(double) * (size_t)P);
    res->is_node = hgv_malloc(sizeof(int) * (size_t)P);
    if (!res->t || !res->tau || !res->is_node)
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_sensitivity", "no memory");
    memcpy(res->t, s->r.t, sizeof(double) * (size_t)P);
    memcpy(res->tau, s->r.tau, sizeof(double) * (size_t)P);
    memcpy(res->is_node, s->r.is_node, sizeof(int) * (size_t)P);
    return HGV_OK;
}

/* Polish the optimum before the active set is read from it: a warm
 * re-solve to tol (hgv_kkt_polish). At Ipopt's tol
 * 1e-8 the barrier parameter is still mu ~ 1e-9, so an inactive entry at
 * slack s carries a multiplier mu / s and a point of a long constrained
 * arc may carry a multiplier as small as its slack (both ~ sqrt(mu) = 3e-5):
 * no threshold separates them reliably (measured on Bryson-Denham, whose
 * point next to the arc has m / s = 0.05, and on HGV-A1 with constant L/D,
 * whose 80 kPa arc has m / s = 0.6). Polished to mu ~ 1e-12 they are 10^4
 * apart. When the polish fails, the solution is used as it came. */
static void polish(sens_ctx *x, hgv_sens_result *res)
{
    x->r = &x->s->r;
    if (!(x->opt.polish_tol > 0.0)) return;
    hgv_error err;
    hgv_status st = hgv_kkt_polish(x->base->c, &x->s->r, x->p->solver_options, x->p->nsolver_options,
                                    x->opt.polish_tol, &x->pol, &err);
    res->polish_iterations = x->pol.iterations;
    res->polish_failed = st != HGV_OK;
    if (st != HGV_OK) return;
    /* The polish may land exactly on a bound where a derivative is not
     * finite (C_L = 0 makes the load factor sqrt(L^2 + D^2) non-smooth):
     * then keep the solution as it came. The gradient evaluates every
     * jet's derivatives, those the Jacobian and Hessian use too. */
    double *grad = hgv_malloc(sizeof(double) * (size_t)x->pol.nvars);
    int bad = !grad || hgv_colloc_eval_gradient(x->base->c, x->pol.z, grad) != HGV_OK;
    hgv_free(grad);
    res->polish_failed = bad;
    if (bad) return;
    x->r = &x->pol;
    res->polished = 1;
    res->objective_value = hgv_sens_natural_sign(x->s->objective) * x->pol.objective;
    res->tf = x->pol.tf;
}

/* Base transcription (the solve's own scales), the KKT factorisation, scratch. */
static hgv_status prepare(sens_ctx *x, hgv_sens_result *res, hgv_error *err)
{
    static const char *f = "hgv_entry_sensitivity";
    double t0 = hgv_clock_s();
    hgv_status st = hgv_sens_build_create(x->p, x->scaling, NULL, &x->s->r, &x->base, err);
    if (!st && (x->base->c->n != x->s->r.nvars || x->base->c->m != x->s->r.ncons))
        st = hgv_error_set(err, HGV_ERR_INPUT, f,
                           "the solution (%d variables, %d constraints) is not one of this problem (%d, %d)",
                           x->s->r.nvars, x->s->r.ncons, x->base->c->n, x->base->c->m);
    if (!st) polish(x, res);
    if (!st) st = hgv_kkt_create(x->base->c, x->r, &x->opt.kkt, &x->kkt, err);
    if (x->kkt) hgv_kkt_get_info(x->kkt, &res->kkt);
    res->setup_time_s = hgv_clock_s() - t0;
    if (st) return st;
    x->plus = hgv_malloc(sizeof *x->plus);
    x->minus = hgv_malloc(sizeof *x->minus);
    x->dz = hgv_calloc((size_t)x->r->nvars, sizeof(double));
    x->dlambda = hgv_calloc((size_t)x->r->ncons + 1, sizeof(double));
    if (!x->plus || !x->minus || !x->dz || !x->dlambda)
        return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory");
    return HGV_OK;
}

static void release(sens_ctx *x)
{
    hgv_kkt_free(&x->kkt);
    hgv_sens_build_free(&x->base);
    hgv_free(x->plus), hgv_free(x->minus), hgv_free(x->dz), hgv_free(x->dlambda);
    hgv_colloc_result_free(&x->pol);
}

hgv_status hgv_entry_sensitivity(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_entry_solution *s,
                                 const hgv_sens_options *o, const char *const *keys, int nkeys,
                                 hgv_sens_result *res, hgv_error *err)
{
    if (res) memset(res, 0, sizeof *res);
    /* the KKT solve and point_derivatives read one duration column (c->tfcol) as tf: a
     * multi-phase transcription (waypoints, [phase]s) has one per phase */
    if ((p && (p->nwaypoints || p->nphases)) || (s && s->r.nphases > 1))
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p ? p->file : "", 0, "waypoint",
                                "sensitivities need a one-phase problem; this one is flown as %d legs "
                                "([waypoint] / [phase] sections): not supported yet",
                                p ? hgv_problem_nlegs(p) : s->r.nphases);
    hgv_status st = check_args(p, s, keys, nkeys, res, err);
    if (st) return st;
    sens_ctx x;
    memset(&x, 0, sizeof x);
    x.p = p, x.s = s, x.scaling = scaling, x.r = &s->r;
    if (o)
        x.opt = *o;
    else
        hgv_sens_options_default(&x.opt);
    st = fill_header(p, s, scaling, &x.opt, res, err);
    if (!st) st = prepare(&x, res, err);
    for (int i = 0; i < nkeys && !st; i++) {
        res->nparams = i + 1; /* owns its arrays from here on */
        st = one_param(&x, keys[i], &res->param[i], err);
    }
    if (x.kkt) hgv_kkt_get_info(x.kkt, &res->kkt);
    release(&x);
    return st;
}
