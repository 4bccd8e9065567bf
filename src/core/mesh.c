/* Mesh refinement (mesh.h): the transcription's interpolant, the
 * collocation residual between the points, the error per interval, the
 * refined mesh, and the solve-estimate-refine loop. */
#include "hgvopt/mesh.h"
#include "base/clock.h"
#include "base/alloc.h"
#include "core/colloc_impl.h"
#include "core/radau.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define KAPPA 0.25     /* aim at kappa tol when choosing how many pieces (mesh.h) */
#define CORNER_ORDER 2 /* hp: the error order in h of a corner's pieces (mesh.h) */
#define WARM_PUSH 1e-8 /* mu_init, bound_push, bound_frac of a refined pass (mesh.h) */

#define POINT(r, k) hgv_colloc_result_point(r, k)

/* f[nx] = f(x, u), values only. 0, or non-zero when the dynamics fail or
 * give a non-finite value. */
static int rates(const hgv_ocp *o, const double *x, const double *u, double *f)
{
    hgv_jet xj[HGV_JET_MAX], uj[HGV_JET_MAX], fj[HGV_JET_MAX];
    for (int i = 0; i < o->nx; i++)
        xj[i] = hgv_jet_const(x[i]);
    for (int j = 0; j < o->nu; j++)
        uj[j] = hgv_jet_const(u[j]);
    if (o->dynamics(o->ctx, xj, uj, fj, NULL, NULL)) return 1;
    for (int i = 0; i < o->nx; i++) {
        f[i] = fj[i].v;
        if (!isfinite(f[i])) return 1;
    }
    return 0;
}


/* State interpolant on interval [x_a, x_b] of time length h at sigma in
 * [0, 1], and its time derivative (mesh.h):
 *   trapezoidal  x = x_a + h (f_a sigma + (f_b - f_a) sigma^2 / 2)
 *   HS           cubic Hermite: x = H00 x_a + H10 h f_a + H01 x_b + H11 h f_b */
static void state_interp(hgv_method m, int nx, double h, double sg, const double *xa, const double *fa,
                         const double *xb, const double *fb, double *x, double *xd)
{
    if (m == HGV_METHOD_TRAPEZOIDAL) {
        for (int i = 0; i < nx; i++) {
            x[i] = xa[i] + h * (fa[i] * sg + 0.5 * (fb[i] - fa[i]) * sg * sg);
            xd[i] = fa[i] + (fb[i] - fa[i]) * sg;
        }
        return;
    }
    double s2 = sg * sg, s3 = s2 * sg;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + sg, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    double d00 = 6 * s2 - 6 * sg, d10 = 3 * s2 - 4 * sg + 1, d01 = -d00, d11 = 3 * s2 - 2 * sg;
    for (int i = 0; i < nx; i++) {
        x[i] = h00 * xa[i] + h10 * h * fa[i] + h01 * xb[i] + h11 * h * fb[i];
        xd[i] = (d00 * xa[i] + d01 * xb[i]) / h + d10 * fa[i] + d11 * fb[i];
    }
}

/* Radau segment k: the degree-d polynomial through its d + 1 states at
 * fraction sg of it, and its time derivative (segment time length h). */
static void radau_state(const hgv_colloc_result *r, int k, double h, double sg, double *x, double *xd)
{
    int d = hgv_colloc_result_degree(r, k), pa = POINT(r, k), nx = r->nx;
    double s[HGV_RADAU_MAX_DEGREE + 1], l[HGV_RADAU_MAX_DEGREE + 1], dl[HGV_RADAU_MAX_DEGREE + 1];
    hgv_colloc_segment_points(r, k, s);
    hgv_lagrange_basis(d + 1, s, 2.0 * sg - 1.0, 0, l);
    hgv_lagrange_basis(d + 1, s, 2.0 * sg - 1.0, 1, dl);
    for (int i = 0; i < nx; i++) {
        x[i] = xd[i] = 0.0;
        for (int q = 0; q <= d; q++) {
            x[i] += l[q] * r->x[(pa + q) * nx + i];
            xd[i] += dl[q] * r->x[(pa + q) * nx + i] * 2.0 / h;
        }
    }
}

/* The state interpolant of interval k at fraction sg (time length h);
 * fa, fb: f at its nodes (not used by Radau). */
