"""Following eigenvalues continuously across speed and naming the modes.

At each speed the four eigenvalues are permuted to be closest (in total distance) to those at
the previous speed; the benchmark's names are then given at the highest speed of the sweep:
the complex pair is the weave, of the two real roots the one nearer zero is the capsize mode
and the other the castering mode (Meijaard et al. 2007, Sec. 4). Where all four are real (low
speed) the pair that later becomes the weave is the one the tracking carries there.

:func:`follow` names the eigenvalues at any grid of speeds (descending, negative, a single
speed) by that same rule applied to one reference sweep from 0 upward, so that a speed's labels
and the column order do not depend on the grid: the reference runs from 0 to
max(REFERENCE_TOP, |v|), through every |v| of the grid. At a negative speed the eigenvalues are
those at |v| negated (P(s, -v) = P(-s, v): the same motions run backward in time), and they are
named as those.
"""

import itertools

import numpy as np

_PERMS = np.array(list(itertools.permutations(range(4))))


def track(eig):
    """Permute each row of ``eig`` (m, 4) for continuity along the first axis; returns a copy."""
    eig = np.asarray(eig, dtype=complex)
    out = eig.copy()
    for k in range(1, len(eig)):
        prev = out[k - 1]
        cost = np.abs(eig[k][_PERMS] - prev[None, :]).sum(axis=1)
        out[k] = eig[k][_PERMS[np.argmin(cost)]]
    return out


def label(tracked):
    """Names ('weave', 'weave', 'capsize', 'castering') of the tracked columns, decided at the
    last row (the highest speed); columns that are not identifiable are named 'mode k'."""
    last = tracked[-1]
    names = [f"mode {k + 1}" for k in range(4)]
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
    weave = sorted((k for k in range(4) if names[k] == "weave"), key=lambda k: -last[k].imag)
    return weave + [names.index("capsize"), names.index("castering")]


def follow(eigenvalues, speeds):
    """Eigenvalues (m, 4) at ``speeds`` (m,) with their column names (module docstring):
    ``eigenvalues(v)`` returns (len(v), 4) eigenvalues at speeds v. Columns are in ORDER when
    the reference sweep names the modes, else tracked and named 'mode k'."""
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
        order = list(range(4))
    eig, names = eig[:, order], [names[k] for k in order]
    out = eig[np.searchsorted(ref, a)]
    negative = np.flatnonzero(speeds < 0)
    if negative.size:
        got = np.asarray(eigenvalues(speeds[negative]), dtype=complex)
        for i, row in zip(negative, got):
            want = -out[i]
            cost = np.abs(row[_PERMS] - want[None, :]).sum(axis=1)
            out[i] = row[_PERMS[np.argmin(cost)]]
    return out, names


def eigenvectors(A, eig):
    """Roll and steer components (m, 4, 2) of the eigenvectors of state matrices A (m, 4, 4)
    for the eigenvalues ``eig`` (m, 4) (e.g. tracked ones), each scaled so that its larger
    component is 1 (mode shapes; the rate components are the eigenvalue times these)."""
    A = np.asarray(A)
    w, V = np.linalg.eig(A)
    out = np.empty(eig.shape + (2,), dtype=complex)
    for i in range(eig.shape[0]):
        for k in range(4):
            j = int(np.argmin(np.abs(w[i] - eig[i, k])))
            x = V[i, :2, j]
            big = x[np.argmax(np.abs(x))]
            out[i, k] = x / big if big != 0 else x
    return out
