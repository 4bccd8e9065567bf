/* hgvopt — footprints: the reachable set of final positions, one optimum per
 * direction (footprint.c). */
#ifndef HGVOPT_FOOTPRINT_H
#define HGVOPT_FOOTPRINT_H

#include "hgvopt/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The reachable set of end points, by maximising cos(a) downrange +
 * sin(a) crossrange over `ndirections` directions a: over [0, pi] when
 * the problem is symmetric about the initial heading's great circle
 * (hgv_footprint_symmetric), the lower half then being the mirror image,
 * else over [0, 2 pi). One chain of `chain` points at a time (0: one chain). */
hgv_status hgv_footprint_build(hgv_study *s, const hgv_problem *p, int ndirections, int chain,
                               hgv_error *err);
/* 1 when the problem is its own mirror image across the initial great
 * circle: start on the equator heading east or west... (see footprint.c). */
int hgv_footprint_symmetric(const hgv_problem *p);
/* The closed polygon (downrange, crossrange [m]) of the converged points:
 * xy[2 k], xy[2 k + 1] for k < *n, last vertex = first; *mirrored = 1
 * when the lower half is the mirror image. Free *xy with hgv_footprint_polygon_free. */
hgv_status hgv_footprint_polygon(const hgv_study *s, const hgv_study_record *recs, double **xy, int *n,
                                 int *mirrored, hgv_error *err);
void hgv_footprint_polygon_free(double **xy);
/* OUT/table.csv (one row per direction), OUT/footprint.csv (the closed
 * polygon: downrange_km, crossrange_km) and OUT/summary.json. */
hgv_status hgv_footprint_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                               hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
