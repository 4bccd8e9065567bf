/* Figures of trajectories with PLplot (plot.h).
 *
 * Each figure is drawn on a PLplot stream of its own (plmkstrm ... plend1),
 * into FILE.PID.tmp, checked whole, synced and renamed over FILE
 * (base/atomic.h) once PLplot has closed it. PLplot's
 * errors: plabort() messages go into the stream's plsError buffer instead
 * of stderr; plexit() — which would print and exit(), forbidden in the
 * library — is intercepted by an exit handler that longjmps back to
 * render() (PLplot's own documented hook, plsexit, can only run code
 * before the exit). Before PLplot starts, everything it could fail on
 * fatally is checked here: the device exists and the file can be created.
 *
 * Layout: all positions are normalised page coordinates; the series
 * legend sits in a strip right of the panels so that it never hides data. */
#include "hgvopt/plot.h"
#include "hgvopt/dynamics.h"
#include "io/plot_impl.h"
#include "base/alloc.h"
#include "base/atomic.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)  /* [deg/rad] */
#define CORRIDOR_POINTS 240 /* speeds at which the corridor's limit lines are solved */

/* ---- style: colour map 0 ------------------------------------------------------ */

enum { C_BG, C_FG, C_GRID, C_HEAT, C_QBAR, C_LOAD, C_HEAT_FILL, C_QBAR_FILL, C_LOAD_FILL, C_LIMIT, C_SERIES };
#define NSERIES_COLOURS 12
/* r, g, b, alpha. Series: twelve colours, each pair more than 30 CIE76
 * units apart and each more than 25 from the three limit colours, L* 32 ..
 * 71 so that a thin line shows on white (test_plot.c checks it):
 * Okabe-Ito's blue, vermillion, bluish green and orange; Paul Tol's
 * magenta, olive and wine; ColorBrewer's violet, green, brown and pink; a
 * grey. Series 12 .. 23 repeat them long-dashed (hgv_plot_series_style),
 * so that 24 series each have a colour-and-dash of their own. */
static const double palette[C_SERIES + NSERIES_COLOURS][4] = {
    {255, 255, 255, 1.0}, {0, 0, 0, 1.0},       {215, 215, 215, 1.0},  {180, 0, 0, 1.0},
    {40, 40, 150, 1.0},   {0, 100, 0, 1.0},     {240, 120, 120, 0.22}, {110, 130, 230, 0.22},
    {90, 170, 90, 0.20},  {0, 0, 0, 1.0},       {0, 114, 178, 1.0},    {213, 94, 0, 1.0},
    {0, 158, 115, 1.0},   {152, 78, 163, 1.0},  {230, 159, 0, 1.0},    {110, 110, 110, 1.0},
    {238, 51, 119, 1.0},  {153, 153, 51, 1.0},  {136, 34, 85, 1.0},    {77, 175, 74, 1.0},
    {140, 81, 10, 1.0},   {247, 129, 191, 1.0},
};
#define SERIES_WIDTH 2.2 /* line widths [PLplot width units] */
#define LIMIT_WIDTH 2.4
#define AXIS_WIDTH 1.2

/* Layout [normalised page coordinates]: panels in [AREA_X0, x1] x
 * [AREA_Y0, AREA_Y1], the title above, the legend strip right of x1, as
 * wide as its longest entry needs (hgv_plot_legend_fit), at least
 * LEGEND_MIN_W and at most LEGEND_MAX_W of the page (the text shrinks
 * instead). Footnotes (hgv_plot_page_note) go under the panels, which then
 * start NOTE_H higher per line. Text: CHAR_SCALE times PLplot's default
 * height; at 1200 x 900 that makes tick labels ~ 16 px high. */
#define AREA_X0 0.10
#define AREA_Y0 0.095
#define AREA_Y1 0.915
#define CHAR_SCALE 0.9
#define LEGEND_TEXT 0.9
#define LEGEND_MIN_W 0.10
#define LEGEND_MAX_W 0.21
#define NOTE_H 0.03
#define NOTE_TEXT 0.75
#define MAX_NOTES 3
/* Windows of time spans (hgv_plot_span_window): 10 % of the spans' reach on
 * each side, at least 5 % of the largest |time| (so that one instant at
 * t = 100 s shows on 95 .. 105 s, not on a window a second wide), at least
 * 1 s. */
#define SPAN_PAD 0.10
#define SPAN_MIN_REL 0.05
#define SPAN_MIN_ABS 1.0
#define MARK_MM 1.6     /* radius of the page markers (hgv_plot_page_marks) */
/* Leg boundaries: thin lines on the time axes, labels BOUNDARY_TEXT times
 * the text height in at most BOUNDARY_ROWS rows above the top panels (the
 * room under the title). */
#define BOUNDARY_WIDTH 1.1
#define BOUNDARY_TEXT 0.8
#define BOUNDARY_ROWS 2
/* Labels beside a point (hgv_plot_point_label): next to it, else at most
 * POINT_LABEL_REACH label heights away. */
#define POINT_LABEL_REACH 8.0
#define LEGEND_LINE 1.8 /* line sample, character heights */
#define LEGEND_BOX 2.4  /* the box's margins and the gap before the text, character heights */

/* PLplot line styles of the dozens of series: solid, then long dashes
 * (PLplot's 3; the limit lines use 2, short dashes), then the rest. */
static const int dash_of_dozen[8] = {1, 3, 4, 5, 6, 7, 8, 2};

static int series_colour(int i)
{
    return C_SERIES + i % NSERIES_COLOURS;
}
static int series_style(int i)
{
    return dash_of_dozen[(i / NSERIES_COLOURS) % 8];
}

void hgv_plot_series_style(int i, int rgb[3], int *dash)
{
    for (int k = 0; k < 3; k++)
        rgb[k] = (int)palette[series_colour(i)][k];
    *dash = series_style(i);
}

void hgv_plot_limit_colour(int quantity, int rgb[3])
{
    int c = quantity == HGV_P_HEAT ? C_HEAT : quantity == HGV_P_QBAR ? C_QBAR : C_LOAD;
    for (int k = 0; k < 3; k++)
        rgb[k] = (int)palette[c][k];
}

/* ---- options and formats --------------------------------------------------------- */

void hgv_plot_options_default(hgv_plot_options *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 0; i < HGV_NP; i++)
        o->limit[i] = INFINITY;
    o->corridor_lift = NAN;
    o->target_lon[0] = o->target_lat[0] = -INFINITY;
    o->target_lon[1] = o->target_lat[1] = INFINITY;
    o->width = 1200;
    o->height = 900;
}

void hgv_plot_options_problem(hgv_plot_options *o, const hgv_problem *p)
{
    memcpy(o->limit, p->limit, sizeof o->limit);
    o->model = &p->model;
    o->target_lon[0] = p->xf[HGV_X_THETA].lo, o->target_lon[1] = p->xf[HGV_X_THETA].hi;
    o->target_lat[0] = p->xf[HGV_X_PHI].lo, o->target_lat[1] = p->xf[HGV_X_PHI].hi;
    o->zones = p->zones;
    o->nzones = p->nzones;
    o->waypoints = p->waypoints;
    o->nwaypoints = p->nwaypoints;
    o->planet_radius = p->model.planet.radius;
}

int hgv_plot_boundaries(const hgv_problem *p, int nlegs, const double *leg_end, hgv_plot_boundary *b)
{
    int named = p && hgv_problem_nlegs(p) == nlegs;
    for (int k = 0; k + 1 < nlegs; k++) {
        b[k].t = leg_end[k];
        b[k].name = !named               ? NULL
                    : k < p->nwaypoints  ? p->waypoints[k].name
                    : k + 1 < p->nphases ? p->phases[k + 1].name
                                         : NULL;
    }
    return nlegs > 1 ? nlegs - 1 : 0;
}

static const char *const format_ext[] = {"png", "pdf", "svg"};
static const char *const format_device[] = {"pngcairo", "pdfcairo", "svg"};

const char *hgv_plot_format_ext(hgv_plot_format f)
{
    return format_ext[f];
}

hgv_status hgv_plot_format_of(const char *path, hgv_plot_format *f, hgv_error *err)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    for (int k = 0; dot && k < 3; k++) {
        const char *a = dot + 1, *b = format_ext[k];
        while (*a && tolower((unsigned char)*a) == *b)
            a++, b++;
        if (!*a && !*b) {
            *f = (hgv_plot_format)k;
            return HGV_OK;
        }
    }
    return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                         "%s: the plot file name must end in .png, .pdf or .svg", path ? path : "(null)");
}

/* ---- one figure being drawn --------------------------------------------------------- */

typedef struct {
    const hgv_plot_series *s;
    int n;
    hgv_plot_options o;
    double *xs, *ys; /* scratch of ncap points, allocated before PLplot starts */
    int ncap;
    /* legend: up to n + LEGEND_EXTRA entries (series, then limit lines, target) */
    int nleg;
    PLINT *leg_opt, *leg_colour, *leg_style, *leg_tcolour, *leg_sym_colour, *leg_sym_number;
    PLFLT *leg_width, *leg_sym_scale;
    const char **leg_text, **leg_sym;
    char limit_text[HGV_NP][96], region_text[HGV_NP][128], note_text[192];
    /* footnotes under the panels (hgv_plot_page_note) */
    const char *notes[MAX_NOTES];
    int nnotes;
    /* layout (layout()): panels in [AREA_X0, x1] x [y0, AREA_Y1], the legend strip from legend_x0 */
    double x1, y0, legend_x0, legend_scale, legend_spacing, legend_line;
    /* every series' leg boundaries in time order (figure_init), and scratch
     * for laying their labels out: lay[3 nmarks], rows[nmarks] */
    struct boundary_mark *marks;
    int nmarks;
    double *lay;
    int *rows;
} figure;

/* A leg boundary of series `series` at time t [s] and its label. */
typedef struct boundary_mark {
    double t;
    int series;
    char text[HGV_NAME_LEN + 16];
} boundary_mark;
#define LEGEND_EXTRA 4

typedef double (*value_fn)(const hgv_plot_series *s, const hgv_sample *q);

static double v_time(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->t;
}
static double v_alt(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->x[HGV_X_H] / 1e3;
}
static double v_speed(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->x[HGV_X_V] / 1e3;
}
static double v_gamma(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->x[HGV_X_GAMMA] * DEG;
}
static double v_lon(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->x[HGV_X_THETA] * DEG;
}
static double v_lat(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->x[HGV_X_PHI] * DEG;
}
static double v_bank(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->u[HGV_U_BANK] * DEG;
}
static double v_heat(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->path[HGV_P_HEAT] / 1e6;
}
static double v_qbar(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->path[HGV_P_QBAR] / 1e3;
}
static double v_load(const hgv_plot_series *s, const hgv_sample *q)
{
    (void)s;
    return q->path[HGV_P_LOAD];
}
/* C_L, or alpha in degrees */
static double v_lift(const hgv_plot_series *s, const hgv_sample *q)
{
    return q->u[HGV_U_LIFT] * (s->lift_is_alpha ? DEG : 1.0);
}

typedef struct {
    double lo, hi;
} range;

static range data_range(const figure *f, value_fn v)
{
    range r = {INFINITY, -INFINITY};
    for (int i = 0; i < f->n; i++)
        for (int k = 0; k < f->s[i].traj->n; k++) {
            double y = v(&f->s[i], &f->s[i].traj->s[k]);
            if (!isfinite(y)) continue;
            if (y < r.lo) r.lo = y;
            if (y > r.hi) r.hi = y;
        }
    if (r.lo > r.hi) r.lo = 0.0, r.hi = 1.0; /* nothing finite to show */
    return r;
}

/* r widened by frac of its span on both sides (never below 0 when
 * from_zero), and opened up when it is a single value. */
