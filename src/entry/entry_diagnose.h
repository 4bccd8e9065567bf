/* Private to the entry optimiser (entry_solve.c, entry_diagnose.c): the
 * failure diagnosis of entry.h ("Failure diagnosis") at each stage of a
 * solve. Each function fills d and rewrites err with the same sentence. */
#ifndef HGV_DIAGNOSE_H
#define HGV_DIAGNOSE_H

#include "hgvopt/entry.h"

/* Evaluate the model at every collocation point of c's current guess:
 * HGV_ERR_EVAL naming the first non-finite function, its time and state. */
hgv_status hgv_entry_check_guess(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                 hgv_entry_diagnosis *d, hgv_error *err);

/* Ipopt returned st != HGV_OK with result r on transcription c: name the
 * largest remaining violation (or, for HGV_ERR_EVAL, the failing
 * function) and append it to err's message. Returns st, or HGV_ERR_NOMEM
 * when the diagnosis could not be computed for want of memory. */
hgv_status hgv_entry_diagnose_solve(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                    const hgv_colloc_result *r, hgv_status st, hgv_entry_diagnosis *d,
                                    hgv_error *err);

/* Mesh refinement failed after a converged solve (hist, last result r):
 * st = HGV_ERR_NOT_CONVERGED when it stopped above its tolerance, else the
 * status of the estimate or of the next transcription (err says why). */
void hgv_entry_diagnose_mesh(const hgv_mesh_history *hist, const hgv_colloc_result *r, hgv_status st,
                             hgv_entry_diagnosis *d, hgv_error *err);

/* Ipopt found the problem infeasible or stalled at result f: relax each
 * constraint alone (entry.h, "Relaxations"), fill d->relax and lead d's
 * message and err's with what was found. HGV_OK, or HGV_ERR_NOMEM. */
hgv_status hgv_entry_relax(const hgv_problem *p, const hgv_entry_options *o, const hgv_colloc_result *f,
                           hgv_entry_diagnosis *d, hgv_error *err);

/* The recheck rc failed (err already holds hgv_recheck_explain's sentence). */
void hgv_entry_diagnose_recheck(const hgv_problem *p, const hgv_recheck *rc, hgv_entry_diagnosis *d,
                                hgv_error *err);

#endif
