/* Problem files (problems/README.md): read with libinih, validate every key,
 * convert to SI. One table of keys (keys[] below) drives the defaults, the
 * parser, the messages and hgv_problem_set_number.
 *
 * Parsing runs in two phases. Collect: libinih splits lines into
 * key = value pairs; our line reader counts lines (Debian's libinih is built
 * without INI_HANDLER_LINENO), spots [section] headers (which libinih does
 * not report) and strips leading blanks (so an indented line is never taken
 * as a continuation of the previous value). Interpret: the collected entries
 * are applied in file order, checked, and cross-checked. */
#include "hgvopt/problem.h"
#include "hgvopt/laws.h"
#include "base/alloc.h"
#include "problem/aero_table_file.h"
#include "problem/units.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_FILE_BYTES (1L << 20) /* a problem file is a few kB; refuse anything absurd */
#define DEG (M_PI / 180.0)
#define KEYBUF 200 /* "case.NAME.key" */

/* ---- sections ------------------------------------------------------------ */
enum {
    SEC_PROBLEM,
    SEC_VEHICLE,
    SEC_HEATING,
    SEC_PLANET,
    SEC_ATMOSPHERE,
    SEC_INITIAL,
    SEC_FINAL,
    SEC_BOUNDS,
    SEC_LIMITS,
    SEC_SIMULATE,
    SEC_CASE,
    SEC_SOLVE,
    SEC_IPOPT,
    SEC_COUNT
};
static const char *const sec_names[SEC_COUNT] = {
    "problem", "vehicle", "heating",  "planet", "atmosphere", "initial", "final",
    "bounds",  "limits",  "simulate", "case",   "solve",      "ipopt",
};
/* Sections a problem must have. */
static int sec_required(int sec)
{
    return sec == SEC_PROBLEM || sec == SEC_VEHICLE || sec == SEC_INITIAL;
}

/* ---- enumerated words (the first of each list is its default) ------------ */
typedef struct {
    const char *word;
    int value;
} enum_word;

static const enum_word aero_words[] = {
    {"polar", HGV_AERO_POLAR}, {"constant-ld", HGV_AERO_CONSTANT_LD}, {"shuttle", HGV_AERO_SHUTTLE},
    {"table", HGV_AERO_TABLE}, {0, 0}};
static const enum_word heating_words[] = {
    {"sutton-graves", HGV_HEATING_SUTTON_GRAVES}, {"shuttle", HGV_HEATING_SHUTTLE}, {0, 0}};
static const enum_word gravity_words[] = {
    {"inverse-square", HGV_GRAVITY_INVERSE_SQUARE}, {"constant", HGV_GRAVITY_CONSTANT}, {0, 0}};
static const enum_word atmosphere_words[] = {
    {"exponential", HGV_ATMOSPHERE_EXPONENTIAL}, {"ussa76", HGV_ATMOSPHERE_USSA76}, {0, 0}};
static const enum_word sim_words[] = {{"3dof", HGV_SIM_3DOF}, {"paper", HGV_SIM_PAPER}, {0, 0}};
static const enum_word objective_words[] = {{"max-downrange", HGV_OBJ_MAX_DOWNRANGE},
                                            {"max-crossrange", HGV_OBJ_MAX_CROSSRANGE},
                                            {"min-heat-load", HGV_OBJ_MIN_HEAT_LOAD},
                                            {"min-time", HGV_OBJ_MIN_TIME},
                                            {"max-time", HGV_OBJ_MAX_TIME},
                                            {"max-velocity", HGV_OBJ_MAX_VELOCITY},
                                            {0, 0}};
static const enum_word method_words[] = {{"hermite-simpson", HGV_METHOD_HERMITE_SIMPSON},
                                         {"hermite-simpson-mean", HGV_METHOD_HERMITE_SIMPSON_MEAN},
                                         {"trapezoidal", HGV_METHOD_TRAPEZOIDAL},
                                         {0, 0}};

/* Enum fields are written through an int: they must have its size. */
_Static_assert(sizeof(hgv_aero_kind) == sizeof(int) && sizeof(hgv_heating_kind) == sizeof(int) &&
                   sizeof(hgv_gravity_kind) == sizeof(int) && sizeof(hgv_atmosphere_kind) == sizeof(int) &&
                   sizeof(hgv_sim_model) == sizeof(int) && sizeof(hgv_objective) == sizeof(int) &&
                   sizeof(hgv_method) == sizeof(int),
               "enum fields are stored as int");

/* ---- the key table ------------------------------------------------------- */
typedef enum {
    K_NUM,   /* double at off, with a unit of dimension dim */
    K_FIXED, /* hgv_bound at off: KEY = v fixes lo = hi = v */
    K_INT,   /* int at off */
    K_STR,   /* char[size] at off */
    K_ENUM,  /* int (an enum) at off, one of words[] */
    K_LAW    /* char[HGV_NAME_LEN] at off: a law name, or sdef */
} key_kind;

typedef enum {
    C_ANY,
    C_POS,      /* > 0 */
    C_NONNEG,   /* >= 0 */
    C_BELOW_90, /* |v| < 90 deg */
    C_INTERVALS, /* 2 .. 100000 */
    C_PASSES,    /* 1 .. 100 (HGV_MESH_MAX_PASSES) */
    C_COARSE     /* 0, or 2 .. 100000 */
} key_check;

#define DIM_LIFT HGV_DIM_COUNT /* C_L (no unit), or an angle of attack for aero = shuttle */
#define MAX_INTERVALS 100000

typedef struct {
    int sec;
    const char *key;
    key_kind kind;
    int dim; /* hgv_dim, or DIM_LIFT */
    key_check check;
    size_t off;             /* into hgv_problem (hgv_case for SEC_CASE) */
    size_t size;            /* K_STR: buffer size */
    int required;           /* must be present (when its section is, or always for required sections) */
    double def;             /* K_NUM / K_INT default (NAN: none / decided later) */
    const enum_word *words; /* K_ENUM */
    const char *sdef;       /* K_STR / K_LAW default; for K_LAW also an accepted non-law word */
} key_def;

// clang-format off
#define P(m) offsetof(hgv_problem, m)
#define C(m) offsetof(hgv_case, m)
#define NUM(s, k, d, c, m, def) {s, k, K_NUM, d, c, P(m), 0, 0, def, NULL, NULL}
#define REQ(s, k, d, c, m) {s, k, K_NUM, d, c, P(m), 0, 1, NAN, NULL, NULL}
#define ENUM(s, k, m, w, req) {s, k, K_ENUM, HGV_DIM_NONE, C_ANY, P(m), 0, req, NAN, w, NULL}
#define STR(s, k, m, req) {s, k, K_STR, HGV_DIM_NONE, C_ANY, P(m), sizeof(((hgv_problem *)0)->m), req, NAN, NULL, ""}
/* [final] KEY, KEY_min, KEY_max and [bounds] KEY_min, KEY_max of state i */
#define FINAL(k, i, d, c)                                                                  \
    {SEC_FINAL, k, K_FIXED, d, c, P(xf[i]), 0, 0, NAN, NULL, NULL},                        \
        NUM(SEC_FINAL, k "_min", d, c, xf[i].lo, -INFINITY), NUM(SEC_FINAL, k "_max", d, c, xf[i].hi, INFINITY)
#define BOUND(k, i, d, c) \
    NUM(SEC_BOUNDS, k "_min", d, c, xpath[i].lo, -INFINITY), NUM(SEC_BOUNDS, k "_max", d, c, xpath[i].hi, INFINITY)
