"""Ch. 2.1-2.2 of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): ignorable coordinates and the reduced equations (2.1)-(2.4), the
steady motion, the linearization (2.5)-(2.7); checked on the nonlinear model of derive.models.whipple,
numerically (derive.claims.thesis.numeric), against derive.linearize."""

import functools

import numpy as np

from .. import small
from .ledger import claim, fmt
from .numeric import linear_prediction, numeric_linearization, reduced_system
from .reference import benchmark_point, ours


#: A state off the steady motion (q4, q7, u4, u6, u7) and values of the other coordinates
#: (0-based indices of q1 q2 q3 q6 q8) for the invariance checks of ch. 2.1.
STATE = (0.08, -0.15, 0.3, -12.0, 0.4)
SHIFTS = ({0: 3.7, 1: -1.2}, {2: 0.9}, {7: 2.3}, {5: -1.9})


@functools.lru_cache(maxsize=None)
def _ignorability_facts():
    """How the reduced accelerations and the dependent speeds change when the coordinates
    X_r, Y_r (q2, q1), theta_r (-q3), phi_f (q8) and the rear wheel angle (q6) are shifted."""
    acc = reduced_system()
    base_acc = acc(*STATE)
    base_u = acc.speeds(*STATE)
    out = {}
    for shift in SHIFTS:
        key = tuple(sorted(shift))
        out[key] = (float(np.abs(acc(*STATE, extra=shift) - base_acc).max()),
                    np.abs(acc.speeds(*STATE, extra=shift) - base_u))
    out["scale_acc"] = float(np.abs(base_acc).max())
    out["scale_u"] = float(np.abs(base_u).max())
    return out


SPEEDS = (2.0, 5.0)


@functools.lru_cache(maxsize=None)
def _nonlinear_facts():
    """Facts about the reduced equations at the benchmark, at speeds SPEEDS."""
    out = []
    for s in SPEEDS:
        nl = numeric_linearization(s)
        mk, mc = linear_prediction(s)
        J = nl["J"]
        scale = max(np.abs(mk).max(), np.abs(mc).max())
        out.append({
            "speed": s,
            "g_steady": float(np.abs(nl["g0"]).max()),
            "g1_derivatives": float(np.abs(J[1, :]).max()),
            "g2_phidot": float(np.abs(J[[0, 2], 4]).max()),
            "g2_z_error": float(np.abs(J[[0, 2]][:, [0, 1]] - mk).max() / scale),
            "g2_zdot_error": float(np.abs(J[[0, 2]][:, [2, 3]] - mc).max() / scale),
            "scale": float(scale),
        })
    return out


#: Tolerance of the finite-difference checks (step 1e-6, double precision).
NONLINEAR_TOL = 1e-6


