/* A first guess from an earlier result (entry.h): a trajectory CSV, or a
 * solve's summary JSON that names one, made into a guess table over
 * tau = (t - t0) / (t_end - t0) and handed to hgv_entry_guess_table, so
 * that it fits any mesh, interval count and method. */
#include "hgvopt/entry.h"
#include "hgvopt/csvread.h"
#include "base/alloc.h"
#include "base/atomic.h"
#include "base/path.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#define FN "hgv_entry_guess_file"

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n > k && !strcmp(s + n - k, suffix);
}

int hgv_entry_guess_is_file(const char *guess)
{
    return guess && (ends_with(guess, ".csv") || ends_with(guess, ".json"));
}

/* A file that is not there is bad input: the argument names nothing (a
 * file there that cannot be read is left to the reader: HGV_ERR_IO). */
static hgv_status present(const char *path, const char *what, hgv_error *err)
{
    struct stat sb;
    if (stat(path, &sb) == 0)
        return S_ISDIR(sb.st_mode) ? hgv_error_set_at(err, HGV_ERR_INPUT, FN, path, 0, "",
                                                      "the %s is a directory, not a file", what)
                                   : HGV_OK;
    if (errno == ENOENT || errno == ENOTDIR)
        return hgv_error_set_at(err, HGV_ERR_INPUT, FN, path, 0, "", "the %s does not exist", what);
    return HGV_OK;
}

/* The trajectory CSV a summary JSON names ("csv", relative to the JSON). */
static hgv_status csv_of_json(const char *path, char *csv, size_t size, hgv_error *err)
{
    FILE *f = hgv_atomic_open_read(path);
    if (!f) return hgv_error_set(err, HGV_ERR_IO, FN, "cannot read the guess %s: %s", path, strerror(errno));
    fclose(f);
    json_error_t je;
    json_t *root = hgv_atomic_load_json(path, &je);
    if (!root)
        return hgv_error_set_at(err, HGV_ERR_INPUT, FN, path, je.line, "", "not a JSON file: %s", je.text);
    json_t *name = json_object_get(root, "csv");
    hgv_status st;
    if (json_is_string(name))
        st = hgv_path_resolve(path, json_string_value(name), csv, size, err);
    else if (name) /* null: a solve's JSON that wrote no CSV */
        st = hgv_error_set_at(err, HGV_ERR_INPUT, FN, path, 0, "csv",
                              "names no trajectory CSV: that solve wrote none (no --csv), or found no "
                              "solution (has_solution false)");
    else
        st = hgv_error_set_at(err, HGV_ERR_INPUT, FN, path, 0, "csv",
                              "not a summary JSON of hgvopt solve: no \"csv\" names its trajectory");
    json_decref(root);
    return st;
}

/* Every value the guess takes is finite, and time increases. */
static hgv_status check_rows(const hgv_csv_table *t, const char *file, const char *lift, hgv_error *err)
{
    const char *need[] = {"time_s",       "altitude_m",   "longitude_deg",
                          "latitude_deg", "velocity_m_s", "flight_path_angle_deg",
                          "heading_deg",  lift,           "bank_deg"};
    int ti = hgv_csv_column(t, "time_s");
    for (int i = 0; i < t->nrows; i++) {
        for (size_t k = 0; k < sizeof need / sizeof need[0]; k++) {
            int j = hgv_csv_column(t, need[k]);
            double v = hgv_csv_value(t, i, j);
            if (!isfinite(v))
                return hgv_error_set_at(err, HGV_ERR_INPUT, FN, file, t->line[i], need[k],
                                        "as a guess: not a finite number (%g)", v);
        }
        if (i > 0 && !(hgv_csv_value(t, i, ti) > hgv_csv_value(t, i - 1, ti)))
            return hgv_error_set_at(err, HGV_ERR_INPUT, FN, file, t->line[i], "time_s",
                                    "as a guess: the time %.12g s does not increase (line %d: %.12g s)",
                                    hgv_csv_value(t, i, ti), t->line[i - 1], hgv_csv_value(t, i - 1, ti));
    }
    return HGV_OK;
}

/* The guess table of a trajectory: tau[n], x[n * HGV_NX], u[n * HGV_NU] in one block. */
typedef struct {
    int n;
    double tf, *tau, *x, *u;
} guess_table;

