/* Studies (study.h): the point list, hashes, chains, shards, the manifest
 * and the merge of study directories. Point evaluation and records are in
 * study_record.c, the runner in study_run.c. */
#include "hgvopt/study.h"
#include "base/alloc.h"
#include "base/atomic.h"
#include "study/study_impl.h"

#include <dirent.h>
#include <errno.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MANIFEST_VERSION 1

/* ---- hashing: 64-bit FNV-1a -------------------------------------------------------- */

#define FNV_OFFSET 0xcbf29ce484222325ULL
#define FNV_PRIME 0x100000001b3ULL

static uint64_t fnv(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = data;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * FNV_PRIME;
    return h;
}

static uint64_t fnv_str(uint64_t h, const char *s)
{
    return fnv(h, s, strlen(s) + 1); /* with the NUL: "ab" + "c" != "a" + "bc" */
}

/* Numbers enter as %.17g text, so the hash is the same on every machine. */
static uint64_t fnv_num(uint64_t h, double v)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", v);
    return fnv_str(h, buf);
}

static void hex(uint64_t h, char out[HGV_STUDY_HASH_LEN])
{
    snprintf(out, HGV_STUDY_HASH_LEN, "%016llx", (unsigned long long)h);
}

void hgv_study_text_hash(const char *text, char out[HGV_STUDY_HASH_LEN])
{
    hex(fnv(FNV_OFFSET, text, strlen(text)), out);
}

static hgv_status hash_file(const char *path, char out[HGV_STUDY_HASH_LEN], hgv_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_study_init", "cannot read %s: %s", path, strerror(errno));
    uint64_t h = FNV_OFFSET;
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        h = fnv(h, buf, n);
    int bad = ferror(f);
    fclose(f);
    if (bad) return hgv_error_set(err, HGV_ERR_IO, "hgv_study_init", "cannot read %s", path);
    hex(h, out);
    return HGV_OK;
}

/* Everything that decides the result of point i, but its warm start.
 * The version string changes with a default that changes results (2: the
 * coarse start of mesh.h), so that a resumed study does not mix records
 * of two versions. */
static uint64_t point_settings_hash(const hgv_study *s, int i)
{
    const hgv_study_point *pt = &s->points[i];
    uint64_t h = fnv_str(FNV_OFFSET, "hgvopt-study-point-2");
    h = fnv_str(h, s->problem_hash);
    h = fnv_str(h, hgv_method_name(s->method));
    h = fnv_num(h, s->intervals);
    h = fnv_str(h, s->guess);
    if (s->guess_hash[0])
        h = fnv_str(h, s->guess_hash); /* a guess file's content (absent before there were any) */
    h = fnv_num(h, s->recheck);
    h = fnv_num(h, s->warm_multipliers ? 2 : 0); /* 2: converted through the scales (1: raw vectors) */
    if (hgv_method_degree(s->method)) h = fnv_str(h, "radau-2"); /* the end control's bounds scaled once */
    if (s->infer) h = fnv_num(fnv_str(h, "infer"), s->infer); /* only then: older hashes stand */
    h = fnv_str(h, hgv_study_action_name(pt->action));
    h = fnv_num(h, pt->direction);
    h = fnv_str(h, pt->law);
    if (pt->action == HGV_STUDY_SLICE) h = fnv_num(h, pt->downrange); /* only here: older hashes stand */
    for (int k = 0; k < pt->noverrides; k++)
        h = fnv_num(fnv_str(h, pt->ov[k].key), pt->ov[k].value);
    return h;
}

/* Chained: a point's hash covers the hashes of the points before it in its
 * chain, whose solutions it starts from. */
static uint64_t point_hash(const hgv_study *s, int i)
{
    int first = i;
    while (first > 0 && !s->points[first].chain_start)
        first--;
    uint64_t h = 0;
    for (int k = first; k <= i; k++) {
        uint64_t own = point_settings_hash(s, k);
        h = k == first ? own : fnv(own, &h, sizeof h);
    }
    return h;
}

void hgv_study_point_hash(const hgv_study *s, int i, char out[HGV_STUDY_HASH_LEN])
{
    hex(point_hash(s, i), out);
}

