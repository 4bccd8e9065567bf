/* hgvopt — the API session (hgv_api_*): one problem file, loaded, its keys
 * overridden, solved or simulated, with the outputs `hgvopt solve` /
 * `hgvopt simulate` write held in memory. An opaque handle and plain C types only, for bindings
 * (the Python package's ctypes) and for programs that want the command's
 * results without the library's structs.
 *
 * The summary is the command's summary JSON, and each trajectory the
 * columns of the command's trajectory CSV (unit-suffixed names, degrees
 * for angles), made by the very same writers: the session writes them into a
 * private temporary directory, reads them back and removes it. */
#ifndef HGVOPT_API_H
#define HGVOPT_API_H

#include "hgvopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hgv_api hgv_api;

/* A new, empty run; NULL when out of memory. */
hgv_api *hgv_api_new(void);
/* Free r and everything it holds; r may be NULL. */
void hgv_api_free(hgv_api *r);

/* Read the problem file at path (dropping any earlier problem and
 * results). HGV_ERR_INPUT / HGV_ERR_IO as hgv_problem_read. */
hgv_status hgv_api_load(hgv_api *r, const char *path);

/* Set key "section.key" of the loaded problem from text as a problem file
 * would write it ("5 MW/m2", "80 km"; a dimensional key needs its unit): what
 * `hgvopt sweep --vary` and `--set` set. "solve.method" and "solve.guess"
 * take a method name or straight-line / a law name, as --method and
 * --guess. HGV_ERR_INPUT naming the key for an unknown key or a bad value. */
hgv_status hgv_api_set(hgv_api *r, const char *key, const char *text);
/* Set numeric key "section.key" to si, in SI units and radians
 * (hgv_problem_set_number). */
hgv_status hgv_api_set_number(hgv_api *r, const char *key, double si);

/* Solve the [solve] section (hgv_entry_solve with the problem's options)
 * and keep its summary JSON and trajectory. The status of the solve; on a
 * diagnosed failure the summary JSON is kept too (status, diagnosis), and
 * when it has a solution (hgv_entry_has_solution: the recheck or the mesh
 * tolerance missed) its trajectory as well; without one (not converged,
 * infeasible, ...) final is null and there is no trajectory. */
hgv_status hgv_api_solve(hgv_api *r);

/* Fly every [case] (hgvopt simulate) and keep the summary JSON and one
 * trajectory per case, in file order. */
hgv_status hgv_api_simulate(hgv_api *r);

/* The status of the last call, and its error as "file:line: key: message"
 * (the parts that apply; "" after success). */
hgv_status hgv_api_status(const hgv_api *r);
const char *hgv_api_message(const hgv_api *r);
/* The status's enum name ("HGV_ERR_INPUT"), or "HGV_UNKNOWN". */
const char *hgv_api_status_name(int status);

/* The summary JSON of the last solve or simulate, or NULL. Owned by r. */
const char *hgv_api_summary_json(const hgv_api *r);

/* Trajectories of the last solve (1, named after the problem) or simulate
 * (one per case, named after it); 0 when none. */
int hgv_api_trajectory_count(const hgv_api *r);
const char *hgv_api_trajectory_name(const hgv_api *r, int i);
int hgv_api_trajectory_rows(const hgv_api *r, int i);
int hgv_api_trajectory_columns(const hgv_api *r, int i);
/* Name of column j of trajectory i ("time_s", "altitude_m", ...), and its
 * rows contiguous values; NULL when i or j is out of range. Owned by r. */
const char *hgv_api_column_name(const hgv_api *r, int i, int j);
const double *hgv_api_column(const hgv_api *r, int i, int j);

#ifdef __cplusplus
}
#endif
#endif
