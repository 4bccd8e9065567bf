/* hgvopt sensitivity PROBLEM [--params LIST] [--out DIR] [--check-fd] [--fd-step H]
 *                            [--resolve] [--frac F] [--intervals N] [--set KEY=VALUE] [--quiet]
 *                            [-j N] [--shard K/N]
 *
 * Solves PROBLEM's [solve] section, then differentiates the optimum with
 * respect to model parameters from the KKT system at the optimum
 * (sensitivity.h): dV/dp of the objective, its elasticity, the first-order
 * objective at p (1 -+ F), d tf/dp, d h(t)/dp and the peaks' derivatives.
 * --check-fd re-solves at p (1 -+ H) and p (1 -+ H/2) and prints the
 * finite-difference slope beside the KKT one; --resolve re-solves at
 * p (1 -+ F). Writes DIR/sensitivity.csv, DIR/sensitivity.json and
 * DIR/sensitivity-trajectory.csv. --set KEY=VALUE changes the problem
 * first. Exit codes as hgvopt solve; a recheck failure of the base solve
 * is reported but does not stop the command.
 *
 * With --out, the re-solves are the points of a study of kind
 * "sensitivity" (sensitivity_study.c) run by the study runner: -j N worker
 * processes, --shard K/N (records only, no table), resume from the
 * records DIR/points/NNNN.json; the table is always assembled from the
 * records, so it is the same however the points were run. */
#include "args.h"
#include "commands.h"
#include "hgvopt/hgvopt.h"
#include "hgvopt/sensitivity.h"
#include "study_cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
    const char *problem, *params, *out;
    int check_fd, resolve, quiet;
    int jobs, shard, nshards; /* -j N, --shard K/N */
    double fd_step, frac;
    hgv_cli_overrides overrides; /* --set KEY=VALUE and --intervals, in order */
} sens_args;

static void usage(FILE *out)
{
    fprintf(out,
            "usage: hgvopt sensitivity PROBLEM [--params LIST] [--out DIR] [--check-fd] [--fd-step H]\n"
            "                          [--resolve] [--frac F] [--intervals N] [--set KEY=VALUE] [--quiet]\n"
            "                          [-j N] [--shard K/N]\n\n"
            "Solves PROBLEM's [solve] section and differentiates the optimum with respect to model\n"
            "parameters from the KKT system at the optimum (exact Lagrangian Hessian and active\n"
            "constraint Jacobian, factorised with UMFPACK): per parameter the derivative and elasticity\n"
            "of the objective, the first-order objective at p(1 -+ F), d tf/dp, d h(t)/dp at 25/50/75 %%\n"
            "of tf and the derivatives of the peak heat flux, dynamic pressure and load factor.\n"
            "  --params LIST  comma-separated problem keys (default: the drag polar or L/D, mass, nose\n"
            "                 radius, scale height, density and each finite limit); accepted keys:\n"
            "                 ");
    const char *const *k = hgv_sens_param_keys();
    for (int i = 0; k[i]; i++)
        fprintf(out, "%s%s", k[i], k[i + 1] ? (i % 3 == 2 ? ",\n                 " : ", ") : "\n");
    fprintf(out, "                 (vehicle.lift_to_drag with aero = polar scales C_D0 and K together)\n"
                 "  --out DIR      write DIR/sensitivity.csv, sensitivity.json, sensitivity-trajectory.csv\n"
                 "  --check-fd     re-solve at p(1 -+ H) and p(1 -+ H/2) (warm-started) and print the\n"
                 "                 finite-difference slope and its error estimate beside the KKT slope\n"
                 "  --fd-step H    relative step of --check-fd (default 1e-3)\n"
                 "  --resolve      re-solve at p(1 -+ F) beside the first-order prediction\n"
                 "  --frac F       relative change of the predictions (default 0.2, the paper's +-20 %%)\n"
                 "  --intervals N  mesh intervals (overrides solve.intervals)\n"
                 "  --set KEY=VALUE  change a numeric problem key first, VALUE with its unit as in\n"
                 "                 the problem file (e.g. --set 'limits.heat_flux=1.5 MW/m2'); repeatable\n"
                 "  --quiet        print nothing but errors\n"
                 "  (with --out, exit code 1 also means re-solve points are still missing: rerun)\n"
                 "  -j N           run the re-solves of --check-fd / --resolve in N worker processes\n"
                 "                 (needs --out); each re-solves its points warm from the base optimum\n"
                 "  --shard K/N    run only shard K of N of the re-solve points (one per machine or array\n"
                 "                 task) and write their records, no table; then rerun without --shard\n"
                 "                 into the same DIR (or with the shards' points/ copied in) to assemble\n"
                 "  resume         the re-solves are kept as DIR/points/NNNN.json (atomic); a rerun keeps\n"
                 "                 the points whose record matches (problem bytes, settings, point) and\n"
                 "                 redoes only the others; the table is the same for any -j or sharding\n"
                 "exit codes: 0 done, 1 the base solve did not converge, 2 bad input, 3 file I/O,\n"
                 "            4 out of memory, 5 non-finite model value, 6 infeasible, 7 iteration limit,\n"
                 "            8 solver failure or singular KKT matrix, 9 internal error\n");
}

