"""Sec. 3 and the Appendix of Chidzonga & Eitelberg, "Controlling velocity and steering for
bicycle stabilization" (printed forms: derive.references.chidzonga_eitelberg): the motor models
(8), the state model (9a)-(10), the linearization (11)-(15) with the Appendix's a3, a4 and
matrices, the transfer functions (16) and the Appendix's zeros; against derive.models.plant's state
model and its Jacobians at an operating point. Also the model's numbers at the rocking point
(v_re = 0) that Sec. 3.1 and Sec. 4 use."""

import functools
import math

import sympy as sp

from ...references import chidzonga_eitelberg as R
from .common import (P, J, M, a, b, c1, c2, l, ph, s, tau1, tau2, th, thd, vr, all_zero,
                     equilibrium, is_zero, jacobians_at_equilibrium, paper_shorthand)
from .. import Part
from .ledger import adder, holds_if


def _printed_f2(fix_cos=False):
    e = R.eq9b()
    f2 = e["f"][1]
    if fix_cos:
        f2 = f2.subs(R.c2, sp.Symbol("C2_misprint")).subs(sp.Symbol("C2_misprint"),
                                                          sp.cos(R.x3))
    phd, vrd = P.motor_rates()
    sub = {R.x1: th, R.x2: thd, R.x3: ph, R.x4: vr}
    return f2.subs({R.x3_d: phd.subs({ph: R.x3}), R.x4_d: vrd.subs({vr: R.x4})}) \
        .subs(paper_shorthand()).subs(sub)


def check_9b():
    model = P.state_model()
    e = R.eq9b()
    sub = {R.x1: th, R.x2: thd, R.x3: ph, R.x4: vr}
    others = all(is_zero(e["f"][i].subs(sub) - model[i]) for i in (0, 2, 3))
    shorthand = is_zero(e["mu"] * e["omega0_squared"] - M * l * a / (b * J))
    as_printed = is_zero(_printed_f2() - model[1])
    with_sec2 = is_zero(_printed_f2(fix_cos=True) - model[1])
    # the alternative reading c_2 = cos(x2) is wrong too
    alt = _printed_f2().subs(R.c2, sp.cos(thd))
    alt_reading = is_zero(alt - model[1])
    return {"others": others, "shorthand": shorthand, "as_printed": as_printed,
            "with_sec2_phi": with_sec2, "alt_reading": alt_reading}


def check_10():
    f2 = P.state_model()[1].subs(equilibrium())
    printed = R.eq10()
    # f2 at a steady operating point is (omega0^2 cos(theta_e) / g) times (10)
    return is_zero(f2 - M * l / J * sp.cos(R.theta_e) * printed)