static void interval_state(const hgv_colloc_result *r, int k, double h, double sg, const double *fa,
                           const double *fb, double *x, double *xd)
{
    if (hgv_method_degree(r->method)) {
        radau_state(r, k, h, sg, x, xd);
        return;
    }
    int pa = POINT(r, k), pb = POINT(r, k + 1);
    state_interp(r->method, r->nx, h, sg, r->x + pa * r->nx, fa, r->x + pb * r->nx, fb, x, xd);
}

int hgv_mesh_interpolate(const hgv_ocp *o, const hgv_colloc_result *r, double t, double *x, double *u)
{
    double sg;
    int k = hgv_colloc_result_interval(r, t, &sg), pa = POINT(r, k), pb = POINT(r, k + 1), nx = o->nx, nu = o->nu;
    double fa[HGV_JET_MAX], fb[HGV_JET_MAX], xd[HGV_JET_MAX];
    if (!hgv_method_degree(r->method) &&
        (rates(o, r->x + pa * nx, r->u + pa * nu, fa) || rates(o, r->x + pb * nx, r->u + pb * nu, fb)))
        return 1;
    double h = r->tf * (r->tau[pb] - r->tau[pa]);
    interval_state(r, k, h, sg, fa, fb, x, xd);
    hgv_colloc_control_at(r, t, u); /* clamped there as here */
    return 0;
}

/* ---- the estimate ----------------------------------------------------------------- */

/* w_i = max over the points of |x_i| (mesh.h). */
static void state_sizes(const hgv_colloc_result *r, double *w)
{
    for (int i = 0; i < r->nx; i++)
        w[i] = 0.0;
    for (int p = 0; p < r->npoints; p++)
        for (int i = 0; i < r->nx; i++)
            w[i] = fmax(w[i], fabs(r->x[p * r->nx + i]));
}

/* eta_k of interval k: composite Simpson of |x~' - f(x~, u~)| over its
 * HGV_MESH_QUAD_STEPS sub-steps (the end points, where the residual is 0 by
 * construction, skipped), the largest over the states of integral / (1 + w_i).
 * fn: f at every node. Returns 0, or 1 with *t_bad when f fails at t_bad. */
static int interval_error(const hgv_ocp *o, const hgv_colloc_result *r, const double *fn, const double *w,
                          int k, double *eta, double *t_bad)
{
    const int M = HGV_MESH_QUAD_STEPS, nx = o->nx, pa = POINT(r, k), pb = POINT(r, k + 1);
    double h = r->tf * (r->tau[pb] - r->tau[pa]), sum[HGV_JET_MAX] = {0};
    double x[HGV_JET_MAX], xd[HGV_JET_MAX], u[HGV_JET_MAX], f[HGV_JET_MAX];
    for (int j = 1; j < M; j++) {
        double sg = (double)j / M, t = r->t[pa] + sg * h, wq = (j % 2 ? 4.0 : 2.0) * h / (3.0 * M);
        interval_state(r, k, h, sg, fn + k * nx, fn + (k + 1) * nx, x, xd);
        hgv_colloc_control_at(r, t, u);
        if (rates(o, x, u, f)) {
            *t_bad = t;
            return 1;
        }
        for (int i = 0; i < nx; i++)
            sum[i] += wq * fabs(xd[i] - f[i]); /* Simpson weight h/(3M) {4, 2} */
    }
    *eta = 0.0;
    for (int i = 0; i < nx; i++)
        *eta = fmax(*eta, sum[i] / (1.0 + w[i]));
    return 0;
}

static hgv_status check_result(const hgv_ocp *o, const hgv_colloc_result *r, hgv_error *err)
{
    if (!o || !r || !r->tau || !r->x || r->nx != o->nx || r->nu != o->nu || r->intervals < 1 ||
        r->npoints != POINT(r, r->intervals) + 1 || !(r->tf > 0.0))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_mesh_estimate",
                             "the result does not belong to this OCP or holds no solution");
    return HGV_OK;
}

/* f at every node into fn[(N + 1) nx]; 0, or the failing node + 1. */
static int node_rates(const hgv_ocp *o, const hgv_colloc_result *r, double *fn)
{
    for (int k = 0; k <= r->intervals; k++) {
        int p = POINT(r, k);
        if (rates(o, r->x + p * o->nx, r->u + p * o->nu, fn + k * o->nx)) return k + 1;
    }
    return 0;
}