void hgv_study_hash(const hgv_study *s, char out[HGV_STUDY_HASH_LEN])
{
    uint64_t h = fnv_str(FNV_OFFSET, s->kind);
    h = fnv_str(h, s->meta ? s->meta : "");
    for (int i = 0; i < s->npoints; i++) {
        uint64_t p = point_hash(s, i);
        h = fnv(h, &p, sizeof p);
        h = fnv_str(h, s->points[i].label); /* labels name the table rows */
        h = fnv_num(h, s->points[i].chain_start);
    }
    hex(h, out);
}

/* ---- the point list ---------------------------------------------------------------- */

const char *hgv_study_action_name(hgv_study_action a)
{
    return a == HGV_STUDY_DIRECTION ? "direction"
           : a == HGV_STUDY_FLY     ? "fly"
           : a == HGV_STUDY_SLICE   ? "slice"
                                    : "solve";
}

int hgv_study_action_parse(const char *name, hgv_study_action *a)
{
    const hgv_study_action all[] = {HGV_STUDY_SOLVE, HGV_STUDY_DIRECTION, HGV_STUDY_FLY, HGV_STUDY_SLICE};
    for (int i = 0; i < 4; i++)
        if (name && !strcmp(name, hgv_study_action_name(all[i]))) {
            *a = all[i];
            return 0;
        }
    return -1;
}

hgv_status hgv_study_init(hgv_study *s, const char *kind, const hgv_problem *p, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    if (!kind || !p) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "kind and problem are required");
    snprintf(s->kind, sizeof s->kind, "%s", kind);
    snprintf(s->problem_file, sizeof s->problem_file, "%s", p->file);
    s->method = p->method;
    s->intervals = p->intervals;
    snprintf(s->guess, sizeof s->guess, "%s", p->guess);
    s->recheck = 1;
    return hash_file(p->file, s->problem_hash, err);
}

hgv_status hgv_study_set_guess(hgv_study *s, const char *guess, hgv_error *err)
{
    char csv[4200], abs[PATH_MAX];
    s->guess_hash[0] = '\0';
    if (!hgv_entry_guess_is_file(guess)) {
        if (strlen(guess) >= sizeof s->guess)
            return hgv_error_set(err, HGV_ERR_INPUT, __func__, "guess name too long: %s", guess);
        snprintf(s->guess, sizeof s->guess, "%s", guess);
        return HGV_OK;
    }
    hgv_status st = hgv_entry_guess_file_csv(guess, csv, sizeof csv, err);
    if (st) return st;
    if (!realpath(csv, abs) || strlen(abs) >= sizeof s->guess) /* the workers may run elsewhere */
        return hgv_error_set(err, HGV_ERR_IO, __func__, "cannot name the guess %s absolutely: %s", csv,
                             strerror(errno));
    snprintf(s->guess, sizeof s->guess, "%s", abs);
    return hash_file(abs, s->guess_hash, err);
}

void hgv_study_free(hgv_study *s)
{
    if (!s) return;
    hgv_free(s->points);
    hgv_free(s->meta);
    s->points = NULL;
    s->meta = NULL;
    s->npoints = s->cap = 0;
}

hgv_status hgv_study_add(hgv_study *s, const hgv_study_point *pt, hgv_error *err)
{
    if (s->npoints == s->cap) {
        int cap = s->cap ? 2 * s->cap : 16;
        hgv_study_point *grown = hgv_realloc(s->points, sizeof *grown * (size_t)cap);
        if (!grown) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for %d points", cap);
        s->points = grown;
        s->cap = cap;
    }
    s->points[s->npoints] = *pt;
    if (s->npoints == 0) s->points[0].chain_start = 1;
    s->npoints++;
    return HGV_OK;
}

void hgv_study_point_init(hgv_study_point *pt)
{
    memset(pt, 0, sizeof *pt);
    pt->action = HGV_STUDY_SOLVE;
}

