"""Following eigenvalues continuously across speed and naming the modes.

At each speed the eigenvalues are permuted to be closest (in total distance) to those at the
previous speed; the benchmark's names are then given at the highest speed of the sweep:
the complex pair is the weave, of the two real roots the one nearer zero is the capsize mode
and the other the castering mode (Meijaard et al. 2007, Sec. 4). Where all four are real (low
speed) the pair that later becomes the weave is the one the tracking carries there. Any number
of eigenvalues per speed is followed (models with n degrees of freedom have 2n); the names are
the Whipple bicycle's, given when there are four.

:func:`follow` names the eigenvalues at any grid of speeds (descending, negative, a single
speed) by that same rule applied to one reference sweep from 0 upward, so that a speed's labels
and the column order do not depend on the grid: the reference runs from 0 to
max(REFERENCE_TOP, |v|), through every |v| of the grid. At a negative speed the eigenvalues are
those at |v| negated (P(s, -v) = P(-s, v): the same motions run backward in time), and they are
named as those.
"""

import functools
import itertools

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


def label(tracked):
    """Names of the tracked columns, decided at the last row (the highest speed): with four
    eigenvalues ('weave', 'weave', 'capsize', 'castering') where identifiable; columns that are
    not identifiable, and every column of other sizes, are named 'mode k'."""
    last = np.asarray(tracked)[-1]
    n = len(last)
    names = [f"mode {k + 1}" for k in range(n)]
    if n != 4:
        return names
    cplx = [k for k in range(4) if abs(last[k].imag) > 1e-12 * max(1.0, abs(last[k]))]
    real = [k for k in range(4) if k not in cplx]
    for k in cplx:
        names[k] = "weave"
    if len(real) == 2:
        a, b = sorted(real, key=lambda k: abs(last[k].real))
        names[a], names[b] = "capsize", "castering"
    return names


#: The reference sweep of :func:`follow`: 0 to at least this speed (m/s), in REFERENCE_POINTS
#: steps, extended (doubled, up to REFERENCE_DOUBLINGS times) until its top speed names the modes.
REFERENCE_TOP = 10.0
REFERENCE_POINTS = 1000
REFERENCE_DOUBLINGS = 4
#: Column order of :func:`follow` when the modes are named.
ORDER = ("weave", "weave", "capsize", "castering")


def _order(last, names):
    """Column order putting the named modes in ORDER (the weave with the positive imaginary
    part first); None when the names are not the benchmark's."""
    if sorted(names) != sorted(ORDER):
        return None
    weave = sorted((k for k in range(len(names)) if names[k] == "weave"),
                   key=lambda k: -last[k].imag)
    return weave + [names.index("capsize"), names.index("castering")]


def follow(eigenvalues, speeds):
    """Eigenvalues (m, N) at ``speeds`` (m,) with their column names (module docstring):
    ``eigenvalues(v)`` returns (len(v), N) eigenvalues at speeds v. Columns are in ORDER when
    the reference sweep names the modes (N = 4), else tracked and named 'mode k'."""
    speeds = np.asarray(speeds, dtype=float).ravel()
    a = np.abs(speeds)
    top = max(REFERENCE_TOP, float(a.max()) if a.size else 0.0)
    for _ in range(REFERENCE_DOUBLINGS + 1):
        ref = np.union1d(np.linspace(0.0, top, REFERENCE_POINTS + 1), a)
        eig = track(eigenvalues(ref))
        names = label(eig)
        order = _order(eig[-1], names)
        if order is not None:
            break
        top *= 2.0
    if order is None:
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
    n = A.shape[-1] // 2
    w, V = np.linalg.eig(A)
    out = np.empty(eig.shape + (n,), dtype=complex)
    for i in range(eig.shape[0]):
        for k in range(eig.shape[1]):
            j = int(np.argmin(np.abs(w[i] - eig[i, k])))
            x = V[i, :n, j]
            big = x[np.argmax(np.abs(x))]
            out[i, k] = x / big if big != 0 else x
    return out
