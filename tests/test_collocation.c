/* The collocation core on textbook problems with analytic optima:
 * Bryson-Denham (state-constrained, fixed tf) and the brachistochrone
 * (free tf). Convergence orders, multipliers, costates, warm start,
 * guesses, options and status mapping. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "ocp_examples.h"
#include "ocp_solve.h"
#include "test_helpers.h"

#define BD_L (1.0 / 9.0)
#define BD_J (4.0 / (9.0 * BD_L))          /* J* = 4 / (9 l) = 4 */
#define BD_DJDL (-4.0 / (9.0 * BD_L * BD_L)) /* dJ/dl = -36 */

/* ---- Bryson-Denham -------------------------------------------------------------- */

/* The exact solution is piecewise cubic in x with junctions at t = 1/3, 2/3:
 * on meshes with N divisible by 3 Hermite-Simpson represents it exactly, so
 * the only error left is Ipopt's: bound_relax_factor = 1e-8 relaxes x <= l
 * by 1e-8, moving J by dJ/dl * 1e-8 = 3.6e-7, plus tol = 1e-8. Hence 1e-6. */
static void test_bd_hermite_simpson_exact(void **state)
{
    (void)state;
    hgv_ocp o;
    bd_setup(&o, BD_L);
    for (int m = HGV_METHOD_HERMITE_SIMPSON; m <= HGV_METHOD_HERMITE_SIMPSON_MEAN; m++) {
        double e = objective_error(&o, (hgv_method)m, 12, BD_J);
        assert_true(fabs(e) < 1e-6);
    }
}

/* Order checks (hgv_test_order): per halving of h = 1/N the error falls by
 * 2^p within the margin |c| h / 2 of the next term of its expansion; on
 * these smooth problems of unit time scale |c| <= 4, so the margin is 2 / N
 * of the coarser mesh (N >= 6: below 1/3, rejecting the neighbouring
 * orders). */
#define ORDER_MARGIN(N) (2.0 / (N))

/* Trapezoidal is second order: 4 per doubling of N (24 -> 48 -> 96; the
 * uniform meshes have nodes at the junctions 1/3 and 2/3). */
static void test_bd_trapezoidal_order(void **state)
{
    (void)state;
    hgv_ocp o;
    bd_setup(&o, BD_L);
    double e24 = objective_error(&o, HGV_METHOD_TRAPEZOIDAL, 24, BD_J);
    double e48 = objective_error(&o, HGV_METHOD_TRAPEZOIDAL, 48, BD_J);
    double e96 = objective_error(&o, HGV_METHOD_TRAPEZOIDAL, 96, BD_J);
    assert_true(e24 > 0.0 && e48 > 0.0 && e96 > 0.0);
    hgv_test_order("trapezoidal 24 -> 48", e24, e48, 2, ORDER_MARGIN(24));
    hgv_test_order("trapezoidal 48 -> 96", e48, e96, 2, ORDER_MARGIN(48));
}

static double mult_sum(const hgv_colloc_result *r)
{
    double s = 0.0;
    for (int p = 0; p < r->npoints * r->npath; p++) s += r->path_mult[p];
    return s;
}

/* Path multipliers are dJ/d(limit) per point: their sum must be the
 * analytic dJ/dl = -4 / (9 l^2) = -36 and agree with a central difference
 * of two solves at l +- 1e-3 (truncation (1e-3)^2 |J'''| / 6 = 2.9e-3, i.e.
 * 8e-5 relative, since J''' = -24 / (9 l^4) = -17496). Each solve uses a
 * mesh with nodes at the junctions 3l and 1 - 3l, where HS is exact, so
 * only Ipopt's tolerance is left: tol 1e-8 on J ~ 4 over the difference's
 * 2e-3 is 2e-5 of dJ/dl; 1e-3 relative covers it and the 8e-5 truncation.
 * Also: zero off the constrained arc [3l, 1 - 3l], non-positive on it. */
static hgv_colloc *bd_junction_mesh(hgv_ocp *o, double l)
{
    double mesh[25];
    bd_setup(o, l);
    for (int k = 0; k <= 8; k++) {
        mesh[k] = 3.0 * l * k / 8.0;                            /* [0, 3l] */
        mesh[8 + k] = 3.0 * l + (1.0 - 6.0 * l) * k / 8.0;      /* [3l, 1 - 3l] */
        mesh[16 + k] = 1.0 - 3.0 * l + 3.0 * l * k / 8.0;       /* [1 - 3l, 1] */
    }
    mesh[24] = 1.0;
    return make(o, HGV_METHOD_HERMITE_SIMPSON, 24, mesh);
}

