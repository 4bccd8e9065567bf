/* General stagnation heating q = k rho^a V^b / R_n^c and the heat load:
 * Sutton-Graves defaults bit for bit, other exponents by hand, jets against
 * central differences, the [heating] keys, and the heat load of a flight
 * and of a solve. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hgv_a1_fixture.h"
#include "hgvopt/hgvopt.h"

#define REL(a, b) (fabs((a) - (b)) / fabs(b))
#define PROBLEMS HGV_SOURCE_DIR "/problems/"

static const double rho_v[][2] = {{5.914238742e-3, 6000.0}, {1.2e-5, 7200.0}, {3.1e-2, 2100.0}};

/* At the default exponents the flux is exactly the Sutton-Graves expression
 * the model always used, k sqrt(rho / R_n) V^3, in the same operations: so
 * results of existing problem files do not change by a bit. */
static void test_defaults_are_sutton_graves(void **state)
{
    (void)state;
    hgv_heating h = {HGV_HEATING_SUTTON_GRAVES, 1.83e-4, 0.5, HGV_HEATING_SG_EXPONENTS};
    for (size_t i = 0; i < sizeof rho_v / sizeof rho_v[0]; i++) {
        double rho = rho_v[i][0], v = rho_v[i][1];
        double q = hgv_heating_flux(&h, hgv_jet_const(rho), hgv_jet_const(v), hgv_jet_const(0.0)).v;
        double expect = sqrt(rho * (1.0 / 0.5)) * pow(v, 3.0) * 1.83e-4;
        assert_true(q == expect);
        hgv_jet qj = hgv_heating_flux(&h, hgv_jet_var(rho, 0, 2), hgv_jet_var(v, 1, 2), hgv_jet_const(0.0));
        assert_true(qj.v == expect); /* the jet path gives the same value */
    }
}

/* Other exponents against pow() by hand; a few roundings apart (1e-14). */
static void test_general_exponents(void **state)
{
    (void)state;
    static const double abc[][3] = {{1.0, 3.15, 1.0}, {0.5, 3.15, 0.5}, {0.5, 3.0, 0.0}, {0.8, 2.5, 0.2}};
    for (size_t j = 0; j < sizeof abc / sizeof abc[0]; j++) {
        hgv_heating h = {HGV_HEATING_SUTTON_GRAVES, 1.7415e-4, 0.3, abc[j][0], abc[j][1], abc[j][2]};
        for (size_t i = 0; i < sizeof rho_v / sizeof rho_v[0]; i++) {
            double rho = rho_v[i][0], v = rho_v[i][1];
            double q = hgv_heating_flux(&h, hgv_jet_const(rho), hgv_jet_const(v), hgv_jet_const(0.0)).v;
            double expect = 1.7415e-4 * pow(rho, abc[j][0]) * pow(v, abc[j][1]) / pow(0.3, abc[j][2]);
            assert_true(REL(q, expect) < 1e-14);
        }
    }
}

/* Gradient and Hessian in (rho, V), scaled to O(1), against central
 * differences of values: step 1e-4 gives truncation ~1e-9 and rounding
 * ~1e-12 relative, so 1e-6 relative to the largest term has margin. */
static double flux_at(const hgv_heating *h, double y0, double y1, const double s[2])
{
    return hgv_heating_flux(h, hgv_jet_const(y0 * s[0]), hgv_jet_const(y1 * s[1]), hgv_jet_const(0.0)).v;
}

