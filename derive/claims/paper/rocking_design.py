"""Sec. 4 of Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle
stabilization" (printed forms: derive.references.chidzonga_eitelberg): the rocking controller
(17)-(24), its design numbers (omega0, b2, k, the crossover) and the closed loop at v_re = 0,
with the nonlinear Fig. 8 claims; symbolic on the model's linearization
(derive.claims.paper.linearization), and by simulation (derive.claims.paper.simulations)."""

import numpy as np
import sympy as sp

from ...references import chidzonga_eitelberg as R
from .. import fixed_complex
from . import constant_reference
from .common import P, c2, is_zero, jacobians_at_equilibrium, s, tau2
from .ledger import adder, holds_if
from .linearization import check_transfer_functions, numbers
from .simulations import (FIG8_SWEEP, constant_reference_bound, fig8_sweep, instability_amplitude,
                          rocking_poles)


def omega0_J_range():
    """The J (kg m^2) for which omega0 = sqrt(M g l / J) rounds to 3: (lo, hi]."""
    Mgl = 75 * 9.81 * 1.0
    return Mgl / 3.5**2, Mgl / 2.5**2


def check_sec4():
    out = {}
    nom = {**{P.BY_NAME[k]: v for k, v in R.NOMINAL.items()}}
    # (17)-(19): the loop algebra, 1 + L_v + L_2theta = (1 + L_2theta)(1 + L_sv)
    Lv, L2 = sp.symbols("L_v L_2theta")
    out["(19)"] = is_zero((1 + L2) * (1 + R.eq19(Lv, L2)) - (1 + Lv + L2))
    A, B = jacobians_at_equilibrium()
    tfs = check_transfer_functions()["tf"]
    a1_, a3_, a4_, b1p, b2p = sp.symbols("a1 a3 a4 b1p b2p")
    vals = {a1_: A[1, 0], a3_: A[1, 2], a4_: A[1, 3], b1p: B[1, 0], b2p: B[1, 1]}
    speed_channel = sp.simplify((tfs[0, 1] * (s * tau2 + 1) / c2).subs(vals)
                                .subs({R.v_re: 0, R.theta_e: 0}))
    b2 = (tau2 / c2 * B[1, 1]).subs({R.v_re: 0, R.theta_e: 0})
    a1 = A[1, 0].subs({R.v_re: 0, R.theta_e: 0})
    _, P2 = R.eq18(1, 1, b2, 1 / (s**2 - a1))
    out["(18)"] = is_zero(speed_channel - P2)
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
    out["(21)"] = is_zero((G.subs(gsub) * c2 * printed20 - R.eq21()))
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
    out["(22)"] = is_zero(R.eq22() - G.subs(gsub).subs(R.k, R.K_VALUE))
    Gv, vsub = R.G_v_form()
    out["(24)"] = is_zero(Gv.subs(vsub) - R.eq24())
    L2_design = R.eq21().subs(R.k, rhs / (sp.Rational(15, 100) * c2))
    Lsv = sp.simplify(R.eq19(Gv.subs(vsub) * c2, L2_design))
    out["(23)"] = is_zero(Lsv - R.eq23())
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


