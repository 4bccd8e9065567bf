/* Ipopt glue: callbacks over the transcription, options, status mapping,
 * and the solution unscaled into an hgv_colloc_result. */
#include "base/alloc.h"
#include "base/clock.h"
#include "core/colloc_impl.h"
#include "core/radau.h"

#include <IpStdCInterface.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---- status ------------------------------------------------------------------ */

/* X(Ipopt status, hgv status, message) */
#define HGV_NLP_STATUS_TABLE(X)                                                                   \
    X(Solve_Succeeded, HGV_OK, "Ipopt found a locally optimal point to the requested tolerance")  \
    X(Solved_To_Acceptable_Level, HGV_OK,                                                         \
      "Ipopt stopped at a point that meets its acceptable tolerances (acceptable_tol), not the "  \
      "full tolerance")                                                                           \
    X(Infeasible_Problem_Detected, HGV_ERR_INFEASIBLE,                                            \
      "the constraints cannot all be satisfied: Ipopt converged to a point that locally "         \
      "minimises the constraint violation; check the final conditions, path limits and bounds")   \
    X(Search_Direction_Becomes_Too_Small, HGV_ERR_NOT_CONVERGED,                                  \
      "the search direction became too small to make progress before the tolerance was met")     \
    X(Diverging_Iterates, HGV_ERR_NOT_CONVERGED,                                                  \
      "the iterates diverged (a variable grew without bound): the problem may be unbounded or "  \
      "badly scaled")                                                                             \
    X(User_Requested_Stop, HGV_ERR_NOT_CONVERGED, "the solve was stopped by the progress callback") \
    X(Feasible_Point_Found, HGV_ERR_NOT_CONVERGED,                                                \
      "Ipopt found a feasible point but did not optimise (square problem)")                       \
    X(Maximum_Iterations_Exceeded, HGV_ERR_ITERATION_LIMIT,                                       \
      "the iteration limit (max_iter) was reached before convergence; raise max_iter or improve " \
      "the initial guess")                                                                        \
    X(Restoration_Failed, HGV_ERR_NOT_CONVERGED,                                                  \
      "Ipopt's restoration phase could not find a less infeasible point; the initial guess may "  \
      "be far from feasible or the constraints locally inconsistent")                            \
    X(Error_In_Step_Computation, HGV_ERR_SOLVER,                                                  \
      "Ipopt could not compute a step (the KKT system stayed singular or the linear solver "      \
      "failed)")                                                                                  \
    X(Maximum_CpuTime_Exceeded, HGV_ERR_ITERATION_LIMIT,                                          \
      "the CPU-time limit (max_cpu_time) was reached before convergence")                        \
    X(Not_Enough_Degrees_Of_Freedom, HGV_ERR_INPUT,                                               \
      "the problem has more equality constraints than free variables")                           \
    X(Invalid_Problem_Definition, HGV_ERR_INTERNAL, "Ipopt rejected the problem definition")     \
    X(Invalid_Option, HGV_ERR_INPUT, "an Ipopt option has an invalid value")                     \
    X(Invalid_Number_Detected, HGV_ERR_EVAL,                                                      \
      "a model evaluation failed or gave NaN or infinity where Ipopt needed a value (often at "   \
      "the initial guess)")                                                                       \
    X(Unrecoverable_Exception, HGV_ERR_SOLVER, "Ipopt raised an unrecoverable exception")        \
    X(NonIpopt_Exception_Thrown, HGV_ERR_SOLVER, "an exception was thrown inside Ipopt")         \
    X(Insufficient_Memory, HGV_ERR_NOMEM, "Ipopt ran out of memory")                             \
    X(Internal_Error, HGV_ERR_SOLVER, "Ipopt reported an internal error")

static const struct {
    int ipopt;
    hgv_status status;
    const char *name, *message;
} nlp_status[] = {
#define HGV_X_ROW(ip, st, msg) {ip, st, #ip, msg},
    HGV_NLP_STATUS_TABLE(HGV_X_ROW)
#undef HGV_X_ROW
};

hgv_status hgv_nlp_status(int ipopt_status, const char **name, const char **message)
{
    for (size_t i = 0; i < sizeof nlp_status / sizeof nlp_status[0]; i++)
        if (nlp_status[i].ipopt == ipopt_status) {
            if (name) *name = nlp_status[i].name;
            if (message) *message = nlp_status[i].message;
            return nlp_status[i].status;
        }
    if (name) *name = "unknown";
    if (message) *message = "Ipopt returned an unknown status";
    return HGV_ERR_SOLVER;
}

