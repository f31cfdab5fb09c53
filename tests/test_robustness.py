"""Robustness: concurrent calls, C error codes through the Python layer, no state kept between
calls."""

import concurrent.futures
import random

import numpy as np
import pytest

from bicycles import random_bicycle, stack
from bikegen import _clib
from bikegen import whipple


def test_eight_threads_match_serial():
    """Batch kernels called from 8 Python threads at once give the serial results (the GIL is
    released around C calls; the kernels keep no global state)."""
    rng = random.Random(8)
    batches = [stack([random_bicycle(rng) for _ in range(40)], (40, 1)) for _ in range(8)]
    v = np.linspace(0, 10, 200)[None, :]
    serial = [(whipple.eigenvalues(b, v), whipple.is_stable(b, v)) for b in batches]
    with concurrent.futures.ThreadPoolExecutor(8) as pool:
        for _ in range(3):
            results = list(pool.map(lambda b: (whipple.eigenvalues(b, v), whipple.is_stable(b, v)),
                                    batches))
            for (e1, s1), (e2, s2) in zip(serial, results):
                np.testing.assert_array_equal(e1, e2)
                np.testing.assert_array_equal(s1, s2)


def test_threaded_large_batch_equals_single_thread(monkeypatch):
    rng = random.Random(9)
    p = stack([random_bicycle(rng) for _ in range(300)], (300, 1))
    v = np.linspace(0, 10, 400)[None, :]          # 120000 points: several chunks
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "1")
    one = whipple.eigenvalues(p, v)
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "4")
    many = whipple.eigenvalues(p, v)
    np.testing.assert_array_equal(one, many)
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "zero")
    with pytest.raises(ValueError, match="BIKEGEN_NUM_THREADS"):
        whipple.eigenvalues(p, v)


def test_threaded_plant_batches_equal_single_thread(monkeypatch):
    """The controller plant's f, jacobians and rk4_step over a large batch (per-point
    parameters): threads give the single-thread bits."""
    from bikegen import plant
    rng = np.random.default_rng(4)
    n = 200_000
    x = np.stack([rng.normal(0, 0.3, n), rng.normal(0, 1, n), rng.uniform(-1, 1, n),
                  rng.uniform(0, 3, n)], axis=-1)
    u = rng.normal(size=(n, 2))
    p = {k: v * rng.uniform(0.9, 1.1, n) for k, v in plant.nominal_parameters().items()}

    def everything():
        return [plant.f(x, u, p), *plant.jacobians(x, u, p), plant.rk4_step(x, u, p, 0.01)]
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "1")
    one = everything()
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "2")
    many = everything()
    for a, b in zip(one, many):
        assert a.shape[0] == n
        np.testing.assert_array_equal(a, b)


def test_general_broadcast_path_equals_grid_path():
    """Elementwise (design i with speed i) and transposed layouts take the index path (roots
    solved from scratch); the grid path warm-starts along each row of speeds. Both agree to
    rounding (1e-13 of the spectrum's size); charpoly and is_stable exactly."""
    rng = random.Random(10)
    designs = [random_bicycle(rng) for _ in range(30)]
    v = np.linspace(0, 10, 30)
    grid = whipple.eigenvalues(stack(designs, (30, 1)), v[None, :])       # (30, 30, 4)
    diag = whipple.eigenvalues(stack(designs), v)                           # (30, 4)
    scale = np.abs(grid).max(axis=-1, keepdims=True)
    d = grid[np.arange(30), np.arange(30)]
    assert (np.abs(diag - d) <= 1e-13 * scale[np.arange(30), np.arange(30)]).all()
    trans = whipple.eigenvalues(stack(designs, (1, 30)), v[:, None])       # (30, 30, 4)
    assert (np.abs(trans - grid.transpose(1, 0, 2)) <= 1e-13 * scale.transpose(1, 0, 2)).all()
    ok_grid = whipple.is_stable(stack(designs, (30, 1)), v[None, :])
    np.testing.assert_array_equal(whipple.is_stable(stack(designs), v), ok_grid[np.arange(30), np.arange(30)])
    cp = whipple.charpoly(stack(designs, (30, 1)), v[None, :])
    np.testing.assert_array_equal(whipple.charpoly(stack(designs), v), cp[np.arange(30), np.arange(30)])


@pytest.mark.parametrize("grid", ["coarse", "irregular", "repeated", "descending", "signs"])
def test_warm_start_on_awkward_speed_grids(grid):
    """The grid kernel extrapolates the factorization from the previous two speeds: on coarse,
    irregular, repeated (v1 == v0), descending and sign-changing speed grids its roots agree
    with solving every point from scratch (index path) to 1e-12 of the spectrum's size, and
    each root satisfies its polynomial to rounding (backward error <= 1e-13)."""
    rng = np.random.default_rng(21)
    v = {"coarse": np.linspace(0.0, 10.0, 12),
         "irregular": np.sort(rng.uniform(0.0, 12.0, 300)),
         "repeated": np.repeat(np.linspace(0.5, 9.0, 60), 3),
         "descending": np.linspace(10.0, 0.0, 250),
         "signs": np.linspace(-6.0, 6.0, 241)}[grid]
    designs = [random_bicycle(random.Random(k)) for k in range(40)]
    warm = whipple.eigenvalues(stack(designs, (40, 1)), v[None, :])          # grid path
    cold = whipple.eigenvalues(stack([d for d in designs for _ in v]),       # index path
                               np.tile(v, 40)).reshape(warm.shape)
    scale = np.abs(cold).max(axis=-1, keepdims=True)
    assert (np.abs(warm - cold) <= 1e-12 * scale).all()
    a = whipple.charpoly(stack(designs, (40, 1)), v[None, :])                 # (40, nv, 5)
    powers = warm[..., None] ** np.arange(4, -1, -1)                          # s^4 .. s^0
    residual = np.abs((powers * a[..., None, :]).sum(-1))
    size = (np.abs(powers) * np.abs(a[..., None, :])).sum(-1)
    assert (residual <= 1e-13 * size).all()


