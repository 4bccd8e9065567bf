/* Numbers with units in problem files, converted to SI. */
#include "problem/units.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Exact definitions (NIST SP 811): international foot and pound, standard
 * gravity, International Table BTU. */
#define FT 0.3048          /* m */
#define LB 0.45359237      /* kg (pound-mass) */
#define LBF (LB * 9.80665) /* N (pound-force = lb g0) */
#define SLUG (LBF / FT)    /* kg (1 lbf s^2 / ft) = 14.5939029... */
#define BTU 1055.05585262  /* J */

typedef struct {
    const char *name;
    hgv_dim dim;
    double si; /* value of one unit in SI */
} unit_def;

// clang-format off
static const unit_def units[] = {
    {"m", HGV_DIM_LENGTH, 1.0},
    {"km", HGV_DIM_LENGTH, 1e3},
    {"ft", HGV_DIM_LENGTH, FT},
    {"rad", HGV_DIM_ANGLE, 1.0},
    {"deg", HGV_DIM_ANGLE, M_PI / 180.0},
    {"m/s", HGV_DIM_SPEED, 1.0},
    {"km/s", HGV_DIM_SPEED, 1e3},
    {"ft/s", HGV_DIM_SPEED, FT},
    {"kg", HGV_DIM_MASS, 1.0},
    {"lb", HGV_DIM_MASS, LB},
    {"m2", HGV_DIM_AREA, 1.0},
    {"ft2", HGV_DIM_AREA, FT * FT},                       /* 0.09290304 m^2 */
    {"kg/m3", HGV_DIM_DENSITY, 1.0},
    {"slug/ft3", HGV_DIM_DENSITY, SLUG / (FT * FT * FT)}, /* 515.378818... kg/m^3 */
    {"W/m2", HGV_DIM_HEAT_FLUX, 1.0},
    {"kW/m2", HGV_DIM_HEAT_FLUX, 1e3},
    {"MW/m2", HGV_DIM_HEAT_FLUX, 1e6},
    {"BTU/ft2/s", HGV_DIM_HEAT_FLUX, BTU / (FT * FT)},    /* 11356.5266... W/m^2 */
    {"Pa", HGV_DIM_PRESSURE, 1.0},
    {"kPa", HGV_DIM_PRESSURE, 1e3},
    {"MPa", HGV_DIM_PRESSURE, 1e6},
    {"psf", HGV_DIM_PRESSURE, LBF / (FT * FT)},           /* 47.880258... Pa */
    {"g", HGV_DIM_LOAD, 1.0},                             /* load factor in g0 */
    {"s", HGV_DIM_TIME, 1.0},
    {"min", HGV_DIM_TIME, 60.0},
    {"m3/s2", HGV_DIM_MU, 1.0},
    {"ft3/s2", HGV_DIM_MU, FT * FT * FT},
    {"m/s2", HGV_DIM_ACCEL, 1.0},
    {"ft/s2", HGV_DIM_ACCEL, FT},
    {"rad/s", HGV_DIM_RATE, 1.0},
    {"deg/s", HGV_DIM_RATE, M_PI / 180.0},
    {"1/s", HGV_DIM_PER_TIME, 1.0},
};
#define NUNITS (sizeof units / sizeof units[0])

static const char *const dim_names[] = {
    "a dimensionless number", "a length", "an angle", "a speed", "a mass",
    "an area", "a density", "a heat flux", "a pressure", "a load factor",
    "a time", "a gravitational parameter", "an acceleration", "an angular rate",
    "a rate per second",
};

static const char *const dim_lists[] = {
    "no unit", "m, km, ft", "rad, deg", "m/s, km/s, ft/s", "kg, lb",
    "m2, ft2", "kg/m3, slug/ft3", "W/m2, kW/m2, MW/m2, BTU/ft2/s", "Pa, kPa, MPa, psf",
    "g or no unit", "s, min", "m3/s2, ft3/s2", "m/s2, ft/s2", "rad/s, deg/s", "1/s",
};

static const char *const dim_si[] = {
    "", "m", "rad", "m/s", "kg", "m2", "kg/m3", "W/m2", "Pa", "g", "s", "m3/s2", "m/s2", "rad/s", "1/s",
};

/* The unit shown in the example of a "needs a unit" message: SI, but degrees for angles. */
static const char *const example_unit[] = {
    "", "m", "deg", "m/s", "kg", "m2", "kg/m3", "W/m2", "Pa", "g", "s", "m3/s2", "m/s2", "deg/s", "1/s",
};

// clang-format on
/* Every dimension has its name, units, SI unit and example unit. */
#define PER_DIM(a) (sizeof a / sizeof a[0] == HGV_DIM_COUNT)
_Static_assert(PER_DIM(dim_names) && PER_DIM(dim_lists) && PER_DIM(dim_si) && PER_DIM(example_unit),
               "one entry per hgv_dim");

