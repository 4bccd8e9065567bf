/* The guidance laws against hand computations from their formulas
 * (design.md and laws.c's comments), with the constants written out here
 * rather than taken from the model layer. Values must agree to rounding:
 * 1e-12 relative unless a comment says otherwise. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "hgv_a1_fixture.h"

#define DEG (M_PI / 180.0)
#define MU 3.986004418e14
#define REL(a, b) (fabs((a) - (b)) / fabs(b))

/* HGV-A1 in the 3-DOF model, C_L in [0, 0.5], bank in [-90, 90] deg. */
static void a1_problem(hgv_problem *p)
{
    memset(p, 0, sizeof *p);
    p->model = hgv_a1();
    p->lift_min = 0.0;
    p->lift_max = 0.5;
    p->bank_min = -90.0 * DEG;
    p->bank_max = 90.0 * DEG;
    p->sim_model = HGV_SIM_3DOF;
    p->x0[HGV_X_H] = 80e3;
    p->x0[HGV_X_V] = 6500.0;
    p->x0[HGV_X_GAMMA] = -2.0 * DEG;
    p->sim_step = 0.5;
    p->sim_max_time = 3600.0;
    p->sim_min_altitude = 0.0;
    p->sim_min_velocity = 500.0;
}

static void eval(const char *name, hgv_problem *p, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const hgv_law *l = hgv_law_find(name);
    assert_non_null(l);
    assert_int_equal(l->fn((hgv_law_context[]){hgv_problem_law_context(p)}, &p->model, t, x, u), 0);
}

/* Hand formula: C_L,eq = m (g - V^2/r) cos(gamma) / (q S) with g = mu/r^2,
 * r = R + h, q = rho0 e^(-h/H) V^2 / 2 (HGV-A1, 3-DOF model). */
static double hand_cl_eq(double h, double v, double gam)
{
    double r = 6371e3 + h, g = MU / (r * r), q = 0.5 * 1.225 * exp(-h / 7500.0) * v * v;
    return 1500.0 * (g - v * v / r) * cos(gam) / (q * 4.0);
}

/* At h = 50 km, V = 5000 m/s, gamma = -1 deg: C_L,eq = 0.111 (unclipped). */
static const double X_MID[HGV_NX] = {50e3, 0.1, 0.05, 5000.0, -1.0 * DEG, 0.2};

static void test_ballistic_and_glide(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    double u[HGV_NU];
    eval("ballistic", &p, 123.0, X_MID, u);
    assert_true(u[HGV_U_LIFT] == 0.0 && u[HGV_U_BANK] == 0.0);
    p.lift_min = 0.1; /* the laws clip to the problem's bounds */
    eval("ballistic", &p, 123.0, X_MID, u);
    assert_true(u[HGV_U_LIFT] == 0.1);
    p.lift_min = 0.0;

    double cl = hand_cl_eq(50e3, 5000.0, -1.0 * DEG);
    assert_true(cl > 0.1 && cl < 0.12);
    eval("glide", &p, 123.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], cl) < 1e-12 && u[HGV_U_BANK] == 0.0);

    /* clipped above: at 80 km the equilibrium needs C_L ~ 2 */
    double hi[HGV_NX] = {80e3, 0, 0, 6500.0, -2.0 * DEG, 0};
    assert_true(hand_cl_eq(80e3, 6500.0, -2.0 * DEG) > 0.5);
    eval("glide", &p, 0.0, hi, u);
    assert_true(u[HGV_U_LIFT] == 0.5);
    /* clipped below: above circular speed g - V^2/r < 0 */
    double fast[HGV_NX] = {50e3, 0, 0, 8000.0, 0.0, 0};
    assert_true(hand_cl_eq(50e3, 8000.0, 0.0) < 0.0);
    eval("glide", &p, 0.0, fast, u);
    assert_true(u[HGV_U_LIFT] == 0.0);
}

/* skip: C_L = clip(0.35 sin(2 pi t / 400 s), 0, 0.5). */
static void test_skip(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    double u[HGV_NU];
    eval("skip", &p, 50.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], 0.35 * sqrt(0.5)) < 1e-12); /* sin(pi/4) */
    eval("skip", &p, 100.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], 0.35) < 1e-12);
    eval("skip", &p, 300.0, X_MID, u); /* sin(3 pi / 2) = -1: clipped to 0 */
    assert_true(u[HGV_U_LIFT] == 0.0 && u[HGV_U_BANK] == 0.0);
}

