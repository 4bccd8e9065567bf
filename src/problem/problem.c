/* Problem files (problems/README.md): the one table of keys, which drives
 * the defaults, the reader (problem_read.c), the messages, the cross-checks
 * (problem_check.c) and get/set by key (problem_access.c); and the names
 * of the enumerated words. */
#include "problem/problem_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *const hgv_problem_sec_names[SEC_COUNT] = {
    "problem", "vehicle", "heating",  "planet", "atmosphere", "initial", "final",
    "bounds",  "limits",  "simulate", "case",   "solve",      "ipopt",  "zone",
};
/* Sections a problem must have. */
int hgv_problem_sec_required(int sec)
{
    return sec == SEC_PROBLEM || sec == SEC_VEHICLE || sec == SEC_INITIAL;
}

/* ---- enumerated words ---------------------------------------------------- */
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
static const enum_word pass_words[] = {
    {"auto", HGV_PASS_AUTO}, {"left", HGV_PASS_LEFT}, {"right", HGV_PASS_RIGHT}, {0, 0}};
static const enum_word method_words[] = {{"hermite-simpson", HGV_METHOD_HERMITE_SIMPSON},
                                         {"hermite-simpson-mean", HGV_METHOD_HERMITE_SIMPSON_MEAN},
                                         {"trapezoidal", HGV_METHOD_TRAPEZOIDAL},
#define RADAU(d) {"radau-" #d, HGV_METHOD_RADAU + d}
                                         RADAU(1), RADAU(2), RADAU(3), RADAU(4), RADAU(5), RADAU(6),
                                         RADAU(7), RADAU(8), RADAU(9), RADAU(10), RADAU(11), RADAU(12),
#undef RADAU
                                         {"radau", HGV_METHOD_RADAU + 4}, /* GPOPS-II's first degree */
                                         {0, 0}};
_Static_assert(HGV_RADAU_MAX_DEGREE == 12, "one method word per Radau degree");

/* Enum fields are written through an int: they must have its size. */
_Static_assert(sizeof(hgv_aero_kind) == sizeof(int) && sizeof(hgv_heating_kind) == sizeof(int) &&
                   sizeof(hgv_gravity_kind) == sizeof(int) && sizeof(hgv_atmosphere_kind) == sizeof(int) &&
                   sizeof(hgv_sim_model) == sizeof(int) && sizeof(hgv_objective) == sizeof(int) &&
                   sizeof(hgv_method) == sizeof(int) && sizeof(hgv_zone_pass) == sizeof(int),
               "enum fields are stored as int");

/* ---- the key table ------------------------------------------------------- */
// clang-format off
#define P(m) offsetof(hgv_problem, m)
#define C(m) offsetof(hgv_case, m)
#define Z(m) offsetof(hgv_zone, m)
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

const key_def hgv_problem_keys[] = {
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
    NUM(SEC_VEHICLE, "lift_rate_max", DIM_LIFT_RATE, C_POS, lift_rate_max, INFINITY),
    NUM(SEC_VEHICLE, "bank_rate_max", HGV_DIM_RATE, C_POS, bank_rate_max, INFINITY),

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
    NUM(SEC_INITIAL, "lift", DIM_LIFT, C_ANY, u0[HGV_U_LIFT], NAN),
    NUM(SEC_INITIAL, "bank", HGV_DIM_ANGLE, C_ANY, u0[HGV_U_BANK], NAN),

    STATES(FINAL),
    STATES(BOUND),

    NUM(SEC_LIMITS, "heat_flux", HGV_DIM_HEAT_FLUX, C_POS, limit[HGV_P_HEAT], INFINITY),
    NUM(SEC_LIMITS, "dynamic_pressure", HGV_DIM_PRESSURE, C_POS, limit[HGV_P_QBAR], INFINITY),
    NUM(SEC_LIMITS, "load_factor", HGV_DIM_LOAD, C_POS, limit[HGV_P_LOAD], INFINITY),
    NUM(SEC_LIMITS, "equilibrium_glide", HGV_DIM_NONE, C_POS, equilibrium_glide, INFINITY),
    NUM(SEC_LIMITS, "equilibrium_glide_altitude", HGV_DIM_LENGTH, C_ANY, equilibrium_altitude, 60e3),

    ENUM(SEC_SIMULATE, "model", sim_model, sim_words, 0),
    NUM(SEC_SIMULATE, "step", HGV_DIM_TIME, C_POS, sim_step, 0.5),
    NUM(SEC_SIMULATE, "max_time", HGV_DIM_TIME, C_POS, sim_max_time, 1800.0),
    NUM(SEC_SIMULATE, "min_altitude", HGV_DIM_LENGTH, C_ANY, sim_min_altitude, 0.0),
    NUM(SEC_SIMULATE, "min_velocity", HGV_DIM_SPEED, C_NONNEG, sim_min_velocity, 500.0),

    {SEC_CASE, "law", K_LAW, HGV_DIM_NONE, C_ANY, C(law), 0, 1, NAN, NULL, NULL},
    {SEC_CASE, "lift_to_drag", K_NUM, HGV_DIM_NONE, C_POS, C(lift_to_drag), 0, 0, NAN, NULL, NULL},
    {SEC_CASE, "nose_radius", K_NUM, HGV_DIM_LENGTH, C_POS, C(nose_radius), 0, 0, NAN, NULL, NULL},
    {SEC_CASE, "scale_height", K_NUM, HGV_DIM_LENGTH, C_POS, C(scale_height), 0, 0, NAN, NULL, NULL},

    {SEC_ZONE, "latitude", K_NUM, HGV_DIM_ANGLE, C_LATITUDE, Z(latitude), 0, 1, NAN, NULL, NULL},
    {SEC_ZONE, "longitude", K_NUM, HGV_DIM_ANGLE, C_ANY, Z(longitude), 0, 1, NAN, NULL, NULL},
    {SEC_ZONE, "radius", K_NUM, HGV_DIM_LENGTH, C_POS, Z(radius), 0, 1, NAN, NULL, NULL},
    {SEC_ZONE, "ceiling", K_NUM, HGV_DIM_LENGTH, C_ANY, Z(ceiling), 0, 0, INFINITY, NULL, NULL},
    {SEC_ZONE, "margin", K_NUM, HGV_DIM_LENGTH, C_NONNEG, Z(margin), 0, 0, 0.0, NULL, NULL},
    {SEC_ZONE, "pass", K_ENUM, HGV_DIM_NONE, C_ANY, Z(pass), 0, 0, NAN, pass_words, NULL},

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
    {SEC_SOLVE, "mesh_max_degree", K_INT, HGV_DIM_NONE, C_DEGREE, P(mesh_max_degree), 0, 0, 0, NULL, NULL},
    {SEC_SOLVE, "coarse_intervals", K_INT, HGV_DIM_NONE, C_COARSE, P(coarse_intervals), 0, 0, 25, NULL, NULL},
    NUM(SEC_SOLVE, "control_rate_weight", HGV_DIM_NONE, C_NONNEG, control_rate_weight, 0.0),
};
// clang-format on
#define NKEYS ((int)(sizeof hgv_problem_keys / sizeof hgv_problem_keys[0]))
_Static_assert(NKEYS <= HGV_PROBLEM_MAX_KEYS, "raise HGV_PROBLEM_MAX_KEYS");
const int hgv_problem_nkeys = NKEYS;

