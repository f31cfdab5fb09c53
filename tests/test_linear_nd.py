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
    closed-form table does not apply: the layout has e4 and the generic path is taken."""
    lin = {"M": _symbolic(2, "m"), "C1": _symbolic(2, "c"), "K0": _symbolic(2, "k"),
           "K2": _symbolic(2, "q", zero_columns=(0,))}
    spec, columns = analysis.stability_layout(lin)
    assert spec["columns"] == list(charpoly.COEFFICIENTS[:8]) + ["D3_0", "D3_2", "D3_4"]
    assert spec["oscillatory"] == "D3" and spec["divergence"] == "a4"
    assert analysis.closed_form(spec)
    lin["K2"] = _symbolic(2, "q")
    spec, _ = analysis.stability_layout(lin)
    assert "e4" in spec["columns"] and not analysis.closed_form(spec)


def test_three_dof_coefficient_kernel_is_the_characteristic_polynomial():
    """A 3-DOF model whose matrices are linear in 4 parameters: the generated 'coefficients'
    function, evaluated through bikegen.stability.polynomial, equals det(M s^2 + v C1 s + g K0
    + v^2 K2) expanded by numpy from the eigenvalues of the state matrix (1e-9 relative)."""
    pytest.importorskip("casadi")
    from bikegen import stability
    a, b, c, g = syms = sp.symbols("a b c g", real=True)
    lin = {"M": sp.Matrix([[2 + a, b, 0], [b, 3, c], [0, c, 1 + a]]),
           "C1": sp.Matrix([[0, 1 + a, b], [-b, 0, 2], [c, 1, 0]]),
           "K0": sp.Matrix([[-1 - a, 0, b], [c, -2, 0], [0, b, 1]]),
           "K2": sp.Matrix([[0, a, 0], [0, 1 + c, b], [0, 0, 2]])}
    module = types.SimpleNamespace(SYMBOLS=syms, MODEL=types.SimpleNamespace(
        names=("a", "b", "c", "g"), analyses={"linear": {"gravity": "g"}}))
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
    b, want = generic.boundaries(p), whipple.boundaries(p)
    assert set(b) == set(want)                       # the same keys on both paths
    eig = whipple.eigenvalues(p, b["weave"][0])
    near = eig[np.argmin(np.abs(eig.real))]          # the pair on the imaginary axis
    assert abs(near.real) < 1e-9 and abs(near.imag) > 1.0
    coef = whipple.coefficients(designs)
    assert np.array_equal(generic.stable_width(coef, 10.0), whipple.stable_width(coef, 10.0))


def _toy_model():
    """A 3-DOF linear model declared like a model module of derive/models (matrices linear in
    three parameters), for the runtime's generic path end to end."""
    from derive import modelspec as ms
    a, b, c, g = syms = sp.symbols("a b c g", real=True)
    lin = {"M": sp.Matrix([[2 + a, b, 0], [b, 3, c], [0, c, 1 + a]]),
           "C1": sp.Matrix([[0, 1 + a, b], [-b, 0, 2], [c, 1, 0]]),
           "K0": sp.Matrix([[-1 - a, 0, b], [c, -2, 0], [0, b, 1]]),
           "K2": sp.Matrix([[0, a, 0], [0, 1 + c, b], [0, 0, 2]])}
    model = ms.Model(
        name="toy3", title="A three-degree-of-freedom test model", reference="tests",
        parameters=tuple(ms.Parameter(n, n, "-") for n in ("a", "b", "c", "g")),
        rules=(ms.positive("a", "g"),),
        nominal={"n": {"a": sp.Rational(3, 10), "b": sp.Rational(1, 10),
                       "c": sp.Rational(1, 5), "g": sp.Rational(981, 100)}},
        analyses={"linear": {"coordinates": ["roll", "steer", "lean"],
                             "inputs": ["T4", "T7", "T9"], "units": {},
                             "boundary_names": {"oscillatory": "weave",
                                                "divergence": "capsize"}}})
    return types.SimpleNamespace(SYMBOLS=syms, MODEL=model, linearized=lambda: lin,
                                 __name__="derive.models.toy3"), lin