def claims():
    """The claims of ch. 2, in ledger order."""
    ig = _ignorability_facts()
    g_indep = all(ig[k][0] < 1e-9 * ig["scale_acc"] for k in ((0, 1), (2,), (7,)))
    g_no_phi_r = ig[(5,)][0] < 1e-9 * ig["scale_acc"]
    du_yaw = ig[(2,)][1]
    # u1, u2 (contact point rates) change with the heading; u3 (yaw rate), u8 (front wheel) do not
    f_xy_depend_on_theta = du_yaw[0] > 1e-3 * ig["scale_u"] and du_yaw[1] > 1e-3 * ig["scale_u"]
    f_rest_indep = du_yaw[2] < 1e-9 * ig["scale_u"] and du_yaw[7] < 1e-9 * ig["scale_u"]
    f_indep_xy = all(ig[k][1].max() < 1e-9 * ig["scale_u"] for k in ((0, 1), (7,), (5,)))
    ig_note = (f"Nonlinear model (derive.models.whipple, benchmark) at the state (q4, q7, u4, u6, u7) = "
               f"{STATE}: shifting X_r, Y_r (q2, q1) changes the reduced accelerations by "
               f"{small(ig[(0, 1)][0], 1e-12)}, the heading theta_r (-q3) by "
               f"{small(ig[(2,)][0], 1e-12)}, phi_f (q8) by {small(ig[(7,)][0], 1e-12)}, the rear "
               f"wheel angle (q6) by {small(ig[(5,)][0], 1e-12)} (accelerations of "
               f"order {ig['scale_acc']:.2g}; tolerance 1e-9 relative).")
    facts = _nonlinear_facts()
    tol = NONLINEAR_TOL
    steady = all(f["g_steady"] < tol * f["scale"] for f in facts)
    g1_zero = all(f["g1_derivatives"] < tol * f["scale"] for f in facts)
    g2_phidot = all(f["g2_phidot"] < tol * f["scale"] for f in facts)
    g2_match = all(f["g2_z_error"] < tol and f["g2_zdot_error"] < tol for f in facts)
    numbers = "; ".join(
        f"v = {f['speed']:g}: |g| = {small(f['g_steady'], 1e-12)}, max |dg1| = "
        f"{small(f['g1_derivatives'], 1e-12)}, max |dg2/dphidot_r| = {small(f['g2_phidot'], 1e-12)}, "
        f"rel. error of dg2/dz, dg2/dzdot vs -M^-1 K, -M^-1 C: "
        f"{small(max(f['g2_z_error'], f['g2_zdot_error']), 1e-10)}" for f in facts)
    out = []
    f_verdict = "wrong" if (f_xy_depend_on_theta and f_rest_indep and f_indep_xy) else \
        ("holds" if not f_xy_depend_on_theta else "wrong")
    out.append(claim(
        "thesis:(2.1)", "ch. 2.1, eq. (2.1) and the text around it",
        "\"By the symmetry of the holonomic system and of the constraints the coordinates y are "
        "ignorable and therefore do not appear in f and g\": ydot = f(x, xdot), y = (X_r, Y_r, "
        "theta_r, phi_f); the solution y(t) = y(0) + int_0^t f(x(s), xdot(s)) ds.",
        f_verdict,
        correct=r"\dot\theta_r = f_\theta(x, \dot x),\ \dot\phi_f = f_\phi(x, \dot x),\ "
                r"(\dot X_r, \dot Y_r) = a_r\dot\phi_r(-\sin\theta_r, \cos\theta_r): "
                r"\dot y = f(x, \theta_r, \dot x)",
        test="test_chapter2_reconstruction",
        note="True for g (thesis:(2.2)) but not for f: the thesis's own rolling constraints (ch. 1.3, "
             "thesis:1.3-rolling-rear) give Xdot_r = -a_r phidot_r sin(theta_r), Ydot_r = a_r "
             "phidot_r cos(theta_r), which depend on theta_r, a coordinate of y (the symmetry is SE(2), "
             "not a translation in theta_r, X_r, Y_r). On derive.models.whipple: turning the heading by "
             f"0.9 rad changes the contact-point rates by {du_yaw[0]:.3g}, {du_yaw[1]:.3g} m/s, the yaw "
             f"and front wheel rates by {small(max(du_yaw[2], du_yaw[7]), 1e-12)}; shifting X_r, Y_r, phi_f "
             "changes no rate. So y(t) = y(0) + int f ds holds for theta_r and phi_f only; X_r, Y_r "
             "follow once theta_r(t) is known. Nothing in the linear analysis depends on it."))
    out.append(claim(
        "thesis:(2.2)", "ch. 2.1, eq. (2.2)", r"\ddot x = g(x, \dot x),\ x = (\phi_r, \chi_r, \psi)",
        "holds" if g_indep else "wrong", test="test_chapter2_reconstruction", note=ig_note))
    out.append(claim(
        "thesis:(2.3)", "ch. 2.1, eq. (2.3)",
        r"\ddot\phi_r = g_1(z, \dot z, \dot\phi_r) -- g does not depend on \phi_r",
        "holds" if (g_indep and g_no_phi_r) else "wrong", test="test_chapter2_reconstruction",
        note=ig_note))
    out.append(claim(
        "thesis:(2.4)", "ch. 2.1, eq. (2.4)", r"\ddot z = g_2(z, \dot z, \dot\phi_r),\ z = (\chi_r, \psi)",
        "holds" if (g_indep and g_no_phi_r) else "wrong", test="test_chapter2_reconstruction",
        note=ig_note))
    out.append(claim(
        "thesis:2.1-steady-motion", "ch. 2.1, the stationary solution",
        "For every V := Y_r' > 0 the full system has the stationary solution chi_r = psi = theta_r = 0, "
        "phi_f = phi_f(0) + t V/a_f, phi_r = phi_r(0) + t V/a_r, X_r = X_r(0), Y_r = Y_r(0) + V t.",
        "holds" if steady else "wrong", test="test_chapter2_nonlinear_linearization",
        note="derive.linearize asserts that upright straight running at any v satisfies every "
             "constraint (front wheel rate -v/rF, rear -v/rR in its signs); the reduced "
             "accelerations vanish there (numbers: " + numbers + ")."))
    out.append(claim(
        "thesis:2.2-steady-state", "ch. 2.2, unnumbered line before (2.5)",
        r"g_1(0, 0, V/a_r) = g_1(0, 0, V/a_r) = 0",
        "typo" if steady else "wrong",
        correct=r"g_1\left(0, 0, \tfrac{V}{a_r}\right) = g_2\left(0, 0, \tfrac{V}{a_r}\right) = 0",
        test="test_chapter2_nonlinear_linearization",
        note="The same g_1 twice; g_2 is meant (both vanish: the reduced accelerations of "
             "derive.models.whipple at the steady motion, " + numbers + ")."))
    out.append(claim(
        "thesis:(2.5)", "ch. 2.2, eq. (2.5) and the line after (2.6)",
        "(2.5), the linearization of g_1 about (0, 0, V/a_r); \"the derivatives of g_1 vanish [4], so "
        "the linearization (2.5) of (2.3) is phi_r'' = 0\"",
        "holds" if g1_zero else "wrong", test="test_chapter2_nonlinear_linearization",
        note="Numerical linearization of derive.models.whipple's reduced equations at the benchmark "
             "(central differences, step 1e-6, tolerance 1e-6 relative to the largest entry of "
             "M^-1 K, M^-1 C): " + numbers + "."))
    out.append(claim(
        "thesis:(2.6)", "ch. 2.2, eq. (2.6)",
        r"\ddot z = \partial_z g_2\, z + \partial_{\dot z} g_2\, \dot z + "
        r"\partial_{\dot\phi_r} g_1 (\dot\phi_r - V/a_r)",
        "typo" if (g2_match and g2_phidot) else "wrong",
        correct=r"\ddot z = \frac{\partial g_2}{\partial z} z + \frac{\partial g_2}{\partial \dot z}"
                r"\dot z + \frac{\partial g_2}{\partial \dot\phi_r}\left(\dot\phi_r - \frac{V}{a_r}\right)",
        test="test_chapter2_nonlinear_linearization",
        note="The last term is printed with g_1 where g_2 is meant (the expansion of g_2). Both "
             "derivatives vanish at the steady motion, so the linearized equations are unaffected; "
             "dg2/dz, dg2/dzdot equal -M^-1 K, -M^-1 C of derive.linearize: " + numbers + "."))
    lin, _ = ours()
    sym = (lin["M"] - lin["M"].T).is_zero_matrix
    Mb = np.array(lin["M"].xreplace(benchmark_point()).evalf(30), float)
    eig = np.linalg.eigvalsh(Mb)
    out.append(claim(
        "thesis:(2.7)", "ch. 2.2, eq. (2.7)",
        "The linearization of (2.4) is M z'' + C z' + K z = 0; M, the mass matrix, is a principal "
        "block of the kinetic matrix, hence symmetric and positive definite; C damping, K stiffness.",
        "holds" if (sym and eig.min() > 0 and g2_match) else "wrong",
        test="test_chapter2_mass_matrix",
        note=f"M of derive.linearize is symmetric (exact); at the benchmark its eigenvalues are "
             f"{fmt(eig[0])}, {fmt(eig[1])} kg m^2 (positive; random bicycles in the test); the "
             "form is that of derive.linearize, with (M, C, K)_thesis = S (M, v C1, g K0 + v^2 K2) S, "
             "S = diag(1, -1) (thesis:A.M, thesis:A.C, thesis:A.K)."))
    return out
