/* hgvopt — the model equations, written once, instantiated twice.
 *
 * Every physics formula of the model layer (gravity, atmosphere density,
 * US76 layers, aerodynamics, heating, the 3-DOF right-hand side and path
 * quantities) is written here once, in the generic arithmetic below:
 *   J            the number type
 *   ADD SUB MUL DIV ADDC SCALE NEG RDIV SQ POWC SQRT EXP SIN COS TAN POLY
 *   CONST(c)     a constant, VAL(a) the value of a
 *   WIDEN(a, b)  a, with the derivative pattern of b added (jet.h): where a
 *                branch on a value drops a dependency, the branch keeps
 *                the pattern of the others, so that one pattern holds at
 *                every point (the value instantiation: a, b unevaluated)
 *   FN(name)     the name of the instantiated function
 * A translation unit includes this header (it has no include guard) once
 * per instantiation:
 *   HGV_EQS_VALUE undefined or 0: J = hgv_jref, a jet by reference, the
 *       jet operations of jet_ops.h writing into the open arena
 *       (jet_arena.h), FN(x) = x##_j — exact gradients and Hessians;
 *   HGV_EQS_VALUE 1: J = double, the value parts of the very same
 *       operations (jet_value.h), FN(x) = x##_v — the value-only fast path of
 *       the simulator, bit-identical to the jet path at n = 0.
 * The public functions (hgv_gravity_accel, hgv_atmosphere_density,
 * hgv_aero_coefficients, hgv_heating_flux, hgv_ussa76_eval,
 * hgv_dynamics_eval) are thin wrappers over the _j instantiation, each
 * in an arena of its own (jet_arena.h);
 * hgv_dynamics_eval_d calls the _v one. */
#include "hgvopt/dynamics.h"
#include "model/jet_arena.h"
#include "model/jet_value.h"
#include "model/ussa76.h"

#include <math.h>
#include <stddef.h>

#if defined(HGV_EQS_VALUE) && HGV_EQS_VALUE
#define J double
#define FN(x) x##_v
#define ADD hgv_val_add
#define SUB hgv_val_sub
#define MUL hgv_val_mul
#define DIV hgv_val_div
#define ADDC hgv_val_addc
#define SCALE hgv_val_scale
#define NEG hgv_val_neg
#define RDIV hgv_val_rdiv
#define SQ hgv_val_sq
#define POWC hgv_val_powc
#define SQRT sqrt
#define EXP exp
#define SIN sin
#define COS cos
#define TAN tan
#define POLY hgv_val_poly
#define CONST(c) ((double)(c))
#define VAL(a) (a)
#define WIDEN(a, b) (a)
#else
#define J hgv_jref
#define FN(x) x##_j
#define ADD hgv_jr_add
#define SUB hgv_jr_sub
#define MUL hgv_jr_mul
#define DIV hgv_jr_div
#define ADDC hgv_jr_addc
#define SCALE hgv_jr_scale
#define NEG hgv_jr_neg
#define RDIV hgv_jr_rdiv
#define SQ hgv_jr_sq
#define POWC hgv_jr_powc
#define SQRT hgv_jr_sqrt
#define EXP hgv_jr_exp
#define SIN hgv_jr_sin
#define COS hgv_jr_cos
#define TAN hgv_jr_tan
#define POLY hgv_jr_poly
#define CONST hgv_jr_const
#define VAL(a) ((a)->v)
#define WIDEN hgv_jr_widen
#endif

#ifndef HGV_EQS_CONSTANTS
#define HGV_EQS_CONSTANTS
#define HGV_R_AIR 287.053 /* specific gas constant of air [J/(kg K)] */
#define HGV_GAMMA_AIR 1.4 /* ratio of specific heats */
/* US76 constants. */
#define HGV_R_EARTH_GEOPOT 6356766.0 /* r0 for geopotential altitude [m] */
#define HGV_G0_STD 9.80665           /* [m/s^2] */
#define HGV_R_STAR 8.31432           /* universal gas constant [J/(mol K)] (1976 value) */
#define HGV_M0_AIR 0.0289644         /* sea-level molar mass [kg/mol] */
/* Exact unit conversions for the Shuttle heating formula (English units). */
#define HGV_SLUG_FT3_IN_KG_M3 515.3788183931961 /* 14.5939029372 kg / 0.028316846592 m^3 */
#define HGV_FT_IN_M 0.3048
#define HGV_BTU_FT2S_IN_W_M2 11356.526682226    /* 1055.05585262 J / 0.09290304 m^2 */
/* Betts, Practical Methods for Optimal Control, 2nd ed., example 6.1;
 * alpha-hat in degrees: C_L, C_D and the heating factor q_a. */