static range padded(range r, double frac, int from_zero)
{
    double span = r.hi - r.lo;
    /* an event landing leaves h ~ -1e-13 m: that is still "from zero" */
    int at_zero = from_zero && r.lo >= -1e-9 * (span > 0 ? span : 1.0);
    if (at_zero) r.lo = 0.0, span = r.hi;
    if (!(span > 1e-9 * (fabs(r.lo) + fabs(r.hi)) && span > 1e-300)) {
        double d = fabs(r.hi) > 0 ? 0.1 * fabs(r.hi) : 1.0;
        return (range){at_zero ? 0.0 : r.lo - d, r.hi + d};
    }
    return (range){at_zero ? 0.0 : r.lo - frac * span, r.hi + frac * span};
}

/* ---- drawing primitives ---------------------------------------------------------- */

/* The finite runs of (x, y): a lone finite point as a dot. */
static void draw_runs(int n, const PLFLT *x, const PLFLT *y)
{
    for (int i = 0; i < n;) {
        while (i < n && !(isfinite(x[i]) && isfinite(y[i])))
            i++;
        int j = i;
        while (j < n && isfinite(x[j]) && isfinite(y[j]))
            j++;
        if (j - i >= 2) plline(j - i, x + i, y + i);
        if (j - i == 1) plpoin(1, x + i, y + i, 17);
        i = j;
    }
}

static void draw_series(figure *f, int i, value_fn vx, value_fn vy)
{
    const hgv_plot_series *s = &f->s[i];
    for (int k = 0; k < s->traj->n; k++) {
        f->xs[k] = vx(s, &s->traj->s[k]);
        f->ys[k] = vy(s, &s->traj->s[k]);
    }
    plcol0(series_colour(i));
    pllsty(series_style(i));
    plwidth(SERIES_WIDTH);
    draw_runs(s->traj->n, f->xs, f->ys);
    pllsty(1);
}

/* Largest "nice" step (1, 2 or 5 times a power of ten) that puts at most
 * nmax intervals on span. */
static double nice_step(double span, double nmax)
{
    double raw = span / (nmax > 1.0 ? nmax : 1.0), p = pow(10.0, floor(log10(raw)));
    return raw <= p ? p : raw <= 2 * p ? 2 * p : raw <= 5 * p ? 5 * p : 10 * p;
}

/* Major tick steps for a viewport [x0, x1] x [y0, y1], so that small
 * panels get fewer labels instead of overlapping ones: along x a label of
 * 4 glyphs (~0.8 character heights each) and 1.3 heights of space per
 * tick, at most 10 ticks; along y (labels written horizontally) 2.2
 * heights per tick, at most 7. */
static void tick_steps(double x0, double x1, double y0, double y1, range wx, range wy, double *xs, double *ys)
{
    PLFLT def, ht, px0, px1, py0, py1;
    plgchr(&def, &ht); /* [mm] */
    plgspa(&px0, &px1, &py0, &py1);
    *xs = nice_step(wx.hi - wx.lo, fmin(10.0, (x1 - x0) * (px1 - px0) / (4.5 * ht)));
    *ys = nice_step(wy.hi - wy.lo, fmin(7.0, (y1 - y0) * (py1 - py0) / (2.2 * ht)));
}

/* Glyphs of the widest y tick label: ticks at multiples of step in wy,
 * printed with as many decimals as the step has. */
static int widest_tick(range wy, double step)
{
    int decimals = step < 1.0 ? (int)ceil(-log10(step) - 1e-9) : 0, widest = 1;
    for (double v = ceil(wy.lo / step) * step; v <= wy.hi + 1e-9 * step; v += step) {
        char buf[64];
        int n = snprintf(buf, sizeof buf, "%.*f", decimals, fabs(v) < 0.5 * step ? 0.0 : v);
        if (n > widest) widest = n;
    }
    return widest;
}

/* Axes box with grid on viewport [x0, x1] x [y0, y1] showing window wx x wy.
 * xticks: 0 omits the x tick labels (a panel stacked above another).
 * Returns the distance [character heights] at which the y-axis label
 * clears the tick labels. Labels of up to 5 digits are written out
 * (PLplot's default switches to "(x10^k)" above 4, which collides with a
 * neighbouring panel). */
static double draw_axes(double x0, double x1, double y0, double y1, range wx, range wy, int xticks)
{
    double xstep, ystep;
    tick_steps(x0, x1, y0, y1, wx, wy, &xstep, &ystep);
    plsxax(5, 0);
    plsyax(5, 0);
    plvpor(x0, x1, y0, y1);
    plwind(wx.lo, wx.hi, wy.lo, wy.hi);
    plcol0(C_GRID);
    plwidth(0.8);
    plbox("g", xstep, 0, "g", ystep, 0);
    plcol0(C_FG);
    plwidth(AXIS_WIDTH);
    plbox(xticks ? "bcnst" : "bcst", xstep, 0, "bcnstv", ystep, 0);
    return fmax(3.6, 0.8 * widest_tick(wy, ystep) + 1.5); /* ~0.8 heights per glyph, 1.5 of gap */
}

/* Axis labels; the y label at ydisp character heights left of the axis. */
static void axis_labels(const char *xlabel, const char *ylabel, double ydisp)
{
    plcol0(C_FG);
    if (xlabel) plmtex("b", 3.0, 0.5, 0.5, xlabel);
    if (ylabel) plmtex("l", ydisp, 0.5, 0.5, ylabel);
}

/* Horizontal dashed line y = value across window wx. */
static void draw_limit(range wx, double value, int colour)
{
    PLFLT x[2] = {wx.lo, wx.hi}, y[2] = {value, value};
    plcol0(colour);
    pllsty(2);
    plwidth(LIMIT_WIDTH);
    plline(2, x, y);
    pllsty(1);
}

static void page_title(const figure *f)
{
    if (!f->o.title || !*f->o.title) return;
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(C_FG);
    /* PLplot cannot measure a string: estimate its width from the character
     * height (an average glyph is ~0.6 of it), centre a title wider than the
     * panels on the page, and shrink one wider than the page. */
    double scale = 1.05, def, ht, xmin, xmax, ymin, ymax;
    plschr(0.0, scale);
    plgchr(&def, &ht);
    plgspa(&xmin, &xmax, &ymin, &ymax);
    double width = 0.6 * ht * (double)strlen(f->o.title) / (xmax - xmin); /* of the page */
    double x = 0.5 * (AREA_X0 + f->x1);
    if (width > f->x1 - AREA_X0) x = 0.5;
    if (width > 0.96) plschr(0.0, scale * 0.96 / width);
    plptex(x, 0.965, 1.0, 0.0, 0.5, f->o.title);
    plschr(0.0, CHAR_SCALE);
}

/* ---- the legend --------------------------------------------------------------------- */

static void legend_add(figure *f, const char *text, int colour, int style, double width)
{
    int k = f->nleg++;
    f->leg_opt[k] = PL_LEGEND_LINE;
    f->leg_colour[k] = colour;
    f->leg_tcolour[k] = C_FG;
    f->leg_style[k] = style;
    f->leg_width[k] = width;
    f->leg_text[k] = text;
    f->leg_sym[k] = "";
    f->leg_sym_colour[k] = colour, f->leg_sym_number[k] = 1, f->leg_sym_scale[k] = 1.0;
}

/* An entry drawn as one symbol (a UTF-8 glyph) in colour. */
static void legend_add_symbol(figure *f, const char *text, int colour, const char *symbol)
{
    legend_add(f, text, colour, 1, 1.0);
    f->leg_opt[f->nleg - 1] = PL_LEGEND_SYMBOL;
    f->leg_sym[f->nleg - 1] = symbol;
}

static void legend_series(figure *f)
{
    for (int i = 0; i < f->n; i++)
        if (f->s[i].label && *f->s[i].label)
            legend_add(f, f->s[i].label, series_colour(i), series_style(i), SERIES_WIDTH);
}

/* Width of the text PLplot draws for s, in character heights: the DejaVu
 * Sans advance widths (em) of its glyphs (lower case each, digits 0.636,
 * capitals ~0.72, '#' 0.838, blanks and punctuation ~0.32 .. 0.39, anything
 * else 0.65), 1.42 character heights per em (measured on the cairo drivers).
 * Escapes #u / #d (super-, subscript) draw none, #gX one Greek letter,
 * ## one '#'. */
double hgv_plot_text_width(const char *s)
{
    static const double lower[26] = {.613, .635, .550, .635, .615, .352, .635, .634, .278,
                                     .278, .579, .278, .974, .634, .612, .635, .635, .411,
                                     .521, .392, .634, .592, .818, .592, .592, .525};
    double em = 0.0;
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (s[0] == '#' && s[1] && strchr("ud", s[1]))
            s++;
        else if (s[0] == '#' && s[1] == 'g' && s[2])
            s += 2, em += 0.65;
        else if (s[0] == '#' && s[1] == '#')
            s++, em += 0.838;
        else if ((c & 0xC0) == 0x80)
            continue; /* a UTF-8 continuation byte */
        else if (c >= 'a' && c <= 'z')
            em += lower[c - 'a'];
        else if (isdigit(c))
            em += 0.636;
        else if (c == 'I')
            em += 0.295;
        else if (c == 'M' || c == 'W')
            em += 0.93;
        else if (isupper(c))
            em += 0.72;
        else if (c == '#')
            em += 0.838;
        else if (strchr(" .,:;'!|", c))
            em += 0.32;
        else if (strchr("-()/[]", c))
            em += 0.39;
        else
            em += 0.65;
    }
    return 1.42 * em;
}

double hgv_plot_legend_fit(double width, double ht, double page_w, double *fit)
{
    double text = ht * LEGEND_TEXT, line = LEGEND_LINE * text, glyphs = text * fmax(width, 1.0);
    double w = fmin(fmax((line + LEGEND_BOX * text + glyphs) / page_w, LEGEND_MIN_W), LEGEND_MAX_W);
    *fit = fmin(1.0, (w * page_w - line - LEGEND_BOX * text) / glyphs);
    return w;
}

/* Size the legend strip from the entries collected so far (call after the
 * last legend_add, before drawing): hgv_plot_legend_fit; with more rows
 * than fit (2 character heights each), the text shrinks instead. Notes
 * raise the panels' bottom. */
static void layout(figure *f)
{
    PLFLT def, ht, x0, x1, y0, y1;
    double longest = 1.0;
    for (int k = 0; k < f->nleg; k++)
        longest = fmax(longest, hgv_plot_text_width(f->leg_text[k]));
    plschr(0.0, CHAR_SCALE);
    plgchr(&def, &ht); /* [mm] */
    plgspa(&x0, &x1, &y0, &y1);
    double fit, w = hgv_plot_legend_fit(longest, ht, x1 - x0, &fit);
    f->y0 = AREA_Y0 + NOTE_H * f->nnotes;
    /* rows: text_spacing counts unscaled character heights; one more for the box's margins */
    double spacing = fmin(2.0, (AREA_Y1 - f->y0) * (y1 - y0) / ht / (f->nleg + 1.0));
    fit = fmin(fit, spacing / 2.0);
    f->legend_x0 = 0.995 - w;
    f->x1 = f->nleg ? f->legend_x0 - 0.02 : 0.97;
    f->legend_scale = LEGEND_TEXT * fit;
    f->legend_spacing = spacing;
    f->legend_line = LEGEND_LINE * ht * LEGEND_TEXT / (w * (x1 - x0));
}

