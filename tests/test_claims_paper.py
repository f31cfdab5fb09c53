"""Every verdict of the Chidzonga & Eitelberg claims (derive.claims.paper) asserted, each next to
an independent re-check: a second derivation (Lagrange's equations), the generated kernels,
python-control, or a simulation on the generated plant."""

import json
import math
import pathlib

import numpy as np
import pytest

sp = pytest.importorskip("sympy")
control = pytest.importorskip("control")

from derive.models import plant as model  # noqa: E402
from derive.claims import paper  # noqa: E402
from derive.claims.paper import kinematics, rocking_design, simulations  # noqa: E402
from derive.references import chidzonga_eitelberg as R  # noqa: E402
from bikegen import plant  # noqa: E402
from bikegen import rocking  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
REQUIRED = ([f"paper:({i})" for i in range(1, 28) if i != 9] + ["paper:(9a)", "paper:(9b)"]
            + ["paper:A.a3", "paper:A.a4", "paper:A.matrix", "paper:A.transfer-function",
               "paper:A.z1", "paper:A.z2", "paper:omega0", "paper:b2",
               "paper:stability-condition", "paper:k", "paper:crossover", "paper:dipole",
               "paper:fig8-small", "paper:fig8-large", "paper:sec5-stable"])

#: One worker computes the paper's claims once for every test that needs them
#: (pytest-xdist --dist loadgroup).
pytestmark = pytest.mark.xdist_group("paper")


@pytest.fixture(scope="module")
def ledger():
    """The paper's rows: from the expression cache when it holds the ledger under the current
    derivation key (make test derives it first, as make derive does: computed once per run),
    else computed here."""
    from derive import codegen
    rows = codegen.cached_claims()
    if rows is None:
        return {c.id: c for c in paper.claims()}
    return {c.id: c for c in rows if c.id.startswith("paper:")}


def verdicts(ledger, **want):
    got = {k: ledger[k].verdict for k in want}
    assert got == want


def nominal():
    return plant.nominal_parameters()


def test_ids_sources_and_tests(ledger):
    ids = list(ledger)
    assert set(REQUIRED) <= set(ids)
    assert "paper:(9)" not in ids
    assert all(i.startswith("paper:") for i in ids)
    here = globals()
    for c in ledger.values():
        assert c.source == paper.SOURCE
        path, name = c.test.split("::")
        assert path == "tests/test_claims_paper.py" and callable(here.get(name)), c.id
        assert (c.verdict == "holds") == (c.correct == ""), c.id


def test_kinematics(ledger):
    verdicts(ledger, **{"paper:(1)": "typo", "paper:(2)": "holds", "paper:(3)": "holds",
                        "paper:(4)": "holds", "paper:(5)": "holds", "paper:(6)": "holds"})
    # numeric re-check of (4): the front contact b ahead moves along psi + phi
    psi, phi, v = 0.3, 0.4, -0.7
    b = 1.2
    rate = v / b * math.tan(phi)
    vf = np.array([v * math.cos(psi) - b * math.sin(psi) * rate,
                   v * math.cos(psi) * 0 + v * math.sin(psi) + b * math.cos(psi) * rate])
    assert abs(vf[0] * math.sin(psi + phi) - vf[1] * math.cos(psi + phi)) < 1e-15
    # (1): a backward speed (v < 0, as rocking uses) is not a modulus: with v_r = |V_r| the
    # yaw rate of (4) has the wrong sign and the front contact slips sideways (0.56 m/s here)
    assert v < 0 <= math.hypot(v * math.cos(psi), v * math.sin(psi))
    rate_mod = abs(v) / b * math.tan(phi)
    vf_mod = np.array([v * math.cos(psi) - b * math.sin(psi) * rate_mod,
                       v * math.sin(psi) + b * math.cos(psi) * rate_mod])
    assert abs(vf_mod[0] * math.sin(psi + phi) - vf_mod[1] * math.cos(psi + phi)) > 0.5
    assert [q.verdict for q in ledger["paper:(1)"].parts] == ["holds", "typo"]


