/* hgvopt — reading back hgvopt's own CSV files (report.h, entry.h): a
 * header row of unit-suffixed column names, then rows of numbers. Columns
 * are found by name, so a reader does not depend on column order, and the
 * extra columns of a solve (node, multipliers, costates) are simply there.
 * Blank lines and comment lines (first non-blank character '#', such as
 * the mark of a failed solve's CSV, README "Outputs") are skipped. */
#ifndef HGVOPT_CSVREAD_H
#define HGVOPT_CSVREAD_H

#include "hgvopt/problem.h"
#include "hgvopt/status.h"
#include "hgvopt/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A numeric table: ncols named columns, nrows rows, row-major values.
 * Cells that read "nan" / "inf" hold NAN / INFINITY. */
typedef struct {
    int ncols, nrows;
    char **names; /* [ncols] column names, NUL-terminated */
    double *data; /* [nrows * ncols]: row i, column j at data[i * ncols + j] */
    int *line;    /* [nrows] the file line (1-based) of each row, for messages */
} hgv_csv_table;

/* Read the CSV file at path into t (overwritten; free with hgv_csv_free,
 * also after a failure). HGV_ERR_IO when the file cannot be read,
 * HGV_ERR_INPUT (err names the file, line and column) for an empty file, a
 * row with the wrong number of cells or a cell that is not a number,
 * HGV_ERR_NOMEM. */
hgv_status hgv_csv_read(const char *path, hgv_csv_table *t, hgv_error *err);

/* Same, from text in memory; name is used in messages. */
hgv_status hgv_csv_parse(const char *text, const char *name, hgv_csv_table *t, hgv_error *err);

/* Index of the column called name, or -1. */
int hgv_csv_column(const hgv_csv_table *t, const char *name);

/* Value of row i, column j (0 <= i < nrows, 0 <= j < ncols). */
double hgv_csv_value(const hgv_csv_table *t, int i, int j);

/* Free the table's storage; t may be zero-initialised. */
void hgv_csv_free(hgv_csv_table *t);

/* What a trajectory CSV holds besides its samples. */
typedef struct {
    int lift_is_alpha; /* the lift control column is angle_of_attack_deg (else lift_coefficient) */
    int paper;         /* paper-mode position columns theta_deg / phi_deg (phi is the paper's
                          Eq. 5 angle, not a latitude) instead of longitude_deg / latitude_deg */
} hgv_csv_trajectory_info;

/* Samples of an hgvopt trajectory CSV (simulate or solve) in t, converted
 * to SI / radians: time_s, altitude_m, longitude_deg | theta_deg,
 * latitude_deg | phi_deg, velocity_m_s, flight_path_angle_deg, heading_deg
 * (absent in paper mode: 0), lift_coefficient | angle_of_attack_deg,
 * bank_deg, heat_flux_W_m2, dynamic_pressure_Pa, load_factor_g. tr is
 * initialised here (free it with hgv_trajectory_free, also after a
 * failure); info may be NULL. name is used in messages. HGV_ERR_INPUT
 * naming the first missing column. */
hgv_status hgv_csv_to_trajectory(const hgv_csv_table *t, const char *name, hgv_trajectory *tr,
                                 hgv_csv_trajectory_info *info, hgv_error *err);
/* The same with the three path-quantity columns optional (0 when absent):
 * time, states and controls are what a guess needs (entry.h). */
hgv_status hgv_csv_to_trajectory_states(const hgv_csv_table *t, const char *name, hgv_trajectory *tr,
                                        hgv_csv_trajectory_info *info, hgv_error *err);

/* The legs of a solve flown through waypoints or phases (README, CSV
 * columns): its phase column numbers each row's leg 1 .. n, a boundary
 * row ending the earlier leg, so leg k ends at the time of its last row,
 * end[k - 1] [s]. Without the column: one leg, ending at the last row. */
typedef struct {
    int n;
    double end[HGV_MAX_PHASES];
} hgv_csv_legs;
/* The legs of trajectory table t (name in messages). HGV_ERR_INPUT naming
 * the line of a phase that is not an integer 1 .. HGV_MAX_PHASES, does not
 * start at 1, falls or skips a leg, and for a table without time_s or
 * without rows. */
hgv_status hgv_csv_read_legs(const hgv_csv_table *t, const char *name, hgv_csv_legs *legs, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
