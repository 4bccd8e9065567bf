/* Direct-collocation transcription of an hgv_ocp: mesh, variable layout,
 * constraint list, sparsity of the Jacobian and of the Lagrangian Hessian
 * (built once), and their evaluation (no allocation). See colloc_impl.h for
 * the "group / use" representation.
 *
 * Time t = tf tau, tau in [0, 1]; interval k spans [tau_k, tau_k+1] with
 * tau-length h_k, so its time length is tf h_k. Defects, in physical units
 * and then divided by x_scale:
 *   trapezoidal     x_k+1 - x_k - tf h_k/2 (f_k + f_k+1)               = 0
 *   Hermite-Simpson x_m - (x_k + x_k+1)/2 - tf h_k/8 (f_k - f_k+1)     = 0
 *   (separated)     x_k+1 - x_k - tf h_k/6 (f_k + 4 f_m + f_k+1)       = 0
 * The Lagrange integral uses the matching quadrature (trapezoid, Simpson).
 */
#include "base/alloc.h"
#include "core/colloc_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int is_hs(hgv_method m) { return m != HGV_METHOD_TRAPEZOIDAL; }
static int hsize(int n) { return n * (n + 1) / 2; }
static double to_nlp(double v, double s)
{
    if (v <= -HGV_NLP_INF || v == -INFINITY) return -HGV_NLP_INF;
    if (v >= HGV_NLP_INF || v == INFINITY) return HGV_NLP_INF;
    return v / s;
}

/* ---- mesh and layout ----------------------------------------------------- */

static hgv_status set_mesh(hgv_colloc *c, const double *mesh, hgv_error *err)
{
    for (int k = 0; k <= c->N; k++) c->mesh[k] = mesh ? mesh[k] : (double)k / c->N;
    c->mesh[c->N] = 1.0;
    if (mesh && (mesh[0] != 0.0 || mesh[c->N] != 1.0))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create",
                             "the mesh must run from tau = 0 to tau = 1 (got %g .. %g)", mesh[0],
                             mesh[c->N]);
    for (int k = 0; k < c->N; k++)
        if (!(c->mesh[k + 1] > c->mesh[k]))
            return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create",
                                 "mesh breakpoints %d and %d (%g, %g) are not increasing", k,
                                 k + 1, c->mesh[k], c->mesh[k + 1]);
    return HGV_OK;
}

/* Points in time order, each with its states then (unless it is an HS-mean
 * midpoint) its controls; tf last. */
static void set_layout(hgv_colloc *c)
{
    int col = 0, hs = is_hs(c->method);
    for (int p = 0; p < c->P; p++) {
        int k = hs ? p / 2 : p;
        c->is_node[p] = !hs || p % 2 == 0;
        c->interval[p] = k < c->N ? k : c->N - 1;
        c->tau[p] = c->is_node[p] ? c->mesh[k] : 0.5 * (c->mesh[k] + c->mesh[k + 1]);
        c->xcol[p] = col;
        col += c->ocp.nx;
        c->ucol[p] = -1;
        if (c->is_node[p] || c->method == HGV_METHOD_HERMITE_SIMPSON) {
            c->ucol[p] = col;
            col += c->ocp.nu;
        }
    }
    c->tfcol = col;
    c->n = col + 1;
}

static hgv_cvar cvar1(int col, double scale)
{
    hgv_cvar v = {1, {col, -1}, {1.0, 0.0}, scale};
    return v;
}

/* Jet variables of point p: x, then u (or the mean of the node controls). */
static void point_vars(hgv_colloc *c, int p, hgv_cvar *v)
{
    const hgv_ocp *o = &c->ocp;
    for (int i = 0; i < o->nx; i++) v[i] = cvar1(c->xcol[p] + i, o->x_scale[i]);
    for (int j = 0; j < o->nu; j++) {
        if (c->ucol[p] >= 0) {
            v[o->nx + j] = cvar1(c->ucol[p] + j, o->u_scale[j]);
            continue;
        }
        int a = c->ucol[p - 1] + j, b = c->ucol[p + 1] + j; /* u_m = (u_k + u_k+1)/2 */
        hgv_cvar m = {2, {a, b}, {0.5, 0.5}, o->u_scale[j]};
        v[o->nx + j] = m;
    }
}

static int per_point_jets(const hgv_ocp *o) { return o->nx + o->npath + (o->has_lagrange ? 1 : 0); }

