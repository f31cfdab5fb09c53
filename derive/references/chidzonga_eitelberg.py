"""Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle stabilization":
eqs. (1)-(27) and the Appendix transcribed EXACTLY as printed, misprints included.

Used only by ``derive.claims.paper`` to check them against ``derive.models.plant``. Symbols are those
of ``derive.models.plant`` where the paper's symbol means the same thing (M, a, b, l, g, J, c1, c2,
tau1, tau2, theta, phi, v_r); the paper's own shorthands (x1..x4, omega0, mu, the Laplace
variable s, the controller gains) are defined here. Where the paper writes a derivative inside
an expression, as in ``(x3')`` of (9b), it is the symbol ``x3_d``.
"""

import sympy as sp
import sympy.physics.mechanics as me

from ..models import plant as _p

M, a, b, l, g, J, c1, c2, tau1, tau2 = _p.SYMBOLS
t = me.dynamicsymbols._t
s = sp.Symbol("s")                                    # Laplace variable
x1, x2, x3, x4 = X = sp.symbols("x1 x2 x3 x4", real=True)
x3_d, x4_d = sp.symbols("x3_d x4_d", real=True)      # the paper's (x3'), (x4') in (9b)
x1e, x3e, x4e = sp.symbols("x1e x3e x4e", real=True)
theta_e, phi_e, v_re = sp.symbols("theta_e phi_e v_re", real=True)
v_m1, v_m2 = _p.INPUT
omega0, mu = sp.symbols("omega0 mu", positive=True)
k, k_v, omega_c, omega_cv = sp.symbols("k k_v omega_c omega_cv", real=True)
psi, beta, v, v_f, r = sp.symbols("psi beta v v_f r", real=True)
x_r, y_r, x_f, y_f = me.dynamicsymbols("x_r y_r x_f y_f")
theta_t, phi_t, v_r_t, psi_t = me.dynamicsymbols("theta phi v_r psi")


def eq1():
    """(1): (i, j) components of V_f, V and V_r, with v_f = |V_f|, v = |V|, v_r = |V_r|."""
    v_r = _p.v_r
    phi = _p.phi
    return {"V_f": (v_f * sp.cos(psi + phi), v_f * sp.sin(psi + phi)),
            "V": (v * sp.cos(psi + beta), v * sp.sin(psi + beta)),
            "V_r": (v_r * sp.cos(psi), v_r * sp.sin(psi)),
            "speed_definition": "v_r = |V_r|"}


def eq2():
    """(2): no side slip at the rear contact A, = 0."""
    return x_r.diff(t) * sp.sin(psi_t) - y_r.diff(t) * sp.cos(psi_t)


def eq3():
    """(3): no side slip at the front contact B, = 0."""
    return x_f.diff(t) * sp.sin(psi_t + phi_t) - y_f.diff(t) * sp.cos(psi_t + phi_t)


def eq4():
    """(4): the two expressions of psi'."""
    return {"steer": _p.v_r / b * sp.tan(_p.phi), "cg": _p.v_r / a * sp.tan(beta)}


def eq5():
    """(5): v_perp = v sin(beta) or v_perp = (a/b) v_r tan(phi)."""
    return {"beta": v * sp.sin(beta), "steer": a / b * _p.v_r * sp.tan(_p.phi)}


def eq6():
    """(6): (lhs, rhs) of M v^2 / r cos(beta) = M v_r^2 / b tan(phi)."""
    return M * v**2 / r * sp.cos(beta), M * _p.v_r**2 / b * sp.tan(_p.phi)


def eq7():
    """(7): theta'' in dynamicsymbols theta(t), phi(t), v_r(t)."""
    return (M * g * l / J * sp.sin(theta_t)
            + M * l / J * (v_r_t**2 / b * sp.tan(phi_t)
                           + a / b * sp.Derivative(v_r_t * sp.tan(phi_t), t)) * sp.cos(theta_t))


#: The remark under (7): "For nearly rectilinear motion s_theta ~ 1, c_theta ~ 1 and
#: t_phi ~ phi", as (expression, printed approximation) pairs.
SMALL_ANGLE_REMARK = ((sp.sin(_p.theta), sp.Integer(1)), (sp.cos(_p.theta), sp.Integer(1)),
                      (sp.tan(_p.phi), _p.phi))