def check_linearization():
    A, B = jacobians_at_equilibrium()
    sh = paper_shorthand()
    eqsub = {R.x1e: R.theta_e, R.x3e: R.phi_e, R.x4e: R.v_re}
    out = {}
    out["(13)"] = is_zero(R.eq13().subs(sh) - A[1, 0])
    out["a2 = 0"] = A[1, 1] == 0
    out["A.a3"] = is_zero(R.appendix_a3().subs(sh).subs(eqsub) - A[1, 2])
    out["A.a4"] = is_zero(R.appendix_a4().subs(sh).subs(eqsub) - A[1, 3])
    out["(14)"] = is_zero(R.eq14().subs(sh).subs(eqsub) - B[1, 0])
    out["(15)"] = is_zero(R.eq15().subs(sh).subs(eqsub) - B[1, 1])
    Jx, Ju = R.eq12()
    out["(12) rows"] = Jx.shape[0] == A.shape[0]
    # the one row (12) leaves out is the first, x1' = x2, in both matrices; the printed f2 row
    # is the Jacobian's second (df2/dx_i, df2/dv_mi by name, a2 = 0)
    a_, bp_ = sp.symbols("a1 a2 a3 a4"), sp.symbols("b1p b2p")
    f2_row = dict(zip(a_ + bp_, list(A[1, :]) + list(B[1, :])))
    out["(12) f2 rows"] = (all_zero(Jx[0, :].subs(f2_row) - A[1, :])
                           and all_zero(Ju[0, :].subs(f2_row) - B[1, :]))
    out["(12) missing row is x1' = x2"] = (Jx.shape == (3, 4) and Ju.shape == (3, 2)
                                           and list(A[0, :]) == [0, 1, 0, 0]
                                           and list(B[0, :]) == [0, 0])
    # without that row (a zero row in its place) the tilt's poles +-sqrt(a1) are gone
    # (a_i as symbols: the model's f2 row is [a1, 0, a3, a4])
    a1_, a3_, a4_ = a_[0], a_[2], a_[3]
    As = sp.Matrix(A)
    As[1, :] = sp.Matrix([[a1_, 0, a3_, a4_]])
    assert all_zero(As.subs({a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3]}) - A)
    dropped = sp.Matrix(As)
    dropped[0, :] = sp.zeros(1, 4)
    out["(12) charpoly"] = sp.factor((s * sp.eye(4) - As).det())
    out["(12) charpoly without the row"] = sp.factor((s * sp.eye(4) - dropped).det())
    out["(12) Jx motor rows"] = Jx[1:, :] == A[2:, :]
    swap = {tau1: tau2, tau2: tau1}
    out["(12) Jx motor rows swapped"] = Jx[1:, :].subs(swap, simultaneous=True) == A[2:, :]
    out["(12) motor rows printed - model"] = (Jx[1, 2] - A[2, 2], Jx[2, 3] - A[3, 3])
    out["(12) Ju motor rows"] = Ju[1:, :] == B[2:, :]
    Aa, Ba = R.appendix_matrix()
    a1_, a3_, a4_, b1_, b2_ = sp.symbols("a1 a3 a4 b1 b2")
    sub = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1_: B[1, 0], b2_: B[1, 1]}
    out["A.matrix as printed"] = all_zero(Aa.subs(sub) - A) and all_zero(Ba.subs(sub) - B)
    out["A.matrix rows 1, 2 and B's motor rows"] = (all_zero(Aa[:2, :].subs(sub) - A[:2, :])
                                                    and all_zero(Ba[2:, :] - B[2:, :]))
    swap = sp.Matrix(Aa)
    swap[2, 2], swap[3, 3] = Aa[3, 3], Aa[2, 2]
    out["A.matrix tau swapped back"] = all_zero(swap.subs(sub) - A) and \
        all_zero(Ba.subs(sub) - B)
    # the printed A with its B (b_i the Jacobian entries): Delta theta / Delta U1 gets the
    # pole -1/tau2 and the zero z1 + 1/tau2 - 1/tau1 instead of the Appendix's own -1/tau1, z1
    g1 = sp.factor(((s * sp.eye(4) - Aa.subs(sub)).inv() * Ba.subs(sub))[0, 0])
    g1_model = sp.factor(((s * sp.eye(4) - A).inv() * B)[0, 0])
    out["A.matrix printed theta/U1 poles"] = sorted(sp.roots(sp.denom(g1), s), key=str)
    out["A.matrix model theta/U1 poles"] = sorted(sp.roots(sp.denom(g1_model), s), key=str)
    z_printed = sp.solve(sp.numer(g1), s)
    z_model = sp.solve(sp.numer(g1_model), s)
    out["A.matrix theta/U1 zeros"] = (z_printed, z_model)
    out["A.matrix same charpoly"] = sp.expand((s * sp.eye(4) - Aa.subs(sub)).det()
                                              - (s * sp.eye(4) - A).det()) == 0
    # b1, b2 of B: the Jacobian entries b1', b2' (Sec. 3.2: "b_i, i = 1, 2 for J(u_e)"), not
    # the scaled b_i = tau_i b_i' / c_i of the text under (15), which would change row 2 of B
    # by the factors c_i / tau_i
    b1s, b2s = R.b_scaled(B[1, 0], B[1, 1])
    out["A.matrix B with the scaled b_i"] = all_zero(
        Ba.subs({b1_: b1s, b2_: b2s}).subs(sub) - B)
    out["A.matrix scaled b_i factors"] = (sp.simplify(B[1, 0] / b1s), sp.simplify(B[1, 1] / b2s))
    return out


