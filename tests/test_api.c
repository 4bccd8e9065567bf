/* The API session (api.h) from C: the Shuttle solved and HGV-A1's laws
 * flown through hgv_api_*, their outputs the library's own (summary JSON
 * parsed back, trajectory columns), key overrides with units, and every
 * error path (status and message). Also runs under the sanitizers, which
 * the Python test (tests/python/test_api.py) cannot. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h> /* after setjmp.h, stdarg.h, stddef.h, which it needs */
#include <jansson.h>

#include "hgvopt/api.h"

#define PROBLEM(name) HGV_SOURCE_DIR "/problems/" name

static int column(const hgv_api *a, int i, const char *name)
{
    for (int j = 0; j < hgv_api_trajectory_columns(a, i); j++)
        if (!strcmp(hgv_api_column_name(a, i, j), name)) return j;
    return -1;
}

static json_t *summary(const hgv_api *a)
{
    json_error_t e;
    json_t *doc = json_loads(hgv_api_summary_json(a), 0, &e);
    assert_non_null(doc);
    return doc;
}

static void test_solve_shuttle(void **state)
{
    (void)state;
    hgv_api *a = hgv_api_new();
    assert_non_null(a);
    assert_int_equal(hgv_api_load(a, PROBLEM("shuttle-max-crossrange.ini")), HGV_OK);
    assert_int_equal(hgv_api_solve(a), HGV_OK);
    assert_string_equal(hgv_api_message(a), "");
    json_t *doc = summary(a);
    double lat = json_real_value(json_object_get(json_object_get(doc, "final"), "latitude_deg"));
    assert_true(fabs(lat - 34.1412) <= 0.5e-4); /* Betts' 34.1412 deg, half his last digit */
    assert_string_equal(json_string_value(json_object_get(doc, "status")), "ok");
    /* one trajectory, 2N + 1 Hermite-Simpson points, the CSV's columns */
    assert_int_equal(hgv_api_trajectory_count(a), 1);
    assert_string_equal(hgv_api_trajectory_name(a, 0), "shuttle-max-crossrange");
    assert_int_equal(hgv_api_trajectory_rows(a, 0), 201);
    assert_int_equal(column(a, 0, "time_s"), 0);
    int jl = column(a, 0, "latitude_deg");
    assert_true(jl > 0);
    const double *latc = hgv_api_column(a, 0, jl);
    assert_true(fabs(latc[0]) < 1e-12 && fabs(latc[200] - lat) < 1e-9); /* same double, 12 digits */
    assert_null(hgv_api_column(a, 0, hgv_api_trajectory_columns(a, 0)));
    assert_null(hgv_api_column(a, 1, 0));
    json_decref(doc);
    hgv_api_free(a);
}

static void test_simulate_and_set(void **state)
{
    (void)state;
    hgv_api *a = hgv_api_new();
    assert_int_equal(hgv_api_load(a, PROBLEM("hgv-a1-heuristics.ini")), HGV_OK);
    assert_int_equal(hgv_api_simulate(a), HGV_OK);
    json_t *doc = summary(a);
    json_t *cases = json_object_get(doc, "cases");
    assert_int_equal(hgv_api_trajectory_count(a), (int)json_array_size(cases));
    assert_int_equal(hgv_api_trajectory_count(a), 7);
    for (int i = 0; i < 7; i++) {
        json_t *c = json_array_get(cases, (size_t)i);
        assert_string_equal(hgv_api_trajectory_name(a, i), json_string_value(json_object_get(c, "name")));
        /* the start and every RK4 step */
        assert_int_equal(hgv_api_trajectory_rows(a, i), json_integer_value(json_object_get(c, "steps")) + 1);
        assert_null(json_object_get(c, "csv")); /* the session writes no file of its own */
    }
    json_decref(doc);
    /* a unit override: the initial altitude of 80 km set as 70 km shows in the first sample */
    assert_int_equal(hgv_api_set(a, "initial.altitude", "70 km"), HGV_OK);
    assert_int_equal(hgv_api_simulate(a), HGV_OK);
    assert_true(hgv_api_column(a, 0, column(a, 0, "altitude_m"))[0] == 70000.0);
    hgv_api_free(a);
}