static void test_bd_multipliers(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r, rp, rm;
    double d = 1e-3;
    hgv_colloc *c = bd_junction_mesh(&o, BD_L);
    solve_ok(c, &o, &r);
    hgv_colloc_free(&c);
    c = bd_junction_mesh(&o, BD_L + d);
    solve_ok(c, &o, &rp);
    hgv_colloc_free(&c);
    c = bd_junction_mesh(&o, BD_L - d);
    solve_ok(c, &o, &rm);
    hgv_colloc_free(&c);
    double fd = (rp.objective - rm.objective) / (2.0 * d), s = mult_sum(&r);
    assert_true(fabs(s - BD_DJDL) < 1e-3 * fabs(BD_DJDL));
    assert_true(fabs(fd - BD_DJDL) < 1e-3 * fabs(BD_DJDL));
    for (int p = 0; p < r.npoints; p++) {
        assert_true(r.path_mult[p] <= 1e-6);
        if (r.t[p] < 3.0 * BD_L - 1e-9 || r.t[p] > 1.0 - 3.0 * BD_L + 1e-9)
            assert_true(fabs(r.path_mult[p]) < 1e-4);
    }
    hgv_colloc_result_free(&r);
    hgv_colloc_result_free(&rp);
    hgv_colloc_result_free(&rm);
}

/* Costates on the unconstrained arc t < 1/3: lambda_v = -u = 6 (1 - 3t),
 * lambda_x = 2 / (9 l^2) = 18 (H = u^2/2 + lambda_x v + lambda_v u). The
 * costates from HS's defect multipliers are second-order accurate, h^2 =
 * 4e-4 of their scale 18 x (l^-1 ~ 10 per unit t): 1e-3 for lambda_v,
 * linear on the arc, 1e-2 for lambda_x and the bound multipliers, whose
 * error the junction at 3l concentrates. Trapezoidal converges at second
 * order: lambda_x's error falls by 4 from N = 48 to 96. */
static void test_bd_costates(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    bd_setup(&o, BD_L);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 48, NULL);
    solve_ok(c, &o, &r);
    for (int p = 0; p < r.npoints && r.t[p] < 0.3; p++) {
        assert_true(fabs(r.costate[2 * p + 1] - 6.0 * (1.0 - 3.0 * r.t[p])) < 1e-3);
        assert_true(fabs(r.costate[2 * p] - 18.0) < 1e-2);
    }
    /* The fixed initial state's sensitivity dJ/dx(0) is lambda(0) = (18, 6),
     * that of the fixed final state dJ/dx(1) is -lambda(1) = (18, -6). */
    int last = r.npoints - 1;
    assert_true(fabs(r.x_bound_mult[0] - 18.0) < 1e-2 && fabs(r.x_bound_mult[1] - 6.0) < 1e-2);
    assert_true(fabs(r.x_bound_mult[2 * last] - 18.0) < 1e-2 && fabs(r.x_bound_mult[2 * last + 1] + 6.0) < 1e-2);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
    double err[2];
    for (int k = 0; k < 2; k++) {
        c = make(&o, HGV_METHOD_TRAPEZOIDAL, 48 << k, NULL);
        solve_ok(c, &o, &r);
        err[k] = fabs(r.costate[0] - 18.0);
        hgv_colloc_result_free(&r);
        hgv_colloc_free(&c);
    }
    hgv_test_order("trapezoidal costate 48 -> 96", err[0], err[1], 2, ORDER_MARGIN(48));
}

/* ---- brachistochrone (free final time) ----------------------------------------- */

/* HS is fourth order on this smooth problem: 16 per doubling of N, on N =
 * 6 -> 12 -> 24 (beyond, its error nears Ipopt's tol 1e-8 on O(1)
 * numbers). Trapezoidal: 4, on N = 24 -> 48 -> 96. */
