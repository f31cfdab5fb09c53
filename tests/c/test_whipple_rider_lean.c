/* C test of the generated n-DOF linear kernels of the leaning rider
 * (generated/c/bikegen_whipple_rider_lean.{h,c}, rendered from templates/c/bikegen_linear.*).
 *
 * Reads from stdin, as written by tests/c/rider_lean_input.py, BicycleParameters' state
 * matrices of Moore's leaning-rider model (tests/data/rider_lean_reference.json: five
 * parameter sets, ten speeds including 0 and a negative one) with their eigenvalues by mpmath,
 * and checks:
 *  - A = [0 I; -M^-1 (K0 + v^2 K2)  -M^-1 (C0 + v C1)] from the canonical matrices equals the
 *    reference within 1e-10 of its largest entry (as tests/test_rider_lean.py);
 *  - the eigenvalues (roots of the closed-form characteristic polynomial) equal the reference's
 *    as sets within 1e-9 of max(1, spectral radius), at every speed;
 *  - identities of the kernel's own output: the elementary symmetric functions of the roots
 *    (the sum of the roots is -a1/a0, their product a6/a0, ...) equal the charpoly's a_k / a0
 *    within 1e-12 of the same functions of |z_i|; every root's backward error below 1e-13
 *    (bg_poly_backward_error); conjugate pairs exact and the (re, im) order; is_stable agrees
 *    with the sign of the largest real part;
 *  - the grid entry points: a 0 .. 10 m/s sweep of 501 speeds (warm-started) equals cold
 *    point-by-point solves within 1e-12 of max(1, spectral radius) with the same real/complex
 *    split, split into two chunks the same; charpoly and is_stable grids equal the per-point
 *    results exactly;
 *  - every error code on bad input: NULL pointers, negative sizes, a range outside the grid,
 *    design indices out of range, NaN and infinite parameters, coefficients or speeds, a
 *    design with det M <= 0; empty batches succeed.
 * Prints "N passed, N failed".  Built with -std=c99 -Wall -Wextra -Werror -pedantic by
 * `make test` (and under ASan + UBSan and valgrind by `make sanitize`).
 */
#include "bikegen_whipple_rider_lean.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bg_polyroots.h"
#include "check.h"

#define NP BG_WHIPPLE_RIDER_LEAN_N_PARAMETERS
#define NCOEF BG_WHIPPLE_RIDER_LEAN_N_COEFFICIENTS
#define DEG BG_WHIPPLE_RIDER_LEAN_DEGREE
#define MAXSPEEDS 32
#define NSWEEP 501

static double max_abs(const double *x, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) m = fabs(x[i]) > m ? fabs(x[i]) : m;
    return m;
}

/* inverse of the 3 x 3 matrix m (row-major) by cofactors; returns the determinant */
static double inverse3(const double *m, double *inv)
{
    double det;
    int i;
    inv[0] = m[4] * m[8] - m[5] * m[7];
    inv[1] = m[2] * m[7] - m[1] * m[8];
    inv[2] = m[1] * m[5] - m[2] * m[4];
    inv[3] = m[5] * m[6] - m[3] * m[8];
    inv[4] = m[0] * m[8] - m[2] * m[6];
    inv[5] = m[2] * m[3] - m[0] * m[5];
    inv[6] = m[3] * m[7] - m[4] * m[6];
    inv[7] = m[1] * m[6] - m[0] * m[7];
    inv[8] = m[0] * m[4] - m[1] * m[3];
    det = m[0] * inv[0] + m[1] * inv[3] + m[2] * inv[6];
    for (i = 0; i < 9; ++i) inv[i] /= det;
    return det;
}

/* the state matrix at speed v from the canonical matrices M, C0, C1, K0, K2 */
static void state_matrix(const double *can, double v, double *A)
{
    const double *M = can, *C0 = can + 9, *C1 = can + 18, *K0 = can + 27, *K2 = can + 36;
    double Mi[9];
    int i, j, k;
    inverse3(M, Mi);
    for (i = 0; i < 36; ++i) A[i] = 0.0;
    for (i = 0; i < 3; ++i) A[6 * i + 3 + i] = 1.0;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            double k_ij = 0.0, c_ij = 0.0;
            for (k = 0; k < 3; ++k) {
                k_ij += Mi[3 * i + k] * (K0[3 * k + j] + v * v * K2[3 * k + j]);
                c_ij += Mi[3 * i + k] * (C0[3 * k + j] + v * C1[3 * k + j]);
            }
            A[6 * (3 + i) + j] = -k_ij;
            A[6 * (3 + i) + 3 + j] = -c_ij;
        }
    }
}

