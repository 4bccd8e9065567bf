/* hgvopt — point-mass entry dynamics over a spherical, non-rotating planet,
 * and the path quantities (heat flux, dynamic pressure, load factor). */
#ifndef HGVOPT_DYNAMICS_H
#define HGVOPT_DYNAMICS_H

#include "hgvopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* State: altitude h [m], longitude theta [rad], latitude phi [rad], speed V
 * [m/s], flight-path angle gamma [rad], heading psi [rad] measured from east
 * toward north. */
enum { HGV_X_H, HGV_X_THETA, HGV_X_PHI, HGV_X_V, HGV_X_GAMMA, HGV_X_PSI, HGV_NX };
/* Control: lift control (C_L, or alpha [rad] for an alpha-model), bank sigma [rad]. */
enum { HGV_U_LIFT, HGV_U_BANK, HGV_NU };
/* Path quantities: heat flux [W/m^2], dynamic pressure [Pa], load factor [g0]. */
enum { HGV_P_HEAT, HGV_P_QBAR, HGV_P_LOAD, HGV_NP };

/* Right-hand side xdot[HGV_NX] of the 3-DOF equations (design.md), and the
 * path quantities path[HGV_NP] (path may be NULL). All jets share one n. */
void hgv_dynamics_eval(const hgv_model *m, const hgv_jet x[HGV_NX], const hgv_jet u[HGV_NU],
                       hgv_jet xdot[HGV_NX], hgv_jet path[HGV_NP]);

/* Value-only convenience wrapper of hgv_dynamics_eval (path may be NULL). */
void hgv_dynamics_eval_d(const hgv_model *m, const double x[HGV_NX], const double u[HGV_NU],
                         double xdot[HGV_NX], double path[HGV_NP]);

/* Downrange and cross-range [m] of position (theta, phi) relative to the
 * great circle through (theta0, phi0) with initial heading psi0: downrange
 * is R times the central angle along that circle to the foot point, cross-
 * range R times the angle off it (positive to the left of the initial
 * heading, i.e. north for an eastward start). */
void hgv_range_eval(double radius, double theta0, double phi0, double psi0, hgv_jet theta,
                    hgv_jet phi, hgv_jet *downrange, hgv_jet *crossrange);

/* Dynamic pressure rho V^2 / 2 [Pa], and the load factor sqrt(L^2 + D^2) /
 * (m g0) from the lift and drag accelerations L/m, D/m [m/s^2]: the 3-DOF
 * model's own formulas, for the laws and the paper's simulator. */
double hgv_dynamic_pressure(double rho, double v);
double hgv_load_factor(double lift_accel, double drag_accel);

/* Specific mechanical energy V^2/2 - mu/r [J/kg] (inverse-square gravity)
 * or V^2/2 + g h (constant gravity). */
double hgv_specific_energy(const hgv_model *m, const double x[HGV_NX]);

#ifdef __cplusplus
}
#endif
#endif
