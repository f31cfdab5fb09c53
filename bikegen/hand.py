"""Benchmark parameters -> R. S. Hand's parameters (as used by Pozza 2009), at run time.

Hand's parameterization (Pozza 2009, ch. 1.2 and App. A): axes x_r y_r z_r at the rear contact
point with x_r to the right, y_r forward, z_r up; the *rear system* is the rear frame (with rider)
and the rear wheel, the *front system* the front frame (fork, handlebar) and the front wheel.

=========  ==================================================================================
name       meaning (SI units)
=========  ==================================================================================
m_r m_f    masses of the rear and front systems; ``m_t`` = m_r + m_f
l_r h_r    horizontal distance (forward) and height of the rear system's mass centre from the
           rear contact
l_f h_f    the same for the front system, l_f measured from the *front* contact
l_t h_t    the same for the whole bicycle, from the rear contact
R_yy ...   R_yy, R_yz, R_zz: the rear system's inertia components about its mass centre in
           Hand's axes (tensor components, R_yz = -int y z dm); F_yy, F_yz, F_zz the front
           system's; T_yy, T_yz, T_zz the whole bicycle's about the rear contact
d          perpendicular distance of the front mass centre from the steer axis, positive when
           the mass centre is ahead of the axis
c c_w c_f  trail along the ground, wheelbase, perpendicular trail c cos(lam)
lam        steer axis tilt from the vertical (top tilted back: positive)
F_ll       front system's moment of inertia about the steer axis (F'_lambda-lambda)
F_ly       product of inertia of the front system, steer axis with y_r, about the point where
           the axis meets the ground (F'_lambda-y)
F_lz       product of inertia, steer axis with z_r, about the point of the axis above the rear
           contact (F''_lambda-z)
nu         m_f d + (c_f / c_w) m_t l_t
a_r a_f    wheel radii; C_r, C_f the wheels' spin inertias; g gravity
=========  ==================================================================================

Signs: with z = (chi_r, psi) Hand's roll and steer, chi_r = phi (roll, positive to the right) and
psi = -delta (steer positive to the left), so Hand's (M, C, K) are S (M, v C1, g K0 + v^2 K2) S
with S = diag(1, -1) (:func:`thesis_matrices` evaluates them from Hand's parameters, App. A).
The spin angular momenta at speed v are H_f = C_f v / a_f, H_r = C_r v / a_r (:func:`spin_momenta`).

All of this is derived (frames, parallel-axis theorem, steer-axis geometry) and proved against the
Kane derivation in ``derive.hand`` and ``tests/test_claims_thesis.py``. numpy only; parameters
may be arrays, which broadcast with each other (and with ``v``).
"""

import numpy as np


#: Names returned by :func:`hand_parameters`, in order.
HAND_NAMES = ("m_r", "m_f", "m_t", "l_r", "h_r", "l_f", "h_f", "l_t", "h_t",
              "R_yy", "R_yz", "R_zz", "F_yy", "F_yz", "F_zz", "T_yy", "T_yz", "T_zz",
              "d", "c", "c_w", "c_f", "lam", "F_ll", "F_ly", "F_lz", "nu",
              "a_r", "a_f", "C_r", "C_f", "g")


def _get(p, name):
    try:
        value = p[name]
    except KeyError:
        raise KeyError(f"benchmark parameter {name!r} is missing") from None
    return np.asarray(value, dtype=np.float64)