/* One argument of the command line (args.h). */
static void parse_one(hgv_args *g, void *ctx)
{
    sens_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) ||
           hgv_args_flag(g, "--check-fd", NULL, &a->check_fd) ||
           hgv_args_flag(g, "--resolve", NULL, &a->resolve) ||
           hgv_args_string(g, "--params", NULL, &a->params) || hgv_args_string(g, "--out", NULL, &a->out) ||
           hgv_args_set(g, "--set", &a->overrides) || hgv_args_int(g, "-j", "--jobs", 1, 64, &a->jobs) ||
           hgv_study_cli_shard(g, &a->shard, &a->nshards) ||
           hgv_args_override_int(g, "--intervals", "solve.intervals", &a->overrides) ||
           hgv_args_number(g, "--fd-step", 0.0, 1.0, HGV_ARGS_OPEN_LO | HGV_ARGS_OPEN_HI, &a->fd_step) ||
           hgv_args_number(g, "--frac", 0.0, 1.0, HGV_ARGS_OPEN_LO | HGV_ARGS_OPEN_HI, &a->frac) ||
           hgv_args_positional(g, &a->problem));
}

/* -1 when the arguments are fine, else the exit code. */
static int parse_args(int argc, char **argv, sens_args *a)
{
    memset(a, 0, sizeof *a);
    a->fd_step = 1e-3;
    a->frac = 0.2;
    a->jobs = 1;
    a->shard = a->nshards = 1;
    hgv_args g;
    hgv_args_parse(&g, "sensitivity", argc, argv, usage, parse_one, a);
    if (g.rc < 0 && a->problem && !a->out && (a->jobs > 1 || a->nshards > 1))
        hgv_args_fail(&g, "-j and --shard need --out DIR (the re-solve records go to DIR/points)");
    return hgv_args_end(&g, !a->problem);
}

/* Split LIST at commas into keys (pointers into buf). Returns the count or -1. */
static int split_params(const char *list, char *buf, size_t size, const char **keys, int max)
{
    snprintf(buf, size, "%s", list);
    int n = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        while (*tok == ' ')
            tok++;
        if (!*tok) continue;
        if (n == max) return -1;
        keys[n++] = tok;
    }
    return n;
}

/* ---- printing ----------------------------------------------------------------------- */

/* Objective values in km for ranges, else in their unit. */
static double display_scale(hgv_objective o, const char **unit)
{
    *unit = hgv_entry_objective_unit(o);
    if (!strcmp(*unit, "m")) {
        *unit = "km";
        return 1e-3;
    }
    return 1.0;
}

