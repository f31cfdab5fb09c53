"""The printed expressions of Pozza (2009), transcribed exactly as printed, in R. S. Hand's
parameterization.

R. Pozza (2009), "Dinamica della bicicletta", tesi di laurea, Universita di Padova (relatore
F. Fasso). Appendix A (the linearized matrices, after Hand), Appendix B (the coefficients of the
characteristic polynomial), Appendix C (the primitive bicycle), and the few formulas of ch. 3
that are printed with symbols of their own.

Rules of this module
--------------------
- One place per printed expression, each citing where it is printed.
- Misprints are kept. Symbols printed with inconsistent overbars (``F_{\\bar y y}`` beside the
  defined ``F_{\\bar y\\bar y}``, ``h_t`` and ``\\bar T_{yz}`` beside ``\\bar h_t`` and
  ``T_{yz}``) are separate symbols here; :data:`READING` says how each is read. Unbalanced
  brackets (App. C, beta) are kept as the printed text, with the readings spelled out.
- Nothing here is used to build kernels; ``derive.claims.thesis`` checks it against
  ``derive.linearize`` through the parameter mapping of ``derive.hand``.

Hand's symbols (ch. 1.2 and App. A): axes x_r y_r z_r at the rear contact with y_r forward
and z_r up; m_r, m_f, m_t masses of the rear system (frame, rider, rear wheel), of the front
system (fork, handlebar, front wheel) and of the whole; \\bar l, \\bar h horizontal distance and
height of mass centres (front: \\bar l_f measured from the front contact, as T_yz and T_zz show);
R, F inertia components of the rear and front systems about their own mass centres, T of the
whole about the rear contact; d, c, c_w, c_f, lambda the steer-axis geometry; H_f, H_r, H_t the
wheels' spin angular momenta; V the speed; g gravity.
"""

import sympy as sp


def _s(name):
    return sp.Symbol(name, real=True)


# -- primitive symbols (ch. 1.2, App. A) ---------------------------------------------------------
m_r, m_f, m_t = _s("m_r"), _s("m_f"), _s("m_t")
h_r, l_r = _s(r"\bar{h}_r"), _s(r"\bar{l}_r")
h_f, l_f = _s(r"\bar{h}_f"), _s(r"\bar{l}_f")
h_t, l_t = _s(r"\bar{h}_t"), _s(r"\bar{l}_t")
R_yy, R_yz, R_zz = _s(r"R_{\bar{y}\bar{y}}"), _s(r"R_{\bar{y}\bar{z}}"), _s(r"R_{\bar{z}\bar{z}}")
F_yy, F_yz, F_zz = _s(r"F_{\bar{y}\bar{y}}"), _s(r"F_{\bar{y}\bar{z}}"), _s(r"F_{\bar{z}\bar{z}}")
d, c, c_w, c_f = _s("d"), _s("c"), _s("c_w"), _s("c_f")
lam = _s(r"\lambda")
g, V = _s("g"), _s("V")
H_f, H_r, H_t = _s("H_f"), _s("H_r"), _s("H_t")
C_f, C_r = _s("C_f"), _s("C_r")              # wheel spin inertias (App. A, first bullet)
phid_f, phid_r = _s(r"\dot{\phi}_f"), _s(r"\dot{\phi}_r")
a_r, a_f = _s("a_r"), _s("a_f")              # wheel radii (ch. 1.3)

# -- composite symbols, defined in App. A ----------------------------------------------------------
T_yy, T_yz, T_zz = _s("T_{yy}"), _s("T_{yz}"), _s("T_{zz}")
F_ll = _s(r"F'_{\lambda\lambda}")
F_ly = _s(r"F'_{\lambda y}")
F_lz = _s(r"F''_{\lambda z}")
nu = _s(r"\nu")

# -- symbols as printed with inconsistent overbars ------------------------------------------------
F_ybar_y = _s(r"F_{\bar{y}y}")      # App. A (F'_ly), App. C (alpha, beta)
F_ybar_z = _s(r"F_{\bar{y}z}")      # App. A (F'_ly, F''_lz), App. C (alpha, beta)
F_zbar_z = _s(r"F_{\bar{z}z}")      # App. A (F''_lz), App. C (alpha, beta, delta)
R_ybar_y = _s(r"R_{\bar{y}y}")      # App. C (alpha, beta)
R_ybar_z = _s(r"R_{\bar{y}z}")      # App. C (beta)
h_t_nobar = _s("h_t")               # App. B (gamma): "m_t h_t \bar{T}_{yz}"
Tbar_yz = _s(r"\bar{T}_{yz}")       # App. B (gamma)

