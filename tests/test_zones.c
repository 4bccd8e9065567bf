/* Keep-out zones and the equilibrium glide (entry.h): the constraint's
 * geometry at known points (the centre, the edge, the ceiling's band), the
 * equilibrium residual at a state in exact balance, the bent first guess
 * (never inside a zone, on the side asked), bad zone input, zone keys by
 * name, and the bundled problems/hgv-a1-keep-out.ini with pass = auto. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

#define DEG (M_PI / 180.0)
#define KEEP_OUT HGV_SOURCE_DIR "/problems/hgv-a1-keep-out.ini"

static hgv_problem *read_keep_out(void)
{
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_int_equal(hgv_problem_read(KEEP_OUT, p, &err), HGV_OK);
    return p;
}

/* p's OCP into o, and its entry (malloc'ed). */
static hgv_entry *setup(const hgv_problem *p, hgv_ocp *o)
{
    hgv_entry *e = malloc(sizeof *e);
    hgv_error err;
    assert_non_null(e);
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, o, &err), HGV_OK);
    return e;
}

/* The state jets (h, theta, phi, ...) with theta, phi (and h) as variables 0, 1, 2. */
static void seed(hgv_jet x[HGV_NX], double h, double theta, double phi)
{
    for (int i = 0; i < HGV_NX; i++)
        x[i] = hgv_jet_const(0.0);
    x[HGV_X_THETA] = hgv_jet_var(theta, 0, 3);
    x[HGV_X_PHI] = hgv_jet_var(phi, 1, 3);
    x[HGV_X_H] = hgv_jet_var(h, 2, 3);
}

/* At the centre (zero distance) g = 1 - cos(rho/R) with zero gradient and the
 * Hessian of P.Z: d2/dtheta2 = -cos^2(phi_z), d2/dphi2 = -1, cross 0 (hand
 * derivatives of cos phi cos phi_z cos(theta - theta_z) + sin phi sin phi_z).
 * On the edge, rho/R due north of the centre, g = 0. */
static void test_zone_geometry(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    p->zones[1].margin = 0.0;
    hgv_ocp o;
    hgv_entry *e = setup(p, &o);
    assert_int_equal(e->nzones, 2);
    assert_int_equal(o.npath, 3 + 2);
    const hgv_zone *z = &p->zones[1]; /* 500 km at (1.8 deg, 53.96 deg) */
    double R = p->model.planet.radius, rho = z->radius / R;
    hgv_jet x[HGV_NX];
    seed(x, 50e3, z->longitude, z->latitude);
    hgv_jet g = hgv_entry_zone_eval(e, 1, x);
    assert_true(fabs(g.v - (1.0 - cos(rho))) < 1e-15);
    assert_true(fabs(g.g[0]) < 1e-15 && fabs(g.g[1]) < 1e-15 && g.g[2] == 0.0);
    assert_true(fabs(hgv_jet_hess(&g, 0, 0) + cos(z->latitude) * cos(z->latitude)) < 1e-14);
    assert_true(fabs(hgv_jet_hess(&g, 1, 1) + 1.0) < 1e-14);
    assert_true(fabs(hgv_jet_hess(&g, 0, 1)) < 1e-14);
    seed(x, 50e3, z->longitude, z->latitude + rho);
    g = hgv_entry_zone_eval(e, 1, x);
    assert_true(fabs(g.v) < 1e-15);
    /* the edge's clearance is 0 and the centre's minus the radius (value-only geometry) */
    assert_true(fabs(hgv_zone_clearance(R, z, z->longitude, z->latitude + rho)) < 1e-6);
    assert_true(fabs(hgv_zone_clearance(R, z, z->longitude, z->latitude) + z->radius) < 1e-6);
    free(e), free(p);
}

/* With a ceiling: below it g is the cylinder's; from ceiling + band on it is
 * lowered by 2 (1 - cos), so negative even at the centre; halfway up the band
 * by (1 - cos) exactly (the smootherstep's S(1/2) = 1/2), with dg/dh there
 * -2 (1 - cos) S'(1/2) / band = -2 (1 - cos) (15/8) / band. */
static void test_zone_ceiling(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    p->zones[0].ceiling = 40e3;
    hgv_ocp o;
    hgv_entry *e = setup(p, &o);
    const hgv_zone *z = &p->zones[0];
    double c = 1.0 - e->zone[0].cos_radius, band = HGV_ENTRY_ZONE_BAND;
    hgv_jet x[HGV_NX];
    seed(x, 39e3, z->longitude, z->latitude);
    assert_true(fabs(hgv_entry_zone_eval(e, 0, x).v - c) < 1e-15);
    seed(x, 40e3 + band + 1.0, z->longitude, z->latitude);
    assert_true(fabs(hgv_entry_zone_eval(e, 0, x).v + c) < 1e-15);
    seed(x, 40e3 + 0.5 * band, z->longitude, z->latitude);
    hgv_jet g = hgv_entry_zone_eval(e, 0, x);
    assert_true(fabs(g.v) < 1e-15);
    assert_true(fabs(g.g[2] + 2.0 * c * (15.0 / 8.0) / band) < 1e-12 * c / band);
    free(e), free(p);
}

