/* Private to the problem-file layer: [waypoint NAME] and [phase NAME]
 * sections (problem_waypoints.c), called by the reader (problem_read.c). */
#ifndef HGV_PROBLEM_WAYPOINTS_H
#define HGV_PROBLEM_WAYPOINTS_H

#include "hgvopt/problem.h"
#include "problem/units.h"

/* Section kinds: 0 none, else the open section's. */
enum { WP_NONE, WP_WAYPOINT, WP_PHASE };

/* When header text is "waypoint NAME" or "phase NAME": opens it in p,
 * *kind = WP_WAYPOINT / WP_PHASE, returns 1 (*st the status: HGV_ERR_INPUT
 * for a bad or duplicate name, too many). Else 0. */
int hgv_problem_wp_header(hgv_problem *p, const char *text, int line, const char *file, int *kind,
                          hgv_status *st, hgv_error *err);
/* key = value in the open section of kind (the last waypoint / phase). */
hgv_status hgv_problem_wp_key(hgv_problem *p, int kind, const char *key, const char *value, int line,
                              const char *file, hgv_error *err);
/* End of the open section: required keys, cross-checks. */
hgv_status hgv_problem_wp_close(hgv_problem *p, int kind, const char *file, hgv_error *err);
/* A numeric key "waypoint.NAME.key" or "phase.NAME.key" of a problem
 * (every key but a phase's intervals): where its value lives and what it is. */
typedef struct {
    double *slot;
    hgv_dim dim;
    int kind, key, index; /* WP_WAYPOINT / WP_PHASE, the key's number, the section's */
} hgv_wp_number;
/* Finds key in p into *w; 0 when key is not one. */
int hgv_problem_wp_number(const hgv_problem *p, const char *key, hgv_wp_number *w);
/* Why v does not do for w (NULL: it does). */
const char *hgv_problem_wp_number_check(const hgv_problem *p, const hgv_wp_number *w, double v);
/* After the whole file: phases against waypoints, [solve] present. */
hgv_status hgv_problem_wp_finish(hgv_problem *p, const char *file, hgv_error *err);

#endif
