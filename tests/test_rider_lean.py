"""The leaning-rider model (Moore 2012, "Leaning rider extension"; derive/models/
whipple_rider_lean.py) through the one pipeline, checked against independent references:

- BicycleParameters' ``MooreRiderLean2012Model`` (the dissertation's own Autolev-derived
  linearization; tests/data/rider_lean_reference.json, made by make_rider_lean_reference.py):
  state and input matrices and eigenvalues, eight parameter sets including random ones, ten
  speeds, lean stiffness 0 .. 2000 N m/rad and damping 0 .. 60 N m s/rad;
- the nonlinear kernels: their finite-difference linearization is the linear model; energy is
  conserved with c9 = 0 and no input; the upright pitch solves the contact constraint;
- the Whipple model: with a rigid lean joint (k9 -> infinity) four eigenvalues approach those of
  the Whipple bicycle with the upper body merged into the rear frame (parallel-axis theorem in
  Moore's parameters, converted to the benchmark's: an independent path through
  bikegen.whipple);
- the boundaries from the closed-form Hurwitz polynomials agree with an eigenvalue scan.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from bikegen import whipple, whipple_rider_lean as wrl

REFERENCE = json.loads((Path(__file__).parent / "data" / "rider_lean_reference.json").read_text())
JASON = wrl.browser_jason_parameters()


def _sets():
    return [(s["name"], s["parameters"]) for s in REFERENCE["sets"]]


def _match(got, want, tol):
    """Every eigenvalue of ``want`` has one of ``got`` within tol * spectral radius."""
    radius = max(1.0, np.abs(want).max())
    for w in want:
        assert np.abs(got - w).min() <= tol * radius, (w, got, want)


# -- against BicycleParameters ----------------------------------------------------------------
def test_parameters_are_bicycleparameters_names():
    assert list(wrl.PARAMETERS) == sorted(REFERENCE["sets"][0]["parameters"])
    assert wrl.COORDINATES == ("roll", "steer", "lean")


@pytest.mark.parametrize("name,p", _sets())
def test_state_space_matches_bicycleparameters(name, p):
    """A (6 x 6) and B (6 x 3) equal BicycleParameters' rows/columns 3, 5, 7, 8, 10, 11 to 1e-10
    of the largest entry, at every reference speed (including 0 and a negative speed)."""
    entry = next(s for s in REFERENCE["sets"] if s["name"] == name)
    for v, A_ref, B_ref in zip(REFERENCE["speeds"], entry["A"], entry["B"]):
        A, B = wrl.state_space(p, v)
        A_ref, B_ref = np.array(A_ref), np.array(B_ref)
        assert A.shape == (6, 6) and B.shape == (6, 3)
        np.testing.assert_allclose(A, A_ref, rtol=0, atol=1e-10 * np.abs(A_ref).max())
        np.testing.assert_allclose(B, B_ref, rtol=0, atol=1e-10 * np.abs(B_ref).max())


@pytest.mark.parametrize("name,p", _sets())
def test_eigenvalues_match_bicycleparameters(name, p):
    """The eigenvalues (roots of the closed-form characteristic polynomial) equal those of
    BicycleParameters' state matrix to 1e-9 of the spectral radius, as sets (pairing near double
    roots either way), at every reference speed; charpoly's roots are the same."""
    entry = next(s for s in REFERENCE["sets"] if s["name"] == name)
    speeds = np.array(REFERENCE["speeds"])
    eig = wrl.eigenvalues(p, speeds)
    assert eig.shape == (len(speeds), 6) and eig.dtype == np.complex128
    for k, A_ref in enumerate(entry["A"]):
        _match(eig[k], np.linalg.eigvals(np.array(A_ref)), 1e-9)
    poly = wrl.charpoly(p, speeds)
    assert poly.shape == (len(speeds), 7)
    for k in range(len(speeds)):
        _match(np.roots(poly[k]), eig[k], 1e-7)


