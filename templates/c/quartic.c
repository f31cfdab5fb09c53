/*
 * bg_quartic_roots: fast, accurate roots of a real quartic polynomial.
 *
 * Plain C99, self-contained (only <math.h>), no allocation, no global mutable
 * state; every symbol is static and prefixed bg_.  Pasted verbatim into
 * generated C files.
 *
 * Method
 * ------
 * 1. Validation: all five coefficients must be finite and a[0] != 0.
 * 2. Normalisation (exact): divide by a[0] and substitute s = 2^k t, with the
 *    integer k chosen from the coefficient exponents so that the monic
 *    polynomial t^4 + A t^3 + B t^2 + C t + D has |A|,|B|,|C|,|D| < 1 and at
 *    least one of |A|,|B|^(1/2),|C|^(1/3),|D|^(1/4) >= 1/64.  Scaling by a
 *    power of two is exact, so the results are exactly invariant under
 *    power-of-two scalings of the coefficients or of the variable, and all
 *    thresholds below are absolute numbers of order one.
 * 3. Exact structure is kept exactly:
 *      D == 0          -> root 0 exactly, remaining cubic (C == 0: a second 0
 *                         and a quadratic).  The cubic is split as
 *                         (t - rho)(t^2 + e1 t + e0), rho its largest real
 *                         root, refined by Newton on (rho, e1, e0).
 *      A == C == 0     -> biquadratic (the v = 0 case of the bicycle): roots
 *                         come out as exact +-x / +-conj(x) sets.
 * 4. General case: factor into two real quadratics
 *        (t^2 + al1 t + be1)(t^2 + al2 t + be2)
 *    by Ferrari's method on the non-depressed quartic: phi = be1 + be2 is the
 *    largest real root of the resolvent cubic
 *        phi^3 - B phi^2 + (AC - 4D) phi + (4BD - A^2 D - C^2) = 0,
 *    which always yields a real factorisation (it is the only real one when
 *    there are complex roots; with four real roots it pairs roots so that the
 *    two pairs' sums are farthest apart).  The cubic is solved in closed form
 *    (Cardano with cancellation-free cube root, or the trigonometric form)
 *    and polished by one guarded Newton step.  The factor coefficients use
 *    m^2 = A^2/4 - B + phi, n^2 = phi^2/4 - D, mn = (A phi - 2C)/4, taking m
 *    or n from its square, whichever is better conditioned, and the smaller
 *    constant term as D / (larger one) so that be1*be2 = D holds closely.
 * 5. The four factor coefficients are refined by Newton's method on the
 *    coefficient-matching equations
 *        al1+al2 = A, be1+be2+al1*al2 = B, al1*be2+al2*be1 = C, be1*be2 = D
 *    (closed-form inverse of the 4x4 Jacobian, whose determinant is the
 *    resultant of the two quadratics), as in Strobach (2010) and Flocke
 *    (2015) / Orellana & De Michele (2020).  The residual is measured
 *    componentwise relative to the size of the terms in each equation; a step
 *    is kept only if it lowers that residual, so the iteration can never make
 *    the factorisation worse (this is what keeps near-multiple and exactly
 *    multiple roots well behaved when the Jacobian is singular).  Normally one
 *    step reaches rounding level.
 * 6. With four real roots, if the chosen pairing splits two close roots
 *    between the factors (small resultant) the roots are re-paired into the
 *    best-conditioned pairing and refined again.
 * 7. Each quadratic is solved without cancellation: real roots
 *    q = -(p + sign(p) sqrt(p^2 - 4c))/2 and c/q; complex roots -p/2 +- i w.
 * 8. Results are scaled back by 2^k (exact) and sorted by real part, ties by
 *    imaginary part.
 *
 * Guarantees (measured with a separate harness against mpmath, see the
 * project's notes):
 *  - well-separated roots: relative error of every root ~1e-15 (<= 1e-12);
 *  - near-multiple / multiple roots, where the roots are intrinsically
 *    ill-conditioned: small backward error, |p(z)| / sum|a_i||z|^i <~ 1e-15;
 *  - never NaN or inf for finite input with a[0] != 0, unless a root's
 *    magnitude exceeds DBL_MAX (possible only if coefficient ratios are near
 *    the overflow threshold): then the return code is 3 and NaN is written;
 *  - complex-conjugate pairs have bit-identical real parts and exactly
 *    opposite imaginary parts; real roots have imaginary part exactly +0.0.
 *
 * References
 *  - P. Strobach, "The fast quartic solver", J. Comput. Appl. Math. 234
 *    (2010) 3007-3024.
 *  - A. G. Flocke, "Algorithm 954: An accurate and efficient cubic and
 *    quartic equation solver for physical applications", ACM TOMS 41 (2015).
 *  - A. G. Orellana, C. De Michele, "Algorithm 1010: Boosting efficiency in
 *    solving quartic equations with no compromise in accuracy", ACM TOMS 46
 *    (2020).
 *
 * Entry point:
 *   static int bg_quartic_roots(const double a[5], double re[4], double im[4]);
 *   Roots of a[0] s^4 + a[1] s^3 + a[2] s^2 + a[3] s + a[4].
 *   Returns 0 on success; 1 if a[0] == 0; 2 if a coefficient is not finite;
 *   3 if a root overflows the double range.  On failure re/im are NaN.
 */

