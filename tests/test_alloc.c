/* Allocation-failure paths of the library (style.md 10): the fault injector
 * of src/alloc.h makes allocation number k of a call fail, for every k the
 * call makes; each failure must end in HGV_ERR_NOMEM with a message, the
 * caller's objects left consistent, and no block leaked (hgv_alloc_live
 * back to where it was; under HGV_SANITIZE, LeakSanitizer checks the same
 * independently). Covers the allocator itself, the problem-file parser and
 * reader, trajectories, the simulator, the collocation core (create, guess,
 * solve, warm re-solve) and the whole re-entry solve. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h> /* after setjmp.h, stdarg.h, stddef.h, which it needs */

#include "base/alloc.h" /* private: the fault injector */
#include "hgvopt/hgvopt.h"
#include "ocp_examples.h"

#define HEURISTICS HGV_SOURCE_DIR "/problems/hgv-a1-heuristics.ini"
#define BD_L (1.0 / 9.0) /* Bryson-Denham state limit: the path constraint is active */
#define MAX_RANGE HGV_SOURCE_DIR "/problems/hgv-a1-max-range.ini"

static hgv_problem prob; /* large: keep it off the stack */

/* The whole of a file, NUL-terminated (plain malloc: not the library's). */
static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    assert_true(n > 0 && n < sizeof buf - 1);
    buf[n] = '\0';
    return buf;
}

static void assert_nomem(hgv_status st, const hgv_error *err)
{
    assert_int_equal(st, HGV_ERR_NOMEM);
    assert_int_equal(err->status, HGV_ERR_NOMEM);
    assert_true(err->message[0] != '\0');
    assert_int_equal(hgv_status_exit_code(st), 4);
}

static int teardown(void **state)
{
    (void)state;
    hgv_alloc_fail_after(-1, 0);
    return 0;
}

/* ---- the allocator ------------------------------------------------------- */
static void test_fail_once_and_sticky(void **state)
{
    (void)state;
    long live = hgv_alloc_live();
    hgv_alloc_fail_after(2, 0); /* calls 0, 1 succeed, call 2 fails, 3 succeeds */
    void *a = hgv_malloc(8), *b = hgv_calloc(2, 8), *c = hgv_malloc(8), *d = hgv_malloc(8);
    assert_non_null(a);
    assert_non_null(b);
    assert_null(c);
    assert_non_null(d);
    assert_int_equal(hgv_alloc_count(), 4);
    assert_int_equal(hgv_alloc_failures(), 1);
    assert_int_equal(hgv_alloc_live(), live + 3);
    hgv_alloc_fail_after(1, 1); /* call 0 succeeds, every later one fails */
    void *e = hgv_malloc(8);
    assert_non_null(e);
    for (int i = 0; i < 5; i++)
        assert_null(hgv_malloc(8));
    assert_int_equal(hgv_alloc_failures(), 5);
    hgv_free(a), hgv_free(b), hgv_free(d), hgv_free(e), hgv_free(NULL);
    assert_int_equal(hgv_alloc_live(), live);
}

static void test_realloc_failure_keeps_block(void **state)
{
    (void)state;
    long live = hgv_alloc_live();
    unsigned char *p = hgv_malloc(4);
    assert_non_null(p);
    memcpy(p, "abc", 4);
    hgv_alloc_fail_after(0, 0);
    assert_null(hgv_realloc(p, 1 << 20));
    assert_memory_equal(p, "abc", 4); /* still ours, unchanged */
    unsigned char *q = hgv_realloc(p, 1 << 20);
    assert_non_null(q);
    assert_memory_equal(q, "abc", 4);
    assert_int_equal(hgv_alloc_live(), live + 1); /* realloc moves a block, it adds none */
    hgv_free(q);
    assert_int_equal(hgv_alloc_live(), live);
}

static void test_calloc_overflow_and_zero(void **state)
{
    (void)state;
    long live = hgv_alloc_live();
    assert_null(hgv_calloc(SIZE_MAX / 2, 4)); /* n * size does not fit a size_t */
    void *z = hgv_malloc(0), *y = hgv_calloc(0, 16);
    assert_non_null(z); /* size 0 taken as 1: NULL means failure only */
    assert_non_null(y);
    hgv_free(z), hgv_free(y);
    assert_int_equal(hgv_alloc_live(), live);
}

