/* Initial guesses for the re-entry OCP (entry.h): a straight line between
 * the boundary conditions, or a heuristic-law flight interpolated onto the
 * collocation points. */
#include "hgvopt/entry.h"
#include "entry/entry_phases.h"
#include "base/alloc.h"
#include "hgvopt/laws.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LD_SCAN 1441 /* lift-control samples of the max-L/D scan */

static double clip(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* The lift control of largest L/D in [lift_min, lift_max], found by a scan
 * of the aero model (any model, including the Shuttle's alpha polynomials;
 * a table at the start's Mach number).
 * Constant L/D has no best C_L: take the middle of the bounds. */
static double best_lift_control(const hgv_problem *p)
{
    const hgv_aero *a = &p->model.vehicle.aero;
    double lo = p->lift_min, hi = p->lift_max, best = 0.5 * (lo + hi), best_ld = -INFINITY;
    if (a->kind == HGV_AERO_CONSTANT_LD) return best;
    hgv_jet mach = hgv_jet_const(hgv_model_mach(&p->model, p->x0[HGV_X_H], p->x0[HGV_X_V])); /* at the start */
    for (int i = 0; i < LD_SCAN; i++) {
        double u = lo + (hi - lo) * i / (LD_SCAN - 1);
        hgv_jet cl, cd;
        hgv_aero_coefficients(a, hgv_jet_const(u), mach, &cl, &cd);
        if (cl.v > 0.0 && cd.v > 0.0 && cl.v / cd.v > best_ld) {
            best_ld = cl.v / cd.v;
            best = u;
        }
    }
    return best;
}

/* Final value of a [final] condition: fixed value, midpoint of finite
 * bounds, the one finite bound, or `dflt` when free. */
static double final_value(hgv_bound b, double dflt)
{
    if (isfinite(b.lo) && isfinite(b.hi)) return 0.5 * (b.lo + b.hi);
    if (isfinite(b.lo)) return b.lo;
    if (isfinite(b.hi)) return b.hi;
    return dflt;
}


/* ---- the track around keep-out zones ---------------------------------------- */

/* The side of zone zn, its centre at cross-track angle cz in its frame:
 * its pass, or for auto the side of the smaller bend. */
static hgv_zone_pass pass_side(const hgv_zone *zn, double cz)
{
    if (zn->pass != HGV_PASS_AUTO) return zn->pass;
    return cz >= 0.0 ? HGV_PASS_RIGHT : HGV_PASS_LEFT;
}

hgv_zone_pass hgv_entry_guess_side(const hgv_problem *p, int z)
{
    const hgv_zone *zn = &p->zones[z];
    if (zn->pass != HGV_PASS_AUTO) return zn->pass;
    hgv_zone_frame f;
    double sz, cz;
    hgv_entry_zone_frame(p, z, &f);
    hgv_zone_frame_coords(&f, zn->longitude, zn->latitude, &sz, &cz);
    return pass_side(zn, cz);
}

/* One zone's bend in its frame: its centre's along- and cross-track
 * angles, the half-width held at HGV_ENTRY_GUESS_MARGIN radii, the taper
 * either side (never past the start nor past s_end), and its side. */
typedef struct {
    double sz, cz, core, taper;
    int left;
} zone_bend;

/* Cross-track offset [rad] of the guess at along-track angle s: for each
 * zone, the offset that clears it by HGV_ENTRY_GUESS_MARGIN radii on its
 * side, held over the zone's along-track extent (at that margin) and faded
 * out by a cosine over the taper; the largest leftward and the largest
 * rightward offsets add. */
static double bend(const zone_bend *zb, int nb, double s)
{
    double left = 0.0, right = 0.0;
    for (int j = 0; j < nb; j++) {
        const zone_bend *b = &zb[j];
        double a = fabs(s - b->sz), core = b->core, taper = b->taper;
        double w = a <= core ? 1.0 : a >= core + taper ? 0.0 : 0.5 * (1.0 + cos(M_PI * (a - core) / taper));
        if (b->left)
            left = fmax(left, w * fmax(0.0, b->cz + core));
        else
            right = fmin(right, w * fmin(0.0, b->cz - core));
    }
    return left + right;
}

void hgv_entry_guess_bend(const hgv_problem *p, int leg, double s_end, int n, double *x, int nx)
{
    zone_bend zb[HGV_MAX_ZONES];
    int nb = 0;
    hgv_zone_frame f, fz;
    double R = p->model.planet.radius;
    for (int z = 0; z < p->nzones; z++) {
        hgv_entry_zone_frame(p, z, &fz);
        if (fz.leg != leg) continue;
        const hgv_zone *zn = &p->zones[z];
        zone_bend *b = &zb[nb++];
        double rho = (zn->radius + zn->margin) / R;
        f = fz; /* every zone of the leg has the leg's frame */
        hgv_zone_frame_coords(&f, zn->longitude, zn->latitude, &b->sz, &b->cz);
        b->core = HGV_ENTRY_GUESS_MARGIN * rho;
        b->taper = HGV_ENTRY_GUESS_TAPER * rho;
        if (b->sz - b->core - b->taper < 0.0) b->taper = fmax(b->sz - b->core, 0.0);
        if (b->sz + b->core + b->taper > s_end) b->taper = fmax(s_end - b->sz - b->core, 0.0);
        b->left = pass_side(zn, b->cz) == HGV_PASS_LEFT;
    }
    if (!nb) return;
    int last = isfinite(s_end) ? n - 1 : n;
    for (int k = 1; k < last; k++) {
        double *xk = x + (size_t)k * nx, sk, ck;
        hgv_zone_frame_coords(&f, xk[HGV_X_THETA], xk[HGV_X_PHI], &sk, &ck);
        hgv_zone_frame_point(&f, sk, ck + bend(zb, nb, sk), xk[HGV_X_THETA], &xk[HGV_X_THETA], &xk[HGV_X_PHI]);
    }
}

void hgv_entry_guess_headings(int n, double *x, int nx)
{
    for (int k = 1; k < n; k++) {
        const double *a = x + (size_t)(k - 1) * nx, *b = x + (size_t)(k + 1 < n ? k + 1 : k) * nx;
        double dth = b[HGV_X_THETA] - a[HGV_X_THETA], dph = b[HGV_X_PHI] - a[HGV_X_PHI];
        double phi = x[(size_t)k * nx + HGV_X_PHI];
        if (dth == 0.0 && dph == 0.0) continue;
        double psi = atan2(dph, dth * cos(phi)), prev = x[(size_t)(k - 1) * nx + HGV_X_PSI];
        while (psi - prev > M_PI)
            psi -= 2.0 * M_PI;
        while (psi - prev < -M_PI)
            psi += 2.0 * M_PI;
        x[(size_t)k * nx + HGV_X_PSI] = psi;
    }
}

/* The straight line's ends x0[HGV_NX], xf[HGV_NX] and its final time:
 * the final bounds' values, a free position the point 0.5 (V0 + Vf) tf
 * along the initial great circle. */
static double line_ends(const hgv_problem *p, double *x0, double *xf)
{
    for (int i = 0; i < HGV_NX; i++)
        x0[i] = p->x0[i];
    for (int i = 0; i < HGV_NX; i++)
        xf[i] = final_value(p->xf[i], x0[i]);
    double tf = clip(p->time_guess, p->final_time.lo, p->final_time.hi);
    double delta = 0.5 * (x0[HGV_X_V] + xf[HGV_X_V]) * tf / p->model.planet.radius, th, ph;
    hgv_zone_frame f0;
    hgv_track_frame(x0[HGV_X_THETA], x0[HGV_X_PHI], x0[HGV_X_PSI], &f0);
    hgv_zone_frame_point(&f0, delta, 0.0, x0[HGV_X_THETA], &th, &ph);
    xf[HGV_X_THETA] = final_value(p->xf[HGV_X_THETA], th);
    xf[HGV_X_PHI] = final_value(p->xf[HGV_X_PHI], ph);
    return tf;
}

hgv_status hgv_entry_guess_track(const hgv_problem *p, const hgv_entry *e, int n, double *tau, double *x,
                                 double *u, double *tf, hgv_error *err)
{
    double x0[HGV_NX], xf[HGV_NX];
    if (n < 2) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "need 2 rows or more, got %d", n);
    *tf = line_ends(p, x0, xf);
    double lift = best_lift_control(p), bank = clip(0.0, p->bank_min, p->bank_max);
    for (int k = 0; k < n; k++) {
        double t = (double)k / (n - 1), *xk = x + (size_t)k * HGV_NX;
        tau[k] = t;
        for (int i = 0; i < HGV_NX; i++)
            xk[i] = x0[i] + t * (xf[i] - x0[i]);
        u[(size_t)k * HGV_NU + HGV_U_LIFT] = lift;
        u[(size_t)k * HGV_NU + HGV_U_BANK] = bank;
    }
    hgv_entry_guess_bend(p, -1, INFINITY, n, x, HGV_NX);
    /* the heading along the bent track, unless the final heading is bounded (then the line's) */
    if (!(isfinite(p->xf[HGV_X_PSI].lo) || isfinite(p->xf[HGV_X_PSI].hi))) hgv_entry_guess_headings(n, x, HGV_NX);
    (void)e;
    return HGV_OK;
}

#define TRACK_ROWS 401 /* rows of the bent guess, interpolated onto the collocation points */

hgv_status hgv_entry_guess_straight_line(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                         hgv_error *err)
{
    if (p->nzones > 0) { /* bent around the zones (entry.h) */
        double *tau = hgv_malloc(sizeof(double) * TRACK_ROWS * (1 + HGV_NX + HGV_NU)), tf;
        if (!tau) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for the guess");
        double *x = tau + TRACK_ROWS, *u = x + TRACK_ROWS * HGV_NX;
        hgv_status st = hgv_entry_guess_track(p, e, TRACK_ROWS, tau, x, u, &tf, err);
        if (st == HGV_OK) st = hgv_entry_guess_table(e, c, tf, TRACK_ROWS, tau, x, u, err);
        hgv_free(tau);
        return st;
    }
    double x0[HGV_JET_MAX], xf[HGV_JET_MAX], u[HGV_NU];
    double tf = line_ends(p, x0, xf);
    u[HGV_U_LIFT] = best_lift_control(p);
    u[HGV_U_BANK] = clip(0.0, p->bank_min, p->bank_max);
    for (int i = 0; i < HGV_NU; i++) /* a control state holds the control; its rate is 0 */
        if (e->control_state[i] >= 0) {
            x0[e->control_state[i]] = isfinite(p->u0[i]) ? p->u0[i] : u[i];
            xf[e->control_state[i]] = u[i];
            u[i] = 0.0;
        }
    return hgv_colloc_guess_straight_line(c, tf, x0, xf, u, err);
}

/* ---- law flight ---------------------------------------------------------------- */

/* Simulator options of the guess flight: 3-DOF, the problem's step, the
 * final-time bound as time limit, stopping at the final targets (entry.h). */
static hgv_sim_options guess_options(const hgv_problem *p)
{
    hgv_sim_options o = hgv_problem_sim_options(p);
    o.model = HGV_SIM_3DOF;
    o.record_every = 1;
    o.max_time = p->final_time.hi;
    if (isfinite(p->xf[HGV_X_H].lo)) o.min_altitude = p->xf[HGV_X_H].lo;
    if (isfinite(p->xf[HGV_X_V].lo)) o.min_velocity = p->xf[HGV_X_V].lo;
    return o;
}

hgv_status hgv_entry_guess_table(const hgv_entry *e, hgv_colloc *c, double tf, int npts, const double *tau,
                                 const double *x, const double *u, hgv_error *err)
{
    if (!e->ncontrol_states) return hgv_colloc_set_guess(c, tf, npts, tau, x, u, err);
    /* control states from the controls; their rates by differences, clipped to the rate scale */
    int nx = e->nx;
    double *xa = hgv_malloc(sizeof(double) * (size_t)npts * (size_t)(nx + HGV_NU));
    if (!xa) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for %d guess rows", npts);
    double *ua = xa + (size_t)npts * nx;
    for (int k = 0; k < npts; k++) {
        int a = k > 0 ? k - 1 : 0, b = k + 1 < npts ? k + 1 : k;
        double dt = tf * (tau[b] - tau[a]);
        memcpy(xa + (size_t)k * nx, x + (size_t)k * HGV_NX, sizeof(double) * HGV_NX);
        for (int i = 0; i < HGV_NU; i++) {
            double v = u[(size_t)k * HGV_NU + i];
            int s = e->control_state[i];
            if (s < 0) {
                ua[(size_t)k * HGV_NU + i] = v;
                continue;
            }
            xa[(size_t)k * nx + s] = v;
            double rate = dt > 0.0 ? (u[(size_t)b * HGV_NU + i] - u[(size_t)a * HGV_NU + i]) / dt : 0.0;
            ua[(size_t)k * HGV_NU + i] = clip(rate, -e->rate_ref[i], e->rate_ref[i]);
        }
    }
    hgv_status st = hgv_colloc_set_guess(c, tf, npts, tau, xa, ua, err);
    hgv_free(xa);
    return st;
}

/* The flight as a guess table: tau = t / t_end, strictly increasing. */
static hgv_status table_from_flight(const hgv_trajectory *tr, const hgv_entry *e, hgv_colloc *c,
                                    hgv_error *err)
{
    int n = tr->n, k = 0;
    double t_end = tr->s[n - 1].t;
    double *tau = hgv_malloc(sizeof(double) * (size_t)n * (1 + HGV_NX + HGV_NU));
    if (!tau) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_guess_law", "no memory for %d samples", n);
    double *x = tau + n, *u = x + (size_t)n * HGV_NX;
    for (int i = 0; i < n; i++) {
        double s = tr->s[i].t / t_end;
        if (k > 0 && !(s > tau[k - 1])) continue;
        tau[k] = s;
        memcpy(x + (size_t)k * HGV_NX, tr->s[i].x, sizeof(double) * HGV_NX);
        memcpy(u + (size_t)k * HGV_NU, tr->s[i].u, sizeof(double) * HGV_NU);
        k++;
    }
    hgv_status st = hgv_entry_guess_table(e, c, t_end, k, tau, x, u, err);
    hgv_free(tau);
    return st;
}

hgv_status hgv_entry_guess_law(const hgv_problem *p, const hgv_entry *e, const char *law, hgv_colloc *c,
                                hgv_error *err)
{
    const hgv_law *l = hgv_law_find(law);
    if (!l)
        return hgv_error_set_at(
            err, HGV_ERR_INPUT, __func__, p->file, 0, "solve.guess",
            "'%s' is neither straight-line nor a guidance law (hgvopt simulate --list-laws)", law);
    /* the guess flies in the optimiser's model: 3-DOF */
    hgv_law_context lc = hgv_problem_law_context(p);
    lc.mode = HGV_SIM_3DOF;
    hgv_sim_options o = guess_options(p);
    hgv_trajectory tr = {0, 0, NULL};
    hgv_status st = hgv_sim_run(&p->model, &o, p->x0, l->fn, &lc, &tr, NULL, err);
    if (st == HGV_OK && (tr.n < 2 || !(tr.s[tr.n - 1].t > 0.0)))
        st = hgv_error_set(err, HGV_ERR_INPUT, __func__, "the guess law '%s' does not fly (%d samples)", law,
                           tr.n);
    if (st == HGV_OK) st = table_from_flight(&tr, e, c, err);
    hgv_trajectory_free(&tr);
    return st;
}

hgv_status hgv_entry_guess(const hgv_problem *p, const hgv_entry *e, const char *guess, hgv_colloc *c,
                           hgv_error *err)
{
    if (!guess || !guess[0] || !strcmp(guess, "straight-line"))
        return hgv_entry_guess_straight_line(p, e, c, err);
    if (hgv_entry_guess_is_file(guess)) return hgv_entry_guess_file(p, e, guess, c, err);
    return hgv_entry_guess_law(p, e, guess, c, err);
}

int hgv_entry_guess_known(const char *guess)
{
    return guess && (!strcmp(guess, "straight-line") || hgv_law_find(guess));
}

double hgv_entry_guess_lift(const hgv_problem *p) { return best_lift_control(p); }
