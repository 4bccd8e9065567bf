/* The API session (api.h): a problem loaded, overridden, solved or simulated, with
 * the command's summary JSON and trajectory CSVs held in memory. The
 * outputs go through the library's own writers (hgv_entry_write_json /
 * _csv, hgv_report_write_simulate_json / _csv) into a private temporary
 * directory and are read back, so they are the command's files exactly. */
#include "hgvopt/api.h"
#include "hgvopt/hgvopt.h"
#include "base/alloc.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    char name[HGV_NAME_LEN];
    int nrows, ncols;
    char **names;  /* [ncols] */
    double *cols;  /* [ncols * nrows]: column j at cols + j * nrows */
} run_traj;

struct hgv_api {
    hgv_problem *p; /* NULL until loaded */
    hgv_error err;
    char message[1024];
    char *json;
    int ntraj;
    run_traj *traj;
};

static const char *const status_name[] = {
#define HGV_X_NAME(name, code, msg) #name,
    HGV_STATUS_TABLE(HGV_X_NAME)
#undef HGV_X_NAME
};

const char *hgv_api_status_name(int status)
{
    return status >= 0 && status < HGV_STATUS_COUNT ? status_name[status] : "HGV_UNKNOWN";
}

static void drop_results(hgv_api *r)
{
    for (int i = 0; i < r->ntraj; i++) {
        for (int j = 0; j < r->traj[i].ncols; j++)
            hgv_free(r->traj[i].names[j]);
        hgv_free(r->traj[i].names);
        hgv_free(r->traj[i].cols);
    }
    hgv_free(r->traj);
    hgv_free(r->json);
    r->traj = NULL;
    r->json = NULL;
    r->ntraj = 0;
}

hgv_api *hgv_api_new(void)
{
    return hgv_calloc(1, sizeof(hgv_api));
}

void hgv_api_free(hgv_api *r)
{
    if (!r) return;
    drop_results(r);
    hgv_free(r->p);
    hgv_free(r);
}

/* Record st (and err's message) as the outcome of the last call. */
static hgv_status finish(hgv_api *r, hgv_status st)
{
    r->err.status = st;
    r->message[0] = '\0';
    if (st != HGV_OK) hgv_error_format(&r->err, r->message, sizeof r->message);
    return st;
}

hgv_status hgv_api_status(const hgv_api *r)
{
    return r ? r->err.status : HGV_ERR_INPUT;
}

const char *hgv_api_message(const hgv_api *r)
{
    return r ? r->message : "no run";
}

hgv_status hgv_api_load(hgv_api *r, const char *path)
{
    if (!r || !path) return HGV_ERR_INPUT;
    hgv_error_clear(&r->err);
    drop_results(r);
    hgv_free(r->p);
    r->p = hgv_calloc(1, sizeof *r->p); /* large: not on the stack */
    if (!r->p) return finish(r, hgv_error_set(&r->err, HGV_ERR_NOMEM, __func__, "out of memory"));
    hgv_status st = hgv_problem_read(path, r->p, &r->err);
    if (st != HGV_OK) {
        hgv_free(r->p);
        r->p = NULL;
    }
    return finish(r, st);
}

static int set_guess(hgv_problem *p, const char *text)
{
    if (!hgv_entry_guess_known(text)) return 0;
    if (strlen(text) >= sizeof p->guess) return 0;
    snprintf(p->guess, sizeof p->guess, "%s", text);
    return 1;
}

hgv_status hgv_api_set(hgv_api *r, const char *key, const char *text)
{
    if (!r) return HGV_ERR_INPUT;
    hgv_error_clear(&r->err);
    if (!r->p || !key || !text)
        return finish(r, hgv_error_set(&r->err, HGV_ERR_INPUT, __func__, "no problem loaded, or no key or value"));
    if (!strcmp(key, "solve.method") || !strcmp(key, "solve.guess")) {
        int ok = key[6] == 'm' ? hgv_method_parse(text, &r->p->method) : set_guess(r->p, text);
        if (ok) return finish(r, HGV_OK);
        return finish(r, hgv_error_set_at(&r->err, HGV_ERR_INPUT, __func__, r->p->file, 0, key,
                                          key[6] == 'm' ? "'%s' is not trapezoidal, hermite-simpson or "
                                                          "hermite-simpson-mean"
                                                        : "'%s' is not straight-line or a law",
                                          text));
    }
    double si;
    hgv_status st = hgv_problem_parse_number(r->p, key, text, &si, &r->err);
    if (st == HGV_OK) st = hgv_problem_set_number(r->p, key, si, &r->err);
    return finish(r, st);
}

hgv_status hgv_api_set_number(hgv_api *r, const char *key, double si)
{
    if (!r) return HGV_ERR_INPUT;
    hgv_error_clear(&r->err);
    if (!r->p || !key)
        return finish(r, hgv_error_set(&r->err, HGV_ERR_INPUT, __func__, "no problem loaded, or no key"));
    return finish(r, hgv_problem_set_number(r->p, key, si, &r->err));
}

