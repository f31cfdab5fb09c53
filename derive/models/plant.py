"""The controller plant of Chidzonga & Eitelberg: an inverted pendulum on a kinematic bicycle
with first-order steering and speed motors, derived with ``sympy.physics.mechanics``.

Model (the paper's Sec. 2): the rear and front contact points A and B, a wheelbase b apart,
roll without side slip (constraints (2), (3)); the frame yaws in the ground plane; the bicycle
and rider are one body of mass M whose centre of gravity lies a from A along AB and l above the
ground line AB when upright, tilting by theta about AB. Frames: N inertial (z up), A yawing by
psi about N.z (x along AB, forward; y to the left), B tilted by theta about A.x (theta > 0 leans
to the right, towards -A.y). Steering phi > 0 turns to the left (psi' = v_r tan(phi) / b > 0
for v_r > 0), so that in a steady turn phi and theta have opposite signs as the paper says
under eq. (10). The signed speed v_r of the rear contact point is positive forwards.

The tilt equation is the balance of angular momentum about the ground line AB (the contact
forces have no moment about it):

    (r_AP x M (a_P + g N.z) + dH_G/dt) . A.x = 0,

H_G the angular momentum of the body about its centre of gravity, central principal moments
(Ixx, Iyy, Izz) along B. Solved for theta'':

    J theta'' = M g l s + M l c (v_r psi' + a psi'') + (M l^2 + Iyy - Izz) psi'^2 s c,

with J = Ixx + M l^2 the moment of inertia about the ground line, s = sin(theta),
c = cos(theta), and psi' = v_r tan(phi) / b from the constraints. The paper's eq. (7) is this
without the last term (the centrifugal moment of the lean offset l sin(theta) of the centre of
gravity, third order in the small tilt and steering angles of assumption (i)); its J must be
the moment of inertia about the ground line. For the point-mass pendulum of the paper's Fig. 3,
Ixx = Iyy = Izz = 0 and J = M l^2, which is what eq. (25) and omega0 ~ 3 use.

The kernels (``derive.analyses.state``) implement eq. (7) with the motor models (8) in the state
form (9): x = (theta, theta', phi, v_r), u = (v_m1, v_m2), the CORRECT version of eq. (9b)
(see ``derive.claims.paper``).
"""

import math

import sympy as sp
import sympy.physics.mechanics as me

from .. import modelspec as ms

t = me.dynamicsymbols._t

#: Parameters in kernel order, with descriptions and units.
NAMES = ("M", "a", "b", "l", "g", "J", "c1", "c2", "tau1", "tau2")
DESCRIPTIONS = {
    "M": ("total mass of bicycle and rider", "kg"),
    "a": ("distance of the CG from the rear contact point along the frame", "m"),
    "b": ("wheelbase, rear to front contact point", "m"),
    "l": ("height of the CG above the ground line", "m"),
    "g": ("acceleration due to gravity", "m/s^2"),
    "J": ("moment of inertia about the ground (tilt) line", "kg m^2"),
    "c1": ("steering motor gain", "rad/V"),
    "c2": ("speed motor gain", "m/s/V"),
    "tau1": ("steering motor time constant", "s"),
    "tau2": ("speed motor time constant", "s"),
}
M, a, b, l, g, J, c1, c2, tau1, tau2 = SYMBOLS = sp.symbols(NAMES, positive=True)
BY_NAME = dict(zip(NAMES, SYMBOLS))

#: State and input symbols of the state model (9a).
theta, theta_d, phi, v_r = STATE = sp.symbols("theta theta_d phi v_r", real=True)
v_m1, v_m2 = INPUT = sp.symbols("v_m1 v_m2", real=True)

#: The paper's nominal values (Sec. 4.2), and the choices for what it leaves open:
#: J = M l^2 (the point-mass pendulum of Fig. 3; eq. (25) and "omega0 ~ 3" imply it),
#: tau1 = tau2 = 0.05 s (the "fast speed motor" of Sec. 4.2: 20 rad/s, well above the
#: 1.5 rad/s crossover; the paper gives no value).
NOMINAL = {"M": 75.0, "a": 0.5, "b": 1.2, "l": 1.0, "g": 9.81, "J": 75.0,
           "c1": 0.08, "c2": 0.7, "tau1": 0.05, "tau2": 0.05}
CHOICES = {
    "J": "J = M l^2 = 75 kg m^2: the point-mass pendulum of Fig. 3 about the ground line "
         "(eq. (25) uses g/l, i.e. J = M l^2; omega0 = 3.13 ~ 3)",
    "tau1": "tau1 = 0.05 s: not given in the paper (a fast steering motor)",
    "tau2": "tau2 = 0.05 s: not given in the paper ('a fast speed motor is assumed', Sec. 4.2)",
}