#define STATES(M)                                                                                     \
    M("altitude", HGV_X_H, HGV_DIM_LENGTH, C_ANY), M("velocity", HGV_X_V, HGV_DIM_SPEED, C_POS),      \
        M("flight_path_angle", HGV_X_GAMMA, HGV_DIM_ANGLE, C_BELOW_90),                                \
        M("heading", HGV_X_PSI, HGV_DIM_ANGLE, C_ANY), M("latitude", HGV_X_PHI, HGV_DIM_ANGLE, C_BELOW_90), \
        M("longitude", HGV_X_THETA, HGV_DIM_ANGLE, C_ANY)

static const key_def keys[] = {
    STR(SEC_PROBLEM, "name", name, 1),
    STR(SEC_PROBLEM, "description", description, 0),

    REQ(SEC_VEHICLE, "mass", HGV_DIM_MASS, C_POS, model.vehicle.mass),
    REQ(SEC_VEHICLE, "area", HGV_DIM_AREA, C_POS, model.vehicle.area),
    REQ(SEC_VEHICLE, "nose_radius", HGV_DIM_LENGTH, C_POS, model.vehicle.heating.nose_radius),
    ENUM(SEC_VEHICLE, "aero", model.vehicle.aero.kind, aero_words, 1),
    STR(SEC_VEHICLE, "table", aero_table, 0),
    NUM(SEC_VEHICLE, "cd0", HGV_DIM_NONE, C_NONNEG, model.vehicle.aero.cd0, NAN),
    NUM(SEC_VEHICLE, "k", HGV_DIM_NONE, C_POS, model.vehicle.aero.k, NAN),
    NUM(SEC_VEHICLE, "lift_to_drag", HGV_DIM_NONE, C_POS, model.vehicle.aero.lift_to_drag, NAN),
    NUM(SEC_VEHICLE, "lift_min", DIM_LIFT, C_ANY, lift_min, NAN),
    NUM(SEC_VEHICLE, "lift_max", DIM_LIFT, C_ANY, lift_max, NAN),
    NUM(SEC_VEHICLE, "bank_min", HGV_DIM_ANGLE, C_ANY, bank_min, -90.0 * DEG),
    NUM(SEC_VEHICLE, "bank_max", HGV_DIM_ANGLE, C_ANY, bank_max, 90.0 * DEG),

    ENUM(SEC_HEATING, "model", model.vehicle.heating.kind, heating_words, 0),
    NUM(SEC_HEATING, "k", HGV_DIM_NONE, C_POS, model.vehicle.heating.k, 1.83e-4),
    NUM(SEC_HEATING, "density_exponent", HGV_DIM_NONE, C_POS, model.vehicle.heating.density_exponent, 0.5),
    NUM(SEC_HEATING, "velocity_exponent", HGV_DIM_NONE, C_POS, model.vehicle.heating.velocity_exponent, 3.0),
    NUM(SEC_HEATING, "nose_radius_exponent", HGV_DIM_NONE, C_NONNEG, model.vehicle.heating.nose_radius_exponent, 0.5),

    NUM(SEC_PLANET, "radius", HGV_DIM_LENGTH, C_POS, model.planet.radius, 6371e3),
    ENUM(SEC_PLANET, "gravity", model.planet.gravity, gravity_words, 0),
    NUM(SEC_PLANET, "mu", HGV_DIM_MU, C_POS, model.planet.mu, 3.986004418e14),
    NUM(SEC_PLANET, "g", HGV_DIM_ACCEL, C_POS, model.planet.g_const, HGV_G0),
    NUM(SEC_PLANET, "rotation_rate", HGV_DIM_RATE, C_ANY, model.planet.rotation_rate, 0.0),

    ENUM(SEC_ATMOSPHERE, "model", model.atmosphere.kind, atmosphere_words, 0),
    NUM(SEC_ATMOSPHERE, "density", HGV_DIM_DENSITY, C_POS, model.atmosphere.rho0, 1.225),
    NUM(SEC_ATMOSPHERE, "scale_height", HGV_DIM_LENGTH, C_POS, model.atmosphere.scale_height, 7500.0),

    REQ(SEC_INITIAL, "altitude", HGV_DIM_LENGTH, C_ANY, x0[HGV_X_H]),
    REQ(SEC_INITIAL, "velocity", HGV_DIM_SPEED, C_POS, x0[HGV_X_V]),
    REQ(SEC_INITIAL, "flight_path_angle", HGV_DIM_ANGLE, C_BELOW_90, x0[HGV_X_GAMMA]),
    NUM(SEC_INITIAL, "heading", HGV_DIM_ANGLE, C_ANY, x0[HGV_X_PSI], 0.0),
    NUM(SEC_INITIAL, "latitude", HGV_DIM_ANGLE, C_BELOW_90, x0[HGV_X_PHI], 0.0),
    NUM(SEC_INITIAL, "longitude", HGV_DIM_ANGLE, C_ANY, x0[HGV_X_THETA], 0.0),

    STATES(FINAL),
    STATES(BOUND),

    NUM(SEC_LIMITS, "heat_flux", HGV_DIM_HEAT_FLUX, C_POS, limit[HGV_P_HEAT], INFINITY),
    NUM(SEC_LIMITS, "dynamic_pressure", HGV_DIM_PRESSURE, C_POS, limit[HGV_P_QBAR], INFINITY),
    NUM(SEC_LIMITS, "load_factor", HGV_DIM_LOAD, C_POS, limit[HGV_P_LOAD], INFINITY),

    ENUM(SEC_SIMULATE, "model", sim_model, sim_words, 0),
    NUM(SEC_SIMULATE, "step", HGV_DIM_TIME, C_POS, sim_step, 0.5),
    NUM(SEC_SIMULATE, "max_time", HGV_DIM_TIME, C_POS, sim_max_time, 1800.0),
    NUM(SEC_SIMULATE, "min_altitude", HGV_DIM_LENGTH, C_ANY, sim_min_altitude, 0.0),
    NUM(SEC_SIMULATE, "min_velocity", HGV_DIM_SPEED, C_NONNEG, sim_min_velocity, 500.0),

    {SEC_CASE, "law", K_LAW, HGV_DIM_NONE, C_ANY, C(law), 0, 1, NAN, NULL, NULL},
    {SEC_CASE, "lift_to_drag", K_NUM, HGV_DIM_NONE, C_POS, C(lift_to_drag), 0, 0, NAN, NULL, NULL},
    {SEC_CASE, "nose_radius", K_NUM, HGV_DIM_LENGTH, C_POS, C(nose_radius), 0, 0, NAN, NULL, NULL},
    {SEC_CASE, "scale_height", K_NUM, HGV_DIM_LENGTH, C_POS, C(scale_height), 0, 0, NAN, NULL, NULL},

    ENUM(SEC_SOLVE, "objective", objective, objective_words, 1),
    ENUM(SEC_SOLVE, "method", method, method_words, 0),
    {SEC_SOLVE, "intervals", K_INT, HGV_DIM_NONE, C_INTERVALS, P(intervals), 0, 0, 100, NULL, NULL},
    {SEC_SOLVE, "guess", K_LAW, HGV_DIM_NONE, C_ANY, P(guess), 0, 0, NAN, NULL, "straight-line"},
    NUM(SEC_SOLVE, "time_guess", HGV_DIM_TIME, C_POS, time_guess, 1000.0),
    NUM(SEC_SOLVE, "final_time_min", HGV_DIM_TIME, C_POS, final_time.lo, 1.0),
    NUM(SEC_SOLVE, "final_time_max", HGV_DIM_TIME, C_POS, final_time.hi, 20000.0),
    NUM(SEC_SOLVE, "recheck_tolerance", HGV_DIM_NONE, C_POS, recheck_tolerance, 1e-3),
    NUM(SEC_SOLVE, "recheck_path_tolerance", HGV_DIM_NONE, C_POS, recheck_path_tolerance, 0.01),
    NUM(SEC_SOLVE, "recheck_step", HGV_DIM_TIME, C_POS, recheck_step, 0.05),
    NUM(SEC_SOLVE, "mesh_tolerance", HGV_DIM_NONE, C_NONNEG, mesh_tolerance, 0.0),
    {SEC_SOLVE, "mesh_max_passes", K_INT, HGV_DIM_NONE, C_PASSES, P(mesh_max_passes), 0, 0, 8, NULL, NULL},
    {SEC_SOLVE, "mesh_max_intervals", K_INT, HGV_DIM_NONE, C_INTERVALS, P(mesh_max_intervals), 0, 0, 2000, NULL, NULL},
    {SEC_SOLVE, "coarse_intervals", K_INT, HGV_DIM_NONE, C_COARSE, P(coarse_intervals), 0, 0, 25, NULL, NULL},
};
// clang-format on
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

