"""Following eigenvalues continuously across speed and naming the modes.

At each speed the eigenvalues are permuted to be closest (in total distance) to those at the
previous speed (:func:`track`). The names are then given at one speed well above the stable
range, the naming speed (REFERENCE_TOP = 10 m/s, doubled until it names them), by the modes
the model declares (its spec's ``modes``, written in ``derive/models/``: a name, a kind, the
coordinates that dominate its eigenvectors) and the mode shapes there (:func:`name`): an
oscillatory mode takes a complex-conjugate pair, a real mode one real eigenvalue, a pair
either; each eigenvalue's declared coordinates carry more than half of its eigenvector (the
squared moduli of its coordinate components, all in rad); of modes with the same coordinates
the 'slow' ones' eigenvalues are smaller in modulus than the 'fast' ones'; of the assignments
that satisfy this the one with the largest total share is taken. A mode declared 'at rest' is
named so at v = 0 instead and the others at the naming speed among the eigenvalues left; when
those do not fit, every mode is named at the naming speed.

The Whipple bicycle declares the names of Meijaard et al. (2007), Sec. 4: the weave (an
oscillation of roll and steer), the capsize (the slow real mode, mostly roll), the castering
(the fast real mode, mostly steer). The leaning rider adds Moore's (2012) rider mode (two
eigenvalues, mostly lean at rest). Where the modes change character (the Whipple's weave is two
real roots below about 1 m/s) the names are those the tracking carries there; where two real
roots meet, run as a conjugate pair and part again, the columns are continued by their mode
shapes (:func:`through_pairs`).

:func:`follow` names the eigenvalues at any grid of speeds (descending, negative, a single
speed) by that rule applied to one reference sweep from 0 upward, so that a speed's labels
and the column order do not depend on the grid: the reference runs from 0 to the larger of the
naming speed and the largest |v|, through every |v| of the grid. At a negative speed the
eigenvalues are those at |v| negated (P(s, -v) = P(-s, v): the same motions run backward in
time), and they are named as those. Eigenvalues that are not named (no declared modes, or no
naming speed names them) are called 'mode k'.
"""

import functools
import itertools
from typing import NamedTuple

import numpy as np


@functools.lru_cache(maxsize=None)
def _permutations(n):
    return np.array(list(itertools.permutations(range(n))), dtype=np.intp)


