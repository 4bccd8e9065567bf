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
#include "hgvopt/jet_ops.h"
#include "base/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void unit_vector(double lat, double lon, double v[3])
{
    v[0] = cos(lat) * cos(lon);
    v[1] = cos(lat) * sin(lon);
    v[2] = sin(lat);
}

static double angle_between(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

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

/* Leg end points: the start, the waypoints, the final point ([final]
 * latitude / longitude when both fixed, else one more mean leg length on
 * along the last leg's great circle). pts[nlegs + 1][3]. */
static void leg_points(const hgv_problem *p, double pts[][3], double *len)
{
    int W = p->nwaypoints, K = hgv_problem_nlegs(p);
    unit_vector(p->x0[HGV_X_PHI], p->x0[HGV_X_THETA], pts[0]);
    for (int k = 0; k < W; k++)
        unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, pts[k + 1]);
    const hgv_bound *la = &p->xf[HGV_X_PHI], *lo = &p->xf[HGV_X_THETA];
    double total = 0.0;
    for (int k = 0; k < W; k++)
        total += len[k] = angle_between(pts[k], pts[k + 1]);
    if (W < K - 1 || !(la->lo == la->hi && lo->lo == lo->hi)) { /* extra legs / free end: continue on */
        double mean = W ? total / W : 0.5 * (p->x0[HGV_X_V]) * p->time_guess / p->model.planet.radius / K;
        for (int k = W; k < K; k++) {
            const double *a = pts[k];
            double d[3]; /* direction: along the previous leg, or the initial heading */
            if (k > 0) {
                const double *b = pts[k - 1];
                double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
                for (int i = 0; i < 3; i++)
                    d[i] = a[i] * dot - b[i];
            } else {
                double th = p->x0[HGV_X_THETA], ph = p->x0[HGV_X_PHI], psi = p->x0[HGV_X_PSI];
                double east[3] = {-sin(th), cos(th), 0.0}, north[3] = {-sin(ph) * cos(th), -sin(ph) * sin(th), cos(ph)};
                for (int i = 0; i < 3; i++)
                    d[i] = cos(psi) * east[i] + sin(psi) * north[i];
            }
            double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int i = 0; i < 3; i++)
                pts[k + 1][i] = cos(mean) * a[i] + sin(mean) * d[i] / (n > 0.0 ? n : 1.0);
            len[k] = mean;
        }
    } else {
        unit_vector(la->lo, lo->lo, pts[K]);
        len[K - 1] = angle_between(pts[K - 1], pts[K]);
    }
}

