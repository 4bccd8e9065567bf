/* The re-entry solve driver (entry.h): set up the OCP, transcribe, guess,
 * run Ipopt, evaluate the path quantities at every collocation point and
 * recheck the solution with the RK4 simulator. */
#include "hgvopt/entry.h"
#include "base/clock.h"
#include "base/alloc.h"
#include "entry/entry_diagnose.h"
#include "entry/entry_phases.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void hgv_entry_options_default(const hgv_problem *p, hgv_entry_options *o)
{
    memset(o, 0, sizeof *o);
    o->method = p->method;
    o->intervals = p->intervals;
    o->scaling = HGV_ENTRY_SCALE_VARIABLE; /* 3-7x fewer iterations (entry.h) */
    o->guess = p->guess;
    o->recheck = 1;
    o->mesh_tolerance = p->mesh_tolerance;
    o->mesh_max_passes = p->mesh_max_passes;
    o->mesh_max_intervals = p->mesh_max_intervals;
    o->mesh_max_degree = p->mesh_max_degree;
    o->coarse_intervals = p->coarse_intervals;
}

void hgv_entry_solution_free(hgv_entry_solution *s)
{
    if (!s) return;
    hgv_colloc_result_free(&s->r);
    hgv_free(s->path);
    hgv_free(s->x);
    hgv_free(s->rate);
    s->path = s->x = s->u = s->rate = NULL;
}

/* Integral over the solution of v[p * stride] (one value per point), by
 * the transcription's quadrature (colloc.h). */
static double integrate(const hgv_colloc_result *r, const double *v, int stride)
{
    double sum = 0.0, w[HGV_RADAU_MAX_DEGREE + 1];
    for (int k = 0; k < r->intervals; k++) {
        int pa = hgv_colloc_result_point(r, k), np = hgv_colloc_result_point(r, k + 1) - pa;
        hgv_colloc_interval_weights(r, k, w);
        for (int q = 0; q <= np; q++) sum += w[q] * v[(size_t)(pa + q) * stride];
    }
    return sum;
}

/* The six states and the controls at every point, out of the OCP's layout
 * (hgv_entry, "Rate limits"), with the rates where controls are states and
 * the rate penalty's integral. */
static hgv_status unpack(const hgv_entry *e, hgv_entry_solution *s, hgv_error *err)
{
    const hgv_colloc_result *r = &s->r;
    size_t P = (size_t)r->npoints;
    s->x = hgv_malloc(sizeof(double) * P * (HGV_NX + HGV_NU));
    s->rate = e->ncontrol_states ? hgv_malloc(sizeof(double) * P * HGV_NU) : NULL;
    if (!s->x || (e->ncontrol_states && !s->rate))
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the solution's states");
    s->u = s->x + P * HGV_NX;
    memcpy(s->control_state, e->control_state, sizeof s->control_state);
    for (size_t k = 0; k < P; k++) {
        memcpy(s->x + k * HGV_NX, r->x + k * (size_t)r->nx, sizeof(double) * HGV_NX);
        hgv_entry_controls(e, r->x + k * (size_t)r->nx, r->u + k * HGV_NU, s->u + k * HGV_NU);
        for (int i = 0; i < HGV_NU && s->rate; i++)
            s->rate[k * HGV_NU + i] = e->control_state[i] >= 0 ? r->u[k * HGV_NU + i] : NAN;
    }
    s->rate_penalty = 0.0;
    if (!(e->rate_weight > 0.0)) return HGV_OK;
    double *pen = hgv_malloc(sizeof(double) * P); /* the penalty's integrand (entry.h "Rate limits") */
    if (!pen) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the rate penalty");
    for (size_t k = 0; k < P; k++) {
        pen[k] = 0.0;
        for (int i = 0; i < HGV_NU; i++)
            if (e->control_state[i] >= 0) {
                double v = s->rate[k * HGV_NU + i] / e->rate_ref[i];
                pen[k] += e->rate_weight * v * v;
            }
    }
    s->rate_penalty = integrate(r, pen, 1);
    hgv_free(pen);
    return HGV_OK;
}

