"""The generic n-degree-of-freedom stability analyses (derive/analyses/stability.py at derive
time, bikegen/stability.py at run time): exactly the hard-wired 2-DOF Whipple code for n = 2
(symbolically, and bit for bit on the kernels' coefficients), and against eigenvalues for n = 3."""

import json
import math
import random
import time
import warnings

import numpy as np
import pytest
import sympy as sp

from bicycles import random_bicycle, stack
from bikegen import bicycles, stability
from derive import charpoly
from derive.analyses import stability as symbolic
from bikegen import whipple

#: Measured bicycles break the triangle inequality of their inertias by a few per cent.
pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality:UserWarning")

G, V, S = sp.symbols("g v s")


def _matrix(name, n):
    return sp.Matrix(n, n, lambda r, c: sp.Symbol(f"{name}{r}{c}"))


def _symbolic_model(n):
    return [_matrix(name, n) for name in ("M", "C", "K", "H")]


class Model:
    """A layout, its conditions and table spec, and a numpy evaluation of the table from
    numeric matrices (for tests only: the kernels will be generated)."""

    def __init__(self, M, C1, K0, K2):
        n = M.shape[0]
        self.N = 2 * n
        start = time.perf_counter()
        self.layout = symbolic.charpoly_layout(M, C1, K0, K2, G, V, S)
        self.conditions = symbolic.lienard_chipart_conditions(self.layout, self.N)
        self.seconds = time.perf_counter() - start
        self.spec, self.columns = symbolic.table_spec(self.layout, self.conditions, self.N)
        self.symbols = symbolic.coefficient_symbols(self.layout)
        entries = [G] + [x for m in (M, C1, K0, K2) for x in m if x.free_symbols]
        base = [expr for _, expr in self.columns[:len(self.layout)]]
        derived = [expr for _, expr in self.columns[len(self.layout):]]
        self._base = sp.lambdify(entries, base, "numpy")
        self._derived = sp.lambdify(list(self.symbols.values()), derived, "numpy")
        self._entries = entries

    def complete(self, base):
        """Table from the layout's columns (rows (m, len(layout))): the Hurwitz columns added."""
        derived = np.stack(np.broadcast_arrays(*self._derived(*base.T)), axis=-1)
        return np.concatenate([base, derived], axis=-1)

    def table(self, g, matrices):
        """Table of designs from gravity g (m/s^2, scalar or (m,)) and (m, n, n) numeric M, C1,
        K0, K2 (the symbols' names pick the entries)."""
        values = {}
        for name, mat in zip("MCKH", matrices):
            for r in range(mat.shape[1]):
                for c in range(mat.shape[2]):
                    values[f"{name}{r}{c}"] = mat[:, r, c]
        args = [np.broadcast_to(g, matrices[0].shape[:1])]
        args += [values[x.name] for x in self._entries[1:]]
        base = np.stack(np.broadcast_arrays(*self._base(*args)), axis=-1)
        return self.complete(base)


def _whipple_structure():
    """Symbolic 2 x 2 matrices with the Whipple's structure: K2's first column vanishes (the
    benchmark's K2 in tests/data, whipple.canonical), so det K2 = 0 and e4 drops out."""
    M, C1, K0, K2 = _symbolic_model(2)
    K2[0, 0] = K2[1, 0] = 0
    return M, C1, K0, K2


@pytest.fixture(scope="module")
def full2():
    return Model(*_symbolic_model(2))


@pytest.fixture(scope="module")
def whipple_model():
    return Model(*_whipple_structure())


@pytest.fixture(scope="module")
def full3():
    return Model(*_symbolic_model(3))


def _condition(model, name):
    return next(c for c in model.conditions if c["name"] == name)


# -- symbolic, exact --------------------------------------------------------------------------
def test_2x2_layout_is_pozza_appendix_b(full2):
    """Every term equals derive.charpoly.speed_coefficients term by term, e4 = det K2 (exact)."""
    M, C1, K0, K2 = _symbolic_model(2)
    want = dict(zip(charpoly.COEFFICIENTS, charpoly.speed_coefficients(M, C1, K0, K2, G)))
    want["e4"] = K2.det()
    assert [t.name for t in full2.layout] == list(charpoly.COEFFICIENTS[:8]) + ["e4"]
    for t in full2.layout:
        assert sp.expand(t.expr - want[t.name]) == 0, t.name
        assert t.i == "abcde".index(t.name[0]) and t.j == int(t.name[1:])