def test_tilt_model(ledger):
    verdicts(ledger, **{"paper:(7)": "needs-assumption", "paper:small-angle": "typo"})
    # independent derivation: Lagrange's equation for theta of the point mass on the
    # prescribed yawing ground line (positions in N, no reference frames)
    t = sp.Symbol("t")
    th, psi, v = (sp.Function(n)(t) for n in ("theta", "psi", "v"))
    X, Y = sp.Function("X")(t), sp.Function("Y")(t)
    M, a, l, g = model.M, model.a, model.l, model.g
    pos = sp.Matrix([X + a * sp.cos(psi) + l * sp.sin(th) * sp.sin(psi),
                     Y + a * sp.sin(psi) - l * sp.sin(th) * sp.cos(psi), l * sp.cos(th)])
    vel = pos.diff(t).subs({X.diff(t): v * sp.cos(psi), Y.diff(t): v * sp.sin(psi)})
    L = M / 2 * (vel.T * vel)[0] - M * g * pos[2]
    eq = sp.diff(L.diff(th.diff(t)), t) - L.diff(th)
    eq = eq.subs({X.diff(t, 2): sp.diff(v * sp.cos(psi), t),
                  Y.diff(t, 2): sp.diff(v * sp.sin(psi), t)})
    thdd = sp.solve(eq, th.diff(t, 2))[0]
    res = model.tilt_equation()
    S = res["symbols"]
    mech = res["theta_dd"].subs({S["Ixx"]: 0, S["Iyy"]: 0, S["Izz"]: 0}).subs(
        {S["theta"]: th, S["psi"]: psi, S["v_r"]: v})
    assert sp.simplify(thdd - mech) == 0
    # the dropped term, exactly: (M l^2 + Iyy - Izz)/J psi'^2 sin cos
    yaw = model.v_r * sp.tan(model.phi) / model.b
    assert sp.simplify(res["dropped"] - (M * l**2 + S["Iyy"] - S["Izz"]) / model.J * yaw**2
                       * sp.sin(model.theta) * sp.cos(model.theta)) == 0
    assert 0 < abs(kinematics.tilt_check()["ratio_at_fig8"]) < 0.01


def test_state_model(ledger):
    verdicts(ledger, **{"paper:(8)": "holds", "paper:(9a)": "holds", "paper:(9b)": "typo",
                        "paper:(10)": "holds"})
    p = nominal()
    x = np.array([0.1, -0.2, 0.5, 0.3])
    u = np.array([3.0, 0.5])
    f = plant.f(x, u, p)
    x3d = (p["c1"] * u[0] - x[2]) / p["tau1"]
    x4d = (p["c2"] * u[1] - x[3]) / p["tau2"]
    w2, mu = p["M"] * p["g"] * p["l"] / p["J"], p["a"] / (p["b"] * p["g"])

    def f2(div):
        return w2 * math.sin(x[0]) + mu * w2 * (x[3]**2 / p["a"] * math.tan(x[2])
                                               + x[3] / div * x3d
                                               + math.tan(x[2]) * x4d) * math.cos(x[0])
    assert abs(f2(math.cos(x[2])**2) - f[1]) < 1e-12          # the corrected (9b)
    assert abs(f2(p["c2"]**2) - f[1]) > 0.1                   # as printed
    np.testing.assert_allclose(f[[0, 2, 3]], [x[1], x3d, x4d], rtol=1e-15)
    # (10): at the tilt it gives, f = 0 for constant phi and v_r
    phi_e, v_e = 0.4, 2.0
    th_e = -math.atan(v_e**2 * math.tan(phi_e) / (p["b"] * p["g"]))
    f_e = plant.f(np.array([th_e, 0, phi_e, v_e]), np.array([phi_e / p["c1"], v_e / p["c2"]]), p)
    np.testing.assert_allclose(f_e, 0, atol=1e-14)


