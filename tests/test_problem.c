/* Problem files: unit conversions, defaults, every class of bad input
 * (status, line and key), hgv_problem_set_number. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h> /* after setjmp.h, stdarg.h, stddef.h, which it needs */

#include "hgvopt/problem.h"
#include "problem/units.h" /* private: tested directly below */
#include "test_helpers.h"

#define DEG (M_PI / 180.0)

/* Unit factors are exact decimal definitions (ft = 0.3048 m, lb =
 * 0.45359237 kg, g0 = 9.80665 m/s^2, BTU_IT = 1055.05585262 J) combined by
 * at most five correctly rounded double operations, then one multiply by the
 * value: 1e-15 relative bounds that rounding (< 6 half-ulps) and is still a
 * million times tighter than any plausible wrong factor (the US survey foot,
 * 1200/3937 m, differs from the international foot by 2e-6). The expected
 * values below are the exact decimal products. */
#define CONV_TOL 1e-15

static void assert_rel(double got, double want, double tol, const char *what)
{
    double rel = want == 0.0 ? fabs(got) : fabs(got - want) / fabs(want);
    if (!(rel <= tol)) {
        print_error("%s: got %.17g, want %.17g (relative error %.3g > %.3g)\n", what, got, want, rel, tol);
        fail();
    }
}

static hgv_problem prob; /* large: keep it off the stack */

/* The source paper's HGV-A1 vehicle (design.md) in metric units. */
static const char *const hgv_a1 = "; HGV-A1\n"
                                  "[problem]\n"
                                  "name = hgv-a1\n"
                                  "description = notional glide vehicle\n"
                                  "[vehicle]\n"
                                  "mass = 1500 kg\n"
                                  "area = 4.0 m2\n"
                                  "nose_radius = 0.5 m\n"
                                  "aero = polar\n"
                                  "cd0 = 0.05\n"
                                  "k = 0.8\n"
                                  "lift_max = 0.5\n"
                                  "[initial]\n"
                                  "altitude = 80 km\n"
                                  "velocity = 6500 m/s\n"
                                  "flight_path_angle = -2 deg\n"
                                  "[limits]\n"
                                  "heat_flux = 5 MW/m2\n"
                                  "dynamic_pressure = 80 kPa\n"
                                  "load_factor = 8 g\n"
                                  "[case glide]\n"
                                  "law = glide\n"
                                  "[case ld-high]\n"
                                  "law = bank-step\n"
                                  "lift_to_drag = 3.0\n"
                                  "nose_radius = 60 ft\n"
                                  "[solve]\n"
                                  "objective = max-crossrange\n"
                                  "method = trapezoidal\n"
                                  "[ipopt]\n"
                                  "tol = 1e-8\n"
                                  "max_iter = 500\n"
                                  "linear_solver = mumps\n";

static void parse_ok(const char *text)
{
    hgv_test_parse(text, "test.ini", &prob);
}

static void test_metric_conversions(void **state)
{
    (void)state;
    parse_ok(hgv_a1);
    const hgv_problem *p = &prob;
    assert_string_equal(p->name, "hgv-a1");
    assert_string_equal(p->description, "notional glide vehicle");
    assert_string_equal(p->file, "test.ini");
    assert_true(p->model.vehicle.mass == 1500.0);
    assert_true(p->model.vehicle.area == 4.0);
    assert_true(p->model.vehicle.heating.nose_radius == 0.5);
    assert_int_equal(p->model.vehicle.aero.kind, HGV_AERO_POLAR);
    assert_true(p->model.vehicle.aero.cd0 == 0.05 && p->model.vehicle.aero.k == 0.8);
    assert_true(isnan(p->model.vehicle.aero.lift_to_drag)); /* not given: NAN */
    assert_true(p->lift_min == 0.0 && p->lift_max == 0.5);  /* C_L bounds, lift_min default 0 */
    assert_true(p->x0[HGV_X_H] == 80000.0);                 /* 80 km: 80 * 1000 is exact */
    assert_true(p->x0[HGV_X_V] == 6500.0);
    assert_rel(p->x0[HGV_X_GAMMA], -0.034906585039886591, CONV_TOL, "-2 deg"); /* -2 pi / 180 */
    assert_true(p->limit[HGV_P_HEAT] == 5e6);
    assert_true(p->limit[HGV_P_QBAR] == 8e4);
    assert_true(p->limit[HGV_P_LOAD] == 8.0);
    assert_int_equal(p->ncases, 2);
    assert_string_equal(p->cases[0].name, "glide");
    assert_string_equal(p->cases[0].law, "glide");
    assert_int_equal(p->cases[0].line, 21);
    assert_true(isnan(p->cases[0].lift_to_drag) && isnan(p->cases[0].nose_radius) &&
                isnan(p->cases[0].scale_height));
    assert_string_equal(p->cases[1].law, "bank-step");
    assert_true(p->cases[1].lift_to_drag == 3.0);
    assert_rel(p->cases[1].nose_radius, 18.288, CONV_TOL, "60 ft");
    assert_int_equal(p->has_solve, 1);
    assert_int_equal(p->objective, HGV_OBJ_MAX_CROSSRANGE);
    assert_int_equal(p->method, HGV_METHOD_TRAPEZOIDAL);
    assert_int_equal(p->nsolver_options, 3);
    assert_string_equal(p->solver_options[0].name, "tol");
    assert_int_equal(p->solver_options[0].type, HGV_OPT_NUM);
    assert_true(p->solver_options[0].nval == 1e-8);
    assert_int_equal(p->solver_options[1].type, HGV_OPT_INT);
    assert_int_equal(p->solver_options[1].ival, 500);
    assert_int_equal(p->solver_options[2].type, HGV_OPT_STR);
    assert_string_equal(p->solver_options[2].sval, "mumps");
    assert_int_equal(p->solver_options[2].line, 33);
}

