/* Sensitivity parameters by problem key (sensitivity_impl.h): which keys
 * are model parameters, their values in a problem, how a new value is set,
 * and the transcription rebuilt for a perturbed problem with the base
 * transcription's scales. */
#include "base/alloc.h"
#include "entry/sensitivity_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef enum { NEED_ANY, NEED_POLAR, NEED_LD, NEED_EXPONENTIAL, NEED_SUTTON_GRAVES } need_kind;

/* The keys that are sensitivity parameters. Their values are read and set
 * through problem.c's key table (hgv_problem_get_number / _set_number):
 * this list names the keys, the unit shown in reports and when a key
 * applies. */
typedef struct {
    const char *key;
    const char *unit;
    int limit; /* HGV_P_* or -1 */
    need_kind need;
} key_def;

static const key_def key_table[] = {
    {"vehicle.cd0", "1", -1, NEED_POLAR},
    {"vehicle.k", "1", -1, NEED_POLAR},
    {"vehicle.lift_to_drag", "1", -1, NEED_LD},
    {"vehicle.mass", "kg", -1, NEED_ANY},
    {"vehicle.area", "m2", -1, NEED_ANY},
    {"vehicle.nose_radius", "m", -1, NEED_ANY},
    {"heating.k", "kg^0.5/m", -1, NEED_SUTTON_GRAVES},
    {"atmosphere.scale_height", "m", -1, NEED_EXPONENTIAL},
    {"atmosphere.density", "kg/m3", -1, NEED_EXPONENTIAL},
    {"limits.heat_flux", "W/m2", HGV_P_HEAT, NEED_ANY},
    {"limits.dynamic_pressure", "Pa", HGV_P_QBAR, NEED_ANY},
    {"limits.load_factor", "g", HGV_P_LOAD, NEED_ANY},
    {"initial.altitude", "m", -1, NEED_ANY},
    {"initial.velocity", "m/s", -1, NEED_ANY},
    {"initial.flight_path_angle", "rad", -1, NEED_ANY},
    {"final.altitude", "m", -1, NEED_ANY}, /* only a fixed final value (NAN otherwise) */
    {"final.velocity", "m/s", -1, NEED_ANY},
};
#define NKEYS ((int)(sizeof key_table / sizeof key_table[0]))

const char *const *hgv_sens_param_keys(void)
{
    static const char *names[NKEYS + 1];
    for (int i = 0; i < NKEYS; i++)
        names[i] = key_table[i].key; /* same strings every call */
    names[NKEYS] = NULL;
    return names;
}

static const key_def *lookup(const char *key)
{
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(key_table[i].key, key)) return &key_table[i];
    return NULL;
}

/* NULL when the key applies to p, else why not. vehicle.lift_to_drag
 * applies to the constant-L/D model and (derived) to the polar. */
static const char *not_applicable(const hgv_problem *p, need_kind n)
{
    hgv_aero_kind a = p->model.vehicle.aero.kind;
    switch (n) {
    case NEED_ANY:
        return NULL;
    case NEED_POLAR:
        return a == HGV_AERO_POLAR ? NULL : "applies only to aero = polar";
    case NEED_LD:
        return a == HGV_AERO_CONSTANT_LD || a == HGV_AERO_POLAR ? NULL : "applies only to aero = constant-ld or polar";
    case NEED_EXPONENTIAL:
        return p->model.atmosphere.kind == HGV_ATMOSPHERE_EXPONENTIAL
                   ? NULL
                   : "applies only to the exponential atmosphere";
    case NEED_SUTTON_GRAVES:
        return p->model.vehicle.heating.kind == HGV_HEATING_SUTTON_GRAVES
                   ? NULL
                   : "applies only to Sutton-Graves heating";
    }
    return "is not a parameter";
}

/* The key's value in p (problem.c's table); NAN when not a number. */
static double read_value(const hgv_problem *p, const key_def *k)
{
    double v;
    return hgv_problem_get_number(p, k->key, &v, NULL) == HGV_OK ? v : NAN;
}

/* The polar's (L/D)max = 1 / (2 sqrt(C_D0 K)), varied through C_D0 and K. */
static void polar_lift_to_drag(const hgv_problem *p, hgv_sens_pdef *d)
{
    const hgv_aero *a = &p->model.vehicle.aero;
    d->nkeys = 2;
    d->keys[0] = "vehicle.cd0", d->keys[1] = "vehicle.k";
    d->base[0] = a->cd0, d->base[1] = a->k;
    d->expo[0] = d->expo[1] = -1.0; /* C_D scaled by (L/D)_0 / (L/D) */
    d->value = hgv_aero_lift_to_drag_max(a);
}

