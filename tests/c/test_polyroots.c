/* C test of the polynomial root finder (csrc/bg_polyroots.{h,c}).
 *
 * Checks, against roots known exactly: polynomials built from small integer and half-integer
 * roots and conjugate pairs (exact coefficients; each root to 1e-15 relative), the roots of
 * s^N - 1 (2e-15, the rounding of the reference's angles; tests/test_polyroots.py checks
 * 4e-16 against mpmath), exact zero roots, exact conjugacy and the (re, im) order, power-of-two
 * scaling bit for bit, the warm start and the sweep driver against cold solves (1e-14
 * relative), bad starts falling back, the backward error (0 at exact roots, the perturbation
 * of a moved root), and every error code with NaN outputs.  Prints "N passed, N failed".
 * Built with -std=c99 -Wall -Wextra -Werror -pedantic by `make test` (and under ASan + UBSan
 * and valgrind by `make sanitize`).
 */
#include "bg_polyroots.h"

#include <math.h>
#include <stdio.h>

#include "check.h"

#define MAXD BG_POLY_MAX_DEGREE

/* Coefficients (highest first) of prod (s - r_k) over real roots and over pairs u +- i v. */
static int build(int nr, const double *xr, int nc, const double *u, const double *v, double *a)
{
    int d = 0, i, k;
    a[0] = 1.0;
    for (k = 0; k < nr; ++k) {                    /* times (s - x) */
        a[d + 1] = 0.0;
        for (i = d + 1; i >= 1; --i) a[i] -= xr[k] * a[i - 1];
        ++d;
    }
    for (k = 0; k < nc; ++k) {                    /* times (s^2 - 2u s + u^2 + v^2) */
        double p = -2.0 * u[k], q = u[k] * u[k] + v[k] * v[k];
        a[d + 1] = 0.0;
        a[d + 2] = 0.0;
        for (i = d + 2; i >= 2; --i) a[i] += p * a[i - 1] + q * a[i - 2];
        a[1] += p * a[0];
        d += 2;
    }
    return d;
}

/* The nearest computed root to x + i y, relative distance. */
static double nearest(int d, const double *re, const double *im, double x, double y)
{
    double best = INFINITY;
    int i;
    for (i = 0; i < d; ++i) {
        double e = hypot(re[i] - x, im[i] - y);
        if (e < best) best = e;
    }
    return best / hypot(x, y);
}

static int ordered_and_conjugate(int d, const double *re, const double *im)
{
    int i, j;
    for (i = 1; i < d; ++i)
        if (re[i] < re[i - 1] || (re[i] == re[i - 1] && im[i] < im[i - 1])) return 0;
    for (i = 0; i < d; ++i) {
        int found = 0;
        if (im[i] == 0.0) {
            if (signbit(im[i])) return 0;
            continue;
        }
        for (j = 0; j < d; ++j) found |= (re[j] == re[i] && im[j] == -im[i]);
        if (!found) return 0;
    }
    return 1;
}

static void known_roots(void)
{
    /* degree 1 .. 8: real roots from the list, then pairs */
    static const double xr[8] = {-3.0, 0.5, 2.0, -1.5, 4.0, -0.25, 1.0, -6.0};
    static const double u[4] = {-1.0, 0.5, -2.0, 3.0}, v[4] = {2.0, 1.5, 0.5, 1.0};
    double a[MAXD + 1], re[MAXD], im[MAXD];
    char label[80];
    int nr, nc, k;
    for (nc = 0; nc <= 4; ++nc) {
        for (nr = 0; nr + 2 * nc <= 8; ++nr) {
            int d = build(nr, xr, nc, u, v, a);
            if (d == 0) continue;
            sprintf(label, "known roots %d real %d pairs: status", nr, nc);
            check(bg_poly_roots(d, a, re, im) == BG_STATUS_OK, label, 0, 0);
            sprintf(label, "known roots %d real %d pairs: order and conjugacy", nr, nc);
            check(ordered_and_conjugate(d, re, im), label, 0, 0);
            for (k = 0; k < nr; ++k) {
                double e = nearest(d, re, im, xr[k], 0.0);
                sprintf(label, "known roots %d real %d pairs: real root %g", nr, nc, xr[k]);
                check(e <= 1e-15, label, e, 1e-15);
            }
            for (k = 0; k < nc; ++k) {
                double e = nearest(d, re, im, u[k], v[k]);
                sprintf(label, "known roots %d real %d pairs: pair %g+%gi", nr, nc, u[k], v[k]);
                check(e <= 1e-15, label, e, 1e-15);
            }
        }
    }
}

