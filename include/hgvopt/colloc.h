/* hgvopt — the direct-collocation transcription of an OCP (ocp.h) into a
 * sparse NLP, its guesses, the Ipopt solve and the solution.
 *
 * Lifetime: hgv_colloc_create copies the hgv_ocp (bounds, scales, names);
 * ctx is not copied and must outlive the hgv_colloc.
 */
#ifndef HGVOPT_COLLOC_H
#define HGVOPT_COLLOC_H

#include "hgvopt/nlp.h"
#include "hgvopt/ocp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the transcription ----------------------------------------------------- */

/* Phases. A multi-phase OCP is K one-phase OCPs flown one after the other
 * (K <= HGV_COLLOC_MAX_PHASES), transcribed into one NLP: phase k has its
 * own mesh, duration d_k (its tf_lo .. tf_hi bound the duration, tf is the
 * time since the phase began), path bounds, state bounds, initial bounds
 * (at its start) and final bounds and end-point constraints (at its end,
 * with the end-point functions' tf the elapsed time T_k = d_1 + ... + d_k).
 * The last node of phase k is the first node of phase k + 1 (the same NLP
 * variables), so the states and the controls are continuous across each
 * boundary and both phases' bounds and path constraints hold there. J is
 * the last phase's Mayer term plus every phase's Lagrange integral. The
 * phases share one method and nx, nu, npath, has_lagrange, the state,
 * control and objective scales; the dynamics, path and Lagrange functions
 * must be the same function of (x, u) in every phase (mesh refinement and
 * the result's interpolants evaluate phase 0's); bounds, limits, end-point
 * functions (and their ctx) may differ. Variables: the points in time order
 * (each boundary once), then d_1 .. d_K; constraints: phase 1's defects,
 * path and end-point rows, then phase 2's, ... A one-phase OCP is exactly
 * the transcription of hgv_colloc_create. */
#define HGV_COLLOC_MAX_PHASES 16

/* Opaque: mesh, variable layout, sparsity and evaluation workspace, all
 * built by hgv_colloc_create; evaluation never allocates. */
typedef struct hgv_colloc hgv_colloc;

/* Sizes of the NLP. Collocation points are the mesh nodes and, for the
 * Hermite-Simpson methods, the interval midpoints, in time order
 * (node 0, mid 0, node 1, ..., node N); for Radau of degree d each
 * interval's d Radau points (its node first), then node N. */
typedef struct {
    hgv_method method;
    int intervals;  /* N */
    int npoints;    /* N + 1 (trapezoidal), 2N + 1 (Hermite-Simpson), dN + 1 (Radau) */
    int nvars;      /* NLP variables: states and controls at the points, then tf */
    int ncons;      /* defects, path constraints, end-point constraints */
    int nnz_jac;    /* constraint Jacobian non-zeros */
    int nnz_hess;   /* lower triangle of the Lagrangian Hessian */
} hgv_colloc_sizes;

/* Transcribe ocp (checked with hgv_ocp_check) with `method` on `intervals`
 * intervals (>= 1). mesh: NULL for a uniform mesh, or intervals + 1 strictly
 * increasing breakpoints in tau from mesh[0] = 0 to mesh[N] = 1. The initial
 * guess is a straight line between the midpoints of the initial and final
 * bounds (finite ones; 0 otherwise), with the midpoint of the control and tf
 * bounds, until a set_guess call replaces it. *out is owned by the caller
 * (hgv_colloc_free). */
hgv_status hgv_colloc_create(const hgv_ocp *ocp, hgv_method method, int intervals,
                             const double *mesh, hgv_colloc **out, hgv_error *err);
void hgv_colloc_free(hgv_colloc **c);

/* The transcription of nphases OCPs (above) with intervals[k] >= 1
 * intervals each; mesh NULL (uniform meshes) or mesh[k] NULL or
 * intervals[k] + 1 breakpoints of phase k in its own tau. The default
 * guess gives each phase the middle of its duration bounds (the finite
 * one doubled, or 1 s) and a straight line from phase 0's initial to the
 * last phase's final bounds. */
