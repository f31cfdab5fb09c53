"""Claims of Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle
stabilization", checked against ``derive.plant``.

Policy: each printed equation is checked against the model (``derive.plant``, derived from the
paper's own assumptions) and, for design steps, against the printed equations it is derived
from; an error carried over from an earlier equation is stated in the note, not counted again,
except where the claim is itself a number about the bicycle. Numerical and simulation claims
use the paper's nominal values and the choices of ``derive.plant.CHOICES`` (J = M l^2,
tau1 = tau2 = 0.05 s) and of ``bikegen.rocking`` (loop wiring, reference period); the note
says when a verdict changes with a choice, and how.

Simulations here step the plant with a CasADi function built from ``derive.plant`` (the graph
the kernels are printed from), not with generated/, so that the ledger does not depend on a
previous run of the code generator.
"""

import functools
import math

import numpy as np
import sympy as sp

from ..models import plant as P
from ..references import chidzonga_eitelberg as R
from . import Claim, fixed_complex

SOURCE = "Chidzonga & Eitelberg, Controlling velocity and steering for bicycle stabilization"
T = "tests/test_claims_paper.py::"

M, a, b, l, g, J, c1, c2, tau1, tau2 = P.SYMBOLS
th, thd, ph, vr = P.STATE
s = R.s


def _zero(expr):
    return sp.simplify(sp.expand_trig(sp.simplify(expr))) == 0


def _mat_zero(m):
    return all(_zero(e) for e in m)


def _paper_shorthand():
    """mu and omega0^2 of (9b) in the model's parameters."""
    return {R.mu: a / (b * g), R.omega0: sp.sqrt(M * g * l / J)}


def _equilibrium():
    """Substitutions of an operating point with constant phi_e, v_re (inputs holding them),
    theta = theta_e, theta' = 0 (eq. (10) not imposed)."""
    u1, u2 = P.equilibrium_input(R.phi_e, R.v_re)
    return {th: R.theta_e, thd: 0, ph: R.phi_e, vr: R.v_re, P.v_m1: u1, P.v_m2: u2}


def _nominal(expr):
    return expr.subs(P.nominal_values())


# -- kinematics -------------------------------------------------------------------------------

def check_kinematics():
    """(1)-(6) against the constraint-based kinematics of derive.plant; returns dict of bools."""
    out = {}
    psi_dot = P.yaw_rate_from_constraints()
    lon, lat = P.cg_velocity()
    out["(4) steer"] = _zero(R.eq4()["steer"] - psi_dot)
    tan_beta = lat / lon                        # direction of V relative to AB
    out["(4) cg"] = _zero(R.eq4()["cg"].subs(R.beta, sp.atan(tan_beta)) - psi_dot)
    speed = sp.sqrt(lon**2 + lat**2)
    beta = sp.atan2(lat, lon)
    out["(5) beta"] = _zero((R.eq5()["beta"].subs({R.v: speed, R.beta: beta}) - lat)
                            .subs(vr, sp.Symbol("w", positive=True)))
    out["(5) steer"] = _zero(R.eq5()["steer"] - lat)
    lhs, rhs = R.eq6()
    radius = speed / psi_dot                    # v = psi' r
    out["(6)"] = _zero((lhs.subs({R.v: speed, R.r: radius, R.beta: beta}) - rhs)
                       .subs({vr: sp.Symbol("w", positive=True),
                              ph: sp.Symbol("q", positive=True)}))
    # (1)-(3): V_r along the frame satisfies (2); the front contact b ahead moves along
    # psi + phi, i.e. satisfies (3), exactly when psi' = v_r tan(phi)/b
    e1 = R.eq1()
    vrx, vry = e1["V_r"]
    out["(2)"] = _zero((vrx * sp.sin(R.psi) - vry * sp.cos(R.psi)))
    vfx = vrx - b * sp.sin(R.psi) * psi_dot
    vfy = vry + b * sp.cos(R.psi) * psi_dot
    out["(3)"] = _zero(vfx * sp.sin(R.psi + ph) - vfy * sp.cos(R.psi + ph))
    # (1): V_f along psi + phi: V_f x (cos, sin)(psi + phi) = 0 with the front velocity above
    out["(1) V_f direction"] = _zero(vfx * sp.sin(R.psi + ph) - vfy * sp.cos(R.psi + ph))
    # backward motion at the speed -0.05 m/s of Fig. 8: v_r = |V_r| rebuilds the wrong vector
    back = -R.FIG8["reference"]
    Vx, Vy = back * sp.cos(R.psi), back * sp.sin(R.psi)
    mod = sp.sqrt(sp.simplify(Vx**2 + Vy**2))
    rebuilt = [e.subs(P.v_r, mod) for e in e1["V_r"]]
    out["(1) modulus loses backward motion"] = not (_zero(rebuilt[0] - Vx)
                                                   and _zero(rebuilt[1] - Vy))
    return out


# -- tilt model -------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def tilt_check():
    """(7) against the mechanics derivation: the dropped term and its size."""
    res = P.tilt_equation()
    Iyy, Izz = res["symbols"]["Iyy"], res["symbols"]["Izz"]
    yaw = vr * sp.tan(ph) / b
    expected = (M * l**2 + Iyy - Izz) / J * yaw**2 * sp.sin(th) * sp.cos(th)
    dropped_is_lean_offset = _zero(res["dropped"] - expected)
    # eq. (7) as printed equals derive.plant.paper_tilt_rhs once the derivative is expanded
    e7 = R.eq7()
    phd, vrd = res["phi_d"], res["v_r_d"]
    e7 = e7.doit().subs({R.phi_t.diff(R.t): phd, R.v_r_t.diff(R.t): vrd}).subs(
        {R.theta_t: th, R.phi_t: ph, R.v_r_t: vr})
    printed_equals_model = _zero(e7 - res["eq7"])
    # the dropped term is third order: it vanishes with its second derivatives at 0
    d = res["dropped"].subs({Iyy: 0, Izz: 0})
    small = sp.Symbol("epsilon")
    order = sp.series(d.subs({th: small * th, ph: small * ph}), small, 0, 3).removeO()
    third_order = sp.simplify(order) == 0
    # relative size at the Fig. 8 operating point (v_r = 0.4 m/s, phi = pi/4, theta = 0.1)
    pt = {th: 0.1, ph: math.pi / 4, vr: 0.4, phd: 0, vrd: 0, Iyy: 0, Izz: 0}
    nom = P.nominal_values()
    ratio = float((res["dropped"] / res["with_constraint"]).subs(nom).subs(pt))
    return {"dropped_is_lean_offset": dropped_is_lean_offset,
            "printed_equals_model": printed_equals_model, "third_order": third_order,
            "ratio_at_fig8": ratio, "dropped": res["dropped"]}


def small_angle_check():
    """The remark under (7): s_theta ~ 1 is false at small theta (s_theta ~ theta is meant)."""
    (sin_th, one), (cos_th, one2), (tan_ph, phi_) = R.SMALL_ANGLE_REMARK
    return {"s_theta~1": sp.limit(sin_th - one, th, 0) == 0,
            "s_theta~theta": sp.limit((sin_th - th) / th, th, 0) == 0,
            "c_theta~1": sp.limit(cos_th - one2, th, 0) == 0,
            "t_phi~phi": sp.limit((tan_ph - phi_) / ph, ph, 0) == 0}