static void roots_of_unity(void)
{
    double a[MAXD + 1], re[MAXD], im[MAXD];
    char label[80];
    int d, k;
    const double pi = 3.14159265358979323846;
    for (d = 1; d <= MAXD; ++d) {
        for (k = 0; k <= d; ++k) a[k] = 0.0;
        a[0] = 1.0;
        a[d] = -1.0;
        sprintf(label, "s^%d - 1 status", d);
        check(bg_poly_roots(d, a, re, im) == BG_STATUS_OK, label, 0, 0);
        for (k = 0; k < d; ++k) {
            double e = nearest(d, re, im, cos(2.0 * pi * k / d), sin(2.0 * pi * k / d));
            sprintf(label, "s^%d - 1 root %d", d, k);
            check(e <= 2e-15, label, e, 2e-15);     /* the reference's angle is rounded */
        }
    }
}

static void zeros_and_scaling(void)
{
    static const double xr[3] = {-2.0, 0.75, 5.0}, u[1] = {-0.5}, v[1] = {3.0};
    double a[MAXD + 1], b[MAXD + 1], re[MAXD], im[MAXD], re2[MAXD], im2[MAXD];
    int d = build(3, xr, 1, u, v, a), k, same = 1, zeros = 0;
    a[d + 1] = 0.0;                       /* times s^2: two exact zero roots */
    a[d + 2] = 0.0;
    check(bg_poly_roots(d + 2, a, re, im) == BG_STATUS_OK, "zero roots status", 0, 0);
    for (k = 0; k < d + 2; ++k) zeros += (re[k] == 0.0 && im[k] == 0.0);
    check(zeros == 2, "two exact zero roots", zeros, 2);
    check(ordered_and_conjugate(d + 2, re, im), "zero roots in order", 0, 0);
    for (k = 0; k <= d; ++k) b[k] = ldexp(a[k], 300);
    bg_poly_roots(d, a, re, im);
    bg_poly_roots(d, b, re2, im2);
    for (k = 0; k < d; ++k) same &= (re[k] == re2[k] && im[k] == im2[k]);
    check(same, "coefficients times 2^300: roots bit for bit", 0, 0);
    for (k = 0; k <= d; ++k) b[k] = ldexp(a[k], -10 * k);        /* roots times 2^-10 */
    bg_poly_roots(d, b, re2, im2);
    same = 1;
    for (k = 0; k < d; ++k) same &= (re2[k] == ldexp(re[k], -10) && im2[k] == ldexp(im[k], -10));
    check(same, "s scaled by 2^10: roots scale exactly", 0, 0);
}

/* det(M s^2 + v C1 s + K0 + v^2 K2) of a fixed 3-DOF model, closed form of the 3 x 3
   determinant with quadratic entries (highest power first). */
static void model_polynomial(double v, double a[7])
{
    static const double M[9] = {4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0};
    static const double C1[9] = {0.3, 1.1, -0.4, -0.9, 0.2, 0.7, 0.5, -0.6, 0.1};
    static const double K0[9] = {-2.0, 0.4, 0.1, 0.3, 5.0, -0.5, 0.2, 0.1, 1.5};
    static const double K2[9] = {0.0, 0.8, 0.0, 0.1, 1.2, 0.3, 0.0, 0.4, 0.9};
    static const int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    int p, i, k, j;
    for (k = 0; k < 7; ++k) a[k] = 0.0;
    for (p = 0; p < 6; ++p) {
        double t[7] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, sign = p < 3 ? 1.0 : -1.0;
        int deg = 0;
        for (i = 0; i < 3; ++i) {
            int e = 3 * i + perm[p][i];
            double q[3] = {M[e], v * C1[e], K0[e] + v * v * K2[e]}, r[7] = {0, 0, 0, 0, 0, 0, 0};
            for (k = 0; k <= deg; ++k)
                for (j = 0; j < 3; ++j) r[k + j] += t[k] * q[j];
            deg += 2;
            for (k = 0; k <= deg; ++k) t[k] = r[k];
        }
        for (k = 0; k < 7; ++k) a[k] += sign * t[k];
    }
}

