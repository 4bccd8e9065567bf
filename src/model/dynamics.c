/* Point-mass entry dynamics and path quantities (design.md, "Physics"). */
#include "hgvopt/dynamics.h"

#include "model/model_eqs.h" /* jet instantiation: dynamics_eval_j, ... */
#define HGV_EQS_VALUE 1
#include "model/model_eqs.h" /* value-only instantiation: dynamics_eval_v, ... */
#undef HGV_EQS_VALUE

typedef hgv_jet J;
#define ADD hgv_jet_add
#define MUL hgv_jet_mul

void hgv_dynamics_eval_d(const hgv_model *m, const double x[HGV_NX], const double u[HGV_NU],
                         double xdot[HGV_NX], double path[HGV_NP])
{
    dynamics_eval_v(m, x, u, xdot, path);
}

/* All jets constant (n = 0): the value-only instantiation computes the very
 * same values without the derivative arrays. */
static int all_constant(const J x[HGV_NX], const J u[HGV_NU])
{
    for (int i = 0; i < HGV_NX; i++)
        if (x[i].n != 0) return 0;
    return u[HGV_U_LIFT].n == 0 && u[HGV_U_BANK].n == 0;
}

void hgv_dynamics_eval(const hgv_model *m, const J x[HGV_NX], const J u[HGV_NU], J xdot[HGV_NX],
                       J path[HGV_NP])
{
    if (!all_constant(x, u)) {
        HGV_ARENA_OPEN(ar);
        hgv_jref xr[HGV_NX], ur[HGV_NU], fr[HGV_NX], pr[HGV_NP];
        for (int i = 0; i < HGV_NX; i++) xr[i] = &x[i];
        for (int i = 0; i < HGV_NU; i++) ur[i] = &u[i];
        dynamics_eval_j(m, xr, ur, fr, path ? pr : NULL);
        for (int i = 0; i < HGV_NX; i++) hgv_arena_out_to(&xdot[i], &ar, fr[i]);
        for (int i = 0; path && i < HGV_NP; i++) hgv_arena_out_to(&path[i], &ar, pr[i]);
        HGV_ARENA_CLOSE(ar);
        return;
    }
    double xd[HGV_NX], ud[HGV_NU], fd[HGV_NX], pd[HGV_NP];
    for (int i = 0; i < HGV_NX; i++) xd[i] = x[i].v;
    for (int i = 0; i < HGV_NU; i++) ud[i] = u[i].v;
    dynamics_eval_v(m, xd, ud, fd, path ? pd : NULL);
    for (int i = 0; i < HGV_NX; i++) xdot[i] = hgv_jet_const(fd[i]);
    if (path)
        for (int i = 0; i < HGV_NP; i++) path[i] = hgv_jet_const(pd[i]);
}

void hgv_range_eval(double radius, double theta0, double phi0, double psi0, J theta, J phi,
                    J *downrange, J *crossrange)
{
    /* Unit vectors: start position p0, initial heading e0 (east-north plane),
     * orbit normal n0 = p0 x e0; position p(theta, phi). */
    double ct0 = cos(theta0), st0 = sin(theta0), cf0 = cos(phi0), sf0 = sin(phi0);
    double p0[3] = {cf0 * ct0, cf0 * st0, sf0};
    double east[3] = {-st0, ct0, 0.0}, north[3] = {-sf0 * ct0, -sf0 * st0, cf0};
    double e0[3], n0[3];
    for (int i = 0; i < 3; i++) e0[i] = cos(psi0) * east[i] + sin(psi0) * north[i];
    n0[0] = p0[1] * e0[2] - p0[2] * e0[1];
    n0[1] = p0[2] * e0[0] - p0[0] * e0[2];
    n0[2] = p0[0] * e0[1] - p0[1] * e0[0];
    J cf = hgv_jet_cos(phi);
    J p[3] = {MUL(cf, hgv_jet_cos(theta)), MUL(cf, hgv_jet_sin(theta)), hgv_jet_sin(phi)};
    J along = hgv_jet_const(0.0), radial = hgv_jet_const(0.0), normal = hgv_jet_const(0.0);
    for (int i = 0; i < 3; i++) {
        along = ADD(along, hgv_jet_scale(p[i], e0[i]));
        radial = ADD(radial, hgv_jet_scale(p[i], p0[i]));
        normal = ADD(normal, hgv_jet_scale(p[i], n0[i]));
    }
    *downrange = hgv_jet_scale(hgv_jet_atan2(along, radial), radius);
    *crossrange = hgv_jet_scale(hgv_jet_asin(normal), radius);
}

double hgv_model_mach(const hgv_model *m, double h, double v)
{
    return v / sound_speed_v(&m->atmosphere, h);
}

double hgv_specific_energy(const hgv_model *m, const double x[HGV_NX])
{
    double v = x[HGV_X_V], r = m->planet.radius + x[HGV_X_H];
    if (m->planet.gravity == HGV_GRAVITY_CONSTANT) return 0.5 * v * v + m->planet.g_const * x[HGV_X_H];
    return 0.5 * v * v - m->planet.mu / r;
}

double hgv_dynamic_pressure(double rho, double v)
{
    return dynamic_pressure_v(rho, v);
}

double hgv_load_factor(double lift_accel, double drag_accel)
{
    return load_factor_v(lift_accel, drag_accel);
}
