/* Output of a re-entry solve (entry.h): the summary JSON, the trajectory
 * CSV (one row per collocation point) and the re-flown trajectory CSV
 * (every RK4 step of the recheck's flight). Keys and columns carry their
 * unit as a suffix; files are written atomically through base/atomic.h. */
#include "hgvopt/entry.h"
#include "hgvopt/report.h"
#include "base/alloc.h"
#include "base/atomic.h"
#include "base/path.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)

static const char *const path_key[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};
static const char *const path_unit[HGV_NP] = {"W_m2", "Pa", "g"};

/* A JSON number, or null when v is not finite (JSON has no inf / nan). */
static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* "ok", "not-converged", ...: the outcome as a token. */
static const char *status_token(hgv_status s)
{
    switch (s) {
    case HGV_OK:
        return "ok";
    case HGV_ERR_NOT_CONVERGED:
        return "not-converged";
    case HGV_ERR_RECHECK:
        return "recheck-failed";
    case HGV_ERR_INFEASIBLE:
        return "infeasible";
    case HGV_ERR_ITERATION_LIMIT:
        return "iteration-limit";
    case HGV_ERR_EVAL:
        return "evaluation-error";
    case HGV_ERR_SOLVER:
        return "solver-failed";
    default:
        return "error";
    }
}

static const double *final_state(const hgv_entry_solution *s)
{
    return s->x + (size_t)(s->r.npoints - 1) * HGV_NX;
}

static json_t *final_json(const hgv_entry_solution *s)
{
    const double *x = final_state(s);
    json_t *o = json_object();
    json_object_set_new(o, "time_s", num(s->r.tf));
    json_object_set_new(o, "altitude_m", num(x[HGV_X_H]));
    json_object_set_new(o, "velocity_m_s", num(x[HGV_X_V]));
    json_object_set_new(o, "flight_path_angle_deg", num(x[HGV_X_GAMMA] * DEG));
    json_object_set_new(o, "heading_deg", num(x[HGV_X_PSI] * DEG));
    json_object_set_new(o, "latitude_deg", num(x[HGV_X_PHI] * DEG));
    json_object_set_new(o, "longitude_deg", num(x[HGV_X_THETA] * DEG));
    json_object_set_new(o, "downrange_m", num(s->downrange));
    json_object_set_new(o, "crossrange_m", num(s->crossrange));
    return o;
}

/* {"heat_flux_W_m2": v[0], "dynamic_pressure_Pa": v[1], "load_factor_g": v[2]} */
static json_t *path_json(const double v[HGV_NP], const char *suffix_override)
{
    json_t *o = json_object();
    for (int q = 0; q < HGV_NP; q++) {
        char key[48];
        snprintf(key, sizeof key, "%s_%s", path_key[q], suffix_override ? suffix_override : path_unit[q]);
        json_object_set_new(o, key, num(v[q]));
    }
    return o;
}

static json_t *recheck_json(const hgv_problem *p, const hgv_recheck *rc)
{
    json_t *o = json_object();
    json_object_set_new(o, "passed", json_boolean(rc->passed));
    json_object_set_new(o, "step_s", num(rc->step));
    json_object_set_new(o, "downrange_error_m", num(rc->downrange_error));
    json_object_set_new(o, "crossrange_error_m", num(rc->crossrange_error));
    json_object_set_new(o, "altitude_error_m", num(rc->altitude_error));
    json_object_set_new(o, "velocity_error_m_s", num(rc->velocity_error));
    json_object_set_new(o, "flight_path_angle_error_deg", num(rc->flight_path_angle_error * DEG));
    json_object_set_new(o, "heading_error_deg", num(rc->heading_error * DEG));
    json_object_set_new(o, "relative_error", num(rc->relative_error));
    json_object_set_new(o, "tolerance", num(p->recheck_tolerance));
    json_object_set_new(o, "max_path_violation", num(rc->max_path_violation));
    json_object_set_new(o, "path_tolerance", num(p->recheck_path_tolerance));
    json_object_set_new(o, "path_violation", path_json(rc->path_violation, "relative"));
    json_object_set_new(o, "peak", path_json(rc->peak, NULL));
    json_object_set_new(o, "heat_load_J_m2", num(rc->heat_load));
    double limit[HGV_NU];
    hgv_problem_rate_limits(p, limit);
    int alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
    double lu = alpha ? DEG : 1.0;
    json_object_set_new(o, "peak_rate",
                        json_pack("{s:o, s:o, s:o, s:o}", "bank_deg_s", num(rc->peak_rate[HGV_U_BANK] * DEG),
                                  "bank_limit_deg_s", num(limit[HGV_U_BANK] * DEG),
                                  alpha ? "angle_of_attack_deg_s" : "lift_coefficient_1_s",
                                  num(rc->peak_rate[HGV_U_LIFT] * lu),
                                  alpha ? "angle_of_attack_limit_deg_s" : "lift_coefficient_limit_1_s",
                                  num(limit[HGV_U_LIFT] * lu)));
    json_object_set_new(o, "rate_violation", num(rc->rate_violation));
    return o;
}

