"""App. C of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the primitive bicycle (lambda = c_f = d = 0, with and without the
wheels' spin) and the statements of ch. 3.2 that rest on it, with the footnote of ch. 3.2; compared
exactly with derive.charpoly."""

import numpy as np
import sympy as sp

from ... import hand
from ...references import pozza2009 as pz
from .. import Claim, Part
from .checks import zero
from .ledger import SOURCE, TESTS, claim, fmt
from .reference import B, made, num, ours, primitive, v


def _appendix_c():
    """App. C and ch. 3.2."""
    out = []
    lin, coef = ours()
    prim = primitive()
    prim_w = primitive(with_wheels=True)

    def ours_at(name, sub):
        return coef[name].xreplace(sub)

    def mapped(expr, sub, reading=True):
        return hand.to_benchmark(expr, reading=reading).xreplace(sub)

    # primitive in Hand's terms
    hp = hand._cached_parameters()
    d_zero = zero(hp[pz.d].xreplace(prim)) and zero(hp[pz.c_f].xreplace(prim))
    H_zero = zero(hp[pz.H_f].xreplace(prim)) and zero(hp[pz.H_t].xreplace(prim))
    assert d_zero and H_zero, "primitive substitution does not give d = c_f = H = 0"
    Vv = v
    beta_ours = ours_at("b1", prim) * Vv
    delta_ours = (ours_at("d1", prim) * Vv + ours_at("d3", prim) * Vv**3)
    eps_ours = ours_at("e0", prim) + ours_at("e2", prim) * Vv**2
    alpha_ours = ours_at("a0", prim)
    # alpha chain
    chain_ok = all(zero(mapped(x, prim) - alpha_ours) for x in pz.C_alpha)
    literal_bad = any(s_ in pz.C_alpha[2].free_symbols for s_ in pz.READING)
    out.append(claim(
        "thesis:C.alpha", "App. C, alpha",
        r"\alpha = T_{yy}F'_{\lambda\lambda} - (F'_{\lambda y})^2 = T_{yy}F_{\bar zz} - (F_{\bar yz})^2 = "
        r"(m_r\bar h_r^2 + R_{\bar yy} + m_f\bar h_f^2)F_{\bar zz} + (F_{\bar yy}F_{\bar zz} - "
        r"F_{\bar yz}^2) > 0",
        "", parts=(
            Part("the chain of forms", "holds" if chain_ok else "wrong",
                 "exact: every form, mapped, equals a0 of derive.charpoly with lam = c = 0, xH = w "
                 "(d = 0), IRyy = IFyy = 0"),
            Part("the single-barred components (R_{ybar y}, F_{zbar z}, ...)",
                 "notation" if (chain_ok and literal_bad) else "holds",
                 "not defined by the thesis; read as the defined doubly barred ones (see "
                 "thesis:A.F-lambda-y) the value is unchanged"),
            Part("'> 0'", "holds",
                 "F_yy F_zz - F_yz^2 >= 0 (front tensor positive semidefinite) and the first term "
                 "> 0")),
        correct=" = ".join(sp.latex(x.xreplace(pz.READING)) for x in pz.C_alpha) + " > 0",
        sympy_form=str(pz.C_alpha[2].xreplace(pz.READING)),
        test="test_appendix_C_primitive"))
    # beta: counterexample with a physical front frame (a slender rod tilted by t from vertical)
    first_ok = zero(mapped(pz.C_beta_first, prim) - beta_ours)
    bracket_ok = zero(mapped(pz.C_beta_bracketed, prim) - beta_ours)
    literal_ok = zero(mapped(pz.C_beta_literal, prim) - beta_ours)
    cex = beta_counterexample()
    b_cex = num(beta_ours.xreplace({v: 1}), cex)
    b_bench = num(beta_ours.xreplace({v: 1}), made(prim))
    single_bar = any(s_ in pz.C_beta_bracketed.free_symbols for s_ in pz.READING)
    parts = (
        Part("the first form V/c_w (T_yy F''_lz - T_yz F'_ly)", "holds" if first_ok else "wrong",
             "exact, equals b1 V of derive.charpoly for the primitive bicycle"),
        Part("the brackets of the second form",
             "typo" if (bracket_ok and not literal_ok) else ("holds" if literal_ok else "wrong"),
             "unbalanced: read literally (the bracket closing after the first term, the other two "
             "terms outside V/c_w) the value changes; with all three terms inside V/c_w [...] it is "
             "exact"),
        Part("the single-barred components", "notation" if (bracket_ok and single_bar) else "holds",
             "as in thesis:C.alpha"),
        Part("'> 0'", "needs-assumption" if b_cex < 0 < b_bench else "holds",
             f"true only for suitable parameters (the thesis, ch. 3.2: 'typical values of the "
             f"masses', as thesis:3.2-primitive-signs says): b1 = {fmt(b_bench)} for the benchmark "
             f"made primitive, but b1 = {fmt(b_cex)} < 0 for the same bicycle with a front frame "
             f"that is a slender rod (IHxx = I cos^2 t, IHzz = I sin^2 t, IHxz = I sin t cos t, "
             f"I = 3/10 kg m^2, tan(t/2) = 1/40) and a light front wheel (IFxx = 1/1000 kg m^2): "
             f"the term (-R_yz + m_r h_r l_r + m_f h_f(l_f + c_w)) F_yz can outweigh the others"),
    )
    out.append(claim(
        "thesis:C.beta", "App. C, beta",
        pz.C_beta_text, "", parts=parts,
        correct=sp.latex(pz.C_beta_bracketed.xreplace(pz.READING)) + r" > 0 \text{ only for suitable "
        r"parameters}", sympy_form=str(pz.C_beta_bracketed.xreplace(pz.READING)),
        test="test_appendix_C_primitive"))
    dl_ok = zero(mapped(pz.C_delta, prim) - delta_ours)
    dl_bad = any(s_ in pz.C_delta.free_symbols for s_ in pz.READING)
    out.append(claim(
        "thesis:C.delta", "App. C, delta",
        r"\delta = -\frac{V}{c_w}F_{\bar zz}gm_t\bar h_t < 0",
        "", parts=(
            Part("the expression", "holds" if dl_ok else "wrong",
                 "exact: equals d1 V + d3 V^3 of derive.charpoly for the primitive bicycle (d3 = 0)"),
            Part("F_{zbar z}", "notation" if (dl_ok and dl_bad) else "holds",
                 "for the defined F_{zbar zbar} (see thesis:C.alpha), the value unchanged"),
            Part("'< 0'", "holds", "for V > 0, since F_zz > 0, h_t > 0, m_t > 0")),
        correct=sp.latex(pz.C_delta.xreplace(pz.READING)) + " < 0",
        sympy_form=str(pz.C_delta.xreplace(pz.READING)), test="test_appendix_C_primitive"))
    ep_ok = zero(eps_ours)
    out.append(claim(
        "thesis:C.epsilon", "App. C, epsilon", r"\epsilon = 0", "holds" if ep_ok else "wrong",
        test="test_appendix_C_primitive",
        note="Exact: e0 = e2 = 0 of derive.charpoly for the primitive bicycle (K has a zero second row "
             "and column: nu = 0, sin(lambda) = 0)."))
    delta_w = ours_at("d1", prim_w) * v + ours_at("d3", prim_w) * v**3
    dw_ok = zero(mapped(pz.C_delta_wheels, prim_w) - delta_w)
    bench_w = made(prim_w)
    d1n, d3n = num(ours_at("d1", prim_w), bench_w), num(ours_at("d3", prim_w), bench_w)
    vstar = float(np.sqrt(-d1n / d3n))
    out.append(claim(
        "thesis:C.delta-wheels", "App. C, delta with H_t, H_f > 0",
        r"\delta = V^3(\frac{1}{c_w}\frac{H_f}{V}m_t\bar h_t + \frac{1}{c_w}\frac{H_fH_t}{V^2}) - "
        r"\frac{V}{c_w}F_{\bar zz}gm_t\bar h_t > 0",
        "", parts=(
            Part("the expression", "holds" if dw_ok else "wrong",
                 "exact: equals d1 V + d3 V^3 of derive.charpoly with lam = c = 0, d = 0, the "
                 "wheels' spin inertias kept"),
            Part("F_{zbar z}", "notation" if (dw_ok and dl_bad) else "holds",
                 "for the defined F_{zbar zbar} (see thesis:C.alpha), the value unchanged"),
            Part("'> 0'", "needs-assumption" if (d1n < 0 < d3n) else "holds",
                 f"unqualified in App. C, but false at low speed: delta = V (d1 + d3 V^2) with "
                 f"d1 < 0 < d3, so delta > 0 only for V^2 > -d1/d3; for the benchmark made "
                 f"primitive with its wheels delta > 0 only for V > {vstar:.4f} m/s (delta < 0 "
                 f"below). Ch. 3.2 qualifies it ('delta becomes positive for large speeds', the "
                 f"conditions 'verified for suitable speeds V'), leaving the speed open")),
        correct=sp.latex(pz.C_delta_wheels.xreplace(pz.READING)) + r" > 0 \iff V^2 > \frac{g\, m_t "
        r"\bar h_t F_{\bar z\bar z}}{\frac{H_f}{V}(m_t \bar h_t + \frac{H_t}{V})}",
        sympy_form=str(pz.C_delta_wheels.xreplace(pz.READING)), test="test_appendix_C_primitive"))
    eps_w = ours_at("e0", prim_w) + ours_at("e2", prim_w) * v**2
    out.append(claim(
        "thesis:C.epsilon-wheels", "App. C, epsilon with H_t, H_f > 0", r"\epsilon = 0",
        "holds" if zero(eps_w) else "wrong", test="test_appendix_C_primitive",
        note="Exact: e0 = e2 = 0 of derive.charpoly with lam = c = 0, d = 0 and the wheels' spin "
             "inertias kept."))
    out.append(Claim(
        id="thesis:C.delta-corrects-hand", source=SOURCE, where="App. C, footnote 1",
        statement="\"The expression given here for delta corrects the one in [4], p. 106.\"",
        verdict="unverifiable", correct="", test=TESTS + "test_unverifiable_references",
        note="Hand's thesis [4] is not available; the printed delta itself: thesis:C.delta."))
    # ch. 3.2 statements
    out.append(claim(
        "thesis:3.2-primitive-signs", "ch. 3.2",
        "For the primitive model alpha, beta > 0, delta < 0, epsilon = 0 for all values of the speed; "
        "with H_t, H_f > 0: alpha, beta > 0, epsilon = 0 (conditions verified numerically in [4] 'for "
        "suitable speeds V and typical values of the masses').",
        "", test="test_appendix_C_primitive", parts=(
            Part("alpha > 0", "holds", "every primitive bicycle (thesis:C.alpha)"),
            Part("beta > 0", "needs-assumption" if b_cex < 0 < b_bench else "holds",
                 f"only for suitable parameters, as the thesis itself says ('typical values of the "
                 f"masses'): b1 = {fmt(b_bench)} for the benchmark made primitive, "
                 f"b1 = {fmt(b_cex)} for the counterexample of thesis:C.beta"),
            Part("delta < 0", "holds" if dl_ok else "wrong",
                 "every primitive bicycle at V > 0 (thesis:C.delta)"),
            Part("epsilon = 0, with and without the wheels' spin",
                 "holds" if (ep_ok and zero(eps_w)) else "wrong",
                 "exact (thesis:C.epsilon, thesis:C.epsilon-wheels)"))))
    out.append(claim(
        "thesis:3.2-never-stable", "ch. 3.2", "\"Therefore this model is never stable.\"",
        "holds" if ep_ok else "wrong", test="test_appendix_C_primitive",
        note="epsilon = 0 identically (exact), so s = 0 is a root at every speed and the motion is "
             "never asymptotically stable, whatever the signs of beta and delta."))
    out.append(claim(
        "thesis:3.2-delta-wheels", "ch. 3.2",
        "With H_t, H_f > 0, \"delta becomes positive for large speeds, but since epsilon stays zero, "
        "the model is not stable.\"",
        "holds" if (dw_ok and d3n > 0 and zero(eps_w)) else "wrong",
        test="test_appendix_C_primitive",
        note=f"d3 = (H_f/V)(m_t h_t + H_t/V)/c_w > 0 (exact form, thesis:C.delta-wheels), so delta > 0 "
             f"above a speed ({vstar:.4f} m/s for the benchmark made primitive with its wheels); "
             f"epsilon = 0 identically."))
    out.append(epsilon_positive_claim())
    return out