/* The footnotes, under the panels' x labels, left-aligned with the panels. */
static void notes_draw(const figure *f)
{
    if (f->nnotes == 0) return;
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(C_FG);
    plschr(0.0, CHAR_SCALE * NOTE_TEXT);
    for (int k = 0; k < f->nnotes; k++)
        plptex(AREA_X0 - 0.05, 0.022 + NOTE_H * (f->nnotes - 1 - k), 1.0, 0.0, 0.0, f->notes[k]);
    plschr(0.0, CHAR_SCALE);
}

/* The legend in its strip, top-aligned. */
static void legend_draw(const figure *f)
{
    if (f->nleg == 0) return;
    PLFLT w, h;
    plschr(0.0, CHAR_SCALE);
    plvpor(f->legend_x0, 0.995, f->y0, AREA_Y1);
    plwind(0.0, 1.0, 0.0, 1.0);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, 0.0, 0.0, f->legend_line, C_BG, C_FG, 1,
             0, 0, f->nleg, f->leg_opt, 0.7, f->legend_scale, f->legend_spacing, 0.0, f->leg_tcolour,
             f->leg_text, NULL, NULL, NULL, NULL, f->leg_colour, f->leg_style, f->leg_width,
             f->leg_sym_colour, f->leg_sym_scale, f->leg_sym_number, f->leg_sym);
}

/* ---- leg boundaries ---------------------------------------------------------------- */

/* mm per window unit of window wx x wy on viewport [x0, x1] x [y0, y1]. */
static void mm_per_unit(double x0, double x1, double y0, double y1, range wx, range wy, double *sx,
                        double *sy)
{
    PLFLT mx0, mx1, my0, my1;
    plgspa(&mx0, &mx1, &my0, &my1);
    *sx = (x1 - x0) * (mx1 - mx0) / (wx.hi - wx.lo);
    *sy = (y1 - y0) * (my1 - my0) / (wy.hi - wy.lo);
}

/* The leader from the point (x, y) to the nearest point of its label's box
 * w x h [mm] centred at (mx, my) [mm from the window's corner]: its end,
 * (*qx, *qy) [mm from the point]. */
static void leader_end(double mx, double my, double w, double h, double x0, double y0, double *qx, double *qy)
{
    double bx = mx - x0, by = my - y0;
    *qx = fmin(fmax(0.0, bx - 0.5 * w), bx + 0.5 * w), *qy = fmin(fmax(0.0, by - 0.5 * h), by + 0.5 * h);
}

/* Points over the box len x h [mm] centred at (cx, cy) along direction (ux,
 * uy) [mm], 1.1 len x 1.2 h, appended to the obstacles px, py (at most cap):
 * later labels keep off it. */
static void box_obstacles(double cx, double cy, double ux, double uy, double len, double h, double sx,
                          double sy, double *px, double *py, int *np, int cap)
{
    double nx = uy, ny = -ux;
    int steps = (int)ceil(2.0 * len / h);
    for (int i = 0; i <= steps && *np < cap; i++)
        for (int j = -1; j <= 1 && *np < cap; j++) {
            double ax = ((double)i / steps - 0.5) * 1.1 * len, ay = j * 0.6 * h;
            px[*np] = cx + (ax * ux + ay * nx) / sx, py[*np] = cy + (ax * uy + ay * ny) / sy, ++*np;
        }
}

/* The diamond marker ('d') at (x, y) as obstacles: its centre, corners and
 * the middles of its edges, all within its 1.5 MARK_MM, so inside the gap a
 * label keeps from its own marker (point_name). */
static void diamond_obstacles(double x, double y, double sx, double sy, double *px, double *py, int *np,
                              int cap)
{
    static const double at[9][2] = {{0, 0},   {1, 0},    {-1, 0},   {0, 1},    {0, -1},
                                    {.5, .5}, {.5, -.5}, {-.5, .5}, {-.5, -.5}};
    for (int k = 0; k < 9 && *np < cap; k++, ++*np)
        px[*np] = x + 1.5 * MARK_MM * at[k][0] / sx, py[*np] = y + 1.5 * MARK_MM * at[k][1] / sy;
}

/* The name text of a marker at (x, y) of window wx x wy (sx, sy: mm per
 * unit; ht: the text height [mm]) where hgv_plot_point_label finds room,
 * in colour, with a thin leader line from the marker when it stands away
 * from it; its box joins the obstacles px, py (np of cap; nlight of them
 * the polylines of the data). */
static void point_name(const char *text, double x, double y, int colour, range wx, range wy, double sx,
                       double sy, double ht, double *px, double *py, int *np, int nlight, int cap)
{
    double len = ht * (hgv_plot_text_width(text) + 0.4), hh = 1.4 * ht, cx, cy;
    int away = hgv_plot_point_label(x, y, len, hh, 1.5 * MARK_MM + 0.4, wx.lo, wx.hi, wy.lo, wy.hi, sx, sy,
                                    *np, nlight, px, py, &cx, &cy);
    if (!away) return;
    plcol0(colour);
    if (away > 1) { /* from the marker's edge to the nearest point of the box [mm from the marker] */
        double qx, qy;
        leader_end((cx - x) * sx, (cy - y) * sy, len, hh, 0.0, 0.0, &qx, &qy);
        double r = hypot(qx, qy), a = 1.5 * MARK_MM / r;
        PLFLT lx[2] = {x + a * qx / sx, x + qx / sx}, ly[2] = {y + a * qy / sy, y + qy / sy};
        plwidth(BOUNDARY_WIDTH);
        plline(2, lx, ly);
        for (int i = 0, n = (int)ceil(r / MARK_MM); i <= n && *np < cap; i++) /* later labels keep off it */
            px[*np] = lx[0] + (lx[1] - lx[0]) * i / n, py[*np] = ly[0] + (ly[1] - ly[0]) * i / n, ++*np;
    }
    plptex(cx, cy, 1.0, 0.0, 0.5, text);
    box_obstacles(cx, cy, 1.0, 0.0, len, hh, sx, sy, px, py, np, cap);
}

/* The boundaries inside window wx as thin short-dashed vertical lines across
 * wy, in their series' colours, under the data. */
static void boundary_lines(const figure *f, range wx, range wy)
{
    plwidth(BOUNDARY_WIDTH);
    pllsty(2);
    for (int k = 0; k < f->nmarks; k++) {
        PLFLT x[2] = {f->marks[k].t, f->marks[k].t}, y[2] = {wy.lo, wy.hi};
        if (!(x[0] >= wx.lo && x[0] <= wx.hi)) continue;
        plcol0(series_colour(f->marks[k].series));
        plline(2, x, y);
    }
    pllsty(1);
}

/* The boundaries' labels in rows just above the top edge of a time panel
 * [x0, x1] (page units) showing wx: off the data, under the title, each
 * centred on its line where there is room (hgv_plot_label_rows). */
static void boundary_names_above(const figure *f, double x0, double x1, range wx)
{
    PLFLT def, ht, mx0, mx1, my0, my1;
    if (f->nmarks == 0) return;
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plschr(0.0, CHAR_SCALE * BOUNDARY_TEXT);
    plgchr(&def, &ht); /* [mm] */
    plgspa(&mx0, &mx1, &my0, &my1);
    double *x = f->lay, *w = x + f->nmarks, *cx = w + f->nmarks;
    for (int k = 0; k < f->nmarks; k++) { /* outside the window: no room, no label */
        int in = f->marks[k].t >= wx.lo && f->marks[k].t <= wx.hi;
        x[k] = x0 + (x1 - x0) * (f->marks[k].t - wx.lo) / (wx.hi - wx.lo);
        w[k] = in ? (hgv_plot_text_width(f->marks[k].text) + 0.4) * ht / (mx1 - mx0) : INFINITY;
    }
    hgv_plot_label_rows(f->nmarks, x, w, x0, x1, 0.5 * ht / (mx1 - mx0), BOUNDARY_ROWS, cx, f->rows);
    double step = 1.3 * ht / (my1 - my0); /* a row of text, page units */
    for (int k = 0; k < f->nmarks; k++) {
        if (f->rows[k] < 0) continue;
        plcol0(series_colour(f->marks[k].series));
        plptex(cx[k], AREA_Y1 + (0.8 + f->rows[k]) * step, 1.0, 0.0, 0.5, f->marks[k].text);
    }
    plschr(0.0, CHAR_SCALE);
}

/* ---- panels ------------------------------------------------------------------------ */

/* A panel: y against x for every series, optionally with a limit line. */
typedef struct {
    value_fn x, y;
    const char *xlabel, *ylabel;
    int xticks;    /* draw x tick labels */
    int from_zero; /* y axis starts at 0 */
    double limit;  /* drawn dashed when finite (in the plotted unit) */
    double xpad;   /* x margin, fraction of the data's span (time axes: 0) */
} panel;

/* The window of a panel: the data (and its limit), y padded by 6 %. */
static void panel_window(const figure *f, const panel *p, range *wx, range *wy)
{
    range ry = data_range(f, p->y);
    if (isfinite(p->limit)) {
        if (p->limit > ry.hi) ry.hi = p->limit;
        if (p->limit < ry.lo) ry.lo = p->limit;
    }
    *wx = padded(data_range(f, p->x), p->xpad, 0);
    *wy = padded(ry, 0.06, p->from_zero);
}

/* The panel on window wx x wy. */
static void draw_panel_in(figure *f, const panel *p, double x0, double x1, double y0, double y1, range wx,
                          range wy)
{
    double ydisp = draw_axes(x0, x1, y0, y1, wx, wy, p->xticks);
    axis_labels(p->xticks ? p->xlabel : NULL, p->ylabel, ydisp);
    if (p->x == v_time) boundary_lines(f, wx, wy);
    for (int i = 0; i < f->n; i++)
        draw_series(f, i, p->x, p->y);
    if (isfinite(p->limit)) draw_limit(wx, p->limit, C_LIMIT);
}

/* The panel on its own window; returns the window's x range. */
static range draw_panel(figure *f, const panel *p, double x0, double x1, double y0, double y1)
{
    range wx, wy;
    panel_window(f, p, &wx, &wy);
    draw_panel_in(f, p, x0, x1, y0, y1, wx, wy);
    return wx;
}

/* The legend entry of the boundary lines of the time axes, in the first
 * marked series' colour. */
static void legend_boundaries(figure *f)
{
    if (f->nmarks) legend_add(f, "phase boundary", series_colour(f->marks[0].series), 2, BOUNDARY_WIDTH);
}

/* ---- figures ---------------------------------------------------------------------- */

/* Path quantity q at altitude h, speed v, level flight, lift control `lift`,
 * zero bank, from the model's own dynamics (no second copy of a formula). */
static double path_at(const hgv_model *m, int q, double h, double v, double lift)
{
    double x[HGV_NX] = {0}, u[HGV_NU] = {lift, 0.0}, xdot[HGV_NX], path[HGV_NP];
    x[HGV_X_H] = h;
    x[HGV_X_V] = v;
    hgv_dynamics_eval_d(m, x, u, xdot, path);
    return path[q];
}

/* The mean lift control over every sample of the ns series. */
static double mean_lift(const hgv_plot_series *s, int ns)
{
    double sum = 0.0;
    long n = 0;
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < s[i].traj->n; k++)
            if (isfinite(s[i].traj->s[k].u[HGV_U_LIFT])) sum += s[i].traj->s[k].u[HGV_U_LIFT], n++;
    return n ? sum / (double)n : 0.0;
}

/* One limit line of the corridor, solved at CORRIDOR_POINTS speeds. */
typedef struct {
    PLFLT v[CORRIDOR_POINTS + 2];    /* speed [km/s]; 2 more to close the shaded polygon */
    PLFLT h[CORRIDOR_POINTS];        /* line altitude [km], NAN where the limit is not reached */
    PLFLT band[CORRIDOR_POINTS + 2]; /* top of the region where the limit is exceeded [km] */
} limit_line;

