"""Riders as rigid bodies on the rear frame (bikegen.riders, whipple.with_rider): the shipped
rider files, BicycleParameters' own combination as the reference (bicycle parameters,
eigenvalues and stable speed ranges of the combined bicycle), one combination done by hand in
exact arithmetic, the invariants of merging two bodies (total mass, mass centre, the
parallel-axis theorem about any point) over random bodies, broadcasting and bad input."""

import fnmatch
import hashlib
import json
import pathlib
import random
import re
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from bicycles import _inertia, random_bicycle
from bikegen import bicycles, riders, whipple

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = pathlib.Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module")
def reference():
    """BicycleParameters 1.5.2's Bicycle.add_rider for each shipped rider on its bicycle; see
    tests/data/make_riders_reference.py."""
    return json.loads((DATA / "bicycleparameters_riders_reference.json").read_text())["riders"]


def _quiet(fn, *args, **kw):
    """Browser's rear frame alone breaks the triangle inequality by 2.3 % (a warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return fn(*args, **kw)


def _name(entry):
    return f"{entry['rider'].lower()}-{entry['bicycle'].lower()}"


# --- shipped data ----------------------------------------------------------------------------

def test_shipped_riders_are_the_reference_files(reference):
    """Every shipped rider file is one BicycleParameters combined (same bytes), named
    'rider-bicycle' after the shipped bicycle it was measured on."""
    assert riders.names() == sorted(_name(e) for e in reference.values())
    assert len(riders.names()) == 3
    for entry in reference.values():
        name = _name(entry)
        path = riders.path(name)
        assert path.name == entry["rider_file"]
        assert hashlib.sha256(path.read_bytes()).hexdigest() == entry["rider_file_sha256"]
        bike = bicycles.path(riders.bicycle_of(name))
        assert hashlib.sha256(bike.read_bytes()).hexdigest() == entry["bicycle_file_sha256"]


def test_source_note_lists_every_shipped_file():
    """SOURCE.md gives each rider file's sha256, and the licence it points to ships."""
    note = (riders.DATA / "SOURCE.md").read_text()
    for name in riders.names():
        path = riders.path(name)
        row = [line for line in note.splitlines()
               if f"`{path.name}`" in line and re.search(r"`[0-9a-f]{64}`", line)]
        assert row and hashlib.sha256(path.read_bytes()).hexdigest() in row[0], path.name
    licence = re.search(r"`(\.\./bicycles/LICENSE[^`]*)`", note).group(1)
    assert (riders.DATA / licence).resolve().is_file()


def test_rider_files_are_package_data():
    """pyproject's package-data globs cover every file in bikegen/data/riders."""
    tomllib = pytest.importorskip("tomllib")
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["bikegen.data.riders"]
    for path in riders.DATA.iterdir():
        rel = path.name
        assert any(fnmatch.fnmatch(rel, g) for g in globs), rel


def test_load_values_and_uncertainties():
    """The loader reads the file's numbers unchanged (those of BicycleParameters' parser in
    the reference) and its uncertainties."""
    vals, unc = riders.load("jason-browser", uncertainties=True)
    assert vals == {"mB": 72.0, "xB": 0.2909, "zB": -1.1091, "IBxx": 7.9985, "IByy": 8.0689,
                    "IBzz": 2.3624, "IBxz": -1.9272}
    assert unc["mB"] == 2.0 and all(unc[k] == 0.0 for k in unc if k != "mB")
    assert riders.load("jason", bicycle="rigid") == riders.load(riders.path("jason-rigid"))
    assert riders.load("JASON-Rigid") == riders.load("jason-rigid")


def test_loaded_riders_match_bicycleparameters_reading(reference):
    for entry in reference.values():
        got = riders.load(_name(entry))
        assert got == {k: entry["rider_parameters"][k] for k in riders.PARAMETERS}


# --- against BicycleParameters -----------------------------------------------------------------

def test_combination_equals_bicycleparameters(reference):
    """bicycle_with_rider(bicycle, rider) equals BicycleParameters' Bicycle.add_rider for each
    shipped rider on its bicycle, all 26 parameters to 1e-14 relative (observed: 6.5e-16; its
    combination also carries yB = 2.8e-8 m of JasonRigid, which enters as m yB^2 ~ 1e-13)."""
    for entry in reference.values():
        got = _quiet(riders.bicycle_with_rider, entry["bicycle"].lower(), entry["rider"].lower())
        want = entry["combined_parameters"]
        for k in whipple.PARAMETERS:
            assert got[k] == pytest.approx(want[k], rel=1e-14, abs=0), (entry["rider_file"], k)


