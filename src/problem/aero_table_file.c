/* [vehicle] table = FILE: the CSV of an aerodynamic table (columns mach,
 * alpha_deg, cl, cd; one row per grid point, Mach-major), read, checked and
 * built into its spline (hgv_aero_table_build). */
#include "problem/aero_table_file.h"

#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LINE 256
#define MAX_ROWS (HGV_AERO_TABLE_MAX * HGV_AERO_TABLE_MAX)
#define DEG (M_PI / 180.0)

static const char *const col_name[4] = {"mach", "alpha_deg", "cl", "cd"};

typedef struct {
    const char *path;
    hgv_error *err;
} reader;

static hgv_status bad(const reader *r, int line, int col, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static hgv_status bad(const reader *r, int line, int col, const char *fmt, ...)
{
    char msg[400], key[48];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (col >= 0)
        snprintf(key, sizeof key, "column %d (%s)", col + 1, col_name[col]);
    else
        snprintf(key, sizeof key, "table");
    return hgv_error_set_at(r->err, HGV_ERR_INPUT, "hgv_problem_read", r->path, line, key, "%s", msg);
}

/* Split line (trimmed, CR removed) at commas into at most 8 fields. */
static int split(char *line, char **f)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t') p++;
        f[n++] = p;
        char *c = strchr(p, ',');
        char *end = c ? c : p + strlen(p);
        while (end > p && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n')) end--;
        if (!c) {
            *end = 0;
            return n;
        }
        *end = 0;
        p = c + 1;
        if (n == 8) return n + 1;
    }
}

