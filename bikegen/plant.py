"""The controller plant of Chidzonga & Eitelberg, "Controlling velocity and steering for
bicycle stabilization": an inverted pendulum on a kinematic bicycle with steering and speed
motors.

Model (derived in derive/models/plant.py with sympy.physics.mechanics; the paper's eqs. (7)-(9)):

    theta'' = (M g l / J) sin(theta)
            + (M l / J) (v_r^2 tan(phi) / b + (a / b) d(v_r tan(phi))/dt) cos(theta)
    phi'    = (c1 v_m1 - phi) / tau1,        v_r' = (c2 v_m2 - v_r) / tau2

with d(v_r tan phi)/dt = v_r' tan(phi) + v_r phi' / cos(phi)^2 (the paper's eq. (9b) prints
"x4 / c_2^2" for this 1 / cos(phi)^2). State x = (theta, theta', phi, v_r): tilt (rad, > 0 leans
right), tilt rate (rad/s), steering angle (rad, > 0 steers left, |phi| < pi/2), signed speed of
the rear contact point (m/s); input u = (v_m1, v_m2), the motor voltages (V).

Arrays broadcast by numpy's rules over the leading dimensions: x (..., 4), u (..., 2) and the
parameters (each name a float or an array) give results of the broadcast shape. Compiled C
kernels are used when present, otherwise (or with ``backend="numpy"``) the numpy kernels
printed from the same CasADi graph. Everything here is the model-independent runtime
(bikegen.state) bound to the model's spec (bikegen/generated/plant.spec.json).
"""

from . import state as _state

_MODEL = _state.StateModel("plant")

#: Parameter names, in kernel order.
PARAMETERS = _MODEL.names
#: State and input names, in kernel order.
STATE, INPUT = _MODEL.state_names, _MODEL.input_names
#: What the paper leaves open, and the value chosen in nominal_parameters().
CHOICES = dict(_MODEL.spec["notes"]["choices"])

parameters = _MODEL.parameters
backend = _MODEL.backend
f = _MODEL.f
jacobians = _MODEL.jacobians
rk4_step = _MODEL.rk4_step
statespace = _MODEL.statespace


def nominal_parameters():
    """The paper's nominal values (Sec. 4.2: M, a, b, l, g, c1, c2) and the choices in
    :data:`CHOICES` (J, tau1, tau2), as a dict."""
    return _MODEL.nominal("nominal")
