/* Reading back hgvopt's CSV files (csvread.h): one header row of names,
 * then rows of numbers, comma-separated, no quoting (hgvopt writes none);
 * blank and '#' comment lines skipped. */
#include "hgvopt/csvread.h"
#include "base/alloc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0) /* [rad/deg] */

/* ---- the table ---------------------------------------------------------------- */

void hgv_csv_free(hgv_csv_table *t)
{
    if (!t) return;
    for (int j = 0; t->names && j < t->ncols; j++)
        hgv_free(t->names[j]);
    hgv_free(t->names);
    hgv_free(t->data);
    hgv_free(t->line);
    memset(t, 0, sizeof *t);
}

int hgv_csv_column(const hgv_csv_table *t, const char *name)
{
    for (int j = 0; j < t->ncols; j++)
        if (!strcmp(t->names[j], name)) return j;
    return -1;
}

double hgv_csv_value(const hgv_csv_table *t, int i, int j)
{
    return t->data[(size_t)i * t->ncols + j];
}

/* ---- parsing ------------------------------------------------------------------- */

typedef struct {
    const char *name; /* file name for messages */
    int line;         /* 1-based line being parsed */
    int cap;          /* rows allocated in data */
} parse_state;

/* Cell [s, e) without surrounding blanks. */
static void trim(const char **s, const char **e)
{
    while (*s < *e && (**s == ' ' || **s == '\t'))
        (*s)++;
    while (*e > *s && ((*e)[-1] == ' ' || (*e)[-1] == '\t'))
        (*e)--;
}

static int count_cells(const char *line, const char *end)
{
    int n = 1;
    for (const char *c = line; c < end; c++)
        n += *c == ',';
    return n;
}

static hgv_status parse_header(const char *line, const char *end, hgv_csv_table *t, parse_state *ps,
                               hgv_error *err)
{
    int n = count_cells(line, end);
    t->names = hgv_calloc((size_t)n, sizeof *t->names);
    if (!t->names) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_csv_read", "no memory for %d columns", n);
    t->ncols = n;
    for (int j = 0; j < n; j++) {
        const char *s = line, *e = memchr(line, ',', (size_t)(end - line));
        if (!e) e = end;
        line = e + 1;
        trim(&s, &e);
        if (s == e)
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_read", ps->name, ps->line, "",
                                    "column %d of the header row has no name", j + 1);
        t->names[j] = hgv_malloc((size_t)(e - s) + 1);
        if (!t->names[j]) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_csv_read", "no memory for a name");
        memcpy(t->names[j], s, (size_t)(e - s));
        t->names[j][e - s] = '\0';
    }
    return HGV_OK;
}

/* One number filling the cell [s, e): strtod also reads nan / inf. */
static int parse_number(const char *s, const char *e, double *v)
{
    char buf[64], *stop;
    trim(&s, &e);
    if (s == e || e - s >= (long)sizeof buf) return 0;
    memcpy(buf, s, (size_t)(e - s));
    buf[e - s] = '\0';
    errno = 0;
    *v = strtod(buf, &stop);
    return *stop == '\0' && errno != EINVAL;
}

static hgv_status grow_rows(hgv_csv_table *t, parse_state *ps, hgv_error *err)
{
    if (t->nrows < ps->cap) return HGV_OK;
    int cap = ps->cap ? 2 * ps->cap : 256;
    double *d = hgv_realloc(t->data, sizeof *d * (size_t)cap * (size_t)t->ncols);
    if (d) t->data = d;
    int *l = d ? hgv_realloc(t->line, sizeof *l * (size_t)cap) : NULL;
    if (!l) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_csv_read", "no memory for %d rows", cap);
    t->line = l;
    ps->cap = cap;
    return HGV_OK;
}

static hgv_status parse_row(const char *line, const char *end, hgv_csv_table *t, parse_state *ps,
                            hgv_error *err)
{
    int n = count_cells(line, end);
    if (n != t->ncols)
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_read", ps->name, ps->line, "",
                                "%d cell%s where the header has %d columns", n, n == 1 ? "" : "s", t->ncols);
    hgv_status st = grow_rows(t, ps, err);
    if (st != HGV_OK) return st;
    double *row = t->data + (size_t)t->nrows * t->ncols;
    for (int j = 0; j < n; j++) {
        const char *e = memchr(line, ',', (size_t)(end - line));
        if (!e) e = end;
        if (!parse_number(line, e, &row[j]))
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_read", ps->name, ps->line, t->names[j],
                                    "'%.*s' is not a number", (int)(e - line > 40 ? 40 : e - line), line);
        line = e + 1;
    }
    t->line[t->nrows++] = ps->line;
    return HGV_OK;
}