def test_combined_uncertainties_equal_bicycleparameters(reference):
    """bicycle_with_rider(..., uncertainties=True) carries the files' value+/-u through the
    combination as BicycleParameters' add_rider does with the uncertainties package (first
    order, correlations included): the inputs' standard deviations as it reads them, and
    those of all 26 combined parameters to 1e-12 relative (observed: 1.1e-15), zero where
    its are; the values equal the plain combination."""
    for entry in reference.values():
        bike, name = entry["bicycle"].lower(), _name(entry)
        values, sigma = _quiet(riders.bicycle_with_rider, bike, name, uncertainties=True)
        assert values == _quiet(riders.bicycle_with_rider, bike, name)
        _, bike_sigma = bicycles.load(bike, uncertainties=True)
        _, rider_sigma = riders.load(name, uncertainties=True)
        for k in whipple.PARAMETERS:
            if k in entry["bicycle_std_devs"]:
                assert bike_sigma[k] == entry["bicycle_std_devs"][k], k
        assert rider_sigma == {k: entry["rider_std_devs"][k] for k in riders.PARAMETERS}
        want = entry["combined_std_devs"]
        assert set(sigma) == set(whipple.PARAMETERS)
        for k in whipple.PARAMETERS:
            assert sigma[k] == pytest.approx(want[k], rel=1e-12, abs=0), (entry["rider_file"], k)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_combined_uncertainties_by_hand(seed):
    """First-order propagation written out for random bodies: the total mass's standard deviation is
    hypot(sigma_m1, sigma_m2) and, with only the masses uncertain, the mass centre's is |x1 - x2|
    hypot(m2 sigma_m1, m1 sigma_m2) / m^2 (d x / d m1 = (x1 - x) / m), to 1e-13 relative (of |x1| +
    |x2| for the mass centre); an inertia component uncertain alone passes unchanged; no uncertainty
    gives none; the order of the bodies does not matter."""
    rng = random.Random(seed)
    a, b = _body(random_bicycle(rng)), _random_rider(rng)
    zero = {k: 0.0 for k in riders.PARAMETERS}
    sa, sb = dict(zero, mB=rng.uniform(0.01, 3.0)), dict(zero, mB=rng.uniform(0.01, 3.0))
    got = riders.combine_uncertainties(a, sa, b, sb)
    m = a["mB"] + b["mB"]
    assert got["mB"] == pytest.approx(np.hypot(sa["mB"], sb["mB"]), rel=1e-13)
    for c in ("xB", "zB"):
        scale = np.hypot(b["mB"] * sa["mB"], a["mB"] * sb["mB"]) / m**2
        want = abs(a[c] - b[c]) * scale          # x1 - x2 rounds to 1e-16 of |x1| + |x2|
        assert got[c] == pytest.approx(want, rel=0, abs=1e-13 * (abs(a[c]) + abs(b[c])) * scale)
    swapped = riders.combine_uncertainties(b, sb, a, sa)
    assert all(swapped[k] == pytest.approx(got[k], rel=1e-13, abs=1e-300) for k in got)
    for k in ("IBxx", "IByy", "IBzz", "IBxz"):
        alone = riders.combine_uncertainties(a, dict(zero, **{k: 0.25}), b, zero)
        assert alone[k] == pytest.approx(0.25, rel=1e-15)
        assert all(alone[j] == 0.0 for j in alone if j != k)
    assert all(v == 0.0 for v in riders.combine_uncertainties(a, zero, b, zero).values())


