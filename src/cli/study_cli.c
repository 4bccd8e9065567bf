/* The study commands' common options, progress line, run and outputs
 * (study_cli.h). */
#include "study_cli.h"
#include "base/clock.h"
#include "hgvopt/laws.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void hgv_study_cli_init(hgv_study_cli *a, const char *cmd)
{
    memset(a, 0, sizeof *a);
    a->cmd = cmd;
    a->jobs = 1;
    a->shard = a->nshards = 1;
    a->chain = -1;
}

int hgv_study_cli_shard(hgv_args *g, int *shard, int *nshards)
{
    const char *v = NULL;
    if (!hgv_args_string(g, "--shard", NULL, &v)) return 0;
    if (!v) return 1;
    char *end;
    long k = strtol(v, &end, 10), n = *end == '/' ? strtol(end + 1, &end, 10) : 0;
    if (*end || k < 1 || n < k || n > 100000)
        return hgv_args_fail(g, "--shard takes K/N (1 <= K <= N <= 100000), not '%s'", v);
    *shard = (int)k, *nshards = (int)n;
    return 1;
}

int hgv_study_cli_option(hgv_study_cli *a, hgv_args *g)
{
    return hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) ||
           hgv_args_flag(g, "--no-recheck", NULL, &a->no_recheck) ||
           hgv_args_flag(g, "--no-plots", NULL, &a->no_plots) ||
           hgv_args_flag(g, "--warm-multipliers", NULL, &a->warm_multipliers) ||
           hgv_args_flag(g, "--no-warm-multipliers", NULL, &a->no_warm_multipliers) ||
           hgv_args_flag(g, "--trajectories", NULL, &a->trajectories) ||
           hgv_args_flag(g, "--solve-every-point", NULL, &a->solve_every_point) ||
           hgv_args_flag(g, "--imply-infeasible", NULL, &a->imply_infeasible) ||
           hgv_args_string(g, "--out", "-o", &a->out) || hgv_args_string(g, "--method", NULL, &a->method) ||
           hgv_args_string(g, "--guess", NULL, &a->guess) ||
           hgv_args_int(g, "-j", "--jobs", 1, 64, &a->jobs) ||
           hgv_study_cli_shard(g, &a->shard, &a->nshards) ||
           hgv_args_int(g, "--chain", NULL, 0, 1000000, &a->chain) ||
           hgv_args_override_int(g, "--intervals", "solve.intervals", &a->overrides);
}

int hgv_study_cli_check(const hgv_study_cli *a, hgv_args *g)
{
    if (g->rc < 0 && a->problem && !a->out) hgv_args_fail(g, "--out DIR is required");
    return hgv_args_end(g, !a->problem);
}

void hgv_study_cli_help(FILE *out)
{
    fprintf(
        out,
        "  --out DIR        study directory (required): DIR/study.json, DIR/points/NNNN.json,\n"
        "                   DIR/table.csv, DIR/summary.json and the plots\n"
        "  -j N             N worker processes on this machine, each taking a contiguous run of chains\n"
        "  --shard K/N      run only shard K of N (whole chains, fixed by the study): one per machine or\n"
        "                   array task; join the shards' DIRs with 'hgvopt merge'\n"
        "  --chain L        points per warm-started chain (0: one chain per row); chains start from the\n"
        "                   problem's guess, so results do not depend on -j or --shard\n"
        "  --intervals N    mesh intervals (overrides solve.intervals)\n"
        "  --method M       trapezoidal | hermite-simpson | hermite-simpson-mean\n"
        "  --guess G        straight-line, a law, or an earlier result (a solve's CSV, or its JSON):\n"
        "                   the guess of each chain's first point\n"
        "  --no-warm-multipliers  warm starts take the neighbour's solution only, not its\n"
        "                   multipliers (by default they take both, converted to the point's own\n"
        "                   scales: a point whose optimum moves little takes a few iterations)\n"
        "  --solve-every-point  solve every point as its own problem. By default a point whose\n"
        "                   limits differ from those of the optimum it starts from only where that\n"
        "                   optimum's path limits are inactive and above its peaks is recorded as\n"
        "                   that optimum, not solved (implied_by names it); and a point after an\n"
        "                   infeasible one is solved expecting infeasibility (Ipopt's option)\n"
        "  --imply-infeasible  also record infeasible, not solved, a point whose path limits are as\n"
        "                   tight or tighter than an infeasible earlier point's of its chain: an\n"
        "                   inference from Ipopt's local verdict there (another start may succeed)\n"
        "  --no-recheck     do not re-fly the solutions\n"
        "  --trajectories   also write DIR/points/NNNN.csv, the trajectory of every point\n"
        "  --no-plots       write no figures\n"
        "  --quiet          no progress line, no table\n"
        "Resume: rerun the same command; points with a valid record (checksum) are kept, not redone.\n"
        "A second run on the same points of DIR at the same time is refused (exit 2).\n"
        "Exit codes: 0 every point of the shard evaluated (failed points are results: see the\n"
        "status column), 1 stopped early, 2 bad input or DIR in use, 3 file I/O (a figure\n"
        "included), others per 'hgvopt --help'.\n");
}

