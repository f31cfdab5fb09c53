"""The linearized Whipple bicycle: canonical matrices, characteristic polynomial, eigenvalues,
stability and its boundaries, and their parameter sensitivities.

Model (Meijaard et al. 2007, eq. 2.1): M q'' + v C1 q' + (g K0 + v^2 K2) q = f with
q = [roll, steer] (rad), f = [roll torque, steer torque] (N m), v the forward speed (m/s), SAE
axes (x forward, y right, z down). M, C1, K0, K2 come from the Kane's-method derivation in
derive/models/whipple.py (proved equal to the benchmark's closed form). The characteristic
polynomial det(M s^2 + v C1 s + g K0 + v^2 K2) = a0 s^4 + b1 v s^3 + (c0 + c2 v^2) s^2
+ (d1 v + d3 v^3) s + (e0 + e2 v^2) follows Pozza (2009), eq. (3.5) and App. B.

Parameters ``p`` map the names in :data:`PARAMETERS` to floats or arrays; arrays broadcast with
each other and with the speeds ``v`` by numpy's rules (a sweep of n designs by m speeds is p of
shape (n, 1), v of shape (1, m)); per-design work is done once per design. A validated
:func:`parameters` object can be passed instead of a mapping to skip validation in loops.

Compiled C kernels are used when present (built by ``pip install``); otherwise, or with
``backend="numpy"``, the numpy kernels printed from the same CasADi graph. Everything here is
the model-independent runtime (bikegen.linear, bikegen.sensitivity) bound to the model's
generated spec (bikegen/generated/whipple.spec.json); only the parameter files, the
benchmark set and :func:`with_rider` (bikegen.riders) are conveniences of this model.
"""

from . import linear as _linear
from . import sensitivity as _sensitivity
from . import riders as _riders

_MODEL = _linear.LinearModel("whipple")

#: The 26 benchmark parameter names (Meijaard et al. 2007, Table 1), in kernel order.
PARAMETERS = _MODEL.names
#: Names of the per-design coefficients, in the order of :func:`coefficients`.
COEFFICIENTS = list(_MODEL.coefficient_names)
#: The grid eigenvalue kernel refines roots from speed to speed in runs of this many speeds,
#: restarting cold at speed indices that are multiples of it (BG_WHIPPLE_WARM_RUN in C).
WARM_RUN = _MODEL.warm_run

parameters = _MODEL.parameters
backend = _MODEL.backend
canonical = _MODEL.canonical
coefficients = _MODEL.coefficients
state_space = _MODEL.state_space
charpoly = _MODEL.charpoly
eigenvalues = _MODEL.eigenvalues
modes = _MODEL.modes
is_stable = _MODEL.is_stable
boundaries = _MODEL.boundaries
stable_width = _MODEL.stable_width

_SENSITIVITY = _sensitivity.Sensitivity(_MODEL)
sensitivities = _SENSITIVITY.sensitivities
eigenvalue_sensitivities = _SENSITIVITY.eigenvalue_sensitivities
coefficient_jacobian = _SENSITIVITY.coefficient_jacobian
sensitivity_table = _SENSITIVITY.table

#: A rider (a rigid body, e.g. ``bikegen.riders.load("jason-browser")``) merged into the rear
#: frame B: ``with_rider(p, rider)`` (bikegen.riders).
with_rider = _riders.with_rider


def benchmark_parameters():
    """The benchmark bicycle of Meijaard et al. (2007), Table 1 (lam = pi/10), as a dict."""
    return _MODEL.nominal("benchmark")


def load_parameters(path, uncertainties=False, check=False):
    """Parameters from a BicycleParameters ``<Name>Benchmark.txt`` file.

    Lines are ``name = value`` or ``name = value+/-uncertainty``; names that are not in
    :data:`PARAMETERS` are ignored with a warning, missing ones are an error naming the file;
    ``check=True`` validates the values, an invalid one naming the file and line. With
    ``uncertainties=True`` returns (values, uncertainties).
    """
    return _MODEL.load_parameters(path, uncertainties=uncertainties, check=check)