@functools.lru_cache(maxsize=None)
def check_transfer_functions():
    """(16) and the Appendix transfer function and zeros, against C (sI - A)^-1 B of the
    model at an operating point (a1, a3, a4, b1', b2' as symbols with their model values)."""
    A, B = jacobians_at_equilibrium()
    a1_, a3_, a4_, b1p, b2p = sp.symbols("a1 a3 a4 b1p b2p")
    As = sp.Matrix([[0, 1, 0, 0], [a1_, 0, a3_, a4_], [0, 0, -1 / tau1, 0], [0, 0, 0, -1 / tau2]])
    Bs = sp.Matrix([[0, 0], [b1p, b2p], [c1 / tau1, 0], [0, c2 / tau2]])
    assert all_zero(As.subs({a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3]}) - A)
    assert all_zero(Bs.subs({b1p: B[1, 0], b2p: B[1, 1]}) - B)
    tf = (sp.Matrix([[1, 0, 0, 0]]) * (s * sp.eye(4) - As).inv() * Bs).applyfunc(sp.factor)
    model_vals = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1p: B[1, 0], b2p: B[1, 1]}
    b1, b2 = R.b_scaled(b1p, b2p)
    z1_model = sp.simplify((1 / tau1 + a3_ / b1).subs(model_vals))
    z2_model = sp.simplify((1 / tau2 + a4_ / b2).subs(model_vals))
    out = {"z1 model": z1_model, "z2 model": z2_model}
    p16 = R.eq16(b1, b2, a1_)
    out["(16)"] = all(is_zero((p16[i] - tf[0, i]).subs(model_vals)) for i in range(2))
    # Appendix: b_i of the matrix are the Jacobian entries (the text's b_i')
    zf1, zf2 = R.appendix_zeros(b1p, b2p, a3_, a4_)
    pa = R.appendix_transfer_function(b1p, b2p, a1_, zf1[0], zf2[0])
    out["A.transfer-function"] = all(is_zero(pa[i] - tf[0, i]) for i in range(2))
    pa_text_b = R.appendix_transfer_function(b1, b2, a1_, zf1[0], zf2[0])
    out["A.transfer-function with text b_i"] = all(is_zero(pa_text_b[i] - tf[0, i])
                                                   for i in range(2))
    out["A.z1 formula"] = is_zero((zf1[0] - (1 / tau1 + a3_ / b1)).subs(model_vals))
    out["A.z1 value"] = is_zero(zf1[1] - z1_model)
    out["A.z2 formula"] = is_zero((zf2[0] - (1 / tau2 + a4_ / b2)).subs(model_vals))
    out["A.z2 value"] = is_zero(zf2[1] - z2_model)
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


def numbers(J_value=None, phi_e=sp.pi / 4):
    """omega0, b2, b2/omega0^2 at the rocking point v_re = 0, theta_e = 0 with the nominal
    values (J = J_value or the nominal choice)."""
    nom = P.nominal_values()
    if J_value is not None:
        nom[J] = sp.nsimplify(J_value)
    A, B = jacobians_at_equilibrium()
    pt = {R.theta_e: 0, R.phi_e: phi_e, R.v_re: 0}
    b2 = (tau2 / c2 * B[1, 1]).subs(pt).subs(nom)
    omega0 = sp.sqrt(A[1, 0].subs(pt).subs(nom))
    return {"omega0": float(omega0), "b2": float(b2), "b2/omega0^2": float(b2 / omega0**2)}


