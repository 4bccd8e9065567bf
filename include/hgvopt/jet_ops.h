/* hgvopt — the arithmetic of second-order jets, inline (included by jet.h).
 *
 * These are the hot operations of every model evaluation, static inline so
 * that the compiler can inline them into the model code and skip the
 * gradient/Hessian work entirely when n = 0 (value-only evaluation in the
 * simulator). Each operation returns early for a constant operand before
 * touching any array, and otherwise visits only the entries of its
 * result's pattern (gm, hm: jet.h); the formula of each entry is the dense
 * one, so the values are those of dense arithmetic. Entries at or beyond n
 * are neither read nor written. Do not include this header directly.
 */
#ifndef HGVOPT_JET_OPS_H
#define HGVOPT_JET_OPS_H

#include <math.h>

/* Number of packed Hessian entries of a jet in n variables. */
#define HGV_JET_HLEN(n) ((n) * ((n) + 1) / 2)

/* Force inlining where the compiler supports it: its size heuristics
 * otherwise keep the larger operations (mul, div) out of line. */
#if defined(__GNUC__) || defined(__clang__)
#define HGV_JET_INLINE static inline __attribute__((always_inline))
#define HGV_JET_CTZ(m) __builtin_ctz(m)
#define HGV_JET_CTZLL(m) __builtin_ctzll(m)
#else
#define HGV_JET_INLINE static inline
static inline int HGV_JET_CTZ(unsigned m)
{
    int i = 0;
    while (!(m & 1u)) m >>= 1, i++;
    return i;
}
static inline int HGV_JET_CTZLL(unsigned long long m)
{
    int i = 0;
    while (!(m & 1ull)) m >>= 1, i++;
    return i;
}
#endif

