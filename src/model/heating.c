/* Stagnation-point heat flux models (the equations are in model_eqs.h). */
#include "hgvopt/model.h"
#include "model/model_eqs.h"
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation for constant arguments */
#undef HGV_EQS_VALUE

hgv_jet hgv_heating_flux(const hgv_heating *h, hgv_jet rho, hgv_jet v, hgv_jet alpha)
{
    if (rho.n == 0 && v.n == 0 && alpha.n == 0)
        return hgv_jet_const(heating_flux_v(h, rho.v, v.v, alpha.v));
    HGV_ARENA_OPEN(ar);
    hgv_jet q = hgv_arena_out(&ar, heating_flux_j(h, &rho, &v, &alpha));
    HGV_ARENA_CLOSE(ar);
    return q;
}
