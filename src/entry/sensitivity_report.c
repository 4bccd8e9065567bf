/* Output of the post-optimal sensitivities (sensitivity.h): the table CSV,
 * the JSON summary and the per-point trajectory derivatives CSV. Every
 * derivative is per unit of its parameter (SI); names carry their unit as
 * a suffix where it is fixed, the table's "unit" and "objective_unit"
 * columns give the rest. Files are written atomically. */
#include "hgvopt/report.h"
#include "hgvopt/sensitivity.h"
#include "base/atomic.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)

static const char *const path_key[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};

/* Write what f collected (open_memstream into *buf, *len: both are only
 * valid after fclose) to path. */
static hgv_status finish(FILE *f, char **buf, size_t *len, const char *path, const char *func, hgv_error *err)
{
    (void)func;
    return hgv_atomic_write_stream(f, buf, len, path, err);
}

/* A number, or empty when not finite / not available. */
static void cell(FILE *f, int ok, double v)
{
    if (ok && isfinite(v))
        fprintf(f, ",%.12g", v);
    else
        fputs(",", f);
}

/* ---- table CSV -------------------------------------------------------------------- */

static void table_header(FILE *f)
{
    fputs("key,unit,value,objective_unit,objective_value,dV_dp,dV_dp_chain,elasticity,V_minus,V_plus,"
          "V_minus_solved,V_plus_solved,multiplier_sum,dtf_dp",
          f);
    for (int j = 0; j < HGV_SENS_NTIMES; j++)
        fprintf(f, ",t%d_s,dh_t%d_dp", j + 1, j + 1);
    for (int q = 0; q < HGV_NP; q++)
        fprintf(f, ",dpeak_%s_dp", path_key[q]);
    fputs(",fd_step,fd_dV_dp,fd_dV_dp_half,fd_error,fd_dV_dp_extrapolated,fd_dtf_dp,time_s\n", f);
}

static void table_row(FILE *f, const hgv_sens_result *res, const hgv_sens_param *sp)
{
    fprintf(f, "%s,%s,%.12g,%s,%.12g", sp->key, sp->unit, sp->value, hgv_entry_objective_unit(res->objective),
            res->objective_value);
    cell(f, 1, sp->dV), cell(f, 1, sp->dV_chain), cell(f, 1, sp->elasticity);
    cell(f, 1, sp->V_lo), cell(f, 1, sp->V_hi);
    cell(f, sp->has_resolve && !sp->resolve_status_lo, sp->V_lo_solved);
    cell(f, sp->has_resolve && !sp->resolve_status_hi, sp->V_hi_solved);
    cell(f, sp->limit >= 0, sp->mult_sum), cell(f, 1, sp->dtf);
    for (int j = 0; j < HGV_SENS_NTIMES; j++)
        cell(f, 1, sp->t_sample[j]), cell(f, 1, sp->dh_t[j]);
    for (int q = 0; q < HGV_NP; q++)
        cell(f, 1, sp->dpeak[q]);
    cell(f, sp->has_fd, sp->fd_step), cell(f, sp->has_fd, sp->fd_dV), cell(f, sp->has_fd, sp->fd_dV_half);
    cell(f, sp->has_fd, sp->fd_error), cell(f, sp->has_fd, sp->fd_dV_extrap);
    cell(f, sp->has_fd, sp->fd_dtf), cell(f, 1, sp->time_s);
    fputc('\n', f);
}

hgv_status hgv_sens_write_table_csv(const char *path, const hgv_sens_result *res, hgv_error *err)
{
    if (!path || !res) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "nothing to write");
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the table CSV");
    table_header(f);
    for (int i = 0; i < res->nparams; i++)
        table_row(f, res, &res->param[i]);
    return finish(f, &buf, &len, path, __func__, err);
}

/* ---- JSON ------------------------------------------------------------------------- */

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *kkt_json(const hgv_kkt_info *k)
{
    json_t *o =
        json_pack("{s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:i}", "nlp_variables",
                  k->nvars, "nlp_constraints", k->ncons, "free_variables", k->nfree, "fixed_variables",
                  k->nfixed, "variables_at_active_bound", k->nbound_active, "undetermined_variables",
                  k->nundetermined, "equality_rows", k->nequality, "active_inequality_rows", k->nactive,
                  "ambiguous", k->nambiguous, "order", k->dim, "nonzeros", k->nnz, "symbolic_analyses",
                  k->nsymbolic, "numeric_factorisations", k->nnumeric);
    if (!o) return NULL;
    json_object_set_new(o, "symbolic_time_s", num(k->symbolic_time_s));
    json_object_set_new(o, "numeric_time_s", num(k->numeric_time_s));
    json_object_set_new(o, "solve_time_s", num(k->solve_time_s));
    json_object_set_new(o, "assemble_time_s", num(k->assemble_time_s));
    json_object_set_new(o, "rcond", num(k->rcond));
    json_object_set_new(o, "inertia_parity_ok", json_boolean(k->inertia_parity_ok));
    json_object_set_new(o, "stationarity", num(k->stationarity));
    return o;
}

static json_t *fd_json(const hgv_sens_param *sp)
{
    if (!sp->has_fd) return json_null();
    json_t *o = json_object();
    json_object_set_new(o, "step", num(sp->fd_step));
    json_object_set_new(o, "dV_dp", num(sp->fd_dV));
    json_object_set_new(o, "dV_dp_half_step", num(sp->fd_dV_half));
    json_object_set_new(o, "error_estimate", num(sp->fd_error));
    json_object_set_new(o, "dV_dp_extrapolated", num(sp->fd_dV_extrap));
    json_object_set_new(o, "dtf_dp", num(sp->fd_dtf));
    json_object_set_new(o, "ipopt_iterations", json_integer(sp->fd_iterations));
    return o;
}

