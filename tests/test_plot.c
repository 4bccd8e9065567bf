/* Plots (plot.h) and CSV read-back (csvread.h).
 *
 * The corridor's limit lines against closed forms (exponential air) and the
 * US Standard Atmosphere table; every figure kind written as PNG, PDF and
 * SVG from real flights of problems/hgv-a1-heuristics.ini and checked to be
 * a valid file of that format with drawn content; the error paths (which
 * must return, not exit, and leave no file); PLplot's silence on stderr;
 * and trajectory CSVs written by report.c read back by column name. */
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* cmocka.h needs the headers above */
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "io/plot_impl.h"
#include "hgv_a1_fixture.h"
#include "test_helpers.h"

#define DEG (M_PI / 180.0)

/* ---- fixtures ----------------------------------------------------------------- */

#define NCASES 3 /* glide, skip, bank-step: one climbing, one banking */
static const char *const case_names[NCASES] = {"glide", "skip", "bank-step"};

typedef struct {
    hgv_problem p;
    hgv_trajectory tr[NCASES];
    hgv_plot_series s[NCASES];
    hgv_plot_options o;
    char dir[64];
} fixture;

static int case_index(const hgv_problem *p, const char *name)
{
    for (int i = 0; i < p->ncases; i++)
        if (!strcmp(p->cases[i].name, name)) return i;
    return -1;
}

/* Fly three cases of the shipped heuristics problem, as `hgvopt simulate` does. */
static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    hgv_error err;
    assert_non_null(f);
    assert_int_equal(hgv_problem_read(HGV_SOURCE_DIR "/problems/hgv-a1-heuristics.ini", &f->p, &err), HGV_OK);
    for (int k = 0; k < NCASES; k++) {
        int i = case_index(&f->p, case_names[k]);
        hgv_model m;
        assert_true(i >= 0);
        assert_int_equal(hgv_problem_case_model(&f->p, i, &m, &err), HGV_OK);
        hgv_sim_options o = hgv_problem_sim_options(&f->p);
        const hgv_law *law = hgv_law_find(f->p.cases[i].law);
        assert_non_null(law);
        assert_int_equal(hgv_sim_run(&m, &o, f->p.x0, law->fn, (hgv_law_context[]){hgv_problem_law_context(&f->p)}, &f->tr[k], NULL, &err), HGV_OK);
        f->s[k] = (hgv_plot_series){.label = case_names[k], .traj = &f->tr[k]};
    }
    hgv_plot_options_default(&f->o);
    f->o.title = f->p.name;
    f->o.model = &f->p.model;
    memcpy(f->o.limit, f->p.limit, sizeof f->o.limit);
    snprintf(f->dir, sizeof f->dir, "/tmp/hgv_test_plot_XXXXXX");
    assert_non_null(mkdtemp(f->dir));
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    char cmd[128];
    for (int k = 0; k < NCASES; k++)
        hgv_trajectory_free(&f->tr[k]);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", f->dir);
    assert_int_equal(system(cmd), 0);
    free(f);
    return 0;
}

static long count(const char *hay, long size, const char *needle)
{
    long n = 0;
    size_t k = strlen(needle);
    for (long i = 0; i + (long)k <= size; i++)
        n += !memcmp(hay + i, needle, k);
    return n;
}

static unsigned be32(const unsigned char *b)
{
    return (unsigned)b[0] << 24 | b[1] << 16 | b[2] << 8 | b[3];
}

/* A PNG (signature, IHDR of the requested size) or PDF or SVG of
 * non-trivial size. Size floors: an empty 1200 x 900 white PNG compresses
 * to ~ 4 kB, a page of axes and three flights with thousands of points is
 * over 30 kB; an SVG with one polyline per series and axes is far over
 * 10 kB, a PDF with the same content over 5 kB. */
static void check_file(const char *path, hgv_plot_format fmt, int width, int height)
{
    long size = 0;
    char *b = hgv_test_slurp(path, &size);
    assert_non_null(b);
    if (fmt == HGV_PLOT_PNG) {
        static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        const unsigned char *u = (const unsigned char *)b;
        assert_true(size > 30000);
        assert_memory_equal(u, sig, 8);
        assert_memory_equal(u + 12, "IHDR", 4);
        assert_int_equal(be32(u + 16), width);
        assert_int_equal(be32(u + 20), height);
        assert_memory_equal(u + size - 8, "IEND", 4);
    } else if (fmt == HGV_PLOT_PDF) {
        assert_true(size > 5000);
        assert_memory_equal(b, "%PDF-", 5);
        assert_non_null(strstr(b + (size > 64 ? size - 64 : 0), "%%EOF"));
    } else {
        assert_true(size > 10000);
        assert_memory_equal(b, "<?xml", 5);
        assert_non_null(strstr(b, "<svg"));
        assert_non_null(strstr(b, "</svg>"));
        assert_true(count(b, size, "<polyline") >= NCASES); /* the flights are drawn */
    }
    free(b);
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* ---- the corridor's limit lines ------------------------------------------------- */

/* Exponential air and Sutton-Graves invert in closed form:
 * q = k sqrt(rho / R_n) V^3  =>  rho* = R_n (q / (k V^3))^2, and
 * qbar = rho V^2 / 2  =>  rho* = 2 qbar / V^2; then h* = H ln(rho0 / rho*).
 * Bisection stops at 1e-6 m; exp / log round-off at 1e5 m is ~1e-11 m: 1e-4 m. */
static void test_limit_altitude_closed_form(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const double v[] = {3000.0, 4000.0, 6500.0, 7500.0}, q = 5e6, qbar = 80e3, H = 7500.0, rho0 = 1.225;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        double h, rho_q = 0.5 * pow(q / (1.83e-4 * pow(v[i], 3)), 2), rho_p = 2.0 * qbar / (v[i] * v[i]);
        assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_HEAT, q, v[i], 0.25, 0.0, 150e3, &h), 1);
        assert_true(fabs(h - H * log(rho0 / rho_q)) < 1e-4);
        assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_QBAR, qbar, v[i], 0.25, 0.0, 150e3, &h), 1);
        assert_true(fabs(h - H * log(rho0 / rho_p)) < 1e-4);
    }
    /* 6500 m/s, the HGV-A1 entry speed: rho* = 4.949e-3 kg/m^3, h* = 41336.15 m by hand */
    double h;
    assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_HEAT, q, 6500.0, 0.25, 0.0, 150e3, &h), 1);
    assert_true(fabs(h - 41336.15) < 0.01);
}

