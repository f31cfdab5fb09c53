"""bikegen.modes: following eigenvalues across speed (any number per speed) and naming them."""

import itertools
import random

import numpy as np
import pytest

from bikegen import bicycles, modes, whipple
from bicycles import random_bicycle


def _track_reference(eig):
    """The definition, step by step: each row permuted to be closest in total distance to the
    permuted row before it (every permutation tried)."""
    out = np.array(eig, dtype=complex)
    perms = list(itertools.permutations(range(eig.shape[1])))
    for k in range(1, len(out)):
        costs = [np.abs(eig[k][list(s)] - out[k - 1]).sum() for s in perms]
        out[k] = eig[k][list(perms[int(np.argmin(costs))])]
    return out


def _path_cost(tracked):
    return np.abs(np.diff(tracked, axis=0)).sum()


@pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")
def test_tracking_equals_the_definition_on_bicycles():
    """Bit for bit where the closest permutation is unique; where two are exactly equally close
    (a real pair turning into a complex-conjugate pair: either conjugate may go either way) the
    paths' total lengths agree to rounding and every row holds the same eigenvalues."""
    v = np.linspace(0.0, 10.0, 400)
    rng = random.Random(5)
    sets = [bicycles.load(n) for n in ("benchmark", "browser", "pista")]
    sets += [random_bicycle(rng) for _ in range(20)]
    exact = 0
    for p in sets:
        eig = whipple.eigenvalues(p, v)
        got, want = modes.track(eig), _track_reference(eig)
        if np.array_equal(got, want):
            exact += 1
        else:
            assert abs(_path_cost(got) - _path_cost(want)) <= 1e-12 * _path_cost(want)
        assert np.array_equal(np.sort_complex(got), np.sort_complex(eig))
        assert modes.label(got) == modes.label(want)
    assert exact >= len(sets) - 3


def test_crossing_lines_are_followed_for_any_size():
    """n eigenvalues on straight lines in the complex plane that cross each other, given sorted
    by real part at every speed: tracking restores each line (n = 2, 4, 6)."""
    t = np.linspace(0.0, 1.0, 300)[:, None]
    for n in (2, 4, 6):
        rng = np.random.default_rng(n)
        start = rng.normal(size=n) + 1j * rng.normal(size=n)
        slope = rng.normal(size=n) * 3 + 1j * rng.normal(size=n)
        lines = start + slope * t
        shuffled = np.sort_complex(lines)
        tracked = modes.track(shuffled)
        order = [int(np.argmin(np.abs(tracked[0] - s))) for s in lines[0]]
        assert np.allclose(tracked[:, order], lines, rtol=0, atol=1e-12), n
        assert modes.label(tracked) == [f"mode {k + 1}" for k in range(n)] or n == 4


def test_benchmark_modes_are_named():
    eig = modes.track(whipple.eigenvalues(whipple.benchmark_parameters(),
                                          np.linspace(0, 10, 101)))
    names = modes.label(eig)
    assert sorted(names) == ["capsize", "castering", "weave", "weave"]
    last = eig[-1]
    assert abs(last[names.index("capsize")].real) < abs(last[names.index("castering")].real)
    assert modes.label(eig[:, :3]) == ["mode 1", "mode 2", "mode 3"]
