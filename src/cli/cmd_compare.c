/* hgvopt compare PROBLEM --out DIR [solve options] [--quiet]
 *
 * Every heuristic guidance law of laws.h flown in the 3-DOF model under the
 * problem's vehicle, start state and limits, and the problem's optimum, in
 * one table (study.h, compare.c): downrange, cross-range, peak heat flux,
 * dynamic pressure and load factor, time, and which limits each violates
 * and by how much. Writes DIR/table.csv, DIR/summary.json and the figures. */
#include "hgvopt/compare.h"
#include "commands.h"
#include "study_cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: hgvopt compare PROBLEM --out DIR [-j N] [--intervals N] [--method M] [--guess G]\n"
            "                      [--no-recheck] [--no-plots] [--quiet]\n\n"
            "Flies every heuristic law (hgvopt simulate --list-laws) in the 3-DOF model from PROBLEM's\n"
            "[initial] state with its vehicle and limits, stopping at its [final] altitude / speed, and\n"
            "solves PROBLEM's optimum; tabulates downrange, cross-range, time, peak heat flux, dynamic\n"
            "pressure and load factor (over every RK4 step; the optimum: its RK4 recheck), and which\n"
            "limits each violates and by how much. Writes DIR/table.csv, DIR/summary.json and the\n"
            "standard figures of all the trajectories (DIR/corridor.png, states, path, groundtrack).\n");
    hgv_study_cli_help(out);
}

void hgv_cli_compare_print(const hgv_study *s, const hgv_study_record *recs)
{
    static const char *const name[HGV_NP] = {"q", "qbar", "n"};
    printf("%-14s %-15s %-9s %9s %9s %8s %9s %10s %7s  %s\n", "case", "status", "ends by", "down [km]",
           "cross [km]", "t [s]", "q [MW/m2]", "qbar [kPa]", "n [g]", "violates");
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        int opt = s->points[i].action != HGV_STUDY_FLY;
        double pk[HGV_NP];
        char viol[200] = "";
        for (int q = 0; q < HGV_NP; q++) {
            pk[q] = opt && r->has_recheck ? r->recheck_peak[q] : r->c[q].peak;
            double lim = r->c[q].limit;
            if (isfinite(lim) && pk[q] > lim * (1.0 + 1e-6)) {
                size_t n = strlen(viol);
                snprintf(viol + n, sizeof viol - n, "%s%s +%.3g%%", n ? ", " : "", name[q],
                         100.0 * (pk[q] / lim - 1.0));
            }
        }
        printf("%-14s %-15s %-9s %9.1f %9.1f %8.1f %9.3f %10.2f %7.2f  %s\n", s->points[i].label,
               r->present ? hgv_study_status_token(r->status) : "missing", opt ? "final" : r->stop_reason,
               r->downrange / 1e3, r->crossrange / 1e3, r->final_time, pk[HGV_P_HEAT] / 1e6,
               pk[HGV_P_QBAR] / 1e3, pk[HGV_P_LOAD], viol[0] ? viol : "none");
    }
}

static hgv_status build(hgv_study *s, const hgv_problem *p, const hgv_study_cli *a, void *ctx, hgv_error *err)
{
    (void)a, (void)ctx;
    return hgv_compare_build(s, p, err);
}

int hgv_cmd_compare(int argc, char **argv)
{
    hgv_study_cli a;
    hgv_study_cli_init(&a, "compare");
    hgv_args g;
    hgv_args_init(&g, "compare", argc, argv, usage);
    while (hgv_args_next(&g))
        (void)(hgv_study_cli_option(&a, &g) || hgv_args_positional(&g, &a.problem));
    int rc = hgv_study_cli_check(&a, &g);
    if (rc >= 0) return rc;
    a.trajectories = 1; /* the optimum's trajectory, for the figures */
    return hgv_study_cli_main(&a, NULL, build, NULL);
}