def test_with_rider_uncertainties_broadcast_and_bad_input():
    """Arrays of designs and riders broadcast in the uncertainties as in the values (each element
    the scalar call's, 1e-15 relative); missing or negative standard deviations are one-line
    errors naming the parameter."""
    p, u = bicycles.load("browser", uncertainties=True)
    r, ur = riders.load("jason-browser", uncertainties=True)
    heavy = dict(r, mB=np.array([[60.0], [90.0]]))
    values, sigma = _quiet(whipple.with_rider, p, heavy, uncertainties=(u, ur))
    assert sigma["xB"].shape == (2, 1) and np.ndim(sigma["c"]) == 0
    for k, mb in enumerate((60.0, 90.0)):
        _, one = _quiet(whipple.with_rider, p, dict(r, mB=mb), uncertainties=(u, ur))
        for n in riders.PARAMETERS:
            assert np.ravel(sigma[n])[k] == pytest.approx(one[n], rel=1e-15, abs=0), n
    with pytest.raises(ValueError, match="rider uncertainties: missing parameter.*IBxz"):
        _quiet(whipple.with_rider, p, r, uncertainties=(u, {k: ur[k] for k in ur if k != "IBxz"}))
    with pytest.raises(ValueError, match="bicycle uncertainties: parameter 'c' must be"):
        _quiet(whipple.with_rider, p, r, uncertainties=(dict(u, c=-1.0), ur))
    with pytest.raises(TypeError, match="uncertainties must be"):
        _quiet(whipple.with_rider, p, r, uncertainties=u)


def test_combined_eigenvalues_equal_bicycleparameters(reference):
    """Eigenvalues of the combined bicycles at 0..10 m/s equal BicycleParameters' Bicycle.eig
    as sets, to 1e-9 relative to the spectrum's size (observed 4e-15)."""
    for entry in reference.values():
        p = _quiet(riders.bicycle_with_rider, entry["bicycle"].lower(), entry["rider"].lower())
        speeds = np.array(entry["speeds"])
        got = whipple.eigenvalues(p, speeds)
        want = np.array(entry["eigenvalues_real"]) + 1j * np.array(entry["eigenvalues_imag"])
        for k, v in enumerate(speeds):
            d = np.abs(got[k][:, None] - want[k][None, :])
            assert d.min(axis=1).max() < 1e-9 * np.abs(want[k]).max(), (entry["rider_file"], v)
            assert sorted(d.argmin(axis=1)) == [0, 1, 2, 3]


def test_combined_weave_and_capsize_equal_bicycleparameters(reference):
    """The closed-form stable range of each combined bicycle (whipple.boundaries) is the one
    where BicycleParameters' eigenvalues all have negative real parts, found by bisection of
    its largest real part: same intervals, ends to 1e-10 m/s (observed 2.0e-13); it starts at
    the weave speed (a complex pair crossing at the reference's frequency, 1e-9 relative,
    observed 1.8e-14) and ends at the capsize speed (a real eigenvalue)."""
    for entry in reference.values():
        p = _quiet(riders.bicycle_with_rider, entry["bicycle"].lower(), entry["rider"].lower())
        b = whipple.boundaries(p)
        want = entry["stable_intervals"]
        assert len(b["stable"]) == len(want) == 1
        (lo, hi), (start, end) = b["stable"][0], want[0]
        assert lo == pytest.approx(start["speed"], abs=1e-10)
        assert hi == pytest.approx(end["speed"], abs=1e-10)
        assert start["kind"] == "oscillatory" and end["kind"] == "real"
        assert lo == np.nanmin(b["weave"]) and hi == b["capsize"][0]
        s = whipple.eigenvalues(p, lo)
        crossing = s[np.argmin(np.abs(s.real))]
        assert abs(crossing.imag) == pytest.approx(start["frequency"], rel=1e-9)


# --- by hand -------------------------------------------------------------------------------

# Body B of bikegen/data/bicycles/BrowserBenchmark.txt and the rider of
# bikegen/data/riders/JasonBrowserBenchmark.txt, as written in the files.
BROWSER_B = {"mB": "9.86", "xB": "0.275951285677", "zB": "-0.537842424305",
             "IBxx": "0.52962890621", "IByy": "1.3163960125", "IBzz": "0.756786895402",
             "IBxz": "-0.116285607878"}
JASON_BROWSER = {"mB": "72.0", "xB": "0.2909", "zB": "-1.1091", "IBxx": "7.9985",
                 "IByy": "8.0689", "IBzz": "2.3624", "IBxz": "-1.9272"}


