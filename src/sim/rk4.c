/* The classical fourth-order Runge-Kutta step. */
#include "sim/rk4.h"

int hgv_rk4_step(int n, hgv_rk4_rhs f, const void *ctx, double t, double dt, const double *y, double *yn)
{
    double k1[HGV_RK4_MAX_STATES];
    if (n < 1 || n > HGV_RK4_MAX_STATES || f(ctx, t, y, k1)) return 1;
    return hgv_rk4_step_from(n, f, ctx, t, dt, y, k1, yn);
}

int hgv_rk4_step_from(int n, hgv_rk4_rhs f, const void *ctx, double t, double dt, const double *y,
                      const double *k1, double *yn)
{
    double k2[HGV_RK4_MAX_STATES], k3[HGV_RK4_MAX_STATES], k4[HGV_RK4_MAX_STATES], tmp[HGV_RK4_MAX_STATES];
    if (n < 1 || n > HGV_RK4_MAX_STATES) return 1;
    for (int i = 0; i < n; i++)
        tmp[i] = y[i] + 0.5 * dt * k1[i];
    if (f(ctx, t + 0.5 * dt, tmp, k2)) return 1;
    for (int i = 0; i < n; i++)
        tmp[i] = y[i] + 0.5 * dt * k2[i];
    if (f(ctx, t + 0.5 * dt, tmp, k3)) return 1;
    for (int i = 0; i < n; i++)
        tmp[i] = y[i] + dt * k3[i];
    if (f(ctx, t + dt, tmp, k4)) return 1;
    for (int i = 0; i < n; i++)
        yn[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return 0;
}