static void test_brachistochrone_orders(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    double T = br_tf_exact(), e[3], t[3];
    for (int k = 0; k < 3; k++) e[k] = objective_error(&o, HGV_METHOD_HERMITE_SIMPSON, 6 << k, T);
    hgv_test_order("HS 6 -> 12", e[0], e[1], 4, ORDER_MARGIN(6));
    hgv_test_order("HS 12 -> 24", e[1], e[2], 4, ORDER_MARGIN(12));
    for (int k = 0; k < 3; k++) t[k] = objective_error(&o, HGV_METHOD_TRAPEZOIDAL, 24 << k, T);
    hgv_test_order("trapezoidal 24 -> 48", t[0], t[1], 2, ORDER_MARGIN(24));
    hgv_test_order("trapezoidal 48 -> 96", t[1], t[2], 2, ORDER_MARGIN(48));
    /* The two methods agree as N grows: their gap is the trapezoidal error
     * (HS's is 1e-4 of it), 16 over two doublings, 24 -> 96, within
     * (1 + c h / 2)(1 + c h / 4) - 1 = 3 |c| h / 4 = 0.125 (|c| <= 4, as above). */
    double g24 = fabs(objective_error(&o, HGV_METHOD_HERMITE_SIMPSON, 24, T) - t[0]);
    double g96 = fabs(objective_error(&o, HGV_METHOD_HERMITE_SIMPSON, 96, T) - t[2]);
    hgv_test_order("|HS - trapezoidal| 24 -> 96", g24, g96, 4, 3.0 / 24);
    /* HS-mean ties the midpoint control to the node mean. The optimal
     * control theta = w t / 2 is linear, so the mean is its midpoint value
     * and HS-mean keeps HS's fourth order here. */
    double m6 = objective_error(&o, HGV_METHOD_HERMITE_SIMPSON_MEAN, 6, T);
    double m12 = objective_error(&o, HGV_METHOD_HERMITE_SIMPSON_MEAN, 12, T);
    assert_true(m12 > 0.0);
    hgv_test_order("HS-mean 6 -> 12", m6, m12, 4, ORDER_MARGIN(6));
}

/* Along the optimum the cycloid parameter is p = w t, w = sqrt(g / a), and
 * the control theta = p / 2 (tan theta = dx/dy = tan(p/2)). HS at N = 24:
 * state error O(h^4), a (pf / N)^4 = 4.8e-5 m times Simpson's constant
 * (1/180): 3e-7 m; 1e-5 m. Control from hgv_colloc_control_at between the
 * points: 1e-4 rad (the quadratic control interpolant of a linear law is
 * exact, leaving the solution's error: tol 1e-8 over the weak
 * determination of theta at small v; the start, where v = 0 leaves theta
 * undetermined, is excluded). */
static void test_brachistochrone_path(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    br_setup(&o);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 24, NULL);
    solve_ok(c, &o, &r);
    double w = sqrt(BR_G / BR_A);
    assert_true(fabs(r.tf - br_tf_exact()) < 1e-8);
    for (int p = 0; p < r.npoints; p++) {
        double ph = w * r.t[p];
        assert_true(fabs(r.x[3 * p] - BR_A * (ph - sin(ph))) < 1e-5);
        assert_true(fabs(r.x[3 * p + 1] - BR_A * (1.0 - cos(ph))) < 1e-5);
        double u;
        hgv_colloc_control_at(&r, r.t[p], &u); /* at a point: the point's own value */
        assert_true(fabs(u - r.u[p]) < 1e-14);
    }
    for (double t = 0.1 * r.tf; t < r.tf; t += 0.0137) {
        double u;
        hgv_colloc_control_at(&r, t, &u);
        assert_true(fabs(u - 0.5 * w * t) < 1e-4);
    }
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* A graded mesh (dense near t = 0, where v = 0) gives the same tf: 1e-7 s,
 * HS error at N = 20 on a mesh at least as fine as uniform N = 12 (2e-8). */
static void test_nonuniform_mesh(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    br_setup(&o);
    double mesh[21];
    for (int k = 0; k <= 20; k++) mesh[k] = pow(k / 20.0, 1.5);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 20, mesh);
    solve_ok(c, &o, &r);
    assert_true(fabs(r.tf - br_tf_exact()) < 1e-7);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* ---- solver plumbing ---------------------------------------------------------- */

/* Warm start from the solution of the same transcription, multipliers
 * included: fewer iterations than the cold start and the same objective
 * (1e-8: both solves meet tol = 1e-8 on O(1) numbers). */