def eq8():
    """(8): (P_phi, P_v) as the transfer functions phi / v_m1 and v_r / v_m2."""
    return c1 / (s * tau1 + 1), c2 / (s * tau2 + 1)


def eq9a():
    """(9a): state and input vectors."""
    return ((theta_t, theta_t.diff(t), phi_t, v_r_t), (v_m1, v_m2))


def eq9b():
    """(9b): [x1', x2', x3', x4'] as printed, with mu = a/(b g), omega0^2 = M g l / J; x2' has
    the printed "x4 / c_2^2 (x3')" (c_2 the motor gain symbol) and the derivatives (x3'),
    (x4') as symbols x3_d, x4_d."""
    f2 = (omega0**2 * sp.sin(x1)
          + mu * omega0**2 * (x4**2 / a * sp.tan(x3) + x4 / c2**2 * x3_d
                              + sp.tan(x3) * x4_d) * sp.cos(x1))
    return {"f": [x2, f2, -x3 / tau1 + c1 / tau1 * v_m1, -x4 / tau2 + c2 / tau2 * v_m2],
            "mu": a / (b * g), "omega0_squared": M * g * l / J}


def eq10():
    """(10): equilibrium condition, = 0."""
    return g * sp.tan(theta_e) + v_re**2 * sp.tan(phi_e) / b


def eq11():
    """(11): output row C of Delta y = C Delta x."""
    return sp.Matrix([[1, 0, 0, 0]])


def eq12():
    """(12): J(x_e) and J(u_e) as printed (three rows each; a_i, b_i' for the f2 row)."""
    a1_, a2_, a3_, a4_ = sp.symbols("a1 a2 a3 a4")
    b1p, b2p = sp.symbols("b1p b2p")
    Jx = sp.Matrix([[a1_, a2_, a3_, a4_], [0, 0, -1 / tau2, 0], [0, 0, 0, -1 / tau1]])
    Ju = sp.Matrix([[b1p, b2p], [c1 / tau1, 0], [0, c2 / tau2]])
    return Jx, Ju


def eq13():
    """(13): a1 = df2/dx1 at x_e."""
    return omega0**2 * (sp.cos(theta_e) - mu * v_re**2 / a * sp.tan(phi_e) * sp.sin(theta_e))


def eq14():
    """(14): b1' = df2/du1 at x_e (c_x = cos x)."""
    return mu * omega0**2 * x4e / sp.cos(x3e)**2 * c1 / tau1 * sp.cos(x1e)


def eq15():
    """(15): b2' = df2/du2 at x_e."""
    return mu * omega0**2 * c2 / tau2 * sp.cos(x1e) * sp.tan(x3e)


def b_scaled(b1p, b2p):
    """Text under (15): b2 = tau2 c2^-1 b2', b1 = tau1 c1^-1 b1'."""
    return tau1 / c1 * b1p, tau2 / c2 * b2p


def eq16(b1_, b2_, a1_):
    """(16): (Delta theta / Delta U1, Delta theta / Delta U2)."""
    return (b1_ * (s + v_re / a) / (s**2 - a1_) * c1 / (s * tau1 + 1),
            b2_ * (s + 2 * v_re / a) / (s**2 - a1_) * c2 / (s * tau2 + 1))


def eq17(G_v, P_v):
    return G_v * P_v


def eq18(G_2theta, P_v, b2_, P_theta):
    """(18): (L_2theta, P_2theta)."""
    P_2theta = s * b2_ * P_theta
    return G_2theta * P_v * P_2theta, P_2theta


def eq19(L_v, L_2theta):
    return L_v / (1 + L_2theta)


#: Sec. 4.2: nominal values, and "Hence omega0 ~ 3 and b2 = +-0.05".
NOMINAL = {"M": 75, "a": sp.Rational(1, 2), "b": sp.Rational(6, 5), "l": 1,
           "g": sp.Rational(981, 100), "c1": sp.Rational(2, 25), "c2": sp.Rational(7, 10)}
OMEGA0 = 3
B2 = sp.Rational(5, 100)        # b2 = +-0.05


def eq20():
    """(20): P_2theta(s)."""
    return -sp.Rational(5, 100) * s / ((1 + s / 3) * (1 - s / 3))