def claims():
    """The claims of Sec. 4, in ledger order."""
    C = []
    add = adder(C)

    s4 = check_sec4()
    add("paper:(17)", "Sec. 4.1, eq. (17)", "L_v(s) = G_v P_v", "holds",
        test="test_loop_algebra", note="Definition of the inner (speed) loop.")
    add("paper:(18)", "Sec. 4.1, eq. (18)", "L_2theta(s) = G_2theta P_v P_2theta, "
        "P_2theta = s b2 P_theta", holds_if(s4["(18)"]), test="test_loop_algebra",
        note="At v_re = 0 the speed channel of (16) is b2 s/(s^2 - a1): P_2theta = s b2 P_theta "
             "with P_theta = 1/(s^2 - a1) (Fig. 5 is not available; this P_theta is implied).")
    add("paper:(19)", "Sec. 4.1, eq. (19)", "L_sv(s) = L_v(s) / (1 + L_2theta(s))",
        holds_if(s4["(19)"]), test="test_loop_algebra",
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
        holds_if(s4["(20)"]),
        r"P_{2\theta}(s) = -\frac{a t_{\varphi_e}}{bg}\,\frac{s}{(1+s/\omega_0)(1-s/\omega_0)}"
        r" = \frac{-0.0425\,s}{(1+s/3.13)(1-s/3.13)}",
        "-a*tan(phi_e)/(b*g)*s/((1 + s/omega0)*(1 - s/omega0))", "test_design_numbers",
        f"Model at phi_e = pi/4: coefficient {m20:.4f} (printed {c20}); |coefficient| = "
        f"a |tan phi_e|/(b g) <= {s4['(20) max |coef| over |phi_e| <= pi/4']:.4f} for every "
        "phi_e within the steering limits +-pi/4 and every J, so 0.05 is out of reach; the "
        "poles +-omega0 are +-3.13 with J = M l^2.")
    add("paper:(21)", "Sec. 4.2, eq. (21)", "L_2theta(s) = -0.15 k c2 / (1 - s/3)",
        holds_if(s4["(21)"]), test="test_design_numbers",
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
        holds_if(s4["k"]), r"k = 3/(0.15 c_2) = 28.6", "3/(0.15*c2)", "test_design_numbers",
        f"With c2 = 0.7: k = {s4['k from rule']:.4f}, not 31 (8.5 % off). The simulations use "
        "the printed controller k = 31; the Fig. 8 threshold moves by < 1 % with k = 28.6.")
    add("paper:(22)", "Sec. 4.2, eq. (22)", "G_2theta(s) = 31 (1 + 3/s)", holds_if(s4["(22)"]),
        test="test_design_numbers",
        note="k (1 + omega_c/s) with the printed k = 31, omega_c = 3; the printed design rule "
             "would give 28.6 (see paper:k).")
    add("paper:(23)", "Sec. 4.3, eq. (23)", "L_sv = (1 - s/3)/s", holds_if(s4["(23)"]),
        test="test_design_numbers",
        note="Exact from (19), (21), (24) and P_v = c2 with 0.15 k c2 = 3 (the closed tilt loop "
             "pole at -6 cancelled by omega_cv = 6). With k = 31 it is only approximate: "
             f"{s4['L_sv with k = 31']}.")
    add("paper:(24)", "Sec. 4.3, eq. (24)", "G_v(s) = -(3 c2)^-1 (1 + 6/s)", holds_if(s4["(24)"]),
        test="test_design_numbers", note="k_v (1 + omega_cv/s) with k_v = -1/(3 c2), "
                                         "omega_cv = 6.")
    add("paper:crossover", "Sec. 4.3",
        "Overall system gain crossover frequency is limited to 1.5 rad/s",
        holds_if(s4["crossover holds"]), test="test_design_numbers",
        note=f"L_sv of (23) crosses |L| = 1 at w = {s4['crossover'][0]} = "
             f"{float(s4['crossover'][0]):.4f} rad/s, within the limit z/2 = 1.5 rad/s set by "
             f"its right-half-plane zero z = {s4['rhp zero'][0]} (the usual rule for a RHP zero).")
    poles = rocking_poles()
    io_stable = bool(np.all(np.delete(poles.real, np.argmin(np.abs(poles))) < 0))
    hidden_zero = bool(np.min(np.abs(poles)) < 1e-8)
    add("paper:sec4-closed-loop", "Sec. 4.2-4.3",
        "With G_2theta (22) and G_v (24) the tilt and speed loops are closed-loop stable at "
        "v_re = 0",
        "needs-assumption" if io_stable and hidden_zero else holds_if(io_stable),
        r"\text{input-output stable; one closed-loop eigenvalue at } s = 0",
        test="test_sec4_closed_loop_poles",
        note="Closed-loop poles on the model's linearization at v_re = 0, phi_e = pi/4 "
             "(python-control, tau2 = 0.05 s): " +
             ", ".join(fixed_complex(z) for z in poles) +
             ". Stable in the input-output sense the paper uses; internally one eigenvalue is "
             "exactly 0: the integrator of G_2theta cancels the zero of P_2theta at s = 0, so "
             "theta' - b2 v_r - a1 int(theta) is conserved by the linear loop.")
    a_star = instability_amplitude()
    cr = constant_reference.numbers()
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
             f"A = 0.0999 in {len(fails_small)} of the swept choices {FIG8_SWEEP}, each changed "
             "alone with the others nominal (half-period 5 s, tau2 = 0.05 s, J = 75 kg m^2): "
             f"{' and, separately, '.join(fails_small) or 'none'} (the threshold falls with the "
             "reference period and with the speed-motor lag): it holds for half-periods up to "
             "10 s and tau2 up to 0.1 s.")
    add("paper:fig8-large", "Sec. 4.3, Fig. 8",
        "The controllers developed for the incremental model fail when |Delta v_r| >= 0.4 as "
        "stability is lost",
        ("holds" if not nominal_large and not any(large_all.values()) else
         "needs-assumption" if not nominal_large else "not-reproducible"),
        test="test_fig8_claims",
        note=f"Falls at A = 0.4 for every swept choice {FIG8_SWEEP}; the loss of stability "
             f"happens already at A = {a_star:.3f} m/s with the nominal choices (between the "
             "paper's 0.1 and 0.4). Mechanism: the two integrators act through the one "
             "speed-motor voltage, so only k_v omega_cv xi_v - k omega_c xi_theta is held, not "
             "mean(theta) = 0; for a constant reference r the loop has a steady motion only for "
             f"r > -b g/(6 c2 k tan(phi_e)) = {cr['bound']:.4f} m/s, with a tilt that is not zero "
             "(paper:fig8-constant-reference). During the -A half-periods of the square wave with "
             "A beyond that bound there is no steady motion to approach, and the bicycle falls "
             "unless the reference switches back in time: so the threshold lies above the bound "
             "and falls towards it with longer half-periods (fails at A = 0.0999 for 20 s).")
    fold_lo, fold_hi = constant_reference_bound()
    facts = constant_reference.steady_motions()
    good, bad = sorted(cr["steady"], key=lambda x: x["margin"])
    found = (facts["only sigma"] and facts["plant steady"] and facts["upright speeds"] == [0]
             and fold_lo <= cr["bound"] <= fold_hi and good["margin"] < 0 < bad["margin"])
    add("paper:fig8-constant-reference", "Sec. 4, Fig. 6 and Sec. 4.3",
        "R_v(s), R_phi(s) and R_theta(s) are respective command inputs; G_2theta (22) and G_v "
        "(24), each with an integrator, control tilt by velocity at a given steering [so that a "
        "constant speed reference is held with the tilt at theta_ref = 0].",
        "needs-assumption" if found else "holds",
        r"\text{steady motion iff } r > -\frac{b g}{6 c_2 k \tan\varphi_e} = "
        rf"{cr['bound']:.4f}\ \text{{m/s}},\ \theta_s = -\arctan\frac{{v_s^2\tan\varphi_e}}"
        r"{b g} \neq 0,\ r = v_s + \tfrac{3}{2} k c_2 \arctan\frac{v_s^2\tan\varphi_e}{b g}",
        str(facts["r(v_s)"]), test="test_fig8_constant_reference",
        note="Symbolic, on derive.models.plant with the loop of numerics.loops (Fig. 6 gives no "
             "formulas: both integrators feed the speed motor, the choice that decides this): the "
             "closed loop depends on the integrators only through sigma = k_v omega_cv xi_v - k "
             "omega_c xi_theta (exact), so a steady motion needs sigma' = k_v omega_cv (r - v_s) - "
             "k omega_c theta_s = 0, not theta = 0 and v_r = r; with theta = 0 the tilt equation "
             "leaves only v_s = 0 (exact), so for r != 0 the tilt is not held at zero, whatever the "
             "wiring (eq. (10)); the bound below depends on the wiring. The steady "
             "motions: theta_s = -atan(v_s^2 tan(phi_e)/(b g)) (eq. (10)) and, with k_v = -1/(3 "
             f"c2), omega_cv = 6, omega_c = 3, r = {facts['r(v_s)']}; to second order r = v_s + "
             "K v_s^2, K = 3 c2 k tan(phi_e)/(2 b g), real v_s only for r >= -1/(4 K) = "
             f"{facts['bound']} = {cr['bound']:.5f} m/s (k = 31, phi_e = pi/4; the exact fold of "
             f"r(v_s) is {cr['fold']:.5f} m/s at v_s = {cr['v_fold']:.4f} m/s, theta_s = "
             f"{cr['theta_s at fold']:.5f} rad). At r = {cr['r']} m/s the two steady motions are "
             f"v_s = {good['v_s']:.4f} m/s, theta_s = {good['theta_s']:.6f} rad (stable: largest "
             f"real part of the closed-loop poles {good['margin']:.3f} 1/s, the integrators' "
             f"structural s = 0 left out) and v_s = {bad['v_s']:.4f} m/s (unstable, "
             f"{bad['margin']:.3f} 1/s): the speed does not settle at the reference. Nonlinear "
             "simulation (RK4, dt = 5 ms, 120 s from rest at phi_e = pi/4, multi-section to "
             f"1e-3): the bicycle stays up for r >= {fold_hi:.4f} and falls for r <= "
             f"{fold_lo:.4f} m/s, bracketing the bound.")
    return C
