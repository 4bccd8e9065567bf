/* Simulate a law: fly HGV-A1 (problems/hgv-a1-heuristics.ini) with a
 * guidance law written here — lift at (L/D)max, bank 30 deg, reversed to
 * -30 deg after 300 s — in the library's RK4 3-DOF simulator, and print
 * where it lands and its peak heat flux, dynamic pressure and load factor.
 *   usage: simulate [PROBLEM]   (run from the repository root)
 * Build: cc simulate.c $(pkg-config --cflags --libs hgvopt) -o simulate */
#include <hgvopt/hgvopt.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define DEG (180.0 / 3.14159265358979323846) /* M_PI is not ISO C */

typedef struct {
    double lift;     /* C_L of (L/D)max */
    double bank;     /* [rad] */
    double reversal; /* [s] */
} bank_reversal;

/* An hgv_control_fn: u from time and state (sim.h). */
static int law(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const bank_reversal *b = ctx;
    (void)m;
    (void)x;
    u[HGV_U_LIFT] = b->lift;
    u[HGV_U_BANK] = t < b->reversal ? b->bank : -b->bank;
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "problems/hgv-a1-heuristics.ini";
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    char msg[1024];
    hgv_trajectory tr = {0};
    hgv_sim_result res;
    if (!p) return 4;
    hgv_status st = hgv_problem_read(path, p, &err);
    bank_reversal b = {0.25, 30.0 / DEG, 300.0}; /* HGV-A1: C_D0 = 0.05, K = 0.8 */
    hgv_sim_options o;
    if (st == HGV_OK) {
        b.lift = sqrt(p->model.vehicle.aero.cd0 / p->model.vehicle.aero.k); /* the polar's C_L at (L/D)max */
        o = hgv_problem_sim_options(p);
        st = hgv_sim_run(&p->model, &o, p->x0, law, &b, &tr, &res, &err);
    }
    if (st != HGV_OK) {
        hgv_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "simulate: %s\n", msg);
        free(p);
        return hgv_status_exit_code(st);
    }
    double down, cross;
    hgv_sim_range(&p->model, o.model, p->x0, res.final.x, &down, &cross);
    printf("%s, C_L %.3f, bank +-30 deg: %d samples, stopped on %s at t = %.1f s\n", p->name, b.lift, tr.n,
           hgv_stop_reason_str(res.reason), res.final.t);
    printf("downrange %.1f km, cross-range %.1f km\n", down / 1e3, cross / 1e3);
    printf("peak heat flux %.3f MW/m2, dynamic pressure %.2f kPa, load factor %.2f g\n",
           res.peak[HGV_P_HEAT] / 1e6, res.peak[HGV_P_QBAR] / 1e3, res.peak[HGV_P_LOAD]);
    hgv_trajectory_free(&tr);
    free(p);
    return 0;
}