/* Betts' Space Shuttle benchmark (Practical Methods for Optimal Control,
 * example 6.1), published in English units. */
static const char *const shuttle = "[problem]\n"
                                   "name = shuttle\n"
                                   "[vehicle]\n"
                                   "mass = 203000 lb\n"
                                   "area = 2690 ft2\n"
                                   "nose_radius = 1 ft\n"
                                   "aero = shuttle\n"
                                   "bank_min = -90 deg\n"
                                   "bank_max = 1 deg\n"
                                   "[heating]\n"
                                   "model = shuttle\n"
                                   "[planet]\n"
                                   "radius = 20902900 ft\n"
                                   "mu = 0.14076539e17 ft3/s2\n"
                                   "g = 32.174 ft/s2\n"
                                   "[atmosphere]\n"
                                   "density = 0.002378 slug/ft3\n"
                                   "scale_height = 23800 ft\n"
                                   "[initial]\n"
                                   "altitude = 260000 ft\n"
                                   "velocity = 25600 ft/s\n"
                                   "flight_path_angle = -1 deg\n"
                                   "[final]\n"
                                   "altitude = 80000 ft\n"
                                   "velocity = 2500 ft/s\n"
                                   "flight_path_angle = -5 deg\n"
                                   "[limits]\n"
                                   "heat_flux = 70 BTU/ft2/s\n"
                                   "dynamic_pressure = 500 psf\n"
                                   "[simulate]\n"
                                   "max_time = 30 min\n"
                                   "min_velocity = 0.5 km/s\n"
                                   "[solve]\n"
                                   "objective = max-crossrange\n"
                                   "time_guess = 2000 s\n";

static void test_english_conversions(void **state)
{
    (void)state;
    parse_ok(shuttle);
    const hgv_problem *p = &prob;
    const hgv_model *m = &p->model;
    assert_rel(m->vehicle.mass, 92079.25111, CONV_TOL, "203000 lb"); /* x 0.45359237 */
    assert_rel(m->vehicle.area, 249.9091776, CONV_TOL, "2690 ft2");  /* x 0.09290304 */
    assert_rel(m->vehicle.heating.nose_radius, 0.3048, CONV_TOL, "1 ft");
    assert_rel(m->planet.radius, 6371203.92, CONV_TOL, "20902900 ft");
    assert_rel(m->planet.mu, 398603195409305.088, CONV_TOL, "0.14076539e17 ft3/s2"); /* x 0.3048^3 */
    assert_rel(m->planet.g_const, 9.8066352, CONV_TOL, "32.174 ft/s2");
    /* slug/ft^3 = (lb g0 / ft) / ft^3 = 515.378818393196... kg/m^3 */
    assert_rel(m->atmosphere.rho0, 1.2255708301390205718, CONV_TOL, "0.002378 slug/ft3");
    assert_rel(m->atmosphere.scale_height, 7254.24, CONV_TOL, "23800 ft");
    assert_rel(p->x0[HGV_X_H], 79248.0, CONV_TOL, "260000 ft");
    assert_rel(p->x0[HGV_X_V], 7802.88, CONV_TOL, "25600 ft/s");
    assert_rel(p->x0[HGV_X_GAMMA], -DEG, CONV_TOL, "-1 deg");
    assert_rel(p->xf[HGV_X_H].lo, 24384.0, CONV_TOL, "80000 ft");
    assert_true(p->xf[HGV_X_H].lo == p->xf[HGV_X_H].hi); /* KEY = v fixes the state */
    assert_rel(p->xf[HGV_X_V].hi, 762.0, CONV_TOL, "2500 ft/s");
    assert_rel(p->xf[HGV_X_GAMMA].lo, -5.0 * DEG, CONV_TOL, "-5 deg");
    assert_true(isinf(p->xf[HGV_X_PHI].lo) && p->xf[HGV_X_PHI].lo < 0 && isinf(p->xf[HGV_X_PHI].hi));
    /* BTU_IT / ft^2 = 1055.05585262 / 0.09290304 W/m^2 */
    assert_rel(p->limit[HGV_P_HEAT], 794956.86775588829, CONV_TOL, "70 BTU/ft2/s");
    assert_rel(p->limit[HGV_P_QBAR], 23940.12949016792, CONV_TOL, "500 psf"); /* lbf / ft^2 */
    assert_true(isinf(p->limit[HGV_P_LOAD]));
    assert_true(p->sim_max_time == 1800.0 && p->sim_min_velocity == 500.0);
    assert_true(p->time_guess == 2000.0);
    /* aero = shuttle: the lift control is alpha, default -90 deg .. 90 deg */
    assert_int_equal(m->vehicle.aero.kind, HGV_AERO_SHUTTLE);
    assert_int_equal(m->vehicle.heating.kind, HGV_HEATING_SHUTTLE);
    assert_true(p->lift_min == -90.0 * DEG && p->lift_max == 90.0 * DEG);
    assert_rel(p->bank_max, DEG, CONV_TOL, "1 deg");
    assert_int_equal(p->ncases, 0);
    assert_int_equal(p->has_solve, 1);
    assert_int_equal(p->objective, HGV_OBJ_MAX_CROSSRANGE);
}