def test_combination_by_hand():
    """Jason on the Browser in exact rational arithmetic, by another route than
    bikegen.riders: each body's inertia moved to the rear contact point O, summed there, and
    moved back to the combined mass centre G (I_G = I_O - m (|r_G|^2 E - r_G r_G^T)).

    By hand: m = 9.86 + 72.0 = 81.86 kg; m x = 9.86 * 0.275951285677 + 72.0 * 0.2909
    = 2.72087967677522 + 20.9448 = 23.66567967677522 kg m, x = 0.28909943... m; m z =
    -5.3031263036473 - 79.8552 = -85.1583263036473 kg m, z = -1.04029228... m."""
    bike = {k: Fraction(v) for k, v in BROWSER_B.items()}
    rider = {k: Fraction(v) for k, v in JASON_BROWSER.items()}
    m = bike["mB"] + rider["mB"]
    mx = bike["mB"] * bike["xB"] + rider["mB"] * rider["xB"]
    mz = bike["mB"] * bike["zB"] + rider["mB"] * rider["zB"]
    assert (m, mx, mz) == (Fraction("81.86"), Fraction("23.66567967677522"),
                           Fraction("-85.1583263036473"))
    x, z = mx / m, mz / m
    at_o = {"IBxx": 0, "IByy": 0, "IBzz": 0, "IBxz": 0}
    for body in (bike, rider):
        bm, bx, bz = body["mB"], body["xB"], body["zB"]
        at_o["IBxx"] += body["IBxx"] + bm * bz * bz
        at_o["IByy"] += body["IByy"] + bm * (bx * bx + bz * bz)
        at_o["IBzz"] += body["IBzz"] + bm * bx * bx
        at_o["IBxz"] += body["IBxz"] - bm * bx * bz
    want = {"mB": m, "xB": x, "zB": z,
            "IBxx": at_o["IBxx"] - m * z * z,
            "IByy": at_o["IByy"] - m * (x * x + z * z),
            "IBzz": at_o["IBzz"] - m * x * x,
            "IBxz": at_o["IBxz"] + m * x * z}
    p = dict(_quiet(bicycles.load, "browser"))
    p.update({k: float(v) for k, v in BROWSER_B.items()})
    got = _quiet(whipple.with_rider, p, {k: float(v) for k, v in JASON_BROWSER.items()})
    for k, v in want.items():
        assert got[k] == pytest.approx(float(v), rel=1e-14, abs=0), k
    assert got["xB"] == pytest.approx(0.28909943, abs=5e-9)
    assert got["zB"] == pytest.approx(-1.04029228, abs=5e-9)
    assert got["IBxz"] < 0      # the tensor component: both bodies lean the same way


# --- invariants over random bodies ---------------------------------------------------------

def _random_rider(rng):
    m = rng.uniform(20.0, 130.0)
    ixx, iyy, izz, ixz = _inertia(rng, 0.5, 15.0)
    return {"mB": m, "xB": rng.uniform(-0.2, 0.8), "zB": -rng.uniform(0.6, 1.6),
            "IBxx": ixx, "IByy": iyy, "IBzz": izz, "IBxz": ixz}


def _tensor_about(body, point):
    """Inertia tensor (3 x 3) of a body in the x-z plane about ``point`` (x, y, z), by the
    vector form of the parallel-axis theorem."""
    ic = np.array([[body["IBxx"], 0.0, body["IBxz"]], [0.0, body["IByy"], 0.0],
                   [body["IBxz"], 0.0, body["IBzz"]]])
    d = np.array([body["xB"], 0.0, body["zB"]]) - np.asarray(point, dtype=float)
    return ic + body["mB"] * (d @ d * np.eye(3) - np.outer(d, d))


def _body(p):
    return {k: p[k] for k in riders.PARAMETERS}


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), px=st.floats(-2, 2), pz=st.floats(-2, 2))
def test_invariants(seed, px, pz):
    """For random bicycles and riders: total mass, mass moment (m x, m z), and the inertia
    about the rear contact point and about any point P equal to the sum of the bodies'
    (1e-12 of the largest component); the other 25 - 6 parameters untouched; the combined
    design is a valid bicycle with a positive semidefinite B."""
    rng = random.Random(seed)
    p, rider = random_bicycle(rng), _random_rider(rng)
    out = whipple.with_rider(p, rider)
    assert out["mB"] == pytest.approx(p["mB"] + rider["mB"], rel=1e-15)
    for c in ("xB", "zB"):
        assert out["mB"] * out[c] == pytest.approx(p["mB"] * p[c] + rider["mB"] * rider[c],
                                                   rel=1e-13, abs=1e-13)
    for point in ((0.0, 0.0, 0.0), (px, 0.0, pz), (out["xB"], 0.0, out["zB"])):
        total = _tensor_about(out, point)
        parts = _tensor_about(_body(p), point) + _tensor_about(rider, point)
        np.testing.assert_allclose(total, parts, rtol=0, atol=1e-12 * np.abs(parts).max())
    assert {k: out[k] for k in whipple.PARAMETERS if k not in riders.PARAMETERS} == \
        {k: p[k] for k in whipple.PARAMETERS if k not in riders.PARAMETERS}
    assert np.linalg.eigvalsh(_tensor_about(out, (out["xB"], 0, out["zB"]))).min() > 0
    whipple.parameters(out)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_order_of_bodies_does_not_matter(seed):
    """Merging is symmetric and associative: two riders in either order, or merged first,
    give the same bicycle (1e-12 relative)."""
    rng = random.Random(seed)
    p, r1, r2 = random_bicycle(rng), _random_rider(rng), _random_rider(rng)
    a = whipple.with_rider(whipple.with_rider(p, r1), r2)
    b = whipple.with_rider(whipple.with_rider(p, r2), r1)
    c = whipple.with_rider(p, riders.combine(r1, r2))
    for k in riders.PARAMETERS:
        assert a[k] == pytest.approx(b[k], rel=1e-12, abs=1e-12), k
        assert a[k] == pytest.approx(c[k], rel=1e-12, abs=1e-12), k
    ab, ba = riders.combine(_body(p), r1), riders.combine(r1, _body(p))
    assert all(ab[k] == pytest.approx(ba[k], rel=1e-15, abs=1e-15) for k in ab)


