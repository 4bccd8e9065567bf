/* The re-entry optimiser (entry.h, recheck.h) on HGV-A1: the OCP it builds,
 * its derivatives against finite differences, its guesses, trapezoidal and
 * Hermite-Simpson agreeing as N grows, the recheck error falling as N grows,
 * every path limit holding in the recheck, and the objectives' optimality
 * relations. Shuttle-against-Betts is in test_shuttle.c. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "base/alloc.h" /* private: the fault injector */
#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

#define DEG (M_PI / 180.0)

/* Solve p with the given method and N (recheck optional); returns the status. */
static hgv_status solve(const hgv_problem *p, hgv_method m, int n, int recheck, hgv_entry_solution *s)
{
    hgv_entry_options o;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    o.method = m;
    o.intervals = n;
    o.recheck = recheck;
    hgv_status st = hgv_entry_solve(p, &o, s, &err);
    if (st != HGV_OK) print_message("  %s N=%d: %s\n", hgv_method_name(m), n, err.message);
    return st;
}

/* ---- the OCP ------------------------------------------------------------------- */

/* hgv-a1-max-range.ini maps onto the OCP as entry.h says: x(0) fixed at the
 * entry state, x(tf) at 25 km / 1500 m/s, one path constraint per limit
 * in the documented order, the control bounds of the file, the safety
 * bounds, and O(1) scales. */
static void test_setup(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_entry e;
    hgv_ocp o;
    hgv_error err;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_OK);
    assert_int_equal(o.nx, 6);
    assert_int_equal(o.nu, 2);
    assert_int_equal(o.npath, 3);
    assert_int_equal(e.path_quantity[0], HGV_P_HEAT);
    assert_int_equal(e.path_quantity[2], HGV_P_LOAD);
    assert_true(o.path_hi[0] == 5e6 && o.path_hi[1] == 80e3 && o.path_hi[2] == 8.0);
    assert_true(o.x0_lo[HGV_X_H] == 80e3 && o.x0_hi[HGV_X_H] == 80e3);
    assert_true(o.x0_lo[HGV_X_GAMMA] == -2.0 * DEG);
    assert_true(o.xf_lo[HGV_X_H] == 25e3 && o.xf_hi[HGV_X_V] == 1500.0);
    assert_true(isinf(o.xf_lo[HGV_X_GAMMA]) && isinf(o.xf_hi[HGV_X_PSI]));
    assert_true(o.u_lo[HGV_U_LIFT] == 0.0 && o.u_hi[HGV_U_LIFT] == 0.5);
    assert_true(o.x_lo[HGV_X_H] == 0.0 && o.x_lo[HGV_X_V] > 0.0);
    assert_true(fabs(o.x_hi[HGV_X_GAMMA] - 89.0 * DEG) < 1e-15);
    assert_true(o.x_scale[HGV_X_H] == 80e3 && o.x_scale[HGV_X_V] == 6500.0);
    assert_true(o.mayer != NULL); /* max-downrange is a Mayer term */
    assert_int_equal(o.has_lagrange, 0);
    /* min-heat-load: a Lagrange term and no Mayer term */
    p->objective = HGV_OBJ_MIN_HEAT_LOAD;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_NONDIM, &e, &o, &err), HGV_OK);
    assert_int_equal(o.has_lagrange, 1);
    assert_null(o.mayer);
    assert_true(fabs(o.x_scale[HGV_X_H] - 6371e3) < 1e-6); /* NONDIM: lengths by R */
    free(p);
}

/* A problem without [solve] and a start outside the safety bounds are
 * input errors, not solver failures. */
static void test_setup_errors(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-heuristics.ini");
    hgv_entry e;
    hgv_ocp o;
    hgv_error err;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_ERR_INPUT);
    free(p);
    p = hgv_test_problem("hgv-a1-max-range.ini");
    p->x0[HGV_X_GAMMA] = -89.5 * DEG; /* beyond |gamma| <= 89 deg */
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "flight-path angle"));
    free(p);
}

/* ---- derivatives ----------------------------------------------------------------- */

/* Deterministic pseudo-random numbers in [-1, 1]. */
static double rnd(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 32767.5 - 1.0;
}

/* Central differences with step FD_H on O(1) scaled variables: truncation
 * ~ h^2 |f'''| ~ 1e-12, rounding ~ eps |f| / h ~ 1e-10; FD_TOL = 1e-6
 * relative to max(1, |value|) leaves four orders of margin. */
