/* hgvopt plot RESULT... [--out DIR] [--format png|pdf|svg] [--problem PROBLEM]
 *                       [--title TEXT] [--size WxH] [--quiet]
 *
 * Draws the standard figure set (plot.h: corridor, states, path,
 * groundtrack) of earlier outputs. A RESULT is a trajectory CSV (simulate's
 * or solve's) or a summary JSON: a simulate JSON names each case's CSV
 * ("csv", relative to the JSON's directory), a solve JSON its "csv" when it
 * records one. All trajectories overlay on one figure set. Limits come from
 * --problem, else from the JSONs; the corridor's limit lines, the zones,
 * the waypoints and the names of the leg boundaries (a solve CSV's phase
 * column) need the problem: --problem, else the problem file a JSON names,
 * when it is there.
 * Also home of hgv_cli_plot_standard, which `hgvopt simulate --plot` uses. */
#include "args.h"
#include "base/path.h"
#include "commands.h"
#include "hgvopt/hgvopt.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_SERIES 256

typedef struct {
    const char **results;
    int nresults;
    const char *out, *format, *problem, *title;
    int width, height, quiet;
} plot_args;

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt plot RESULT... [--out DIR] [--format png|pdf|svg] [--problem PROBLEM]\n"
                 "                   [--title TEXT] [--size WxH] [--quiet]\n\n"
                 "Draws the altitude-speed corridor (with the heat-flux, dynamic-pressure and load-factor\n"
                 "limit lines, their forbidden regions shaded and labelled), states and controls against\n"
                 "time, path quantities against time with their limits, and the ground track (with the\n"
                 "problem's [final] longitude / latitude target, zones and waypoints), for every\n"
                 "trajectory of the RESULTs overlaid; a solve of several legs (waypoints, phases) has its\n"
                 "leg boundaries marked on the corridor and the time axes (its CSV's phase column).\n"
                 "A RESULT is a trajectory CSV or a summary JSON of hgvopt simulate / solve (its\n"
                 "cases' CSVs are plotted).\n"
                 "  --out DIR          write DIR/corridor.EXT, states.EXT, path.EXT, groundtrack.EXT\n"
                 "                     (default: the current directory; DIR is created)\n"
                 "  --format F         png (default), pdf or svg\n"
                 "  --problem PROBLEM  limits, model (for the corridor's limit lines), target, zones,\n"
                 "                     waypoints and the legs' names from PROBLEM\n"
                 "                     (default: the problem file a JSON names, if it exists)\n"
                 "  --title TEXT       figure title (default: the problem's name)\n"
                 "  --size WxH         page size in pixels / points (default 1200x900)\n"
                 "  --quiet            print nothing but errors\n");
}

/* --size WxH: 1, else 0 after reporting it. */
static int parse_size(hgv_args *g, plot_args *a)
{
    const char *v = NULL;
    if (!hgv_args_string(g, "--size", NULL, &v)) return 0;
    char x;
    if (v && !(sscanf(v, "%d%c%d", &a->width, &x, &a->height) == 3 && (x == 'x' || x == 'X')))
        hgv_args_fail(g, "--size takes WIDTHxHEIGHT, not '%s'", v);
    return 1;
}

/* One argument of the command line (args.h). */
static void parse_one(hgv_args *g, void *ctx)
{
    plot_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) || hgv_args_string(g, "--out", NULL, &a->out) ||
           hgv_args_string(g, "--format", NULL, &a->format) ||
           hgv_args_string(g, "--problem", NULL, &a->problem) ||
           hgv_args_string(g, "--title", NULL, &a->title) || parse_size(g, a) ||
           hgv_args_positional_list(g, a->results, &a->nresults));
}

/* -1 when the arguments are fine, else the exit code. */
static int parse_args(int argc, char **argv, plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->out = ".";
    a->format = "png";
    a->width = 1200, a->height = 900;
    a->results = calloc((size_t)argc, sizeof *a->results);
    if (!a->results) return hgv_cli_nomem("plot");
    hgv_args g;
    hgv_args_parse(&g, "plot", argc, argv, usage, parse_one, a);
    if (g.rc < 0 && strcmp(a->format, "png") && strcmp(a->format, "pdf") && strcmp(a->format, "svg"))
        hgv_args_fail(&g, "--format takes png, pdf or svg, not '%s'", a->format);
    return hgv_args_end(&g, a->nresults == 0);
}