int hgv_study_cli_apply(const hgv_study_cli *a, hgv_study *s, const hgv_problem *p)
{
    hgv_error err;
    int file = hgv_entry_guess_is_file(a->guess);
    if (a->guess && !file && !hgv_entry_guess_known(a->guess)) /* as solve: before any output */
        return fprintf(stderr,
                       "hgvopt %s: --guess takes straight-line, a law (hgvopt simulate --list-laws) or an "
                       "earlier result's FILE.csv or FILE.json, not '%s' (see hgvopt %s --help)\n",
                       a->cmd, a->guess, a->cmd),
               2;
    if (file && hgv_entry_guess_file_check(p, a->guess, &err)) return hgv_cli_fail(a->cmd, &err);
    if (a->guess && hgv_study_set_guess(s, a->guess, &err)) return hgv_cli_fail(a->cmd, &err);
    s->recheck = !a->no_recheck;
    if (a->no_warm_multipliers) s->warm_multipliers = 0; /* --warm-multipliers: the default, still accepted */
    if (a->solve_every_point && a->imply_infeasible)
        return fprintf(stderr, "hgvopt %s: --solve-every-point and --imply-infeasible exclude each other\n",
                       a->cmd),
               2;
    if (a->solve_every_point) s->infer = HGV_STUDY_INFER_SOLVE_ALL;
    if (a->imply_infeasible) s->infer = HGV_STUDY_INFER_INFEASIBLE;
    if (!a->method || hgv_method_parse(a->method, &s->method)) return -1;
    fprintf(stderr, "hgvopt %s: " HGV_CLI_METHOD_HELP ", not '%s' (see hgvopt %s --help)\n", a->cmd,
            a->method, a->cmd);
    return 2;
}

typedef struct {
    const hgv_study_cli *a;
    const char *need_solve;
    hgv_study_cli_build build;
    void *ctx;
} study_main;

/* The study of the problem p (overrides set), run. */
static int run_study(const void *args, const hgv_problem *p)
{
    const study_main *m = args;
    hgv_study s;
    hgv_error err;
    hgv_status st = HGV_OK;
    if (m->need_solve && !p->has_solve)
        st = hgv_error_set_at(&err, HGV_ERR_INPUT, m->a->cmd, p->file, 0, "solve",
                              "the problem has no [solve] section%s", m->need_solve);
    if (st == HGV_OK) st = m->build(&s, p, m->a, m->ctx, &err);
    if (st) return hgv_cli_fail(m->a->cmd, &err);
    int rc = hgv_study_cli_apply(m->a, &s, p);
    if (rc < 0) rc = hgv_study_cli_run(m->a, &s, p);
    hgv_study_free(&s);
    return rc;
}

int hgv_study_cli_main(const hgv_study_cli *a, const char *need_solve, hgv_study_cli_build build, void *ctx)
{
    study_main m = {a, need_solve, build, ctx};
    hgv_cli_output out = {"--out", a->out, HGV_PATH_DIR};
    int rc = hgv_cli_check_outputs(a->cmd, &out, 1);
    if (rc < 0 && !a->no_plots) rc = hgv_cli_check_plot(a->cmd);
    if (rc >= 0) return rc;
    return hgv_cli_run_problem(a->cmd, a->problem, &a->overrides, run_study, &m);
}

/* ---- progress ---------------------------------------------------------------------------- */

typedef struct {
    const char *cmd;
    int tty, shown;
    double t0;
    int kept_total;
} progress;

/* One line per point: "[k/n] point i: status, objective, iterations, time". */
static void on_event(void *ctx, const hgv_study_event *ev)
{
    progress *p = ctx;
    double el = hgv_clock_s() - p->t0;
    p->kept_total += ev->kept;
    int solved = ev->finished - p->kept_total;
    double eta = solved > 0 ? el / solved * (ev->total - ev->finished) : NAN;
    char line[256];
    if (ev->kept)
        snprintf(line, sizeof line, "%s [%d/%d] point %d kept (already done)", p->cmd, ev->finished,
                 ev->total, ev->index);
    else if (ev->implied_by >= 0) { /* recorded from an earlier point of its chain (study.infer) */
        char obj[48] = "";
        if (ev->status == HGV_OK) snprintf(obj, sizeof obj, ", objective %.9g", ev->objective_value);
        snprintf(line, sizeof line, "%s [%d/%d] point %d %s%s (implied by point %d, not solved)", p->cmd,
                 ev->finished, ev->total, ev->index, hgv_study_status_token(ev->status), obj, ev->implied_by);
    } else
        snprintf(line, sizeof line,
                 "%s [%d/%d] point %d %s, objective %.9g, %d it, %.2f s (elapsed %.0f s, left ~%.0f s)",
                 p->cmd, ev->finished, ev->total, ev->index, hgv_study_status_token(ev->status),
                 ev->objective_value, ev->iterations, ev->seconds, el, eta);
    if (p->tty) {
        fprintf(stderr, "\r%-118.118s", line);
        p->shown = 1;
    } else {
        fprintf(stderr, "%s\n", line);
    }
    fflush(stderr);
}