/* ---- the parser ---------------------------------------------------------- */
/* Number of allocation calls fn makes when none fails (must be > 0). */
static long count_allocs(hgv_status (*fn)(void))
{
    hgv_alloc_fail_after(-1, 0);
    assert_int_equal(fn(), HGV_OK);
    long n = hgv_alloc_count();
    assert_true(n > 0);
    return n;
}

/* Fail allocation k of fn, for every k it makes, once and then sticky. */
static void fail_each(hgv_status (*fn)(void), const hgv_error *err)
{
    long n = count_allocs(fn), live = hgv_alloc_live();
    for (int sticky = 0; sticky <= 1; sticky++)
        for (long k = 0; k < n; k++) {
            hgv_alloc_fail_after(k, sticky);
            hgv_status st = fn();
            assert_int_equal(hgv_alloc_failures() >= 1, 1);
            assert_nomem(st, err);
            assert_int_equal(hgv_alloc_live(), live);
        }
    hgv_alloc_fail_after(-1, 0);
    assert_int_equal(fn(), HGV_OK); /* and nothing is left broken */
    assert_int_equal(hgv_alloc_live(), live);
}

static const char *parse_text;
static hgv_error parse_err;

static hgv_status do_parse(void)
{
    return hgv_problem_parse(parse_text, "heuristics.ini", &prob, &parse_err);
}

static hgv_status do_read(void)
{
    return hgv_problem_read(HEURISTICS, &prob, &parse_err);
}

static void test_parse_nomem(void **state)
{
    (void)state;
    parse_text = read_text(HEURISTICS);
    fail_each(do_parse, &parse_err);
    /* ~240 entries: the entry array (64, then doubling) must grow twice */
    static char big[1 << 15];
    size_t n = (size_t)snprintf(big, sizeof big, "%s", parse_text);
    for (int c = 0; c < 50 && n < sizeof big - 64; c++) /* 57 cases of the 64 allowed */
        n += (size_t)snprintf(big + n, sizeof big - n, "[case c%d]\nlaw = glide\nnose_radius = 0.5 m\n", c);
    parse_text = big;
    assert_true(count_allocs(do_parse) >= 3);
    fail_each(do_parse, &parse_err);
}

static void test_read_nomem(void **state)
{
    (void)state;
    fail_each(do_read, &parse_err); /* the 1 MB read buffer, then the parser's */
}

/* ---- trajectories -------------------------------------------------------- */
static void test_trajectory_nomem(void **state)
{
    (void)state;
    long live = hgv_alloc_live();
    hgv_trajectory tr;
    hgv_error err;
    hgv_alloc_fail_after(0, 0);
    assert_nomem(hgv_trajectory_init(&tr, 100, &err), &err);
    assert_null(tr.s);
    assert_int_equal(tr.cap, 0);
    assert_int_equal(tr.n, 0);
    hgv_trajectory_free(&tr); /* safe on a failed init */

    assert_int_equal(hgv_trajectory_init(&tr, 2, &err), HGV_OK);
    hgv_sample s = {0};
    for (int i = 0; i < 2; i++) {
        s.t = i;
        assert_int_equal(hgv_trajectory_push(&tr, &s, &err), HGV_OK);
    }
    hgv_sample *kept = tr.s;
    hgv_alloc_fail_after(0, 0); /* the third push must grow, and cannot */
    s.t = 2;
    assert_nomem(hgv_trajectory_push(&tr, &s, &err), &err);
    assert_int_equal(tr.n, 2); /* untouched: same samples, same storage */
    assert_int_equal(tr.cap, 2);
    assert_ptr_equal(tr.s, kept);
    assert_true(tr.s[1].t == 1.0);
    assert_int_equal(hgv_trajectory_push(&tr, &s, &err), HGV_OK); /* the next try grows */
    assert_int_equal(tr.n, 3);
    assert_true(tr.s[0].t == 0.0 && tr.s[2].t == 2.0);
    hgv_trajectory_free(&tr);
    assert_int_equal(hgv_alloc_live(), live);
}