/* ---- the standard figure set (also for hgvopt simulate --plot) ------------------- */

hgv_status hgv_cli_plot_standard(const char *dir, hgv_plot_format fmt, const hgv_plot_series *s, int n,
                                 const hgv_plot_options *o, int quiet, hgv_error *err)
{
    hgv_status st = hgv_plot_available(err);
    if (st == HGV_OK) st = hgv_report_make_dir(dir, err);
    for (const hgv_plot_figure *fig = hgv_plot_figures(); st == HGV_OK && fig->name; fig++) {
        char path[1024];
        if ((size_t)snprintf(path, sizeof path, "%s/%s.%s", dir, fig->name, hgv_plot_format_ext(fmt)) >=
            sizeof path)
            return hgv_error_set(err, HGV_ERR_IO, "hgvopt plot", "path too long in %s", dir);
        st = fig->fn(path, s, n, o, err);
        if (st == HGV_OK && !quiet) printf("wrote %s\n", path);
    }
    return st;
}

/* ---- what is being plotted ----------------------------------------------------------- */

typedef struct {
    int n;
    hgv_trajectory traj[MAX_SERIES];
    hgv_plot_series series[MAX_SERIES];
    char label[MAX_SERIES][128];
    hgv_csv_legs legs[MAX_SERIES];                          /* each CSV's legs (its phase column) */
    hgv_plot_boundary boundary[MAX_SERIES][HGV_MAX_PHASES]; /* and their boundaries, named by the problem */
    double limit[HGV_NP];    /* from the JSONs; NAN = none said */
    char problem_file[1024]; /* the problem a JSON names, or "" */
    char problem_name[128];
} inputs;

/* File name of path without directory and extension. */
static void stem_of(const char *path, char *stem, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    snprintf(stem, size, "%.*s", (int)(dot && dot > base ? dot - base : (long)strlen(base)), base);
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && !strcmp(s + n - k, suffix);
}

static hgv_status add_csv(inputs *in, const char *path, const char *label, hgv_error *err)
{
    if (in->n == MAX_SERIES)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgvopt plot", "more than %d trajectories", MAX_SERIES);
    hgv_csv_table t;
    hgv_csv_trajectory_info info;
    hgv_status st = hgv_csv_read(path, &t, err);
    if (st == HGV_OK) st = hgv_csv_to_trajectory(&t, path, &in->traj[in->n], &info, err);
    if (st == HGV_OK) st = hgv_csv_read_legs(&t, path, &in->legs[in->n], err);
    hgv_csv_free(&t);
    if (st != HGV_OK) {
        hgv_trajectory_free(&in->traj[in->n]);
        return st;
    }
    hgv_plot_series *s = &in->series[in->n];
    snprintf(in->label[in->n], sizeof in->label[0], "%s", label);
    s->label = in->label[in->n];
    s->traj = &in->traj[in->n];
    s->lift_is_alpha = info.lift_is_alpha;
    s->paper = info.paper;
    in->n++;
    return HGV_OK;
}

/* A path a JSON names, relative to the JSON file's directory (absolute:
 * as is). HGV_ERR_INPUT when it does not fit out. */
static hgv_status resolve(const char *json_path, const char *rel, char *out, size_t size, hgv_error *err)
{
    char dir[1024];
    hgv_path_dir(json_path, dir, sizeof dir);
    int n = rel[0] == '/' || !strcmp(dir, ".") ? snprintf(out, size, "%s", rel)
                                               : snprintf(out, size, "%s/%s", dir, rel);
    if (n < 0 || (size_t)n >= size)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgvopt plot", "%s: path too long: %s", json_path, rel);
    return HGV_OK;
}

/* A limit from the JSON (null = none) into in->limit[q], first one seen wins. */
static void take_limit(inputs *in, int q, json_t *v)
{
    if (!isnan(in->limit[q])) return;
    in->limit[q] = json_is_number(v) ? json_number_value(v) : INFINITY;
}

