/* Post-optimal sensitivities (sensitivity.h): the KKT derivative of the
 * optimum on problems with analytic answers (Bryson-Denham's state limit,
 * the brachistochrone's gravity), the Hessian sign convention it relies on,
 * the refactorisation path, and on HGV-A1 against finite differences of
 * re-solves and against identities the physics fixes. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "base/alloc.h" /* private: the fault injector */
#include "hgvopt/hgvopt.h"
#include "hgvopt/sensitivity.h"
#include "ocp_examples.h"

#define REL 1e-6 /* relative step of the p-derivatives (sensitivity.h) */

static hgv_colloc *make(const hgv_ocp *o, int N)
{
    hgv_colloc *c = NULL;
    hgv_error err;
    if (hgv_colloc_create(o, HGV_METHOD_HERMITE_SIMPSON, N, NULL, &c, &err))
        fail_msg("create: %s", err.message);
    return c;
}

static void solve_ok(hgv_colloc *c, hgv_colloc_result *r)
{
    hgv_error err;
    if (hgv_colloc_solve(c, NULL, 0, r, &err)) fail_msg("solve: %s", err.message);
}

static hgv_kkt *kkt_ok(hgv_colloc *c, const hgv_colloc_result *r)
{
    hgv_kkt *k = NULL;
    hgv_error err;
    if (hgv_kkt_create(c, r, NULL, &k, &err)) fail_msg("kkt: %s", err.message);
    return k;
}

static double path_mult_sum(const hgv_colloc_result *r)
{
    double s = 0.0;
    for (int p = 0; p < r->npoints * r->npath; p++)
        s += r->path_mult[p];
    return s;
}

/* ---- Bryson-Denham: dJ/dl = -4 / (9 l^2) ------------------------------------------ */

#define BD_L (1.0 / 9.0)

/* J* = 4 / (9 l) for l <= 1/6 (ocp_examples.h), so d(J*)/dl = -36 at l = 1/9.
 * HS on N = 12 uniform intervals has nodes at the junctions 3l = 1/3 and
 * 1 - 3l = 2/3 and represents the optimum exactly; polished to tol 1e-11,
 * what is left is Ipopt's: at tol 1e-11 the arc's ~7 interior points keep
 * multipliers up to 5e-5 each (below), which the envelope sums, 7 x 5e-5
 * / 36 = 1e-5 relative: 1e-5. The
 * active set is then exactly the 9 points of [1/3, 2/3] (unpolished, at
 * tol 1e-8, the points next to it look active too: m / s = 0.05). The
 * limit enters only the bound, so envelope and chain rule must agree to
 * the KKT residual (tol 1e-11 times |dz/dl|, ~1e2 in scaled units per
 * unit l, over 36: 3e-11) plus the multipliers the frozen active set sets
 * to zero (mu / s, kkt.h): 1e-8 relative, and the envelope must
 * equal the sum of the path multipliers that nlp.c reports (same
 * multipliers, another code path; 1e-8). On the constrained arc x = l, so
 * dx/dl = 1 there (1e-6). (Only there: the arc's interior points carry
 * multipliers that vanish with the tolerance, 5e-5 at tol 1e-11, since
 * this second-order state constraint's multiplier is concentrated at the
 * junctions; re-solves at l -+ dl let them leave the bound by 1e-6, a
 * degenerate branch the frozen active set does not follow. The
 * brachistochrone test below checks a whole dz against re-solves.) */
