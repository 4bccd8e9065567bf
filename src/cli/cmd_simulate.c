/* hgvopt simulate PROBLEM [--json FILE] [--csv DIR] [--plot DIR] [--quiet] [--list-laws]
 *
 * Flies every [case] of a problem file with the RK4 simulator, prints one
 * table row per case and optionally writes the summary JSON, one
 * trajectory CSV per case (named in the JSON) and the standard figures.
 * Nothing is written unless every case flew. */
#include "args.h"
#include "commands.h"
#include "hgvopt/hgvopt.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
    const char *problem, *json, *csv, *plot;
    int quiet, list_laws;
} sim_args;

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt simulate PROBLEM [--json FILE] [--csv DIR] [--plot DIR] [--quiet]\n"
                 "       hgvopt simulate --list-laws\n\n"
                 "Flies every [case NAME] of PROBLEM with its guidance law (RK4, [simulate] options)\n"
                 "and prints a table: final state, downrange, cross-range, peak heat flux, dynamic\n"
                 "pressure and load factor, and which [limits] hold.\n"
                 "  --json FILE  write the summary JSON to FILE\n"
                 "  --csv DIR    write DIR/NAME.csv, the trajectory of each case (DIR is created)\n"
                 "  --plot DIR   write the standard figures of all cases to DIR (PNG; see hgvopt plot)\n"
                 "  --quiet      print nothing but errors\n"
                 "  --list-laws  list the guidance laws and exit\n");
}

/* One argument of the command line (args.h). */
static void parse_one(hgv_args *g, void *ctx)
{
    sim_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) ||
           hgv_args_flag(g, "--list-laws", NULL, &a->list_laws) ||
           hgv_args_string(g, "--json", NULL, &a->json) || hgv_args_string(g, "--csv", NULL, &a->csv) ||
           hgv_args_string(g, "--plot", NULL, &a->plot) || hgv_args_positional(g, &a->problem));
}

/* -1 when the arguments are fine, else the exit code. */
static int parse_args(int argc, char **argv, sim_args *a)
{
    memset(a, 0, sizeof *a);
    hgv_args g;
    hgv_args_parse(&g, "simulate", argc, argv, usage, parse_one, a);
    return hgv_args_end(&g, !a->problem && !a->list_laws);
}

static void list_laws(void)
{
    for (const hgv_law *l = hgv_law_table(); l->name; l++)
        printf("%-14s %s\n", l->name, l->description);
}

/* Fly case i of p into tr (may be NULL) and summarise it into s. */
static hgv_status run_case(const hgv_problem *p, int i, hgv_trajectory *tr, hgv_case_summary *s,
                           hgv_error *err)
{
    hgv_model m;
    hgv_sim_result res;
    hgv_status st = hgv_problem_fly_case(p, i, &m, tr, &res, err);
    if (st != HGV_OK) return st;
    hgv_report_summarize(p, &p->cases[i], &m, &res, s);
    return HGV_OK;
}

/* ---- the table ---------------------------------------------------------- */

static const char *const limit_label[HGV_NP] = {"q<=%g MW/m2", "qbar<=%g kPa", "n<=%g g"};
static const double limit_unit[HGV_NP] = {1e6, 1e3, 1.0};

static int any_limit(const hgv_problem *p)
{
    for (int q = 0; q < HGV_NP; q++)
        if (isfinite(p->limit[q])) return 1;
    return 0;
}

static void print_header(const hgv_case_summary *s, int width)
{
    printf("%-*s %-13s %-5s %8s %9s %8s %10s %10s %9s %9s %6s %9s %11s %11s %-14s", width, "case", "law",
           "model", "t_f[s]", "h_f[km]", "V_f[m/s]", "down[km]", "cross[km]", "q[MW/m2]", "qbar[kPa]", "n[g]",
           "Q[MJ/m2]", "bank'[deg/s]", s[0].lift_is_alpha ? "alpha'[deg/s]" : "C_L'[1/s]", "stop");
    for (int i = 0; i < HGV_NP; i++) {
        if (!isfinite(s[0].limit[i])) continue;
        char label[48];
        snprintf(label, sizeof label, limit_label[i], s[0].limit[i] / limit_unit[i]);
        printf(" %-14s", label);
    }
    printf("\n");
}