def test_linearization(ledger):
    verdicts(ledger, **{"paper:(11)": "holds", "paper:(13)": "holds",
                        "paper:(14)": "holds", "paper:(15)": "holds", "paper:A.a3": "holds",
                        "paper:A.a4": "holds", "paper:rocking-equilibrium": "holds"})
    # the printed coefficients, numerically, against the kernels' AD Jacobians
    p = nominal()
    phi_e, v_e = 0.4, 0.3
    th_e = -math.atan(v_e**2 * math.tan(phi_e) / (p["b"] * p["g"]))
    A, B = plant.jacobians(np.array([th_e, 0, phi_e, v_e]),
                           np.array([phi_e / p["c1"], v_e / p["c2"]]), p)
    w2, mu = p["M"] * p["g"] * p["l"] / p["J"], p["a"] / (p["b"] * p["g"])
    a1 = w2 * (math.cos(th_e) - mu * v_e**2 / p["a"] * math.tan(phi_e) * math.sin(th_e))
    a3 = mu * w2 * (v_e**2 / p["a"] - v_e / p["tau1"]) * math.cos(th_e) / math.cos(phi_e)**2
    a4 = mu * w2 * (2 * v_e / p["a"] - 1 / p["tau2"]) * math.tan(phi_e) * math.cos(th_e)
    b1p = mu * w2 * v_e / math.cos(phi_e)**2 * p["c1"] / p["tau1"] * math.cos(th_e)
    b2p = mu * w2 * p["c2"] / p["tau2"] * math.cos(th_e) * math.tan(phi_e)
    np.testing.assert_allclose(A[1], [a1, 0, a3, a4], rtol=1e-12)
    np.testing.assert_allclose(B[1], [b1p, b2p], rtol=1e-12)
    assert A[2, 2] == -1 / p["tau1"] and A[3, 3] == -1 / p["tau2"]   # not swapped
    assert np.max(np.linalg.eigvals(A).real) > 3.0                     # unstable tilt


def _parts(ledger, id_):
    return [q.verdict for q in ledger[id_].parts]


def _jacobians_from_eq7_and_eq8():
    """An independent derivation of the linearization: f of (9a) written out from (7) and the
    motor models (8) by hand (not derive.models.plant), differentiated by SymPy at a steady
    point with the inputs holding phi_e, v_re."""
    M, a, b, l, g, J, c1, c2, t1, t2 = model.SYMBOLS
    th, thd, ph, v, u1, u2 = sp.symbols("theta thetadot phi v u1 u2", real=True)
    phd, vd = (c1 * u1 - ph) / t1, (c2 * u2 - v) / t2
    dvtan = vd * sp.tan(ph) + v * phd / sp.cos(ph)**2            # d(v_r tan(phi))/dt
    f = sp.Matrix([thd,
                   M * g * l / J * sp.sin(th)
                   + M * l / J * (v**2 / b * sp.tan(ph) + a / b * dvtan) * sp.cos(th),
                   phd, vd])
    at = {th: R.theta_e, thd: 0, ph: R.phi_e, v: R.v_re, u1: R.phi_e / c1, u2: R.v_re / c2}
    A = sp.simplify(f.jacobian([th, thd, ph, v]).subs(at))
    B = sp.simplify(f.jacobian([u1, u2]).subs(at))
    return A, B


def _zero(e):
    return sp.simplify(sp.expand_trig(sp.simplify(e))) == 0


def _siso_zeros_and_residues(A, b):
    """Delta theta / Delta u of x' = A x + b u, theta = x[0]: its finite zeros (the generalized
    eigenvalues of the Rosenbrock pencil) and the residue at each eigenvalue of A (distinct
    eigenvalues; right and left eigenvectors), keyed by the eigenvalue rounded to 9 digits: a
    pole the input cannot reach has residue 0."""
    import scipy.linalg
    n = len(A)
    c = np.eye(n)[0]
    pencil = np.block([[A, b[:, None]], [c[None, :], np.zeros((1, 1))]])
    w = scipy.linalg.eigvals(pencil, np.diag([1.0] * n + [0.0]))
    zeros = np.sort(w[np.isfinite(w)].real)
    lam, left, right = scipy.linalg.eig(A, left=True, right=True)
    res = {round(float(lam[i].real), 9): complex((c @ right[:, i]) * (left[:, i].conj() @ b)
                                                 / (left[:, i].conj() @ right[:, i]))
           for i in range(n)}
    return zeros, res