static void test_bryson_denham_limit(void **state)
{
    (void)state;
    hgv_ocp o, op, om;
    hgv_colloc_result r, r0;
    hgv_error err;
    bd_setup(&o, BD_L);
    bd_setup(&op, BD_L * (1.0 + REL));
    bd_setup(&om, BD_L * (1.0 - REL));
    hgv_colloc *c = make(&o, 12), *cp = make(&op, 12), *cm = make(&om, 12);
    solve_ok(c, &r0);
    assert_int_equal(hgv_kkt_polish(c, &r0, NULL, 0, 1e-11, &r, &err), HGV_OK);
    hgv_colloc_result_free(&r0);
    hgv_kkt *k = kkt_ok(c, &r);
    hgv_kkt_info info;
    hgv_kkt_get_info(k, &info);
    assert_int_equal(info.nactive, 9);
    assert_int_equal(info.nambiguous, 0);
    assert_true(info.inertia_parity_ok);
    double dz[200], dl[400];
    hgv_kkt_derivative d;
    assert_int_equal(hgv_kkt_parameter(k, cp, cm, 2.0 * REL * BD_L, &d, dz, dl, &err), HGV_OK);
    double exact = -4.0 / (9.0 * BD_L * BD_L);
    assert_true(fabs(d.dJ - exact) < 1e-5 * fabs(exact));
    assert_true(fabs(d.dJ_chain - d.dJ) < 1e-8 * fabs(exact));
    assert_true(fabs(d.dJ - path_mult_sum(&r)) < 1e-8 * fabs(exact));
    for (int p = 0; p < r.npoints; p++) /* x is variable 0 of point p: 3 variables per point */
        if (r.t[p] > 1.0 / 3.0 - 1e-9 && r.t[p] < 2.0 / 3.0 + 1e-9) assert_true(fabs(dz[3 * p] - 1.0) < 1e-6);
    hgv_kkt_free(&k);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c), hgv_colloc_free(&cp), hgv_colloc_free(&cm);
}

/* ---- brachistochrone: dtf/dg = -tf / (2 g) ---------------------------------------- */

/* The brachistochrone of ocp_examples.h with gravity g from ctx. */
static int brg_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    double g = *(const double *)ctx;
    (void)path, (void)lag;
    J s = hgv_jet_sin(u[0]), c = hgv_jet_cos(u[0]);
    f[0] = hgv_jet_mul(x[2], s);
    f[1] = hgv_jet_mul(x[2], c);
    f[2] = hgv_jet_scale(c, g);
    return 0;
}

static hgv_colloc *brg_make(hgv_ocp *o, double *g, int N)
{
    br_setup(o);
    o->dynamics = brg_dynamics;
    o->ctx = g;
    hgv_colloc *c = make(o, N);
    double x0[3] = {0, 0, 0}, xf[3] = {o->xf_lo[0], o->xf_lo[1], 3.0}, u[1] = {1.0};
    hgv_error err;
    assert_int_equal(hgv_colloc_guess_straight_line(c, 1.0, x0, xf, u, &err), HGV_OK);
    return c;
}

/* Solve the brachistochrone at gravity *g (cold) and polish it. */
static void brg_solve(double *g, hgv_colloc_result *out)
{
    hgv_ocp o;
    hgv_colloc_result tmp;
    hgv_error err;
    hgv_colloc *c = brg_make(&o, g, 24);
    solve_ok(c, &tmp);
    assert_int_equal(hgv_kkt_polish(c, &tmp, NULL, 0, 1e-11, out, &err), HGV_OK);
    hgv_colloc_result_free(&tmp);
    hgv_colloc_free(&c);
}

/* tf* = pf sqrt(a / g) with the end point fixed, so d(tf*)/dg = -tf / (2 g)
 * = -0.0325 s per m/s^2. HS at N = 24 gives tf to 1e-8 s, 2e-8 relative
 * (test_collocation.c), and its dependence on g as accurately: 1e-7
 * relative for dJ (= dtf, J = tf) and for the tf component of dz (5x
 * that discretisation error). No inequality is active, so the whole dz/dg must match
 * re-solves at g (1 -+ 1e-4): their truncation error is O(dg^2) ~ 1e-8
 * relative and their noise tol / dg = 1e-11 / 1e-3 on O(1) scaled
 * variables: 1e-8 absolute. */
