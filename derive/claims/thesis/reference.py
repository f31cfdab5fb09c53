"""The project's side of every check of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the Whipple model (derive.models.whipple), our M, C1, K0, K2
(derive.linearize) and characteristic polynomial coefficients (derive.charpoly), the benchmark
point, and the primitive bicycle of ch. 3.2 and App. C. ``B`` maps the benchmark parameters' names
to their symbols, ``v`` is the speed. The model's module (derive.models.whipple) is imported
here only; the other modules take ``whipple`` from here."""

import functools

import sympy as sp

from ... import charpoly, linearize
from ...models import whipple
from ...models import whipple as par


B = par.BY_NAME
v = par.v


@functools.lru_cache(maxsize=None)
def ours():
    """Our M, C1, K0, K2 and charpoly coefficients (benchmark parameters)."""
    lin = linearize.cached()
    names = ("a0", "b1", "c0", "c2", "d1", "d3", "e0", "e2")
    coef = dict(zip(names, charpoly.speed_coefficients(lin["M"], lin["C1"], lin["K0"], lin["K2"])))
    r0, r2, r4 = charpoly.hurwitz_coefficients(*[coef[n] for n in names])
    coef.update(r0=r0, r2=r2, r4=r4)
    return lin, coef


def model():
    """The nonlinear Whipple model of derive.models.whipple (derived once per process)."""
    return whipple.model()


def benchmark_point():
    """Exact values of the benchmark parameters (derive.models.whipple)."""
    return par.benchmark_values()


def primitive(with_wheels=False):
    """ch. 3.2 in benchmark parameters: lam = 0, c = 0 (so c_f = c cos lam = 0), front mass centre
    on the steer axis (d = 0: with lam = c = 0, xH = w), and without wheels' spin momenta
    (IRyy = IFyy = 0, so H_f = H_t = 0) unless ``with_wheels``."""
    sub = {B["lam"]: 0, B["c"]: 0, B["xH"]: B["w"]}
    if not with_wheels:
        sub.update({B["IRyy"]: 0, B["IFyy"]: 0})
    return sub


def made(sub):
    """The benchmark point with the substitution ``sub`` (e.g. :func:`primitive`) applied."""
    pt = dict(benchmark_point())
    pt.update({k: sp.sympify(val).xreplace(pt) for k, val in sub.items()})
    return pt


def num(expr, point):
    """``expr`` at ``point`` as a float (30 digits before rounding)."""
    return float(sp.N(sp.sympify(expr).xreplace(point), 30))
