/* Benchmark of the re-entry optimiser: Betts' Shuttle (no heat limit) and
 * HGV-A1 maximum downrange, Hermite-Simpson, straight-line guess (the
 * problem files' settings), at N = 25 .. 1600 intervals, each N twice: as
 * shipped (the coarse start of mesh.h: 25 intervals, then 4x, ..., then N)
 * and cold (coarse_intervals = 0: N from the straight line). Prints a
 * markdown table: Ipopt iterations (coarse stages + first mesh), solve
 * wall time over every solve, time in hgvopt's callbacks (eval) and in
 * Ipopt (the rest: MUMPS and Ipopt's own linear algebra), time per
 * iteration (cold rows: every iteration is on N), the non-zeros of the
 * constraint Jacobian and of the Lagrangian Hessian's lower triangle that
 * Ipopt was given on N, the time of the N solve's derivative callbacks
 * (gradient, Jacobian, Hessian: the jets with derivatives and their
 * scatter), and the peak resident set of the solve. Times are the best of R runs (R in the table): the
 * machine is shared, and the best run is the one least disturbed.
 *
 * Each solve runs in a forked child, so that its peak RSS (getrusage
 * ru_maxrss) is its own and not the largest so far. The recheck is off:
 * this measures the NLP solve.
 *
 * Run: OMP_NUM_THREADS=1 ./bench_solve [NMAX [PROBLEM]]   (NMAX default 1600;
 * PROBLEM: one of the two names, alone) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hgvopt/hgvopt.h"

typedef struct {
    int status, iterations, coarse_iterations, nvars, ncons, nnz_jac, nnz_hess;
    double solve_s, eval_s, deriv_s, setup_s, objective, tf, rss_mb;
} bench_row;

static void run_child(const char *file, int n, int coarse, int fd)
{
    bench_row b;
    memset(&b, 0, sizeof b);
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    b.status = -1;
    if (p && hgv_problem_read(file, p, &err) == HGV_OK) {
        hgv_entry_options o;
        hgv_entry_solution s;
        hgv_entry_options_default(p, &o);
        o.intervals = n;
        o.method = HGV_METHOD_HERMITE_SIMPSON;
        o.recheck = 0;
        if (!coarse) o.coarse_intervals = 0;
        b.status = (int)hgv_entry_solve(p, &o, &s, &err);
        b.iterations = s.mesh.iterations_total;
        b.coarse_iterations = s.mesh.iterations_total - s.r.iterations;
        b.nvars = s.r.nvars;
        b.ncons = s.r.ncons;
        b.nnz_jac = s.r.nnz_jac;
        b.nnz_hess = s.r.nnz_hess;
        b.deriv_s = s.r.deriv_time_s;
        b.solve_s = s.mesh.solve_time_s;
        b.eval_s = s.mesh.eval_time_s;
        b.setup_s = s.setup_time_s;
        b.objective = s.objective_value;
        b.tf = s.r.tf;
        hgv_entry_solution_free(&s);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    b.rss_mb = ru.ru_maxrss / 1024.0; /* Linux: kilobytes */
    if (write(fd, &b, sizeof b) != (ssize_t)sizeof b) _exit(1);
    free(p);
    _exit(0);
}

static int run(const char *file, int n, int coarse, bench_row *b)
{
    int fd[2];
    fflush(stdout); /* the child must not inherit (and print again) buffered output */
    if (pipe(fd)) return -1;
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        close(fd[0]);
        run_child(file, n, coarse, fd[1]);
    }
    close(fd[1]);
    ssize_t got = read(fd[0], b, sizeof *b);
    close(fd[0]);
    int wst;
    waitpid(pid, &wst, 0);
    return got == (ssize_t)sizeof *b ? 0 : -1;
}

/* Runs of a row: the small solves are quick and noisy, the large ones slow. */
static int repeats(int n)
{
    return n <= 100 ? 7 : n <= 400 ? 3 : 1;
}

static void row(const char *name, const char *file, int n, int coarse)
{
    bench_row b, best;
    int R = repeats(n);
    for (int r = 0; r < R; r++) {
        if (run(file, n, coarse, &b)) {
            printf("| %s | %d | child failed |\n", name, n);
            return;
        }
        if (r == 0 || b.solve_s < best.solve_s) best = b;
    }
    b = best;
    double ipopt = b.solve_s - b.eval_s;
    double per_it = b.iterations > 0 ? 1e3 * b.solve_s / b.iterations : NAN;
    char its[32], start[32];
    if (b.coarse_iterations > 0) snprintf(its, sizeof its, "%d + %d", b.coarse_iterations,
                                          b.iterations - b.coarse_iterations);
    else snprintf(its, sizeof its, "%d", b.iterations);
    snprintf(start, sizeof start, "%s", coarse && b.coarse_iterations > 0 ? "coarse" : coarse ? "(none)" : "cold");
    printf("| %s | %d | %s | %d | %d | %s | %s | %d | %.3f | %.3f | %.3f | %.0f%% | ", name, n, start, b.nvars,
           b.ncons, its, b.status == 0 ? "ok" : hgv_status_str((hgv_status)b.status), R, b.solve_s, b.eval_s,
           ipopt, 100.0 * b.eval_s / b.solve_s);
    if (coarse) printf("— | — | ");
    else printf("%.2f | %.1f | ", per_it, 1e3 * per_it / n);
    printf("%d | %d | %.4f | %.1f | %.10g | %.3f |\n", b.nnz_jac, b.nnz_hess, b.deriv_s, b.rss_mb, b.objective, b.tf);
    fflush(stdout);
}

int main(int argc, char **argv)
{
    setenv("SCOTCH_PTHREAD_NUMBER", "1", 0); /* repeatable orderings, as the hgvopt command (main.c) */
    int nmax = argc > 1 ? atoi(argv[1]) : 1600;
    static const int ns[] = {25, 50, 100, 200, 400, 800, 1600};
    static const char *names[] = {"shuttle-max-crossrange", "hgv-a1-max-range"};
    printf("| problem | N | start | variables | constraints | iterations | status | runs | solve [s] | eval [s] | "
           "Ipopt [s] | eval share | per iteration [ms] | per iteration / N [us] | nnz jac | nnz hess | deriv N [s] | "
           "peak RSS [MB] | objective | tf [s] |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < 2; k++) {
        if (argc > 2 && strcmp(argv[2], names[k])) continue;
        char file[512];
        snprintf(file, sizeof file, HGV_SOURCE_DIR "/problems/%s.ini", names[k]);
        for (size_t i = 0; i < sizeof ns / sizeof ns[0] && ns[i] <= nmax; i++)
            for (int coarse = 1; coarse >= 0; coarse--)
                row(names[k], file, ns[i], coarse);
    }
    return 0;
}
