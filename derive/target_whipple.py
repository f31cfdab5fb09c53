"""Code-generation target: the linearized Whipple bicycle (generated/whipple.py and
generated/c/bikegen_whipple.{h,c}).

Two CasADi functions of the 26 parameters: ``canonical`` (M, C1, K0, K2 from derive.linearize)
and ``coefficients`` (a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 from derive.charpoly, built on the SX
matrices so the polynomial shares their subexpressions).
"""

import casadi as ca

from . import charpoly, linearize, parameters, sx
from .codegen import program
from .progress import step

SOURCES = ["derive/whipple.py", "derive/linearize.py", "derive/charpoly.py"]

#: Speeds per warm-started run of the grid eigenvalue kernel (BG_WHIPPLE_WARM_RUN in C,
#: whipple.WARM_RUN in Python): it restarts cold at speed indices that are multiples of this.
WARM_RUN = 4096


def _matrix_exprs(lin):
    return [lin[name][i, j] for name in ("M", "C1", "K0", "K2") for i in range(2) for j in range(2)]


def functions(lin):
    """CasADi functions 'canonical' (p -> 16) and 'coefficients' (p -> 11)."""
    syms = parameters.SYMBOLS
    canonical = sx.function("canonical", [syms], [_matrix_exprs(lin)], ["p"], ["canonical"])
    p = ca.SX.sym("p", len(syms))
    tr = sx.SXTranslator(syms, [p[k] for k in range(len(syms))])
    mats = {}
    for name in ("M", "C1", "K0", "K2"):
        m = lin[name]
        mats[name] = ca.vertcat(ca.horzcat(tr(m[0, 0]), tr(m[0, 1])),
                                ca.horzcat(tr(m[1, 0]), tr(m[1, 1])))
    g = p[parameters.NAMES.index("g")]
    speed = charpoly.speed_coefficients(mats["M"], mats["C1"], mats["K0"], mats["K2"], g=g)
    hurwitz = charpoly.hurwitz_coefficients(*speed)
    coefs = list(speed) + list(hurwitz)
    assert len(coefs) == len(charpoly.COEFFICIENTS)
    coefficients = ca.Function("coefficients", [p], [ca.densify(ca.vertcat(*coefs))],
                               ["p"], ["coefficients"])
    return [canonical, coefficients]


_DOCS = {
    "canonical": "M, C1, K0, K2 (row-major 2 x 2 each) of one design, derive.linearize",
    "coefficients": "a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 of one design, derive.charpoly",
}


def files():
    lin = linearize.cached()
    with step("CasADi functions: whipple"):
        fns = functions(lin)
    bench = parameters.benchmark_values()
    common = dict(
        n_parameters=len(parameters.NAMES), n_canonical=16,
        n_coefficients=len(charpoly.COEFFICIENTS),
        coefficient_names=" ".join(charpoly.COEFFICIENTS),
        parameter_lines=[f"{k:2d} {name:5s} {parameters.DESCRIPTIONS[name][0]} "
                         f"[{parameters.DESCRIPTIONS[name][1]}]"
                         for k, name in enumerate(parameters.NAMES)],
        index={name: k for k, name in enumerate(charpoly.COEFFICIENTS)},
        names=parameters.NAMES, descriptions=parameters.DESCRIPTIONS,
        benchmark=[(name, repr(float(bench[parameters.BY_NAME[name]]))) for name in parameters.NAMES],
        coefficient_list=list(charpoly.COEFFICIENTS),
        warm_run=WARM_RUN,
    )
    return {
        "c/bikegen_whipple.h": ("c/bikegen_whipple.h.j2", common),
        "c/bikegen_whipple.c": ("c/bikegen_whipple.c.j2", dict(
            common, programs=[program(f, "c", _DOCS[f.name()]) for f in fns])),
        "whipple.py": ("python/whipple.py.j2", dict(
            common, programs=[program(f, "numpy", _DOCS[f.name()]) for f in fns])),
        "__init__.py": ("python/__init__.py.j2", {}),
    }
