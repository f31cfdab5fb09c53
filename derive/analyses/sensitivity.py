"""Analysis ``sensitivity``: parameter sensitivities of the linear analysis's coefficients.

One CasADi function, ``coefficient_jacobian``: the Jacobian d coef_r / d p_k (row-major) of the
per-design coefficients (a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4, ``derive.charpoly``; Pozza 2009,
App. B) with respect to the parameters, by CasADi's AD on the SX graph of the linear analysis's
``coefficients`` function (the same graph the boundary and eigenvalue kernels evaluate).

The runtime combines it with the boundary speeds and eigenvalues by implicit differentiation
(branch-free, exact up to rounding): a boundary speed v* is a simple root of F(v, p) = 0 (weave
F_w = r4 v^4 + r2 v^2 + r0, capsize F_c = e0 + e2 v^2), so dv*/dp = -(dF/dp) / (dF/dv); a
simple eigenvalue s of P(s) = sum_i a_i(p, v) s^(N - i) moves by
ds/dp = -sum_i (da_i/dp) s^(N - i) / P'(s).
"""

import casadi as ca

from .. import charpoly
from ..printer import program
from ..progress import step
from . import Output, error_table, kernel_layout, kernels_context, linear

ENTRY_POINTS = {
    "jacobian": ["i64", "ptr", "ptr"],
    "boundaries": ["i64", "ptr", "ptr", "ptr", "ptr", "ptr", "ptr"],
    "eigenvalues": ["i64", "i64", "ptr", "ptr", "ptr", "ptr", "ptr", "ptr"],
}

_DOCS = {
    "coefficient_jacobian": "d coef_r / d p_k (row-major n_coefficients x n_parameters) of one "
                            "design, CasADi AD of derive.charpoly's coefficients",
}


def sources(module):
    return linear.sources(module) + ["derive/analyses/sensitivity.py"]


def functions(module, lin):
    """CasADi function 'coefficient_jacobian' (p -> n_coefficients * n_parameters); the
    closed-form 2-DOF table only (the implicit differentiation of the runtime is written for
    it)."""
    table = linear.stability_layout(lin)
    if not linear.closed_form(table[0]):
        raise NotImplementedError(f"{module.MODEL.name}: the sensitivity analysis needs the "
                                  "closed-form 2-DOF table (two degrees of freedom, det K2 = 0)")
    coefficients = linear.functions(module, lin, table)[1]
    n = len(module.MODEL.names)
    p = ca.SX.sym("p", n)
    jac = ca.jacobian(coefficients(p), p)
    flat = ca.densify(ca.reshape(jac.T, jac.numel(), 1))   # row-major
    return [ca.Function("coefficient_jacobian", [p], [flat], ["p"], ["jacobian"])]


def derive(module):
    model = module.MODEL
    lin = module.linearized()
    with step(f"CasADi functions: {model.name} sensitivity (AD)"):
        fns = functions(module, lin)
    base = model.output_name("sensitivity")
    common = dict(
        base=base, linear_base=model.output_name("linear"),
        n_parameters=len(model.names),
        n_coefficients=len(charpoly.COEFFICIENTS),
        coefficient_names=" ".join(charpoly.COEFFICIENTS),
        index={name: k for k, name in enumerate(charpoly.COEFFICIENTS)},
        names=model.names,
    )
    spec = {"prefix": f"bg_{base}", "coefficients": list(charpoly.COEFFICIENTS),
            "kernels": kernel_layout(fns), "entry_points": ENTRY_POINTS,
            "errors": error_table(linear.ERRORS)}
    return Output(files={
        f"c/bikegen_{base}.h": ("c/bikegen_whipple_sensitivity.h.j2", common),
        f"c/bikegen_{base}.c": ("c/bikegen_whipple_sensitivity.c.j2", dict(
            common, programs=[program(f, "c", _DOCS[f.name()]) for f in fns])),
        f"{base}.py": ("python/kernels.py.j2",
                       kernels_context(model, "sensitivity", fns, _DOCS, __doc__)),
    }, spec=spec, sources=sources(module))
