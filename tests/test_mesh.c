/* Mesh refinement (mesh.h) and failure diagnosis (ocp.h, colloc_diag.c) in
 * the generic collocation core, on the textbook problems of ocp_examples.h:
 * the error estimate's order and its relation to the true error of the
 * brachistochrone (whose optimum, the cycloid, is known in closed form),
 * the refined mesh, the solve-refine loop and its limits, the largest
 * violation and the failing function named at a point. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "base/alloc.h" /* hgv_free: hgv_mesh_refine's mesh */
#include "hgvopt/hgvopt.h"
#include "hgvopt/mesh.h"
#include "ocp_examples.h"
#include "test_helpers.h"

/* The transcription and its guess; create's status (HGV_ERR_NOMEM under
 * the fault injector) when it fails, *c then NULL. */
static hgv_status try_make(const hgv_ocp *o, hgv_method m, int N, hgv_colloc **c, hgv_error *err)
{
    hgv_status s = hgv_colloc_create(o, m, N, NULL, c, err);
    if (s) return s;
    if (o->dynamics == br_dynamics) { /* a guess that flies downhill (test_collocation.c) */
        double x0[3] = {0, 0, 0}, xf[3] = {o->xf_lo[0], o->xf_lo[1], 3.0}, u[1] = {1.0};
        assert_int_equal(hgv_colloc_guess_straight_line(*c, 1.0, x0, xf, u, err), HGV_OK);
    }
    return HGV_OK;
}

static hgv_colloc *make(const hgv_ocp *o, hgv_method m, int N)
{
    hgv_colloc *c = NULL;
    hgv_error err;
    if (try_make(o, m, N, &c, &err)) fail_msg("create: %s", err.message);
    return c;
}

static void solve_ok(hgv_colloc *c, hgv_colloc_result *r)
{
    hgv_error err;
    if (hgv_colloc_solve(c, NULL, 0, r, &err)) fail_msg("solve: %s", err.message);
}

/* Largest relative error of the states at the points against the cycloid
 * x = a (p - sin p), y = a (1 - cos p), v = 2 sqrt(g a) sin(p/2), p = w t,
 * each divided by 1 + max |x_i| as the estimate is (mesh.h). */
static double br_true_error(const hgv_colloc_result *r)
{
    double w = sqrt(BR_G / BR_A), size[3] = {0, 0, 0}, e = 0.0;
    for (int p = 0; p < r->npoints; p++)
        for (int i = 0; i < 3; i++)
            size[i] = fmax(size[i], fabs(r->x[3 * p + i]));
    for (int p = 0; p < r->npoints; p++) {
        double ph = w * r->t[p];
        double ex[3] = {BR_A * (ph - sin(ph)), BR_A * (1.0 - cos(ph)),
                        2.0 * sqrt(BR_G * BR_A) * sin(0.5 * ph)};
        for (int i = 0; i < 3; i++)
            e = fmax(e, fabs(r->x[3 * p + i] - ex[i]) / (1.0 + size[i]));
    }
    return e;
}

/* Estimate of a solved result: max and sum over the intervals. */
static void estimate(const hgv_ocp *o, const hgv_colloc_result *r, double *max, double *sum)
{
    double *e = malloc(sizeof(double) * (size_t)r->intervals);
    int worst;
    hgv_error err;
    assert_non_null(e);
    if (hgv_mesh_estimate(o, r, e, &worst, &err)) fail_msg("estimate: %s", err.message);
    *sum = 0.0;
    for (int k = 0; k < r->intervals; k++) {
        assert_true(e[k] >= 0.0 && e[k] <= e[worst]);
        *sum += e[k];
    }
    *max = e[worst];
    free(e);
}

/* ---- the estimate ------------------------------------------------------------------ */

/* eta falls with h at the order refine assumes (mesh.c: 4 Hermite-Simpson,
 * 3 trapezoidal): 2^p per halving within 2 / N of the coarser mesh (the
 * next term of the expansion, hgv_test_order, as in test_collocation.c),
 * for N = 8 -> 16 -> 32 (N = 4, with its margin 1/2, is only solved). */
