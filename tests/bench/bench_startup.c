/* Whole-process time of a command: RUNS runs after one not counted, each
 * a fork and exec with its output to /dev/null, reaped with wait4; prints
 * the minimum and the median of the wall time (fork to reap) and of the
 * CPU time the kernel charged to it (user + system), in ms. A timer for
 * start-up, which is too short for `date` around each run (the forks of
 * date cost as much as hgvopt --help on a busy machine).
 *
 * Run: ./build/bench_startup RUNS COMMAND [ARG ...]   (COMMAND a path) */
#include <stdio.h>
#include <stdlib.h>

#include "bench_run.h"

/* One run of argv: wall and CPU [s]; its exit code (-1: did not run or exit). */
static int run(char *const argv[], double *wall, double *cpu)
{
    bench_run_result r = bench_run(argv);
    *wall = r.wall_s, *cpu = r.cpu_s;
    return r.exit_code;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report(const char *what, double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    printf("  %-5s min %8.2f ms  median %8.2f ms\n", what, 1e3 * v[0], 1e3 * med);
}

int main(int argc, char **argv)
{
    int runs = argc > 2 ? atoi(argv[1]) : 0;
    if (runs < 1 || runs > 10000) {
        fprintf(stderr, "usage: bench_startup RUNS COMMAND [ARG ...]   (RUNS 1..10000, COMMAND a path)\n");
        return 2;
    }
    double *wall = malloc(sizeof(double) * (size_t)runs), *cpu = malloc(sizeof(double) * (size_t)runs), w, c;
    if (!wall || !cpu) return 4;
    int rc = run(argv + 2, &w, &c); /* warm-up: the page cache */
    for (int i = 0; i < runs && rc >= 0; i++)
        rc = run(argv + 2, &wall[i], &cpu[i]);
    if (rc < 0) {
        fprintf(stderr, "bench_startup: %s did not run or exit\n", argv[2]);
        return 1;
    }
    printf("%s ...: %d runs, last exit %d\n", argv[2], runs, rc);
    report("wall", wall, runs);
    report("cpu", cpu, runs);
    free(wall), free(cpu);
    return 0;
}