#: How the inconsistently barred symbols are read (the axes x y z and xbar ybar zbar are
#: parallel, the bar marks the mass centre as reference point; the defined symbols carry bars on
#: both indices).
READING = {
    F_ybar_y: F_yy, F_ybar_z: F_yz, F_zbar_z: F_zz,
    R_ybar_y: R_yy, R_ybar_z: R_yz,
    h_t_nobar: h_t, Tbar_yz: T_yz,
}

mu = c_f / c_w          # the ratio printed throughout as c_f / c_w (a shorthand here only)
sl, cl = sp.sin(lam), sp.cos(lam)

# == ch. 1.2 ========================================================================================
#: "La massa del sistema m_t = m_f + m_r"
m_t_def = m_f + m_r

# == App. A =========================================================================================
#: App. A, matrix M (rows/columns chi, psi)
M = sp.Matrix([
    [T_yy, F_ly + c_f / c_w * T_yz],
    [F_ly + c_f / c_w * T_yz, F_ll + 2 * c_f / c_w * F_lz + c_f**2 / c_w**2 * T_zz],
])

#: App. A, matrix C
C = sp.Matrix([
    [0, -(H_f * cl + c_f / c_w * H_t) + V * (T_yz * cl / c_w - c_f / c_w * m_t * h_t)],
    [(H_f * cl + c_f / c_w * H_t), V * (cl / c_w * (F_lz + c_f / c_w * T_zz) + c_f / c_w * nu)],
])

#: App. A, matrix K
K = sp.Matrix([
    [-g * m_t * h_t, g * nu - H_t * V * cl / c_w - V**2 * cl / c_w * m_t * h_t],
    [g * nu, -g * nu * sl + V * H_f * sl * cl / c_w + V**2 * cl / c_w * nu],
])

#: App. A, first bullet: "H_f = C_f phidot_f ... H_r = C_r phidot_r ... H_t = H_f + H_r"
H_f_def = C_f * phid_f
H_r_def = C_r * phid_r
H_t_def = H_f + H_r

#: App. A, second bullet: T_yy, T_yz, T_zz
T_yy_def = m_r * h_r**2 + R_yy + m_f * h_f**2 + F_yy
T_yz_def = -m_r * h_r * l_r + R_yz - m_f * h_f * (c_w + l_f) + F_yz
T_zz_def = m_r * l_r**2 + R_zz + m_f * (c_w + l_f)**2 + F_zz

#: App. A, third bullet: F'_{lambda lambda}
F_ll_def = m_f * d**2 + F_yy * sl**2 - F_yz * sp.sin(2 * lam) + F_zz * cl**2

#: App. A, fourth bullet: F'_{lambda y} (printed with F_{\bar y y}, F_{\bar y z})
F_ly_def = -m_f * h_f * d - F_ybar_y * sl + F_ybar_z * cl

#: App. A, fifth bullet: F''_{lambda z} (printed with F_{\bar y z}, F_{\bar z z})
F_lz_def = m_f * (c_w + l_f) * d - F_ybar_z * sl + F_zbar_z * cl

#: App. A, last bullet: nu
nu_def = m_f * d + c_f / c_w * m_t * l_t

#: All App. A definitions of composite symbols, as printed.
DEFINITIONS = {T_yy: T_yy_def, T_yz: T_yz_def, T_zz: T_zz_def,
               F_ll: F_ll_def, F_ly: F_ly_def, F_lz: F_lz_def, nu: nu_def}

# == ch. 3 ==========================================================================================
#: ch. 3 before (3.3): the first-order system as printed, "zdot = v, vdot = -M^-1 C z - M^-1 K z",
#: as the matrix acting on (z, v) (generic M, C, K passed in).
def first_order_printed(Mx, Cx, Kx):
    Minv = Mx.inv()
    top = sp.Matrix.hstack(sp.zeros(2), sp.eye(2))
    bottom = sp.Matrix.hstack(-Minv * Cx - Minv * Kx, sp.zeros(2))
    return sp.Matrix.vstack(top, bottom)


