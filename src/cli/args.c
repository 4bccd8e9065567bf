/* Option parsing and error reporting shared by the hgvopt subcommands
 * (args.h). */
#include "args.h"
#include "problem/units.h"
#include "hgvopt/mesh.h"
#include "hgvopt/plot.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void hgv_args_init(hgv_args *a, const char *cmd, int argc, char **argv, void (*usage)(FILE *out))
{
    a->cmd = cmd;
    a->argc = argc;
    a->argv = argv;
    a->i = 0; /* argv[0] is the subcommand's name */
    a->rc = -1;
    a->usage = usage;
}

const char *hgv_args_next(hgv_args *a)
{
    if (a->rc >= 0 || ++a->i >= a->argc) return NULL;
    return a->argv[a->i];
}

int hgv_args_fail(hgv_args *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "hgvopt %s: ", a->cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (see hgvopt %s --help)\n", a->cmd);
    va_end(ap);
    a->rc = 2;
    return 1;
}

static int is(const hgv_args *a, const char *name, const char *alias)
{
    const char *s = a->argv[a->i];
    return !strcmp(s, name) || (alias && !strcmp(s, alias));
}

/* The value of the current option, or NULL after reporting it missing (at
 * the end, or followed by another --option: "-1" is a value). */
static const char *value(hgv_args *a)
{
    const char *next = a->i + 1 < a->argc ? a->argv[a->i + 1] : NULL;
    if (!next || (next[0] == '-' && next[1] == '-' && next[2])) {
        hgv_args_fail(a, "%s needs a value", a->argv[a->i]);
        return NULL;
    }
    return a->argv[++a->i];
}

int hgv_args_help(hgv_args *a)
{
    if (!is(a, "--help", "-h")) return 0;
    if (a->usage) a->usage(stdout);
    a->rc = 0;
    return 1;
}

int hgv_args_flag(hgv_args *a, const char *name, const char *alias, int *flag)
{
    if (!is(a, name, alias)) return 0;
    *flag = 1;
    return 1;
}

int hgv_args_quiet(hgv_args *a, int *quiet)
{
    return hgv_args_flag(a, "--quiet", "-q", quiet);
}

int hgv_args_string(hgv_args *a, const char *name, const char *alias, const char **out)
{
    if (!is(a, name, alias)) return 0;
    const char *v = value(a);
    if (v) *out = v;
    return 1;
}

int hgv_args_int(hgv_args *a, const char *name, const char *alias, long lo, long hi, int *out)
{
    if (!is(a, name, alias)) return 0;
    const char *v = value(a), *opt = a->argv[a->i - 1];
    if (!v) return 1;
    long n;
    if (hgv_units_integer(v, &n) || n < lo || n > hi) /* decimal digits only, as in a problem file */
        return hgv_args_fail(a, "%s takes an integer from %ld to %ld, not '%s'", opt, lo, hi, v);
    *out = (int)n;
    return 1;
}

/* "a number in (0, 1)", "a number >= 0", "a number". */
static void range_text(double lo, double hi, int open, char *buf, size_t size)
{
    if (isfinite(lo) && isfinite(hi))
        snprintf(buf, size, "a number in %c%g, %g%c", open & HGV_ARGS_OPEN_LO ? '(' : '[', lo, hi,
                 open & HGV_ARGS_OPEN_HI ? ')' : ']');
    else if (isfinite(lo))
        snprintf(buf, size, "a number %s %g", open & HGV_ARGS_OPEN_LO ? ">" : ">=", lo);
    else if (isfinite(hi))
        snprintf(buf, size, "a number %s %g", open & HGV_ARGS_OPEN_HI ? "<" : "<=", hi);
    else
        snprintf(buf, size, "a number");
}

/* Why a number out of a double's range was refused ("" otherwise). */
static const char *range_note(const char *s)
{
    double v;
    return hgv_units_number(s, &v) == -2
               ? " (outside the range of a double: magnitude 0 or 2.2250738585072014e-308 .. "
                 "1.7976931348623157e308)"
               : "";
}

/* A number filling the whole of s, read as the problem file reads one
 * (hgv_units_number: decimal, 0 or a normal double), in [lo, hi] less the
 * open ends. */
