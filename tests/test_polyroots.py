"""The polynomial root finder of csrc/bg_polyroots.c (cold bg_poly_roots, warm-started
bg_poly_roots_warm and the sweep driver, bg_poly_backward_error) against mpmath's polyroots at
50 digits of the same double coefficients.

Tolerances: separated roots (each at least 5 % of its modulus from every other root) relative
error <= 1e-12; clustered and multiple roots backward error <= 1e-13 (sum of |a_k| |z|^k
scale), and a double root within 1e-6 relative (~sqrt(eps): the problem's own conditioning);
warm-started sweeps equal the cold solve to 1e-14 relative on separated roots."""

import itertools

import numpy as np
import pytest

mpmath = pytest.importorskip("mpmath")
polyroots_c = pytest.importorskip("polyroots_c")
if polyroots_c._FNS is None:
    pytest.skip("compiled kernels not available", allow_module_level=True)

from bikegen import stability  # noqa: E402

STATUS = polyroots_c.STATUS
DIGITS = 50
SEPARATED_RTOL = 1e-12
BACKWARD_TOL = 1e-13


def reference(a):
    """Roots of the double coefficients a at 50 digits (mpmath), sorted like the C code."""
    with mpmath.workdps(DIGITS):
        r = mpmath.polyroots([mpmath.mpf(float(x)) for x in a], maxsteps=400, extraprec=150)
        return np.sort(np.array([complex(z) for z in r], dtype=complex))


def backward_error_mp(a, z):
    """|p(z)| / sum |a_k| |z|^k at 50 digits."""
    with mpmath.workdps(DIGITS):
        zz = mpmath.mpc(z.real, z.imag)
        value = mpmath.polyval([mpmath.mpf(float(x)) for x in a], zz)
        size = mpmath.polyval([abs(mpmath.mpf(float(x))) for x in a], abs(zz))
        return 0.0 if value == 0 else float(abs(value) / size)


def separated(ref, fraction=0.05):
    """True when every root is at least fraction x its modulus from every other root."""
    if ref.size < 2:
        return True
    gaps = np.abs(ref[:, None] - ref[None, :]) + np.diag(np.full(ref.size, np.inf))
    return bool((gaps.min(axis=1) >= fraction * np.abs(ref)).all())


def relative_error(z, ref):
    """max_i |z_i - ref_i| / |ref_i| after matching each computed root to its nearest."""
    idx = np.abs(z[:, None] - ref[None, :]).argmin(axis=1)
    assert np.unique(idx).size == ref.size, (z, ref)
    return float((np.abs(z - ref[idx]) / np.abs(ref[idx])).max())


def assert_structure(z):
    """Sorted by (re, im); conjugate pairs exact (bit-identical re, opposite im); reals +0.0."""
    assert np.array_equal(z, np.sort(z)), z
    assert np.array_equal(np.sort(z), np.sort(z.conj())), z
    real = z.imag == 0
    assert not np.signbit(z.imag[real]).any()


def random_roots(rng, degree):
    roots = []
    while len(roots) < degree:
        mag = 10.0 ** rng.uniform(-3, 3)
        if degree - len(roots) >= 2 and rng.uniform() < 0.5:
            c = complex(rng.uniform(-1, 1), rng.uniform(0.05, 1)) * mag
            roots += [c, c.conjugate()]
        else:
            roots.append(rng.choice([-1, 1]) * mag)
    return np.array(roots, dtype=complex)


def from_roots(roots, lead):
    return np.real(np.poly(roots)) * lead


def second_order_determinant(M, C, K):
    """Coefficients (highest first) of det(M s^2 + C s + K) for n x n M and C, K (..., n, n),
    shape (..., 2n + 1): Leibniz's formula, each term a product of quadratics in s."""
    n = M.shape[0]
    C, K = np.broadcast_arrays(np.asarray(C, float), np.asarray(K, float))
    out = np.zeros(C.shape[:-2] + (2 * n + 1,))
    for perm in itertools.permutations(range(n)):
        sign = round(np.linalg.det(np.eye(n)[list(perm)]))
        term = np.zeros(C.shape[:-2] + (2 * n + 1,))
        term[..., 0] = 1.0
        for i, j in enumerate(perm):          # term <- term * (M s^2 + C s + K)[i, j]
            shifted = np.zeros_like(term)
            shifted[..., :] = M[i, j] * term
            shifted[..., 1:] += C[..., i, j, None] * term[..., :-1]
            shifted[..., 2:] += K[..., i, j, None] * term[..., :-2]
            term = shifted
        out += sign * term
    return out