static void set_groups(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    int per = per_point_jets(o), nv = 0;
    for (int p = 0; p < c->P; p++) {
        hgv_cgroup g = {o->nx + o->nu, nv, p * per, per, p, 0, 0, 0, 0};
        point_vars(c, p, c->cvar + nv);
        c->group[p] = g;
        nv += g.nvar;
    }
    c->njet = c->P * per;
    if (c->ngroup > c->P) { /* end point: x(tf), tf */
        hgv_cgroup g = {o->nx + 1, nv, c->njet, (o->mayer ? 1 : 0) + o->nend, -1, 0, 0, 0, 0};
        int last = c->P - 1;
        for (int i = 0; i < o->nx; i++) c->cvar[nv + i] = cvar1(c->xcol[last] + i, o->x_scale[i]);
        c->cvar[nv + o->nx] = cvar1(c->tfcol, o->t_scale);
        c->group[c->P] = g;
        c->njet += g.njet;
        nv += g.nvar;
    }
    c->ncvar = nv;
}

/* ---- constraint and objective terms ------------------------------------- */

static void add_lin(hgv_colloc *c, int row, int col, double v)
{
    hgv_clin l = {row, col, v};
    c->lin[c->nlin++] = l;
}

static void add_use(hgv_colloc *c, int jet, int row, double coef, int beta)
{
    hgv_cuse u = {jet, row, coef, beta};
    c->use[c->nuse++] = u;
}

static int fjet(const hgv_colloc *c, int p, int i) { return c->group[p].jet0 + i; }

/* x_k+1 - x_k - tf h/2 (f_k + f_k+1), divided by x_scale. */
static void trapezoid_defects(hgv_colloc *c, int k)
{
    const hgv_ocp *o = &c->ocp;
    double h = c->mesh[k + 1] - c->mesh[k];
    for (int i = 0; i < o->nx; i++) {
        int r = k * o->nx + i;
        double a = -o->t_scale * h / (2.0 * o->x_scale[i]);
        add_lin(c, r, c->xcol[k] + i, -1.0);
        add_lin(c, r, c->xcol[k + 1] + i, 1.0);
        add_use(c, fjet(c, k, i), r, a, 1);
        add_use(c, fjet(c, k + 1, i), r, a, 1);
    }
}

/* Separated Hermite-Simpson: interpolation and Simpson defects. */
static void hs_defects(hgv_colloc *c, int k)
{
    const hgv_ocp *o = &c->ocp;
    double h = c->mesh[k + 1] - c->mesh[k];
    int pa = 2 * k, pm = 2 * k + 1, pb = 2 * k + 2;
    for (int i = 0; i < o->nx; i++) {
        int rm = 2 * k * o->nx + i, rs = (2 * k + 1) * o->nx + i;
        double s = o->t_scale * h / o->x_scale[i];
        add_lin(c, rm, c->xcol[pm] + i, 1.0); /* x_m - (x_k + x_k+1)/2 - tf h/8 (f_k - f_k+1) */
        add_lin(c, rm, c->xcol[pa] + i, -0.5);
        add_lin(c, rm, c->xcol[pb] + i, -0.5);
        add_use(c, fjet(c, pa, i), rm, -s / 8.0, 1);
        add_use(c, fjet(c, pb, i), rm, s / 8.0, 1);
        add_lin(c, rs, c->xcol[pb] + i, 1.0); /* x_k+1 - x_k - tf h/6 (f_k + 4 f_m + f_k+1) */
        add_lin(c, rs, c->xcol[pa] + i, -1.0);
        add_use(c, fjet(c, pa, i), rs, -s / 6.0, 1);
        add_use(c, fjet(c, pm, i), rs, -4.0 * s / 6.0, 1);
        add_use(c, fjet(c, pb, i), rs, -s / 6.0, 1);
    }
}

/* Quadrature weight of point p in tau: trapezoid h/2 per adjacent interval,
 * Simpson h/6 at nodes and 4h/6 at the midpoint. */
static double quad_weight(const hgv_colloc *c, int p)
{
    int hs = is_hs(c->method), k = hs ? p / 2 : p;
    if (hs && p % 2) return 4.0 * (c->mesh[k + 1] - c->mesh[k]) / 6.0;
    double d = hs ? 6.0 : 2.0, w = 0.0;
    if (k > 0) w += (c->mesh[k] - c->mesh[k - 1]) / d;
    if (k < c->N) w += (c->mesh[k + 1] - c->mesh[k]) / d;
    return w;
}