/* A minimal file takes every default of problems/README.md. */
static void test_defaults(void **state)
{
    (void)state;
    parse_ok("[problem]\nname = d\n[vehicle]\nmass = 1 kg\narea = 1 m2\nnose_radius = 1 m\n"
             "aero = constant-ld\nlift_to_drag = 2\nlift_max = 1\n"
             "[initial]\naltitude = 1 m\nvelocity = 1 m/s\nflight_path_angle = 0 rad\n");
    const hgv_problem *p = &prob;
    const hgv_model *m = &p->model;
    assert_string_equal(p->description, "");
    assert_true(p->lift_min == 0.0);
    assert_true(p->bank_min == -M_PI / 2 && p->bank_max == M_PI / 2);
    assert_int_equal(m->vehicle.heating.kind, HGV_HEATING_SUTTON_GRAVES);
    assert_true(m->vehicle.heating.k == 1.83e-4);
    assert_true(m->planet.radius == 6371e3 && m->planet.mu == 3.986004418e14 && m->planet.g_const == 9.80665);
    assert_int_equal(m->planet.gravity, HGV_GRAVITY_INVERSE_SQUARE);
    assert_int_equal(m->atmosphere.kind, HGV_ATMOSPHERE_EXPONENTIAL);
    assert_true(m->atmosphere.rho0 == 1.225 && m->atmosphere.scale_height == 7500.0);
    assert_true(p->x0[HGV_X_PSI] == 0.0 && p->x0[HGV_X_PHI] == 0.0 && p->x0[HGV_X_THETA] == 0.0);
    for (int i = 0; i < HGV_NX; i++) {
        assert_true(p->xf[i].lo == -INFINITY && p->xf[i].hi == INFINITY);
        assert_true(p->xpath[i].lo == -INFINITY && p->xpath[i].hi == INFINITY);
    }
    assert_true(p->limit[HGV_P_HEAT] == INFINITY && p->limit[HGV_P_QBAR] == INFINITY &&
                p->limit[HGV_P_LOAD] == INFINITY);
    assert_int_equal(p->sim_model, HGV_SIM_3DOF);
    assert_true(p->sim_step == 0.5 && p->sim_max_time == 1800.0);
    assert_true(p->sim_min_altitude == 0.0 && p->sim_min_velocity == 500.0);
    assert_int_equal(p->ncases, 0);
    assert_int_equal(p->has_solve, 0);
    assert_int_equal(p->method, HGV_METHOD_HERMITE_SIMPSON);
    assert_int_equal(p->intervals, 100);
    assert_string_equal(p->guess, "straight-line");
    assert_true(p->time_guess == 1000.0 && p->final_time.lo == 1.0 && p->final_time.hi == 20000.0);
    assert_true(p->recheck_tolerance == 1e-3 && p->recheck_path_tolerance == 0.01 && p->recheck_step == 0.05);
    assert_int_equal(p->nsolver_options, 0);
}

/* ---- bad input ------------------------------------------------------------ */
/* A valid base; each bad case replaces one of its lines (or appends, when
 * old is NULL). '@' ends the line the error must name; line 0 means the
 * error names no line (a missing section). */
static const char *const base = "[problem]\n"
                                "name = bad\n"
                                "[vehicle]\n"
                                "mass = 1500 kg\n"
                                "area = 4 m2\n"
                                "nose_radius = 0.5 m\n"
                                "aero = constant-ld\n"
                                "lift_to_drag = 2.5\n"
                                "lift_max = 0.5\n"
                                "[initial]\n"
                                "altitude = 80 km\n"
                                "velocity = 6500 m/s\n"
                                "flight_path_angle = -2 deg\n";

typedef struct {
    const char *old; /* a whole line of base, without its newline; NULL: append */
    const char *new; /* replacement lines, '@' marking the expected line */
    const char *key; /* expected err.key */
    int line;        /* expected err.line, or MARK: the line marked '@' */
} bad_case;
#define MARK (-1)