static void test_estimate_order(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    const hgv_method m[2] = {HGV_METHOD_HERMITE_SIMPSON, HGV_METHOD_TRAPEZOIDAL};
    const int order[2] = {4, 3};
    for (int k = 0; k < 2; k++) {
        double prev = 0.0;
        for (int N = 4; N <= 32; N *= 2) {
            hgv_colloc *c = make(&o, m[k], N);
            hgv_colloc_result r;
            double mx, sum;
            solve_ok(c, &r);
            estimate(&o, &r, &mx, &sum);
            if (prev > 0.0) {
                print_message("  %s N=%d: eta %.3e, ratio %.2f\n", hgv_method_name(m[k]), N, mx, prev / mx);
                if (N >= 16) hgv_test_order(hgv_method_name(m[k]), prev, mx, order[k], 2.0 / (N / 2));
            }
            prev = mx;
            hgv_colloc_result_free(&r);
            hgv_colloc_free(&c);
        }
    }
}

/* The estimate tracks the true error: the state error at the points is the
 * accumulated local error, so it lies below the sum of the eta_k times the
 * error growth along the trajectory, exp(L tf) with L <= 1 / s (|df/dx| <=
 * |sin|, |cos| <= 1) and tf = 0.64 s: 1.9, asserted 3. For the trapezoidal
 * method, whose error is well above Ipopt's tolerance, the growth damps
 * the accumulated local errors by at most exp(-L tf) = 0.53, and they
 * cancel only where a third derivative changes sign (x''' ~ cos p, at p =
 * pi/2): the true error is above 0.3 of the sum, so the estimate does not
 * cry wolf. N = 4 .. 64. */
static void test_estimate_tracks_true_error(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    for (int m = 0; m < 2; m++) {
        hgv_method meth = m ? HGV_METHOD_TRAPEZOIDAL : HGV_METHOD_HERMITE_SIMPSON;
        for (int N = 4; N <= 64; N *= 2) {
            hgv_colloc *c = make(&o, meth, N);
            hgv_colloc_result r;
            double mx, sum;
            solve_ok(c, &r);
            estimate(&o, &r, &mx, &sum);
            double tr = br_true_error(&r);
            assert_true(tr <= 3.0 * sum);
            if (meth == HGV_METHOD_TRAPEZOIDAL) assert_true(tr >= 0.3 * sum);
            hgv_colloc_result_free(&r);
            hgv_colloc_free(&c);
        }
    }
}

/* The interpolant passes through the solution: exact at the nodes, and at
 * a Hermite-Simpson midpoint the cubic equals the midpoint state to the
 * interpolation defect (Ipopt's tolerance 1e-8, scaled; 1e-7 asserted); the
 * control is hgv_colloc_control_at's. */
static void test_interpolate(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 8);
    hgv_colloc_result r;
    solve_ok(c, &r);
    for (int p = 0; p < r.npoints; p++) {
        double x[3], u, uc;
        assert_int_equal(hgv_mesh_interpolate(&o, &r, r.t[p], x, &u), 0);
        hgv_colloc_control_at(&r, r.t[p], &uc);
        for (int i = 0; i < 3; i++)
            assert_true(fabs(x[i] - r.x[3 * p + i]) < (r.is_node[p] ? 1e-15 : 1e-7));
        assert_true(fabs(u - uc) < 1e-15);
    }
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* ---- the refined mesh ---------------------------------------------------------------- */

/* A trapezoidal mesh of 4 equal intervals with errors 1e-3, 1e-9, 2e-6,
 * 1e-9 against tol 1e-6: n = ceil((e / (tol/4))^(1/3)) gives 15.9 -> 5
 * (capped) and 2, so 4 + 4 + 1 = 9 intervals, equal pieces. With room for
 * 6 the largest error is served first (3 pieces) and the next gets none;
 * with room for 4 nothing is split (NULL mesh). */
static void test_refine(void **state)
{
    (void)state;
    double tau[5] = {0.0, 0.25, 0.5, 0.75, 1.0}, e[4] = {1e-3, 1e-9, 2e-6, 1e-9}, *m;
    hgv_colloc_result r;
    memset(&r, 0, sizeof r);
    r.method = HGV_METHOD_TRAPEZOIDAL;
    r.intervals = 4;
    r.npoints = 5;
    r.tau = tau;
    int n;
    hgv_error err;
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 2000, &m, &n, &err), HGV_OK);
    assert_int_equal(n, 9);
    const double want[10] = {0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.5, 0.625, 0.75, 1.0};
    for (int k = 0; k <= 9; k++)
        assert_true(fabs(m[k] - want[k]) < 1e-15);
    hgv_free(m);
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 6, &m, &n, &err), HGV_OK);
    assert_int_equal(n, 6);
    assert_true(fabs(m[1] - 0.25 / 3.0) < 1e-15 && m[3] == 0.25 && m[4] == 0.5);
    hgv_free(m);
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 4, &m, &n, &err), HGV_OK);
    assert_null(m);
    assert_int_equal(n, 4);
}