static void simulate_limits(inputs *in, json_t *limits)
{
    static const char *const key[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};
    for (int q = 0; q < HGV_NP; q++)
        take_limit(in, q, json_object_get(json_object_get(limits, key[q]), "limit"));
}

static void solve_limits(inputs *in, json_t *limits)
{
    static const char *const key[HGV_NP] = {"heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"};
    for (int q = 0; q < HGV_NP; q++)
        take_limit(in, q, json_object_get(limits, key[q]));
}

/* label = CASE, or RESULT:CASE when several results are overlaid */
static void case_label(const char *json_path, const char *name, int prefix, char *out, size_t size)
{
    char stem[128];
    stem_of(json_path, stem, sizeof stem);
    if (prefix)
        snprintf(out, size, "%.60s:%.60s", stem, name); /* 121 < 128: never truncated */
    else
        snprintf(out, size, "%.120s", name);
}

static hgv_status add_json_cases(inputs *in, const char *path, json_t *cases, int prefix, hgv_error *err)
{
    size_t i;
    json_t *c;
    json_array_foreach(cases, i, c)
    {
        const char *name = json_string_value(json_object_get(c, "name"));
        const char *csv = json_string_value(json_object_get(c, "csv"));
        simulate_limits(in, json_object_get(c, "limits"));
        if (!csv)
            return hgv_error_set(
                err, HGV_ERR_INPUT, "hgvopt plot",
                "%s: case %s records no trajectory CSV (rerun hgvopt simulate with --csv DIR, "
                "or plot the CSV files)",
                path, name ? name : "?");
        char file[1024], label[128];
        hgv_status st = resolve(path, csv, file, sizeof file, err);
        case_label(path, name ? name : csv, prefix, label, sizeof label);
        if (st == HGV_OK) st = add_csv(in, file, label, err);
        if (st != HGV_OK) return st;
    }
    return HGV_OK;
}

/* A solve JSON: its limits, and its CSV when it records one ("csv"). */
static hgv_status add_json_solve(inputs *in, const char *path, json_t *root, int prefix, hgv_error *err)
{
    solve_limits(in, json_object_get(root, "limits"));
    const char *csv = json_string_value(json_object_get(root, "csv"));
    if (!csv) return HGV_OK; /* limits only: the CSV may be among the other RESULTs */
    const char *obj = json_string_value(json_object_get(root, "objective"));
    char file[1024], label[128];
    hgv_status st = resolve(path, csv, file, sizeof file, err);
    case_label(path, obj ? obj : "optimal", prefix, label, sizeof label);
    return st == HGV_OK ? add_csv(in, file, label, err) : st;
}

static hgv_status add_json(inputs *in, const char *path, int prefix, hgv_error *err)
{
    json_error_t je;
    struct stat sb;
    if (stat(path, &sb) != 0)
        return hgv_error_set(err, HGV_ERR_IO, "hgvopt plot", "cannot open %s: %s", path, strerror(errno));
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return hgv_error_set_at(err, HGV_ERR_INPUT, "hgvopt plot", path, je.line, "", "%s", je.text);
    const char *file = json_string_value(json_object_get(root, "file"));
    const char *name = json_string_value(json_object_get(root, "problem"));
    if (file && !in->problem_file[0] && resolve(path, file, in->problem_file, sizeof in->problem_file, NULL))
        in->problem_file[0] = '\0';
    if (file && !in->problem_name[0] && name) snprintf(in->problem_name, sizeof in->problem_name, "%s", name);
    if (file && stat(in->problem_file, &sb) != 0 && stat(file, &sb) == 0) /* path as recorded, from here */
        snprintf(in->problem_file, sizeof in->problem_file, "%s", file);
    json_t *cases = json_object_get(root, "cases");
    hgv_status st = json_is_array(cases) ? add_json_cases(in, path, cases, prefix, err)
                                         : add_json_solve(in, path, root, prefix, err);
    json_decref(root);
    return st;
}

