/* hgvopt footprint PROBLEM --out DIR [--directions N | --slices RANGE] [-j N]
 *                  [--shard K/N] [--chain L] [solve options] [--quiet]
 *
 * The boundary of the set of end points the vehicle can reach under the
 * problem's path limits and final conditions (study.h, footprint.c): one
 * solve per direction a, maximising cos(a) downrange + sin(a) crossrange,
 * or (--slices) per fixed downrange, maximising and minimising the
 * cross-range there, as warm-started chains; writes DIR/footprint.csv (the
 * closed polygon), DIR/table.csv, DIR/summary.json and the figure. */
#include "hgvopt/footprint.h"
#include "commands.h"
#include "study_cli.h"
#include "problem/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_DIRECTIONS 13 /* every 15 deg over 0 .. 180 deg */

static void usage(FILE *out)
{
    fprintf(
        out,
        "usage: hgvopt footprint PROBLEM --out DIR [--directions N | --slices RANGE] [-j N] [--shard K/N]\n"
        "                        [--chain L] [--intervals N] [--method M] [--guess G] [--no-warm-multipliers]\n"
        "                        [--no-recheck] [--trajectories] [--no-plots] [--quiet]\n\n"
        "The reachable set of end points under PROBLEM's path limits and [final] conditions.\n"
        "Directions (the default): for N directions a, maximise cos(a) downrange + sin(a) crossrange\n"
        "(each optimum is the end point farthest along that direction), as warm-started chains. The\n"
        "polygon through the optima is inscribed in the convex hull of the reachable set: a\n"
        "non-convex stretch of the boundary is not seen.\n"
        "Slices (--slices): at each downrange of RANGE, the largest and the smallest cross-range\n"
        "reachable with the final downrange held there, plus directions 0 and 180 deg for the two\n"
        "ends: a non-convex stretch is found wherever a line of constant downrange cuts the set in\n"
        "one interval. A slice beyond the reachable downranges comes back infeasible.\n"
        "When the problem is symmetric about the initial heading's great circle (equator, heading\n"
        "east, bank -b..b, symmetric latitude and heading bounds, zones (pass auto) and waypoints\n"
        "on the equator) a runs over 0..180 deg (only the largest cross-range of each slice is\n"
        "solved) and the negative cross-range half is mirrored; otherwise a runs over 0..360 deg.\n"
        "[solve]'s objective is ignored. Zones and waypoints hold for every point.\n"
        "A point that fails, or that another end point beats in its own direction (a local\n"
        "optimum), is kept in the table (its status and its 'boundary' column say so), left out\n"
        "of the polygon, and drawn marked; the polygon is assembled so that it never crosses\n"
        "itself.\n"
        "Writes DIR/footprint.csv (downrange_km, crossrange_km, closed: last row = first),\n"
        "DIR/table.csv (one row per point), DIR/summary.json, DIR/footprint.png.\n"
        "  --directions N   number of directions (default %d)\n"
        "  --slices RANGE   downranges 'FROM:TO:STEPS UNIT' (e.g. '500:8000:16 km') or a list\n"
        "                   'D1,D2,... UNIT'; each > 0\n",
        DEFAULT_DIRECTIONS);
    hgv_study_cli_help(out);
}

void hgv_cli_footprint_print(const hgv_study *s, const hgv_study_record *recs)
{
    hgv_footprint_shape sh;
    hgv_error err;
    if (hgv_footprint_shape_of(s, recs, &sh, &err)) return;
    printf("%5s %10s %12s  %-15s %-10s %14s %14s %8s %6s\n", "point", "dir [deg]", "slice [km]", "status",
           "boundary", "downrange [km]", "crossrange [km]", "tf [s]", "iter");
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        const hgv_study_point *pt = &s->points[i];
        char slice[32] = "-";
        if (pt->action == HGV_STUDY_SLICE) snprintf(slice, sizeof slice, "%.3f", pt->downrange / 1e3);
        printf("%5d %10.2f %12s  %-15s %-10s %14.3f %14.3f %8.1f %6d\n", i, pt->direction * 180.0 / M_PI,
               slice, r->present ? hgv_study_status_token(r->status) : "missing",
               hgv_footprint_role_name(sh.role[i]), r->downrange / 1e3, r->crossrange / 1e3, r->final_time,
               r->iterations);
    }
    printf("polygon: %d vertices (closed)%s%s", sh.n,
           sh.mirrored ? ", lower half mirrored (symmetric problem)" : "", sh.slices ? ", by slices" : "");
    if (sh.nfailed)
        printf("; %d point%s without a solution (gaps, dashed)", sh.nfailed, sh.nfailed == 1 ? "" : "s");
    if (sh.nexcluded)
        printf("; %d left out (beaten by another end point: see the boundary column)", sh.nexcluded);
    printf("\n");
    hgv_footprint_shape_free(&sh);
}