/* every value of want (n complex, interleaved) has one of got within tol; returns the worst */
static double set_distance(const double *got, const double *want, int n)
{
    double worst = 0.0;
    int i, j;
    for (i = 0; i < n; ++i) {
        double best = INFINITY;
        for (j = 0; j < n; ++j) {
            double d = hypot(got[2 * j] - want[2 * i], got[2 * j + 1] - want[2 * i + 1]);
            best = d < best ? d : best;
        }
        worst = best > worst ? best : worst;
    }
    return worst;
}

static double radius(const double *z, int n)
{
    double r = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        double m = hypot(z[2 * i], z[2 * i + 1]);
        r = m > r ? m : r;
    }
    return r;
}

/* Vieta: the coefficients of prod (s - z_i) against a_k / a_0, each within 1e-12 of the same
   elementary symmetric function of |z_i|. */
static void check_vieta(const double *z, const double *a, const char *where)
{
    double er[DEG + 1], ei[DEG + 1], em[DEG + 1];
    char label[256];
    int i, k;
    er[0] = 1.0; ei[0] = 0.0; em[0] = 1.0;
    for (k = 1; k <= DEG; ++k) er[k] = ei[k] = em[k] = 0.0;
    for (i = 0; i < DEG; ++i) {                 /* times (s - z_i) */
        double zr = z[2 * i], zi = z[2 * i + 1], zm = hypot(zr, zi);
        for (k = i + 1; k >= 1; --k) {
            double tr = er[k] - (zr * er[k - 1] - zi * ei[k - 1]);
            double ti = ei[k] - (zr * ei[k - 1] + zi * er[k - 1]);
            er[k] = tr;
            ei[k] = ti;
            em[k] += zm * em[k - 1];
        }
    }
    for (k = 1; k <= DEG; ++k) {
        double want = a[k] / a[0], err = hypot(er[k] - want, ei[k]);
        sprintf(label, "%s: Vieta coefficient %d (sum of roots = -a1/a0, product = a6/a0)",
                where, k);
        check(err <= 1e-12 * em[k] || (em[k] == 0.0 && want == 0.0), label, er[k], want);
    }
}

/* exact conjugate pairs, real roots with +0.0 imaginary parts, order (re, im) */
static void check_structure(const double *z, const char *where)
{
    char label[256];
    int i, ok = 1;
    for (i = 1; i < DEG; ++i) {
        if (z[2 * i - 2] > z[2 * i] || (z[2 * i - 2] == z[2 * i] && z[2 * i - 1] > z[2 * i + 1]))
            ok = 0;
    }
    for (i = 0; i < DEG; ++i) {
        if (z[2 * i + 1] < 0.0) {               /* the lower member first, then its mate */
            if (i + 1 >= DEG || z[2 * i + 2] != z[2 * i] || z[2 * i + 3] != -z[2 * i + 1]) ok = 0;
        } else if (z[2 * i + 1] == 0.0 && signbit(z[2 * i + 1])) {
            ok = 0;
        }
    }
    sprintf(label, "%s: sorted, exact conjugate pairs", where);
    check(ok, label, 0, 0);
}

