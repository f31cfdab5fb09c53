"""Property-based tests (hypothesis) over random plausible bicycles and speeds: the C and numpy
kernels agree, eigenvalues satisfy the characteristic polynomial, and Lienard-Chipart agrees
with the eigenvalues."""

import math
import random

import numpy as np
from hypothesis import given, settings, strategies as st

from bicycles import random_bicycle
from bikegen import whipple

seeds = st.integers(min_value=0, max_value=2**32 - 1)
speeds = st.floats(min_value=-20.0, max_value=40.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(seed=seeds, v=speeds)
def test_backends_agree_and_roots_are_roots(seed, v):
    p = random_bicycle(random.Random(seed))
    ec = whipple.eigenvalues(p, v, backend="c")
    en = whipple.eigenvalues(p, v, backend="numpy")
    a = whipple.charpoly(p, v, backend="c")
    np.testing.assert_allclose(a, whipple.charpoly(p, v, backend="numpy"), rtol=1e-12, atol=0)
    assert np.isfinite(ec).all()
    # residual relative to the size of the terms: a small backward error for every root
    for z in ec:
        val = np.polyval(a, z)
        size = np.polyval(np.abs(a), abs(z))
        assert abs(val) <= 1e-12 * size
    # the two backends give the same multiset of roots, to the roots' conditioning
    scale = max(np.abs(en).max(), 1e-300)
    d = np.abs(ec[:, None] - en[None, :])
    assert d.min(axis=1).max() <= 1e-6 * scale
    # conjugate pairs come out exactly paired
    assert np.allclose(np.sort_complex(ec), np.sort_complex(ec.conj()), rtol=0, atol=0)


@settings(max_examples=200, deadline=None)
@given(seed=seeds, v=st.floats(min_value=0.0, max_value=30.0))
def test_is_stable_agrees_with_eigenvalues(seed, v):
    p = random_bicycle(random.Random(seed))
    stable = bool(whipple.is_stable(p, v))
    maxre = whipple.eigenvalues(p, v).real.max()
    if abs(maxre) > 1e-8:
        assert stable == (maxre < 0)


@settings(max_examples=60, deadline=None)
@given(seed=seeds)
def test_boundaries_are_sign_changes(seed):
    p = random_bicycle(random.Random(seed))
    """Inside each stable interval the bicycle is stable; just outside its ends (1e-7 relative)
    it is not, unless another interval starts there. At the end speed itself the verdict is a
    matter of rounding, so it is not tested."""
    b = whipple.boundaries(p)
    intervals = b["stable"]

    def inside(v):
        return any(lo < v < hi for lo, hi in intervals)

    for lo, hi in intervals:
        mid = 0.5 * (lo + hi) if math.isfinite(hi) else lo + 1.0
        assert whipple.is_stable(p, mid)
        for v in ([lo * (1 - 1e-7)] if lo > 0 else []) + ([hi * (1 + 1e-7)] if math.isfinite(hi) else []):
            if not inside(v):
                assert not whipple.is_stable(p, v)


garbage = st.one_of(
    st.just(float("nan")), st.just(float("inf")), st.just(-float("inf")),
    st.floats(max_value=-1e-9, allow_nan=False, allow_infinity=False),   # negative sizes
    st.text(max_size=3), st.none(), st.complex_numbers(allow_nan=False, min_magnitude=1e-3),
    st.lists(st.floats(0.1, 1.0), min_size=2, max_size=3).map(lambda x: [x, [1.0]]),
)
#: names for which any negative value is invalid (sizes, masses, inertia moments)
NON_NEGATIVE = ("w", "rR", "rF", "mR", "mB", "mH", "mF", "IRxx", "IRyy", "IFxx", "IFyy",
                "IBxx", "IByy", "IBzz", "IHxx", "IHyy", "IHzz", "g")


@settings(max_examples=300, deadline=None)
@given(seed=seeds, name=st.sampled_from(NON_NEGATIVE), value=garbage,
       kernel=st.sampled_from(["eigenvalues", "is_stable", "charpoly", "boundaries", "canonical"]))
def test_garbage_is_refused_never_answered(seed, name, value, kernel):
    """Bad values (NaN, inf, negative sizes, strings, None, complex, ragged) are refused with a
    ValueError or TypeError that names the parameter -- never answered with NaN."""
    p = random_bicycle(random.Random(seed))
    p[name] = value
    fn = getattr(whipple, kernel)
    args = (p,) if kernel in ("boundaries", "canonical") else (p, 3.0)
    try:
        fn(*args)
    except (ValueError, TypeError) as exc:
        text = str(exc)
        assert repr(name) in text or name in text
    else:
        raise AssertionError(f"{name}={value!r} was accepted")
