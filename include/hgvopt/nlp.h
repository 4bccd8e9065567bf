/* hgvopt — the NLP solver's side of a solve: the settings a caller chooses
 * by meaning (nlp.c alone turns them into Ipopt options) and the mapping
 * of Ipopt's return statuses. */
#ifndef HGVOPT_NLP_H
#define HGVOPT_NLP_H

#include "hgvopt/ocp.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_NLP_NOT_RUN (-1000) /* hgv_colloc_result.ipopt_status when Ipopt did not run */
#define HGV_NLP_TOL 1e-8 /* Ipopt tol unless the user or hgv_nlp_settings set one */

/* What a caller (mesh refinement, the sensitivity polish) sets for one
 * solve, by meaning; nlp.c turns it into Ipopt options. Zero: unset. */
typedef struct {
    /* defaults that the user's options override */
    double start_push;       /* > 0: mu_init, bound_push, bound_frac (a start near the optimum) */
    int light_factorisation; /* 1: MUMPS AMD ordering without its scaling */
    /* settings that override the user's options */
    double tol;              /* > 0: the convergence tolerance */
    double mu_init;          /* > 0: the barrier parameter to start at */
    int keep_interior;       /* 1: return the interior iterate, not its projection onto the bounds */
} hgv_nlp_settings;

/* The convergence tolerance opts set, or HGV_NLP_TOL. */
double hgv_nlp_tol(const hgv_solver_option *opts, int nopts);

/* Map an Ipopt ApplicationReturnStatus to a status and a sentence. */
hgv_status hgv_nlp_status(int ipopt_status, const char **name, const char **message);

#ifdef __cplusplus
}
#endif
#endif
