"""Code-generation target: the nonlinear Whipple bicycle (generated/whipple_nonlinear.py and
generated/c/bikegen_whipple_nonlinear.{h,c}).

The expressions are those of :func:`derive.whipple.derive` (Kane's method, Moore's coordinates
q1..q8, u_i = dq_i/dt, the 26 benchmark parameters); nothing is re-derived here. Four CasADi SX
functions are printed, each to C99 and to numpy:

- ``constraint(q, p) -> A``: the 5 x 8 velocity-constraint matrix A(q), row-major (40);
- ``eom(q, u, p, T) -> (M, F, Adu)``: the 8 x 8 mass matrix (row-major, 64), the forcing (8)
  of ``M u' = F`` with all eight speeds taken as independent, and the term
  ``Adu = (d/dt A(q)) u = d(A u)/dq . u`` (5; q' = u), by CasADi's forward-mode AD, so that the
  differentiated constraints read ``A u' + Adu = 0``;
- ``holonomic(q, p) -> (h, dh/dq5)``: the front-contact height h(q4, q5, q7) and its pitch
  derivative, for Newton's method on the pitch q5;
- ``energy(q, u, p) -> (kinetic, potential)``: :meth:`WhippleModel.kinetic_energy` and
  :meth:`WhippleModel.potential_energy` (J).

T = (T4 roll, T6 rear wheel, T7 steer) in N m. The constrained solve (dependent speeds, then the
accelerations) is numeric, in the templates: LU with partial pivoting in C, numpy.linalg.solve in
numpy (bikegen/nonlinear.py).
"""

import casadi as ca
import sympy as sp

from . import parameters, sx, whipple
from .codegen import program
from .progress import step

SOURCES = ["derive/whipple.py", "derive/target_nonlinear.py"]

_DOCS = {
    "constraint": "A(q): 5 x 8 velocity-constraint matrix, row-major (rear contact A.x, A.y; "
                  "front contact A.x, A.y, A.z)",
    "eom": "M(q) (8 x 8 row-major), F(q, u, T) (8) of M u' = F, and (dA/dt) u (5)",
    "holonomic": "h(q) (front contact height along A.z, m) and dh/dq5 (m/rad)",
    "energy": "kinetic and potential energy (J)",
}

_ARGS = {"q": 8, "u": 8, "p": len(parameters.NAMES), "T": 3}


def functions(model=None):
    """The four CasADi functions of the module docstring, in a fixed order."""
    if model is None:
        with step("Kane's equations of the Whipple bicycle"):
            model = whipple.model()
    qs = sp.symbols("q1:9", real=True)
    us = sp.symbols("u1:9", real=True)
    plain = dict(zip(model.q, qs))
    plain.update(zip(model.u, us))
    sym = {name: ca.SX.sym(name, n) for name, n in _ARGS.items()}
    q, u, p, T = sym["q"], sym["u"], sym["p"], sym["T"]
    sources = list(qs) + list(us) + list(parameters.SYMBOLS) + list(model.torques)
    targets = ([q[k] for k in range(8)] + [u[k] for k in range(8)]
               + [p[k] for k in range(_ARGS["p"])] + [T[k] for k in range(3)])
    tr = sx.SXTranslator(sources, targets)

    def rows(mat):
        mat = mat.xreplace(plain)
        return [[tr(mat[i, j]) for j in range(mat.shape[1])] for i in range(mat.shape[0])]

    def flat(r):
        return ca.vertcat(*[x for row in r for x in row])

    with step("SymPy -> SX: mass matrix, forcing, constraints"):
        M = rows(model.mass_matrix)
        F = rows(model.forcing)
        A = rows(model.constraint_matrix)
        h = tr(model.holonomic.xreplace(plain))
    with step("SymPy -> SX: energies"):
        kinetic = tr(model.kinetic_energy().xreplace(plain))
        potential = tr(model.potential_energy().xreplace(plain))
    with step("CasADi: (dA/dt) u by AD, dh/dq5, common subexpressions"):
        A_sx = ca.vertcat(*[ca.horzcat(*row) for row in A])
        adu = ca.jtimes(ca.mtimes(A_sx, u), q, u)
        dh = ca.jacobian(h, q)[4]

        def fn(name, inputs, outputs, out_names):
            outs = ca.cse([ca.densify(o) for o in outputs])
            return ca.Function(name, [sym[i] for i in inputs], outs, list(inputs), out_names)

        fns = [
            fn("constraint", "qp", [flat(A)], ["A"]),
            fn("eom", "qupT", [flat(M), flat(F), adu], ["M", "F", "Adu"]),
            fn("holonomic", "qp", [ca.vertcat(h, dh)], ["h"]),
            fn("energy", "qup", [ca.vertcat(kinetic, potential)], ["E"]),
        ]
    return fns


def _program(fn, backend):
    if backend == "c":
        return program(fn, "c", _DOCS[fn.name()])
    names = [fn.name_in(i) for i in range(fn.n_in())]
    outs = [fn.name_out(i) for i in range(fn.n_out())]
    prog = program(fn, "numpy", _DOCS[fn.name()], inputs=[f"{n}[{{k}}]" for n in names],
                   outputs=[f"{o}[{{k}}]" for o in outs])
    prog.signature = ", ".join(names)
    return prog


def files():
    fns = functions()
    sizes = {fn.name(): fn.n_instructions() for fn in fns}
    common = dict(
        n_parameters=len(parameters.NAMES),
        independent=list(whipple.INDEPENDENT), dependent=list(whipple.DEPENDENT),
        sizes=sizes,
        parameter_lines=[f"{k:2d} {name:5s} {parameters.DESCRIPTIONS[name][0]} "
                         f"[{parameters.DESCRIPTIONS[name][1]}]"
                         for k, name in enumerate(parameters.NAMES)],
    )
    with step("print kernels: whipple_nonlinear"):
        c_progs = [_program(f, "c") for f in fns]
        np_progs = [_program(f, "numpy") for f in fns]
    return {
        "c/bikegen_whipple_nonlinear.h": ("c/bikegen_whipple_nonlinear.h.j2", common),
        "c/bikegen_whipple_nonlinear.c": ("c/bikegen_whipple_nonlinear.c.j2",
                                          dict(common, programs=c_progs)),
        "whipple_nonlinear.py": ("python/whipple_nonlinear.py.j2",
                                 dict(common, programs=np_progs)),
    }