/* Line where quantity q reaches its limit over window wx [km/s] x wy [km].
 * The band is the line where it exists, the window bottom where the limit
 * holds down to the ground, the window top where it is exceeded everywhere. */
static void corridor_line(const figure *f, int q, double lift, range wx, range wy, limit_line *l)
{
    for (int k = 0; k < CORRIDOR_POINTS; k++) {
        double v = wx.lo + (wx.hi - wx.lo) * k / (CORRIDOR_POINTS - 1), h;
        l->v[k] = v;
        l->h[k] = NAN;
        l->band[k] = wy.lo;
        if (!(v > 0.0)) continue;
        if (hgv_plot_limit_altitude(f->o.model, q, f->o.limit[q], 1e3 * v, lift, 1e3 * wy.lo, 1e3 * wy.hi,
                                    &h))
            l->h[k] = l->band[k] = h / 1e3;
        else if (path_at(f->o.model, q, 1e3 * wy.hi, 1e3 * v, lift) > f->o.limit[q])
            l->band[k] = wy.hi;
    }
    l->v[CORRIDOR_POINTS] = wx.hi, l->band[CORRIDOR_POINTS] = wy.lo; /* close along the bottom */
    l->v[CORRIDOR_POINTS + 1] = wx.lo, l->band[CORRIDOR_POINTS + 1] = wy.lo;
}

/* " C_L = 0.250" or " alpha = 30.0 deg": the lift control a limit line is drawn at. */
static void lift_text(const figure *f, double lift, char *buf, size_t size)
{
    if (hgv_aero_control_is_alpha(&f->o.model->vehicle.aero))
        snprintf(buf, size, " #ga = %.1f#uo#d", lift * DEG);
    else
        snprintf(buf, size, " C#dL#u = %.3f", lift);
}

/* Legend entry and region label of quantity q's limit line. */
static void corridor_texts(figure *f, int q)
{
    static const char *const legend[HGV_NP] = {"heat flux %.3g MW/m#u2#d", "dyn. pressure %.3g kPa",
                                               "load factor %.3g g"};
    static const char *const region[HGV_NP] = {"heat flux > %.3g MW/m#u2#d", "dyn. pressure > %.3g kPa",
                                               "load factor > %.3g g"};
    static const double unit[HGV_NP] = {1e6, 1e3, 1.0};
    snprintf(f->region_text[q], sizeof f->region_text[q], region[q], f->o.limit[q] / unit[q]);
    snprintf(f->limit_text[q], sizeof f->limit_text[q], legend[q], f->o.limit[q] / unit[q]);
}

/* The footnote saying at which lift control the lines that depend on it
 * are drawn: the load factor's always (L and D grow with it), the heat
 * flux's only in the Shuttle's heating model; "" when neither is shown. */
static void corridor_note(figure *f, const int *shown, double lift)
{
    int heat = shown[HGV_P_HEAT] && f->o.model->vehicle.heating.kind == HGV_HEATING_SHUTTLE;
    int load = shown[HGV_P_LOAD];
    f->note_text[0] = '\0';
    if (!heat && !load) return;
    char at[48];
    lift_text(f, lift, at, sizeof at);
    snprintf(f->note_text, sizeof f->note_text, "%s%s%s line%s: level flight, zero bank,%s (%s)",
             heat ? "heat-flux" : "", heat && load ? " and " : "", load ? "load-factor" : "",
             heat && load ? "s" : "", at,
             isfinite(f->o.corridor_lift) ? "as set" : "the trajectories' mean lift control");
    f->notes[f->nnotes++] = f->note_text;
}

int hgv_plot_line_label(int n, const double *x, const double *y, double len, double h, double xlo, double xhi,
                        double ylo, double yhi, double sx, double sy, int np, int nlight, const double *px,
                        const double *py, double *cx, double *cy, double *dx, double *dy)
{
    double best = INFINITY, W = (xhi - xlo) * sx, H = (yhi - ylo) * sy;
#define PX(k) ((x[k] - xlo) * sx)
#define PY(k) ((y[k] - ylo) * sy)
    for (int i = 0; i + 1 < n; i++) {
        if (!(isfinite(x[i]) && isfinite(y[i]))) continue;
        int j = i;
        double run = 0.0;
        while (j + 1 < n && isfinite(x[j + 1]) && isfinite(y[j + 1]) && run < len)
            run += hypot(PX(j + 1) - PX(j), PY(j + 1) - PY(j)), j++;
        if (run < len) continue;
        double ax = PX(i), ay = PY(i), bx = PX(j), by = PY(j), c = hypot(bx - ax, by - ay);
        if (!(c > 0.5 * len) || bx <= ax) continue; /* folded back, or running right to left */
        double ux = (bx - ax) / c, uy = (by - ay) / c, nx = uy, ny = -ux; /* along; below (ny < 0) */
        int straight = 1;
        for (int k = i + 1; k < j && straight; k++)
            straight = fabs((PX(k) - ax) * nx + (PY(k) - ay) * ny) <= 0.35 * h;
        double mx = 0.5 * (ax + bx) + 0.65 * h * nx, my = 0.5 * (ay + by) + 0.65 * h * ny; /* box centre */
        int inside = 1;
        for (int e = 0; e < 4 && inside; e++) { /* the box's corners in the window */
            double qx = mx + (e & 1 ? 0.5 : -0.5) * c * ux + (e & 2 ? 0.5 : -0.5) * h * nx;
            double qy = my + (e & 1 ? 0.5 : -0.5) * c * uy + (e & 2 ? 0.5 : -0.5) * h * ny;
            inside = qx >= 0.0 && qx <= W && qy >= 0.0 && qy <= H;
        }
        if (!straight || !inside) continue;
        double hits = 0.0;
        for (int q = 0; q < np; q++) {
            double rx = (px[q] - xlo) * sx - mx, ry = (py[q] - ylo) * sy - my;
            if (fabs(rx * ux + ry * uy) <= 0.5 * c && fabs(rx * nx + ry * ny) <= 0.5 * h)
                hits += q < nlight ? 1 : 100;
        }
        double score = hits * 1e3 + fabs(uy); /* clear of data first, then the flattest stretch */
        if (score < best) {
            best = score;
            *cx = xlo + mx / sx, *cy = ylo + my / sy, *dx = ux / sx, *dy = uy / sy;
        }
    }
#undef PX
#undef PY
    return isfinite(best);
}

/* The label of region q written along its line, just under it (the side
 * where the limit is exceeded), in the line's colour, where
 * hgv_plot_line_label finds room; its box then joins the obstacles px, py
 * for the next label. */
static void region_label(figure *f, int q, const limit_line *l, range wx, range wy, int colour, double *px,
                         double *py, int *np, int nlight, int cap)
{
    PLFLT def, ht;
    double sx, sy;
    plschr(0.0, CHAR_SCALE * 0.85);
    plgchr(&def, &ht); /* [mm] */
    mm_per_unit(AREA_X0, f->x1, f->y0, AREA_Y1, wx, wy, &sx, &sy);
    double len = ht * (hgv_plot_text_width(f->region_text[q]) + 0.5);
    double h = 1.8 * ht; /* room for sub- and superscripts */
    double cx = NAN, cy = NAN, dx = NAN, dy = NAN;
    if (hgv_plot_line_label(CORRIDOR_POINTS, l[q].v, l[q].h, len, h, wx.lo, wx.hi, wy.lo, wy.hi, sx, sy, *np,
                            nlight, px, py, &cx, &cy, &dx, &dy)) {
        plcol0(colour);
        plptex(cx, cy, dx, dy, 0.5, f->region_text[q]); /* centred on (cx, cy), along the line */
        box_obstacles(cx, cy, dx * sx, dy * sy, len, h, sx, sy, px, py, np, cap); /* later labels keep off */
    }
    plschr(0.0, CHAR_SCALE);
}

/* Every series' (vx, vy), at most cap points evenly spread, for the labels
 * to avoid; with breaks, a NAN after each series, so that the points read
 * as one polyline per series (hgv_plot_point_label). */
static int series_points(const figure *f, value_fn vx, value_fn vy, double *px, double *py, int cap,
                         int breaks)
{
    long total = 0;
    int np = 0;
    for (int i = 0; i < f->n; i++)
        total += f->s[i].traj->n;
    if (breaks) cap -= f->n;
    long stride = total / cap + 1;
    for (int i = 0; i < f->n; i++) {
        for (int k = 0; k < f->s[i].traj->n && np < cap; k += (int)stride) {
            px[np] = vx(&f->s[i], &f->s[i].traj->s[k]), py[np] = vy(&f->s[i], &f->s[i].traj->s[k]);
            np++;
        }
        if (breaks) px[np] = py[np] = NAN, np++;
    }
    return np;
}

/* Each boundary's point on the corridor as a diamond in its series' colour
 * and its name beside it, where it covers the fewest flights, lines and
 * names (hgv_plot_point_label; px, py: np obstacles of cap, the first
 * nlight the data's and the limit lines' polylines), which markers, names
 * and leader lines then join: the region labels, placed after them (they
 * have the length of their lines to choose from), keep off them. */
static void corridor_boundaries(figure *f, range wx, range wy, double *px, double *py, int *np, int nlight,
                                int cap)
{
    PLFLT def, ht;
    double sx, sy, *v = f->lay, *h = v + f->nmarks;
    mm_per_unit(AREA_X0, f->x1, f->y0, AREA_Y1, wx, wy, &sx, &sy);
    plvpor(AREA_X0, f->x1, f->y0, AREA_Y1);
    plwind(wx.lo, wx.hi, wy.lo, wy.hi);
    for (int k = 0; k < f->nmarks; k++) { /* the markers first: no name covers any of them */
        const boundary_mark *m = &f->marks[k];
        hgv_sample q;
        v[k] = h[k] = NAN;
        if (!hgv_plot_sample_at(f->s[m->series].traj, m->t, &q)) continue;
        v[k] = v_speed(&f->s[m->series], &q), h[k] = v_alt(&f->s[m->series], &q);
        hgv_plot_page_marks(m->series, 1, &v[k], &h[k], 'd');
        diamond_obstacles(v[k], h[k], sx, sy, px, py, np, cap);
    }
    plschr(0.0, CHAR_SCALE * 0.85);
    plgchr(&def, &ht); /* [mm] */
    for (int k = 0; k < f->nmarks; k++)
        if (isfinite(v[k]))
            point_name(f->marks[k].text, v[k], h[k], series_colour(f->marks[k].series), wx, wy, sx, sy, ht,
                       px, py, np, nlight, cap);
    plschr(0.0, CHAR_SCALE);
}

