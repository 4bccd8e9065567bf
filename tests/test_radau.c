/* Radau (Legendre-Gauss-Radau) collocation: the points, weights and
 * Lagrange bases against closed forms; the transcription's layout and
 * bad degrees; Bryson-Denham's piecewise-cubic optimum; convergence
 * orders, costates and the mesh estimate on the brachistochrone; the
 * control interpolant and quadrature of a result; warm start. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/radau.h" /* private: the points and bases */
#include "hgvopt/hgvopt.h"
#include "ocp_examples.h"
#include "ocp_solve.h"
#include "test_helpers.h"

#define DMAX HGV_RADAU_MAX_DEGREE

/* ---- points, weights, bases ------------------------------------------------ */

/* Closed forms: d = 1 the rectangle rule at -1; d = 2 the points -1, 1/3
 * with weights 1/2, 3/2; d = 3 -1, (1 -+ sqrt 6) / 5 with 2/9, (16 +- sqrt
 * 6) / 18 (Abramowitz & Stegun 25.4.31). 4e-15: Newton stops below
 * 1e-15, and the weight (1 - s) / (d P_(d-1)(s))^2 takes P from d steps of
 * its recurrence, squared: ~4d roundings of O(1) numbers (measured 7.8e-16). */
static void test_points_closed_forms(void **state)
{
    (void)state;
    double s[DMAX], w[DMAX], r6 = sqrt(6.0);
    hgv_radau_points(1, s, w);
    assert_true(s[0] == -1.0 && w[0] == 2.0);
    hgv_radau_points(2, s, w);
    double s2[2] = {-1.0, 1.0 / 3.0}, w2[2] = {0.5, 1.5};
    for (int j = 0; j < 2; j++) {
        hgv_test_close("d = 2 point", s[j], s2[j], 0.0, 4e-15);
        hgv_test_close("d = 2 weight", w[j], w2[j], 0.0, 4e-15);
    }
    hgv_radau_points(3, s, w);
    double s3[3] = {-1.0, (1.0 - r6) / 5.0, (1.0 + r6) / 5.0}, w3[3] = {2.0 / 9.0, (16.0 + r6) / 18.0, (16.0 - r6) / 18.0};
    for (int j = 0; j < 3; j++) {
        hgv_test_close("d = 3 point", s[j], s3[j], 0.0, 4e-15);
        hgv_test_close("d = 3 weight", w[j], w3[j], 0.0, 4e-15);
    }
}

static double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

/* Every degree: s[0] = -1, increasing in [-1, 1); the rule integrates x^k
 * over [-1, 1] exactly for k <= 2d - 2 (1e-14: Newton converges
 * quadratically, so the points are exact to rounding, and d <= 12 terms of
 * size <= 2 round to a few 1e-16; measured 2.4e-15), and for k = 2d - 1
 * misses by exactly its remainder R = 2^(2d-1) d ((d-1)!)^4 / ((2d-1)!)^2
 * (A&S 25.4.31 with f^(2d-1) = (2d-1)!; >= 3.8e-7 at d = 12, so 1e-6
 * relative is ~1e-13 absolute, the same rounding). */
static void test_quadrature_exactness(void **state)
{
    (void)state;
    for (int d = 1; d <= DMAX; d++) {
        double s[DMAX], w[DMAX];
        hgv_radau_points(d, s, w);
        assert_true(s[0] == -1.0);
        for (int j = 1; j < d; j++) assert_true(s[j] > s[j - 1] && s[j] < 1.0);
        for (int k = 0; k <= 2 * d - 1; k++) {
            double q = 0.0, exact = k % 2 ? 0.0 : 2.0 / (k + 1);
            for (int j = 0; j < d; j++) q += w[j] * pow(s[j], k);
            if (k < 2 * d - 1) {
                hgv_test_close("Radau rule", q, exact, 0.0, 1e-14);
            } else {
                double R = ldexp(1.0, 2 * d - 1) * d * pow(factorial(d - 1), 4) / pow(factorial(2 * d - 1), 2);
                hgv_test_close("Radau remainder", exact - q, R, 1e-6, 0.0);
            }
        }
    }
}