static void test_brachistochrone_gravity(void **state)
{
    (void)state;
    hgv_ocp o, op, om;
    double g = BR_G, gp = BR_G * (1.0 + REL), gm = BR_G * (1.0 - REL);
    hgv_colloc *c = brg_make(&o, &g, 24), *cp = brg_make(&op, &gp, 24), *cm = brg_make(&om, &gm, 24);
    hgv_colloc_result r, rp, rm;
    hgv_error err;
    brg_solve(&g, &r);
    hgv_kkt *k = kkt_ok(c, &r);
    double dz[400];
    hgv_kkt_derivative d;
    assert_int_equal(hgv_kkt_parameter(k, cp, cm, gp - gm, &d, dz, NULL, &err), HGV_OK);
    double exact = -br_tf_exact() / (2.0 * BR_G);
    assert_true(fabs(d.dJ - exact) < 1e-7 * fabs(exact));
    assert_true(fabs(d.dJ_chain - exact) < 1e-7 * fabs(exact));
    assert_true(fabs(dz[r.nvars - 1] * o.t_scale - exact) < 1e-7 * fabs(exact)); /* tf is the last variable */
    double g2p = BR_G * (1.0 + 1e-4), g2m = BR_G * (1.0 - 1e-4);
    brg_solve(&g2p, &rp);
    brg_solve(&g2m, &rm);
    for (int i = 0; i < r.nvars; i++)
        assert_true(fabs(dz[i] - (rp.z[i] - rm.z[i]) / (g2p - g2m)) < 1e-8);
    hgv_kkt_free(&k);
    hgv_colloc_result_free(&r), hgv_colloc_result_free(&rp), hgv_colloc_result_free(&rm);
    hgv_colloc_free(&c), hgv_colloc_free(&cp), hgv_colloc_free(&cm);
}

/* The KKT matrix's H must be the Hessian of Ipopt's Lagrangian
 * L = F + lambda^T g (hgv_colloc_eval_hessian with obj_factor 1 and
 * +lambda): H d against a central difference of grad L = grad F + J^T
 * lambda along a random direction d at the Bryson-Denham optimum. The
 * problem's functions are at most quadratic (u^2/2) or linear, so the
 * difference is exact up to rounding: 1e-7 relative. A sign error (F -
 * lambda^T g) would miss by the size of the defect terms. */
static void grad_lagrangian(hgv_colloc *c, const double *z, const double *lam, double *gl)
{
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    int rows[2000], cols[2000];
    double jac[2000];
    assert_true(s.nnz_jac <= 2000);
    hgv_colloc_jacobian_structure(c, rows, cols);
    assert_int_equal(hgv_colloc_eval_gradient(c, z, gl), HGV_OK);
    assert_int_equal(hgv_colloc_eval_jacobian(c, z, jac), HGV_OK);
    for (int e = 0; e < s.nnz_jac; e++)
        gl[cols[e]] += lam[rows[e]] * jac[e];
}