hgv_status hgv_aero_table_read(const char *problem_file, const char *table, char *resolved, size_t size,
                               hgv_aero_table *t, hgv_error *err)
{
    /* a relative path is relative to the problem file's directory */
    const char *slash = strrchr(problem_file, '/');
    if (table[0] == '/' || !slash)
        snprintf(resolved, size, "%s", table);
    else
        snprintf(resolved, size, "%.*s/%s", (int)(slash - problem_file), problem_file, table);
    reader r = {resolved, err};
    FILE *f = fopen(resolved, "r");
    if (!f) return hgv_error_set(err, HGV_ERR_IO, "hgv_problem_read", "cannot open the aerodynamic table %s: %s",
                                 resolved, strerror(errno));
    static const int none = -1;
    int col[4] = {none, none, none, none}, ncol = 0, lineno = 0, nrows = 0, header = 0;
    double (*row)[4] = malloc(sizeof(double[4]) * MAX_ROWS);
    int *row_line = malloc(sizeof(int) * MAX_ROWS);
    hgv_status st = (row && row_line) ? HGV_OK : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_problem_read", "no memory");
    char line[MAX_LINE + 2];
    while (st == HGV_OK && fgets(line, sizeof line, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            st = bad(&r, lineno, none, "line longer than %d characters", MAX_LINE);
            break;
        }
        char *p = line;
        if (lineno == 1 && !strncmp(p, "\xEF\xBB\xBF", 3)) p += 3; /* UTF-8 byte-order mark */
        while (*p == ' ' || *p == '\t') p++;
        if (*p == 0 || *p == '\n' || *p == '\r' || *p == '#') continue; /* blank or comment */
        char *fld[9];
        int n = split(p, fld);
        if (!header) { /* the header row names the columns, in any order */
            header = 1;
            ncol = n;
            for (int c = 0; c < n && st == HGV_OK; c++) {
                int k = 0;
                while (k < 4 && strcmp(fld[c], col_name[k])) k++;
                if (k == 4 || col[k] != none)
                    st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", resolved, lineno, "header",
                                          "column %d: expected the columns mach, alpha_deg, cl, cd once each, got '%s'",
                                          c + 1, fld[c]);
                else
                    col[k] = c;
            }
            for (int k = 0; k < 4 && st == HGV_OK; k++)
                if (col[k] == none)
                    st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", resolved, lineno, "header",
                                          "no column '%s' (columns: mach, alpha_deg, cl, cd)", col_name[k]);
            continue;
        }
        if (n != ncol) {
            st = bad(&r, lineno, none, "%d fields, expected %d", n, ncol);
            break;
        }
        if (nrows == MAX_ROWS) {
            st = bad(&r, lineno, none, "more than %d rows (at most %d values per axis)", MAX_ROWS, HGV_AERO_TABLE_MAX);
            break;
        }
        for (int k = 0; k < 4 && st == HGV_OK; k++) {
            char *end;
            errno = 0;
            double v = strtod(fld[col[k]], &end);
            if (end == fld[col[k]] || *end || errno == ERANGE || !isfinite(v))
                st = bad(&r, lineno, col[k] == none ? none : k, "not a finite number: '%s'", fld[col[k]]);
            row[nrows][k] = v;
        }
        row_line[nrows++] = lineno;
    }
    fclose(f);
    if (st == HGV_OK && !header) st = bad(&r, lineno, none, "no header row and no data");
    /* Mach-major full grid: the first Mach value's run fixes the alpha axis */
    int na = 0;
    while (st == HGV_OK && na < nrows && row[na][0] == row[0][0]) na++;
    for (int k = 0; st == HGV_OK && k < nrows; k++) {
        int i = na ? k / na : 0, j = na ? k % na : 0, L = row_line[k];
        const double *x = row[k];
        if (i == 0 && j > 0 && !(x[1] > row[j - 1][1]))
            st = bad(&r, L, 1, x[1] == row[j - 1][1] ? "duplicated point (Mach %g, alpha %g deg; line %d)"
                                                     : "alpha values not strictly increasing (Mach %g: %g deg after "
                                                       "line %d)",
                     x[0], x[1], row_line[k - 1]);
        else if (i > 0 && j == 0 && !(x[0] > row[k - 1][0]))
            st = bad(&r, L, 0,
                     x[0] == row[k - 1][0] ? "not a full grid: Mach %g has more alpha values than the first Mach "
                                             "value's %d (line %d)"
                                           : "Mach values not strictly increasing (%g after line %d)",
                     x[0], na, row_line[k - 1]);
        else if (i > 0 && j > 0 && x[0] != row[k - 1][0])
            st = bad(&r, L, 0, "not a full grid: Mach %g has %d alpha values, the first Mach value %d", row[k - 1][0], j,
                     na);
        else if (i > 0 && x[1] != row[j][1])
            st = bad(&r, L, 1, "not a full grid: alpha %g deg where the first Mach value has %g deg (line %d)", x[1],
                     row[j][1], row_line[j]);
    }
    if (st == HGV_OK && na && nrows % na)
        st = bad(&r, row_line[nrows - 1], 1, "not a full grid: the last Mach value has %d alpha values, the first %d",
                 nrows % na, na);
    int nm = na ? nrows / na : 0;
    if (st == HGV_OK && (na < 4 || nm < 4))
        st = bad(&r, nrows ? row_line[nrows - 1] : lineno, na < 4 ? 1 : 0,
                 "%d Mach x %d alpha values: each axis needs at least 4 (a cubic spline)", nm, na);
    if (st == HGV_OK && (na > HGV_AERO_TABLE_MAX || nm > HGV_AERO_TABLE_MAX))
        st = bad(&r, row_line[nrows - 1], na > HGV_AERO_TABLE_MAX ? 1 : 0, "more than %d values on an axis",
                 HGV_AERO_TABLE_MAX);
    if (st == HGV_OK) {
        double mach[HGV_AERO_TABLE_MAX], alpha[HGV_AERO_TABLE_MAX], cl[MAX_ROWS], cd[MAX_ROWS];
        for (int i = 0; i < nm; i++) mach[i] = row[i * na][0];
        for (int j = 0; j < na; j++) alpha[j] = row[j][1] * DEG;
        for (int k = 0; k < nrows; k++) cl[k] = row[k][2], cd[k] = row[k][3];
        st = hgv_aero_table_build(t, nm, na, mach, alpha, cl, cd, err);
    }
    free(row);
    free(row_line);
    return st;
}