static void test_warm_start(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r, w;
    hgv_error err;
    bd_setup(&o, BD_L);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 24, NULL);
    solve_ok(c, &o, &r);
    assert_int_equal(hgv_colloc_set_guess_result(c, &r, 1, &err), HGV_OK);
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &w, &err), HGV_OK);
    assert_true(w.iterations < r.iterations);
    assert_true(fabs(w.objective - r.objective) < 1e-8);
    { /* the same problem scaled otherwise: through physical units the warm
       * point is its optimum, so at most 2 iterations (measured 1); the raw
       * vectors read in the new scales are not (measured 13). Its objective
       * is the exact 4 within 1e-6: bound_relax_factor 1e-8 relaxes x <= l
       * in the scaled units, moving J by up to ~4e-7 (test_radau.c), and tol. */
        hgv_ocp o2 = o;
        o2.x_scale[0] = 0.25, o2.x_scale[1] = 3.0, o2.u_scale[0] = 5.0, o2.t_scale = 2.0;
        o2.path_scale[0] = 0.1, o2.obj_scale = 4.0;
        hgv_colloc *cs = make(&o2, HGV_METHOD_HERMITE_SIMPSON, 24, NULL);
        hgv_colloc_result ws, wr;
        assert_int_equal(hgv_colloc_set_guess_result(cs, &r, 1, &err), HGV_OK);
        assert_int_equal(hgv_colloc_solve(cs, NULL, 0, &ws, &err), HGV_OK);
        double *zs = r.z_scale;
        r.z_scale = NULL; /* scales unknown: the vectors as they are */
        assert_int_equal(hgv_colloc_set_guess_result(cs, &r, 1, &err), HGV_OK);
        r.z_scale = zs;
        assert_int_equal(hgv_colloc_solve(cs, NULL, 0, &wr, &err), HGV_OK);
        print_message("warm start into other scales: %d iterations (same scales %d, raw vectors %d)\n",
                      ws.iterations, w.iterations, wr.iterations);
        assert_true(ws.iterations <= 2 && wr.iterations > ws.iterations);
        assert_true(fabs(ws.objective - 4.0) < 1e-6);
        hgv_colloc_result_free(&ws);
        hgv_colloc_result_free(&wr);
        hgv_colloc_free(&cs);
    }
    hgv_colloc_result_free(&w);
    /* Onto another mesh: interpolated primal, no multipliers; converges. */
    hgv_colloc *c2 = make(&o, HGV_METHOD_TRAPEZOIDAL, 30, NULL);
    assert_int_equal(hgv_colloc_set_guess_result(c2, &r, 1, &err), HGV_OK);
    assert_int_equal(hgv_colloc_solve(c2, NULL, 0, &w, &err), HGV_OK);
    hgv_colloc_result_free(&w);
    hgv_colloc_free(&c2);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* The guess table is interpolated linearly onto the points (exact for a
 * linear table: 1e-15), HS-mean midpoints carry no control. */
static void test_guess_interpolation(void **state)
{
    (void)state;
    hgv_ocp o;
    toy_setup(&o);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 4, NULL);
    double tau[3] = {0.0, 0.5, 1.0}, x[9], u[6];
    for (int k = 0; k < 3; k++) {
        for (int i = 0; i < 3; i++) x[3 * k + i] = (i + 1) * tau[k] + i; /* linear in tau */
        for (int i = 0; i < 2; i++) u[2 * k + i] = -(i + 1) * tau[k];
    }
    assert_int_equal(hgv_colloc_set_guess(c, 2.0, 3, tau, x, u, NULL), HGV_OK);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    double *z = malloc(sizeof(double) * (size_t)s.nvars), pt[9];
    hgv_colloc_get_guess(c, z);
    hgv_colloc_get_tau(c, pt);
    for (int p = 0, col = 0; p < s.npoints; p++) {
        for (int i = 0; i < 3; i++, col++) assert_true(fabs(z[col] * o.x_scale[i] - ((i + 1) * pt[p] + i)) < 1e-15 * 10);
        for (int i = 0; i < 2; i++, col++) assert_true(fabs(z[col] * o.u_scale[i] + (i + 1) * pt[p]) < 1e-15 * 10);
    }
    assert_true(fabs(z[s.nvars - 1] * o.t_scale - 2.0) < 1e-15);
    double bad[3] = {0.0, 0.7, 0.6};
    assert_int_equal(hgv_colloc_set_guess(c, 2.0, 3, bad, x, u, NULL), HGV_ERR_INPUT);
    free(z);
    hgv_colloc_free(&c);
}

static hgv_solver_option option(const char *name, hgv_opt_type type, double v, const char *s, int line)
{
    hgv_solver_option o;
    memset(&o, 0, sizeof o);
    snprintf(o.name, sizeof o.name, "%s", name);
    o.type = type;
    o.ival = (long)v;
    o.nval = v;
    snprintf(o.sval, sizeof o.sval, "%s", s ? s : "");
    o.line = line;
    return o;
}

/* Options by name: an unknown one is HGV_ERR_INPUT naming it and its
 * line; an integer given for a number option (tol = 1) is accepted; max_iter
 * = 2 maps Maximum_Iterations_Exceeded to HGV_ERR_ITERATION_LIMIT with the
 * result still filled. */