hgv_status hgv_colloc_create_phases(int nphases, const hgv_ocp *ocp, hgv_method method, const int *intervals,
                                    const double *const *mesh, hgv_colloc **out, hgv_error *err);
/* The same with a Radau degree per interval: degree NULL, or degree[k]
 * NULL (every interval of phase k the method's degree), or degree[k][j]
 * in 1 .. HGV_RADAU_MAX_DEGREE for interval j of phase k (hp meshes,
 * mesh.h). Ignored unless the method is Radau. */
hgv_status hgv_colloc_create_degrees(int nphases, const hgv_ocp *ocp, hgv_method method, const int *intervals,
                                     const double *const *mesh, const int *const *degree, hgv_colloc **out,
                                     hgv_error *err);
/* Phases of c, and phase k's OCP (its own copy). */
int hgv_colloc_get_nphases(const hgv_colloc *c);
const hgv_ocp *hgv_colloc_get_phase_ocp(const hgv_colloc *c, int k);
/* Intervals of phase k. */
int hgv_colloc_get_phase_intervals(const hgv_colloc *c, int k);

void hgv_colloc_get_sizes(const hgv_colloc *c, hgv_colloc_sizes *s);

/* The Jacobian and Hessian patterns Ipopt gets. dense = 0: only the
 * structural non-zeros, each model function's dependencies found once at
 * create from the jets' patterns (jet.h). dense = 1: every function of a
 * collocation point or of the end point gets every variable of it (dense
 * blocks: larger, the same values, the same iterates). Dense blocks are
 * the default (HGV_COLLOC_DENSE_DEFAULT): on Debian's MUMPS 5.5 the
 * structural pattern (Shuttle N = 400: 36 % fewer Jacobian non-zeros)
 * costs 59 % more factorisation instructions, its ordering finding fewer
 * supervariables (results/bench/solve.md). Rebuilds the maps (allocates);
 * HGV_ERR_NOMEM leaves c unusable but freeable. */
#ifndef HGV_COLLOC_DENSE_DEFAULT /* -DHGV_COLLOC_DENSE_DEFAULT=0 builds the structural default */
#define HGV_COLLOC_DENSE_DEFAULT 1
#endif
hgv_status hgv_colloc_set_dense_pattern(hgv_colloc *c, int dense, hgv_error *err);
/* tau[npoints] of the collocation points, in [0, 1] (several phases: t / T
 * at the current guess's phase durations). */
void hgv_colloc_get_tau(const hgv_colloc *c, double *tau);

/* ---- initial guess (physical units) ---------------------------------------- */

/* Guess table of npts >= 1 rows at increasing tau[npts] in [0, 1]: x[npts*nx]
 * and u[npts*nu] row-major, linearly interpolated onto the collocation
 * points (held constant outside the table), final time tf [s]. Clears any
 * warm-start multipliers. */
hgv_status hgv_colloc_set_guess(hgv_colloc *c, double tf, int npts, const double *tau,
                                const double *x, const double *u, hgv_error *err);
/* Guess table by time: npts >= 1 rows at increasing t[npts] [s] from 0,
 * x and u as for hgv_colloc_set_guess, and the phases' end times
 * t_end[nphases] [s] (increasing; the last the final time), which fix the
 * guessed durations. The one guess call that says where phases end;
 * hgv_colloc_set_guess on several phases keeps the current durations'
 * proportions and scales them to tf. */
hgv_status hgv_colloc_set_guess_times(hgv_colloc *c, const double *t_end, int npts, const double *t,
                                      const double *x, const double *u, hgv_error *err);
/* x linear from x0[nx] to xf[nx], u[nu] constant, final time tf [s]. */
hgv_status hgv_colloc_guess_straight_line(hgv_colloc *c, double tf, const double *x0,
                                          const double *xf, const double *u, hgv_error *err);

/* ---- solution ------------------------------------------------------------- */

