/* hgvopt — gas properties of the atmosphere along a flight: mean free path,
 * viscosity, Knudsen and Reynolds numbers, and a model atmosphere's density
 * against the US Standard Atmosphere 1976. Values only (no jets); SI units.
 *
 * Source: U.S. Standard Atmosphere 1976 (NOAA/NASA/USAF), Part 1: number
 * density n = N_A rho / M0, mean free path L = sqrt(2) / (2 pi sigma^2 n)
 * with the effective collision diameter sigma = 3.65e-10 m, and Sutherland's
 * viscosity mu = beta T^1.5 / (T + S), beta = 1.458e-6 kg/(m s K^0.5),
 * S = 110.4 K. The standard defines them up to 86 km, where the molar mass
 * is M0; above, n here still uses M0 (it underestimates n, so overstates L,
 * by M0/M: a few % at 100 km). */
#ifndef HGVOPT_GAS_H
#define HGVOPT_GAS_H

#include "hgvopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_GAS_SIGMA 3.65e-10    /* USSA76 effective collision diameter [m] */
#define HGV_GAS_AVOGADRO 6.022169e23 /* USSA76 value [1/mol] */
#define HGV_GAS_SUTHERLAND_BETA 1.458e-6 /* [kg / (m s K^0.5)] */
#define HGV_GAS_SUTHERLAND_S 110.4       /* [K] */

/* Number density [1/m^3] of air of density rho [kg/m^3] (molar mass M0). */
double hgv_gas_number_density(double rho);
/* Mean free path [m] at density rho [kg/m^3]. */
double hgv_gas_mean_free_path(double rho);
/* Dynamic viscosity [Pa s] at temperature t [K] (Sutherland). */
double hgv_gas_viscosity(double t);
/* Kn = mean free path / length. */
double hgv_gas_knudsen(double rho, double length);
/* Re = rho v length / mu(t). */
double hgv_gas_reynolds(double rho, double v, double t, double length);
/* rho_a(h) / rho_USSA76(h): the density ratio of atmosphere a against the
 * standard at geometric altitude h [m] (1 when a is USSA76). */
double hgv_gas_density_ratio(const hgv_atmosphere *a, double h);

/* Everything at one point of atmosphere a: altitude h [m], speed v [m/s]
 * (NAN: no Mach or Reynolds number), reference length [m]. */
typedef struct {
    double temperature, pressure, density; /* [K], [Pa], [kg/m^3] */
    double sound_speed, mach;              /* [m/s], v / sound speed */
    double viscosity, mean_free_path;      /* [Pa s], [m] */
    double knudsen, reynolds;
} hgv_gas_point;

void hgv_gas_eval(const hgv_atmosphere *a, double h, double v, double length, hgv_gas_point *out);

#ifdef __cplusplus
}
#endif
#endif
