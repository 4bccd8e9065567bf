/* Hand values where the code's own derivation was the only check:
 *  - the 3-DOF right-hand side (design.md) with lift, bank, flight-path
 *    angle, heading and latitude all non-zero, against the rates of the
 *    same flight written in an inertial Cartesian frame (position and
 *    velocity, gravity -mu p / r^3, drag along -v, lift normal to v rotated
 *    by the bank) and mapped to (h, theta, phi, V, gamma, psi);
 *  - the mesh error estimate (mesh.h) on data whose collocation residual
 *    has a closed form. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "hgv_a1_fixture.h"
#include "hgvopt/hgvopt.h"
#include "hgvopt/mesh.h"
#include "test_helpers.h"

/* ---- the 3-DOF right-hand side ------------------------------------------------ */

typedef struct {
    double p[3], v[3];
} cart;

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Local east, north, up at longitude th, latitude ph. */
static void enu(double th, double ph, double e[3], double n[3], double u[3])
{
    e[0] = -sin(th), e[1] = cos(th), e[2] = 0.0;
    n[0] = -sin(ph) * cos(th), n[1] = -sin(ph) * sin(th), n[2] = cos(ph);
    u[0] = cos(ph) * cos(th), u[1] = cos(ph) * sin(th), u[2] = sin(ph);
}

/* (h, theta, phi, V, gamma, psi) of a Cartesian state over a sphere of radius R. */
static void to_state(const cart *c, double R, double x[HGV_NX])
{
    double r = sqrt(dot(c->p, c->p)), e[3], n[3], u[3];
    double th = atan2(c->p[1], c->p[0]), ph = asin(c->p[2] / r);
    enu(th, ph, e, n, u);
    double V = sqrt(dot(c->v, c->v));
    x[HGV_X_H] = r - R, x[HGV_X_THETA] = th, x[HGV_X_PHI] = ph, x[HGV_X_V] = V;
    x[HGV_X_GAMMA] = asin(dot(c->v, u) / V);
    x[HGV_X_PSI] = atan2(dot(c->v, n), dot(c->v, e));
}

/* The Cartesian state of x, and its acceleration a [m/s^2] under gravity,
 * drag and lift for controls (C_L, sigma) of the HGV-A1 fixture. Lift at
 * sigma = 0 lies in the vertical plane of v, up: l0 = -sin g (cos psi E +
 * sin psi N) + cos g U; positive bank tilts it toward n = -sin psi E +
 * cos psi N, the left of the track (psi grows toward north). */
static void to_cart(const hgv_model *m, const double x[HGV_NX], const double uc[HGV_NU], cart *c, double a[3])
{
    double R = m->planet.radius, r = R + x[HGV_X_H], e[3], n[3], up[3];
    double g = x[HGV_X_GAMMA], s = x[HGV_X_PSI], V = x[HGV_X_V], sig = uc[HGV_U_BANK], cl = uc[HGV_U_LIFT];
    enu(x[HGV_X_THETA], x[HGV_X_PHI], e, n, up);
    double rho = m->atmosphere.rho0 * exp(-x[HGV_X_H] / m->atmosphere.scale_height);
    double q = 0.5 * rho * V * V, cd = m->vehicle.aero.cd0 + m->vehicle.aero.k * cl * cl;
    double lm = q * m->vehicle.area * cl / m->vehicle.mass, dm = q * m->vehicle.area * cd / m->vehicle.mass;
    for (int i = 0; i < 3; i++) {
        double vhat = cos(g) * cos(s) * e[i] + cos(g) * sin(s) * n[i] + sin(g) * up[i];
        double l0 = -sin(g) * (cos(s) * e[i] + sin(s) * n[i]) + cos(g) * up[i];
        double side = -sin(s) * e[i] + cos(s) * n[i];
        c->p[i] = r * up[i];
        c->v[i] = V * vhat;
        a[i] = -m->planet.mu / (r * r) * up[i] - dm * vhat + lm * (cos(sig) * l0 + sin(sig) * side);
    }
}

/* d/dt of to_state along (p' = v, v' = a): a fourth-order central
 * difference over +-0.1 s and +-0.2 s. Truncation eps^4 / 30 |F'''''|, with
 * |F'''''| ~ |a|^5 / V^4 for the speed (~1e-5 m/s^6 at 60 m/s^2, 3 km/s):
 * ~1e-11 m/s^2; rounding ~1e-16 r / (V eps) ~ 1e-12 of each rate. */
static void cartesian_rates(const hgv_model *m, const double x[HGV_NX], const double u[HGV_NU],
                            double rate[HGV_NX])
{
    cart c0, c;
    double a[3], y[4][HGV_NX];
    const double eps = 0.1, off[4] = {-2, -1, 1, 2};
    to_cart(m, x, u, &c0, a);
    for (int k = 0; k < 4; k++) {
        for (int i = 0; i < 3; i++)
            c.p[i] = c0.p[i] + off[k] * eps * c0.v[i], c.v[i] = c0.v[i] + off[k] * eps * a[i];
        to_state(&c, m->planet.radius, y[k]);
    }
    for (int i = 0; i < HGV_NX; i++)
        rate[i] = (8.0 * (y[2][i] - y[1][i]) - (y[3][i] - y[0][i])) / (12.0 * eps);
}