def track(eig):
    """Permute each row of ``eig`` (m, N) for continuity along the first axis; returns a copy.

    Row k is permuted by the permutation that minimizes its total distance to the already
    permuted row k - 1. That distance does not depend on how row k - 1 was permuted (relabel
    the sum), so the best permutation between each pair of raw rows is found for all rows at
    once and the permutations are then composed along the rows."""
    eig = np.asarray(eig, dtype=complex)
    m = len(eig)
    if m < 2:
        return eig.copy()
    perms = _permutations(eig.shape[1])
    best = np.empty((m, eig.shape[1]), dtype=np.intp)
    best[0] = np.arange(eig.shape[1])
    n = eig.shape[1]
    cols = np.arange(n)
    step = max(1, (1 << 20) // (perms.size or 1))          # bounded temporary arrays
    for s in range(1, m, step):
        e = min(m, s + step)
        # dist[k, i, j] = |eig[k][i] - eig[k - 1][j]|; a permutation's cost sums dist[k, perm[j], j]
        dist = np.abs(eig[s:e, :, None] - eig[s - 1:e - 1, None, :])
        cost = dist[:, perms, cols].sum(axis=2)
        best[s:e] = perms[np.argmin(cost, axis=1)]
    order = np.empty_like(best)
    order[0] = best[0]
    for k in range(1, m):            # out[k] = eig[k][best[k][order[k - 1]]]
        order[k] = best[k][order[k - 1]]
    return np.take_along_axis(eig, order, axis=1)


#: Eigenvalues a mode of each kind takes (the spec's kinds; derive.analyses.linear.MODE_KINDS).
KINDS = {"oscillatory": 2, "real": 1, "pair": 2}
#: An eigenvalue is real when |imag| <= REAL_TOL max(1, |s|); two form a conjugate pair when
#: they are each other's conjugates to PAIR_TOL max(1, |s|).
REAL_TOL = 1e-12
PAIR_TOL = 1e-8
#: A named eigenvalue's declared coordinates carry more than this share of its eigenvector.
DOMINANT = 0.5


class Mode(NamedTuple):
    """A declared mode: its name, kind (KINDS), the indices of its dominant coordinates, its
    speed ('slow', 'fast' or None) among the modes with the same coordinates, and where it is
    named: 'speed' (the naming speed) or 'rest' (v = 0)."""
    name: str
    kind: str
    coordinates: tuple
    speed: str = None
    at: str = "speed"

    @classmethod
    def declared(cls, part):
        """The modes a linear analysis' spec part declares (``modes``, ``coordinates``)."""
        index = {c: j for j, c in enumerate(part["coordinates"])}
        return tuple(cls(m["name"], m["kind"], tuple(index[c] for c in m["coordinates"]),
                         m.get("speed"), m.get("at") or "speed")
                     for m in part.get("modes", ()))


def shares(shapes):
    """Each coordinate's share of each mode shape (..., n): |x_j|^2 / sum_k |x_k|^2."""
    a = np.abs(np.asarray(shapes, dtype=complex)) ** 2
    return a / a.sum(axis=-1, keepdims=True)


def _partners(row):
    """For each eigenvalue the index of its conjugate partner, itself when real, None when a
    complex one has none."""
    n = len(row)
    scale = np.maximum(1.0, np.abs(row))
    real = np.abs(row.imag) <= REAL_TOL * scale
    out = []
    for k in range(n):
        if real[k]:
            out.append(k)
            continue
        d = np.abs(row - np.conj(row[k]))
        d[real] = np.inf
        d[k] = np.inf
        j = int(np.argmin(d))
        out.append(j if d[j] <= PAIR_TOL * scale[k] else None)
    return out


def name(row, shapes, declared, complete=True):
    """Names of the eigenvalues ``row`` (N,) at one speed by the ``declared`` modes (Mode) from
    their mode shapes ``shapes`` (N, n) (module docstring); None when no assignment of the
    declared modes fits (kinds, dominance). ``complete``: the modes take every eigenvalue;
    else they may take some, the others' names None."""
    row = np.asarray(row, dtype=complex)
    N = len(row)
    size = sum(KINDS[m.kind] for m in declared)
    if not declared or size > N or (complete and size != N):
        return None
    partner = _partners(row)
    if any(j is None for j in partner) or any(partner[j] != k for k, j in enumerate(partner)):
        return None
    S = shares(shapes)
    fit = np.array([[S[k, list(m.coordinates)].sum() for m in declared] for k in range(N)])
    ok = fit > DOMINANT
    best = [-1.0, None]

    def choices(i, free):
        """The column sets mode i can take among the free columns."""
        kind = declared[i].kind
        reals = [k for k in free if partner[k] == k and ok[k, i]]
        if kind in ("oscillatory", "pair"):
            for k in free:
                j = partner[k]
                if j != k and j in free and row[k].imag > 0 and ok[k, i] and ok[j, i]:
                    yield (k, j)
        if kind == "real":
            for k in reals:
                yield (k,)
        if kind == "pair":
            for a in range(len(reals)):
                for b in range(a + 1, len(reals)):
                    yield (reals[a], reals[b])

    def ordered(taken):
        """Every 'slow' mode slower than every 'fast' one with the same coordinates."""
        size = {i: np.abs(row[list(cols)]) for i, cols in taken}
        for i, _ in taken:
            for j, _ in taken:
                if (declared[i].speed == "slow" and declared[j].speed == "fast"
                        and declared[i].coordinates == declared[j].coordinates
                        and size[i].max() >= size[j].min()):
                    return False
        return True

    def search(i, free, score, taken):
        if i == len(declared):
            if score > best[0] and ordered(taken):
                best[0], best[1] = score, list(taken)
            return
        for cols in choices(i, free):
            search(i + 1, free - set(cols), score + fit[list(cols), i].sum(),
                   taken + [(i, cols)])

    search(0, frozenset(range(N)), 0.0, [])
    if best[1] is None:
        return None
    names = [None] * N
    for i, cols in best[1]:
        for k in cols:
            names[k] = declared[i].name
    return names


def label(tracked, shapes=None, declared=()):
    """Names of the tracked columns (m, N), decided at the last row (the highest speed) from
    its mode shapes ``shapes`` (N, n) by the ``declared`` modes (:func:`name`); 'mode k' for
    every column when they do not name them (or none are given)."""
    last = np.asarray(tracked)[-1]
    names = name(last, shapes, declared) if shapes is not None else None
    return names if names is not None else [f"mode {k + 1}" for k in range(len(last))]


#: The naming speed of :func:`follow` (m/s), doubled (up to REFERENCE_DOUBLINGS times) until it
#: names the modes; its reference sweep runs from 0 to the larger of it and the grid's top
#: speed, in REFERENCE_POINTS steps.
REFERENCE_TOP = 10.0
REFERENCE_POINTS = 1000
REFERENCE_DOUBLINGS = 4


def _order(last, names, declared):
    """Column order: the declared modes in their declared order, a mode's two eigenvalues the
    one with the larger imaginary part first, then the larger real part."""
    order = []
    for m in declared:
        cols = [k for k in range(len(names)) if names[k] == m.name]
        order += sorted(cols, key=lambda k: (-last[k].imag, -last[k].real))
    return order


def _similarity(x, y):
    """|x . conj(y)| / (|x| |y|) of two mode shapes: 1 for the same shape."""
    return abs(np.vdot(y, x)) / (np.linalg.norm(x) * np.linalg.norm(y))


def through_pairs(tracked, speeds, state_matrices):
    """Tracked eigenvalues (m, N) at increasing ``speeds`` (m,) with the columns that leave a
    complex-conjugate pair matched to those that entered it by their mode shapes; a copy.

    Two real roots that meet, run as a conjugate pair over some speeds and part again are
    equally close to either way of continuing (the pair's members are equidistant from both
    roots it splits into), so :func:`track` continues them arbitrarily. Here the way that keeps
    the mode shapes is taken. Next to the pair the two shapes nearly coincide (they are one at
    the meeting point), so each side is represented by the row of its real stretch where the
    two shapes differ most (least :func:`_similarity`); if those before are more alike
    (summed) to the crossed ones after than to the straight ones, the two columns are exchanged
    from the end of the pair on. Pairs at either end of the sweep are left as they are."""
    out = np.array(tracked, dtype=complex)
    m, N = out.shape
    shapes = None

    def real_rows(a, b):
        scale = np.maximum(1.0, np.abs(out[:, [a, b]]))
        return (np.abs(out[:, [a, b]].imag) <= REAL_TOL * scale).all(axis=1)

    def most_distinct(rows, a, b):
        x, y = shapes[rows, a], shapes[rows, b]
        sims = np.abs((np.conj(y) * x).sum(axis=-1)) / (np.linalg.norm(x, axis=-1)
                                                        * np.linalg.norm(y, axis=-1))
        return rows[int(np.argmin(sims))]

    for a in range(N):
        for b in range(a + 1, N):
            scale = np.maximum(1.0, np.abs(out[:, a]))
            paired = ((np.abs(out[:, a].imag) > REAL_TOL * scale)
                      & (np.abs(out[:, a] - np.conj(out[:, b])) <= PAIR_TOL * scale))
            i = 0
            while i < m:
                if not paired[i]:
                    i += 1
                    continue
                first, j = i, i
                while j + 1 < m and paired[j + 1]:
                    j += 1
                i = j + 1
                real = real_rows(a, b)           # the real stretches either side
                before, after = [], []
                p0 = first - 1
                while p0 >= 0 and real[p0]:
                    before.append(p0)
                    p0 -= 1
                p1 = j + 1
                while p1 < m and real[p1]:
                    after.append(p1)
                    p1 += 1
                if not before or not after:
                    continue
                if shapes is None:
                    shapes = eigenvectors(state_matrices(speeds), out)
                r0, r1 = most_distinct(before, a, b), most_distinct(after, a, b)
                X0, X1 = shapes[r0], shapes[r1]
                straight = _similarity(X0[a], X1[a]) + _similarity(X0[b], X1[b])
                crossed = _similarity(X0[a], X1[b]) + _similarity(X0[b], X1[a])
                if crossed > straight:
                    out[j + 1:, [a, b]] = out[j + 1:, [b, a]]
                    shapes[j + 1:, [a, b]] = shapes[j + 1:, [b, a]]
    return out


def _names(eig, ref, at, state_matrices, declared):
    """Names of the tracked columns of a reference sweep (rows at speeds ``ref``, from 0 up):
    the modes declared 'at rest' from the first row (v = 0) and the others from row ``at``
    (the naming speed) among the columns left; failing that (the rest's roots may be carried
    into other modes, e.g. through a near crossing at low speed), every mode from row ``at``;
    None when neither names them."""
    rest = [m for m in declared if m.at == "rest"]
    moving = [m for m in declared if m.at != "rest"]
    row = eig[at:at + 1]
    top = eigenvectors(state_matrices(ref[at:at + 1]), row)[0]
    if rest:
        names = name(eig[0], eigenvectors(state_matrices(ref[:1]), eig[:1])[0], rest,
                     complete=not moving)
        left = [k for k in range(eig.shape[1]) if names is not None and names[k] is None]
        got = name(row[0, left], top[left], moving) if moving and names is not None else None
        if names is not None and (got is not None or not moving):
            for k, n in zip(left, got or ()):
                names[k] = n
            return names
    return name(row[0], top, declared)


def follow(eigenvalues, speeds, state_matrices=None, declared=()):
    """Eigenvalues (m, N) at ``speeds`` (m,) with their column names (module docstring):
    ``eigenvalues(v)`` returns (len(v), N) eigenvalues at speeds v, ``state_matrices(v)`` the
    state matrices (len(v), 2n, 2n) (states: coordinates, then their rates) whose eigenvectors
    name the modes ``declared`` (Mode; a linear model's ``declared_modes``). Columns are in the
    declared order when the modes are named, else tracked and named 'mode k'."""
    speeds = np.asarray(speeds, dtype=float).ravel()
    a = np.abs(speeds)
    naming = REFERENCE_TOP
    for _ in range(REFERENCE_DOUBLINGS + 1):
        top = max(naming, float(a.max()) if a.size else 0.0)
        ref = np.union1d(np.linspace(0.0, top, REFERENCE_POINTS + 1), np.append(a, naming))
        at = int(np.searchsorted(ref, naming))
        eig = track(eigenvalues(ref))
        names = None
        if declared and state_matrices is not None:
            eig = through_pairs(eig, ref, state_matrices)
            names = _names(eig, ref, at, state_matrices, declared)
        if names is not None or not declared or state_matrices is None:
            break
        naming *= 2.0
    if names is not None:
        order = _order(eig[at], names, declared)
    else:
        names = label(eig)
        order = list(range(eig.shape[1]))
    eig, names = eig[:, order], [names[k] for k in order]
    out = eig[np.searchsorted(ref, a)]
    negative = np.flatnonzero(speeds < 0)
    if negative.size:
        got = np.asarray(eigenvalues(speeds[negative]), dtype=complex)
        for i, row in zip(negative, got):
            want = -out[i]
            perms = _permutations(len(row))
            cost = np.abs(row[perms] - want[None, :]).sum(axis=1)
            out[i] = row[perms[np.argmin(cost)]]
    return out, names


def eigenvectors(A, eig):
    """Coordinate components (m, N, n) of the eigenvectors of state matrices A (m, 2n, 2n),
    states [coordinates, rates] (the Whipple: roll and steer, n = 2), for the eigenvalues
    ``eig`` (m, N) (e.g. tracked ones), each scaled so that its largest component is 1 (mode
    shapes; the rate components are the eigenvalue times these)."""
    A = np.asarray(A)
    eig = np.asarray(eig, dtype=complex)
    n = A.shape[-1] // 2
    w, V = np.linalg.eig(A)
    j = np.argmin(np.abs(w[:, None, :] - eig[:, :, None]), axis=-1)       # (m, N)
    x = np.take_along_axis(V[:, :n, :], j[:, None, :], axis=2).transpose(0, 2, 1)
    big = np.take_along_axis(x, np.argmax(np.abs(x), axis=-1)[..., None], axis=-1)
    return np.where(big != 0, x / np.where(big != 0, big, 1.0), x)
