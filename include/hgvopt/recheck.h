/* hgvopt — the recheck of an optimal solution: its control history, as the
 * transcription represents it, re-flown by the RK4 simulator of sim.h.
 *
 * The controls come from hgv_colloc_control_at (linear between nodes for
 * trapezoidal and Hermite-Simpson-mean, quadratic through node, midpoint
 * and node for Hermite-Simpson), unclamped: exactly what the transcription
 * represents. The simulator flies them in the 3-DOF model from the
 * solution's initial state with a fixed step, landing exactly on t = tf.
 *
 * Final-state errors are re-flown minus collocation. Normalisation of the
 * relative final-state error (the number compared with the problem's
 * recheck_tolerance):
 *   position:  hypot(d downrange, d crossrange) / max(ground range, 1 km),
 *              ground range = hypot(downrange, crossrange) of the solution;
 *   altitude:  |d h| / max(|h_0|, |h_f|, 1 m);
 *   speed:     |d V| / max(V_0, V_f, 1 m/s);
 *   relative error = the largest of the three.
 * So 1e-3 means "one part in a thousand of the distance flown, of the
 * entry altitude, of the entry speed".
 *
 * Path violation of a finite limit c_max: max over every RK4 step of
 * c / c_max - 1, or 0 when the path stays within the limit. Rate
 * violation: the same for the control rates between re-flown steps against
 * [vehicle] lift_rate_max and bank_rate_max. The recheck passes when the
 * relative error <= recheck_tolerance and every path and rate violation
 * <= recheck_path_tolerance.
 *
 * Keep-out zones: the recheck fails when the re-flown track goes deeper
 * into a zone, below its ceiling, than recheck_path_tolerance times the
 * zone's radius (zone_violation above).
 *
 * A control the optimiser flies as a state (entry.h, "Rate limits") is
 * re-flown as its initial value plus the integral of its rate's
 * interpolant (hgv_colloc_control_integral): the rate history itself. */
#ifndef HGVOPT_RECHECK_H
#define HGVOPT_RECHECK_H

#include "hgvopt/colloc.h"
#include "hgvopt/problem.h"
#include "hgvopt/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double step;                                     /* RK4 step [s] */
    int steps;                                       /* RK4 steps taken */
    hgv_stop_reason reason;                          /* HGV_STOP_TIME when it reached tf */
    hgv_sample final;                                /* re-flown final sample */
    double downrange_error;                          /* re-flown minus collocation [m] */
    double crossrange_error;                         /* [m] */
    double altitude_error;                           /* [m] */
    double velocity_error;                           /* [m/s] */
    double flight_path_angle_error;                  /* [rad] */
    double heading_error;                            /* [rad] */
    double position_rel, altitude_rel, velocity_rel; /* normalised as above */
    double relative_error;                           /* max of the three */
    double peak[HGV_NP];                             /* peaks along the re-flown path */
    double heat_load;                                /* integral of q dt along it [J/m^2] */
    double path_violation[HGV_NP];                   /* relative excess over each finite limit, 0 if none */
    double max_path_violation;                       /* largest of path_violation */
    double peak_time[HGV_NP];                        /* when each peak happens [s]: found (by a second
                                                        flight that records every step) only when the
                                                        recheck fails on a path limit; NAN otherwise */
    double path_limit[HGV_NP];                       /* the limit each path_violation is measured
                                                        against: [limits], or with [phase] limits the
                                                        one of the leg where the excess is largest */
    double path_worst[HGV_NP], path_worst_time[HGV_NP]; /* the re-flown value there and when [s] (with
                                                        one leg the peak and peak_time) */
    double peak_rate[HGV_NU];                        /* largest |du_i/dt| between re-flown steps */
    double rate_violation;                           /* largest relative excess of a rate over its
                                                        limit ([vehicle] *_rate_max), 0 if none */
    /* Keep-out zones (entry.h): the least clearance of the re-flown ground
     * track from each zone's edge [m] (great-circle distance to the centre
     * minus the radius, negative inside) over the steps below its ceiling
     * (INFINITY when none is), when, and the largest depth inside a zone
     * relative to its radius (0 when outside all). */
    int nzones;
    double zone_clearance[HGV_MAX_ZONES];
    double zone_clearance_time[HGV_MAX_ZONES];
    double zone_violation;
    int passed;                                      /* 1 when both tolerances are met */
} hgv_recheck;

/* Re-fly solution r of problem p (a 6-state, 2-control entry solution, as
 * hgv_entry_solve makes) with step p->recheck_step and compare. traj (may be
 * NULL) receives every re-flown step. Returns HGV_OK when the flight could
 * be computed, whether or not it passed (see out->passed); HGV_ERR_EVAL when
 * the re-flown state becomes non-finite; HGV_ERR_INPUT for a result of
 * another shape. */
hgv_status hgv_recheck_run(const hgv_problem *p, const hgv_colloc_result *r, hgv_recheck *out,
                           hgv_trajectory *traj, hgv_error *err);

/* The sentence saying why a recheck failed (largest violation first):
 * which quantity, when, by how much, against which tolerance; into
 * buf[size]; "" when it passed. */
void hgv_recheck_explain(const hgv_problem *p, const hgv_recheck *rc, char *buf, unsigned long size);

#ifdef __cplusplus
}
#endif
#endif
