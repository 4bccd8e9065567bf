/* The re-entry optimal control problem on top of the generic collocation
 * core (ocp.h): callbacks, bounds, scales and objective of a problem file's
 * [solve] section. Guesses are in entry_guess.c, the solve driver in
 * entry_solve.c. */
#include "hgvopt/entry.h"
#include "entry/track_frame.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
/* Physical safety bounds (entry.h): cos(gamma) and cos(phi) divide the
 * heading and longitude rates, V divides the angle rates. */
#define GAMMA_MAX (89.0 * DEG)
#define LAT_MAX (89.0 * DEG)
#define SPEED_MIN 1.0 /* [m/s] */

/* ---- callbacks -------------------------------------------------------------- */

static const double smoother[6] = {0.0, 0.0, 0.0, 10.0, -15.0, 6.0};

/* P . v for the position's unit vector P and a constant vector v. */
static hgv_jet position_dot(const hgv_jet *x, const double *v)
{
    hgv_jet cf = hgv_jet_cos(x[HGV_X_PHI]);
    return hgv_jet_add(hgv_jet_mul(cf, hgv_jet_add(hgv_jet_scale(hgv_jet_cos(x[HGV_X_THETA]), v[0]),
                                                   hgv_jet_scale(hgv_jet_sin(x[HGV_X_THETA]), v[1]))),
                       hgv_jet_scale(hgv_jet_sin(x[HGV_X_PHI]), v[2]));
}

/* The smootherstep S(t) (0 for t <= 0, 1 for t >= 1) as a jet, with the
 * quintic's pattern on all three sides (one pattern everywhere, ocp.h). */
static hgv_jet smoothstep(hgv_jet t)
{
    hgv_jet band = hgv_jet_sq(t);
    if (t.v <= 0.0) return hgv_jet_widen(hgv_jet_scale(t, 0.0), band);
    if (t.v >= 1.0) return hgv_jet_widen(hgv_jet_addc(hgv_jet_scale(t, 0.0), 1.0), band);
    return hgv_jet_poly(t, smoother, 5);
}

hgv_jet hgv_entry_zone_side_eval(const hgv_entry *e, int z, const hgv_jet *x)
{
    double a2 = e->zone[z].fence_in * e->zone[z].fence_in, b2 = e->zone[z].fence_out * e->zone[z].fence_out;
    hgv_jet along = position_dot(x, e->zone[z].along), y = position_dot(x, e->zone[z].cross);
    hgv_jet open = smoothstep(hgv_jet_scale(hgv_jet_addc(hgv_jet_sq(along), -a2), 1.0 / (b2 - a2)));
    if (isfinite(e->zone[z].ceiling)) { /* 1 - (1 - S)(1 - S_h): open above the ceiling too */
        hgv_jet sh = smoothstep(hgv_jet_scale(hgv_jet_addc(x[HGV_X_H], -e->zone[z].ceiling), 1.0 / e->zone[z].band));
        open = hgv_jet_sub(hgv_jet_add(open, sh), hgv_jet_mul(open, sh));
    }
    return hgv_jet_axpy(hgv_jet_scale(y, (double)e->zone[z].side), 2.0, open);
}

hgv_jet hgv_entry_zone_eval(const hgv_entry *e, int z, const hgv_jet *x)
{
    double cr = e->zone[z].cos_radius;
    hgv_jet g = hgv_jet_addc(position_dot(x, e->zone[z].centre), -cr);
    double ceil = e->zone[z].ceiling;
    if (!isfinite(ceil)) return g;
    /* above the ceiling: subtract 2 (1 - cos) S(t), S the C2 smootherstep (entry.h) */
    hgv_jet t = hgv_jet_scale(hgv_jet_addc(x[HGV_X_H], -ceil), 1.0 / e->zone[z].band);
    return hgv_jet_axpy(g, -2.0 * (1.0 - cr), smoothstep(t));
}