/* ---- callbacks --------------------------------------------------------------- */

typedef struct {
    hgv_colloc *c;
    double eval_time, deriv_time;
    int nf, ng, njac, nhess, iter;
    int stopped;
} solve_ctx;

static Bool cb_f(Index n, Number *x, Bool new_x, Number *f, UserDataPtr ud)
{
    solve_ctx *s = ud;
    double t0 = hgv_clock_s();
    (void)n;
    s->c->same_z = !new_x; /* Ipopt's word that x is the last call's: the cache need not compare */
    hgv_status st = hgv_colloc_eval_objective(s->c, x, f);
    s->nf++;
    s->eval_time += hgv_clock_s() - t0;
    return st == HGV_OK;
}

static Bool cb_grad(Index n, Number *x, Bool new_x, Number *grad, UserDataPtr ud)
{
    solve_ctx *s = ud;
    double t0 = hgv_clock_s();
    (void)n;
    s->c->same_z = !new_x;
    hgv_status st = hgv_colloc_eval_gradient(s->c, x, grad);
    double dt = hgv_clock_s() - t0;
    s->eval_time += dt;
    s->deriv_time += dt;
    return st == HGV_OK;
}

static Bool cb_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    solve_ctx *s = ud;
    double t0 = hgv_clock_s();
    (void)n, (void)m;
    s->c->same_z = !new_x;
    hgv_status st = hgv_colloc_eval_constraints(s->c, x, g);
    s->ng++;
    s->eval_time += hgv_clock_s() - t0;
    return st == HGV_OK;
}

static Bool cb_jac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *rows, Index *cols,
                   Number *values, UserDataPtr ud)
{
    solve_ctx *s = ud;
    (void)n, (void)m, (void)nele;
    if (!values) {
        hgv_colloc_jacobian_structure(s->c, rows, cols);
        return TRUE;
    }
    double t0 = hgv_clock_s();
    s->c->same_z = !new_x;
    hgv_status st = hgv_colloc_eval_jacobian(s->c, x, values);
    s->njac++;
    double dt = hgv_clock_s() - t0;
    s->eval_time += dt;
    s->deriv_time += dt;
    return st == HGV_OK;
}

static Bool cb_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda,
                 Bool new_lambda, Index nele, Index *rows, Index *cols, Number *values,
                 UserDataPtr ud)
{
    solve_ctx *s = ud;
    (void)n, (void)m, (void)new_lambda, (void)nele;
    if (!values) {
        hgv_colloc_hessian_structure(s->c, rows, cols);
        return TRUE;
    }
    double t0 = hgv_clock_s();
    s->c->same_z = !new_x;
    hgv_status st = hgv_colloc_eval_hessian(s->c, x, obj_factor, lambda, values);
    s->nhess++;
    double dt = hgv_clock_s() - t0;
    s->eval_time += dt;
    s->deriv_time += dt;
    return st == HGV_OK;
}

static Bool cb_iter(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du, Number mu,
                    Number d_norm, Number reg, Number alpha_du, Number alpha_pr, Index ls,
                    UserDataPtr ud)
{
    solve_ctx *s = ud;
    (void)d_norm, (void)reg, (void)alpha_du, (void)alpha_pr, (void)ls;
    s->iter = iter;
    if (!s->c->progress) return TRUE;
    hgv_colloc_progress p = {iter, alg_mod == 1, obj * s->c->ocp.obj_scale, inf_pr, inf_du, mu, s->c->N};
    if (s->c->progress(s->c->progress_ctx, &p) == 0) return TRUE;
    s->stopped = 1;
    return FALSE;
}

/* ---- options ------------------------------------------------------------------ */

static Bool set_int(IpoptProblem nlp, const char *name, long v)
{
    return AddIpoptIntOption(nlp, (char *)name, (Int)v);
}
static Bool set_num(IpoptProblem nlp, const char *name, double v)
{
    return AddIpoptNumOption(nlp, (char *)name, v);
}
static Bool set_str(IpoptProblem nlp, const char *name, const char *v)
{
    return AddIpoptStrOption(nlp, (char *)name, (char *)v);
}