#define FD_H 1e-6
#define FD_TOL 1e-6

typedef struct {
    hgv_colloc *c;
    int n, m, nnzj, nnzh;
    int *jr, *jc, *hr, *hc;
    double *z, *g1, *g2, *jac, *lam, *gl1, *gl2, *hess, *w;
} fd_ctx;

/* grad L = grad F + J^T lambda at z into out[n]. */
static void lagrangian_gradient(fd_ctx *f, const double *z, double *out)
{
    assert_int_equal(hgv_colloc_eval_gradient(f->c, z, out), HGV_OK);
    assert_int_equal(hgv_colloc_eval_jacobian(f->c, z, f->w), HGV_OK);
    for (int k = 0; k < f->nnzj; k++)
        out[f->jc[k]] += f->lam[f->jr[k]] * f->w[k];
}

static int close_enough(double a, double b)
{
    return fabs(a - b) <= FD_TOL * fmax(1.0, fabs(b));
}

/* Column j of the Jacobian and of the Hessian of the Lagrangian against
 * central differences of g and of grad L. */
static void check_column(fd_ctx *f, int j)
{
    double zj = f->z[j];
    f->z[j] = zj + FD_H;
    assert_int_equal(hgv_colloc_eval_constraints(f->c, f->z, f->g1), HGV_OK);
    lagrangian_gradient(f, f->z, f->gl1);
    f->z[j] = zj - FD_H;
    assert_int_equal(hgv_colloc_eval_constraints(f->c, f->z, f->g2), HGV_OK);
    lagrangian_gradient(f, f->z, f->gl2);
    f->z[j] = zj;
    for (int r = 0; r < f->m; r++)
        f->g1[r] = (f->g1[r] - f->g2[r]) / (2 * FD_H);
    for (int i = 0; i < f->n; i++)
        f->gl1[i] = (f->gl1[i] - f->gl2[i]) / (2 * FD_H);
    for (int k = 0; k < f->nnzj; k++)
        if (f->jc[k] == j) {
            if (!close_enough(f->jac[k], f->g1[f->jr[k]]))
                fail_msg("Jacobian (%d, %d): %.10g vs FD %.10g", f->jr[k], j, f->jac[k], f->g1[f->jr[k]]);
            f->g1[f->jr[k]] = 0.0;
        }
    for (int r = 0; r < f->m; r++)
        assert_true(fabs(f->g1[r]) < FD_TOL); /* nothing outside the pattern */
    for (int k = 0; k < f->nnzh; k++) {
        int other = f->hr[k] == j ? f->hc[k] : f->hc[k] == j ? f->hr[k] : -1;
        if (other < 0) continue;
        if (!close_enough(f->hess[k], f->gl1[other]))
            fail_msg("Hessian (%d, %d): %.10g vs FD %.10g", f->hr[k], f->hc[k], f->hess[k], f->gl1[other]);
        f->gl1[other] = 0.0;
    }
    for (int i = 0; i < f->n; i++)
        assert_true(fabs(f->gl1[i]) < FD_TOL);
}

static void *fd_alloc(size_t n)
{
    void *p = calloc(n ? n : 1, 8);
    assert_non_null(p);
    return p;
}

/* The exact Jacobian and Lagrangian Hessian of the entry transcription
 * (dynamics, path mapping, range Mayer term or heat-load Lagrange term) at
 * a perturbed guess, against finite differences. N = 6 Hermite-Simpson. */