hgv_status hgv_csv_parse(const char *text, const char *name, hgv_csv_table *t, hgv_error *err)
{
    memset(t, 0, sizeof *t);
    parse_state ps = {name ? name : "", 0, 0};
    hgv_status st = HGV_OK;
    for (const char *line = text; st == HGV_OK && *line;) {
        const char *nl = strchr(line, '\n'), *end = nl ? nl : line + strlen(line);
        const char *next = nl ? nl + 1 : end;
        ps.line++;
        if (end > line && end[-1] == '\r') end--; /* CRLF */
        const char *first = line;
        while (first < end && (*first == ' ' || *first == '\t'))
            first++;
        if (first < end && *first == '#') end = line; /* a comment: skipped like a blank line */
        if (end > line)
            st = t->names ? parse_row(line, end, t, &ps, err) : parse_header(line, end, t, &ps, err);
        line = next;
    }
    if (st == HGV_OK && !t->names)
        st =
            hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_read", ps.name, 0, "", "empty file: no header row");
    return st;
}

/* The whole file at path, NUL-terminated, in *text (caller frees). */
static hgv_status slurp(const char *path, char **text, hgv_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_csv_read", "cannot open %s: %s", path, strerror(errno));
    size_t len = 0, cap = 1 << 16;
    char *buf = hgv_malloc(cap);
    hgv_status st =
        buf ? HGV_OK : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_csv_read", "no memory to read %s", path);
    while (st == HGV_OK) {
        len += fread(buf + len, 1, cap - 1 - len, f);
        if (len < cap - 1) break;
        char *grown = hgv_realloc(buf, 2 * cap);
        if (!grown)
            st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_csv_read", "no memory to read %s", path);
        else
            buf = grown, cap *= 2;
    }
    if (st == HGV_OK && ferror(f))
        st = hgv_error_set(err, HGV_ERR_IO, "hgv_csv_read", "cannot read %s", path);
    if (st == HGV_OK && memchr(buf, '\0', len)) /* e.g. an image passed by mistake */
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_read", path, 0, "", "not a text (CSV) file");
    fclose(f);
    if (st != HGV_OK) {
        hgv_free(buf);
        return st;
    }
    buf[len] = '\0';
    *text = buf;
    return HGV_OK;
}

hgv_status hgv_csv_read(const char *path, hgv_csv_table *t, hgv_error *err)
{
    char *text = NULL;
    memset(t, 0, sizeof *t);
    hgv_status st = slurp(path, &text, err);
    if (st == HGV_OK) st = hgv_csv_parse(text, path, t, err);
    hgv_free(text);
    return st;
}

/* ---- trajectories ------------------------------------------------------------------ */

/* Where each sample field comes from: column index and factor to SI. */
typedef struct {
    int col;
    double scale;
} column_map;

/* Column of the first of names[] that exists (names NULL-terminated), or -1. */
static int find_any(const hgv_csv_table *t, const char *const *names, int *which)
{
    for (int k = 0; names[k]; k++) {
        int j = hgv_csv_column(t, names[k]);
        if (j >= 0) {
            if (which) *which = k;
            return j;
        }
    }
    return -1;
}

/* map[0] time, [1 .. HGV_NX] state, then HGV_NU controls, then HGV_NP path. */
enum { MAP_T, MAP_X, MAP_U = MAP_X + HGV_NX, MAP_P = MAP_U + HGV_NU, MAP_N = MAP_P + HGV_NP };

