/* Footprints (footprint.h): the boundary of the set of end points a vehicle
 * can reach under its path limits and final conditions.
 *
 * Directions (support function): for each direction a, maximise
 *     cos(a) downrange + sin(a) crossrange
 * over the problem's controls (entry.h, has_direction). Each optimum is the
 * reachable end point farthest along the unit vector (cos a, sin a); the
 * polygon through them is inscribed in the convex hull of the reachable set
 * and converges to its boundary as the directions get denser. A non-convex
 * stretch of the boundary is not seen (it lies inside the hull).
 *
 * Slices: for each downrange d of a list, maximise (and minimise) the
 * cross-range with the final downrange held at d (entry.h, has_downrange:
 * an end-point constraint), plus directions 0 and pi for the two ends.
 * Where a line of constant downrange cuts the set in one interval, its two
 * ends are boundary points whether the boundary is convex there or not.
 *
 * Symmetry: when the problem is its own mirror image across the initial
 * heading's great circle (start on the equator heading due east, bank
 * bounds -b .. b, latitude and heading bounds symmetric about 0, zones
 * and waypoints on the equator, the zones passed auto), the
 * optimum for -a is the mirror image of the one for a: only a in [0, pi]
 * (only the maximising slices) is solved and the lower half of the polygon
 * is the upper half mirrored (crossrange -> -crossrange).
 *
 * Assembly (hgv_footprint_assemble): a boundary that cannot cross itself,
 * whatever the solver returned. A point another end point beats in its own
 * direction is a local optimum and is left out, reported, never mirrored
 * into place (a direction of 180 deg that lands at negative cross-range is
 * a legitimate optimum: it and its mirror image are both vertices, placed
 * by angle). Failed points leave gaps, drawn dashed. */
#include "base/alloc.h"
#include "study/study_impl.h"
#include "hgvopt/footprint.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)

/* ---- building -------------------------------------------------------------------------- */

static int symmetric_bound(hgv_bound b)
{
    return b.lo == -b.hi; /* also -inf .. inf */
}

int hgv_footprint_symmetric(const hgv_problem *p)
{
    /* zones and waypoints on the equator mirror onto themselves (a zone's auto sides onto each other) */
    for (int z = 0; z < p->nzones; z++)
        if (p->zones[z].latitude != 0.0 || p->zones[z].pass != HGV_PASS_AUTO) return 0;
    for (int w = 0; w < p->nwaypoints; w++)
        if (p->waypoints[w].latitude != 0.0) return 0;
    return p->x0[HGV_X_PHI] == 0.0 && p->x0[HGV_X_PSI] == 0.0 && p->bank_min == -p->bank_max &&
           symmetric_bound(p->xf[HGV_X_PHI]) && symmetric_bound(p->xpath[HGV_X_PHI]) &&
           symmetric_bound(p->xf[HGV_X_PSI]) && symmetric_bound(p->xpath[HGV_X_PSI]);
}

/* The study's meta object: as before for directions (its text enters the
 * study hash, so earlier footprint directories stay valid); slices add
 * their method and downranges. */
static hgv_status set_meta(hgv_study *s, const hgv_problem *p, int n, int sym, int chain, const double *d,
                           int nslices, hgv_error *err)
{
    json_t *m = json_pack("{s:s, s:i, s:b, s:i}", "problem", p->name, "directions", n, "symmetric", sym,
                          "chain", chain);
    if (m && d) {
        json_t *a = json_array();
        for (int k = 0; k < nslices; k++)
            json_array_append_new(a, json_real(d[k]));
        json_object_set_new(m, "method", json_string("slices"));
        json_object_set_new(m, "slices_m", a);
    }
    char *text = m ? json_dumps(m, JSON_COMPACT) : NULL;
    json_decref(m);
    hgv_status st = text ? hgv_study_set_meta(s, text, err)
                         : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_footprint_build", "no memory");
    free(text);
    return st;
}

static hgv_status add_point(hgv_study *s, hgv_study_action action, double a, double d, int chain_start,
                            hgv_error *err)
{
    hgv_study_point pt;
    hgv_study_point_init(&pt);
    pt.action = action;
    pt.direction = a;
    pt.downrange = d;
    pt.chain_start = chain_start;
    if (action == HGV_STUDY_SLICE)
        snprintf(pt.label, sizeof pt.label, "%s cross-range at %.6g km", sin(a) > 0 ? "max" : "min", d / 1e3);
    else
        snprintf(pt.label, sizeof pt.label, "%.4g deg", a * DEG);
    return hgv_study_add(s, &pt, err);
}