def mechanical(rng, n):
    """Random n-DOF model M q'' + v C1 q' + (g K0 + v^2 K2) q: M symmetric positive definite."""
    A = rng.normal(size=(n, n))
    return (A @ A.T + n * np.eye(n), rng.normal(size=(n, n)), rng.normal(size=(n, n)),
            rng.normal(size=(n, n)))


def state_matrix(M, C, K):
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])


# -- separated roots -------------------------------------------------------------------------
@pytest.mark.parametrize("degree", range(1, 9))
def test_random_separated_roots_match_mpmath(degree):
    """Roots spread over 1e-3 .. 1e3 in modulus, half real, half in pairs."""
    rng = np.random.default_rng(100 + degree)
    count = 40 if degree < 6 else 20
    rows = [from_roots(random_roots(rng, degree), 10.0 ** rng.uniform(-2, 2))
            for _ in range(count)]
    z, status = polyroots_c.roots(np.array(rows))
    assert (status == STATUS["OK"]).all()
    checked = 0
    for a, zk in zip(rows, z):
        assert_structure(zk)
        ref = reference(a)
        if not separated(ref):
            continue
        assert relative_error(zk, ref) <= SEPARATED_RTOL
        checked += 1
    assert checked >= 0.6 * count


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_second_order_models_match_mpmath_and_eigvals(n):
    """det(M s^2 + C s + K) of random n-DOF models (degree 2n, the characteristic polynomials
    of bikegen's linear models): against mpmath (1e-12 relative, separated roots), and against
    numpy's eigenvalues of the state matrix (an independent peer; 1e-7, the companion-free
    eigenvalue problem's own rounding)."""
    rng = np.random.default_rng(200 + n)
    checked = 0
    for _ in range(30):
        M, C1, K0, K2 = mechanical(rng, n)
        v = rng.uniform(0, 10)
        C, K = v * C1, 9.81 * K0 + v * v * K2
        a = second_order_determinant(M, C, K)
        z, rc = polyroots_c.roots_one(a)
        assert rc == STATUS["OK"]
        assert_structure(z)
        ref = reference(a)
        eig = np.linalg.eigvals(state_matrix(M, C, K))
        if not separated(ref):
            continue
        assert relative_error(z, ref) <= SEPARATED_RTOL
        assert relative_error(eig, z) <= 1e-7
        checked += 1
    assert checked >= 18


def test_order_is_the_runtimes():
    """Same order as bikegen.stability.roots (numpy's complex sort) on the same polynomials."""
    rng = np.random.default_rng(3)
    rows = np.array([from_roots(random_roots(rng, 6), 1.0) for _ in range(200)])
    z, status = polyroots_c.roots(rows)
    assert (status == 0).all()
    ours = np.sort(z, axis=-1)
    assert np.array_equal(z, ours)
    theirs = stability.roots(rows)
    ok = [separated(r) for r in theirs]
    assert np.allclose(z[ok], theirs[ok], rtol=1e-8, atol=0)


# -- warm start ------------------------------------------------------------------------------
def speed_sweep(rng, n, speeds):
    M, C1, K0, K2 = mechanical(rng, n)
    v = np.asarray(speeds)[:, None, None]
    return second_order_determinant(M, v * C1, 9.81 * K0 + v * v * K2)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_sweep_equals_cold_solves(n):
    """A 0..10 m/s sweep of 400 speeds: the warm start is accepted on most rows and gives the
    cold solver's roots to 1e-14 relative (separated rows), with the same real/complex split."""
    rng = np.random.default_rng(300 + n)
    total = accepted = 0
    for _ in range(5):
        a = speed_sweep(rng, n, np.linspace(0.0, 10.0, 400))
        cold, s1 = polyroots_c.roots(a)
        warm, s2, n_warm = polyroots_c.sweep(a)
        assert (s1 == 0).all() and (s2 == 0).all()
        total += a.shape[0]
        accepted += n_warm
        assert np.array_equal(cold.imag == 0, warm.imag == 0)
        for zc, zw in zip(cold, warm):
            assert_structure(zw)
            if separated(zc, 1e-3):
                assert (np.abs(zw - zc) <= 1e-14 * np.abs(zc)).all()
    assert accepted >= 0.9 * total