static const double hgv_shuttle_cl[2] = {-0.20704, 0.029244};
static const double hgv_shuttle_cd[3] = {0.07854, -0.61592e-2, 0.621408e-3};
/* Rounded temperature corners of the speed of sound (see sound_speed). */
#define HGV_SOUND_ROUND_W 3000.0 /* half-width w [m] */
static const double hgv_round_c[5] = {3.0 / 16, -8.0 / 16, 6.0 / 16, 0.0, -1.0 / 16};
static const double hgv_round_s[6] = {0.0, 0.0, 0.0, 10.0, -15.0, 6.0};
static const double hgv_shuttle_qa[4] = {1.0672181, -0.19213774e-1, 0.21286289e-3, -0.10117249e-5};
#endif

/* ---- gravity ------------------------------------------------------------ */
static inline J FN(gravity_accel)(const hgv_planet *p, J r)
{
    if (p->gravity == HGV_GRAVITY_CONSTANT) return CONST(p->g_const);
    return RDIV(p->mu, SQ(r)); /* g = mu / r^2 */
}

/* ---- US Standard Atmosphere 1976 (tables and layer search in ussa76.c) --- */
static inline void FN(ussa76_lower)(J h, J *t, J *p, J *rho)
{
    /* Z = r0 h / (r0 + h): geopotential altitude */
    J z = DIV(SCALE(h, HGV_R_EARTH_GEOPOT), ADDC(h, HGV_R_EARTH_GEOPOT));
    const double *l = hgv_ussa76_layer(VAL(z));
    double zb = l[0], tb = l[1], lb = l[2], pb = l[3];
    J dz = ADDC(z, -zb);
    double c = HGV_G0_STD * HGV_M0_AIR / HGV_R_STAR; /* g0 M0 / R* [K/m] */
    *t = ADDC(SCALE(dz, lb), tb);
    if (lb != 0.0) /* p = pb (Tb / T)^(g0 M0 / (R* L)) */
        *p = SCALE(POWC(SCALE(*t, 1.0 / tb), -c / lb), pb);
    else /* p = pb exp(-g0 M0 (Z - Zb) / (R* Tb)) */
        *p = SCALE(EXP(SCALE(dz, -c / tb)), pb);
    *rho = DIV(SCALE(*p, HGV_M0_AIR / HGV_R_STAR), *t); /* rho = p M0 / (R* T) */
}

static inline void FN(ussa76_upper)(J h, J *t, J *p, J *rho)
{
    const double *s = hgv_ussa76_upper_row(VAL(h)); /* rows {h, rho, T}, s and s + 3 */
    double h0 = s[0], h1 = s[3];
    double slope = log(s[4] / s[1]) / (h1 - h0); /* -1/H of the segment */
    J dh = ADDC(h, -h0);
    *rho = SCALE(EXP(SCALE(dh, slope)), s[1]);
    double tslope = (s[5] - s[2]) / (h1 - h0);
    if (VAL(h) > h1) /* isothermal beyond the table, at its last temperature (pattern of the slope below) */
        *t = WIDEN(CONST(s[5]), dh);
    else
        *t = ADDC(SCALE(dh, tslope), s[2]);
    *p = MUL(SCALE(*rho, HGV_R_STAR / HGV_M0_AIR), *t); /* ideal gas, M0 */
}

static inline void FN(ussa76_eval)(J h, J *t, J *p, J *rho)
{
    if (VAL(h) < HGV_USSA76_UPPER_BASE)
        FN(ussa76_lower)(h, t, p, rho);
    else
        FN(ussa76_upper)(h, t, p, rho);
}