static void set_terms(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    for (int k = 0; k < c->N; k++) {
        if (is_hs(c->method))
            hs_defects(c, k);
        else
            trapezoid_defects(c, k);
    }
    for (int p = 0; p < c->P; p++) {
        for (int j = 0; j < o->npath; j++) /* path / path_scale */
            add_use(c, fjet(c, p, o->nx + j), c->ndef + p * o->npath + j, 1.0 / o->path_scale[j], 0);
        if (o->has_lagrange) /* tf w_p L_p / obj_scale */
            add_use(c, fjet(c, p, o->nx + o->npath), -1,
                    o->t_scale * quad_weight(c, p) / o->obj_scale, 1);
    }
    if (c->ngroup == c->P) return;
    int e0 = c->group[c->P].jet0;
    if (o->mayer) add_use(c, e0++, -1, 1.0 / o->obj_scale, 0); /* phi / obj_scale */
    for (int j = 0; j < o->nend; j++)
        add_use(c, e0 + j, c->ndef + c->P * o->npath + j, 1.0 / o->end_scale[j], 0);
}

/* ---- sparsity ------------------------------------------------------------- */

static int cmp_key(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* Sort and deduplicate keys; returns the count kept. */
static int unique_keys(long long *key, int nkey)
{
    qsort(key, (size_t)nkey, sizeof *key, cmp_key);
    int m = 0;
    for (int i = 0; i < nkey; i++)
        if (m == 0 || key[i] != key[m - 1]) key[m++] = key[i];
    return m;
}

static int find_slot(const long long *key, int nkey, long long k)
{
    const long long *f = bsearch(&k, key, (size_t)nkey, sizeof k, cmp_key);
    return (int)(f - key);
}

static int jet_group(const hgv_colloc *c, int jet)
{
    int per = per_point_jets(&c->ocp);
    return jet < c->P * per ? jet / per : c->P;
}

/* Jacobian keys row * n + col of one use into key (if not NULL); returns
 * their count. */
static int use_jac_entries(const hgv_colloc *c, const hgv_cuse *u, long long *key)
{
    const hgv_cgroup *g = &c->group[jet_group(c, u->jet)];
    int cnt = 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        for (int t = 0; t < v->nterm; t++, cnt++)
            if (key) key[cnt] = (long long)u->row * c->n + v->col[t];
    }
    if (u->beta) {
        if (key) key[cnt] = (long long)u->row * c->n + c->tfcol;
        cnt++;
    }
    return cnt;
}

/* Ops of one use: d/dz_col (coef z_tf^beta J) = coef z_tf^beta w dJ/dv for
 * each term of each jet variable v, plus coef J on z_tf for a beta use.
 * Constraint rows go to the Jacobian (slot looked up in key), the
 * objective (row -1) to the dense gradient (slot = column). */
static void use_ops(hgv_colloc *c, const hgv_cuse *u, const long long *key)
{
    const hgv_cgroup *g = &c->group[jet_group(c, u->jet)];
    int jac = u->row >= 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        for (int t = 0; t < v->nterm; t++) {
            long long k = (long long)u->row * c->n + v->col[t];
            hgv_cjop op = {jac ? find_slot(key, c->nnz_jac, k) : v->col[t], u->jet, i,
                           u->coef * v->w[t], u->beta};
            if (jac) c->jop[c->njop++] = op;
            else c->gop[c->ngop++] = op;
        }
    }
    if (!u->beta) return;
    long long k = (long long)u->row * c->n + c->tfcol;
    hgv_cjop op = {jac ? find_slot(key, c->nnz_jac, k) : c->tfcol, u->jet, -1, u->coef, 0};
    if (jac) c->jop[c->njop++] = op;
    else c->gop[c->ngop++] = op;
}

/* Sorted unique Jacobian keys row * n + col of the linear terms and the
 * constraint uses; *nkey gets their count. */
static long long *jacobian_keys(hgv_colloc *c, int *nkey, int *nj, int *ng)
{
    *nj = *ng = 0;
    for (int k = 0; k < c->nuse; k++) {
        int e = use_jac_entries(c, &c->use[k], NULL);
        if (c->use[k].row >= 0) *nj += e;
        else *ng += e;
    }
    long long *key = hgv_malloc(sizeof *key * (size_t)(c->nlin + *nj + 1));
    if (!key) return NULL;
    int q = 0;
    for (int k = 0; k < c->nlin; k++) key[q++] = (long long)c->lin[k].row * c->n + c->lin[k].col;
    for (int k = 0; k < c->nuse; k++)
        if (c->use[k].row >= 0) q += use_jac_entries(c, &c->use[k], key + q);
    *nkey = unique_keys(key, q);
    return key;
}

