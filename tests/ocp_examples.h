/* Small optimal control problems with known answers, shared by the
 * collocation and derivative tests (header-only, static). */
#ifndef HGV_TEST_OCP_EXAMPLES_H
#define HGV_TEST_OCP_EXAMPLES_H

#include <math.h>

#include "hgvopt/colloc.h"

typedef hgv_jet J;

/* ---- Bryson-Denham (Bryson & Ho, Applied Optimal Control, sec. 3.11) ------
 * min 1/2 int_0^1 u^2 dt, x' = v, v' = u, x(0) = 0, v(0) = 1, x(1) = 0,
 * v(1) = -1, path constraint x <= l. For l <= 1/6 the constraint is active
 * on [3l, 1 - 3l] and J* = 4 / (9 l); on [0, 3l] u = -2/(3l) (1 - t/(3l)). */
static inline int bd_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx;
    f[0] = x[1];
    f[1] = u[0];
    if (path) path[0] = x[0];
    if (lag) *lag = hgv_jet_scale(hgv_jet_sq(u[0]), 0.5);
    return 0;
}

static inline void bd_setup(hgv_ocp *o, double l)
{
    hgv_ocp_init(o, 2, 1, 1, 0);
    o->dynamics = bd_dynamics;
    o->has_lagrange = 1;
    o->x0_lo[0] = o->x0_hi[0] = 0.0;
    o->x0_lo[1] = o->x0_hi[1] = 1.0;
    o->xf_lo[0] = o->xf_hi[0] = 0.0;
    o->xf_lo[1] = o->xf_hi[1] = -1.0;
    o->path_hi[0] = l;
    o->tf_lo = o->tf_hi = 1.0;
}

/* ---- brachistochrone ---------------------------------------------------------
 * min tf, x' = v sin(theta), y' = v cos(theta) (y down), v' = g cos(theta),
 * from rest at the origin to (xf, yf). The optimum is the cycloid
 * x = a (p - sin p), y = a (1 - cos p) through the end point, reached at
 * p = pf in tf = pf sqrt(a / g). */
#define BR_G 9.81
#define BR_A 1.0
#define BR_PF 2.0

static inline int br_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx, (void)path, (void)lag;
    J s = hgv_jet_sin(u[0]), c = hgv_jet_cos(u[0]);
    f[0] = hgv_jet_mul(x[2], s);
    f[1] = hgv_jet_mul(x[2], c);
    f[2] = hgv_jet_scale(c, BR_G);
    return 0;
}

static inline int br_mayer(void *ctx, const J *xf, J tf, J *phi)
{
    (void)ctx, (void)xf;
    phi[0] = tf;
    return 0;
}

static inline double br_tf_exact(void) { return BR_PF * sqrt(BR_A / BR_G); }

static inline void br_setup(hgv_ocp *o)
{
    hgv_ocp_init(o, 3, 1, 0, 0);
    o->dynamics = br_dynamics;
    o->mayer = br_mayer;
    for (int i = 0; i < 3; i++) o->x0_lo[i] = o->x0_hi[i] = 0.0;
    o->xf_lo[0] = o->xf_hi[0] = BR_A * (BR_PF - sin(BR_PF));
    o->xf_lo[1] = o->xf_hi[1] = BR_A * (1.0 - cos(BR_PF));
    o->u_lo[0] = -0.5;
    o->u_hi[0] = M_PI;
    o->tf_lo = 0.05;
    o->tf_hi = 10.0;
}

/* ---- a problem that exercises every term ------------------------------------
 * Nonlinear in every variable, with path functions, a Lagrange integrand, a
 * Mayer term depending on tf, end-point constraints, and scales != 1; it is
 * only used for derivative checks, so its optimum does not matter. */
static inline int toy_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx;
    f[0] = hgv_jet_add(hgv_jet_mul(x[1], hgv_jet_cos(u[0])), hgv_jet_scale(hgv_jet_sq(x[2]), 0.1));
    f[1] = hgv_jet_sub(hgv_jet_mul(hgv_jet_sin(x[0]), u[1]), hgv_jet_scale(hgv_jet_mul(x[1], x[2]), 0.3));
    f[2] = hgv_jet_sub(hgv_jet_mul(hgv_jet_exp(hgv_jet_scale(x[0], 0.2)), hgv_jet_mul(u[0], u[1])),
                       hgv_jet_scale(x[2], 0.5));
    if (path) {
        path[0] = hgv_jet_add(hgv_jet_sq(x[0]), hgv_jet_mul(u[0], u[1]));
        path[1] = hgv_jet_sqrt(hgv_jet_addc(hgv_jet_add(hgv_jet_sq(x[1]), hgv_jet_sq(u[1])), 1.0));
    }
    if (lag)
        *lag = hgv_jet_add(hgv_jet_scale(hgv_jet_add(hgv_jet_sq(u[0]), hgv_jet_sq(u[1])), 0.5),
                           hgv_jet_scale(hgv_jet_mul(x[0], x[2]), 0.1));
    return 0;
}

static inline int toy_mayer(void *ctx, const J *xf, J tf, J *phi)
{
    (void)ctx; /* x0^2 + tf x1 + 0.1 tf^2 */
    phi[0] = hgv_jet_add(hgv_jet_add(hgv_jet_sq(xf[0]), hgv_jet_mul(tf, xf[1])),
                         hgv_jet_scale(hgv_jet_sq(tf), 0.1));
    return 0;
}

static inline int toy_endpoint(void *ctx, const J *xf, J tf, J *e)
{
    (void)ctx; /* x0 x2 + sin(tf), x1 */
    e[0] = hgv_jet_add(hgv_jet_mul(xf[0], xf[2]), hgv_jet_sin(tf));
    e[1] = xf[1];
    return 0;
}

static inline void toy_setup(hgv_ocp *o)
{
    static const double xs[3] = {2.0, 0.5, 3.0}, us[2] = {1.5, 0.7}, ps[2] = {2.0, 3.0};
    hgv_ocp_init(o, 3, 2, 2, 2);
    o->dynamics = toy_dynamics;
    o->mayer = toy_mayer;
    o->endpoint = toy_endpoint;
    o->has_lagrange = 1;
    for (int i = 0; i < 3; i++) o->x_scale[i] = xs[i];
    for (int i = 0; i < 2; i++) o->u_scale[i] = us[i], o->path_scale[i] = ps[i];
    o->end_scale[0] = 5.0;
    o->t_scale = 4.0;
    o->obj_scale = 7.0;
    o->x0_lo[0] = o->x0_hi[0] = 0.5;
    o->u_lo[0] = -2.0;
    o->u_hi[0] = 2.0;
    o->path_hi[0] = 3.0;
    o->end_lo[0] = -1.0;
    o->end_hi[0] = 1.0;
    o->end_lo[1] = o->end_hi[1] = 0.2;
    o->tf_lo = 0.5;
    o->tf_hi = 3.0;
}

#endif