/* The Lagrange bases through the d Radau points and +1 (the transcription's
 * state): values and derivatives reproduce x^k, k <= d, at the points and
 * between them; for x^(d+1) the derivative at point r misses by exactly
 * omega'(s_r) = prod_(q != r) (s_r - s_q) (x^(d+1) minus its interpolant is
 * the node polynomial omega). The integrals through the d Radau points (the
 * control's) reproduce int_-1^x t^k dt, k <= d - 1. Tolerance 1e-12: the
 * d = 12 bases on 13 points have a Lebesgue constant ~10 and derivatives
 * up to d^2 ~ 150, times rounding of O(1) terms (measured 2e-14). */
static void test_lagrange_bases(void **state)
{
    (void)state;
    static const double xs[4] = {-0.83, -0.2, 0.41, 0.97};
    for (int d = 1; d <= DMAX; d++) {
        double s[DMAX + 1], w[DMAX], l[DMAX + 1], dl[DMAX + 1];
        hgv_radau_points(d, s, w);
        s[d] = 1.0;
        for (int a = 0; a < 4 + d; a++) {
            double x = a < 4 ? xs[a] : s[a - 4];
            hgv_lagrange_basis(d + 1, s, x, 0, l);
            hgv_lagrange_basis(d + 1, s, x, 1, dl);
            for (int k = 0; k <= d + 1; k++) {
                double v = 0.0, dv = 0.0;
                for (int q = 0; q <= d; q++) v += l[q] * pow(s[q], k), dv += dl[q] * pow(s[q], k);
                double want = k ? k * pow(x, k - 1) : 0.0;
                if (k <= d) {
                    hgv_test_close("interpolant", v, pow(x, k), 0.0, 1e-12);
                    hgv_test_close("derivative", dv, want, 0.0, 1e-12);
                } else if (a >= 4) { /* at a collocation point */
                    double om = 1.0;
                    for (int q = 0; q <= d; q++)
                        if (q != a - 4) om *= x - s[q];
                    hgv_test_close("derivative of x^(d+1)", want - dv, om, 0.0, 1e-12);
                }
            }
            hgv_lagrange_integral(d, s, x, l);
            for (int k = 0; k < d; k++) {
                double v = 0.0;
                for (int q = 0; q < d; q++) v += l[q] * pow(s[q], k);
                hgv_test_close("integral", v, (pow(x, k + 1) - pow(-1.0, k + 1)) / (k + 1), 0.0, 1e-12);
            }
        }
    }
}

/* ---- the transcription ------------------------------------------------------ */

/* The method words and accessors; degrees 0 and 13 are no method
 * (HGV_ERR_INPUT, naming the range); degree 3 on the toy OCP (nx 3, nu 2,
 * npath 2, nend 2) on N = 10: 31 points, 3 x 31 states, 2 x 30 controls
 * (the end shares the last collocation point's), tf: 154 variables;
 * 3 x 10 x 3 defects, 2 x 31 path rows, 2 end rows: 154 constraints. The
 * points of a non-uniform mesh sit at tau_k + (s_r + 1) / 2 h_k (1e-15,
 * one rounding). */
