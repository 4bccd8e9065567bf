/* US Standard Atmosphere 1976 (private to the atmosphere module). */
#ifndef HGV_USSA76_H
#define HGV_USSA76_H

#include "hgvopt/jet.h"

/* Temperature [K] and density [kg/m^3] at geometric altitude h [m]. Up to
 * 86 km: the standard's seven layers, linear in geopotential altitude,
 * hydrostatic pressure, ideal gas with M0. Above 86 km: log-linear
 * interpolation of the standard's tabulated density (and linear
 * interpolation of its kinetic temperature) up to 1000 km, exponential
 * continuation beyond. Below 0 m the first layer is continued. */
void hgv_ussa76_eval(hgv_jet h, hgv_jet *temperature, hgv_jet *pressure, hgv_jet *density);

/* Base of the tabulated upper atmosphere [m] (geometric altitude). */
#define HGV_USSA76_UPPER_BASE 86000.0
/* Row {Z_b [m], T_b [K], L_b [K/m], p_b [Pa]} of the layer containing
 * geopotential altitude z [m] (the first layer below 0, the last above). */
const double *hgv_ussa76_layer(double z);
/* Row {h [m], rho [kg/m^3], T [K]} of the upper-table segment containing
 * geometric altitude h [m]; the segment's other end is the next row (the
 * pointer + 3). The last segment is continued beyond the table. */
const double *hgv_ussa76_upper_row(double h);

/* The layer rows the model uses (as hgv_ussa76_layer; at the last base,
 * 84.852 km geopotential = 86 km geometric, the table takes over) and the upper-table rows
 * (as hgv_ussa76_upper_row), row-major; their number in *n. */
const double *hgv_ussa76_layers(int *n);
const double *hgv_ussa76_upper_rows(int *n);

#endif