/* ---- atmosphere density ------------------------------------------------- */
static inline J FN(atmosphere_density)(const hgv_atmosphere *a, J h)
{
    if (a->kind == HGV_ATMOSPHERE_USSA76) {
        J t, p, rho;
        FN(ussa76_eval)(h, &t, &p, &rho);
        return rho;
    }
    return SCALE(EXP(SCALE(h, -1.0 / a->scale_height)), a->rho0); /* rho0 e^(-h/H) */
}

/* ---- speed of sound ----------------------------------------------------- */
/* USSA76: a = sqrt(gamma R T_s(h)), T_s the standard's temperature with its
 * corners rounded, so that the Mach number (and the tabulated aerodynamics
 * through it) is C^2 in altitude. T is piecewise linear: in geopotential Z
 * below 86 km (slope jumps dL at the layer bases, and at 86 km, where the
 * isothermal upper table takes over, with a step dT = -0.076 K: the
 * table's 186.87 K against the layers' 186.946 K), in h above (slope jumps
 * at the table rows). Within w = HGV_SOUND_ROUND_W of a corner s0, with
 * x = (s - s0)/w:  T_s = T + dL w c(|x|), c(u) = (3 - 8u + 6u^2 - u^4)/16,
 * i.e. T follows the quartic with T'' = 3 dL (1 - x^2) / (4 w); and at
 * 86 km also T_s = T -+ dT S((1 - |x|)/2) above / below, S(t) the quintic
 * smoothstep t^3 (10 - 15t + 6t^2). Both are C^2 at |x| = 1 and cancel the
 * kink / step at x = 0. Outside the bands T_s = T; inside, |T_s - T| <= the
 * sum over the bands containing h of 3/16 w |dL| (+ |dT|/2 at 86 km): at
 * most 4.22 K (110 km), 3.66 K (11 km), under 0.9 % in a. w = 3 km: with
 * 1 - 2 km the optimiser still cycles on the CAV-H problems. */
static inline J FN(round_corner)(J s, double s0, double dl, int above)
{
    J u = SCALE(ADDC(s, -s0), 1.0 / HGV_SOUND_ROUND_W); /* |x| */
    if (!above) u = NEG(u);
    return SCALE(POLY(u, hgv_round_c, 4), dl * HGV_SOUND_ROUND_W);
}

static inline J FN(round_step)(J s, double s0, double dt, int above)
{
    J u = SCALE(ADDC(s, -s0), 1.0 / HGV_SOUND_ROUND_W);
    if (!above) u = NEG(u);
    return SCALE(POLY(ADDC(SCALE(u, -0.5), 0.5), hgv_round_s, 5), above ? -dt : dt);
}

static inline J FN(ussa76_sound_temperature)(J h)
{
    J t, p, rho;
    FN(ussa76_eval)(h, &t, &p, &rho);
    int nl, nu;
    const double *l = hgv_ussa76_layers(&nl), *r = hgv_ussa76_upper_rows(&nu);
    const double w = HGV_SOUND_ROUND_W, hv = VAL(h), hb = HGV_USSA76_UPPER_BASE;
    double zv = HGV_R_EARTH_GEOPOT * hv / (hv + HGV_R_EARTH_GEOPOT);
    double zb = HGV_R_EARTH_GEOPOT * hb / (hb + HGV_R_EARTH_GEOPOT);
    if (zv < zb + w) { /* corners in Z */
        J z = DIV(SCALE(h, HGV_R_EARTH_GEOPOT), ADDC(h, HGV_R_EARTH_GEOPOT));
        for (int b = 1; b < nl; b++)
            if (fabs(zv - l[4 * b]) < w)
                t = ADD(t, FN(round_corner)(z, l[4 * b], l[4 * b + 2] - l[4 * b - 2], zv >= l[4 * b]));
        if (fabs(zv - zb) < w) { /* the table's first segment is isothermal: slope 0 in Z too */
            const double *top = l + 4 * (nl - 1);
            double dl = (r[5] - r[2]) / (r[3] - r[0]) - top[2];
            double dt = r[2] - (top[1] + top[2] * (zb - top[0]));
            t = ADD(t, FN(round_corner)(z, zb, dl, hv >= hb));
            t = ADD(t, FN(round_step)(z, zb, dt, hv >= hb));
        }
    }
    for (int i = 1; i < nu; i++) { /* corners in h at the table rows; isothermal beyond the last */
        const double *q = r + 3 * i;
        if (fabs(hv - q[0]) >= w) continue;
        double before = (q[2] - q[-1]) / (q[0] - q[-3]);
        double after = i < nu - 1 ? (q[5] - q[2]) / (q[3] - q[0]) : 0.0;
        t = ADD(t, FN(round_corner)(h, q[0], after - before, i < nu - 1 ? hv >= q[0] : hv > q[0]));
    }
    return t;
}

