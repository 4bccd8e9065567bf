/* The recheck (recheck.h): re-fly an optimal control history with the RK4
 * simulator and compare the final state and the path limits. */
#include "hgvopt/recheck.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Speed floor of the re-flight [m/s]: the NLP's own safety bound (entry.c). */
#define RECHECK_MIN_SPEED 1.0

/* What the re-flight flies: the solution and which of its controls are
 * states (entry.h, "Rate limits"). */
typedef struct {
    const hgv_colloc_result *r;
    int state_of[HGV_NU];
    hgv_colloc_walk walk; /* the flight moves forward in time */
} flown;

/* The control law of the re-flight: the transcription's interpolant; a
 * control flown as a state is its initial value plus the integral of its
 * rate's interpolant, so the re-flight flies the rate history. */
static int solution_law(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    flown *fl = ctx;
    double v[HGV_JET_MAX], w[HGV_JET_MAX];
    (void)m;
    (void)x;
    hgv_colloc_walk_at(fl->r, t, &fl->walk, v, fl->r->nx > HGV_NX ? w : NULL);
    for (int i = 0; i < HGV_NU; i++)
        u[i] = fl->state_of[i] >= 0 ? fl->r->x[fl->state_of[i]] + w[i] : v[i];
    return !(isfinite(u[0]) && isfinite(u[1]));
}

/* Final-state errors and their normalisation (recheck.h). */
static void compare_final(const hgv_problem *p, const hgv_colloc_result *r, hgv_recheck *rc)
{
    const double *x0 = r->x, *xc = r->x + (size_t)(r->npoints - 1) * r->nx, *xs = rc->final.x;
    double dc, cc, ds, cs;
    hgv_sim_range(&p->model, HGV_SIM_3DOF, x0, xc, &dc, &cc);
    hgv_sim_range(&p->model, HGV_SIM_3DOF, x0, xs, &ds, &cs);
    rc->downrange_error = ds - dc;
    rc->crossrange_error = cs - cc;
    rc->altitude_error = xs[HGV_X_H] - xc[HGV_X_H];
    rc->velocity_error = xs[HGV_X_V] - xc[HGV_X_V];
    rc->flight_path_angle_error = xs[HGV_X_GAMMA] - xc[HGV_X_GAMMA];
    rc->heading_error = xs[HGV_X_PSI] - xc[HGV_X_PSI];
    double range = fmax(hypot(dc, cc), 1e3);                             /* [m] */
    double href = fmax(fmax(fabs(x0[HGV_X_H]), fabs(xc[HGV_X_H])), 1.0); /* [m] */
    double vref = fmax(fmax(fabs(x0[HGV_X_V]), fabs(xc[HGV_X_V])), 1.0); /* [m/s] */
    rc->position_rel = hypot(rc->downrange_error, rc->crossrange_error) / range;
    rc->altitude_rel = fabs(rc->altitude_error) / href;
    rc->velocity_rel = fabs(rc->velocity_error) / vref;
    rc->relative_error = fmax(rc->position_rel, fmax(rc->altitude_rel, rc->velocity_rel));
    if (rc->reason != HGV_STOP_TIME) rc->relative_error = INFINITY; /* stopped before tf */
}

static void compare_path(const hgv_problem *p, const hgv_sim_result *res, hgv_recheck *rc)
{
    rc->max_path_violation = 0.0;
    rc->heat_load = res->heat_load;
    for (int q = 0; q < HGV_NP; q++) {
        double lim = p->limit[q];
        rc->peak[q] = rc->path_worst[q] = res->peak[q];
        rc->path_limit[q] = lim;
        rc->path_violation[q] = isfinite(lim) && lim > 0.0 ? fmax(res->peak[q] / lim - 1.0, 0.0) : 0.0;
        rc->max_path_violation = fmax(rc->max_path_violation, rc->path_violation[q]);
    }
}

/* Time of each path quantity's peak: a second flight that records every
 * step (the first keeps only the peaks), run when the recheck fails on a
 * path limit so that its message can say when. */
