/* hgvopt — the RK4 forward simulator, in the 3-DOF model or in the source
 * paper's simplified model, flying any control law. */
#ifndef HGVOPT_SIM_H
#define HGVOPT_SIM_H

#include "hgvopt/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A control law: u[HGV_NU] from time t [s] and state x[HGV_NX] (3-DOF layout;
 * in paper mode x[HGV_X_PHI] holds the paper's phi and x[HGV_X_PSI] is 0).
 * Returns 0, or non-zero to stop the flight with HGV_ERR_EVAL. It must be a
 * function of (t, x) alone: the simulator calls it as often as it needs
 * (a step's first stage reuses the sample taken at its start). */
typedef int (*hgv_control_fn)(void *ctx, const hgv_model *m, double t, const double x[HGV_NX],
                              double u[HGV_NU]);

/* Which equations the simulator integrates. */
typedef enum {
    HGV_SIM_3DOF, /* the 3-DOF point-mass model of dynamics.h */
    HGV_SIM_PAPER /* the source paper's 5-state simplified simulator, quirks included */
} hgv_sim_model;

typedef enum {
    HGV_STOP_NONE,
    HGV_STOP_ALTITUDE, /* h reached the altitude floor */
    HGV_STOP_VELOCITY, /* V reached the speed floor */
    HGV_STOP_TIME      /* t reached the time limit */
} hgv_stop_reason;

typedef struct {
    hgv_sim_model model;
    double step;         /* RK4 step [s] */
    double max_time;     /* [s] */
    double min_altitude; /* [m] */
    double min_velocity; /* [m/s] */
    int record_every;    /* keep every k-th step in the trajectory (>= 1); the last is always kept */
    double rate_max[HGV_NU]; /* 3-DOF: limit on |du_i/dt| of the law's controls [1/s or rad/s]
                                (hgv_sim_run, "Rate limits"); 0 or INFINITY = none */
    double u0[HGV_NU];       /* with a rate limit: the control at t = 0, NAN (or has_u0 = 0):
                                the law's first command */
    int has_u0;
} hgv_sim_options;

typedef struct {
    hgv_stop_reason reason;
    int steps;
    double peak[HGV_NP]; /* maxima over every step (not only recorded samples) */
    double heat_load;    /* integral of the heat flux over the flight [J/m^2], trapezoidal rule
                            over every step (error O(step^2)) */
    double peak_rate[HGV_NU]; /* largest |du_i/dt| between consecutive steps [1/s or rad/s] */
    hgv_sample final;    /* the last sample (on the stop event in 3-DOF mode) */
} hgv_sim_result;

/* Downrange and cross-range [m] of state x relative to the start x0. 3-DOF:
 * hgv_range_eval along the initial great circle (x0's heading). Paper mode:
 * R (theta - theta0) and R (phi - phi0), with phi from the paper's Eq. 5 (a
 * heading rate, so this "cross-range" is not a physical one). */
void hgv_sim_range(const hgv_model *m, hgv_sim_model mode, const double x0[HGV_NX],
                   const double x[HGV_NX], double *downrange, double *crossrange);

/* Fly from x0 with the law until an event stops the flight.
 * 3-DOF mode: the last step is shortened (by bisection on the step length)
 * so that the final sample lies on the stop event within 1e-9 relative.
 * Paper mode: exactly the source paper's loop (design.md): record, test,
 * step; no event landing. traj receives the samples (cleared first; traj
 * may be NULL when only res is wanted). The law is evaluated at every RK4
 * stage. res may be NULL. No allocation happens inside an RK4 step; only
 * hgv_trajectory_push may grow traj between steps.
 * Rate limits (3-DOF only; o->rate_max): the vehicle starts on the law's
 * command, or on o->u0 where given; at the start of every step the law is asked for its command
 * and each rate-limited control ramps toward it, over the step, at no more
 * than its rate (a guidance cycle per step, as flight software runs it);
 * unlimited controls follow the law at every stage. */
hgv_status hgv_sim_run(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                       hgv_control_fn law, void *law_ctx, hgv_trajectory *traj,
                       hgv_sim_result *res, hgv_error *err);

const char *hgv_stop_reason_str(hgv_stop_reason r);

#ifdef __cplusplus
}
#endif
#endif