hgv_status hgv_footprint_build(hgv_study *s, const hgv_problem *p, int ndirections, int chain, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    int sym = hgv_footprint_symmetric(p);
    if (ndirections < (sym ? 3 : 4) || ndirections > 100000)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                             "a footprint needs %d .. 100000 directions, got %d", sym ? 3 : 4, ndirections);
    hgv_status st = hgv_study_init(s, "footprint", p, err);
    s->warm_multipliers = 1; /* chains: the neighbour's multipliers too (study.h) */
    s->infer = HGV_STUDY_INFER_OPTIMUM;
    for (int k = 0; k < ndirections && st == HGV_OK; k++) {
        /* symmetric: 0 .. pi inclusive; else 0 .. 2 pi exclusive */
        double a =
            sym ? (k == ndirections - 1 ? M_PI : M_PI * k / (ndirections - 1)) : 2.0 * M_PI * k / ndirections;
        st = add_point(s, HGV_STUDY_DIRECTION, a, 0.0, chain > 0 ? k % chain == 0 : k == 0, err);
    }
    if (st == HGV_OK) st = set_meta(s, p, ndirections, sym, chain, NULL, 0, err);
    if (st) hgv_study_free(s);
    return st;
}

static int descending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

hgv_status hgv_footprint_build_slices(hgv_study *s, const hgv_problem *p, const double *d, int nslices,
                                      int chain, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    if (nslices < 1 || nslices > 100000)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "a footprint needs 1 .. 100000 slices, got %d",
                             nslices);
    double *v = hgv_malloc(sizeof *v * (size_t)nslices);
    if (!v) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    memcpy(v, d, sizeof *v * (size_t)nslices);
    qsort(v, (size_t)nslices, sizeof *v, descending); /* warm starts walk in from direction 0 */
    hgv_status st = HGV_OK;
    for (int k = 0; k < nslices && st == HGV_OK; k++)
        if (!(isfinite(v[k]) && v[k] > 0.0) || (k > 0 && v[k] == v[k - 1]))
            st = hgv_error_set(err, HGV_ERR_INPUT, __func__,
                               "slice downranges must be distinct and > 0 m, got %.17g m", v[k]);
    int sym = hgv_footprint_symmetric(p);
    if (st == HGV_OK) st = hgv_study_init(s, "footprint", p, err);
    s->warm_multipliers = 1;
    s->infer = HGV_STUDY_INFER_OPTIMUM;
    /* upper chain: direction 0, the maximising slices, direction pi; then the minimising ones */
    int k = 0;
#define START(k) (chain > 0 ? (k) % chain == 0 : (k) == 0)
    if (st == HGV_OK) st = add_point(s, HGV_STUDY_DIRECTION, 0.0, 0.0, START(k), err), k++;
    for (int j = 0; j < nslices && st == HGV_OK; j++, k++)
        st = add_point(s, HGV_STUDY_SLICE, 0.5 * M_PI, v[j], START(k), err);
    if (st == HGV_OK) st = add_point(s, HGV_STUDY_DIRECTION, M_PI, 0.0, START(k), err), k++;
    for (int j = 0; !sym && j < nslices && st == HGV_OK; j++)
        st = add_point(s, HGV_STUDY_SLICE, -0.5 * M_PI, v[j], START(j), err);
#undef START
    if (st == HGV_OK) st = set_meta(s, p, 2, sym, chain, v, nslices, err);
    hgv_free(v);
    if (st && s->points) hgv_study_free(s);
    return st;
}

/* ---- assembly ----------------------------------------------------------------------------- */

const char *hgv_footprint_role_name(hgv_footprint_role r)
{
    static const char *const name[] = {"vertex", "failed", "dominated", "wrong-side", "crossing"};
    return (unsigned)r < sizeof name / sizeof name[0] ? name[r] : "?";
}

/* A vertex being assembled: position, source point (-1 - i: mirror image),
 * the direction it answers [rad] and its chains (bits: 1 upper, 2 lower). */