def test_whipple_structure_drops_e4(whipple_model):
    assert [t.name for t in whipple_model.layout] == list(charpoly.COEFFICIENTS[:8])
    assert whipple_model.spec["columns"] == list(charpoly.COEFFICIENTS[:8]) + [
        "D3_0", "D3_2", "D3_4"]


def test_delta3_is_pozza_r0_r2_r4(whipple_model, full2):
    """Delta3 = v^2 (r0 + r2 v^2 + r4 v^4) with derive.charpoly.hurwitz_coefficients exactly;
    with e4 present, r4 gains -b1^2 e4 (the term a1^2 a4 of Delta3)."""
    syms = whipple_model.symbols
    r = charpoly.hurwitz_coefficients(*(syms[name] for name in charpoly.COEFFICIENTS[:8]))
    assert [(c["kind"], c["name"], c["shift"]) for c in whipple_model.conditions] == [
        ("coefficient", "a4", 0), ("coefficient", "a3", 1), ("coefficient", "a1", 1),
        ("hurwitz", "D3", 2)]
    d3 = _condition(whipple_model, "D3")
    assert [p for p, _ in d3["terms"]] == [0, 2, 4]
    for (_, expr), want in zip(d3["terms"], r):
        assert sp.expand(expr - want) == 0
    # and the whole condition against derive.charpoly.hurwitz_delta3 of the polynomial in s
    delta = sp.expand(V**d3["shift"] * sum(e * V**p for p, e in d3["terms"]))
    a = charpoly.polynomial_in_s([syms[n] for n in charpoly.COEFFICIENTS[:8]], V)
    assert sp.expand(delta - charpoly.hurwitz_delta3(a)) == 0
    full = dict(_condition(full2, "D3")["terms"])
    b1, e4 = full2.symbols["b1"], full2.symbols["e4"]
    assert sp.expand(full[4] - (r[2] - b1**2 * e4)) == 0
    assert sp.expand(full[0] - r[0]) == 0 and sp.expand(full[2] - r[1]) == 0


def test_negative_control_exact_comparisons_detect_differences(whipple_model):
    """The same exact comparisons fail for a transposed damping matrix and for swapped e0, e2."""
    M, C1, K0, K2 = _whipple_structure()
    wrong = charpoly.speed_coefficients(M, C1.T, K0, K2, G)
    diffs = [sp.expand(t.expr - w) for t, w in zip(whipple_model.layout, wrong)]
    assert any(d != 0 for d in diffs)
    syms = whipple_model.symbols
    a0, b1, c0, c2, d1, d3, e0, e2 = (syms[n] for n in charpoly.COEFFICIENTS[:8])
    r = charpoly.hurwitz_coefficients(a0, b1, c0, c2, d1, d3, e2, e0)
    d3_terms = _condition(whipple_model, "D3")["terms"]
    assert any(sp.expand(expr - want) != 0 for (_, expr), want in zip(d3_terms, r))


