/* Guesses into a transcription, and the control history out of a solution:
 * interpolation of guess tables onto the collocation points, warm starts,
 * and the control as the transcription represents it. */
#include "base/alloc.h"
#include "core/colloc_impl.h"
#include "core/radau.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Segment j of increasing table t[n] with t[j] <= s <= t[j+1] (clamped),
 * and the linear weight of row j + 1 (0 outside the table). */
static int segment(const double *t, int n, double s, double *w)
{
    *w = 0.0;
    if (n < 2 || s <= t[0]) return 0;
    if (s >= t[n - 1]) {
        *w = 1.0;
        return n - 2;
    }
    int lo = 0, hi = n - 1; /* t[lo] <= s < t[hi] */
    while (hi - lo > 1) {
        int m = (lo + hi) / 2;
        if (t[m] <= s) lo = m;
        else hi = m;
    }
    *w = (s - t[lo]) / (t[hi] - t[lo]);
    return lo;
}

/* out[dim] = row j of v (stride dim) blended linearly with row j + 1. */
static void blend(const double *v, int n, int dim, int j, double w, double *out)
{
    for (int i = 0; i < dim; i++) {
        double a = v[j * dim + i], b = n > 1 ? v[(j + 1) * dim + i] : a;
        out[i] = (1.0 - w) * a + w * b;
    }
}

static hgv_status check_table(const hgv_colloc *c, double tf, int npts, const double *tau,
                              const double *x, const double *u, hgv_error *err)
{
    static const char *f = "hgv_colloc_set_guess";
    const hgv_ocp *o = &c->ocp;
    if (npts < 1 || !tau || !x || (o->nu > 0 && !u))
        return hgv_error_set(err, HGV_ERR_INPUT, f, "the guess table is empty or NULL");
    if (!(tf > 0.0) || !isfinite(tf))
        return hgv_error_set(err, HGV_ERR_INPUT, f, "the guessed final time %g s is not positive", tf);
    for (int k = 0; k < npts; k++) {
        if (!isfinite(tau[k]) || (k > 0 && !(tau[k] > tau[k - 1])))
            return hgv_error_set(err, HGV_ERR_INPUT, f, "guess tau[%d] = %g is not increasing", k, tau[k]);
        for (int i = 0; i < o->nx; i++)
            if (!isfinite(x[k * o->nx + i]))
                return hgv_error_set(err, HGV_ERR_INPUT, f, "guess x[%d][%d] is not finite", k, i);
        for (int i = 0; i < o->nu; i++)
            if (!isfinite(u[k * o->nu + i]))
                return hgv_error_set(err, HGV_ERR_INPUT, f, "guess u[%d][%d] is not finite", k, i);
    }
    return HGV_OK;
}

/* Several phases: the table interpolated at the points' times for phase
 * end times T[K + 1] (durations set from T). tab[npts] the table's times. */
static void guess_at_times(hgv_colloc *c, const double *T, int npts, const double *tab, const double *x,
                           const double *u, double *tp)
{
    const hgv_ocp *o = &c->ocp;
    double xv[HGV_JET_MAX], uv[HGV_JET_MAX];
    hgv_colloc_point_times(c, T, tp);
    for (int p = 0; p < c->P; p++) {
        double w;
        int j = segment(tab, npts, tp[p], &w);
        blend(x, npts, o->nx, j, w, xv);
        for (int i = 0; i < o->nx; i++) c->z0[c->xcol[p] + i] = xv[i] / o->x_scale[i];
        if (c->ucol[p] < 0 || o->nu == 0) continue;
        blend(u, npts, o->nu, j, w, uv);
        for (int i = 0; i < o->nu; i++) c->z0[c->ucol[p] + i] = uv[i] / o->u_scale[i];
    }
    for (int k = 0; k < c->K; k++) c->z0[c->ph[k].dcol] = (T[k + 1] - T[k]) / c->pocp[k].t_scale;
    c->warm = 0;
}