/* The defaults of ocp.h (silent, MUMPS, exact Hessian); why each is
 * chosen, with the measurements: results/bench/solver-options.md. */
static int set_defaults(IpoptProblem nlp, int warm)
{
    int ok = set_str(nlp, "sb", "yes") && set_int(nlp, "print_level", 0) &&
             set_str(nlp, "linear_solver", "mumps") && set_int(nlp, "mumps_mem_percent", 10) &&
             set_int(nlp, "mumps_permuting_scaling", 0) &&
             set_int(nlp, "min_refinement_steps", 0) &&
             set_str(nlp, "hessian_approximation", "exact") && set_num(nlp, "tol", HGV_NLP_TOL) &&
             set_int(nlp, "max_iter", 3000);
    if (ok && warm) /* start close to the previous solution, barrier already small */
        ok = set_str(nlp, "warm_start_init_point", "yes") &&
             set_num(nlp, "warm_start_bound_push", 1e-6) &&
             set_num(nlp, "warm_start_slack_bound_push", 1e-6) &&
             set_num(nlp, "warm_start_mult_bound_push", 1e-6) && set_num(nlp, "mu_init", 1e-6);
    return ok;
}

/* One user option; an integer is retried as a number and an integral number
 * as an integer, since a problem file cannot tell Ipopt's types apart. */
static int set_user_option(IpoptProblem nlp, const hgv_solver_option *o)
{
    switch (o->type) {
    case HGV_OPT_INT:
        return set_int(nlp, o->name, o->ival) || set_num(nlp, o->name, (double)o->ival);
    case HGV_OPT_NUM:
        if (set_num(nlp, o->name, o->nval)) return 1;
        return o->nval == floor(o->nval) && fabs(o->nval) < 2e9 && set_int(nlp, o->name, (long)o->nval);
    case HGV_OPT_STR:
        return set_str(nlp, o->name, o->sval);
    }
    return 0;
}

/* Ipopt reports a rejected option on stdout the moment it is set, before
 * print_level applies. The library never prints, so stdout points at
 * /dev/null while options are set (process-wide: another thread's output
 * in that window is lost too). Returns the saved descriptor or -1. */
static int mute_stdout(void)
{
    fflush(stdout);
    int saved = dup(STDOUT_FILENO), null = open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) dup2(null, STDOUT_FILENO);
    if (null >= 0) close(null);
    return saved;
}

static void unmute_stdout(int saved)
{
    fflush(stdout);
    if (saved < 0) return;
    dup2(saved, STDOUT_FILENO);
    close(saved);
}

/* The settings the user's options may override. */
static int set_before_user(IpoptProblem nlp, const hgv_nlp_settings *s)
{
    int ok = 1;
    if (s->start_push > 0.0)
        ok = set_num(nlp, "mu_init", s->start_push) && set_num(nlp, "bound_push", s->start_push) &&
             set_num(nlp, "bound_frac", s->start_push);
    if (ok && s->light_factorisation)
        ok = set_int(nlp, "mumps_pivot_order", 0) && set_int(nlp, "mumps_scaling", 0);
    return ok;
}

/* The settings that override the user's options. */
static int set_after_user(IpoptProblem nlp, const hgv_nlp_settings *s)
{
    int ok = 1;
    if (s->tol > 0.0) ok = set_num(nlp, "tol", s->tol);
    if (ok && s->mu_init > 0.0) ok = set_num(nlp, "mu_init", s->mu_init);
    if (ok && s->keep_interior) ok = set_str(nlp, "honor_original_bounds", "no");
    return ok;
}

double hgv_nlp_tol(const hgv_solver_option *opts, int nopts)
{
    double tol = HGV_NLP_TOL;
    for (int i = 0; i < nopts; i++)
        if (!strcmp(opts[i].name, "tol")) tol = opts[i].type == HGV_OPT_INT ? (double)opts[i].ival : opts[i].nval;
    return tol;
}

