"""R. S. Hand's parameters and sign conventions (as Pozza 2009, ch. 1, defines them) expressed
in the 26 benchmark parameters, derived from frames and definitions.

Frames
------
Benchmark (Meijaard et al. 2007): SAE axes at the rear contact, x forward, y right, z down;
roll phi and steer delta are right-handed rotations about x (forward) and about the steer axis
pointing down.

Hand (Pozza 2009, ch. 1.2-1.3): axes x_r y_r z_r at the rear contact with y_r forward ("the
axes y_r are parallel to the road", the bicycle advances along OY) and z_r up ("rivolti verso
l'alto"). x_r follows from the rolling constraints of ch. 1.3, Xdot_r = -a_r phidot_r sin theta_r,
Ydot_r = a_r phidot_r cos theta_r, with theta_r positive to the left (footnote 1): the heading
after a left turn theta is forward cos theta + left sin theta, whose X component is
-sin theta only if X points right. So x_r = right, and (x_r, y_r, z_r) is right-handed.
Roll chi_r is positive to the right, steer psi and yaw theta_r positive to the left.

Derivations (all in :func:`parameters`):

- Components: a vector with benchmark components u has Hand components P u, a tensor I has
  P I P^T, with P the rows x_r, y_r, z_r written in benchmark axes (:data:`P`).
- Rear system = rear wheel + rear frame (with rider); front system = front frame + front wheel
  (ch. 1.2). Masses add; mass centres are mass-weighted; R, F are the systems' inertia tensors
  about their own mass centres and T the whole bicycle's about the rear contact, by the
  parallel-axis theorem I_O = I_G + m (|r|^2 1 - r r^T) (tensor components, I_yz = -int y z dm,
  as the printed T_yz = -m_r h_r l_r + ... requires).
- Heights and horizontal distances: (l, h) are the Hand y and z of a mass centre; the front
  system's l_f is measured from the front contact (Hand y = c_w + l_f, as in T_yz, T_zz).
- Steer axis: through the ground point a trail c ahead of the front contact, tilted back by
  lam; n = its upward unit vector, e = the unit vector normal to it in the symmetry plane,
  pointing forward. d = (G_f - S).e (front mass centre ahead of the axis: d > 0),
  c_f = (S - P_f).e = c cos(lam) (front contact behind the axis: c_f > 0), c_w = w.
- F'_ll = n.I_S.n, F'_ly = n.I_S.y_r about the axis' ground point S, F''_lz = n.I_Q.z_r about
  the point Q where the axis meets the vertical through the rear contact (App. A's words).
- Spin momenta (App. A): H_f = C_f phidot_f with C_f the front wheel's moment about its axle (the
  x_r component of its tensor, IFyy) and phidot_f = V / a_f at the steady motion (ch. 2.1);
  likewise H_r; H_t = H_f + H_r; V = v.
- States: the angular velocity of the rear frame in roll is chidot y_r = phidot x, so
  chi = (y_r . x) phi = phi; the steer rate is psidot n = deltadot n_down, so
  psi = (n . n_down) delta = -delta. With z = S q, S = diag(1, -1) (:func:`state_map`), the
  thesis's M z'' + C z' + K z = 0 is S (M q'' + v C1 q' + (g K0 + v^2 K2) q) = 0, i.e.
  (M, C, K)_thesis = S (M, v C1, g K0 + v^2 K2) S (checked, not assumed: tests and
  ``derive.claims.thesis``).
"""

import sympy as sp

from .models import whipple as par
from .references import pozza2009 as pz

B = par.BY_NAME

#: Benchmark (SAE) unit vectors.
FORWARD = sp.Matrix([1, 0, 0])
RIGHT = sp.Matrix([0, 1, 0])
DOWN = sp.Matrix([0, 0, 1])
UP = -DOWN
LEFT = -RIGHT


def _rotate_about(axis, angle, vec):
    """Right-handed rotation of ``vec`` about unit ``axis`` (Rodrigues)."""
    return (vec * sp.cos(angle) + axis.cross(vec) * sp.sin(angle)
            + axis * axis.dot(vec) * (1 - sp.cos(angle)))