/* Loops over the set bits of a mask: i takes each bit's index, low first. */
#define HGV_JET_FOR_BIT(i, mask) \
    for (unsigned hgv_m_##i = (mask), i; hgv_m_##i && (i = (unsigned)HGV_JET_CTZ(hgv_m_##i), 1); hgv_m_##i &= hgv_m_##i - 1)
#define HGV_JET_FOR_BITLL(k, mask)                                                                   \
    for (unsigned long long hgv_m_##k = (mask), k; hgv_m_##k && (k = (unsigned)HGV_JET_CTZLL(hgv_m_##k), 1); \
         hgv_m_##k &= hgv_m_##k - 1)

/* Pairs (i, j), j <= i, of the variables of m as Hessian mask bits:
 * row i holds the bits of m up to i, shifted to HGV_JET_IDX(i, 0). */
HGV_JET_INLINE unsigned long long hgv_jet_outer(unsigned m)
{
    unsigned long long r = 0;
    HGV_JET_FOR_BIT(i, m) r |= (unsigned long long)(m & ((2u << i) - 1u)) << HGV_JET_IDX(i, 0);
    return r;
}

/* Pairs with one variable of a and one of b. */
HGV_JET_INLINE unsigned long long hgv_jet_cross(unsigned a, unsigned b)
{
    unsigned long long r = 0;
    HGV_JET_FOR_BIT(i, a) r |= (unsigned long long)(b & ((2u << i) - 1u)) << HGV_JET_IDX(i, 0);
    HGV_JET_FOR_BIT(i, b) r |= (unsigned long long)(a & ((2u << i) - 1u)) << HGV_JET_IDX(i, 0);
    return r;
}

/* *r = value c in n variables, every derivative zero. */
HGV_JET_INLINE void hgv_jet_zero(hgv_jet *r, double c, int n)
{
    r->n = n;
    r->gm = 0;
    r->hm = 0;
    r->v = c;
    for (int i = 0; i < n; i++) r->g[i] = 0.0;
    for (int k = 0; k < HGV_JET_HLEN(n); k++) r->h[k] = 0.0;
}

/* The operations write their result through a pointer (hgv_jet_OP_to(r,
 * operands...), operands by pointer, r distinct from them): a jet is ~550
 * bytes, and the compiler copies a struct passed or returned by value
 * whole. The by-value forms below, and the model layer's arena
 * (src/model/jet_arena.h), are thin wrappers over them. */

HGV_JET_INLINE void hgv_jet_const_to(hgv_jet *r, double c)
{
    r->n = 0;
    r->gm = 0;
    r->hm = 0;
    r->v = c;
}

/* *r = a: the entries below a's n. */
HGV_JET_INLINE void hgv_jet_copy_to(hgv_jet *r, const hgv_jet *a)
{
    r->n = a->n;
    r->gm = a->gm;
    r->hm = a->hm;
    r->v = a->v;
    for (int i = 0; i < a->n; i++) r->g[i] = a->g[i];
    for (int k = 0; k < HGV_JET_HLEN(a->n); k++) r->h[k] = a->h[k];
}

HGV_JET_INLINE void hgv_jet_var_scaled_to(hgv_jet *r, double z, double s, int i, int n)
{
    hgv_jet_zero(r, s * z, n);
    r->g[i] = s;
    r->gm = 1u << i;
}

/* a, with b's pattern added (its new entries zero): gives the branches of a
 * computation that branches on a value one pattern, the union of theirs. */
HGV_JET_INLINE void hgv_jet_widen_to(hgv_jet *r, const hgv_jet *a, const hgv_jet *b)
{
    if (b->n == 0) {
        hgv_jet_copy_to(r, a);
        return;
    }
    if (a->n == 0) hgv_jet_zero(r, a->v, b->n);
    else hgv_jet_copy_to(r, a);
    r->gm |= b->gm;
    r->hm |= b->hm;
}

/* r = f(a) with f(a.v) = f, f' = d1, f'' = d2:
 * g_r = f' g_a,  H_r = f' H_a + f'' g_a g_a^T (every pair of a's variables). */
HGV_JET_INLINE void hgv_jet_chain_to(hgv_jet *r, const hgv_jet *a, double f, double d1, double d2)
{
    hgv_jet_zero(r, f, a->n);
    r->gm = a->gm;
    r->hm = hgv_jet_outer(a->gm);
    HGV_JET_FOR_BIT(i, a->gm) {
        r->g[i] = d1 * a->g[i];
        HGV_JET_FOR_BIT(j, a->gm & ((2u << i) - 1u)) {
            int k = HGV_JET_IDX(i, j);
            r->h[k] = d1 * a->h[k] + d2 * a->g[i] * a->g[j];
        }
    }
}

HGV_JET_INLINE void hgv_jet_addc_to(hgv_jet *r, const hgv_jet *a, double c)
{
    hgv_jet_copy_to(r, a);
    r->v += c;
}

HGV_JET_INLINE void hgv_jet_scale_to(hgv_jet *r, const hgv_jet *a, double c)
{
    hgv_jet_zero(r, a->v * c, a->n);
    if (a->n == 0) return;
    r->gm = a->gm;
    r->hm = a->hm;
    HGV_JET_FOR_BIT(i, a->gm) r->g[i] = a->g[i] * c;
    HGV_JET_FOR_BITLL(k, a->hm) r->h[k] = a->h[k] * c;
}

HGV_JET_INLINE void hgv_jet_neg_to(hgv_jet *r, const hgv_jet *a) { hgv_jet_scale_to(r, a, -1.0); }

/* a + s b, either operand possibly constant. */
HGV_JET_INLINE void hgv_jet_axpy_to(hgv_jet *r, const hgv_jet *a, double s, const hgv_jet *b)
{
    if (b->n == 0) {
        hgv_jet_addc_to(r, a, s * b->v);
        return;
    }
    if (a->n == 0) {
        hgv_jet_scale_to(r, b, s);
        r->v += a->v;
        return;
    }
    hgv_jet_copy_to(r, a);
    r->v += s * b->v;
    HGV_JET_FOR_BIT(i, b->gm) r->g[i] += s * b->g[i];
    HGV_JET_FOR_BITLL(k, b->hm) r->h[k] += s * b->h[k];
    r->gm |= b->gm;
    r->hm |= b->hm;
}

HGV_JET_INLINE void hgv_jet_add_to(hgv_jet *r, const hgv_jet *a, const hgv_jet *b) { hgv_jet_axpy_to(r, a, 1.0, b); }
HGV_JET_INLINE void hgv_jet_sub_to(hgv_jet *r, const hgv_jet *a, const hgv_jet *b) { hgv_jet_axpy_to(r, a, -1.0, b); }

/* g_ab = a g_b + b g_a,  H_ab = a H_b + b H_a + g_a g_b^T + g_b g_a^T,
 * over the pairs of the union of a's and b's variables. */
HGV_JET_INLINE void hgv_jet_mul_to(hgv_jet *r, const hgv_jet *a, const hgv_jet *b)
{
    if (b->n == 0) {
        hgv_jet_scale_to(r, a, b->v);
        return;
    }
    if (a->n == 0) {
        hgv_jet_scale_to(r, b, a->v);
        return;
    }
    hgv_jet_zero(r, a->v * b->v, a->n);
    unsigned m = a->gm | b->gm;
    r->gm = m;
    r->hm = a->hm | b->hm | hgv_jet_cross(a->gm, b->gm);
    HGV_JET_FOR_BIT(i, m) {
        r->g[i] = a->v * b->g[i] + b->v * a->g[i];
        HGV_JET_FOR_BIT(j, m & ((2u << i) - 1u)) {
            int k = HGV_JET_IDX(i, j);
            r->h[k] = a->v * b->h[k] + b->v * a->h[k] + a->g[i] * b->g[j] + b->g[i] * a->g[j];
        }
    }
}

/* c / a: f' = -c/a^2, f'' = 2c/a^3. */
HGV_JET_INLINE void hgv_jet_rdiv_to(hgv_jet *r, double c, const hgv_jet *a)
{
    double inv = 1.0 / a->v;
    if (a->n == 0) hgv_jet_const_to(r, c * inv);
    else hgv_jet_chain_to(r, a, c * inv, -c * inv * inv, 2.0 * c * inv * inv * inv);
}

/* a / b = a (1/b). */
HGV_JET_INLINE void hgv_jet_div_to(hgv_jet *r, const hgv_jet *a, const hgv_jet *b)
{
    if (b->n == 0) {
        hgv_jet_scale_to(r, a, 1.0 / b->v);
        return;
    }
    hgv_jet t;
    hgv_jet_rdiv_to(&t, 1.0, b);
    hgv_jet_mul_to(r, a, &t);
}

HGV_JET_INLINE void hgv_jet_sq_to(hgv_jet *r, const hgv_jet *a)
{
    if (a->n == 0) hgv_jet_const_to(r, a->v * a->v);
    else hgv_jet_chain_to(r, a, a->v * a->v, 2.0 * a->v, 2.0);
}

/* a^p: f' = p a^(p-1), f'' = p (p-1) a^(p-2). */
HGV_JET_INLINE void hgv_jet_powc_to(hgv_jet *r, const hgv_jet *a, double p)
{
    double f = pow(a->v, p);
    if (a->n == 0) {
        hgv_jet_const_to(r, f);
        return;
    }
    double d1 = p * pow(a->v, p - 1.0);
    double d2 = p * (p - 1.0) * pow(a->v, p - 2.0);
    hgv_jet_chain_to(r, a, f, d1, d2);
}

/* sqrt: f' = 1/(2 s), f'' = -1/(4 s a). */
HGV_JET_INLINE void hgv_jet_sqrt_to(hgv_jet *r, const hgv_jet *a)
{
    double s = sqrt(a->v);
    if (a->n == 0) hgv_jet_const_to(r, s);
    else hgv_jet_chain_to(r, a, s, 0.5 / s, -0.25 / (s * a->v));
}

HGV_JET_INLINE void hgv_jet_exp_to(hgv_jet *r, const hgv_jet *a)
{
    double e = exp(a->v);
    if (a->n == 0) hgv_jet_const_to(r, e);
    else hgv_jet_chain_to(r, a, e, e, e);
}

HGV_JET_INLINE void hgv_jet_log_to(hgv_jet *r, const hgv_jet *a)
{
    if (a->n == 0) hgv_jet_const_to(r, log(a->v));
    else hgv_jet_chain_to(r, a, log(a->v), 1.0 / a->v, -1.0 / (a->v * a->v));
}

HGV_JET_INLINE void hgv_jet_sin_to(hgv_jet *r, const hgv_jet *a)
{
    double s = sin(a->v);
    if (a->n == 0) hgv_jet_const_to(r, s);
    else hgv_jet_chain_to(r, a, s, cos(a->v), -s);
}

HGV_JET_INLINE void hgv_jet_cos_to(hgv_jet *r, const hgv_jet *a)
{
    double c = cos(a->v);
    if (a->n == 0) hgv_jet_const_to(r, c);
    else hgv_jet_chain_to(r, a, c, -sin(a->v), -c);
}

/* d tan = sec^2, d sec^2 = 2 tan sec^2. */
HGV_JET_INLINE void hgv_jet_tan_to(hgv_jet *r, const hgv_jet *a)
{
    double t = tan(a->v);
    if (a->n == 0) {
        hgv_jet_const_to(r, t);
        return;
    }
    double sec2 = 1.0 + t * t;
    hgv_jet_chain_to(r, a, t, sec2, 2.0 * t * sec2);
}

/* c[0] + c[1] a + ... + c[deg] a^deg (Horner). */
HGV_JET_INLINE void hgv_jet_poly_to(hgv_jet *r, const hgv_jet *a, const double *c, int deg)
{
    hgv_jet t;
    hgv_jet_const_to(r, c[deg]);
    for (int i = deg - 1; i >= 0; i--) {
        hgv_jet_mul_to(&t, r, a);
        hgv_jet_addc_to(r, &t, c[i]);
    }
}

/* ---- by value: r = op(a, ...) ------------------------------------------- */

/* Value c in n variables, every derivative zero. */
HGV_JET_INLINE hgv_jet hgv_jet_lift(double c, int n)
{
    hgv_jet r;
    hgv_jet_zero(&r, c, n);
    return r;
}

/* hgv_jet_OP(params) by value: hgv_jet_OP_to(&r, args). */
#define HGV_JET_BYVAL(op, params, args)                \
    HGV_JET_INLINE hgv_jet hgv_jet_##op params          \
    {                                                  \
        hgv_jet r;                                     \
        hgv_jet_##op##_to args;                        \
        return r;                                      \
    }
HGV_JET_BYVAL(neg, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(sq, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(sqrt, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(exp, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(log, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(sin, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(cos, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(tan, (hgv_jet a), (&r, &a))
HGV_JET_BYVAL(add, (hgv_jet a, hgv_jet b), (&r, &a, &b))
HGV_JET_BYVAL(sub, (hgv_jet a, hgv_jet b), (&r, &a, &b))
HGV_JET_BYVAL(mul, (hgv_jet a, hgv_jet b), (&r, &a, &b))
HGV_JET_BYVAL(div, (hgv_jet a, hgv_jet b), (&r, &a, &b))
HGV_JET_BYVAL(widen, (hgv_jet a, hgv_jet b), (&r, &a, &b))
HGV_JET_BYVAL(addc, (hgv_jet a, double c), (&r, &a, c))
HGV_JET_BYVAL(scale, (hgv_jet a, double c), (&r, &a, c))
HGV_JET_BYVAL(powc, (hgv_jet a, double p), (&r, &a, p))
HGV_JET_BYVAL(const, (double c), (&r, c))
HGV_JET_BYVAL(var_scaled, (double z, double s, int i, int n), (&r, z, s, i, n))
HGV_JET_BYVAL(chain, (hgv_jet a, double f, double d1, double d2), (&r, &a, f, d1, d2))
HGV_JET_BYVAL(axpy, (hgv_jet a, double s, hgv_jet b), (&r, &a, s, &b))
HGV_JET_BYVAL(rdiv, (double c, hgv_jet a), (&r, c, &a))
HGV_JET_BYVAL(poly, (hgv_jet a, const double *c, int deg), (&r, &a, c, deg))
#undef HGV_JET_BYVAL

HGV_JET_INLINE hgv_jet hgv_jet_var(double x, int i, int n) { return hgv_jet_var_scaled(x, 1.0, i, n); }

#endif