/* The side constraint (entry.h, "Holding a side") at points built in the
 * zone's frame, P = sqrt(1 - x^2 - y^2) Z + x A + y C: with zone b held on
 * the left, s y + 2 S(t) is -y abeam on the right (|x| <= a: S = 0), +y on
 * the left, y + 2 past the band (|x| >= b: S = 1), and y + 1 where t = 1/2
 * (S(1/2) = 1/2). Rounding of the frame's vectors and of the angles
 * theta, phi: 1e-15 in x and y; in the band t = (x^2 - a^2) / (b^2 - a^2)
 * multiplies x's by 2x / (b^2 - a^2) ~ 30 and 2 S' = 15/4 by that: 1e-13. */
static double side_at(const hgv_entry *e, int z, double x, double y)
{
    const double *Z = e->zone[z].centre, *A = e->zone[z].along, *C = e->zone[z].cross;
    double w = sqrt(1.0 - x * x - y * y), q[3];
    for (int i = 0; i < 3; i++)
        q[i] = w * Z[i] + x * A[i] + y * C[i];
    hgv_jet xs[HGV_NX];
    seed(xs, 30e3, atan2(q[1], q[0]), asin(q[2]));
    return hgv_entry_zone_side_eval(e, z, xs).v;
}

static void test_zone_side(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    p->zones[1].pass = HGV_PASS_LEFT;
    hgv_ocp o;
    hgv_entry *e = setup(p, &o);
    assert_int_equal(o.npath, 3 + 2 + 1); /* zone b's side after the zones */
    assert_int_equal(e->zone[0].side, 0);
    assert_int_equal(e->zone[1].side, 1);
    assert_int_equal(e->zone[1].side_path, 5);
    double rho = p->zones[1].radius / p->model.planet.radius, a = sin(0.5 * rho), b = sin(0.9 * rho);
    double y = sin(1.1 * rho);
    /* A and C: unit, orthogonal to Z and each other; C on the left of the initial great circle (north here) */
    const double *Z = e->zone[1].centre, *A = e->zone[1].along, *C = e->zone[1].cross;
    double aa = 0, cc = 0, az = 0, cz = 0, ac = 0;
    for (int i = 0; i < 3; i++)
        aa += A[i] * A[i], cc += C[i] * C[i], az += A[i] * Z[i], cz += C[i] * Z[i], ac += A[i] * C[i];
    assert_true(fabs(aa - 1) < 1e-15 && fabs(cc - 1) < 1e-15 && fabs(az) < 1e-15 && fabs(cz) < 1e-15 && fabs(ac) < 1e-15);
    assert_true(C[2] > 0.99);
    assert_true(fabs(side_at(e, 1, 0.0, -y) + y) < 1e-15);
    assert_true(fabs(side_at(e, 1, 0.9 * a, -y) + y) < 1e-15);
    assert_true(fabs(side_at(e, 1, 0.0, y) - y) < 1e-15);
    assert_true(fabs(side_at(e, 1, 1.01 * b, -y) - (2.0 - y)) < 1e-15);
    double xm = sqrt(0.5 * (a * a + b * b)); /* t = 1/2 */
    assert_true(fabs(side_at(e, 1, -xm, -y) - (1.0 - y)) < 1e-13);
    free(e), free(p);
}

/* The residual (g - V^2/r) cos gamma - (L/m) cos sigma, over g0, is 0 when C_L
 * makes L/m = g - V^2/r at gamma = 0, sigma = 0 (hand: exponential density,
 * inverse-square gravity), and (g - V^2/r)(1 - cos sigma)/g0 at bank sigma. */
