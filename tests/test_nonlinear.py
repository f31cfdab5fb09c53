"""The nonlinear Whipple kernels (bikegen.whipple_nonlinear, bikegen/nonlinear.py): checked
against the linear model (eigenvalues, static turn relation), against physics that the kernels
do not encode directly (energy conservation, work of constant torques, circular steady turns),
against an independent geometric construction of the front contact (rotation matrices in
Moore's parameters), against DynamicistToolKit's Moore parameters, and C against numpy."""

import json
import math
import pathlib

import numpy as np
import pytest

from bicycles import random_bicycle
from bikegen import whipple
from bikegen import whipple_nonlinear as wnl
from bikegen import nonlinear

DATA = pathlib.Path(__file__).resolve().parent / "data"
BACKENDS = ["c", "numpy"]
BENCH = wnl.benchmark_parameters()


def _bikes(n=4, seed=5):
    rng = np.random.default_rng(seed)
    return [BENCH] + [random_bicycle(rng) for _ in range(n)]


def _random_states(p, n, rng, angle=0.5):
    """n consistent configurations (pitch on the ground) and random independent speeds."""
    roll = rng.uniform(-angle, angle, n)
    steer = rng.uniform(-angle, angle, n)
    q = wnl.configuration(p, roll, steer, backend="c")
    q[:, 0:3] = rng.uniform(-3, 3, (n, 3))
    q[:, 5] = rng.uniform(-10, 10, n)
    q[:, 7] = rng.uniform(-10, 10, n)
    u_ind = np.stack([rng.normal(0, 0.5, n), -rng.uniform(1, 10, n) / p["rR"],
                      rng.normal(0, 0.5, n)], axis=-1)
    return q, u_ind


# -- Moore parameters and the pitch ----------------------------------------------------------------
@pytest.mark.filterwarnings("ignore:.*triangle inequality")
def test_moore_parameters_match_dynamicisttoolkit():
    """moore_parameters equals dtk.bicycle.benchmark_to_moore (BicycleParameters' conversion,
    tests/data/make_moore_reference.py) for every bicycle in the data set, to 1e-14 relative
    (Tms, with rR = 0, is rejected by the parameter validation)."""
    ref = json.loads((DATA / "moore_reference.json").read_text())
    assert len(ref["bicycles"]) >= 10
    for name, entry in ref["bicycles"].items():
        if name == "Tms":
            with pytest.raises(ValueError, match="'rR'"):
                wnl.moore_parameters(entry["parameters"])
            continue
        got = wnl.moore_parameters(entry["parameters"])
        assert set(got) == set(entry["moore"]), name
        for key, want in entry["moore"].items():
            assert got[key] == pytest.approx(want, rel=1e-14, abs=1e-15), (name, key)


def test_moore_parameters_broadcast():
    bikes = _bikes(3)
    stacked = {k: np.array([b[k] for b in bikes]) for k in bikes[0]}
    got = wnl.moore_parameters(stacked)
    for i, b in enumerate(bikes):
        one = wnl.moore_parameters(b)
        for key in one:
            assert got[key][i] == one[key]


