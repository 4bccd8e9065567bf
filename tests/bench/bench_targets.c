/* The project's speed targets, each measured on the hgvopt command as a
 * user runs it (whole processes, pinned to one CPU), and printed against
 * its target:
 *   1. Betts' Shuttle (problems/shuttle-max-crossrange.ini) solved to his
 *      final latitude 34.1412 deg (4 decimals): whole process <= 90 ms;
 *   2. the same run's solver time at N = 100 (the JSON's
 *      timing.solve_time_s): at least 2x faster than N100_SOLVE_BEFORE_S;
 *   3. the Shuttle at N = 1600 (--intervals 1600), whole process <= 0.5 s;
 *   4. a warm-started 100-point heat-flux sweep of HGV-A1 max-range (one
 *      chain, -j 1, no figures) <= 5x one cold solve of the same problem,
 *      swept up from 1 MW/m2, down from 10 MW/m2, and down with
 *      --imply-infeasible (not a default);
 *   5. time per iteration and peak RSS of the Shuttle from the straight
 *      line (--coarse 0, Ipopt stopped at SCAN_ITERATIONS iterations) at
 *      N = 100 .. 1600: linear in N (the least-squares exponent of
 *      per-iteration time, and of the RSS above the process floor, within
 *      1 +- LINEAR_SLACK).
 * Wall times are the minimum over RUNS runs (the least disturbed: the
 * machine is shared); the median is printed beside it. Peak RSS is each
 * child's own (wait4), in MB.
 *
 * Run: OMP_NUM_THREADS=1 ./build/bench_targets [RUNS] [CPU] [HGVOPT]
 *      (from anywhere; RUNS default 5, the N = 1600, sweep and scan rows
 *      take ceil(RUNS / 2); CPU default 0; HGVOPT default the build's) */
#define _GNU_SOURCE /* sched_setaffinity */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_run.h"

#ifndef HGV_CLI_PATH
#error "HGV_CLI_PATH: the hgvopt command (CMakeLists.txt, benchmarks)"
#endif
#define PROBLEMS HGV_SOURCE_DIR "/problems/"

static char *cli = HGV_CLI_PATH; /* the command measured (argv[3] overrides) */

/* The solver time of the Shuttle at N = 100 before the speed work: the
 * least timing.solve_time_s of 20 runs of `hgvopt solve
 * problems/shuttle-max-crossrange.ini` (results/bench/solve.md, load ~1.2;
 * results/bench/targets.md). Target 2: half of it. */
#define N100_SOLVE_BEFORE_S 0.147
#define SCAN_ITERATIONS 20
#define LINEAR_SLACK 0.15

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Minimum and median of v[n] (sorts v). */
static void min_median(double *v, int n, double *mn, double *med)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    *mn = v[0];
    *med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The number at dotted path "a.b.c" of JSON file path, or NAN. */
static double json_number(const char *path, const char *dotted)
{
    json_t *root = json_load_file(path, 0, NULL), *v = root;
    char key[128];
    snprintf(key, sizeof key, "%s", dotted);
    for (char *save = NULL, *k = strtok_r(key, ".", &save); v && k; k = strtok_r(NULL, ".", &save))
        v = json_object_get(v, k);
    double x = v && json_is_number(v) ? json_number_value(v) : NAN;
    json_decref(root);
    return x;
}

static void verdict_row(const char *what, const char *measured, const char *target, int met)
{
    printf("| %s | %s | %s | %s |\n", what, measured, target, met ? "met" : "**not met**");
}

/* ---- 1, 2: the Shuttle at N = 100 ------------------------------------------------------- */

static void shuttle_n100(const char *tmp, int runs)
{
    char json[512];
    snprintf(json, sizeof json, "%s/shuttle.json", tmp);
    char *argv[] = {cli, "solve", PROBLEMS "shuttle-max-crossrange.ini", "--intervals", "100",
                    "--json", json, "--quiet", NULL};
    double wall[100], solve[100], lat = NAN, rss = 0;
    int bad = 0;
    for (int i = 0; i < runs; i++) {
        bench_run_result r = bench_run(argv);
        bad |= r.exit_code != 0;
        wall[i] = r.wall_s, solve[i] = json_number(json, "timing.solve_time_s");
        lat = json_number(json, "final.latitude_deg"), rss = fmax(rss, r.rss_mb);
    }
    double wmin, wmed, smin, smed;
    min_median(wall, runs, &wmin, &wmed);
    min_median(solve, runs, &smin, &smed);
    char m[256];
    int digits_ok = !bad && fabs(lat - 34.1412) < 0.5e-4; /* Betts: 34.1412 deg to 4 decimals */
    snprintf(m, sizeof m, "%.0f ms (median %.0f); latitude %.4f deg%s; peak %.1f MB", 1e3 * wmin, 1e3 * wmed,
             lat, digits_ok ? "" : " (wrong or failed)", rss);
    verdict_row("Shuttle to Betts' 34.1412 deg, whole process", m, "<= 90 ms", digits_ok && wmin <= 0.090);
    snprintf(m, sizeof m, "%.1f ms (median %.1f); before %.1f ms: %.2fx", 1e3 * smin, 1e3 * smed,
             1e3 * N100_SOLVE_BEFORE_S, N100_SOLVE_BEFORE_S / smin);
    char t[64];
    snprintf(t, sizeof t, "<= %.1f ms (2x faster)", 0.5e3 * N100_SOLVE_BEFORE_S);
    verdict_row("solver time at N = 100 (timing.solve_time_s)", m, t, !bad && smin <= 0.5 * N100_SOLVE_BEFORE_S);
}

