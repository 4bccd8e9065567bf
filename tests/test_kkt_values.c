/* Hand values for the sensitivity layer: hgv_kkt_solve on the KKT system
 * of a transcribed quadratic program solved by hand, and the sensitivity
 * writers (hgv_sens_write_json, _table_csv, _trajectory_csv) read back
 * value by value from a result filled with known numbers. */
#include <jansson.h>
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
#include "hgvopt/sensitivity.h"
#include "test_helpers.h"

typedef hgv_jet J;

/* ---- hgv_kkt_solve ------------------------------------------------------------------
 * min 1/2 int_0^2 u^2 dt + (x(2) - 1)^2, x' = u, x(0) = 0, tf = 2 fixed,
 * trapezoidal on one interval, unit scales. z = (x0, u0, x1, u1, tf); x0 and
 * tf are fixed, so the free variables are (u0, x1, u1) and the one row is
 * the defect g = x1 - x0 - tf/2 (u0 + u1) (= x1 - u0 - u1 at tf = 2). The
 * objective is F = tf/2 (u0^2 + u1^2)/2 + (x1 - 1)^2, so over (u0, x1, u1)
 * Hess L = diag(1, 2, 1) (g is linear there) and the KKT matrix is
 *
 *     [  1  0  0 -1 ]
 *     [  0  2  0  1 ]
 *     [  0  0  1 -1 ]
 *     [ -1  1 -1  0 ]
 *
 * The optimum: u0 = u1 = s, x1 = 2s, min s^2 + (2s - 1)^2 gives s = 0.4;
 * lambda from d/du0: u0 - lambda = 0, lambda = 0.4 (and d/dx1: 2(x1 - 1) +
 * lambda = 0). K x = (1, 2, 3, 4): u0 = 1 + l, x1 = 1 - l/2, u1 = 3 + l,
 * -(1 + l) + (1 - l/2) - (3 + l) = 4 gives l = -2.8, x = (-1.8, 2.4, 0.2,
 * -2.8). K's entries are exact (the only multiplier-dependent Hessian
 * entries couple the fixed tf), so the solve is exact up to rounding:
 * 1e-12. The optimum itself is Ipopt's, tol 1e-8: 1e-7. */
static int qp_dynamics(void *ctx, const J *x, const J *u, J *f, J *path, J *lag)
{
    (void)ctx, (void)x, (void)path;
    f[0] = u[0];
    if (lag) *lag = hgv_jet_scale(hgv_jet_sq(u[0]), 0.5);
    return 0;
}

static int qp_mayer(void *ctx, const J *xf, J tf, J *phi)
{
    (void)ctx, (void)tf;
    phi[0] = hgv_jet_sq(hgv_jet_addc(xf[0], -1.0));
    return 0;
}

static void test_kkt_solve_hand(void **state)
{
    (void)state;
    hgv_ocp o;
    hgv_ocp_init(&o, 1, 1, 0, 0);
    o.dynamics = qp_dynamics, o.mayer = qp_mayer, o.has_lagrange = 1;
    o.x0_lo[0] = o.x0_hi[0] = 0.0;
    o.tf_lo = o.tf_hi = 2.0;
    hgv_colloc *c = NULL;
    hgv_colloc_result r;
    hgv_kkt *k = NULL;
    hgv_error err;
    if (hgv_colloc_create(&o, HGV_METHOD_TRAPEZOIDAL, 1, NULL, &c, &err)) fail_msg("%s", err.message);
    if (hgv_colloc_solve(c, NULL, 0, &r, &err)) fail_msg("solve: %s", err.message);
    hgv_test_close("u0*", r.z[1], 0.4, 0.0, 1e-7);
    hgv_test_close("x1*", r.z[2], 0.8, 0.0, 1e-7);
    hgv_test_close("u1*", r.z[3], 0.4, 0.0, 1e-7);
    hgv_test_close("lambda*", r.lambda[0], 0.4, 0.0, 1e-7);
    if (hgv_kkt_create(c, &r, NULL, &k, &err)) fail_msg("kkt: %s", err.message);
    hgv_kkt_info info;
    hgv_kkt_get_info(k, &info);
    assert_int_equal(info.nfree, 3);
    assert_int_equal(info.nfixed, 2);
    assert_int_equal(info.nequality, 1);
    assert_int_equal(info.nactive, 0);
    assert_int_equal(info.dim, 4);
    assert_false(info.singular);
    double b[4] = {1.0, 2.0, 3.0, 4.0};
    const double x[4] = {-1.8, 2.4, 0.2, -2.8};
    assert_int_equal(hgv_kkt_solve(k, b, &err), HGV_OK);
    for (int i = 0; i < 4; i++)
        hgv_test_close("K^-1 (1,2,3,4)", b[i], x[i], 0.0, 1e-12);
    /* A second right-hand side, a column of K: the unit vector. */
    double e[4] = {0.0, 2.0, 0.0, 1.0};
    assert_int_equal(hgv_kkt_solve(k, e, &err), HGV_OK);
    for (int i = 0; i < 4; i++)
        hgv_test_close("K^-1 K e2", e[i], i == 1, 0.0, 1e-12);
    hgv_kkt_free(&k);
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
}

