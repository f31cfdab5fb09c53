"""Characteristic polynomial and Lienard-Chipart stability conditions of an n-degree-of-freedom
linearized bicycle model, at derive time (SymPy).

References:

- R. Pozza (2009), "Dinamica della bicicletta", tesi di laurea, Universita di Padova, ch. 3:
  the characteristic polynomial of M s^2 + C s + K, the Hurwitz determinants and the
  Lienard-Chipart conditions (ch. 3.1.1), worked out for n = 2 (derive/charpoly.py).
- F. R. Gantmacher (1959), "The Theory of Matrices", vol. II, ch. XV, sec. 13: the
  Lienard-Chipart criterion (form 3, used here).
- L. Orlando (1911), "Sul problema di Hurwitz relativo alle parti reali delle radici di
  un'equazione algebrica", Math. Ann. 71:233 (Gantmacher, ch. XV, sec. 7): the last
  Hurwitz determinant in terms of the roots.

Model (Meijaard et al. 2007, eq. 2.1): M q'' + v C1 q' + (g K0 + v^2 K2) q = f, with n x n
matrices M, C1, K0, K2, forward speed v (m/s), gravity g (m/s^2). Its characteristic polynomial,
of degree N = 2n in s (1/s),

    det(M s^2 + v C1 s + g K0 + v^2 K2) = sum_{i=0}^{N} a_i(v) s^(N-i),
    a_i(v) = sum_j c_{i,j} v^j,

has c_{i,j} != 0 only for j = i, i - 2, ... >= 0: giving s and v weight 1, every entry is a sum
of terms of weight 2 (M s^2, C1 v s, K2 v^2) and weight 0 (g K0), so a product of n entries with
k factors from K0 has weight N - 2k = (N - i) + j, i.e. j = i - 2k and c_{i,j} carries g^k.

Hurwitz determinants (Pozza ch. 3.1.1; Gantmacher XV.6): Delta_k = det H_k, with the k x k
matrix (H_k)_{rc} = a_{2c-r} (1-based, a_m = 0 outside 0..N):

    Delta_1 = a1,  Delta_2 = a1 a2 - a0 a3,  Delta_3 = a3 (a1 a2 - a0 a3) - a1^2 a4, ...

Lienard-Chipart (Gantmacher XV.13, form 3): with a0 > 0 (det M > 0), all roots have negative
real part iff

    a_N > 0, a_{N-1} > 0, a_{N-3} > 0, ..., a_1 > 0  and  Delta_{N-1} > 0, Delta_{N-3} > 0, ...,
    Delta_3 > 0

(Delta_1 = a_1 is already a coefficient condition). For N = 4: a4, a3, a1 > 0 and Delta_3 > 0,
Pozza eq. (3.12). Each condition is a polynomial in v whose powers have one parity (a_i: that of
i; Delta_k: that of k (k + 1) / 2), so it is v^m P(v^2) with P a polynomial in x = v^2.

Boundaries. Stability changes only where a root crosses the imaginary axis: a real root
through 0 (a_N = 0: divergence, the Whipple's capsize) or a pair s = +-i omega (Hopf, the
Whipple's weave). Orlando's formula, with roots s_1 .. s_N,

    Delta_{N-1} = (-1)^(N (N-1) / 2) a0^(N-1) prod_{i<j} (s_i + s_j),

says Delta_{N-1} = 0 exactly when two roots sum to zero: a pair +-i omega (omega real, a
crossing) or a pair +-sigma (sigma real) or a quadruple +-sigma +-i omega, which are not. Writing
a_0 s^N + ... = E(s^2) + s O(s^2), a pair {s, -s} are roots iff y = s^2 is a common root of E and
O; the pair is imaginary iff y < 0, and then omega = sqrt(-y).
"""

import itertools
from collections import defaultdict, namedtuple

import sympy as sp

#: Letters of the coefficient names: a_i is named LETTERS[i] (a0 b1 c0 c2 ... as in Pozza App. B).
LETTERS = "abcdefghijk"

#: One nonzero coefficient c_{i,j} of v^j in a_i (the coefficient of s^(N-i)).
Term = namedtuple("Term", "name i j expr")


def _expand_is_zero(expr):
    return sp.expand(expr) == 0


def _sign(perm):
    """Sign of a permutation given as a tuple of indices."""
    inversions = sum(1 for a, b in itertools.combinations(perm, 2) if a > b)
    return -1 if inversions % 2 else 1


