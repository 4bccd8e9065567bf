/* Aerodynamic coefficient models (the equations are in model_eqs.h). */
#include "hgvopt/model.h"
#include "model/model_eqs.h"
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation for constant arguments */
#undef HGV_EQS_VALUE

void hgv_aero_coefficients(const hgv_aero *a, hgv_jet u, hgv_jet *cl, hgv_jet *cd)
{
    if (u.n == 0) {
        double l, d;
        aero_coefficients_v(a, u.v, &l, &d);
        *cl = hgv_jet_const(l);
        *cd = hgv_jet_const(d);
        return;
    }
    aero_coefficients_j(a, u, cl, cd);
}

int hgv_aero_control_is_alpha(const hgv_aero *a) { return a->kind == HGV_AERO_SHUTTLE; }

double hgv_aero_lift_to_drag_max(const hgv_aero *a)
{
    if (a->kind == HGV_AERO_CONSTANT_LD) return a->lift_to_drag;
    if (a->kind == HGV_AERO_POLAR && a->cd0 > 0 && a->k > 0) return 1.0 / (2.0 * sqrt(a->cd0 * a->k));
    return NAN;
}
