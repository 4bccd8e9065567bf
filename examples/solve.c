/* Solve a problem file's [solve] section and print the optimum.
 *   usage: solve [PROBLEM]   (default: Betts' Space Shuttle, run from the
 *   repository root; the installed copy is in share/hgvopt/problems)
 * Build: cc solve.c $(pkg-config --cflags --libs hgvopt) -o solve */
#include <hgvopt/hgvopt.h>

#include <stdio.h>
#include <stdlib.h>

#define DEG (180.0 / 3.14159265358979323846) /* M_PI is not ISO C */

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "problems/shuttle-max-crossrange.ini";
    hgv_problem *p = malloc(sizeof *p); /* ~16 kB: on the heap */
    hgv_error err;
    char msg[1024];
    hgv_status st = p ? hgv_problem_read(path, p, &err) : HGV_ERR_NOMEM;
    hgv_entry_options o;
    hgv_entry_solution s;
    int solved = 0;
    if (st == HGV_OK) {
        hgv_entry_options_default(p, &o); /* the file's method, mesh and guess */
        st = hgv_entry_solve(p, &o, &s, &err);
        solved = 1; /* s is ours to free from here, also on failure */
    }
    if (st != HGV_OK) {
        hgv_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "solve: %s\n", msg);
        if (solved) hgv_entry_solution_free(&s);
        free(p);
        return hgv_status_exit_code(st);
    }
    const double *xf = s.r.x + (size_t)(s.r.npoints - 1) * HGV_NX; /* final state */
    printf("%s: %s = %.6g %s after %d iterations\n", p->name, hgv_objective_name(s.objective),
           s.objective_value, hgv_entry_objective_unit(s.objective), s.r.iterations);
    printf("final: t %.2f s, latitude %.4f deg, downrange %.1f km, cross-range %.1f km\n", s.r.tf,
           xf[HGV_X_PHI] * DEG, s.downrange / 1e3, s.crossrange / 1e3);
    printf("peak heat flux %.3f MW/m2; RK4 recheck %s\n", s.peak[HGV_P_HEAT] / 1e6,
           s.recheck.passed ? "passed" : "failed");
    hgv_entry_solution_free(&s);
    free(p);
    return 0;
}
