/* C test of the generated nonlinear Whipple kernels (generated/c/bikegen_whipple_nonlinear.{h,c}).
 *
 * Reads the benchmark reference (Meijaard et al. 2007) from stdin, as written by
 * tests/c/reference_input.py (the format of tests/c/test_whipple.c; only the parameters and the
 * Table 2 eigenvalues are used), and checks:
 * - upright, the pitch is lam (4 ulp);
 * - the state matrix from central differences of bg_wnl_state_derivatives about upright
 *   straight motion has the published eigenvalues at every Table 2 speed: the characteristic
 *   polynomial det(s I - J) vanishes there to 1e-9 relative to the size of its terms;
 * - released at 5 m/s with roll rate 0.5 rad/s, 10 s of bg_wnl_simulate (rk45, rtol = atol =
 *   1e-12) conserve energy (|dE| / E_kin(0) < 1e-9), keep h(q) = 0 and A(q) u = 0 (1e-10) and
 *   decay (self-stable); rk4 (dt = 1e-3) agrees with it to 1e-8 rad, dop853 (rtol = atol =
 *   1e-12, dense output) to 1e-10 rad with fewer evaluations;
 * - bad arguments get error codes (NULL, sizes, NaN, time grid, tolerances, method, step
 *   limit, a singular mass matrix).
 * Prints "N passed, N failed"; exit status 1 on any failure.
 * Built with -std=c99 -Wall -Wextra -Werror -pedantic by `make test-c`.
 */
#include "bikegen_whipple_nonlinear.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

/* (roll, steer, roll rate, steer rate)' at upright + x, rear wheel rate u6. */
static int reduced(const double *p, const double x[4], double u6, double out[4])
{
    double q[8] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }, u_ind[3], qdot[8], udot[8];
    int rc;
    q[3] = x[0];
    q[6] = x[1];
    rc = bg_wnl_pitch(1, &q[3], &q[6], 1, p, &q[4]);
    if (rc != BG_WNL_OK) return rc;
    u_ind[0] = x[2];
    u_ind[1] = u6;
    u_ind[2] = x[3];
    rc = bg_wnl_state_derivatives(1, q, u_ind, 1, p, 0, NULL, qdot, udot);
    out[0] = qdot[3];
    out[1] = qdot[6];
    out[2] = udot[3];
    out[3] = udot[6];
    return rc;
}

/* Coefficients c[0..4] of det(s I - J) = s^4 + c[1] s^3 + ... + c[4] (Faddeev-LeVerrier). */
static void charpoly4(const double J[16], double c[5])
{
    double Mk[16], AM[16];
    int k, i, j, l;
    memset(Mk, 0, sizeof Mk);
    c[0] = 1.0;
    for (k = 1; k <= 4; ++k) {
        double tr = 0.0;
        /* M_k = J M_{k-1} + c_{k-1} I, with M_0 = 0 */
        for (i = 0; i < 4; ++i) {
            for (j = 0; j < 4; ++j) {
                double s = 0.0;
                for (l = 0; l < 4; ++l) s += J[i * 4 + l] * Mk[l * 4 + j];
                AM[i * 4 + j] = s + (i == j ? c[k - 1] : 0.0);
            }
        }
        memcpy(Mk, AM, sizeof Mk);
        for (i = 0; i < 4; ++i) {
            for (l = 0; l < 4; ++l) tr += J[i * 4 + l] * Mk[l * 4 + i];
        }
        c[k] = -tr / k;
    }
}