typedef struct {
    double x, y;
    int src;
    double dir;
    int chain;
    double key; /* sort key */
} vtx;

static double reach(double a, double x, double y)
{
    return cos(a) * x + sin(a) * y;
}

static int excluded(hgv_footprint_role r)
{
    return r != HGV_FOOTPRINT_VERTEX && r != HGV_FOOTPRINT_FAILED;
}

/* Size of the set: the diagonal of its end points' bounding box (mirror
 * images included), at least 1 m. */
static double extent(const hgv_footprint_point *p, int n, int mirrored)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (!p[i].converged) continue;
        xlo = fmin(xlo, p[i].downrange), xhi = fmax(xhi, p[i].downrange);
        double c = mirrored ? fabs(p[i].crossrange) : p[i].crossrange;
        ylo = fmin(ylo, mirrored ? -c : c), yhi = fmax(yhi, c);
    }
    return xlo <= xhi ? fmax(hypot(xhi - xlo, yhi - ylo), 1.0) : 1.0;
}

/* Role of converged point i: beaten in its own direction (a direction) or
 * at its own downrange (a slice) by its mirror image (WRONG_SIDE) or by
 * any other end point or mirror image (DOMINATED), by more than tol. */
static hgv_footprint_role judge(const hgv_footprint_point *p, int n, int mirrored, int i, double tol)
{
    const hgv_footprint_point *q = &p[i];
    double a = q->direction, s = sin(a) > 0 ? 1.0 : -1.0;
    double own = q->slice ? s * q->crossrange : reach(a, q->downrange, q->crossrange);
    double mine = q->slice ? -s * q->crossrange : reach(a, q->downrange, -q->crossrange);
    if (mirrored && mine > own + tol) return HGV_FOOTPRINT_WRONG_SIDE;
    for (int j = 0; j < n; j++) {
        if (j == i || !p[j].converged) continue;
        for (int m = 0; m <= mirrored; m++) {
            double x = p[j].downrange, y = m ? -p[j].crossrange : p[j].crossrange;
            double v = q->slice ? (fabs(x - q->slice_downrange) <= tol ? s * y : -INFINITY) : reach(a, x, y);
            if (v > own + tol) return HGV_FOOTPRINT_DOMINATED;
        }
    }
    return HGV_FOOTPRINT_VERTEX;
}

static int by_key(const void *a, const void *b)
{
    const vtx *u = a, *v = b;
    return (u->key > v->key) - (u->key < v->key);
}

/* [0, 2 pi) */
static double wrap(double a)
{
    a = fmod(a, 2.0 * M_PI);
    return a < 0 ? a + 2.0 * M_PI : a;
}

/* Directions: every vertex and its mirror image (one on the axis), in
 * angular order about their mean, from the first point's vertex on. */
static int angular(const hgv_footprint_point *p, int n, int mirrored, const hgv_footprint_role *role,
                   double axis, vtx *v)
{
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (role[i] != HGV_FOOTPRINT_VERTEX) continue;
        v[k++] = (vtx){p[i].downrange, p[i].crossrange, i, wrap(p[i].direction), 3, 0.0};
        if (mirrored && fabs(p[i].crossrange) > axis)
            v[k++] = (vtx){p[i].downrange, -p[i].crossrange, -1 - i, wrap(-p[i].direction), 3, 0.0};
    }
    int m = 0; /* one copy of coinciding end points (a corner several directions share) */
    for (int j = 0; j < k; j++) {
        int dup = 0;
        for (int l = 0; l < m && !dup; l++)
            dup = hypot(v[j].x - v[l].x, v[j].y - v[l].y) <= axis;
        if (!dup) v[m++] = v[j];
    }
    double cx = 0.0, cy = 0.0;
    for (int j = 0; j < m; j++)
        cx += v[j].x / m, cy += v[j].y / m;
    for (int j = 0; j < m; j++) /* by angle, ties (collinear with the centre) by distance */
        v[j].key = atan2(v[j].y - cy, v[j].x - cx) +
                   1e-12 * hypot(v[j].x - cx, v[j].y - cy) / fmax(fabs(cx) + fabs(cy), 1.0);
    qsort(v, (size_t)m, sizeof *v, by_key);
    int first = 0; /* start where the old polygon did: at the first point's vertex */
    for (int j = 1; j < m; j++)
        if (v[j].src >= 0 && (v[first].src < 0 || v[j].src < v[first].src)) first = j;
    vtx *tmp = hgv_malloc(sizeof *tmp * (size_t)(m ? m : 1));
    if (!tmp) return -1;
    for (int j = 0; j < m; j++)
        tmp[j] = v[(first + j) % m];
    memcpy(v, tmp, sizeof *v * (size_t)m);
    hgv_free(tmp);
    return m;
}