# -- state model and linearization ------------------------------------------------------------

def _printed_f2(fix_cos=False):
    e = R.eq9b()
    f2 = e["f"][1]
    if fix_cos:
        f2 = f2.subs(R.c2, sp.Symbol("C2_misprint")).subs(sp.Symbol("C2_misprint"),
                                                          sp.cos(R.x3))
    phd, vrd = P.motor_rates()
    sub = {R.x1: th, R.x2: thd, R.x3: ph, R.x4: vr}
    return f2.subs({R.x3_d: phd.subs({ph: R.x3}), R.x4_d: vrd.subs({vr: R.x4})}) \
        .subs(_paper_shorthand()).subs(sub)


def check_9b():
    model = P.state_model()
    e = R.eq9b()
    sub = {R.x1: th, R.x2: thd, R.x3: ph, R.x4: vr}
    others = all(_zero(e["f"][i].subs(sub) - model[i]) for i in (0, 2, 3))
    shorthand = _zero(e["mu"] * e["omega0_squared"] - M * l * a / (b * J))
    as_printed = _zero(_printed_f2() - model[1])
    with_sec2 = _zero(_printed_f2(fix_cos=True) - model[1])
    # the alternative reading c_2 = cos(x2) is wrong too
    alt = _printed_f2().subs(R.c2, sp.cos(thd))
    alt_reading = _zero(alt - model[1])
    return {"others": others, "shorthand": shorthand, "as_printed": as_printed,
            "with_sec2_phi": with_sec2, "alt_reading": alt_reading}


def check_10():
    f2 = P.state_model()[1].subs(_equilibrium())
    printed = R.eq10()
    # f2 at a steady operating point is (omega0^2 cos(theta_e) / g) times (10)
    return _zero(f2 - M * l / J * sp.cos(R.theta_e) * printed)


@functools.lru_cache(maxsize=None)
def _model_jacobians_at_equilibrium():
    A, B = P.jacobians()
    eq = _equilibrium()
    return sp.simplify(A.subs(eq)), sp.simplify(B.subs(eq))


def check_linearization():
    A, B = _model_jacobians_at_equilibrium()
    sh = _paper_shorthand()
    eqsub = {R.x1e: R.theta_e, R.x3e: R.phi_e, R.x4e: R.v_re}
    out = {}
    out["(13)"] = _zero(R.eq13().subs(sh) - A[1, 0])
    out["a2 = 0"] = A[1, 1] == 0
    out["A.a3"] = _zero(R.appendix_a3().subs(sh).subs(eqsub) - A[1, 2])
    out["A.a4"] = _zero(R.appendix_a4().subs(sh).subs(eqsub) - A[1, 3])
    out["(14)"] = _zero(R.eq14().subs(sh).subs(eqsub) - B[1, 0])
    out["(15)"] = _zero(R.eq15().subs(sh).subs(eqsub) - B[1, 1])
    Jx, Ju = R.eq12()
    out["(12) rows"] = Jx.shape[0] == A.shape[0]
    out["(12) Jx motor rows"] = Jx[1:, :] == A[2:, :]
    swap = {tau1: tau2, tau2: tau1}
    out["(12) Jx motor rows swapped"] = Jx[1:, :].subs(swap, simultaneous=True) == A[2:, :]
    out["(12) Ju motor rows"] = Ju[1:, :] == B[2:, :]
    Aa, Ba = R.appendix_matrix()
    a1_, a3_, a4_, b1_, b2_ = sp.symbols("a1 a3 a4 b1 b2")
    sub = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1_: B[1, 0], b2_: B[1, 1]}
    out["A.matrix as printed"] = _mat_zero(Aa.subs(sub) - A) and _mat_zero(Ba.subs(sub) - B)
    swap = Aa.copy()
    swap[2, 2], swap[3, 3] = Aa[3, 3], Aa[2, 2]
    out["A.matrix tau swapped back"] = _mat_zero(swap.subs(sub) - A) and \
        _mat_zero(Ba.subs(sub) - B)
    return out


@functools.lru_cache(maxsize=None)
def check_transfer_functions():
    """(16) and the Appendix transfer function and zeros, against C (sI - A)^-1 B of the
    model at an operating point (a1, a3, a4, b1', b2' as symbols with their model values)."""
    A, B = _model_jacobians_at_equilibrium()
    a1_, a3_, a4_, b1p, b2p = sp.symbols("a1 a3 a4 b1p b2p")
    As = sp.Matrix([[0, 1, 0, 0], [a1_, 0, a3_, a4_], [0, 0, -1 / tau1, 0], [0, 0, 0, -1 / tau2]])
    Bs = sp.Matrix([[0, 0], [b1p, b2p], [c1 / tau1, 0], [0, c2 / tau2]])
    assert _mat_zero(As.subs({a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3]}) - A)
    assert _mat_zero(Bs.subs({b1p: B[1, 0], b2p: B[1, 1]}) - B)
    tf = (sp.Matrix([[1, 0, 0, 0]]) * (s * sp.eye(4) - As).inv() * Bs).applyfunc(sp.factor)
    model_vals = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1p: B[1, 0], b2p: B[1, 1]}
    b1, b2 = R.b_scaled(b1p, b2p)
    z1_model = sp.simplify((1 / tau1 + a3_ / b1).subs(model_vals))
    z2_model = sp.simplify((1 / tau2 + a4_ / b2).subs(model_vals))
    out = {"z1 model": z1_model, "z2 model": z2_model}
    p16 = R.eq16(b1, b2, a1_)
    out["(16)"] = all(_zero((p16[i] - tf[0, i]).subs(model_vals)) for i in range(2))
    # Appendix: b_i of the matrix are the Jacobian entries (the text's b_i')
    zf1, zf2 = R.appendix_zeros(b1p, b2p, a3_, a4_)
    pa = R.appendix_transfer_function(b1p, b2p, a1_, zf1[0], zf2[0])
    out["A.transfer-function"] = all(_zero(pa[i] - tf[0, i]) for i in range(2))
    pa_text_b = R.appendix_transfer_function(b1, b2, a1_, zf1[0], zf2[0])
    out["A.transfer-function with text b_i"] = all(_zero(pa_text_b[i] - tf[0, i])
                                                   for i in range(2))
    out["A.z1 formula"] = _zero((zf1[0] - (1 / tau1 + a3_ / b1)).subs(model_vals))
    out["A.z1 value"] = _zero(zf1[1] - z1_model)
    out["A.z2 formula"] = _zero((zf2[0] - (1 / tau2 + a4_ / b2)).subs(model_vals))
    out["A.z2 value"] = _zero(zf2[1] - z2_model)
    out["b1, zeros -> 0 at v_re = 0"] = (sp.simplify(b1.subs(model_vals).subs(R.v_re, 0)) == 0
                                         and z1_model.subs(R.v_re, 0) == 0
                                         and z2_model.subs(R.v_re, 0) == 0)
    out["b1 sign = sign v_re, b2 sign = sign phi_e"] = _signs(b1.subs(model_vals),
                                                              b2.subs(model_vals))
    out["tf"] = tf
    return out