static void print_header(const hgv_problem *p, const hgv_entry_solution *s, const hgv_sens_result *res)
{
    const hgv_kkt_info *k = &res->kkt;
    const char *u;
    double sc = display_scale(res->objective, &u);
    printf("%s: %s, %s, N = %d: objective %.6f %s, tf %.3f s\n", p->name, hgv_objective_name(res->objective),
           hgv_method_name(res->method), res->intervals, res->objective_value * sc, u, res->tf);
    const hgv_mesh_history *h = &s->mesh;
    printf("  base solve   %s after %d iterations", s->r.ipopt_status_name, s->r.iterations);
    if (h->nstages > 0) printf(" (%d with the coarse start)", h->iterations_total);
    printf(", %.3f s%s\n", h->solve_time_s, s->status == HGV_ERR_RECHECK ? " (recheck FAILED: see the warning)" : "");
    printf(
        "  KKT          %d x %d, %d non-zeros: %d free variables, %d equality + %d active inequality rows,\n"
        "               %d fixed variables (%d at an active bound), %d undetermined, %d near the active-set "
        "threshold\n",
        k->dim, k->dim, k->nnz, k->nfree, k->nequality, k->nactive, k->nfixed, k->nbound_active,
        k->nundetermined, k->nambiguous);
    printf("  UMFPACK      symbolic %.2f ms, numeric %.2f ms, solve %.2f ms (assembly %.2f ms); rcond %.2g, "
           "inertia parity %s, stationarity %.1e\n",
           1e3 * k->symbolic_time_s, 1e3 * k->numeric_time_s, 1e3 * k->solve_time_s, 1e3 * k->assemble_time_s,
           k->rcond, k->inertia_parity_ok ? "ok" : "WRONG", k->stationarity);
    printf("  optimum      %s\n", res->polished        ? "polished to tol 1e-11 before the analysis"
                                  : res->polish_failed ? "as solved (the polish to tol 1e-11 was not usable)"
                                                       : "as solved");
    if (k->singular)
        printf("  warning      the KKT matrix is singular (no second-order sufficiency: e.g. a bang-bang or\n"
               "               singular control arc): objective derivatives from the multipliers only, no\n"
               "               trajectory derivatives (n/a)\n");
    else if (k->rcond < 1e-12 || k->nambiguous > 0 || !k->inertia_parity_ok)
        printf("  warning      %s%s%s: the derivatives may be unreliable; check them with --check-fd\n",
               k->rcond < 1e-12 ? "the KKT matrix is nearly singular" : "",
               k->rcond < 1e-12 && k->nambiguous > 0 ? ", " : "",
               k->nambiguous > 0       ? "the active set is ambiguous"
               : !k->inertia_parity_ok ? "the inertia is wrong"
                                       : "");
}

/* A %12.5g number, or n/a. */
static void print_num(double v)
{
    if (isfinite(v))
        printf(" %12.5g", v + 0.0);
    else
        printf(" %12s", "n/a");
}

/* One re-solved side: the objective, or why there is none. */
static void print_side(double V, hgv_status st, double sc)
{
    if (st == HGV_OK)
        printf(" %11.3f", V * sc);
    else
        printf(" %11s", st == HGV_ERR_INFEASIBLE ? "infeasible" : "failed");
}

static void print_resolved(const hgv_sens_param *sp, double sc)
{
    printf("  %-24s %12s %14s %11s", "", "", "", "");
    print_side(sp->V_lo_solved, sp->resolve_status_lo, sc);
    print_side(sp->V_hi_solved, sp->resolve_status_hi, sc);
    printf("   (re-solved)\n");
}

static void print_table(const hgv_sens_result *res, int fd, int resolve)
{
    const char *u;
    double sc = display_scale(res->objective, &u);
    int pct = (int)lround(100.0 * res->frac);
    printf("  %-24s %12s %14s %11s %11s %11s %12s %12s", "parameter", "value", "dV/dp", "elasticity", "", "",
           "dtf/dp", "dpeak_q/dp");
    if (fd) printf(" %14s %9s %9s", "FD dV/dp", "FD error", "KKT-FD");
    printf("\n  %-24s %12s %14s %11s  V(-%d%%) %-4s V(+%d%%) %-4s %12s %12s", "", "", "[V/p]", "", pct, u,
           pct, u, "[s/p]", "[W/m2/p]");
    if (fd) printf(" %14s %9s %9s", "(Richardson)", "(rel, h/2)", "(rel)");
    printf("\n");
    for (int i = 0; i < res->nparams; i++) {
        const hgv_sens_param *sp = &res->param[i];
        printf("  %-24s %12.6g %14.7g %11.6f %11.3f %11.3f", sp->key, sp->value, sp->dV + 0.0,
               sp->elasticity + 0.0, sp->V_lo * sc, sp->V_hi * sc);
        print_num(sp->dtf), print_num(sp->dpeak[HGV_P_HEAT]);
        if (fd && sp->has_fd) {
            /* relative to the slope, floored at 1e-6 V / p (an elasticity of 1e-6: zero up to noise) */
            double ref = fmax(fmax(fabs(sp->fd_dV_extrap), fabs(sp->dV)),
                              1e-6 * fabs(res->objective_value / sp->value));
            printf(" %14.7g %9.1e %9.1e", sp->fd_dV_extrap + 0.0, sp->fd_error / ref,
                   fabs(sp->dV - sp->fd_dV_extrap) / ref);
        }
        printf("\n");
        if (resolve && sp->has_resolve) print_resolved(sp, sc);
        if (sp->limit >= 0)
            printf("  %-24s %12s %14.7g   (sum of the path multipliers)\n", "", "", sp->mult_sum);
    }
}

