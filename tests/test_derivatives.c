/* Every derivative hgvopt hands to Ipopt, against finite differences:
 * the jet operations, the model layer, the transcription's gradient,
 * Jacobian and Lagrangian Hessian, and Ipopt's own derivative checker.
 *
 * Finite differences are central, in variables scaled to O(1) (y = x / s,
 * step 1e-4 in y). Their truncation error is ~ step^2 / 6 * f''' ~ 2e-9 and
 * their rounding error ~ eps / step ~ 2e-12, relative to the function's
 * size, so a tolerance of 1e-6 relative to the largest of |f| and the
 * derivatives being compared leaves a factor > 100 of margin and still
 * catches any wrong term (which is O(1) relative). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "ocp_examples.h"
#include "entry/entry_phases.h"
#include "model/jet_arena.h"
#include "model/ussa76.h"

#define FD_STEP 1e-4
#define FD_TOL 1e-6

/* Deterministic uniform numbers in [a, b). */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double urand(double a, double b)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * (double)(rng_state >> 11) / 9007199254740992.0;
}

/* ---- a generic jet-function checker ------------------------------------------ */

#define MAXOUT 12
typedef void (*jfun)(const void *ctx, const J *in, J *out);

/* in[i] = s[i] y[i], seeded as variable i of n (derivatives w.r.t. y). */
static void eval_at(jfun f, const void *ctx, int n, const double *y, const double *s, int seed,
                    J *out)
{
    J in[HGV_JET_MAX];
    for (int i = 0; i < n; i++)
        in[i] = seed ? hgv_jet_var_scaled(y[i], s[i], i, n) : hgv_jet_const(s[i] * y[i]);
    f(ctx, in, out);
}

static double out_size(const J *o, int n)
{
    double m = fabs(o->v);
    for (int i = 0; i < n && o->n; i++) m = fmax(m, fabs(o->g[i]));
    for (int i = 0; i < n && o->n; i++)
        for (int j = 0; j <= i; j++) m = fmax(m, fabs(o->h[HGV_JET_IDX(i, j)]));
    return m;
}

/* Check f's nout outputs at physical point x (scales s): value-only path
 * equals the jet value, gradients against central differences of values,
 * Hessians against central differences of gradients. */
static void check_jfun(const char *what, jfun f, const void *ctx, int n, int nout, const double *x,
                       const double *s)
{
    double y[HGV_JET_MAX], yp[HGV_JET_MAX];
    J o[MAXOUT], ov[MAXOUT], op[MAXOUT], om[MAXOUT];
    for (int i = 0; i < n; i++) y[i] = x[i] / s[i];
    eval_at(f, ctx, n, y, s, 1, o);
    eval_at(f, ctx, n, y, s, 0, ov);
    for (int k = 0; k < nout; k++) {
        double size = out_size(&o[k], n);
        if (fabs(ov[k].v - o[k].v) > 1e-14 * fmax(size, 1e-300)) fail_msg("%s: out %d value path", what, k);
        for (int i = 0; i < n; i++) {
            memcpy(yp, y, sizeof yp);
            yp[i] = y[i] + FD_STEP;
            eval_at(f, ctx, n, yp, s, 1, op);
            yp[i] = y[i] - FD_STEP;
            eval_at(f, ctx, n, yp, s, 1, om);
            double fd = (op[k].v - om[k].v) / (2.0 * FD_STEP);
            if (fabs(fd - o[k].g[i]) > FD_TOL * size)
                fail_msg("%s: d out%d / d in%d = %.12g, FD %.12g", what, k, i, o[k].g[i], fd);
            for (int j = 0; j < n; j++) {
                double fdh = (op[k].g[j] - om[k].g[j]) / (2.0 * FD_STEP);
                double h = hgv_jet_hess(&o[k], i, j);
                if (fabs(fdh - h) > FD_TOL * size)
                    fail_msg("%s: d2 out%d / d in%d d in%d = %.12g, FD %.12g", what, k, i, j, h, fdh);
            }
        }
    }
}

/* ---- jet operations -------------------------------------------------------- */

/* Every binary op with both operands variable, and with a constant on
 * either side (the n = 0 branches). */
static void f_binary(const void *ctx, const J *x, J *o)
{
    (void)ctx;
    J c = hgv_jet_const(1.7);
    o[0] = hgv_jet_add(x[0], x[1]);
    o[1] = hgv_jet_sub(x[0], hgv_jet_mul(x[1], x[2]));
    o[2] = hgv_jet_mul(x[0], x[1]);
    o[3] = hgv_jet_div(x[0], x[1]);
    o[4] = hgv_jet_add(hgv_jet_mul(c, x[2]), hgv_jet_mul(x[1], c));
    o[5] = hgv_jet_add(hgv_jet_div(c, x[1]), hgv_jet_div(x[2], c));
    o[6] = hgv_jet_sub(c, hgv_jet_sub(x[0], c));
    o[7] = hgv_jet_add(hgv_jet_rdiv(2.5, x[1]), hgv_jet_neg(hgv_jet_scale(hgv_jet_addc(x[0], 3.0), 0.3)));
    o[8] = hgv_jet_atan2(x[1], x[0]);
    o[9] = hgv_jet_atan2(x[2], c); /* chain2 with a constant operand */
}

static void f_unary(const void *ctx, const J *x, J *o)
{
    (void)ctx;
    static const double poly[4] = {0.3, -1.1, 0.7, 0.25};
    o[0] = hgv_jet_sq(x[0]);
    o[1] = hgv_jet_powc(x[1], 3.07);
    o[2] = hgv_jet_powc(x[0], 3.0); /* integer power of a possibly negative base */
    o[3] = hgv_jet_sqrt(x[1]);
    o[4] = hgv_jet_exp(x[0]);
    o[5] = hgv_jet_log(x[1]);
    o[6] = hgv_jet_sin(x[0]);
    o[7] = hgv_jet_cos(x[0]);
    o[8] = hgv_jet_tan(x[2]);
    o[9] = hgv_jet_asin(x[2]);
    o[10] = hgv_jet_poly(x[0], poly, 3);
    o[11] = hgv_jet_chain(x[1], sinh(x[1].v), cosh(x[1].v), sinh(x[1].v)); /* generic unary rule */
}

/* max on both branches, never switching inside the difference stencil
 * (the two sides differ by >= 0.2 at the test points). */
static void f_max(const void *ctx, const J *x, J *o)
{
    (void)ctx;
    o[0] = hgv_jet_max(hgv_jet_mul(x[0], x[2]), x[1]);
    o[1] = hgv_jet_max(hgv_jet_const(0.0), x[0]); /* constant wins when x0 < 0 */
}