/* A descending, banked, turning glide off the equator: every term of every
 * equation non-zero. Each rate against the Cartesian one to 1e-8 of its
 * size (the difference stencil's error is ~1e-11, above). */
static void test_rhs_against_cartesian(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const double xs[2][HGV_NX] = {{50e3, 0.3, 0.4, 5000.0, -0.05, 0.7}, {35e3, -1.2, -0.6, 3000.0, 0.08, 2.5}};
    const double us[2][HGV_NU] = {{0.3, 0.6}, {0.45, -1.1}};
    for (int c = 0; c < 2; c++) {
        double want[HGV_NX], got[HGV_NX], path[HGV_NP];
        cartesian_rates(&m, xs[c], us[c], want);
        hgv_dynamics_eval_d(&m, xs[c], us[c], got, path);
        hgv_jet xj[HGV_NX], uj[HGV_NU], fj[HGV_NX], pj[HGV_NP];
        for (int i = 0; i < HGV_NX; i++) xj[i] = hgv_jet_const(xs[c][i]);
        for (int i = 0; i < HGV_NU; i++) uj[i] = hgv_jet_const(us[c][i]);
        hgv_dynamics_eval(&m, xj, uj, fj, pj);
        static const char *name[HGV_NX] = {"dh/dt", "dtheta/dt", "dphi/dt", "dV/dt", "dgamma/dt", "dpsi/dt"};
        for (int i = 0; i < HGV_NX; i++) {
            print_message("  case %d %-10s %.12e  cartesian %.12e\n", c, name[i], got[i], want[i]);
            hgv_test_close(name[i], got[i], want[i], 1e-8, 0);
            assert_true(fj[i].v == got[i]); /* the jet path is the value path (model_eqs.h) */
        }
        /* path quantities (design.md): Sutton-Graves, q-bar, sqrt(L^2 + D^2) / (m g0) */
        double V = xs[c][HGV_X_V], cl = us[c][HGV_U_LIFT];
        double rho = 1.225 * exp(-xs[c][HGV_X_H] / 7500.0), q = 0.5 * rho * V * V;
        double L = q * 4.0 * cl, D = q * 4.0 * (0.05 + 0.8 * cl * cl);
        hgv_test_close("heat flux", path[HGV_P_HEAT], 1.83e-4 * sqrt(rho / 0.5) * V * V * V, 1e-13, 0);
        hgv_test_close("q-bar", path[HGV_P_QBAR], q, 1e-13, 0);
        hgv_test_close("load factor", path[HGV_P_LOAD], hypot(L, D) / (1500.0 * 9.80665), 1e-13, 0);
        for (int i = 0; i < HGV_NP; i++) assert_true(pj[i].v == path[i]);
    }
}

/* ---- the mesh error estimate ------------------------------------------------------ */

/* x_i' = u_i, i = 0, 1: the Hermite-Simpson residual is closed-form. With
 * x~ the cubic Hermite through (x_a, u_a), (x_b, u_b) on an interval of
 * length h and u~ the quadratic through u_a, u_m, u_b at sigma = 0, 1/2, 1:
 *   eps(sigma) = x~' - u~ = sigma (1 - sigma) [6 (x_b - x_a)/h - u_a - 4 u_m - u_b]
 * (the sigma^2 - sigma coefficients of H10' - w_0 and H11' - w_2 are both
 * -1), one-signed, so
 *   int |eps| dt = h/6 |6 dx/h - u_a - 4 u_m - u_b| = |dx - h (u_a + 4 u_m + u_b)/6|,
 * the Simpson defect; the composite Simpson rule integrates the quadratic
 * exactly. eta_k = max_i of that / (1 + w_i), w_i = max_points |x_i|. */
static int lin_dynamics(void *ctx, const hgv_jet *x, const hgv_jet *u, hgv_jet *f, hgv_jet *path, hgv_jet *lag)
{
    (void)ctx, (void)x, (void)path, (void)lag;
    f[0] = u[0], f[1] = u[1];
    return 0;
}

/* x' = x: the trapezoidal residual is closed-form too (below). */
static int exp_dynamics(void *ctx, const hgv_jet *x, const hgv_jet *u, hgv_jet *f, hgv_jet *path, hgv_jet *lag)
{
    (void)ctx, (void)u, (void)path, (void)lag;
    f[0] = x[0];
    return 0;
}

static void result_of(hgv_colloc_result *r, hgv_method m, int nx, int nu, int N, int P, double tf, double *tau,
                      double *t, int *node, double *x, double *u)
{
    memset(r, 0, sizeof *r);
    r->method = m, r->nx = nx, r->nu = nu, r->intervals = N, r->npoints = P, r->tf = tf;
    r->tau = tau, r->t = t, r->is_node = node, r->x = x, r->u = u;
    for (int p = 0; p < P; p++) t[p] = tf * tau[p], node[p] = m == HGV_METHOD_TRAPEZOIDAL || p % 2 == 0;
}

