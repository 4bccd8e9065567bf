/* hgvopt footprint PROBLEM --out DIR [--directions N] [-j N] [--shard K/N]
 *                  [--chain L] [solve options] [--quiet]
 *
 * The boundary of the set of end points the vehicle can reach under the
 * problem's path limits and final conditions (study.h, footprint.c): one
 * solve per direction a, maximising cos(a) downrange + sin(a) crossrange,
 * as warm-started chains; writes DIR/footprint.csv (the closed polygon),
 * DIR/table.csv, DIR/summary.json and the figure. */
#include "hgvopt/footprint.h"
#include "commands.h"
#include "study_cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_DIRECTIONS 13 /* every 15 deg over 0 .. 180 deg */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: hgvopt footprint PROBLEM --out DIR [--directions N] [-j N] [--shard K/N] [--chain L]\n"
            "                        [--intervals N] [--method M] [--guess G] [--warm-multipliers]\n"
            "                        [--no-recheck] [--trajectories] [--no-plots] [--quiet]\n\n"
            "The reachable set of end points under PROBLEM's path limits and [final] conditions: for N\n"
            "directions a, maximise cos(a) downrange + sin(a) crossrange (each optimum is the end point\n"
            "farthest along that direction), as warm-started chains. The polygon through the optima is\n"
            "inscribed in the convex hull of the reachable set. When the problem is symmetric about\n"
            "the initial heading's great circle (equator, heading east, bank -b..b, symmetric latitude\n"
            "and heading bounds) a runs over 0..180 deg and the negative cross-range half is mirrored;\n"
            "otherwise over 0..360 deg. [solve]'s objective is ignored.\n"
            "Writes DIR/footprint.csv (downrange_km, crossrange_km, closed: last row = first),\n"
            "DIR/table.csv (one row per direction), DIR/summary.json, DIR/footprint.png.\n"
            "  --directions N   number of directions (default %d)\n",
            DEFAULT_DIRECTIONS);
    hgv_study_cli_help(out);
}

void hgv_cli_footprint_print(const hgv_study *s, const hgv_study_record *recs)
{
    printf("%5s %10s  %-15s %14s %14s %8s %6s\n", "point", "dir [deg]", "status", "downrange [km]",
           "crossrange [km]", "tf [s]", "iter");
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        printf("%5d %10.2f  %-15s %14.3f %14.3f %8.1f %6d\n", i, s->points[i].direction * 180.0 / M_PI,
               r->present ? hgv_study_status_token(r->status) : "missing", r->downrange / 1e3,
               r->crossrange / 1e3, r->final_time, r->iterations);
    }
    double *xy;
    int n, sym;
    hgv_error err;
    if (hgv_footprint_polygon(s, recs, &xy, &n, &sym, &err)) return;
    printf("polygon: %d vertices (closed)%s\n", n, sym ? ", lower half mirrored (symmetric problem)" : "");
    hgv_footprint_polygon_free(&xy);
}

static hgv_status build(hgv_study *s, const hgv_problem *p, const hgv_study_cli *a, void *ctx, hgv_error *err)
{
    return hgv_footprint_build(s, p, *(const int *)ctx, a->chain >= 0 ? a->chain : HGV_STUDY_CHAIN_DEFAULT,
                               err);
}

int hgv_cmd_footprint(int argc, char **argv)
{
    hgv_study_cli a;
    int ndir = DEFAULT_DIRECTIONS;
    hgv_study_cli_init(&a, "footprint");
    hgv_args g;
    hgv_args_init(&g, "footprint", argc, argv, usage);
    while (hgv_args_next(&g))
        (void)(hgv_study_cli_option(&a, &g) || hgv_args_int(&g, "--directions", NULL, 3, 100000, &ndir) ||
               hgv_args_positional(&g, &a.problem));
    int rc = hgv_study_cli_check(&a, &g);
    if (rc >= 0) return rc;
    return hgv_study_cli_main(&a, " (its bounds, mesh and guess are used)", build, &ndir);
}