/* A composite of everything: exercises the product and chain rules at depth. */
static void f_composite(const void *ctx, const J *x, J *o)
{
    (void)ctx;
    J r = hgv_jet_sqrt(hgv_jet_add(hgv_jet_sq(x[0]), hgv_jet_sq(x[1])));
    J a = hgv_jet_mul(hgv_jet_atan2(x[1], x[0]), hgv_jet_exp(hgv_jet_neg(hgv_jet_sq(x[2]))));
    J b = hgv_jet_div(hgv_jet_mul(r, hgv_jet_cos(x[3])), hgv_jet_addc(hgv_jet_sq(x[2]), 1.0));
    o[0] = hgv_jet_add(a, hgv_jet_mul(b, hgv_jet_log(hgv_jet_addc(r, 1.0))));
    o[1] = hgv_jet_powc(hgv_jet_addc(hgv_jet_mul(x[0], x[3]), 4.0), -1.5);
}

static void test_jet_ops(void **state)
{
    (void)state;
    double s[4] = {1, 1, 1, 1};
    for (int t = 0; t < 20; t++) {
        double x[4] = {urand(-2, 2), urand(0.3, 2), urand(-0.8, 0.8), urand(-3, 3)};
        if (fabs(x[0]) < 0.2) x[0] = 0.5; /* atan2 away from its branch cut */
        check_jfun("binary", f_binary, NULL, 3, 10, x, s);
        check_jfun("unary", f_unary, NULL, 3, 12, x, s);
        check_jfun("composite", f_composite, NULL, 4, 2, x, s);
        double xm[3] = {x[0], x[0] * x[2] + (t % 2 ? 0.5 : -0.5), x[2]};
        check_jfun("max", f_max, NULL, 3, 2, xm, s);
    }
}

/* ---- model layer ------------------------------------------------------------ */

static void f_density(const void *ctx, const J *x, J *o)
{
    o[0] = hgv_atmosphere_density(ctx, x[0]);
}

/* Inside each USSA76 layer and the upper table (points >= 400 m from any
 * breakpoint, while the stencil spans +-0.1 m), and the exponential model. */
static void test_atmosphere(void **state)
{
    (void)state;
    hgv_atmosphere us = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0}, ex = {HGV_ATMOSPHERE_EXPONENTIAL, 1.225, 7500.0};
    static const double h[] = {3e3, 15e3, 26e3, 40e3, 49e3, 60e3, 78e3, 95e3, 140e3, 400e3};
    double s = 1000.0; /* [m] */
    for (size_t i = 0; i < sizeof h / sizeof h[0]; i++) {
        check_jfun("ussa76 density", f_density, &us, 1, 1, &h[i], &s);
        check_jfun("exponential density", f_density, &ex, 1, 1, &h[i], &s);
    }
}

static void f_heat(const void *ctx, const J *x, J *o) { o[0] = hgv_heating_flux(ctx, x[0], x[1], x[2]); }

static void test_heating(void **state)
{
    (void)state;
    hgv_heating sg = {HGV_HEATING_SUTTON_GRAVES, 1.83e-4, 0.5, HGV_HEATING_SG_EXPONENTS}, sh = {HGV_HEATING_SHUTTLE, 0.0, 1.0, HGV_HEATING_SG_EXPONENTS};
    double s[3] = {1e-4, 1000.0, 0.1}; /* rho [kg/m^3], V [m/s], alpha [rad] */
    for (int t = 0; t < 10; t++) {
        double x[3] = {urand(1e-5, 1e-3), urand(2000, 7500), urand(0.1, 0.7)};
        check_jfun("sutton-graves", f_heat, &sg, 3, 1, x, s);
        check_jfun("shuttle heating", f_heat, &sh, 3, 1, x, s);
    }
}

static void f_aero(const void *ctx, const J *x, J *o) { hgv_aero_coefficients(ctx, x[0], hgv_jet_const(0.0), &o[0], &o[1]); }

static void test_aero(void **state)
{
    (void)state;
    hgv_aero a[3] = {{HGV_AERO_CONSTANT_LD, 2.5, 0, 0, {0}}, {HGV_AERO_POLAR, 0, 0.05, 0.8, {0}},
                     {HGV_AERO_SHUTTLE, 0, 0, 0, {0}}};
    double s = 0.1;
    for (int t = 0; t < 10; t++) {
        double u = urand(0.05, 0.6);
        for (int k = 0; k < 3; k++) check_jfun("aero", f_aero, &a[k], 1, 2, &u, &s);
    }
}

static void f_dyn(const void *ctx, const J *x, J *o)
{
    hgv_dynamics_eval(ctx, x, x + HGV_NX, o, o + HGV_NX);
}

/* Three model combinations covering every branch of hgv_dynamics_eval. */
static void test_dynamics(void **state)
{
    (void)state;
    hgv_model m[3];
    memset(m, 0, sizeof m);
    for (int k = 0; k < 3; k++) {
        m[k].planet = (hgv_planet){6371e3, HGV_GRAVITY_INVERSE_SQUARE, 3.986004418e14, 9.80665, 0.0};
        m[k].vehicle.mass = 1500.0;
        m[k].vehicle.area = 4.0;
        m[k].atmosphere = (hgv_atmosphere){HGV_ATMOSPHERE_EXPONENTIAL, 1.225, 7500.0};
        m[k].vehicle.heating = (hgv_heating){HGV_HEATING_SUTTON_GRAVES, 1.83e-4, 0.5, HGV_HEATING_SG_EXPONENTS};
        m[k].vehicle.aero = (hgv_aero){HGV_AERO_POLAR, 0, 0.05, 0.8, {0}};
    }
    m[1].planet.gravity = HGV_GRAVITY_CONSTANT;
    m[1].vehicle.aero = (hgv_aero){HGV_AERO_CONSTANT_LD, 2.5, 0, 0, {0}};
    m[2].atmosphere.kind = HGV_ATMOSPHERE_USSA76;
    m[2].vehicle.aero = (hgv_aero){HGV_AERO_SHUTTLE, 0, 0, 0, {0}};
    m[2].vehicle.heating = (hgv_heating){HGV_HEATING_SHUTTLE, 0, 1.0, HGV_HEATING_SG_EXPONENTS};
    m[2].vehicle.mass = 92079.0;
    m[2].vehicle.area = 249.9;
    /* h, theta, phi, V, gamma, psi, lift, bank */
    double s[8] = {1e4, 0.1, 0.1, 1e3, 0.1, 0.1, 0.1, 0.1};
    static const double hs[] = {25e3, 42e3, 63e3, 75e3}; /* inside USSA76 layers */
    for (int t = 0; t < 8; t++) {
        double x[8] = {hs[t % 4] + urand(-200, 200), urand(-0.5, 0.5), urand(-0.5, 0.5), urand(2000, 7000),
                       urand(-0.2, 0.1), urand(-1, 1), urand(0.1, 0.5), urand(-1, 1)};
        for (int k = 0; k < 3; k++) check_jfun("dynamics", f_dyn, &m[k], 8, HGV_NX + HGV_NP, x, s);
    }
}

