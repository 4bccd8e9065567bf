/* Private to the simulators (sim.c, paper.c, sim_run.c). */
#ifndef HGV_SIM_IMPL_H
#define HGV_SIM_IMPL_H

#include "hgvopt/sim.h"

/* Fold sample s into res (peaks, final sample) and, when keep is set and
 * traj is not NULL, append it to traj. */
hgv_status hgv_sim_record_sample(hgv_trajectory *traj, hgv_sim_result *res, const hgv_sample *s, int keep,
                                 hgv_error *err);

/* The 3-DOF flight of hgv_sim_run (arguments checked, res initialised). */
hgv_status hgv_sim_run_3dof(const hgv_model *m, const hgv_sim_options *o, const double x0[HGV_NX],
                            hgv_control_fn law, void *law_ctx, hgv_trajectory *traj, hgv_sim_result *res,
                            hgv_error *err);

#endif
