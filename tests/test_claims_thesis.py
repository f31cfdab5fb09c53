"""The claims of Pozza (2009) (derive.claims.thesis): each verdict re-checked here, so that a
change in the derivation or in the transcription that would change a verdict fails a test.

Exact identities are checked exactly (derive.identities.canonical, exact rationals); floating
comparisons state their tolerances."""

import math
import random

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from bicycles import random_bicycle
from derive import charpoly, hand, identities
from derive.models import whipple as par
from derive.claims import thesis, worst
from derive.claims.thesis import appendix_c, chapter2, numeric, reference
from derive.claims.thesis.quartics import (fact_conditions, hurwitz_minors, lienard_chipart,
                                           random_quartics)
from derive.references import pozza2009 as pz

B = par.BY_NAME
v = par.v

#: The verdict of every id; a change of verdict must be a deliberate edit here.
EXPECTED = {
    "thesis:1.2-l_f": "needs-assumption",
    "thesis:1.3-dof": "holds", "thesis:1.3-tangent-coordinates": "typo",
    "thesis:1.3-rolling-rear": "holds",
    "thesis:(2.1)": "wrong", "thesis:(2.2)": "holds", "thesis:(2.3)": "holds", "thesis:(2.4)": "holds",
    "thesis:2.1-steady-motion": "holds", "thesis:2.2-steady-state": "typo",
    "thesis:(2.5)": "holds", "thesis:(2.6)": "typo", "thesis:(2.7)": "holds",
    "thesis:(3.1)": "holds", "thesis:(3.2)": "holds", "thesis:(3.3)": "typo",
    "thesis:3-eigenvalue-equation": "holds", "thesis:(3.4)": "holds", "thesis:3-star-det": "holds",
    "thesis:3-star-expansion": "holds", "thesis:(3.5)": "holds", "thesis:(3.6)": "holds",
    "thesis:3.1-hurwitz-determinants": "holds", "thesis:3.1-routh-hurwitz": "holds",
    "thesis:3.1-positive-coefficients": "holds", "thesis:3.1-lienard-chipart": "holds",
    "thesis:(3.7)": "holds", "thesis:(3.8)": "holds", "thesis:(3.9)": "holds",
    "thesis:(3.10)": "holds", "thesis:(3.11)": "holds", "thesis:(3.12)": "holds",
    "thesis:3.1.1-fact": "holds", "thesis:3.1.1-remark": "holds",
    "thesis:3.1.2-speed-polynomials": "holds", "thesis:3.1.2-unstable-at-rest": "holds",
    "thesis:3.1.2-crossings": "holds", "thesis:3.1.2-sign-changes": "holds",
    "thesis:3.1.2-benchmark-interval": "holds",
    "thesis:A.M": "holds", "thesis:A.C": "holds", "thesis:A.K": "holds", "thesis:A.T": "holds",
    "thesis:A.F-lambda-lambda": "holds", "thesis:A.F-lambda-y": "notation",
    "thesis:A.F-lambda-z": "notation", "thesis:A.nu": "holds",
    "thesis:B.alpha": "holds", "thesis:B.beta": "holds", "thesis:B.gamma": "typo",
    "thesis:B.delta": "holds", "thesis:B.epsilon": "typo", "thesis:B.r4": "holds",
    "thesis:B.r2": "holds", "thesis:B.r0": "holds", "thesis:B.r0-corrects-hand": "unverifiable",
    "thesis:C.alpha": "notation", "thesis:C.beta": "typo", "thesis:C.delta": "notation",
    "thesis:C.epsilon": "holds", "thesis:C.delta-wheels": "needs-assumption",
    "thesis:C.epsilon-wheels": "holds", "thesis:C.delta-corrects-hand": "unverifiable",
    "thesis:3.2-primitive-signs": "needs-assumption", "thesis:3.2-never-stable": "holds",
    "thesis:3.2-delta-wheels": "holds", "thesis:3.2-epsilon-positive": "wrong",
    "thesis:3.2-footnote-p": "unverifiable",
}

REQUIRED = (
    [f"thesis:(2.{k})" for k in range(1, 8)] + [f"thesis:(3.{k})" for k in range(1, 13)]
    + ["thesis:A.M", "thesis:A.C", "thesis:A.K", "thesis:A.T", "thesis:A.F-lambda-lambda",
       "thesis:A.F-lambda-y", "thesis:A.F-lambda-z", "thesis:A.nu"]
    + [f"thesis:B.{k}" for k in ("alpha", "beta", "gamma", "delta", "epsilon", "r4", "r2", "r0")]
    + [f"thesis:C.{k}" for k in ("alpha", "beta", "delta", "epsilon", "delta-wheels",
                                 "epsilon-wheels")]
    + ["thesis:3.1.1-fact", "thesis:3.1.1-remark", "thesis:3.1.2-crossings",
       "thesis:3.1.2-sign-changes", "thesis:3.2-never-stable", "thesis:3.2-delta-wheels",
       "thesis:3.2-epsilon-positive"])

#: One worker derives the Whipple model and the claims once for every test that needs them
#: (pytest-xdist --dist loadgroup).
pytestmark = pytest.mark.xdist_group("derivation")


@pytest.fixture(scope="module")
def ledger(linearized):
    """The thesis's rows: from the expression cache when it holds the ledger under the current
    derivation key (make test derives it first, as make derive does), else computed here."""
    from derive import codegen
    rows = codegen.cached_claims()
    if rows is None:
        return {c.id: c for c in thesis.claims()}
    return {c.id: c for c in rows if c.id.startswith("thesis:")}


def verdict_of(ledger, id_):
    return ledger[id_].verdict


def _parts(ledger, id_):
    """The verdicts of a row's parts, in order; the row's verdict is the worst of them."""
    c = ledger[id_]
    got = [p.verdict for p in c.parts]
    assert c.verdict == worst(*got), id_
    return got