def test_broadcasting():
    """n bicycles (n, 1) by m riders (1, m) give (n, m) designs, each equal to the single
    combination (bit for bit); a validated parameters object works as a mapping does."""
    rng = random.Random(7)
    bikes = [random_bicycle(rng) for _ in range(4)]
    people = [_random_rider(rng) for _ in range(3)]
    p = {k: np.array([b[k] for b in bikes])[:, None] for k in bikes[0]}
    r = {k: np.array([q[k] for q in people])[None, :] for k in people[0]}
    out = whipple.with_rider(p, r)
    assert all(np.shape(out[k]) == (4, 3) for k in riders.PARAMETERS)
    for i, bike in enumerate(bikes):
        for j, person in enumerate(people):
            one = whipple.with_rider(bike, person)
            assert all(out[k][i, j] == one[k] for k in riders.PARAMETERS)
            assert all(np.shape(out[k]) in ((4, 1), (4, 3)) and
                       np.broadcast_to(out[k], (4, 3))[i, j] == one[k]
                       for k in whipple.PARAMETERS)
    assert whipple.with_rider(whipple.parameters(bikes[0]), people[0]) == \
        whipple.with_rider(bikes[0], people[0])
    assert isinstance(whipple.with_rider(bikes[0], people[0])["mB"], float)


def test_combined_designs_sweep():
    """The result feeds the kernels directly: a sweep of rider masses on the Browser."""
    p = _quiet(bicycles.load, "browser")
    rider = dict(riders.load("jason-browser"), mB=np.linspace(50.0, 100.0, 6))
    out = _quiet(whipple.with_rider, p, rider)
    b = whipple.boundaries(out)
    single = _quiet(whipple.with_rider, p, dict(rider, mB=100.0))
    assert b["capsize"].shape == (6, 1)
    assert b["capsize"][-1, 0] == pytest.approx(whipple.boundaries(single)["capsize"][0],
                                                rel=1e-14)


# --- bad input ------------------------------------------------------------------------------

def _write(tmp_path, text):
    f = tmp_path / "RiderBenchmark.txt"
    f.write_text(text)
    return f


GOOD = "mB = 72.0\nxB = 0.29\nzB = -1.1\nIBxx = 8.0\nIByy = 8.1\nIBzz = 2.4\nIBxz = -1.9\n"


def test_file_errors_name_file_line_and_parameter(tmp_path):
    cases = [
        (GOOD.replace("mB = 72.0", "mB = heavy"), r":1: mB: not a number"),
        (GOOD.replace("zB = -1.1", "zB -1.1"), r":3: cannot parse 'zB -1.1'"),
        (GOOD.replace("IBxz = -1.9\n", ""), r": missing rider parameter\(s\): IBxz$"),
        (GOOD.replace("mB = 72.0", "mB = -72.0"), r":1: rider: parameter 'mB': must be positive"),
        (GOOD.replace("IBzz = 2.4", "IBzz = -2.4"),
         r": rider inertia \(IBxx, IByy, IBzz, IBxz\) has a negative principal moment: .*"
         r" \(lines 4, 5, 6, 7\)$"),
        (GOOD + "yB = 0.1\n", r":8: yB = 0.1 m: the rider's mass centre must lie in the "
                              r"bicycle's plane of symmetry"),
        (GOOD + "xB = 0.3\n", r":8: xB is given twice"),
        (GOOD.replace("xB = 0.29", "xB = inf"), r":2: xB: value must be finite"),
    ]
    for text, message in cases:
        f = _write(tmp_path, text)
        with pytest.raises(ValueError, match=re.escape(str(f)) + message):
            riders.load(f)
        # text in memory (an upload): the same message, naming the source given
        with pytest.raises(ValueError, match=re.escape("Mine.txt") + message):
            riders.parse(text, "Mine.txt")