/* Cross-range of chain c[n] (sorted by downrange) at downrange x, linear
 * between its vertices; NAN outside its span. */
static double chain_at(const vtx *c, int n, double x)
{
    for (int k = 0; k + 1 < n; k++)
        if (c[k].x <= x && x <= c[k + 1].x)
            return c[k + 1].x > c[k].x ? c[k].y + (c[k + 1].y - c[k].y) * (x - c[k].x) / (c[k + 1].x - c[k].x)
                                       : fmax(c[k].y, c[k + 1].y);
    return n == 1 && x == c[0].x ? c[0].y : NAN;
}

/* The chain of side `side` (1 upper: directions and maximising slices; 2
 * lower: directions and minimising slices) sorted by downrange. Mirrored,
 * a direction's end point goes on the upper side: at 0 and pi (the only
 * directions whose own mirror image cannot beat them) both images are
 * optima, and both are vertices. */
static int chain_of(const hgv_footprint_point *p, int n, int mirrored, const hgv_footprint_role *role,
                    int side, vtx *c)
{
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (role[i] != HGV_FOOTPRINT_VERTEX) continue;
        int up = sin(p[i].direction) > 0;
        if (p[i].slice && up != (side == 1)) continue;
        int flip = mirrored && !p[i].slice && p[i].crossrange < 0;
        c[k++] = (vtx){p[i].downrange,        flip ? -p[i].crossrange : p[i].crossrange,
                       flip ? -1 - i : i,     wrap(flip ? -p[i].direction : p[i].direction),
                       p[i].slice ? side : 3, p[i].downrange};
    }
    qsort(c, (size_t)k, sizeof *c, by_key);
    return k;
}

/* Slices: the upper chain by increasing downrange, then the lower one (or
 * the upper's mirror image) back, each slice vertex of one chain that lies
 * beyond the other chain left out as CROSSING until none does (two chains
 * monotone in downrange, one above the other at every vertex, do not
 * cross). *nv vertices into v; 0, or -1 when memory runs out. */
static int monotone(const hgv_footprint_point *p, int n, int mirrored, hgv_footprint_role *role, double tol,
                    double axis, vtx *v, int *nv)
{
    vtx *u = hgv_malloc(sizeof *u * (size_t)(n + 1)), *w = hgv_malloc(sizeof *w * (size_t)(n + 1));
    if (!u || !w) {
        hgv_free(u), hgv_free(w);
        return -1;
    }
    int nu = 0, nw = 0, again = 1;
    while (again) {
        again = 0;
        nu = chain_of(p, n, mirrored, role, 1, u);
        nw = mirrored ? nu : chain_of(p, n, mirrored, role, 2, w);
        for (int k = 0; mirrored && k < nu; k++)
            w[k] = (vtx){u[k].x, -u[k].y, -1 - u[k].src, wrap(-u[k].dir), u[k].chain == 1 ? 2 : 3, u[k].x};
        for (int k = 0; k < nu && !again; k++) { /* an upper slice below the lower chain */
            double y = chain_at(w, nw, u[k].x);
            if (u[k].chain == 1 && u[k].y < y - tol) role[u[k].src] = HGV_FOOTPRINT_CROSSING, again = 1;
        }
        for (int k = 0; !mirrored && k < nw && !again; k++) { /* a lower slice above the upper chain */
            double y = chain_at(u, nu, w[k].x);
            if (w[k].chain == 2 && w[k].y > y + tol) role[w[k].src] = HGV_FOOTPRINT_CROSSING, again = 1;
        }
    }
    int m = 0;
    for (int k = 0; k < nu; k++) {
        v[m] = u[k];
        if (mirrored && fabs(u[k].y) <= axis) v[m].chain = 3; /* its mirror image is itself */
        m++;
    }
    for (int k = nw - 1; k >= 0; k--) /* back along the lower chain: directions and the axis only once */
        if (!(mirrored ? fabs(w[k].y) <= axis : w[k].chain == 3)) v[m++] = w[k];
    hgv_free(u), hgv_free(w);
    *nv = m;
    return 0;
}