/* Solve and evaluation times over every Ipopt solve (coarse start, mesh
 * passes: mesh.h; 0 when none ran). */
static json_t *timing_json(const hgv_entry_solution *s)
{
    double solve = s->mesh.solve_time_s, eval = s->mesh.eval_time_s;
    json_t *o = json_object();
    json_object_set_new(o, "solve_time_s", num(solve));
    json_object_set_new(o, "eval_time_s", num(eval));
    json_object_set_new(o, "ipopt_time_s", num(solve - eval));
    json_object_set_new(o, "setup_time_s", num(s->setup_time_s));
    json_object_set_new(o, "recheck_time_s", num(s->recheck_time_s));
    return o;
}

/* 1 unless r is an hp mesh: a Radau interval of another degree than the method's. */
static int uniform_degree(const hgv_colloc_result *r)
{
    for (int k = 0; k < r->intervals; k++)
        if (hgv_colloc_result_degree(r, k) != hgv_method_degree(r->method)) return 0;
    return 1;
}

/* "interval_degrees": each interval's Radau degree (hp meshes only). */
static json_t *degrees_json(const hgv_colloc_result *r)
{
    json_t *a = json_array();
    for (int k = 0; a && k < r->intervals; k++) json_array_append_new(a, json_integer(hgv_colloc_result_degree(r, k)));
    return a;
}

/* "mesh": one entry per solve (mesh.h); time_s is a timing field. */
static json_t *mesh_json(const hgv_mesh_history *h)
{
    json_t *a = json_array();
    for (int k = 0; k < h->npasses; k++) {
        const hgv_mesh_pass *ps = &h->pass[k];
        json_t *e =
            json_pack("{s:i, s:i, s:i, s:o, s:i, s:i, s:s, s:o}", "pass", ps->pass, "intervals", ps->intervals,
                      "points", ps->points, "max_error", num(ps->max_error), "worst_interval", ps->worst, "iterations",
                      ps->iterations, "status", status_token(ps->status), "time_s", num(ps->time_s));
        json_array_append_new(a, e ? e : json_null());
    }
    return a;
}

/* "coarse_start": the stages before the first mesh (mesh.h), whether it
 * started from them; time_s is a timing field. */
static json_t *coarse_json(const hgv_entry_solution *s)
{
    const hgv_mesh_history *h = &s->mesh;
    json_t *a = json_array();
    for (int k = 0; k < h->nstages; k++) {
        const hgv_mesh_pass *ps = &h->stage[k];
        json_t *e = json_pack("{s:i, s:i, s:s, s:o}", "intervals", ps->intervals, "iterations", ps->iterations,
                              "status", status_token(ps->status), "time_s", num(ps->time_s));
        json_array_append_new(a, e ? e : json_null());
    }
    return json_pack("{s:b, s:o}", "used", h->stages_used, "stages", a);
}

