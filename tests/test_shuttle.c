/* Betts' Space Shuttle maximum-cross-range re-entry (Practical Methods for
 * Optimal Control, 2nd ed., example 6.1) against the published optimum,
 * with and without the heating limit, from the problem files as shipped:
 * English units converted by the parser, Hermite-Simpson on N = 100
 * intervals, straight-line guess, RK4 recheck.
 *
 * Published: final latitude 34.1412 deg at tf = 2008.59 s (no limit),
 * 30.6255 deg at tf = 2198.6 s (q <= 70 BTU/ft^2/s).
 *
 * Tolerances: Betts' printed digits (rounded to 5e-5 deg and 0.005 s /
 * 0.05 s) plus the N = 100 discretisation error, which the change from N =
 * 100 to 200 (Hermite-Simpson) estimates by the order: 16/15 of it where
 * the solution is smooth, 4/3 (second order) on the heat-limited arc,
 * enforced at the collocation points only. The changes are 5e-8 deg and
 * 0.002 s without the limit, 5e-5 deg and 0.07 s with it: bounds 1.2e-4
 * deg and 0.15 s. Asserted: latitude within 2e-4 deg and tf within 0.2 s
 * of Betts. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"

#define DEG (180.0 / M_PI)
#define FT 0.3048
#define LAT_TOL 2e-4 /* [deg] */
#define TF_TOL 0.2   /* [s] */
/* Ipopt iterations from the straight-line guess, over every solve (the
 * files use the default coarse start, mesh.h: 25 intervals, then 100): a
 * peer tool on this machine needed 79 (design.md); twice that is a
 * regression of the scaling, the guess or the coarse start. */
#define MAX_ITER 160

/* method 0: the file's (Hermite-Simpson, 100 intervals), else that method on `intervals`. */
static int mesh_max_degree; /* hp refinement of solve_file_with (mesh.h); 0: h */

static void solve_file_with(const char *name, double mesh_tolerance, hgv_method method, int intervals,
                            hgv_problem **pp, hgv_entry_solution *s)
{
    char path[512];
    hgv_error err;
    hgv_entry_options o;
    hgv_problem *p = malloc(sizeof *p);
    assert_non_null(p);
    snprintf(path, sizeof path, HGV_SOURCE_DIR "/problems/%s", name);
    if (hgv_problem_read(path, p, &err) != HGV_OK) fail_msg("%s: %s", path, err.message);
    hgv_entry_options_default(p, &o);
    assert_int_equal(o.intervals, 100);
    assert_int_equal(o.method, HGV_METHOD_HERMITE_SIMPSON);
    assert_true(o.mesh_tolerance == 0.0 && o.mesh_max_passes == 8 && o.mesh_max_intervals == 2000);
    o.mesh_tolerance = mesh_tolerance;
    o.mesh_max_degree = mesh_max_degree;
    if (method) o.method = method, o.intervals = intervals;
    hgv_status st = hgv_entry_solve(p, &o, s, &err);
    if (st != HGV_OK) fail_msg("%s: %s", name, err.message);
    *pp = p;
}

static void solve_file_tol(const char *name, double mesh_tolerance, hgv_problem **pp, hgv_entry_solution *s)
{
    solve_file_with(name, mesh_tolerance, 0, 0, pp, s);
}

static void solve_file(const char *name, hgv_problem **pp, hgv_entry_solution *s)
{
    solve_file_tol(name, 0.0, pp, s);
}

/* The final state meets Betts' terminal conditions exactly (they are NLP
 * bounds): 80000 ft, 2500 ft/s, -5 deg. */
static const double *check_final(const hgv_entry_solution *s)
{
    const double *x = s->r.x + (size_t)(s->r.npoints - 1) * HGV_NX;
    assert_true(fabs(x[HGV_X_H] - 80000.0 * FT) < 1e-6);
    assert_true(fabs(x[HGV_X_V] - 2500.0 * FT) < 1e-6);
    assert_true(fabs(x[HGV_X_GAMMA] * DEG + 5.0) < 1e-9);
    /* on this start cross-range is R times the latitude */
    assert_true(fabs(s->crossrange - 20902900.0 * FT * x[HGV_X_PHI]) < 1e-6);
    return x;
}

