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
 *   Radau degree d  sum_q D_rq x_q - tf h/2 f_r                      = 0
 *   (r = 0 .. d-1 the segment's Radau points, q = 0 .. d its points and
 *   its end; D the differentiation matrix of their Lagrange basis)
 * The Lagrange integral uses the matching quadrature (trapezoid, Simpson,
 * Radau). A Radau phase's last point is not collocated: its control is the
 * point before's (the same NLP variables), for its path constraints and
 * end-point functions.
 */
#include "base/alloc.h"
#include "core/colloc_impl.h"
#include "core/radau.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int hsize(int n) { return n * (n + 1) / 2; }
static double to_nlp(double v, double s)
{
    if (v <= -HGV_NLP_INF || v == -INFINITY) return -HGV_NLP_INF;
    if (v >= HGV_NLP_INF || v == INFINITY) return HGV_NLP_INF;
    return v / s;
}

/* ---- mesh and layout ----------------------------------------------------- */

static hgv_status set_mesh(hgv_colloc *c, int k, const double *mesh, hgv_error *err)
{
    const hgv_cphase *ph = &c->ph[k];
    double *m = c->mesh + ph->m0;
    for (int j = 0; j <= ph->N; j++) m[j] = mesh ? mesh[j] : (double)j / ph->N;
    m[ph->N] = 1.0;
    if (mesh && (mesh[0] != 0.0 || mesh[ph->N] != 1.0))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create",
                             "the mesh must run from tau = 0 to tau = 1 (got %g .. %g)", mesh[0],
                             mesh[ph->N]);
    for (int j = 0; j < ph->N; j++)
        if (!(m[j + 1] > m[j]))
            return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create",
                                 "mesh breakpoints %d and %d (%g, %g) are not increasing", j,
                                 j + 1, m[j], m[j + 1]);
    return HGV_OK;
}

/* Points in time order, each with its states then (unless it is an HS-mean
 * midpoint) its controls, a phase boundary once; the durations last. */