static void warm_and_sweep(void)
{
    enum { NV = 200 };
    static double a[NV * 7], z[NV * 12];
    double re[6], im[6], rew[6], imw[6], worst = 0.0;
    int status[NV], k, i, warm, same_split = 1;
    int64_t n_warm = -1;
    for (k = 0; k < NV; ++k) model_polynomial(10.0 * k / (NV - 1), a + 7 * k);
    check(bg_poly_roots_sweep(NV, 6, a, z, status, &n_warm) == BG_STATUS_OK, "sweep status", 0, 0);
    check(n_warm >= NV * 9 / 10, "sweep: warm starts accepted on >= 90 % of rows",
          (double)n_warm, NV * 0.9);
    for (k = 0; k < NV; ++k) {
        bg_poly_roots(6, a + 7 * k, re, im);
        for (i = 0; i < 6; ++i) {
            double e = hypot(z[12 * k + 2 * i] - re[i], z[12 * k + 2 * i + 1] - im[i]) /
                       hypot(re[i], im[i]);
            if (e > worst) worst = e;
            same_split &= ((z[12 * k + 2 * i + 1] == 0.0) == (im[i] == 0.0));
        }
    }
    check(worst <= 1e-14, "sweep equals cold solves (relative)", worst, 1e-14);
    check(same_split, "sweep keeps the cold solves' real/complex split", 0, 0);

    /* warm from the exact roots: accepted; from a bad start: the cold result */
    bg_poly_roots(6, a + 7 * 50, re, im);
    for (i = 0; i < 6; ++i) { rew[i] = re[i]; imw[i] = im[i]; }
    check(bg_poly_roots_warm(6, a + 7 * 50, rew, imw, rew, imw, &warm) == BG_STATUS_OK,
          "warm in place status", 0, 0);
    check(warm == 1, "warm start from the roots accepted", warm, 1);
    worst = 0.0;
    for (i = 0; i < 6; ++i) {
        double e = hypot(rew[i] - re[i], imw[i] - im[i]) / hypot(re[i], im[i]);
        if (e > worst) worst = e;
    }
    check(worst <= 1e-15, "warm start from the roots: unchanged", worst, 1e-15);
    for (i = 0; i < 6; ++i) { rew[i] = (double)i; imw[i] = (i == 2) ? 1.0 : 0.0; }
    check(bg_poly_roots_warm(6, a + 7 * 50, rew, imw, rew, imw, &warm) == BG_STATUS_OK,
          "bad warm start status", 0, 0);
    check(warm == 0, "non-conjugate start refused", warm, 0);
    worst = 0.0;
    for (i = 0; i < 6; ++i) {
        double e = hypot(rew[i] - re[i], imw[i] - im[i]) / hypot(re[i], im[i]);
        if (e > worst) worst = e;
    }
    check(worst <= 1e-15, "bad warm start gives the cold roots", worst, 1e-15);
}

