/* Paper mode against values derived independently of the simulator code:
 *  1. a second implementation of the paper's simulator, written here from
 *     design.md's printed equations only (see ref_* below for how it
 *     differs from src/paper.c), for the six laws and sensitivity cases;
 *  2. the Allen-Eggers closed form for the paper's ballistic case with
 *     gravity and curvature switched off;
 *  3. structural properties of the printed equations: the glide law freezes
 *     gamma, sigma = 0 leaves phi at 0, the loop's record/test/step order. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "sim/paper.h"

#define DEG (M_PI / 180.0)

/* ---- the problem, as problems/paper-reference.ini states it ---------------- */
static void paper_problem(hgv_problem *p)
{
    memset(p, 0, sizeof *p);
    hgv_model *m = &p->model;
    m->planet.radius = 6.371e6;
    m->planet.gravity = HGV_GRAVITY_CONSTANT;
    m->planet.g_const = 9.806;
    m->atmosphere.kind = HGV_ATMOSPHERE_EXPONENTIAL;
    m->atmosphere.rho0 = 1.225;
    m->atmosphere.scale_height = 7500.0;
    m->vehicle.mass = 1500.0;
    m->vehicle.area = 4.0;
    m->vehicle.aero.kind = HGV_AERO_CONSTANT_LD;
    m->vehicle.aero.lift_to_drag = 2.5;
    m->vehicle.heating.kind = HGV_HEATING_SUTTON_GRAVES;
    m->vehicle.heating.k = 1.83e-4;
    m->vehicle.heating.nose_radius = 0.5;
    m->vehicle.heating.density_exponent = 0.5;
    m->vehicle.heating.velocity_exponent = 3.0;
    m->vehicle.heating.nose_radius_exponent = 0.5;
    p->lift_min = 0.0;
    p->lift_max = 0.5;
    p->bank_min = -90.0 * DEG;
    p->bank_max = 90.0 * DEG;
    p->x0[HGV_X_H] = 80e3;
    p->x0[HGV_X_V] = 6500.0;
    p->x0[HGV_X_GAMMA] = -2.0 * DEG;
    p->sim_model = HGV_SIM_PAPER;
    p->sim_step = 0.5;
    p->sim_max_time = 1800.0;
    p->sim_min_altitude = 0.0;
    p->sim_min_velocity = 500.0;
    p->limit[HGV_P_HEAT] = p->limit[HGV_P_QBAR] = p->limit[HGV_P_LOAD] = INFINITY;
}

/* ---- 1. the independent reference ------------------------------------------
 * Written from design.md's bullet list alone, not from src/paper.c: literal
 * constants instead of the model layer, density as 1.225 exp(-h/H) with h
 * in metres (the library multiplies h by -1/H), V^3 as V*V*V (the library
 * uses its jet pow), the control computed inside the derivative from a
 * switch on the law, RK4 as a loop over a Butcher tableau, and the paper's
 * own outer loop "while t <= 1800: record, test, step, t += dt". Only
 * rounding can separate the two. */
typedef struct {
    double v, gam, h, th, ph; /* m/s, rad, km, rad, rad */
} pstate;

typedef enum { R_BALLISTIC, R_GLIDE, R_SKIP, R_BANK_CONST, R_BANK_SINE, R_BANK_STEP } ref_law;

typedef struct {
    ref_law law;
    double ld, rn, H; /* L/D, nose radius [m], scale height [m] */
} ref_case;

typedef struct {
    double t, h, v, down, cross, qmax;
} ref_result;

static double clip01(double c)
{
    return c < 0.0 ? 0.0 : c > 0.5 ? 0.5 : c;
}

static double ref_rho(const ref_case *c, double h_km)
{
    return fmax(1.225 * exp(-(h_km * 1000.0) / c->H), 1e-12);
}

static void ref_control(const ref_case *c, double t, pstate s, double *cl, double *sig)
{
    double r = 6.371e6 + s.h * 1000.0, q = 0.5 * ref_rho(c, s.h) * s.v * s.v;
    double glide = clip01(1500.0 * (9.806 - s.v * s.v / r) * cos(s.gam) / (q * 4.0));
    *cl = 0.0, *sig = 0.0;
    switch (c->law) {
    case R_BALLISTIC:
        break;
    case R_GLIDE:
        *cl = glide;
        break;
    case R_SKIP:
        *cl = clip01(0.35 * sin(2.0 * M_PI * t / 400.0));
        break;
    case R_BANK_CONST:
        *cl = glide, *sig = 30.0 * DEG;
        break;
    case R_BANK_SINE:
        *cl = glide, *sig = 45.0 * DEG * sin(2.0 * M_PI * t / 360.0);
        break;
    case R_BANK_STEP:
        *cl = glide, *sig = (t < 600.0 ? -50.0 : t < 1200.0 ? 30.0 : -20.0) * DEG;
        break;
    }
}

