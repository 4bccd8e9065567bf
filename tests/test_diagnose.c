/* Failure diagnosis of the re-entry optimiser (entry.h, "Failure
 * diagnosis"): each failure class of hgv-a1-max-range.ini (and the Shuttle
 * with its heat limit) made to fail in one way, asserting the status, the
 * stage, the constraint named, where and by how much — the sizes against
 * the physics computed here independently — and that nothing pretends to
 * be a solution. */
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

#define DEG (M_PI / 180.0)
#define PROBLEMS HGV_SOURCE_DIR "/problems/"

/* HGV-A1 (hgv-a1-max-range.ini): entry 80 km, 6500 m/s; exponential
 * atmosphere 1.225 kg/m3, 7500 m; Sutton-Graves k = 1.83e-4, R_n = 0.5 m;
 * m = 1500 kg, S = 4 m2, C_D = 0.05 + 0.8 C_L^2; inverse-square gravity. */
#define MU 3.986004418e14
#define RE 6371e3
static double rho_at(double h)
{
    return 1.225 * exp(-h / 7500.0);
}
static double energy(double h, double v)
{
    return 0.5 * v * v - MU / (RE + h);
} /* [J/kg] */

/* text with each old[i] (which must occur exactly once) replaced by new[i]. */
static char *edit(const char *name, int n, const char *const *old, const char *const *rep)
{
    char path[512];
    snprintf(path, sizeof path, PROBLEMS "%s", name);
    char *t = hgv_test_slurp(path, NULL);
    assert_non_null(t);
    for (int i = 0; i < n; i++) {
        char *at = strstr(t, old[i]);
        if (!at || strstr(at + 1, old[i])) fail_msg("'%s' is not in %s exactly once", old[i], name);
        size_t lo = strlen(old[i]), ln = strlen(rep[i]);
        char *out = calloc(1, strlen(t) + ln + 1);
        assert_non_null(out);
        memcpy(out, t, (size_t)(at - t));
        memcpy(out + (at - t), rep[i], ln);
        strcpy(out + (at - t) + ln, at + lo);
        free(t);
        t = out;
    }
    return t;
}

static hgv_problem *variant(const char *name, int n, const char *const *old, const char *const *rep)
{
    char *t = edit(name, n, old, rep);
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_non_null(p);
    if (hgv_problem_parse(t, name, p, &err)) fail_msg("variant of %s: %s", name, err.message);
    free(t);
    return p;
}

/* Solve p as hgv solve would; returns the status, s and err filled. */
static hgv_status run(const hgv_problem *p, int intervals, hgv_entry_solution *s, hgv_error *err)
{
    hgv_entry_options o;
    hgv_entry_options_default(p, &o);
    if (intervals) o.intervals = intervals;
    hgv_status st = hgv_entry_solve(p, &o, s, err);
    if (st) print_message("  %s: %s\n", hgv_status_str(st), err->message);
    return st;
}

static void has(const char *text, const char *what)
{
    if (!strstr(text, what)) fail_msg("'%s' does not say '%s'", text, what);
}

/* A failure found before Ipopt ran: the status, its diagnosis, the same
 * sentence in err and in the record, no result. hgv_entry_precheck alone
 * finds it too, except a failure at the initial guess (of the solve). */
static void precheck_failure(const hgv_problem *p, hgv_status want, const char *constraint,
                             hgv_entry_solution *s)
{
    hgv_error err;
    assert_int_equal(run(p, 0, s, &err), want);
    assert_int_equal(s->status, want);
    assert_int_equal(s->diagnosis.stage, HGV_DIAG_PRECHECK);
    assert_string_equal(s->diagnosis.constraint, constraint);
    assert_string_equal(s->diagnosis.message, err.message);
    assert_int_equal(s->r.npoints, 0); /* Ipopt never ran */
    assert_string_equal(s->r.ipopt_status_name ? s->r.ipopt_status_name : "Not_Run", "Not_Run");
    hgv_status alone = strstr(err.message, "initial guess") ? HGV_OK : want;
    assert_int_equal(hgv_entry_precheck(p, NULL, &err), alone);
}