static void set_layout(hgv_colloc *c)
{
    int col = 0;
    for (int k = 0; k < c->K; k++) {
        const hgv_cphase *ph = &c->ph[k];
        const double *mesh = c->mesh + ph->m0;
        for (int i = 0, j = 0; i < ph->P; i++) {
            int p = ph->p0 + i;
            if (j + 1 < ph->N && p == c->kp[ph->k0 + j + 1]) j++;
            int r = p - c->kp[ph->k0 + j];
            if (i == ph->P - 1) r = 0; /* the phase's end node (the last interval's end) */
            c->owner[p] = k;
            c->is_node[p] = r == 0;
            c->interval[p] = ph->k0 + j;
            c->tau[p] = i == ph->P - 1 ? mesh[ph->N] : mesh[j];
            if (r > 0) /* an HS midpoint, or a Radau point inside segment j */
                c->tau[p] += (c->deg ? 0.5 * (c->rule[c->kdeg[ph->k0 + j]].s[r] + 1.0) : 0.5) * (mesh[j + 1] - mesh[j]);
            if (i == 0 && k > 0) continue; /* the boundary: laid out by the phase before */
            c->xcol[p] = col;
            col += c->ocp.nx;
            c->ucol[p] = -1;
            if (c->deg && k == c->K - 1 && i == ph->P - 1) {
                c->ucol[p] = c->ucol[p - 1]; /* the Radau end: the last collocation point's control */
            } else if (c->is_node[p] || c->method != HGV_METHOD_HERMITE_SIMPSON_MEAN) {
                c->ucol[p] = col;
                col += c->ocp.nu;
            }
        }
    }
    for (int k = 0; k < c->K; k++) c->ph[k].dcol = col + k;
    c->tfcol = col;
    c->n = col + c->K;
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

/* The end group of phase k: Mayer term on the last phase only, then its end-point functions. */
static int end_jets(const hgv_colloc *c, int k)
{
    const hgv_ocp *o = &c->pocp[k];
    return (k == c->K - 1 && o->mayer ? 1 : 0) + o->nend;
}

static void set_groups(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    int per = per_point_jets(o), nv = 0, g = 0;
    c->njet = 0;
    for (int k = 0; k < c->K; k++) {
        hgv_cphase *ph = &c->ph[k];
        ph->g0 = g;
        for (int i = 0; i < ph->P; i++, g++) {
            hgv_cgroup gr = {o->nx + o->nu, nv, c->njet, per, ph->p0 + i, 0, 0, 0, 0, k, ph->dcol, 0};
            point_vars(c, ph->p0 + i, c->cvar + nv);
            c->group[g] = gr;
            nv += gr.nvar;
            c->njet += per;
        }
        ph->endg = -1;
        if (end_jets(c, k) == 0) continue;
        /* end point: x(T_k), T_k = d_1 + ... + d_k (one phase: tf) */
        hgv_cgroup gr = {o->nx + 1, nv, c->njet, end_jets(c, k), -1, 0, 0, 0, 0, k, ph->dcol,
                         k == c->K - 1 && c->pocp[k].mayer};
        int last = ph->p0 + ph->P - 1;
        for (int i = 0; i < o->nx; i++) c->cvar[nv + i] = cvar1(c->xcol[last] + i, o->x_scale[i]);
        hgv_cvar *tv = &c->cvar[nv + o->nx];
        *tv = cvar1(c->ph[0].dcol, c->pocp[k].t_scale);
        for (int j = 0; j <= k; j++) {
            tv->col[j] = c->ph[j].dcol;
            tv->w[j] = c->pocp[j].t_scale / c->pocp[k].t_scale;
        }
        tv->nterm = k + 1;
        ph->endg = g;
        c->group[g++] = gr;
        c->njet += gr.njet;
        nv += gr.nvar;
    }
    c->ncvar = nv;
    for (int q = 0; q < c->ngroup; q++)
        for (int j = 0; j < c->group[q].njet; j++) c->jgroup[c->group[q].jet0 + j] = q;
}

/* ---- constraint and objective terms ------------------------------------- */

static void add_lin(hgv_colloc *c, int row, int col, double v)
{
    hgv_clin l = {row, col, v};
    c->lin[c->nlin++] = l;
}

static void add_use(hgv_colloc *c, int jet, int row, double coef, int beta)
{
    hgv_cuse u = {jet, row, coef, beta, c->group[c->jgroup[jet]].tcol};
    c->use[c->nuse++] = u;
}

/* Jet i of the group of local point i0 of phase ph. */
static int fjet(const hgv_colloc *c, const hgv_cphase *ph, int i0, int i) { return c->group[ph->g0 + i0].jet0 + i; }

/* x_k+1 - x_k - tf h/2 (f_k + f_k+1), divided by x_scale. */
static void trapezoid_defects(hgv_colloc *c, const hgv_cphase *ph, int k)
{
    const hgv_ocp *o = &c->pocp[ph - c->ph];
    const double *mesh = c->mesh + ph->m0;
    double h = mesh[k + 1] - mesh[k];
    for (int i = 0; i < o->nx; i++) {
        int r = ph->row0 + k * o->nx + i;
        double a = -o->t_scale * h / (2.0 * o->x_scale[i]);
        add_lin(c, r, c->xcol[ph->p0 + k] + i, -1.0);
        add_lin(c, r, c->xcol[ph->p0 + k + 1] + i, 1.0);
        add_use(c, fjet(c, ph, k, i), r, a, 1);
        add_use(c, fjet(c, ph, k + 1, i), r, a, 1);
    }
}

/* Separated Hermite-Simpson: interpolation and Simpson defects. */
static void hs_defects(hgv_colloc *c, const hgv_cphase *ph, int k)
{
    const hgv_ocp *o = &c->pocp[ph - c->ph];
    const double *mesh = c->mesh + ph->m0;
    double h = mesh[k + 1] - mesh[k];
    int pa = 2 * k, pm = 2 * k + 1, pb = 2 * k + 2;
    const int *xc = c->xcol + ph->p0;
    for (int i = 0; i < o->nx; i++) {
        int rm = ph->row0 + 2 * k * o->nx + i, rs = ph->row0 + (2 * k + 1) * o->nx + i;
        double s = o->t_scale * h / o->x_scale[i];
        add_lin(c, rm, xc[pm] + i, 1.0); /* x_m - (x_k + x_k+1)/2 - tf h/8 (f_k - f_k+1) */
        add_lin(c, rm, xc[pa] + i, -0.5);
        add_lin(c, rm, xc[pb] + i, -0.5);
        add_use(c, fjet(c, ph, pa, i), rm, -s / 8.0, 1);
        add_use(c, fjet(c, ph, pb, i), rm, s / 8.0, 1);
        add_lin(c, rs, xc[pb] + i, 1.0); /* x_k+1 - x_k - tf h/6 (f_k + 4 f_m + f_k+1) */
        add_lin(c, rs, xc[pa] + i, -1.0);
        add_use(c, fjet(c, ph, pa, i), rs, -s / 6.0, 1);
        add_use(c, fjet(c, ph, pm, i), rs, -4.0 * s / 6.0, 1);
        add_use(c, fjet(c, ph, pb, i), rs, -s / 6.0, 1);
    }
}

/* sum_q D_rq x_q - tf h/2 f_r for the d Radau points r of segment k, divided by x_scale. */
static void radau_defects(hgv_colloc *c, const hgv_cphase *ph, int k)
{
    const hgv_ocp *o = &c->pocp[ph - c->ph];
    const double *mesh = c->mesh + ph->m0;
    int d = c->kdeg[ph->k0 + k], p0 = c->kp[ph->k0 + k] - ph->p0;
    const double *D = c->rule[d].D;
    double h = mesh[k + 1] - mesh[k];
    for (int r = 0; r < d; r++)
        for (int i = 0; i < o->nx; i++) {
            int row = ph->row0 + (p0 + r) * o->nx + i;
            for (int q = 0; q <= d; q++) add_lin(c, row, c->xcol[ph->p0 + p0 + q] + i, D[r * (d + 1) + q]);
            add_use(c, fjet(c, ph, p0 + r, i), row, -o->t_scale * h / (2.0 * o->x_scale[i]), 1);
        }
}

/* Quadrature weight of local point p of phase ph in its tau: trapezoid h/2
 * per adjacent interval, Simpson h/6 at nodes and 4h/6 at the midpoint,
 * Radau h/2 w_r (none at a phase's end). */
static double quad_weight(const hgv_colloc *c, const hgv_cphase *ph, int p)
{
    const double *mesh = c->mesh + ph->m0;
    if (c->deg) {
        if (p == ph->P - 1) return 0.0; /* the phase's end */
        int g = c->interval[ph->p0 + p], k = g - ph->k0;
        return 0.5 * (mesh[k + 1] - mesh[k]) * c->rule[c->kdeg[g]].w[ph->p0 + p - c->kp[g]];
    }
    int hs = c->np == 2, k = hs ? p / 2 : p;
    if (hs && p % 2) return 4.0 * (mesh[k + 1] - mesh[k]) / 6.0;
    double d = hs ? 6.0 : 2.0, w = 0.0;
    if (k > 0) w += (mesh[k] - mesh[k - 1]) / d;
    if (k < ph->N) w += (mesh[k + 1] - mesh[k]) / d;
    return w;
}

static void set_terms(hgv_colloc *c)
{
    for (int q = 0; q < c->K; q++) {
        const hgv_cphase *ph = &c->ph[q];
        const hgv_ocp *o = &c->pocp[q];
        for (int k = 0; k < ph->N; k++) {
            if (c->deg)
                radau_defects(c, ph, k);
            else if (c->np == 2)
                hs_defects(c, ph, k);
            else
                trapezoid_defects(c, ph, k);
        }
        for (int p = 0; p < ph->P; p++) {
            for (int j = 0; j < o->npath; j++) /* path / path_scale */
                add_use(c, fjet(c, ph, p, o->nx + j), ph->row0 + ph->ndef + p * o->npath + j,
                        1.0 / o->path_scale[j], 0);
            if (o->has_lagrange) /* tf w_p L_p / obj_scale */
                add_use(c, fjet(c, ph, p, o->nx + o->npath), -1,
                        o->t_scale * quad_weight(c, ph, p) / o->obj_scale, 1);
        }
        if (ph->endg < 0) continue;
        int e0 = c->group[ph->endg].jet0;
        if (c->group[ph->endg].mayer) add_use(c, e0++, -1, 1.0 / o->obj_scale, 0); /* phi / obj_scale */
        for (int j = 0; j < o->nend; j++)
            add_use(c, e0 + j, ph->row0 + ph->ndef + ph->P * o->npath + j, 1.0 / o->end_scale[j], 0);
    }
}

/* ---- pattern -------------------------------------------------------------- */

/* The derivative pattern, found once at setup by one evaluation of every
 * group with jets: a jet's masks (jet.h) are the dependencies of the
 * model code as written, whatever the values, so this is a structural
 * pass, not a sample (a derivative that happens to vanish at that point is
 * kept). Where the model branches on a value (table cells and their
 * extrapolation, smoothstep bands, atmosphere layers) each branch carries
 * the union pattern (hgv_jet_widen), so the pattern of one point holds at
 * every point; every later evaluation is checked against it
 * (hgv_colloc_eval_group). Entries non-zero at that point are added too (a
 * callback that writes derivatives by hand), and a group whose evaluation
 * fails there keeps dense blocks, as does every group with c->dense. */
static unsigned nonzero_g(const hgv_jet *j, int n)
{
    unsigned m = 0;
    for (int i = 0; i < n; i++)
        if (j->g[i] != 0.0) m |= 1u << i;
    return m;
}

static unsigned long long nonzero_h(const hgv_jet *j, int n)
{
    unsigned long long m = 0;
    for (int k = 0; k < hsize(n); k++)
        if (j->h[k] != 0.0) m |= 1ull << k;
    return m;
}

static void find_pattern(hgv_colloc *c)
{
    c->pattern_ready = 0; /* no check against a pattern still being found */
    for (int q = 0; q < c->ngroup; q++) {
        const hgv_cgroup *g = &c->group[q];
        unsigned full = (1u << g->nvar) - 1u;
        int dense = c->dense || hgv_colloc_eval_group(c, g, c->z0, 2);
        c->ghm[q] = dense ? hgv_jet_outer(full) : 0;
        for (int j = g->jet0; j < g->jet0 + g->njet; j++) {
            const hgv_jet *o = &c->jet[j];
            c->jgm[j] = dense ? full : o->gm | nonzero_g(o, g->nvar);
            if (!dense) c->ghm[q] |= o->hm | nonzero_h(o, g->nvar);
        }
        c->gcm[q] = 0;
    }
    for (int k = 0; k < c->nuse; k++) /* cross terms: d2 (z_tf J) / dz_tf dz = dJ/dz */
        if (c->use[k].beta) c->gcm[c->jgroup[c->use[k].jet]] |= c->jgm[c->use[k].jet];
    c->cache_level = 0;
    c->pattern_ready = 1;
}

/* ---- sparsity ------------------------------------------------------------- */

/* The sorted unique keys row * n + col of key[0 .. nkey) (0 <= row < nrows,
 * 0 <= col < n) into uniq (their count returned), and each key's index
 * among them into slot: two stable counting sorts, by column and then by
 * row, O(nkey + n + nrows); -1 when out of memory. */
static int key_slots(const long long *key, int nkey, long long n, int nrows, long long *uniq, int *slot)
{
    int *cnt = hgv_calloc((size_t)(n > nrows ? n : nrows) + 1, sizeof(int));
    int *by_col = hgv_malloc(sizeof(int) * (size_t)(nkey + 1)), *by_row = hgv_malloc(sizeof(int) * (size_t)(nkey + 1));
    int m = -1;
    if (cnt && by_col && by_row) {
        for (int q = 0; q < nkey; q++) cnt[key[q] % n + 1]++;
        for (long long j = 0; j < n; j++) cnt[j + 1] += cnt[j];
        for (int q = 0; q < nkey; q++) by_col[cnt[key[q] % n]++] = q;
        memset(cnt, 0, sizeof(int) * ((size_t)(n > nrows ? n : nrows) + 1));
        for (int q = 0; q < nkey; q++) cnt[key[q] / n + 1]++;
        for (int r = 0; r < nrows; r++) cnt[r + 1] += cnt[r];
        for (int i = 0; i < nkey; i++) by_row[cnt[key[by_col[i]] / n]++] = by_col[i];
        m = 0;
        for (int i = 0; i < nkey; i++) {
            long long k = key[by_row[i]];
            if (m == 0 || uniq[m - 1] != k) uniq[m++] = k;
            slot[by_row[i]] = m - 1;
        }
    }
    hgv_free(cnt), hgv_free(by_col), hgv_free(by_row);
    return m;
}

static int jet_group(const hgv_colloc *c, int jet) { return c->jgroup[jet]; }

/* Jacobian keys row * n + col of one use into key (if not NULL); returns
 * their count. */
static int use_jac_entries(const hgv_colloc *c, const hgv_cuse *u, long long *key)
{
    const hgv_cgroup *g = &c->group[jet_group(c, u->jet)];
    int cnt = 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        if (!(c->jgm[u->jet] >> i & 1u)) continue; /* structurally independent of it */
        for (int t = 0; t < v->nterm; t++, cnt++)
            if (key) key[cnt] = (long long)u->row * c->n + v->col[t];
    }
    if (u->beta) {
        if (key) key[cnt] = (long long)u->row * c->n + u->tcol;
        cnt++;
    }
    return cnt;
}