def test_warm_start_from_bad_starts_falls_back():
    """Starts that are far off, of the wrong real/complex split, not conjugate-symmetric or
    not finite: the result is the cold solve's (1e-14 relative) and the warm flag says
    whether the start was used."""
    rng = np.random.default_rng(4)
    for _ in range(100):
        a = from_roots(random_roots(rng, 6), 1.0)
        cold, rc = polyroots_c.roots_one(a)
        assert rc == 0
        starts = {
            "exact": (cold, 1),
            "other polynomial": (polyroots_c.roots_one(
                from_roots(random_roots(rng, 6), 1.0))[0], None),
            "all real": (np.sort(np.linspace(-1, 1, 6) + 0j), None),
            "not conjugate": (np.array([1 + 1j, 2 + 1j, 3, 4, 5, 6]), 0),
            "nan": (np.full(6, np.nan + 0j), 0),
        }
        for name, (start, expect_warm) in starts.items():
            z, rc, warm = polyroots_c.roots_warm(a, start)
            assert rc == 0, name
            if expect_warm is not None:
                assert warm == expect_warm, name
            assert_structure(z)
            if separated(cold, 1e-3):
                assert (np.abs(z - cold) <= 1e-14 * np.abs(cold)).all(), name
            else:
                berr, _ = polyroots_c.backward_error(a, z)
                assert berr.max() <= BACKWARD_TOL, name


def test_warm_start_across_a_real_pair_becoming_complex():
    """(s - 1 - e)(s - 1 + e) with e^2 going from +1e-2 to -1e-2 through 0 (two real roots
    merge and leave as a pair), times a fixed quartic: the sweep never keeps the wrong split
    (each row's real-root count is the cold solve's) and every root has a small backward
    error."""
    quartic = np.real(np.poly([-2.0, -3.0, -1 + 2j, -1 - 2j]))
    rows = np.array([np.polymul([1.0, -2.0, 1.0 - e2], quartic)
                     for e2 in np.linspace(1e-2, -1e-2, 201)])
    warm, status, _ = polyroots_c.sweep(rows)
    cold, _ = polyroots_c.roots(rows)
    assert (status == 0).all()
    assert np.array_equal((warm.imag == 0).sum(axis=1), (cold.imag == 0).sum(axis=1))
    for a, z in zip(rows, warm):
        berr, _ = polyroots_c.backward_error(a, z)
        assert berr.max() <= BACKWARD_TOL


# -- clustered and multiple roots ------------------------------------------------------------
def clustered(rng, kind):
    x = rng.uniform(-5, 5)
    gap = 10.0 ** rng.uniform(-12, -4)
    others = list(random_roots(rng, 2))
    if kind == 0:       # near-double real
        r = [x, x + gap] + others
    elif kind == 1:     # near-double complex pair
        w = rng.uniform(0.5, 5)
        r = [complex(x, w), complex(x, -w), complex(x + gap, w), complex(x + gap, -w)] + others
    elif kind == 2:     # a cluster of four real roots
        r = [x, x + gap, x - gap, x + 2 * gap] + others
    else:               # exact double and triple roots (integers: exact coefficients)
        k = int(rng.integers(-3, 4))
        r = [k, k, k + 1, k + 1, k + 1, -5]
    return np.array(r, dtype=complex)