/* Jacobian pattern and ops; gradient ops (uses of row -1). */
static hgv_status build_jacobian(hgv_colloc *c)
{
    int nj, ng;
    long long *key = jacobian_keys(c, &c->nnz_jac, &nj, &ng);
    c->jop = hgv_malloc(sizeof *c->jop * (size_t)(nj + 1));
    c->gop = hgv_malloc(sizeof *c->gop * (size_t)(ng + 1));
    c->ljop = hgv_malloc(sizeof *c->ljop * (size_t)(c->nlin + 1));
    c->jrow = hgv_malloc(sizeof(int) * (size_t)(c->nnz_jac + 1));
    c->jcol = hgv_malloc(sizeof(int) * (size_t)(c->nnz_jac + 1));
    if (!key || !c->jop || !c->gop || !c->ljop || !c->jrow || !c->jcol) {
        hgv_free(key);
        return HGV_ERR_NOMEM;
    }
    for (int k = 0; k < c->nlin; k++) {
        long long kk = (long long)c->lin[k].row * c->n + c->lin[k].col;
        hgv_chop op = {find_slot(key, c->nnz_jac, kk), 0, c->lin[k].c};
        c->ljop[c->nljop++] = op;
    }
    for (int k = 0; k < c->nuse; k++) use_ops(c, &c->use[k], key);
    for (int k = 0; k < c->nnz_jac; k++) {
        c->jrow[k] = (int)(key[k] / c->n);
        c->jcol[k] = (int)(key[k] % c->n);
    }
    hgv_free(key);
    return HGV_OK;
}

static long long lower_key(int n, int a, int b)
{
    return a >= b ? (long long)a * n + b : (long long)b * n + a;
}

/* Entries of group g's local Hessian in the global lower triangle: the
 * chain rule through z_var = sum w z[col] gives, for every ordered pair of
 * terms with col_a >= col_b, H[col_a][col_b] += w_a w_b H_loc[i][j] (the
 * full local matrix is visited so that every ordered pair appears once). */
static int group_hess_entries(const hgv_colloc *c, const hgv_cgroup *g, long long *key,
                              hgv_chop *op)
{
    int cnt = 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *vi = &c->cvar[g->var0 + i];
        for (int j = 0; j < g->nvar; j++) {
            const hgv_cvar *vj = &c->cvar[g->var0 + j];
            for (int a = 0; a < vi->nterm; a++)
                for (int b = 0; b < vj->nterm; b++) {
                    if (vi->col[a] < vj->col[b]) continue;
                    if (key) key[cnt] = lower_key(c->n, vi->col[a], vj->col[b]);
                    if (op) {
                        op[cnt].k = i >= j ? HGV_JET_IDX(i, j) : HGV_JET_IDX(j, i);
                        op[cnt].w = vi->w[a] * vj->w[b];
                    }
                    cnt++;
                }
        }
    }
    return cnt;
}

/* Cross terms (tf, col) of a point group: d2/dz_tf dz (beta z_tf J) = beta dJ/dz. */
static int group_cross_entries(const hgv_colloc *c, const hgv_cgroup *g, long long *key,
                               hgv_chop *op)
{
    int cnt = 0;
    if (g->point < 0) return 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        for (int a = 0; a < v->nterm; a++, cnt++) {
            if (key) key[cnt] = lower_key(c->n, c->tfcol, v->col[a]);
            if (op) {
                op[cnt].k = i;
                op[cnt].w = v->w[a];
            }
        }
    }
    return cnt;
}

/* Keys of every Hessian op (group blocks, then cross terms, then (tf, tf)),
 * filling the ops' k and w; returns the key count. */
static int hessian_keys(hgv_colloc *c, long long *key)
{
    int q = 0;
    for (int g = 0; g < c->ngroup; g++) {
        hgv_cgroup *gr = &c->group[g];
        gr->hop0 = q;
        gr->nhop = group_hess_entries(c, gr, key + q, c->hop + q);
        q += gr->nhop;
    }
    for (int g = 0; g < c->ngroup; g++) {
        hgv_cgroup *gr = &c->group[g];
        gr->cop0 = q - c->nhop;
        gr->ncop = group_cross_entries(c, gr, key + q, c->cop + gr->cop0);
        q += gr->ncop;
    }
    key[q++] = lower_key(c->n, c->tfcol, c->tfcol); /* always present */
    return q;
}