static void test_shuttle_no_heat_limit(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    solve_file("shuttle-max-crossrange.ini", &p, &s);
    const double *x = check_final(&s);
    print_message("  latitude %.6f deg, tf %.4f s, %d + %d iterations, %.3f s (eval %.3f s)\n",
                  x[HGV_X_PHI] * DEG, s.r.tf, s.mesh.stage[0].iterations, s.r.iterations, s.mesh.solve_time_s,
                  s.mesh.eval_time_s);
    assert_true(s.mesh.nstages == 1 && s.mesh.stage[0].intervals == 25 && s.mesh.stages_used);
    assert_true(fabs(x[HGV_X_PHI] * DEG - 34.1412) < LAT_TOL);
    assert_true(fabs(s.r.tf - 2008.59) < TF_TOL);
    assert_true(s.mesh.iterations_total <= MAX_ITER);
    assert_true(s.recheck.passed);
    /* unconstrained, the peak stagnation heating is far above 70 BTU/ft^2/s */
    assert_true(s.peak[HGV_P_HEAT] > 1.5 * 70.0 * 11356.526682226);
    hgv_entry_solution_free(&s);
    free(p);
}

/* With q <= 70 BTU/ft^2/s the limit is active (peak at the limit at the
 * collocation points, to Ipopt's tolerance), the re-flown path keeps it
 * within recheck_path_tolerance, and the cross-range drops to Betts' value. */
static void test_shuttle_heat_limit(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    solve_file("shuttle-max-crossrange-heat.ini", &p, &s);
    const double *x = check_final(&s);
    double qmax = 70.0 * 11356.526682226; /* BTU/ft^2/s -> W/m^2 */
    print_message(
        "  latitude %.6f deg, tf %.4f s, %d + %d iterations, %.3f s (eval %.3f s), re-flown q excess %.3g\n",
        x[HGV_X_PHI] * DEG, s.r.tf, s.mesh.stage[0].iterations, s.r.iterations, s.mesh.solve_time_s,
        s.mesh.eval_time_s, s.recheck.path_violation[HGV_P_HEAT]);
    assert_true(s.mesh.nstages == 1 && s.mesh.stages_used);
    assert_true(fabs(p->limit[HGV_P_HEAT] - qmax) < 1e-6 * qmax);
    assert_true(fabs(x[HGV_X_PHI] * DEG - 30.6255) < LAT_TOL);
    assert_true(fabs(s.r.tf - 2198.6) < TF_TOL);
    assert_true(s.mesh.iterations_total <= MAX_ITER);
    assert_true(fabs(s.peak[HGV_P_HEAT] - qmax) < 1e-6 * qmax);
    assert_true(s.recheck.passed);
    assert_true(s.recheck.path_violation[HGV_P_HEAT] <= p->recheck_path_tolerance);
    hgv_entry_solution_free(&s);
    free(p);
}

/* ---- refined to a relative local error of 1e-6 (mesh.h) ------------------------------
 *
 * Betts' own solutions come from his mesh refinement; refined here too, the
 * optimum must match his published digits, not only the N = 100 bands
 * above. Found (1e-6, from N = 100; passes, intervals, max error, Ipopt
 * iterations, latitude, tf):
 *   no limit:   2 passes, 100 -> 205, 8.3e-5 -> 9.8e-7, 60 + 6,
 *               34.141185 deg, 2008.5891 s;
 *   heat limit: 3 passes, 100 -> 168 -> 171, 1.2e-4 -> 1.5e-6 -> 8.3e-7,
 *               43 + 9 + 9, 30.625474 deg, 2198.6609 s.
 * Betts: 34.1412 deg, 2008.59 s; 30.6255 deg, 2198.67 s (quoted to 0.01 s
 * in his table, e.g. dymos' test_reentry.py "Expected results from
 * Betts"; 2198.6 is the same figure cut to 0.1 s). Asserted: latitude
 * within 5e-5 deg (half a unit of the last published digit), tf within
 * 0.005 s of 2008.59 (the same) and within 0.05 s of 2198.67. Tighter tolerances settle the heat-limited optimum
 * at 30.62547 deg, 2198.659 s (1e-7: 30.625472, 2198.6593; 1e-8:
 * 30.625463, 2198.6591), 0.011 s below Betts' tf: a band of 0.01 s would
 * assert his mesh rather than the problem. */
