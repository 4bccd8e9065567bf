/* Tabulated aerodynamics ([vehicle] aero = table): the spline reproduces
 * the grid, is C^2 across cell borders and beyond the ends, its jets match
 * central differences, bad tables are refused with file, line and column,
 * and a table sampled from a parabolic polar reproduces the polar's solve. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"

#define DEG (M_PI / 180.0)
#define DATA HGV_SOURCE_DIR "/data/"
#define PROBLEMS HGV_SOURCE_DIR "/problems/"

static hgv_problem *load(const char *path)
{
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_non_null(p);
    if (hgv_problem_read(path, p, &err) != HGV_OK) fail_msg("%s: %s", path, err.message);
    return p;
}

static void coeffs(const hgv_aero *a, double mach, double alpha, double *cl, double *cd)
{
    hgv_jet l, d;
    hgv_aero_coefficients(a, hgv_jet_const(alpha), hgv_jet_const(mach), &l, &d);
    *cl = l.v, *cd = d.v;
}

/* Every grid point of data/cavh-aero.csv, read independently here, comes
 * back from the spline to rounding (1e-13), and the data README's check
 * value M = 10, alpha = 10 deg: C_L = 0.379903, C_D = 0.113747. */
static void test_reproduces_grid(void **state)
{
    (void)state;
    hgv_problem *p = load(PROBLEMS "cavh-max-range.ini");
    const hgv_aero *a = &p->model.vehicle.aero;
    assert_int_equal(a->kind, HGV_AERO_TABLE);
    assert_int_equal(a->table.nm, 16);
    assert_int_equal(a->table.na, 13);
    FILE *f = fopen(DATA "cavh-aero.csv", "r");
    assert_non_null(f);
    char line[256];
    int n = 0;
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    while (fgets(line, sizeof line, f)) {
        double m, al, cl, cd, l, d;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf", &m, &al, &cl, &cd), 4);
        coeffs(a, m, al * DEG, &l, &d);
        assert_true(fabs(l - cl) < 1e-13 && fabs(d - cd) < 1e-13);
        n++;
    }
    fclose(f);
    assert_int_equal(n, 208);
    double l, d;
    coeffs(a, 10.0, 10.0 * DEG, &l, &d);
    assert_true(fabs(l - 0.379903) < 5e-7 && fabs(d - 0.113747) < 5e-7);
    /* the lift control is alpha, its bounds default to the table's range */
    assert_true(hgv_aero_control_is_alpha(a));
    free(p);
}

/* Second derivatives (from the jets) on either side of every interior knot
 * and of both ends (where the linear continuation starts) agree: the
 * spline and its continuation are C^2. One-sided distance 1e-7 of a cell
 * moves f'' by ~f''' 1e-7 ~ 1e-6 of its size; 1e-4 relative to the largest
 * second derivative leaves margin and catches a jump (O(1)). */
static void second(const hgv_aero *a, double m, double al, double h[2][3])
{
    hgv_jet l, d;
    hgv_aero_coefficients(a, hgv_jet_var(al, 1, 2), hgv_jet_var(m, 0, 2), &l, &d);
    for (int c = 0; c < 2; c++) {
        const hgv_jet *j = c ? &d : &l;
        h[c][0] = hgv_jet_hess(j, 0, 0), h[c][1] = hgv_jet_hess(j, 0, 1), h[c][2] = hgv_jet_hess(j, 1, 1);
    }
}

static void test_c2_across_borders(void **state)
{
    (void)state;
    hgv_problem *p = load(PROBLEMS "cavh-max-range.ini");
    const hgv_aero *a = &p->model.vehicle.aero;
    const hgv_aero_table *t = &a->table;
    double scale = 0.0, h0[2][3], h1[2][3];
    for (int i = 0; i < t->nm; i++)
        for (int j = 0; j < t->na; j++) {
            second(a, t->mach[i] + 0.3, t->alpha[j] + 0.01, h0);
            for (int c = 0; c < 2; c++)
                for (int k = 0; k < 3; k++) scale = fmax(scale, fabs(h0[c][k]));
        }
    for (int i = 0; i < t->nm; i++) /* Mach borders, inside and at the ends */
        for (int j = 0; j < t->na - 1; j++) {
            double al = 0.5 * (t->alpha[j] + t->alpha[j + 1]), e = 1e-7;
            second(a, t->mach[i] - e, al, h0);
            second(a, t->mach[i] + e, al, h1);
            for (int c = 0; c < 2; c++)
                for (int k = 0; k < 3; k++) assert_true(fabs(h0[c][k] - h1[c][k]) < 1e-4 * scale);
        }
    for (int j = 0; j < t->na; j++) /* alpha borders */
        for (int i = 0; i < t->nm - 1; i++) {
            double m = 0.5 * (t->mach[i] + t->mach[i + 1]), e = 1e-9;
            second(a, m, t->alpha[j] - e, h0);
            second(a, m, t->alpha[j] + e, h1);
            for (int c = 0; c < 2; c++)
                for (int k = 0; k < 3; k++) assert_true(fabs(h0[c][k] - h1[c][k]) < 1e-4 * scale);
        }
    /* beyond Mach 25 the continuation is linear in Mach: d2/dM2 = 0 */
    second(a, 26.0, 10 * DEG, h0);
    assert_true(fabs(h0[0][0]) < 1e-12 && fabs(h0[1][0]) < 1e-12);
    free(p);
}