static const bad_case bad_cases[] = {
    {NULL, "[vehical]@\n", "vehical", MARK},                                 /* unknown section */
    {"mass = 1500 kg", "mass = 1500 kg\nmasss = 1@", "vehicle.masss", MARK}, /* unknown key */
    {"mass = 1500 kg", "", "vehicle.mass", 3},                      /* missing key: the header line */
    {"[initial]", "[final]", "initial.altitude", 0},                /* missing section: line 0 */
    {"mass = 1500 kg", "mass = 1500..0 kg@", "vehicle.mass", MARK}, /* malformed number */
    {"mass = 1500 kg", "mass = 0x5dc kg@", "vehicle.mass", MARK},   /* hex: not decimal */
    {"mass = 1500 kg", "mass = 1500kg@", "vehicle.mass", MARK},     /* unit needs a blank */
    {"mass = 1500 kg", "mass = nan kg@", "vehicle.mass", MARK},     /* NaN */
    {"mass = 1500 kg", "mass = inf@", "vehicle.mass", MARK},        /* infinity */
    {"mass = 1500 kg", "mass = 1e999 kg@", "vehicle.mass", MARK},   /* overflows to inf */
    {"mass = 1500 kg", "mass =@", "vehicle.mass", MARK},            /* empty */
    {"mass = 1500 kg", "mass = 1500 m@", "vehicle.mass", MARK},     /* wrong dimension */
    {"mass = 1500 kg", "mass = 1500 stone@", "vehicle.mass", MARK}, /* unknown unit */
    {"lift_to_drag = 2.5", "lift_to_drag = 2.5 m@", "vehicle.lift_to_drag", MARK}, /* unit on a pure number */
    {"area = 4 m2", "area = 4 m2\narea = 5 m2@", "vehicle.area", MARK},            /* duplicate key */
    {NULL, "[vehicle]@", "vehicle", MARK},                                         /* duplicate section */
    {"mass = 1500 kg", "mass = 0 kg@", "vehicle.mass", MARK},                      /* impossible values */
    {"area = 4 m2", "area = -4 m2@", "vehicle.area", MARK},
    {"nose_radius = 0.5 m", "nose_radius = 0 m@", "vehicle.nose_radius", MARK},
    {NULL, "[atmosphere]\ndensity = 0 kg/m3@", "atmosphere.density", MARK},
    {NULL, "[atmosphere]\nscale_height = -1 km@", "atmosphere.scale_height", MARK},
    {NULL, "[planet]\nradius = 0 km@", "planet.radius", MARK},
    {NULL, "[planet]\nmu = 0 m3/s2@", "planet.mu", MARK},
    {NULL, "[planet]\ng = -9.8 m/s2@", "planet.g", MARK},
    {"velocity = 6500 m/s", "velocity = 0 m/s@", "initial.velocity", MARK},
    {"flight_path_angle = -2 deg", "flight_path_angle = 90 deg@", "initial.flight_path_angle", MARK},
    {"flight_path_angle = -2 deg", "flight_path_angle = -1.5708 rad@", "initial.flight_path_angle", MARK},
    {NULL, "latitude = -90 deg@", "initial.latitude", MARK},
    {NULL, "[final]\nlatitude_max = 91 deg@", "final.latitude_max", MARK},
    {NULL, "[bounds]\nflight_path_angle_min = -95 deg@", "bounds.flight_path_angle_min", MARK},
    {"lift_max = 0.5", "lift_min = 0.6@\nlift_max = 0.5", "vehicle.lift_min", MARK},
    {"lift_max = 0.5", "lift_max = 0.5\nbank_min = 10 deg@\nbank_max = -10 deg", "vehicle.bank_min", MARK},
    {NULL, "[final]\naltitude_min = 30 km@\naltitude_max = 20 km", "final.altitude_min", MARK},
    {NULL, "[bounds]\nvelocity_max = 1 km/s\nvelocity_min = 2 km/s@", "bounds.velocity_min", MARK},
    {NULL, "[solve]\nobjective = min-time\nfinal_time_min = 30 min@\nfinal_time_max = 10 min",
     "solve.final_time_min", MARK},
    {NULL, "[solve]\nobjective = min-time\nfinal_time_max = 0.5 s@", "solve.final_time_max", MARK},
    {NULL, "[simulate]\nstep = 0 s@", "simulate.step", MARK},
    {NULL, "[simulate]\nmax_time = -1 s@", "simulate.max_time", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nintervals = 1@", "solve.intervals", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nintervals = 100001@", "solve.intervals", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nintervals = 1e2@", "solve.intervals", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nmesh_max_degree = 13@", "solve.mesh_max_degree", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nrecheck_tolerance = 0@", "solve.recheck_tolerance", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nrecheck_path_tolerance = -1@", "solve.recheck_path_tolerance",
     MARK},
    {NULL, "[limits]\nheat_flux = 0 W/m2@", "limits.heat_flux", MARK},
    {NULL, "[limits]\ndynamic_pressure = -80 kPa@", "limits.dynamic_pressure", MARK},
    {NULL, "[limits]\nload_factor = 0 g@", "limits.load_factor", MARK},
    {NULL, "[limits]\nload_factor = 8 m/s2@", "limits.load_factor", MARK},
    {"aero = constant-ld", "aero = Polar@", "vehicle.aero", MARK}, /* unknown enum words */
    {NULL, "[planet]\ngravity = flat@", "planet.gravity", MARK},
    {NULL, "[atmosphere]\nmodel = ussa62@", "atmosphere.model", MARK},
    {NULL, "[heating]\nmodel = fay-riddell@", "heating.model", MARK},
    {NULL, "[simulate]\nmodel = 6dof@", "simulate.model", MARK},
    {NULL, "[solve]\nobjective = max-range@", "solve.objective", MARK},
    {NULL, "[solve]\nobjective = max-downrange\nmethod = rk4@", "solve.method", MARK},
    {NULL, "[case a]\nlaw = glider@", "case.a.law", MARK}, /* unknown law */
    {NULL, "[solve]\nobjective = max-downrange\nguess = glider@", "solve.guess", MARK},
    {NULL, "[case a]@\nlift_to_drag = 3", "case.a.law", MARK}, /* case without law */
    {NULL, "[case a]\nlaw = glide\nlift_to_drag = 0@", "case.a.lift_to_drag", MARK},
    {NULL, "[case a]\nlaw = glide\nscale_height = 9000 deg@", "case.a.scale_height", MARK},
    {NULL, "[case a]\nlaw = glide\nlaw = skip@", "case.a.law", MARK},
    {NULL, "[case a]\nlaw = glide\n[case a]@\nlaw = skip", "case.a", MARK}, /* duplicate case */
    {NULL, "[case]@\nlaw = glide", "case.", MARK},
    {NULL, "[case a/b]@\nlaw = glide", "case.a/b", MARK},
    {NULL, "[solve]@\nmethod = trapezoidal", "solve.objective", MARK},         /* objective required */
    {"lift_to_drag = 2.5", "", "vehicle.lift_to_drag", 3},                     /* constant-ld needs L/D */
    {"aero = constant-ld", "aero = polar\ncd0 = 0.05", "vehicle.k", 3},        /* polar needs k */
    {"lift_to_drag = 2.5", "lift_to_drag = 2.5\nk = 0.8@", "vehicle.k", MARK}, /* polar-only key */
    {"aero = constant-ld", "aero = polar\ncd0 = -0.01@\nk = 0.8", "vehicle.cd0", MARK},
    {"aero = constant-ld", "aero = polar\ncd0 = 0.05\nk = 0@", "vehicle.k", MARK},
    {"lift_to_drag = 2.5", "lift_to_drag = 0@", "vehicle.lift_to_drag", MARK},
    {"lift_max = 0.5", "lift_max = 30 deg@", "vehicle.lift_max", MARK}, /* C_L takes no unit */
    {NULL, "[heating]\nmodel = shuttle@", "heating.model", MARK},       /* needs aero = shuttle */
    {NULL, "[heating]\nk = 0@", "heating.k", MARK},
    {NULL, "[final]\naltitude = 20 km\naltitude_min = 10 km@", "final.altitude_min", MARK},
    {NULL, "[bounds]\naltitude_max = 70 km", "initial.altitude", 11}, /* x0 outside [bounds] */
    {NULL, "[final]\nvelocity = 100 m/s@\n[bounds]\nvelocity_min = 1 km/s", "final.velocity", MARK},
    {NULL, "[ipopt]\ntol = 1e-8\ntol = 1e-6@", "ipopt.tol", MARK},
    {NULL, "[ipopt]\nmax-iter = 3@", "ipopt.max-iter", MARK},
    {NULL, "[ipopt]\ntol =@", "ipopt.tol", MARK},
    {NULL, "[ipopt]\n= 5@", "ipopt", MARK},
    {NULL, "[limits]\n= 5 MW/m2@", "limits", MARK},
    {NULL, "[limits]\nheat_flux 5 MW/m2@", "", MARK}, /* syntax */
    {NULL, "[limits@", "", MARK},
    {NULL, "[limits] heat_flux = 5 MW/m2@", "limits", MARK},
    {"[problem]", "heat_flux = 5 MW/m2@\n[problem]", "heat_flux", MARK}, /* outside a section */
    {NULL, "[problem]@", "problem", MARK},
};