hgv_jet hgv_entry_equilibrium_eval(const hgv_entry *e, const hgv_jet *x, const hgv_jet *c)
{
    const hgv_model *m = &e->model;
    hgv_jet r = hgv_jet_addc(x[HGV_X_H], m->planet.radius), v = x[HGV_X_V];
    hgv_jet g = hgv_gravity_accel(&m->planet, r);
    hgv_jet rho = hgv_atmosphere_density(&m->atmosphere, x[HGV_X_H]);
    hgv_jet mach = hgv_jet_const(0.0), cl, cd;
    if (m->vehicle.aero.kind == HGV_AERO_TABLE) mach = hgv_jet_div(v, hgv_atmosphere_sound_speed(&m->atmosphere, x[HGV_X_H]));
    hgv_aero_coefficients(&m->vehicle.aero, c[HGV_U_LIFT], mach, &cl, &cd);
    /* L/m = rho V^2 S C_L / (2 m) */
    hgv_jet lm = hgv_jet_scale(hgv_jet_mul(hgv_jet_mul(rho, hgv_jet_sq(v)), cl), 0.5 * m->vehicle.area / m->vehicle.mass);
    hgv_jet gc = hgv_jet_mul(hgv_jet_sub(g, hgv_jet_div(hgv_jet_sq(v), r)), hgv_jet_cos(x[HGV_X_GAMMA]));
    hgv_jet res = hgv_jet_scale(hgv_jet_sub(gc, hgv_jet_mul(lm, hgv_jet_cos(c[HGV_U_BANK]))), 1.0 / HGV_G0);
    /* held below equilibrium_altitude, faded out by 1 - S over 5 km above it (thin air cannot hold it) */
    if (!isfinite(e->equilibrium_altitude)) return res;
    hgv_jet t = hgv_jet_scale(hgv_jet_addc(x[HGV_X_H], -e->equilibrium_altitude), 1.0 / (5.0 * HGV_ENTRY_ZONE_BAND));
    hgv_jet band = hgv_jet_mul(res, hgv_jet_sq(t)); /* the pattern of res times the fade's quintic */
    if (t.v <= 0.0) return hgv_jet_widen(res, band);
    if (t.v >= 1.0) return hgv_jet_widen(hgv_jet_scale(res, 0.0), band);
    static const double fade[6] = {1.0, 0.0, 0.0, -10.0, 15.0, -6.0};
    return hgv_jet_mul(res, hgv_jet_poly(t, fade, 5));
}

/* f = hgv_dynamics_eval (the simulator's code) with the controls taken from
 * their states where they are states (whose rates are then the OCP's
 * controls), path = the finite limits' quantities, L = heat flux
 * (min-heat-load) plus the control-rate penalty (entry.h). */
static int entry_dynamics(void *ctx, const hgv_jet *x, const hgv_jet *u, hgv_jet *f, hgv_jet *path,
                          hgv_jet *lagrange)
{
    const hgv_entry *e = ctx;
    hgv_jet q[HGV_NP], c[HGV_NU];
    for (int i = 0; i < HGV_NU; i++)
        c[i] = e->control_state[i] >= 0 ? x[e->control_state[i]] : u[i];
    hgv_dynamics_eval(&e->model, x, c, f, (path || lagrange) ? q : NULL);
    for (int i = 0; i < HGV_NU; i++)
        if (e->control_state[i] >= 0) f[e->control_state[i]] = u[i];
    if (path) {
        for (int j = 0; j < e->npath; j++)
            path[j] = q[e->path_quantity[j]];
        if (e->path_equilibrium >= 0) path[e->path_equilibrium] = hgv_entry_equilibrium_eval(e, x, c);
        for (int z = 0; z < e->nzones; z++) {
            path[e->path_zone + z] = hgv_entry_zone_eval(e, z, x);
            if (e->zone[z].side) path[e->zone[z].side_path] = hgv_entry_zone_side_eval(e, z, x);
        }
    }
    if (!lagrange) return 0;
    *lagrange = hgv_jet_scale(q[HGV_P_HEAT], e->heat_lagrange ? 1.0 : 0.0);
    for (int i = 0; i < HGV_NU && e->rate_weight > 0.0; i++)
        if (e->control_state[i] >= 0)
            *lagrange = hgv_jet_axpy(*lagrange, e->rate_weight, hgv_jet_sq(hgv_jet_scale(u[i], 1.0 / e->rate_ref[i])));
    return 0;
}