static hgv_status table_of(const hgv_trajectory *tr, guess_table *g, hgv_error *err)
{
    int n = tr->n;
    g->n = n;
    g->tau = hgv_malloc(sizeof(double) * (size_t)n * (1 + HGV_NX + HGV_NU));
    if (!g->tau) return hgv_error_set(err, HGV_ERR_NOMEM, FN, "no memory for a guess of %d rows", n);
    g->x = g->tau + n;
    g->u = g->x + (size_t)n * HGV_NX;
    double t0 = tr->s[0].t;
    g->tf = tr->s[n - 1].t - t0;
    for (int i = 0; i < n; i++) {
        g->tau[i] = i == n - 1 ? 1.0 : (tr->s[i].t - t0) / g->tf;
        memcpy(g->x + (size_t)i * HGV_NX, tr->s[i].x, sizeof(double) * HGV_NX);
        memcpy(g->u + (size_t)i * HGV_NU, tr->s[i].u, sizeof(double) * HGV_NU);
    }
    return HGV_OK;
}

/* The CSV at file as a guess table of problem p. */
static hgv_status read_csv(const hgv_problem *p, const char *file, guess_table *g, hgv_error *err)
{
    hgv_csv_table t = {0};
    hgv_trajectory tr = {0, 0, NULL};
    hgv_csv_trajectory_info info = {0, 0};
    int alpha = hgv_aero_control_is_alpha(&p->model.vehicle.aero);
    const char *lift = alpha ? "angle_of_attack_deg" : "lift_coefficient";
    hgv_status st = hgv_csv_read(file, &t, err);
    if (st == HGV_OK) st = hgv_csv_to_trajectory_states(&t, file, &tr, &info, err);
    if (st == HGV_OK && info.paper)
        st = hgv_error_set_at(
            err, HGV_ERR_INPUT, FN, file, 0, "theta_deg",
            "a paper-mode trajectory (theta_deg, phi_deg) is not a 3-DOF state: not a guess");
    if (st == HGV_OK && info.lift_is_alpha != alpha)
        st = hgv_error_set_at(err, HGV_ERR_INPUT, FN, file, 0, lift,
                              "as a guess: no column %s, the lift control of %s (the file has %s)", lift,
                              p->file, alpha ? "lift_coefficient" : "angle_of_attack_deg");
    if (st == HGV_OK && t.nrows < 2)
        st = hgv_error_set_at(err, HGV_ERR_INPUT, FN, file, 0, "",
                              "as a guess: %d row%s; a trajectory needs at least 2", t.nrows,
                              t.nrows == 1 ? "" : "s");
    if (st == HGV_OK) st = check_rows(&t, file, lift, err);
    if (st == HGV_OK) st = table_of(&tr, g, err);
    hgv_trajectory_free(&tr);
    hgv_csv_free(&t);
    return st;
}

hgv_status hgv_entry_guess_file_csv(const char *path, char *csv, size_t size, hgv_error *err)
{
    int json = ends_with(path, ".json");
    hgv_status st = present(path, json ? "guess JSON" : "guess CSV", err);
    if (st == HGV_OK && !json && (size_t)snprintf(csv, size, "%s", path) >= size)
        st = hgv_error_set(err, HGV_ERR_IO, FN, "path too long: %s", path);
    if (st == HGV_OK && json) st = csv_of_json(path, csv, size, err);
    if (st == HGV_OK && json) st = present(csv, "trajectory CSV the guess JSON names", err);
    return st;
}

static hgv_status read_guess(const hgv_problem *p, const char *path, guess_table *g, hgv_error *err)
{
    memset(g, 0, sizeof *g);
    char csv[4200];
    hgv_status st = hgv_entry_guess_file_csv(path, csv, sizeof csv, err);
    if (st == HGV_OK) st = read_csv(p, csv, g, err);
    if (st != HGV_OK) hgv_free(g->tau);
    return st;
}

hgv_status hgv_entry_guess_file_check(const hgv_problem *p, const char *path, hgv_error *err)
{
    guess_table g;
    hgv_status st = read_guess(p, path, &g, err);
    if (st == HGV_OK) hgv_free(g.tau);
    return st;
}

hgv_status hgv_entry_guess_file(const hgv_problem *p, const hgv_entry *e, const char *path, hgv_colloc *c,
                                hgv_error *err)
{
    guess_table g;
    hgv_status st = read_guess(p, path, &g, err);
    if (st != HGV_OK) return st;
    st = hgv_entry_guess_table(e, c, g.tf, g.n, g.tau, g.x, g.u, err);
    hgv_free(g.tau);
    return st;
}