hgv_status hgv_mesh_estimate(const hgv_ocp *o, const hgv_colloc_result *r, double *error, int *worst,
                             hgv_error *err)
{
    static const char *fn_name = "hgv_mesh_estimate";
    hgv_status s = check_result(o, r, err);
    if (s) return s;
    double *fn = hgv_malloc(sizeof(double) * (size_t)((r->intervals + 1) * o->nx));
    if (!fn) return hgv_error_set(err, HGV_ERR_NOMEM, fn_name, "no memory for the error estimate");
    double w[HGV_JET_MAX], t_bad = 0.0;
    state_sizes(r, w);
    int bad = node_rates(o, r, fn), kmax = 0;
    if (bad) t_bad = r->t[POINT(r, bad - 1)];
    for (int k = 0; k < r->intervals && !bad; k++) {
        bad = interval_error(o, r, fn, w, k, &error[k], &t_bad);
        if (!bad && error[k] > error[kmax]) kmax = k;
    }
    hgv_free(fn);
    if (bad)
        return hgv_error_set(
            err, HGV_ERR_EVAL, fn_name,
            "the dynamics give a non-finite value on the solution's interpolant at t = %.6g s", t_bad);
    if (worst) *worst = kmax;
    return HGV_OK;
}

/* ---- refinement --------------------------------------------------------------------- */

/* Pieces n_k for an interval of error e > tol (mesh.h). */
static int pieces(double e, double tol, int order)
{
    double n = ceil(pow(e / (KAPPA * tol), 1.0 / order));
    return n < 2.0 ? 2 : n > HGV_MESH_MAX_SPLIT ? HGV_MESH_MAX_SPLIT : (int)n;
}

typedef struct {
    double e;
    int k;
} ranked;

static int by_error_desc(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->e != y->e) return x->e < y->e ? 1 : -1;
    return (x->k > y->k) - (x->k < y->k); /* ties in index order: deterministic */
}

/* Error order in h of an interval of degree d (0: not Radau) (mesh.h). */
static int order_of(hgv_method m, int d)
{
    return d ? d + 1 : m == HGV_METHOD_TRAPEZOIDAL ? 3 : 4;
}

/* The degree an interval of degree d and error e > tol is raised to (mesh.h,
 * hp): d + ceil(log(e / tol) / log max(d, 2)); INT_MAX when not finite. */
static int raised_degree(int d, double e, double tol)
{
    double p = ceil(log(e / tol) / log(d > 2 ? (double)d : 2.0));
    if (!(p <= HGV_RADAU_MAX_DEGREE)) return INT_MAX;
    return d + (p < 1.0 ? 1 : (int)p);
}

/* n[k] pieces of each interval and deg[k] their degree, the largest errors
 * first: a degree raised up to dmax (hp, dmax > dmin) unless the interval
 * was raised by the last refinement (raised[k], may be NULL: the error did
 * not follow the degree, a corner, split as of order CORNER_ORDER), else a
 * split within the budget of max_intervals into pieces of the interval's
 * degree. Returns the new
 * interval count; *changed 1 when any interval is split or raised. */
static int plan(const hgv_colloc_result *r, const double *error, double tol, int max_intervals, int dmin, int dmax,
                const unsigned char *raised, ranked *rk, int *n, int *deg, int *changed)
{
    int N = r->intervals, total = N, hp = dmax > dmin;
    *changed = 0;
    for (int k = 0; k < N; k++) {
        n[k] = 1;
        deg[k] = hgv_colloc_result_degree(r, k);
        rk[k].e = error[k];
        rk[k].k = k;
    }
    qsort(rk, (size_t)N, sizeof *rk, by_error_desc);
    for (int j = 0; j < N && rk[j].e > tol; j++) {
        int k = rk[j].k, d = deg[k], corner = hp && raised && raised[k];
        if (hp && !corner) {
            int up = raised_degree(d, rk[j].e, tol);
            if (up <= dmax) {
                deg[k] = up, *changed = 1;
                continue;
            }
        }
        if (total >= max_intervals) {
            if (hp) continue; /* others may still be raised */
            break;
        }
        /* a corner (raised, still above tol): the error falls as h^2 there, not h^(d+1) */
        int want = pieces(rk[j].e, tol, corner ? CORNER_ORDER : order_of(r->method, deg[k]));
        int room = max_intervals - total + 1;
        n[k] = want < room ? want : room;
        total += n[k] - 1;
        *changed = 1;
    }
    return total;
}

