/* Figures of studies (study.h) with PLplot, on plot.c's pages
 * (plot_impl.h): a sweep's objective, slopes and active spans against the
 * varied key, a footprint's polygon, and a comparison's trajectories (the
 * standard trajectory figures of plot.h). */
#include "base/alloc.h"
#include "hgvopt/csvread.h"
#include "io/plot_impl.h"
#include "study/study_impl.h"
#include "hgvopt/footprint.h"
#include "hgvopt/sweep.h"

#include <math.h>
#include <plplot.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CURVES 8 /* a grid sweep draws one curve per row, up to this many */

/* ---- sweeps ------------------------------------------------------------------------------ */

typedef struct {
    const hgv_study *s;
    const hgv_study_record *recs;
    hgv_sweep_info m;
    const hgv_sweep_slope *slopes;
    int ncurves, len;   /* rows drawn, points per row (the last axis) */
    double *x, *y, *y2; /* scratch: len points, 3 len for the active spans */
    char labels[MAX_CURVES][96];
    char active_labels[MAX_CURVES * HGV_NP][140];
    char xlabel[160], note[2][160];
    double ounit; /* objective display unit: 1e3 for metres (km), else 1 */
    int what;     /* 0 objective, 1 slopes, 2 active spans */
} sweep_fig;

static int converged(const hgv_study_record *r)
{
    return r->present && (r->status == HGV_OK || r->status == HGV_ERR_RECHECK) &&
           isfinite(r->objective_value);
}

static double xval(const sweep_fig *f, int i)
{
    const hgv_sweep_axis *a = &f->m.axes[f->m.naxes - 1];
    return f->s->points[i].ov[f->m.naxes - 1].value / a->unit_scale;
}

/* Range of the finite values v[n] into lo, hi (widened). */
static void extend(const double *v, int n, double *lo, double *hi)
{
    for (int k = 0; k < n; k++)
        if (isfinite(v[k])) *lo = fmin(*lo, v[k]), *hi = fmax(*hi, v[k]);
}

/* Row r's objective (what 0) or slopes (what 1: y multiplier, y2 neighbours)
 * in display units. */
static void row_values(sweep_fig *f, int r)
{
    const hgv_sweep_axis *a = &f->m.axes[f->m.naxes - 1];
    for (int k = 0; k < f->len; k++) {
        int i = r * f->len + k;
        const hgv_study_record *rec = &f->recs[i];
        const hgv_sweep_slope *sl = &f->slopes[(size_t)i * f->m.naxes + f->m.naxes - 1];
        f->x[k] = xval(f, i);
        f->y[k] = converged(rec) ? rec->objective_value / f->ounit : NAN;
        f->y2[k] = NAN;
        if (f->what == 1) { /* d(objective)/d(key) in display units per the key's unit */
            f->y[k] = sl->multiplier * a->unit_scale / f->ounit;
            f->y2[k] = sl->fd * a->unit_scale / f->ounit;
        }
    }
}

/* A footnote (under the panel, never over data) counting the points
 * without a solution. */
static void failed_note(hgv_plot_page *pg, sweep_fig *f, int drawn)
{
    int failed = 0;
    for (int i = 0; i < f->s->npoints; i++)
        failed += !converged(&f->recs[i]);
    if (!failed) return;
    snprintf(f->note[0], sizeof f->note[0], "%s%d point%s without a solution%s (table.csv says why)",
             drawn ? "x: " : "", failed, failed == 1 ? "" : "s", drawn ? "" : ": not drawn");
    hgv_plot_page_note(pg, f->note[0]);
}