def _rot(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _front_contact_height(m, roll, pitch, steer):
    """Independent construction (Moore 2012, Sec. 2.3, in Moore's parameters): z (down) of the
    lowest point of the front wheel, rear contact at z = 0. Columns of C, E are the frames'
    axes in N."""
    B = _rot("x", roll)
    C = B @ _rot("y", pitch)
    E = C @ _rot("z", steer)
    do = -m["rr"] * B[:, 2]
    fo = do + m["d1"] * C[:, 0] + m["d2"] * C[:, 2] + m["d3"] * E[:, 0]
    ey_z = E[2, 1]
    return fo[2] + m["rf"] * math.sqrt(1.0 - ey_z * ey_z)


@pytest.mark.parametrize("backend", BACKENDS)
def test_pitch_upright_is_lam_and_solves_the_contact(backend):
    """Upright, q5 = lam (1 ulp); at random roll and steer the pitch puts the front wheel on the
    ground in the independent construction above (|z| < 1e-14 m) and h(q) = 0 (1e-15 m)."""
    rng = np.random.default_rng(1)
    for p in _bikes():
        assert abs(wnl.pitch(p, 0.0, 0.0, backend=backend) - p["lam"]) <= 4e-16 * (1 + p["lam"])
        m = wnl.moore_parameters(p)
        roll = rng.uniform(-0.8, 0.8, 20)
        steer = rng.uniform(-0.8, 0.8, 20)
        pitch = wnl.pitch(p, roll, steer, backend=backend)
        assert pitch.shape == (20,)
        for r, q5, s in zip(roll, pitch, steer):
            assert abs(_front_contact_height(m, r, q5, s)) < 1e-14
        q = wnl.configuration(p, roll, steer, backend=backend)
        h, dh = wnl.holonomic(p, q, backend=backend)
        assert np.abs(h).max() < 1e-15 and (np.abs(dh) > 0.1).all()


def test_pitch_backends_agree_and_broadcast():
    p = BENCH
    roll = np.linspace(-0.7, 0.7, 5)[:, None]
    steer = np.linspace(-0.9, 0.9, 4)[None, :]
    c = wnl.pitch(p, roll, steer, backend="c")
    n = wnl.pitch(p, roll, steer, backend="numpy")
    assert c.shape == (5, 4)
    np.testing.assert_allclose(c, n, rtol=0, atol=1e-15)
    # even in roll and steer together (mirror symmetry of the bicycle)
    np.testing.assert_allclose(wnl.pitch(p, -roll, -steer), c, rtol=0, atol=1e-15)


# -- C and numpy ----------------------------------------------------------------------------------
def test_c_and_numpy_kernels_agree():
    """Every kernel, both backends, random states of several designs: 1e-12 relative to the
    size of each output."""
    rng = np.random.default_rng(2)
    for p in _bikes():
        q, u_ind = _random_states(p, 50, rng)
        torques = rng.normal(0, 5, (50, 3))
        out = {}
        for b in BACKENDS:
            qd, ud = wnl.state_derivatives(p, q, u_ind, torques, backend=b)
            eq = wnl.equations(p, q, qd, torques, backend=b)
            E = wnl.energy(p, q, qd, backend=b)
            h = wnl.holonomic(p, q, backend=b)
            u = wnl.dependent_speeds(p, q, u_ind, backend=b)
            out[b] = [qd, ud, eq["M"], eq["F"], eq["A"], eq["Adu"], E[0], E[1], h[1], u]
        for k, (c, n) in enumerate(zip(out["c"], out["numpy"])):
            scale = np.abs(c).max()
            np.testing.assert_allclose(c, n, rtol=0, atol=1e-12 * scale, err_msg=str(k))


# -- the equations themselves ---------------------------------------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
def test_state_derivatives_satisfy_the_constraints(backend):
    """qdot = u satisfies A u = 0; udot satisfies the differentiated constraints A u' + Adu = 0
    and the constrained Kane equations T_n^T (M u' - F) = 0 (T_n: null space of A, from SVD),
    all to 1e-11 relative; M is symmetric positive definite."""
    rng = np.random.default_rng(3)
    for p in _bikes():
        q, u_ind = _random_states(p, 30, rng)
        torques = rng.normal(0, 5, (30, 3))
        qd, ud = wnl.state_derivatives(p, q, u_ind, torques, backend=backend)
        assert np.array_equal(qd[:, [3, 5, 6]], u_ind)
        eq = wnl.equations(p, q, qd, torques, backend=backend)
        A, M, F, Adu = eq["A"], eq["M"], eq["F"], eq["Adu"]
        scale_u = np.abs(qd).max()
        assert np.abs(wnl.nonholonomic(p, q, qd, backend=backend)).max() < 1e-13 * scale_u
        acc = np.einsum("nij,nj->ni", A, ud) + Adu
        assert np.abs(acc).max() < 1e-11 * (np.abs(Adu).max() + np.abs(ud).max())
        for k in range(q.shape[0]):
            _, _, vt = np.linalg.svd(A[k])
            Tn = vt[5:].T
            res = Tn.T @ (M[k] @ ud[k] - F[k])
            assert np.abs(res).max() < 1e-11 * (np.abs(M[k]).max() * np.abs(ud[k]).max()
                                                + np.abs(F[k]).max())
            np.testing.assert_allclose(M[k], M[k].T, rtol=0, atol=1e-14 * np.abs(M[k]).max())
            assert np.linalg.eigvalsh(M[k]).min() > 0


def test_adot_u_is_the_time_derivative_of_the_constraint_matrix():
    """Adu = (d/dt A(q)) u along q' = u: central differences of A(q + s u) u, step 1e-5,
    to 1e-8 relative."""
    rng = np.random.default_rng(4)
    p = _bikes(1)[1]
    q, u_ind = _random_states(p, 10, rng)
    u = wnl.dependent_speeds(p, q, u_ind)
    Adu = wnl.equations(p, q, u)["Adu"]
    s = 1e-5
    Ap = wnl.equations(p, q + s * u, u)["A"]
    Am = wnl.equations(p, q - s * u, u)["A"]
    fd = np.einsum("nij,nj->ni", (Ap - Am) / (2 * s), u)
    np.testing.assert_allclose(Adu, fd, rtol=0, atol=1e-8 * np.abs(Adu).max())


def test_energy_rate_is_the_power_of_the_torques():
    """dE/dt along (qdot, udot), by central differences of the energy kernel (derived from the
    bodies' kinetic energies, not from Kane's equations), equals T4 u4 + T6 u6 + T7 u7."""
    rng = np.random.default_rng(6)
    for p in _bikes(2):
        q, u_ind = _random_states(p, 10, rng)
        torques = rng.normal(0, 5, (10, 3))
        qd, ud = wnl.state_derivatives(p, q, u_ind, torques)
        s = 1e-6
        Kp, Vp = wnl.energy(p, q + s * qd, qd + s * ud)
        Km, Vm = wnl.energy(p, q - s * qd, qd - s * ud)
        rate = (Kp + Vp - Km - Vm) / (2 * s)
        power = np.sum(torques * u_ind, axis=-1)
        K, _ = wnl.energy(p, q, qd)
        np.testing.assert_allclose(rate, power, rtol=0, atol=1e-6 * np.abs(K).max())


def test_broadcasting_over_leading_dimensions():
    rng = np.random.default_rng(7)
    q, u_ind = _random_states(BENCH, 4, rng)
    qd, ud = wnl.state_derivatives(BENCH, q[:, None, :], u_ind[None, :3, :])
    assert qd.shape == ud.shape == (4, 3, 8)
    for i in range(4):
        for j in range(3):
            qd1, ud1 = wnl.state_derivatives(BENCH, q[i], u_ind[j])
            assert qd1.shape == (8,)
            np.testing.assert_array_equal(ud[i, j], ud1)
    # designs broadcast too
    bikes = _bikes(2)
    designs = {k: np.array([b[k] for b in bikes])[:, None] for k in bikes[0]}
    q0 = wnl.configuration(BENCH, 0.1, 0.05)
    _, ud = wnl.state_derivatives(designs, q0, u_ind[:2])
    assert ud.shape == (3, 2, 8)
    for i, b in enumerate(bikes):
        np.testing.assert_array_equal(ud[i, 1], wnl.state_derivatives(b, q0, u_ind[1])[1])


# -- linearization --------------------------------------------------------------------------------
def _fd_state_matrix(p, v, backend="c", step=1e-6):
    """d(roll, steer, roll rate, steer rate)'/d(same) of the nonlinear model about upright
    straight motion at rear wheel rate -v/rR, by central differences (pitch re-solved)."""
    J = np.zeros((4, 4))
    for k in range(4):
        rows = []
        for sign in (1, -1):
            x = np.zeros(4)
            x[k] = sign * step
            q = wnl.configuration(p, x[0], x[1], backend=backend)
            u_ind = np.array([x[2], -v / p["rR"], x[3]])
            _, ud = wnl.state_derivatives(p, q, u_ind, backend=backend)
            rows.append(np.array([x[2], x[3], ud[3], ud[6]]))
        J[:, k] = (rows[0] - rows[1]) / (2 * step)
    return J


@pytest.mark.parametrize("backend", BACKENDS)
def test_finite_difference_linearization_reproduces_the_linear_model(backend):
    """The state matrix from central differences (step 1e-6) of state_derivatives equals
    bikegen.whipple.state_space to 1e-9 relative to its largest entry (observed: 3e-12), and
    its eigenvalues equal bikegen.whipple.eigenvalues to 1e-9 relative to the spectral radius;
    benchmark and random bicycles at 1, 3, 5 and 8 m/s."""
    for p in _bikes(3 if backend == "c" else 1):
        for v in (1.0, 3.0, 5.0, 8.0):
            J = _fd_state_matrix(p, v, backend)
            A_lin, _ = whipple.state_space(p, v)
            scale = np.abs(A_lin).max()
            np.testing.assert_allclose(J, A_lin, rtol=0, atol=1e-9 * scale)
            got = np.sort_complex(np.linalg.eigvals(J))
            want = np.sort_complex(whipple.eigenvalues(p, v))
            radius = np.abs(want).max()
            # match as sets (sorting can pair a near-double root either way)
            for w in want:
                assert np.abs(got - w).min() < 1e-9 * radius, (v, got, want)


def test_rear_wheel_acceleration_is_second_order():
    p = BENCH
    for x in ([1e-4, 0, 0, 0], [0, 1e-4, 0, 0], [0, 0, 1e-4, 0], [0, 0, 0, 1e-4]):
        q = wnl.configuration(p, x[0], x[1])
        _, ud = wnl.state_derivatives(p, q, [x[2], -5 / p["rR"], x[3]])
        assert abs(ud[5]) < 1e-6     # O(1e-8) terms times O(100) coefficients


# -- simulation -----------------------------------------------------------------------------------
def _release(p, v, roll_rate=0.5):
    return wnl.configuration(p), np.array([roll_rate, -v / p["rR"], 0.0])


def test_energy_is_conserved_and_constraints_hold():
    """Benchmark, 5 m/s (self-stable), roll rate 0.5 rad/s, 10 s, rk45 with rtol = atol = 1e-12:
    |E(t) - E(0)| / E_kin(0) < 1e-9, |h(q)| < 1e-10 m and |A(q) u| < 1e-10 m/s at every output;
    the motion decays (self-stable)."""
    q0, u0 = _release(BENCH, 5.0)
    t = np.linspace(0.0, 10.0, 1001)
    tr = wnl.simulate(BENCH, q0, u0, t, rtol=1e-12, atol=1e-12)
    K, V = wnl.energy(BENCH, tr.q, tr.u)
    E = K + V
    assert np.abs(E - E[0]).max() / K[0] < 1e-9
    assert np.abs(wnl.holonomic(BENCH, tr.q)[0]).max() < 1e-10
    assert np.abs(wnl.nonholonomic(BENCH, tr.q, tr.u)).max() < 1e-10
    assert np.abs(tr.q[-100:, 3]).max() < 0.05 * np.abs(tr.q[:, 3]).max()
    assert tr.stats["accepted"] > 100 and tr.stats["evaluations"] > 6 * tr.stats["accepted"]


def test_work_of_constant_torques():
    """With constant torques E(t) - E(0) = T4 (q4 - q4(0)) + T6 (q6 - q6(0)) + T7 (q7 - q7(0))
    (power T4 u4 + T6 u6 + T7 u7), to 1e-9 relative to E_kin(0), a random bicycle self-stable
    at 4 m/s, 3 s; the constraints hold to 1e-10."""
    rng = np.random.default_rng(11)
    p = next(b for b in (random_bicycle(rng) for _ in range(200)) if whipple.is_stable(b, 4.0))
    q0, u0 = _release(p, 4.0, 0.2)
    T = np.array([0.1, -0.5, 0.05])     # leans it into a turn (24 deg) and speeds it up
    t = np.linspace(0.0, 3.0, 301)
    tr = wnl.simulate(p, q0, u0, t, torques=T, rtol=1e-12, atol=1e-12)
    K, V = wnl.energy(p, tr.q, tr.u)
    work = (tr.q[:, [3, 5, 6]] - tr.q[0, [3, 5, 6]]) @ T
    assert np.abs((K + V) - (K[0] + V[0]) - work).max() / K[0] < 1e-9
    assert np.abs(work).max() > 1e-2 * K[0]          # the torques did real work
    assert np.abs(wnl.holonomic(p, tr.q)[0]).max() < 1e-10
    assert np.abs(wnl.nonholonomic(p, tr.q, tr.u)).max() < 1e-10


def test_c_rk4_matches_the_numpy_reference():
    """The C integrator's RK4 and the Python driver on the numpy kernels (np.linalg.solve)
    agree to 1e-11 over 1 s (dt = 0.01); both agree with adaptive rk45 (rtol 1e-12) to 1e-6 rad,
    and halving dt cuts the RK4 error about 16-fold (fourth order)."""
    q0, u0 = _release(BENCH, 5.0)
    t = np.linspace(0.0, 1.0, 11)
    c = wnl.simulate(BENCH, q0, u0, t, method="rk4", dt=0.01, backend="c")
    n = wnl.simulate(BENCH, q0, u0, t, method="rk4", dt=0.01, backend="numpy")
    np.testing.assert_allclose(c.q, n.q, rtol=0, atol=1e-11 * np.abs(c.q).max())
    np.testing.assert_allclose(c.u, n.u, rtol=0, atol=1e-11 * np.abs(c.u).max())
    assert c.stats == n.stats == {"accepted": 100, "rejected": 0, "evaluations": 400}
    ref = wnl.simulate(BENCH, q0, u0, t, rtol=1e-12, atol=1e-12)
    err1 = np.abs(c.q - ref.q)[:, [3, 6]].max()
    half = wnl.simulate(BENCH, q0, u0, t, method="rk4", dt=0.005)
    err2 = np.abs(half.q - ref.q)[:, [3, 6]].max()
    assert err1 < 1e-6 and 10 < err1 / err2 < 22


def test_python_driver_matches_the_c_integrator():
    """A callable torque (Python driver around the C right-hand side) that returns the
    constant torques reproduces the all-C integration step for step (1e-12); numpy-backend
    rk45 over 0.5 s agrees with C to 1e-10."""
    q0, u0 = _release(BENCH, 4.0, 0.3)
    T = np.array([0.0, 0.0, 0.4])
    t = np.linspace(0.0, 2.0, 21)
    c = wnl.simulate(BENCH, q0, u0, t, torques=T, rtol=1e-10, atol=1e-12)
    calls = []

    def torque(tc, q, u):
        calls.append(tc)
        assert q.shape == (8,) and u.shape == (8,)
        return T

    py = wnl.simulate(BENCH, q0, u0, t, torques=torque, rtol=1e-10, atol=1e-12)
    assert py.stats == c.stats and len(calls) == c.stats["evaluations"]
    np.testing.assert_allclose(py.q, c.q, rtol=0, atol=1e-12 * np.abs(c.q).max())
    tn = t[:6] / 4
    cn = wnl.simulate(BENCH, q0, u0, tn, torques=T, rtol=1e-8, atol=1e-10, backend="c")
    nn = wnl.simulate(BENCH, q0, u0, tn, torques=T, rtol=1e-8, atol=1e-10, backend="numpy")
    np.testing.assert_allclose(nn.q, cn.q, rtol=0, atol=1e-10 * np.abs(cn.q).max())


def test_callable_feedback_torque_changes_the_motion():
    """Roll-rate feedback to the steer torque (T7 = 10 u4 N m s/rad; the linear closed loop at
    3 m/s has eigenvalues with real parts <= -0.19 1/s) keeps the bicycle up at 3 m/s, where the
    free bicycle falls: roll below 0.1 rad for 5 s and decaying."""
    q0, u0 = _release(BENCH, 3.0, 0.2)
    t = np.linspace(0.0, 5.0, 51)
    tr = wnl.simulate(BENCH, q0, u0, t, torques=lambda tc, q, u: [0.0, 0.0, 10.0 * u[3]],
                      rtol=1e-8, atol=1e-10)
    assert np.abs(tr.q[:, 3]).max() < 0.1
    assert np.abs(tr.q[-10:, 3]).max() < 0.5 * np.abs(tr.q[:, 3]).max()
    free = wnl.simulate(BENCH, q0, u0, t)
    assert free.fall is not None and free.t[-1] <= free.fall.t < 5.0 and len(free.t) > 5


# -- steady turns ---------------------------------------------------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
def test_steady_turn_small_roll_matches_the_linear_static_relation(backend):
    """At roll 1e-4 rad, steer/roll and steer torque/roll equal the linear model's static
    relation (g K0 + v^2 K2) [roll, steer] = [0, T7] to 1e-6 relative."""
    for p in _bikes(2 if backend == "c" else 0):
        for v in (2.0, 5.0):
            roll = 1e-4
            st = wnl.steady_turn(p, roll, v, backend=backend)
            _, _, K0, K2 = whipple.canonical(p)
            K = p["g"] * K0 + v * v * K2
            steer = -K[0, 0] / K[0, 1] * roll
            T7 = K[1, 0] * roll + K[1, 1] * steer
            assert st["steer"] == pytest.approx(steer, rel=1e-6)
            assert st["torques"][2] == pytest.approx(T7, rel=1e-6)
            assert st["torques"][0] == 0.0 and abs(st["torques"][1]) < 1e-12


@pytest.mark.parametrize("roll,v", [(0.5, 5.0), (-0.3, 3.0), (0.7, 8.0)])
def test_steady_turn_large_roll_is_an_equilibrium(roll, v):
    """At large roll the turn is an equilibrium: independent accelerations and u3', u5', u8'
    vanish (1e-10), u1' = -u3 u2 and u2' = u3 u1 (the contact velocity turns at the yaw rate),
    T6 = 0; simulated from it for 3 s, roll, steer, pitch and u3..u8 stay constant (1e-8), the
    rear contact speed stays v and moves on a circle of the returned radius (1e-8 relative)."""
    p = BENCH
    st = wnl.steady_turn(p, roll, v)
    q, u_ind, T = st["q"], st["u_ind"], st["torques"]
    qd, ud = wnl.state_derivatives(p, q, u_ind, T)
    assert np.abs(ud[[2, 3, 4, 5, 6, 7]]).max() < 1e-10
    assert ud[0] == pytest.approx(-qd[2] * qd[1], abs=1e-10)
    assert ud[1] == pytest.approx(qd[2] * qd[0], abs=1e-10)
    assert math.hypot(qd[0], qd[1]) == pytest.approx(v, rel=1e-14)
    assert abs(T[1]) < 1e-10 and T[0] == 0.0
    t = np.linspace(0.0, 3.0, 31)
    tr = wnl.simulate(p, q, u_ind, t, torques=T, rtol=1e-12, atol=1e-12)
    for k in (3, 4, 6):
        assert np.abs(tr.q[:, k] - q[k]).max() < 1e-8
    assert np.abs(tr.u[:, 2:] - st["u"][2:]).max() < 1e-8 * np.abs(st["u"]).max()
    np.testing.assert_allclose(np.hypot(tr.u[:, 0], tr.u[:, 1]), v, rtol=1e-10)
    R = st["radius"]
    centre = np.array([0.0, R * np.sign(st["yaw_rate"])])
    dist = np.hypot(tr.q[:, 0] - centre[0], tr.q[:, 1] - centre[1])
    np.testing.assert_allclose(dist, R, rtol=1e-8)
    assert np.sign(st["steer"]) == np.sign(roll) == np.sign(st["yaw_rate"])


# -- bad input ------------------------------------------------------------------------------------
def test_bad_input_errors_name_the_argument():
    p = BENCH
    q = wnl.configuration(p)
    u = np.array([0.0, -10.0, 0.0])
    t = np.linspace(0, 1, 3)
    bad_q = q.copy()
    bad_q[3] = np.nan
    cases = [
        (lambda: wnl.state_derivatives(p, bad_q, u), ValueError, "'q'"),
        (lambda: wnl.state_derivatives(p, q[:7], u), ValueError, "q: expected shape"),
        (lambda: wnl.state_derivatives(p, q, u[:2]), ValueError, "u_ind: expected shape"),
        (lambda: wnl.state_derivatives(p, q, u, [1.0, np.inf, 0.0]), ValueError, "'torques'"),
        (lambda: wnl.state_derivatives(p, q, u, [1.0, 2.0]), ValueError, "torques: expected"),
        (lambda: wnl.state_derivatives(p, np.zeros((2, 8)), np.zeros((3, 3))), ValueError,
         "do not broadcast"),
        (lambda: wnl.state_derivatives(dict(p, mB=np.nan), q, u), ValueError, "'mB'"),
        (lambda: wnl.state_derivatives(dict(p, rF=-0.3), q, u), ValueError, "'rF'"),
        (lambda: wnl.pitch(p, "a", 0.0), TypeError, "'roll'"),
        (lambda: wnl.simulate(p, q, u, t, method="rk4", dt=0.0), ValueError, "dt"),
        (lambda: wnl.simulate(p, q, u, t, method="rk4", dt=-1.0), ValueError, "dt"),
        (lambda: wnl.simulate(p, q, u, t, method="rk4"), ValueError, "dt"),
        (lambda: wnl.simulate(p, q, u, t, rtol=0.0), ValueError, "rtol"),
        (lambda: wnl.simulate(p, q, u, t, atol=np.nan), ValueError, "atol"),
        (lambda: wnl.simulate(p, q, u, t, max_step=0.0), ValueError, "max_step"),
        (lambda: wnl.simulate(p, q, u, t[::-1]), ValueError, "t: output times"),
        (lambda: wnl.simulate(p, q, u, [0.0, np.nan]), ValueError, "'t'"),
        (lambda: wnl.simulate(p, q, u, t, method="euler"), ValueError, "method"),
        (lambda: wnl.simulate(p, q[:7], u, t), ValueError, "q0"),
        (lambda: wnl.simulate(p, q, u, t, torques=np.zeros(4)), ValueError, "torques"),
        (lambda: wnl.simulate(p, q, u, t, torques=lambda *a: [0, 0]), ValueError,
         "torques(t, q, u)"),
        (lambda: wnl.simulate(p, q, u, t, max_steps=0), ValueError, "max_steps"),
        (lambda: wnl.simulate({k: np.full(2, v) for k, v in p.items()}, q, u, t), ValueError,
         "one design"),
        (lambda: wnl.state_derivatives(p, q, u, backend="fortran"), ValueError, "backend"),
    ]
    for fn, exc, text in cases:
        with pytest.raises(exc) as info:
            fn()
        assert text in str(info.value), (text, str(info.value))


def test_integrator_limits_are_reported():
    q0, u0 = _release(BENCH, 5.0)
    t = np.linspace(0.0, 1.0, 3)
    for b in BACKENDS:
        with pytest.raises(nonlinear.KernelError, match="max_steps"):
            wnl.simulate(BENCH, q0, u0, t, rtol=1e-12, atol=1e-12, max_steps=5, backend=b)
        with pytest.raises(nonlinear.KernelError, match="max_steps"):
            wnl.simulate(BENCH, q0, u0, t, method="rk4", dt=1e-3, max_steps=10, backend=b)


# -- figure ---------------------------------------------------------------------------------------
def test_release_figure(tmp_path):
    pytest.importorskip("matplotlib")
    path = tmp_path / "release.png"
    fig = wnl.release_figure(path, duration=4.0)
    assert path.stat().st_size > 10000
    lines = fig.axes[0].get_lines()
    stable = [ln for ln in lines if ln.get_label().startswith("v = 5")][0]
    falls = [ln for ln in lines if ln.get_label().startswith("v = 3")][0]
    assert "falls" in falls.get_label() and "falls" not in stable.get_label()
    y = np.abs(stable.get_ydata())
    assert y[-50:].max() < 0.2 * y.max()


def test_fast_single_state_rhs_equals_state_derivatives():
    """whipple_nonlinear.rhs(p) gives bit-identical results to state_derivatives, keeps no
    state between calls, and still rejects non-finite input."""
    from bikegen import whipple_nonlinear as wn
    p = wn.parameters(wn.benchmark_parameters())
    f = wn.rhs(p, torques=[0.0, 0.1, -0.2])
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = wn.configuration(p, roll=rng.uniform(-0.3, 0.3), steer=rng.uniform(-0.3, 0.3))
        ui = rng.normal(size=3) + np.array([0.0, -15.0, 0.0])
        a = f(q, ui)
        b = wn.state_derivatives(p, q, ui, torques=[0.0, 0.1, -0.2])
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
    bad = q.copy()
    bad[3] = np.nan
    with pytest.raises(Exception, match="state_derivatives"):
        f(bad, ui)
    np.testing.assert_array_equal(f(q, ui)[1], b[1])


@pytest.mark.skipif(wnl.backend() != "c", reason="threaded batches are a C-backend feature")
def test_threaded_batches_equal_one_thread(monkeypatch):
    """Large batches of every batched kernel run in chunks on the thread pool; the results are
    bit for bit those of one thread (per-point parameters and torques included), and an error
    in any chunk is reported."""
    rng = np.random.default_rng(11)
    bikes = _bikes(4, seed=12)
    n = 3 * nonlinear.BATCH_CHUNK + 123            # several chunks, a ragged last one
    which = rng.integers(0, len(bikes), n)          # a bicycle per point
    P = wnl.parameters({k: np.array([b[k] for b in bikes])[which] for k in bikes[0]})
    roll, steer = rng.uniform(-0.4, 0.4, n), rng.uniform(-0.6, 0.6, n)
    ui = rng.normal(size=(n, 3))
    T = rng.normal(size=(n, 3))

    def everything():
        q = wnl.configuration(P, roll, steer)
        u = wnl.dependent_speeds(P, q, ui)
        out = [q, u, *wnl.state_derivatives(P, q, ui, T), *wnl.energy(P, q, u)]
        eq = wnl.equations(P, q, u, T)
        return out + [eq[k] for k in sorted(eq)] + list(wnl.holonomic(P, q))

    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "1")
    one = everything()
    monkeypatch.setenv("BIKEGEN_NUM_THREADS", "3")
    many = everything()
    assert len(one) == len(many) == 12
    for a, b in zip(one, many):
        assert a.shape[0] == n and np.array_equal(a, b)
    bad = wnl.configuration(P, roll, steer)
    bad[n - 5, 3] = np.nan                           # in the last chunk
    with pytest.raises(ValueError, match="q"):
        wnl.state_derivatives(P, bad, ui)


