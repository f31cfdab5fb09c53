"""Single-call fast paths agree with the general (array) paths.

One design at one speed given as a float, one design of plain numbers, and one nonlinear state
given as float64 vectors each take a shorter route (bikegen.linear.LinearModel._one_point,
bikegen.params.validate's scalar branch, bikegen.nonlinear._single_rows). The results must be
bit-for-bit those of the general path (same C kernels on the same inputs), and the errors and
warnings the same words, attributed to the caller.
"""

import math
import random
import warnings

import numpy as np
import pytest

from bicycles import random_bicycle
from bikegen import whipple, whipple_nonlinear

pytestmark = pytest.mark.skipif(whipple.backend() != "c", reason="the fast paths are C only")

SPEEDS = (0.0, 0.3, 4.292383, 5.0, 6.0242, 12.5, -3.0, 7, np.float64(4.5), np.float32(2.5),
          np.int64(3))


def _designs(n=25):
    rng = random.Random(20261212)
    return [whipple.benchmark_parameters()] + [random_bicycle(rng) for _ in range(n)]


@pytest.mark.parametrize("kind", ["eigenvalues", "is_stable", "charpoly"])
def test_one_point_equals_array_path(kind):
    fn = getattr(whipple, kind)
    for p in _designs():
        P = whipple.parameters(p)
        for v in SPEEDS:
            fast = fn(P, v)
            general = fn(P, np.array(float(v)))          # 0-d array: the broadcasting path
            assert fast.shape == general.shape and fast.dtype == general.dtype
            assert np.array_equal(fast, general), (kind, v)
            from_dict = fn(p, v)                            # dict -> scalar validation
            assert np.array_equal(from_dict, general)


def test_bool_speed_is_refused_on_every_path():
    P = whipple.parameters(whipple.benchmark_parameters())
    for bad in (True, np.bool_(True), np.array(True)):
        with pytest.raises(TypeError, match="parameter 'v'"):
            whipple.eigenvalues(P, bad)


def test_one_point_rejects_bad_speed():
    P = whipple.parameters(whipple.benchmark_parameters())
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError, match=r"parameter 'v': value is .* \(must be finite\)"):
            whipple.eigenvalues(P, bad)
        with pytest.raises(ValueError, match=r"parameter 'v': value is .* \(must be finite\)"):
            whipple.is_stable(P, np.array(bad))


def test_scalar_validation_table_equals_array_validation():
    for p in _designs():
        fast = whipple.parameters(p)
        general = whipple.parameters({k: np.array(v) for k, v in p.items()})
        assert fast.shape == general.shape == ()
        assert np.array_equal(fast.table, general.table)
        assert fast.table.dtype == np.float64 and fast.table.flags.c_contiguous


def _bad_sets():
    b = whipple.benchmark_parameters()
    cases = {
        "negative mass": dict(b, mB=-85.0),
        "zero wheelbase": dict(b, w=0),
        "nan": dict(b, rR=math.nan),
        "inf": dict(b, IHxz=math.inf),
        "negative wheel inertia": dict(b, IRxx=-0.01),
        "frame inertia not PSD": dict(b, IBxz=20.0),
        "triangle inequality far off": dict(b, IByy=100.0),
        "steer axis tilt": dict(b, lam=2.0),
        "numpy scalar types": dict(b, mB=np.float32(-1.0), w=np.int64(1)),
        "steer axis tilt at pi/2": dict(b, lam=math.pi / 2),
        "steer axis tilt below -pi/2": dict(b, lam=-2.0),
        "an extra name": dict(b, mBB=85.0),
        "a misspelt name": {("mb" if k == "mB" else k): v for k, v in b.items()},
        "nan beside an int": dict(b, w=1, rF=math.nan),
        "-inf beside +inf": dict(b, IHxz=math.inf, IBxz=-math.inf),
    }
    return cases


@pytest.mark.parametrize("case", sorted(_bad_sets()))
def test_scalar_validation_errors_read_as_array_errors(case):
    p = _bad_sets()[case]
    with pytest.raises((ValueError, TypeError)) as fast:
        whipple.parameters(p)
    with pytest.raises((ValueError, TypeError)) as general:
        whipple.parameters({k: np.array(v) for k, v in p.items()})
    assert type(fast.value) is type(general.value)
    assert str(fast.value) == str(general.value)
    assert "np.float" not in str(fast.value)        # plain numbers in messages


def test_scalar_validation_of_plain_numbers():
    """ints become floats, finite values whose sum overflows are accepted, bool is refused
    (the fast path screens types and finiteness at once)."""
    from bikegen import params
    names = ("a", "b", "c")
    for p in ({"a": 1, "b": 2.5, "c": -3}, {"a": 1e308, "b": 1e308, "c": -1e308},
              {"a": np.float32(0.5), "b": 2, "c": np.int64(7)}):
        fast = params.validate(p, names)
        general = params.validate({k: np.array(v) for k, v in p.items()}, names)
        assert fast.shape == () and fast.table.dtype == np.float64
        assert np.array_equal(fast.table, general.table)
        assert fast.table.tolist() == [[float(p[n]) for n in names]]
    with pytest.raises(TypeError, match="parameter 'b'"):
        params.validate({"a": 1.0, "b": True, "c": 1.0}, names)
    with pytest.raises(ValueError, match=r"parameter 'c': value is nan \(must be finite\)"):
        params.validate({"a": 1.0, "b": 2.0, "c": math.nan}, names)