static hgv_status build_hessian(hgv_colloc *c)
{
    c->nhop = c->ncop = 0;
    for (int g = 0; g < c->ngroup; g++) {
        c->nhop += group_hess_entries(c, &c->group[g], NULL, NULL);
        c->ncop += group_cross_entries(c, &c->group[g], NULL, NULL);
    }
    int nkey = c->nhop + c->ncop + 1;
    long long *key = hgv_malloc(sizeof *key * (size_t)nkey), *sorted = hgv_malloc(sizeof *key * (size_t)nkey);
    c->hop = hgv_malloc(sizeof *c->hop * (size_t)(c->nhop + 1));
    c->cop = hgv_malloc(sizeof *c->cop * (size_t)(c->ncop + 1));
    c->hrow = hgv_malloc(sizeof(int) * (size_t)nkey);
    c->hcol = hgv_malloc(sizeof(int) * (size_t)nkey);
    hgv_status s = key && sorted && c->hop && c->cop && c->hrow && c->hcol ? HGV_OK : HGV_ERR_NOMEM;
    if (!s) {
        hessian_keys(c, key);
        memcpy(sorted, key, sizeof *key * (size_t)nkey);
        c->nnz_hess = unique_keys(sorted, nkey);
        for (int k = 0; k < c->nhop; k++) c->hop[k].slot = find_slot(sorted, c->nnz_hess, key[k]);
        for (int k = 0; k < c->ncop; k++)
            c->cop[k].slot = find_slot(sorted, c->nnz_hess, key[c->nhop + k]);
        for (int k = 0; k < c->nnz_hess; k++) {
            c->hrow[k] = (int)(sorted[k] / c->n);
            c->hcol[k] = (int)(sorted[k] % c->n);
        }
    }
    hgv_free(key);
    hgv_free(sorted);
    return s;
}

/* ---- bounds and default guess ----------------------------------------------- */

static void set_bounds(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    for (int p = 0; p < c->P; p++) {
        for (int i = 0; i < o->nx; i++) {
            double lo = o->x_lo[i], hi = o->x_hi[i];
            if (p == 0) lo = fmax(lo, o->x0_lo[i]), hi = fmin(hi, o->x0_hi[i]);
            if (p == c->P - 1) lo = fmax(lo, o->xf_lo[i]), hi = fmin(hi, o->xf_hi[i]);
            c->z_lo[c->xcol[p] + i] = to_nlp(lo, o->x_scale[i]);
            c->z_hi[c->xcol[p] + i] = to_nlp(hi, o->x_scale[i]);
        }
        for (int j = 0; j < o->nu && c->ucol[p] >= 0; j++) {
            c->z_lo[c->ucol[p] + j] = to_nlp(o->u_lo[j], o->u_scale[j]);
            c->z_hi[c->ucol[p] + j] = to_nlp(o->u_hi[j], o->u_scale[j]);
        }
    }
    c->z_lo[c->tfcol] = to_nlp(o->tf_lo, o->t_scale);
    c->z_hi[c->tfcol] = to_nlp(o->tf_hi, o->t_scale);
    for (int r = 0; r < c->ndef; r++) c->g_lo[r] = c->g_hi[r] = 0.0;
    for (int p = 0; p < c->P; p++)
        for (int j = 0; j < o->npath; j++) {
            int r = c->ndef + p * o->npath + j;
            c->g_lo[r] = to_nlp(o->path_lo[j], o->path_scale[j]);
            c->g_hi[r] = to_nlp(o->path_hi[j], o->path_scale[j]);
        }
    for (int j = 0; j < o->nend; j++) {
        int r = c->ndef + c->P * o->npath + j;
        c->g_lo[r] = to_nlp(o->end_lo[j], o->end_scale[j]);
        c->g_hi[r] = to_nlp(o->end_hi[j], o->end_scale[j]);
    }
}

/* Middle of [lo, hi], or its finite end, or 0. */
static double mid(double lo, double hi)
{
    if (isfinite(lo) && isfinite(hi)) return 0.5 * (lo + hi);
    if (isfinite(lo)) return lo;
    if (isfinite(hi)) return hi;
    return 0.0;
}

static void default_guess(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    double x0[HGV_JET_MAX], xf[HGV_JET_MAX], u[HGV_JET_MAX];
    for (int i = 0; i < o->nx; i++) {
        x0[i] = mid(fmax(o->x0_lo[i], o->x_lo[i]), fmin(o->x0_hi[i], o->x_hi[i]));
        xf[i] = mid(fmax(o->xf_lo[i], o->x_lo[i]), fmin(o->xf_hi[i], o->x_hi[i]));
    }
    for (int j = 0; j < o->nu; j++) u[j] = mid(o->u_lo[j], o->u_hi[j]);
    double tf = isfinite(o->tf_hi) ? 0.5 * (o->tf_lo + o->tf_hi) : fmax(2.0 * o->tf_lo, 1.0);
    hgv_colloc_guess_straight_line(c, tf, x0, xf, u, NULL);
}

/* ---- create / free ---------------------------------------------------------- */

