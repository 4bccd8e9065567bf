/* US Standard Atmosphere 1976, 0-86 km, with the tabulated upper atmosphere
 * above. Reference: NOAA/NASA/USAF, U.S. Standard Atmosphere 1976, Tables
 * 4 (layers) and the density/temperature tables of Part 4 above 86 km. */
#include "model/ussa76.h"
#include "model/model_eqs.h" /* the equations (jet instantiation) */

/* Geopotential base altitude [m], base temperature [K], lapse rate [K/m],
 * base pressure [Pa] of the seven layers. */
static const double layer[8][4] = {
    {0.0, 288.15, -0.0065, 101325.0},    {11000.0, 216.65, 0.0, 22632.06},
    {20000.0, 216.65, 0.001, 5474.889},  {32000.0, 228.65, 0.0028, 868.0187},
    {47000.0, 270.65, 0.0, 110.9063},    {51000.0, 270.65, -0.0028, 66.93887},
    {71000.0, 214.65, -0.002, 3.956420}, {84852.0, 186.946, 0.0, 0.3733836},
};

/* Geometric altitude [m], density [kg/m^3], kinetic temperature [K] above 86 km. */
static const double upper[][3] = {
    {HGV_USSA76_UPPER_BASE, 6.958e-6, 186.87},    {90000.0, 3.416e-6, 186.87},
    {100000.0, 5.604e-7, 195.08},   {110000.0, 9.708e-8, 240.00},
    {120000.0, 2.222e-8, 360.00},   {130000.0, 8.152e-9, 469.27},
    {150000.0, 2.076e-9, 634.39},   {200000.0, 2.541e-10, 854.56},
    {300000.0, 1.916e-11, 976.01},  {500000.0, 5.215e-13, 999.24},
    {1000000.0, 3.561e-15, 1000.0},
};
#define N_UPPER ((int)(sizeof upper / sizeof upper[0]))

const double *hgv_ussa76_layer(double z)
{
    int b = 0;
    while (b < 6 && z >= layer[b + 1][0]) b++;
    return layer[b];
}

const double *hgv_ussa76_upper_row(double h)
{
    int i = 0;
    while (i < N_UPPER - 2 && h >= upper[i + 1][0]) i++;
    return upper[i];
}

const double *hgv_ussa76_layers(int *n)
{
    *n = 7;
    return layer[0];
}

const double *hgv_ussa76_upper_rows(int *n)
{
    *n = N_UPPER;
    return upper[0];
}

void hgv_ussa76_eval(hgv_jet h, hgv_jet *t, hgv_jet *p, hgv_jet *rho)
{
    HGV_ARENA_OPEN(ar);
    hgv_jref tr, pr, rr;
    ussa76_eval_j(&h, &tr, &pr, &rr);
    hgv_arena_out_to(t, &ar, tr);
    hgv_arena_out_to(p, &ar, pr);
    hgv_arena_out_to(rho, &ar, rr);
    HGV_ARENA_CLOSE(ar);
}