typedef struct {
    int ndir;           /* 0: not given */
    const char *slices; /* --slices as typed, or NULL */
    double *d;          /* the slices [m] once read */
    int nslices;
} footprint_args;

/* "NUMBER UNIT" as a length [m]; 0, else -1 with the reason in msg. */
static int length(const char *num, const char *unit, double *m, char *msg, size_t size)
{
    char text[600];
    while (*num == ' ')
        num++;
    snprintf(text, sizeof text, "%s %s", num, unit);
    return hgv_units_parse(text, HGV_DIM_LENGTH, m, msg, size) ? -1 : 0;
}

/* --slices 'FROM:TO:STEPS UNIT' or 'D1,D2,... UNIT' into a->d; NULL, or what is wrong. */
static const char *parse_slices(footprint_args *a, char *msg, size_t size)
{
    char buf[512], *unit;
    if (strlen(a->slices) >= sizeof buf) return "too long";
    snprintf(buf, sizeof buf, "%s", a->slices);
    unit = strrchr(buf, ' ');
    if (!unit) return "needs a unit after a blank (e.g. '500:8000:16 km')";
    *unit++ = '\0';
    char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (c2) { /* FROM:TO:STEPS */
        long steps;
        double from, to;
        *c1 = *c2 = '\0';
        if (hgv_units_integer(c2 + 1, &steps) || steps < 1 || steps > 100000)
            return "STEPS must be 1 .. 100000";
        if (length(buf, unit, &from, msg, size) || length(c1 + 1, unit, &to, msg, size)) return msg;
        a->nslices = (int)steps;
        a->d = malloc(sizeof *a->d * (size_t)steps);
        if (!a->d) return "out of memory";
        for (long k = 0; k < steps; k++)
            a->d[k] = steps == 1 ? from : from + (to - from) * (double)k / (double)(steps - 1);
        return NULL;
    }
    if (c1) return "the form is FROM:TO:STEPS UNIT or D1,D2,... UNIT";
    int n = 1;
    for (const char *q = buf; *q; q++)
        n += *q == ',';
    a->d = malloc(sizeof *a->d * (size_t)n);
    if (!a->d) return "out of memory";
    a->nslices = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ","))
        if (length(tok, unit, &a->d[a->nslices++], msg, size)) return msg;
    return a->nslices == n ? NULL : "an empty downrange in the list";
}

static hgv_status build(hgv_study *s, const hgv_problem *p, const hgv_study_cli *a, void *ctx, hgv_error *err)
{
    const footprint_args *f = ctx;
    int chain = a->chain >= 0 ? a->chain : HGV_STUDY_CHAIN_DEFAULT;
    if (f->slices) return hgv_footprint_build_slices(s, p, f->d, f->nslices, chain, err);
    return hgv_footprint_build(s, p, f->ndir ? f->ndir : DEFAULT_DIRECTIONS, chain, err);
}

int hgv_cmd_footprint(int argc, char **argv)
{
    hgv_study_cli a;
    footprint_args f = {0, NULL, NULL, 0};
    hgv_study_cli_init(&a, "footprint");
    hgv_args g;
    hgv_args_init(&g, "footprint", argc, argv, usage);
    while (hgv_args_next(&g))
        (void)(hgv_study_cli_option(&a, &g) || hgv_args_int(&g, "--directions", NULL, 3, 100000, &f.ndir) ||
               hgv_args_string(&g, "--slices", NULL, &f.slices) || hgv_args_positional(&g, &a.problem));
    char msg[256];
    const char *why = NULL;
    if (g.rc < 0 && f.slices && f.ndir)
        hgv_args_fail(&g, "--slices and --directions are two methods: give one");
    if (g.rc < 0 && f.slices && (why = parse_slices(&f, msg, sizeof msg)))
        hgv_args_fail(&g, "--slices '%s': %s", f.slices, why);
    int rc = hgv_study_cli_check(&a, &g);
    if (rc < 0) rc = hgv_study_cli_main(&a, " (its bounds, mesh and guess are used)", build, &f);
    free(f.d);
    return rc;
}