int hgv_mesh_hp(hgv_method method, double tolerance, int max_degree)
{
    int d = hgv_method_degree(method);
    return d > 0 && tolerance > 0.0 && max_degree > d;
}

/* hgv_mesh_refine_hp with the last refinement's raised intervals (may be
 * NULL) in, and this one's out into *raised_out (hgv_free, may be NULL). */
static hgv_status refine_hp(const hgv_colloc_result *r, const double *error, double tol, int max_intervals,
                            int min_degree, int max_degree, const unsigned char *raised, double **mesh,
                            int **degree, unsigned char **raised_out, int *intervals, hgv_error *err)
{
    static const char *f = "hgv_mesh_refine";
    int N = r->intervals, radau = hgv_method_degree(r->method) > 0, changed = 0;
    *mesh = NULL;
    if (degree) *degree = NULL;
    *intervals = N;
    if (!degree || !hgv_mesh_hp(r->method, tol, max_degree)) max_degree = 0; /* intervals only split */
    ranked *rk = hgv_malloc(sizeof *rk * (size_t)N);
    int *n = hgv_malloc(sizeof *n * (size_t)N), *dk = hgv_malloc(sizeof *dk * (size_t)N);
    int ok = rk && n && dk;
    int total = ok ? plan(r, error, tol, max_intervals, min_degree, max_degree, raised, rk, n, dk, &changed) : 0;
    hgv_free(rk);
    double *m = changed ? hgv_malloc(sizeof *m * (size_t)(total + 1)) : NULL;
    int *md = changed && radau && degree ? hgv_malloc(sizeof *md * (size_t)total) : NULL;
    unsigned char *ro = md && raised_out ? hgv_malloc((size_t)total) : NULL;
    if (!ok || (changed && (!m || (radau && degree && !md) || (md && raised_out && !ro)))) {
        hgv_free(n), hgv_free(dk), hgv_free(m), hgv_free(md), hgv_free(ro);
        return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory for the refined mesh");
    }
    for (int k = 0, q = 0; m && k < N; k++) { /* n_k equal pieces of [tau_k, tau_k+1] */
        double a = r->tau[POINT(r, k)], b = r->tau[POINT(r, k + 1)];
        for (int j = 0; j < n[k]; j++) {
            if (md) md[q] = dk[k];
            if (ro) ro[q] = n[k] == 1 && dk[k] > hgv_colloc_result_degree(r, k);
            m[q++] = a + (b - a) * j / n[k];
        }
    }
    if (m) m[total] = 1.0;
    hgv_free(n), hgv_free(dk);
    *mesh = m;
    if (degree) *degree = md;
    if (raised_out) *raised_out = ro;
    *intervals = total;
    return HGV_OK;
}

hgv_status hgv_mesh_refine_hp(const hgv_colloc_result *r, const double *error, double tol, int max_intervals,
                              int min_degree, int max_degree, double **mesh, int **degree, int *intervals,
                              hgv_error *err)
{
    return refine_hp(r, error, tol, max_intervals, min_degree, max_degree, NULL, mesh, degree, NULL, intervals,
                     err);
}

hgv_status hgv_mesh_refine(const hgv_colloc_result *r, const double *error, double tol, int max_intervals,
                           double **mesh, int *intervals, hgv_error *err)
{
    return hgv_mesh_refine_hp(r, error, tol, max_intervals, 0, 0, mesh, NULL, intervals, err);
}

/* ---- transcriptions and options ------------------------------------------------------- */

/* Several phases: c's points at r's phase times, r's interpolant there. */
static hgv_status start_phases_from(hgv_colloc *c, const hgv_colloc_result *r, hgv_error *err)
{
    static const char *f = "hgv_mesh_solve";
    const hgv_ocp *o = &c->ocp;
    int P = c->P;
    double *t = hgv_malloc(sizeof(double) * (size_t)P * (size_t)(1 + o->nx + o->nu));
    if (!t) return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory for the warm start");
    double *x = t + P, *u = x + (size_t)P * o->nx;
    hgv_status s = HGV_OK;
    hgv_colloc_point_times(c, r->phase_t, t);
    for (int p = 0; p < P && !s; p++)
        if (hgv_mesh_interpolate(o, r, t[p], x + p * o->nx, u + p * o->nu))
            s = hgv_error_set(err, HGV_ERR_EVAL, f, "the dynamics fail on the previous solution near t = %.6g s", t[p]);
    if (!s) s = hgv_colloc_set_guess_times(c, r->phase_t + 1, P, t, x, u, err);
    hgv_free(t);
    return s;
}