static hgv_status apply_options(IpoptProblem nlp, int warm, const hgv_nlp_settings *set,
                                const hgv_solver_option *opts, int nopts, hgv_error *err)
{
    int saved = mute_stdout(), bad = -1, ok = set_defaults(nlp, warm) && set_before_user(nlp, set);
    for (int i = 0; i < nopts && ok && bad < 0; i++)
        if (!set_user_option(nlp, &opts[i])) bad = i;
    if (ok && bad < 0) ok = set_after_user(nlp, set);
    unmute_stdout(saved);
    if (!ok)
        return hgv_error_set(err, HGV_ERR_SOLVER, "hgv_colloc_solve",
                             "this Ipopt rejected hgvopt's default options (is MUMPS available?)");
    if (bad >= 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_colloc_solve", "", opts[bad].line,
                                opts[bad].name,
                                "Ipopt rejected option '%s' (line %d): unknown name, wrong "
                                "type or value out of range",
                                opts[bad].name, opts[bad].line);
    return HGV_OK;
}

/* ---- the result --------------------------------------------------------------- */

static hgv_status alloc_result(hgv_colloc_result *r, const hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    size_t P = (size_t)c->P;
    r->tau = hgv_malloc(sizeof(double) * P);
    r->t = hgv_malloc(sizeof(double) * P);
    r->is_node = hgv_malloc(sizeof(int) * P);
    r->x = hgv_calloc(P * (size_t)o->nx, sizeof(double));
    r->u = hgv_calloc(P * (size_t)o->nu + 1, sizeof(double));
    r->path = hgv_calloc(P * (size_t)o->npath + 1, sizeof(double));
    r->path_mult = hgv_calloc(P * (size_t)o->npath + 1, sizeof(double));
    r->x_bound_mult = hgv_calloc(P * (size_t)o->nx, sizeof(double));
    r->u_bound_mult = hgv_calloc(P * (size_t)o->nu + 1, sizeof(double));
    r->costate = hgv_calloc(P * (size_t)o->nx, sizeof(double));
    r->z = hgv_malloc(sizeof(double) * (size_t)c->n);
    r->lambda = hgv_calloc((size_t)c->m + 1, sizeof(double));
    r->z_lo_mult = hgv_calloc((size_t)c->n, sizeof(double));
    r->z_hi_mult = hgv_calloc((size_t)c->n, sizeof(double));
    r->z_scale = hgv_malloc(sizeof(double) * (size_t)c->n);
    r->g_scale = hgv_malloc(sizeof(double) * ((size_t)c->m + 1));
    r->interval_point = hgv_malloc(sizeof(int) * ((size_t)c->N + 1));
    int ok = r->tau && r->t && r->is_node && r->x && r->u && r->path && r->path_mult &&
             r->x_bound_mult && r->u_bound_mult && r->costate && r->z && r->lambda &&
             r->z_lo_mult && r->z_hi_mult && r->z_scale && r->g_scale && r->interval_point;
    return ok ? HGV_OK : HGV_ERR_NOMEM;
}

/* Physical states, controls (HS-mean midpoints: the node mean) and bound
 * sensitivities dJ/d(bound) = obj_scale (zL - zU) / scale. */
static void unscale_points(hgv_colloc_result *r, const hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    for (int p = 0; p < c->P; p++) {
        for (int i = 0; i < o->nx; i++) {
            int col = c->xcol[p] + i;
            r->x[p * o->nx + i] = r->z[col] * o->x_scale[i];
            r->x_bound_mult[p * o->nx + i] = o->obj_scale * (r->z_lo_mult[col] - r->z_hi_mult[col]) / o->x_scale[i];
        }
        for (int j = 0; j < o->nu; j++) {
            if (c->ucol[p] >= 0) {
                int col = c->ucol[p] + j, alias = p > 0 && c->ucol[p] == c->ucol[p - 1];
                r->u[p * o->nu + j] = r->z[col] * o->u_scale[j];
                if (!alias) /* a Radau end's control is the point before's: its bound counted there */
                    r->u_bound_mult[p * o->nu + j] =
                        o->obj_scale * (r->z_lo_mult[col] - r->z_hi_mult[col]) / o->u_scale[j];
            } else {
                r->u[p * o->nu + j] = 0.5 * (r->z[c->ucol[p - 1] + j] + r->z[c->ucol[p + 1] + j]) * o->u_scale[j];
            }
        }
    }
}

/* Radau: -mu obj_scale / (x_scale w_r) at each collocation point; at the
 * phase's end the last segment's polynomial through them, extrapolated
 * (not at a boundary: the next phase's first point). */
