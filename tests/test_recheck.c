/* The recheck (recheck.h) against hand values: its normalisation and its
 * decision on both sides of each tolerance, its sentence and the diagnosis.
 *
 * The re-flown path is known in closed form: a circular orbit at h = 100 km
 * over the equator, heading east, gamma = 0, V = sqrt(mu / r), with C_L = 0
 * (so constant-L/D drag C_D = C_L / 2.5 = 0 too). Then dh/dt = dV/dt =
 * dgamma/dt = 0 (V^2/r = g) and dtheta/dt = V / r, which RK4 integrates
 * exactly: theta(tf) = V tf / r. The air is not empty (rho0 e^(-h/H)), so
 * the heat flux k sqrt(rho / R_n) V^3 and q-bar rho V^2 / 2 are non-zero
 * constants along the path. The "collocation" solution is built by hand:
 * one trapezoidal interval whose final state is the exact one moved by a
 * chosen amount, so each relative error is a number known beforehand. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "entry/entry_diagnose.h"
#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

#define R_E 6371e3
#define MU 3.986004418e14
#define H0 100e3
#define TF 100.0
#define RHO0 1.225
#define HSCALE 7500.0
#define K_SG 1.83e-4
#define R_NOSE 0.5

static const char *orbit_ini = "[problem]\nname = orbit\n"
                               "[vehicle]\nmass = 1500 kg\narea = 4 m2\nnose_radius = 0.5 m\n"
                               "aero = constant-ld\nlift_to_drag = 2.5\nlift_min = 0\nlift_max = 0.5\n"
                               "bank_min = -90 deg\nbank_max = 90 deg\n"
                               "[heating]\nmodel = sutton-graves\nk = 1.83e-4\n"
                               "[planet]\nradius = 6371 km\ngravity = inverse-square\nmu = 3.986004418e14 m3/s2\n"
                               "[atmosphere]\nmodel = exponential\ndensity = 1.225 kg/m3\nscale_height = 7500 m\n"
                               "[initial]\naltitude = 100 km\nvelocity = 7800 m/s\nflight_path_angle = 0 deg\n"
                               "heading = 0 deg\nlatitude = 0 deg\nlongitude = 0 deg\n"
                               "[final]\naltitude = 100 km\n"
                               "[solve]\nobjective = max-downrange\nintervals = 2\nfinal_time_max = 1000 s\n"
                               "recheck_step = 1 s\nrecheck_tolerance = 1e-3\nrecheck_path_tolerance = 0.01\n";

static double v_circ(void)
{
    return sqrt(MU / (R_E + H0));
}

/* Sutton-Graves heat flux and q-bar on the orbit [W/m^2], [Pa]. */
static double flux(void)
{
    double rho = RHO0 * exp(-H0 / HSCALE), v = v_circ();
    return K_SG * sqrt(rho / R_NOSE) * v * v * v;
}

static double qbar(void)
{
    double v = v_circ();
    return 0.5 * RHO0 * exp(-H0 / HSCALE) * v * v;
}

static void set(hgv_problem *p, const char *key, double v)
{
    hgv_error err;
    if (hgv_problem_set_number(p, key, v, &err)) fail_msg("%s: %s", key, err.message);
}

static void orbit_problem(hgv_problem *p)
{
    hgv_test_parse(orbit_ini, "orbit.ini", p);
    set(p, "initial.velocity", v_circ());
}

/* One trapezoidal interval from the orbit's start to the exact final state
 * moved by dh, dtheta, dphi, dv. */
typedef struct {
    hgv_colloc_result r;
    double tau[2], t[2], x[2 * HGV_NX], u[2 * HGV_NU];
    int is_node[2];
} hand_result;

static void make_result(hand_result *h, double dh, double dtheta, double dphi, double dv)
{
    memset(h, 0, sizeof *h);
    double v = v_circ();
    double x0[HGV_NX] = {H0, 0.0, 0.0, v, 0.0, 0.0};
    double xf[HGV_NX] = {H0 + dh, v * TF / (R_E + H0) + dtheta, dphi, v + dv, 0.0, 0.0};
    memcpy(h->x, x0, sizeof x0);
    memcpy(h->x + HGV_NX, xf, sizeof xf);
    h->tau[1] = 1.0, h->t[1] = TF, h->is_node[0] = h->is_node[1] = 1;
    h->r.method = HGV_METHOD_TRAPEZOIDAL;
    h->r.nx = HGV_NX, h->r.nu = HGV_NU, h->r.intervals = 1, h->r.npoints = 2;
    h->r.tau = h->tau, h->r.t = h->t, h->r.is_node = h->is_node, h->r.x = h->x, h->r.u = h->u;
    h->r.tf = TF;
}

