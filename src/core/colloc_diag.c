/* Failure diagnosis in the collocation core (ocp.h): the largest violation
 * of the NLP's constraints and bounds at a point, named as the OCP names it
 * (which state's dynamics on which interval, which path function at which
 * time), and the first function that cannot be evaluated there. */
#include "base/alloc.h"
#include "core/colloc_impl.h"

#include <math.h>
#include <string.h>

const hgv_ocp *hgv_colloc_get_ocp(const hgv_colloc *c)
{
    return &c->ocp;
}

/* Physical value of a scaled bound (+-HGV_NLP_INF = free). */
static double from_nlp(double b, double s)
{
    return b <= -HGV_NLP_INF ? -INFINITY : b >= HGV_NLP_INF ? INFINITY : b * s;
}

static double excess(double v, double lo, double hi)
{
    return fmax(fmax(lo - v, v - hi), 0.0);
}

/* Keep candidate (kind, ...) when its scaled violation beats v's. */
static void consider(hgv_colloc_violation *v, const hgv_colloc_violation *cand)
{
    if (cand->scaled > v->scaled) *v = *cand;
}

static double point_time(const hgv_colloc *c, const double *z, int p)
{
    double T[HGV_COLLOC_MAX_PHASES + 1];
    hgv_colloc_phase_times(c, z, T);
    int k = c->owner[p];
    return c->K == 1 ? T[1] * c->tau[p] : T[k] + (T[k + 1] - T[k]) * c->tau[p];
}

/* Offer the candidate "scaled quantity zv in [zlo, zhi], scale sc" of this
 * kind, index and place: its excess as Ipopt measures it and in physical
 * units. */
static void consider_bounded(hgv_colloc_violation *v, hgv_colloc_viol_kind kind, int index, int point,
                             int interval, double t, double zv, double zlo, double zhi, double sc)
{
    hgv_colloc_violation cand = {kind, index, point, interval, 0, t, t, zv * sc, from_nlp(zlo, sc),
                                 from_nlp(zhi, sc), 0.0, excess(zv, zlo, zhi)};
    cand.excess = cand.scaled * sc;
    consider(v, &cand);
}

/* Bounds of the states and controls at every point, and of tf. */
static void bound_violations(const hgv_colloc *c, const double *z, hgv_colloc_violation *v)
{
    const hgv_ocp *o = &c->ocp;
    for (int p = 0; p < c->P; p++) {
        for (int i = 0; i < o->nx + o->nu; i++) {
            int state = i < o->nx, j = state ? i : i - o->nx;
            if (!state && c->ucol[p] < 0) break; /* HS-mean midpoint: no control variables */
            int col = state ? c->xcol[p] + i : c->ucol[p] + j;
            double sc = state ? o->x_scale[i] : o->u_scale[j];
            consider_bounded(v, state ? HGV_VIOL_STATE : HGV_VIOL_CONTROL, j, p, c->interval[p],
                             point_time(c, z, p), z[col], c->z_lo[col], c->z_hi[col], sc);
        }
    }
    for (int k = 0; k < c->K; k++) { /* each phase's duration */
        int col = c->ph[k].dcol;
        double ts = c->pocp[k].t_scale;
        consider_bounded(v, HGV_VIOL_TIME, k, -1, c->ph[k].k0 + c->ph[k].N - 1, z[col] * ts, z[col], c->z_lo[col],
                         c->z_hi[col], ts);
    }
}

/* Defect row r: its interval, state and (Hermite-Simpson) which defect. */
static void defect_violation(const hgv_colloc *c, const hgv_cphase *ph, const double *T, const double *z,
                             const double *g, int r, hgv_colloc_violation *v)
{
    const hgv_ocp *o = &c->ocp;
    int q = (int)(ph - c->ph), rl = r - ph->row0;
    int blk = rl / o->nx, i = rl % o->nx, k = c->interval[ph->p0 + blk] - ph->k0; /* a block per point */
    int mid = !c->deg && c->np == 2 && blk % 2 == 0; /* HS: the interpolation defect */
    double tf = z[ph->dcol] * c->pocp[q].t_scale, t0 = c->K == 1 ? 0.0 : T[q];
    const double *mesh = c->mesh + ph->m0;
    hgv_colloc_violation cand = {HGV_VIOL_DEFECT, i, -1, ph->k0 + k, mid, t0 + tf * mesh[k], t0 + tf * mesh[k + 1],
                                 g[r] * o->x_scale[i], 0.0, 0.0, fabs(g[r]) * o->x_scale[i], fabs(g[r])};
    consider(v, &cand);
}