/* The load factor in level flight at zero bank is n = (rho V^2 S / 2)
 * sqrt(C_L^2 + C_D^2) / (m g0) (lift and drag at C_L = 0.25, C_D = 0.05 +
 * 0.8 C_L^2 = 0.1 on HGV-A1), so n = 8 g at rho* = 2 n m g0 / (V^2 S
 * sqrt(C_L^2 + C_D^2)), h* = H ln(rho0 / rho*); 1e-4 m as above. */
static void test_load_factor_line_closed_form(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    const double v[] = {2000.0, 4000.0, 6500.0}, n = 8.0, cl = 0.25, cd = 0.05 + 0.8 * cl * cl;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        double h, rho = 2.0 * n * 1500.0 * HGV_G0 / (v[i] * v[i] * 4.0 * sqrt(cl * cl + cd * cd));
        assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_LOAD, n, v[i], cl, 0.0, 150e3, &h), 1);
        assert_true(fabs(h - 7500.0 * log(1.225 / rho)) < 1e-4);
    }
}

/* No crossing in the interval: at 500 m/s the sea-level heat flux is
 * 1.83e-4 sqrt(1.225 / 0.5) 500^3 = 35.8 kW/m^2 < 5 MW/m^2; at 7.5 km/s the
 * flux at 20 km exceeds 5 MW/m^2, so [0, 20 km] has no crossing either. */
static void test_limit_altitude_no_crossing(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    double h = -1.0;
    assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_HEAT, 5e6, 500.0, 0.25, 0.0, 150e3, &h), 0);
    assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_HEAT, 5e6, 7500.0, 0.25, 0.0, 20e3, &h), 0);
    assert_true(h == -1.0);
    assert_int_equal(hgv_plot_limit_altitude(NULL, HGV_P_HEAT, 5e6, 7500.0, 0.25, 0.0, 20e3, &h), 0);
    assert_int_equal(hgv_plot_limit_altitude(&m, HGV_NP, 5e6, 7500.0, 0.25, 0.0, 20e3, &h), 0);
}

/* US Standard Atmosphere 1976: rho(50 km) = 1.0269e-3 kg/m^3 (Table I).
 * The dynamic-pressure line for qbar = rho(50 km) V^2 / 2 must pass 50 km.
 * The model reproduces the table to 0.05 % (test_model.c), and the density
 * scale height there is ~7.9 km: 0.05 % is 4 m; 10 m allowed. */
static void test_limit_altitude_ussa76(void **state)
{
    (void)state;
    hgv_model m = hgv_a1();
    m.atmosphere.kind = HGV_ATMOSPHERE_USSA76;
    double v = 3000.0, h;
    assert_int_equal(hgv_plot_limit_altitude(&m, HGV_P_QBAR, 0.5 * 1.0269e-3 * v * v, v, 0.0, 0.0, 120e3, &h),
                     1);
    assert_true(fabs(h - 50e3) < 10.0);
}

/* ---- style and layout (plot_impl.h) ------------------------------------------------ */

/* CIE L*a*b* (D65) of an sRGB colour: the standard's own formulas
 * (IEC 61966-2-1 linearisation, the sRGB matrix, CIE 1976). */
static void lab(const int rgb[3], double out[3])
{
    double l[3], w[3] = {0.95047, 1.0, 1.08883}, f[3];
    for (int k = 0; k < 3; k++) {
        double c = rgb[k] / 255.0;
        l[k] = c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
    }
    double xyz[3] = {0.4124 * l[0] + 0.3576 * l[1] + 0.1805 * l[2],
                     0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2],
                     0.0193 * l[0] + 0.1192 * l[1] + 0.9505 * l[2]};
    for (int k = 0; k < 3; k++) {
        double t = xyz[k] / w[k], e = 6.0 / 29.0;
        f[k] = t > e * e * e ? cbrt(t) : t / (3 * e * e) + 4.0 / 29.0;
    }
    out[0] = 116 * f[1] - 16, out[1] = 500 * (f[0] - f[1]), out[2] = 200 * (f[1] - f[2]);
}

static double delta_e(const int a[3], const int b[3]) /* CIE76 */
{
    double p[3], q[3];
    lab(a, p), lab(b, q);
    return sqrt(pow(p[0] - q[0], 2) + pow(p[1] - q[1], 2) + pow(p[2] - q[2], 2));
}

/* 24 series, each its own colour-and-dash pair; two that share a colour
 * (i and i + 12) differ in dash; the twelve colours are more than 30
 * CIE76 units apart (about 13 just-noticeable differences of 2.3: another
 * hue, not another shade) and more than 25 from every limit line's colour,
 * with L* between 30 and 72 (dark enough on white, light enough to tell
 * from the black axes). The report's pair, glide-rn0.6 and skip-h9000
 * (series 8 and 16 of problems/paper-reference.ini), differs in colour. */