static void draw_corridor(figure *f)
{
    static const int line_colour[HGV_NP] = {C_HEAT, C_QBAR, C_LOAD},
                     fill_colour[HGV_NP] = {C_HEAT_FILL, C_QBAR_FILL, C_LOAD_FILL}, style[HGV_NP] = {2, 3, 4};
    limit_line line[HGV_NP];
    int shown[HGV_NP];
    range wx = padded(data_range(f, v_speed), 0.04, 1);
    range wy = padded(data_range(f, v_alt), 0.06, 1);
    double lift = isfinite(f->o.corridor_lift) ? f->o.corridor_lift : mean_lift(f->s, f->n);
    legend_series(f);
    for (int q = 0; q < HGV_NP; q++) {
        shown[q] = f->o.model && isfinite(f->o.limit[q]);
        if (!shown[q]) continue;
        corridor_texts(f, q);
        legend_add(f, f->limit_text[q], line_colour[q], style[q], LIMIT_WIDTH);
    }
    if (f->nmarks) legend_add_symbol(f, "phase boundary", series_colour(f->marks[0].series), "◇");
    if (f->o.model) corridor_note(f, shown, lift);
    layout(f);
    page_title(f);
    plvpor(AREA_X0, f->x1, f->y0, AREA_Y1);
    plwind(wx.lo, wx.hi, wy.lo, wy.hi);
    for (int q = 0; q < HGV_NP; q++) { /* shading first, under everything */
        if (!shown[q]) continue;
        corridor_line(f, q, lift, wx, wy, &line[q]);
        plcol0(fill_colour[q]);
        plfill(CORRIDOR_POINTS + 2, line[q].v, line[q].band);
    }
    double ydisp = draw_axes(AREA_X0, f->x1, f->y0, AREA_Y1, wx, wy, 1);
    axis_labels("speed V [km/s]", "altitude h [km]", ydisp);
    for (int q = 0; q < HGV_NP; q++) {
        if (!shown[q]) continue;
        plcol0(line_colour[q]);
        pllsty(style[q]);
        plwidth(LIMIT_WIDTH);
        draw_runs(CORRIDOR_POINTS, line[q].v, line[q].h);
        pllsty(1);
    }
    for (int i = 0; i < f->n; i++)
        draw_series(f, i, v_speed, v_alt);
    int cap = f->ncap < 4000 + 2 * HGV_NP * CORRIDOR_POINTS ? f->ncap : 4000 + 2 * HGV_NP * CORRIDOR_POINTS;
    int breaks = f->nmarks > 0; /* the boundaries' names avoid lines, not points (the regions' as ever) */
    int np = series_points(f, v_speed, v_alt, f->xs, f->ys,
                           cap - 2 * HGV_NP * CORRIDOR_POINTS - breaks * HGV_NP, breaks);
    for (int q = 0; q < HGV_NP; q++) { /* the lines are obstacles too */
        for (int k = 0; shown[q] && k < CORRIDOR_POINTS; k++)
            f->xs[np] = line[q].v[k], f->ys[np] = line[q].h[k], np++;
        if (breaks && shown[q]) f->xs[np] = f->ys[np] = NAN, np++;
    }
    int nlight = np; /* the points after these, of labels placed, weigh 100 times more */
    corridor_boundaries(f, wx, wy, f->xs, f->ys, &np, nlight, cap); /* first: names stay near their points */
    int order[HGV_NP] = {0, 1, 2};
    for (int a = 0; a < HGV_NP; a++) /* the longest label first: it has the fewest places */
        for (int b = a + 1; b < HGV_NP; b++)
            if (hgv_plot_text_width(f->region_text[order[b]]) >
                hgv_plot_text_width(f->region_text[order[a]])) {
                int t = order[a];
                order[a] = order[b], order[b] = t;
            }
    for (int a = 0; a < HGV_NP; a++) /* labels last, on top, where no flight is */
        if (shown[order[a]])
            region_label(f, order[a], line, wx, wy, line_colour[order[a]], f->xs, f->ys, &np, nlight, cap);
    notes_draw(f);
    legend_draw(f);
}

static void draw_states(figure *f)
{
    int alpha = f->s[0].lift_is_alpha;
    legend_series(f);
    legend_boundaries(f);
    layout(f);
    /* two equal columns, the right one shifted by room for its y labels;
     * the bottom row is taller: it holds the two control panels */
    double gap = 0.095, w = 0.5 * (f->x1 - AREA_X0 - gap);
    double lx0 = AREA_X0, lx1 = AREA_X0 + w, rx0 = f->x1 - w, rx1 = f->x1;
    double top0 = 0.575, bot1 = 0.49, mid = 0.5 * (f->y0 + bot1);
    panel alt = {v_time, v_alt, NULL, "altitude h [km]", 1, 1, INFINITY, 0.0};
    panel spd = {v_time, v_speed, NULL, "speed V [km/s]", 1, 0, INFINITY, 0.0};
    panel gam = {v_time, v_gamma, "time [s]", "flight-path angle #gg [deg]", 1, 0, INFINITY, 0.0};
    panel lift = {v_time, v_lift, NULL, alpha ? "#ga [deg]" : "C#dL#u", 0, 0, INFINITY, 0.0};
    panel bank = {v_time, v_bank, "time [s]", "bank #gs [deg]", 1, 0, INFINITY, 0.0};
    page_title(f);
    range lw = draw_panel(f, &alt, lx0, lx1, top0, AREA_Y1),
          rw = draw_panel(f, &spd, rx0, rx1, top0, AREA_Y1);
    draw_panel(f, &gam, lx0, lx1, f->y0, bot1);
    draw_panel(f, &lift, rx0, rx1, mid + 0.012, bot1);
    draw_panel(f, &bank, rx0, rx1, f->y0, mid - 0.012);
    boundary_names_above(f, lx0, lx1, lw);
    boundary_names_above(f, rx0, rx1, rw);
    legend_draw(f);
}

static void draw_path(figure *f)
{
    const double unit[HGV_NP] = {1e6, 1e3, 1.0};
    panel p[HGV_NP] = {
        {v_time, v_heat, NULL, "heat flux [MW/m#u2#d]", 0, 1, INFINITY, 0.0},
        {v_time, v_qbar, NULL, "dyn. pressure [kPa]", 0, 1, INFINITY, 0.0},
        {v_time, v_load, "time [s]", "load factor [g]", 1, 1, INFINITY, 0.0},
    };
    int any = 0;
    for (int q = 0; q < HGV_NP; q++) {
        p[q].limit = f->o.limit[q] / unit[q];
        any |= isfinite(p[q].limit);
    }
    legend_series(f);
    if (any) legend_add(f, "limit", C_LIMIT, 2, LIMIT_WIDTH);
    legend_boundaries(f);
    layout(f);
    page_title(f);
    double h = (AREA_Y1 - f->y0) / 3.0;
    range wx = {0.0, 1.0};
    for (int q = 0; q < HGV_NP; q++) {
        double top = AREA_Y1 - q * h;
        range w = draw_panel(f, &p[q], AREA_X0, f->x1, top - h + 0.035, top);
        if (q == 0) wx = w;
    }
    boundary_names_above(f, AREA_X0, f->x1, wx);
    legend_draw(f);
}

/* A circle of ~7 px radius around world point (x, y) of the window wx x wy
 * shown on viewport [x0, x1] x [y0, y1] (PLplot's own symbols sit a little
 * off centre with the cairo drivers). */
static void end_marker(const figure *f, double x, double y, range wx, range wy, double x0, double x1,
                       double y0, double y1)
{
    enum { N = 33 };
    PLFLT cx[N], cy[N];
    double rx = 7.0 / f->o.width * (wx.hi - wx.lo) / (x1 - x0),
           ry = 7.0 / f->o.height * (wy.hi - wy.lo) / (y1 - y0);
    for (int k = 0; k < N; k++) {
        cx[k] = x + rx * cos(2.0 * M_PI * k / (N - 1));
        cy[k] = y + ry * sin(2.0 * M_PI * k / (N - 1));
    }
    plline(N, cx, cy);
}

/* 1 when the options give a target on the ground track (a finite bound). */
static int has_target(const figure *f)
{
    for (int k = 0; k < 2; k++)
        if (isfinite(f->o.target_lon[k]) || isfinite(f->o.target_lat[k])) return 1;
    return 0;
}

/* The target's bounds [deg], dashed, clipped to the window: a line for each
 * finite bound across the other coordinate's span (a box when all four are
 * finite), or a ringed cross where both coordinates are fixed. */
static void draw_target(const figure *f, range wx, range wy, double x0, double x1, double y0, double y1)
{
    double lon[2] = {f->o.target_lon[0] * DEG, f->o.target_lon[1] * DEG};
    double lat[2] = {f->o.target_lat[0] * DEG, f->o.target_lat[1] * DEG};
    double xs[2] = {fmax(lon[0], wx.lo), fmin(lon[1], wx.hi)},
           ys[2] = {fmax(lat[0], wy.lo), fmin(lat[1], wy.hi)};
    plcol0(C_FG);
    plwidth(LIMIT_WIDTH);
    if (lon[0] == lon[1] && lat[0] == lat[1] && isfinite(lon[0]) && isfinite(lat[0])) {
        double rx = 12.0 / f->o.width * (wx.hi - wx.lo) / (x1 - x0),
               ry = 12.0 / f->o.height * (wy.hi - wy.lo) / (y1 - y0);
        PLFLT hx[2] = {lon[0] - rx, lon[0] + rx}, hy[2] = {lat[0], lat[0]};
        PLFLT vx[2] = {lon[0], lon[0]}, vy[2] = {lat[0] - ry, lat[0] + ry};
        plline(2, hx, hy), plline(2, vx, vy);
        end_marker(f, lon[0], lat[0], wx, wy, x0, x1, y0, y1);
        return;
    }
    pllsty(2);
    for (int k = 0; k < 2; k++) {
        if (isfinite(lon[k]) && (k == 0 || lon[1] != lon[0])) {
            PLFLT x[2] = {lon[k], lon[k]}, y[2] = {ys[0], ys[1]};
            plline(2, x, y);
        }
        if (isfinite(lat[k]) && (k == 0 || lat[1] != lat[0])) {
            PLFLT x[2] = {xs[0], xs[1]}, y[2] = {lat[k], lat[k]};
            plline(2, x, y);
        }
    }
    pllsty(1);
}

#define ZONE_POINTS 121
_Static_assert(sizeof(PLFLT) == sizeof(double), "zone circles are drawn from double arrays");
/* n points at central angle rho [rad] from (lat0, lon0) [rad], by bearing
 * b from north through east (the destination-point formulas of spherical
 * trigonometry): sin(lat) = sin(lat0) cos(rho) + cos(lat0) sin(rho) cos(b). */
static void circle(double lat0, double lon0, double rho, int n, double *lon, double *lat)
{
    double sf = sin(lat0), cf = cos(lat0);
    for (int k = 0; k < n; k++) {
        double b = 2.0 * M_PI * k / (n - 1);
        double sl = sf * cos(rho) + cf * sin(rho) * cos(b), phi = asin(fmax(-1.0, fmin(1.0, sl)));
        lat[k] = phi * DEG;
        lon[k] = (lon0 + atan2(sin(b) * sin(rho) * cf, cos(rho) - sf * sl)) * DEG;
    }
}

void hgv_plot_zone_circle(const hgv_zone *z, double R, int n, double *lon, double *lat)
{
    circle(z->latitude, z->longitude, z->radius / R, n, lon, lat);
}

void hgv_plot_waypoint_circle(const hgv_waypoint *w, double R, int n, double *lon, double *lat)
{
    circle(w->latitude, w->longitude, w->capture_radius / R, n, lon, lat);
}

/* Zone z's label: its name, and its ceiling when it has one. */
static void zone_label(const hgv_zone *z, char *label, size_t size)
{
    if (isfinite(z->ceiling))
        snprintf(label, size, "%s (below %.4g km)", z->name, z->ceiling / 1e3);
    else
        snprintf(label, size, "%s", z->name);
}

/* Every zone shaded and outlined, its name (and ceiling) at its centre. */
static void draw_zones(const figure *f)
{
    double lon[ZONE_POINTS], lat[ZONE_POINTS];
    for (int i = 0; i < f->o.nzones; i++) {
        const hgv_zone *z = &f->o.zones[i];
        char label[HGV_NAME_LEN + 40];
        hgv_plot_zone_circle(z, f->o.planet_radius, ZONE_POINTS, lon, lat);
        plcol0(C_HEAT_FILL);
        plfill(ZONE_POINTS, lon, lat);
        plcol0(C_HEAT);
        plwidth(LIMIT_WIDTH);
        plline(ZONE_POINTS, lon, lat);
        zone_label(z, label, sizeof label);
        plptex(z->longitude * DEG, z->latitude * DEG, 1.0, 0.0, 0.5, label);
    }
}

