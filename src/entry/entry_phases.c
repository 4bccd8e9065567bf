/* Waypoints and phases (problems/README.md, "Waypoints and phases"): a
 * problem with W waypoints is flown as W + 1 legs, the phases of one
 * transcription (colloc.h "Phases"). Leg k < W ends over waypoint k:
 * |p(xf) - w_k|^2 <= (2 sin(rho_k / 2))^2 with p, w unit vectors and
 * rho_k = capture_radius / R, i.e. cos(central angle) >= cos(rho_k),
 * smooth and without acos (the chord form is the same inequality,
 * |p - w|^2 = 2 - 2 cos, free of its cancellation); its altitude bounds
 * are the leg's final-state bounds. The last leg ends at [final] and
 * carries the total time bound final_time_min .. final_time_max. */
#include "entry/entry_phases.h"
#include "entry/track_frame.h"
#include "hgvopt/jet_ops.h"
#include "base/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Waypoint end-point constraint of leg k: the chord^2 to waypoint k. One
 * function per k (below): every leg's ctx is the hgv_entry its dynamics need. */
static int waypoint_end(const double *w, const hgv_jet *xf, hgv_jet *out)
{
    hgv_jet cl = hgv_jet_cos(xf[HGV_X_PHI]);
    hgv_jet p[3] = {hgv_jet_mul(cl, hgv_jet_cos(xf[HGV_X_THETA])), hgv_jet_mul(cl, hgv_jet_sin(xf[HGV_X_THETA])),
                    hgv_jet_sin(xf[HGV_X_PHI])};
    out[0] = hgv_jet_sq(hgv_jet_addc(p[0], -w[0]));
    for (int i = 1; i < 3; i++)
        out[0] = hgv_jet_add(out[0], hgv_jet_sq(hgv_jet_addc(p[i], -w[i])));
    return 0;
}

#define WP_END(k) \
    static int waypoint_end_##k(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out) \
    { \
        (void)tf; \
        return waypoint_end(((const hgv_entry *)ctx)->leg[k].w, xf, out); \
    }
WP_END(0)
WP_END(1)
WP_END(2)
WP_END(3)
WP_END(4)
WP_END(5)
WP_END(6)
WP_END(7)
static const hgv_ocp_endpoint_fn waypoint_ends[HGV_MAX_WAYPOINTS] = {
    waypoint_end_0, waypoint_end_1, waypoint_end_2, waypoint_end_3,
    waypoint_end_4, waypoint_end_5, waypoint_end_6, waypoint_end_7};
_Static_assert(HGV_MAX_WAYPOINTS == 8, "one waypoint_end_k per waypoint");

/* Total time of the last leg (its tf is the elapsed time). */
static int total_time_end(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out)
{
    (void)ctx;
    (void)xf;
    out[0] = tf;
    return 0;
}

