/* hgvopt — sensitivities of a re-entry optimum to its problem's parameters
 * (by problem key): the KKT derivatives of kkt.h at the polished optimum,
 * checked against finite-difference re-solves, as study points, and their
 * output. */
#ifndef HGVOPT_SENSITIVITY_H
#define HGVOPT_SENSITIVITY_H

#include "hgvopt/entry.h"
#include "hgvopt/kkt.h"
#include "hgvopt/problem.h"
#include "hgvopt/status.h"
#include "hgvopt/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- re-entry problems: parameters by problem key ---------------------------- */

#define HGV_SENS_MAX_PARAMS 32
#define HGV_SENS_NTIMES 3 /* d h(t)/dp is summarised at 25, 50 and 75 % of tf */

/* A model parameter by its problem key ("vehicle.cd0", "limits.heat_flux",
 * ...; hgv_sens_param_keys lists them), in SI units. "vehicle.lift_to_drag"
 * with aero = polar is the polar's (L/D)max = 1 / (2 sqrt(C_D0 K)), varied
 * by scaling C_D0 and K together by (L/D)_0 / (L/D) (the whole drag polar
 * scaled, its shape kept). */
typedef struct {
    char key[HGV_NAME_LEN];
    const char *unit; /* SI unit of the value ("kg", "m", "1", ...) */
    double value;     /* p at the optimum */
    int limit;        /* HGV_P_* when the key is a path limit, else -1 */

    /* Objective V = hgv_entry_solution.objective_value (natural sign: the
     * downrange for max-downrange). */
    double dV;                        /* d(V*)/dp [V unit / p unit], envelope theorem */
    double dV_chain;                  /* the same by the chain rule (check); NAN without dz */
    int trajectory_ok;                /* 1: dz solved and the chain rule agrees with the envelope
                                         (1e-4 relative + an elasticity of 1e-8): dtf, dh, dpeak
                                         and the per-point derivatives are valid; 0: they are NAN */
    double elasticity;                /* (p / V) dV/dp */
    double V_lo, V_hi;                /* V + dV (-+ frac p): first-order prediction at p (1 -+ frac) */
    double mult_sum;                  /* limits: -+ sum of the limit's path multipliers (natural sign) */
    double dtf;                       /* d (tf*)/dp [s / p unit] */
    double t_sample[HGV_SENS_NTIMES]; /* times of the d h(t)/dp summary [s] */
    double dh_t[HGV_SENS_NTIMES];     /* d h/dp at those fixed times [m / p unit] */
    double dpeak[HGV_NP];             /* d/dp of the peak heat flux, dynamic pressure, load factor */
    double time_s;                    /* wall time of this parameter's RHS and solve [s] */

    /* Per collocation point (row-major, npoints rows), physical units per p unit,
     * at fixed normalised time tau = t / tf: */
    double *dx;         /* [npoints * HGV_NX] */
    double *du;         /* [npoints * HGV_NU] */
    double *dpath;      /* [npoints * HGV_NP] heat flux, dynamic pressure, load factor */
    double *dh_fixed_t; /* [npoints] d h/dp at fixed time t = dh|tau - hdot tau dtf */

    /* Finite-difference check (hgv_sens_check_fd), when has_fd. */
    int has_fd;
    double fd_step;           /* relative step h */
    double fd_dV, fd_dV_half; /* central differences of re-solves with h and h/2 */
    double fd_error;          /* Richardson estimate of fd_dV_half's error, |fd_dV - fd_dV_half| / 3 */
    double fd_dV_extrap;      /* Richardson extrapolation (4 fd_dV_half - fd_dV) / 3, O(h^4) */
    double fd_dtf;            /* d tf/dp from the h/2 re-solves */
    int fd_iterations;        /* Ipopt iterations of the four re-solves */

    /* Re-solves at p (1 -+ frac) (hgv_sens_resolve_range), when has_resolve;
     * a side whose re-solve failed has NAN and its status. */
    int has_resolve;
    double V_lo_solved, V_hi_solved;
    hgv_status resolve_status_lo, resolve_status_hi;
} hgv_sens_param;

typedef struct {
    double rel_step;   /* relative step of the p-derivatives of the residuals (1e-6) */
    double frac;       /* relative change of the first-order predictions (0.2: the paper's +-20 %) */
    double polish_tol; /* > 0: first re-solve the base optimum warm to this Ipopt tol (1e-11),
                          so that the active set is clear-cut (sensitivity.c); 0: as solved */
    hgv_kkt_options kkt;
} hgv_sens_options;

/* Defaults: 1e-6, 0.2, polish 1e-11, hgv_kkt_options_default. */
void hgv_sens_options_default(hgv_sens_options *o);

typedef struct {
    char problem[HGV_NAME_LEN];
    hgv_objective objective;
    double objective_value; /* V* (of the polished optimum when polished) */
    double tf;              /* [s] */
    int polished;           /* 1: the optimum was polished (hgv_sens_options.polish_tol) */
    int polish_iterations;  /* Ipopt iterations of the polish */
    int polish_failed;      /* 1: a polish was tried but not kept (did not converge, or
                               landed where a derivative is not finite) */
    hgv_entry_scaling scaling;
    hgv_method method;
    int intervals, npoints;
    double *t, *tau; /* [npoints] */
    int *is_node;    /* [npoints] */
    double frac;
    int nparams;
    hgv_sens_param param[HGV_SENS_MAX_PARAMS];
    hgv_kkt_info kkt;
    double setup_time_s; /* transcription + KKT assembly, analysis, factorisation [s] */
} hgv_sens_result;

