/* The hgvopt subcommands. Each returns the process exit code. */
#ifndef HGV_CLI_COMMANDS_H
#define HGV_CLI_COMMANDS_H

#include "hgvopt/plot.h"

typedef struct {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv); /* argv[0] is the subcommand name */
} hgv_cli_command;

int hgv_cmd_check(int argc, char **argv);
int hgv_cmd_simulate(int argc, char **argv);
int hgv_cmd_solve(int argc, char **argv);
int hgv_cmd_sensitivity(int argc, char **argv);
int hgv_cmd_plot(int argc, char **argv);
int hgv_cmd_sweep(int argc, char **argv);
int hgv_cmd_merge(int argc, char **argv);
int hgv_cmd_footprint(int argc, char **argv);
int hgv_cmd_compare(int argc, char **argv);
int hgv_cmd_gas(int argc, char **argv);

/* Write the standard figure set (hgv_plot_figures) of n series to
 * DIR/NAME.EXT, creating DIR; prints "wrote PATH" unless quiet (cmd_plot.c). */
hgv_status hgv_cli_plot_standard(const char *dir, hgv_plot_format fmt, const hgv_plot_series *s, int n,
                                 const hgv_plot_options *o, int quiet, hgv_error *err);

#endif
