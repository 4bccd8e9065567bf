/* Heuristic against optimal (study.h): every guidance law of laws.h flown
 * in the 3-DOF model under the problem's vehicle, start state and limits,
 * and the problem's optimum, in one table: downrange, cross-range, peaks of
 * heat flux, dynamic pressure and load factor, time, and which limits each
 * violates and by how much.
 *
 * The laws fly from the problem's [initial] state and stop where the
 * optimum ends: at the [final] altitude and speed (their fixed value or
 * lower bound; [simulate]'s floors when [final] leaves them free), so the
 * distances compare like with like (study_record.c, fly_point). Their peaks
 * are over every RK4 step; the optimum's peaks for the violation test are
 * those of its RK4 recheck (its controls re-flown), the same kind of
 * measurement, with the collocation-point peaks alongside. A limit is
 * violated when the peak exceeds it by more than VIOLATION_REL. */
#include "base/alloc.h"
#include "hgvopt/laws.h"
#include "study/study_impl.h"
#include "hgvopt/compare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VIOLATION_REL 1e-6 /* a peak within 1e-6 of its limit is on it, not over it */
#define END_REL 1e-3       /* final altitude / speed off its [final] condition by more: missed */

hgv_status hgv_compare_build(hgv_study *s, const hgv_problem *p, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    if (!p->has_solve)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, "solve",
                                "compare needs a [solve] section for the optimum");
    hgv_status st = hgv_study_init(s, "compare", p, err);
    for (const hgv_law *l = hgv_law_table(); st == HGV_OK && l->name; l++) {
        hgv_study_point pt;
        hgv_study_point_init(&pt);
        pt.action = HGV_STUDY_FLY;
        pt.chain_start = 1;
        snprintf(pt.law, sizeof pt.law, "%s", l->name);
        snprintf(pt.label, sizeof pt.label, "%s", l->name);
        st = hgv_study_add(s, &pt, err);
    }
    hgv_study_point opt;
    hgv_study_point_init(&opt);
    opt.chain_start = 1;
    snprintf(opt.label, sizeof opt.label, "optimal");
    if (st == HGV_OK) st = hgv_study_add(s, &opt, err);
    /* the [final] altitude and speed bounds, for "misses_final" (null = free) */
    json_t *m = json_pack("{s:s, s:s, s:[o, o, o, o]}", "problem", p->name, "objective",
                          hgv_objective_name(p->objective), "final_bounds",
                          hgv_study_json_num(p->xf[HGV_X_H].lo), hgv_study_json_num(p->xf[HGV_X_H].hi),
                          hgv_study_json_num(p->xf[HGV_X_V].lo), hgv_study_json_num(p->xf[HGV_X_V].hi));
    char *text = m ? json_dumps(m, JSON_COMPACT) : NULL;
    json_decref(m);
    if (st == HGV_OK)
        st = text ? hgv_study_set_meta(s, text, err)
                  : hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    free(text);
    if (st) hgv_study_free(s);
    return st;
}

/* ---- violations ------------------------------------------------------------------------------- */

/* The peaks the violation test uses: the flight's, or the optimum's recheck. */
static double test_peak(const hgv_study *s, const hgv_study_record *r, int q)
{
    int opt = s->points[r->index].action != HGV_STUDY_FLY;
    return opt && r->has_recheck ? r->recheck_peak[q] : r->c[q].peak;
}

/* Relative excess of peak over limit (0 when within it or no limit). */
static double excess(const hgv_study *s, const hgv_study_record *r, int q)
{
    double lim = r->c[q].limit, pk = test_peak(s, r, q);
    if (!isfinite(lim) || !isfinite(pk) || pk <= lim * (1.0 + VIOLATION_REL)) return 0.0;
    return pk / lim - 1.0;
}

