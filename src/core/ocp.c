/* The generic optimal control problem: defaults and checks. */
#include "hgvopt/ocp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

hgv_method hgv_method_radau(int degree) { return (hgv_method)(HGV_METHOD_RADAU + degree); }

int hgv_method_degree(hgv_method m)
{
    int d = (int)m - HGV_METHOD_RADAU;
    return d >= 1 && d <= HGV_RADAU_MAX_DEGREE ? d : 0;
}

int hgv_method_points(hgv_method m)
{
    switch (m) {
    case HGV_METHOD_TRAPEZOIDAL: return 1;
    case HGV_METHOD_HERMITE_SIMPSON:
    case HGV_METHOD_HERMITE_SIMPSON_MEAN: return 2;
    default: return hgv_method_degree(m);
    }
}

void hgv_ocp_init(hgv_ocp *ocp, int nx, int nu, int npath, int nend)
{
    memset(ocp, 0, sizeof *ocp);
    ocp->nx = nx;
    ocp->nu = nu;
    ocp->npath = npath;
    ocp->nend = nend;
    for (int i = 0; i < HGV_JET_MAX; i++) {
        ocp->x_lo[i] = ocp->x0_lo[i] = ocp->xf_lo[i] = ocp->u_lo[i] = -INFINITY;
        ocp->x_hi[i] = ocp->x0_hi[i] = ocp->xf_hi[i] = ocp->u_hi[i] = INFINITY;
        ocp->x_scale[i] = ocp->u_scale[i] = 1.0;
    }
    for (int i = 0; i < HGV_OCP_MAX_PATH; i++) {
        ocp->path_lo[i] = -INFINITY;
        ocp->path_hi[i] = INFINITY;
        ocp->path_scale[i] = 1.0;
    }
    for (int i = 0; i < HGV_OCP_MAX_END; i++) {
        ocp->end_lo[i] = -INFINITY;
        ocp->end_hi[i] = INFINITY;
        ocp->end_scale[i] = 1.0;
    }
    ocp->tf_lo = 0.0;
    ocp->tf_hi = INFINITY;
    ocp->t_scale = ocp->obj_scale = 1.0;
}

/* "name" or "kind[i]" for messages. */
static const char *label(const char *name, const char *kind, int i, char *buf, size_t size)
{
    if (name[0]) return name;
    snprintf(buf, size, "%s[%d]", kind, i);
    return buf;
}

static hgv_status check_sizes(const hgv_ocp *o, hgv_error *err)
{
    static const char *f = "hgv_ocp_check";
    if (o->nx < 1 || o->nu < 0 || o->nx + o->nu > HGV_JET_MAX)
        return hgv_error_set(err, HGV_ERR_INPUT, f,
                             "nx = %d, nu = %d: need nx >= 1, nu >= 0 and nx + nu <= %d", o->nx,
                             o->nu, HGV_JET_MAX);
    if (o->npath < 0 || o->npath > HGV_OCP_MAX_PATH)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "npath = %d is outside 0..%d", o->npath,
                             HGV_OCP_MAX_PATH);
    if (o->nend < 0 || o->nend > HGV_OCP_MAX_END)
        return hgv_error_set(err, HGV_ERR_INPUT, f, "nend = %d is outside 0..%d", o->nend,
                             HGV_OCP_MAX_END);
    if (!o->dynamics) return hgv_error_set(err, HGV_ERR_INPUT, f, "no dynamics function");
    if (o->nend > 0 && !o->endpoint)
        return hgv_error_set(err, HGV_ERR_INPUT, f,
                             "nend = %d end-point constraints but no endpoint function", o->nend);
    return HGV_OK;
}

/* lo <= hi, neither NaN. */
static hgv_status check_pair(double lo, double hi, const char *what, const char *who,
                             hgv_error *err)
{
    if (isnan(lo) || isnan(hi) || lo > hi)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_ocp_check",
                             "%s bounds of %s are [%g, %g]: need lo <= hi, no NaN", what, who, lo,
                             hi);
    return HGV_OK;
}

