/* The rotating Earth ([planet] rotation_rate): the Earth-fixed 3-DOF
 * equations against an independent flight in an inertial Cartesian frame,
 * their jets against finite differences, and the key. */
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

#define DEG (M_PI / 180.0)
#define OMEGA_EARTH 7.292115e-5 /* [rad/s] */
#define CL 0.3
#define BANK(t) (0.4 * sin((t) / 150.0))

static int law(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    (void)ctx, (void)m, (void)x;
    u[HGV_U_LIFT] = CL;
    u[HGV_U_BANK] = BANK(t);
    return 0;
}

/* ---- the inertial flight ------------------------------------------------------ */

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1], c[1] = a[2] * b[0] - a[0] * b[2], c[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm(const double a[3]) { return sqrt(dot(a, a)); }

/* y = (position, velocity) in the inertial frame that coincides with the
 * Earth-fixed one at t = 0 (z = polar axis). Gravity -g(r) r/|r|; drag
 * against and lift normal to the air-relative velocity v - w x r, the lift
 * in the vertical plane at zero bank and rolled by the bank toward the
 * left (positive bank turns an eastbound vehicle north). */
static void inertial_rhs(const hgv_model *m, double t, const double y[6], double f[6])
{
    const double w[3] = {0, 0, m->planet.rotation_rate};
    double wr[3], va[3], up[3], l0[3], side[3];
    cross(w, y, wr);
    for (int i = 0; i < 3; i++) va[i] = y[3 + i] - wr[i];
    double r = norm(y), v = norm(va), h = r - m->planet.radius;
    for (int i = 0; i < 3; i++) up[i] = y[i] / r, va[i] /= v;
    double c = dot(up, va);
    for (int i = 0; i < 3; i++) l0[i] = up[i] - c * va[i];
    double l0n = norm(l0);
    for (int i = 0; i < 3; i++) l0[i] /= l0n;
    cross(l0, va, side);
    double rho = hgv_atmosphere_density(&m->atmosphere, hgv_jet_const(h)).v;
    double g = hgv_gravity_accel(&m->planet, hgv_jet_const(r)).v;
    hgv_jet cl, cd;
    hgv_aero_coefficients(&m->vehicle.aero, hgv_jet_const(CL), hgv_jet_const(0.0), &cl, &cd);
    double q = 0.5 * rho * v * v * m->vehicle.area / m->vehicle.mass, s = sin(BANK(t)), co = cos(BANK(t));
    for (int i = 0; i < 3; i++) {
        f[i] = y[3 + i];
        f[3 + i] = -g * up[i] - q * cd.v * va[i] + q * cl.v * (co * l0[i] + s * side[i]);
    }
}

/* Earth-fixed state x -> Earth-fixed Cartesian position p and velocity v. */
static void to_cartesian(const hgv_model *m, const double x[HGV_NX], double p[3], double v[3])
{
    double r = m->planet.radius + x[HGV_X_H], th = x[HGV_X_THETA], ph = x[HGV_X_PHI];
    double up[3] = {cos(ph) * cos(th), cos(ph) * sin(th), sin(ph)};
    double east[3] = {-sin(th), cos(th), 0.0}, north[3] = {-sin(ph) * cos(th), -sin(ph) * sin(th), cos(ph)};
    double V = x[HGV_X_V], g = x[HGV_X_GAMMA], s = x[HGV_X_PSI];
    for (int i = 0; i < 3; i++) {
        p[i] = r * up[i];
        v[i] = V * (sin(g) * up[i] + cos(g) * (cos(s) * east[i] + sin(s) * north[i]));
    }
}

/* Fly x0 for tf seconds inertially (RK4, step dt) and return the Earth-fixed
 * position and Earth-relative velocity at tf. */
static void fly_inertial(const hgv_model *m, const double x0[HGV_NX], double tf, double dt, double p[3],
                         double v[3])
{
    double y[6], k[4][6], tmp[6], pe[3], ve[3], wr[3];
    const double w[3] = {0, 0, m->planet.rotation_rate};
    to_cartesian(m, x0, pe, ve);
    cross(w, pe, wr);
    for (int i = 0; i < 3; i++) y[i] = pe[i], y[3 + i] = ve[i] + wr[i]; /* inertial v = v_rel + w x r */
    long n = lround(tf / dt);
    for (long s = 0; s < n; s++) {
        double t = s * dt;
        inertial_rhs(m, t, y, k[0]);
        for (int i = 0; i < 6; i++) tmp[i] = y[i] + 0.5 * dt * k[0][i];
        inertial_rhs(m, t + 0.5 * dt, tmp, k[1]);
        for (int i = 0; i < 6; i++) tmp[i] = y[i] + 0.5 * dt * k[1][i];
        inertial_rhs(m, t + 0.5 * dt, tmp, k[2]);
        for (int i = 0; i < 6; i++) tmp[i] = y[i] + dt * k[2][i];
        inertial_rhs(m, t + dt, tmp, k[3]);
        for (int i = 0; i < 6; i++) y[i] += dt / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
    double a = -m->planet.rotation_rate * tf, ca = cos(a), sa = sin(a); /* inertial -> Earth-fixed */
    cross(w, y, wr);
    double vr[3] = {y[3] - wr[0], y[4] - wr[1], y[5] - wr[2]};
    p[0] = ca * y[0] - sa * y[1], p[1] = sa * y[0] + ca * y[1], p[2] = y[2];
    v[0] = ca * vr[0] - sa * vr[1], v[1] = sa * vr[0] + ca * vr[1], v[2] = vr[2];
}

/* Earth-fixed result of the simulator (the shared 3-DOF equations). */
static void fly_earth_fixed(const hgv_model *m, const double x0[HGV_NX], double tf, double dt, double p[3],
                            double v[3])
{
    hgv_sim_options o = {HGV_SIM_3DOF, dt, tf, -1e9, 0.0, 1, {0.0, 0.0}, {NAN, NAN}, 0};
    hgv_sim_result res;
    hgv_error err;
    assert_int_equal(hgv_sim_run(m, &o, x0, law, NULL, NULL, &res, &err), HGV_OK);
    assert_int_equal(res.reason, HGV_STOP_TIME);
    to_cartesian(m, res.final.x, p, v);
}

static double rel_diff(const double a[3], const double b[3])
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return norm(d) / norm(b);
}

/* Same flight, two formulations: the Earth-fixed equations (with the
 * Coriolis and centripetal terms) and Newton's law in inertial Cartesian
 * coordinates. RK4 at 0.02 s over 900 s leaves each with a truncation error
 * ~1e-12 relative (error ~ dt^4), far below the 1e-8 asked, while a wrong
 * or missing rotation term moves the end point by > 1e-4 relative
 * (checked: the same comparison against the non-rotating flight fails). */
static void test_against_inertial(void **state)
{
    (void)state;
    static const double start[][3] = {/* latitude, heading [deg], rotation factor */
                                      {0, 0, 1},   {0, 180, 1},  {45, 90, 1}, {45, 0, 1},
                                      {30, 225, 1}, {-60, 30, 1}, {45, 0, 20}};
    for (size_t c = 0; c < sizeof start / sizeof start[0]; c++) {
        hgv_model m = hgv_a1();
        m.planet.rotation_rate = OMEGA_EARTH * start[c][2];
        double x0[HGV_NX] = {0};
        x0[HGV_X_H] = 80e3, x0[HGV_X_V] = 6500.0, x0[HGV_X_GAMMA] = -2.0 * DEG;
        x0[HGV_X_PHI] = start[c][0] * DEG, x0[HGV_X_PSI] = start[c][1] * DEG, x0[HGV_X_THETA] = 0.3;
        double pe[3], ve[3], pi[3], vi[3], p0[3], v0[3];
        fly_earth_fixed(&m, x0, 900.0, 0.02, pe, ve);
        fly_inertial(&m, x0, 900.0, 0.02, pi, vi);
        print_message("  lat %+3.0f heading %3.0f w x%g: position %.2e, velocity %.2e relative\n", start[c][0],
                      start[c][1], start[c][2], rel_diff(pe, pi), rel_diff(ve, vi));
        assert_true(rel_diff(pe, pi) < 1e-8);
        assert_true(rel_diff(ve, vi) < 1e-8);
        hgv_model still = m;
        still.planet.rotation_rate = 0.0;
        fly_earth_fixed(&still, x0, 900.0, 0.02, p0, v0);
        assert_true(rel_diff(p0, pi) > 1e-4); /* the terms matter: the comparison has teeth */
    }
}

/* ---- derivatives ------------------------------------------------------------- */

/* Gradients and Hessians of the rotating dynamics and path quantities in
 * the 8 inputs (states and controls, scaled to O(1)) against central
 * differences of values (step 1e-4: truncation ~1e-9, rounding ~1e-12
 * relative; 1e-6 for gradients, 1e-5 for the difference-of-differences
 * Hessian). */
static void eval_y(const hgv_model *m, const double *y, const double *s, double out[HGV_NX + HGV_NP])
{
    double x[HGV_NX], u[HGV_NU];
    for (int i = 0; i < HGV_NX; i++) x[i] = y[i] * s[i];
    for (int i = 0; i < HGV_NU; i++) u[i] = y[HGV_NX + i] * s[HGV_NX + i];
    hgv_dynamics_eval_d(m, x, u, out, out + HGV_NX);
}

static void test_derivatives(void **state)
{
    (void)state;
    enum { N = HGV_NX + HGV_NU, NO = HGV_NX + HGV_NP };
    hgv_model m = hgv_a1();
    m.planet.rotation_rate = OMEGA_EARTH;
    static const double pts[][N] = {
        /* h, theta, phi, V, gamma, psi, C_L, bank */
        {50e3, 0.3, 45 * DEG, 5000.0, -3 * DEG, 30 * DEG, 0.3, 20 * DEG},
        {70e3, -1.0, -30 * DEG, 6500.0, 2 * DEG, 200 * DEG, 0.1, -50 * DEG},
    };
    const double d = 1e-4;
    for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double s[N], y[N];
        for (int i = 0; i < N; i++) s[i] = fabs(pts[k][i]) > 0 ? pts[k][i] : 1.0, y[i] = 1.0;
        hgv_jet x[HGV_NX], u[HGV_NU], f[HGV_NX], path[HGV_NP];
        for (int i = 0; i < HGV_NX; i++) x[i] = hgv_jet_var_scaled(1.0, s[i], i, N);
        for (int i = 0; i < HGV_NU; i++) u[i] = hgv_jet_var_scaled(1.0, s[HGV_NX + i], HGV_NX + i, N);
        hgv_dynamics_eval(&m, x, u, f, path);
        for (int o = 0; o < NO; o++) {
            const hgv_jet *jo = o < HGV_NX ? &f[o] : &path[o - HGV_NX];
            double size = fabs(jo->v);
            for (int a = 0; a < N; a++) size = fmax(size, fabs(jo->g[a]));
            for (int a = 0; a < N; a++) {
                double yp[N], ym[N], fp[NO], fm[NO];
                memcpy(yp, y, sizeof y), memcpy(ym, y, sizeof y);
                yp[a] += d, ym[a] -= d;
                eval_y(&m, yp, s, fp), eval_y(&m, ym, s, fm);
                assert_true(fabs(jo->g[a] - (fp[o] - fm[o]) / (2 * d)) < 1e-6 * size);
                for (int b = 0; b <= a; b++) {
                    double q[4][NO], yy[N];
                    for (int c = 0; c < 4; c++) {
                        memcpy(yy, y, sizeof y);
                        yy[a] += c < 2 ? d : -d;
                        yy[b] += c % 2 ? -d : d;
                        eval_y(&m, yy, s, q[c]);
                    }
                    double hfd = (q[0][o] - q[1][o] - q[2][o] + q[3][o]) / (4 * d * d);
                    assert_true(fabs(hgv_jet_hess(jo, a, b) - hfd) < 1e-5 * size);
                }
            }
        }
    }
}