/* Each zone's least clearance over the collocation points and the side
 * taken (entry.h). */
static void zone_sides(const hgv_problem *p, const hgv_entry *e, hgv_entry_solution *s)
{
    const hgv_colloc_result *r = &s->r;
    double R = p->model.planet.radius;
    s->nzones = p->nzones;
    for (int z = 0; z < p->nzones; z++) {
        const hgv_zone *zn = &p->zones[z];
        double best = INFINITY, nearest = INFINITY;
        int at = 0;
        for (int k = 0; k < r->npoints; k++) {
            const double *x = s->x + (size_t)k * HGV_NX;
            double c = hgv_zone_clearance(R, zn, x[HGV_X_THETA], x[HGV_X_PHI]);
            if (c < nearest) nearest = c, at = k;
            if (x[HGV_X_H] < zn->ceiling && c < best) best = c;
        }
        s->zone_clearance[z] = best;
        const double *x = s->x + (size_t)at * HGV_NX;
        hgv_zone_frame f;
        double sk, ck, sz, cz;
        hgv_entry_zone_frame(p, z, &f);
        hgv_zone_frame_coords(&f, x[HGV_X_THETA], x[HGV_X_PHI], &sk, &ck);
        hgv_zone_frame_coords(&f, zn->longitude, zn->latitude, &sz, &cz);
        s->zone_side[z] = ck > cz ? HGV_PASS_LEFT : HGV_PASS_RIGHT;
        s->zone_fence[z] = NAN; /* the side constraint's least value over the points, in its scale */
        if (z < e->nzones && e->zone[z].side) {
            s->zone_fence[z] = INFINITY;
            for (int k = 0; k < r->npoints; k++) {
                hgv_jet xj[HGV_NX];
                for (int i = 0; i < HGV_NX; i++)
                    xj[i] = hgv_jet_const(s->x[(size_t)k * HGV_NX + i]);
                s->zone_fence[z] = fmin(s->zone_fence[z], hgv_entry_zone_side_eval(e, z, xj).v / sin(zn->radius / R));
            }
        }
        s->zone_pass[z] = hgv_entry_guess_side(p, z);
    }
}

/* A held side (entry.h, "Holding a side") whose constraint is what keeps
 * the track there: the optimiser stopped against it, not on a track of
 * that side. */
static hgv_status side_check(const hgv_problem *p, const hgv_entry_solution *s, hgv_error *err)
{
    for (int z = 0; z < s->nzones; z++)
        if (s->zone_fence[z] < HGV_ENTRY_SIDE_HELD)
            return hgv_error_set(err, HGV_ERR_NOT_CONVERGED, "hgv_entry_solve",
                                 "zone %s: the optimiser stopped against the constraint that holds its %s side "
                                 "(least value %.3g of its scale): no track %s of the zone was found from the "
                                 "first guess; the other side, or pass = auto, may solve",
                                 p->zones[z].name, s->zone_pass[z] == HGV_PASS_LEFT ? "left" : "right",
                                 s->zone_fence[z], s->zone_pass[z] == HGV_PASS_LEFT ? "left" : "right");
    return HGV_OK;
}

/* All three path quantities at every collocation point, their peaks, the
 * final ranges and the objective in its natural sign. */