/* Bank profiles over the glide law's C_L (not divided by cos sigma). */
static void test_bank_profiles(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    double u[HGV_NU], cl = hand_cl_eq(50e3, 5000.0, -1.0 * DEG);
    eval("bank-constant", &p, 123.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], cl) < 1e-12 && REL(u[HGV_U_BANK], 30.0 * DEG) < 1e-15);
    eval("bank-sine", &p, 123.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], cl) < 1e-12);
    assert_true(REL(u[HGV_U_BANK], 45.0 * DEG * sin(2.0 * M_PI * 123.0 / 360.0)) < 1e-12);
    eval("bank-sine", &p, 270.0, X_MID, u); /* sin(3 pi / 2) = -1 */
    assert_true(REL(u[HGV_U_BANK], -45.0 * DEG) < 1e-12);
    const double ts[] = {0.0, 599.9, 600.0, 1199.9, 1200.0, 1700.0};
    const double bank[] = {-50.0, -50.0, 30.0, 30.0, -20.0, -20.0};
    for (int i = 0; i < 6; i++) {
        eval("bank-step", &p, ts[i], X_MID, u);
        assert_true(REL(u[HGV_U_BANK], bank[i] * DEG) < 1e-15);
        assert_true(REL(u[HGV_U_LIFT], cl) < 1e-12);
    }
    /* bank bounds clip */
    p.bank_min = -40.0 * DEG;
    p.bank_max = 20.0 * DEG;
    eval("bank-constant", &p, 0.0, X_MID, u);
    assert_true(u[HGV_U_BANK] == 20.0 * DEG);
    eval("bank-step", &p, 0.0, X_MID, u);
    assert_true(u[HGV_U_BANK] == -40.0 * DEG);
}

/* glide-damped: C_L = C_L,eq - k (gamma - gamma_ref), k = 0.05 m V/(q S),
 * gamma_ref = -2 g H / (E V^2), E = C_L,eq / (0.05 + 0.8 C_L,eq^2). With C_L
 * inside its bounds the 3-DOF dgamma/dt is then exactly -0.05 (gamma -
 * gamma_ref) 1/s (1e-10 relative: dgamma/dt is a difference of two
 * accelerations ~20x larger, so rounding is amplified ~20x). */
static void test_glide_damped(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    double h = 50e3, v = 5000.0, gam = -1.0 * DEG;
    double r = 6371e3 + h, g = MU / (r * r), q = 0.5 * 1.225 * exp(-h / 7500.0) * v * v;
    double cl_eq = hand_cl_eq(h, v, gam), e = cl_eq / (0.05 + 0.8 * cl_eq * cl_eq);
    double gamma_ref = -2.0 * g * 7500.0 / (e * v * v), k = 0.05 * 1500.0 * v / (q * 4.0);
    double cl = cl_eq - k * (gam - gamma_ref);
    assert_true(cl > cl_eq && cl < 0.5); /* below gamma_ref: more lift, unclipped */
    double u[HGV_NU];
    eval("glide-damped", &p, 123.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], cl) < 1e-12 && u[HGV_U_BANK] == 0.0);
    double xdot[HGV_NX];
    hgv_dynamics_eval_d(&p.model, X_MID, u, xdot, NULL);
    assert_true(REL(xdot[HGV_X_GAMMA], -0.05 * (gam - gamma_ref)) < 1e-10);
}

/* Paper mode: the law sees the paper's floored density max(rho, 1e-12).
 * At 250 km rho0 e^(-h/H) = 4e-15, so q = 1e-12 V^2 / 2; with the bound
 * lifted the glide C_L is the hand value with that q and g = 9.806. */
static void test_paper_density_floor(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    p.sim_model = HGV_SIM_PAPER;
    p.model.vehicle.aero.kind = HGV_AERO_CONSTANT_LD;
    p.model.vehicle.aero.lift_to_drag = 2.5;
    p.model.planet.gravity = HGV_GRAVITY_CONSTANT;
    p.model.planet.g_const = 9.806;
    p.lift_max = 1e12;
    double x[HGV_NX] = {250e3, 0, 0, 6000.0, -1.0 * DEG, 0}, u[HGV_NU];
    double r = 6371e3 + 250e3, q = 0.5 * 1e-12 * 6000.0 * 6000.0;
    eval("glide", &p, 0.0, x, u);
    assert_true(REL(u[HGV_U_LIFT], 1500.0 * (9.806 - 6000.0 * 6000.0 / r) * cos(-1.0 * DEG) / (q * 4.0)) <
                1e-12);
}