@pytest.mark.skipif(wnl.backend() != "c", reason="simulate_many is C only")
def test_simulate_many_equals_simulate_trajectory_by_trajectory(monkeypatch):
    """A batch (two designs x three initial states, per-state torques) gives each trajectory
    bit for bit what simulate() gives it alone, on one thread and on several."""
    bikes = _bikes(1, seed=30)                                   # the benchmark and one more
    p = {k: np.array([[b[k]] for b in bikes]) for k in bikes[0]}   # shape (2, 1)
    rng = np.random.default_rng(31)
    q0 = wnl.configuration(p, rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.05, 0.05, 3))
    assert q0.shape == (2, 3, 8)                                 # pitch of each design
    ui = np.stack([rng.normal(0, 0.3, 3), -rng.uniform(10, 20, 3), np.zeros(3)], axis=-1)
    T = np.stack([np.zeros(3), np.zeros(3), rng.normal(0, 0.1, 3)], axis=-1)
    t = np.linspace(0.0, 0.8, 41)            # before the random design falls over
    runs = {}
    for threads in ("1", "3"):
        monkeypatch.setenv("BIKEGEN_NUM_THREADS", threads)
        runs[threads] = wnl.simulate_many(p, q0, ui, t, torques=T)
    batch = runs["1"]
    assert batch.q.shape == (2, 3, 41, 8) and batch.status.shape == (2, 3)
    assert not batch.status.any() and (batch.stats["rows"] == 41).all()
    for name in ("q", "u"):
        assert np.array_equal(getattr(runs["1"], name), getattr(runs["3"], name))
    for i in range(2):
        for j in range(3):
            one = wnl.simulate(bikes[i], q0[i, j], ui[j], t, torques=T[j])
            assert np.array_equal(batch.q[i, j], one.q) and np.array_equal(batch.u[i, j], one.u)
            assert batch.stats["evaluations"][i, j] == one.stats["evaluations"]