static void test_layout_and_errors(void **state)
{
    (void)state;
    hgv_method m;
    assert_true(hgv_method_parse("radau-6", &m) && m == hgv_method_radau(6));
    assert_true(hgv_method_parse("radau", &m) && m == hgv_method_radau(4));
    assert_false(hgv_method_parse("radau-0", &m) || hgv_method_parse("radau-13", &m));
    assert_string_equal(hgv_method_name(hgv_method_radau(12)), "radau-12");
    for (int d = 1; d <= DMAX; d++) {
        assert_int_equal(hgv_method_degree(hgv_method_radau(d)), d);
        assert_int_equal(hgv_method_points(hgv_method_radau(d)), d);
    }
    assert_int_equal(hgv_method_degree(HGV_METHOD_HERMITE_SIMPSON), 0);
    assert_int_equal(hgv_method_points(HGV_METHOD_TRAPEZOIDAL), 1);
    assert_int_equal(hgv_method_points(HGV_METHOD_HERMITE_SIMPSON_MEAN), 2);

    hgv_ocp o;
    hgv_error err;
    toy_setup(&o);
    static const int bad[2] = {0, DMAX + 1};
    for (int j = 0; j < 2; j++) {
        hgv_colloc *c = NULL;
        assert_int_equal(hgv_colloc_create(&o, hgv_method_radau(bad[j]), 4, NULL, &c, &err), HGV_ERR_INPUT);
        assert_non_null(strstr(err.message, "Radau"));
    }
    static const double mesh[11] = {0.0, 0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.7, 0.8, 0.9, 1.0};
    hgv_colloc *c = make(&o, hgv_method_radau(3), 10, mesh);
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    assert_int_equal(sz.npoints, 31);
    assert_int_equal(sz.nvars, 31 * 3 + 30 * 2 + 1);
    assert_int_equal(sz.ncons, 3 * 10 * 3 + 31 * 2 + 2);
    double tau[31], s[3], w[3];
    hgv_colloc_get_tau(c, tau);
    hgv_radau_points(3, s, w);
    for (int k = 0; k < 10; k++)
        for (int r = 0; r < 3; r++)
            hgv_test_close("tau", tau[3 * k + r], mesh[k] + 0.5 * (s[r] + 1.0) * (mesh[k + 1] - mesh[k]), 0.0, 1e-15);
    assert_true(tau[30] == 1.0);
    hgv_colloc_free(&c);
    c = make(&o, hgv_method_radau(DMAX), 2, NULL); /* the largest degree transcribes */
    hgv_colloc_free(&c);
}

/* ---- Bryson-Denham ------------------------------------------------------------ */

#define BD_L (1.0 / 9.0) /* J* = 4 / (9 l) = 4, junctions at 3l = 1/3 and 2/3 */

/* On N = 3 segments (boundaries at the junctions) the optimum, x cubic
 * and u linear per segment, is a degree-d polynomial for d >= 3 and u^2/2
 * is integrated exactly (degree 2 <= 2d - 2): the only error left is
 * Ipopt's, bound_relax_factor 1e-8 relaxing x <= l and moving J by dJ/dl
 * 1e-8 = -3.6e-7, plus tol 1e-8. Hence 1e-6 (measured -3.5e-7). The
 * objective is the result's quadrature of u^2 / 2
 * (hgv_colloc_interval_weights, a formula apart from the transcription's):
 * 1e-13 relative, rounding of the sums. */
static void test_bd_exact(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    bd_setup(&o, BD_L);
    for (int d = 3; d <= 5; d++) {
        hgv_colloc *c = make(&o, hgv_method_radau(d), 3, NULL);
        solve_ok(c, &o, &r);
        assert_true(fabs(r.objective - 4.0) < 1e-6);
        double J = 0.0, wq[DMAX + 1];
        for (int k = 0; k < r.intervals; k++) {
            hgv_colloc_interval_weights(&r, k, wq);
            for (int q = 0; q <= d; q++) J += wq[q] * 0.5 * r.u[k * d + q] * r.u[k * d + q];
        }
        hgv_test_close("quadrature of u^2/2", J, r.objective, 1e-13, 0.0);
        hgv_colloc_result_free(&r);
        hgv_colloc_free(&c);
    }
}

/* An hp mesh: degrees 3, 5 and 4 on the same three segments. Each is at
 * least the optimum's cubic, so the optimum is exact again (1e-6, as
 * above); the layout is the degrees' sum plus the end (13 points, the
 * segments' first points 0, 3, 8, 12), and the quadrature of u^2/2 by
 * each segment's own weights is the objective (1e-13). */
