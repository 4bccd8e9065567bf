/* Transcribe and solve the problems of ocp_examples.h, failing the test on
 * any error: shared by the collocation tests (header-only, static; include
 * after <cmocka.h> and ocp_examples.h). */
#ifndef HGV_TEST_OCP_SOLVE_H
#define HGV_TEST_OCP_SOLVE_H

#include "ocp_examples.h"

static hgv_colloc *make(const hgv_ocp *o, hgv_method m, int N, const double *mesh)
{
    hgv_colloc *c = NULL;
    hgv_error err;
    hgv_status s = hgv_colloc_create(o, m, N, mesh, &c, &err);
    if (s) fail_msg("create: %s", err.message);
    return c;
}

/* Solve and require success; the brachistochrone gets a guess that flies
 * downhill (theta = 1 rad, v = 3 m/s at the end, tf = 1 s). */
static void solve_ok(hgv_colloc *c, const hgv_ocp *o, hgv_colloc_result *r)
{
    hgv_error err;
    if (o->dynamics == br_dynamics) {
        double x0[3] = {0, 0, 0}, xf[3] = {o->xf_lo[0], o->xf_lo[1], 3.0}, u[1] = {1.0};
        assert_int_equal(hgv_colloc_guess_straight_line(c, 1.0, x0, xf, u, &err), HGV_OK);
    }
    hgv_status s = hgv_colloc_solve(c, NULL, 0, r, &err);
    if (s) fail_msg("solve: %s", err.message);
    assert_string_equal(r->ipopt_status_name, "Solve_Succeeded");
}

/* Objective error of a fresh solve. */
static double objective_error(const hgv_ocp *o, hgv_method m, int N, double exact)
{
    hgv_colloc *c = make(o, m, N, NULL);
    hgv_colloc_result r;
    solve_ok(c, o, &r);
    double e = r.objective - exact;
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
    return e;
}

#endif