static hgv_status allocate(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    int N = c->N, P = c->P, nx = o->nx, hs = is_hs(c->method);
    int maxvar = P * (nx + o->nu) + 1;
    int nlin = (hs ? 5 : 2) * N * nx;
    int nuse = (hs ? 5 : 2) * N * nx + P * (o->npath + 1) + 1 + o->nend;
    c->ngroup = P + ((o->mayer || o->nend > 0) ? 1 : 0);
    c->ndef = (hs ? 2 : 1) * N * nx;
    c->m = c->ndef + P * o->npath + o->nend;
    int njet = P * per_point_jets(o) + 1 + o->nend;
    c->mesh = hgv_malloc(sizeof(double) * (size_t)(N + 1));
    c->tau = hgv_malloc(sizeof(double) * (size_t)P);
    c->is_node = hgv_malloc(sizeof(int) * (size_t)P);
    c->interval = hgv_malloc(sizeof(int) * (size_t)P);
    c->xcol = hgv_malloc(sizeof(int) * (size_t)P);
    c->ucol = hgv_malloc(sizeof(int) * (size_t)P);
    c->group = hgv_calloc((size_t)c->ngroup, sizeof *c->group);
    c->cvar = hgv_calloc((size_t)(P * (nx + o->nu) + nx + 1), sizeof *c->cvar);
    c->jet = hgv_calloc((size_t)njet, sizeof *c->jet);
    c->alpha = hgv_calloc((size_t)njet, sizeof(double));
    c->beta = hgv_calloc((size_t)njet, sizeof(double));
    c->lin = hgv_malloc(sizeof *c->lin * (size_t)nlin);
    c->use = hgv_malloc(sizeof *c->use * (size_t)nuse);
    c->z_lo = hgv_malloc(sizeof(double) * (size_t)maxvar);
    c->z_hi = hgv_malloc(sizeof(double) * (size_t)maxvar);
    c->z0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zcache = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zl0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zu0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->g_lo = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    c->g_hi = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    c->lam0 = hgv_calloc((size_t)(c->m + 1), sizeof(double));
    int ok = c->mesh && c->tau && c->is_node && c->interval && c->xcol && c->ucol && c->group &&
             c->cvar && c->jet && c->alpha && c->beta && c->lin && c->use && c->z_lo && c->z_hi &&
             c->z0 && c->zcache && c->zl0 && c->zu0 && c->g_lo && c->g_hi && c->lam0;
    return ok ? HGV_OK : HGV_ERR_NOMEM;
}

hgv_status hgv_colloc_create(const hgv_ocp *ocp, hgv_method method, int intervals,
                             const double *mesh, hgv_colloc **out, hgv_error *err)
{
    static const char *f = "hgv_colloc_create";
    if (!out) return hgv_error_set(err, HGV_ERR_INPUT, f, "out is NULL");
    *out = NULL;
    hgv_status s = hgv_ocp_check(ocp, err);
    if (s) return s;
    if (method != HGV_METHOD_TRAPEZOIDAL && method != HGV_METHOD_HERMITE_SIMPSON &&
        method != HGV_METHOD_HERMITE_SIMPSON_MEAN)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "unknown transcription method %d", (int)method);
    if (intervals < 1 || intervals > 1000000)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "intervals = %d: need 1 .. 1000000", intervals);
    hgv_colloc *c = hgv_calloc(1, sizeof *c);
    if (!c) return hgv_error_set(err, HGV_ERR_NOMEM, f, "cannot allocate the transcription");
    c->ocp = *ocp;
    c->method = method;
    c->N = intervals;
    c->P = is_hs(method) ? 2 * intervals + 1 : intervals + 1;
    s = allocate(c);
    if (!s) s = set_mesh(c, mesh, err);
    if (!s) {
        set_layout(c);
        set_groups(c);
        set_terms(c);
        set_bounds(c);
        s = build_jacobian(c);
    }
    if (!s) s = build_hessian(c);
    if (s) {
        if (s == HGV_ERR_NOMEM) hgv_error_set(err, s, f, "cannot allocate the transcription");
        hgv_colloc_free(&c);
        return s;
    }
    default_guess(c);
    *out = c;
    return HGV_OK;
}

void hgv_colloc_free(hgv_colloc **cp)
{
    if (!cp || !*cp) return;
    hgv_colloc *c = *cp;
    void *arrays[] = {c->mesh, c->tau, c->is_node, c->interval, c->xcol, c->ucol, c->group,
                      c->cvar, c->jet, c->alpha, c->beta, c->use, c->lin, c->jrow, c->jcol,
                      c->jop, c->ljop, c->gop, c->hrow, c->hcol, c->hop, c->cop, c->z_lo,
                      c->z_hi, c->g_lo, c->g_hi, c->z0, c->lam0, c->zl0, c->zu0, c->zcache};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) hgv_free(arrays[i]);
    hgv_free(c);
    *cp = NULL;
}

