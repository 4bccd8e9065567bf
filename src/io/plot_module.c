/* hgvopt — the plot module's one exported symbol (plot_module.h): the
 * table of plot.c's and plot_study.c's public functions. Built into
 * hgvopt-plot.so only, with every other symbol hidden. */
#include "io/plot_module.h"

__attribute__((visibility("default"))) extern const hgv_plot_module hgv_plot_module_table;

const hgv_plot_module hgv_plot_module_table = {
    HGV_PLOT_MODULE_ABI,
    sizeof(hgv_plot_module),
    hgv_plot_options_default,
    hgv_plot_options_problem,
    hgv_plot_boundaries,
    hgv_plot_zone_circle,
    hgv_plot_waypoint_circle,
    hgv_plot_format_of,
    hgv_plot_format_ext,
    hgv_plot_corridor,
    hgv_plot_states,
    hgv_plot_path,
    hgv_plot_ground_track,
    hgv_plot_figures,
    hgv_plot_limit_altitude,
    hgv_study_plot,
};