hgv_status hgv_study_point_set(hgv_study_point *pt, const char *key, double value, hgv_error *err)
{
    if (pt->noverrides == HGV_STUDY_MAX_OVERRIDES)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_point_set", "more than %d overrides in one point",
                             HGV_STUDY_MAX_OVERRIDES);
    if (strlen(key) >= HGV_STUDY_KEY_LEN)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_point_set", "key too long: %s", key);
    hgv_study_override *o = &pt->ov[pt->noverrides++];
    snprintf(o->key, sizeof o->key, "%s", key);
    o->value = value;
    return HGV_OK;
}

hgv_status hgv_study_set_meta(hgv_study *s, const char *json_text, hgv_error *err)
{
    /* canonical text (sorted keys, 17 digits): the study hash covers it, so a
     * manifest read back must give the same text */
    json_t *j = json_loads(json_text, 0, NULL);
    char *text =
        json_is_object(j) ? json_dumps(j, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17)) : NULL;
    int was_object = json_is_object(j);
    json_decref(j);
    if (!was_object)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "the study meta data is not a JSON object");
    char *copy = text ? hgv_malloc(strlen(text) + 1) : NULL;
    if (copy) strcpy(copy, text);
    free(text);
    if (!copy) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    hgv_free(s->meta);
    s->meta = copy;
    return HGV_OK;
}

hgv_status hgv_study_point_problem(const hgv_study *s, const hgv_problem *base, int i, hgv_problem *out,
                                   hgv_error *err)
{
    *out = *base;
    const hgv_study_point *pt = &s->points[i];
    for (int k = 0; k < pt->noverrides; k++) {
        hgv_status st = hgv_problem_set_number(out, pt->ov[k].key, pt->ov[k].value, err);
        if (st) return st;
    }
    return HGV_OK;
}

int hgv_study_limit_quantity(const char *key)
{
    for (int q = 0; q < HGV_NP && !strncmp(key, "limits.", 7); q++)
        if (!strcmp(key + 7, hgv_study_path_key[q])) return q;
    return -1;
}

int hgv_study_is_path_limit(const char *key)
{
    return hgv_study_limit_quantity(key) >= 0;
}

int hgv_study_limits_differ(const hgv_study *s, int i, int k, int differs[HGV_NP], int *tighter)
{
    const hgv_study_point *a = &s->points[i], *b = &s->points[k];
    if (a->action != b->action || a->direction != b->direction || a->downrange != b->downrange ||
        strcmp(a->law, b->law) || a->noverrides != b->noverrides || a->action == HGV_STUDY_FLY)
        return 0;
    for (int q = 0; q < HGV_NP; q++)
        differs[q] = 0;
    *tighter = 1;
    for (int j = 0; j < a->noverrides; j++) { /* the same keys in the same order (as a sweep makes them) */
        const hgv_study_override *x = &a->ov[j], *y = &b->ov[j];
        int q = hgv_study_limit_quantity(x->key);
        if (strcmp(x->key, y->key) || (x->value != y->value && q < 0)) return 0;
        if (x->value == y->value) continue;
        differs[q] = 1;
        *tighter &= x->value < y->value;
    }
    return 1;
}

int hgv_study_point_tighter(const hgv_study *s, int i, int k)
{
    int differs[HGV_NP], tighter;
    return hgv_study_limits_differ(s, i, k, differs, &tighter) && tighter;
}

/* ---- chains and shards --------------------------------------------------------------- */

int hgv_study_nchains(const hgv_study *s)
{
    int n = 0;
    for (int i = 0; i < s->npoints; i++)
        n += i == 0 || s->points[i].chain_start;
    return n;
}

void hgv_study_chain_range(const hgv_study *s, int c, int *first, int *end)
{
    int k = -1;
    *first = *end = s->npoints;
    for (int i = 0; i < s->npoints; i++) {
        if (i == 0 || s->points[i].chain_start) k++;
        if (k == c && *first == s->npoints) *first = i;
        if (k == c + 1) {
            *end = i;
            return;
        }
    }
}

/* Chains [c0, c1) as the point range [*first, *end). */
void hgv_study_chains_points(const hgv_study *s, int c0, int c1, int *first, int *end)
{
    int e;
    if (c0 >= c1) {
        *first = *end = 0;
        return;
    }
    hgv_study_chain_range(s, c0, first, &e);
    hgv_study_chain_range(s, c1 - 1, &e, end);
}