/* Everything a solve returns, in physical units, per collocation point
 * (row-major, npoints rows). All arrays are owned by the result
 * (hgv_colloc_result_free). Conventions:
 *  - costate[p*nx + i]: estimate of the adjoint lambda_i(t_p) of the
 *    continuous problem, sign such that lambda(tf) = d phi / d x(tf) and
 *    d lambda/dt = -dH/dx with H = L + lambda^T f. From the defect
 *    multipliers: trapezoidal interval k and the Simpson defect of HS
 *    interval k give -mu_k obj_scale / x_scale_i (mu = Ipopt's multiplier,
 *    Lagrangian f + mu^T g) at the interval midpoint; node values are
 *    interpolated linearly in tau between interval midpoints (extrapolated
 *    at the two ends). For Hermite-Simpson the midpoint values are the
 *    Simpson multipliers themselves. Radau: -mu_r obj_scale / (x_scale_i w_r)
 *    at each Radau point r (w_r its quadrature weight on [-1, 1]), and at
 *    the end the last segment's polynomial through them.
 *  - path_mult[p*npath + j]: sensitivity of the optimal objective to the
 *    active limit of path constraint j at point p, dJopt/d(limit) in objective
 *    units per path unit (0 when inactive). Raising an active upper limit
 *    of a minimisation gives dJopt/d(limit) <= 0. Summed over the points it is
 *    dJopt/d(limit) for a limit shared by all points.
 *  - x_bound_mult[p*nx + i], u_bound_mult[p*nu + i]: the same for the
 *    active state / control bounds at point p (lower or upper; 0 when
 *    neither is active). For the first and last node they include the
 *    initial / final bounds; for a fixed value (lo == hi, e.g. a fixed
 *    initial state) it is dJopt/d(value), from the stationarity of the
 *    Lagrangian (Ipopt 3.11 reports none for fixed variables), so for x(0)
 *    it equals the costate lambda(0).
 *  - end_mult[j]: the same for end-point constraint j.
 *  - HS-mean midpoints store the mean control in u (it is not an NLP
 *    variable) and 0 in u_bound_mult; so does a Radau end point, whose
 *    control is the point before's. */
typedef struct {
    hgv_method method;
    int nx, nu, npath, nend;
    int intervals, npoints;
    double *tau;          /* [npoints] */
    double *t;            /* [npoints] t = tf tau [s] */
    int *is_node;         /* [npoints] 1 = mesh node, 0 = interval midpoint (Radau: inside point) */
    int *interval_point;  /* [intervals + 1] first point of each interval, the last npoints - 1 (a
                             Radau interval's degree: the difference); NULL: k hgv_method_points
                             (hgv_colloc_result_point) */
    double *x, *u;        /* [npoints*nx], [npoints*nu] */
    double *path;         /* [npoints*npath] path function values */
    double *path_mult;    /* [npoints*npath] dJopt/d(path limit) */
    double *x_bound_mult; /* [npoints*nx] */
    double *u_bound_mult; /* [npoints*nu] */
    double *costate;      /* [npoints*nx] */
    double end[HGV_OCP_MAX_END], end_mult[HGV_OCP_MAX_END];
    double objective;     /* J in physical units (not divided by obj_scale) */
    double tf;            /* [s] */
    double max_violation; /* largest scaled constraint or bound violation at the end */

    hgv_status status;       /* as returned by hgv_colloc_solve */
    int ipopt_status;        /* Ipopt's ApplicationReturnStatus, HGV_NLP_NOT_RUN if none */
    const char *ipopt_status_name; /* e.g. "Solve_Succeeded", "Not_Run" (static string) */
    int iterations;
    double solve_time_s;     /* wall time of the whole solve */
    double eval_time_s;      /* wall time inside the transcription's callbacks */
    double deriv_time_s;     /* the part of it in the gradient, Jacobian and Hessian callbacks */
    int n_eval_f, n_eval_g, n_eval_jac, n_eval_hess;
    int nnz_jac, nnz_hess;   /* the non-zeros Ipopt was given (hgv_colloc_sizes) */

    /* Phases (colloc.h, "Phases"): phase k spans the points phase_point[k]
     * .. phase_point[k + 1] (sharing the boundary point) and the intervals
     * phase_interval[k] .. phase_interval[k + 1] - 1, and the times
     * phase_t[k] .. phase_t[k + 1] [s] (phase_t[0] = 0, phase_t[nphases] =
     * tf). tau = t / tf over the whole solution. end[] is the last phase's;
     * phase_end[k][j] and phase_end_mult[k][j] every phase's. */
    int nphases;
    int phase_point[HGV_COLLOC_MAX_PHASES + 1], phase_interval[HGV_COLLOC_MAX_PHASES + 1];
    double phase_t[HGV_COLLOC_MAX_PHASES + 1];
    double phase_end[HGV_COLLOC_MAX_PHASES][HGV_OCP_MAX_END];
    double phase_end_mult[HGV_COLLOC_MAX_PHASES][HGV_OCP_MAX_END];

    /* Raw scaled NLP vectors, for a warm start of the same transcription,
     * and their scales: physical = z_scale[i] z[i], a physical constraint =
     * g_scale[j] times row j, the objective obj_scale times the NLP's
     * (NULL: not known). A warm start converts them to its own scales
     * (hgv_colloc_set_guess_result). */
    int nvars, ncons;
    double *z, *lambda, *z_lo_mult, *z_hi_mult;
    double *z_scale, *g_scale, obj_scale;
} hgv_colloc_result;

