/* The RK4 forward simulator: the 3-DOF point-mass model of dynamics.h with
 * the last step landed on the stop event, and dispatch to the source paper's
 * simplified model (paper.c). */
#include "hgvopt/sim.h"
#include "sim/rk4.h"
#include "sim/sim_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

#define BISECT_MAX 200 /* bisection halvings of the last step (needs ~53) */

/* The flight: model, law and, when rates are limited, the rate limiter's
 * ramp u_i(t) = c0_i + slope_i (t - t0) over the current step. */
typedef struct {
    const hgv_model *m;
    hgv_control_fn law;
    void *ctx;
    int limited;                      /* some rate_max is finite and positive */
    double rmax[HGV_NU];              /* INFINITY where the control follows the law */
    double c0[HGV_NU], slope[HGV_NU], t0;
} sim_sys;

const char *hgv_stop_reason_str(hgv_stop_reason r)
{
    switch (r) {
    case HGV_STOP_NONE:
        return "none";
    case HGV_STOP_ALTITUDE:
        return "altitude floor";
    case HGV_STOP_VELOCITY:
        return "speed floor";
    case HGV_STOP_TIME:
        return "time limit";
    }
    return "unknown";
}

/* ---- ranges ------------------------------------------------------------- */

void hgv_sim_range(const hgv_model *m, hgv_sim_model mode, const double x0[HGV_NX], const double x[HGV_NX],
                   double *downrange, double *crossrange)
{
    double R = m->planet.radius;
    if (mode == HGV_SIM_PAPER) {
        *downrange = R * (x[HGV_X_THETA] - x0[HGV_X_THETA]); /* R theta */
        *crossrange = R * (x[HGV_X_PHI] - x0[HGV_X_PHI]);    /* R phi, phi from Eq. 5 */
        return;
    }
    hgv_jet d, c;
    hgv_range_eval(R, x0[HGV_X_THETA], x0[HGV_X_PHI], x0[HGV_X_PSI], hgv_jet_const(x[HGV_X_THETA]),
                   hgv_jet_const(x[HGV_X_PHI]), &d, &c);
    *downrange = d.v;
    *crossrange = c.v;
}

/* ---- recording ------------------------------------------------------------ */

/* ---- 3-DOF RK4 ------------------------------------------------------------ */

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* The control flown at (t, x): the law's, with each rate-limited control
 * on its ramp. Non-zero when the law fails. */
static int control(const sim_sys *s, double t, const double x[HGV_NX], double u[HGV_NU])
{
    if (s->law(s->ctx, s->m, t, x, u)) return 1;
    if (!s->limited) return 0;
    for (int i = 0; i < HGV_NU; i++)
        if (isfinite(s->rmax[i])) u[i] = s->c0[i] + s->slope[i] * (t - s->t0);
    return 0;
}

/* Rate limiter at the start of a step of nominal length dt from (t, x):
 * each limited control heads for the law's command at no more than its
 * rate (sim.h: a guidance cycle per step). */
static int limiter_step(sim_sys *s, double t, const double x[HGV_NX], double dt)
{
    double now[HGV_NU], cmd[HGV_NU];
    if (!s->limited) return 0;
    if (control(s, t, x, now) || s->law(s->ctx, s->m, t, x, cmd)) return 1;
    for (int i = 0; i < HGV_NU; i++) {
        s->c0[i] = now[i];
        s->slope[i] = fmin(fmax((cmd[i] - now[i]) / dt, -s->rmax[i]), s->rmax[i]);
    }
    s->t0 = t;
    return 0;
}

/* xdot = f(x, u(t, x)). Non-zero when the law fails or f is not finite. */
static int rhs(const sim_sys *s, double t, const double x[HGV_NX], double xdot[HGV_NX])
{
    double u[HGV_NU];
    if (control(s, t, x, u)) return 1;
    hgv_dynamics_eval_d(s->m, x, u, xdot, NULL);
    return !all_finite(xdot, HGV_NX);
}

/* hgv_rk4_rhs over the 3-DOF state. */
static int rk4_rhs(const void *ctx, double t, const double *x, double *xdot)
{
    return rhs(ctx, t, x, xdot);
}

/* One RK4 step of length dt from (t, x) into xn (x untouched), k1 =
 * f(t, x) from the sample there; non-zero when a stage fails or xn is not
 * finite. */
static int rk4_step(const sim_sys *s, double t, const double x[HGV_NX], const double k1[HGV_NX], double dt,
                    double xn[HGV_NX])
{
    return !all_finite(k1, HGV_NX) || hgv_rk4_step_from(HGV_NX, rk4_rhs, s, t, dt, x, k1, xn) ||
           !all_finite(xn, HGV_NX);
}

/* Sample at (t, x): control from the law, path quantities from the model;
 * xdot = f(t, x), the first stage of the step from there (a rate limiter's
 * new ramp starts at the control it had at t: the same value). */
static int make_sample(const sim_sys *s, double t, const double x[HGV_NX], hgv_sample *smp, double xdot[HGV_NX])
{
    smp->t = t;
    for (int i = 0; i < HGV_NX; i++)
        smp->x[i] = x[i];
    if (control(s, t, x, smp->u)) return 1;
    hgv_dynamics_eval_d(s->m, x, smp->u, xdot, smp->path);
    return !all_finite(smp->path, HGV_NP);
}

/* Event function: min(h - h_floor, V - V_floor) [m or m/s]; the flight
 * stops when it is <= 0. Either term reaches 0 first, so the min has its
 * root where the first event happens, whatever the units. */