/* ---- the simulator ------------------------------------------------------- */
static hgv_model sim_model;
static hgv_sim_options sim_opts;
static const hgv_law *sim_law;
static hgv_error sim_err;
static int sim_samples;

/* Fly the glide case of the heuristics problem into a fresh trajectory. */
static hgv_status do_sim(void)
{
    hgv_trajectory tr = {0, 0, NULL};
    hgv_sim_result res;
    hgv_status st = hgv_sim_run(&sim_model, &sim_opts, prob.x0, sim_law->fn, (hgv_law_context[]){hgv_problem_law_context(&prob)}, &tr, &res, &sim_err);
    if (st == HGV_OK) sim_samples = tr.n;
    hgv_trajectory_free(&tr);
    return st;
}

static void test_sim_nomem(void **state)
{
    (void)state;
    hgv_error err;
    assert_int_equal(hgv_problem_read(HEURISTICS, &prob, &err), HGV_OK);
    int c = 0;
    while (c < prob.ncases && strcmp(prob.cases[c].name, "glide"))
        c++;
    assert_true(c < prob.ncases);
    assert_int_equal(hgv_problem_case_model(&prob, c, &sim_model, &err), HGV_OK);
    sim_opts = hgv_problem_sim_options(&prob);
    sim_law = hgv_law_find(prob.cases[c].law);
    assert_non_null(sim_law);
    /* one sample per 0.5 s step for a flight of minutes: hundreds of
     * samples, so the trajectory doubles from 64 at least twice */
    assert_true(count_allocs(do_sim) >= 3);
    fail_each(do_sim, &sim_err);
    assert_true(sim_samples > 256);
}

/* ---- solves: walk until the call succeeds ------------------------------- */
/* Fail allocation k of fn (once, then sticky from k on) for k = 0, stride,
 * 2 stride, ... until a call makes no failing allocation, which must then
 * succeed. Each failure must give HGV_ERR_NOMEM with a message (fn frees
 * what it made, so hgv_alloc_live must come back). Returns the number of
 * allocation calls of the successful call. */
static long walk(hgv_status (*fn)(void), hgv_error *err, long stride)
{
    long live = hgv_alloc_live(), n = -1;
    for (int sticky = 0; sticky <= 1; sticky++)
        for (long k = 0;; k += stride) {
            memset(err, 0, sizeof *err); /* the message must be this call's */
            hgv_alloc_fail_after(k, sticky);
            hgv_status st = fn();
            long calls = hgv_alloc_count(), failed = hgv_alloc_failures();
            hgv_alloc_fail_after(-1, 0);
            assert_int_equal(hgv_alloc_live(), live);
            if (!failed) { /* k is past the last allocation: a clean run */
                if (st != HGV_OK) fail_msg("no failure injected, status %s: %s", hgv_status_str(st), err->message);
                assert_true(n < 0 || n == calls); /* deterministic */
                n = calls;
                break;
            }
            if (st != HGV_ERR_NOMEM)
                fail_msg("allocation %ld of %ld failed (%s), status %s: %s", k, calls, sticky ? "sticky" : "once",
                         hgv_status_str(st), err->message);
            assert_nomem(st, err);
        }
    return n;
}

static hgv_error colloc_err;
static int colloc_which; /* 0: Bryson-Denham, Hermite-Simpson; 1: brachistochrone, trapezoidal */

/* Bryson-Denham (a path constraint, fixed tf) with Hermite-Simpson on 6
 * intervals and the default guess; or the brachistochrone (free tf, a
 * Mayer term) with the trapezoidal rule (whose costates need a scratch
 * array) on 6 intervals from a straight-line guess, then re-solved warm
 * from its own result with multipliers. Everything is freed before return. */
