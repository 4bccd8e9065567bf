/* Flyable controls (entry.h, "Rate limits"): the integral of the
 * transcription's control interpolant that the recheck flies, and Betts'
 * Shuttle with its bank and angle-of-attack rates limited — from a free
 * start, not binding at 5 and 2 deg/s and binding at 0.02 deg/s; from
 * wings level (the bundled file), binding in the first roll — and with
 * the rate penalty. */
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
#include "test_helpers.h"

#define DEG (M_PI / 180.0)

/* hgv_colloc_control_integral against composite Simpson quadrature of
 * hgv_colloc_control_at over each interval cut into 8 pieces: the
 * interpolant is linear or quadratic on an interval, on which Simpson's
 * rule is exact, so the two agree to rounding (1e-12 of the integral's
 * size), at t inside intervals and on nodes, for every method, on the
 * brachistochrone's solution. */
static void test_control_integral(void **state)
{
    (void)state;
    const hgv_method methods[3] = {HGV_METHOD_TRAPEZOIDAL, HGV_METHOD_HERMITE_SIMPSON,
                                   HGV_METHOD_HERMITE_SIMPSON_MEAN};
    for (int m = 0; m < 3; m++) {
        hgv_ocp o;
        br_setup(&o);
        hgv_colloc *c = NULL;
        hgv_colloc_result r;
        hgv_error err;
        assert_int_equal(hgv_colloc_create(&o, methods[m], 7, NULL, &c, &err), HGV_OK);
        double x0[3] = {0, 0, 0}, xf[3] = {o.xf_lo[0], o.xf_lo[1], 3.0}, u[1] = {1.0};
        assert_int_equal(hgv_colloc_guess_straight_line(c, 1.0, x0, xf, u, &err), HGV_OK);
        assert_int_equal(hgv_colloc_solve(c, NULL, 0, &r, &err), HGV_OK);
        int stride = methods[m] == HGV_METHOD_TRAPEZOIDAL ? 1 : 2;
        double sum = 0.0, size = 0.0;
        for (int k = 0; k < r.intervals; k++) {
            double ta = r.t[k * stride], tb = r.t[(k + 1) * stride], h = (tb - ta) / 8.0, v[1];
            for (int j = 0; j <= 8; j++) {
                hgv_colloc_control_at(&r, ta + j * h, v);
                sum += v[0] * h / 3.0 * (j == 0 || j == 8 ? 1.0 : j % 2 ? 4.0 : 2.0);
                size = fmax(size, fabs(v[0]) * r.tf);
            }
            double got[1];
            hgv_colloc_control_integral(&r, tb, got);
            hgv_test_close("integral at a node", got[0], sum, 0.0, 1e-12 * size);
        }
        /* inside an interval: the middle of interval 3 */
        double ta = r.t[3 * stride], tb = r.t[4 * stride], tm = 0.5 * (ta + tb), at_a[1], at_m[1], v[1];
        hgv_colloc_control_integral(&r, ta, at_a);
        hgv_colloc_control_integral(&r, tm, at_m);
        double h = (tm - ta) / 8.0, piece = 0.0;
        for (int i = 0; i <= 8; i++) {
            hgv_colloc_control_at(&r, ta + i * h, v);
            piece += v[0] * h / 3.0 * (i == 0 || i == 8 ? 1.0 : i % 2 ? 4.0 : 2.0);
        }
        hgv_test_close("integral inside an interval", at_m[0] - at_a[0], piece, 0.0, 1e-12 * size);
        hgv_colloc_result_free(&r);
        hgv_colloc_free(&c);
    }
}

/* The bundled rate-limited Shuttle; free_start: without its [initial] bank. */
static hgv_problem *rate_problem_start(int free_start)
{
    hgv_problem *p = hgv_test_problem("shuttle-max-crossrange-rate.ini");
    if (free_start) p->u0[HGV_U_BANK] = NAN;
    return p;
}
static hgv_problem *rate_problem(void) { return rate_problem_start(1); }

static double final_latitude_deg(const hgv_entry_solution *s)
{
    return s->x[(size_t)(s->r.npoints - 1) * HGV_NX + HGV_X_PHI] / DEG;
}