static void test_heating_jets(void **state)
{
    (void)state;
    hgv_heating h = {HGV_HEATING_SUTTON_GRAVES, 1.83e-4, 0.4, 1.1, 3.2, 0.7};
    const double d = 1e-4;
    for (size_t i = 0; i < sizeof rho_v / sizeof rho_v[0]; i++) {
        double s[2] = {rho_v[i][0], rho_v[i][1]}, y[2] = {1.0, 1.0};
        hgv_jet q = hgv_heating_flux(&h, hgv_jet_var_scaled(1.0, s[0], 0, 2), hgv_jet_var_scaled(1.0, s[1], 1, 2),
                                     hgv_jet_const(0.0));
        double size = fabs(q.v);
        for (int a = 0; a < 2; a++) {
            double yp[2] = {y[0], y[1]}, ym[2] = {y[0], y[1]};
            yp[a] += d;
            ym[a] -= d;
            double g = (flux_at(&h, yp[0], yp[1], s) - flux_at(&h, ym[0], ym[1], s)) / (2 * d);
            assert_true(fabs(q.g[a] - g) < 1e-6 * size);
            for (int b = 0; b < 2; b++) {
                double ypp[2] = {y[0], y[1]}, ypm[2] = {y[0], y[1]}, ymp[2] = {y[0], y[1]},
                       ymm[2] = {y[0], y[1]};
                ypp[a] += d, ypp[b] += d;
                ypm[a] += d, ypm[b] -= d;
                ymp[a] -= d, ymp[b] += d;
                ymm[a] -= d, ymm[b] -= d;
                double hfd = (flux_at(&h, ypp[0], ypp[1], s) - flux_at(&h, ypm[0], ypm[1], s) -
                              flux_at(&h, ymp[0], ymp[1], s) + flux_at(&h, ymm[0], ymm[1], s)) /
                             (4 * d * d);
                assert_true(fabs(hgv_jet_hess(&q, a, b) - hfd) < 1e-5 * size); /* FD of FD: step^2 noise */
            }
        }
    }
}

/* ---- the keys ------------------------------------------------------------------ */

static const char base[] = "[problem]\nname = h\n[vehicle]\nmass = 1500 kg\narea = 4 m2\nnose_radius = 0.5 m\n"
                           "aero = polar\ncd0 = 0.05\nk = 0.8\nlift_max = 0.5\n"
                           "[initial]\naltitude = 80 km\nvelocity = 6500 m/s\nflight_path_angle = -2 deg\n";

static hgv_status parse(const char *heating, hgv_problem *p, hgv_error *err)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s", base, heating);
    return hgv_problem_parse(text, "h.ini", p, err);
}

