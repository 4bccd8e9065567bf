/* Second-order forward-mode jets: the out-of-line operations (the hot
 * arithmetic is inline in include/hgvopt/jet_ops.h). */
#include "hgvopt/jet.h"
#include "model/jet_arena.h"

#include <math.h>

double hgv_jet_hess(const hgv_jet *a, int i, int j)
{
    return i >= j ? a->h[HGV_JET_IDX(i, j)] : a->h[HGV_JET_IDX(j, i)];
}

hgv_jet hgv_jet_asin(hgv_jet a)
{
    double c = 1.0 - a.v * a.v, s = sqrt(c);
    return hgv_jet_chain(a, asin(a.v), 1.0 / s, a.v / (c * s)); /* (1-x^2)^(-1/2), x (1-x^2)^(-3/2) */
}

/* Operand b seen with n variables (a constant b is lifted, zero derivatives). */
static hgv_jet promote(hgv_jet b, int n)
{
    return b.n == n ? b : hgv_jet_lift(b.v, n);
}

hgv_jet hgv_jet_chain2(hgv_jet a, hgv_jet b, double f, double fa, double fb,
                       double faa, double fab, double fbb)
{
    int n = a.n > b.n ? a.n : b.n;
    a = promote(a, n);
    b = promote(b, n);
    hgv_jet r = hgv_jet_lift(f, n);
    unsigned m = a.gm | b.gm;
    r.gm = m;
    r.hm = hgv_jet_outer(m); /* nonlinear in both: every pair of their variables */
    HGV_JET_FOR_BIT(i, m) {
        r.g[i] = fa * a.g[i] + fb * b.g[i];
        HGV_JET_FOR_BIT(j, m & ((2u << i) - 1u)) {
            int k = HGV_JET_IDX(i, j);
            r.h[k] = fa * a.h[k] + fb * b.h[k] + faa * a.g[i] * a.g[j] + fbb * b.g[i] * b.g[j] +
                     fab * (a.g[i] * b.g[j] + b.g[i] * a.g[j]);
        }
    }
    return r;
}

hgv_jet hgv_jet_atan2(hgv_jet y, hgv_jet x)
{
    /* d atan2 = (x dy - y dx) / rho2, rho2 = x^2 + y^2 */
    double r2 = x.v * x.v + y.v * y.v, r4 = r2 * r2;
    double fy = x.v / r2, fx = -y.v / r2;
    double fyy = -2.0 * x.v * y.v / r4, fxx = 2.0 * x.v * y.v / r4;
    double fxy = (y.v * y.v - x.v * x.v) / r4;
    return hgv_jet_chain2(y, x, atan2(y.v, x.v), fy, fx, fyy, fxy, fxx);
}

hgv_jet hgv_jet_max(hgv_jet a, hgv_jet b)
{
    return a.v >= b.v ? hgv_jet_widen(a, b) : hgv_jet_widen(b, a);
}

/* The arenas of the model equations (src/model/jet_arena.h): the most
 * slots one evaluation of this thread has used. */
static _Thread_local int arena_high_water;

int hgv_arena_high_water(void) { return arena_high_water; }

void hgv_arena_note_use(int used)
{
    if (used > arena_high_water) arena_high_water = used;
}
