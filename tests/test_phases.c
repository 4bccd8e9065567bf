/* Phases in the collocation core (colloc.h, "Phases") on a real problem.
 *
 * Split test: Betts' Space Shuttle maximum cross-range (problems/
 * shuttle-max-crossrange.ini) solved as one phase and as two, the first
 * ending where the speed reaches V*, the speed the one-phase optimum has
 * at about 60 % of its flight (the speed falls all along, which the test
 * checks, so the event happens once; the altitude, nearly flat there,
 * would let the two-phase solve end phase 1 at an earlier dip, another
 * local optimum). The one-phase optimum satisfies the condition anyway, so
 * the continuous problems have the same optimum; the discrete ones differ
 * by their meshes, so both are refined to a relative local error of 1e-7
 * (mesh.h). Asserted: the same objective (final latitude) to 1e-6
 * relative (measured: 1e-11); tf to 1e-5 (measured 5e-7: the latitude is
 * nearly stationary in tf at the optimum, so tf is the least determined
 * number); the phase boundary at the one-phase optimum's time of V* to
 * 0.5 s (V* is a collocation value, its time between points ~3 s apart);
 * the boundary point shared, with V*, and t increasing through it. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

#define MESH_TOL 1e-7
#define REL_TOL 1e-6

static void test_two_phase_split(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("shuttle-max-crossrange.ini");
    hgv_entry_options o;
    hgv_entry_solution one;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    o.mesh_tolerance = MESH_TOL;
    if (hgv_entry_solve(p, &o, &one, &err) != HGV_OK) fail_msg("one phase: %s", err.message);

    /* V* at the node nearest 60 % of tf */
    const hgv_colloc_result *r1 = &one.r;
    int q = 0;
    for (int k = 0; k < r1->npoints; k++)
        if (r1->is_node[k] && fabs(r1->t[k] - 0.6 * r1->tf) < fabs(r1->t[q] - 0.6 * r1->tf)) q = k;
    double vstar = r1->x[q * r1->nx + HGV_X_V], tstar = r1->t[q];
    for (int k = 1; k < r1->npoints; k++) /* the event happens once: the speed falls all along */
        if (!(r1->x[k * r1->nx + HGV_X_V] < r1->x[(k - 1) * r1->nx + HGV_X_V]))
            fail_msg("the one-phase speed does not fall at t = %g s", r1->t[k]);

    /* two phases: the first ends at V*, the second starts free there */
    hgv_entry *e = malloc(sizeof *e);
    hgv_ocp ph[2];
    assert_int_equal(hgv_entry_setup(p, o.scaling, e, &ph[0], &err), HGV_OK);
    ph[1] = ph[0];
    for (int i = 0; i < ph[0].nx; i++) {
        ph[0].xf_lo[i] = -INFINITY, ph[0].xf_hi[i] = INFINITY;
        ph[1].x0_lo[i] = -INFINITY, ph[1].x0_hi[i] = INFINITY;
    }
    ph[0].xf_lo[HGV_X_V] = ph[0].xf_hi[HGV_X_V] = vstar;
    int N[2] = {60, 40};
    hgv_colloc *c = NULL;
    if (hgv_colloc_create_phases(2, ph, o.method, N, NULL, &c, &err)) fail_msg("%s", err.message);
    /* the straight line of the one-phase solve, the boundary guessed at
     * 60 % of it (set_guess keeps the durations' proportions, colloc.h) */
    double t_end[2] = {0.6, 1.0}, t0 = 0.0, x0[HGV_JET_MAX] = {0}, u0[HGV_JET_MAX] = {0};
    assert_int_equal(hgv_colloc_set_guess_times(c, t_end, 1, &t0, x0, u0, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess_straight_line(p, e, c, &err), HGV_OK);
    hgv_mesh_options mo = {MESH_TOL, o.mesh_max_passes, o.mesh_max_intervals, o.coarse_intervals, 0, 0};

    hgv_colloc_result r2;
    hgv_mesh_history h;
    if (hgv_mesh_solve(&c, &mo, p->solver_options, p->nsolver_options, &r2, &h, &err))
        fail_msg("two phases: %s", err.message);
    assert_int_equal(r2.nphases, 2);
    assert_int_equal(hgv_colloc_get_nphases(c), 2);

    double lat1 = r1->x[(r1->npoints - 1) * r1->nx + HGV_X_PHI];
    double lat2 = r2.x[(r2.npoints - 1) * r2.nx + HGV_X_PHI];
    print_message("one phase: objective %.12g, latitude %.10f deg, tf %.6f s, %d intervals, %d iterations; two phases: objective %.12g, %.10f deg, "
                  "tf %.6f s, boundary %.4f s (V* reached at %.4f s), %d + %d intervals, %d iterations\n",
                  r1->objective, lat1 * 180 / M_PI, r1->tf, r1->intervals, one.mesh.iterations_total, r2.objective, lat2 * 180 / M_PI, r2.tf,
                  r2.phase_t[1], tstar, r2.phase_interval[1], r2.intervals - r2.phase_interval[1],
                  h.iterations_total);
    if (fabs(lat2 - lat1) > REL_TOL * fabs(lat1)) fail_msg("latitude %.12g vs %.12g", lat2, lat1);
    if (fabs(r2.objective - r1->objective) > REL_TOL * fabs(r1->objective))
        fail_msg("objective %.12g vs %.12g", r2.objective, r1->objective);
    if (fabs(r2.tf - r1->tf) > 1e-5 * r1->tf) fail_msg("tf %.9g vs %.9g", r2.tf, r1->tf);
    if (fabs(r2.phase_t[1] - tstar) > 0.5) fail_msg("boundary at %g s, V* at %g s", r2.phase_t[1], tstar);

    /* the boundary point: the speed V*, time increasing through it */
    int b = r2.phase_point[1];
    assert_true(b > 0 && b < r2.npoints - 1 && r2.is_node[b]);
    assert_true(fabs(r2.x[b * r2.nx + HGV_X_V] - vstar) <= 1e-6 * vstar);
    assert_true(fabs((r2.t[b]) - (r2.phase_t[1])) <= 1e-9 * r2.tf);
    for (int k = 1; k < r2.npoints; k++) assert_true(r2.t[k] > r2.t[k - 1]);
    assert_true(fabs((r2.t[r2.npoints - 1]) - (r2.tf)) <= 1e-9 * r2.tf);

    hgv_colloc_result_free(&r2);
    hgv_colloc_free(&c);
    hgv_entry_solution_free(&one);
    free(e);
    free(p);
}