/* rx, ry widened to the n points (lon, lat). */
static void widen(range *rx, range *ry, int n, const double *lon, const double *lat)
{
    for (int k = 0; k < n; k++) {
        rx->lo = fmin(rx->lo, lon[k]), rx->hi = fmax(rx->hi, lon[k]);
        ry->lo = fmin(ry->lo, lat[k]), ry->hi = fmax(ry->hi, lat[k]);
    }
}

/* The data's range widened to the zones' circles (zones set) and the
 * waypoints' capture circles (waypoints set). */
static void circles_range(const figure *f, int zones, int waypoints, range *rx, range *ry)
{
    double lon[ZONE_POINTS], lat[ZONE_POINTS];
    for (int i = 0; zones && i < f->o.nzones; i++) {
        hgv_plot_zone_circle(&f->o.zones[i], f->o.planet_radius, ZONE_POINTS, lon, lat);
        widen(rx, ry, ZONE_POINTS, lon, lat);
    }
    for (int i = 0; waypoints && i < f->o.nwaypoints; i++) {
        hgv_plot_waypoint_circle(&f->o.waypoints[i], f->o.planet_radius, ZONE_POINTS, lon, lat);
        widen(rx, ry, ZONE_POINTS, lon, lat);
    }
}

/* Each waypoint: its capture circle to scale (of a kilometre or so, a dot
 * at the scale of a track), a diamond on its centre that shows where, and
 * its name beside it, off the tracks, the zones' names and the other
 * waypoints (hgv_plot_point_label). */
static void draw_waypoints(figure *f, int zones, range wx, range wy)
{
    PLFLT def, ht;
    double lon[ZONE_POINTS], lat[ZONE_POINTS], sx, sy, *px = f->xs, *py = f->ys;
    int cap = f->ncap, np = series_points(f, v_lon, v_lat, px, py, cap / 2, 1), nlight = np;
    mm_per_unit(AREA_X0, f->x1, f->y0, AREA_Y1, wx, wy, &sx, &sy);
    plgchr(&def, &ht); /* [mm] */
    for (int i = 0; zones && i < f->o.nzones; i++) {
        char label[HGV_NAME_LEN + 40];
        zone_label(&f->o.zones[i], label, sizeof label);
        box_obstacles(f->o.zones[i].longitude * DEG, f->o.zones[i].latitude * DEG, 1.0, 0.0,
                      ht * hgv_plot_text_width(label), 1.4 * ht, sx, sy, px, py, &np, cap);
    }
    for (int i = 0; i < f->o.nwaypoints; i++) {
        const hgv_waypoint *w = &f->o.waypoints[i];
        double x = w->longitude * DEG, y = w->latitude * DEG;
        hgv_plot_waypoint_circle(w, f->o.planet_radius, ZONE_POINTS, lon, lat);
        plcol0(C_FG);
        plwidth(BOUNDARY_WIDTH);
        plline(ZONE_POINTS, lon, lat);
        hgv_plot_page_marks(-1, 1, &x, &y, 'd');
        diamond_obstacles(x, y, sx, sy, px, py, &np, cap);
    }
    for (int i = 0; i < f->o.nwaypoints; i++)
        point_name(f->o.waypoints[i].name, f->o.waypoints[i].longitude * DEG,
                   f->o.waypoints[i].latitude * DEG, C_FG, wx, wy, sx, sy, ht, px, py, &np, nlight, cap);
}

/* 1 when v is finite and within two spans (plus 1 unit) of range r. */
static int near_data(double v, range r)
{
    double m = 2.0 * (r.hi - r.lo) + 1.0;
    return isfinite(v) && v >= r.lo - m && v <= r.hi + m;
}

static void draw_ground_track(figure *f)
{
    int paper = 0;
    for (int i = 0; i < f->n; i++)
        paper |= f->s[i].paper;
    panel p = {v_lon,
               v_lat,
               paper ? "longitude / paper #gh [deg]" : "longitude #gh [deg]",
               paper ? "latitude / paper #gf (Eq. 5, not a latitude) [deg]" : "latitude #gf [deg]",
               1,
               0,
               INFINITY,
               0.03};
    int target = !paper && has_target(f); /* paper mode's phi is no latitude */
    legend_series(f);
    int point = f->o.target_lon[0] == f->o.target_lon[1] && f->o.target_lat[0] == f->o.target_lat[1];
    if (target && point) legend_add_symbol(f, "target (final position)", C_FG, "⊕");
    if (target && !point) legend_add(f, "target (final position)", C_FG, 2, LIMIT_WIDTH);
    int zones = !paper && f->o.zones && f->o.nzones > 0 && f->o.planet_radius > 0.0;
    if (zones) legend_add(f, "keep-out zone", C_HEAT, 1, LIMIT_WIDTH);
    int waypoints = !paper && f->o.waypoints && f->o.nwaypoints > 0 && f->o.planet_radius > 0.0;
    if (waypoints) legend_add_symbol(f, "waypoint", C_FG, "◇");
    layout(f);
    page_title(f);
    /* the data's window, widened to the target's finite bounds that lie
     * within two spans of the data (a far one stays off the figure, clipped) */
    range rx = data_range(f, v_lon), ry = data_range(f, v_lat), dx = rx, dy = ry;
    for (int k = 0; target && k < 2; k++) {
        double lon = f->o.target_lon[k] * DEG, lat = f->o.target_lat[k] * DEG;
        if (near_data(lon, dx)) rx.lo = fmin(rx.lo, lon), rx.hi = fmax(rx.hi, lon);
        if (near_data(lat, dy)) ry.lo = fmin(ry.lo, lat), ry.hi = fmax(ry.hi, lat);
    }
    circles_range(f, zones, waypoints, &rx, &ry);
    range wx = padded(rx, p.xpad, 0), wy = padded(ry, 0.06, 0);
    draw_panel_in(f, &p, AREA_X0, f->x1, f->y0, AREA_Y1, wx, wy);
    if (zones) draw_zones(f);
    if (target) draw_target(f, wx, wy, AREA_X0, f->x1, f->y0, AREA_Y1);
    if (waypoints) draw_waypoints(f, zones, wx, wy);
    plwidth(SERIES_WIDTH);
    for (int i = 0; i < f->n; i++) { /* a circle at each end: tracks that overlap still show where they end */
        const hgv_sample *end = &f->s[i].traj->s[f->s[i].traj->n - 1];
        double x = v_lon(&f->s[i], end), y = v_lat(&f->s[i], end);
        plcol0(series_colour(i));
        if (isfinite(x) && isfinite(y)) end_marker(f, x, y, wx, wy, AREA_X0, f->x1, f->y0, AREA_Y1);
    }
    legend_draw(f);
}

/* ---- rendering: PLplot session, errors, atomic file ------------------------------------ */

static jmp_buf exit_jump; /* where an intercepted plexit() returns to */
static int exit_armed;
static char exit_message[256];

/* plexit() handler: keep the message and jump back to render() instead of
 * letting PLplot print and exit(). */
static int on_plexit(PLCHAR_VECTOR msg)
{
    snprintf(exit_message, sizeof exit_message, "%s", msg ? msg : "");
    if (exit_armed) {
        exit_armed = 0;
        longjmp(exit_jump, 1);
    }
    return 1;
}

/* 1 when PLplot has the output device (it would otherwise prompt on stdin). */
static int device_available(const char *dev)
{
    const char *menu[128], *name[128], **pm = menu, **pn = name;
    int n = 128;
    plgDevs(&pm, &pn, &n);
    for (int k = 0; k < n; k++)
        if (!strcmp(name[k], dev)) return 1;
    return 0;
}

static void set_palette(void)
{
    enum { N = C_SERIES + NSERIES_COLOURS };
    PLINT r[N], g[N], b[N];
    PLFLT a[N];
    for (int k = 0; k < N; k++)
        r[k] = (PLINT)palette[k][0], g[k] = (PLINT)palette[k][1], b[k] = (PLINT)palette[k][2],
        a[k] = palette[k][3];
    plscmap0a(r, g, b, a, N);
}

typedef void (*draw_fn)(figure *f);

/* Open a stream on tmp, draw, close. Returns 0, or 1 when plexit() was
 * intercepted (message in exit_message); PLplot's abort messages land in
 * code / msg. */
static int run_plplot(const char *dev, const char *tmp, figure *f, draw_fn draw, PLINT *code, char *msg)
{
    PLINT old, strm;
    plgstrm(&old);
    plmkstrm(&strm);
    if (strm < 0) {
        snprintf(exit_message, sizeof exit_message, "no free PLplot stream");
        return 1;
    }
    plsdev(dev);
    plsfnam(tmp);
    plspage(0.0, 0.0, f->o.width, f->o.height, 0, 0);
    set_palette();
    plsError(code, msg);
    plsexit(on_plexit);
    exit_armed = 1;
    if (setjmp(exit_jump)) {
        plend1(); /* disarmed: a second fatal error exits as PLplot wants */
        plsexit(NULL);
        plsstrm(old);
        return 1;
    }
    plinit();
    pladv(0);
    plschr(0.0, CHAR_SCALE);
    draw(f);
    plend1();
    exit_armed = 0;
    plsexit(NULL);
    plsstrm(old);
    return 0;
}

/* Can path be created? (PLplot exits when it cannot open its file.) */
static hgv_status check_writable(const char *tmp, hgv_error *err)
{
    FILE *t = fopen(tmp, "wb");
    if (!t) return hgv_error_set(err, HGV_ERR_IO, "hgv_plot", "cannot create %s: %s", tmp, strerror(errno));
    fclose(t);
    return HGV_OK;
}

/* 1 when the file ends as a whole figure of format fmt does (PNG: the IEND
 * chunk; PDF: %%EOF; SVG: </svg>). PLplot and its drivers ignore write
 * errors, so a full disk would otherwise leave a cut figure that looks
 * written. */
static int figure_complete(const char *tmp, hgv_plot_format fmt)
{
    static const unsigned char png_end[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    unsigned char tail[16] = {0};
    FILE *f = fopen(tmp, "rb");
    if (!f) return 0;
    long n = fseek(f, -(long)sizeof tail, SEEK_END) == 0 ? (long)fread(tail, 1, sizeof tail, f) : 0;
    fclose(f);
    if (n != (long)sizeof tail) return 0;
    size_t e = sizeof tail;
    while (fmt != HGV_PLOT_PNG && e > 0 && (tail[e - 1] == '\n' || tail[e - 1] == '\r' || tail[e - 1] == ' '))
        e--;
    if (fmt == HGV_PLOT_PNG) return !memcmp(tail + 8, png_end, 8);
    if (fmt == HGV_PLOT_PDF) return e >= 5 && !memcmp(tail + e - 5, "%%EOF", 5);
    return e >= 6 && !memcmp(tail + e - 6, "</svg>", 6);
}

/* Draw into path's temporary (base/atomic.h), check that the figure is
 * whole, then fsync and rename it over path: on any failure an earlier
 * figure at path is left as it was. */
static hgv_status render(const char *path, figure *f, draw_fn draw, hgv_error *err)
{
    hgv_plot_format fmt;
    hgv_status st = hgv_plot_format_of(path, &fmt, err);
    if (st != HGV_OK) return st;
    const char *dev = format_device[fmt];
    if (!device_available(dev))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "PLplot has no %s device (install its driver)",
                             dev);
    char tmp[4200];
    if ((st = hgv_atomic_tmp_name(path, tmp, sizeof tmp, err)) != HGV_OK) return st;
    if ((st = check_writable(tmp, err)) != HGV_OK) return st;
    PLINT code = 0;
    char msg[1024] = "";
    if (run_plplot(dev, tmp, f, draw, &code, msg)) {
        remove(tmp);
        return hgv_error_set(err, HGV_ERR_INTERNAL, "hgv_plot", "PLplot failed drawing %s: %s", path,
                             exit_message);
    }
    msg[strcspn(msg, "\n")] = '\0'; /* PLplot ends its message with a newline */
    if (code)
        st = hgv_error_set(err, HGV_ERR_INTERNAL, "hgv_plot", "PLplot error drawing %s: %s", path, msg);
    else if (!figure_complete(tmp, fmt))
        st = hgv_error_set(err, HGV_ERR_IO, "hgv_plot", "cannot write %s: the figure was cut short (disk full?)",
                           path);
    if (st != HGV_OK) {
        remove(tmp);
        return st;
    }
    return hgv_atomic_commit_tmp(tmp, path, err);
}

