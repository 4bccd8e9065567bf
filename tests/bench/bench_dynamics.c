/* Time of one exact-derivative evaluation of the model: hgv_dynamics_eval
 * with path quantities, every state and control a jet variable (8 of 8),
 * at a fixed point of a problem file's model; the least and the median
 * over ROUNDS rounds of REPS evaluations, in ns per evaluation.
 *
 * Run: ./build/bench_dynamics PROBLEM.ini [REPS] [ROUNDS] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hgvopt/dynamics.h"
#include "hgvopt/problem.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_dynamics PROBLEM.ini [REPS] [ROUNDS]\n");
        return 2;
    }
    static hgv_problem p;
    hgv_error err;
    if (hgv_problem_read(argv[1], &p, &err)) {
        fprintf(stderr, "bench_dynamics: %s\n", err.message);
        return 2;
    }
    int reps = argc > 2 ? atoi(argv[2]) : 100000, rounds = argc > 3 ? atoi(argv[3]) : 7;
    if (reps < 1 || rounds < 1 || rounds > 100) {
        fprintf(stderr, "bench_dynamics: REPS >= 1, ROUNDS 1 .. 100\n");
        return 2;
    }
    /* h, theta, phi, V, gamma, psi; lift control, bank */
    const double xv[HGV_NX] = {60e3, 0.1, 0.2, 5000.0, -0.01, 0.5}, uv[HGV_NU] = {0.3, 0.4};
    const int n = HGV_NX + HGV_NU;
    double t[100], sink = 0.0;
    for (int k = 0; k < rounds; k++) {
        double t0 = now_s();
        for (int r = 0; r < reps; r++) {
            hgv_jet x[HGV_NX], u[HGV_NU], f[HGV_NX], q[HGV_NP];
            double w = 1.0 + 1e-9 * (r & 7); /* a point that moves, so nothing is hoisted */
            for (int i = 0; i < HGV_NX; i++) x[i] = hgv_jet_var(xv[i] * w, i, n);
            for (int i = 0; i < HGV_NU; i++) u[i] = hgv_jet_var(uv[i], HGV_NX + i, n);
            hgv_dynamics_eval(&p.model, x, u, f, q);
            sink += f[HGV_X_GAMMA].h[HGV_JET_IDX(7, 3)] + q[HGV_P_HEAT].g[0];
        }
        t[k] = 1e9 * (now_s() - t0) / reps;
    }
    qsort(t, (size_t)rounds, sizeof *t, cmp_double);
    printf("%s: hgv_dynamics_eval in %d jet variables: least %.1f ns, median %.1f ns (%d rounds of %d; %g)\n",
           argv[1], n, t[0], t[rounds / 2], rounds, reps, sink);
    return 0;
}