/* The kappa = 1/4 aim (mesh.h): an error 5e-6 against tol 1e-6 asks for
 * ceil((20)^(1/3)) = 3 trapezoidal pieces (ceil(5^(1/3)) = 2 without it),
 * 1e-5 for ceil(40^(1/4)) = 3 Hermite-Simpson pieces (2 without). */
static void test_refine_kappa(void **state)
{
    (void)state;
    double tau[9] = {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0}, e[4] = {5e-6, 1e-9, 1e-9, 1e-9}, *m;
    hgv_colloc_result r;
    memset(&r, 0, sizeof r);
    r.method = HGV_METHOD_TRAPEZOIDAL, r.intervals = 4, r.npoints = 5;
    double tt[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
    r.tau = tt;
    int n;
    hgv_error err;
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 2000, &m, &n, &err), HGV_OK);
    assert_int_equal(n, 6);
    assert_true(fabs(m[1] - 0.25 / 3.0) < 1e-15 && fabs(m[2] - 0.5 / 3.0) < 1e-15 && m[3] == 0.25);
    hgv_free(m);
    r.method = HGV_METHOD_HERMITE_SIMPSON, r.npoints = 9, r.tau = tau; /* nodes at even points */
    e[0] = 1e-5;
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 2000, &m, &n, &err), HGV_OK);
    assert_int_equal(n, 6);
    assert_true(fabs(m[1] - 0.25 / 3.0) < 1e-15 && m[3] == 0.25);
    hgv_free(m);
}

/* hp (mesh.h): Radau degree 3 on four intervals, tol 1e-6. Error 1e-3
 * asks for degree 3 + ceil(log(1e3) / log 3) = 3 + 7 = 10: raised with
 * max_degree 12; with 8 it is split as an h refinement would, into
 * min(ceil((1e-3 / 2.5e-7)^(1/4)), 5) = 5 pieces of degree 3. Error 2e-6
 * asks for 3 + ceil(log 2 / log 3) = 4. The intervals within tol keep
 * their degree. A degree-1 interval is raised by log base 2: 1 + ceil(log2
 * 1e3) = 11; with max_degree 8 its 5 pieces keep degree 1. */
static void test_refine_hp(void **state)
{
    (void)state;
    double tau[13], e[4] = {1e-3, 1e-9, 2e-6, 1e-9}, *m;
    int pts[5] = {0, 3, 6, 9, 12}, *deg;
    for (int p = 0; p < 13; p++) tau[p] = 0.25 * (p / 3) + 0.25 * (p % 3) / 3.0; /* nodes at 0, 1/4, .. */
    hgv_colloc_result r;
    memset(&r, 0, sizeof r);
    r.method = hgv_method_radau(3), r.intervals = 4, r.npoints = 13, r.tau = tau, r.interval_point = pts;
    int n;
    hgv_error err;
    assert_int_equal(hgv_mesh_refine_hp(&r, e, 1e-6, 2000, 3, 12, &m, &deg, &n, &err), HGV_OK);
    assert_int_equal(n, 4);
    const int want[4] = {10, 3, 4, 3};
    for (int k = 0; k < 4; k++) {
        assert_int_equal(deg[k], want[k]);
        assert_true(m[k] == 0.25 * k);
    }
    hgv_free(m), hgv_free(deg);
    assert_int_equal(hgv_mesh_refine_hp(&r, e, 1e-6, 2000, 3, 8, &m, &deg, &n, &err), HGV_OK);
    assert_int_equal(n, 8);
    const int want8[8] = {3, 3, 3, 3, 3, 3, 4, 3};
    for (int k = 0; k < 8; k++) assert_int_equal(deg[k], want8[k]);
    assert_true(fabs(m[1] - 0.05) < 1e-15 && m[5] == 0.25 && m[6] == 0.5);
    hgv_free(m), hgv_free(deg);
    /* max_degree at the method's: intervals only split, as hgv_mesh_refine does */
    assert_int_equal(hgv_mesh_refine_hp(&r, e, 1e-6, 2000, 3, 3, &m, &deg, &n, &err), HGV_OK);
    double *mh;
    int nh;
    assert_int_equal(hgv_mesh_refine(&r, e, 1e-6, 2000, &mh, &nh, &err), HGV_OK);
    assert_int_equal(n, nh);
    for (int k = 0; k <= n; k++) assert_true(m[k] == mh[k]);
    for (int k = 0; k < n; k++) assert_int_equal(deg[k], 3);
    hgv_free(m), hgv_free(deg), hgv_free(mh);
    int pts1[5] = {0, 1, 4, 7, 10}; /* a degree-1 first interval */
    r.interval_point = pts1, r.npoints = 11;
    double tau1[11] = {0.0, 0.25, 0, 0, 0.5, 0, 0, 0.75, 0, 0, 1.0};
    r.tau = tau1;
    assert_int_equal(hgv_mesh_refine_hp(&r, e, 1e-6, 2000, 3, 12, &m, &deg, &n, &err), HGV_OK);
    assert_true(n == 4 && deg[0] == 11);
    hgv_free(m), hgv_free(deg);
    assert_int_equal(hgv_mesh_refine_hp(&r, e, 1e-6, 2000, 3, 8, &m, &deg, &n, &err), HGV_OK);
    assert_true(n == 8 && deg[0] == 1 && deg[4] == 1 && deg[5] == 3);
    hgv_free(m), hgv_free(deg);
}

