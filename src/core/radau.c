/* Legendre-Gauss-Radau points (Newton on P_{d-1} + P_d from the
 * Chebyshev-Gauss-Radau points, once per process) and Lagrange bases in
 * product form. */
#include "core/radau.h"
#include "hgvopt/ocp.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

/* P_n(x) into *p and P_{n-1}(x) into *q (n >= 1), by the three-term recurrence. */
static void legendre(int n, double x, double *p, double *q)
{
    double a = 1.0, b = x; /* P_0, P_1 */
    for (int k = 1; k < n; k++) {
        double c = ((2 * k + 1) * x * b - k * a) / (k + 1);
        a = b, b = c;
    }
    *p = b, *q = a;
}

/* The d points and weights of one degree, by Newton from the
 * Chebyshev-Gauss-Radau points. */
static void compute_points(int d, double *s, double *w)
{
    s[0] = -1.0;
    w[0] = 2.0 / ((double)d * d);
    for (int j = 1; j < d; j++) {
        double x = -cos(2.0 * M_PI * j / (2 * d - 1));
        for (int it = 0; it < 100; it++) {
            double pd, pd1, pd2; /* P_d, P_{d-1}, P_{d-2} at x (d >= 2 here) */
            legendre(d, x, &pd, &pd1);
            legendre(d - 1, x, &pd1, &pd2);
            /* P_n' = n (x P_n - P_{n-1}) / (x^2 - 1) */
            double dq = ((d - 1) * (x * pd1 - pd2) + d * (x * pd - pd1)) / (x * x - 1.0);
            double dx = (pd1 + pd) / dq;
            x -= dx;
            if (fabs(dx) < 1e-15) break;
        }
        double pd, pd1;
        legendre(d, x, &pd, &pd1); /* pd1 = P_{d-1}(x) */
        s[j] = x;
        w[j] = (1.0 - x) / ((double)d * d * pd1 * pd1);
    }
}

/* Every degree's points and weights, found once per process: the
 * interpolants ask for them at every step of a recheck. */
static double table_s[HGV_RADAU_MAX_DEGREE + 1][HGV_RADAU_MAX_DEGREE];
static double table_w[HGV_RADAU_MAX_DEGREE + 1][HGV_RADAU_MAX_DEGREE];
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static void fill_table(void)
{
    for (int d = 1; d <= HGV_RADAU_MAX_DEGREE; d++) compute_points(d, table_s[d], table_w[d]);
}

void hgv_radau_points(int d, double *s, double *w)
{
    pthread_once(&table_once, fill_table);
    memcpy(s, table_s[d], sizeof(double) * (size_t)d);
    memcpy(w, table_w[d], sizeof(double) * (size_t)d);
}

void hgv_lagrange_basis(int n, const double *s, double x, int deriv, double *l)
{
    for (int j = 0; j < n; j++) {
        double v = 0.0;
        if (!deriv) {
            v = 1.0;
            for (int m = 0; m < n; m++)
                if (m != j) v *= (x - s[m]) / (s[j] - s[m]);
        } else {
            for (int m = 0; m < n; m++) { /* d/dx of the product: one factor differentiated at a time */
                if (m == j) continue;
                double t = 1.0 / (s[j] - s[m]);
                for (int q = 0; q < n; q++)
                    if (q != j && q != m) t *= (x - s[q]) / (s[j] - s[q]);
                v += t;
            }
        }
        l[j] = v;
    }
}

void hgv_lagrange_integral(int n, const double *s, double x, double *l)
{
    double r[HGV_RADAU_MAX_DEGREE], w[HGV_RADAU_MAX_DEGREE], b[HGV_RADAU_MAX_DEGREE];
    double half = 0.5 * (x - s[0]);
    hgv_radau_points(n, r, w);
    for (int j = 0; j < n; j++) l[j] = 0.0;
    for (int q = 0; q < n; q++) {
        hgv_lagrange_basis(n, s, s[0] + (r[q] + 1.0) * half, 0, b);
        for (int j = 0; j < n; j++) l[j] += w[q] * half * b[j];
    }
}