static void draw_sweep_values(hgv_plot_page *pg, sweep_fig *f, const char *ylabel)
{
    double lo = INFINITY, hi = -INFINITY, xlo = INFINITY, xhi = -INFINITY, x0, x1, y0, y1;
    for (int r = 0; r < f->ncurves; r++) {
        row_values(f, r);
        extend(f->y, f->len, &lo, &hi);
        if (f->what == 1) extend(f->y2, f->len, &lo, &hi);
        extend(f->x, f->len, &xlo, &xhi);
        if (f->what == 1) {
            hgv_plot_page_legend(pg, "from the multipliers", 2 * r);
            hgv_plot_page_legend(pg, "from the neighbouring points", 2 * r + 1);
        } else if (f->ncurves > 1) {
            hgv_plot_page_legend(pg, f->labels[r], r);
        }
    }
    if (lo > hi) lo = 0.0, hi = 1.0;
    failed_note(pg, f, 0);
    hgv_plot_page_layout(pg, &x0, &x1, &y0, &y1);
    hgv_plot_page_axes(x0, x1, y0, y1, xlo, xhi, lo, hi, 0, f->xlabel, ylabel);
    for (int r = 0; r < f->ncurves; r++) {
        row_values(f, r);
        hgv_plot_page_curve(f->what == 1 ? 2 * r : r, f->len, f->x, f->y, 1);
        if (f->what == 1) hgv_plot_page_curve(2 * r + 1, f->len, f->x, f->y2, 1);
    }
    hgv_plot_page_finish(pg);
}

/* Active spans: one row per point at its value of the last key (the y
 * axis), a horizontal bar along the time axis from the first to the last
 * collocation point where each quantity is active (a dot when at one), the
 * quantities and the rows of a grid side by side within the row; the time
 * window from the spans themselves (hgv_plot_span_window), so that spans a
 * second long stay readable. */
