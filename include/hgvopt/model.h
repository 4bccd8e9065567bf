/* hgvopt — the shared model layer: planet and gravity, atmosphere,
 * aerodynamics, heating. One small interface each, all in jet arithmetic
 * (see jet.h) so that the simulator and the optimiser evaluate the very same
 * equations. SI units throughout: m, s, kg, rad, Pa, W/m^2. */
#ifndef HGVOPT_MODEL_H
#define HGVOPT_MODEL_H

#include "hgvopt/jet.h"
#include "hgvopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_G0 9.80665 /* standard gravity [m/s^2], reference for load factor */

/* ---- planet and gravity ------------------------------------------------ */
typedef enum { HGV_GRAVITY_INVERSE_SQUARE, HGV_GRAVITY_CONSTANT } hgv_gravity_kind;

typedef struct {
    double radius;         /* R [m], spherical */
    hgv_gravity_kind gravity;
    double mu;             /* gravitational parameter [m^3/s^2] (inverse-square) */
    double g_const;        /* constant gravity [m/s^2] (constant model) */
    double rotation_rate;  /* omega [rad/s] about the polar axis; 0 = non-rotating. States are then
                              Earth-fixed and V, gamma, psi Earth-relative (design.md) */
} hgv_planet;

/* g at radius r [m]: mu / r^2 or g_const [m/s^2]. */
hgv_jet hgv_gravity_accel(const hgv_planet *p, hgv_jet r);

/* ---- atmosphere ---------------------------------------------------------- */
typedef enum { HGV_ATMOSPHERE_EXPONENTIAL, HGV_ATMOSPHERE_USSA76 } hgv_atmosphere_kind;

typedef struct {
    hgv_atmosphere_kind kind;
    double rho0;         /* sea-level density [kg/m^3] (exponential) */
    double scale_height; /* H [m] (exponential) */
} hgv_atmosphere;

/* Density [kg/m^3] at geometric altitude h [m]. */
hgv_jet hgv_atmosphere_density(const hgv_atmosphere *a, hgv_jet h);
/* Speed of sound [m/s] at h [m]. For the exponential model the atmosphere is
 * isothermal at T = g0 H / R_air, so a = sqrt(gamma g0 H). */
hgv_jet hgv_atmosphere_sound_speed(const hgv_atmosphere *a, hgv_jet h);
/* Temperature [K], pressure [Pa], density [kg/m^3] at h [m] (values only). */
void hgv_atmosphere_state(const hgv_atmosphere *a, double h, double *temperature,
                          double *pressure, double *density);

/* ---- aerodynamics -------------------------------------------------------- */
typedef enum {
    HGV_AERO_CONSTANT_LD, /* C_D = C_L / (L/D); control is C_L */
    HGV_AERO_POLAR,       /* C_D = C_D0 + K C_L^2; control is C_L */
    HGV_AERO_SHUTTLE,     /* Betts' Shuttle polynomials in alpha [deg]; control is alpha */
    HGV_AERO_TABLE        /* C_L, C_D tabulated in Mach and alpha; control is alpha */
} hgv_aero_kind;

#define HGV_AERO_TABLE_MAX 32 /* largest number of Mach or alpha values of a table */

/* A full grid of C_L and C_D over Mach x alpha and its tensor-product natural
 * cubic spline (C^2 in both variables), continued linearly (hence C^2, the
 * natural end conditions making the second derivatives vanish there)
 * beyond each axis's ends. Built once by hgv_aero_table_build. */
typedef struct {
    int nm, na;                       /* Mach and alpha values, each 4 .. HGV_AERO_TABLE_MAX */
    double mach[HGV_AERO_TABLE_MAX];  /* strictly increasing */
    double alpha[HGV_AERO_TABLE_MAX]; /* [rad], strictly increasing */
    /* [0 = C_L, 1 = C_D][f, d2f/dM2, d2f/da2, d4f/dM2da2][i * na + j] at the knots */
    double c[2][4][HGV_AERO_TABLE_MAX * HGV_AERO_TABLE_MAX];
} hgv_aero_table;

typedef struct {
    hgv_aero_kind kind;
    double lift_to_drag; /* constant-L/D model */
    double cd0, k;       /* parabolic polar */
    hgv_aero_table table; /* table model */
} hgv_aero;

/* Lift and drag coefficients for the lift control u (C_L, or alpha [rad] for
 * the Shuttle and table models) at Mach number mach (used by the table
 * model only; hgv_model_mach gives it from the state). */
void hgv_aero_coefficients(const hgv_aero *a, hgv_jet u, hgv_jet mach, hgv_jet *cl, hgv_jet *cd);
/* Fill t from nm x na values: mach[nm], alpha[na] [rad], cl and cd
 * [i * na + j] for mach[i], alpha[j]. HGV_ERR_INPUT when a size is outside
 * 4 .. HGV_AERO_TABLE_MAX or an axis is not strictly increasing. */
hgv_status hgv_aero_table_build(hgv_aero_table *t, int nm, int na, const double *mach, const double *alpha,
                                const double *cl, const double *cd, hgv_error *err);
/* 1 when the lift control is the angle of attack, 0 when it is C_L. */
int hgv_aero_control_is_alpha(const hgv_aero *a);
/* (L/D)max: constant L/D, or the polar's 1 / (2 sqrt(C_D0 K)); NAN for
 * other models or a polar without positive C_D0 and K. */
double hgv_aero_lift_to_drag_max(const hgv_aero *a);

/* ---- heating ------------------------------------------------------------- */
typedef enum {
    HGV_HEATING_SUTTON_GRAVES, /* q = k rho^a V^b / R_n^c; Sutton-Graves at (a, b, c) = (0.5, 3, 0.5) */
    HGV_HEATING_SHUTTLE        /* Betts' q_a(alpha) q_r(rho, V), converted to SI */
} hgv_heating_kind;

typedef struct {
    hgv_heating_kind kind;
    double k;           /* Sutton-Graves constant [kg^0.5 / m] (SI), e.g. 1.83e-4 */
    double nose_radius; /* R_n [m] */
    /* Exponents a, b, c of q = k rho^a V^b / R_n^c (sutton-graves kind);
     * set all three (HGV_HEATING_SG_EXPONENTS gives Sutton-Graves' 0.5, 3, 0.5). */
    double density_exponent, velocity_exponent, nose_radius_exponent;
} hgv_heating;
#define HGV_HEATING_SG_EXPONENTS 0.5, 3.0, 0.5

/* Stagnation heat flux [W/m^2] from density rho [kg/m^3], speed V [m/s] and
 * angle of attack alpha [rad] (alpha is used by the Shuttle formula only). */
hgv_jet hgv_heating_flux(const hgv_heating *h, hgv_jet rho, hgv_jet v, hgv_jet alpha);

/* ---- the whole model ----------------------------------------------------- */
typedef struct {
    double mass; /* [kg] */
    double area; /* reference area S [m^2] */
    hgv_aero aero;
    hgv_heating heating;
} hgv_vehicle;

typedef struct {
    hgv_planet planet;
    hgv_atmosphere atmosphere;
    hgv_vehicle vehicle;
} hgv_model;

/* Mach number V / a(h) (hgv_atmosphere_sound_speed). */
double hgv_model_mach(const hgv_model *m, double h, double v);

#ifdef __cplusplus
}
#endif
#endif
