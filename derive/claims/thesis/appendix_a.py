"""App. A of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the matrices M, C, K and the definitions of T, F', F'' and nu, mapped
to the benchmark parameters by derive.hand and compared exactly with derive.linearize."""

import sympy as sp

from ... import hand
from ...references import pozza2009 as pz
from .checks import zero
from .ledger import claim
from .reference import ours


def claims():
    """The claims of App. A, in ledger order."""
    out = []
    lin, coef = ours()
    Mb, Cb, Kb = hand.benchmark_matrices(lin)
    hp = hand._cached_parameters()
    results = {}
    for name, printed, theirs in (("M", pz.M, Mb), ("C", pz.C, Cb), ("K", pz.K, Kb)):
        mapped = hand.to_benchmark(printed)
        results[name] = all(zero(mapped[i] - theirs[i]) for i in range(4))
    out.append(claim(
        "thesis:A.M", "App. A, matrix M",
        r"M = \begin{pmatrix} T_{yy} & F'_{\lambda y} + \frac{c_f}{c_w} T_{yz} \\ F'_{\lambda y} + "
        r"\frac{c_f}{c_w} T_{yz} & F'_{\lambda\lambda} + 2\frac{c_f}{c_w} F''_{\lambda z} + "
        r"\frac{c_f^2}{c_w^2} T_{zz} \end{pmatrix}",
        "holds" if results["M"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: with Hand's parameters from derive.hand (frames, parallel-axis theorem, steer "
             "axis) M equals S M S of derive.linearize, S = diag(1, -1) (chi = phi, psi = -delta)."))
    out.append(claim(
        "thesis:A.C", "App. A, matrix C and the definition of H_f, H_r, H_t",
        r"C = \begin{pmatrix} 0 & -(H_f\cos\lambda + \frac{c_f}{c_w}H_t) + V(T_{yz}\frac{\cos\lambda}"
        r"{c_w} - \frac{c_f}{c_w} m_t\bar h_t) \\ H_f\cos\lambda + \frac{c_f}{c_w}H_t & V(\frac{\cos"
        r"\lambda}{c_w}(F''_{\lambda z} + \frac{c_f}{c_w}T_{zz}) + \frac{c_f}{c_w}\nu)\end{pmatrix}; "
        r"H_f = C_f\dot\phi_f, H_r = C_r\dot\phi_r, H_t = H_f + H_r, functions of V",
        "holds" if results["C"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: equals S (v C1) S of derive.linearize with H_f = IFyy v / rF, H_r = IRyy v / rR "
             "(C_f, C_r the wheels' axial moments, phidot = V / a at the steady motion), so C = V C1 "
             "with the spin terms proportional to V."))
    out.append(claim(
        "thesis:A.K", "App. A, matrix K",
        r"K = \begin{pmatrix} -g m_t\bar h_t & g\nu - H_t V\frac{\cos\lambda}{c_w} - V^2\frac{\cos"
        r"\lambda}{c_w} m_t\bar h_t \\ g\nu & -g\nu\sin\lambda + V H_f\sin\lambda\frac{\cos\lambda}"
        r"{c_w} + V^2\frac{\cos\lambda}{c_w}\nu \end{pmatrix}",
        "holds" if results["K"] else "wrong", test="test_appendix_A_matrices",
        note="Exact: equals S (g K0 + v^2 K2) S of derive.linearize (H_t V and V H_f are the "
             "gyroscopic parts of v^2 K2)."))
    tdefs = {k: pz.DEFINITIONS[k] for k in (pz.T_yy, pz.T_yz, pz.T_zz)}
    t_ok = all(zero(hand.to_benchmark(df) - hp[k]) for k, df in tdefs.items())
    out.append(claim(
        "thesis:A.T", "App. A, second bullet",
        r"T_{yy} = m_r\bar h_r^2 + R_{\bar y\bar y} + m_f\bar h_f^2 + F_{\bar y\bar y},\ T_{yz} = "
        r"-m_r\bar h_r\bar l_r + R_{\bar y\bar z} - m_f\bar h_f(c_w + \bar l_f) + F_{\bar y\bar z},\ "
        r"T_{zz} = m_r\bar l_r^2 + R_{\bar z\bar z} + m_f(c_w + \bar l_f)^2 + F_{\bar z\bar z}: the "
        r"inertia components about the rear contact in x_r y_r z_r",
        "holds" if t_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: equal to the components of the whole bicycle's inertia tensor about the rear "
             "contact in Hand's axes, computed in derive.hand from the four bodies (rotation to "
             "Hand's axes, parallel-axis theorem); the products are tensor components "
             "(T_yz = -int y z dm)."))
    fll_ok = zero(hand.to_benchmark(pz.F_ll_def) - hp[pz.F_ll])
    out.append(claim(
        "thesis:A.F-lambda-lambda", "App. A, third bullet",
        r"F'_{\lambda\lambda} = m_f d^2 + F_{\bar y\bar y}\sin^2\lambda - F_{\bar y\bar z}\sin 2\lambda "
        r"+ F_{\bar z\bar z}\cos^2\lambda, the front system's moment of inertia about the steer axis",
        "holds" if fll_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: equals n . I_S . n (front system's tensor about a point of the steer axis, n the "
             "axis' unit vector) computed in derive.hand."))
    for key, id_, where, defn, text, about in (
            (pz.F_ly, "thesis:A.F-lambda-y", "App. A, fourth bullet", pz.F_ly_def,
             r"F'_{\lambda y} = -m_f\bar h_f d - F_{\bar y y}\sin\lambda + F_{\bar y z}\cos\lambda, "
             r"the steer torque needed to roll the bicycle, from the front inertia tensor about the "
             r"intersection of the steer axis with the ground",
             "n . I_S . y_r about the axis' ground point S"),
            (pz.F_lz, "thesis:A.F-lambda-z", "App. A, fifth bullet", pz.F_lz_def,
             r"F''_{\lambda z} = m_f(c_w + \bar l_f)d - F_{\bar y z}\sin\lambda + F_{\bar z z}\cos"
             r"\lambda, the steer torque due to the yaw acceleration, from the front inertia tensor "
             r"about the intersection of the steer axis with the vertical through the rear contact",
             "n . I_Q . z_r about the point Q of the axis above the rear contact")):
        literal = hand.to_benchmark(defn, reading=False)
        literal_unmapped = any(sym in literal.free_symbols for sym in pz.READING)
        read_ok = zero(hand.to_benchmark(defn) - hp[key])
        # undefined single-barred symbols, the defined ones evidently meant: the value is kept
        verdict = "notation" if (literal_unmapped and read_ok) else ("holds" if read_ok else "wrong")
        out.append(claim(
            id_, where, text, verdict,
            correct=sp.latex(defn.xreplace(pz.READING)), sympy_form=str(defn.xreplace(pz.READING)),
            test="test_appendix_A_definitions",
            note=f"Printed with single-barred components (F_{{ybar y}}, F_{{ybar z}}, F_{{zbar z}}), "
                 f"which the thesis does not define; read as the defined F_{{ybar ybar}}, F_{{ybar "
                 f"zbar}}, F_{{zbar zbar}} (parallel axes, about the mass centre) it is exact: equal "
                 f"to {about}, computed in derive.hand. The value is unchanged under that reading, "
                 f"hence notation, not typo. The notation may come from the rendering of the "
                 f"document."))
    nu_ok = zero(hand.to_benchmark(pz.nu_def) + lin["K0"][0, 1])
    out.append(claim(
        "thesis:A.nu", "App. A, last bullet", r"\nu = m_f d + \frac{c_f}{c_w} m_t \bar l_t",
        "holds" if nu_ok else "wrong", test="test_appendix_A_definitions",
        note="Exact: nu = -K0[0,1] of derive.linearize (the benchmark's S_A = m_A u_A + mu m_T x_T), "
             "with d = u_A, c_f / c_w = c cos(lam) / w, l_t = x_T."))
    return out