const char *hgv_units_dim_name(hgv_dim dim)
{
    return dim_names[dim];
}
const char *hgv_units_list(hgv_dim dim)
{
    return dim_lists[dim];
}
const char *hgv_units_si(hgv_dim dim)
{
    return dim_si[dim];
}

/* The unit spelt name[0..n), or NULL. */
static const unit_def *find_unit(const char *name, size_t n)
{
    for (size_t i = 0; i < NUNITS; i++)
        if (strlen(units[i].name) == n && !strncmp(units[i].name, name, n)) return &units[i];
    return NULL;
}

/* Normal doubles, and zero: magnitude 0 or DBL_MIN .. DBL_MAX. */
#define RANGE_TEXT "2.2250738585072014e-308 .. 1.7976931348623157e308"

/* 1 when v is finite and, unless zero, a normal double (not subnormal). */
static int in_range(double v)
{
    return isfinite(v) && (v == 0.0 || isnormal(v));
}

/* A decimal literal: only digits, signs, '.', 'e'/'E' (keeps out hex
 * floats, "inf" and "nan", which strtod would take), wholly consumed by
 * strtod: 0, or -1 when malformed. Within the range of normal doubles: -2
 * on overflow to inf, and on underflow (1e-400 would silently read as 0,
 * 1e-310 as a subnormal with fewer significant digits). -0 reads as 0. */
static int parse_decimal(const char *s, size_t n, double *v)
{
    char buf[64];
    if (n == 0 || n >= sizeof buf) return -1;
    for (size_t i = 0; i < n; i++)
        if (!isdigit((unsigned char)s[i]) && !strchr("+-.eE", s[i])) return -1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end;
    errno = 0;
    double x = strtod(buf, &end);
    if (end != buf + n) return -1;
    if (errno == ERANGE || !in_range(x)) return -2;
    *v = x + 0.0; /* -0 + 0 = +0 in round-to-nearest */
    return 0;
}

int hgv_units_number(const char *text, double *v)
{
    return parse_decimal(text, strlen(text), v);
}

int hgv_units_integer(const char *text, long *v)
{
    const char *d = text + (*text == '+' || *text == '-');
    if (!*d) return -1;
    for (const char *c = d; *c; c++)
        if (!isdigit((unsigned char)*c)) return -1;
    char *end;
    errno = 0;
    long x = strtol(text, &end, 10);
    if (*end) return -1;
    if (errno == ERANGE) return -2;
    *v = x;
    return 0;
}

static int fail(char *msg, size_t size, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int fail(char *msg, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, size, fmt, ap);
    va_end(ap);
    return -1;
}

int hgv_units_parse(const char *text, hgv_dim dim, double *si, char *msg, size_t size)
{
    const char *want = dim_names[dim], *list = dim_lists[dim];
    while (isspace((unsigned char)*text))
        text++;
    if (!*text) return fail(msg, size, "expected %s (%s), got an empty value", want, list);
    size_t n = strcspn(text, " \t");
    double v;
    int rc = parse_decimal(text, n, &v);
    if (rc == -2)
        return fail(msg, size, "'%.*s' is outside the range of a double: magnitude 0 or " RANGE_TEXT, (int)n,
                    text);
    if (rc)
        return dim == HGV_DIM_NONE
                   ? fail(msg, size, "expected a finite decimal number (no unit), got '%s'", text)
                   : fail(
                         msg, size,
                         "expected %s: a finite decimal number, optionally a blank and a unit (%s); got '%s'",
                         want, list, text);
    const char *unit = text + n;
    while (isspace((unsigned char)*unit))
        unit++;
    if (!*unit) { /* bare: only for pure numbers and load factors (multiples of g0) */
        if (dim != HGV_DIM_NONE && dim != HGV_DIM_LOAD)
            return fail(msg, size, "'%.*s' needs a unit: expected %s, a blank and one of %s (e.g. '%.*s %s')",
                        (int)n, text, want, list, (int)n, text, example_unit[dim]);
        *si = v;
        return 0;
    }
    int len = (int)strlen(unit);
    while (len && isspace((unsigned char)unit[len - 1]))
        len--;
    const unit_def *u = find_unit(unit, (size_t)len);
    if (!u) return fail(msg, size, "unknown unit '%.*s'; expected %s (%s)", len, unit, want, list);
    if (u->dim != dim)
        return fail(msg, size, "expected %s (%s), got '%.*s', which is %s", want, list, len, unit,
                    dim_names[u->dim]);
    double x = v * u->si;
    if (!in_range(x)) /* 1e308 km overflows, 1e-308 ft underflows */
        return fail(msg, size, "'%.*s %.*s' is %.17g %s in SI units: outside the range of a double (%s)",
                    (int)n, text, len, unit, x, dim_si[dim], "magnitude 0 or " RANGE_TEXT);
    *si = x;
    return 0;
}
