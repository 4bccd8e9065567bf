/* Footprints (footprint.h): the boundary assembly never crosses itself, a
 * point on the wrong side of the axis or at a local optimum is left out and
 * reported instead of mirrored into place, a failed direction leaves a
 * marked gap, fixed-downrange slices keep a non-convex stretch that support
 * directions cannot see, and on HGV-A1 (convex footprint) the two methods
 * give the same boundary points. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/footprint.h"
#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

#define DEG (M_PI / 180.0)
#define NDIR 19 /* 0, 10, ..., 180 deg */

/* ---- geometry the tests do themselves ------------------------------------------------- */

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int by_x(const void *a, const void *b)
{
    const double *p = a, *q = b;
    return p[0] < q[0] ? -1 : p[0] > q[0] ? 1 : (p[1] > q[1]) - (p[1] < q[1]);
}

/* Area of the convex hull of n points xy[2 n] (Andrew's monotone chain,
 * then the shoelace formula): independent of hgv_footprint_assemble. */
static double hull_area(const double *xy, int n)
{
    double *p = malloc(sizeof(double) * 2 * (size_t)n), *h = malloc(sizeof(double) * 4 * (size_t)(n + 1));
    assert_non_null(p), assert_non_null(h);
    memcpy(p, xy, sizeof(double) * 2 * (size_t)n);
    qsort(p, (size_t)n, 2 * sizeof(double), by_x);
    int k = 0;
    for (int i = 0; i < n; i++) { /* lower hull */
        while (k >= 2 && cross3(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
            k--;
        h[2 * k] = p[2 * i], h[2 * k + 1] = p[2 * i + 1], k++;
    }
    for (int i = n - 2, t = k + 1; i >= 0; i--) { /* upper hull */
        while (k >= t && cross3(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
            k--;
        h[2 * k] = p[2 * i], h[2 * k + 1] = p[2 * i + 1], k++;
    }
    double a = 0.0;
    for (int i = 0; i + 1 < k; i++)
        a += h[2 * i] * h[2 * i + 3] - h[2 * i + 2] * h[2 * i + 1];
    free(p), free(h);
    return 0.5 * fabs(a);
}

static double shoelace(const double *xy, int n) /* closed: last = first */
{
    double a = 0.0;
    for (int k = 0; k + 1 < n; k++)
        a += xy[2 * k] * xy[2 * k + 3] - xy[2 * k + 2] * xy[2 * k + 1];
    return 0.5 * fabs(a);
}

static int has_vertex(const hgv_footprint_shape *sh, double x, double y)
{
    for (int k = 0; k + 1 < sh->n; k++)
        if (sh->xy[2 * k] == x && sh->xy[2 * k + 1] == y) return 1;
    return 0;
}

/* A convex "footprint" like HGV-A1's (results/studies/hgv-a1-footprint):
 * an ellipse centred at 4500 km downrange, semi-axes 4200 and 3300 km,
 * cut at 316 km downrange, so that the least downrange is reached along a
 * vertical edge: its support point in direction 180 deg is not unique
 * (either end of the edge). P: 72 points of the ellipse beyond the cut
 * and the cut's two ends. */
#define NP_MAX 80
static int cut_ellipse(double *P)
{
    int n = 0;
    double xc = 4500e3, a = 4200e3, b = 3300e3, cut = 316e3, t0 = acos((cut - xc) / a);
    P[2 * n] = cut, P[2 * n + 1] = b * sin(t0), n++;
    P[2 * n] = cut, P[2 * n + 1] = -b * sin(t0), n++;
    for (int k = 0; k < 72; k++) {
        double t = 2.0 * M_PI * k / 72;
        if (xc + a * cos(t) > cut) P[2 * n] = xc + a * cos(t), P[2 * n + 1] = b * sin(t), n++;
    }
    return n;
}

/* Support points of P for the directions a_k = 10 k deg, k = 0 .. 18 (the
 * vertex farthest along (cos a, sin a); ties to the first of P, which puts
 * 180 deg at the upper end of the cut). */
static void support_points(const double *P, int np, hgv_footprint_point *pts)
{
    for (int k = 0; k < NDIR; k++) {
        double a = 10.0 * k * DEG, best = -INFINITY;
        pts[k] = (hgv_footprint_point){0, a, 0.0, 1, 0.0, 0.0};
        for (int j = 0; j < np; j++) {
            double v = cos(a) * P[2 * j] + sin(a) * P[2 * j + 1];
            if (v > best + 1e-6) best = v, pts[k].downrange = P[2 * j], pts[k].crossrange = P[2 * j + 1];
        }
    }
}

/* ---- the checker ----------------------------------------------------------------------- */

/* A square is simple; a bow tie (its last two vertices swapped) crosses at
 * its centre; a triangle is simple; a pentagram crosses itself 5 times. */
static void test_simple_detects_a_crossing(void **state)
{
    (void)state;
    const double square[] = {0, 0, 1, 0, 1, 1, 0, 1, 0, 0}, bow[] = {0, 0, 1, 0, 0, 1, 1, 1, 0, 0};
    const double tri[] = {0, 0, 2, 0, 1, 1, 0, 0};
    double star[12];
    for (int k = 0; k <= 5; k++)
        star[2 * k] = cos(2 * M_PI * (2 * k % 5) / 5), star[2 * k + 1] = sin(2 * M_PI * (2 * k % 5) / 5);
    assert_true(hgv_footprint_simple(square, 5));
    assert_false(hgv_footprint_simple(bow, 5));
    assert_true(hgv_footprint_simple(tri, 4));
    assert_false(hgv_footprint_simple(star, 6));
}

/* ---- directions -------------------------------------------------------------------------- */

/* The report's case: direction 180 deg lands at the lower end of the cut
 * (a legitimate optimum: both ends reach 316 km). The old assembly (the
 * points in order of direction, then their mirror images in reverse)
 * crosses itself there; the new one is simple, keeps both ends of the cut
 * as vertices, leaves nothing out, and encloses exactly the convex hull of
 * the support points and their mirror images (1e-12: rounding of sums of
 * ~1e13 m^2 terms). */
static void test_180_deg_on_the_far_side(void **state)
{
    (void)state;
    double P[2 * NP_MAX], old[2 * (2 * NDIR + 1)], all[4 * NDIR];
    hgv_footprint_point pts[NDIR];
    hgv_error err;
    support_points(P, cut_ellipse(P), pts);
    pts[18].crossrange = -fabs(pts[18].crossrange); /* the far end of the cut */
    assert_true(pts[18].crossrange < 0 && pts[18].downrange == 316e3);
    int n = 0;
    for (int k = 0; k < NDIR; k++)
        old[2 * n] = pts[k].downrange, old[2 * n + 1] = pts[k].crossrange, n++;
    for (int k = NDIR - 1; k >= 0; k--)
        if (pts[k].crossrange != 0.0) old[2 * n] = pts[k].downrange, old[2 * n + 1] = -pts[k].crossrange, n++;
    old[2 * n] = old[0], old[2 * n + 1] = old[1], n++;
    assert_false(hgv_footprint_simple(old, n)); /* what the report saw */

    hgv_footprint_shape sh;
    assert_int_equal(hgv_footprint_assemble(pts, NDIR, 1, &sh, &err), HGV_OK);
    assert_true(sh.simple);
    assert_true(hgv_footprint_simple(sh.xy, sh.n));
    assert_int_equal(sh.nfailed + sh.nexcluded, 0);
    for (int k = 0; k < NDIR; k++)
        assert_int_equal(sh.role[k], HGV_FOOTPRINT_VERTEX);
    assert_true(has_vertex(&sh, 316e3, pts[18].crossrange) && has_vertex(&sh, 316e3, -pts[18].crossrange));
    assert_true(sh.xy[0] == pts[0].downrange && sh.xy[1] == 0.0); /* starts at direction 0, as before */
    for (int k = 0; k < NDIR; k++) {
        all[4 * k] = all[4 * k + 2] = pts[k].downrange;
        all[4 * k + 1] = pts[k].crossrange, all[4 * k + 3] = -pts[k].crossrange;
    }
    double want = hull_area(all, 2 * NDIR);
    hgv_test_close("area", shoelace(sh.xy, sh.n), want, 1e-12, 0.0);
    hgv_footprint_shape_free(&sh);
}

/* A direction of 100 deg whose optimum is on the far side (cross-range
 * negated: its own mirror image reaches 2 sin(100 deg) |c| farther) is
 * WRONG_SIDE, and one of 60 deg pulled 30 % of the way to the centre (a
 * local optimum: its neighbours beat it in its own direction) is
 * DOMINATED: both left out, with their mirror images, the edges across
 * their directions gaps, the polygon simple and equal to the hull of the
 * rest. */
static void test_wrong_side_and_local_optimum_left_out(void **state)
{
    (void)state;
    double P[2 * NP_MAX], all[4 * NDIR];
    hgv_footprint_point pts[NDIR];
    hgv_error err;
    support_points(P, cut_ellipse(P), pts);
    pts[10].crossrange = -pts[10].crossrange;
    pts[6].downrange = 4500e3 + 0.7 * (pts[6].downrange - 4500e3), pts[6].crossrange *= 0.7;
    hgv_footprint_shape sh;
    assert_int_equal(hgv_footprint_assemble(pts, NDIR, 1, &sh, &err), HGV_OK);
    assert_int_equal(sh.role[10], HGV_FOOTPRINT_WRONG_SIDE);
    assert_int_equal(sh.role[6], HGV_FOOTPRINT_DOMINATED);
    assert_int_equal(sh.nexcluded, 2);
    assert_int_equal(sh.nfailed, 0);
    assert_int_equal(sh.nmarks, 0); /* marks are for points without an end point */
    for (int k = 0; k + 1 < sh.n; k++)
        assert_true(sh.source[k] != 10 && sh.source[k] != -11 && sh.source[k] != 6 && sh.source[k] != -7);
    int gaps = 0;
    for (int k = 0; k + 1 < sh.n; k++)
        gaps += sh.gap[k];
    assert_int_equal(gaps, 4); /* 60 and 100 deg, and their mirror images */
    assert_true(sh.simple);
    int m = 0;
    for (int k = 0; k < NDIR; k++) {
        if (k == 6 || k == 10) continue;
        all[4 * m] = all[4 * m + 2] = pts[k].downrange;
        all[4 * m + 1] = pts[k].crossrange, all[4 * m + 3] = -pts[k].crossrange, m++;
    }
    hgv_test_close("area", shoelace(sh.xy, sh.n), hull_area(all, 2 * m), 1e-12, 0.0);
    hgv_footprint_shape_free(&sh);
}

/* A direction that hit the iteration limit (40 deg): FAILED, counted, a gap
 * on the edge between the 30 and 50 deg vertices (and on its mirror
 * image), marked halfway along it (40 deg is halfway between), never
 * silently dropped. */
static void test_failed_direction_is_a_marked_gap(void **state)
{
    (void)state;
    double P[2 * NP_MAX];
    hgv_footprint_point pts[NDIR];
    hgv_error err;
    support_points(P, cut_ellipse(P), pts);
    pts[4].converged = 0;
    hgv_footprint_shape sh;
    assert_int_equal(hgv_footprint_assemble(pts, NDIR, 1, &sh, &err), HGV_OK);
    assert_int_equal(sh.role[4], HGV_FOOTPRINT_FAILED);
    assert_int_equal(sh.nfailed, 1);
    assert_int_equal(sh.nmarks, 1);
    assert_int_equal(sh.mark_point[0], 4);
    int gaps = 0, at = -1;
    for (int k = 0; k + 1 < sh.n; k++) {
        gaps += sh.gap[k];
        if (sh.gap[k] && sh.source[k] == 3) at = k;
    }
    assert_int_equal(gaps, 2);
    assert_true(at >= 0 && sh.source[at + 1] == 5);
    /* 1e-9 m: rounding of the midpoint of coordinates of ~1e6 m */
    hgv_test_close("mark x", sh.marks[0], 0.5 * (pts[3].downrange + pts[5].downrange), 0.0, 1e-9);
    hgv_test_close("mark y", sh.marks[1], 0.5 * (pts[3].crossrange + pts[5].crossrange), 0.0, 1e-9);
    assert_true(sh.simple);
    hgv_footprint_shape_free(&sh);
}

/* ---- slices --------------------------------------------------------------------------------- */

/* A set with a dent: at downranges 2 .. 9 (units of 1000 km) the largest
 * cross-range is 3, 3.5, 3.6, 1.5, 3.6, 3.5, 3, 2 (the dent at 5), the
 * ends at 1 (cross-range 0.8) and 10 (0). The slices keep the dent vertex;
 * the polygon encloses the trapezoid-rule integral of 2 c(d) over the
 * upper chain (1e-12); the support points of the same set in 19
 * directions never reach the dent (it lies inside the hull). */
static void test_slices_keep_a_nonconvex_stretch(void **state)
{
    (void)state;
    const double d[8] = {2, 3, 4, 5, 6, 7, 8, 9}, c[8] = {3, 3.5, 3.6, 1.5, 3.6, 3.5, 3, 2}, u = 1e6;
    hgv_footprint_point pts[10];
    hgv_error err;
    pts[0] = (hgv_footprint_point){0, 0.0, 0.0, 1, 10 * u, 0.0};
    pts[9] = (hgv_footprint_point){0, M_PI, 0.0, 1, 1 * u, 0.8 * u};
    for (int k = 0; k < 8; k++)
        pts[1 + k] = (hgv_footprint_point){1, 0.5 * M_PI, d[7 - k] * u, 1, d[7 - k] * u, c[7 - k] * u};
    hgv_footprint_shape sh;
    assert_int_equal(hgv_footprint_assemble(pts, 10, 1, &sh, &err), HGV_OK);
    assert_true(sh.slices && sh.simple);
    assert_int_equal(sh.nfailed + sh.nexcluded, 0);
    assert_true(has_vertex(&sh, 5 * u, 1.5 * u) && has_vertex(&sh, 5 * u, -1.5 * u));
    double xs[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, ys[10] = {0.8, 3, 3.5, 3.6, 1.5, 3.6, 3.5, 3, 2, 0},
           want = 0.0;
    for (int k = 0; k + 1 < 10; k++)
        want += (ys[k] + ys[k + 1]) * (xs[k + 1] - xs[k]) * u * u; /* 2 x the trapezoids */
    hgv_test_close("area", shoelace(sh.xy, sh.n), want, 1e-12, 0.0);
    hgv_footprint_shape_free(&sh);

    double P[40];
    int np = 0;
    for (int k = 0; k < 10; k++)
        P[2 * np] = xs[k] * u, P[2 * np + 1] = ys[k] * u, np++, P[2 * np] = xs[k] * u,
              P[2 * np + 1] = -ys[k] * u, np++;
    hgv_footprint_point dirs[NDIR];
    support_points(P, np, dirs);
    for (int k = 0; k < NDIR; k++)
        assert_false(dirs[k].downrange == 5 * u && fabs(dirs[k].crossrange) == 1.5 * u);
}

/* Not mirrored: the upper slice at downrange 5 lands below the lower chain
 * (-4 against the lower chain's -3 there, whose own slice at 5 failed):
 * CROSSING, left out; the failed lower slice is a gap marked at its
 * downrange on the lower chain; the polygon simple. */
static void test_slice_crossing_left_out(void **state)
{
    (void)state;
    const double u = 1e6;
    hgv_footprint_point pts[2 + 2 * 5];
    hgv_error err;
    int n = 0;
    pts[n++] = (hgv_footprint_point){0, 0.0, 0.0, 1, 9 * u, 0.0};
    pts[n++] = (hgv_footprint_point){0, M_PI, 0.0, 1, 1 * u, 0.0};
    for (int k = 3; k <= 7; k++) {
        pts[n++] = (hgv_footprint_point){1, 0.5 * M_PI, k * u, 1, k * u, (k == 5 ? -4 : 3) * u};
        pts[n++] = (hgv_footprint_point){1, -0.5 * M_PI, k * u, k != 5, k * u, -3 * u};
    }
    hgv_footprint_shape sh;
    assert_int_equal(hgv_footprint_assemble(pts, n, 0, &sh, &err), HGV_OK);
    int up5 = 2 + 2 * 2, low5 = up5 + 1;
    assert_int_equal(sh.role[up5], HGV_FOOTPRINT_CROSSING);
    assert_int_equal(sh.role[low5], HGV_FOOTPRINT_FAILED);
    assert_int_equal(sh.nexcluded, 1);
    assert_int_equal(sh.nmarks, 1);
    hgv_test_close("mark x", sh.marks[0], 5 * u, 0.0, 1e-9);
    hgv_test_close("mark y", sh.marks[1], -3 * u, 0.0, 1e-9);
    assert_true(sh.slices && sh.simple);
    assert_int_equal(sh.n, 2 + 4 + 4 + 1); /* both ends, 4 + 4 slices, closed */
    hgv_footprint_shape_free(&sh);
}

/* ---- the two methods on HGV-A1 ---------------------------------------------------------------- */

static void run(const hgv_study *s, const hgv_problem *p, hgv_study *t, hgv_study_record **recs)
{
    char dir[64] = "/tmp/hgv_test_footprint_XXXXXX", cmd[128];
    hgv_study_run_options o;
    hgv_study_stats st;
    hgv_error err;
    int missing;
    assert_non_null(mkdtemp(dir));
    hgv_study_run_options_default(&o);
    assert_int_equal(hgv_study_run(s, p, dir, &o, &st, &err), HGV_OK);
    const char *dirs[1] = {dir};
    assert_int_equal(hgv_study_load(dirs, 1, t, recs, &missing, &err), HGV_OK);
    assert_int_equal(missing, 0);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* Keep-out zones in a footprint: hgv-a1-keep-out.ini's zone b lies north of
 * the initial great circle, so the problem is not its own mirror image (all
 * four directions of 0 .. 360 deg are solved), as it is once b moves onto
 * the equator with pass = auto, and is not again with b's side held. Every
 * direction's optimum keeps the zones' 1 km margin at its collocation
 * points (the constraint is exact there at Ipopt's tol 1e-8 on the
 * constraint scaled by 1 - cos(radius / R) ~ 1e-3: 1e-5 m of slack; 1 mm
 * asserted), on N = 20 without the recheck. */
static void test_zones_hold_in_a_footprint(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-keep-out.ini");
    hgv_error err;
    hgv_study s, t;
    hgv_study_record *rec;
    assert_false(hgv_footprint_symmetric(p));
    double lat = p->zones[1].latitude;
    p->zones[1].latitude = 0.0;
    assert_true(hgv_footprint_symmetric(p));
    p->zones[1].pass = HGV_PASS_LEFT;
    assert_false(hgv_footprint_symmetric(p));
    p->zones[1].pass = HGV_PASS_AUTO;
    p->zones[1].latitude = lat;
    assert_int_equal(hgv_footprint_build(&s, p, 4, 0, &err), HGV_OK);
    assert_int_equal(s.npoints, 4);
    s.intervals = 20, s.recheck = 0;
    run(&s, p, &t, &rec);
    for (int i = 0; i < t.npoints; i++) {
        assert_int_equal(rec[i].status, HGV_OK);
        assert_true(isfinite(rec[i].zone_clearance));
        assert_true(rec[i].zone_clearance >= p->zones[0].margin - 1e-3);
    }
    hgv_study_records_free(&rec);
    hgv_study_free(&s), hgv_study_free(&t);
    free(p);
}

/* HGV-A1's footprint is convex, so for a direction a in (0, pi) its
 * support point is the upper boundary point at its own downrange: the
 * slice held at the downrange of the 45, 90 and 135 deg optima must find
 * their cross-range. Both are Ipopt optima (tol 1e-8 on the scaled
 * problem) of two NLPs with that optimum, on the same N = 20 mesh
 * (observed: 3e-9 relative): 1e-6 relative. Each solve also converges
 * and the slice holds its downrange (1e-6 relative, the constraint's
 * tolerance at Ipopt's tol). */
static void test_slices_agree_with_directions(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_error err;
    hgv_study s, t, u, v;
    hgv_study_record *rd, *rs;
    assert_int_equal(hgv_footprint_build(&s, p, 5, 0, &err), HGV_OK);
    s.intervals = 20, s.recheck = 0;
    run(&s, p, &t, &rd);
    double d[3];
    for (int k = 0; k < 3; k++) {
        assert_int_equal(rd[1 + k].status, HGV_OK);
        d[k] = rd[1 + k].downrange;
    }
    assert_int_equal(hgv_footprint_build_slices(&u, p, d, 3, 0, &err), HGV_OK);
    u.intervals = 20, u.recheck = 0;
    assert_int_equal(u.npoints, 5); /* symmetric: direction 0, 3 slices, direction 180 */
    run(&u, p, &v, &rs);
    for (int i = 0; i < v.npoints; i++) {
        assert_int_equal(rs[i].status, HGV_OK);
        if (v.points[i].action != HGV_STUDY_SLICE) continue;
        int k = 0;
        while (d[k] != v.points[i].downrange)
            k++;
        hgv_test_close("slice downrange", rs[i].downrange, d[k], 1e-6, 0.0);
        hgv_test_close("slice cross-range", rs[i].crossrange, rd[1 + k].crossrange, 1e-6, 0.0);
    }
    hgv_test_close("direction 0 in both", rs[0].downrange, rd[0].downrange, 1e-6, 0.0);
    hgv_footprint_shape a, b;
    assert_int_equal(hgv_footprint_shape_of(&t, rd, &a, &err), HGV_OK);
    assert_int_equal(hgv_footprint_shape_of(&v, rs, &b, &err), HGV_OK);
    assert_true(a.simple && b.simple && b.slices && !a.slices);
    assert_int_equal(a.nfailed + a.nexcluded + b.nfailed + b.nexcluded, 0);
    hgv_footprint_shape_free(&a), hgv_footprint_shape_free(&b);
    hgv_study_records_free(&rd), hgv_study_records_free(&rs);
    hgv_study_free(&s), hgv_study_free(&t), hgv_study_free(&u), hgv_study_free(&v);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_simple_detects_a_crossing),
        cmocka_unit_test(test_180_deg_on_the_far_side),
        cmocka_unit_test(test_wrong_side_and_local_optimum_left_out),
        cmocka_unit_test(test_failed_direction_is_a_marked_gap),
        cmocka_unit_test(test_slices_keep_a_nonconvex_stretch),
        cmocka_unit_test(test_slice_crossing_left_out),
        cmocka_unit_test(test_slices_agree_with_directions),
        cmocka_unit_test(test_zones_hold_in_a_footprint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