static hgv_status do_colloc(void)
{
    hgv_ocp o;
    hgv_method m = colloc_which ? HGV_METHOD_TRAPEZOIDAL : HGV_METHOD_HERMITE_SIMPSON;
    if (colloc_which) br_setup(&o);
    else bd_setup(&o, BD_L);
    hgv_colloc *c = NULL;
    hgv_colloc_result r, r2;
    memset(&r, 0, sizeof r), memset(&r2, 0, sizeof r2);
    hgv_status st = hgv_colloc_create(&o, m, 6, NULL, &c, &colloc_err);
    if (!st && colloc_which) {
        double x0[3] = {0, 0, 0}, xf[3] = {o.xf_lo[0], o.xf_lo[1], 3.0}, u[1] = {1.0};
        st = hgv_colloc_guess_straight_line(c, 1.0, x0, xf, u, &colloc_err);
    }
    if (!st) st = hgv_colloc_solve(c, NULL, 0, &r, &colloc_err);
    if (!st && colloc_which) st = hgv_colloc_set_guess_result(c, &r, 1, &colloc_err);
    if (!st && colloc_which) st = hgv_colloc_solve(c, NULL, 0, &r2, &colloc_err);
    if (!st && !(r.max_violation < 1e-6 && isfinite(r.objective))) st = HGV_ERR_INTERNAL; /* a real solve */
    hgv_colloc_result_free(&r);
    hgv_colloc_result_free(&r2);
    hgv_colloc_free(&c);
    return st;
}

static void test_colloc_nomem(void **state)
{
    (void)state;
    for (colloc_which = 0; colloc_which <= 1; colloc_which++) {
        long n = walk(do_colloc, &colloc_err, 1);
        print_message("  %s: %ld allocation calls, each failed once and sticky\n",
                      colloc_which ? "brachistochrone, trapezoidal + warm re-solve" : "Bryson-Denham, Hermite-Simpson", n);
        /* create: ~30 arrays; solve: the residuals, 14 result arrays, 2
         * scratch arrays (3 for trapezoidal) */
        assert_true(n >= 40);
    }
}

static hgv_problem *entry_prob; /* from hgv-a1-max-range.ini */
static hgv_entry_options entry_opts;
static hgv_error entry_err;

static hgv_status do_entry(void)
{
    hgv_entry_solution s;
    hgv_status st = hgv_entry_solve(entry_prob, &entry_opts, &s, &entry_err);
    if (!st && !(s.r.max_violation < 1e-6 && s.objective_value > 0.0)) st = HGV_ERR_INTERNAL; /* a real solve */
    hgv_entry_solution_free(&s);
    return st;
}

/* hgv_entry_solve on HGV-A1 max-range with 10 intervals after a coarse
 * start on 5 (mesh.h: its allocations too), recheck off (its RK4 flight has
 * its own trajectory walk in test_sim_nomem). */
static void test_entry_nomem(void **state)
{
    (void)state;
    entry_prob = malloc(sizeof *entry_prob); /* plain malloc: not the library's */
    assert_non_null(entry_prob);
    assert_int_equal(hgv_problem_read(MAX_RANGE, entry_prob, &entry_err), HGV_OK);
    hgv_entry_options_default(entry_prob, &entry_opts);
    entry_opts.intervals = 10;
    entry_opts.coarse_intervals = 5;
    entry_opts.recheck = 0;
    long n = walk(do_entry, &entry_err, 1);
    print_message("  hgv_entry_solve, N = 10 after 5: %ld allocation calls, each failed once and sticky\n", n);
    assert_true(n >= 20);
    free(entry_prob);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_fail_once_and_sticky, teardown),
        cmocka_unit_test_teardown(test_realloc_failure_keeps_block, teardown),
        cmocka_unit_test_teardown(test_calloc_overflow_and_zero, teardown),
        cmocka_unit_test_teardown(test_parse_nomem, teardown),
        cmocka_unit_test_teardown(test_read_nomem, teardown),
        cmocka_unit_test_teardown(test_trajectory_nomem, teardown),
        cmocka_unit_test_teardown(test_sim_nomem, teardown),
        cmocka_unit_test_teardown(test_colloc_nomem, teardown),
        cmocka_unit_test_teardown(test_entry_nomem, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