void hgv_colloc_result_free(hgv_colloc_result *r);

/* First point of interval k of r (k = intervals: the last point), and the
 * Radau degree of interval k (0 for the other methods). */
int hgv_colloc_result_point(const hgv_colloc_result *r, int k);
int hgv_colloc_result_degree(const hgv_colloc_result *r, int k);

/* Control the transcription represents at time t [s] (clamped to [0, tf]):
 * linear between nodes (trapezoidal, HS-mean), quadratic through node,
 * midpoint and node (Hermite-Simpson), on a Radau segment the degree d - 1
 * polynomial through its d collocation points (so not continuous across
 * segments). u_out[nu]. */
void hgv_colloc_control_at(const hgv_colloc_result *r, double t, double *u_out);
/* Integral of that control from 0 to t [control unit x s] (t clamped to
 * [0, tf]): exact for the interpolant (Simpson's rule on whole
 * Hermite-Simpson intervals), so a state whose rate is a control
 * (dx/dt = u) is x(0) plus this. out[nu]. */
void hgv_colloc_control_integral(const hgv_colloc_result *r, double t, double *out);

/* A walk along one result in time: {0} before the first call of
 * hgv_colloc_walk_at. It keeps the interval last found and the integral up
 * to it, so that a flight moving forward in time (the recheck) finds each
 * control in O(1) instead of a search, and its integral without summing
 * the intervals again. */
typedef struct {
    int k;                    /* interval of the last call */
    int summed;               /* whole intervals in sum */
    double sum[HGV_JET_MAX];  /* their control integral */
} hgv_colloc_walk;

/* hgv_colloc_control_at (into u_out) and hgv_colloc_control_integral (into
 * int_out) at t, either NULL: the same values, bit for bit, at any t. */
void hgv_colloc_walk_at(const hgv_colloc_result *r, double t, hgv_colloc_walk *w, double *u_out,
                        double *int_out);

/* The transcription's quadrature weights [s] on interval k: w[q] of its
 * point p0 + q, q = 0 .. np (p0 = hgv_colloc_result_point(r, k), np its
 * points, the last being the next interval's first). Summed over the intervals, sum w v(t_p)
 * integrates v over [0, tf] as the Lagrange term does (trapezoid; Simpson
 * on Hermite-Simpson intervals; Radau on Radau segments, w[np] = 0). */
void hgv_colloc_interval_weights(const hgv_colloc_result *r, int k, double *w);

/* Start from a previous solution. Same transcription (same sizes and tau):
 * its primal vector and, when with_multipliers is 1, its multipliers are
 * taken, converted from its scales to c's through physical units (as they
 * are when prev's scales are not known), and the solve runs with Ipopt's warm_start_init_point
 * = yes (plus warm-start push options of 1e-6 and mu_init 1e-6, overridable).
 * Otherwise its points are interpolated like a guess table (multipliers are
 * then ignored). */