static hgv_recheck recheck(const hgv_problem *p, const hand_result *h)
{
    hgv_recheck rc;
    hgv_error err;
    if (hgv_recheck_run(p, &h->r, &rc, NULL, &err)) fail_msg("recheck: %s", err.message);
    return rc;
}

static void explain_has(const hgv_problem *p, const hgv_recheck *rc, const char *want)
{
    char buf[512];
    hgv_recheck_explain(p, rc, buf, sizeof buf);
    if (!strstr(buf, want)) fail_msg("'%s' not in '%s'", want, buf);
}

/* Each error below is ~1e-3; RK4 reproduces the orbit to rounding (1e-12
 * of the state), so the relative errors are checked to 1e-9 of themselves. */
#define REL 1e-9

/* The exact final state: every error ~0, passed, no sentence. */
static void test_exact_passes(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    hand_result h;
    make_result(&h, 0, 0, 0, 0);
    hgv_recheck rc = recheck(&p, &h);
    assert_int_equal(rc.reason, HGV_STOP_TIME);
    assert_int_equal(rc.steps, 100); /* tf / step */
    hgv_test_close("final t", rc.final.t, TF, 0, 1e-12);
    assert_true(rc.relative_error < 1e-12);
    hgv_test_close("heat peak", rc.peak[HGV_P_HEAT], flux(), 1e-12, 0);
    hgv_test_close("q-bar peak", rc.peak[HGV_P_QBAR], qbar(), 1e-12, 0);
    assert_true(rc.passed);
    explain_has(&p, &rc, "");
}

/* Altitude: |dh| / max(|h0|, |hf|); hf = h0 + dh gives dh / (h0 + dh).
 * 0.9e-3 passes and 1.1e-3 fails the 1e-3 tolerance (which the path
 * tolerance, 1e-2, would pass). */
static void test_altitude_both_sides(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    const double want[2] = {0.9e-3, 1.1e-3};
    for (int k = 0; k < 2; k++) {
        hand_result h;
        double dh = want[k] * H0 / (1.0 - want[k]); /* dh / (H0 + dh) = want */
        make_result(&h, dh, 0, 0, 0);
        hgv_recheck rc = recheck(&p, &h);
        hgv_test_close("altitude error", rc.altitude_error, -dh, 1e-9, 0);
        hgv_test_close("altitude_rel", rc.altitude_rel, want[k], REL, 0);
        hgv_test_close("relative_error", rc.relative_error, want[k], REL, 0);
        assert_true(rc.position_rel < 1e-12 && rc.velocity_rel < 1e-12);
        assert_int_equal(rc.passed, k == 0);
        if (k) explain_has(&p, &rc, "worst in altitude; tolerance 0.001");
    }
}

/* Speed: a final speed below the entry speed is divided by V0, not Vf. */
static void test_speed_both_sides(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    const double want[2] = {0.9e-3, 1.1e-3};
    for (int k = 0; k < 2; k++) {
        hand_result h;
        double v0 = v_circ();
        make_result(&h, 0, 0, 0, -want[k] * v0);
        hgv_recheck rc = recheck(&p, &h);
        hgv_test_close("velocity error", rc.velocity_error, want[k] * v0, 1e-9, 0);
        hgv_test_close("velocity_rel", rc.velocity_rel, want[k], REL, 0);
        assert_int_equal(rc.passed, k == 0);
        if (k) explain_has(&p, &rc, "worst in speed");
    }
}

/* Position: hypot(d down, d cross) / hypot(down, cross) of the solution,
 * with down = R theta and cross = R phi on the equator (hgv_range_eval).
 * A shift along track of 0.9e-3 / 1.1e-3 of the range, then a cross-track
 * one, where the range includes the cross-range. */
