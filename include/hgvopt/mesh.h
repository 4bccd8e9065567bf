/* hgvopt — mesh refinement for the direct-collocation core (ocp.h): an
 * error estimate per mesh interval, a refined mesh from it, and the loop
 * that solves, estimates, refines and re-solves (warm-started from the
 * previous pass) until the estimate meets a tolerance. The measurements
 * behind the settings below: results/bench/solver-options.md.
 *
 * Error estimate (Betts, Practical Methods for Optimal Control, 2nd ed.,
 * sec. 4.7.1). The transcription represents the state by an interpolant
 * x~(t) and the control by u~(t):
 *   trapezoidal      x~ quadratic with x~' linear between f_k and f_k+1,
 *                    u~ linear between the nodes;
 *   Hermite-Simpson  x~ the cubic Hermite through (x_k, f_k), (x_k+1, f_k+1),
 *                    u~ quadratic through node, midpoint and node
 *                    (HS-mean: linear, the midpoint being the mean);
 *   Radau degree d   x~ the degree-d polynomial through the segment's d + 1
 *                    states, u~ the degree d - 1 one through its d controls,
 * with f_k = f(x_k, u_k). In between the collocation points the residual
 *   eps_i(t) = x~_i'(t) - f_i(x~(t), u~(t))
 * measures how far x~ is from a solution. The relative local error of
 * interval k is
 *   eta_k = max_i  integral over interval k of |eps_i(t)| dt / (1 + w_i),
 *   w_i   = max over the collocation points of |x_i|,
 * the integral by composite Simpson on HGV_MESH_QUAD_STEPS sub-steps: the
 * state error the interval adds, as a fraction of each state's size. The
 * Lagrange integrand's quadrature error is not included. The error of the
 * whole trajectory is about the sum of the eta_k.
 *
 * Refinement (Betts sec. 4.7.4, simplified: intervals are only split;
 * for Radau with max_degree see hp refinement below).
 * An interval with eta_k > tol is split into n_k equal pieces,
 * n_k = ceil((eta_k / (kappa tol))^(1/p)) clamped to 2 .. HGV_MESH_MAX_SPLIT,
 * p = 4 for Hermite-Simpson, 3 for trapezoidal and d + 1 for Radau (the
 * order at which eta falls with the interval length; a Radau interval's
 * pieces keep its degree), kappa = 1/4 (aim below the tolerance).
 * When the splits would exceed max_intervals the worst intervals go first.
 *
 * hp refinement (Radau, max_degree above the method's degree; after
 * Patterson, Hager and Rao, "A ph mesh refinement method for optimal
 * control", Optim. Control Appl. Meth. 36, 2015, as in GPOPS-II). An
 * interval of degree d with eta_k > tol is raised to degree
 *   d + ceil(log(eta_k / tol) / log max(d, 2))
 * when that is at most max_degree (no new interval). Otherwise, and when the
 * last pass raised it and it is still above tol (a corner, where a path
 * constraint becomes active: the error does not follow the degree), it is
 * split as above, the pieces keeping its degree (pieces of the method's
 * degree undo the raise: on HGV-A1 with a 1.8 MW/m2 heat limit the error
 * then swung about the tolerance for 8 passes). A corner's pieces are
 * counted with p = 2, the order at which the error of a kink in the
 * control falls with h, not d + 1: the heat-limited Shuttle by radau-4 to
 * 1e-7 in 3 passes instead of 5, HGV-A1 max-range to 1e-7 in 7 where 8 did
 * not suffice. Smooth arcs so gain degree, corners get short intervals.
 * The budget max_intervals limits the splits only.
 *
 * Warm start. Each refined pass starts from the previous solution's
 * interpolant with hgv_nlp_settings.start_push = 1e-8 (the caller's
 * options override it), so the start is not pushed off its active bounds;
 * so does the first mesh when hgv_mesh_options.warm_first says its guess
 * is an earlier solution (a guess read from a result file, entry.h).
 *
 * Coarse start (mesh continuation). With coarse_intervals = n0 >= 2 the
 * first mesh of N intervals is preceded by solves on uniform meshes of n0,
 * 4 n0, 16 n0, ... intervals (each with at most half the first mesh's
 * collocation points: N / 2 intervals of the same method), the first from
 * the first mesh's own guess, each next one and finally the first mesh warm
 * from the previous solution. Before a Radau mesh the stages are
 * Hermite-Simpson (cheaper iterations from the guess; the Radau mesh then
 * starts from their interpolant): radau-4 on 40 intervals (161 points)
 * after 25 Hermite-Simpson intervals (51). Coarse solves stop at HGV_MESH_COARSE_TOL (or the
 * caller's looser tol). A coarse solve that fails ends the continuation and
 * the first mesh is solved from its own guess. Not used when the first mesh
 * starts from multipliers. On multimodal problems it is a different start
 * and may find another local optimum.
 *
 * Phases (colloc.h). The estimate and the refinement run on the whole
 * concatenated solution (each interval's error belongs to its phase; a
 * phase boundary stays a node, since intervals are only split), and the
 * refined mesh is cut at the boundaries into each phase's own. A coarse
 * stage of n intervals gives each phase its share of n in proportion to
 * its intervals (at least 1).
 *
 * Linear algebra. Warm-started solves and a first coarse stage of at most
 * HGV_MESH_LIGHT_INTERVALS intervals use hgv_nlp_settings.light_factorisation;
 * cold solves of large systems keep MUMPS' defaults.
 */
