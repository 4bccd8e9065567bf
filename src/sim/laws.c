/* The heuristic guidance laws of the source paper (design.md), plus a
 * stabilised quasi-equilibrium glide (glide-damped). Each is an
 * hgv_control_fn whose context is a const hgv_law_context *: the
 * lift control is clipped to [lift_min, lift_max] and the bank to
 * [bank_min, bank_max]. Density, gravity and aerodynamics come from the
 * shared model layer; in paper mode the density carries the paper's floor,
 * so a law sees the same air as the paper's equations. */
#include "hgvopt/laws.h"
#include "sim/paper.h"

#include <math.h>
#include <string.h>

#define DEG (M_PI / 180.0)

/* glide-damped: closed-loop rate of the flight-path-angle feedback [1/s]
 * (time constant 1/LAMBDA = 20 s); see law_glide_damped. */
#define DAMPED_LAMBDA 0.05

static double clip(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Density [kg/m^3] at h [m] as the flown model sees it. */
static double law_density(const hgv_law_context *p, const hgv_model *m, double h)
{
    if (p->mode == HGV_SIM_PAPER) return hgv_paper_density(&m->atmosphere, h);
    return hgv_atmosphere_density(&m->atmosphere, hgv_jet_const(h)).v;
}

/* Lift control giving lift coefficient cl, clipped to [lift_min, lift_max].
 * C_L-controlled aero: u = C_L. Angle-of-attack aero (Shuttle, table): Newton
 * on C_L(alpha) = cl at the state's Mach number with the model's own derivative. */
static double lift_control(const hgv_law_context *p, const hgv_model *m, const double x[HGV_NX], double cl)
{
    const hgv_aero *a = &m->vehicle.aero;
    if (!hgv_aero_control_is_alpha(a) || !isfinite(cl)) return clip(cl, p->lift_min, p->lift_max);
    double u = clip(0.0, p->lift_min, p->lift_max);
    hgv_jet mach = hgv_jet_const(hgv_model_mach(m, x[HGV_X_H], x[HGV_X_V]));
    for (int it = 0; it < 20; it++) {
        hgv_jet c, d;
        hgv_aero_coefficients(a, hgv_jet_var(u, 0, 1), mach, &c, &d);
        if (!(fabs(c.g[0]) > 0.0)) break;
        double du = (cl - c.v) / c.g[0]; /* Newton: alpha += (cl - C_L) / C_L' */
        u = clip(u + du, p->lift_min, p->lift_max);
        if (fabs(du) < 1e-12) break;
    }
    return u;
}

/* The equilibrium-glide lift coefficient, unclipped:
 * C_L,eq = m (g - V^2/r) cos(gamma) / (q S), q = rho V^2 / 2, r = R + h.
 * With q = 0 it is +-inf by the sign of the numerator (clipped later). */
static double glide_cl(const hgv_law_context *p, const hgv_model *m, const double x[HGV_NX], double *qbar)
{
    double v = x[HGV_X_V], r = m->planet.radius + x[HGV_X_H];
    double g = hgv_gravity_accel(&m->planet, hgv_jet_const(r)).v;
    double need = m->vehicle.mass * (g - v * v / r) * cos(x[HGV_X_GAMMA]); /* m (g - V^2/r) cos gamma [N] */
    *qbar = hgv_dynamic_pressure(law_density(p, m, x[HGV_X_H]), v);
    if (!(*qbar > 0.0)) return need >= 0.0 ? INFINITY : -INFINITY;
    return need / (*qbar * m->vehicle.area);
}

static int set(double u[HGV_NU], const hgv_law_context *p, double lift, double bank)
{
    u[HGV_U_LIFT] = lift;
    u[HGV_U_BANK] = clip(bank, p->bank_min, p->bank_max);
    return !(isfinite(u[HGV_U_LIFT]) && isfinite(u[HGV_U_BANK]));
}

/* ---- the laws ------------------------------------------------------------ */

/* ballistic: C_L = 0, sigma = 0. */
static int law_ballistic(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const hgv_law_context *p = ctx;
    (void)t, (void)x;
    if (!p) return 1;
    return set(u, p, lift_control(p, m, x, 0.0), 0.0);
}

/* glide: the paper's equilibrium glide, C_L = clip(C_L,eq, lift_min,
 * lift_max), sigma = 0, unstabilised as printed. */
static int law_glide(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const hgv_law_context *p = ctx;
    double qbar;
    (void)t;
    if (!p) return 1;
    return set(u, p, lift_control(p, m, x, glide_cl(p, m, x, &qbar)), 0.0);
}

/* skip: C_L = clip(0.35 sin(2 pi t / 400 s), lift_min, lift_max), sigma = 0. */
static int law_skip(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const hgv_law_context *p = ctx;
    (void)x;
    if (!p) return 1;
    return set(u, p, lift_control(p, m, x, 0.35 * sin(2.0 * M_PI * t / 400.0)), 0.0);
}

/* The glide law's lift with bank sigma [rad] (the paper does not divide C_L
 * by cos sigma). */
static int glide_banked(void *ctx, const hgv_model *m, const double x[HGV_NX], double sigma, double u[HGV_NU])
{
    const hgv_law_context *p = ctx;
    double qbar;
    if (!p) return 1;
    return set(u, p, lift_control(p, m, x, glide_cl(p, m, x, &qbar)), sigma);
}

/* bank-constant: glide lift, sigma = 30 deg. */
static int law_bank_constant(void *ctx, const hgv_model *m, double t, const double x[HGV_NX],
                             double u[HGV_NU])
{
    (void)t;
    return glide_banked(ctx, m, x, 30.0 * DEG, u);
}

/* bank-sine: glide lift, sigma = 45 deg sin(2 pi t / 360 s). */
static int law_bank_sine(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    return glide_banked(ctx, m, x, 45.0 * DEG * sin(2.0 * M_PI * t / 360.0), u);
}

/* bank-step: glide lift, sigma = -50 deg (t < 600 s), +30 deg (t < 1200 s),
 * -20 deg after. */
static int law_bank_step(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    double sigma = t < 600.0 ? -50.0 : t < 1200.0 ? 30.0 : -20.0;
    return glide_banked(ctx, m, x, sigma * DEG, u);
}

/* Quasi-equilibrium-glide sink angle gamma_ref = -2 g H_rho / (E V^2)
 * [rad]: the flight-path angle that keeps C_L,eq constant as V decays with
 * dV/dt = -D/m (differentiate q S C_L = m (g - V^2/r) with rho = e^(-h/H),
 * dh/dt = V gamma); H_rho = -rho / (drho/dh) is the local density scale
 * height (the model's own derivative), E = C_L / C_D at lift control ulift. */
static double glide_gamma_ref(const hgv_model *m, const double x[HGV_NX], double ulift)
{
    hgv_jet rho = hgv_atmosphere_density(&m->atmosphere, hgv_jet_var(x[HGV_X_H], 0, 1));
    hgv_jet cl, cd;
    hgv_aero_coefficients(&m->vehicle.aero, hgv_jet_const(ulift),
                          hgv_jet_const(hgv_model_mach(m, x[HGV_X_H], x[HGV_X_V])), &cl, &cd);
    double r = m->planet.radius + x[HGV_X_H], v = x[HGV_X_V];
    double g = hgv_gravity_accel(&m->planet, hgv_jet_const(r)).v;
    if (!(rho.g[0] < 0.0) || !(cl.v > 0.0) || !(cd.v > 0.0)) return 0.0; /* no QEG sink defined: fly level */
    double h_rho = -rho.v / rho.g[0], e = cl.v / cd.v;
    return -2.0 * g * h_rho / (e * v * v);
}

/* glide-damped: C_L = C_L,eq - k_gamma (gamma - gamma_ref), sigma = 0, with
 * the scheduled gain k_gamma = LAMBDA m V / (q S), LAMBDA = 0.05 1/s. The
 * equilibrium term cancels gravity minus centrifugal lift, so while C_L is
 * inside its bounds dgamma/dt = -LAMBDA (gamma - gamma_ref): gamma relaxes to
 * the quasi-equilibrium sink angle with a 20 s time constant instead of
 * freezing, as it does under the plain glide law. 20 s is a few times the
 * RK4 step and short against the ~100 s over which gamma_ref changes. */
static int law_glide_damped(void *ctx, const hgv_model *m, double t, const double x[HGV_NX], double u[HGV_NU])
{
    const hgv_law_context *p = ctx;
    double qbar;
    (void)t;
    if (!p) return 1;
    double cl_eq = glide_cl(p, m, x, &qbar);
    double gamma_ref = glide_gamma_ref(m, x, lift_control(p, m, x, cl_eq));
    double k_gamma = DAMPED_LAMBDA * m->vehicle.mass * x[HGV_X_V] / (qbar * m->vehicle.area);
    double cl = isfinite(cl_eq) ? cl_eq - k_gamma * (x[HGV_X_GAMMA] - gamma_ref) : cl_eq;
    if (isnan(cl)) cl = cl_eq; /* q = 0: no feedback authority */
    return set(u, p, lift_control(p, m, x, cl), 0.0);
}

static const hgv_law laws[] = {
    {"ballistic", "C_L = 0, bank 0 (C_L clipped to [lift_min, lift_max])", law_ballistic},
    {"glide",
     "paper's equilibrium glide C_L = m (g - V^2/r) cos(gamma) / (q S), clipped, bank 0, unstabilised",
     law_glide},
    {"glide-damped",
     "equilibrium glide + flight-path feedback: C_L = C_L,eq - k (gamma - gamma_ref), k = 0.05/s m V/(q S), "
     "gamma_ref = -2 g H/(E V^2)",
     law_glide_damped},
    {"skip", "C_L = clip(0.35 sin(2 pi t / 400 s)), bank 0", law_skip},
    {"bank-constant", "glide C_L, bank 30 deg", law_bank_constant},
    {"bank-sine", "glide C_L, bank 45 deg sin(2 pi t / 360 s)", law_bank_sine},
    {"bank-step", "glide C_L, bank -50 deg (t < 600 s), +30 deg (t < 1200 s), -20 deg after", law_bank_step},
    {NULL, NULL, NULL},
};

const hgv_law *hgv_law_table(void)
{
    return laws;
}

const hgv_law *hgv_law_find(const char *name)
{
    if (!name) return NULL;
    for (const hgv_law *l = laws; l->name; l++)
        if (!strcmp(l->name, name)) return l;
    return NULL;
}