def zero(expr):
    return identities.canonical(sp.expand_trig(sp.sympify(expr))) == 0


def _generic(name):
    return sp.Matrix(2, 2, sp.symbols(f"{name}11 {name}12 {name}21 {name}22"))


# -- the ledger as a whole ----------------------------------------------------------------------
@pytest.mark.derive
def test_ledger_verdicts(ledger):
    """Every required id is present, every verdict is the expected one, every row names a test of
    this module that exists."""
    assert set(REQUIRED) <= set(ledger)
    assert {k: c.verdict for k, c in ledger.items()} == EXPECTED
    for c in ledger.values():
        module, name = c.test.split("::")
        assert module == "tests/test_claims_thesis.py" and callable(globals().get(name)), c.test
        assert c.statement and c.where and c.source.startswith("Pozza (2009)")
        if c.verdict in ("typo", "wrong"):
            assert c.correct, c.id
        if c.verdict != "holds":
            assert c.note or c.parts, c.id             # a multi-part row gives each part's reason


# -- ch. 1 ----------------------------------------------------------------------------------------
def _benchmark_numbers():
    """The benchmark's parameters by name (Meijaard et al. 2007, Table 1) as floats."""
    import json
    import pathlib
    data = json.loads((pathlib.Path(__file__).parent / "data" / "meijaard2007_benchmark.json")
                      .read_text())
    return {k: float(sp.sympify(v)) for k, v in data["parameters"].items()}, data


@pytest.mark.derive
def test_chapter1_lf_reference_point(ledger):
    """App. A's T_zz with l_f from the front contact is the whole bicycle's yaw inertia about the
    rear contact, computed here from the four bodies of the benchmark (parallel axes, numpy);
    with l_f from the rear contact ('similarly' to l_t) it is off by m_f ((c_w + x_f)^2 - x_f^2)."""
    P, _ = _benchmark_numbers()
    w = P["w"]
    # yaw moments (about vertical axes) and forward positions of the bodies (benchmark axes)
    bodies = {"R": (P["mR"], 0.0, P["IRxx"]), "B": (P["mB"], P["xB"], P["IBzz"]),
              "H": (P["mH"], P["xH"], P["IHzz"]), "F": (P["mF"], w, P["IFxx"])}
    T_zz = sum(Izz + m * x**2 for m, x, Izz in bodies.values())

    def system(names):
        m = sum(bodies[n][0] for n in names)
        x = sum(bodies[n][0] * bodies[n][1] for n in names) / m
        inertia = sum(bodies[n][2] + bodies[n][0] * (bodies[n][1] - x)**2 for n in names)
        return m, x, inertia
    m_r, x_r, R_zz = system("RB")
    m_f, x_f, F_zz = system("HF")

    def printed(l_f):          # App. A: T_zz = m_r l_r^2 + R_zz + m_f (c_w + l_f)^2 + F_zz
        return m_r * x_r**2 + R_zz + m_f * (w + l_f)**2 + F_zz
    assert math.isclose(printed(x_f - w), T_zz, rel_tol=1e-12)         # from the front contact
    off = printed(x_f) - T_zz                                           # from the rear contact
    assert math.isclose(off, m_f * ((w + x_f)**2 - x_f**2), rel_tol=1e-12) and off > 20
    from derive.claims.thesis import chapter1
    res, (lf_front, lf_rear) = chapter1.lf_readings()
    assert all(ok for ok, _ in res.values())
    assert math.isclose(res["T_zz"][1], off, rel_tol=1e-9)
    assert math.isclose(lf_front, x_f - w, rel_tol=1e-12) and math.isclose(lf_rear, x_f)
    assert verdict_of(ledger, "thesis:1.2-l_f") == "needs-assumption"


@pytest.mark.derive
def test_chapter1_dof(ledger):
    m = reference.model()
    q_e = {qi: 0 for qi in m.q}
    q_e[m.q[4]] = B["lam"]
    rank = m.constraint_matrix.xreplace(q_e).applyfunc(sp.trigsimp).rank()
    assert 4 * 6 - 3 * 5 == 9 and len(m.q) - 1 == 9 - 2 == 7 and len(m.u) - rank == 3
    assert rank - 1 == 4 and 14 - 4 == 10
    assert verdict_of(ledger, "thesis:1.3-dof") == "holds"


@pytest.mark.derive
def test_chapter1_tangent_coordinates(ledger):
    """The dependent speeds follow from roll, steer and rear wheel rates, not the other way."""
    m = reference.model()
    q_e = {qi: 0 for qi in m.q}
    q_e[m.q[4]] = B["lam"]
    A = m.constraint_matrix.xreplace(q_e).applyfunc(sp.trigsimp)
    from derive.models import whipple
    assert A.extract(list(range(5)), list(whipple.DEPENDENT)).rank() == 5
    assert A[:, 3].is_zero_matrix            # the roll rate is in no contact constraint
    assert verdict_of(ledger, "thesis:1.3-tangent-coordinates") == "typo"


@pytest.mark.derive
def test_chapter1_rolling_rear(ledger):
    m = reference.model()
    q, u = m.q, m.u
    sol = sp.solve(list((m.constraint_matrix * sp.Matrix(u))[:2, :]), [u[0], u[1]], dict=True)[0]
    theta, phid = -q[2], -(u[4] + u[5])
    assert sp.simplify(sol[u[0]] - B["rR"] * phid * sp.cos(theta)) == 0
    assert sp.simplify(sol[u[1]] + B["rR"] * phid * sp.sin(theta)) == 0
    # and not with the opposite sign of theta in X (the check can fail)
    assert sp.simplify(sol[u[1]] - B["rR"] * phid * sp.sin(theta)) != 0
    assert verdict_of(ledger, "thesis:1.3-rolling-rear") == "holds"