static void test_bd_exact_mixed(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    bd_setup(&o, BD_L);
    static const int deg[3] = {3, 5, 4}, first[4] = {0, 3, 8, 12};
    const int *degrees[1] = {deg};
    int N = 3;
    hgv_colloc *c = NULL;
    if (hgv_colloc_create_degrees(1, &o, hgv_method_radau(4), &N, NULL, degrees, &c, &err))
        fail_msg("%s", err.message);
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    assert_int_equal(sz.npoints, 13);
    solve_ok(c, &o, &r);
    assert_true(fabs(r.objective - 4.0) < 1e-6);
    double J = 0.0, wq[DMAX + 1];
    for (int k = 0; k < 3; k++) {
        assert_int_equal(hgv_colloc_result_point(&r, k), first[k]);
        assert_int_equal(hgv_colloc_result_degree(&r, k), deg[k]);
        assert_int_equal(r.is_node[first[k]], 1);
        hgv_colloc_interval_weights(&r, k, wq);
        for (int q = 0; q <= deg[k]; q++) J += wq[q] * 0.5 * r.u[first[k] + q] * r.u[first[k] + q];
    }
    assert_int_equal(hgv_colloc_result_point(&r, 3), 12);
    hgv_test_close("quadrature of u^2/2", J, r.objective, 1e-13, 0.0);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
    int bad[3] = {3, 13, 4};
    const int *bads[1] = {bad};
    assert_int_equal(hgv_colloc_create_degrees(1, &o, hgv_method_radau(4), &N, NULL, bads, &c, &err), HGV_ERR_INPUT);
    assert_null(c);
    assert_non_null(strstr(err.message, "Radau degree 13"));
}

/* With u >= -5 (active near both ends, the optimum starts and ends at u
 * = -6) the control bound multipliers, summed over the points, are dJ/du_lo
 * for the bound all points share: against a central difference of the
 * Radau-4 optimum at u_lo +- 1e-3 (same transcription, same active points).
 * Truncation 1e-6 |J'''| / 6 and rounding 1e-10 / 1e-3 (J to ~1e-10) stay
 * below 1e-6; 1e-5 (measured 1.3e-8). The end's control is the last
 * collocation point's (0.057 there): the end point reports none, else the
 * sum would count it twice. The control is scaled by 2 (no change to the
 * optimum) so that the shared column's bound, were it scaled twice, would
 * sit at -2.5: the last collocation point must be on -5 (1e-7: Ipopt's
 * bound_relax_factor 1e-8 times 5, and tol). */
static double bd_bounded(double u_lo, hgv_colloc_result *r)
{
    hgv_ocp o;
    hgv_colloc_result tmp;
    if (!r) r = &tmp;
    bd_setup(&o, BD_L);
    o.u_lo[0] = u_lo;
    o.u_scale[0] = 2.0;
    hgv_colloc *c = make(&o, hgv_method_radau(4), 6, NULL);
    solve_ok(c, &o, r);
    double J = r->objective;
    if (r == &tmp) hgv_colloc_result_free(r);
    hgv_colloc_free(&c);
    return J;
}

static void test_bd_control_bound(void **state)
{
    (void)state;
    hgv_colloc_result r;
    double h = 1e-3, sum = 0.0;
    bd_bounded(-5.0, &r);
    double fd = (bd_bounded(-5.0 + h, NULL) - bd_bounded(-5.0 - h, NULL)) / (2.0 * h);
    for (int p = 0; p < r.npoints; p++) sum += r.u_bound_mult[p];
    assert_true(r.u_bound_mult[r.npoints - 1] == 0.0 && r.u_bound_mult[r.npoints - 2] > 0.01);
    hgv_test_close("last collocation control on its bound", r.u[r.npoints - 2], -5.0, 0.0, 1e-7);
    hgv_test_close("sum of control bound multipliers", sum, fd, 0.0, 1e-5);
    hgv_colloc_result_free(&r);
}

/* ---- brachistochrone ------------------------------------------------------- */

