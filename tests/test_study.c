/* Studies (study.h): shards cover every point once in whole chains, hashes
 * follow the chain, the manifest and records round-trip, the runner
 * resumes and gives the same records in one process and in several,
 * footprint polygons and symmetry, sweep slopes against known functions,
 * and the warm start of entry.h against a cold start. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "hgvopt/study.h"
#include "test_helpers.h"


static hgv_sweep_axis axis(const char *key, double from, double to, int steps)
{
    hgv_sweep_axis a;
    memset(&a, 0, sizeof a);
    snprintf(a.key, sizeof a.key, "%s", key);
    a.from = from, a.to = to, a.steps = steps, a.unit_scale = 1.0;
    return a;
}

static char *temp_dir(void)
{
    char *d = malloc(64);
    snprintf(d, 64, "/tmp/hgv_test_study_XXXXXX");
    assert_non_null(mkdtemp(d));
    return d;
}

static void remove_tree(const char *d)
{
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", d);
    assert_int_equal(system(cmd), 0);
}

/* ---- shards ------------------------------------------------------------------------ */

/* Every point in exactly one shard, shards contiguous and in order, every
 * shard boundary at the start of a chain: for 1 .. 9 shards of a 4 x 5 grid
 * cut into chains of 2 (three per row). */
static void test_shards_cover_whole_chains(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax[2] = {axis("vehicle.mass", 1400, 1700, 4), axis("limits.heat_flux", 2e6, 6e6, 5)};
    hgv_study s;
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, ax, 2, 2, &err), HGV_OK);
    assert_int_equal(s.npoints, 20);
    assert_int_equal(hgv_study_nchains(&s), 12); /* rows of 5: chains of 2, 2, 1 */
    for (int n = 1; n <= 9; n++) {
        int next = 0;
        for (int k = 1; k <= n; k++) {
            int first, end;
            hgv_study_shard_range(&s, k, n, &first, &end);
            if (first == end) continue; /* more shards than chains: some are empty */
            assert_int_equal(first, next);
            assert_true(s.points[first].chain_start);
            next = end;
        }
        assert_int_equal(next, s.npoints);
    }
    /* the values: row-major, the last axis innermost, ends exact */
    assert_string_equal(s.points[7].ov[0].key, "vehicle.mass");
    assert_true(s.points[7].ov[0].value == 1500.0 && s.points[7].ov[1].value == 4e6);
    assert_true(s.points[19].ov[0].value == 1700.0 && s.points[19].ov[1].value == 6e6);
    hgv_study_free(&s);
    free(p);
}

/* ---- hashes and the manifest -------------------------------------------------------- */

static void test_hash_follows_the_chain(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 2e6, 6e6, 6);
    hgv_study s;
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 3, &err), HGV_OK); /* chains 0-2, 3-5 */
    char h[6][HGV_STUDY_HASH_LEN], g[HGV_STUDY_HASH_LEN];
    for (int i = 0; i < 6; i++)
        hgv_study_point_hash(&s, i, h[i]);
    s.points[1].ov[0].value = 2.5e6; /* point 1 changes: 1 and 2 (its chain after it) change */
    for (int i = 0; i < 6; i++) {
        hgv_study_point_hash(&s, i, g);
        assert_int_equal(strcmp(g, h[i]) != 0, i == 1 || i == 2);
    }
    s.points[1].ov[0].value = 2.8e6; /* back: the same hashes (they depend on values only) */
    for (int i = 0; i < 6; i++)
        hgv_study_point_hash(&s, i, g), assert_string_equal(g, h[i]);
    s.intervals += 1; /* a solve setting changes every point */
    for (int i = 0; i < 6; i++)
        hgv_study_point_hash(&s, i, g), assert_string_not_equal(g, h[i]);
    hgv_study_free(&s);
    free(p);
}