void hgv_study_shard_range(const hgv_study *s, int k, int n, int *first, int *end)
{
    long C = hgv_study_nchains(s);
    int c0 = (int)((k - 1) * C / n), c1 = (int)(k * C / n); /* floor((k-1) C / n), floor(k C / n) */
    hgv_study_chains_points(s, c0, c1, first, end);
}

/* ---- the manifest ----------------------------------------------------------------------- */

static json_t *point_json(const hgv_study *s, int i)
{
    const hgv_study_point *pt = &s->points[i];
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_point_hash(s, i, h);
    json_t *ov = json_object();
    for (int k = 0; k < pt->noverrides; k++)
        json_object_set_new(ov, pt->ov[k].key, json_real(pt->ov[k].value));
    json_t *o =
        json_pack("{s:i, s:s, s:s, s:b, s:s}", "index", i, "hash", h, "action",
                  hgv_study_action_name(pt->action), "chain_start", pt->chain_start, "label", pt->label);
    if (pt->action == HGV_STUDY_DIRECTION || pt->action == HGV_STUDY_SLICE)
        json_object_set_new(o, "direction_rad", json_real(pt->direction));
    if (pt->action == HGV_STUDY_SLICE) json_object_set_new(o, "downrange_m", json_real(pt->downrange));
    if (pt->action == HGV_STUDY_FLY) json_object_set_new(o, "law", json_string(pt->law));
    json_object_set_new(o, "overrides", ov);
    return o;
}

static json_t *manifest_json(const hgv_study *s)
{
    char h[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h);
    json_t *meta = s->meta ? json_loads(s->meta, 0, NULL) : json_object();
    json_t *pts = json_array();
    for (int i = 0; i < s->npoints; i++)
        json_array_append_new(pts, point_json(s, i));
    json_t *root = json_pack("{s:i, s:s, s:s, s:s, s:s, s:{s:s, s:i, s:s, s:b, s:b}, s:i, s:i, s:o, s:o}",
                             "version", MANIFEST_VERSION, "kind", s->kind, "study_hash", h, "problem_file",
                             s->problem_file, "problem_hash", s->problem_hash, "solve", "method",
                             hgv_method_name(s->method), "intervals", s->intervals, "guess", s->guess,
                             "recheck", s->recheck, "warm_multipliers", s->warm_multipliers, "npoints",
                             s->npoints, "nchains", hgv_study_nchains(s), "meta", meta, "points", pts);
    if (root && s->infer) /* absent: every point solved (older manifests) */
        json_object_set_new(json_object_get(root, "solve"), "infer", json_integer(s->infer));
    if (root && s->guess_hash[0]) /* only with a guess file: older manifests stay as they were */
        json_object_set_new(json_object_get(root, "solve"), "guess_hash", json_string(s->guess_hash));
    return root;
}

hgv_status hgv_study_write_manifest(const hgv_study *s, const char *out, hgv_error *err)
{
    char path[1024];
    if (hgv_study_path(path, sizeof path, out, "study.json", err)) return err ? err->status : HGV_ERR_IO;
    json_t *root = manifest_json(s);
    hgv_status st = hgv_study_write_json(path, root, err);
    json_decref(root);
    return st;
}

static hgv_status point_from_json(json_t *o, hgv_study_point *pt, hgv_error *err)
{
    hgv_study_point_init(pt);
    const char *action = NULL, *label = "", *law = "";
    int chain = 0;
    json_t *ov = NULL;
    if (json_unpack(o, "{s:s, s:b, s?s, s?s, s?F, s?F, s:o}", "action", &action, "chain_start", &chain,
                    "label", &label, "law", &law, "direction_rad", &pt->direction, "downrange_m",
                    &pt->downrange, "overrides", &ov) ||
        hgv_study_action_parse(action, &pt->action) || !json_is_object(ov))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_load", "a point of the manifest is malformed");
    pt->chain_start = chain;
    snprintf(pt->label, sizeof pt->label, "%s", label);
    snprintf(pt->law, sizeof pt->law, "%s", law);
    const char *key;
    json_t *v;
    json_object_foreach(ov, key, v)
    {
        hgv_status st = json_is_number(v) ? hgv_study_point_set(pt, key, json_number_value(v), err)
                                          : hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_load",
                                                          "override %s is not a number", key);
        if (st) return st;
    }
    return HGV_OK;
}