static void test_options_and_limits(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, BD_L);
    hgv_colloc *c = make(&o, HGV_METHOD_TRAPEZOIDAL, 12, NULL);
    hgv_solver_option bad = option("no_such_option", HGV_OPT_NUM, 1.0, NULL, 17);
    assert_int_equal(hgv_colloc_solve(c, &bad, 1, &r, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "no_such_option");
    assert_int_equal(err.line, 17);
    assert_string_equal(r.ipopt_status_name, "Not_Run");
    hgv_colloc_result_free(&r);
    hgv_solver_option ok[2] = {option("tol", HGV_OPT_INT, 1.0, NULL, 3), option("max_iter", HGV_OPT_INT, 2, NULL, 4)};
    assert_int_equal(hgv_colloc_solve(c, ok, 2, &r, &err), HGV_ERR_ITERATION_LIMIT);
    assert_string_equal(r.ipopt_status_name, "Maximum_Iterations_Exceeded");
    assert_int_equal(r.iterations, 2);
    assert_non_null(r.x);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* |u| <= 0.5 cannot turn v = 1 into v = -1 within 1 s (needs |u| >= 2 on
 * average): Ipopt must report infeasibility. */
static void test_infeasible(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, BD_L);
    o.u_lo[0] = -0.5;
    o.u_hi[0] = 0.5;
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 10, NULL);
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_ERR_INFEASIBLE);
    assert_string_equal(r.ipopt_status_name, "Infeasible_Problem_Detected");
    assert_non_null(strstr(err.message, "cannot all be satisfied"));
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* A dynamics function that cannot be evaluated (returns non-zero) at the
 * guess: HGV_ERR_EVAL. */
static int failing_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx, (void)x, (void)u, (void)f, (void)path, (void)lag;
    return 1;
}

static void test_eval_failure(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, BD_L);
    o.dynamics = failing_dynamics;
    hgv_colloc *c = make(&o, HGV_METHOD_TRAPEZOIDAL, 6, NULL);
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_ERR_EVAL);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

typedef struct {
    int calls, last, stop_at;
} progress_log;

static int on_progress(void *ctx, const hgv_colloc_progress *p)
{
    progress_log *l = ctx;
    l->calls++;
    l->last = p->iteration;
    return l->stop_at >= 0 && p->iteration >= l->stop_at;
}

/* The progress callback sees every iteration (0 .. iterations) and can
 * stop the solve (HGV_ERR_NOT_CONVERGED, User_Requested_Stop). */
static void test_progress(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, BD_L);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 12, NULL);
    progress_log log = {0, -1, -1};
    hgv_colloc_set_progress(c, on_progress, &log);
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_OK);
    assert_int_equal(log.calls, r.iterations + 1);
    assert_int_equal(log.last, r.iterations);
    assert_true(r.eval_time_s > 0.0 && r.eval_time_s < r.solve_time_s);
    hgv_colloc_result_free(&r);
    log = (progress_log){0, -1, 3};
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_ERR_NOT_CONVERGED);
    assert_string_equal(r.ipopt_status_name, "User_Requested_Stop");
    assert_int_equal(r.iterations, 3);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* Problem checks name the offending field. */
static void test_ocp_check(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_error err;
    bd_setup(&o, BD_L);
    assert_int_equal(hgv_ocp_check(&o, &err), HGV_OK);
    snprintf(o.x_name[1], sizeof o.x_name[1], "speed");
    o.x_lo[1] = 2.0; /* the path bound misses the initial v = 1 */
    assert_int_equal(hgv_ocp_check(&o, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "speed"));
    bd_setup(&o, BD_L);
    o.u_scale[0] = 0.0;
    assert_int_equal(hgv_ocp_check(&o, &err), HGV_ERR_INPUT);
    bd_setup(&o, BD_L);
    o.nu = HGV_JET_MAX;
    assert_int_equal(hgv_ocp_check(&o, &err), HGV_ERR_INPUT);
    bd_setup(&o, BD_L);
    hgv_colloc *c = NULL;
    double mesh[3] = {0.0, 0.6, 0.5};
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_TRAPEZOIDAL, 2, mesh, &c, &err), HGV_ERR_INPUT);
    assert_null(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bd_hermite_simpson_exact),
        cmocka_unit_test(test_bd_trapezoidal_order),
        cmocka_unit_test(test_bd_multipliers),
        cmocka_unit_test(test_bd_costates),
        cmocka_unit_test(test_brachistochrone_orders),
        cmocka_unit_test(test_brachistochrone_path),
        cmocka_unit_test(test_nonuniform_mesh),
        cmocka_unit_test(test_warm_start),
        cmocka_unit_test(test_guess_interpolation),
        cmocka_unit_test(test_options_and_limits),
        cmocka_unit_test(test_infeasible),
        cmocka_unit_test(test_eval_failure),
        cmocka_unit_test(test_progress),
        cmocka_unit_test(test_ocp_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
