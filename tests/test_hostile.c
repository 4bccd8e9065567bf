/* Hostile input to the problem-file parser, at the API (tests/data/bad and
 * tests/e2e_hostile.sh cover the command line): the range of numbers at
 * IEEE 754 double's exact limits, the bounds that keep simulations finite
 * (HGV_MAX_STEPS, r = R + h > 0, a finite model at the initial state), and
 * files that are no problem files at all. Limits are exact: DBL_MIN and
 * DBL_MAX are read and printed to 17 significant digits, which round-trip. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h> /* after setjmp.h, stdarg.h, stddef.h, which it needs */

#include "hgvopt/problem.h"
#include "problem/units.h" /* private: tested directly */
#include "test_helpers.h"

static hgv_problem prob; /* large: keep it off the stack */

/* A valid problem; a test appends a section or replaces a line. */
static const char *const base = "[problem]\n"
                                "name = hostile\n"
                                "[vehicle]\n"
                                "mass = 1500 kg\n"
                                "area = 4 m2\n"
                                "nose_radius = 0.5 m\n"
                                "aero = constant-ld\n"
                                "lift_to_drag = 2.5\n"
                                "lift_max = 0.5\n"
                                "[initial]\n"
                                "altitude = 80 km\n" /* line 11 */
                                "velocity = 6500 m/s\n"
                                "flight_path_angle = -2 deg\n";

static char text[1 << 12];

/* base with its text old replaced by new, then extra appended. */
static const char *edit(const char *old, const char *new, const char *extra)
{
    const char *at = strstr(base, old);
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s%s%s%s", (int)(at - base), base, new, at + strlen(old), extra);
    return text;
}

/* base with its altitude line replaced by alt (NULL: kept), then extra. */
static const char *with(const char *alt, const char *extra)
{
    return edit("altitude = 80 km", alt ? alt : "altitude = 80 km", extra);
}

/* Parse must fail with bad input naming line and key (key NULL: no check). */
static void expect_bad(const char *src, int line, const char *key)
{
    hgv_error err;
    hgv_status st = hgv_problem_parse(src, "h.ini", &prob, &err);
    if (st != HGV_ERR_INPUT || err.line != line || (key && strcmp(err.key, key))) {
        char msg[1024];
        hgv_error_format(&err, msg, sizeof msg);
        print_error("want bad input at line %d key %s, got status %d: %s\n", line, key ? key : "(any)", st,
                    msg);
        fail();
    }
    assert_true(err.message[0] != '\0');
}

static void parse_ok(const char *src)
{
    hgv_test_parse(src, "h.ini", &prob);
}

/* ---- numbers at the limits of a double ----------------------------------- */
static void test_number_range(void **state)
{
    (void)state;
    char msg[400];
    double v = 1.0;
    /* DBL_MAX and DBL_MIN exactly: accepted, and read exactly */
    assert_int_equal(hgv_units_parse("1.7976931348623157e308", HGV_DIM_NONE, &v, msg, sizeof msg), 0);
    assert_true(v == DBL_MAX);
    assert_int_equal(hgv_units_parse("2.2250738585072014e-308", HGV_DIM_NONE, &v, msg, sizeof msg), 0);
    assert_true(v == DBL_MIN);
    /* overflow, underflow to zero, and subnormals are refused, not rounded */
    const char *const out[] = {"1.7976931348623159e308", "1e309", "-1e400", "1e-400", "1e-310",
                               "2.2250738585072009e-308" /* largest subnormal */};
    for (size_t i = 0; i < sizeof out / sizeof out[0]; i++) {
        assert_int_equal(hgv_units_parse(out[i], HGV_DIM_NONE, &v, msg, sizeof msg), -1);
        assert_non_null(strstr(msg, "outside the range of a double"));
        double w;
        assert_int_equal(hgv_units_number(out[i], &w), -2);
    }
    /* -0 reads as +0: no sign to leak into a printed "-0" or a 1/x */
    assert_int_equal(hgv_units_parse("-0 m", HGV_DIM_LENGTH, &v, msg, sizeof msg), 0);
    assert_true(v == 0.0 && !signbit(v));
    assert_int_equal(hgv_units_parse("-0.0e5", HGV_DIM_NONE, &v, msg, sizeof msg), 0);
    assert_true(!signbit(v));
    /* exact zero stays accepted */
    assert_int_equal(hgv_units_parse("0", HGV_DIM_NONE, &v, msg, sizeof msg), 0);
    assert_true(v == 0.0);
}

static void test_conversion_range(void **state)
{
    (void)state;
    char msg[400];
    double v;
    /* 1e305 km = 1e308 m fits; 1e306 km = 1e309 m does not */
    assert_int_equal(hgv_units_parse("1e305 km", HGV_DIM_LENGTH, &v, msg, sizeof msg), 0);
    assert_true(isfinite(v) && v > 9.9e307);
    assert_int_equal(hgv_units_parse("1e306 km", HGV_DIM_LENGTH, &v, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "in SI units"));
    /* 1e-307 ft = 3.048e-308 m is normal; 5e-308 ft = 1.524e-308 m is below DBL_MIN */
    assert_int_equal(hgv_units_parse("1e-307 ft", HGV_DIM_LENGTH, &v, msg, sizeof msg), 0);
    assert_int_equal(hgv_units_parse("5e-308 ft", HGV_DIM_LENGTH, &v, msg, sizeof msg), -1);
    /* words strtod would take, and hex floats, are no decimal numbers */
    const char *const words[] = {"nan",   "NaN", "inf", "-inf", "infinity", "0x10",
                                 "0x1p3", "1e",  "e5",  ".",    ""};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        assert_int_equal(hgv_units_parse(words[i], HGV_DIM_NONE, &v, msg, sizeof msg), -1);
}

