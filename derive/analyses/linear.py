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
import sympy as sp

from .. import charpoly, sx
from ..printer import program
from ..progress import step
from . import (Output, error_table, kernel_layout, kernels_context, parameter_lines,
               source_of)
from . import stability as nd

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
    "coefficients": "the per-design coefficient table of one design (the spec's coefficients)",
}


def sources(module):
    return [source_of(module), "derive/linearize.py", "derive/charpoly.py"]


def _matrix_exprs(lin, n):
    return [lin[name][i, j] for name in ("M", "C1", "K0", "K2") for i in range(n)
            for j in range(n)]


def functions(module, lin, table=None):
    """CasADi functions 'canonical' (p -> 4 n^2) and 'coefficients' (p -> the per-design
    table): the closed-form table of derive.charpoly (a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4, which
    the closed-form C kernels read) when :func:`closed_form` holds; otherwise the n-DOF table
    of :func:`stability_layout` (its ``columns``). Gravity is the parameter the declaration
    names ``gravity`` (default ``g``). ``table``: :func:`stability_layout` of ``lin`` when the
    caller has it already."""
    syms = module.SYMBOLS
    n = lin["M"].shape[0]
    canonical = sx.function("canonical", [syms], [_matrix_exprs(lin, n)], ["p"], ["canonical"])
    p = ca.SX.sym("p", len(syms))
    tr = sx.SXTranslator(syms, [p[k] for k in range(len(syms))])
    mats = {name: ca.vertcat(*[ca.horzcat(*[tr(lin[name][i, j]) for j in range(n)])
                               for i in range(n)])
            for name in ("M", "C1", "K0", "K2")}
    g = p[module.MODEL.names.index(module.MODEL.analyses["linear"].get("gravity", "g"))]
    layout, columns = table or stability_layout(lin)
    if closed_form(layout):
        speed = charpoly.speed_coefficients(mats["M"], mats["C1"], mats["K0"], mats["K2"], g=g)
        hurwitz = charpoly.hurwitz_coefficients(*speed)
        coefs = list(speed) + list(hurwitz)
        assert len(coefs) == len(charpoly.COEFFICIENTS)
    else:
        coefs = _generic_columns(mats, g, columns, n)
    coefficients = ca.Function("coefficients", [p], [ca.densify(ca.vertcat(*coefs))],
                               ["p"], ["coefficients"])
    return [canonical, coefficients]


def _generic_columns(mats, g, columns, n):
    """SX of the n-DOF table's columns: the layout's terms in the placeholder entries
    (``<matrix>_<i>_<j>``) and gravity, then the Hurwitz terms in the coefficient symbols."""
    names = [f"{m}_{i}_{j}" for m in ("M", "C1", "K0", "K2") for i in range(n) for j in range(n)]
    entries = [mats[m][i, j] for m in ("M", "C1", "K0", "K2") for i in range(n) for j in range(n)]
    symbols = [sp.Symbol(k) for k in names] + [sp.Symbol("gravity")]
    tr = sx.SXTranslator(symbols, entries + [g])
    out, by_name = [], {}
    for name, expr in columns:
        if expr.free_symbols <= set(symbols):           # a term of the polynomial
            value = tr(expr)
        else:                                           # a Hurwitz term, in the coefficients
            coef = sx.SXTranslator([sp.Symbol(k) for k in by_name], list(by_name.values()))
            value = coef(expr)
        by_name[name] = value
        out.append(value)
    return out


#: The Hurwitz columns of the n-DOF layout that are derive.charpoly's r0, r2, r4.
_CLOSED_D3 = ("D3_0", "D3_2", "D3_4")


def closed_form(layout):
    """True when a layout is the closed-form 2-DOF table's (the closed-form C kernels apply):
    two degrees of freedom and det K2 = 0."""
    return layout["degree"] == 4 and layout["columns"] == (list(charpoly.COEFFICIENTS[:8])
                                                          + list(_CLOSED_D3))


def stability_layout(lin):
    """The generic layout (derive.analyses.stability.table_spec) of the model's per-design
    table: the characteristic polynomial's coefficients c_{i,j} and the Lienard-Chipart
    conditions, for n degrees of freedom. Computed on placeholder matrices with the model's
    structural zeros (entries that are exactly 0), so it is a statement about the layout, not a
    symbolic expansion in the parameters. Returns (spec, columns) of table_spec.

    For two degrees of freedom with det K2 = 0 (the Whipple: K2's first column is zero) the
    closed-form table (derive.charpoly: a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4) is this layout
    exactly, D3_0, D3_2, D3_4 = r0, r2, r4 (checked here, symbolically), and
    :func:`closed_form` is true."""
    n = lin["M"].shape[0]
    mats = [sp.Matrix(n, n, lambda i, j, name=name: 0 if lin[name][i, j] == 0
                      else sp.Symbol(f"{name}_{i}_{j}"))
            for name in ("M", "C1", "K0", "K2")]
    g, v, s = sp.symbols("gravity speed laplace")
    layout = nd.charpoly_layout(*mats, g, v, s)
    conditions = nd.lienard_chipart_conditions(layout, 2 * n)
    spec, columns = nd.table_spec(layout, conditions, 2 * n)
    if closed_form(spec):
        closed = dict(zip(charpoly.COEFFICIENTS[8:], _CLOSED_D3))
        sym = nd.coefficient_symbols(layout)
        r = charpoly.hurwitz_coefficients(*(sym[k] for k in charpoly.COEFFICIENTS[:8]))
        exprs = dict(columns)
        for name, expr in zip(closed.values(), r):
            assert sp.expand(exprs[name] - expr) == 0, f"{name} differs from derive.charpoly"
    return spec, columns


def derive(module):
    model = module.MODEL
    decl = model.analyses["linear"]
    lin = module.linearized()
    with step(f"CasADi functions: {model.name} linear"):
        table = stability_layout(lin)
        fns = functions(module, lin, table)
    n = lin["M"].shape[0]
    base = model.output_name("linear")
    prefix = f"bg_{base}"
    bench = next(iter(model.nominal.values()))
    common = dict(
        base=base,
        errors=[list(e) for e in ERRORS],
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
    layout = table[0]
    closed = closed_form(layout)
    spec = {
        "prefix": prefix,
        "dof": n,
        # two degrees of freedom: closed-form C kernels (quartic roots, closed-form boundaries)
        "closed_form": closed,
        "coordinates": list(decl["coordinates"]),
        "inputs": list(decl["inputs"]),
        "units": dict(decl["units"]),
        "coefficients": list(charpoly.COEFFICIENTS) if closed else list(layout["columns"]),
        "gravity": decl.get("gravity", "g"),
        "stability": layout,
        "boundary_names": dict(decl["boundary_names"]),
        "warm_run": WARM_RUN,
        "kernels": kernel_layout(fns),
        "entry_points": ENTRY_POINTS if closed else {},
        "errors": error_table(ERRORS),
    }
    files = {f"{base}.py": ("python/kernels.py.j2", kernels_context(
        model, "linear", fns, _DOCS, __doc__))}
    if closed:                  # the C kernels are the closed-form 2-DOF ones
        files[f"c/bikegen_{base}.h"] = ("c/bikegen_whipple.h.j2", common)
        files[f"c/bikegen_{base}.c"] = ("c/bikegen_whipple.c.j2", dict(
            common, programs=[program(f, "c", _DOCS[f.name()]) for f in fns]))
    return Output(files=files, spec=spec, sources=sources(module))
