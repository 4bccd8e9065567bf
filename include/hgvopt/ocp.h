/* hgvopt — a generic one-phase optimal control problem (OCP): its
 * functions, bounds and scales, and the solver-side types every solve of
 * it takes (the method, solver options). The transcription and the solve
 * are colloc.h's; the Ipopt settings nlp.h's.
 *
 * Nothing here knows about re-entry: the OCP has nx states, nu controls, a
 * dynamics function with path functions and a Lagrange integrand, a Mayer
 * term, end-point constraints, box bounds and scales. Derivatives come from
 * second-order jets (jet.h): the user writes each function once in jet
 * arithmetic and the transcription reads exact gradients and Hessians.
 *
 *   minimise   J = phi(x(tf), tf) + integral_0^tf L(x, u) dt
 *   subject to dx/dt = f(x, u),                 0 <= t <= tf
 *              path_lo <= c(x, u) <= path_hi    at every collocation point
 *              x_lo <= x <= x_hi, u_lo <= u <= u_hi
 *              x0_lo <= x(0) <= x0_hi, xf_lo <= x(tf) <= xf_hi
 *              end_lo <= e(x(tf), tf) <= end_hi
 *              tf_lo <= tf <= tf_hi
 *
 * The problem is autonomous; time-dependent dynamics take t as a state with
 * dt/dt = 1. Time is mapped onto tau in [0, 1] by t = tf tau; tf is an NLP
 * variable (fixed when tf_lo == tf_hi).
 */
#ifndef HGVOPT_OCP_H
#define HGVOPT_OCP_H

#include "hgvopt/jet.h"
#include "hgvopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_OCP_MAX_PATH 16 /* path functions */
#define HGV_OCP_MAX_END 8   /* end-point constraint functions */
#define HGV_OCP_NAME_LEN 24
#define HGV_NAME_LEN 64         /* names and words: option names, laws, keys */
#define HGV_OCP_MAX_OPTIONS 32  /* solver options of one solve */

/* The transcription of the dynamics. */
typedef enum {
    HGV_METHOD_TRAPEZOIDAL,
    HGV_METHOD_HERMITE_SIMPSON,      /* free control at each midpoint */
    HGV_METHOD_HERMITE_SIMPSON_MEAN, /* midpoint control = mean of its nodes */
    HGV_METHOD_RADAU = 0x100         /* + degree d: hgv_method_radau(d) */
} hgv_method;

/* Radau (Legendre-Gauss-Radau) collocation of degree d: every interval is
 * a segment with d collocation points, the flipped Radau points (its start
 * and d - 1 interior points), and the state a degree-d polynomial through
 * them and the segment's end (collocation.c). 1 <= d <= HGV_RADAU_MAX_DEGREE. */
#define HGV_RADAU_MAX_DEGREE 12
hgv_method hgv_method_radau(int degree);
/* d of a Radau method, 0 for the others. */
int hgv_method_degree(hgv_method m);
/* Points per interval, its start included and its end not: 1 trapezoidal,
 * 2 Hermite-Simpson (node, midpoint), d Radau. 0 for no such method. */
int hgv_method_points(hgv_method m);

/* A solver (Ipopt) option by name, as typed by the user. */
typedef enum { HGV_OPT_INT, HGV_OPT_NUM, HGV_OPT_STR } hgv_opt_type;
typedef struct {
    char name[HGV_NAME_LEN];
    hgv_opt_type type;
    long ival;
    double nval;
    char sval[HGV_NAME_LEN];
    int line; /* where the user wrote it (0: not from a file) */
} hgv_solver_option;

/* ---- the problem ---------------------------------------------------------- */

