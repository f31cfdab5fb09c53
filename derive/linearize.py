"""Linearization of a bicycle model about upright, straight-ahead motion at speed v.

Produces M q'' + (C0 + v C1) q' + (g K0 + v^2 K2) q = B f for the coordinates and inputs a model
module declares in its ``LINEARIZATION`` (for the Whipple model q = [roll, steer], C0 = 0,
Meijaard et al. 2007, eq. 2.1 / Appendix A in its sign conventions: roll positive to the right,
steer positive to the right about the downward steer axis). When the declaration names no
``gravity`` (a model whose stiffness at rest has parts without a factor g, such as a joint
spring), K0 is the whole speed-independent stiffness (g K0 with g = 1).

Method (no symbolic solve of the constraints at a general configuration): perturb
q = q_e + eps Q, u = u_e + eps U about the steady motion (every coordinate 0 but the pitch, at
its upright value; the forward speed v with the wheels rolling) and keep first order terms of

    T(q)^T (mass_matrix(q) u' - forcing(q, u)) = 0,    A(q) u = 0,    h(q) = 0,

where T = [I; -A_dep^-1 A_ind] spans the null space of A. Only A at the operating point is
inverted (a sparse 5 x 5 matrix in the parameters); dT/dq follows from A T = 0. The position,
yaw and wheel-angle perturbations and the rear wheel speed perturbation must drop out of the
rows of the declared coordinates (checked, exactly), and the rear wheel row reduces to
I u6' = T6 (speed constant to first order).

Simplification is exact (derive.identities.canonical: rational functions of the parameters with
sin, cos of the upright pitch ``lam`` reduced modulo sin^2 + cos^2 = 1), so every structural zero
of the matrices is a proven zero.
"""

import importlib

import sympy as sp

from .identities import canonical, S, Co
from .progress import step

#: The module whose linearization :func:`cached` returns by default.
DEFAULT = "derive.models.whipple"


#: The speed symbol of every model module (``v``, real).
_V = sp.Symbol("v", real=True)


def _back(expr, lam):
    return expr.xreplace({S: sp.sin(lam), Co: sp.cos(lam)})


def _simplified(expr, lam):
    return _back(canonical(expr), lam)


def linearize(model=None, module=None):
    """Return dict with 'M', 'C0', 'C1', 'K0', 'K2' (n x n SymPy matrices), 'B' (the declared
    inputs' map) and 'rear_wheel_inertia' of a model module (default: the Whipple model)."""
    module = importlib.import_module(DEFAULT) if module is None else module
    decl = module.LINEARIZATION
    if model is None:
        with step(f"Kane's equations: {module.MODEL.name}"):
            model = module.model()
    P = module.BY_NAME
    lam = decl["pitch_value"]
    v = module.v
    q, u = model.q, model.u
    nq = len(q)
    ind, dep = list(module.INDEPENDENT), list(module.DEPENDENT)
    n_c = len(dep)
    torques = list(model.torques)
    inputs = [t for t in torques if t.name in decl["inputs"]]
    assert [t.name for t in inputs] == list(decl["inputs"]), "inputs must follow the torques"
    pitch = decl["pitch"]

    q_e = {qi: 0 for qi in q}
    q_e[q[pitch]] = lam
    u_e = {ui: 0 for ui in u}
    u_e.update({u[k]: value for k, value in decl["speeds"].items()})
    torques0 = {t: 0 for t in torques}
    op = {**q_e, **u_e}

    with step("operating point: constraints"):
        h = model.holonomic
        if not is_zero(h.xreplace(q_e)):
            # the upright pitch is a derived quantity (the model's DERIVED); its closed form is
            # checked against h = 0 by the tests
            assert lam in getattr(module, "DERIVED", {}), "upright configuration violates h(q) = 0"
        A = model.constraint_matrix
        resid = (A.xreplace(q_e) * sp.Matrix([u_e[ui] for ui in u])).applyfunc(is_zero)
        assert all(resid), "steady motion violates the rolling constraints"
        A_e = A.xreplace(q_e).applyfunc(lambda e: sp.trigsimp(e))
        A_dep = A_e.extract(list(range(n_c)), dep)
        A_ind = A_e.extract(list(range(n_c)), ind)
        A_dep_inv = A_dep.inv().applyfunc(sp.simplify)
        T_e = sp.zeros(nq, len(ind))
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
        F_q = jacobian_at(forcing, q, {**op, **torques0})
        F_u = jacobian_at(forcing, u, {**op, **torques0})
        F_T = forcing.jacobian(torques).xreplace(op)

    with step("first-order constrained equations"):
        Qs = sp.symbols(f"Q1:{nq + 1}")
        Ui = sp.Matrix(sp.symbols(" ".join(f"U{i + 1}" for i in ind)))
        Udi = sp.Matrix(sp.symbols(" ".join(f"Ud{i + 1}" for i in ind)))
        Tq = sp.Matrix(torques)
        Q = sp.Matrix(Qs)
        # the holonomic constraint to first order fixes the pitch perturbation
        Q[pitch] = -sum(h_q[k] * Qs[k] for k in range(nq) if k != pitch) / h_q[pitch]
        U = sp.zeros(nq, 1)
        Ud = sp.zeros(nq, 1)
        for j, i in enumerate(ind):
            U[i], Ud[i] = Ui[j], Udi[j]
        U_dep = -A_dep_inv * (A_ind * Ui + G * Q)
        for r, i in enumerate(dep):
            U[i] = U_dep[r]
        Ud_dep = -A_dep_inv * (A_ind * Udi + G * U)   # d/dt of the linear constraint, Q' = U
        for r, i in enumerate(dep):
            Ud[i] = Ud_dep[r]
        dT_F = sp.zeros(len(ind), 1)
        for k in range(nq):
            dA = A.diff(q[k]).xreplace(q_e)
            if dA.is_zero_matrix:
                continue
            dT = sp.zeros(nq, len(ind))
            dT_dep = -A_dep_inv * dA * T_e
            for r, i in enumerate(dep):
                dT[i, :] = dT_dep[r, :]
            dT_F += Q[k] * dT.T * F_e
        residual = T_e.T * (M_e * Ud - F_q * Q - F_u * U - F_T * Tq) - dT_F

    with step("coefficient matrices"):
        coordinates = list(decl["coordinates"])
        rows = [ind.index(c) for c in coordinates]   # rows of the coordinates' speeds
        coords = [Qs[c] for c in coordinates]
        rates = [Ui[r] for r in rows]
        accels = [Udi[r] for r in rows]
        n = len(coordinates)
        wheel = [r for r in range(len(ind)) if r not in rows]

        def block(variables, rows_=rows):
            return sp.Matrix(len(rows_), len(variables),
                             lambda r, j: residual[rows_[r]].diff(variables[j]))

        # what must drop out of the coordinates' rows
        others = ([Qs[k] for k in range(nq) if k not in coordinates and k != pitch]
                  + [Ui[r] for r in wheel] + [Udi[r] for r in wheel]
                  + [t for t in torques if t not in inputs])
        for r in rows:
            for var in others:
                assert is_zero(residual[r].diff(var)), f"row {r} depends on {var}"
        out = {}
        for name, mat in (("M", block(accels)), ("B", -block(inputs))):
            out[name] = mat.applyfunc(lambda e: _simplified(e, lam))
        # the speed-dependent blocks stay in canonical form (S, Co) for the split below
        damping = block(rates).applyfunc(canonical)
        stiffness = block(coords).applyfunc(canonical)

    with step("split into C0, C1, K0, K2"):
        gravity = decl["gravity"]
        g = P[gravity] if gravity else sp.Integer(1)
        C = _by_speed_power(damping, lam)
        assert set(C) <= {0, 1}, "C is not affine in v"
        K = _by_speed_power(stiffness, lam, divide={0: g})
        assert set(K) <= {0, 2}, "K is not g K0 + v^2 K2"
        zero = sp.zeros(n, n)
        C0, C1 = C.get(0, zero), C.get(1, zero)
        K0, K2 = K.get(0, zero), K.get(2, zero)
        assert not any(e.has(v) for e in list(C0) + list(C1) + list(K0) + list(K2))
        if gravity:
            assert not any(e.has(g) for e in list(K0) + list(K2))
        result = {
            "M": out["M"], "C0": C0, "C1": C1, "K0": K0, "K2": K2,
            "B": out["B"],
            "rear_wheel_inertia": sp.simplify(residual[wheel[0]].diff(Udi[wheel[0]])),
        }
    return result


