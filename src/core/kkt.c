/* The reduced KKT system of a solved transcription (sensitivity.h), its
 * UMFPACK factorisation, and the derivative of the optimum with respect to
 * one parameter.
 *
 * Why UMFPACK: K = [H A^T; A 0] is symmetric indefinite with a zero block,
 * so a Cholesky (CHOLMOD LL') does not apply and CHOLMOD's LDL' has no
 * pivoting to get past the zero diagonal; UMFPACK's threshold partial
 * pivoting factorises it as it stands, keeps the symbolic analysis
 * (ordering) apart from the numeric factorisation, and reports a singular
 * matrix, its condition estimate and its determinant (whose sign checks
 * the inertia's parity). KLU would do too, but UMFPACK is already linked.
 *
 * Layout: the KKT unknowns are the free variables (in z order), then the
 * active rows (in g order). Triplets are built once per pattern with the
 * index of the Hessian / Jacobian entry each one copies; the CSC values are
 * refilled through UMFPACK's triplet-to-column map. */
#include "base/alloc.h"
#include "base/clock.h"
#include "core/colloc_impl.h"
#include "hgvopt/kkt.h"

#include <math.h>
#include <string.h>
#include <time.h>
#include <umfpack.h>

/* FIXED: lo == hi; NULL: free but undetermined (its KKT row is negligible) */
enum { SIDE_NONE = 0, SIDE_LO = 1, SIDE_HI = 2, SIDE_FIXED = 3, SIDE_NULL = 4 };

struct hgv_kkt {
    int n, m, nnz_jac, nnz_hess;
    hgv_kkt_options opt;
    hgv_ocp ocp;                  /* the base transcription's OCP (its scales) */
    double *z, *lambda, *zl, *zu; /* the optimum, copied [n], [m], [n], [n] */
    double *grad, *jval, *hval;   /* grad F, Jacobian, Hessian of L at z* */
    int *jrow, *jcol, *hrow, *hcol;
    unsigned char *zside, *gside;         /* [n], [m] */
    unsigned char *old_zside, *old_gside; /* the previous factorisation's */
    int *fidx, *aidx;                     /* [n] free index or -1, [m] active index or -1 */
    int nfree, nact, dim;

    int nt;                    /* triplets */
    int *ti, *tj, *tsrc, *map; /* tsrc: Hessian entry k, or nnz_hess + Jacobian entry */
    int *Ap, *Ai;
    double *Ax, *tx;
    void *symbolic, *numeric;
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];

    double *b, *x;                             /* [dim] right-hand side and solution */
    double *pg[2], *pj[2], *pc[2];             /* +-: gradient [n], Jacobian [nnz], constraints [m] */
    double *pzl[2], *pzu[2], *pgl[2], *pgu[2]; /* +-: bounds */
    double *dres, *dzb, *dgl;                  /* [m] d(g - b)/dp, [n] d bound/dp, [n] d grad L/dp */
    hgv_kkt_info stat;
};

void hgv_kkt_options_default(hgv_kkt_options *o)
{
    o->mult_tol = 1e-8;
    o->ratio = 1e-2;
    o->null_tol = 1e-6;
}

/* ---- allocation ------------------------------------------------------------- */

static void free_factors(hgv_kkt *k)
{
    if (k->numeric) umfpack_di_free_numeric(&k->numeric);
    if (k->symbolic) umfpack_di_free_symbolic(&k->symbolic);
    k->numeric = k->symbolic = NULL;
}

static void free_pattern(hgv_kkt *k)
{
    void *a[] = {k->ti, k->tj, k->tsrc, k->map, k->Ap, k->Ai, k->Ax, k->tx, k->b, k->x};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++)
        hgv_free(a[i]);
    k->ti = k->tj = k->tsrc = k->map = k->Ap = k->Ai = NULL;
    k->Ax = k->tx = k->b = k->x = NULL;
}

