/* The HGV-A1 notional vehicle of design.md as the tests build it in C:
 * m 1500 kg, S 4 m^2, R_n 0.5 m, polar C_D = 0.05 + 0.8 C_L^2, Sutton-Graves
 * k = 1.83e-4, spherical Earth R = 6371 km with inverse-square gravity
 * (mu = 3.986004418e14 m^3/s^2), exponential air 1.225 kg/m^3 / 7500 m. */
#ifndef HGV_TEST_A1_FIXTURE_H
#define HGV_TEST_A1_FIXTURE_H

#include "hgvopt/hgvopt.h"

#include <string.h>

static inline hgv_model hgv_a1(void)
{
    hgv_model m;
    memset(&m, 0, sizeof m);
    m.planet.radius = 6371e3;
    m.planet.gravity = HGV_GRAVITY_INVERSE_SQUARE;
    m.planet.mu = 3.986004418e14;
    m.atmosphere.kind = HGV_ATMOSPHERE_EXPONENTIAL;
    m.atmosphere.rho0 = 1.225;
    m.atmosphere.scale_height = 7500.0;
    m.vehicle.mass = 1500.0;
    m.vehicle.area = 4.0;
    m.vehicle.aero.kind = HGV_AERO_POLAR;
    m.vehicle.aero.cd0 = 0.05;
    m.vehicle.aero.k = 0.8;
    m.vehicle.heating.kind = HGV_HEATING_SUTTON_GRAVES;
    m.vehicle.heating.k = 1.83e-4;
    m.vehicle.heating.nose_radius = 0.5;
    m.vehicle.heating.density_exponent = 0.5;
    m.vehicle.heating.velocity_exponent = 3.0;
    m.vehicle.heating.nose_radius_exponent = 0.5;
    return m;
}

#endif