/* ---- before Ipopt -------------------------------------------------------------------------- */

/* q at the entry state, 0.3798 MW/m2, does not depend on the control
 * (Sutton-Graves); a 0.3 MW/m2 limit is broken at t = 0 whatever the
 * vehicle does. Value to 1e-9 relative (the same formula in other hands). */
static void test_heat_at_entry(void **state)
{
    (void)state;
    const char *o[] = {"heat_flux = 5 MW/m2"}, *r[] = {"heat_flux = 0.3 MW/m2"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "heat flux", &s);
    double q0 = 1.83e-4 * sqrt(rho_at(80e3) / 0.5) * pow(6500.0, 3); /* 3.798e5 W/m2 */
    assert_true(fabs(s.diagnosis.value - q0) < 1e-9 * q0);
    assert_true(s.diagnosis.limit == 0.3e6 && fabs(s.diagnosis.excess - (q0 - 0.3e6)) < 1e-9 * q0);
    assert_true(s.diagnosis.time == 0.0);
    assert_string_equal(s.diagnosis.unit, "W/m2");
    has(s.diagnosis.message, "entry state already exceeds the heat flux limit");
    has(s.diagnosis.message, "0.3798 MW/m2 at t = 0");
    has(s.diagnosis.message, "against 0.3 MW/m2");
    hgv_entry_solution_free(&s);
    free(p);
}

/* Per leg: the entry state is the first leg's, so its [phase] limit is
 * the one the entry check holds it to, and the final box the last leg's.
 * The same 0.3798 MW/m2 at t = 0 against a first leg of 0.3 MW/m2 under
 * a loose [limits] is infeasible; under a 0.3 MW/m2 [limits] with the
 * first leg unlimited (none) it is not (the end's q is below 0.3 MW/m2). */
static void test_heat_at_entry_per_leg(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    p->limit[HGV_P_HEAT] = 5e6;
    p->nphases = 2;
    for (int k = 0; k < 2; k++) {
        memset(&p->phases[k], 0, sizeof p->phases[k]);
        snprintf(p->phases[k].name, sizeof p->phases[k].name, "leg%d", k);
        for (int q = 0; q < HGV_NP; q++)
            p->phases[k].limit[q] = NAN;
    }
    p->phases[0].limit[HGV_P_HEAT] = 0.3e6;
    hgv_entry_diagnosis d;
    hgv_error err;
    assert_int_equal(hgv_entry_precheck(p, &d, &err), HGV_ERR_INFEASIBLE);
    assert_string_equal(d.constraint, "heat flux");
    assert_true(d.limit == 0.3e6 && d.time == 0.0);
    p->limit[HGV_P_HEAT] = 0.3e6, p->phases[0].limit[HGV_P_HEAT] = INFINITY;
    assert_int_equal(hgv_entry_precheck(p, &d, &err), HGV_OK);
    p->nphases = 0; /* one leg: [limits] again */
    assert_int_equal(hgv_entry_precheck(p, &d, &err), HGV_ERR_INFEASIBLE);
    free(p);
}

/* The load factor depends on the control: its least value over C_L in
 * [0, 0.5] at the entry state is at C_L = 0, n = qbar S C_D0 / (m g0) =
 * 8.20e-3; a 0.005 g limit is infeasible, and the diagnosis reports that
 * minimum (1e-9 relative: golden section to 3e-13 of the range). A limit
 * just above it (1.01 n) passes the entry check and fails on the final
 * conditions instead (25 km, 1500 m/s: n >= 0.668 g). */
static void test_load_factor_at_entry(void **state)
{
    (void)state;
    const char *o[] = {"load_factor = 8 g"}, *r[] = {"load_factor = 0.005 g"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "load factor", &s);
    double n0 = 0.5 * rho_at(80e3) * 6500.0 * 6500.0 * 4.0 * 0.05 / (1500.0 * 9.80665);
    assert_true(fabs(s.diagnosis.value - n0) < 1e-9 * n0);
    has(s.diagnosis.message, "lift-coefficient control in [0, 0.5]");
    hgv_entry_solution_free(&s);
    hgv_entry_diagnosis d;
    hgv_error err;
    p->limit[HGV_P_LOAD] = 1.01 * n0;
    assert_int_equal(hgv_entry_precheck(p, &d, &err), HGV_ERR_INFEASIBLE);
    has(d.message, "final conditions force the load factor");
    double nf = 0.5 * rho_at(25e3) * 1500.0 * 1500.0 * 4.0 * 0.05 / (1500.0 * 9.80665);
    assert_true(fabs(d.value - nf) < 1e-9 * nf);
    free(p);
}

