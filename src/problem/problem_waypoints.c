/* [waypoint NAME] and [phase NAME] sections of a problem file
 * (problems/README.md, "Waypoints and phases"). Their keys are parsed here,
 * not by the key table: a file may have several of each. */
#include "problem/problem_waypoints.h"
#include "problem/units.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)

int hgv_problem_nlegs(const hgv_problem *p)
{
    int n = p->nwaypoints + 1;
    return p->nphases > n ? p->nphases : n;
}

double hgv_problem_leg_limit(const hgv_problem *p, int k, int q)
{
    return k >= 0 && k < p->nphases && !isnan(p->phases[k].limit[q]) ? p->phases[k].limit[q] : p->limit[q];
}

static hgv_status bad(hgv_error *err, const char *file, int line, const char *key, const char *msg)
{
    return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_parse", file, line, key, "%s", msg);
}

static int name_ok(const char *name)
{
    if (!*name) return 0;
    for (; *name; name++)
        if (!isalnum((unsigned char)*name) && !strchr("._+-", *name)) return 0;
    return 1;
}

int hgv_problem_wp_header(hgv_problem *p, const char *text, int line, const char *file, int *kind,
                          hgv_status *st, hgv_error *err)
{
    int k;
    size_t n;
    if (!strncmp(text, "waypoint", 8) && (!text[8] || isspace((unsigned char)text[8])))
        k = WP_WAYPOINT, n = 8;
    else if (!strncmp(text, "phase", 5) && (!text[5] || isspace((unsigned char)text[5])))
        k = WP_PHASE, n = 5;
    else
        return 0;
    const char *word = k == WP_WAYPOINT ? "waypoint" : "phase";
    const char *name = text + n;
    while (isspace((unsigned char)*name))
        name++;
    char fk[2 * HGV_NAME_LEN], msg[200];
    snprintf(fk, sizeof fk, "%s.%.*s", word, HGV_NAME_LEN, name);
    *kind = k;
    *st = HGV_OK;
    if (!name_ok(name)) {
        snprintf(msg, sizeof msg, "a %s needs a name of letters, digits and . _ + - ([%s NAME])", word, word);
        *st = bad(err, file, line, fk, msg);
        return 1;
    }
    if (strlen(name) >= HGV_NAME_LEN) {
        snprintf(msg, sizeof msg, "%s name too long (at most %d characters)", word, HGV_NAME_LEN - 1);
        *st = bad(err, file, line, fk, msg);
        return 1;
    }
    int count = k == WP_WAYPOINT ? p->nwaypoints : p->nphases;
    for (int i = 0; i < count; i++) {
        const char *other = k == WP_WAYPOINT ? p->waypoints[i].name : p->phases[i].name;
        int oline = k == WP_WAYPOINT ? p->waypoints[i].line : p->phases[i].line;
        if (!strcmp(other, name)) {
            snprintf(msg, sizeof msg, "%s names must be unique: '%s' is also at line %d", word, name, oline);
            *st = bad(err, file, line, fk, msg);
            return 1;
        }
    }
    int most = k == WP_WAYPOINT ? HGV_MAX_WAYPOINTS : HGV_MAX_PHASES;
    if (count == most) {
        snprintf(msg, sizeof msg, "too many %ss (at most %d)", word, most);
        *st = bad(err, file, line, fk, msg);
        return 1;
    }
    if (k == WP_WAYPOINT) {
        hgv_waypoint *w = &p->waypoints[p->nwaypoints++];
        memset(w, 0, sizeof *w);
        snprintf(w->name, sizeof w->name, "%s", name);
        w->latitude = w->longitude = NAN;
        w->capture_radius = 1e3;
        w->altitude_min = -INFINITY;
        w->altitude_max = INFINITY;
        w->line = line;
    } else {
        hgv_phase *ph = &p->phases[p->nphases++];
        memset(ph, 0, sizeof *ph);
        snprintf(ph->name, sizeof ph->name, "%s", name);
        ph->duration_min = ph->duration_max = NAN;
        for (int q = 0; q < HGV_NP; q++)
            ph->limit[q] = NAN;
        ph->line = line;
    }
    return 1;
}

/* One key of either section: its dimension and where it goes. */
typedef struct {
    const char *key;
    hgv_dim dim;
    int none_ok; /* the word none: INFINITY */
} wp_key;

static const wp_key waypoint_keys[] = {{"latitude", HGV_DIM_ANGLE, 0},     {"longitude", HGV_DIM_ANGLE, 0},
                                       {"capture_radius", HGV_DIM_LENGTH, 0}, {"altitude_min", HGV_DIM_LENGTH, 0},
                                       {"altitude_max", HGV_DIM_LENGTH, 0}, {NULL, HGV_DIM_NONE, 0}};