static void solve(const hgv_problem *p, hgv_entry_solution *s)
{
    hgv_entry_options o;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    hgv_status st = hgv_entry_solve(p, &o, s, &err);
    if (st != HGV_OK) fail_msg("%s: %s", p->name, err.message);
}

/* Largest |rate| of control i over the collocation points. */
static double peak_rate(const hgv_entry_solution *s, int i)
{
    double m = 0.0;
    for (int k = 0; k < s->r.npoints; k++)
        m = fmax(m, fabs(s->rate[(size_t)k * HGV_NU + i]));
    return m;
}

/* 5 deg/s in bank and 2 deg/s in angle of attack do not bind: Betts'
 * unlimited optimum flies far slower (its peak rates are below 0.5 deg/s),
 * so the optimum is Betts' 34.1412 deg final latitude (published to 4
 * decimals: tolerance 1e-4 deg), the rates stay inside, and the re-flown
 * rate history passes the recheck with peaks below the limits. */
static void test_shuttle_limits_not_binding(void **state)
{
    (void)state;
    hgv_problem *p = rate_problem();
    assert_int_equal(p->method, HGV_METHOD_HERMITE_SIMPSON_MEAN); /* the default with rate limits */
    hgv_entry_solution s;
    solve(p, &s);
    assert_non_null(s.rate);
    assert_int_equal(s.r.nx, HGV_NX + 2);
    hgv_test_close("final latitude [deg]", final_latitude_deg(&s), 34.1412, 0.0, 1e-4);
    assert_true(peak_rate(&s, HGV_U_BANK) < 0.5 * DEG);
    assert_true(peak_rate(&s, HGV_U_LIFT) < 0.5 * DEG);
    assert_true(s.recheck.passed);
    assert_true(s.recheck.peak_rate[HGV_U_BANK] <= p->bank_rate_max);
    assert_true(s.recheck.peak_rate[HGV_U_LIFT] <= p->lift_rate_max);
    hgv_entry_solution_free(&s);
    free(p);
}

/* The bundled file enters wings level: the first roll to the optimum's
 * ~75 deg bank takes about 15 s at 5 deg/s. So the limit binds (the
 * re-flown peak bank rate is the limit within 1 % below — the rate, linear
 * between the nodes, touches its bound at nodes only, and the re-flight's
 * difference quotients average it over 0.05 s steps — and rounding
 * above), and the bank starts at 0 (1e-9 rad: a fixed bound).
 * What the roll costs: on refined meshes (mesh_tolerance 1e-5, so that the
 * roll is resolved), the final latitude lies below the free start's
 * optimum (Betts' 34.1412 deg) by a loss that is first order in the roll's
 * duration Delta sigma / rate (the vehicle flies short of the optimum's
 * bank for about half of it), so doubling the rate halves it: the ratios
 * of the losses at 5, 10 and 20 deg/s are 2 within 20 % (the next order,
 * roll time over the ~100 s on which the optimum's bank changes). */
static void test_shuttle_wings_level(void **state)
{
    (void)state;
    const double rates[3] = {5.0, 10.0, 20.0};
    double lat[3];
    hgv_error err;
    hgv_problem *f = rate_problem_start(1);
    f->mesh_tolerance = 1e-5;
    hgv_entry_solution s;
    solve(f, &s);
    double lat_free = final_latitude_deg(&s);
    hgv_test_close("free-start latitude [deg]", lat_free, 34.1412, 0.0, 1e-4);
    hgv_entry_solution_free(&s);
    for (int i = 0; i < 3; i++) {
        hgv_problem *p = rate_problem_start(0);
        assert_true(p->u0[HGV_U_BANK] == 0.0);
        p->mesh_tolerance = 1e-5;
        assert_int_equal(hgv_problem_set_number(p, "vehicle.bank_rate_max", rates[i] * DEG, &err), HGV_OK);
        solve(p, &s);
        lat[i] = final_latitude_deg(&s);
        print_message("  %g deg/s from wings level: final latitude %.5f deg (loss %.5f deg)\n", rates[i], lat[i],
                      lat_free - lat[i]);
        hgv_test_close("bank at t = 0", s.u[HGV_U_BANK], 0.0, 0.0, 1e-9);
        assert_true(s.recheck.passed);
        hgv_test_close("re-flown peak bank rate", s.recheck.peak_rate[HGV_U_BANK], p->bank_rate_max, 1e-2, 0.0);
        assert_true(s.recheck.peak_rate[HGV_U_BANK] <= p->bank_rate_max * (1.0 + 1e-9));
        assert_true(lat[i] < lat_free);
        hgv_entry_solution_free(&s);
        free(p);
    }
    hgv_test_close("loss at 5 / loss at 10 deg/s", (lat_free - lat[0]) / (lat_free - lat[1]), 2.0, 0.2, 0.0);
    hgv_test_close("loss at 10 / loss at 20 deg/s", (lat_free - lat[1]) / (lat_free - lat[2]), 2.0, 0.2, 0.0);
    free(f);
}

