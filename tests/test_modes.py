"""bikegen.modes: following eigenvalues across speed (any number per speed) and naming them."""

import itertools
import random

import numpy as np
import pytest

import bikegen
from bikegen import bicycles, modes, whipple, whipple_rider_lean as wrl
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
    exact = named = 0
    for p in sets:
        eig = whipple.eigenvalues(p, v)
        got, want = modes.track(eig), _track_reference(eig)
        if np.array_equal(got, want):
            exact += 1
        else:
            assert abs(_path_cost(got) - _path_cost(want)) <= 1e-12 * _path_cost(want)
        assert np.array_equal(np.sort_complex(got), np.sort_complex(eig))
        A = whipple.state_space(p, v[-1:])[0]
        declared = bikegen.model("whipple").declared_modes
        names = [modes.label(x, modes.eigenvectors(A, x[-1:])[0], declared) for x in (got, want)]
        assert names[0] == names[1]
        named += "weave" in names[0]
    assert exact >= len(sets) - 3
    assert named >= len(sets) - 3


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
        assert modes.label(tracked) == [f"mode {k + 1}" for k in range(n)]


def test_benchmark_modes_are_named():
    """The benchmark's modes (Meijaard et al. 2007, Sec. 4): at 10 m/s the complex pair is
    the weave, the real root nearer zero the capsize, the other the castering; columns in the
    declared order, the weave with the positive imaginary part first."""
    v = np.linspace(0, 10, 101)
    eig, names = whipple.modes(whipple.benchmark_parameters(), v)
    assert names == ["weave", "weave", "capsize", "castering"]
    last = eig[-1]
    assert last[0].imag > 0 and last[1] == np.conj(last[0])
    assert abs(last[2].real) < abs(last[3].real) and last[2].imag == last[3].imag == 0
    tracked = modes.track(whipple.eigenvalues(whipple.benchmark_parameters(), v))
    assert modes.label(tracked) == [f"mode {k + 1}" for k in range(4)]      # no declaration
    declared = bikegen.model("whipple").declared_modes
    shapes = modes.eigenvectors(whipple.state_space(whipple.benchmark_parameters(), 10.0)[0][None],
                                tracked[-1:])[0]
    assert sorted(modes.label(tracked, shapes, declared)) == sorted(names)
    assert modes.label(tracked[:, :3], shapes[:3], declared) == ["mode 1", "mode 2", "mode 3"]


def _meijaard_names(row):
    """Meijaard et al. (2007), Sec. 4, from the eigenvalues alone: the complex pair is the
    weave, of the two real roots the one nearer zero the capsize, the other the castering."""
    cplx = [k for k in range(4) if row[k].imag != 0]
    real = sorted((k for k in range(4) if row[k].imag == 0), key=lambda k: abs(row[k]))
    if len(cplx) != 2 or len(real) != 2:
        return None
    names = [None] * 4
    names[cplx[0]] = names[cplx[1]] = "weave"
    names[real[0]], names[real[1]] = "capsize", "castering"
    return names


@pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")
@pytest.mark.filterwarnings("ignore:front frame inertia:UserWarning")
def test_whipple_names_are_meijaards_on_bicycles():
    """The Whipple model's declared modes name every measured bicycle and 100 random ones as
    Meijaard's rule on the eigenvalues does, at every top speed of the reference sweep
    (10 to 160 m/s); where that rule names nothing (no complex pair), neither does the
    declaration."""
    rng = random.Random(11)
    sets = [bicycles.load(n) for n in bicycles.names() if n != "tms"]
    sets += [random_bicycle(rng) for _ in range(100)]
    declared = bikegen.model("whipple").declared_modes
    named = 0
    for p in sets:
        for top in (10.0, 20.0, 40.0, 80.0, 160.0):
            row = whipple.eigenvalues(p, np.array([top]))
            shapes = modes.eigenvectors(whipple.state_space(p, np.array([top]))[0], row)[0]
            want = _meijaard_names(row[0])
            assert modes.name(row[0], shapes, declared) == want, (p, top)
            named += want is not None
    assert named >= 0.9 * 5 * len(sets)


# -- the leaning rider ---------------------------------------------------------------------------
#: Lean joints (k9 N m/rad, c9 N m s/rad) on Jason and the Browser: free (Moore 2012's Fig.
#: 6.15), de Lorenzo's estimate (Moore's Fig. 6.16), undamped, soft, stiff, nearly rigid,
#: overdamped.
JOINTS = ((0.0, 0.0), (128.0, 50.0), (128.0, 0.0), (30.0, 5.0), (500.0, 10.0), (1e4, 50.0),
          (50.0, 200.0))