int main(void)
{
    double p[BG_WNL_N_PARAMETERS], skip, lam, pitch, zero = 0.0;
    int k, nrows, row, rc;

    for (k = 0; k < BG_WNL_N_PARAMETERS; ++k) {
        if (scanf("%lf", &p[k]) != 1) { printf("bad input\n"); return 2; }
    }
    for (k = 0; k < 18; ++k) {      /* canonical matrices, weave and capsize speeds: unused */
        if (scanf("%lf", &skip) != 1) { printf("bad input\n"); return 2; }
    }
    if (scanf("%d", &nrows) != 1) { printf("bad input\n"); return 2; }
    lam = p[2];

    rc = bg_wnl_pitch(1, &zero, &zero, 1, p, &pitch);
    check(rc == BG_WNL_OK && fabs(pitch - lam) <= 4 * 2.220446049250313e-16 * (1 + lam),
          "upright pitch = lam", pitch, lam);

    /* linearization vs Table 2 */
    for (row = 0; row < nrows; ++row) {
        double v, re[4], im[4], J[16], c[5], step = 1e-6, u6;
        int j;
        char label[64];
        if (scanf("%lf", &v) != 1) { printf("bad input\n"); return 2; }
        for (k = 0; k < 4; ++k) {
            if (scanf("%lf %lf", &re[k], &im[k]) != 2) { printf("bad input\n"); return 2; }
        }
        u6 = -v / p[4];
        for (j = 0; j < 4; ++j) {
            double xp[4] = { 0.0, 0.0, 0.0, 0.0 }, xm[4] = { 0.0, 0.0, 0.0, 0.0 }, fp[4], fm[4];
            xp[j] = step;
            xm[j] = -step;
            rc = reduced(p, xp, u6, fp);
            if (rc == BG_WNL_OK) rc = reduced(p, xm, u6, fm);
            check(rc == BG_WNL_OK, "state derivatives rc", rc, 0);
            for (k = 0; k < 4; ++k) J[k * 4 + j] = (fp[k] - fm[k]) / (2 * step);
        }
        charpoly4(J, c);
        for (k = 0; k < 4; ++k) {
            /* Horner in complex arithmetic; size = sum |c_i| |s|^(4-i) */
            double pr = 1.0, pi = 0.0, size = 1.0, mod = hypot(re[k], im[k]), t;
            int i;
            for (i = 1; i <= 4; ++i) {
                t = pr * re[k] - pi * im[k];
                pi = pr * im[k] + pi * re[k];
                pr = t + c[i];
                size = size * mod + fabs(c[i]);
            }
            sprintf(label, "v=%g det(sI - J) at Table 2 eigenvalue %d", v, k);
            check(hypot(pr, pi) <= 1e-9 * size, label, hypot(pr, pi) / size, 0.0);
        }
    }

    /* simulation: energy, constraints, self-stability, rk4 vs rk45 */
    {
        enum { NT = 1001 };
        static double t[NT], q[NT * 8], u[NT * 8], q4[NT * 8], u4[NT * 8], E[NT * 2],
            hh[NT * 2], A[NT * 40];
        double q0[8] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }, u0[3];
        double dE = 0.0, hmax = 0.0, nhmax = 0.0, late = 0.0, early = 0.0, d4 = 0.0;
        int64_t stats[4];
        int i, r, j;
        q0[4] = lam;
        u0[0] = 0.5;
        u0[1] = -5.0 / p[4];
        u0[2] = 0.0;
        for (i = 0; i < NT; ++i) t[i] = 0.01 * i;
        rc = bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK45, NT, t, 1e-12, 1e-12, INFINITY, 0.0,
                             1000000, q, u, stats);
        check(rc == BG_WNL_OK && stats[3] == NT, "simulate rk45 rc", rc, 0);
        check(bg_wnl_energy(NT, q, u, 1, p, E) == BG_WNL_OK, "energy rc", 0, 0);
        check(bg_wnl_holonomic(NT, q, 1, p, hh) == BG_WNL_OK, "holonomic rc", 0, 0);
        check(bg_wnl_constraint(NT, q, 1, p, A) == BG_WNL_OK, "constraint rc", 0, 0);
        for (i = 0; i < NT; ++i) {
            double e = fabs(E[2 * i] + E[2 * i + 1] - E[0] - E[1]);
            if (e > dE) dE = e;
            if (fabs(hh[2 * i]) > hmax) hmax = fabs(hh[2 * i]);
            for (r = 0; r < 5; ++r) {
                double s = 0.0;
                for (j = 0; j < 8; ++j) s += A[i * 40 + r * 8 + j] * u[i * 8 + j];
                if (fabs(s) > nhmax) nhmax = fabs(s);
            }
            if (i >= NT - 100 && fabs(q[i * 8 + 3]) > late) late = fabs(q[i * 8 + 3]);
            if (fabs(q[i * 8 + 3]) > early) early = fabs(q[i * 8 + 3]);
        }
        check(dE / E[0] < 1e-9, "energy conserved (|dE| / E_kin(0))", dE / E[0], 0.0);
        check(hmax < 1e-10, "holonomic constraint along the trajectory", hmax, 0.0);
        check(nhmax < 1e-10, "nonholonomic constraints along the trajectory", nhmax, 0.0);
        check(late < 0.05 * early, "self-stable: roll decays", late, early);
        rc = bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK4, NT, t, 0.0, 0.0, 1e-3, 0.0, 1000000,
                             q4, u4, stats);
        check(rc == BG_WNL_OK && stats[0] == 10000, "simulate rk4 rc and steps", rc, 0);
        for (i = 0; i < NT; ++i) {
            double e = fabs(q4[i * 8 + 3] - q[i * 8 + 3]) + fabs(q4[i * 8 + 6] - q[i * 8 + 6]);
            if (e > d4) d4 = e;
        }
        check(d4 < 1e-8, "rk4 (dt 1e-3) vs rk45", d4, 0.0);
        rc = bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_DOP853, NT, t, 1e-12, 1e-12, INFINITY, 0.0,
                             1000000, q4, u4, stats);
        check(rc == BG_WNL_OK && stats[3] == NT, "simulate dop853 rc", rc, 0);
        check(stats[2] < 8000, "dop853: fewer evaluations than rk45 at rtol 1e-12", stats[2], 0);
        d4 = 0.0;
        for (i = 0; i < NT; ++i) {
            double e = fabs(q4[i * 8 + 3] - q[i * 8 + 3]) + fabs(q4[i * 8 + 6] - q[i * 8 + 6]);
            if (e > d4) d4 = e;
        }
        check(d4 < 1e-10, "dop853 vs rk45 (rtol 1e-12)", d4, 0.0);

        /* error codes */
        check(bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK45, NT, t, 1e-12, 1e-12, INFINITY, 0.0,
                              20, q, u, stats) == BG_WNL_ERR_MAX_STEPS && stats[3] >= 1,
              "max_steps", 0, 0);
        t[5] = t[4];
        check(bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK45, NT, t, 1e-9, 1e-9, INFINITY, 0.0,
                              1000, q, u, stats) == BG_WNL_ERR_ARGUMENT, "t not increasing", 0, 0);
        t[5] = 0.05;
        check(bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK4, NT, t, 0.0, 0.0, 0.0, 0.0, 1000, q, u,
                              stats) == BG_WNL_ERR_ARGUMENT, "rk4 dt = 0", 0, 0);
        check(bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK45, NT, t, -1.0, 1e-9, INFINITY, 0.0,
                              1000, q, u, stats) == BG_WNL_ERR_ARGUMENT, "rtol < 0", 0, 0);
        check(bg_wnl_simulate(p, q0, u0, NULL, 7, NT, t, 1e-9, 1e-9, INFINITY, 0.0, 1000, q, u,
                              stats) == BG_WNL_ERR_ARGUMENT, "bad method", 0, 0);
        check(bg_wnl_simulate(p, q0, u0, NULL, BG_WNL_RK45, 0, t, 1e-9, 1e-9, INFINITY, 0.0,
                              1000, q, u, stats) == BG_WNL_ERR_SIZE, "nt = 0", 0, 0);
        check(bg_wnl_simulate(p, NULL, u0, NULL, BG_WNL_RK45, NT, t, 1e-9, 1e-9, INFINITY, 0.0,
                              1000, q, u, stats) == BG_WNL_ERR_NULL, "q0 NULL", 0, 0);
    }
    {
        double q[8] = { 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.2, 0.0 }, u_ind[3] = { 0.1, -10.0, 0.1 };
        double qdot[16], udot[16], bad[BG_WNL_N_PARAMETERS], torques[3] = { 0.0, NAN, 0.0 };
        q[4] = lam;
        check(bg_wnl_state_derivatives(-1, q, u_ind, 1, p, 0, NULL, qdot, udot) == BG_WNL_ERR_SIZE,
              "n < 0", 0, 0);
        check(bg_wnl_state_derivatives(3, q, u_ind, 2, p, 0, NULL, qdot, udot) == BG_WNL_ERR_SIZE,
              "np not 1 or n", 0, 0);
        check(bg_wnl_state_derivatives(1, q, u_ind, 1, p, 1, NULL, qdot, udot) == BG_WNL_ERR_NULL,
              "torques NULL with nt = 1", 0, 0);
        check(bg_wnl_state_derivatives(1, q, u_ind, 1, p, 1, torques, qdot, udot)
              == BG_WNL_ERR_NONFINITE, "NaN torque", 0, 0);
        check(bg_wnl_state_derivatives(1, q, u_ind, 1, NULL, 0, NULL, qdot, udot) == BG_WNL_ERR_NULL,
              "p NULL", 0, 0);
        q[3] = NAN;
        check(bg_wnl_state_derivatives(1, q, u_ind, 1, p, 0, NULL, qdot, udot)
              == BG_WNL_ERR_NONFINITE, "NaN in q", 0, 0);
        q[3] = 0.1;
        /* no mass and no inertia anywhere: the reduced mass matrix is zero */
        memcpy(bad, p, sizeof bad);
        for (k = 5; k < BG_WNL_N_PARAMETERS; ++k) {
            if (k != 8 && k != 9 && k != 15 && k != 16 && k != 22) bad[k] = 0.0;
        }
        udot[0] = 0.0;
        check(bg_wnl_state_derivatives(1, q, u_ind, 1, bad, 0, NULL, qdot, udot)
              == BG_WNL_ERR_SINGULAR, "massless bicycle: singular, not NaN", 0, 0);
        check(bg_wnl_state_derivatives(0, NULL, NULL, 1, NULL, 0, NULL, NULL, NULL) == BG_WNL_OK,
              "n = 0", 0, 0);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