/* "heat_flux +4.1 %; dynamic_pressure +324 %" or "none". */
static void violations_text(const hgv_study *s, const hgv_study_record *r, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int q = 0; q < HGV_NP; q++) {
        double e = excess(s, r, q);
        if (!(e > 0.0)) continue;
        size_t n = strlen(buf);
        snprintf(buf + n, size - n, "%s%s +%.3g %%", n ? "; " : "", hgv_study_path_key[q], 100.0 * e);
    }
    if (!buf[0]) snprintf(buf, size, "%s", r->present && isfinite(r->c[0].peak) ? "none" : "");
}

/* [final] bounds lo, hi of altitude and speed, from the meta (+-inf when free). */
typedef struct {
    double b[4];
} final_bounds;

static final_bounds read_bounds(const hgv_study *s)
{
    json_t *m = hgv_study_meta(s), *a = json_object_get(m, "final_bounds");
    final_bounds f = {{-INFINITY, INFINITY, -INFINITY, INFINITY}};
    for (int k = 0; k < 4; k++)
        if (json_is_number(json_array_get(a, k))) f.b[k] = json_number_value(json_array_get(a, k));
    json_decref(m);
    return f;
}

/* Final altitude / speed outside the [final] bounds by more than END_REL:
 * "velocity 3012 m/s", else "". */
static void end_text(const final_bounds *fb, const hgv_study_record *r, char *buf, size_t size)
{
    static const int k[2] = {HGV_X_H, HGV_X_V};
    static const char *const name[2] = {"altitude", "velocity"};
    static const double div[2] = {1e3, 1.0};
    static const char *const unit[2] = {"km", "m/s"};
    buf[0] = '\0';
    for (int j = 0; j < 2; j++) {
        double lo = fb->b[2 * j], hi = fb->b[2 * j + 1], v = r->final_state[k[j]];
        double tol = END_REL * fmax(isfinite(lo) ? fabs(lo) : 0.0, isfinite(hi) ? fabs(hi) : 0.0);
        if (!isfinite(v) || (v >= lo - tol && v <= hi + tol)) continue;
        size_t n = strlen(buf);
        snprintf(buf + n, size - n, "%s%s %.4g %s", n ? "; " : "", name[j], v / div[j], unit[j]);
    }
}

/* ---- table and summary ---------------------------------------------------------------------------- */

static void row(FILE *f, const hgv_study *s, const final_bounds *p, const hgv_study_record *r)
{
    const hgv_study_point *pt = &s->points[r->index];
    char viol[256], end[128];
    violations_text(s, r, viol, sizeof viol);
    end_text(p, r, end, sizeof end);
    fprintf(f, "%d,%s,%s,%s,%s,", r->index, pt->label, pt->action == HGV_STUDY_FLY ? "heuristic" : "optimal",
            r->present ? hgv_study_status_token(r->status) : "missing",
            pt->action == HGV_STUDY_FLY ? r->stop_reason : "final-conditions");
    const double v[] = {r->downrange / 1e3,
                        r->crossrange / 1e3,
                        r->final_time,
                        test_peak(s, r, HGV_P_HEAT) / 1e6,
                        test_peak(s, r, HGV_P_QBAR) / 1e3,
                        test_peak(s, r, HGV_P_LOAD),
                        r->final_state[HGV_X_H] / 1e3,
                        r->final_state[HGV_X_V]};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        if (k) fputc(',', f);
        hgv_study_csv_num(f, v[k]);
    }
    for (int q = 0; q < HGV_NP; q++)
        fputc(',', f), hgv_study_csv_num(f, 100.0 * excess(s, r, q));
    fprintf(f, ",%s,%s,", viol, end);
    hgv_study_csv_num(f, r->total_time_s);
    fputc('\n', f);
}

static hgv_status write_table(const char *out, const hgv_study *s, const final_bounds *p,
                              const hgv_study_record *recs, hgv_error *err)
{
    char path[1100];
    hgv_study_text t;
    hgv_status st = hgv_study_path(path, sizeof path, out, "table.csv", err);
    if (st == HGV_OK) st = hgv_study_text_open(&t, err);
    if (st) return st;
    fprintf(t.f,
            "index,case,kind,status,ends_by,downrange_km,crossrange_km,time_s,peak_heat_flux_MW_m2,"
            "peak_dynamic_pressure_kPa,peak_load_factor_g,final_altitude_km,final_velocity_m_s,"
            "heat_flux_excess_percent,dynamic_pressure_excess_percent,load_factor_excess_percent,violates,"
            "misses_final,total_time_s\n");
    for (int i = 0; i < s->npoints; i++)
        row(t.f, s, p, &recs[i]);
    return hgv_study_text_commit(&t, path, err);
}