def charpoly_layout(M, C1, K0, K2, g, v, s, is_zero=_expand_is_zero, C0=None):
    """Nonzero coefficients c_{i,j} of det(M s^2 + v C1 s + g K0 + v^2 K2) (n x n SymPy matrices),
    or of det(M s^2 + (C0 + v C1) s + g K0 + v^2 K2) with a speed-independent damping ``C0``.

    Returns Terms (name, i, j, expr), ordered by i then j, with name = LETTERS[i] + str(j) and
    expr = g^((i - j) / 2) times a sum of signed products of matrix entries (the Leibniz
    expansion, collected by the powers of s and v: each entry contributes one of its four parts
    M, C1, K0, K2). With ``C0`` (five parts) the weights no longer fix the powers of g, and j
    takes every value 0..i: the expression then carries g inside (g times each K0 factor).
    Terms for which ``is_zero(expr)`` holds are left out; the default expands
    (exact for polynomial entries; pass ``derive.identities.is_identity`` for entries with
    sin/cos of the steer axis tilt). ``v`` (speed) and ``s`` (Laplace variable) must not occur
    in the matrices or in ``g``: the coefficients are independent of both.
    """
    named = [("M", M), ("C1", C1), ("K0", K0), ("K2", K2), ("g", sp.Matrix([g]))]
    if C0 is not None:
        named.append(("C0", C0))
    for name, part in named:
        if any(e.has(v) or e.has(s) for e in part):
            raise ValueError(f"{name} depends on the speed or the Laplace variable")
    n = M.shape[0]
    N = 2 * n
    # (s power, v power, part) of each part of an entry
    if C0 is None:
        parts = ((2, 0, M), (1, 1, C1), (0, 0, K0), (0, 2, K2))
    else:
        parts = ((2, 0, M), (1, 0, C0), (1, 1, C1), (0, 0, g * K0), (0, 2, K2))
    products = defaultdict(list)
    for perm in itertools.permutations(range(n)):
        sign = _sign(perm)
        choices = [[(ps, pv, part[r, c]) for ps, pv, part in parts if part[r, c] != 0]
                   for r, c in enumerate(perm)]
        for combo in itertools.product(*choices):
            i = N - sum(ps for ps, _, _ in combo)
            j = sum(pv for _, pv, _ in combo)
            products[(i, j)].append(sign * sp.Mul(*(e for _, _, e in combo)))
    terms = []
    for i in range(N + 1):
        for j in range(i % 2 if C0 is None else 0, i + 1, 2 if C0 is None else 1):
            body = sp.Add(*products.get((i, j), []))
            if body == 0 or is_zero(body):
                continue
            factor = g ** ((i - j) // 2) if C0 is None else 1
            terms.append(Term(LETTERS[i] + str(j), i, j, factor * body))
    return terms


def has_parity(layout):
    """True when every term c_{i,j} has j = i mod 2 (no speed-independent damping): then a_i is
    v^(i mod 2) times a polynomial in x = v^2, and so is every condition."""
    return all((t.i - t.j) % 2 == 0 for t in layout)


def coefficient_symbols(layout):
    """Plain SymPy symbols named after the layout's terms: {name: Symbol(name)}."""
    return {t.name: sp.Symbol(t.name) for t in layout}


def hurwitz_determinant(a, k):
    """Delta_k of a_0 s^N + ... + a_N (``a`` = [a_0, ..., a_N]): det of (H_k)_{rc} = a_{2c-r}."""
    N = len(a) - 1

    def entry(r, c):                  # 0-based row r, column c: a_{2(c+1) - (r+1)}
        m = 2 * c - r + 1
        return a[m] if 0 <= m <= N else 0

    return sp.Matrix(k, k, entry).det(method="berkowitz")


def _speed_polynomials(layout, N, v):
    """a_i(v) = sum_j c_{i,j} v^j over the coefficient symbols, as SymPy Polys in v."""
    sym = coefficient_symbols(layout)
    gens = (v,) + tuple(sym[t.name] for t in layout)
    a = [sp.Poly(0, *gens) for _ in range(N + 1)]
    for t in layout:
        a[t.i] += sp.Poly(sym[t.name] * v**t.j, *gens)
    return a, gens


def _as_condition(kind, name, index_key, index, poly):
    """Condition dict from a Poly in (v, coefficient symbols): v^shift sum_p expr_p v^p."""
    v, *symbols = poly.gens
    by_power = defaultdict(list)
    for (p, *exponents), coeff in poly.terms():
        by_power[p].append(coeff * sp.Mul(*(x**e for x, e in zip(symbols, exponents))))
    powers = sorted(by_power)
    shift = powers[0] if powers else 0
    terms = [(p - shift, sp.Add(*by_power[p])) for p in powers]
    return {"kind": kind, "name": name, index_key: index, "shift": shift, "terms": terms}


def lienard_chipart_conditions(layout, N):
    """The Lienard-Chipart conditions of a layout of degree N, as polynomials in v.

    Conditions (all > 0; a0 > 0 is assumed): the coefficients a_N, a_{N-1}, a_{N-3}, ..., a_1
    (kind "coefficient", key "i"), then the Hurwitz determinants Delta_{N-1}, Delta_{N-3}, ...,
    Delta_3 (kind "hurwitz", key "order"). Each is a dict {"kind", "name", "i" | "order",
    "shift": m, "terms": [(p, expr)]}: the condition is v^m sum_p expr v^p, p even, ascending,
    expr a polynomial in the coefficient symbols (:func:`coefficient_symbols`). Names: "a4" for
    a_4 (not to be confused with the term "a0" = c_{0,0}), "D3" for Delta_3.
    """
    v = sp.Symbol("v")
    a, gens = _speed_polynomials(layout, N, v)
    conditions = []
    for i in [N] + list(range(N - 1, 0, -2)):
        conditions.append(_as_condition("coefficient", f"a{i}", "i", i, a[i]))
    a_sym = sp.symbols(f"alpha0:{N + 1}")
    for k in range(N - 1, 2, -2):
        delta = sp.Poly(hurwitz_determinant(list(a_sym), k), *a_sym)
        total = sp.Poly(0, *gens)
        for exponents, coeff in delta.terms():
            product = sp.Poly(coeff, *gens)
            for ai, e in zip(a, exponents):
                if e:
                    product *= ai**e
            total += product
        conditions.append(_as_condition("hurwitz", f"D{k}", "order", k, total))
    return conditions


def boundary_conditions(N):
    """Names of the conditions whose roots can be stability boundaries: ``divergence`` (a_N = 0,
    a real root through 0) and ``oscillatory`` (Delta_{N-1} = 0, a pair +-i omega when
    y = s^2 < 0 is the common root of E and O; for N = 2, Delta_1 = a_1)."""
    return {"divergence": f"a{N}", "oscillatory": f"D{N - 1}" if N - 1 >= 3 else "a1"}


def table_spec(layout, conditions, N):
    """The per-design coefficient table of a layout and its conditions, for the run time.

    Returns (spec, columns). ``columns`` lists (name, expr) of every table column in order: the
    layout's terms (expr in the matrix entries), then each Hurwitz condition's terms, named
    "<condition>_<power>" (expr in the coefficient symbols). ``spec`` is the JSON-able
    description bikegen.stability reads:

        {"degree": N,
         "coefficients": [{"name", "i", "j", "column"}, ...],           # c_{i,j}
         "conditions": [{"kind": "coefficient" | "hurwitz", "name", "i" | "order", "shift",
                         "terms": [{"power", "name", "column"}, ...]}, ...],
         "divergence": name of the a_N condition, "oscillatory": name of Delta_{N-1},
         "parity": has_parity(layout), "columns": [name, ...]}

    A condition is v^shift sum_terms table[column] v^power (powers even when ``parity``).
    """
    sym = coefficient_symbols(layout)
    columns = [(t.name, t.expr) for t in layout]
    column_of = {t.name: k for k, t in enumerate(layout)}
    by_symbol = {sym[t.name]: t.name for t in layout}
    spec_conditions = []
    for cond in conditions:
        terms = []
        for p, expr in cond["terms"]:
            if cond["kind"] == "coefficient":
                name = by_symbol[expr]
            else:
                name = f"{cond['name']}_{p}"
                column_of[name] = len(columns)
                columns.append((name, expr))
            terms.append({"power": p, "name": name, "column": column_of[name]})
        key = "i" if cond["kind"] == "coefficient" else "order"
        spec_conditions.append({"kind": cond["kind"], "name": cond["name"], key: cond[key],
                                "shift": cond["shift"], "terms": terms})
    spec = {"degree": N,
            "coefficients": [{"name": t.name, "i": t.i, "j": t.j, "column": column_of[t.name]}
                             for t in layout],
            "conditions": spec_conditions,
            **boundary_conditions(N),
            "parity": has_parity(layout),
            "columns": [name for name, _ in columns]}
    return spec, columns