void hgv_kkt_free(hgv_kkt **kp)
{
    if (!kp || !*kp) return;
    hgv_kkt *k = *kp;
    free_factors(k);
    free_pattern(k);
    void *a[] = {k->z,         k->lambda, k->zl,     k->zu,     k->grad,   k->jval,   k->hval,
                 k->jrow,      k->jcol,   k->hrow,   k->hcol,   k->zside,  k->gside,  k->old_zside,
                 k->old_gside, k->fidx,   k->aidx,   k->pg[0],  k->pg[1],  k->pj[0],  k->pj[1],
                 k->pc[0],     k->pc[1],  k->pzl[0], k->pzl[1], k->pzu[0], k->pzu[1], k->pgl[0],
                 k->pgl[1],    k->pgu[0], k->pgu[1], k->dres,   k->dzb,    k->dgl};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++)
        hgv_free(a[i]);
    hgv_free(k);
    *kp = NULL;
}

static double *dvec(int n)
{
    return hgv_calloc((size_t)(n > 0 ? n : 1), sizeof(double));
}
static int *ivec(int n)
{
    return hgv_calloc((size_t)(n > 0 ? n : 1), sizeof(int));
}

/* Everything whose size the transcription fixes. */
static int allocate(hgv_kkt *k)
{
    int n = k->n, m = k->m, nj = k->nnz_jac, nh = k->nnz_hess, ok = 1;
    k->z = dvec(n), k->lambda = dvec(m), k->zl = dvec(n), k->zu = dvec(n);
    k->grad = dvec(n), k->jval = dvec(nj), k->hval = dvec(nh);
    k->jrow = ivec(nj), k->jcol = ivec(nj), k->hrow = ivec(nh), k->hcol = ivec(nh);
    k->zside = hgv_calloc((size_t)n + 1, 1), k->gside = hgv_calloc((size_t)m + 1, 1);
    k->old_zside = hgv_calloc((size_t)n + 1, 1), k->old_gside = hgv_calloc((size_t)m + 1, 1);
    k->fidx = ivec(n), k->aidx = ivec(m);
    k->dres = dvec(m), k->dzb = dvec(n), k->dgl = dvec(n);
    ok = k->z && k->lambda && k->zl && k->zu && k->grad && k->jval && k->hval && k->jrow && k->jcol &&
         k->hrow && k->hcol && k->zside && k->gside && k->old_zside && k->old_gside && k->fidx && k->aidx &&
         k->dres && k->dzb && k->dgl;
    for (int s = 0; s < 2; s++) {
        k->pg[s] = dvec(n), k->pj[s] = dvec(nj), k->pc[s] = dvec(m);
        k->pzl[s] = dvec(n), k->pzu[s] = dvec(n), k->pgl[s] = dvec(m), k->pgu[s] = dvec(m);
        ok = ok && k->pg[s] && k->pj[s] && k->pc[s] && k->pzl[s] && k->pzu[s] && k->pgl[s] && k->pgu[s];
    }
    return ok;
}

/* ---- active set ------------------------------------------------------------- */

static int finite_bound(double b)
{
    return fabs(b) < HGV_NLP_INF;
}

/* Side of one bounded quantity v in [lo, hi] with multipliers ml (lower,
 * >= 0) and mu (upper, >= 0): a side is active when its multiplier m
 * exceeds mult_tol and m >= ratio s, s its slack (the rule of
 * hgv_kkt_options). *amb is set when m / s is within a factor
 * HGV_KKT_AMBIGUOUS of ratio on a side that has a multiplier. */
static int classify(const hgv_kkt_options *o, double v, double lo, double hi, double ml, double mu, int *amb)
{
    *amb = 0;
    if (lo == hi) return SIDE_FIXED;
    double sl = finite_bound(lo) ? fmax(v - lo, 0.0) : INFINITY,
           su = finite_bound(hi) ? fmax(hi - v, 0.0) : INFINITY;
    int lo_act = ml > o->mult_tol && ml >= o->ratio * sl, hi_act = mu > o->mult_tol && mu >= o->ratio * su;
    for (int side = 0; side < 2; side++) {
        double m = side ? mu : ml, sl_ = side ? su : sl;
        if (m > o->mult_tol && isfinite(sl_) && m * HGV_KKT_AMBIGUOUS >= o->ratio * sl_ &&
            m <= HGV_KKT_AMBIGUOUS * o->ratio * sl_)
            *amb = 1;
    }
    if (lo_act && hi_act) return ml >= mu ? SIDE_LO : SIDE_HI;
    return lo_act ? SIDE_LO : hi_act ? SIDE_HI : SIDE_NONE;
}