/* Ops of one use: d/dz_col (coef z_tf^beta J) = coef z_tf^beta w dJ/dv for
 * each term of each jet variable v, plus coef J on z_tf for a beta use.
 * Constraint rows go to the Jacobian (slot looked up in key), the
 * objective (row -1) to the dense gradient (slot = column). */
static void use_ops(hgv_colloc *c, const hgv_cuse *u, const int *slot, int *next)
{
    const hgv_cgroup *g = &c->group[jet_group(c, u->jet)];
    int jac = u->row >= 0;
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        if (!(c->jgm[u->jet] >> i & 1u)) continue;
        for (int t = 0; t < v->nterm; t++) {
            hgv_cjop op = {jac ? slot[(*next)++] : v->col[t], u->jet, i, u->coef * v->w[t], u->beta, u->tcol};
            if (jac) c->jop[c->njop++] = op;
            else c->gop[c->ngop++] = op;
        }
    }
    if (!u->beta) return;
    hgv_cjop op = {jac ? slot[(*next)++] : u->tcol, u->jet, -1, u->coef, 0, u->tcol};
    if (jac) c->jop[c->njop++] = op;
    else c->gop[c->ngop++] = op;
}

/* Jacobian pattern and ops; gradient ops (uses of row -1). The keys
 * row * n + col of the linear terms, then of the constraint uses in the
 * order use_ops visits them, so that op q's slot is slot[q]. */