static void test_palette_24_distinct(void **state)
{
    (void)state;
    int rgb[24][3], dash[24], lim[HGV_NP][3];
    for (int i = 0; i < 24; i++)
        hgv_plot_series_style(i, rgb[i], &dash[i]);
    for (int q = 0; q < HGV_NP; q++)
        hgv_plot_limit_colour(q, lim[q]);
    for (int i = 0; i < 24; i++) {
        double l[3];
        lab(rgb[i], l);
        assert_true(l[0] >= 30.0 && l[0] <= 72.0);
        for (int q = 0; q < HGV_NP; q++)
            assert_true(delta_e(rgb[i], lim[q]) > 25.0);
        for (int j = i + 1; j < 24; j++) {
            int same = !memcmp(rgb[i], rgb[j], sizeof rgb[i]);
            assert_false(same && dash[i] == dash[j]);
            assert_int_equal(same, j == i + 12);
            if (!same) assert_true(delta_e(rgb[i], rgb[j]) > 30.0);
        }
    }
    assert_true(delta_e(rgb[8], rgb[16]) > 30.0);
    assert_true(dash[0] == 1 && dash[12] != 1);
}

/* hgv_plot_text_width follows PLplot's escapes: #u / #d draw nothing, #gX
 * one glyph, ## one '#'; it adds up glyph by glyph. */
static void test_text_width_escapes(void **state)
{
    (void)state;
    assert_true(hgv_plot_text_width("MW/m#u2#d") == hgv_plot_text_width("MW/m2"));
    assert_true(hgv_plot_text_width("C#dL#u") == hgv_plot_text_width("CL"));
    assert_true(hgv_plot_text_width("##") == hgv_plot_text_width("#"));
    assert_true(hgv_plot_text_width("#ga") == hgv_plot_text_width("#gb")); /* one Greek glyph, whichever */
    assert_true(hgv_plot_text_width("#ga") > 0.0 && hgv_plot_text_width("#u#d") == 0.0);
    hgv_test_close("additive", hgv_plot_text_width("glide-rn0.6"),
                   hgv_plot_text_width("glide") + hgv_plot_text_width("-rn0.6"), 1e-12, 0.0);
    assert_true(hgv_plot_text_width("mmmm") > hgv_plot_text_width("iiii"));
}

/* The legend strip: never wider than 21 % of the page, never narrower than
 * 10 %; a text that fits keeps its size (fit 1) inside the strip, one that
 * does not shrinks to fill it exactly (line sample 1.8, margins 2.4
 * character heights: the layout's own constants). On the 1200 x 900 PNG page
 * (423.3 mm wide at 72 dpi; characters 6.667 mm at the figures' scale) the
 * 24 case names of problems/paper-reference.ini keep at least 0.65 of the
 * legend's text size (~12 px high). */
static void test_legend_fit(void **state)
{
    (void)state;
    const double ht = 6.667, page = 423.3, text = 0.9 * ht;
    double fit, w = hgv_plot_legend_fit(1.0, ht, page, &fit);
    assert_true(w == 0.10 && fit == 1.0);
    w = hgv_plot_legend_fit(1000.0, ht, page, &fit);
    assert_true(w == 0.21 && fit < 0.1);
    hgv_test_close("fills the strip", (1.8 + 2.4) * text + fit * 1000.0 * text, w * page, 1e-12, 0.0);
    double wide = hgv_plot_text_width("bank-constant-h6000"); /* the longest case name */
    w = hgv_plot_legend_fit(wide, ht, page, &fit);
    assert_true(w <= 0.21 && fit >= 0.65);
    w = hgv_plot_legend_fit(hgv_plot_text_width("ballistic"), ht, page, &fit);
    assert_true(fit == 1.0 &&
                (1.8 + 2.4) * text + hgv_plot_text_width("ballistic") * text <= w * page + 1e-9);
}

/* Time windows of active spans: 10 % of the spans on each side, at least
 * 5 % of the largest |t| and 1 s (the contract of plot_impl.h, exactly). */
static void test_span_window(void **state)
{
    (void)state;
    double lo, hi;
    hgv_plot_span_window(100.4, 101.4, &lo, &hi); /* one second at t = 100 s: pad 5.07 s */
    hgv_test_close("lo", lo, 100.4 - 0.05 * 101.4, 1e-12, 0.0);
    hgv_test_close("hi", hi, 101.4 + 0.05 * 101.4, 1e-12, 0.0);
    hgv_plot_span_window(90.0, 815.0, &lo, &hi); /* wide spans: 10 % of 725 s */
    hgv_test_close("lo", lo, 90.0 - 72.5, 1e-12, 0.0);
    hgv_test_close("hi", hi, 815.0 + 72.5, 1e-12, 0.0);
    hgv_plot_span_window(0.0, 0.0, &lo, &hi); /* an instant at 0: the 1 s floor */
    assert_true(lo == -1.0 && hi == 1.0);
    hgv_plot_span_window(INFINITY, -INFINITY, &lo, &hi); /* nothing active: 0 .. 1, padded */
    assert_true(lo == -1.0 && hi == 2.0);
}

/* A label along the line y = x (window 0 .. 10 both ways, 10 mm per unit):
 * 20 x 5 mm, parallel to the line (direction (1, 1)), its centre 0.65 h =
 * 3.25 mm under it (1e-9 mm); with data covering the line's lower half
 * (x < 6) it moves onto the upper half; a line shorter than the label, or
 * one too curved to hold it straight, gets none. */