/* ---- outputs, through the library's writers ---------------------------- */

typedef struct {
    char dir[512];
} scratch;

static hgv_status scratch_open(scratch *s, hgv_error *err)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(s->dir, sizeof s->dir, "%s/hgvopt-run-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (mkdtemp(s->dir)) return HGV_OK;
    return hgv_error_set(err, HGV_ERR_IO, "hgv_api", "cannot make a temporary directory %s", s->dir);
}

/* s->dir/name into buf. */
static const char *scratch_path(const scratch *s, const char *name, char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s", s->dir, name);
    return buf;
}

/* Remove the scratch directory and whatever the writers left in it
 * (their outputs and, after a failed write, temporaries). */
static void scratch_close(scratch *s)
{
    char path[1024];
    DIR *d = opendir(s->dir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) unlink(scratch_path(s, e->d_name, path, sizeof path));
    if (d) closedir(d);
    rmdir(s->dir);
}

static hgv_status read_text(const char *path, char **out, hgv_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) return hgv_error_set(err, HGV_ERR_IO, "hgv_api", "cannot read back %s", path);
    size_t cap = 4096, len = 0, got = 1;
    char *buf = hgv_malloc(cap);
    int nomem = !buf;
    while (!nomem && got > 0) {
        if (len + 1 == cap) {
            char *bigger = hgv_realloc(buf, cap * 2);
            if (!(nomem = !bigger)) {
                buf = bigger;
                cap *= 2;
            }
            continue;
        }
        got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
    }
    int bad = nomem || ferror(f);
    fclose(f);
    if (bad) {
        hgv_free(buf);
        return hgv_error_set(err, nomem ? HGV_ERR_NOMEM : HGV_ERR_IO, "hgv_api", "cannot read back %s", path);
    }
    buf[len] = '\0';
    *out = buf;
    return HGV_OK;
}

/* A CSV read back into trajectory t, column by column. */
static hgv_status read_traj(const char *path, const char *name, run_traj *t, hgv_error *err)
{
    hgv_csv_table tab = {0};
    hgv_status st = hgv_csv_read(path, &tab, err);
    snprintf(t->name, sizeof t->name, "%s", name);
    if (st == HGV_OK) {
        t->names = hgv_calloc((size_t)tab.ncols, sizeof *t->names);
        t->cols = hgv_calloc((size_t)tab.ncols * (size_t)tab.nrows, sizeof *t->cols);
        if (!t->names || !t->cols) st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_api", "out of memory");
    }
    for (int j = 0; st == HGV_OK && j < tab.ncols; j++) {
        size_t len = strlen(tab.names[j]) + 1;
        if (!(t->names[j] = hgv_malloc(len))) {
            st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_api", "out of memory");
            break;
        }
        memcpy(t->names[j], tab.names[j], len);
        t->ncols = j + 1;
        for (int i = 0; i < tab.nrows; i++)
            t->cols[(size_t)j * (size_t)tab.nrows + (size_t)i] = hgv_csv_value(&tab, i, j);
    }
    t->nrows = tab.nrows;
    hgv_csv_free(&tab);
    return st;
}

static hgv_status alloc_traj(hgv_api *r, int n)
{
    r->traj = hgv_calloc((size_t)n, sizeof *r->traj);
    if (!r->traj) return hgv_error_set(&r->err, HGV_ERR_NOMEM, "hgv_api", "out of memory");
    r->ntraj = n;
    return HGV_OK;
}

/* ---- solve ----------------------------------------------------------------- */

static hgv_status solve_outputs(hgv_api *r, const hgv_entry_solution *s, hgv_status solved, hgv_error *err)
{
    scratch sc;
    char path[1024];
    hgv_status st = scratch_open(&sc, err);
    if (st != HGV_OK) return st;
    st = hgv_entry_write_json(scratch_path(&sc, "summary.json", path, sizeof path), r->p, s, err);
    if (st == HGV_OK) st = read_text(path, &r->json, err);
    int keep = solved == HGV_OK || hgv_entry_has_solution(s); /* a failed recheck's solution too */
    if (st == HGV_OK && keep)
        st = hgv_entry_write_csv(scratch_path(&sc, "trajectory.csv", path, sizeof path), r->p, s, err);
    if (st == HGV_OK && keep) st = alloc_traj(r, 1);
    if (st == HGV_OK && keep) st = read_traj(path, r->p->name, &r->traj[0], err);
    scratch_close(&sc);
    return st;
}

