/* Reading a problem file: libinih with our own line reader, then the
 * collected entries interpreted in file order against the key table.
 *
 * Parsing runs in two phases. Collect: libinih splits lines into
 * key = value pairs; our line reader counts lines (Debian's libinih is built
 * without INI_HANDLER_LINENO), spots [section] headers (which libinih does
 * not report) and strips leading blanks (so an indented line is never taken
 * as a continuation of the previous value). Interpret: the collected entries
 * are applied in file order, checked, and cross-checked. */
#include "problem/problem_impl.h"
#include "hgvopt/laws.h"
#include "base/alloc.h"
#include "problem/aero_table_file.h"
#include "problem/problem_waypoints.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_FILE_BYTES (1L << 20) /* a problem file is a few kB; refuse anything absurd */

/* ---- collect: libinih with our line reader ------------------------------- */
typedef struct {
    int line;
    int header; /* 1: a [section] line, text holds the section name */
    int bad;    /* header with text after ']', or key too long for key[] */
    char key[HGV_NAME_LEN];
    char text[256];
} entry;

typedef struct {
    const char *pos; /* next unread character */
    int lineno;      /* lines handed to libinih so far */
    int long_line;   /* line number of a line too long for libinih's buffer, or 0 */
    int max_line;    /* size of libinih's line buffer */
    int nomem;
    entry *e;
    int n, cap;
} collector;

static entry *push_entry(collector *c)
{
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 64;
        entry *grown = hgv_realloc(c->e, sizeof *grown * (size_t)cap);
        if (!grown) {
            c->nomem = 1;
            return NULL;
        }
        c->e = grown;
        c->cap = cap;
    }
    entry *e = &c->e[c->n++];
    memset(e, 0, sizeof *e);
    e->line = c->lineno;
    return e;
}

