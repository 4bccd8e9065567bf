/* hgvopt solve PROBLEM... [--json FILE] [--csv FILE] [--flown FILE]
 *                         [--out DIR [--out-flown]] [--intervals N]
 *                         [--method trapezoidal|hermite-simpson|hermite-simpson-mean|radau-D]
 *                         [--guess straight-line|LAW|RESULT.csv|RESULT.json]
 *                         [--mesh-tolerance TOL [--mesh-max-degree D]] [--coarse N] [--quiet]
 *
 * Solves the optimal control problem of each problem file's [solve]
 * section (entry.h), refining the mesh when asked (mesh.h), rechecks it
 * with the RK4 simulator, prints a summary and writes the summary JSON,
 * the trajectory CSV and the re-flown RK4 trajectory. Every output path is
 * checked before anything is read or solved (exit 3 at once). Nothing is
 * written on bad input. A failure with a solution (the recheck or the mesh
 * tolerance missed: hgv_entry_has_solution) still writes the JSON and the
 * CSVs, marked (README "Outputs"); without one (entry.h, "Failure
 * diagnosis") the diagnosis goes to stderr, the JSON is written with its
 * status, the diagnosis and, under last_iterate, where Ipopt stopped, and
 * the CSVs are not. Whatever this run does not write is removed from the
 * paths named, so no stale result stands in for this one; a failure with
 * no diagnosis (out of memory, internal error) or an output that cannot be
 * written removes them all. Several problems solve one after the other
 * (outputs under --out DIR, named after each file); the exit code is the
 * largest of theirs: 0 converged and rechecked, 1 not converged, mesh
 * tolerance missed or recheck failed, 2 bad input, others per status.h. */
#include "args.h"
#include "base/clock.h"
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
    const char **problems; /* [nproblems] */
    int nproblems;
    const char *json, *csv, *flown, *out, *method, *guess;
    int quiet, out_flown;
    hgv_cli_overrides overrides; /* --intervals, --mesh-tolerance, --coarse */
} solve_args;

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt solve PROBLEM... [--json FILE] [--csv FILE] [--flown FILE]\n"
                 "                    [--out DIR [--out-flown]] [--intervals N]\n"
                 "                    [--method trapezoidal|hermite-simpson|hermite-simpson-mean|radau-D]\n"
                 "                    [--guess straight-line|LAW|RESULT.csv|RESULT.json]\n"
                 "                    [--mesh-tolerance TOL [--mesh-max-degree D]] [--coarse N] [--quiet]\n\n"
                 "Solves the [solve] section of PROBLEM by direct collocation and Ipopt, re-flies the\n"
                 "optimal controls with the RK4 simulator, and prints the optimum, its path peaks and\n"
                 "the recheck errors. Several PROBLEMs are solved one after the other, with one line\n"
                 "each at the end.\n"
                 "  --json FILE      write the summary JSON to FILE (it names the CSVs written)\n"
                 "  --csv FILE       write the trajectory (one row per collocation point) to FILE\n"
                 "  --flown FILE     write the RK4 re-flight of the recheck (every step) to FILE\n"
                 "  --out DIR        for each PROBLEM, DIR/NAME.json and DIR/NAME.csv, NAME its file name\n"
                 "                   without .ini (DIR is created); needed for outputs of several\n"
                 "                   PROBLEMs, and not with --json, --csv or --flown\n"
                 "  --out-flown      with --out: also DIR/NAME.flown.csv\n"
                 "  --intervals N    mesh intervals (overrides solve.intervals)\n"
                 "  --method M       transcription (overrides solve.method); radau-D: Radau collocation\n"
                 "                   of degree D = 1 .. 12 on each interval (radau: radau-4)\n"
                 "  --guess G        initial guess (overrides solve.guess): straight-line, a law name,\n"
                 "                   or an earlier result: a trajectory CSV, or a solve's JSON naming\n"
                 "                   one, on any mesh or method (then no coarse start)\n"
                 "  --mesh-tolerance TOL  refine the mesh until every interval's relative local error\n"
                 "                   is at most TOL (overrides solve.mesh_tolerance; 0: no refinement)\n"
                 "  --mesh-max-degree D  with --mesh-tolerance and a Radau method: hp refinement, an\n"
                 "                   interval's degree raised up to D before it is split (overrides\n"
                 "                   solve.mesh_max_degree; 0: only split)\n"
                 "  --coarse N       coarse start: solve on N, 4N, ... intervals first, each started from\n"
                 "                   the last (overrides solve.coarse_intervals, default 25; 0: none)\n"
                 "  --quiet          print nothing but errors (no progress line, no summary)\n"
                 "Every output path is checked before anything is solved (exit 3 at once).\n"
                 "When the optimiser converged but the recheck (or the mesh tolerance) failed, the\n"
                 "JSON and CSVs are still written, marked: JSON status and has_solution, a CSV's first\n"
                 "line '# hgvopt: STATUS: ...'. Without a solution the diagnosis goes to stderr, the\n"
                 "JSON is written with its status and diagnosis, and no CSV; an old file at a path\n"
                 "this run does not write is removed; when there is no diagnosis (exit 3, 4, 9) an\n"
                 "old JSON is removed too.\n"
                 "exit codes: 0 solved and rechecked, 1 not converged, mesh tolerance missed or recheck\n"
                 "            failed, 2 bad input, 3 file I/O, 4 out of memory, 5 non-finite model value,\n"
                 "            6 infeasible, 7 iteration limit, 8 solver failure, 9 internal error;\n"
                 "            of several PROBLEMs, the largest of their codes\n");
}