/* ---- the loop ----------------------------------------------------------------------------- */

static int refine_max_degree; /* hp refinement of refine() (mesh.h); 0: h */

static hgv_status refine(const hgv_ocp *o, hgv_method m, int N, double tol, int passes, int max_n,
                         hgv_colloc_result *r, hgv_mesh_history *h, hgv_error *err)
{
    hgv_colloc *c = NULL;
    memset(r, 0, sizeof *r); /* freeable when create fails */
    hgv_status s = try_make(o, m, N, &c, err);
    hgv_mesh_options mo = {tol, passes, max_n, 0, 0, refine_max_degree};
    if (!s) s = hgv_mesh_solve(&c, &mo, NULL, 0, r, h, err);
    hgv_colloc_free(&c);
    return s;
}

/* Brachistochrone from N = 4: the estimate falls below the tolerance in 2
 * to 4 passes (each pass splits an interval into (eta / (kappa tol))^(1/p)
 * pieces, mesh.c, so one pass meets tol where the order holds; a second
 * corrects the coarse first estimate), the history records each pass, and
 * the true error is consistent with the estimate: below 3 sum eta
 * (test_estimate_tracks_true_error) and, for HS, below the sum of ~100
 * estimates each under tol 1e-8: 1e-6. */
static void test_refine_brachistochrone(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    br_setup(&o);
    const hgv_method m[2] = {HGV_METHOD_HERMITE_SIMPSON, HGV_METHOD_TRAPEZOIDAL};
    const double tol[2] = {1e-8, 1e-6};
    for (int k = 0; k < 2; k++) {
        hgv_status s = refine(&o, m[k], 4, tol[k], 8, 2000, &r, &h, &err);
        if (s) fail_msg("%s", err.message);
        double mx, sum;
        estimate(&o, &r, &mx, &sum);
        print_message("  %s: %d passes, N = %d, eta %.2e, sum %.2e, true %.2e\n", hgv_method_name(m[k]),
                      h.npasses, r.intervals, mx, sum, br_true_error(&r));
        assert_true(h.met && h.npasses >= 2 && h.npasses <= 4);
        assert_int_equal(h.pass[h.npasses - 1].intervals, r.intervals);
        assert_true(h.pass[h.npasses - 1].max_error <= tol[k] &&
                    fabs(mx - h.pass[h.npasses - 1].max_error) < 1e-20);
        for (int p = 1; p < h.npasses; p++) {
            assert_true(h.pass[p].intervals > h.pass[p - 1].intervals);
            assert_true(h.pass[p - 1].max_error > tol[k]);
            assert_int_equal(h.pass[p].pass, p + 1);
        }
        assert_true(br_true_error(&r) <= 3.0 * sum);
        if (k == 0) assert_true(br_true_error(&r) < 1e-6 && fabs(r.tf - br_tf_exact()) < 1e-8);
        hgv_colloc_result_free(&r);
    }
}

/* Bryson-Denham (l = 1/9) on 10 intervals, whose breakpoints miss the
 * junctions t = 1/3 and 2/3 of the constrained arc: the refinement puts
 * its smallest intervals there (the jump in u' makes those intervals'
 * error the largest, so each is split at least in two: <= 0.05 from 0.1)
 * and leaves the unconstrained ends alone. */