def _parts_12(lin):
    """The parts of (12): what holds, the missing row, the swapped time constants."""
    d3, d4 = lin["(12) motor rows printed - model"]
    missing = ("holds" if lin["(12) rows"] else
               "typo" if lin["(12) missing row is x1' = x2"] else "wrong")
    swapped = ("holds" if lin["(12) Jx motor rows"] else
               "typo" if lin["(12) Jx motor rows swapped"] else "wrong")
    return (
        Part("the f2 rows (df2/dx_i, df2/dv_mi) and the motor rows of J(u_e)",
             holds_if(lin["(12) f2 rows"] and lin["(12) Ju motor rows"]),
             "the second rows of the model's Jacobians, and c1/tau1, c2/tau2 in the rows of "
             "phi = x3 and v_r = x4"),
        Part("the first row of both matrices, missing", missing,
             "the Jacobian of f has four rows; the first, from x1' = x2, is [0 1 0 0] in J(x_e) "
             "and [0 0] in J(u_e), and the printed 3 x 4 and 3 x 2 matrices leave it out, so "
             "(11) has no equation for Delta x1 = Delta theta, its output: a changed matrix, not "
             "a renaming. The row carries the tilt's instability: det(sI - J(x_e)) = "
             f"{sp.sstr(lin['(12) charpoly'])} with it (poles +-sqrt(a1), "
             f"+-{numbers()['omega0']:.3f} 1/s at the rocking point), "
             f"{sp.sstr(lin['(12) charpoly without the row'])} with a zero row in its place. "
             "The intent is clear: the Appendix prints the row"),
        Part("the time constants of the motor rows of J(x_e) (-1/tau2 for phi, -1/tau1 for "
             "v_r)", swapped,
             "phi = x3 follows tau1 (x3' = -x3/tau1 + c1 v_m1/tau1, (8), (9b)) and v_r = x4 "
             f"follows tau2: printed minus Jacobian is {sp.sstr(d3)} and {sp.sstr(d4)} on the "
             "diagonal, zero only when tau1 = tau2 (the ledger's choice of 0.05 s for both, so "
             "its numbers are unaffected); the paper's J(u_e) in the same equation, (16) and "
             "the Appendix's transfer function have tau1 with phi: a swapped subscript, the "
             "intent clear"),
    )


def _parts_appendix_matrix(lin):
    """The parts of the Appendix state equation: what holds, the swapped time constants, the
    b_i of B."""
    zp, zm = lin["A.matrix theta/U1 zeros"]
    pp = [sp.sstr(x) for x in lin["A.matrix printed theta/U1 poles"] if x.has(tau1, tau2)]
    pm = [sp.sstr(x) for x in lin["A.matrix model theta/U1 poles"] if x.has(tau1, tau2)]
    swapped = ("holds" if lin["A.matrix as printed"] else
               "typo" if lin["A.matrix tau swapped back"] else "wrong")
    f1, f2 = lin["A.matrix scaled b_i factors"]
    nom = P.nominal_values()
    b_i = ("holds" if lin["A.matrix as printed"] or lin["A.matrix B with the scaled b_i"] else
           "notation" if lin["A.matrix tau swapped back"] else "wrong")
    return (
        Part("rows 1 and 2 of A ([0 1 0 0], [a1 0 a3 a4]) and rows 1, 3, 4 of B",
             holds_if(lin["A.matrix rows 1, 2 and B's motor rows"]),
             "the model's Jacobians, with a1 of (13) and a3, a4 of the Appendix"),
        Part("the time constants of rows 3 and 4 of A (-1/tau2 for phi, -1/tau1 for v_r)",
             swapped,
             "swapped as in (12): the characteristic polynomial is "
             f"{'unchanged' if lin['A.matrix same charpoly'] else 'changed'}, but the printed "
             f"A with this B gives Delta theta/Delta U1 the motor pole {', '.join(pp)} instead "
             f"of {', '.join(pm)} and its zero at s = {sp.sstr(zp[0]) if zp else 'none'} instead "
             f"of s = {sp.sstr(zm[0]) if zm else 'none'} (z1 = v_re/a), contradicting the "
             "Appendix's own transfer function 1/(s + 1/tau1) and z1 = 1/tau1 + c1 a3/(tau1 b1) "
             "= v_re/a below it; equal only when tau1 = tau2: a swapped subscript, the intent "
             "clear"),
        Part("b1, b2 in row 2 of B", b_i,
             "they are the Jacobian entries b1', b2' of (14), (15), as Sec. 3.2 first names the "
             "coefficients of J(u_e) ('b_i, i = 1, 2'), and the Appendix's transfer function "
             "and zeros use them so; the text under (15) redefines b_i = tau_i b_i'/c_i, under "
             f"which row 2 of B would be off by the factors {sp.sstr(f1)}, {sp.sstr(f2)} "
             f"({float(f1.subs(nom)):g} rad/(V s) and {float(f2.subs(nom)):g} m/(V s^2) at the "
             "nominal values). The symbol deviates from the later definition; read as the coefficients "
             "of J(u_e), the value is unchanged"),
    )


