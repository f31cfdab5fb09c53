"""The explorer's rider (bikegen explore, a real server on 127.0.0.1 and a real HTTP client): a
shipped or uploaded rider fixed to the rear frame of the bicycle shown. Every figure of the
bicycle with its rider equals the Python API's for ``riders.bicycle_with_rider`` /
``whipple.with_rider`` bit for bit (floats travel as their IEEE bytes: tolerance zero), the map
over the bicycle's own parameters with the rider in every design; an uploaded rider file is
read as ``bikegen.riders`` reads it, with its messages (file and line); a rider on a bicycle
that already has one is refused with the riders module's message."""

import json
import warnings

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")
pytest.importorskip("plotly")

from bikegen import bicycles, riders, whipple  # noqa: E402
from bikegen import whipple_nonlinear as wn  # noqa: E402
from test_explore import decode, fetch, post, server  # noqa: E402,F401  (the fixture)

pytestmark = pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")


def _quiet(f, *args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return f(*args)


def _rider(server, name, bike=""):
    status, _, body = fetch(server, "GET", f"/api/rider?name={name}&bike={bike}")
    return status, json.loads(body)


def test_the_catalogue_offers_the_shipped_riders_for_the_whipple_model_only(server):
    models = {m["name"]: m for m in json.loads(fetch(server, "GET", "/api/models")[2])["models"]}
    assert models["whipple"]["riders"] == riders.names()
    assert models["whipple_rider_lean"]["riders"] == []       # its rider is part of the model
    for name in riders.names():
        status, d = _rider(server, name, "browser")
        assert status == 200
        assert d["parameters"] == riders.load(name) and d["bicycle"] == riders.bicycle_of(name)


@pytest.mark.parametrize("bike, rider", [("browser", "jason-browser"), ("rigid", "jason-rigid"),
                                         ("fisher", "jason-browser")])
def test_figures_of_a_bicycle_with_its_rider_equal_the_python_api(server, bike, rider):
    p = json.loads(fetch(server, "GET", f"/api/bike?name={bike}")[2])["parameters"]
    r = _rider(server, rider, bike)[1]["parameters"]
    want = _quiet(riders.bicycle_with_rider, bike, rider)
    assert want == _quiet(whipple.with_rider, bicycles.load(bike), riders.load(rider))
    body = {"parameters": p, "rider": r, "bike": bike}
    status, d = post(server, "/api/eig", dict(body, speeds=[0.0, 10.0, 1000]))
    assert status == 200
    eig = whipple.modes(want, np.linspace(0.0, 10.0, 1000))[0]
    assert np.array_equal(decode(d["re"]) + 1j * decode(d["im"]), eig)            # bit for bit
    b = whipple.boundaries(want)
    assert d["boundaries"]["weave"] == [x for x in b["weave"] if np.isfinite(x)]
    assert d["boundaries"]["capsize"] == [x for x in b["capsize"] if np.isfinite(x)]
    alone = post(server, "/api/eig", {"parameters": p, "speeds": [0.0, 10.0, 2]})[1]
    assert alone["boundaries"] != d["boundaries"]                 # the rider changes them
    status, d = post(server, "/api/sensitivity", dict(body, by="max"))
    assert status == 200
    for got, row in zip(d["rows"], whipple.sensitivity_table(want, by="max")):
        assert got == [row[0]] + [x if np.isfinite(x) else None for x in row[1:]]
    status, d = post(server, "/api/release", dict(body, speed=6.0, duration=2.0))
    assert status == 200
    q = wn.parameters(want)
    traj = wn.simulate(q, wn.configuration(q), [0.5, -6.0 / want["rR"], 0.0],
                       np.linspace(0.0, 2.0, 201))
    assert np.array_equal(decode(d["roll"]), traj.q[:, 3])
    assert np.array_equal(decode(d["steer"]), traj.q[:, 6])


def test_the_map_varies_the_bicycle_with_the_rider_in_every_design(server):
    p, r = bicycles.load("browser"), riders.load("jason-browser")
    for x, xs in (("c", [0.0, 0.15, 30]), ("mB", [-2.0, 20.0, 23])):   # mB: the bicycle's own
        req = {"parameters": p, "rider": r, "x": x, "y": "lam", "xs": xs, "ys": [0.1, 0.5, 20],
               "vmax": 10.0}
        status, d = post(server, "/api/map", req)
        assert status == 200 and d["rider"] and d["mark"] == [p[x], p["lam"]]
        width = decode(d["width"])
        X, Y = np.meshgrid(decode(d["xs"]), decode(d["ys"]))
        ok = X.ravel() > 0 if x == "mB" else np.ones(X.size, bool)       # mB must be positive
        assert d["refused"] == int((~ok).sum())
        q = _quiet(whipple.with_rider, dict(p, **{x: X.ravel()[ok], "lam": Y.ravel()[ok]}), r)
        want = whipple.stable_width(whipple.coefficients(q), 10.0)
        assert np.array_equal(width.ravel()[ok], want) and np.isnan(width.ravel()[~ok]).all()
        # a design of the map, through the eigenvalue request: the rider on that bicycle
        i, j = 7, 11
        one = _quiet(whipple.with_rider, dict(p, **{x: X[i, j], "lam": Y[i, j]}), r)
        assert width[i, j] == whipple.stable_width(whipple.coefficients(one), 10.0)


def test_side_view_and_parameter_file_of_the_combination(server, tmp_path):
    p, r = bicycles.load("browser"), riders.load("jason-browser")
    want = _quiet(riders.bicycle_with_rider, "browser", "jason-browser")
    status, d = post(server, "/api/geometry", {"parameters": p, "rider": r})
    assert status == 200
    assert d["rider"] == {"x": r["xB"], "h": -r["zB"], "mass": r["mB"]}
    masses = sum(p[k] for k in ("mR", "mF", "mB", "mH")) + r["mB"]
    assert abs(d["total"]["mass"] - masses) < 1e-12
    b = next(c for c in d["mass_centres"] if c["mass"] == want["mB"])
    assert (b["x"], b["h"]) == (want["xB"], -want["zB"])
    # the whole mass centre is the mass-weighted mean of the bicycle's bodies and the rider
    x = (sum(p[m] * p[k] for m, k in (("mB", "xB"), ("mH", "xH"))) + p["mF"] * p["w"]
         + r["mB"] * r["xB"]) / masses
    assert abs(d["total"]["x"] - x) < 1e-12
    status, headers, text = fetch(server, "POST", "/api/file", {
        "parameters": p, "rider": r, "bike": "browser", "name": "browser-with-jason-browser"})
    assert status == 200
    assert 'filename="BrowserWithJasonBrowserBenchmark.txt"' in headers["content-disposition"]
    path = tmp_path / "Combined.txt"
    path.write_bytes(text)
    assert _quiet(whipple.load_parameters, path) == want                   # exactly


def test_a_rider_on_a_bicycle_that_has_one_is_refused_with_the_riders_message(server):
    with pytest.raises(ValueError) as exc:
        riders.bicycle_with_rider("benchmark", "jason-browser")
    status, d = _rider(server, "jason-browser", "benchmark")
    assert status == 422 and d["error"] == str(exc.value) and d["field"] == "rider"
    r = riders.load("jason-browser")
    for kind in ("eig", "map", "sensitivity", "geometry", "release"):
        status, d = post(server, f"/api/{kind}", {"parameters": whipple.benchmark_parameters(),
                                                  "rider": r, "bike": "benchmark"})
        assert status == 422 and d["error"] == str(exc.value) and d["field"] == "rider", kind
        assert d["names"] == []                            # no bicycle parameter is at fault


def test_an_uploaded_rider_file_is_read_as_bikegen_riders_reads_it(server, tmp_path):
    src = riders.path("jason-rigid")
    status, _, body = fetch(server, "POST", "/api/rider-upload?filename=JasonRigidBenchmark.txt",
                            src.read_bytes(), {"Content-Type": "text/plain"})
    assert status == 200
    d = json.loads(body)
    assert d["parameters"] == riders.load(src) and d["name"] == "JasonRigidBenchmark.txt"
    p = bicycles.load("rigid")
    want = whipple.modes(riders.bicycle_with_rider("rigid", src), np.linspace(0, 10, 50))[0]
    got = post(server, "/api/eig", {"parameters": p, "rider": d["parameters"],
                                    "speeds": [0, 10, 50]})[1]
    assert np.array_equal(decode(got["re"]) + 1j * decode(got["im"]), want)
    text = src.read_text()
    for bad in (text.replace("IBzz = ", "IBzz = -", 1), text.replace("mB = ", "mB = lots", 1),
                text + "yB = 0.5\n", "\n".join(text.splitlines()[1:])):
        path = tmp_path / "Mine.txt"
        path.write_text(bad)
        with pytest.raises(ValueError) as exc:
            riders.load(path)
        assert ":" in str(exc.value)
        status, _, body = fetch(server, "POST", "/api/rider-upload?filename=Mine.txt",
                                bad.encode(), {"Content-Type": "text/plain"})
        d = json.loads(body)
        assert status == 422 and d["field"] == "rider"
        assert d["error"] == str(exc.value).replace(str(path), "Mine.txt")   # file and line
    status, _, _ = fetch(server, "POST", "/api/rider-upload", b"mB = 1\n" * 10000)
    assert status == 413


@pytest.mark.parametrize("rider, status, message", [
    (dict(riders.load("jason-browser"), mB=-72.0), 422, None),
    ({"mB": 72.0}, 422, None),
    ([1, 2], 400, "rider: expected an object"),
    (dict(riders.load("jason-browser"), mB=[1.0]), 400, "rider parameter 'mB': expected one"),
])
def test_invalid_riders_get_the_riders_message(server, rider, status, message):
    got, d = post(server, "/api/eig", {"parameters": bicycles.load("browser"), "rider": rider})
    assert got == status
    if message is None:
        with pytest.raises(ValueError) as exc:
            riders.rider_parameters(rider)
        assert d["error"] == str(exc.value) and d["field"] == "rider"
    else:
        assert d["error"].startswith(message)


def test_unknown_riders_and_models_without_a_rider(server):
    status, d = _rider(server, "nobody")
    assert status == 400 and d["error"].startswith("unknown rider 'nobody'; known: "
                                                   + ", ".join(riders.names()))
    status, d = _rider(server, "../../bikegen/data/riders/JasonRigidBenchmark.txt")
    assert status == 400                                   # names only, never a path
    lean = json.loads(fetch(server, "GET", "/api/bike?model=whipple_rider_lean&name="
                            "browser-jason")[2])["parameters"]
    status, d = post(server, "/api/eig", {"model": "whipple_rider_lean", "parameters": lean,
                                          "rider": riders.load("jason-browser")})
    assert status == 400 and "does not take a rider" in d["error"]
