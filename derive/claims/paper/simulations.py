"""Simulations and closed loops for the claims of Sec. 4 (Fig. 8) and Sec. 5 (Fig. 10) of
Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle stabilization" (printed
forms: derive.references.chidzonga_eitelberg): the paper's loops as numerics.loops wires them
(the procedures the runtime's bikegen.rocking runs too), on the plant of derive.models.plant.

The plant is stepped with a CasADi function built from derive.models.plant (the graph the kernels are
printed from), not with generated/, so that the ledger does not depend on a previous run of the
code generator; numerics/ imports neither derive nor bikegen, so the flow stays one-way."""

import functools

import numpy as np

from numerics import loops

from .common import P


@functools.lru_cache(maxsize=None)
def _rk4_function():
    from ...analyses import state
    return state.functions(P)[2]


def stepper(p=None):
    """step(x, u, dt) from the CasADi RK4 of derive.models.plant (rows of x and u)."""
    p = dict(P.NOMINAL if p is None else p)
    pv = np.array([p[k] for k in P.NAMES], dtype=float)
    rk4 = _rk4_function()
    maps = {}

    def step(x, u, dt):
        n = x.shape[0]
        if n not in maps:
            maps[n] = rk4.map(n)
        out = maps[n](x.T, u.T, np.repeat(pv[:, None], n, axis=1), dt)
        return np.array(out).T.reshape(x.shape)
    return step


def _params(**changes):
    p = dict(P.NOMINAL)
    p.update(changes)
    return p


def fig8_outcome(half_period=None, **changes):
    """(stable at A = 0.0999, stable at A = 0.4) of the rocking loop for a choice."""
    kw = {} if half_period is None else {"half_period": half_period}
    if half_period is not None:
        kw["t_end"] = max(loops.FIG8["t_end"], 3 * half_period)
    p = _params(**changes)
    res = loops.simulate_rocking(np.array([0.0999, 0.4]), p, stepper(p), record=False, **kw)
    return bool(res["stable"][0]), bool(res["stable"][1])


#: The choices swept for the Fig. 8 claims: reference half-periods (s), tau2 (s), J (kg m^2).
FIG8_SWEEP = {"half_period": (1.0, 2.5, 5.0, 10.0, 20.0), "tau2": (0.01, 0.05, 0.1, 0.2),
              "J": (60.0, 75.0, 90.0)}


@functools.lru_cache(maxsize=None)
def fig8_sweep():
    out = {}
    for hp in FIG8_SWEEP["half_period"]:
        out[("half_period", hp)] = fig8_outcome(half_period=hp)
    for tau in FIG8_SWEEP["tau2"]:
        out[("tau2", tau)] = fig8_outcome(tau2=tau)
    for Jv in FIG8_SWEEP["J"]:
        out[("J", Jv)] = fig8_outcome(J=Jv)
    return out


@functools.lru_cache(maxsize=None)
def instability_amplitude():
    p = _params()
    return loops.instability_amplitude(p, stepper(p), tol=1e-3)


def _sym_jacobians():
    A, B = P.jacobians()
    f = __import__("sympy").lambdify((P.STATE, P.INPUT, P.SYMBOLS), (A, B), "numpy")

    def jac(x, u, p):
        pv = [p[k] for k in P.NAMES]
        Am, Bm = f(list(x), list(u), pv)
        return np.array(Am, dtype=float), np.array(Bm, dtype=float)
    return jac


@functools.lru_cache(maxsize=None)
def rocking_poles():
    cl = loops.rocking_closed_loop(_params(), _sym_jacobians(), [s.name for s in P.STATE])
    return np.sort_complex(cl.poles())


@functools.lru_cache(maxsize=None)
def sec5_speeds(k=2.3, tau1=None):
    p = _params() if tau1 is None else _params(tau1=tau1)
    return tuple(loops.sec5_stable_speeds(p, _sym_jacobians(), k=k, n=60))


@functools.lru_cache(maxsize=None)
def sec5_simulation():
    p = _params()
    v = np.array([-3.0, 1.0, 3.0, 7.0, 15.0])
    return v, loops.simulate_sec5(v, p, stepper(p))["stable"]


def falls_at_constant_reference(speeds, p=None, t_end=120.0):
    """For each constant speed reference in ``speeds`` (m/s; the Sec. 4 loop from rest at
    phi_e), whether the bicycle falls within ``t_end`` s, and the final (theta, v_r) of those
    that do not."""
    p = _params() if p is None else dict(p)
    r = np.asarray(speeds, dtype=float)
    res = loops.simulate_rocking(r, p, stepper(p), half_period=2 * t_end, t_end=t_end,
                                 record=True)
    return ~res["stable"], res["x"][-1][:, 0], res["x"][-1][:, 3]


@functools.lru_cache(maxsize=None)
def constant_reference_bound(lo=-0.2, hi=-0.05, tol=1e-3, points=5, t_end=120.0):
    """The constant speed reference (m/s, negative) below which the Sec. 4 loop falls, by
    multi-section of [lo, hi] (lo falls, hi stays up) on simulations of ``t_end`` s: (lo, hi)
    bracketing it to ``tol``. A reference just beyond the bound passes the vanished steady
    motion slowly, so the bracket can sit slightly below the symbolic bound."""
    fell, _, _ = falls_at_constant_reference([lo, hi], t_end=t_end)
    if not fell[0] or fell[1]:
        raise ValueError(f"constant references {lo}, {hi} do not bracket the fall")
    while hi - lo > tol:
        r = np.linspace(lo, hi, points + 2)[1:-1]
        fell, _, _ = falls_at_constant_reference(r, t_end=t_end)
        up = np.flatnonzero(~fell)
        j = up[0] if up.size else points
        lo, hi = (r[j - 1] if j > 0 else lo), (r[j] if j < points else hi)
    return float(lo), float(hi)