static void radau_costates(hgv_colloc_result *r, const hgv_colloc *c, const hgv_cphase *ph)
{
    const hgv_ocp *o = &c->ocp;
    int nx = o->nx, last = ph->P - 1, gl = ph->k0 + ph->N - 1, d = c->kdeg[gl];
    double *cs = r->costate + (size_t)ph->p0 * nx, l[HGV_RADAU_MAX_DEGREE];
    const double *lam = r->lambda + ph->row0;
    for (int g = ph->k0; g <= gl; g++)
        for (int q = 0; q < c->kdeg[g]; q++) {
            int p = c->kp[g] + q - ph->p0;
            for (int i = 0; i < nx; i++)
                cs[p * nx + i] = -lam[p * nx + i] * o->obj_scale / (o->x_scale[i] * c->rule[c->kdeg[g]].w[q]);
        }
    if (ph + 1 < c->ph + c->K) return;
    hgv_lagrange_basis(d, c->rule[d].s, 1.0, 0, l);
    for (int i = 0; i < nx; i++) {
        double v = 0.0;
        for (int q = 0; q < d; q++) v += l[q] * cs[(last - d + q) * nx + i];
        cs[last * nx + i] = v;
    }
}

/* Costates from the defect multipliers (ocp.h): -mu obj_scale / x_scale at
 * interval midpoints, linear in tau between them at the nodes; phase by
 * phase (a boundary node takes the later phase's). */
static hgv_status phase_costates(hgv_colloc_result *r, const hgv_colloc *c, const hgv_cphase *ph)
{
    const hgv_ocp *o = &c->ocp;
    if (c->deg) {
        radau_costates(r, c, ph);
        return HGV_OK;
    }
    int nx = o->nx, N = ph->N, hs = c->method != HGV_METHOD_TRAPEZOIDAL;
    const double *mesh = c->mesh + ph->m0;
    double *cs = r->costate + (size_t)ph->p0 * nx;
    const double *lam = r->lambda + ph->row0;
    for (int k = 0; k < N; k++) { /* interval k's value, parked at its midpoint or node k */
        int row = (hs ? 2 * k + 1 : k) * nx, p = hs ? 2 * k + 1 : k;
        for (int i = 0; i < nx; i++)
            cs[p * nx + i] = -lam[row + i] * o->obj_scale / o->x_scale[i];
    }
    double *tmp = hs ? NULL : hgv_malloc(sizeof(double) * (size_t)(N * nx));
    const double *mu = hs ? NULL : tmp;
    if (!hs && !tmp) return HGV_ERR_NOMEM;
    if (!hs) memcpy(tmp, cs, sizeof(double) * (size_t)(N * nx));
    for (int k = 0; k <= N; k++) {
        int a = k == 0 ? 0 : (k == N ? N - 2 : k - 1), b = a + 1; /* neighbouring intervals */
        if (N == 1) a = b = 0;
        double ta = 0.5 * (mesh[a] + mesh[a + 1]), tb = 0.5 * (mesh[b] + mesh[b + 1]);
        double w = b == a ? 0.0 : (mesh[k] - ta) / (tb - ta);
        int p = hs ? 2 * k : k;
        if (k == N && ph + 1 < c->ph + c->K) continue; /* the next phase's first node */
        for (int i = 0; i < nx; i++) {
            double va = hs ? cs[(2 * a + 1) * nx + i] : mu[a * nx + i];
            double vb = hs ? cs[(2 * b + 1) * nx + i] : mu[b * nx + i];
            cs[p * nx + i] = (1.0 - w) * va + w * vb;
        }
    }
    hgv_free(tmp);
    return HGV_OK;
}

static hgv_status costates(hgv_colloc_result *r, const hgv_colloc *c)
{
    hgv_status s = HGV_OK;
    for (int k = c->K - 1; k >= 0 && !s; k--) s = phase_costates(r, c, &c->ph[k]);
    return s;
}

/* Path values, path and end-point sensitivities dJ/d(limit) = -lambda obj_scale / scale
 * (a boundary point: the sum of both phases'). */