static double *num_at(void *base, const key_def *d)
{
    return (double *)(void *)((char *)base + d->off);
}
static double num_get(const void *base, const key_def *d)
{
    return *(const double *)(const void *)((const char *)base + d->off);
}
static char *str_at(void *base, const key_def *d)
{
    return (char *)base + d->off;
}

static int find_key(int sec, const char *key)
{
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].sec == sec && !strcmp(keys[i].key, key)) return i;
    return -1;
}

static int find_section(const char *name)
{
    for (int s = 0; s < SEC_COUNT; s++)
        if (!strcmp(sec_names[s], name)) return s;
    return -1;
}

/* "mass, area, ..." for a section, or the words of an enum. */
static void list_keys(int sec, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < NKEYS && n < size; i++)
        if (keys[i].sec == sec) n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", keys[i].key);
}

static void list_words(const enum_word *w, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (; w->word && n < size; w++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", w->word);
}

/* Copy with a length check: 0, or -1 when src does not fit. */
static int copy_fit(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size) return -1;
    memcpy(dst, src, n + 1);
    return 0;
}

/* ---- defaults ------------------------------------------------------------ */
static void set_key_default(void *base, const key_def *d)
{
    switch (d->kind) {
    case K_NUM:
        *num_at(base, d) = d->def;
        break;
    case K_FIXED:
        break; /* its _min / _max entries set the pair */
    case K_INT:
        *(int *)(void *)str_at(base, d) = (int)d->def;
        break;
    case K_ENUM:
        memcpy(str_at(base, d), &d->words[0].value, sizeof(int));
        break;
    case K_STR:
        snprintf(str_at(base, d), d->size, "%s", d->sdef ? d->sdef : "");
        break;
    case K_LAW:
        snprintf(str_at(base, d), HGV_NAME_LEN, "%s", d->sdef ? d->sdef : "");
        break;
    }
}

static void set_defaults(hgv_problem *p)
{
    memset(p, 0, sizeof *p);
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].sec != SEC_CASE) set_key_default(p, &keys[i]);
}

/* ---- collect: libinih with our line reader ------------------------------- */
typedef struct {
    int line;
    int header; /* 1: a [section] line, text holds the section name */
    int bad;    /* header with text after ']', or key too long for key[] */
    char key[HGV_NAME_LEN];
    char text[256];
} entry;

typedef struct {
    const char *pos; /* next unread character */
    int lineno;      /* lines handed to libinih so far */
    int long_line;   /* line number of a line too long for libinih's buffer, or 0 */
    int max_line;    /* size of libinih's line buffer */
    int nomem;
    entry *e;
    int n, cap;
} collector;

static entry *push_entry(collector *c)
{
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 64;
        entry *grown = hgv_realloc(c->e, sizeof *grown * (size_t)cap);
        if (!grown) {
            c->nomem = 1;
            return NULL;
        }
        c->e = grown;
        c->cap = cap;
    }
    entry *e = &c->e[c->n++];
    memset(e, 0, sizeof *e);
    e->line = c->lineno;
    return e;
}