def test_broadcasting_and_out():
    """Designs (3, 1) against speeds (1, 5): shapes (3, 5, 6); each point equals its own call;
    out= is filled in place."""
    p = {k: np.array([v, v * 1.05, v * 0.95])[:, None] if k in ("mg", "l6") else v
         for k, v in JASON.items()}
    v = np.linspace(0.5, 8.0, 5)[None, :]
    eig = wrl.eigenvalues(p, v)
    assert eig.shape == (3, 5, 6)
    one = {k: (x[1, 0] if np.ndim(x) else x) for k, x in p.items()}
    np.testing.assert_allclose(eig[1, 3], wrl.eigenvalues(one, float(v[0, 3])), rtol=1e-13)
    out = np.empty((3, 5, 6), dtype=np.complex128)
    assert wrl.eigenvalues(p, v, out=out) is out
    np.testing.assert_array_equal(out, eig)
    A, B = wrl.state_space(p, v)
    assert A.shape == (3, 5, 6, 6) and B.shape == (3, 5, 6, 3)
    stable = wrl.is_stable(p, v)
    assert stable.shape == (3, 5)
    np.testing.assert_array_equal(stable, (eig.real < 0).all(axis=-1))


def test_validation_names_the_parameter():
    bad = dict(JASON, mg=-1.0)
    with pytest.raises(ValueError, match="mg"):
        wrl.eigenvalues(bad, 3.0)
    with pytest.raises(ValueError, match="k9"):
        wrl.eigenvalues(dict(JASON, k9=float("nan")), 3.0)
    missing = {k: v for k, v in JASON.items() if k != "d4"}
    with pytest.raises(ValueError, match="d4"):
        wrl.state_space(missing, 3.0)


# -- the nonlinear kernels --------------------------------------------------------------------
def _lean_configuration(p, roll, steer, lean, backend):
    q = np.array(wrl.configuration(p, roll, steer, backend=backend), dtype=float)
    q[8] = lean
    return q


def _fd_state_matrix(p, v, backend, step=1e-6):
    """d(q4, q7, q9, u4, u7, u9)'/d(same) of the nonlinear model about upright straight motion
    at rear wheel rate -v/rr, by central differences (pitch re-solved)."""
    J = np.zeros((6, 6))
    for k in range(6):
        rows = []
        for sign in (1, -1):
            x = np.zeros(6)
            x[k] = sign * step
            q = _lean_configuration(p, x[0], x[1], x[2], backend)
            u_ind = np.array([x[3], -v / p["rr"], x[4], x[5]])
            _, ud = wrl.state_derivatives(p, q, u_ind, backend=backend)
            rows.append(np.array([x[3], x[4], x[5], ud[3], ud[6], ud[8]]))
        J[:, k] = (rows[0] - rows[1]) / (2 * step)
    return J


@pytest.mark.parametrize("backend", ["c", "numpy"])
def test_finite_difference_linearization_is_the_linear_model(backend):
    """Central differences (step 1e-6) of the nonlinear state derivatives equal state_space to
    1e-7 of its largest entry, for the published set, the de Lorenzo joint and a random set,
    at 1, 4 and 7 m/s."""
    if backend == "c" and wrl._NONLINEAR.backend() != "c":
        pytest.skip("compiled kernels not built")
    for name, p in _sets()[:2] + _sets()[4:5]:
        for v in (1.0, 4.0, 7.0):
            J = _fd_state_matrix(p, v, backend)
            A, _ = wrl.state_space(p, v)
            np.testing.assert_allclose(J, A, rtol=0, atol=1e-7 * np.abs(A).max(),
                                       err_msg=f"{name} at {v} m/s")


def test_upright_pitch_solves_the_contact_constraint():
    """The closed-form upright pitch (derive/models/whipple_rider_lean.nominal_pitch) zeroes the
    front contact height: |h| <= 1e-15 m, for every reference set."""
    for _, p in _sets():
        q = _lean_configuration(p, 0.0, 0.0, 0.0, "numpy")
        q_start = np.zeros(9)
        q_start[4] = wrl._NONLINEAR.pitch_start(wrl._NONLINEAR.parameters(p).table[:1])[0]
        h, _ = wrl.holonomic(p, q_start)
        assert abs(h) <= 1e-15
        assert q[4] == pytest.approx(q_start[4], abs=1e-15)


