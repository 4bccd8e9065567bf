/* hgvopt — command-line entry point: dispatch to a subcommand. */
#include "commands.h"
#include "hgvopt/status.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const hgv_cli_command commands[] = {
    {"check", "validate a problem file without running it", hgv_cmd_check},
    {"simulate", "fly the heuristic guidance laws of a problem file with RK4", hgv_cmd_simulate},
    {"solve", "compute the optimal trajectory of a problem file's [solve] section", hgv_cmd_solve},
    {"sensitivity", "derivatives of the optimum with respect to model parameters (KKT, UMFPACK)", hgv_cmd_sensitivity},
    {"plot", "draw the standard figures of earlier simulate / solve outputs (PNG, PDF, SVG)", hgv_cmd_plot},
    {"sweep", "solve a problem over a grid of values of its keys (warm-started, parallel, sharded)", hgv_cmd_sweep},
    {"footprint", "the boundary of the reachable end points under the path limits (a polygon)", hgv_cmd_footprint},
    {"compare", "fly every heuristic law and the optimum under the same limits, tabulated", hgv_cmd_compare},
    {"gas", "gas properties (Kn, Re, density against USSA76) on an altitude grid or a trajectory", hgv_cmd_gas},
    {"merge", "join the shards of a sweep, footprint or comparison into one table", hgv_cmd_merge},
    {NULL, NULL, NULL},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt COMMAND [OPTIONS] PROBLEM\n\ncommands:\n");
    for (const hgv_cli_command *c = commands; c->name; c++) fprintf(out, "  %-12s %s\n", c->name, c->summary);
    fprintf(out, "\n'hgvopt COMMAND --help' describes a command's options.\n"
                 "exit codes: 0 success, 1 not converged or recheck failed, 2 bad input,\n"
                 "            3 file I/O error, 4 out of memory, 5 non-finite model value,\n"
                 "            6 infeasible, 7 iteration limit, 8 solver failure, 9 internal error\n");
}

int main(int argc, char **argv)
{
    /* MUMPS orders large systems with SCOTCH, whose threads make the
     * ordering, and so the iterates, differ from run to run (HGV-A1 on
     * N = 800 from the straight line: 90 or 91 iterations). One thread
     * makes a run repeatable; a value the user set is kept. */
    setenv("SCOTCH_PTHREAD_NUMBER", "1", 0);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("hgvopt 0.1.0\n");
        return 0;
    }
    for (const hgv_cli_command *c = commands; c->name; c++)
        if (!strcmp(argv[1], c->name)) return c->run(argc - 1, argv + 1);
    fprintf(stderr, "hgvopt: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
