"""The set-up shared by the checks of Chidzonga & Eitelberg, "Controlling velocity and steering
for bicycle stabilization" (printed forms: derive.references.chidzonga_eitelberg): the model
under check, ``P`` (derive.models.plant, derived from the paper's own assumptions; the other modules
take it from here), its symbols and the paper's, the exact zero test, the paper's shorthand mu
and omega0, an operating point and the model's Jacobians there."""

import functools

import sympy as sp

from ...models import plant as P
from ...references import chidzonga_eitelberg as R


M, a, b, l, g, J, c1, c2, tau1, tau2 = P.SYMBOLS
th, thd, ph, vr = P.STATE
s = R.s


def is_zero(expr):
    """Exact: ``expr`` vanishes identically (after trigonometric expansion)."""
    return sp.simplify(sp.expand_trig(sp.simplify(expr))) == 0


def all_zero(m):
    """Exact: every entry of ``m`` vanishes."""
    return all(is_zero(e) for e in m)


def paper_shorthand():
    """mu and omega0^2 of (9b) in the model's parameters."""
    return {R.mu: a / (b * g), R.omega0: sp.sqrt(M * g * l / J)}


def equilibrium():
    """Substitutions of an operating point with constant phi_e, v_re (inputs holding them),
    theta = theta_e, theta' = 0 (eq. (10) not imposed)."""
    u1, u2 = P.equilibrium_input(R.phi_e, R.v_re)
    return {th: R.theta_e, thd: 0, ph: R.phi_e, vr: R.v_re, P.v_m1: u1, P.v_m2: u2}


@functools.lru_cache(maxsize=None)
def jacobians_at_equilibrium():
    """The model's A = df/dx, B = df/du at :func:`equilibrium`."""
    A, B = P.jacobians()
    eq = equilibrium()
    return sp.simplify(A.subs(eq)), sp.simplify(B.subs(eq))