/* Start transcription c from r's interpolant at its collocation points. */
static hgv_status start_from(hgv_colloc *c, const hgv_colloc_result *r, hgv_error *err)
{
    if (c->K > 1) return start_phases_from(c, r, err);
    static const char *f = "hgv_mesh_solve";
    const hgv_ocp *o = &c->ocp;
    hgv_status s = HGV_OK;
    int P = c->P;
    double *tau = hgv_malloc(sizeof(double) * (size_t)P);
    double *x = hgv_malloc(sizeof(double) * (size_t)(P * o->nx));
    double *u = hgv_malloc(sizeof(double) * (size_t)(P * o->nu + 1));
    if (!tau || !x || !u) s = hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory for the warm start");
    if (!s) hgv_colloc_get_tau(c, tau);
    for (int p = 0; p < P && !s; p++)
        if (hgv_mesh_interpolate(o, r, tau[p] * r->tf, x + p * o->nx, u + p * o->nu))
            s = hgv_error_set(err, HGV_ERR_EVAL, f,
                              "the dynamics fail on the previous solution near t = %.6g s", tau[p] * r->tf);
    if (!s) s = hgv_colloc_set_guess(c, r->tf, P, tau, x, u, err);
    hgv_free(tau);
    hgv_free(x);
    hgv_free(u);
    return s;
}

/* Transcribe c's OCP on mesh[N + 1] (NULL: uniform) with c's method and
 * progress callback, and start it from r's interpolant. */
/* c's phases on N intervals in all: a global mesh[N + 1] in r's tau (its
 * phase boundaries are nodes) cut at them, or (mesh NULL) uniform meshes
 * of N split in proportion to c's phases, each at least 1. */
static hgv_status create_phases_like(const hgv_colloc *c, hgv_method method, const hgv_colloc_result *r, int N,
                                     const double *mesh, const int *degree, hgv_colloc **out, hgv_error *err)
{
    int nk[HGV_COLLOC_MAX_PHASES];
    const double *mk[HGV_COLLOC_MAX_PHASES] = {0};
    const int *dk[HGV_COLLOC_MAX_PHASES] = {0};
    double *buf = mesh ? hgv_malloc(sizeof(double) * (size_t)(N + c->K + 1)) : NULL;
    if (mesh && !buf) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "no memory for the phase meshes");
    for (int k = 0, q = 0, used = 0; k < c->K; k++) {
        if (!mesh) {
            long n = lround((double)N * c->ph[k].N / c->N);
            nk[k] = n < 1 ? 1 : (int)n;
            continue;
        }
        double a = r->tau[r->phase_point[k]], b = r->tau[r->phase_point[k + 1]];
        int j0 = q; /* the boundary b is a node of mesh (refinement only splits) */
        while (q < N && mesh[q] < b - 1e-13) q++;
        if (k == c->K - 1) q = N;
        if (q == j0) q = j0 + 1 <= N ? j0 + 1 : N;
        nk[k] = q - j0;
        if (degree) dk[k] = degree + j0;
        double *m = buf + used;
        for (int j = 0; j <= nk[k]; j++) m[j] = (mesh[j0 + j] - a) / (b - a);
        m[0] = 0.0, m[nk[k]] = 1.0;
        mk[k] = m;
        used += nk[k] + 1;
    }
    hgv_status s = hgv_colloc_create_degrees(c->K, c->pocp, method, nk, mk, dk, out, err);
    hgv_free(buf);
    return s;
}

/* c's problem on N intervals of `method` (mesh NULL: uniform; degree NULL:
 * the method's), started from r. */
static hgv_status next_transcription(const hgv_colloc *c, hgv_method method, const hgv_colloc_result *r, int N,
                                     const double *mesh, const int *degree, hgv_colloc **out, hgv_error *err)
{
    const double *meshes[1] = {mesh};
    const int *degrees[1] = {degree};
    hgv_status s = c->K > 1 ? create_phases_like(c, method, r, N, mesh, degree, out, err)
                            : hgv_colloc_create_degrees(1, &c->ocp, method, &N, meshes, degrees, out, err);
    if (s) return s;
    hgv_colloc_set_progress(*out, c->progress, c->progress_ctx);
    s = start_from(*out, r, err);
    if (s) hgv_colloc_free(out);
    return s;
}