static void test_line_label(void **state)
{
    (void)state;
    enum { N = 101 };
    double x[N], y[N], cx, cy, dx, dy, px[400], py[400];
    for (int k = 0; k < N; k++)
        x[k] = y[k] = 0.1 * k;
    assert_int_equal(hgv_plot_line_label(N, x, y, 20.0, 5.0, 0, 10, 0, 10, 10.0, 10.0, 0, 0, NULL, NULL, &cx,
                                         &cy, &dx, &dy),
                     1);
    hgv_test_close("parallel", dy / dx, 1.0, 1e-12, 0.0);
    hgv_test_close("under it", (10.0 * cx - 10.0 * cy) / sqrt(2.0), 3.25, 0.0, 1e-9);
    int np = 0;
    for (int i = 0; i < 20; i++)
        for (int j = 0; j < 20; j++)
            if (0.3 * i < 6.0) px[np] = 0.3 * i, py[np] = 0.3 * j, np++;
    assert_int_equal(
        hgv_plot_line_label(N, x, y, 20.0, 5.0, 0, 10, 0, 10, 10.0, 10.0, np, np, px, py, &cx, &cy, &dx, &dy),
        1);
    for (int q = 0; q < np; q++) { /* no data point in the 20 x 5 mm box, which lies along (1, 1) */
        double along = 10.0 * ((px[q] - cx) + (py[q] - cy)) / sqrt(2.0),
               across = 10.0 * ((px[q] - cx) - (py[q] - cy)) / sqrt(2.0);
        assert_false(fabs(along) <= 10.0 && fabs(across) <= 2.5);
    }
    assert_true(cx > 5.7); /* on the clear half */
    assert_int_equal(hgv_plot_line_label(N, x, y, 200.0, 5.0, 0, 10, 0, 10, 10.0, 10.0, 0, 0, NULL, NULL, &cx,
                                         &cy, &dx, &dy),
                     0);
    for (int k = 0; k < N; k++) /* a circle of radius 1 (10 mm): no 20 mm straight stretch */
        x[k] = 5.0 + cos(2 * M_PI * k / (N - 1)), y[k] = 5.0 + sin(2 * M_PI * k / (N - 1));
    assert_int_equal(hgv_plot_line_label(N, x, y, 20.0, 5.0, 0, 10, 0, 10, 10.0, 10.0, 0, 0, NULL, NULL, &cx,
                                         &cy, &dx, &dy),
                     0);
}

/* ---- figures ---------------------------------------------------------------------- */

static void test_every_figure_every_format(void **state)
{
    fixture *f = *state;
    const hgv_plot_format fmts[] = {HGV_PLOT_PNG, HGV_PLOT_PDF, HGV_PLOT_SVG};
    for (const hgv_plot_figure *fig = hgv_plot_figures(); fig->name; fig++)
        for (int k = 0; k < 3; k++) {
            char path[256], tmp[270];
            hgv_error err;
            snprintf(path, sizeof path, "%s/%s.%s", f->dir, fig->name, hgv_plot_format_ext(fmts[k]));
            assert_int_equal(fig->fn(path, f->s, NCASES, &f->o, &err), HGV_OK);
            check_file(path, fmts[k], f->o.width, f->o.height);
            snprintf(tmp, sizeof tmp, "%s.tmp", path);
            assert_false(exists(tmp)); /* written atomically: no temporary left */
        }
    int n = 0;
    for (const hgv_plot_figure *fig = hgv_plot_figures(); fig->name; fig++)
        n++;
    assert_int_equal(n, 4);
}

/* Page size from the options; one series; no limits, no model (no lines). */
static void test_options(void **state)
{
    fixture *f = *state;
    char path[256];
    hgv_error err;
    hgv_plot_options o;
    hgv_plot_options_default(&o);
    o.width = 1600, o.height = 1000;
    snprintf(path, sizeof path, "%s/one.PNG", f->dir); /* extension case-insensitive */
    assert_int_equal(hgv_plot_corridor(path, f->s, 1, &o, &err), HGV_OK);
    check_file(path, HGV_PLOT_PNG, 1600, 1000);
    snprintf(path, sizeof path, "%s/defaults.png", f->dir);
    assert_int_equal(hgv_plot_path(path, f->s, 1, NULL, &err), HGV_OK); /* NULL options: defaults */
    check_file(path, HGV_PLOT_PNG, 1200, 900);
    /* a target: a box of final longitude and latitude bounds, then a fixed point, then one bound */
    hgv_plot_options t = f->o;
    t.target_lon[0] = 10 * DEG, t.target_lon[1] = 12 * DEG, t.target_lat[0] = -0.1 * DEG,
    t.target_lat[1] = 0.1 * DEG;
    snprintf(path, sizeof path, "%s/target-box.svg", f->dir);
    assert_int_equal(hgv_plot_ground_track(path, f->s, NCASES, &t, &err), HGV_OK);
    check_file(path, HGV_PLOT_SVG, 0, 0);
    long size = 0;
    char *svg = hgv_test_slurp(path, &size);
    long with = count(svg, size, "<polyline");
    free(svg);
    t.target_lon[1] = t.target_lon[0], t.target_lat[1] = t.target_lat[0];
    assert_int_equal(hgv_plot_ground_track(path, f->s, NCASES, &t, &err), HGV_OK);
    t.target_lat[0] = -INFINITY, t.target_lat[1] = INFINITY, t.target_lon[1] = INFINITY;
    assert_int_equal(hgv_plot_ground_track(path, f->s, NCASES, &t, &err), HGV_OK);
    snprintf(path, sizeof path, "%s/no-target.svg", f->dir);
    assert_int_equal(hgv_plot_ground_track(path, f->s, NCASES, &f->o, &err), HGV_OK);
    svg = hgv_test_slurp(path, &size);
    assert_true(with >= count(svg, size, "<polyline") + 4); /* the box's four sides are drawn */
    free(svg);
}

/* Errors are returned (PLplot would exit on an unopenable file) and leave
 * no file behind. */