static void test_manifest_round_trip(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_study s, t;
    hgv_error err;
    hgv_sweep_axis ax = axis("final.altitude", 24e3, 26e3, 3);
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 0, &err), HGV_OK);
    s.method = HGV_METHOD_TRAPEZOIDAL, s.intervals = 17, s.warm_multipliers = 1;
    char *dir = temp_dir();
    assert_int_equal(hgv_study_write_manifest(&s, dir, &err), HGV_OK);
    hgv_study_record *recs;
    int missing;
    const char *dirs[1] = {dir};
    assert_int_equal(hgv_study_load(dirs, 1, &t, &recs, &missing, &err), HGV_OK);
    char a[HGV_STUDY_HASH_LEN], b[HGV_STUDY_HASH_LEN];
    hgv_study_hash(&s, a), hgv_study_hash(&t, b);
    assert_string_equal(a, b);
    assert_int_equal(missing, 3);
    assert_int_equal(t.method, HGV_METHOD_TRAPEZOIDAL);
    assert_int_equal(t.intervals, 17);
    assert_true(t.points[2].ov[0].value == 26e3);
    hgv_study_records_free(&recs);
    hgv_study_free(&t);
    hgv_study_free(&s);
    remove_tree(dir);
    free(dir);
    free(p);
}

/* ---- the runner on law flights (milliseconds each) ----------------------------------- */

static void read_all(const char *dir, hgv_study *s, hgv_study_record **recs, int *missing)
{
    const char *dirs[1] = {dir};
    hgv_error err;
    assert_int_equal(hgv_study_load(dirs, 1, s, recs, missing, &err), HGV_OK);
}

/* A comparison without its optimum: the seven law flights. */
static void flights_study(hgv_study *s, const hgv_problem *p)
{
    hgv_error err;
    assert_int_equal(hgv_compare_build(s, p, &err), HGV_OK);
    s->npoints--; /* drop the solve: this test is about the runner */
}

static void test_run_resume_and_jobs(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_study s, t1, t2;
    flights_study(&s, p);
    char *d1 = temp_dir(), *d2 = temp_dir();
    hgv_study_run_options o;
    hgv_study_stats st;
    hgv_error err;
    hgv_study_run_options_default(&o);
    o.stop_after = 3; /* an interrupted run */
    assert_int_equal(hgv_study_run(&s, p, d1, &o, &st, &err), HGV_OK);
    assert_true(st.stopped);
    assert_int_equal(st.evaluated, 3);
    o.stop_after = 0; /* resumed: the three are kept, not flown again */
    assert_int_equal(hgv_study_run(&s, p, d1, &o, &st, &err), HGV_OK);
    assert_int_equal(st.kept, 3);
    assert_int_equal(st.evaluated, s.npoints - 3);
    o.jobs = 3; /* the same study in three processes */
    assert_int_equal(hgv_study_run(&s, p, d2, &o, &st, &err), HGV_OK);
    assert_int_equal(st.evaluated, s.npoints);
    hgv_study_record *r1, *r2;
    int m1, m2;
    read_all(d1, &t1, &r1, &m1);
    read_all(d2, &t2, &r2, &m2);
    assert_int_equal(m1 + m2, 0);
    for (int i = 0; i < s.npoints; i++) { /* deterministic flights: equal to the bit */
        assert_true(r1[i].downrange == r2[i].downrange && r1[i].final_time == r2[i].final_time);
        assert_true(r1[i].c[HGV_P_HEAT].peak == r2[i].c[HGV_P_HEAT].peak);
        assert_int_equal(r1[i].status, HGV_OK);
    }
    /* another study in the same directory is refused */
    hgv_study other;
    flights_study(&other, p);
    other.points[0].chain_start = 1, other.intervals = 3;
    assert_int_equal(hgv_study_run(&other, p, d1, &o, &st, &err), HGV_ERR_INPUT);
    hgv_study_free(&other);
    hgv_study_records_free(&r1), hgv_study_records_free(&r2);
    hgv_study_free(&t1), hgv_study_free(&t2), hgv_study_free(&s);
    remove_tree(d1), remove_tree(d2);
    free(d1), free(d2), free(p);
}

/* ---- infeasible points implied by a looser one ------------------------------------------ */

/* Nesting of the feasible sets: a point is tighter than another when its
 * path limits are no looser and every other override is equal. A 3 x 3
 * grid of vehicle.mass x limits.heat_flux (a chain per mass row), the
 * directions of a footprint (another action each). */
