/* Reports: case summaries, the simulate summary JSON (jansson) and
 * trajectory CSV files, all written atomically (base/atomic.h). */
#include "hgvopt/report.h"
#include "base/atomic.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define DEG (180.0 / M_PI) /* [deg/rad] */

static const char crossrange_note[] =
    "paper mode: crossrange_m is R*phi with phi integrated from the paper's Eq. 5, "
    "dphi/dt = L sin(sigma) / (m V cos(gamma)), which is a heading rate, not a latitude rate: "
    "it is not a physical cross-range (fly model = 3dof for that)";

const char *hgv_report_crossrange_note(void)
{
    return crossrange_note;
}

/* ---- summaries ----------------------------------------------------------- */

void hgv_report_summarize(const hgv_problem *p, const hgv_case *c, const hgv_model *m,
                          const hgv_sim_result *res, hgv_case_summary *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", c->name);
    snprintf(s->law, sizeof s->law, "%s", c->law);
    s->model = p->sim_model;
    s->aero = m->vehicle.aero.kind;
    s->lift_to_drag = hgv_aero_lift_to_drag_max(&m->vehicle.aero);
    s->nose_radius = m->vehicle.heating.nose_radius;
    s->scale_height = m->atmosphere.kind == HGV_ATMOSPHERE_EXPONENTIAL ? m->atmosphere.scale_height : NAN;
    s->reason = res->reason;
    s->steps = res->steps;
    s->final = res->final;
    hgv_sim_range(m, p->sim_model, p->x0, res->final.x, &s->downrange, &s->crossrange);
    for (int i = 0; i < HGV_NP; i++)
        s->peak[i] = res->peak[i];
    s->heat_load = res->heat_load;
    memcpy(s->peak_rate, res->peak_rate, sizeof s->peak_rate);
    s->lift_is_alpha = hgv_aero_control_is_alpha(&m->vehicle.aero);
    memcpy(s->limit, p->limit, sizeof s->limit);
}

int hgv_report_limit_violated(const hgv_case_summary *s, int i)
{
    return isfinite(s->limit[i]) && s->peak[i] > s->limit[i];
}

/* ---- atomic files ---------------------------------------------------------- */

hgv_status hgv_report_write_file(const char *path, const char *data, size_t len, hgv_error *err)
{
    return hgv_atomic_write(path, data, len, err);
}

/* ---- JSON ------------------------------------------------------------------ */

/* A JSON number, or null when v is not finite (JSON has no inf / nan). */
static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static const char *model_name(hgv_sim_model m)
{
    return m == HGV_SIM_PAPER ? "paper" : "3dof";
}

static const char *aero_name(hgv_aero_kind a)
{
    return a == HGV_AERO_CONSTANT_LD ? "constant-ld" : a == HGV_AERO_POLAR ? "polar" : a == HGV_AERO_TABLE ? "table" : "shuttle";
}

static json_t *parameters_json(const hgv_case_summary *s)
{
    return json_pack("{s:s, s:o, s:o, s:o}", "aero", aero_name(s->aero), "lift_to_drag", num(s->lift_to_drag),
                     "nose_radius_m", num(s->nose_radius), "scale_height_m", num(s->scale_height));
}

static json_t *final_json(const hgv_case_summary *s)
{
    const double *x = s->final.x;
    json_t *o =
        json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "time_s", num(s->final.t), "altitude_m", num(x[HGV_X_H]),
                  "velocity_m_s", num(x[HGV_X_V]), "flight_path_angle_deg", num(x[HGV_X_GAMMA] * DEG),
                  "downrange_m", num(s->downrange), "crossrange_m", num(s->crossrange));
    if (s->model == HGV_SIM_PAPER) {
        json_object_set_new(o, "theta_deg", num(x[HGV_X_THETA] * DEG));
        json_object_set_new(o, "phi_deg", num(x[HGV_X_PHI] * DEG));
    } else {
        json_object_set_new(o, "longitude_deg", num(x[HGV_X_THETA] * DEG));
        json_object_set_new(o, "latitude_deg", num(x[HGV_X_PHI] * DEG));
        json_object_set_new(o, "heading_deg", num(x[HGV_X_PSI] * DEG));
    }
    return o;
}

static json_t *peak_json(const hgv_case_summary *s)
{
    return json_pack("{s:o, s:o, s:o}", "heat_flux_W_m2", num(s->peak[HGV_P_HEAT]), "dynamic_pressure_Pa",
                     num(s->peak[HGV_P_QBAR]), "load_factor_g", num(s->peak[HGV_P_LOAD]));
}

/* {"heat_flux": {"limit", "peak", "unit", "satisfied", "excess", "excess_percent"}, ...}
 * for the limits that are set; excess = peak - limit (negative: margin). */
static json_t *limits_json(const hgv_case_summary *s)
{
    static const char *const names[HGV_NP] = {"heat_flux", "dynamic_pressure", "load_factor"};
    static const char *const units[HGV_NP] = {"W_m2", "Pa", "g"};
    json_t *o = json_object();
    for (int i = 0; i < HGV_NP; i++) {
        if (!isfinite(s->limit[i])) continue;
        json_object_set_new(o, names[i],
                            json_pack("{s:o, s:o, s:s, s:b, s:o, s:o}", "limit", num(s->limit[i]), "peak",
                                      num(s->peak[i]), "unit", units[i], "satisfied",
                                      !hgv_report_limit_violated(s, i), "excess",
                                      num(s->peak[i] - s->limit[i]), "excess_percent",
                                      num(100.0 * (s->peak[i] / s->limit[i] - 1.0))));
    }
    return o;
}