static void check_refined_from(const hgv_entry_solution *s, int n0, double lat, double lat_tol, double tf,
                               double tf_tol)
{
    const double *x = check_final(s);
    const hgv_mesh_history *h = &s->mesh;
    print_message(
        "  refined: %d passes, N = %d, error %.2e, latitude %.6f deg, tf %.4f s, %d + %d iterations\n",
        h->npasses, s->r.intervals, h->pass[h->npasses - 1].max_error, x[HGV_X_PHI] * DEG, s->r.tf,
        h->pass[0].iterations, s->r.iterations);
    assert_true(h->met && h->tolerance == 1e-6 && h->pass[h->npasses - 1].max_error <= 1e-6);
    assert_true(h->npasses >= 2 && h->pass[0].intervals == n0 &&
                s->r.intervals == h->pass[h->npasses - 1].intervals);
    assert_true(fabs(x[HGV_X_PHI] * DEG - lat) < lat_tol);
    assert_true(fabs(s->r.tf - tf) < tf_tol);
    /* warm-started passes take far fewer iterations than the cold first
     * solve (the coarse start's, mesh.h) */
    int cold = h->nstages > 0 ? h->stage[0].iterations : h->pass[0].iterations;
    for (int k = h->nstages > 0 ? 0 : 1; k < h->npasses; k++)
        assert_true(h->pass[k].iterations < cold / 2);
    assert_true(s->recheck.passed);
}

static void check_refined(const hgv_entry_solution *s, double lat, double lat_tol, double tf, double tf_tol)
{
    check_refined_from(s, 100, lat, lat_tol, tf, tf_tol);
}

static void test_shuttle_refined(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    solve_file_tol("shuttle-max-crossrange.ini", 1e-6, &p, &s);
    check_refined(&s, 34.1412, 5e-5, 2008.59, 0.005);
    hgv_entry_solution_free(&s);
    free(p);
}

static void test_shuttle_heat_limit_refined(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    solve_file_tol("shuttle-max-crossrange-heat.ini", 1e-6, &p, &s);
    check_refined(&s, 30.6255, 5e-5, 2198.67, 0.05);
    double qmax = 70.0 * 11356.526682226;
    assert_true(fabs(s.peak[HGV_P_HEAT] - qmax) < 1e-6 * qmax);
    hgv_entry_solution_free(&s);
    free(p);
}

/* The same two optima by Radau collocation of degree 4 (4 points per
 * interval), refined from 25 intervals to 1e-6: an independent
 * transcription, held to the same published digits. Its 101 points are
 * preceded by a Hermite-Simpson coarse stage of 25 intervals (51 points,
 * mesh.h). Found: 25 -> 78 intervals, 34.1411844 deg, 2008.5890 s; 25 ->
 * 69 -> 71, 30.6254756 deg, 2198.6488 s; 6 and 8 iterations on the first
 * Radau mesh after the stage (60 and 34 without it). */
static void test_shuttle_radau_refined(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    solve_file_with("shuttle-max-crossrange.ini", 1e-6, hgv_method_radau(4), 25, &p, &s);
    check_refined_from(&s, 25, 34.1412, 5e-5, 2008.59, 0.005);
    assert_true(s.mesh.nstages == 1 && s.mesh.stage[0].intervals == 25 && s.mesh.stages_used);
    hgv_entry_solution_free(&s);
    free(p);
    solve_file_with("shuttle-max-crossrange-heat.ini", 1e-6, hgv_method_radau(4), 25, &p, &s);
    check_refined_from(&s, 25, 30.6255, 5e-5, 2198.67, 0.05);
    hgv_entry_solution_free(&s);
    free(p);
}

/* The same by hp refinement (mesh.h), degrees raised up to 10: the same
 * published digits, with fewer points than intervals only split (the
 * above: 313 and 285). Found: 25 intervals, 176 points, 34.1411844 deg;
 * 31 intervals, 207 points, 30.6254792 deg. */
static void test_shuttle_radau_hp(void **state)
{
    (void)state;
    hgv_problem *p;
    hgv_entry_solution s;
    const char *file[2] = {"shuttle-max-crossrange.ini", "shuttle-max-crossrange-heat.ini"};
    const double lat[2] = {34.1412, 30.6255}, tf[2] = {2008.59, 2198.67}, tf_tol[2] = {0.005, 0.05};
    const int h_points[2] = {313, 285};
    mesh_max_degree = 10;
    for (int k = 0; k < 2; k++) {
        solve_file_with(file[k], 1e-6, hgv_method_radau(4), 25, &p, &s);
        check_refined_from(&s, 25, lat[k], 5e-5, tf[k], tf_tol[k]);
        int raised = 0;
        for (int j = 0; j < s.r.intervals; j++) raised |= hgv_colloc_result_degree(&s.r, j) > 4;
        assert_true(raised && s.r.npoints < h_points[k]);
        hgv_entry_solution_free(&s);
        free(p);
    }
    mesh_max_degree = 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shuttle_no_heat_limit),
        cmocka_unit_test(test_shuttle_heat_limit),
        cmocka_unit_test(test_shuttle_refined),
        cmocka_unit_test(test_shuttle_heat_limit_refined),
        cmocka_unit_test(test_shuttle_radau_refined),
        cmocka_unit_test(test_shuttle_radau_hp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