static char *build(const bad_case *c, int *line)
{
    size_t cap = strlen(base) + strlen(c->new) + 2;
    char *out = malloc(cap), *o = out;
    const char *s = base;
    int replaced = 0;
    while (*s) {
        size_t n = strcspn(s, "\n");
        if (c->old && !replaced && strlen(c->old) == n && !strncmp(s, c->old, n)) {
            o += sprintf(o, "%s%s", c->new, *c->new ? "\n" : "");
            replaced = 1;
        } else {
            memcpy(o, s, n + 1);
            o += n + 1;
        }
        s += n + 1;
    }
    if (!c->old) o += sprintf(o, "%s\n", c->new);
    *o = '\0';
    assert_true(replaced || !c->old);
    /* find and strip the marker */
    *line = 0;
    int ln = 1;
    for (char *p = out; *p; p++) {
        if (*p == '@') {
            *line = ln;
            memmove(p, p + 1, strlen(p));
            break;
        }
        if (*p == '\n') ln++;
    }
    return out;
}

static void expect_bad(const char *text, const char *name, int line, const char *key)
{
    hgv_error err;
    hgv_status st = hgv_problem_parse(text, name, &prob, &err);
    char msg[1024] = "";
    if (st) hgv_error_format(&err, msg, sizeof msg);
    if (st != HGV_ERR_INPUT || err.line != line || strcmp(err.key, key) || strcmp(err.file, name) ||
        !err.message[0]) {
        print_error("%s: want status %d line %d key '%s'; got status %d: %s\n---\n%s---\n", name,
                    HGV_ERR_INPUT, line, key, st, msg, text);
        fail();
    }
}

static void test_bad_inputs(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        int marked;
        char *text = build(&bad_cases[i], &marked), name[32];
        snprintf(name, sizeof name, "bad%02zu.ini", i);
        expect_bad(text, name, bad_cases[i].line == MARK ? marked : bad_cases[i].line, bad_cases[i].key);
        free(text);
    }
    /* the paper's simulator needs vehicle.lift_to_drag, which polar HGV-A1 (header on line 5) lacks */
    char text[2048];
    snprintf(text, sizeof text, "%s[simulate]\nmodel = paper\n", hgv_a1);
    expect_bad(text, "paper.ini", 5, "vehicle.lift_to_drag");
}

/* Comments, CRLF line ends, a UTF-8 BOM, indented lines: line numbers stay
 * right and an indented line is a key of its own, not a continuation. */
static void test_syntax(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text,
             "\xEF\xBB\xBF; comment\r\n# another\r\n[problem]\r\n  name = x ; trailing comment\r\n%s",
             strchr(base, '\n') + 1 + strlen("name = bad\n"));
    parse_ok(text);
    assert_string_equal(prob.name, "x");
    /* line 5 is base's "[vehicle]": an error on its mass line is line 6 */
    char *bad = malloc(strlen(text) + 1);
    strcpy(bad, text);
    char *mass = strstr(bad, "mass = 1500 kg");
    memcpy(mass, "mass = -500 kg", 14);
    expect_bad(bad, "crlf.ini", 6, "vehicle.mass");
    free(bad);
    /* a line libinih cannot hold is an error, not two lines */
    char *longline = malloc(strlen(base) + 400);
    sprintf(longline, "%sdescription = %0300d\n", base, 0);
    expect_bad(longline, "long.ini", 14, "");
    free(longline);
}

/* HGV_MAX_CASES cases parse; one more is an error at its header. */
static void test_limits_on_counts(void **state)
{
    (void)state;
    size_t cap = strlen(base) + (HGV_MAX_CASES + HGV_MAX_SOLVER_OPTIONS + 2) * 40;
    char *text = malloc(cap);
    size_t n = (size_t)sprintf(text, "%s", base);
    int lines = 13;
    for (int c = 0; c < HGV_MAX_CASES; c++, lines += 2)
        n += (size_t)sprintf(text + n, "[case c%d]\nlaw = skip\n", c);
    parse_ok(text);
    assert_int_equal(prob.ncases, HGV_MAX_CASES);
    sprintf(text + n, "[case c%d]\nlaw = skip\n", HGV_MAX_CASES);
    char key[32];
    snprintf(key, sizeof key, "case.c%d", HGV_MAX_CASES);
    expect_bad(text, "cases.ini", lines + 1, key);
    n += (size_t)sprintf(text + n, "[ipopt]\n");
    lines = 13 + 2 * HGV_MAX_CASES + 1;
    for (int o = 0; o < HGV_MAX_SOLVER_OPTIONS; o++, lines++)
        n += (size_t)sprintf(text + n, "opt%d = %d\n", o, o);
    parse_ok(text);
    assert_int_equal(prob.nsolver_options, HGV_MAX_SOLVER_OPTIONS);
    sprintf(text + n, "extra = 1\n");
    expect_bad(text, "options.ini", lines + 1, "ipopt.extra");
    free(text);
}