void hgv_colloc_get_sizes(const hgv_colloc *c, hgv_colloc_sizes *s)
{
    s->method = c->method;
    s->intervals = c->N;
    s->npoints = c->P;
    s->nvars = c->n;
    s->ncons = c->m;
    s->nnz_jac = c->nnz_jac;
    s->nnz_hess = c->nnz_hess;
}

void hgv_colloc_get_tau(const hgv_colloc *c, double *tau)
{
    memcpy(tau, c->tau, sizeof(double) * (size_t)c->P);
}

void hgv_colloc_set_progress(hgv_colloc *c, hgv_colloc_progress_fn fn, void *ctx)
{
    c->progress = fn;
    c->progress_ctx = ctx;
}

/* ---- evaluation ------------------------------------------------------------- */

/* Give an output jet exactly n variables (a constant gets zero derivatives)
 * and check that it is finite. 0 = fine. */
static int normalise(hgv_jet *j, int n)
{
    if (!isfinite(j->v)) return 1;
    if (n == 0) return 0;
    if (j->n == 0) {
        memset(j->g, 0, sizeof(double) * (size_t)n);
        memset(j->h, 0, sizeof(double) * (size_t)hsize(n));
    } else if (j->n != n) {
        return 1;
    }
    j->n = n;
    for (int i = 0; i < n; i++)
        if (!isfinite(j->g[i])) return 1;
    for (int k = 0; k < hsize(n); k++)
        if (!isfinite(j->h[k])) return 1;
    return 0;
}

int hgv_colloc_eval_group(hgv_colloc *c, const hgv_cgroup *g, const double *z, int level)
{
    const hgv_ocp *o = &c->ocp;
    hgv_jet in[HGV_JET_MAX];
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        double zv = v->w[0] * z[v->col[0]] + (v->nterm > 1 ? v->w[1] * z[v->col[1]] : 0.0);
        in[i] = level > 1 ? hgv_jet_var_scaled(zv, v->scale, i, g->nvar)
                          : hgv_jet_const(v->scale * zv);
    }
    hgv_jet *out = c->jet + g->jet0;
    int rc = 0;
    if (g->point >= 0) {
        rc = o->dynamics(o->ctx, in, in + o->nx, out, o->npath ? out + o->nx : NULL,
                         o->has_lagrange ? out + o->nx + o->npath : NULL);
    } else {
        if (o->mayer) rc = o->mayer(o->ctx, in, in[o->nx], out);
        if (!rc && o->nend) rc = o->endpoint(o->ctx, in, in[o->nx], out + (o->mayer ? 1 : 0));
    }
    for (int j = 0; j < g->njet && !rc; j++) rc = normalise(&out[j], level > 1 ? g->nvar : 0);
    return rc;
}

hgv_status hgv_colloc_eval_jets(hgv_colloc *c, const double *z, int level)
{
    size_t bytes = sizeof(double) * (size_t)c->n;
    if (c->cache_level >= level && memcmp(z, c->zcache, bytes) == 0) return HGV_OK;
    c->cache_level = 0;
    for (int g = 0; g < c->ngroup; g++)
        if (hgv_colloc_eval_group(c, &c->group[g], z, level)) return HGV_ERR_EVAL;
    memcpy(c->zcache, z, bytes);
    c->cache_level = level;
    return HGV_OK;
}

/* coef (z_tf)^beta J.v */
static double use_value(const hgv_colloc *c, const hgv_cuse *u, double ztf)
{
    return u->coef * (u->beta ? ztf : 1.0) * c->jet[u->jet].v;
}

hgv_status hgv_colloc_eval_objective(hgv_colloc *c, const double *z, double *f)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 1);
    if (s) return s;
    double F = 0.0;
    for (int k = 0; k < c->nuse; k++)
        if (c->use[k].row < 0) F += use_value(c, &c->use[k], z[c->tfcol]);
    *f = F;
    return HGV_OK;
}

hgv_status hgv_colloc_eval_constraints(hgv_colloc *c, const double *z, double *g)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 1);
    if (s) return s;
    memset(g, 0, sizeof(double) * (size_t)c->m);
    for (int k = 0; k < c->nlin; k++) g[c->lin[k].row] += c->lin[k].c * z[c->lin[k].col];
    for (int k = 0; k < c->nuse; k++)
        if (c->use[k].row >= 0) g[c->use[k].row] += use_value(c, &c->use[k], z[c->tfcol]);
    return HGV_OK;
}