/* ---- the writers ------------------------------------------------------------------- *
 * Both print 12 significant digits (%.12g, JSON_REAL_PRECISION(12)): a value
 * read back is within 5e-12 of itself; checked to 6e-12 (the margin:
 * reading the decimal back). The values are distinct and use all 12 digits. */

#define DIGITS 6e-12
#define DEG (180.0 / M_PI)
#define NPTS 3

static double val(int i) /* the i-th test value: distinct, all digits significant */
{
    return (i % 2 ? -1.0 : 1.0) * (1.0 + i / 7.0 + 1.0 / 3e5) * pow(10.0, i % 9 - 4);
}

static hgv_sens_result res;
static double t[NPTS], tau[NPTS], dx[2][NPTS * HGV_NX], du[2][NPTS * HGV_NU], dp[2][NPTS * HGV_NP],
    dhf[2][NPTS];
static int is_node[NPTS] = {1, 0, 1};
static char dir[64];

/* Two parameters: vehicle.cd0 (no limit, an FD check, re-solves with a
 * failed low side) and limits.heat_flux (a limit, no FD check, no re-solve). */
static int setup(void **state)
{
    (void)state;
    int n = 0;
    memset(&res, 0, sizeof res);
    snprintf(res.problem, sizeof res.problem, "hand");
    res.objective = HGV_OBJ_MAX_DOWNRANGE;
    res.objective_value = val(n++), res.tf = val(n++), res.frac = 0.2;
    res.polished = 1, res.polish_iterations = 7;
    res.method = HGV_METHOD_HERMITE_SIMPSON, res.intervals = 1, res.npoints = NPTS;
    res.t = t, res.tau = tau, res.is_node = is_node;
    for (int k = 0; k < NPTS; k++)
        t[k] = val(n++), tau[k] = k / 2.0;
    res.kkt.nvars = 11, res.kkt.ncons = 12, res.kkt.nfree = 13, res.kkt.dim = 14, res.kkt.nnz = 15;
    res.kkt.rcond = val(n++), res.kkt.stationarity = val(n++);
    res.setup_time_s = val(n++);
    res.nparams = 2;
    for (int i = 0; i < 2; i++) {
        hgv_sens_param *sp = &res.param[i];
        snprintf(sp->key, sizeof sp->key, i ? "limits.heat_flux" : "vehicle.cd0");
        sp->unit = i ? "W/m2" : "1";
        sp->limit = i ? HGV_P_HEAT : -1;
        sp->value = val(n++), sp->dV = val(n++), sp->dV_chain = val(n++), sp->elasticity = val(n++);
        sp->V_lo = val(n++), sp->V_hi = val(n++), sp->mult_sum = val(n++), sp->dtf = val(n++);
        sp->trajectory_ok = 1;
        for (int j = 0; j < HGV_SENS_NTIMES; j++)
            sp->t_sample[j] = val(n++), sp->dh_t[j] = val(n++);
        for (int q = 0; q < HGV_NP; q++)
            sp->dpeak[q] = val(n++);
        sp->time_s = val(n++);
        sp->has_fd = !i;
        sp->fd_step = 1e-3, sp->fd_dV = val(n++), sp->fd_dV_half = val(n++), sp->fd_error = val(n++);
        sp->fd_dV_extrap = val(n++), sp->fd_dtf = val(n++), sp->fd_iterations = 40;
        sp->has_resolve = !i;
        sp->V_lo_solved = NAN, sp->resolve_status_lo = HGV_ERR_NOT_CONVERGED;
        sp->V_hi_solved = val(n++), sp->resolve_status_hi = HGV_OK;
        for (int e = 0; e < NPTS * HGV_NX; e++)
            dx[i][e] = val(n++);
        for (int e = 0; e < NPTS * HGV_NU; e++)
            du[i][e] = val(n++);
        for (int e = 0; e < NPTS * HGV_NP; e++)
            dp[i][e] = val(n++);
        for (int e = 0; e < NPTS; e++)
            dhf[i][e] = val(n++);
        sp->dx = dx[i], sp->du = du[i], sp->dpath = dp[i], sp->dh_fixed_t = dhf[i];
    }
    snprintf(dir, sizeof dir, "/tmp/hgv-kkt-values.XXXXXX");
    assert_non_null(mkdtemp(dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) != 0;
}

static void digits(const char *what, double got, double want)
{
    hgv_test_close(what, got, want, DIGITS, 1e-300);
}

static double jnum(json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    if (!json_is_number(v)) fail_msg("%s is not a number", key);
    return json_number_value(v);
}

static void test_sens_json(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    snprintf(path, sizeof path, "%s/s.json", dir);
    if (hgv_sens_write_json(path, &res, &err)) fail_msg("%s", err.message);
    json_error_t je;
    json_t *o = json_load_file(path, 0, &je);
    assert_non_null(o);
    assert_string_equal(json_string_value(json_object_get(o, "problem")), "hand");
    assert_string_equal(json_string_value(json_object_get(o, "objective_unit")), "m");
    assert_int_equal(json_integer_value(json_object_get(o, "points")), NPTS);
    assert_true(json_is_true(json_object_get(o, "polished")));
    assert_int_equal(json_integer_value(json_object_get(o, "polish_iterations")), 7);
    digits("objective_value", jnum(o, "objective_value"), res.objective_value);
    digits("final_time_s", jnum(o, "final_time_s"), res.tf);
    digits("relative_change", jnum(o, "relative_change"), 0.2);
    digits("setup_time_s", jnum(o, "setup_time_s"), res.setup_time_s);
    json_t *kk = json_object_get(o, "kkt");
    assert_int_equal(json_integer_value(json_object_get(kk, "nlp_variables")), 11);
    assert_int_equal(json_integer_value(json_object_get(kk, "nlp_constraints")), 12);
    assert_int_equal(json_integer_value(json_object_get(kk, "free_variables")), 13);
    assert_int_equal(json_integer_value(json_object_get(kk, "order")), 14);
    assert_int_equal(json_integer_value(json_object_get(kk, "nonzeros")), 15);
    digits("kkt.rcond", jnum(kk, "rcond"), res.kkt.rcond);
    digits("kkt.stationarity", jnum(kk, "stationarity"), res.kkt.stationarity);
    json_t *a = json_object_get(o, "parameters");
    assert_int_equal(json_array_size(a), 2);
    for (int i = 0; i < 2; i++) {
        const hgv_sens_param *sp = &res.param[i];
        json_t *p = json_array_get(a, i);
        assert_string_equal(json_string_value(json_object_get(p, "key")), sp->key);
        assert_string_equal(json_string_value(json_object_get(p, "unit")), sp->unit);
        digits("value", jnum(p, "value"), sp->value);
        digits("dV_dp", jnum(p, "dV_dp"), sp->dV);
        digits("dV_dp_chain", jnum(p, "dV_dp_chain"), sp->dV_chain);
        digits("elasticity", jnum(p, "elasticity"), sp->elasticity);
        digits("V_minus", jnum(p, "V_minus"), sp->V_lo);
        digits("V_plus", jnum(p, "V_plus"), sp->V_hi);
        digits("dtf_dp", jnum(p, "dtf_dp"), sp->dtf);
        digits("time_s", jnum(p, "time_s"), sp->time_s);
        json_t *h = json_object_get(p, "altitude_at_fixed_time");
        assert_int_equal(json_array_size(h), HGV_SENS_NTIMES);
        for (int j = 0; j < HGV_SENS_NTIMES; j++) {
            digits("t_sample", jnum(json_array_get(h, j), "time_s"), sp->t_sample[j]);
            digits("dh_t", jnum(json_array_get(h, j), "dh_dp"), sp->dh_t[j]);
        }
        json_t *pk = json_object_get(p, "dpeak_dp");
        digits("dpeak heat", jnum(pk, "heat_flux"), sp->dpeak[HGV_P_HEAT]);
        digits("dpeak qbar", jnum(pk, "dynamic_pressure"), sp->dpeak[HGV_P_QBAR]);
        digits("dpeak load", jnum(pk, "load_factor"), sp->dpeak[HGV_P_LOAD]);
        json_t *fd = json_object_get(p, "fd");
        if (i == 0) {
            assert_true(json_is_null(json_object_get(p, "multiplier_sum")));
            digits("fd.step", jnum(fd, "step"), 1e-3);
            digits("fd.dV_dp", jnum(fd, "dV_dp"), sp->fd_dV);
            digits("fd.dV_dp_half_step", jnum(fd, "dV_dp_half_step"), sp->fd_dV_half);
            digits("fd.error_estimate", jnum(fd, "error_estimate"), sp->fd_error);
            digits("fd.dV_dp_extrapolated", jnum(fd, "dV_dp_extrapolated"), sp->fd_dV_extrap);
            digits("fd.dtf_dp", jnum(fd, "dtf_dp"), sp->fd_dtf);
            assert_int_equal(json_integer_value(json_object_get(fd, "ipopt_iterations")), 40);
            assert_true(json_is_null(json_object_get(p, "V_minus_solved"))); /* failed: NAN */
            assert_string_equal(json_string_value(json_object_get(p, "V_minus_status")),
                                hgv_status_str(HGV_ERR_NOT_CONVERGED));
            digits("V_plus_solved", jnum(p, "V_plus_solved"), sp->V_hi_solved);
            assert_string_equal(json_string_value(json_object_get(p, "V_plus_status")), hgv_status_str(HGV_OK));
        } else {
            digits("multiplier_sum", jnum(p, "multiplier_sum"), sp->mult_sum);
            assert_true(json_is_null(fd));
            assert_true(json_is_null(json_object_get(p, "V_plus_solved")));
            assert_null(json_object_get(p, "V_plus_status"));
        }
    }
    json_decref(o);
}

/* A CSV file as cells: rows[r][c] (text, "" when empty); returns the row count. */
#define MAXR 16
#define MAXC 64
static char *cells[MAXR][MAXC];
static int ncells[MAXR];

static int split_csv(char *text)
{
    int nr = 0;
    for (char *line = strtok(text, "\n"); line && nr < MAXR; line = strtok(NULL, "\n"), nr++) {
        int nc = 0;
        for (char *s = line;; nc++) {
            assert_true(nc < MAXC);
            cells[nr][nc] = s;
            char *comma = strchr(s, ',');
            if (!comma) break;
            *comma = '\0', s = comma + 1;
        }
        ncells[nr] = nc + 1;
    }
    return nr;
}

static int column(const char *name)
{
    for (int c = 0; c < ncells[0]; c++)
        if (!strcmp(cells[0][c], name)) return c;
    fail_msg("no column %s", name);
    return -1;
}

/* Cell (r, name) as a number (fails when empty or not a number). */
static double cnum(int r, const char *name)
{
    const char *s = cells[r][column(name)];
    char *end;
    double v = strtod(s, &end);
    if (!*s || *end) fail_msg("row %d, %s: \"%s\" is not a number", r, name, s);
    return v;
}

static void empty(int r, const char *name)
{
    assert_string_equal(cells[r][column(name)], "");
}

static void test_sens_table_csv(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    snprintf(path, sizeof path, "%s/t.csv", dir);
    if (hgv_sens_write_table_csv(path, &res, &err)) fail_msg("%s", err.message);
    char *text = hgv_test_slurp(path, NULL);
    assert_non_null(text);
    assert_int_equal(split_csv(text), 3);
    static const char *pk[HGV_NP] = {"dpeak_heat_flux_dp", "dpeak_dynamic_pressure_dp", "dpeak_load_factor_dp"};
    for (int i = 0; i < 2; i++) {
        const hgv_sens_param *sp = &res.param[i];
        int r = i + 1;
        assert_int_equal(ncells[r], ncells[0]);
        assert_string_equal(cells[r][column("key")], sp->key);
        assert_string_equal(cells[r][column("unit")], sp->unit);
        assert_string_equal(cells[r][column("objective_unit")], "m");
        digits("objective_value", cnum(r, "objective_value"), res.objective_value);
        digits("value", cnum(r, "value"), sp->value);
        digits("dV_dp", cnum(r, "dV_dp"), sp->dV);
        digits("dV_dp_chain", cnum(r, "dV_dp_chain"), sp->dV_chain);
        digits("elasticity", cnum(r, "elasticity"), sp->elasticity);
        digits("V_minus", cnum(r, "V_minus"), sp->V_lo);
        digits("V_plus", cnum(r, "V_plus"), sp->V_hi);
        digits("dtf_dp", cnum(r, "dtf_dp"), sp->dtf);
        digits("time_s", cnum(r, "time_s"), sp->time_s);
        for (int j = 0; j < HGV_SENS_NTIMES; j++) {
            char tn[16], hn[16];
            snprintf(tn, sizeof tn, "t%d_s", j + 1), snprintf(hn, sizeof hn, "dh_t%d_dp", j + 1);
            digits(tn, cnum(r, tn), sp->t_sample[j]);
            digits(hn, cnum(r, hn), sp->dh_t[j]);
        }
        for (int q = 0; q < HGV_NP; q++)
            digits(pk[q], cnum(r, pk[q]), sp->dpeak[q]);
        if (i == 0) {
            empty(r, "multiplier_sum");
            empty(r, "V_minus_solved"); /* failed */
            digits("V_plus_solved", cnum(r, "V_plus_solved"), sp->V_hi_solved);
            digits("fd_step", cnum(r, "fd_step"), 1e-3);
            digits("fd_dV_dp", cnum(r, "fd_dV_dp"), sp->fd_dV);
            digits("fd_dV_dp_half", cnum(r, "fd_dV_dp_half"), sp->fd_dV_half);
            digits("fd_error", cnum(r, "fd_error"), sp->fd_error);
            digits("fd_dV_dp_extrapolated", cnum(r, "fd_dV_dp_extrapolated"), sp->fd_dV_extrap);
            digits("fd_dtf_dp", cnum(r, "fd_dtf_dp"), sp->fd_dtf);
        } else {
            digits("multiplier_sum", cnum(r, "multiplier_sum"), sp->mult_sum);
            empty(r, "V_plus_solved");
            empty(r, "fd_dV_dp");
            empty(r, "fd_step");
        }
    }
    free(text);
}

/* Per point: angles in degrees per parameter unit, the rest SI. */
static void test_sens_trajectory_csv(void **state)
{
    (void)state;
    char path[128];
    hgv_error err;
    snprintf(path, sizeof path, "%s/d.csv", dir);
    if (hgv_sens_write_trajectory_csv(path, &res, &err)) fail_msg("%s", err.message);
    char *text = hgv_test_slurp(path, NULL);
    assert_non_null(text);
    assert_int_equal(split_csv(text), 1 + 2 * NPTS);
    static const char *xn[HGV_NX] = {"d_altitude", "d_longitude_deg", "d_latitude_deg",
                                     "d_velocity", "d_flight_path_angle_deg", "d_heading_deg"};
    static const double xs[HGV_NX] = {1.0, DEG, DEG, 1.0, DEG, DEG};
    static const char *pn[HGV_NP] = {"d_heat_flux", "d_dynamic_pressure", "d_load_factor"};
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < NPTS; k++) {
            int r = 1 + i * NPTS + k;
            assert_string_equal(cells[r][column("key")], res.param[i].key);
            digits("point", cnum(r, "point"), k);
            digits("node", cnum(r, "node"), is_node[k]);
            digits("time_s", cnum(r, "time_s"), t[k]);
            digits("tau", cnum(r, "tau"), tau[k]);
            for (int e = 0; e < HGV_NX; e++)
                digits(xn[e], cnum(r, xn[e]), dx[i][k * HGV_NX + e] * xs[e]);
            digits("d_lift_control", cnum(r, "d_lift_control"), du[i][k * HGV_NU + HGV_U_LIFT]);
            digits("d_bank_deg", cnum(r, "d_bank_deg"), du[i][k * HGV_NU + HGV_U_BANK] * DEG);
            for (int q = 0; q < HGV_NP; q++)
                digits(pn[q], cnum(r, pn[q]), dp[i][k * HGV_NP + q]);
            digits("d_altitude_fixed_time", cnum(r, "d_altitude_fixed_time"), dhf[i][k]);
        }
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kkt_solve_hand),
        cmocka_unit_test(test_sens_json),
        cmocka_unit_test(test_sens_table_csv),
        cmocka_unit_test(test_sens_trajectory_csv),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
