/* hgvopt — the value parts of the jet operations (private to the model layer).
 *
 * hgv_val_op(a, ...) returns exactly the value hgv_jet_op computes for
 * constant (n = 0) operands, operation for operation (so that e.g. a / b
 * is a (1/b), as in hgv_jet_div): the value-only instantiation of
 * model_eqs.h is bit-identical to the jet one at n = 0. */
#ifndef HGV_JET_VALUE_H
#define HGV_JET_VALUE_H

#include <math.h>

static inline double hgv_val_add(double a, double b) { return a + 1.0 * b; }
static inline double hgv_val_sub(double a, double b) { return a + -1.0 * b; }
static inline double hgv_val_mul(double a, double b) { return a * b; }
static inline double hgv_val_div(double a, double b) { return a * (1.0 / b); }
static inline double hgv_val_addc(double a, double c) { return a + c; }
static inline double hgv_val_scale(double a, double c) { return a * c; }
static inline double hgv_val_neg(double a) { return a * -1.0; }
static inline double hgv_val_rdiv(double c, double a) { return c * (1.0 / a); }
static inline double hgv_val_sq(double a) { return a * a; }
static inline double hgv_val_powc(double a, double p) { return pow(a, p); }

/* c[0] + c[1] a + ... + c[deg] a^deg (Horner, as hgv_jet_poly). */
static inline double hgv_val_poly(double a, const double *c, int deg)
{
    double r = c[deg];
    for (int i = deg - 1; i >= 0; i--) r = r * a + c[i];
    return r;
}

#endif