static void f_range(const void *ctx, const J *x, J *o)
{
    const double *p = ctx; /* radius, theta0, phi0, psi0 */
    hgv_range_eval(p[0], p[1], p[2], p[3], x[0], x[1], &o[0], &o[1]);
}

static void test_range(void **state)
{
    (void)state;
    double s[2] = {0.1, 0.1};
    for (int t = 0; t < 10; t++) {
        double p[4] = {6371e3, urand(-1, 1), urand(-0.5, 0.5), urand(-3, 3)};
        double x[2] = {p[1] + urand(0.05, 0.5), p[2] + urand(-0.3, 0.3)};
        check_jfun("range", f_range, p, 2, 2, x, s);
    }
}

/* ---- the transcription ------------------------------------------------------- */

/* Dense matrices from the sparse patterns. */
static void dense_jacobian(hgv_colloc *c, const double *z, int n, int m, double *A)
{
    int nnz = 0;
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    nnz = sz.nnz_jac;
    int *r = malloc(sizeof(int) * (size_t)nnz), *k = malloc(sizeof(int) * (size_t)nnz);
    double *v = malloc(sizeof(double) * (size_t)nnz);
    hgv_colloc_jacobian_structure(c, r, k);
    assert_int_equal(hgv_colloc_eval_jacobian(c, z, v), HGV_OK);
    memset(A, 0, sizeof(double) * (size_t)(n * m));
    for (int q = 0; q < nnz; q++) {
        assert_true(q == 0 || r[q] > r[q - 1] || (r[q] == r[q - 1] && k[q] > k[q - 1])); /* sorted, unique */
        A[r[q] * n + k[q]] = v[q];
    }
    free(r), free(k), free(v);
}

/* Full symmetric Hessian from the lower triangle; mask marks the pattern. */
static void dense_hessian(hgv_colloc *c, const double *z, double of, const double *lam, int n,
                          double *H, char *mask)
{
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    int nnz = sz.nnz_hess;
    int *r = malloc(sizeof(int) * (size_t)nnz), *k = malloc(sizeof(int) * (size_t)nnz);
    double *v = malloc(sizeof(double) * (size_t)nnz);
    hgv_colloc_hessian_structure(c, r, k);
    assert_int_equal(hgv_colloc_eval_hessian(c, z, of, lam, v), HGV_OK);
    memset(H, 0, sizeof(double) * (size_t)(n * n));
    memset(mask, 0, (size_t)(n * n));
    for (int q = 0; q < nnz; q++) {
        assert_true(r[q] >= k[q]); /* lower triangle */
        assert_true(q == 0 || r[q] > r[q - 1] || (r[q] == r[q - 1] && k[q] > k[q - 1]));
        H[r[q] * n + k[q]] = H[k[q] * n + r[q]] = v[q];
        mask[r[q] * n + k[q]] = mask[k[q] * n + r[q]] = 1;
    }
    free(r), free(k), free(v);
}

/* Gradient of the Lagrangian of*grad F + J^T lam. */
static void lagrangian_gradient(hgv_colloc *c, const double *z, double of, const double *lam, int n,
                                int m, double *A, double *out)
{
    assert_int_equal(hgv_colloc_eval_gradient(c, z, out), HGV_OK);
    dense_jacobian(c, z, n, m, A);
    for (int i = 0; i < n; i++) {
        out[i] *= of;
        for (int r = 0; r < m; r++) out[i] += lam[r] * A[r * n + i];
    }
}

static double max_abs(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
    return m;
}

/* Step of the transcription checks' central differences (scaled units). */
static double fd_step = FD_STEP;

/* Gradient and Jacobian against central differences of the objective and
 * constraints; every entry outside the pattern must difference to ~0. */
static void check_first(hgv_colloc *c, double *z, int n, int m)
{
    double *g0 = malloc(sizeof(double) * (size_t)n), *A = malloc(sizeof(double) * (size_t)(n * m));
    double *gp = malloc(sizeof(double) * (size_t)m), *gm = malloc(sizeof(double) * (size_t)m);
    double fp, fm, f0;
    assert_int_equal(hgv_colloc_eval_gradient(c, z, g0), HGV_OK);
    assert_int_equal(hgv_colloc_eval_objective(c, z, &f0), HGV_OK);
    dense_jacobian(c, z, n, m, A);
    double gsize = fmax(max_abs(g0, n), fabs(f0)), asize = max_abs(A, n * m);
    for (int i = 0; i < n; i++) {
        double zi = z[i];
        z[i] = zi + fd_step;
        hgv_colloc_eval_objective(c, z, &fp);
        hgv_colloc_eval_constraints(c, z, gp);
        z[i] = zi - fd_step;
        hgv_colloc_eval_objective(c, z, &fm);
        hgv_colloc_eval_constraints(c, z, gm);
        z[i] = zi;
        double fd = (fp - fm) / (2.0 * fd_step);
        if (fabs(fd - g0[i]) > FD_TOL * gsize) fail_msg("gradient %d: %.12g vs FD %.12g", i, g0[i], fd);
        for (int r = 0; r < m; r++) {
            double fdr = (gp[r] - gm[r]) / (2.0 * fd_step);
            if (fabs(fdr - A[r * n + i]) > FD_TOL * asize)
                fail_msg("jacobian (%d, %d): %.12g vs FD %.12g", r, i, A[r * n + i], fdr);
        }
    }
    free(g0), free(A), free(gp), free(gm);
}