#include <math.h>

/* ---------------------------------------------------------------- helpers */

typedef union { double d; unsigned long long u; } bg_qr_bits_;

/* floor(log2(|x|)) for finite nonzero x (also subnormal). */
static inline int bg_qr_ilogb_(double x)
{
    bg_qr_bits_ v;
    int e;
    v.d = x;
    e = (int)((v.u >> 52) & 0x7ffu);
    if (e == 0) {
        v.d = x * 0x1p54;
        e = (int)((v.u >> 52) & 0x7ffu) - 54;
    }
    return e - 1023;
}

/* x * 2^n, exact unless the result is subnormal / overflows. */
static inline double bg_qr_scale2_(double x, int n)
{
    if (n >= -1022 && n <= 1023) {
        bg_qr_bits_ v;
        v.u = (unsigned long long)(n + 1023) << 52;
        return x * v.d;
    }
    return ldexp(x, n);
}

static inline int bg_qr_ceildiv_(int n, int d)
{
    return n >= 0 ? (n + d - 1) / d : -((-n) / d);
}

/* Roots of t^2 + p t + c (p, c of moderate size). */
static inline void bg_qr_quad_(double p, double c, double *r1, double *i1,
                               double *r2, double *i2)
{
    double disc = p * p - 4.0 * c;
    if (disc >= 0.0) {
        double q = -0.5 * (p + copysign(sqrt(disc), p));
        *r1 = q;
        *r2 = (q != 0.0) ? c / q : 0.0;
        *i1 = 0.0;
        *i2 = 0.0;
    } else {
        double w = 0.5 * sqrt(-disc);
        *r1 = -0.5 * p;
        *r2 = *r1;
        *i1 = -w;
        *i2 = w;
    }
}

/* Approximate reciprocal of s >= 0 as a power of two (within a factor 2);
   used only for weighting residuals.  Returns 1 for s == 0. */
static inline double bg_qr_inv2_(double s)
{
    bg_qr_bits_ v;
    unsigned long long e;
    v.d = s;
    e = (v.u >> 52) & 0x7ffu;
    if (e == 0) return s == 0.0 ? 1.0 : 0x1p1000;
    if (e >= 2046) return 0x1p-1000;
    v.u = (2046u - e) << 52;
    return v.d;
}

/* One guarded Newton step for a root of x^3 + c2 x^2 + c1 x + c0. */
static inline double bg_qr_cubic_polish_(double x, double c2, double c1, double c0)
{
    double f = ((x + c2) * x + c1) * x + c0;
    double df = (3.0 * x + 2.0 * c2) * x + c1;
    if (df != 0.0) {
        double dx = f / df;
        if (fabs(dx) <= 1e-3 * (1.0 + fabs(x)))
            x -= dx;
    }
    return x;
}

/* Real roots of x^3 + c2 x^2 + c1 x + c0 (coefficients of moderate size):
   returns 1 (r[0] the only real root) or 3 (r[0] >= r[1] >= r[2]). */