/* v, with values that would print as -0.0... shown as 0 (an event landing
 * leaves h ~ -1e-13 m). */
static double shown(double v, double resolution)
{
    return fabs(v) < 0.5 * resolution ? 0.0 : v;
}

static void print_row(const hgv_case_summary *s, int width)
{
    printf("%-*s %-13s %-5s %8.1f %9.3f %8.1f %10.1f %10.1f %9.3f %9.2f %6.2f %9.1f %11.3g %11.3g %-14s", width,
           s->name, s->law, s->model == HGV_SIM_PAPER ? "paper" : "3dof", s->final.t,
           shown(s->final.x[HGV_X_H] / 1e3, 1e-3), s->final.x[HGV_X_V], s->downrange / 1e3,
           shown(s->crossrange / 1e3, 0.1), s->peak[HGV_P_HEAT] / 1e6, s->peak[HGV_P_QBAR] / 1e3,
           s->peak[HGV_P_LOAD], s->heat_load / 1e6, s->peak_rate[HGV_U_BANK] * 180.0 / M_PI,
           s->peak_rate[HGV_U_LIFT] * (s->lift_is_alpha ? 180.0 / M_PI : 1.0), hgv_stop_reason_str(s->reason));
    for (int i = 0; i < HGV_NP; i++) {
        if (!isfinite(s->limit[i])) continue;
        char cell[48];
        double pct = 100.0 * (s->peak[i] / s->limit[i] - 1.0);
        if (hgv_report_limit_violated(s, i))
            snprintf(cell, sizeof cell, "VIOLATED +%.1f%%", pct);
        else
            snprintf(cell, sizeof cell, "ok (%.0f%%)", pct);
        printf(" %-14s", cell);
    }
    printf("\n");
}

/* text after prefix, broken at spaces into lines of at most cols characters. */
static void print_wrapped(const char *prefix, const char *text, int cols)
{
    int col = printf("%s", prefix), indent = col;
    while (*text) {
        int word = (int)strcspn(text, " ");
        if (col > indent && col + 1 + word > cols)
            col = printf("\n%*s", indent, "") - 1;
        else if (col > indent)
            col += printf(" ");
        col += printf("%.*s", word, text);
        text += word;
        text += strspn(text, " ");
    }
    printf("\n");
}

static void print_table(const hgv_problem *p, const hgv_case_summary *s, int n)
{
    int width = 4;
    for (int i = 0; i < n; i++) {
        int len = (int)strlen(s[i].name);
        if (len > width) width = len;
    }
    printf("%s (%s): %d case%s, %s model, RK4 step %g s\n", p->name, p->file, n, n == 1 ? "" : "s",
           p->sim_model == HGV_SIM_PAPER ? "paper" : "3-DOF", p->sim_step);
    print_header(s, width);
    for (int i = 0; i < n; i++)
        print_row(&s[i], width);
    if (any_limit(p))
        printf("limits: ok (x%%) = peak is x%% below (-) the limit; VIOLATED +x%% = x%% above it\n");
    if (p->sim_model == HGV_SIM_PAPER) print_wrapped("note: ", hgv_report_crossrange_note(), 100);
}

/* ---- files ---------------------------------------------------------------- */

static hgv_status write_csvs(const sim_args *a, const hgv_problem *p, const hgv_trajectory *tr,
                             hgv_case_summary *s, hgv_error *err)
{
    hgv_status st = hgv_report_make_dir(a->csv, err);
    for (int i = 0; st == HGV_OK && i < p->ncases; i++) {
        char path[1024];
        hgv_model m;
        snprintf(path, sizeof path, "%s/%s.csv", a->csv, p->cases[i].name);
        st = hgv_problem_case_model(p, i, &m, err);
        if (st == HGV_OK) st = hgv_report_write_csv(path, &tr[i], &m, p->sim_model, err);
        if (st == HGV_OK) hgv_path_name_from(a->json, path, s[i].csv, sizeof s[i].csv);
        if (st == HGV_OK && !a->quiet) printf("wrote %s\n", path);
    }
    return st;
}

