"""Analysis ``linear``: the linearized model M q'' + v C1 q' + (g K0 + v^2 K2) q = f about the
model's reference motion, its characteristic polynomial, stability and boundaries.

The model module supplies ``linearized()`` (dict of the n x n SymPy matrices 'M', 'C1', 'K0',
'K2' in the model's parameter ``SYMBOLS``; q = the declared coordinates). Two CasADi functions of
the parameters are printed, to C99 and to numpy: ``canonical`` (M, C1, K0, K2, row-major) and
``coefficients`` (the per-design coefficient table of ``derive.charpoly``: a0 b1 c0 c2 d1 d3 e0
e2 of the characteristic polynomial and r0 r2 r4 of its Hurwitz determinant Delta3 / v^2, built
on the SX matrices so the polynomial shares their subexpressions). Pozza (2009), ch. 3 and
App. B; Meijaard et al. (2007), eq. (2.1).
"""

import casadi as ca

from .. import charpoly, sx
from ..printer import program
from ..progress import step
from . import (Output, error_table, kernel_layout, kernels_context, parameter_lines,
               source_of)

#: Speeds per warm-started run of the grid eigenvalue kernel (BG_WHIPPLE_WARM_RUN in C, the
#: spec's ``warm_run``): it restarts cold at speed indices that are multiples of this.
WARM_RUN = 4096

#: Error codes of the linear kernels: (code, C name, message). BG_OK = 0.
ERRORS = (
    (1, "NULL", "a required pointer is NULL"),
    (2, "SIZE", "a count is negative"),
    (3, "NONFINITE", "an input is NaN or infinite"),
    (4, "DOMAIN", "input outside the model's domain (det M <= 0 or no finite roots)"),
    (5, "INDEX", "a design index is out of range"),
)

#: C entry points ``<prefix>_<name>`` and their argument types (i64: int64_t, ptr: an array).
ENTRY_POINTS = {
    "canonical": ["i64", "ptr", "ptr"],
    "coefficients": ["i64", "ptr", "ptr"],
    "charpoly": ["i64", "i64", "ptr", "ptr", "ptr", "ptr"],
    "eigenvalues": ["i64", "i64", "ptr", "ptr", "ptr", "ptr"],
    "is_stable": ["i64", "i64", "ptr", "ptr", "ptr", "ptr"],
    "charpoly_grid": ["i64", "ptr", "i64", "ptr", "i64", "i64", "ptr"],
    "eigenvalues_grid": ["i64", "ptr", "i64", "ptr", "i64", "i64", "ptr"],
    "is_stable_grid": ["i64", "ptr", "i64", "ptr", "i64", "i64", "ptr"],
    "boundaries": ["i64", "ptr", "ptr", "ptr"],
}

_DOCS = {
    "canonical": "M, C1, K0, K2 (row-major n x n each) of one design, derive.linearize",
    "coefficients": "a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 of one design, derive.charpoly",
}


def sources(module):
    return [source_of(module), "derive/linearize.py", "derive/charpoly.py"]


def _matrix_exprs(lin, n):
    return [lin[name][i, j] for name in ("M", "C1", "K0", "K2") for i in range(n)
            for j in range(n)]


def functions(module, lin):
    """CasADi functions 'canonical' (p -> 4 n^2) and 'coefficients' (p -> 11)."""
    syms = module.SYMBOLS
    n = lin["M"].shape[0]
    if n != 2:
        raise NotImplementedError(f"{module.MODEL.name}: the linear kernels need n = 2 "
                                  f"degrees of freedom, got {n}")
    canonical = sx.function("canonical", [syms], [_matrix_exprs(lin, n)], ["p"], ["canonical"])
    p = ca.SX.sym("p", len(syms))
    tr = sx.SXTranslator(syms, [p[k] for k in range(len(syms))])
    mats = {name: ca.vertcat(*[ca.horzcat(*[tr(lin[name][i, j]) for j in range(n)])
                               for i in range(n)])
            for name in ("M", "C1", "K0", "K2")}
    g = p[module.MODEL.names.index("g")]
    speed = charpoly.speed_coefficients(mats["M"], mats["C1"], mats["K0"], mats["K2"], g=g)
    hurwitz = charpoly.hurwitz_coefficients(*speed)
    coefs = list(speed) + list(hurwitz)
    assert len(coefs) == len(charpoly.COEFFICIENTS)
    coefficients = ca.Function("coefficients", [p], [ca.densify(ca.vertcat(*coefs))],
                               ["p"], ["coefficients"])
    return [canonical, coefficients]


def derive(module):
    model = module.MODEL
    decl = model.analyses["linear"]
    lin = module.linearized()
    with step(f"CasADi functions: {model.name} linear"):
        fns = functions(module, lin)
    n = lin["M"].shape[0]
    base = model.output_name("linear")
    prefix = f"bg_{base}"
    bench = next(iter(model.nominal.values()))
    common = dict(
        n_parameters=len(model.names), n_canonical=4 * n * n,
        n_coefficients=len(charpoly.COEFFICIENTS),
        coefficient_names=" ".join(charpoly.COEFFICIENTS),
        parameter_lines=parameter_lines(model),
        index={name: k for k, name in enumerate(charpoly.COEFFICIENTS)},
        names=model.names,
        descriptions={p.name: (p.meaning, p.unit) for p in model.parameters},
        benchmark=[(name, repr(float(bench[name]))) for name in model.names],
        coefficient_list=list(charpoly.COEFFICIENTS),
        warm_run=WARM_RUN,
    )
    spec = {
        "prefix": prefix,
        "dof": n,
        "coordinates": list(decl["coordinates"]),
        "inputs": list(decl["inputs"]),
        "units": dict(decl["units"]),
        "coefficients": list(charpoly.COEFFICIENTS),
        "warm_run": WARM_RUN,
        "kernels": kernel_layout(fns),
        "entry_points": ENTRY_POINTS,
        "errors": error_table(ERRORS),
    }
    return Output(files={
        f"c/bikegen_{base}.h": ("c/bikegen_whipple.h.j2", common),
        f"c/bikegen_{base}.c": ("c/bikegen_whipple.c.j2", dict(
            common, programs=[program(f, "c", _DOCS[f.name()]) for f in fns])),
        f"{base}.py": ("python/kernels.py.j2", kernels_context(
            model, "linear", fns, _DOCS, __doc__)),
    }, spec=spec, sources=sources(module))