# -- ch. 2 ----------------------------------------------------------------------------------------
@pytest.mark.derive
def test_chapter2_reconstruction(ledger):
    """g is independent of X_r, Y_r, theta_r, phi_f, phi_r (1e-9 relative); f is not independent
    of theta_r: the contact-point rates turn with the heading."""
    acc = numeric.reduced_system()
    base = acc(*chapter2.STATE)
    scale = np.abs(base).max()
    assert scale > 1e-3
    for shift in chapter2.SHIFTS:
        assert np.abs(acc(*chapter2.STATE, extra=shift) - base).max() < 1e-9 * scale
    u0 = acc.speeds(*chapter2.STATE)
    u1 = acc.speeds(*chapter2.STATE, extra={2: 0.9})
    # heading turned by 0.9 rad: (u1, u2) rotate by 0.9, |(u1, u2)| unchanged, u3, u8 unchanged
    rot = np.array([[math.cos(0.9), -math.sin(0.9)], [math.sin(0.9), math.cos(0.9)]])
    assert np.allclose(u1[:2], rot @ u0[:2], rtol=1e-9, atol=1e-12)
    assert np.abs(u1[:2] - u0[:2]).max() > 0.1
    assert abs(u1[2] - u0[2]) < 1e-9 and abs(u1[7] - u0[7]) < 1e-9
    assert verdict_of(ledger, "thesis:(2.1)") == "wrong"
    for k in ("(2.2)", "(2.3)", "(2.4)"):
        assert verdict_of(ledger, f"thesis:{k}") == "holds"


@pytest.mark.derive
def test_chapter2_nonlinear_linearization(ledger):
    """Central differences of the nonlinear reduced equations at the benchmark (step 1e-6):
    g(0, 0, V/a_r) = 0, dg1 = 0, dg2/dphidot_r = 0, dg2/dz = -M^-1 K, dg2/dzdot = -M^-1 C
    (1e-6 relative to the largest entry)."""
    for speed in (3.0, 7.0):
        nl = numeric.numeric_linearization(speed)
        mk, mc = numeric.linear_prediction(speed)
        J = nl["J"]
        scale = max(np.abs(mk).max(), np.abs(mc).max())
        assert np.abs(nl["g0"]).max() < 1e-9 * scale
        assert np.abs(J[1]).max() < 1e-6 * scale                  # rear wheel row
        assert np.abs(J[[0, 2], 4]).max() < 1e-6 * scale          # d/dphidot_r
        assert np.abs(J[[0, 2]][:, :2] - mk).max() < 1e-6 * scale
        assert np.abs(J[[0, 2]][:, 2:4] - mc).max() < 1e-6 * scale
        assert np.abs(mc).max() > 1e-2          # the speed terms are really compared
    assert verdict_of(ledger, "thesis:(2.5)") == "holds"
    assert verdict_of(ledger, "thesis:(2.6)") == "typo"
    assert verdict_of(ledger, "thesis:2.2-steady-state") == "typo"
    assert verdict_of(ledger, "thesis:2.1-steady-motion") == "holds"


@pytest.mark.derive
def test_chapter2_mass_matrix(linearized, ledger):
    M = linearized["M"]
    assert zero(M[0, 1] - M[1, 0])
    f = sp.lambdify(par.SYMBOLS, M, "numpy")
    rng = random.Random(7)
    for _ in range(20):
        p = random_bicycle(rng)
        assert np.linalg.eigvalsh(np.array(f(*[p[n] for n in par.NAMES]), float)).min() > 0
    assert verdict_of(ledger, "thesis:(2.7)") == "holds"


# -- ch. 3 ----------------------------------------------------------------------------------------
@pytest.mark.derive
def test_chapter3_change_of_variables(ledger):
    t, V, a = sp.symbols("t V a", positive=True)
    xi = sp.Function("xi")(t)
    phi = xi + V / a * t
    assert sp.simplify(phi.diff(t, 2) - xi.diff(t, 2)) == 0
    assert sp.simplify(phi.diff(t) - xi.diff(t) - V / a) == 0
    assert verdict_of(ledger, "thesis:(3.1)") == verdict_of(ledger, "thesis:(3.2)") == "holds"


@pytest.mark.derive
def test_chapter3_first_order_system(ledger):
    """Printed 'vdot = -M^-1 C z - M^-1 K z' is not the printed A; A is right."""
    M, C, K = _generic("m"), _generic("c"), _generic("k")
    s = sp.Symbol("s")
    A = pz.first_order_matrix(M, C, K)
    Ap = pz.first_order_printed(M, C, K)
    assert not (Ap - A).applyfunc(sp.cancel).is_zero_matrix
    assert sp.expand(sp.cancel((s * sp.eye(4) - A).det() * M.det()) - (M * s**2 + C * s + K).det()) == 0
    # the corrected system is A: zdot = v, vdot = -M^-1 C v - M^-1 K z
    z, w = sp.Matrix(sp.symbols("z1 z2")), sp.Matrix(sp.symbols("w1 w2"))
    rhs = sp.Matrix.vstack(w, -M.inv() * C * w - M.inv() * K * z)
    assert (A * sp.Matrix.vstack(z, w) - rhs).applyfunc(sp.cancel).is_zero_matrix
    Kt, Ct = -M.inv() * K, -M.inv() * C
    lam = sp.Symbol("lambda")
    assert (M * (lam**2 * sp.eye(2) - lam * Ct - Kt) - (M * lam**2 + C * lam + K)).applyfunc(
        sp.cancel).is_zero_matrix
    assert verdict_of(ledger, "thesis:(3.3)") == "typo"
    assert verdict_of(ledger, "thesis:(3.4)") == "holds"
    assert verdict_of(ledger, "thesis:3-eigenvalue-equation") == "holds"