static int parse_number(const char *s, double lo, double hi, int open, double *out)
{
    double v;
    if (hgv_units_number(s, &v) || v < lo || v > hi) return 0;
    if ((open & HGV_ARGS_OPEN_LO && v == lo) || (open & HGV_ARGS_OPEN_HI && v == hi)) return 0;
    *out = v;
    return 1;
}

int hgv_args_number(hgv_args *a, const char *name, double lo, double hi, int open, double *out)
{
    if (!is(a, name, NULL)) return 0;
    const char *v = value(a);
    if (!v || parse_number(v, lo, hi, open, out)) return 1;
    char range[80];
    range_text(lo, hi, open, range, sizeof range);
    return hgv_args_fail(a, "%s takes %s, not '%s'%s", name, range, v, range_note(v));
}

int hgv_args_positional(hgv_args *a, const char **slot)
{
    const char *s = a->argv[a->i];
    if (s[0] == '-' && s[1]) return hgv_args_fail(a, "unknown option '%s'", s);
    if (*slot) return hgv_args_fail(a, "more than one problem file ('%s', '%s')", *slot, s);
    *slot = s;
    return 1;
}

int hgv_args_positional_list(hgv_args *a, const char **list, int *n)
{
    const char *s = a->argv[a->i];
    if (s[0] == '-' && s[1]) return hgv_args_fail(a, "unknown option '%s'", s);
    list[(*n)++] = s;
    return 1;
}

void hgv_args_parse(hgv_args *a, const char *cmd, int argc, char **argv, void (*usage)(FILE *out),
                    void (*one)(hgv_args *a, void *ctx), void *ctx)
{
    hgv_args_init(a, cmd, argc, argv, usage);
    while (hgv_args_next(a))
        one(a, ctx);
}

int hgv_args_end(hgv_args *a, int missing)
{
    if (a->rc >= 0) return a->rc;
    if (!missing) return -1;
    if (a->usage) a->usage(stderr);
    return a->rc = 2;
}

/* ---- problem-key overrides ------------------------------------------------ */

static hgv_cli_override *add_override(hgv_args *a, hgv_cli_overrides *ov, const char *opt, const char *text)
{
    if (ov->n == HGV_CLI_MAX_OVERRIDES) {
        hgv_args_fail(a, "more than %d problem-key options, at %s '%s'", HGV_CLI_MAX_OVERRIDES, opt, text);
        return NULL;
    }
    hgv_cli_override *o = &ov->o[ov->n++];
    o->option = opt;
    o->text = text;
    return o;
}

int hgv_args_override(hgv_args *a, const char *name, const char *key, hgv_cli_overrides *ov)
{
    if (!is(a, name, NULL)) return 0;
    const char *v = value(a);
    double x;
    if (!v) return 1;
    if (!parse_number(v, -INFINITY, INFINITY, HGV_ARGS_CLOSED, &x))
        return hgv_args_fail(a, "%s takes a decimal number (%s), not '%s'%s", name, key, v, range_note(v));
    hgv_cli_override *o = add_override(a, ov, name, v);
    if (o) {
        snprintf(o->key, sizeof o->key, "%s", key);
        o->value = x;
    }
    return 1;
}

int hgv_args_override_int(hgv_args *a, const char *name, const char *key, hgv_cli_overrides *ov)
{
    if (!is(a, name, NULL)) return 0;
    const char *v = value(a);
    long n;
    if (!v) return 1;
    if (hgv_units_integer(v, &n))
        return hgv_args_fail(a, "%s takes an integer in decimal digits (%s), not '%s'", name, key, v);
    hgv_cli_override *o = add_override(a, ov, name, v);
    if (o) {
        snprintf(o->key, sizeof o->key, "%s", key);
        o->value = (double)n;
    }
    return 1;
}

