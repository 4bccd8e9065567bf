/* Study points (study.h): evaluating one point — a solve or a law flight —
 * into a record, and the record as JSON (points/NNNN.json). */
#include "base/alloc.h"
#include "base/clock.h"
#include "base/atomic.h"
#include "hgvopt/laws.h"
#include "study/study_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* A path point is active when its value is within ACTIVE_REL of the limit,
 * or when its multiplier's relative size |dJ/dc_max| c_max / |J| is at
 * least ACTIVE_REL (Ipopt leaves ~1e-9 on inactive ones at tol 1e-8). */
#define ACTIVE_REL 1e-6

const char *const hgv_study_path_key[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};
const char *const hgv_study_path_unit[HGV_NP] = {"W_m2", "Pa", "g"};
static const char *const state_key[HGV_NX] = {"altitude_m",   "longitude_rad",         "latitude_rad",
                                              "velocity_m_s", "flight_path_angle_rad", "heading_rad"};

/* ---- status tokens ----------------------------------------------------------------- */

static const struct {
    hgv_status s;
    const char *token;
} tokens[] = {{HGV_OK, "ok"},
              {HGV_ERR_NOT_CONVERGED, "not-converged"},
              {HGV_ERR_RECHECK, "recheck-failed"},
              {HGV_ERR_INPUT, "bad-input"},
              {HGV_ERR_IO, "io-error"},
              {HGV_ERR_NOMEM, "out-of-memory"},
              {HGV_ERR_EVAL, "evaluation-error"},
              {HGV_ERR_INFEASIBLE, "infeasible"},
              {HGV_ERR_ITERATION_LIMIT, "iteration-limit"},
              {HGV_ERR_SOLVER, "solver-failed"},
              {HGV_ERR_INTERNAL, "internal-error"}};
#define NTOKENS (sizeof tokens / sizeof tokens[0])

const char *hgv_study_status_token(hgv_status s)
{
    for (size_t i = 0; i < NTOKENS; i++)
        if (tokens[i].s == s) return tokens[i].token;
    return "error";
}

static hgv_status status_parse(const char *t)
{
    for (size_t i = 0; t && i < NTOKENS; i++)
        if (!strcmp(tokens[i].token, t)) return tokens[i].s;
    return HGV_ERR_INTERNAL;
}

/* ---- records from a solution ---------------------------------------------------------- */

void hgv_study_record_missing(const hgv_study *s, int i, hgv_study_record *rec)
{
    memset(rec, 0, sizeof *rec);
    rec->index = i;
    hgv_study_point_hash(s, i, rec->hash);
    rec->status = HGV_ERR_INTERNAL;
    rec->warm_from = rec->implied_by = -1;
    rec->objective_value = rec->downrange = rec->crossrange = rec->final_time = rec->heat_load = NAN;
    rec->zone_clearance = NAN;
    rec->recheck_error = rec->recheck_path_excess = NAN;
    for (int k = 0; k < HGV_NX; k++)
        rec->final_state[k] = rec->dJ_dinitial[k] = rec->dJ_dfinal[k] = NAN;
    for (int q = 0; q < HGV_NP; q++) {
        hgv_study_constraint *c = &rec->c[q];
        c->limit = INFINITY;
        c->peak = c->active_start = c->active_end = c->dJ_dlimit = NAN;
        rec->recheck_peak[q] = NAN;
    }
    rec->solve_time_s = rec->total_time_s = NAN;
}

static int is_active(double value, double mult, double limit, double J)
{
    double scale = fabs(J) > 0.0 ? fabs(J) : 1.0;
    return value >= limit * (1.0 - ACTIVE_REL) || fabs(mult) * limit >= ACTIVE_REL * scale;
}

/* Activity, span and dJ/d(limit) of path constraint column j (quantity q). */
static void constraint_from(const hgv_entry_solution *sol, int j, hgv_study_constraint *c)
{
    const hgv_colloc_result *r = &sol->r;
    c->dJ_dlimit = 0.0;
    for (int p = 0; p < r->npoints; p++) {
        double v = r->path[(size_t)p * r->npath + j], m = r->path_mult[(size_t)p * r->npath + j];
        c->dJ_dlimit += m; /* a limit shared by every point: dJ/dc_max = sum of the point sensitivities */
        if (!is_active(v, m, c->limit, r->objective)) continue;
        if (!c->active_points++) c->active_start = r->t[p];
        c->active_end = r->t[p];
    }
}