/* The default parameters of p, in this order: vehicle.cd0 and vehicle.k
 * (polar) or vehicle.lift_to_drag (constant-ld), vehicle.mass,
 * vehicle.nose_radius, atmosphere.scale_height and atmosphere.density
 * (exponential atmosphere), then each finite limit (heat flux, dynamic
 * pressure, load factor). keys[max]; returns the count. The strings are
 * static. */
int hgv_sens_default_params(const hgv_problem *p, const char **keys, int max);

/* Every key hgv_entry_sensitivity accepts, NULL-terminated (static). */
const char *const *hgv_sens_param_keys(void);

/* Sensitivities of solution s of problem p (solved with scaling `scaling`;
 * the transcription is rebuilt with s's method and mesh, refined or not)
 * to keys[nkeys] (<= HGV_SENS_MAX_PARAMS).
 * res is overwritten and owned by the caller (hgv_sens_result_free), also
 * on failure. HGV_ERR_INPUT for an unknown key, a parameter that is 0 or
 * not set (e.g. a limit the problem does not have), or a solution from
 * another transcription. A singular KKT matrix (res->kkt.singular) is not
 * an error: the objective's derivatives (envelope) are still given, the
 * trajectory derivatives are NAN (param[i].trajectory_ok = 0). */
hgv_status hgv_entry_sensitivity(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_entry_solution *s,
                                 const hgv_sens_options *o, const char *const *keys, int nkeys,
                                 hgv_sens_result *res, hgv_error *err);
void hgv_sens_result_free(hgv_sens_result *res);

/* Re-solve p with parameter `key` at value, no recheck: warm-started from
 * s in a transcription with s's scales, and when that fails once more from
 * the problem's own guess. *V = objective value, *tf, *iterations (Ipopt
 * iterations of both attempts); any may be NULL. */
hgv_status hgv_sens_resolve(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_entry_solution *s,
                            const char *key, double value, double *V, double *tf, int *iterations,
                            hgv_error *err);

/* Finite-difference check of res->param[i]: re-solves at p (1 -+ h) and
 * p (1 -+ h/2) (hgv_sens_resolve) fill its fd_* fields. */
hgv_status hgv_sens_check_fd(const hgv_problem *p, const hgv_entry_solution *s, double h,
                             hgv_sens_result *res, int i, hgv_error *err);

/* The relative factor of FD re-solve k = 0 .. 3: 1 + h, 1 - h, 1 + h/2, 1 - h/2. */
double hgv_sens_fd_factor(double h, int k);
/* The fd_* fields of sp from the objectives V[k] and final times tf[k]
 * of the re-solves at p hgv_sens_fd_factor(h, k) (Ipopt iterations of all four). */
void hgv_sens_fd_set(hgv_sens_param *sp, double h, const double V[4], const double tf[4], int iterations);

/* Re-solves at p (1 -+ res->frac) fill V_lo_solved, V_hi_solved and their
 * statuses; both are tried. Returns the first failure's status (err says
 * why), HGV_OK when both converged. */
hgv_status hgv_sens_resolve_range(const hgv_problem *p, const hgv_entry_solution *s, hgv_sens_result *res,
                                  int i, hgv_error *err);

/* ---- re-solves as study points (sensitivity_study.c) ---------------------------- */

/* The re-solves of --check-fd and --resolve as a study of kind
 * "sensitivity" (study.h), so that they run with -j N, shard and resume:
 * per parameter of res, in order, the points "fd0" .. "fd3" (p times
 * hgv_sens_fd_factor(fd_step, k)) when fd_step > 0, then "lo" and "hi"
 * (p (1 -+ res->frac)) when resolve. Each point is its own chain with one
 * override (the key, the perturbed value); `sets` (text, may be NULL) is
 * kept in the meta with fd_step and frac so that a directory of other
 * settings is refused. s is initialised here (hgv_study_free). */
hgv_status hgv_sens_study_build(hgv_study *s, const hgv_problem *p, const hgv_sens_result *res,
                                double fd_step, int resolve, const char *sets, hgv_error *err);

/* What hgv_sens_study_eval needs: the base problem, its scaling and optimum. */
typedef struct {
    const hgv_problem *p;
    hgv_entry_scaling scaling;
    const hgv_entry_solution *s;
} hgv_sens_study_ctx;

/* hgv_study_eval_fn (ctx: hgv_sens_study_ctx): re-solve point i with
 * hgv_sens_resolve (warm from the base optimum; warm is ignored). The
 * record holds status, objective_value, final_time and iterations. */
hgv_status hgv_sens_study_eval(void *ctx, const hgv_study *s, const hgv_problem *base, int i,
                               const hgv_colloc_result *warm, hgv_study_record *rec, hgv_entry_solution *sol,
                               hgv_error *err);

/* Fill res's fd_* and resolve fields from the records of study s
 * (hgv_study_load): a parameter's FD check when all four of its FD points
 * converged, its sides from its lo / hi points (NAN and the status when
 * failed). *nmissing = points without a record. */
void hgv_sens_study_apply(const hgv_study *s, const hgv_study_record *recs, hgv_sens_result *res,
                          int *nmissing);

/* ---- output (sensitivity_report.c) --------------------------------------------- */

/* Table CSV: one row per parameter (key, value, dV, elasticity, predictions,
 * tf and peak derivatives, FD check). Written atomically. */
hgv_status hgv_sens_write_table_csv(const char *path, const hgv_sens_result *res, hgv_error *err);
/* The same plus the KKT statistics and timings, as JSON. */
hgv_status hgv_sens_write_json(const char *path, const hgv_sens_result *res, hgv_error *err);
/* Per-point trajectory derivatives, long format: one row per (parameter,
 * collocation point). */
hgv_status hgv_sens_write_trajectory_csv(const char *path, const hgv_sens_result *res, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