static void test_point_tighter(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax[2] = {axis("vehicle.mass", 1400, 1600, 3), axis("limits.heat_flux", 3e6, 1e6, 3)};
    hgv_study s, f;
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, ax, 2, 0, &err), HGV_OK);
    for (int i = 0; i < 9; i++)
        for (int k = 0; k < 9; k++) /* point 3 m + q: mass m, heat-flux limit 3, 2, 1 MW/m2 at q = 0, 1, 2 */
            assert_int_equal(hgv_study_point_tighter(&s, i, k), i / 3 == k / 3 && i % 3 >= k % 3);
    hgv_sweep_axis dq = axis("limits.dynamic_pressure", 5e4, 4e4, 2), mass = axis("vehicle.mass", 1600, 1400, 2);
    hgv_study q, m;
    assert_int_equal(hgv_sweep_build(&q, p, &dq, 1, 0, &err), HGV_OK);
    assert_int_equal(hgv_sweep_build(&m, p, &mass, 1, 0, &err), HGV_OK);
    assert_true(hgv_study_point_tighter(&q, 1, 0) && !hgv_study_point_tighter(&q, 0, 1));
    assert_true(!hgv_study_point_tighter(&m, 1, 0) && !hgv_study_point_tighter(&m, 0, 1)); /* not a limit */
    assert_int_equal(hgv_footprint_build(&f, p, 4, 0, &err), HGV_OK);
    assert_true(!hgv_study_point_tighter(&f, 1, 0) && hgv_study_point_tighter(&f, 1, 1));
    hgv_study_free(&s), hgv_study_free(&q), hgv_study_free(&m), hgv_study_free(&f);
    free(p);
}

/* Study s run twice: into d[0] as it is, into d[1] solving every point
 * (infer SOLVE_ALL); t[k] and r[k] read back from d[k] (no point missing). */
static void run_twice(const hgv_study *s, const hgv_problem *p, char *d[2], hgv_study t[2],
                      hgv_study_record *r[2])
{
    hgv_study_run_options o;
    hgv_study_stats st;
    hgv_error err;
    hgv_study_run_options_default(&o);
    for (int k = 0; k < 2; k++) {
        hgv_study every = *s; /* shares the points: not freed */
        if (k) every.infer = HGV_STUDY_INFER_SOLVE_ALL;
        d[k] = temp_dir();
        assert_int_equal(hgv_study_run(&every, p, d[k], &o, &st, &err), HGV_OK);
        int missing;
        read_all(d[k], &t[k], &r[k], &missing);
        assert_int_equal(missing, 0);
    }
}

static void free_twice(char *d[2], hgv_study t[2], hgv_study_record *r[2])
{
    for (int k = 0; k < 2; k++) {
        hgv_study_records_free(&r[k]);
        hgv_study_free(&t[k]);
        remove_tree(d[k]);
        free(d[k]);
    }
}

/* HGV-A1 on 20 intervals, heat-flux limit swept down from 1.6 to 1.0
 * MW/m2 in one chain, infeasible points implied (not a default): from 1.2
 * MW/m2 on Ipopt finds no trajectory that meets the limit. The run records
 * the first infeasible point solved and the tighter two implied (not
 * solved, 0 iterations); solving every point, Ipopt finds those two
 * infeasible itself, and the other points are the same to the bit (the
 * implied points do not move the chain's warm start). Resuming the
 * directory the other way is refused. */