def _signs(b1e, b2e):
    pts = [(0.1, 0.3, 0.5), (0.1, -0.3, 0.5), (-0.1, 0.3, -0.5), (-0.1, -0.3, -0.5)]
    nom = P.nominal_values()
    ok = True
    for th_e, ph_e, v_e in pts:
        sub = {R.theta_e: th_e, R.phi_e: ph_e, R.v_re: v_e}
        ok &= math.copysign(1, float(b1e.subs(nom).subs(sub))) == math.copysign(1, v_e)
        ok &= math.copysign(1, float(b2e.subs(nom).subs(sub))) == math.copysign(1, ph_e)
    return ok


# -- Sec. 4 design ------------------------------------------------------------------------------

def numbers(J_value=None, phi_e=sp.pi / 4):
    """omega0, b2, b2/omega0^2 at the rocking point v_re = 0, theta_e = 0 with the nominal
    values (J = J_value or the nominal choice)."""
    nom = P.nominal_values()
    if J_value is not None:
        nom[J] = sp.nsimplify(J_value)
    A, B = _model_jacobians_at_equilibrium()
    pt = {R.theta_e: 0, R.phi_e: phi_e, R.v_re: 0}
    b2 = (tau2 / c2 * B[1, 1]).subs(pt).subs(nom)
    omega0 = sp.sqrt(A[1, 0].subs(pt).subs(nom))
    return {"omega0": float(omega0), "b2": float(b2), "b2/omega0^2": float(b2 / omega0**2)}


def omega0_J_range():
    """The J (kg m^2) for which omega0 = sqrt(M g l / J) rounds to 3: (lo, hi]."""
    Mgl = 75 * 9.81 * 1.0
    return Mgl / 3.5**2, Mgl / 2.5**2


def check_sec4():
    out = {}
    nom = {**{P.BY_NAME[k]: v for k, v in R.NOMINAL.items()}}
    # (17)-(19): the loop algebra, 1 + L_v + L_2theta = (1 + L_2theta)(1 + L_sv)
    Lv, L2 = sp.symbols("L_v L_2theta")
    out["(19)"] = _zero((1 + L2) * (1 + R.eq19(Lv, L2)) - (1 + Lv + L2))
    A, B = _model_jacobians_at_equilibrium()
    tfs = check_transfer_functions()["tf"]
    a1_, a3_, a4_, b1p, b2p = sp.symbols("a1 a3 a4 b1p b2p")
    vals = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1p: B[1, 0], b2p: B[1, 1]}
    speed_channel = sp.simplify((tfs[0, 1] * (s * tau2 + 1) / c2).subs(vals)
                                .subs({R.v_re: 0, R.theta_e: 0}))
    b2 = (tau2 / c2 * B[1, 1]).subs({R.v_re: 0, R.theta_e: 0})
    a1 = A[1, 0].subs({R.v_re: 0, R.theta_e: 0})
    _, P2 = R.eq18(1, 1, b2, 1 / (s**2 - a1))
    out["(18)"] = _zero(speed_channel - P2)
    # (20): the model's P_2theta with the nominal values at phi_e = pi/4, J = M l^2
    n = numbers()
    w0 = n["omega0"]
    model20 = -n["b2/omega0^2"] * s / ((1 + s / w0) * (1 - s / w0))
    printed20 = R.eq20()
    out["(20) coefficient"] = (float(sp.limit(printed20 / s, s, 0)), -n["b2/omega0^2"])
    out["(20) max |coef| over |phi_e| <= pi/4"] = float(R.NOMINAL["a"] / (R.NOMINAL["b"]
                                                                          * R.NOMINAL["g"]))
    out["(20)"] = abs(float(sp.limit((printed20 - model20) / s, s, 0))) < 1e-3
    # (21) from (20), G_2theta and P_v = c2
    G, gsub = R.G_2theta_form()
    out["(21)"] = _zero((G.subs(gsub) * c2 * printed20 - R.eq21()))
    # stability of 1 + L_2theta with (21): pole s = 3 (1 - 0.15 k c2)
    pole = sp.solve(sp.numer(sp.together(1 + R.eq21())), s)[0]
    out["pole"] = pole
    kc = sp.Symbol("kc", positive=True)
    cond = sp.solve_univariate_inequality(pole.subs(R.k, kc / c2) < 0, kc, relational=False)
    out["stable kc2 set"] = cond
    printed_cond = sp.solve_univariate_inequality(
        (R.STABILITY_CONDITION > 1).subs(R.k, kc / c2), kc, relational=False)
    out["stability-condition as printed"] = cond == printed_cond
    out["stability-condition 0.15"] = cond == sp.Interval.open(sp.Rational(20, 3), sp.oo)
    lhs, rhs = R.K_RULE
    k_rule = sp.solve(sp.Eq(lhs, rhs).subs(c2, nom[c2]), R.k)[0]
    out["k from rule"] = float(k_rule)
    out["k"] = abs(float(k_rule) - R.K_VALUE) < 0.5
    out["(22)"] = _zero(R.eq22() - G.subs(gsub).subs(R.k, R.K_VALUE))
    Gv, vsub = R.G_v_form()
    out["(24)"] = _zero(Gv.subs(vsub) - R.eq24())
    L2_design = R.eq21().subs(R.k, rhs / (sp.Rational(15, 100) * c2))
    Lsv = sp.simplify(R.eq19(Gv.subs(vsub) * c2, L2_design))
    out["(23)"] = _zero(Lsv - R.eq23())
    Lsv31 = sp.simplify(R.eq19(Gv.subs(vsub) * c2, R.eq21().subs(R.k, 31)).subs(nom))
    out["L_sv with k = 31"] = sp.factor(Lsv31)
    # crossover of (23): |L_sv(j w)| = 1; the RHP zero at s = 3 limits it to 3/2
    w = sp.Symbol("w", positive=True)
    mag2 = sp.simplify(sp.Abs(R.eq23().subs(s, sp.I * w))**2)
    wc = sp.solve(sp.Eq(mag2, 1), w)
    out["crossover"] = [sp.nsimplify(x) for x in wc]
    zeros = sp.solve(sp.numer(sp.together(R.eq23())), s)
    out["rhp zero"] = zeros
    out["crossover holds"] = (len(wc) == 1 and wc[0] <= R.CROSSOVER
                              and sp.Rational(zeros[0], 2) == R.CROSSOVER)
    return out


# -- Sec. 5 -----------------------------------------------------------------------------------