static hgv_status check_options(const hgv_colloc *c, const hgv_mesh_options *o, hgv_error *err)
{
    if (!o || o->max_passes < 1 || o->max_passes > HGV_MESH_MAX_PASSES || o->max_intervals < c->N ||
        isnan(o->tolerance) || o->coarse_intervals < 0 || o->max_degree < 0 || o->max_degree > HGV_RADAU_MAX_DEGREE)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_mesh_solve",
                             "mesh options: need 1 <= max_passes <= %d, max_intervals >= the first mesh's %d "
                             "intervals, a tolerance that is a number, coarse_intervals >= 0 and 0 <= max_degree "
                             "<= %d",
                             HGV_MESH_MAX_PASSES, c ? c->N : 0, HGV_RADAU_MAX_DEGREE);
    return HGV_OK;
}

/* The settings of a solve of N intervals: a warm start begins near the
 * optimum (WARM_PUSH); warm solves and small coarse stages factorise with
 * the light ordering (mesh.h, "Linear algebra"); a coarse stage stops at
 * HGV_MESH_COARSE_TOL, or at the caller's tolerance when looser. */
static hgv_nlp_settings solve_settings(const hgv_solver_option *opts, int nopts, int N, int warm, int coarse)
{
    hgv_nlp_settings s = {0};
    if (warm) s.start_push = WARM_PUSH;
    s.light_factorisation = warm || (coarse && N <= HGV_MESH_LIGHT_INTERVALS);
    if (coarse) s.tol = fmax(HGV_MESH_COARSE_TOL, hgv_nlp_tol(opts, nopts));
    return s;
}

/* Solve c into ps and hist's totals (warm, coarse: solve_options). */
static hgv_status solve_one(hgv_colloc *c, const hgv_solver_option *opts, int nopts, int warm, int coarse,
                            hgv_colloc_result *res, hgv_mesh_pass *ps, hgv_mesh_history *hist, hgv_error *err)
{
    ps->intervals = c->N;
    ps->points = c->P;
    ps->max_error = NAN;
    ps->worst = -1;
    hgv_nlp_settings set = solve_settings(opts, nopts, c->N, warm, coarse);
    ps->status = hgv_colloc_solve_with(c, &set, opts, nopts, res, err);
    ps->iterations = res->iterations;
    hist->iterations_total += res->iterations;
    hist->solve_time_s += res->solve_time_s;
    hist->eval_time_s += res->eval_time_s;
    return ps->status;
}

/* Solve *c and estimate: one pass into hist. *e (hgv_free) gets the errors. */
static hgv_status one_pass(hgv_colloc *c, const hgv_solver_option *opts, int nopts, int warm,
                           hgv_colloc_result *res, hgv_mesh_pass *ps, hgv_mesh_history *hist, double **e,
                           hgv_error *err)
{
    if (solve_one(c, opts, nopts, warm, 0, res, ps, hist, err)) return ps->status;
    *e = hgv_malloc(sizeof(double) * (size_t)c->N);
    if (!*e) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "no memory for the error estimate");
    hgv_status s = hgv_mesh_estimate(&c->ocp, res, *e, &ps->worst, err);
    if (!s) ps->max_error = (*e)[ps->worst];
    return s;
}

static hgv_status not_met(const hgv_mesh_history *h, const hgv_colloc_result *r, const char *why,
                          hgv_error *err)
{
    const hgv_mesh_pass *ps = &h->pass[h->npasses - 1];
    int k = ps->worst;
    return hgv_error_set(
        err, HGV_ERR_NOT_CONVERGED, "hgv_mesh_solve",
        "mesh refinement stopped (%s) after %d passes at %d intervals: the largest relative "
        "local error is %.3g on interval %d (t = %.6g .. %.6g s), above the mesh tolerance %.3g",
        why, h->npasses, ps->intervals, ps->max_error, k, r->t[POINT(r, k)], r->t[POINT(r, k + 1)],
        h->tolerance);
}

/* ---- coarse start ----------------------------------------------------------------------- */

/* The stages' method: c's, or Hermite-Simpson before Radau (mesh.h). */
static hgv_method stage_method(const hgv_colloc *c)
{
    return c->deg ? HGV_METHOD_HERMITE_SIMPSON : c->method;
}

/* Intervals of the coarse-start stages before c's first mesh (mesh.h):
 * n0, 4 n0, 16 n0, ... each with at most half its points. Returns how many. */
