/* Footprints (study.h): the boundary of the set of end points a vehicle can
 * reach under its path limits and final conditions.
 *
 * Support function: for each direction a, maximise
 *     cos(a) downrange + sin(a) crossrange
 * over the problem's controls (entry.h, has_direction). Each optimum is the
 * reachable end point farthest along the unit vector (cos a, sin a); the
 * polygon through them in order of a is inscribed in the convex hull of the
 * reachable set and converges to its boundary as the directions get
 * denser. A non-convex stretch of the boundary is not seen (it lies inside
 * the hull): the summary says so.
 *
 * Symmetry: when the problem is its own mirror image across the initial
 * heading's great circle (start on the equator heading due east, bank
 * bounds -b .. b, latitude and heading bounds symmetric about 0), the
 * optimum for -a is the mirror image of the one for a: only a in [0, pi]
 * is solved and the lower half of the polygon is the upper half mirrored
 * (crossrange -> -crossrange). Otherwise a runs over [0, 2 pi). */
#include "base/alloc.h"
#include "study/study_impl.h"
#include "hgvopt/footprint.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)
#define ON_AXIS                                                                                              \
    1e-9 /* a vertex with |crossrange| below this fraction of the footprint's size is on the axis */

/* ---- building -------------------------------------------------------------------------- */

static int symmetric_bound(hgv_bound b)
{
    return b.lo == -b.hi; /* also -inf .. inf */
}

int hgv_footprint_symmetric(const hgv_problem *p)
{
    return p->x0[HGV_X_PHI] == 0.0 && p->x0[HGV_X_PSI] == 0.0 && p->bank_min == -p->bank_max &&
           symmetric_bound(p->xf[HGV_X_PHI]) && symmetric_bound(p->xpath[HGV_X_PHI]) &&
           symmetric_bound(p->xf[HGV_X_PSI]) && symmetric_bound(p->xpath[HGV_X_PSI]);
}

static hgv_status set_meta(hgv_study *s, const hgv_problem *p, int n, int sym, int chain, hgv_error *err)
{
    json_t *m = json_pack("{s:s, s:i, s:b, s:i}", "problem", p->name, "directions", n, "symmetric", sym,
                          "chain", chain);
    char *text = m ? json_dumps(m, JSON_COMPACT) : NULL;
    json_decref(m);
    hgv_status st = text ? hgv_study_set_meta(s, text, err)
                         : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_footprint_build", "no memory");
    free(text);
    return st;
}

hgv_status hgv_footprint_build(hgv_study *s, const hgv_problem *p, int ndirections, int chain, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    int sym = hgv_footprint_symmetric(p);
    if (ndirections < (sym ? 3 : 4) || ndirections > 100000)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                             "a footprint needs %d .. 100000 directions, got %d", sym ? 3 : 4, ndirections);
    hgv_status st = hgv_study_init(s, "footprint", p, err);
    for (int k = 0; k < ndirections && st == HGV_OK; k++) {
        hgv_study_point pt;
        hgv_study_point_init(&pt);
        pt.action = HGV_STUDY_DIRECTION;
        /* symmetric: 0 .. pi inclusive; else 0 .. 2 pi exclusive */
        pt.direction =
            sym ? (k == ndirections - 1 ? M_PI : M_PI * k / (ndirections - 1)) : 2.0 * M_PI * k / ndirections;
        pt.chain_start = chain > 0 ? k % chain == 0 : k == 0;
        snprintf(pt.label, sizeof pt.label, "%.4g deg", pt.direction * DEG);
        st = hgv_study_add(s, &pt, err);
    }
    if (st == HGV_OK) st = set_meta(s, p, ndirections, sym, chain, err);
    if (st) hgv_study_free(s);
    return st;
}

/* ---- the polygon ------------------------------------------------------------------------- */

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

/* Vertices [*n] (downrange, crossrange [m]) in order of direction, the
 * mirrored half appended in reverse order when symmetric (a direction of
 * 0 or pi may have an optimum off the axis, e.g. several end points of
 * the same minimum downrange: then its mirror image is a vertex too),
 * closed (last = first). xy holds 2 (2 npoints + 1) doubles. */
static void polygon(const hgv_study *s, const hgv_study_record *recs, int sym, double *xy, int *n)
{
    int k = 0;
    for (int i = 0; i < s->npoints; i++)
        if (converged(&recs[i])) xy[2 * k] = recs[i].downrange, xy[2 * k + 1] = recs[i].crossrange, k++;
    int upper = k;
    double scale = 0.0;
    for (int j = 0; j < upper; j++)
        scale = fmax(scale, hypot(xy[2 * j], xy[2 * j + 1]));
    for (int j = upper - 1; sym && j >= 0; j--) /* the mirror image; a vertex on the axis only once */
        if (fabs(xy[2 * j + 1]) > ON_AXIS * scale) xy[2 * k] = xy[2 * j], xy[2 * k + 1] = -xy[2 * j + 1], k++;
    if (k > 0) xy[2 * k] = xy[0], xy[2 * k + 1] = xy[1], k++;
    *n = k;
}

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