/* Angle-of-attack aero (Betts' Shuttle): the law's C_L becomes alpha by
 * inverting C_L = -0.20704 + 0.029244 alpha_deg (linear: exact to rounding). */
static void test_alpha_inversion(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    p.model.vehicle.aero.kind = HGV_AERO_SHUTTLE;
    p.lift_min = -90.0 * DEG;
    p.lift_max = 90.0 * DEG;
    double u[HGV_NU], cl = hand_cl_eq(50e3, 5000.0, -1.0 * DEG);
    eval("glide", &p, 0.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], (cl + 0.20704) / 0.029244 * DEG) < 1e-12);
    eval("ballistic", &p, 0.0, X_MID, u);
    assert_true(REL(u[HGV_U_LIFT], 0.20704 / 0.029244 * DEG) < 1e-12);
}

/* The table: seven laws by name, each found, NULL for an unknown name, and
 * a NULL context refused. */
static void test_table(void **state)
{
    (void)state;
    const char *names[] = {"ballistic",     "glide",     "glide-damped", "skip",
                           "bank-constant", "bank-sine", "bank-step"};
    int n = 0;
    for (const hgv_law *l = hgv_law_table(); l->name; l++, n++) {
        assert_ptr_equal(hgv_law_find(l->name), l);
        assert_true(l->description && strlen(l->description) > 10);
    }
    assert_int_equal(n, 7);
    for (int i = 0; i < 7; i++)
        assert_non_null(hgv_law_find(names[i]));
    assert_null(hgv_law_find("glide-undamped"));
    assert_null(hgv_law_find(NULL));
    double u[HGV_NU];
    hgv_problem p;
    a1_problem(&p);
    assert_int_not_equal(hgv_law_find("glide")->fn(NULL, &p.model, 0.0, X_MID, u), 0);
}

/* glide-damped flies a stable glide in the 3-DOF HGV-A1 model from the
 * paper's entry state: after the pull-out (t >= 300 s) and down to
 * 2500 m/s, C_L stays inside (0, 0.5), altitude falls monotonically (no
 * phugoid, no skip) and gamma stays within 10 % of the hand-computed
 * quasi-equilibrium angle gamma_ref = -2 g H / (E V^2) (E taken at the flown
 * C_L). The deviation that remains is the first-order lag of the 20 s loop
 * behind a gamma_ref that steepens as V falls, tau d ln(gamma_ref)/dt ~
 * tau 2 |dV/dt| / V = 2 tau g / (E V) (dV/dt = -g / E in the glide): at
 * most 7 % at 2500 m/s with E >= 2.2 (C_L < 0.5); 10 % leaves room for the
 * change of E. The unstabilised glide law,
 * by contrast, freezes gamma and ends within 400 s. */
static void test_glide_damped_is_stable(void **state)
{
    (void)state;
    hgv_problem p;
    a1_problem(&p);
    hgv_sim_options o = hgv_problem_sim_options(&p);
    hgv_trajectory tr = {0};
    hgv_sim_result r;
    hgv_error err;
    assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find("glide-damped")->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, &tr, &r, &err),
                     HGV_OK);
    assert_true(r.final.t > 1500.0);
    int n = 0;
    double worst = 0.0;
    for (int i = 1; i < tr.n; i++) {
        const hgv_sample *s = &tr.s[i];
        if (s->t < 300.0 || s->x[HGV_X_V] < 2500.0) continue;
        double rr = 6371e3 + s->x[HGV_X_H], v = s->x[HGV_X_V], cl = s->u[HGV_U_LIFT];
        double gref = -2.0 * (MU / (rr * rr)) * 7500.0 / (cl / (0.05 + 0.8 * cl * cl) * v * v);
        assert_true(cl > 0.0 && cl < 0.5);
        assert_true(s->x[HGV_X_H] < tr.s[i - 1].x[HGV_X_H]);
        worst = fmax(worst, fabs(s->x[HGV_X_GAMMA] / gref - 1.0));
        n++;
    }
    print_message("glide-damped: worst |gamma / gamma_ref - 1| = %.4f over %d samples\n", worst, n);
    assert_true(n > 1500);
    assert_true(worst < 0.10);
    assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find("glide")->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, NULL, &r, &err), HGV_OK);
    assert_true(r.final.t < 500.0);
    hgv_trajectory_free(&tr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ballistic_and_glide),
        cmocka_unit_test(test_skip),
        cmocka_unit_test(test_bank_profiles),
        cmocka_unit_test(test_glide_damped),
        cmocka_unit_test(test_paper_density_floor),
        cmocka_unit_test(test_alpha_inversion),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_glide_damped_is_stable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