int hgv_problem_key_find(int sec, const char *key)
{
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (hgv_problem_keys[i].sec == sec && !strcmp(hgv_problem_keys[i].key, key)) return i;
    return -1;
}

int hgv_problem_sec_find(const char *name)
{
    for (int s = 0; s < SEC_COUNT; s++)
        if (!strcmp(hgv_problem_sec_names[s], name)) return s;
    return -1;
}

/* "mass, area, ..." for a section, or the words of an enum. */
void hgv_problem_keys_list(int sec, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < hgv_problem_nkeys && n < size; i++)
        if (hgv_problem_keys[i].sec == sec) n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", hgv_problem_keys[i].key);
}

void hgv_problem_words_list(const enum_word *w, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (; w->word && n < size; w++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", w->word);
}

/* Copy with a length check: 0, or -1 when src does not fit. */
int hgv_problem_copy_fit(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size) return -1;
    memcpy(dst, src, n + 1);
    return 0;
}

/* ---- defaults ------------------------------------------------------------ */
void hgv_problem_key_default(void *base, const key_def *d)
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

void hgv_problem_defaults(hgv_problem *p)
{
    memset(p, 0, sizeof *p);
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (!SEC_NAMED(hgv_problem_keys[i].sec)) hgv_problem_key_default(p, &hgv_problem_keys[i]);
}

/* Value check of key d; returns the requirement violated, or NULL. */
const char *hgv_problem_value_check(key_check c, double v)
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
    case C_LATITUDE:
        return fabs(v) <= 90.0 * DEG ? NULL : "must lie between -90 deg and 90 deg";
    case C_INTERVALS:
        return v >= 2 && v <= MAX_INTERVALS ? NULL : "must be an integer from 2 to 100000";
    case C_PASSES:
        return v >= 1 && v <= 100 ? NULL : "must be an integer from 1 to 100";
    case C_COARSE:
        return v == 0 || (v >= 2 && v <= MAX_INTERVALS) ? NULL : "must be 0 (no coarse start) or an integer from 2 to 100000";
    case C_DEGREE:
        return v >= 0 && v <= HGV_RADAU_MAX_DEGREE ? NULL : "must be 0 (intervals only split) or an integer from 1 to 12";
    }
    return NULL;
}

int hgv_problem_lift_dim(const hgv_problem *p)
{
    return hgv_aero_control_is_alpha(&p->model.vehicle.aero) ? HGV_DIM_ANGLE : HGV_DIM_NONE;
}

int hgv_problem_key_dim(const hgv_problem *p, int dim)
{
    int alpha = hgv_problem_lift_dim(p) == HGV_DIM_ANGLE;
    if (dim == DIM_LIFT) return alpha ? HGV_DIM_ANGLE : HGV_DIM_NONE;
    if (dim == DIM_LIFT_RATE) return alpha ? HGV_DIM_RATE : HGV_DIM_PER_TIME;
    return dim;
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

int hgv_method_parse(const char *name, hgv_method *m)
{
    for (const enum_word *w = method_words; name && w->word; w++)
        if (!strcmp(w->word, name)) {
            *m = (hgv_method)w->value;
            return 1;
        }
    return 0;
}