def hand_parameters(p):
    """Hand's parameters (dict, keys :data:`HAND_NAMES`) of benchmark parameters ``p`` (a mapping
    of the 26 names of Meijaard et al. 2007 / BicycleParameters to floats or arrays)."""
    from . import whipple
    P = {name: _get(p, name) for name in whipple.PARAMETERS}
    P = dict(zip(P, np.broadcast_arrays(*P.values())))
    w, c, lam = P["w"], P["c"], P["lam"]
    sl, cl = np.sin(lam), np.cos(lam)
    # bodies in Hand's components: (mass, y, z, I_yy, I_yz, I_zz); benchmark (x, z) -> (y, z) =
    # (x, -z); tensor components I_yy = Ixx, I_zz = Izz, I_yz = -Ixz (z reversed)
    rear = [(P["mR"], 0.0 * w, P["rR"], P["IRxx"], 0.0 * w, P["IRxx"]),
            (P["mB"], P["xB"], -P["zB"], P["IBxx"], -P["IBxz"], P["IBzz"])]
    front = [(P["mH"], P["xH"], -P["zH"], P["IHxx"], -P["IHxz"], P["IHzz"]),
             (P["mF"], w, P["rF"], P["IFxx"], 0.0 * w, P["IFxx"])]

    def system(parts):
        m = sum(b[0] for b in parts)
        y = sum(b[0] * b[1] for b in parts) / m
        z = sum(b[0] * b[2] for b in parts) / m
        # parallel-axis theorem about the system's mass centre, r = (0, dy, dz)
        iyy = sum(b[3] + b[0] * (b[2] - z)**2 for b in parts)
        iyz = sum(b[4] - b[0] * (b[1] - y) * (b[2] - z) for b in parts)
        izz = sum(b[5] + b[0] * (b[1] - y)**2 for b in parts)
        return m, y, z, iyy, iyz, izz

    m_r, y_r, z_r, R_yy, R_yz, R_zz = system(rear)
    m_f, y_f, z_f, F_yy, F_yz, F_zz = system(front)
    m_t = m_r + m_f
    l_t = (m_r * y_r + m_f * y_f) / m_t
    h_t = (m_r * z_r + m_f * z_f) / m_t
    # whole bicycle about the rear contact (origin)
    T_yy = R_yy + m_r * z_r**2 + F_yy + m_f * z_f**2
    T_yz = R_yz - m_r * y_r * z_r + F_yz - m_f * y_f * z_f
    T_zz = R_zz + m_r * y_r**2 + F_zz + m_f * y_f**2
    # steer axis through S = (0, w + c, 0), upward unit vector n = (0, -sin lam, cos lam),
    # forward normal e = (0, cos lam, sin lam); r = G_f - S
    ry, rz = y_f - (w + c), z_f
    d = ry * cl + rz * sl
    r_n = -ry * sl + rz * cl
    nFn = F_yy * sl**2 - 2 * F_yz * sl * cl + F_zz * cl**2
    F_ll = nFn + m_f * d**2                                  # n . I_S . n
    # n . I_S . y_r = n.F.y + m_f (|r|^2 n_y - (r.n) r_y) = n.F.y - m_f d h_f
    F_ly = -F_yy * sl + F_yz * cl + m_f * ((ry**2 + rz**2) * (-sl) - r_n * ry)
    # n . I_Q . z_r about Q on the axis above the rear contact: n.F.z + m_f d y_f
    F_lz = -F_yz * sl + F_zz * cl + m_f * d * y_f
    c_f = c * cl
    nu = m_f * d + c_f / w * m_t * l_t
    return {
        "m_r": m_r, "m_f": m_f, "m_t": m_t, "l_r": y_r, "h_r": z_r, "l_f": y_f - w, "h_f": z_f,
        "l_t": l_t, "h_t": h_t, "R_yy": R_yy, "R_yz": R_yz, "R_zz": R_zz,
        "F_yy": F_yy, "F_yz": F_yz, "F_zz": F_zz, "T_yy": T_yy, "T_yz": T_yz, "T_zz": T_zz,
        "d": d, "c": c, "c_w": w, "c_f": c_f, "lam": lam, "F_ll": F_ll, "F_ly": F_ly,
        "F_lz": F_lz, "nu": nu, "a_r": P["rR"], "a_f": P["rF"], "C_r": P["IRyy"],
        "C_f": P["IFyy"], "g": P["g"],
    }


def spin_momenta(hand, v):
    """(H_f, H_r, H_t) at speed ``v`` (m/s): H = C v / a, the wheels' spin angular momenta."""
    v = np.asarray(v, dtype=np.float64)
    H_f = hand["C_f"] * v / hand["a_f"]
    H_r = hand["C_r"] * v / hand["a_r"]
    return H_f, H_r, H_f + H_r


def thesis_matrices(hand, v):
    """Hand's M, C, K (Pozza 2009, App. A) at speed ``v``, each of shape (..., 2, 2), rows and
    columns (chi_r, psi). Equal to S (M, v C1, g K0 + v^2 K2) S, S = diag(1, -1), of the
    benchmark's matrices."""
    v = np.asarray(v, dtype=np.float64)
    h = {k: np.asarray(x) for k, x in hand.items()}
    H_f, _, H_t = spin_momenta(h, v)
    mu = h["c_f"] / h["c_w"]
    cl, sl = np.cos(h["lam"]), np.sin(h["lam"])
    g, nu, m_t, h_t = h["g"], h["nu"], h["m_t"], h["h_t"]
    shape = np.broadcast_shapes(np.shape(v), *(np.shape(x) for x in h.values()))
    M = np.empty(shape + (2, 2))
    C = np.empty(shape + (2, 2))
    K = np.empty(shape + (2, 2))
    M[..., 0, 0] = h["T_yy"]
    M[..., 0, 1] = M[..., 1, 0] = h["F_ly"] + mu * h["T_yz"]
    M[..., 1, 1] = h["F_ll"] + 2 * mu * h["F_lz"] + mu**2 * h["T_zz"]
    gyro = H_f * cl + mu * H_t
    C[..., 0, 0] = 0.0
    C[..., 0, 1] = -gyro + v * (h["T_yz"] * cl / h["c_w"] - mu * m_t * h_t)
    C[..., 1, 0] = gyro
    C[..., 1, 1] = v * (cl / h["c_w"] * (h["F_lz"] + mu * h["T_zz"]) + mu * nu)
    K[..., 0, 0] = -g * m_t * h_t
    K[..., 0, 1] = g * nu - H_t * v * cl / h["c_w"] - v**2 * cl / h["c_w"] * m_t * h_t
    K[..., 1, 0] = g * nu
    K[..., 1, 1] = -g * nu * sl + v * H_f * sl * cl / h["c_w"] + v**2 * cl / h["c_w"] * nu
    return M, C, K
