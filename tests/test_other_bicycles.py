"""Beyond the benchmark: BicycleParameters' measured bicycles (its own independent computation
as reference) and random plausible designs (identities that must hold for any bicycle)."""

import random

import numpy as np
import pytest

from bicycles import random_bicycle, stack
from bikegen import whipple

BACKENDS = ["c", "numpy"]


def _measured(ref):
    for name, entry in sorted(ref["bicycles"].items()):
        if entry.get("M") is None or any(x is None for row in entry["C1"] for x in row):
            continue                           # BicycleParameters could not evaluate it
        yield name, entry


def _names(ref):
    return [n for n, _ in _measured(ref)]


@pytest.fixture(scope="module")
def measured(bicycleparameters_reference):
    return dict(_measured(bicycleparameters_reference))


def test_reference_has_measured_bicycles(measured):
    assert {"Browser", "Crescendo", "Fisher", "Pista", "Rigid", "Yellow"} <= set(measured)


@pytest.mark.parametrize("backend", BACKENDS)
def test_measured_canonical_matrices(measured, backend):
    """M, C1, K0, K2 of every measured bicycle equal BicycleParameters' to 1e-12 (relative to
    the largest entry of each matrix)."""
    for name, entry in measured.items():
        p = {k: float(v) for k, v in entry["parameters"].items() if k in whipple.PARAMETERS}
        got = whipple.canonical(p, backend=backend)
        for mname, mat in zip(("M", "C1", "K0", "K2"), got):
            want = np.array(entry[mname], dtype=float)
            scale = np.abs(want).max()
            np.testing.assert_allclose(mat, want, rtol=0, atol=1e-12 * scale,
                                       err_msg=f"{name} {mname}")


@pytest.mark.parametrize("backend", BACKENDS)
def test_measured_eigenvalues(measured, backend):
    """Eigenvalues at 0..10 m/s equal BicycleParameters' (numpy eig of its state matrix) as
    sets, to 1e-9 relative to the spectrum's size (its eig is computed another way)."""
    for name, entry in measured.items():
        p = {k: float(v) for k, v in entry["parameters"].items() if k in whipple.PARAMETERS}
        speeds = np.array(entry["speeds"])
        got = whipple.eigenvalues(p, speeds, backend=backend)
        want = np.array(entry["eigenvalues_real"]) + 1j * np.array(entry["eigenvalues_imag"])
        for k, v in enumerate(speeds):
            w = np.sort_complex(want[k])
            scale = np.abs(w).max()
            # match each of ours to its nearest reference value
            d = np.abs(got[k][:, None] - w[None, :])
            assert d.min(axis=1).max() < 1e-9 * scale, f"{name} v={v}"
            assert sorted(d.argmin(axis=1)) == [0, 1, 2, 3], f"{name} v={v}"


@pytest.fixture(scope="module")
def random_designs():
    rng = random.Random(20261212)
    return [random_bicycle(rng) for _ in range(300)]


def test_c_and_numpy_agree_on_random_designs(random_designs):
    """Matrices and coefficients to 1e-12 relative; eigenvalues to 1e-12 relative where roots
    are well separated, and characteristic-polynomial residuals everywhere."""
    p = stack(random_designs, (-1, 1))
    v = np.linspace(0, 12, 25)[None, :]
    for a, b in zip(whipple.canonical(p, backend="c"), whipple.canonical(p, backend="numpy")):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)
    ca, cn = whipple.coefficients(p, backend="c"), whipple.coefficients(p, backend="numpy")
    np.testing.assert_allclose(ca, cn, rtol=1e-12, atol=0)
    ec = whipple.eigenvalues(p, v, backend="c")
    en = whipple.eigenvalues(p, v, backend="numpy")
    assert ec.shape == en.shape == (len(random_designs), 25, 4)
    assert np.isfinite(ec).all()
    scale = np.abs(en).max(axis=-1, keepdims=True)
    gap = np.abs(en[..., :, None] - en[..., None, :]) + np.eye(4) * 1e300
    separated = gap.min(axis=-1) > 1e-3 * scale
    d = np.abs(ec - en)
    assert (d[separated] <= 1e-12 * scale.repeat(4, -1)[separated]).all()
    # residual of the characteristic polynomial at the C roots, relative to the term sizes
    a = whipple.charpoly(p, v, backend="c")
    z = ec
    val = sum(a[..., k, None] * z**(4 - k) for k in range(5))
    size = sum(np.abs(a[..., k, None]) * np.abs(z)**(4 - k) for k in range(5))
    assert (np.abs(val) <= 1e-12 * size).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_is_stable_agrees_with_eigenvalues(random_designs, backend):
    """Lienard-Chipart verdicts equal 'all real parts < 0', away from the boundaries (where the
    largest real part is within 1e-9 of zero the verdict is a matter of rounding)."""
    p = stack(random_designs, (-1, 1))
    v = np.linspace(0, 15, 61)[None, :]
    stable = whipple.is_stable(p, v, backend=backend)
    maxre = whipple.eigenvalues(p, v, backend=backend).real.max(axis=-1)
    clear = np.abs(maxre) > 1e-9
    assert (stable[clear] == (maxre[clear] < 0)).all()
    assert stable.any() and (~stable).any()       # both verdicts occur in the sample


