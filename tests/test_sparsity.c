/* The structural sparsity pattern (collocation.c, "pattern") against the
 * dense blocks it replaces, on Betts' Shuttle maximum cross-range
 * (problems/shuttle-max-crossrange.ini), Hermite-Simpson, N = 100, cold
 * from the straight-line guess with the problem's solver options.
 *
 * Both NLPs hand Ipopt the same value at every entry of the structural
 * pattern and exact zeros at the rest (test_derivatives, check_pattern),
 * so the two solves differ only in MUMPS's ordering of the KKT matrix and
 * with it the rounding of each step (~1e-15 relative per factorisation).
 * On this well-conditioned problem that leaves every accept/reject
 * decision and the iteration count unchanged and the optimum the same to
 * far below Ipopt's tolerance (1e-8 scaled): the objectives must agree to
 * 1e-9 relative (measured: to the last digit, 60 iterations each). The
 * structural pattern must be the smaller: no equation depends on
 * longitude, and most depend on a few of a point's 8 variables. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <cmocka.h>

#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

typedef struct {
    int iterations, nnz_jac, nnz_hess;
    double objective;
} solve_out;

static solve_out solve_shuttle(int dense)
{
    hgv_problem *p = hgv_test_problem("shuttle-max-crossrange.ini");
    hgv_entry *e = malloc(sizeof *e);
    hgv_error err;
    hgv_ocp o;
    hgv_colloc *c = NULL;
    hgv_colloc_result r;
    assert_non_null(e);
    assert_int_equal(hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, e, &o, &err), HGV_OK);
    assert_int_equal(hgv_colloc_create(&o, HGV_METHOD_HERMITE_SIMPSON, 100, NULL, &c, &err), HGV_OK);
    assert_int_equal(hgv_entry_guess_straight_line(p, e, c, &err), HGV_OK);
    if (dense) assert_int_equal(hgv_colloc_set_dense_pattern(c, 1, &err), HGV_OK);
    if (hgv_colloc_solve(c, p->solver_options, p->nsolver_options, &r, &err)) fail_msg("%s", err.message);
    solve_out s = {r.iterations, r.nnz_jac, r.nnz_hess, r.objective};
    hgv_colloc_result_free(&r);
    hgv_colloc_free(&c);
    free(e), free(p);
    return s;
}

static void test_structural_vs_dense(void **state)
{
    (void)state;
    solve_out d = solve_shuttle(1), s = solve_shuttle(0);
    assert_true(s.nnz_jac < d.nnz_jac && s.nnz_hess < d.nnz_hess);
    assert_int_equal(s.iterations, d.iterations);
    if (!(fabs(s.objective - d.objective) <= 1e-9 * fabs(d.objective)))
        fail_msg("objective %.15g (structural) vs %.15g (dense)", s.objective, d.objective);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_structural_vs_dense)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