/* Hessian of the Lagrangian against central differences of its gradient. */
static void check_second(hgv_colloc *c, double *z, int n, int m, double of, const double *lam)
{
    double *H = malloc(sizeof(double) * (size_t)(n * n)), *A = malloc(sizeof(double) * (size_t)(n * m));
    double *lp = malloc(sizeof(double) * (size_t)n), *lm = malloc(sizeof(double) * (size_t)n);
    char *mask = malloc((size_t)(n * n));
    dense_hessian(c, z, of, lam, n, H, mask);
    lagrangian_gradient(c, z, of, lam, n, m, A, lp);
    double size = fmax(max_abs(H, n * n), max_abs(lp, n));
    for (int i = 0; i < n; i++) {
        double zi = z[i];
        z[i] = zi + fd_step;
        lagrangian_gradient(c, z, of, lam, n, m, A, lp);
        z[i] = zi - fd_step;
        lagrangian_gradient(c, z, of, lam, n, m, A, lm);
        z[i] = zi;
        for (int j = 0; j < n; j++) {
            double fd = (lp[j] - lm[j]) / (2.0 * fd_step);
            if (fabs(fd - H[i * n + j]) > FD_TOL * size)
                fail_msg("hessian (%d, %d)%s: %.12g vs FD %.12g", i, j,
                         mask[i * n + j] ? "" : " (outside the pattern)", H[i * n + j], fd);
        }
    }
    free(H), free(A), free(lp), free(lm), free(mask);
}

/* 1 at every (row, col) of the Jacobian pattern, row-major m x n. */
static void jacobian_mask(hgv_colloc *c, int n, int m, char *mask)
{
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(c, &sz);
    int *r = malloc(sizeof(int) * (size_t)sz.nnz_jac), *k = malloc(sizeof(int) * (size_t)sz.nnz_jac);
    hgv_colloc_jacobian_structure(c, r, k);
    memset(mask, 0, (size_t)(n * m));
    for (int q = 0; q < sz.nnz_jac; q++) mask[r[q] * n + k[q]] = 1;
    free(r), free(k);
}

/* The structural pattern against the dense blocks of the same jets at z:
 * an entry that the structural pattern leaves out must be exactly zero in
 * the dense matrices (the jets' unused entries are zeros, not small
 * numbers: a pattern that missed a dependency shows here as a non-zero),
 * and an entry in both must have the same value (exactly: the same jets,
 * the same sums with zeros added). */
static void check_pattern(hgv_colloc *c, const double *z, int n, int m, double of, const double *lam)
{
    double *A = malloc(sizeof(double) * (size_t)(n * m)), *Ad = malloc(sizeof(double) * (size_t)(n * m));
    double *H = malloc(sizeof(double) * (size_t)(n * n)), *Hd = malloc(sizeof(double) * (size_t)(n * n));
    char *ja = malloc((size_t)(n * m)), *hm = malloc((size_t)(n * n)), *hmd = malloc((size_t)(n * n));
    hgv_error err;
    assert_int_equal(hgv_colloc_set_dense_pattern(c, 0, &err), HGV_OK); /* dense blocks are the default */
    jacobian_mask(c, n, m, ja);
    dense_jacobian(c, z, n, m, A);
    dense_hessian(c, z, of, lam, n, H, hm);
    hgv_colloc_sizes sp, sd;
    hgv_colloc_get_sizes(c, &sp);
    assert_int_equal(hgv_colloc_set_dense_pattern(c, 1, &err), HGV_OK);
    hgv_colloc_get_sizes(c, &sd);
    assert_true(sp.nnz_jac < sd.nnz_jac && sp.nnz_hess <= sd.nnz_hess);
    dense_jacobian(c, z, n, m, Ad);
    dense_hessian(c, z, of, lam, n, Hd, hmd);
    assert_int_equal(hgv_colloc_set_dense_pattern(c, 0, &err), HGV_OK);
    for (int q = 0; q < n * m; q++)
        if (ja[q] ? Ad[q] != A[q] : Ad[q] != 0.0)
            fail_msg("jacobian (%d, %d)%s: dense %.17g, structural %.17g", q / n, q % n,
                     ja[q] ? "" : " (outside the pattern)", Ad[q], A[q]);
    for (int q = 0; q < n * n; q++)
        if (hm[q] ? Hd[q] != H[q] : Hd[q] != 0.0)
            fail_msg("hessian (%d, %d)%s: dense %.17g, structural %.17g", q / n, q % n,
                     hm[q] ? "" : " (outside the pattern)", Hd[q], H[q]);
    free(A), free(Ad), free(H), free(Hd), free(ja), free(hm), free(hmd);
}

/* First and second derivatives and the pattern of c at 3 random points
 * (variables in -1 .. 1, the last ntime, the durations, in 0.2 .. 0.8)
 * with random multipliers in -2 .. 2. */
static void check_random_points(hgv_colloc *c, int n, int m, int ntime)
{
    double *z = malloc(sizeof(double) * (size_t)n), *lam = malloc(sizeof(double) * (size_t)m);
    for (int t = 0; t < 3; t++) {
        for (int i = 0; i < n; i++) z[i] = urand(-1.0, 1.0);
        for (int k = 0; k < ntime; k++) z[n - ntime + k] = urand(0.2, 0.8);
        for (int r = 0; r < m; r++) lam[r] = urand(-2.0, 2.0);
        check_first(c, z, n, m);
        check_second(c, z, n, m, urand(0.5, 2.0), lam);
        check_pattern(c, z, n, m, urand(0.5, 2.0), lam);
    }
    free(z), free(lam);
}

static void check_transcription(hgv_method method)
{
    hgv_ocp o;
    toy_setup(&o);
    static const double mesh[5] = {0.0, 0.15, 0.45, 0.7, 1.0}; /* non-uniform */
    hgv_colloc *c = NULL;
    hgv_error err;
    assert_int_equal(hgv_colloc_create(&o, method, 4, mesh, &c, &err), HGV_OK);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    int n = s.nvars, m = s.ncons;
    check_random_points(c, n, m, 1); /* tf */
    hgv_colloc_free(&c);
}

static void test_transcription_trapezoidal(void **state)
{
    (void)state;
    check_transcription(HGV_METHOD_TRAPEZOIDAL);
}
static void test_transcription_hs(void **state)
{
    (void)state;
    check_transcription(HGV_METHOD_HERMITE_SIMPSON);
}
static void test_transcription_hs_mean(void **state)
{
    (void)state;
    check_transcription(HGV_METHOD_HERMITE_SIMPSON_MEAN);
}
/* Radau: degree 1 (one point per segment, its end's control shared with
 * the point before), 3 and 5 (dense d x (d + 1) differentiation blocks). */
static void test_transcription_radau(void **state)
{
    (void)state;
    for (int d = 1; d <= 5; d += 2) check_transcription(hgv_method_radau(d));
}

/* Three phases of the toy OCP (colloc.h, "Phases") on 2, 3 and 2
 * intervals, the middle one on a non-uniform mesh, with their own duration
 * scales, path bounds and end-point functions (the last phase's Mayer term
 * only, every phase's Lagrange integral): the shared boundary nodes, the
 * durations in the defects and the end times d_1 + ... + d_k in the
 * end-point functions, against central differences at random points. */