static void record_from_solution(const hgv_entry_solution *sol, hgv_study_record *rec)
{
    const hgv_colloc_result *r = &sol->r;
    snprintf(rec->ipopt_status, sizeof rec->ipopt_status, "%s",
             r->ipopt_status_name ? r->ipopt_status_name : "");
    rec->iterations = sol->mesh.iterations_total; /* every solve, the coarse start's too (mesh.h) */
    rec->objective_value = sol->objective_value;
    rec->downrange = sol->downrange;
    rec->crossrange = sol->crossrange;
    rec->final_time = r->tf;
    rec->heat_load = sol->heat_load;
    rec->zone_clearance = INFINITY;
    for (int z = 0; z < sol->nzones; z++)
        rec->zone_clearance = fmin(rec->zone_clearance, sol->zone_clearance[z]);
    const double *xf = r->x + (size_t)(r->npoints - 1) * r->nx;
    for (int k = 0; k < HGV_NX; k++) {
        rec->final_state[k] = xf[k];
        rec->dJ_dinitial[k] = r->x_bound_mult[k];
        rec->dJ_dfinal[k] = r->x_bound_mult[(size_t)(r->npoints - 1) * r->nx + k];
    }
    for (int q = 0; q < HGV_NP; q++) {
        rec->c[q].limit = sol->limit[q];
        rec->c[q].peak = sol->peak[q];
    }
    for (int j = 0; j < sol->npath; j++)
        constraint_from(sol, j, &rec->c[sol->path_quantity[j]]);
    rec->solve_time_s = sol->mesh.solve_time_s;
    rec->has_recheck = sol->has_recheck;
    if (!sol->has_recheck) return;
    rec->recheck_passed = sol->recheck.passed;
    rec->recheck_error = sol->recheck.relative_error;
    rec->recheck_path_excess = sol->recheck.max_path_violation;
    for (int q = 0; q < HGV_NP; q++)
        rec->recheck_peak[q] = sol->recheck.peak[q];
}

static void set_message(hgv_study_record *rec, const hgv_error *err)
{
    hgv_error_format(err, rec->message, sizeof rec->message); /* cut to the record's size */
}

/* ---- evaluation --------------------------------------------------------------------------- */

/* 1 when q's objective is minimised (entry.h: min-heat-load, min-time). */
static int minimised(const hgv_problem *q)
{
    return q->objective == HGV_OBJ_MIN_HEAT_LOAD || q->objective == HGV_OBJ_MIN_TIME;
}

/* After an infeasible point of its chain a point is likely infeasible too:
 * Ipopt then turns to its restoration phase sooner (expect_infeasible_problem;
 * results/bench/solver-options.md), unless the problem file sets it. */
static void expect_infeasible(hgv_problem *q)
{
    for (int k = 0; k < q->nsolver_options; k++)
        if (!strcmp(q->solver_options[k].name, "expect_infeasible_problem")) return;
    if (q->nsolver_options >= HGV_MAX_SOLVER_OPTIONS) return;
    hgv_solver_option *o = &q->solver_options[q->nsolver_options++];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "expect_infeasible_problem");
    o->type = HGV_OPT_STR;
    snprintf(o->sval, sizeof o->sval, "yes");
}

static hgv_status solve_point(const hgv_study *s, const hgv_study_point *pt, hgv_problem *q,
                              const hgv_colloc_result *warm, hgv_study_record *rec, hgv_entry_solution *sol)
{
    hgv_entry_options o;
    hgv_entry_options_default(q, &o);
    o.method = s->method;
    o.intervals = s->intervals;
    o.guess = s->guess;
    o.recheck = s->recheck;
    o.warm = warm;
    o.warm_multipliers = s->warm_multipliers;
    if (pt->action == HGV_STUDY_DIRECTION || pt->action == HGV_STUDY_SLICE) {
        q->objective = HGV_OBJ_MAX_DOWNRANGE; /* range scales; the weights replace it (entry.h) */
        o.has_direction = 1;
        o.direction = pt->direction;
        o.has_downrange = pt->action == HGV_STUDY_SLICE;
        o.downrange = pt->downrange;
    }
    hgv_error err;
    hgv_error_clear(&err);
    rec->minimise = minimised(q);
    rec->status = hgv_entry_solve(q, &o, sol, &err);
    if (rec->status != HGV_OK) set_message(rec, &err);
    if (sol->r.npoints > 0) record_from_solution(sol, rec);
    return rec->status == HGV_ERR_NOMEM ? HGV_ERR_NOMEM : HGV_OK;
}

