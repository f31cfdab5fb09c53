/* C test of the sensitivity kernels (generated/c/bikegen_whipple_sensitivity.{h,c}) on the
 * benchmark bicycle read from stdin (tests/c/reference_input.py): the AD Jacobian of the
 * coefficients and the weave and capsize speed gradients against central finite differences
 * of the plain kernels (relative 1e-6 of the gradient's size), and error codes.
 * Prints "N passed, N failed".
 */
#include "bikegen_whipple.h"
#include "bikegen_whipple_sensitivity.h"

#include <math.h>
#include <stdio.h>

#include "check.h"

#define NP BG_WHIPPLE_N_PARAMETERS
#define NC BG_WHIPPLE_N_COEFFICIENTS

static double jac[NC * NP], dweave[2 * NP], dcapsize[NP];

static int speeds(const double *p, double *weave, double *capsize)
{
    double coef[NC];
    int rc = bg_whipple_coefficients(1, p, coef);
    return rc != BG_OK ? rc : bg_whipple_boundaries(1, coef, weave, capsize);
}

int main(void)
{
    double p[NP], coef[NC], weave[2], capsize, norm_w = 0.0, norm_c = 0.0;
    int k, r;
    char label[96];

    for (k = 0; k < NP; ++k) {
        if (scanf("%lf", &p[k]) != 1) { printf("bad input\n"); return 2; }
    }
    check(bg_whipple_coefficients(1, p, coef) == BG_OK, "coefficients rc", 0, 0);
    check(bg_whipple_sensitivity_jacobian(1, p, jac) == BG_OK, "jacobian rc", 0, 0);
    check(speeds(p, weave, &capsize) == BG_OK, "boundaries rc", 0, 0);
    check(bg_whipple_sensitivity_boundaries(1, coef, jac, weave, &capsize, dweave, dcapsize)
          == BG_OK, "sensitivity rc", 0, 0);
    for (k = 0; k < NP; ++k) {
        norm_w = fmax(norm_w, fabs(dweave[k] * p[k]));
        norm_c = fmax(norm_c, fabs(dcapsize[k] * p[k]));
    }
    for (k = 0; k < NP; ++k) {
        double h = 1e-6 * (fabs(p[k]) > 1e-3 ? fabs(p[k]) : 1e-3), up[NP], dn[NP];
        double cu[NC], cd[NC], wu[2], wd[2], ku, kd;
        int j;
        for (j = 0; j < NP; ++j) up[j] = dn[j] = p[j];
        up[k] += h;
        dn[k] -= h;
        bg_whipple_coefficients(1, up, cu);
        bg_whipple_coefficients(1, dn, cd);
        for (r = 0; r < NC; ++r) {
            double fd = (cu[r] - cd[r]) / (2 * h), ad = jac[r * NP + k];
            double scale = fabs(coef[r]) / (fabs(p[k]) > 1e-3 ? fabs(p[k]) : 1e-3);
            sprintf(label, "d coef[%d] / d p[%d]", r, k);
            check(fabs(fd - ad) <= 1e-6 * scale + 1e-7 * fabs(ad), label, ad, fd);
        }
        speeds(up, wu, &ku);
        speeds(dn, wd, &kd);
        sprintf(label, "d weave / d p[%d]", k);
        check(fabs((wu[0] - wd[0]) / (2 * h) - dweave[k]) * fabs(p[k]) <= 1e-6 * norm_w, label,
              dweave[k], (wu[0] - wd[0]) / (2 * h));
        sprintf(label, "d capsize / d p[%d]", k);
        check(fabs((ku - kd) / (2 * h) - dcapsize[k]) * fabs(p[k]) <= 1e-6 * norm_c, label,
              dcapsize[k], (ku - kd) / (2 * h));
    }
    check(bg_whipple_sensitivity_jacobian(-1, p, jac) == BG_ERR_SIZE, "negative count", 0, 0);
    check(bg_whipple_sensitivity_jacobian(1, NULL, jac) == BG_ERR_NULL, "NULL parameters", 0, 0);
    check(bg_whipple_sensitivity_boundaries(1, coef, NULL, weave, &capsize, dweave, dcapsize)
          == BG_ERR_NULL, "NULL jacobian", 0, 0);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