static hgv_status derive(const hgv_problem *p, const hgv_entry *e, hgv_entry_solution *s, hgv_error *err)
{
    const hgv_colloc_result *r = &s->r;
    hgv_status st = unpack(e, s, err);
    if (st != HGV_OK) return st;
    s->path = hgv_malloc(sizeof(double) * (size_t)r->npoints * HGV_NP);
    if (!s->path) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for path values");
    for (int q = 0; q < HGV_NP; q++) {
        s->peak[q] = -INFINITY;
        s->limit[q] = p->limit[q];
    }
    for (int k = 0; k < r->npoints; k++) {
        double f[HGV_NX], *q = s->path + (size_t)k * HGV_NP;
        hgv_dynamics_eval_d(&p->model, s->x + (size_t)k * HGV_NX, s->u + (size_t)k * HGV_NU, f, q);
        for (int j = 0; j < HGV_NP; j++)
            s->peak[j] = fmax(s->peak[j], q[j]);
    }
    s->heat_load = integrate(r, s->path + HGV_P_HEAT, HGV_NP);
    const double *xf = s->x + (size_t)(r->npoints - 1) * HGV_NX;
    hgv_sim_range(&p->model, HGV_SIM_3DOF, e->x0, xf, &s->downrange, &s->crossrange);
    int maximise = p->objective != HGV_OBJ_MIN_HEAT_LOAD && p->objective != HGV_OBJ_MIN_TIME;
    double J = r->objective - s->rate_penalty; /* the quantity itself, without the penalty */
    s->objective_value = maximise ? -J : J;
    s->npath = e->npath;
    for (int j = 0; j < e->npath; j++)
        s->path_quantity[j] = e->path_quantity[j];
    zone_sides(p, e, s);
    s->equilibrium_peak = 0.0;
    double last_ext = NAN; /* the previous interior local extremum of h */
    s->altitude_swing = 0.0;
    for (int k = 0; k < r->npoints; k++) {
        hgv_jet xj[HGV_NX], cj[HGV_NU];
        const double *x = s->x + (size_t)k * HGV_NX;
        for (int i = 0; i < HGV_NX; i++)
            xj[i] = hgv_jet_const(x[i]);
        for (int i = 0; i < HGV_NU; i++)
            cj[i] = hgv_jet_const(s->u[(size_t)k * HGV_NU + i]);
        s->equilibrium_peak = fmax(s->equilibrium_peak, fabs(hgv_entry_equilibrium_eval(e, xj, cj).v));
        if (k == 0 || k + 1 == r->npoints) continue;
        double dl = x[HGV_X_H] - x[HGV_X_H - HGV_NX], dr = x[HGV_X_H + HGV_NX] - x[HGV_X_H];
        if (dl * dr < 0.0) { /* a local extremum: the swing from the last one */
            if (isfinite(last_ext)) s->altitude_swing = fmax(s->altitude_swing, fabs(x[HGV_X_H] - last_ext));
            last_ext = x[HGV_X_H];
        }
    }
    return HGV_OK;
}

/* Footprint objective J = -(cos a downrange + sin a crossrange) (entry.h). */
static hgv_status set_direction(const hgv_problem *p, double a, hgv_entry *e, hgv_error *err)
{
    if ((p->objective != HGV_OBJ_MAX_DOWNRANGE && p->objective != HGV_OBJ_MAX_CROSSRANGE) || !isfinite(a))
        return hgv_error_set(
            err, HGV_ERR_INPUT, "hgv_entry_solve",
            "a range direction needs a finite angle and a max-downrange or max-crossrange objective");
    e->weight_down = cos(a);
    e->weight_cross = sin(a);
    return HGV_OK;
}

/* Footprint slice: the end-point constraint downrange(x(tf)) = o->downrange
 * (entry.h), scaled by the planet radius like the range objectives. */
static int downrange_end(void *ctx, const hgv_jet *xf, hgv_jet tf, hgv_jet *out)
{
    const hgv_entry *e = ctx;
    hgv_jet cross;
    (void)tf;
    hgv_range_eval(e->model.planet.radius, e->x0[HGV_X_THETA], e->x0[HGV_X_PHI], e->x0[HGV_X_PSI],
                   xf[HGV_X_THETA], xf[HGV_X_PHI], &out[0], &cross);
    return 0;
}

static hgv_status set_downrange(const hgv_problem *p, double d, hgv_ocp *ocp, hgv_error *err)
{
    if (!isfinite(d) || ocp->nend != 0) /* downrange_end fills the only end-point function */
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_entry_solve",
                             "a downrange slice needs a finite downrange");
    int j = ocp->nend++;
    ocp->endpoint = downrange_end;
    ocp->end_lo[j] = ocp->end_hi[j] = d;
    ocp->end_scale[j] = p->model.planet.radius;
    snprintf(ocp->end_name[j], HGV_OCP_NAME_LEN, "downrange");
    return HGV_OK;
}