/* Collocation at d points is superconvergent at the segment ends, of the
 * order 2d - 1 of its quadrature (Radau's; Hairer & Wanner II, IV.5), and
 * so is tf: 2^(2d-1) per doubling of N, within the next term's |c| h / 2
 * (hgv_test_order). d = 1 .. 3 on N = 8 -> 16 with test_collocation's
 * margin 2 / N = 0.25 (|c| <= 4; measured ratios 2.10, 7.67, 32.1). d = 4
 * on N = 2 -> 4: beyond, its error reaches Ipopt's floor (1e-14 on tf ~
 * 0.64; 4.7e-12 at N = 4 is 300 times it); its |c| / 2 = 0.2 measured from
 * N = 1 -> 2 gives 0.1 at N = 2, so 0.25 again (measured ratio 127.1). 0.25
 * rejects the neighbouring orders. */
static void test_brachistochrone_orders(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    double T = br_tf_exact();
    for (int d = 1; d <= 4; d++) {
        int N = d < 4 ? 8 : 2;
        double e1 = objective_error(&o, hgv_method_radau(d), N, T);
        double e2 = objective_error(&o, hgv_method_radau(d), 2 * N, T);
        char what[32];
        snprintf(what, sizeof what, "radau-%d %d -> %d", d, N, 2 * N);
        hgv_test_order(what, e1, e2, 2 * d - 1, 0.25);
    }
}

/* Against Hermite-Simpson on the same 25 points (HS N = 12: 25 x 4 + 1 =
 * 101 variables; Radau-4 N = 6: 25 x 3 + 24 + 1 = 100): HS is 4th order,
 * Radau-4 7th, so at h = 1/6 Radau's error is h^3 ~ 1/200 of HS's with
 * equal constants, and 1.5e-5 of it with the measured ones (HS 1.8e-8,
 * Radau-4 2.8e-13): 1e-3 leaves a factor 60. Radau-6 on 4 segments (25
 * points again) is at Ipopt's floor: 1e-12 (measured 1.3e-15). */
static void test_brachistochrone_vs_hs(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    double T = br_tf_exact();
    double hs = objective_error(&o, HGV_METHOD_HERMITE_SIMPSON, 12, T);
    assert_true(fabs(objective_error(&o, hgv_method_radau(4), 6, T)) < 1e-3 * fabs(hs));
    assert_true(fabs(objective_error(&o, hgv_method_radau(6), 4, T)) < 1e-12);
}

/* Analytic costates (H = lambda^T f, min tf): lambda_x, lambda_y constant,
 * H = -1, lambda_v(tf) = 0 (v free) and H_theta = 0 along theta = w t / 2
 * give lambda_x = -1 / (2 sqrt(g a)), lambda_y = lambda_x cot(theta_f),
 * lambda_v = lambda_x sin(theta_f - theta) / (w / 2 sin theta_f), theta_f
 * = pf / 2. Radau-6 on N = 4, with scales != 1 (the estimate divides by
 * x_scale and multiplies by obj_scale), at every point (the last one
 * extrapolated) and as the fixed initial state's dJ/dx(0): 1e-6. What is
 * left is Ipopt's tol 1e-8 on the scaled problem, which grows with
 * obj_scale (measured 1.1e-8 unscaled, 3.3e-8 here, 1.1e-7 at obj_scale
 * 10); a wrong term is O(0.1), HS on the same points is off by 2.3e-4. */