static void test_hessian_sign(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_colloc_result r;
    bd_setup(&o, BD_L);
    hgv_colloc *c = make(&o, 12);
    solve_ok(c, &r);
    hgv_colloc_sizes s;
    hgv_colloc_get_sizes(c, &s);
    double d[200], zp[200], zm[200], gp[200], gm[200], Hd[200] = {0}, hv[2000];
    int hr[2000], hc[2000];
    assert_true(s.nvars <= 200 && s.nnz_hess <= 2000);
    srand(7);
    for (int i = 0; i < s.nvars; i++) {
        d[i] = rand() / (double)RAND_MAX - 0.5;
        zp[i] = r.z[i] + 1e-4 * d[i], zm[i] = r.z[i] - 1e-4 * d[i];
    }
    grad_lagrangian(c, zp, r.lambda, gp);
    grad_lagrangian(c, zm, r.lambda, gm);
    hgv_colloc_hessian_structure(c, hr, hc);
    assert_int_equal(hgv_colloc_eval_hessian(c, r.z, 1.0, r.lambda, hv), HGV_OK);
    for (int e = 0; e < s.nnz_hess; e++) { /* lower triangle: both (r, c) and (c, r) */
        Hd[hr[e]] += hv[e] * d[hc[e]];
        if (hr[e] != hc[e]) Hd[hc[e]] += hv[e] * d[hr[e]];
    }
    double worst = 0.0, big = 0.0;
    for (int i = 0; i < s.nvars; i++) {
        worst = fmax(worst, fabs(Hd[i] - (gp[i] - gm[i]) / 2e-4));
        big = fmax(big, fabs(Hd[i]));
    }
    assert_true(big > 0.0 && worst < 1e-7 * big);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* Numeric refactorisation: at the same optimum it reuses the symbolic
 * analysis and gives the same derivative to the bit; at a re-solve with
 * changed gravity (the same active set: no inequality is active) it again
 * only factorises numerically, and the derivative there follows
 * dtf/dg = -tf / (2 g) at the new g (1e-6 relative, as above). */
static void test_refactor(void **state)
{
    (void)state;
    hgv_ocp o, op, om, o2;
    double g = BR_G, g2 = 1.2 * BR_G, gp = g2 * (1.0 + REL), gm = g2 * (1.0 - REL);
    hgv_colloc *c = brg_make(&o, &g, 24), *c2 = brg_make(&o2, &g2, 24);
    hgv_colloc *cp = brg_make(&op, &gp, 24), *cm = brg_make(&om, &gm, 24);
    hgv_colloc_result r, r2;
    hgv_error err;
    solve_ok(c, &r);
    solve_ok(c2, &r2);
    hgv_kkt *k = kkt_ok(c, &r);
    hgv_kkt_derivative d1, d2;
    assert_int_equal(hgv_kkt_refactor(k, c, &r, &err), HGV_OK);
    hgv_kkt_info info;
    hgv_kkt_get_info(k, &info);
    assert_int_equal(info.nsymbolic, 1);
    assert_int_equal(info.nnumeric, 2);
    assert_int_equal(hgv_kkt_refactor(k, c2, &r2, &err), HGV_OK);
    hgv_kkt_get_info(k, &info);
    assert_int_equal(info.nsymbolic, 1);
    assert_int_equal(info.nnumeric, 3);
    assert_int_equal(hgv_kkt_parameter(k, cp, cm, gp - gm, &d2, NULL, NULL, &err), HGV_OK);
    double exact = -br_tf_exact() * sqrt(BR_G / g2) / (2.0 * g2);
    assert_true(fabs(d2.dJ - exact) < 1e-6 * fabs(exact));
    assert_int_equal(hgv_kkt_refactor(k, c, &r, &err), HGV_OK); /* back at g: bit-identical */
    hgv_kkt_derivative d0;
    hgv_colloc_free(&cp), hgv_colloc_free(&cm);
    gp = g * (1.0 + REL), gm = g * (1.0 - REL);
    cp = brg_make(&op, &gp, 24), cm = brg_make(&om, &gm, 24);
    assert_int_equal(hgv_kkt_parameter(k, cp, cm, gp - gm, &d0, NULL, NULL, &err), HGV_OK);
    hgv_kkt_free(&k);
    k = kkt_ok(c, &r);
    assert_int_equal(hgv_kkt_parameter(k, cp, cm, gp - gm, &d1, NULL, NULL, &err), HGV_OK);
    assert_true(d0.dJ == d1.dJ);
    hgv_kkt_free(&k);
    hgv_colloc_result_free(&r), hgv_colloc_result_free(&r2);
    hgv_colloc_free(&c), hgv_colloc_free(&c2), hgv_colloc_free(&cp), hgv_colloc_free(&cm);
}

/* A perturbed transcription with other scales would change what z means:
 * hgv_kkt_parameter refuses it. */
static void test_scales_must_match(void **state)
{
    (void)state;
    hgv_ocp o, op;
    double g = BR_G, gp = BR_G * (1.0 + REL);
    hgv_colloc *c = brg_make(&o, &g, 6);
    hgv_colloc_result r;
    hgv_error err;
    solve_ok(c, &r);
    hgv_kkt *k = kkt_ok(c, &r);
    br_setup(&op);
    op.dynamics = brg_dynamics, op.ctx = &gp, op.t_scale = 2.0;
    hgv_colloc *cp = make(&op, 6);
    hgv_kkt_derivative d;
    assert_int_equal(hgv_kkt_parameter(k, cp, cp, 1e-6, &d, NULL, NULL, &err), HGV_ERR_INPUT);
    hgv_kkt_free(&k);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c), hgv_colloc_free(&cp);
}

/* ---- HGV-A1 at N = 30 against re-solves ------------------------------------------- */

#define A1 HGV_SOURCE_DIR "/problems/hgv-a1-max-range.ini"
#define FD_H 1e-3 /* relative step of the re-solves (and h/2) */

typedef struct {
    hgv_problem p;
    hgv_entry_options o;
    hgv_entry_solution s;
    hgv_sens_result res;
} a1_fixture;

