/* A problem's numeric keys by name ("section.key"): set, get, parse a
 * value with units, its SI unit; for sweeps, sensitivities and --set. */
#include "problem/problem_impl.h"
#include "problem/problem_waypoints.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Index of the numeric key "section.key" of the problem (not of a case),
 * or "zone.NAME.key" (*zone = the zone's index, else -1), or -1. */
static int find_numeric_in(const hgv_problem *p, const char *key, int *zone)
{
    char sec[HGV_NAME_LEN];
    *zone = -1;
    const char *dot = strchr(key, '.');
    if (!dot || dot - key >= (long)sizeof sec) return -1;
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - key), key);
    int s = hgv_problem_sec_find(sec);
    const char *k = dot + 1;
    if (s == SEC_ZONE) { /* zone.NAME.key: NAME may hold dots, the key does not */
        const char *last = strrchr(k, '.');
        if (!p || !last) return -1;
        for (int z = 0; z < p->nzones; z++)
            if (strlen(p->zones[z].name) == (size_t)(last - k) && !strncmp(p->zones[z].name, k, (size_t)(last - k)))
                *zone = z;
        if (*zone < 0) return -1;
        k = last + 1;
    }
    int i = s >= 0 && s != SEC_CASE ? hgv_problem_key_find(s, k) : -1;
    if (i < 0 || hgv_problem_keys[i].kind == K_STR || hgv_problem_keys[i].kind == K_ENUM || hgv_problem_keys[i].kind == K_LAW) return -1;
    return i;
}

static int find_numeric(const hgv_problem *p, const char *key)
{
    int z;
    return find_numeric_in(p, key, &z);
}

/* The struct key i of zone z (or of the problem, z < 0) lives in. */
static char *key_base(hgv_problem *p, int z)
{
    return z >= 0 ? (char *)&p->zones[z] : (char *)p;
}

hgv_status hgv_problem_set_number(hgv_problem *p, const char *key, double value, hgv_error *err)
{
    hgv_error_clear(err);
    if (!p || !key) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "p and key must not be NULL");
    hgv_wp_number w;
    if (hgv_problem_wp_number(p, key, &w)) { /* a waypoint's or phase's number */
        const char *why = hgv_problem_wp_number_check(p, &w, value);
        if (why) return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s, got %.9g", why, value);
        *w.slot = value;
        return HGV_OK;
    }
    int z, i = find_numeric_in(p, key, &z);
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "not a numeric problem key");
    const key_def *d = &hgv_problem_keys[i];
    const char *why = !isfinite(value) ? "must be finite" : hgv_problem_value_check(d->check, value);
    if (!why && d->kind == K_INT && value != floor(value)) why = "must be an integer";
    if (why)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s, got %.9g", why, value);
    void *field = key_base(p, z) + d->off;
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
    hgv_status st = hgv_problem_check_values(p, NULL, err);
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
    hgv_wp_number w;
    if (hgv_problem_wp_number(p, key, &w)) {
        *si = *w.slot;
        return HGV_OK;
    }
    int z, i = find_numeric_in(p, key, &z);
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "not a numeric problem key");
    const key_def *d = &hgv_problem_keys[i];
    const void *field = (z >= 0 ? (const char *)&p->zones[z] : (const char *)p) + d->off;
    if (d->kind == K_INT) {
        int n;
        memcpy(&n, field, sizeof n);
        *si = n;
    } else if (d->kind == K_FIXED) {
        hgv_bound b;
        memcpy(&b, field, sizeof b);
        *si = b.lo == b.hi ? b.lo : NAN; /* KEY = v is lo = hi = v */
    } else {
        memcpy(si, field, sizeof *si);
    }
    return HGV_OK;
}

/* Added for studies (sweep --vary values with units): a value as the file
 * would give it, with the key's own dimension. */
hgv_status hgv_problem_parse_number(const hgv_problem *p, const char *key, const char *text, double *si,
                                    hgv_error *err)
{
    hgv_error_clear(err);
    hgv_wp_number w;
    char msg[200];
    if (p && key && text && si && hgv_problem_wp_number(p, key, &w)) {
        if (hgv_units_parse(text, w.dim, si, msg, sizeof msg))
            return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s", msg);
        return HGV_OK;
    }
    int i = p && key && text && si ? find_numeric(p, key) : -1;
    if (i < 0)
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p ? p->file : "", 0, key ? key : "",
                                "not a numeric problem key");
    int dim = hgv_problem_key_dim(p, hgv_problem_keys[i].dim);
    if (hgv_units_parse(text, (hgv_dim)dim, si, msg, sizeof msg))
        return hgv_error_set_at(err, HGV_ERR_INPUT, __func__, p->file, 0, key, "%s", msg);
    return HGV_OK;
}

const char *hgv_problem_key_unit(const hgv_problem *p, const char *key)
{
    hgv_wp_number w;
    if (p && key && hgv_problem_wp_number(p, key, &w)) return hgv_units_si(w.dim);
    int i = p && key ? find_numeric(p, key) : -1;
    if (i < 0) return NULL;
    return hgv_units_si((hgv_dim)hgv_problem_key_dim(p, hgv_problem_keys[i].dim));
}
