/* The 3-DOF RK4 simulator: order of convergence, invariants of the
 * equations (energy in vacuum, circular orbits, great-circle planes) and the
 * landing of the last step on the stop event. Problems are built in C. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "hgv_a1_fixture.h"
#include "test_helpers.h"

#define DEG (M_PI / 180.0)
#define MU 3.986004418e14
#define R_E 6371e3

/* A smooth open-loop law: constant C_L and bank (context: two doubles). */
typedef struct {
    double cl, bank;
} const_law;

static int law_const(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const const_law *c = ctx;
    (void)m, (void)t, (void)x;
    u[HGV_U_LIFT] = c->cl;
    u[HGV_U_BANK] = c->bank;
    return 0;
}

static int law_fails(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    (void)ctx, (void)m, (void)x;
    u[0] = u[1] = 0.0;
    return t > 10.0;
}

static hgv_sim_options opts(double step, double max_time, double min_h, double min_v)
{
    hgv_sim_options o = {HGV_SIM_3DOF, step, max_time, min_h, min_v, 1, {0.0, 0.0}, {NAN, NAN}, 0};
    return o;
}

static hgv_sim_result fly(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                          const const_law *law, hgv_trajectory *tr)
{
    hgv_sim_result r;
    hgv_error err;
    assert_int_equal(hgv_sim_run(m, o, x0, law_const, (void *)law, tr, &r, &err), HGV_OK);
    return r;
}

/* RK4 is fourth order: halving the step divides the global error by 2^4 =
 * 16. Lifting, banked skip flight from the HGV-A1 entry state for 400 s
 * (time-limited, so no event cut), errors of V, gamma and psi against a
 * reference at dt/16 of the finest step (its own error is 16^-4 = 1.5e-5 of
 * the finest run's, negligible). The margin (hgv_test_order) is the next
 * term of the error expansion, |c| dt / 2 with |c| <= 2 / T for the fastest
 * time scale T ~ 5 s of the flight (the deceleration at the skip's
 * bottom): dt / 5 s, 0.2 at dt = 1 s and 0.1 at 0.5 s, which rejects third
 * (8) and fifth order (32). */
static void test_rk4_fourth_order(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.3, 20.0 * DEG};
    double x0[HGV_NX] = {80e3, 0.0, 0.0, 6500.0, -2.0 * DEG, 0.0};
    const double dts[3] = {1.0, 0.5, 0.25};
    hgv_sim_options o = opts(0.25 / 16.0, 400.0, -1e7, 0.0);
    hgv_sim_result ref = fly(&m, &o, x0, &law, NULL), r[3];
    for (int i = 0; i < 3; i++) {
        o.step = dts[i];
        r[i] = fly(&m, &o, x0, &law, NULL);
        assert_int_equal(r[i].reason, HGV_STOP_TIME);
        assert_true(r[i].final.t == 400.0);
    }
    const int comp[4] = {HGV_X_H, HGV_X_V, HGV_X_GAMMA, HGV_X_PSI};
    for (int c = 0; c < 4; c++) {
        for (int i = 0; i + 1 < 3; i++) {
            double e0 = fabs(r[i].final.x[comp[c]] - ref.final.x[comp[c]]);
            double e1 = fabs(r[i + 1].final.x[comp[c]] - ref.final.x[comp[c]]);
            hgv_test_order("RK4", e0, e1, 4, dts[i] / 5.0);
        }
    }
}

/* In vacuum (rho0 = 1e-30 kg/m^3: drag and lift ~1e-45 m/s^2) specific
 * energy V^2/2 - mu/r is a constant of the motion. An inclined elliptic
 * orbit (perigee 300 km, apogee ~930 km, start at 10 deg latitude, heading
 * 30 deg), flown for one full period with 1 s steps: RK4's energy error per
 * orbit is ~(omega dt)^4 ~ 1e-12 relative (omega = 2 pi / 6000 s); 1e-9
 * relative bounds it with the rounding of ~6000 steps (6000 x 1e-16). A missing or wrong term (V^2/r, g sin gamma)
 * breaks it at the 1e-3 level. */
