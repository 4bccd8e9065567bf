/* hgvopt gas PROBLEM [--altitude 'FROM:TO:STEPS UNIT' | --trajectory CSV]
 *                    [--velocity V | --mach M] [--length L] [--csv FILE]
 *
 * Gas properties along an altitude grid or a trajectory (gas.h): the US
 * Standard Atmosphere 1976's temperature, density, viscosity, mean free
 * path, Knudsen and Reynolds numbers, dynamic pressure and heat flux, and
 * the same from PROBLEM's own atmosphere (model_* columns) with its density
 * ratio to the standard. One CSV row per altitude or trajectory sample. */
#include "commands.h"
#include "args.h"
#include "hgvopt/csvread.h"
#include "hgvopt/gas.h"
#include "hgvopt/problem.h"
#include "hgvopt/report.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: hgvopt gas PROBLEM [--altitude 'FROM:TO:STEPS UNIT' | --trajectory CSV]\n"
            "                  [--velocity V | --mach M] [--length L] [--csv FILE]\n\n"
            "Gas properties on an altitude grid (default 0:100:101 km) or along a trajectory CSV of\n"
            "hgvopt simulate / solve (its altitude_m and velocity_m_s columns): from the US Standard\n"
            "Atmosphere 1976, temperature, density, Sutherland viscosity, mean free path (the\n"
            "standard's sqrt(2) / (2 pi sigma^2 n), sigma = 3.65e-10 m), Knudsen number L_mfp / L,\n"
            "Reynolds number rho V L / mu, Mach number, dynamic pressure and PROBLEM's heat flux;\n"
            "the model_* columns are the same from PROBLEM's [atmosphere], with density_ratio =\n"
            "model density / USSA76 density. Writes CSV to FILE (default stdout).\n"
            "  --altitude 'FROM:TO:STEPS UNIT'  altitude grid, STEPS points (unit as in problem files)\n"
            "  --trajectory CSV   rows of a trajectory instead of a grid (its time_s is kept)\n"
            "  --velocity V       speed for every grid row ('6 km/s'); --mach M: M times the USSA76\n"
            "                     speed of sound (grid only; default: no speed, no Re / q / qbar)\n"
            "  --length L         reference length of Kn and Re (default 4 m, the source paper's L_ref)\n");
}

typedef struct {
    const char *problem, *altitude, *trajectory, *velocity, *mach, *length, *csv;
} gas_args;

static void one(hgv_args *g, void *ctx)
{
    gas_args *a = ctx;
    (void)(hgv_args_help(g) || hgv_args_string(g, "--altitude", NULL, &a->altitude) ||
           hgv_args_string(g, "--trajectory", NULL, &a->trajectory) ||
           hgv_args_string(g, "--velocity", NULL, &a->velocity) || hgv_args_string(g, "--mach", NULL, &a->mach) ||
           hgv_args_string(g, "--length", NULL, &a->length) || hgv_args_string(g, "--csv", NULL, &a->csv) ||
           hgv_args_positional(g, &a->problem));
}

/* A growing text buffer. */
typedef struct {
    char *s;
    size_t n, cap;
} buf;

static int put(buf *b, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static int put(buf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) return -1;
        if (b->s && b->n + (size_t)k < b->cap) {
            b->n += (size_t)k;
            return 0;
        }
        size_t cap = b->cap ? 2 * b->cap : 65536;
        while (cap < b->n + (size_t)k + 1)
            cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) return -1;
        b->s = s, b->cap = cap;
    }
}

static void put_num(buf *b, double x, int last, int *fail)
{
    const char *end = last ? "\n" : ",";
    if (isfinite(x) ? put(b, "%.10g%s", x, end) : put(b, "nan%s", end)) *fail = 1;
}

static int bad(const char *what, const char *text)
{
    fprintf(stderr, "hgvopt gas: %s: cannot read '%s' (see hgvopt gas --help)\n", what, text);
    return 2;
}

/* text as a value of problem key key (its dimension and units). */
static int value(const hgv_problem *p, const char *key, const char *text, double *si)
{
    hgv_error err;
    return hgv_problem_parse_number(p, key, text, si, &err) == HGV_OK && isfinite(*si);
}