/* Trim blanks at both ends of s[0..n), into dst[size]. */
static void trim_into(char *dst, size_t size, const char *s, size_t n)
{
    while (n && isspace((unsigned char)*s))
        s++, n--;
    while (n && isspace((unsigned char)s[n - 1]))
        n--;
    if (n >= size) n = size - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

/* A line starting with '[': record the section as libinih will see it
 * (']' ends the name unless an inline ';' comment, after a blank, comes
 * first — then libinih reports the line as an error itself). */
static void note_header(collector *c, const char *line)
{
    const char *end = line + 1;
    while (*end && *end != ']' && !(*end == ';' && isspace((unsigned char)end[-1])))
        end++;
    if (*end != ']') return;
    entry *e = push_entry(c);
    if (!e) return;
    e->header = 1;
    trim_into(e->text, sizeof e->text, line + 1, (size_t)(end - line - 1));
    const char *rest = end + 1;
    while (isspace((unsigned char)*rest))
        rest++;
    e->bad = *rest && *rest != ';' && *rest != '#';
}

/* fgets-style reader for ini_parse_stream over an in-memory text. */
static char *read_line(char *str, int num, void *stream)
{
    collector *c = stream;
    if (!*c->pos || c->long_line || c->nomem) return NULL;
    const char *s = c->pos;
    size_t len = strcspn(s, "\n");
    c->pos = s[len] ? s + len + 1 : s + len;
    c->lineno++;
    if (c->lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3, len -= 3; /* UTF-8 BOM */
    while (len && isspace((unsigned char)s[len - 1]))                       /* blanks and the '\r' of CRLF */
        len--;
    while (len && isspace((unsigned char)*s))
        s++, len--; /* no continuation lines */
    /* libinih's line buffer, and never more than an entry holds (a value
     * must not be truncated silently, whatever INI_MAX_LINE libinih has) */
    c->max_line = num < (int)sizeof c->e->text ? num : (int)sizeof c->e->text;
    if (len + 3 > (size_t)c->max_line) { /* libinih needs room for "\r\n\0" */
        c->long_line = c->lineno;
        return NULL;
    }
    memcpy(str, s, len);
    str[len] = '\0';
    if (str[0] == '[') note_header(c, str);
    return str;
}

#if INI_HANDLER_LINENO
static int on_pair(void *user, const char *section, const char *name, const char *value, int lineno)
{
    (void)lineno; /* our reader counts lines */
#else
static int on_pair(void *user, const char *section, const char *name, const char *value)
{
#endif
    (void)section; /* ours comes from the reader, untrimmed and untruncated */
    collector *c = user;
    entry *e = push_entry(c);
    if (!e) return 0;
    e->bad = copy_fit(e->key, sizeof e->key, name) != 0;
    if (e->bad) snprintf(e->key, sizeof e->key, "%s", name);     /* truncated, for the message */
    snprintf(e->text, sizeof e->text, "%s", value ? value : ""); /* fits: read_line caps lines */
    return 1;
}

/* ---- interpret ----------------------------------------------------------- */
typedef struct {
    hgv_problem *p;
    hgv_error *err;
    const char *file;
    const entry *e;
    int sec;                 /* current section, -1 before any */
    hgv_case *cs;            /* current [case NAME], or NULL */
    int sec_line[SEC_COUNT]; /* header line of each section present (cases: the first) */
    int key_line[NKEYS];     /* line where each key was set, 0 if unset (case keys: current case) */
    int deferred[NKEYS];     /* entry index + 1 of a DIM_LIFT key, applied once aero is known */
} interp;

static hgv_status bad_at(const interp *s, int line, const char *key, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static hgv_status bad_at(const interp *s, int line, const char *key, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return hgv_error_set_at(s->err, HGV_ERR_INPUT, "hgv_problem_parse", s->file, line, key, "%s", msg);
}

/* "section.key" for key text k of section sec ("case.NAME.key" in a case). */
static void key_text(const interp *s, int sec, const char *k, char *buf, size_t size)
{
    if (sec == SEC_CASE && s->cs)
        snprintf(buf, size, "case.%s.%s", s->cs->name, k);
    else
        snprintf(buf, size, "%s.%s", sec_names[sec], k);
}

static void full_key(const interp *s, int i, char *buf, size_t size)
{
    key_text(s, keys[i].sec, keys[i].key, buf, size);
}

/* Value check of key d; returns the requirement violated, or NULL. */
static const char *check_value(key_check c, double v)
{
    switch (c) {
    case C_ANY:
        return NULL;
    case C_POS:
        return v > 0.0 ? NULL : "must be > 0";
    case C_NONNEG:
        return v >= 0.0 ? NULL : "must be >= 0";
    case C_BELOW_90:
        return fabs(v) < 90.0 * DEG ? NULL : "must lie strictly between -90 deg and 90 deg";
    case C_INTERVALS:
        return v >= 2 && v <= MAX_INTERVALS ? NULL : "must be an integer from 2 to 100000";
    case C_PASSES:
        return v >= 1 && v <= 100 ? NULL : "must be an integer from 1 to 100";
    case C_COARSE:
        return v == 0 || (v >= 2 && v <= MAX_INTERVALS) ? NULL : "must be 0 (no coarse start) or an integer from 2 to 100000";
    }
    return NULL;
}

static int lift_dim(const hgv_problem *p)
{
    return hgv_aero_control_is_alpha(&p->model.vehicle.aero) ? HGV_DIM_ANGLE : HGV_DIM_NONE;
}

/* "ballistic, glide, ..." from laws.h's table. */
static void list_laws(char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (const hgv_law *l = hgv_law_table(); l->name && n < size; l++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", l->name);
}

static hgv_status apply_number(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    const key_def *d = &keys[i];
    char msg[400];
    double v;
    int dim = d->dim == DIM_LIFT ? lift_dim(s->p) : d->dim;
    if (hgv_units_parse(e->text, (hgv_dim)dim, &v, msg, sizeof msg)) return bad_at(s, e->line, fk, "%s", msg);
    const char *why = check_value(d->check, v);
    if (why) return bad_at(s, e->line, fk, "%s, got '%s'", why, e->text);
    if (d->kind == K_FIXED) {
        hgv_bound *b = (hgv_bound *)(void *)str_at(base, d);
        b->lo = b->hi = v;
    } else {
        *num_at(base, d) = v;
    }
    return HGV_OK;
}

static hgv_status apply_int(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    char *end;
    errno = 0;
    long v = strtol(e->text, &end, 10);
    if (*end || end == e->text || errno || v < INT_MIN || v > INT_MAX)
        return bad_at(s, e->line, fk, "expected an integer (no unit), got '%s'", e->text);
    const char *why = check_value(keys[i].check, (double)v);
    if (why) return bad_at(s, e->line, fk, "%s, got '%s'", why, e->text);
    *(int *)(void *)str_at(base, &keys[i]) = (int)v;
    return HGV_OK;
}

static hgv_status apply_word(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    const key_def *d = &keys[i];
    char list[300];
    if (d->kind == K_LAW) {
        if (!hgv_law_find(e->text) && !(d->sdef && !strcmp(d->sdef, e->text))) {
            list_laws(list, sizeof list);
            return bad_at(s, e->line, fk, "unknown law '%s'; expected %s%s%s", e->text,
                          d->sdef ? d->sdef : "", d->sdef ? " or one of " : "one of ", list);
        }
        if (copy_fit(str_at(base, d), HGV_NAME_LEN, e->text))
            return bad_at(s, e->line, fk, "too long (at most %d characters)", HGV_NAME_LEN - 1);
        return HGV_OK;
    }
    for (const enum_word *w = d->words; w->word; w++)
        if (!strcmp(w->word, e->text)) {
            memcpy(str_at(base, d), &w->value, sizeof(int));
            return HGV_OK;
        }
    list_words(d->words, list, sizeof list);
    return bad_at(s, e->line, fk, "unknown value '%s'; expected one of %s", e->text, list);
}

/* Apply key i from entry e to the problem or the current case. */
static hgv_status apply_key(const interp *s, int i, const entry *e)
{
    const key_def *d = &keys[i];
    void *base = d->sec == SEC_CASE ? (void *)s->cs : (void *)s->p;
    char fk[KEYBUF];
    full_key(s, i, fk, sizeof fk);
    if (!e->text[0]) return bad_at(s, e->line, fk, "empty value");
    switch (d->kind) {
    case K_NUM:
    case K_FIXED:
        return apply_number(s, i, e, base, fk);
    case K_INT:
        return apply_int(s, i, e, base, fk);
    case K_ENUM:
    case K_LAW:
        return apply_word(s, i, e, base, fk);
    case K_STR:
        if (copy_fit(str_at(base, d), d->size, e->text))
            return bad_at(s, e->line, fk, "too long (at most %zu characters)", d->size - 1);
        return HGV_OK;
    }
    return HGV_OK;
}

/* [ipopt] NAME = VALUE: integer, else number, else string, by its text. */
static hgv_status apply_option(interp *s, const entry *e)
{
    hgv_problem *p = s->p;
    char fk[HGV_NAME_LEN + 8];
    snprintf(fk, sizeof fk, "ipopt.%s", e->key);
    if (!e->text[0]) return bad_at(s, e->line, fk, "empty value");
    for (const char *c = e->key; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_')
            return bad_at(s, e->line, fk, "an Ipopt option name is letters, digits and '_'");
    for (int i = 0; i < p->nsolver_options; i++)
        if (!strcmp(p->solver_options[i].name, e->key))
            return bad_at(s, e->line, fk, "duplicate option (first set at line %d)",
                          p->solver_options[i].line);
    if (p->nsolver_options == HGV_MAX_SOLVER_OPTIONS)
        return bad_at(s, e->line, fk, "too many options (at most %d)", HGV_MAX_SOLVER_OPTIONS);
    hgv_solver_option *o = &p->solver_options[p->nsolver_options];
    memset(o, 0, sizeof *o);
    if (copy_fit(o->name, sizeof o->name, e->key) || copy_fit(o->sval, sizeof o->sval, e->text))
        return bad_at(s, e->line, fk, "too long (at most %d characters)", HGV_NAME_LEN - 1);
    char *end;
    int rc;
    errno = 0;
    o->ival = strtol(e->text, &end, 10);
    o->type = HGV_OPT_STR;
    if (!*end && !errno)
        o->type = HGV_OPT_INT, o->nval = (double)o->ival;
    else if (!(rc = hgv_units_number(e->text, &o->nval)))
        o->type = HGV_OPT_NUM;
    else if (rc == -2)
        return bad_at(s, e->line, fk, "'%s' is outside the range of a double", e->text);
    o->line = e->line;
    p->nsolver_options++;
    return HGV_OK;
}

static hgv_status on_entry_key(interp *s, int idx)
{
    const entry *e = &s->e[idx];
    if (s->sec < 0)
        return bad_at(s, e->line, e->key, "key outside any section (add a [section] header above it)");
    if (!e->key[0]) return bad_at(s, e->line, sec_names[s->sec], "missing key name before '='");
    if (e->bad) {
        char fk[KEYBUF];
        key_text(s, s->sec, e->key, fk, sizeof fk);
        return bad_at(s, e->line, fk, "key name too long (at most %d characters)", HGV_NAME_LEN - 1);
    }
    if (s->sec == SEC_IPOPT) return apply_option(s, e);
    int i = find_key(s->sec, e->key);
    if (i < 0) {
        char list[512], fk[KEYBUF];
        list_keys(s->sec, list, sizeof list);
        key_text(s, s->sec, e->key, fk, sizeof fk);
        return bad_at(s, e->line, fk, "unknown key '%s' in [%s]; expected one of %s", e->key,
                      sec_names[s->sec], list);
    }
    if (s->key_line[i]) {
        char fk[KEYBUF];
        full_key(s, i, fk, sizeof fk);
        return bad_at(s, e->line, fk, "duplicate key (first set at line %d)", s->key_line[i]);
    }
    s->key_line[i] = e->line;
    if (keys[i].dim == DIM_LIFT) {
        s->deferred[i] = idx + 1; /* its unit depends on aero, which may come later */
        return HGV_OK;
    }
    return apply_key(s, i, e);
}

/* What key d takes, for messages: "a mass: kg, lb", "one of polar, ...". */
static void describe(const interp *s, const key_def *d, char *buf, size_t size)
{
    int dim = d->dim == DIM_LIFT ? lift_dim(s->p) : d->dim;
    char list[300];
    switch (d->kind) {
    case K_NUM:
    case K_FIXED:
        snprintf(buf, size, "%s: %s", hgv_units_dim_name((hgv_dim)dim), hgv_units_list((hgv_dim)dim));
        break;
    case K_INT:
        snprintf(buf, size, "an integer");
        break;
    case K_STR:
        snprintf(buf, size, "text");
        break;
    case K_ENUM:
        list_words(d->words, list, sizeof list);
        snprintf(buf, size, "one of %s", list);
        break;
    case K_LAW:
        list_laws(list, sizeof list);
        snprintf(buf, size, "a law: %s", list);
        break;
    }
}

/* A required key of section sec (or of the current case) that was never set:
 * the error names the section's header line, or line 0 when it is absent. */
static hgv_status missing(const interp *s, int i, const char *why)
{
    char fk[KEYBUF], what[400], sec[KEYBUF];
    const key_def *d = &keys[i];
    full_key(s, i, fk, sizeof fk);
    describe(s, d, what, sizeof what);
    int line = d->sec == SEC_CASE && s->cs ? s->cs->line : s->sec_line[d->sec];
    if (d->sec == SEC_CASE && s->cs)
        snprintf(sec, sizeof sec, "case %s", s->cs->name);
    else
        snprintf(sec, sizeof sec, "%s", sec_names[d->sec]);
    if (!line)
        return bad_at(s, 0, fk, "missing required key '%s' (%s): the file has no [%s] section%s", d->key,
                      what, sec, why);
    return bad_at(s, line, fk, "missing required key '%s' (%s) in [%s]%s", d->key, what, sec, why);
}

/* End of a [case NAME]: its law is required; its key lines start afresh. */
static hgv_status close_case(interp *s)
{
    if (!s->cs) return HGV_OK;
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].sec == SEC_CASE && keys[i].required && !s->key_line[i]) return missing(s, i, "");
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].sec == SEC_CASE) s->key_line[i] = 0;
    s->cs = NULL;
    return HGV_OK;
}

static int case_name_ok(const char *name)
{
    if (!*name) return 0;
    for (; *name; name++)
        if (!isalnum((unsigned char)*name) && !strchr("._+-", *name)) return 0;
    return 1;
}

static hgv_status open_case(interp *s, const entry *e, const char *name)
{
    hgv_problem *p = s->p;
    char fk[HGV_NAME_LEN + 8];
    snprintf(fk, sizeof fk, "case.%.*s", HGV_NAME_LEN, name);
    if (!case_name_ok(name))
        return bad_at(s, e->line, fk, "a case needs a name of letters, digits and . _ + - ([case NAME])");
    if (strlen(name) >= HGV_NAME_LEN)
        return bad_at(s, e->line, fk, "case name too long (at most %d characters)", HGV_NAME_LEN - 1);
    for (int c = 0; c < p->ncases; c++)
        if (!strcmp(p->cases[c].name, name))
            return bad_at(s, e->line, fk, "case names must be unique: '%s' is also at line %d", name,
                          p->cases[c].line);
    if (p->ncases == HGV_MAX_CASES)
        return bad_at(s, e->line, fk, "too many cases (at most %d)", HGV_MAX_CASES);
    hgv_case *cs = &p->cases[p->ncases++];
    memset(cs, 0, sizeof *cs);
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].sec == SEC_CASE) set_key_default(cs, &keys[i]);
    snprintf(cs->name, sizeof cs->name, "%s", name);
    cs->line = e->line;
    s->cs = cs;
    if (!s->sec_line[SEC_CASE]) s->sec_line[SEC_CASE] = e->line;
    return HGV_OK;
}