@pytest.mark.derive
def test_chapter3_star_operator(ledger):
    M, C, K = _generic("m"), _generic("c"), _generic("k")
    s = sp.Symbol("s")
    star = charpoly.star
    assert sp.expand(star(M, M) / 2 - M.det()) == 0
    assert sp.expand(star(M, M) - M.det()) != 0             # 'a * a' alone is not det a
    direct = sp.expand((M * s**2 + C * s + K).det())
    printed = M.det() * s**4 + star(M, C) * s**3 + (star(M, K) + C.det()) * s**2 \
        + star(K, C) * s + K.det()
    assert sp.expand(printed - direct) == 0
    for k in ("thesis:3-star-det", "thesis:3-star-expansion", "thesis:(3.5)"):
        assert verdict_of(ledger, k) == "holds"


@pytest.mark.derive
def test_section31_definitions(linearized, ledger):
    a = sp.symbols("a0:5")
    H = sp.Matrix([[a[1], a[3], 0, 0], [a[0], a[2], a[4], 0], [0, a[1], a[3], 0],
                   [0, a[0], a[2], a[4]]])
    d = [H[:k, :k].det() for k in range(1, 5)]
    assert sp.expand(d[1] - (a[1] * a[2] - a[0] * a[3])) == 0                       # (3.11)
    dt4 = a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1]**2 * a[4]
    assert sp.expand(d[3] - a[4] * dt4) == 0 and sp.expand(d[2] - dt4) == 0          # (3.12)
    a0 = charpoly.det2(linearized["M"]).xreplace(par.benchmark_values())
    assert float(a0) > 0                                                             # (3.7)
    for k in ("(3.6)", "(3.7)", "(3.11)", "(3.12)"):
        assert verdict_of(ledger, f"thesis:{k}") == "holds"
    assert verdict_of(ledger, "thesis:3.1-hurwitz-determinants") == "holds"


def _stable(roots):
    return bool(np.all(np.real(roots) < 0))


@pytest.mark.derive
def test_section31_quartic_criteria(ledger):
    """All four Lienard-Chipart variants and Routh-Hurwitz agree with numpy.roots on seeded
    random quartics; positive coefficients are necessary, not sufficient."""
    for a, _ in random_quartics(count=800, seed=5):
        s = _stable(np.roots(a))
        for variant in (1, 2, 3, 4):
            assert lienard_chipart(a, variant) == s
        assert all(x > 0 for x in hurwitz_minors(a)) == s
        if s:
            assert np.all(a > 0)
    a = np.ones(5)
    assert not _stable(np.roots(a)) and np.all(a > 0)
    for k in ("thesis:3.1-routh-hurwitz", "thesis:3.1-lienard-chipart",
              "thesis:3.1-positive-coefficients", "thesis:(3.8)", "thesis:(3.9)", "thesis:(3.10)"):
        assert verdict_of(ledger, k) == "holds"


def _quartic_from_roots(pairs, reals, scale):
    roots = [complex(r, i) for r, i in pairs] + [complex(r, -i) for r, i in pairs]
    roots += [complex(r, 0) for r in reals]
    return np.real(np.poly(roots)) * scale, np.array(roots)


_re = st.floats(-5, 5).filter(lambda x: abs(x) > 1e-2)


@st.composite
def quartics(draw):
    n_pairs = draw(st.integers(0, 2))
    pairs = [(draw(_re), draw(st.floats(0.05, 5))) for _ in range(n_pairs)]
    reals = [draw(_re) for _ in range(4 - 2 * n_pairs)]
    return _quartic_from_roots(pairs, reals, draw(st.floats(0.1, 10)))


@pytest.mark.derive
@settings(max_examples=400, deadline=None)
@given(quartics())
def test_lienard_chipart_property(q):
    """Property: for random quartics (a0 > 0), each Lienard-Chipart variant and the "Fatto"
    conditions hold iff numpy.roots finds every root in the open left half-plane."""
    a, roots = q
    found = np.roots(a)
    s = _stable(found)
    assert s == _stable(roots)     # real parts are >= 1e-2 from 0: numpy.roots gets the signs
    assert all(lienard_chipart(a, k) == s for k in (1, 2, 3, 4))
    assert fact_conditions(a) == s
    if s:
        assert a[2] > 0                      # the Osservazione


@pytest.mark.derive
def test_section31_fact_and_remark(ledger):
    a = sp.symbols("a0:5")
    D2 = a[1] * a[2] - a[0] * a[3]
    Dt4 = a[3] * D2 - a[1]**2 * a[4]
    assert sp.expand(a[3] * D2 - (Dt4 + a[1]**2 * a[4])) == 0          # proof of the Fatto
    assert sp.expand(a[1] * a[2] - (D2 + a[0] * a[3])) == 0            # Osservazione
    for ar, roots in random_quartics(count=800, seed=9):
        s = _stable(roots)
        assert fact_conditions(ar) == s
        if s:
            assert ar[2] > 0
    assert verdict_of(ledger, "thesis:3.1.1-fact") == "holds"
    assert verdict_of(ledger, "thesis:3.1.1-remark") == "holds"


# -- ch. 3.1.2 -----------------------------------------------------------------------------------
@pytest.mark.derive
def test_section312_speed_structure(linearized, ledger):
    assert zero(linearized["K2"][0, 0]) and zero(linearized["K2"][1, 0])
    # exact at a rational point: det K is e0 + e2 v^2 with our e0, e2
    _, coef = reference.ours()
    K = B["g"] * linearized["K0"] + v**2 * linearized["K2"]
    rng = random.Random(4)
    pt = identities.random_point(rng)
    vv = sp.Rational(7, 3)
    lhs = identities.to_algebraic(charpoly.det2(K)).xreplace(pt).xreplace({v: vv})
    rhs = identities.to_algebraic(coef["e0"] + coef["e2"] * v**2).xreplace(pt).xreplace({v: vv})
    assert sp.nsimplify(lhs - rhs) == 0
    assert verdict_of(ledger, "thesis:3.1.2-speed-polynomials") == "holds"