/* The standard figures of every case, overlaid (plot.h). */
static hgv_status write_plots(const sim_args *a, const hgv_problem *p, const hgv_trajectory *tr,
                              const hgv_case_summary *s, hgv_error *err)
{
    hgv_plot_series *series = calloc((size_t)p->ncases, sizeof *series);
    if (!series) return hgv_error_set(err, HGV_ERR_NOMEM, "hgvopt simulate", "out of memory");
    for (int i = 0; i < p->ncases; i++) {
        series[i].label = s[i].name;
        series[i].traj = &tr[i];
        series[i].lift_is_alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
        series[i].paper = p->sim_model == HGV_SIM_PAPER;
    }
    hgv_plot_options o;
    hgv_plot_options_default(&o);
    o.title = p->name;
    hgv_plot_options_problem(&o, p);
    hgv_status st = hgv_cli_plot_standard(a->plot, HGV_PLOT_PNG, series, p->ncases, &o, a->quiet, err);
    free(series);
    return st;
}

/* CSVs first, so that the JSON can name them. */
static hgv_status write_outputs(const sim_args *a, const hgv_problem *p, hgv_case_summary *s,
                                const hgv_trajectory *tr, hgv_error *err)
{
    hgv_status st = HGV_OK;
    if (a->csv) st = write_csvs(a, p, tr, s, err);
    if (st == HGV_OK && a->json) {
        st = hgv_report_write_simulate_json(a->json, p, s, p->ncases, err);
        if (st == HGV_OK && !a->quiet) printf("wrote %s\n", a->json);
    }
    if (st == HGV_OK && a->plot) st = write_plots(a, p, tr, s, err);
    return st;
}

/* ---- the command ------------------------------------------------------------ */

static hgv_status simulate(const sim_args *a, const hgv_problem *p, hgv_error *err)
{
    hgv_status st = HGV_OK;
    if (p->ncases < 1)
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgvopt simulate", p->file, 0, "case",
                                "the problem has no [case NAME] section to simulate");
    hgv_case_summary *s = calloc((size_t)p->ncases, sizeof *s);
    hgv_trajectory *tr = calloc((size_t)p->ncases, sizeof *tr);
    if (!s || !tr) st = hgv_error_set(err, HGV_ERR_NOMEM, "hgvopt simulate", "out of memory");
    for (int i = 0; st == HGV_OK && i < p->ncases; i++)
        st = run_case(p, i, a->csv || a->plot ? &tr[i] : NULL, &s[i], err);
    if (st == HGV_OK && !a->quiet) print_table(p, s, p->ncases);
    if (st == HGV_OK) st = write_outputs(a, p, s, tr, err);
    for (int i = 0; tr && i < p->ncases; i++)
        hgv_trajectory_free(&tr[i]);
    free(tr);
    free(s);
    return st;
}

static int run(const void *args, const hgv_problem *p)
{
    hgv_error err;
    hgv_error_clear(&err);
    return simulate(args, p, &err) == HGV_OK ? 0 : hgv_cli_fail("simulate", &err);
}

int hgv_cmd_simulate(int argc, char **argv)
{
    sim_args a;
    int code = parse_args(argc, argv, &a);
    hgv_cli_output out[3] = {
        {"--json", a.json, HGV_PATH_FILE}, {"--csv", a.csv, HGV_PATH_DIR}, {"--plot", a.plot, HGV_PATH_DIR}};
    if (code < 0 && !a.list_laws) code = hgv_cli_check_outputs("simulate", out, 3);
    if (code < 0 && !a.list_laws && a.plot) code = hgv_cli_check_plot("simulate");
    if (code >= 0) return code;
    if (a.list_laws) {
        list_laws();
        return 0;
    }
    hgv_cli_overrides none = {0};
    return hgv_cli_run_problem("simulate", a.problem, &none, run, &a);
}