static void test_errors(void **state)
{
    fixture *f = *state;
    char path[256];
    hgv_error err;
    hgv_plot_format fmt;
    snprintf(path, sizeof path, "%s/x.gif", f->dir);
    assert_int_equal(hgv_plot_states(path, f->s, NCASES, &f->o, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, ".png"));
    assert_int_equal(hgv_plot_format_of("a.svg", &fmt, &err), HGV_OK);
    assert_int_equal(fmt, HGV_PLOT_SVG);
    assert_int_equal(hgv_plot_format_of("noext", &fmt, &err), HGV_ERR_INPUT);
    snprintf(path, sizeof path, "%s/no/such/dir/x.png", f->dir);
    assert_int_equal(hgv_plot_states(path, f->s, NCASES, &f->o, &err), HGV_ERR_IO);
    assert_false(exists(path));
    snprintf(path, sizeof path, "%s/x.png", f->dir);
    assert_int_equal(hgv_plot_states(path, f->s, 0, &f->o, &err), HGV_ERR_INPUT);
    hgv_trajectory empty = {0, 0, NULL};
    hgv_plot_series s = {.label = "empty", .traj = &empty};
    assert_int_equal(hgv_plot_states(path, &s, 1, &f->o, &err), HGV_ERR_INPUT);
    hgv_plot_options o = f->o;
    o.width = 10;
    assert_int_equal(hgv_plot_states(path, f->s, 1, &o, &err), HGV_ERR_INPUT);
    assert_false(exists(path));
}

/* Non-finite samples break the line instead of failing the figure. */
static void test_nonfinite_samples(void **state)
{
    fixture *f = *state;
    char path[256];
    hgv_error err;
    hgv_trajectory t;
    assert_int_equal(hgv_trajectory_init(&t, f->tr[0].n, &err), HGV_OK);
    for (int k = 0; k < f->tr[0].n; k++) {
        hgv_sample s = f->tr[0].s[k];
        if (k % 97 == 5) s.x[HGV_X_H] = NAN, s.path[HGV_P_HEAT] = INFINITY;
        assert_int_equal(hgv_trajectory_push(&t, &s, &err), HGV_OK);
    }
    hgv_plot_series s = {.label = "holes", .traj = &t};
    snprintf(path, sizeof path, "%s/holes.svg", f->dir);
    assert_int_equal(hgv_plot_states(path, &s, 1, &f->o, &err), HGV_OK);
    snprintf(path, sizeof path, "%s/holes.png", f->dir);
    assert_int_equal(hgv_plot_path(path, &s, 1, &f->o, &err), HGV_OK);
    hgv_trajectory_free(&t);
}

/* Nothing reaches stderr: PLplot's abort messages are captured. */
static void test_silent(void **state)
{
    fixture *f = *state;
    char path[256], log[256];
    hgv_error err;
    snprintf(log, sizeof log, "%s/stderr.txt", f->dir);
    fflush(stderr);
    int saved = dup(2), fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
    hgv_status st[4];
    int k = 0;
    for (const hgv_plot_figure *fig = hgv_plot_figures(); fig->name; fig++, k++) {
        snprintf(path, sizeof path, "%s/quiet-%s.png", f->dir, fig->name);
        st[k] = fig->fn(path, f->s, NCASES, &f->o, &err);
    }
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    for (k = 0; k < 4; k++)
        assert_int_equal(st[k], HGV_OK);
    struct stat sb;
    assert_int_equal(stat(log, &sb), 0);
    assert_int_equal(sb.st_size, 0);
}

/* ---- CSV read-back -------------------------------------------------------------------- */

/* report.c prints %.12g: 12 significant digits, so 1e-11 relative; the
 * degree round trip adds ~1e-16. Exact zeros stay exact. */
static void assert_close(double got, double want)
{
    assert_true(fabs(got - want) <= 1e-11 * fabs(want));
}

static void check_roundtrip(const hgv_trajectory *a, const hgv_trajectory *b, int paper)
{
    assert_int_equal(a->n, b->n);
    for (int k = 0; k < a->n; k++) {
        assert_close(b->s[k].t, a->s[k].t);
        for (int i = 0; i < HGV_NX; i++)
            assert_close(b->s[k].x[i], paper && i == HGV_X_PSI ? 0.0 : a->s[k].x[i]);
        for (int i = 0; i < HGV_NU; i++)
            assert_close(b->s[k].u[i], a->s[k].u[i]);
        for (int i = 0; i < HGV_NP; i++)
            assert_close(b->s[k].path[i], a->s[k].path[i]);
    }
}

/* A zone's circle: every point at central angle radius / R from the centre
 * (spherical law of cosines, to 1e-12 rad), closed, and reaching
 * latitude centre +- radius / R due north and south (bearings 0 and 180
 * deg, points 0 and n/2 of an odd n), for a zone at 40 deg N. */
static void test_zone_circle(void **state)
{
    (void)state;
    const double R = 6371e3, D = M_PI / 180.0;
    hgv_zone z;
    memset(&z, 0, sizeof z);
    z.latitude = 40.0 * D, z.longitude = 25.0 * D, z.radius = 500e3;
    enum { N = 41 };
    double lon[N], lat[N], rho = z.radius / R;
    hgv_plot_zone_circle(&z, R, N, lon, lat);
    for (int k = 0; k < N; k++) {
        double c = sin(z.latitude) * sin(lat[k] * D) + cos(z.latitude) * cos(lat[k] * D) * cos(lon[k] * D - z.longitude);
        hgv_test_close("central angle", acos(fmin(1.0, c)), rho, 0.0, 1e-12);
    }
    hgv_test_close("closed (lon)", lon[N - 1], lon[0], 0.0, 1e-9);
    hgv_test_close("north point", lat[0] * D, z.latitude + rho, 0.0, 1e-12);
    hgv_test_close("south point", lat[N / 2] * D, z.latitude - rho, 0.0, 1e-12);
}

/* A waypoint's capture circle: the zone circle's geometry (one formula:
 * the same points, bit for bit, as a zone of that centre and radius), every
 * point at central angle capture_radius / R from the centre (1e-12 rad). */