static void expect_set_fails(const char *key, double v)
{
    hgv_error err;
    hgv_problem before = prob;
    assert_int_equal(hgv_problem_set_number(&prob, key, v, &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, key);
    assert_memory_equal(&before, &prob, sizeof prob); /* unchanged on failure */
}

static void test_set_number(void **state)
{
    (void)state;
    parse_ok(hgv_a1);
    hgv_error err;
    assert_int_equal(hgv_problem_set_number(&prob, "limits.heat_flux", 4e6, &err), HGV_OK);
    assert_true(prob.limit[HGV_P_HEAT] == 4e6);
    assert_int_equal(hgv_problem_set_number(&prob, "vehicle.mass", 1800.0, &err), HGV_OK);
    assert_true(prob.model.vehicle.mass == 1800.0);
    assert_int_equal(hgv_problem_set_number(&prob, "vehicle.nose_radius", 0.6, &err), HGV_OK);
    assert_true(prob.model.vehicle.heating.nose_radius == 0.6);
    assert_int_equal(hgv_problem_set_number(&prob, "atmosphere.scale_height", 9000.0, &err), HGV_OK);
    assert_true(prob.model.atmosphere.scale_height == 9000.0);
    assert_int_equal(hgv_problem_set_number(&prob, "vehicle.lift_to_drag", 2.0, &err), HGV_OK);
    assert_true(prob.model.vehicle.aero.lift_to_drag == 2.0);
    assert_int_equal(hgv_problem_set_number(&prob, "final.altitude", 25e3, &err), HGV_OK);
    assert_true(prob.xf[HGV_X_H].lo == 25e3 && prob.xf[HGV_X_H].hi == 25e3);
    assert_int_equal(hgv_problem_set_number(&prob, "bounds.latitude_max", 0.5, &err), HGV_OK);
    assert_true(prob.xpath[HGV_X_PHI].hi == 0.5);
    assert_int_equal(hgv_problem_set_number(&prob, "solve.intervals", 200.0, &err), HGV_OK);
    assert_int_equal(prob.intervals, 200);
    assert_int_equal(hgv_problem_set_number(&prob, "planet.mu", 4e14, &err), HGV_OK);
    assert_true(prob.model.planet.mu == 4e14);

    expect_set_fails("vehicle.masss", 1.0); /* unknown key */
    expect_set_fails("mass", 1.0);          /* no section */
    expect_set_fails("vehicle.aero", 1.0);  /* not numeric */
    expect_set_fails("problem.name", 1.0);
    expect_set_fails("case.lift_to_drag", 3.0); /* cases are not problem keys */
    expect_set_fails("vehicle.mass", -1.0);     /* impossible value */
    expect_set_fails("vehicle.mass", NAN);
    expect_set_fails("limits.heat_flux", INFINITY);
    expect_set_fails("initial.flight_path_angle", -M_PI / 2);
    expect_set_fails("solve.intervals", 2.5);
    expect_set_fails("solve.intervals", 1.0);
    expect_set_fails("vehicle.lift_min", 0.6);     /* > lift_max = 0.5 */
    expect_set_fails("bounds.altitude_max", 70e3); /* initial altitude 80 km outside */
}

/* Names round-trip through the parser. */
static void test_names(void **state)
{
    (void)state;
    char text[1024];
    for (int o = HGV_OBJ_MAX_DOWNRANGE; o <= HGV_OBJ_MAX_VELOCITY; o++) {
        snprintf(text, sizeof text, "%s[solve]\nobjective = %s\n", base,
                 hgv_objective_name((hgv_objective)o));
        parse_ok(text);
        assert_int_equal(prob.objective, o);
    }
    for (int m = HGV_METHOD_TRAPEZOIDAL; m <= HGV_METHOD_HERMITE_SIMPSON_MEAN; m++) {
        snprintf(text, sizeof text, "%s[solve]\nobjective = min-time\nmethod = %s\n", base,
                 hgv_method_name((hgv_method)m));
        parse_ok(text);
        assert_int_equal(prob.method, m);
    }
    assert_string_equal(hgv_objective_name(HGV_OBJ_MIN_HEAT_LOAD), "min-heat-load");
    assert_string_equal(hgv_method_name(HGV_METHOD_HERMITE_SIMPSON_MEAN), "hermite-simpson-mean");
}

static void test_read_file(void **state)
{
    (void)state;
    hgv_error err;
    const char *good = HGV_SOURCE_DIR "/tests/data/good.ini";
    assert_int_equal(hgv_problem_read(good, &prob, &err), HGV_OK);
    assert_string_equal(prob.file, good);
    assert_true(prob.model.vehicle.mass == 1500.0);
    const char *none = HGV_SOURCE_DIR "/tests/data/no-such-file.ini";
    hgv_status st = hgv_problem_read(none, &prob, &err);
    assert_int_equal(st, HGV_ERR_IO);
    assert_int_equal(hgv_status_exit_code(st), 3);
    assert_string_equal(err.file, none);
    const char *bad = HGV_SOURCE_DIR "/tests/data/bad/nonpositive_mass.ini";
    st = hgv_problem_read(bad, &prob, &err);
    assert_int_equal(st, HGV_ERR_INPUT);
    assert_int_equal(hgv_status_exit_code(st), 2);
    assert_string_equal(err.file, bad);
    assert_string_equal(err.key, "vehicle.mass");
}

/* problems/README.md documents exactly the keys the parser knows, section by
 * section: the parser's own list comes from its unknown-key message, which
 * it builds from its key table. */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 17];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

/* Keys of "| `key` |" rows under "### `[section...]`" in the README, as
 * ", key1, key2, ..., " (a leading and trailing ", " for whole-word search). */
