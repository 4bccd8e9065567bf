/* Private to the sensitivity module (sensitivity.c, sensitivity_fd.c):
 * parameters by problem key, and a transcription rebuilt for a perturbed
 * problem with the base transcription's scales. */
#ifndef HGV_SENSITIVITY_IMPL_H
#define HGV_SENSITIVITY_IMPL_H

#include "hgvopt/sensitivity.h"

/* A parameter p and how it maps onto problem keys: key_i = base_i (p / p0)^expo_i.
 * A plain key has one entry with exponent 1; the polar's (L/D)max scales
 * C_D0 and K by (p / p0)^-1. */
typedef struct {
    char key[HGV_NAME_LEN];
    const char *unit;
    int limit; /* HGV_P_* for a path limit, else -1 */
    int nkeys;
    const char *keys[2];
    double base[2], expo[2];
    double value; /* p0 */
} hgv_sens_pdef;

/* Look key up for problem p; HGV_ERR_INPUT when unknown, not applicable,
 * unset (infinite limit, free final value) or zero. */
hgv_status hgv_sens_pdef_find(const hgv_problem *p, const char *key, hgv_sens_pdef *d, hgv_error *err);

/* *out = base with the parameter set to value. */
hgv_status hgv_sens_pdef_apply(const hgv_problem *base, const hgv_sens_pdef *d, double value,
                               hgv_problem *out, hgv_error *err);

/* An entry OCP, its transcription and the context they point at (so it
 * must stay at one address: allocate it with hgv_sens_build_create). */
typedef struct {
    hgv_entry e;
    hgv_ocp ocp;
    hgv_colloc *c;
} hgv_sens_build;

/* Set up p and transcribe it with the method and the mesh of solution
 * `like` (a refined mesh too); when scales is not NULL, its scales replace
 * the ones p's own setup chose (so that z means the same as in the base
 * transcription). */
hgv_status hgv_sens_build_create(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_ocp *scales,
                                 const hgv_colloc_result *like, hgv_sens_build **out, hgv_error *err);
void hgv_sens_build_free(hgv_sens_build **b);

/* +1 when objective_value = J (minimise), -1 when it is -J (maximise). */
double hgv_sens_natural_sign(hgv_objective o);

#endif
