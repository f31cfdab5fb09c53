"""Ch. 3 of Pozza (2009), "Dinamica della bicicletta" (printed forms: derive.references.pozza2009),
before ch. 3.1: the change of variables (3.1)-(3.2), the first-order system (3.3), the eigenvalue
equation (3.4), the * operator and the characteristic polynomial (3.5); symbolic, for generic 2 x 2
M, C, K."""

import sympy as sp

from ... import charpoly
from ...references import pozza2009 as pz
from .checks import generic_matrix
from .ledger import claim


def claims():
    """The claims of ch. 3 before ch. 3.1, in ledger order."""
    out = []
    t, Vs, a_r = sp.symbols("t V a_r", positive=True)
    xi = sp.Function("xi")(t)
    phi_r = xi + Vs / a_r * t             # inverse of xi = phi_r - V t / a_r
    chain = (sp.simplify(phi_r.diff(t, 2) - xi.diff(t, 2)) == 0
             and sp.simplify(phi_r.diff(t) - (xi.diff(t) + Vs / a_r)) == 0)
    for eq, text in (("(3.1)", r"\ddot\xi = g_1(z, \dot z, \dot\xi + V/a_r)"),
                     ("(3.2)", r"\ddot z = g_2(z, \dot z, \dot\xi + V/a_r)")):
        out.append(claim(
            f"thesis:{eq}", f"ch. 3, eq. {eq}",
            text + r", with \xi = \phi_r - \tfrac{V}{a_r} t; the steady motions become the equilibria "
            r"(z, \xi) = (0, \xi(0))",
            "holds" if chain else "wrong", test="test_chapter3_change_of_variables",
            note="Chain rule, symbolically: phi_r = xi + V t / a_r gives phi_r'' = xi'' and phi_r' = "
                 "xi' + V/a_r; that the right sides do not depend on xi itself is (2.3)-(2.4)."))
    M, C, K = generic_matrix("m"), generic_matrix("c"), generic_matrix("k")
    s = sp.Symbol("s")
    A = pz.first_order_matrix(M, C, K)
    Ap = pz.first_order_printed(M, C, K)
    direct = sp.expand((M * s**2 + C * s + K).det())
    charA = sp.expand(sp.cancel((s * sp.eye(4) - A).det() * M.det()))
    printed_differs = not (Ap - A).applyfunc(sp.cancel).is_zero_matrix
    a_right = sp.expand(charA - direct) == 0
    out.append(claim(
        "thesis:(3.3)", "ch. 3, before and at eq. (3.3)",
        r"\dot z = v,\ \dot v = -M^{-1} C z - M^{-1} K z, i.e. (\dot z, \dot v) = A (z, v) with "
        r"A = \begin{pmatrix} 0 & 1 \\ -M^{-1}K & -M^{-1}C \end{pmatrix}",
        "typo" if (printed_differs and a_right) else ("holds" if a_right else "wrong"),
        correct=r"\dot z = v,\quad \dot v = -M^{-1} C v - M^{-1} K z",
        test="test_chapter3_first_order_system",
        note="The first-order system is printed with C z where C v is meant; as printed it would be "
             "v' = -M^-1 (C + K) z, not the matrix A printed next to it. A itself is right: "
             "det M det(s 1 - A) = det(M s^2 + C s + K) for generic 2 x 2 M, C, K (symbolic)."))
    lam_ = sp.Symbol("lambda")
    Kt, Ct = -M.inv() * K, -M.inv() * C
    step1 = (M * (lam_**2 * sp.eye(2) - lam_ * Ct - Kt) - (M * lam_**2 + C * lam_ + K)).applyfunc(sp.cancel)
    out.append(claim(
        "thesis:3-eigenvalue-equation", "ch. 3, before (3.4)",
        r"With \tilde K = -M^{-1}K, \tilde C = -M^{-1}C, \lambda is an eigenvalue of A iff "
        r"\det(\lambda^2 1 - \lambda\tilde C - \tilde K) = 0, which, since \det M \ne 0, is "
        r"equivalent to \det(M\lambda^2 - \lambda M\tilde C - M\tilde K) = 0",
        "holds" if (step1.is_zero_matrix and a_right) else "wrong",
        test="test_chapter3_first_order_system",
        note="Symbolic, generic 2 x 2 matrices: M (lambda^2 1 - lambda C~ - K~) = M lambda^2 + "
             "lambda C + K, and det M det(s 1 - A) = det(M s^2 + C s + K)."))
    out.append(claim(
        "thesis:(3.4)", "ch. 3, eq. (3.4)",
        r"\lambda \text{ is an eigenvalue of } A \Leftrightarrow \det(M\lambda^2 + C\lambda + K) = 0",
        "holds" if a_right else "wrong", test="test_chapter3_first_order_system",
        note="det M det(s 1 - A) = det(M s^2 + C s + K) identically (generic M, C, K; det M != 0)."))
    a = generic_matrix("a")
    star_det = sp.expand(charpoly.star(a, a) / 2 - a.det()) == 0
    out.append(claim(
        "thesis:3-star-det", "ch. 3, after the definition of *",
        r"\det a = \tfrac{1}{2} a * a", "holds" if star_det else "wrong",
        test="test_chapter3_star_operator",
        note="Symbolic, generic 2 x 2 a (the operator as printed: a11 b22 + a22 b11 - a12 b21 - a21 b12)."))
    half = sp.Rational(1, 2)
    st = charpoly.star
    expansion = (half * st(M, M) * s**4 + half * st(M, C) * s**3 + half * st(M, K) * s**2
                 + half * st(C, M) * s**3 + half * st(C, C) * s**2 + half * st(C, K) * s
                 + half * st(K, M) * s**2 + half * st(K, C) * s + half * st(K, K))
    final = M.det() * s**4 + st(M, C) * s**3 + (st(M, K) + C.det()) * s**2 + st(K, C) * s + K.det()
    exp_ok = (sp.expand(expansion - direct) == 0 and sp.expand(final - direct) == 0)
    out.append(claim(
        "thesis:3-star-expansion", "ch. 3, before (3.5)",
        r"\det(M\lambda^2 + C\lambda + K) = \tfrac12 (M\lambda^2 + C\lambda + K) * (M\lambda^2 + "
        r"C\lambda + K) = \tfrac12 M*M\lambda^4 + \dots + \tfrac12 K*K = \det M\lambda^4 + (M*C)"
        r"\lambda^3 + (M*K + \det C)\lambda^2 + (K*C)\lambda + \det K",
        "holds" if exp_ok else "wrong", test="test_chapter3_star_operator",
        note="Symbolic, generic (not symmetric) 2 x 2 M, C, K; * is symmetric, so K*C = C*K."))
    alpha, beta, gamma, delta, eps = charpoly.thesis_coefficients(M, C, K)
    c35 = sp.expand(alpha * s**4 + beta * s**3 + gamma * s**2 + delta * s + eps - direct) == 0
    out.append(claim(
        "thesis:(3.5)", "ch. 3, eq. (3.5) and the definitions before it",
        r"\alpha\lambda^4 + \beta\lambda^3 + \gamma\lambda^2 + \delta\lambda + \epsilon = 0 with "
        r"\alpha = \det M, \beta = M*C, \gamma = M*K + \det C, \delta = K*C, \epsilon = \det K",
        "holds" if c35 else "wrong", test="test_chapter3_star_operator",
        note="Symbolic, generic 2 x 2 M, C, K (derive.charpoly.thesis_coefficients)."))
    return out