/* 1 when the next solve starts from multipliers set by
 * hgv_colloc_set_guess_result, else 0. */
int hgv_colloc_warm_multipliers(const hgv_colloc *c);

hgv_status hgv_colloc_set_guess_result(hgv_colloc *c, const hgv_colloc_result *prev,
                                       int with_multipliers, hgv_error *err);

/* ---- solving --------------------------------------------------------------- */

/* Progress report, once per Ipopt iteration. */
typedef struct {
    int iteration;
    int restoration;   /* 1 while in Ipopt's restoration phase */
    double objective;  /* J in physical units */
    double inf_pr;     /* primal infeasibility (scaled constraints) */
    double inf_du;     /* dual infeasibility */
    double mu;         /* barrier parameter */
    int intervals;     /* N of the transcription being solved */
} hgv_colloc_progress;

/* Return 0 to continue, non-zero to stop the solve (HGV_ERR_NOT_CONVERGED). */
typedef int (*hgv_colloc_progress_fn)(void *ctx, const hgv_colloc_progress *p);
void hgv_colloc_set_progress(hgv_colloc *c, hgv_colloc_progress_fn fn, void *ctx);

/* Solve the NLP with Ipopt from the current guess. Defaults: exact Hessian,
 * linear_solver mumps, mumps_mem_percent 10, mumps_permuting_scaling 0,
 * min_refinement_steps 0, tol HGV_NLP_TOL, max_iter 3000, print_level 0
 * (why each: results/bench/solver-options.md). MUMPS orders large
 * systems with SCOTCH, which is threaded: for repeatable iterates set the
 * environment variable SCOTCH_PTHREAD_NUMBER=1 (the hgvopt command does).
 * opts[nopts] (may be NULL) override any
 * Ipopt option by name (an integer value is retried as a number and an
 * integral number as an integer); an option Ipopt rejects gives
 * HGV_ERR_INPUT naming it (err.key) and its line (err.line). Ipopt's own
 * complaint about it is discarded: stdout is muted while options are set.
 * res is overwritten (its previous content is not freed) and filled
 * whenever Ipopt ran, also when it failed; free it with
 * hgv_colloc_result_free (harmless when Ipopt did not run). Returns HGV_OK for Solve_Succeeded and
 * Solved_To_Acceptable_Level, otherwise HGV_ERR_INFEASIBLE,
 * HGV_ERR_ITERATION_LIMIT, HGV_ERR_EVAL, HGV_ERR_NOT_CONVERGED,
 * HGV_ERR_SOLVER, or HGV_ERR_NOMEM (before Ipopt, or for the result's
 * multipliers and costates after it), with a message in err. */
hgv_status hgv_colloc_solve(hgv_colloc *c, const hgv_solver_option *opts, int nopts,
                            hgv_colloc_result *res, hgv_error *err);
/* The same with the caller's settings applied around opts. */
hgv_status hgv_colloc_solve_with(hgv_colloc *c, const hgv_nlp_settings *set, const hgv_solver_option *opts,
                                 int nopts, hgv_colloc_result *res, hgv_error *err);

/* ---- the NLP itself, in scaled variables z (for tests and other solvers) ---- */

/* Bounds on z[nvars] and on the constraints g[ncons] (+-2e19 = free). */
void hgv_colloc_get_bounds(const hgv_colloc *c, double *z_lo, double *z_hi, double *g_lo,
                           double *g_hi);