static inline J FN(sound_speed)(const hgv_atmosphere *a, J h)
{
    if (a->kind == HGV_ATMOSPHERE_USSA76)
        return SQRT(SCALE(FN(ussa76_sound_temperature)(h), HGV_GAMMA_AIR * HGV_R_AIR));
    return CONST(sqrt(HGV_GAMMA_AIR * HGV_G0 * a->scale_height)); /* isothermal: R T = g0 H */
}

/* ---- tabulated aerodynamics: tensor-product natural cubic spline -------- */
/* Weights of f(v) = w0 f_k + w1 f_k+1 + w2 f''_k + w3 f''_k+1 on knots x[n]
 * (the cubic spline in its second-derivative form: A = (x_k+1 - v)/h,
 * B = 1 - A, w2 = (A^3 - A) h^2/6, w3 = (B^3 - B) h^2/6); beyond an end the
 * tangent line there, f(x_end) + d f'(x_end). Returns k. */
static inline int FN(spline_weights)(const double *x, int n, J v, J w[4])
{
    double vv = VAL(v);
    int lo = 0, hi = n - 1; /* x[lo] <= vv < x[hi] for the cell */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (vv >= x[mid]) lo = mid; else hi = mid;
    }
    int k = lo;
    double h = x[k + 1] - x[k];
    if (vv < x[0]) { /* d = v - x0 < 0: f0 + d [(f1 - f0)/h - h/3 f''0 - h/6 f''1] */
        J d = ADDC(v, -x[0]);
        w[0] = ADDC(SCALE(d, -1.0 / h), 1.0);
        w[1] = SCALE(d, 1.0 / h);
        w[2] = WIDEN(SCALE(d, -h / 3.0), SQ(d)); /* the cubic's pattern of the cells */
        w[3] = WIDEN(SCALE(d, -h / 6.0), SQ(d));
    } else if (vv > x[n - 1]) { /* d = v - xn > 0: fn + d [(fn - fn-1)/h + h/6 f''n-1 + h/3 f''n] */
        J d = ADDC(v, -x[n - 1]);
        w[0] = SCALE(d, -1.0 / h);
        w[1] = ADDC(SCALE(d, 1.0 / h), 1.0);
        w[2] = WIDEN(SCALE(d, h / 6.0), SQ(d));
        w[3] = WIDEN(SCALE(d, h / 3.0), SQ(d));
    } else {
        J b = SCALE(ADDC(v, -x[k]), 1.0 / h), a = ADDC(NEG(b), 1.0);
        w[0] = a;
        w[1] = b;
        w[2] = SCALE(MUL(a, ADDC(SQ(a), -1.0)), h * h / 6.0);
        w[3] = SCALE(MUL(b, ADDC(SQ(b), -1.0)), h * h / 6.0);
    }
    return k;
}

/* f(M, alpha) = sum_ab wM_a(M) wA_b(alpha) G_ab, G from the knot values and
 * second derivatives of hgv_aero_table (kind = (a >= 2) + 2 (b >= 2)). */
static inline void FN(aero_table)(const hgv_aero_table *t, J mach, J alpha, J *cl, J *cd)
{
    J wm[4], wa[4];
    int i = FN(spline_weights)(t->mach, t->nm, mach, wm);
    int j = FN(spline_weights)(t->alpha, t->na, alpha, wa);
    for (int c = 0; c < 2; c++) {
        J f = CONST(0.0);
        for (int a = 0; a < 4; a++) {
            int ii = i + (a & 1), km = a >= 2;
            J inner = CONST(0.0);
            for (int b = 0; b < 4; b++) {
                int jj = j + (b & 1), kind = km + 2 * (b >= 2);
                inner = ADD(inner, SCALE(wa[b], t->c[c][kind][ii * t->na + jj]));
            }
            f = ADD(f, MUL(wm[a], inner));
        }
        *(c ? cd : cl) = f;
    }
}