@pytest.mark.derive
def test_section312_unstable_at_rest(ledger):
    from bikegen import whipple
    rng = random.Random(3)
    for p in [whipple.benchmark_parameters()] + [random_bicycle(rng) for _ in range(10)]:
        assert whipple.eigenvalues(p, 1e-9).real.max() > 0.1
    assert verdict_of(ledger, "thesis:3.1.2-unstable-at-rest") == "holds"


def _boundary_bicycles():
    from bikegen import whipple
    rng = random.Random(12)
    return [whipple.benchmark_parameters()] + [random_bicycle(rng) for _ in range(6)]


@pytest.mark.derive
def test_section312_crossings(ledger):
    """At every closed-form boundary (epsilon = 0 or tilde Delta_4 = 0 with a1 a3 > 0) an eigenvalue
    is on the imaginary axis (1e-6 1/s), and every change of stability on a fine speed scan lies
    within two grid steps of a closed-form boundary."""
    from bikegen import whipple
    w, p, q, al = sp.symbols("w p q alpha", positive=True)
    s = sp.Symbol("s")
    coeffs = sp.Poly(sp.expand(al * (s**2 + w**2) * (s**2 + p * s + q)), s).all_coeffs()
    assert sp.expand(charpoly.hurwitz_delta3(coeffs)) == 0
    speeds = np.linspace(0.01, 15.0, 6000)
    dv = speeds[1] - speeds[0]
    for bike in _boundary_bicycles():
        b = whipple.boundaries(bike)
        bounds = [x for x in np.concatenate([b["weave"], b["capsize"]]) if np.isfinite(x) and x < 15]
        for x in bounds:
            assert np.abs(whipple.eigenvalues(bike, x).real).min() < 1e-6
        stable = whipple.eigenvalues(bike, speeds).real.max(axis=-1) < 0
        changes = speeds[1:][stable[1:] != stable[:-1]]
        for x in changes:
            assert any(abs(x - y) <= 2 * dv for y in bounds), (x, bounds)
        assert np.array_equal(stable, whipple.is_stable(bike, speeds))
    # the converse fails: a root of tilde Delta_4 with delta/beta < 0 is a real pair +-a, not a
    # crossing (the benchmark with trail c = -0.01 m); the kernels report no weave speed there
    bike = dict(whipple.benchmark_parameters(), c=-0.01)
    coef = whipple.coefficients(bike)                   # a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4
    b1, d1, d3, r0, r2, r4 = (float(coef[i]) for i in (1, 4, 5, 8, 9, 10))
    roots = np.sort(np.sqrt(np.roots([r4, r2, r0]).real))
    assert np.allclose(roots, [0.409, 2.629], atol=1e-3)
    for V, pair in zip(roots, (2.862, 0.631)):
        assert (d1 + d3 * V**2) / b1 < 0
        ev = whipple.eigenvalues(bike, V)
        assert np.abs(ev.imag).max() < 1e-9                      # all four real
        assert np.min(np.abs(ev.real - pair)) < 1e-3 and np.min(np.abs(ev.real + pair)) < 1e-3
    assert np.all(np.isnan(whipple.boundaries(bike)["weave"]))
    from derive.claims.thesis import section31
    ex = section31.crossing_counterexample()
    assert np.allclose([r["V"] for r in ex], roots, rtol=1e-9)
    assert all(r["delta/beta"] < 0 for r in ex)
    note = ledger["thesis:3.1.2-crossings"].note
    assert "0.409, 2.629 m/s" in note and "a1 a3 > 0" in note
    assert _parts(ledger, "thesis:3.1.2-crossings") == ["holds"] * 3
    assert verdict_of(ledger, "thesis:3.1.2-crossings") == "holds"


@pytest.mark.derive
def test_section312_benchmark_interval(ledger):
    """The benchmark's stable interval from the closed forms of ch. 3.1.2 has the published ends
    (Meijaard et al. 2007: 4.2924, 6.0243 m/s, 1e-9 m/s) and agrees with an eigenvalue scan of
    the generated kernels (0..10 m/s, step 1 mm/s: stable exactly within the interval)."""
    from bikegen import whipple
    from derive.claims.thesis import section31
    _, data = _benchmark_numbers()
    v_w, v_c = float(data["speeds"]["weave"]), float(data["speeds"]["capsize"])
    weave, capsize, (lo, hi, step, connected) = section31.benchmark_interval()
    assert len(weave) == 1 and abs(weave[0] - v_w) < 1e-9 and abs(capsize - v_c) < 1e-9
    speeds = np.linspace(0.0, 10.0, 10001)[1:]
    stable = whipple.eigenvalues(whipple.benchmark_parameters(), speeds).real.max(axis=-1) < 0
    assert np.array_equal(stable, (speeds > v_w) & (speeds < v_c))
    assert connected and abs(lo - v_w) <= step and abs(hi - v_c) <= step
    assert verdict_of(ledger, "thesis:3.1.2-benchmark-interval") == "holds"


@pytest.mark.derive
def test_section312_sign_changes(ledger):
    """On random bicycles, for V > 0: epsilon changes sign at most once, tilde Delta_4 at most
    twice, and stability at most three times (scan 0.01..30 m/s)."""
    from bikegen import whipple
    rng = random.Random(8)
    speeds = np.linspace(0.01, 30.0, 3000)
    for _ in range(30):
        p = random_bicycle(rng)
        a = whipple.charpoly(p, speeds)
        eps = a[..., 4]
        dt4 = charpoly.hurwitz_delta3([a[..., k] for k in range(5)])
        assert np.count_nonzero(np.diff(np.sign(eps))) <= 1
        assert np.count_nonzero(np.diff(np.sign(dt4))) <= 2
        st_ = whipple.is_stable(p, speeds)
        assert np.count_nonzero(np.diff(st_.astype(int))) <= 3
    assert verdict_of(ledger, "thesis:3.1.2-sign-changes") == "holds"