@pytest.mark.parametrize("kind", range(4))
def test_clustered_roots_small_backward_error(kind):
    """Backward error <= 1e-13 by bg_poly_backward_error, which agrees with the 50-digit
    value (to 1e-3 relative, or both below 1e-17), for near-multiple and multiple roots."""
    rng = np.random.default_rng(500 + kind)
    for _ in range(50):
        a = from_roots(clustered(rng, kind), rng.uniform(0.5, 5))
        z, rc = polyroots_c.roots_one(a)
        assert rc == 0 and np.isfinite(z).all()
        assert_structure(z)
        berr, rc = polyroots_c.backward_error(a, z)
        assert rc == 0
        assert berr.max() <= BACKWARD_TOL
        mp = np.array([backward_error_mp(a, zk) for zk in z])
        assert (np.abs(berr - mp) <= 1e-3 * mp + 1e-17).all(), (berr, mp)


def test_double_root_accuracy_is_sqrt_eps():
    """An exact double root 1/3 (rounded coefficients make it a pair 1e-8 apart): each
    computed root within 1e-6 relative of it, and the pair's midpoint much closer."""
    third = 1.0 / 3.0
    a = np.polymul(np.polymul([1.0, -2 * third, third * third], [1.0, 3.0, 5.0]), [1.0, 7.0])
    ref = reference(a)
    z, rc = polyroots_c.roots_one(a)
    assert rc == 0
    near = z[np.abs(z - third) < 1e-3]
    assert near.size == 2
    assert (np.abs(near - third) <= 1e-6 * third).all()
    ref_near = ref[np.abs(ref - third) < 1e-3]
    assert abs(near.mean() - ref_near.mean()) <= 1e-12


# -- special polynomials ---------------------------------------------------------------------
@pytest.mark.parametrize("degree", range(1, polyroots_c.MAX_DEGREE + 1))
def test_roots_of_unity(degree):
    """s^N - 1 and s^N + 1 (permutation-like companion matrices, where QR needs its ad hoc
    shifts): the N-th roots of +-1 to 4e-16."""
    for sign in (-1.0, 1.0):
        a = np.zeros(degree + 1)
        a[0], a[-1] = 1.0, sign
        z, rc = polyroots_c.roots_one(a)
        assert rc == 0
        assert_structure(z)
        with mpmath.workdps(DIGITS):
            want = np.array([complex(mpmath.expjpi((2 * k + (sign > 0)) / mpmath.mpf(degree)))
                             for k in range(degree)])
        assert relative_error(z, want) <= 4e-16


def test_zero_roots_exact_and_power_of_two_scaling():
    """Trailing zero coefficients give exact zeros; scaling a by 2^e leaves the roots bit for
    bit, scaling s by 2^e scales them exactly."""
    rng = np.random.default_rng(6)
    for degree in range(3, 9):
        base = from_roots(random_roots(rng, degree - 2), 3.0)
        a = np.concatenate([base, [0.0, 0.0]])
        z, rc = polyroots_c.roots_one(a)
        assert rc == 0
        assert (z == 0).sum() == 2
        z1, _ = polyroots_c.roots_one(base * 2.0 ** 40)
        z2, _ = polyroots_c.roots_one(base)
        assert np.array_equal(z1, z2)
        scaled = base * 2.0 ** (-7 * np.arange(base.size))          # roots times 2^-7
        z3, _ = polyroots_c.roots_one(scaled)
        assert np.array_equal(z3, z2 * 2.0 ** -7)


def test_wide_dynamic_range_keeps_relative_accuracy():
    """Roots 1e-8 .. 1e8 in one polynomial (companion-matrix eigenvalues give the small ones
    only to absolute accuracy): every root to 1e-12 relative."""
    roots = np.array([-1e-8, 2e-5, -3e-2, 0.5, -7.0, 4e3, -2e6, 1e8])
    a = from_roots(roots, 1.0)
    z, rc = polyroots_c.roots_one(a)
    assert rc == 0
    assert relative_error(z, reference(a)) <= SEPARATED_RTOL


