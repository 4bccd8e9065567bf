/* Option parsing and error reporting shared by the hgvopt subcommands.
 *
 * A command walks its argv with hgv_args_next (or hgv_args_parse) and
 * offers the current argument to the matchers in turn. A matcher returns 1
 * when the argument was its option (its value taken, a->i advanced past it)
 * and 0 when not. A missing or bad value prints one line
 *     hgvopt CMD: MESSAGE (see hgvopt CMD --help)
 * and sets a->rc to the exit code 2, which ends the walk; --help prints the
 * usage on stdout and sets a->rc to 0. So a parse is
 *
 *     static void one(hgv_args *g, void *ctx) {
 *         my_args *a = ctx;
 *         (void)(hgv_args_help(g) || hgv_args_quiet(g, &a->quiet) ||
 *                hgv_args_string(g, "--json", NULL, &a->json) || ... ||
 *                hgv_args_positional(g, &a->problem));
 *     }
 *     hgv_args g;
 *     hgv_args_parse(&g, "solve", argc, argv, usage, one, &a);
 *     int rc = hgv_args_end(&g, !a.problem); // >= 0: exit with it
 *
 * Values of problem keys given on the command line (--intervals N, --set
 * KEY=VALUE) are not checked here: they are collected as overrides and set
 * with hgv_problem_set_number once the problem is read, so the problem
 * file's own rule for the key applies and a bad value names the key. */
#ifndef HGV_CLI_ARGS_H
#define HGV_CLI_ARGS_H

#include "base/path.h"
#include "hgvopt/problem.h"
#include "hgvopt/status.h"

#include <stdio.h>

typedef struct {
    const char *cmd; /* "solve", ...: for messages */
    int argc;
    char **argv;
    int i;                    /* index of the current argument */
    int rc;                   /* -1 while fine, else the exit code */
    void (*usage)(FILE *out); /* --help, and a missing positional argument */
} hgv_args;

void hgv_args_init(hgv_args *a, const char *cmd, int argc, char **argv, void (*usage)(FILE *out));
/* The next argument, or NULL at the end or once a->rc is set. */
const char *hgv_args_next(hgv_args *a);

/* Print "hgvopt CMD: MESSAGE (see hgvopt CMD --help)", set a->rc = 2;
 * returns 1 (the argument is consumed). */
