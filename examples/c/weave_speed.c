/* Weave and capsize speeds and eigenvalues of the benchmark bicycle, from C.
 *
 *   cc -std=c99 -O2 -Igenerated/c examples/c/weave_speed.c generated/c/bikegen_whipple.c -lm
 *
 * The parameters are the 26 of Meijaard et al. (2007), Table 1, in the order documented in
 * generated/c/bikegen_whipple.h.
 */
#include <math.h>
#include <stdio.h>

#include "bikegen_whipple.h"

int main(void)
{
    const double p[BG_WHIPPLE_N_PARAMETERS] = {
        1.02, 0.08, 0.31415926535897932, 9.81,            /* w c lam g */
        0.3, 2.0, 0.0603, 0.12,                           /* rR mR IRxx IRyy */
        0.3, -0.9, 85.0, 9.2, 11.0, 2.8, 2.4,             /* xB zB mB IBxx IByy IBzz IBxz */
        0.9, -0.7, 4.0, 0.05892, 0.06, 0.00708, -0.00756, /* xH zH mH IHxx IHyy IHzz IHxz */
        0.35, 3.0, 0.1405, 0.28,                          /* rF mF IFxx IFyy */
    };
    double coef[BG_WHIPPLE_N_COEFFICIENTS], weave[2], capsize, eig[8], v = 5.0;
    int64_t design = 0;
    int k, rc;

    rc = bg_whipple_coefficients(1, p, coef);
    if (rc == BG_OK) rc = bg_whipple_boundaries(1, coef, weave, &capsize);
    if (rc == BG_OK) rc = bg_whipple_eigenvalues(1, 1, coef, &design, &v, eig);
    if (rc != BG_OK) {
        fprintf(stderr, "bikegen error %d\n", rc);
        return 1;
    }
    printf("weave speed %.6f m/s, capsize speed %.6f m/s\n", weave[0], capsize);
    printf("eigenvalues at %.1f m/s:", v);
    for (k = 0; k < 4; ++k) printf(" %+.6f%+.6fi", eig[2 * k], eig[2 * k + 1]);
    printf("\n");
    return 0;
}