/* 1 when a and b have opposite signs (strictly). */
static int opposite(double a, double b)
{
    return (a > 0 && b < 0) || (a < 0 && b > 0);
}

static double orient(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

int hgv_footprint_simple(const double *xy, int n)
{
    int e = n - 1; /* edges of the closed polygon */
    for (int i = 0; i < e; i++)
        for (int j = i + 1; j < e; j++) {
            if (j == i + 1 || (i == 0 && j == e - 1)) continue; /* neighbours share a vertex */
            const double *a = xy + 2 * i, *b = xy + 2 * i + 2, *c = xy + 2 * j, *d = xy + 2 * j + 2;
            if (opposite(orient(a, b, c), orient(a, b, d)) && opposite(orient(c, d, a), orient(c, d, b)))
                return 0;
        }
    return 1;
}

/* Where failed or left-out point i leaves the boundary open: the edges of
 * the closed polygon v[m] (v[m - 1] = v[0]) that span its direction (or
 * its slice's downrange, on its chain; mirrored, also the mirror image's)
 * get gap = 1. A failed point is marked on the first such edge, at its
 * downrange or as far along as its direction lies between the ends'; when
 * none spans it, at the vertex that reaches farthest in its direction (a
 * slice: at its downrange, level with the vertex nearest it). */
static void mark_gaps(const hgv_footprint_point *p, int i, int mirrored, const vtx *v, int m,
                      hgv_footprint_shape *out)
{
    const hgv_footprint_point *q = &p[i];
    int marked = 0, failed = out->role[i] == HGV_FOOTPRINT_FAILED;
    double mx = NAN, my = NAN;
    for (int side = 0; side <= (mirrored && sin(q->direction) != 0.0); side++) {
        double a = wrap(side ? -q->direction : q->direction);
        int chain = (sin(q->direction) > 0) != side ? 1 : 2;
        for (int k = 0; k + 1 < m; k++) {
            int spans;
            if (q->slice) {
                double lo = fmin(v[k].x, v[k + 1].x), hi = fmax(v[k].x, v[k + 1].x), x = q->slice_downrange;
                spans = (v[k].chain & chain) && (v[k + 1].chain & chain) && lo < x && x < hi;
            } else {
                double arc = wrap(v[k + 1].dir - v[k].dir), off = wrap(a - v[k].dir);
                spans = arc > 0 && off > 0 && off < arc;
            }
            if (!spans) continue;
            out->gap[k] = 1;
            if (marked || !failed) continue;
            double t = q->slice ? (q->slice_downrange - v[k].x) / (v[k + 1].x - v[k].x)
                                : wrap(a - v[k].dir) /
                                      wrap(v[k + 1].dir - v[k].dir); /* as far along as its direction */
            mx = v[k].x + t * (v[k + 1].x - v[k].x), my = v[k].y + t * (v[k + 1].y - v[k].y);
            marked = 1;
        }
    }
    if (!failed || m < 2) return;
    if (!marked) {
        int best = 0;
        for (int k = 1; k + 1 < m; k++) {
            double gk = q->slice ? -fabs(v[k].x - q->slice_downrange) : reach(q->direction, v[k].x, v[k].y);
            double gb =
                q->slice ? -fabs(v[best].x - q->slice_downrange) : reach(q->direction, v[best].x, v[best].y);
            if (gk > gb) best = k;
        }
        mx = q->slice ? q->slice_downrange : v[best].x, my = v[best].y;
    }
    out->marks[2 * out->nmarks] = mx, out->marks[2 * out->nmarks + 1] = my;
    out->mark_point[out->nmarks++] = i;
}

void hgv_footprint_shape_free(hgv_footprint_shape *sh)
{
    if (!sh) return;
    hgv_free(sh->role), hgv_free(sh->xy), hgv_free(sh->source), hgv_free(sh->gap), hgv_free(sh->marks),
        hgv_free(sh->mark_point);
    memset(sh, 0, sizeof *sh);
}

/* v[m] closed into out (xy, source): m + 1 vertices. */
static void emit(hgv_footprint_shape *out, vtx *v, int m)
{
    if (m > 0) v[m] = v[0];
    for (int k = 0; m > 0 && k <= m; k++)
        out->xy[2 * k] = v[k].x, out->xy[2 * k + 1] = v[k].y, out->source[k] = v[k].src;
    out->n = m > 0 ? m + 1 : 0;
}

hgv_status hgv_footprint_assemble(const hgv_footprint_point *p, int n, int mirrored, hgv_footprint_shape *out,
                                  hgv_error *err)
{
    memset(out, 0, sizeof *out);
    size_t one = (size_t)(n > 0 ? n : 1), cap = 2 * one + 1;
    out->npoints = n;
    out->mirrored = mirrored;
    out->role = hgv_malloc(sizeof *out->role * one);
    out->xy = hgv_malloc(sizeof(double) * 2 * cap);
    out->source = hgv_malloc(sizeof(int) * cap);
    out->gap = hgv_calloc(cap, sizeof(int));
    out->marks = hgv_malloc(sizeof(double) * 2 * one);
    out->mark_point = hgv_malloc(sizeof(int) * one);
    vtx *v = hgv_malloc(sizeof *v * cap);
    int ok = out->role && out->xy && out->source && out->gap && out->marks && out->mark_point && v, m = 0;
    for (int i = 0; ok && i < n; i++)
        out->slices |= p[i].slice;
    double size = extent(p, n, mirrored), tol = HGV_FOOTPRINT_REACH_REL * size;
    double axis = HGV_FOOTPRINT_AXIS_REL * size;
    for (int i = 0; ok && i < n; i++)
        out->role[i] = p[i].converged ? judge(p, n, mirrored, i, tol) : HGV_FOOTPRINT_FAILED;
    if (ok && out->slices) ok = monotone(p, n, mirrored, out->role, tol, axis, v, &m) == 0;
    if (ok && out->slices) emit(out, v, m);
    if (ok && out->slices && !hgv_footprint_simple(out->xy, out->n))
        out->slices = 0; /* tips left out: the closing edges are not kept apart; by angle, which cannot */
    if (ok && !out->slices) ok = (m = angular(p, n, mirrored, out->role, axis, v)) >= 0;
    if (ok && !out->slices) emit(out, v, m);
    for (int i = 0; ok && i < n; i++) {
        out->nfailed += out->role[i] == HGV_FOOTPRINT_FAILED;
        out->nexcluded += excluded(out->role[i]);
        if (out->role[i] != HGV_FOOTPRINT_VERTEX) mark_gaps(p, i, mirrored, v, out->n, out);
    }
    if (ok) out->simple = hgv_footprint_simple(out->xy, out->n);
    hgv_free(v);
    if (ok) return HGV_OK;
    hgv_footprint_shape_free(out);
    return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_footprint", "no memory for a footprint of %d points", n);
}

/* ---- from a study ------------------------------------------------------------------------- */

static int converged(const hgv_study_record *r)
{
    return r->present && (r->status == HGV_OK || r->status == HGV_ERR_RECHECK) && isfinite(r->downrange) &&
           isfinite(r->crossrange);
}

static int meta_symmetric(const hgv_study *s)
{
    json_t *m = hgv_study_meta(s);
    int sym = json_is_true(json_object_get(m, "symmetric"));
    json_decref(m);
    return sym;
}

hgv_status hgv_footprint_shape_of(const hgv_study *s, const hgv_study_record *recs, hgv_footprint_shape *out,
                                  hgv_error *err)
{
    hgv_footprint_point *p = hgv_calloc((size_t)(s->npoints > 0 ? s->npoints : 1), sizeof *p);
    if (!p) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_footprint", "no memory");
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_point *pt = &s->points[i];
        p[i] = (hgv_footprint_point){pt->action == HGV_STUDY_SLICE, pt->direction,     pt->downrange,
                                     converged(&recs[i]),           recs[i].downrange, recs[i].crossrange};
    }
    hgv_status st = hgv_footprint_assemble(p, s->npoints, meta_symmetric(s), out, err);
    hgv_free(p);
    return st;
}