hgv_status hgv_colloc_set_guess_times(hgv_colloc *c, const double *t_end, int npts, const double *t,
                                      const double *x, const double *u, hgv_error *err)
{
    static const char *f = "hgv_colloc_set_guess_times";
    if (!t_end || !t || npts < 1)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "the guess table or the phase end times are NULL");
    double T[HGV_COLLOC_MAX_PHASES + 1];
    T[0] = 0.0;
    for (int k = 0; k < c->K; k++) {
        T[k + 1] = t_end[k];
        if (!(T[k + 1] > T[k]) || !isfinite(T[k + 1]))
            return hgv_error_set(err, HGV_ERR_INPUT, f, "guessed phase end times must increase from 0 (phase %d: %g s)",
                                 k, t_end[k]);
    }
    double tf = T[c->K], *tau = hgv_malloc(sizeof(double) * (size_t)(npts + c->P));
    if (!tau) return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory for the guess");
    for (int k = 0; k < npts; k++) tau[k] = t[k] / tf; /* the checks of a tau table */
    hgv_status s = check_table(c, tf, npts, tau, x, u, err);
    if (!s) guess_at_times(c, T, npts, t, x, u, tau + npts);
    hgv_free(tau);
    return s;
}

hgv_status hgv_colloc_set_guess(hgv_colloc *c, double tf, int npts, const double *tau,
                                const double *x, const double *u, hgv_error *err)
{
    hgv_status s = check_table(c, tf, npts, tau, x, u, err);
    if (s) return s;
    if (c->K > 1) { /* the current durations' proportions, scaled to tf */
        double T[HGV_COLLOC_MAX_PHASES + 1], *tab = hgv_malloc(sizeof(double) * (size_t)(npts + c->P));
        if (!tab) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_colloc_set_guess", "no memory for the guess");
        hgv_colloc_phase_times(c, c->z0, T);
        double scale = T[c->K] > 0.0 ? tf / T[c->K] : 0.0;
        for (int k = 1; k <= c->K; k++) T[k] = scale > 0.0 ? T[k] * scale : tf * k / c->K;
        for (int k = 0; k < npts; k++) tab[k] = tau[k] * tf;
        guess_at_times(c, T, npts, tab, x, u, tab + npts);
        hgv_free(tab);
        return HGV_OK;
    }
    const hgv_ocp *o = &c->ocp;
    double xv[HGV_JET_MAX], uv[HGV_JET_MAX];
    for (int p = 0; p < c->P; p++) {
        double w;
        int j = segment(tau, npts, c->tau[p], &w);
        blend(x, npts, o->nx, j, w, xv);
        for (int i = 0; i < o->nx; i++) c->z0[c->xcol[p] + i] = xv[i] / o->x_scale[i];
        if (c->ucol[p] < 0 || o->nu == 0) continue;
        blend(u, npts, o->nu, j, w, uv);
        for (int i = 0; i < o->nu; i++) c->z0[c->ucol[p] + i] = uv[i] / o->u_scale[i];
    }
    c->z0[c->tfcol] = tf / o->t_scale;
    c->warm = 0;
    return HGV_OK;
}

hgv_status hgv_colloc_guess_straight_line(hgv_colloc *c, double tf, const double *x0,
                                          const double *xf, const double *u, hgv_error *err)
{
    const hgv_ocp *o = &c->ocp;
    double tau[2] = {0.0, 1.0}, x[2 * HGV_JET_MAX], uu[2 * HGV_JET_MAX + 1];
    for (int i = 0; i < o->nx; i++) {
        x[i] = x0[i];
        x[o->nx + i] = xf[i];
    }
    for (int i = 0; i < o->nu; i++) uu[i] = uu[o->nu + i] = u[i];
    return hgv_colloc_set_guess(c, tf, 2, tau, x, uu, err);
}

