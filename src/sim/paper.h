/* The source paper's simplified 5-state simulator ("paper" mode), private to
 * the library: sim.c dispatches to it and laws.c uses its density so that a
 * law sees the same air as the paper's equations. design.md, "The source
 * paper's simulator", lists the equations; they are implemented here exactly
 * as printed, quirks included. */
#ifndef HGV_PAPER_H
#define HGV_PAPER_H

#include "hgvopt/sim.h"

/* The paper's density floor [kg/m^3]: rho = max(rho_model(h), 1e-12). */
#define HGV_PAPER_RHO_FLOOR 1e-12

/* rho = max(hgv_atmosphere_density(a, h), 1e-12) [kg/m^3] at h [m]. */
double hgv_paper_density(const hgv_atmosphere *a, double h);

/* Fly the paper's loop from x0 (3-DOF layout, h in m; heading ignored):
 * each step record the state and the Sutton-Graves q at it, then stop if
 * h <= o->min_altitude or V <= o->min_velocity or t has reached
 * o->max_time, else take an RK4 step of o->step. Needs a constant-L/D
 * aero model (the paper's D = q S (C_L / LD), 0.1 when C_L = 0). Arguments
 * are checked by hgv_sim_run. */
hgv_status hgv_paper_run(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                         hgv_control_fn law, void *law_ctx, hgv_trajectory *traj, hgv_sim_result *res,
                         hgv_error *err);

#endif
