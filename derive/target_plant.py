"""Code-generation target: the controller plant of Chidzonga & Eitelberg (generated/plant.py and
generated/c/bikegen_plant.{h,c}).

Three CasADi functions of the state x (4), the input u (2) and the parameters p (10), built from
``derive.plant.state_model`` (eq. (7) with the motors (8), the corrected eq. (9b)):

- ``f``: x' = f(x, u, p);
- ``jacobians``: A = df/dx (4 x 4) and B = df/du (4 x 2), row-major, by CasADi's AD on SX;
- ``rk4``: one classical Runge-Kutta step of length dt with u held over the step.
"""

import casadi as ca

from . import plant, sx
from .codegen import program
from .progress import step

SOURCES = ["derive/plant.py", "derive/target_plant.py"]

_DOCS = {
    "f": "x' = f(x, u, p): eq. (7) with the motor models (8), state form (9)",
    "jacobians": "A = df/dx (row-major 4 x 4) and B = df/du (row-major 4 x 2), CasADi AD",
    "rk4": "one RK4 step of length dt (u held): x(t + dt) from x(t)",
}


def _row_major(m):
    return ca.reshape(ca.densify(m).T, m.numel(), 1)


def functions():
    """CasADi functions 'f', 'jacobians' and 'rk4'."""
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("u", 2)
    p = ca.SX.sym("p", len(plant.NAMES))
    dt = ca.SX.sym("dt", 1)
    syms = list(plant.STATE) + list(plant.INPUT) + list(plant.SYMBOLS)
    sxs = [x[k] for k in range(4)] + [u[k] for k in range(2)] + [p[k] for k in range(p.numel())]
    tr = sx.SXTranslator(syms, sxs)
    rhs = ca.densify(ca.vertcat(*[tr(e) for e in plant.state_model()]))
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


def _program(fn, backend):
    names = ["x[{k}]", "u[{k}]", "p[{k}]", "dt"][:fn.n_in()]
    outs = ["out[{k}]"] if fn.n_out() == 1 else ["out[{k}]", "out1[{k}]"]
    return program(fn, backend, _DOCS[fn.name()], inputs=names, outputs=outs)


def files():
    with step("CasADi functions: plant"):
        fns = functions()
    common = dict(
        n_parameters=len(plant.NAMES), names=plant.NAMES, descriptions=plant.DESCRIPTIONS,
        parameter_lines=[f"{k:2d} {name:5s} {plant.DESCRIPTIONS[name][0]} "
                         f"[{plant.DESCRIPTIONS[name][1]}]" for k, name in enumerate(plant.NAMES)],
        nominal=[(name, repr(float(plant.NOMINAL[name]))) for name in plant.NOMINAL],
        choices=[(name, plant.CHOICES[name]) for name in plant.CHOICES],
        index={name: k for k, name in enumerate(plant.NAMES)},
    )
    return {
        "c/bikegen_plant.h": ("c/bikegen_plant.h.j2", common),
        "c/bikegen_plant.c": ("c/bikegen_plant.c.j2", dict(
            common, programs={f.name(): _program(f, "c") for f in fns})),
        "plant.py": ("python/plant.py.j2", dict(
            common, programs={f.name(): _program(f, "numpy") for f in fns})),
    }