# -- App. A ---------------------------------------------------------------------------------------
@pytest.mark.derive
def test_state_map_is_derived():
    """chi = phi, psi = -delta from the rotation axes; Hand's axes right, forward, up."""
    assert hand.state_map() == sp.diag(1, -1)
    assert list(hand.X_R) == [0, 1, 0] and list(hand.Y_R) == [1, 0, 0] and list(hand.Z_R) == [0, 0, -1]


@pytest.mark.derive
def test_appendix_A_matrices(linearized, ledger):
    """Exact: App. A's M, C, K through the mapping equal S (M, v C1, g K0 + v^2 K2) S; with S = 1
    (no sign change of the steer angle) they do not."""
    Mb, Cb, Kb = hand.benchmark_matrices(linearized)
    for printed, ours in ((pz.M, Mb), (pz.C, Cb), (pz.K, Kb)):
        mapped = hand.to_benchmark(printed)
        assert all(zero(mapped[i] - ours[i]) for i in range(4))
    assert not zero(hand.to_benchmark(pz.M)[0, 1] - linearized["M"][0, 1])
    assert not zero(hand.to_benchmark(pz.C)[1, 0] - v * linearized["C1"][1, 0])
    for k in ("A.M", "A.C", "A.K"):
        assert verdict_of(ledger, f"thesis:{k}") == "holds"


@pytest.mark.derive
def test_appendix_A_definitions(linearized, ledger):
    hp = hand.parameters()
    for sym in (pz.T_yy, pz.T_yz, pz.T_zz, pz.F_ll):
        assert zero(hand.to_benchmark(pz.DEFINITIONS[sym]) - hp[sym])
    for sym in (pz.F_ly, pz.F_lz):
        literal = hand.to_benchmark(pz.DEFINITIONS[sym], reading=False)
        assert literal.free_symbols & set(pz.READING)          # undefined symbols as printed
        assert zero(hand.to_benchmark(pz.DEFINITIONS[sym]) - hp[sym])
    assert zero(hand.to_benchmark(pz.nu_def) + linearized["K0"][0, 1])
    # the sign of d is fixed by F'_ly: with d reversed the printed definition fails
    flipped = pz.F_ly_def.xreplace(pz.READING).xreplace({pz.d: -pz.d})
    assert not zero(hand.to_benchmark(flipped) - hp[pz.F_ly])
    for k in ("A.T", "A.F-lambda-lambda", "A.nu"):
        assert verdict_of(ledger, f"thesis:{k}") == "holds"
    for k in ("A.F-lambda-y", "A.F-lambda-z"):
        assert verdict_of(ledger, f"thesis:{k}") == "notation"


# -- App. B ---------------------------------------------------------------------------------------
@pytest.mark.derive
def test_appendix_B_coefficients(linearized, ledger):
    _, coef = reference.ours()
    for printed, name in ((pz.a0, "a0"), (pz.b1, "b1"), (pz.c0, "c0"), (pz.d1, "d1"),
                          (pz.d3, "d3"), (pz.e0, "e0"), (pz.e2, "e2")):
        assert zero(hand.to_benchmark(printed) - coef[name]), name
    mu = pz.c_f / pz.c_w
    c2_read = pz.c2.xreplace(pz.READING)
    assert not zero(hand.to_benchmark(c2_read) - coef["c2"])                    # as printed
    fixed = c2_read - mu**2 * pz.H_f**2 / pz.V**2 + mu**2 * pz.H_t**2 / pz.V**2
    assert zero(hand.to_benchmark(fixed) - coef["c2"])                          # corrected
    K = pz.K.xreplace({pz.nu: pz.nu_def})
    eps_printed = pz.epsilon.xreplace({pz.lam: B["lam"]})
    assert zero(charpoly.det2(K).xreplace({pz.lam: B["lam"]}) - eps_printed)
    assert not zero(charpoly.star(K, K).xreplace({pz.lam: B["lam"]}) - eps_printed)
    for k in ("alpha", "beta", "delta"):
        assert verdict_of(ledger, f"thesis:B.{k}") == "holds"
    # printed - correct of gamma's V^2 coefficient, (c_f/c_w)^2 (h_f^2 - h_t^2), h = H/V, from
    # the benchmark's numbers directly (Meijaard et al. 2007, Table 1): -0.00445 kg^2 m^2
    P = {sym.name: float(val) for sym, val in par.benchmark_values().items()}
    h_f = P["IFyy"] / P["rF"]
    h_t = h_f + P["IRyy"] / P["rR"]
    ratio = P["c"] * math.cos(P["lam"]) / P["w"]
    slip = ratio**2 * (h_f**2 - h_t**2)
    assert math.isclose(slip, -0.00445125, rel_tol=1e-5)
    printed = float(hand.to_benchmark(c2_read).xreplace(par.benchmark_values()))
    assert math.isclose(printed - float(coef["c2"].xreplace(par.benchmark_values())), slip,
                        rel_tol=1e-9)
    assert f"{slip:.6g} kg^2 m^2" in ledger["thesis:B.gamma"].parts[2].why
    assert _parts(ledger, "thesis:B.gamma") == ["holds", "notation", "typo"]
    assert _parts(ledger, "thesis:B.epsilon") == ["typo", "holds"]
    assert verdict_of(ledger, "thesis:B.gamma") == "typo"
    assert verdict_of(ledger, "thesis:B.epsilon") == "typo"