@pytest.mark.skipif(wnl.backend() != "c", reason="simulate_many is C only")
def test_simulate_many_reports_failed_trajectories():
    """A trajectory that cannot finish (max_steps) is marked, its later rows are NaN, the
    others are untouched; by default the first failure is raised after all have run."""
    t = np.linspace(0.0, 1.0, 11)
    q0 = np.zeros((2, 8))
    ui = np.array([[0.0, -5.0 / 0.3, 0.0], [3.0, -5.0 / 0.3, 0.0]])     # a calm and a wild start
    calm = wnl.simulate(BENCH, q0[0], ui[0], t, max_steps=40)
    with pytest.raises(nonlinear.KernelError) as wild:
        wnl.simulate(BENCH, q0[1], ui[1], t, max_steps=40)
    rows = len(wild.value.trajectory.t)
    batch = wnl.simulate_many(BENCH, q0, ui, t, max_steps=40, on_error="nan")
    assert batch.status[0] == 0 and batch.status[1] == 9
    assert np.array_equal(batch.q[0], calm.q)
    assert batch.stats["rows"][1] == rows
    assert np.array_equal(batch.q[1, :rows], wild.value.trajectory.q)
    assert np.isnan(batch.q[1, rows:]).all() and np.isnan(batch.u[1, rows:]).all()
    with pytest.raises(nonlinear.KernelError, match=r"trajectory \(1,\) \(1 of 2 failed\)") as e:
        wnl.simulate_many(BENCH, q0, ui, t, max_steps=40)
    assert np.array_equal(e.value.batch.status, batch.status)
    with pytest.raises(ValueError, match="on_error"):
        wnl.simulate_many(BENCH, q0, ui, t, on_error="ignore")
    with pytest.raises(TypeError, match="constant torques"):
        wnl.simulate_many(BENCH, q0, ui, t, torques=lambda t, q, u: np.zeros(3))
    with pytest.raises(ValueError, match="q0"):
        wnl.simulate_many(BENCH, np.zeros((2, 7)), ui, t)
