/* What the study commands (sweep, footprint, compare) share: their common
 * options, the progress line, running a study and writing its outputs. */
#ifndef HGV_CLI_STUDY_CLI_H
#define HGV_CLI_STUDY_CLI_H

#include "args.h"
#include "hgvopt/study.h"

#include <stdio.h>

typedef struct {
    const char *cmd; /* "sweep", ... for messages */
    const char *problem;
    const char *out;             /* --out DIR (required) */
    int jobs;                    /* -j N */
    int shard, nshards;          /* --shard K/N */
    int chain;                   /* --chain L (-1: the command's default) */
    hgv_cli_overrides overrides; /* --intervals N: problem keys, set once it is read */
    const char *method, *guess;
    int quiet, no_recheck, warm_multipliers, no_warm_multipliers, trajectories, no_plots;
    int solve_every_point, imply_infeasible; /* study.infer: SOLVE_ALL / INFEASIBLE */
} hgv_study_cli;

void hgv_study_cli_init(hgv_study_cli *a, const char *cmd);

/* The common option (or --help, or the problem) at the current argument of
 * g (args.h): 1 when it was one (a bad value sets g->rc), else 0 (the
 * caller's own, or unknown). */
int hgv_study_cli_option(hgv_study_cli *a, hgv_args *g);
/* End a parse: the exit code of an error or a missing problem (with the
 * usage) or --out, else -1. */
int hgv_study_cli_check(const hgv_study_cli *a, hgv_args *g);

/* --shard K/N (1 <= K <= N <= 100000) at the current argument of g, as
 * hgv_study_cli_option: 1 when it was (a bad value sets g->rc), else 0. */
int hgv_study_cli_shard(hgv_args *g, int *shard, int *nshards);
/* HGVOPT_STOP_AFTER (tests: each process stops after n solved points), 0 when unset. */
long hgv_study_cli_stop_after(void);

/* The options every command's --help lists. */
void hgv_study_cli_help(FILE *out);

/* Build the study of a command from its problem (the command-line
 * overrides set in it). */
typedef hgv_status (*hgv_study_cli_build)(hgv_study *s, const hgv_problem *p, const hgv_study_cli *a,
                                          void *ctx, hgv_error *err);

/* Read the problem, set the overrides, check that it has a [solve] section
 * when need_solve says why (NULL: not needed), build the study, apply the
 * common options and run it (hgv_study_cli_run). Returns the exit code. */
int hgv_study_cli_main(const hgv_study_cli *a, const char *need_solve, hgv_study_cli_build build, void *ctx);

/* Apply --method / --guess / --no-recheck / --no-warm-multipliers to s of
 * problem p (a guess file is read and checked against p here, before
 * anything is written). The exit code of a bad value (2; 3 for a guess
 * file that cannot be read), -1 ok. */
int hgv_study_cli_apply(const hgv_study_cli *a, hgv_study *s, const hgv_problem *p);

/* Run s (shard, jobs, resume) into a->out with a progress line on stderr,
 * then write the outputs from every record in a->out. Returns the exit
 * code: 0 done (whatever the points' statuses), 1 stopped early
 * (HGVOPT_STOP_AFTER), 2 bad input, 3 file I/O, others per status.h. */
int hgv_study_cli_run(const hgv_study_cli *a, const hgv_study *s, const hgv_problem *p);

/* Write the outputs of a study kind (tables, summary, plots) from its
 * records into out; prints a table on stdout unless quiet. Exit code. */
int hgv_study_cli_outputs(const char *cmd, const hgv_study *s, const hgv_study_record *recs, const char *out,
                          int quiet, int no_plots);

/* The terminal table of each study kind (cmd_sweep.c, cmd_footprint.c, cmd_compare.c). */
void hgv_cli_sweep_print(const hgv_study *s, const hgv_study_record *recs);
void hgv_cli_footprint_print(const hgv_study *s, const hgv_study_record *recs);
void hgv_cli_compare_print(const hgv_study *s, const hgv_study_record *recs);

#endif