def test_linearization_matrices(ledger):
    """(12) and the Appendix state equation, part by part, against the Jacobians of (7) with (8)
    derived here, and numerically against the kernels' AD Jacobians with tau1 != tau2."""
    verdicts(ledger, **{"paper:(12)": "typo", "paper:A.matrix": "typo"})
    assert _parts(ledger, "paper:(12)") == ["holds", "typo", "typo"]
    assert _parts(ledger, "paper:A.matrix") == ["holds", "typo", "notation"]
    A, B = _jacobians_from_eq7_and_eq8()
    tau1, tau2, c1, c2 = model.tau1, model.tau2, model.c1, model.c2
    # (12), the printed rows: the f2 row by name and J(u_e)'s motor rows hold
    Jx, Ju = R.eq12()
    a_ = sp.symbols("a1 a2 a3 a4")
    bp = sp.symbols("b1p b2p")
    named = dict(zip(a_ + bp, list(A[1, :]) + list(B[1, :])))
    assert all(_zero(e) for e in Jx[0, :].subs(named) - A[1, :])
    assert A[1, 1] == 0                                          # a2 = 0
    assert Ju[1:, :] == B[2:, :]
    # (12), the missing row: the Jacobian's first row is [0 1 0 0] / [0 0], and it carries the
    # tilt's poles +-sqrt(a1): without it det(sI - A) = s^2 (s + 1/tau1)(s + 1/tau2)
    assert (Jx.shape, Ju.shape, A.shape, B.shape) == ((3, 4), (3, 2), (4, 4), (4, 2))
    assert list(A[0, :]) == [0, 1, 0, 0] and list(B[0, :]) == [0, 0]
    s = R.s
    a1 = A[1, 0]
    assert _zero((s * sp.eye(4) - A).det() - (s**2 - a1) * (s + 1 / tau1) * (s + 1 / tau2))
    dropped = sp.Matrix(A)
    dropped[0, :] = sp.zeros(1, 4)
    assert _zero((s * sp.eye(4) - dropped).det() - s**2 * (s + 1 / tau1) * (s + 1 / tau2))
    note12 = {q.what: q.why for q in ledger["paper:(12)"].parts}
    missing = next(w for k, w in note12.items() if "missing" in k)
    assert "[0 1 0 0]" in missing and "+-3.132 1/s" in missing
    # (12), the time constants: the printed motor rows are the Jacobian's with tau1, tau2
    # swapped, differing by 1/tau1 - 1/tau2
    swap = {tau1: tau2, tau2: tau1}
    assert Jx[1:, :] != A[2:, :] and Jx[1:, :].subs(swap, simultaneous=True) == A[2:, :]
    assert _zero(Jx[1, 2] - A[2, 2] - (1 / tau1 - 1 / tau2))
    # numerically, on the generated kernels with tau1 = 0.05 s, tau2 = 0.2 s
    p = dict(nominal(), tau2=0.2)
    phi_e, v_e = 0.4, 0.3
    th_e = -math.atan(v_e**2 * math.tan(phi_e) / (p["b"] * p["g"]))
    An, Bn = plant.jacobians(np.array([th_e, 0, phi_e, v_e]),
                             np.array([phi_e / p["c1"], v_e / p["c2"]]), p)
    assert np.array_equal(An[2:, 2:], np.diag([-20.0, -5.0]))       # -1/tau1, -1/tau2
    Jx_num = np.array(Jx[1:, :].subs({tau1: p["tau1"], tau2: p["tau2"]}), dtype=float)
    assert np.abs(Jx_num - An[2:, :]).max() == 15.0                  # printed: -5, -20
    # the Appendix: rows 1, 2 of A and B's motor rows hold; A's motor rows are swapped
    Aa, Ba = R.appendix_matrix()
    a1s, a3s, a4s, b1s, b2s = sp.symbols("a1 a3 a4 b1 b2")
    sub = {a1s: A[1, 0], a3s: A[1, 2], a4s: A[1, 3], b1s: B[1, 0], b2s: B[1, 1]}
    assert all(_zero(e) for e in Aa[:2, :].subs(sub) - A[:2, :])
    assert Ba[[0, 2, 3], :] == B[[0, 2, 3], :]
    assert Aa[2:, :].subs(swap, simultaneous=True) == A[2:, :] and Aa[2:, :] != A[2:, :]
    # ... which changes Delta theta / Delta U1 (pole -1/tau2, zero moved by 1/tau1 - 1/tau2) on
    # the kernels at tau2 = 0.2 s (python-control), though not the characteristic polynomial
    fix = {tau1: p["tau1"], tau2: p["tau2"], R.theta_e: th_e, R.phi_e: phi_e, R.v_re: v_e}
    fix.update({model.BY_NAME[k]: v for k, v in p.items() if k not in ("tau1", "tau2")})
    A_pr = np.array(Aa.subs(sub).subs(fix), dtype=float)
    B_pr = np.array(Ba.subs(sub).subs(fix), dtype=float)
    np.testing.assert_allclose(A_pr[:2], An[:2], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(B_pr, Bn, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(A_pr).real),
                               np.sort(np.linalg.eigvals(An).real), rtol=1e-12)
    z_k, r_k = _siso_zeros_and_residues(An, Bn[:, 0])
    z_p, r_p = _siso_zeros_and_residues(A_pr, B_pr[:, 0])
    assert abs(r_k[-20.0]) > 1e-3 and abs(r_k[-5.0]) < 1e-12      # the kernels: pole -1/tau1
    assert abs(r_p[-5.0]) > 1e-3 and abs(r_p[-20.0]) < 1e-12      # printed: pole -1/tau2
    # zeros: z1 = v_re/a, or moved by 1/tau2 - 1/tau1 (each beside the unreachable motor mode,
    # which cancels against its pole)
    np.testing.assert_allclose(z_k, np.sort([-v_e / p["a"], -5.0]), rtol=1e-9)
    np.testing.assert_allclose(z_p, np.sort([-v_e / p["a"] - 1 / p["tau2"] + 1 / p["tau1"],
                                             -20.0]), rtol=1e-9)
    # the b_i of B are the Jacobian entries b1', b2' (14), (15); the text's scaled
    # b_i = tau_i b_i'/c_i would be off by c1/tau1 = 1.6 and c2/tau2 = 14 (nominal)
    q = nominal()
    An, Bn = plant.jacobians(np.array([th_e, 0, phi_e, v_e]),
                             np.array([phi_e / q["c1"], v_e / q["c2"]]), q)
    w2, mu = q["M"] * q["g"] * q["l"] / q["J"], q["a"] / (q["b"] * q["g"])
    b1p = mu * w2 * v_e / math.cos(phi_e)**2 * q["c1"] / q["tau1"] * math.cos(th_e)
    b2p = mu * w2 * q["c2"] / q["tau2"] * math.cos(th_e) * math.tan(phi_e)
    np.testing.assert_allclose(Bn[1], [b1p, b2p], rtol=1e-12)
    scaled = np.array([q["tau1"] / q["c1"] * b1p, q["tau2"] / q["c2"] * b2p])
    np.testing.assert_allclose(Bn[1] / scaled, [1.6, 14.0], rtol=1e-12)