static void test_refine_bryson_denham(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, 1.0 / 9.0);
    if (refine(&o, HGV_METHOD_HERMITE_SIMPSON, 10, 1e-6, 8, 2000, &r, &h, &err)) fail_msg("%s", err.message);
    assert_true(h.met && h.pass[h.npasses - 1].max_error <= 1e-6);
    for (int k = 0; k < r.intervals; k++) {
        double a = r.tau[2 * k], b = r.tau[2 * k + 2];
        int junction = (a <= 1.0 / 3.0 && b >= 1.0 / 3.0) || (a <= 2.0 / 3.0 && b >= 2.0 / 3.0);
        if (junction) assert_true(b - a <= 0.05);
        if (b <= 0.1 || a >= 0.9) assert_true(fabs(b - a - 0.1) < 1e-12);
    }
    hgv_colloc_result_free(&r);
}

/* hp on the (smooth) brachistochrone: Radau degree 3 from N = 4 to tol
 * 1e-8, degrees raised up to 8, against intervals only split. Both meet
 * the tolerance; hp does it with fewer points and at least one raised
 * interval; the true error of both stays below 1e-6, as the HS mesh's
 * (test_refine_brachistochrone; measured 3.1e-8 h, 2.1e-8 hp), with tf
 * exact to 1e-8. Measured: 60 intervals, 181 points (h); 20, 121 (hp). */
static void test_refine_hp_brachistochrone(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    br_setup(&o);
    int points[2];
    for (int k = 0; k < 2; k++) {
        refine_max_degree = k ? 8 : 0;
        hgv_status s = refine(&o, hgv_method_radau(3), 4, 1e-8, 8, 2000, &r, &h, &err);
        refine_max_degree = 0;
        if (s) fail_msg("%s", err.message);
        double mx, sum;
        estimate(&o, &r, &mx, &sum);
        points[k] = r.npoints;
        int raised = 0;
        for (int j = 0; j < r.intervals; j++) raised |= hgv_colloc_result_degree(&r, j) > 3;
        print_message("  radau-3 %s: %d passes, N = %d, %d points, eta %.2e, true %.2e\n", k ? "hp" : "h",
                      h.npasses, r.intervals, r.npoints, mx, br_true_error(&r));
        assert_true(h.met && mx <= 1e-8 && raised == k && h.pass[h.npasses - 1].points == r.npoints);
        assert_true(br_true_error(&r) < 1e-6 && sum > 0.0);
        assert_true(fabs(r.tf - br_tf_exact()) < 1e-8);
        hgv_colloc_result_free(&r);
    }
    assert_true(points[1] < points[0]);
}

/* The limits: passes run out (tol 1e-13 cannot be met in 2 passes) or the
 * mesh may not grow (max_intervals = the first mesh): HGV_ERR_NOT_CONVERGED
 * saying which, with the last converged solution kept; bad options are
 * HGV_ERR_INPUT. */
static void test_refine_limits(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    br_setup(&o);
    assert_int_equal(refine(&o, HGV_METHOD_HERMITE_SIMPSON, 4, 1e-13, 2, 2000, &r, &h, &err),
                     HGV_ERR_NOT_CONVERGED);
    assert_non_null(strstr(err.message, "mesh_max_passes"));
    assert_non_null(strstr(err.message, "above the mesh tolerance 1e-13"));
    assert_true(h.npasses == 2 && !h.met && r.intervals == h.pass[1].intervals && r.intervals > 4);
    assert_int_equal(r.status, HGV_OK);
    hgv_colloc_result_free(&r);
    assert_int_equal(refine(&o, HGV_METHOD_HERMITE_SIMPSON, 4, 1e-13, 8, 4, &r, &h, &err),
                     HGV_ERR_NOT_CONVERGED);
    assert_non_null(strstr(err.message, "mesh_max_intervals"));
    assert_int_equal(h.npasses, 1);
    hgv_colloc_result_free(&r);
    assert_int_equal(refine(&o, HGV_METHOD_HERMITE_SIMPSON, 4, 1e-6, 0, 2000, &r, &h, &err), HGV_ERR_INPUT);
    assert_int_equal(refine(&o, HGV_METHOD_HERMITE_SIMPSON, 4, 1e-6, 2, 3, &r, &h, &err), HGV_ERR_INPUT);
    refine_max_degree = HGV_RADAU_MAX_DEGREE + 1; /* a degree no rule has */
    assert_int_equal(refine(&o, hgv_method_radau(3), 4, 1e-6, 2, 2000, &r, &h, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "max_degree"));
    refine_max_degree = 0;
    /* tolerance 0: one solve, estimated, nothing refined */
    assert_int_equal(refine(&o, HGV_METHOD_HERMITE_SIMPSON, 4, 0.0, 8, 2000, &r, &h, &err), HGV_OK);
    assert_true(h.npasses == 1 && !h.met && h.pass[0].max_error > 0.0 && r.intervals == 4);
    hgv_colloc_result_free(&r);
}