static int stage_sizes(int n0, const hgv_colloc *c, int size[HGV_MESH_MAX_STAGES])
{
    long N = (long)(c->P - 1) / hgv_method_points(stage_method(c)); /* c's points in stage intervals */
    int n = 0;
    for (long k = n0; n0 >= 2 && 2 * k <= N && n < HGV_MESH_MAX_STAGES; k *= 4)
        size[n++] = (int)k;
    return n;
}

/* c's guess at its mesh nodes, physical: the first stage's guess table.
 * tau[N + 1], x[(N + 1) nx], u[(N + 1) nu]. */
static void node_table(const hgv_colloc *c, double *tau, double *x, double *u, double *tf)
{
    const hgv_ocp *o = &c->ocp;
    for (int k = 0; k <= c->N; k++) {
        int p = c->kp[k];
        tau[k] = c->tau[p];
        for (int i = 0; i < o->nx; i++) x[k * o->nx + i] = c->z0[c->xcol[p] + i] * o->x_scale[i];
        for (int i = 0; i < o->nu; i++) u[k * o->nu + i] = c->z0[c->ucol[p] + i] * o->u_scale[i];
    }
    *tf = c->z0[c->tfcol] * o->t_scale;
}

/* Several phases: the first stage of n intervals in all from c's guess at
 * every point. */
static hgv_status first_phases_stage(const hgv_colloc *c, int n, hgv_colloc **out, hgv_error *err)
{
    const hgv_ocp *o = &c->ocp;
    int P = c->P;
    double T[HGV_COLLOC_MAX_PHASES + 1], *t = hgv_malloc(sizeof(double) * (size_t)P * (size_t)(1 + o->nx + o->nu));
    if (!t) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "no memory for the coarse guess");
    double *x = t + P, *u = x + (size_t)P * o->nx;
    hgv_colloc_phase_times(c, c->z0, T);
    hgv_colloc_point_times(c, T, t);
    for (int p = 0; p < P; p++) {
        for (int i = 0; i < o->nx; i++) x[p * o->nx + i] = c->z0[c->xcol[p] + i] * o->x_scale[i];
        for (int i = 0; i < o->nu; i++) /* an HS-mean midpoint: the mean of its nodes */
            u[p * o->nu + i] = c->ucol[p] >= 0 ? c->z0[c->ucol[p] + i] * o->u_scale[i]
                                               : 0.5 * (c->z0[c->ucol[p - 1] + i] + c->z0[c->ucol[p + 1] + i]) * o->u_scale[i];
    }
    hgv_status s = create_phases_like(c, stage_method(c), NULL, n, NULL, NULL, out, err);
    if (!s) {
        hgv_colloc_set_progress(*out, c->progress, c->progress_ctx);
        s = hgv_colloc_set_guess_times(*out, T + 1, P, t, x, u, err);
        if (s) hgv_colloc_free(out);
    }
    hgv_free(t);
    return s;
}

/* The first stage: transcription of n intervals started from c's guess. */
static hgv_status first_stage(const hgv_colloc *c, int n, hgv_colloc **out, hgv_error *err)
{
    if (c->K > 1) return first_phases_stage(c, n, out, err);
    const hgv_ocp *o = &c->ocp;
    int K = c->N + 1;
    double *tau = hgv_malloc(sizeof(double) * (size_t)K * (size_t)(1 + o->nx + o->nu)), tf;
    if (!tau) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "no memory for the coarse guess");
    double *x = tau + K, *u = x + (size_t)K * o->nx;
    node_table(c, tau, x, u, &tf);
    hgv_status s = hgv_colloc_create(o, stage_method(c), n, NULL, out, err);
    if (!s) {
        hgv_colloc_set_progress(*out, c->progress, c->progress_ctx);
        s = hgv_colloc_set_guess(*out, tf, K, tau, x, u, err);
        if (s) hgv_colloc_free(out);
    }
    hgv_free(tau);
    return s;
}

/* Mesh continuation (mesh.h): solve the stages into hist->stage and, when
 * all converged, start c from the last one (hist->stages_used = 1). A
 * stage's failure is kept in its status and leaves c's guess alone; only
 * running out of memory is an error. */
