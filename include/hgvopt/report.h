/* hgvopt — reports: the summary of a simulated case, the summary JSON of
 * `hgvopt simulate`, and trajectory CSV files. Keys and column names carry
 * their unit as a suffix (design.md, "Conventions for outputs"). Every file
 * is written atomically: to FILE.tmp, then renamed over FILE. */
#ifndef HGVOPT_REPORT_H
#define HGVOPT_REPORT_H

#include <stddef.h>

#include "hgvopt/problem.h"
#include "hgvopt/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What one simulated case gave, in SI / radians. */
typedef struct {
    char name[HGV_NAME_LEN];
    char law[HGV_NAME_LEN];
    hgv_sim_model model;
    hgv_aero_kind aero;
    double lift_to_drag; /* constant-L/D value, the polar's (L/D)max = 1/(2 sqrt(C_D0 K)), else NAN */
    double nose_radius;  /* [m] */
    double scale_height; /* [m], NAN for a non-exponential atmosphere */
    hgv_stop_reason reason;
    int steps;
    hgv_sample final;     /* last sample */
    double downrange;     /* [m] (hgv_sim_range) */
    double crossrange;    /* [m]; in paper mode R phi with phi from Eq. 5, not physical */
    double peak[HGV_NP];  /* peak heat flux [W/m^2], dynamic pressure [Pa], load factor [g0] */
    double heat_load;     /* integral of q dt [J/m^2] (hgv_sim_result) */
    double peak_rate[HGV_NU]; /* largest |du/dt| of lift control [1/s or rad/s] and bank [rad/s] */
    int lift_is_alpha;    /* the lift control is the angle of attack */
    double limit[HGV_NP]; /* the problem's [limits], INFINITY where none */
    char csv[1024];       /* the case's trajectory CSV, relative to the summary JSON's directory
                             (or absolute), written into the JSON as "csv"; "" = none */
} hgv_case_summary;

/* Fill s from one flight of case c with model m (the case's model, see
 * hgv_problem_case_model) starting at p->x0. */
void hgv_report_summarize(const hgv_problem *p, const hgv_case *c, const hgv_model *m,
                          const hgv_sim_result *res, hgv_case_summary *s);

/* 1 when limit i is set and the peak exceeds it, else 0. */
int hgv_report_limit_violated(const hgv_case_summary *s, int i);

/* The sentence saying that paper-mode cross-range is not physical. */
const char *hgv_report_crossrange_note(void);

/* Summary JSON of `hgvopt simulate` for n cases (schema in README):
 * {"problem", "file", "model", ["crossrange_note",] "cases": [{"name",
 * "law", "model", "parameters", "stop_reason", "steps", "final", "peak",
 * "limits", "heat_load_J_m2", ["csv"]}]}; "csv" when the case's csv is set. */
hgv_status hgv_report_write_simulate_json(const char *path, const hgv_problem *p,
                                          const hgv_case_summary *cases, int n, hgv_error *err);

/* Trajectory CSV: a header row of unit-suffixed names, then one row per
 * sample: time, state (angles in degrees), controls, path quantities,
 * downrange and cross-range relative to the first sample (hgv_sim_range).
 * In paper mode the position columns are theta_deg / phi_deg. */
hgv_status hgv_report_write_csv(const char *path, const hgv_trajectory *tr, const hgv_model *m,
                                hgv_sim_model mode, hgv_error *err);
/* The same with mark (NULL or "": none), a comment line starting with '#',
 * written first (the mark of a failed solve's CSV, README "Outputs"). */
hgv_status hgv_report_write_csv_marked(const char *path, const hgv_trajectory *tr, const hgv_model *m,
                                       hgv_sim_model mode, const char *mark, hgv_error *err);

/* Create directory dir and any missing parents (mkdir -p). HGV_ERR_IO
 * naming the path when one cannot be created or is not a directory. */
hgv_status hgv_report_make_dir(const char *dir, hgv_error *err);

/* Write len bytes to path atomically (path.PID.tmp, fsync, rename). */
hgv_status hgv_report_write_file(const char *path, const char *data, size_t len, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
