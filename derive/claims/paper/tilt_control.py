"""Sec. 5 (and the conclusion of Sec. 7) of Chidzonga & Eitelberg, "Controlling velocity and
steering for bicycle stabilization" (printed forms: derive.references.chidzonga_eitelberg): the
tilt model (25), its transfer function (26), the lead controller (27), the dipole and the speeds
at which the loop is stable; symbolic, on the linearized loop and by simulation
(derive.claims.paper.simulations)."""

import sympy as sp

from ...references import chidzonga_eitelberg as R
from .common import P, J, M, a, b, g, is_zero, l, s, vr
from .. import Part
from .ledger import adder, holds_if
from .simulations import sec5_simulation, sec5_speeds


def check_sec5():
    out = {}
    # (25) from (7) with J = M l^2 and sin ~ theta, cos ~ 1
    e7 = R.eq7()
    e25, _, _ = R.eq25()
    eps = sp.Symbol("epsilon")
    lin7 = e7.subs(J, M * l**2).subs({sp.sin(R.theta_t): R.theta_t, sp.cos(R.theta_t): 1})
    out["(25) with J = M l^2"] = is_zero((lin7 - e25).doit())
    out["(25) with J free"] = is_zero((e7.subs({sp.sin(R.theta_t): R.theta_t,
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
    out["(26)"] = is_zero(model26.subs(nom).subs(g, 9) - printed26)   # even with g/l = 9
    # dipole: RHP pole of (26) at omega0, zero at -v_r/a (RHP when v_r < 0)
    zero = out["(26) zero"][0]
    out["dipole zero"] = zero
    out["dipole zero at v_re"] = zero.subs(vv, R.v_re)
    out["dipole meets the pole at"] = float(sp.solve(zero - R.DIPOLE[0], vv)[0].subs(nom))
    out["dipole as printed"] = is_zero(zero - R.DIPOLE[1].subs(R.v_re, vv))
    out["dipole sign-fixed"] = is_zero(zero + R.DIPOLE[1].subs(R.v_re, vv))
    # the pole: the right-half-plane pole of (26) as printed, and of the model's (26)
    # (omega0 = sqrt(g/l) with J = M l^2), which the paper rounds to 3
    poles_model = sp.solve(sp.denom(sp.together(model26)), s)
    rhp_model = [p_ for p_ in poles_model if p_.is_positive]
    out["dipole model pole"] = float(rhp_model[0].subs(nom)) if len(rhp_model) == 1 else None
    out["dipole pole"] = (R.DIPOLE[0] in sp.solve(sp.denom(sp.together(printed26)), s)
                          and out["dipole model pole"] is not None
                          and round(out["dipole model pole"]) == R.DIPOLE[0])
    # "From Eq. (27)": the controller's zero and pole are both in the left half plane
    num27, den27 = sp.fraction(sp.together(R.eq27()))
    out["(27) roots"] = (sp.solve(num27, s), sp.solve(den27, s))
    out["(27) no RHP dipole"] = all(r_ < 0 for r_ in out["(27) roots"][0] + out["(27) roots"][1])
    # (27) cancels the stable pole of (26) (at -3 with omega0 rounded)
    out["(27) zero"] = sp.solve(sp.numer(sp.together(R.eq27())), s)
    out["(27)"] = out["(27) zero"] == [-3] and sp.solve(
        sp.denom(sp.together(printed26)), s).count(-3) == 1
    return out


def claims():
    """The claims of Sec. 5 and 7, in ledger order."""
    C = []
    add = adder(C)

    s5 = check_sec5()
    add("paper:(25)", "Sec. 5, eq. (25)",
        "theta'' = (g/l) theta + u(t)/(b l), u(t) = v_r u3 + a du3/dt, u3 = v_r t_phi",
        "needs-assumption" if s5["(25) with J = M l^2"] and not s5["(25) with J free"]
        else holds_if(s5["(25) with J free"]),
        r"\ddot\theta = \frac{Mgl}{J}\theta + \frac{Ml}{bJ}u(t)", "M*g*l/J*theta + M*l/(b*J)*u",
        "test_sec5_equations",
        "Eq. (7) with s_theta ~ theta, c_theta ~ 1 only when J = M l^2 (the point-mass "
        "pendulum); for another J the coefficients are M g l/J and M l/(b J) (symbolic).")
    add("paper:(26)", "Sec. 5, eq. (26)",
        "theta(s)/u3(s) = (v_r/9) (1 + s a/v_r) / ((1 + s/3)(1 - s/3))", holds_if(s5["(26)"]),
        r"\frac{\theta}{u_3} = -\frac{v_r}{bg}\,\frac{1 + sa/v_r}{(1+s/\omega_0)(1-s/\omega_0)}",
        "-(v_r/(b*g))*(1 + s*a/v_r)/((1 + s/omega0)*(1 - s/omega0))",
        "test_sec5_equations",
        f"From (25) at constant v_r: (v_r + a s)/(b l (s^2 - g/l)), DC gain "
        f"{s5['(26) dc model']} (nominal values) against the printed {s5['(26) dc printed']}: "
        "the sign is reversed and the factor 1/(b l) = 1/1.2 is missing (g/l = 9 does not fix "
        "it). The zero -v_r/a is right.")
    add("paper:(27)", "Sec. 5, eq. (27)", "G_phi(s) = -k (1 + s/3)/(1 + s/30)",
        holds_if(s5["(27)"]),
        test="test_sec5_equations",
        note="A lead controller whose zero at -3 cancels the stable pole (1 + s/3) of (26); its "
             "sign restores the tilt with u3 = G_phi theta (lean right -> steer right) on the "
             "model's (26).")
    z27, p27 = s5["(27) roots"]
    add("paper:dipole", "Sec. 5",
        "From Eq. (27) the pole-zero dipole is at s = 3 and s = v_re/a", "",
        r"\text{From eq. (26) the dipole is at } s = 3\ \text{and}\ s = -v_{re}/a", "-v_re/a",
        "test_sec5_dipole",
        "The dipole of the plant (26) at constant speed v_r = v_re, against the model's (26) "
        "(symbolic); it is a right-half-plane pair when v_r < 0, the paper's argument.",
        parts=(
            Part("the pole s = 3", holds_if(s5["dipole pole"]),
                 "the right-half-plane pole of (26), 1 - s/3 = 0; the model's is omega0 = "
                 f"sqrt(g/l) = {s5['dipole model pole']:.3f} 1/s (J = M l^2), which the paper "
                 "rounds to 3 throughout (paper:omega0)"),
            Part("the zero s = v_re/a",
                 "holds" if s5["dipole as printed"] else
                 "typo" if s5["dipole sign-fixed"] else "wrong",
                 f"the zero of the model's (26) is s = {s5['dipole zero at v_re']}"
                 f"{' (of the printed (26) too, 1 + s a/v_r = 0)' if s5['(26) same zero'] else ''}"
                 ": a changed sign. As printed the zero would be in the right half plane for "
                 "v_r > 0, not for the v_r < 0 of the sentence it explains; the zero -v_re/a is, "
                 f"and it meets the pole 3 at v_r = {s5['dipole meets the pole at']:g} m/s. The "
                 "intent is clear from that sentence"),
            Part("'From Eq. (27)'",
                 "notation" if (s5["(27) no RHP dipole"] and s5["dipole pole"]) else "wrong",
                 f"(27), the controller, has its zero at s = {', '.join(map(str, z27))} and its "
                 f"pole at s = {', '.join(map(str, p27))}, both in the left half plane: it has no "
                 "right-half-plane dipole; the printed locations are those of the plant (26), "
                 "so the reference names the wrong equation while the values it gives are "
                 "(26)'s, unchanged")))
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
        holds_if(neg, "not-reproducible"), test="test_sec5_stability",
        note="No negative speed is stable, linearized or simulated (for -1.5 < v_r < 0 m/s no "
             "stable controller can stabilize (26): the RHP zero -v_r/a lies left of the RHP "
             "pole 3).")
    return C
