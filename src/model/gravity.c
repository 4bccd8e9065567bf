/* Gravity of a spherical planet (the equation is in model_eqs.h). */
#include "hgvopt/model.h"
#include "model/model_eqs.h"
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation for constant arguments */
#undef HGV_EQS_VALUE

hgv_jet hgv_gravity_accel(const hgv_planet *p, hgv_jet r)
{
    if (r.n == 0) return hgv_jet_const(gravity_accel_v(p, r.v));
    HGV_ARENA_OPEN(ar);
    hgv_jet g = hgv_arena_out(&ar, gravity_accel_j(p, &r));
    HGV_ARENA_CLOSE(ar);
    return g;
}
