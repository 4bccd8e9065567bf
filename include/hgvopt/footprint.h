/* hgvopt — footprints: the reachable set of final positions, by support
 * directions or by fixed-downrange slices, and its boundary polygon
 * (footprint.c). */
#ifndef HGVOPT_FOOTPRINT_H
#define HGVOPT_FOOTPRINT_H

#include "hgvopt/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Directions: the reachable set of end points, by maximising cos(a)
 * downrange + sin(a) crossrange over `ndirections` directions a: over
 * [0, pi] when the problem is symmetric about the initial heading's great
 * circle (hgv_footprint_symmetric), the lower half then being the mirror
 * image, else over [0, 2 pi). One chain of `chain` points at a time (0:
 * one chain). The polygon is inscribed in the convex hull of the set. */
hgv_status hgv_footprint_build(hgv_study *s, const hgv_problem *p, int ndirections, int chain,
                               hgv_error *err);
/* Slices: for each of the nslices downranges d[k] [m] (distinct, each
 * > 0 m), the largest cross-range reachable with the final downrange held
 * at d[k] (and the smallest, unless the problem is symmetric: then the
 * mirror image), plus the two directions 0 and pi that give the ends of
 * the set (the largest and smallest downrange). Each line of constant
 * downrange that cuts the set in one interval gives two exact boundary
 * points, so a non-convex stretch of the boundary is found, which the
 * directions' convex hull cannot show. Slices outside the reachable
 * downranges come back infeasible. Chains as for directions, the slices in
 * order of decreasing downrange after direction 0. */
hgv_status hgv_footprint_build_slices(hgv_study *s, const hgv_problem *p, const double *d, int nslices,
                                      int chain, hgv_error *err);
/* 1 when the problem is its own mirror image across the initial great
 * circle: start on the equator heading east or west... (see footprint.c). */
int hgv_footprint_symmetric(const hgv_problem *p);

/* ---- the boundary polygon ------------------------------------------------------------ */

/* What a study point is to the polygon. */
typedef enum {
    HGV_FOOTPRINT_VERTEX,     /* an end point on the polygon */
    HGV_FOOTPRINT_FAILED,     /* no converged solution (the status says why): a gap in the boundary */
    HGV_FOOTPRINT_DOMINATED,  /* converged, but another end point reaches farther in its own direction
                                 (or at its own downrange): a local optimum, left out */
    HGV_FOOTPRINT_WRONG_SIDE, /* symmetric problem: converged on the far side of the axis, where its own
                                 mirror image reaches farther: left out, never mirrored into place */
    HGV_FOOTPRINT_CROSSING    /* slices: its chain would cross the other one there: left out */
} hgv_footprint_role;

/* "vertex", "failed", "dominated", "wrong-side", "crossing". */
const char *hgv_footprint_role_name(hgv_footprint_role r);

/* One point as the assembly sees it. */
typedef struct {
    int slice;                    /* 1: a fixed-downrange slice; 0: a direction */
    double direction;             /* a [rad]: maximises cos(a) downrange + sin(a) crossrange */
    double slice_downrange;       /* [m], slices only */
    int converged;                /* 0: no end point (downrange, crossrange unused) */
    double downrange, crossrange; /* the end point [m] */
} hgv_footprint_point;

/* The polygon and what each point is to it. Relative tolerances of the
 * assembly (of the set's size, the diagonal of its end points' bounding
 * box): HGV_FOOTPRINT_REACH_REL for "reaches farther" (Ipopt's optima of
 * neighbouring directions differ by ~1e-8 of it; a local optimum by far
 * more), HGV_FOOTPRINT_AXIS_REL for "on the axis" (one vertex, not two). */
#define HGV_FOOTPRINT_REACH_REL 1e-4
#define HGV_FOOTPRINT_AXIS_REL 1e-9
typedef struct {
    int npoints;
    hgv_footprint_role *role; /* [npoints] */
    int nfailed, nexcluded;   /* points FAILED; DOMINATED, WRONG_SIDE or CROSSING */
    int mirrored;             /* 1: the mirror image of every vertex is a vertex (symmetric problem) */
    int slices;               /* 1: assembled as two chains monotone in downrange; 0: by angle */
    int n;                    /* vertices of the closed polygon, the last = the first (0: none) */
    double *xy;               /* [2 n]: downrange, crossrange [m] */
    int *source;              /* [n]: the point of vertex k, or -1 - i for the mirror image of point i */
    int *gap;                 /* [n]: 1 when the edge from vertex k to k + 1 spans a failed or left-out
                                 point (the boundary there is a guess) */
    int nmarks;               /* failed and left-out points, drawn where the boundary misses them: */
    double *marks;            /* [2 nmarks] on the gap edge that spans it, else at the nearest vertex */
    int *mark_point;          /* [nmarks] which point */
    int simple;               /* 1: no two edges cross (hgv_footprint_simple; by construction) */
} hgv_footprint_shape;

/* Assemble the boundary of npoints points so that it can never cross
 * itself. Directions: the vertices are the converged points that no other
 * end point (or mirror image, when mirrored) beats in their own direction,
 * with their mirror images when mirrored, in order of angle about their
 * mean (a point inside their convex hull: a polygon in angular order about
 * such a point is simple). Slices: an upper chain (direction pi's end, the
 * slices that maximise cross-range by increasing downrange, direction 0's
 * end) and a lower one (the minimising slices, or the upper chain's mirror
 * image), each monotone in downrange; a vertex of one chain on the wrong
 * side of the other is left out (CROSSING) until none is. When mirrored, a
 * point whose own mirror image beats it is WRONG_SIDE. out is owned by the
 * caller (hgv_footprint_shape_free). */
hgv_status hgv_footprint_assemble(const hgv_footprint_point *pts, int npoints, int mirrored,
                                  hgv_footprint_shape *out, hgv_error *err);
/* The same from a footprint study and its records (converged: status ok or
 * recheck-failed, with a finite end point). */
hgv_status hgv_footprint_shape_of(const hgv_study *s, const hgv_study_record *recs, hgv_footprint_shape *out,
                                  hgv_error *err);
void hgv_footprint_shape_free(hgv_footprint_shape *sh);

/* 1 when no two edges of the closed polygon xy[n] (last vertex = first)
 * cross: no two edges that do not share a vertex meet at a point interior
 * to both (orientation test, exact in the signs of the cross products). */
int hgv_footprint_simple(const double *xy, int n);

/* The closed polygon (downrange, crossrange [m]) of hgv_footprint_shape_of:
 * xy[2 k], xy[2 k + 1] for k < *n, last vertex = first; *mirrored = 1
 * when the lower half is the mirror image. Free *xy with hgv_footprint_polygon_free. */
hgv_status hgv_footprint_polygon(const hgv_study *s, const hgv_study_record *recs, double **xy, int *n,
                                 int *mirrored, hgv_error *err);
void hgv_footprint_polygon_free(double **xy);
/* OUT/table.csv (one row per point: its status and its role in the
 * polygon), OUT/footprint.csv (the closed polygon: downrange_km,
 * crossrange_km) and OUT/summary.json (how many points failed or were left
 * out, which, the polygon). */
hgv_status hgv_footprint_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                               hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