/* Refine the brachistochrone from 4 intervals to 1e-8 by method m with the
 * k-th allocation failing, k = 0, 1, ... until none fails: each failure
 * is HGV_ERR_NOMEM with a message and leaks nothing; the run without one
 * meets the tolerance. Returns how many failed. */
static int oom_failures(const hgv_ocp *o, hgv_method m, hgv_mesh_history *h)
{
    int failed = 0;
    for (long k = 0; k < 2000; k++) {
        hgv_colloc_result r;
        hgv_error err;
        long live = hgv_alloc_live();
        hgv_alloc_fail_after(k, 0);
        hgv_status s = refine(o, m, 4, 1e-8, 8, 2000, &r, h, &err);
        long injected = hgv_alloc_failures();
        hgv_alloc_fail_after(-1, 0);
        hgv_colloc_result_free(&r);
        assert_int_equal(hgv_alloc_live(), live);
        if (!injected) {
            assert_true(s == HGV_OK && h->met);
            break;
        }
        assert_int_equal(s, HGV_ERR_NOMEM);
        assert_true(err.message[0] != '\0');
        failed++;
    }
    return failed;
}

/* Every allocation of the refinement loop (transcriptions, estimate,
 * refined mesh, warm start, options, results), failed one at a time: HGV_ERR_NOMEM with a message,
 * nothing leaked (hgv_alloc_live back to its start). */
static void test_refine_out_of_memory(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    br_setup(&o);
    /* 3 passes: estimates, 2 refinements, 2 warm starts, 2 option lists */
    assert_true(oom_failures(&o, HGV_METHOD_HERMITE_SIMPSON, &h) >= 6);
    refine_max_degree = 8; /* hp, Radau degree 3 raised up to 8: the degree and raised-interval arrays too */
    assert_true(oom_failures(&o, hgv_method_radau(3), &h) >= 8);
    refine_max_degree = 0;
}

/* ---- coarse start ------------------------------------------------------------------------ */

/* Solve the brachistochrone on N intervals with coarse start n0 (0: none). */
static hgv_status coarse(int N, int n0, hgv_colloc_progress_fn stop, hgv_colloc_result *r, hgv_mesh_history *h,
                         hgv_error *err)
{
    hgv_ocp o;
    br_setup(&o);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, N);
    if (stop) hgv_colloc_set_progress(c, stop, NULL);
    hgv_mesh_options mo = {0.0, 1, N, n0, 0, 0};
    memset(r, 0, sizeof *r);
    hgv_status s = hgv_mesh_solve(&c, &mo, NULL, 0, r, h, err);
    hgv_colloc_free(&c);
    return s;
}

/* Stages n0, 4 n0, 16 n0, ... each at most N / 2 (mesh.h), the first mesh
 * started from the last. The brachistochrone on 400 HS intervals from 10:
 * stages 10, 40, 160; the optimum is the cold one (the NLP and its optimum
 * are the same, only the start differs: tf to 1e-9 relative, Ipopt's tol
 * 1e-8 on a problem of O(1) scale) and the cycloid's (tf 1e-6 relative,
 * the HS discretisation error at N = 400 being far below), and the first
 * mesh, started next to its optimum, takes fewer iterations than cold.
 * The totals add up over every solve. */