int hgv_args_set(hgv_args *a, const char *name, hgv_cli_overrides *ov)
{
    if (!is(a, name, NULL)) return 0;
    const char *v = value(a);
    if (!v) return 1;
    const char *eq = strchr(v, '=');
    size_t n = eq ? (size_t)(eq - v) : 0;
    if (!eq || n == 0 || n >= sizeof ov->o[0].key || !eq[1])
        return hgv_args_fail(a, "%s takes KEY=VALUE (a value as the problem file writes it), not '%s'", name, v);
    hgv_cli_override *o = add_override(a, ov, name, v);
    if (o) {
        memcpy(o->key, v, n);
        o->key[n] = '\0';
        o->value_text = eq + 1; /* read with the key's unit once the problem is known */
    }
    return 1;
}

hgv_status hgv_cli_overrides_apply(const hgv_cli_overrides *ov, hgv_problem *p, hgv_error *err)
{
    for (int k = 0; k < ov->n; k++) {
        const hgv_cli_override *o = &ov->o[k];
        double v = o->value;
        hgv_status st = o->value_text ? hgv_problem_parse_number(p, o->key, o->value_text, &v, err) : HGV_OK;
        if (st == HGV_OK) st = hgv_problem_set_number(p, o->key, v, err);
        if (st == HGV_OK) continue;
        size_t len = strlen(err->message); /* name the option too: the user typed that, not the key */
        snprintf(err->message + len, sizeof err->message - len, " (%s %s)", o->option, o->text);
        return st;
    }
    return HGV_OK;
}

hgv_status hgv_cli_read_problem(const char *path, const hgv_cli_overrides *ov, hgv_problem *p, hgv_error *err)
{
    hgv_status st = hgv_problem_read(path, p, err);
    return st == HGV_OK ? hgv_cli_overrides_apply(ov, p, err) : st;
}

int hgv_cli_run_problem(const char *cmd, const char *path, const hgv_cli_overrides *ov,
                        int (*run)(const void *args, const hgv_problem *p), const void *args)
{
    hgv_problem *p = calloc(1, sizeof *p); /* large: not on the stack */
    if (!p) return hgv_cli_nomem(cmd);
    hgv_error err;
    hgv_status st = hgv_cli_read_problem(path, ov, p, &err);
    int rc = st == HGV_OK ? run(args, p) : hgv_cli_fail(cmd, &err);
    free(p);
    return rc;
}

/* ---- outputs ----------------------------------------------------------------- */

int hgv_cli_check_outputs(const char *cmd, const hgv_cli_output *outs, int n)
{
    for (int k = 0; k < n; k++) {
        hgv_error err;
        if (!outs[k].path || hgv_path_check_output(outs[k].path, outs[k].kind, &err) == HGV_OK) continue;
        fprintf(stderr, "hgvopt %s: %s %s: %s (nothing was computed)\n", cmd, outs[k].option, outs[k].path,
                err.message);
        return hgv_status_exit_code(err.status);
    }
    return -1;
}

int hgv_cli_check_plot(const char *cmd)
{
    hgv_error err;
    if (hgv_plot_available(&err) == HGV_OK) return -1;
    fprintf(stderr, "hgvopt %s: cannot draw figures: %s (nothing was computed)\n", cmd, err.message);
    return hgv_status_exit_code(err.status);
}

/* ---- errors ------------------------------------------------------------------ */

const char *hgv_cli_hp_unused(const hgv_problem *p, hgv_method method, double tolerance)
{
    if (p->mesh_max_degree <= 0 || hgv_mesh_hp(method, tolerance, p->mesh_max_degree)) return NULL;
    if (!hgv_method_degree(method)) return "hp refinement is for Radau methods (--method radau-D)";
    if (!(tolerance > 0.0)) return "no mesh_tolerance, no refinement";
    return NULL; /* at most the method's degree: intervals only split, as asked */
}

int hgv_cli_fail(const char *cmd, const hgv_error *err)
{
    char buf[1200];
    hgv_error_format(err, buf, sizeof buf);
    fprintf(stderr, "hgvopt %s: %s\n", cmd, buf);
    return hgv_status_exit_code(err->status);
}

int hgv_cli_nomem(const char *cmd)
{
    fprintf(stderr, "hgvopt %s: out of memory\n", cmd);
    return hgv_status_exit_code(HGV_ERR_NOMEM);
}
