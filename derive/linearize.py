"""Linearization of the Whipple model about upright, straight-ahead motion at speed v.

Produces M q'' + v C1 q' + (g K0 + v^2 K2) q = f, q = [roll, steer] (Meijaard et al. 2007,
eq. 2.1 / Appendix A in its sign conventions: roll positive to the right, steer positive to the
right about the downward steer axis).

Method (no symbolic solve of the constraints at a general configuration): perturb
q = q_e + eps Q, u = u_e + eps U about the steady motion q4 = q7 = 0, q5 = lam, u6 = -v/rR and
keep first order terms of

    T(q)^T (mass_matrix(q) u' - forcing(q, u)) = 0,    A(q) u = 0,    h(q) = 0,

where T = [I; -A_dep^-1 A_ind] spans the null space of A. Only A at the operating point is
inverted (a sparse 5 x 5 matrix in the parameters); dT/dq follows from A T = 0. The yaw
perturbation Q3 and the rear wheel speed perturbation drop out of the roll and steer rows (a
check, asserted), and the rear wheel row reduces to I u6' = T6 (speed constant to first order).
"""

import sympy as sp

from .models import whipple
from .models import whipple as par   # the parameter symbols, as par.BY_NAME
from .identities import canonical, S, Co
from .progress import step


def _back(expr):
    return expr.xreplace({S: sp.sin(par.BY_NAME["lam"]), Co: sp.cos(par.BY_NAME["lam"])})