def check_sec5():
    out = {}
    # (25) from (7) with J = M l^2 and sin ~ theta, cos ~ 1
    e7 = R.eq7()
    e25, _, _ = R.eq25()
    eps = sp.Symbol("epsilon")
    lin7 = e7.subs(J, M * l**2).subs({sp.sin(R.theta_t): R.theta_t, sp.cos(R.theta_t): 1})
    out["(25) with J = M l^2"] = _zero((lin7 - e25).doit())
    out["(25) with J free"] = _zero((e7.subs({sp.sin(R.theta_t): R.theta_t,
                                               sp.cos(R.theta_t): 1}) - e25).doit())
    del eps
    # (26): transfer function of (25) at constant v_r (u3 -> theta)
    vv = sp.Symbol("v", nonzero=True, real=True)
    model26 = (vv + a * s) / (b * l * (s**2 - g / l))
    printed26 = R.eq26().subs(vr, vv)
    nom = {P.BY_NAME[k]: v for k, v in R.NOMINAL.items()}
    dc_model = sp.simplify(model26.subs(s, 0).subs(nom))
    dc_printed = sp.simplify(printed26.subs(s, 0))
    out["(26) dc model"] = dc_model
    out["(26) dc printed"] = dc_printed
    out["(26) zero"] = sp.solve(sp.numer(sp.together(model26)), s)
    out["(26) printed zero"] = sp.solve(sp.numer(sp.together(printed26)), s)
    out["(26) same zero"] = out["(26) zero"] == out["(26) printed zero"]
    out["(26) sign"] = sp.sign(sp.simplify(dc_model / dc_printed).subs(vv, 1))
    out["(26)"] = _zero(model26.subs(nom).subs(g, 9) - printed26)   # even with g/l = 9
    # dipole: RHP pole of (26) at omega0, zero at -v_r/a (RHP when v_r < 0)
    zero = out["(26) zero"][0]
    out["dipole zero"] = zero
    out["dipole as printed"] = _zero(zero - R.DIPOLE[1].subs(R.v_re, vv))
    out["dipole sign-fixed"] = _zero(zero + R.DIPOLE[1].subs(R.v_re, vv))
    # (27) cancels the stable pole of (26) (at -3 with omega0 rounded)
    out["(27) zero"] = sp.solve(sp.numer(sp.together(R.eq27())), s)
    out["(27)"] = out["(27) zero"] == [-3] and sp.solve(
        sp.denom(sp.together(printed26)), s).count(-3) == 1
    return out


# -- simulations ----------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _rk4_function():
    from ..analyses import state
    return state.functions(P)[2]


def stepper(p=None):
    """step(x, u, dt) from the CasADi RK4 of derive.plant (rows of x and u)."""
    p = dict(P.NOMINAL if p is None else p)
    pv = np.array([p[k] for k in P.NAMES], dtype=float)
    rk4 = _rk4_function()
    maps = {}

    def step(x, u, dt):
        n = x.shape[0]
        if n not in maps:
            maps[n] = rk4.map(n)
        out = maps[n](x.T, u.T, np.repeat(pv[:, None], n, axis=1), dt)
        return np.array(out).T.reshape(x.shape)
    return step


def _params(**changes):
    p = dict(P.NOMINAL)
    p.update(changes)
    return p


def fig8_outcome(half_period=None, **changes):
    """(stable at A = 0.0999, stable at A = 0.4) of the rocking loop for a choice."""
    from bikegen import rocking
    kw = {} if half_period is None else {"half_period": half_period}
    if half_period is not None:
        kw["t_end"] = max(rocking.FIG8["t_end"], 3 * half_period)
    p = _params(**changes)
    res = rocking.simulate_rocking(np.array([0.0999, 0.4]), p, step=stepper(p), record=False,
                                   **kw)
    return bool(res["stable"][0]), bool(res["stable"][1])


#: The choices swept for the Fig. 8 claims: reference half-periods (s), tau2 (s), J (kg m^2).
FIG8_SWEEP = {"half_period": (1.0, 2.5, 5.0, 10.0, 20.0), "tau2": (0.01, 0.05, 0.1, 0.2),
              "J": (60.0, 75.0, 90.0)}


@functools.lru_cache(maxsize=None)
def fig8_sweep():
    out = {}
    for hp in FIG8_SWEEP["half_period"]:
        out[("half_period", hp)] = fig8_outcome(half_period=hp)
    for tau in FIG8_SWEEP["tau2"]:
        out[("tau2", tau)] = fig8_outcome(tau2=tau)
    for Jv in FIG8_SWEEP["J"]:
        out[("J", Jv)] = fig8_outcome(J=Jv)
    return out


@functools.lru_cache(maxsize=None)
def instability_amplitude():
    from bikegen import rocking
    p = _params()
    return rocking.instability_amplitude(p, tol=1e-3, step=stepper(p))


def _sym_jacobians():
    A, B = P.jacobians()
    f = __import__("sympy").lambdify((P.STATE, P.INPUT, P.SYMBOLS), (A, B), "numpy")

    def jac(x, u, p):
        pv = [p[k] for k in P.NAMES]
        Am, Bm = f(list(x), list(u), pv)
        return np.array(Am, dtype=float), np.array(Bm, dtype=float)
    return jac


@functools.lru_cache(maxsize=None)
def rocking_poles():
    from bikegen import rocking
    cl = rocking.rocking_closed_loop(_params(), jacobians=_sym_jacobians())
    return np.sort_complex(cl.poles())


@functools.lru_cache(maxsize=None)
def sec5_speeds(k=2.3, tau1=None):
    from bikegen import rocking
    p = _params() if tau1 is None else _params(tau1=tau1)
    return tuple(rocking.sec5_stable_speeds(p, k=k, n=60, jacobians=_sym_jacobians()))


@functools.lru_cache(maxsize=None)
def sec5_simulation():
    from bikegen import rocking
    p = _params()
    v = np.array([-3.0, 1.0, 3.0, 7.0, 15.0])
    return v, rocking.simulate_sec5(v, p, step=stepper(p))["stable"]


# -- the ledger -------------------------------------------------------------------------------

def _v(ok, bad="wrong"):
    return "holds" if ok else bad


