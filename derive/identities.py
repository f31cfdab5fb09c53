"""Exact identity checks for expressions in the benchmark parameters.

Two independent ways, both exact:

- :func:`canonical` rewrites an expression as a rational function of the parameters with
  sin(lam), cos(lam) replaced by symbols S, Co and the numerator reduced modulo S^2 + Co^2 - 1
  (a Groebner-basis normal form, lexicographic in (S, Co, parameters)). Two expressions are
  equal for all parameter values iff their canonical forms are equal; ``canonical(a - b) == 0``
  is a proof of ``a == b``.
- :func:`rational_points` evaluates expressions exactly at random rational parameter points, with
  sin(lam), cos(lam) taken from the rational parameterization ((1 - t^2), 2 t)/(1 + t^2), so no
  rounding enters; agreement at many random points confirms an identity (Schwartz-Zippel).
"""

import random

import sympy as sp

from .models import whipple as par

S, Co = sp.symbols("S_lam C_lam", real=True)
_lam = par.BY_NAME["lam"]


def to_algebraic(expr):
    """sin(lam) -> S, cos(lam) -> Co, sqrt(S^2 + Co^2) -> 1 (expr must use lam only in sin/cos)."""
    expr = sp.sympify(expr).xreplace({sp.sin(_lam): S, sp.cos(_lam): Co})
    expr = expr.replace(lambda e: e.is_Pow and sp.expand(e.base - (S**2 + Co**2)) == 0,
                        lambda e: sp.Integer(1))
    if expr.has(_lam):
        raise ValueError("lam appears outside sin(lam), cos(lam)")
    return expr


def _gens(expr):
    others = sorted((s for s in expr.free_symbols if s not in (S, Co)), key=lambda s: s.name)
    return [S, Co] + others


def canonical(expr):
    """Canonical form of ``expr`` modulo sin^2 + cos^2 = 1, as a SymPy expression in S, Co."""
    expr = sp.together(to_algebraic(expr))
    num, den = sp.fraction(expr)
    num = sp.expand(num)
    den = sp.expand(den)
    if num == 0:
        return sp.Integer(0)
    gens = _gens(num + den)
    ideal = [S**2 + Co**2 - 1]
    _, num_r = sp.reduced(num, ideal, *gens, order="lex")
    _, den_r = sp.reduced(den, ideal, *gens, order="lex")
    if num_r == 0:
        return sp.Integer(0)
    return sp.cancel(num_r / den_r)


def is_identity(expr):
    """True iff ``expr`` is identically zero for all parameter values (exact)."""
    return canonical(expr) == 0


def random_point(rng, names=par.NAMES):
    """A random rational parameter point: a dict symbol -> Rational, plus S, Co exact.

    Values are positive, so the denominators of the closed forms (masses, radii, wheelbase)
    cannot vanish; signs play no part in a polynomial identity."""
    point = {}
    for name in names:
        if name == "lam":
            continue
        point[par.BY_NAME[name]] = sp.Rational(rng.randint(1, 997), rng.randint(1, 97))
    t = sp.Rational(rng.randint(-60, 60), rng.randint(1, 97))
    point[S] = 2 * t / (1 + t**2)
    point[Co] = (1 - t**2) / (1 + t**2)
    return point


def rational_points(exprs, count=5, seed=0):
    """Exact values of each expression at ``count`` random rational points (list of lists)."""
    rng = random.Random(seed)
    alg = [to_algebraic(e) for e in exprs]
    out = []
    for _ in range(count):
        pt = random_point(rng)
        out.append([sp.nsimplify(a.xreplace(pt)) for a in alg])
    return out