@pytest.mark.derive
def test_appendix_B_hurwitz(linearized, ledger):
    sy = sp.symbols("a0 b1 c0 c2 d1 d3 e0 e2")
    V = pz.V
    pol = charpoly.polynomial_in_s(sy, v=V)
    r4, r2, r0 = pz.hurwitz_r(*sy)
    d3 = pol[1] * pol[2] * pol[3] - pol[0] * pol[3]**2 - pol[4] * pol[1]**2
    assert sp.expand(d3 - V**2 * (r4 * V**4 + r2 * V**2 + r0)) == 0
    # and against the generated kernel's r0, r2, r4 at the benchmark (1e-10 relative)
    from bikegen import whipple
    k = whipple.coefficients(whipple.benchmark_parameters())
    vals = dict(zip(charpoly.COEFFICIENTS, k))
    sub = {s_: vals[s_.name] for s_ in sy}
    for name, ex in (("r4", r4), ("r2", r2), ("r0", r0)):
        assert math.isclose(float(ex.xreplace(sub)), vals[name], rel_tol=1e-10)
    for k_ in ("r4", "r2", "r0"):
        assert verdict_of(ledger, f"thesis:B.{k_}") == "holds"


@pytest.mark.derive
def test_unverifiable_references(ledger):
    assert pz.p_footnote == sp.Rational(5280 * 12, 3600) == sp.Rational(88, 5)
    for k in ("thesis:B.r0-corrects-hand", "thesis:C.delta-corrects-hand", "thesis:3.2-footnote-p"):
        assert verdict_of(ledger, k) == "unverifiable"


# -- App. C and ch. 3.2 -------------------------------------------------------------------------
@pytest.mark.derive
def test_appendix_C_primitive(linearized, ledger):
    _, coef = reference.ours()
    prim, prim_w = reference.primitive(), reference.primitive(with_wheels=True)

    def mapped(e, sub):
        return hand.to_benchmark(e).xreplace(sub)

    a0 = coef["a0"].xreplace(prim)
    for form in pz.C_alpha:
        assert zero(mapped(form, prim) - a0)
    beta = coef["b1"].xreplace(prim) * v
    assert zero(mapped(pz.C_beta_first, prim) - beta)
    assert zero(mapped(pz.C_beta_bracketed, prim) - beta)
    assert not zero(mapped(pz.C_beta_literal, prim) - beta)
    delta = coef["d1"].xreplace(prim) * v + coef["d3"].xreplace(prim) * v**3
    assert zero(mapped(pz.C_delta, prim) - delta)
    assert zero(coef["e0"].xreplace(prim)) and zero(coef["e2"].xreplace(prim))
    assert zero(coef["e0"].xreplace(prim_w)) and zero(coef["e2"].xreplace(prim_w))
    delta_w = coef["d1"].xreplace(prim_w) * v + coef["d3"].xreplace(prim_w) * v**3
    assert zero(mapped(pz.C_delta_wheels, prim_w) - delta_w)
    # beta < 0 for a physical primitive bicycle (exact rationals)
    cex = appendix_c.beta_counterexample()
    IH = sp.Matrix([[cex[B["IHxx"]], cex[B["IHxz"]]], [cex[B["IHxz"]], cex[B["IHzz"]]]])
    assert IH.det() >= 0 and cex[B["IHyy"]] <= cex[B["IHxx"]] + cex[B["IHzz"]]
    b1_cex = coef["b1"].xreplace({**prim, **cex})
    assert sp.nsimplify(b1_cex) < 0
    assert float(coef["b1"].xreplace(reference.made(prim))) > 0
    # delta with wheels positive only above a speed (benchmark made primitive)
    pt = reference.made(prim_w)
    d1, d3 = float(coef["d1"].xreplace(pt)), float(coef["d3"].xreplace(pt))
    assert d1 < 0 < d3
    # the speed above which delta > 0 (the unqualified '> 0' of App. C fails below it)
    assert math.isclose(math.sqrt(-d1 / d3), 1.3354, abs_tol=1e-4)
    assert f"V > {math.sqrt(-d1 / d3):.4f} m/s" in ledger["thesis:C.delta-wheels"].parts[2].why
    assert verdict_of(ledger, "thesis:C.alpha") == "notation"
    assert verdict_of(ledger, "thesis:C.delta") == "notation"
    assert _parts(ledger, "thesis:C.beta") == ["holds", "typo", "notation", "needs-assumption"]
    assert verdict_of(ledger, "thesis:C.beta") == "typo"
    assert _parts(ledger, "thesis:C.delta-wheels") == ["holds", "notation", "needs-assumption"]
    assert verdict_of(ledger, "thesis:C.delta-wheels") == "needs-assumption"
    assert _parts(ledger, "thesis:3.2-primitive-signs") == ["holds", "needs-assumption", "holds",
                                                            "holds"]
    assert verdict_of(ledger, "thesis:C.epsilon") == "holds"
    assert verdict_of(ledger, "thesis:C.epsilon-wheels") == "holds"
    assert verdict_of(ledger, "thesis:3.2-primitive-signs") == "needs-assumption"
    assert verdict_of(ledger, "thesis:3.2-never-stable") == "holds"
    assert verdict_of(ledger, "thesis:3.2-delta-wheels") == "holds"