static void test_position(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    double th = v_circ() * TF / (R_E + H0); /* re-flown theta */
    const double want[2] = {0.9e-3, 1.1e-3};
    for (int k = 0; k < 2; k++) {
        hand_result h;
        double d = want[k] * th / (1.0 - want[k]); /* d / (th + d) = want */
        make_result(&h, 0, d, 0, 0);
        hgv_recheck rc = recheck(&p, &h);
        hgv_test_close("downrange error", rc.downrange_error, -R_E * d, 1e-8, 0);
        hgv_test_close("position_rel", rc.position_rel, want[k], REL, 0);
        assert_int_equal(rc.passed, k == 0);
        if (k) explain_has(&p, &rc, "worst in position");
    }
    hand_result h;
    double phi = 0.5 * th;
    make_result(&h, 0, 0, phi, 0);
    hgv_recheck rc = recheck(&p, &h);
    hgv_test_close("crossrange error", rc.crossrange_error, -R_E * phi, 1e-8, 0);
    hgv_test_close("position_rel", rc.position_rel, phi / hypot(th, phi), REL, 0);
    assert_false(rc.passed);
}

/* The largest of the three decides, and the sentence names it. */
static void test_worst_of_three(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    double v0 = v_circ(), th = v0 * TF / (R_E + H0);
    hand_result h;
    /* altitude 2e-3 (dh / (h0 + dh)), speed 3e-3, position 1.5e-3 */
    make_result(&h, 2e-3 * H0 / (1 - 2e-3), 1.5e-3 * th / (1 - 1.5e-3), 0, -3e-3 * v0);
    hgv_recheck rc = recheck(&p, &h);
    hgv_test_close("relative_error", rc.relative_error, 3e-3, REL, 0);
    explain_has(&p, &rc, "worst in speed");
    make_result(&h, 4e-3 * H0 / (1 - 4e-3), 1.5e-3 * th / (1 - 1.5e-3), 0, -3e-3 * v0);
    rc = recheck(&p, &h);
    hgv_test_close("relative_error", rc.relative_error, 4e-3, REL, 0);
    explain_has(&p, &rc, "worst in altitude");
}

/* Path: the violation is peak / limit - 1 with the peak the constant flux;
 * 0.5 % passes and 1.5 % fails the 1 % path tolerance, and the sentence
 * and the diagnosis name the heat flux. */
static void test_path_both_sides(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    const double excess[2] = {0.005, 0.015};
    for (int k = 0; k < 2; k++) {
        set(&p, "limits.heat_flux", flux() / (1.0 + excess[k]));
        hand_result h;
        make_result(&h, 0, 0, 0, 0);
        hgv_recheck rc = recheck(&p, &h);
        hgv_test_close("heat violation", rc.path_violation[HGV_P_HEAT], excess[k], 1e-9, 0);
        hgv_test_close("max violation", rc.max_path_violation, excess[k], 1e-9, 0);
        assert_true(rc.path_violation[HGV_P_QBAR] == 0.0 && rc.path_violation[HGV_P_LOAD] == 0.0);
        assert_int_equal(rc.passed, k == 0);
        if (!k) {
            assert_true(isnan(rc.peak_time[HGV_P_HEAT])); /* located only on a path failure */
            continue;
        }
        assert_true(rc.peak_time[HGV_P_HEAT] >= 0.0 && rc.peak_time[HGV_P_HEAT] <= TF);
        explain_has(&p, &rc, "the re-flown heat flux reaches");
        explain_has(&p, &rc, "by 1.5% (tolerance 1%)");
        hgv_entry_diagnosis d;
        hgv_error err;
        hgv_entry_diagnose_recheck(&p, &rc, &d, &err);
        assert_int_equal(d.stage, HGV_DIAG_RECHECK);
        assert_string_equal(d.constraint, "heat flux");
        hgv_test_close("diagnosis value", d.value, flux(), 1e-12, 0);
    }
}

/* A final-state failure between the two tolerances is diagnosed as the
 * final state, not as a path limit. */
static void test_diagnosis_final_state(void **state)
{
    (void)state;
    hgv_problem p;
    orbit_problem(&p);
    hand_result h;
    double want = 5e-3; /* between 1e-3 and 1e-2 */
    make_result(&h, want * H0 / (1 - want), 0, 0, 0);
    hgv_recheck rc = recheck(&p, &h);
    assert_false(rc.passed);
    hgv_entry_diagnosis d;
    hgv_error err;
    hgv_entry_diagnose_recheck(&p, &rc, &d, &err);
    assert_string_equal(d.constraint, "re-flown final state");
    hgv_test_close("diagnosis value", d.value, want, REL, 0);
    hgv_test_close("diagnosis limit", d.limit, 1e-3, 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_passes),       cmocka_unit_test(test_altitude_both_sides),
        cmocka_unit_test(test_speed_both_sides),   cmocka_unit_test(test_position),
        cmocka_unit_test(test_worst_of_three),     cmocka_unit_test(test_path_both_sides),
        cmocka_unit_test(test_diagnosis_final_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