static void draw_active(hgv_plot_page *pg, sweep_fig *f)
{
    static const char *const name[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    double lo = INFINITY, hi = -INFINITY, ylo = INFINITY, yhi = -INFINITY, x0, x1, y0, y1, tlo, thi;
    int slot[MAX_CURVES][HGV_NP], nslots = 0, n = f->ncurves * f->len;
    for (int r = 0; r < f->ncurves; r++)
        for (int q = 0; q < HGV_NP; q++) {
            slot[r][q] = -1;
            for (int k = 0; k < f->len; k++) {
                const hgv_study_record *rec = &f->recs[r * f->len + k];
                if (!converged(rec) || rec->c[q].active_points == 0) continue;
                lo = fmin(lo, rec->c[q].active_start), hi = fmax(hi, rec->c[q].active_end);
                if (slot[r][q] < 0) slot[r][q] = nslots++;
            }
            if (slot[r][q] < 0) continue;
            char *t = f->active_labels[slot[r][q]];
            if (f->ncurves > 1)
                snprintf(t, sizeof f->active_labels[0], "%s, %s", name[q], f->labels[r]);
            else
                snprintf(t, sizeof f->active_labels[0], "%s", name[q]);
            hgv_plot_page_legend(pg, t, f->ncurves > 1 ? r * HGV_NP + q : q);
        }
    for (int i = 0; i < n; i++)
        ylo = fmin(ylo, xval(f, i)), yhi = fmax(yhi, xval(f, i));
    int failed = 0;
    for (int i = 0; i < n; i++)
        failed += !converged(&f->recs[i]);
    if (failed) hgv_plot_page_legend_symbol(pg, "no solution", -1, "×");
    hgv_plot_span_window(lo, hi, &tlo, &thi);
    double step = f->len > 1 ? fabs(xval(f, 1) - xval(f, 0)) : fmax(fabs(ylo), 1.0) * 0.1;
    double band = 0.7 * step / (nslots > 0 ? nslots : 1); /* the rows' share of the step between values */
    snprintf(
        f->note[1], sizeof f->note[1],
        "bars: from the first to the last collocation point where the limit is active; a dot: at one point%s",
        nslots ? "" : " (none is active anywhere)");
    hgv_plot_page_note(pg, f->note[1]);
    failed_note(pg, f, 1);
    hgv_plot_page_layout(pg, &x0, &x1, &y0, &y1);
    hgv_plot_page_axes(x0, x1, y0, y1, tlo, thi, ylo - 0.5 * step, yhi + 0.5 * step, 0,
                       "active from - to: time [s]", f->xlabel);
    for (int r = 0; r < f->ncurves; r++)
        for (int q = 0; q < HGV_NP; q++) {
            if (slot[r][q] < 0) continue;
            int series = f->ncurves > 1 ? r * HGV_NP + q : q, dots = 0;
            double off = (slot[r][q] - 0.5 * (nslots - 1)) * band;
            for (int k = 0; k < f->len; k++) {
                int i = r * f->len + k;
                const hgv_study_record *rec = &f->recs[i];
                if (!converged(rec) || rec->c[q].active_points == 0) continue;
                double t[2] = {rec->c[q].active_start, rec->c[q].active_end},
                       y[2] = {xval(f, i) + off, xval(f, i) + off};
                if (t[1] - t[0] > 2e-3 * (thi - tlo))
                    hgv_plot_page_lines(series, 1, 2.5, 2, t, y);
                else
                    f->x[dots] = t[0], f->y[dots++] = y[0];
            }
            hgv_plot_page_marks(series, dots, f->x, f->y, '*');
        }
    int k = 0;
    for (int i = 0; i < n; i++)
        if (!converged(&f->recs[i])) f->x[k] = tlo + 0.02 * (thi - tlo), f->y[k++] = xval(f, i);
    hgv_plot_page_marks(-1, k, f->x, f->y, 'x');
    hgv_plot_page_finish(pg);
}

static void draw_sweep(hgv_plot_page *pg, void *ctx)
{
    sweep_fig *f = ctx;
    char ylabel[160];
    const char *obj = f->m.objective;
    if (f->what == 2) {
        draw_active(pg, f);
        return;
    }
    if (f->what == 0)
        snprintf(ylabel, sizeof ylabel, "%s [%s]", obj, f->ounit > 1 ? "km" : f->m.objective_unit);
    else
        snprintf(ylabel, sizeof ylabel, "d(%s)/d(%s) [%s per %s]", obj, f->m.axes[f->m.naxes - 1].key,
                 f->ounit > 1 ? "km" : f->m.objective_unit,
                 f->m.axes[f->m.naxes - 1].unit[0] ? f->m.axes[f->m.naxes - 1].unit : "SI unit");
    draw_sweep_values(pg, f, ylabel);
}

/* Curve labels of a grid: the outer keys' values of each row. */
static void row_labels(sweep_fig *f)
{
    for (int r = 0; r < f->ncurves; r++) {
        char *b = f->labels[r];
        b[0] = '\0';
        for (int a = 0; a + 1 < f->m.naxes; a++) {
            size_t n = strlen(b);
            snprintf(b + n, sizeof f->labels[r] - n, "%s%s = %.4g %s", n ? ", " : "", f->m.axes[a].key,
                     f->s->points[r * f->len].ov[a].value / f->m.axes[a].unit_scale, f->m.axes[a].unit);
        }
    }
}

static hgv_status sweep_plots(const hgv_study *s, const hgv_study_record *recs, const char *out,
                              const char *ext, hgv_error *err)
{
    sweep_fig f;
    memset(&f, 0, sizeof f);
    f.s = s, f.recs = recs;
    hgv_status st = hgv_sweep_info_get(s, &f.m, err);
    if (st) return st;
    const hgv_sweep_axis *a = &f.m.axes[f.m.naxes - 1];
    f.len = a->steps;
    f.ncurves = s->npoints / f.len < MAX_CURVES ? s->npoints / f.len : MAX_CURVES;
    f.ounit = !strcmp(f.m.objective_unit, "m") ? 1e3 : 1.0;
    snprintf(f.xlabel, sizeof f.xlabel, "%s [%s]", a->key,
             a->unit[0]      ? a->unit
             : a->si_unit[0] ? a->si_unit
                             : "-");
    row_labels(&f);
    hgv_sweep_slope *sl = hgv_malloc(sizeof *sl * (size_t)s->npoints * f.m.naxes);
    f.x = hgv_malloc(sizeof(double) * 3 * (size_t)s->npoints);
    f.y = hgv_malloc(sizeof(double) * 3 * (size_t)s->npoints);
    f.y2 = hgv_malloc(sizeof(double) * (size_t)s->npoints);
    if (!sl || !f.x || !f.y || !f.y2) st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_study_plot", "no memory");
    if (st == HGV_OK) st = hgv_sweep_slopes(s, recs, sl, err);
    f.slopes = sl;
    static const char *const names[3] = {"objective", "slope", "active"};
    static const char *const titles[3] = {"optimum", "slope of the optimum", "active path constraints"};
    for (int w = 0; w < 3 && st == HGV_OK; w++) {
        char path[1100], title[200];
        hgv_plot_options o;
        hgv_plot_options_default(&o);
        snprintf(title, sizeof title, "%s: %s against %s", f.m.problem, titles[w], a->key);
        o.title = title;
        f.what = w;
        snprintf(path, sizeof path, "%s/%s.%s", out, names[w], ext);
        st = hgv_plot_page_render(path, &o, (HGV_NP + 2) * MAX_CURVES + 1, draw_sweep, &f, err);
    }
    hgv_free(sl), hgv_free(f.x), hgv_free(f.y), hgv_free(f.y2);
    return st;
}

/* ---- footprints ----------------------------------------------------------------------------- */

typedef struct {
    const hgv_study_record *recs;
    hgv_footprint_shape sh;
    double *x, *y; /* scratch [km] */
    char note[2][200];
} footprint_fig;

/* Widen [xlo, xhi] or [ylo, yhi] so that a km is as long on both axes of a
 * viewport of w x h mm. */
static void equal_aspect(double w, double h, double *xlo, double *xhi, double *ylo, double *yhi)
{
    double sx = (*xhi - *xlo) / w, sy = (*yhi - *ylo) / h; /* km per mm */
    if (sx > sy) {
        double c = 0.5 * (*ylo + *yhi), half = 0.5 * sx * h;
        *ylo = c - half, *yhi = c + half;
    } else {
        double c = 0.5 * (*xlo + *xhi), half = 0.5 * sy * w;
        *xlo = c - half, *xhi = c + half;
    }
}

/* The polygon edge by edge: the solved points' edges in series 0, those
 * touching a mirror image in series 1, each dashed where it spans a point
 * without a solution or left out; a dot at each solved vertex. */
static void draw_edges(footprint_fig *f)
{
    const hgv_footprint_shape *sh = &f->sh;
    for (int k = 0; k + 1 < sh->n; k++) {
        double x[2] = {sh->xy[2 * k] / 1e3, sh->xy[2 * k + 2] / 1e3},
               y[2] = {sh->xy[2 * k + 1] / 1e3, sh->xy[2 * k + 3] / 1e3};
        int mirror = sh->source[k] < 0 || sh->source[k + 1] < 0;
        hgv_plot_page_lines(mirror, sh->gap[k] ? 2 : 1, 1.0, 2, x, y);
    }
    int m = 0;
    for (int k = 0; k + 1 < sh->n; k++)
        if (sh->source[k] >= 0) f->x[m] = sh->xy[2 * k] / 1e3, f->y[m++] = sh->xy[2 * k + 1] / 1e3;
    hgv_plot_page_marks(0, m, f->x, f->y, '*');
}

static void draw_footprint(hgv_plot_page *pg, void *ctx)
{
    footprint_fig *f = ctx;
    const hgv_footprint_shape *sh = &f->sh;
    double xlo = 0.0, xhi = 0.0, ylo = 0.0, yhi = 0.0, x0, x1, y0, y1; /* the start shows */
    int gaps = 0, left = 0;
    for (int k = 0; k < sh->n; k++) {
        xlo = fmin(xlo, sh->xy[2 * k] / 1e3), xhi = fmax(xhi, sh->xy[2 * k] / 1e3);
        ylo = fmin(ylo, sh->xy[2 * k + 1] / 1e3), yhi = fmax(yhi, sh->xy[2 * k + 1] / 1e3);
        gaps |= k + 1 < sh->n && sh->gap[k];
    }
    for (int i = 0; i < sh->npoints; i++)
        if (sh->role[i] != HGV_FOOTPRINT_VERTEX && sh->role[i] != HGV_FOOTPRINT_FAILED) {
            left++;
            xlo = fmin(xlo, f->recs[i].downrange / 1e3), xhi = fmax(xhi, f->recs[i].downrange / 1e3);
            ylo = fmin(ylo, f->recs[i].crossrange / 1e3), yhi = fmax(yhi, f->recs[i].crossrange / 1e3);
        }
    hgv_plot_page_legend(pg, sh->slices ? "boundary (slices)" : "boundary", 0);
    if (sh->mirrored) hgv_plot_page_legend(pg, "mirror image", 1);
    if (gaps) hgv_plot_page_legend_dashed(pg, "open edge", 0);
    if (sh->nmarks) hgv_plot_page_legend_symbol(pg, "no solution", -1, "○");
    if (left) hgv_plot_page_legend_symbol(pg, "left out", -1, "□");
    hgv_plot_page_legend_symbol(pg, "start", -1, "×");
    snprintf(f->note[0], sizeof f->note[0], "%s",
             !sh->slices ? "support points: the polygon is inscribed in the convex hull of the reachable set "
                           "(a non-convex stretch is not seen)"
             : sh->mirrored
                 ? "slices: the largest cross-range at each fixed downrange, mirrored; the ends: "
                   "directions 0 and 180 deg"
                 : "slices: the largest and smallest cross-range at each fixed downrange; the ends: "
                   "directions 0 and 180 deg");
    hgv_plot_page_note(pg, f->note[0]);
    if (sh->nfailed || left) {
        snprintf(f->note[1], sizeof f->note[1],
                 "%d point%s without a solution, %d left out (another end point beats it); dashed: the "
                 "boundary there is a guess (table.csv)",
                 sh->nfailed, sh->nfailed == 1 ? "" : "s", left);
        hgv_plot_page_note(pg, f->note[1]);
    }
    hgv_plot_page_layout(pg, &x0, &x1, &y0, &y1);
    PLFLT mx0, mx1, my0, my1;
    plgspa(&mx0, &mx1, &my0, &my1); /* [mm] */
    double pad = 0.06;
    double dx = (xhi - xlo) * pad, dy = (yhi - ylo) * pad;
    xlo -= dx, xhi += dx, ylo -= dy, yhi += dy;
    equal_aspect((x1 - x0) * (mx1 - mx0), (y1 - y0) * (my1 - my0), &xlo, &xhi, &ylo, &yhi);
    hgv_plot_page_axes(x0, x1, y0, y1, xlo, xhi, ylo, yhi, 0, "downrange [km]", "cross-range [km]");
    draw_edges(f);
    for (int k = 0; k < sh->nmarks; k++)
        f->x[k] = sh->marks[2 * k] / 1e3, f->y[k] = sh->marks[2 * k + 1] / 1e3;
    hgv_plot_page_marks(-1, sh->nmarks, f->x, f->y, 'o');
    int m = 0;
    for (int i = 0; i < sh->npoints; i++)
        if (sh->role[i] != HGV_FOOTPRINT_VERTEX && sh->role[i] != HGV_FOOTPRINT_FAILED)
            f->x[m] = f->recs[i].downrange / 1e3, f->y[m++] = f->recs[i].crossrange / 1e3;
    hgv_plot_page_marks(-1, m, f->x, f->y, 's');
    double zero = 0.0;
    hgv_plot_page_marks(-1, 1, &zero, &zero, 'x'); /* the start */
    hgv_plot_page_finish(pg);
}

static hgv_status footprint_plot(const hgv_study *s, const hgv_study_record *recs, const char *out,
                                 const char *ext, hgv_error *err)
{
    footprint_fig f;
    memset(&f, 0, sizeof f);
    f.recs = recs;
    hgv_status st = hgv_footprint_shape_of(s, recs, &f.sh, err);
    if (st) return st;
    size_t cap = 2 * (size_t)s->npoints + 2;
    f.x = hgv_malloc(sizeof(double) * cap);
    f.y = hgv_malloc(sizeof(double) * cap);
    char path[1100], title[300];
    hgv_plot_options o;
    hgv_plot_options_default(&o);
    json_t *m = hgv_study_meta(s);
    snprintf(title, sizeof title, "%s: footprint", json_string_value(json_object_get(m, "problem")));
    json_decref(m);
    o.title = title;
    snprintf(path, sizeof path, "%s/footprint.%s", out, ext);
    if (!f.x || !f.y)
        st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_study_plot", "no memory");
    else if (f.sh.n >= 2 || f.sh.nmarks > 0)
        st = hgv_plot_page_render(path, &o, 6, draw_footprint, &f, err);
    hgv_free(f.x), hgv_free(f.y);
    hgv_footprint_shape_free(&f.sh);
    return st;
}

/* ---- comparisons: the standard trajectory figures ----------------------------------------------- */

/* Series of every converged point: flights flown again, the optimum read
 * from its trajectory CSV (points/NNNN.csv), with its leg boundaries
 * (bnd[k] those of series k). */
static hgv_status compare_series(const hgv_study *s, const hgv_study_record *recs, const char *out,
                                 const hgv_problem *p, hgv_trajectory *tr, hgv_plot_series *ser,
                                 hgv_plot_boundary (*bnd)[HGV_MAX_PHASES], int *n, hgv_error *err)
{
    hgv_status st = HGV_OK;
    *n = 0;
    for (int i = 0; i < s->npoints && st == HGV_OK; i++) {
        if (!recs[i].present || (recs[i].status != HGV_OK && recs[i].status != HGV_ERR_RECHECK)) continue;
        hgv_trajectory *t = &tr[*n];
        hgv_csv_legs legs = {1, {0.0}};
        memset(t, 0, sizeof *t);
        if (s->points[i].action == HGV_STUDY_FLY) {
            st = hgv_study_fly(s, p, i, t, err);
        } else {
            char path[1100];
            hgv_csv_table tab;
            memset(&tab, 0, sizeof tab);
            snprintf(path, sizeof path, "%s/points/%04d.csv", out, i);
            if (hgv_csv_read(path, &tab, NULL) != HGV_OK) { /* no trajectory file here: skip it */
                hgv_csv_free(&tab);
                continue;
            }
            st = hgv_csv_to_trajectory(&tab, path, t, NULL, err);
            if (st == HGV_OK) st = hgv_csv_read_legs(&tab, path, &legs, err);
            hgv_csv_free(&tab);
        }
        ser[*n] = (hgv_plot_series){.label = s->points[i].label,
                                    .traj = t,
                                    .lift_is_alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero),
                                    .boundaries = bnd[*n],
                                    .nboundaries = hgv_plot_boundaries(p, legs.n, legs.end, bnd[*n])};
        if (st == HGV_OK)
            ++*n;
        else
            hgv_trajectory_free(t);
    }
    return st;
}