static void readme_keys(const char *readme, const char *section, char *out, size_t size)
{
    char head[64];
    snprintf(head, sizeof head, "### `[%s", section);
    const char *s = strstr(readme, head);
    assert_non_null(s);
    size_t n = (size_t)snprintf(out, size, ", ");
    for (s = strchr(s, '\n'); s && strncmp(s + 1, "### ", 4) && strncmp(s + 1, "## ", 3);
         s = strchr(s + 1, '\n'))
        if (!strncmp(s + 1, "| `", 3)) {
            size_t k = strcspn(s + 4, "`");
            n += (size_t)snprintf(out + n, size - n, "%.*s, ", (int)k, s + 4);
        }
}

/* The keys the parser knows in section sec, as ", key1, key2, ..., ": from
 * its unknown-key message, which it builds from its key table. */
static void parser_keys(const char *sec, char *out, size_t size)
{
    char text[2048];
    snprintf(text, sizeof text, "%s[%s%s]\n%szzz = 1\n", base, sec, strcmp(sec, "case") && strcmp(sec, "zone") ? "" : " a",
             strcmp(sec, "case") ? "" : "law = glide\n");
    if (!strcmp(sec, "problem") || !strcmp(sec, "vehicle") || !strcmp(sec, "initial"))
        snprintf(text, sizeof text, "[%s]\nzzz = 1\n", sec); /* first section: the unknown key comes first */
    hgv_error err;
    static hgv_problem scratch;
    assert_int_equal(hgv_problem_parse(text, "keys.ini", &scratch, &err), HGV_ERR_INPUT);
    const char *list = strstr(err.message, "expected one of ");
    assert_non_null(list);
    snprintf(out, size, ", %s, ", list + strlen("expected one of "));
}

/* A value of numeric key `key` other than v that set_number must accept
 * in the HGV-A1 problem: a 1e-3 relative (or, at 0, 1e-3 absolute) step,
 * outwards for a KEY_min / KEY_max bound, +1 for an integer; a finite bound
 * far outside the flight for an unset (infinite) bound or limit; the initial
 * value of the state for a [final] KEY that is not fixed (NAN); 1 for another
 * unset number (vehicle.lift_to_drag of a polar). */
static double other_value(const char *key, double v)
{
    const char *unit = hgv_problem_key_unit(&prob, key);
    size_t n = strlen(key);
    /* a KEY_max goes up like any other key */
    int is_min = n > 4 && !strcmp(key + n - 4, "_min");
    if (isnan(v) && strncmp(key, "final.", 6)) return 1.0; /* an unset optional number (lift_to_drag) */
    if (isnan(v)) {
        char init[96];
        snprintf(init, sizeof init, "initial.%s", strchr(key, '.') + 1);
        double x;
        assert_int_equal(hgv_problem_get_number(&prob, init, &x, NULL), HGV_OK);
        return x;
    }
    int angle = !strcmp(unit, "rad"), speed = !strcmp(unit, "m/s");
    if (isinf(v) && v < 0) return angle ? -1.5 : speed ? 1.0 : -1e6; /* a speed bound must be > 0 */
    if (isinf(v)) return angle ? 1.5 : 1e7;
    if (!strcmp(key, "solve.intervals") || !strncmp(key, "solve.mesh_max_", 15) ||
        !strcmp(key, "solve.coarse_intervals"))
        return v + 1.0;
    double step = v != 0.0 ? 1e-3 * fabs(v) : 1e-3;
    return is_min ? v - step : v + step;
}

/* hgv_problem_get_number mirrors hgv_problem_set_number for every numeric
 * key of the parser's table (the keys of every section but [case], taken
 * from the parser itself): get returns what the file gave (SI), set of the
 * value just read leaves the problem bit for bit unchanged, and get returns
 * exactly what set stored (no unit conversion in between: equality, no
 * tolerance). */
static void test_get_number(void **state)
{
    (void)state;
    static const char *const sections[] = {"problem",    "vehicle",  "heating", "planet",
                                           "atmosphere", "initial",  "final",   "bounds",
                                           "limits",     "simulate", "solve"};
    static hgv_problem base_p, before;
    parse_ok(hgv_a1);
    base_p = prob;
    hgv_error err;
    double v;
    /* values of the file, in SI */
    assert_int_equal(hgv_problem_get_number(&prob, "vehicle.mass", &v, &err), HGV_OK);
    assert_true(v == 1500.0);
    assert_int_equal(hgv_problem_get_number(&prob, "initial.altitude", &v, &err), HGV_OK);
    assert_true(v == 80e3);
    assert_int_equal(hgv_problem_get_number(&prob, "limits.heat_flux", &v, &err), HGV_OK);
    assert_true(v == 5e6);
    assert_int_equal(hgv_problem_get_number(&prob, "solve.intervals", &v, &err), HGV_OK);
    assert_true(v == 100.0); /* the default */
    assert_int_equal(hgv_problem_get_number(&prob, "final.altitude", &v, &err), HGV_OK);
    assert_true(isnan(v)); /* not fixed */
    assert_int_equal(hgv_problem_get_number(&prob, "bounds.altitude_max", &v, &err), HGV_OK);
    assert_true(isinf(v) && v > 0);
    /* not numeric keys */
    const char *bad[] = {"vehicle.aero", "problem.name", "solve.guess", "vehicle.masss", "mass", "case.law"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 0.0;
        assert_int_equal(hgv_problem_get_number(&prob, bad[i], &v, &err), HGV_ERR_INPUT);
        assert_string_equal(err.key, bad[i]);
        assert_true(isnan(v));
    }
    int nnum = 0;
    for (size_t s = 0; s < sizeof sections / sizeof sections[0]; s++) {
        char list[2048];
        parser_keys(sections[s], list, sizeof list);
        for (char *k = list + 2; *k; k += strcspn(k, ",") + 2) {
            char key[128];
            snprintf(key, sizeof key, "%s.%.*s", sections[s], (int)strcspn(k, ","), k);
            prob = base_p;
            if (!hgv_problem_key_unit(&prob, key)) { /* a word or string key */
                assert_int_equal(hgv_problem_get_number(&prob, key, &v, &err), HGV_ERR_INPUT);
                continue;
            }
            nnum++;
            assert_int_equal(hgv_problem_get_number(&prob, key, &v, &err), HGV_OK);
            if (isfinite(v)) { /* set(get) is the identity */
                before = prob;
                assert_int_equal(hgv_problem_set_number(&prob, key, v, &err), HGV_OK);
                assert_memory_equal(&before, &prob, sizeof prob);
            }
            double w = other_value(key, v), got;
            hgv_status st = hgv_problem_set_number(&prob, key, w, &err);
            if (st != HGV_OK) {
                char msg[1024];
                hgv_error_format(&err, msg, sizeof msg);
                print_error("set %s = %.17g: %s\n", key, w, msg);
                fail();
            }
            assert_int_equal(hgv_problem_get_number(&prob, key, &got, &err), HGV_OK);
            if (!(got == w)) {
                print_error("%s: set %.17g, got %.17g\n", key, w, got);
                fail();
            }
        }
    }
    /* the numeric keys of the schema (problems/README.md), section by section:
     * vehicle 12, heating 4, planet 4, atmosphere 2, initial 8, final 18,
     * bounds 12, limits 5, simulate 4, solve 13 */
    assert_int_equal(nnum, 82);
}