static const wp_key phase_keys[] = {{"intervals", HGV_DIM_NONE, 0},       {"duration_min", HGV_DIM_TIME, 0},
                                    {"duration_max", HGV_DIM_TIME, 0},    {"heat_flux", HGV_DIM_HEAT_FLUX, 1},
                                    {"dynamic_pressure", HGV_DIM_PRESSURE, 1}, {"load_factor", HGV_DIM_LOAD, 1},
                                    {NULL, HGV_DIM_NONE, 0}};

/* Key i of waypoint / phase number n. */
static double *slot_of(hgv_problem *p, int kind, int n, int i)
{
    if (kind == WP_WAYPOINT) {
        hgv_waypoint *w = &p->waypoints[n];
        double *a[] = {&w->latitude, &w->longitude, &w->capture_radius, &w->altitude_min, &w->altitude_max};
        return a[i];
    }
    hgv_phase *ph = &p->phases[n];
    double *a[] = {NULL, &ph->duration_min, &ph->duration_max, &ph->limit[HGV_P_HEAT],
                   &ph->limit[HGV_P_QBAR], &ph->limit[HGV_P_LOAD]};
    return a[i];
}

static double *slot(hgv_problem *p, int kind, int i)
{
    return slot_of(p, kind, kind == WP_WAYPOINT ? p->nwaypoints - 1 : p->nphases - 1, i);
}

/* Why value v of key i does not do (NULL: it does). */
static const char *value_check(int kind, int i, double v)
{
    if (kind == WP_WAYPOINT && i == 0 && !(fabs(v) <= 90.0 * DEG)) return "must lie between -90 deg and 90 deg";
    if (kind == WP_WAYPOINT && i == 1 && !(fabs(v) <= 360.0 * DEG)) return "must lie between -360 deg and 360 deg";
    if (kind == WP_WAYPOINT && i == 2 && !(v > 0.0)) return "must be > 0";
    if (kind == WP_PHASE && (i == 1 || i == 2) && !(v >= 0.0)) return "must be >= 0";
    if (kind == WP_PHASE && i >= 3 && !(v > 0.0)) return "must be > 0 (or none)";
    return NULL;
}

int hgv_problem_wp_number(const hgv_problem *p, const char *key, hgv_wp_number *w)
{
    int k = !strncmp(key, "waypoint.", 9) ? WP_WAYPOINT : !strncmp(key, "phase.", 6) ? WP_PHASE : WP_NONE;
    if (!p || k == WP_NONE) return 0;
    const char *name = key + (k == WP_WAYPOINT ? 9 : 6), *last = strrchr(name, '.');
    if (!last) return 0;
    const wp_key *keys = k == WP_WAYPOINT ? waypoint_keys : phase_keys;
    int i = 0;
    for (; keys[i].key && strcmp(keys[i].key, last + 1); i++)
        ;
    if (!keys[i].key || (k == WP_PHASE && i == 0)) return 0; /* a phase's intervals: not a number key */
    int count = k == WP_WAYPOINT ? p->nwaypoints : p->nphases;
    for (int n = 0; n < count; n++) {
        const char *nm = k == WP_WAYPOINT ? p->waypoints[n].name : p->phases[n].name;
        if (strlen(nm) == (size_t)(last - name) && !strncmp(nm, name, (size_t)(last - name))) {
            *w = (hgv_wp_number){slot_of((hgv_problem *)p, k, n, i), keys[i].dim, k, i, n};
            return 1;
        }
    }
    return 0;
}

const char *hgv_problem_wp_number_check(const hgv_problem *p, const hgv_wp_number *w, double v)
{
    int k = w->kind, i = w->key;
    const char *why = !isfinite(v) && !(k == WP_PHASE && i >= 3) ? "must be finite" : value_check(k, i, v);
    if (why || k != WP_WAYPOINT) return why;
    const hgv_waypoint *wp = &p->waypoints[w->index];
    if ((i == 3 && v > wp->altitude_max) || (i == 4 && v < wp->altitude_min)) return "altitude_min must not exceed altitude_max";
    return NULL;
}