static inline int bg_qr_cubic_(double c2, double c1, double c0, double r[3])
{
    double s = c2 * (1.0 / 3.0);
    double P3 = (c1 - c2 * s) * (1.0 / 3.0);          /* P/3 */
    double Q2 = 0.5 * (c0 - s * c1) + s * s * s;      /* Q/2 */
    double disc = Q2 * Q2 + P3 * P3 * P3;
    if (disc <= 0.0) {
        /* three real roots: z_k = 2 rho cos((theta - 2 pi k)/3),
           cos(theta) = -Q2/rho^3 */
        double rho = sqrt(-P3);
        double z0 = 0.0, z1 = 0.0, z2 = 0.0;
        if (rho > 0.0) {
            double ct = -Q2 / (rho * rho * rho), cs, sn;
            if (ct > 1.0) ct = 1.0;
            if (ct < -1.0) ct = -1.0;
            cs = cos(acos(ct) * (1.0 / 3.0));     /* in [1/2, 1] */
            sn = sqrt(fabs(1.0 - cs * cs)) * 1.73205080756887729353;
            z0 = 2.0 * rho * cs;
            z1 = rho * (sn - cs);
            z2 = -rho * (sn + cs);
        }
        r[0] = bg_qr_cubic_polish_(z0 - s, c2, c1, c0);
        r[1] = bg_qr_cubic_polish_(z1 - s, c2, c1, c0);
        r[2] = bg_qr_cubic_polish_(z2 - s, c2, c1, c0);
        return 3;
    } else {
        double T = -Q2 - copysign(sqrt(disc), Q2);
        double u = cbrt(T);
        double z = (u != 0.0) ? u - P3 / u : 0.0;
        r[0] = bg_qr_cubic_polish_(z - s, c2, c1, c0);
        return 1;
    }
}

/* Weighted residual of the quartic factorisation. */
static inline double bg_qr_res4_(const double x[4], const double c[4],
                                 const double w[4], double F[4])
{
    F[0] = x[0] + x[2] - c[0];
    F[1] = x[1] + x[3] + x[0] * x[2] - c[1];
    F[2] = x[0] * x[3] + x[2] * x[1] - c[2];
    F[3] = x[1] * x[3] - c[3];
    return fabs(F[0]) * w[0] + fabs(F[1]) * w[1] + fabs(F[2]) * w[2]
         + fabs(F[3]) * w[3];
}

/* Newton refinement of (t^2 + x0 t + x1)(t^2 + x2 t + x3) = t^4 + c0 t^3 +
   c1 t^2 + c2 t + c3.  Returns the |resultant| of the final factors. */
static inline double bg_qr_newton4_(double x[4], const double c[4])
{
    double w[4], F[4], xn[4], Fn[4], e, en, da, db;
    int it;
    /* weights: 1 / (size of the terms of each equation) */
    {
        double s0 = fabs(x[0]) + fabs(x[2]) + fabs(c[0]);
        double s1 = fabs(x[1]) + fabs(x[3]) + fabs(x[0] * x[2]) + fabs(c[1]);
        double s2 = fabs(x[0] * x[3]) + fabs(x[2] * x[1]) + fabs(c[2]);
        double s3 = fabs(x[1] * x[3]) + fabs(c[3]);
        w[0] = bg_qr_inv2_(s0);
        w[1] = bg_qr_inv2_(s1);
        w[2] = bg_qr_inv2_(s2);
        w[3] = bg_qr_inv2_(s3);
    }
    e = bg_qr_res4_(x, c, w, F);
    for (it = 0; it < 8 && e > 2e-15; ++it) {
        double g = x[0] * x[3] - x[2] * x[1];
        double det, Wv, T, inv;
        da = x[0] - x[2];
        db = x[1] - x[3];
        det = db * db + da * g;
        if (det == 0.0)
            break;
        inv = 1.0 / det;
        Wv = F[0] * g + F[1] * db - F[2] * da;
        T = -g * F[1] - db * F[2] + da * F[3];
        xn[0] = x[0] - (F[0] * (x[0] * g + x[1] * db) + T) * inv;
        xn[1] = x[1] - (x[1] * Wv + F[3] * (x[0] * da - db)) * inv;
        xn[2] = x[2] + (F[0] * (x[2] * g + x[3] * db) + T) * inv;
        xn[3] = x[3] + (x[3] * Wv - F[3] * (db - x[2] * da)) * inv;
        en = bg_qr_res4_(xn, c, w, Fn);
        if (!(en < e))
            break;
        x[0] = xn[0]; x[1] = xn[1]; x[2] = xn[2]; x[3] = xn[3];
        F[0] = Fn[0]; F[1] = Fn[1]; F[2] = Fn[2]; F[3] = Fn[3];
        e = en;
    }
    da = x[0] - x[2];
    db = x[1] - x[3];
    return fabs(db * db + da * (x[0] * x[3] - x[2] * x[1]));
}