hgv_status hgv_footprint_polygon(const hgv_study *s, const hgv_study_record *recs, double **xy, int *n,
                                 int *sym, hgv_error *err)
{
    hgv_footprint_shape sh;
    hgv_status st = hgv_footprint_shape_of(s, recs, &sh, err);
    if (st) return st;
    *xy = sh.xy, *n = sh.n, *sym = sh.mirrored;
    sh.xy = NULL;
    hgv_footprint_shape_free(&sh);
    return HGV_OK;
}

void hgv_footprint_polygon_free(double **xy)
{
    if (!xy) return;
    hgv_free(*xy);
    *xy = NULL;
}

/* ---- files ----------------------------------------------------------------------------------- */

/* Shoelace area [m^2] of the closed polygon. */
static double area(const double *xy, int n)
{
    double a = 0.0;
    for (int k = 0; k + 1 < n; k++)
        a += xy[2 * k] * xy[2 * k + 3] - xy[2 * k + 2] * xy[2 * k + 1];
    return 0.5 * fabs(a);
}

static hgv_status write_polygon(const char *out, const double *xy, int n, hgv_error *err)
{
    char path[1100];
    hgv_study_text t;
    hgv_status st = hgv_study_path(path, sizeof path, out, "footprint.csv", err);
    if (st == HGV_OK) st = hgv_study_text_open(&t, err);
    if (st) return st;
    fprintf(t.f, "downrange_km,crossrange_km\n");
    for (int k = 0; k < n; k++)
        fprintf(t.f, "%.10g,%.10g\n", xy[2 * k] / 1e3, xy[2 * k + 1] / 1e3);
    return hgv_study_text_commit(&t, path, err);
}