static void test_waypoint_circle(void **state)
{
    (void)state;
    const double R = 6371e3, D = M_PI / 180.0;
    hgv_waypoint w;
    hgv_zone z;
    memset(&w, 0, sizeof w), memset(&z, 0, sizeof z);
    w.latitude = z.latitude = -1.0 * D, w.longitude = z.longitude = 45.0 * D;
    w.capture_radius = z.radius = 1e3;
    enum { N = 33 };
    double lon[N], lat[N], zlon[N], zlat[N];
    hgv_plot_waypoint_circle(&w, R, N, lon, lat);
    hgv_plot_zone_circle(&z, R, N, zlon, zlat);
    assert_memory_equal(lon, zlon, sizeof lon);
    assert_memory_equal(lat, zlat, sizeof lat);
    for (int k = 0; k < N; k++) { /* haversine: no cancellation at 1 km */
        double a = sin(0.5 * (lat[k] * D - w.latitude)), b = sin(0.5 * (lon[k] * D - w.longitude));
        double c = 2.0 * asin(sqrt(a * a + cos(w.latitude) * cos(lat[k] * D) * b * b));
        hgv_test_close("central angle", c, w.capture_radius / R, 0.0, 1e-12);
    }
}

/* The sample at a time: a sample itself, bit for bit, at its own time;
 * halfway between two, their mean (1e-12 relative); outside: none. */
static void test_sample_at(void **state)
{
    fixture *f = *state;
    const hgv_trajectory *t = &f->tr[0];
    hgv_sample q;
    for (int k = 0; k < t->n; k += t->n / 7 + 1) {
        assert_int_equal(hgv_plot_sample_at(t, t->s[k].t, &q), 1);
        assert_memory_equal(&q, &t->s[k], sizeof q);
    }
    int k = t->n / 2;
    assert_int_equal(hgv_plot_sample_at(t, 0.5 * (t->s[k].t + t->s[k + 1].t), &q), 1);
    hgv_test_close("mean altitude", q.x[HGV_X_H], 0.5 * (t->s[k].x[HGV_X_H] + t->s[k + 1].x[HGV_X_H]), 1e-12,
                   0.0);
    assert_int_equal(hgv_plot_sample_at(t, t->s[t->n - 1].t + 1.0, &q), 0);
    assert_int_equal(hgv_plot_sample_at(t, NAN, &q), 0);
}

/* Labels beside a point (window 0 .. 100 both ways, 1 mm per unit, a label
 * 20 x 5 mm, 2 mm from the point): with nothing near, right of the point,
 * its centre at x + 10 + 2 (1e-12); a vertical line through the point
 * sends it off the line; lines through all eight places next to it send it
 * away (2: a leader), into a clear box; a label already there (a point
 * from nlight on) is avoided. */
static void test_point_label(void **state)
{
    (void)state;
    double cx, cy;
    assert_int_equal(hgv_plot_point_label(50, 50, 20, 5, 2, 0, 100, 0, 100, 1, 1, 0, 0, NULL, NULL, &cx, &cy),
                     1);
    hgv_test_close("right", cx, 62.0, 0.0, 1e-12);
    hgv_test_close("level", cy, 50.0, 0.0, 1e-12);
    double vx[3] = {50, 50, NAN}, vy[3] = {0, 100, NAN};
    assert_int_equal(hgv_plot_point_label(50, 50, 20, 5, 2, 0, 100, 0, 100, 1, 1, 3, 3, vx, vy, &cx, &cy), 1);
    assert_true(fabs(cx - 50) >= 10.0); /* the box, 20 wide, is clear of x = 50 */
    /* horizontal lines 1 mm above and below the point and two verticals 2 mm either side: every place next to
     * it is crossed */
    double gx[12] = {0, 100, NAN, 0, 100, NAN, 48, 48, NAN, 52, 52, NAN},
           gy[12] = {49, 49, NAN, 51, 51, NAN, 0, 100, NAN, 0, 100, NAN};
    assert_int_equal(hgv_plot_point_label(50, 50, 20, 5, 2, 0, 100, 0, 100, 1, 1, 12, 12, gx, gy, &cx, &cy),
                     2);
    assert_true((fabs(cy - 50) >= 1.0 + 2.5) && (fabs(cx - 48) >= 10 || cx > 52 + 10 || cx < 48 - 10));
    double lx[2] = {62, 0}, ly[2] = {50, 0}; /* another label's point where the free place would be */
    assert_int_equal(hgv_plot_point_label(50, 50, 20, 5, 2, 0, 100, 0, 100, 1, 1, 1, 0, lx, ly, &cx, &cy), 1);
    assert_true(fabs(cx - 62) > 10.0 || fabs(cy - 50) > 2.5);
}

/* Labels in rows: clamped inside [lo, hi]; one that would overlap the one
 * before goes up a row; no two in a row closer than the gap; a label that
 * fits in no row, or is wider than the axis (infinite: left out), is -1. */
static void test_label_rows(void **state)
{
    (void)state;
    double x[5] = {1, 30, 34, 36, 60}, w[5] = {10, 10, 10, 10, INFINITY}, cx[5];
    int row[5];
    assert_int_equal(hgv_plot_label_rows(5, x, w, 0, 100, 1, 2, cx, row), 3);
    hgv_test_close("clamped", cx[0], 5.0, 0.0, 1e-12);
    assert_int_equal(row[0], 0);
    assert_int_equal(row[1], 0);
    assert_int_equal(row[2], 1);
    assert_int_equal(row[3], -1); /* 36: within 10 + 1 of 30 (row 0) and of 34 (row 1) */
    assert_int_equal(row[4], -1);
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < i; j++)
            if (row[i] >= 0 && row[i] == row[j]) assert_true(fabs(cx[i] - cx[j]) >= 0.5 * (w[i] + w[j]) + 1);
}

