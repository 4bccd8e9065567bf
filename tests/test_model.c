/* Model layer against published and hand-computed values. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "hgvopt/dynamics.h"

#define REL(a, b) (fabs((a) - (b)) / fabs(b))

/* US Standard Atmosphere 1976, Table I (geometric altitude): T [K], p [Pa],
 * rho [kg/m^3]. The table prints 5 significant digits, and the standard's own
 * tabulation used the 1976 gas constant: 0.05 % is the rounding of the table
 * plus margin. */
static void test_ussa76_table(void **state)
{
    (void)state;
    static const double tab[][4] = {
        {0.0, 288.150, 101325.0, 1.2250},       {5000.0, 255.676, 54048.0, 0.73643},
        {11000.0, 216.774, 22700.0, 0.36480},   {20000.0, 216.650, 5529.3, 0.088910},
        {32000.0, 228.490, 889.06, 0.013555},   {50000.0, 270.650, 79.779, 1.0269e-3},
        {70000.0, 219.585, 5.2209, 8.2829e-5},  {80000.0, 198.639, 1.0524, 1.8458e-5},
    };
    hgv_atmosphere a = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        double t, p, rho;
        hgv_atmosphere_state(&a, tab[i][0], &t, &p, &rho);
        assert_true(REL(t, tab[i][1]) < 5e-4);
        assert_true(REL(p, tab[i][2]) < 5e-4);
        assert_true(REL(rho, tab[i][3]) < 5e-4);
        assert_true(REL(hgv_atmosphere_density(&a, hgv_jet_const(tab[i][0])).v, tab[i][3]) < 5e-4);
    }
}

/* Above 86 km the model interpolates the standard's own density table; at
 * its knots it must return the tabulated value (4 digits) and be continuous
 * at 86 km, where the layer model hands over (0.3 %: the layer model's
 * molecular-temperature density against the 4-digit table entry). */
static void test_ussa76_upper(void **state)
{
    (void)state;
    hgv_atmosphere a = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};
    assert_true(REL(hgv_atmosphere_density(&a, hgv_jet_const(100000.0)).v, 5.604e-7) < 1e-9);
    assert_true(REL(hgv_atmosphere_density(&a, hgv_jet_const(120000.0)).v, 2.222e-8) < 1e-9);
    double below = hgv_atmosphere_density(&a, hgv_jet_const(85999.0)).v;
    double above = hgv_atmosphere_density(&a, hgv_jet_const(86000.0)).v;
    assert_true(REL(below, above) < 3e-3);
    /* speed of sound at sea level: sqrt(1.4 * 287.053 * 288.15) = 340.294 m/s (USSA76: 340.294) */
    assert_true(fabs(hgv_atmosphere_sound_speed(&a, hgv_jet_const(0.0)).v - 340.294) < 0.01);
}

/* Exponential model: rho0 exp(-h/H) exactly. */
static void test_exponential(void **state)
{
    (void)state;
    hgv_atmosphere a = {HGV_ATMOSPHERE_EXPONENTIAL, 1.225, 7500.0};
    assert_true(REL(hgv_atmosphere_density(&a, hgv_jet_const(40000.0)).v, 1.225 * exp(-40000.0 / 7500.0)) <
                1e-15);
}

/* Sutton-Graves by hand: rho(40 km) = 1.225 e^(-40/7.5) = 5.914239e-3 kg/m^3,
 * V = 6000 m/s, R_n = 0.5 m, k = 1.83e-4:
 * q = 1.83e-4 * sqrt(5.914239e-3 / 0.5) * 6000^3 = 4.299018e6 W/m^2. */
static void test_sutton_graves(void **state)
{
    (void)state;
    hgv_heating h = {HGV_HEATING_SUTTON_GRAVES, 1.83e-4, 0.5, HGV_HEATING_SG_EXPONENTS};
    hgv_jet q = hgv_heating_flux(&h, hgv_jet_const(5.914238742e-3), hgv_jet_const(6000.0), hgv_jet_const(0.0));
    assert_true(REL(q.v, 4.299018e6) < 1e-6); /* hand value printed to 7 digits */
}

/* Betts' Shuttle heating at h = 200000 ft (rho = 0.002378 e^(-200000/23800)
 * slug/ft^3 = 5.329401e-7), V = 20000 ft/s, alpha = 40 deg:
 * q_r = 17700 sqrt(rho) 2^3.07, q_a(40) -> q = 62.33940 BTU/ft^2/s, by hand
 * in English units; the model works in SI and converts exactly. */