hgv_status hgv_entry_create_legs(const hgv_problem *p, int intervals, hgv_method method, hgv_entry *e,
                                 hgv_ocp *base, hgv_colloc **c, hgv_error *err)
{
    int K = hgv_problem_nlegs(p), W = p->nwaypoints;
    double R = p->model.planet.radius, pts[HGV_MAX_PHASES + 1][3], len[HGV_MAX_PHASES];
    static const char *pn[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    hgv_track_leg_points(p, pts, len);
    e->nlegs = K;
    /* path functions: the setup's (the [limits] ones first, any others after them untouched);
     * a leg overrides the upper bound of a limit's function, so a [phase] limit needs the
     * same quantity limited in [limits] (problems/README.md) */
    double lim[HGV_MAX_PHASES][HGV_NP];
    for (int k = 0; k < K; k++)
        for (int q = 0; q < HGV_NP; q++) {
            double l = hgv_problem_leg_limit(p, k, q);
            lim[k][q] = l;
            if (isfinite(l) && !isfinite(p->limit[q]))
                return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_entry_solve", p->file, p->phases[k].line, "phase",
                                        "[phase %s] limits %s, which [limits] does not: set it there too (a "
                                        "loose value), and lower it here",
                                        p->phases[k].name, pn[q]);
        }
    hgv_ocp *ocp = hgv_malloc(sizeof *ocp * (size_t)K);
    if (!ocp) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for %d legs", K);
    int nk[HGV_MAX_PHASES], fixed = 0;
    double free_len = 0.0;
    for (int k = 0; k < K; k++) {
        if (k < p->nphases && p->phases[k].intervals > 0) fixed += p->phases[k].intervals;
        else free_len += len[k];
    }
    for (int k = 0; k < K; k++) {
        hgv_ocp *o = &ocp[k];
        *o = *base;
        for (int j = 0; j < e->npath; j++)
            o->path_hi[j] = lim[k][e->path_quantity[j]];
        if (k > 0)
            for (int i = 0; i < e->nx; i++)
                o->x0_lo[i] = o->x_lo[i], o->x0_hi[i] = o->x_hi[i];
        const hgv_phase *ph = k < p->nphases ? &p->phases[k] : NULL;
        o->tf_lo = ph && !isnan(ph->duration_min) ? ph->duration_min : 0.0;
        o->tf_hi = ph && !isnan(ph->duration_max) ? ph->duration_max : p->final_time.hi;
        if (k < K - 1) {
            for (int i = 0; i < e->nx; i++)
                o->xf_lo[i] = o->x_lo[i], o->xf_hi[i] = o->x_hi[i];
            if (k < W) {
                const hgv_waypoint *w = &p->waypoints[k];
                o->xf_lo[HGV_X_H] = fmax(o->x_lo[HGV_X_H], w->altitude_min);
                o->xf_hi[HGV_X_H] = fmin(o->x_hi[HGV_X_H], w->altitude_max);
                memcpy(e->leg[k].w, pts[k + 1], sizeof e->leg[k].w);
                double ch = 2.0 * sin(0.5 * w->capture_radius / R);
                e->leg[k].chord2 = ch * ch;
                o->nend = 1;
                o->endpoint = waypoint_ends[k];
                o->end_lo[0] = -INFINITY;
                o->end_hi[0] = ch * ch;
                o->end_scale[0] = ch * ch;
                snprintf(o->end_name[0], HGV_OCP_NAME_LEN, "waypoint %.14s", w->name);
            }
        } else {
            o->nend = 1;
            o->endpoint = total_time_end;
            o->end_lo[0] = p->final_time.lo;
            o->end_hi[0] = p->final_time.hi;
            o->end_scale[0] = o->t_scale;
            snprintf(o->end_name[0], HGV_OCP_NAME_LEN, "final time");
        }
        if (ph && ph->intervals > 0)
            nk[k] = ph->intervals;
        else {
            int n = (int)lround((intervals - fixed) * (free_len > 0.0 ? len[k] / free_len : 1.0 / K));
            nk[k] = n < 4 ? 4 : n;
        }
    }
    hgv_status st = HGV_OK;
    for (int k = 0; k < K && st == HGV_OK; k++)
        st = hgv_ocp_check(&ocp[k], err);
    if (st == HGV_OK) st = hgv_colloc_create_phases(K, ocp, method, nk, NULL, c, err);
    hgv_free(ocp);
    return st;
}

static double bound_value(hgv_bound b, double dflt)
{
    if (isfinite(b.lo) && isfinite(b.hi)) return 0.5 * (b.lo + b.hi);
    if (isfinite(b.lo)) return b.lo;
    if (isfinite(b.hi)) return b.hi;
    return dflt;
}

#define GUESS_ROWS 40 /* per leg */