/* Mayer term phi(x(tf), tf) of the objective (minimised form). */
static int entry_mayer(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out)
{
    const hgv_entry *e = ctx;
    hgv_jet down, cross;
    switch (e->objective) {
    case HGV_OBJ_MAX_DOWNRANGE:
    case HGV_OBJ_MAX_CROSSRANGE:
        hgv_range_eval(e->model.planet.radius, e->x0[HGV_X_THETA], e->x0[HGV_X_PHI], e->x0[HGV_X_PSI],
                       xf[HGV_X_THETA], xf[HGV_X_PHI], &down, &cross);
        /* J = -(w_d downrange + w_c crossrange): (1, 0) or (0, 1) unless a footprint direction */
        out[0] = hgv_jet_neg(
            hgv_jet_add(hgv_jet_scale(down, e->weight_down), hgv_jet_scale(cross, e->weight_cross)));
        return 0;
    case HGV_OBJ_MIN_TIME:
        out[0] = tf;
        return 0; /* J = tf */
    case HGV_OBJ_MAX_TIME:
        out[0] = hgv_jet_neg(tf);
        return 0; /* J = -tf */
    case HGV_OBJ_MAX_VELOCITY:
        out[0] = hgv_jet_neg(xf[HGV_X_V]);
        return 0; /* J = -V(tf) */
    case HGV_OBJ_MIN_HEAT_LOAD:
        break; /* Lagrange only: no Mayer function is set */
    }
    return 1;
}

/* ---- bounds ------------------------------------------------------------------- */

/* Path bounds: [bounds] intersected with the safety bounds. The altitude
 * floor is 0, or the final altitude floor when that lies below ground. */
static void state_bounds(const hgv_problem *p, hgv_ocp *o)
{
    double lo[HGV_NX] = {0.0, -INFINITY, -LAT_MAX, SPEED_MIN, -GAMMA_MAX, -INFINITY};
    double hi[HGV_NX] = {INFINITY, INFINITY, LAT_MAX, INFINITY, GAMMA_MAX, INFINITY};
    double hf_lo = p->xf[HGV_X_H].lo;
    if (isfinite(hf_lo) && hf_lo < 0.0) lo[HGV_X_H] = hf_lo;
    for (int i = 0; i < HGV_NX; i++) {
        o->x_lo[i] = fmax(p->xpath[i].lo, lo[i]);
        o->x_hi[i] = fmin(p->xpath[i].hi, hi[i]);
        o->x0_lo[i] = o->x0_hi[i] = p->x0[i];
        o->xf_lo[i] = p->xf[i].lo;
        o->xf_hi[i] = p->xf[i].hi;
    }
    o->u_lo[HGV_U_LIFT] = p->lift_min;
    o->u_hi[HGV_U_LIFT] = p->lift_max;
    o->u_lo[HGV_U_BANK] = p->bank_min;
    o->u_hi[HGV_U_BANK] = p->bank_max;
    /* a control flown as a state keeps its bounds along the path, starts and
     * ends free within them; its rate, the OCP control, is bounded by the limit */
    int state_of[HGV_NU];
    double rate[HGV_NU];
    hgv_problem_control_states(p, state_of);
    hgv_problem_rate_limits(p, rate);
    for (int i = 0; i < HGV_NU; i++) {
        int s = state_of[i];
        if (s < 0) continue;
        o->x_lo[s] = o->x0_lo[s] = o->xf_lo[s] = o->u_lo[i];
        o->x_hi[s] = o->x0_hi[s] = o->xf_hi[s] = o->u_hi[i];
        if (isfinite(p->u0[i])) o->x0_lo[s] = o->x0_hi[s] = p->u0[i]; /* [initial] lift / bank */
        o->u_lo[i] = -rate[i];
        o->u_hi[i] = rate[i];
    }
    o->tf_lo = p->final_time.lo;
    o->tf_hi = p->final_time.hi;
}