static double event_value(const hgv_sim_options *o, const double x[HGV_NX])
{
    return fmin(x[HGV_X_H] - o->min_altitude, x[HGV_X_V] - o->min_velocity);
}

static hgv_stop_reason event_reason(const hgv_sim_options *o, const double x[HGV_NX])
{
    if (x[HGV_X_H] <= o->min_altitude) return HGV_STOP_ALTITUDE;
    if (x[HGV_X_V] <= o->min_velocity) return HGV_STOP_VELOCITY;
    return HGV_STOP_NONE;
}

/* The step from (t, x) crossed the event somewhere in (0, *dt]. Bisect on
 * the step length tau: event(RK4(x, tau)) > 0 at lo, <= 0 at hi, until the
 * bracket is a few ulps wide; return hi's state in xn and hi in *dt. The
 * final state then lies on the event to |d event/dt| * 4 eps dt, i.e.
 * ~1e-13 m for a 1 km/s sink rate and a 0.5 s step. */
static int land_on_event(const sim_sys *s, const hgv_sim_options *o, double t, const double x[HGV_NX],
                         const double k1[HGV_NX], double *dt, double xn[HGV_NX])
{
    double lo = 0.0, hi = *dt, xm[HGV_NX];
    for (int it = 0; it < BISECT_MAX && hi - lo > 4.0 * DBL_EPSILON * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (rk4_step(s, t, x, k1, mid, xm)) return 1;
        if (event_value(o, xm) <= 0.0) {
            hi = mid;
            for (int i = 0; i < HGV_NX; i++)
                xn[i] = xm[i];
        } else {
            lo = mid;
        }
    }
    *dt = hi;
    return 0;
}

/* The length of step number k (0-based) from t: the nominal step, cut so
 * that the grid t_k = k step stops exactly at max_time. *last is set when
 * this step reaches max_time. */
static double step_length(const hgv_sim_options *o, long k, double t, int *last)
{
    double tn = (double)(k + 1) * o->step;
    *last = tn >= o->max_time - 1e-9 * o->step; /* within rounding of the grid */
    if (*last) tn = o->max_time;
    return tn - t;
}

static hgv_status eval_error(hgv_error *err, double t)
{
    return hgv_error_set(err, HGV_ERR_EVAL, "hgv_sim_run",
                         "the control law failed or the 3-DOF state became non-finite near t = %g s", t);
}

/* Record sample k at (t, x): into res always, into traj when due; xdot =
 * f(t, x) (make_sample). */
static hgv_status record(const sim_sys *s, const hgv_sim_options *o, long k, double t, const double x[HGV_NX],
                         int last, hgv_trajectory *traj, hgv_sim_result *res, double xdot[HGV_NX], hgv_error *err)
{
    hgv_sample smp;
    if (make_sample(s, t, x, &smp, xdot)) return eval_error(err, t);
    return hgv_sim_record_sample(traj, res, &smp, last || k % o->record_every == 0, err);
}

static hgv_status run_3dof(sim_sys *s, const hgv_sim_options *o, const double x0[HGV_NX],
                           hgv_trajectory *traj, hgv_sim_result *res, hgv_error *err)
{
    double x[HGV_NX], xn[HGV_NX], k1[HGV_NX], t = 0.0;
    for (int i = 0; i < HGV_NX; i++)
        x[i] = x0[i];
    hgv_stop_reason why = event_reason(o, x);
    if (why == HGV_STOP_NONE && o->max_time <= 0.0) why = HGV_STOP_TIME;
    hgv_status st = record(s, o, 0, t, x, why != HGV_STOP_NONE, traj, res, k1, err);
    for (long k = 0; st == HGV_OK && why == HGV_STOP_NONE; k++) {
        int last;
        double dt = step_length(o, k, t, &last);
        if (limiter_step(s, t, x, o->step) || rk4_step(s, t, x, k1, dt, xn)) return eval_error(err, t);
        if (event_value(o, xn) <= 0.0) {
            if (land_on_event(s, o, t, x, k1, &dt, xn)) return eval_error(err, t);
            why = event_reason(o, xn);
            if (why == HGV_STOP_NONE) why = HGV_STOP_ALTITUDE; /* unreachable: hi satisfies the event */
            t += dt;
        } else {
            why = last ? HGV_STOP_TIME : HGV_STOP_NONE;
            t = last ? o->max_time : (double)(k + 1) * o->step;
        }
        for (int i = 0; i < HGV_NX; i++)
            x[i] = xn[i];
        res->steps = (int)(k + 1);
        st = record(s, o, k + 1, t, x, why != HGV_STOP_NONE, traj, res, k1, err);
    }
    res->reason = why;
    return st;
}

hgv_status hgv_sim_run_3dof(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                            hgv_control_fn law, void *law_ctx, hgv_trajectory *traj, hgv_sim_result *res,
                            hgv_error *err)
{
    sim_sys s = {m, law, law_ctx, 0, {0}, {0}, {0}, 0.0};
    for (int i = 0; i < HGV_NU; i++) {
        s.rmax[i] = o->rate_max[i] > 0.0 ? o->rate_max[i] : INFINITY;
        s.limited |= isfinite(s.rmax[i]);
    }
    if (s.limited && law(law_ctx, m, 0.0, x0, s.c0)) return eval_error(err, 0.0); /* starts on the command */
    for (int i = 0; i < HGV_NU && o->has_u0; i++)
        if (isfinite(s.rmax[i]) && isfinite(o->u0[i])) s.c0[i] = o->u0[i];
    return run_3dof(&s, o, x0, traj, res, err);
}