def test_plant_step_length_errors_read_the_same_on_both_paths():
    from bikegen import plant
    P = plant.parameters(plant.nominal_parameters())
    x, u = np.array([0.05, 0.0, 0.2, 0.5]), np.array([0.1, -0.2])
    assert np.array_equal(plant.rk4_step(x, u, P, 0.01), plant.rk4_step(x, u, P, np.array(0.01)))
    for bad in (math.nan, math.inf, -0.01, 0.0):
        with pytest.raises(ValueError) as fast:
            plant.rk4_step(x, u, P, bad)
        with pytest.raises(ValueError) as general:
            plant.rk4_step(x, u, P, np.array(bad))
        assert "'dt'" in str(fast.value) and str(fast.value) == str(general.value)


def test_non_scalars_still_take_the_array_path():
    b = whipple.benchmark_parameters()
    for odd, err in ((True, TypeError), ("85", TypeError), (1 + 2j, TypeError),
                     ([85.0, 80.0], None)):
        p = dict(b, mB=odd)
        if err is None:
            assert whipple.parameters(p).shape == (2,)
        else:
            with pytest.raises(err, match="parameter 'mB'"):
                whipple.parameters(p)


def test_triangle_warning_names_the_caller_on_both_paths():
    # a 2 % violation: warn, do not raise
    p = whipple.benchmark_parameters()
    p1 = 0.5 * (p["IBxx"] + p["IBzz"]) + math.hypot(0.5 * (p["IBxx"] - p["IBzz"]), p["IBxz"])
    p2 = 0.5 * (p["IBxx"] + p["IBzz"]) - math.hypot(0.5 * (p["IBxx"] - p["IBzz"]), p["IBxz"])
    b = dict(p, IByy=(p1 + p2) * 1.02)
    for given in (b, {k: np.array([v]) for k, v in b.items()}):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            whipple.eigenvalues(given, 5.0)
        assert len(caught) == 1 and "triangle inequality" in str(caught[0].message), [str(c.message) for c in caught]
        assert caught[0].filename == __file__


def test_one_warning_per_call_when_the_short_path_falls_back():
    """A dict is validated once per call, also when a one-state call leaves the short path
    (a list state, a NaN): a triangle-inequality warning is given once, at the caller's line."""
    p = whipple.benchmark_parameters()
    p1 = 0.5 * (p["IBxx"] + p["IBzz"]) + math.hypot(0.5 * (p["IBxx"] - p["IBzz"]), p["IBxz"])
    p2 = 0.5 * (p["IBxx"] + p["IBzz"]) - math.hypot(0.5 * (p["IBxx"] - p["IBzz"]), p["IBxz"])
    b = dict(p, IByy=(p1 + p2) * 1.02)
    q = whipple_nonlinear.configuration(whipple_nonlinear.parameters(p), 0.0, 0.0)
    nan_state = q.copy()
    nan_state[3] = math.nan
    for state, raises in ((q, False), (list(q), False), (nan_state, True)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if raises:
                with pytest.raises(ValueError, match="q"):
                    whipple_nonlinear.state_derivatives(b, state, np.zeros(3))
            else:
                whipple_nonlinear.state_derivatives(b, state, np.zeros(3))
        assert len(caught) == 1 and caught[0].filename == __file__, \
            [str(c.message) for c in caught]


def test_nonlinear_single_state_equals_general_path():
    rng = np.random.default_rng(5)
    for p in _designs(8):
        P = whipple_nonlinear.parameters(p)
        q = whipple_nonlinear.configuration(P, rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5))
        ui = rng.normal(size=3)
        T = rng.normal(size=3)
        for torques in (None, T):
            fast = whipple_nonlinear.state_derivatives(P, q, ui, torques)
            general = whipple_nonlinear.state_derivatives(P, q[None, :], list(ui),
                                                          None if torques is None else list(T))
            for a, b in zip(fast, general):
                assert a.shape == (8,) and b.shape == (1, 8)
                assert np.array_equal(a, b[0])


