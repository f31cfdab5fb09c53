"""Claims of Pozza (2009), "Dinamica della bicicletta", checked against bikegen's derivation.

Every verdict below is computed here: the printed expression (derive.references.pozza2009, in
Hand's parameters) is mapped to the benchmark parameters by derive.hand (derived from frames)
and compared with derive.linearize / derive.charpoly exactly (derive.identities.canonical);
statements about polynomials are checked symbolically for generic coefficients and numerically
on seeded random quartics; statements about the nonlinear model on derive.whipple (symbolically)
and on a numerical linearization of its reduced equations at the benchmark.
"""

import functools

import numpy as np
import sympy as sp

from .. import charpoly, hand, identities, linearize, whipple
from .. import parameters as par
from ..references import pozza2009 as pz
from . import Claim, small

SOURCE = "Pozza (2009), Dinamica della bicicletta, tesi di laurea, Universita di Padova"
TESTS = "tests/test_claims_thesis.py::"

B = par.BY_NAME
v = par.v
MU = pz.c_f / pz.c_w


def zero(expr):
    """Exact: expr (benchmark parameters, sin/cos of lam, v) vanishes identically."""
    return identities.canonical(sp.expand_trig(sp.sympify(expr))) == 0


def hand_zero(expr):
    """Exact: expr in Hand's symbols vanishes identically (lambda -> lam, then as :func:`zero`)."""
    return zero(sp.sympify(expr).xreplace({pz.lam: B["lam"]}))


def _speed_scaled(expr):
    """H_f = h_f V, H_t = h_t V, H_r = h_r V (spin momenta are proportional to V)."""
    hf, ht, hr = sp.symbols("h_f h_t h_r", real=True)
    return expr.xreplace({pz.H_f: hf * pz.V, pz.H_t: ht * pz.V, pz.H_r: hr * pz.V})


# -- the project's side ---------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def ours():
    """Our M, C1, K0, K2 and charpoly coefficients (benchmark parameters)."""
    lin = linearize.cached()
    names = ("a0", "b1", "c0", "c2", "d1", "d3", "e0", "e2")
    coef = dict(zip(names, charpoly.speed_coefficients(lin["M"], lin["C1"], lin["K0"], lin["K2"])))
    r0, r2, r4 = charpoly.hurwitz_coefficients(*[coef[n] for n in names])
    coef.update(r0=r0, r2=r2, r4=r4)
    return lin, coef


def model():
    return whipple.model()


def benchmark_point():
    return par.benchmark_values()


def primitive(with_wheels=False):
    """ch. 3.2 in benchmark parameters: lam = 0, c = 0 (so c_f = c cos lam = 0), front mass centre
    on the steer axis (d = 0: with lam = c = 0, xH = w), and without wheels' spin momenta
    (IRyy = IFyy = 0, so H_f = H_t = 0) unless ``with_wheels``."""
    sub = {B["lam"]: 0, B["c"]: 0, B["xH"]: B["w"]}
    if not with_wheels:
        sub.update({B["IRyy"]: 0, B["IFyy"]: 0})
    return sub


def _made(sub):
    """The benchmark point with the substitution ``sub`` (e.g. :func:`primitive`) applied."""
    pt = dict(benchmark_point())
    pt.update({k: sp.sympify(val).xreplace(pt) for k, val in sub.items()})
    return pt


def _num(expr, point):
    return float(sp.N(sp.sympify(expr).xreplace(point), 30))


# -- numerical linearization of the nonlinear reduced equations ---------------------------------
@functools.lru_cache(maxsize=None)
def reduced_system():
    """g(z, zdot, phidot_r) of the nonlinear model at the benchmark, numerically: returns
    acc(q4, q7, u4, u6, u7) -> (u4', u6', u7') (roll, rear wheel, steer accelerations in
    derive.whipple's coordinates, phi = q4, delta = q7, phidot_r = -u6 at fixed pitch)."""
    m = model()
    qs, us = sp.symbols("q1:9"), sp.symbols("u1:9")
    rep = {**dict(zip(m.q, qs)), **dict(zip(m.u, us))}
    vals = {k: sp.Float(sp.N(val, 20), 17) for k, val in benchmark_point().items()}
    zero_t = {t: 0 for t in m.torques}

    def prep(e):
        return e.xreplace(vals).xreplace(zero_t).xreplace(rep)

    fM = sp.lambdify([qs, us], prep(m.mass_matrix), "numpy")
    fF = sp.lambdify([qs, us], prep(m.forcing), "numpy")
    A = prep(m.constraint_matrix)
    fA = sp.lambdify([qs], A, "numpy")
    fdA = [sp.lambdify([qs], A.diff(qk), "numpy") for qk in qs]
    h = prep(m.holonomic)
    fh, fh5 = sp.lambdify([qs], h, "numpy"), sp.lambdify([qs], h.diff(qs[4]), "numpy")
    ind, dep = list(whipple.INDEPENDENT), list(whipple.DEPENDENT)
    lam0 = float(sp.N(benchmark_point()[B["lam"]]))

    def solve_state(q4, q7, u4, u6, u7, extra=None):
        q = np.zeros(8)
        q[3], q[6], q[4] = q4, q7, lam0
        for k, val in (extra or {}).items():      # q1 q2 q3 q6 q8 (0-based 0 1 2 5 7)
            q[k] = val
        for _ in range(30):                      # pitch from the holonomic constraint
            step = fh(q) / fh5(q)
            q[4] -= step
            if abs(step) < 1e-16:
                break
        Aq = np.array(fA(q), float)
        Ad, Ai = Aq[:, dep], Aq[:, ind]
        u = np.zeros(8)
        u[ind] = (u4, u6, u7)
        u[dep] = -np.linalg.solve(Ad, Ai @ u[ind])
        return q, u, Ad, Ai

    def acc(q4, q7, u4, u6, u7, extra=None):
        q, u, Ad, Ai = solve_state(q4, q7, u4, u6, u7, extra)
        T = np.zeros((8, 3))
        T[ind, :] = np.eye(3)
        T[dep, :] = -np.linalg.solve(Ad, Ai)
        Adot = sum(np.array(fdA[k](q), float) * u[k] for k in range(8))
        wv = np.zeros(8)
        wv[dep] = -np.linalg.solve(Ad, Adot @ u)
        Mq = np.array(fM(q, u), float)
        Fq = np.array(fF(q, u), float).ravel()
        return np.linalg.solve(T.T @ Mq @ T, T.T @ (Fq - Mq @ wv))

    acc.speeds = lambda *a, **k: solve_state(*a, **k)[1]
    return acc


def numeric_linearization(speed, step=1e-6):
    """Central differences of the reduced equations at the steady motion of speed ``speed``:
    dict with 'g0' (accelerations at the steady motion), 'J' (3 x 5 Jacobian of (u4', u6', u7')
    by (q4, q7, u4, u7, u6))."""
    acc = reduced_system()
    rR = float(benchmark_point()[B["rR"]])
    x0 = np.array([0.0, 0.0, 0.0, 0.0, -speed / rR])     # q4, q7, u4, u7, u6

    def f(x):
        return acc(x[0], x[1], x[2], x[4], x[3])

    J = np.zeros((3, 5))
    for k in range(5):
        dx = np.zeros(5)
        dx[k] = step
        J[:, k] = (f(x0 + dx) - f(x0 - dx)) / (2 * step)
    return {"g0": f(x0), "J": J}


def linear_prediction(speed):
    """-M^-1 K and -M^-1 (v C1) of derive.linearize at the benchmark (numbers)."""
    lin, _ = ours()
    pt = benchmark_point()
    M = np.array(lin["M"].xreplace(pt).evalf(30), float)
    C1 = np.array(lin["C1"].xreplace(pt).evalf(30), float)
    K0 = np.array(lin["K0"].xreplace(pt).evalf(30), float)
    K2 = np.array(lin["K2"].xreplace(pt).evalf(30), float)
    g = float(pt[B["g"]])
    Minv = np.linalg.inv(M)
    return -Minv @ (g * K0 + speed**2 * K2), -Minv @ (speed * C1)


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


# -- random quartics --------------------------------------------------------------------------
def hurwitz_minors(a):
    """Delta_1..Delta_4 of a0 s^4 + a1 s^3 + a2 s^2 + a3 s + a4 (ch. 3.1)."""
    a0, a1, a2, a3, a4 = a
    d1 = a1
    d2 = a1 * a2 - a0 * a3
    d3 = a3 * d2 - a1**2 * a4
    return d1, d2, d3, a4 * d3


def lienard_chipart(a, variant):
    """The four equivalent conditions of ch. 3.1 for n = 4 (a0 > 0)."""
    a0, a1, a2, a3, a4 = a
    D1, D2, D3, D4 = hurwitz_minors(a)
    if variant == 1:
        return a4 > 0 and a2 > 0 and D1 > 0 and D3 > 0
    if variant == 2:
        return a4 > 0 and a2 > 0 and D2 > 0 and D4 > 0
    if variant == 3:
        return a4 > 0 and a3 > 0 and a1 > 0 and D1 > 0 and D3 > 0
    return a4 > 0 and a3 > 0 and a1 > 0 and D2 > 0 and D4 > 0


def fact_conditions(a):
    """The "Fatto": beta, delta, epsilon, tilde Delta_4 > 0."""
    a0, a1, a2, a3, a4 = a
    return a1 > 0 and a3 > 0 and a4 > 0 and hurwitz_minors(a)[2] > 0


