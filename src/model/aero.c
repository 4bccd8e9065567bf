/* Aerodynamic coefficient models (the equations are in model_eqs.h). */
#include "hgvopt/model.h"
#include "model/model_eqs.h"
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation for constant arguments */
#undef HGV_EQS_VALUE

void hgv_aero_coefficients(const hgv_aero *a, hgv_jet u, hgv_jet mach, hgv_jet *cl, hgv_jet *cd)
{
    if (u.n == 0 && mach.n == 0) {
        double l, d;
        aero_coefficients_v(a, u.v, mach.v, &l, &d);
        *cl = hgv_jet_const(l);
        *cd = hgv_jet_const(d);
        return;
    }
    HGV_ARENA_OPEN(ar);
    hgv_jref l = NULL, d = NULL;
    aero_coefficients_j(a, &u, &mach, &l, &d);
    hgv_arena_out_to(cl, &ar, l);
    hgv_arena_out_to(cd, &ar, d);
    HGV_ARENA_CLOSE(ar);
}

int hgv_aero_control_is_alpha(const hgv_aero *a) { return a->kind == HGV_AERO_SHUTTLE || a->kind == HGV_AERO_TABLE; }

/* Second derivatives of the natural cubic spline through (x[i], y[i * ys])
 * into d2[i * ys] (tridiagonal system, Thomas algorithm; d2 = 0 at the ends). */
static void natural_d2(const double *x, int n, const double *y, int ys, double *d2)
{
    double cp[HGV_AERO_TABLE_MAX], rp[HGV_AERO_TABLE_MAX];
    d2[0] = d2[(n - 1) * ys] = 0.0;
    cp[0] = rp[0] = 0.0;
    for (int i = 1; i < n - 1; i++) {
        double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
        double r = 6.0 * ((y[(i + 1) * ys] - y[i * ys]) / h1 - (y[i * ys] - y[(i - 1) * ys]) / h0);
        double b = 2.0 * (h0 + h1) - h0 * cp[i - 1];
        cp[i] = h1 / b;
        rp[i] = (r - h0 * rp[i - 1]) / b;
    }
    for (int i = n - 2; i >= 1; i--)
        d2[i * ys] = rp[i] - cp[i] * d2[(i + 1) * ys];
}

hgv_status hgv_aero_table_build(hgv_aero_table *t, int nm, int na, const double *mach, const double *alpha,
                                const double *cl, const double *cd, hgv_error *err)
{
    if (nm < 4 || na < 4 || nm > HGV_AERO_TABLE_MAX || na > HGV_AERO_TABLE_MAX)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "a table needs 4 .. %d Mach and alpha values, got %d x %d",
                             HGV_AERO_TABLE_MAX, nm, na);
    for (int i = 1; i < nm; i++)
        if (!(mach[i] > mach[i - 1])) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "Mach values not strictly increasing");
    for (int j = 1; j < na; j++)
        if (!(alpha[j] > alpha[j - 1])) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "alpha values not strictly increasing");
    t->nm = nm, t->na = na;
    for (int i = 0; i < nm; i++) t->mach[i] = mach[i];
    for (int j = 0; j < na; j++) t->alpha[j] = alpha[j];
    for (int c = 0; c < 2; c++) {
        double *f = t->c[c][0], *fmm = t->c[c][1], *faa = t->c[c][2], *fmmaa = t->c[c][3];
        for (int k = 0; k < nm * na; k++) f[k] = (c ? cd : cl)[k];
        for (int j = 0; j < na; j++) natural_d2(t->mach, nm, f + j, na, fmm + j);       /* along Mach */
        for (int i = 0; i < nm; i++) natural_d2(t->alpha, na, f + i * na, 1, faa + i * na); /* along alpha */
        for (int i = 0; i < nm; i++) natural_d2(t->alpha, na, fmm + i * na, 1, fmmaa + i * na);
    }
    return HGV_OK;
}

double hgv_aero_lift_to_drag_max(const hgv_aero *a)
{
    if (a->kind == HGV_AERO_CONSTANT_LD) return a->lift_to_drag;
    if (a->kind == HGV_AERO_POLAR && a->cd0 > 0 && a->k > 0) return 1.0 / (2.0 * sqrt(a->cd0 * a->k));
    return NAN;
}