/* Trim blanks at both ends of s[0..n), into dst[size]. */
static void trim_into(char *dst, size_t size, const char *s, size_t n)
{
    while (n && isspace((unsigned char)*s))
        s++, n--;
    while (n && isspace((unsigned char)s[n - 1]))
        n--;
    if (n >= size) n = size - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

/* A line starting with '[': record the section as libinih will see it
 * (']' ends the name unless an inline ';' comment, after a blank, comes
 * first — then libinih reports the line as an error itself). */
static void note_header(collector *c, const char *line)
{
    const char *end = line + 1;
    while (*end && *end != ']' && !(*end == ';' && isspace((unsigned char)end[-1])))
        end++;
    if (*end != ']') return;
    entry *e = push_entry(c);
    if (!e) return;
    e->header = 1;
    trim_into(e->text, sizeof e->text, line + 1, (size_t)(end - line - 1));
    const char *rest = end + 1;
    while (isspace((unsigned char)*rest))
        rest++;
    e->bad = *rest && *rest != ';' && *rest != '#';
}

/* fgets-style reader for ini_parse_stream over an in-memory text. */
static char *read_line(char *str, int num, void *stream)
{
    collector *c = stream;
    if (!*c->pos || c->long_line || c->nomem) return NULL;
    const char *s = c->pos;
    size_t len = strcspn(s, "\n");
    c->pos = s[len] ? s + len + 1 : s + len;
    c->lineno++;
    if (c->lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3, len -= 3; /* UTF-8 BOM */
    while (len && isspace((unsigned char)s[len - 1]))                       /* blanks and the '\r' of CRLF */
        len--;
    while (len && isspace((unsigned char)*s))
        s++, len--; /* no continuation lines */
    /* libinih's line buffer, and never more than an entry holds (a value
     * must not be truncated silently, whatever INI_MAX_LINE libinih has) */
    c->max_line = num < (int)sizeof c->e->text ? num : (int)sizeof c->e->text;
    if (len + 3 > (size_t)c->max_line) { /* libinih needs room for "\r\n\0" */
        c->long_line = c->lineno;
        return NULL;
    }
    memcpy(str, s, len);
    str[len] = '\0';
    if (str[0] == '[') note_header(c, str);
    return str;
}

#if INI_HANDLER_LINENO
static int on_pair(void *user, const char *section, const char *name, const char *value, int lineno)
{
    (void)lineno; /* our reader counts lines */
#else
static int on_pair(void *user, const char *section, const char *name, const char *value)
{
#endif
    (void)section; /* ours comes from the reader, untrimmed and untruncated */
    collector *c = user;
    entry *e = push_entry(c);
    if (!e) return 0;
    e->bad = hgv_problem_copy_fit(e->key, sizeof e->key, name) != 0;
    if (e->bad) snprintf(e->key, sizeof e->key, "%s", name);     /* truncated, for the message */
    snprintf(e->text, sizeof e->text, "%s", value ? value : ""); /* fits: read_line caps lines */
    return 1;
}

/* ---- interpret ----------------------------------------------------------- */
typedef struct {
    hgv_problem *p;
    hgv_error *err;
    const char *file;
    const entry *e;
    int sec;                 /* current section, -1 before any */
    hgv_case *cs;            /* current [case NAME], or NULL */
    hgv_zone *zs;            /* current [zone NAME], or NULL */
    int sec_line[SEC_COUNT]; /* header line of each section present (cases: the first) */
    int key_line[HGV_PROBLEM_MAX_KEYS];     /* line where each key was set, 0 if unset (case keys: current case) */
    int deferred[HGV_PROBLEM_MAX_KEYS];     /* entry index + 1 of a DIM_LIFT(_RATE) key, applied once aero is known */
    int wp;                  /* an open [waypoint NAME] / [phase NAME] (problem_waypoints.h), or WP_NONE */
} interp;

static hgv_status bad_at(const interp *s, int line, const char *key, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static hgv_status bad_at(const interp *s, int line, const char *key, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return hgv_error_set_at(s->err, HGV_ERR_INPUT, "hgv_problem_parse", s->file, line, key, "%s", msg);
}

/* "section.key" for key text k of section sec ("case.NAME.key" in a case). */
static void key_text(const interp *s, int sec, const char *k, char *buf, size_t size)
{
    if (sec == SEC_CASE && s->cs)
        snprintf(buf, size, "case.%s.%s", s->cs->name, k);
    else if (sec == SEC_ZONE && s->zs)
        snprintf(buf, size, "zone.%s.%s", s->zs->name, k);
    else
        snprintf(buf, size, "%s.%s", hgv_problem_sec_names[sec], k);
}

static void full_key(const interp *s, int i, char *buf, size_t size)
{
    key_text(s, hgv_problem_keys[i].sec, hgv_problem_keys[i].key, buf, size);
}

/* "ballistic, glide, ..." from laws.h's table. */
static void list_laws(char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (const hgv_law *l = hgv_law_table(); l->name && n < size; l++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", l->name);
}

static hgv_status apply_number(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    const key_def *d = &hgv_problem_keys[i];
    char msg[400];
    double v;
    int dim = hgv_problem_key_dim(s->p, d->dim);
    if (hgv_units_parse(e->text, (hgv_dim)dim, &v, msg, sizeof msg)) return bad_at(s, e->line, fk, "%s", msg);
    const char *why = hgv_problem_value_check(d->check, v);
    if (why) return bad_at(s, e->line, fk, "%s, got '%s'", why, e->text);
    if (d->kind == K_FIXED) {
        hgv_bound *b = (hgv_bound *)(void *)str_at(base, d);
        b->lo = b->hi = v;
    } else {
        *num_at(base, d) = v;
    }
    return HGV_OK;
}

static hgv_status apply_int(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    long v;
    if (hgv_units_integer(e->text, &v) || v < INT_MIN || v > INT_MAX)
        return bad_at(s, e->line, fk, "expected an integer (no unit), got '%s'", e->text);
    const char *why = hgv_problem_value_check(hgv_problem_keys[i].check, (double)v);
    if (why) return bad_at(s, e->line, fk, "%s, got '%s'", why, e->text);
    *(int *)(void *)str_at(base, &hgv_problem_keys[i]) = (int)v;
    return HGV_OK;
}

static hgv_status apply_word(const interp *s, int i, const entry *e, void *base, const char *fk)
{
    const key_def *d = &hgv_problem_keys[i];
    char list[300];
    if (d->kind == K_LAW) {
        if (!hgv_law_find(e->text) && !(d->sdef && !strcmp(d->sdef, e->text))) {
            list_laws(list, sizeof list);
            return bad_at(s, e->line, fk, "unknown law '%s'; expected %s%s%s", e->text,
                          d->sdef ? d->sdef : "", d->sdef ? " or one of " : "one of ", list);
        }
        if (hgv_problem_copy_fit(str_at(base, d), HGV_NAME_LEN, e->text))
            return bad_at(s, e->line, fk, "too long (at most %d characters)", HGV_NAME_LEN - 1);
        return HGV_OK;
    }
    for (const enum_word *w = d->words; w->word; w++)
        if (!strcmp(w->word, e->text)) {
            memcpy(str_at(base, d), &w->value, sizeof(int));
            return HGV_OK;
        }
    hgv_problem_words_list(d->words, list, sizeof list);
    return bad_at(s, e->line, fk, "unknown value '%s'; expected one of %s", e->text, list);
}

/* Apply key i from entry e to the problem or the current case. */
static hgv_status apply_key(const interp *s, int i, const entry *e)
{
    const key_def *d = &hgv_problem_keys[i];
    void *base = d->sec == SEC_CASE ? (void *)s->cs : d->sec == SEC_ZONE ? (void *)s->zs : (void *)s->p;
    char fk[KEYBUF];
    full_key(s, i, fk, sizeof fk);
    if (!e->text[0]) return bad_at(s, e->line, fk, "empty value");
    switch (d->kind) {
    case K_NUM:
    case K_FIXED:
        return apply_number(s, i, e, base, fk);
    case K_INT:
        return apply_int(s, i, e, base, fk);
    case K_ENUM:
    case K_LAW:
        return apply_word(s, i, e, base, fk);
    case K_STR:
        if (hgv_problem_copy_fit(str_at(base, d), d->size, e->text))
            return bad_at(s, e->line, fk, "too long (at most %zu characters)", d->size - 1);
        return HGV_OK;
    }
    return HGV_OK;
}

/* [ipopt] NAME = VALUE: integer, else number, else string, by its text. */
static hgv_status apply_option(interp *s, const entry *e)
{
    hgv_problem *p = s->p;
    char fk[HGV_NAME_LEN + 8];
    snprintf(fk, sizeof fk, "ipopt.%s", e->key);
    if (!e->text[0]) return bad_at(s, e->line, fk, "empty value");
    for (const char *c = e->key; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_')
            return bad_at(s, e->line, fk, "an Ipopt option name is letters, digits and '_'");
    for (int i = 0; i < p->nsolver_options; i++)
        if (!strcmp(p->solver_options[i].name, e->key))
            return bad_at(s, e->line, fk, "duplicate option (first set at line %d)",
                          p->solver_options[i].line);
    if (p->nsolver_options == HGV_MAX_SOLVER_OPTIONS)
        return bad_at(s, e->line, fk, "too many options (at most %d)", HGV_MAX_SOLVER_OPTIONS);
    hgv_solver_option *o = &p->solver_options[p->nsolver_options];
    memset(o, 0, sizeof *o);
    if (hgv_problem_copy_fit(o->name, sizeof o->name, e->key) || hgv_problem_copy_fit(o->sval, sizeof o->sval, e->text))
        return bad_at(s, e->line, fk, "too long (at most %d characters)", HGV_NAME_LEN - 1);
    char *end;
    int rc;
    errno = 0;
    o->ival = strtol(e->text, &end, 10);
    o->type = HGV_OPT_STR;
    if (!*end && !errno)
        o->type = HGV_OPT_INT, o->nval = (double)o->ival;
    else if (!(rc = hgv_units_number(e->text, &o->nval)))
        o->type = HGV_OPT_NUM;
    else if (rc == -2)
        return bad_at(s, e->line, fk, "'%s' is outside the range of a double", e->text);
    o->line = e->line;
    p->nsolver_options++;
    return HGV_OK;
}

static hgv_status on_entry_key(interp *s, int idx)
{
    const entry *e = &s->e[idx];
    if (s->sec < 0)
        return bad_at(s, e->line, e->key, "key outside any section (add a [section] header above it)");
    if (s->wp) return hgv_problem_wp_key(s->p, s->wp, e->key, e->text, e->line, s->file, s->err);
    if (!e->key[0]) return bad_at(s, e->line, hgv_problem_sec_names[s->sec], "missing key name before '='");
    if (e->bad) {
        char fk[KEYBUF];
        key_text(s, s->sec, e->key, fk, sizeof fk);
        return bad_at(s, e->line, fk, "key name too long (at most %d characters)", HGV_NAME_LEN - 1);
    }
    if (s->sec == SEC_IPOPT) return apply_option(s, e);
    int i = hgv_problem_key_find(s->sec, e->key);
    if (i < 0) {
        char list[512], fk[KEYBUF];
        hgv_problem_keys_list(s->sec, list, sizeof list);
        key_text(s, s->sec, e->key, fk, sizeof fk);
        return bad_at(s, e->line, fk, "unknown key '%s' in [%s]; expected one of %s", e->key,
                      hgv_problem_sec_names[s->sec], list);
    }
    if (s->key_line[i]) {
        char fk[KEYBUF];
        full_key(s, i, fk, sizeof fk);
        return bad_at(s, e->line, fk, "duplicate key (first set at line %d)", s->key_line[i]);
    }
    s->key_line[i] = e->line;
    if (hgv_problem_keys[i].dim == DIM_LIFT || hgv_problem_keys[i].dim == DIM_LIFT_RATE) {
        s->deferred[i] = idx + 1; /* its unit depends on aero, which may come later */
        return HGV_OK;
    }
    return apply_key(s, i, e);
}

/* What key d takes, for messages: "a mass: kg, lb", "one of polar, ...". */
static void describe(const interp *s, const key_def *d, char *buf, size_t size)
{
    int dim = hgv_problem_key_dim(s->p, d->dim);
    char list[300];
    switch (d->kind) {
    case K_NUM:
    case K_FIXED:
        snprintf(buf, size, "%s: %s", hgv_units_dim_name((hgv_dim)dim), hgv_units_list((hgv_dim)dim));
        break;
    case K_INT:
        snprintf(buf, size, "an integer");
        break;
    case K_STR:
        snprintf(buf, size, "text");
        break;
    case K_ENUM:
        hgv_problem_words_list(d->words, list, sizeof list);
        snprintf(buf, size, "one of %s", list);
        break;
    case K_LAW:
        list_laws(list, sizeof list);
        snprintf(buf, size, "a law: %s", list);
        break;
    }
}

/* A required key of section sec (or of the current case) that was never set:
 * the error names the section's header line, or line 0 when it is absent. */
static hgv_status missing(const interp *s, int i, const char *why)
{
    char fk[KEYBUF], what[400], sec[KEYBUF];
    const key_def *d = &hgv_problem_keys[i];
    full_key(s, i, fk, sizeof fk);
    describe(s, d, what, sizeof what);
    int line = d->sec == SEC_CASE && s->cs ? s->cs->line : d->sec == SEC_ZONE && s->zs ? s->zs->line : s->sec_line[d->sec];
    if (d->sec == SEC_CASE && s->cs)
        snprintf(sec, sizeof sec, "case %s", s->cs->name);
    else if (d->sec == SEC_ZONE && s->zs)
        snprintf(sec, sizeof sec, "zone %s", s->zs->name);
    else
        snprintf(sec, sizeof sec, "%s", hgv_problem_sec_names[d->sec]);
    if (!line)
        return bad_at(s, 0, fk, "missing required key '%s' (%s): the file has no [%s] section%s", d->key,
                      what, sec, why);
    return bad_at(s, line, fk, "missing required key '%s' (%s) in [%s]%s", d->key, what, sec, why);
}

/* End of a [case NAME] or [zone NAME]: its required keys (a case's law, a
 * zone's centre and radius) must be set; its key lines start afresh. */
static hgv_status close_case(interp *s)
{
    int sec = s->cs ? SEC_CASE : s->zs ? SEC_ZONE : -1;
    if (sec < 0) return HGV_OK;
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (hgv_problem_keys[i].sec == sec && hgv_problem_keys[i].required && !s->key_line[i]) return missing(s, i, "");
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (hgv_problem_keys[i].sec == sec) s->key_line[i] = 0;
    s->cs = NULL;
    s->zs = NULL;
    return HGV_OK;
}

static int case_name_ok(const char *name)
{
    if (!*name) return 0;
    for (; *name; name++)
        if (!isalnum((unsigned char)*name) && !strchr("._+-", *name)) return 0;
    return 1;
}

static hgv_status open_case(interp *s, const entry *e, const char *name)
{
    hgv_problem *p = s->p;
    char fk[HGV_NAME_LEN + 8];
    snprintf(fk, sizeof fk, "case.%.*s", HGV_NAME_LEN, name);
    if (!case_name_ok(name))
        return bad_at(s, e->line, fk, "a case needs a name of letters, digits and . _ + - ([case NAME])");
    if (strlen(name) >= HGV_NAME_LEN)
        return bad_at(s, e->line, fk, "case name too long (at most %d characters)", HGV_NAME_LEN - 1);
    for (int c = 0; c < p->ncases; c++)
        if (!strcmp(p->cases[c].name, name))
            return bad_at(s, e->line, fk, "case names must be unique: '%s' is also at line %d", name,
                          p->cases[c].line);
    if (p->ncases == HGV_MAX_CASES)
        return bad_at(s, e->line, fk, "too many cases (at most %d)", HGV_MAX_CASES);
    hgv_case *cs = &p->cases[p->ncases++];
    memset(cs, 0, sizeof *cs);
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (hgv_problem_keys[i].sec == SEC_CASE) hgv_problem_key_default(cs, &hgv_problem_keys[i]);
    snprintf(cs->name, sizeof cs->name, "%s", name);
    cs->line = e->line;
    s->cs = cs;
    if (!s->sec_line[SEC_CASE]) s->sec_line[SEC_CASE] = e->line;
    return HGV_OK;
}

static hgv_status open_zone(interp *s, const entry *e, const char *name)
{
    hgv_problem *p = s->p;
    char fk[HGV_NAME_LEN + 8];
    snprintf(fk, sizeof fk, "zone.%.*s", HGV_NAME_LEN, name);
    if (!case_name_ok(name))
        return bad_at(s, e->line, fk, "a zone needs a name of letters, digits and . _ + - ([zone NAME])");
    if (strlen(name) >= HGV_NAME_LEN)
        return bad_at(s, e->line, fk, "zone name too long (at most %d characters)", HGV_NAME_LEN - 1);
    for (int z = 0; z < p->nzones; z++)
        if (!strcmp(p->zones[z].name, name))
            return bad_at(s, e->line, fk, "zone names must be unique: '%s' is also at line %d", name,
                          p->zones[z].line);
    if (p->nzones == HGV_MAX_ZONES)
        return bad_at(s, e->line, fk, "too many zones (at most %d)", HGV_MAX_ZONES);
    hgv_zone *zs = &p->zones[p->nzones++];
    memset(zs, 0, sizeof *zs);
    for (int i = 0; i < hgv_problem_nkeys; i++)
        if (hgv_problem_keys[i].sec == SEC_ZONE) hgv_problem_key_default(zs, &hgv_problem_keys[i]);
    snprintf(zs->name, sizeof zs->name, "%s", name);
    zs->line = e->line;
    s->zs = zs;
    if (!s->sec_line[SEC_ZONE]) s->sec_line[SEC_ZONE] = e->line;
    return HGV_OK;
}

static hgv_status on_entry_header(interp *s, const entry *e)
{
    hgv_status st = close_case(s);
    if (st) return st;
    if (s->wp && (st = hgv_problem_wp_close(s->p, s->wp, s->file, s->err))) return st;
    s->wp = WP_NONE;
    if (e->bad) return bad_at(s, e->line, e->text, "unexpected text after ']' of [%s]", e->text);
    if (hgv_problem_wp_header(s->p, e->text, e->line, s->file, &s->wp, &st, s->err)) {
        s->sec = SEC_COUNT; /* not a table section: its keys go to problem_waypoints.c */
        return st;
    }
    if (!strncmp(e->text, "case", 4) && (!e->text[4] || isspace((unsigned char)e->text[4]))) {
        const char *name = e->text + 4;
        while (isspace((unsigned char)*name))
            name++;
        s->sec = SEC_CASE;
        return open_case(s, e, name);
    }
    if (!strncmp(e->text, "zone", 4) && (!e->text[4] || isspace((unsigned char)e->text[4]))) {
        const char *name = e->text + 4;
        while (isspace((unsigned char)*name))
            name++;
        s->sec = SEC_ZONE;
        return open_zone(s, e, name);
    }
    int sec = hgv_problem_sec_find(e->text);
    if (sec < 0 || SEC_NAMED(sec)) {
        char list[300];
        size_t n = 0;
        for (int k = 0; k < SEC_COUNT; k++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s%s", k ? ", " : "", hgv_problem_sec_names[k],
                                  SEC_NAMED(k) ? " NAME" : "");
        return bad_at(s, e->line, e->text, "unknown section [%s]; expected one of %s", e->text, list);
    }
    if (s->sec_line[sec])
        return bad_at(s, e->line, e->text, "section [%s] appears twice (first at line %d)", e->text,
                      s->sec_line[sec]);
    s->sec = sec;
    s->sec_line[sec] = e->line;
    if (sec == SEC_SOLVE) s->p->has_solve = 1;
    return HGV_OK;
}

/* [final] KEY fixes the state; KEY_min / KEY_max may not be given as well. */
static hgv_status check_fixed_final(const interp *s)
{
    for (int i = 0; i < hgv_problem_nkeys; i++) {
        if (hgv_problem_keys[i].kind != K_FIXED || !s->key_line[i]) continue;
        for (int j = i + 1; j <= i + 2; j++) /* FINAL() puts _min, _max right after */
            if (s->key_line[j])
                return hgv_problem_cross_at(s->p, s->err, s->key_line, j, "final.%s is fixed (line %d); remove %s",
                                hgv_problem_keys[i].key, s->key_line[i], hgv_problem_keys[j].key);
    }
    return HGV_OK;
}

/* Keys that belong to one aerodynamic or heating model only, and the keys
 * each model requires. */
static hgv_status check_models(interp *s)
{
    hgv_problem *p = s->p;
    hgv_aero_kind aero = p->model.vehicle.aero.kind;
    int cd0 = hgv_problem_key_find(SEC_VEHICLE, "cd0"), k = hgv_problem_key_find(SEC_VEHICLE, "k");
    int ld = hgv_problem_key_find(SEC_VEHICLE, "lift_to_drag");
    if (aero == HGV_AERO_POLAR) {
        if (!s->key_line[cd0]) return missing(s, cd0, " (aero = polar)");
        if (!s->key_line[k]) return missing(s, k, " (aero = polar)");
    } else {
        int extra = s->key_line[cd0] ? cd0 : s->key_line[k] ? k : -1;
        if (extra >= 0) return hgv_problem_cross_at(p, s->err, s->key_line, extra, "applies only to aero = polar");
    }
    int tab = hgv_problem_key_find(SEC_VEHICLE, "table");
    if (aero == HGV_AERO_TABLE) {
        if (!s->key_line[tab]) return missing(s, tab, " (aero = table: the CSV file of C_L and C_D)");
        hgv_status st = hgv_aero_table_read(p->file, p->aero_table, p->aero_table_path, sizeof p->aero_table_path,
                                            &p->model.vehicle.aero.table, s->err);
        if (st != HGV_OK) return st;
    } else if (s->key_line[tab]) {
        return hgv_problem_cross_at(p, s->err, s->key_line, tab, "applies only to aero = table");
    }
    if (aero == HGV_AERO_CONSTANT_LD && !s->key_line[ld]) return missing(s, ld, " (aero = constant-ld)");
    int rot = hgv_problem_key_find(SEC_PLANET, "rotation_rate");
    if (p->sim_model == HGV_SIM_PAPER && p->model.planet.rotation_rate != 0.0)
        return hgv_problem_cross_at(p, s->err, s->key_line, rot,
                                    "the paper's simulator (simulate.model = paper) has no rotating Earth; set 0");
    if (p->sim_model == HGV_SIM_PAPER && !s->key_line[ld])
        return missing(s, ld, " (the paper's simulator, simulate.model = paper, uses it)");
    if (p->model.vehicle.heating.kind == HGV_HEATING_SHUTTLE) {
        if (aero != HGV_AERO_SHUTTLE)
            return hgv_problem_cross_at(
                p, s->err, s->key_line, hgv_problem_key_find(SEC_HEATING, "model"),
                "model = shuttle needs vehicle.aero = shuttle (the formula takes the angle of attack)");
        static const char *const sg_only[] = {"k", "density_exponent", "velocity_exponent",
                                              "nose_radius_exponent"};
        for (int j = 0; j < 4; j++) {
            int kj = hgv_problem_key_find(SEC_HEATING, sg_only[j]);
            if (s->key_line[kj])
                return hgv_problem_cross_at(p, s->err, s->key_line, kj, "applies only to model = sutton-graves");
        }
    }
    return HGV_OK;
}

/* Lift-control bounds, once aero is known: C_L for polar / constant-ld
 * (lift_max required, lift_min default 0), alpha for shuttle (default
 * -90 deg .. 90 deg). */
static hgv_status apply_lift(interp *s)
{
    int lo = hgv_problem_key_find(SEC_VEHICLE, "lift_min"), hi = hgv_problem_key_find(SEC_VEHICLE, "lift_max");
    int alpha = hgv_problem_lift_dim(s->p) == HGV_DIM_ANGLE;
    const hgv_aero_table *t = &s->p->model.vehicle.aero.table;
    int table = s->p->model.vehicle.aero.kind == HGV_AERO_TABLE;
    s->p->lift_min = table ? t->alpha[0] : alpha ? -90.0 * DEG : 0.0;
    s->p->lift_max = table ? t->alpha[t->na - 1] : alpha ? 90.0 * DEG : NAN;
    if (!alpha && !s->deferred[hi]) return missing(s, hi, " (the largest C_L; the lift control is C_L)");
    hgv_status st = HGV_OK;
    if (s->deferred[lo]) st = apply_key(s, lo, &s->e[s->deferred[lo] - 1]);
    if (!st && s->deferred[hi]) st = apply_key(s, hi, &s->e[s->deferred[hi] - 1]);
    int rate = hgv_problem_key_find(SEC_VEHICLE, "lift_rate_max"), l0 = hgv_problem_key_find(SEC_INITIAL, "lift");
    if (!st && s->deferred[rate]) st = apply_key(s, rate, &s->e[s->deferred[rate] - 1]);
    if (!st && s->deferred[l0]) st = apply_key(s, l0, &s->e[s->deferred[l0] - 1]);
    for (int k = 0; k < 2 && !st && table; k++) { /* alpha bounds within the table's alpha range */
        double v = k ? s->p->lift_max : s->p->lift_min;
        if (v < t->alpha[0] - 1e-12 || v > t->alpha[t->na - 1] + 1e-12)
            st = hgv_problem_cross_at(s->p, s->err, s->key_line, k ? hi : lo,
                                      "%g deg lies outside the table's angles of attack, %g .. %g deg", v / DEG,
                                      t->alpha[0] / DEG, t->alpha[t->na - 1] / DEG);
    }
    return st;
}

static hgv_status check_required(const interp *s)
{
    for (int i = 0; i < hgv_problem_nkeys; i++) {
        const key_def *d = &hgv_problem_keys[i];
        if (!d->required || SEC_NAMED(d->sec) || s->key_line[i]) continue;
        if (s->sec_line[d->sec] || hgv_problem_sec_required(d->sec)) return missing(s, i, "");
    }
    return HGV_OK;
}

/* [initial] lift / bank: the start of a control flown as a state, within
 * its bounds; a control without a rate limit can jump at t = 0. */
static hgv_status check_initial_controls(const interp *s)
{
    static const char *const key[HGV_NU] = {"lift", "bank"}, *const limit[HGV_NU] = {"lift_rate_max", "bank_rate_max"};
    const hgv_problem *p = s->p;
    const double lo[HGV_NU] = {p->lift_min, p->bank_min}, hi[HGV_NU] = {p->lift_max, p->bank_max};
    int state_of[HGV_NU];
    hgv_problem_control_states(p, state_of);
    for (int i = 0; i < HGV_NU; i++) {
        int k = hgv_problem_key_find(SEC_INITIAL, key[i]);
        if (!s->key_line[k]) continue;
        if (state_of[i] < 0)
            return hgv_problem_cross_at(p, s->err, s->key_line, k,
                                        "needs vehicle.%s (or solve.control_rate_weight): without a rate "
                                        "limit the control is free to jump at t = 0",
                                        limit[i]);
        if (p->u0[i] < lo[i] || p->u0[i] > hi[i])
            return hgv_problem_cross_at(p, s->err, s->key_line, k, "lies outside the control's bounds");
    }
    return HGV_OK;
}

static hgv_status finish(interp *s)
{
    hgv_status st;
    if ((st = close_case(s))) return st;
    s->cs = NULL;
    s->zs = NULL;
    if (s->wp && (st = hgv_problem_wp_close(s->p, s->wp, s->file, s->err))) return st;
    s->wp = WP_NONE;
    if ((st = check_required(s))) return st;
    if ((st = check_models(s))) return st;
    if ((st = apply_lift(s))) return st;
    if ((st = check_fixed_final(s))) return st;
    /* rates as controls: a free midpoint rate lets the re-flown rate overshoot its limit
     * between the points (by up to 25 %), a linear one cannot (problems/README.md) */
    int state_of[HGV_NU];
    if (!s->key_line[hgv_problem_key_find(SEC_SOLVE, "method")] && hgv_problem_control_states(s->p, state_of))
        s->p->method = HGV_METHOD_HERMITE_SIMPSON_MEAN;
    if ((st = check_initial_controls(s))) return st;
    if ((st = hgv_problem_wp_finish(s->p, s->file, s->err))) return st;
    return hgv_problem_check_values(s->p, s->key_line, s->err);
}

static hgv_status interpret(interp *s, int n)
{
    if (!n)
        return bad_at(s, 0, "",
                      "no [section] and no key = value: an empty problem file (format: problems/README.md)");
    s->sec = -1;
    for (int k = 0; k < n; k++) {
        hgv_status st = s->e[k].header ? on_entry_header(s, &s->e[k]) : on_entry_key(s, k);
        if (st) return st;
    }
    return finish(s);
}

/* Collect the entries of text; report a syntax error, an over-long line or
 * memory exhaustion. */
static hgv_status collect_entries(const char *text, collector *c, const interp *s)
{
    memset(c, 0, sizeof *c);
    c->pos = text;
    int rc = ini_parse_stream(read_line, c, on_pair, c);
    if (c->nomem || rc == -2)
        return hgv_error_set(s->err, HGV_ERR_NOMEM, "hgv_problem_parse", "out of memory reading %s", s->file);
    if (c->long_line && (rc <= 0 || rc > c->long_line))
        return bad_at(s, c->long_line, "", "line too long (at most %d characters)", c->max_line - 3);
    if (rc > 0)
        return bad_at(s, rc, "",
                      "syntax error: expected '[section]', 'key = value' or a comment (';' or '#'), "
                      "and ']' to close a section name");
    return HGV_OK;
}

hgv_status hgv_problem_parse(const char *text, const char *name, hgv_problem *p, hgv_error *err)
{
    hgv_error_clear(err);
    if (!text || !p) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "text and p must not be NULL");
    if (!name) name = "<string>";
    hgv_problem_defaults(p);
    snprintf(p->file, sizeof p->file, "%s", name);
    interp s;
    memset(&s, 0, sizeof s);
    s.p = p;
    s.err = err;
    s.file = name;
    collector c;
    hgv_status st = collect_entries(text, &c, &s);
    if (!st) {
        s.e = c.e;
        st = interpret(&s, c.n);
    }
    hgv_free(c.e);
    return st;
}

/* Read a whole file into a NUL-terminated buffer (caller frees). */
static hgv_status slurp(const char *path, char **out, hgv_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return hgv_error_set_at(err, HGV_ERR_IO, "hgv_problem_read", path, 0, "", "cannot open: %s",
                                strerror(errno));
    struct stat sb;
    if (!fstat(fileno(f), &sb) && S_ISDIR(sb.st_mode)) { /* fopen opens one; fread would fail with EISDIR */
        fclose(f);
        return hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                                "is a directory, not a problem file");
    }
    char *buf = hgv_malloc((size_t)MAX_FILE_BYTES + 1);
    if (!buf) {
        fclose(f);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_problem_read", "out of memory reading %s", path);
    }
    size_t n = fread(buf, 1, (size_t)MAX_FILE_BYTES + 1, f);
    int bad = ferror(f);
    fclose(f);
    hgv_status st = HGV_OK;
    if (bad)
        st = hgv_error_set_at(err, HGV_ERR_IO, "hgv_problem_read", path, 0, "", "cannot read: %s",
                              strerror(errno));
    else if (n > (size_t)MAX_FILE_BYTES)
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                              "larger than %ld bytes: not a problem file", MAX_FILE_BYTES);
    else if (memchr(buf, '\0', n))
        st = hgv_error_set_at(err, HGV_ERR_INPUT, "hgv_problem_read", path, 0, "",
                              "contains a NUL byte: not a text file");
    if (st) {
        hgv_free(buf);
        return st;
    }
    buf[n] = '\0';
    *out = buf;
    return HGV_OK;
}

hgv_status hgv_problem_read(const char *path, hgv_problem *p, hgv_error *err)
{
    hgv_error_clear(err);
    if (!path || !p) return hgv_error_set(err, HGV_ERR_INTERNAL, __func__, "path and p must not be NULL");
    char *text = NULL;
    hgv_status st = slurp(path, &text, err);
    if (st) return st;
    st = hgv_problem_parse(text, path, p, err);
    hgv_free(text);
    return st;
}