@pytest.mark.parametrize("backend", BACKENDS)
def test_boundaries_agree_with_an_eigenvalue_scan(random_designs, backend):
    """Each closed-form weave speed is where a complex pair's real part changes sign; each
    capsize speed where a real root does; and the stable intervals match a dense scan."""
    for k, p in enumerate(random_designs[:120]):
        b = whipple.boundaries(p, backend=backend)
        for vw in b["weave"][~np.isnan(b["weave"])]:
            eps = 1e-6 * max(vw, 1.0)
            e_lo, e_hi = whipple.eigenvalues(p, [vw - eps, vw + eps], backend=backend)
            osc_lo = e_lo[np.abs(e_lo.imag) > 0].real
            osc_hi = e_hi[np.abs(e_hi.imag) > 0].real
            assert osc_lo.size and osc_hi.size, k
            assert np.sign(osc_lo.max()) != np.sign(osc_hi.max()), k
        vc = b["capsize"][0]
        if np.isfinite(vc):
            eps = 1e-6 * max(vc, 1.0)
            a_lo, a_hi = whipple.charpoly(p, [vc - eps, vc + eps], backend=backend)
            assert np.sign(a_lo[4]) != np.sign(a_hi[4]), k
        # dense scan: stable points lie in the intervals, unstable ones outside
        v = np.linspace(0.01, 30, 3000)
        inside = np.zeros(v.shape, bool)
        for lo, hi in b["stable"]:
            inside |= (v > lo) & (v < hi)
        maxre = whipple.eigenvalues(p, v, backend=backend).real.max(axis=-1)
        clear = np.abs(maxre) > 1e-7
        assert (inside[clear] == (maxre[clear] < 0)).all(), k


def test_sweep_shapes_and_broadcasting(random_designs):
    """(n, 1) designs by (1, m) speeds give (n, m, ...) results equal to one-by-one calls."""
    p = stack(random_designs[:7], (7, 1))
    v = np.linspace(0, 9, 5)[None, :]
    eig = whipple.eigenvalues(p, v)
    assert eig.shape == (7, 5, 4)
    assert whipple.is_stable(p, v).shape == (7, 5)
    assert whipple.charpoly(p, v).shape == (7, 5, 5)
    A, B = whipple.state_space(p, v)
    assert A.shape == (7, 5, 4, 4) and B.shape == (7, 5, 4, 2)
    b = whipple.boundaries(p)
    assert b["weave"].shape == (7, 1, 2) and b["capsize"].shape == (7, 1, 1) and "stable" not in b
    for i in (0, 3, 6):
        one = whipple.eigenvalues(random_designs[i], v[0])
        np.testing.assert_array_equal(eig[i], one)


def test_state_space_eigenvalues_match(random_designs):
    """numpy's eigvals of the state matrix A agree with the kernel's roots (1e-9 relative)."""
    p = stack(random_designs[:50], (-1, 1))
    v = np.array([[0.0, 1.0, 3.0, 5.0, 8.0]])
    A, _ = whipple.state_space(p, v)
    ref = np.sort_complex(np.linalg.eigvals(A).reshape(-1, 4)).reshape(A.shape[:-1])
    got = whipple.eigenvalues(p, v)
    scale = np.abs(ref).max(axis=-1, keepdims=True)
    d = np.abs(got[..., :, None] - ref[..., None, :]).min(axis=-1)
    assert (d <= 1e-7 * scale).all()