hgv_status hgv_entry_create_legs(const hgv_problem *p, int intervals, hgv_method method, hgv_entry *e,
                                 hgv_ocp *base, hgv_colloc **c, hgv_error *err)
{
    int K = hgv_problem_nlegs(p), W = p->nwaypoints;
    double R = p->model.planet.radius, pts[HGV_MAX_PHASES + 1][3], len[HGV_MAX_PHASES];
    static const char *pn[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    leg_points(p, pts, len);
    e->nlegs = K;
    /* path functions: the setup's (the [limits] ones first, any others after them untouched);
     * a leg overrides the upper bound of a limit's function, so a [phase] limit needs the
     * same quantity limited in [limits] (problems/README.md) */
    double lim[HGV_MAX_PHASES][HGV_NP];
    for (int k = 0; k < K; k++)
        for (int q = 0; q < HGV_NP; q++) {
            double l = k < p->nphases && !isnan(p->phases[k].limit[q]) ? p->phases[k].limit[q] : p->limit[q];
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
    leg_points(p, pts, len);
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
        double ang = angle_between(a, b);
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

/* Closest approach to unit vector w of the segment a..b (unit vectors),
 * as a central angle, and the fraction along it. */
static double segment_angle(const double a[3], const double b[3], const double w[3], double *frac)
{
    double d[3], dd = 0.0, wd = 0.0;
    for (int i = 0; i < 3; i++)
        d[i] = b[i] - a[i], dd += d[i] * d[i], wd += (w[i] - a[i]) * d[i];
    double s = dd > 0.0 ? fmin(fmax(wd / dd, 0.0), 1.0) : 0.0, q[3];
    for (int i = 0; i < 3; i++)
        q[i] = a[i] + s * d[i];
    *frac = s;
    return angle_between(q, w);
}

/* ---- zone frames ---------------------------------------------------------- */

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

void hgv_entry_zone_frame(const hgv_problem *p, int z, hgv_zone_frame *f)
{
    f->leg = -1;
    if (p->nwaypoints == 0) {
        double t0 = p->x0[HGV_X_THETA], f0 = p->x0[HGV_X_PHI], psi = p->x0[HGV_X_PSI];
        double east[3] = {-sin(t0), cos(t0), 0.0}, north[3] = {-sin(f0) * cos(t0), -sin(f0) * sin(t0), cos(f0)};
        unit_vector(f0, t0, f->p0);
        for (int i = 0; i < 3; i++)
            f->e0[i] = cos(psi) * east[i] + sin(psi) * north[i];
    } else {
        double pts[HGV_MAX_PHASES + 1][3], len[HGV_MAX_PHASES], w[3], best = INFINITY, fr;
        int K = hgv_problem_nlegs(p);
        leg_points(p, pts, len);
        unit_vector(p->zones[z].latitude, p->zones[z].longitude, w);
        for (int k = 0; k < K; k++) {
            double a = segment_angle(pts[k], pts[k + 1], w, &fr);
            if (a < best) best = a, f->leg = k;
        }
        const double *a = pts[f->leg], *b = pts[f->leg + 1];
        double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], n = 0.0;
        for (int i = 0; i < 3; i++)
            f->p0[i] = a[i], f->e0[i] = b[i] - ab * a[i], n += f->e0[i] * f->e0[i];
        for (int i = 0; i < 3; i++)
            f->e0[i] /= n > 0.0 ? sqrt(n) : 1.0;
    }
    cross3(f->p0, f->e0, f->n0);
}

void hgv_zone_frame_coords(const hgv_zone_frame *f, double theta, double phi, double *s, double *c)
{
    double q[3], along = 0.0, radial = 0.0, normal = 0.0;
    unit_vector(phi, theta, q);
    for (int i = 0; i < 3; i++)
        along += q[i] * f->e0[i], radial += q[i] * f->p0[i], normal += q[i] * f->n0[i];
    *s = atan2(along, radial);
    *c = asin(fmin(fmax(normal, -1.0), 1.0));
}

void hgv_zone_frame_point(const hgv_zone_frame *f, double s, double c, double theta_ref, double *theta,
                          double *phi)
{
    double q[3];
    for (int i = 0; i < 3; i++)
        q[i] = cos(c) * (cos(s) * f->p0[i] + sin(s) * f->e0[i]) + sin(c) * f->n0[i];
    *phi = asin(fmin(fmax(q[2], -1.0), 1.0));
    *theta = atan2(q[1], q[0]);
    while (*theta - theta_ref > M_PI)
        *theta -= 2.0 * M_PI;
    while (*theta - theta_ref < -M_PI)
        *theta += 2.0 * M_PI;
}

/* The recheck's path limits per leg ([phase] overrides): each re-flown
 * step against the limit of the leg it lies in (by the optimiser's leg
 * times). Replaces the recheck's peaks' violations and its verdict. */
static void legs_path_check(const hgv_problem *p, hgv_entry_solution *s, const hgv_trajectory *tr)
{
    hgv_recheck *rc = &s->recheck;
    int K = s->r.nphases > 0 ? s->r.nphases : 1;
    double v[HGV_NP] = {0.0, 0.0, 0.0};
    for (int i = 0, k = 0; i < tr->n; i++) {
        while (k + 1 < K && tr->s[i].t > s->r.phase_t[k + 1])
            k++;
        for (int q = 0; q < HGV_NP; q++) {
            double l = k < p->nphases && !isnan(p->phases[k].limit[q]) ? p->phases[k].limit[q] : p->limit[q];
            if (isfinite(l) && l > 0.0) v[q] = fmax(v[q], tr->s[i].path[q] / l - 1.0);
        }
    }
    rc->max_path_violation = 0.0;
    for (int q = 0; q < HGV_NP; q++) {
        rc->path_violation[q] = v[q];
        rc->max_path_violation = fmax(rc->max_path_violation, v[q]);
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
        unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, w);
        unit_vector(xb[HGV_X_PHI], xb[HGV_X_THETA], q);
        s->waypoint_time[k] = s->r.phase_t[k + 1];
        s->waypoint_miss[k] = R * angle_between(q, w);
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
        unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, w);
        for (int i = 0; i + 1 < tr.n; i++) {
            unit_vector(tr.s[i].x[HGV_X_PHI], tr.s[i].x[HGV_X_THETA], a);
            unit_vector(tr.s[i + 1].x[HGV_X_PHI], tr.s[i + 1].x[HGV_X_THETA], b);
            double ang = segment_angle(a, b, w, &fr);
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