static void test_coarse_start(void **state)
{
    (void)state;
    static hgv_mesh_history h, h0;
    hgv_colloc_result r, r0;
    hgv_error err;
    assert_int_equal(coarse(400, 0, NULL, &r0, &h0, &err), HGV_OK);
    assert_int_equal(h0.nstages, 0);
    assert_int_equal(coarse(400, 10, NULL, &r, &h, &err), HGV_OK);
    print_message("  N = 400: cold %d iterations; coarse %d + %d + %d, then %d\n", r0.iterations,
                  h.stage[0].iterations, h.stage[1].iterations, h.stage[2].iterations, r.iterations);
    assert_int_equal(h.nstages, 3);
    assert_true(h.stages_used);
    const int want[3] = {10, 40, 160};
    int total = 0;
    for (int k = 0; k < 3; k++) {
        assert_int_equal(h.stage[k].intervals, want[k]);
        assert_int_equal(h.stage[k].status, HGV_OK);
        assert_true(h.stage[k].iterations > 0 && isnan(h.stage[k].max_error) && h.stage[k].worst == -1);
        total += h.stage[k].iterations;
    }
    assert_int_equal(h.iterations_total, total + r.iterations);
    assert_true(h.solve_time_s >= r.solve_time_s && h.eval_time_s <= h.solve_time_s);
    assert_int_equal(r.intervals, 400);
    assert_true(r.iterations < r0.iterations);
    assert_true(fabs(r.tf - r0.tf) < 1e-9 * r0.tf);
    assert_true(fabs(r.tf - br_tf_exact()) < 1e-6 * br_tf_exact());
    hgv_colloc_result_free(&r);
    hgv_colloc_result_free(&r0);
    /* the stage sizes at the edges: 2 n0 > N gives none, 2 n0 = N one */
    assert_int_equal(coarse(19, 10, NULL, &r, &h, &err), HGV_OK);
    assert_int_equal(h.nstages, 0);
    hgv_colloc_result_free(&r);
    assert_int_equal(coarse(20, 10, NULL, &r, &h, &err), HGV_OK);
    assert_true(h.nstages == 1 && h.stage[0].intervals == 10 && h.stages_used);
    hgv_colloc_result_free(&r);
}

/* Stops every solve on fewer than 100 intervals: a failing coarse stage. */
static int stop_coarse(void *ctx, const hgv_colloc_progress *p)
{
    (void)ctx;
    return p->intervals < 100 && p->iteration >= 2;
}

/* A coarse stage that fails ends the coarse start and the first mesh is
 * solved from its own guess: bit for bit the cold solve. */
static void test_coarse_start_fails(void **state)
{
    (void)state;
    static hgv_mesh_history h, h0;
    hgv_colloc_result r, r0;
    hgv_error err;
    assert_int_equal(coarse(200, 10, stop_coarse, &r, &h, &err), HGV_OK);
    assert_int_equal(coarse(200, 0, NULL, &r0, &h0, &err), HGV_OK);
    assert_true(h.nstages == 1 && h.stage[0].status == HGV_ERR_NOT_CONVERGED && !h.stages_used);
    assert_int_equal(h.stage[0].iterations, 2);
    assert_int_equal(r.iterations, r0.iterations);
    assert_int_equal(h.iterations_total, 2 + r0.iterations);
    assert_int_equal(r.nvars, r0.nvars);
    assert_memory_equal(r.z, r0.z, sizeof(double) * (size_t)r.nvars);
    hgv_colloc_result_free(&r);
    hgv_colloc_result_free(&r0);
}

/* A start from multipliers (the same transcription's solution) is better
 * than any coarse optimum: no coarse start. */
static void test_coarse_start_not_warm(void **state)
{
    (void)state;
    static hgv_mesh_history h;
    hgv_ocp o;
    hgv_colloc_result r0, r;
    hgv_error err;
    br_setup(&o);
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 40);
    solve_ok(c, &r0);
    assert_int_equal(hgv_colloc_set_guess_result(c, &r0, 1, &err), HGV_OK);
    hgv_mesh_options mo = {0.0, 1, 40, 10, 0, 0};
    assert_int_equal(hgv_mesh_solve(&c, &mo, NULL, 0, &r, &h, &err), HGV_OK);
    assert_int_equal(h.nstages, 0);
    assert_true(fabs(r.tf - r0.tf) < 1e-9 * r0.tf);
    hgv_colloc_free(&c);
    hgv_colloc_result_free(&r);
    hgv_colloc_result_free(&r0);
}

/* ---- diagnosis ------------------------------------------------------------------------------ */

/* The worst violation is the one Ipopt's max_violation measures (the same
 * scaled number), named: with |u| <= 0.5 Bryson-Denham cannot turn v
 * from 1 to -1 in 1 s (test_collocation.c); the physical size is the
 * scaled one times the scale (1 here). */