static void check_point(const double *coef, double v, const double *A_ref, const double *eig_ref,
                        const double *can, const char *where)
{
    double A[36], z[2 * DEG], zg[2 * DEG], a[DEG + 1], re[DEG], im[DEG], berr[DEG];
    double scale = max_abs(A_ref, 36), worst = 0.0, rad, maxre = -INFINITY;
    int64_t design = 0;
    unsigned char stable;
    char label[256];
    int i;
    state_matrix(can, v, A);
    for (i = 0; i < 36; ++i) worst = fabs(A[i] - A_ref[i]) > worst ? fabs(A[i] - A_ref[i]) : worst;
    sprintf(label, "%s: state matrix vs BicycleParameters (1e-10 of the largest entry)", where);
    check(worst <= 1e-10 * scale, label, worst, 1e-10 * scale);

    check(bg_whipple_rider_lean_eigenvalues(1, 1, coef, &design, &v, z) == BG_OK, "eig rc", 0, 0);
    check(bg_whipple_rider_lean_charpoly(1, 1, coef, &design, &v, a) == BG_OK, "charpoly rc",
          0, 0);
    rad = radius(eig_ref, DEG);
    worst = set_distance(z, eig_ref, DEG);
    sprintf(label, "%s: eigenvalues vs mpmath eig of BicycleParameters' A (1e-9 radius)", where);
    check(worst <= 1e-9 * (rad > 1.0 ? rad : 1.0), label, worst, 1e-9 * rad);
    worst = set_distance(eig_ref, z, DEG);
    check(worst <= 1e-9 * (rad > 1.0 ? rad : 1.0), label, worst, 1e-9 * rad);

    check_structure(z, where);
    check_vieta(z, a, where);
    for (i = 0; i < DEG; ++i) {
        re[i] = z[2 * i];
        im[i] = z[2 * i + 1];
        maxre = re[i] > maxre ? re[i] : maxre;
    }
    check(bg_poly_backward_error(DEG, a, DEG, re, im, berr) == BG_STATUS_OK, "berr rc", 0, 0);
    sprintf(label, "%s: backward error of each root below 1e-13", where);
    check(max_abs(berr, DEG) < 1e-13, label, max_abs(berr, DEG), 1e-13);

    check(bg_whipple_rider_lean_is_stable(1, 1, coef, &design, &v, &stable) == BG_OK,
          "is_stable rc", 0, 0);
    if (fabs(maxre) > 1e-9 * (rad > 1.0 ? rad : 1.0)) {
        sprintf(label, "%s: is_stable agrees with the largest real part", where);
        check(stable == (maxre < 0.0), label, stable, maxre < 0.0);
    }
    /* a grid of one speed is a cold solve: the per-point result bit for bit */
    check(bg_whipple_rider_lean_eigenvalues_grid(1, coef, 1, &v, 0, 1, zg) == BG_OK,
          "grid eig rc", 0, 0);
    sprintf(label, "%s: grid of one speed equals the point call", where);
    check(memcmp(z, zg, sizeof z) == 0, label, zg[0], z[0]);
}

/* A sweep of NSWEEP speeds from 0 to 10 m/s for two designs: warm-started grid against cold
   point solves, the grid in two chunks, charpoly and is_stable grids against points. */
static double grid_z[2 * NSWEEP * 2 * DEG], cold_z[2 * NSWEEP * 2 * DEG],
    chunk_z[2 * NSWEEP * 2 * DEG], grid_a[2 * NSWEEP * (DEG + 1)], point_a[2 * NSWEEP * (DEG + 1)];
static unsigned char grid_ok[2 * NSWEEP], point_ok[2 * NSWEEP];