#: Validity rules: sizes, mass, inertia and time constants positive; a (the CG may sit over the
#: rear contact) and g non-negative.
RULES = (
    ms.positive("M", "b", "l", "J", "tau1", "tau2"),
    ms.nonnegative("a", "g"),
)

MODEL = ms.Model(
    name="plant",
    title="The controller plant of Chidzonga & Eitelberg",
    reference="Chidzonga & Eitelberg, Controlling velocity and steering for bicycle "
              "stabilization, Secs. 2-4",
    parameters=tuple(ms.Parameter(n, *DESCRIPTIONS[n]) for n in NAMES),
    rules=RULES,
    nominal={"nominal": {n: sp.nsimplify(NOMINAL[n]) for n in NAMES}},
    notes={"choices": dict(CHOICES)},
    analyses={
        "state": {"state": [s.name for s in STATE], "input": [s.name for s in INPUT],
                  "units": {"state": ["rad", "rad/s", "rad", "m/s"], "input": ["V", "V"]},
                  # the state's domain: |phi| < pi/2 (tan(phi) in the yaw rate)
                  "state_bounds": [{"name": "phi", "magnitude_below": math.pi / 2,
                                    "text": "steering angle phi = x[..., 2]",
                                    "interval": "(-pi/2, pi/2)"}]},
    },
)


def nominal_values():
    """NOMINAL keyed by the SymPy parameter symbols."""
    return {BY_NAME[k]: sp.nsimplify(v) for k, v in NOMINAL.items()}


# -- kinematics (Sec. 2.3, eqs. (1)-(6)) -----------------------------------------------------

def yaw_rate_from_constraints():
    """psi' solved from the no-side-slip constraints (2) and (3) with the rear contact moving
    along the frame at signed speed v_r and the front contact b ahead: v_r tan(phi) / b."""
    psi, ph, vr = me.dynamicsymbols("psi phi v_r")
    xr, yr = me.dynamicsymbols("x_r y_r")
    xf, yf = xr + b * sp.cos(psi), yr + b * sp.sin(psi)
    rear = {xr.diff(t): vr * sp.cos(psi), yr.diff(t): vr * sp.sin(psi)}
    c2_ = (xr.diff(t) * sp.sin(psi) - yr.diff(t) * sp.cos(psi)).subs(rear)
    c3_ = (xf.diff(t) * sp.sin(psi + ph) - yf.diff(t) * sp.cos(psi + ph)).subs(rear)
    assert sp.simplify(c2_) == 0          # (2) holds for motion along the frame
    sol = sp.solve(sp.expand_trig(c3_), psi.diff(t))
    assert len(sol) == 1
    return sp.simplify(sol[0]).subs({ph: phi, vr: v_r})


def cg_velocity():
    """Velocity components of the CG's ground projection in the yawing frame A:
    (longitudinal, lateral) = (v_r, a psi'); returns the pair with psi' = v_r tan(phi)/b."""
    psi = me.dynamicsymbols("psi")
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [psi, N.z])
    O = me.Point("O")
    O.set_vel(N, v_r * A.x)
    G = O.locatenew("G", a * A.x)
    G.v2pt_theory(O, N, A)
    vel = G.vel(N)
    yaw = {psi.diff(t): v_r * sp.tan(phi) / b}
    return sp.simplify(vel.dot(A.x).subs(yaw)), sp.simplify(vel.dot(A.y).subs(yaw))


# -- tilt dynamics (Sec. 2.4, eq. (7)) ---------------------------------------------------------

