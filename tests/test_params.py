"""Bad input gets a clear error naming the parameter and the problem; files load."""

import math
import pathlib
import warnings

import numpy as np
import pytest

from bikegen import whipple

DATA = pathlib.Path(__file__).resolve().parents[1] / "bikegen" / "data" / "bicycles"


def bench(**changes):
    p = whipple.benchmark_parameters()
    p.update(changes)
    return p


@pytest.mark.parametrize("changes,kind,words", [
    ({"mB": float("nan")}, ValueError, ["'mB'", "finite"]),
    ({"w": float("inf")}, ValueError, ["'w'", "finite"]),
    ({"mR": -2.0}, ValueError, ["'mR'", "negative"]),
    ({"mB": 0.0}, ValueError, ["'mB'", "positive"]),
    ({"rF": 0.0}, ValueError, ["'rF'", "positive"]),
    ({"w": 0.0}, ValueError, ["'w'", "positive"]),
    ({"IRyy": -0.1}, ValueError, ["'IRyy'", "negative"]),
    ({"IBxz": 20.0}, ValueError, ["rear frame", "negative principal moment"]),
    ({"IHyy": 5.0}, ValueError, ["front frame", "triangle"]),
    ({"lam": 2.0}, ValueError, ["'lam'"]),
    ({"c": 1j}, TypeError, ["'c'", "complex"]),
    ({"c": "0.08"}, TypeError, ["'c'", "string"]),
    ({"c": [0.1, [0.2]]}, TypeError, ["'c'"]),
    ({"mB": np.array([85.0, np.nan])}, ValueError, ["'mB'", "index (1,)"]),
])
def test_bad_parameters_are_refused(changes, kind, words):
    with pytest.raises(kind) as err:
        whipple.eigenvalues(bench(**changes), 3.0)
    for w in words:
        assert w in str(err.value)


def test_unknown_and_missing_names():
    p = bench()
    p["xb"] = p.pop("xB")
    with pytest.raises(ValueError, match=r"unknown parameter name\(s\): 'xb' \(did you mean 'xB'\?\)"):
        whipple.canonical(p)
    p = bench()
    del p["IFyy"]
    with pytest.raises(ValueError, match=r"missing parameter\(s\): IFyy"):
        whipple.canonical(p)
    with pytest.raises(TypeError, match="mapping"):
        whipple.canonical([1.0] * 26)


def test_bad_speeds_and_shapes():
    with pytest.raises(ValueError, match="'v'.*finite"):
        whipple.eigenvalues(bench(), [1.0, float("nan")])
    with pytest.raises(TypeError, match="'v'.*complex"):
        whipple.is_stable(bench(), 1 + 2j)
    with pytest.raises(ValueError, match="do not broadcast"):
        whipple.eigenvalues(bench(mB=np.ones(3) * 85), np.ones(4))
    with pytest.raises(ValueError, match="do not broadcast"):
        whipple.canonical(bench(mB=np.ones(3) * 85, mH=np.ones(2) * 4))


def test_slight_triangle_violation_warns():
    """Measured inertias slightly outside the triangle inequality warn instead of failing."""
    p = bench(IByy=12.1)           # principal moments 10, 2, 12.1: over by 0.1 / 12.1
    with pytest.warns(UserWarning, match="triangle inequality"):
        whipple.canonical(p)


def test_a_good_call_after_rejected_ones_works():
    with pytest.raises(ValueError):
        whipple.eigenvalues(bench(mB=float("nan")), 1.0)
    a = whipple.eigenvalues(bench(), 5.0)
    assert np.isfinite(a).all()


def test_validated_parameters_are_reusable():
    P = whipple.parameters(bench())
    assert whipple.eigenvalues(P, 5.0).shape == (4,)
    np.testing.assert_array_equal(whipple.eigenvalues(P, 5.0), whipple.eigenvalues(bench(), 5.0))