/* One argument of the command line (args.h). */
static void parse_one(hgv_args *g, void *ctx)
{
    solve_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) || hgv_args_string(g, "--json", NULL, &a->json) ||
           hgv_args_string(g, "--csv", NULL, &a->csv) || hgv_args_string(g, "--flown", NULL, &a->flown) ||
           hgv_args_string(g, "--out", "-o", &a->out) ||
           hgv_args_flag(g, "--out-flown", NULL, &a->out_flown) ||
           hgv_args_string(g, "--method", NULL, &a->method) ||
           hgv_args_string(g, "--guess", NULL, &a->guess) ||
           hgv_args_override(g, "--mesh-tolerance", "solve.mesh_tolerance", &a->overrides) ||
           hgv_args_override_int(g, "--intervals", "solve.intervals", &a->overrides) ||
           hgv_args_override_int(g, "--mesh-max-degree", "solve.mesh_max_degree", &a->overrides) ||
           hgv_args_override_int(g, "--coarse", "solve.coarse_intervals", &a->overrides) ||
           hgv_args_positional_list(g, a->problems, &a->nproblems));
}

/* NAME of DIR/NAME.json: the problem file's name without its directory
 * and a final ".ini". */
static void stem(const char *problem, char *out, size_t size)
{
    const char *base = strrchr(problem, '/');
    base = base ? base + 1 : problem;
    size_t n = strlen(base);
    if (n > 4 && !strcmp(base + n - 4, ".ini")) n -= 4;
    snprintf(out, size, "%.*s", (int)n, base);
}