static hgv_status locate_peaks(const hgv_problem *p, flown *fl, const hgv_sim_options *o,
                               hgv_recheck *rc, hgv_error *err)
{
    hgv_trajectory tr = {0, 0, NULL};
    fl->walk = (hgv_colloc_walk){0};
    hgv_status st = hgv_sim_run(&p->model, o, fl->r->x, solution_law, fl, &tr, NULL, err);
    for (int q = 0; q < HGV_NP && st == HGV_OK; q++) {
        double best = -INFINITY;
        for (int k = 0; k < tr.n; k++)
            if (tr.s[k].path[q] > best) best = tr.s[k].path[q], rc->peak_time[q] = tr.s[k].t;
    }
    hgv_trajectory_free(&tr);
    return st;
}

/* Least clearance from each zone over the re-flown steps below its ceiling. */
static void zone_clearances(const hgv_problem *p, const hgv_trajectory *tr, hgv_recheck *rc)
{
    rc->nzones = p->nzones;
    rc->zone_violation = 0.0;
    for (int z = 0; z < p->nzones; z++) {
        const hgv_zone *zn = &p->zones[z];
        rc->zone_clearance[z] = INFINITY;
        rc->zone_clearance_time[z] = NAN;
        for (int k = 0; k < tr->n; k++) {
            const double *x = tr->s[k].x;
            if (!(x[HGV_X_H] < zn->ceiling)) continue;
            double c = hgv_zone_clearance(p->model.planet.radius, zn, x[HGV_X_THETA], x[HGV_X_PHI]);
            if (c < rc->zone_clearance[z]) rc->zone_clearance[z] = c, rc->zone_clearance_time[z] = tr->s[k].t;
        }
        if (rc->zone_clearance[z] < 0.0) rc->zone_violation = fmax(rc->zone_violation, -rc->zone_clearance[z] / zn->radius);
    }
}

hgv_status hgv_recheck_run(const hgv_problem *p, const hgv_colloc_result *r, hgv_recheck *out,
                           hgv_trajectory *traj, hgv_error *err)
{
    flown fl = {r, {-1, -1}, {0}};
    int nstates = p ? hgv_problem_control_states(p, fl.state_of) : 0;
    if (p && nstates == 0 && r && r->nx == HGV_NX + 2) { /* both controls flown as states: the recovery's
                                                             rate penalty (entry.h "Recovery") */
        fl.state_of[HGV_U_LIFT] = HGV_NX, fl.state_of[HGV_U_BANK] = HGV_NX + 1;
        nstates = 2;
    }
    if (!p || !r || !out || r->nx != HGV_NX + nstates || r->nu != HGV_NU || r->npoints < 2 || !(r->tf > 0.0))
        return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                             "need an entry solution of this problem (%d states, 2 controls, tf > 0)",
                             HGV_NX + nstates);
    memset(out, 0, sizeof *out);
    /* the solution's own controls, rate limits included: no simulator limiter */
    hgv_sim_options o = {HGV_SIM_3DOF, p->recheck_step, r->tf, -INFINITY, RECHECK_MIN_SPEED, 1, {0.0, 0.0}, {NAN, NAN}, 0};
    hgv_sim_result res;
    hgv_trajectory own = {0, 0, NULL}, *tr = traj ? traj : p->nzones ? &own : NULL; /* zones need every step */
    hgv_status st = hgv_sim_run(&p->model, &o, r->x, solution_law, &fl, tr, &res, err);
    if (st == HGV_OK && tr) zone_clearances(p, tr, out);
    hgv_trajectory_free(&own);
    if (st != HGV_OK) return st;
    out->step = p->recheck_step;
    out->steps = res.steps;
    out->reason = res.reason;
    out->final = res.final;
    compare_final(p, r, out);
    compare_path(p, &res, out);
    double rate[HGV_NU];
    hgv_problem_rate_limits(p, rate);
    for (int i = 0; i < HGV_NU; i++) {
        out->peak_rate[i] = res.peak_rate[i];
        if (isfinite(rate[i])) out->rate_violation = fmax(out->rate_violation, res.peak_rate[i] / rate[i] - 1.0);
    }
    out->passed = out->relative_error <= p->recheck_tolerance &&
                  out->max_path_violation <= p->recheck_path_tolerance &&
                  out->rate_violation <= p->recheck_path_tolerance &&
                  out->zone_violation <= p->recheck_path_tolerance;
    for (int q = 0; q < HGV_NP; q++)
        out->peak_time[q] = out->path_worst_time[q] = NAN;
    if (out->max_path_violation <= p->recheck_path_tolerance) return HGV_OK;
    st = locate_peaks(p, &fl, &o, out, err);
    for (int q = 0; q < HGV_NP; q++)
        out->path_worst_time[q] = out->peak_time[q];
    return st;
}

