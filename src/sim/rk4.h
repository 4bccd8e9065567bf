/* Private to the simulators: one classical RK4 step over any right-hand
 * side, shared by the 3-DOF integrator (sim.c) and the paper's loop
 * (paper.c). */
#ifndef HGV_RK4_H
#define HGV_RK4_H

#define HGV_RK4_MAX_STATES 8

/* dy[n] = f(t, y[n]); non-zero when f cannot be evaluated there. */
typedef int (*hgv_rk4_rhs)(const void *ctx, double t, const double *y, double *dy);

/* yn = y + dt/6 (k1 + 2 k2 + 2 k3 + k4) for n <= HGV_RK4_MAX_STATES
 * states; y is untouched (yn may be y). Non-zero when a stage fails. Stack
 * memory only. */
int hgv_rk4_step(int n, hgv_rk4_rhs f, const void *ctx, double t, double dt, const double *y, double *yn);
/* The same step with k1 = f(t, y) already known (the same value bit for
 * bit, e.g. from the sample taken at (t, y)). */
int hgv_rk4_step_from(int n, hgv_rk4_rhs f, const void *ctx, double t, double dt, const double *y,
                      const double *k1, double *yn);

#endif
