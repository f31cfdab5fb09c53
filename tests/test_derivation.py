"""Symbolic consistency: the Kane's-method derivation against the benchmark's closed form,
and the identities of the characteristic polynomial. All checks are exact."""

import random

import pytest
import sympy as sp

from derive import charpoly, identities
from derive.models import whipple as parameters
from derive.references import meijaard2007

pytestmark = [pytest.mark.derive, pytest.mark.xdist_group("derivation")]

ENTRIES = [(name, i, j) for name in ("M", "C1", "K0", "K2") for i in range(2) for j in range(2)]


@pytest.mark.parametrize("name,i,j", ENTRIES)
def test_linearized_matrices_equal_benchmark_closed_form(linearized, name, i, j):
    """Exact: the difference reduces to 0 modulo sin^2 + cos^2 = 1 (Groebner normal form)."""
    ours = linearized[name][i, j]
    ref = meijaard2007.closed_form()[name][i, j]
    assert identities.canonical(ours - ref) == 0


def test_linearized_matrices_at_rational_points(linearized):
    """Exact rational arithmetic at random points, with sin/cos of lam from a rational
    parameterization -- a second, independent way to the same identity."""
    ref = meijaard2007.closed_form()
    ours = [linearized[n][i, j] for n, i, j in ENTRIES]
    theirs = [ref[n][i, j] for n, i, j in ENTRIES]
    a = identities.rational_points(ours, count=4, seed=11)
    b = identities.rational_points(theirs, count=4, seed=11)
    assert a == b
    assert all(isinstance(x, sp.Rational) for row in a for x in row)


def test_identity_check_can_fail(linearized):
    """The exact check is not vacuous: a small change to one entry is detected by both methods."""
    p = parameters.BY_NAME
    wrong = linearized["M"][0, 1] + p["mH"] * p["zH"] * p["c"] / 1000
    ref = meijaard2007.closed_form()["M"][0, 1]
    assert identities.canonical(wrong - ref) != 0
    a = identities.rational_points([wrong], count=2, seed=3)
    b = identities.rational_points([ref], count=2, seed=3)
    assert a != b


def test_torques_enter_as_the_benchmark_says(linearized):
    """f = [roll torque, steer torque] with unit coefficients (Meijaard et al. 2007, eq. 2.1)."""
    assert linearized["B"] == sp.eye(2)


def test_rear_wheel_row_decouples(linearized):
    """Rear wheel row: (IRyy + IFyy (rR/rF)^2 + mT rR^2) u6' = T6 (speed constant at first order)."""
    p = parameters.BY_NAME
    mT = p["mR"] + p["mB"] + p["mH"] + p["mF"]
    expected = p["IRyy"] + p["IFyy"] * (p["rR"] / p["rF"])**2 + mT * p["rR"]**2
    assert sp.simplify(linearized["rear_wheel_inertia"] - expected) == 0


def test_K2_first_column_vanishes(linearized):
    """So det K2 = 0 and epsilon = e0 + e2 v^2 has no v^4 term."""
    assert linearized["K2"][0, 0] == 0 and linearized["K2"][1, 0] == 0


def _generic(name):
    return sp.Matrix(2, 2, sp.symbols(f"{name}11 {name}12 {name}21 {name}22"))


def test_star_operator_properties():
    """Pozza (2009) ch. 3: * is bilinear and symmetric and det a = (a * a) / 2."""
    a, b, c = _generic("a"), _generic("b"), _generic("c")
    t = sp.Symbol("t")
    assert sp.expand(charpoly.star(a, a) / 2 - a.det()) == 0
    assert sp.expand(charpoly.star(a, b) - charpoly.star(b, a)) == 0
    assert sp.expand(charpoly.star(a + t * c, b) - charpoly.star(a, b) - t * charpoly.star(c, b)) == 0