static void test_energy_vacuum(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    m.atmosphere.rho0 = 1e-30;
    const_law law = {0.3, 0.3};
    double x0[HGV_NX] = {300e3, 0.0, 10.0 * DEG, 7900.0, 0.5 * DEG, 30.0 * DEG};
    double e0 = hgv_specific_energy(&m, x0);
    double period =
        2.0 * M_PI * sqrt(pow(-MU / (2.0 * e0), 3.0) / MU); /* T = 2 pi sqrt(a^3/mu), a = -mu/(2E) */
    hgv_sim_options o = opts(1.0, period, -1e7, 0.0);
    hgv_trajectory tr = {0};
    fly(&m, &o, x0, &law, &tr);
    double hmax = 0.0;
    for (int i = 0; i < tr.n; i++) {
        assert_true(fabs(hgv_specific_energy(&m, tr.s[i].x) / e0 - 1.0) < 1e-9);
        hmax = fmax(hmax, tr.s[i].x[HGV_X_H]);
    }
    assert_true(hmax > 800e3); /* it really was an eccentric orbit, not a near-circle */
    hgv_trajectory_free(&tr);
}

/* Circular orbit: V = sqrt(mu/r), gamma = 0, no atmosphere. Then g = V^2/r
 * and dgamma/dt = 0, so h and V stay at their initial values (1e-6 m,
 * 1e-9 m/s: only rounding can move them). Inclined (start 10 deg N, heading
 * 30 deg) and flown for one period 2 pi r / V with a 0.7 s step that does
 * not divide it (the last step is cut to land on max_time): the vehicle is
 * back where it started, theta + 2 pi, phi and psi as at the start, to
 * 1e-9 rad (6 mm; RK4's error here is ~r (omega dt)^4 ~ 1e-5 m). */
static void test_circular_orbit(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    m.atmosphere.rho0 = 1e-30;
    const_law law = {0.0, 0.0};
    double r = R_E + 300e3, v = sqrt(MU / r);
    double x0[HGV_NX] = {300e3, 0.3, 10.0 * DEG, v, 0.0, 30.0 * DEG};
    hgv_sim_options o = opts(0.7, 2.0 * M_PI * r / v, -1e7, 0.0);
    hgv_trajectory tr = {0};
    hgv_sim_result res = fly(&m, &o, x0, &law, &tr);
    for (int i = 0; i < tr.n; i++) {
        assert_true(fabs(tr.s[i].x[HGV_X_H] - 300e3) < 1e-6);
        assert_true(fabs(tr.s[i].x[HGV_X_V] - v) < 1e-9);
    }
    assert_int_equal(res.reason, HGV_STOP_TIME);
    assert_true(res.final.t == o.max_time);
    assert_true(fabs(res.final.x[HGV_X_THETA] - (0.3 + 2.0 * M_PI)) < 1e-9);
    assert_true(fabs(res.final.x[HGV_X_PHI] - 10.0 * DEG) < 1e-9);
    assert_true(fabs(res.final.x[HGV_X_PSI] - 30.0 * DEG) < 1e-9);
    hgv_trajectory_free(&tr);
}

/* With sigma = 0 the lift lies in the vertical plane of the velocity, so
 * the ground track is the great circle through the start along the initial
 * heading: the cross-range of hgv_range_eval stays zero. Start at 10 deg
 * latitude, heading 30 deg, lifting glide (C_L = 0.3) for 8800 km. The
 * cross-range is then zero up to rounding: ~1e-16 relative per step on a
 * radius of 6.4e6 m over 7200 steps (random walk: sqrt(7200) x 6.4e-10 m)
 * is 5e-8 m, and RK4 keeps the great circle exactly (a symmetry, not an
 * accuracy); 1e-5 m, while a wrong heading equation (e.g. a dropped
 * tan(phi) term) gives kilometres. */
