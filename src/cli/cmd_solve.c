/* hgvopt solve PROBLEM [--json FILE] [--csv FILE] [--intervals N]
 *                      [--method trapezoidal|hermite-simpson|hermite-simpson-mean]
 *                      [--guess straight-line|LAW] [--mesh-tolerance TOL] [--coarse N]
 *                      [--quiet]
 *
 * Solves the optimal control problem of a problem file's [solve] section
 * (entry.h), refining the mesh when asked (mesh.h), rechecks it with the
 * RK4 simulator, prints a summary and writes the summary JSON and the
 * trajectory CSV. Nothing is written on bad input. On a failure (entry.h,
 * "Failure diagnosis") the diagnosis goes to stderr and no summary to
 * stdout; the JSON is written with its status, the diagnosis and, under
 * last_iterate, where Ipopt stopped (final, peak and objective_value
 * null); the CSV is not written, and a file left at its path by an
 * earlier run is removed, so no stale trajectory stands in for the failed
 * one. A failure with no diagnosis (out of memory, internal error) or a
 * file that cannot be written removes the earlier JSON too: after any
 * failure no earlier result is left at the paths named. The exit code tells the outcome: 0 converged and rechecked, 1 not
 * converged, mesh tolerance missed or recheck failed, 2 bad input, others
 * per status.h. */
#include "args.h"
#include "commands.h"
#include "hgvopt/entry.h"
#include "hgvopt/hgvopt.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (180.0 / M_PI)
#define PROGRESS_EVERY 10 /* iterations between progress lines when stderr is not a terminal */

typedef struct {
    const char *problem, *json, *csv, *method, *guess;
    int quiet;
    hgv_cli_overrides overrides; /* --intervals, --mesh-tolerance, --coarse */
} solve_args;

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt solve PROBLEM [--json FILE] [--csv FILE] [--intervals N]\n"
                 "                    [--method trapezoidal|hermite-simpson|hermite-simpson-mean]\n"
                 "                    [--guess straight-line|LAW] [--mesh-tolerance TOL] [--coarse N]\n"
                 "                    [--quiet]\n\n"
                 "Solves the [solve] section of PROBLEM by direct collocation and Ipopt, re-flies the\n"
                 "optimal controls with the RK4 simulator, and prints the optimum, its path peaks and\n"
                 "the recheck errors.\n"
                 "  --json FILE      write the summary JSON to FILE\n"
                 "  --csv FILE       write the trajectory (one row per collocation point) to FILE\n"
                 "  --intervals N    mesh intervals (overrides solve.intervals)\n"
                 "  --method M       transcription (overrides solve.method)\n"
                 "  --guess G        initial guess: straight-line or a law name (overrides solve.guess)\n"
                 "  --mesh-tolerance TOL  refine the mesh until every interval's relative local error\n"
                 "                   is at most TOL (overrides solve.mesh_tolerance; 0: no refinement)\n"
                 "  --coarse N       coarse start: solve on N, 4N, ... intervals first, each started from\n"
                 "                   the last (overrides solve.coarse_intervals, default 25; 0: none)\n"
                 "  --quiet          print nothing but errors (no progress line, no summary)\n"
                 "On failure the diagnosis goes to stderr, the JSON is written with its status and\n"
                 "diagnosis, and the CSV is not written (an old file at its path is removed); when\n"
                 "there is no diagnosis (exit 3, 4, 9) an old JSON at its path is removed too.\n"
                 "exit codes: 0 solved and rechecked, 1 not converged, mesh tolerance missed or recheck\n"
                 "            failed, 2 bad input, 3 file I/O, 4 out of memory, 5 non-finite model value,\n"
                 "            6 infeasible, 7 iteration limit, 8 solver failure, 9 internal error\n");
}

/* One argument of the command line (args.h). */
static void parse_one(hgv_args *g, void *ctx)
{
    solve_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) || hgv_args_string(g, "--json", NULL, &a->json) ||
           hgv_args_string(g, "--csv", NULL, &a->csv) || hgv_args_string(g, "--method", NULL, &a->method) ||
           hgv_args_string(g, "--guess", NULL, &a->guess) ||
           hgv_args_override(g, "--mesh-tolerance", "solve.mesh_tolerance", &a->overrides) ||
           hgv_args_override_int(g, "--intervals", "solve.intervals", &a->overrides) ||
           hgv_args_override_int(g, "--coarse", "solve.coarse_intervals", &a->overrides) ||
           hgv_args_positional(g, &a->problem));
}