def claims():
    """The claims of Sec. 3 and of the Appendix, in ledger order."""
    C = []
    add = adder(C)

    add("paper:(8)", "Sec. 3.1, eq. (8)",
        "P_phi: phi = c1 v_m1 / (s tau1 + 1), P_v: v_r = c2 v_m2 / (s tau2 + 1)",
        holds_if(is_zero(R.eq8()[0] - c1 / (s * tau1 + 1))
                 and is_zero(R.eq8()[1] - c2 / (s * tau2 + 1))),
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
        holds_if(check_10()), test="test_state_model",
        note="f2 = 0 at a steady point equals (M l cos theta_e / J) times (10) (symbolic).")
    lin = check_linearization()
    add("paper:rocking-equilibrium", "Sec. 3.1, under eq. (10)",
        "The point (0, phi_e, 0) [theta = 0, v_re = 0, any phi_e] is a possible solution but it "
        "is an unstable equilibrium",
        holds_if(is_zero(R.eq10().subs({R.theta_e: 0, R.v_re: 0})) and numbers()["omega0"] > 0),
        test="test_linearization",
        note="(10) holds with theta_e = v_re = 0 for every phi_e; the linearization has "
             "a1 = omega0^2 > 0, a pole at +omega0 = +3.13 1/s.")
    add("paper:(11)", "Sec. 3.2, eq. (11)",
        "Delta x' = J(x_e) Delta x + J(u_e) Delta u, Delta y = [1 0 0 0] Delta x", "holds",
        test="test_linearization", note="Jacobian linearization with the tilt as output.")
    add("paper:(12)", "Sec. 3.2, eq. (12)",
        "J(x_e) = [[df2/dx1 df2/dx2 df2/dx3 df2/dx4], [0 0 -1/tau2 0], [0 0 0 -1/tau1]], "
        "J(u_e) = [[df2/dv_m1 df2/dv_m2], [c1/tau1 0], [0 c2/tau2]]", "",
        r"J(x_e) = \begin{bmatrix}0&1&0&0\\a_1&0&a_3&a_4\\0&0&-1/\tau_1&0\\0&0&0&-1/\tau_2"
        r"\end{bmatrix},\ J(u_e) = \begin{bmatrix}0&0\\b_1'&b_2'\\c_1/\tau_1&0\\0&c_2/\tau_2"
        r"\end{bmatrix}",
        "Matrix([[0,1,0,0],[a1,0,a3,a4],[0,0,-1/tau1,0],[0,0,0,-1/tau2]])",
        "test_linearization_matrices",
        "Against the Jacobians of the model's f (symbolic). a2 = df2/dx2 = 0.",
        parts=_parts_12(lin))
    add("paper:(13)", "Sec. 3.2, eq. (13)",
        "a1 = omega0^2 (c_theta_e - mu v_re^2 / a t_phi_e s_theta_e)", holds_if(lin["(13)"]),
        test="test_linearization", note="df2/dx1 of the model at the operating point "
                                        "(symbolic; eq. (10) not needed).")
    add("paper:(14)", "Sec. 3.2, eq. (14)", "b1' = mu omega0^2 x4e / c_x3e^2 c1/tau1 c_x1e",
        holds_if(lin["(14)"]), test="test_linearization",
        note="c_x3e^2 = cos^2 phi_e in the denominator is the sec^2 of d tan/d phi: right.")
    add("paper:(15)", "Sec. 3.2, eq. (15)", "b2' = mu omega0^2 c2/tau2 c_x1e t_x3e",
        holds_if(lin["(15)"]), test="test_linearization")
    tfc = check_transfer_functions()
    add("paper:(16)", "Sec. 3.2, eq. (16)",
        "Delta theta = b1 (s + v_re/a)/(s^2 - a1) c1/(s tau1 + 1) Delta U1 + b2 (s + 2 v_re/a)/"
        "(s^2 - a1) c2/(s tau2 + 1) Delta U2, with b2 = tau2 b2'/c2, b1 = tau1 b1'/c1",
        holds_if(tfc["(16)"]), test="test_transfer_functions",
        note="Equals C (sI - A)^-1 B of the model's linearization (symbolic).")
    add("paper:zeros-vanish", "Sec. 3.2, under eq. (16)",
        "Both its zeros and gain b1 approach zero as v_re -> 0; b1 and b2 are positive or "
        "negative depending on the signs of v_re or phi_e",
        holds_if(tfc["b1, zeros -> 0 at v_re = 0"]
                 and tfc["b1 sign = sign v_re, b2 sign = sign phi_e"]),
        test="test_transfer_functions",
        note="b1 = mu omega0^2 v_re c_theta / c_phi^2, b2 = mu omega0^2 c_theta t_phi; zeros "
             "v_re/a, 2 v_re/a.")
    add("paper:A.a3", "Appendix, a3",
        "a3 = mu omega0^2 (x4e^2/a - x4e/tau1) cos x1e sec^2 x3e", holds_if(lin["A.a3"]),
        test="test_linearization")
    add("paper:A.a4", "Appendix, a4",
        "a4 = mu omega0^2 (2 x4e/a - 1/tau2) tan x3e cos x1e", holds_if(lin["A.a4"]),
        test="test_linearization")
    add("paper:A.matrix", "Appendix, state equation",
        "A = [[0 1 0 0], [a1 0 a3 a4], [0 0 -1/tau2 0], [0 0 0 -1/tau1]], "
        "B = [[0 0], [b1 b2], [c1/tau1 0], [0 c2/tau2]]", "",
        r"A = \begin{bmatrix}0&1&0&0\\a_1&0&a_3&a_4\\0&0&-1/\tau_1&0\\0&0&0&-1/\tau_2"
        r"\end{bmatrix},\ B = \begin{bmatrix}0&0\\b_1'&b_2'\\c_1/\tau_1&0\\0&c_2/\tau_2"
        r"\end{bmatrix}",
        "Matrix([[0,1,0,0],[a1,0,a3,a4],[0,0,-1/tau1,0],[0,0,0,-1/tau2]])",
        "test_linearization_matrices",
        "Against the Jacobians of the model's f at the operating point (symbolic), a1, a3, a4 "
        "as (13) and the Appendix.",
        parts=_parts_appendix_matrix(lin))
    add("paper:A.transfer-function", "Appendix, Delta theta(s)",
        "Delta theta = b1 (s + z1)/(s^2 - a1) 1/(s + 1/tau1) Delta U1 + b2 (s + z2)/(s^2 - a1) "
        "1/(s + 1/tau2) Delta U2",
        holds_if(tfc["A.transfer-function"]), test="test_transfer_functions",
        note="Equals C (sI - A)^-1 B with the correct A (not the printed one) and b_i the "
             "matrix entries b_i' (with the text's b_i a factor c_i/tau_i would be missing: "
             f"{'holds' if tfc['A.transfer-function with text b_i'] else 'fails'}).")
    add("paper:A.z1", "Appendix, z1", "z1 = 1/tau1 + c1 a3 / (tau1 b1) = v_re / a",
        holds_if(tfc["A.z1 formula"] and tfc["A.z1 value"]), test="test_transfer_functions",
        note="With b1 the matrix entry b1' (Appendix notation); z1 = v_re/a (symbolic).")
    add("paper:A.z2", "Appendix, z2", "z2 = 1/tau2 + c2 a4 / (tau2 b2) = 2 v_re / a",
        holds_if(tfc["A.z2 formula"] and tfc["A.z2 value"]), test="test_transfer_functions",
        note="With b2 the matrix entry b2'; z2 = 2 v_re/a (symbolic).")
    return C
