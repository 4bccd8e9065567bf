/* hgvopt — second-order jets: a value with its exact gradient and Hessian.
 *
 * Every model equation in hgvopt (gravity, atmosphere, aerodynamics, heating,
 * dynamics, path quantities) is written once, in jet arithmetic. The RK4
 * simulator evaluates it with n = 0 (value only); the collocation NLP seeds
 * n state/control variables and reads exact first and second derivatives
 * from the same code. There is no second copy of any equation.
 *
 * A jet in n variables holds
 *   v            value
 *   g[i]         dv/dz_i,              0 <= i < n
 *   h[HGV_JET_IDX(i,j)]  d2v/dz_i dz_j, 0 <= j <= i < n (lower triangle).
 * A constant has n = 0. Binary operations take operands of equal n, or one
 * constant (n = 0). Entries at or beyond n are not read.
 *
 * Structural pattern: gm has bit i when g[i] can be non-zero, hm bit
 * HGV_JET_IDX(i, j) when h[HGV_JET_IDX(i, j)] can; every other entry below
 * n is exactly zero, and hm only holds pairs of gm's variables. Each
 * operation sets them from its operands' (a product a b gets a's and b's
 * plus the cross pairs, a nonlinear f(a) every pair of a's variables),
 * whatever the values, and does arithmetic on those entries only: the
 * masks are the dependency pattern of the computation as written, and the
 * cost of an operation grows with its operands' variables, not with n.
 * A computation that branches on a value gives each branch the union of
 * the branches' patterns with hgv_jet_widen.
 */
#ifndef HGVOPT_JET_H
#define HGVOPT_JET_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_JET_MAX 10
#define HGV_JET_HSIZE (HGV_JET_MAX * (HGV_JET_MAX + 1) / 2)
/* Packed lower-triangle index of (i, j), j <= i. */
#define HGV_JET_IDX(i, j) ((i) * ((i) + 1) / 2 + (j))

typedef struct {
    int n;
    unsigned gm;           /* bit i: g[i] may be non-zero */
    unsigned long long hm; /* bit HGV_JET_IDX(i, j): that Hessian entry may be non-zero */
    double v;
    double g[HGV_JET_MAX];
    double h[HGV_JET_HSIZE];
} hgv_jet;

/* The arithmetic is inline, in jet_ops.h (included below):
 *   hgv_jet_const(c)                 constant c (n = 0)
 *   hgv_jet_var(x, i, n)             independent variable number i of n with
 *                                    value x (g = e_i, h = 0)
 *   hgv_jet_var_scaled(z, s, i, n)   variable i of n with value s*z seeded as
 *                                    d/dz (gradient s): hands the model
 *                                    physical values while differentiating
 *                                    w.r.t. scaled unknowns
 *   hgv_jet_add(a, b) a + b   hgv_jet_sub(a, b) a - b   hgv_jet_axpy(a, s, b) a + s b
 *   hgv_jet_mul(a, b) a b     hgv_jet_div(a, b) a / b   hgv_jet_rdiv(c, a) c / a
 *   hgv_jet_addc(a, c) a + c  hgv_jet_scale(a, c) c a   hgv_jet_neg(a) -a
 *   hgv_jet_sq(a) a^2         hgv_jet_powc(a, p) a^p (a > 0 unless p integer)
 *   hgv_jet_sqrt, _exp, _log, _sin, _cos, _tan (a)
 *   hgv_jet_chain(a, f, d1, d2)      generic unary chain rule: value f, first
 *                                    derivative d1, second d2 at a.v
 *   hgv_jet_poly(a, c, deg)          c[0] + c[1] a + ... + c[deg] a^deg (Horner)
 *   hgv_jet_widen(a, b)              a, with b's pattern added to a's (the
 *                                    added entries zero)
 *   hgv_jet_outer(m)                 the Hessian mask of every pair of the
 *                                    variables in gradient mask m
 */

/* d2v/dz_i dz_j for any i, j < n. */
double hgv_jet_hess(const hgv_jet *a, int i, int j);
hgv_jet hgv_jet_asin(hgv_jet a);
hgv_jet hgv_jet_atan2(hgv_jet y, hgv_jet x); /* angle of (x, y), (-pi, pi] */
/* Larger of a and b, with the derivatives of the chosen one and the
 * pattern of both (valid on either side of a.v = b.v). */
hgv_jet hgv_jet_max(hgv_jet a, hgv_jet b);
/* Generic binary chain rule for r = f(a, b): value f, first partials fa, fb,
 * second partials faa, fab, fbb at (a.v, b.v). */
hgv_jet hgv_jet_chain2(hgv_jet a, hgv_jet b, double f, double fa, double fb,
                       double faa, double fab, double fbb);

#include "hgvopt/jet_ops.h"

#ifdef __cplusplus
}
#endif
#endif