static json_t *case_json(const hgv_study *s, const final_bounds *p, const hgv_study_record *r)
{
    const hgv_study_point *pt = &s->points[r->index];
    char viol[256], end[128];
    violations_text(s, r, viol, sizeof viol);
    end_text(p, r, end, sizeof end);
    json_t *peak = json_object(), *lim = json_object(), *exc = json_object(), *coll = json_object();
    for (int q = 0; q < HGV_NP; q++) {
        char key[48];
        snprintf(key, sizeof key, "%s_%s", hgv_study_path_key[q], hgv_study_path_unit[q]);
        json_object_set_new(peak, key, hgv_study_json_num(test_peak(s, r, q)));
        json_object_set_new(coll, key, hgv_study_json_num(r->c[q].peak));
        json_object_set_new(lim, key, hgv_study_json_num(r->c[q].limit));
        snprintf(key, sizeof key, "%s_relative", hgv_study_path_key[q]);
        json_object_set_new(exc, key, hgv_study_json_num(excess(s, r, q)));
    }
    json_t *o = json_pack("{s:s, s:s, s:s, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:s, s:s}", "case",
                          pt->label, "kind", pt->action == HGV_STUDY_FLY ? "heuristic" : "optimal", "status",
                          r->present ? hgv_study_status_token(r->status) : "missing", "ends_by",
                          pt->action == HGV_STUDY_FLY ? r->stop_reason : "final-conditions", "downrange_m",
                          hgv_study_json_num(r->downrange), "crossrange_m", hgv_study_json_num(r->crossrange),
                          "time_s", hgv_study_json_num(r->final_time), "final_altitude_m",
                          hgv_study_json_num(r->final_state[HGV_X_H]), "final_velocity_m_s",
                          hgv_study_json_num(r->final_state[HGV_X_V]), "peak", peak, "excess", exc,
                          "violates", viol, "misses_final", end);
    json_object_set_new(o, "limits", lim);
    json_object_set_new(o, "heat_load_J_m2", hgv_study_json_num(r->heat_load));
    if (pt->action != HGV_STUDY_FLY)
        json_object_set_new(o, "collocation_peak", coll);
    else
        json_decref(coll);
    if (r->message[0]) json_object_set_new(o, "message", json_string(r->message));
    return o;
}

static json_t *summary_json(const hgv_study *s, const final_bounds *p, const hgv_study_record *recs)
{
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h);
    json_t *cases = json_array();
    for (int i = 0; i < s->npoints; i++)
        json_array_append_new(cases, case_json(s, p, &recs[i]));
    return json_pack(
        "{s:s, s:s, s:s, s:s, s:o}", "kind", "compare", "file", s->problem_file, "study_hash", h, "note",
        "heuristic laws fly in 3-DOF from the problem's start and stop at its final altitude / speed; "
        "peaks are over every RK4 step (the optimum: its RK4 recheck); a limit is violated when the "
        "peak exceeds it by more than 1e-6 relative",
        "cases", cases);
}

hgv_status hgv_compare_write(const hgv_study *s, const hgv_study_record *recs, const char *out,
                             hgv_error *err)
{
    final_bounds fb = read_bounds(s);
    hgv_status st = write_table(out, s, &fb, recs, err);
    char path[1100];
    if (st == HGV_OK) st = hgv_study_path(path, sizeof path, out, "summary.json", err);
    if (st == HGV_OK) {
        json_t *root = summary_json(s, &fb, recs);
        st = hgv_study_write_json(path, root, err);
        json_decref(root);
    }
    return st;
}
