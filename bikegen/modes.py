"""Following eigenvalues continuously across speed and naming the modes.

At each speed the four eigenvalues are permuted to be closest (in total distance) to those at
the previous speed; the benchmark's names are then given at the highest speed of the sweep:
the complex pair is the weave, of the two real roots the one nearer zero is the capsize mode
and the other the castering mode (Meijaard et al. 2007, Sec. 4). Where all four are real (low
speed) the pair that later becomes the weave is the one the tracking carries there.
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