/* The final-state component with the largest relative error. */
static const char *worst_final(const hgv_recheck *rc)
{
    if (rc->position_rel >= rc->altitude_rel && rc->position_rel >= rc->velocity_rel) return "position";
    return rc->altitude_rel >= rc->velocity_rel ? "altitude" : "speed";
}

void hgv_recheck_explain(const hgv_problem *p, const hgv_recheck *rc, char *buf, unsigned long size)
{
    static const char *names[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    static const char *units[HGV_NP] = {"MW/m2", "kPa", "g"};
    static const double div[HGV_NP] = {1e6, 1e3, 1.0};
    buf[0] = '\0';
    if (rc->passed) return;
    if (rc->reason != HGV_STOP_TIME) {
        snprintf(buf, size, "the re-flown trajectory stopped early (%s) at t = %.3f s",
                 hgv_stop_reason_str(rc->reason), rc->final.t);
        return;
    }
    if (rc->relative_error > p->recheck_tolerance) {
        snprintf(
            buf, size,
            "the re-flown final state at tf = %.3f s differs from the optimiser's by %.3g (relative, worst "
            "in %s; tolerance %.3g): position %.1f m, altitude %.1f m, speed %.2f m/s",
            rc->final.t, rc->relative_error, worst_final(rc), p->recheck_tolerance,
            hypot(rc->downrange_error, rc->crossrange_error), rc->altitude_error, rc->velocity_error);
        return;
    }
    if (rc->rate_violation > p->recheck_path_tolerance && rc->rate_violation >= rc->max_path_violation) {
        double rate[HGV_NU];
        hgv_problem_rate_limits(p, rate);
        int i = isfinite(rate[HGV_U_BANK]) && rc->peak_rate[HGV_U_BANK] / rate[HGV_U_BANK] - 1.0 >= rc->rate_violation
                    ? HGV_U_BANK : HGV_U_LIFT;
        int deg = i == HGV_U_BANK || hgv_aero_control_is_alpha(&p->model.vehicle.aero);
        snprintf(buf, size, "the re-flown %s rate reaches %.4g %s, above its limit %.4g %s by %.3g%% (tolerance %.3g%%)",
                 i == HGV_U_BANK ? "bank" : "lift-control", rc->peak_rate[i] * (deg ? 180.0 / M_PI : 1.0),
                 deg ? "deg/s" : "1/s", rate[i] * (deg ? 180.0 / M_PI : 1.0), deg ? "deg/s" : "1/s",
                 100.0 * rc->rate_violation, 100.0 * p->recheck_path_tolerance);
        return;
    }
    if (rc->zone_violation > p->recheck_path_tolerance && rc->zone_violation >= rc->max_path_violation) {
        int z = 0;
        for (int j = 1; j < rc->nzones; j++)
            if (rc->zone_clearance[j] / p->zones[j].radius < rc->zone_clearance[z] / p->zones[z].radius) z = j;
        snprintf(buf, size,
                 "the re-flown track enters zone %s at t = %.3f s, %.4g km inside its edge (%.3g%% of its radius; "
                 "tolerance %.3g%%)",
                 p->zones[z].name, rc->zone_clearance_time[z], -rc->zone_clearance[z] / 1e3,
                 100.0 * rc->zone_violation, 100.0 * p->recheck_path_tolerance);
        return;
    }
    int q = 0;
    for (int j = 1; j < HGV_NP; j++)
        if (rc->path_violation[j] > rc->path_violation[q]) q = j;
    snprintf(
        buf, size,
        "the re-flown %s reaches %.4g %s at t = %.3f s, above its limit %.4g %s by %.3g%% (tolerance %.3g%%)",
        names[q], rc->path_worst[q] / div[q], units[q], rc->path_worst_time[q], rc->path_limit[q] / div[q], units[q],
        100.0 * rc->path_violation[q], 100.0 * p->recheck_path_tolerance);
}