def test_file_extras_and_small_lateral_offset_are_accepted(tmp_path):
    f = _write(tmp_path, "# a rider\n\n" + GOOD + "yB = 2.8e-8\nmood = 1.0\n")
    assert riders.load(f) == riders.load(_write(tmp_path, GOOD))


def test_parsed_text_equals_the_loaded_file():
    for name in riders.names():
        text = riders.path(name).read_text()
        assert riders.parse(text, name, uncertainties=True) == \
            riders.load(name, uncertainties=True)


def test_names_errors():
    with pytest.raises(ValueError, match=r"unknown rider 'nobody'; known: jason-balanceassistv1, "
                                         r"jason-browser, jason-rigid \(or give a file\)"):
        riders.load("nobody")
    with pytest.raises(ValueError, match=r"rider file 'no/such/RiderBenchmark.txt' not found"):
        riders.load("no/such/RiderBenchmark.txt")
    with pytest.raises(ValueError, match=r"rider 'jason' was measured on several bicycles"):
        riders.load("jason")
    with pytest.raises(ValueError, match=r"rider 'jason' has no file for bicycle 'fisher'"):
        riders.bicycle_with_rider("fisher", "jason")


def test_bicycle_that_includes_a_rider_is_refused():
    """The benchmark's body B already includes a rider: by name or by its file, refused;
    with_rider on plain numbers cannot tell and adds a second one (documented)."""
    for bike in ("benchmark", "Benchmark", bicycles.DATA / "BenchmarkBenchmark.txt"):
        with pytest.raises(ValueError, match="already includes a rider in its rear frame B"):
            riders.bicycle_with_rider(bike, "jason-browser")
    twice = whipple.with_rider(whipple.benchmark_parameters(), riders.load("jason-browser"))
    assert twice["mB"] == 85.0 + 72.0


def test_any_bicycle_with_a_named_rider():
    """A rider named with its bicycle rides any bicycle, given by name or file."""
    a = _quiet(riders.bicycle_with_rider, "fisher", "jason-browser")
    b = _quiet(riders.bicycle_with_rider, bicycles.path("fisher"), riders.path("jason-browser"))
    assert a == b and a["mB"] == pytest.approx(bicycles.load("fisher")["mB"] + 72.0, rel=1e-15)


def test_mapping_errors_name_the_rider_parameter():
    p = whipple.benchmark_parameters()
    rider = riders.load("jason-rigid")
    for bad, exc, message in [
        (dict(rider, mB=0.0), ValueError, r"rider: parameter 'mB': must be positive"),
        ({k: v for k, v in rider.items() if k != "IBxz"}, ValueError,
         r"rider: missing parameter\(s\): IBxz"),
        (dict(rider, xB="far"), TypeError, r"rider: parameter 'xB': expected a number"),
        (dict(rider, IByy=np.nan), ValueError, r"rider: parameter 'IByy': value is nan"),
        (dict(rider, yB=0.01), ValueError, r"rider: parameter 'yB': the mass centre must lie"),
        (dict(rider, w=1.0), ValueError, r"rider: unknown parameter name\(s\): 'w'"),
        (dict(rider, IByy=30.0), ValueError,
         r"^rider inertia \(IBxx, IByy, IBzz, IBxz\) breaks the triangle"),
        (dict(rider, IBxz=50.0), ValueError,
         r"^rider inertia \(IBxx, IByy, IBzz, IBxz\) has a negative principal moment"),
    ]:
        with pytest.raises(exc, match=message):
            whipple.with_rider(p, bad)
    with pytest.raises(ValueError, match=r"parameter 'w': must be positive"):
        whipple.with_rider(dict(p, w=-1.0), rider)
    assert whipple.with_rider(p, dict(rider, yB=0.0)) == whipple.with_rider(p, rider)