def _by_speed_power(matrix, lam, divide=None):
    """{k: the matrix of the coefficients of v^k} of a matrix of canonical forms
    (derive.identities.canonical: a reduced numerator over a reduced denominator free of v),
    each coefficient (divided by ``divide[k]`` when given) in canonical form: the coefficient of
    v^k of a reduced numerator is reduced, so canonical(c_k / den) = cancel(c_k / den) exactly,
    with no second reduction. Entries back in sin(lam), cos(lam)."""
    out = {}
    rows, cols = matrix.shape
    for i in range(rows):
        for j in range(cols):
            num, den = sp.fraction(matrix[i, j])
            assert not den.has(_V), "a denominator depends on the speed"
            if num == 0:
                continue
            for key, c_k in sp.collect(sp.expand(num), _V, evaluate=False).items():
                k = 0 if key == 1 else int(key.as_base_exp()[1])
                assert key == 1 or key.as_base_exp()[0] == _V, f"{key} is not a power of v"
                value = sp.cancel(c_k / (den * (divide or {}).get(k, 1)))
                out.setdefault(k, sp.zeros(rows, cols))[i, j] = _back(value, lam)
    return out


def jacobian_at(exprs, variables, point):
    """d exprs / d variables at ``point`` (a dict giving every variable and every other symbol
    to fix): column k differentiates exprs with all but variable k already at the point, so the
    expressions are small before they are differentiated (the same partial derivatives as
    ``exprs.jacobian(variables).xreplace(point)``)."""
    columns = []
    for x in variables:
        rest = {k: val for k, val in point.items() if k != x}
        columns.append(exprs.xreplace(rest).diff(x).xreplace({x: point[x]}))
    return sp.Matrix.hstack(*columns)


def is_zero(expr):
    """Exact zero test for expressions at the operating point (see derive.identities)."""
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    return canonical(expr) == 0


_CACHE = {}


def cached(module_name=DEFAULT):
    """:func:`linearize` of a model module computed once per process (derive targets and claims
    share it)."""
    key = "result" if module_name == DEFAULT else module_name
    if key not in _CACHE:
        _CACHE[key] = linearize(module=importlib.import_module(module_name))
    return _CACHE[key]