static void test_equilibrium_residual(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    p->equilibrium_glide = 0.1;
    hgv_ocp o;
    hgv_entry *e = setup(p, &o);
    assert_int_equal(e->path_equilibrium, 3);
    assert_true(o.path_lo[3] == -0.1 && o.path_hi[3] == 0.1);
    double h = 40e3, V = 4000.0, r = 6371e3 + h, g = 3.986004418e14 / (r * r);
    double rho = 1.225 * exp(-h / 7500.0), need = g - V * V / r;
    double cl = need * 2.0 * 1500.0 / (rho * V * V * 4.0);
    hgv_jet x[HGV_NX], u[HGV_NU];
    for (int i = 0; i < HGV_NX; i++)
        x[i] = hgv_jet_const(0.0);
    x[HGV_X_H] = hgv_jet_const(h);
    x[HGV_X_V] = hgv_jet_const(V);
    u[HGV_U_LIFT] = hgv_jet_const(cl);
    u[HGV_U_BANK] = hgv_jet_const(0.0);
    assert_true(fabs(hgv_entry_equilibrium_eval(e, x, u).v) < 1e-12);
    u[HGV_U_BANK] = hgv_jet_const(60.0 * DEG);
    assert_true(fabs(hgv_entry_equilibrium_eval(e, x, u).v - need * 0.5 / HGV_G0) < 1e-12);
    free(e), free(p);
}

/* The bent guess never enters a zone, for every combination of sides, and
 * passes each on its side: at the row nearest the centre, cross-range left
 * of the centre's for left, right of it for right. Rows are 401; between
 * two rows (about 20 km apart) the track cannot dip the 0.25 radii of the
 * guess's margin (75 km and more). */
static void test_guess_avoids_zones(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    enum { N = 401 };
    double *tau = malloc(sizeof(double) * N * (1 + HGV_NX + HGV_NU)), tf;
    double *x = tau + N, *u = x + N * HGV_NX, R = p->model.planet.radius;
    hgv_error err;
    for (int combo = 0; combo < 4; combo++) {
        for (int z = 0; z < 2; z++)
            p->zones[z].pass = (combo >> z) & 1 ? HGV_PASS_RIGHT : HGV_PASS_LEFT;
        assert_int_equal(hgv_entry_guess_track(p, NULL, N, tau, x, u, &tf, &err), HGV_OK);
        for (int z = 0; z < 2; z++) {
            const hgv_zone *zn = &p->zones[z];
            double least = INFINITY;
            int at = 0;
            for (int k = 0; k < N; k++) {
                double c = hgv_zone_clearance(R, zn, x[k * HGV_NX + HGV_X_THETA], x[k * HGV_NX + HGV_X_PHI]);
                if (c < least) least = c, at = k;
            }
            if (!(least > 0.2 * zn->radius)) fail_msg("combo %d zone %s: clearance %g m", combo, zn->name, least);
            hgv_jet d, ck, cz;
            hgv_range_eval(R, 0.0, 0.0, 0.0, hgv_jet_const(x[at * HGV_NX + HGV_X_THETA]),
                           hgv_jet_const(x[at * HGV_NX + HGV_X_PHI]), &d, &ck);
            hgv_range_eval(R, 0.0, 0.0, 0.0, hgv_jet_const(zn->longitude), hgv_jet_const(zn->latitude), &d, &cz);
            assert_true(zn->pass == HGV_PASS_LEFT ? ck.v > cz.v : ck.v < cz.v);
        }
        /* the start stays where it is */
        assert_true(x[HGV_X_THETA] == 0.0 && x[HGV_X_PHI] == 0.0 && x[HGV_X_PSI] == 0.0);
    }
    free(tau), free(p);
}

/* Bad zone input: HGV_ERR_INPUT naming the file, line and key. */
static void expect_bad(const char *zone, int line, const char *key, const char *what)
{
    static const char *base = "[problem]\nname = t\n[vehicle]\nmass = 1500 kg\narea = 4 m2\nnose_radius = 0.5 m\n"
                              "aero = polar\ncd0 = 0.05\nk = 0.8\nlift_max = 0.5\n"
                              "[initial]\naltitude = 80 km\nvelocity = 6500 m/s\nflight_path_angle = -2 deg\n";
    char text[2048];
    snprintf(text, sizeof text, "%s%s", base, zone);
    hgv_problem *p = malloc(sizeof *p);
    hgv_error err;
    assert_int_equal(hgv_problem_parse(text, "zones.ini", p, &err), HGV_ERR_INPUT);
    if (err.line != line || strcmp(err.key, key) || !strstr(err.message, what) || strcmp(err.file, "zones.ini"))
        fail_msg("want line %d key %s '%s'; got %s:%d: %s: %s", line, key, what, err.file, err.line, err.key,
                 err.message);
    free(p);
}