static void backward_error(void)
{
    static const double xr[2] = {1.0, -2.0}, u[2] = {0.5, -1.0}, v[2] = {1.0, 0.25};
    double a[MAXD + 1], re[MAXD], im[MAXD], berr[MAXD], zr = 1.0 + 1e-10, zi = 0.0, e;
    int d = build(2, xr, 2, u, v, a), k;
    bg_poly_roots(d, a, re, im);
    check(bg_poly_backward_error(d, a, d, re, im, berr) == BG_STATUS_OK, "berr status", 0, 0);
    for (k = 0; k < d; ++k) check(berr[k] <= 2e-16, "berr of computed roots", berr[k], 2e-16);
    /* p(1 + h) = h p'(1) + O(h^2), sum |a_k| = value of |a| at 1 */
    bg_poly_backward_error(d, a, 1, &zr, &zi, &e);
    {
        double dp = 0.0, s = 0.0, pv = a[0];
        for (k = 1; k <= d; ++k) { dp = dp * 1.0 + pv; pv = pv * 1.0 + a[k]; }
        for (k = 0; k <= d; ++k) s += fabs(a[k]);
        check(fabs(e - 1e-10 * fabs(dp) / s) <= 1e-5 * e, "berr of a root moved by 1e-10",
              e, 1e-10 * fabs(dp) / s);
    }
}

static void errors(void)
{
    double a[4] = {1.0, -6.0, 11.0, -6.0}, re[3], im[3], z[6], berr[1];
    int st[2], k, nan_out = 1;
    int64_t nw;
    check(bg_poly_roots(3, 0, re, im) == BG_STATUS_NULL, "NULL coefficients", 0, 0);
    check(bg_poly_roots(3, a, 0, im) == BG_STATUS_NULL, "NULL roots", 0, 0);
    check(bg_poly_roots(0, a, re, im) == BG_STATUS_SIZE, "degree 0", 0, 0);
    check(bg_poly_roots(MAXD + 1, a, re, im) == BG_STATUS_SIZE, "degree too large", 0, 0);
    a[2] = NAN;
    check(bg_poly_roots(3, a, re, im) == BG_STATUS_NONFINITE, "NaN coefficient", 0, 0);
    for (k = 0; k < 3; ++k) nan_out &= (isnan(re[k]) && isnan(im[k]));
    check(nan_out, "NaN roots on error", 0, 0);
    a[2] = INFINITY;
    check(bg_poly_roots(3, a, re, im) == BG_STATUS_NONFINITE, "infinite coefficient", 0, 0);
    a[2] = 11.0;
    a[0] = 0.0;
    check(bg_poly_roots(3, a, re, im) == BG_STATUS_DOMAIN, "zero leading coefficient", 0, 0);
    check(bg_poly_roots_warm(3, a, re, im, re, im, 0) == BG_STATUS_DOMAIN,
          "warm: zero leading coefficient", 0, 0);
    a[0] = 1e-300;                          /* roots near 1e300: overflow when scaled back */
    a[1] = -1.0;
    a[2] = 0.0;
    a[3] = 0.0;
    check(bg_poly_roots(3, a, re, im) == BG_STATUS_OK, "roots near 1e300 status", 0, 0);
    a[0] = 4.9e-324;                        /* a root near 2e323 overflows */
    check(bg_poly_roots(3, a, re, im) == BG_STATUS_DOMAIN, "overflowing root", 0, 0);
    a[0] = 1.0; a[1] = -6.0; a[2] = 11.0; a[3] = -6.0;
    check(bg_poly_roots_many(-1, 3, a, z, st) == BG_STATUS_SIZE, "many: n < 0", 0, 0);
    check(bg_poly_roots_sweep(1, 3, a, 0, st, &nw) == BG_STATUS_NULL, "sweep: NULL z", 0, 0);
    check(bg_poly_roots_many(1, 3, a, z, st) == BG_STATUS_OK && st[0] == 0, "many: one row", 0, 0);
    check(fabs(z[0] - 1.0) <= 1e-15 && fabs(z[2] - 2.0) <= 1e-15 && fabs(z[4] - 3.0) <= 3e-15,
          "many: roots 1, 2, 3 interleaved", z[4], 3.0);
    check(bg_poly_backward_error(3, a, 0, re, im, berr) == BG_STATUS_SIZE, "berr: count 0", 0, 0);
}

int main(void)
{
    known_roots();
    roots_of_unity();
    zeros_and_scaling();
    warm_and_sweep();
    backward_error();
    errors();
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