@pytest.mark.derive
def test_section32_epsilon_positive(linearized, ledger):
    """From the primitive bicycle with wheels, a positive steer tilt alone makes epsilon negative
    (App. B's own e2 and ours): the printed 'positive or negative' is wrong."""
    _, coef = reference.ours()
    sub = reference.primitive(with_wheels=True)
    sub.pop(B["lam"])
    # keep d = 0 for lam != 0: xH such that u_A = 0 (c = 0)
    mA = B["mH"] + B["mF"]
    zA = (B["zH"] * B["mH"] - B["rF"] * B["mF"]) / mA
    xA = B["w"] + zA * sp.sin(B["lam"]) / sp.cos(B["lam"])
    sub[B["xH"]] = (xA * mA - B["w"] * B["mF"]) / B["mH"]
    assert zero(hand.parameters()[pz.d].xreplace(sub))
    e0, e2 = coef["e0"].xreplace(sub), coef["e2"].xreplace(sub)
    assert zero(e0)
    # e2 = g m_T z_T S_F sin(lam) cos(lam) / w (exact), negative for lam > 0 since z_T < 0
    mT = B["mR"] + B["mB"] + B["mH"] + B["mF"]
    zT = (-B["rR"] * B["mR"] + B["zB"] * B["mB"] + B["zH"] * B["mH"] - B["rF"] * B["mF"]) / mT
    expected = B["g"] * mT * zT * B["IFyy"] / B["rF"] * sp.sin(B["lam"]) * sp.cos(B["lam"]) / B["w"]
    assert zero(sp.simplify(e2 - expected))
    pt = dict(par.benchmark_values())
    assert float(e2.xreplace(pt)) < 0
    pt[B["lam"]] = -pt[B["lam"]]
    assert float(e2.xreplace(pt)) > 0
    # the c_f cases: with lam = 0 and the front mass centre kept at x = w, d = -c (exact); with
    # it moved along with the axis (d = 0), App. B's own e0, e2 give the threshold
    base = reference.primitive(with_wheels=True)
    c_sym = B["c"]
    moved = {**base, c_sym: c_sym}
    assert zero(hand.parameters()[pz.d].xreplace(moved) + c_sym)
    Pn = {sym.name: float(val) for sym, val in par.benchmark_values().items()}
    m_t = Pn["mR"] + Pn["mB"] + Pn["mH"] + Pn["mF"]
    l_t = (Pn["mB"] * Pn["xB"] + (Pn["mH"] + Pn["mF"]) * Pn["w"]) / m_t   # x_A = w + c moves too
    H_t = Pn["IFyy"] / Pn["rF"] + Pn["IRyy"] / Pn["rR"]
    note = ledger["thesis:3.2-epsilon-positive"].note
    for c in (0.08,):
        l_tc = l_t + (Pn["mH"] + Pn["mF"]) * c / m_t
        e0n = -Pn["g"]**2 * (c / Pn["w"])**2 * m_t**2 * l_tc**2
        e2n = Pn["g"] * c / Pn["w"]**2 * H_t * m_t * l_tc
        assert f"c_f > 0, d = 0: epsilon > 0 for V > {math.sqrt(-e0n / e2n):.4f} m/s" in note
    assert "c_f < 0, d = 0: epsilon < 0 at every V > 0" in note and "(d = -0.08 m)" in note
    assert verdict_of(ledger, "thesis:3.2-epsilon-positive") == "wrong"


# -- the run-time conversion -------------------------------------------------------------------
_NAMES = {
    "m_r": pz.m_r, "m_f": pz.m_f, "m_t": pz.m_t, "l_r": pz.l_r, "h_r": pz.h_r, "l_f": pz.l_f,
    "h_f": pz.h_f, "l_t": pz.l_t, "h_t": pz.h_t, "R_yy": pz.R_yy, "R_yz": pz.R_yz,
    "R_zz": pz.R_zz, "F_yy": pz.F_yy, "F_yz": pz.F_yz, "F_zz": pz.F_zz, "T_yy": pz.T_yy,
    "T_yz": pz.T_yz, "T_zz": pz.T_zz, "d": pz.d, "c": pz.c, "c_w": pz.c_w, "c_f": pz.c_f,
    "lam": pz.lam, "F_ll": pz.F_ll, "F_ly": pz.F_ly, "F_lz": pz.F_lz, "nu": pz.nu,
    "a_r": pz.a_r, "a_f": pz.a_f, "C_r": pz.C_r, "C_f": pz.C_f, "g": pz.g,
}


@pytest.mark.derive
def test_bikegen_hand_matches_symbolic_mapping():
    """bikegen.hand.hand_parameters against derive.hand's symbolic mapping at random bicycles
    (1e-12 relative), and broadcasting over arrays."""
    from bikegen import hand as rt
    assert set(_NAMES) == set(rt.HAND_NAMES)
    hp = hand.parameters()
    funcs = {k: sp.lambdify(par.SYMBOLS, hp[s], "numpy") for k, s in _NAMES.items()}
    rng = random.Random(21)
    bikes = [random_bicycle(rng) for _ in range(25)]
    for p in bikes:
        got = rt.hand_parameters(p)
        for k, f in funcs.items():
            want = float(f(*[p[n] for n in par.NAMES]))
            assert math.isclose(float(got[k]), want, rel_tol=1e-12, abs_tol=1e-12), k
    stacked = {k: np.array([b[k] for b in bikes]).reshape(5, 5) for k in bikes[0]}
    stacked["g"] = 9.81
    arr = rt.hand_parameters(stacked)
    assert arr["T_yz"].shape == (5, 5)
    assert math.isclose(arr["T_yz"][2, 3], float(rt.hand_parameters(bikes[13])["T_yz"]), rel_tol=1e-14)


@pytest.mark.derive
def test_bikegen_thesis_matrices_match_kernels():
    """App. A from Hand's parameters (bikegen.hand) equals S (M, v C1, g K0 + v^2 K2) S of the
    generated kernel at random bicycles and speeds (1e-10 relative)."""
    from bikegen import hand as rt
    from bikegen import whipple
    rng = random.Random(22)
    S = np.diag([1.0, -1.0])
    for _ in range(10):
        p = random_bicycle(rng)
        M, C1, K0, K2 = whipple.canonical(p)
        for speed in (0.5, 4.0, 9.0):
            Mt, Ct, Kt = rt.thesis_matrices(rt.hand_parameters(p), speed)
            for a, b in ((Mt, S @ M @ S), (Ct, S @ (speed * C1) @ S),
                         (Kt, S @ (p["g"] * K0 + speed**2 * K2) @ S)):
                assert np.allclose(a, b, rtol=1e-10, atol=1e-10 * np.abs(b).max())
    Mt, _, _ = rt.thesis_matrices(rt.hand_parameters(whipple.benchmark_parameters()),
                                  np.array([1.0, 2.0, 3.0]))
    assert Mt.shape == (3, 2, 2)