def test_3x3_layout_is_the_determinant_at_rational_points(full3):
    """At random rational matrices and rational (s, v): sum c_{i,j} v^j s^(6-i) equals SymPy's
    det(M s^2 + v C1 s + g K0 + v^2 K2), exactly; the layout of the rational matrices
    themselves has the same values."""
    rng = random.Random(3)
    names = ["a0", "b1", "c0", "c2", "d1", "d3", "e0", "e2", "e4", "f1", "f3", "f5",
             "g0", "g2", "g4", "g6"]
    assert [t.name for t in full3.layout] == names
    assert full3.seconds < 30            # a few tenths of a second here
    symbols = _symbolic_model(3)
    for _ in range(3):
        g = sp.Rational(rng.randint(1, 20), rng.randint(1, 5))
        mats = [sp.Matrix(3, 3, lambda r, c: sp.Rational(rng.randint(-9, 9), rng.randint(1, 4)))
                for _ in range(4)]
        subs = {G: g}
        for sym, mat in zip(symbols, mats):
            subs.update({sym[r, c]: mat[r, c] for r in range(3) for c in range(3)})
        values = {t.name: t.expr.xreplace(subs) for t in full3.layout}
        direct = {t.name: t.expr for t in symbolic.charpoly_layout(*mats, g, V, S)}
        assert direct == {k: x for k, x in values.items() if x != 0}
        for _ in range(3):
            s, v = (sp.Rational(rng.randint(-7, 7), rng.randint(1, 3)) for _ in range(2))
            det = (mats[0] * s**2 + v * mats[1] * s + g * mats[2] + v**2 * mats[3]).det()
            poly = sum(values[t.name] * v**t.j * s**(6 - t.i) for t in full3.layout)
            assert poly == det


def test_layout_refuses_speed_dependent_matrices():
    M, C1, K0, K2 = _symbolic_model(2)
    with pytest.raises(ValueError, match="K0"):
        symbolic.charpoly_layout(M, C1, K0 + V**2 * K2, K2, G, V, S)


def test_spec_is_plain_json(whipple_model, full3):
    """The spec survives json (what the code generator writes) and gives the same verdicts."""
    for model in (whipple_model, full3):
        spec = json.loads(json.dumps(model.spec))
        assert spec == model.spec
        assert spec["degree"] == model.N and spec["divergence"] == f"a{model.N}"
        assert spec["oscillatory"] == f"D{model.N - 1}"
        assert [c["name"] for c in spec["conditions"]] == (
            ["a4", "a3", "a1", "D3"] if model.N == 4 else ["a6", "a5", "a3", "a1", "D5", "D3"])
        assert all(t["column"] == spec["columns"].index(t["name"])
                   for c in spec["conditions"] for t in c["terms"])


