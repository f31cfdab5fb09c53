"""Stability of an n-degree-of-freedom linearized bicycle from its per-design coefficient table
(run time, numpy only).

Model: M q'' + v C1 q' + (g K0 + v^2 K2) q = f, v the forward speed (m/s). Its characteristic
polynomial det(M s^2 + v C1 s + g K0 + v^2 K2) = sum_{i=0}^{N} a_i(v) s^(N-i), N = 2n, has
a_i(v) = sum_j c_{i,j} v^j with j = i, i - 2, ... >= 0 (derive/analyses/stability.py derives it,
with the references: Pozza 2009 ch. 3, Gantmacher ch. XV, Orlando's formula).

A table holds one row per design: the nonzero c_{i,j}, then the coefficients of the
Hurwitz-determinant conditions. ``layout`` (the JSON spec written by
``derive.analyses.stability.table_spec``) says where everything is:

    {"degree": N,
     "coefficients": [{"name": "a0", "i": 0, "j": 0, "column": 0}, ...],
     "conditions": [{"kind": "coefficient", "name": "a4", "i": 4, "shift": 0,
                     "terms": [{"power": 0, "name": "e0", "column": 6}, ...]},
                    {"kind": "hurwitz", "name": "D3", "order": 3, "shift": 2,
                     "terms": [{"power": 0, "name": "D3_0", "column": 8}, ...]}, ...],
     "divergence": "a4", "oscillatory": "D3",
     "columns": ["a0", "b1", ..., "D3_0", "D3_2", "D3_4"]}

Condition ``name`` is the polynomial v^shift sum_terms table[column] v^power (powers even;
with speed-independent damping C0, det(M s^2 + (C0 + v C1) s + K0 + v^2 K2), the layout has
``"parity": false``, c_{i,j} for every j <= i and powers of both parities: then every
polynomial is evaluated and solved in v itself instead of x = v^2);
Lienard-Chipart: with a0 > 0 every root has negative real part iff every condition is > 0.
Stability can change only at a root of ``divergence`` (a_N = 0: a real root through 0; the
Whipple's capsize) or of ``oscillatory`` (Delta_{N-1} = 0: two roots with s_i + s_j = 0, a
crossing only when they are +-i omega; the Whipple's weave). For the Whipple bicycle the table
is whipple.coefficients(p): a0 b1 c0 c2 d1 d3 e0 e2 and D3_0 D3_2 D3_4 = r0 r2 r4.
"""

import numpy as np

#: A complex root r of a condition polynomial in x = v^2 counts as a (double) real root when
#: the polynomial at Re r is below this relative to sum_k |c_k| |Re r|^k (|Im r| / |r| below
#: about 1e-6); real eigenvalues of the companion matrix always count.
REAL_ROOT_RESIDUAL = 1e-12
#: The common root y = s^2 of E and O at a Delta_{N-1} = 0 speed counts as real when
#: |Im y| <= this times |y|.
REAL_PAIR_TOLERANCE = 1e-7


# -- evaluation -----------------------------------------------------------------------------
def _horner(table, columns_by_power, x):
    """sum_p table[..., column] x^p for {p: column}, in Horner's order (highest power first)."""
    zero = 0.0 * x + 0.0 * table[..., 0]
    if not columns_by_power:
        return zero
    top = max(columns_by_power)
    acc = table[..., columns_by_power[top]] + zero
    for p in range(top - 1, -1, -1):
        acc = acc * x
        if p in columns_by_power:
            acc = acc + table[..., columns_by_power[p]]
    return acc


def _parity(layout):
    """True when a_i = v^(i mod 2) P_i(v^2) (no speed-independent damping; see the module
    docstring): the polynomials are then evaluated and solved in x = v^2, otherwise in x = v."""
    return layout.get("parity", True)


def _coefficient_columns(layout):
    """[{x power: column}] for a_0 .. a_N: with parity x = v^2 and a_i = v^(i mod 2) sum c x^power,
    otherwise x = v and a_i = sum c x^power."""
    out = [{} for _ in range(layout["degree"] + 1)]
    parity = _parity(layout)
    for c in layout["coefficients"]:
        power = (c["j"] - c["i"] % 2) // 2 if parity else c["j"]
        out[c["i"]][power] = c["column"]
    return out