static hgv_status study_fields_from_json(json_t *root, hgv_study *s, const char **hash, hgv_error *err)
{
    const char *kind, *file, *phash, *method, *guess;
    int recheck, warm, ver;
    if (json_unpack(root, "{s:i, s:s, s:s, s:s, s:s, s:{s:s, s:i, s:s, s:b, s:b}}", "version", &ver, "kind",
                    &kind, "study_hash", hash, "problem_file", &file, "problem_hash", &phash, "solve",
                    "method", &method, "intervals", &s->intervals, "guess", &guess, "recheck", &recheck,
                    "warm_multipliers", &warm) ||
        ver != MANIFEST_VERSION || !hgv_method_parse(method, &s->method))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_load",
                             "the manifest is malformed or of another version");
    snprintf(s->kind, sizeof s->kind, "%s", kind);
    snprintf(s->problem_file, sizeof s->problem_file, "%s", file);
    snprintf(s->problem_hash, sizeof s->problem_hash, "%s", phash);
    snprintf(s->guess, sizeof s->guess, "%s", guess);
    const char *gh = json_string_value(json_object_get(json_object_get(root, "solve"), "guess_hash"));
    snprintf(s->guess_hash, sizeof s->guess_hash, "%s", gh ? gh : "");
    s->recheck = recheck;
    s->warm_multipliers = warm;
    json_t *inf = json_object_get(json_object_get(root, "solve"), "infer");
    s->infer = json_is_integer(inf) ? (int)json_integer_value(inf) : HGV_STUDY_INFER_SOLVE_ALL;
    json_t *meta = json_object_get(root, "meta");
    char *text = json_is_object(meta)
                     ? json_dumps(meta, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17))
                     : NULL;
    hgv_status st = text ? hgv_study_set_meta(s, text, err) : HGV_OK;
    free(text);
    return st;
}

/* Parse the manifest into s and check its hash (what the points rebuild). */
static hgv_status study_from_json(json_t *root, const char *path, hgv_study *s, hgv_error *err)
{
    memset(s, 0, sizeof *s);
    const char *hash = NULL;
    hgv_status st = study_fields_from_json(root, s, &hash, err);
    json_t *pts = json_object_get(root, "points");
    if (st == HGV_OK && !json_is_array(pts))
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_load", "%s: no points", path);
    for (size_t i = 0; st == HGV_OK && i < json_array_size(pts); i++) {
        hgv_study_point pt;
        st = point_from_json(json_array_get(pts, i), &pt, err);
        if (st == HGV_OK) st = hgv_study_add(s, &pt, err);
    }
    char h[HGV_STUDY_HASH_LEN];
    if (st == HGV_OK) hgv_study_hash(s, h);
    if (st == HGV_OK && strcmp(h, hash))
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_load",
                           "%s: the points do not match the study hash %s", path, hash);
    if (st) hgv_study_free(s);
    return st;
}

hgv_status hgv_study_read_manifest(const char *dir, hgv_study *s, hgv_error *err)
{
    char path[1024];
    memset(s, 0, sizeof *s);
    if (hgv_study_path(path, sizeof path, dir, "study.json", err)) return err ? err->status : HGV_ERR_IO;
    json_error_t je;
    json_t *root = hgv_atomic_load_json(path, &je);
    if (!root)
        return hgv_error_set(err, errno == ENOENT ? HGV_ERR_IO : HGV_ERR_INPUT, "hgv_study_load",
                             "cannot read the manifest %s: %s", path, je.text);
    hgv_status st = study_from_json(root, path, s, err);
    json_decref(root);
    return st;
}