static void constraint_violations(const hgv_colloc *c, const double *z, const double *g,
                                  hgv_colloc_violation *v)
{
    double T[HGV_COLLOC_MAX_PHASES + 1];
    hgv_colloc_phase_times(c, z, T);
    for (int q = 0; q < c->K; q++) { /* phase by phase: defects, path, end point */
        const hgv_cphase *ph = &c->ph[q];
        const hgv_ocp *o = &c->pocp[q];
        for (int r = ph->row0; r < ph->row0 + ph->ndef; r++)
            defect_violation(c, ph, T, z, g, r, v);
        for (int i = 0; i < ph->P; i++)
            for (int j = 0; j < o->npath; j++) {
                int r = ph->row0 + ph->ndef + i * o->npath + j, p = ph->p0 + i;
                consider_bounded(v, HGV_VIOL_PATH, j, p, c->interval[p], point_time(c, z, p), g[r], c->g_lo[r],
                                 c->g_hi[r], o->path_scale[j]);
            }
        double tf = T[q + 1];
        for (int j = 0; j < o->nend; j++) {
            int r = ph->row0 + ph->ndef + ph->P * o->npath + j;
            consider_bounded(v, HGV_VIOL_END, j, -1, ph->k0 + ph->N - 1, tf, g[r], c->g_lo[r], c->g_hi[r],
                             o->end_scale[j]);
        }
    }
}

hgv_status hgv_colloc_worst_violation(hgv_colloc *c, const double *z, hgv_colloc_violation *v)
{
    memset(v, 0, sizeof *v);
    v->kind = HGV_VIOL_NONE;
    v->point = -1;
    if (!z) z = c->z0;
    double *g = hgv_malloc(sizeof(double) * (size_t)(c->m + 1));
    if (!g) return HGV_ERR_NOMEM;
    hgv_status s = hgv_colloc_eval_constraints(c, z, g);
    if (!s) {
        bound_violations(c, z, v);
        constraint_violations(c, z, g, v);
    }
    hgv_free(g);
    return s;
}

/* ---- evaluation failures ---------------------------------------------------------- */

static int jet_finite(const hgv_jet *j, int n, int *derivative)
{
    *derivative = 0;
    if (!isfinite(j->v)) return 0;
    if (j->n != n) return 1; /* a constant (n = 0): no derivatives to check */
    for (int i = 0; i < n; i++)
        if (!isfinite(j->g[i])) return *derivative = 1, 0;
    for (int k = 0; k < n * (n + 1) / 2; k++)
        if (!isfinite(j->h[k])) return *derivative = 1, 0;
    return 1;
}

/* Which output of a point group (f, path, L) or of the end group (phi, e). */
static void name_output(const hgv_colloc *c, const hgv_cgroup *g, int j, hgv_colloc_eval_failure *f)
{
    const hgv_ocp *o = &c->ocp;
    if (g->point >= 0) {
        f->kind = j < o->nx ? HGV_EVALF_DYNAMICS : j < o->nx + o->npath ? HGV_EVALF_PATH : HGV_EVALF_LAGRANGE;
        f->index = j < o->nx ? j : j < o->nx + o->npath ? j - o->nx : 0;
        return;
    }
    int mayer = g->mayer;
    f->kind = j < mayer ? HGV_EVALF_MAYER : HGV_EVALF_ENDPOINT;
    f->index = j < mayer ? 0 : j - mayer;
}

/* The point's (or end point's) state and control, physical units. */
static void group_inputs(const hgv_colloc *c, const hgv_cgroup *g, const double *z,
                         hgv_colloc_eval_failure *f)
{
    const hgv_ocp *o = &c->ocp;
    for (int i = 0; i < g->nvar && i < HGV_JET_MAX; i++) {
        const hgv_cvar *v = &c->cvar[g->var0 + i];
        double zv = v->w[0] * z[v->col[0]] + (v->nterm > 1 ? v->w[1] * z[v->col[1]] : 0.0);
        for (int t = 2; t < v->nterm; t++) zv += v->w[t] * z[v->col[t]];
        if (i < o->nx)
            f->x[i] = v->scale * zv;
        else if (g->point >= 0)
            f->u[i - o->nx] = v->scale * zv;
    }
    int p = g->point >= 0 ? g->point : c->ph[g->phase].p0 + c->ph[g->phase].P - 1;
    f->point = g->point;
    f->t = point_time(c, z, p);
}

/* 1 when group g fails at z to `level`, with f filled. */
static int group_fails(hgv_colloc *c, const hgv_cgroup *g, const double *z, int level,
                       hgv_colloc_eval_failure *f)
{
    if (!hgv_colloc_eval_group(c, g, z, level)) return 0;
    group_inputs(c, g, z, f);
    const hgv_jet *out = c->jet + g->jet0;
    for (int j = 0; j < g->njet; j++) {
        int deriv;
        if (jet_finite(&out[j], level > 1 ? g->nvar : 0, &deriv)) continue;
        name_output(c, g, j, f);
        f->derivative = deriv;
        f->value = out[j].v;
        return 1;
    }
    name_output(c, g, 0, f); /* every output finite: the callback itself failed */
    if (f->kind == HGV_EVALF_DYNAMICS) f->index = -1;
    f->value = NAN;
    return 1;
}

void hgv_colloc_find_eval_failure(hgv_colloc *c, const double *z, hgv_colloc_eval_failure *f)
{
    memset(f, 0, sizeof *f);
    f->kind = HGV_EVALF_NONE;
    f->point = -1;
    if (!z) z = c->z0;
    int found = 0;
    for (int level = 1; level <= 2 && !found; level++)
        for (int g = 0; g < c->ngroup && !found; g++)
            found = group_fails(c, &c->group[g], z, level, f);
    c->cache_level = 0; /* c->jet no longer matches zcache */
}
