"""Random plausible bicycles for tests: physical by construction (positive masses and radii,
inertia tensors positive definite with principal moments obeying the triangle inequality)."""

import math

import numpy as np


def _inertia(rng, lo, hi):
    """(Ixx, Iyy, Izz, Ixz) of a random body: principal moments in the xz plane turned by a
    random angle, Iyy chosen inside the triangle inequality."""
    p1, p2 = rng.uniform(lo, hi), rng.uniform(lo, hi)
    p3 = rng.uniform(abs(p1 - p2) + 1e-3 * hi, p1 + p2)
    th = rng.uniform(-math.pi / 2, math.pi / 2)
    c, s = math.cos(th), math.sin(th)
    ixx = p1 * c * c + p2 * s * s
    izz = p1 * s * s + p2 * c * c
    ixz = (p1 - p2) * s * c
    return ixx, p3, izz, ixz


def random_bicycle(rng):
    """A random plausible bicycle as a dict of the 26 benchmark parameters (SI units)."""
    rR, rF = rng.uniform(0.15, 0.45), rng.uniform(0.15, 0.45)
    w = rng.uniform(0.6, 1.6)
    p = {
        "w": w, "c": rng.uniform(-0.05, 0.2), "lam": rng.uniform(-0.2, 0.6), "g": 9.81,
        "rR": rR, "mR": rng.uniform(0.5, 5), "rF": rF, "mF": rng.uniform(0.5, 5),
        "xB": rng.uniform(0.0, 0.8 * w), "zB": -rng.uniform(0.3, 1.3), "mB": rng.uniform(5, 110),
        "xH": rng.uniform(0.7 * w, 1.1 * w), "zH": -rng.uniform(0.3, 1.1), "mH": rng.uniform(0.5, 8),
    }
    for wheel, m, r in (("R", p["mR"], rR), ("F", p["mF"], rF)):
        ixx = rng.uniform(0.3, 0.6) * m * r * r
        p[f"I{wheel}xx"], p[f"I{wheel}yy"] = ixx, rng.uniform(1.6, 2.0) * ixx
    for body, scale in (("B", p["mB"] * 0.1), ("H", p["mH"] * 0.03)):
        ixx, iyy, izz, ixz = _inertia(rng, 0.05 * scale, scale)
        p[f"I{body}xx"], p[f"I{body}yy"], p[f"I{body}zz"], p[f"I{body}xz"] = ixx, iyy, izz, ixz
    return p


def stack(bicycles, shape=None):
    """Dict of arrays from a list of parameter dicts (optionally reshaped)."""
    out = {k: np.array([b[k] for b in bicycles]) for k in bicycles[0]}
    if shape is not None:
        out = {k: a.reshape(shape) for k, a in out.items()}
    return out