def _condition_columns(condition, layout):
    step = 2 if _parity(layout) else 1
    return {t["power"] // step: t["column"] for t in condition["terms"]}


def _variable(layout, v):
    """The polynomials' variable at speeds v: v^2 with parity, v otherwise."""
    return v * v if _parity(layout) else v


def _speeds(layout, x):
    """Speeds of the variable's values x (the inverse of :func:`_variable` on v > 0)."""
    return np.sqrt(x) if _parity(layout) else x


def _times_speed_power(value, v, x, m):
    """value * v^m, as value * x^(m // 2) * v^(m mod 2)."""
    for _ in range(m // 2):
        value = value * x
    return value * v if m % 2 else value


def _broadcast(table, v):
    table = np.asarray(table, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    return table, v, v * v


def polynomial(table, layout, v):
    """Coefficients of s^N .. s^0 (shape broadcast(table.shape[:-1], v.shape) + (N + 1,)) at
    speeds v (m/s): a_i = v^(i mod 2) sum_j c_{i,j} v^(j - i mod 2), Horner in v^2 (with
    parity; otherwise a_i = sum_j c_{i,j} v^j, Horner in v)."""
    table, v, x = _broadcast(table, v)
    parity = _parity(layout)
    if not parity:
        x = v
    a = []
    for i, columns in enumerate(_coefficient_columns(layout)):
        reduced = _horner(table, columns, x)
        a.append(reduced * v if (i % 2 and parity) else reduced)
    return np.stack(np.broadcast_arrays(*a), axis=-1)


def conditions(table, layout, v):
    """{name: value} of every Lienard-Chipart condition at speeds v (broadcast shape)."""
    table, v, x = _broadcast(table, v)
    var = x if _parity(layout) else v
    return {c["name"]: _times_speed_power(_horner(table, _condition_columns(c, layout), var),
                                          v, x, c["shift"])
            for c in layout["conditions"]}


def is_stable(table, layout, v):
    """True where every root has negative real part (Lienard-Chipart, every condition > 0);
    boundary speeds and v = 0 are not stable. Shape broadcast(table.shape[:-1], v.shape)."""
    values = list(conditions(table, layout, v).values())
    out = values[0] > 0
    for value in values[1:]:
        out &= value > 0
    return out


def _companion_roots(a):
    """Complex roots of each row of a (..., d + 1), highest power first, a[..., 0] != 0:
    eigenvalues of the companion matrices (numpy's eigvals), unsorted."""
    d = a.shape[-1] - 1
    comp = np.zeros(a.shape[:-1] + (d, d))
    comp[..., 0, :] = -a[..., 1:] / a[..., :1]
    idx = np.arange(d - 1)
    comp[..., idx + 1, idx] = 1.0
    return np.linalg.eigvals(comp).astype(np.complex128)


def roots(a):
    """Roots (1/s) of a_0 s^N + ... + a_N for each row of a (..., N + 1) (companion matrices),
    sorted by real part, then imaginary part."""
    return np.sort(_companion_roots(np.asarray(a, dtype=np.float64)), axis=-1)


# -- real roots of the condition polynomials --------------------------------------------------
def _quadratic_positive(c):
    """x > 0 with c0 + c1 x + c2 x^2 = 0 (rows of c (n, 3)), (n, 2), unsorted, NaN where absent:
    the operations of the Whipple's closed-form boundaries (no cancellation)."""
    C, B, A = c[:, 0], c[:, 1], c[:, 2]
    x = np.full((c.shape[0], 2), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        lin = (A == 0) & (B != 0)
        x[lin, 0] = -C[lin] / B[lin]
        disc = B * B - 4.0 * A * C
        quad = (A != 0) & (disc >= 0)
        q = -0.5 * (B + np.copysign(np.sqrt(np.where(quad, disc, 0.0)), B))
        qn = quad & (q != 0)
        x[qn, 0] = q[qn] / A[qn]
        x[qn, 1] = C[qn] / q[qn]
    return x


def _residual(c, x):
    """|P(x)| / sum_k |c_k| |x|^k for P with ascending coefficients c (n, d + 1), x (n, k)
    (NaN where x is NaN or the sum is 0)."""
    value = np.zeros_like(x)
    size = np.zeros_like(x)
    for k in range(c.shape[1] - 1, -1, -1):
        value = value * x + c[:, k:k + 1]
        size = size * np.abs(x) + np.abs(c[:, k:k + 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(value) / size


def _eigen_real(c):
    """Real roots x of polynomials of degree d >= 3 with ascending coefficients c (n, d + 1),
    c[:, d] != 0: (n, d), NaN where absent. The companion eigenvalues' real ones, and the real
    part of the upper member of a conjugate pair whose residual there is at rounding level (a
    double root split by rounding: see REAL_ROOT_RESIDUAL)."""
    r = _companion_roots(c[:, ::-1])
    x = np.where(r.imag >= 0, r.real, np.nan)
    with np.errstate(invalid="ignore"):
        keep = (r.imag == 0) | (_residual(c, x) <= REAL_ROOT_RESIDUAL)
    return np.where(keep, x, np.nan)


def _positive_roots(c):
    """Positive real roots x of sum_k c[:, k] x^k (rows c (n, d + 1)), (n, d), ascending,
    NaN-padded. Degree 1 and 2 in closed form (the Whipple's operations), higher by
    eigenvalues; rows whose leading coefficients vanish are solved at their actual degree."""
    n, width = c.shape
    x = np.full((n, width - 1), np.nan)
    nonzero = c != 0
    degree = np.where(nonzero.any(axis=1), width - 1 - np.argmax(nonzero[:, ::-1], axis=1), 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        for d in np.unique(degree):
            rows = degree == d
            if d == 0:
                continue
            if d == 1:
                found = (-c[rows, 0] / c[rows, 1])[:, None]
            elif d == 2:
                found = _quadratic_positive(c[rows, :3])
            else:
                found = _eigen_real(c[rows, :d + 1])
            x[rows, :d] = np.where(found > 0, found, np.nan)
    return np.sort(x, axis=1)


def _condition_coefficients(table, condition, layout):
    """Ascending coefficients in the variable (x = v^2 with parity, else v) of a condition's
    P (rows (n, degree + 1))."""
    columns = _condition_columns(condition, layout)
    out = np.zeros((table.shape[0], max(columns, default=0) + 1))
    for p, column in columns.items():
        out[:, p] = table[:, column]
    return out


def _condition_roots(table, layout):
    """{name: x} with x (n, k) the positive real roots in the variable (x = v^2 with parity, else
    x = v) of every condition's P, ascending, NaN-padded, for the rows of a 2-d table."""
    return {c["name"]: _positive_roots(_condition_coefficients(table, c, layout))
            for c in layout["conditions"]}


# -- boundaries -------------------------------------------------------------------------------
def _symmetric_pair(table, layout, x):
    """y = s^2 of the pair {s, -s} of roots at the speeds of the variable's values x (v = sqrt(x)
    with parity, v = x otherwise; x (n, k), NaN allowed): the root of
    O(y) = a_1 y^(n-1) + a_3 y^(n-2) + ... + a_{N-1} (with parity, odd coefficients over v: the
    same roots) with the smallest relative residual in E(y) = a_0 y^n + a_2 y^(n-1) + ... + a_N.
    Complex (n, k), NaN where x is NaN or O is constant there (no common root)."""
    a = np.stack([_horner(table[:, None, :], cols, x) for cols in _coefficient_columns(layout)],
                 axis=-1)                     # a_i (/ v^(i mod 2) with parity), (n, k, N + 1)
    even, odd = a[..., 0::2], a[..., 1::2]
    y = np.full(x.shape, np.nan + 0j)
    flat_odd = odd.reshape(-1, odd.shape[-1])
    flat_even = even.reshape(-1, even.shape[-1])
    flat_y = y.reshape(-1)
    nonzero = flat_odd != 0
    lead = np.where(nonzero.any(axis=1), np.argmax(nonzero, axis=1), odd.shape[-1])
    ok = np.isfinite(x).reshape(-1)
    for first in np.unique(lead[ok]):
        if first >= odd.shape[-1] - 1:
            continue
        rows = ok & (lead == first)
        candidates = _companion_roots(flat_odd[rows, first:])      # roots of O, (m, degree)
        e = flat_even[rows]
        value = np.zeros(candidates.shape, dtype=np.complex128)
        size = np.zeros(candidates.shape)
        for k in range(e.shape[1]):
            value = value * candidates + e[:, k:k + 1]
            size = size * np.abs(candidates) + np.abs(e[:, k:k + 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = np.abs(value) / size
        best = np.argmin(np.where(np.isnan(relative), np.inf, relative), axis=1)
        flat_y[rows] = np.take_along_axis(candidates, best[:, None], axis=1)[:, 0]
    return y


def _compact(values, *aligned):
    """Move each row's NaNs of ``values`` to the end, keeping order; ``aligned`` follow."""
    order = np.argsort(np.isnan(values), axis=-1, kind="stable")
    return [np.take_along_axis(a, order, axis=-1) for a in (values,) + aligned]


def boundaries(table, layout):
    """Speeds v > 0 (m/s) where a design's stability can change, from the table (..., width).

    Returns a dict of arrays of shape table.shape[:-1] + (k,), ascending, NaN-padded:

    - ``divergence``: roots of a_N: a real root passes through s = 0 (the Whipple's capsize);
    - ``oscillatory``: roots of Delta_{N-1} where a pair s = +-i omega is on the imaginary axis
      (the Whipple's weave), and ``frequency``: that omega (rad/s);
    - ``real_pair``: roots of Delta_{N-1} where the two roots with s_i + s_j = 0 are +-sigma
      (real) or a quadruple +-sigma +-i omega: nothing is on the imaginary axis, no boundary
      (y = s^2 of the pair is > 0 or complex, or no pair is found);
    - ``conditions``: {name: speeds} the roots of every condition polynomial (the cut points of
      :func:`stable_intervals`).
    """
    table = np.asarray(table, dtype=np.float64)
    shape = table.shape[:-1]
    flat = table.reshape(-1, table.shape[-1])
    found = _condition_roots(flat, layout)
    x = found[layout["oscillatory"]]
    y = _symmetric_pair(flat, layout, x)
    with np.errstate(invalid="ignore"):
        imaginary = (np.abs(y.imag) <= REAL_PAIR_TOLERANCE * np.abs(y)) & (y.real < 0)
        speed = _speeds(layout, x)
        omega = np.sqrt(-y.real)
    oscillatory, frequency = _compact(np.where(imaginary, speed, np.nan),
                                      np.where(imaginary, omega, np.nan))
    real_pair, = _compact(np.where(np.isfinite(x) & ~imaginary, speed, np.nan))

    def shaped(a):
        return a.reshape(shape + a.shape[-1:])

    return {"divergence": shaped(_speeds(layout, found[layout["divergence"]])),
            "oscillatory": shaped(oscillatory), "frequency": shaped(frequency),
            "real_pair": shaped(real_pair),
            "conditions": {name: shaped(_speeds(layout, r)) for name, r in found.items()}}


def stable_intervals(row, layout):
    """Open speed intervals (low, high) on v > 0 (m/s) where one design (a table row) is
    asymptotically stable; ``high`` may be inf.

    The conditions change sign only at v = 0 and at their positive real roots, so between
    consecutive cut points the verdict is constant and one test point per gap decides it
    (midpoints, and 2 v_last + 1 beyond the last). Cut points themselves are marginal, not
    stable: two stable gaps meeting at a speed stay two intervals. A double root split by
    rounding gives cut points about sqrt(eps) apart, and may split an interval there. For the
    Whipple this is bikegen.linear.stable_intervals, operation for operation.
    """
    row = np.asarray(row, dtype=np.float64).reshape(1, -1)
    x = np.concatenate([r.ravel() for r in _condition_roots(row, layout).values()])
    cuts = [0.0] + [float(c) for c in np.unique(_speeds(layout, x[np.isfinite(x)]))]
    tests = [0.5 * (a + b) for a, b in zip(cuts[:-1], cuts[1:])] + [2.0 * cuts[-1] + 1.0]
    highs = cuts[1:] + [np.inf]
    stable = is_stable(row[0], layout, np.array(tests))
    return [(lo, hi) for lo, hi, ok in zip(cuts, highs, stable) if ok]


def stable_width(table, layout, vmax):
    """Total length (m/s) of the speed intervals in (0, vmax) where each design (rows of the
    table (n, width)) is asymptotically stable, vectorized over the designs: the cut points of
    :func:`stable_intervals` below vmax, one test point per gap (its midpoint), the stable gaps'
    lengths summed. Equal to summing :func:`stable_intervals` clipped to (0, vmax)."""
    table = np.atleast_2d(np.asarray(table, dtype=np.float64))
    n = table.shape[0]
    found = _condition_roots(table, layout)
    speeds = _speeds(layout, np.concatenate(list(found.values()), axis=1))
    with np.errstate(invalid="ignore"):
        speeds = np.where(speeds < vmax, speeds, np.nan)
    cuts = np.sort(np.concatenate([np.zeros((n, 1)), speeds, np.full((n, 1), float(vmax))],
                                  axis=1), axis=1)
    cuts = np.where(np.isnan(cuts), float(vmax), cuts)
    lo, hi = cuts[:, :-1], cuts[:, 1:]
    ok = is_stable(table[:, None, :], layout, 0.5 * (lo + hi)) & (hi > lo)
    return np.where(ok, hi - lo, 0.0).sum(axis=1)