/* ---- running ------------------------------------------------------------------------ */

static hgv_status write_outputs(const char *dir, const hgv_sens_result *res, int quiet, hgv_error *err)
{
    if (hgv_report_make_dir(dir, err)) return err->status;
    const char *name[3] = {"sensitivity.csv", "sensitivity.json", "sensitivity-trajectory.csv"};
    hgv_status st = HGV_OK;
    for (int f = 0; f < 3 && !st; f++) {
        char path[1100];
        snprintf(path, sizeof path, "%s/%s", dir, name[f]);
        st = f == 0   ? hgv_sens_write_table_csv(path, res, err)
             : f == 1 ? hgv_sens_write_json(path, res, err)
                      : hgv_sens_write_trajectory_csv(path, res, err);
        if (!st && !quiet) printf("wrote %s\n", path);
    }
    return st;
}

/* Re-solves for --check-fd and --resolve; a failed re-solve is reported and skipped. */
static void run_resolves(const sens_args *a, const hgv_problem *p, const hgv_entry_solution *s,
                         hgv_sens_result *res)
{
    for (int i = 0; i < res->nparams; i++) {
        hgv_error err;
        if (a->check_fd && hgv_sens_check_fd(p, s, a->fd_step, res, i, &err))
            fprintf(stderr, "hgvopt sensitivity: FD check of %s: %s\n", res->param[i].key, err.message);
        if (a->resolve && hgv_sens_resolve_range(p, s, res, i, &err) && !a->quiet)
            fprintf(stderr, "hgvopt sensitivity: a re-solve of %s at %g x (1 -+ %g) failed: %s\n",
                    res->param[i].key, res->param[i].value, res->frac, err.message);
    }
}

/* The --set / --intervals overrides as text (the study's meta). */
static void sets_text(const hgv_cli_overrides *ov, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = 0;
    for (int i = 0; i < ov->n && n < size; i++)
        n += ov->o[i].value_text
                 ? (size_t)snprintf(buf + n, size - n, "%s%s=%s", i ? "," : "", ov->o[i].key, ov->o[i].value_text)
                 : (size_t)snprintf(buf + n, size - n, "%s%s=%.17g", i ? "," : "", ov->o[i].key, ov->o[i].value);
}

static void report_failures(const hgv_study *s, const hgv_study_record *recs)
{
    for (int i = 0; i < s->npoints; i++)
        if (recs[i].present && recs[i].status != HGV_OK)
            fprintf(stderr, "hgvopt sensitivity: re-solve %d (%s, %s = %.10g) failed: %s\n", i,
                    s->points[i].label, s->points[i].ov[0].key, s->points[i].ov[0].value, recs[i].message);
}

/* The re-solves as a study into a->out (-j, --shard, resume), then, unless
 * this is one shard of several, their results from every record in a->out.
 * -1 when res is complete, else the exit code (0: a shard done; 1: stopped
 * early or points missing). */
static int run_study(const sens_args *a, const hgv_problem *p, const hgv_entry_options *o,
                     const hgv_entry_solution *s, hgv_sens_result *res)
{
    char sets[2048];
    sets_text(&a->overrides, sets, sizeof sets);
    hgv_study st;
    hgv_error err;
    if (hgv_sens_study_build(&st, p, res, a->check_fd ? a->fd_step : 0.0, a->resolve, sets, &err)) {
        hgv_study_free(&st);
        return hgv_cli_fail("sensitivity", &err);
    }
    hgv_sens_study_ctx ctx = {p, o->scaling, s};
    hgv_study_run_options ro;
    hgv_study_run_options_default(&ro);
    ro.jobs = a->jobs, ro.shard = a->shard, ro.nshards = a->nshards;
    ro.stop_after = hgv_study_cli_stop_after();
    ro.eval = hgv_sens_study_eval, ro.eval_ctx = &ctx;
    hgv_study_stats stats;
    hgv_status rs = hgv_study_run(&st, p, a->out, &ro, &stats, &err);
    hgv_study_free(&st);
    if (rs) return hgv_cli_fail("sensitivity", &err);
    if (!a->quiet)
        fprintf(stderr,
                "hgvopt sensitivity: shard %d/%d: %d of %d re-solve points: solved %d, kept %d (already "
                "done), %d failed, %.1f s%s\n",
                a->shard, a->nshards, stats.assigned, stats.total, stats.evaluated, stats.kept, stats.failed,
                stats.wall_s, stats.stopped ? " (stopped early: HGVOPT_STOP_AFTER)" : "");
    if (stats.stopped) return 1;
    if (a->nshards > 1) return 0; /* the records are this shard's result */
    const char *dirs[1] = {a->out};
    hgv_study_record *recs;
    int missing;
    if (hgv_study_load(dirs, 1, &st, &recs, &missing, &err)) return hgv_cli_fail("sensitivity", &err);
    hgv_sens_study_apply(&st, recs, res, &missing);
    if (!a->quiet) report_failures(&st, recs);
    hgv_study_records_free(&recs);
    hgv_study_free(&st);
    if (missing)
        fprintf(stderr, "hgvopt sensitivity: %d re-solve points have no record: rerun to complete\n",
                missing);
    return missing ? 1 : -1;
}