static void test_sweep_implies_infeasible(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 1.6e6, 1.0e6, 7);
    hgv_study s, t[2];
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 0, &err), HGV_OK);
    assert_int_equal(s.infer, HGV_STUDY_INFER_OPTIMUM); /* a sweep's default: infeasible points not implied */
    s.intervals = 20, s.recheck = 0, s.infer = HGV_STUDY_INFER_INFEASIBLE;
    char *d[2];
    hgv_study_record *r[2], *r1, *r2;
    run_twice(&s, p, d, t, r);
    r1 = r[0], r2 = r[1];
    for (int i = 0; i < 4; i++) {
        assert_int_equal(r1[i].status, HGV_OK);
        assert_true(r1[i].objective_value == r2[i].objective_value && r1[i].iterations == r2[i].iterations);
    }
    assert_int_equal(r1[4].status, HGV_ERR_INFEASIBLE);
    assert_int_equal(r1[4].implied_by, -1);
    assert_true(r1[4].iterations > 0 && r1[4].iterations == r2[4].iterations);
    for (int i = 5; i < 7; i++) {
        assert_int_equal(r1[i].status, HGV_ERR_INFEASIBLE);
        assert_int_equal(r1[i].implied_by, 4);
        assert_int_equal(r1[i].iterations, 0);
        assert_true(fabs(r1[i].c[HGV_P_HEAT].limit - (1.6e6 - 1e5 * i)) < 1e-3);
        assert_non_null(strstr(r1[i].message, "point 4"));
        assert_int_equal(r2[i].status, HGV_ERR_INFEASIBLE); /* Ipopt's own verdict agrees */
        assert_int_equal(r2[i].implied_by, -1);
        assert_true(r2[i].iterations > 0);
    }
    hgv_study_run_options o;
    hgv_study_stats st;
    hgv_study_run_options_default(&o);
    s.infer = HGV_STUDY_INFER_SOLVE_ALL; /* the directory of the other way is refused, naming the flag */
    assert_int_equal(hgv_study_run(&s, p, d[0], &o, &st, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "--imply-infeasible"));
    free_twice(d, t, r);
    hgv_study_free(&s);
    free(p);
}

/* The heat-flux limit swept down 3.0, 2.6, 2.2, 1.8 MW/m2 (HGV-A1 as
 * shipped, 100 intervals, re-flown): the optimum at 3.0 MW/m2 peaks near
 * 2.06 MW/m2, so the limit is inactive there and at 2.6 and 2.2 does not cut it:
 * those two are recorded as point 0's optimum, not solved. Solving every
 * point, each reaches that optimum again (1e-6 relative: Ipopt's tol 1e-8
 * on the scaled problem), and the 1.8 MW/m2 point, where the limit binds,
 * is the same optimum whichever start it had. */
static void test_sweep_implies_the_same_optimum(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 3.0e6, 1.8e6, 4);
    hgv_study s, t[2];
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 0, &err), HGV_OK);
    char *d[2];
    hgv_study_record *r[2], *r1, *r2;
    run_twice(&s, p, d, t, r);
    r1 = r[0], r2 = r[1];
    double J = r1[0].objective_value, peak = r1[0].c[HGV_P_HEAT].peak;
    assert_true(peak > 1.8e6 && peak < 2.2e6 && r1[0].c[HGV_P_HEAT].active_points == 0);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(r1[i].status, HGV_OK);
        assert_int_equal(r2[i].status, HGV_OK);
        assert_int_equal(r2[i].implied_by, -1);
        assert_true(fabs(r1[i].objective_value - r2[i].objective_value) < 1e-6 * fabs(J));
    }
    for (int i = 1; i <= 2; i++) {
        assert_int_equal(r1[i].implied_by, 0);
        assert_int_equal(r1[i].iterations, 0);
        assert_true(r1[i].objective_value == J && r1[i].c[HGV_P_HEAT].peak == peak);
        assert_true(fabs(r1[i].c[HGV_P_HEAT].limit - (3.0e6 - 0.4e6 * i)) < 1e-3);
        assert_true(r1[i].has_recheck && r1[i].recheck_passed && r1[i].recheck_path_excess == 0.0);
        assert_true(r2[i].iterations > 0);
    }
    assert_int_equal(r1[3].implied_by, -1); /* 1.8 MW/m2 cuts it: solved, from point 0 */
    assert_int_equal(r1[3].warm_from, 0);
    assert_true(r1[3].c[HGV_P_HEAT].active_points > 0 && r1[3].objective_value < J);
    free_twice(d, t, r);
    hgv_study_free(&s);
    free(p);
}

static void add_option(hgv_problem *p, const char *name, const char *value)
{
    hgv_solver_option *o = &p->solver_options[p->nsolver_options++];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "%s", name);
    o->type = HGV_OPT_STR;
    snprintf(o->sval, sizeof o->sval, "%s", value);
}

/* Iterations and objective of point `limit` solved on its own, cold, as a
 * 20-interval study point without recheck is. */