static hgv_status coarse_start(hgv_colloc *c, const hgv_mesh_options *o, const hgv_solver_option *opts,
                               int nopts, hgv_mesh_history *hist, hgv_error *err)
{
    int size[HGV_MESH_MAX_STAGES], n = c->warm ? 0 : stage_sizes(o->coarse_intervals, c, size);
    hgv_colloc *cur = NULL;
    hgv_colloc_result r, prev;
    memset(&prev, 0, sizeof prev);
    for (int j = 0; j < n; j++) {
        hgv_error serr; /* a stage's own failure is not the solve's */
        double t0 = hgv_clock_s();
        memset(&r, 0, sizeof r);
        hgv_mesh_pass *ps = &hist->stage[hist->nstages++];
        ps->pass = j + 1;
        ps->intervals = size[j];
        ps->max_error = NAN;
        ps->worst = -1;
        ps->status = j == 0 ? first_stage(c, size[j], &cur, &serr)
                            : next_transcription(c, stage_method(c), &prev, size[j], NULL, NULL, &cur, &serr);
        if (!ps->status) solve_one(cur, opts, nopts, j > 0, 1, &r, ps, hist, &serr);
        hgv_colloc_free(&cur);
        hgv_colloc_result_free(&prev);
        ps->time_s = hgv_clock_s() - t0;
        if (ps->status) {
            hgv_colloc_result_free(&r);
            if (ps->status != HGV_ERR_NOMEM) return HGV_OK;
            return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "%s", serr.message);
        }
        prev = r;
    }
    if (n == 0) return HGV_OK;
    double t0 = hgv_clock_s();
    hgv_error serr;
    hgv_status st = start_from(c, &prev, &serr);
    hgv_colloc_result_free(&prev);
    hist->stage[hist->nstages - 1].time_s += hgv_clock_s() - t0;
    if (st == HGV_ERR_NOMEM) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_mesh_solve", "%s", serr.message);
    hist->stages_used = st == HGV_OK;
    return HGV_OK;
}

/* ---- the loop ------------------------------------------------------------------------ */

hgv_status hgv_mesh_solve(hgv_colloc **c, const hgv_mesh_options *o, const hgv_solver_option *opts, int nopts,
                          hgv_colloc_result *res, hgv_mesh_history *hist, hgv_error *err)
{
    if (!c || !*c || !res || !hist)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_mesh_solve", "NULL argument");
    memset(hist, 0, sizeof *hist);
    memset(res, 0, sizeof *res);
    hgv_status s = check_options(*c, o, err);
    if (s) return s;
    hist->tolerance = o->tolerance;
    if ((s = coarse_start(*c, o, opts, nopts, hist, err))) return s;
    double setup = 0.0; /* wall time of the next pass's transcription and guess [s] */
    unsigned char *raised = NULL; /* hp: the intervals the last refinement raised (mesh.h) */
    for (;;) {
        double t0 = hgv_clock_s(), *e = NULL, *mesh = NULL;
        int *degree = NULL;
        unsigned char *next_raised = NULL;
        hgv_mesh_pass *ps = &hist->pass[hist->npasses++];
        ps->pass = hist->npasses;
        s = one_pass(*c, opts, nopts, ps->pass > 1 || hist->stages_used || o->warm_first, res, ps, hist, &e,
                     err);
        int N = (*c)->N;
        if (!s && o->tolerance > 0.0 && ps->max_error > o->tolerance && hist->npasses < o->max_passes)
            s = refine_hp(res, e, o->tolerance, o->max_intervals, (*c)->deg, o->max_degree, raised, &mesh,
                          &degree, &next_raised, &N, err);
        hgv_free(e);
        hgv_free(raised);
        raised = next_raised;
        ps->time_s = setup + hgv_clock_s() - t0;
        if (s || o->tolerance <= 0.0) break;
        if (ps->max_error <= o->tolerance) {
            hist->met = 1;
            break;
        }
        if (hist->npasses == o->max_passes || !mesh) {
            s = not_met(hist, res,
                        hist->npasses == o->max_passes ? "mesh_max_passes reached" : "mesh_max_intervals reached",
                        err);
            hgv_free(mesh), hgv_free(degree);
            break;
        }
        hgv_colloc *next = NULL;
        t0 = hgv_clock_s();
        s = next_transcription(*c, (*c)->method, res, N, mesh, degree, &next, err);
        hgv_free(mesh);
        hgv_free(degree);
        if (s) break;
        hgv_colloc_free(c);
        *c = next;
        hgv_colloc_result_free(res);
        setup = hgv_clock_s() - t0;
    }
    hgv_free(raised);
    return s;
}