static void check_phase_transcription_hp(hgv_method method, const int *const *degree)
{
    hgv_ocp o[3];
    for (int k = 0; k < 3; k++) toy_setup(&o[k]);
    o[1].t_scale = 2.5, o[2].t_scale = 6.0;
    o[1].x0_lo[0] = -INFINITY, o[1].x0_hi[0] = INFINITY; /* a later phase starts free */
    o[2].x0_lo[0] = -INFINITY, o[2].x0_hi[0] = INFINITY;
    o[1].nend = 1, o[1].path_hi[1] = 2.0;
    static const double m1[4] = {0.0, 0.2, 0.65, 1.0};
    const double *mesh[3] = {NULL, m1, NULL};
    int N[3] = {2, 3, 2};
    hgv_colloc *c = NULL;
    hgv_error err;
    if (hgv_colloc_create_degrees(3, o, method, N, mesh, degree, &c, &err)) fail_msg("%s", err.message);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    int n = s.nvars, m = s.ncons, np = hgv_method_points(method); /* points per interval */
    int pk[3] = {N[0] * np, N[1] * np, N[2] * np}; /* each phase's points but its end */
    for (int k = 0; k < 3 && degree; k++)
        for (int j = 0, q = pk[k] = 0; j < N[k]; j++) pk[k] = q += degree[k] ? degree[k][j] : np;
    assert_int_equal(s.intervals, 7);
    assert_int_equal(s.npoints, pk[0] + pk[1] + pk[2] + 1); /* each boundary once */
    assert_int_equal(m, (pk[0] + pk[1] + pk[2]) * 3 + ((pk[0] + 1) + (pk[1] + 1) + (pk[2] + 1)) * 2 + 2 + 1 + 2);
    if (hgv_method_degree(method)) /* Radau: every point's controls but the end's, and 3 durations */
        assert_int_equal(n, s.npoints * 3 + (s.npoints - 1) * 2 + 3);
    check_random_points(c, n, m, 3); /* the durations */
    hgv_colloc_free(&c);
}

static void check_phase_transcription(hgv_method method)
{
    check_phase_transcription_hp(method, NULL);
}

static void test_phases_trapezoidal(void **state)
{
    (void)state;
    check_phase_transcription(HGV_METHOD_TRAPEZOIDAL);
}
static void test_phases_hs(void **state)
{
    (void)state;
    check_phase_transcription(HGV_METHOD_HERMITE_SIMPSON);
}
static void test_phases_hs_mean(void **state)
{
    (void)state;
    check_phase_transcription(HGV_METHOD_HERMITE_SIMPSON_MEAN);
}
/* Radau: a boundary point starts the next phase's first segment (its
 * control that phase's), only the last phase's end shares a control. */
static void test_phases_radau(void **state)
{
    (void)state;
    for (int d = 1; d <= 5; d += 2) check_phase_transcription(hgv_method_radau(d));
}

/* An hp mesh: every phase's intervals of their own degrees (1 to 6), the
 * middle phase's method degree (NULL). */
static void test_phases_radau_hp(void **state)
{
    (void)state;
    static const int d0[2] = {2, 6}, d2[2] = {1, 4};
    const int *degree[3] = {d0, NULL, d2};
    check_phase_transcription_hp(hgv_method_radau(3), degree);
}

/* The re-entry transcription (entry.c) as the solver sees it: gradient,
 * Jacobian and Hessian against central differences over every NLP
 * variable at the straight-line guess plus noise of 1e-2 (scaled units),
 * Hermite-Simpson on 3 intervals; an entry outside the pattern must
 * difference to ~0. Two vehicles: HGV-A1 (polar, Sutton-Graves, no active
 * limit) and Betts' Shuttle with the heat limit (angle-of-attack
 * polynomials, the Shuttle heating formula, a path constraint). Step 1e-5
 * instead of 1e-4: the re-entry functions' third derivatives make the
 * O(h^2) truncation error of the 1e-4 step, h^2 |f'''| / 6 with |f'''| ~
 * (R / H) |f''| ~ 1e3 |f''| (the density's exp(-h / H) in an altitude
 * scaled by a length ~R; the final speed's diagonal): 1.5e-6 of the Hessian's size,
 * above FD_TOL; at 1e-5 it is 100
 * times smaller and the rounding error (1e-16 |L| / h) stays near 1e-9. */
/* Edits the problem after reading it (NULL: none), and the step. */
static void (*problem_edit)(hgv_problem *p);
static double entry_fd_step = 1e-5;

static void check_entry_transcription_w(const char *file, double rate_weight)
{
    char path[512];
    snprintf(path, sizeof path, HGV_SOURCE_DIR "/problems/%s", file);
    hgv_problem *p = malloc(sizeof *p);
    hgv_entry *e = malloc(sizeof *e);
    hgv_error err;
    hgv_ocp o;
    assert_int_equal(hgv_problem_read(path, p, &err), HGV_OK);
    if (rate_weight > 0.0) p->control_rate_weight = rate_weight;
    if (problem_edit) problem_edit(p);
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, &o, &err), HGV_OK);
    hgv_colloc *c = NULL;
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, 3, NULL, &c, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess_straight_line(p, e, c, &err), HGV_OK);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    int n = s.nvars, m = s.ncons;
    double *z0 = malloc(sizeof(double) * (size_t)n), *z = malloc(sizeof(double) * (size_t)n);
    double *lam = malloc(sizeof(double) * (size_t)m);
    hgv_colloc_get_guess(c, z0);
    fd_step = entry_fd_step;
    for (int t = 0; t < 2; t++) {
        for (int i = 0; i < n; i++) z[i] = z0[i] + urand(-1e-2, 1e-2);
        for (int r = 0; r < m; r++) lam[r] = urand(-2.0, 2.0);
        check_first(c, z, n, m);
        check_second(c, z, n, m, urand(0.5, 2.0), lam);
    }
    /* the pattern at points spread 0.2 (scaled) about the guess: other
     * table cells, bands and layers than the guess's */
    for (int t = 0; t < 4; t++) {
        for (int i = 0; i < n; i++) z[i] = z0[i] * (1.0 + urand(-0.2, 0.2)) + urand(-0.05, 0.05);
        for (int r = 0; r < m; r++) lam[r] = urand(-2.0, 2.0);
        check_pattern(c, z, n, m, urand(0.5, 2.0), lam);
    }
    fd_step = FD_STEP;
    free(z0), free(z), free(lam);
    hgv_colloc_free(&c);
    free(e), free(p);
}