static hgv_status build_map(const hgv_csv_table *t, const char *name, int need_path, column_map map[MAP_N],
                            hgv_csv_trajectory_info *info, hgv_error *err)
{
    /* alternatives per field: 3-DOF / solve name first, then the paper-mode or alpha name */
    static const char *const cols[MAP_N][3] = {{"time_s"},
                                               {"altitude_m"},
                                               {"longitude_deg", "theta_deg"},
                                               {"latitude_deg", "phi_deg"},
                                               {"velocity_m_s"},
                                               {"flight_path_angle_deg"},
                                               {"heading_deg"},
                                               {"lift_coefficient", "angle_of_attack_deg"},
                                               {"bank_deg"},
                                               {"heat_flux_W_m2"},
                                               {"dynamic_pressure_Pa"},
                                               {"load_factor_g"}};
    static const double scale[MAP_N] = {1, 1, DEG, DEG, 1, DEG, DEG, 1, DEG, 1, 1, 1};
    for (int k = 0; k < MAP_N; k++) {
        int which = 0;
        map[k].col = find_any(t, cols[k], &which);
        map[k].scale = scale[k];
        if (k == MAP_X + HGV_X_THETA) info->paper = which == 1 && map[k].col >= 0;
        if (k == MAP_U + HGV_U_LIFT && which == 1) {
            info->lift_is_alpha = 1;
            map[k].scale = DEG;
        }
        /* paper-mode CSVs have no heading: it is 0 there; path columns may be optional */
        if (map[k].col < 0 && !(k == MAP_X + HGV_X_PSI && info->paper) && (need_path || k < MAP_P))
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_to_trajectory", name, 1, cols[k][0],
                                    "not an hgvopt trajectory CSV: no column %s%s%s", cols[k][0],
                                    cols[k][1] ? " or " : "", cols[k][1] ? cols[k][1] : "");
    }
    return HGV_OK;
}

static double mapped(const hgv_csv_table *t, int i, column_map c)
{
    return c.col < 0 ? 0.0 : hgv_csv_value(t, i, c.col) * c.scale;
}

static hgv_status to_trajectory(const hgv_csv_table *t, const char *name, int need_path, hgv_trajectory *tr,
                                hgv_csv_trajectory_info *info, hgv_error *err)
{
    column_map map[MAP_N];
    hgv_csv_trajectory_info local = {0, 0};
    memset(tr, 0, sizeof *tr);
    hgv_status st = build_map(t, name ? name : "", need_path, map, &local, err);
    if (st == HGV_OK && t->nrows < 1)
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_csv_to_trajectory", name ? name : "", 0, "",
                              "the trajectory has no rows");
    if (st == HGV_OK) st = hgv_trajectory_init(tr, t->nrows, err);
    for (int i = 0; st == HGV_OK && i < t->nrows; i++) {
        hgv_sample s;
        s.t = mapped(t, i, map[MAP_T]);
        for (int k = 0; k < HGV_NX; k++)
            s.x[k] = mapped(t, i, map[MAP_X + k]);
        for (int k = 0; k < HGV_NU; k++)
            s.u[k] = mapped(t, i, map[MAP_U + k]);
        for (int k = 0; k < HGV_NP; k++)
            s.path[k] = mapped(t, i, map[MAP_P + k]);
        st = hgv_trajectory_push(tr, &s, err);
    }
    if (info) *info = local;
    return st;
}

hgv_status hgv_csv_to_trajectory(const hgv_csv_table *t, const char *name, hgv_trajectory *tr,
                                 hgv_csv_trajectory_info *info, hgv_error *err)
{
    return to_trajectory(t, name, 1, tr, info, err);
}

hgv_status hgv_csv_to_trajectory_states(const hgv_csv_table *t, const char *name, hgv_trajectory *tr,
                                        hgv_csv_trajectory_info *info, hgv_error *err)
{
    return to_trajectory(t, name, 0, tr, info, err);
}

hgv_status hgv_csv_read_legs(const hgv_csv_table *t, const char *name, hgv_csv_legs *legs, hgv_error *err)
{
    int tc = hgv_csv_column(t, "time_s"), col = hgv_csv_column(t, "phase"), prev = 1;
    if (tc < 0 || t->nrows < 1)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, name, 1, "time_s", "not a trajectory: %s",
                                tc < 0 ? "no column time_s" : "no rows");
    legs->n = 1;
    legs->end[0] = hgv_csv_value(t, t->nrows - 1, tc);
    for (int i = 0; col >= 0 && i < t->nrows; i++) {
        double v = hgv_csv_value(t, i, col);
        if (!(v == floor(v) && v >= prev && v <= prev + 1 && v <= HGV_MAX_PHASES && (i > 0 || v == 1)))
            return hgv_error_set_at(
                err, HGV_ERR_INPUT, __func__, name, t->line[i], "phase",
                "phase %g after %d: legs are numbered 1, 2, ... (at most %d) in time order", v, prev,
                HGV_MAX_PHASES);
        prev = legs->n = (int)v;
        legs->end[prev - 1] = hgv_csv_value(t, i, tc); /* the leg's last row so far */
    }
    return HGV_OK;
}