/* The problem's guess, or the warm start of o->warm (entry.h). */
static hgv_status start_point(const hgv_problem *p, const hgv_entry_options *o, const hgv_entry *e,
                              hgv_colloc *c, hgv_error *err)
{
    const hgv_colloc_result *w = o->warm;
    if (!w && e->nlegs >= 1 && (!o->guess || !o->guess[0] || !strcmp(o->guess, "straight-line")))
        return hgv_entry_guess_legs(p, e, c, err); /* through the waypoints (entry_phases.c) */
    if (!w) return hgv_entry_guess(p, e, o->guess, c, err);
    if (o->warm_multipliers && w->nx == e->nx && w->nu == HGV_NU) return hgv_colloc_set_guess_result(c, w, 1, err);
    if (!w->tau || (w->nx != e->nx && w->nx != HGV_NX) || w->nu != HGV_NU)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_entry_solve",
                             "the warm start is not an entry solution");
    if (w->nx == e->nx && w->nphases > 1 && w->nphases == e->nlegs && w->t) /* the same legs: where they end */
        return hgv_colloc_set_guess_times(c, w->phase_t + 1, w->npoints, w->t, w->x, w->u, err);
    if (w->nx == e->nx) return hgv_colloc_set_guess(c, w->tf, w->npoints, w->tau, w->x, w->u, err);
    return hgv_entry_guess_table(e, c, w->tf, w->npoints, w->tau, w->x, w->u, err); /* gains control states */
}

/* Transcribe and guess; *c owned by the caller. */
static hgv_status prepare(const hgv_problem *p, const hgv_entry_options *o, hgv_entry *e, hgv_colloc **c,
                          hgv_error *err)
{
    hgv_ocp ocp;
    hgv_status st = hgv_entry_setup(p, o->scaling, e, &ocp, err);
    if (st == HGV_OK && o->has_direction) st = set_direction(p, o->direction, e, err);
    if (st == HGV_OK && o->has_downrange) st = set_downrange(p, o->downrange, &ocp, err);
    if (st == HGV_OK)
        st = (p->nwaypoints || p->nphases) ? hgv_entry_create_legs(p, o->intervals, o->method, e, &ocp, c, err)
                                      : hgv_colloc_create(&ocp, o->method, o->intervals, NULL, c, err);
    if (st == HGV_OK) st = start_point(p, o, e, *c, err);
    if (st == HGV_OK && o->progress) hgv_colloc_set_progress(*c, o->progress, o->progress_ctx);
    return st;
}

static hgv_status recheck(const hgv_problem *p, hgv_entry_solution *s, hgv_error *err)
{
    double t0 = hgv_clock_s();
    hgv_status st = hgv_recheck_run(p, &s->r, &s->recheck, NULL, err);
    if (st == HGV_OK && (p->nwaypoints || p->nphases)) { /* waypoint misses, per-leg limits (entry_phases.c) */
        s->has_recheck = 1;
        hgv_status wst = hgv_entry_waypoint_recheck(p, s, 1, err);
        if (wst == HGV_ERR_RECHECK && s->recheck.relative_error <= p->recheck_tolerance) {
            s->recheck_time_s = hgv_clock_s() - t0;
            return wst;
        }
        if (wst != HGV_OK && wst != HGV_ERR_RECHECK) st = wst;
    }
    s->recheck_time_s = hgv_clock_s() - t0;
    if (st != HGV_OK) return st;
    s->has_recheck = 1;
    if (s->recheck.passed) return HGV_OK;
    hgv_entry_diagnose_recheck(p, &s->recheck, &s->diagnosis, err);
    return HGV_ERR_RECHECK;
}