/* ---- 3: the Shuttle at N = 1600 --------------------------------------------------------- */

static void shuttle_n1600(const char *tmp, int runs)
{
    char json[512];
    snprintf(json, sizeof json, "%s/shuttle1600.json", tmp);
    char *argv[] = {cli, "solve", PROBLEMS "shuttle-max-crossrange.ini", "--intervals", "1600",
                    "--json", json, "--quiet", NULL};
    double wall[100], setup[100], rss = 0;
    int bad = 0;
    for (int i = 0; i < runs; i++) {
        bench_run_result r = bench_run(argv);
        bad |= r.exit_code != 0;
        wall[i] = r.wall_s, setup[i] = json_number(json, "timing.setup_time_s"), rss = fmax(rss, r.rss_mb);
    }
    double wmin, wmed, smin, smed;
    min_median(wall, runs, &wmin, &wmed);
    min_median(setup, runs, &smin, &smed);
    char m[256];
    snprintf(m, sizeof m, "%.2f s (median %.2f)%s; of it set-up %.3f s; peak %.0f MB", wmin, wmed,
             bad ? " (failed)" : "", smin, rss);
    verdict_row("Shuttle at N = 1600, whole process", m, "<= 0.5 s", !bad && wmin <= 0.5);
}

/* ---- 4: the warm-started sweep against one cold solve ---------------------------------- */

/* vary: the sweep's axis, up from the tight end or down from the loose
 * one (then the infeasible tight end is one solve: study.h). */
static void sweep_vs_cold(const char *tmp, int runs, char *vary, char *flag, const char *label)
{
    char json[512], out[512];
    snprintf(json, sizeof json, "%s/hgv.json", tmp);
    char *cold[] = {cli, "solve", PROBLEMS "hgv-a1-max-range.ini", "--json", json, "--quiet", NULL};
    char *sweep[] = {cli,  "sweep",      PROBLEMS "hgv-a1-max-range.ini", "--vary", vary, "--chain", "0", "-j",
                     "1",  "--no-plots", "--quiet", "--out", out, flag, NULL};
    double tc[100], ts[100];
    int bad = 0;
    for (int i = 0; i < runs; i++) {
        bench_run_result r = bench_run(cold);
        bad |= r.exit_code != 0;
        tc[i] = r.wall_s;
        static int fresh = 0; /* a fresh study directory each run: no point is kept */
        snprintf(out, sizeof out, "%s/sweep%d", tmp, fresh++);
        r = bench_run(sweep);
        bad |= r.exit_code != 0;
        ts[i] = r.wall_s;
    }
    double cmin, cmed, smin, smed;
    min_median(tc, runs, &cmin, &cmed);
    min_median(ts, runs, &smin, &smed);
    char m[256];
    snprintf(m, sizeof m, "sweep %.2f s (median %.2f), cold solve %.3f s (median %.3f): %.1fx%s", smin, smed,
             cmin, cmed, smin / cmin, bad ? " (a run failed)" : "");
    verdict_row(label, m, "<= 5x", !bad && smin <= 5 * cmin);
}

/* ---- 5: time per iteration and memory against N ----------------------------------------- */

