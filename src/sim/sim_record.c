/* One sample into a flight's result and trajectory, for both simulators. */
#include "sim/sim_impl.h"

#include <math.h>

hgv_status hgv_sim_record_sample(hgv_trajectory *traj, hgv_sim_result *res, const hgv_sample *s, int keep,
                                 hgv_error *err)
{
    for (int i = 0; i < HGV_NP; i++)
        if (s->path[i] > res->peak[i]) res->peak[i] = s->path[i];
    if (!isnan(res->final.t)) /* trapezoid from the previous sample */
        res->heat_load += 0.5 * (res->final.path[HGV_P_HEAT] + s->path[HGV_P_HEAT]) * (s->t - res->final.t);
    if (!isnan(res->final.t) && s->t > res->final.t)
        for (int i = 0; i < HGV_NU; i++)
            res->peak_rate[i] = fmax(res->peak_rate[i], fabs(s->u[i] - res->final.u[i]) / (s->t - res->final.t));
    res->final = *s;
    if (keep && traj) return hgv_trajectory_push(traj, s, err);
    return HGV_OK;
}