static void constraint_outputs(hgv_colloc_result *r, hgv_colloc *c)
{
    int ok = hgv_colloc_eval_jets(c, r->z, 1) == HGV_OK;
    for (int q = 0; q < c->K; q++) {
        const hgv_cphase *ph = &c->ph[q];
        const hgv_ocp *o = &c->pocp[q];
        for (int i = 0; i < ph->P; i++)
            for (int j = 0; j < o->npath; j++) {
                int row = ph->row0 + ph->ndef + i * o->npath + j, p = ph->p0 + i;
                double m = -r->lambda[row] * o->obj_scale / o->path_scale[j];
                if (ok) r->path[p * o->npath + j] = c->jet[c->group[ph->g0 + i].jet0 + o->nx + j].v;
                if (i == 0 && q > 0) r->path_mult[p * o->npath + j] += m;
                else r->path_mult[p * o->npath + j] = m;
            }
        for (int j = 0; j < o->nend; j++) {
            int row = ph->row0 + ph->ndef + ph->P * o->npath + j;
            double v = ok ? c->jet[c->group[ph->endg].jet0 + c->group[ph->endg].mayer + j].v : 0.0;
            r->phase_end[q][j] = v;
            r->phase_end_mult[q][j] = -r->lambda[row] * o->obj_scale / o->end_scale[j];
            if (q < c->K - 1) continue;
            if (ok) r->end[j] = v;
            r->end_mult[j] = r->phase_end_mult[q][j];
        }
    }
}

/* Largest violation of the (scaled) constraints and variable bounds. */
static double max_violation(const hgv_colloc *c, const double *z, const double *g)
{
    double v = 0.0;
    for (int i = 0; i < c->n; i++) v = fmax(v, fmax(c->z_lo[i] - z[i], z[i] - c->z_hi[i]));
    for (int r = 0; r < c->m; r++) v = fmax(v, fmax(c->g_lo[r] - g[r], g[r] - c->g_hi[r]));
    return v;
}

/* Ipopt 3.11 treats fixed variables as parameters and returns no bound
 * multipliers for them. Stationarity, grad F + J^T lambda - zL + zU = 0,
 * gives zL - zU = (grad F + J^T lambda)_i; split it into zL, zU >= 0. */
static hgv_status fixed_multipliers(hgv_colloc_result *r, hgv_colloc *c)
{
    double *grad = hgv_malloc(sizeof(double) * (size_t)c->n);
    double *jac = hgv_malloc(sizeof(double) * (size_t)(c->nnz_jac > 0 ? c->nnz_jac : 1));
    hgv_status st = grad && jac ? HGV_OK : HGV_ERR_NOMEM;
    if (!st && !hgv_colloc_eval_gradient(c, r->z, grad) &&
        !hgv_colloc_eval_jacobian(c, r->z, jac)) {
        for (int k = 0; k < c->nnz_jac; k++) grad[c->jcol[k]] += r->lambda[c->jrow[k]] * jac[k];
        for (int i = 0; i < c->n; i++)
            if (c->z_lo[i] == c->z_hi[i]) {
                r->z_lo_mult[i] = fmax(grad[i], 0.0);
                r->z_hi_mult[i] = fmax(-grad[i], 0.0);
            }
    }
    hgv_free(grad);
    hgv_free(jac);
    return st;
}

/* HGV_ERR_NOMEM when a scratch array could not be allocated (the fixed
 * variables' multipliers or the trapezoidal costates are then missing). */
static hgv_status fill_result(hgv_colloc_result *r, hgv_colloc *c, const double *g, double F)
{
    const hgv_ocp *o = &c->ocp;
    r->method = c->method;
    r->nx = o->nx, r->nu = o->nu, r->npath = o->npath, r->nend = o->nend;
    r->intervals = c->N, r->npoints = c->P, r->nvars = c->n, r->ncons = c->m;
    memcpy(r->z_scale, c->z_scale, sizeof(double) * (size_t)c->n);
    memcpy(r->g_scale, c->g_scale, sizeof(double) * (size_t)c->m);
    r->obj_scale = o->obj_scale;
    r->tf = r->z[c->tfcol] * o->t_scale;
    r->nphases = c->K;
    hgv_colloc_phase_times(c, r->z, r->phase_t);
    for (int k = 0; k < c->K; k++) {
        r->phase_point[k] = c->ph[k].p0;
        r->phase_interval[k] = c->ph[k].k0;
    }
    r->phase_point[c->K] = c->P - 1;
    r->phase_interval[c->K] = c->N;
    if (c->K > 1) r->tf = r->phase_t[c->K];
    for (int p = 0; p < c->P; p++) {
        r->tau[p] = c->tau[p];
        r->t[p] = r->tf * c->tau[p];
        r->is_node[p] = c->is_node[p];
    }
    memcpy(r->interval_point, c->kp, sizeof(int) * ((size_t)c->N + 1));
    if (c->K > 1) { /* tau over the whole solution */
        hgv_colloc_point_times(c, r->phase_t, r->t);
        for (int p = 0; p < c->P; p++) r->tau[p] = r->t[p] / r->tf;
    }
    hgv_status st = fixed_multipliers(r, c);
    unscale_points(r, c);
    if (!st) st = costates(r, c);
    constraint_outputs(r, c);
    r->objective = F * o->obj_scale;
    r->max_violation = max_violation(c, r->z, g);
    return st;
}