/* Roots of t^3 + A t^2 + B t + C, C != 0: (t - rho)(t^2 + e1 t + e0). */
static inline void bg_qr_cubic_roots_(double A, double B, double C,
                                      double re[3], double im[3])
{
    double rr[3], r;
    if (bg_qr_cubic_(A, B, C, rr) == 3 && rr[0] - rr[1] < rr[1] - rr[2])
        r = rr[2];                     /* most isolated real root */
    else
        r = rr[0];
    double e1 = A + r;
    double e0 = (r != 0.0) ? -C / r : B + r * e1;
    double w1, w2, w3, G1, G2, G3, e;
    int it;
    {
        double s1 = fabs(e1) + fabs(r) + fabs(A);
        double s2 = fabs(e0) + fabs(r * e1) + fabs(B);
        double s3 = fabs(r * e0) + fabs(C);
        w1 = bg_qr_inv2_(s1);
        w2 = bg_qr_inv2_(s2);
        w3 = bg_qr_inv2_(s3);
    }
    G1 = e1 - r - A;
    G2 = e0 - r * e1 - B;
    G3 = -r * e0 - C;
    e = fabs(G1) * w1 + fabs(G2) * w2 + fabs(G3) * w3;
    for (it = 0; it < 8 && e > 2e-15; ++it) {
        double Qr = (r + e1) * r + e0;
        double inv, x0, x1, x2, rn, e1n, e0n, H1, H2, H3, en;
        if (Qr == 0.0)
            break;
        inv = 1.0 / Qr;
        x0 = (G1 * r + G2) * r + G3;
        x1 = x0 - G1 * Qr;
        x2 = -e0 * (G1 * r + G2) + G3 * (e1 + r);
        rn = r + x0 * inv;
        e1n = e1 + x1 * inv;
        e0n = e0 + x2 * inv;
        H1 = e1n - rn - A;
        H2 = e0n - rn * e1n - B;
        H3 = -rn * e0n - C;
        en = fabs(H1) * w1 + fabs(H2) * w2 + fabs(H3) * w3;
        if (!(en < e))
            break;
        r = rn; e1 = e1n; e0 = e0n;
        G1 = H1; G2 = H2; G3 = H3;
        e = en;
    }
    re[0] = r;
    im[0] = 0.0;
    bg_qr_quad_(e1, e0, &re[1], &im[1], &re[2], &im[2]);
}