static json_t *param_json(const hgv_sens_param *sp)
{
    json_t *o = json_pack("{s:s, s:s}", "key", sp->key, "unit", sp->unit);
    if (!o) return NULL;
    json_object_set_new(o, "value", num(sp->value));
    json_object_set_new(o, "dV_dp", num(sp->dV));
    json_object_set_new(o, "dV_dp_chain", num(sp->dV_chain));
    json_object_set_new(o, "trajectory_ok", json_boolean(sp->trajectory_ok));
    json_object_set_new(o, "elasticity", num(sp->elasticity));
    json_object_set_new(o, "V_minus", num(sp->V_lo));
    json_object_set_new(o, "V_plus", num(sp->V_hi));
    json_object_set_new(o, "V_minus_solved", sp->has_resolve ? num(sp->V_lo_solved) : json_null());
    json_object_set_new(o, "V_plus_solved", sp->has_resolve ? num(sp->V_hi_solved) : json_null());
    if (sp->has_resolve) {
        json_object_set_new(o, "V_minus_status", json_string(hgv_status_str(sp->resolve_status_lo)));
        json_object_set_new(o, "V_plus_status", json_string(hgv_status_str(sp->resolve_status_hi)));
    }
    json_object_set_new(o, "multiplier_sum", sp->limit >= 0 ? num(sp->mult_sum) : json_null());
    json_object_set_new(o, "dtf_dp", num(sp->dtf));
    json_t *h = json_array();
    for (int j = 0; j < HGV_SENS_NTIMES; j++)
        json_array_append_new(
            h, json_pack("{s:o, s:o}", "time_s", num(sp->t_sample[j]), "dh_dp", num(sp->dh_t[j])));
    json_object_set_new(o, "altitude_at_fixed_time", h);
    json_t *pk = json_object();
    for (int q = 0; q < HGV_NP; q++)
        json_object_set_new(pk, path_key[q], num(sp->dpeak[q]));
    json_object_set_new(o, "dpeak_dp", pk);
    json_object_set_new(o, "fd", fd_json(sp));
    json_object_set_new(o, "time_s", num(sp->time_s));
    return o;
}

static json_t *result_json(const hgv_sens_result *res)
{
    json_t *o = json_pack("{s:s, s:s, s:s, s:s, s:i, s:i}", "problem", res->problem, "objective",
                          hgv_objective_name(res->objective), "objective_unit",
                          hgv_entry_objective_unit(res->objective), "method", hgv_method_name(res->method),
                          "intervals", res->intervals, "points", res->npoints);
    if (!o) return NULL;
    json_object_set_new(o, "objective_value", num(res->objective_value));
    json_object_set_new(o, "final_time_s", num(res->tf));
    json_object_set_new(o, "relative_change", num(res->frac));
    json_object_set_new(o, "polished", json_boolean(res->polished));
    json_object_set_new(o, "polish_iterations", json_integer(res->polish_iterations));
    json_object_set_new(o, "kkt", kkt_json(&res->kkt));
    json_object_set_new(o, "setup_time_s", num(res->setup_time_s));
    json_t *a = json_array();
    for (int i = 0; i < res->nparams; i++)
        json_array_append_new(a, param_json(&res->param[i]));
    json_object_set_new(o, "parameters", a);
    return o;
}

hgv_status hgv_sens_write_json(const char *path, const hgv_sens_result *res, hgv_error *err)
{
    if (!path || !res) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "nothing to write");
    json_t *root = result_json(res);
    if (!root) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the sensitivity JSON");
    hgv_status st = hgv_atomic_write_json(path, root, 12, err);
    json_decref(root);
    return st;
}

/* ---- trajectory CSV ------------------------------------------------------------------ */

static void trajectory_header(FILE *f)
{
    fputs("key,point,node,time_s,tau,d_altitude,d_longitude_deg,d_latitude_deg,d_velocity,"
          "d_flight_path_angle_deg,d_heading_deg,d_lift_control,d_bank_deg,d_heat_flux,d_dynamic_pressure,"
          "d_load_factor,d_altitude_fixed_time\n",
          f);
}

/* Angles in degrees per parameter unit; everything else SI per parameter unit. */
static void trajectory_row(FILE *f, const hgv_sens_result *res, const hgv_sens_param *sp, int k)
{
    static const double xs[HGV_NX] = {1.0, DEG, DEG, 1.0, DEG, DEG};
    const double *dx = sp->dx + (size_t)k * HGV_NX, *du = sp->du + (size_t)k * HGV_NU;
    fprintf(f, "%s,%d,%d,%.12g,%.12g", sp->key, k, res->is_node[k], res->t[k], res->tau[k]);
    for (int i = 0; i < HGV_NX; i++)
        fprintf(f, ",%.12g", dx[i] * xs[i]);
    fprintf(f, ",%.12g,%.12g", du[HGV_U_LIFT], du[HGV_U_BANK] * DEG);
    for (int q = 0; q < HGV_NP; q++)
        fprintf(f, ",%.12g", sp->dpath[(size_t)k * HGV_NP + q]);
    fprintf(f, ",%.12g\n", sp->dh_fixed_t[k]);
}

hgv_status hgv_sens_write_trajectory_csv(const char *path, const hgv_sens_result *res, hgv_error *err)
{
    if (!path || !res || !res->t) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "nothing to write");
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the trajectory derivatives CSV");
    trajectory_header(f);
    for (int i = 0; i < res->nparams; i++)
        for (int k = 0; k < res->npoints; k++)
            trajectory_row(f, res, &res->param[i], k);
    return finish(f, &buf, &len, path, __func__, err);
}