static hgv_status check_scale(double s, const char *what, const char *who, hgv_error *err)
{
    if (!(s > 0.0) || !isfinite(s))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_ocp_check",
                             "%s of %s is %g: scales must be positive and finite", what, who, s);
    return HGV_OK;
}

/* Path bounds and an end bound of state i must overlap. */
static hgv_status check_meet(double lo, double hi, double plo, double phi, const char *what,
                             const char *who, hgv_error *err)
{
    if (fmax(lo, plo) > fmin(hi, phi))
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_ocp_check",
                             "%s bounds [%g, %g] of %s do not meet its path bounds [%g, %g]", what,
                             lo, hi, who, plo, phi);
    return HGV_OK;
}

static hgv_status check_states(const hgv_ocp *o, hgv_error *err)
{
    char buf[32];
    hgv_status s = HGV_OK;
    for (int i = 0; i < o->nx && !s; i++) {
        const char *who = label(o->x_name[i], "x", i, buf, sizeof buf);
        s = check_pair(o->x_lo[i], o->x_hi[i], "path", who, err);
        if (!s) s = check_pair(o->x0_lo[i], o->x0_hi[i], "initial", who, err);
        if (!s) s = check_pair(o->xf_lo[i], o->xf_hi[i], "final", who, err);
        if (!s) s = check_meet(o->x0_lo[i], o->x0_hi[i], o->x_lo[i], o->x_hi[i], "initial", who, err);
        if (!s) s = check_meet(o->xf_lo[i], o->xf_hi[i], o->x_lo[i], o->x_hi[i], "final", who, err);
        if (!s) s = check_scale(o->x_scale[i], "x_scale", who, err);
    }
    for (int i = 0; i < o->nu && !s; i++) {
        const char *who = label(o->u_name[i], "u", i, buf, sizeof buf);
        s = check_pair(o->u_lo[i], o->u_hi[i], "control", who, err);
        if (!s) s = check_scale(o->u_scale[i], "u_scale", who, err);
    }
    return s;
}

static hgv_status check_functions(const hgv_ocp *o, hgv_error *err)
{
    char buf[32];
    hgv_status s = HGV_OK;
    for (int i = 0; i < o->npath && !s; i++) {
        const char *who = label(o->path_name[i], "path", i, buf, sizeof buf);
        s = check_pair(o->path_lo[i], o->path_hi[i], "path-constraint", who, err);
        if (!s) s = check_scale(o->path_scale[i], "path_scale", who, err);
    }
    for (int i = 0; i < o->nend && !s; i++) {
        const char *who = label(o->end_name[i], "end", i, buf, sizeof buf);
        s = check_pair(o->end_lo[i], o->end_hi[i], "end-point", who, err);
        if (!s) s = check_scale(o->end_scale[i], "end_scale", who, err);
    }
    return s;
}

static hgv_status check_time(const hgv_ocp *o, hgv_error *err)
{
    hgv_status s = check_pair(o->tf_lo, o->tf_hi, "final-time", "tf", err);
    if (!s && (o->tf_lo < 0.0 || !(o->tf_hi > 0.0)))
        s = hgv_error_set(err, HGV_ERR_INPUT, "hgv_ocp_check",
                          "final-time bounds [%g, %g] s: need tf_lo >= 0 and tf_hi > 0",
                          o->tf_lo, o->tf_hi);
    if (!s) s = check_scale(o->t_scale, "t_scale", "tf", err);
    if (!s) s = check_scale(o->obj_scale, "obj_scale", "the objective", err);
    return s;
}

hgv_status hgv_ocp_check(const hgv_ocp *ocp, hgv_error *err)
{
    if (!ocp) return hgv_error_set(err, HGV_ERR_INPUT, "hgv_ocp_check", "ocp is NULL");
    hgv_status s = check_sizes(ocp, err);
    if (!s) s = check_states(ocp, err);
    if (!s) s = check_functions(ocp, err);
    if (!s) s = check_time(ocp, err);
    return s;
}
