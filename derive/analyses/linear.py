"""Analysis ``linear``: the linearized model M q'' + (C0 + v C1) q' + (g K0 + v^2 K2) q = f about
the model's reference motion (C0 = 0 but for speed-independent damping), its characteristic
polynomial, stability and boundaries.

The model module supplies ``linearized()`` (dict of the n x n SymPy matrices 'M', 'C0', 'C1',
'K0', 'K2' in the model's parameter ``SYMBOLS`` and derived quantities ``DERIVED``; q = the
declared coordinates). Two CasADi functions of the parameters are printed, to C99 and to numpy:
``canonical`` (M, C1, K0, K2, row-major; C0 after M when it is not zero) and ``coefficients``
(the per-design table: for two degrees of freedom with det K2 = 0 that of ``derive.charpoly``,
a0 b1 c0 c2 d1 d3 e0 e2 of the characteristic polynomial and r0 r2 r4 of its Hurwitz
determinant Delta3 / v^2; otherwise the n-DOF table of ``derive.analyses.stability``), built on
the SX matrices so the polynomial shares their subexpressions. Pozza (2009), ch. 3 and App. B;
Meijaard et al. (2007), eq. (2.1).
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

def _docs(names):
    return {
        "canonical": f"{', '.join(names)} (row-major n x n each) of one design, derive.linearize",
        "coefficients": "the per-design coefficient table of one design (the spec's coefficients)",
    }


def sources(module):
    return [source_of(module), "derive/linearize.py", "derive/charpoly.py"]


def matrix_names(lin):
    """The canonical matrices of a linearization, in kernel order: M, C1, K0, K2, with C0 (the
    speed-independent damping) after M when it is not zero."""
    damped = "C0" in lin and not lin["C0"].is_zero_matrix
    return ("M", "C0", "C1", "K0", "K2") if damped else ("M", "C1", "K0", "K2")


def _matrix_exprs(lin, n):
    return [lin[name][i, j] for name in matrix_names(lin) for i in range(n) for j in range(n)]


def translator(module, p, symbols=(), targets=()):
    """SymPy -> SX of a model's parameter symbols (SX entries of ``p``), of its derived
    quantities (``module.DERIVED``: symbol -> expression in the parameters) and of further
    ``symbols`` (-> ``targets``: coordinates, speeds, torques); used by every analysis."""
    syms = list(module.SYMBOLS)
    ps = [p[k] for k in range(len(syms))]
    base = sx.SXTranslator(syms, ps)
    derived = getattr(module, "DERIVED", {})
    extra = sorted(derived, key=lambda sym: sym.name)
    return sx.SXTranslator(list(symbols) + syms + extra,
                           list(targets) + ps + [base(derived[d]) for d in extra])


def functions(module, lin, table=None):
    """CasADi functions 'canonical' (p -> 4 n^2) and 'coefficients' (p -> the per-design
    table): the closed-form table of derive.charpoly (a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4, which
    the closed-form C kernels read) when :func:`closed_form` holds; otherwise the n-DOF table
    of :func:`stability_layout` (its ``columns``). Gravity is the parameter the declaration
    names ``gravity`` (default ``g``). ``table``: :func:`stability_layout` of ``lin`` when the
    caller has it already."""
    syms = module.SYMBOLS
    n = lin["M"].shape[0]
    p = ca.SX.sym("p", len(syms))
    tr = translator(module, p)
    names = matrix_names(lin)
    canonical = ca.Function("canonical", [p], [ca.densify(ca.vertcat(
        *[tr(e) for e in _matrix_exprs(lin, n)]))], ["p"], ["canonical"])
    mats = {name: ca.vertcat(*[ca.horzcat(*[tr(lin[name][i, j]) for j in range(n)])
                               for i in range(n)])
            for name in names}
    gravity = module.MODEL.analyses["linear"].get("gravity", "g")
    g = p[module.MODEL.names.index(gravity)] if gravity else ca.SX(1.0)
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
    names = [f"{m}_{i}_{j}" for m in mats for i in range(n) for j in range(n)]
    entries = [mats[m][i, j] for m in mats for i in range(n) for j in range(n)]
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
    names = matrix_names(lin)
    mats = {name: sp.Matrix(n, n, lambda i, j, name=name: 0 if lin[name][i, j] == 0
                            else sp.Symbol(f"{name}_{i}_{j}"))
            for name in names}
    g, v, s = sp.symbols("gravity speed laplace")
    layout = nd.charpoly_layout(mats["M"], mats["C1"], mats["K0"], mats["K2"], g, v, s,
                                C0=mats.get("C0"))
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


def _c_horner(columns, var):
    """C expression of sum_p c[column_p] var^p ({power: column}) in Horner's order."""
    if not columns:
        return "0.0"
    top = max(columns)
    expr = f"c[{columns[top]}]"
    for power in range(top - 1, -1, -1):
        expr = f"{var} * ({expr})" if power not in columns else f"c[{columns[power]}] + {var} * ({expr})"
    return expr


