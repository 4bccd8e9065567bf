/* Build a problem in code and sweep a parameter: HGV-A1's maximum range
 * (problems/hgv-a1-max-range.ini) with its mesh set in code, solved for
 * heat-flux limits from 1.6 to 2.6 MW/m2, each solve warm-started from the
 * last optimum. Prints the limit, the range and the peak heat flux.
 *   usage: sweep [PROBLEM]   (run from the repository root)
 * Build: cc sweep.c $(pkg-config --cflags --libs hgvopt) -o sweep */
#include <hgvopt/hgvopt.h>

#include <stdio.h>
#include <stdlib.h>

static int fail(const hgv_error *err)
{
    char msg[1024];
    hgv_error_format(err, msg, sizeof msg);
    fprintf(stderr, "sweep: %s\n", msg);
    return hgv_status_exit_code(err->status);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "problems/hgv-a1-max-range.ini";
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    if (!p) return 4;
    if (hgv_problem_read(path, p, &err) != HGV_OK) return fail(&err);
    /* keys are set as a problem file would set them ("section.key", SI) */
    if (hgv_problem_set_number(p, "solve.intervals", 30, &err) != HGV_OK) return fail(&err);
    hgv_entry_solution prev = {0}, s;
    int have_prev = 0, rc = 0;
    printf("heat_flux_limit_MW_m2  downrange_km  peak_heat_flux_MW_m2  iterations\n");
    for (int k = 0; k <= 5 && rc == 0; k++) {
        double limit = 1.6e6 + 0.2e6 * k; /* W/m2 */
        if (hgv_problem_set_number(p, "limits.heat_flux", limit, &err) != HGV_OK) return fail(&err);
        hgv_entry_options o;
        hgv_entry_options_default(p, &o);
        o.recheck = 0;                        /* the sweep compares optima only */
        if (have_prev) o.warm = &prev.r;      /* start from the last optimum */
        o.warm_multipliers = 1;               /* and its multipliers (in this problem's scales) */
        hgv_status st = hgv_entry_solve(p, &o, &s, &err);
        if (st == HGV_OK)
            printf("%21.2f  %12.3f  %20.4f  %10d\n", limit / 1e6, s.downrange / 1e3, s.peak[HGV_P_HEAT] / 1e6,
                   s.r.iterations);
        else
            rc = fail(&err);
        if (have_prev) hgv_entry_solution_free(&prev);
        prev = s;
        have_prev = 1;
    }
    if (have_prev) hgv_entry_solution_free(&prev);
    free(p);
    return rc;
}