def test_transfer_functions(ledger):
    verdicts(ledger, **{"paper:(16)": "holds", "paper:zeros-vanish": "holds",
                        "paper:A.transfer-function": "holds", "paper:A.z1": "holds",
                        "paper:A.z2": "holds"})
    # zeros of theta/v_m1 and theta/v_m2 from python-control at v_re = 0.3: -v/a, -2v/a
    p = nominal()
    phi_e, v_e = 0.4, 0.3
    th_e = -math.atan(v_e**2 * math.tan(phi_e) / (p["b"] * p["g"]))
    ss = plant.statespace(np.array([th_e, 0, phi_e, v_e]),
                          np.array([phi_e / p["c1"], v_e / p["c2"]]), p, outputs="theta")
    z1 = control.ss2tf(ss[0, 0]).zeros()    # besides the other motor's pole (cancelled)
    z2 = control.ss2tf(ss[0, 1]).zeros()
    assert np.min(np.abs(z1 + v_e / p["a"])) < 1e-8 and np.min(np.abs(z1 - v_e / p["a"])) > 0.1
    assert np.min(np.abs(z2 + 2 * v_e / p["a"])) < 1e-8
    assert np.min(np.abs(z2 - 2 * v_e / p["a"])) > 0.1


def test_loop_algebra(ledger):
    verdicts(ledger, **{"paper:(17)": "holds", "paper:(18)": "holds", "paper:(19)": "holds"})
    s = control.tf("s")
    Lv, L2 = 2 / (s + 1), 3 / (s - 2)
    lhs = (1 + L2) * (1 + Lv / (1 + L2))
    rhs = 1 + Lv + L2
    for w in (0.3, 1.0, 7.0):
        assert abs(lhs(1j * w) - rhs(1j * w)) < 1e-12