static hgv_status load_inputs(const plot_args *a, inputs *in, hgv_error *err)
{
    hgv_status st = HGV_OK;
    for (int q = 0; q < HGV_NP; q++)
        in->limit[q] = NAN;
    for (int i = 0; st == HGV_OK && i < a->nresults; i++) {
        const char *r = a->results[i];
        if (ends_with(r, ".json")) {
            st = add_json(in, r, a->nresults > 1, err);
        } else {
            char stem[128];
            stem_of(r, stem, sizeof stem);
            st = add_csv(in, r, stem, err);
        }
    }
    if (st == HGV_OK && in->n == 0)
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgvopt plot",
                           "no trajectory to plot: the JSON records no CSV; pass the trajectory CSV too "
                           "(hgvopt plot RUN.json RUN.csv)");
    return st;
}

/* ---- the command --------------------------------------------------------------------- */

/* Limits and model: --problem, else the JSONs' limits and the problem file
 * they name (for the model) when it can be read. */
static void choose_options(const plot_args *a, const inputs *in, const hgv_problem *p, hgv_plot_options *o)
{
    hgv_plot_options_default(o);
    o->width = a->width;
    o->height = a->height;
    o->title = a->title ? a->title : p ? p->name : in->problem_name[0] ? in->problem_name : NULL;
    if (p) hgv_plot_options_problem(o, p); /* model and target; the limits below */
    double from_problem[HGV_NP] = {INFINITY, INFINITY, INFINITY};
    if (p) memcpy(from_problem, p->limit, sizeof p->limit);
    for (int q = 0; q < HGV_NP; q++)
        o->limit[q] = a->problem || isnan(in->limit[q]) ? from_problem[q] : in->limit[q];
}

/* The problem: --problem (errors are errors), else the JSON's if readable. */
static hgv_status read_problem(const plot_args *a, const inputs *in, hgv_problem *p, int *have,
                               hgv_error *err)
{
    *have = 0;
    const char *file = a->problem ? a->problem : in->problem_file[0] ? in->problem_file : NULL;
    if (!file) return HGV_OK;
    hgv_error perr;
    hgv_status st = hgv_problem_read(file, p, a->problem ? err : &perr);
    if (st == HGV_OK)
        *have = 1;
    else if (!a->problem) {
        if (!a->quiet)
            fprintf(stderr,
                    "hgvopt plot: note: cannot read %s, the problem the JSON names: corridor without "
                    "limit lines (pass --problem)\n",
                    file);
        return HGV_OK;
    }
    return st;
}

static hgv_status run(const plot_args *a, inputs *in, hgv_problem *p, hgv_error *err)
{
    hgv_plot_format fmt = !strcmp(a->format, "pdf")   ? HGV_PLOT_PDF
                          : !strcmp(a->format, "svg") ? HGV_PLOT_SVG
                                                      : HGV_PLOT_PNG;
    int have = 0;
    hgv_status st = load_inputs(a, in, err);
    if (st == HGV_OK) st = read_problem(a, in, p, &have, err);
    if (st != HGV_OK) return st;
    hgv_plot_options o;
    choose_options(a, in, have ? p : NULL, &o);
    for (int i = 0; i < in->n; i++) { /* leg boundaries, named after the problem's waypoints or phases */
        in->series[i].boundaries = in->boundary[i];
        in->series[i].nboundaries =
            hgv_plot_boundaries(have ? p : NULL, in->legs[i].n, in->legs[i].end, in->boundary[i]);
    }
    return hgv_cli_plot_standard(a->out, fmt, in->series, in->n, &o, a->quiet, err);
}

int hgv_cmd_plot(int argc, char **argv)
{
    plot_args a;
    int code = parse_args(argc, argv, &a);
    hgv_cli_output out = {"--out", a.out, HGV_PATH_DIR};
    if (code < 0) code = hgv_cli_check_outputs("plot", &out, 1);
    if (code < 0) code = hgv_cli_check_plot("plot");
    if (code >= 0) {
        free(a.results);
        return code;
    }
    inputs *in = calloc(1, sizeof *in);
    hgv_problem *p = calloc(1, sizeof *p);
    hgv_error err;
    hgv_error_clear(&err);
    hgv_status st =
        in && p ? run(&a, in, p, &err) : hgv_error_set(&err, HGV_ERR_NOMEM, "hgvopt plot", "out of memory");
    for (int i = 0; in && i < in->n; i++)
        hgv_trajectory_free(&in->traj[i]);
    free(in);
    free(p);
    free(a.results);
    return st == HGV_OK ? 0 : hgv_cli_fail("plot", &err);
}