/* Waypoint and phase numbers by name (problems/README.md, "Waypoints and
 * phases"): read, set, parsed with units, rejected when out of range (the
 * problem left as it was), and unknown names or a phase's intervals are
 * not numeric keys. */
static void test_waypoint_keys(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("cavh-waypoints.ini");
    hgv_error err;
    double v, deg = M_PI / 180.0;
    assert_int_equal(hgv_problem_get_number(p, "waypoint.bravo.altitude_max", &v, &err), HGV_OK);
    assert_true(v == 60e3);
    assert_int_equal(hgv_problem_parse_number(p, "waypoint.alpha.latitude", "1.5 deg", &v, &err), HGV_OK);
    assert_true(fabs(v - 1.5 * deg) < 1e-16);
    assert_int_equal(hgv_problem_set_number(p, "waypoint.alpha.latitude", v, &err), HGV_OK);
    assert_true(p->waypoints[0].latitude == v);
    assert_string_equal(hgv_problem_key_unit(p, "waypoint.alpha.capture_radius"), "m");
    assert_int_equal(hgv_problem_set_number(p, "waypoint.alpha.capture_radius", -1.0, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "waypoint.alpha.capture_radius");
    assert_true(p->waypoints[0].capture_radius == 1e3);
    assert_int_equal(hgv_problem_set_number(p, "waypoint.bravo.altitude_min", 70e3, &err), HGV_ERR_INPUT);
    assert_int_equal(hgv_problem_get_number(p, "waypoint.charlie.latitude", &v, &err), HGV_ERR_INPUT);
    free(p);
    p = hgv_test_problem("cavh-waypoints.ini");
    p->nphases = 1; /* one [phase first] as the file would give it */
    memset(&p->phases[0], 0, sizeof p->phases[0]);
    snprintf(p->phases[0].name, sizeof p->phases[0].name, "first");
    p->phases[0].limit[HGV_P_HEAT] = NAN;
    assert_int_equal(hgv_problem_parse_number(p, "phase.first.heat_flux", "7 MW/m2", &v, &err), HGV_OK);
    assert_int_equal(hgv_problem_set_number(p, "phase.first.heat_flux", v, &err), HGV_OK);
    assert_true(p->phases[0].limit[HGV_P_HEAT] == 7e6);
    assert_int_equal(hgv_problem_get_number(p, "phase.first.intervals", &v, &err), HGV_ERR_INPUT);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_phase_split),
        cmocka_unit_test(test_waypoint_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