static hgv_status on_entry_header(interp *s, const entry *e)
{
    hgv_status st = close_case(s);
    if (st) return st;
    if (e->bad) return bad_at(s, e->line, e->text, "unexpected text after ']' of [%s]", e->text);
    if (!strncmp(e->text, "case", 4) && (!e->text[4] || isspace((unsigned char)e->text[4]))) {
        const char *name = e->text + 4;
        while (isspace((unsigned char)*name))
            name++;
        s->sec = SEC_CASE;
        return open_case(s, e, name);
    }
    int sec = find_section(e->text);
    if (sec < 0 || sec == SEC_CASE) {
        char list[300];
        size_t n = 0;
        for (int k = 0; k < SEC_COUNT; k++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s%s", k ? ", " : "", sec_names[k],
                                  k == SEC_CASE ? " NAME" : "");
        return bad_at(s, e->line, e->text, "unknown section [%s]; expected one of %s", e->text, list);
    }
    if (s->sec_line[sec])
        return bad_at(s, e->line, e->text, "section [%s] appears twice (first at line %d)", e->text,
                      s->sec_line[sec]);
    s->sec = sec;
    s->sec_line[sec] = e->line;
    if (sec == SEC_SOLVE) s->p->has_solve = 1;
    return HGV_OK;
}

/* ---- cross-checks -------------------------------------------------------- */
/* Line of key i (0 when unset or when lines is NULL). */
static int line_of(const int *lines, int i)
{
    return lines ? lines[i] : 0;
}

static hgv_status cross_at(const hgv_problem *p, hgv_error *err, const int *lines, int i, const char *fmt,
                           ...)