/* Two unequal Hermite-Simpson intervals (h = 1 and 1.5), two states; the
 * largest |x_1| (4.0) sits at a midpoint. Hand values (x_i at the points,
 * u_i at the points):
 *   interval 0: state 0  1 - 1 (0.2 + 4.4 + 0.5)/6 = 0.15,          / (1 + 1.9)
 *               state 1  0.3 - 1 (0.1 + 1.6 + 0.3)/6 = -1/30,       / (1 + 4.0)
 *   interval 1: state 0  0.9 - 1.5 (0.5 + 2.4 + 0.9)/6 = -0.05,     / (1 + 1.9)
 *               state 1  0.7 - 1.5 (0.3 + 0.8 + 0.1)/6 = 0.4,       / (1 + 4.0)
 * eta = {0.15 / 2.9, 0.4 / 5}, worst interval 1. The same data with the
 * midpoint control replaced by the mean of its nodes (HS-mean) gives
 * u_m = (u_a + u_b)/2. Checked to 1e-13: Simpson is exact here. */
static void test_estimate_hermite_simpson(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_ocp_init(&o, 2, 2, 0, 0);
    o.dynamics = lin_dynamics;
    double tau[5] = {0.0, 0.2, 0.4, 0.7, 1.0}, t[5];
    int node[5];
    double x[10] = {0.0, 2.0, 0.5, 2.1, 1.0, 2.3, 1.4, 4.0, 1.9, 3.0};
    double u[10] = {0.2, 0.1, 1.1, 0.4, 0.5, 0.3, 0.6, 0.2, 0.9, 0.1};
    hgv_colloc_result r;
    result_of(&r, HGV_METHOD_HERMITE_SIMPSON, 2, 2, 2, 5, 2.5, tau, t, node, x, u);
    double eta[2];
    int worst = -1;
    hgv_error err;
    if (hgv_mesh_estimate(&o, &r, eta, &worst, &err)) fail_msg("%s", err.message);
    hgv_test_close("eta_0", eta[0], 0.15 / 2.9, 1e-13, 0);
    hgv_test_close("eta_1", eta[1], 0.4 / 5.0, 1e-13, 0);
    assert_int_equal(worst, 1);

    for (int k = 0; k < 2; k++) /* HS-mean: u_m = mean */
        for (int i = 0; i < 2; i++) u[(2 * k + 1) * 2 + i] = 0.5 * (u[2 * k * 2 + i] + u[(2 * k + 2) * 2 + i]);
    r.method = HGV_METHOD_HERMITE_SIMPSON_MEAN;
    if (hgv_mesh_estimate(&o, &r, eta, &worst, &err)) fail_msg("%s", err.message);
    /* interval 0: 1 - (0.2 + 2 (0.7) + 0.5)/6 = 0.65, 0.3 - (0.1 + 2 (0.4) + 0.3)/6 = 0.1;
     * interval 1: 0.9 - 1.5 (0.5 + 2 (1.4) + 0.9)/6 = -0.15, 0.7 - 1.5 (0.3 + 2 (0.4) + 0.1)/6 = 0.4 */
    hgv_test_close("mean eta_0", eta[0], 0.65 / 2.9, 1e-13, 0);
    hgv_test_close("mean eta_1", eta[1], 0.4 / 5.0, 1e-13, 0);
}

/* Trapezoidal, x' = x, one interval of h = 0.5 from x_a = 1 to the
 * trapezoidal solution x_b = (1 + h/2)/(1 - h/2) = 5/3. The quadratic
 * interpolant x~ = x_a + h (x_a s + d s^2 / 2), d = x_b - x_a, has
 *   eps = x~' - x~ = s (d - h x_a) - h d s^2 / 2 = (h d / 2)(s - s^2)
 * (as d - h x_a = h d / 2 on the trapezoidal solution), so
 *   int |eps| dt = h^2 d / 12,  eta = h^2 d / (12 (1 + x_b)) = 1/192. */
static void test_estimate_trapezoidal(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_ocp_init(&o, 1, 1, 0, 0);
    o.dynamics = exp_dynamics;
    double tau[2] = {0.0, 1.0}, t[2], x[2] = {1.0, 5.0 / 3.0}, u[2] = {0.0, 0.0};
    int node[2];
    hgv_colloc_result r;
    result_of(&r, HGV_METHOD_TRAPEZOIDAL, 1, 1, 1, 2, 0.5, tau, t, node, x, u);
    double eta;
    hgv_error err;
    if (hgv_mesh_estimate(&o, &r, &eta, NULL, &err)) fail_msg("%s", err.message);
    hgv_test_close("eta", eta, 1.0 / 192.0, 1e-13, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rhs_against_cartesian),
        cmocka_unit_test(test_estimate_hermite_simpson),
        cmocka_unit_test(test_estimate_trapezoidal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