def tilt_equation():
    """The exact tilt equation of the model by sympy.physics.mechanics.

    Returns a dict: ``theta_dd`` (theta'' in dynamicsymbols theta, psi, v_r and their
    derivatives, with central moments Ixx, Iyy, Izz), ``symbols`` (the dynamicsymbols and the
    inertia symbols), ``with_constraint`` (theta'' in theta, phi, v_r, phi', v_r' after
    psi' = v_r tan(phi)/b, with J = Ixx + M l^2 substituted), and ``dropped`` (the term of
    ``with_constraint`` that eq. (7) omits).
    """
    th, psi, vr, ph = me.dynamicsymbols("theta psi v_r phi")
    Ixx, Iyy, Izz = sp.symbols("I_xx I_yy I_zz", nonnegative=True)
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [psi, N.z])
    B = A.orientnew("B", "Axis", [th, A.x])
    O = me.Point("O")                     # rear contact point, on the tilt axis
    O.set_vel(N, vr * A.x)
    P = O.locatenew("P", a * A.x + l * B.z)
    P.v2pt_theory(O, N, B)
    H = me.inertia(B, Ixx, Iyy, Izz) & B.ang_vel_in(N)
    moment = (P.pos_from(O).cross(M * P.acc(N) + M * g * N.z) + H.dt(N)).dot(A.x)
    thdd_sym = th.diff(t, 2)
    sol = sp.solve(moment, thdd_sym)
    assert len(sol) == 1
    theta_dd = sol[0]
    # psi' from the constraints, as a function of time
    yaw = vr * sp.tan(ph) / b
    sub = {psi.diff(t, 2): yaw.diff(t), psi.diff(t): yaw}
    phd, vrd = sp.symbols("phi_d v_r_d", real=True)
    plain = {ph.diff(t): phd, vr.diff(t): vrd, th.diff(t): theta_d}
    expr = theta_dd.subs(sub).subs(plain).subs({th: theta, ph: phi, vr: v_r})
    expr = expr.subs(Ixx, J - M * l**2)
    eq7 = paper_tilt_rhs(phd, vrd)
    dropped = sp.simplify(expr - eq7)
    return {"theta_dd": theta_dd, "with_constraint": expr, "dropped": dropped,
            "eq7": eq7, "phi_d": phd, "v_r_d": vrd,
            "symbols": {"theta": th, "psi": psi, "v_r": vr, "phi": ph,
                        "Ixx": Ixx, "Iyy": Iyy, "Izz": Izz}}


def paper_tilt_rhs(phi_d, v_r_d):
    """theta'' of eq. (7), with d(v_r tan phi)/dt = v_r' tan phi + v_r sec^2 phi phi'."""
    d_u3 = v_r_d * sp.tan(phi) + v_r * phi_d / sp.cos(phi)**2
    return (M * g * l / J * sp.sin(theta)
            + M * l / J * (v_r**2 / b * sp.tan(phi) + a / b * d_u3) * sp.cos(theta))


# -- the state model (8)-(9), consistent with eq. (7) ----------------------------------------

def motor_rates():
    """phi' and v_r' of the motor models (8): first-order lags with gains c1, c2."""
    return (-phi / tau1 + c1 * v_m1 / tau1, -v_r / tau2 + c2 * v_m2 / tau2)


def state_model():
    """f(x, u) of x' = f(x, u), x = (theta, theta', phi, v_r), u = (v_m1, v_m2): eq. (7) with
    phi' and v_r' from the motors (8). A list of four SymPy expressions."""
    phd, vrd = motor_rates()
    return [theta_d, paper_tilt_rhs(phd, vrd), phd, vrd]


def jacobians():
    """(A, B) = (df/dx, df/du) as SymPy matrices."""
    f = sp.Matrix(state_model())
    return f.jacobian(sp.Matrix(STATE)), f.jacobian(sp.Matrix(INPUT))


def equilibrium_input(phi_e, v_re):
    """(v_m1e, v_m2e) holding phi = phi_e and v_r = v_re."""
    return phi_e / c1, v_re / c2


def equilibrium_tilt(phi_e, v_re):
    """theta_e solving eq. (10): g tan(theta_e) + v_re^2 tan(phi_e) / b = 0."""
    return -sp.atan(v_re**2 * sp.tan(phi_e) / (b * g))


def numpy_model(p=None):
    """(f, rk4) as numpy callables from the SymPy state model, an evaluation independent of the
    generated kernels: f(x, u) and rk4(x, u, dt) on arrays (..., 4), (..., 2), with the
    parameters ``p`` (a dict by name; default NOMINAL) substituted."""
    import numpy as np
    p = dict(NOMINAL if p is None else p)
    fs = [e.subs({BY_NAME[k]: v for k, v in p.items()}) for e in state_model()]
    fn = sp.lambdify((theta, theta_d, phi, v_r, v_m1, v_m2), fs, "numpy")

    def f(x, u):
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        shape = np.broadcast_shapes(x.shape[:-1], u.shape[:-1])
        out = fn(*(x[..., k] for k in range(4)), *(u[..., k] for k in range(2)))
        return np.stack([np.broadcast_to(np.asarray(o, dtype=float), shape) for o in out], -1)

    def rk4(x, u, dt):
        k1 = f(x, u)
        k2 = f(x + 0.5 * dt * k1, u)
        k3 = f(x + 0.5 * dt * k2, u)
        k4 = f(x + dt * k3, u)
        return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    return f, rk4