#: (3.3): "A = [[0, 1], [-M^-1 K, -M^-1 C]]"
def first_order_matrix(Mx, Cx, Kx):
    Minv = Mx.inv()
    return sp.Matrix.vstack(sp.Matrix.hstack(sp.zeros(2), sp.eye(2)),
                            sp.Matrix.hstack(-Minv * Kx, -Minv * Cx))


# == App. B =========================================================================================
#: App. B: alpha = det M = a_0
a0 = (T_yy * F_ll - F_ly**2 + 2 * c_f / c_w * (T_yy * F_lz - T_yz * F_ly)
      + (c_f / c_w)**2 * (T_yy * T_zz - T_yz**2))

#: App. B: beta = M * C = b_1 V, the bracket b_1
b1 = (cl / c_w * (T_yy * F_lz - T_yz * F_ly) + cl / c_w * c_f / c_w * (T_yy * T_zz - T_yz**2)
      + c_f / c_w * (T_yy * m_f * d + F_ly * m_t * h_t)
      + (c_f / c_w)**2 * (T_yy * m_t * l_t + T_yz * m_t * h_t))

#: App. B: gamma = M * K + det C = c_0 + c_2 V^2, first bracket c_0
c0 = (-F_ll * g * m_t * h_t - 2 * F_ly * g * m_f * d - T_yy * g * sl * m_f * d
      + c_f / c_w * (-2 * F_ly * g * m_t * l_t - 2 * T_yz * g * m_f * d - 2 * F_lz * g * m_t * h_t
                     - T_yy * g * m_t * l_t * sl)
      + (c_f / c_w)**2 * (-T_zz * g * m_t * h_t - 2 * T_yz * g * m_t * l_t))

#: App. B: the bracket c_2 multiplying V^2 in gamma (with "m_t h_t \bar{T}_{yz}" as printed)
c2 = (H_f**2 / V**2 * cl**2
      + cl / c_w * (m_f * d * T_yy + H_t / V * F_ly + F_ly * m_t * h_t - H_f / V * T_yz * cl
                    + H_f / V * T_yy * sl)
      + c_f / c_w * (2 * H_f * H_t / V**2 * cl + H_f / V * m_t * h_t * cl)
      + cl / c_w * c_f / c_w * (T_yy * m_t * l_t + m_t * h_t_nobar * Tbar_yz)
      + (c_f / c_w)**2 * (H_t / V * m_t * h_t + H_f**2 / V**2))

#: App. B: delta = C * K = d_1 V + d_3 V^3
d1 = (cl / c_w * (-F_lz * g * m_t * h_t - T_yz * g * m_f * d)
      + cl / c_w * c_f / c_w * (-T_zz * g * m_t * h_t - T_yz * g * m_t * l_t))
d3 = (H_f / V * cl / c_w * m_t * h_t * cl + cl / c_w * cl * H_f * H_t / V**2
      + cl / c_w * c_f / c_w * (H_t**2 / V**2 + H_t / V * m_t * h_t))

#: App. B: "epsilon = K * K = e_0 + e_2 V^2"
e0 = g**2 * (m_t * h_t * sl * m_f * d - m_f**2 * d**2
             + c_f / c_w * (m_t**2 * h_t * l_t * sl - 2 * m_f * d * m_t * l_t)
             - (c_f / c_w)**2 * (m_t**2 * l_t**2))
e2 = g * (cl / c_w * (-m_t * h_t * H_f / V * sl + H_t / V * m_f * d)
          + cl / c_w * c_f / c_w * (H_t / V * m_t * l_t))

#: App. B: the printed left-hand sides, as functions of (M, C, K): alpha = det M, beta = M * C,
#: gamma = M * K + det C, delta = C * K, epsilon = K * K (the operator * of ch. 3).
PRINTED_DEFINITIONS = ("det M", "M * C", "M * K + det C", "C * K", "K * K")

#: App. B: alpha..epsilon as printed on the right
alpha = a0
beta = b1 * V
gamma = c0 + c2 * V**2
delta = d1 * V + d3 * V**3
epsilon = e0 + e2 * V**2