static void test_sigma_zero_great_circle(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.3, 0.0};
    double x0[HGV_NX] = {80e3, 0.0, 10.0 * DEG, 6500.0, -2.0 * DEG, 30.0 * DEG};
    hgv_sim_options o = opts(0.5, 3600.0, 0.0, 500.0);
    hgv_trajectory tr = {0};
    hgv_sim_result res = fly(&m, &o, x0, &law, &tr);
    double down, cross;
    for (int i = 0; i < tr.n; i++) {
        hgv_sim_range(&m, HGV_SIM_3DOF, x0, tr.s[i].x, &down, &cross);
        assert_true(fabs(cross) < 1e-5);
    }
    hgv_sim_range(&m, HGV_SIM_3DOF, x0, res.final.x, &down, &cross);
    assert_true(down > 5000e3); /* a long flight, not a trivial one */
    assert_true(fabs(res.final.x[HGV_X_PHI] - x0[HGV_X_PHI]) > 10.0 * DEG); /* and latitude changed a lot */
    hgv_trajectory_free(&tr);
}

/* The last step lands on the event: for two step sizes (0.5 s, 0.3 s) the
 * final altitude is the floor (20 km) to 1e-6 m and the final speed the
 * floor (2000 m/s) to 1e-6 m/s, and the final downrange agrees to 0.1 m.
 * Without landing the flights would end up to one step of travel apart,
 * V dt ~ 430 m (altitude case) and 1 km (speed case); with it only the RK4
 * error separates them, (dt / T)^4 / 180 of the range with T ~ 5 s the
 * deceleration time at peak: 0.35 m over 1000 km if the whole flight were
 * at peak deceleration, of which it spends ~1/10: 0.1 m. */
static void test_event_landing(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.1, 0.0};
    double x0[HGV_NX] = {80e3, 0.0, 0.0, 6500.0, -8.0 * DEG, 0.0};
    const double floors[2][2] = {{20e3, 300.0}, {0.0, 2000.0}}; /* (h, V): altitude event, then speed event */
    for (int e = 0; e < 2; e++) {
        double down[2], cross;
        for (int k = 0; k < 2; k++) {
            hgv_sim_options o = opts(k ? 0.3 : 0.5, 3600.0, floors[e][0], floors[e][1]);
            hgv_sim_result r = fly(&m, &o, x0, &law, NULL);
            assert_int_equal(r.reason, e ? HGV_STOP_VELOCITY : HGV_STOP_ALTITUDE);
            if (e == 0) assert_true(fabs(r.final.x[HGV_X_H] - 20e3) < 1e-6);
            if (e == 1) assert_true(fabs(r.final.x[HGV_X_V] - 2000.0) < 1e-6);
            /* the final time is not on either step grid */
            assert_true(fabs(remainder(r.final.t, o.step)) > 1e-6);
            hgv_sim_range(&m, HGV_SIM_3DOF, x0, r.final.x, &down[k], &cross);
        }
        assert_true(fabs(down[0] - down[1]) < 0.1);
    }
}

/* A time limit that is not a multiple of the step: the last step is cut so
 * the flight ends exactly at max_time. */
static void test_time_limit_exact(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.3, 0.0};
    double x0[HGV_NX] = {80e3, 0.0, 0.0, 6500.0, -2.0 * DEG, 0.0};
    hgv_sim_options o = opts(0.5, 100.3, 0.0, 500.0);
    hgv_trajectory tr = {0};
    hgv_sim_result r = fly(&m, &o, x0, &law, &tr);
    assert_int_equal(r.reason, HGV_STOP_TIME);
    assert_true(r.final.t == 100.3);
    assert_int_equal(r.steps, 201); /* 200 full steps and one of 0.3 s */
    assert_int_equal(tr.n, 202);
    assert_true(tr.s[tr.n - 1].t == 100.3);
    hgv_trajectory_free(&tr);
}

/* record_every = 7 keeps every 7th sample and the last, but the peaks are
 * taken over every step: they equal those of a full recording exactly (same
 * arithmetic), as do the final state and the recorded samples themselves. */