static hgv_status build_jacobian(hgv_colloc *c)
{
    int nj = 0, ng = 0;
    for (int k = 0; k < c->nuse; k++) {
        int e = use_jac_entries(c, &c->use[k], NULL);
        if (c->use[k].row >= 0) nj += e;
        else ng += e;
    }
    int nkey = c->nlin + nj;
    long long *key = hgv_malloc(sizeof *key * (size_t)(nkey + 1)), *uniq = hgv_malloc(sizeof *key * (size_t)(nkey + 1));
    int *slot = hgv_malloc(sizeof(int) * (size_t)(nkey + 1));
    c->jop = hgv_malloc(sizeof *c->jop * (size_t)(nj + 1));
    c->gop = hgv_malloc(sizeof *c->gop * (size_t)(ng + 1));
    c->ljop = hgv_malloc(sizeof *c->ljop * (size_t)(c->nlin + 1));
    hgv_status s = key && uniq && slot && c->jop && c->gop && c->ljop ? HGV_OK : HGV_ERR_NOMEM;
    if (!s) {
        int q = 0;
        for (int k = 0; k < c->nlin; k++) key[q++] = (long long)c->lin[k].row * c->n + c->lin[k].col;
        for (int k = 0; k < c->nuse; k++)
            if (c->use[k].row >= 0) q += use_jac_entries(c, &c->use[k], key + q);
        c->nnz_jac = key_slots(key, nkey, c->n, c->m, uniq, slot);
        if (c->nnz_jac < 0) s = HGV_ERR_NOMEM;
    }
    if (!s) {
        c->jrow = hgv_malloc(sizeof(int) * (size_t)(c->nnz_jac + 1));
        c->jcol = hgv_malloc(sizeof(int) * (size_t)(c->nnz_jac + 1));
        if (!c->jrow || !c->jcol) s = HGV_ERR_NOMEM;
    }
    if (!s) {
        int next = c->nlin;
        for (int k = 0; k < c->nlin; k++) {
            hgv_chop op = {slot[k], 0, c->lin[k].c};
            c->ljop[c->nljop++] = op;
        }
        for (int k = 0; k < c->nuse; k++) use_ops(c, &c->use[k], slot, &next);
        for (int k = 0; k < c->nnz_jac; k++) {
            c->jrow[k] = (int)(uniq[k] / c->n);
            c->jcol[k] = (int)(uniq[k] % c->n);
        }
    }
    hgv_free(key), hgv_free(uniq), hgv_free(slot);
    return s;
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
            if (!(c->ghm[g - c->group] >> (i >= j ? HGV_JET_IDX(i, j) : HGV_JET_IDX(j, i)) & 1ull)) continue;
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
        if (!(c->gcm[g - c->group] >> i & 1u)) continue;
        for (int a = 0; a < v->nterm; a++, cnt++) {
            if (key) key[cnt] = lower_key(c->n, g->tcol, v->col[a]);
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
    for (int k = 0; k < c->K; k++) key[q++] = lower_key(c->n, c->ph[k].dcol, c->ph[k].dcol); /* always present */
    return q;
}

static hgv_status build_hessian(hgv_colloc *c)
{
    c->nhop = c->ncop = 0;
    for (int g = 0; g < c->ngroup; g++) {
        c->nhop += group_hess_entries(c, &c->group[g], NULL, NULL);
        c->ncop += group_cross_entries(c, &c->group[g], NULL, NULL);
    }
    int nkey = c->nhop + c->ncop + c->K;
    long long *key = hgv_malloc(sizeof *key * (size_t)nkey), *sorted = hgv_malloc(sizeof *key * (size_t)nkey);
    int *slot = hgv_malloc(sizeof(int) * (size_t)nkey);
    c->hop = hgv_malloc(sizeof *c->hop * (size_t)(c->nhop + 1));
    c->cop = hgv_malloc(sizeof *c->cop * (size_t)(c->ncop + 1));
    c->hrow = hgv_malloc(sizeof(int) * (size_t)nkey);
    c->hcol = hgv_malloc(sizeof(int) * (size_t)nkey);
    hgv_status s = key && sorted && slot && c->hop && c->cop && c->hrow && c->hcol ? HGV_OK : HGV_ERR_NOMEM;
    if (!s) {
        hessian_keys(c, key);
        c->nnz_hess = key_slots(key, nkey, c->n, c->n, sorted, slot); /* lower triangle: row < n */
        if (c->nnz_hess < 0) s = HGV_ERR_NOMEM;
    }
    if (!s) {
        for (int k = 0; k < c->nhop; k++) c->hop[k].slot = slot[k];
        for (int k = 0; k < c->ncop; k++) c->cop[k].slot = slot[c->nhop + k];
        for (int k = 0; k < c->nnz_hess; k++) {
            c->hrow[k] = (int)(sorted[k] / c->n);
            c->hcol[k] = (int)(sorted[k] % c->n);
        }
    }
    hgv_free(key), hgv_free(sorted), hgv_free(slot);
    return s;
}

/* Pattern, then the Jacobian and Hessian maps from it (again after a
 * change of c->dense: the old maps are freed first). */
static hgv_status build_pattern(hgv_colloc *c)
{
    void **maps[] = {(void **)&c->jrow, (void **)&c->jcol, (void **)&c->jop, (void **)&c->ljop, (void **)&c->gop,
                     (void **)&c->hrow, (void **)&c->hcol, (void **)&c->hop, (void **)&c->cop};
    for (size_t i = 0; i < sizeof maps / sizeof maps[0]; i++) {
        hgv_free(*maps[i]);
        *maps[i] = NULL;
    }
    c->njop = c->nljop = c->ngop = 0;
    find_pattern(c);
    hgv_status s = build_jacobian(c);
    return s ? s : build_hessian(c);
}

hgv_status hgv_colloc_set_dense_pattern(hgv_colloc *c, int dense, hgv_error *err)
{
    if (!c) return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_set_dense_pattern", "c is NULL");
    c->dense = dense != 0;
    hgv_status s = build_pattern(c);
    if (s) return hgv_error_set(err, s, "hgv_colloc_set_dense_pattern", "cannot allocate the sparsity maps");
    return HGV_OK;
}

/* ---- bounds and default guess ----------------------------------------------- */

/* Each phase's bounds at its points; a boundary point meets both phases'. */
static void set_bounds(hgv_colloc *c)
{
    const hgv_ocp *o0 = &c->ocp;
    for (int i = 0; i < c->n; i++) c->z_lo[i] = -INFINITY, c->z_hi[i] = INFINITY;
    for (int q = 0; q < c->K; q++) { /* physical first, intersected at the boundaries */
        const hgv_cphase *ph = &c->ph[q];
        const hgv_ocp *o = &c->pocp[q];
        for (int i = 0; i < ph->P; i++) {
            int p = ph->p0 + i;
            for (int j = 0; j < o->nx; j++) {
                double lo = o->x_lo[j], hi = o->x_hi[j];
                if (i == 0) lo = fmax(lo, o->x0_lo[j]), hi = fmin(hi, o->x0_hi[j]);
                if (i == ph->P - 1) lo = fmax(lo, o->xf_lo[j]), hi = fmin(hi, o->xf_hi[j]);
                double *zl = &c->z_lo[c->xcol[p] + j], *zh = &c->z_hi[c->xcol[p] + j];
                *zl = fmax(*zl, lo), *zh = fmin(*zh, hi);
            }
            for (int j = 0; j < o->nu && c->ucol[p] >= 0; j++) {
                double *zl = &c->z_lo[c->ucol[p] + j], *zh = &c->z_hi[c->ucol[p] + j];
                *zl = fmax(*zl, o->u_lo[j]), *zh = fmin(*zh, o->u_hi[j]);
            }
        }
        c->z_lo[ph->dcol] = o->tf_lo;
        c->z_hi[ph->dcol] = o->tf_hi;
    }
    for (int p = 0; p < c->P; p++) {
        for (int j = 0; j < o0->nx; j++) {
            int col = c->xcol[p] + j;
            c->z_lo[col] = to_nlp(c->z_lo[col], o0->x_scale[j]);
            c->z_hi[col] = to_nlp(c->z_hi[col], o0->x_scale[j]);
            c->z_scale[col] = o0->x_scale[j];
        }
        for (int j = 0; j < o0->nu && c->ucol[p] >= 0; j++) {
            int col = c->ucol[p] + j;
            if (p == c->P - 1 && c->deg) continue; /* Radau: the last collocation point's, done */
            c->z_lo[col] = to_nlp(c->z_lo[col], o0->u_scale[j]);
            c->z_hi[col] = to_nlp(c->z_hi[col], o0->u_scale[j]);
            c->z_scale[col] = o0->u_scale[j];
        }
    }
    for (int q = 0; q < c->K; q++) {
        const hgv_cphase *ph = &c->ph[q];
        const hgv_ocp *o = &c->pocp[q];
        c->z_lo[ph->dcol] = to_nlp(c->z_lo[ph->dcol], o->t_scale);
        c->z_hi[ph->dcol] = to_nlp(c->z_hi[ph->dcol], o->t_scale);
        c->z_scale[ph->dcol] = o->t_scale;
        for (int r = 0; r < ph->ndef; r++) { /* in state units, divided by x_scale */
            c->g_lo[ph->row0 + r] = c->g_hi[ph->row0 + r] = 0.0;
            c->g_scale[ph->row0 + r] = o->x_scale[r % o->nx];
        }
        for (int p = 0; p < ph->P; p++)
            for (int j = 0; j < o->npath; j++) {
                int r = ph->row0 + ph->ndef + p * o->npath + j;
                c->g_lo[r] = to_nlp(o->path_lo[j], o->path_scale[j]);
                c->g_hi[r] = to_nlp(o->path_hi[j], o->path_scale[j]);
                c->g_scale[r] = o->path_scale[j];
            }
        for (int j = 0; j < o->nend; j++) {
            int r = ph->row0 + ph->ndef + ph->P * o->npath + j;
            c->g_lo[r] = to_nlp(o->end_lo[j], o->end_scale[j]);
            c->g_hi[r] = to_nlp(o->end_hi[j], o->end_scale[j]);
            c->g_scale[r] = o->end_scale[j];
        }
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

static double duration_guess(const hgv_ocp *o)
{
    return isfinite(o->tf_hi) ? 0.5 * (o->tf_lo + o->tf_hi) : fmax(2.0 * o->tf_lo, 1.0);
}

static void default_guess(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp, *ol = &c->pocp[c->K - 1];
    double x0[HGV_JET_MAX], xf[HGV_JET_MAX], u[HGV_JET_MAX];
    for (int i = 0; i < o->nx; i++) {
        x0[i] = mid(fmax(o->x0_lo[i], o->x_lo[i]), fmin(o->x0_hi[i], o->x_hi[i]));
        xf[i] = mid(fmax(ol->xf_lo[i], ol->x_lo[i]), fmin(ol->xf_hi[i], ol->x_hi[i]));
    }
    for (int j = 0; j < o->nu; j++) u[j] = mid(o->u_lo[j], o->u_hi[j]);
    double tf = duration_guess(o);
    if (c->K == 1) {
        hgv_colloc_guess_straight_line(c, tf, x0, xf, u, NULL);
        return;
    }
    double t_end[HGV_COLLOC_MAX_PHASES], T = 0.0, tt[2], xx[2 * HGV_JET_MAX], uu[2 * HGV_JET_MAX + 1];
    for (int k = 0; k < c->K; k++) t_end[k] = T += duration_guess(&c->pocp[k]);
    tt[0] = 0.0, tt[1] = T;
    for (int i = 0; i < o->nx; i++) xx[i] = x0[i], xx[o->nx + i] = xf[i];
    for (int j = 0; j < o->nu; j++) uu[j] = uu[o->nu + j] = u[j];
    hgv_colloc_set_guess_times(c, t_end, 2, tt, xx, uu, NULL);
}

/* ---- create / free ---------------------------------------------------------- */

/* The Radau points, weights and differentiation matrix D[d][d + 1] of degree d. */
static void radau_rule(hgv_radau_rule *rule, int d)
{
    double s[HGV_RADAU_MAX_DEGREE + 1];
    hgv_radau_points(d, rule->s, rule->w);
    for (int r = 0; r < d; r++) s[r] = rule->s[r];
    s[d] = 1.0;
    for (int r = 0; r < d; r++) hgv_lagrange_basis(d + 1, s, s[r], 1, rule->D + r * (d + 1));
}

static hgv_status allocate(hgv_colloc *c)
{
    const hgv_ocp *o = &c->ocp;
    int N = c->N, P = c->P, nx = o->nx, PP = 0, nend = 0;
    for (int k = 0; k < c->K; k++) PP += c->ph[k].P, nend += c->pocp[k].nend;
    int maxvar = P * (nx + o->nu) + c->K;
    /* linear terms and f uses per interval and state */
    long nlin = 0, nuse = PP * (o->npath + 1) + 1 + nend;
    for (int k = 0; k < N; k++) {
        int d = c->kdeg ? c->kdeg[k] : 0, per_lin = d ? d * (d + 1) : c->np == 2 ? 5 : 2;
        nlin += (long)per_lin * nx;
        nuse += (long)(d ? d : per_lin) * nx;
    }
    int njet = PP * per_point_jets(o) + 1 + nend;
    c->mesh = hgv_malloc(sizeof(double) * (size_t)(N + c->K));
    c->tau = hgv_malloc(sizeof(double) * (size_t)P);
    c->is_node = hgv_malloc(sizeof(int) * (size_t)P);
    c->interval = hgv_malloc(sizeof(int) * (size_t)P);
    c->xcol = hgv_malloc(sizeof(int) * (size_t)P);
    c->ucol = hgv_malloc(sizeof(int) * (size_t)P);
    c->owner = hgv_malloc(sizeof(int) * (size_t)P);
    c->group = hgv_calloc((size_t)c->ngroup, sizeof *c->group);
    c->cvar = hgv_calloc((size_t)(PP * (nx + o->nu) + c->K * (nx + 1)), sizeof *c->cvar);
    c->jet = hgv_calloc((size_t)njet, sizeof *c->jet);
    c->jgroup = hgv_calloc((size_t)njet, sizeof(int));
    c->jgm = hgv_calloc((size_t)njet, sizeof *c->jgm);
    c->ghm = hgv_calloc((size_t)c->ngroup, sizeof *c->ghm);
    c->gcm = hgv_calloc((size_t)c->ngroup, sizeof *c->gcm);
    c->alpha = hgv_calloc((size_t)njet, sizeof(double));
    c->beta = hgv_calloc((size_t)njet, sizeof(double));
    c->lin = hgv_malloc(sizeof *c->lin * (size_t)nlin);
    /* c->kp, c->kdeg: allocated and filled by the caller (they set the sizes) */
    c->use = hgv_malloc(sizeof *c->use * (size_t)nuse);
    c->z_lo = hgv_malloc(sizeof(double) * (size_t)maxvar);
    c->z_hi = hgv_malloc(sizeof(double) * (size_t)maxvar);
    c->z0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zcache = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zl0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->zu0 = hgv_calloc((size_t)maxvar, sizeof(double));
    c->g_lo = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    c->g_hi = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    c->z_scale = hgv_malloc(sizeof(double) * (size_t)maxvar);
    c->g_scale = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    c->lam0 = hgv_calloc((size_t)(c->m + 1), sizeof(double));
    int ok = c->mesh && c->tau && c->is_node && c->interval && c->xcol && c->ucol && c->owner && c->group &&
             c->cvar && c->jet && c->jgroup && c->alpha && c->beta && c->lin && c->use && c->z_lo && c->z_hi &&
             c->z0 && c->zcache && c->zl0 && c->zu0 && c->g_lo && c->g_hi && c->lam0 && c->jgm && c->ghm && c->gcm &&
             c->z_scale && c->g_scale;
    return ok ? HGV_OK : HGV_ERR_NOMEM;
}

/* What phases must share (colloc.h, "Phases"). */
static hgv_status check_phases(int K, const hgv_ocp *o, hgv_error *err)
{
    static const char *f = "hgv_colloc_create";
    for (int k = 1; k < K; k++) {
        int same = o[k].nx == o[0].nx && o[k].nu == o[0].nu && o[k].npath == o[0].npath &&
                   o[k].has_lagrange == o[0].has_lagrange && o[k].obj_scale == o[0].obj_scale &&
                   !memcmp(o[k].x_scale, o[0].x_scale, sizeof o[0].x_scale) &&
                   !memcmp(o[k].u_scale, o[0].u_scale, sizeof o[0].u_scale);
        if (!same)
            return hgv_error_set(err, HGV_ERR_INPUT, f,
                                 "phase %d differs from phase 0 in nx, nu, npath, has_lagrange or a state, control "
                                 "or objective scale (phases share them)", k);
    }
    return HGV_OK;
}

/* Interval sizes: kp and kdeg of every interval (degree[k][j], NULL: the
 * method's), the phases' points and rows. HGV_ERR_INPUT for a degree
 * out of range. */
static hgv_status set_sizes(hgv_colloc *c, const int *intervals, const int *const *degree, hgv_error *err)
{
    int N = 0;
    for (int k = 0; k < c->K; k++) N += intervals[k];
    c->kp = hgv_malloc(sizeof(int) * (size_t)(N + 1));
    c->kdeg = c->deg ? hgv_malloc(sizeof(int) * (size_t)N) : NULL;
    if (!c->kp || (c->deg && !c->kdeg)) return HGV_ERR_NOMEM;
    int p0 = 0, k0 = 0, row = 0;
    c->ngroup = 0;
    for (int k = 0; k < c->K; k++) { /* sizes and offsets of each phase */
        hgv_cphase *ph = &c->ph[k];
        ph->N = intervals[k];
        ph->p0 = p0, ph->k0 = k0, ph->m0 = k0 + k, ph->row0 = row;
        int p = p0;
        for (int j = 0; j < ph->N; j++) {
            int d = c->deg && degree && degree[k] ? degree[k][j] : c->np;
            if (d < 1 || d > HGV_RADAU_MAX_DEGREE)
                return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create",
                                     "interval %d of phase %d: Radau degree %d (need 1 .. %d)", j, k, d,
                                     HGV_RADAU_MAX_DEGREE);
            c->kp[k0 + j] = p;
            if (c->deg) c->kdeg[k0 + j] = d;
            p += d;
        }
        ph->P = p - p0 + 1;
        ph->ndef = (ph->P - 1) * c->pocp[k].nx; /* a defect block per point but the end */
        row += ph->ndef + ph->P * c->pocp[k].npath + c->pocp[k].nend;
        p0 += ph->P - 1;
        k0 += ph->N;
        c->ngroup += ph->P + (end_jets(c, k) > 0 ? 1 : 0);
    }
    c->kp[k0] = p0;
    c->N = k0;
    c->P = p0 + 1;
    c->ndef = c->ph[0].ndef;
    c->m = row;
    for (int g = 0; c->deg && g < c->N; g++)
        if (c->rule[c->kdeg[g]].w[0] == 0.0) radau_rule(&c->rule[c->kdeg[g]], c->kdeg[g]);
    return HGV_OK;
}

hgv_status hgv_colloc_create_phases(int K, const hgv_ocp *ocp, hgv_method method, const int *intervals,
                                    const double *const *mesh, hgv_colloc **out, hgv_error *err)
{
    return hgv_colloc_create_degrees(K, ocp, method, intervals, mesh, NULL, out, err);
}

hgv_status hgv_colloc_create_degrees(int K, const hgv_ocp *ocp, hgv_method method, const int *intervals,
                                     const double *const *mesh, const int *const *degree, hgv_colloc **out,
                                     hgv_error *err)
{
    static const char *f = "hgv_colloc_create";
    if (!out) return hgv_error_set(err, HGV_ERR_INPUT, f, "out is NULL");
    *out = NULL;
    if (K < 1 || K > HGV_COLLOC_MAX_PHASES || !ocp || !intervals)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "%d phases: need 1 .. %d, with their OCPs and intervals", K,
                             HGV_COLLOC_MAX_PHASES);
    hgv_status s = HGV_OK;
    for (int k = 0; k < K && !s; k++) s = hgv_ocp_check(&ocp[k], err);
    if (!s) s = check_phases(K, ocp, err);
    if (s) return s;
    if (hgv_method_points(method) < 1)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "unknown transcription method %d (Radau: degree 1 .. %d)",
                             (int)method, HGV_RADAU_MAX_DEGREE);
    long total = 0;
    for (int k = 0; k < K; k++) {
        if (intervals[k] < 1 || intervals[k] > 1000000)
            return hgv_error_set(err, HGV_ERR_INPUT, f, "intervals = %d: need 1 .. 1000000", intervals[k]);
        total += intervals[k];
    }
    if (total > 1000000) return hgv_error_set(err, HGV_ERR_INPUT, f, "%ld intervals: need at most 1000000", total);
    hgv_colloc *c = hgv_calloc(1, sizeof *c);
    if (c) c->pocp = hgv_malloc(sizeof *c->pocp * (size_t)K);
    if (!c || !c->pocp) {
        hgv_free(c);
        return hgv_error_set(err, HGV_ERR_NOMEM, f, "cannot allocate the transcription");
    }
    memcpy(c->pocp, ocp, sizeof *ocp * (size_t)K);
    c->ocp = ocp[0];
    c->K = K;
    c->method = method;
    c->np = hgv_method_points(method);
    c->deg = hgv_method_degree(method);
    s = set_sizes(c, intervals, degree, err);
    if (!s) s = allocate(c);
    for (int k = 0; k < K && !s; k++) s = set_mesh(c, k, mesh ? mesh[k] : NULL, err);
    if (!s) {
        set_layout(c);
        set_groups(c);
        set_terms(c);
        set_bounds(c);
        default_guess(c); /* the pattern's evaluation point */
        c->dense = HGV_COLLOC_DENSE_DEFAULT;
        s = build_pattern(c);
    }
    if (s) {
        if (s == HGV_ERR_NOMEM) hgv_error_set(err, s, f, "cannot allocate the transcription");
        hgv_colloc_free(&c);
        return s;
    }
    *out = c;
    return HGV_OK;
}