def hand_axes():
    """(x_r, y_r, z_r) in benchmark components, derived as in the module docstring."""
    y_r, z_r = FORWARD, UP
    theta = sp.Symbol("theta", real=True)
    heading = _rotate_about(UP, theta, FORWARD)        # a left turn is right-handed about UP
    assert sp.simplify(heading - (FORWARD * sp.cos(theta) + LEFT * sp.sin(theta))) == sp.zeros(3, 1)
    # Xdot = -a phidot sin(theta): X is the axis on which the heading has component -sin(theta)
    x_r = next(ax for ax in (RIGHT, LEFT, FORWARD, UP, DOWN)
               if sp.simplify(heading.dot(ax) + sp.sin(theta)) == 0)
    assert x_r.cross(y_r) == z_r, "Hand's axes are right-handed"
    return x_r, y_r, z_r


X_R, Y_R, Z_R = hand_axes()
#: Hand components = P * benchmark components.
P = sp.Matrix.vstack(X_R.T, Y_R.T, Z_R.T)


def _tensor(ixx, iyy, izz, ixz=0):
    return sp.Matrix([[ixx, 0, ixz], [0, iyy, 0], [ixz, 0, izz]])


def bodies():
    """The benchmark's four bodies: name -> (mass, mass centre, tensor about it), benchmark axes."""
    return {
        "R": (B["mR"], sp.Matrix([0, 0, -B["rR"]]), _tensor(B["IRxx"], B["IRyy"], B["IRxx"])),
        "B": (B["mB"], sp.Matrix([B["xB"], 0, B["zB"]]),
              _tensor(B["IBxx"], B["IByy"], B["IBzz"], B["IBxz"])),
        "H": (B["mH"], sp.Matrix([B["xH"], 0, B["zH"]]),
              _tensor(B["IHxx"], B["IHyy"], B["IHzz"], B["IHxz"])),
        "F": (B["mF"], sp.Matrix([B["w"], 0, -B["rF"]]), _tensor(B["IFxx"], B["IFyy"], B["IFxx"])),
    }


def parallel_axis(inertia, mass, r):
    """Tensor about a point O from the tensor about the mass centre, r = G - O."""
    return inertia + mass * (r.dot(r) * sp.eye(3) - r * r.T)


def _system(names):
    """(mass, centre, tensor about the centre) of a set of bodies, in Hand's components."""
    parts = [bodies()[n] for n in names]
    m = sum(p[0] for p in parts)
    parts = [(mi, P * ri, P * Ii * P.T) for mi, ri, Ii in parts]
    G = sum((mi * ri for mi, ri, _ in parts), sp.zeros(3, 1)) / m
    I = sum((parallel_axis(Ii, mi, ri - G) for mi, ri, Ii in parts), sp.zeros(3, 3))
    return m, G, I


def _clean(e):
    return sp.factor_terms(sp.cancel(sp.together(e)))


def steer_axis():
    """(S, n, e): the axis' ground point, its upward unit vector and the forward normal in the
    symmetry plane, in Hand's components."""
    lam, w, c = B["lam"], B["w"], B["c"]
    n_down = sp.Matrix([sp.sin(lam), 0, sp.cos(lam)])          # benchmark steer axis, down
    S = P * (w + c) * FORWARD
    n = P * (-n_down)
    e = P * sp.Matrix([sp.cos(lam), 0, -sp.sin(lam)])
    assert sp.simplify(n.dot(e)) == 0 and sp.simplify(e.dot(Y_R_H) - sp.cos(lam)) == 0
    return S, n, e


Y_R_H = P * Y_R      # y_r in Hand components, (0, 1, 0)
Z_R_H = P * Z_R      # (0, 0, 1)