def test_energy_is_conserved_without_damping():
    """c9 = 0, no input, k9 = 128 N m/rad (a stiff enough joint), 4 m/s, roll rate 0.3 rad/s and
    lean rate 0.2 rad/s, 2 s, rk45 at rtol = atol = 1e-12: the total energy (kinetic, gravity and
    the lean spring) is constant to 1e-9 of the initial kinetic energy, the constraints hold to
    1e-10, and the lean moves (the spring is loaded)."""
    p = dict(JASON, k9=128.0, c9=0.0)
    q0 = _lean_configuration(p, 0.0, 0.0, 0.0, "c")
    u0 = np.array([0.3, -4.0 / p["rr"], 0.0, 0.2])
    t = np.linspace(0.0, 2.0, 201)
    tr = wrl.simulate(p, q0, u0, t, rtol=1e-12, atol=1e-12)
    K, V = wrl.energy(p, tr.q, tr.u)
    E = K + V
    assert np.abs(E - E[0]).max() / K[0] < 1e-9
    assert np.abs(wrl.holonomic(p, tr.q)[0]).max() < 1e-10
    assert np.abs(wrl.nonholonomic(p, tr.q, tr.u)).max() < 1e-10
    assert np.abs(tr.q[:, 8]).max() > 1e-3


def test_damping_dissipates():
    """With c9 > 0 and no input the total energy does not increase (to 1e-10 of E_kin(0)) and
    has fallen by the end."""
    p = dict(JASON, k9=128.0, c9=50.0)
    q0 = _lean_configuration(p, 0.0, 0.0, 0.0, "c")
    u0 = np.array([0.3, -4.0 / p["rr"], 0.0, 0.2])
    t = np.linspace(0.0, 1.0, 101)
    tr = wrl.simulate(p, q0, u0, t, rtol=1e-12, atol=1e-12)
    K, V = wrl.energy(p, tr.q, tr.u)
    E = K + V
    assert (np.diff(E) <= 1e-10 * K[0]).all()
    assert E[-1] < E[0] - 1e-6 * K[0]


# -- rigid rider: the Whipple model ------------------------------------------------------------
def _merged_benchmark(p):
    """Benchmark parameters of the bicycle with the upper body G fixed to the rear frame C at
    q9 = 0: G's mass centre and inertia written in C (G0 = C turned by -lam about y), combined
    with C's by the parallel-axis theorem, then Moore's parameters converted to the benchmark's
    (the inverse of bikegen.moore's formulas)."""
    rf, rr, d1, d2, d3 = (p[k] for k in ("rf", "rr", "d1", "d2", "d3"))
    d13 = d1 + d3
    lam = math.acos((rr - rf) / math.hypot(d2, d13)) - math.atan2(d13, d2)
    s, c = math.sin(lam), math.cos(lam)
    # G's axes in C: g1 = (c, 0, s), g3 = (-s, 0, c)
    R = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])    # columns g1, g2, g3 in C
    IG = np.array([[p["ig11"], 0, p["ig31"]], [0, p["ig22"], 0], [p["ig31"], 0, p["ig33"]]])
    IG_C = R @ IG @ R.T
    rG = p["d4"] * np.array([-s, 0.0, c]) + R @ np.array([p["l5"], 0.0, p["l6"]])
    rC = np.array([p["l1"], 0.0, p["l2"]])
    IC = np.array([[p["ic11"], 0, p["ic31"]], [0, p["ic22"], 0], [p["ic31"], 0, p["ic33"]]])
    m = p["mc"] + p["mg"]
    r = (p["mc"] * rC + p["mg"] * rG) / m

    def shift(mass, d):
        return mass * (d @ d * np.eye(3) - np.outer(d, d))

    I = IC + shift(p["mc"], rC - r) + IG_C + shift(p["mg"], rG - r)
    # Moore -> benchmark (axes turned back by lam)
    trail = rf * math.tan(lam) - d3 / c
    w = d1 / c - trail + rr * math.tan(lam)
    Rb = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])    # benchmark x, z in C
    IB = Rb @ I @ Rb.T
    IH = Rb @ np.array([[p["ie11"], 0, p["ie31"]], [0, p["ie22"], 0],
                          [p["ie31"], 0, p["ie33"]]]) @ Rb.T
    xB = r[0] * c + r[2] * s
    zB = -r[0] * s + r[2] * c - rr
    xH = w + p["l3"] * c + p["l4"] * s
    zH = -p["l3"] * s + p["l4"] * c - rf
    return {"w": w, "c": trail, "lam": lam, "g": p["g"], "rR": rr, "mR": p["md"],
            "IRxx": p["id11"], "IRyy": p["id22"], "xB": xB, "zB": zB, "mB": m,
            "IBxx": IB[0, 0], "IByy": IB[1, 1], "IBzz": IB[2, 2], "IBxz": IB[0, 2],
            "xH": xH, "zH": zH, "mH": p["me"], "IHxx": IH[0, 0], "IHyy": IH[1, 1],
            "IHzz": IH[2, 2], "IHxz": IH[0, 2], "rF": rf, "mF": p["mf"], "IFxx": p["if11"],
            "IFyy": p["if22"]}