static int differentiate(const sens_args *a, const hgv_problem *p, const hgv_entry_options *o,
                         const hgv_entry_solution *s)
{
    const char *keys[HGV_SENS_MAX_PARAMS];
    char buf[2048];
    int n = a->params ? split_params(a->params, buf, sizeof buf, keys, HGV_SENS_MAX_PARAMS)
                      : hgv_sens_default_params(p, keys, HGV_SENS_MAX_PARAMS);
    if (n < 0) {
        fprintf(stderr, "hgvopt sensitivity: too many parameters in '%s' (at most %d)\n", a->params,
                HGV_SENS_MAX_PARAMS);
        return 2;
    }
    hgv_sens_options so;
    hgv_sens_options_default(&so);
    so.frac = a->frac;
    hgv_sens_result res;
    hgv_error err;
    hgv_status st = hgv_entry_sensitivity(p, o->scaling, s, &so, keys, n, &res, &err);
    int rc = -1;
    if (st == HGV_OK && a->out && (a->check_fd || a->resolve))
        rc = run_study(a, p, o, s, &res);
    else if (st == HGV_OK)
        run_resolves(a, p, s, &res);
    if (rc >= 0) {
        hgv_sens_result_free(&res);
        return rc;
    }
    if (st == HGV_OK && !a->quiet) {
        print_header(p, s, &res);
        print_table(&res, a->check_fd, a->resolve);
    }
    if (st == HGV_OK && a->out) st = write_outputs(a->out, &res, a->quiet, &err);
    hgv_sens_result_free(&res);
    return st == HGV_OK ? 0 : hgv_cli_fail("sensitivity", &err);
}

static int run(const void *args, const hgv_problem *p)
{
    const sens_args *a = args;
    if (!p->has_solve) {
        fprintf(stderr, "hgvopt sensitivity: %s: the problem has no [solve] section (objective = ...)\n",
                p->file);
        return 2;
    }
    if (p->nwaypoints || p->nphases) { /* entry.h: sensitivities of one-phase problems only */
        fprintf(stderr,
                "hgvopt sensitivity: %s: sensitivities need a one-phase problem; this one has [waypoint] / "
                "[phase] sections (%d legs): not supported yet\n",
                p->file, hgv_problem_nlegs(p));
        return 2;
    }
    hgv_entry_options o;
    hgv_entry_options_default(p, &o);
    hgv_entry_solution s;
    hgv_error err;
    hgv_status st = hgv_entry_solve(p, &o, &s, &err);
    int rc;
    if (st != HGV_OK && st != HGV_ERR_RECHECK) {
        rc = hgv_cli_fail("sensitivity", &err);
    } else {
        if (st == HGV_ERR_RECHECK && !a->quiet)
            fprintf(stderr, "hgvopt sensitivity: warning: %s\n", err.message);
        rc = differentiate(a, p, &o, &s);
    }
    hgv_entry_solution_free(&s);
    return rc;
}

int hgv_cmd_sensitivity(int argc, char **argv)
{
    sens_args a;
    int rc = parse_args(argc, argv, &a);
    hgv_cli_output out = {"--out", a.out, HGV_PATH_DIR};
    if (rc < 0) rc = hgv_cli_check_outputs("sensitivity", &out, 1);
    return rc >= 0 ? rc : hgv_cli_run_problem("sensitivity", a.problem, &a.overrides, run, &a);
}
