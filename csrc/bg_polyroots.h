/*
 * bg_polyroots.h -- all roots of a real polynomial of degree 1 .. BG_POLY_MAX_DEGREE (the
 * characteristic polynomials of n-degree-of-freedom linear models, degree 2n): a cold solver
 * (Francis double-shift QR on the balanced companion matrix, then Aberth-Ehrlich and
 * compensated-Horner Newton polishing), a warm-started variant for sweeps that is certified by
 * Weierstrass inclusion disks and falls back to the cold solver, batch and sweep drivers, and
 * the backward error of given roots.  Method, accuracy and references in bg_polyroots.c.
 * No allocation, no global state, thread-safe.  Part of bikegen's C sources (csrc/), plain C99.
 *
 * Conventions (those of bg_quartic_roots in bg_roots.h): coefficients highest power first,
 * p(s) = a[0] s^N + a[1] s^(N-1) + ... + a[N]; roots returned in re[], im[] sorted by real part,
 * then imaginary part (the order of bikegen.stability.roots and of the quartic), complex roots
 * in exact conjugate pairs (bit-identical real parts, opposite imaginary parts), real roots with
 * imaginary part +0.0.  The batch drivers write roots interleaved (re, im), the memory layout
 * of a complex128 array (n, N), as the generated batch kernels do.
 *
 * Status codes (bg_status.h): BG_STATUS_OK; BG_STATUS_NULL (a pointer is NULL),
 * BG_STATUS_SIZE (degree outside 1 .. BG_POLY_MAX_DEGREE, or n < 0), BG_STATUS_NONFINITE (a
 * coefficient is NaN or infinite), BG_STATUS_DOMAIN (a[0] == 0, or a root would overflow),
 * BG_STATUS_CONVERGENCE (the QR iteration did not converge: seen only for coefficient spreads
 * far beyond the solver's range, e.g. 4e14, 0, 1.8e211, 66, ..., 1).  On any
 * nonzero status the roots written are NaN.
 */
#ifndef BG_POLYROOTS_H
#define BG_POLYROOTS_H

#include <stdint.h>

#include "bg_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest degree accepted (the work arrays are sized by it, on the stack). */
#define BG_POLY_MAX_DEGREE 16

/* Roots of a[0] s^N + ... + a[N], N = degree, into re[0 .. N-1], im[0 .. N-1]. */
int bg_poly_roots(int degree, const double *a, double *re, double *im);

/* Same, warm-started from the roots re0[], im0[] of a neighbouring polynomial (the output of a
   previous call, e.g. at the previous speed of a sweep, or a prediction from several): refined
   by at most BG_POLY_WARM_PASSES simultaneous Aberth-Ehrlich steps with compensated residuals
   that keep its numbers of real roots and of conjugate pairs, and accepted only when the
   Weierstrass inclusion disks of the roots are pairwise disjoint (each then holds exactly one
   root, and a disk centred on the real axis a real root) and the last step is final to
   rounding (about 2 eps relative, by the cubic convergence of the step); otherwise, and when
   a[N] == 0, the polynomial is even or re0/im0 are not a valid conjugate-symmetric set, solved
   by bg_poly_roots.  Either way the result agrees with bg_poly_roots to rounding.  re0/im0 may
   be the same arrays as re/im.  *warm (may be NULL) is set to 1 when the warm start was
   accepted, else 0. */
int bg_poly_roots_warm(int degree, const double *a, const double *re0, const double *im0,
                       double *re, double *im, int *warm);

/* Aberth-Ehrlich passes a warm start may take before it falls back to the cold solver. */
#define BG_POLY_WARM_PASSES 4

/* n polynomials a (n, degree + 1), row-major, each solved by bg_poly_roots: roots interleaved
   into z (n, degree, 2).  status (n, may be NULL) gets each row's code; returns BG_STATUS_OK,
   the first nonzero row code, or an argument error (then nothing is written). */
int bg_poly_roots_many(int64_t n, int degree, const double *a, double *z, int *status);

/* n polynomials along a sweep (row k a neighbour of row k - 1): row 0 by bg_poly_roots, row k
   by bg_poly_roots_warm from row k - 1 (cold after a failed row).  Outputs and return value as
   bg_poly_roots_many; *n_warm (may be NULL) counts the rows whose warm start was accepted. */
int bg_poly_roots_sweep(int64_t n, int degree, const double *a, double *z, int *status,
                        int64_t *n_warm);

/* Backward error of each given root z_i = re[i] + i im[i] (count values, any count >= 1):
   berr[i] = |p(z_i)| / sum_k |a_k| |z_i|^(N-k), p(z_i) by compensated Horner (accurate to a
   few units in the last place of the value even when it cancels), after exact power-of-two
   scaling (and in 1 / z for |z| far beyond the roots' scale) so nothing overflows.  berr[i] is the
   smallest relative perturbation of the coefficients for which z_i is an exact root.  Returns
   BG_STATUS_OK, or NULL / SIZE / NONFINITE (a coefficient or root) / DOMAIN (a[0] == 0). */
int bg_poly_backward_error(int degree, const double *a, int count, const double *re,
                           const double *im, double *berr);

#ifdef __cplusplus
}
#endif

#endif /* BG_POLYROOTS_H */
