"""The generated plant kernels (Chidzonga & Eitelberg): against an independent evaluation of the
SymPy model (lambdify), Jacobians against SymPy's and finite differences, C against numpy,
broadcasting, python-control state space, and bad input."""

import math

import numpy as np
import pytest

from bikegen import plant

sp = pytest.importorskip("sympy")

from derive.models import plant as model  # noqa: E402

RNG = np.random.default_rng(20240611)
BACKENDS = ["numpy"] + (["c"] if plant.backend() == "c" else [])


def random_points(n):
    x = np.column_stack([RNG.uniform(-0.6, 0.6, n), RNG.uniform(-2, 2, n),
                         RNG.uniform(-1.2, 1.2, n), RNG.uniform(-3, 3, n)])
    u = np.column_stack([RNG.uniform(-10, 10, n), RNG.uniform(-5, 5, n)])
    return x, u


@pytest.fixture(scope="module")
def sym():
    f, rk4 = model.numpy_model()
    A, B = model.jacobians()
    args = (model.STATE, model.INPUT, model.SYMBOLS)
    jac = sp.lambdify(args, (A, B), "numpy")
    return f, rk4, jac


def test_nominal_parameters_are_the_papers():
    p = plant.nominal_parameters()
    assert plant.PARAMETERS == ("M", "a", "b", "l", "g", "J", "c1", "c2", "tau1", "tau2")
    assert {k: p[k] for k in ("M", "a", "b", "l", "g", "c1", "c2")} == {
        "M": 75.0, "a": 0.5, "b": 1.2, "l": 1.0, "g": 9.81, "c1": 0.08, "c2": 0.7}
    assert p["J"] == p["M"] * p["l"] ** 2 == 75.0          # the documented choice
    assert p["tau1"] == p["tau2"] == 0.05
    assert set(plant.CHOICES) == {"J", "tau1", "tau2"}