/* ---- bounds that keep a flight finite ------------------------------------ */
static void test_step_count(void **state)
{
    (void)state;
    char extra[200];
    /* exactly HGV_MAX_STEPS steps is allowed, one step more is not */
    snprintf(extra, sizeof extra, "[simulate]\nmax_time = %d s\nstep = 1 s\n", HGV_MAX_STEPS);
    parse_ok(with(NULL, extra));
    snprintf(extra, sizeof extra, "[simulate]\nmax_time = %d s\nstep = 1 s\n", HGV_MAX_STEPS + 1);
    expect_bad(with(NULL, extra), 16, "simulate.step");
    /* the recheck: final_time_max / recheck_step (defaults 20000 s / 0.05 s) */
    expect_bad(with(NULL, "[solve]\nobjective = min-time\nrecheck_step = 0.01 s\n"), 16,
               "solve.recheck_step");
    parse_ok(with(NULL, "[solve]\nobjective = min-time\nrecheck_step = 0.02 s\n")); /* 1e6 steps */
    /* hgv_problem_set_number keeps the same rule, and leaves p unchanged */
    parse_ok(base);
    hgv_error err;
    assert_int_equal(hgv_problem_set_number(&prob, "simulate.step", 1e-300, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "simulate.step");
    assert_true(prob.sim_step == 0.5);
    assert_int_equal(hgv_problem_set_number(&prob, "simulate.step", 1800.0 / HGV_MAX_STEPS, &err), HGV_OK);
}

static void test_above_centre(void **state)
{
    (void)state;
    /* R = 6371 km: h = -6371 km is r = 0 */
    expect_bad(with("altitude = -6371 km", ""), 11, "initial.altitude");
    /* r = 1 km: above the centre, but rho0 exp(-h / H) = exp(849) overflows */
    expect_bad(with("altitude = -6370 km", ""), 0, "initial");
    parse_ok(with("altitude = -5 km", "[simulate]\nmin_altitude = -6 km\n"));
    expect_bad(with(NULL, "[final]\naltitude = -6371 km\n"), 15, "final.altitude");
    expect_bad(with(NULL, "[final]\naltitude_max = -7000 km\n"), 15, "final.altitude_max");
    hgv_error err;
    parse_ok(base);
    assert_int_equal(hgv_problem_set_number(&prob, "initial.altitude", -7000e3, &err), HGV_ERR_INPUT);
    assert_true(prob.x0[HGV_X_H] == 80e3);
}

static void test_finite_model_at_start(void **state)
{
    (void)state;
    /* V^2 = 1e400 overflows: each value is finite, the model is not */
    expect_bad(edit("velocity = 6500 m/s", "velocity = 1e200 m/s", ""), 0, "initial");
    /* mass 1e-300 kg: drag / mass = D / m overflows */
    expect_bad(edit("mass = 1500 kg", "mass = 1e-300 kg", ""), 0, "initial");
    parse_ok(edit("mass = 1500 kg", "mass = 1e-3 kg", "")); /* absurd, but finite */
    hgv_error err;
    parse_ok(base);
    assert_int_equal(hgv_problem_set_number(&prob, "vehicle.mass", 1e-300, &err), HGV_ERR_INPUT);
    assert_true(prob.model.vehicle.mass == 1500.0);
}

/* ---- things that are not problem files ----------------------------------- */
static void test_not_problem_files(void **state)
{
    (void)state;
    expect_bad("", 0, "");
    expect_bad("\n\n; a comment\n# another\n", 0, "");
    hgv_error err;
    /* a directory is bad input (exit 2), not an unreadable file (exit 3) */
    char dir[] = "/tmp/hgv-hostile-XXXXXX";
    assert_non_null(mkdtemp(dir));
    assert_int_equal(hgv_problem_read(dir, &prob, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "directory"));
    /* a NUL byte */
    char path[64];
    snprintf(path, sizeof path, "%s/nul.ini", dir);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite("[problem]\nname = a\0b\n", 1, 21, f);
    fclose(f);
    assert_int_equal(hgv_problem_read(path, &prob, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "NUL"));
    remove(path);
    rmdir(dir);
}

/* A key longer than the 63 characters a key holds is named as too long, not
 * as missing, in every section. */
static void test_long_keys(void **state)
{
    (void)state;
    char extra[400], key[100];
    memset(key, 'k', 99);
    key[99] = '\0';
    snprintf(extra, sizeof extra, "[limits]\n%s = 1\n", key);
    expect_bad(with(NULL, extra), 15, NULL);
    hgv_error err;
    assert_int_equal(hgv_problem_parse(with(NULL, extra), "h.ini", &prob, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "too long"));
    snprintf(extra, sizeof extra, "[solve]\nobjective = min-time\n[ipopt]\n%s = 1\n", key);
    assert_int_equal(hgv_problem_parse(with(NULL, extra), "h.ini", &prob, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 17);
    assert_non_null(strstr(err.message, "too long"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_number_range),
        cmocka_unit_test(test_conversion_range),
        cmocka_unit_test(test_step_count),
        cmocka_unit_test(test_above_centre),
        cmocka_unit_test(test_finite_model_at_start),
        cmocka_unit_test(test_not_problem_files),
        cmocka_unit_test(test_long_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