hgv_status hgv_problem_wp_key(hgv_problem *p, int kind, const char *key, const char *value, int line,
                              const char *file, hgv_error *err)
{
    const wp_key *keys = kind == WP_WAYPOINT ? waypoint_keys : phase_keys;
    const char *word = kind == WP_WAYPOINT ? "waypoint" : "phase";
    const char *sname = kind == WP_WAYPOINT ? p->waypoints[p->nwaypoints - 1].name : p->phases[p->nphases - 1].name;
    char fk[3 * HGV_NAME_LEN], msg[512], list[200];
    snprintf(fk, sizeof fk, "%s.%s.%s", word, sname, key);
    int i = 0;
    size_t n = 0;
    list[0] = '\0';
    for (; keys[i].key && strcmp(keys[i].key, key); i++)
        ;
    if (!keys[i].key) {
        for (int j = 0; keys[j].key; j++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "", keys[j].key);
        snprintf(msg, sizeof msg, "unknown key '%s' in [%s %s]; expected one of %s", key, word, sname, list);
        return bad(err, file, line, fk, msg);
    }
    if (!value[0]) return bad(err, file, line, fk, "empty value");
    if (kind == WP_PHASE && i == 0) { /* intervals */
        long v;
        if (hgv_units_integer(value, &v) || v < 1 || v > 100000) {
            snprintf(msg, sizeof msg, "expected an integer from 1 to 100000 (no unit), got '%s'", value);
            return bad(err, file, line, fk, msg);
        }
        p->phases[p->nphases - 1].intervals = (int)v;
        return HGV_OK;
    }
    double *d = slot(p, kind, i), v;
    if (keys[i].none_ok && !strcmp(value, "none")) {
        *d = INFINITY;
        return HGV_OK;
    }
    if (hgv_units_parse(value, keys[i].dim, &v, msg, sizeof msg)) return bad(err, file, line, fk, msg);
    const char *why = value_check(kind, i, v);
    if (why) {
        snprintf(msg, sizeof msg, "%s, got '%s'", why, value);
        return bad(err, file, line, fk, msg);
    }
    if (!isnan(*d) && !(kind == WP_WAYPOINT && i >= 2) && !(kind == WP_PHASE)) {
        snprintf(msg, sizeof msg, "duplicate key");
        return bad(err, file, line, fk, msg);
    }
    *d = v;
    return HGV_OK;
}

hgv_status hgv_problem_wp_close(hgv_problem *p, int kind, const char *file, hgv_error *err)
{
    char fk[3 * HGV_NAME_LEN], msg[200];
    if (kind == WP_WAYPOINT) {
        const hgv_waypoint *w = &p->waypoints[p->nwaypoints - 1];
        const char *miss = isnan(w->latitude) ? "latitude" : isnan(w->longitude) ? "longitude" : NULL;
        if (miss) {
            snprintf(fk, sizeof fk, "waypoint.%s.%s", w->name, miss);
            snprintf(msg, sizeof msg, "missing required key '%s' (an angle: rad, deg) in [waypoint %s]", miss,
                     w->name);
            return bad(err, file, w->line, fk, msg);
        }
        if (w->altitude_min > w->altitude_max) {
            snprintf(fk, sizeof fk, "waypoint.%s.altitude_min", w->name);
            return bad(err, file, w->line, fk, "must not exceed altitude_max");
        }
    } else if (kind == WP_PHASE) {
        const hgv_phase *ph = &p->phases[p->nphases - 1];
        if (ph->duration_min > ph->duration_max) {
            snprintf(fk, sizeof fk, "phase.%s.duration_min", ph->name);
            return bad(err, file, ph->line, fk, "must not exceed duration_max");
        }
    }
    return HGV_OK;
}

hgv_status hgv_problem_wp_finish(hgv_problem *p, const char *file, hgv_error *err)
{
    char fk[2 * HGV_NAME_LEN], msg[300];
    if (!p->nwaypoints && !p->nphases) return HGV_OK;
    int line = p->nwaypoints ? p->waypoints[0].line : p->phases[0].line;
    snprintf(fk, sizeof fk, "%s.%s", p->nwaypoints ? "waypoint" : "phase",
             p->nwaypoints ? p->waypoints[0].name : p->phases[0].name);
    if (!p->has_solve) return bad(err, file, line, fk, "waypoints and phases need a [solve] section");
    if (p->nwaypoints && p->nphases && p->nphases != p->nwaypoints + 1) {
        snprintf(fk, sizeof fk, "phase.%s", p->phases[0].name);
        snprintf(msg, sizeof msg,
                 "with %d waypoint(s) there are %d legs: give one [phase NAME] per leg, in order, or none "
                 "(got %d)",
                 p->nwaypoints, p->nwaypoints + 1, p->nphases);
        return bad(err, file, p->phases[0].line, fk, msg);
    }
    return HGV_OK;
}