static json_t *case_json(const hgv_case_summary *s)
{
    json_t *o = json_pack("{s:s, s:s, s:s, s:o, s:s, s:i, s:o, s:o, s:o}", "name", s->name, "law", s->law,
                          "model", model_name(s->model), "parameters", parameters_json(s), "stop_reason",
                          hgv_stop_reason_str(s->reason), "steps", s->steps, "final", final_json(s), "peak",
                          peak_json(s), "limits", limits_json(s));
    if (o) json_object_set_new(o, "heat_load_J_m2", num(s->heat_load));
    if (o) /* between consecutive RK4 steps */
        json_object_set_new(o, "peak_rate",
                            json_pack("{s:o, s:o}", s->lift_is_alpha ? "angle_of_attack_deg_s" : "lift_coefficient_1_s",
                                      num(s->peak_rate[HGV_U_LIFT] * (s->lift_is_alpha ? 180.0 / M_PI : 1.0)),
                                      "bank_deg_s", num(s->peak_rate[HGV_U_BANK] * 180.0 / M_PI)));
    if (o && s->csv[0]) json_object_set_new(o, "csv", json_string(s->csv));
    return o;
}

hgv_status hgv_report_write_simulate_json(const char *path, const hgv_problem *p,
                                          const hgv_case_summary *cases, int n, hgv_error *err)
{
    json_t *arr = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(arr, case_json(&cases[i]));
    json_t *root =
        json_pack("{s:s, s:s, s:s}", "problem", p->name, "file", p->file, "model", model_name(p->sim_model));
    if (root && p->sim_model == HGV_SIM_PAPER)
        json_object_set_new(root, "crossrange_note", json_string(crossrange_note));
    if (root) json_object_set_new(root, "cases", arr);
    if (!root) json_decref(arr);
    if (!root) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the summary JSON");
    hgv_status st = hgv_atomic_write_json(path, root, 12, err);
    json_decref(root);
    return st;
}

/* ---- CSV ------------------------------------------------------------------- */

static void csv_header(FILE *f, const hgv_model *m, hgv_sim_model mode)
{
    const char *lift =
        hgv_aero_control_is_alpha(&m->vehicle.aero) ? "angle_of_attack_deg" : "lift_coefficient";
    if (mode == HGV_SIM_PAPER)
        fprintf(f, "time_s,altitude_m,theta_deg,phi_deg,velocity_m_s,flight_path_angle_deg,");
    else
        fprintf(
            f,
            "time_s,altitude_m,longitude_deg,latitude_deg,velocity_m_s,flight_path_angle_deg,heading_deg,");
    fprintf(f, "%s,bank_deg,heat_flux_W_m2,dynamic_pressure_Pa,load_factor_g,downrange_m,crossrange_m\n",
            lift);
}

/* One row: %.12g keeps 12 significant digits (well below RK4 error). */
static void csv_row(FILE *f, const hgv_sample *s, const hgv_model *m, hgv_sim_model mode,
                    const double x0[HGV_NX])
{
    double down, cross;
    double lift = s->u[HGV_U_LIFT] * (hgv_aero_control_is_alpha(&m->vehicle.aero) ? DEG : 1.0);
    hgv_sim_range(m, mode, x0, s->x, &down, &cross);
    fprintf(f, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,", s->t, s->x[HGV_X_H], s->x[HGV_X_THETA] * DEG,
            s->x[HGV_X_PHI] * DEG, s->x[HGV_X_V], s->x[HGV_X_GAMMA] * DEG);
    if (mode != HGV_SIM_PAPER) fprintf(f, "%.12g,", s->x[HGV_X_PSI] * DEG);
    fprintf(f, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", lift, s->u[HGV_U_BANK] * DEG,
            s->path[HGV_P_HEAT], s->path[HGV_P_QBAR], s->path[HGV_P_LOAD], down, cross);
}

hgv_status hgv_report_write_csv_marked(const char *path, const hgv_trajectory *tr, const hgv_model *m,
                                       hgv_sim_model mode, const char *mark, hgv_error *err)
{
    if (!tr || !m) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "trajectory and model are required");
    if (mark && mark[0] && mark[0] != '#')
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "a CSV mark is a comment line starting with '#'");
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot build the trajectory CSV");
    if (mark && mark[0]) fprintf(f, "%s\n", mark);
    csv_header(f, m, mode);
    for (int i = 0; i < tr->n; i++)
        csv_row(f, &tr->s[i], m, mode, tr->s[0].x);
    return hgv_atomic_write_stream(f, &buf, &len, path, err);
}

hgv_status hgv_report_write_csv(const char *path, const hgv_trajectory *tr, const hgv_model *m,
                                hgv_sim_model mode, hgv_error *err)
{
    return hgv_report_write_csv_marked(path, tr, m, mode, NULL, err);
}

/* mkdir of one path component, accepting an existing directory. */
static int make_one(const char *dir)
{
    struct stat sb;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) return -1;
    if (stat(dir, &sb) != 0) return -1;
    if (!S_ISDIR(sb.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

hgv_status hgv_report_make_dir(const char *dir, hgv_error *err)
{
    char buf[4096];
    size_t len = strlen(dir);
    if (len == 0 || len >= sizeof buf)
        return hgv_error_set(err, HGV_ERR_IO, __func__, "cannot create directory '%s': bad path", dir);
    memcpy(buf, dir, len + 1);
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] != '/' && buf[i] != '\0') continue;
        char c = buf[i];
        buf[i] = '\0';
        if (make_one(buf) != 0) {
            if (errno == ENOTDIR)
                return hgv_error_set(err, HGV_ERR_IO, __func__, "%s is not a directory", buf);
            return hgv_error_set(err, HGV_ERR_IO, __func__, "cannot create directory %s: %s", buf,
                                 strerror(errno));
        }
        buf[i] = c;
    }
    return HGV_OK;
}
