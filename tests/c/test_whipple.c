/* C test of the generated Whipple kernels (generated/c/bikegen_whipple.{h,c}).
 *
 * Reads the benchmark reference (Meijaard et al. 2007) from stdin, as written by
 * tests/c/reference_input.py, and checks: the canonical matrices (1e-12 relative), the Table 2
 * eigenvalues (1e-12 relative + 1e-13 absolute), the weave and capsize speeds (1e-12 relative),
 * that eigenvalues satisfy the characteristic polynomial, that is_stable agrees with the
 * eigenvalues, and that bad arguments get error codes. Prints "N passed, N failed".
 * Built with -std=c99 -Wall -Wextra -Werror -pedantic by `make test`.
 */
#include "bikegen_whipple.h"

#include <math.h>
#include <stdio.h>

#include "check.h"

static int close_rel(double got, double want, double rtol, double atol)
{
    return fabs(got - want) <= rtol * fabs(want) + atol;
}

int main(void)
{
    double p[BG_WHIPPLE_N_PARAMETERS], can_ref[16], can[16], coef[BG_WHIPPLE_N_COEFFICIENTS];
    double weave_ref, capsize_ref, weave[2], capsize;
    int k, nrows, row;
    char label[64];

    for (k = 0; k < BG_WHIPPLE_N_PARAMETERS; ++k) {
        if (scanf("%lf", &p[k]) != 1) { printf("bad input\n"); return 2; }
    }
    for (k = 0; k < 16; ++k) {
        if (scanf("%lf", &can_ref[k]) != 1) { printf("bad input\n"); return 2; }
    }
    if (scanf("%lf %lf %d", &weave_ref, &capsize_ref, &nrows) != 3) { printf("bad input\n"); return 2; }

    check(bg_whipple_canonical(1, p, can) == BG_OK, "canonical rc", 0, 0);
    for (k = 0; k < 16; ++k) {
        sprintf(label, "canonical[%d]", k);
        check(close_rel(can[k], can_ref[k], 1e-12, 1e-14), label, can[k], can_ref[k]);
    }
    check(bg_whipple_coefficients(1, p, coef) == BG_OK, "coefficients rc", 0, 0);
    check(bg_whipple_boundaries(1, coef, weave, &capsize) == BG_OK, "boundaries rc", 0, 0);
    check(close_rel(weave[0], weave_ref, 1e-12, 0), "weave speed", weave[0], weave_ref);
    check(isnan(weave[1]), "one weave speed only", weave[1], NAN);
    check(close_rel(capsize, capsize_ref, 1e-12, 0), "capsize speed", capsize, capsize_ref);

    for (row = 0; row < nrows; ++row) {
        double v, want_re[4], want_im[4], re[4], im[4], a[5], z[8], zg[8];
        int64_t design = 0;
        unsigned char stable;
        double max_re = -INFINITY;
        if (scanf("%lf", &v) != 1) { printf("bad input\n"); return 2; }
        for (k = 0; k < 4; ++k) {
            if (scanf("%lf %lf", &want_re[k], &want_im[k]) != 2) { printf("bad input\n"); return 2; }
        }
        check(bg_whipple_eigenvalues(1, 1, coef, &design, &v, z) == BG_OK, "eig rc", 0, 0);
        check(bg_whipple_eigenvalues_grid(1, coef, 1, &v, 0, 1, zg) == BG_OK, "grid eig rc", 0, 0);
        for (k = 0; k < 4; ++k) {
            re[k] = z[2 * k];
            im[k] = z[2 * k + 1];
            check(zg[2 * k] == re[k] && zg[2 * k + 1] == im[k], "grid equals indexed", zg[2 * k], re[k]);
        }
        check(bg_whipple_charpoly(1, 1, coef, &design, &v, a) == BG_OK, "charpoly rc", 0, 0);
        for (k = 0; k < 4; ++k) {
            /* residual of the characteristic polynomial, relative to the sum of term sizes */
            double zr = re[k], zi = im[k], pr = a[0], pi = 0.0, size = fabs(a[0]), mod = hypot(zr, zi);
            int j;
            for (j = 1; j < 5; ++j) {
                double t = pr * zr - pi * zi;
                pi = pr * zi + pi * zr;
                pr = t + a[j];
                size = size * mod + fabs(a[j]);
            }
            sprintf(label, "v=%g eig[%d].re", v, k);
            check(close_rel(re[k], want_re[k], 1e-12, 1e-13), label, re[k], want_re[k]);
            sprintf(label, "v=%g eig[%d].im", v, k);
            check(close_rel(im[k], want_im[k], 1e-12, 1e-13), label, im[k], want_im[k]);
            sprintf(label, "v=%g eig[%d] residual", v, k);
            check(hypot(pr, pi) <= 1e-13 * size, label, hypot(pr, pi) / size, 0);
            if (re[k] > max_re) max_re = re[k];
        }
        check(bg_whipple_is_stable(1, 1, coef, &design, &v, &stable) == BG_OK, "stable rc", 0, 0);
        sprintf(label, "v=%g is_stable agrees with eigenvalues", v);
        check((stable != 0) == (max_re < 0.0), label, stable, max_re < 0.0);
    }

    /* bad arguments get error codes, and a good call afterwards still works */
    {
        double bad[BG_WHIPPLE_N_PARAMETERS], out[16], v = 1.0, z[8];
        int64_t design = 1;
        for (k = 0; k < BG_WHIPPLE_N_PARAMETERS; ++k) bad[k] = p[k];
        bad[5] = NAN;
        check(bg_whipple_canonical(1, bad, out) == BG_ERR_NONFINITE, "NaN parameter", 0, 0);
        check(bg_whipple_canonical(-1, p, out) == BG_ERR_SIZE, "negative count", 0, 0);
        check(bg_whipple_canonical(1, NULL, out) == BG_ERR_NULL, "NULL parameters", 0, 0);
        check(bg_whipple_canonical(0, NULL, NULL) == BG_OK, "empty batch", 0, 0);
        check(bg_whipple_eigenvalues(1, 1, coef, &design, &v, z) == BG_ERR_INDEX,
              "design index out of range", 0, 0);
        check(bg_whipple_eigenvalues_grid(1, coef, 1, &v, 1, 1, z) == BG_ERR_INDEX,
              "grid window out of range", 0, 0);
        check(bg_whipple_eigenvalues_grid(1, coef, 1, &v, 0, -1, z) == BG_ERR_SIZE,
              "negative grid count", 0, 0);
        design = 0;
        v = INFINITY;
        check(bg_whipple_eigenvalues(1, 1, coef, &design, &v, z) == BG_ERR_NONFINITE,
              "infinite speed", 0, 0);
        check(bg_whipple_canonical(1, p, out) == BG_OK && out[0] == can[0], "good call after errors",
              out[0], can[0]);
    }

    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
