/* hgvopt (private) — the plot module: plot.c and plot_study.c built as a
 * shared object of their own (hgvopt-plot.so, linked with PLplot), which
 * the library loads with dlopen the first time a figure function is called
 * (plot_load.c). A command that draws nothing never maps PLplot and its
 * dozen libraries.
 *
 * The module exports one symbol, HGV_PLOT_MODULE_SYMBOL: a table of the
 * figure functions. The loader refuses a table whose abi or size differ
 * from its own (a module from another build). */
#ifndef HGV_PLOT_MODULE_H
#define HGV_PLOT_MODULE_H

#include "hgvopt/plot.h"
#include "hgvopt/study.h"

#include <stddef.h>

/* Raise when a member is added, removed or changes type. */
#define HGV_PLOT_MODULE_ABI 1
#define HGV_PLOT_MODULE_SYMBOL "hgv_plot_module_table"
/* The module's file name: next to the program or library in the build
 * tree, in LIBDIR/hgvopt/ when installed. */
#define HGV_PLOT_MODULE_FILE "hgvopt-plot.so"

typedef struct {
    int abi;     /* HGV_PLOT_MODULE_ABI */
    size_t size; /* sizeof(hgv_plot_module) */
    void (*options_default)(hgv_plot_options *o);
    void (*options_problem)(hgv_plot_options *o, const hgv_problem *p);
    int (*boundaries)(const hgv_problem *p, int nlegs, const double *leg_end, hgv_plot_boundary *b);
    void (*zone_circle)(const hgv_zone *z, double R, int n, double *lon, double *lat);
    void (*waypoint_circle)(const hgv_waypoint *w, double R, int n, double *lon, double *lat);
    hgv_status (*format_of)(const char *path, hgv_plot_format *f, hgv_error *err);
    const char *(*format_ext)(hgv_plot_format f);
    hgv_plot_fn corridor, states, path, ground_track;
    const hgv_plot_figure *(*figures)(void);
    int (*limit_altitude)(const hgv_model *m, int quantity, double value, double v, double lift, double h_lo,
                          double h_hi, double *h);
    hgv_status (*study_plot)(const hgv_study *s, const hgv_study_record *recs, const char *out,
                             const char *ext, hgv_error *err);
} hgv_plot_module;

#endif