static pstate ref_deriv(const ref_case *c, double t, pstate s)
{
    double cl, sig;
    ref_control(c, t, s, &cl, &sig);
    double r = 6.371e6 + s.h * 1000.0, q = 0.5 * ref_rho(c, s.h) * s.v * s.v;
    double L = q * 4.0 * cl, D = q * 4.0 * (cl > 0 ? cl / c->ld : 0.1);
    pstate d;
    d.v = -D / 1500.0 - 9.806 * sin(s.gam);
    d.gam = L * cos(sig) / (1500.0 * s.v) - (9.806 / s.v - s.v / r) * cos(s.gam);
    d.h = s.v * sin(s.gam) / 1000.0;
    d.th = s.v * cos(s.gam) / r;
    d.ph = L * sin(sig) / (1500.0 * s.v * cos(s.gam) + 1e-12);
    return d;
}

static pstate axpy(pstate y, double a, pstate k)
{
    pstate z = {y.v + a * k.v, y.gam + a * k.gam, y.h + a * k.h, y.th + a * k.th, y.ph + a * k.ph};
    return z;
}

static pstate ref_rk4(const ref_case *c, double t, pstate y, double dt)
{
    static const double ca[4] = {0.0, 0.5, 0.5, 1.0}, w[4] = {1.0, 2.0, 2.0, 1.0};
    pstate k = {0, 0, 0, 0, 0}, sum = {0, 0, 0, 0, 0};
    for (int i = 0; i < 4; i++) {
        k = ref_deriv(c, t + ca[i] * dt, i ? axpy(y, ca[i] * dt, k) : y);
        sum = axpy(sum, w[i], k);
    }
    return axpy(y, dt / 6.0, sum);
}

static ref_result ref_fly(const ref_case *c)
{
    pstate s = {6500.0, -2.0 * DEG, 80.0, 0.0, 0.0};
    ref_result out = {0, 0, 0, 0, 0, 0};
    double t = 0.0;
    while (t <= 1800.0) {
        double q = 1.83e-4 * sqrt(ref_rho(c, s.h) / c->rn) * s.v * s.v * s.v;
        if (q > out.qmax) out.qmax = q;
        out.t = t, out.h = s.h * 1000.0, out.v = s.v, out.down = 6.371e6 * s.th, out.cross = 6.371e6 * s.ph;
        if (s.h <= 0.0 || s.v <= 500.0) break;
        s = ref_rk4(c, t, s, 0.5);
        t += 0.5;
    }
    return out;
}

/* ---- the library's run of the same case ------------------------------------ */
static const char *const law_name[] = {"ballistic",     "glide",     "skip",
                                       "bank-constant", "bank-sine", "bank-step"};

static hgv_sim_result lib_fly(const ref_case *c, hgv_model *m_out)
{
    hgv_problem p;
    paper_problem(&p);
    p.ncases = 1;
    hgv_case *cs = &p.cases[0];
    snprintf(cs->name, sizeof cs->name, "t");
    snprintf(cs->law, sizeof cs->law, "%s", law_name[c->law]);
    cs->lift_to_drag = c->ld, cs->nose_radius = c->rn, cs->scale_height = c->H;
    hgv_model m;
    hgv_error err;
    assert_int_equal(hgv_problem_case_model(&p, 0, &m, &err), HGV_OK);
    hgv_sim_options o = hgv_problem_sim_options(&p);
    hgv_sim_result r;
    const hgv_law *law = hgv_law_find(cs->law);
    assert_non_null(law);
    assert_int_equal(hgv_sim_run(&m, &o, p.x0, law->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, NULL, &r, &err), HGV_OK);
    if (m_out) *m_out = m;
    return r;
}

/* |a - b| <= tol max(|b|, floor): relative, with an absolute floor for
 * quantities that are (near) zero, e.g. the cross-range of unbanked laws. */
static int close_to(double a, double b, double tol, double floor)
{
    return fabs(a - b) <= tol * fmax(fabs(b), floor);
}

/* Six laws at baseline and the +-20 % sensitivity cases of glide, skip and
 * bank-constant. The final sample time must agree exactly (same step
 * count); the rest to 1e-9 relative (1e-9 of 1 km for cross-range). The
 * codes differ only in rounding (~1e-16 per operation, ~1e2 operations
 * per step over 3600 steps, summed: 4e-11; 1e-9 allows a factor 25 of
 * growth along the trajectory), while
 * any difference in a printed formula or constant moves these figures by
 * 1e-6 or more. */