/* Sides of every variable and row at (z, g, multipliers); counts go to
 * k->stat. */
static void classify_all(hgv_kkt *k, hgv_colloc *c, const double *g)
{
    int amb = 0;
    hgv_kkt_info *s = &k->stat;
    s->nfree = s->nfixed = s->nbound_active = s->nequality = s->nactive = s->nambiguous = 0;
    s->nundetermined = 0;
    for (int i = 0; i < k->n; i++) {
        int side = classify(&k->opt, k->z[i], c->z_lo[i], c->z_hi[i], k->zl[i], k->zu[i], &amb);
        s->nambiguous += amb;
        k->zside[i] = (unsigned char)side;
        if (side == SIDE_NONE)
            s->nfree++;
        else
            s->nfixed++, s->nbound_active += side != SIDE_FIXED;
    }
    for (int r = 0; r < k->m; r++) { /* Ipopt: lambda > 0 at an upper bound, < 0 at a lower */
        double l = k->lambda[r];
        int side = classify(&k->opt, g[r], c->g_lo[r], c->g_hi[r], fmax(-l, 0.0), fmax(l, 0.0), &amb);
        s->nambiguous += amb;
        k->gside[r] = (unsigned char)side;
        if (side == SIDE_FIXED)
            s->nequality++;
        else if (side != SIDE_NONE)
            s->nactive++;
    }
}

/* Free variables whose row of K (H over the free variables, A over the
 * active rows) is below null_tol times K's largest entry are undetermined:
 * they make K singular, or nearly so, without moving anything else (the
 * bank angle where C_L = 0). They keep dz = 0, the minimum-norm choice.
 * Uses k->dgl as scratch for the row maxima. */
static void mark_undetermined(hgv_kkt *k)
{
    double *row = k->dgl, big = 0.0;
    memset(row, 0, sizeof(double) * (size_t)k->n);
    for (int e = 0; e < k->nnz_hess; e++) {
        int a = k->hrow[e], b = k->hcol[e];
        if (k->zside[a] != SIDE_NONE || k->zside[b] != SIDE_NONE) continue;
        double v = fabs(k->hval[e]);
        row[a] = fmax(row[a], v), row[b] = fmax(row[b], v), big = fmax(big, v);
    }
    for (int e = 0; e < k->nnz_jac; e++) {
        int c = k->jcol[e];
        if (k->gside[k->jrow[e]] == SIDE_NONE || k->zside[c] != SIDE_NONE) continue;
        row[c] = fmax(row[c], fabs(k->jval[e])), big = fmax(big, fabs(k->jval[e]));
    }
    for (int i = 0; i < k->n; i++)
        if (k->zside[i] == SIDE_NONE && row[i] <= k->opt.null_tol * big) {
            k->zside[i] = SIDE_NULL;
            k->stat.nfree--, k->stat.nundetermined++;
        }
}

static void number_unknowns(hgv_kkt *k)
{
    k->nfree = k->nact = 0;
    for (int i = 0; i < k->n; i++)
        k->fidx[i] = k->zside[i] == SIDE_NONE ? k->nfree++ : -1;
    for (int r = 0; r < k->m; r++)
        k->aidx[r] = k->gside[r] != SIDE_NONE ? k->nact++ : -1;
    k->dim = k->nfree + k->nact;
}

/* ---- pattern and factorisation ---------------------------------------------- */

static void add_triplet(hgv_kkt *k, int i, int j, int src)
{
    if (k->ti) k->ti[k->nt] = i, k->tj[k->nt] = j, k->tsrc[k->nt] = src;
    k->nt++;
}