#ifndef HGVOPT_MESH_H
#define HGVOPT_MESH_H

#include "hgvopt/colloc.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_MESH_QUAD_STEPS 12  /* composite-Simpson sub-steps per interval (even) */
#define HGV_MESH_MAX_SPLIT 5    /* most pieces one interval becomes in one pass */
#define HGV_MESH_MAX_PASSES 100 /* most passes one refinement may take */
#define HGV_MESH_MAX_STAGES 8   /* most coarse-start solves: 2 4^8 > 100000 / 2 */
#define HGV_MESH_COARSE_TOL 1e-4 /* Ipopt tol of a coarse-start solve */
#define HGV_MESH_LIGHT_INTERVALS 100 /* largest cold coarse stage with the light factorisation (above) */

typedef struct {
    double tolerance;  /* relative error target eta (above); <= 0: solve once, estimate, stop */
    int max_passes;    /* solves, 1 .. HGV_MESH_MAX_PASSES (the first one included) */
    int max_intervals; /* the mesh never grows beyond this (>= the first mesh) */
    int coarse_intervals; /* coarse start (above): n0 >= 2, or 0 (also 1) for none */
    int warm_first;       /* 1: the first mesh's guess is an earlier solution (not from multipliers):
                             it starts with the refined passes' start_push, as they do */
    int max_degree;       /* Radau: hp refinement up to this degree (above, <= HGV_RADAU_MAX_DEGREE);
                             at most the method's degree (also 0): intervals are only split */
} hgv_mesh_options;

/* One pass: a solve on a mesh, then the estimate on it; or one
 * coarse-start solve (no estimate: max_error NAN, worst -1). */
typedef struct {
    int pass;          /* 1-based */
    int intervals;     /* N of this pass */
    int points;        /* its collocation points (with hp refinement more than N times a degree) */
    double max_error;  /* max_k eta_k after the solve; NAN when the solve failed */
    int worst;         /* interval of max_error (-1 when not estimated) */
    int iterations;    /* Ipopt iterations */
    double time_s;     /* wall time of the pass: transcription, guess, solve, estimate [s] */
    hgv_status status; /* of the solve */
} hgv_mesh_pass;

