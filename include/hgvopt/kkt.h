/* hgvopt — the KKT system of a solved transcription (generic, colloc.h):
 * post-optimal sensitivities, how the optimum when a model parameter p changes, from one linear
 * solve with the KKT matrix at the optimum (no re-solve).
 *
 * At an optimum z* (scaled NLP variables, ocp.h) with Ipopt's multipliers
 * lambda* (Lagrangian L = F + lambda^T g - zL^T (z - z_lo) - zU^T (z_hi - z))
 * the active set is frozen: equality constraints and active inequalities
 * (hgv_kkt_options) stay satisfied as equalities, variables fixed or at an
 * active bound stay on that bound, free variables whose KKT row vanishes
 * (undetermined: the bank angle where C_L = 0) keep dz = 0, everything else
 * is free.
 * Differentiating the remaining KKT conditions in p gives, over the free
 * variables F and the active constraints A,
 *
 *     [ H_FF  A_AF^T ] [ dz_F/dp      ]     [ d/dp (grad_z L)_F   + H_FX dz_X/dp ]
 *     [ A_AF    0    ] [ dlambda_A/dp ] = - [ d/dp (g_A - b_A)     + A_AX dz_X/dp ]
 *
 * with H = Hess_z L(z*, lambda*) (hgv_colloc_eval_hessian with obj_factor 1
 * and Ipopt's lambda: the same sign convention), A = the constraint
 * Jacobian, b_A the active bound of each active row and dz_X/dp the motion
 * of the bounds the fixed variables sit on. The matrix is symmetric
 * indefinite; it is factorised with UMFPACK (symbolic analysis once per
 * pattern, numeric factorisation per optimum, one solve per parameter).
 *
 * The p-derivatives on the right are central differences, at z* and
 * lambda* held fixed, of the exact first-derivative evaluations (gradient,
 * constraints, Jacobian, bounds) of the transcription rebuilt at p(1 +- h):
 * the jets differentiate with respect to z only. The residuals are analytic
 * in p, so the truncation error is O(h^2) and the rounding error O(eps / h);
 * h = 1e-6 puts both below 1e-9 relative (the optimum, (3 eps)^(1/3) ~ 1e-5,
 * gives the same order), far below the 1e-6 of any re-solve.
 *
 * The optimal objective's derivative follows from the envelope theorem,
 * d(J*)/dp = dL/dp at fixed (z*, lambda*) over every multiplier (no solve
 * needed), and again, as a check, from the chain rule dF/dp + grad F .
 * dz/dp; they differ by the KKT residual and by the multipliers the frozen
 * active set sets to zero (the barrier's mu / s on inactive entries).
 * Before the analysis the entry-level driver polishes the optimum to Ipopt
 * tol 1e-11 (hgv_kkt_polish), which makes that difference ~1e-9.
 *
 * Requirements: strict complementarity and second-order sufficiency at z*,
 * and an active set that does not change under a small change of p. Where
 * they fail, it shows: entries near the active-set threshold are counted
 * (hgv_kkt_info.nambiguous), a singular K is reported (info.singular:
 * envelope derivatives only), and chain rule and envelope disagree.
 */
#ifndef HGVOPT_KKT_H
#define HGVOPT_KKT_H

#include "hgvopt/colloc.h"
#include "hgvopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the KKT system of a solved transcription (generic) --------------------- */

typedef struct hgv_kkt hgv_kkt;

/* Active-set rule. A row with both bounds equal is an equality; otherwise
 * a side is active when its multiplier m (Ipopt's lambda for rows, zL / zU
 * for variable bounds; scaled NLP units) satisfies m > mult_tol and
 * m >= ratio s, s its slack. At Ipopt's convergence m s = mu (~1e-9 at
 * tol 1e-8): a strongly active entry has m >> s, an inactive one m = mu/s,
 * so m / s = mu / s^2 and the rule calls active whatever lies within
 * sqrt(mu / ratio) (5e-4 of the limit at mu = 2.5e-9) of its bound. It
 * also catches a long constrained arc, where each of many points carries
 * a multiplier as small as its slack (m ~ s ~ sqrt(mu)); the simpler rule
 * m > s misses such arcs: measured on HGV-A1 with constant L/D, whose
 * 80 kPa dynamic-pressure arc has m = 3.8e-5 and s = 6e-5 per point.
 * Entries with m / s within a factor HGV_KKT_AMBIGUOUS of ratio are counted
 * in hgv_kkt_info.nambiguous: when there are many, tighten the solve's tol.
 * Defaults: mult_tol 1e-8, ratio 1e-2, null_tol 1e-6. */
#define HGV_KKT_AMBIGUOUS 30.0
typedef struct {
    double mult_tol;
    double ratio;
    double null_tol; /* free variables whose KKT row is below null_tol x max |K| are
                        undetermined (e.g. the bank angle where C_L = 0): they keep
                        dz = 0 instead of making K singular. */
} hgv_kkt_options;