static void check_entry_transcription(const char *file) { check_entry_transcription_w(file, 0.0); }

/* Keep-out zones with ceilings whose smoothing band holds guess points (the
 * 7 points of 3 HS intervals descend 80 -> 25 km by 9.17 km: 61.67 km lies
 * halfway up zone b's band from 61.17 km, 43.33 km a third up zone a's from
 * 43 km), and the equilibrium-glide constraint. The band is 1 km in an
 * altitude scaled by 80 km: the smootherstep's third derivative in scaled
 * units is ~(80)^3 x 60 x 2 / (1 - cos) ~ 1e10 relative, so the 1e-5 step's
 * truncation error (h^2 f''' / 6) reaches 2e-6 of the Jacobian; a 1e-6 step
 * brings it to 2e-8, with rounding (1e-16 |f| / h) at 3e-8. */
static void zones_and_equilibrium(hgv_problem *p)
{
    p->zones[0].ceiling = 43.0e3;
    p->zones[1].ceiling = 61.167e3;
    p->equilibrium_glide = 0.1;
}

/* Both zones held on a side (entry.h, "Holding a side"): their side constraints too. */
static void zones_held(hgv_problem *p)
{
    p->zones[0].pass = HGV_PASS_LEFT;
    p->zones[1].pass = HGV_PASS_RIGHT;
}

static void test_transcription_entry(void **state)
{
    (void)state;
    check_entry_transcription("hgv-a1-max-range.ini");
    check_entry_transcription("shuttle-max-crossrange-heat.ini");
    /* rate limits: the controls as states, their rates the controls; and the rate penalty */
    check_entry_transcription("shuttle-max-crossrange-rate.ini");
    check_entry_transcription_w("hgv-a1-max-range.ini", 0.5);
    check_entry_transcription("hgv-a1-keep-out.ini"); /* two zones, no ceiling */
    problem_edit = zones_and_equilibrium;
    entry_fd_step = 1e-6;
    check_entry_transcription("hgv-a1-keep-out.ini");
    entry_fd_step = 1e-5;
    problem_edit = zones_held;
    check_entry_transcription("hgv-a1-keep-out.ini");
    check_entry_transcription_w("shuttle-max-crossrange-rate.ini", 0.0); /* equilibrium with control states */
    problem_edit = NULL;
}

/* ---- one pattern on every branch ---------------------------------------------- */

/* The transcription takes each function's derivative pattern from one
 * evaluation (collocation.c, "pattern"), so every branch the model takes on
 * a value must give the same masks (jet.h). Each function is evaluated on
 * every side of each of its branches and the masks compared exactly. */
static void same_pattern(const J *ref, const J *a, const char *what, double at)
{
    if (a->gm != ref->gm || a->hm != ref->hm)
        fail_msg("%s at %g: pattern gm %#x hm %#llx, at the first point gm %#x hm %#llx", what, at, a->gm, a->hm,
                 ref->gm, ref->hm);
}

/* Jets x[HGV_NX] (variables 0 .. HGV_NX - 1) and c[HGV_NU] (the next ones)
 * of n = HGV_NX + HGV_NU at altitude h, elsewhere a glide state. */
static void glide_state(double h, J *x, J *c)
{
    static const double x0[HGV_NX] = {0.0, 0.3, 0.1, 5000.0, -0.02, 0.4}, c0[HGV_NU] = {0.2, 0.5};
    int n = HGV_NX + HGV_NU;
    for (int i = 0; i < HGV_NX; i++) x[i] = hgv_jet_var(i == HGV_X_H ? h : x0[i], i, n);
    for (int i = 0; i < HGV_NU; i++) c[i] = hgv_jet_var(c0[i], HGV_NX + i, n);
}

/* The pattern of zone z (z >= 0) or of the equilibrium glide (z < 0) below
 * its band [h0, h0 + b], in it and above it. */
static void check_band(const hgv_entry *e, int z, double h0, double b)
{
    J x[HGV_NX], c[HGV_NU], ref = hgv_jet_const(0.0);
    const double at[3] = {h0 - 5e3, h0 + 0.5 * b, h0 + b + 5e3};
    for (int i = 0; i < 3; i++) {
        glide_state(at[i], x, c);
        J g = z >= 0 ? hgv_entry_zone_eval(e, z, x) : hgv_entry_equilibrium_eval(e, x, c);
        if (i == 0) ref = g;
        else same_pattern(&ref, &g, z >= 0 ? "zone" : "equilibrium glide", at[i]);
    }
}

/* The pattern of zone z's side constraint (entry.h, "Holding a side") in
 * the fence, its band and beyond (along-track x = 0, halfway, past it, on
 * the wrong side), each below, in and above the ceiling's band. */
static void check_side(const hgv_entry *e, int z)
{
    J x[HGV_NX], c[HGV_NU], ref = hgv_jet_const(0.0);
    double a = e->zone[z].fence_in, b = e->zone[z].fence_out, y = -1.2 * b;
    const double xs[3] = {0.0, sqrt(0.5 * (a * a + b * b)), 1.5 * b};
    const double hs[3] = {e->zone[z].ceiling - 5e3, e->zone[z].ceiling + 0.5 * e->zone[z].band,
                          e->zone[z].ceiling + e->zone[z].band + 5e3};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const double *Z = e->zone[z].centre, *A = e->zone[z].along, *C = e->zone[z].cross;
            double w = sqrt(1.0 - xs[i] * xs[i] - y * y), q[3];
            for (int k = 0; k < 3; k++)
                q[k] = w * Z[k] + xs[i] * A[k] + e->zone[z].side * y * C[k];
            glide_state(hs[j], x, c);
            x[HGV_X_THETA].v = atan2(q[1], q[0]);
            x[HGV_X_PHI].v = asin(q[2]);
            J g = hgv_entry_zone_side_eval(e, z, x);
            if (i == 0 && j == 0) ref = g;
            else same_pattern(&ref, &g, "zone side", xs[i]);
        }
}

/* Reads problems/<file>, edits it (edit may be NULL) and sets up its OCP. */
static void read_setup(const char *file, void (*edit)(hgv_problem *), hgv_problem *p, hgv_entry *e, hgv_ocp *o)
{
    char path[512];
    hgv_error err;
    snprintf(path, sizeof path, HGV_SOURCE_DIR "/problems/%s", file);
    if (hgv_problem_read(path, p, &err)) fail_msg("%s: %s", path, err.message);
    if (edit) edit(p);
    if (hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, o, &err)) fail_msg("%s: %s", path, err.message);
}