static void test_keys(void **state)
{
    (void)state;
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_non_null(p);
    assert_int_equal(parse("", p, &err), HGV_OK);
    const hgv_heating *h = &p->model.vehicle.heating;
    assert_true(h->density_exponent == 0.5 && h->velocity_exponent == 3.0 && h->nose_radius_exponent == 0.5);
    assert_int_equal(parse("[heating]\nk = 1.7415e-4\ndensity_exponent = 0.5\nvelocity_exponent = 3.15\n"
                           "nose_radius_exponent = 0\n",
                           p, &err),
                     HGV_OK);
    assert_true(h->velocity_exponent == 3.15 && h->nose_radius_exponent == 0.0);
    assert_int_equal(parse("[heating]\nvelocity_exponent = 0\n", p, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "heating.velocity_exponent");
    assert_int_equal(parse("[heating]\nnose_radius_exponent = -0.5\n", p, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "heating.nose_radius_exponent");
    free(p);
}

/* The Shuttle formula has no exponents to set. */
static void test_shuttle_rejects_exponents(void **state)
{
    (void)state;
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    char path[512];
    assert_non_null(p);
    snprintf(path, sizeof path, PROBLEMS "shuttle-max-crossrange-heat.ini");
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char text[65536];
    size_t n = fread(text, 1, sizeof text - 200, f);
    fclose(f);
    text[n] = 0;
    char *sec = strstr(text, "[heating]\n");
    assert_non_null(sec);
    memmove(sec + 10 + 23, sec + 10, strlen(sec + 10) + 1);
    memcpy(sec + 10, "velocity_exponent = 3\n\n", 23);
    assert_int_equal(hgv_problem_parse(text, "s.ini", p, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "heating.velocity_exponent");
    assert_non_null(strstr(err.message, "sutton-graves"));
    free(p);
}

/* ---- heat load ------------------------------------------------------------------ */

static int lift_law(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    (void)ctx, (void)m, (void)x;
    u[HGV_U_LIFT] = 0.3;
    u[HGV_U_BANK] = 0.2 * sin(t / 100.0);
    return 0;
}

/* The simulator's heat load against an independent one: q integrated as a
 * seventh state by a plain RK4 at 0.01 s (error ~1e-12). The simulator's
 * trapezoidal rule at 0.5 s errs by ~step^2/12 q''/q ~ 1e-6 relative for a
 * heat pulse of ~100 s; 1e-5 leaves a margin and still catches a missing
 * or doubled step (1e-3). */
static void rhs7(const hgv_model *m, double t, const double y[7], double f[7])
{
    double u[HGV_NU], path[HGV_NP];
    lift_law(NULL, m, t, y, u);
    hgv_dynamics_eval_d(m, y, u, f, path);
    f[6] = path[HGV_P_HEAT];
}

static void test_sim_heat_load(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    double x0[HGV_NX] = {0};
    x0[HGV_X_H] = 80e3, x0[HGV_X_V] = 6500.0, x0[HGV_X_GAMMA] = -2.0 * M_PI / 180.0;
    hgv_sim_options o = {HGV_SIM_3DOF, 0.5, 600.0, -1e9, 0.0, 1, {0.0, 0.0}, {NAN, NAN}, 0};
    hgv_sim_result res;
    hgv_error err;
    assert_int_equal(hgv_sim_run(&m, &o, x0, lift_law, NULL, NULL, &res, &err), HGV_OK);
    assert_int_equal(res.reason, HGV_STOP_TIME);
    double y[7], k1[7], k2[7], k3[7], k4[7], tmp[7], dt = 0.01;
    memcpy(y, x0, sizeof x0);
    y[6] = 0.0;
    for (int s = 0; s < 60000; s++) {
        double t = s * dt;
        rhs7(&m, t, y, k1);
        for (int i = 0; i < 7; i++) tmp[i] = y[i] + 0.5 * dt * k1[i];
        rhs7(&m, t + 0.5 * dt, tmp, k2);
        for (int i = 0; i < 7; i++) tmp[i] = y[i] + 0.5 * dt * k2[i];
        rhs7(&m, t + 0.5 * dt, tmp, k3);
        for (int i = 0; i < 7; i++) tmp[i] = y[i] + dt * k3[i];
        rhs7(&m, t + dt, tmp, k4);
        for (int i = 0; i < 7; i++) y[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    assert_true(y[6] > 1e8);
    assert_true(REL(res.heat_load, y[6]) < 1e-5);
}

/* A solve's heat load (Simpson on the collocation points) against the RK4
 * recheck's (trapezoid at 0.05 s along the re-flown flight): they differ by
 * the recheck's state error, which the recheck bounds at 1e-3 relative;
 * q ~ sqrt(rho) makes an altitude error dh count dh / (2 H) ~ 1e-3 for the
 * ~20 m the recheck allows here, so 2e-3. For min-heat-load the reported
 * heat load is the objective itself (the same Simpson quadrature, 1e-9;
 * unrechecked: HGV-A1's minimum-heat-load dive is not resolved at N = 100). */
static void test_solve_heat_load(void **state)
{
    (void)state;
    static const char *const files[] = {"hgv-a1-max-range.ini"};
    for (int i = 0; i < 1; i++) {
        hgv_problem *p = malloc(sizeof *p);
        hgv_error err;
        char path[512];
        assert_non_null(p);
        snprintf(path, sizeof path, PROBLEMS "%s", files[i]);
        assert_int_equal(hgv_problem_read(path, p, &err), HGV_OK);
        for (int obj = 0; obj < 2; obj++) {
            if (obj) p->objective = HGV_OBJ_MIN_HEAT_LOAD;
            hgv_entry_options o;
            hgv_entry_options_default(p, &o);
            o.recheck = !obj;
            hgv_entry_solution s;
            hgv_status st = hgv_entry_solve(p, &o, &s, &err);
            if (st != HGV_OK) fail_msg("%s: %s", files[i], err.message);
            assert_true(s.heat_load > 0.0);
            if (!obj) assert_true(s.has_recheck && REL(s.heat_load, s.recheck.heat_load) < 2e-3);
            if (obj) assert_true(REL(s.heat_load, s.objective_value) < 1e-9);
            hgv_entry_solution_free(&s);
        }
        free(p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_sutton_graves),
        cmocka_unit_test(test_general_exponents),
        cmocka_unit_test(test_heating_jets),
        cmocka_unit_test(test_keys),
        cmocka_unit_test(test_shuttle_rejects_exponents),
        cmocka_unit_test(test_sim_heat_load),
        cmocka_unit_test(test_solve_heat_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