def linearize(model=None):
    """Return dict with 'M', 'C1', 'K0', 'K2' (2x2 sympy Matrices) and 'B' (torque map)."""
    if model is None:
        with step("Kane's equations of the Whipple bicycle"):
            model = whipple.model()
    P = par.BY_NAME
    lam, rR, rF, g = P["lam"], P["rR"], P["rF"], P["g"]
    v = par.v
    q, u = model.q, model.u
    T4, T6, T7 = model.torques
    ind, dep = list(whipple.INDEPENDENT), list(whipple.DEPENDENT)

    q_e = {qi: 0 for qi in q}
    q_e[q[4]] = lam
    u_e = {ui: 0 for ui in u}
    u_e.update({u[0]: v, u[5]: -v / rR, u[7]: -v / rF})
    torques0 = {T4: 0, T6: 0, T7: 0}
    op = {**q_e, **u_e}

    with step("operating point: constraints"):
        h = model.holonomic
        assert sp.simplify(h.xreplace(q_e)) == 0, "upright configuration violates h(q) = 0"
        A = model.constraint_matrix
        resid = sp.simplify(A.xreplace(q_e) * sp.Matrix([u_e[ui] for ui in u]))
        assert resid == sp.zeros(5, 1), "steady motion violates the rolling constraints"
        A_e = A.xreplace(q_e).applyfunc(lambda e: sp.trigsimp(e))
        A_dep = A_e.extract(list(range(5)), dep)
        A_ind = A_e.extract(list(range(5)), ind)
        A_dep_inv = A_dep.inv().applyfunc(sp.simplify)
        T_e = sp.zeros(8, 3)
        for j, i in enumerate(ind):
            T_e[i, j] = 1
        T_dep = (-A_dep_inv * A_ind).applyfunc(sp.simplify)
        for r, i in enumerate(dep):
            T_e[i, :] = T_dep[r, :]
        G = (A * sp.Matrix(u)).jacobian(q).xreplace(op)
        h_q = [sp.simplify(h.diff(qi).xreplace(q_e)) for qi in q]

    with step("operating point: Jacobians of the forcing"):
        M_e = model.mass_matrix.xreplace(q_e)
        forcing = model.forcing
        F_e = forcing.xreplace(op).xreplace(torques0)
        F_q = forcing.jacobian(q).xreplace(op).xreplace(torques0)
        F_u = forcing.jacobian(u).xreplace(op).xreplace(torques0)
        F_T = forcing.jacobian([T4, T6, T7]).xreplace(op)

    with step("first-order constrained equations"):
        Qs = sp.symbols("Q1:9")
        Ui = sp.Matrix(sp.symbols("U4 U6 U7"))
        Udi = sp.Matrix(sp.symbols("Ud4 Ud6 Ud7"))
        Tq = sp.Matrix([T4, T6, T7])
        Q = sp.Matrix(Qs)
        # holonomic constraint to first order fixes Q5
        Q[4] = -sum(h_q[k] * Qs[k] for k in range(8) if k != 4) / h_q[4]
        U = sp.zeros(8, 1)
        Ud = sp.zeros(8, 1)
        for j, i in enumerate(ind):
            U[i], Ud[i] = Ui[j], Udi[j]
        U_dep = -A_dep_inv * (A_ind * Ui + G * Q)
        for r, i in enumerate(dep):
            U[i] = U_dep[r]
        Ud_dep = -A_dep_inv * (A_ind * Udi + G * U)   # d/dt of the linear constraint, Q' = U
        for r, i in enumerate(dep):
            Ud[i] = Ud_dep[r]
        dT_F = sp.zeros(3, 1)
        for k in range(8):
            dA = A.diff(q[k]).xreplace(q_e)
            if dA.is_zero_matrix:
                continue
            dT = sp.zeros(8, 3)
            dT_dep = -A_dep_inv * dA * T_e
            for r, i in enumerate(dep):
                dT[i, :] = dT_dep[r, :]
            dT_F += Q[k] * dT.T * F_e
        residual = T_e.T * (M_e * Ud - F_q * Q - F_u * U - F_T * Tq) - dT_F

    with step("coefficient matrices"):
        roll, steer = 0, 2   # rows of the independent speeds u4, u6, u7
        coords = [Qs[3], Qs[6]]
        rates = [Ui[0], Ui[2]]
        accels = [Udi[0], Udi[2]]
        forces = [T4, T7]
        rows = [roll, steer]

        def block(variables):
            return sp.Matrix(2, 2, lambda r, j: residual[rows[r]].diff(variables[j]))

        # what must drop out of the roll and steer rows
        for r in rows:
            for var in (Qs[0], Qs[1], Qs[2], Qs[5], Qs[7], Ui[1], Udi[1], T6):
                assert is_zero(residual[r].diff(var)), f"row {r} depends on {var}"
        Mlin = block(accels)
        Clin = block(rates)
        Klin = block(coords)
        Blin = -block(forces)
        out = {}
        for name, mat in (("M", Mlin), ("Cv", Clin), ("K", Klin), ("B", Blin)):
            out[name] = mat.applyfunc(lambda e: _back(canonical(e)))

    with step("split into C1, K0, K2"):
        C1 = out["Cv"].applyfunc(lambda e: sp.cancel(e / v))
        assert not any(e.has(v) for e in C1), "C is not linear in v"
        K = out["K"].applyfunc(sp.expand)
        K0 = K.applyfunc(lambda e: sp.cancel(e.coeff(v, 0) / g))
        K2 = K.applyfunc(lambda e: e.coeff(v, 2))
        assert (K - g * K0 - v**2 * K2).applyfunc(sp.expand).is_zero_matrix
        assert not any(e.has(g) or e.has(v) for e in list(K0) + list(K2))
        result = {
            "M": out["M"], "C1": C1.applyfunc(lambda e: _back(canonical(e))),
            "K0": K0.applyfunc(lambda e: _back(canonical(e))),
            "K2": K2.applyfunc(lambda e: _back(canonical(e))),
            "B": out["B"],
            "rear_wheel_inertia": sp.simplify(residual[1].diff(Udi[1])),
        }
    return result


def is_zero(expr):
    """Exact zero test for expressions at the operating point (see derive.identities)."""
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    return canonical(expr) == 0


_CACHE = {}


def cached():
    """:func:`linearize` computed once per process (derive targets and claims share it)."""
    if "result" not in _CACHE:
        _CACHE["result"] = linearize()
    return _CACHE["result"]