/* ---- aerodynamics ------------------------------------------------------- */
static inline void FN(aero_coefficients)(const hgv_aero *a, J u, J mach, J *cl, J *cd)
{
    switch (a->kind) {
    case HGV_AERO_TABLE:
        FN(aero_table)(&a->table, mach, u, cl, cd);
        break;
    case HGV_AERO_CONSTANT_LD:
        *cl = u;
        *cd = SCALE(u, 1.0 / a->lift_to_drag); /* C_D = C_L / (L/D) */
        break;
    case HGV_AERO_POLAR:
        *cl = u;
        *cd = ADDC(SCALE(SQ(u), a->k), a->cd0); /* C_D0 + K C_L^2 */
        break;
    case HGV_AERO_SHUTTLE:
    default: {
        J deg = SCALE(u, 180.0 / M_PI);
        *cl = POLY(deg, hgv_shuttle_cl, 1);
        *cd = POLY(deg, hgv_shuttle_cd, 2);
        break;
    }
    }
}

/* ---- heating ------------------------------------------------------------ */
static inline J FN(shuttle_flux)(J rho, J v, J alpha)
{
    /* q_r = 17700 sqrt(rho) (1e-4 V)^3.07 [BTU/ft^2/s], rho in slug/ft^3, V in ft/s */
    J rho_e = SCALE(rho, 1.0 / HGV_SLUG_FT3_IN_KG_M3);
    J v_e = SCALE(v, 1e-4 / HGV_FT_IN_M);
    J qr = SCALE(MUL(SQRT(rho_e), POWC(v_e, 3.07)), 17700.0);
    J qa = POLY(SCALE(alpha, 180.0 / M_PI), hgv_shuttle_qa, 3);
    return SCALE(MUL(qa, qr), HGV_BTU_FT2S_IN_W_M2);
}

static inline J FN(heating_flux)(const hgv_heating *h, J rho, J v, J alpha)
{
    if (h->kind == HGV_HEATING_SHUTTLE) return FN(shuttle_flux)(rho, v, alpha);
    /* q = k rho^a V^b / R_n^c; at a = c = 1/2 written k sqrt(rho / R_n) V^b
     * (Sutton-Graves, a = c = 1/2, b = 3) */
    double a = h->density_exponent, c = h->nose_radius_exponent;
    J s = (a == 0.5 && c == 0.5) ? SQRT(SCALE(rho, 1.0 / h->nose_radius))
                                 : SCALE(POWC(rho, a), pow(h->nose_radius, -c));
    return SCALE(MUL(s, POWC(v, h->velocity_exponent)), h->k);
}

/* ---- 3-DOF point-mass dynamics and path quantities (design.md) ---------- */
/* ---- dynamic pressure and load factor ------------------------------------ */
static inline J FN(dynamic_pressure)(J rho, J v)
{
    return SCALE(MUL(rho, SQ(v)), 0.5); /* q = rho V^2 / 2 */
}

/* n = sqrt(L^2 + D^2) / (m g0) from the accelerations L/m, D/m [m/s^2] */
static inline J FN(load_factor)(J lm, J dm)
{
    return SCALE(SQRT(ADD(SQ(lm), SQ(dm))), 1.0 / HGV_G0);
}