/* H_FF (both triangles) and A_AF, A_AF^T; with k->ti == NULL only counts. */
static void list_triplets(hgv_kkt *k)
{
    k->nt = 0;
    for (int e = 0; e < k->nnz_hess; e++) {
        int a = k->fidx[k->hrow[e]], b = k->fidx[k->hcol[e]];
        if (a < 0 || b < 0) continue;
        add_triplet(k, a, b, e);
        if (a != b) add_triplet(k, b, a, e);
    }
    for (int e = 0; e < k->nnz_jac; e++) {
        int r = k->aidx[k->jrow[e]], col = k->fidx[k->jcol[e]];
        if (r < 0 || col < 0) continue;
        add_triplet(k, k->nfree + r, col, k->nnz_hess + e);
        add_triplet(k, col, k->nfree + r, k->nnz_hess + e);
    }
}

static double source_value(const hgv_kkt *k, int src)
{
    return src < k->nnz_hess ? k->hval[src] : k->jval[src - k->nnz_hess];
}

/* Triplets, CSC pattern and map for the current sides, then the symbolic
 * analysis. */
static hgv_status build_pattern(hgv_kkt *k, hgv_error *err)
{
    static const char *f = "hgv_kkt_create";
    free_factors(k);
    free_pattern(k);
    number_unknowns(k);
    list_triplets(k);
    int nt = k->nt;
    k->ti = ivec(nt), k->tj = ivec(nt), k->tsrc = ivec(nt), k->map = ivec(nt);
    k->Ap = ivec(k->dim + 1), k->Ai = ivec(nt), k->Ax = dvec(nt), k->tx = dvec(nt);
    k->b = dvec(k->dim), k->x = dvec(k->dim);
    if (!k->ti || !k->tj || !k->tsrc || !k->map || !k->Ap || !k->Ai || !k->Ax || !k->tx || !k->b || !k->x)
        return hgv_error_set(err, HGV_ERR_NOMEM, f, "no memory for the KKT matrix (%d non-zeros)", nt);
    list_triplets(k);
    for (int t = 0; t < nt; t++)
        k->tx[t] = source_value(k, k->tsrc[t]);
    int st = umfpack_di_triplet_to_col(k->dim, k->dim, nt, k->ti, k->tj, k->tx, k->Ap, k->Ai, k->Ax, k->map);
    if (st != UMFPACK_OK)
        return hgv_error_set(err, HGV_ERR_INTERNAL, f, "umfpack_di_triplet_to_col: status %d", st);
    k->stat.nnz = k->Ap[k->dim];
    k->stat.dim = k->dim;
    double t0 = hgv_clock_s();
    st = umfpack_di_symbolic(k->dim, k->dim, k->Ap, k->Ai, k->Ax, &k->symbolic, k->control, k->info);
    k->stat.symbolic_time_s = hgv_clock_s() - t0;
    k->stat.nsymbolic++;
    if (st != UMFPACK_OK)
        return hgv_error_set(err, st == UMFPACK_ERROR_out_of_memory ? HGV_ERR_NOMEM : HGV_ERR_SOLVER, f,
                             "UMFPACK symbolic analysis of the %d x %d KKT matrix failed (status %d)", k->dim,
                             k->dim, st);
    return HGV_OK;
}

/* sign(det K) = (-1)^(number of negative eigenvalues); at a strict minimum
 * with LICQ the inertia is (nfree, nact, 0), so the sign is (-1)^nact. */
static int inertia_parity(hgv_kkt *k)
{
    double mx = 0.0, ex = 0.0;
    if (umfpack_di_get_determinant(&mx, &ex, k->numeric, NULL) != UMFPACK_OK) return 0;
    return (mx > 0.0) == (k->nact % 2 == 0);
}