/* HGV-A1 max-range at N = 30 with the heat-flux limit lowered to 1.5 MW/m2,
 * below the unconstrained peak (2.06 MW/m2), so that it is active and the
 * nose radius matters. */
static int a1_setup(void **state)
{
    a1_fixture *f = calloc(1, sizeof *f);
    hgv_error err;
    if (!f || hgv_problem_read(A1, &f->p, &err)) return -1;
    if (hgv_problem_set_number(&f->p, "limits.heat_flux", 1.5e6, &err)) return -1;
    hgv_entry_options_default(&f->p, &f->o);
    f->o.intervals = 30;
    f->o.recheck =
        0; /* N = 30 is too coarse for the recheck's 1e-3; the NLP optimum is what is differentiated */
    if (hgv_entry_solve(&f->p, &f->o, &f->s, &err)) return -1;
    static const char *keys[] = {
        "vehicle.cd0", "atmosphere.scale_height", "limits.heat_flux", "vehicle.nose_radius", "heating.k",
        "vehicle.k",   "vehicle.lift_to_drag",    "initial.velocity"};
    if (hgv_entry_sensitivity(&f->p, f->o.scaling, &f->s, NULL, keys, 8, &f->res, &err)) return -1;
    *state = f;
    return 0;
}

static int a1_teardown(void **state)
{
    a1_fixture *f = *state;
    hgv_sens_result_free(&f->res);
    hgv_entry_solution_free(&f->s);
    free(f);
    return 0;
}

static const hgv_sens_param *param(const a1_fixture *f, const char *key)
{
    for (int i = 0; i < f->res.nparams; i++)
        if (!strcmp(f->res.param[i].key, key)) return &f->res.param[i];
    fail_msg("no parameter %s", key);
    return NULL;
}

/* KKT slope against re-solves at p (1 -+ h) and p (1 -+ h/2), h = 1e-3,
 * warm-started and polished like the base optimum. The central
 * differences' error is their truncation, c h^2, estimated by Richardson
 * (fd_error = |D(h) - D(h/2)| / 3; 1e-7 to 1e-5 relative here): the KKT
 * slope must lie within 3 fd_error of D(h/2) (the estimate is exact for a
 * pure c h^2 error; 3 covers the O(h^4) term, h^2 = 1e-6 of it, and the
 * noise below). The extrapolation (4 D(h/2) - D(h)) / 3 removes the h^2 term,
 * leaving O(h^4) and the re-solves' noise (tol 1e-11 on F = J / R, i.e.
 * 6e-5 m of downrange, over 2 h p): it must match the KKT slope to
 * 0.05 fd_error + 1e-7 |dV| (the noise, 6e-5 m / (2 h p), is 3e-9 of p dV
 * ~ e V ~ 1e7 m for an elasticity e ~ 1: 1e-7 covers elasticities down
 * to 0.03; the O(h^4) remainder is ~h^2 fd_error, and 0.05 fd_error allows
 * the noise inside fd_error). The KKT's own consistency: envelope and
 * chain rule within 1e-7 relative (they differ by the KKT residual at tol
 * 1e-11 and the zeroed multipliers, kkt.h). d tf/dp, from the KKT's dz,
 * against the h/2 re-solves: 1e-4 relative (their (h/2)^2 = 2.5e-7 error
 * times tf's curvature in p, p^2 |tf''| / |tf'| up to ~100, and the
 * re-solves' noise on tf, tol / h = 1e-8). */
static void check_fd(a1_fixture *f, const char *key)
{
    hgv_error err;
    int i = (int)(param(f, key) - f->res.param);
    assert_int_equal(hgv_sens_check_fd(&f->p, &f->s, FD_H, &f->res, i, &err), HGV_OK);
    const hgv_sens_param *sp = &f->res.param[i];
    double plain = 3.0 * sp->fd_error + 1e-7 * fabs(sp->dV),
           extra = 0.05 * sp->fd_error + 1e-7 * fabs(sp->dV);
    if (fabs(sp->dV - sp->fd_dV_half) > plain || fabs(sp->dV - sp->fd_dV_extrap) > extra)
        fail_msg("%s: KKT %.10g, FD %.10g (h) %.10g (h/2) %.10g (extrapolated), error estimate %.3g", key,
                 sp->dV, sp->fd_dV, sp->fd_dV_half, sp->fd_dV_extrap, sp->fd_error);
    assert_true(fabs(sp->dV - sp->dV_chain) < 1e-7 * fabs(sp->dV));
    assert_true(fabs(sp->dtf - sp->fd_dtf) < 1e-4 * fabs(sp->fd_dtf) + 1e-9);
}