/* Roots of t^4 + A t^3 + B t^2 + C t + D, D != 0, not (A == 0 and C == 0). */
static inline void bg_qr_general_(double A, double B, double C, double D,
                                  double re[4], double im[4])
{
    double c[4];
    double x[4];
    double phis[3], hA = 0.5 * A, ebest = 0.0;
    double res;
    int nphi, j;
    c[0] = A; c[1] = B; c[2] = C; c[3] = D;

    nphi = bg_qr_cubic_(-B, A * C - 4.0 * D, D * (4.0 * B - A * A) - C * C, phis);
    /* every real resolvent root gives a candidate factorisation; keep the one
       with the smallest weighted residual (rounding can make a complex pair
       of resolvent roots look real, so "largest root" alone is not safe) */
    for (j = 0; j < nphi; ++j) {
        double phi = phis[j], y[4], F[4], w[4], e;
        double m2 = hA * hA - B + phi;
        double n2 = 0.25 * phi * phi - D;
        double mn = 0.25 * (A * phi - 2.0 * C);
        double m, n, bp, bm;
        if (m2 < 0.0) m2 = 0.0;
        if (n2 < 0.0) n2 = 0.0;
        /* m or n from its square, whichever has less relative cancellation */
        if (m2 * (0.25 * phi * phi + fabs(D)) >= n2 * (hA * hA + fabs(B) + fabs(phi))) {
            m = sqrt(m2);
            n = (m > 0.0) ? mn / m : sqrt(n2);
        } else {
            n = sqrt(n2);
            m = (n > 0.0) ? mn / n : sqrt(m2);
        }
        bp = 0.5 * phi + n;
        bm = 0.5 * phi - n;
        if (fabs(bp) >= fabs(bm)) {
            if (bp != 0.0) bm = D / bp;
        } else {
            bp = D / bm;
        }
        y[0] = hA + m; y[1] = bp;
        y[2] = hA - m; y[3] = bm;
        if (nphi == 1) {
            x[0] = y[0]; x[1] = y[1]; x[2] = y[2]; x[3] = y[3];
            break;
        }
        w[0] = bg_qr_inv2_(fabs(y[0]) + fabs(y[2]) + fabs(A));
        w[1] = bg_qr_inv2_(fabs(y[1]) + fabs(y[3]) + fabs(y[0] * y[2]) + fabs(B));
        w[2] = bg_qr_inv2_(fabs(y[0] * y[3]) + fabs(y[2] * y[1]) + fabs(C));
        w[3] = bg_qr_inv2_(fabs(y[1] * y[3]) + fabs(D));
        e = bg_qr_res4_(y, c, w, F);
        if (j == 0 || e < ebest) {
            ebest = e;
            x[0] = y[0]; x[1] = y[1]; x[2] = y[2]; x[3] = y[3];
        }
    }

    res = bg_qr_newton4_(x, c);
    bg_qr_quad_(x[0], x[1], &re[0], &im[0], &re[1], &im[1]);
    bg_qr_quad_(x[2], x[3], &re[2], &im[2], &re[3], &im[3]);

    /* four real roots: make sure close roots are not split between factors */
    if (im[0] == 0.0 && im[2] == 0.0) {
        double r[4], t;
        double radj, rnest, rbest;
        r[0] = re[0]; r[1] = re[1]; r[2] = re[2]; r[3] = re[3];
#define BG_QR_CSWAP_(i, j) if (r[j] < r[i]) { t = r[i]; r[i] = r[j]; r[j] = t; }
        BG_QR_CSWAP_(0, 1) BG_QR_CSWAP_(2, 3) BG_QR_CSWAP_(0, 2)
        BG_QR_CSWAP_(1, 3) BG_QR_CSWAP_(1, 2)
#undef BG_QR_CSWAP_
        radj = (r[2] - r[0]) * (r[3] - r[0]) * (r[2] - r[1]) * (r[3] - r[1]);
        rnest = (r[1] - r[0]) * (r[2] - r[0]) * (r[3] - r[1]) * (r[3] - r[2]);
        rbest = radj >= rnest ? radj : rnest;
        if (res < 0.125 * rbest) {
            if (radj >= rnest) {
                x[0] = -(r[0] + r[1]); x[1] = r[0] * r[1];
                x[2] = -(r[2] + r[3]); x[3] = r[2] * r[3];
            } else {
                x[0] = -(r[0] + r[3]); x[1] = r[0] * r[3];
                x[2] = -(r[1] + r[2]); x[3] = r[1] * r[2];
            }
            (void)bg_qr_newton4_(x, c);
            bg_qr_quad_(x[0], x[1], &re[0], &im[0], &re[1], &im[1]);
            bg_qr_quad_(x[2], x[3], &re[2], &im[2], &re[3], &im[3]);
        }
    }
}