/* The problem's objective measured on a flight (NAN for the heat load,
 * which the simulator does not integrate). */
static double flight_objective(const hgv_problem *q, const hgv_study_record *rec)
{
    switch (q->objective) {
    case HGV_OBJ_MAX_DOWNRANGE:
        return rec->downrange;
    case HGV_OBJ_MAX_CROSSRANGE:
        return rec->crossrange;
    case HGV_OBJ_MIN_TIME:
    case HGV_OBJ_MAX_TIME:
        return rec->final_time;
    case HGV_OBJ_MAX_VELOCITY:
        return rec->final_state[HGV_X_V];
    case HGV_OBJ_MIN_HEAT_LOAD:
        break;
    }
    return NAN;
}

static const char *stop_token(hgv_stop_reason r)
{
    return r == HGV_STOP_ALTITUDE   ? "altitude"
           : r == HGV_STOP_VELOCITY ? "velocity"
           : r == HGV_STOP_TIME     ? "time"
                                    : "none";
}

/* Fly law in 3-DOF from q's start, stopping where the optimum ends: at the
 * final altitude / speed (fixed value or lower bound) when [final] sets
 * them, else at [simulate]'s floors; for at most the final-time upper
 * bound (or [simulate] max_time). q is modified (3-DOF mode). */
static hgv_status fly(hgv_problem *q, const char *name, hgv_trajectory *traj, hgv_sim_result *res,
                      hgv_error *err)
{
    const hgv_law *law = hgv_law_find(name);
    if (!law) return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_fly", "unknown law '%s'", name);
    q->sim_model = HGV_SIM_3DOF; /* the laws read the problem: fly it as 3-DOF */
    hgv_sim_options o = hgv_problem_sim_options(q);
    o.model = HGV_SIM_3DOF;
    if (isfinite(q->xf[HGV_X_H].lo)) o.min_altitude = q->xf[HGV_X_H].lo;
    if (isfinite(q->xf[HGV_X_V].lo)) o.min_velocity = q->xf[HGV_X_V].lo;
    if (q->has_solve && isfinite(q->final_time.hi)) o.max_time = q->final_time.hi;
    hgv_law_context lc = hgv_problem_law_context(q);
    return hgv_sim_run(&q->model, &o, q->x0, law->fn, &lc, traj, res, err);
}

hgv_status hgv_study_fly(const hgv_study *s, const hgv_problem *base, int i, hgv_trajectory *traj,
                         hgv_error *err)
{
    if (i < 0 || i >= s->npoints || s->points[i].action != HGV_STUDY_FLY)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "point %d is not a law flight", i);
    hgv_problem *q = hgv_malloc(sizeof *q);
    if (!q) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for the problem copy");
    hgv_status st = hgv_study_point_problem(s, base, i, q, err);
    if (st == HGV_OK) st = fly(q, s->points[i].law, traj, NULL, err);
    hgv_free(q);
    return st;
}

static hgv_status fly_point(const hgv_study_point *pt, hgv_problem *q, hgv_study_record *rec)
{
    hgv_error err;
    hgv_sim_result res;
    double t0 = hgv_clock_s();
    rec->status = fly(q, pt->law, NULL, &res, &err);
    rec->solve_time_s = hgv_clock_s() - t0;
    if (rec->status != HGV_OK) {
        set_message(rec, &err);
        return rec->status == HGV_ERR_NOMEM ? HGV_ERR_NOMEM : HGV_OK;
    }
    snprintf(rec->stop_reason, sizeof rec->stop_reason, "%s", stop_token(res.reason));
    hgv_sim_range(&q->model, HGV_SIM_3DOF, q->x0, res.final.x, &rec->downrange, &rec->crossrange);
    rec->final_time = res.final.t;
    rec->heat_load = res.heat_load;
    for (int k = 0; k < HGV_NX; k++)
        rec->final_state[k] = res.final.x[k];
    for (int k = 0; k < HGV_NP; k++) {
        rec->c[k].limit = q->limit[k];
        rec->c[k].peak = res.peak[k]; /* over every RK4 step */
    }
    rec->minimise = minimised(q);
    rec->objective_value = flight_objective(q, rec);
    return HGV_OK;
}