/* -1 when the arguments are fine, else the exit code. */
static int parse_args(int argc, char **argv, solve_args *a)
{
    memset(a, 0, sizeof *a);
    hgv_args g;
    hgv_args_parse(&g, "solve", argc, argv, usage, parse_one, a);
    return hgv_args_end(&g, !a->problem);
}

static int bad_choice(const char *what, const char *s)
{
    fprintf(stderr, "hgvopt solve: %s '%s' (see hgvopt solve --help)\n", what, s);
    return 2;
}

/* The command-line method and guess, into o (the problem keys are in p
 * already: hgv_cli_overrides_apply); 2 on a bad value, else -1. */
static int apply_overrides(const solve_args *a, const hgv_problem *p, hgv_entry_options *o)
{
    hgv_entry_options_default(p, o);
    o->relax = 1; /* an infeasible problem names the constraint to relax */
    int mesh_set = 0;
    for (int k = 0; k < a->overrides.n; k++)
        mesh_set |= !strcmp(a->overrides.o[k].key, "solve.intervals") || !strcmp(a->overrides.o[k].key, "solve.mesh_tolerance");
    o->recover = !mesh_set && !a->method; /* the default solve recovers from a failed recheck (entry.h) */
    if (a->guess) {
        if (!hgv_entry_guess_known(a->guess))
            return bad_choice("--guess takes straight-line or a law (hgvopt simulate --list-laws), not",
                              a->guess);
        o->guess = a->guess;
    }
    if (!a->method) return -1;
    return hgv_method_parse(a->method, &o->method) ? -1 : bad_choice(HGV_CLI_METHOD_HELP ", not", a->method);
}

/* ---- progress --------------------------------------------------------------------- */

typedef struct {
    int tty, sign; /* sign: +1 minimise, -1 maximise (show the natural value) */
    int shown;     /* a \r line is on screen */
} progress_state;

static int show_progress(void *ctx, const hgv_colloc_progress *pr)
{
    progress_state *s = ctx;
    const char *fmt = "  N %5d  iter %4d%s  objective %+.10e  inf_pr %.2e  inf_du %.2e  mu %.1e";
    if (s->tty) {
        fputc('\r', stderr);
        fprintf(stderr, fmt, pr->intervals, pr->iteration, pr->restoration ? "r" : " ",
                s->sign * pr->objective + 0.0, pr->inf_pr, pr->inf_du, pr->mu);
        s->shown = 1;
    } else if (pr->iteration % PROGRESS_EVERY == 0) {
        fprintf(stderr, fmt, pr->intervals, pr->iteration, pr->restoration ? "r" : " ",
                s->sign * pr->objective + 0.0, pr->inf_pr, pr->inf_du, pr->mu);
        fputc('\n', stderr);
    }
    fflush(stderr);
    return 0;
}

/* ---- summary ----------------------------------------------------------------------- */

static void print_objective(const hgv_entry_solution *s)
{
    double v = s->objective_value;
    switch (s->objective) {
    case HGV_OBJ_MAX_DOWNRANGE:
        printf("  objective  downrange %.3f km (maximised)\n", v / 1e3);
        break;
    case HGV_OBJ_MAX_CROSSRANGE:
        printf("  objective  cross-range %.3f km (maximised)\n", v / 1e3);
        break;
    case HGV_OBJ_MIN_HEAT_LOAD:
        printf("  objective  heat load %.6g MJ/m2 (minimised)\n", v / 1e6);
        break;
    case HGV_OBJ_MIN_TIME:
        printf("  objective  final time %.4f s (minimised)\n", v);
        break;
    case HGV_OBJ_MAX_TIME:
        printf("  objective  final time %.4f s (maximised)\n", v);
        break;
    case HGV_OBJ_MAX_VELOCITY:
        printf("  objective  final speed %.4f m/s (maximised)\n", v);
        break;
    }
}

static void print_peaks(const char *label, const double peak[HGV_NP], const double limit[HGV_NP])
{
    static const char *name[HGV_NP] = {"q", "qbar", "n"};
    static const char *unit[HGV_NP] = {"MW/m2", "kPa", "g"};
    static const double div[HGV_NP] = {1e6, 1e3, 1.0};
    printf("  %-9s", label);
    for (int q = 0; q < HGV_NP; q++) {
        printf("  %s %.4g %s", name[q], peak[q] / div[q], unit[q]);
        if (isfinite(limit[q])) printf(" (limit %.4g)", limit[q] / div[q]);
    }
    printf("\n");
}

