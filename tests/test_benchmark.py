"""The generated kernels against the published benchmark (Meijaard et al. 2007): matrices,
Table 2 eigenvalues, weave and capsize speeds -- on both backends."""

import json
import math
import pathlib

import numpy as np
import pytest

from bikegen import whipple

BACKENDS = ["c", "numpy"]
SHARED = pathlib.Path(__file__).resolve().parents[2] / "shared" / "reference"


def _params(ref):
    p = {k: float(v) for k, v in ref["parameters"].items() if k != "lam"}
    p["lam"] = math.pi / 10
    return p


def test_embedded_benchmark_is_table_1(benchmark_reference):
    assert whipple.benchmark_parameters() == _params(benchmark_reference)


def test_tests_copy_of_reference_is_current(benchmark_reference):
    """tests/data holds a copy of shared/reference so the suite runs anywhere."""
    if not SHARED.exists():
        pytest.skip("shared/reference is not beside this checkout")
    assert json.loads((SHARED / "meijaard2007_benchmark.json").read_text()) == benchmark_reference


@pytest.mark.parametrize("backend", BACKENDS)
def test_canonical_matrices(benchmark_reference, backend):
    """M, C1, K0, K2 to 1e-12 relative (entrywise; exact zeros exactly)."""
    got = whipple.canonical(_params(benchmark_reference), backend=backend)
    for name, mat in zip(("M", "C1", "K0", "K2"), got):
        want = np.array(benchmark_reference["matrices"][name])
        assert mat.shape == (2, 2)
        np.testing.assert_allclose(mat, want, rtol=1e-12, atol=0, err_msg=name)


def _table2(ref):
    for row in ref["table2_eigenvalues"]:
        if "eigenvalues_real" in row:
            eig = [complex(float(x)) for x in row["eigenvalues_real"]]
        else:
            re, im = float(row["weave"]["re"]), float(row["weave"]["im"])
            eig = [complex(re, -im), complex(re, im), float(row["capsize"]), float(row["castering"])]
        yield row["v"], np.sort(np.array(eig, dtype=complex))


@pytest.mark.parametrize("backend", BACKENDS)
def test_table2_eigenvalues(benchmark_reference, backend):
    """Table 2 at v = 0..10 m/s: 1e-12 relative + 1e-13 absolute (printed to 14 decimals)."""
    rows = list(_table2(benchmark_reference))
    speeds = np.array([v for v, _ in rows], dtype=float)
    got = whipple.eigenvalues(_params(benchmark_reference), speeds, backend=backend)
    assert got.shape == (len(rows), 4)
    for (v, want), eig in zip(rows, got):
        np.testing.assert_allclose(eig.real, want.real, rtol=1e-12, atol=1e-13, err_msg=f"v={v}")
        np.testing.assert_allclose(eig.imag, want.imag, rtol=1e-12, atol=1e-13, err_msg=f"v={v}")


@pytest.mark.parametrize("backend", BACKENDS)
def test_weave_and_capsize_speeds(benchmark_reference, backend):
    """Closed-form boundaries: weave 4.29238253634111, capsize 6.02426201538837 m/s (1e-12)."""
    b = whipple.boundaries(_params(benchmark_reference), backend=backend)
    weave = float(benchmark_reference["speeds"]["weave"])
    capsize = float(benchmark_reference["speeds"]["capsize"])
    assert b["weave"].shape == (2,) and b["capsize"].shape == (1,)
    assert b["weave"][0] == pytest.approx(weave, rel=1e-12)
    assert np.isnan(b["weave"][1])
    assert b["capsize"][0] == pytest.approx(capsize, rel=1e-12)
    (lo, hi), = b["stable"]
    assert lo == pytest.approx(weave, rel=1e-12) and hi == pytest.approx(capsize, rel=1e-12)


def test_weave_frequency_at_the_weave_speed(benchmark_reference):
    """At the weave speed the weave pair is +-i 3.43503384866144 rad/s (w^2 = a3 / a1)."""
    p = _params(benchmark_reference)
    vw = whipple.boundaries(p)["weave"][0]
    a = whipple.charpoly(p, vw)
    omega = math.sqrt(a[3] / a[1])
    want = float(benchmark_reference["speeds"]["weave frequency at weave speed (rad/s)"])
    assert omega == pytest.approx(want, rel=1e-11)
    eig = whipple.eigenvalues(p, vw)
    pair = eig[np.argsort(-eig.real)][:2]      # the two with largest real part
    assert np.abs(pair.real).max() < 1e-9
    assert np.abs(np.abs(pair.imag) - want).max() < 1e-9


def test_bifurcation_speed(benchmark_reference):
    """Where the weave pair is born (0.68428307889246 m/s) the quartic has a double real root,
    3.78290405129320: the discriminant of the quartic changes sign there. Found by bisection on
    the kernels' coefficients; checked on the polynomial (residuals), not on root digits."""
    p = _params(benchmark_reference)
    want_v = float(benchmark_reference["speeds"]["bifurcation (weave pair born)"])
    want_root = float(benchmark_reference["speeds"]["double real root at bifurcation speed"])

    def n_complex(v):
        return int(np.sum(np.abs(whipple.eigenvalues(p, v).imag) > 0))

    lo, hi = 0.5, 0.9
    assert n_complex(lo) == 0 and n_complex(hi) == 2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if n_complex(mid) == 0 else (lo, mid)
    assert lo == pytest.approx(want_v, rel=1e-9)
    a = whipple.charpoly(p, want_v)
    for r in (want_root,):
        value = np.polyval(a, r)
        deriv = np.polyval(np.polyder(a), r)
        size = np.polyval(np.abs(a), abs(r))
        assert abs(value) < 1e-10 * size and abs(deriv) < 1e-6 * size