def test_rigid_rider_is_the_whipple_bicycle():
    """k9 = 1e6 and 1e8 N m/rad: the four eigenvalues nearest the Whipple's (the bicycle with G
    merged into C) approach them, within 2e-3 and 2e-5 of the spectral radius (the difference
    falls like 1/k9), and the other two are the lean oscillation at about sqrt(k9 / I_lean)
    (|Im| > 300 rad/s); 2, 4, 6 m/s; the published set and a random one."""
    for _, base in (_sets()[0], _sets()[5]):
        bench = _merged_benchmark(base)
        for v in (2.0, 4.0, 6.0):
            want = whipple.eigenvalues(bench, v)
            errors = []
            for k9 in (1e6, 1e8):
                got = wrl.eigenvalues(dict(base, k9=k9, c9=0.0), v)
                lean = got[np.abs(got.imag) > 300.0]
                assert lean.size == 2
                rest = got[np.abs(got.imag) <= 300.0]
                radius = max(1.0, np.abs(want).max())
                errors.append(max(np.abs(rest - w).min() for w in want) / radius)
            assert errors[0] < 2e-3 and errors[1] < 2e-5 and errors[1] < errors[0] / 30


# -- boundaries -------------------------------------------------------------------------------
@pytest.mark.parametrize("name,p", _sets())
def test_boundaries_agree_with_an_eigenvalue_scan(name, p):
    """The stable intervals from the closed-form Hurwitz polynomials agree with the largest
    real part of the eigenvalues on a 0.01 m/s grid from 0.005 to 15 m/s: a grid speed is stable
    (max Re < -1e-9) exactly when it lies inside an interval, away from its ends by more than one
    grid step; at every boundary speed an eigenvalue has |Re| <= 1e-7 (relative to the spectral
    radius)."""
    b = wrl.boundaries(p)
    intervals = b["stable"]
    speeds = np.arange(0.005, 15.0, 0.01)
    eig = wrl.eigenvalues(p, speeds)
    top = eig.real.max(axis=-1)
    inside = np.zeros(speeds.shape, dtype=bool)
    near = np.zeros(speeds.shape, dtype=bool)
    for lo, hi in intervals:
        inside |= (speeds > lo) & (speeds < hi)
        near |= np.abs(speeds - lo) < 0.011
        if math.isfinite(hi):
            near |= np.abs(speeds - hi) < 0.011
    clear = ~near & (np.abs(top) > 1e-9)
    np.testing.assert_array_equal((top < 0)[clear], inside[clear], err_msg=name)
    for key in ("weave", "capsize"):
        for speed in np.ravel(b[key]):
            if np.isfinite(speed) and speed < 15.0:
                e = wrl.eigenvalues(p, float(speed))
                assert np.abs(e.real).min() <= 1e-7 * np.abs(e).max(), (name, key, speed, e)