def test_warm_started_sweep_is_accurate_and_thread_independent(monkeypatch):
    """Long rows of speeds (more than one warm run of 4096): every root has a backward error
    below 1e-13 and the result does not depend on the thread count."""
    rng = random.Random(13)
    p = stack([random_bicycle(rng) for _ in range(6)], (6, 1))
    v = np.linspace(-5, 40, 10000)[None, :]
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "1")
    one = whipple.eigenvalues(p, v)
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "3")
    three = whipple.eigenvalues(p, v)
    np.testing.assert_array_equal(one, three)
    a = whipple.charpoly(p, v)
    val = sum(a[..., k, None] * one**(4 - k) for k in range(5))
    size = sum(np.abs(a[..., k, None]) * np.abs(one)**(4 - k) for k in range(5))
    assert (np.abs(val) <= 1e-13 * size).all()
    first = {k: float(np.ravel(x)[0]) for k, x in p.items()}
    cold = whipple.eigenvalues(stack([first] * 50), v[0, :50])      # index path: no warm start
    assert np.abs(cold - one[0, :50]).max() <= 1e-12 * np.abs(one[0, :50]).max()


def test_c_entry_points_return_error_codes():
    """Direct C calls with bad arguments return codes (no crash) and the next call works."""
    kernels = whipple._MODEL.kernels
    assert kernels.available()
    p = whipple.parameters(whipple.benchmark_parameters()).table
    out = np.empty(16)
    null = None                       # NULL
    assert kernels.function("canonical")(1, null, _clib.address(out)) == 1
    assert kernels.function("canonical")(-3, _clib.address(p), _clib.address(out)) == 2
    bad = p.copy()
    bad[0, 5] = np.nan
    assert kernels.function("canonical")(1, _clib.address(bad), _clib.address(out)) == 3
    coef = np.empty(11)
    massless = p.copy()                     # no mass, no inertia: M = 0, det M = 0
    for k, name in enumerate(whipple.PARAMETERS):
        if name.startswith(("m", "I")):
            massless[0, k] = 0.0
    assert kernels.function("coefficients")(1, _clib.address(massless), _clib.address(coef)) == 4
    assert kernels.function("canonical")(1, _clib.address(p), _clib.address(out)) == 0
    M, *_ = whipple.canonical(whipple.benchmark_parameters())
    assert out[0] == M[0, 0]


def test_out_buffers_are_filled_and_checked():
    """out= writes into a caller's buffer (same values as a fresh call) and refuses a wrong one."""
    rng = random.Random(12)
    p = stack([random_bicycle(rng) for _ in range(20)], (20, 1))
    v = np.linspace(0, 10, 30)[None, :]
    buf = np.empty((20, 30, 4), dtype=complex)
    res = whipple.eigenvalues(p, v, out=buf)
    assert res is buf
    np.testing.assert_array_equal(buf, whipple.eigenvalues(p, v))
    flags = np.empty((20, 30), dtype=bool)
    np.testing.assert_array_equal(whipple.is_stable(p, v, out=flags), whipple.is_stable(p, v))
    np.testing.assert_array_equal(whipple.is_stable(p, v, out=flags, backend="numpy"), flags)
    with pytest.raises(ValueError, match="out: expected"):
        whipple.eigenvalues(p, v, out=np.empty((20, 30, 4)))
    with pytest.raises(ValueError, match="out: expected"):
        whipple.charpoly(p, v, out=np.empty((30, 20, 5)))


def test_kernel_dispatch_maps_error_codes_and_backends():
    """bikegen._clib.Kernels, shared by every generated module: bad-input codes raise
    ValueError naming the entry point, other codes the module's failure class, unknown codes
    say so; a missing entry point is None and the backend falls back to numpy."""
    from bikegen import whipple_nonlinear
    from bikegen.nonlinear import KernelError
    k = whipple_nonlinear._MODEL.kernels
    k.check(0, "state_derivatives")
    with pytest.raises(ValueError, match=r"^state_derivatives: an input is NaN or infinite$"):
        k.check(3, "state_derivatives")
    with pytest.raises(KernelError, match="Newton's method on the pitch did not converge"):
        k.check(7, "pitch")
    with pytest.raises(KernelError, match="error code 99"):
        k.check(99, "pitch")
    with pytest.raises(ValueError, match="backend must be 'c' or 'numpy', got 'fortran'"):
        k.backend("fortran")
    lin = whipple._MODEL.kernels
    with pytest.raises(ValueError, match="coefficients: input outside the model's domain"):
        lin.check(4, "coefficients")
    missing = _clib.Kernels("bg_no_such_module", {"f": [_clib.CTYPES["i64"]]}, {})
    assert missing.function("f") is None and not missing.available()
    assert missing.backend() == "numpy"
    with pytest.raises(RuntimeError, match="C backend is not available: the library lacks the "
                                           "bg_no_such_module kernels"):
        missing.backend("c")


def test_empty_speed_arrays_give_empty_results():
    """An empty speed array is a batch of no points on both backends, not an error."""
    p = whipple.benchmark_parameters()
    for backend in ("c", "numpy"):
        assert whipple.eigenvalues(p, np.array([]), backend=backend).shape == (0, 4)
        assert whipple.charpoly(p, np.array([]), backend=backend).shape == (0, 5)
        assert whipple.is_stable(p, np.array([]), backend=backend).shape == (0,)
