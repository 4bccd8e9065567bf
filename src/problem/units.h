/* hgvopt (private) — numbers with units, as written in problem files:
 * "80 km", "-2 deg", "5 MW/m2", "203000 lb". Converts to SI / radians and
 * checks the unit's dimension against the one the key expects. */
#ifndef HGV_UNITS_H
#define HGV_UNITS_H

#include <stddef.h>

/* The physical dimension a key expects. HGV_DIM_NONE: a pure number that
 * takes no unit. HGV_DIM_LOAD: multiples of g0, with the unit "g" or bare. */
typedef enum {
    HGV_DIM_NONE,
    HGV_DIM_LENGTH,
    HGV_DIM_ANGLE,
    HGV_DIM_SPEED,
    HGV_DIM_MASS,
    HGV_DIM_AREA,
    HGV_DIM_DENSITY,
    HGV_DIM_HEAT_FLUX,
    HGV_DIM_PRESSURE,
    HGV_DIM_LOAD,
    HGV_DIM_TIME,
    HGV_DIM_MU,
    HGV_DIM_ACCEL,
    HGV_DIM_RATE, /* angular rate */
    HGV_DIM_PER_TIME, /* rate of a dimensionless number (C_L per second) */
    HGV_DIM_COUNT
} hgv_dim;

/* Parse "NUMBER" or "NUMBER UNIT" (one or more blanks between) expecting
 * dimension dim; on success *si holds the value in SI units (radians for
 * angles) and 0 is returned. A bare number (no unit) is accepted only for
 * HGV_DIM_NONE and HGV_DIM_LOAD; any other dimension needs its unit. On
 * failure returns -1 and writes a sentence saying what was expected into
 * msg[size] (e.g. "expected a length (m, km, ft), got the angle unit 'deg'").
 * NUMBER is a decimal floating-point literal (digits, sign, '.', exponent;
 * no hex, no inf or nan); it and the converted value must be 0 or normal
 * doubles (|v| in 2.2e-308 .. 1.8e308: no overflow to inf, no silent
 * underflow to 0 or to a subnormal). -0 reads as +0. */
int hgv_units_parse(const char *text, hgv_dim dim, double *si, char *msg, size_t size);

/* "a length", "an angle", ... for messages. */
const char *hgv_units_dim_name(hgv_dim dim);
/* SI unit of a dimension ("m", "rad", "" for HGV_DIM_NONE). */
const char *hgv_units_si(hgv_dim dim);
/* Accepted units of a dimension, comma-separated ("m, km, ft"). */
const char *hgv_units_list(hgv_dim dim);

/* Parse a decimal number filling the whole of text (no unit): 0, -1 when
 * malformed, -2 when outside the range of normal doubles (see above). */
int hgv_units_number(const char *text, double *v);

/* Parse a decimal integer filling the whole of text: an optional sign and
 * digits only (no blanks, no hex or octal prefix, no exponent): 0, -1 when
 * malformed, -2 when outside the range of a long. The command line reads
 * its numbers with these two functions, as the problem file does. */
int hgv_units_integer(const char *text, long *v);

#endif
