/* Private to the entry layer: waypoints and phases (entry_phases.c). */
#ifndef HGV_ENTRY_PHASES_H
#define HGV_ENTRY_PHASES_H

#include "hgvopt/entry.h"
#include "entry/track_frame.h"

/* Re-flown miss allowance [m] beyond capture_radius (1 + recheck_path_tolerance):
 * the RK4 track and the collocation polynomial differ by tens of metres
 * over a leg of thousands of km (problems/README.md, "Waypoints"). */
#define HGV_WAYPOINT_ALLOWANCE 100.0

/* The legs of p as phases (colloc.h "Phases") from the one-phase OCP base
 * of hgv_entry_setup: e's legs filled, *c created. */
hgv_status hgv_entry_create_legs(const hgv_problem *p, int intervals, hgv_method method, hgv_entry *e,
                                 hgv_ocp *base, hgv_colloc **c, hgv_error *err);
/* First guess: piecewise great-circle legs through the waypoints. */
hgv_status hgv_entry_guess_legs(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c, hgv_error *err);
/* Misses of s at its leg ends and, re-flying it with RK4, closest approaches;
 * HGV_ERR_RECHECK (diagnosis filled) when a re-flown miss is too large. */
hgv_status hgv_entry_waypoint_recheck(const hgv_problem *p, hgv_entry_solution *s, int fly, hgv_error *err);
/* Bends rows x[0 .. n) (stride nx) of leg `leg` (-1: the whole track) around
 * the zones whose frame is that leg, as hgv_entry_guess_track does (entry.h);
 * row 0 stays, and so does row n - 1 when s_end (its along-track angle) is
 * finite. The headings are left to hgv_entry_guess_headings. */
void hgv_entry_guess_bend(const hgv_problem *p, int leg, double s_end, int n, double *x, int nx);
/* Headings of rows 1 .. n - 1 along the track (central differences). */
void hgv_entry_guess_headings(int n, double *x, int nx);
/* entry_guess.c's lift control of the straight-line guess. */
double hgv_entry_guess_lift(const hgv_problem *p);

#endif
