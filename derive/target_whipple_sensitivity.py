"""Code-generation target: parameter sensitivities of the linearized Whipple bicycle
(generated/whipple_sensitivity.py and generated/c/bikegen_whipple_sensitivity.{h,c}).

One CasADi function, ``coefficient_jacobian``: the Jacobian d coef_r / d p_k (11 x 26, row-major)
of the per-design coefficients a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 (derive.charpoly, App. B of
Pozza 2009) with respect to the 26 benchmark parameters, by CasADi's forward/reverse AD on the
SX graph of derive.target_whipple's ``coefficients`` function (the same graph the boundary and
eigenvalue kernels evaluate).

The templates combine it with the boundary speeds and eigenvalues by implicit differentiation
(branch-free, exact up to rounding):

- a boundary speed v* is a simple root of F(v, p) = 0, weave F_w = r4 v^4 + r2 v^2 + r0,
  capsize F_c = e0 + e2 v^2, so dv*/dp = -(dF/dp) / (dF/dv);
- a simple eigenvalue s of P(s) = sum_i a_i(p, v) s^(4 - i) moves by
  ds/dp = -sum_i (da_i/dp) s^(4 - i) / P'(s).
"""

import casadi as ca

from . import charpoly, linearize, parameters, target_whipple
from .codegen import program
from .progress import step

SOURCES = ["derive/whipple.py", "derive/linearize.py", "derive/charpoly.py",
           "derive/target_whipple_sensitivity.py"]

_DOCS = {
    "coefficient_jacobian": "d coef_r / d p_k (row-major 11 x 26) of one design, CasADi AD of "
                            "derive.charpoly's coefficients",
}


def functions(lin):
    """CasADi function 'coefficient_jacobian' (p -> 11 * 26, row-major)."""
    coefficients = target_whipple.functions(lin)[1]
    n = len(parameters.NAMES)
    p = ca.SX.sym("p", n)
    coef = coefficients(p)
    jac = ca.jacobian(coef, p)                      # 11 x 26
    flat = ca.densify(ca.reshape(jac.T, jac.numel(), 1))   # row-major
    return [ca.Function("coefficient_jacobian", [p], [flat], ["p"], ["jacobian"])]


def files():
    lin = linearize.cached()
    with step("CasADi functions: whipple sensitivity (AD)"):
        fns = functions(lin)
    common = dict(
        n_parameters=len(parameters.NAMES),
        n_coefficients=len(charpoly.COEFFICIENTS),
        coefficient_names=" ".join(charpoly.COEFFICIENTS),
        index={name: k for k, name in enumerate(charpoly.COEFFICIENTS)},
        names=parameters.NAMES,
    )
    return {
        "c/bikegen_whipple_sensitivity.h": ("c/bikegen_whipple_sensitivity.h.j2", common),
        "c/bikegen_whipple_sensitivity.c": ("c/bikegen_whipple_sensitivity.c.j2", dict(
            common, programs=[program(f, "c", _DOCS[f.name()]) for f in fns])),
        "whipple_sensitivity.py": ("python/whipple_sensitivity.py.j2", dict(
            common, programs=[program(f, "numpy", _DOCS[f.name()]) for f in fns])),
    }
