"""App. B of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the coefficients alpha .. epsilon of the characteristic polynomial
and r4, r2, r0 of tilde Delta_4, mapped by derive.hand and compared exactly with
derive.charpoly."""

import sympy as sp

from ... import charpoly, hand
from ...references import pozza2009 as pz
from .. import Claim, Part
from .checks import hand_zero, zero
from .ledger import SOURCE, TESTS, claim, fmt
from .reference import benchmark_point, num, ours


MU = pz.c_f / pz.c_w


def _speed_scaled(expr):
    """H_f = h_f V, H_t = h_t V, H_r = h_r V (spin momenta are proportional to V)."""
    hf, ht, hr = sp.symbols("h_f h_t h_r", real=True)
    return expr.xreplace({pz.H_f: hf * pz.V, pz.H_t: ht * pz.V, pz.H_r: hr * pz.V})


def claims():
    """The claims of App. B, in ledger order."""
    out = []
    lin, coef = ours()
    # the App. A matrices in Hand's symbols (nu expanded, as App. B does)
    Mx, Cx, Kx = (m_.xreplace({pz.nu: pz.nu_def}) for m_ in (pz.M, pz.C, pz.K))
    thesis_coefs = charpoly.thesis_coefficients(Mx, Cx, Kx)

    def mapped_equal(printed, name):
        return zero(hand.to_benchmark(printed) - coef[name])

    pt = benchmark_point()
    # alpha
    a_ok = mapped_equal(pz.a0, "a0")
    out.append(claim(
        "thesis:B.alpha", "App. B, alpha",
        r"\alpha = \det M = a_0 = T_{yy}F'_{\lambda\lambda} - (F'_{\lambda y})^2 + 2\frac{c_f}{c_w}"
        r"(T_{yy}F''_{\lambda z} - T_{yz}F'_{\lambda y}) + (\frac{c_f}{c_w})^2(T_{yy}T_{zz} - T_{yz}^2)",
        "holds" if a_ok else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: mapped by derive.hand it equals a0 = det M of derive.charpoly "
             f"({fmt(num(coef['a0'], pt))} at the benchmark)."))
    b_ok = mapped_equal(pz.b1, "b1") and hand_zero(pz.beta - thesis_coefs[1])
    out.append(claim(
        "thesis:B.beta", "App. B, beta",
        r"\beta = M * C = b_1V = V[\frac{\cos\lambda}{c_w}(T_{yy}F''_{\lambda z} - T_{yz}F'_{\lambda y}) "
        r"+ \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(T_{yy}T_{zz} - T_{yz}^2) + \frac{c_f}{c_w}(T_{yy}m_f d "
        r"+ F'_{\lambda y}m_t\bar h_t) + (\frac{c_f}{c_w})^2(T_{yy}m_t\bar l_t + T_{yz}m_t\bar h_t)]",
        "holds" if b_ok else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: equals M * C of App. A in Hand's symbols (the spin terms cancel) and, mapped, b1 "
             f"of derive.charpoly ({fmt(num(coef['b1'], pt))} at the benchmark)."))
    # gamma
    c0_ok = mapped_equal(pz.c0, "c0")
    c2_read = pz.c2.xreplace(pz.READING)
    c2_literal_has_bad = any(s_ in pz.c2.free_symbols for s_ in (pz.h_t_nobar, pz.Tbar_yz))
    c2_read_ok = mapped_equal(c2_read, "c2")
    last = pz.H_t / pz.V * pz.m_t * pz.h_t + pz.H_f**2 / pz.V**2     # the printed last bracket
    assert c2_read.has(last)
    c2_fixed = c2_read.xreplace({last: pz.H_t / pz.V * pz.m_t * pz.h_t + pz.H_t**2 / pz.V**2})
    assert sp.expand(c2_fixed - (c2_read - MU**2 * pz.H_f**2 / pz.V**2
                                 + MU**2 * pz.H_t**2 / pz.V**2)) == 0
    c2_fixed_ok = mapped_equal(c2_fixed, "c2")
    diff = sp.factor(sp.expand(_speed_scaled(c2_read - c2_fixed)))
    hand_ok = hand_zero(pz.c0 + pz.V**2 * c2_fixed - thesis_coefs[2])
    c2_diff_num = num(hand.to_benchmark(c2_read) - coef["c2"], pt)
    c2_num = num(coef["c2"], pt)
    gamma_fixed = pz.c0 + pz.V**2 * c2_fixed
    parts = (
        Part("c0", "holds" if c0_ok else "wrong",
             f"exact, equals c0 of derive.charpoly ({fmt(num(coef['c0'], pt))} at the benchmark)"),
        Part("c2, 'm_t h_t T-bar_yz'",
             "notation" if (c2_literal_has_bad and c2_fixed_ok) else
             ("holds" if not c2_literal_has_bad else "wrong"),
             "the bar is moved from h_t to T_yz (neither h_t nor T-bar_yz is defined); read as the "
             "defined m_t h-bar_t T_yz, as the same product is printed in beta, the value is "
             "unchanged"),
        Part("c2, the last term (c_f/c_w)^2 H_f^2/V^2",
             "typo" if (not c2_read_ok and c2_fixed_ok and hand_ok) else
             ("holds" if c2_read_ok else "wrong"),
             f"det C gives (c_f/c_w)^2 H_t^2/V^2 (det C = (H_f cos(lam) + (c_f/c_w) H_t)^2 - ...): "
             f"printed minus correct c2 = {sp.sstr(diff)} (h = H/V), {c2_diff_num:.6g} kg^2 m^2 of "
             f"c2 = {fmt(c2_num)} at the benchmark ({abs(c2_diff_num) / c2_num:.1e} relative), so "
             f"the printed gamma is off by (c_f/c_w)^2 (H_f^2 - H_t^2) = {c2_diff_num:.6g} kg^2 m^2 "
             f"x V^2: a changed factor, the intent (det C) clear"),
    )
    out.append(claim(
        "thesis:B.gamma", "App. B, gamma",
        r"\gamma = M * K + \det C = c_0 + c_2V^2 = [\dots] + V^2[\frac{H_f^2}{V^2}\cos^2\lambda + \dots"
        r" + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(T_{yy}m_t\bar l_t + m_t h_t\bar T_{yz}) + "
        r"(\frac{c_f}{c_w})^2(\frac{H_t}{V}m_t\bar h_t + \frac{H_f^2}{V^2})]",
        "", correct=sp.latex(gamma_fixed), sympy_form=str(gamma_fixed),
        test="test_appendix_B_coefficients", parts=parts,
        note="With both parts of c2 fixed it is exact: equals M * K + det C of App. A in Hand's "
             "symbols and, mapped, c2 of derive.charpoly."))
    # delta
    d1_ok = mapped_equal(pz.d1, "d1")
    d3_ok = mapped_equal(pz.d3, "d3")
    dh_ok = hand_zero(pz.delta - thesis_coefs[3])
    out.append(claim(
        "thesis:B.delta", "App. B, delta",
        r"\delta = C * K = d_1V + d_3V^3 = V[\frac{\cos\lambda}{c_w}(-F''_{\lambda z}gm_t\bar h_t - "
        r"T_{yz}gm_fd) + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(-T_{zz}gm_t\bar h_t - T_{yz}gm_t\bar l_t)]"
        r" + V^3[\frac{H_f}{V}\frac{\cos\lambda}{c_w}m_t\bar h_t\cos\lambda + \frac{\cos\lambda}{c_w}"
        r"\cos\lambda\frac{H_fH_t}{V^2} + \frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(\frac{H_t^2}{V^2} + "
        r"\frac{H_t}{V}m_t\bar h_t)]",
        "holds" if (d1_ok and d3_ok and dh_ok) else "wrong", test="test_appendix_B_coefficients",
        note=f"Exact: d1, d3 equal those of derive.charpoly ({fmt(num(coef['d1'], pt))}, "
             f"{fmt(num(coef['d3'], pt))} at the benchmark) and C * K of App. A."))
    # epsilon
    e0_ok = mapped_equal(pz.e0, "e0")
    e2_ok = mapped_equal(pz.e2, "e2")
    star_kk = hand_zero(charpoly.star(Kx, Kx) - pz.epsilon)
    det_k = hand_zero(charpoly.det2(Kx) - pz.epsilon)
    parts = (
        Part("the label 'K * K'",
             "typo" if (det_k and not star_kk) else ("holds" if star_kk else "wrong"),
             "K * K is twice det K (ch. 3: det a = a * a / 2), and (3.5) defines epsilon = det K: "
             "a changed factor 2, the intent (det K) clear"),
        Part("the expansion e0 + e2 V^2", "holds" if (e0_ok and e2_ok and det_k) else "wrong",
             f"exact: it is det K, and e0, e2 equal those of derive.charpoly "
             f"({fmt(num(coef['e0'], pt))}, {fmt(num(coef['e2'], pt))} at the benchmark); no V^4 "
             f"term (det K2 = 0)"),
    )
    out.append(claim(
        "thesis:B.epsilon", "App. B, epsilon",
        r"\epsilon = K * K = e_0 + e_2V^2 = g^2[m_t\bar h_t\sin\lambda m_fd - m_f^2d^2 + \frac{c_f}{c_w}"
        r"(m_t^2\bar h_t\bar l_t\sin\lambda - 2m_fdm_t\bar l_t) - (\frac{c_f}{c_w})^2(m_t^2\bar l_t^2)] "
        r"+ V^2g[\frac{\cos\lambda}{c_w}(-m_t\bar h_t\frac{H_f}{V}\sin\lambda + \frac{H_t}{V}m_fd) + "
        r"\frac{\cos\lambda}{c_w}\frac{c_f}{c_w}(\frac{H_t}{V}m_t\bar l_t)]",
        "", correct=r"\epsilon = \det K = \tfrac{1}{2} K * K = " + sp.latex(pz.epsilon),
        sympy_form=str(pz.epsilon), test="test_appendix_B_coefficients", parts=parts))
    # r4, r2, r0
    sy = sp.symbols("a0 b1 c0 c2 d1 d3 e0 e2")
    printed_r = pz.hurwitz_r(*sy)
    V = pz.V
    pol = charpoly.polynomial_in_s(sy, v=V)
    d3_expr = sp.expand(charpoly.hurwitz_delta3(pol))
    printed_d3 = sp.expand(pol[1] * pol[2] * pol[3] - pol[0] * pol[3]**2 - pol[4] * pol[1]**2)
    fac_ok = (sp.expand(d3_expr - V**2 * (printed_r[0] * V**4 + printed_r[1] * V**2 + printed_r[2])) == 0
              and sp.expand(printed_d3 - d3_expr) == 0)
    ours_r = charpoly.hurwitz_coefficients(*sy)     # (r0, r2, r4)
    for idx, name, k in ((0, "r4", 2), (1, "r2", 1), (2, "r0", 0)):
        ok = fac_ok and sp.expand(printed_r[idx] - ours_r[k]) == 0
        txt = {"r4": r"r_4 = b_1c_2d_3 - a_0d_3^2",
               "r2": r"r_2 = b_1c_0d_3 + b_1c_2d_1 - 2a_0d_1d_3 - e_2b_1^2",
               "r0": r"r_0 = b_1c_0d_1 - a_0d_1^2 - e_0b_1^2"}[name]
        out.append(claim(
            f"thesis:B.{name}", f"App. B, {name}",
            r"\tilde\Delta_4 = \beta\gamma\delta - \alpha\delta^2 - \epsilon\beta^2 = V^2(r_4V^4 + "
            r"r_2V^2 + r_0),\ " + txt,
            "holds" if ok else "wrong", test="test_appendix_B_hurwitz",
            note=f"Exact for symbolic a0..e2: tilde Delta_4 of beta = b1 V, gamma = c0 + c2 V^2, delta = "
                 f"d1 V + d3 V^3, epsilon = e0 + e2 V^2 factors as printed (e4 = det K2 = 0), and {name} "
                 f"is derive.charpoly's ({fmt(num(coef[name], pt))} at the benchmark)."))
    out.append(Claim(
        id="thesis:B.r0-corrects-hand", source=SOURCE, where="App. B, footnote 2",
        statement="\"The expression found here for r_0 corrects (4.10) in [4]\" (Hand 1988).",
        verdict="unverifiable", correct="", test=TESTS + "test_unverifiable_references",
        note="Hand's thesis [4] is not available to this project; the printed r_0 itself holds "
             "(thesis:B.r0)."))
    return out