/* ---- run ----------------------------------------------------------------------------------- */

long hgv_study_cli_stop_after(void)
{
    const char *v = getenv("HGVOPT_STOP_AFTER"); /* tests: stop each process after n solved points */
    return v && *v ? strtol(v, NULL, 10) : 0;
}

int hgv_study_cli_outputs(const char *cmd, const hgv_study *s, const hgv_study_record *recs, const char *out,
                          int quiet, int no_plots);

int hgv_study_cli_run(const hgv_study_cli *a, const hgv_study *s, const hgv_problem *p)
{
    hgv_study_run_options o;
    hgv_study_run_options_default(&o);
    o.jobs = a->jobs;
    o.shard = a->shard, o.nshards = a->nshards;
    o.stop_after = hgv_study_cli_stop_after();
    o.write_trajectories = a->trajectories;
    progress pr = {a->cmd, isatty(fileno(stderr)), 0, hgv_clock_s(), 0};
    if (!a->quiet) o.progress = on_event, o.progress_ctx = &pr;
    hgv_study_stats st;
    hgv_error err;
    hgv_status rs = hgv_study_run(s, p, a->out, &o, &st, &err);
    if (pr.shown) fputc('\n', stderr);
    if (rs) return hgv_cli_fail(a->cmd, &err);
    char implied[96] = "";
    if (st.implied) snprintf(implied, sizeof implied, ", implied %d (not solved: see --solve-every-point)", st.implied);
    if (!a->quiet)
        fprintf(stderr,
                "hgvopt %s: shard %d/%d: %d of %d points: solved %d, kept %d (already done)%s, %d not ok (see "
                "the status column), %.1f s%s\n",
                a->cmd, a->shard, a->nshards, st.assigned, st.total, st.evaluated - st.implied, st.kept, implied,
                st.failed,
                st.wall_s, st.stopped ? " (stopped early: HGVOPT_STOP_AFTER)" : "");
    hgv_study loaded;
    hgv_study_record *recs;
    int missing;
    const char *dirs[1] = {a->out};
    if (hgv_study_load(dirs, 1, &loaded, &recs, &missing, &err)) return hgv_cli_fail(a->cmd, &err);
    int rc = hgv_study_cli_outputs(a->cmd, &loaded, recs, a->out, a->quiet, a->no_plots);
    hgv_study_records_free(&recs);
    hgv_study_free(&loaded);
    return rc ? rc : st.stopped ? 1 : 0;
}

/* ---- outputs by kind --------------------------------------------------------------------- */

typedef struct {
    const char *kind;
    void (*print)(const hgv_study *s, const hgv_study_record *recs);
} kind_cli;

static const kind_cli kinds[] = {
    {"sweep", hgv_cli_sweep_print},
    {"footprint", hgv_cli_footprint_print},
    {"compare", hgv_cli_compare_print},
    {NULL, NULL},
};

int hgv_study_cli_outputs(const char *cmd, const hgv_study *s, const hgv_study_record *recs, const char *out,
                          int quiet, int no_plots)
{
    hgv_error err;
    hgv_study_writer w = hgv_study_writer_find(s->kind);
    if (!w) return fprintf(stderr, "hgvopt %s: no writer for studies of kind '%s'\n", cmd, s->kind), 2;
    if (w(s, recs, out, &err)) return hgv_cli_fail(cmd, &err);
    const kind_cli *k = kinds;
    while (k->kind && strcmp(k->kind, s->kind))
        k++;
    if (!quiet && k->print) k->print(s, recs);
    if (!quiet) fprintf(stderr, "hgvopt %s: wrote %s/table.csv and %s/summary.json\n", cmd, out, out);
    if (no_plots) return 0;
    if (hgv_study_plot(s, recs, out, "png", &err)) {
        if (err.status == HGV_ERR_IO || err.status == HGV_ERR_NOMEM) /* a figure that cannot be written */
            return hgv_cli_fail(cmd, &err);
        char buf[1200]; /* nothing to draw: the tables stand without the figures */
        hgv_error_format(&err, buf, sizeof buf);
        fprintf(stderr, "hgvopt %s: warning: no figures: %s\n", cmd, buf);
    } else if (!quiet) {
        fprintf(stderr, "hgvopt %s: wrote the figures (%s/*.png)\n", cmd, out);
    }
    return 0;
}