hgv_status hgv_colloc_create(const hgv_ocp *ocp, hgv_method method, int intervals,
                             const double *mesh, hgv_colloc **out, hgv_error *err)
{
    if (!ocp) {
        if (out) *out = NULL;
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_colloc_create", "ocp is NULL");
    }
    const double *meshes[1] = {mesh};
    return hgv_colloc_create_phases(1, ocp, method, &intervals, meshes, out, err);
}

int hgv_colloc_get_nphases(const hgv_colloc *c) { return c->K; }
const hgv_ocp *hgv_colloc_get_phase_ocp(const hgv_colloc *c, int k) { return &c->pocp[k]; }
int hgv_colloc_get_phase_intervals(const hgv_colloc *c, int k) { return c->ph[k].N; }

void hgv_colloc_phase_times(const hgv_colloc *c, const double *z, double *T)
{
    T[0] = 0.0;
    for (int k = 0; k < c->K; k++) T[k + 1] = T[k] + z[c->ph[k].dcol] * c->pocp[k].t_scale;
}

void hgv_colloc_point_times(const hgv_colloc *c, const double *T, double *t)
{
    for (int p = 0; p < c->P; p++) {
        int k = c->owner[p];
        t[p] = c->K == 1 ? T[1] * c->tau[p] : T[k] + (T[k + 1] - T[k]) * c->tau[p];
    }
}