def test_nonlinear_single_state_checks_its_inputs():
    P = whipple_nonlinear.parameters(whipple.benchmark_parameters())
    q = whipple_nonlinear.configuration(P, 0.0, 0.0)
    bad = q.copy()
    bad[3] = math.nan
    with pytest.raises(ValueError, match="q"):
        whipple_nonlinear.state_derivatives(P, bad, np.zeros(3))
    with pytest.raises(ValueError, match="u_ind"):
        whipple_nonlinear.state_derivatives(P, q, np.zeros(4))
    with pytest.raises(ValueError, match="torques"):
        whipple_nonlinear.state_derivatives(P, q, np.zeros(3), np.array([0.0, math.inf, 0.0]))
    frozen = q.copy()
    frozen.setflags(write=False)                   # read-only input: same result
    assert np.array_equal(whipple_nonlinear.state_derivatives(P, frozen, np.ones(3))[1],
                          whipple_nonlinear.state_derivatives(P, q, np.ones(3))[1])
    # huge finite entries: no overflow warning, the general path's answer
    big = np.array([0.0, 0.0, 1e200])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fast = whipple_nonlinear.state_derivatives(P, q, np.ones(3), big)
    general = whipple_nonlinear.state_derivatives(P, q[None], np.ones(3), big)
    assert all(np.array_equal(a, b[0], equal_nan=True) for a, b in zip(fast, general))
    # the numpy backend, asked for, is used (it agrees with C to 1e-12 relative)
    u_c, ud_c = whipple_nonlinear.state_derivatives(P, q, np.ones(3))
    u_n, ud_n = whipple_nonlinear.state_derivatives(P, q, np.ones(3), backend="numpy")
    assert np.allclose(ud_n, ud_c, rtol=1e-12, atol=1e-12 * np.abs(ud_c).max())
    assert np.allclose(u_n, u_c, rtol=1e-12, atol=1e-12 * np.abs(u_c).max())


def test_one_design_stable_intervals_use_the_same_cuts_as_the_vectorized_code():
    """boundaries()['stable'] of one design runs on floats (bikegen.linear._squared_cuts_one,
    _lienard_chipart_one); its cut points and verdicts equal the vectorized helpers used for
    many designs, on random designs and on crafted rows that hit every branch (r4 = 0, r4 = r2
    = 0, negative discriminant, q = 0, d3 = 0, e2 = 0)."""
    from bikegen import linear
    rng = random.Random(8)
    rows = [whipple.coefficients(p) for p in _designs(60)]
    base = np.array(whipple.coefficients(whipple.benchmark_parameters()))
    I = {n: k for k, n in enumerate(whipple.COEFFICIENTS)}
    for changes in ({"r4": 0.0}, {"r4": 0.0, "r2": 0.0}, {"r0": 1e9}, {"r2": 0.0, "r0": 0.0},
                    {"d3": 0.0}, {"e2": 0.0}, {"d1": -5.0}, {"e0": -1.0}):
        row = base.copy()
        for k, val in changes.items():
            row[I[k]] = val
        rows.append(row)
    for row in rows:
        c = dict(zip(whipple.COEFFICIENTS, (float(x) for x in row)))
        vec = np.stack(linear._squared_cuts(row[None, :], I), axis=1)[0]
        assert sorted(x for x in vec if np.isfinite(x)) == sorted(linear._squared_cuts_one(c))
        for v in [rng.uniform(0.0, 20.0) for _ in range(20)]:
            assert bool(linear.lienard_chipart(row, np.array(v), I)) == \
                linear._lienard_chipart_one(c, v)
        width = linear.stable_width(row[None, :], 30.0, I)[0]
        want = sum(min(hi, 30.0) - lo for lo, hi in linear.stable_intervals(row, I) if lo < 30.0)
        assert width == pytest.approx(want, abs=1e-9)


def test_plant_single_state_equals_general_path():
    """One plant state and input as float64 vectors take a short path (bikegen.plant
    _one_state); results are the general path's bits, and bad states are still refused with
    the general path's words."""
    from bikegen import plant
    rng = np.random.default_rng(3)
    P = plant.parameters(plant.nominal_parameters())
    for _ in range(20):
        x = np.array([rng.normal(0, 0.3), rng.normal(), rng.uniform(-1.4, 1.4), rng.uniform(0, 3)])
        u = rng.normal(size=2)
        assert np.array_equal(plant.f(x, u, P), plant.f(list(x), list(u), P))
        for a, b in zip(plant.jacobians(x, u, P), plant.jacobians(x[None], u[None], P)):
            assert np.array_equal(a, b[0])
        assert np.array_equal(plant.rk4_step(x, u, P, 0.01),
                              plant.rk4_step(list(x), list(u), P, 0.01))
    big = np.array([0.0, 1e200, 0.1, 1.0])           # squares overflow: no warning, same bits
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.array_equal(plant.f(big, np.zeros(2), P),
                              plant.f(big[None], np.zeros(2), P)[0], equal_nan=True)
    with pytest.raises(ValueError, match=r"steering angle phi"):
        plant.f(np.array([0.0, 0.0, 1.6, 1.0]), np.zeros(2), P)
    with pytest.raises(ValueError, match=r"'x'"):
        plant.f(np.array([0.0, np.nan, 0.1, 1.0]), np.zeros(2), P)
    with pytest.raises(ValueError, match=r"'u'"):
        plant.f(np.zeros(4), np.zeros(3), P)