hgv_status hgv_study_eval(const hgv_study *s, const hgv_problem *base, int i, const hgv_colloc_result *warm,
                          hgv_study_record *rec, hgv_entry_solution *sol, hgv_error *err)
{
    return hgv_study_eval_after(s, base, i, warm, 0, rec, sol, err);
}

hgv_status hgv_study_eval_after(const hgv_study *s, const hgv_problem *base, int i, const hgv_colloc_result *warm,
                                int after_infeasible, hgv_study_record *rec, hgv_entry_solution *sol,
                                hgv_error *err)
{
    double t0 = hgv_clock_s();
    hgv_entry_solution local;
    if (!sol) sol = &local;
    memset(sol, 0, sizeof *sol);
    hgv_study_record_missing(s, i, rec);
    rec->present = 1;
    hgv_problem *q = hgv_malloc(sizeof *q);
    if (!q) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for the problem copy");
    hgv_error perr;
    hgv_status st = HGV_OK;
    rec->status = hgv_study_point_problem(s, base, i, q, &perr);
    if (rec->status != HGV_OK)
        set_message(rec, &perr);
    else if (s->points[i].action == HGV_STUDY_FLY)
        st = fly_point(&s->points[i], q, rec);
    else {
        if (after_infeasible) expect_infeasible(q);
        st = solve_point(s, &s->points[i], q, warm, rec, sol);
    }
    hgv_free(q);
    if (sol == &local) hgv_entry_solution_free(&local);
    rec->total_time_s = hgv_clock_s() - t0;
    if (st) hgv_error_set(err, st, __func__, "point %d: out of memory", i);
    return st;
}

/* The path limits of point i's problem and whether its objective is
 * minimised; non-zero when the problem cannot be built (a bad point: then
 * solved, to say why). */
static int point_limits(const hgv_study *s, const hgv_problem *base, int i, double limit[HGV_NP], int *minimise)
{
    hgv_problem *q = hgv_malloc(sizeof *q);
    hgv_error err;
    int bad = !q || hgv_study_point_problem(s, base, i, q, &err);
    if (!bad) {
        for (int c = 0; c < HGV_NP; c++)
            limit[c] = q->limit[c];
        *minimise = minimised(q);
    }
    hgv_free(q);
    return bad;
}

int hgv_study_record_implied(const hgv_study *s, const hgv_problem *base, int i, int k, hgv_study_record *rec)
{
    double t0 = hgv_clock_s(), limit[HGV_NP];
    int minimise;
    if (point_limits(s, base, i, limit, &minimise)) return 0;
    hgv_study_record_missing(s, i, rec);
    rec->present = 1;
    rec->status = HGV_ERR_INFEASIBLE;
    rec->implied_by = k;
    rec->iterations = 0;
    rec->minimise = minimise;
    for (int c = 0; c < HGV_NP; c++)
        rec->c[c].limit = limit[c];
    char diff[300] = "";
    size_t n = 0;
    const hgv_study_point *a = &s->points[i], *b = &s->points[k];
    for (int j = 0; j < a->noverrides && n < sizeof diff; j++)
        if (a->ov[j].value != b->ov[j].value)
            n += (size_t)snprintf(diff + n, sizeof diff - n, "%s%s %.6g here, %.6g there", n ? "; " : "",
                                  a->ov[j].key, a->ov[j].value, b->ov[j].value);
    snprintf(rec->message, sizeof rec->message,
             "infeasible, not solved: point %d of this chain is infeasible and this point's path limits "
             "are as tight or tighter (%s), so no trajectory meets them (--solve-every-point solves it)",
             k, n ? diff : "the same problem");
    rec->solve_time_s = 0.0;
    rec->total_time_s = hgv_clock_s() - t0;
    return 1;
}