def G_2theta_form():
    """Sec. 4.2: G_2theta(s) = k (1 + omega_c / s), omega_c = 3."""
    return k * (1 + omega_c / s), {omega_c: 3}


def eq21():
    """(21): L_2theta(s)."""
    return -sp.Rational(15, 100) * k * c2 / (1 - s / 3)


#: "L_2theta is closed loop stable provided 0.015 k c2 > 1": the expression that must be > 1.
STABILITY_CONDITION = sp.Rational(15, 1000) * k * c2
#: "If 0.15 k c2 = 3 then k = 31".
K_RULE = (sp.Rational(15, 100) * k * c2, 3)
K_VALUE = 31


def eq22():
    return 31 * (1 + 3 / s)


def G_v_form():
    """Sec. 4.3: G_v = k_v (1 + omega_cv / s), omega_cv = 6, k_v = -1/(3 c2)."""
    return k_v * (1 + omega_cv / s), {omega_cv: 6, k_v: -1 / (3 * c2)}


def eq23():
    return (1 - s / 3) / s


def eq24():
    return -(3 * c2)**-1 * (1 + 6 / s)


#: "Overall system gain crossover frequency is limited to 1.5 rad/s."
CROSSOVER = sp.Rational(3, 2)
#: Fig. 8 / Sec. 4.3: "tilt can be stabilized when v_re = 0 and |Delta v_r| < 0.1"; "fail
#: when |Delta v_r| >= 0.4"; phi_re = pi/4, speed reference switched between +-0.05 m/s.
FIG8 = {"stable_below": sp.Rational(1, 10), "fails_from": sp.Rational(4, 10),
        "phi_re": sp.pi / 4, "reference": sp.Rational(5, 100)}


def eq25():
    """(25): (theta'', u(t), u3) with u3 and v_r as dynamicsymbols."""
    u3 = v_r_t * sp.tan(phi_t)
    u = v_r_t * u3 + a * u3.diff(t)
    return g / l * theta_t + u / (b * l), u, u3


def eq26():
    """(26): theta(s) / u3(s) at constant speed v_r."""
    vr = _p.v_r
    return vr / 9 * (1 + s * a / vr) / ((1 + s / 3) * (1 - s / 3))


def eq27():
    """(27): G_phi(s)."""
    return -k * (1 + s / 3) / (1 + s / 30)


#: Sec. 5: gain 2.3; "The system is stable for v_r > 0"; "the pole-zero dipole is at s = 3 and
#: s = v_re/a" ("From Eq. (27)").
SEC5_GAIN = sp.Rational(23, 10)
DIPOLE = (3, v_re / a)


# -- Appendix ---------------------------------------------------------------------------------

def appendix_a3():
    return mu * omega0**2 * (x4e**2 / a - x4e / tau1) * sp.cos(x1e) / sp.cos(x3e)**2


def appendix_a4():
    return mu * omega0**2 * (2 * x4e / a - 1 / tau2) * sp.tan(x3e) * sp.cos(x1e)


def appendix_matrix():
    """(A, B) of the Appendix state equation, as printed."""
    a1_, a3_, a4_, b1_, b2_ = sp.symbols("a1 a3 a4 b1 b2")
    A = sp.Matrix([[0, 1, 0, 0], [a1_, 0, a3_, a4_], [0, 0, -1 / tau2, 0], [0, 0, 0, -1 / tau1]])
    B = sp.Matrix([[0, 0], [b1_, b2_], [c1 / tau1, 0], [0, c2 / tau2]])
    return A, B


def appendix_transfer_function(b1_, b2_, a1_, z1_, z2_):
    """(Delta theta / Delta U1, Delta theta / Delta U2) of the Appendix."""
    return (b1_ * (s + z1_) / (s**2 - a1_) / (s + 1 / tau1),
            b2_ * (s + z2_) / (s**2 - a1_) / (s + 1 / tau2))


def appendix_zeros(b1_, b2_, a3_, a4_):
    """(z1, z2) as printed: (formula, printed value)."""
    return ((1 / tau1 + c1 * a3_ / (tau1 * b1_), v_re / a),
            (1 / tau2 + c2 * a4_ / (tau2 * b2_), 2 * v_re / a))