static hgv_status factor_numeric(hgv_kkt *k, hgv_error *err)
{
    memset(k->Ax, 0, sizeof(double) * (size_t)(k->nt > 0 ? k->nt : 1));
    for (int t = 0; t < k->nt; t++)
        k->Ax[k->map[t]] += source_value(k, k->tsrc[t]);
    if (k->numeric) umfpack_di_free_numeric(&k->numeric);
    double t0 = hgv_clock_s();
    int st = umfpack_di_numeric(k->Ap, k->Ai, k->Ax, k->symbolic, &k->numeric, k->control, k->info);
    k->stat.numeric_time_s = hgv_clock_s() - t0;
    k->stat.nnumeric++;
    k->stat.rcond = k->info[UMFPACK_RCOND];
    k->stat.singular = st == UMFPACK_WARNING_singular_matrix;
    if (k->stat.singular) { /* not an error: the envelope derivatives need no solve */
        k->stat.inertia_parity_ok = 0;
        return HGV_OK;
    }
    if (st != UMFPACK_OK)
        return hgv_error_set(err, st == UMFPACK_ERROR_out_of_memory ? HGV_ERR_NOMEM : HGV_ERR_SOLVER,
                             "hgv_kkt_create", "UMFPACK numeric factorisation failed (status %d)", st);
    k->stat.inertia_parity_ok = inertia_parity(k);
    return HGV_OK;
}

/* max |(grad F + J^T lambda - zL + zU)_i| over the free variables. */
static double stationarity(const hgv_kkt *k)
{
    double *gl = k->dgl, worst = 0.0; /* scratch */
    for (int i = 0; i < k->n; i++)
        gl[i] = k->grad[i] - k->zl[i] + k->zu[i];
    for (int e = 0; e < k->nnz_jac; e++)
        gl[k->jcol[e]] += k->lambda[k->jrow[e]] * k->jval[e];
    for (int i = 0; i < k->n; i++)
        if (k->fidx[i] >= 0) worst = fmax(worst, fabs(gl[i]));
    return worst;
}

/* Copy the optimum, evaluate the derivatives at it, classify, and analyse
 * (when the pattern is new) and factorise. */
static hgv_status factor_at(hgv_kkt *k, hgv_colloc *c, const hgv_colloc_result *r, hgv_error *err)
{
    double t0 = hgv_clock_s();
    memcpy(k->z, r->z, sizeof(double) * (size_t)k->n);
    memcpy(k->lambda, r->lambda, sizeof(double) * (size_t)k->m);
    memcpy(k->zl, r->z_lo_mult, sizeof(double) * (size_t)k->n);
    memcpy(k->zu, r->z_hi_mult, sizeof(double) * (size_t)k->n);
    double *g = k->pc[0]; /* scratch */
    hgv_status st = hgv_colloc_eval_constraints(c, k->z, g);
    if (!st) st = hgv_colloc_eval_gradient(c, k->z, k->grad);
    if (!st) st = hgv_colloc_eval_jacobian(c, k->z, k->jval);
    if (!st) st = hgv_colloc_eval_hessian(c, k->z, 1.0, k->lambda, k->hval);
    if (st)
        return hgv_error_set(err, st, "hgv_kkt_create",
                             "the transcription cannot be evaluated at the optimum");
    memcpy(k->old_zside, k->zside, (size_t)k->n);
    memcpy(k->old_gside, k->gside, (size_t)k->m);
    classify_all(k, c, g);
    mark_undetermined(k);
    int changed =
        memcmp(k->old_zside, k->zside, (size_t)k->n) || memcmp(k->old_gside, k->gside, (size_t)k->m);
    int analyse = changed || !k->symbolic;
    if (analyse) st = build_pattern(k, err);
    k->stat.assemble_time_s =
        hgv_clock_s() - t0 - (analyse ? k->stat.symbolic_time_s : 0.0); /* without UMFPACK's */
    if (!st) st = factor_numeric(k, err);
    k->stat.stationarity = stationarity(k);
    return st;
}

static int same_sizes(const hgv_kkt *k, const hgv_colloc *c, const hgv_colloc_result *r)
{
    return c->n == k->n && c->m == k->m && c->nnz_jac == k->nnz_jac && c->nnz_hess == k->nnz_hess &&
           (!r ||
            (r->nvars == k->n && r->ncons == k->m && r->z && r->lambda && r->z_lo_mult && r->z_hi_mult));
}

