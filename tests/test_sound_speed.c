/* The USSA76 speed of sound (the Mach number of the tabulated aerodynamics):
 * its temperature T_s = a^2 / (gamma R) is C^2 across every corner of the
 * piecewise-linear standard temperature T (layer bases, 86 km, upper-table
 * rows) and across the edges of the rounded bands, equals T outside the
 * bands, and stays within 3/16 w |dL| (+ |dT|/2 at 86 km) of T inside. The
 * slope jumps dL and the 86 km step dT are measured here on T itself. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "hgvopt/dynamics.h"
#include "model/ussa76.h"

#define GAMMA_R (1.4 * 287.053)
#define R0 6356766.0 /* r0 of the geopotential altitude [m] */
#define W 3000.0     /* the documented half-width of the rounding [m] */
#define EPS 1e-3     /* [m] either side of a point checked for continuity */

static const hgv_atmosphere std76 = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};

typedef struct {
    double v, d1, d2;
} val2;

/* Value and derivatives of a jet in one variable; a constant jet (n = 0,
 * e.g. the isothermal atmosphere beyond the table) has none stored. */
static val2 of_jet(hgv_jet t)
{
    if (t.n == 0) return (val2){t.v, 0.0, 0.0};
    return (val2){t.v, t.g[0], hgv_jet_hess(&t, 0, 0)};
}

/* The rounded temperature and its first two derivatives in h. */
static val2 t_smooth(double h)
{
    hgv_jet a = hgv_atmosphere_sound_speed(&std76, hgv_jet_var(h, 0, 1));
    return of_jet(hgv_jet_scale(hgv_jet_sq(a), 1.0 / GAMMA_R));
}

static val2 t_raw(double h)
{
    hgv_jet t, p, rho;
    hgv_ussa76_eval(hgv_jet_var(h, 0, 1), &t, &p, &rho);
    return of_jet(t);
}

static double h_of_z(double z) { return R0 * z / (R0 - z); }

/* A corner at geometric altitude h0, rounded over [lo, hi]; dl the slope jump
 * in the rounding variable, dt the step. */
typedef struct {
    double h0, lo, hi, dl, dt;
} corner;

static int corners(corner *c)
{
    int nl, nu, k = 0;
    const double *l = hgv_ussa76_layers(&nl), *r = hgv_ussa76_upper_rows(&nu);
    for (int b = 1; b <= nl; b++) { /* layer bases, then 86 km: rounded in Z */
        double z0 = b < nl ? l[4 * b] : R0 * 86000.0 / (R0 + 86000.0);
        double h0 = b < nl ? h_of_z(z0) : 86000.0, dzdh = pow(R0 / (R0 + h0), 2);
        val2 below = t_raw(h0 - 1e-6), above = t_raw(h0 + 1e-6);
        c[k++] = (corner){h0, h_of_z(z0 - W), h_of_z(z0 + W), (above.d1 - below.d1) / dzdh,
                          b < nl ? 0.0 : above.v - below.v};
    }
    for (int i = 1; i < nu; i++) { /* upper-table rows: rounded in h */
        double h0 = r[3 * i];
        c[k++] = (corner){h0, h0 - W, h0 + W, t_raw(h0 + 1e-6).d1 - t_raw(h0 - 1e-6).d1, 0.0};
    }
    return k;
}

/* Value, slope and curvature continuous at h (Taylor from below). */
static void continuous(double h, const corner *c)
{
    val2 a = t_smooth(h - EPS), b = t_smooth(h + EPS);
    double curv = 0.75 * fabs(c->dl) / W + fabs(c->dt) / (W * W); /* the rounding's T'' scale */
    assert_true(fabs(b.v - (a.v + 2 * EPS * a.d1 + 2 * EPS * EPS * a.d2)) < 1e-9);
    assert_true(fabs(b.d1 - (a.d1 + 2 * EPS * a.d2)) < 1e-6 * fabs(c->dl) + 1e-12);
    assert_true(fabs(b.d2 - a.d2) < 1e-4 * curv + 1e-15);
}

/* C^2 at every former kink (a kink of slope jump dL would fail the slope
 * check by a factor 1e6) and at both band edges. */
static void test_c2(void **state)
{
    (void)state;
    corner c[32];
    int n = corners(c);
    assert_int_equal(n, 7 + 10);
    for (int i = 0; i < n; i++) {
        assert_true(fabs(c[i].dl) > 1e-6 || fabs(c[i].dt) > 1e-3); /* a real corner */
        continuous(c[i].h0, &c[i]);
        continuous(c[i].lo, &c[i]);
        continuous(c[i].hi, &c[i]);
    }
}

/* Within the bound inside each band, equal to T outside, 0 .. 1000 km. */
static void test_bound(void **state)
{
    (void)state;
    corner c[32];
    int n = corners(c);
    double worst = 0.0;
    for (double h = -1000.0; h <= 1.002e6; h += 1.0) {
        double bound = 0.0;
        for (int i = 0; i < n; i++)
            if (h > c[i].lo && h < c[i].hi) bound += 3.0 / 16.0 * W * fabs(c[i].dl) + 0.5 * fabs(c[i].dt);
        double d = fabs(t_smooth(h).v - t_raw(h).v);
        assert_true(d <= bound * (1.0 + 1e-6) + 1e-11);
        if (d > worst) worst = d;
    }
    assert_true(worst < 4.23); /* the documented largest difference, 4.22 K at 110 km */
    /* sea level: the standard's 340.294 m/s */
    assert_true(fabs(hgv_atmosphere_sound_speed(&std76, hgv_jet_const(0.0)).v - 340.294) < 0.01);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_c2), cmocka_unit_test(test_bound)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