void hgv_entry_state_bounds(const hgv_problem *p, hgv_ocp *o) { state_bounds(p, o); }

void hgv_entry_controls(const hgv_entry *e, const double *x, const double *u, double c[HGV_NU])
{
    for (int i = 0; i < HGV_NU; i++)
        c[i] = e->control_state[i] >= 0 ? x[e->control_state[i]] : u[i];
}

static const char *path_names[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};

/* One path constraint c <= limit per finite limit, scaled by the limit. */
static void path_constraints(const hgv_problem *p, hgv_entry *e, hgv_ocp *o)
{
    e->npath = 0;
    for (int q = 0; q < HGV_NP; q++) {
        double lim = p->limit[q];
        if (!isfinite(lim)) continue;
        int j = e->npath++;
        e->path_quantity[j] = q;
        o->path_lo[j] = -INFINITY;
        o->path_hi[j] = lim;
        o->path_scale[j] = lim > 0.0 ? lim : 1.0;
        snprintf(o->path_name[j], HGV_OCP_NAME_LEN, "%s", path_names[q]);
    }
    int j = e->npath;
    e->path_equilibrium = -1;
    if (isfinite(p->equilibrium_glide)) {
        e->path_equilibrium = j;
        e->equilibrium_tol = p->equilibrium_glide;
        e->equilibrium_altitude = p->equilibrium_altitude;
        o->path_lo[j] = -p->equilibrium_glide;
        o->path_hi[j] = p->equilibrium_glide;
        o->path_scale[j] = p->equilibrium_glide;
        snprintf(o->path_name[j++], HGV_OCP_NAME_LEN, "equilibrium glide");
    }
    e->path_zone = j;
    e->nzones = p->nzones;
    double R = p->model.planet.radius;
    for (int z = 0; z < p->nzones; z++, j++) {
        const hgv_zone *zn = &p->zones[z];
        hgv_track_unit_vector(zn->latitude, zn->longitude, e->zone[z].centre);
        e->zone[z].cos_radius = cos((zn->radius + zn->margin) / R); /* the margin keeps chords outside */
        e->zone[z].ceiling = zn->ceiling;
        e->zone[z].band = HGV_ENTRY_ZONE_BAND;
        o->path_lo[j] = -INFINITY;
        o->path_hi[j] = 0.0;
        o->path_scale[j] = 1.0 - e->zone[z].cos_radius;
        snprintf(o->path_name[j], HGV_OCP_NAME_LEN, "zone %s", zn->name);
    }
    for (int z = 0; z < p->nzones; z++) { /* the sides held (entry.h, "Holding a side") */
        const hgv_zone *zn = &p->zones[z];
        e->zone[z].side = zn->pass == HGV_PASS_LEFT ? 1 : zn->pass == HGV_PASS_RIGHT ? -1 : 0;
        e->zone[z].side_path = -1;
        if (!e->zone[z].side) continue;
        hgv_zone_frame f;
        hgv_entry_zone_frame(p, z, &f);
        const double *Z = e->zone[z].centre;
        double *a = e->zone[z].along, *c = e->zone[z].cross, n = 0.0;
        a[0] = f.n0[1] * Z[2] - f.n0[2] * Z[1]; /* A = n0 x Z, C = Z x A */
        a[1] = f.n0[2] * Z[0] - f.n0[0] * Z[2];
        a[2] = f.n0[0] * Z[1] - f.n0[1] * Z[0];
        for (int i = 0; i < 3; i++)
            n += a[i] * a[i];
        if (!(n > 1e-24)) { /* the centre at the frame's pole: no sides to tell */
            e->zone[z].side = 0;
            continue;
        }
        for (int i = 0; i < 3; i++)
            a[i] /= sqrt(n);
        c[0] = Z[1] * a[2] - Z[2] * a[1];
        c[1] = Z[2] * a[0] - Z[0] * a[2];
        c[2] = Z[0] * a[1] - Z[1] * a[0];
        e->zone[z].fence_in = sin(0.5 * zn->radius / R);
        e->zone[z].fence_out = sin(0.9 * zn->radius / R);
        e->zone[z].side_path = j;
        o->path_lo[j] = 0.0;
        o->path_hi[j] = INFINITY;
        o->path_scale[j] = sin(zn->radius / R);
        snprintf(o->path_name[j++], HGV_OCP_NAME_LEN, "zone %s side", zn->name);
    }
    o->npath = j;
}