/* The option combinations, and two problems that would write one name. */
static void check_combination(hgv_args *g, const solve_args *a)
{
    const char *one = a->json ? "--json" : a->csv ? "--csv" : a->flown ? "--flown" : NULL;
    if (a->out && one) {
        hgv_args_fail(g, "--out DIR names every output (DIR/NAME.json, DIR/NAME.csv): not with %s", one);
    } else if (a->out_flown && !a->out) {
        hgv_args_fail(g, "--out-flown needs --out DIR (or give --flown FILE)");
    } else if (one && a->nproblems > 1) {
        hgv_args_fail(g,
                      "%s names one file, and %d problem files are given: use --out DIR (DIR/NAME.json, "
                      "DIR/NAME.csv for each)",
                      one, a->nproblems);
    } else if (a->guess && !hgv_entry_guess_known(a->guess) && !hgv_entry_guess_is_file(a->guess)) {
        hgv_args_fail(g,
                      "--guess takes straight-line, a law (hgvopt simulate --list-laws) or an earlier "
                      "result's FILE.csv or FILE.json, not '%s'",
                      a->guess);
    } else if (a->method) {
        hgv_method m;
        if (!hgv_method_parse(a->method, &m)) hgv_args_fail(g, HGV_CLI_METHOD_HELP ", not '%s'", a->method);
    }
    for (int i = 0; a->out && g->rc < 0 && i < a->nproblems; i++)
        for (int j = 0; j < i; j++) {
            char si[1024], sj[1024];
            stem(a->problems[i], si, sizeof si), stem(a->problems[j], sj, sizeof sj);
            if (!strcmp(si, sj)) {
                hgv_args_fail(g, "%s and %s would both write %s/%s.json", a->problems[j], a->problems[i],
                              a->out, si);
                break;
            }
        }
}

/* -1 when the arguments are fine, else the exit code. */
static int parse_args(int argc, char **argv, solve_args *a)
{
    const char **list = a->problems;
    memset(a, 0, sizeof *a);
    a->problems = list;
    hgv_args g;
    hgv_args_parse(&g, "solve", argc, argv, usage, parse_one, a);
    if (g.rc < 0 && a->nproblems > 0) check_combination(&g, a);
    return hgv_args_end(&g, a->nproblems == 0);
}

/* The command-line method and guess, into o (the problem keys are in p
 * already: hgv_cli_overrides_apply; both were checked when parsed). */