static hgv_status compare_plots(const hgv_study *s, const hgv_study_record *recs, const char *out,
                                const char *ext, hgv_error *err)
{
    hgv_problem *p = hgv_malloc(sizeof *p);
    hgv_trajectory *tr = hgv_calloc((size_t)s->npoints + 1, sizeof *tr);
    hgv_plot_series *ser = hgv_calloc((size_t)s->npoints + 1, sizeof *ser);
    hgv_plot_boundary(*bnd)[HGV_MAX_PHASES] = hgv_calloc((size_t)s->npoints + 1, sizeof *bnd);
    hgv_status st =
        p && tr && ser && bnd ? HGV_OK : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_study_plot", "no memory");
    int n = 0;
    if (st == HGV_OK) st = hgv_problem_read(s->problem_file, p, err); /* the laws fly the problem again */
    if (st == HGV_OK) st = compare_series(s, recs, out, p, tr, ser, bnd, &n, err);
    hgv_plot_options o;
    hgv_plot_options_default(&o);
    if (st == HGV_OK) {
        hgv_plot_options_problem(&o, p);
    }
    char title[200];
    snprintf(title, sizeof title, "%s: heuristic laws and the optimum", p ? p->name : "");
    o.title = title;
    for (const hgv_plot_figure *fig = hgv_plot_figures(); st == HGV_OK && n > 0 && fig->name; fig++) {
        char path[1100];
        snprintf(path, sizeof path, "%s/%s.%s", out, fig->name, ext);
        st = fig->fn(path, ser, n, &o, err);
    }
    for (int k = 0; k < n; k++)
        hgv_trajectory_free(&tr[k]);
    hgv_free(tr), hgv_free(ser), hgv_free(bnd), hgv_free(p);
    return st;
}

hgv_status hgv_study_plot(const hgv_study *s, const hgv_study_record *recs, const char *out, const char *ext,
                          hgv_error *err)
{
    if (!strcmp(s->kind, "sweep")) return sweep_plots(s, recs, out, ext, err);
    if (!strcmp(s->kind, "footprint")) return footprint_plot(s, recs, out, ext, err);
    if (!strcmp(s->kind, "compare")) return compare_plots(s, recs, out, ext, err);
    return HGV_OK; /* a kind without figures */
}
