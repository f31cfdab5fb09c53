"""Exact checking primitives of the claims of Pozza (2009), "Dinamica della bicicletta" (printed
forms: derive.references.pozza2009): an expression in the benchmark parameters, or in Hand's
symbols, vanishes identically; generic 2 x 2 matrices for identities that hold for every M, C,
K."""

import sympy as sp

from ... import identities
from ...references import pozza2009 as pz
from .reference import B


def zero(expr):
    """Exact: expr (benchmark parameters, sin/cos of lam, v) vanishes identically."""
    return identities.canonical(sp.expand_trig(sp.sympify(expr))) == 0


def hand_zero(expr):
    """Exact: expr in Hand's symbols vanishes identically (lambda -> lam, then as :func:`zero`)."""
    return zero(sp.sympify(expr).xreplace({pz.lam: B["lam"]}))


def generic_matrix(name):
    """A 2 x 2 matrix of independent real symbols ``name11`` .. ``name22``."""
    return sp.Matrix(2, 2, sp.symbols(f"{name}11 {name}12 {name}21 {name}22", real=True))