static void test_pattern_branches(void **state)
{
    (void)state;
    hgv_problem *p = malloc(sizeof *p);
    hgv_entry *e = malloc(sizeof *e);
    hgv_ocp o;
    read_setup("cavh-max-range.ini", NULL, p, e, &o);
    const hgv_model *m = &e->model;
    assert_int_equal(m->atmosphere.kind, HGV_ATMOSPHERE_USSA76);
    int nu;
    const double *rows = hgv_ussa76_upper_rows(&nu);
    /* the layers, their rounded corners (11 km), the 86 km switch, the upper
     * table and beyond its last row (isothermal) */
    const double hs[] = {5e3, 11e3, 47e3, 85e3, 86e3, 87e3, 150e3, rows[3 * (nu - 1)] - 1e3, rows[3 * (nu - 1)] + 50e3};
    J a0 = hgv_atmosphere_sound_speed(&m->atmosphere, hgv_jet_var(hs[0], 0, 1));
    J r0 = hgv_atmosphere_density(&m->atmosphere, hgv_jet_var(hs[0], 0, 1));
    for (size_t i = 1; i < sizeof hs / sizeof hs[0]; i++) {
        J a = hgv_atmosphere_sound_speed(&m->atmosphere, hgv_jet_var(hs[i], 0, 1));
        J r = hgv_atmosphere_density(&m->atmosphere, hgv_jet_var(hs[i], 0, 1));
        same_pattern(&a0, &a, "sound speed", hs[i]);
        same_pattern(&r0, &r, "density", hs[i]);
    }
    /* the aerodynamic table: inside its cells and beyond each end of both axes */
    const hgv_aero_table *t = &m->vehicle.aero.table;
    assert_int_equal(m->vehicle.aero.kind, HGV_AERO_TABLE);
    double ms[3] = {t->mach[0] - 1.0, 0.5 * (t->mach[1] + t->mach[2]), t->mach[t->nm - 1] + 2.0};
    double as[3] = {t->alpha[0] - 0.05, 0.5 * (t->alpha[1] + t->alpha[2]), t->alpha[t->na - 1] + 0.05};
    J cl0, cd0;
    hgv_aero_coefficients(&m->vehicle.aero, hgv_jet_var(as[1], 0, 2), hgv_jet_var(ms[1], 1, 2), &cl0, &cd0);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            J cl, cd;
            hgv_aero_coefficients(&m->vehicle.aero, hgv_jet_var(as[j], 0, 2), hgv_jet_var(ms[i], 1, 2), &cl, &cd);
            same_pattern(&cl0, &cl, "C_L (Mach)", ms[i]);
            same_pattern(&cd0, &cd, "C_D (alpha)", as[j]);
        }
    /* keep-out zones with ceilings, and the equilibrium glide: below the
     * band, in it, above it */
    read_setup("hgv-a1-keep-out.ini", zones_and_equilibrium, p, e, &o);
    assert_true(e->nzones == 2 && isfinite(e->equilibrium_altitude));
    for (int z = 0; z < e->nzones; z++) check_band(e, z, e->zone[z].ceiling, e->zone[z].band);
    check_band(e, -1, e->equilibrium_altitude, 5.0 * HGV_ENTRY_ZONE_BAND);
    /* and with their sides held: the fence's band, and its opening above the ceiling */
    zones_and_equilibrium(p);
    zones_held(p);
    if (hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, &o, NULL)) fail_msg("setup with held sides");
    for (int z = 0; z < e->nzones; z++) {
        assert_int_not_equal(e->zone[z].side, 0);
        check_side(e, z);
    }
    free(e), free(p);
}

/* The model equations' arena (src/model/jet_arena.h). The heaviest model,
 * CAV-H's (US76 with its rounded speed of sound, tabulated aerodynamics),
 * on a rotating planet, in all ten jet variables, at altitudes where the
 * rounding bands overlap and in every layer, uses at most half the slots;
 * and an arena run out of slots gives NaN outputs (which the transcription
 * refuses as a failed evaluation), never a write past its slots. */
static void test_arena(void **state)
{
    (void)state;
    hgv_problem *p = malloc(sizeof *p);
    hgv_entry *e = malloc(sizeof *e);
    hgv_ocp o;
    read_setup("cavh-max-range.ini", NULL, p, e, &o);
    hgv_model m = e->model;
    m.planet.rotation_rate = 7.292115e-5;
    assert_int_equal(m.vehicle.aero.kind, HGV_AERO_TABLE);
    const double hs[] = {2e3, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, 84e3, 85e3, 86e3, 87e3, 90e3, 110e3, 150e3};
    for (size_t k = 0; k < sizeof hs / sizeof hs[0]; k++) {
        double xv[HGV_NX] = {hs[k], 0.1, 0.2, 3000.0, -0.02, 0.7}, uv[HGV_NU] = {0.2, 0.4};
        J x[HGV_NX], u[HGV_NU], f[HGV_NX], q[HGV_NP];
        for (int i = 0; i < HGV_NX; i++) x[i] = hgv_jet_var(xv[i], i, HGV_JET_MAX);
        for (int i = 0; i < HGV_NU; i++) u[i] = hgv_jet_var(uv[i], HGV_NX + i, HGV_JET_MAX);
        hgv_dynamics_eval(&m, x, u, f, q);
        for (int i = 0; i < HGV_NX; i++) assert_true(isfinite(f[i].v));
        for (int i = 0; i < HGV_NP; i++) assert_true(isfinite(q[i].v));
    }
    int used = hgv_arena_high_water();
    print_message("arena: %d of %d slots\n", used, HGV_ARENA_SLOTS);
    assert_true(used > 0 && 2 * used <= HGV_ARENA_SLOTS);
    HGV_ARENA_OPEN(ar);
    hgv_jref r = NULL;
    for (int i = 0; i <= HGV_ARENA_SLOTS; i++) r = hgv_jr_const(1.0);
    assert_true(ar.overflow && ar.used == HGV_ARENA_SLOTS);
    assert_true(isnan(hgv_arena_out(&ar, r).v));
    HGV_ARENA_CLOSE(ar);
    free(e), free(p);
}

/* The waypoint legs (entry_phases.c) of problems/cavh-waypoints.ini as the
 * solver sees them: three phases of 4 intervals (the split of 9 by leg
 * length, at least 4 each), the waypoints' chord^2 end-point constraints
 * and the last leg's total-time constraint, at the piecewise great-circle
 * guess plus noise, against central differences as above. */
