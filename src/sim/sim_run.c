/* hgv_sim_run: checks its arguments and hands the flight to the 3-DOF
 * integrator (sim.c) or the paper's loop (paper.c). */
#include "sim/paper.h"
#include "sim/sim_impl.h"

#include <math.h>

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static hgv_status check_args(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                             hgv_control_fn law, hgv_error *err)
{
    if (!m || !o || !x0 || !law)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "model, options, x0 and law are required");
    if (!(o->step > 0.0) || !isfinite(o->step))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "step must be positive (got %g s)", o->step);
    if (!isfinite(o->max_time) || isnan(o->min_altitude) || isnan(o->min_velocity))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "max_time must be finite, floors not NaN");
    if (o->record_every < 1)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "record_every must be >= 1");
    if (!all_finite(x0, HGV_NX))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "the initial state is not finite");
    for (int i = 0; i < HGV_NU; i++)
        if (isnan(o->rate_max[i]) || o->rate_max[i] < 0.0)
            return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "a rate limit must be positive (got %g)",
                                 o->rate_max[i]);
    for (int i = 0; i < HGV_NU; i++)
        if (o->model == HGV_SIM_PAPER && o->rate_max[i] > 0.0 && isfinite(o->rate_max[i]))
            return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run",
                                 "rate limits are flown by the 3-DOF model only (simulate model = 3dof)");
    if (o->model == HGV_SIM_PAPER && m->vehicle.aero.kind != HGV_AERO_CONSTANT_LD)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_sim_run", "paper mode needs a constant-L/D aero model");
    return HGV_OK;
}

hgv_status hgv_sim_run(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                       hgv_control_fn law, void *law_ctx, hgv_trajectory *traj, hgv_sim_result *res,
                       hgv_error *err)
{
    hgv_sim_result local;
    hgv_status st = check_args(m, o, x0, law, err);
    if (st != HGV_OK) return st;
    if (!res) res = &local;
    res->reason = HGV_STOP_NONE;
    res->steps = 0;
    for (int i = 0; i < HGV_NP; i++)
        res->peak[i] = -INFINITY;
    res->heat_load = 0.0;
    for (int i = 0; i < HGV_NU; i++)
        res->peak_rate[i] = 0.0;
    res->final.t = NAN; /* no sample yet (hgv_sim_record_sample) */
    if (traj) hgv_trajectory_clear(traj);
    if (o->model == HGV_SIM_PAPER) return hgv_paper_run(m, o, x0, law, law_ctx, traj, res, err);
    return hgv_sim_run_3dof(m, o, x0, law, law_ctx, traj, res, err);
}