hgv_status hgv_sens_pdef_find(const hgv_problem *p, const char *key, hgv_sens_pdef *d, hgv_error *err)
{
    static const char *f = "hgv_entry_sensitivity";
    const key_def *k = key ? lookup(key) : NULL;
    if (!k)
        return hgv_error_set_at(err, HGV_ERR_INPUT, f, p->file, 0, key ? key : "",
                                "not a sensitivity parameter");
    const char *why = not_applicable(p, k->need);
    if (why) return hgv_error_set_at(err, HGV_ERR_INPUT, f, p->file, 0, key, "%s", why);
    memset(d, 0, sizeof *d);
    snprintf(d->key, sizeof d->key, "%s", key);
    d->unit = k->unit;
    d->limit = k->limit;
    if (!strcmp(key, "vehicle.lift_to_drag") && p->model.vehicle.aero.kind == HGV_AERO_POLAR) {
        polar_lift_to_drag(p, d);
    } else {
        d->nkeys = 1;
        d->keys[0] = k->key;
        d->value = d->base[0] = read_value(p, k);
        d->expo[0] = 1.0;
    }
    if (!isfinite(d->value))
        return hgv_error_set_at(
            err, HGV_ERR_INPUT, f, p->file, 0, key,
            "is not set in this problem (no such limit, or a final value that is not fixed)");
    if (d->value == 0.0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, f, p->file, 0, key,
                                "is 0: a relative step cannot be taken");
    return HGV_OK;
}

hgv_status hgv_sens_pdef_apply(const hgv_problem *base, const hgv_sens_pdef *d, double value,
                               hgv_problem *out, hgv_error *err)
{
    if (out != base) *out = *base;
    hgv_status st = HGV_OK;
    for (int i = 0; i < d->nkeys && !st; i++) /* key_i = base_i (p / p0)^expo_i */
        st = hgv_problem_set_number(out, d->keys[i], d->base[i] * pow(value / d->value, d->expo[i]), err);
    return st;
}

double hgv_sens_natural_sign(hgv_objective o)
{
    return (o == HGV_OBJ_MIN_HEAT_LOAD || o == HGV_OBJ_MIN_TIME) ? 1.0 : -1.0;
}

int hgv_sens_default_params(const hgv_problem *p, const char **keys, int max)
{
    const char *cand[] = {"vehicle.cd0",        "vehicle.k",           "vehicle.lift_to_drag",
                          "vehicle.mass",       "vehicle.nose_radius", "atmosphere.scale_height",
                          "atmosphere.density", "limits.heat_flux",    "limits.dynamic_pressure",
                          "limits.load_factor"};
    int n = 0;
    for (size_t i = 0; i < sizeof cand / sizeof cand[0] && n < max; i++) {
        hgv_sens_pdef d;
        if (hgv_sens_pdef_find(p, cand[i], &d, NULL) == HGV_OK) keys[n++] = cand[i];
    }
    return n;
}

/* ---- rebuilt transcriptions ---------------------------------------------------- */

static void copy_scales(hgv_ocp *dst, const hgv_ocp *src)
{
    memcpy(dst->x_scale, src->x_scale, sizeof dst->x_scale);
    memcpy(dst->u_scale, src->u_scale, sizeof dst->u_scale);
    memcpy(dst->path_scale, src->path_scale, sizeof dst->path_scale);
    memcpy(dst->end_scale, src->end_scale, sizeof dst->end_scale);
    dst->t_scale = src->t_scale;
    dst->obj_scale = src->obj_scale;
}

/* The mesh breakpoints of a solution, its nodes, into mesh[r->intervals
 * + 1], and its intervals' Radau degrees into deg[r->intervals]. */
static void mesh_of(const hgv_colloc_result *r, double *mesh, int *deg)
{
    for (int k = 0; k <= r->intervals; k++)
        mesh[k] = r->tau[hgv_colloc_result_point(r, k)];
    for (int k = 0; k < r->intervals; k++)
        deg[k] = hgv_colloc_result_degree(r, k);
}

hgv_status hgv_sens_build_create(const hgv_problem *p, hgv_entry_scaling scaling, const hgv_ocp *scales,
                                 const hgv_colloc_result *like, hgv_sens_build **out, hgv_error *err)
{
    *out = NULL;
    hgv_sens_build *b = hgv_calloc(1, sizeof *b);
    double *mesh = hgv_malloc(sizeof(double) * (size_t)(like->intervals + 1));
    int *deg = hgv_malloc(sizeof(int) * (size_t)like->intervals);
    if (!b || !mesh || !deg) {
        hgv_free(b), hgv_free(mesh), hgv_free(deg);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_entry_sensitivity", "no memory");
    }
    mesh_of(like, mesh, deg);
    hgv_status st = hgv_entry_setup(p, scaling, &b->e, &b->ocp, err);
    if (!st && scales) {
        if (scales->npath != b->ocp.npath || scales->nend != b->ocp.nend)
            st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_entry_sensitivity",
                               "the perturbed problem has other path constraints than the base problem");
        else
            copy_scales(&b->ocp, scales);
    }
    const double *meshes[1] = {mesh};
    const int *degrees[1] = {deg};
    if (!st) st = hgv_colloc_create_degrees(1, &b->ocp, like->method, &like->intervals, meshes, degrees, &b->c, err);
    hgv_free(mesh);
    hgv_free(deg);
    if (st) hgv_sens_build_free(&b);
    *out = b;
    return st;
}

void hgv_sens_build_free(hgv_sens_build **b)
{
    if (!b || !*b) return;
    hgv_colloc_free(&(*b)->c);
    hgv_free(*b);
    *b = NULL;
}
