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
#include "base/alloc.h"
#include "base/atomic.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

#define DEG (180.0 / M_PI)  /* [deg/rad] */
#define CORRIDOR_POINTS 240 /* speeds at which the corridor's limit lines are solved */

/* ---- style: colour map 0 ------------------------------------------------------ */

enum { C_BG, C_FG, C_GRID, C_HEAT, C_QBAR, C_HEAT_FILL, C_QBAR_FILL, C_LIMIT, C_SERIES };
#define NSERIES_COLOURS 8
/* r, g, b, alpha. Series: the Okabe-Ito colour-blind-safe set without yellow
 * (too pale on white) and black (kept for axes and limit lines), plus grey
 * and brown; past eight series the line style changes too. */
static const double palette[C_SERIES + NSERIES_COLOURS][4] = {
    {255, 255, 255, 1.0}, {0, 0, 0, 1.0},        {215, 215, 215, 1.0},  {180, 0, 0, 1.0},
    {40, 40, 150, 1.0},   {240, 120, 120, 0.22}, {110, 130, 230, 0.22}, {0, 0, 0, 1.0},
    {0, 114, 178, 1.0},   {213, 94, 0, 1.0},     {0, 158, 115, 1.0},    {204, 121, 167, 1.0},
    {230, 159, 0, 1.0},   {86, 180, 233, 1.0},   {110, 110, 110, 1.0},  {140, 81, 10, 1.0},
};
#define SERIES_WIDTH 2.2 /* line widths [PLplot width units] */
#define LIMIT_WIDTH 2.4
#define AXIS_WIDTH 1.2

/* Layout [normalised page coordinates]: panels in [AREA_X0, x1] x
 * [AREA_Y0, AREA_Y1], the title above, the legend strip right of x1, as
 * wide as its longest entry needs (layout()), at least LEGEND_MIN_W and at
 * most LEGEND_MAX_W of the page. Text: CHAR_SCALE times PLplot's default
 * height; at 1200 x 900 that makes tick labels ~ 16 px high. */
#define AREA_X0 0.10
#define AREA_Y0 0.095
#define AREA_Y1 0.915
#define CHAR_SCALE 0.9
#define LEGEND_TEXT 0.9
#define LEGEND_MIN_W 0.24
#define LEGEND_MAX_W 0.30

static int series_colour(int i)
{
    return C_SERIES + i % NSERIES_COLOURS;
}
static int series_style(int i)
{
    return 1 + (i / NSERIES_COLOURS) % 8;
}

/* ---- options and formats --------------------------------------------------------- */

void hgv_plot_options_default(hgv_plot_options *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 0; i < HGV_NP; i++)
        o->limit[i] = INFINITY;
    o->corridor_lift = NAN;
    o->width = 1200;
    o->height = 900;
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
    /* legend: up to n + 2 entries (series, then limit lines) */
    int nleg;
    PLINT *leg_opt, *leg_colour, *leg_style, *leg_tcolour;
    PLFLT *leg_width;
    const char **leg_text;
    char limit_text[2][96];
    /* layout (layout()): panels end at x1, the legend strip starts at legend_x0 */
    double x1, legend_x0, legend_scale, legend_spacing, legend_line;
} figure;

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
}

static void legend_series(figure *f)
{
    for (int i = 0; i < f->n; i++)
        if (f->s[i].label && *f->s[i].label)
            legend_add(f, f->s[i].label, series_colour(i), series_style(i), SERIES_WIDTH);
}

/* Glyphs PLplot draws for s: escapes #u / #d (super-, subscript) draw
 * none, #gX one Greek letter, ## one '#'. */
static size_t visible_chars(const char *s)
{
    size_t n = 0;
    for (; *s; s++) {
        if (s[0] == '#' && s[1] && strchr("ud", s[1]))
            s++;
        else if (s[0] == '#' && s[1] == 'g' && s[2])
            s += 2, n++;
        else if (s[0] == '#' && s[1] == '#')
            s++, n++;
        else if (((unsigned char)*s & 0xC0) != 0x80)
            n++; /* count UTF-8 lead bytes */
    }
    return n;
}