def test_a_three_dof_model_runs_through_the_generic_runtime(tmp_path, monkeypatch):
    """A 3-DOF model goes derive -> generated -> bikegen with no model-specific code: the
    linear analysis renders its numpy kernels, its n-DOF C kernels (compiled and checked for the
    leaning rider in tests/test_rider_lean.py; not built for this toy) and its spec, and
    bikegen.linear.LinearModel bound to the numpy kernels gives eigenvalues equal to those of its own state
    matrix (1e-9 relative), Lienard-Chipart verdicts equal to the eigenvalues' signs away from
    the boundaries, and boundary speeds where an eigenvalue is on the imaginary axis."""
    import importlib.util
    import json
    import jinja2
    from bikegen import spec as runtime_spec
    from derive.codegen import TEMPLATES
    module, lin = _toy_model()
    out = analysis.derive(module)
    assert set(out.files) == {"toy3.py", "c/bikegen_toy3.h", "c/bikegen_toy3.c"}
    template, context = out.files["toy3.py"]
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    (tmp_path / "toy3.py").write_text(env.get_template(template).render(banner="test", **context))
    spec = json.loads(json.dumps(module.MODEL.spec()))          # as the JSON file holds it
    spec["analyses"]["linear"].update(json.loads(json.dumps(out.spec)))
    loader = importlib.util.spec_from_file_location("toy3_kernels", tmp_path / "toy3.py")
    kernels = importlib.util.module_from_spec(loader)
    loader.loader.exec_module(kernels)
    monkeypatch.setattr(runtime_spec, "analysis",
                        lambda name, which: (spec, spec["analyses"][which], kernels))
    m = linear.LinearModel("toy3")
    assert m.backend() == "numpy" and not m.closed_form and m.degree == 6
    with pytest.raises(ValueError, match="parameter 'a'"):
        m.parameters(dict(m.nominal(), a=-1.0))
    speeds = np.linspace(0.0, 20.0, 401)
    rng = np.random.default_rng(7)
    found = 0
    for trial in range(8):
        p = m.nominal() if trial == 0 else dict(
            m.nominal(), a=rng.uniform(0.1, 0.6), b=rng.uniform(-0.3, 0.3),
            c=rng.uniform(-0.3, 0.3))
        eig = m.eigenvalues(p, speeds)
        A, _ = m.state_space(p, speeds)
        want = np.sort_complex(np.linalg.eigvals(A))
        assert np.allclose(np.sort_complex(eig), want, rtol=1e-9, atol=1e-9)
        real = eig.real.max(axis=-1)
        stable = m.is_stable(p, speeds)
        clear = np.abs(real) > 1e-6
        assert np.array_equal(stable[clear], (real < 0)[clear])
        b = m.boundaries(p)
        for v in b["weave"][np.isfinite(b["weave"])]:
            e = m.eigenvalues(p, float(v))
            k = np.argmin(np.abs(e.real))
            assert abs(e[k].real) < 1e-7 * (1 + np.abs(e).max()) and abs(e[k].imag) > 1e-6
            found += 1
        for v in b["capsize"][np.isfinite(b["capsize"])]:
            assert np.abs(m.eigenvalues(p, float(v))).min() < 1e-6
            found += 1
        # the stable intervals contain exactly the scanned stable speeds (away from the ends)
        inside = np.zeros_like(stable)
        for lo, hi in b["stable"]:
            inside |= (speeds > lo) & (speeds < hi)
        assert np.array_equal(inside[clear], stable[clear])
        width = m.stable_width(m.coefficients(p), 20.0)[0]
        assert width == pytest.approx(sum(min(hi, 20.0) - lo for lo, hi in b["stable"]
                                          if lo < 20.0), abs=1e-12)
    assert found >= 4, found
    assert m.eigenvalues(m.nominal(), np.array([])).shape == (0, 6)