/* Dynamics at one collocation point. x[nx], u[nu] are jets in n = nx + nu
 * variables (states first, then controls) — or constants (n = 0) when only
 * values are needed. Fill f[nx] = dx/dt; path[npath] when path != NULL;
 * *lagrange = L(x, u) when lagrange != NULL. All values in physical units.
 * Return 0, or non-zero when the model cannot be evaluated there.
 * The transcription takes each output's derivative pattern (jet.h) from one
 * evaluation at setup (hgv_colloc_create) and gives Ipopt only those
 * entries: every callback must give the same pattern at every point, so
 * one that branches on a value gives each branch the union of the
 * branches' patterns (hgv_jet_widen); an evaluation whose pattern leaves
 * the setup's fails (HGV_ERR_EVAL) rather than drop a derivative. */
typedef int (*hgv_ocp_dynamics_fn)(void *ctx, const hgv_jet *x, const hgv_jet *u, hgv_jet *f,
                                   hgv_jet *path, hgv_jet *lagrange);

/* End-point function: xf[nx] and tf are jets in n = nx + 1 variables (final
 * state first, then tf) or constants. The Mayer term fills out[0] = phi;
 * the end-point constraint function fills out[nend] = e. Return 0 or
 * non-zero on failure. The pattern rule of hgv_ocp_dynamics_fn holds. */
typedef int (*hgv_ocp_endpoint_fn)(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out);

typedef struct {
    int nx, nu;        /* nx >= 1, nu >= 0, nx + nu <= HGV_JET_MAX */
    int npath;         /* 0 .. HGV_OCP_MAX_PATH */
    int nend;          /* 0 .. HGV_OCP_MAX_END */
    int has_lagrange;  /* 1: dynamics fills *lagrange and J includes its integral */
    hgv_ocp_dynamics_fn dynamics; /* required */
    hgv_ocp_endpoint_fn mayer;    /* NULL: phi = 0 */
    hgv_ocp_endpoint_fn endpoint; /* required when nend > 0 */
    void *ctx;                    /* passed to every callback */

    /* Bounds in physical units; -INFINITY / INFINITY = free; lo == hi fixes. */
    double x_lo[HGV_JET_MAX], x_hi[HGV_JET_MAX];   /* along the path */
    double u_lo[HGV_JET_MAX], u_hi[HGV_JET_MAX];
    double x0_lo[HGV_JET_MAX], x0_hi[HGV_JET_MAX]; /* initial state (with x_lo/x_hi) */
    double xf_lo[HGV_JET_MAX], xf_hi[HGV_JET_MAX]; /* final state (with x_lo/x_hi) */
    double path_lo[HGV_OCP_MAX_PATH], path_hi[HGV_OCP_MAX_PATH];
    double end_lo[HGV_OCP_MAX_END], end_hi[HGV_OCP_MAX_END];
    double tf_lo, tf_hi;                           /* [s], tf_lo >= 0, tf_hi > 0 */

    /* Scales (> 0, finite; default 1): the NLP variables are value / scale,
     * defects are divided by x_scale, path and end-point constraints by
     * their scale, the objective by obj_scale. Choose them so that Ipopt
     * sees O(1) numbers. */
    double x_scale[HGV_JET_MAX], u_scale[HGV_JET_MAX], t_scale;
    double path_scale[HGV_OCP_MAX_PATH], end_scale[HGV_OCP_MAX_END], obj_scale;

    /* Optional names for messages ("" = "x[i]", "u[i]", "path[i]", "end[i]"). */
    char x_name[HGV_JET_MAX][HGV_OCP_NAME_LEN], u_name[HGV_JET_MAX][HGV_OCP_NAME_LEN];
    char path_name[HGV_OCP_MAX_PATH][HGV_OCP_NAME_LEN];
    char end_name[HGV_OCP_MAX_END][HGV_OCP_NAME_LEN];
} hgv_ocp;

/* Zero ocp and set the sizes, every bound free (tf in [0, inf)), every scale
 * 1, no names. Callbacks still have to be set. */
void hgv_ocp_init(hgv_ocp *ocp, int nx, int nu, int npath, int nend);

/* Check sizes, callbacks, bounds (lo <= hi, no NaN, initial/final bounds
 * meeting the path bounds) and scales. HGV_ERR_INPUT names the field. */
hgv_status hgv_ocp_check(const hgv_ocp *ocp, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
