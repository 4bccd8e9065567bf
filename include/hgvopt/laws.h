/* hgvopt — the heuristic guidance laws of the source paper, by name. */
#ifndef HGVOPT_LAWS_H
#define HGVOPT_LAWS_H

#include "hgvopt/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What every law reads besides the model and the state: the bounds it
 * clips its controls to, and which simulator flies it (paper mode sees
 * the paper's density floor). A law's ctx is a const hgv_law_context *. */
typedef struct {
    hgv_sim_model mode;
    double lift_min, lift_max; /* lift control: C_L, or alpha [rad] for alpha-controlled aero */
    double bank_min, bank_max; /* [rad] */
} hgv_law_context;

typedef struct {
    const char *name;        /* "ballistic", "glide", "glide-damped", "skip",
                                "bank-constant", "bank-sine", "bank-step" */
    const char *description; /* one line, for `hgvopt simulate --list-laws` and docs */
    hgv_control_fn fn;
} hgv_law;

/* The law of that name, or NULL. */
const hgv_law *hgv_law_find(const char *name);
/* The table of all laws, terminated by an entry with name == NULL. */
const hgv_law *hgv_law_table(void);


#ifdef __cplusplus
}
#endif
#endif