int hgv_args_fail(hgv_args *a, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* --help / -h: the usage on stdout, a->rc = 0. */
int hgv_args_help(hgv_args *a);
/* The option name (or alias, may be NULL) without a value: *flag = 1. */
int hgv_args_flag(hgv_args *a, const char *name, const char *alias, int *flag);
/* --quiet / -q. */
int hgv_args_quiet(hgv_args *a, int *quiet);
/* An option with a string value. */
int hgv_args_string(hgv_args *a, const char *name, const char *alias, const char **out);
/* An integer in [lo, hi] filling the whole value. */
int hgv_args_int(hgv_args *a, const char *name, const char *alias, long lo, long hi, int *out);
/* A finite number in [lo, hi] filling the whole value; the bounds marked in
 * open (HGV_ARGS_OPEN_LO | HGV_ARGS_OPEN_HI) are excluded; an infinite
 * bound is no bound. */
enum { HGV_ARGS_CLOSED = 0, HGV_ARGS_OPEN_LO = 1, HGV_ARGS_OPEN_HI = 2 };
int hgv_args_number(hgv_args *a, const char *name, double lo, double hi, int open, double *out);
/* Anything else: an unknown option (starting with '-') is an error; else
 * the argument goes to *slot, once (a second one is an error). */
int hgv_args_positional(hgv_args *a, const char **slot);
/* An unknown option is an error; else the argument is appended to list[*n]
 * (list holds argc entries). */
int hgv_args_positional_list(hgv_args *a, const char **list, int *n);
/* hgv_args_init, then every argument to one(a, ctx), until the end or an
 * error. */
void hgv_args_parse(hgv_args *a, const char *cmd, int argc, char **argv, void (*usage)(FILE *out),
                    void (*one)(hgv_args *a, void *ctx), void *ctx);
/* Ends a parse: a->rc when set, else the usage on stderr and 2 when
 * missing (a required positional argument is absent), else -1. */
int hgv_args_end(hgv_args *a, int missing);

/* ---- problem-key overrides ---------------------------------------------- */

#define HGV_CLI_MAX_OVERRIDES 24

typedef struct {
    const char *option; /* "--intervals", "--set" */
    const char *text;   /* the argument as given, for messages */
    char key[96];       /* "section.key" */
    double value;       /* SI */
    const char *value_text; /* --set: VALUE as a problem file writes it ("1.5 MW/m2"), or NULL */
} hgv_cli_override;

typedef struct {
    int n;
    hgv_cli_override o[HGV_CLI_MAX_OVERRIDES];
} hgv_cli_overrides;

/* Option name NUMBER sets problem key key (SI value). */
int hgv_args_override(hgv_args *a, const char *name, const char *key, hgv_cli_overrides *ov);
/* The same for an integer key (solve.intervals): decimal digits only. */
int hgv_args_override_int(hgv_args *a, const char *name, const char *key, hgv_cli_overrides *ov);
/* Option name KEY=VALUE sets any numeric problem key; VALUE is read as the
 * problem file reads it (a unit for dimensional keys). */
int hgv_args_set(hgv_args *a, const char *name, hgv_cli_overrides *ov);
/* The message of a bad --method. */
#define HGV_CLI_METHOD_HELP "--method takes trapezoidal, hermite-simpson, hermite-simpson-mean, radau-1 .. radau-12 or radau (radau-4)"

/* Set the overrides in p in command-line order (hgv_problem_set_number);
 * on a bad one, err names the key and, in its message, the option. */
hgv_status hgv_cli_overrides_apply(const hgv_cli_overrides *ov, hgv_problem *p, hgv_error *err);

/* Read the problem file path into p and set the overrides in it. */
hgv_status hgv_cli_read_problem(const char *path, const hgv_cli_overrides *ov, hgv_problem *p,
                                hgv_error *err);
/* A command's body: read the problem (hgv_cli_read_problem) and return
 * run(args, p), or report why it cannot be read. The exit code. */
int hgv_cli_run_problem(const char *cmd, const char *path, const hgv_cli_overrides *ov,
                        int (*run)(const void *args, const hgv_problem *p), const void *args);

/* ---- outputs ----------------------------------------------------------------- */

/* An output a command was asked for: the option that named it, its path
 * (NULL: not asked for) and whether it is a file or a directory. */
typedef struct {
    const char *option; /* "--json", "--out", ... */
    const char *path;
    hgv_path_kind kind;
} hgv_cli_output;

/* Before anything is read or computed: can every output of outs[n] be
 * written (path.h, hgv_path_check_output)? -1 when so; else prints
 * "hgvopt CMD: OPTION PATH: why" and returns 3 (README, exit codes). */
int hgv_cli_check_outputs(const char *cmd, const hgv_cli_output *outs, int n);

/* Before anything is computed, for a command that will draw figures: does
 * the plot module load (plot.h, hgv_plot_available)? -1 when so; else
 * prints "hgvopt CMD: cannot draw figures: why" and returns 3. */
int hgv_cli_check_plot(const char *cmd);

/* Why p's mesh_max_degree is not used with `method` and `tolerance` (the
 * solve's), or NULL when it is used or unset (hgv_mesh_hp). */
const char *hgv_cli_hp_unused(const hgv_problem *p, hgv_method method, double tolerance);

/* ---- errors ----------------------------------------------------------------- */

/* Print "hgvopt CMD: " and the formatted error record; its exit code. */
int hgv_cli_fail(const char *cmd, const hgv_error *err);
/* Print "hgvopt CMD: out of memory"; the exit code of HGV_ERR_NOMEM. */
int hgv_cli_nomem(const char *cmd);

#endif