def test_characteristic_polynomial_identity():
    """det(M s^2 + C s + K) = alpha s^4 + beta s^3 + gamma s^2 + delta s + epsilon (eq. 3.5) for
    generic (not symmetric) 2 x 2 matrices, by direct expansion."""
    M, C, K = _generic("m"), _generic("c"), _generic("k")
    s = sp.Symbol("s")
    direct = sp.expand((M * s**2 + C * s + K).det())
    alpha, beta, gamma, delta, epsilon = charpoly.thesis_coefficients(M, C, K)
    assert sp.expand(direct - (alpha * s**4 + beta * s**3 + gamma * s**2 + delta * s + epsilon)) == 0


def test_speed_structure_of_the_coefficients():
    """With C = v C1, K = g K0 + v^2 K2 and K2's first column zero, the coefficients are
    a0, b1 v, c0 + c2 v^2, d1 v + d3 v^3, e0 + e2 v^2 (App. B)."""
    M, C1, K0 = _generic("m"), _generic("c"), _generic("k")
    K2 = sp.Matrix([[0, sp.Symbol("h12")], [0, sp.Symbol("h22")]])
    g, v, s = sp.symbols("g v s")
    direct = sp.expand((M * s**2 + v * C1 * s + g * K0 + v**2 * K2).det())
    a = charpoly.polynomial_in_s(charpoly.speed_coefficients(M, C1, K0, K2, g=g), v=v)
    ours = sum(ak * s**(4 - k) for k, ak in enumerate(a))
    assert sp.expand(direct - ours) == 0


def test_hurwitz_determinant_factorization():
    """Delta3 = beta gamma delta - alpha delta^2 - epsilon beta^2 = v^2 (r4 v^4 + r2 v^2 + r0)
    with r4, r2, r0 as printed in App. B."""
    a0, b1, c0, c2, d1, d3, e0, e2, v = sp.symbols("a0 b1 c0 c2 d1 d3 e0 e2 v")
    a = charpoly.polynomial_in_s((a0, b1, c0, c2, d1, d3, e0, e2), v=v)
    r0, r2, r4 = charpoly.hurwitz_coefficients(a0, b1, c0, c2, d1, d3, e0, e2)
    lhs = charpoly.hurwitz_delta3(a)
    assert sp.expand(lhs - v**2 * (r4 * v**4 + r2 * v**2 + r0)) == 0
    # and it is the Hurwitz determinant of order 3 of the quartic
    h = sp.Matrix([[a[1], a[3], 0], [a[0], a[2], a[4]], [0, a[1], a[3]]])
    assert sp.expand(h.det() - lhs) == 0


def test_imaginary_axis_crossing_condition():
    """At Delta3 = 0 with a1 a3 > 0 the quartic has the roots +-i w, w^2 = a3 / a1 (ch. 3.1.2)."""
    rng = random.Random(5)
    for _ in range(5):
        a0, a1, a3 = (sp.Rational(rng.randint(1, 50), rng.randint(1, 9)) for _ in range(3))
        a2 = sp.Rational(rng.randint(1, 90), rng.randint(1, 7))
        a4 = (a3 * (a1 * a2 - a0 * a3)) / a1**2          # makes Delta3 = 0
        w2 = a3 / a1
        s = sp.I * sp.sqrt(w2)
        assert sp.simplify(a0 * s**4 + a1 * s**3 + a2 * s**2 + a3 * s + a4) == 0


def test_generated_kernels_match_the_derivation(linearized):
    """The generated numpy kernel (SymPy -> CasADi -> printer -> template) evaluates the
    derived expressions: compared with SymPy's own evaluation at random designs, 1e-13 relative."""
    import numpy as np
    from bikegen import whipple

    from bicycles import random_bicycle

    rng = random.Random(2)
    exprs = [linearized[n][i, j] for n, i, j in ENTRIES]
    for _ in range(3):
        point = random_bicycle(rng)
        subs = {parameters.BY_NAME[k]: sp.Float(val, 30) for k, val in point.items()}
        want = np.array([float(e.evalf(25, subs=subs)) for e in exprs])
        got = np.concatenate([m.ravel() for m in whipple.canonical(point, backend="numpy")])
        assert np.allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
