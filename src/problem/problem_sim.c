/* The simulator's and the guidance laws' view of a problem: [simulate]
 * options, each case's model, the law context. */
#include "hgvopt/problem.h"

#include <math.h>
#include <stdio.h>

hgv_sim_options hgv_problem_sim_options(const hgv_problem *p)
{
    hgv_sim_options o;
    o.model = p->sim_model;
    o.step = p->sim_step;
    o.max_time = p->sim_max_time;
    o.min_altitude = p->sim_min_altitude;
    o.min_velocity = p->sim_min_velocity;
    o.record_every = 1;
    hgv_problem_rate_limits(p, o.rate_max);
    o.u0[0] = p->u0[0], o.u0[1] = p->u0[1];
    o.has_u0 = 1;
    return o;
}

static hgv_status case_error(const hgv_problem *p, const hgv_case *c, const char *field, const char *why,
                             hgv_error *err)
{
    char key[96];
    snprintf(key, sizeof key, "case.%s.%s", c->name, field); /* as the parser names case keys */
    return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_case_model", p->file, c->line, key, "%s", why);
}

hgv_status hgv_problem_case_model(const hgv_problem *p, int icase, hgv_model *m, hgv_error *err)
{
    if (!p || !m || icase < 0 || icase >= p->ncases)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no case number %d", icase);
    const hgv_case *c = &p->cases[icase];
    *m = p->model;
    if (!isnan(c->lift_to_drag)) {
        if (m->vehicle.aero.kind != HGV_AERO_CONSTANT_LD)
            return case_error(p, c, "lift_to_drag", "lift_to_drag applies only to aero = constant-ld", err);
        m->vehicle.aero.lift_to_drag = c->lift_to_drag;
    }
    if (!isnan(c->nose_radius)) m->vehicle.heating.nose_radius = c->nose_radius;
    if (!isnan(c->scale_height)) {
        if (m->atmosphere.kind != HGV_ATMOSPHERE_EXPONENTIAL)
            return case_error(p, c, "scale_height", "scale_height applies only to the exponential atmosphere",
                              err);
        m->atmosphere.scale_height = c->scale_height;
    }
    if (p->sim_model == HGV_SIM_PAPER && m->vehicle.aero.kind != HGV_AERO_CONSTANT_LD)
        return hgv_error_set_at(
            err, HGV_ERR_INPUT, __func__, p->file, 0, "vehicle.aero",
            "simulate model = paper needs aero = constant-ld (the paper's C_D = C_L / LD)");
    return HGV_OK;
}

hgv_law_context hgv_problem_law_context(const hgv_problem *p)
{
    hgv_law_context c = {p->sim_model, p->lift_min, p->lift_max, p->bank_min, p->bank_max};
    return c;
}

void hgv_problem_rate_limits(const hgv_problem *p, double rate[HGV_NU])
{
    rate[HGV_U_LIFT] = p->lift_rate_max;
    rate[HGV_U_BANK] = p->bank_rate_max;
}

int hgv_problem_control_states(const hgv_problem *p, int state_of[HGV_NU])
{
    double rate[HGV_NU];
    hgv_problem_rate_limits(p, rate);
    int n = 0;
    for (int i = 0; i < HGV_NU; i++)
        state_of[i] = isfinite(rate[i]) || p->control_rate_weight > 0.0 ? HGV_NX + n++ : -1;
    return n;
}

hgv_status hgv_problem_fly_case(const hgv_problem *p, int icase, hgv_model *m, hgv_trajectory *tr,
                                hgv_sim_result *res, hgv_error *err)
{
    hgv_status st = hgv_problem_case_model(p, icase, m, err);
    if (st != HGV_OK) return st;
    const hgv_case *c = &p->cases[icase];
    const hgv_law *law = hgv_law_find(c->law);
    if (!law) {
        char key[96];
        snprintf(key, sizeof key, "case.%s.law", c->name);
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, c->line, key, "unknown law '%s'", c->law);
    }
    hgv_sim_options o = hgv_problem_sim_options(p);
    hgv_law_context lc = hgv_problem_law_context(p);
    st = hgv_sim_run(m, &o, p->x0, law->fn, &lc, tr, res, err);
    if (st != HGV_OK && err && st != HGV_ERR_NOMEM) { /* name the case: which of the file's flights failed */
        char msg[sizeof err->message], key[96];
        snprintf(msg, sizeof msg, "%s", err->message);
        snprintf(key, sizeof key, "case %s", c->name);
        return hgv_error_set_at(err, st, err->func, p->file, c->line, key, "%s (law %s)", msg, c->law);
    }
    return st;
}