static void test_shuttle_heating(void **state)
{
    (void)state;
    hgv_heating h = {HGV_HEATING_SHUTTLE, 0.0, 1.0, HGV_HEATING_SG_EXPONENTS};
    double rho = 5.329400875e-7 * 515.3788183931961, v = 20000.0 * 0.3048, alpha = 40.0 * M_PI / 180.0;
    hgv_jet q = hgv_heating_flux(&h, hgv_jet_const(rho), hgv_jet_const(v), hgv_jet_const(alpha));
    assert_true(REL(q.v / 11356.526682226, 62.33940) < 1e-6);
}

/* HGV-A1 polar C_D = 0.05 + 0.8 C_L^2: (L/D)max = 2.5 at C_L = 0.25
 * (design.md, the paper's Table 1). */
static void test_polar_max_ld(void **state)
{
    (void)state;
    hgv_aero a = {HGV_AERO_POLAR, 0.0, 0.05, 0.8, {0}};
    hgv_jet cl, cd;
    hgv_aero_coefficients(&a, hgv_jet_var(0.25, 0, 1), hgv_jet_const(0.0), &cl, &cd);
    assert_true(fabs(cd.v - 0.10) < 1e-15);
    assert_true(fabs(cl.v / cd.v - 2.5) < 1e-14);
    /* d(C_L/C_D)/dC_L = (C_D - C_L C_D') / C_D^2 = 0 at the maximum */
    assert_true(fabs(cd.v - cl.v * cd.g[0]) < 1e-15);
}

/* Betts' Shuttle aerodynamics at alpha = 40 deg (hand): C_L = -0.20704 +
 * 0.029244*40 = 0.96272, C_D = 0.07854 - 0.61592e-2*40 + 0.621408e-3*1600 = 0.07854 - 0.246368 + 0.9942528 = 0.8264248. */
static void test_shuttle_aero(void **state)
{
    (void)state;
    hgv_aero a = {HGV_AERO_SHUTTLE, 0.0, 0.0, 0.0, {0}};
    hgv_jet cl, cd;
    hgv_aero_coefficients(&a, hgv_jet_const(40.0 * M_PI / 180.0), hgv_jet_const(0.0), &cl, &cd);
    assert_true(fabs(cl.v - 0.96272) < 1e-12);
    assert_true(fabs(cd.v - 0.8264248) < 1e-12);
}

/* Inverse-square gravity: g(R) = mu / R^2 = 9.8203 m/s^2 for the Earth. */
static void test_gravity(void **state)
{
    (void)state;
    hgv_planet p = {6371000.0, HGV_GRAVITY_INVERSE_SQUARE, 3.986004418e14, 0.0, 0.0};
    assert_true(REL(hgv_gravity_accel(&p, hgv_jet_const(6371000.0)).v, 3.986004418e14 / (6371000.0 * 6371000.0)) <
                1e-15);
    p.gravity = HGV_GRAVITY_CONSTANT;
    p.g_const = 9.806;
    assert_true(hgv_gravity_accel(&p, hgv_jet_const(7e6)).v == 9.806);
}

/* Ranges: a start on the equator heading east gives downrange R theta and
 * cross-range R phi exactly (design.md). */
static void test_range_equator(void **state)
{
    (void)state;
    hgv_jet dr, cr;
    hgv_range_eval(6371000.0, 0.0, 0.0, 0.0, hgv_jet_const(0.3), hgv_jet_const(0.0), &dr, &cr);
    assert_true(fabs(dr.v - 6371000.0 * 0.3) < 1e-6);
    assert_true(fabs(cr.v) < 1e-6);
    hgv_range_eval(6371000.0, 0.0, 0.0, 0.0, hgv_jet_const(0.0), hgv_jet_const(0.2), &dr, &cr);
    assert_true(fabs(cr.v - 6371000.0 * 0.2) < 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ussa76_table),  cmocka_unit_test(test_ussa76_upper),
        cmocka_unit_test(test_exponential),   cmocka_unit_test(test_sutton_graves),
        cmocka_unit_test(test_shuttle_heating), cmocka_unit_test(test_polar_max_ld),
        cmocka_unit_test(test_shuttle_aero),  cmocka_unit_test(test_gravity),
        cmocka_unit_test(test_range_equator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