int hgv_study_record_same(const hgv_study *s, const hgv_problem *base, int i, const hgv_study_record *k,
                          hgv_study_record *rec)
{
    int differs[HGV_NP], tighter, minimise;
    double limit[HGV_NP];
    if (!k->present || k->status != HGV_OK || k->implied_by >= 0 || hgv_problem_nlegs(base) > 1 ||
        !hgv_study_limits_differ(s, i, k->index, differs, &tighter)) /* legs: limits of their own */
        return 0;
    double t0 = hgv_clock_s();
    if (point_limits(s, base, i, limit, &minimise)) return 0;
    for (int q = 0; q < HGV_NP; q++) {
        const hgv_study_constraint *c = &k->c[q]; /* inactive there, and below this point's limit too */
        if (differs[q] && (c->active_points || !(c->peak < limit[q] * (1.0 - ACTIVE_REL)) ||
                           (k->has_recheck && !(k->recheck_peak[q] <= limit[q]))))
            return 0;
    }
    *rec = *k;
    rec->index = i;
    hgv_study_point_hash(s, i, rec->hash);
    rec->implied_by = k->index;
    rec->warm_from = -1;
    rec->iterations = 0;
    if (k->has_recheck) rec->recheck_path_excess = 0.0;
    for (int q = 0; q < HGV_NP; q++) {
        rec->c[q].limit = limit[q];
        if (k->has_recheck && isfinite(limit[q]) && limit[q] > 0.0) /* as the recheck measures it */
            rec->recheck_path_excess = fmax(rec->recheck_path_excess, rec->recheck_peak[q] / limit[q] - 1.0);
    }
    snprintf(rec->message, sizeof rec->message,
             "not solved: the optimum of point %d, where the path limits that differ are inactive and "
             "this point's do not cut it either (--solve-every-point solves it)",
             k->index);
    rec->solve_time_s = 0.0;
    rec->total_time_s = hgv_clock_s() - t0;
    return 1;
}

/* ---- JSON ------------------------------------------------------------------------------------ */

json_t *hgv_study_json_num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}
#define NUM hgv_study_json_num

static json_t *states_json(const double v[HGV_NX])
{
    json_t *o = json_object();
    for (int k = 0; k < HGV_NX; k++)
        json_object_set_new(o, state_key[k], NUM(v[k]));
    return o;
}

static json_t *constraints_json(const hgv_study_record *r)
{
    json_t *o = json_object();
    for (int q = 0; q < HGV_NP; q++) {
        const hgv_study_constraint *c = &r->c[q];
        char lim[40], peak[40], dj[48], rpk[48];
        snprintf(lim, sizeof lim, "limit_%s", hgv_study_path_unit[q]);
        snprintf(peak, sizeof peak, "peak_%s", hgv_study_path_unit[q]);
        snprintf(rpk, sizeof rpk, "recheck_peak_%s", hgv_study_path_unit[q]);
        snprintf(dj, sizeof dj, "dJ_dlimit_per_%s", hgv_study_path_unit[q]);
        json_object_set_new(o, hgv_study_path_key[q],
                            json_pack("{s:o, s:o, s:o, s:i, s:o, s:o, s:o}", lim, NUM(c->limit), peak,
                                      NUM(c->peak), rpk, NUM(r->recheck_peak[q]), "active_points",
                                      c->active_points, "active_start_s", NUM(c->active_start),
                                      "active_end_s", NUM(c->active_end), dj, NUM(c->dJ_dlimit)));
    }
    return o;
}