/* "diagnosis" of a failure (entry.h), null on success. */
static json_t *diagnosis_json(const hgv_entry_diagnosis *d)
{
    if (d->stage == HGV_DIAG_NONE) return json_null();
    json_t *relax = json_array();
    for (int k = 0; k < d->nrelax; k++) {
        const hgv_entry_relaxation *x = &d->relax[k];
        json_array_append_new(relax, json_pack("{s:s, s:o, s:o, s:s, s:o, s:s}", "key", x->key, "value",
                                               num(x->value), "current", num(x->current), "unit", x->unit,
                                               "time_s", num(x->time), "text", x->text));
    }
    return json_pack("{s:s, s:s, s:o, s:o, s:o, s:o, s:s, s:s, s:o}", "stage", hgv_entry_diag_stage_name(d->stage),
                     "constraint", d->constraint, "time_s", num(d->time), "value", num(d->value), "limit",
                     num(d->limit), "excess", num(d->excess), "unit", d->unit, "message", d->message,
                     "relaxations", relax);
}

/* Where Ipopt stopped when it found no solution: not a trajectory to use. */
static json_t *last_iterate_json(const hgv_entry_solution *s)
{
    if (s->r.npoints < 1 || !s->path) return json_null();
    json_t *o = json_object();
    json_object_set_new(o, "objective_value", num(s->objective_value));
    json_object_set_new(o, "final", final_json(s));
    json_object_set_new(o, "peak", path_json(s->peak, NULL));
    json_object_set_new(o, "heat_load_J_m2", num(s->heat_load));
    return o;
}

int hgv_entry_has_solution(const hgv_entry_solution *s)
{
    return s && s->r.npoints > 0 && s->path && s->solve_status == HGV_OK &&
           (s->status == HGV_OK || hgv_entry_diagnosed(s->status));
}

/* Why the solve failed, one sentence; NULL on success. */
static const char *failure_reason(const hgv_entry_solution *s)
{
    if (s->status == HGV_OK) return NULL;
    return s->diagnosis.message[0] ? s->diagnosis.message : hgv_status_str(s->status);
}

/* The name the JSON at path gives a file written beside it, or null. */
static json_t *file_name(const char *path, const char *file)
{
    if (!file) return json_null();
    char name[4200];
    hgv_path_name_from(path, file, name, sizeof name);
    return json_string(name);
}

static json_t *side_json(hgv_zone_pass z)
{
    return z == HGV_PASS_LEFT ? json_string("left") : z == HGV_PASS_RIGHT ? json_string("right") : json_null();
}

/* "zones": each zone, its sides and clearances [km] (entry.h, "Keep-out zones"). */
static json_t *zones_json(const hgv_problem *p, const hgv_entry_solution *s)
{
    static const char *const pass[] = {"auto", "left", "right"};
    json_t *a = json_array();
    for (int z = 0; z < p->nzones; z++) {
        const hgv_zone *zn = &p->zones[z];
        int have = z < s->nzones && hgv_entry_has_solution(s);
        json_t *o = json_pack("{s:s, s:o, s:o, s:o, s:o, s:s}", "name", zn->name, "latitude_deg",
                              num(zn->latitude * 180.0 / M_PI), "longitude_deg", num(zn->longitude * 180.0 / M_PI),
                              "radius_km", num(zn->radius / 1e3), "ceiling_km",
                              isfinite(zn->ceiling) ? num(zn->ceiling / 1e3) : json_null(), "pass", pass[zn->pass]);
        json_object_set_new(o, "solved_pass", have ? side_json(s->zone_pass[z]) : json_null());
        json_object_set_new(o, "side", have ? side_json(s->zone_side[z]) : json_null());
        json_object_set_new(o, "clearance_km", have ? num(s->zone_clearance[z] / 1e3) : json_null());
        json_object_set_new(o, "side_constraint_min", have ? num(s->zone_fence[z]) : json_null());
        json_object_set_new(o, "recheck_clearance_km",
                            s->has_recheck ? num(s->recheck.zone_clearance[z] / 1e3) : json_null());
        json_object_set_new(o, "recheck_clearance_time_s",
                            s->has_recheck ? num(s->recheck.zone_clearance_time[z]) : json_null());
        json_array_append_new(a, o);
    }
    return a;
}