static void apply_overrides(const solve_args *a, const hgv_problem *p, hgv_entry_options *o)
{
    hgv_entry_options_default(p, o);
    o->relax = 1; /* an infeasible problem names the constraint to relax */
    int mesh_set = 0;
    for (int k = 0; k < a->overrides.n; k++)
        mesh_set |= !strcmp(a->overrides.o[k].key, "solve.intervals") || !strcmp(a->overrides.o[k].key, "solve.mesh_tolerance");
    o->recover = !mesh_set && !a->method; /* the default solve recovers from a failed recheck (entry.h) */
    if (a->guess) o->guess = a->guess;
    if (a->method) hgv_method_parse(a->method, &o->method);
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

static const char *side_word(hgv_zone_pass z)
{
    return z == HGV_PASS_LEFT ? "left" : z == HGV_PASS_RIGHT ? "right" : "-";
}

/* Each zone's side and clearances; with pass = auto every combination solved (entry.h, "Sides"). */
static void print_zones(const hgv_problem *p, const hgv_entry_solution *s)
{
    for (int z = 0; z < s->nzones; z++) {
        printf("  %-9s  %s (radius %.4g km): passed %s%s, clearance %.3f km", z ? "" : "zones", p->zones[z].name,
               p->zones[z].radius / 1e3, side_word(s->zone_side[z]),
               s->zone_side[z] != s->zone_pass[z] ? " (guessed on the other side)" : "", s->zone_clearance[z] / 1e3);
        if (s->has_recheck) printf(" (re-flown %.3f km)", s->recheck.zone_clearance[z] / 1e3);
        printf("\n");
    }
    for (int k = 0; k < s->nsides; k++) {
        const hgv_entry_side *sd = &s->sides[k];
        printf("  %-9s  ", k ? "" : "sides");
        for (int z = 0, n = 0; z < s->nzones; z++)
            if (p->zones[z].pass == HGV_PASS_AUTO) printf("%s%s %s", n++ ? ", " : "", p->zones[z].name, side_word(sd->pass[z]));
        if (sd->stopped_at >= 0)
            printf(": stopped against zone %s's side constraint (no track on that side)", p->zones[sd->stopped_at].name);
        else
            printf(": %s", hgv_status_str(sd->status));
        if (isfinite(sd->objective_value)) printf(", objective %.6g %s", sd->objective_value, hgv_entry_objective_unit(s->objective));
        printf(", %d iterations, %.2f s%s\n", sd->iterations, sd->time_s, sd->chosen ? "  <- best" : "");
    }
}

/* Per waypoint: the leg's end time, the miss there, the re-flown closest approach. */
static void print_waypoints(const hgv_problem *p, const hgv_entry_solution *s)
{
    for (int k = 0; k < p->nwaypoints && k < s->nwaypoints; k++)
        printf("  %-9s  %-10s at t = %.3f s: miss %.3f km, re-flown closest %.3f km at t = %.3f s (radius %.3f km)\n",
               k ? "" : "waypoints", p->waypoints[k].name, s->waypoint_time[k], s->waypoint_miss[k] / 1e3,
               s->waypoint_flown_miss[k] / 1e3, s->waypoint_flown_time[k], p->waypoints[k].capture_radius / 1e3);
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
    printf("  mesh       pass  intervals  points  max error  iterations  time\n");
    for (int k = 0; k < h->npasses; k++)
        printf("             %4d  %9d  %6d  %9.2e  %10d  %.2f s\n", h->pass[k].pass, h->pass[k].intervals,
               h->pass[k].points, h->pass[k].max_error, h->pass[k].iterations, h->pass[k].time_s);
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
    const char *unused = hgv_cli_hp_unused(p, r->method, s->mesh.tolerance);
    if (unused) printf("             mesh_max_degree %d not used: %s\n", p->mesh_max_degree, unused);
    print_recheck(p, s);
    print_zones(p, s);
    print_waypoints(p, s);
}

/* ---- main --------------------------------------------------------------------------- */

/* One problem's run: its output paths and, for the closing lines of
 * several, how it ended. */
typedef struct {
    const solve_args *a;
    const char *problem;
    const char *dir;                /* --out DIR (created when written), or NULL */
    const char *json, *csv, *flown; /* this problem's outputs, NULL when not asked for */
    char buf[3][4200];
    /* how it ended */
    int rc, solution;
    char objective[96];
    int iterations;
} solve_run;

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

/* The CSVs when there is a solution (a failed one's marked), then the
 * JSON, which names them, for a solution or a diagnosed failure. After
 * it, each path named holds this run's output or nothing: what was not
 * written is removed, and everything after a write that failed. */
static hgv_status write_outputs(const solve_run *r, const hgv_problem *p, const hgv_entry_solution *s,
                                hgv_status solved, hgv_error *err)
{
    hgv_status st = HGV_OK;
    int json_ok = solved == HGV_OK || hgv_entry_diagnosed(solved), sol = json_ok && hgv_entry_has_solution(s);
    const char *csv = NULL, *flown = NULL;
    int json_done = 0;
    if (r->dir && json_ok) st = hgv_report_make_dir(r->dir, err);
    if (st == HGV_OK && sol && r->csv && (st = hgv_entry_write_csv(r->csv, p, s, err)) == HGV_OK)
        csv = r->csv;
    if (st == HGV_OK && sol && r->flown) {
        st = hgv_entry_write_flown_csv(r->flown, p, s, err);
        if (st == HGV_OK) flown = r->flown;
        if (st == HGV_ERR_EVAL) { /* the re-flight itself fails (as the recheck said): no file of it */
            if (!r->a->quiet)
                fprintf(stderr, "hgvopt solve: %s: the re-flight cannot be written: %s\n", p->file,
                        err->message);
            st = HGV_OK;
        }
    }
    if (st == HGV_OK && json_ok && r->json) {
        hgv_entry_files f = {csv, flown};
        st = hgv_entry_write_json_files(r->json, p, s, &f, err);
        json_done = st == HGV_OK;
    }
    if (st != HGV_OK) csv = flown = NULL, json_done = 0; /* a write failed: leave no part of this run */
    if (!csv) st = remove_stale(r->csv, st, err);
    if (!flown) st = remove_stale(r->flown, st, err);
    if (!json_done) st = remove_stale(r->json, st, err);
    return st;
}

/* The diagnosis of a failed solve, and what was (not) written. */
static int report_failure(const solve_run *r, const hgv_problem *p, int solution, hgv_status st,
                          const hgv_error *err)
{
    if (!hgv_entry_diagnosed(st)) return hgv_cli_fail("solve", err);
    fprintf(stderr, "hgvopt solve: %s: %s: %s\n", p->file, hgv_status_str(st), err->message);
    const char *csvs[2] = {r->csv, r->flown}, *what[2] = {"trajectory CSV", "re-flown CSV"};
    for (int k = 0; k < 2; k++)
        if (csvs[k] && solution)
            fprintf(stderr, "hgvopt solve: the converged solution is kept, marked as failed: the %s %s\n",
                    what[k], csvs[k]);
        else if (csvs[k])
            fprintf(stderr, "hgvopt solve: no solution: the %s %s was not written\n", what[k], csvs[k]);
    return hgv_status_exit_code(st);
}

/* "cross-range 1234.567 km" for the closing lines. */
static void objective_text(const hgv_entry_solution *s, char *buf, size_t size)
{
    double v = s->objective_value;
    switch (s->objective) {
    case HGV_OBJ_MAX_DOWNRANGE:
        snprintf(buf, size, "downrange %.3f km", v / 1e3);
        break;
    case HGV_OBJ_MAX_CROSSRANGE:
        snprintf(buf, size, "cross-range %.3f km", v / 1e3);
        break;
    case HGV_OBJ_MIN_HEAT_LOAD:
        snprintf(buf, size, "heat load %.6g MJ/m2", v / 1e6);
        break;
    case HGV_OBJ_MIN_TIME:
    case HGV_OBJ_MAX_TIME:
        snprintf(buf, size, "final time %.4f s", v);
        break;
    case HGV_OBJ_MAX_VELOCITY:
        snprintf(buf, size, "final speed %.4f m/s", v);
        break;
    }
}

static int run(const void *args, const hgv_problem *p)
{
    solve_run *r = (solve_run *)args; /* ours: hgv_cli_run_problem passes it through */
    const solve_args *a = r->a;
    hgv_error err;
    hgv_entry_options o;
    apply_overrides(a, p, &o);
    if (!p->has_solve) {
        fprintf(stderr, "hgvopt solve: %s: the problem has no [solve] section (objective = ...)\n", p->file);
        return 2;
    }
    if (hgv_entry_guess_is_file(o.guess) && hgv_entry_guess_file_check(p, o.guess, &err) != HGV_OK)
        return hgv_cli_fail("solve", &err); /* before any solve, and nothing written */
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
    hgv_status wst = write_outputs(r, p, &s, st, &werr);
    if (st == HGV_OK && !a->quiet) print_summary(p, &s);
    r->solution = hgv_entry_has_solution(&s);
    if (r->solution) objective_text(&s, r->objective, sizeof r->objective);
    r->iterations = s.mesh.iterations_total;
    hgv_entry_solution_free(&s);
    int rc = st == HGV_OK ? 0 : report_failure(r, p, r->solution, st, &err); /* the diagnosis first */
    if (wst != HGV_OK) {
        int wrc = hgv_cli_fail("solve", &werr);
        return rc ? rc : wrc;
    }
    return rc;
}

/* Problem i's output paths (--json / --csv / --flown, or under --out). */
static void run_paths(const solve_args *a, int i, solve_run *r)
{
    memset(r, 0, sizeof *r);
    r->a = a;
    r->problem = a->problems[i];
    if (!a->out) {
        r->json = a->json, r->csv = a->csv, r->flown = a->flown;
        return;
    }
    char name[1024];
    stem(a->problems[i], name, sizeof name);
    r->dir = a->out;
    snprintf(r->buf[0], sizeof r->buf[0], "%s/%s.json", a->out, name);
    snprintf(r->buf[1], sizeof r->buf[1], "%s/%s.csv", a->out, name);
    snprintf(r->buf[2], sizeof r->buf[2], "%s/%s.flown.csv", a->out, name);
    r->json = r->buf[0], r->csv = r->buf[1], r->flown = a->out_flown ? r->buf[2] : NULL;
}

/* Every output path, before anything is read or solved. When one cannot
 * be written, what earlier runs left at the others is removed (as after
 * any failure: no earlier result stays at a path named). */
static int check_outputs(const solve_args *a, solve_run *runs)
{
    hgv_cli_output dir = {"--out", a->out, HGV_PATH_DIR};
    int rc = hgv_cli_check_outputs("solve", &dir, 1);
    struct stat sb;
    int files = !a->out || stat(a->out, &sb) == 0; /* under a DIR yet to be made no file can be in the way */
    for (int i = 0; rc < 0 && files && i < a->nproblems; i++) {
        hgv_cli_output f[3] = {{a->out ? "--out" : "--json", runs[i].json, HGV_PATH_FILE},
                               {a->out ? "--out" : "--csv", runs[i].csv, HGV_PATH_FILE},
                               {a->out ? "--out-flown" : "--flown", runs[i].flown, HGV_PATH_FILE}};
        rc = hgv_cli_check_outputs("solve", f, 3);
    }
    for (int i = 0; rc >= 0 && i < a->nproblems; i++) {
        hgv_error err; /* a path that cannot be written cannot be cleared either: nothing more to say */
        remove_stale(runs[i].json, remove_stale(runs[i].csv, remove_stale(runs[i].flown, HGV_OK, &err), &err),
                     &err);
    }
    return rc;
}

/* One line per problem after several: how each ended. */
static void print_closing(const solve_args *a, const solve_run *runs, const double *secs, int worst)
{
    printf("hgvopt solve: %d problems, exit %d (the largest of theirs)\n", a->nproblems, worst);
    for (int i = 0; i < a->nproblems; i++) {
        const solve_run *r = &runs[i];
        static const char *const meaning[] = {"solved and rechecked",
                                              "not converged, or the mesh tolerance or "
                                              "recheck missed",
                                              "bad input",
                                              "file I/O",
                                              "out of memory",
                                              "non-finite model value",
                                              "infeasible",
                                              "iteration limit",
                                              "solver failure",
                                              "internal error"};
        printf("  %s: exit %d (%s)", r->problem, r->rc, r->rc >= 0 && r->rc <= 9 ? meaning[r->rc] : "?");
        if (r->solution) printf(", %s%s", r->objective, r->rc ? " (kept, marked)" : "");
        if (r->iterations > 0) printf(", %d iterations", r->iterations);
        printf(", %.2f s\n", secs[i]);
    }
}

int hgv_cmd_solve(int argc, char **argv)
{
    solve_args a;
    a.problems = calloc((size_t)argc, sizeof *a.problems);
    solve_run *runs = calloc((size_t)argc, sizeof *runs);
    double *secs = calloc((size_t)argc, sizeof *secs);
    if (!a.problems || !runs || !secs) {
        free(a.problems), free(runs), free(secs);
        return hgv_cli_nomem("solve");
    }
    int rc = parse_args(argc, argv, &a);
    for (int i = 0; rc < 0 && i < a.nproblems; i++)
        run_paths(&a, i, &runs[i]);
    if (rc < 0) rc = check_outputs(&a, runs);
    if (rc < 0) {
        rc = 0;
        for (int i = 0; i < a.nproblems; i++) {
            double t0 = hgv_clock_s();
            runs[i].rc = hgv_cli_run_problem("solve", a.problems[i], &a.overrides, run, &runs[i]);
            secs[i] = hgv_clock_s() - t0;
            if (runs[i].rc > rc) rc = runs[i].rc;
        }
        if (a.nproblems > 1 && !a.quiet) print_closing(&a, runs, secs, rc);
    }
    free(a.problems), free(runs), free(secs);
    return rc;
}