/* Least-squares slope of log y against log x over n points. */
static double loglog_slope(const double *x, const double *y, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double a = log(x[i]), b = log(y[i]);
        sx += a, sy += b, sxx += a * a, sxy += a * b;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* The Shuttle file with Ipopt stopped after SCAN_ITERATIONS iterations. */
static int write_capped_problem(const char *path)
{
    FILE *in = fopen(PROBLEMS "shuttle-max-crossrange.ini", "r"), *out = fopen(path, "w");
    int c, ok = in && out;
    while (ok && (c = fgetc(in)) != EOF) fputc(c, out);
    if (out) fprintf(out, "\n[ipopt]\nmax_iter = %d\n", SCAN_ITERATIONS);
    if (in) fclose(in);
    if (out && fclose(out)) ok = 0;
    return ok;
}

static void scan(const char *tmp, int runs)
{
    char ini[512], json[512], nbuf[16];
    snprintf(ini, sizeof ini, "%s/shuttle-capped.ini", tmp);
    snprintf(json, sizeof json, "%s/scan.json", tmp);
    if (!write_capped_problem(ini)) {
        printf("scan: cannot write %s: %s\n", ini, strerror(errno));
        return;
    }
    char *floor_argv[] = {cli, "check", ini, NULL}; /* the process without a solve */
    double floor_mb = bench_run(floor_argv).rss_mb;
    char *argv[] = {cli, "solve", ini, "--intervals", nbuf, "--coarse", "0", "--json", json, "--quiet",
                    NULL};
    enum { NN = 5 };
    const int ns[NN] = {100, 200, 400, 800, 1600};
    double xn[NN], per_it[NN], extra_mb[NN];
    printf("\n| N | iterations | time per iteration [ms] | per iteration / N [us] | peak RSS [MB] | RSS - "
           "floor, / N [kB] |\n|---|---|---|---|---|---|\n");
    for (int k = 0; k < NN; k++) {
        snprintf(nbuf, sizeof nbuf, "%d", ns[k]);
        double t[100], rss = 0, its = NAN;
        for (int i = 0; i < runs; i++) {
            bench_run_result r = bench_run(argv); /* exit 7: the iteration cap, as asked */
            its = json_number(json, "iterations_total");
            t[i] = json_number(json, "timing.solve_time_s") / its, rss = fmax(rss, r.rss_mb);
        }
        double mn, med;
        min_median(t, runs, &mn, &med);
        xn[k] = ns[k], per_it[k] = mn, extra_mb[k] = fmax(rss - floor_mb, 1e-3);
        printf("| %d | %.0f | %.2f (median %.2f) | %.1f | %.1f | %.1f |\n", ns[k], its, 1e3 * mn, 1e3 * med,
               1e6 * mn / ns[k], rss, 1024.0 * extra_mb[k] / ns[k]);
    }
    double et = loglog_slope(xn, per_it, NN), em = loglog_slope(xn, extra_mb, NN);
    char m[256], t[64];
    snprintf(t, sizeof t, "exponents 1 +- %.2f", LINEAR_SLACK);
    printf("\n| target | measured | target | verdict |\n|---|---|---|---|\n");
    snprintf(m, sizeof m, "time per iteration ~ N^%.2f; RSS above the %.1f MB floor ~ N^%.2f", et, floor_mb, em);
    verdict_row("linear in N (N = 100 .. 1600)", m, t, fabs(et - 1) <= LINEAR_SLACK && fabs(em - 1) <= LINEAR_SLACK);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5, cpu = argc > 2 ? atoi(argv[2]) : 0;
    if (argc > 3) cli = argv[3];
    if (runs < 1 || runs > 100 || cpu < 0 || cpu >= CPU_SETSIZE) {
        fprintf(stderr, "usage: bench_targets [RUNS (1..100)] [CPU] [HGVOPT]\n");
        return 2;
    }
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    int pinned = sched_setaffinity(0, sizeof set, &set) == 0; /* children inherit it */
    char tmp[] = "/tmp/hgv-bench-XXXXXX";
    if (!mkdtemp(tmp)) return perror("mkdtemp"), 1;
    int few = (runs + 1) / 2;
    printf("hgvopt speed targets: %s, %s; wall times min of %d runs (%d for N = 1600 and the sweep)\n\n",
           cli, pinned ? "pinned to one CPU" : "NOT pinned (sched_setaffinity failed)", runs, few);
    printf("| target | measured | target | verdict |\n|---|---|---|---|\n");
    shuttle_n100(tmp, runs);
    shuttle_n1600(tmp, few);
    sweep_vs_cold(tmp, few, "limits.heat_flux=1:10:100 MW/m2", NULL,
                  "HGV-A1 100-point warm heat-flux sweep / one cold solve (1 -> 10 MW/m2)");
    sweep_vs_cold(tmp, few, "limits.heat_flux=10:1:100 MW/m2", NULL, "the same sweep down (10 -> 1 MW/m2)");
    sweep_vs_cold(tmp, few, "limits.heat_flux=10:1:100 MW/m2", "--imply-infeasible",
                  "the same sweep down, --imply-infeasible");
    scan(tmp, few);
    char *rm[] = {"/bin/rm", "-rf", tmp, NULL};
    bench_run(rm);
    return 0;
}