# -- bad input -------------------------------------------------------------------------------
def test_argument_errors():
    ok = np.array([1.0, -3.0, 2.0])
    assert polyroots_c.roots_one(np.array([0.0, 1.0, 2.0]))[1] == STATUS["DOMAIN"]
    assert polyroots_c.roots_one(np.array([5.0]))[1] == STATUS["SIZE"]
    assert polyroots_c.roots_one(np.ones(polyroots_c.MAX_DEGREE + 2))[1] == STATUS["SIZE"]
    for bad in (np.nan, np.inf, -np.inf):
        for k in range(3):
            a = ok.copy()
            a[k] = bad
            z, rc = polyroots_c.roots_one(a)
            assert rc == STATUS["NONFINITE"] and np.isnan(z).all()
    z, rc = polyroots_c.roots_one(ok)
    assert rc == 0 and np.array_equal(z, [1.0, 2.0])
    assert polyroots_c.backward_error(ok, [np.nan])[1] == STATUS["NONFINITE"]
    assert polyroots_c.backward_error(np.array([0.0, 1.0]), [1.0])[1] == STATUS["DOMAIN"]


hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings, strategies as st  # noqa: E402

_finite = st.floats(allow_nan=False, allow_infinity=False)
_any = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=300, deadline=None)
@given(st.lists(_any, min_size=2, max_size=polyroots_c.MAX_DEGREE + 1))
@hypothesis.example([412128941979432.0, 0.0, 1.8257113121345026e+211, 66.0, 0.0, 0.0, 0.0, 0.0,
                     0.0, 1.0])
def test_any_input_gives_roots_or_a_status(coefficients):
    """Any doubles (NaN, inf, zero leading coefficient, any scale): a status code, never a
    crash; NaN roots exactly on error; on success finite roots in the documented order.
    CONVERGENCE is the documented status of coefficient spreads far beyond the solver's range
    (the example: 4e14 .. 1.8e211 .. 1, found by this test)."""
    a = np.array(coefficients)
    z, rc = polyroots_c.roots_one(a)
    if not np.isfinite(a).all():
        assert rc == STATUS["NONFINITE"]
    elif a[0] == 0:
        assert rc == STATUS["DOMAIN"]
    else:
        # DOMAIN: a root would overflow; CONVERGENCE: see the docstring
        assert rc in (STATUS["OK"], STATUS["DOMAIN"], STATUS["CONVERGENCE"])
    if rc != STATUS["OK"]:
        assert np.isnan(z).all()
    else:
        assert np.isfinite(z).all()
        assert_structure(z)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.floats(1e-8, 1e8), st.sampled_from([-1.0, 1.0])),
                min_size=3, max_size=9),
       st.integers(-900, 900))
def test_scaled_input_small_backward_error(coefficients, exponent):
    """Nonzero coefficients within 1e+-8 of 1 (any signs), the whole polynomial scaled by
    2^exponent (huge and tiny coefficients): roots found with backward error <= 1e-12. (Wider
    ranges inside one polynomial with roots at three or more widely separated scales are the
    documented limitation of bg_polyroots.c.)"""
    a = np.ldexp(np.array([m * sign for m, sign in coefficients]), exponent)
    z, rc = polyroots_c.roots_one(a)
    assert rc == STATUS["OK"]
    berr, rc = polyroots_c.backward_error(a, z)
    assert rc == 0
    assert berr.max() <= 1e-12, (a, z, berr)


def test_even_polynomials_give_exact_plus_minus_sets():
    """p(s) = q(s^2) (a model at v = 0): roots in exact {z, -z} sets, imaginary ones with real
    part exactly 0, to 1e-12 of mpmath, the same from the sweep driver after an unrelated row."""
    rng = np.random.default_rng(7)
    for n in (2, 3, 4):
        M, _, K0, _ = mechanical(rng, n)
        a = second_order_determinant(M, np.zeros((n, n)), 9.81 * K0)
        assert (a[1::2] == 0).all()
        z, rc = polyroots_c.roots_one(a)
        assert rc == 0
        assert np.array_equal(np.sort(z), np.sort(-z))
        assert (z.real[np.abs(z.real) < 1e-8 * np.abs(z)] == 0).all()
        if separated(reference(a)):
            assert relative_error(z, reference(a)) <= SEPARATED_RTOL
        rows = np.array([from_roots(random_roots(rng, 2 * n), 1.0), a])
        swept, status, _ = polyroots_c.sweep(rows)
        assert (status == 0).all() and np.array_equal(swept[1], z)
