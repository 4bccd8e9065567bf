/* Helpers shared by the cmocka tests: problem files, whole files, relative
 * comparisons. Static functions (each test is one translation unit); include
 * after <cmocka.h>. */
#ifndef HGV_TEST_HELPERS_H
#define HGV_TEST_HELPERS_H

#include "hgvopt/hgvopt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define HGV_TEST_PROBLEMS HGV_SOURCE_DIR "/problems/"

/* Parse problem text into *p or fail the test with the parser's message. */
static inline void hgv_test_parse(const char *text, const char *name, hgv_problem *p)
{
    hgv_error err;
    if (hgv_problem_parse(text, name, p, &err) != HGV_OK) {
        char msg[1024];
        hgv_error_format(&err, msg, sizeof msg);
        fail_msg("unexpected error: %s", msg);
    }
}

/* problems/NAME, read into a new problem (caller frees), or fail. */
static inline hgv_problem *hgv_test_problem(const char *name)
{
    char path[512];
    hgv_error err;
    hgv_problem *p = malloc(sizeof *p);
    assert_non_null(p);
    snprintf(path, sizeof path, HGV_TEST_PROBLEMS "%s", name);
    if (hgv_problem_read(path, p, &err) != HGV_OK) fail_msg("%s: %s", path, err.message);
    return p;
}

/* The whole file at path, NUL-terminated (caller frees); NULL when it
 * cannot be read. *size (may be NULL) receives its length. */
static inline char *hgv_test_slurp(const char *path, long *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf && fread(buf, 1, (size_t)n, fp) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(fp);
    if (buf) buf[n] = '\0';
    if (size) *size = buf ? n : -1;
    return buf;
}

/* |a - b| <= rel |b| (+ abs): fails naming what and both values. */
static inline void hgv_test_close(const char *what, double a, double b, double rel, double abs)
{
    if (!(fabs(a - b) <= rel * fabs(b) + abs))
        fail_msg("%s: %.17g, expected %.17g (rel %.3g, abs %.3g)", what, a, b, rel, abs);
}

/* Order check: an error e = C h^p (1 + c h + ...) falls by 2^p (1 + c h / 2)
 * per halving of h, so coarse / fine must be 2^order within the relative
 * margin |c| h / 2 the caller derives (below 1/3 it rejects the
 * neighbouring orders, 2^(order -+ 1)). */
static inline void hgv_test_order(const char *what, double coarse, double fine, int order, double margin)
{
    double ratio = coarse / fine, want = ldexp(1.0, order);
    if (!(fabs(ratio / want - 1.0) <= margin))
        fail_msg("%s: error ratio %.4g, expected %g within %.3g relative", what, ratio, want, margin);
}

#endif
