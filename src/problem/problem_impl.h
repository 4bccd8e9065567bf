/* Private to the problem-file layer: the key table (problem.c) that
 * drives the reader (problem_read.c), the cross-checks (problem_check.c)
 * and get/set by key (problem_access.c). */
#ifndef HGV_PROBLEM_IMPL_H
#define HGV_PROBLEM_IMPL_H

#include "hgvopt/problem.h"
#include "problem/units.h"

#include <stddef.h>

#define DEG (M_PI / 180.0)
#define KEYBUF 200 /* "case.NAME.key", "zone.NAME.key" */
/* A section of its own per NAME ([case NAME], [zone NAME]): its keys are not the problem's. */
#define SEC_NAMED(s) ((s) == SEC_CASE || (s) == SEC_ZONE)
#define HGV_PROBLEM_MAX_KEYS 256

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
    SEC_ZONE,
    SEC_COUNT
};
extern const char *const hgv_problem_sec_names[SEC_COUNT];
/* Sections a problem must have. */
int hgv_problem_sec_required(int sec);

/* ---- enumerated words (the first of each list is its default) ------------ */
typedef struct {
    const char *word;
    int value;
} enum_word;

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
    C_LATITUDE, /* |v| <= 90 deg */
    C_INTERVALS, /* 2 .. 100000 */
    C_PASSES,    /* 1 .. 100 (HGV_MESH_MAX_PASSES) */
    C_COARSE,    /* 0, or 2 .. 100000 */
    C_DEGREE     /* 0, or 1 .. HGV_RADAU_MAX_DEGREE */
} key_check;

#define DIM_LIFT HGV_DIM_COUNT /* C_L (no unit), or an angle of attack for aero = shuttle */
#define DIM_LIFT_RATE (HGV_DIM_COUNT + 1) /* its rate: 1/s, or an angular rate */
#define MAX_INTERVALS 100000

typedef struct {
    int sec;
    const char *key;
    key_kind kind;
    int dim; /* hgv_dim, DIM_LIFT or DIM_LIFT_RATE (known once aero is: hgv_problem_key_dim) */
    key_check check;
    size_t off;             /* into hgv_problem (hgv_case for SEC_CASE, hgv_zone for SEC_ZONE) */
    size_t size;            /* K_STR: buffer size */
    int required;           /* must be present (when its section is, or always for required sections) */
    double def;             /* K_NUM / K_INT default (NAN: none / decided later) */
    const enum_word *words; /* K_ENUM */
    const char *sdef;       /* K_STR / K_LAW default; for K_LAW also an accepted non-law word */
} key_def;

extern const key_def hgv_problem_keys[];
extern const int hgv_problem_nkeys;

static inline double *num_at(void *base, const key_def *d)
{
    return (double *)(void *)((char *)base + d->off);
}
static inline double num_get(const void *base, const key_def *d)
{
    return *(const double *)(const void *)((const char *)base + d->off);
}
static inline char *str_at(void *base, const key_def *d)
{
    return (char *)base + d->off;
}

/* Index of key in section sec, or -1. */
int hgv_problem_key_find(int sec, const char *key);
/* Index of section name, or -1. */
int hgv_problem_sec_find(const char *name);
/* "mass, area, ..." for a section; "polar, constant-ld, ..." for words. */
void hgv_problem_keys_list(int sec, char *buf, size_t size);
void hgv_problem_words_list(const enum_word *w, char *buf, size_t size);
/* Copy with a length check: 0, or -1 when src does not fit. */
int hgv_problem_copy_fit(char *dst, size_t size, const char *src);
/* Key d's default into base (hgv_problem, or hgv_case for SEC_CASE). */
void hgv_problem_key_default(void *base, const key_def *d);
/* Every default of the table into a zeroed p. */
void hgv_problem_defaults(hgv_problem *p);
/* The requirement of check c that v violates, or NULL. */
const char *hgv_problem_value_check(key_check c, double v);
/* Dimension of the lift-control keys for p's aero model. */
int hgv_problem_lift_dim(const hgv_problem *p);
/* The hgv_dim of a key's dim field for problem p (DIM_LIFT and
 * DIM_LIFT_RATE resolved by its aero model). */
int hgv_problem_key_dim(const hgv_problem *p, int dim);

/* ---- cross-checks (problem_check.c) --------------------------------------- */
/* HGV_ERR_INPUT naming key i, at its line from lines (NULL: no line). */
hgv_status hgv_problem_cross_at(const hgv_problem *p, hgv_error *err, const int *lines, int i, const char *fmt,
                                ...)
#ifdef __GNUC__
    __attribute__((format(printf, 5, 6)))
#endif
    ;
/* "30000 m", "-90 deg", "0.6": a value of key d for messages. */
const char *hgv_problem_show(const hgv_problem *p, const key_def *d, double v, char *buf, size_t size);
/* Cross-checks of values that need several keys (lines: each key's line,
 * or NULL after a set by key). */
hgv_status hgv_problem_check_values(const hgv_problem *p, const int *lines, hgv_error *err);

#endif
