/* The source paper's simplified 5-state simulator, exactly as printed
 * (design.md, "The source paper's simulator"), quirks included:
 *   state (V, gamma, h [km], theta, phi); r = R + h;
 *   rho = max(rho0 exp(-h/H), 1e-12);  q = rho V^2 / 2;
 *   L = q S C_L;  D = q S (C_L / LD if C_L > 0 else 0.1);
 *   dV/dt     = -D/m - g sin gamma
 *   dgamma/dt = L cos sigma / (m V) - (g/V - V/r) cos gamma
 *   dh/dt     = V sin gamma / 1000                       [km/s]
 *   dtheta/dt = V cos gamma / r
 *   dphi/dt   = L sin sigma / (m V cos gamma + 1e-12)    (Eq. 5: a heading rate)
 * The density, gravity and heat flux come from the shared model layer (the
 * problem file selects the paper's exponential air, constant g = 9.806 and
 * Sutton-Graves k = 1.83e-4); only the floor, the drag quirk and the
 * equations above live here. The state is kept in km, as printed, so that
 * the rounding matches the paper's; it is converted to metres at the API. */
#include "sim/paper.h"
#include "sim/rk4.h"
#include "sim/sim_impl.h"

#include <math.h>

enum { P_V, P_GAMMA, P_H, P_THETA, P_PHI, P_N }; /* the paper's state; h in km */

#define PAPER_CD_NO_LIFT 0.1 /* C_D the paper uses whenever C_L <= 0 */
#define PAPER_EPS 1e-12      /* the paper's guard in Eq. 5's denominator */
#define KM 1000.0            /* [m] */

typedef struct {
    const hgv_model *m;
    hgv_control_fn law;
    void *ctx;
} paper_sys;

/* Control and forces at one state. */
typedef struct {
    double u[HGV_NU];
    double rho, qbar, lift, drag; /* [kg/m^3], [Pa], [N], [N] */
} paper_forces;

double hgv_paper_density(const hgv_atmosphere *a, double h)
{
    double rho = hgv_atmosphere_density(a, hgv_jet_const(h)).v;
    return rho < HGV_PAPER_RHO_FLOOR ? HGV_PAPER_RHO_FLOOR : rho; /* max(rho, 1e-12); NaN passes */
}

/* Paper state -> 3-DOF layout (h in m, heading 0). */
static void to_state(const double y[P_N], double x[HGV_NX])
{
    x[HGV_X_H] = y[P_H] * KM;
    x[HGV_X_THETA] = y[P_THETA];
    x[HGV_X_PHI] = y[P_PHI];
    x[HGV_X_V] = y[P_V];
    x[HGV_X_GAMMA] = y[P_GAMMA];
    x[HGV_X_PSI] = 0.0;
}

/* The law's control and the paper's lift and drag at (t, y). Non-zero when
 * the law fails. */
static int forces(const paper_sys *s, double t, const double y[P_N], paper_forces *f)
{
    const hgv_vehicle *veh = &s->m->vehicle;
    double x[HGV_NX];
    to_state(y, x);
    if (s->law(s->ctx, s->m, t, x, f->u)) return 1;
    double cl = f->u[HGV_U_LIFT];
    double cd = cl > 0 ? cl / veh->aero.lift_to_drag : PAPER_CD_NO_LIFT; /* the drag quirk */
    f->rho = hgv_paper_density(&s->m->atmosphere, x[HGV_X_H]);
    f->qbar = hgv_dynamic_pressure(f->rho, y[P_V]);
    f->lift = f->qbar * veh->area * cl;       /* L = q S C_L */
    f->drag = f->qbar * veh->area * cd;       /* D = q S C_D */
    return 0;
}