static void check_derivatives(hgv_problem *p)
{
    hgv_entry e;
    hgv_ocp o;
    hgv_error err;
    fd_ctx f;
    hgv_colloc_sizes sz;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_OK);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, 6, NULL, &f.c, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess_straight_line(p, &e, f.c, &err), HGV_OK);
    hgv_colloc_get_sizes(f.c, &sz);
    f.n = sz.nvars, f.m = sz.ncons, f.nnzj = sz.nnz_jac, f.nnzh = sz.nnz_hess;
    f.jr = fd_alloc(f.nnzj), f.jc = fd_alloc(f.nnzj), f.hr = fd_alloc(f.nnzh), f.hc = fd_alloc(f.nnzh);
    f.z = fd_alloc(f.n), f.g1 = fd_alloc(f.m), f.g2 = fd_alloc(f.m), f.jac = fd_alloc(f.nnzj);
    f.lam = fd_alloc(f.m), f.gl1 = fd_alloc(f.n), f.gl2 = fd_alloc(f.n), f.hess = fd_alloc(f.nnzh);
    f.w = fd_alloc(f.nnzj);
    hgv_colloc_jacobian_structure(f.c, f.jr, f.jc);
    hgv_colloc_hessian_structure(f.c, f.hr, f.hc);
    hgv_colloc_get_guess(f.c, f.z);
    unsigned seed = 12345u;
    for (int i = 0; i < f.n; i++)
        f.z[i] += 0.01 * rnd(&seed); /* off the straight line */
    for (int r = 0; r < f.m; r++)
        f.lam[r] = rnd(&seed);
    assert_int_equal(hgv_colloc_eval_jacobian(f.c, f.z, f.jac), HGV_OK);
    assert_int_equal(hgv_colloc_eval_hessian(f.c, f.z, 1.0, f.lam, f.hess), HGV_OK);
    for (int j = 0; j < f.n; j++)
        check_column(&f, j);
    void *all[] = {f.jr, f.jc, f.hr, f.hc, f.z, f.g1, f.g2, f.jac, f.lam, f.gl1, f.gl2, f.hess, f.w};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        free(all[i]);
    hgv_colloc_free(&f.c);
}

static void test_derivatives(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini"); /* 3 path limits, downrange Mayer term */
    check_derivatives(p);
    p->objective = HGV_OBJ_MAX_CROSSRANGE;
    check_derivatives(p);
    p->objective = HGV_OBJ_MIN_HEAT_LOAD; /* Lagrange term q */
    check_derivatives(p);
    free(p);
    p = hgv_test_problem("shuttle-max-crossrange-heat.ini"); /* alpha aero, Betts' heating */
    check_derivatives(p);
    free(p);
}

/* ---- guesses ------------------------------------------------------------------------ */

/* Straight line (entry.h): from x0 to 25 km / 1500 m/s; the free final
 * longitude is the distance 0.5 (V0 + Vf) time_guess along the equator;
 * C_L at max L/D of the polar, sqrt(C_D0 / K) = 0.25 (within the scan's
 * step 0.5 / 1440); bank 0; tf = time_guess. */
static void test_guess_straight_line(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_entry e;
    hgv_ocp o;
    hgv_error err;
    hgv_colloc *c;
    hgv_colloc_sizes sz;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_OK);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, 10, NULL, &c, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess(p, &e, "straight-line", c, &err), HGV_OK);
    hgv_colloc_get_sizes(c, &sz);
    double *z = malloc(sizeof(double) * (size_t)sz.nvars);
    hgv_colloc_get_guess(c, z);
    const double *first = z, *last = z + (size_t)(sz.npoints - 1) * 8; /* 6 states + 2 controls per point */
    assert_true(fabs(first[HGV_X_H] * o.x_scale[HGV_X_H] - 80e3) < 1e-6);
    assert_true(fabs(last[HGV_X_H] * o.x_scale[HGV_X_H] - 25e3) < 1e-6);
    assert_true(fabs(last[HGV_X_V] * o.x_scale[HGV_X_V] - 1500.0) < 1e-9);
    double theta = 0.5 * (6500.0 + 1500.0) * 1500.0 / 6371e3;
    assert_true(fabs(last[HGV_X_THETA] - theta) < 1e-12);
    assert_true(fabs(last[HGV_X_PHI]) < 1e-12);
    assert_true(fabs(first[6 + HGV_U_LIFT] * o.u_scale[HGV_U_LIFT] - 0.25) < 0.5 / 1440.0);
    assert_true(first[6 + HGV_U_BANK] == 0.0);
    assert_true(fabs(z[sz.nvars - 1] * o.t_scale - 1500.0) < 1e-9);
    free(z);
    hgv_colloc_free(&c);
    free(p);
}

/* Law guess: the glide-damped flight, stopped at the final altitude, is the
 * guess; its duration is tf and its last sample sits on 25 km. The same
 * flight flown here directly gives the same time. */