/* "sides": every combination pass = auto solved, null when none was. */
static json_t *sides_json(const hgv_problem *p, const hgv_entry_solution *s)
{
    if (!s->nsides) return json_null();
    json_t *a = json_array();
    for (int k = 0; k < s->nsides; k++) {
        const hgv_entry_side *sd = &s->sides[k];
        json_t *pass = json_object(), *side = json_object(), *cl = json_object();
        for (int z = 0; z < p->nzones; z++) {
            json_object_set_new(pass, p->zones[z].name, side_json(sd->pass[z]));
            json_object_set_new(side, p->zones[z].name, side_json(sd->side[z]));
            json_object_set_new(cl, p->zones[z].name, num(sd->clearance[z] / 1e3));
        }
        json_array_append_new(
            a, json_pack("{s:o, s:o, s:s, s:o, s:o, s:i, s:o, s:b, s:o}", "pass", pass, "side", side, "status",
                         status_token(sd->status), "objective_value", num(sd->objective_value), "clearance_km", cl,
                         "iterations", sd->iterations, "time_s", num(sd->time_s), "chosen", sd->chosen, "stopped_at",
                         sd->stopped_at >= 0 ? json_string(p->zones[sd->stopped_at].name) : json_null()));
    }
    return a;
}

/* A solution's keys. Without a solution (entry.h "Failure diagnosis":
 * Ipopt did not converge, or the precheck stopped it) final, peak and
 * objective_value are null and the point Ipopt stopped at, if any, is
 * under last_iterate; a solution that failed a later check (recheck, mesh
 * tolerance) keeps them, with has_solution true and the status and reason
 * saying what failed. */
/* Waypoints (problems/README.md): per waypoint its leg's end time, the
 * miss there and the re-flown closest approach, in km. */
static json_t *waypoints_json(const hgv_problem *p, const hgv_entry_solution *s)
{
    json_t *a = json_array();
    for (int k = 0; k < p->nwaypoints && k < s->nwaypoints; k++) {
        const hgv_waypoint *w = &p->waypoints[k];
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(w->name));
        json_object_set_new(o, "latitude_deg", num(w->latitude * DEG));
        json_object_set_new(o, "longitude_deg", num(w->longitude * DEG));
        json_object_set_new(o, "capture_radius_km", num(w->capture_radius / 1e3));
        json_object_set_new(o, "time_s", num(s->waypoint_time[k]));
        json_object_set_new(o, "miss_km", num(s->waypoint_miss[k] / 1e3));
        json_object_set_new(o, "flown_miss_km", num(s->waypoint_flown_miss[k] / 1e3));
        json_object_set_new(o, "flown_time_s", num(s->waypoint_flown_time[k]));
        json_array_append_new(a, o);
    }
    return a;
}

static json_t *summary_json(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                            const hgv_entry_files *files)
{
    int ran = s->r.npoints > 0, ok = hgv_entry_has_solution(s);
    const char *reason = failure_reason(s);
    json_t *o =
        json_pack("{s:s, s:s, s:s, s:o, s:o, s:s, s:s, s:s, s:i}", "problem", p->name, "file", p->file,
                  "objective", hgv_objective_name(s->objective), "method",
                  ran ? json_string(hgv_method_name(s->r.method)) : json_null(), "intervals",
                  ran ? json_integer(s->r.intervals) : json_null(), "status", status_token(s->status),
                  "status_message", hgv_status_str(s->status), "ipopt_status",
                  s->r.ipopt_status_name ? s->r.ipopt_status_name : "Not_Run", "iterations", s->r.iterations);
    if (!o) return NULL;
    json_object_set_new(o, "has_solution", json_boolean(ok));
    json_object_set_new(o, "recheck_passed", s->has_recheck ? json_boolean(s->recheck.passed) : json_null());
    json_object_set_new(o, "reason", reason ? json_string(reason) : json_null());
    json_object_set_new(o, "csv", file_name(path, files ? files->csv : NULL));
    json_object_set_new(o, "flown_csv", file_name(path, files ? files->flown : NULL));
    json_object_set_new(o, "diagnosis", diagnosis_json(&s->diagnosis));
    json_object_set_new(o, "objective_value", ok ? num(s->objective_value) : json_null());
    json_object_set_new(o, "objective_unit", json_string(hgv_entry_objective_unit(s->objective)));
    json_object_set_new(o, "control_rate_penalty", ok ? num(s->rate_penalty) : json_null());
    json_object_set_new(o, "nlp",
                        json_pack("{s:i, s:i}", "variables", s->r.nvars, "constraints", s->r.ncons));
    json_object_set_new(o, "mesh_tolerance", s->mesh.tolerance > 0.0 ? num(s->mesh.tolerance) : json_null());
    json_object_set_new(o, "mesh", mesh_json(&s->mesh));
    if (ran && !uniform_degree(&s->r)) json_object_set_new(o, "interval_degrees", degrees_json(&s->r));
    json_object_set_new(o, "coarse_start", coarse_json(s));
    json_object_set_new(o, "recovery", s->recovery[0] ? json_string(s->recovery) : json_null());
    json_object_set_new(o, "iterations_total", json_integer(s->mesh.iterations_total));
    json_object_set_new(o, "final", ok ? final_json(s) : json_null());
    json_object_set_new(o, "peak", ok ? path_json(s->peak, NULL) : json_null());
    json_object_set_new(o, "heat_load_J_m2", ok ? num(s->heat_load) : json_null());
    if (!ok) json_object_set_new(o, "last_iterate", last_iterate_json(s));
    double lim[HGV_NP];
    for (int q = 0; q < HGV_NP; q++)
        lim[q] = p->limit[q];
    json_object_set_new(o, "limits", path_json(lim, NULL));
    json_object_set_new(o, "recheck", s->has_recheck ? recheck_json(p, &s->recheck) : json_null());
    json_object_set_new(o, "zones", zones_json(p, s));
    json_object_set_new(o, "sides", sides_json(p, s));
    json_object_set_new(o, "equilibrium_glide",
                        json_pack("{s:o, s:o}", "tolerance",
                                  isfinite(p->equilibrium_glide) ? num(p->equilibrium_glide) : json_null(), "peak",
                                  ok ? num(s->equilibrium_peak) : json_null()));
    json_object_set_new(o, "altitude_swing_m", ok ? num(s->altitude_swing) : json_null());
    json_object_set_new(o, "timing", timing_json(s));
    if (p->nwaypoints) json_object_set_new(o, "waypoints", waypoints_json(p, s));
    return o;
}