/* dy/dt of the paper's equations (header comment). */
static int rhs(const paper_sys *s, double t, const double y[P_N], double dy[P_N])
{
    paper_forces f;
    if (forces(s, t, y, &f)) return 1;
    double mass = s->m->vehicle.mass, v = y[P_V], gam = y[P_GAMMA], sig = f.u[HGV_U_BANK];
    double r = s->m->planet.radius + y[P_H] * KM;
    double g = hgv_gravity_accel(&s->m->planet, hgv_jet_const(r)).v;
    dy[P_V] = -f.drag / mass - g * sin(gam);
    dy[P_GAMMA] = f.lift * cos(sig) / (mass * v) - (g / v - v / r) * cos(gam);
    dy[P_H] = v * sin(gam) / KM;
    dy[P_THETA] = v * cos(gam) / r;
    dy[P_PHI] = f.lift * sin(sig) / (mass * v * cos(gam) + PAPER_EPS);
    return 0;
}

/* hgv_rk4_rhs over the paper's state. */
static int rk4_rhs(const void *ctx, double t, const double *y, double *dy)
{
    return rhs(ctx, t, y, dy);
}

/* The sample the paper records at (t, y): state, control, Sutton-Graves q,
 * dynamic pressure and load factor sqrt(L^2 + D^2) / (m g0). */
static int sample(const paper_sys *s, double t, const double y[P_N], hgv_sample *smp)
{
    paper_forces f;
    if (forces(s, t, y, &f)) return 1;
    const hgv_vehicle *veh = &s->m->vehicle;
    smp->t = t;
    to_state(y, smp->x);
    smp->u[HGV_U_LIFT] = f.u[HGV_U_LIFT];
    smp->u[HGV_U_BANK] = f.u[HGV_U_BANK];
    smp->path[HGV_P_HEAT] =
        hgv_heating_flux(&veh->heating, hgv_jet_const(f.rho), hgv_jet_const(y[P_V]), hgv_jet_const(0.0)).v;
    smp->path[HGV_P_QBAR] = f.qbar;
    smp->path[HGV_P_LOAD] = hgv_load_factor(f.lift / veh->mass, f.drag / veh->mass);
    return 0;
}

/* The paper's stop test, after recording: h <= floor, V <= floor, or the
 * time limit reached. */
static hgv_stop_reason stop_test(const hgv_sim_options *o, const double y[P_N], int at_time_limit)
{
    if (y[P_H] <= o->min_altitude / KM) return HGV_STOP_ALTITUDE;
    if (y[P_V] <= o->min_velocity) return HGV_STOP_VELOCITY;
    if (at_time_limit) return HGV_STOP_TIME;
    return HGV_STOP_NONE;
}

static int all_finite(const double y[P_N])
{
    for (int i = 0; i < P_N; i++)
        if (!isfinite(y[i])) return 0;
    return 1;
}

hgv_status hgv_paper_run(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                         hgv_control_fn law, void *law_ctx, hgv_trajectory *traj, hgv_sim_result *res,
                         hgv_error *err)
{
    paper_sys s = {m, law, law_ctx};
    double y[P_N] = {x0[HGV_X_V], x0[HGV_X_GAMMA], x0[HGV_X_H] / KM, x0[HGV_X_THETA], x0[HGV_X_PHI]};
    /* t = n dt, n = 0 .. nmax with nmax dt <= max_time: the paper's t <= 1800 s */
    long nmax = (long)floor(o->max_time / o->step + 1e-9);
    for (long n = 0;; n++) {
        double t = (double)n * o->step;
        hgv_sample smp;
        if (sample(&s, t, y, &smp))
            return hgv_error_set(err, HGV_ERR_EVAL, __func__, "the control law failed at t = %g s", t);
        hgv_stop_reason why = stop_test(o, y, n >= nmax);
        hgv_status st =
            hgv_sim_record_sample(traj, res, &smp, why != HGV_STOP_NONE || n % o->record_every == 0, err);
        if (st != HGV_OK) return st;
        if (why != HGV_STOP_NONE) {
            res->reason = why;
            res->steps = (int)n;
            return HGV_OK;
        }
        if (hgv_rk4_step(P_N, rk4_rhs, &s, t, o->step, y, y))
            return hgv_error_set(err, HGV_ERR_EVAL, __func__,
                                 "the control law failed in the step from t = %g s", t);
        if (!all_finite(y))
            return hgv_error_set(err, HGV_ERR_EVAL, __func__, "non-finite paper-model state after t = %g s",
                                 t);
    }
}
