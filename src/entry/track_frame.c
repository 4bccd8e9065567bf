/* Great-circle geometry of the ground track (track_frame.h). */
#include "entry/track_frame.h"

#include <math.h>

void hgv_track_unit_vector(double lat, double lon, double v[3])
{
    v[0] = cos(lat) * cos(lon);
    v[1] = cos(lat) * sin(lon);
    v[2] = sin(lat);
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

double hgv_track_angle(const double a[3], const double b[3])
{
    double c[3];
    cross3(a, b, c);
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

double hgv_track_segment_angle(const double a[3], const double b[3], const double w[3], double *frac)
{
    double d[3], dd = 0.0, wd = 0.0;
    for (int i = 0; i < 3; i++)
        d[i] = b[i] - a[i], dd += d[i] * d[i], wd += (w[i] - a[i]) * d[i];
    double s = dd > 0.0 ? fmin(fmax(wd / dd, 0.0), 1.0) : 0.0, q[3];
    for (int i = 0; i < 3; i++)
        q[i] = a[i] + s * d[i];
    *frac = s;
    return hgv_track_angle(q, w);
}

void hgv_track_frame(double theta, double phi, double psi, hgv_zone_frame *f)
{
    double east[3] = {-sin(theta), cos(theta), 0.0};
    double north[3] = {-sin(phi) * cos(theta), -sin(phi) * sin(theta), cos(phi)};
    hgv_track_unit_vector(phi, theta, f->p0);
    for (int i = 0; i < 3; i++)
        f->e0[i] = cos(psi) * east[i] + sin(psi) * north[i];
    cross3(f->p0, f->e0, f->n0);
    f->leg = -1;
}

void hgv_track_leg_points(const hgv_problem *p, double pts[][3], double *len)
{
    int W = p->nwaypoints, K = hgv_problem_nlegs(p);
    hgv_track_unit_vector(p->x0[HGV_X_PHI], p->x0[HGV_X_THETA], pts[0]);
    for (int k = 0; k < W; k++)
        hgv_track_unit_vector(p->waypoints[k].latitude, p->waypoints[k].longitude, pts[k + 1]);
    const hgv_bound *la = &p->xf[HGV_X_PHI], *lo = &p->xf[HGV_X_THETA];
    double total = 0.0;
    for (int k = 0; k < W; k++)
        total += len[k] = hgv_track_angle(pts[k], pts[k + 1]);
    if (W < K - 1 || !(la->lo == la->hi && lo->lo == lo->hi)) { /* extra legs / free end: continue on */
        double mean = W ? total / W : 0.5 * (p->x0[HGV_X_V]) * p->time_guess / p->model.planet.radius / K;
        for (int k = W; k < K; k++) {
            const double *a = pts[k];
            double d[3]; /* direction: along the previous leg, or the initial heading */
            if (k > 0) {
                const double *b = pts[k - 1];
                double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
                for (int i = 0; i < 3; i++)
                    d[i] = a[i] * dot - b[i];
            } else {
                hgv_zone_frame f;
                hgv_track_frame(p->x0[HGV_X_THETA], p->x0[HGV_X_PHI], p->x0[HGV_X_PSI], &f);
                for (int i = 0; i < 3; i++)
                    d[i] = f.e0[i];
            }
            double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int i = 0; i < 3; i++)
                pts[k + 1][i] = cos(mean) * a[i] + sin(mean) * d[i] / (n > 0.0 ? n : 1.0);
            len[k] = mean;
        }
    } else {
        hgv_track_unit_vector(la->lo, lo->lo, pts[K]);
        len[K - 1] = hgv_track_angle(pts[K - 1], pts[K]);
    }
}

void hgv_entry_zone_frame(const hgv_problem *p, int z, hgv_zone_frame *f)
{
    if (p->nwaypoints == 0) {
        hgv_track_frame(p->x0[HGV_X_THETA], p->x0[HGV_X_PHI], p->x0[HGV_X_PSI], f);
        return;
    }
    double pts[HGV_MAX_PHASES + 1][3], len[HGV_MAX_PHASES], w[3], best = INFINITY, fr;
    int K = hgv_problem_nlegs(p);
    hgv_track_leg_points(p, pts, len);
    hgv_track_unit_vector(p->zones[z].latitude, p->zones[z].longitude, w);
    f->leg = 0;
    for (int k = 0; k < K; k++) {
        double a = hgv_track_segment_angle(pts[k], pts[k + 1], w, &fr);
        if (a < best) best = a, f->leg = k;
    }
    const double *a = pts[f->leg], *b = pts[f->leg + 1];
    double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], n = 0.0;
    for (int i = 0; i < 3; i++)
        f->p0[i] = a[i], f->e0[i] = b[i] - ab * a[i], n += f->e0[i] * f->e0[i];
    for (int i = 0; i < 3; i++)
        f->e0[i] /= n > 0.0 ? sqrt(n) : 1.0;
    cross3(f->p0, f->e0, f->n0);
}

void hgv_zone_frame_coords(const hgv_zone_frame *f, double theta, double phi, double *s, double *c)
{
    double q[3], along = 0.0, radial = 0.0, normal = 0.0;
    hgv_track_unit_vector(phi, theta, q);
    for (int i = 0; i < 3; i++)
        along += q[i] * f->e0[i], radial += q[i] * f->p0[i], normal += q[i] * f->n0[i];
    *s = atan2(along, radial);
    *c = asin(fmin(fmax(normal, -1.0), 1.0));
}

void hgv_zone_frame_point(const hgv_zone_frame *f, double s, double c, double theta_ref, double *theta,
                          double *phi)
{
    double q[3];
    for (int i = 0; i < 3; i++)
        q[i] = cos(c) * (cos(s) * f->p0[i] + sin(s) * f->e0[i]) + sin(c) * f->n0[i];
    *phi = asin(fmin(fmax(q[2], -1.0), 1.0));
    *theta = atan2(q[1], q[0]);
    while (*theta - theta_ref > M_PI)
        *theta -= 2.0 * M_PI;
    while (*theta - theta_ref < -M_PI)
        *theta += 2.0 * M_PI;
}