void hgv_kkt_options_default(hgv_kkt_options *o);

typedef struct {
    int nvars, ncons;        /* NLP sizes */
    int nfree, nfixed;       /* variables kept / dropped (fixed or at an active bound;
                                nundetermined more are dropped too) */
    int nbound_active;       /* of nfixed: at an active bound (not fixed by lo == hi) */
    int nequality, nactive;  /* equality rows; active inequality rows */
    int nambiguous;          /* entries near the active-set threshold (see options) */
    int nundetermined;       /* free variables dropped as undetermined (null_tol) */
    int dim, nnz;            /* KKT order nfree + nequality + nactive, its non-zeros */
    int nsymbolic, nnumeric; /* analyses / factorisations done so far */
    double symbolic_time_s;  /* last UMFPACK symbolic analysis, wall [s] */
    double numeric_time_s;   /* last numeric factorisation [s] */
    double solve_time_s;     /* last solve (with iterative refinement) [s] */
    double assemble_time_s;  /* last evaluation (Hessian, Jacobian at z*), active set and
                                assembly, without the symbolic analysis [s] */
    double rcond;            /* UMFPACK's reciprocal condition estimate */
    int singular;            /* 1: UMFPACK found K singular: only the envelope
                                derivatives (no dz) are available */
    int inertia_parity_ok;   /* sign(det K) = (-1)^(active rows), necessary for a
                                strict minimum with those constraints */
    double stationarity;     /* max |(grad F + J^T lambda - zL + zU)_F| at z* (scaled) */
} hgv_kkt_info;

/* Classify the active set of r (a solution of transcription c: same
 * sizes), assemble K from c's exact Hessian and Jacobian at r->z, analyse
 * and factorise it. *out is owned by the caller (hgv_kkt_free). When
 * UMFPACK finds K singular (no second-order sufficiency, e.g. a singular
 * or bang-bang control arc, or dependent active constraints) the call
 * still succeeds with info.singular = 1: hgv_kkt_parameter then gives the
 * envelope dJ/dp only (it needs no solve) and hgv_kkt_solve fails. */
hgv_status hgv_kkt_create(hgv_colloc *c, const hgv_colloc_result *r, const hgv_kkt_options *o, hgv_kkt **out,
                          hgv_error *err);

/* Factorise again at another optimum r of a transcription with the same
 * layout (for example a re-solve at a changed parameter). The symbolic
 * analysis is reused when the free and active sets are unchanged, else it
 * is redone. */
hgv_status hgv_kkt_refactor(hgv_kkt *k, hgv_colloc *c, const hgv_colloc_result *r, hgv_error *err);

void hgv_kkt_get_info(const hgv_kkt *k, hgv_kkt_info *info);
void hgv_kkt_free(hgv_kkt **k);

/* Solve K x = b in place (b[dim] in, x out). For tests and other uses. */
hgv_status hgv_kkt_solve(hgv_kkt *k, double *b, hgv_error *err);

/* Re-solve r (a solution of c) warm, multipliers included, to Ipopt tol
 * `tol` (opts[nopts] first, then tol and mu_init = 1e-9 on top), into
 * *out (owned by the caller: hgv_colloc_result_free, also on failure).
 * Before a KKT analysis: at tol 1e-8 the barrier parameter is still
 * mu ~ 1e-9 and the active set can be ambiguous (sensitivity.c, polish).
 * HGV_ERR_NOT_CONVERGED unless Ipopt reports Solve_Succeeded. */
hgv_status hgv_kkt_polish(hgv_colloc *c, const hgv_colloc_result *r, const hgv_solver_option *opts,
                           int nopts, double tol, hgv_colloc_result *out, hgv_error *err);

/* Derivative of the optimum with respect to one parameter p. */
typedef struct {
    double dF_dp;    /* partial dF/dp at fixed z (scaled objective per parameter unit) */
    double dJ;       /* d(J*)/dp by the envelope theorem [objective unit / parameter unit] */
    double dJ_chain; /* dF/dp + grad F . dz/dp, the same in physical units (check); NAN without dz */
    int has_dz;      /* 0 when K is singular: dz, dlambda and dJ_chain are NAN */
} hgv_kkt_derivative;

/* plus and minus: the transcription rebuilt at p + step/2 and p - step/2,
 * with the same layout and the same scales as the one given to
 * hgv_kkt_create (HGV_ERR_INPUT otherwise). Fills d and, when not NULL,
 * dz[nvars] = d(z*)/dp (scaled variables per parameter unit) and
 * dlambda[ncons] (0 for inactive rows). */
hgv_status hgv_kkt_parameter(hgv_kkt *k, hgv_colloc *plus, hgv_colloc *minus, double step,
                             hgv_kkt_derivative *d, double *dz, double *dlambda, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