hgv_status hgv_entry_write_json_files(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                      const hgv_entry_files *files, hgv_error *err)
{
    if (!path || !p || !s || (s->r.npoints < 1 && s->status == HGV_OK))
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no solution to write");
    json_t *root = summary_json(path, p, s, files);
    if (!root) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the summary JSON");
    hgv_status st = hgv_atomic_write_json(path, root, 12, err);
    json_decref(root);
    return st;
}

hgv_status hgv_entry_write_json(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                hgv_error *err)
{
    return hgv_entry_write_json_files(path, p, s, NULL, err);
}

/* ---- CSV ------------------------------------------------------------------------ */

static const char *const state_col[HGV_NX] = {"altitude", "longitude",         "latitude",
                                              "velocity", "flight_path_angle", "heading"};

static void csv_header(FILE *f, const hgv_problem *p, const hgv_entry_solution *s)
{
    int alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
    fprintf(f,
            "time_s,node,altitude_m,longitude_deg,latitude_deg,velocity_m_s,flight_path_angle_deg,"
            "heading_deg,%s,bank_deg,heat_flux_W_m2,dynamic_pressure_Pa,load_factor_g,downrange_m,"
            "crossrange_m",
            alpha ? "angle_of_attack_deg" : "lift_coefficient");
    for (int q = 0; q < HGV_NP; q++)
        fprintf(f, ",%s_multiplier", path_key[q]);
    for (int i = 0; i < HGV_NX; i++)
        fprintf(f, ",costate_%s", state_col[i]);
    if (s->rate) /* controls flown as states (entry.h, "Rate limits"): their rates and costates */
        fprintf(f, ",%s,bank_rate_deg_s,costate_lift_control,costate_bank",
                alpha ? "angle_of_attack_rate_deg_s" : "lift_coefficient_rate_1_s");
    if (s->r.nphases > 1) fputs(",phase", f); /* several legs: each point's (README, CSV columns) */
    fputc('\n', f);
}

/* Leg (1 ..) of point k: the first whose last point is at or after k, so
 * that a boundary point, shared, ends the earlier leg. */
static int point_leg(const hgv_colloc_result *r, int k)
{
    int leg = 1;
    while (leg < r->nphases && k > r->phase_point[leg])
        leg++;
    return leg;
}