/* How often PLplot's SVG driver holds the text `text` whole: it writes each
 * character as a reference (&#x61; for a) inside a tspan. */
static long svg_texts(const char *svg, long size, const char *text)
{
    char pat[512];
    size_t n = (size_t)snprintf(pat, sizeof pat, ">");
    for (const char *c = text; *c && n + 16 < sizeof pat; c++)
        n += (size_t)snprintf(pat + n, sizeof pat - n, "&#x%x;", (unsigned char)*c);
    snprintf(pat + n, sizeof pat - n, "</tspan>");
    return count(svg, size, pat);
}

/* A solve through waypoints (problems/cavh-waypoints.ini on 40 intervals,
 * no coarse start, no recheck: ~2 s) drawn as hgvopt plot draws it: the
 * CSV's phase column gives the legs, each ending at the solution's leg end
 * time r.phase_t within 1e-9 s (the CSV's 12 significant digits of times
 * below 1000 s round to 1e-9 s, so half of that is the error); the
 * boundaries are named after the waypoints; the corridor's marker of each
 * is the CSV row at that time, bit for bit, and so the solution's state
 * at the boundary point to the CSV's 1e-11 relative; the four figures
 * name both waypoints (SVG text), and a figure without boundaries has no
 * "phase boundary" legend entry. */
static void test_leg_boundaries(void **state)
{
    fixture *f = *state;
    hgv_problem *p = hgv_test_problem("cavh-waypoints.ini");
    hgv_entry_options o;
    hgv_entry_solution sol;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    o.intervals = 40, o.coarse_intervals = 0, o.recheck = 0;
    if (hgv_entry_solve(p, &o, &sol, &err) != HGV_OK) fail_msg("solve: %s", err.message);
    assert_int_equal(sol.r.nphases, 3);
    char csv[256], path[256];
    snprintf(csv, sizeof csv, "%s/legs.csv", f->dir);
    assert_int_equal(hgv_entry_write_csv(csv, p, &sol, &err), HGV_OK);
    hgv_csv_table t;
    hgv_csv_legs legs;
    hgv_trajectory tr;
    assert_int_equal(hgv_csv_read(csv, &t, &err), HGV_OK);
    assert_int_equal(hgv_csv_to_trajectory(&t, csv, &tr, NULL, &err), HGV_OK);
    assert_int_equal(hgv_csv_read_legs(&t, csv, &legs, &err), HGV_OK);
    assert_int_equal(legs.n, 3);
    for (int k = 0; k < legs.n; k++) {
        assert_true(sol.r.phase_t[k + 1] < 1000.0 || k == legs.n - 1); /* the 1e-9 s above */
        hgv_test_close("leg end", legs.end[k], sol.r.phase_t[k + 1], k == legs.n - 1 ? 1e-11 : 0.0,
                       k == legs.n - 1 ? 0.0 : 1e-9);
    }
    hgv_plot_boundary b[HGV_MAX_PHASES];
    assert_int_equal(hgv_plot_boundaries(p, legs.n, legs.end, b), 2);
    for (int k = 0; k < 2; k++) {
        hgv_sample q;
        const double *xb = sol.x + (size_t)sol.r.phase_point[k + 1] * HGV_NX;
        assert_string_equal(b[k].name, p->waypoints[k].name);
        assert_int_equal(hgv_plot_sample_at(&tr, b[k].t, &q), 1);
        int row = 0;
        while (row < tr.n && tr.s[row].t != b[k].t)
            row++;
        assert_true(row < tr.n);
        assert_memory_equal(&q, &tr.s[row], sizeof q);
        hgv_test_close("boundary speed", q.x[HGV_X_V], xb[HGV_X_V], 1e-11, 0.0);
        hgv_test_close("boundary altitude", q.x[HGV_X_H], xb[HGV_X_H], 1e-11, 0.0);
    }
    hgv_plot_series s = {
        .label = "max-velocity", .traj = &tr, .lift_is_alpha = 1, .boundaries = b, .nboundaries = 2};
    hgv_plot_options po;
    hgv_plot_options_default(&po);
    hgv_plot_options_problem(&po, p);
    for (const hgv_plot_figure *fig = hgv_plot_figures(); fig->name; fig++) {
        long size = 0;
        snprintf(path, sizeof path, "%s/legs-%s.svg", f->dir, fig->name);
        assert_int_equal(fig->fn(path, &s, 1, &po, &err), HGV_OK);
        char *svg = hgv_test_slurp(path, &size);
        assert_non_null(svg);
        if (!(svg_texts(svg, size, "alpha") >= 1 && svg_texts(svg, size, "bravo") >= 1))
            fail_msg("%s does not name both waypoints", path);
        if (strcmp(fig->name, "groundtrack") && svg_texts(svg, size, "phase boundary") != 1)
            fail_msg("%s has no legend entry of the boundaries", path);
        free(svg);
    }
    snprintf(path, sizeof path, "%s/single.svg", f->dir);
    assert_int_equal(hgv_plot_corridor(path, f->s, NCASES, &f->o, &err), HGV_OK);
    long size = 0;
    char *svg = hgv_test_slurp(path, &size);
    assert_int_equal(svg_texts(svg, size, "phase boundary"), 0);
    assert_true(svg_texts(svg, size, "glide") >= 1); /* the search itself finds text */
    free(svg);
    s.nboundaries = HGV_MAX_PHASES; /* more boundaries than legs can have */
    assert_int_equal(hgv_plot_corridor(path, &s, 1, &po, &err), HGV_ERR_INPUT);
    hgv_trajectory_free(&tr);
    hgv_csv_free(&t);
    hgv_entry_solution_free(&sol);
    free(p);
}