hgv_status hgv_study_check_dir(const hgv_study *s, const char *out, hgv_error *err)
{
    char path[1024];
    hgv_status st = hgv_study_path(path, sizeof path, out, "study.json", err);
    if (st || access(path, F_OK) != 0) return st;
    hgv_study old;
    hgv_error rerr;
    char h0[HGV_STUDY_HASH_LEN], h1[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h0);
    hgv_status rs = hgv_study_read_manifest(out, &old, &rerr);
    if (rs == HGV_ERR_NOMEM) return hgv_error_set(err, rs, "hgv_study", "no memory for the manifest %s", path);
    if (rs != HGV_OK) {
        char why[600];
        hgv_error_format(&rerr, why, sizeof why);
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study",
                             "%s holds a manifest that is not this study's (%s): use another --out or remove it",
                             out, why);
    }
    hgv_study_hash(&old, h1);
    /* the same study but for how its warm starts or chains were used: say which flag makes it */
    int warm = old.warm_multipliers, infer = old.infer, same = 0;
    if (strcmp(h0, h1)) {
        char h2[HGV_STUDY_HASH_LEN];
        old.warm_multipliers = s->warm_multipliers, old.infer = s->infer;
        hgv_study_hash(&old, h2);
        same = !strcmp(h0, h2);
        old.warm_multipliers = warm, old.infer = infer;
    }
    if (same) {
        char how[300] = "";
        size_t n = 0;
        if (warm != s->warm_multipliers)
            n += (size_t)snprintf(how + n, sizeof how - n, "%s the multipliers in its warm starts (%s "
                                  "--no-warm-multipliers)", warm ? "with" : "without", warm ? "without" : "with");
        if (infer != s->infer && n < sizeof how)
            snprintf(how + n, sizeof how - n, "%s%s (%s)", n ? " and " : "",
                     infer == HGV_STUDY_INFER_SOLVE_ALL    ? "solving every point"
                     : infer == HGV_STUDY_INFER_INFEASIBLE ? "implied infeasible points"
                                                           : "implied optima only",
                     infer == HGV_STUDY_INFER_SOLVE_ALL    ? "--solve-every-point"
                     : infer == HGV_STUDY_INFER_INFEASIBLE ? "--imply-infeasible"
                                                           : "neither --solve-every-point nor --imply-infeasible");
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_study",
                           "%s holds this study made %s: rerun so, or use another --out", out, how);
    } else if (strcmp(h0, h1))
        st = hgv_error_set(err, HGV_ERR_INPUT, "hgv_study",
                           "%s holds another study (%s %s, hash %s; this one %s): use another --out or remove it",
                           out, old.kind, old.problem_file, h1, h0);
    hgv_study_free(&old);
    return st;
}

/* ---- files ------------------------------------------------------------------------------- */

hgv_status hgv_study_path(char *buf, size_t size, const char *dir, const char *name, hgv_error *err)
{
    if ((size_t)snprintf(buf, size, "%s/%s", dir, name) >= size)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_study", "path too long: %s/%s", dir, name);
    return HGV_OK;
}

hgv_status hgv_study_write_json(const char *path, json_t *root, hgv_error *err)
{
    return hgv_atomic_write_json(path, root, 17, err);
}

/* ---- text tables ---------------------------------------------------------------------------- */

hgv_status hgv_study_text_open(hgv_study_text *t, hgv_error *err)
{
    t->buf = NULL;
    t->len = 0;
    t->f = open_memstream(&t->buf, &t->len);
    return t->f ? HGV_OK : hgv_error_set(err, HGV_ERR_NOMEM, "hgv_study", "cannot open a memory stream");
}

void hgv_study_text_discard(hgv_study_text *t)
{
    if (t->f) fclose(t->f);
    free(t->buf); /* open_memstream's buffer comes from malloc */
    t->f = NULL;
    t->buf = NULL;
}

hgv_status hgv_study_text_commit(hgv_study_text *t, const char *path, hgv_error *err)
{
    int bad = ferror(t->f);
    bad |= fclose(t->f) != 0;
    t->f = NULL;
    hgv_status st = bad ? hgv_error_set(err, HGV_ERR_NOMEM, "hgv_study", "cannot build %s", path)
                        : hgv_atomic_write(path, t->buf, t->len, err);
    hgv_study_text_discard(t);
    return st;
}

void hgv_study_csv_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.10g", v);
}

json_t *hgv_study_meta(const hgv_study *s)
{
    json_t *m = s->meta ? json_loads(s->meta, 0, NULL) : NULL;
    return m ? m : json_object();
}