/* Roots of t^4 + B t^2 + D, D != 0. */
static inline void bg_qr_biquad_(double B, double D, double re[4], double im[4])
{
    double disc = B * B - 4.0 * D;
    if (disc >= 0.0) {
        double w[2];
        int j;
        w[0] = -0.5 * (B + copysign(sqrt(disc), B));
        w[1] = D / w[0];                 /* w[0] != 0 since D != 0 */
        for (j = 0; j < 2; ++j) {
            if (w[j] >= 0.0) {
                double s = sqrt(w[j]);
                re[2 * j] = -s; re[2 * j + 1] = s;
                im[2 * j] = 0.0; im[2 * j + 1] = 0.0;
            } else {
                double s = sqrt(-w[j]);
                re[2 * j] = 0.0; re[2 * j + 1] = 0.0;
                im[2 * j] = -s; im[2 * j + 1] = s;
            }
        }
    } else {
        /* t^2 = x +- i y, |t^2| = sqrt(D) */
        double xr = -0.5 * B, yi = 0.5 * sqrt(-disc);
        double mod = sqrt(D);
        double sr = sqrt(0.5 * (mod + fabs(xr)));
        double u, v;
        if (xr >= 0.0) { u = sr; v = yi / (2.0 * sr); }
        else           { v = sr; u = yi / (2.0 * sr); }
        re[0] = -u; im[0] = -v;
        re[1] = -u; im[1] = v;
        re[2] = u;  im[2] = -v;
        re[3] = u;  im[3] = v;
    }
}

/* ------------------------------------------------------------ entry point */

static int bg_quartic_roots(const double a[5], double re[4], double im[4])
{
    double c[5];
    double A, B, C, D;
    int k = 0, e0, i, rc = 0;

    if (!(isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]) &&
          isfinite(a[3]) && isfinite(a[4])))
        rc = 2;
    else if (a[0] == 0.0)
        rc = 1;
    if (rc != 0) {
        for (i = 0; i < 4; ++i) { re[i] = NAN; im[i] = NAN; }
        return rc;
    }

    /* exact power-of-two normalisation */
    e0 = bg_qr_ilogb_(a[0]);
    {
        int first = 1;
        for (i = 1; i <= 4; ++i) {
            if (a[i] != 0.0) {
                int ki = bg_qr_ceildiv_(bg_qr_ilogb_(a[i]) - e0 + 1, i);
                if (first || ki > k) { k = ki; first = 0; }
            }
        }
    }
    {
        double a0n = bg_qr_scale2_(a[0], -e0);          /* in [1, 2) */
        for (i = 1; i <= 4; ++i)
            c[i] = (a[i] == 0.0) ? 0.0
                 : bg_qr_scale2_(a[i], -k * i - e0) / a0n;
    }
    A = c[1]; B = c[2]; C = c[3]; D = c[4];

    if (D == 0.0) {
        re[0] = 0.0; im[0] = 0.0;
        if (C == 0.0) {
            re[1] = 0.0; im[1] = 0.0;
            bg_qr_quad_(A, B, &re[2], &im[2], &re[3], &im[3]);
        } else {
            bg_qr_cubic_roots_(A, B, C, re + 1, im + 1);
        }
    } else if (A == 0.0 && C == 0.0) {
        bg_qr_biquad_(B, D, re, im);
    } else {
        bg_qr_general_(A, B, C, D, re, im);
    }

    /* scale back (exact) */
    if (k != 0) {
        for (i = 0; i < 4; ++i) {
            re[i] = bg_qr_scale2_(re[i], k);
            im[i] = bg_qr_scale2_(im[i], k);
        }
        if (k > 900) {
            for (i = 0; i < 4; ++i)
                if (!isfinite(re[i]) || !isfinite(im[i])) rc = 3;
            if (rc) {
                for (i = 0; i < 4; ++i) { re[i] = NAN; im[i] = NAN; }
                return rc;
            }
        }
    }

    /* sort by (re, im) ascending: 5-comparator network */
    {
        double tr, ti;
#define BG_QR_SWAP_(i, j)                                                   \
        if (re[j] < re[i] || (re[j] == re[i] && im[j] < im[i])) {           \
            tr = re[i]; re[i] = re[j]; re[j] = tr;                          \
            ti = im[i]; im[i] = im[j]; im[j] = ti;                          \
        }
        BG_QR_SWAP_(0, 1) BG_QR_SWAP_(2, 3) BG_QR_SWAP_(0, 2)
        BG_QR_SWAP_(1, 3) BG_QR_SWAP_(1, 2)
#undef BG_QR_SWAP_
    }
    return 0;
}
