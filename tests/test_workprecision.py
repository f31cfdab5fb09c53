"""The work-precision comparison of `make bench` (bench/workprecision.py): its error measure, the
cost of a path at an accuracy (on synthetic power laws, where log-log interpolation is exact),
the fixed step of RK4, the map of pydy's states to bikegen's and the energy drift with the steer
torque's work. Nothing is timed here."""

import math
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench import nonlinear as peer  # noqa: E402
from bench import workprecision as wp  # noqa: E402
from bikegen import whipple_nonlinear as wnl  # noqa: E402


def test_state_error_is_the_largest_absolute_difference():
    rng = np.random.default_rng(3)
    ref = rng.normal(size=(101, 4))
    x = ref.copy()
    x[57, 2] += 3e-7
    x[12, 0] -= 5e-7
    assert wp.state_error(x, ref) == pytest.approx(5e-7, rel=1e-9)
    assert wp.state_error(ref, ref) == 0.0
    assert wp.state_error(x[:60], ref) == math.inf                # a run that stopped early
    x[3, 1] = np.nan
    assert wp.state_error(x, ref) == math.inf


def _power_law(tols, c=0.5, a=1e-3, order=5.0):
    """error = c tol, time = a (error)^(-1/order): log time linear in log error."""
    pts = []
    for tol in tols:
        err = c * tol
        t = a * err ** (-1.0 / order)
        pts.append((tol, err, (t, 0.8 * t, 1.3 * t)))
    return pts


def test_cost_at_interpolates_power_laws_exactly_and_never_extrapolates():
    pts = _power_law([1e-3, 1e-5, 1e-7, 1e-9])
    for acc in (4e-4, 1e-5, 3e-7, 5e-10):
        times, how = wp.cost_at(pts, acc)
        exact = 1e-3 * acc ** -0.2
        assert times[0] == pytest.approx(exact, rel=1e-12)       # median
        assert times[1] == pytest.approx(0.8 * exact, rel=1e-12)  # best
        assert times[2] == pytest.approx(1.3 * exact, rel=1e-12)
        assert how.startswith("tol")
    # coarser than the coarsest run: that run's time, not an extrapolation
    times, how = wp.cost_at(pts, 1e-2)
    assert times[0] == pts[0][2][0] and how == "tol 1e-03"
    # finer than the finest run: unreachable
    assert wp.cost_at(pts, 1e-10) is None


def test_cost_at_takes_the_cheapest_way_on_a_non_monotone_path():
    # the run at 1e-5 is more accurate and cheaper than the one at 1e-6 (it happens: step
    # sequences change with the tolerance); for an accuracy of 2e-6 three pairs of adjacent
    # runs bracket it and two runs reach it: the cheapest is between the 1e-4 and 1e-5 runs
    pts = [(1e-4, 5e-5, (2.0,) * 3), (1e-5, 1e-6, (3.0,) * 3), (1e-6, 4e-6, (5.0,) * 3),
           (1e-7, 5e-8, (8.0,) * 3)]
    times, how = wp.cost_at(pts, 2e-6)
    w = (math.log(2e-6) - math.log(5e-5)) / (math.log(1e-6) - math.log(5e-5))
    assert times[1] == pytest.approx(math.exp((1 - w) * math.log(2.0) + w * math.log(3.0)))
    assert how == "tol 1e-04..1e-05"
    # the ranking uses the best time (element 1) by default, element 0 when asked
    a = [(1e-3, 1e-4, (1.0, 0.9, 2.0))]
    b = [(1e-3, 1e-4, (0.95, 0.95, 1.0))]
    assert wp.fastest({"a": a, "b": b}, 1e-4)[1] == "a"
    assert wp.fastest({"a": a, "b": b}, 1e-4, by=0)[1] == "b"
    assert wp.fastest({"a": a, "b": b}, 1e-5) is None
    assert wp.cheapest_measured(pts, 4e-6)[0] == 1e-5
    assert wp.cheapest_measured(pts, 1e-9) is None


def test_rk4_step_divides_the_output_interval_evenly():
    for tol in wp.TOLERANCES:
        dt = wp.rk4_step(tol, 0.1)
        n = 0.1 / dt
        assert abs(n - round(n)) < 1e-9                         # whole steps per interval
        assert dt <= wp.RK4_STEP_SCALE * tol ** 0.25 * (1 + 1e-12)
        assert 0.1 / (round(n) - 1) > wp.RK4_STEP_SCALE * tol ** 0.25 or round(n) == 1


def test_pydy_state_map_recovers_bikegen_speeds():
    """A consistent bikegen state taken to pydy's 10 entries and back: the rear contact speeds
    u1, u2 solved from the rear contact rows equal bikegen's dependent speeds (1e-12 m/s), the
    non-holonomic residuals vanish (1e-13 m/s)."""
    setup = wp.Setup(wnl, wp.CASES[1], None)
    rng = np.random.default_rng(5)
    q = np.stack([wnl.configuration(setup.P, roll=r, steer=d)
                  for r, d in rng.uniform(-0.5, 0.5, (6, 2))])
    q[:, 2] = rng.uniform(-np.pi, np.pi, 6)                   # yaw enters u1, u2
    ui = np.column_stack([rng.uniform(-1, 1, 6), -rng.uniform(1, 10, 6) / 0.3,
                          rng.uniform(-1, 1, 6)])
    u = wnl.dependent_speeds(setup.P, q, ui)
    qp, up = setup.pydy_state(peer._to_pydy(q, u))
    np.testing.assert_allclose(qp[:, list(peer.Q_OF_X)], q[:, list(peer.Q_OF_X)], rtol=0, atol=0)
    np.testing.assert_allclose(up, u, rtol=0, atol=1e-12)
    assert np.abs(wnl.nonholonomic(setup.P, qp, up)).max() < 1e-13


def test_energy_drift_counts_the_steer_torque_work():
    """Work-energy: with a constant steer torque T7, E(t) - E(0) = T7 (q7(t) - q7(0)); the drift
    of a tight run of the turn entry is small (1e-7 J) while the energy itself changes by
    more than 1e-3 J."""
    case = wp.CASES[1]
    assert case.steer_torque != 0
    setup = wp.Setup(wnl, case, None)
    tr = setup.ours("rk45", rtol=1e-10, atol=1e-10)
    assert tr.fall is None
    h, a, e = setup.drifts(tr.q, tr.u)
    K, V = wnl.energy(setup.P, tr.q, tr.u)
    assert np.abs(K + V - K[0] - V[0]).max() > 1e-3
    assert e < 1e-7
    assert h < 1e-12 and a < 1e-12
    # the case reaches the large roll the bench says it does, without falling
    assert np.abs(tr.q[:, wnl.ROLL]).max() > 0.5