static void test_transcription_waypoints(void **state)
{
    (void)state;
    hgv_problem *p = malloc(sizeof *p);
    hgv_entry *e = malloc(sizeof *e);
    hgv_error err;
    hgv_ocp o;
    read_setup("cavh-waypoints.ini", NULL, p, e, &o);
    assert_int_equal(p->nwaypoints, 2);
    hgv_colloc *c = NULL;
    if (hgv_entry_create_legs(p, 9, HGV_METHOD_HERMITE_SIMPSON, e, &o, &c, &err)) fail_msg("%s", err.message);
    assert_int_equal(hgv_colloc_get_nphases(c), 3);
    for (int k = 0; k < 3; k++)
        assert_int_equal(hgv_colloc_get_phase_intervals(c, k), 4);
    assert_int_equal(hgv_entry_guess_legs(p, e, c, &err), HGV_OK);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    int n = s.nvars, m = s.ncons;
    double *z0 = malloc(sizeof(double) * (size_t)n), *z = malloc(sizeof(double) * (size_t)n);
    double *lam = malloc(sizeof(double) * (size_t)m);
    hgv_colloc_get_guess(c, z0);
    fd_step = 1e-5;
    for (int t = 0; t < 2; t++) {
        for (int i = 0; i < n; i++) z[i] = z0[i] + urand(-1e-2, 1e-2);
        for (int r = 0; r < m; r++) lam[r] = urand(-2.0, 2.0);
        check_first(c, z, n, m);
        check_second(c, z, n, m, urand(0.5, 2.0), lam);
    }
    fd_step = FD_STEP;
    free(z0), free(z), free(lam);
    hgv_colloc_free(&c);
    free(e), free(p);
}

/* Sizes of the separated and mean HS forms (design.md: the Shuttle at
 * N = 100 with HS has 201 * (6 + 2) + 1 = 1609 variables). */
static void test_sizes(void **state)
{
    (void)state;
    hgv_ocp o;
    toy_setup(&o); /* nx 3, nu 2, npath 2, nend 2 */
    hgv_colloc *c;
    hgv_colloc_sizes s;
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, 100, NULL, &c, NULL), HGV_OK);
    hgv_colloc_get_sizes(c, &s);
    assert_int_equal(s.npoints, 201);
    assert_int_equal(s.nvars, 201 * 5 + 1);
    assert_int_equal(s.ncons, 2 * 100 * 3 + 201 * 2 + 2);
    hgv_colloc_free(&c);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON_MEAN, 100, NULL, &c, NULL), HGV_OK);
    hgv_colloc_get_sizes(c, &s);
    assert_int_equal(s.nvars, 201 * 3 + 101 * 2 + 1);
    hgv_colloc_free(&c);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_TRAPEZOIDAL, 100, NULL, &c, NULL), HGV_OK);
    hgv_colloc_get_sizes(c, &s);
    assert_int_equal(s.nvars, 101 * 5 + 1);
    assert_int_equal(s.ncons, 100 * 3 + 101 * 2 + 2);
    hgv_colloc_free(&c);
}

/* ---- Ipopt's derivative checker ----------------------------------------------- */

static hgv_solver_option str_option(const char *name, const char *value)
{
    hgv_solver_option o;
    memset(&o, 0, sizeof o);
    snprintf(o.name, sizeof o.name, "%s", name);
    o.type = HGV_OPT_STR;
    snprintf(o.sval, sizeof o.sval, "%s", value);
    return o;
}

static hgv_solver_option int_option(const char *name, long v)
{
    hgv_solver_option o;
    memset(&o, 0, sizeof o);
    snprintf(o.name, sizeof o.name, "%s", name);
    o.type = HGV_OPT_INT;
    o.ival = v;
    return o;
}

/* Run derivative_test = second-order at the default guess (max_iter 0);
 * returns 1 when Ipopt's report says "No errors detected by derivative
 * checker.", 0 when it reports errors; fails if neither line is there. */
static int ipopt_checker_clean(const hgv_ocp *o, hgv_method method)
{
    char path[] = "/tmp/hgv_dertest_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    hgv_solver_option opt[5] = {str_option("derivative_test", "second-order"), str_option("output_file", path),
                                int_option("file_print_level", 5), int_option("max_iter", 0),
                                str_option("derivative_test_print_all", "no")};
    hgv_colloc *c;
    hgv_colloc_result r;
    assert_int_equal(hgv_colloc_create(o, method, 5, NULL, &c, NULL), HGV_OK);
    hgv_colloc_solve(c, opt, 5, &r, NULL);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int clean = 0, errors = 0;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "No errors detected by derivative checker")) clean = 1;
        if (strstr(line, "Derivative checker detected")) errors = 1;
    }
    fclose(f);
    remove(path);
    assert_true(clean != errors);
    return clean;
}

static void test_ipopt_derivative_checker(void **state)
{
    (void)state;
    hgv_ocp o;
    toy_setup(&o);
    for (int m = 0; m < 3; m++) assert_true(ipopt_checker_clean(&o, (hgv_method)m));
    assert_true(ipopt_checker_clean(&o, hgv_method_radau(3)));
}

/* The checker (and this test's reading of it) does catch a wrong derivative:
 * the toy dynamics with d f0 / d x0 off by 0.5. */
static int wrong_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    toy_dynamics(ctx, x, u, f, path, lag);
    if (f[0].n > 0) f[0].g[0] += 0.5;
    return 0;
}

static void test_ipopt_checker_catches_error(void **state)
{
    (void)state;
    hgv_ocp o;
    toy_setup(&o);
    o.dynamics = wrong_dynamics;
    assert_false(ipopt_checker_clean(&o, HGV_METHOD_HERMITE_SIMPSON));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jet_ops),
        cmocka_unit_test(test_atmosphere),
        cmocka_unit_test(test_heating),
        cmocka_unit_test(test_aero),
        cmocka_unit_test(test_dynamics),
        cmocka_unit_test(test_range),
        cmocka_unit_test(test_sizes),
        cmocka_unit_test(test_transcription_trapezoidal),
        cmocka_unit_test(test_phases_trapezoidal),
        cmocka_unit_test(test_phases_hs),
        cmocka_unit_test(test_phases_hs_mean),
        cmocka_unit_test(test_phases_radau),
        cmocka_unit_test(test_phases_radau_hp),
        cmocka_unit_test(test_transcription_hs),
        cmocka_unit_test(test_transcription_hs_mean),
        cmocka_unit_test(test_transcription_radau),
        cmocka_unit_test(test_transcription_entry),
        cmocka_unit_test(test_transcription_waypoints),
        cmocka_unit_test(test_pattern_branches),
        cmocka_unit_test(test_arena),
        cmocka_unit_test(test_ipopt_derivative_checker),
        cmocka_unit_test(test_ipopt_checker_catches_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