def hurwitz_r(a0_, b1_, c0_, c2_, d1_, d3_, e0_, e2_):
    """App. B: r_4, r_2, r_0 as printed, "tilde Delta_4 = beta gamma delta - alpha delta^2 -
    epsilon beta^2 = V^2 (r_4 V^4 + r_2 V^2 + r_0)"; returns (r4, r2, r0)."""
    r4 = b1_ * c2_ * d3_ - a0_ * d3_**2
    r2 = b1_ * c0_ * d3_ + b1_ * c2_ * d1_ - 2 * a0_ * d1_ * d3_ - e2_ * b1_**2
    r0 = b1_ * c0_ * d1_ - a0_ * d1_**2 - e0_ * b1_**2
    return r4, r2, r0


# == App. C: the primitive bicycle =================================================================
#: ch. 3.2: lambda = 0, c_f = 0, H_t = H_f = 0, d = 0
PRIMITIVE = {lam: 0, c_f: 0, H_t: 0, H_f: 0, d: 0}
#: ch. 3.2 / App. C: the primitive bicycle "with wheels" (H_t, H_f > 0)
PRIMITIVE_WITH_WHEELS = {lam: 0, c_f: 0, d: 0}

#: App. C: alpha, the three printed forms of the chain "alpha = ... = ... = ... > 0"
C_alpha = (
    T_yy * F_ll - F_ly**2,
    T_yy * F_zbar_z - F_ybar_z**2,
    (m_r * h_r**2 + R_ybar_y + m_f * h_f**2) * F_zbar_z + (F_ybar_y * F_zbar_z - F_ybar_z**2),
)

#: App. C: beta as printed (brackets unbalanced), verbatim
C_beta_text = (r"\beta = \frac{V}{c_w}(T_{yy}F''_{\lambda z} - T_{yz}F'_{\lambda y}) = "
               r"\frac{V}{c_w}[(m_r\bar{h}_r^2 + R_{\bar{y}y} + m_f\bar{h}_f^2)F_{\bar{z}z}] + "
               r"(-R_{\bar{y}z} + m_r\bar{h}_r\bar{l}_r + m_f\bar{h}_f(\bar{l}_f + c_w))F_{\bar{y}z}] + "
               r"(F_{\bar{y}y}F_{\bar{z}z} - F_{\bar{y}z}^2) > 0")
_Cb_A = (m_r * h_r**2 + R_ybar_y + m_f * h_f**2) * F_zbar_z
_Cb_B = (-R_ybar_z + m_r * h_r * l_r + m_f * h_f * (l_f + c_w)) * F_ybar_z
_Cb_C = F_ybar_y * F_zbar_z - F_ybar_z**2
#: App. C: beta, first printed form (well formed)
C_beta_first = V / c_w * (T_yy * F_lz - T_yz * F_ly)
#: App. C: beta, second printed form read literally (the bracket closes after the first term,
#: the second "]" is unmatched and dropped)
C_beta_literal = V / c_w * _Cb_A + _Cb_B + _Cb_C
#: App. C: beta, second printed form read with all three terms inside V/c_w [...]
C_beta_bracketed = V / c_w * (_Cb_A + _Cb_B + _Cb_C)

#: App. C: "delta = -(V / c_w) F_{\bar z z} g m_t \bar h_t < 0"
C_delta = -V / c_w * F_zbar_z * g * m_t * h_t
#: App. C: "epsilon = 0"
C_epsilon = sp.Integer(0)
#: App. C: with H_t, H_f > 0: "delta = V^3 (1/c_w H_f/V m_t h_t + 1/c_w H_f H_t / V^2)
#: - V/c_w F_{\bar z z} g m_t h_t > 0"
C_delta_wheels = (V**3 * (1 / c_w * H_f / V * m_t * h_t + 1 / c_w * H_f * H_t / V**2)
                  - V / c_w * F_zbar_z * g * m_t * h_t)
#: App. C: with H_t, H_f > 0: "epsilon = 0"
C_epsilon_wheels = sp.Integer(0)

#: ch. 3.2, footnote 1: "V p, p = 5280 * 12 / 3600"
p_footnote = sp.Integer(5280) * 12 / 3600