/* Same transcription: sizes, method and every point's tau agree. */
static int same_transcription(const hgv_colloc *c, const hgv_colloc_result *r)
{
    if (!r->z || r->nvars != c->n || r->ncons != c->m || r->method != c->method ||
        r->npoints != c->P || (r->nphases > 1 ? r->nphases : 1) != c->K)
        return 0;
    if (c->K == 1) {
        for (int p = 0; p < c->P; p++)
            if (fabs(r->tau[p] - c->tau[p]) > 1e-14) return 0;
        return 1;
    }
    for (int p = 0; p < c->P; p++) { /* each point's tau within its phase */
        int k = c->owner[p];
        double d = r->phase_t[k + 1] - r->phase_t[k];
        if (r->phase_point[k] != c->ph[k].p0 || !(d > 0.0) ||
            fabs((r->t[p] - r->phase_t[k]) / d - c->tau[p]) > 1e-12)
            return 0;
    }
    return 1;
}

int hgv_colloc_warm_multipliers(const hgv_colloc *c)
{
    return c ? c->warm : 0;
}

hgv_status hgv_colloc_set_guess_result(hgv_colloc *c, const hgv_colloc_result *prev,
                                       int with_multipliers, hgv_error *err)
{
    if (!prev || !prev->tau || prev->nx != c->ocp.nx || prev->nu != c->ocp.nu)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_set_guess_result",
                             "the previous solution is empty or has other state/control sizes");
    if (!same_transcription(c, prev) && c->K > 1 && prev->nphases == c->K)
        return hgv_colloc_set_guess_times(c, prev->phase_t + 1, prev->npoints, prev->t, prev->x, prev->u, err);
    if (!same_transcription(c, prev))
        return hgv_colloc_set_guess(c, prev->tf, prev->npoints, prev->tau, prev->x, prev->u, err);
    /* through physical units when prev's scales are known: the multipliers of
     * the physical problem (lambda F / g_scale, z mult F / z_scale) are the
     * same whatever the scales */
    int conv = prev->z_scale && prev->g_scale && prev->obj_scale > 0.0;
    double F = conv ? prev->obj_scale / c->ocp.obj_scale : 1.0;
    /* each ratio first: exactly 1 where the scales agree, so that the copy is exact there */
    for (int i = 0; i < c->n; i++) c->z0[i] = conv ? prev->z[i] * (prev->z_scale[i] / c->z_scale[i]) : prev->z[i];
    c->warm = with_multipliers && prev->lambda && prev->z_lo_mult && prev->z_hi_mult;
    if (!c->warm) return HGV_OK;
    for (int j = 0; j < c->m; j++)
        c->lam0[j] = conv ? prev->lambda[j] * (F * (c->g_scale[j] / prev->g_scale[j])) : prev->lambda[j];
    for (int i = 0; i < c->n; i++) {
        double s = conv ? F * (c->z_scale[i] / prev->z_scale[i]) : 1.0;
        c->zl0[i] = prev->z_lo_mult[i] * s;
        c->zu0[i] = prev->z_hi_mult[i] * s;
    }
    return HGV_OK;
}

void hgv_colloc_result_free(hgv_colloc_result *r)
{
    if (!r) return;
    void *arrays[] = {r->tau,          r->t,       r->is_node,  r->x,      r->u,
                      r->path,         r->path_mult, r->x_bound_mult, r->u_bound_mult,
                      r->costate,      r->z,       r->lambda,   r->z_lo_mult, r->z_hi_mult,
                      r->z_scale,      r->g_scale, r->interval_point};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) hgv_free(arrays[i]);
    memset(r, 0, sizeof *r);
}

/* Lagrange basis through s = 0, 1/2, 1 (node, midpoint, node): its values
 * at s (integral = 0), or its integrals from 0 to s (integral = 1). */
static void quadratic_weights(double s, int integral, double w[3])
{
    if (integral) {
        w[0] = s * (1.0 + s * (-1.5 + s * (2.0 / 3.0)));
        w[1] = s * s * (2.0 - s * (4.0 / 3.0));
        w[2] = s * s * (-0.5 + s * (2.0 / 3.0));
        return;
    }
    w[0] = 2.0 * (s - 0.5) * (s - 1.0);
    w[1] = -4.0 * s * (s - 1.0);
    w[2] = 2.0 * s * (s - 0.5);
}

int hgv_colloc_result_point(const hgv_colloc_result *r, int k)
{
    return r->interval_point ? r->interval_point[k] : k * hgv_method_points(r->method);
}