static void test_bad_zone_input(void **state)
{
    (void)state;
    /* the base is 14 lines: the zone's header is line 15 */
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 10 deg\n", 15, "zone.a.radius", "missing required key");
    expect_bad("[zone a]\nlatitude = 95 deg\nlongitude = 10 deg\nradius = 100 km\n", 16, "zone.a.latitude",
               "between -90 deg and 90 deg");
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 10 deg\nradius = 100 km\nsize = 3 km\n", 19, "zone.a.size",
               "unknown key");
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 10 deg\nradius = 100\n", 18, "zone.a.radius", "needs a unit");
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 10 deg\nradius = 100 km\npass = up\n", 19, "zone.a.pass",
               "unknown value");
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 0.5 deg\nradius = 100 km\n", 15, "zone.a",
               "initial position lies");
    expect_bad("[zone a]\nlatitude = 0 deg\nlongitude = 10 deg\nradius = 100 km\n[zone a]\n", 19, "zone.a",
               "unique");
}

/* zone.NAME.key by name: get, set, and a set that would put the start inside refused. */
static void test_zone_keys(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    hgv_error err;
    double v;
    assert_int_equal(hgv_problem_get_number(p, "zone.b.radius", &v, &err), HGV_OK);
    assert_true(v == 500e3);
    assert_int_equal(hgv_problem_set_number(p, "zone.b.radius", 400e3, &err), HGV_OK);
    assert_true(p->zones[1].radius == 400e3);
    assert_int_equal(hgv_problem_parse_number(p, "zone.a.longitude", "20 deg", &v, &err), HGV_OK);
    assert_true(fabs(v - 20.0 * DEG) < 1e-15);
    assert_string_equal(hgv_problem_key_unit(p, "zone.a.latitude"), "rad");
    assert_int_equal(hgv_problem_set_number(p, "zone.a.longitude", 0.0, &err), HGV_ERR_INPUT); /* start inside */
    assert_true(p->zones[0].longitude == 26.98 * DEG);
    assert_int_equal(hgv_problem_get_number(p, "zone.c.radius", &v, &err), HGV_ERR_INPUT);
    free(p);
}

/* The bundled problem: solved and rechecked with its defaults, the re-flown
 * track outside both zones, all four side combinations reported, and the
 * two sides of zone a two different optima (taken as asked, objectives
 * apart by more than the solver's tolerance of 1e-6 relative). */
static void test_keep_out_solves(void **state)
{
    (void)state;
    hgv_problem *p = read_keep_out();
    hgv_entry_options o;
    hgv_entry_options_default(p, &o);
    o.recover = 1;
    hgv_entry_solution *s = malloc(sizeof *s);
    hgv_error err;
    assert_int_equal(hgv_entry_solve(p, &o, s, &err), HGV_OK);
    assert_true(s->has_recheck && s->recheck.passed);
    for (int z = 0; z < 2; z++)
        assert_true(s->recheck.zone_clearance[z] >= 0.0);
    assert_int_equal(s->nsides, 4);
    int chosen = 0;
    for (int k = 0; k < 4; k++) chosen += s->sides[k].chosen;
    assert_int_equal(chosen, 1);
    /* combination 0: a left, b left; 1: a right, b left */
    const hgv_entry_side *l = &s->sides[0], *r = &s->sides[1];
    assert_int_equal(l->pass[0], HGV_PASS_LEFT);
    assert_int_equal(r->pass[0], HGV_PASS_RIGHT);
    assert_int_equal(l->side[0], HGV_PASS_LEFT);
    assert_int_equal(r->side[0], HGV_PASS_RIGHT);
    assert_true(fabs(l->objective_value - r->objective_value) > 1e-6 * l->objective_value);
    /* each side held: a combination either took the sides it was solved for,
     * or stopped against a side constraint and failed (entry.h, "Holding a side") */
    for (int k = 0; k < 4; k++) {
        const hgv_entry_side *sd = &s->sides[k];
        if (sd->stopped_at >= 0) {
            assert_int_not_equal(sd->status, HGV_OK);
            assert_false(sd->chosen);
            continue;
        }
        for (int z = 0; z < 2; z++)
            assert_int_equal(sd->side[z], sd->pass[z]);
    }
    for (int z = 0; z < 2; z++) /* on its own side the constraint stays at 0.84 or more */
        assert_true(s->zone_fence[z] >= 0.84);
    /* dearer than the unconstrained optimum (8681.5 km, problems/hgv-a1-max-range.ini) */
    assert_true(s->objective_value < 8681e3);
    hgv_entry_solution_free(s);
    free(s), free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zone_geometry),     cmocka_unit_test(test_zone_ceiling), cmocka_unit_test(test_zone_side),
        cmocka_unit_test(test_equilibrium_residual), cmocka_unit_test(test_guess_avoids_zones),
        cmocka_unit_test(test_bad_zone_input),    cmocka_unit_test(test_zone_keys),
        cmocka_unit_test(test_keep_out_solves),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