#ifdef __GNUC__
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static hgv_status cross_at(const hgv_problem *p, hgv_error *err, const int *lines, int i, const char *fmt,
                           ...)
{
    char msg[512], fk[KEYBUF];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(fk, sizeof fk, "%s.%s", sec_names[keys[i].sec], keys[i].key);
    return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, line_of(lines, i), fk, "%s",
                            msg);
}

/* "30000 m", "-90 deg", "0.6": a value of key d for messages. */
static const char *show(const hgv_problem *p, const key_def *d, double v, char *buf, size_t size)
{
    int dim = d->dim == DIM_LIFT ? lift_dim(p) : d->dim;
    if (dim == HGV_DIM_ANGLE)
        snprintf(buf, size, "%.9g deg", v / DEG);
    else
        snprintf(buf, size, "%.9g%s%s", v, dim == HGV_DIM_NONE ? "" : " ", hgv_units_si((hgv_dim)dim));
    return buf;
}

/* Every KEY_min <= KEY_max of the table (vehicle lift and bank, [final],
 * [bounds], solve.final_time). */
static hgv_status check_pairs(const hgv_problem *p, const int *lines, hgv_error *err)
{
    for (int i = 0; i < NKEYS; i++) {
        size_t n = strlen(keys[i].key);
        if (keys[i].kind != K_NUM || keys[i].sec == SEC_CASE || n < 5 || strcmp(keys[i].key + n - 4, "_min"))
            continue;
        char hi_key[HGV_NAME_LEN];
        snprintf(hi_key, sizeof hi_key, "%.*s_max", (int)(n - 4), keys[i].key);
        int j = find_key(keys[i].sec, hi_key);
        if (j < 0) continue;
        double lo = num_get(p, &keys[i]), hi = num_get(p, &keys[j]);
        if (!(lo > hi)) continue;
        int at =
            line_of(lines, i) || !line_of(lines, j) ? i : j; /* KEY_min, unless only KEY_max was written */
        char a[64], b[64];
        return cross_at(p, err, lines, at, "%s = %s must not exceed %s = %s", keys[i].key,
                        show(p, &keys[i], lo, a, sizeof a), keys[j].key, show(p, &keys[j], hi, b, sizeof b));
    }
    return HGV_OK;
}

/* The initial state must lie within [bounds], and the [final] range must
 * meet it. */
static hgv_status check_in_bounds(const hgv_problem *p, const int *lines, hgv_error *err)
{
    for (int i = 0; i < NKEYS; i++) {
        const key_def *d = &keys[i];
        if (d->sec == SEC_INITIAL) {
            int x = (int)((d->off - P(x0)) / sizeof(double));
            const hgv_bound *b = &p->xpath[x];
            char v[64], lo[64], hi[64];
            if (p->x0[x] < b->lo || p->x0[x] > b->hi)
                return cross_at(p, err, lines, i, "%s lies outside [bounds] %s_min .. %s_max = %s .. %s",
                                show(p, d, p->x0[x], v, sizeof v), d->key, d->key,
                                show(p, d, b->lo, lo, sizeof lo), show(p, d, b->hi, hi, sizeof hi));
        } else if (d->sec == SEC_FINAL && d->kind == K_FIXED) {
            int x = (int)((d->off - P(xf)) / sizeof(hgv_bound));
            const hgv_bound *f = &p->xf[x], *b = &p->xpath[x];
            if (f->lo <= b->hi && f->hi >= b->lo) continue;
            /* name KEY when it was written (or is fixed), else the bound at fault */
            int at = line_of(lines, i) || (!lines && f->lo == f->hi) ? i : f->lo > b->hi ? i + 1 : i + 2;
            char flo[64], fhi[64], lo[64], hi[64];
            return cross_at(p, err, lines, at,
                            "final %s .. %s lies outside [bounds] %s_min .. %s_max = %s .. %s",
                            show(p, d, f->lo, flo, sizeof flo), show(p, d, f->hi, fhi, sizeof fhi), d->key,
                            d->key, show(p, d, b->lo, lo, sizeof lo), show(p, d, b->hi, hi, sizeof hi));
        }
    }
    return HGV_OK;
}

/* A flight of span / step RK4 steps ([simulate] max_time / step, [solve]
 * final_time_max / recheck_step) may take at most HGV_MAX_STEPS steps: no
 * problem file can ask for an endless simulation (or a step below the
 * resolution of t, where t + step == t). */
static hgv_status check_steps(const hgv_problem *p, const int *lines, hgv_error *err, int sec,
                              const char *span_key, const char *step_key)
{
    int i = find_key(sec, span_key), j = find_key(sec, step_key);
    double span = num_get(p, &keys[i]), step = num_get(p, &keys[j]);
    if (span / step <= HGV_MAX_STEPS) return HGV_OK;
    int at = line_of(lines, j) || !line_of(lines, i) ? j : i; /* the step, unless only the span was written */
    return cross_at(p, err, lines, at,
                    "%s / %s = %.9g s / %.9g s is %.3g RK4 steps, more than %d: raise %s or lower %s",
                    span_key, step_key, span, step, span / step, HGV_MAX_STEPS, step_key, span_key);
}

/* r = R + h > 0: the start, and a fixed or bounded final altitude, lie
 * above the planet's centre. */
static hgv_status check_altitudes(const hgv_problem *p, const int *lines, hgv_error *err)
{
    double R = p->model.planet.radius;
    char h[64], r[64];
    int i = find_key(SEC_INITIAL, "altitude");
    if (!(p->x0[HGV_X_H] > -R))
        return cross_at(p, err, lines, i, "%s puts the start at or below the planet's centre (radius %s)",
                        show(p, &keys[i], p->x0[HGV_X_H], h, sizeof h), show(p, &keys[i], R, r, sizeof r));
    const hgv_bound *f = &p->xf[HGV_X_H];
    if (f->hi > -R) return HGV_OK;
    int fixed = find_key(SEC_FINAL, "altitude"), at = line_of(lines, fixed) || !lines ? fixed : fixed + 2;
    return cross_at(p, err, lines, at,
                    "a final altitude of at most %s lies at or below the planet's centre (radius %s)",
                    show(p, &keys[fixed], f->hi, h, sizeof h), show(p, &keys[fixed], R, r, sizeof r));
}

/* The model must give finite rates and path quantities at the initial
 * state, with the lift control at either bound and zero bank: a file whose
 * values are each finite but together absurd (V = 1e300 m/s, m = 1e-300 kg)
 * is bad input, reported here rather than as a non-finite evaluation at the
 * simulator's or optimiser's first step. */
static hgv_status check_initial_model(const hgv_problem *p, hgv_error *err)
{
    static const char *const xname[HGV_NX] = {"dh/dt", "dtheta/dt", "dphi/dt",
                                              "dV/dt", "dgamma/dt", "dpsi/dt"};
    static const char *const pname[HGV_NP] = {"heat flux", "dynamic pressure", "load factor"};
    const double lift[2] = {p->lift_min, p->lift_max};
    for (int b = 0; b < 2; b++) {
        double u[HGV_NU] = {lift[b], 0.0}, xdot[HGV_NX], path[HGV_NP];
        hgv_dynamics_eval_d(&p->model, p->x0, u, xdot, path);
        const char *bad = NULL;
        for (int i = 0; i < HGV_NX && !bad; i++)
            if (!isfinite(xdot[i])) bad = xname[i];
        for (int i = 0; i < HGV_NP && !bad; i++)
            if (!isfinite(path[i])) bad = pname[i];
        if (bad)
            return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", p->file, 0, "initial",
                                    "the model gives a non-finite %s at the initial state (lift control %s = "
                                    "%.9g, bank 0): some value is far outside any physical range",
                                    bad, b ? "lift_max" : "lift_min", lift[b]);
    }
    return HGV_OK;
}