hgv_status hgv_api_solve(hgv_api *r)
{
    if (!r) return HGV_ERR_INPUT;
    hgv_error_clear(&r->err);
    drop_results(r);
    if (!r->p) return finish(r, hgv_error_set(&r->err, HGV_ERR_INPUT, __func__, "no problem loaded"));
    if (!r->p->has_solve)
        return finish(r, hgv_error_set_at(&r->err, HGV_ERR_INPUT, __func__, r->p->file, 0, "solve",
                                          "the problem has no [solve] section (objective = ...)"));
    hgv_entry_options o;
    hgv_entry_options_default(r->p, &o);
    hgv_entry_solution s;
    hgv_status st = hgv_entry_solve(r->p, &o, &s, &r->err);
    if (st == HGV_OK || hgv_entry_diagnosed(st)) {
        hgv_error werr;
        hgv_status wst = solve_outputs(r, &s, st, &werr);
        if (wst != HGV_OK && st == HGV_OK) {
            r->err = werr;
            st = wst;
        }
    }
    hgv_entry_solution_free(&s);
    return finish(r, st);
}

/* ---- simulate -------------------------------------------------------------- */

/* Fly case i of p into tr and summarise it into s (as hgvopt simulate). */
static hgv_status fly_case(const hgv_problem *p, int i, hgv_trajectory *tr, hgv_case_summary *s, hgv_model *m,
                           hgv_error *err)
{
    hgv_sim_result res;
    hgv_status st = hgv_problem_fly_case(p, i, m, tr, &res, err);
    if (st == HGV_OK) hgv_report_summarize(p, &p->cases[i], m, &res, s);
    return st;
}

/* Case i: flown, its CSV written and read back into r->traj[i]. */
static hgv_status simulate_case(hgv_api *r, const scratch *sc, int i, hgv_case_summary *s)
{
    hgv_trajectory tr = {0};
    hgv_model m;
    char path[1024];
    hgv_status st = fly_case(r->p, i, &tr, s, &m, &r->err);
    if (st == HGV_OK)
        st = hgv_report_write_csv(scratch_path(sc, "case.csv", path, sizeof path), &tr, &m, r->p->sim_model,
                                  &r->err);
    if (st == HGV_OK) st = read_traj(path, r->p->cases[i].name, &r->traj[i], &r->err);
    hgv_trajectory_free(&tr);
    return st;
}

hgv_status hgv_api_simulate(hgv_api *r)
{
    if (!r) return HGV_ERR_INPUT;
    hgv_error_clear(&r->err);
    drop_results(r);
    if (!r->p) return finish(r, hgv_error_set(&r->err, HGV_ERR_INPUT, __func__, "no problem loaded"));
    if (r->p->ncases < 1)
        return finish(r, hgv_error_set_at(&r->err, HGV_ERR_INPUT, __func__, r->p->file, 0, "case",
                                          "the problem has no [case NAME] section to simulate"));
    scratch sc;
    hgv_case_summary *s = hgv_calloc((size_t)r->p->ncases, sizeof *s);
    hgv_status st = s ? alloc_traj(r, r->p->ncases) : hgv_error_set(&r->err, HGV_ERR_NOMEM, __func__, "out of memory");
    if (st == HGV_OK) st = scratch_open(&sc, &r->err);
    else sc.dir[0] = '\0';
    for (int i = 0; st == HGV_OK && i < r->p->ncases; i++)
        st = simulate_case(r, &sc, i, &s[i]);
    char path[1024];
    if (st == HGV_OK)
        st = hgv_report_write_simulate_json(scratch_path(&sc, "summary.json", path, sizeof path), r->p, s, r->p->ncases,
                                            &r->err);
    if (st == HGV_OK) st = read_text(path, &r->json, &r->err);
    if (sc.dir[0]) scratch_close(&sc);
    hgv_free(s);
    if (st != HGV_OK) drop_results(r);
    return finish(r, st);
}

/* ---- results --------------------------------------------------------------- */

const char *hgv_api_summary_json(const hgv_api *r)
{
    return r ? r->json : NULL;
}

int hgv_api_trajectory_count(const hgv_api *r)
{
    return r ? r->ntraj : 0;
}

static const run_traj *traj_at(const hgv_api *r, int i)
{
    return r && i >= 0 && i < r->ntraj ? &r->traj[i] : NULL;
}

const char *hgv_api_trajectory_name(const hgv_api *r, int i)
{
    const run_traj *t = traj_at(r, i);
    return t ? t->name : NULL;
}

int hgv_api_trajectory_rows(const hgv_api *r, int i)
{
    const run_traj *t = traj_at(r, i);
    return t ? t->nrows : 0;
}

int hgv_api_trajectory_columns(const hgv_api *r, int i)
{
    const run_traj *t = traj_at(r, i);
    return t ? t->ncols : 0;
}

const char *hgv_api_column_name(const hgv_api *r, int i, int j)
{
    const run_traj *t = traj_at(r, i);
    return t && j >= 0 && j < t->ncols ? t->names[j] : NULL;
}

const double *hgv_api_column(const hgv_api *r, int i, int j)
{
    const run_traj *t = traj_at(r, i);
    return t && j >= 0 && j < t->ncols ? t->cols + (size_t)j * (size_t)t->nrows : NULL;
}