static json_t *record_json(const hgv_study *s, const hgv_study_record *r)
{
    const hgv_study_point *pt = &s->points[r->index];
    json_t *ov = json_object();
    for (int k = 0; k < pt->noverrides; k++)
        json_object_set_new(ov, pt->ov[k].key, json_real(pt->ov[k].value));
    json_t *o =
        json_pack("{s:i, s:s, s:s, s:o, s:s, s:s, s:s, s:i, s:i, s:b}", "index", r->index, "hash", r->hash,
                  "label", pt->label, "overrides", ov, "status", hgv_study_status_token(r->status), "message",
                  r->message, "ipopt_status", r->ipopt_status, "iterations", r->iterations, "warm_from",
                  r->warm_from, "minimise", r->minimise);
    if (r->implied_by >= 0) json_object_set_new(o, "implied_by", json_integer(r->implied_by));
    json_object_set_new(o, "objective_value", NUM(r->objective_value));
    json_object_set_new(o, "downrange_m", NUM(r->downrange));
    json_object_set_new(o, "crossrange_m", NUM(r->crossrange));
    json_object_set_new(o, "final_time_s", NUM(r->final_time));
    json_object_set_new(o, "heat_load_J_m2", NUM(r->heat_load));
    json_object_set_new(o, "stop_reason", json_string(r->stop_reason));
    if (!isnan(r->zone_clearance)) /* a number with zones, "none" without */
        json_object_set_new(o, "zone_clearance_m",
                            isinf(r->zone_clearance) ? json_string("none") : json_real(r->zone_clearance));
    json_object_set_new(o, "final", states_json(r->final_state));
    json_object_set_new(o, "constraints", constraints_json(r));
    json_object_set_new(o, "dJ_dinitial", states_json(r->dJ_dinitial));
    json_object_set_new(o, "dJ_dfinal", states_json(r->dJ_dfinal));
    json_object_set_new(o, "recheck",
                        json_pack("{s:b, s:b, s:o, s:o}", "ran", r->has_recheck, "passed", r->recheck_passed,
                                  "relative_error", NUM(r->recheck_error), "max_path_violation",
                                  NUM(r->recheck_path_excess)));
    json_object_set_new(
        o, "timing",
        json_pack("{s:o, s:o}", "solve_s", NUM(r->solve_time_s), "total_s", NUM(r->total_time_s)));
    return o;
}

/* The checksum a record carries: the hash of its content (every key but
 * "checksum", in order) as compact JSON with 17 digits, the form that
 * reads back to the same text. A record cut short, edited or holding
 * only some keys does not match and is redone. */
static int record_checksum(json_t *o, char out[HGV_STUDY_HASH_LEN])
{
    json_t *c = json_object_get(o, "checksum");
    json_incref(c);
    json_object_del(o, "checksum");
    char *text = json_dumps(o, JSON_COMPACT | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17));
    if (c) json_object_set_new(o, "checksum", c);
    if (!text) return -1;
    hgv_study_text_hash(text, out);
    free(text);
    return 0;
}

hgv_status hgv_study_record_write(const char *path, const hgv_study *s, const hgv_study_record *rec,
                                  hgv_error *err)
{
    if (rec->index < 0 || rec->index >= s->npoints)
        return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "record %d is no point of this %d-point study",
                             rec->index, s->npoints);
    json_t *root = record_json(s, rec);
    char sum[HGV_STUDY_HASH_LEN];
    if (!root || record_checksum(root, sum)) {
        json_decref(root);
        return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the record %s", path);
    }
    json_object_set_new(root, "checksum", json_string(sum));
    hgv_status st = hgv_study_write_json(path, root, err);
    json_decref(root);
    return st;
}

/* ---- reading ---------------------------------------------------------------------------------- */