def _orlando(a0, roots):
    N = len(roots)
    prod = 1
    for i in range(N):
        for j in range(i + 1, N):
            prod *= roots[i] + roots[j]
    return (-1) ** (N * (N - 1) // 2) * a0 ** (N - 1) * prod


@pytest.mark.parametrize("roots", [
    [-1, -2, sp.Rational(-1, 3) + 2 * sp.I, sp.Rational(-1, 3) - 2 * sp.I],
    [3, -3, -1 + sp.I, -1 - sp.I, sp.Rational(1, 2), -5],
    [2 * sp.I, -2 * sp.I, -1, -4, sp.Rational(-2, 7) + sp.I, sp.Rational(-2, 7) - sp.I],
])
def test_hurwitz_determinant_obeys_orlando_exactly(roots):
    """Delta_{N-1} of a0 prod (s - s_i) equals Orlando's product, in exact arithmetic."""
    a0 = sp.Rational(3, 2)
    coeffs = sp.Poly(a0 * sp.prod([S - r for r in roots]), S).all_coeffs()
    got = symbolic.hurwitz_determinant(coeffs, len(roots) - 1)
    assert sp.expand(got - _orlando(a0, roots)) == 0


# -- numeric: the Whipple bicycle ---------------------------------------------------------------
BACKENDS = ["c", "numpy"]


@pytest.fixture(scope="module")
def designs():
    """The benchmark, the shipped bicycles that are valid Whipple bicycles (not 'tms', rR = 0)
    and 300 random plausible designs, shape (n,)."""
    named = []
    for name in bicycles.names():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")          # measured inertias: triangle inequality
            p = bicycles.load(name)
            try:
                whipple.parameters(p)
            except ValueError:
                continue
        named.append(p)
    assert len(named) >= 10
    rng = random.Random(20260101)
    return stack(named + [random_bicycle(rng) for _ in range(300)])


def test_whipple_table_is_the_generated_coefficients(whipple_model, designs):
    """The layout at the kernels' M, C1, K0, K2 and the Hurwitz columns at the kernels' a0..e2
    give whipple.coefficients (an independent evaluation: 1e-12 relative to the coefficient's
    own size, sum of |c_k| over the row's Hurwitz terms for r0 r2 r4)."""
    M, C1, K0, K2 = whipple.canonical(designs)
    assert (K2[:, :, 0] == 0).all()
    ours = whipple_model.table(designs["g"], [M, C1, K0, K2])
    want = whipple.coefficients(designs)
    scale = np.abs(want).max(axis=0)
    np.testing.assert_allclose(ours[:, :8], want[:, :8], rtol=0, atol=1e-12 * scale[:8].max())
    hurwitz = whipple_model.complete(want[:, :8])
    np.testing.assert_allclose(hurwitz[:, 8:], want[:, 8:], rtol=1e-12,
                               atol=1e-12 * np.abs(want[:, 8:]).max())


@pytest.mark.parametrize("backend", BACKENDS)
def test_whipple_charpoly_and_stability_bit_for_bit(whipple_model, designs, backend):
    """polynomial() and is_stable() on whipple.coefficients(p) equal whipple.charpoly and
    whipple.is_stable exactly (the same floating-point operations), at -2..12 m/s."""
    spec = whipple_model.spec
    table = whipple.coefficients(designs, backend=backend)[:, None, :]
    p = {k: a[:, None] for k, a in designs.items()}
    v = np.linspace(-2, 12, 281)[None, :]
    assert np.array_equal(stability.polynomial(table, spec, v),
                          whipple.charpoly(p, v, backend=backend))
    assert np.array_equal(stability.is_stable(table, spec, v),
                          whipple.is_stable(p, v, backend=backend))


@pytest.mark.parametrize("backend", BACKENDS)
def test_whipple_boundaries_bit_for_bit(whipple_model, designs, backend):
    """oscillatory = weave (n, 2) and divergence = capsize (n, 1) exactly; the intervals equal
    whipple.boundaries(p)['stable'] exactly."""
    spec = whipple_model.spec
    table = whipple.coefficients(designs, backend=backend)
    got = stability.boundaries(table, spec)
    want = whipple.boundaries(designs, backend=backend)
    assert got["oscillatory"].shape == want["weave"].shape
    assert np.array_equal(got["oscillatory"], want["weave"], equal_nan=True)
    assert np.array_equal(got["divergence"], want["capsize"], equal_nan=True)
    assert np.isfinite(want["weave"]).sum() > 150 and np.isfinite(want["capsize"]).sum() > 150
    for row in table:
        assert stability.stable_intervals(row, spec) == whipple._MODEL.stable_intervals(row)
    p = whipple.benchmark_parameters()
    assert (stability.stable_intervals(whipple.coefficients(p), spec)
            == whipple.boundaries(p)["stable"])


def test_whipple_weave_frequency(whipple_model, designs, benchmark_reference):
    """frequency = sqrt(a3 / a1) at the weave speed (1e-12 relative: a3 / a1 there is
    (d1 + d3 v^2) / b1 in v^2 from the roots, not from v); the benchmark's 3.43503384866144
    rad/s (1e-11, printed to 15 digits)."""
    spec = whipple_model.spec
    got = stability.boundaries(whipple.coefficients(designs), spec)
    ok = np.isfinite(got["oscillatory"])
    rows, cols = np.nonzero(ok)
    a = whipple.charpoly({k: x[rows] for k, x in designs.items()}, got["oscillatory"][ok])
    np.testing.assert_allclose(got["frequency"][ok], np.sqrt(a[:, 3] / a[:, 1]), rtol=1e-12)
    assert np.array_equal(np.isfinite(got["frequency"]), ok) and ok.sum() > 150
    bench = stability.boundaries(whipple.coefficients(whipple.benchmark_parameters()), spec)
    omega = float(benchmark_reference["speeds"]["weave frequency at weave speed (rad/s)"])
    assert bench["frequency"][0] == pytest.approx(omega, rel=1e-11)
    assert np.isnan(bench["frequency"][1]) and np.isnan(bench["real_pair"]).all()


def _relative_residual(a, s):
    """|p(s)| / sum_k |a_k| |s|^k for rows a (..., N + 1) and points s (..., k)."""
    value = np.zeros(s.shape, dtype=complex)
    size = np.zeros(s.shape)
    for k in range(a.shape[-1]):
        value = value * s + a[..., k:k + 1]
        size = size * np.abs(s) + np.abs(a[..., k:k + 1])
    return np.abs(value) / size


def test_whipple_real_pairs_are_not_weave(whipple_model, designs):
    """Roots of Delta3 with a1 a3 < 0 are pairs +-sigma: p(+-sigma) = 0 (1e-9 relative
    residual, sigma^2 = -a3 / a1; typically 1e-16, 1.5e-10 for a design with a small b1 and two
    roots of Delta3 0.1 % apart) and whipple.boundaries does not list them as weave."""
    spec = whipple_model.spec
    got = stability.boundaries(whipple.coefficients(designs), spec)
    speeds = got["real_pair"][np.isfinite(got["real_pair"])]
    rows = np.nonzero(np.isfinite(got["real_pair"]))[0]
    assert speeds.size > 50
    a = whipple.charpoly({k: x[rows] for k, x in designs.items()}, speeds)
    sigma = np.sqrt(-a[:, 3] / a[:, 1])
    res = _relative_residual(a, np.stack([sigma, -sigma], axis=-1))
    assert res.max() < 1e-9 and np.median(res) < 1e-15
    weave = whipple.boundaries(designs)["weave"][rows]
    assert not np.isclose(weave, speeds[:, None], rtol=1e-9).any()


@pytest.mark.parametrize("backend", BACKENDS)
def test_whipple_eigenvalues(whipple_model, designs, backend):
    """roots(polynomial) against whipple.eigenvalues: the numpy backend bit for bit (the same
    companion matrices); the C backend's quartic solver by residuals (1e-12 relative) and as
    sets (1e-6 of the spectral radius: double roots move by sqrt(eps))."""
    spec = whipple_model.spec
    table = whipple.coefficients(designs, backend=backend)[:, None, :]
    p = {k: a[:, None] for k, a in designs.items()}
    v = np.linspace(0, 12, 49)[None, :]
    ours = stability.roots(stability.polynomial(table, spec, v))
    theirs = whipple.eigenvalues(p, v, backend=backend)
    if backend == "numpy":
        assert np.array_equal(ours, theirs)
    a = whipple.charpoly(p, v, backend=backend)
    assert _relative_residual(a, ours).max() < 1e-12
    assert _relative_residual(a, theirs).max() < 1e-12
    d = np.abs(ours[..., :, None] - theirs[..., None, :]).min(axis=-1)
    assert (d <= 1e-6 * np.abs(theirs).max(axis=-1, keepdims=True)).all()


def test_hand_made_real_pair_is_not_a_crossing(whipple_model):
    """Two designs with Delta3(1) = 0: p(s) = (s^2 - 1)(s^2 + s + 2) at v = 1 (a pair +-1,
    nothing on the imaginary axis: reported under real_pair only), and (s^2 + 1)(s^2 + s + 2)
    (a pair +-i: an oscillatory crossing with omega = 1). Coefficients a0 b1 c0 c2 d1 d3 e0 e2."""
    base = np.array([[1.0, 1.0, 2.0, -1.0, 1.0, -2.0, 1.0, -3.0],
                     [1.0, 1.0, 2.0, 1.0, 2.0, -1.0, 1.0, 1.0]])
    spec = whipple_model.spec
    table = whipple_model.complete(base)
    a = stability.polynomial(table, spec, 1.0)
    assert np.array_equal(a, [[1, 1, 1, -1, -2], [1, 1, 3, 1, 2]])
    got = stability.boundaries(table, spec)
    real_pair, weave, omega = got["real_pair"], got["oscillatory"], got["frequency"]
    assert np.isclose(real_pair[0], 1.0, rtol=1e-14).sum() == 1
    assert not np.isclose(weave[0], 1.0, rtol=1e-9).any()
    assert np.isclose(weave[1], 1.0, rtol=1e-14).sum() == 1
    assert omega[1][np.isclose(weave[1], 1.0, rtol=1e-14)] == pytest.approx(1.0, rel=1e-14)
    assert not np.isclose(real_pair[1], 1.0, rtol=1e-9).any()
    # whatever else is reported as oscillatory is on the axis: p(i omega) = 0 there
    rows, cols = np.nonzero(np.isfinite(weave))
    a_there = stability.polynomial(table[rows], spec, weave[rows, cols])
    assert _relative_residual(a_there, 1j * omega[rows, cols, None]).max() < 1e-14
    s = stability.roots(a)
    half = 1j * math.sqrt(7) / 2                       # s^2 + s + 2 = 0: s = -1/2 -+ half
    assert np.abs(s[0] - [-1, -0.5 - half, -0.5 + half, 1]).max() < 1e-14
    assert np.abs(s[1].real).min() < 1e-14 and np.abs(s[0].real).min() > 0.4


def test_hand_made_quadruple_is_not_a_crossing(full3):
    """A 3-DOF design with p(s) = (s^4 + 6 s^2 + 25)(s^2 + s + 2) at v = 1: Delta_5(1) = 0 by
    the quadruple s = +-1 +-2i (y = s^2 = -3 +- 4i is complex), nothing on the imaginary axis:
    reported under real_pair, not as oscillatory. Columns a0 b1 c0 c2 d1 d3 e0 e2 e4 f1 f3 f5
    g0 g2 g4 g6, chosen so that a_i(1) = 1 1 8 6 37 25 50."""
    base = np.array([[1.0, 1.0, 5.0, 3.0, 4.0, 2.0, 30.0, 5.0, 2.0, 20.0, 3.0, 2.0,
                      40.0, 6.0, 3.0, 1.0]])
    table = full3.complete(base)
    a = stability.polynomial(table, full3.spec, 1.0)
    assert np.array_equal(a[0], [1, 1, 8, 6, 37, 25, 50])
    got = stability.boundaries(table, full3.spec)
    assert np.isclose(got["real_pair"][0], 1.0, rtol=1e-12).sum() == 1
    assert not np.isclose(got["oscillatory"][0], 1.0, rtol=1e-9).any()
    s = stability.roots(a)[0]
    assert np.abs(np.sort_complex(s[np.abs(s.imag) > 1.5])
                  - [-1 - 2j, -1 + 2j, 1 - 2j, 1 + 2j]).max() < 1e-12


# -- numeric: random 3-DOF models -----------------------------------------------------------------
def _random_models(rng, m):
    """Random 3 x 3 models with the Whipple's character: positive definite M, damping with a
    positive semidefinite symmetric part and a gyroscopic skew part, gravity that destabilizes
    the first coordinate (roll), speed-dependent stiffness."""
    A = rng.normal(size=(m, 3, 3))
    M = A @ A.transpose(0, 2, 1) + 0.5 * np.eye(3)
    P, W = rng.normal(size=(m, 3, 3)), rng.normal(size=(m, 3, 3))
    C1 = 0.3 * P @ P.transpose(0, 2, 1) + (W - W.transpose(0, 2, 1))
    Q = rng.normal(size=(m, 3, 3))
    K0 = 0.5 * Q @ Q.transpose(0, 2, 1) - np.diag([2.0, 0.0, 0.0])
    K2 = 0.5 * rng.normal(size=(m, 3, 3)) + np.diag([0.0, 0.5, 0.5])
    return M, C1, K0, K2


GRAVITY = 9.81
SPEEDS = np.linspace(0.0, 10.0, 401)


@pytest.fixture(scope="module")
def models3(full3):
    """200 random models, their table and their eigenvalues on SPEEDS, from the state matrices
    (an independent reference for the table's polynomial)."""
    mats = _random_models(np.random.default_rng(2026), 200)
    M, C1, K0, K2 = mats
    table = full3.table(GRAVITY, mats)
    Minv = np.linalg.inv(M)[:, None]
    v = SPEEDS[None, :, None, None]
    A = np.zeros((M.shape[0], SPEEDS.size, 6, 6))
    A[..., :3, 3:] = np.eye(3)
    A[..., 3:, :3] = -Minv @ (GRAVITY * K0[:, None] + v**2 * K2[:, None])
    A[..., 3:, 3:] = -Minv @ (v * C1[:, None])
    return {"mats": mats, "table": table, "eig": np.linalg.eigvals(A)}


def _max_real(table, spec, v):
    return stability.roots(stability.polynomial(table, spec, v)).real.max(axis=-1)


def test_3dof_polynomial_is_the_state_matrix(full3, models3):
    """The table's polynomial has the state matrices' eigenvalues as roots (1e-10 relative
    residual) and the same largest real part (1e-8 of the spectral radius)."""
    table, eig = models3["table"], models3["eig"]
    a = stability.polynomial(table[:, None, :], full3.spec, SPEEDS[None, :])
    assert _relative_residual(a, eig).max() < 1e-10
    ours = _max_real(table[:, None, :], full3.spec, SPEEDS[None, :])
    radius = np.abs(eig).max(axis=-1)
    assert np.abs(ours - eig.real.max(axis=-1)).max() < 1e-8 * radius.max()


def test_3dof_is_stable_is_the_sign_of_the_largest_real_part(full3, models3):
    """Lienard-Chipart equals max Re s < 0 wherever |max Re s| > 1e-7 of the spectral radius
    (away from boundaries); the sample has stable and unstable points in quantity."""
    table, spec = models3["table"], full3.spec
    stable = stability.is_stable(table[:, None, :], spec, SPEEDS[None, :])
    s = stability.roots(stability.polynomial(table[:, None, :], spec, SPEEDS[None, :]))
    top = s.real.max(axis=-1)
    away = np.abs(top) > 1e-7 * np.abs(s).max(axis=-1)
    assert np.array_equal(stable[away], top[away] < 0)
    assert 1000 < stable.sum() < stable.size - 1000 and (~away).sum() < 0.01 * stable.size


def test_3dof_reported_boundaries_are_on_the_imaginary_axis(full3, models3):
    """At every oscillatory speed p(i omega) = 0 (1e-9 relative residual) and a root has
    |Re s| < 1e-7 of the spectral radius; at every divergence speed a_N = 0 and a root is 0
    (1e-7); at every real_pair speed the pair s_i + s_j = 0 has |Re s| > 1e-6 (not on the axis)."""
    table, spec = models3["table"], full3.spec
    got = stability.boundaries(table, spec)
    assert np.isfinite(got["oscillatory"]).sum() > 50 and np.isfinite(got["real_pair"]).sum() > 50

    def at(key):
        rows, cols = np.nonzero(np.isfinite(got[key]))
        speeds = got[key][rows, cols]
        a = stability.polynomial(table[rows], spec, speeds)
        s = stability.roots(a)
        return rows, cols, a, s, np.abs(s).max(axis=-1)

    rows, cols, a, s, radius = at("oscillatory")
    omega = got["frequency"][rows, cols]
    assert _relative_residual(a, 1j * omega[:, None]).max() < 1e-9
    assert (np.abs(s.real).min(axis=-1) < 1e-7 * radius).all()
    rows, cols, a, s, radius = at("divergence")
    assert (np.abs(s).min(axis=-1) < 1e-7 * radius).all()
    rows, cols, a, s, radius = at("real_pair")
    pair_sum = np.abs(s[..., :, None] + s[..., None, :])
    pair_sum[..., np.arange(6), np.arange(6)] = np.inf
    i, j = np.unravel_index(pair_sum.reshape(len(s), -1).argmin(axis=-1), (6, 6))
    assert (pair_sum[np.arange(len(s)), i, j] < 1e-6 * radius).all()
    assert (np.abs(s[np.arange(len(s)), i].real) > 1e-6 * radius).all()


def test_3dof_bisection_finds_no_unreported_crossing(full3, models3):
    """Every sign change of max Re s between neighbouring speeds of SPEEDS (v > 0), located by 60
    bisections, lies within 1e-9 m/s (plus 1e-9 relative) of a reported divergence or
    oscillatory speed. (The converse need not hold: a pair may cross while another root is
    already in the right half-plane.)"""
    table, spec = models3["table"], full3.spec
    got = stability.boundaries(table, spec)
    speeds = SPEEDS[1:]                  # at v = 0 every root is on the axis (no damping)
    top = _max_real(table[:, None, :], spec, speeds[None, :])
    rows, k = np.nonzero(np.sign(top[:, :-1]) != np.sign(top[:, 1:]))
    lo, hi = speeds[k], speeds[k + 1]
    sign_lo = np.sign(top[rows, k])
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        same = np.sign(_max_real(table[rows], spec, mid)) == sign_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    crossing = 0.5 * (lo + hi)
    reported = np.concatenate([got["divergence"], got["oscillatory"]], axis=1)[rows]
    near = np.abs(reported - crossing[:, None]) <= 1e-9 + 1e-9 * crossing[:, None]
    assert near.any(axis=1).all()
    assert len(crossing) > 50


def test_3dof_stable_intervals_match_the_scan(full3, models3):
    """For each design, a speed of SPEEDS is stable (eigenvalues, away from boundaries as
    above) iff it lies in one of stable_intervals(row)."""
    table, spec, eig = models3["table"], full3.spec, models3["eig"]
    top = eig.real.max(axis=-1)
    away = np.abs(top) > 1e-7 * np.abs(eig).max(axis=-1)
    for r, row in enumerate(table):
        intervals = stability.stable_intervals(row, spec)
        inside = np.zeros(SPEEDS.size, dtype=bool)
        for low, high in intervals:
            inside |= (SPEEDS > low) & (SPEEDS < high)
        assert np.array_equal(inside[away[r]], top[r, away[r]] < 0), r


def test_3dof_double_divergence_root(full3):
    """Two decoupled modes s^2 + c v s + k (v^2 - 1) (k > 0) in rotated coordinates, and a third
    stable one: at v = 1 two real roots reach s = 0 together, a double root of a_6 in v^2 that
    rounding may split into a complex pair. It is reported (to 1e-7: a double root moves by
    sqrt(eps)), and it is the lower end of the stable range (1, inf), which may come split at
    the other cut points within 1e-7 of v = 1 (the split double root; a_5 = Delta_5 = 0 there
    too, the two roots at s = 0 summing to zero)."""
    rng = np.random.default_rng(11)
    for _ in range(12):
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        k2 = rng.uniform(0.5, 3.0, size=3)
        k0 = np.array([-k2[0], -k2[1], rng.uniform(0.5, 3.0) * GRAVITY]) / GRAVITY
        mats = [np.eye(3)] + [R @ np.diag(d) @ R.T
                              for d in (rng.uniform(0.5, 2.0, size=3), k0, k2)]
        row = full3.table(GRAVITY, [m[None] for m in mats])[0]
        divergence = stability.boundaries(row, full3.spec)["divergence"]
        found = divergence[np.isfinite(divergence)]
        assert found.size and np.abs(found - 1.0).max() < 1e-7
        intervals = stability.stable_intervals(row, full3.spec)
        ends = [x for pair in intervals for x in pair]
        assert ends[-1] == np.inf and np.abs(np.array(ends[:-1]) - 1.0).max() < 1e-7
        assert all(a[1] == b[0] for a, b in zip(intervals[:-1], intervals[1:]))


def test_3dof_orlando(full3, models3):
    """Delta_5 from the table's D5 columns equals Orlando's (-1)^15 a0^5 prod (s_i + s_j) from
    the roots, to 1e-9 of a0^5 prod (|s_i| + |s_j|)."""
    table, spec = models3["table"], full3.spec
    v = SPEEDS[None, ::20]
    delta = stability.conditions(table[:, None, :], spec, v)["D5"]
    a = stability.polynomial(table[:, None, :], spec, v)
    s = stability.roots(a)
    i, j = np.triu_indices(6, 1)
    orlando = -a[..., 0] ** 5 * np.prod(s[..., i] + s[..., j], axis=-1)
    size = a[..., 0] ** 5 * np.prod(np.abs(s[..., i]) + np.abs(s[..., j]), axis=-1)
    assert np.abs(orlando.imag).max() < 1e-9 * size.max()
    assert (np.abs(orlando.real - delta) <= 1e-9 * size).all()
