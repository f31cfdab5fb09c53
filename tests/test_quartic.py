"""The quartic root solver inside the C kernels (csrc/bg_roots.c) against mpmath at 40
digits, through bg_whipple_eigenvalues with crafted coefficients (a0, b1 = a1, c0 = a2,
d1 = a3, e0 = a4 at v = 1).

Ordinary points (roots at least 5 % apart relative to the largest): relative error <= 1e-12.
Near-multiple roots: backward error |p(z)| / sum |a_i| |z|^i <= 1e-13."""


import numpy as np
import pytest

mpmath = pytest.importorskip("mpmath")

from bikegen import _clib  # noqa: E402
from bikegen import whipple  # noqa: E402


def c_roots(a):
    """Roots of rows a (n, 5) by the C kernel."""
    n = a.shape[0]
    coef = np.zeros((n, 11))
    coef[:, 0], coef[:, 1], coef[:, 2], coef[:, 4], coef[:, 6] = a.T
    design = np.arange(n, dtype=np.int64)
    v = np.ones(n)
    out = np.empty((n, 4), dtype=complex)
    eigenvalues = whipple._MODEL.kernels.function("eigenvalues")
    rc = eigenvalues(n, n, _clib.address(coef), _clib.address(design), _clib.address(v),
                     _clib.address(out))
    assert rc == 0
    return out


def from_roots(roots, lead):
    return np.real(np.poly(roots)) * lead


def families(rng, n):
    """Random quartics with known root structure: (coefficients, roots)."""
    cases = []
    for k in range(n):
        kind = k % 5
        scale = 10.0 ** rng.uniform(-4, 4)
        if kind == 0:      # complex pair + two real (the bicycle's usual spectrum)
            re, im = rng.uniform(-5, 5), rng.uniform(0.5, 10)
            r = [complex(re, im), complex(re, -im), rng.uniform(-20, -0.1), rng.uniform(-3, 3)]
        elif kind == 1:    # four real
            r = list(rng.uniform(-10, 10, 4))
        elif kind == 2:    # two complex pairs
            r = [complex(rng.uniform(-5, 5), s * w) for w in rng.uniform(0.3, 8, 2) for s in (1, -1)]
        elif kind == 3:    # v = 0 structure: +-x, +-y
            x, y = rng.uniform(0.5, 6, 2)
            r = [x, -x, y, -y] if rng.uniform() < 0.5 else [x, -x, 1j * y, -1j * y]
        else:              # a zero root
            r = [0.0, rng.uniform(-5, -0.5), complex(rng.uniform(-2, 2), rng.uniform(1, 4)),
                 complex(0, 0)]
            r[3] = r[2].conjugate()
        roots = np.array(r, dtype=complex) * scale
        cases.append((from_roots(roots, rng.uniform(0.1, 100)), roots))
    return cases


def reference(a):
    return np.array([complex(z) for z in mpmath.polyroots([mpmath.mpf(x) for x in a],
                                                          maxsteps=200, extraprec=200)])


def test_ordinary_points_match_mpmath():
    rng = np.random.default_rng(7)
    cases = families(rng, 1500)
    a = np.array([c for c, _ in cases])
    got = c_roots(a)
    checked = 0
    for k, row in enumerate(a):
        ref = reference(row)
        scale = np.abs(ref).max()
        gaps = np.where(np.eye(4, dtype=bool), np.inf, np.abs(ref[:, None] - ref[None, :]))
        if gaps.min() < 0.05 * scale:
            continue                                   # near-multiple: tested below
        d = np.abs(got[k][:, None] - ref[None, :]).min(axis=1)
        assert (d <= 1e-12 * np.maximum(np.abs(got[k]), 1e-3 * scale)).all(), (row, got[k], ref)
        checked += 1
    assert checked > 1000


def test_near_multiple_roots_small_backward_error():
    rng = np.random.default_rng(8)
    rows = []
    for _ in range(500):
        x = rng.uniform(-5, 5)
        eps = 10.0 ** rng.uniform(-12, -4)
        kind = rng.integers(3)
        if kind == 0:
            r = [x, x + eps, rng.uniform(-9, 9), rng.uniform(-9, 9)]
        elif kind == 1:
            w = rng.uniform(0.5, 5)
            r = [complex(x, w), complex(x, -w), complex(x + eps, w), complex(x + eps, -w)]
        else:
            r = [x, x + eps, x - eps, x + 2 * eps]
        rows.append(from_roots(np.array(r, dtype=complex), rng.uniform(0.5, 5)))
    a = np.array(rows)
    z = c_roots(a)
    assert np.isfinite(z).all()
    val = sum(a[:, k, None] * z**(4 - k) for k in range(5))
    size = sum(np.abs(a[:, k, None]) * np.abs(z)**(4 - k) for k in range(5))
    assert (np.abs(val) <= 1e-13 * size).all()
    # conjugate pairs exactly paired, real roots exactly real
    for row in z:
        assert np.array_equal(np.sort_complex(row), np.sort_complex(row.conj()))