static void test_a1_fd_cd0(void **state)
{
    check_fd(*state, "vehicle.cd0");
}
static void test_a1_fd_scale_height(void **state)
{
    check_fd(*state, "atmosphere.scale_height");
}
static void test_a1_fd_heat_limit(void **state)
{
    check_fd(*state, "limits.heat_flux");
}

/* Identities the physics fixes, exact for the discrete optimum too
 * (hgv_entry_sensitivity polishes the optimum to tol 1e-11 first):
 *  - heat limit: dV/dq_max = the sum of the limit's path multipliers
 *    (ocp.h), which nlp.c derives from the same multipliers, while the
 *    envelope differences the bounds of rebuilt transcriptions, exact for
 *    bounds linear in p up to the rounding eps / h = 1e-10: 1e-7 relative;
 *  - q = k sqrt(rho / R_n) V^3 <= q_max involves R_n and k only through
 *    q_max sqrt(R_n) / k, so the elasticities obey e(R_n) = e(q_max) / 2
 *    and e(k) = -e(q_max): 1e-7 relative (each is its own RHS through its
 *    own central difference, truncation and rounding below 1e-9,
 *    sensitivity.h);
 *  - the polar's L/D scales C_D0 and K by (L/D)_0 / (L/D), so e(L/D) =
 *    -(e(C_D0) + e(K)), by the linearity of the KKT solve, up to the two
 *    RHS' central differences (1e-10 each, sensitivity.h): 1e-9;
 *  - x(0) is fixed: dV/dV_0 is the bound multiplier of V(0),
 *    -x_bound_mult (natural sign of a maximisation) of the unpolished
 *    solve: 1e-6 (the polish moves the multipliers by the unpolished
 *    solve's tol 1e-8 over the objective scale's conditioning, ~1e2). */
static void test_a1_identities(void **state)
{
    a1_fixture *f = *state;
    const hgv_sens_param *q = param(f, "limits.heat_flux"), *rn = param(f, "vehicle.nose_radius");
    const hgv_sens_param *hk = param(f, "heating.k"), *cd0 = param(f, "vehicle.cd0"),
                         *kk = param(f, "vehicle.k");
    const hgv_sens_param *ld = param(f, "vehicle.lift_to_drag"), *v0 = param(f, "initial.velocity");
    assert_true(q->dV > 0.0); /* a higher limit lets the vehicle fly further */
    assert_true(fabs(q->dV - q->mult_sum) < 1e-7 * fabs(q->dV));
    assert_true(fabs(rn->elasticity - 0.5 * q->elasticity) < 1e-7 * fabs(q->elasticity));
    assert_true(fabs(hk->elasticity + q->elasticity) < 1e-7 * fabs(q->elasticity));
    assert_true(fabs(ld->elasticity + cd0->elasticity + kk->elasticity) < 1e-9 * fabs(ld->elasticity));
    double costate = -f->s.r.x_bound_mult[HGV_X_V];
    assert_true(fabs(v0->dV - costate) < 1e-6 * fabs(costate));
    assert_true(fabs(q->dpeak[HGV_P_HEAT] - 1.0) < 1e-6); /* the peak rides on the limit */
}

/* The KKT system itself: polished, with a clear-cut active set, a strict
 * minimum by the inertia's parity, the heat limit among the active rows,
 * the free variables stationary to the polish's tolerance (1e-11; 1e-8
 * asserted), and every parameter's dz consistent (chain rule = envelope). */