static hgv_status check_values(const hgv_problem *p, const int *lines, hgv_error *err)
{
    hgv_status st = check_pairs(p, lines, err);
    if (!st) st = check_in_bounds(p, lines, err);
    if (!st) st = check_altitudes(p, lines, err);
    if (!st) st = check_steps(p, lines, err, SEC_SIMULATE, "max_time", "step");
    if (!st) st = check_steps(p, lines, err, SEC_SOLVE, "final_time_max", "recheck_step");
    if (!st) st = check_initial_model(p, err);
    return st;
}

/* [final] KEY fixes the state; KEY_min / KEY_max may not be given as well. */
static hgv_status check_fixed_final(const interp *s)
{
    for (int i = 0; i < NKEYS; i++) {
        if (keys[i].kind != K_FIXED || !s->key_line[i]) continue;
        for (int j = i + 1; j <= i + 2; j++) /* FINAL() puts _min, _max right after */
            if (s->key_line[j])
                return cross_at(s->p, s->err, s->key_line, j, "final.%s is fixed (line %d); remove %s",
                                keys[i].key, s->key_line[i], keys[j].key);
    }
    return HGV_OK;
}

/* Keys that belong to one aerodynamic or heating model only, and the keys
 * each model requires. */
static hgv_status check_models(interp *s)
{
    hgv_problem *p = s->p;
    hgv_aero_kind aero = p->model.vehicle.aero.kind;
    int cd0 = find_key(SEC_VEHICLE, "cd0"), k = find_key(SEC_VEHICLE, "k");
    int ld = find_key(SEC_VEHICLE, "lift_to_drag");
    if (aero == HGV_AERO_POLAR) {
        if (!s->key_line[cd0]) return missing(s, cd0, " (aero = polar)");
        if (!s->key_line[k]) return missing(s, k, " (aero = polar)");
    } else {
        int extra = s->key_line[cd0] ? cd0 : s->key_line[k] ? k : -1;
        if (extra >= 0) return cross_at(p, s->err, s->key_line, extra, "applies only to aero = polar");
    }
    int tab = find_key(SEC_VEHICLE, "table");
    if (aero == HGV_AERO_TABLE) {
        if (!s->key_line[tab]) return missing(s, tab, " (aero = table: the CSV file of C_L and C_D)");
        hgv_status st = hgv_aero_table_read(p->file, p->aero_table, p->aero_table_path, sizeof p->aero_table_path,
                                            &p->model.vehicle.aero.table, s->err);
        if (st != HGV_OK) return st;
    } else if (s->key_line[tab]) {
        return cross_at(p, s->err, s->key_line, tab, "applies only to aero = table");
    }
    if (aero == HGV_AERO_CONSTANT_LD && !s->key_line[ld]) return missing(s, ld, " (aero = constant-ld)");
    int rot = find_key(SEC_PLANET, "rotation_rate");
    if (p->sim_model == HGV_SIM_PAPER && p->model.planet.rotation_rate != 0.0)
        return cross_at(p, s->err, s->key_line, rot,
                        "the paper's simulator (simulate.model = paper) has no rotating Earth; set 0");
    if (p->sim_model == HGV_SIM_PAPER && !s->key_line[ld])
        return missing(s, ld, " (the paper's simulator, simulate.model = paper, uses it)");
    if (p->model.vehicle.heating.kind == HGV_HEATING_SHUTTLE) {
        if (aero != HGV_AERO_SHUTTLE)
            return cross_at(
                p, s->err, s->key_line, find_key(SEC_HEATING, "model"),
                "model = shuttle needs vehicle.aero = shuttle (the formula takes the angle of attack)");
        static const char *const sg_only[] = {"k", "density_exponent", "velocity_exponent",
                                              "nose_radius_exponent"};
        for (int j = 0; j < 4; j++) {
            int kj = find_key(SEC_HEATING, sg_only[j]);
            if (s->key_line[kj])
                return cross_at(p, s->err, s->key_line, kj, "applies only to model = sutton-graves");
        }
    }
    return HGV_OK;
}

/* Lift-control bounds, once aero is known: C_L for polar / constant-ld
 * (lift_max required, lift_min default 0), alpha for shuttle (default
 * -90 deg .. 90 deg). */
static hgv_status apply_lift(interp *s)
{
    int lo = find_key(SEC_VEHICLE, "lift_min"), hi = find_key(SEC_VEHICLE, "lift_max");
    int alpha = lift_dim(s->p) == HGV_DIM_ANGLE;
    const hgv_aero_table *t = &s->p->model.vehicle.aero.table;
    int table = s->p->model.vehicle.aero.kind == HGV_AERO_TABLE;
    s->p->lift_min = table ? t->alpha[0] : alpha ? -90.0 * DEG : 0.0;
    s->p->lift_max = table ? t->alpha[t->na - 1] : alpha ? 90.0 * DEG : NAN;
    if (!alpha && !s->deferred[hi]) return missing(s, hi, " (the largest C_L; the lift control is C_L)");
    hgv_status st = HGV_OK;
    if (s->deferred[lo]) st = apply_key(s, lo, &s->e[s->deferred[lo] - 1]);
    if (!st && s->deferred[hi]) st = apply_key(s, hi, &s->e[s->deferred[hi] - 1]);
    for (int k = 0; k < 2 && !st && table; k++) { /* alpha bounds within the table's alpha range */
        double v = k ? s->p->lift_max : s->p->lift_min;
        if (v < t->alpha[0] - 1e-12 || v > t->alpha[t->na - 1] + 1e-12)
            st = cross_at(s->p, s->err, s->key_line, k ? hi : lo,
                          "%g deg lies outside the table's angles of attack, %g .. %g deg", v / DEG, t->alpha[0] / DEG,
                          t->alpha[t->na - 1] / DEG);
    }
    return st;
}

static hgv_status check_required(const interp *s)
{
    for (int i = 0; i < NKEYS; i++) {
        const key_def *d = &keys[i];
        if (!d->required || d->sec == SEC_CASE || s->key_line[i]) continue;
        if (s->sec_line[d->sec] || sec_required(d->sec)) return missing(s, i, "");
    }
    return HGV_OK;
}

static hgv_status finish(interp *s)
{
    hgv_status st;
    if ((st = close_case(s))) return st;
    s->cs = NULL;
    if ((st = check_required(s))) return st;
    if ((st = check_models(s))) return st;
    if ((st = apply_lift(s))) return st;
    if ((st = check_fixed_final(s))) return st;
    return check_values(s->p, s->key_line, s->err);
}

static hgv_status interpret(interp *s, int n)
{
    if (!n)
        return bad_at(s, 0, "",
                      "no [section] and no key = value: an empty problem file (format: problems/README.md)");
    s->sec = -1;
    for (int k = 0; k < n; k++) {
        hgv_status st = s->e[k].header ? on_entry_header(s, &s->e[k]) : on_entry_key(s, k);
        if (st) return st;
    }
    return finish(s);
}

/* Collect the entries of text; report a syntax error, an over-long line or
 * memory exhaustion. */