int hgv_colloc_result_degree(const hgv_colloc_result *r, int k)
{
    if (!hgv_method_degree(r->method)) return 0;
    return hgv_colloc_result_point(r, k + 1) - hgv_colloc_result_point(r, k);
}

#define POINT(r, k) hgv_colloc_result_point(r, k)

/* Interval of t (clamped to the result): the largest k with t_k <= t.
 * With a cursor, its interval or the next is tried first (a flight moving
 * forward in time), else the search starts from it; the same k either way. */
static int find_interval(const hgv_colloc_result *r, double t, int *cursor, double *sig)
{
    int n = r->intervals, lo = 0, hi = n;
    t = fmin(fmax(t, r->t[0]), r->t[r->npoints - 1]);
    int g = cursor ? *cursor : -1;
    if (g >= 0 && g < n && r->t[POINT(r, g)] <= t) {
        lo = g;
        if (g + 1 < n && r->t[POINT(r, g + 1)] <= t) lo = ++g;
        if (g + 1 == n || t < r->t[POINT(r, g + 1)]) hi = g + 1;
    }
    while (hi - lo > 1) { /* by time, not tau: t = r->t[p] finds p's own interval */
        int m = (lo + hi) / 2;
        if (r->t[POINT(r, m)] <= t) lo = m;
        else hi = m;
    }
    if (cursor) *cursor = lo;
    int pa = POINT(r, lo), pb = POINT(r, lo + 1);
    *sig = (t - r->t[pa]) / (r->t[pb] - r->t[pa]);
    return lo;
}

int hgv_colloc_result_interval(const hgv_colloc_result *r, double t, double *sig)
{
    return find_interval(r, t, NULL, sig);
}

void hgv_colloc_segment_points(const hgv_colloc_result *r, int k, double *s)
{
    int pa = POINT(r, k), np = POINT(r, k + 1) - pa;
    double len = r->tau[pa + np] - r->tau[pa];
    for (int q = 0; q <= np; q++) s[q] = 2.0 * (r->tau[pa + q] - r->tau[pa]) / len - 1.0;
}

/* Weights of interval k's node a, midpoint and node b in the control at
 * fraction sig of it (integral = 0), or in its integral over [0, sig] in
 * units of the interval's length (integral = 1). */
static void interval_weights(const hgv_colloc_result *r, double sig, int integral, double w[3])
{
    if (r->method == HGV_METHOD_HERMITE_SIMPSON) {
        quadratic_weights(sig, integral, w);
        return;
    }
    /* linear between the nodes (HS-mean: the midpoint is their mean) */
    w[1] = 0.0;
    w[0] = integral ? sig - 0.5 * sig * sig : 1.0 - sig;
    w[2] = integral ? 0.5 * sig * sig : sig;
}

/* Add c times interval k's control combination w into out[nu]. */
static void add_interval(const hgv_colloc_result *r, int k, const double w[3], double c, double *out)
{
    int nu = r->nu, pa = POINT(r, k), pb = POINT(r, k + 1), stride = pb - pa;
    const double *ua = r->u + pa * nu, *ub = r->u + pb * nu, *um = stride == 2 ? r->u + (pa + 1) * nu : ua;
    for (int i = 0; i < nu; i++)
        out[i] += c * (w[0] * ua[i] + w[1] * um[i] + w[2] * ub[i]);
}

/* Radau segment k: the polynomial through its d collocation points' controls
 * at fraction sig of it (integral = 0), or c times its integral over
 * [0, sig] in units of the segment's length, added into out[nu]. */
static void radau_control(const hgv_colloc_result *r, int k, double sig, int integral, double c, double *out)
{
    int d = hgv_colloc_result_degree(r, k), pa = POINT(r, k);
    double s[HGV_RADAU_MAX_DEGREE + 1], l[HGV_RADAU_MAX_DEGREE];
    hgv_colloc_segment_points(r, k, s); /* the first d: the collocation points */
    if (integral)
        hgv_lagrange_integral(d, s, 2.0 * sig - 1.0, l);
    else
        hgv_lagrange_basis(d, s, 2.0 * sig - 1.0, 0, l);
    double f = integral ? 0.5 * c : c; /* d tau / d s = len / 2 */
    for (int q = 0; q < d; q++)
        for (int i = 0; i < r->nu; i++) out[i] += f * l[q] * r->u[(pa + q) * r->nu + i];
}