void hgv_colloc_free(hgv_colloc **cp)
{
    if (!cp || !*cp) return;
    hgv_colloc *c = *cp;
    void *arrays[] = {c->mesh, c->tau, c->is_node, c->interval, c->xcol, c->ucol, c->group,
                      c->cvar, c->jet, c->alpha, c->beta, c->use, c->lin, c->jrow, c->jcol,
                      c->jop, c->ljop, c->gop, c->hrow, c->hcol, c->hop, c->cop, c->z_lo,
                      c->z_hi, c->g_lo, c->g_hi, c->z0, c->lam0, c->zl0, c->zu0, c->zcache,
                      c->owner, c->jgroup, c->pocp, c->jgm, c->ghm, c->gcm, c->z_scale, c->g_scale,
                      c->kp, c->kdeg};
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
    if (c->K == 1) {
        memcpy(tau, c->tau, sizeof(double) * (size_t)c->P);
        return;
    }
    double T[HGV_COLLOC_MAX_PHASES + 1];
    hgv_colloc_phase_times(c, c->z0, T);
    hgv_colloc_point_times(c, T, tau);
    for (int p = 0; p < c->P; p++) tau[p] /= T[c->K];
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
        *j = hgv_jet_lift(j->v, n);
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
    const hgv_ocp *o = &c->pocp[g->phase];
    hgv_jet in[HGV_JET_MAX];
    for (int i = 0; i < g->nvar; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        double zv = v->w[0] * z[v->col[0]] + (v->nterm > 1 ? v->w[1] * z[v->col[1]] : 0.0);
        for (int t = 2; t < v->nterm; t++) zv += v->w[t] * z[v->col[t]];
        if (level > 1) hgv_jet_var_scaled_to(&in[i], zv, v->scale, i, g->nvar);
        else hgv_jet_const_to(&in[i], v->scale * zv);
    }
    hgv_jet *out = c->jet + g->jet0;
    int rc = 0;
    if (g->point >= 0) {
        rc = o->dynamics(o->ctx, in, in + o->nx, out, o->npath ? out + o->nx : NULL,
                         o->has_lagrange ? out + o->nx + o->npath : NULL);
    } else {
        if (g->mayer) rc = o->mayer(o->ctx, in, in[o->nx], out);
        if (!rc && o->nend) rc = o->endpoint(o->ctx, in, in[o->nx], out + (g->mayer ? 1 : 0));
    }
    for (int j = 0; j < g->njet && !rc; j++) rc = normalise(&out[j], level > 1 ? g->nvar : 0);
    if (rc || level < 2 || !c->pattern_ready) return rc;
    for (int j = 0; j < g->njet; j++) /* a derivative outside the setup's pattern would be lost */
        if ((out[j].gm & ~c->jgm[g->jet0 + j]) || (out[j].hm & ~c->ghm[g - c->group])) return 1;
    return 0;
}