/* Solve on the first mesh and refine while mesh_tolerance asks for it
 * (mesh.h); *c ends as the last pass's transcription. A failure gets its
 * diagnosis (entry.h). */
static hgv_status solve_nlp(const hgv_problem *p, const hgv_entry_options *o, const hgv_entry *e,
                            hgv_colloc **c, hgv_entry_solution *s, hgv_error *err)
{
    hgv_colloc_sizes sz;
    hgv_colloc_get_sizes(*c, &sz);
    int from_file = !o->warm && hgv_entry_guess_is_file(o->guess); /* an earlier solution (entry.h) */
    hgv_mesh_options mo = {o->mesh_tolerance, o->mesh_max_passes >= 1 ? o->mesh_max_passes : 1,
                           o->mesh_max_intervals > sz.intervals ? o->mesh_max_intervals : sz.intervals,
                           /* a warm start or an earlier result needs no coarse start (mesh.h) */
                           o->warm || from_file || o->coarse_intervals < 0 ? 0 : o->coarse_intervals,
                           from_file, o->mesh_max_degree};
    hgv_status st = hgv_mesh_solve(c, &mo, p->solver_options, p->nsolver_options, &s->r, &s->mesh, err);
    const hgv_mesh_pass *last = s->mesh.npasses > 0 ? &s->mesh.pass[s->mesh.npasses - 1] : NULL;
    s->solve_status = last ? last->status : st;
    if (st == HGV_OK || st == HGV_ERR_NOMEM || st == HGV_ERR_INPUT || !last) return st;
    if (last->status != HGV_OK) {
        hgv_status dst = hgv_entry_diagnose_solve(p, e, *c, &s->r, st, &s->diagnosis, err);
        int stalled = st == HGV_ERR_INFEASIBLE || st == HGV_ERR_ITERATION_LIMIT || st == HGV_ERR_NOT_CONVERGED ||
                      st == HGV_ERR_SOLVER;
        if (s->r.ipopt_status_name && !strcmp(s->r.ipopt_status_name, "User_Requested_Stop")) stalled = 0;
        if (dst == st && stalled && o->relax && hgv_entry_relax(p, o, &s->r, &s->diagnosis, err) == HGV_ERR_NOMEM)
            return HGV_ERR_NOMEM;
        return dst;
    }
    hgv_entry_diagnose_mesh(&s->mesh, &s->r, st, &s->diagnosis, err);
    return st;
}

/* 1 when the free midpoint controls of Hermite-Simpson result r chatter
 * (entry.h, "Recovery"). */
static int chatters(const hgv_problem *p, const hgv_entry_solution *s)
{
    const hgv_colloc_result *r = &s->r;
    if (r->method != HGV_METHOD_HERMITE_SIMPSON || r->npoints < 3) return 0;
    const double range[HGV_NU] = {p->lift_max - p->lift_min, p->bank_max - p->bank_min};
    for (int j = 0; j < HGV_NU; j++) {
        if (!(range[j] > 0.0)) continue;
        int run = 0;
        double prev = 0.0;
        for (int k = 0; k + 2 < r->npoints; k += 2) {
            const double *u = s->u + (size_t)k * HGV_NU;
            double dev = (u[HGV_NU + j] - 0.5 * (u[j] + u[2 * HGV_NU + j])) / range[j];
            run = fabs(dev) > 0.02 && dev * prev < 0.0 ? run + 1 : fabs(dev) > 0.02;
            prev = dev;
            if (run >= HGV_ENTRY_CHATTER_RUN) return 1;
        }
    }
    return 0;
}

static hgv_status solve_once(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                             hgv_error *err);

/* The recheck of s failed: the default rules of entry.h "Recovery". s is
 * replaced by each new attempt; the last one's status is returned. */
/* Solve p again from s while its recheck fails: first with
 * hermite-simpson-mean when s chatters (first = 1), then doubling the mesh
 * from s's (or from `intervals` when > 0) at most
 * HGV_ENTRY_RECOVER_DOUBLINGS times; each step said in note[size] at *n. */