/* Gradient and Hessian in (Mach, alpha) against central differences, in and
 * between cells and beyond the Mach range (step 1e-4 of the O(1) scaled
 * variables: truncation ~1e-9, rounding ~1e-12; tolerances 1e-6 / 1e-5 of
 * the largest term; off the knots, where the third derivative jumps and a
 * central difference of second derivatives errs by O(step)). */
static void test_jets_match_differences(void **state)
{
    (void)state;
    hgv_problem *p = load(PROBLEMS "cavh-max-range.ini");
    const hgv_aero *a = &p->model.vehicle.aero;
    static const double pts[][2] = {{10.37, 10.6}, {7.3, 3.1}, {19.5, 17.7}, {25.8, 8.0}, {3.2, 22.5}};
    const double d = 1e-4;
    for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double s[2] = {pts[k][0], pts[k][1] * DEG};
        hgv_jet l, dd;
        hgv_aero_coefficients(a, hgv_jet_var_scaled(1.0, s[1], 1, 2), hgv_jet_var_scaled(1.0, s[0], 0, 2), &l, &dd);
        for (int c = 0; c < 2; c++) {
            const hgv_jet *j = c ? &dd : &l;
            double size = fabs(j->v);
            for (int v = 0; v < 2; v++) size = fmax(size, fabs(j->g[v]));
            for (int v = 0; v < 2; v++) {
                double y[2][2] = {{1, 1}, {1, 1}}, f[2][2];
                y[0][v] += d, y[1][v] -= d;
                for (int q = 0; q < 2; q++) coeffs(a, y[q][0] * s[0], y[q][1] * s[1], &f[q][0], &f[q][1]);
                assert_true(fabs(j->g[v] - (f[0][c] - f[1][c]) / (2 * d)) < 1e-6 * size);
                for (int w = 0; w <= v; w++) {
                    double g[4];
                    for (int q = 0; q < 4; q++) {
                        double yy[2] = {1, 1}, o[2];
                        yy[v] += q < 2 ? d : -d;
                        yy[w] += q % 2 ? -d : d;
                        coeffs(a, yy[0] * s[0], yy[1] * s[1], &o[0], &o[1]);
                        g[q] = o[c];
                    }
                    double hfd = (g[0] - g[1] - g[2] + g[3]) / (4 * d * d);
                    if (!(fabs(hgv_jet_hess(j, v, w) - hfd) < 1e-5 * size))
                        fail_msg("point %zu c %d (%d,%d): jet %.10g fd %.10g size %g", k, c, v, w, hgv_jet_hess(j, v, w), hfd, size);
                }
            }
        }
    }
    free(p);
}

/* ---- bad tables ------------------------------------------------------------- */

/* Write text as a table next to a problem file that uses it and parse. */
static hgv_status try_table(const char *text, hgv_error *err)
{
    char dir[] = "/tmp/hgv_table_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char csv[256], ini[256];
    snprintf(csv, sizeof csv, "%s/t.csv", dir);
    snprintf(ini, sizeof ini, "%s/p.ini", dir);
    FILE *f = fopen(csv, "w");
    fputs(text, f);
    fclose(f);
    f = fopen(ini, "w");
    fputs("[problem]\nname = t\n[vehicle]\nmass = 907 kg\narea = 0.4839 m2\nnose_radius = 0.1 m\naero = table\n"
          "table = t.csv\n[atmosphere]\nmodel = ussa76\n[initial]\naltitude = 60 km\nvelocity = 5000 m/s\n"
          "flight_path_angle = -1 deg\n",
          f);
    fclose(f);
    hgv_problem *p = malloc(sizeof *p);
    hgv_status st = hgv_problem_read(ini, p, err);
    free(p);
    remove(csv), remove(ini), rmdir(dir);
    return st;
}

/* A valid 4 x 4 grid, then one defect at a time. */
static void grid_text(char *buf, size_t size, int skip, const char *replace_line, int at)
{
    int n = snprintf(buf, size, "mach,alpha_deg,cl,cd\n"), row = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++, row++) {
            if (row == skip) continue;
            if (row == at && replace_line) {
                n += snprintf(buf + n, size - n, "%s\n", replace_line);
                continue;
            }
            n += snprintf(buf + n, size - n, "%d,%d,%g,%g\n", 5 + 5 * i, 4 * j, 0.05 * j, 0.05 + 0.01 * j * j);
        }
}

