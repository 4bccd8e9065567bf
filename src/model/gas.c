/* Gas properties from the US Standard Atmosphere 1976 (gas.h): the
 * atmosphere itself comes from atmosphere.c / ussa76.c. */
#include "hgvopt/gas.h"
#include "model/model_eqs.h" /* HGV_M0_AIR */

#include <math.h>

double hgv_gas_number_density(double rho) { return HGV_GAS_AVOGADRO * rho / HGV_M0_AIR; }

double hgv_gas_mean_free_path(double rho)
{
    /* USSA76: L = sqrt(2) / (2 pi sigma^2 n) */
    return M_SQRT2 / (2.0 * M_PI * HGV_GAS_SIGMA * HGV_GAS_SIGMA * hgv_gas_number_density(rho));
}

double hgv_gas_viscosity(double t)
{
    return HGV_GAS_SUTHERLAND_BETA * t * sqrt(t) / (t + HGV_GAS_SUTHERLAND_S);
}

double hgv_gas_knudsen(double rho, double length) { return hgv_gas_mean_free_path(rho) / length; }

double hgv_gas_reynolds(double rho, double v, double t, double length)
{
    return rho * v * length / hgv_gas_viscosity(t);
}

double hgv_gas_density_ratio(const hgv_atmosphere *a, double h)
{
    const hgv_atmosphere std = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};
    double t, p, rho_a, rho_s;
    hgv_atmosphere_state(a, h, &t, &p, &rho_a);
    hgv_atmosphere_state(&std, h, &t, &p, &rho_s);
    return rho_a / rho_s;
}

void hgv_gas_eval(const hgv_atmosphere *a, double h, double v, double length, hgv_gas_point *o)
{
    hgv_atmosphere_state(a, h, &o->temperature, &o->pressure, &o->density);
    o->sound_speed = hgv_atmosphere_sound_speed(a, hgv_jet_const(h)).v;
    o->mach = v / o->sound_speed;
    o->viscosity = hgv_gas_viscosity(o->temperature);
    o->mean_free_path = hgv_gas_mean_free_path(o->density);
    o->knudsen = o->mean_free_path / length;
    o->reynolds = o->density * v * length / o->viscosity;
}
