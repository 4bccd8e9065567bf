/* Gas properties (gas.h) against the US Standard Atmosphere 1976's printed
 * values. The standard prints 5 significant digits: a value is within half
 * a unit of its last digit (3.1e-5 .. 8e-5 relative for 1.6..9.9 leading
 * digits); tolerances are that plus the rounding of the printed inputs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "hgvopt/gas.h"

#define REL(a, b) (fabs((a) - (b)) / fabs(b))

static const hgv_atmosphere std76 = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};

/* Sea level: n = 2.5470e25 m^-3, L = 6.6328e-8 m, mu = 1.7894e-5 Pa s. */
static void test_sea_level(void **state)
{
    (void)state;
    hgv_gas_point g;
    hgv_gas_eval(&std76, 0.0, 340.294, 1.0, &g);
    assert_true(REL(hgv_gas_number_density(g.density), 2.5470e25) < 4e-5);
    assert_true(REL(g.mean_free_path, 6.6328e-8) < 1e-4); /* 7.5e-6 print + rounding of sigma */
    assert_true(REL(g.viscosity, 1.7894e-5) < 3e-5);
    assert_true(REL(g.mach, 1.0) < 3e-5); /* the standard's sound speed 340.294 m/s */
    assert_true(REL(g.reynolds, 1.2250 * 340.294 / 1.7894e-5) < 5e-5);
}

/* Viscosity at the tropopause (216.65 K): 1.4216e-5 Pa s; at 80 km
 * (198.639 K) Sutherland gives 1.3208e-5 Pa s. */
static void test_viscosity(void **state)
{
    (void)state;
    assert_true(REL(hgv_gas_viscosity(216.65), 1.4216e-5) < 4e-5);
    assert_true(REL(hgv_gas_viscosity(198.639), 1.3208e-5) < 4e-5);
}

/* L is inversely proportional to density: at 80 km, with the standard's
 * printed rho = 1.8458e-5 kg/m^3, L = 6.6328e-8 * 1.2250 / 1.8458e-5 m
 * (4.402e-3 m); the printed inputs carry 3e-5 + 8e-6 + 4e-5. */
static void test_mean_free_path_80km(void **state)
{
    (void)state;
    hgv_gas_point g;
    hgv_gas_eval(&std76, 80000.0, NAN, 4.0, &g);
    double want = 6.6328e-8 * 1.2250 / 1.8458e-5;
    assert_true(REL(g.density, 1.8458e-5) < 5e-5);
    assert_true(REL(g.mean_free_path, want) < 1.5e-4);
    assert_true(REL(g.knudsen, want / 4.0) < 1.5e-4);
    assert_true(isnan(g.reynolds) && isnan(g.mach));
}

/* The exponential atmosphere against the standard: rho0 exp(-h/H) over
 * the standard's printed density (whose sea-level 1.2250 is p0 M0 / (R* T0)
 * to 5 digits); exactly 1 for the standard itself. */
static void test_density_ratio(void **state)
{
    (void)state;
    hgv_atmosphere ex = {HGV_ATMOSPHERE_EXPONENTIAL, 1.225, 7500.0};
    assert_true(REL(hgv_gas_density_ratio(&ex, 0.0), 1.0) < 5e-5);
    assert_true(REL(hgv_gas_density_ratio(&ex, 80000.0), 1.225 * exp(-80.0 / 7.5) / 1.8458e-5) < 5e-5);
    assert_true(REL(hgv_gas_density_ratio(&ex, 50000.0), 1.225 * exp(-50.0 / 7.5) / 1.0269e-3) < 5e-5);
    assert_true(hgv_gas_density_ratio(&std76, 65000.0) == 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sea_level),
        cmocka_unit_test(test_viscosity),
        cmocka_unit_test(test_mean_free_path_80km),
        cmocka_unit_test(test_density_ratio),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
