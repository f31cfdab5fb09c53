"""Numerical linearization of the nonlinear reduced equations, for the claims of ch. 2 of Pozza
(2009), "Dinamica della bicicletta" (printed forms: derive.references.pozza2009): the accelerations
of derive.models.whipple's model at the benchmark (holonomic constraint solved for the pitch, dependent
speeds eliminated), their central differences at the steady motion, and what derive.linearize
predicts for them."""

import functools

import numpy as np
import sympy as sp

from .reference import B, benchmark_point, model, ours, whipple


@functools.lru_cache(maxsize=None)
def reduced_system():
    """g(z, zdot, phidot_r) of the nonlinear model at the benchmark, numerically: returns
    acc(q4, q7, u4, u6, u7) -> (u4', u6', u7') (roll, rear wheel, steer accelerations in
    derive.models.whipple's coordinates, phi = q4, delta = q7, phidot_r = -u6 at fixed pitch)."""
    m = model()
    qs, us = sp.symbols("q1:9"), sp.symbols("u1:9")
    rep = {**dict(zip(m.q, qs)), **dict(zip(m.u, us))}
    vals = {k: sp.Float(sp.N(val, 20), 17) for k, val in benchmark_point().items()}
    zero_t = {t: 0 for t in m.torques}

    def prep(e):
        return e.xreplace(vals).xreplace(zero_t).xreplace(rep)

    fM = sp.lambdify([qs, us], prep(m.mass_matrix), "numpy")
    fF = sp.lambdify([qs, us], prep(m.forcing), "numpy")
    A = prep(m.constraint_matrix)
    fA = sp.lambdify([qs], A, "numpy")
    fdA = [sp.lambdify([qs], A.diff(qk), "numpy") for qk in qs]
    h = prep(m.holonomic)
    fh, fh5 = sp.lambdify([qs], h, "numpy"), sp.lambdify([qs], h.diff(qs[4]), "numpy")
    ind, dep = list(whipple.INDEPENDENT), list(whipple.DEPENDENT)
    lam0 = float(sp.N(benchmark_point()[B["lam"]]))

    def solve_state(q4, q7, u4, u6, u7, extra=None):
        q = np.zeros(8)
        q[3], q[6], q[4] = q4, q7, lam0
        for k, val in (extra or {}).items():      # q1 q2 q3 q6 q8 (0-based 0 1 2 5 7)
            q[k] = val
        for _ in range(30):                      # pitch from the holonomic constraint
            step = fh(q) / fh5(q)
            q[4] -= step
            if abs(step) < 1e-16:
                break
        Aq = np.array(fA(q), float)
        Ad, Ai = Aq[:, dep], Aq[:, ind]
        u = np.zeros(8)
        u[ind] = (u4, u6, u7)
        u[dep] = -np.linalg.solve(Ad, Ai @ u[ind])
        return q, u, Ad, Ai

    def acc(q4, q7, u4, u6, u7, extra=None):
        q, u, Ad, Ai = solve_state(q4, q7, u4, u6, u7, extra)
        T = np.zeros((8, 3))
        T[ind, :] = np.eye(3)
        T[dep, :] = -np.linalg.solve(Ad, Ai)
        Adot = sum(np.array(fdA[k](q), float) * u[k] for k in range(8))
        wv = np.zeros(8)
        wv[dep] = -np.linalg.solve(Ad, Adot @ u)
        Mq = np.array(fM(q, u), float)
        Fq = np.array(fF(q, u), float).ravel()
        return np.linalg.solve(T.T @ Mq @ T, T.T @ (Fq - Mq @ wv))

    acc.speeds = lambda *a, **k: solve_state(*a, **k)[1]
    return acc


def numeric_linearization(speed, step=1e-6):
    """Central differences of the reduced equations at the steady motion of speed ``speed``:
    dict with 'g0' (accelerations at the steady motion), 'J' (3 x 5 Jacobian of (u4', u6', u7')
    by (q4, q7, u4, u7, u6))."""
    acc = reduced_system()
    rR = float(benchmark_point()[B["rR"]])
    x0 = np.array([0.0, 0.0, 0.0, 0.0, -speed / rR])     # q4, q7, u4, u7, u6

    def f(x):
        return acc(x[0], x[1], x[2], x[4], x[3])

    J = np.zeros((3, 5))
    for k in range(5):
        dx = np.zeros(5)
        dx[k] = step
        J[:, k] = (f(x0 + dx) - f(x0 - dx)) / (2 * step)
    return {"g0": f(x0), "J": J}


def linear_prediction(speed):
    """-M^-1 K and -M^-1 (v C1) of derive.linearize at the benchmark (numbers)."""
    lin, _ = ours()
    pt = benchmark_point()
    M = np.array(lin["M"].xreplace(pt).evalf(30), float)
    C1 = np.array(lin["C1"].xreplace(pt).evalf(30), float)
    K0 = np.array(lin["K0"].xreplace(pt).evalf(30), float)
    K2 = np.array(lin["K2"].xreplace(pt).evalf(30), float)
    g = float(pt[B["g"]])
    Minv = np.linalg.inv(M)
    return -Minv @ (g * K0 + speed**2 * K2), -Minv @ (speed * C1)