/* ---- setup: check arguments, allocate scratch, draw ------------------------------------ */

static hgv_status check_args(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                             hgv_error *err)
{
    if (!path || !s || n < 1)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot",
                             "a file name and at least one trajectory are required");
    for (int i = 0; i < n; i++)
        if (!s[i].traj || s[i].traj->n < 1)
            return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "trajectory %d (%s) has no samples", i + 1,
                                 s[i].label ? s[i].label : "unlabelled");
    for (int i = 0; i < n; i++)
        if (s[i].nboundaries < 0 || s[i].nboundaries >= HGV_MAX_PHASES ||
            (s[i].nboundaries && !s[i].boundaries))
            return hgv_error_set(
                err, HGV_ERR_INPUT, "hgv_plot", "trajectory %d (%s): %d leg boundaries (0 .. %d)", i + 1,
                s[i].label ? s[i].label : "unlabelled", s[i].nboundaries, HGV_MAX_PHASES - 1);
    if (o && (o->width < 100 || o->height < 100 || o->width > 20000 || o->height > 20000))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "page size %d x %d is outside 100 .. 20000",
                             o->width, o->height);
    return HGV_OK;
}

/* Earlier time first; at one time, the lower series. */
static int mark_order(const void *a, const void *b)
{
    const boundary_mark *p = a, *q = b;
    return p->t < q->t ? -1 : p->t > q->t ? 1 : p->series - q->series;
}

/* Every series' finite leg boundaries into f->marks, in time order, each
 * labelled with its name or "leg K" (K the leg that begins there); 0, or
 * -1 when memory runs out. */
static int marks_init(figure *f)
{
    int total = 0;
    for (int i = 0; i < f->n; i++)
        total += f->s[i].nboundaries;
    if (total == 0) return 0;
    f->marks = hgv_malloc(sizeof *f->marks * (size_t)total);
    f->lay = hgv_malloc(sizeof *f->lay * 3 * (size_t)total);
    f->rows = hgv_malloc(sizeof *f->rows * (size_t)total);
    if (!f->marks || !f->lay || !f->rows) return -1;
    for (int i = 0; i < f->n; i++)
        for (int k = 0; k < f->s[i].nboundaries; k++) {
            const hgv_plot_boundary *b = &f->s[i].boundaries[k];
            boundary_mark *m = &f->marks[f->nmarks];
            if (!isfinite(b->t)) continue;
            m->t = b->t, m->series = i;
            if (b->name && *b->name)
                snprintf(m->text, sizeof m->text, "%.*s", HGV_NAME_LEN - 1, b->name);
            else
                snprintf(m->text, sizeof m->text, "leg %d", k + 2);
            f->nmarks++;
        }
    qsort(f->marks, (size_t)f->nmarks, sizeof *f->marks, mark_order);
    return 0;
}

/* Room for n legend entries: 0, or -1 when memory runs out (figure_free frees it). */
static int legend_alloc(figure *f, int n)
{
    size_t nl = (size_t)n + 1;
    /* PLINT: option, colour, style, text colour, symbol colour, symbol count; PLFLT: width, symbol scale */
    f->leg_opt = hgv_malloc(sizeof(PLINT) * 6 * nl);
    f->leg_width = hgv_malloc(sizeof(PLFLT) * 2 * nl);
    f->leg_text = hgv_malloc(sizeof(char *) * 2 * nl);
    if (!f->leg_opt || !f->leg_width || !f->leg_text) return -1;
    f->leg_colour = f->leg_opt + nl, f->leg_style = f->leg_opt + 2 * nl, f->leg_tcolour = f->leg_opt + 3 * nl;
    f->leg_sym_colour = f->leg_opt + 4 * nl, f->leg_sym_number = f->leg_opt + 5 * nl;
    f->leg_sym_scale = f->leg_width + nl;
    f->leg_sym = f->leg_text + nl;
    return 0;
}

static void figure_free(figure *f)
{
    hgv_free(f->xs);
    hgv_free(f->ys);
    hgv_free(f->marks);
    hgv_free(f->lay);
    hgv_free(f->rows);
    f->marks = NULL, f->lay = NULL, f->rows = NULL;
    hgv_free(f->leg_opt);
    hgv_free(f->leg_width);
    hgv_free((void *)f->leg_text);
    f->leg_opt = NULL, f->leg_width = NULL, f->leg_text = NULL;
}

static hgv_status figure_init(figure *f, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                              hgv_error *err)
{
    memset(f, 0, sizeof *f);
    f->s = s;
    f->n = n;
    if (o)
        f->o = *o;
    else
        hgv_plot_options_default(&f->o);
    f->ncap = (2 * HGV_NP + 1) * CORRIDOR_POINTS; /* the corridor: data, lines and labels to avoid */
    for (int i = 0; i < n; i++)
        if (s[i].traj->n > f->ncap) f->ncap = s[i].traj->n;
    f->xs = hgv_malloc(sizeof(PLFLT) * (size_t)f->ncap);
    f->ys = hgv_malloc(sizeof(PLFLT) * (size_t)f->ncap);
    if (!f->xs || !f->ys || legend_alloc(f, n + LEGEND_EXTRA) || marks_init(f)) {
        figure_free(f);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_plot", "no memory for a figure of %d points", f->ncap);
    }
    return HGV_OK;
}

static hgv_status plot(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                       draw_fn draw, hgv_error *err)
{
    figure f;
    hgv_status st = check_args(path, s, n, o, err);
    if (st == HGV_OK) st = figure_init(&f, s, n, o, err);
    if (st != HGV_OK) return st;
    st = render(path, &f, draw, err);
    figure_free(&f);
    return st;
}

hgv_status hgv_plot_corridor(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                             hgv_error *err)
{
    return plot(path, s, n, o, draw_corridor, err);
}

hgv_status hgv_plot_states(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                           hgv_error *err)
{
    return plot(path, s, n, o, draw_states, err);
}

hgv_status hgv_plot_path(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                         hgv_error *err)
{
    return plot(path, s, n, o, draw_path, err);
}

hgv_status hgv_plot_ground_track(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                                 hgv_error *err)
{
    return plot(path, s, n, o, draw_ground_track, err);
}

const hgv_plot_figure *hgv_plot_figures(void)
{
    static const hgv_plot_figure table[] = {
        {"corridor",
         "altitude against speed, with the heat-flux, dynamic-pressure and load-factor limit lines",
         hgv_plot_corridor},
        {"states", "altitude, speed, flight-path angle and controls against time", hgv_plot_states},
        {"path", "heat flux, dynamic pressure and load factor against time, with their limits",
         hgv_plot_path},
        {"groundtrack", "latitude against longitude", hgv_plot_ground_track},
        {NULL, NULL, NULL},
    };
    return table;
}

/* ---- the corridor's limit lines ---------------------------------------------------------- */

int hgv_plot_limit_altitude(const hgv_model *m, int quantity, double value, double v, double lift,
                            double h_lo, double h_hi, double *h)
{
    if (!m || quantity < 0 || quantity >= HGV_NP || !(h_lo < h_hi) || !isfinite(value)) return 0;
    double f_lo = path_at(m, quantity, h_lo, v, lift) - value;
    double f_hi = path_at(m, quantity, h_hi, v, lift) - value;
    if (!(f_lo >= 0.0 && f_hi <= 0.0)) return 0; /* no crossing: the quantity falls with altitude */
    /* bisection: keep f(lo) >= 0 >= f(hi); 1e-6 m is far below any plot's resolution */
    for (int it = 0; it < 200 && h_hi - h_lo > 1e-6; it++) {
        double mid = 0.5 * (h_lo + h_hi);
        if (path_at(m, quantity, mid, v, lift) - value >= 0.0)
            h_lo = mid;
        else
            h_hi = mid;
    }
    *h = 0.5 * (h_lo + h_hi);
    return 1;
}

/* ---- pages of other figure modules (plot_impl.h) ---------------------------------------- */
/* Added for study figures (plot_study.c): plot.c's session, style and legend
 * for drawings that are not trajectories. */

struct hgv_plot_page {
    figure f;
    hgv_plot_page_fn draw;
    void *ctx;
};

static hgv_plot_page *current_page; /* the page render() is drawing (PLplot is single-threaded) */

static void draw_page(figure *f)
{
    (void)f;
    current_page->draw(current_page, current_page->ctx);
}

hgv_status hgv_plot_page_render(const char *path, const hgv_plot_options *o, int nlegend,
                                hgv_plot_page_fn draw, void *ctx, hgv_error *err)
{
    hgv_plot_page pg;
    hgv_status st = HGV_OK;
    if (!path || !draw || nlegend < 0)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "a file name and a drawing are required");
    if (o && (o->width < 100 || o->height < 100 || o->width > 20000 || o->height > 20000))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "page size %d x %d is outside 100 .. 20000",
                             o->width, o->height);
    memset(&pg, 0, sizeof pg);
    if (o)
        pg.f.o = *o;
    else
        hgv_plot_options_default(&pg.f.o);
    if (legend_alloc(&pg.f, nlegend))
        st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_plot", "no memory for a legend of %d entries", nlegend);
    if (st == HGV_OK) {
        pg.draw = draw, pg.ctx = ctx;
        current_page = &pg;
        st = render(path, &pg.f, draw_page, err);
        current_page = NULL;
    }
    figure_free(&pg.f);
    return st;
}

void hgv_plot_page_legend(hgv_plot_page *pg, const char *text, int series)
{
    if (series < 0)
        legend_add(&pg->f, text, C_LIMIT, 2, LIMIT_WIDTH);
    else
        legend_add(&pg->f, text, series_colour(series), series_style(series), SERIES_WIDTH);
}

void hgv_plot_page_layout(hgv_plot_page *pg, double *x0, double *x1, double *y0, double *y1)
{
    layout(&pg->f);
    page_title(&pg->f);
    *x0 = AREA_X0, *x1 = pg->f.x1, *y0 = pg->f.y0, *y1 = AREA_Y1;
}

void hgv_plot_page_axes(double x0, double x1, double y0, double y1, double xlo, double xhi, double ylo,
                        double yhi, int from_zero, const char *xlabel, const char *ylabel)
{
    range wx = padded((range){xlo, xhi}, 0.03, 0), wy = padded((range){ylo, yhi}, 0.06, from_zero);
    double ydisp = draw_axes(x0, x1, y0, y1, wx, wy, 1);
    axis_labels(xlabel, ylabel, ydisp);
}

void hgv_plot_page_curve(int series, int n, const double *x, const double *y, int marks)
{
    plcol0(series < 0 ? C_LIMIT : series_colour(series));
    pllsty(series < 0 ? 2 : series_style(series));
    plwidth(series < 0 ? LIMIT_WIDTH : SERIES_WIDTH);
    draw_runs(n, x, y);
    pllsty(1);
    for (int k = 0; marks && k < n; k++)
        if (isfinite(x[k]) && isfinite(y[k])) plpoin(1, x + k, y + k, 17);
}

void hgv_plot_page_finish(hgv_plot_page *pg)
{
    legend_draw(&pg->f);
    notes_draw(&pg->f);
}