def claims():
    C = []

    def add(id_, where, statement, verdict, correct="", sympy_="", test="", note=""):
        C.append(Claim(id=id_, source=SOURCE, where=where, statement=statement, verdict=verdict,
                       correct=correct, sympy=sympy_, test=T + test, note=note))

    kin = check_kinematics()
    add("paper:(1)", "Sec. 2.3, eq. (1)",
        "V_f = i v_f cos(psi+phi) + j v_f sin(psi+phi), V = i v cos(psi+beta) + j v sin(psi+beta),"
        " V_r = i v_r cos psi + j v_r sin psi, with v_f = |V_f|, v = |V|, v_r = |V_r|",
        ("holds" if kin["(1) V_f direction"] and not kin["(1) modulus loses backward motion"]
         else "typo" if kin["(1) V_f direction"] else "wrong"),
        r"v_r = \mathbf{V}_r \cdot (\cos\psi\,\mathbf{i} + \sin\psi\,\mathbf{j})"
        r"\ \text{(signed; likewise } v_f, v)",
        "Eq(v_r, V_rx*cos(psi) + V_ry*sin(psi))", "test_kinematics",
        "The vector forms hold (checked with the no-slip kinematics of derive.plant); but the "
        "speeds must be signed: rocking (Sec. 3-4, Fig. 8) runs at v_r = -0.05 m/s, which "
        "|V_r| >= 0 cannot express.")
    add("paper:(2)", "Sec. 2.3, eq. (2)", "x_r' sin psi - y_r' cos psi = 0",
        _v(kin["(2)"]), test="test_kinematics",
        note="Satisfied by rear-contact motion along the frame (symbolic).")
    add("paper:(3)", "Sec. 2.3, eq. (3)", "x_f' sin(psi+phi) - y_f' cos(psi+phi) = 0",
        _v(kin["(3)"]), test="test_kinematics",
        note="Satisfied by the front contact b ahead when psi' = v_r tan(phi)/b (symbolic).")
    add("paper:(4)", "Sec. 2.3, eq. (4)", "psi' = (v_r/b) tan phi, psi' = (v_r/a) tan beta",
        _v(kin["(4) steer"] and kin["(4) cg"]), test="test_kinematics",
        note="psi' solved from constraints (2), (3) by SymPy; beta from the CG velocity "
             "(v_r, a psi') in the frame.")
    add("paper:(5)", "Sec. 2.4, eq. (5)", "v_perp = v sin beta or v_perp = (a/b) v_r tan phi",
        _v(kin["(5) beta"] and kin["(5) steer"]), test="test_kinematics",
        note="Lateral CG velocity a psi' (symbolic).")
    add("paper:(6)", "Sec. 2.4, eq. (6)", "M v^2 / r cos beta = M v_r^2 / b tan phi",
        _v(kin["(6)"]), test="test_kinematics",
        note="With v = psi' r (r the CG's radius of curvature) and v cos beta = v_r (symbolic).")

    tc = tilt_check()
    ok7 = tc["printed_equals_model"] and tc["dropped_is_lean_offset"] and tc["third_order"]
    add("paper:(7)", "Sec. 2.4, eq. (7)",
        "theta'' = (M g l / J) s_theta + (M l / J) (v_r^2/b t_phi + (a/b) d(v_r t_phi)/dt) c_theta",
        "needs-assumption" if ok7 else "wrong",
        r"J\ddot\theta = Mgl s_\theta + Ml\Big(\frac{v_r^2}{b}t_\varphi + \frac{a}{b}"
        r"\frac{d(v_r t_\varphi)}{dt}\Big)c_\theta + (Ml^2 + I_{yy} - I_{zz})\frac{v_r^2"
        r"t_\varphi^2}{b^2}s_\theta c_\theta,\ J = I_{xx} + Ml^2",
        "J*theta_dd = M*g*l*sin(theta) + M*l*(v_r**2*tan(phi)/b + a/b*d_u3)*cos(theta)"
        " + (M*l**2 + Iyy - Izz)*(v_r*tan(phi)/b)**2*sin(theta)*cos(theta)",
        "test_tilt_model",
        "Derived with sympy.physics.mechanics (angular momentum about the ground line, "
        "derive.plant.tilt_equation): (7) is the exact equation without the centrifugal moment "
        "(M l^2 + Iyy - Izz) psi'^2 s c / J of the lean offset l sin(theta) of the CG, a "
        "third-order term in the small angles of assumption (i) (" +
        f"{100 * abs(tc['ratio_at_fig8']):.2f} % of theta'' at theta = 0.1, phi = pi/4, "
        "v_r = 0.4 m/s). J multiplies consistently, but must be the moment of inertia about the "
        "ground (tilt) line, J = Ixx + M l^2 (not about the CG, and not 'about the z-axis' as "
        "Sec. 2.2 says); the point-mass pendulum of Fig. 3 has J = M l^2. Signs: theta > 0 "
        "leans right, phi > 0 steers left, so that phi and theta have opposite signs in a "
        "steady turn as stated under (10). The kernels implement (7) as printed.")
    sa = small_angle_check()
    add("paper:small-angle", "Sec. 2.4, under eq. (7)",
        "For nearly rectilinear motion s_theta ~ 1, c_theta ~ 1 and t_phi ~ phi",
        "typo" if (not sa["s_theta~1"] and sa["s_theta~theta"] and sa["c_theta~1"]
                   and sa["t_phi~phi"]) else "wrong",
        r"s_\theta \approx \theta,\ c_\theta \approx 1,\ t_\varphi \approx \varphi",
        "sin(theta) ~ theta", "test_tilt_model",
        "sin(theta) -> 0, not 1, as theta -> 0; the approximations of (25) use s_theta ~ theta.")

    add("paper:(8)", "Sec. 3.1, eq. (8)",
        "P_phi: phi = c1 v_m1 / (s tau1 + 1), P_v: v_r = c2 v_m2 / (s tau2 + 1)",
        _v(_zero(R.eq8()[0] - c1 / (s * tau1 + 1)) and _zero(R.eq8()[1] - c2 / (s * tau2 + 1))),
        test="test_state_model",
        note="First-order motor models; the kernels use tau1 phi' = c1 v_m1 - phi, "
             "tau2 v_r' = c2 v_m2 - v_r. tau1, tau2 are not given: 0.05 s chosen.")
    add("paper:(9a)", "Sec. 3.1, eq. (9a)", "x = (theta, theta', phi, v_r)^T, u = (v_m1, v_m2)^T",
        "holds", test="test_state_model", note="Definition; the kernels use this order.")
    c9 = check_9b()
    v9 = ("holds" if c9["as_printed"] and c9["others"] and c9["shorthand"] else
          "typo" if c9["with_sec2_phi"] and c9["others"] and c9["shorthand"] else "wrong")
    add("paper:(9b)", "Sec. 3.1, eq. (9b)",
        "x2' = omega0^2 s_x1 + mu omega0^2 {x4^2/a t_x3 + x4/c_2^2 (x3') + t_x3 (x4')} c_x1, "
        "mu = a/bg, omega0^2 = Mgl/J",
        v9,
        r"\dot x_2 = \omega_0^2 s_{x_1} + \mu\omega_0^2\Big\{\frac{x_4^2}{a}t_{x_3} + "
        r"\frac{x_4}{c_{x_3}^2}\dot x_3 + t_{x_3}\dot x_4\Big\}c_{x_1}",
        "x2_d = omega0**2*sin(x1) + mu*omega0**2*(x4**2/a*tan(x3) + x4/cos(x3)**2*x3_d"
        " + tan(x3)*x4_d)*cos(x1)", "test_state_model",
        "d(v_r tan phi)/dt = v_r' tan phi + v_r phi' / cos^2 phi: the printed c_2^2 (the motor "
        "gain, or cos^2 x2) must be c_{x3}^2 = cos^2 phi; with that, (9b) equals (7) with (8) "
        "exactly (symbolic). x1', x3', x4' and mu omega0^2 = M l a / (b J) hold.")
    add("paper:(10)", "Sec. 3.1, eq. (10)", "g tan theta_e + v_re^2 tan phi_e / b = 0",
        _v(check_10()), test="test_state_model",
        note="f2 = 0 at a steady point equals (M l cos theta_e / J) times (10) (symbolic).")
    lin = check_linearization()
    add("paper:rocking-equilibrium", "Sec. 3.1, under eq. (10)",
        "The point (0, phi_e, 0) [theta = 0, v_re = 0, any phi_e] is a possible solution but it "
        "is an unstable equilibrium",
        _v(_zero(R.eq10().subs({R.theta_e: 0, R.v_re: 0})) and numbers()["omega0"] > 0),
        test="test_linearization",
        note="(10) holds with theta_e = v_re = 0 for every phi_e; the linearization has "
             "a1 = omega0^2 > 0, a pole at +omega0 = +3.13 1/s.")
    add("paper:(11)", "Sec. 3.2, eq. (11)",
        "Delta x' = J(x_e) Delta x + J(u_e) Delta u, Delta y = [1 0 0 0] Delta x", "holds",
        test="test_linearization", note="Jacobian linearization with the tilt as output.")
    v12 = ("holds" if lin["(12) rows"] and lin["(12) Jx motor rows"] and lin["(12) Ju motor rows"]
           else "typo" if lin["(12) Jx motor rows swapped"] and lin["(12) Ju motor rows"]
           else "wrong")
    add("paper:(12)", "Sec. 3.2, eq. (12)",
        "J(x_e) = [[df2/dx1 df2/dx2 df2/dx3 df2/dx4], [0 0 -1/tau2 0], [0 0 0 -1/tau1]], "
        "J(u_e) = [[df2/dv_m1 df2/dv_m2], [c1/tau1 0], [0 c2/tau2]]", v12,
        r"J(x_e) = \begin{bmatrix}0&1&0&0\\a_1&0&a_3&a_4\\0&0&-1/\tau_1&0\\0&0&0&-1/\tau_2"
        r"\end{bmatrix},\ J(u_e) = \begin{bmatrix}0&0\\b_1'&b_2'\\c_1/\tau_1&0\\0&c_2/\tau_2"
        r"\end{bmatrix}",
        "Matrix([[0,1,0,0],[a1,0,a3,a4],[0,0,-1/tau1,0],[0,0,0,-1/tau2]])",
        "test_linearization",
        "The row of x1' = x2 is missing from both matrices, and the time constants of the "
        "motor rows of J(x_e) are swapped (phi = x3 has -1/tau1, v_r = x4 has -1/tau2, as J(u_e) "
        "and the Appendix transfer function have them). a2 = df2/dx2 = 0.")
    add("paper:(13)", "Sec. 3.2, eq. (13)",
        "a1 = omega0^2 (c_theta_e - mu v_re^2 / a t_phi_e s_theta_e)", _v(lin["(13)"]),
        test="test_linearization", note="df2/dx1 of the model at the operating point "
                                        "(symbolic; eq. (10) not needed).")
    add("paper:(14)", "Sec. 3.2, eq. (14)", "b1' = mu omega0^2 x4e / c_x3e^2 c1/tau1 c_x1e",
        _v(lin["(14)"]), test="test_linearization",
        note="c_x3e^2 = cos^2 phi_e in the denominator is the sec^2 of d tan/d phi: right.")
    add("paper:(15)", "Sec. 3.2, eq. (15)", "b2' = mu omega0^2 c2/tau2 c_x1e t_x3e",
        _v(lin["(15)"]), test="test_linearization")
    tfc = check_transfer_functions()
    add("paper:(16)", "Sec. 3.2, eq. (16)",
        "Delta theta = b1 (s + v_re/a)/(s^2 - a1) c1/(s tau1 + 1) Delta U1 + b2 (s + 2 v_re/a)/"
        "(s^2 - a1) c2/(s tau2 + 1) Delta U2, with b2 = tau2 b2'/c2, b1 = tau1 b1'/c1",
        _v(tfc["(16)"]), test="test_transfer_functions",
        note="Equals C (sI - A)^-1 B of the model's linearization (symbolic).")
    add("paper:zeros-vanish", "Sec. 3.2, under eq. (16)",
        "Both its zeros and gain b1 approach zero as v_re -> 0; b1 and b2 are positive or "
        "negative depending on the signs of v_re or phi_e",
        _v(tfc["b1, zeros -> 0 at v_re = 0"] and tfc["b1 sign = sign v_re, b2 sign = sign phi_e"]),
        test="test_transfer_functions",
        note="b1 = mu omega0^2 v_re c_theta / c_phi^2, b2 = mu omega0^2 c_theta t_phi; zeros "
             "v_re/a, 2 v_re/a.")
    add("paper:A.a3", "Appendix, a3",
        "a3 = mu omega0^2 (x4e^2/a - x4e/tau1) cos x1e sec^2 x3e", _v(lin["A.a3"]),
        test="test_linearization")
    add("paper:A.a4", "Appendix, a4",
        "a4 = mu omega0^2 (2 x4e/a - 1/tau2) tan x3e cos x1e", _v(lin["A.a4"]),
        test="test_linearization")
    vA = ("holds" if lin["A.matrix as printed"] else
          "typo" if lin["A.matrix tau swapped back"] else "wrong")
    add("paper:A.matrix", "Appendix, state equation",
        "A = [[0 1 0 0], [a1 0 a3 a4], [0 0 -1/tau2 0], [0 0 0 -1/tau1]], "
        "B = [[0 0], [b1 b2], [c1/tau1 0], [0 c2/tau2]]", vA,
        r"A = \begin{bmatrix}0&1&0&0\\a_1&0&a_3&a_4\\0&0&-1/\tau_1&0\\0&0&0&-1/\tau_2"
        r"\end{bmatrix}",
        "Matrix([[0,1,0,0],[a1,0,a3,a4],[0,0,-1/tau1,0],[0,0,0,-1/tau2]])",
        "test_linearization",
        "The time constants of rows 3 and 4 are swapped, as in (12). In B, b1 and b2 stand for "
        "the Jacobian entries b1', b2' of (14), (15) (not the scaled b_i of the text); the "
        "Appendix's transfer function and zeros use them so.")
    add("paper:A.transfer-function", "Appendix, Delta theta(s)",
        "Delta theta = b1 (s + z1)/(s^2 - a1) 1/(s + 1/tau1) Delta U1 + b2 (s + z2)/(s^2 - a1) "
        "1/(s + 1/tau2) Delta U2",
        _v(tfc["A.transfer-function"]), test="test_transfer_functions",
        note="Equals C (sI - A)^-1 B with the correct A (not the printed one) and b_i the "
             "matrix entries b_i' (with the text's b_i a factor c_i/tau_i would be missing: "
             f"{'holds' if tfc['A.transfer-function with text b_i'] else 'fails'}).")
    add("paper:A.z1", "Appendix, z1", "z1 = 1/tau1 + c1 a3 / (tau1 b1) = v_re / a",
        _v(tfc["A.z1 formula"] and tfc["A.z1 value"]), test="test_transfer_functions",
        note="With b1 the matrix entry b1' (Appendix notation); z1 = v_re/a (symbolic).")
    add("paper:A.z2", "Appendix, z2", "z2 = 1/tau2 + c2 a4 / (tau2 b2) = 2 v_re / a",
        _v(tfc["A.z2 formula"] and tfc["A.z2 value"]), test="test_transfer_functions",
        note="With b2 the matrix entry b2'; z2 = 2 v_re/a (symbolic).")

    s4 = check_sec4()
    add("paper:(17)", "Sec. 4.1, eq. (17)", "L_v(s) = G_v P_v", "holds",
        test="test_loop_algebra", note="Definition of the inner (speed) loop.")
    add("paper:(18)", "Sec. 4.1, eq. (18)", "L_2theta(s) = G_2theta P_v P_2theta, "
        "P_2theta = s b2 P_theta", _v(s4["(18)"]), test="test_loop_algebra",
        note="At v_re = 0 the speed channel of (16) is b2 s/(s^2 - a1): P_2theta = s b2 P_theta "
             "with P_theta = 1/(s^2 - a1) (Fig. 5 is not available; this P_theta is implied).")
    add("paper:(19)", "Sec. 4.1, eq. (19)", "L_sv(s) = L_v(s) / (1 + L_2theta(s))",
        _v(s4["(19)"]), test="test_loop_algebra",
        note="1 + L_v + L_2theta = (1 + L_2theta)(1 + L_sv): the conditional loop of the speed "
             "loop with the tilt loop closed, both fed to the speed motor (wiring chosen).")
    n0 = numbers()
    Jlo, Jhi = omega0_J_range()
    add("paper:omega0", "Sec. 4.2", "Hence omega0 ~ 3",
        "needs-assumption" if round(n0["omega0"]) == 3 else "wrong",
        r"\omega_0 = \sqrt{Mgl/J} = 3.13\ \text{rad/s for } J = Ml^2",
        "sqrt(M*g*l/J)", "test_omega0_and_b2",
        f"J is not given: omega0 = {n0['omega0']:.4f} with J = M l^2 = 75 kg m^2 (the point "
        f"mass of Fig. 3, as eq. (25) assumes); omega0 rounds to 3 for {Jlo:.1f} <= J < "
        f"{Jhi:.1f} kg m^2 only.")
    add("paper:b2", "Sec. 4.2", "b2 = +-0.05",
        "wrong" if abs(abs(n0["b2"]) - 0.05) > 0.01 else "holds",
        r"b_2 = \mu\omega_0^2 t_{\varphi_e} = \frac{aMl}{bJ}t_{\varphi_e} = \pm 0.417",
        "a*M*l/(b*J)*tan(phi_e)", "test_omega0_and_b2",
        f"At v_re = 0, phi_e = +-pi/4 (Fig. 8), J = M l^2: b2 = {n0['b2']:.4f}; 0.05 is near "
        f"b2/omega0^2 = a tan(phi_e)/(b g) = {n0['b2/omega0^2']:.4f} (independent of J), the "
        "coefficient (20) uses. b2 = 0.05 at phi_e = pi/4 would need J = 625 kg m^2 and then "
        "omega0 = 1.08, not 3.")
    c20, m20 = s4["(20) coefficient"]
    add("paper:(20)", "Sec. 4.2, eq. (20)", "P_2theta(s) = -0.05 s / ((1 + s/3)(1 - s/3))",
        _v(s4["(20)"]),
        r"P_{2\theta}(s) = -\frac{a t_{\varphi_e}}{bg}\,\frac{s}{(1+s/\omega_0)(1-s/\omega_0)}"
        r" = \frac{-0.0425\,s}{(1+s/3.13)(1-s/3.13)}",
        "-a*tan(phi_e)/(b*g)*s/((1 + s/omega0)*(1 - s/omega0))", "test_design_numbers",
        f"Model at phi_e = pi/4: coefficient {m20:.4f} (printed {c20}); |coefficient| = "
        f"a |tan phi_e|/(b g) <= {s4['(20) max |coef| over |phi_e| <= pi/4']:.4f} for every "
        "phi_e within the steering limits +-pi/4 and every J, so 0.05 is out of reach; the "
        "poles +-omega0 are +-3.13 with J = M l^2.")
    add("paper:(21)", "Sec. 4.2, eq. (21)", "L_2theta(s) = -0.15 k c2 / (1 - s/3)",
        _v(s4["(21)"]), test="test_design_numbers",
        note="Follows exactly from (20) with G_2theta = k (1 + 3/s), P_v = c2 (the zero at "
             "-omega_c = -3 cancels the pole (1 + s/3), the integrator the zero s = 0). "
             "Inherits the coefficient of (20): with the model it is -3 (0.0425) k c2 = "
             "-0.127 k c2 and the cancellation is inexact (omega0 = 3.13). The cancellation of "
             "the integrator by the plant's zero at s = 0 leaves a closed-loop eigenvalue at "
             "s = 0 (see paper:sec4-closed-loop).")
    add("paper:stability-condition", "Sec. 4.2",
        "L_2theta is closed loop stable provided 0.015 k c2 > 1",
        "holds" if s4["stability-condition as printed"] else
        "typo" if s4["stability-condition 0.15"] else "wrong",
        r"0.15\,k c_2 > 1", "0.15*k*c2 > 1", "test_design_numbers",
        f"1 + L_2theta = 0 with (21) has the single root s = {s4['pole']}, negative iff "
        "0.15 k c2 > 1 (the following sentence uses 0.15 k c2). With the model's coefficient "
        "it is 0.127 k c2 > 1.")
    add("paper:k", "Sec. 4.2", "If 0.15 k c2 = 3 then k = 31",
        _v(s4["k"]), r"k = 3/(0.15 c_2) = 28.6", "3/(0.15*c2)", "test_design_numbers",
        f"With c2 = 0.7: k = {s4['k from rule']:.4f}, not 31 (8.5 % off). The simulations use "
        "the printed controller k = 31; the Fig. 8 threshold moves by < 1 % with k = 28.6.")
    add("paper:(22)", "Sec. 4.2, eq. (22)", "G_2theta(s) = 31 (1 + 3/s)", _v(s4["(22)"]),
        test="test_design_numbers",
        note="k (1 + omega_c/s) with the printed k = 31, omega_c = 3; the printed design rule "
             "would give 28.6 (see paper:k).")
    add("paper:(23)", "Sec. 4.3, eq. (23)", "L_sv = (1 - s/3)/s", _v(s4["(23)"]),
        test="test_design_numbers",
        note="Exact from (19), (21), (24) and P_v = c2 with 0.15 k c2 = 3 (the closed tilt loop "
             "pole at -6 cancelled by omega_cv = 6). With k = 31 it is only approximate: "
             f"{s4['L_sv with k = 31']}.")
    add("paper:(24)", "Sec. 4.3, eq. (24)", "G_v(s) = -(3 c2)^-1 (1 + 6/s)", _v(s4["(24)"]),
        test="test_design_numbers", note="k_v (1 + omega_cv/s) with k_v = -1/(3 c2), "
                                         "omega_cv = 6.")
    add("paper:crossover", "Sec. 4.3",
        "Overall system gain crossover frequency is limited to 1.5 rad/s",
        _v(s4["crossover holds"]), test="test_design_numbers",
        note=f"L_sv of (23) crosses |L| = 1 at w = {s4['crossover'][0]} = "
             f"{float(s4['crossover'][0]):.4f} rad/s, within the limit z/2 = 1.5 rad/s set by "
             f"its right-half-plane zero z = {s4['rhp zero'][0]} (the usual rule for a RHP zero).")
    poles = rocking_poles()
    io_stable = bool(np.all(np.delete(poles.real, np.argmin(np.abs(poles))) < 0))
    hidden_zero = bool(np.min(np.abs(poles)) < 1e-8)
    add("paper:sec4-closed-loop", "Sec. 4.2-4.3",
        "With G_2theta (22) and G_v (24) the tilt and speed loops are closed-loop stable at "
        "v_re = 0",
        "needs-assumption" if io_stable and hidden_zero else _v(io_stable),
        r"\text{input-output stable; one closed-loop eigenvalue at } s = 0",
        test="test_sec4_closed_loop_poles",
        note="Closed-loop poles on the model's linearization at v_re = 0, phi_e = pi/4 "
             "(python-control, tau2 = 0.05 s): " +
             ", ".join(fixed_complex(z) for z in poles) +
             ". Stable in the input-output sense the paper uses; internally one eigenvalue is "
             "exactly 0: the integrator of G_2theta cancels the zero of P_2theta at s = 0, so "
             "theta' - b2 v_r - a1 int(theta) is conserved by the linear loop.")
    a_star = instability_amplitude()
    sweep = fig8_sweep()
    small_all = {key: v[0] for key, v in sweep.items()}
    large_all = {key: v[1] for key, v in sweep.items()}
    nominal_small = small_all[("half_period", 5.0)]
    nominal_large = large_all[("half_period", 5.0)]
    fails_small = sorted(f"{k}={v}" for (k, v), ok in small_all.items() if not ok)
    add("paper:fig8-small", "Sec. 4.3, Fig. 8",
        "Tilt can be stabilized when v_re = 0 and |Delta v_r| < 0.1",
        ("needs-assumption" if nominal_small and fails_small else
         "holds" if nominal_small else "not-reproducible"),
        rf"|\Delta v_r| < {a_star:.3f}\ \text{{m/s (nominal choices)}}", f"A < {a_star:.3f}",
        test="test_fig8_claims",
        note=f"Nonlinear simulation (RK4, dt = 5 ms, 30 s, phi_e = pi/4, reference +-A "
             f"switched every 5 s, k = 31): stability is lost at A = {a_star:.3f} m/s "
             "(bisection, +-0.001), so A < 0.1 is stable with the nominal choices. It fails at "
             f"A = 0.0999 for {', '.join(fails_small) or 'none'} of the swept choices "
             f"{FIG8_SWEEP} (the threshold falls with the reference period and the speed-motor "
             "lag): it holds for half-periods up to 10 s and tau2 up to 0.1 s.")
    add("paper:fig8-large", "Sec. 4.3, Fig. 8",
        "The controllers developed for the incremental model fail when |Delta v_r| >= 0.4 as "
        "stability is lost",
        ("holds" if not nominal_large and not any(large_all.values()) else
         "needs-assumption" if not nominal_large else "not-reproducible"),
        test="test_fig8_claims",
        note=f"Falls at A = 0.4 for every swept choice {FIG8_SWEEP}; the loss of stability "
             f"happens already at A = {a_star:.3f} m/s with the nominal choices (between the "
             "paper's 0.1 and 0.4). Mechanism: with the tilt integrator forcing mean(theta) = 0, "
             "the term v_r^2 t_phi / b of (7) needs v_r' = -v_r^2/a on average, which runs away "
             "for v_r < 0 (the zero 2 v_r/a of (16) moves into the right half plane).")

    s5 = check_sec5()
    add("paper:(25)", "Sec. 5, eq. (25)",
        "theta'' = (g/l) theta + u(t)/(b l), u(t) = v_r u3 + a du3/dt, u3 = v_r t_phi",
        "needs-assumption" if s5["(25) with J = M l^2"] and not s5["(25) with J free"]
        else _v(s5["(25) with J free"]),
        r"\ddot\theta = \frac{Mgl}{J}\theta + \frac{Ml}{bJ}u(t)", "M*g*l/J*theta + M*l/(b*J)*u",
        "test_sec5_equations",
        "Eq. (7) with s_theta ~ theta, c_theta ~ 1 only when J = M l^2 (the point-mass "
        "pendulum); for another J the coefficients are M g l/J and M l/(b J) (symbolic).")
    add("paper:(26)", "Sec. 5, eq. (26)",
        "theta(s)/u3(s) = (v_r/9) (1 + s a/v_r) / ((1 + s/3)(1 - s/3))", _v(s5["(26)"]),
        r"\frac{\theta}{u_3} = -\frac{v_r}{bg}\,\frac{1 + sa/v_r}{(1+s/\omega_0)(1-s/\omega_0)}",
        "-(v_r/(b*g))*(1 + s*a/v_r)/((1 + s/omega0)*(1 - s/omega0))",
        "test_sec5_equations",
        f"From (25) at constant v_r: (v_r + a s)/(b l (s^2 - g/l)), DC gain "
        f"{s5['(26) dc model']} (nominal values) against the printed {s5['(26) dc printed']}: "
        "the sign is reversed and the factor 1/(b l) = 1/1.2 is missing (g/l = 9 does not fix "
        "it). The zero -v_r/a is right.")
    add("paper:(27)", "Sec. 5, eq. (27)", "G_phi(s) = -k (1 + s/3)/(1 + s/30)", _v(s5["(27)"]),
        test="test_sec5_equations",
        note="A lead controller whose zero at -3 cancels the stable pole (1 + s/3) of (26); its "
             "sign restores the tilt with u3 = G_phi theta (lean right -> steer right) on the "
             "model's (26).")
    add("paper:dipole", "Sec. 5",
        "From Eq. (27) the pole-zero dipole is at s = 3 and s = v_re/a",
        "holds" if s5["dipole as printed"] else "typo" if s5["dipole sign-fixed"] else "wrong",
        r"s = 3\ \text{and}\ s = -v_{re}/a\ \text{(from eq. (26))}", "-v_re/a",
        "test_sec5_equations",
        f"The zero of (26) is s = {s5['dipole zero']}; it is in the right half plane, next to "
        "the pole s = 3, when v_r < 0, which is the paper's argument; the dipole is the "
        "plant's (26), not the controller's (27).")
    spd = sec5_speeds()
    v_sim, st_sim = sec5_simulation()
    stable_all_positive = len(spd) == 1 and spd[0][0] < 0.01 and spd[0][1] > 100
    add("paper:sec5-stable", "Sec. 5, Fig. 10",
        "The controller gain is set at 2.3 ... The system is stable for v_r > 0",
        "holds" if stable_all_positive else "not-reproducible",
        rf"\text{{stable for }} b g / k = {spd[0][0]:.3f} < v_r < {spd[0][1]:.1f}\ \text{{m/s}}"
        if len(spd) == 1 else "", "v_r > b*g/k", test="test_sec5_stability",
        note="Linearized loop u3 = G_phi theta (27), k = 2.3, phi = atan(u3/v_r), tau1 = 0.05 s "
             "(python-control poles, edges by bisection): stable for " +
             " and ".join(f"{lo:.3f} < v_r < {hi:.1f} m/s" for lo, hi in spd) +
             "; the constant term of the characteristic polynomial is k v_r - b g, so stability "
             "needs v_r > b g / k = 5.118 m/s for every tau1 (tau1 only sets the upper end). "
             "Nonlinear simulations (theta0 = 0.05 rad, 20 s) at v_r = " +
             ", ".join(f"{v:g}: {'stable' if ok else 'falls'}" for v, ok in zip(v_sim, st_sim)) +
             ". With the printed (26) instead the limit would be 9/k = 3.9 m/s; with the "
             "mapping through u(t) of (25) no speed is stable at k = 2.3. The paper itself notes "
             "'Performance degrades at very low speeds and low gains'.")
    neg = all(hi <= 0 or lo > 0 for lo, hi in spd) and not any(
        ok for v, ok in zip(v_sim, st_sim) if v < 0)
    add("paper:sec5-negative", "Sec. 5 and Sec. 7",
        "[the nonlinear scheme] overcomes this problem but only partly for positive Delta v_r; "
        "the model only admits positive Delta v_re otherwise it is unstable",
        _v(neg, "not-reproducible"), test="test_sec5_stability",
        note="No negative speed is stable, linearized or simulated (for -1.5 < v_r < 0 m/s no "
             "stable controller can stabilize (26): the RHP zero -v_r/a lies left of the RHP "
             "pole 3).")
    return C