def test_omega0_and_b2(ledger):
    verdicts(ledger, **{"paper:omega0": "needs-assumption", "paper:b2": "wrong"})
    p = nominal()
    A, B = plant.jacobians(np.array([0, 0, math.pi / 4, 0]),
                           np.array([math.pi / 4 / p["c1"], 0]), p)
    omega0 = math.sqrt(A[1, 0])
    b2 = B[1, 1] * p["tau2"] / p["c2"]
    assert abs(omega0 - 3.1321) < 1e-4 and round(omega0) == 3
    assert abs(b2 - 0.5 / 1.2) < 1e-12 and abs(b2 / omega0**2 - 0.5 / (1.2 * 9.81)) < 1e-12
    # the verdict on omega0 depends on J: rounds to 3 for J in [60.1, 117.7) only
    for J, rounds in ((50.0, False), (75.0, True), (110.0, True), (130.0, False)):
        A, _ = plant.jacobians(np.zeros(4), np.zeros(2), dict(p, J=J))
        assert (round(math.sqrt(A[1, 0])) == 3) == rounds
    lo, hi = rocking_design.omega0_J_range()
    assert abs(lo - 60.06) < 0.01 and abs(hi - 117.72) < 0.01


def test_design_numbers(ledger):
    verdicts(ledger, **{"paper:(20)": "wrong", "paper:(21)": "holds",
                        "paper:stability-condition": "typo", "paper:k": "wrong",
                        "paper:(22)": "holds", "paper:(23)": "holds", "paper:(24)": "holds",
                        "paper:crossover": "holds"})
    s = control.tf("s")
    c2 = 0.7
    # 1 + L_2theta with (21): stable iff 0.15 k c2 > 1, not 0.015 k c2 > 1
    for kc2, stable in ((1 / 0.015 * 0.5, True), (1 / 0.15 * 0.9, False),
                        (1 / 0.15 * 1.1, True)):
        L = -0.15 * kc2 / (1 - s / 3)
        pole = control.feedback(L, 1).poles()
        assert (pole.real < 0).all() == stable
    assert 0.015 * 1 / 0.15 * 1.1 < 1               # (stable case that violates the printed rule)
    assert abs(3 / (0.15 * c2) - 28.571428) < 1e-5
    # crossover of (23)
    Lsv = (1 - s / 3) / s
    w = np.geomspace(0.1, 10, 20001)
    mag = np.abs(Lsv(1j * w))
    wc = w[np.argmin(np.abs(mag - 1))]
    assert abs(wc - 3 / math.sqrt(8)) < 1e-3 and wc < 1.5
    # (20): the model's coefficient at phi_e = pi/4
    p = nominal()
    ss = plant.statespace(np.array([0, 0, math.pi / 4, 0]),
                          np.array([math.pi / 4 / p["c1"], 0]), p, outputs="theta")
    # theta / v_r = P_2theta: remove the motor c2/(tau2 s + 1)
    G = control.ss2tf(ss[0, 1]) * (p["tau2"] * s + 1) / p["c2"]
    coef = (G(1e-4j) / 1e-4j).real
    assert abs(coef - (-0.5 / (1.2 * 9.81))) < 1e-6 and abs(coef + 0.05) > 0.007


def test_sec4_closed_loop_poles(ledger):
    verdicts(ledger, **{"paper:sec4-closed-loop": "needs-assumption"})
    poles = np.sort_complex(rocking.rocking_closed_loop(nominal()).poles())
    np.testing.assert_allclose(poles, simulations.rocking_poles(), atol=1e-9)
    assert np.min(np.abs(poles)) < 1e-9                 # the hidden mode at s = 0
    rest = poles[np.abs(poles) > 1e-9]
    assert (rest.real < -2.0).all()
    # the design depends on a fast speed motor: with tau2 = 0.4 s the loop is unstable
    slow = rocking.rocking_closed_loop(dict(nominal(), tau2=0.4)).poles()
    assert np.max(slow.real) > 0.1