static void test_brachistochrone_costates(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    br_setup(&o);
    o.x_scale[0] = 2.0, o.x_scale[1] = 0.5, o.x_scale[2] = 4.0;
    o.u_scale[0] = 0.8, o.t_scale = 0.5, o.obj_scale = 3.0;
    hgv_colloc *c = make(&o, hgv_method_radau(6), 4, NULL);
    solve_ok(c, &o, &r);
    double om = 0.5 * sqrt(BR_G / BR_A), thf = 0.5 * BR_PF, lx = -1.0 / (2.0 * sqrt(BR_G * BR_A));
    for (int p = 0; p < r.npoints; p++) {
        double lam[3] = {lx, lx / tan(thf), lx * sin(thf - om * r.t[p]) / (om * sin(thf))};
        for (int i = 0; i < 3; i++) {
            hgv_test_close("costate", r.costate[3 * p + i], lam[i], 0.0, 1e-6);
            if (p == 0) hgv_test_close("dJ/dx(0)", r.x_bound_mult[i], lam[i], 0.0, 1e-6);
        }
    }
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* The state interpolant (mesh.c: the degree-d polynomial through a
 * segment's d + 1 states) passes through the states (1e-14, rounding of
 * the basis at its nodes; measured 1.8e-15), and its residual x~' - f
 * vanishes at the d collocation points, so the mesh estimate eta (mesh.h)
 * falls at order d + 1, the order the refinement assumes: d = 2, 3 on N =
 * 8 -> 16, margin 0.25 as above (measured ratios 7.96, 16.0). */
static void test_mesh_estimate(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    hgv_error err;
    br_setup(&o);
    for (int d = 2; d <= 3; d++) {
        double emax[2];
        for (int j = 0; j < 2; j++) {
            int N = 8 << j;
            double eta[16], x[3], u;
            hgv_colloc *c = make(&o, hgv_method_radau(d), N, NULL);
            solve_ok(c, &o, &r);
            assert_int_equal(hgv_mesh_estimate(&o, &r, eta, NULL, &err), HGV_OK);
            emax[j] = 0.0;
            for (int k = 0; k < N; k++) emax[j] = fmax(emax[j], eta[k]);
            for (int p = 0; p < r.npoints; p++) {
                assert_int_equal(hgv_mesh_interpolate(&o, &r, r.t[p], x, &u), 0);
                for (int i = 0; i < 3; i++) hgv_test_close("state interpolant", x[i], r.x[3 * p + i], 0.0, 1e-14);
            }
            hgv_colloc_result_free(&r);
            hgv_colloc_free(&c);
        }
        hgv_test_order(d == 2 ? "radau-2 eta 8 -> 16" : "radau-3 eta 8 -> 16", emax[0], emax[1], d + 1, 0.25);
    }
}

/* The control interpolant of a Radau-4 result (N = 4): at each collocation
 * point its own control (1e-13: the basis at a node, up to the rounding
 * of t / tf); between, the derivative of hgv_colloc_control_integral
 * (central difference, step 1e-6 s kept inside a segment: truncation
 * step^2 |u'''| / 6 < 1e-12, rounding 1e-16 |int| / step ~ 1e-10: 1e-8);
 * over each segment the integral is the quadrature sum_q w_q u_q of
 * hgv_colloc_interval_weights (the d-point rule is exact for the degree
 * d - 1 polynomial: 1e-14, rounding). Then with the controls replaced by
 * P(t) = 1 + 2t - 3t^2 + t^3 at the points (degree d - 1): the interpolant
 * is P and its integral P's antiderivative everywhere (1e-13), and the
 * weights integrate t^6 = t^(2d-2) over [0, tf] exactly and t^7 with
 * the remainder N R_4 (h/2)^8 of the d = 4 rule (test_quadrature_exactness)
 * on each of the N segments of length h (1e-6 relative: the remainder,
 * 1.7e-10, is a difference of sums ~tf^8 / 8 = 3.5e-3 rounded to ~1e-17). */
static double poly_p(double t) { return 1.0 + t * (2.0 + t * (-3.0 + t)); }
static double poly_pi(double t) { return t * (1.0 + t * (1.0 + t * (-1.0 + 0.25 * t))); }

static void test_control_interpolant(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    br_setup(&o);
    int d = 4, N = 4;
    hgv_colloc *c = make(&o, hgv_method_radau(d), N, NULL);
    solve_ok(c, &o, &r);
    double u, ip, im, w[DMAX + 1], step = 1e-6;
    for (int p = 0; p < r.npoints - 1; p++) {
        hgv_colloc_control_at(&r, r.t[p], &u);
        hgv_test_close("control at a point", u, r.u[p], 0.0, 1e-13);
    }
    { /* N = 7: segment starts that are not binary fractions of tf (t/tf rounds below tau there) */
        hgv_colloc *c7 = make(&o, hgv_method_radau(3), 7, NULL);
        hgv_colloc_result r7;
        solve_ok(c7, &o, &r7);
        for (int p = 0; p < r7.npoints - 1; p++) {
            hgv_colloc_control_at(&r7, r7.t[p], &u);
            hgv_test_close("control at a segment's point", u, r7.u[p], 0.0, 1e-13);
        }
        hgv_colloc_result_free(&r7);
        hgv_colloc_free(&c7);
    }
    for (int k = 0; k < N; k++) {
        double ta = r.t[k * d], tb = r.t[(k + 1) * d], q = 0.0, ia, ib;
        for (int j = 1; j < 20; j++) {
            double t = ta + (tb - ta) * j / 20.0;
            hgv_colloc_control_at(&r, t, &u);
            hgv_colloc_control_integral(&r, t + step, &ip);
            hgv_colloc_control_integral(&r, t - step, &im);
            hgv_test_close("d/dt integral", (ip - im) / (2.0 * step), u, 0.0, 1e-8);
        }
        hgv_colloc_interval_weights(&r, k, w);
        assert_true(w[d] == 0.0);
        for (int j = 0; j < d; j++) q += w[j] * r.u[k * d + j];
        hgv_colloc_control_integral(&r, ta, &ia);
        hgv_colloc_control_integral(&r, tb, &ib);
        hgv_test_close("segment integral", ib - ia, q, 0.0, 1e-14);
    }
    for (int p = 0; p < r.npoints; p++) r.u[p] = poly_p(r.t[p]);
    double q6 = 0.0, q7 = 0.0;
    for (int k = 0; k < N; k++) {
        hgv_colloc_interval_weights(&r, k, w);
        for (int j = 0; j < d; j++) q6 += w[j] * pow(r.t[k * d + j], 6), q7 += w[j] * pow(r.t[k * d + j], 7);
    }
    for (int j = 0; j <= 50; j++) {
        double t = r.tf * j / 50.0;
        hgv_colloc_control_at(&r, t, &u);
        hgv_colloc_control_integral(&r, t, &ip);
        hgv_test_close("P", u, poly_p(t), 0.0, 1e-13);
        hgv_test_close("int P", ip, poly_pi(t), 0.0, 1e-13);
    }
    double R4 = ldexp(1.0, 7) * 4 * pow(factorial(3), 4) / pow(factorial(7), 2), h = r.tf / N;
    hgv_test_close("weights, t^6", q6, pow(r.tf, 7) / 7.0, 0.0, 1e-15);
    hgv_test_close("weights, t^7 remainder", pow(r.tf, 8) / 8.0 - q7, N * R4 * pow(0.5 * h, 8), 1e-6, 0.0);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* A walk along a result (hgv_colloc_walk_at) gives the control and its
 * integral of hgv_colloc_control_at / _integral bit for bit (==: the same
 * arithmetic in the same order), for every method, at times that move
 * forward (every point's own time, between, before 0 and past tf), jump
 * back and jump ahead. */
static void test_walk(void **state)
{
    (void)state;
    hgv_ocp o;
    br_setup(&o);
    const hgv_method methods[] = {HGV_METHOD_HERMITE_SIMPSON, HGV_METHOD_HERMITE_SIMPSON_MEAN, HGV_METHOD_TRAPEZOIDAL,
                                  hgv_method_radau(3), hgv_method_radau(3)};
    static const int hp[7] = {2, 4, 3, 1, 5, 3, 2}; /* the last: an hp mesh */
    const int *hps[1] = {hp};
    for (size_t m = 0; m < sizeof methods / sizeof methods[0]; m++) {
        hgv_colloc *c = NULL;
        int N = 7;
        hgv_error err;
        if (hgv_colloc_create_degrees(1, &o, methods[m], &N, NULL, m == 4 ? hps : NULL, &c, &err))
            fail_msg("%s", err.message);
        hgv_colloc_result r;
        solve_ok(c, &o, &r);
        /* the interpolant passes through each point's control (the Radau end's is not its own), and
         * its integral to tf is the quadrature of the points' controls: 1e-12, rounding */
        double sum = 0.0, wq[DMAX + 1], uend;
        for (int p = 0; p + 1 < r.npoints; p++) {
            double u;
            hgv_colloc_control_at(&r, r.t[p], &u);
            hgv_test_close("control at its point", u, r.u[p], 1e-12, 1e-12);
        }
        for (int k = 0; k < r.intervals; k++) {
            int pa = hgv_colloc_result_point(&r, k), np = hgv_colloc_result_point(&r, k + 1) - pa;
            hgv_colloc_interval_weights(&r, k, wq);
            for (int q = 0; q <= np; q++) sum += wq[q] * r.u[pa + q];
        }
        hgv_colloc_control_integral(&r, r.tf, &uend);
        hgv_test_close("integral to tf", uend, sum, 1e-12, 1e-12);
        double times[400];
        int n = 0;
        times[n++] = -1.0;
        for (int p = 0; p < r.npoints; p++) {
            times[n++] = r.t[p];
            if (p + 1 < r.npoints) times[n++] = r.t[p] + 0.37 * (r.t[p + 1] - r.t[p]);
        }
        times[n++] = r.tf + 1.0;
        int fwd = n;
        assert_true(fwd % 7 != 0);
        for (int j = 0; j < fwd; j++) times[n++] = times[(j * 7) % fwd]; /* back and ahead */
        hgv_colloc_walk w = {0};
        for (int j = 0; j < n; j++) {
            double u, iu, wu, wi;
            hgv_colloc_control_at(&r, times[j], &u);
            hgv_colloc_control_integral(&r, times[j], &iu);
            hgv_colloc_walk_at(&r, times[j], &w, &wu, &wi);
            assert_true(wu == u);
            assert_true(wi == iu);
            hgv_colloc_walk_at(&r, times[j], &w, NULL, &wi); /* either output alone */
            assert_true(wi == iu);
            hgv_colloc_walk_at(&r, times[j], &w, &wu, NULL);
            assert_true(wu == u);
        }
        hgv_colloc_result_free(&r);
        hgv_colloc_free(&c);
    }
}

/* Warm start of the same transcription from its own result, multipliers
 * included: the point already meets tol, so Ipopt needs at most 2
 * iterations (measured 1 at every degree 1 .. 8; the cold start takes 8 ..
 * 13 and the primal alone, without multipliers, 5 .. 8) and ends at the same
 * objective (1e-8: both solves meet tol = 1e-8 on O(1) numbers; measured
 * <= 5e-11). */
static void test_warm_start(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r, w, wp;
    hgv_error err;
    br_setup(&o);
    static const int deg[2] = {2, 7};
    for (int j = 0; j < 2; j++) {
        hgv_colloc *c = make(&o, hgv_method_radau(deg[j]), 4, NULL);
        solve_ok(c, &o, &r);
        assert_int_equal(hgv_colloc_set_guess_result(c, &r, 1, &err), HGV_OK);
        assert_int_equal(hgv_colloc_solve(c, NULL, 0, &w, &err), HGV_OK);
        assert_int_equal(hgv_colloc_set_guess_result(c, &r, 0, &err), HGV_OK);
        assert_int_equal(hgv_colloc_solve(c, NULL, 0, &wp, &err), HGV_OK);
        assert_true(w.iterations <= 2 && w.iterations < wp.iterations);
        assert_true(fabs(w.objective - r.objective) < 1e-8);
        hgv_colloc_result_free(&w);
        hgv_colloc_result_free(&wp);
        hgv_colloc_result_free(&r);
        hgv_colloc_free(&c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_points_closed_forms),
        cmocka_unit_test(test_quadrature_exactness),
        cmocka_unit_test(test_lagrange_bases),
        cmocka_unit_test(test_layout_and_errors),
        cmocka_unit_test(test_bd_exact),
        cmocka_unit_test(test_bd_exact_mixed),
        cmocka_unit_test(test_bd_control_bound),
        cmocka_unit_test(test_brachistochrone_orders),
        cmocka_unit_test(test_brachistochrone_vs_hs),
        cmocka_unit_test(test_brachistochrone_costates),
        cmocka_unit_test(test_mesh_estimate),
        cmocka_unit_test(test_control_interpolant),
        cmocka_unit_test(test_walk),
        cmocka_unit_test(test_warm_start),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