static int run(const gas_args *a, const hgv_problem *p)
{
    const hgv_atmosphere std76 = {HGV_ATMOSPHERE_USSA76, 0.0, 0.0};
    const hgv_atmosphere *model = &p->model.atmosphere;
    const hgv_heating *heat = &p->model.vehicle.heating;
    double length = 4.0, vel = NAN, mach = NAN, from = 0.0, to = 100e3;
    int steps = 101;
    if (a->length && (!value(p, "vehicle.nose_radius", a->length, &length) || !(length > 0)))
        return bad("--length", a->length);
    if (a->velocity && (!value(p, "initial.velocity", a->velocity, &vel) || !(vel >= 0)))
        return bad("--velocity", a->velocity);
    if (a->mach) {
        char *end;
        mach = strtod(a->mach, &end);
        if (end == a->mach || *end || !isfinite(mach) || mach < 0) return bad("--mach", a->mach);
    }
    if ((a->velocity && a->mach) || (a->trajectory && (a->altitude || a->velocity || a->mach))) {
        fprintf(stderr, "hgvopt gas: --trajectory takes no grid or speed; --velocity and --mach exclude each "
                        "other (see hgvopt gas --help)\n");
        return 2;
    }
    if (a->altitude) {
        char f[64], t[64], unit[32] = "";
        if (sscanf(a->altitude, "%63[^:]:%63[^:]:%d %31s", f, t, &steps, unit) < 3 || steps < 1 || steps > 1000000)
            return bad("--altitude", a->altitude);
        char tf[100], tt[100];
        snprintf(tf, sizeof tf, "%s%s%s", f, unit[0] ? " " : "", unit);
        snprintf(tt, sizeof tt, "%s%s%s", t, unit[0] ? " " : "", unit);
        if (!value(p, "initial.altitude", tf, &from) || !value(p, "initial.altitude", tt, &to))
            return bad("--altitude", a->altitude);
    }
    hgv_csv_table tab = {0};
    int ih = -1, iv = -1, it = -1, rows = steps;
    if (a->trajectory) {
        hgv_error err;
        if (hgv_csv_read(a->trajectory, &tab, &err) != HGV_OK) {
            hgv_csv_free(&tab);
            return hgv_cli_fail("gas", &err);
        }
        ih = hgv_csv_column(&tab, "altitude_m"), iv = hgv_csv_column(&tab, "velocity_m_s");
        it = hgv_csv_column(&tab, "time_s");
        if (ih < 0 || iv < 0) {
            hgv_csv_free(&tab);
            fprintf(stderr, "hgvopt gas: %s: no altitude_m / velocity_m_s column\n", a->trajectory);
            return 2;
        }
        rows = tab.nrows;
    }
    buf b = {0};
    int fail = put(&b, "%s", it >= 0 ? "time_s," : "");
    fail |= put(&b, "altitude_m,velocity_m_s,mach,temperature_K,density_kg_m3,viscosity_Pa_s,mean_free_path_m,"
                    "knudsen,reynolds,dynamic_pressure_Pa,heat_flux_W_m2,model_temperature_K,model_density_kg_m3,"
                    "density_ratio,model_mean_free_path_m,model_knudsen,model_reynolds,"
                    "model_dynamic_pressure_Pa,model_heat_flux_W_m2\n");
    for (int i = 0; i < rows && !fail; i++) {
        double h = a->trajectory ? hgv_csv_value(&tab, i, ih) : steps == 1 ? from : from + (to - from) * i / (steps - 1);
        hgv_gas_point s, m;
        hgv_gas_eval(&std76, h, 0.0, length, &s);
        double v = a->trajectory ? hgv_csv_value(&tab, i, iv) : a->mach ? mach * s.sound_speed : vel;
        hgv_gas_eval(&std76, h, v, length, &s);
        hgv_gas_eval(model, h, v, length, &m);
        double q_s = hgv_heating_flux(heat, hgv_jet_const(s.density), hgv_jet_const(v), hgv_jet_const(0.0)).v;
        double q_m = hgv_heating_flux(heat, hgv_jet_const(m.density), hgv_jet_const(v), hgv_jet_const(0.0)).v;
        double row[] = {h,         v,          s.mach,          s.temperature,     s.density,
                        s.viscosity, s.mean_free_path, s.knudsen, s.reynolds,   0.5 * s.density * v * v,
                        q_s,       m.temperature, m.density,    m.density / s.density, m.mean_free_path,
                        m.knudsen, m.reynolds, 0.5 * m.density * v * v, q_m};
        if (it >= 0) put_num(&b, hgv_csv_value(&tab, i, it), 0, &fail);
        int n = (int)(sizeof row / sizeof row[0]);
        for (int j = 0; j < n; j++)
            put_num(&b, row[j], j == n - 1, &fail);
    }
    hgv_csv_free(&tab);
    int rc = 0;
    if (fail) {
        rc = hgv_cli_nomem("gas");
    } else if (a->csv) {
        hgv_error err;
        if (hgv_report_write_file(a->csv, b.s, b.n, &err) != HGV_OK) rc = hgv_cli_fail("gas", &err);
    } else if (fwrite(b.s, 1, b.n, stdout) != b.n) {
        rc = 3;
    }
    free(b.s);
    return rc;
}

static int run_problem(const void *args, const hgv_problem *p) { return run(args, p); }

int hgv_cmd_gas(int argc, char **argv)
{
    gas_args a = {0};
    hgv_args g;
    hgv_args_parse(&g, "gas", argc, argv, usage, one, &a);
    int rc = hgv_args_end(&g, !a.problem);
    hgv_cli_output out = {"--csv", a.csv, HGV_PATH_FILE};
    if (rc < 0) rc = hgv_cli_check_outputs("gas", &out, 1);
    if (rc >= 0) return rc;
    static const hgv_cli_overrides none = {0};
    return hgv_cli_run_problem("gas", a.problem, &none, run_problem, &a);
}