hgv_status hgv_colloc_eval_jets(hgv_colloc *c, const double *z, int level)
{
    size_t bytes = sizeof(double) * (size_t)c->n;
    int same = c->same_z;
    c->same_z = 0;
    if (c->cache_level >= level && (same || memcmp(z, c->zcache, bytes) == 0)) return HGV_OK;
    c->cache_level = 0;
    for (int g = 0; g < c->ngroup; g++)
        if (hgv_colloc_eval_group(c, &c->group[g], z, level)) return HGV_ERR_EVAL;
    memcpy(c->zcache, z, bytes);
    c->cache_level = level;
    return HGV_OK;
}

/* coef (z_tf)^beta J.v */
static double use_value(const hgv_colloc *c, const hgv_cuse *u, const double *z)
{
    return u->coef * (u->beta ? z[u->tcol] : 1.0) * c->jet[u->jet].v;
}

hgv_status hgv_colloc_eval_objective(hgv_colloc *c, const double *z, double *f)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 1);
    if (s) return s;
    double F = 0.0;
    for (int k = 0; k < c->nuse; k++)
        if (c->use[k].row < 0) F += use_value(c, &c->use[k], z);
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
        if (c->use[k].row >= 0) g[c->use[k].row] += use_value(c, &c->use[k], z);
    return HGV_OK;
}