def parameters():
    """Hand's symbols (derive.references.pozza2009) -> expressions in the benchmark parameters
    and the speed v. Includes the composite symbols (T, F', F'', nu) computed from the frames,
    not from the printed definitions, so that the printed definitions can be checked."""
    lam, w, c = B["lam"], B["w"], B["c"]
    v = par.v
    m_r, G_r, I_r = _system(("R", "B"))
    m_f, G_f, I_f = _system(("H", "F"))
    m_t, G_t, _ = _system(("R", "B", "H", "F"))
    # whole bicycle about the rear contact point (origin)
    T = (parallel_axis(I_r, m_r, G_r) + parallel_axis(I_f, m_f, G_f)).applyfunc(_clean)
    S, n, e = steer_axis()
    P_f = P * w * FORWARD                                        # front contact
    I_S = parallel_axis(I_f, m_f, G_f - S)
    # Q: the point of the axis on the vertical through the rear contact, S + t n with y = 0
    t = sp.Symbol("t", real=True)
    t_Q = sp.solve((S + t * n)[1], t)[0]
    Q = S + t_Q * n
    I_Q = parallel_axis(I_f, m_f, G_f - Q)
    wheel_R = P * bodies()["R"][2] * P.T
    wheel_F = P * bodies()["F"][2] * P.T
    C_r, C_f = wheel_R[0, 0], wheel_F[0, 0]          # moments about the axles (x_r)
    a_r, a_f = B["rR"], B["rF"]
    H_f, H_r = C_f * v / a_f, C_r * v / a_r
    out = {
        pz.m_r: m_r, pz.m_f: m_f, pz.m_t: m_t,
        pz.l_r: G_r[1], pz.h_r: G_r[2],
        pz.l_f: _clean(G_f[1] - P_f[1]), pz.h_f: _clean(G_f[2]),
        pz.l_t: _clean(G_t[1]), pz.h_t: _clean(G_t[2]),
        pz.R_yy: _clean(I_r[1, 1]), pz.R_yz: _clean(I_r[1, 2]), pz.R_zz: _clean(I_r[2, 2]),
        pz.F_yy: _clean(I_f[1, 1]), pz.F_yz: _clean(I_f[1, 2]), pz.F_zz: _clean(I_f[2, 2]),
        pz.d: _clean((G_f - S).dot(e)),
        pz.c: c, pz.c_w: w,
        pz.c_f: sp.simplify((S - P_f).dot(e)),
        pz.lam: lam, pz.g: B["g"], pz.V: v,
        pz.a_r: a_r, pz.a_f: a_f, pz.C_r: C_r, pz.C_f: C_f,
        pz.phid_f: v / a_f, pz.phid_r: v / a_r,
        pz.H_f: H_f, pz.H_r: H_r, pz.H_t: H_f + H_r,
        pz.T_yy: T[1, 1], pz.T_yz: T[1, 2], pz.T_zz: T[2, 2],
        pz.F_ll: _clean(sp.expand(n.dot(I_S * n))),
        pz.F_ly: _clean(sp.expand(n.dot(I_S * Y_R_H))),
        pz.F_lz: _clean(sp.expand(sp.cancel(n.dot(I_Q * Z_R_H)))),
    }
    # nu has no geometric definition of its own: App. A defines it, nu = m_f d + c_f/c_w m_t l_t
    out[pz.nu] = pz.nu_def.xreplace(out)
    return out


def state_map():
    """S with (chi, psi) = S (phi, delta), from the rotation axes (module docstring)."""
    S, n, e = steer_axis()
    n_down_H = P * sp.Matrix([sp.sin(B["lam"]), 0, sp.cos(B["lam"])])
    roll = Y_R.dot(FORWARD)                  # chidot y_r = phidot x
    steer = sp.simplify(n.dot(n_down_H))     # psidot n = deltadot n_down
    return sp.diag(roll, steer)


def to_benchmark(expr, reading=True):
    """An expression in Hand's symbols -> benchmark parameters and v (composite symbols from the
    frames). With ``reading`` the inconsistently barred symbols are first read as intended
    (pozza2009.READING); without it they stay, so an expression that uses them is not mapped."""
    expr = sp.sympify(expr)
    if reading:
        expr = expr.xreplace(pz.READING)
    return expr.xreplace(_cached_parameters())


def benchmark_matrices(lin):
    """The thesis's (M, C, K) predicted from derive.linearize: S (M, v C1, g K0 + v^2 K2) S."""
    S = state_map()
    g, v = B["g"], par.v
    return (S * lin["M"] * S, S * (v * lin["C1"]) * S, S * (g * lin["K0"] + v**2 * lin["K2"]) * S)


_CACHE = {}


def _cached_parameters():
    if "p" not in _CACHE:
        _CACHE["p"] = parameters()
    return _CACHE["p"]