static void test_guess_law(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_entry e;
    hgv_ocp o;
    hgv_error err;
    hgv_colloc *c;
    hgv_colloc_sizes sz;
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &o, &err), HGV_OK);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_TRAPEZOIDAL, 20, NULL, &c, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess(p, &e, "no-such-law", c, &err), HGV_ERR_INPUT);
    assert_int_equal(hgv_entry_guess(p, &e, "glide-damped", c, &err), HGV_OK);
    hgv_colloc_get_sizes(c, &sz);
    double *z = malloc(sizeof(double) * (size_t)sz.nvars);
    hgv_colloc_get_guess(c, z);
    hgv_sim_options so = hgv_problem_sim_options(p);
    so.model = HGV_SIM_3DOF;
    so.min_altitude = 25e3;
    so.min_velocity = 1500.0;
    so.max_time = p->final_time.hi;
    hgv_sim_result res;
    p->sim_model = HGV_SIM_3DOF;
    assert_int_equal(
        hgv_sim_run(&p->model, &so, p->x0, hgv_law_find("glide-damped")->fn, (hgv_law_context[]){hgv_problem_law_context(p)}, NULL, &res, &err), HGV_OK);
    double tf = z[sz.nvars - 1] * o.t_scale;
    assert_true(fabs(tf - res.final.t) < 1e-9 * res.final.t);
    const double *last = z + (size_t)(sz.npoints - 1) * 8;
    assert_true(fabs(last[HGV_X_H] * o.x_scale[HGV_X_H] - res.final.x[HGV_X_H]) < 1e-6);
    assert_true(res.reason == HGV_STOP_ALTITUDE || res.reason == HGV_STOP_VELOCITY);
    free(z);
    hgv_colloc_free(&c);
    free(p);
}

/* ---- convergence in N ---------------------------------------------------------------- */

/* HGV-A1 maximum downrange: the trapezoidal (second-order) and
 * Hermite-Simpson (fourth-order) optima approach each other as N doubles;
 * the gap |D_trap - D_HS| / D_HS is the trapezoidal error, which falls by
 * 4 per doubling asymptotically. Asserted: 4 from N = 100 to 200 within the
 * next term's margin |c| h / 2 (hgv_test_order), |c| ~ 2 tf / T = 20 for
 * the pull-out and phugoid time T ~ 200 s of a tf ~ 2000 s flight: 10 / N
 * = 0.1; >= 2 on the coarser
 * pre-asymptotic pairs (25 -> 50 -> 100, where constrained-arc junctions
 * move with the mesh); and HS's own change from N = 100 to 200 below the
 * trapezoidal gap at 200 (a fourth-order error under a second-order one). */
static void test_trapezoidal_hs_agree(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    const int n[] = {25, 50, 100, 200};
    double gap[4], dhs[4];
    for (int i = 0; i < 4; i++) {
        hgv_entry_solution s;
        assert_int_equal(solve(p, HGV_METHOD_HERMITE_SIMPSON, n[i], 0, &s), HGV_OK);
        dhs[i] = s.downrange;
        assert_true(fabs(s.objective_value - s.downrange) < 1e-6 * s.downrange);
        hgv_entry_solution_free(&s);
        assert_int_equal(solve(p, HGV_METHOD_TRAPEZOIDAL, n[i], 0, &s), HGV_OK);
        gap[i] = fabs(s.downrange - dhs[i]) / dhs[i];
        hgv_entry_solution_free(&s);
        print_message("  N = %3d: HS %.1f m, |trap - HS| / HS = %.3g\n", n[i], dhs[i], gap[i]);
        if (i == 3) hgv_test_order("|trap - HS| 100 -> 200", gap[2], gap[3], 2, 10.0 / n[2]);
        else if (i > 0) assert_true(gap[i - 1] / gap[i] >= 2.0);
    }
    assert_true(fabs(dhs[2] - dhs[3]) < gap[3] * dhs[3]);
    free(p);
}

/* The recheck error falls as N grows: Hermite-Simpson's state error is
 * O(h^4) on smooth arcs, 16 per doubling asymptotically. Asserted: 16 from
 * N = 50 to 100 within the next term's margin 10 / N = 0.2 (as for the
 * trapezoidal gap above), >= 4 from the coarse N = 25 (pre-asymptotic:
 * at least second order there). The status is the
 * recheck's decision on the error it reports: HGV_OK exactly when e <= the
 * file's recheck_tolerance. */