static void test_bad_tables(void **state)
{
    (void)state;
    char text[4096];
    hgv_error err;
    grid_text(text, sizeof text, -1, NULL, -1);
    assert_int_equal(try_table(text, &err), HGV_OK);
    static const struct {
        int skip, at;
        const char *line, *key, *words;
        int lineno;
    } cases[] = {
        {5, -1, NULL, "column 2 (alpha_deg)", "not a full grid", 7},  /* a missing point: found at the next row */
        {-1, 6, "10,0,nan,0.05", "column 3 (cl)", "finite", 8},       /* NaN */
        {-1, 6, "10,4,0.05,x", "column 4 (cd)", "finite", 8},         /* not a number */
        {-1, 2, "5,4,0.1,0.06", "column 2 (alpha_deg)", "duplicated", 4}, /* the point of line 3 again */
        {-1, 1, "5,-4,0.05,0.06", "column 2 (alpha_deg)", "increasing", 3},
        {-1, 8, "5,0,0,0.05", "column 1 (mach)", "increasing", 10},   /* Mach back to 5 */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        grid_text(text, sizeof text, cases[k].skip, cases[k].line, cases[k].at);
        assert_int_equal(try_table(text, &err), HGV_ERR_INPUT);
        print_message("  %s:%d: %s: %s\n", err.file, err.line, err.key, err.message);
        assert_non_null(strstr(err.file, "t.csv"));
        assert_int_equal(err.line, cases[k].lineno);
        assert_string_equal(err.key, cases[k].key);
        assert_non_null(strstr(err.message, cases[k].words));
    }
    /* fewer than 4 values on an axis */
    assert_int_equal(try_table("mach,alpha_deg,cl,cd\n5,0,0,0.05\n5,4,0.1,0.06\n5,8,0.2,0.08\n10,0,0,0.05\n10,4,0.1,"
                               "0.06\n10,8,0.2,0.08\n15,0,0,0.05\n15,4,0.1,0.06\n15,8,0.2,0.08\n20,0,0,0.05\n20,4,"
                               "0.1,0.06\n20,8,0.2,0.08\n",
                               &err),
                     HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "at least 4"));
    assert_string_equal(err.key, "column 2 (alpha_deg)");
    /* a header without cd */
    assert_int_equal(try_table("mach,alpha_deg,cl,cx\n", &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 1);
}

/* ---- against a parabolic polar ------------------------------------------------ */

/* A table sampled from a parabolic polar in alpha, C_L = a alpha,
 * C_D = C_D0 + K C_L^2 (independent of Mach), flies the same trajectory as
 * the polar itself with the lift control C_L = a alpha. The spline of a
 * quadratic in alpha errs only through the natural end conditions, a few
 * 1e-4 of C_D near the alpha ends on this 1-deg grid and far less inside:
 * the optimum downrange agrees to 1e-4 relative. */
static void test_polar_table_solve(void **state)
{
    (void)state;
    hgv_problem *p = load(PROBLEMS "hgv-a1-max-range.ini");
    hgv_entry_options o;
    hgv_entry_solution s0, s1;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    assert_int_equal(hgv_entry_solve(p, &o, &s0, &err), HGV_OK);
    const double slope = 0.5 / (20.0 * DEG); /* C_L = 0.5 at 20 deg */
    enum { NM = 5, NA = 27 };
    double mach[NM] = {1, 10, 20, 30, 40}, alpha[NA], cl[NM * NA], cd[NM * NA];
    for (int j = 0; j < NA; j++) alpha[j] = (j - 3) * DEG;
    for (int i = 0; i < NM; i++)
        for (int j = 0; j < NA; j++) {
            double c = slope * alpha[j];
            cl[i * NA + j] = c, cd[i * NA + j] = 0.05 + 0.8 * c * c;
        }
    hgv_problem *q = malloc(sizeof *q);
    assert_non_null(q);
    *q = *p;
    q->model.vehicle.aero.kind = HGV_AERO_TABLE;
    assert_int_equal(hgv_aero_table_build(&q->model.vehicle.aero.table, NM, NA, mach, alpha, cl, cd, &err), HGV_OK);
    q->lift_min = p->lift_min / slope, q->lift_max = p->lift_max / slope;
    hgv_entry_options_default(q, &o);
    assert_int_equal(hgv_entry_solve(q, &o, &s1, &err), HGV_OK);
    print_message("  polar %.3f km, table %.3f km\n", s0.downrange / 1e3, s1.downrange / 1e3);
    assert_true(fabs(s1.downrange / s0.downrange - 1.0) < 1e-4);
    hgv_entry_solution_free(&s0);
    hgv_entry_solution_free(&s1);
    free(q);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproduces_grid),
        cmocka_unit_test(test_c2_across_borders),
        cmocka_unit_test(test_jets_match_differences),
        cmocka_unit_test(test_bad_tables),
        cmocka_unit_test(test_polar_table_solve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
