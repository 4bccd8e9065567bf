/* hgvopt sweep PROBLEM --vary KEY=FROM:TO:STEPS[ UNIT] [--vary ...] --out DIR
 *              [-j N] [--shard K/N] [--chain L] [solve options] [--quiet]
 *
 * A grid of values of one or more numeric problem keys (study.h, sweep.c),
 * solved as warm-started chains along the last --vary; writes DIR/table.csv,
 * DIR/summary.json, the per-point records and the figures, and prints the
 * table. */
#include "hgvopt/sweep.h"
#include "commands.h"
#include "study_cli.h"
#include "problem/units.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(
        out,
        "usage: hgvopt sweep PROBLEM --vary KEY=FROM:TO:STEPS[ UNIT] [--vary ...] --out DIR\n"
        "                    [-j N] [--shard K/N] [--chain L] [--intervals N] [--method M] [--guess G]\n"
        "                    [--no-warm-multipliers] [--no-recheck] [--trajectories] [--no-plots] [--quiet]\n\n"
        "Solves PROBLEM's [solve] section at STEPS values of KEY from FROM to TO (inclusive), any\n"
        "numeric problem key as 'section.key' (limits.heat_flux, vehicle.mass, final.altitude, ...),\n"
        "values in UNIT (the problem file's units; SI when omitted). Several --vary make a grid, the\n"
        "last one innermost. Points are solved in order as warm-started chains along the last axis.\n"
        "Per point: status, objective, iterations, time, recheck errors, the active path constraints\n"
        "and their time span, and the slope of the optimum with respect to each key from the\n"
        "multipliers (limits.*, initial.*, final.*) and from the neighbouring points; the table says\n"
        "DISAGREE where they differ by more than max(5 %%, 2x the neighbour error estimate, the\n"
        "solver's noise 1e-5 |objective / value|); see src/study/sweep.c for the definitions.\n"
        "  --vary KEY=FROM:TO:STEPS[ UNIT]   e.g. --vary 'limits.heat_flux=1:10:10 MW/m2'\n");
    hgv_study_cli_help(out);
    fprintf(out,
            "\nOn many machines: --shard K/N per task, then hgvopt merge. Ready-made Slurm\n"
            "array and merge jobs and a GNU parallel variant: examples/slurm/ (README.md, \"Studies on many machines\").\n");
}

/* A --vary as typed: KEY=FROM:TO:STEPS[ UNIT]; the numbers are converted
 * once the problem is read (the key decides which units it takes). */
typedef struct {
    const char *arg; /* as typed, for messages */
    char key[HGV_STUDY_KEY_LEN], from[64], to[64], unit[16];
    int steps;
} vary_text;

/* STEPS (decimal digits), then an optional unit after blanks or a ':' (or
 * right after the digits when it starts with a letter but e: "3MW/m2", not
 * "1e7"). NULL, or what is wrong, for the message. */
static const char *parse_steps_unit(const char *s, vary_text *v)
{
    char digits[16];
    size_t n = strspn(s, "0123456789");
    long k;
    const char *end = s + n;
    int unit_next = isalpha((unsigned char)*end) && *end != 'e' && *end != 'E';
    if (n == 0 || n >= sizeof digits || (*end && !strchr(" \t:", *end) && !unit_next))
        return "STEPS must be a whole number of points (decimal digits, then a blank and the unit)";
    memcpy(digits, s, n);
    digits[n] = '\0';
    if (hgv_units_integer(digits, &k) || k < 1 || k > 1000000) return "STEPS must be 1 .. 1000000";
    v->steps = (int)k;
    while (*end == ' ' || *end == '\t' || *end == ':')
        end++;
    if (strlen(end) >= sizeof v->unit) return "the unit is too long";
    snprintf(v->unit, sizeof v->unit, "%s", end);
    return NULL;
}

static int copy_part(char *dst, size_t size, const char *a, const char *b)
{
    if (b <= a || (size_t)(b - a) >= size) return -1;
    memcpy(dst, a, (size_t)(b - a));
    dst[b - a] = '\0';
    return 0;
}

/* NULL, or what is wrong with arg. */
static const char *parse_vary(const char *arg, vary_text *v)
{
    memset(v, 0, sizeof *v);
    v->arg = arg;
    const char *eq = strchr(arg, '=');
    const char *c1 = eq ? strchr(eq + 1, ':') : NULL, *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c2 || copy_part(v->key, sizeof v->key, arg, eq) || copy_part(v->from, sizeof v->from, eq + 1, c1) ||
        copy_part(v->to, sizeof v->to, c1 + 1, c2))
        return "the form is KEY=FROM:TO:STEPS[ UNIT]";
    return parse_steps_unit(c2 + 1, v);
}