hgv_status hgv_kkt_create(hgv_colloc *c, const hgv_colloc_result *r, const hgv_kkt_options *o, hgv_kkt **out,
                          hgv_error *err)
{
    if (!c || !r || !out) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "c, r and out are required");
    *out = NULL;
    if (r->nvars != c->n || r->ncons != c->m || !r->z || !r->lambda || !r->z_lo_mult || !r->z_hi_mult)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                             "the solution (%d variables, %d constraints) is not one of this transcription "
                             "(%d, %d)",
                             r->nvars, r->ncons, c->n, c->m);
    hgv_kkt *k = hgv_calloc(1, sizeof *k);
    if (!k) return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    k->n = c->n, k->m = c->m, k->nnz_jac = c->nnz_jac, k->nnz_hess = c->nnz_hess;
    k->ocp = c->ocp;
    if (o)
        k->opt = *o;
    else
        hgv_kkt_options_default(&k->opt);
    k->stat.nvars = k->n, k->stat.ncons = k->m;
    umfpack_di_defaults(k->control);
    hgv_status st = allocate(k) ? HGV_OK : hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory");
    if (!st) {
        hgv_colloc_jacobian_structure(c, k->jrow, k->jcol);
        hgv_colloc_hessian_structure(c, k->hrow, k->hcol);
        st = factor_at(k, c, r, err);
    }
    if (st) hgv_kkt_free(&k);
    *out = k;
    return st;
}

hgv_status hgv_kkt_refactor(hgv_kkt *k, hgv_colloc *c, const hgv_colloc_result *r, hgv_error *err)
{
    if (!k || !c || !r) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "k, c and r are required");
    if (!same_sizes(k, c, r))
        return hgv_error_set(err, HGV_ERR_INPUT, __func__,
                             "the transcription or solution has another layout");
    return factor_at(k, c, r, err);
}

void hgv_kkt_get_info(const hgv_kkt *k, hgv_kkt_info *info)
{
    *info = k->stat;
}

hgv_status hgv_kkt_solve(hgv_kkt *k, double *b, hgv_error *err)
{
    if (!k || !b || !k->numeric)
        return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no factorised KKT matrix");
    if (k->stat.singular)
        return hgv_error_set(err, HGV_ERR_SOLVER, __func__,
                             "the %d x %d KKT matrix is singular (%d free variables, %d active rows): no "
                             "second-order sufficiency, or dependent active constraints",
                             k->dim, k->dim, k->nfree, k->nact);
    double t0 = hgv_clock_s();
    int st = umfpack_di_solve(UMFPACK_A, k->Ap, k->Ai, k->Ax, k->x, b, k->numeric, k->control, k->info);
    k->stat.solve_time_s = hgv_clock_s() - t0;
    if (st != UMFPACK_OK)
        return hgv_error_set(err, HGV_ERR_SOLVER, __func__, "UMFPACK solve failed (status %d)", st);
    memcpy(b, k->x, sizeof(double) * (size_t)k->dim);
    return HGV_OK;
}

/* ---- parameter derivative ----------------------------------------------------- */

static int same_scales(const hgv_ocp *a, const hgv_ocp *b)
{
    int same = a->nx == b->nx && a->nu == b->nu && a->npath == b->npath && a->nend == b->nend &&
               a->t_scale == b->t_scale && a->obj_scale == b->obj_scale;
    for (int i = 0; same && i < a->nx; i++)
        same = a->x_scale[i] == b->x_scale[i];
    for (int i = 0; same && i < a->nu; i++)
        same = a->u_scale[i] == b->u_scale[i];
    for (int i = 0; same && i < a->npath; i++)
        same = a->path_scale[i] == b->path_scale[i];
    for (int i = 0; same && i < a->nend; i++)
        same = a->end_scale[i] == b->end_scale[i];
    return same;
}

/* First derivatives of perturbed transcription c at z* into slot s. */
static hgv_status eval_side(hgv_kkt *k, hgv_colloc *c, int s, double *F)
{
    hgv_status st = hgv_colloc_eval_objective(c, k->z, F);
    if (!st) st = hgv_colloc_eval_gradient(c, k->z, k->pg[s]);
    if (!st) st = hgv_colloc_eval_jacobian(c, k->z, k->pj[s]);
    if (!st) st = hgv_colloc_eval_constraints(c, k->z, k->pc[s]);
    hgv_colloc_get_bounds(c, k->pzl[s], k->pzu[s], k->pgl[s], k->pgu[s]);
    for (int e = 0; !st && e < k->nnz_jac; e++) /* grad L = grad F + J^T lambda */
        k->pg[s][k->jcol[e]] += k->lambda[k->jrow[e]] * k->pj[s][e];
    return st;
}