static hgv_status recover_steps(const hgv_problem *p, const hgv_entry_options *o, int first, int intervals,
                                hgv_entry_solution *s, hgv_status st, char *note, size_t size, size_t *n,
                                hgv_error *err)
{
    hgv_entry_options o2 = *o;
    o2.recover = o2.relax = 0;
    o2.warm_multipliers = 0;
    o2.coarse_intervals = 0;
    int max_n = o->mesh_max_intervals > s->r.intervals ? o->mesh_max_intervals : s->r.intervals;
    for (int step = 0; (st == HGV_ERR_RECHECK || intervals > 0) && step <= HGV_ENTRY_RECOVER_DOUBLINGS; step++) {
        int chatter = first && step == 0 && chatters(p, s), restart = intervals > 0;
        /* twice the points at the method's degree (an hp mesh has more than intervals x degree) */
        int doubled = 2 * ((s->r.npoints - 1) / hgv_method_points(s->r.method));
        if (!chatter && !restart && (step == 0 || doubled > max_n)) {
            if (step == 0) continue; /* no chatter: go on to refine */
            break;
        }
        o2.method = chatter || restart ? HGV_METHOD_HERMITE_SIMPSON_MEAN : s->r.method;
        o2.intervals = restart ? intervals : chatter ? s->r.intervals : doubled;
        intervals = 0;
        hgv_entry_solution next;
        o2.warm = &s->r;
        hgv_status nst = solve_once(p, &o2, &next, err);
        if (nst == HGV_ERR_NOMEM) {
            hgv_entry_solution_free(&next);
            return nst;
        }
        if (*n < size)
            *n += (size_t)snprintf(note + *n, size - *n,
                                   chatter   ? "; its midpoint controls chattered: switched to hermite-simpson-mean"
                                   : restart ? "; solved N = %d with hermite-simpson-mean"
                                             : "; refined to N = %d",
                                   o2.intervals);
        if (nst != HGV_OK && nst != HGV_ERR_RECHECK) { /* keep the better, failed-recheck solution */
            hgv_entry_solution_free(&next);
            if (*n < size) *n += (size_t)snprintf(note + *n, size - *n, " (failed)");
            continue;
        }
        hgv_entry_solution_free(s);
        *s = next;
        st = nst;
    }
    return st;
}

static hgv_status recover(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                          hgv_status st, hgv_error *err)
{
    char note[sizeof s->recovery];
    size_t n = (size_t)snprintf(note, sizeof note, "%s%srecheck failed on N = %d", s->recovery,
                                s->recovery[0] ? "; " : "", s->r.intervals); /* after a note of the warm start's */
    st = recover_steps(p, o, 1, 0, s, st, note, sizeof note, &n, err);
    int state_of[HGV_NU];
    if (st == HGV_ERR_RECHECK && hgv_problem_control_states(p, state_of) == 0) {
        /* a control that swings between the points on a singular or constraint arc: penalise its rate
         * (entry.h "Recovery"), from the original mesh, warm-started */
        hgv_problem *q = hgv_malloc(sizeof *q);
        if (!q) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory for the recovery");
        *q = *p;
        q->control_rate_weight = HGV_ENTRY_RECOVER_RATE_WEIGHT;
        if (n < sizeof note)
            n += (size_t)snprintf(note + n, sizeof note - n, "; added a control-rate penalty (control_rate_weight = %g)",
                                  q->control_rate_weight);
        st = recover_steps(q, o, 0, o->intervals, s, st, note, sizeof note, &n, err);
        if (s->rate_penalty != 0.0 && n < sizeof note)
            n += (size_t)snprintf(note + n, sizeof note - n, ", %.3g %s of the objective", s->rate_penalty,
                                  hgv_entry_objective_unit(s->objective));
        hgv_free(q);
    }
    if (n < sizeof note) snprintf(note + n, sizeof note - n, st == HGV_OK ? "; recheck passed" : "; recheck still fails");
    snprintf(s->recovery, sizeof s->recovery, "%s", note);
    if (st == HGV_ERR_RECHECK) {
        size_t len = strlen(err->message);
        snprintf(err->message + len, sizeof err->message - len, " (%s)", note);
    }
    return st;
}