static void check_sweep(const double *coef2, const char *where)
{
    double v[NSWEEP], speed[2 * NSWEEP], worst = 0.0, worst_chunk = 0.0;
    int64_t design[2 * NSWEEP], n = 2 * NSWEEP, cut = NSWEEP + 123;
    int i, k, split = 1;
    char label[256];
    for (i = 0; i < NSWEEP; ++i) v[i] = 10.0 * i / (NSWEEP - 1);
    for (i = 0; i < n; ++i) {
        design[i] = i / NSWEEP;
        speed[i] = v[i % NSWEEP];
    }
    check(bg_whipple_rider_lean_eigenvalues_grid(2, coef2, NSWEEP, v, 0, n, grid_z) == BG_OK,
          "sweep grid rc", 0, 0);
    check(bg_whipple_rider_lean_eigenvalues(n, 2, coef2, design, speed, cold_z) == BG_OK,
          "sweep points rc", 0, 0);
    check(bg_whipple_rider_lean_eigenvalues_grid(2, coef2, NSWEEP, v, 0, cut, chunk_z) == BG_OK
          && bg_whipple_rider_lean_eigenvalues_grid(2, coef2, NSWEEP, v, cut, n - cut,
                                                    chunk_z + 2 * DEG * cut) == BG_OK,
          "sweep chunks rc", 0, 0);
    for (i = 0; i < n; ++i) {
        const double *g = grid_z + 2 * DEG * i, *c = cold_z + 2 * DEG * i;
        const double *h = chunk_z + 2 * DEG * i;
        double r = radius(c, DEG), s = r > 1.0 ? r : 1.0;
        for (k = 0; k < DEG; ++k) {
            double d = hypot(g[2 * k] - c[2 * k], g[2 * k + 1] - c[2 * k + 1]) / s;
            double e = hypot(h[2 * k] - g[2 * k], h[2 * k + 1] - g[2 * k + 1]) / s;
            worst = d > worst ? d : worst;
            worst_chunk = e > worst_chunk ? e : worst_chunk;
            if ((g[2 * k + 1] == 0.0) != (c[2 * k + 1] == 0.0)) split = 0;
        }
    }
    sprintf(label, "%s: warm-started sweep equals cold solves (1e-12 radius)", where);
    check(worst <= 1e-12, label, worst, 1e-12);
    sprintf(label, "%s: warm-started sweep has the cold real/complex split", where);
    check(split, label, 0, 0);
    sprintf(label, "%s: sweep in two chunks equals one (1e-12 radius)", where);
    check(worst_chunk <= 1e-12, label, worst_chunk, 1e-12);

    check(bg_whipple_rider_lean_charpoly_grid(2, coef2, NSWEEP, v, 0, n, grid_a) == BG_OK &&
          bg_whipple_rider_lean_charpoly(n, 2, coef2, design, speed, point_a) == BG_OK,
          "sweep charpoly rc", 0, 0);
    sprintf(label, "%s: charpoly grid equals points", where);
    check(memcmp(grid_a, point_a, sizeof grid_a) == 0, label, 0, 0);
    check(bg_whipple_rider_lean_is_stable_grid(2, coef2, NSWEEP, v, 0, n, grid_ok) == BG_OK &&
          bg_whipple_rider_lean_is_stable(n, 2, coef2, design, speed, point_ok) == BG_OK,
          "sweep is_stable rc", 0, 0);
    sprintf(label, "%s: is_stable grid equals points", where);
    check(memcmp(grid_ok, point_ok, sizeof grid_ok) == 0, label, 0, 0);
}