def test_c_and_numpy_backends_agree():
    """The n-DOF C kernels (the layout's table in Horner's order, degree-6 roots by
    csrc/bg_polyroots.c, warm-started along the grid) and the numpy runtime (bikegen.stability):
    coefficients to 1e-13 relative, the characteristic polynomial to 1e-13 relative, the
    eigenvalues to 1e-12 of the spectral radius, and identical stability verdicts, on a grid
    and on scattered points."""
    if wrl.backend() != "c":
        pytest.skip("compiled kernels not built")
    rng = np.random.default_rng(9)
    p = {k: (v * rng.uniform(0.9, 1.1, (4, 1)) if k in ("mg", "l6", "d4") else v)
         for k, v in JASON.items()}
    p["k9"] = rng.uniform(0.0, 300.0, (4, 1))
    p["c9"] = rng.uniform(0.0, 50.0, (4, 1))
    coef_c = wrl.coefficients(p, backend="c")
    coef_np = wrl.coefficients(p, backend="numpy")
    np.testing.assert_allclose(coef_c, coef_np, rtol=1e-13, atol=1e-13 * np.abs(coef_np).max())
    for v in (np.linspace(0.0, 12.0, 301)[None, :], rng.uniform(-5.0, 12.0, (4, 7))):
        a_c = wrl.charpoly(p, v, backend="c")
        a_np = wrl.charpoly(p, v, backend="numpy")
        np.testing.assert_allclose(a_c, a_np, rtol=1e-13, atol=0)
        e_c = wrl.eigenvalues(p, v, backend="c")
        e_np = wrl.eigenvalues(p, v, backend="numpy")
        radius = np.abs(e_np).max(axis=-1, keepdims=True)
        dist = np.abs(e_c[..., :, None] - e_np[..., None, :]).min(axis=-1)
        assert (dist <= 1e-12 * np.maximum(1.0, radius)).all()
        np.testing.assert_array_equal(wrl.is_stable(p, v, backend="c"),
                                      wrl.is_stable(p, v, backend="numpy"))


def test_stable_width_is_the_sum_of_the_stable_intervals():
    """stable_width (vectorized over designs) equals the stable intervals of each design
    clipped to (0, vmax), to 1e-12 m/s, for 40 random joints and vmax = 6 and 15 m/s."""
    rng = np.random.default_rng(5)
    p = dict(JASON, k9=rng.uniform(0.0, 600.0, 40), c9=rng.uniform(0.0, 80.0, 40))
    coef = wrl.coefficients(p)
    for vmax in (6.0, 15.0):
        width = wrl.stable_width(coef, vmax)
        for k in range(40):
            one = wrl.boundaries(dict(JASON, k9=p["k9"][k], c9=p["c9"][k]))["stable"]
            want = sum(max(0.0, min(hi, vmax) - lo) for lo, hi in one if lo < vmax)
            assert width[k] == pytest.approx(want, abs=1e-12)
    assert (wrl.stable_width(coef, 15.0) > 0).any()


def test_c_roots_of_the_characteristic_polynomial_against_mpmath():
    """The C eigenvalues are the roots of the degree-6 characteristic polynomial to 1e-12
    relative (each root against mpmath's polyroots of the same double coefficients at 40
    digits) where the roots are separated (every other root farther than 1e-3 of the spectral
    radius), and have a backward error below 1e-13 everywhere (near double roots too); the
    published set and the de Lorenzo joint, 40 speeds from 0 to 10 m/s."""
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    speeds = np.linspace(0.0, 10.0, 40)
    for _, p in _sets()[:2]:
        poly = wrl.charpoly(p, speeds)
        eig = wrl.eigenvalues(p, speeds)
        for a, roots in zip(poly, eig):
            exact = np.array([complex(r) for r in mpmath.polyroots(
                [mpmath.mpf(float(x)) for x in a], maxsteps=200, extraprec=200)])
            radius = np.abs(exact).max()
            for r in roots:
                berr = abs(np.polyval(a, r)) / np.polyval(np.abs(a), abs(r))
                assert berr < 1e-13
                d = np.abs(exact - r)
                k = int(np.argmin(d))
                others = np.delete(exact, k)
                if np.abs(others - exact[k]).min() > 1e-3 * radius:
                    assert d[k] <= 1e-12 * max(abs(exact[k]), 1e-3 * radius), (r, exact[k])
