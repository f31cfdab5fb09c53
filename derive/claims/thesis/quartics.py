"""Stability criteria for quartics, as ch. 3.1 and 3.1.1 of Pozza (2009), "Dinamica della
bicicletta" state them (printed forms: derive.references.pozza2009): Hurwitz minors, the four
Lienard-Chipart variants, the "Fatto" conditions, and seeded random quartics with known roots to
check them on."""

import numpy as np


def hurwitz_minors(a):
    """Delta_1..Delta_4 of a0 s^4 + a1 s^3 + a2 s^2 + a3 s + a4 (ch. 3.1)."""
    a0, a1, a2, a3, a4 = a
    d1 = a1
    d2 = a1 * a2 - a0 * a3
    d3 = a3 * d2 - a1**2 * a4
    return d1, d2, d3, a4 * d3


def lienard_chipart(a, variant):
    """The four equivalent conditions of ch. 3.1 for n = 4 (a0 > 0)."""
    a0, a1, a2, a3, a4 = a
    D1, D2, D3, D4 = hurwitz_minors(a)
    if variant == 1:
        return a4 > 0 and a2 > 0 and D1 > 0 and D3 > 0
    if variant == 2:
        return a4 > 0 and a2 > 0 and D2 > 0 and D4 > 0
    if variant == 3:
        return a4 > 0 and a3 > 0 and a1 > 0 and D1 > 0 and D3 > 0
    return a4 > 0 and a3 > 0 and a1 > 0 and D2 > 0 and D4 > 0


def fact_conditions(a):
    """The "Fatto": beta, delta, epsilon, tilde Delta_4 > 0."""
    a0, a1, a2, a3, a4 = a
    return a1 > 0 and a3 > 0 and a4 > 0 and hurwitz_minors(a)[2] > 0


def random_quartics(count=4000, seed=20090):
    """Monic-scaled quartics from random roots (half stable), well away from the boundary."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        kind = rng.integers(3)
        re = rng.normal(0, 1, 4)
        if rng.random() < 0.5:
            re = -np.abs(re)
        re = np.where(np.abs(re) < 0.05, np.sign(re + 1e-300) * 0.05, re)
        if kind == 0:
            roots = re.astype(complex)
        elif kind == 1:
            im = rng.uniform(0.1, 3)
            roots = np.array([re[0] + 1j * im, re[0] - 1j * im, re[1], re[2]])
        else:
            i1, i2 = rng.uniform(0.1, 3, 2)
            roots = np.array([re[0] + 1j * i1, re[0] - 1j * i1, re[1] + 1j * i2, re[1] - 1j * i2])
        a = np.real(np.poly(roots)) * rng.uniform(0.2, 5)
        out.append((a, roots))
    return out