/* ---- the key ----------------------------------------------------------------- */

static void test_key(void **state)
{
    (void)state;
    static const char base[] =
        "[problem]\nname = r\n[vehicle]\nmass = 1500 kg\narea = 4 m2\nnose_radius = 0.5 m\n"
        "aero = constant-ld\nlift_to_drag = 2.5\nlift_max = 0.5\n"
        "[initial]\naltitude = 80 km\nvelocity = 6500 m/s\nflight_path_angle = -2 deg\n";
    char text[1024];
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_non_null(p);
    assert_int_equal(hgv_problem_parse(base, "r.ini", p, &err), HGV_OK);
    assert_true(p->model.planet.rotation_rate == 0.0);
    snprintf(text, sizeof text, "%s[planet]\nrotation_rate = 7.292115e-5 rad/s\n", base);
    assert_int_equal(hgv_problem_parse(text, "r.ini", p, &err), HGV_OK);
    assert_true(p->model.planet.rotation_rate == 7.292115e-5);
    snprintf(text, sizeof text, "%s[planet]\nrotation_rate = 15 deg/s\n", base);
    assert_int_equal(hgv_problem_parse(text, "r.ini", p, &err), HGV_OK);
    assert_true(fabs(p->model.planet.rotation_rate - 15 * DEG) < 1e-16);
    snprintf(text, sizeof text, "%s[planet]\nrotation_rate = 1 km\n", base);
    assert_int_equal(hgv_problem_parse(text, "r.ini", p, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "planet.rotation_rate");
    snprintf(text, sizeof text, "%s[simulate]\nmodel = paper\n[planet]\nrotation_rate = 7.292115e-5 rad/s\n",
             base);
    assert_int_equal(hgv_problem_parse(text, "r.ini", p, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "planet.rotation_rate");
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_inertial),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