def _c_speed_power(expr, m):
    """C expression of v^m (expr)."""
    factors = ["v2"] * (m // 2) + ["v"] * (m % 2)
    return " * ".join(factors + [f"({expr})"]) if factors else expr


def c_table_expressions(layout):
    """C expressions, in the table ``c`` and the speed ``v`` (``v2`` = v * v), of the
    characteristic polynomial's a_0 .. a_N and of each Lienard-Chipart condition being > 0,
    Horner in v^2 with parity (a_i = v^(i mod 2) P_i(v^2)), else in v: what the n-DOF C kernels
    evaluate (the numpy runtime evaluates the same layout in bikegen.stability)."""
    parity = layout.get("parity", True)
    var = "v2" if parity else "v"
    columns = [{} for _ in range(layout["degree"] + 1)]
    for c in layout["coefficients"]:
        power = (c["j"] - c["i"] % 2) // 2 if parity else c["j"]
        columns[c["i"]][power] = c["column"]
    polynomial = []
    for i, cols in enumerate(columns):
        expr = _c_horner(cols, var)
        polynomial.append(f"v * ({expr})" if parity and i % 2 else expr)
    conditions = []
    for cond in layout["conditions"]:
        step = 2 if parity else 1
        cols = {t["power"] // step: t["column"] for t in cond["terms"]}
        conditions.append(f"{_c_speed_power(_c_horner(cols, var), cond['shift'])} > 0.0")
    return polynomial, conditions


#: Eigenvalues a mode of each kind takes: an oscillation is a complex-conjugate pair, a real
#: mode one real eigenvalue, a pair either of those two (a degree of freedom's two roots).
MODE_KINDS = {"oscillatory": 2, "real": 1, "pair": 2}
#: A mode's optional speed: of the modes with the same coordinates, every 'slow' one's
#: eigenvalues are smaller in modulus than every 'fast' one's.
MODE_SPEEDS = ("slow", "fast")
#: Where a mode is named: at the top of a sweep from rest ('speed', the default) or at rest.
MODE_AT = ("speed", "rest")


def mode_declarations(decl, n):
    """The declared modes of motion (``decl["modes"]``, optional: name, kind of MODE_KINDS, the
    coordinates that dominate its eigenvectors, optionally a speed of MODE_SPEEDS and where it
    is named, of MODE_AT), checked: 2 n eigenvalues in all, known
    coordinates, and the boundary names among them (the oscillatory boundary an oscillatory
    mode's, the divergence a real mode's). The runtime names eigenvalues by them
    (bikegen.modes)."""
    out, names = [], {}
    if not decl.get("modes"):
        return out                 # none declared: the runtime calls the eigenvalues 'mode k'
    for m in decl["modes"]:
        if m["kind"] not in MODE_KINDS:
            raise ValueError(f"mode {m['name']!r}: kind {m['kind']!r} not one of "
                             f"{', '.join(MODE_KINDS)}")
        unknown = set(m["coordinates"]) - set(decl["coordinates"])
        if unknown or not m["coordinates"]:
            raise ValueError(f"mode {m['name']!r}: coordinates {sorted(unknown)} are not the "
                             f"model's {decl['coordinates']}")
        if m["name"] in names:
            raise ValueError(f"mode {m['name']!r} declared twice")
        if m.get("speed") not in (None,) + MODE_SPEEDS:
            raise ValueError(f"mode {m['name']!r}: speed {m['speed']!r} not one of "
                             f"{', '.join(MODE_SPEEDS)}")
        if m.get("at", "speed") not in MODE_AT:
            raise ValueError(f"mode {m['name']!r}: at {m['at']!r} not one of "
                             f"{', '.join(MODE_AT)}")
        names[m["name"]] = m["kind"]
        out.append({"name": m["name"], "kind": m["kind"],
                    "coordinates": list(m["coordinates"]), "speed": m.get("speed"),
                    "at": m.get("at", "speed")})
    total = sum(MODE_KINDS[m["kind"]] for m in out)
    if total != 2 * n:
        raise ValueError(f"the modes take {total} eigenvalues, the model has {2 * n}")
    for boundary, kinds in (("oscillatory", ("oscillatory",)), ("divergence", ("real",))):
        name = decl["boundary_names"][boundary]
        if names.get(name) not in kinds:
            raise ValueError(f"{boundary} boundary {name!r}: not a declared {kinds[0]} mode")
    return out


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
        n_parameters=len(model.names), n_canonical=len(matrix_names(lin)) * n * n,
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
        "matrices": list(matrix_names(lin)),
        "coordinates": list(decl["coordinates"]),
        "inputs": list(decl["inputs"]),
        "units": dict(decl["units"]),
        "coefficients": list(charpoly.COEFFICIENTS) if closed else list(layout["columns"]),
        "gravity": decl.get("gravity", "g"),      # None: K0 is the whole stiffness at rest
        "stability": layout,
        "boundary_names": dict(decl["boundary_names"]),
        "modes": mode_declarations(decl, n),
        "warm_run": WARM_RUN,
        "kernels": kernel_layout(fns),
        "entry_points": (ENTRY_POINTS if closed else
                         {k: sig for k, sig in ENTRY_POINTS.items() if k != "boundaries"}),
        "errors": error_table(ERRORS),
    }
    docs = _docs(matrix_names(lin))
    files = {f"{base}.py": ("python/kernels.py.j2", kernels_context(
        model, "linear", fns, docs, __doc__))}
    programs = [program(f, "c", docs[f.name()]) for f in fns]
    if closed:                  # the C kernels are the closed-form 2-DOF ones
        files[f"c/bikegen_{base}.h"] = ("c/bikegen_whipple.h.j2", common)
        files[f"c/bikegen_{base}.c"] = ("c/bikegen_whipple.c.j2", dict(
            common, programs=programs))
    else:                       # the n-DOF kernels: the layout's table, degree-N roots
        polynomial, conditions = c_table_expressions(layout)
        names = list(layout["columns"])
        nd_context = dict(
            common, programs=programs, title=model.title, dof=n, degree=2 * n,
            coordinates=list(decl["coordinates"]), matrices=list(matrix_names(lin)),
            damping="(C0 + v C1)" if "C0" in matrix_names(lin) else "v C1",
            stiffness=("(g K0 + v^2 K2)" if decl.get("gravity", "g") else "(K0 + v^2 K2)"),
            n_coefficients=len(names), a0=layout["coefficients"][0]["column"],
            coefficient_lines=[" ".join(names[k:k + 12]) for k in range(0, len(names), 12)],
            condition_lines=[f"{c['name']} = v^{c['shift']} ({' + '.join(t['name'] + (' v^' + str(t['power']) if t['power'] else '') for t in c['terms'])}) > 0" for c in layout["conditions"]],
            variable="v^2" if layout.get("parity", True) else "v",
            polynomial=polynomial, conditions=conditions)
        files[f"c/bikegen_{base}.h"] = ("c/bikegen_linear.h.j2", nd_context)
        files[f"c/bikegen_{base}.c"] = ("c/bikegen_linear.c.j2", nd_context)
    return Output(files=files, spec=spec, sources=sources(module))
