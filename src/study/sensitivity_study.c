/* The re-solves of the sensitivity check (sensitivity.h) as study points:
 * the study runner (study_run.c) then gives them worker processes (-j),
 * shards and resume, and writes each as OUT/points/NNNN.json. Every point
 * is its own chain and is re-solved warm from the base optimum
 * (hgv_sens_resolve), never from another point, so its result does not
 * depend on which process or machine ran it. */
#include "study/study_impl.h"
#include "base/clock.h"

#include "hgvopt/sensitivity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *const fd_label[4] = {"fd0", "fd1", "fd2", "fd3"};

/* One point: key at value, labelled. */
static hgv_status add_point(hgv_study *s, const char *key, double value, const char *label, hgv_error *err)
{
    hgv_study_point pt;
    hgv_study_point_init(&pt);
    pt.chain_start = 1;
    snprintf(pt.label, sizeof pt.label, "%s", label);
    hgv_status st = hgv_study_point_set(&pt, key, value, err);
    return st ? st : hgv_study_add(s, &pt, err);
}

/* The settings that decide the points but are not in the study's own
 * fields: the study hash covers the meta, so another directory's is refused. */
static hgv_status set_meta(hgv_study *s, double fd_step, int resolve, double frac, const char *sets,
                           hgv_error *err)
{
    json_t *m = json_pack("{s:f, s:b, s:f, s:s}", "fd_step", fd_step, "resolve", resolve, "frac", frac,
                          "sets", sets ? sets : "");
    char *text = m ? json_dumps(m, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(m);
    hgv_status st = text ? hgv_study_set_meta(s, text, err)
                         : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_sens_study_build", "no memory");
    free(text);
    return st;
}

hgv_status hgv_sens_study_build(hgv_study *s, const hgv_problem *p, const hgv_sens_result *res,
                                double fd_step, int resolve, const char *sets, hgv_error *err)
{
    hgv_status st = hgv_study_init(s, "sensitivity", p, err);
    if (st) return st;
    s->recheck = 0; /* re-solves are not re-flown */
    st = set_meta(s, fd_step, resolve, res->frac, sets, err);
    for (int i = 0; i < res->nparams && !st; i++) {
        const hgv_sens_param *sp = &res->param[i];
        for (int k = 0; k < 4 && fd_step > 0.0 && !st; k++)
            st = add_point(s, sp->key, sp->value * hgv_sens_fd_factor(fd_step, k), fd_label[k], err);
        if (resolve && !st) st = add_point(s, sp->key, sp->value * (1.0 - res->frac), "lo", err);
        if (resolve && !st) st = add_point(s, sp->key, sp->value * (1.0 + res->frac), "hi", err);
    }
    return st;
}

hgv_status hgv_sens_study_eval(void *ctx, const hgv_study *s, const hgv_problem *base, int i,
                               const hgv_colloc_result *warm, hgv_study_record *rec, hgv_entry_solution *sol,
                               hgv_error *err)
{
    (void)base, (void)warm;
    const hgv_sens_study_ctx *c = ctx;
    const hgv_study_override *ov = &s->points[i].ov[0];
    double t0 = hgv_clock_s(), V = NAN, tf = NAN;
    int iters = 0;
    hgv_error e;
    hgv_error_clear(&e);
    memset(sol, 0, sizeof *sol); /* no solution to keep: points do not warm-start each other */
    hgv_study_record_missing(s, i, rec);
    rec->present = 1;
    rec->minimise = c->p->objective == HGV_OBJ_MIN_HEAT_LOAD || c->p->objective == HGV_OBJ_MIN_TIME;
    rec->status = hgv_sens_resolve(c->p, c->scaling, c->s, ov->key, ov->value, &V, &tf, &iters, &e);
    if (rec->status == HGV_ERR_NOMEM) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "%s", e.message);
    if (rec->status != HGV_OK) hgv_error_format(&e, rec->message, sizeof rec->message);
    rec->objective_value = rec->status == HGV_OK ? V : NAN;
    rec->final_time = rec->status == HGV_OK ? tf : NAN;
    rec->iterations = iters;
    rec->solve_time_s = rec->total_time_s = hgv_clock_s() - t0;
    return HGV_OK;
}

/* Index of the point labelled label of parameter key, or -1. */
static int find_point(const hgv_study *s, const char *key, const char *label)
{
    for (int i = 0; i < s->npoints; i++)
        if (!strcmp(s->points[i].ov[0].key, key) && !strcmp(s->points[i].label, label)) return i;
    return -1;
}

/* The FD check of sp when its four points converged. */
static void apply_fd(const hgv_study *s, const hgv_study_record *recs, double h, hgv_sens_param *sp)
{
    double V[4], tf[4];
    int iters = 0, ok = 1;
    for (int k = 0; k < 4; k++) {
        int i = find_point(s, sp->key, fd_label[k]);
        ok = ok && i >= 0 && recs[i].present && recs[i].status == HGV_OK;
        if (!ok) return;
        V[k] = recs[i].objective_value, tf[k] = recs[i].final_time;
        iters += recs[i].iterations;
    }
    hgv_sens_fd_set(sp, h, V, tf, iters);
}

static void apply_side(const hgv_study *s, const hgv_study_record *recs, const char *label, double *V,
                       hgv_status *st, const char *key)
{
    int i = find_point(s, key, label);
    int ok = i >= 0 && recs[i].present;
    *st = ok ? recs[i].status : HGV_ERR_INTERNAL;
    *V = ok && recs[i].status == HGV_OK ? recs[i].objective_value : NAN;
}

void hgv_sens_study_apply(const hgv_study *s, const hgv_study_record *recs, hgv_sens_result *res,
                          int *nmissing)
{
    json_t *m = hgv_study_meta(s);
    double h = json_number_value(json_object_get(m, "fd_step"));
    int resolve = json_is_true(json_object_get(m, "resolve"));
    json_decref(m);
    int missing = 0;
    for (int i = 0; i < s->npoints; i++)
        missing += !recs[i].present;
    for (int i = 0; i < res->nparams; i++) {
        hgv_sens_param *sp = &res->param[i];
        if (h > 0.0) apply_fd(s, recs, h, sp);
        if (!resolve) continue;
        apply_side(s, recs, "lo", &sp->V_lo_solved, &sp->resolve_status_lo, sp->key);
        apply_side(s, recs, "hi", &sp->V_hi_solved, &sp->resolve_status_hi, sp->key);
        sp->has_resolve = 1;
    }
    if (nmissing) *nmissing = missing;
}