static double side_bound(unsigned char side, double lo, double hi)
{
    return side == SIDE_HI ? hi : lo;
}

/* The bound of row r that its multiplier lambda presses on: an active or
 * equality row's own side; for an inactive row the side of lambda's sign
 * (Ipopt: lambda > 0 at an upper bound). */
static unsigned char row_side(const hgv_kkt *k, int r)
{
    if (k->gside[r] != SIDE_NONE) return k->gside[r];
    return k->lambda[r] > 0.0 ? SIDE_HI : SIDE_LO;
}

/* Central differences over `step` of grad L, of g - b on every row (b the
 * bound of row_side; 0 where that bound is infinite) and of the fixed
 * variables' bounds. */
static void differences(hgv_kkt *k, double step)
{
    for (int i = 0; i < k->n; i++) {
        k->dgl[i] = (k->pg[0][i] - k->pg[1][i]) / step;
        unsigned char sd = k->zside[i];
        k->dzb[i] =
            (sd == SIDE_NONE || sd == SIDE_NULL)
                ? 0.0
                : (side_bound(sd, k->pzl[0][i], k->pzu[0][i]) - side_bound(sd, k->pzl[1][i], k->pzu[1][i])) /
                      step;
    }
    for (int r = 0; r < k->m; r++) {
        unsigned char sd = row_side(k, r);
        double bp = side_bound(sd, k->pgl[0][r], k->pgu[0][r]),
               bm = side_bound(sd, k->pgl[1][r], k->pgu[1][r]);
        k->dres[r] =
            finite_bound(bp) && finite_bound(bm) ? ((k->pc[0][r] - bp) - (k->pc[1][r] - bm)) / step : 0.0;
    }
}

/* b = -[dgradL_F + H_FX dzb_X ; dres_A + A_AX dzb_X]. */
static void right_hand_side(hgv_kkt *k)
{
    for (int i = 0; i < k->n; i++)
        if (k->fidx[i] >= 0) k->b[k->fidx[i]] = -k->dgl[i];
    for (int r = 0; r < k->m; r++)
        if (k->aidx[r] >= 0) k->b[k->nfree + k->aidx[r]] = -k->dres[r];
    for (int e = 0; e < k->nnz_hess; e++) { /* lower triangle: both (r, c) and (c, r) */
        int a = k->hrow[e], c = k->hcol[e];
        if (k->fidx[a] >= 0 && k->fidx[c] < 0) k->b[k->fidx[a]] -= k->hval[e] * k->dzb[c];
        if (a != c && k->fidx[c] >= 0 && k->fidx[a] < 0) k->b[k->fidx[c]] -= k->hval[e] * k->dzb[a];
    }
    for (int e = 0; e < k->nnz_jac; e++) {
        int r = k->aidx[k->jrow[e]], c = k->jcol[e];
        if (r >= 0 && k->fidx[c] < 0) k->b[k->nfree + r] -= k->jval[e] * k->dzb[c];
    }
}

/* Envelope theorem: dJ/dp = dL/dp at fixed (z*, lambda*) = dF/dp + sum_r
 * lambda_r d(g_r - b_r)/dp + sum_i (zL_i dz_lo,i/dp - zU_i dz_hi,i/dp)
 * (scaled), over every row and bound: an inactive one carries only the
 * barrier's mu / s, and an entry the active-set rule misjudged keeps its
 * true multiplier here (the chain rule through dz then disagrees, which
 * the caller checks). */
static double envelope(const hgv_kkt *k, double dF, double step)
{
    double d = dF;
    for (int r = 0; r < k->m; r++)
        d += k->lambda[r] * k->dres[r];
    for (int i = 0; i < k->n; i++) {
        if (finite_bound(k->pzl[0][i]) && finite_bound(k->pzl[1][i]))
            d += k->zl[i] * (k->pzl[0][i] - k->pzl[1][i]) / step;
        if (finite_bound(k->pzu[0][i]) && finite_bound(k->pzu[1][i]))
            d -= k->zu[i] * (k->pzu[0][i] - k->pzu[1][i]) / step;
    }
    return d;
}

