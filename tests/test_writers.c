/* The writers, read back value by value: the summary JSON and trajectory
 * CSV of a solve (hgv_entry_write_json / _csv), and a study record
 * (hgv_study_record_write / _read / _valid), from one HGV-A1 maximum-range
 * solve on N = 100 with its heat limit lowered to 3 MW/m2 so that it is
 * active. The writers print 12 significant digits (%.12g,
 * JSON_REAL_PRECISION(12)): a value read back is within half a unit of its
 * 12th digit, 5e-12 of itself at most (leading digit 1), checked to 6e-12
 * (the margin: reading the decimal back) plus 1e-300 for zeros. Records are written with 17
 * digits: read back exactly. */
#include <jansson.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "study/study_impl.h" /* hgv_study_record_valid */
#include "test_helpers.h"

#define DIGITS 6e-12 /* 12 printed significant digits: 5e-12, and the read-back */
#define DEG (180.0 / M_PI)

static hgv_problem *prob, point; /* the base problem, point 0's (heat limit 3 MW/m2) */
static hgv_study study;
static hgv_study_record rec;
static hgv_entry_solution sol;
static char dir[64];

static int setup(void **state)
{
    (void)state;
    hgv_error err;
    prob = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = {"limits.heat_flux", 3e6, 3e6, 1, "W/m2", 1.0, "W/m2"};
    if (hgv_sweep_build(&study, prob, &ax, 1, 0, &err)) fail_msg("%s", err.message);
    study.intervals = 100;
    if (hgv_study_point_problem(&study, prob, 0, &point, &err)) fail_msg("%s", err.message);
    if (hgv_study_eval(&study, prob, 0, NULL, &rec, &sol, &err)) fail_msg("%s", err.message);
    if (rec.status != HGV_OK) fail_msg("solve: %s", rec.message);
    snprintf(dir, sizeof dir, "/tmp/hgv-writers.XXXXXX");
    assert_non_null(mkdtemp(dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hgv_entry_solution_free(&sol);
    hgv_study_free(&study);
    free(prob);
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) != 0;
}

static void path_in(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static double jnum(json_t *o, const char *a, const char *b)
{
    json_t *v = json_object_get(o, a);
    if (b) v = json_object_get(v, b);
    if (!json_is_number(v)) fail_msg("%s.%s is not a number", a, b ? b : "");
    return json_number_value(v);
}

static void digits(const char *what, double got, double want)
{
    hgv_test_close(what, got, want, DIGITS, 1e-300);
}

static void test_summary_json(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    path_in(path, sizeof path, "s.json");
    if (hgv_entry_write_json(path, &point, &sol, &err)) fail_msg("%s", err.message);
    json_error_t je;
    json_t *o = json_load_file(path, 0, &je);
    assert_non_null(o);
    assert_string_equal(json_string_value(json_object_get(o, "status")), "ok");
    assert_int_equal(json_integer_value(json_object_get(o, "intervals")), 100);
    assert_int_equal(json_integer_value(json_object_get(o, "iterations")), sol.r.iterations);
    digits("objective_value", jnum(o, "objective_value", NULL), sol.objective_value);
    const double *xf = sol.r.x + (size_t)(sol.r.npoints - 1) * HGV_NX;
    digits("final.time_s", jnum(o, "final", "time_s"), sol.r.tf);
    digits("final.altitude_m", jnum(o, "final", "altitude_m"), xf[HGV_X_H]);
    digits("final.velocity_m_s", jnum(o, "final", "velocity_m_s"), xf[HGV_X_V]);
    digits("final.flight_path_angle_deg", jnum(o, "final", "flight_path_angle_deg"), xf[HGV_X_GAMMA] * DEG);
    digits("final.heading_deg", jnum(o, "final", "heading_deg"), xf[HGV_X_PSI] * DEG);
    digits("final.latitude_deg", jnum(o, "final", "latitude_deg"), xf[HGV_X_PHI] * DEG);
    digits("final.longitude_deg", jnum(o, "final", "longitude_deg"), xf[HGV_X_THETA] * DEG);
    digits("final.downrange_m", jnum(o, "final", "downrange_m"), sol.downrange);
    digits("final.crossrange_m", jnum(o, "final", "crossrange_m"), sol.crossrange);
    static const char *pk[HGV_NP] = {"heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"};
    for (int q = 0; q < HGV_NP; q++) {
        digits(pk[q], jnum(o, "peak", pk[q]), sol.peak[q]);
        digits(pk[q], jnum(o, "limits", pk[q]), point.limit[q]);
    }
    digits("limits.heat", jnum(o, "limits", pk[HGV_P_HEAT]), 3e6);
    digits("recheck.relative_error", jnum(o, "recheck", "relative_error"), sol.recheck.relative_error);
    digits("recheck.max_path_violation", jnum(o, "recheck", "max_path_violation"),
           sol.recheck.max_path_violation);
    digits("recheck.altitude_error_m", jnum(o, "recheck", "altitude_error_m"), sol.recheck.altitude_error);
    json_decref(o);
}

static void test_trajectory_csv(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    path_in(path, sizeof path, "t.csv");
    if (hgv_entry_write_csv(path, &point, &sol, &err)) fail_msg("%s", err.message);
    hgv_csv_table t;
    if (hgv_csv_read(path, &t, &err)) fail_msg("%s", err.message);
    static const char *xcol[HGV_NX] = {"altitude_m",   "longitude_deg",         "latitude_deg",
                                       "velocity_m_s", "flight_path_angle_deg", "heading_deg"};
    static const double xs[HGV_NX] = {1, DEG, DEG, 1, DEG, DEG};
    static const char *pcol[HGV_NP] = {"heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"};
    static const char *mcol[HGV_NP] = {"heat_flux_multiplier", "dynamic_pressure_multiplier",
                                       "load_factor_multiplier"};
    int heat = -1;
    for (int j = 0; j < sol.npath; j++)
        if (sol.path_quantity[j] == HGV_P_HEAT) heat = j;
    assert_true(heat >= 0);
    int ct = hgv_csv_column(&t, "time_s"), cl = hgv_csv_column(&t, "lift_coefficient"),
        cb = hgv_csv_column(&t, "bank_deg"), cn = hgv_csv_column(&t, "node");
    assert_true(ct >= 0 && cl >= 0 && cb >= 0 && cn >= 0);
    int active = 0;
    for (int k = 0; k < sol.r.npoints; k++) {
        digits("time_s", hgv_csv_value(&t, k, ct), sol.r.t[k]);
        assert_true(hgv_csv_value(&t, k, cn) == sol.r.is_node[k]);
        for (int i = 0; i < HGV_NX; i++) {
            digits(xcol[i], hgv_csv_value(&t, k, hgv_csv_column(&t, xcol[i])), sol.r.x[k * HGV_NX + i] * xs[i]);
            char c[48];
            snprintf(c, sizeof c, "costate_%.*s", (int)(strrchr(xcol[i], '_') - xcol[i]), xcol[i]);
            if (i == HGV_X_V) snprintf(c, sizeof c, "costate_velocity");
            if (i == HGV_X_GAMMA) snprintf(c, sizeof c, "costate_flight_path_angle");
            digits(c, hgv_csv_value(&t, k, hgv_csv_column(&t, c)), sol.r.costate[k * HGV_NX + i]);
        }
        digits("lift", hgv_csv_value(&t, k, cl), sol.r.u[k * HGV_NU + HGV_U_LIFT]);
        digits("bank", hgv_csv_value(&t, k, cb), sol.r.u[k * HGV_NU + HGV_U_BANK] * DEG);
        for (int q = 0; q < HGV_NP; q++)
            digits(pcol[q], hgv_csv_value(&t, k, hgv_csv_column(&t, pcol[q])), sol.path[k * HGV_NP + q]);
        double m = sol.r.path_mult[k * sol.r.npath + heat];
        digits("heat multiplier", hgv_csv_value(&t, k, hgv_csv_column(&t, mcol[HGV_P_HEAT])), m);
        active += m != 0.0;
    }
    assert_true(active >= 2); /* the limit binds: the sums below are sums */
    hgv_csv_free(&t);
}

/* The record of the solve: dJ/d(limit) is the sum of the point
 * sensitivities; the record reads back exactly (17 digits), an unset limit
 * as INFINITY. */
static void test_record_round_trip(void **state)
{
    (void)state;
    const double *xf = sol.r.x + (size_t)(sol.r.npoints - 1) * HGV_NX;
    for (int q = 0; q < HGV_NP; q++) {
        double sum = 0.0;
        for (int j = 0; j < sol.npath; j++)
            if (sol.path_quantity[j] == q)
                for (int p = 0; p < sol.r.npoints; p++) sum += sol.r.path_mult[p * sol.r.npath + j];
        hgv_test_close("dJ_dlimit", rec.c[q].dJ_dlimit, sum, 1e-14, 1e-300);
    }
    assert_true(rec.c[HGV_P_HEAT].dJ_dlimit < 0.0); /* raising an active limit of a minimisation */
    for (int k = 0; k < HGV_NX; k++) assert_true(rec.final_state[k] == xf[k]);
    assert_true(rec.objective_value == sol.objective_value && rec.final_time == sol.r.tf);

    hgv_study_record w = rec;
    w.c[HGV_P_LOAD].limit = INFINITY;
    char path[128];
    hgv_error err;
    path_in(path, sizeof path, "r.json");
    if (hgv_study_record_write(path, &study, &w, &err)) fail_msg("%s", err.message);
    hgv_study_record r;
    if (hgv_study_record_read(path, &r, &err)) fail_msg("%s", err.message);
    assert_int_equal(r.index, 0);
    assert_string_equal(r.hash, w.hash);
    assert_int_equal(r.status, HGV_OK);
    assert_int_equal(r.iterations, w.iterations);
    assert_int_equal(r.minimise, 0);
    assert_true(r.objective_value == w.objective_value && r.downrange == w.downrange &&
                r.crossrange == w.crossrange && r.final_time == w.final_time);
    for (int k = 0; k < HGV_NX; k++)
        assert_true(r.final_state[k] == w.final_state[k] && r.dJ_dinitial[k] == w.dJ_dinitial[k] &&
                    r.dJ_dfinal[k] == w.dJ_dfinal[k]);
    for (int q = 0; q < HGV_NP; q++) {
        assert_true(r.c[q].limit == w.c[q].limit && r.c[q].peak == w.c[q].peak);
        assert_true(r.c[q].dJ_dlimit == w.c[q].dJ_dlimit);
        assert_int_equal(r.c[q].active_points, w.c[q].active_points);
    }
    assert_true(isinf(r.c[HGV_P_LOAD].limit) && r.c[HGV_P_LOAD].limit > 0);
    assert_int_equal(r.has_recheck, 1);
    assert_true(r.recheck_error == w.recheck_error && r.recheck_path_excess == w.recheck_path_excess);
}

/* A record is taken for point i only with i's index and hash: another
 * index, or the same index of a study whose point differs, is ignored. */
static void test_record_valid(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    path_in(path, sizeof path, "v.json");
    if (hgv_study_record_write(path, &study, &rec, &err)) fail_msg("%s", err.message);
    hgv_study_record r;
    memset(&r, 0, sizeof r);
    assert_int_equal(hgv_study_record_valid(path, &study, 0, &r, &err), HGV_OK);
    assert_true(r.present && r.objective_value == rec.objective_value);

    hgv_study other;
    hgv_sweep_axis ax = {"limits.heat_flux", 3.1e6, 3.1e6, 1, "W/m2", 1.0, "W/m2"};
    if (hgv_sweep_build(&other, prob, &ax, 1, 0, &err)) fail_msg("%s", err.message);
    memset(&r, 0, sizeof r);
    assert_int_equal(hgv_study_record_valid(path, &other, 0, &r, &err), HGV_OK);
    assert_int_equal(r.present, 0);
    hgv_study_free(&other);

    /* the record of point 1 of a two-point study, at point 0's path */
    hgv_study two;
    hgv_sweep_axis ax2 = {"limits.heat_flux", 3e6, 3.1e6, 2, "W/m2", 1.0, "W/m2"};
    if (hgv_sweep_build(&two, prob, &ax2, 1, 0, &err)) fail_msg("%s", err.message);
    hgv_study_record moved = rec;
    moved.index = 1;
    if (hgv_study_record_write(path, &two, &moved, &err)) fail_msg("%s", err.message);
    memset(&r, 0, sizeof r);
    assert_int_equal(hgv_study_record_valid(path, &study, 0, &r, &err), HGV_OK);
    assert_int_equal(r.present, 0);
    /* a record of no point of the study is refused, not written */
    assert_int_equal(hgv_study_record_write(path, &study, &moved, &err), HGV_ERR_INTERNAL);
    hgv_study_free(&two);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_summary_json),
        cmocka_unit_test(test_trajectory_csv),
        cmocka_unit_test(test_record_round_trip),
        cmocka_unit_test(test_record_valid),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