static void test_a1_kkt(void **state)
{
    a1_fixture *f = *state;
    const hgv_kkt_info *k = &f->res.kkt;
    assert_true(f->res.polished);
    assert_int_equal(k->nambiguous, 0);
    assert_true(k->inertia_parity_ok);
    assert_true(k->nactive >= 1);
    assert_int_equal(k->nequality, 2 * 30 * HGV_NX); /* HS: two defects per state per interval */
    assert_int_equal(k->dim, k->nfree + k->nequality + k->nactive);
    assert_true(k->stationarity < 1e-8);
    assert_int_equal(k->nsymbolic, 1);
    assert_false(k->singular);
    for (int i = 0; i < f->res.nparams; i++)
        assert_true(f->res.param[i].trajectory_ok);
}

/* Unknown, inapplicable or unset parameters are input errors. */
static void test_bad_params(void **state)
{
    a1_fixture *f = *state;
    hgv_sens_result res;
    hgv_error err;
    const char *unknown[1] = {"vehicle.wings"}, *constant_ld[1] = {"atmosphere.density"};
    assert_int_equal(hgv_entry_sensitivity(&f->p, f->o.scaling, &f->s, NULL, unknown, 1, &res, &err),
                     HGV_ERR_INPUT);
    assert_string_equal(err.key, "vehicle.wings");
    hgv_sens_result_free(&res);
    hgv_problem *p = malloc(sizeof *p);
    *p = f->p;
    p->model.atmosphere.kind = HGV_ATMOSPHERE_USSA76; /* no density parameter */
    assert_int_equal(hgv_sens_resolve(p, f->o.scaling, &f->s, constant_ld[0], 1.0, NULL, NULL, NULL, &err),
                     HGV_ERR_INPUT);
    *p = f->p;
    p->limit[HGV_P_LOAD] = INFINITY; /* no such limit */
    assert_int_equal(
        hgv_sens_resolve(p, f->o.scaling, &f->s, "limits.load_factor", 8.0, NULL, NULL, NULL, &err),
        HGV_ERR_INPUT);
    free(p);
}

/* Allocation failures (style.md 10): make allocation k of
 * hgv_entry_sensitivity fail, for every k it makes. Each run ends in
 * HGV_OK (a failure inside the optional polish only skips it) or
 * HGV_ERR_NOMEM with a message, and frees every block it took
 * (hgv_alloc_live back to where it was). */
static void test_allocation_failures(void **state)
{
    a1_fixture *f = *state;
    const char *keys[2] = {"vehicle.cd0", "limits.heat_flux"};
    hgv_sens_result res;
    hgv_error err;
    long live = hgv_alloc_live();
    hgv_alloc_fail_after(-1, 0);
    assert_int_equal(hgv_entry_sensitivity(&f->p, f->o.scaling, &f->s, NULL, keys, 2, &res, &err), HGV_OK);
    hgv_sens_result_free(&res);
    long n = hgv_alloc_count();
    assert_true(n > 10);
    for (long k = 0; k < n; k++) {
        hgv_alloc_fail_after(k, 0);
        hgv_status st = hgv_entry_sensitivity(&f->p, f->o.scaling, &f->s, NULL, keys, 2, &res, &err);
        long failures = hgv_alloc_failures();
        hgv_alloc_fail_after(-1, 0);
        hgv_sens_result_free(&res);
        assert_true(failures == 1);
        if (st != HGV_OK) {
            assert_int_equal(st, HGV_ERR_NOMEM);
            assert_true(err.message[0] != '\0');
        }
        assert_int_equal(hgv_alloc_live(), live);
    }
}

int main(void)
{
    const struct CMUnitTest generic[] = {
        cmocka_unit_test(test_bryson_denham_limit), cmocka_unit_test(test_brachistochrone_gravity),
        cmocka_unit_test(test_hessian_sign),        cmocka_unit_test(test_refactor),
        cmocka_unit_test(test_scales_must_match),
    };
    const struct CMUnitTest a1[] = {
        cmocka_unit_test(test_a1_kkt),
        cmocka_unit_test(test_a1_identities),
        cmocka_unit_test(test_a1_fd_cd0),
        cmocka_unit_test(test_a1_fd_scale_height),
        cmocka_unit_test(test_a1_fd_heat_limit),
        cmocka_unit_test(test_bad_params),
        cmocka_unit_test(test_allocation_failures),
    };
    int failed = cmocka_run_group_tests_name("generic", generic, NULL, NULL);
    failed += cmocka_run_group_tests_name("hgv-a1", a1, a1_setup, a1_teardown);
    return failed;
}