static void solve_alone(const hgv_problem *base, double limit, int *iterations, double *J)
{
    hgv_problem *q = malloc(sizeof *q);
    hgv_error err;
    hgv_entry_options o;
    hgv_entry_solution sol;
    *q = *base;
    assert_int_equal(hgv_problem_set_number(q, "limits.heat_flux", limit, &err), HGV_OK);
    hgv_entry_options_default(q, &o);
    o.intervals = 20, o.recheck = 0;
    assert_int_equal(hgv_entry_solve(q, &o, &sol, &err), HGV_ERR_INFEASIBLE);
    *iterations = sol.mesh.iterations_total, *J = sol.objective_value;
    hgv_entry_solution_free(&sol);
    free(q);
}

/* Up the heat-flux limit from 1.0 to 1.2 MW/m2 (infeasible both, 20
 * intervals): the second point, after an infeasible one, is solved as the
 * problem with Ipopt's expect_infeasible_problem = yes is, to the bit;
 * when the problem file sets that option itself, the file's value holds. */
static void test_after_an_infeasible_point(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 1.0e6, 1.2e6, 2);
    int it_plain, it_expect, it;
    double J_plain, J_expect;
    solve_alone(p, 1.2e6, &it_plain, &J_plain);
    hgv_problem *pe = malloc(sizeof *pe), *pn = malloc(sizeof *pn);
    *pe = *p, *pn = *p;
    add_option(pe, "expect_infeasible_problem", "yes");
    add_option(pn, "expect_infeasible_problem", "no");
    solve_alone(pe, 1.2e6, &it_expect, &J_expect);
    assert_true(it_expect != it_plain); /* the option changes Ipopt's path here */
    for (int file_sets_no = 0; file_sets_no <= 1; file_sets_no++) {
        hgv_problem *base = file_sets_no ? pn : p;
        hgv_study s, t;
        hgv_error err;
        assert_int_equal(hgv_sweep_build(&s, base, &ax, 1, 0, &err), HGV_OK);
        s.intervals = 20, s.recheck = 0;
        char *d = temp_dir();
        hgv_study_run_options o;
        hgv_study_stats st;
        hgv_study_run_options_default(&o);
        assert_int_equal(hgv_study_run(&s, base, d, &o, &st, &err), HGV_OK);
        hgv_study_record *r;
        int m;
        read_all(d, &t, &r, &m);
        assert_int_equal(r[0].status, HGV_ERR_INFEASIBLE);
        assert_int_equal(r[1].status, HGV_ERR_INFEASIBLE);
        assert_int_equal(r[1].implied_by, -1); /* looser than point 0: solved */
        it = r[1].iterations;
        assert_int_equal(it, file_sets_no ? it_plain : it_expect);
        assert_true(r[1].objective_value == (file_sets_no ? J_plain : J_expect));
        hgv_study_records_free(&r);
        hgv_study_free(&t), hgv_study_free(&s);
        remove_tree(d);
        free(d);
    }
    free(pe), free(pn), free(p);
}

/* ---- footprints ------------------------------------------------------------------------ */

static void test_footprint_symmetry(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_error err;
    assert_true(hgv_footprint_symmetric(p)); /* equator, due east, bank -90..90 deg, free latitude */
    hgv_problem q = *p;
    assert_int_equal(hgv_problem_set_number(&q, "initial.latitude", 0.1, &err), HGV_OK);
    assert_false(hgv_footprint_symmetric(&q));
    q = *p;
    assert_int_equal(hgv_problem_set_number(&q, "vehicle.bank_max", 1.0, &err), HGV_OK);
    assert_false(hgv_footprint_symmetric(&q));
    free(p);
}

/* Support points of a disc of radius r are on its circle: the polygon is
 * the regular m-gon inscribed in it, m = 2 (n - 1) for n directions over
 * 0 .. pi, of area (m / 2) r^2 sin(2 pi / m) by the shoelace formula. */