static hgv_status collect_entries(const char *text, collector *c, const interp *s)
{
    memset(c, 0, sizeof *c);
    c->pos = text;
    int rc = ini_parse_stream(read_line, c, on_pair, c);
    if (c->nomem || rc == -2)
        return hgv_error_set(s->err, HGV_ERR_NOMEM, "hgv_problem_parse", "out of memory reading %s", s->file);
    if (c->long_line && (rc <= 0 || rc > c->long_line))
        return bad_at(s, c->long_line, "", "line too long (at most %d characters)", c->max_line - 3);
    if (rc > 0)
        return bad_at(s, rc, "",
                      "syntax error: expected '[section]', 'key = value' or a comment (';' or '#'), "
                      "and ']' to close a section name");
    return HGV_OK;
}

hgv_status hgv_problem_parse(const char *text, const char *name, hgv_problem *p, hgv_error *err)
{
    hgv_error_clear(err);
    if (!text || !p) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "text and p must not be NULL");
    if (!name) name = "<string>";
    set_defaults(p);
    snprintf(p->file, sizeof p->file, "%s", name);
    interp s;
    memset(&s, 0, sizeof s);
    s.p = p;
    s.err = err;
    s.file = name;
    collector c;
    hgv_status st = collect_entries(text, &c, &s);
    if (!st) {
        s.e = c.e;
        st = interpret(&s, c.n);
    }
    hgv_free(c.e);
    return st;
}

/* Read a whole file into a NUL-terminated buffer (caller frees). */
static hgv_status slurp(const char *path, char **out, hgv_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return hgv_error_set_at(err, HGV_ERR_IO, "hgv_problem_read", path, 0, "", "cannot open: %s",
                                strerror(errno));
    struct stat sb;
    if (!fstat(fileno(f), &sb) && S_ISDIR(sb.st_mode)) { /* fopen opens one; fread would fail with EISDIR */
        fclose(f);
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                                "is a directory, not a problem file");
    }
    char *buf = hgv_malloc((size_t)MAX_FILE_BYTES + 1);
    if (!buf) {
        fclose(f);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_problem_read", "out of memory reading %s", path);
    }
    size_t n = fread(buf, 1, (size_t)MAX_FILE_BYTES + 1, f);
    int bad = ferror(f);
    fclose(f);
    hgv_status st = HGV_OK;
    if (bad)
        st = hgv_error_set_at(err, HGV_ERR_IO, "hgv_problem_read", path, 0, "", "cannot read: %s",
                              strerror(errno));
    else if (n > (size_t)MAX_FILE_BYTES)
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                              "larger than %ld bytes: not a problem file", MAX_FILE_BYTES);
    else if (memchr(buf, '\0', n))
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                              "contains a NUL byte: not a text file");
    if (st) {
        hgv_free(buf);
        return st;
    }
    buf[n] = '\0';
    *out = buf;
    return HGV_OK;
}

hgv_status hgv_problem_read(const char *path, hgv_problem *p, hgv_error *err)
{
    hgv_error_clear(err);
    if (!path || !p) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "path and p must not be NULL");
    char *text = NULL;
    hgv_status st = slurp(path, &text, err);
    if (st) return st;
    st = hgv_problem_parse(text, path, p, err);
    hgv_free(text);
    return st;
}

/* ---- set a numeric key --------------------------------------------------- */
/* Index of the numeric key "section.key" of the problem (not of a case), or -1. */
static int find_numeric(const char *key)
{
    char sec[HGV_NAME_LEN];
    const char *dot = strchr(key, '.');
    if (!dot || dot - key >= (long)sizeof sec) return -1;
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - key), key);
    int s = find_section(sec), i = s >= 0 && s != SEC_CASE ? find_key(s, dot + 1) : -1;
    if (i < 0 || keys[i].kind == K_STR || keys[i].kind == K_ENUM || keys[i].kind == K_LAW) return -1;
    return i;
}

hgv_status hgv_problem_set_number(hgv_problem *p, const char *key, double value, hgv_error *err)
{
    hgv_error_clear(err);
    if (!p || !key) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "p and key must not be NULL");
    int i = find_numeric(key);
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "not a numeric problem key");
    const key_def *d = &keys[i];
    const char *why = !isfinite(value) ? "must be finite" : check_value(d->check, value);
    if (!why && d->kind == K_INT && value != floor(value)) why = "must be an integer";
    if (why)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s, got %.9g", why, value);
    void *field = str_at(p, d);
    size_t size = d->kind == K_INT ? sizeof(int) : d->kind == K_FIXED ? sizeof(hgv_bound) : sizeof(double);
    unsigned char saved[sizeof(hgv_bound)];
    memcpy(saved, field, size);
    if (d->kind == K_INT) {
        int n = (int)value; /* within its check (2 .. 100000 or 1 .. 100): checked above */
        memcpy(field, &n, sizeof n);
    } else if (d->kind == K_FIXED) {
        hgv_bound b = {value, value};
        memcpy(field, &b, sizeof b);
    } else {
        memcpy(field, &value, sizeof value);
    }
    hgv_status st = check_values(p, NULL, err);
    if (st) {
        memcpy(field, saved, size); /* leave p as it was: still a valid problem */
        if (err) {
            snprintf(err->func, sizeof err->func, "%s", __func__);
            snprintf(err->key, sizeof err->key, "%s", key); /* the key the caller set */
        }
    }
    return st;
}

hgv_status hgv_problem_get_number(const hgv_problem *p, const char *key, double *si, hgv_error *err)
{
    hgv_error_clear(err);
    if (!p || !key || !si)
        return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "p, key and si must not be NULL");
    *si = NAN;
    int i = find_numeric(key);
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "not a numeric problem key");
    const key_def *d = &keys[i];
    const void *field = (const char *)p + d->off;
    if (d->kind == K_INT) {
        int n;
        memcpy(&n, field, sizeof n);
        *si = n;
    } else if (d->kind == K_FIXED) {
        hgv_bound b;
        memcpy(&b, field, sizeof b);
        *si = b.lo == b.hi ? b.lo : NAN; /* KEY = v is lo = hi = v */
    } else {
        *si = num_get(p, d);
    }
    return HGV_OK;
}

/* Added for studies (sweep --vary values with units): a value as the file
 * would give it, with the key's own dimension. */
hgv_status hgv_problem_parse_number(const hgv_problem *p, const char *key, const char *text, double *si,
                                    hgv_error *err)
{
    hgv_error_clear(err);
    int i = p && key && text && si ? find_numeric(key) : -1;
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p ? p->file : "", 0, key ? key : "",
                                "not a numeric problem key");
    char msg[200];
    int dim = keys[i].dim == DIM_LIFT ? lift_dim(p) : keys[i].dim;
    if (hgv_units_parse(text, (hgv_dim)dim, si, msg, sizeof msg))
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s", msg);
    return HGV_OK;
}

const char *hgv_problem_key_unit(const hgv_problem *p, const char *key)
{
    int i = p && key ? find_numeric(key) : -1;
    if (i < 0) return NULL;
    return hgv_units_si((hgv_dim)(keys[i].dim == DIM_LIFT ? lift_dim(p) : keys[i].dim));
}

/* ---- names --------------------------------------------------------------- */
static const char *word_of(const enum_word *w, int value)
{
    for (; w->word; w++)
        if (w->value == value) return w->word;
    return "unknown";
}

const char *hgv_objective_name(hgv_objective o)
{
    return word_of(objective_words, (int)o);
}
const char *hgv_method_name(hgv_method m)
{
    return word_of(method_words, (int)m);
}