static void test_against_independent_reference(void **state)
{
    (void)state;
    const ref_case cases[] = {
        {R_BALLISTIC, 2.5, 0.5, 7500},  {R_GLIDE, 2.5, 0.5, 7500},      {R_SKIP, 2.5, 0.5, 7500},
        {R_BANK_CONST, 2.5, 0.5, 7500}, {R_BANK_SINE, 2.5, 0.5, 7500},  {R_BANK_STEP, 2.5, 0.5, 7500},
        {R_GLIDE, 3.0, 0.5, 7500},      {R_GLIDE, 2.0, 0.5, 7500},      {R_GLIDE, 2.5, 0.6, 7500},
        {R_GLIDE, 2.5, 0.4, 7500},      {R_GLIDE, 2.5, 0.5, 9000},      {R_GLIDE, 2.5, 0.5, 6000},
        {R_SKIP, 3.0, 0.5, 7500},       {R_SKIP, 2.0, 0.5, 7500},       {R_SKIP, 2.5, 0.6, 7500},
        {R_SKIP, 2.5, 0.4, 7500},       {R_SKIP, 2.5, 0.5, 9000},       {R_SKIP, 2.5, 0.5, 6000},
        {R_BANK_CONST, 3.0, 0.5, 7500}, {R_BANK_CONST, 2.0, 0.5, 7500}, {R_BANK_CONST, 2.5, 0.6, 7500},
        {R_BANK_CONST, 2.5, 0.4, 7500}, {R_BANK_CONST, 2.5, 0.5, 9000}, {R_BANK_CONST, 2.5, 0.5, 6000},
    };
    double worst = 0.0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ref_result ref = ref_fly(&cases[i]);
        hgv_model m;
        hgv_sim_result r = lib_fly(&cases[i], &m);
        double down, cross;
        hgv_sim_range(&m, HGV_SIM_PAPER, (double[HGV_NX]){80e3, 0, 0, 6500, -2 * DEG, 0}, r.final.x, &down,
                      &cross);
        assert_true(r.final.t == ref.t);
        assert_true(close_to(r.final.x[HGV_X_H], ref.h, 1e-9, 1.0));
        assert_true(close_to(r.final.x[HGV_X_V], ref.v, 1e-9, 1.0));
        assert_true(close_to(down, ref.down, 1e-9, 1e3));
        assert_true(close_to(cross, ref.cross, 1e-9, 1e3));
        assert_true(close_to(r.peak[HGV_P_HEAT], ref.qmax, 1e-9, 1.0));
        worst = fmax(worst, fabs(down - ref.down) / fabs(ref.down));
        worst = fmax(worst, fabs(r.peak[HGV_P_HEAT] - ref.qmax) / ref.qmax);
        worst = fmax(worst, fabs(r.final.x[HGV_X_V] - ref.v) / ref.v);
    }
    print_message("worst relative difference to the independent reference: %.2e\n", worst);
}

/* ---- 2. Allen-Eggers ---------------------------------------------------------
 * The paper's ballistic case has C_L = 0, hence L = 0 and the quirk's
 * D = q S 0.1. With g = 0 and R = 1e15 m (no gravity, flat planet) gamma
 * stays at gamma0 (its rate V cos(gamma)/r ~ 7e-12 rad/s moves it < 1e-9
 * rad in the flight) and dV/dh = -rho V C_D S / (2 m sin gamma0)
 * integrates to the closed form
 *   V(h) = V0 exp( C_D S rho0 H (e^(-h/H) - e^(-h0/H)) / (2 m sin gamma0) ).
 * Entry at 80 km, 6500 m/s, gamma0 = -10 deg, to the 500 m/s floor. RK4's
 * error at 0.5 s against the deceleration time scale (~5 s at peak) is
 * (0.5 / 5)^4 / 180 = 6e-7 over a flight spent at peak deceleration, a
 * few seconds of it in fact: 1e-7, while a drag constant off by 1e-6 or
 * a dropped factor misses by more. */
static void test_ballistic_allen_eggers(void **state)
{
    (void)state;
    hgv_problem p;
    paper_problem(&p);
    p.model.planet.g_const = 0.0;
    p.model.planet.radius = 1e15;
    p.x0[HGV_X_GAMMA] = -10.0 * DEG;
    hgv_sim_options o = hgv_problem_sim_options(&p);
    hgv_trajectory tr = {0};
    hgv_sim_result r;
    hgv_error err;
    assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find("ballistic")->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, &tr, &r, &err),
                     HGV_OK);
    assert_int_equal(r.reason, HGV_STOP_VELOCITY);
    double sg = sin(-10.0 * DEG), c = 0.1 * 4.0 * 1.225 * 7500.0 / (2.0 * 1500.0 * sg), worst = 0.0;
    for (int i = 0; i < tr.n; i++) {
        double h = tr.s[i].x[HGV_X_H];
        double v = 6500.0 * exp(c * (exp(-h / 7500.0) - exp(-80e3 / 7500.0)));
        worst = fmax(worst, fabs(tr.s[i].x[HGV_X_V] / v - 1.0));
        assert_true(fabs(tr.s[i].x[HGV_X_GAMMA] + 10.0 * DEG) < 1e-9);
    }
    print_message("Allen-Eggers worst relative speed error: %.2e over %d samples\n", worst, tr.n);
    assert_true(worst < 1e-7);
    hgv_trajectory_free(&tr);
}