/* "NUMBER UNIT" of key k in SI, as the problem file would read it; an
 * error names the option and the part (FROM, TO, the unit), not the file. */
static hgv_status to_si(const hgv_problem *p, const vary_text *v, const char *part, const char *num, double *si,
                        hgv_error *err)
{
    char text[96];
    snprintf(text, sizeof text, "%s%s%s", num, v->unit[0] ? " " : "", v->unit);
    hgv_status st = hgv_problem_parse_number(p, v->key, text, si, err);
    if (st == HGV_OK || !err) return st;
    char msg[sizeof err->message];
    snprintf(msg, sizeof msg, "%s", err->message);
    return hgv_error_set(err, st, "hgvopt sweep", "--vary '%s': %s%s%s", v->arg, part, *part ? ": " : "", msg);
}

static hgv_status make_axis(const hgv_problem *p, const vary_text *v, hgv_sweep_axis *ax, hgv_error *err)
{
    memset(ax, 0, sizeof *ax);
    snprintf(ax->key, sizeof ax->key, "%s", v->key);
    ax->steps = v->steps;
    snprintf(ax->unit, sizeof ax->unit, "%s", v->unit);
    hgv_status st = hgv_problem_key_unit(p, v->key)
                        ? HGV_OK
                        : hgv_error_set(err, HGV_ERR_INPUT, "hgvopt sweep",
                                        "--vary '%s': '%s' is not a numeric problem key", v->arg, v->key);
    if (st == HGV_OK) st = to_si(p, v, "FROM", v->from, &ax->from, err);
    if (st == HGV_OK) st = to_si(p, v, "TO", v->to, &ax->to, err);
    if (st == HGV_OK) st = to_si(p, v, "", "1", &ax->unit_scale, err);
    const char *si = hgv_problem_key_unit(p, v->key);
    snprintf(ax->si_unit, sizeof ax->si_unit, "%s", si ? si : "");
    return st;
}

typedef struct {
    hgv_study_cli c;
    vary_text vary[HGV_SWEEP_MAX_AXES];
    int naxes;
} sweep_args;

/* --vary KEY=FROM:TO:STEPS[ UNIT], repeatable. */
static int parse_vary_option(hgv_args *g, sweep_args *a)
{
    const char *v = NULL;
    if (!hgv_args_string(g, "--vary", NULL, &v)) return 0;
    if (!v) return 1;
    if (a->naxes == HGV_SWEEP_MAX_AXES) return hgv_args_fail(g, "at most %d --vary", HGV_SWEEP_MAX_AXES);
    const char *why = parse_vary(v, &a->vary[a->naxes++]);
    if (why) return hgv_args_fail(g, "--vary '%s': %s", v, why);
    return 1;
}

static int parse_args(int argc, char **argv, sweep_args *a)
{
    hgv_study_cli_init(&a->c, "sweep");
    a->naxes = 0;
    hgv_args g;
    hgv_args_init(&g, "sweep", argc, argv, usage);
    while (hgv_args_next(&g))
        (void)(hgv_study_cli_option(&a->c, &g) || parse_vary_option(&g, a) ||
               hgv_args_positional(&g, &a->c.problem));
    if (g.rc < 0 && !a->naxes && a->c.problem)
        hgv_args_fail(&g, "give at least one --vary KEY=FROM:TO:STEPS");
    return hgv_study_cli_check(&a->c, &g);
}

/* ---- the terminal table ------------------------------------------------------------------- */

