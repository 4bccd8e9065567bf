/* hgvopt (private) — a page of plot.c for figures that are not
 * trajectories (plot_study.c: sweep curves, footprint polygons). The page
 * runs on plot.c's PLplot session: its stream, palette, fonts, error
 * capture, atomic file and legend strip; the caller draws panels with the
 * helpers below, in the same style as the trajectory figures.
 *
 * Order inside the draw callback: hgv_plot_page_legend for every entry,
 * then hgv_plot_page_layout (sizes the legend strip and draws the title;
 * returns the panel area's right edge), then panels, then
 * hgv_plot_page_finish (draws the legend). Not thread-safe (PLplot). */
#ifndef HGV_PLOT_IMPL_H
#define HGV_PLOT_IMPL_H

#include "hgvopt/plot.h"

typedef struct hgv_plot_page hgv_plot_page;
typedef void (*hgv_plot_page_fn)(hgv_plot_page *pg, void *ctx);

/* Draw a page of o->width x o->height (o->title on top; o may be NULL)
 * with room for nlegend legend entries into path (.png, .pdf, .svg). */
hgv_status hgv_plot_page_render(const char *path, const hgv_plot_options *o, int nlegend,
                                hgv_plot_page_fn draw, void *ctx, hgv_error *err);

/* Legend entry in the line style of series i (colour and dash), or of the
 * dashed limit line when i < 0. text must live until the page is done. */
void hgv_plot_page_legend(hgv_plot_page *pg, const char *text, int series);
/* Size the legend strip, draw the title; the panel area is
 * [*x0, *x1] x [*y0, *y1] (normalised page coordinates). */
void hgv_plot_page_layout(hgv_plot_page *pg, double *x0, double *x1, double *y0, double *y1);
/* Axes with grid on viewport [x0, x1] x [y0, y1] showing [xlo, xhi] x
 * [ylo, yhi] (padded like the trajectory figures), with labels. */
void hgv_plot_page_axes(double x0, double x1, double y0, double y1, double xlo, double xhi, double ylo,
                        double yhi, int from_zero, const char *xlabel, const char *ylabel);
/* n points (x, y) in the style of series i (i < 0: the limit line), as
 * lines through the finite runs; markers too when marks is set. */
void hgv_plot_page_curve(int series, int n, const double *x, const double *y, int marks);
void hgv_plot_page_finish(hgv_plot_page *pg);

#endif