static hgv_status solve_one(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                            hgv_error *err);

/* Zones with pass = auto, into idx[]; their count. */
static int auto_zones(const hgv_problem *p, int idx[HGV_MAX_ZONES])
{
    int n = 0;
    for (int z = 0; z < p->nzones; z++)
        if (p->zones[z].pass == HGV_PASS_AUTO) idx[n++] = z;
    return n;
}

/* a better than b (entry.h, "Sides"): passed first, then a solution, then the objective. */
static int better(const hgv_problem *p, const hgv_entry_solution *a, const hgv_entry_solution *b)
{
    int ra = a->status == HGV_OK ? 2 : hgv_entry_has_solution(a), rb = b->status == HGV_OK ? 2 : hgv_entry_has_solution(b);
    if (ra != rb) return ra > rb;
    if (!ra) return 0;
    int maximise = p->objective != HGV_OBJ_MIN_HEAT_LOAD && p->objective != HGV_OBJ_MIN_TIME;
    return maximise ? a->objective_value > b->objective_value : a->objective_value < b->objective_value;
}

/* pass = auto: every combination of sides (entry.h, "Sides"). */
static hgv_status solve_sides(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                              hgv_error *err)
{
    int idx[HGV_MAX_ZONES], na = auto_zones(p, idx), ncombo = 1 << na, best_k = -1;
    if (ncombo > HGV_ENTRY_MAX_SIDES)
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_entry_solve", p->file, p->zones[idx[na - 1]].line, "zone",
                                "at most %d zones may have pass = auto (%d combinations of sides)", HGV_ENTRY_MAX_AUTO,
                                HGV_ENTRY_MAX_SIDES);
    hgv_problem *q = hgv_malloc(sizeof *q);
    hgv_entry_solution *cur = hgv_malloc(sizeof *cur);
    hgv_entry_side sides[HGV_ENTRY_MAX_SIDES];
    hgv_error best_err, e1;
    hgv_status best_st = HGV_OK;
    if (!q || !cur) {
        hgv_free(q), hgv_free(cur);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_solve", "no memory");
    }
    memset(s, 0, sizeof *s);
    memset(sides, 0, sizeof sides);
    for (int k = 0; k < ncombo; k++) {
        memcpy(q, p, sizeof *q);
        for (int a = 0; a < na; a++)
            q->zones[idx[a]].pass = (k >> a) & 1 ? HGV_PASS_RIGHT : HGV_PASS_LEFT;
        double t0 = hgv_clock_s();
        hgv_error_clear(&e1);
        hgv_status st = solve_one(q, o, cur, &e1);
        if (st == HGV_ERR_NOMEM || st == HGV_ERR_INPUT) {
            if (best_k >= 0) hgv_entry_solution_free(s);
            hgv_entry_solution_free(cur);
            hgv_free(q), hgv_free(cur);
            if (err) *err = e1;
            return st;
        }
        hgv_entry_side *sd = &sides[k];
        sd->status = st;
        sd->time_s = hgv_clock_s() - t0;
        sd->iterations = cur->mesh.iterations_total;
        sd->objective_value = hgv_entry_has_solution(cur) ? cur->objective_value : NAN;
        sd->stopped_at = -1;
        for (int z = cur->nzones - 1; z >= 0; z--)
            if (cur->zone_fence[z] < HGV_ENTRY_SIDE_HELD) sd->stopped_at = z;
        for (int z = 0; z < p->nzones; z++) {
            sd->pass[z] = hgv_entry_guess_side(q, z);
            sd->side[z] = cur->nzones ? cur->zone_side[z] : HGV_PASS_AUTO;
            sd->clearance[z] = cur->has_recheck ? cur->recheck.zone_clearance[z] : cur->nzones ? cur->zone_clearance[z] : NAN;
        }
        if (best_k < 0 || better(p, cur, s)) {
            if (best_k >= 0) hgv_entry_solution_free(s);
            *s = *cur;
            best_k = k, best_st = st, best_err = e1;
        } else {
            hgv_entry_solution_free(cur);
        }
    }
    sides[best_k].chosen = 1;
    s->nsides = ncombo;
    memcpy(s->sides, sides, sizeof sides);
    if (err) *err = best_err;
    hgv_free(q), hgv_free(cur);
    return best_st;
}