@pytest.mark.parametrize("backend", BACKENDS)
def test_f_and_rk4_match_the_sympy_model(backend, sym):
    f, rk4, _ = sym
    x, u = random_points(200)
    p = plant.nominal_parameters()
    np.testing.assert_allclose(plant.f(x, u, p, backend=backend), f(x, u), rtol=1e-12,
                               atol=1e-12)
    np.testing.assert_allclose(plant.rk4_step(x, u, p, 0.01, backend=backend),
                               rk4(x, u, 0.01), rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("backend", BACKENDS)
def test_jacobians_match_sympy_and_finite_differences(backend, sym):
    *_, jac = sym
    x, u = random_points(50)
    p = plant.nominal_parameters()
    pv = [p[k] for k in plant.PARAMETERS]
    A, B = plant.jacobians(x, u, p, backend=backend)
    for i in range(len(x)):
        As, Bs = jac(list(x[i]), list(u[i]), pv)
        np.testing.assert_allclose(A[i], np.array(As, dtype=float), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(B[i], np.array(Bs, dtype=float), rtol=1e-12, atol=1e-12)
    h = 1e-6                                             # central differences, O(h^2)
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        fd = (plant.f(x + e, u, p) - plant.f(x - e, u, p)) / (2 * h)
        np.testing.assert_allclose(A[..., :, j], fd, rtol=1e-6, atol=1e-6)
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        fd = (plant.f(x, u + e, p) - plant.f(x, u - e, p)) / (2 * h)
        np.testing.assert_allclose(B[..., :, j], fd, rtol=1e-6, atol=1e-6)


@pytest.mark.skipif("c" not in BACKENDS, reason="compiled kernels not available")
def test_c_and_numpy_agree():
    x, u = random_points(500)
    p = plant.nominal_parameters()
    p["J"] = RNG.uniform(40, 120, 500)                  # one parameter set per point
    p["tau2"] = RNG.uniform(0.01, 0.3, 500)
    for fn in (plant.f, plant.jacobians):
        a = fn(x, u, p, backend="c")
        b = fn(x, u, p, backend="numpy")
        for ca, nb in zip(a if isinstance(a, tuple) else (a,), b if isinstance(b, tuple) else (b,)):
            np.testing.assert_allclose(ca, nb, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(plant.rk4_step(x, u, p, 0.005, backend="c"),
                               plant.rk4_step(x, u, p, 0.005, backend="numpy"), rtol=1e-12,
                               atol=1e-13)


@pytest.mark.parametrize("backend", BACKENDS)
def test_broadcasting(backend):
    x, u = random_points(15)
    x = x.reshape(5, 3, 4)[:, :1, :]                     # (5, 1, 4)
    u = u.reshape(5, 3, 2)[:1, :, :]                     # (1, 3, 2)
    p = plant.nominal_parameters()
    p["M"] = np.array([60.0, 75.0, 90.0])                # (3,)
    out = plant.f(x, u, p, backend=backend)
    A, B = plant.jacobians(x, u, p, backend=backend)
    step = plant.rk4_step(x, u, p, 0.01, backend=backend)
    assert out.shape == (5, 3, 4) and A.shape == (5, 3, 4, 4) and B.shape == (5, 3, 4, 2)
    assert step.shape == (5, 3, 4)
    for i in range(5):
        for j in range(3):
            q = dict(p, M=float(p["M"][j]))
            np.testing.assert_array_equal(out[i, j], plant.f(x[i, 0], u[0, j], q, backend=backend))
            np.testing.assert_array_equal(A[i, j], plant.jacobians(x[i, 0], u[0, j], q,
                                                                   backend=backend)[0])
    assert plant.f(np.zeros(4), np.zeros(2), plant.nominal_parameters()).shape == (4,)


def test_statespace_at_the_rocking_point():
    pytest.importorskip("control")
    p = plant.nominal_parameters()
    x_e = np.array([0.0, 0.0, math.pi / 4, 0.0])
    u_e = np.array([math.pi / 4 / p["c1"], 0.0])
    ss = plant.statespace(x_e, u_e, p)
    A, B = plant.jacobians(x_e, u_e, p)
    np.testing.assert_array_equal(ss.A, A)
    np.testing.assert_array_equal(ss.B, B)
    # open-loop poles: +-omega0 = +-sqrt(g/l) (J = M l^2) and the two motor poles -1/tau
    want = np.sort(np.array([-20.0, -20.0, -math.sqrt(9.81), math.sqrt(9.81)]))
    np.testing.assert_allclose(np.sort(ss.poles().real), want, rtol=1e-12)
    tilt = plant.statespace(x_e, u_e, p, outputs="theta")
    assert tilt.C.shape == (1, 4) and tilt.output_labels == ["theta"]
    with pytest.raises(ValueError, match="one operating point"):
        plant.statespace(np.zeros((2, 4)), u_e, p)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("change,kind,words", [
    ({"M": 0.0}, ValueError, ["'M'", "positive"]),
    ({"J": -1.0}, ValueError, ["'J'", "positive"]),
    ({"tau2": 0.0}, ValueError, ["'tau2'", "positive"]),
    ({"a": -0.1}, ValueError, ["'a'", "negative"]),
    ({"c1": float("nan")}, ValueError, ["'c1'", "finite"]),
    ({"l": "1"}, TypeError, ["'l'", "string"]),
])
def test_bad_parameters(backend, change, kind, words):
    p = dict(plant.nominal_parameters(), **change)
    with pytest.raises(kind) as err:
        plant.f(np.zeros(4), np.zeros(2), p, backend=backend)
    for w in words:
        assert w in str(err.value)


@pytest.mark.parametrize("backend", BACKENDS)
def test_bad_states_inputs_and_steps(backend):
    p = plant.nominal_parameters()
    with pytest.raises(ValueError, match="'x'.*shape"):
        plant.f(np.zeros(3), np.zeros(2), p, backend=backend)
    with pytest.raises(ValueError, match="'u'.*shape"):
        plant.f(np.zeros(4), np.zeros(4), p, backend=backend)
    with pytest.raises(ValueError, match="'x'.*finite"):
        plant.f(np.array([0, np.inf, 0, 0]), np.zeros(2), p, backend=backend)
    with pytest.raises(ValueError, match="'x'.*steering angle"):
        plant.f(np.array([0, 0, 1.6, 0]), np.zeros(2), p, backend=backend)
    with pytest.raises(ValueError, match="'dt'.*positive"):
        plant.rk4_step(np.zeros(4), np.zeros(2), p, 0.0, backend=backend)
    with pytest.raises(ValueError, match="'dt'.*finite"):
        plant.rk4_step(np.zeros(4), np.zeros(2), p, float("nan"), backend=backend)
    with pytest.raises(ValueError, match="do not broadcast"):
        plant.f(np.zeros((3, 4)), np.zeros((2, 2)), p, backend=backend)
    with pytest.raises(ValueError, match="unknown parameter"):
        plant.f(np.zeros(4), np.zeros(2), dict(p, tau3=1.0), backend=backend)


def test_rk4_converges_at_fourth_order():
    """Two half steps against one step: the error ratio of RK4 is 2^4 = 16 (+-20 %)."""
    p = plant.nominal_parameters()
    x0 = np.array([0.05, 0.1, 0.6, 0.4])
    u = np.array([7.0, 1.0])

    def run(dt, n):
        x = x0
        for _ in range(n):
            x = plant.rk4_step(x, u, p, dt)
        return x
    ref = run(0.0005, 400)
    e1 = np.abs(run(0.02, 10) - ref).max()
    e2 = np.abs(run(0.01, 20) - ref).max()
    assert 16 * 0.8 < e1 / e2 < 16 * 1.2