static void test_footprint_polygon_of_a_disc(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_study s;
    hgv_error err;
    int n = 7;
    assert_int_equal(hgv_footprint_build(&s, p, n, 0, &err), HGV_OK);
    hgv_study_record *recs = calloc((size_t)n, sizeof *recs);
    double r = 1000e3, c0 = 4000e3; /* centre at 4000 km downrange */
    for (int i = 0; i < n; i++) {
        recs[i].index = i, recs[i].present = 1, recs[i].status = HGV_OK;
        recs[i].downrange = c0 + r * cos(s.points[i].direction);
        recs[i].crossrange = r * sin(s.points[i].direction);
        recs[i].objective_value = recs[i].downrange;
    }
    double *xy;
    int nv, sym;
    assert_int_equal(hgv_footprint_polygon(&s, recs, &xy, &nv, &sym, &err), HGV_OK);
    int m = 2 * (n - 1);
    assert_true(sym);
    assert_int_equal(nv, m + 1); /* closed */
    assert_true(xy[0] == xy[2 * m] && xy[1] == xy[2 * m + 1]);
    double area = 0.0;
    for (int k = 0; k < m; k++)
        area += xy[2 * k] * xy[2 * k + 3] - xy[2 * k + 2] * xy[2 * k + 1];
    area = 0.5 * fabs(area);
    /* 1e-12: rounding of sums of O(1e13 m^2) terms */
    assert_true(fabs(area - 0.5 * m * r * r * sin(2 * M_PI / m)) < 1e-12 * r * r * m);
    for (int k = 1; k < n - 1; k++) /* the lower half: mirror images, in reverse order */
        assert_true(xy[2 * (m - k)] == xy[2 * k] && xy[2 * (m - k) + 1] == -xy[2 * k + 1]);
    hgv_footprint_polygon_free(&xy);
    free(recs);
    hgv_study_free(&s);
    free(p);
}

/* ---- sweep slopes ------------------------------------------------------------------------ */

/* Records of a 1-D sweep of limits.heat_flux with a maximised objective
 * O(v) = a v^2 + b v (the central difference of a quadratic is exact) and
 * multipliers giving dO/dv = mult_factor x the exact derivative. */
static hgv_study_record *quadratic_records(const hgv_study *s, double mult_factor)
{
    double a = -2e-8, b = 0.7;
    hgv_study_record *recs = calloc((size_t)s->npoints, sizeof *recs);
    for (int i = 0; i < s->npoints; i++) {
        double v = s->points[i].ov[0].value;
        hgv_study_record *r = &recs[i];
        r->index = i, r->present = 1, r->status = HGV_OK, r->minimise = 0;
        r->objective_value = a * v * v + b * v;
        for (int q = 0; q < HGV_NP; q++)
            r->c[q].limit = INFINITY;
        r->c[HGV_P_HEAT].limit = v;
        r->c[HGV_P_HEAT].dJ_dlimit = -mult_factor * (2 * a * v + b); /* J = -O */
    }
    return recs;
}

static void test_sweep_slopes_against_a_quadratic(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 1e6, 3e6, 5);
    hgv_study s;
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 0, &err), HGV_OK);
    hgv_sweep_slope sl[5];
    hgv_study_record *recs = quadratic_records(&s, 1.0);
    assert_int_equal(hgv_sweep_slopes(&s, recs, sl, &err), HGV_OK);
    for (int i = 1; i < 4; i++) { /* interior: central differences, exact for a quadratic */
        double v = s.points[i].ov[0].value, exact = 2 * -2e-8 * v + 0.7;
        assert_true(fabs(sl[i].fd - exact) < 1e-9 * fabs(exact) + 1e-12);
        assert_true(fabs(sl[i].multiplier - exact) < 1e-15 * fabs(exact) + 1e-15);
        assert_true(sl[i].checked && sl[i].agree);
    }
    free(recs);
    /* multipliers 30 % too large: above 5 % and above 2 x the error estimate
     * |s+ - s-| / 2 = |a| h = 1e-2 (against slopes ~0.6 .. 0.66) */
    recs = quadratic_records(&s, 1.3);
    assert_int_equal(hgv_sweep_slopes(&s, recs, sl, &err), HGV_OK);
    for (int i = 1; i < 4; i++)
        assert_true(sl[i].checked && !sl[i].agree);
    /* a point that did not converge has no slope and is no neighbour */
    recs[2].status = HGV_ERR_INFEASIBLE;
    assert_int_equal(hgv_sweep_slopes(&s, recs, sl, &err), HGV_OK);
    assert_false(sl[2].checked);
    assert_true(isnan(sl[2].fd));
    free(recs);
    hgv_study_free(&s);
    free(p);
}

