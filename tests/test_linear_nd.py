"""The linear analysis for n degrees of freedom, end to end: the layout derive.analyses.linear
emits (the n-DOF table of derive.analyses.stability) matches the closed-form 2-DOF table
exactly, its generic coefficient kernel reproduces the characteristic polynomial of a 3-DOF
model, and the runtime's generic path (bikegen.linear with closed_form=False) reproduces the
closed-form Whipple kernels."""

import random
import types

import numpy as np
import pytest
import sympy as sp

from bicycles import random_bicycle, stack
from bikegen import linear, whipple
from derive import charpoly
from derive.analyses import linear as analysis


def _symbolic(n, name, zero_columns=()):
    return sp.Matrix(n, n, lambda i, j: 0 if j in zero_columns else sp.Symbol(f"{name}{i}{j}"))


def test_whipple_shaped_layout_is_the_closed_form_table():
    """2 x 2 with the Whipple's structural zero (K2's first column): the n-DOF columns are
    a0 .. e2 and D3_0, D3_2, D3_4, the latter checked equal to derive.charpoly's r0, r2, r4
    inside stability_layout (exact expansion); with a full K2 (det K2 != 0, an e4 term) the
    closed-form table does not apply and the analysis says so."""
    lin = {"M": _symbolic(2, "m"), "C1": _symbolic(2, "c"), "K0": _symbolic(2, "k"),
           "K2": _symbolic(2, "q", zero_columns=(0,))}
    spec, columns = analysis.stability_layout(lin)
    assert spec["columns"] == list(charpoly.COEFFICIENTS[:8]) + ["D3_0", "D3_2", "D3_4"]
    assert spec["oscillatory"] == "D3" and spec["divergence"] == "a4"
    lin["K2"] = _symbolic(2, "q")
    with pytest.raises(NotImplementedError, match="det K2 = 0"):
        analysis.stability_layout(lin)


def test_three_dof_coefficient_kernel_is_the_characteristic_polynomial():
    """A 3-DOF model whose matrices are linear in 4 parameters: the generated 'coefficients'
    function, evaluated through bikegen.stability.polynomial, equals det(M s^2 + v C1 s + g K0
    + v^2 K2) expanded by numpy from the eigenvalues of the state matrix (1e-9 relative)."""
    casadi = pytest.importorskip("casadi")
    from bikegen import stability
    a, b, c, g = syms = sp.symbols("a b c g", real=True)
    lin = {"M": sp.Matrix([[2 + a, b, 0], [b, 3, c], [0, c, 1 + a]]),
           "C1": sp.Matrix([[0, 1 + a, b], [-b, 0, 2], [c, 1, 0]]),
           "K0": sp.Matrix([[-1 - a, 0, b], [c, -2, 0], [0, b, 1]]),
           "K2": sp.Matrix([[0, a, 0], [0, 1 + c, b], [0, 0, 2]])}
    module = types.SimpleNamespace(SYMBOLS=syms,
                                   MODEL=types.SimpleNamespace(names=("a", "b", "c", "g")))
    canonical, coefficients = analysis.functions(module, lin)
    layout, _ = analysis.stability_layout(lin)
    assert layout["degree"] == 6 and len(layout["columns"]) == coefficients.size1_out(0)
    rng = np.random.default_rng(3)
    for _ in range(20):
        pv = np.array([rng.uniform(0.1, 0.5), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
                       9.81])
        table = np.array(coefficients(pv)).ravel()
        mats = np.array(canonical(pv)).reshape(4, 3, 3)
        M, C1, K0, K2 = mats
        for v in (0.0, 1.3, 4.0):
            A = np.block([[np.zeros((3, 3)), np.eye(3)],
                          [-np.linalg.solve(M, pv[3] * K0 + v * v * K2),
                           -np.linalg.solve(M, v * C1)]])
            want = np.linalg.det(M) * np.poly(np.linalg.eigvals(A)).real
            got = stability.polynomial(table, layout, np.array(v))
            assert np.allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())


def test_generic_runtime_path_reproduces_the_closed_form_kernels():
    """bikegen.linear.LinearModel('whipple', closed_form=False) -- the path a model with more
    than two degrees of freedom takes -- against the closed-form kernels: charpoly, is_stable
    and the boundaries bit for bit, eigenvalues to residual level, on the benchmark and 200
    random bicycles, C and numpy coefficient tables."""
    generic = linear.LinearModel("whipple", closed_form=False)
    rng = random.Random(11)
    designs = stack([random_bicycle(rng) for _ in range(200)])
    speeds = np.linspace(-1.0, 12.0, 27)
    for backend in ("c", "numpy"):
        for p in (whipple.benchmark_parameters(), designs):
            P = whipple.parameters(p)
            pv = P if P.shape == () else whipple.parameters(
                {k: np.asarray(x)[:, None] for k, x in p.items()})
            assert np.array_equal(generic.charpoly(pv, speeds, backend),
                                  whipple.charpoly(pv, speeds, backend=backend))
            assert np.array_equal(generic.is_stable(pv, speeds, backend),
                                  whipple.is_stable(pv, speeds, backend=backend))
            got, want = generic.boundaries(P, backend), whipple.boundaries(P, backend=backend)
            assert np.array_equal(got["weave"], want["weave"], equal_nan=True)
            assert np.array_equal(got["capsize"], want["capsize"], equal_nan=True)
            if P.shape == ():
                assert got["stable"] == want["stable"]
            eig = generic.eigenvalues(pv, speeds, backend)
            poly = whipple.charpoly(pv, speeds, backend=backend)
            resid = np.abs(sum(poly[..., k, None] * eig ** (4 - k) for k in range(5)))
            scale = sum(np.abs(poly[..., k, None]) * np.abs(eig) ** (4 - k) for k in range(5))
            assert (resid <= 1e-12 * scale).all()
    p = whipple.benchmark_parameters()
    b = generic.boundaries(p)
    v, omega = b["weave"][0], b["weave_frequency"][0]
    eig = whipple.eigenvalues(p, v)
    near = eig[np.argmin(np.abs(eig.real))]          # the pair on the imaginary axis
    assert abs(near.real) < 1e-9 and abs(abs(near.imag) - omega) < 1e-9 * omega