static void test_worst_violation(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, 1.0 / 9.0);
    o.u_lo[0] = -0.5;
    o.u_hi[0] = 0.5;
    hgv_colloc *c = make(&o, HGV_METHOD_HERMITE_SIMPSON, 10);
    assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_ERR_INFEASIBLE);
    hgv_colloc_violation v;
    assert_int_equal(hgv_colloc_worst_violation(c, r.z, &v), HGV_OK);
    print_message("  kind %d index %d interval %d point %d excess %.17g (max_violation %.17g)\n", v.kind,
                  v.index, v.interval, v.point, v.excess, r.max_violation);
    assert_true(v.kind != HGV_VIOL_NONE);
    /* r.max_violation comes from the constraint values Ipopt returns, which
     * differ from g(z) re-evaluated at the returned z by 1.5e-9 relative
     * here (Ipopt's own bookkeeping of its last iterate): 1e-8 relative. */
    assert_true(fabs(v.scaled - r.max_violation) < 1e-8 * r.max_violation &&
                fabs(v.excess - v.scaled) < 1e-14);
    assert_true(v.t >= 0.0 && v.t_end <= r.tf + 1e-12 && v.t <= v.t_end);
    hgv_colloc_result_free(&r);
    /* the feasible problem at its optimum: nothing beyond Ipopt's tolerance */
    hgv_ocp o2;
    bd_setup(&o2, 1.0 / 9.0);
    hgv_colloc *c2 = make(&o2, HGV_METHOD_HERMITE_SIMPSON, 12);
    solve_ok(c2, &r);
    assert_int_equal(hgv_colloc_worst_violation(c2, r.z, &v), HGV_OK);
    assert_true(v.scaled < 1e-7);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c2);
    hgv_colloc_free(&c);
}

/* x' = sqrt(1 - x) + u: not finite beyond x = 1, and its derivative not at
 * x = 1. On 4 trapezoidal intervals with the guess x = 0 .. 2 (points 0,
 * 0.5, 1, 1.5, 2) the first value that fails is at point 3 (t = 0.75 tf);
 * with x = 0 .. 1 only the derivative at the last point fails. */
static int sqrt_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx, (void)path, (void)lag;
    f[0] = hgv_jet_add(hgv_jet_sqrt(hgv_jet_addc(hgv_jet_neg(x[0]), 1.0)), u[0]);
    return 0;
}

static void test_eval_failure(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_error err;
    hgv_ocp_init(&o, 1, 1, 0, 0);
    o.dynamics = sqrt_dynamics;
    o.tf_lo = o.tf_hi = 2.0;
    hgv_colloc *c = make(&o, HGV_METHOD_TRAPEZOIDAL, 4);
    double x0 = 0.0, xf = 2.0, u = 0.0;
    assert_int_equal(hgv_colloc_guess_straight_line(c, 2.0, &x0, &xf, &u, &err), HGV_OK);
    hgv_colloc_eval_failure f;
    hgv_colloc_find_eval_failure(c, NULL, &f);
    assert_int_equal(f.kind, HGV_EVALF_DYNAMICS);
    assert_true(f.index == 0 && f.point == 3 && !f.derivative && isnan(f.value));
    assert_true(fabs(f.t - 1.5) < 1e-15 && fabs(f.x[0] - 1.5) < 1e-15);
    xf = 1.0;
    assert_int_equal(hgv_colloc_guess_straight_line(c, 2.0, &x0, &xf, &u, &err), HGV_OK);
    hgv_colloc_find_eval_failure(c, NULL, &f);
    assert_true(f.kind == HGV_EVALF_DYNAMICS && f.point == 4 && f.derivative && f.value == 0.0);
    xf = 0.5;
    assert_int_equal(hgv_colloc_guess_straight_line(c, 2.0, &x0, &xf, &u, &err), HGV_OK);
    hgv_colloc_find_eval_failure(c, NULL, &f);
    assert_int_equal(f.kind, HGV_EVALF_NONE);
    hgv_colloc_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_estimate_order),
        cmocka_unit_test(test_estimate_tracks_true_error),
        cmocka_unit_test(test_interpolate),
        cmocka_unit_test(test_refine),
        cmocka_unit_test(test_refine_kappa),
        cmocka_unit_test(test_refine_hp),
        cmocka_unit_test(test_refine_hp_brachistochrone),
        cmocka_unit_test(test_refine_brachistochrone),
        cmocka_unit_test(test_refine_bryson_denham),
        cmocka_unit_test(test_refine_limits),
        cmocka_unit_test(test_refine_out_of_memory),
        cmocka_unit_test(test_coarse_start),
        cmocka_unit_test(test_coarse_start_fails),
        cmocka_unit_test(test_coarse_start_not_warm),
        cmocka_unit_test(test_worst_violation),
        cmocka_unit_test(test_eval_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