def test_fig8_claims(ledger):
    verdicts(ledger, **{"paper:fig8-small": "needs-assumption", "paper:fig8-large": "holds"})
    res = rocking.simulate_rocking(np.array([0.05, 0.0999, 0.4, 1.0]), nominal(), record=False)
    assert res["stable"].tolist() == [True, True, False, False]
    assert res["peak"][0] < 0.01                         # |theta| < 0.6 deg at A = 0.05
    # the loss of stability with the generated kernels, against the ledger's CasADi run (its
    # note: the bisection to +-0.001)
    a_gen = rocking.instability_amplitude(nominal(), tol=1e-3)
    assert abs(a_gen - 0.1264) < 2e-3
    assert "stability is lost at A = 0.126 m/s (bisection, +-0.001)" in \
        ledger["paper:fig8-small"].note
    # the dependence on the choices, on the generated kernels (the ledger's sweep runs the
    # CasADi graph): a slower speed motor or a longer reference period fails at A = 0.0999,
    # the next ones of the sweep hold, and A = 0.4 falls for each
    for choice, half_period, small in (({"tau2": 0.2}, 5.0, False), ({}, 20.0, False),
                                       ({}, 10.0, True), ({"tau2": 0.1}, 5.0, True)):
        run = rocking.simulate_rocking(np.array([0.0999, 0.4]), dict(nominal(), **choice),
                                       half_period=half_period, t_end=max(30.0, 3 * half_period),
                                       record=False)
        assert run["stable"].tolist() == [small, False], (choice, half_period)
    # the note names the two failing cases as separate one-at-a-time choices
    assert "half_period=20.0 and, separately, tau2=0.2" in ledger["paper:fig8-small"].note
    assert "mean(theta) = 0" in ledger["paper:fig8-large"].note             # stated as not held
    assert "forcing mean(theta)" not in ledger["paper:fig8-large"].note


def test_fig8_constant_reference(ledger):
    """A constant speed reference on the Sec. 4 loop: the symbolic bound -b g/(6 c2 k) against a
    bisection on the generated kernels (from rest at phi_e = pi/4, 120 s, to 2e-3 m/s), and the
    steady motion below it against eq. (10) and sigma' = 0 solved here by hand (1e-6)."""
    verdicts(ledger, **{"paper:fig8-constant-reference": "needs-assumption"})
    p = nominal()
    k, c2, b, g = 31.0, p["c2"], p["b"], p["g"]
    bound = -b * g / (6 * c2 * k)
    assert abs(bound - (-0.0904147)) < 1e-6
    from derive.claims.paper import constant_reference
    assert abs(constant_reference.numbers()["bound"] - bound) < 1e-12
    # bisection on the generated kernels: up at lo, fallen at hi
    lo, hi = -0.08, -0.10
    while abs(hi - lo) > 2e-3:
        mid = 0.5 * (lo + hi)
        up = rocking.simulate_rocking(np.array([mid]), p, half_period=1e3, t_end=120.0,
                                      record=False)["stable"][0]
        lo, hi = (mid, hi) if up else (lo, mid)
    assert hi - 1e-3 <= bound <= lo + 1e-3
    # below the bound in magnitude: a steady motion with theta != 0 and v_r != r
    r = -0.05
    run = rocking.simulate_rocking(np.array([r]), p, half_period=1e3, t_end=120.0)
    theta, v_r = run["x"][-1, 0, 0], run["x"][-1, 0, 3]
    K = 3 * k * c2 / (2 * b * g)                      # r = v + K v^2 to second order
    v_small = (-1 + math.sqrt(1 + 4 * K * r)) / (2 * K)
    assert abs(v_r - v_small) < 2e-4 and abs(v_r - r) > 9e-3
    assert abs(theta - (-math.atan(v_r**2 / (b * g)))) < 1e-6 and theta < -3e-4
    # sigma' = k_v omega_cv (r - v) - k omega_c theta = 0 at the steady motion (k_v omega_cv = -2/c2)
    assert abs(-2 / c2 * (r - v_r) - k * 3 * theta) < 1e-5
    # the tilt integrator alone is not held: its input theta does not vanish
    assert abs(np.mean(run["x"][-2000:, 0, 0])) > 3e-4