static void test_record_every_and_peaks(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.2, 0.0};
    double x0[HGV_NX] = {80e3, 0.0, 0.0, 6500.0, -2.0 * DEG, 0.0};
    hgv_sim_options o = opts(0.5, 3600.0, 0.0, 500.0);
    hgv_trajectory all = {0}, some = {0};
    hgv_sim_result ra = fly(&m, &o, x0, &law, &all);
    o.record_every = 7;
    hgv_sim_result rs = fly(&m, &o, x0, &law, &some);
    assert_int_equal(ra.steps, rs.steps);
    assert_int_equal(some.n, ra.steps / 7 + 1 + (ra.steps % 7 != 0));
    for (int i = 0; i < HGV_NP; i++) {
        assert_true(ra.peak[i] == rs.peak[i]);
        double mx = -INFINITY;
        for (int k = 0; k < all.n; k++)
            mx = fmax(mx, all.s[k].path[i]);
        assert_true(mx == ra.peak[i]);
    }
    assert_true(some.s[1].t == all.s[7].t && some.s[1].x[HGV_X_H] == all.s[7].x[HGV_X_H]);
    assert_true(some.s[some.n - 1].t == ra.final.t && ra.final.t == rs.final.t);
    assert_int_equal(all.n, ra.steps + 1);
    /* the recorded path quantities are the model's at the sample */
    double xdot[HGV_NX], path[HGV_NP], u[HGV_NU] = {0.2, 0.0};
    hgv_dynamics_eval_d(&m, all.s[100].x, u, xdot, path);
    for (int i = 0; i < HGV_NP; i++)
        assert_true(path[i] == all.s[100].path[i]);
    hgv_trajectory_free(&all);
    hgv_trajectory_free(&some);
}

/* Bad options are HGV_ERR_INPUT, a failing law HGV_ERR_EVAL; a start on
 * the floor stops at once with one sample. */
static void test_errors_and_immediate_stop(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const_law law = {0.2, 0.0};
    double x0[HGV_NX] = {80e3, 0.0, 0.0, 6500.0, -2.0 * DEG, 0.0};
    hgv_sim_result r;
    hgv_error err;
    hgv_sim_options o = opts(0.0, 100.0, 0.0, 500.0);
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_const, &law, NULL, &r, &err), HGV_ERR_INPUT);
    o = opts(0.5, 100.0, 0.0, 500.0);
    o.record_every = 0;
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_const, &law, NULL, &r, &err), HGV_ERR_INPUT);
    o.record_every = 1;
    assert_int_equal(hgv_sim_run(&m, &o, x0, NULL, &law, NULL, &r, &err), HGV_ERR_INPUT);
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_fails, NULL, NULL, &r, &err), HGV_ERR_EVAL);
    o.model = HGV_SIM_PAPER; /* the polar is not the paper's constant L/D */
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_const, &law, NULL, &r, &err), HGV_ERR_INPUT);
    o.model = HGV_SIM_3DOF;
    o.min_velocity = 7000.0;
    hgv_trajectory tr = {0};
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_const, &law, &tr, &r, &err), HGV_OK);
    assert_int_equal(r.reason, HGV_STOP_VELOCITY);
    assert_int_equal(r.steps, 0);
    assert_int_equal(tr.n, 1);
    hgv_trajectory_free(&tr);
}

/* A bank command: 0 until 10 s, then 30 deg (a step), or A sin(2 pi t / T)
 * (sine = 1); C_L 0.2. */
typedef struct {
    int sine;
} bank_law;

static int law_bank(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const bank_law *b = ctx;
    (void)m, (void)x;
    u[HGV_U_LIFT] = 0.2;
    u[HGV_U_BANK] = b->sine ? 45.0 * DEG * sin(2.0 * M_PI * t / 360.0) : (t < 10.0 ? 0.0 : 30.0 * DEG);
    return 0;
}