static void test_recheck_falls(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    const int n[] = {25, 50, 100};
    double prev = INFINITY;
    for (int i = 0; i < 3; i++) {
        hgv_entry_solution s;
        hgv_status st = solve(p, HGV_METHOD_HERMITE_SIMPSON, n[i], 1, &s);
        assert_int_equal(s.solve_status, HGV_OK);
        assert_int_equal(s.recheck.reason, HGV_STOP_TIME);
        assert_true(fabs(s.recheck.final.t - s.r.tf) < 1e-9 * s.r.tf); /* flown exactly to tf */
        double e = s.recheck.relative_error;
        print_message("  N = %3d: recheck relative error %.3g (altitude %+.2f m, speed %+.3f m/s)\n", n[i], e,
                      s.recheck.altitude_error, s.recheck.velocity_error);
        assert_int_equal(st, e <= p->recheck_tolerance ? HGV_OK : HGV_ERR_RECHECK);
        assert_int_equal(s.recheck.passed, st == HGV_OK);
        if (i == 2) hgv_test_order("recheck error 50 -> 100", prev, e, 4, 10.0 / n[1]);
        else if (i == 1) assert_true(prev / e >= 4.0);
        if (n[i] == 100) assert_int_equal(st, HGV_OK); /* the file's own N passes its recheck */
        prev = e;
        hgv_entry_solution_free(&s);
    }
    free(p);
}

/* ---- path limits in the recheck ------------------------------------------------------- */

/* Solve (file settings) and check that the re-flown path keeps every limit
 * within recheck_path_tolerance, and that the collocation points keep them
 * to Ipopt's tolerance (1e-8 of the scaled constraint, 1e-6 allowed). */
static void check_limits(const hgv_problem *p, int expect_active)
{
    hgv_entry_solution s;
    assert_int_equal(solve(p, p->method, p->intervals, 1, &s), HGV_OK);
    assert_true(s.recheck.passed);
    int active = 0;
    for (int q = 0; q < HGV_NP; q++) {
        if (!isfinite(s.limit[q])) continue;
        assert_true(s.peak[q] <= s.limit[q] * (1.0 + 1e-6));
        assert_true(s.recheck.path_violation[q] <= p->recheck_path_tolerance);
        assert_true(s.recheck.peak[q] <= s.limit[q] * (1.0 + p->recheck_path_tolerance));
        active += s.peak[q] > s.limit[q] * (1.0 - 1e-4);
    }
    print_message("  %s: peaks %.4g W/m2, %.4g Pa, %.3g g; worst re-flown excess %.3g\n", p->name, s.peak[0],
                  s.peak[1], s.peak[2], s.recheck.max_path_violation);
    assert_int_equal(active > 0, expect_active);
    hgv_entry_solution_free(&s);
}

/* The problem files' limits (5 MW/m2, 80 kPa, 8 g) are not reached by the
 * HGV-A1 range optima (peaks 2.1 / 3.2 MW/m2, 49 / 54 kPa, 1.7 / 4.0 g), so
 * each file is also solved with a heat limit the optimum must ride
 * (1.5 and 2.5 MW/m2), where the recheck sees the limit between points. */
static void test_path_limits(void **state)
{
    (void)state;
    const char *files[] = {"hgv-a1-max-range.ini", "hgv-a1-max-crossrange.ini"};
    const double tight[] = {1.5e6, 2.5e6};
    for (int i = 0; i < 2; i++) {
        hgv_problem *p = hgv_test_problem(files[i]);
        check_limits(p, 0);
        p->limit[HGV_P_HEAT] = tight[i];
        check_limits(p, 1);
        free(p);
    }
}

/* ---- objectives --------------------------------------------------------------------- */

/* Heat load integral q dt of a Hermite-Simpson solution by Simpson's rule
 * on (node, midpoint, node): the quadrature the transcription uses. */
static double heat_load(const hgv_entry_solution *s)
{
    double sum = 0.0;
    for (int k = 0; k + 2 < s->r.npoints; k += 2) {
        double h = s->r.t[k + 2] - s->r.t[k];
        sum += h / 6.0 * (s->path[k * HGV_NP] + 4.0 * s->path[(k + 1) * HGV_NP] + s->path[(k + 2) * HGV_NP]);
    }
    return sum;
}

/* Every objective over one feasible set (HGV-A1, planar: bank fixed at 0,
 * final speed free >= 1500 m/s; N = 50 Hermite-Simpson). Each optimum is at
 * least as good in its own objective as every other objective's optimum,
 * which is feasible for it (1e-6 relative slack for the solver tolerance).
 * Max-velocity ends on the dynamic-pressure limit at 25 km:
 * V_f = sqrt(2 qbar_max / rho(25 km)). The min-heat-load objective equals
 * the Simpson heat load of its own path values. Planar, because with the
 * bank free the heat-load and time objectives have mirror-image optima
 * (bank +-sigma) and Ipopt needs ten times the iterations. Without the
 * coarse start (mesh.h): these planar variants are multimodal, and which
 * local optimum Ipopt reaches depends on where it starts. Found, tf of
 * max-time / heat load of min-heat-load: from the straight line on N = 50
 * 2030.5 s / 6.34e8 J/m2; from 25 coarse intervals 1991.5 s (a local
 * optimum below max-downrange's 2026.7 s, which this test would reject)
 * / 6.46e8; from 10 intervals 2030.5 s / 5.82e8. */
