/* Time of building the transcription (hgv_colloc_create: layout, groups,
 * the sparsity pattern and its maps) of a bundled problem at N intervals,
 * the least of REPS builds, and its Jacobian and Hessian non-zeros.
 * Run: ./bench_create [N [PROBLEM [REPS]]]   (default 1600, the Shuttle, 7) */
#include "hgvopt/hgvopt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    int N = argc > 1 ? atoi(argv[1]) : 1600, reps = argc > 3 ? atoi(argv[3]) : 7;
    char path[1024];
    snprintf(path, sizeof path, "%s/problems/%s.ini", HGV_SOURCE_DIR, argc > 2 ? argv[2] : "shuttle-max-crossrange");
    hgv_problem *p = malloc(sizeof *p);
    hgv_entry *e = malloc(sizeof *e);
    hgv_ocp o;
    hgv_error err;
    if (!p || !e || N < 2 || reps < 1) return 2;
    if (hgv_problem_read(path, p, &err) || hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, &o, &err)) {
        fprintf(stderr, "bench_create: %s\n", err.message);
        return 2;
    }
    double best = INFINITY;
    hgv_colloc_sizes sz = {0};
    for (int i = 0; i < reps; i++) {
        hgv_colloc *c;
        double t0 = now();
        if (hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, N, NULL, &c, &err)) {
            fprintf(stderr, "bench_create: %s\n", err.message);
            return 1;
        }
        double t = now() - t0;
        if (t < best) best = t;
        hgv_colloc_get_sizes(c, &sz);
        hgv_colloc_free(&c);
    }
    printf("%s N = %d: create %.4f s (least of %d), nnz jac %d, nnz hess %d\n", path, N, best, reps,
           (int)sz.nnz_jac, (int)sz.nnz_hess);
    free(e), free(p);
    return 0;
}