hgv_status hgv_entry_guess_legs(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c, hgv_error *err)
{
    int K = e->nlegs, nx = e->nx, n = K * (GUESS_ROWS - 1) + 1;
    double pts[HGV_MAX_PHASES + 1][3], len[HGV_MAX_PHASES], total = 0.0, t_end[HGV_MAX_PHASES];
    hgv_track_leg_points(p, pts, len);
    for (int k = 0; k < K; k++)
        total += len[k];
    double tf = fmin(fmax(p->time_guess, p->final_time.lo), p->final_time.hi);
    double *t = hgv_malloc(sizeof(double) * (size_t)n * (1 + (size_t)nx + HGV_NU));
    if (!t) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the guess");
    double *x = t + n, *u = x + (size_t)n * nx;
    double h0 = p->x0[HGV_X_H], hf = bound_value(p->xf[HGV_X_H], h0), v0 = p->x0[HGV_X_V];
    double vf = bound_value(p->xf[HGV_X_V], v0), g0 = p->x0[HGV_X_GAMMA], gf = bound_value(p->xf[HGV_X_GAMMA], 0.0);
    double lift = hgv_entry_guess_lift(p), bank = fmin(fmax(0.0, p->bank_min), p->bank_max), done = 0.0;
    int row = 0;
    for (int k = 0; k < K; k++) {
        const double *a = pts[k], *b = pts[k + 1];
        double ang = hgv_track_angle(a, b);
        for (int j = k ? 1 : 0; j < GUESS_ROWS; j++, row++) {
            double s = (double)j / (GUESS_ROWS - 1), f = total > 0.0 ? (done + s * len[k]) / total : 0.0;
            double q[3], d[3]; /* slerp point and its direction of motion */
            double sa = sin(ang), wa = sa > 1e-12 ? sin((1 - s) * ang) / sa : 1 - s, wb = sa > 1e-12 ? sin(s * ang) / sa : s;
            double da = sa > 1e-12 ? -cos((1 - s) * ang) : -1, db = sa > 1e-12 ? cos(s * ang) : 1;
            for (int i = 0; i < 3; i++)
                q[i] = wa * a[i] + wb * b[i], d[i] = da * a[i] + db * b[i];
            double *xr = x + (size_t)row * nx;
            double lat = asin(fmax(-1.0, fmin(1.0, q[2]))), lon = atan2(q[1], q[0]);
            double prev = row ? xr[HGV_X_THETA - nx] : p->x0[HGV_X_THETA];
            while (lon - prev > M_PI) lon -= 2 * M_PI;
            while (lon - prev < -M_PI) lon += 2 * M_PI;
            double east[3] = {-sin(lon), cos(lon), 0.0};
            double north[3] = {-sin(lat) * cos(lon), -sin(lat) * sin(lon), cos(lat)};
            t[row] = f * tf;
            xr[HGV_X_H] = h0 + f * (hf - h0);
            xr[HGV_X_THETA] = lon;
            xr[HGV_X_PHI] = lat;
            xr[HGV_X_V] = v0 + f * (vf - v0);
            xr[HGV_X_GAMMA] = g0 + f * (gf - g0);
            xr[HGV_X_PSI] = row ? atan2(d[0] * north[0] + d[1] * north[1] + d[2] * north[2],
                                        d[0] * east[0] + d[1] * east[1] + d[2] * east[2])
                                : p->x0[HGV_X_PSI];
            double uc[HGV_NU] = {lift, bank};
            for (int i = 0; i < HGV_NU; i++) {
                int cs = e->control_state[i];
                if (cs >= 0) {
                    xr[cs] = (row == 0 && isfinite(p->u0[i])) ? p->u0[i] : uc[i];
                    u[(size_t)row * HGV_NU + i] = 0.0;
                } else {
                    u[(size_t)row * HGV_NU + i] = uc[i];
                }
            }
        }
        done += len[k];
        t_end[k] = total > 0.0 ? done / total * tf : tf * (k + 1) / K;
    }
    if (p->nzones > 0) { /* bent around the zones, leg by leg (entry.h, "Keep-out zones") */
        hgv_entry_guess_bend(p, -1, INFINITY, n, x, nx);
        for (int k = 0; k < K; k++)
            hgv_entry_guess_bend(p, k, len[k], GUESS_ROWS, x + (size_t)k * (GUESS_ROWS - 1) * nx, nx);
        hgv_entry_guess_headings(n, x, nx);
    }
    /* heading continuity (unwrap) */
    for (int r = 1; r < n; r++) {
        double *ps = &x[(size_t)r * nx + HGV_X_PSI], pv = x[(size_t)(r - 1) * nx + HGV_X_PSI];
        while (*ps - pv > M_PI) *ps -= 2 * M_PI;
        while (*ps - pv < -M_PI) *ps += 2 * M_PI;
    }
    hgv_status st = hgv_colloc_set_guess_times(c, t_end, n, t, x, u, err);
    hgv_free(t);
    return st;
}

/* ---- misses ------------------------------------------------------------------ */

/* The recheck's path limits per leg ([phase] overrides): each re-flown
 * step against the limit of the leg it lies in (by the optimiser's leg
 * times). Replaces the recheck's violations, where each is largest (its
 * value, time and limit) and its verdict. */