static void test_objectives(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    p->bank_min = p->bank_max = 0.0;
    p->xf[HGV_X_V].hi = INFINITY;
    p->coarse_intervals = 0;
    const hgv_objective obj[] = {HGV_OBJ_MAX_DOWNRANGE, HGV_OBJ_MIN_HEAT_LOAD, HGV_OBJ_MIN_TIME,
                                 HGV_OBJ_MAX_TIME, HGV_OBJ_MAX_VELOCITY};
    double down[5], heat[5], tf[5], vf[5];
    for (int i = 0; i < 5; i++) {
        hgv_entry_solution s;
        p->objective = obj[i];
        assert_int_equal(solve(p, HGV_METHOD_HERMITE_SIMPSON, 50, 0, &s), HGV_OK);
        down[i] = s.downrange;
        heat[i] = heat_load(&s);
        tf[i] = s.r.tf;
        vf[i] = s.r.x[(size_t)(s.r.npoints - 1) * HGV_NX + HGV_X_V];
        if (obj[i] == HGV_OBJ_MIN_HEAT_LOAD) assert_true(fabs(s.objective_value - heat[i]) < 1e-9 * heat[i]);
        print_message("  %-14s downrange %.1f km, heat load %.4g J/m2, tf %.1f s, V_f %.2f m/s (%d it)\n",
                      hgv_objective_name(obj[i]), down[i] / 1e3, heat[i], tf[i], vf[i], s.r.iterations);
        hgv_entry_solution_free(&s);
    }
    for (int i = 0; i < 5; i++) {
        assert_true(down[0] >= down[i] * (1.0 - 1e-6));
        assert_true(heat[1] <= heat[i] * (1.0 + 1e-6));
        assert_true(tf[2] <= tf[i] * (1.0 + 1e-6));
        assert_true(tf[3] >= tf[i] * (1.0 - 1e-6));
        assert_true(vf[4] >= vf[i] * (1.0 - 1e-6));
    }
    double rho = 1.225 * exp(-25e3 / 7500.0);
    assert_true(fabs(vf[4] - sqrt(2.0 * 80e3 / rho)) < 1e-6 * vf[4]);
    free(p);
}

/* ---- allocation failures ------------------------------------------------------------- */

/* Every allocation of a solve (law guess: problem copy, flight, guess
 * table; the solution's path values), failed one at a time, ends in
 * HGV_ERR_NOMEM with a message and leaks nothing (hgv_alloc_live back to
 * its start after hgv_entry_solution_free). N = 4: the solve is not under
 * test here. */
static void test_out_of_memory(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_entry_options o;
    hgv_entry_options_default(p, &o);
    o.intervals = 4;
    o.guess = "glide-damped";
    o.recheck = 0;
    int failed = 0;
    for (long k = 0; k < 10000; k++) {
        hgv_entry_solution s;
        hgv_error err;
        long live = hgv_alloc_live();
        hgv_alloc_fail_after(k, 0);
        hgv_status st = hgv_entry_solve(p, &o, &s, &err);
        long injected = hgv_alloc_failures();
        hgv_alloc_fail_after(-1, 0);
        hgv_entry_solution_free(&s);
        assert_int_equal(hgv_alloc_live(), live);
        if (!injected) break; /* every allocation has failed once */
        if (st != HGV_ERR_NOMEM) fail_msg("allocation %ld failed, status %s", k, hgv_status_str(st));
        assert_true(err.message[0] != '\0');
        failed++;
    }
    assert_true(failed >= 4);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup),         cmocka_unit_test(test_setup_errors),
        cmocka_unit_test(test_derivatives),   cmocka_unit_test(test_guess_straight_line),
        cmocka_unit_test(test_guess_law),     cmocka_unit_test(test_trapezoidal_hs_agree),
        cmocka_unit_test(test_recheck_falls), cmocka_unit_test(test_path_limits),
        cmocka_unit_test(test_objectives),    cmocka_unit_test(test_out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