/* values[slot] += c (z_tf)^beta (J.v or J.g[comp]) for each op. */
static void apply_jops(const hgv_colloc *c, const hgv_cjop *op, int nop, const double *z, double *values)
{
    for (int k = 0; k < nop; k++) {
        const hgv_jet *j = &c->jet[op[k].jet];
        double d = op[k].comp < 0 ? j->v : j->g[op[k].comp];
        values[op[k].slot] += op[k].c * (op[k].beta ? z[op[k].tcol] : 1.0) * d;
    }
}

hgv_status hgv_colloc_eval_gradient(hgv_colloc *c, const double *z, double *grad)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 2);
    if (s) return s;
    memset(grad, 0, sizeof(double) * (size_t)c->n);
    apply_jops(c, c->gop, c->ngop, z, grad);
    return HGV_OK;
}

hgv_status hgv_colloc_eval_jacobian(hgv_colloc *c, const double *z, double *values)
{
    hgv_status s = hgv_colloc_eval_jets(c, z, 2);
    if (s) return s;
    memset(values, 0, sizeof(double) * (size_t)c->nnz_jac);
    for (int k = 0; k < c->nljop; k++) values[c->ljop[k].slot] += c->ljop[k].w;
    apply_jops(c, c->jop, c->njop, z, values);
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
    for (int g = 0; g < c->ngroup; g++) group_hessian(c, &c->group[g], z[c->group[g].tcol], values);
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