hgv_status hgv_entry_solve(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                           hgv_error *err)
{
    int idx[HGV_MAX_ZONES];
    if (p && o && s && auto_zones(p, idx) && !o->warm && !hgv_entry_guess_is_file(o->guess))
        return solve_sides(p, o, s, err);
    return solve_one(p, o, s, err);
}

static hgv_status solve_one(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                            hgv_error *err)
{
    hgv_status st = solve_once(p, o, s, err);
    int failed = st == HGV_ERR_SOLVER || st == HGV_ERR_NOT_CONVERGED || st == HGV_ERR_ITERATION_LIMIT;
    if (p && o && s && failed && s->warm_multipliers_taken &&
        !(s->r.ipopt_status_name && !strcmp(s->r.ipopt_status_name, "User_Requested_Stop"))) {
        /* the neighbour's multipliers can mislead Ipopt far from their optimum: its point alone */
        char was[64];
        snprintf(was, sizeof was, "%s", s->r.ipopt_status_name ? s->r.ipopt_status_name : hgv_status_str(st));
        hgv_entry_options o2 = *o;
        o2.warm_multipliers = 0;
        hgv_entry_solution_free(s);
        st = solve_once(p, &o2, s, err);
        if (st != HGV_ERR_NOMEM)
            snprintf(s->recovery, sizeof s->recovery,
                     "the warm start with the multipliers failed (%s): solved again from the primal point only", was);
    }
    if (st == HGV_ERR_RECHECK && o && o->recover && s->r.npoints > 0) st = recover(p, o, s, st, err);
    if (s) s->status = st;
    return st;
}

static hgv_status solve_once(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                             hgv_error *err)
{
    if (!p || !o || !s) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "p, o and s are required");
    memset(s, 0, sizeof *s);
    s->objective = p->objective;
    hgv_entry *e = hgv_malloc(sizeof *e); /* ocp.ctx: must stay put while c lives */
    if (!e) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    hgv_colloc *c = NULL;
    double t0 = hgv_clock_s();
    hgv_status st = hgv_entry_precheck(p, &s->diagnosis, err);
    if (st == HGV_OK) st = prepare(p, o, e, &c, err);
    if (st == HGV_OK) st = hgv_entry_check_guess(p, e, c, &s->diagnosis, err);
    s->warm_multipliers_taken = hgv_colloc_warm_multipliers(c);
    s->setup_time_s = hgv_clock_s() - t0;
    if (st == HGV_OK) {
        st = solve_nlp(p, o, e, &c, s, err);
        hgv_status dst = s->r.npoints > 0 ? derive(p, e, s, err) : HGV_OK;
        if (dst == HGV_OK && s->r.npoints > 0 && p->nwaypoints) hgv_entry_waypoint_recheck(p, s, 0, err);
        if (st == HGV_OK || dst == HGV_ERR_NOMEM) st = dst;
        if (st == HGV_OK) st = side_check(p, s, err);
        if (st == HGV_OK && o->recheck) st = recheck(p, s, err);
    }
    hgv_colloc_free(&c);
    hgv_free(e);
    s->status = st;
    return st;
}

int hgv_entry_diagnosed(hgv_status st)
{
    return st == HGV_ERR_NOT_CONVERGED || st == HGV_ERR_RECHECK || st == HGV_ERR_INFEASIBLE ||
           st == HGV_ERR_ITERATION_LIMIT || st == HGV_ERR_EVAL || st == HGV_ERR_SOLVER;
}