def random_quartics(count=4000, seed=20090):
    """Monic-scaled quartics from random roots (half stable), well away from the boundary."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        kind = rng.integers(3)
        re = rng.normal(0, 1, 4)
        if rng.random() < 0.5:
            re = -np.abs(re)
        re = np.where(np.abs(re) < 0.05, np.sign(re + 1e-300) * 0.05, re)
        if kind == 0:
            roots = re.astype(complex)
        elif kind == 1:
            im = rng.uniform(0.1, 3)
            roots = np.array([re[0] + 1j * im, re[0] - 1j * im, re[1], re[2]])
        else:
            i1, i2 = rng.uniform(0.1, 3, 2)
            roots = np.array([re[0] + 1j * i1, re[0] - 1j * i1, re[1] + 1j * i2, re[1] - 1j * i2])
        a = np.real(np.poly(roots)) * rng.uniform(0.2, 5)
        out.append((a, roots))
    return out


@functools.lru_cache(maxsize=None)
def _quartic_facts():
    rows = random_quartics()
    stable = [bool(np.all(r.real < 0)) for _, r in rows]
    facts = {"count": len(rows), "stable": sum(stable)}
    for variant in (1, 2, 3, 4):
        facts[f"lc{variant}"] = all(lienard_chipart(a, variant) == s for (a, _), s in zip(rows, stable))
    facts["hurwitz"] = all((all(x > 0 for x in hurwitz_minors(a))) == s
                           for (a, _), s in zip(rows, stable))
    facts["fact"] = all(fact_conditions(a) == s for (a, _), s in zip(rows, stable))
    facts["gamma"] = all(a[2] > 0 for (a, _), s in zip(rows, stable) if s)
    facts["positive"] = all(all(x > 0 for x in a) for (a, _), s in zip(rows, stable) if s)
    return facts


def _generic(name):
    return sp.Matrix(2, 2, sp.symbols(f"{name}11 {name}12 {name}21 {name}22", real=True))


# -- the claims ---------------------------------------------------------------------------------
def _claim(id_, where, statement, verdict, correct="", sympy_form="", test="", note=""):
    return Claim(id=id_, source=SOURCE, where=where, statement=statement, verdict=verdict,
                 correct=correct, sympy=sympy_form, test=TESTS + test, note=note)


def _fmt(x, digits=6):
    return f"{x:.{digits}g}"


def chapter1():
    m = model()
    q, u = m.q, m.u
    out = []
    # degrees of freedom
    A = m.constraint_matrix
    q_e = {qi: 0 for qi in q}
    q_e[q[4]] = B["lam"]
    rank = A.xreplace(q_e).applyfunc(sp.trigsimp).rank()
    n_config = len(q) - 1          # one holonomic constraint (front contact on the ground)
    n_speeds = len(u) - rank
    n_nonholonomic = rank - 1      # one row is the time derivative of the holonomic constraint
    ok = (4 * 6 - 3 * 5 == 9) and (n_config == 7 == 9 - 2) and (n_nonholonomic == 4) and \
        (2 * n_config == 14) and (14 - n_nonholonomic == 10) and (n_speeds == 3)
    out.append(_claim(
        "thesis:1.3-dof", "ch. 1.3",
        "Four rigid bodies hinged by three joints have 4 x 6 - 3 x 5 = 9 degrees of freedom; the two "
        "contacts (holonomic) leave a configuration manifold of dim. 7 and a phase space of dim. 14; "
        "the 4 nonholonomic constraints (two per contact) leave dim. 14 - 4 = 10, the velocities lying "
        "in a 3-dimensional subspace.",
        "holds" if ok else "wrong",
        test="test_chapter1_dof",
        note=f"derive.whipple: {len(q)} coordinates with 1 holonomic constraint -> {n_config}; "
             f"{len(u)} speeds, constraint matrix of rank {rank} at the upright configuration (one row "
             f"is d/dt of the holonomic constraint) -> {n_nonholonomic} nonholonomic constraints and "
             f"{n_speeds} independent speeds."))
    # which velocities the constraints determine
    ind, dep = list(whipple.INDEPENDENT), list(whipple.DEPENDENT)
    A_e = A.xreplace(q_e).applyfunc(sp.trigsimp)
    dep_solvable = A_e.extract(list(range(5)), dep).rank() == 5
    # roll rate u4 appears in no contact constraint at the upright configuration
    roll_column_zero = A_e[:, 3].is_zero_matrix
    verdict = "typo" if (dep_solvable and roll_column_zero) else "holds"
    out.append(_claim(
        "thesis:1.3-tangent-coordinates", "ch. 1.3, end",
        "\"these four equations for the nonholonomic constraints allow expressing chi_r', psi', "
        "phi_r' as functions of X_r', Y_r', theta_r' and phi_f'. As coordinates on the tangent "
        "spaces one therefore uses chi_r', psi', phi_r'.\"",
        verdict,
        correct=r"\dot X_r,\ \dot Y_r,\ \dot\theta_r,\ \dot\phi_f \text{ as functions of } "
                r"\dot\chi_r,\ \dot\psi,\ \dot\phi_r",
        test="test_chapter1_tangent_coordinates",
        note="The direction is reversed: the constraints determine the contact-point, yaw and front "
             "wheel rates from roll, steer and rear wheel rates (in derive.whipple the 5 x 5 block of "
             "the dependent speeds u1 u2 u3 u5 u8 is invertible at the upright configuration), while "
             "the roll rate enters no contact constraint there (its column of A vanishes), so roll, "
             "steer and rear wheel rates cannot be functions of the others. The conclusion (chi', "
             "psi', phi_r' as tangent coordinates) is right."))
    # rolling constraints of the rear wheel (exact) -- mapping: Y = q1, X = q2, theta = -q3,
    # phi_r = -(q5 + q6) (spin measured from the contact radius, positive when advancing)
    rows = (A * sp.Matrix(u))[:2, :]
    sol = sp.solve(list(rows), [u[0], u[1]], dict=True)[0]
    a_r = B["rR"]
    theta = -q[2]
    phid = -(u[4] + u[5])
    ydot, xdot = sol[u[0]], sol[u[1]]
    rear_ok = (sp.simplify(ydot - a_r * phid * sp.cos(theta)) == 0
               and sp.simplify(xdot + a_r * phid * sp.sin(theta)) == 0)
    out.append(_claim(
        "thesis:1.3-rolling-rear", "ch. 1.3, rolling constraints, rear wheel",
        r"\dot Y_r = a_r \dot\phi_r \cos\theta_r,\ \dot X_r = -a_r \dot\phi_r \sin\theta_r",
        "holds" if rear_ok else "wrong",
        test="test_chapter1_rolling_rear",
        note="Exact, on the nonlinear model: solving derive.whipple's rear-contact constraints for the "
             "contact-point rates gives them with Y = q1 (forward), X = q2, theta_r = -q3 and "
             "phi_r = -(q5 + q6), the wheel's angle from the contact radius (the thesis: 'between a "
             "radius and the vertical'), for every lean, steer and heading. The front pair is the "
             "same relation for the front wheel's plane; it is not checked separately."))
    return out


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


def chapter2():
    ig = _ignorability_facts()
    g_indep = all(ig[k][0] < 1e-9 * ig["scale_acc"] for k in ((0, 1), (2,), (7,)))
    g_no_phi_r = ig[(5,)][0] < 1e-9 * ig["scale_acc"]
    du_yaw = ig[(2,)][1]
    # u1, u2 (contact point rates) change with the heading; u3 (yaw rate), u8 (front wheel) do not
    f_xy_depend_on_theta = du_yaw[0] > 1e-3 * ig["scale_u"] and du_yaw[1] > 1e-3 * ig["scale_u"]
    f_rest_indep = du_yaw[2] < 1e-9 * ig["scale_u"] and du_yaw[7] < 1e-9 * ig["scale_u"]
    f_indep_xy = all(ig[k][1].max() < 1e-9 * ig["scale_u"] for k in ((0, 1), (7,), (5,)))
    ig_note = (f"Nonlinear model (derive.whipple, benchmark) at the state (q4, q7, u4, u6, u7) = "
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
    out.append(_claim(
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
             "not a translation in theta_r, X_r, Y_r). On derive.whipple: turning the heading by "
             f"0.9 rad changes the contact-point rates by {du_yaw[0]:.3g}, {du_yaw[1]:.3g} m/s, the yaw "
             f"and front wheel rates by {small(max(du_yaw[2], du_yaw[7]), 1e-12)}; shifting X_r, Y_r, phi_f "
             "changes no rate. So y(t) = y(0) + int f ds holds for theta_r and phi_f only; X_r, Y_r "
             "follow once theta_r(t) is known. Nothing in the linear analysis depends on it."))
    out.append(_claim(
        "thesis:(2.2)", "ch. 2.1, eq. (2.2)", r"\ddot x = g(x, \dot x),\ x = (\phi_r, \chi_r, \psi)",
        "holds" if g_indep else "wrong", test="test_chapter2_reconstruction", note=ig_note))
    out.append(_claim(
        "thesis:(2.3)", "ch. 2.1, eq. (2.3)",
        r"\ddot\phi_r = g_1(z, \dot z, \dot\phi_r) -- g does not depend on \phi_r",
        "holds" if (g_indep and g_no_phi_r) else "wrong", test="test_chapter2_reconstruction",
        note=ig_note))
    out.append(_claim(
        "thesis:(2.4)", "ch. 2.1, eq. (2.4)", r"\ddot z = g_2(z, \dot z, \dot\phi_r),\ z = (\chi_r, \psi)",
        "holds" if (g_indep and g_no_phi_r) else "wrong", test="test_chapter2_reconstruction",
        note=ig_note))
    out.append(_claim(
        "thesis:2.1-steady-motion", "ch. 2.1, the stationary solution",
        "For every V := Y_r' > 0 the full system has the stationary solution chi_r = psi = theta_r = 0, "
        "phi_f = phi_f(0) + t V/a_f, phi_r = phi_r(0) + t V/a_r, X_r = X_r(0), Y_r = Y_r(0) + V t.",
        "holds" if steady else "wrong", test="test_chapter2_nonlinear_linearization",
        note="derive.linearize asserts that upright straight running at any v satisfies every "
             "constraint (front wheel rate -v/rF, rear -v/rR in its signs); the reduced "
             "accelerations vanish there (numbers: " + numbers + ")."))
    out.append(_claim(
        "thesis:2.2-steady-state", "ch. 2.2, unnumbered line before (2.5)",
        r"g_1(0, 0, V/a_r) = g_1(0, 0, V/a_r) = 0",
        "typo" if steady else "wrong",
        correct=r"g_1\left(0, 0, \tfrac{V}{a_r}\right) = g_2\left(0, 0, \tfrac{V}{a_r}\right) = 0",
        test="test_chapter2_nonlinear_linearization",
        note="The same g_1 twice; g_2 is meant (both vanish: the reduced accelerations of "
             "derive.whipple at the steady motion, " + numbers + ")."))
    out.append(_claim(
        "thesis:(2.5)", "ch. 2.2, eq. (2.5) and the line after (2.6)",
        "(2.5), the linearization of g_1 about (0, 0, V/a_r); \"the derivatives of g_1 vanish [4], so "
        "the linearization (2.5) of (2.3) is phi_r'' = 0\"",
        "holds" if g1_zero else "wrong", test="test_chapter2_nonlinear_linearization",
        note="Numerical linearization of derive.whipple's reduced equations at the benchmark "
             "(central differences, step 1e-6, tolerance 1e-6 relative to the largest entry of "
             "M^-1 K, M^-1 C): " + numbers + "."))
    out.append(_claim(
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
    out.append(_claim(
        "thesis:(2.7)", "ch. 2.2, eq. (2.7)",
        "The linearization of (2.4) is M z'' + C z' + K z = 0; M, the mass matrix, is a principal "
        "block of the kinetic matrix, hence symmetric and positive definite; C damping, K stiffness.",
        "holds" if (sym and eig.min() > 0 and g2_match) else "wrong",
        test="test_chapter2_mass_matrix",
        note=f"M of derive.linearize is symmetric (exact); at the benchmark its eigenvalues are "
             f"{_fmt(eig[0])}, {_fmt(eig[1])} kg m^2 (positive; random bicycles in the test); the "
             "form is that of derive.linearize, with (M, C, K)_thesis = S (M, v C1, g K0 + v^2 K2) S, "
             "S = diag(1, -1) (thesis:A.M, thesis:A.C, thesis:A.K)."))
    return out


def chapter3():
    out = []
    t, Vs, a_r = sp.symbols("t V a_r", positive=True)
    xi = sp.Function("xi")(t)
    phi_r = xi + Vs / a_r * t             # inverse of xi = phi_r - V t / a_r
    chain = (sp.simplify(phi_r.diff(t, 2) - xi.diff(t, 2)) == 0
             and sp.simplify(phi_r.diff(t) - (xi.diff(t) + Vs / a_r)) == 0)
    for eq, text in (("(3.1)", r"\ddot\xi = g_1(z, \dot z, \dot\xi + V/a_r)"),
                     ("(3.2)", r"\ddot z = g_2(z, \dot z, \dot\xi + V/a_r)")):
        out.append(_claim(
            f"thesis:{eq}", f"ch. 3, eq. {eq}",
            text + r", with \xi = \phi_r - \tfrac{V}{a_r} t; the steady motions become the equilibria "
            r"(z, \xi) = (0, \xi(0))",
            "holds" if chain else "wrong", test="test_chapter3_change_of_variables",
            note="Chain rule, symbolically: phi_r = xi + V t / a_r gives phi_r'' = xi'' and phi_r' = "
                 "xi' + V/a_r; that the right sides do not depend on xi itself is (2.3)-(2.4)."))
    M, C, K = _generic("m"), _generic("c"), _generic("k")
    s = sp.Symbol("s")
    A = pz.first_order_matrix(M, C, K)
    Ap = pz.first_order_printed(M, C, K)
    direct = sp.expand((M * s**2 + C * s + K).det())
    charA = sp.expand(sp.cancel((s * sp.eye(4) - A).det() * M.det()))
    printed_differs = not (Ap - A).applyfunc(sp.cancel).is_zero_matrix
    a_right = sp.expand(charA - direct) == 0
    out.append(_claim(
        "thesis:(3.3)", "ch. 3, before and at eq. (3.3)",
        r"\dot z = v,\ \dot v = -M^{-1} C z - M^{-1} K z, i.e. (\dot z, \dot v) = A (z, v) with "
        r"A = \begin{pmatrix} 0 & 1 \\ -M^{-1}K & -M^{-1}C \end{pmatrix}",
        "typo" if (printed_differs and a_right) else ("holds" if a_right else "wrong"),
        correct=r"\dot z = v,\quad \dot v = -M^{-1} C v - M^{-1} K z",
        test="test_chapter3_first_order_system",
        note="The first-order system is printed with C z where C v is meant; as printed it would be "
             "v' = -M^-1 (C + K) z, not the matrix A printed next to it. A itself is right: "
             "det M det(s 1 - A) = det(M s^2 + C s + K) for generic 2 x 2 M, C, K (symbolic)."))
    lam_ = sp.Symbol("lambda")
    Kt, Ct = -M.inv() * K, -M.inv() * C
    step1 = (M * (lam_**2 * sp.eye(2) - lam_ * Ct - Kt) - (M * lam_**2 + C * lam_ + K)).applyfunc(sp.cancel)
    out.append(_claim(
        "thesis:3-eigenvalue-equation", "ch. 3, before (3.4)",
        r"With \tilde K = -M^{-1}K, \tilde C = -M^{-1}C, \lambda is an eigenvalue of A iff "
        r"\det(\lambda^2 1 - \lambda\tilde C - \tilde K) = 0, which, since \det M \ne 0, is "
        r"equivalent to \det(M\lambda^2 - \lambda M\tilde C - M\tilde K) = 0",
        "holds" if (step1.is_zero_matrix and a_right) else "wrong",
        test="test_chapter3_first_order_system",
        note="Symbolic, generic 2 x 2 matrices: M (lambda^2 1 - lambda C~ - K~) = M lambda^2 + "
             "lambda C + K, and det M det(s 1 - A) = det(M s^2 + C s + K)."))
    out.append(_claim(
        "thesis:(3.4)", "ch. 3, eq. (3.4)",
        r"\lambda \text{ is an eigenvalue of } A \Leftrightarrow \det(M\lambda^2 + C\lambda + K) = 0",
        "holds" if a_right else "wrong", test="test_chapter3_first_order_system",
        note="det M det(s 1 - A) = det(M s^2 + C s + K) identically (generic M, C, K; det M != 0)."))
    a = _generic("a")
    star_det = sp.expand(charpoly.star(a, a) / 2 - a.det()) == 0
    out.append(_claim(
        "thesis:3-star-det", "ch. 3, after the definition of *",
        r"\det a = \tfrac{1}{2} a * a", "holds" if star_det else "wrong",
        test="test_chapter3_star_operator",
        note="Symbolic, generic 2 x 2 a (the operator as printed: a11 b22 + a22 b11 - a12 b21 - a21 b12)."))
    half = sp.Rational(1, 2)
    st = charpoly.star
    expansion = (half * st(M, M) * s**4 + half * st(M, C) * s**3 + half * st(M, K) * s**2
                 + half * st(C, M) * s**3 + half * st(C, C) * s**2 + half * st(C, K) * s
                 + half * st(K, M) * s**2 + half * st(K, C) * s + half * st(K, K))
    final = M.det() * s**4 + st(M, C) * s**3 + (st(M, K) + C.det()) * s**2 + st(K, C) * s + K.det()
    exp_ok = (sp.expand(expansion - direct) == 0 and sp.expand(final - direct) == 0)
    out.append(_claim(
        "thesis:3-star-expansion", "ch. 3, before (3.5)",
        r"\det(M\lambda^2 + C\lambda + K) = \tfrac12 (M\lambda^2 + C\lambda + K) * (M\lambda^2 + "
        r"C\lambda + K) = \tfrac12 M*M\lambda^4 + \dots + \tfrac12 K*K = \det M\lambda^4 + (M*C)"
        r"\lambda^3 + (M*K + \det C)\lambda^2 + (K*C)\lambda + \det K",
        "holds" if exp_ok else "wrong", test="test_chapter3_star_operator",
        note="Symbolic, generic (not symmetric) 2 x 2 M, C, K; * is symmetric, so K*C = C*K."))
    alpha, beta, gamma, delta, eps = charpoly.thesis_coefficients(M, C, K)
    c35 = sp.expand(alpha * s**4 + beta * s**3 + gamma * s**2 + delta * s + eps - direct) == 0
    out.append(_claim(
        "thesis:(3.5)", "ch. 3, eq. (3.5) and the definitions before it",
        r"\alpha\lambda^4 + \beta\lambda^3 + \gamma\lambda^2 + \delta\lambda + \epsilon = 0 with "
        r"\alpha = \det M, \beta = M*C, \gamma = M*K + \det C, \delta = K*C, \epsilon = \det K",
        "holds" if c35 else "wrong", test="test_chapter3_star_operator",
        note="Symbolic, generic 2 x 2 M, C, K (derive.charpoly.thesis_coefficients)."))
    return out


def section31():
    qf = _quartic_facts()
    out = []
    nq = f"{qf['count']} seeded random quartics ({qf['stable']} stable), roots by construction"
    lin, coef = ours()
    pt = benchmark_point()
    a0b = _num(coef["a0"], pt)
    out.append(_claim(
        "thesis:(3.6)", "ch. 3.1, eq. (3.6)",
        r"f(\lambda) \equiv a_0\lambda^n + a_1\lambda^{n-1} + \dots + a_{n-1}\lambda + a_n,\ a_0 > 0",
        "holds" if a0b > 0 else "wrong", test="test_section31_definitions",
        note=f"A definition; the bicycle's polynomial (3.5) has this form with a_0 = alpha = det M = "
             f"{_fmt(a0b)} kg^2 m^4 > 0 at the benchmark."))
    a = sp.symbols("a0:5")
    H4 = sp.Matrix([[a[1], a[3], 0, 0], [a[0], a[2], a[4], 0], [0, a[1], a[3], 0], [0, a[0], a[2], a[4]]])
    minors = [H4[:k, :k].det() for k in range(1, 5)]
    ours_minors = hurwitz_minors(a)
    hm_ok = all(sp.expand(x - y) == 0 for x, y in zip(minors, ours_minors)) and \
        sp.expand(minors[1] - sp.Matrix([[a[1], a[3]], [a[0], a[2]]]).det()) == 0
    out.append(_claim(
        "thesis:3.1-hurwitz-determinants", "ch. 3.1, Hurwitz determinants",
        r"\Delta_1 = a_1,\ \Delta_2 = \begin{vmatrix} a_1 & a_3 \\ a_0 & a_2 \end{vmatrix},\ \dots,"
        r"\ \Delta_p = |a_1\, a_3\, a_5 \dots;\ a_0\, a_2\, a_4 \dots;\ 0\, a_1\, a_3 \dots;\ \dots\ a_p|,"
        r"\ a_j = 0 \text{ for } j > n",
        "holds" if hm_ok else "wrong", test="test_section31_definitions",
        note="For n = 4 the leading minors of the printed Hurwitz matrix are a1, a1 a2 - a0 a3, "
             "a3 (a1 a2 - a0 a3) - a1^2 a4 and a4 Delta_3 (symbolic)."))
    out.append(_claim(
        "thesis:3.1-routh-hurwitz", "ch. 3.1, Routh-Hurwitz conditions",
        "The roots of (3.6) have negative real part if and only if Delta_1 > 0, ..., Delta_n > 0.",
        "holds" if qf["hurwitz"] else "wrong", test="test_section31_quartic_criteria",
        note=f"A theorem (Gantmacher); checked for n = 4 on {nq}: agreement in every case."))
    out.append(_claim(
        "thesis:3.1-positive-coefficients", "ch. 3.1",
        "Positivity of all coefficients of (3.6) is a necessary but not sufficient condition for "
        "stability.",
        "holds" if qf["positive"] else "wrong", test="test_section31_quartic_criteria",
        note=f"Necessary: every stable one of {nq} has positive coefficients. Not sufficient: "
             "s^4 + s^3 + s^2 + s + 1 has the roots exp(+-2 pi i/5), exp(+-4 pi i/5), two with real "
             "part cos(72 deg) > 0."))
    lc = all(qf[f"lc{k}"] for k in (1, 2, 3, 4))
    out.append(_claim(
        "thesis:3.1-lienard-chipart", "ch. 3.1, Lienard-Chipart conditions",
        "The roots of (3.6) have negative real part iff one of the equivalent conditions holds: "
        "1. a_n, a_{n-2}, ... > 0 and Delta_1, Delta_3, ... > 0; 2. a_n, a_{n-2}, ... > 0 and "
        "Delta_2, Delta_4, ... > 0; 3. a_n, a_{n-1}, a_{n-3}, ... > 0 and Delta_1, Delta_3, ... > 0; "
        "4. a_n, a_{n-1}, a_{n-3}, ... > 0 and Delta_2, Delta_4, ... > 0.",
        "holds" if lc else "wrong", test="test_section31_quartic_criteria",
        note=f"For n = 4 (a0 > 0), all four variants agree with the roots on {nq} "
             "(and the property test of the test module, with hypothesis)."))
    alpha_b = a0b
    out.append(_claim(
        "thesis:(3.7)", "ch. 3.1.1, eq. (3.7)", r"\alpha = \det M > 0 \text{ because } M "
        r"\text{ is positive definite}",
        "holds" if alpha_b > 0 else "wrong", test="test_section31_definitions",
        note=f"det M = {_fmt(alpha_b)} at the benchmark; M positive definite on random bicycles "
             "(test); a positive definite matrix has a positive determinant."))
    for eq, cond, txt in (("(3.8)", "epsilon", r"\epsilon > 0"), ("(3.9)", "delta", r"\delta > 0"),
                          ("(3.10)", "beta", r"\beta > 0")):
        out.append(_claim(
            f"thesis:{eq}", f"ch. 3.1.1, eq. {eq}",
            txt + " (one of the conditions of Lienard-Chipart, variant 4, for the bicycle: "
            r"a_4 = \epsilon, a_3 = \delta, a_1 = \beta)",
            "holds" if qf["lc4"] else "wrong", test="test_section31_quartic_criteria",
            note=f"Variant 4 for n = 4 is a4, a3, a1 > 0 and Delta_2, Delta_4 > 0; it agrees with the "
                 f"roots on {nq}."))
    D1, D2, D3, D4 = hurwitz_minors(a)
    d2_ok = sp.expand(D2 - (a[1] * a[2] - a[0] * a[3])) == 0 and sp.expand(minors[1] - D2) == 0
    out.append(_claim(
        "thesis:(3.11)", "ch. 3.1.1, eq. (3.11)", r"\Delta_2 = \beta\gamma - \alpha\delta > 0",
        "holds" if (d2_ok and qf["lc4"]) else "wrong", test="test_section31_definitions",
        note="Delta_2 of the Hurwitz matrix with a0..a4 = alpha..epsilon (symbolic)."))
    d4_ok = (sp.expand(minors[3] - a[4] * (a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1]**2 * a[4])) == 0
             and sp.expand(D3 - (a[3] * D2 - a[1]**2 * a[4])) == 0)
    out.append(_claim(
        "thesis:(3.12)", "ch. 3.1.1, eq. (3.12) and the line before",
        r"\Delta_4 = \epsilon(\delta(\beta\gamma - \alpha\delta) - \beta^2\epsilon) > 0; with (3.8) "
        r"it may be replaced by \tilde\Delta_4 := \delta(\beta\gamma - \alpha\delta) - \beta^2\epsilon "
        r"= \delta\Delta_2 - \beta^2\epsilon > 0",
        "holds" if (d4_ok and qf["lc4"]) else "wrong", test="test_section31_definitions",
        note="Delta_4 = epsilon Delta_3 (symbolic, the 4 x 4 Hurwitz matrix), so given epsilon > 0, "
             "Delta_4 > 0 iff tilde Delta_4 = Delta_3 > 0."))
    fact_identity = sp.expand(D3 - (a[3] * D2 - a[1]**2 * a[4])) == 0
    out.append(_claim(
        "thesis:3.1.1-fact", "ch. 3.1.1, \"Fatto\" and its proof",
        "Fact. The stability conditions are equivalent to beta, delta, epsilon, tilde Delta_4 > 0. "
        "Proof: if beta, delta, epsilon, tilde Delta_4 > 0, then Delta_2 = (1/delta)(delta Delta_2) "
        "= (1/delta)(tilde Delta_4 + beta^2 epsilon) > 0.",
        "holds" if (fact_identity and qf["fact"]) else "wrong", test="test_section31_fact_and_remark",
        note=f"The proof's identity delta Delta_2 = tilde Delta_4 + beta^2 epsilon is exact "
             f"(symbolic); the equivalence with the roots holds on {nq}."))
    out.append(_claim(
        "thesis:3.1.1-remark", "ch. 3.1.1, \"Osservazione\"",
        "Remark. If the stability conditions (3.8)-(3.12) hold, then gamma > 0, which is therefore a "
        "necessary condition for stability.",
        "holds" if qf["gamma"] else "wrong", test="test_section31_fact_and_remark",
        note=f"beta gamma = Delta_2 + alpha delta > 0 with alpha, beta, delta > 0; every stable one of "
             f"{nq} has gamma > 0."))
    return out


@functools.lru_cache(maxsize=None)
def _speed_facts():
    """Speed structure of our coefficients and numbers at the benchmark."""
    lin, coef = ours()
    # K2's first column vanishes (exact), so for M, C1, K0 generic and K2 = [[0, h12], [0, h22]]
    # the polynomial has the printed powers of v (symbolic identity, generic entries)
    k2_col = zero(lin["K2"][0, 0]) and zero(lin["K2"][1, 0])
    Mg, C1g, K0g = _generic("m"), _generic("c"), _generic("k")
    K2g = sp.Matrix([[0, sp.Symbol("h12")], [0, sp.Symbol("h22")]])
    g_, s_ = sp.symbols("g s")
    direct = sp.expand((Mg * s_**2 + v * C1g * s_ + g_ * K0g + v**2 * K2g).det())
    sc = charpoly.speed_coefficients(Mg, C1g, K0g, K2g, g=g_)
    polys = charpoly.polynomial_in_s(sc)
    generic = sp.expand(direct - sum(a * s_**(4 - k) for k, a in enumerate(polys))) == 0
    r0, r2, r4 = charpoly.hurwitz_coefficients(*sc)
    syms = sp.symbols("A0 B1 C0 C2 D1 D3 E0 E2")
    ps = charpoly.polynomial_in_s(syms)
    R0, R2, R4 = charpoly.hurwitz_coefficients(*syms)
    d3_ok = sp.expand(charpoly.hurwitz_delta3(ps) - v**2 * (R4 * v**4 + R2 * v**2 + R0)) == 0
    pt = benchmark_point()
    nums = {k: _num(e, pt) for k, e in coef.items()}
    return (k2_col and generic), d3_ok, nums


def section312():
    out = []
    structure, d3_ok, nums = _speed_facts()
    out.append(_claim(
        "thesis:3.1.2-speed-polynomials", "ch. 3.1.2",
        r"\epsilon = e_0 + e_2V^2,\ \delta = d_1V + d_3V^3,\ \beta = b_1V,\ "
        r"\tilde\Delta_4 = V^2(r_4V^4 + r_2V^2 + r_0), with e_0 .. r_0 independent of V",
        "holds" if (structure and d3_ok) else "wrong", test="test_section312_speed_structure",
        note="Exact: K2 of derive.linearize has a vanishing first column, and for such K2 (other "
             "entries generic) det(M s^2 + v C1 s + g K0 + v^2 K2) has exactly these powers of v (no "
             "v^4 in epsilon: det K2 = 0) and Delta_3 factors as printed (symbolic)."))
    lin, coef = ours()
    pt = benchmark_point()
    K0 = lin["K0"]
    sym = zero(K0[0, 1] - K0[1, 0])
    k11 = _num(K0[0, 0], pt)
    Mn = np.array(lin["M"].xreplace(pt).evalf(30), float)
    Kn = np.array((B["g"] * K0).xreplace(pt).evalf(30), float)
    s2 = np.linalg.eigvals(-np.linalg.solve(Mn, Kn))          # s^2 at v = 0
    ev0 = np.concatenate([np.sqrt(s2.astype(complex)), -np.sqrt(s2.astype(complex))])
    out.append(_claim(
        "thesis:3.1.2-unstable-at-rest", "ch. 3.1.2",
        "\"Physically we know that a bicycle is unstable at zero speed.\"",
        "holds" if (sym and k11 < 0 and ev0.real.max() > 0) else "wrong",
        test="test_section312_unstable_at_rest",
        note=f"At v = 0, K = g K0 is symmetric (exact) with K0[0,0] = m_T z_T < 0 for a mass centre "
             f"above the ground ({_fmt(k11)} kg m at the benchmark), so K is not positive "
             f"semidefinite and M s^2 + K has a real root s > 0 (benchmark: largest real part "
             f"{_fmt(ev0.real.max())} 1/s)."))
    # crossing conditions, exact for a quartic with the root i w
    w, p2, q2, al = sp.symbols("w p q alpha", positive=True)
    s = sp.Symbol("s")
    quartic = sp.Poly(sp.expand(al * (s**2 + w**2) * (s**2 + p2 * s + q2)), s).all_coeffs()
    cross_ok = sp.expand(charpoly.hurwitz_delta3(quartic)) == 0
    re_im = sp.expand((al * s**4 + sp.Symbol("b") * s**3 + sp.Symbol("g") * s**2 + sp.Symbol("d") * s
                       + sp.Symbol("e")).xreplace({s: sp.I * w}))
    al_, b_, g_, d_, e_ = al, sp.Symbol("b"), sp.Symbol("g"), sp.Symbol("d"), sp.Symbol("e")
    printed_sub = sp.expand(al_ * w**4 - sp.I * b_ * w**3 - g_ * w**2 + sp.I * d_ * w + e_)
    sub_ok = sp.expand(re_im - printed_sub) == 0
    out.append(_claim(
        "thesis:3.1.2-crossings", "ch. 3.1.2, items 1 and 2 and the text after",
        "A stable system can become unstable in two ways: 1. a negative real root becomes positive, "
        "passing through zero, which happens when epsilon = 0 (substitute lambda = 0 in (3.5)); 2. the "
        "negative real part of a pair of complex conjugate roots becomes positive, the roots passing "
        "through the imaginary axis, which happens when tilde Delta_4 = 0 (substituting lambda = i w "
        "gives alpha w^4 - i beta w^3 - gamma w^2 + i delta w + epsilon = 0, hence gamma delta beta = "
        "alpha delta^2 + epsilon beta^2). Leaving the stable region along a curve happens where "
        "tilde Delta_4 = 0 and/or epsilon = 0; entering it where one of them is zero and the other >= 0.",
        "holds" if (cross_ok and sub_ok) else "wrong", test="test_section312_crossings",
        note="Exact: (3.5) at lambda = i w is as printed, and every quartic alpha (s^2 + w^2)(s^2 + "
             "p s + q) has tilde Delta_4 = 0 identically; on bicycles the closed-form boundaries "
             "(roots of epsilon and of r4 V^4 + r2 V^2 + r0) match an eigenvalue scan (test). The "
             "printed 'una, fra tilde Delta_4 = 0 e epsilon, e nulla' is read as 'one of tilde "
             "Delta_4 and epsilon is zero'."))
    roots_eps = -nums["e0"] / nums["e2"]
    xs = np.roots([nums["r4"], nums["r2"], nums["r0"]])
    weave = sorted(float(np.sqrt(x.real)) for x in xs if abs(x.imag) < 1e-12 and x.real > 0)
    out.append(_claim(
        "thesis:3.1.2-sign-changes", "ch. 3.1.2, last paragraph",
        "As V grows, epsilon can change sign once, tilde Delta_4 twice, so as a function of speed there "
        "are at most four different regions of stability/instability.",
        "holds" if structure and d3_ok else "wrong", test="test_section312_sign_changes",
        note="For V > 0 (V in R_+, ch. 2.1): epsilon = e0 + e2 V^2 has at most one positive root; "
             "tilde Delta_4 / V^2 is quadratic in V^2 (r4 V^4 + r2 V^2 + r0), at most two; stability "
             "can change only there (thesis:3.1.2-crossings; a sign change of delta = V(d1 + d3 V^2) "
             "alone cannot bound the stable set: at delta = 0, tilde Delta_4 = -beta^2 epsilon), so at "
             "most three boundary speeds and four regions. Counting both signs of V would double them. "
             f"Benchmark: epsilon = 0 at V = {np.sqrt(roots_eps):.4f} m/s (capsize), tilde Delta_4 = 0 "
             f"at V = {', '.join(f'{x:.4f}' for x in weave)} m/s (weave)."))
    return out


def appendix_a():
    out = []
    lin, coef = ours()
    Mb, Cb, Kb = hand.benchmark_matrices(lin)
    hp = hand._cached_parameters()
    results = {}
    for name, printed, theirs in (("M", pz.M, Mb), ("C", pz.C, Cb), ("K", pz.K, Kb)):
        mapped = hand.to_benchmark(printed)
        results[name] = all(zero(mapped[i] - theirs[i]) for i in range(4))
    out.append(_claim(
        "thesis:A.M", "App. A, matrix M",
        r"M = \begin{pmatrix} T_{yy} & F'_{\lambda y} + \frac{c_f}{c_w} T_{yz} \\ F'_{\lambda y} + "
        r"\frac{c_f}{c_w} T_{yz} & F'_{\lambda\lambda} + 2\frac{c_f}{c_w} F''_{\lambda z} + "
        r"\frac{c_f^2}{c_w^2} T_{zz} \end{pmatrix}",
        "holds" if results["M"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: with Hand's parameters from derive.hand (frames, parallel-axis theorem, steer "
             "axis) M equals S M S of derive.linearize, S = diag(1, -1) (chi = phi, psi = -delta)."))
    out.append(_claim(
        "thesis:A.C", "App. A, matrix C and the definition of H_f, H_r, H_t",
        r"C = \begin{pmatrix} 0 & -(H_f\cos\lambda + \frac{c_f}{c_w}H_t) + V(T_{yz}\frac{\cos\lambda}"
        r"{c_w} - \frac{c_f}{c_w} m_t\bar h_t) \\ H_f\cos\lambda + \frac{c_f}{c_w}H_t & V(\frac{\cos"
        r"\lambda}{c_w}(F''_{\lambda z} + \frac{c_f}{c_w}T_{zz}) + \frac{c_f}{c_w}\nu)\end{pmatrix}; "
        r"H_f = C_f\dot\phi_f, H_r = C_r\dot\phi_r, H_t = H_f + H_r, functions of V",
        "holds" if results["C"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: equals S (v C1) S of derive.linearize with H_f = IFyy v / rF, H_r = IRyy v / rR "
             "(C_f, C_r the wheels' axial moments, phidot = V / a at the steady motion), so C = V C1 "
             "with the spin terms proportional to V."))
    out.append(_claim(
        "thesis:A.K", "App. A, matrix K",
        r"K = \begin{pmatrix} -g m_t\bar h_t & g\nu - H_t V\frac{\cos\lambda}{c_w} - V^2\frac{\cos"
        r"\lambda}{c_w} m_t\bar h_t \\ g\nu & -g\nu\sin\lambda + V H_f\sin\lambda\frac{\cos\lambda}"
        r"{c_w} + V^2\frac{\cos\lambda}{c_w}\nu \end{pmatrix}",
        "holds" if results["K"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: equals S (g K0 + v^2 K2) S of derive.linearize (H_t V and V H_f are the "
             "gyroscopic parts of v^2 K2)."))
    tdefs = {k: pz.DEFINITIONS[k] for k in (pz.T_yy, pz.T_yz, pz.T_zz)}
    t_ok = all(zero(hand.to_benchmark(df) - hp[k]) for k, df in tdefs.items())
    out.append(_claim(
        "thesis:A.T", "App. A, second bullet",
        r"T_{yy} = m_r\bar h_r^2 + R_{\bar y\bar y} + m_f\bar h_f^2 + F_{\bar y\bar y},\ T_{yz} = "
        r"-m_r\bar h_r\bar l_r + R_{\bar y\bar z} - m_f\bar h_f(c_w + \bar l_f) + F_{\bar y\bar z},\ "
        r"T_{zz} = m_r\bar l_r^2 + R_{\bar z\bar z} + m_f(c_w + \bar l_f)^2 + F_{\bar z\bar z}: the "
        r"inertia components about the rear contact in x_r y_r z_r",
        "holds" if t_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: equal to the components of the whole bicycle's inertia tensor about the rear "
             "contact in Hand's axes, computed in derive.hand from the four bodies (rotation to "
             "Hand's axes, parallel-axis theorem); the products are tensor components "
             "(T_yz = -int y z dm)."))
    fll_ok = zero(hand.to_benchmark(pz.F_ll_def) - hp[pz.F_ll])
    out.append(_claim(
        "thesis:A.F-lambda-lambda", "App. A, third bullet",
        r"F'_{\lambda\lambda} = m_f d^2 + F_{\bar y\bar y}\sin^2\lambda - F_{\bar y\bar z}\sin 2\lambda "
        r"+ F_{\bar z\bar z}\cos^2\lambda, the front system's moment of inertia about the steer axis",
        "holds" if fll_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: equals n . I_S . n (front system's tensor about a point of the steer axis, n the "
             "axis' unit vector) computed in derive.hand."))
    for key, id_, where, defn, text, about in (
            (pz.F_ly, "thesis:A.F-lambda-y", "App. A, fourth bullet", pz.F_ly_def,
             r"F'_{\lambda y} = -m_f\bar h_f d - F_{\bar y y}\sin\lambda + F_{\bar y z}\cos\lambda, "
             r"the steer torque needed to roll the bicycle, from the front inertia tensor about the "
             r"intersection of the steer axis with the ground",
             "n . I_S . y_r about the axis' ground point S"),
            (pz.F_lz, "thesis:A.F-lambda-z", "App. A, fifth bullet", pz.F_lz_def,
             r"F''_{\lambda z} = m_f(c_w + \bar l_f)d - F_{\bar y z}\sin\lambda + F_{\bar z z}\cos"
             r"\lambda, the steer torque due to the yaw acceleration, from the front inertia tensor "
             r"about the intersection of the steer axis with the vertical through the rear contact",
             "n . I_Q . z_r about the point Q of the axis above the rear contact")):
        literal = hand.to_benchmark(defn, reading=False)
        literal_unmapped = any(sym in literal.free_symbols for sym in pz.READING)
        read_ok = zero(hand.to_benchmark(defn) - hp[key])
        verdict = "typo" if (literal_unmapped and read_ok) else ("holds" if read_ok else "wrong")
        out.append(_claim(
            id_, where, text, verdict,
            correct=sp.latex(defn.xreplace(pz.READING)), sympy_form=str(defn.xreplace(pz.READING)),
            test="test_appendix_A_definitions",
            note=f"Printed with single-barred components (F_{{ybar y}}, F_{{ybar z}}, F_{{zbar z}}), "
                 f"which the thesis does not define; read as the defined F_{{ybar ybar}}, F_{{ybar "
                 f"zbar}}, F_{{zbar zbar}} (parallel axes, about the mass centre) it is exact: equal "
                 f"to {about}, computed in derive.hand. The notation may come from the rendering of "
                 f"the document."))
    nu_ok = zero(hand.to_benchmark(pz.nu_def) + lin["K0"][0, 1])
    out.append(_claim(
        "thesis:A.nu", "App. A, last bullet", r"\nu = m_f d + \frac{c_f}{c_w} m_t \bar l_t",
        "holds" if nu_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: nu = -K0[0,1] of derive.linearize (the benchmark's S_A = m_A u_A + mu m_T x_T), "
             "with d = u_A, c_f / c_w = c cos(lam) / w, l_t = x_T."))
    return out


def _speed_split(expr):
    """(coefficient of V^0, of V^2) ... of an expression polynomial in V after H = h V."""
    e = sp.expand(_speed_scaled(expr))
    return {k: e.coeff(pz.V, k) for k in range(5)}


def appendix_b():
    out = []
    lin, coef = ours()
    # the App. A matrices in Hand's symbols (nu expanded, as App. B does)
    Mx, Cx, Kx = (m_.xreplace({pz.nu: pz.nu_def}) for m_ in (pz.M, pz.C, pz.K))
    thesis_coefs = charpoly.thesis_coefficients(Mx, Cx, Kx)

    def mapped_equal(printed, name):
        return zero(hand.to_benchmark(printed) - coef[name])

    pt = benchmark_point()
    # alpha
    a_ok = mapped_equal(pz.a0, "a0")
    out.append(_claim(
        "thesis:B.alpha", "App. B, alpha",
        r"\alpha = \det M = a_0 = T_{yy}F'_{\lambda\lambda} - (F'_{\lambda y})^2 + 2\frac{c_f}{c_w}"
        r"(T_{yy}F''_{\lambda z} - T_{yz}F'_{\lambda y}) + (\frac{c_f}{c_w})^2(T_{yy}T_{zz} - T_{yz}^2)",
        "holds" if a_ok else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: mapped by derive.hand it equals a0 = det M of derive.charpoly "
             f"({_fmt(_num(coef['a0'], pt))} at the benchmark)."))
    b_ok = mapped_equal(pz.b1, "b1") and hand_zero(pz.beta - thesis_coefs[1])
    out.append(_claim(
        "thesis:B.beta", "App. B, beta",
        r"\beta = M * C = b_1V = V[\frac{\cos\lambda}{c_w}(T_{yy}F''_{\lambda z} - T_{yz}F'_{\lambda y}) "
        r"+ \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(T_{yy}T_{zz} - T_{yz}^2) + \frac{c_f}{c_w}(T_{yy}m_f d "
        r"+ F'_{\lambda y}m_t\bar h_t) + (\frac{c_f}{c_w})^2(T_{yy}m_t\bar l_t + T_{yz}m_t\bar h_t)]",
        "holds" if b_ok else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: equals M * C of App. A in Hand's symbols (the spin terms cancel) and, mapped, b1 "
             f"of derive.charpoly ({_fmt(_num(coef['b1'], pt))} at the benchmark)."))
    # gamma
    c0_ok = mapped_equal(pz.c0, "c0")
    c2_read = pz.c2.xreplace(pz.READING)
    c2_literal_has_bad = any(s_ in pz.c2.free_symbols for s_ in (pz.h_t_nobar, pz.Tbar_yz))
    c2_read_ok = mapped_equal(c2_read, "c2")
    last = pz.H_t / pz.V * pz.m_t * pz.h_t + pz.H_f**2 / pz.V**2     # the printed last bracket
    assert c2_read.has(last)
    c2_fixed = c2_read.xreplace({last: pz.H_t / pz.V * pz.m_t * pz.h_t + pz.H_t**2 / pz.V**2})
    assert sp.expand(c2_fixed - (c2_read - MU**2 * pz.H_f**2 / pz.V**2
                                 + MU**2 * pz.H_t**2 / pz.V**2)) == 0
    c2_fixed_ok = mapped_equal(c2_fixed, "c2")
    diff = sp.factor(sp.expand(_speed_scaled(c2_read - c2_fixed)))
    hand_ok = hand_zero(pz.c0 + pz.V**2 * c2_fixed - thesis_coefs[2])
    c2_diff_num = _num(hand.to_benchmark(c2_read) - coef["c2"], pt)
    verdict = "typo" if (c0_ok and not c2_read_ok and c2_fixed_ok and hand_ok) else \
        ("holds" if (c0_ok and c2_read_ok and not c2_literal_has_bad) else "wrong")
    gamma_fixed = pz.c0 + pz.V**2 * c2_fixed
    out.append(_claim(
        "thesis:B.gamma", "App. B, gamma",
        r"\gamma = M * K + \det C = c_0 + c_2V^2 = [\dots] + V^2[\frac{H_f^2}{V^2}\cos^2\lambda + \dots"
        r" + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(T_{yy}m_t\bar l_t + m_t h_t\bar T_{yz}) + "
        r"(\frac{c_f}{c_w})^2(\frac{H_t}{V}m_t\bar h_t + \frac{H_f^2}{V^2})]",
        verdict, correct=sp.latex(gamma_fixed), sympy_form=str(gamma_fixed),
        test="test_appendix_B_coefficients",
        note=f"Parts: c0 holds (exact, equals c0 of derive.charpoly). c2: (i) 'm_t h_t T-bar_yz' has "
             f"its bar moved, read m_t h-bar_t T_yz; (ii) the last term has H_f^2/V^2 where det C gives "
             f"H_t^2/V^2 (det C = (H_f cos(lam) + (c_f/c_w) H_t)^2 - ...): printed minus correct = "
             f"{sp.sstr(diff)} (h = H/V), {c2_diff_num:.6g} kg^2 m^4 at the benchmark "
             f"(c2 = {_fmt(_num(coef['c2'], pt))}). With both fixed it is exact: equals M * K + det C "
             f"of App. A in Hand's symbols and, mapped, c2 of derive.charpoly."))
    # delta
    d1_ok = mapped_equal(pz.d1, "d1")
    d3_ok = mapped_equal(pz.d3, "d3")
    dh_ok = hand_zero(pz.delta - thesis_coefs[3])
    out.append(_claim(
        "thesis:B.delta", "App. B, delta",
        r"\delta = C * K = d_1V + d_3V^3 = V[\frac{\cos\lambda}{c_w}(-F''_{\lambda z}gm_t\bar h_t - "
        r"T_{yz}gm_fd) + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(-T_{zz}gm_t\bar h_t - T_{yz}gm_t\bar l_t)]"
        r" + V^3[\frac{H_f}{V}\frac{\cos\lambda}{c_w}m_t\bar h_t\cos\lambda + \frac{\cos\lambda}{c_w}"
        r"\cos\lambda\frac{H_fH_t}{V^2} + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(\frac{H_t^2}{V^2} + "
        r"\frac{H_t}{V}m_t\bar h_t)]",
        "holds" if (d1_ok and d3_ok and dh_ok) else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: d1, d3 equal those of derive.charpoly ({_fmt(_num(coef['d1'], pt))}, "
             f"{_fmt(_num(coef['d3'], pt))} at the benchmark) and C * K of App. A."))
    # epsilon
    e0_ok = mapped_equal(pz.e0, "e0")
    e2_ok = mapped_equal(pz.e2, "e2")
    star_kk = hand_zero(charpoly.star(Kx, Kx) - pz.epsilon)
    det_k = hand_zero(charpoly.det2(Kx) - pz.epsilon)
    verdict = "typo" if (e0_ok and e2_ok and det_k and not star_kk) else \
        ("holds" if (e0_ok and e2_ok and star_kk) else "wrong")
    out.append(_claim(
        "thesis:B.epsilon", "App. B, epsilon",
        r"\epsilon = K * K = e_0 + e_2V^2 = g^2[m_t\bar h_t\sin\lambda m_fd - m_f^2d^2 + \frac{c_f}{c_w}"
        r"(m_t^2\bar h_t\bar l_t\sin\lambda - 2m_fdm_t\bar l_t) - (\frac{c_f}{c_w})^2(m_t^2\bar l_t^2)] "
        r"+ V^2g[\frac{\cos\lambda}{c_w}(-m_t\bar h_t\frac{H_f}{V}\sin\lambda + \frac{H_t}{V}m_fd) + "
        r"\frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(\frac{H_t}{V}m_t\bar l_t)]",
        verdict, correct=r"\epsilon = \det K = \tfrac{1}{2} K * K = " + sp.latex(pz.epsilon),
        sympy_form=str(pz.epsilon), test="test_appendix_B_coefficients",
        note=f"'K * K' is twice det K (ch. 3: det a = a * a / 2); the expansion is det K and is exact: "
             f"e0, e2 equal those of derive.charpoly ({_fmt(_num(coef['e0'], pt))}, "
             f"{_fmt(_num(coef['e2'], pt))} at the benchmark); no V^4 term (det K2 = 0)."))
    # r4, r2, r0
    sy = sp.symbols("a0 b1 c0 c2 d1 d3 e0 e2")
    printed_r = pz.hurwitz_r(*sy)
    V = pz.V
    pol = charpoly.polynomial_in_s(sy, v=V)
    d3_expr = sp.expand(charpoly.hurwitz_delta3(pol))
    printed_d3 = sp.expand(pol[1] * pol[2] * pol[3] - pol[0] * pol[3]**2 - pol[4] * pol[1]**2)
    fac_ok = (sp.expand(d3_expr - V**2 * (printed_r[0] * V**4 + printed_r[1] * V**2 + printed_r[2])) == 0
              and sp.expand(printed_d3 - d3_expr) == 0)
    ours_r = charpoly.hurwitz_coefficients(*sy)     # (r0, r2, r4)
    for idx, name, k in ((0, "r4", 2), (1, "r2", 1), (2, "r0", 0)):
        ok = fac_ok and sp.expand(printed_r[idx] - ours_r[k]) == 0
        txt = {"r4": r"r_4 = b_1c_2d_3 - a_0d_3^2",
               "r2": r"r_2 = b_1c_0d_3 + b_1c_2d_1 - 2a_0d_1d_3 - e_2b_1^2",
               "r0": r"r_0 = b_1c_0d_1 - a_0d_1^2 - e_0b_1^2"}[name]
        out.append(_claim(
            f"thesis:B.{name}", f"App. B, {name}",
            r"\tilde\Delta_4 = \beta\gamma\delta - \alpha\delta^2 - \epsilon\beta^2 = V^2(r_4V^4 + "
            r"r_2V^2 + r_0),\ " + txt,
            "holds" if ok else "wrong", test="test_appendix_B_hurwitz",
            note=f"Exact for symbolic a0..e2: tilde Delta_4 of beta = b1 V, gamma = c0 + c2 V^2, delta = "
                 f"d1 V + d3 V^3, epsilon = e0 + e2 V^2 factors as printed (e4 = det K2 = 0), and {name} "
                 f"is derive.charpoly's ({_fmt(_num(coef[name], pt))} at the benchmark)."))
    out.append(Claim(
        id="thesis:B.r0-corrects-hand", source=SOURCE, where="App. B, footnote 2",
        statement="\"The expression found here for r_0 corrects (4.10) in [4]\" (Hand 1988).",
        verdict="unverifiable", correct="", test=TESTS + "test_unverifiable_references",
        note="Hand's thesis [4] is not available to this project; the printed r_0 itself holds "
             "(thesis:B.r0)."))
    return out


def appendix_c():
    out = []
    lin, coef = ours()
    prim = primitive()
    prim_w = primitive(with_wheels=True)

    def ours_at(name, sub):
        return coef[name].xreplace(sub)

    def mapped(expr, sub, reading=True):
        return hand.to_benchmark(expr, reading=reading).xreplace(sub)

    # primitive in Hand's terms
    hp = hand._cached_parameters()
    d_zero = zero(hp[pz.d].xreplace(prim)) and zero(hp[pz.c_f].xreplace(prim))
    H_zero = zero(hp[pz.H_f].xreplace(prim)) and zero(hp[pz.H_t].xreplace(prim))
    assert d_zero and H_zero, "primitive substitution does not give d = c_f = H = 0"
    Vv = v
    beta_ours = ours_at("b1", prim) * Vv
    delta_ours = (ours_at("d1", prim) * Vv + ours_at("d3", prim) * Vv**3)
    eps_ours = ours_at("e0", prim) + ours_at("e2", prim) * Vv**2
    alpha_ours = ours_at("a0", prim)
    # alpha chain
    chain_ok = all(zero(mapped(x, prim) - alpha_ours) for x in pz.C_alpha)
    literal_bad = any(s_ in pz.C_alpha[2].free_symbols for s_ in pz.READING)
    out.append(_claim(
        "thesis:C.alpha", "App. C, alpha",
        r"\alpha = T_{yy}F'_{\lambda\lambda} - (F'_{\lambda y})^2 = T_{yy}F_{\bar zz} - (F_{\bar yz})^2 = "
        r"(m_r\bar h_r^2 + R_{\bar yy} + m_f\bar h_f^2)F_{\bar zz} + (F_{\bar yy}F_{\bar zz} - "
        r"F_{\bar yz}^2) > 0",
        "typo" if (chain_ok and literal_bad) else ("holds" if chain_ok else "wrong"),
        correct=" = ".join(sp.latex(x.xreplace(pz.READING)) for x in pz.C_alpha) + " > 0",
        sympy_form=str(pz.C_alpha[2].xreplace(pz.READING)),
        test="test_appendix_C_primitive",
        note="Exact: every form of the chain, mapped, equals a0 of derive.charpoly with lam = c = 0, "
             "xH = w (d = 0), IRyy = IFyy = 0. Positive: F_yy F_zz - F_yz^2 >= 0 (front tensor positive "
             "semidefinite) and the first term > 0. Printed with single-barred components (R_{ybar y}, "
             "F_{zbar z}, ...), read as the defined doubly barred ones (see thesis:A.F-lambda-y)."))
    # beta: counterexample with a physical front frame (a slender rod tilted by t from vertical)
    first_ok = zero(mapped(pz.C_beta_first, prim) - beta_ours)
    bracket_ok = zero(mapped(pz.C_beta_bracketed, prim) - beta_ours)
    literal_ok = zero(mapped(pz.C_beta_literal, prim) - beta_ours)
    cex = beta_counterexample()
    b_cex = _num(beta_ours.xreplace({v: 1}), cex)
    b_bench = _num(beta_ours.xreplace({v: 1}), _made(prim))
    verdict = "typo" if (first_ok and bracket_ok and not literal_ok) else \
        ("holds" if literal_ok else "wrong")
    if verdict == "holds" and b_cex < 0:
        verdict = "needs-assumption"
    out.append(_claim(
        "thesis:C.beta", "App. C, beta",
        pz.C_beta_text, verdict,
        correct=sp.latex(pz.C_beta_bracketed.xreplace(pz.READING)) + r" > 0 \text{ only for suitable "
        r"parameters}", sympy_form=str(pz.C_beta_bracketed.xreplace(pz.READING)),
        test="test_appendix_C_primitive",
        note=f"Parts: the first form holds (exact, equals b1 V of derive.charpoly for the primitive "
             f"bicycle); the second has unbalanced brackets: read with all three terms inside "
             f"V/c_w [...] it is exact, read literally (the bracket closing after the first term) it is "
             f"not; single-barred components as in thesis:C.alpha. '> 0' needs an assumption on the "
             f"parameters (the thesis: 'typical values of the masses'): b1 = {_fmt(b_bench)} for the "
             f"benchmark made primitive, but b1 = {_fmt(b_cex)} < 0 for the same bicycle with a front "
             f"frame that is a slender rod (IHxx = I cos^2 t, IHzz = I sin^2 t, IHxz = I sin t cos t, "
             f"I = 3/10 kg m^2, tan(t/2) = 1/40) and a light front wheel (IFxx = 1/1000 kg m^2): the "
             f"term (-R_yz + m_r h_r l_r + m_f h_f(l_f + c_w)) F_yz can outweigh the others."))
    dl_ok = zero(mapped(pz.C_delta, prim) - delta_ours)
    dl_bad = any(s_ in pz.C_delta.free_symbols for s_ in pz.READING)
    out.append(_claim(
        "thesis:C.delta", "App. C, delta",
        r"\delta = -\frac{V}{c_w}F_{\bar zz}gm_t\bar h_t < 0",
        "typo" if (dl_ok and dl_bad) else ("holds" if dl_ok else "wrong"),
        correct=sp.latex(pz.C_delta.xreplace(pz.READING)) + " < 0",
        sympy_form=str(pz.C_delta.xreplace(pz.READING)), test="test_appendix_C_primitive",
        note="Exact: equals d1 V + d3 V^3 of derive.charpoly for the primitive bicycle (d3 = 0); "
             "negative for V > 0 since F_zz > 0, h_t > 0, m_t > 0. Printed with F_{zbar z} for "
             "F_{zbar zbar} (see thesis:C.alpha)."))
    ep_ok = zero(eps_ours)
    out.append(_claim(
        "thesis:C.epsilon", "App. C, epsilon", r"\epsilon = 0", "holds" if ep_ok else "wrong",
        test="test_appendix_C_primitive",
        note="Exact: e0 = e2 = 0 of derive.charpoly for the primitive bicycle (K has a zero second row "
             "and column: nu = 0, sin(lambda) = 0)."))
    delta_w = ours_at("d1", prim_w) * v + ours_at("d3", prim_w) * v**3
    dw_ok = zero(mapped(pz.C_delta_wheels, prim_w) - delta_w)
    bench_w = _made(prim_w)
    d1n, d3n = _num(ours_at("d1", prim_w), bench_w), _num(ours_at("d3", prim_w), bench_w)
    vstar = float(np.sqrt(-d1n / d3n))
    out.append(_claim(
        "thesis:C.delta-wheels", "App. C, delta with H_t, H_f > 0",
        r"\delta = V^3(\frac{1}{c_w}\frac{H_f}{V}m_t\bar h_t + \frac{1}{c_w}\frac{H_fH_t}{V^2}) - "
        r"\frac{V}{c_w}F_{\bar zz}gm_t\bar h_t > 0",
        "typo" if (dw_ok and dl_bad) else ("needs-assumption" if dw_ok else "wrong"),
        correct=sp.latex(pz.C_delta_wheels.xreplace(pz.READING)) + r" > 0 \iff V^2 > \frac{g\, m_t "
        r"\bar h_t F_{\bar z\bar z}}{\frac{H_f}{V}(m_t \bar h_t + \frac{H_t}{V})}",
        sympy_form=str(pz.C_delta_wheels.xreplace(pz.READING)), test="test_appendix_C_primitive",
        note=f"Parts: the expression is exact (equals d1 V + d3 V^3 of derive.charpoly with lam = c = 0, "
             f"d = 0, spin inertias kept), printed with F_{{zbar z}} (see thesis:C.alpha); '> 0' needs "
             f"V above a threshold, which App. C omits (ch. 3.2 says 'for large speeds'): for the "
             f"benchmark made primitive with its wheels, delta > 0 only for V > {vstar:.4f} m/s."))
    eps_w = ours_at("e0", prim_w) + ours_at("e2", prim_w) * v**2
    out.append(_claim(
        "thesis:C.epsilon-wheels", "App. C, epsilon with H_t, H_f > 0", r"\epsilon = 0",
        "holds" if zero(eps_w) else "wrong", test="test_appendix_C_primitive",
        note="Exact: e0 = e2 = 0 of derive.charpoly with lam = c = 0, d = 0 and the wheels' spin "
             "inertias kept."))
    out.append(Claim(
        id="thesis:C.delta-corrects-hand", source=SOURCE, where="App. C, footnote 1",
        statement="\"The expression given here for delta corrects the one in [4], p. 106.\"",
        verdict="unverifiable", correct="", test=TESTS + "test_unverifiable_references",
        note="Hand's thesis [4] is not available; the printed delta itself: thesis:C.delta."))
    # ch. 3.2 statements
    a_pos = True      # alpha > 0: thesis:C.alpha (positive definite front tensor)
    prim_signs = ("needs-assumption" if (b_cex < 0 and dl_ok and ep_ok and zero(eps_w)) else "holds")
    out.append(_claim(
        "thesis:3.2-primitive-signs", "ch. 3.2",
        "For the primitive model alpha, beta > 0, delta < 0, epsilon = 0 for all values of the speed; "
        "with H_t, H_f > 0: alpha, beta > 0, epsilon = 0 (conditions verified numerically in [4] 'for "
        "suitable speeds V and typical values of the masses').",
        prim_signs if a_pos else "wrong", test="test_appendix_C_primitive",
        note=f"alpha > 0, delta < 0, epsilon = 0 hold for every primitive bicycle (exact, thesis:C.alpha, "
             f"thesis:C.delta, thesis:C.epsilon); beta > 0 only for suitable parameters, as the thesis "
             f"itself says: b1 = {_fmt(b_cex)} for the counterexample of thesis:C.beta."))
    out.append(_claim(
        "thesis:3.2-never-stable", "ch. 3.2", "\"Therefore this model is never stable.\"",
        "holds" if ep_ok else "wrong", test="test_appendix_C_primitive",
        note="epsilon = 0 identically (exact), so s = 0 is a root at every speed and the motion is "
             "never asymptotically stable, whatever the signs of beta and delta."))
    out.append(_claim(
        "thesis:3.2-delta-wheels", "ch. 3.2",
        "With H_t, H_f > 0, \"delta becomes positive for large speeds, but since epsilon stays zero, "
        "the model is not stable.\"",
        "holds" if (dw_ok and d3n > 0 and zero(eps_w)) else "wrong",
        test="test_appendix_C_primitive",
        note=f"d3 = (H_f/V)(m_t h_t + H_t/V)/c_w > 0 (exact form, thesis:C.delta-wheels), so delta > 0 "
             f"above a speed ({vstar:.4f} m/s for the benchmark made primitive with its wheels); "
             f"epsilon = 0 identically."))
    out.append(epsilon_positive_claim())
    return out


def beta_counterexample():
    """A primitive bicycle (lam = c = 0, d = 0, no spin) with a physical front frame and b1 < 0:
    the benchmark with a slender-rod front frame tilted from the vertical, exact rationals."""
    pt = _made(primitive())
    tt = sp.Rational(1, 40)
    s_, c_ = 2 * tt / (1 + tt**2), (1 - tt**2) / (1 + tt**2)
    inertia = sp.Rational(3, 10)
    pt.update({B["IHxx"]: inertia * c_**2, B["IHzz"]: inertia * s_**2, B["IHxz"]: inertia * s_ * c_,
               B["IHyy"]: inertia, B["IFxx"]: sp.Rational(1, 1000)})
    return pt


def epsilon_positive_claim():
    """ch. 3.2: epsilon > 0 'with steer tilt lambda (positive or negative), with c_f != 0, or d != 0'."""
    lin, coef = ours()
    base = _made(primitive(with_wheels=True))
    e0, e2 = coef["e0"], coef["e2"]
    hp = hand._cached_parameters()
    w_ = base[B["w"]]
    cases = {}
    lam_t = sp.pi / 10
    for label, upd in (("lambda > 0", {B["lam"]: lam_t}), ("lambda < 0", {B["lam"]: -lam_t}),
                       ("c_f > 0", {B["c"]: sp.Rational(8, 100)}), ("c_f < 0", {B["c"]: -sp.Rational(8, 100)}),
                       ("d > 0", {B["xH"]: w_ + sp.Rational(5, 100)}),
                       ("d < 0", {B["xH"]: w_ - sp.Rational(5, 100)})):
        pt = {**base, **upd}
        # hold the other two of (lambda, c_f, d) at zero: for lambda != 0 keep d = 0 by moving xH
        if B["lam"] in upd:
            lam_v = upd[B["lam"]]
            # d = uA = (xA - w - c) cos lam - zA sin lam = 0  ->  xA = w + zA tan lam
            mH, mF, zH, rF = pt[B["mH"]], pt[B["mF"]], pt[B["zH"]], pt[B["rF"]]
            zA = (zH * mH - rF * mF) / (mH + mF)
            xA = w_ + zA * sp.tan(lam_v)
            pt[B["xH"]] = (xA * (mH + mF) - w_ * mF) / mH
        d_v = _num(hp[pz.d], pt)
        cf_v = _num(hp[pz.c_f], pt)
        e0n, e2n = _num(e0, pt), _num(e2, pt)
        if abs(e0n) < 1e-12 * abs(e2n):    # e0 = g^2 nu (m_t h_t sin(lam) - nu) = 0 when nu = 0
            e0n = 0.0
        pos = e2n > 0 or e0n > 0          # epsilon(V) = e0 + e2 V^2 positive for some V > 0
        vth = float(np.sqrt(-e0n / e2n)) if (e2n > 0 and e0n < 0) else None
        cases[label] = dict(d=d_v, c_f=cf_v, e0=e0n, e2=e2n, positive=pos, threshold=vth)
    parts_wrong = not cases["lambda > 0"]["positive"] and cases["lambda < 0"]["positive"]
    signs_matter = (not cases["c_f < 0"]["positive"] and cases["c_f > 0"]["positive"]
                    and not cases["d < 0"]["positive"] and cases["d > 0"]["positive"])
    verdict = "wrong" if parts_wrong else ("needs-assumption" if signs_matter else "holds")

    def desc(label):
        c = cases[label]
        if not c["positive"]:
            return f"{label}: epsilon < 0 at every V > 0 (e0 = {c['e0']:.4g}, e2 = {c['e2']:.4g})"
        if c["threshold"]:
            return f"{label}: epsilon > 0 for V > {c['threshold']:.4f} m/s"
        return f"{label}: epsilon > 0 at every V > 0"
    return _claim(
        "thesis:3.2-epsilon-positive", "ch. 3.2, last paragraph",
        "\"In [4] one finds that epsilon becomes positive, for example, with a steer-axis tilt lambda "
        "(positive or negative), with c_f != 0, or by moving the front mass centre off the steer axis, "
        "d != 0.\"",
        verdict,
        correct=r"\epsilon = e_0 + e_2 V^2 > 0 \text{ (for large } V\text{) with only } \lambda < 0,"
                r"\ \text{or only } c_f \bar l_t > 0,\ \text{or only } d > 0",
        test="test_section32_epsilon_positive",
        note="From the primitive bicycle with wheels (lambda = c_f = d = 0, epsilon = 0), one of "
             "(lambda, c_f, d) at a time made nonzero, the others held at zero, on derive.charpoly's "
             "e0 + e2 V^2 (the benchmark's masses and wheels): " + "; ".join(desc(k) for k in cases)
             + ". By App. B's own expansion: lambda alone gives epsilon = -V^2 g (cos lambda sin lambda"
             " / c_w) m_t h_t H_f/V, negative for lambda > 0; c_f alone gives e2 = g (c_f/c_w^2) H_t/V "
             "m_t l_t; d alone e2 = g H_t/V m_f d / c_w, while e0 < 0. So a positive tilt (the usual "
             "one) alone does not make epsilon positive, and c_f, d must be positive (front contact "
             "behind the axis, front mass centre ahead of it).")


def unverifiable():
    return [Claim(
        id="thesis:3.2-footnote-p", source=SOURCE, where="ch. 3.2, footnote 1",
        statement="\"In the program used in [4] to check the stability conditions, V is replaced by "
                  "V p with p = 5280 * 12 / 3600.\"",
        verdict="unverifiable", correct="", sympy=str(pz.p_footnote),
        test=TESTS + "test_unverifiable_references",
        note=f"p = {pz.p_footnote} = {float(pz.p_footnote)}: miles per hour to inches per second "
             "(5280 ft/mile, 12 in/ft, 3600 s/h). What [4]'s program did cannot be checked here.")]


_RESULT = {}


def claims():
    """All claims of the thesis, in ledger order."""
    if "rows" not in _RESULT:
        rows = []
        for part in (chapter1, chapter2, chapter3, section31, section312, appendix_a, appendix_b,
                     appendix_c, unverifiable):
            rows.extend(part())
        _RESULT["rows"] = rows
    return list(_RESULT["rows"])