static void check_errors(const double *p)
{
    double q[NP], can[45], coef[2 * NCOEF], bad[2 * NCOEF], v[3] = {1.0, 2.0, 3.0}, vbad[3];
    double z[3 * 2 * DEG], a[3 * (DEG + 1)];
    int64_t design[3] = {0, 1, 0}, dbad[3] = {0, 2, 0}, dneg[3] = {0, -1, 0};
    unsigned char ok[3];
    int i;

    /* canonical and coefficients: sizes, NULL, non-finite, det M <= 0 */
    check(bg_whipple_rider_lean_canonical(-1, p, can) == BG_ERR_SIZE, "canonical n < 0", 0, 0);
    check(bg_whipple_rider_lean_canonical(0, NULL, NULL) == BG_OK, "canonical n = 0", 0, 0);
    check(bg_whipple_rider_lean_canonical(1, NULL, can) == BG_ERR_NULL, "canonical NULL p", 0, 0);
    check(bg_whipple_rider_lean_canonical(1, p, NULL) == BG_ERR_NULL, "canonical NULL out", 0, 0);
    check(bg_whipple_rider_lean_coefficients(-1, p, coef) == BG_ERR_SIZE, "coef n < 0", 0, 0);
    check(bg_whipple_rider_lean_coefficients(0, NULL, NULL) == BG_OK, "coef n = 0", 0, 0);
    check(bg_whipple_rider_lean_coefficients(1, NULL, coef) == BG_ERR_NULL, "coef NULL p", 0, 0);
    check(bg_whipple_rider_lean_coefficients(1, p, NULL) == BG_ERR_NULL, "coef NULL out", 0, 0);
    for (i = 0; i < NP; ++i) {
        memcpy(q, p, sizeof q);
        q[i] = (i % 2) ? NAN : -INFINITY;
        if (bg_whipple_rider_lean_canonical(1, q, can) != BG_ERR_NONFINITE ||
            bg_whipple_rider_lean_coefficients(1, q, coef) != BG_ERR_NONFINITE) break;
    }
    check(i == NP, "every parameter NaN or infinite: NONFINITE", i, NP);
    for (i = 0; i < NP; ++i) q[i] = 0.0;        /* no mass, no inertia: det M = 0 */
    check(bg_whipple_rider_lean_coefficients(1, q, coef) == BG_ERR_DOMAIN, "det M = 0: DOMAIN",
          0, 0);

    /* two good designs; bad: a NaN coefficient in the second, then a0 <= 0 */
    check(bg_whipple_rider_lean_coefficients(1, p, coef) == BG_OK &&
          bg_whipple_rider_lean_coefficients(1, p, coef + NCOEF) == BG_OK, "coef rc", 0, 0);
    memcpy(bad, coef, sizeof bad);
    bad[NCOEF + 5] = NAN;
    memcpy(vbad, v, sizeof vbad);
    vbad[2] = INFINITY;

    /* per-point entry points */
#define POINTS_ERRORS(FN, OUT)                                                                  \
    check(FN(-1, 2, coef, design, v, OUT) == BG_ERR_SIZE, #FN " npts < 0", 0, 0);              \
    check(FN(3, -1, coef, design, v, OUT) == BG_ERR_SIZE, #FN " ndesigns < 0", 0, 0);          \
    check(FN(0, 2, NULL, NULL, NULL, NULL) == BG_OK, #FN " empty batch", 0, 0);                \
    check(FN(3, 2, NULL, design, v, OUT) == BG_ERR_NULL, #FN " NULL coef", 0, 0);              \
    check(FN(3, 2, coef, NULL, v, OUT) == BG_ERR_NULL, #FN " NULL design", 0, 0);              \
    check(FN(3, 2, coef, design, NULL, OUT) == BG_ERR_NULL, #FN " NULL v", 0, 0);              \
    check(FN(3, 2, coef, design, v, NULL) == BG_ERR_NULL, #FN " NULL out", 0, 0);              \
    check(FN(3, 2, coef, dbad, v, OUT) == BG_ERR_INDEX, #FN " design index = ndesigns", 0, 0); \
    check(FN(3, 2, coef, dneg, v, OUT) == BG_ERR_INDEX, #FN " design index < 0", 0, 0);        \
    check(FN(3, 2, coef, design, vbad, OUT) == BG_ERR_NONFINITE, #FN " infinite v", 0, 0);     \
    check(FN(3, 2, bad, design, v, OUT) == BG_ERR_NONFINITE, #FN " NaN coefficient", 0, 0);    \
    check(FN(3, 2, coef, design, v, OUT) == BG_OK, #FN " good call", 0, 0);
    POINTS_ERRORS(bg_whipple_rider_lean_charpoly, a)
    POINTS_ERRORS(bg_whipple_rider_lean_eigenvalues, z)
    POINTS_ERRORS(bg_whipple_rider_lean_is_stable, ok)
#undef POINTS_ERRORS

    /* grid entry points */
#define GRID_ERRORS(FN, OUT)                                                                    \
    check(FN(-1, coef, 3, v, 0, 3, OUT) == BG_ERR_SIZE, #FN " ndesigns < 0", 0, 0);            \
    check(FN(2, coef, -1, v, 0, 3, OUT) == BG_ERR_SIZE, #FN " nv < 0", 0, 0);                  \
    check(FN(2, coef, 3, v, -1, 3, OUT) == BG_ERR_SIZE, #FN " first < 0", 0, 0);               \
    check(FN(2, coef, 3, v, 0, -1, OUT) == BG_ERR_SIZE, #FN " count < 0", 0, 0);               \
    check(FN(2, NULL, 3, NULL, 0, 0, NULL) == BG_OK, #FN " empty range", 0, 0);                \
    check(FN(2, NULL, 3, v, 0, 3, OUT) == BG_ERR_NULL, #FN " NULL coef", 0, 0);                \
    check(FN(2, coef, 3, NULL, 0, 3, OUT) == BG_ERR_NULL, #FN " NULL v", 0, 0);                \
    check(FN(2, coef, 3, v, 0, 3, NULL) == BG_ERR_NULL, #FN " NULL out", 0, 0);                \
    check(FN(0, coef, 3, v, 0, 3, OUT) == BG_ERR_INDEX, #FN " no designs", 0, 0);              \
    check(FN(2, coef, 0, v, 0, 3, OUT) == BG_ERR_INDEX, #FN " no speeds", 0, 0);               \
    check(FN(2, coef, 3, v, 4, 3, OUT) == BG_ERR_INDEX, #FN " range past the grid", 0, 0);     \
    check(FN(2, coef, 3, vbad, 0, 3, OUT) == BG_ERR_NONFINITE, #FN " infinite v", 0, 0);       \
    check(FN(2, bad, 3, v, 0, 3, OUT) == BG_ERR_NONFINITE, #FN " NaN coefficient", 0, 0);      \
    check(FN(2, coef, 3, v, 3, 3, OUT) == BG_OK, #FN " good range", 0, 0);
    GRID_ERRORS(bg_whipple_rider_lean_charpoly_grid, a)
    GRID_ERRORS(bg_whipple_rider_lean_eigenvalues_grid, z)
    GRID_ERRORS(bg_whipple_rider_lean_is_stable_grid, ok)
#undef GRID_ERRORS

    /* a0 = det M <= 0 in a coefficient table: DOMAIN from every entry point */
    memcpy(bad, coef, sizeof bad);
    bad[NCOEF] = -bad[NCOEF];
    check(bg_whipple_rider_lean_eigenvalues(3, 2, bad, design, v, z) == BG_ERR_DOMAIN,
          "eigenvalues a0 < 0: DOMAIN", 0, 0);
    check(bg_whipple_rider_lean_charpoly(3, 2, bad, design, v, a) == BG_ERR_DOMAIN,
          "charpoly a0 < 0: DOMAIN", 0, 0);
    check(bg_whipple_rider_lean_is_stable(3, 2, bad, design, v, ok) == BG_ERR_DOMAIN,
          "is_stable a0 < 0: DOMAIN", 0, 0);
    check(bg_whipple_rider_lean_eigenvalues_grid(2, bad, 3, v, 0, 3, z) == BG_ERR_DOMAIN,
          "eigenvalues grid a0 < 0: DOMAIN", 0, 0);
}

int main(void)
{
    double speeds[MAXSPEEDS], p[NP], first_p[NP], can[45], coef[NCOEF], coef2[2 * NCOEF];
    double A_ref[36], eig_ref[2 * DEG];
    int nsets, nspeeds, s, k, i;
    char where[96];

    if (scanf("%d %d", &nsets, &nspeeds) != 2 || nsets < 2 || nspeeds < 1 ||
        nspeeds > MAXSPEEDS) { printf("bad input\n"); return 2; }
    for (k = 0; k < nspeeds; ++k) {
        if (scanf("%lf", &speeds[k]) != 1) { printf("bad input\n"); return 2; }
    }
    for (s = 0; s < nsets; ++s) {
        for (i = 0; i < NP; ++i) {
            if (scanf("%lf", &p[i]) != 1) { printf("bad input\n"); return 2; }
        }
        if (s == 0) memcpy(first_p, p, sizeof p);
        check(bg_whipple_rider_lean_canonical(1, p, can) == BG_OK, "canonical rc", 0, 0);
        check(bg_whipple_rider_lean_coefficients(1, p, coef) == BG_OK, "coefficients rc", 0, 0);
        for (k = 0; k < nspeeds; ++k) {
            for (i = 0; i < 36; ++i) {
                if (scanf("%lf", &A_ref[i]) != 1) { printf("bad input\n"); return 2; }
            }
            for (i = 0; i < 2 * DEG; ++i) {
                if (scanf("%lf", &eig_ref[i]) != 1) { printf("bad input\n"); return 2; }
            }
            sprintf(where, "set %d, v = %g", s, speeds[k]);
            check_point(coef, speeds[k], A_ref, eig_ref, can, where);
        }
        /* the sweep: this design and the first */
        memcpy(coef2, coef, sizeof coef);
        check(bg_whipple_rider_lean_coefficients(1, first_p, coef2 + NCOEF) == BG_OK,
              "coefficients rc", 0, 0);
        sprintf(where, "set %d and set 0", s);
        check_sweep(coef2, where);
    }
    check_errors(first_p);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