static void legs_path_check(const hgv_problem *p, hgv_entry_solution *s, const hgv_trajectory *tr)
{
    hgv_recheck *rc = &s->recheck;
    int K = s->r.nphases > 0 ? s->r.nphases : 1;
    double v[HGV_NP] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0, k = 0; i < tr->n; i++) {
        while (k + 1 < K && tr->s[i].t > s->r.phase_t[k + 1])
            k++;
        for (int q = 0; q < HGV_NP; q++) {
            double l = hgv_problem_leg_limit(p, k, q), e = tr->s[i].path[q] / l - 1.0;
            if (!(isfinite(l) && l > 0.0) || !(e > v[q])) continue;
            v[q] = e;
            rc->path_limit[q] = l, rc->path_worst[q] = tr->s[i].path[q], rc->path_worst_time[q] = tr->s[i].t;
        }
    }
    rc->max_path_violation = 0.0;
    for (int q = 0; q < HGV_NP; q++) {
        rc->path_violation[q] = fmax(v[q], 0.0);
        rc->max_path_violation = fmax(rc->max_path_violation, rc->path_violation[q]);
    }
    rc->passed = rc->relative_error <= p->recheck_tolerance && rc->max_path_violation <= p->recheck_path_tolerance &&
                 rc->rate_violation <= p->recheck_path_tolerance;
}

hgv_status hgv_entry_waypoint_recheck(const hgv_problem *p, hgv_entry_solution *s, int fly, hgv_error *err)
{
    int W = p->nwaypoints;
    double R = p->model.planet.radius;
    s->nwaypoints = W;
    if ((!W && !p->nphases) || s->r.npoints < 2) return HGV_OK;
    for (int k = 0; k < W; k++) {
        double w[3], q[3];
        const double *xb = s->r.x + (size_t)s->r.phase_point[k + 1] * s->r.nx;
        hgv_track_unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, w);
        hgv_track_unit_vector(xb[HGV_X_PHI], xb[HGV_X_THETA], q);
        s->waypoint_time[k] = s->r.phase_t[k + 1];
        s->waypoint_miss[k] = R * hgv_track_angle(q, w);
        s->waypoint_flown_miss[k] = s->waypoint_flown_time[k] = NAN;
    }
    if (!fly) return HGV_OK;
    hgv_recheck rc;
    hgv_trajectory tr = {0, 0, NULL};
    hgv_status st = hgv_recheck_run(p, &s->r, &rc, &tr, err);
    if (st != HGV_OK) {
        hgv_trajectory_free(&tr);
        return st;
    }
    legs_path_check(p, s, &tr);
    int worst = -1;
    double worst_excess = 0.0;
    for (int k = 0; k < W; k++) {
        double w[3], best = INFINITY, bt = NAN, a[3], b[3], fr;
        hgv_track_unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, w);
        for (int i = 0; i + 1 < tr.n; i++) {
            hgv_track_unit_vector(tr.s[i].x[HGV_X_PHI], tr.s[i].x[HGV_X_THETA], a);
            hgv_track_unit_vector(tr.s[i + 1].x[HGV_X_PHI], tr.s[i + 1].x[HGV_X_THETA], b);
            double ang = hgv_track_segment_angle(a, b, w, &fr);
            if (ang < best) best = ang, bt = tr.s[i].t + fr * (tr.s[i + 1].t - tr.s[i].t);
        }
        s->waypoint_flown_miss[k] = R * best;
        s->waypoint_flown_time[k] = bt;
        double allowed = p->waypoints[k].capture_radius * (1.0 + p->recheck_path_tolerance) + HGV_WAYPOINT_ALLOWANCE;
        double excess = R * best - allowed;
        if (excess > worst_excess) worst_excess = excess, worst = k;
    }
    hgv_trajectory_free(&tr);
    if (worst < 0) return HGV_OK;
    const hgv_waypoint *wp = &p->waypoints[worst];
    hgv_entry_diagnosis *d = &s->diagnosis;
    d->stage = HGV_DIAG_RECHECK;
    snprintf(d->constraint, sizeof d->constraint, "waypoint %.40s", wp->name);
    d->time = s->waypoint_flown_time[worst];
    d->value = s->waypoint_flown_miss[worst];
    d->limit = d->value - worst_excess;
    d->excess = worst_excess;
    snprintf(d->unit, sizeof d->unit, "m");
    snprintf(d->message, sizeof d->message,
             "the re-flown track passes waypoint %s at %.3f km (t = %.3f s), beyond its capture radius %.3f km "
             "x (1 + %.3g) + %.0f m by %.1f m",
             wp->name, d->value / 1e3, d->time, wp->capture_radius / 1e3, p->recheck_path_tolerance,
             HGV_WAYPOINT_ALLOWANCE, worst_excess);
    s->recheck.passed = 0;
    return hgv_error_set(err, HGV_ERR_RECHECK, "hgv_entry_solve", "%s", d->message);
}