/* Size the legend strip from the entries collected so far (call after the
 * last legend_add, before drawing): the text at LEGEND_TEXT with a line
 * sample of 3 character heights; an average glyph of the sans font is ~0.8
 * heights wide and the box adds ~3 heights (measured on the cairo
 * drivers), a row 2 heights. Past LEGEND_MAX_W, or with more rows
 * than fit, the text shrinks instead. */
static void layout(figure *f)
{
    PLFLT def, ht, x0, x1, y0, y1;
    size_t longest = 1;
    for (int k = 0; k < f->nleg; k++)
        if (visible_chars(f->leg_text[k]) > longest) longest = visible_chars(f->leg_text[k]);
    plschr(0.0, CHAR_SCALE);
    plgchr(&def, &ht); /* [mm] */
    plgspa(&x0, &x1, &y0, &y1);
    double page_w = x1 - x0, text = ht * LEGEND_TEXT, line = 3.0 * text, chars = 0.8 * text * (double)longest;
    double w = fmin(fmax((line + 3.0 * text + chars) / page_w, LEGEND_MIN_W), LEGEND_MAX_W);
    double fit = fmin(1.0, (w * page_w - line - 3.0 * text) / chars);
    /* rows: text_spacing counts unscaled character heights; one more for the box's margins */
    double spacing = fmin(2.0, (AREA_Y1 - AREA_Y0) * (y1 - y0) / ht / (f->nleg + 1.0));
    fit = fmin(fit, spacing / 2.0);
    f->legend_x0 = 0.995 - w;
    f->x1 = f->nleg ? f->legend_x0 - 0.02 : 0.97;
    f->legend_scale = LEGEND_TEXT * fit;
    f->legend_spacing = spacing;
    f->legend_line = line / (w * page_w);
}

/* The legend in its strip, top-aligned. */
static void legend_draw(const figure *f)
{
    if (f->nleg == 0) return;
    PLFLT w, h;
    plschr(0.0, CHAR_SCALE);
    plvpor(f->legend_x0, 0.995, AREA_Y0, AREA_Y1);
    plwind(0.0, 1.0, 0.0, 1.0);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, 0.0, 0.0, f->legend_line, C_BG, C_FG, 1,
             0, 0, f->nleg, f->leg_opt, 0.7, f->legend_scale, f->legend_spacing, 0.0, f->leg_tcolour,
             f->leg_text, NULL, NULL, NULL, NULL, f->leg_colour, f->leg_style, f->leg_width, NULL, NULL, NULL,
             NULL);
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