/* ---- the table and summary ----------------------------------------------------------------- */

static void row(FILE *f, const hgv_study *s, const hgv_study_record *r)
{
    fprintf(f, "%d,%.10g,%s,", r->index, s->points[r->index].direction * DEG,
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
    fputc('\n', f);
}

static hgv_status write_table(const char *out, const hgv_study *s, const hgv_study_record *recs,
                              hgv_error *err)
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
        "total_time_s\n");
    for (int i = 0; i < s->npoints; i++)
        row(t.f, s, &recs[i]);
    return hgv_study_text_commit(&t, path, err);
}

static json_t *summary_json(const hgv_study *s, const hgv_study_record *recs, const double *xy, int n,
                            int sym)
{
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h);
    json_t *pts = json_array(), *poly = json_array();
    int ok = 0;
    double dmin = INFINITY, dmax = -INFINITY, cmax = -INFINITY, cmin = INFINITY;
    for (int i = 0; i < s->npoints; i++) {
        const hgv_study_record *r = &recs[i];
        json_array_append_new(pts, json_pack("{s:i, s:f, s:s, s:o, s:o, s:i}", "index", i, "direction_deg",
                                             s->points[i].direction * DEG, "status",
                                             r->present ? hgv_study_status_token(r->status) : "missing",
                                             "downrange_m", hgv_study_json_num(r->downrange), "crossrange_m",
                                             hgv_study_json_num(r->crossrange), "iterations", r->iterations));
        if (!converged(r)) continue;
        ok++;
        dmin = fmin(dmin, r->downrange), dmax = fmax(dmax, r->downrange);
        cmin = fmin(cmin, r->crossrange), cmax = fmax(cmax, r->crossrange);
    }
    for (int k = 0; k < n; k++)
        json_array_append_new(poly, json_pack("[f, f]", xy[2 * k] / 1e3, xy[2 * k + 1] / 1e3));
    if (sym) cmin = -cmax;
    json_t *o =
        json_pack("{s:s, s:s, s:s, s:i, s:i, s:b, s:s}", "kind", "footprint", "file", s->problem_file,
                  "study_hash", h, "directions", s->npoints, "converged", ok, "mirrored", sym, "method",
                  "support points: maximise cos(a) downrange + sin(a) crossrange for each direction a; "
                  "the polygon is inscribed in the convex hull of the reachable set (non-convex parts "
                  "of the boundary are not resolved)");
    if (sym)
        json_object_set_new(o, "mirror_note",
                            json_string("the problem is symmetric about the initial heading's great "
                                        "circle: directions 0..180 deg were solved and the "
                                        "negative cross-range half is their mirror image"));
    json_object_set_new(o, "downrange_min_m", hgv_study_json_num(dmin));
    json_object_set_new(o, "downrange_max_m", hgv_study_json_num(dmax));
    json_object_set_new(o, "crossrange_min_m", hgv_study_json_num(cmin));
    json_object_set_new(o, "crossrange_max_m", hgv_study_json_num(cmax));
    json_object_set_new(o, "area_km2", hgv_study_json_num(n >= 4 ? area(xy, n) / 1e6 : NAN));
    json_object_set_new(o, "polygon_km", poly);
    json_object_set_new(o, "points", pts);
    return o;
}

hgv_status hgv_footprint_polygon(const hgv_study *s, const hgv_study_record *recs, double **xy, int *n,
                                 int *sym, hgv_error *err)
{
    *sym = meta_symmetric(s);
    *xy = hgv_malloc(sizeof(double) * 2 * (2 * (size_t)s->npoints + 1));
    if (!*xy) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_footprint", "no memory");
    polygon(s, recs, *sym, *xy, n);
    return HGV_OK;
}

void hgv_footprint_polygon_free(double **xy)
{
    if (!xy) return;
    hgv_free(*xy);
    *xy = NULL;
}

hgv_status hgv_footprint_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                               hgv_error *err)
{
    double *xy;
    int n, sym;
    hgv_status st = hgv_footprint_polygon(s, recs, &xy, &n, &sym, err);
    if (st) return st;
    st = write_table(out, s, recs, err);
    if (st == HGV_OK) st = write_polygon(out, xy, n, err);
    char path[1100];
    if (st == HGV_OK) st = hgv_study_path(path, sizeof path, out, "summary.json", err);
    if (st == HGV_OK) {
        json_t *root = summary_json(s, recs, xy, n, sym);
        st = hgv_study_write_json(path, root, err);
        json_decref(root);
    }
    hgv_free(xy);
    return st;
}
