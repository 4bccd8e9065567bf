/* hgvopt — the heuristic guidance laws against the optimum (compare.c). */
#ifndef HGVOPT_COMPARE_H
#define HGVOPT_COMPARE_H

#include "hgvopt/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One point per law of laws.h (flown in 3-DOF from the problem's start,
 * stopping at its final altitude / speed), then the optimum. */
hgv_status hgv_compare_build(hgv_study *s, const hgv_problem *p, hgv_error *err);
/* OUT/table.csv and OUT/summary.json. */
hgv_status hgv_compare_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                             hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