/* ---- scales ------------------------------------------------------------------- */

static double finite_abs_max(double a, double b)
{
    double m = 0.0;
    if (isfinite(a)) m = fabs(a);
    if (isfinite(b) && fabs(b) > m) m = fabs(b);
    return m;
}

/* Characteristic length, speed, time [m, m/s, s] (entry.h). */
static void reference_scales(const hgv_problem *p, hgv_entry_scaling s, hgv_entry *e)
{
    double R = p->model.planet.radius;
    double g = hgv_gravity_accel(&p->model.planet, hgv_jet_const(R)).v; /* surface gravity */
    e->length = R;
    e->speed = sqrt(g * R);
    e->time = sqrt(R / g);
    if (s != HGV_ENTRY_SCALE_VARIABLE) return;
    e->length = fmax(fmax(fabs(p->x0[HGV_X_H]), finite_abs_max(p->xf[HGV_X_H].lo, p->xf[HGV_X_H].hi)), 1.0);
    e->speed = fmax(fmax(fabs(p->x0[HGV_X_V]), finite_abs_max(p->xf[HGV_X_V].lo, p->xf[HGV_X_V].hi)), 1.0);
    e->time = p->time_guess;
}

/* Heat-flux size [W/m^2] for the heat-load objective: the limit when set,
 * else the flux at the start. */
static double heat_scale(const hgv_problem *p)
{
    if (isfinite(p->limit[HGV_P_HEAT]) && p->limit[HGV_P_HEAT] > 0.0) return p->limit[HGV_P_HEAT];
    double u[HGV_NU] = {p->lift_max, 0.0}, f[HGV_NX], q[HGV_NP];
    hgv_dynamics_eval_d(&p->model, p->x0, u, f, q);
    return isfinite(q[HGV_P_HEAT]) && q[HGV_P_HEAT] > 0.0 ? q[HGV_P_HEAT] : 1.0;
}

static void set_scales(const hgv_problem *p, const hgv_entry *e, hgv_ocp *o)
{
    double R = p->model.planet.radius;
    for (int i = 0; i < HGV_NX; i++)
        o->x_scale[i] = 1.0; /* angles [rad] */
    o->x_scale[HGV_X_H] = e->length;
    o->x_scale[HGV_X_V] = e->speed;
    o->t_scale = e->time;
    int alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
    o->u_scale[HGV_U_LIFT] = (!alpha && p->lift_max > 0.0) ? p->lift_max : 1.0;
    o->u_scale[HGV_U_BANK] = 1.0;
    for (int i = 0; i < HGV_NU; i++) /* a control state keeps the control's scale; its rate has rate_ref */
        if (e->control_state[i] >= 0) {
            o->x_scale[e->control_state[i]] = o->u_scale[i];
            o->u_scale[i] = e->rate_ref[i];
        }
    switch (p->objective) {
    case HGV_OBJ_MAX_DOWNRANGE:
    case HGV_OBJ_MAX_CROSSRANGE:
        o->obj_scale = R;
        break;
    case HGV_OBJ_MIN_TIME:
    case HGV_OBJ_MAX_TIME:
        o->obj_scale = e->time;
        break;
    case HGV_OBJ_MAX_VELOCITY:
        o->obj_scale = e->speed;
        break;
    case HGV_OBJ_MIN_HEAT_LOAD:
        o->obj_scale = heat_scale(p) * e->time;
        break;
    }
}