static hgv_status check_pair(const hgv_kkt *k, const hgv_colloc *plus, const hgv_colloc *minus, double step,
                             hgv_error *err)
{
    if (!plus || !minus || !(step != 0.0) || !isfinite(step))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_kkt_parameter",
                             "two transcriptions and a non-zero step are required");
    if (!same_sizes(k, plus, NULL) || !same_sizes(k, minus, NULL))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_kkt_parameter",
                             "the perturbed transcriptions have another layout than the base one");
    if (!same_scales(&k->ocp, &plus->ocp) || !same_scales(&k->ocp, &minus->ocp))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_kkt_parameter",
                             "the perturbed transcriptions must use the base transcription's scales");
    return HGV_OK;
}

hgv_status hgv_kkt_parameter(hgv_kkt *k, hgv_colloc *plus, hgv_colloc *minus, double step,
                             hgv_kkt_derivative *d, double *dz, double *dlambda, hgv_error *err)
{
    if (!k || !d) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "k and d are required");
    hgv_status st = check_pair(k, plus, minus, step, err);
    if (st) return st;
    double Fp, Fm;
    if (eval_side(k, plus, 0, &Fp) || eval_side(k, minus, 1, &Fm))
        return hgv_error_set(err, HGV_ERR_EVAL, __func__,
                             "a perturbed transcription cannot be evaluated at the optimum");
    differences(k, step);
    d->dF_dp = (Fp - Fm) / step;
    d->dJ = k->ocp.obj_scale * envelope(k, d->dF_dp, step);
    d->has_dz = !k->stat.singular;
    d->dJ_chain = NAN;
    for (int i = 0; dz && i < k->n; i++)
        dz[i] = NAN;
    for (int r = 0; dlambda && r < k->m; r++)
        dlambda[r] = NAN;
    if (!d->has_dz) return HGV_OK; /* the envelope alone */
    right_hand_side(k);
    if ((st = hgv_kkt_solve(k, k->b, err))) return st;
    double chain = d->dF_dp;
    for (int i = 0; i < k->n; i++) {
        double dzi = k->fidx[i] >= 0 ? k->b[k->fidx[i]] : k->dzb[i];
        chain += k->grad[i] * dzi;
        if (dz) dz[i] = dzi;
    }
    for (int r = 0; dlambda && r < k->m; r++)
        dlambda[r] = k->aidx[r] >= 0 ? k->b[k->nfree + k->aidx[r]] : 0.0;
    d->dJ_chain = k->ocp.obj_scale * chain;
    return HGV_OK;
}

/* ---- polish ------------------------------------------------------------------------ */

hgv_status hgv_kkt_polish(hgv_colloc *c, const hgv_colloc_result *r, const hgv_solver_option *opts,
                           int nopts, double tol, hgv_colloc_result *out, hgv_error *err)
{
    static const char *f = "hgv_kkt_polish";
    if (!c || !r || !out || nopts < 0 || (nopts > 0 && !opts) || !(tol > 0.0))
        return hgv_error_set(err, HGV_ERR_INPUT, f, "c, r, out and a tolerance > 0 are required");
    memset(out, 0, sizeof *out);
    /* start at the barrier the optimum sits at; keep the interior point:
     * projected onto the bounds, a control at 0 (C_L) makes the load factor
     * sqrt(L^2 + D^2) non-differentiable */
    hgv_nlp_settings set = {.tol = tol, .mu_init = 1e-9, .keep_interior = 1};
    hgv_status st = hgv_colloc_set_guess_result(c, r, 1, err);
    if (!st) st = hgv_colloc_solve_with(c, &set, opts, nopts, out, err);
    if (!st && strcmp(out->ipopt_status_name, "Solve_Succeeded"))
        st = hgv_error_set(err, HGV_ERR_NOT_CONVERGED, f, "the polish stopped at %s, not at tol = %g",
                           out->ipopt_status_name, tol);
    return st;
}