void hgv_colloc_interval_weights(const hgv_colloc_result *r, int k, double *w)
{
    int pa = POINT(r, k), np = POINT(r, k + 1) - pa, d = hgv_colloc_result_degree(r, k);
    double h = r->t[pa + np] - r->t[pa], s[HGV_RADAU_MAX_DEGREE];
    if (d) {
        hgv_radau_points(d, s, w);
        for (int q = 0; q < d; q++) w[q] *= 0.5 * h;
        w[d] = 0.0;
    } else if (np == 2) {
        w[0] = w[2] = h / 6.0, w[1] = 4.0 * h / 6.0;
    } else {
        w[0] = w[1] = 0.5 * h;
    }
}

/* The control on interval k at fraction sig of it into u_out[nu]. */
static void control_in(const hgv_colloc_result *r, int k, double sig, double *u_out)
{
    double w[3];
    for (int i = 0; i < r->nu; i++)
        u_out[i] = 0.0;
    if (hgv_method_degree(r->method)) {
        radau_control(r, k, sig, 0, 1.0, u_out);
        return;
    }
    interval_weights(r, sig, 0, w);
    add_interval(r, k, w, 1.0, u_out);
}

/* Add the integral of the control over whole interval j into out[nu]. */
static void add_whole_interval(const hgv_colloc_result *r, int j, double *out)
{
    int d = hgv_colloc_result_degree(r, j), pa = POINT(r, j);
    double w[HGV_RADAU_MAX_DEGREE + 1];
    if (d) { /* by its Radau quadrature (exact for the control's degree d - 1) */
        hgv_colloc_interval_weights(r, j, w);
        for (int q = 0; q < d; q++)
            for (int i = 0; i < r->nu; i++) out[i] += w[q] * r->u[(pa + q) * r->nu + i];
        return;
    }
    interval_weights(r, 1.0, 1, w);
    add_interval(r, j, w, r->t[POINT(r, j + 1)] - r->t[pa], out);
}

/* Add the integral of the control over [start of k, fraction sig of it]. */
static void add_part_interval(const hgv_colloc_result *r, int k, double sig, double *out)
{
    double w[3], h = r->t[POINT(r, k + 1)] - r->t[POINT(r, k)];
    if (hgv_method_degree(r->method)) {
        radau_control(r, k, sig, 1, h, out);
        return;
    }
    interval_weights(r, sig, 1, w);
    add_interval(r, k, w, h, out);
}

void hgv_colloc_control_at(const hgv_colloc_result *r, double t, double *u_out)
{
    hgv_colloc_walk w = {0};
    hgv_colloc_walk_at(r, t, &w, u_out, NULL);
}

void hgv_colloc_control_integral(const hgv_colloc_result *r, double t, double *out)
{
    hgv_colloc_walk w = {0}; /* a fresh walk sums every interval before t's */
    hgv_colloc_walk_at(r, t, &w, NULL, out);
}

void hgv_colloc_walk_at(const hgv_colloc_result *r, double t, hgv_colloc_walk *w, double *u_out,
                        double *int_out)
{
    if (r->nu == 0 || r->npoints < 1) return;
    double sig;
    int k = find_interval(r, t, &w->k, &sig);
    if (u_out) control_in(r, k, sig, u_out);
    if (!int_out) return;
    if (w->summed > k) w->summed = 0; /* went back: sum again from 0, in the same order */
    if (w->summed == 0)
        for (int i = 0; i < r->nu; i++)
            w->sum[i] = 0.0;
    for (; w->summed < k; w->summed++)
        add_whole_interval(r, w->summed, w->sum);
    for (int i = 0; i < r->nu; i++)
        int_out[i] = w->sum[i];
    add_part_interval(r, k, sig, int_out);
}