#: The coordinates each of the leaning rider's modes is dominated by, from its eigenvectors.
DOMINANT = {"weave": ("roll", "steer"), "capsize": ("roll",), "castering": ("steer",),
            "rider": ("lean",)}


def _rider(k9, c9):
    return dict(wrl.browser_jason_parameters(), k9=k9, c9=c9)


def _shares(p, v, eig):
    """Each coordinate's share |x_j|^2 / |x|^2 of the eigenvector of each eigenvalue in eig,
    from numpy's eigenvectors of the state matrix."""
    w, V = np.linalg.eig(wrl.state_space(p, v)[0])
    out = []
    for z in eig:
        x = V[:3, int(np.argmin(np.abs(w - z)))]
        out.append(np.abs(x) ** 2 / (np.abs(x) ** 2).sum())
    return np.array(out)


@pytest.mark.parametrize("k9, c9", JOINTS)
def test_rider_lean_modes_are_dominated_by_their_coordinates(k9, c9):
    """Every joint names all six eigenvalues: weave, weave, capsize, castering, rider, rider, and
    numpy's eigenvectors of the state matrix bear the names out (shares of the squared coordinate
    components): at 10, 20 and 40 m/s, wherever the castering is real, the capsize is real and roll
    carries more than 0.9 of it, steer more than 0.9 of the castering, the capsize is the slower of
    the two, and at 10 m/s the weave is the oscillation with the largest roll-and-steer share
    (faster, the rider's lean takes over the weave of a stiff joint, as Moore (2012) finds in de
    Lorenzo's model); each rider eigenvalue is dominated by lean (> 1/2) at rest or at 10 m/s, and
    at rest for the joints Moore (2012) and de Lorenzo use."""
    p = _rider(k9, c9)
    coords = list(wrl.COORDINATES)
    speeds = np.array([0.0, 10.0, 20.0, 40.0])
    eig, names = wrl.modes(p, speeds)
    assert names == ["weave", "weave", "capsize", "castering", "rider", "rider"]
    S = np.array([_shares(p, v, row) for v, row in zip(speeds, eig)])
    roll, steer, lean = (coords.index(c) for c in ("roll", "steer", "lean"))
    checked = 0
    for i in range(1, len(speeds)):
        if eig[i, 3].imag != 0:
            continue                     # the castering paired with a rider root
        checked += 1
        assert eig[i, 2].imag == 0 and S[i, 2, roll] > 0.9, (speeds[i], S[i, 2])
        assert S[i, 3, steer] > 0.9 and abs(eig[i, 2]) < abs(eig[i, 3]), (speeds[i], S[i, 3])
        oscillations = [k for k in range(6) if eig[i, k].imag > 0]
        if speeds[i] == 10.0:            # faster, lean takes over the weave of a stiff joint
            assert max(oscillations, key=lambda k: S[i, k, roll] + S[i, k, steer]) == 0
    assert checked >= 2
    for k in (4, 5):
        assert max(S[0, k, lean], S[1, k, lean]) > 0.5, (k, S[:2, k])
        if (k9, c9) in ((0.0, 0.0), (128.0, 50.0), (128.0, 0.0), (1e4, 50.0)):
            assert S[0, k, lean] > 0.5


def test_rider_lean_modes_change_character_with_speed():
    """Where the modes change character (Jason on the Browser): with de Lorenzo's joint the
    castering and the fast rider root run as one oscillation between about 7 and 13 m/s
    (a conjugate pair at 10 m/s, two real roots at 5 and 20 m/s), and with a soft, heavily
    damped joint (k9 = 50, c9 = 200) the slow rider root, lean at rest (share > 0.8), is
    mostly roll at 10 m/s (> 0.9) while its eigenvalue stays within 0.29 to 0.33 1/s."""
    p = _rider(128.0, 50.0)
    eig, names = wrl.modes(p, np.array([5.0, 10.0, 20.0]))
    castering, fast = eig[:, 3], eig[:, 5]
    assert castering[1].imag != 0 and fast[1] == np.conj(castering[1])
    assert castering[[0, 2]].imag.tolist() == [0, 0] and fast[[0, 2]].imag.tolist() == [0, 0]
    p = _rider(50.0, 200.0)
    v = np.array([0.0, 10.0])
    eig, names = wrl.modes(p, v)
    slow = int(np.argmin(np.where(np.array(names) == "rider", np.abs(eig[0]), np.inf)))
    S = [_shares(p, x, row) for x, row in zip(v, eig)]
    assert S[0][slow, 2] > 0.8 and S[1][slow, 0] > 0.9
    assert 0.29 < eig[:, slow].real.min() and eig[:, slow].real.max() < 0.33