void hgv_plot_page_note(hgv_plot_page *pg, const char *text)
{
    if (pg->f.nnotes < MAX_NOTES) pg->f.notes[pg->f.nnotes++] = text;
}

void hgv_plot_page_legend_symbol(hgv_plot_page *pg, const char *text, int series, const char *symbol)
{
    legend_add_symbol(&pg->f, text, series < 0 ? C_FG : series_colour(series), symbol);
}

void hgv_plot_page_legend_dashed(hgv_plot_page *pg, const char *text, int series)
{
    legend_add(&pg->f, text, series_colour(series), 2, SERIES_WIDTH);
}

void hgv_plot_page_lines(int series, int dash, double width, int n, const double *x, const double *y)
{
    plcol0(series < 0 ? C_FG : series_colour(series));
    pllsty(dash >= 1 && dash <= 8 ? dash : series_style(series));
    plwidth(SERIES_WIDTH * width);
    draw_runs(n, x, y);
    pllsty(1);
    plwidth(SERIES_WIDTH);
}

void hgv_plot_page_marks(int series, int n, const double *x, const double *y, char shape)
{
    PLFLT wx0, wx1, wy0, wy1, vx0, vx1, vy0, vy1, px0, px1, py0, py1;
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgspa(&px0, &px1, &py0, &py1);
    /* MARK_MM in window units along each axis */
    double rx = MARK_MM * (wx1 - wx0) / ((vx1 - vx0) * (px1 - px0)),
           ry = MARK_MM * (wy1 - wy0) / ((vy1 - vy0) * (py1 - py0));
    plcol0(series < 0 ? C_FG : series_colour(series));
    plwidth(SERIES_WIDTH);
    pllsty(1);
    for (int k = 0; k < n; k++) {
        if (!(isfinite(x[k]) && isfinite(y[k]))) continue;
        enum { N = 25 };
        PLFLT cx[N], cy[N];
        if (shape == 'x') {
            PLFLT ax[2] = {x[k] - rx, x[k] + rx}, ay[2] = {y[k] - ry, y[k] + ry},
                  by[2] = {y[k] + ry, y[k] - ry};
            plline(2, ax, ay), plline(2, ax, by);
            continue;
        }
        int corners = shape == 's' || shape == 'd', m = corners ? 5 : N;
        double r = shape == 's' ? M_SQRT2 : shape == 'd' ? 1.5 : 1.0; /* a square's and a diamond's corners */
        for (int j = 0; j < m; j++) {
            double a = shape == 's' ? M_PI / 4 + 2.0 * M_PI * j / 4
                       : corners    ? 2.0 * M_PI * j / 4
                                    : 2.0 * M_PI * j / (N - 1);
            cx[j] = x[k] + r * rx * cos(a);
            cy[j] = y[k] + r * ry * sin(a);
        }
        if (shape == 'd') { /* hollow on a white ground: it shows on the line through it */
            plcol0(C_BG);
            plfill(m, cx, cy);
            plcol0(series < 0 ? C_FG : series_colour(series));
        }
        if (shape == '*')
            plfill(m, cx, cy);
        else
            plline(m, cx, cy);
    }
}

void hgv_plot_span_window(double lo, double hi, double *wlo, double *whi)
{
    if (!(lo <= hi)) lo = 0.0, hi = 1.0; /* nothing to show */
    double pad = fmax(fmax(SPAN_PAD * (hi - lo), SPAN_MIN_REL * fmax(fabs(lo), fabs(hi))), SPAN_MIN_ABS);
    *wlo = lo - pad, *whi = hi + pad;
}

int hgv_plot_sample_at(const hgv_trajectory *tr, double t, hgv_sample *q)
{
    if (!tr || tr->n < 1 || !(t >= tr->s[0].t && t <= tr->s[tr->n - 1].t)) return 0;
    int lo = 0, hi = tr->n - 1; /* s[lo].t <= t <= s[hi].t */
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (tr->s[mid].t <= t)
            lo = mid;
        else
            hi = mid;
    }
    const hgv_sample *a = &tr->s[lo], *b = &tr->s[hi];
    if (a->t == t || b->t == t) { /* a sample itself, bit for bit */
        *q = a->t == t ? *a : *b;
        return 1;
    }
    double c = (t - a->t) / (b->t - a->t); /* q = a + c (b - a) */
    q->t = t;
    for (int i = 0; i < HGV_NX; i++)
        q->x[i] = a->x[i] + c * (b->x[i] - a->x[i]);
    for (int i = 0; i < HGV_NU; i++)
        q->u[i] = a->u[i] + c * (b->u[i] - a->u[i]);
    for (int i = 0; i < HGV_NP; i++)
        q->path[i] = a->path[i] + c * (b->path[i] - a->path[i]);
    return 1;
}

/* 1 when the segment a-b meets the box |x - mx| <= hw, |y - my| <= hh
 * (Liang-Barsky: the part of a + s (b - a), 0 <= s <= 1, inside each slab). */
static int segment_meets_box(double ax, double ay, double bx, double by, double mx, double my, double hw,
                             double hh)
{
    double s0 = 0.0, s1 = 1.0, d[2] = {bx - ax, by - ay}, p[2] = {ax - mx, ay - my}, half[2] = {hw, hh};
    for (int i = 0; i < 2; i++) {
        if (d[i] == 0.0) {
            if (fabs(p[i]) > half[i]) return 0;
            continue;
        }
        double sa = (-half[i] - p[i]) / d[i], sb = (half[i] - p[i]) / d[i];
        s0 = fmax(s0, fmin(sa, sb)), s1 = fmin(s1, fmax(sa, sb));
        if (s0 > s1) return 0;
    }
    return 1;
}

/* What the box of half sizes hw x hh [mm] centred at (mx, my) [mm] covers:
 * each segment of the polylines px, py [0, nlight) (a non-finite point
 * breaks them; a lone point counts when inside) 1, each point from nlight
 * on 100. */
static double box_hits(double mx, double my, double hw, double hh, double xlo, double ylo, double sx,
                       double sy, int np, int nlight, const double *px, const double *py)
{
    double hits = 0.0;
    for (int q = 0; q < np; q++) {
        double ax = (px[q] - xlo) * sx, ay = (py[q] - ylo) * sy;
        if (!(isfinite(ax) && isfinite(ay))) continue;
        int next = q + 1 < nlight && isfinite(px[q + 1]) && isfinite(py[q + 1]);
        int prev = q > 0 && q < nlight && isfinite(px[q - 1]) && isfinite(py[q - 1]);
        if (next)
            hits += segment_meets_box(ax, ay, (px[q + 1] - xlo) * sx, (py[q + 1] - ylo) * sy, mx, my, hw, hh);
        else if (!prev || q >= nlight)
            hits += fabs(ax - mx) <= hw && fabs(ay - my) <= hh ? (q < nlight ? 1 : 100) : 0;
    }
    return hits;
}

/* 100 for each point from nlight on (another label) within h / 2 [mm] of
 * the leader from (x0, y0) [mm] to the box w x h centred at (mx, my),
 * but for those within gap of (x0, y0) (the marker's own). */
static double leader_hits(double x0, double y0, double mx, double my, double w, double h, double gap, int np,
                          int nlight, const double *px, const double *py, double xlo, double ylo, double sx,
                          double sy)
{
    double qx, qy, hits = 0.0;
    leader_end(mx, my, w, h, x0, y0, &qx, &qy);
    double qq = qx * qx + qy * qy;
    for (int q = nlight; q < np && qq > 0.0; q++) {
        double rx = (px[q] - xlo) * sx - x0, ry = (py[q] - ylo) * sy - y0;
        double c = fmin(fmax((rx * qx + ry * qy) / qq, 0.0), 1.0); /* the nearest point of the leader */
        if (hypot(rx, ry) >= gap && hypot(rx - c * qx, ry - c * qy) <= 0.5 * h) hits += 100.0;
    }
    return hits;
}

/* A candidate box of hgv_plot_point_label: the point, the label, the
 * window [mm] and the obstacles, and the best place so far. */
typedef struct {
    double x0, y0, w, h, gap, W, H, xlo, ylo, sx, sy;
    int np, nlight;
    const double *px, *py;
    double best, mx, my, dist;
} label_search;

/* The box centred at (mx, my) [mm], dist [mm] from the point, rank its
 * tie-break: kept when inside the window and better than the best. */
static void consider(label_search *c, double mx, double my, double dist, double rank)
{
    if (mx - 0.5 * c->w < 0.0 || mx + 0.5 * c->w > c->W || my - 0.5 * c->h < 0.0 || my + 0.5 * c->h > c->H)
        return;
    double hits = box_hits(mx, my, 0.5 * c->w, 0.5 * c->h, c->xlo, c->ylo, c->sx, c->sy, c->np, c->nlight,
                           c->px, c->py);
    if (dist > c->gap)
        hits += leader_hits(c->x0, c->y0, mx, my, c->w, c->h, c->gap, c->np, c->nlight, c->px, c->py, c->xlo,
                            c->ylo, c->sx, c->sy);
    double score =
        1e3 * hits + dist + 1e-3 * rank; /* the fewest lines and labels covered, then the nearest */
    if (score < c->best) c->best = score, c->mx = mx, c->my = my, c->dist = dist;
}

int hgv_plot_point_label(double x, double y, double w, double h, double gap, double xlo, double xhi,
                         double ylo, double yhi, double sx, double sy, int np, int nlight, const double *px,
                         const double *py, double *cx, double *cy)
{
    /* the box centre's side of the point: right, left, above, below, then the diagonals */
    static const int side[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
    label_search c = {(x - xlo) * sx,
                      (y - ylo) * sy,
                      w,
                      h,
                      gap,
                      (xhi - xlo) * sx,
                      (yhi - ylo) * sy,
                      xlo,
                      ylo,
                      sx,
                      sy,
                      np,
                      nlight,
                      px,
                      py,
                      INFINITY,
                      0.0,
                      0.0,
                      0.0};
    for (int d = 0; d < 8; d++)
        consider(&c, c.x0 + side[d][0] * (0.5 * w + gap), c.y0 + side[d][1] * (0.5 * h + gap), gap, d);
    double step = 0.5 * h, reach = POINT_LABEL_REACH * h; /* then anywhere near, on a grid of half heights */
    int n = (int)ceil((reach + 0.5 * w) / step);
    for (int i = -n; i <= n; i++)
        for (int j = -n; j <= n; j++) {
            double mx = c.x0 + i * step, my = c.y0 + j * step;
            double dist = hypot(fmax(0.0, fabs(i * step) - 0.5 * w), fmax(0.0, fabs(j * step) - 0.5 * h));
            if (dist > gap && dist <= reach) consider(&c, mx, my, dist, 8.0);
        }
    if (!isfinite(c.best)) return 0;
    *cx = xlo + c.mx / sx, *cy = ylo + c.my / sy;
    return c.dist > gap ? 2 : 1;
}

int hgv_plot_label_rows(int n, const double *x, const double *w, double lo, double hi, double gap, int nrows,
                        double *cx, int *row)
{
    int placed = 0;
    for (int i = 0; i < n; i++) {
        row[i] = -1;
        cx[i] = fmin(fmax(x[i], lo + 0.5 * w[i]), hi - 0.5 * w[i]); /* kept within [lo, hi] */
        if (!(w[i] <= hi - lo)) continue;
        for (int r = 0; r < nrows && row[i] < 0; r++) {
            int clear = 1;
            for (int j = 0; j < i && clear; j++)
                clear = row[j] != r || fabs(cx[i] - cx[j]) >= 0.5 * (w[i] + w[j]) + gap;
            if (clear) row[i] = r, placed++;
        }
    }
    return placed;
}
