/* Warm-started chains of a study run (study.h): each point after a chain's
 * first starts from its converged predecessor, a chain's first from the
 * problem's guess, as the records' warm_from says. HGV-A1 maximum range,
 * four points along the final altitude cut into chains of 2, trapezoidal
 * on 20 intervals without recheck (a second each). */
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
#include "test_helpers.h"

static void test_chains_warm_from(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_study s, t;
    hgv_error err;
    hgv_sweep_axis ax;
    memset(&ax, 0, sizeof ax);
    snprintf(ax.key, sizeof ax.key, "final.altitude");
    ax.from = 24e3, ax.to = 25.5e3, ax.steps = 4, ax.unit_scale = 1.0;
    assert_int_equal(hgv_sweep_build(&s, p, &ax, 1, 2, &err), HGV_OK);
    s.method = HGV_METHOD_TRAPEZOIDAL, s.intervals = 20, s.recheck = 0;
    char dir[64];
    snprintf(dir, sizeof dir, "/tmp/hgv-chains.XXXXXX");
    assert_non_null(mkdtemp(dir));
    hgv_study_run_options o;
    hgv_study_stats st;
    hgv_study_run_options_default(&o);
    if (hgv_study_run(&s, p, dir, &o, &st, &err)) fail_msg("%s", err.message);
    assert_int_equal(st.evaluated, 4);
    hgv_study_record *recs;
    int missing;
    const char *dirs[1] = {dir};
    assert_int_equal(hgv_study_load(dirs, 1, &t, &recs, &missing, &err), HGV_OK);
    assert_int_equal(missing, 0);
    const int want[4] = {-1, 0, -1, 2};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(recs[i].status, HGV_OK);
        assert_int_equal(recs[i].warm_from, want[i]);
    }
    /* a warm start from the neighbour needs fewer iterations than the cold one */
    assert_true(recs[1].iterations < recs[0].iterations);
    hgv_study_records_free(&recs);
    hgv_study_free(&t);
    hgv_study_free(&s);
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chains_warm_from),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