void hgv_cli_sweep_print(const hgv_study *s, const hgv_study_record *recs)
{
    hgv_sweep_info m;
    hgv_error err;
    if (hgv_sweep_info_get(s, &m, &err)) return;
    hgv_sweep_slope *sl = malloc(sizeof *sl * (size_t)s->npoints * (size_t)m.naxes);
    if (!sl || hgv_sweep_slopes(s, recs, sl, &err)) {
        free(sl);
        return;
    }
    double odiv = !strcmp(m.objective_unit, "m") ? 1e3 : 1.0;
    printf("%5s", "point");
    for (int a = 0; a < m.naxes; a++) {
        char h[140];
        snprintf(h, sizeof h, "%s [%s]", m.axes[a].key, m.axes[a].unit[0] ? m.axes[a].unit : "SI");
        printf("  %22s", h);
    }
    int ka = 0; /* the slopes shown: of the first key with multipliers (all are in table.csv) */
    for (int a = m.naxes - 1; a >= 0; a--)
        if (!strncmp(m.axes[a].key, "limits.", 7) || !strncmp(m.axes[a].key, "initial.", 8) ||
            !strncmp(m.axes[a].key, "final.", 6))
            ka = a;
    const hgv_sweep_axis *k0 = &m.axes[ka];
    char su[64]; /* slope unit: objective display unit per the first key's unit */
    snprintf(su, sizeof su, "[%s/%s]", odiv > 1 ? "km" : m.objective_unit, k0->unit[0] ? k0->unit : "SI");
    printf("  %-15s %16s %5s  %-44s %14s %14s %12s  %s\n", "status",
           odiv > 1 ? "objective [km]" : "objective", "iter", "active constraints: from-to [s]", "slope mult",
           "slope nbrs", "+- error", "check");
    char wrt[200];
    snprintf(wrt, sizeof wrt, "d objective / d %s %s", k0->key, su);
    printf("%*s%s\n", 5 + 24 * m.naxes + 2 + 16 + 1 + 16 + 1 + 5 + 2 + 44 + 2, "", wrt);
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        printf("%5d", i);
        for (int a = 0; a < m.naxes; a++)
            printf("  %22.6g", s->points[i].ov[a].value / m.axes[a].unit_scale);
        char act[160] = "";
        for (int q = 0; q < HGV_NP; q++)
            if (r->c[q].active_points > 0) {
                static const char *const name[HGV_NP] = {"heat", "qbar", "load"};
                size_t n = strlen(act);
                snprintf(act + n, sizeof act - n, "%s%s %.0f-%.0f", n ? ", " : "", name[q],
                         r->c[q].active_start, r->c[q].active_end);
            }
        size_t na = strlen(act);
        if (r->implied_by >= 0 && r->status == HGV_ERR_INFEASIBLE)
            snprintf(act, sizeof act, "not solved: point %d infeasible", r->implied_by);
        else if (r->implied_by >= 0) /* not solved: the optimum of that point */
            snprintf(act + na, sizeof act - na, "%s= point %d", na ? " " : "none ", r->implied_by);
        printf("  %-15s %16.6f %5d  %-44s", r->present ? hgv_study_status_token(r->status) : "missing",
               r->objective_value / odiv, r->iterations, act[0] ? act : "none");
        const hgv_sweep_slope *k = &sl[(size_t)i * m.naxes + ka];
        double sc = k0->unit_scale / odiv; /* SI slope -> display units */
        printf(" %14.6g %14.6g %12.3g  %s\n", k->multiplier * sc, k->fd * sc, k->fd_error * sc,
               !k->checked ? "-"
               : k->agree  ? "agree"
                           : "DISAGREE");
    }
    free(sl);
    const hgv_sweep_axis *last = &m.axes[m.naxes - 1]; /* the chains' axis */
    int solved_infeasible = 0;
    for (int i = 0; i < s->npoints; i++)
        solved_infeasible += recs[i].present && recs[i].status == HGV_ERR_INFEASIBLE && recs[i].implied_by < 0;
    if (solved_infeasible > 1 && s->infer == HGV_STUDY_INFER_INFEASIBLE && hgv_study_is_path_limit(last->key) &&
        last->from < last->to)
        printf("hint: %d infeasible points were solved, %s swept up from its tight end; swept down from the "
               "loose end ('%s=%.6g:%.6g:%d%s%s', --chain 0) the first infeasible one implies the rest\n",
               solved_infeasible, last->key, last->key, last->to / last->unit_scale,
               last->from / last->unit_scale, last->steps, last->unit[0] ? " " : "", last->unit);
}

static hgv_status build(hgv_study *s, const hgv_problem *p, const hgv_study_cli *c, void *ctx, hgv_error *err)
{
    const sweep_args *a = ctx;
    hgv_sweep_axis axes[HGV_SWEEP_MAX_AXES];
    hgv_status st = HGV_OK;
    for (int k = 0; k < a->naxes && st == HGV_OK; k++)
        st = make_axis(p, &a->vary[k], &axes[k], err);
    if (st == HGV_OK)
        st = hgv_sweep_build(s, p, axes, a->naxes, c->chain >= 0 ? c->chain : HGV_STUDY_CHAIN_DEFAULT, err);
    return st;
}

int hgv_cmd_sweep(int argc, char **argv)
{
    sweep_args a;
    int rc = parse_args(argc, argv, &a);
    return rc >= 0 ? rc : hgv_study_cli_main(&a.c, "", build, &a);
}