typedef struct {
    int npasses;
    int met; /* 1 when the last pass met the tolerance (tolerance > 0) */
    double tolerance;
    hgv_mesh_pass pass[HGV_MESH_MAX_PASSES];
    int nstages;        /* coarse-start solves run (above) */
    int stages_used;    /* 1 when the first mesh started from the last of them */
    hgv_mesh_pass stage[HGV_MESH_MAX_STAGES];
    /* Over every Ipopt solve, the coarse-start stages and the passes: */
    int iterations_total;
    double solve_time_s, eval_time_s; /* wall [s], as hgv_colloc_result's */
} hgv_mesh_history;

/* Relative local error eta_k (above) of each interval of solution r of ocp
 * (the OCP r was solved for): error[r->intervals]. *worst (may be NULL)
 * gets the interval of the largest. HGV_ERR_EVAL when the dynamics fail or
 * give a non-finite value between the collocation points (err names the
 * time); HGV_ERR_INPUT for a result of another shape. */
hgv_status hgv_mesh_estimate(const hgv_ocp *ocp, const hgv_colloc_result *r, double *error, int *worst,
                             hgv_error *err);

/* State x[nx] and control u[nu] of the transcription's interpolant (above)
 * at time t [s] (clamped to [0, tf]). Returns 0, or non-zero when the
 * dynamics fail at a neighbouring node. */
int hgv_mesh_interpolate(const hgv_ocp *ocp, const hgv_colloc_result *r, double t, double *x, double *u);

/* The refined mesh of solution r (its nodes' tau) from error[r->intervals]
 * and tol > 0 (above): *mesh (hgv_free; or NULL when nothing was split)
 * gets *intervals + 1 breakpoints in tau from 0 to 1. Returns HGV_OK with
 * *mesh = NULL when every interval meets tol or when the mesh already has
 * max_intervals intervals; HGV_ERR_NOMEM. */
hgv_status hgv_mesh_refine(const hgv_colloc_result *r, const double *error, double tol, int max_intervals,
                           double **mesh, int *intervals, hgv_error *err);

/* 1 when refining a `method` mesh to `tolerance` with max_degree is hp
 * refinement (above): a Radau method, tolerance > 0 and max_degree above
 * the method's degree; else 0 (intervals only split, or no refinement). */
int hgv_mesh_hp(hgv_method method, double tolerance, int max_degree);

/* The same for an hp mesh (above): intervals of error above tol raised in
 * degree up to max_degree, or split, when max_degree > min_degree (the
 * method's); *degree (hgv_free; NULL when not Radau, or when *mesh is
 * NULL) gets the degree of each of the *intervals intervals. *mesh NULL:
 * nothing split or raised. degree NULL: intervals only split. */
hgv_status hgv_mesh_refine_hp(const hgv_colloc_result *r, const double *error, double tol, int max_intervals,
                              int min_degree, int max_degree, double **mesh, int **degree, int *intervals,
                              hgv_error *err);

/* Coarse start when o->coarse_intervals asks for it (above); solve *c
 * (a transcription with its guess and progress callback set),
 * estimate, and while the largest error exceeds o->tolerance and passes
 * remain: refine, transcribe the OCP anew on the refined mesh (same
 * method, progress callback and Ipopt options), start it from the
 * previous solution's interpolant at the new collocation points, solve
 * again. On return *c is the transcription of the last pass (the caller
 * still frees it), res its result (as hgv_colloc_solve: filled whenever
 * Ipopt ran) and hist the passes. Returns HGV_OK when the tolerance was met
 * (or o->tolerance <= 0 and the solve succeeded); the failing solve's
 * status when a pass did not converge; HGV_ERR_NOT_CONVERGED (err says
 * after how many passes, at how many intervals, which error in which
 * interval against which tolerance; hist->met = 0) when the passes or
 * max_intervals ran out first — res then holds the last, converged,
 * solution. A failed coarse-start solve is not a failure (hist->stage
 * keeps its status). */
hgv_status hgv_mesh_solve(hgv_colloc **c, const hgv_mesh_options *o, const hgv_solver_option *opts, int nopts,
                          hgv_colloc_result *res, hgv_mesh_history *hist, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
