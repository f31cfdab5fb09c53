"""Analysis ``state``: a first-order state model x' = f(x, u, p) (a controller plant).

The model module supplies ``state_model()`` (the list of SymPy expressions f in its ``STATE``,
``INPUT`` and parameter ``SYMBOLS``). Three CasADi functions are printed, to C99 and to numpy:

- ``f``: x' = f(x, u, p);
- ``jacobians``: A = df/dx and B = df/du, row-major, by CasADi's AD on SX;
- ``rk4``: one classical Runge-Kutta step of length dt with u held over the step.
"""

import casadi as ca

from .. import sx
from ..printer import program
from ..progress import step
from . import (Output, error_table, kernel_layout, kernels_context, parameter_lines,
               source_of)

ERRORS = (
    (1, "NULL", "a required pointer is NULL"),
    (2, "SIZE", "a count is negative, or the number of parameter sets is neither 1 nor n"),
    (3, "NONFINITE", "an input is NaN or infinite"),
    (4, "DOMAIN", "input outside the model's domain (a parameter, |phi| >= pi/2, dt <= 0) or a "
                  "non-finite result"),
)

ENTRY_POINTS = {
    "f": ["i64", "ptr", "ptr", "i64", "ptr", "ptr"],
    "jacobians": ["i64", "ptr", "ptr", "i64", "ptr", "ptr", "ptr"],
    "rk4_step": ["i64", "ptr", "ptr", "i64", "ptr", "f64", "ptr"],
}

_DOCS = {
    "f": "x' = f(x, u, p)",
    "jacobians": "A = df/dx (row-major n_x x n_x) and B = df/du (row-major n_x x n_u), CasADi AD",
    "rk4": "one RK4 step of length dt (u held): x(t + dt) from x(t)",
}


def sources(module):
    return [source_of(module), "derive/analyses/state.py"]


def _row_major(m):
    return ca.reshape(ca.densify(m).T, m.numel(), 1)


def functions(module):
    """CasADi functions 'f', 'jacobians' and 'rk4'."""
    nx, nu = len(module.STATE), len(module.INPUT)
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", nu)
    p = ca.SX.sym("p", len(module.SYMBOLS))
    dt = ca.SX.sym("dt", 1)
    syms = list(module.STATE) + list(module.INPUT) + list(module.SYMBOLS)
    sxs = [x[k] for k in range(nx)] + [u[k] for k in range(nu)] + [p[k] for k in range(p.numel())]
    tr = sx.SXTranslator(syms, sxs)
    rhs = ca.densify(ca.vertcat(*[tr(e) for e in module.state_model()]))
    f = ca.Function("f", [x, u, p], [rhs], ["x", "u", "p"], ["xdot"])
    A = _row_major(ca.jacobian(rhs, x))
    B = _row_major(ca.jacobian(rhs, u))
    jac = ca.Function("jacobians", [x, u, p], [A, B], ["x", "u", "p"], ["A", "B"])
    k1 = f(x, u, p)
    k2 = f(x + 0.5 * dt * k1, u, p)
    k3 = f(x + 0.5 * dt * k2, u, p)
    k4 = f(x + dt * k3, u, p)
    xn = ca.densify(x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
    rk4 = ca.Function("rk4", [x, u, p, dt], [xn], ["x", "u", "p", "dt"], ["xnext"])
    return [f, jac, rk4]


def parameter_checks(model):
    """The C conditions (on the parameter row ``q``) of the model's validity rules; the state
    kernels check them for callers that bypass the runtime's validation."""
    index = {name: k for k, name in enumerate(model.names)}
    out = []
    for rule in model.rules:
        if rule["rule"] in ("positive", "nonnegative"):
            op = ">" if rule["rule"] == "positive" else ">="
            out += [f"q[{index[n]}] {op} 0.0" for n in rule["names"]]
        elif rule["rule"] == "magnitude_below":
            out.append(f"fabs(q[{index[rule['name']]}]) < {rule['limit']!r}")
        else:
            raise NotImplementedError(f"{model.name}: the state analysis's C kernels check "
                                      f"no {rule['rule']!r} rule")
    return out


def derive(module):
    model = module.MODEL
    decl = model.analyses["state"]
    with step(f"CasADi functions: {model.name} state model"):
        fns = functions(module)
    base = model.output_name("state")
    bounds = [dict(b, index=list(decl["state"]).index(b["name"]))
              for b in decl.get("state_bounds", [])]
    nominal = next(iter(model.nominal.values()))
    choices = model.notes.get("choices", {})
    common = dict(
        errors=[list(e) for e in ERRORS],
        n_state=len(decl["state"]), n_input=len(decl["input"]),
        parameter_checks=parameter_checks(model),
        state_checks=[(b["index"], repr(float(b["magnitude_below"]))) for b in bounds],
        n_parameters=len(model.names), names=model.names,
        descriptions={p.name: (p.meaning, p.unit) for p in model.parameters},
        parameter_lines=parameter_lines(model),
        nominal=[(name, repr(float(nominal[name]))) for name in model.names],
        choices=[(name, choices[name]) for name in choices],
        index={name: k for k, name in enumerate(model.names)},
    )
    spec = {
        "prefix": f"bg_{base}",
        "state": list(decl["state"]), "input": list(decl["input"]),
        "units": dict(decl["units"]),
        "state_bounds": bounds,
        "kernels": kernel_layout(fns),
        "entry_points": ENTRY_POINTS,
        "errors": error_table(ERRORS),
    }
    return Output(files={
        f"c/bikegen_{base}.h": ("c/bikegen_plant.h.j2", common),
        f"c/bikegen_{base}.c": ("c/bikegen_plant.c.j2", dict(
            common, programs={f.name(): program(f, "c", _DOCS[f.name()]) for f in fns})),
        f"{base}.py": ("python/kernels.py.j2", kernels_context(model, "state", fns, _DOCS,
                                                               __doc__)),
    }, spec=spec, sources=sources(module))
