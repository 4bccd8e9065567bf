/* Atmosphere models: exponential and US Standard Atmosphere 1976 (the
 * density equations are in model_eqs.h). */
#include "hgvopt/model.h"
#include "model/model_eqs.h"
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation for constant arguments */
#undef HGV_EQS_VALUE
#include "model/ussa76.h"

#include <math.h>

#define R_AIR HGV_R_AIR
#define GAMMA_AIR HGV_GAMMA_AIR

hgv_jet hgv_atmosphere_density(const hgv_atmosphere *a, hgv_jet h)
{
    if (h.n == 0) return hgv_jet_const(atmosphere_density_v(a, h.v));
    HGV_ARENA_OPEN(ar);
    hgv_jet rho = hgv_arena_out(&ar, atmosphere_density_j(a, &h));
    HGV_ARENA_CLOSE(ar);
    return rho;
}

hgv_jet hgv_atmosphere_sound_speed(const hgv_atmosphere *a, hgv_jet h)
{
    if (h.n == 0) return hgv_jet_const(sound_speed_v(a, h.v));
    HGV_ARENA_OPEN(ar);
    hgv_jet s = hgv_arena_out(&ar, sound_speed_j(a, &h));
    HGV_ARENA_CLOSE(ar);
    return s;
}

void hgv_atmosphere_state(const hgv_atmosphere *a, double h, double *temperature,
                          double *pressure, double *density)
{
    if (a->kind == HGV_ATMOSPHERE_USSA76) {
        hgv_jet t, p, rho;
        hgv_ussa76_eval(hgv_jet_const(h), &t, &p, &rho);
        *temperature = t.v;
        *pressure = p.v;
        *density = rho.v;
        return;
    }
    *density = hgv_atmosphere_density(a, hgv_jet_const(h)).v;
    *temperature = HGV_G0 * a->scale_height / R_AIR;
    *pressure = *density * R_AIR * *temperature;
}