static void set_names(const hgv_entry *e, hgv_ocp *o)
{
    static const char *xn[HGV_NX] = {"altitude", "longitude",         "latitude",
                                     "velocity", "flight-path angle", "heading"};
    static const char *un[HGV_NU] = {"lift control", "bank"};
    for (int i = 0; i < HGV_NX; i++)
        snprintf(o->x_name[i], HGV_OCP_NAME_LEN, "%s", xn[i]);
    for (int i = 0; i < HGV_NU; i++) {
        snprintf(o->u_name[i], HGV_OCP_NAME_LEN, "%s%s", un[i], e->control_state[i] >= 0 ? " rate" : "");
        if (e->control_state[i] >= 0) snprintf(o->x_name[e->control_state[i]], HGV_OCP_NAME_LEN, "%s", un[i]);
    }
}

/* Controls flown as states (entry.h, "Rate limits"): which, their rate
 * scales and the penalty weight in objective units per unit time. */
static void control_states(const hgv_problem *p, hgv_entry *e)
{
    double rate[HGV_NU], range[HGV_NU] = {p->lift_max - p->lift_min, p->bank_max - p->bank_min};
    e->ncontrol_states = hgv_problem_control_states(p, e->control_state);
    hgv_problem_rate_limits(p, rate);
    for (int i = 0; i < HGV_NU; i++) {
        double r = isfinite(rate[i]) ? rate[i] : range[i] / e->time;
        e->rate_ref[i] = isfinite(r) && r > 0.0 ? r : 1.0;
    }
}

/* ---- setup ------------------------------------------------------------------- */

hgv_status hgv_entry_setup(const hgv_problem *p, hgv_entry_scaling scaling, hgv_entry *e, hgv_ocp *ocp,
                           hgv_error *err)
{
    if (!p || !e || !ocp) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "p, e and ocp are required");
    if (!p->has_solve)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, "solve",
                                "the problem has no [solve] section (objective = ...)");
    memset(e, 0, sizeof *e);
    e->model = p->model;
    e->objective = p->objective;
    e->weight_down = p->objective == HGV_OBJ_MAX_DOWNRANGE;
    e->weight_cross = p->objective == HGV_OBJ_MAX_CROSSRANGE;
    for (int i = 0; i < HGV_NX; i++)
        e->x0[i] = p->x0[i];
    reference_scales(p, scaling, e);

    control_states(p, e);
    e->nx = HGV_NX + e->ncontrol_states;
    hgv_ocp_init(ocp, e->nx, HGV_NU, 0, 0);
    ocp->ctx = e;
    ocp->dynamics = entry_dynamics;
    e->heat_lagrange = p->objective == HGV_OBJ_MIN_HEAT_LOAD;
    ocp->has_lagrange = e->heat_lagrange || (e->ncontrol_states > 0 && p->control_rate_weight > 0.0);
    ocp->mayer = e->heat_lagrange ? NULL : entry_mayer;
    state_bounds(p, ocp);
    path_constraints(p, e, ocp);
    set_scales(p, e, ocp);
    set_names(e, ocp);
    e->rate_weight = p->control_rate_weight * ocp->obj_scale / e->time;
    hgv_status st = hgv_ocp_check(ocp, err);
    if (st != HGV_OK && err) snprintf(err->file, sizeof err->file, "%s", p->file);
    return st;
}

const char *hgv_entry_objective_unit(hgv_objective o)
{
    switch (o) {
    case HGV_OBJ_MAX_DOWNRANGE:
    case HGV_OBJ_MAX_CROSSRANGE:
        return "m";
    case HGV_OBJ_MIN_TIME:
    case HGV_OBJ_MAX_TIME:
        return "s";
    case HGV_OBJ_MAX_VELOCITY:
        return "m/s";
    case HGV_OBJ_MIN_HEAT_LOAD:
        return "J/m2";
    }
    return "";
}