/* The FD error estimate by hand: for O(v) = c v^3 + b v the central
 * difference over +-h errs by exactly c h^2 and over +-2h by 4 c h^2, so
 * Richardson's |D_h - D_2h| / 3 is c h^2 = 0.025 (h = 5e5 W/m2, c = 1e-13) at
 * the middle point, plus the objectives' noise 1e-8 (|O_-| + |O_+|) / 2h =
 * 2.8e-8 (1.1e-6 of it): 2e-6 relative. */
static void test_sweep_fd_error_on_a_cubic(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_sweep_axis ax = axis("limits.heat_flux", 1e6, 3e6, 5);
    hgv_study s;
    hgv_error err;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 0, &err), HGV_OK);
    const double c = 1e-13, b = 0.7, h = 5e5;
    hgv_study_record *recs = quadratic_records(&s, 1.0);
    for (int i = 0; i < s.npoints; i++) {
        double v = s.points[i].ov[0].value;
        recs[i].objective_value = c * v * v * v + b * v;
        recs[i].c[HGV_P_HEAT].dJ_dlimit = -(3 * c * v * v + b);
    }
    hgv_sweep_slope sl[5];
    assert_int_equal(hgv_sweep_slopes(&s, recs, sl, &err), HGV_OK);
    double v = s.points[2].ov[0].value, exact = 3 * c * v * v + b;
    hgv_test_close("central difference", sl[2].fd - exact, c * h * h, 1e-9, 0.0);
    hgv_test_close("Richardson's estimate", sl[2].fd_error, c * h * h, 2e-6, 0.0);
    free(recs);
    hgv_study_free(&s);
    free(p);
}

/* ---- warm start (entry.h) ------------------------------------------------------------------- */

/* Re-solving from the solution of a nearby problem (heat-flux limit 1.80
 * -> 1.85 MW/m^2, active) reaches the optimum of a cold solve in fewer
 * Ipopt iterations. 1e-6 relative: both stop at Ipopt's tol 1e-8 on the
 * scaled problem, well inside 1e-6 of the 8600 km downrange. */
static void test_warm_start_reaches_the_cold_optimum(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_error err;
    hgv_entry_options o;
    hgv_entry_solution a, cold, warm;
    assert_int_equal(hgv_problem_set_number(p, "limits.heat_flux", 1.80e6, &err), HGV_OK);
    hgv_entry_options_default(p, &o);
    o.intervals = 20, o.recheck = 0;
    assert_int_equal(hgv_entry_solve(p, &o, &a, &err), HGV_OK);
    assert_int_equal(hgv_problem_set_number(p, "limits.heat_flux", 1.85e6, &err), HGV_OK);
    assert_int_equal(hgv_entry_solve(p, &o, &cold, &err), HGV_OK);
    for (int mult = 0; mult <= 1; mult++) {
        o.warm = &a.r, o.warm_multipliers = mult;
        assert_int_equal(hgv_entry_solve(p, &o, &warm, &err), HGV_OK);
        assert_true(fabs(warm.objective_value - cold.objective_value) < 1e-6 * cold.objective_value);
        assert_true(warm.r.iterations < cold.r.iterations);
        hgv_entry_solution_free(&warm);
    }
    hgv_entry_solution_free(&a);
    hgv_entry_solution_free(&cold);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shards_cover_whole_chains),
        cmocka_unit_test(test_hash_follows_the_chain),
        cmocka_unit_test(test_manifest_round_trip),
        cmocka_unit_test(test_run_resume_and_jobs),
        cmocka_unit_test(test_point_tighter),
        cmocka_unit_test(test_sweep_implies_infeasible),
        cmocka_unit_test(test_sweep_implies_the_same_optimum),
        cmocka_unit_test(test_after_an_infeasible_point),
        cmocka_unit_test(test_footprint_symmetry),
        cmocka_unit_test(test_footprint_polygon_of_a_disc),
        cmocka_unit_test(test_sweep_slopes_against_a_quadratic),
        cmocka_unit_test(test_sweep_fd_error_on_a_cubic),
        cmocka_unit_test(test_warm_start_reaches_the_cold_optimum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