def beta_counterexample():
    """A primitive bicycle (lam = c = 0, d = 0, no spin) with a physical front frame and b1 < 0:
    the benchmark with a slender-rod front frame tilted from the vertical, exact rationals."""
    pt = made(primitive())
    tt = sp.Rational(1, 40)
    s_, c_ = 2 * tt / (1 + tt**2), (1 - tt**2) / (1 + tt**2)
    inertia = sp.Rational(3, 10)
    pt.update({B["IHxx"]: inertia * c_**2, B["IHzz"]: inertia * s_**2, B["IHxz"]: inertia * s_ * c_,
               B["IHyy"]: inertia, B["IFxx"]: sp.Rational(1, 1000)})
    return pt


def epsilon_positive_claim():
    """ch. 3.2: epsilon > 0 'with steer tilt lambda (positive or negative), with c_f != 0, or d != 0'."""
    lin, coef = ours()
    base = made(primitive(with_wheels=True))
    e0, e2 = coef["e0"], coef["e2"]
    hp = hand._cached_parameters()
    w_ = base[B["w"]]
    cases = {}
    lam_t = sp.pi / 10
    for label, upd in (("lambda > 0", {B["lam"]: lam_t}), ("lambda < 0", {B["lam"]: -lam_t}),
                       ("c_f > 0", {B["c"]: sp.Rational(8, 100)}), ("c_f < 0", {B["c"]: -sp.Rational(8, 100)}),
                       ("d > 0", {B["xH"]: w_ + sp.Rational(5, 100)}),
                       ("d < 0", {B["xH"]: w_ - sp.Rational(5, 100)}),
                       ("c_f > 0, d = 0", {B["c"]: sp.Rational(8, 100)}),
                       ("c_f < 0, d = 0", {B["c"]: -sp.Rational(8, 100)})):
        pt = {**base, **upd}
        if label.endswith("d = 0"):
            # the other reading of 'c_f != 0': the front mass centre moved with the axis, so that
            # d = x_A - w - c stays 0 (lam = 0): x_A = w + c, by moving the front frame's xH
            mH, mF = pt[B["mH"]], pt[B["mF"]]
            pt[B["xH"]] = ((w_ + upd[B["c"]]) * (mH + mF) - w_ * mF) / mH
        # hold the other two of (lambda, c_f, d) at zero: for lambda != 0 keep d = 0 by moving xH
        if B["lam"] in upd:
            lam_v = upd[B["lam"]]
            # d = uA = (xA - w - c) cos lam - zA sin lam = 0  ->  xA = w + zA tan lam
            mH, mF, zH, rF = pt[B["mH"]], pt[B["mF"]], pt[B["zH"]], pt[B["rF"]]
            zA = (zH * mH - rF * mF) / (mH + mF)
            xA = w_ + zA * sp.tan(lam_v)
            pt[B["xH"]] = (xA * (mH + mF) - w_ * mF) / mH
        d_v = num(hp[pz.d], pt)
        cf_v = num(hp[pz.c_f], pt)
        e0n, e2n = num(e0, pt), num(e2, pt)
        if abs(e0n) < 1e-12 * abs(e2n):    # e0 = g^2 nu (m_t h_t sin(lam) - nu) = 0 when nu = 0
            e0n = 0.0
        pos = e2n > 0 or e0n > 0          # epsilon(V) = e0 + e2 V^2 positive for some V > 0
        vth = float(np.sqrt(-e0n / e2n)) if (e2n > 0 and e0n < 0) else None
        cases[label] = dict(d=d_v, c_f=cf_v, e0=e0n, e2=e2n, positive=pos, threshold=vth)
    parts_wrong = not cases["lambda > 0"]["positive"] and cases["lambda < 0"]["positive"]
    signs_matter = all(not cases[f"{x} < 0{r}"]["positive"] and cases[f"{x} > 0{r}"]["positive"]
                       for x, r in (("c_f", ""), ("c_f", ", d = 0"), ("d", "")))
    verdict = "wrong" if parts_wrong else ("needs-assumption" if signs_matter else "holds")

    def desc(label):
        c = cases[label]
        held = f" (d = {fmt(c['d'], 3)} m)" if label in ("c_f > 0", "c_f < 0") else ""
        if not c["positive"]:
            return (f"{label}{held}: epsilon < 0 at every V > 0 (e0 = {c['e0']:.4g}, "
                    f"e2 = {c['e2']:.4g})")
        if c["threshold"]:
            return f"{label}{held}: epsilon > 0 for V > {c['threshold']:.4f} m/s"
        return f"{label}{held}: epsilon > 0 at every V > 0"
    first = ("lambda > 0", "lambda < 0", "c_f > 0", "c_f < 0", "d > 0", "d < 0")
    other = ("c_f > 0, d = 0", "c_f < 0, d = 0")
    return claim(
        "thesis:3.2-epsilon-positive", "ch. 3.2, last paragraph",
        "\"In [4] one finds that epsilon becomes positive, for example, with a steer-axis tilt lambda "
        "(positive or negative), with c_f != 0, or by moving the front mass centre off the steer axis, "
        "d != 0.\"",
        verdict,
        correct=r"\epsilon = e_0 + e_2 V^2 > 0 \text{ (for large } V\text{) with only } \lambda < 0,"
                r"\ \text{or only } c_f \bar l_t > 0,\ \text{or only } d > 0",
        test="test_section32_epsilon_positive",
        note="From the primitive bicycle with wheels (lambda = c_f = d = 0, epsilon = 0: the "
             "benchmark's masses and wheels with lam = c = 0 and the front frame's mass centre at "
             "xH = w), one of the geometry parameters changed at a time, on derive.charpoly's "
             "e0 + e2 V^2. The cases: lambda: lam = +-pi/10 with c = 0 and xH moved so that d "
             "stays 0; c_f: trail c = +-0.08 m with lam = 0 and the front mass centre kept at x = w "
             "(xH = w), so that d = x_A - w - c = -c moves with it (c_f and d change together); d: "
             "xH = w +-0.05 m with lam = c = 0. Results: " + "; ".join(desc(k) for k in first)
             + ". The other reading of the c_f cases, c_f alone with the front mass centre moved "
             "with the steer axis (x_A = w + c, so d = 0): " + "; ".join(desc(k) for k in other)
             + ". By App. B's own expansion: lambda alone gives epsilon = -V^2 g (cos lambda sin lambda"
             " / c_w) m_t h_t H_f/V, negative for lambda > 0; c_f alone (d = 0) gives e0 = -g^2 (c_f/c_w)^2 "
             "m_t^2 l_t^2 < 0, e2 = g (c_f/c_w^2) H_t/V m_t l_t; d alone e2 = g H_t/V m_f d / c_w, while e0 < 0. So a positive tilt (the usual "
             "one) alone does not make epsilon positive, and c_f, d must be positive (front contact "
             "behind the axis, front mass centre ahead of it).")


def _footnote():
    """The footnote of ch. 3.2."""
    return [Claim(
        id="thesis:3.2-footnote-p", source=SOURCE, where="ch. 3.2, footnote 1",
        statement="\"In the program used in [4] to check the stability conditions, V is replaced by "
                  "V p with p = 5280 * 12 / 3600.\"",
        verdict="unverifiable", correct="", sympy=str(pz.p_footnote),
        test=TESTS + "test_unverifiable_references",
        note=f"p = {pz.p_footnote} = {float(pz.p_footnote)}: miles per hour to inches per second "
             "(5280 ft/mile, 12 in/ft, 3600 s/h). What [4]'s program did cannot be checked here.")]


def claims():
    """The claims of App. C and ch. 3.2, in ledger order."""
    return _appendix_c() + _footnote()
