/* Legendre-Gauss-Radau points and Lagrange bases: the Radau transcription
 * (collocation.c), its interpolants (colloc_guess.c, mesh.c) and costates
 * (nlp.c). Points on [-1, 1]. */
#ifndef HGV_CORE_RADAU_H
#define HGV_CORE_RADAU_H

/* The d flipped Radau points s[0] = -1 < ... < s[d-1] < 1 (the roots of
 * P_{d-1} + P_d) and their quadrature weights w[d] (sum 2, exact for
 * polynomials of degree 2d - 2), 1 <= d <= HGV_RADAU_MAX_DEGREE. */
void hgv_radau_points(int d, double *s, double *w);

/* The n Lagrange basis polynomials through the distinct points s[n] at x:
 * their values (deriv 0) or first derivatives (deriv 1) into l[n]. */
void hgv_lagrange_basis(int n, const double *s, double x, int deriv, double *l);

/* Their integrals from s[0] to x into l[n] (exact: Radau quadrature of n
 * points on [s[0], x]). */
void hgv_lagrange_integral(int n, const double *s, double x, double *l);

#endif
