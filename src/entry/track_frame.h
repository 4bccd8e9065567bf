/* Private to the entry layer: great-circle geometry of the ground track
 * (track_frame.c): unit vectors of positions, the legs' end points, and
 * the frames the zones' sides are judged in. Needs only the problem. */
#ifndef HGV_ENTRY_TRACK_FRAME_H
#define HGV_ENTRY_TRACK_FRAME_H

#include "hgvopt/problem.h"

/* Earth-centred unit vector of latitude lat, longitude lon [rad]. */
void hgv_track_unit_vector(double lat, double lon, double v[3]);
/* Central angle [rad] between unit vectors a and b. */
double hgv_track_angle(const double a[3], const double b[3]);
/* Closest approach to unit vector w of the segment a..b (unit vectors),
 * as a central angle, and the fraction along it. */
double hgv_track_segment_angle(const double a[3], const double b[3], const double w[3], double *frac);
/* Leg end points: the start, the waypoints, the final point ([final]
 * latitude / longitude when both fixed, else one more mean leg length on
 * along the last leg's great circle, or the initial heading's).
 * pts[nlegs + 1][3], len[nlegs] their central angles. */
void hgv_track_leg_points(const hgv_problem *p, double pts[][3], double *len);

/* A great circle: through p0 along e0, left towards n0 = p0 x e0. */
typedef struct {
    double p0[3], e0[3], n0[3];
    int leg; /* the leg it follows, -1: the initial heading's (the whole track) */
} hgv_zone_frame;
/* The great circle through (theta, phi) with heading psi (from east
 * towards north) [rad]; leg -1. */
void hgv_track_frame(double theta, double phi, double psi, hgv_zone_frame *f);
/* The frame zone z's sides are judged in: without waypoints the initial
 * point and heading's; with them, the leg that passes nearest the zone's
 * centre, from its start towards its end (leg k). */
void hgv_entry_zone_frame(const hgv_problem *p, int z, hgv_zone_frame *f);
/* Along- and cross-track angles [rad] of (theta, phi) in f, and back (the
 * longitude continued from theta_ref). */
void hgv_zone_frame_coords(const hgv_zone_frame *f, double theta, double phi, double *s, double *c);
void hgv_zone_frame_point(const hgv_zone_frame *f, double s, double c, double theta_ref, double *theta,
                          double *phi);

#endif