def test_rider_lean_names_do_not_depend_on_the_grid():
    """Names and each speed's values are those of the reference sweep on any grid."""
    p = _rider(128.0, 50.0)
    up, names = wrl.modes(p, np.linspace(0, 10, 11))
    for grid in (np.linspace(10, 0, 11), np.array([5.0]), np.linspace(2, 8, 4)):
        got, again = wrl.modes(p, grid)
        assert again == names
        for v, row in zip(grid, got):
            assert np.array_equal(row, up[int(round(v))])


@pytest.mark.parametrize("k9, c9", [j for j in JOINTS if j[0] > 100])
def test_rider_lean_boundaries_are_where_the_named_modes_cross_zero(k9, c9):
    """Each boundary speed is where one named mode's real part changes sign (2e-6 m/s either
    side): at a capsize speed the capsize, a real root; at a weave speed an oscillation, the
    weave, but for the undamped joint (k9 = 128, c9 = 0), whose lean oscillation crosses at
    4.894 m/s: the boundaries name a crossing by its kind (spec boundary_names), the modes
    tell the weave from the rider."""
    p = _rider(k9, c9)
    b = wrl.boundaries(p)
    assert b["stable"]
    crossings = []
    for mode in ("weave", "capsize"):
        for vb in np.ravel(b[mode]):
            if not np.isfinite(vb) or vb <= 0:
                continue
            eig, names = wrl.modes(p, np.array([vb - 2e-6, vb + 2e-6]))
            signs = np.sign(eig.real)
            changed = {names[k] for k in range(6) if signs[0, k] != signs[1, k]}
            kinds = {bool(eig[0, k].imag) for k in range(6) if signs[0, k] != signs[1, k]}
            assert len(changed) == 1 and kinds == {mode == "weave"}, (mode, vb, eig)
            crossings.append((round(float(vb), 3), mode, changed.pop()))
    for vb, mode, named in crossings:
        assert named == mode or (k9, c9, vb, named) == (128.0, 0.0, 4.894, "rider"), crossings


def test_rider_lean_modes_as_moore_describes_them():
    """Moore (2012), sec. Leaning rider extension, with Jason on the Browser. With a free lean
    joint (k9 = c9 = 0) the largest eigenvalue is the rider mode, real, "with a time to double
    of about a tenth of a second" (here 0.093 to 0.099 s), "constant with respect to speed"
    (within 7 % over 0 to 10 m/s), and there is no stable speed. With de Lorenzo's k9 = 128
    N m/rad and c9 = 50 N m s/rad "the highly unstable rider mode is stabilized and the
    stable speed range observed in the Whipple model is restored": both rider eigenvalues
    have negative real parts at every speed, and the stable range is within 0.25 m/s of that
    of the nearly rigid joint (k9 = 1e4 N m/rad; the Whipple model with the rider rigid:
    tests/test_rider_lean.py)."""
    v = np.linspace(0.0, 10.0, 101)
    eig, names = wrl.modes(_rider(0.0, 0.0), v)
    rider = eig[:, [k for k, n in enumerate(names) if n == "rider"]]
    top = rider[:, 0]
    assert np.all(top.imag == 0) and np.array_equal(top.real, eig.real.max(axis=1))
    double = np.log(2.0) / top.real
    assert 0.09 < double.min() and double.max() < 0.1
    assert top.real.max() / top.real.min() < 1.07
    assert wrl.boundaries(_rider(0.0, 0.0))["stable"] == []
    eig, names = wrl.modes(_rider(128.0, 50.0), v)
    rider = eig[:, [k for k, n in enumerate(names) if n == "rider"]]
    assert rider.real.max() < 0
    (lo, hi), = wrl.boundaries(_rider(128.0, 50.0))["stable"]
    (lo_rigid, hi_rigid), = wrl.boundaries(_rider(1e4, 50.0))["stable"]
    assert abs(lo - lo_rigid) < 0.25 and abs(hi - hi_rigid) < 0.25