def test_load_parameters_benchmark_file():
    p = whipple.load_parameters(DATA / "BenchmarkBenchmark.txt")
    assert set(p) == set(whipple.PARAMETERS)
    assert p["lam"] == pytest.approx(math.pi / 10, rel=1e-15)
    ref = whipple.benchmark_parameters()
    assert all(p[k] == pytest.approx(ref[k], rel=1e-15) for k in ref)
    vals, unc = whipple.load_parameters(DATA / "BrowserBenchmark.txt", uncertainties=True)
    assert unc["mB"] == pytest.approx(0.02) and vals["mB"] == pytest.approx(9.86)


def test_load_parameters_errors(tmp_path):
    f = tmp_path / "bad.txt"
    f.write_text("w = 1.02\nc = 0.08\nthis is not a line\n")
    with pytest.raises(ValueError, match=r"bad.txt:3: cannot parse"):
        whipple.load_parameters(f)
    f.write_text("w = 1.02\nc = abc\n")
    with pytest.raises(ValueError, match=r"bad.txt:2: c: not a number"):
        whipple.load_parameters(f)
    f.write_text("w = 1.02\nc = 0.08\n")
    with pytest.raises(ValueError, match=r"missing parameter\(s\): lam, g"):
        whipple.load_parameters(f)


def test_every_shipped_bicycle_loads_and_validates():
    files = sorted(DATA.glob("*Benchmark.txt"))
    assert len(files) >= 10
    for path in files:
        p = whipple.load_parameters(path)
        if p["rR"] == 0 or p["rF"] == 0:          # the two-mass skate: no wheels at all
            with pytest.raises(ValueError, match="positive"):
                whipple.parameters(p)
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")         # measured inertias may warn
            P = whipple.parameters(p)
        assert np.isfinite(whipple.eigenvalues(P, np.linspace(0, 10, 11))).all()


def test_parameter_text_reads_as_the_file_reads(tmp_path):
    """params.parse_parameters on text in memory gives what load_parameters gives on the same
    file, values, uncertainties and errors (the source's name in place of the path)."""
    from bikegen import bicycles, params, whipple
    src = bicycles.path("browser")
    text = src.read_text()
    assert params.parse_parameters(text, whipple.PARAMETERS, "upload") == \
        whipple.load_parameters(src)
    assert params.parse_parameters(text, whipple.PARAMETERS, "upload", uncertainties=True) == \
        whipple.load_parameters(src, uncertainties=True)
    bad = tmp_path / "Bad.txt"
    bad.write_text(text.replace("mB = ", "mB = lots", 1))
    with pytest.raises(ValueError) as from_file:
        whipple.load_parameters(bad)
    with pytest.raises(ValueError) as from_text:
        params.parse_parameters(bad.read_text(), whipple.PARAMETERS, "Bad.txt")
    assert str(from_text.value) == str(from_file.value).replace(str(bad), "Bad.txt")
    assert str(from_text.value).startswith("Bad.txt:16: mB: not a number")   # line 16 is mB


def test_formatted_parameters_read_back_exactly(tmp_path):
    """format_parameters writes every float exactly, in BicycleParameters' order (sorted by
    name, as its files are)."""
    from bikegen import bicycles, params, whipple
    import bikegen
    p = whipple.load_parameters(bicycles.path("browser"))
    p["c"], p["IBxz"] = 0.1 + 0.2, -1e-300
    text = params.format_parameters(p, whipple.PARAMETERS)
    path = tmp_path / "MineBenchmark.txt"
    path.write_text(text)
    assert whipple.load_parameters(path) == p
    names = [line.split(" = ")[0] for line in text.splitlines()]
    assert names == sorted(whipple.PARAMETERS)
    assert [ln.split(" = ")[0] for ln in bicycles.path("browser").read_text().splitlines()] \
        == names
    assert bikegen.model("whipple").format_parameters(p) == text
