/* C test of the generated plant kernels (generated/c/bikegen_plant.{h,c}).
 *
 * Reference values at x = (0.1, -0.2, 0.5, 0.3), u = (3, 0.5) with the nominal parameters,
 * computed in Python from the SymPy model derive/models/plant.py (f, A, B evaluated with 25 digits;
 * the RK4 step with the lambdified model, dt = 0.01 s), independently of the generated code.
 * Checks f, the Jacobians and one RK4 step (1e-12 relative + 1e-14 absolute), batches with one
 * parameter set and with one per point, output aliasing x, and the error codes.
 * Prints "N passed, N failed"; exit status 1 on a failure.
 * Built with -std=c99 -Wall -Wextra -Werror -pedantic by `make test-c`.
 */
#include "bikegen_plant.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

static int close_rel(double got, double want)
{
    return fabs(got - want) <= 1e-12 * fabs(want) + 1e-14;
}

static void check_array(const char *name, const double *got, const double *want, int n)
{
    char label[64];
    int k;
    for (k = 0; k < n; ++k) {
        sprintf(label, "%s[%d]", name, k);
        check(close_rel(got[k], want[k]), label, got[k], want[k]);
    }
}

int main(void)
{
    /* M a b l g J c1 c2 tau1 tau2 */
    const double p[BG_PLANT_N_PARAMETERS] = {75.0, 0.5, 1.2, 1.0, 9.81, 75.0, 0.08, 0.7, 0.05, 0.05};
    const double x[4] = {0.1, -0.2, 0.5, 0.3};
    const double u[2] = {3.0, 0.5};
    const double f_ref[4] = {-0.2, 0.4068489352600231, -5.199999999999999, 0.9999999999999998};
    const double A_ref[16] = {0.0, 1.0, 0.0, 0.0, 9.818434155000839, 0.0, -3.5122264641083465,
                              -7.057236252308088, 0.0, 0.0, -20.0, 0.0, 0.0, 0.0, 0.0, -20.0};
    const double B_ref[8] = {0.0, 0.0, 0.25839191734955563, 3.1708439752285793,
                             1.5999999999999999, 0.0, 0.0, 13.999999999999998};
    const double rk4_ref[4] = {0.09802178978071961, -0.1955044436231368, 0.45287066666666664,
                               0.3090633333333333};
    double xd[4], A[16], B[8], xn[4];
    double x2[8], u2[4], p2[2 * BG_PLANT_N_PARAMETERS], xd2[8], bad[BG_PLANT_N_PARAMETERS];
    double xbad[4];
    int k;

    check(bg_plant_f(1, x, u, 1, p, xd) == BG_PLANT_OK, "f rc", 0, 0);
    check_array("f", xd, f_ref, 4);
    check(bg_plant_jacobians(1, x, u, 1, p, A, B) == BG_PLANT_OK, "jacobians rc", 0, 0);
    check_array("A", A, A_ref, 16);
    check_array("B", B, B_ref, 8);
    check(bg_plant_rk4_step(1, x, u, 1, p, 0.01, xn) == BG_PLANT_OK, "rk4 rc", 0, 0);
    check_array("rk4", xn, rk4_ref, 4);

    /* two points, one parameter set each: the batch equals the single calls */
    for (k = 0; k < 4; ++k) { x2[k] = x[k]; x2[4 + k] = -x[k]; }
    for (k = 0; k < 2; ++k) { u2[k] = u[k]; u2[2 + k] = -u[k]; }
    memcpy(p2, p, sizeof p);
    memcpy(p2 + BG_PLANT_N_PARAMETERS, p, sizeof p);
    check(bg_plant_f(2, x2, u2, 2, p2, xd2) == BG_PLANT_OK, "f batch rc", 0, 0);
    check_array("f batch[0]", xd2, f_ref, 4);
    check(bg_plant_f(1, x2 + 4, u2 + 2, 1, p, xd) == BG_PLANT_OK, "f second rc", 0, 0);
    for (k = 0; k < 4; ++k) {
        check(xd2[4 + k] == xd[k], "f batch[1] = single call", xd2[4 + k], xd[k]);
    }
    /* output aliasing the input */
    memcpy(xn, x, sizeof x);
    check(bg_plant_rk4_step(1, xn, u, 1, p, 0.01, xn) == BG_PLANT_OK, "rk4 alias rc", 0, 0);
    check_array("rk4 alias", xn, rk4_ref, 4);

    /* error codes */
    check(bg_plant_f(-1, x, u, 1, p, xd) == BG_PLANT_ERR_SIZE, "n < 0", 0, 0);
    check(bg_plant_f(0, NULL, NULL, 1, NULL, NULL) == BG_PLANT_OK, "n = 0", 0, 0);
    check(bg_plant_f(2, x2, u2, 3, p2, xd2) == BG_PLANT_ERR_SIZE, "np not 1 or n", 0, 0);
    check(bg_plant_f(1, NULL, u, 1, p, xd) == BG_PLANT_ERR_NULL, "x NULL", 0, 0);
    check(bg_plant_f(1, x, u, 1, p, NULL) == BG_PLANT_ERR_NULL, "xdot NULL", 0, 0);
    check(bg_plant_jacobians(1, x, u, 1, p, A, NULL) == BG_PLANT_ERR_NULL, "B NULL", 0, 0);
    check(bg_plant_rk4_step(1, x, u, 1, p, 0.0, xn) == BG_PLANT_ERR_DOMAIN, "dt = 0", 0, 0);
    check(bg_plant_rk4_step(1, x, u, 1, p, -0.01, xn) == BG_PLANT_ERR_DOMAIN, "dt < 0", 0, 0);
    check(bg_plant_rk4_step(1, x, u, 1, p, NAN, xn) == BG_PLANT_ERR_NONFINITE, "dt NaN", 0, 0);
    memcpy(xbad, x, sizeof x);
    xbad[1] = INFINITY;
    check(bg_plant_f(1, xbad, u, 1, p, xd) == BG_PLANT_ERR_NONFINITE, "x inf", 0, 0);
    xbad[1] = 0.0;
    xbad[2] = 1.6;
    check(bg_plant_f(1, xbad, u, 1, p, xd) == BG_PLANT_ERR_DOMAIN, "|phi| >= pi/2", 0, 0);
    {
        const int positive[6] = {0, 2, 3, 5, 8, 9};   /* M b l J tau1 tau2 */
        for (k = 0; k < 6; ++k) {
            memcpy(bad, p, sizeof p);
            bad[positive[k]] = 0.0;
            check(bg_plant_f(1, x, u, 1, bad, xd) == BG_PLANT_ERR_DOMAIN, "parameter <= 0",
                  (double) positive[k], 0);
        }
        memcpy(bad, p, sizeof p);
        bad[1] = -0.1;                                /* a < 0 */
        check(bg_plant_check_parameters(1, bad) == BG_PLANT_ERR_DOMAIN, "a < 0", 0, 0);
        bad[1] = NAN;
        check(bg_plant_check_parameters(1, bad) == BG_PLANT_ERR_NONFINITE, "a NaN", 0, 0);
        check(bg_plant_check_parameters(1, p) == BG_PLANT_OK, "nominal parameters", 0, 0);
    }

    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