/* ---- solve ------------------------------------------------------------------- */

static hgv_status run_ipopt(hgv_colloc *c, IpoptProblem nlp, hgv_colloc_result *res, hgv_error *err)
{
    solve_ctx s = {c, 0.0, 0.0, 0, 0, 0, 0, 0, 0};
    double *g = hgv_calloc((size_t)c->m + 1, sizeof(double)), F = 0.0;
    if (!g || alloc_result(res, c)) {
        hgv_free(g);
        hgv_colloc_result_free(res);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_colloc_solve", "cannot allocate the result");
    }
    memcpy(res->z, c->z0, sizeof(double) * (size_t)c->n);
    if (c->warm) {
        memcpy(res->lambda, c->lam0, sizeof(double) * (size_t)c->m);
        memcpy(res->z_lo_mult, c->zl0, sizeof(double) * (size_t)c->n);
        memcpy(res->z_hi_mult, c->zu0, sizeof(double) * (size_t)c->n);
    }
    c->cache_level = 0;
    double t0 = hgv_clock_s();
    int st = IpoptSolve(nlp, res->z, g, &F, res->lambda, res->z_lo_mult, res->z_hi_mult, &s);
    res->solve_time_s = hgv_clock_s() - t0;
    res->eval_time_s = s.eval_time;
    res->deriv_time_s = s.deriv_time;
    res->nnz_jac = c->nnz_jac, res->nnz_hess = c->nnz_hess;
    res->iterations = s.iter;
    res->n_eval_f = s.nf, res->n_eval_g = s.ng, res->n_eval_jac = s.njac, res->n_eval_hess = s.nhess;
    hgv_status filled = fill_result(res, c, g, F);
    hgv_free(g);
    const char *msg;
    res->ipopt_status = st;
    res->status = hgv_nlp_status(st, &res->ipopt_status_name, &msg);
    if (filled) /* Ipopt ran, but part of the result could not be computed */
        return res->status = hgv_error_set(err, filled, "hgv_colloc_solve",
                                           "no memory for the result's multipliers and costates");
    if (res->status != HGV_OK)
        hgv_error_set(err, res->status, "hgv_colloc_solve", "%s (Ipopt: %s after %d iterations)",
                      msg, res->ipopt_status_name, res->iterations);
    return res->status;
}

hgv_status hgv_colloc_solve(hgv_colloc *c, const hgv_solver_option *opts, int nopts,
                            hgv_colloc_result *res, hgv_error *err)
{
    const hgv_nlp_settings none = {0};
    return hgv_colloc_solve_with(c, &none, opts, nopts, res, err);
}

hgv_status hgv_colloc_solve_with(hgv_colloc *c, const hgv_nlp_settings *set, const hgv_solver_option *opts,
                                 int nopts, hgv_colloc_result *res, hgv_error *err)
{
    if (!c || !set || !res || (nopts > 0 && !opts))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_solve", "NULL argument");
    memset(res, 0, sizeof *res);
    res->ipopt_status_name = "Not_Run";
    res->ipopt_status = HGV_NLP_NOT_RUN;
    hgv_status rs = hgv_blas_reserve(err);
    if (rs) return res->status = rs;
    IpoptProblem nlp = CreateIpoptProblem(c->n, c->z_lo, c->z_hi, c->m, c->g_lo, c->g_hi,
                                          c->nnz_jac, c->nnz_hess, 0, cb_f, cb_g, cb_grad, cb_jac, cb_h);
    if (!nlp) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_colloc_solve", "cannot create the Ipopt problem");
    hgv_status s = apply_options(nlp, c->warm, set, opts, nopts, err);
    if (!s) {
        SetIntermediateCallback(nlp, cb_iter);
        s = run_ipopt(c, nlp, res, err);
    }
    FreeIpoptProblem(nlp);
    return s;
}