/* values[slot] += c (z_tf)^beta (J.v or J.g[comp]) for each op. */
static void apply_jops(const hgv_colloc *c, const hgv_cjop *op, int nop, double ztf, double *values)
{
    for (int k = 0; k < nop; k++) {
        const hgv_jet *j = &c->jet[op[k].jet];
        double d = op[k].comp < 0 ? j->v : j->g[op[k].comp];
        values[op[k].slot] += op[k].c * (op[k].beta ? ztf : 1.0) * d;
    }
}

hgv_status hgv_colloc_eval_gradient(hgv_colloc *c, const double *z, double *grad)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 2);
    if (s) return s;
    memset(grad, 0, sizeof(double) * (size_t)c->n);
    apply_jops(c, c->gop, c->ngop, z[c->tfcol], grad);
    return HGV_OK;
}

hgv_status hgv_colloc_eval_jacobian(hgv_colloc *c, const double *z, double *values)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 2);
    if (s) return s;
    memset(values, 0, sizeof(double) * (size_t)c->nnz_jac);
    for (int k = 0; k < c->nljop; k++) values[c->ljop[k].slot] += c->ljop[k].w;
    apply_jops(c, c->jop, c->njop, z[c->tfcol], values);
    return HGV_OK;
}

/* Local Hessian sum_j (alpha_j + beta_j z_tf) H(J_j) and cross gradient
 * sum_j beta_j g(J_j) of one group, scattered into values. */
static void group_hessian(const hgv_colloc *c, const hgv_cgroup *g, double ztf, double *values)
{
    double H[HGV_JET_HSIZE] = {0}, G[HGV_JET_MAX] = {0};
    int nh = hsize(g->nvar), any = 0;
    for (int q = g->jet0; q < g->jet0 + g->njet; q++) {
        double a = c->alpha[q] + c->beta[q] * ztf, b = c->beta[q];
        if (a == 0.0 && b == 0.0) continue;
        any = 1;
        const hgv_jet *j = &c->jet[q];
        for (int k = 0; k < nh; k++) H[k] += a * j->h[k];
        for (int i = 0; i < g->nvar; i++) G[i] += b * j->g[i];
    }
    if (!any) return;
    for (int k = g->hop0; k < g->hop0 + g->nhop; k++) values[c->hop[k].slot] += c->hop[k].w * H[c->hop[k].k];
    for (int k = g->cop0; k < g->cop0 + g->ncop; k++) values[c->cop[k].slot] += c->cop[k].w * G[c->cop[k].k];
}

hgv_status hgv_colloc_eval_hessian(hgv_colloc *c, const double *z, double obj_factor,
                                   const double *lambda, double *values)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 2);
    if (s) return s;
    memset(c->alpha, 0, sizeof(double) * (size_t)c->njet);
    memset(c->beta, 0, sizeof(double) * (size_t)c->njet);
    for (int k = 0; k < c->nuse; k++) { /* multiplier of each jet in the Lagrangian */
        const hgv_cuse *u = &c->use[k];
        double m = (u->row < 0 ? obj_factor : lambda[u->row]) * u->coef;
        if (u->beta) c->beta[u->jet] += m;
        else c->alpha[u->jet] += m;
    }
    memset(values, 0, sizeof(double) * (size_t)c->nnz_hess);
    for (int g = 0; g < c->ngroup; g++) group_hessian(c, &c->group[g], z[c->tfcol], values);
    return HGV_OK;
}

void hgv_colloc_jacobian_structure(const hgv_colloc *c, int *rows, int *cols)
{
    memcpy(rows, c->jrow, sizeof(int) * (size_t)c->nnz_jac);
    memcpy(cols, c->jcol, sizeof(int) * (size_t)c->nnz_jac);
}

void hgv_colloc_hessian_structure(const hgv_colloc *c, int *rows, int *cols)
{
    memcpy(rows, c->hrow, sizeof(int) * (size_t)c->nnz_hess);
    memcpy(cols, c->hcol, sizeof(int) * (size_t)c->nnz_hess);
}

void hgv_colloc_get_bounds(const hgv_colloc *c, double *z_lo, double *z_hi, double *g_lo,
                           double *g_hi)
{
    if (z_lo) memcpy(z_lo, c->z_lo, sizeof(double) * (size_t)c->n);
    if (z_hi) memcpy(z_hi, c->z_hi, sizeof(double) * (size_t)c->n);
    if (g_lo) memcpy(g_lo, c->g_lo, sizeof(double) * (size_t)c->m);
    if (g_hi) memcpy(g_hi, c->g_hi, sizeof(double) * (size_t)c->m);
}

void hgv_colloc_get_guess(const hgv_colloc *c, double *z)
{
    memcpy(z, c->z0, sizeof(double) * (size_t)c->n);
}
