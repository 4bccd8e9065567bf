/* hgvopt (private) — a page of plot.c for figures that are not
 * trajectories (plot_study.c: sweep curves, footprint polygons). The page
 * runs on plot.c's PLplot session: its stream, palette, fonts, error
 * capture, atomic file and legend strip; the caller draws panels with the
 * helpers below, in the same style as the trajectory figures.
 *
 * Order inside the draw callback: hgv_plot_page_legend* for every entry
 * and hgv_plot_page_note for every footnote, then hgv_plot_page_layout
 * (sizes the legend strip, raises the panels over the footnotes, draws the
 * title; returns the panel area), then panels, then hgv_plot_page_finish
 * (draws the legend and the footnotes). Not thread-safe (PLplot). */
#ifndef HGV_PLOT_IMPL_H
#define HGV_PLOT_IMPL_H

#include "hgvopt/plot.h"

#include <stddef.h>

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
/* The same in series i's colour with PLplot dash style `dash` (1 solid,
 * 2 short dashes, ...; 0: the series' own) and width times the series
 * width (i < 0: the foreground colour). */
void hgv_plot_page_lines(int series, int dash, double width, int n, const double *x, const double *y);
/* A marker on each finite point, in series i's colour (i < 0: the
 * foreground's), 1.6 mm in radius: shape 'o' a circle, '*' a disc, 's' a
 * square, 'x' a cross, 'd' a diamond filled white (2.4 mm to its corners);
 * drawn, not a font's glyph, so that it is centred. */
void hgv_plot_page_marks(int series, int n, const double *x, const double *y, char shape);
/* Legend entries: a symbol in series i's colour (i < 0: the foreground's);
 * a short-dashed line in series i's colour. */
void hgv_plot_page_legend_symbol(hgv_plot_page *pg, const char *text, int series, const char *symbol);
void hgv_plot_page_legend_dashed(hgv_plot_page *pg, const char *text, int series);
/* A footnote under the panels (before hgv_plot_page_layout, at most 3):
 * never over data. text must live until the page is done. */
void hgv_plot_page_note(hgv_plot_page *pg, const char *text);
void hgv_plot_page_finish(hgv_plot_page *pg);

/* ---- pure parts of the layout and style (tested in test_plot.c) ----------------- */

/* Series i's colour (0 .. 255 each) and PLplot dash style: twelve colours,
 * solid for series 0 .. 11 and long-dashed for 12 .. 23, so that 24 series
 * each have their own pair and two that share a colour differ in dash. */
void hgv_plot_series_style(int i, int rgb[3], int *dash);
/* The colour of quantity q's limit line (HGV_P_HEAT, HGV_P_QBAR, HGV_P_LOAD). */
void hgv_plot_limit_colour(int quantity, int rgb[3]);
/* Width [character heights] of the text PLplot draws for s (its escapes
 * #u, #d, #gX, ## and UTF-8 counted as glyphs; estimated by glyph class). */
double hgv_plot_text_width(const char *s);
/* Width of the legend strip (fraction of the page: 0.10 .. 0.21) for
 * entries whose widest is `width` character heights (hgv_plot_text_width)
 * at character height ht [mm] on a page page_w [mm] wide, with its line
 * sample and margins; *fit (<= 1) is the factor the text shrinks by to stay
 * inside it. */
double hgv_plot_legend_fit(double width, double ht, double page_w, double *fit);
/* The window [*wlo, *whi] of an axis of time spans from lo to hi [s]
 * (lo <= hi; else 0 .. 1): padded by 10 % of hi - lo, by at least 5 % of
 * max(|lo|, |hi|) and at least 1 s, so that spans a second long at
 * t = 100 s sit on a window ~10 s wide. */
void hgv_plot_span_window(double lo, double hi, double *wlo, double *whi);
/* Where a label len x h [mm] goes along line y(x) (n samples, NAN: gaps),
 * just under it: over a stretch of the line at least len long, running
 * left to right and straight to 0.35 h, the label's box (0.15 h .. 1.15 h
 * under the line, parallel to it) inside the window [xlo, xhi] x [ylo,
 * yhi], covering as few of the np points (px, py) as possible (those from
 * index nlight on, other labels, count 100 each), then the flattest. sx,
 * sy: mm per window unit. 1 and the box's centre (*cx, *cy) and the line's
 * direction (*dx, *dy), window units, or 0 when none fits. */
int hgv_plot_line_label(int n, const double *x, const double *y, double len, double h, double xlo, double xhi,
                        double ylo, double yhi, double sx, double sy, int np, int nlight, const double *px,
                        const double *py, double *cx, double *cy, double *dx, double *dy);

/* The sample of tr at time t [s] (tr's times increasing): sample k itself
 * where t is its time, else linear between the two around t. 1, or 0 when
 * t is not within tr's times. The corridor marks leg boundaries there. */
int hgv_plot_sample_at(const hgv_trajectory *tr, double t, hgv_sample *q);
/* Where a label w x h [mm] goes beside the point (x, y) of the window
 * [xlo, xhi] x [ylo, yhi] (sx, sy: mm per window unit): its box gap mm
 * from the point to the right, left, above, below or at one of the four
 * diagonals (in that order of preference), or anywhere up to 8 h from it
 * (box centres on a grid of h / 2), inside the window, covering as little
 * as possible: the obstacles px, py [0, nlight) are polylines (a
 * non-finite point breaks them) whose segments crossing the box count 1
 * each, those from nlight on points (other labels) that count 100 each,
 * in the box or, for a box away from the point, within h / 2 of the
 * leader line to it; then the nearest. Returns 1 for a box next to the
 * point, 2 for one away from it (worth a leader line), and its centre
 * (*cx, *cy), window units; 0 when no place is inside the window. */
int hgv_plot_point_label(double x, double y, double w, double h, double gap, double xlo, double xhi,
                         double ylo, double yhi, double sx, double sy, int np, int nlight, const double *px,
                         const double *py, double *cx, double *cy);
/* Labels in rows along an axis: label i, w[i] wide, centred at x[i] (taken
 * in the order given), moved to lie within [lo, hi] (*cx[i], its centre)
 * and put in the lowest of nrows rows where it keeps gap clear of the
 * labels put there before; row[i] = -1 when it fits in none or is wider
 * than hi - lo (an infinite w leaves a label out). Returns how many are
 * placed. */
int hgv_plot_label_rows(int n, const double *x, const double *w, double lo, double hi, double gap, int nrows,
                        double *cx, int *row);

#endif
