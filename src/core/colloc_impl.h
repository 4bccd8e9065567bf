/* Private to the transcription (collocation.c) and its Ipopt glue (nlp.c).
 *
 * The NLP is assembled from "groups" of jet evaluations. A group is one
 * collocation point (dynamics: f[nx], path[npath], L) or the end point
 * (Mayer term, end-point constraints). Each jet variable of a group is a
 * linear combination of at most two NLP variables (a node variable, or for
 * the HS-mean midpoint control the mean of two node controls). Every
 * objective and constraint term is a "use" of one jet:
 *     coef * J(z_group)            (alpha use)
 *     coef * z_tf * J(z_group)     (beta use: defects and the Lagrange
 *                                   quadrature, where tf multiplies f or L)
 * plus constant-coefficient linear terms (the x_{k+1} - x_k of defects).
 * Values, gradient, Jacobian and Hessian all follow from that list; the
 * scatter maps into the sparse arrays are built once at setup. */
#ifndef HGV_COLLOC_IMPL_H
#define HGV_COLLOC_IMPL_H

#include "hgvopt/colloc.h"

#define HGV_NLP_INF 2e19 /* beyond Ipopt's nlp_{lower,upper}_bound_inf = -+1e19 */

/* Most terms of one jet variable: a phase's end time is the sum of the
 * durations up to it (one term per phase). */
#define HGV_CVAR_TERMS HGV_COLLOC_MAX_PHASES

typedef struct {
    int nterm;     /* 1 .. HGV_CVAR_TERMS */
    int col[HGV_CVAR_TERMS];  /* NLP variable indices */
    double w[HGV_CVAR_TERMS]; /* weights: the jet variable's z value is sum w z[col] */
    double scale;  /* physical value = scale * z value */
} hgv_cvar;

typedef struct {
    int nvar, var0;   /* jet variables: vars[var0 .. var0 + nvar) */
    int jet0, njet;   /* output jets */
    int point;        /* collocation point, or -1 for the end-point group */
    int hop0, nhop;   /* Hessian scatter ops */
    int cop0, ncop;   /* (tf, var) cross-term scatter ops */
    int phase;        /* the phase whose OCP evaluates it */
    int tcol;         /* its phase's duration column (beta uses and cross terms) */
    int mayer;        /* end group: 1 when its first jet is the Mayer term (last phase only) */
} hgv_cgroup;

typedef struct {
    int jet, row;  /* row -1: objective */
    double coef;
    int beta;      /* 1: the term is multiplied by z_tf */
    int tcol;      /* the duration column z_tf of a beta use (its phase's) */
} hgv_cuse;

typedef struct {
    int row, col;
    double c;
} hgv_clin;

typedef struct {
    int slot, jet, comp; /* comp -1: the jet's value, else gradient entry */
    double c;
    int beta;
    int tcol;            /* duration column of a beta op */
} hgv_cjop;

/* One phase of the transcription: its points are the global points
 * p0 .. p0 + P - 1 (a boundary point is the last of one phase and the
 * first of the next: shared variables), its intervals k0 .. k0 + N - 1. */
typedef struct {
    int N, P;        /* intervals, points (both ends) */
    int p0, k0;      /* first global point, first global interval */
    int m0;          /* its breakpoints (local tau, 0 .. 1) at c->mesh + m0 */
    int row0, ndef;  /* first constraint row; its defect rows (then P npath path rows, nend end rows) */
    int dcol;        /* its duration variable */
    int g0;          /* its P point groups start at group g0 */
    int endg;        /* its end-point group, or -1 */
} hgv_cphase;

typedef struct {
    int slot, k; /* k: packed local Hessian index, or local variable for cross ops */
    double w;
} hgv_chop;

/* One Radau rule: points s and weights w on [-1, 1), and the
 * differentiation matrix D[d][d + 1] of the polynomial through s and 1. */
typedef struct {
    double s[HGV_RADAU_MAX_DEGREE], w[HGV_RADAU_MAX_DEGREE];
    double D[HGV_RADAU_MAX_DEGREE * (HGV_RADAU_MAX_DEGREE + 1)];
} hgv_radau_rule;