static void print_recheck(const hgv_problem *p, const hgv_entry_solution *s)
{
    const hgv_recheck *rc = &s->recheck;
    if (!s->has_recheck) return;
    printf("  recheck    RK4 at %g s: downrange %+.1f m, cross-range %+.1f m, altitude %+.2f m, speed %+.3f "
           "m/s\n",
           rc->step, rc->downrange_error, rc->crossrange_error, rc->altitude_error, rc->velocity_error);
    printf("             relative error %.2e (tolerance %.2g), worst path excess %.2f%% (tolerance %.2g%%): "
           "%s\n",
           rc->relative_error, p->recheck_tolerance, 100.0 * rc->max_path_violation,
           100.0 * p->recheck_path_tolerance, rc->passed ? "passed" : "FAILED");
    double limit[HGV_NU];
    hgv_problem_rate_limits(p, limit);
    int alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
    printf("  rates      re-flown peak bank %.3g deg/s", rc->peak_rate[HGV_U_BANK] * DEG);
    if (isfinite(limit[HGV_U_BANK])) printf(" (limit %.3g)", limit[HGV_U_BANK] * DEG);
    printf(", %s %.3g %s", alpha ? "alpha" : "C_L", rc->peak_rate[HGV_U_LIFT] * (alpha ? DEG : 1.0),
           alpha ? "deg/s" : "1/s");
    if (isfinite(limit[HGV_U_LIFT])) printf(" (limit %.3g)", limit[HGV_U_LIFT] * (alpha ? DEG : 1.0));
    printf("\n");
}

/* One line without refinement, else one row per pass (mesh.h). */
static void print_mesh(const hgv_entry_solution *s)
{
    const hgv_mesh_history *h = &s->mesh;
    if (h->npasses < 1) return;
    if (!(h->tolerance > 0.0)) {
        printf("  mesh       largest relative local error %.2e (no refinement: mesh_tolerance unset)\n",
               h->pass[0].max_error);
        return;
    }
    printf("  mesh       pass  intervals  max error  iterations  time\n");
    for (int k = 0; k < h->npasses; k++)
        printf("             %4d  %9d  %9.2e  %10d  %.2f s\n", h->pass[k].pass, h->pass[k].intervals,
               h->pass[k].max_error, h->pass[k].iterations, h->pass[k].time_s);
    printf("             tolerance %.2g: %s\n", h->tolerance, h->met ? "met" : "NOT met");
}

/* The coarse start's stages (mesh.h), when it ran. */
static void print_coarse(const hgv_entry_solution *s)
{
    const hgv_mesh_history *h = &s->mesh;
    if (h->nstages < 1) return;
    double t = 0.0;
    printf("  coarse     ");
    for (int k = 0; k < h->nstages; k++)
        printf("%s%d", k ? ", " : "", h->stage[k].intervals);
    printf(" intervals: ");
    for (int k = 0; k < h->nstages; k++) {
        printf("%s%d", k ? " + " : "", h->stage[k].iterations);
        t += h->stage[k].time_s;
    }
    printf(" iterations, %.3f s; ", t);
    const hgv_mesh_pass *last = &h->stage[h->nstages - 1];
    if (h->stages_used)
        printf("N = %d started from its solution\n", h->pass[0].intervals);
    else
        printf("%s on %d intervals, so N = %d started from the guess\n", hgv_status_str(last->status),
               last->intervals, h->pass[0].intervals);
}

static void print_summary(const hgv_problem *p, const hgv_entry_solution *s)
{
    const hgv_colloc_result *r = &s->r;
    const hgv_mesh_history *h = &s->mesh;
    const double *x = r->x + (size_t)(r->npoints - 1) * r->nx;
    printf("%s: %s, %s, N = %d (%d variables, %d constraints)\n", p->name, hgv_objective_name(s->objective),
           hgv_method_name(r->method), r->intervals, r->nvars, r->ncons);
    printf("  Ipopt      %s after %d iterations", r->ipopt_status_name ? r->ipopt_status_name : "?", r->iterations);
    if (h->npasses + h->nstages > 1)
        printf(" on N = %d; all %d solves %d iterations", r->intervals, h->npasses + h->nstages,
               h->iterations_total);
    printf(", %.3f s (evaluations %.3f s)\n", h->solve_time_s, h->eval_time_s);
    print_coarse(s);
    if (s->recovery[0]) printf("  defaults   %s\n", s->recovery);
    print_objective(s);
    if (s->rate_penalty != 0.0)
        printf("  penalty    control rates %.6g (%s, in the minimised objective, not above)\n", s->rate_penalty,
               hgv_entry_objective_unit(s->objective));
    printf("  final      t %.3f s  h %.3f km  V %.2f m/s  gamma %.3f deg  heading %.3f deg\n", r->tf,
           x[HGV_X_H] / 1e3, x[HGV_X_V], x[HGV_X_GAMMA] * DEG, x[HGV_X_PSI] * DEG);
    printf("             latitude %.4f deg  longitude %.4f deg  downrange %.3f km  cross-range %.3f km\n",
           x[HGV_X_PHI] * DEG, x[HGV_X_THETA] * DEG, s->downrange / 1e3, s->crossrange / 1e3);
    print_peaks("peak", s->peak, s->limit);
    printf("  heat load  %.6g MJ/m2", s->heat_load / 1e6);
    if (s->has_recheck) printf(" (re-flown: %.6g MJ/m2)", s->recheck.heat_load / 1e6);
    printf("\n");
    print_mesh(s);
    print_recheck(p, s);
}