static void row(FILE *f, const hgv_study *s, const hgv_study_record *r, hgv_footprint_role role)
{
    const hgv_study_point *pt = &s->points[r->index];
    fprintf(f, "%d,%.10g,%s,", r->index, pt->direction * DEG,
            r->present ? hgv_study_status_token(r->status) : "missing");
    const double v[] = {r->downrange / 1e3,    r->crossrange / 1e3,   r->objective_value / 1e3,
                        r->final_time,         r->c[HGV_P_HEAT].peak, r->c[HGV_P_QBAR].peak,
                        r->c[HGV_P_LOAD].peak, r->recheck_error,      r->recheck_path_excess};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        if (k) fputc(',', f);
        hgv_study_csv_num(f, v[k]);
    }
    fprintf(f, ",%d,%d", r->iterations, r->warm_from);
    for (int q = 0; q < HGV_NP; q++)
        fprintf(f, ",%d", r->c[q].active_points);
    fputc(',', f), hgv_study_csv_num(f, r->solve_time_s);
    fputc(',', f), hgv_study_csv_num(f, r->total_time_s);
    fputc(',', f), hgv_study_csv_num(f, pt->action == HGV_STUDY_SLICE ? pt->downrange / 1e3 : NAN);
    fprintf(f, ",%s\n", hgv_footprint_role_name(role));
}

static hgv_status write_table(const char *out, const hgv_study *s, const hgv_study_record *recs,
                              const hgv_footprint_shape *sh, hgv_error *err)
{
    char path[1100];
    hgv_study_text t;
    hgv_status st = hgv_study_path(path, sizeof path, out, "table.csv", err);
    if (st == HGV_OK) st = hgv_study_text_open(&t, err);
    if (st) return st;
    fprintf(
        t.f,
        "index,direction_deg,status,downrange_km,crossrange_km,support_km,final_time_s,heat_flux_peak_W_m2,"
        "dynamic_pressure_peak_Pa,load_factor_peak_g,recheck_error,recheck_path_excess,iterations,warm_from,"
        "heat_flux_active_points,dynamic_pressure_active_points,load_factor_active_points,solve_time_s,"
        "total_time_s,slice_downrange_km,boundary\n");
    for (int i = 0; i < s->npoints; i++)
        row(t.f, s, &recs[i], sh->role[i]);
    return hgv_study_text_commit(&t, path, err);
}