/* The current guess, scaled. */
void hgv_colloc_get_guess(const hgv_colloc *c, double *z);
/* Objective F = J / obj_scale, its gradient, constraints g(z). */
hgv_status hgv_colloc_eval_objective(hgv_colloc *c, const double *z, double *f);
hgv_status hgv_colloc_eval_gradient(hgv_colloc *c, const double *z, double *grad);
hgv_status hgv_colloc_eval_constraints(hgv_colloc *c, const double *z, double *g);
/* Sparsity (0-based rows / cols, sorted by row then column). */
void hgv_colloc_jacobian_structure(const hgv_colloc *c, int *rows, int *cols);
hgv_status hgv_colloc_eval_jacobian(hgv_colloc *c, const double *z, double *values);
/* Lower triangle (row >= col) of obj_factor * Hess F + sum_r lambda_r Hess g_r. */
void hgv_colloc_hessian_structure(const hgv_colloc *c, int *rows, int *cols);
hgv_status hgv_colloc_eval_hessian(hgv_colloc *c, const double *z, double obj_factor,
                                   const double *lambda, double *values);

/* ---- failure diagnosis (colloc_diag.c) ---------------------------------------- */

/* The largest violation at a point z of the NLP, named in the OCP's terms. */
typedef enum {
    HGV_VIOL_NONE,    /* every constraint and bound holds */
    HGV_VIOL_DEFECT,  /* the dynamics of state `index` on interval `interval` */
    HGV_VIOL_PATH,    /* path function `index` at point `point` */
    HGV_VIOL_END,     /* end-point function `index` */
    HGV_VIOL_STATE,   /* a bound of state `index` at point `point` (path, initial or final) */
    HGV_VIOL_CONTROL, /* a bound of control `index` at point `point` */
    HGV_VIOL_TIME     /* the final-time bounds */
} hgv_colloc_viol_kind;

typedef struct {
    hgv_colloc_viol_kind kind;
    int index;        /* state, control, path or end-point function */
    int point;        /* collocation point (-1 for end-point functions and tf) */
    int interval;     /* mesh interval of the point or defect */
    int midpoint;     /* defect: 1 for the Hermite-Simpson interpolation (midpoint) defect */
    double t, t_end;  /* [s]: the point's time (t_end = t), or the defect interval's ends */
    double value;     /* physical units: the function or variable; for a defect the mismatch */
    double lo, hi;    /* its bounds, physical units (defect: 0, 0) */
    double excess;    /* how far outside, physical units (>= 0) */
    double scaled;    /* the same as Ipopt measures it (scaled units) */
} hgv_colloc_violation;

/* Find the largest scaled violation of the constraints g(z) and bounds at
 * z[nvars] (NULL: the current guess). HGV_ERR_EVAL when g cannot be
 * evaluated there (then see hgv_colloc_find_eval_failure). */
hgv_status hgv_colloc_worst_violation(hgv_colloc *c, const double *z, hgv_colloc_violation *v);

/* Which function failed to evaluate at z (NULL: the current guess). */
typedef enum {
    HGV_EVALF_NONE,     /* every function is finite there */
    HGV_EVALF_DYNAMICS, /* component `index` of f (or the callback: index -1) */
    HGV_EVALF_PATH,     /* path function `index` */
    HGV_EVALF_LAGRANGE,
    HGV_EVALF_MAYER,
    HGV_EVALF_ENDPOINT  /* end-point function `index` */
} hgv_colloc_evalf_kind;

typedef struct {
    hgv_colloc_evalf_kind kind;
    int index;          /* component, -1 when the callback itself returned non-zero */
    int derivative;     /* 1: the value is finite but a derivative is not */
    int point;          /* collocation point, -1 for the end point */
    double t;           /* [s] */
    double value;       /* the non-finite value (or a finite value with a bad derivative) */
    double x[HGV_JET_MAX], u[HGV_JET_MAX]; /* the point's state and control, physical units */
} hgv_colloc_eval_failure;

/* Evaluate every function at z (NULL: the current guess), values then
 * first and second derivatives, and report the first failure in time
 * order (kind HGV_EVALF_NONE when there is none). Clears the evaluation
 * cache. */
void hgv_colloc_find_eval_failure(hgv_colloc *c, const double *z, hgv_colloc_eval_failure *f);

/* The OCP a transcription was made from (its own copy). */
const hgv_ocp *hgv_colloc_get_ocp(const hgv_colloc *c);

#ifdef __cplusplus
}
#endif
#endif