/* ---- main --------------------------------------------------------------------------- */

/* Remove what an earlier run left at path (nothing there is fine; a
 * device or FIFO such as /dev/null is not a result and stays). */
static hgv_status remove_stale(const char *path, hgv_status st, hgv_error *err)
{
    struct stat sb;
    if (!path || (lstat(path, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISLNK(sb.st_mode))) return st;
    if (unlink(path) == 0 || errno == ENOENT) return st;
    int e = errno;
    return st ? st : hgv_error_set(err, HGV_ERR_IO, "hgvopt solve", "cannot remove the old %s: %s", path, strerror(e));
}

/* JSON for a solution or a diagnosed failure; CSV for a solution only.
 * After any failure — of the solve or of a write — no earlier result
 * stays at a path the user named: the CSV is removed, and the JSON too
 * unless it now holds this run's diagnosis. */
static hgv_status write_outputs(const solve_args *a, const hgv_problem *p, const hgv_entry_solution *s,
                                hgv_status solved, hgv_error *err)
{
    hgv_status st = HGV_OK;
    int ok = solved == HGV_OK, json_now = 0;
    if (a->json && (ok || hgv_entry_diagnosed(solved))) {
        st = hgv_entry_write_json(a->json, p, s, err);
        json_now = st == HGV_OK;
    }
    if (st == HGV_OK && ok && a->csv) st = hgv_entry_write_csv(a->csv, p, s, err);
    if (!ok || st != HGV_OK) {
        st = remove_stale(a->csv, st, err);
        if (!json_now || st != HGV_OK) st = remove_stale(a->json, st, err);
    }
    return st;
}

/* The diagnosis of a failed solve, and what was (not) written. */
static int report_failure(const solve_args *a, const hgv_problem *p, hgv_status st, const hgv_error *err)
{
    if (!hgv_entry_diagnosed(st)) return hgv_cli_fail("solve", err);
    fprintf(stderr, "hgvopt solve: %s: %s: %s\n", p->file, hgv_status_str(st), err->message);
    if (a->csv) fprintf(stderr, "hgvopt solve: no solution: the trajectory CSV %s was not written\n", a->csv);
    return hgv_status_exit_code(st);
}

static int run(const void *args, const hgv_problem *p)
{
    const solve_args *a = args;
    hgv_error err;
    hgv_entry_options o;
    int bad = apply_overrides(a, p, &o);
    if (bad >= 0) return bad;
    if (!p->has_solve) {
        fprintf(stderr, "hgvopt solve: %s: the problem has no [solve] section (objective = ...)\n", p->file);
        return 2;
    }
    int minimise = p->objective == HGV_OBJ_MIN_HEAT_LOAD || p->objective == HGV_OBJ_MIN_TIME;
    progress_state ps = {isatty(fileno(stderr)), minimise ? 1 : -1, 0};
    if (!a->quiet) {
        o.progress = show_progress;
        o.progress_ctx = &ps;
    }
    hgv_entry_solution s;
    hgv_status st = hgv_entry_solve(p, &o, &s, &err);
    if (ps.shown) fputc('\n', stderr);
    hgv_error werr;
    hgv_status wst = write_outputs(a, p, &s, st, &werr);
    if (st == HGV_OK && !a->quiet) print_summary(p, &s);
    hgv_entry_solution_free(&s);
    int rc = st == HGV_OK ? 0 : report_failure(a, p, st, &err); /* the diagnosis first */
    if (wst != HGV_OK) {
        int wrc = hgv_cli_fail("solve", &werr);
        return rc ? rc : wrc;
    }
    return rc;
}

int hgv_cmd_solve(int argc, char **argv)
{
    solve_args a;
    int rc = parse_args(argc, argv, &a);
    return rc >= 0 ? rc : hgv_cli_run_problem("solve", a.problem, &a.overrides, run, &a);
}