static inline void FN(dynamics_eval)(const hgv_model *m, const J x[HGV_NX], const J u[HGV_NU],
                                     J xdot[HGV_NX], J path[HGV_NP])
{
    const hgv_vehicle *veh = &m->vehicle;
    J r = ADDC(x[HGV_X_H], m->planet.radius); /* r = R + h */
    J v = x[HGV_X_V];
    J sg = SIN(x[HGV_X_GAMMA]), cg = COS(x[HGV_X_GAMMA]);
    J sp = SIN(x[HGV_X_PSI]), cp = COS(x[HGV_X_PSI]);
    J cphi = COS(x[HGV_X_PHI]), tphi = TAN(x[HGV_X_PHI]);
    J ss = SIN(u[HGV_U_BANK]), cs = COS(u[HGV_U_BANK]);

    J g = FN(gravity_accel)(&m->planet, r);
    J rho = FN(atmosphere_density)(&m->atmosphere, x[HGV_X_H]);
    J qbar = FN(dynamic_pressure)(rho, v);
    J cl = CONST(0.0), cd = CONST(0.0), mach = CONST(0.0);
    if (veh->aero.kind == HGV_AERO_TABLE) mach = DIV(v, FN(sound_speed)(&m->atmosphere, x[HGV_X_H]));
    FN(aero_coefficients)(&veh->aero, u[HGV_U_LIFT], mach, &cl, &cd);
    J lm = SCALE(MUL(qbar, cl), veh->area / veh->mass); /* L/m = q S C_L / m */
    J dm = SCALE(MUL(qbar, cd), veh->area / veh->mass); /* D/m */
    J vcg = MUL(v, cg);
    J v2r = DIV(SQ(v), r); /* V^2 / r */

    xdot[HGV_X_H] = MUL(v, sg);                                     /* V sin g */
    xdot[HGV_X_THETA] = DIV(MUL(vcg, cp), MUL(r, cphi));            /* V cos g cos psi / (r cos phi) */
    xdot[HGV_X_PHI] = DIV(MUL(vcg, sp), r);                         /* V cos g sin psi / r */
    xdot[HGV_X_V] = NEG(ADD(dm, MUL(g, sg)));                       /* -D/m - g sin g */
    xdot[HGV_X_GAMMA] = DIV(SUB(MUL(lm, cs), MUL(SUB(g, v2r), cg)), v); /* [L cos s/m - (g - V^2/r) cos g]/V */
    xdot[HGV_X_PSI] = DIV(SUB(DIV(MUL(lm, ss), cg), MUL(MUL(v2r, cg), MUL(cp, tphi))),
                          v); /* [L sin s/(m cos g) - V^2/r cos g cos psi tan phi]/V */
    double w = m->planet.rotation_rate;
    if (w != 0.0) { /* Coriolis and centripetal terms (Vinh, Busemann & Culp 1980; design.md) */
        J sphi = SIN(x[HGV_X_PHI]);
        J wr = SCALE(MUL(r, cphi), w * w); /* w^2 r cos phi */
        J cor = SCALE(v, 2.0 * w);         /* 2 w V */
        /* dV += w^2 r cos phi (sin g cos phi - cos g sin phi sin psi) */
        xdot[HGV_X_V] = ADD(xdot[HGV_X_V], MUL(wr, SUB(MUL(sg, cphi), MUL(MUL(cg, sphi), sp))));
        /* dg += [2 w V cos phi cos psi + w^2 r cos phi (cos g cos phi + sin g sin phi sin psi)] / V */
        xdot[HGV_X_GAMMA] =
            ADD(xdot[HGV_X_GAMMA], DIV(ADD(MUL(cor, MUL(cphi, cp)), MUL(wr, ADD(MUL(cg, cphi), MUL(MUL(sg, sphi), sp)))), v));
        /* dpsi += [2 w V (tan g cos phi sin psi - sin phi) - w^2 r cos phi sin phi cos psi / cos g] / V */
        J tg = DIV(sg, cg);
        xdot[HGV_X_PSI] = ADD(xdot[HGV_X_PSI],
                              DIV(SUB(MUL(cor, SUB(MUL(MUL(tg, cphi), sp), sphi)), DIV(MUL(wr, MUL(sphi, cp)), cg)), v));
    }

    if (!path) return;
    J alpha = (veh->aero.kind == HGV_AERO_SHUTTLE || veh->aero.kind == HGV_AERO_TABLE) ? u[HGV_U_LIFT]
                                                                                      : CONST(0.0);
    path[HGV_P_HEAT] = FN(heating_flux)(&veh->heating, rho, v, alpha);
    path[HGV_P_QBAR] = qbar;
    /* n = sqrt(L^2 + D^2) / (m g0) */
    path[HGV_P_LOAD] = FN(load_factor)(lm, dm);
}

#undef J
#undef FN
#undef ADD
#undef SUB
#undef MUL
#undef DIV
#undef ADDC
#undef SCALE
#undef NEG
#undef RDIV
#undef SQ
#undef POWC
#undef SQRT
#undef EXP
#undef SIN
#undef COS
#undef TAN
#undef POLY
#undef CONST
#undef VAL
#undef WIDEN