struct hgv_colloc {
    hgv_ocp ocp;       /* phase 0's (the one-phase OCP) */
    int K;             /* phases */
    hgv_ocp *pocp;     /* [K] each phase's OCP (pocp[0] == ocp) */
    hgv_cphase ph[HGV_COLLOC_MAX_PHASES];
    int *owner;        /* [P] phase that times point p: t = T_start + d tau[p] (a boundary: the later) */
    int *jgroup;       /* [njet] group of each jet */
    hgv_method method;
    int np;            /* points per interval (hgv_method_points) */
    int deg;           /* Radau: the method's degree (intervals may have others: kdeg), 0 for the others */
    hgv_radau_rule rule[HGV_RADAU_MAX_DEGREE + 1]; /* Radau rules of the degrees in use, by degree */
    int N, P;          /* intervals, collocation points */
    int *kp;           /* [N + 1] first point of each (global) interval; kp[N] = P - 1 */
    int *kdeg;         /* [N] Radau degree of each interval (kp[k + 1] - kp[k]); NULL for the others */
    int n, m;          /* NLP variables, constraints */
    int ndef;          /* defect rows (first in g) */
    double *mesh;      /* [N+K] each phase's breakpoints in its own tau (one phase: [N+1]) */
    double *tau;       /* [P] tau of the point within its owner phase */
    int *is_node;      /* [P] */
    int *interval;     /* [P] interval of a point (node N: N - 1) */
    int *xcol, *ucol;  /* [P] first state / control column; ucol -1 if none */
    int tfcol;         /* phase 0's duration (one phase: tf), the first duration column */

    int ngroup, ncvar, njet;
    hgv_cgroup *group;
    hgv_cvar *cvar;
    hgv_jet *jet;      /* [njet] evaluation results */
    double *alpha, *beta; /* [njet] Hessian coefficients */
    int nuse, nlin;
    hgv_cuse *use;
    hgv_clin *lin;

    /* Derivative pattern (collocation.c, "pattern"): the variables each jet
     * depends on, and per group the Hessian pairs of any of its jets and
     * the variables of its jets that tf multiplies (cross terms). */
    int dense;             /* 1: every jet on every variable of its group */
    int pattern_ready;     /* 0 while the pattern is being found */
    unsigned *jgm;         /* [njet] gradient mask */
    unsigned long long *ghm; /* [ngroup] Hessian mask */
    unsigned *gcm;         /* [ngroup] cross-term mask */

    int nnz_jac, njop, nljop, ngop;
    int *jrow, *jcol;
    hgv_cjop *jop;     /* Jacobian ops from uses */
    hgv_chop *ljop;    /* Jacobian ops from linear terms: slot, c in w */
    hgv_cjop *gop;     /* gradient ops: slot = column */
    int nnz_hess, nhop, ncop;
    int *hrow, *hcol;
    hgv_chop *hop, *cop;

    double *z_lo, *z_hi, *g_lo, *g_hi;
    double *z_scale, *g_scale;  /* physical = z_scale z; a physical row = g_scale x its NLP row */
    double *z0;                 /* current guess (scaled) */
    double *lam0, *zl0, *zu0;   /* warm-start multipliers */
    int warm;

    double *zcache;    /* z of the cached jets */
    int cache_level;   /* 0 none, 1 values, 2 values + derivatives */
    int same_z;        /* the next evaluation's z is the last one's (Ipopt's new_x false) */

    hgv_colloc_progress_fn progress;
    void *progress_ctx;
};

/* Evaluate all groups at z to `level` (1 values, 2 + derivatives), reusing
 * the cache when z is unchanged (compared, unless same_z says so). HGV_ERR_EVAL when a callback fails or
 * returns a non-finite value. */
hgv_status hgv_colloc_eval_jets(hgv_colloc *c, const double *z, int level);

/* Evaluate group g at z to `level` into c->jet (no caching: the caller
 * resets c->cache_level). 0, or non-zero when its callback fails or an
 * output is not finite (colloc_diag.c then finds which). */
int hgv_colloc_eval_group(hgv_colloc *c, const hgv_cgroup *g, const double *z, int level);

/* Claim the BLAS work buffer once per process before Ipopt runs
 * (blas_reserve.c): HGV_ERR_NOMEM when the address space for it is not
 * there, instead of a BLAS that retries its mmap forever. */
hgv_status hgv_blas_reserve(hgv_error *err);


/* The interval k of result r holding time t [s] (clamped to [0, tf]):
 * node k <= t < node k + 1 (the last interval holds tf); *sig the fraction
 * of it (colloc_guess.c). */
int hgv_colloc_result_interval(const hgv_colloc_result *r, double t, double *sig);
/* Interval k's points (its end included) mapped onto [-1, 1]: s[np + 1]
 * (colloc_guess.c). */
void hgv_colloc_segment_points(const hgv_colloc_result *r, int k, double *s);

/* Phase end times T[K + 1] (T[0] = 0) [s] of the durations in z. */
void hgv_colloc_phase_times(const hgv_colloc *c, const double *z, double *T);
/* Time [s] of every point for phase end times T[K + 1]: t[P]. */
void hgv_colloc_point_times(const hgv_colloc *c, const double *T, double *t);

#endif