static void draw_panel(figure *f, const panel *p, double x0, double x1, double y0, double y1)
{
    range wx, wy;
    panel_window(f, p, &wx, &wy);
    double ydisp = draw_axes(x0, x1, y0, y1, wx, wy, p->xticks);
    axis_labels(p->xticks ? p->xlabel : NULL, p->ylabel, ydisp);
    for (int i = 0; i < f->n; i++)
        draw_series(f, i, p->x, p->y);
    if (isfinite(p->limit)) draw_limit(wx, p->limit, C_LIMIT);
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

static double mean_lift(const hgv_plot_series *s)
{
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < s->traj->n; k++)
        if (isfinite(s->traj->s[k].u[HGV_U_LIFT])) sum += s->traj->s[k].u[HGV_U_LIFT], n++;
    return n ? sum / n : 0.0;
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

static void corridor_legend_text(figure *f, int q, double lift, char *buf, size_t size)
{
    const hgv_model *m = f->o.model;
    if (q == HGV_P_HEAT)
        snprintf(buf, size, "heat flux %.3g MW/m#u2#d", f->o.limit[q] / 1e6);
    else
        snprintf(buf, size, "dyn. pressure %.3g kPa", f->o.limit[q] / 1e3);
    if (q == HGV_P_HEAT && m->vehicle.heating.kind == HGV_HEATING_SHUTTLE) {
        size_t len = strlen(buf); /* the Shuttle's heating depends on alpha: say which */
        snprintf(buf + len, size - len, " at #ga = %.0f#uo#d", lift * DEG);
    }
}

static void draw_corridor(figure *f)
{
    static const int line_colour[2] = {C_HEAT, C_QBAR}, fill_colour[2] = {C_HEAT_FILL, C_QBAR_FILL},
                     style[2] = {2, 3}, quantity[2] = {HGV_P_HEAT, HGV_P_QBAR};
    limit_line line[2];
    int shown[2];
    range wx = padded(data_range(f, v_speed), 0.04, 1);
    range wy = padded(data_range(f, v_alt), 0.06, 1);
    double lift = isfinite(f->o.corridor_lift) ? f->o.corridor_lift : mean_lift(&f->s[0]);
    legend_series(f);
    for (int k = 0; k < 2; k++) {
        shown[k] = f->o.model && isfinite(f->o.limit[quantity[k]]);
        if (!shown[k]) continue;
        corridor_legend_text(f, quantity[k], lift, f->limit_text[k], sizeof f->limit_text[k]);
        legend_add(f, f->limit_text[k], line_colour[k], style[k], LIMIT_WIDTH);
    }
    layout(f);
    page_title(f);
    plvpor(AREA_X0, f->x1, AREA_Y0, AREA_Y1);
    plwind(wx.lo, wx.hi, wy.lo, wy.hi);
    for (int k = 0; k < 2; k++) { /* shading first, under everything */
        if (!shown[k]) continue;
        corridor_line(f, quantity[k], lift, wx, wy, &line[k]);
        plcol0(fill_colour[k]);
        plfill(CORRIDOR_POINTS + 2, line[k].v, line[k].band);
    }
    double ydisp = draw_axes(AREA_X0, f->x1, AREA_Y0, AREA_Y1, wx, wy, 1);
    axis_labels("speed V [km/s]", "altitude h [km]", ydisp);
    for (int k = 0; k < 2; k++) {
        if (!shown[k]) continue;
        plcol0(line_colour[k]);
        pllsty(style[k]);
        plwidth(LIMIT_WIDTH);
        draw_runs(CORRIDOR_POINTS, line[k].v, line[k].h);
        pllsty(1);
    }
    for (int i = 0; i < f->n; i++)
        draw_series(f, i, v_speed, v_alt);
    legend_draw(f);
}

static void draw_states(figure *f)
{
    int alpha = f->s[0].lift_is_alpha;
    legend_series(f);
    layout(f);
    /* two equal columns, the right one shifted by room for its y labels;
     * the bottom row is taller: it holds the two control panels */
    double gap = 0.095, w = 0.5 * (f->x1 - AREA_X0 - gap);
    double lx0 = AREA_X0, lx1 = AREA_X0 + w, rx0 = f->x1 - w, rx1 = f->x1;
    double top0 = 0.575, bot1 = 0.49, mid = 0.5 * (AREA_Y0 + bot1);
    panel alt = {v_time, v_alt, NULL, "altitude h [km]", 1, 1, INFINITY, 0.0};
    panel spd = {v_time, v_speed, NULL, "speed V [km/s]", 1, 0, INFINITY, 0.0};
    panel gam = {v_time, v_gamma, "time [s]", "flight-path angle #gg [deg]", 1, 0, INFINITY, 0.0};
    panel lift = {v_time, v_lift, NULL, alpha ? "#ga [deg]" : "C#dL#u", 0, 0, INFINITY, 0.0};
    panel bank = {v_time, v_bank, "time [s]", "bank #gs [deg]", 1, 0, INFINITY, 0.0};
    page_title(f);
    draw_panel(f, &alt, lx0, lx1, top0, AREA_Y1);
    draw_panel(f, &spd, rx0, rx1, top0, AREA_Y1);
    draw_panel(f, &gam, lx0, lx1, AREA_Y0, bot1);
    draw_panel(f, &lift, rx0, rx1, mid + 0.012, bot1);
    draw_panel(f, &bank, rx0, rx1, AREA_Y0, mid - 0.012);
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
    layout(f);
    page_title(f);
    double h = (AREA_Y1 - AREA_Y0) / 3.0;
    for (int q = 0; q < HGV_NP; q++) {
        double top = AREA_Y1 - q * h;
        draw_panel(f, &p[q], AREA_X0, f->x1, top - h + 0.035, top);
    }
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
    legend_series(f);
    layout(f);
    page_title(f);
    draw_panel(f, &p, AREA_X0, f->x1, AREA_Y0, AREA_Y1);
    /* the window draw_panel chose, for the end markers */
    range wx, wy;
    panel_window(f, &p, &wx, &wy);
    plwidth(SERIES_WIDTH);
    for (int i = 0; i < f->n; i++) { /* a circle at each end: tracks that overlap still show where they end */
        const hgv_sample *end = &f->s[i].traj->s[f->s[i].traj->n - 1];
        double x = v_lon(&f->s[i], end), y = v_lat(&f->s[i], end);
        plcol0(series_colour(i));
        if (isfinite(x) && isfinite(y)) end_marker(f, x, y, wx, wy, AREA_X0, f->x1, AREA_Y0, AREA_Y1);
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
    if (o && (o->width < 100 || o->height < 100 || o->width > 20000 || o->height > 20000))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_plot", "page size %d x %d is outside 100 .. 20000",
                             o->width, o->height);
    return HGV_OK;
}

static void figure_free(figure *f)
{
    hgv_free(f->xs);
    hgv_free(f->ys);
    hgv_free(f->leg_opt);
    hgv_free(f->leg_width);
    hgv_free((void *)f->leg_text);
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
    f->ncap = CORRIDOR_POINTS;
    for (int i = 0; i < n; i++)
        if (s[i].traj->n > f->ncap) f->ncap = s[i].traj->n;
    size_t nl = (size_t)n + 2;
    f->xs = hgv_malloc(sizeof(PLFLT) * (size_t)f->ncap);
    f->ys = hgv_malloc(sizeof(PLFLT) * (size_t)f->ncap);
    f->leg_opt = hgv_malloc(sizeof(PLINT) * 4 * nl); /* opt, colour, style, text colour */
    f->leg_width = hgv_malloc(sizeof(PLFLT) * nl);
    f->leg_text = hgv_malloc(sizeof(char *) * nl);
    if (!f->xs || !f->ys || !f->leg_opt || !f->leg_width || !f->leg_text) {
        figure_free(f);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_plot", "no memory for a figure of %d points", f->ncap);
    }
    f->leg_colour = f->leg_opt + nl;
    f->leg_style = f->leg_opt + 2 * nl;
    f->leg_tcolour = f->leg_opt + 3 * nl;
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
        {"corridor", "altitude against speed, with the heat-flux and dynamic-pressure limit lines",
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
#include "io/plot_impl.h"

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
    size_t nl = (size_t)nlegend + 1;
    pg.f.leg_opt = hgv_malloc(sizeof(PLINT) * 4 * nl);
    pg.f.leg_width = hgv_malloc(sizeof(PLFLT) * nl);
    pg.f.leg_text = hgv_malloc(sizeof(char *) * nl);
    if (!pg.f.leg_opt || !pg.f.leg_width || !pg.f.leg_text)
        st = hgv_error_set(err, HGV_ERR_NOMEM, "hgv_plot", "no memory for a legend of %d entries", nlegend);
    if (st == HGV_OK) {
        pg.f.leg_colour = pg.f.leg_opt + nl, pg.f.leg_style = pg.f.leg_opt + 2 * nl;
        pg.f.leg_tcolour = pg.f.leg_opt + 3 * nl;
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
    *x0 = AREA_X0, *x1 = pg->f.x1, *y0 = AREA_Y0, *y1 = AREA_Y1;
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
}