static void expect_error(hgv_api *a, hgv_status got, hgv_status want, const char *pattern)
{
    assert_int_equal(got, want);
    assert_int_equal(hgv_api_status(a), want);
    if (!strstr(hgv_api_message(a), pattern)) fail_msg("message '%s' lacks '%s'", hgv_api_message(a), pattern);
}

static void test_errors(void **state)
{
    (void)state;
    hgv_api *a = hgv_api_new();
    expect_error(a, hgv_api_solve(a), HGV_ERR_INPUT, "no problem loaded");
    expect_error(a, hgv_api_set(a, "limits.heat_flux", "5 MW/m2"), HGV_ERR_INPUT, "no problem loaded");
    expect_error(a, hgv_api_load(a, PROBLEM("no-such-file.ini")), HGV_ERR_IO, "no-such-file.ini");
    assert_null(hgv_api_summary_json(a));
    assert_int_equal(hgv_api_load(a, PROBLEM("hgv-a1-max-range.ini")), HGV_OK);
    expect_error(a, hgv_api_set(a, "limits.heat_flux", "5 km"), HGV_ERR_INPUT, "which is a length");
    expect_error(a, hgv_api_set(a, "limits.nonsense", "1"), HGV_ERR_INPUT, "limits.nonsense");
    expect_error(a, hgv_api_set(a, "solve.method", "euler"), HGV_ERR_INPUT, "solve.method");
    expect_error(a, hgv_api_set(a, "solve.guess", "no-such-law"), HGV_ERR_INPUT, "solve.guess");
    assert_int_equal(hgv_api_set(a, "solve.guess", "glide-damped"), HGV_OK);
    assert_int_equal(hgv_api_set(a, "solve.method", "trapezoidal"), HGV_OK);
    expect_error(a, hgv_api_simulate(a), HGV_ERR_INPUT, "no [case NAME] section");
    /* HGV-A1 on N = 25 misses the 1e-3 recheck tolerance (test_entry.c): the
     * diagnosis JSON is kept, and the converged solution's trajectory (README
     * "Outputs": a failed recheck loses no solution), 2N + 1 Hermite-Simpson points */
    assert_int_equal(hgv_api_load(a, PROBLEM("hgv-a1-max-range.ini")), HGV_OK);
    assert_int_equal(hgv_api_set(a, "solve.intervals", "25"), HGV_OK);
    expect_error(a, hgv_api_solve(a), HGV_ERR_RECHECK, "differs from the optimiser");
    json_t *doc = summary(a);
    assert_string_equal(json_string_value(json_object_get(doc, "status")), "recheck-failed");
    assert_true(json_is_true(json_object_get(doc, "has_solution")));
    double tf = json_number_value(json_object_get(json_object_get(doc, "final"), "time_s"));
    json_decref(doc);
    assert_int_equal(hgv_api_trajectory_count(a), 1);
    assert_int_equal(hgv_api_trajectory_rows(a, 0), 2 * 25 + 1);
    int tcol = -1;
    for (int j = 0; j < hgv_api_trajectory_columns(a, 0); j++)
        if (!strcmp(hgv_api_column_name(a, 0, j), "time_s")) tcol = j;
    assert_true(tcol >= 0);
    /* the JSON's final time and the CSV's last row: one double, printed to 12 digits in both */
    assert_float_equal(hgv_api_column(a, 0, tcol)[2 * 25], tf, 1e-11 * tf);
    assert_string_equal(hgv_api_status_name(HGV_ERR_RECHECK), "HGV_ERR_RECHECK");
    assert_string_equal(hgv_api_status_name(-1), "HGV_UNKNOWN");
    assert_string_equal(hgv_api_status_name(HGV_STATUS_COUNT), "HGV_UNKNOWN");
    hgv_api_free(a);
    hgv_api_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solve_shuttle),
        cmocka_unit_test(test_simulate_and_set),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