/* Number at o[key] (null or absent: NAN). */
static double get_num(json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static void get_str(json_t *o, const char *key, char *buf, size_t size)
{
    const char *v = json_string_value(json_object_get(o, key));
    snprintf(buf, size, "%s", v ? v : "");
}

static void states_from(json_t *o, double v[HGV_NX])
{
    for (int k = 0; k < HGV_NX; k++)
        v[k] = get_num(o, state_key[k]);
}

static void constraints_from(json_t *o, hgv_study_record *r)
{
    for (int q = 0; q < HGV_NP; q++) {
        json_t *c = json_object_get(o, hgv_study_path_key[q]);
        char key[48];
        hgv_study_constraint *k = &r->c[q];
        snprintf(key, sizeof key, "limit_%s", hgv_study_path_unit[q]);
        k->limit = get_num(c, key);
        if (isnan(k->limit)) k->limit = INFINITY; /* JSON has no infinity: null = no limit */
        snprintf(key, sizeof key, "peak_%s", hgv_study_path_unit[q]);
        k->peak = get_num(c, key);
        snprintf(key, sizeof key, "recheck_peak_%s", hgv_study_path_unit[q]);
        r->recheck_peak[q] = get_num(c, key);
        snprintf(key, sizeof key, "dJ_dlimit_per_%s", hgv_study_path_unit[q]);
        k->dJ_dlimit = get_num(c, key);
        k->active_points = (int)json_integer_value(json_object_get(c, "active_points"));
        k->active_start = get_num(c, "active_start_s");
        k->active_end = get_num(c, "active_end_s");
    }
}

static void record_from_json(json_t *o, hgv_study_record *r)
{
    char tok[48];
    get_str(o, "status", tok, sizeof tok);
    r->status = status_parse(tok);
    get_str(o, "message", r->message, sizeof r->message);
    get_str(o, "ipopt_status", r->ipopt_status, sizeof r->ipopt_status);
    get_str(o, "stop_reason", r->stop_reason, sizeof r->stop_reason);
    r->iterations = (int)json_integer_value(json_object_get(o, "iterations"));
    r->warm_from = (int)json_integer_value(json_object_get(o, "warm_from"));
    json_t *ib = json_object_get(o, "implied_by"); /* only in the records of implied points */
    r->implied_by = json_is_integer(ib) ? (int)json_integer_value(ib) : -1;
    r->minimise = json_is_true(json_object_get(o, "minimise"));
    r->objective_value = get_num(o, "objective_value");
    r->downrange = get_num(o, "downrange_m");
    r->crossrange = get_num(o, "crossrange_m");
    r->final_time = get_num(o, "final_time_s");
    r->heat_load = get_num(o, "heat_load_J_m2"); /* NAN in records written before it was kept */
    json_t *zc = json_object_get(o, "zone_clearance_m");
    r->zone_clearance = json_is_string(zc) ? INFINITY : get_num(o, "zone_clearance_m");
    states_from(json_object_get(o, "final"), r->final_state);
    states_from(json_object_get(o, "dJ_dinitial"), r->dJ_dinitial);
    states_from(json_object_get(o, "dJ_dfinal"), r->dJ_dfinal);
    constraints_from(json_object_get(o, "constraints"), r);
    json_t *rc = json_object_get(o, "recheck");
    r->has_recheck = json_is_true(json_object_get(rc, "ran"));
    r->recheck_passed = json_is_true(json_object_get(rc, "passed"));
    r->recheck_error = get_num(rc, "relative_error");
    r->recheck_path_excess = get_num(rc, "max_path_violation");
    json_t *tm = json_object_get(o, "timing");
    r->solve_time_s = get_num(tm, "solve_s");
    r->total_time_s = get_num(tm, "total_s");
}

hgv_status hgv_study_record_read(const char *path, hgv_study_record *rec, hgv_error *err)
{
    json_error_t je;
    json_t *o = hgv_atomic_load_json(path, &je); /* a FIFO or device at the path is no record */
    if (!json_is_object(o)) {
        json_decref(o);
        return hgv_error_set(err, HGV_ERR_IO, __func__, "cannot read the record %s: %s", path, je.text);
    }
    char sum[HGV_STUDY_HASH_LEN];
    const char *had = json_string_value(json_object_get(o, "checksum"));
    if (!had || record_checksum(o, sum) || strcmp(had, sum)) {
        json_decref(o);
        return hgv_error_set(err, HGV_ERR_IO, __func__, "the record %s is damaged (checksum)", path);
    }
    memset(rec, 0, sizeof *rec);
    rec->index = (int)json_integer_value(json_object_get(o, "index"));
    get_str(o, "hash", rec->hash, sizeof rec->hash);
    record_from_json(o, rec);
    rec->present = 1;
    json_decref(o);
    return HGV_OK;
}

hgv_status hgv_study_record_valid(const char *path, const hgv_study *s, int i, hgv_study_record *rec,
                                  hgv_error *err)
{
    (void)err;
    hgv_study_record r;
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_point_hash(s, i, h);
    if (hgv_study_record_read(path, &r, NULL) != HGV_OK || r.index != i || strcmp(r.hash, h)) return HGV_OK;
    *rec = r;
    return HGV_OK;
}