/* Ending at 7000 m/s from 6500 m/s: E_f >= 7000^2/2 - mu/(R + 25 km) is
 * 2.84 MJ/kg above the entry energy, and drag (C_D > 0) only removes it. */
static void test_unreachable_energy(void **state)
{
    (void)state;
    const char *o[] = {"velocity = 1500 m/s"}, *r[] = {"velocity = 7000 m/s"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "final specific energy", &s);
    double e0 = energy(80e3, 6500.0), ef = energy(25e3, 7000.0);
    assert_true(fabs(s.diagnosis.value - ef) < 1e-9 * fabs(ef) &&
                fabs(s.diagnosis.limit - e0) < 1e-9 * fabs(e0));
    assert_true(fabs(s.diagnosis.excess - (ef - e0)) < 1e-6 * (ef - e0));
    has(s.diagnosis.message, "cannot be reached");
    has(s.diagnosis.message, "drag only takes energy away");
    hgv_entry_solution_free(&s);
    free(p);
}

/* final_time_max = 5 s: 55 km of descent at no more than the speed the
 * entry energy allows at the ground, sqrt(2 (E0 + mu / R)) = 6618 m/s,
 * takes at least 8.31 s. */
static void test_unreachable_in_time(void **state)
{
    (void)state;
    const char *o[] = {"final_time_min = 100 s", "final_time_max = 10000 s"};
    const char *r[] = {"final_time_min = 1 s", "final_time_max = 5 s"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 2, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "final-time upper bound", &s);
    double tmin = 55e3 / sqrt(2.0 * (energy(80e3, 6500.0) + MU / RE));
    assert_true(fabs(s.diagnosis.value - tmin) < 1e-9 * tmin && s.diagnosis.limit == 5.0);
    has(s.diagnosis.message, "final_time_max = 5 s");
    hgv_entry_solution_free(&s);
    free(p);
}

/* Ending at 0 km and 6000 m/s forces q >= 1.83e-4 sqrt(1.225 / 0.5)
 * 6000^3 = 61.9 MW/m2 at the end, above 5 MW/m2, whatever the control. */
static void test_final_conditions_force_limit(void **state)
{
    (void)state;
    const char *o[] = {"altitude = 25 km\nvelocity = 1500 m/s"},
               *r[] = {"altitude = 0 km\nvelocity = 6000 m/s"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "heat flux", &s);
    double qf = 1.83e-4 * sqrt(1.225 / 0.5) * pow(6000.0, 3);
    assert_true(fabs(s.diagnosis.value - qf) < 1e-9 * qf && isnan(s.diagnosis.time));
    has(s.diagnosis.message, "final conditions force the heat flux above its limit");
    hgv_entry_solution_free(&s);
    free(p);
}

/* Bounds the parser accepts (|gamma| < 90 deg) but the solver's safety
 * bound |gamma| <= 89 deg (entry.h) does not: at the end, and at the
 * start. */
static void test_contradictory_bounds(void **state)
{
    (void)state;
    const char *o[] = {"velocity = 1500 m/s\n"},
               *r[] = {"velocity = 1500 m/s\nflight_path_angle_min = 89.5 deg\n"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_INFEASIBLE, "flight-path angle", &s);
    has(s.diagnosis.message, "final flight-path angle >= 89.5 deg");
    has(s.diagnosis.message, "-89 deg .. 89 deg");
    assert_true(fabs(s.diagnosis.value - 89.5 * DEG) < 1e-12 && fabs(s.diagnosis.limit - 89.0 * DEG) < 1e-12);
    hgv_entry_solution_free(&s);
    free(p);
    const char *o2[] = {"flight_path_angle = -2 deg"}, *r2[] = {"flight_path_angle = -89.5 deg"};
    p = variant("hgv-a1-max-range.ini", 1, o2, r2);
    precheck_failure(p, HGV_ERR_INFEASIBLE, "flight-path angle", &s);
    has(s.diagnosis.message, "initial flight-path angle = -89.5 deg");
    assert_true(s.diagnosis.time == 0.0);
    hgv_entry_solution_free(&s);
    free(p);
}