/* A bank rate of 0.02 deg/s binds: the bank cannot be swung from its entry
 * value to the optimum's, and the cross-range falls (by 3.5 % here,
 * results/rate-limits/; asserted: more than 1 %). The rate rides its bound
 * (some point within 1e-5 of it: the interior point stays off a bound by
 * about its final barrier parameter, ~1e-6 relative here; none beyond it by more than Ipopt's bound
 * push, 1e-8 relative), and the re-flown rate — linear between the nodes,
 * integrated — never exceeds it by more than rounding (1e-9). */
static void test_shuttle_limit_binding(void **state)
{
    (void)state;
    hgv_problem *p = rate_problem(), *q = rate_problem();
    hgv_error err;
    assert_int_equal(hgv_problem_set_number(q, "vehicle.bank_rate_max", 0.02 * DEG, &err), HGV_OK);
    hgv_entry_solution s0, s;
    solve(p, &s0);
    solve(q, &s);
    print_message("  cross-range %.3f km free, %.3f km at 0.02 deg/s\n", s0.crossrange / 1e3, s.crossrange / 1e3);
    assert_true(s.crossrange < 0.99 * s0.crossrange);
    double lim = q->bank_rate_max, peak = peak_rate(&s, HGV_U_BANK);
    hgv_test_close("peak bank rate at the points", peak, lim, 1e-5, 0.0);
    assert_true(peak <= lim * (1.0 + 1e-8));
    assert_true(s.recheck.passed);
    assert_true(s.recheck.peak_rate[HGV_U_BANK] <= lim * (1.0 + 1e-9));
    hgv_entry_solution_free(&s0);
    hgv_entry_solution_free(&s);
    free(p), free(q);
}

/* The rate penalty (control_rate_weight) trades objective for smoothness:
 * with w = 1 the penalised optimum's cross-range is no larger than the
 * unpenalised one (which maximises it alone: 1e-9 relative for rounding),
 * its penalty is positive, and its peak bank rate is smaller. */
static void test_rate_penalty(void **state)
{
    (void)state;
    hgv_problem *p = rate_problem(), *q = rate_problem();
    q->control_rate_weight = 1.0;
    hgv_entry_solution s0, s;
    solve(p, &s0);
    solve(q, &s);
    print_message("  cross-range %.3f km, with w = 1 %.3f km (penalty %.3g m); peak bank rate %.4f -> %.4f deg/s\n",
                  s0.crossrange / 1e3, s.crossrange / 1e3, s.rate_penalty, peak_rate(&s0, HGV_U_BANK) / DEG,
                  peak_rate(&s, HGV_U_BANK) / DEG);
    assert_true(s.objective_value <= s0.objective_value * (1.0 + 1e-9));
    assert_true(s.rate_penalty > 0.0);
    assert_true(peak_rate(&s, HGV_U_BANK) < peak_rate(&s0, HGV_U_BANK));
    hgv_entry_solution_free(&s0);
    hgv_entry_solution_free(&s);
    free(p), free(q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_control_integral),
        cmocka_unit_test(test_shuttle_limits_not_binding),
        cmocka_unit_test(test_shuttle_limit_binding),
        cmocka_unit_test(test_shuttle_wings_level),
        cmocka_unit_test(test_rate_penalty),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