/* Rate limiter (sim.h): a 30 deg bank step at t = 10 s under a 5 deg/s
 * limit ramps at exactly 5 deg/s from the step's first guidance cycle (the
 * law is asked at 10 s, a step boundary of the 0.5 s grid), so the bank is
 * 15 deg at 13 s and reaches 30 deg at 16 s; the peak rate is the limit.
 * Exact up to rounding (1e-12 rad). Unlimited, the same step shows as 30
 * deg over one 0.5 s step: 60 deg/s. */
static void test_rate_limit_ramp(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    bank_law law = {0};
    double x0[HGV_NX] = {60e3, 0.0, 0.0, 5000.0, 0.0, 0.0};
    hgv_sim_result r;
    hgv_error err;
    hgv_trajectory tr = {0};
    hgv_sim_options o = opts(0.5, 20.0, 0.0, 500.0);
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, &tr, &r, &err), HGV_OK);
    hgv_test_close("r.peak_rate[HGV_U_BANK]", r.peak_rate[HGV_U_BANK], 60.0 * DEG, 0.0, 1e-9);
    o.rate_max[HGV_U_BANK] = 5.0 * DEG;
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, &tr, &r, &err), HGV_OK);
    hgv_test_close("r.peak_rate[HGV_U_BANK]", r.peak_rate[HGV_U_BANK], 5.0 * DEG, 0.0, 1e-12);
    hgv_test_close("r.peak_rate[HGV_U_LIFT]", r.peak_rate[HGV_U_LIFT], 0.0, 0.0, 0.0); /* unlimited, and constant */
    for (int k = 0; k < tr.n; k++) {
        double t = tr.s[k].t, want = t <= 10.0 ? 0.0 : t >= 16.0 ? 30.0 * DEG : 5.0 * DEG * (t - 10.0);
        hgv_test_close("tr.s[k].u[HGV_U_BANK]", tr.s[k].u[HGV_U_BANK], want, 0.0, 1e-12);
    }
    o.model = HGV_SIM_PAPER; /* only the 3-DOF simulator flies rate limits */
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, NULL, &r, &err), HGV_ERR_INPUT);
    o.model = HGV_SIM_3DOF;
    o.rate_max[HGV_U_BANK] = -1.0;
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, NULL, &r, &err), HGV_ERR_INPUT);
    hgv_trajectory_free(&tr);
}

/* Peak rate of a sine bank A sin(w t): A w = 45 deg 2 pi / 360 s = 0.785
 * deg/s at t = 0; the first step's difference quotient A sin(w dt) / dt is
 * low by (w dt)^2 / 6 = 1.27e-5 relative at dt = 0.5 s: tolerance 2e-5
 * relative. A limit above it changes nothing. */
static void test_peak_rate_sine(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    bank_law law = {1};
    double x0[HGV_NX] = {60e3, 0.0, 0.0, 5000.0, 0.0, 0.0}, want = 45.0 * DEG * 2.0 * M_PI / 360.0;
    hgv_sim_result r, rl;
    hgv_error err;
    hgv_sim_options o = opts(0.5, 200.0, 0.0, 500.0);
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, NULL, &r, &err), HGV_OK);
    hgv_test_close("r.peak_rate[HGV_U_BANK]", r.peak_rate[HGV_U_BANK], want, 0.0, 2e-5 * want);
    o.rate_max[HGV_U_BANK] = 2.0 * want;
    assert_int_equal(hgv_sim_run(&m, &o, x0, law_bank, &law, NULL, &rl, &err), HGV_OK);
    hgv_test_close("rl.peak_rate[HGV_U_BANK]", rl.peak_rate[HGV_U_BANK], r.peak_rate[HGV_U_BANK], 0.0, 1e-5 * want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rk4_fourth_order),       cmocka_unit_test(test_energy_vacuum),
        cmocka_unit_test(test_circular_orbit),         cmocka_unit_test(test_sigma_zero_great_circle),
        cmocka_unit_test(test_event_landing),          cmocka_unit_test(test_time_limit_exact),
        cmocka_unit_test(test_record_every_and_peaks), cmocka_unit_test(test_errors_and_immediate_stop),
        cmocka_unit_test(test_rate_limit_ramp),        cmocka_unit_test(test_peak_rate_sine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
