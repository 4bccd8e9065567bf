/* Re-solves at changed parameters (sensitivity.h): the finite-difference
 * check of the KKT slopes and the +-frac re-solves beside the first-order
 * predictions. Each re-solve is warm-started from the base optimum (primal
 * and multipliers) in a transcription with the base scales, so the scaled
 * z* means the same thing and only the parameter differs. These run one
 * after another; sensitivity_study.c runs them as study points instead. */
#include "base/alloc.h"
#include "entry/sensitivity_impl.h"

#include <math.h>
#include <string.h>

#define POLISH_TOL 1e-11 /* as hgv_sens_options_default: the re-solves end where the base does */

/* Warm start: the base optimum in a transcription with the base scales,
 * then polished (kept unpolished when the polish fails). */
static hgv_status warm_solve(const hgv_problem *p, const hgv_problem *q, hgv_entry_scaling scaling,
                             const hgv_entry_solution *s, hgv_colloc_result *r, hgv_error *err)
{
    hgv_entry e;
    hgv_ocp base;
    hgv_sens_build *b = NULL;
    hgv_status st = hgv_entry_setup(p, scaling, &e, &base, err); /* only its scales are used */
    if (!st) st = hgv_sens_build_create(q, scaling, &base, &s->r, &b, err);
    if (!st) st = hgv_colloc_set_guess_result(b->c, &s->r, 1, err);
    if (!st) st = hgv_colloc_solve(b->c, q->solver_options, q->nsolver_options, r, err);
    hgv_colloc_result pol;
    if (!st && !hgv_kkt_polish(b->c, r, q->solver_options, q->nsolver_options, POLISH_TOL, &pol, NULL)) {
        pol.iterations += r->iterations;
        hgv_colloc_result_free(r);
        *r = pol; /* the polished optimum, like the base one (sensitivity.c) */
    } else if (!st) {
        hgv_colloc_result_free(&pol);
    }
    hgv_sens_build_free(&b);
    return st;
}

/* Cold start: q's own setup and guess (its own scales), no recheck. */
static hgv_status cold_solve(const hgv_problem *q, hgv_entry_scaling scaling, const hgv_entry_solution *s,
                             double *V, double *tf, int *iterations, hgv_error *err)
{
    hgv_entry_options o;
    hgv_entry_options_default(q, &o);
    o.method = s->r.method, o.intervals = s->r.intervals, o.scaling = scaling, o.recheck = 0;
    hgv_entry_solution t;
    hgv_status st = hgv_entry_solve(q, &o, &t, err);
    if (!st) {
        if (V) *V = t.objective_value;
        if (tf) *tf = t.r.tf;
    }
    if (iterations) *iterations += t.r.iterations;
    hgv_entry_solution_free(&t);
    return st;
}

/* Warm first; when that fails (a large change, e.g. +-20 %, can leave the
 * base optimum far from the new one) once more from the problem's guess. */
hgv_status hgv_sens_resolve(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_entry_solution *s,
                            const char *key, double value, double *V, double *tf, int *iterations,
                            hgv_error *err)
{
    static const char *f = "hgv_sens_resolve";
    if (!p || !s || !key || s->r.npoints < 1 || !s->r.z)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "a problem, its solution and a key are required");
    hgv_sens_pdef d;
    hgv_problem *q = hgv_malloc(sizeof *q);
    if (!q) return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory");
    hgv_status st = hgv_sens_pdef_find(p, key, &d, err);
    if (!st) st = hgv_sens_pdef_apply(p, &d, value, q, err);
    if (iterations) *iterations = 0;
    if (!st) {
        hgv_colloc_result r;
        memset(&r, 0, sizeof r);
        hgv_status ws = warm_solve(p, q, scaling, s, &r, err);
        if (iterations) *iterations = r.iterations;
        if (ws == HGV_OK) {
            if (V) *V = hgv_sens_natural_sign(p->objective) * r.objective;
            if (tf) *tf = r.tf;
        }
        hgv_colloc_result_free(&r);
        if (ws != HGV_OK && ws != HGV_ERR_NOMEM && ws != HGV_ERR_INPUT)
            ws = cold_solve(q, scaling, s, V, tf, iterations, err);
        st = ws;
    }
    hgv_free(q);
    return st;
}

/* p (1 + h), p (1 - h), p (1 + h/2), p (1 - h/2) for k = 0 .. 3. */
double hgv_sens_fd_factor(double h, int k)
{
    double step = k < 2 ? h : 0.5 * h;
    return k % 2 ? 1.0 - step : 1.0 + step;
}

/* D(h) - D(h/2) = (3/4) c h^2 for a central difference D with error c h^2,
 * so D(h/2)'s error is about |D(h) - D(h/2)| / 3. */
void hgv_sens_fd_set(hgv_sens_param *sp, double h, const double V[4], const double tf[4], int iterations)
{
    double d1 = (V[0] - V[1]) / (2.0 * h * sp->value), d2 = (V[2] - V[3]) / (h * sp->value);
    sp->fd_iterations = iterations;
    sp->has_fd = 1;
    sp->fd_step = h;
    sp->fd_dV = d1;
    sp->fd_dV_half = d2;
    sp->fd_error = fabs(d1 - d2) / 3.0;
    sp->fd_dV_extrap = (4.0 * d2 - d1) / 3.0;
    sp->fd_dtf = (tf[2] - tf[3]) / (h * sp->value);
}

hgv_status hgv_sens_check_fd(const hgv_problem *p, const hgv_entry_solution *s, double h,
                             hgv_sens_result *res, int i, hgv_error *err)
{
    if (!res || i < 0 || i >= res->nparams || !(h > 0.0 && h < 1.0))
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "parameter %d of %d, step %g: need 0 < h < 1", i,
                             res ? res->nparams : 0, h);
    hgv_sens_param *sp = &res->param[i];
    double V[4], tf[4];
    int iters = 0;
    hgv_status st = HGV_OK;
    for (int k = 0; k < 4 && !st; k++) {
        int it = 0;
        st = hgv_sens_resolve(p, res->scaling, s, sp->key, sp->value * hgv_sens_fd_factor(h, k), &V[k],
                              &tf[k], &it, err);
        iters += it;
    }
    sp->fd_iterations = iters;
    if (st) return st;
    hgv_sens_fd_set(sp, h, V, tf, iters);
    return HGV_OK;
}

hgv_status hgv_sens_resolve_range(const hgv_problem *p, const hgv_entry_solution *s, hgv_sens_result *res,
                                  int i, hgv_error *err)
{
    if (!res || i < 0 || i >= res->nparams)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no parameter %d", i);
    hgv_sens_param *sp = &res->param[i];
    double *V[2] = {&sp->V_lo_solved, &sp->V_hi_solved};
    hgv_status *st[2] = {&sp->resolve_status_lo, &sp->resolve_status_hi}, worst = HGV_OK;
    for (int side = 0; side < 2; side++) {
        double f = side ? 1.0 + res->frac : 1.0 - res->frac;
        hgv_error e;
        *st[side] = hgv_sens_resolve(p, res->scaling, s, sp->key, sp->value * f, V[side], NULL, NULL, &e);
        if (*st[side] != HGV_OK) {
            *V[side] = NAN;
            if (worst == HGV_OK && err) *err = e;
            if (worst == HGV_OK) worst = *st[side];
        }
    }
    sp->has_resolve = 1;
    return worst;
}