/* ---- 3. structure of the printed model ---------------------------------- */

/* The glide law sets L/m = (g - V^2/r) cos gamma, which makes the printed
 * dgamma/dt exactly zero: wherever C_L is inside (0, 0.5) gamma is frozen
 * (to rounding, 1e-13 rad per step) -- the law is unstabilised and dives at
 * a constant angle. sigma = 0 also leaves phi at exactly 0. */
static void test_glide_freezes_gamma(void **state)
{
    (void)state;
    hgv_problem p;
    paper_problem(&p);
    hgv_sim_options o = hgv_problem_sim_options(&p);
    hgv_trajectory tr = {0};
    hgv_sim_result r;
    hgv_error err;
    assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find("glide")->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, &tr, &r, &err), HGV_OK);
    int frozen = 0;
    for (int i = 1; i < tr.n; i++) {
        double c0 = tr.s[i - 1].u[HGV_U_LIFT], c1 = tr.s[i].u[HGV_U_LIFT];
        if (c0 > 0.0 && c0 < 0.5 && c1 > 0.0 && c1 < 0.5) {
            assert_true(fabs(tr.s[i].x[HGV_X_GAMMA] - tr.s[i - 1].x[HGV_X_GAMMA]) < 1e-13);
            frozen++;
        }
        assert_true(tr.s[i].x[HGV_X_PHI] == 0.0);
    }
    assert_true(frozen > 100); /* most of the flight is the frozen dive */
    assert_int_equal(r.reason, HGV_STOP_ALTITUDE);
    hgv_trajectory_free(&tr);
}

/* The loop: samples at t = n dt exactly; every sample but the last is
 * above both floors and before 1800 s (else the loop would have stopped
 * there); the last is at or below a floor, or at 1800 s; state in metres,
 * heading 0; downrange R theta and cross-range R phi. Also the time
 * limit and the density floor max(rho, 1e-12). */
static void test_loop_structure(void **state)
{
    (void)state;
    hgv_problem p;
    paper_problem(&p);
    hgv_sim_options o = hgv_problem_sim_options(&p);
    hgv_trajectory tr = {0};
    hgv_sim_result r;
    hgv_error err;
    for (const char *const *l = law_name; l < law_name + 6; l++) {
        assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find(*l)->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, &tr, &r, &err), HGV_OK);
        assert_int_equal(tr.n, r.steps + 1);
        for (int i = 0; i < tr.n; i++) {
            const hgv_sample *s = &tr.s[i];
            assert_true(s->t == 0.5 * i);
            assert_true(s->x[HGV_X_PSI] == 0.0);
            if (i + 1 < tr.n) assert_true(s->x[HGV_X_H] > 0.0 && s->x[HGV_X_V] > 500.0 && s->t < 1800.0);
        }
        const hgv_sample *f = &tr.s[tr.n - 1];
        assert_true(f->x[HGV_X_H] <= 0.0 || f->x[HGV_X_V] <= 500.0 || f->t == 1800.0);
        double down, cross;
        hgv_sim_range(&p.model, HGV_SIM_PAPER, p.x0, f->x, &down, &cross);
        assert_true(down == 6.371e6 * f->x[HGV_X_THETA] && cross == 6.371e6 * f->x[HGV_X_PHI]);
    }
    /* a flight that outlasts 1800 s ends on the time limit, at exactly 1800 s
     * after 3600 steps (the damped glide keeps flying in the paper's model) */
    assert_int_equal(hgv_sim_run(&p.model, &o, p.x0, hgv_law_find("glide-damped")->fn, (hgv_law_context[]){hgv_problem_law_context(&p)}, &tr, &r, &err),
                     HGV_OK);
    assert_int_equal(r.reason, HGV_STOP_TIME);
    assert_true(r.final.t == 1800.0 && tr.s[tr.n - 1].t == 1800.0);
    assert_int_equal(r.steps, 3600);
    assert_int_equal(tr.n, 3601);
    assert_true(hgv_paper_density(&p.model.atmosphere, 300e3) == 1e-12); /* 1.225 e^-40 = 5e-18 -> floor */
    assert_true(fabs(hgv_paper_density(&p.model.atmosphere, 30e3) / (1.225 * exp(-4.0)) - 1.0) <
                1e-14); /* rounding */
    hgv_trajectory_free(&tr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_independent_reference),
        cmocka_unit_test(test_ballistic_allen_eggers),
        cmocka_unit_test(test_glide_freezes_gamma),
        cmocka_unit_test(test_loop_structure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