/* A final altitude of -6000 km (allowed: above the planet's centre) makes
 * the straight-line guess dive to where exp(-h/H) overflows: a non-finite
 * model value at the initial guess, named with its point and time. */
static void test_nan_at_guess(void **state)
{
    (void)state;
    const char *o[] = {"altitude = 25 km\n"}, *r[] = {"altitude = -6000 km\n"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    precheck_failure(p, HGV_ERR_EVAL, "load factor", &s);
    has(s.diagnosis.message, "non-finite load factor");
    has(s.diagnosis.message, "of the initial guess (collocation point ");
    assert_true(s.diagnosis.time > 0.0 && s.diagnosis.time < p->time_guess);
    hgv_entry_solution_free(&s);
    free(p);
}

/* ---- after Ipopt ------------------------------------------------------------------------------ */

/* max_iter = 5: HGV_ERR_ITERATION_LIMIT, the largest remaining violation
 * named with its time, a positive excess in its unit, no solution values
 * (the objective value is the last iterate's, not reported as a result). */
static void test_iteration_limit(void **state)
{
    (void)state;
    const char *o[] = {"recheck_path_tolerance = 0.01\n"},
               *r[] = {"recheck_path_tolerance = 0.01\n[ipopt]\nmax_iter = 5\n"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    hgv_error err;
    assert_int_equal(run(p, 0, &s, &err), HGV_ERR_ITERATION_LIMIT);
    assert_int_equal(s.diagnosis.stage, HGV_DIAG_SOLVE);
    assert_string_equal(s.r.ipopt_status_name, "Maximum_Iterations_Exceeded");
    has(err.message, "iteration limit");
    has(err.message, "the largest remaining violation: ");
    has(err.message, s.diagnosis.constraint);
    assert_true(s.diagnosis.excess > 0.0 && s.diagnosis.time >= 0.0 && s.diagnosis.time <= s.r.tf);
    assert_true(s.diagnosis.unit[0] != '\0');
    assert_int_equal(s.has_recheck, 0);
    hgv_entry_solution_free(&s);
    free(p);
}

/* A final longitude of 100 deg is beyond HGV-A1's reach (78 deg at the
 * optimum): no precheck sees it, Ipopt finds the problem infeasible, and
 * the diagnosis names the constraint left violated at its last point. */
static void test_infeasible_by_ipopt(void **state)
{
    (void)state;
    const char *o[] = {"velocity = 1500 m/s\n"}, *r[] = {"velocity = 1500 m/s\nlongitude = 100 deg\n"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    hgv_error err;
    assert_int_equal(hgv_entry_precheck(p, NULL, &err), HGV_OK);
    assert_int_equal(run(p, 0, &s, &err), HGV_ERR_INFEASIBLE);
    assert_int_equal(s.diagnosis.stage, HGV_DIAG_SOLVE);
    assert_string_equal(s.r.ipopt_status_name, "Infeasible_Problem_Detected");
    has(err.message, "the largest remaining violation: ");
    assert_true(s.diagnosis.excess > 0.0);
    hgv_entry_solution_free(&s);
    free(p);
}

/* The recheck (test_entry.c: N = 25 misses 1e-3 on the final state): the
 * message names the worst component, tf and the sizes. With a loose final
 * tolerance and a tiny path tolerance the Shuttle's heat limit (re-flown
 * excess 0.21 % at N = 100) fails instead: the message names the heat
 * flux, the time of its peak and the excess. */
static void test_recheck_failures(void **state)
{
    (void)state;
    hgv_problem *p = variant("hgv-a1-max-range.ini", 0, NULL, NULL);
    hgv_entry_solution s;
    hgv_error err;
    assert_int_equal(run(p, 25, &s, &err), HGV_ERR_RECHECK);
    assert_int_equal(s.diagnosis.stage, HGV_DIAG_RECHECK);
    assert_string_equal(s.diagnosis.constraint, "re-flown final state");
    has(err.message, "at tf = ");
    has(err.message, "worst in altitude");
    assert_true(s.diagnosis.value > p->recheck_tolerance && fabs(s.diagnosis.time - s.r.tf) < 1e-6);
    hgv_entry_solution_free(&s);
    free(p);
    const char *o[] = {"recheck_step = 0.05 s"},
               *r[] = {"recheck_step = 0.05 s\nrecheck_tolerance = 1\nrecheck_path_tolerance = 1e-6"};
    p = variant("shuttle-max-crossrange-heat.ini", 1, o, r);
    assert_int_equal(run(p, 0, &s, &err), HGV_ERR_RECHECK);
    assert_string_equal(s.diagnosis.constraint, "heat flux");
    has(err.message, "the re-flown heat flux reaches ");
    assert_true(s.diagnosis.time > 0.0 && s.diagnosis.time < s.r.tf);
    assert_true(s.diagnosis.value > p->limit[HGV_P_HEAT] &&
                fabs(s.diagnosis.value - s.recheck.peak[HGV_P_HEAT]) < 1e-9);
    assert_true(s.diagnosis.excess / p->limit[HGV_P_HEAT] > 1e-6 && s.diagnosis.excess / p->limit[HGV_P_HEAT] < 0.01);
    hgv_entry_solution_free(&s);
    free(p);
}

/* Refinement that cannot meet its tolerance in one pass. */
static void test_mesh_not_met(void **state)
{
    (void)state;
    const char *o[] = {"recheck_path_tolerance = 0.01\n"},
               *r[] = {"recheck_path_tolerance = 0.01\nmesh_tolerance = 1e-9\nmesh_max_passes = 1\n"};
    hgv_problem *p = variant("hgv-a1-max-range.ini", 1, o, r);
    hgv_entry_solution s;
    hgv_error err;
    assert_true(p->mesh_tolerance == 1e-9 && p->mesh_max_passes == 1);
    assert_int_equal(run(p, 0, &s, &err), HGV_ERR_NOT_CONVERGED);
    assert_int_equal(s.diagnosis.stage, HGV_DIAG_MESH);
    assert_int_equal(s.solve_status, HGV_OK); /* the NLP itself converged */
    has(err.message, "mesh_max_passes reached");
    assert_true(s.diagnosis.value > 1e-9 && s.diagnosis.limit == 1e-9 && s.diagnosis.time >= 0.0);
    hgv_entry_solution_free(&s);
    free(p);
}

/* A solve that works has no diagnosis. */
static void test_success_has_none(void **state)
{
    (void)state;
    hgv_problem *p = variant("hgv-a1-max-range.ini", 0, NULL, NULL);
    hgv_entry_solution s;
    hgv_error err;
    assert_int_equal(run(p, 0, &s, &err), HGV_OK);
    assert_int_equal(s.diagnosis.stage, HGV_DIAG_NONE);
    assert_true(s.mesh.npasses == 1 && s.mesh.pass[0].max_error > 0.0 && !s.mesh.met);
    assert_int_equal(hgv_entry_precheck(p, NULL, &err), HGV_OK);
    hgv_entry_solution_free(&s);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heat_at_entry),
        cmocka_unit_test(test_heat_at_entry_per_leg),
        cmocka_unit_test(test_load_factor_at_entry),
        cmocka_unit_test(test_unreachable_energy),
        cmocka_unit_test(test_unreachable_in_time),
        cmocka_unit_test(test_final_conditions_force_limit),
        cmocka_unit_test(test_contradictory_bounds),
        cmocka_unit_test(test_nan_at_guess),
        cmocka_unit_test(test_iteration_limit),
        cmocka_unit_test(test_infeasible_by_ipopt),
        cmocka_unit_test(test_recheck_failures),
        cmocka_unit_test(test_mesh_not_met),
        cmocka_unit_test(test_success_has_none),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