def test_sec5_equations(ledger):
    verdicts(ledger, **{"paper:(25)": "needs-assumption", "paper:(26)": "wrong",
                        "paper:(27)": "holds"})
    # DC gain of theta/u3 at v = 3 from the kernels: theta/phi = -v^2/(b g) (u3 = v phi)
    p = nominal()
    v = 3.0
    ss = plant.statespace(np.array([0, 0, 0, v]), np.array([0, v / p["c2"]]), p,
                          outputs="theta")
    dc = control.dcgain(ss[0, 0]) / p["c1"] / v
    assert abs(dc - (-v / (p["b"] * p["g"]))) < 1e-12
    assert abs(dc - v / 9) > 0.5                         # printed (26): +v/9
    z = control.ss2tf(ss[0, 0]).zeros()
    assert np.min(np.abs(z + v / p["a"])) < 1e-8 and np.min(np.abs(z - v / p["a"])) > 1  # -v/a


def test_sec5_dipole(ledger):
    """The dipole of Sec. 5, part by part, on the kernels at constant speed (python-control)
    and on (27) as a transfer function."""
    verdicts(ledger, **{"paper:dipole": "typo"})
    assert _parts(ledger, "paper:dipole") == ["holds", "typo", "notation"]
    p = nominal()
    assert p["J"] == p["M"] * p["l"]**2                  # (25)'s pendulum, omega0 = sqrt(g/l)
    for v in (-1.0, 1.0):
        ss = plant.statespace(np.array([0, 0, 0, v]), np.array([0, v / p["c2"]]), p,
                              outputs="theta")
        tf = control.ss2tf(ss[0, 0])
        poles, zeros = tf.poles().real, tf.zeros().real
        # the pole: +sqrt(g/l) = 3.132 1/s, 3 as the paper rounds it
        assert abs(poles.max() - math.sqrt(p["g"] / p["l"])) < 1e-9 and round(poles.max()) == 3
        # the zero: -v/a (right half plane for v < 0), not the printed +v/a
        assert np.min(np.abs(zeros + v / p["a"])) < 1e-8
        assert np.min(np.abs(zeros - v / p["a"])) > 1
        assert (np.max(zeros) > 0) == (v < 0)
    # the zero -v_r/a reaches the pole 3 at v_r = -3 a
    assert "v_r = -1.5 m/s" in {q.what: q.why for q in ledger["paper:dipole"].parts}[
        "the zero s = v_re/a"]
    # (27): zero -3 and pole -30, both stable: no right-half-plane dipole in the controller
    k = 2.3
    g27 = -k * (1 + control.tf("s") / 3) / (1 + control.tf("s") / 30)
    np.testing.assert_allclose(g27.zeros().real, [-3.0], rtol=1e-12)
    np.testing.assert_allclose(g27.poles().real, [-30.0], rtol=1e-12)


def test_sec5_stability(ledger):
    verdicts(ledger, **{"paper:sec5-stable": "not-reproducible", "paper:sec5-negative": "holds"})
    p = nominal()
    b_g_k = p["b"] * p["g"] / 2.3
    assert abs(b_g_k - 5.1183) < 1e-4
    assert rocking.sec5_margin(0.98 * b_g_k, p) > 0 > rocking.sec5_margin(1.02 * b_g_k, p)
    (lo, hi), = simulations.sec5_speeds()
    assert abs(lo - b_g_k) < 1e-4 and 60 < hi < 100
    res = rocking.simulate_sec5(np.array([-3.0, 1.0, 3.0, 7.0, 15.0]), p)
    assert res["stable"].tolist() == [False, False, False, True, True]
    # the lower limit does not depend on tau1
    for tau1 in (0.01, 0.1):
        q = dict(p, tau1=tau1)
        assert rocking.sec5_margin(0.98 * b_g_k, q) > 0 > rocking.sec5_margin(1.02 * b_g_k, q)


def test_generated_ledger_matches(ledger):
    path = ROOT / "generated" / "claims.json"
    rows = [c for c in json.loads(path.read_text())["claims"] if c["id"].startswith("paper:")]
    assert rows == json.loads(json.dumps([c.as_json() for c in ledger.values()]))


def test_transcription_is_as_printed():
    """Spot checks that the reference module keeps the misprints."""
    f2 = R.eq9b()["f"][1]
    assert f2.has(R.c2) and not f2.has(sp.cos(R.x3))
    Jx, _ = R.eq12()
    assert Jx.shape == (3, 4) and Jx[1, 2] == -1 / model.tau2
    assert R.STABILITY_CONDITION == sp.Rational(15, 1000) * R.k * model.c2
    assert R.eq26().subs({model.v_r: 9, R.s: 0}) == 1