static void test_csv_roundtrip(void **state)
{
    fixture *f = *state;
    char path[256];
    hgv_error err;
    hgv_model m = hgv_a1();
    hgv_csv_table t;
    hgv_trajectory back;
    hgv_csv_trajectory_info info;
    snprintf(path, sizeof path, "%s/bank-step.csv", f->dir);
    assert_int_equal(hgv_report_write_csv(path, &f->tr[2], &m, HGV_SIM_3DOF, &err), HGV_OK);
    assert_int_equal(hgv_csv_read(path, &t, &err), HGV_OK);
    assert_int_equal(t.nrows, f->tr[2].n);
    assert_int_equal(t.ncols, 14);
    assert_int_equal(hgv_csv_column(&t, "time_s"), 0);
    assert_int_equal(hgv_csv_column(&t, "crossrange_m"), 13);
    assert_int_equal(hgv_csv_column(&t, "no_such"), -1);
    /* bank-step's first bank is -50 deg (design.md): in the CSV in degrees */
    assert_close(hgv_csv_value(&t, 0, hgv_csv_column(&t, "bank_deg")), -50.0);
    assert_int_equal(hgv_csv_to_trajectory(&t, path, &back, &info, &err), HGV_OK);
    assert_int_equal(info.lift_is_alpha, 0);
    assert_int_equal(info.paper, 0);
    check_roundtrip(&f->tr[2], &back, 0);
    hgv_trajectory_free(&back);
    hgv_csv_free(&t);

    /* paper mode: theta_deg / phi_deg and no heading; angle-of-attack control */
    m.vehicle.aero.kind = HGV_AERO_SHUTTLE;
    snprintf(path, sizeof path, "%s/paper.csv", f->dir);
    assert_int_equal(hgv_report_write_csv(path, &f->tr[0], &m, HGV_SIM_PAPER, &err), HGV_OK);
    assert_int_equal(hgv_csv_read(path, &t, &err), HGV_OK);
    assert_true(hgv_csv_column(&t, "theta_deg") >= 0 && hgv_csv_column(&t, "heading_deg") < 0);
    assert_int_equal(hgv_csv_to_trajectory(&t, path, &back, &info, &err), HGV_OK);
    assert_int_equal(info.lift_is_alpha, 1);
    assert_int_equal(info.paper, 1);
    check_roundtrip(&f->tr[0], &back, 1);
    hgv_trajectory_free(&back);
    hgv_csv_free(&t);
}

static void test_csv_parse(void **state)
{
    (void)state;
    hgv_csv_table t;
    hgv_error err;
    /* CRLF, blanks around cells, nan / inf, a trailing blank line */
    assert_int_equal(hgv_csv_parse("a, b ,c\r\n1,2.5, -3e2\r\nnan,inf,-0\r\n\r\n", "mem", &t, &err), HGV_OK);
    assert_int_equal(t.ncols, 3);
    assert_int_equal(t.nrows, 2);
    assert_int_equal(hgv_csv_column(&t, "b"), 1);
    assert_true(hgv_csv_value(&t, 0, 2) == -300.0);
    assert_true(isnan(hgv_csv_value(&t, 1, 0)) && isinf(hgv_csv_value(&t, 1, 1)));
    hgv_csv_free(&t);

    assert_int_equal(hgv_csv_parse("a,b\n1,2\n3\n", "short.csv", &t, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 3);
    assert_string_equal(err.file, "short.csv");
    hgv_csv_free(&t);
    assert_int_equal(hgv_csv_parse("a,b\n1,x2\n", "word.csv", &t, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 2);
    assert_string_equal(err.key, "b");
    hgv_csv_free(&t);
    assert_int_equal(hgv_csv_parse("a,,c\n", "noname.csv", &t, &err), HGV_ERR_INPUT);
    hgv_csv_free(&t);
    assert_int_equal(hgv_csv_parse("\n\n", "empty.csv", &t, &err), HGV_ERR_INPUT);
    hgv_csv_free(&t);
    assert_int_equal(hgv_csv_read("/nonexistent/x.csv", &t, &err), HGV_ERR_IO);
    hgv_csv_free(&t);

    /* a table that is not a trajectory names the missing column */
    hgv_trajectory tr;
    assert_int_equal(hgv_csv_parse("time_s,altitude_m\n0,1\n", "t.csv", &t, &err), HGV_OK);
    assert_int_equal(hgv_csv_to_trajectory(&t, "t.csv", &tr, NULL, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "longitude_deg"));
    hgv_trajectory_free(&tr);
    hgv_csv_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limit_altitude_closed_form),
        cmocka_unit_test(test_limit_altitude_no_crossing),
        cmocka_unit_test(test_limit_altitude_ussa76),
        cmocka_unit_test(test_load_factor_line_closed_form),
        cmocka_unit_test(test_palette_24_distinct),
        cmocka_unit_test(test_text_width_escapes),
        cmocka_unit_test(test_legend_fit),
        cmocka_unit_test(test_span_window),
        cmocka_unit_test(test_line_label),
        cmocka_unit_test(test_csv_parse),
        cmocka_unit_test_setup_teardown(test_every_figure_every_format, setup, teardown),
        cmocka_unit_test_setup_teardown(test_options, setup, teardown),
        cmocka_unit_test_setup_teardown(test_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nonfinite_samples, setup, teardown),
        cmocka_unit_test_setup_teardown(test_silent, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csv_roundtrip, setup, teardown),
        cmocka_unit_test(test_zone_circle),
        cmocka_unit_test(test_waypoint_circle),
        cmocka_unit_test(test_point_label),
        cmocka_unit_test(test_label_rows),
        cmocka_unit_test_setup_teardown(test_sample_at, setup, teardown),
        cmocka_unit_test_setup_teardown(test_leg_boundaries, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