/* Multiplier of quantity q at point k: dJopt/d(limit), 0 when unconstrained. */
static double path_multiplier(const hgv_entry_solution *s, int k, int q)
{
    for (int j = 0; j < s->npath; j++)
        if (s->path_quantity[j] == q) return s->r.path_mult[(size_t)k * s->r.npath + j];
    return 0.0;
}

static void csv_row(FILE *f, const hgv_problem *p, const hgv_entry_solution *s, int k)
{
    const hgv_colloc_result *r = &s->r;
    const double *x = s->x + (size_t)k * HGV_NX, *u = s->u + (size_t)k * HGV_NU;
    const double *q = s->path + (size_t)k * HGV_NP;
    double lift_unit = hgv_aero_control_is_alpha(&p->model.vehicle.aero) ? DEG : 1.0;
    double down, cross, lift = u[HGV_U_LIFT] * lift_unit;
    hgv_sim_range(&p->model, HGV_SIM_3DOF, s->x, x, &down, &cross);
    fprintf(f, "%.12g,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g",
            r->t[k], r->is_node[k], x[HGV_X_H], x[HGV_X_THETA] * DEG, x[HGV_X_PHI] * DEG, x[HGV_X_V],
            x[HGV_X_GAMMA] * DEG, x[HGV_X_PSI] * DEG, lift, u[HGV_U_BANK] * DEG, q[HGV_P_HEAT], q[HGV_P_QBAR],
            q[HGV_P_LOAD], down, cross);
    for (int j = 0; j < HGV_NP; j++)
        fprintf(f, ",%.12g", path_multiplier(s, k, j));
    for (int i = 0; i < HGV_NX; i++)
        fprintf(f, ",%.12g", r->costate[(size_t)k * r->nx + i]);
    if (s->rate) {
        const double *rt = s->rate + (size_t)k * HGV_NU;
        fprintf(f, ",%.12g,%.12g", rt[HGV_U_LIFT] * lift_unit, rt[HGV_U_BANK] * DEG);
        for (int i = 0; i < HGV_NU; i++) /* a control that is no state has no costate: empty */
            if (s->control_state[i] >= 0) fprintf(f, ",%.12g", r->costate[(size_t)k * r->nx + s->control_state[i]]);
            else fputc(',', f);
    }
    if (r->nphases > 1) fprintf(f, ",%d", point_leg(r, k));
    fputc('\n', f);
}

/* The first line of the CSV of a failed solve (README "Outputs"): '#',
 * the status token and why, on one line; "" after a success. */
static void csv_mark(const hgv_entry_solution *s, char *buf, size_t size)
{
    const char *reason = failure_reason(s);
    buf[0] = '\0';
    if (!reason) return;
    snprintf(buf, size, "# hgvopt: %s: %s: %s", status_token(s->status),
             hgv_entry_has_solution(s) ? "a converged solution that failed a later check"
                                       : "not a solution (where the optimiser stopped)",
             reason);
    for (char *c = buf; *c; c++)
        if (*c == '\n' || *c == '\r') *c = ' '; /* one line */
}

hgv_status hgv_entry_write_csv(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                               hgv_error *err)
{
    if (!path || !p || !s || s->r.npoints < 1 || !s->path)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no solution to write");
    char *buf = NULL, mark[700];
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the trajectory CSV");
    csv_mark(s, mark, sizeof mark);
    if (mark[0]) fprintf(f, "%s\n", mark);
    csv_header(f, p, s);
    for (int k = 0; k < s->r.npoints; k++)
        csv_row(f, p, s, k);
    return hgv_atomic_write_stream(f, &buf, &len, path, err);
}

hgv_status hgv_entry_write_flown_csv(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                     hgv_error *err)
{
    if (!path || !p || !s || s->r.npoints < 2)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no solution to re-fly");
    hgv_trajectory tr = {0, 0, NULL};
    hgv_recheck rc;
    char mark[700];
    hgv_status st = hgv_recheck_run(p, &s->r, &rc, &tr, err); /* the recheck's own flight, every step */
    csv_mark(s, mark, sizeof mark);
    if (st == HGV_OK) st = hgv_report_write_csv_marked(path, &tr, &p->model, HGV_SIM_3DOF, mark, err);
    hgv_trajectory_free(&tr);
    return st;
}