static json_t *summary_json(const hgv_study *s, const hgv_study_record *recs, const hgv_footprint_shape *sh)
{
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h);
    json_t *pts = json_array(), *poly = json_array(), *failed = json_array(), *left = json_array();
    int ok = 0, sym = sh->mirrored;
    double dmin = INFINITY, dmax = -INFINITY, cmax = -INFINITY, cmin = INFINITY;
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        const hgv_study_point *pt = &s->points[i];
        json_t *o =
            json_pack("{s:i, s:f, s:s, s:s, s:o, s:o, s:i}", "index", i, "direction_deg", pt->direction * DEG,
                      "status", r->present ? hgv_study_status_token(r->status) : "missing", "boundary",
                      hgv_footprint_role_name(sh->role[i]), "downrange_m", hgv_study_json_num(r->downrange),
                      "crossrange_m", hgv_study_json_num(r->crossrange), "iterations", r->iterations);
        if (pt->action == HGV_STUDY_SLICE)
            json_object_set_new(o, "slice_downrange_m", json_real(pt->downrange));
        json_array_append_new(pts, o);
        if (sh->role[i] == HGV_FOOTPRINT_FAILED) json_array_append_new(failed, json_integer(i));
        if (excluded(sh->role[i])) json_array_append_new(left, json_integer(i));
        if (!converged(r)) continue;
        ok++;
        dmin = fmin(dmin, r->downrange), dmax = fmax(dmax, r->downrange);
        cmin = fmin(cmin, r->crossrange), cmax = fmax(cmax, r->crossrange);
    }
    for (int k = 0; k < sh->n; k++)
        json_array_append_new(poly, json_pack("[f, f]", sh->xy[2 * k] / 1e3, sh->xy[2 * k + 1] / 1e3));
    if (sym) cmin = -cmax;
    const char *method =
        sh->slices
            ? "slices: for each downrange d, the largest (and smallest) cross-range reachable with the "
              "final downrange held at d, and directions 0 and 180 deg for the ends; a non-convex "
              "stretch of the boundary is resolved where each line of constant downrange cuts the "
              "set in one interval"
            : "support points: maximise cos(a) downrange + sin(a) crossrange for each direction a; "
              "the polygon is inscribed in the convex hull of the reachable set (non-convex parts "
              "of the boundary are not resolved)";
    json_t *o = json_pack("{s:s, s:s, s:s, s:i, s:i, s:b, s:s}", "kind", "footprint", "file", s->problem_file,
                          "study_hash", h, "directions", s->npoints, "converged", ok, "mirrored", sym,
                          "method", method);
    json_object_set_new(o, "assembly",
                        json_string(sh->slices ? "two chains monotone in downrange"
                                               : "vertices in angular order about their mean"));
    json_object_set_new(o, "failed", json_integer(sh->nfailed));
    json_object_set_new(o, "failed_points", failed);
    json_object_set_new(o, "left_out", json_integer(sh->nexcluded));
    json_object_set_new(o, "left_out_points", left);
    json_object_set_new(o, "simple", json_boolean(sh->simple));
    if (sym)
        json_object_set_new(o, "mirror_note",
                            json_string("the problem is symmetric about the initial heading's great "
                                        "circle: directions 0..180 deg were solved and the "
                                        "negative cross-range half is their mirror image"));
    json_object_set_new(o, "downrange_min_m", hgv_study_json_num(dmin));
    json_object_set_new(o, "downrange_max_m", hgv_study_json_num(dmax));
    json_object_set_new(o, "crossrange_min_m", hgv_study_json_num(cmin));
    json_object_set_new(o, "crossrange_max_m", hgv_study_json_num(cmax));
    json_object_set_new(o, "area_km2", hgv_study_json_num(sh->n >= 4 ? area(sh->xy, sh->n) / 1e6 : NAN));
    json_object_set_new(o, "polygon_km", poly);
    json_object_set_new(o, "points", pts);
    return o;
}

hgv_status hgv_footprint_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                               hgv_error *err)
{
    hgv_footprint_shape sh;
    hgv_status st = hgv_footprint_shape_of(s, recs, &sh, err);
    if (st) return st;
    st = write_table(out, s, recs, &sh, err);
    if (st == HGV_OK) st = write_polygon(out, sh.xy, sh.n, err);
    char path[1100];
    if (st == HGV_OK) st = hgv_study_path(path, sizeof path, out, "summary.json", err);
    if (st == HGV_OK) {
        json_t *root = summary_json(s, recs, &sh);
        st = hgv_study_write_json(path, root, err);
        json_decref(root);
    }
    hgv_footprint_shape_free(&sh);
    return st;
}