static void test_readme_documents_every_key(void **state)
{
    (void)state;
    char path[512], documented[2048], parsed[2048];
    snprintf(path, sizeof path, "%s/problems/README.md", HGV_SOURCE_DIR);
    const char *readme = slurp(path);
    static const char *const sections[] = {"problem",    "vehicle",  "heating", "planet",
                                           "atmosphere", "initial",  "final",   "bounds",
                                           "limits",     "simulate", "case",    "solve",
                                           "zone"};
    for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++) {
        const char *sec = sections[i];
        parser_keys(sec, parsed, sizeof parsed);
        readme_keys(readme, sec, documented, sizeof documented);
        if (strcmp(parsed, documented)) {
            print_error("[%s]: parser knows {%s}\nREADME documents {%s}\n", sec, parsed, documented);
            fail();
        }
    }
}

/* The unit parser on its own: blanks around, every unit's dimension, and
 * each kind of refusal. */
static void test_units(void **state)
{
    (void)state;
    char msg[256];
    double v;
    assert_int_equal(hgv_units_parse("  80 km \t", HGV_DIM_LENGTH, &v, msg, sizeof msg), 0);
    assert_true(v == 80000.0);
    assert_int_equal(hgv_units_parse("1.5e-3", HGV_DIM_NONE, &v, msg, sizeof msg), 0);
    assert_true(v == 1.5e-3);
    assert_int_equal(hgv_units_parse("8", HGV_DIM_LOAD, &v, msg, sizeof msg), 0); /* bare load factor */
    assert_true(v == 8.0);
    assert_int_equal(hgv_units_parse("2 min", HGV_DIM_TIME, &v, msg, sizeof msg), 0);
    assert_true(v == 120.0);
    assert_int_equal(hgv_units_parse("3 km/s", HGV_DIM_SPEED, &v, msg, sizeof msg), 0);
    assert_true(v == 3000.0);
    assert_int_equal(hgv_units_parse("250 kW/m2", HGV_DIM_HEAT_FLUX, &v, msg, sizeof msg), 0);
    assert_true(v == 250e3);
    assert_int_equal(hgv_units_parse("1 MPa", HGV_DIM_PRESSURE, &v, msg, sizeof msg), 0);
    assert_true(v == 1e6);
    static const char *const refused[][2] = {
        {"", "empty"},       {"1,5 m", "decimal"},  {"0x10 m", "decimal"}, {"infinity", "decimal"},
        {"1 KM", "unknown"}, {"1 km/h", "unknown"}, {"1 deg", "angle"},    {"1 m extra", "unknown"},
    };
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        assert_int_equal(hgv_units_parse(refused[i][0], HGV_DIM_LENGTH, &v, msg, sizeof msg), -1);
        if (!strstr(msg, refused[i][1])) {
            print_error("'%s': message '%s' lacks '%s'\n", refused[i][0], msg, refused[i][1]);
            fail();
        }
    }
    /* a bare number is refused for every dimension but pure numbers and load
     * factors; the message lists that dimension's units */
    for (int d = HGV_DIM_LENGTH; d < HGV_DIM_COUNT; d++) {
        int rc = hgv_units_parse("-1", (hgv_dim)d, &v, msg, sizeof msg);
        if (d == HGV_DIM_LOAD) {
            assert_int_equal(rc, 0);
            continue;
        }
        assert_int_equal(rc, -1);
        if (!strstr(msg, "needs a unit") || !strstr(msg, hgv_units_list((hgv_dim)d))) {
            print_error("bare -1 as %s: message '%s'\n", hgv_units_dim_name((hgv_dim)d), msg);
            fail();
        }
    }
    /* each dimension's SI unit parses to itself */
    for (int d = HGV_DIM_LENGTH; d < HGV_DIM_COUNT; d++) {
        char text[32];
        snprintf(text, sizeof text, "2.5 %s", hgv_units_si((hgv_dim)d));
        assert_int_equal(hgv_units_parse(text, (hgv_dim)d, &v, msg, sizeof msg), 0);
        assert_true(v == 2.5);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_metric_conversions),
        cmocka_unit_test(test_english_conversions),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_syntax),
        cmocka_unit_test(test_limits_on_counts),
        cmocka_unit_test(test_set_number),
        cmocka_unit_test(test_get_number),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_read_file),
        cmocka_unit_test(test_readme_documents_every_key),
        cmocka_unit_test(test_units),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
