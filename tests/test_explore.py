"""The design explorer (bikegen explore) against a real server on 127.0.0.1, through a real HTTP
client (http.client): its numbers equal the public Python API's bit for bit (floats travel as
their IEEE bytes, so the tolerance is zero) and the published benchmark's, invalid parameters
give the API's own message with a 422, malformed and oversized requests a 4xx, the page and
every asset load from the app alone, and the command binds to localhost and stops cleanly."""

import base64
import html.parser
import http.client
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import threading
import warnings

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")
pytest.importorskip("plotly")

import bikegen  # noqa: E402
from bikegen import bicycles, whipple, whipple_nonlinear as wn  # noqa: E402
from bikegen import explore  # noqa: E402
from bikegen.explore import api  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
# the Browser's measured rear frame inertia breaks the triangle inequality within tolerance
pytestmark = pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")
#: Meijaard et al. (2007), Sec. 5 / Table 2: the benchmark's weave and capsize speeds (m/s).
WEAVE, CAPSIZE = 4.29238253634, 6.02426201538


@pytest.fixture(scope="module")
def server():
    """(host, port) of the explorer served by uvicorn in a thread of this process."""
    import uvicorn
    from bikegen.explore.app import create_app
    sock = explore.bind("127.0.0.1", 0)
    srv = uvicorn.Server(uvicorn.Config(create_app(), log_level="warning"))
    thread = threading.Thread(target=srv.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not srv.started:
        thread.join(0.02)
        assert thread.is_alive()
    yield sock.getsockname()[:2]
    srv.should_exit = True
    thread.join(10)
    sock.close()


def fetch(server, method, path, body=None, headers=None):
    """(status, headers, body bytes) of one request on a fresh connection."""
    conn = http.client.HTTPConnection(*server, timeout=30)
    if isinstance(body, (dict, list)):
        body = json.dumps(body)
    conn.request(method, path, body=body, headers=headers or {})
    res = conn.getresponse()
    data = res.read()
    conn.close()
    return res.status, dict(res.getheaders()), data


def post(server, path, body):
    status, _, data = fetch(server, "POST", path, body, {"Content-Type": "application/json"})
    return status, json.loads(data)


def decode(obj):
    return np.frombuffer(base64.b64decode(obj["bdata"]), dtype="<f8").reshape(
        tuple(int(n) for n in obj["shape"].split(",")))


# -- the page ------------------------------------------------------------------------------
class _Assets(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.urls = []

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if key in ("src", "href") and value:
                self.urls.append(value)


def test_the_page_and_every_asset_load_from_the_app_alone(server):
    status, headers, page = fetch(server, "GET", "/")
    assert status == 200 and headers["content-type"].startswith("text/html")
    parser = _Assets()
    parser.feed(page.decode())
    assert len(parser.urls) == 3, parser.urls             # Plotly.js, the script, the style
    for url in parser.urls:
        assert url.startswith("/") and not url.startswith("//"), url
        status, headers, body = fetch(server, "GET", url)
        assert status == 200 and len(body) > 1000, url
        if url.startswith("/static/"):
            assert b"http://" not in body and b"https://" not in body, url
    from plotly.offline import get_plotlyjs
    assert fetch(server, "GET", "/vendor/plotly.min.js")[2] == get_plotlyjs().encode()
    assert b"http://" not in page and b"https://" not in page


def test_the_catalogue_is_the_registry(server):
    data = json.loads(fetch(server, "GET", "/api/models")[2])
    names = [m["name"] for m in data["models"]]
    assert names == [n for n, a in bikegen.models().items() if "linear" in a]
    whip = data["models"][names.index("whipple")]
    spec = bikegen.model("whipple").spec
    assert [p["name"] for p in whip["parameters"]] == list(whipple.PARAMETERS)
    assert [(p["meaning"], p["unit"]) for p in whip["parameters"]] == \
        [(p["meaning"], p["unit"]) for p in spec["parameters"]]
    groups = {p["name"]: p["group"] for p in whip["parameters"]}
    assert groups["IRyy"] == groups["mR"] == "rear wheel" and groups["xH"] == "front frame"
    assert whip["bikes"][0] == "benchmark" and set(bicycles.names()) <= set(whip["bikes"])
    rules = {p["name"]: p["rules"] for p in whip["parameters"]}
    assert rules["w"] == ["> 0"] and rules["mR"] == [">= 0"] and rules["c"] == []
    assert rules["lam"] == [f"|lam| < {math.pi / 2:.6g}"]


# -- the numbers -------------------------------------------------------------------------------
@pytest.mark.parametrize("bike", ["benchmark", "browser"])
def test_eigenvalues_equal_the_python_api(server, bike):
    p = json.loads(fetch(server, "GET", f"/api/bike?name={bike}")[2])["parameters"]
    assert p == bicycles.load(bike)
    status, d = post(server, "/api/eig", {"parameters": p, "speeds": [0.0, 10.0, 1000]})
    assert status == 200
    v = np.linspace(0.0, 10.0, 1000)
    want, names = whipple.modes(p, v)
    assert np.array_equal(decode(d["speeds"]), v)
    assert np.array_equal(decode(d["re"]) + 1j * decode(d["im"]), want)     # bit for bit
    assert d["modes"] == names == ["weave", "weave", "capsize", "castering"]
    b = whipple.boundaries(p)
    assert d["boundaries"]["weave"] == [x for x in b["weave"] if np.isfinite(x)]
    assert d["boundaries"]["capsize"] == [x for x in b["capsize"] if np.isfinite(x)]
    assert d["stable"] == [[lo, hi if np.isfinite(hi) else None] for lo, hi in b["stable"]]
    # the weave speed is where the weave pair's real part changes sign in the plotted data
    weave = [k for k, n in enumerate(d["modes"]) if n == "weave"][0]
    re = decode(d["re"])[:, weave]
    crossing = np.flatnonzero(np.diff(np.sign(re)) != 0)
    vw = d["boundaries"]["weave"][0]
    assert any(v[i] <= vw <= v[i + 1] for i in crossing)
    if bike == "benchmark":                   # Meijaard et al. (2007), to the digits published
        assert abs(vw - WEAVE) < 1e-10 and abs(d["boundaries"]["capsize"][0] - CAPSIZE) < 1e-10


def test_stability_map_equals_an_eigenvalue_scan(server):
    p = whipple.benchmark_parameters()
    req = {"parameters": p, "x": "c", "y": "lam", "xs": [-0.05, 0.2, 40], "ys": [0.0, 0.6, 30],
           "vmax": 10.0}
    status, d = post(server, "/api/map", req)
    assert status == 200 and d["mark"] == [p["c"], p["lam"]] and d["refused"] == 0
    width = decode(d["width"])
    assert width.shape == (30, 40)
    xs, ys = decode(d["xs"]), decode(d["ys"])
    X, Y = np.meshgrid(xs, ys)
    q = dict(p, c=X.ravel(), lam=Y.ravel())
    assert np.array_equal(width.ravel(), whipple.stable_width(whipple.coefficients(q), 10.0))
    # independently: the fraction of a fine speed grid where every eigenvalue is stable
    speeds = np.linspace(0.0, 10.0, 20001)[1:]
    rng = np.random.default_rng(0)
    for i, j in zip(rng.integers(0, 30, 8), rng.integers(0, 40, 8)):
        scan = whipple.is_stable(dict(p, c=xs[j], lam=ys[i]), speeds).sum() * (10.0 / 20000)
        assert abs(scan - width[i, j]) <= 2 * 10.0 / 20000, (i, j)
    assert (width > 0).any() and (width == 0).any()


def test_stability_map_leaves_refused_designs_blank(server):
    p = whipple.benchmark_parameters()
    status, d = post(server, "/api/map", {"parameters": p, "x": "mB", "y": "c",
                                          "xs": [-10.0, 10.0, 21], "ys": [0.0, 0.1, 5]})
    assert status == 200
    width = decode(d["width"])
    mB = decode(d["xs"])
    assert d["refused"] == 5 * int((mB <= 0).sum())              # mB must be positive
    assert np.isnan(width[:, mB <= 0]).all() and np.isfinite(width[:, mB > 0]).all()


def test_sensitivities_equal_the_python_api_and_central_differences(server):
    p = bicycles.load("browser")
    status, d = post(server, "/api/sensitivity", {"parameters": p, "by": "weave"})
    assert status == 200
    want = whipple.sensitivity_table(p, by="weave")
    assert [r[0] for r in d["rows"]] == [r[0] for r in want]
    for got, row in zip(d["rows"], want):
        assert got[1:] == [x if np.isfinite(x) else None for x in row[1:]]
    # the weave speed's elasticity in the trail, by central differences through the server
    h = 1e-6 * p["c"]
    speeds = []
    for c in (p["c"] - h, p["c"] + h):
        speeds.append(post(server, "/api/eig", {"parameters": dict(p, c=c),
                                                "speeds": [0, 10, 2]})[1]["boundaries"]["weave"][0])
    v = post(server, "/api/eig", {"parameters": p, "speeds": [0, 10, 2]})[1]["boundaries"]["weave"][0]
    fd = p["c"] / v * (speeds[1] - speeds[0]) / (2 * h)
    row = next(r for r in d["rows"] if r[0] == "c")
    assert abs(row[2] - fd) < 1e-6 * max(1.0, abs(fd))


def test_side_view_geometry(server):
    p = bicycles.load("browser")
    status, d = post(server, "/api/geometry", {"parameters": p})
    assert status == 200
    (x0, h0), (x1, h1) = d["steer_axis"]
    assert h0 == 0.0 and abs(x0 - (p["w"] + p["c"])) < 1e-15           # trail from the axis
    assert d["trail"] == [[p["w"], 0.0], [p["w"] + p["c"], 0.0]]
    assert abs(math.atan2(x0 - x1, h1 - h0) - p["lam"]) < 1e-12        # tilt from vertical
    (hx, hh), (fx, fh) = d["fork_offset"]
    assert (hx, hh) == (p["w"], p["rF"])
    assert abs(math.hypot(hx - fx, hh - fh) - abs(d["offset"])) < 1e-12  # hub to axis
    assert abs((fx - x0) * (h1 - h0) - (fh - h0) * (x1 - x0)) < 1e-12    # foot on the axis
    # the trail relation c = (rF sin lam - d) / cos lam of the fork offset d
    assert abs((p["rF"] * math.sin(p["lam"]) - d["offset"]) / math.cos(p["lam"]) - p["c"]) < 1e-12
    masses = {"rear wheel": (0.0, p["rR"], p["mR"]), "front wheel": (p["w"], p["rF"], p["mF"]),
              "B": (p["xB"], -p["zB"], p["mB"]), "H": (p["xH"], -p["zH"], p["mH"])}
    total = sum(m for *_, m in masses.values())
    assert abs(d["total"]["mass"] - total) < 1e-12
    assert abs(d["total"]["x"] - sum(x * m for x, _, m in masses.values()) / total) < 1e-12
    assert abs(d["total"]["h"] - sum(h * m for _, h, m in masses.values()) / total) < 1e-12
    heaviest = max(c["mass"] for c in d["mass_centres"])
    assert all(c["relative"] == c["mass"] / heaviest for c in d["mass_centres"])


def test_release_equals_the_nonlinear_simulation(server):
    p = whipple.benchmark_parameters()
    status, d = post(server, "/api/release", {"parameters": p, "speed": 5.0, "roll_rate": 0.5,
                                              "duration": 4.0})
    assert status == 200 and not d["fell"]
    t = np.linspace(0.0, 4.0, 401)
    traj = wn.simulate(p, wn.configuration(p), [0.5, -5.0 / p["rR"], 0.0], t)
    assert np.array_equal(decode(d["t"]), t)
    assert np.array_equal(decode(d["roll"]), traj.q[:, 3])
    assert np.array_equal(decode(d["steer"]), traj.q[:, 6])
    # self-stable at 5 m/s (between the weave and capsize speeds): the roll decays
    roll = decode(d["roll"])
    assert np.abs(roll[-100:]).max() < 0.5 * np.abs(roll).max()
    # at 3 m/s the weave is unstable: the bicycle falls, a result and not an error
    status, d = post(server, "/api/release", {"parameters": p, "speed": 3.0, "duration": 10.0})
    assert status == 200 and d["fell"] and 0 < d["fall_time"] < 10.0
    assert np.degrees(np.abs(decode(d["roll"]))).max() <= 60.0


def test_csv_downloads_hold_the_plotted_numbers(server):
    p = whipple.benchmark_parameters()
    req = {"parameters": p, "speeds": [0.0, 10.0, 101]}
    d = post(server, "/api/eig", req)[1]
    status, headers, text = fetch(server, "POST", "/api/eig", dict(req, format="csv"))
    assert status == 200 and headers["content-type"].startswith("text/csv")
    assert "attachment" in headers["content-disposition"]
    table = np.loadtxt(text.decode().splitlines(), delimiter=",", skiprows=1)
    assert np.array_equal(table[:, 0], decode(d["speeds"]))
    assert np.array_equal(table[:, 1::2], decode(d["re"]))
    assert np.array_equal(table[:, 2::2], decode(d["im"]))
    for kind, extra in (("map", {"xs": [0, 0.1, 3], "ys": [0.1, 0.3, 4]}), ("sensitivity", {}),
                        ("geometry", {}), ("release", {"duration": 1.0})):
        status, _, text = fetch(server, "POST", f"/api/{kind}", dict(extra, parameters=p,
                                                                      format="csv"))
        assert status == 200 and text.count(b"\n") > 3, kind
    status, _, text = fetch(server, "POST", "/api/map", {"parameters": p, "x": "c", "y": "lam",
                                                         "xs": [0, 0.1, 3], "ys": [0.1, 0.3, 4],
                                                         "format": "csv"})
    d = post(server, "/api/map", {"parameters": p, "x": "c", "y": "lam", "xs": [0, 0.1, 3],
                                  "ys": [0.1, 0.3, 4]})[1]
    table = np.loadtxt(text.decode().splitlines(), delimiter=",", skiprows=1)
    assert np.array_equal(table[:, 2], decode(d["width"]).ravel())


def test_the_parameter_file_round_trips(server, tmp_path):
    p = bicycles.load("browser")
    p["c"] = 0.1234567890123
    status, headers, text = fetch(server, "POST", "/api/file", {"parameters": p,
                                                                "name": "browser"})
    assert status == 200 and 'filename="BrowserBenchmark.txt"' in headers["content-disposition"]
    path = tmp_path / "BrowserBenchmark.txt"
    path.write_bytes(text)
    assert whipple.load_parameters(path) == p                             # exactly
    status, d = post(server, "/api/eig", {"parameters": p, "speeds": [0, 10, 2]})
    assert d["boundaries"]["weave"] == [x for x in whipple.boundaries(p)["weave"]
                                        if np.isfinite(x)]


def test_an_uploaded_file_is_read_as_the_api_reads_it(server, tmp_path):
    src = bicycles.path("browser")
    status, _, body = fetch(server, "POST", "/api/upload?model=whipple&filename=Mine.txt",
                            src.read_bytes(), {"Content-Type": "text/plain"})
    assert status == 200
    assert json.loads(body)["parameters"] == whipple.load_parameters(src)
    bad = src.read_text().replace("c = ", "c = twelve+/-", 1)
    path = tmp_path / "Mine.txt"
    path.write_text(bad)
    with pytest.raises(ValueError) as exc:
        whipple.load_parameters(path)
    status, _, body = fetch(server, "POST", "/api/upload?model=whipple&filename=Mine.txt",
                            bad.encode(), {"Content-Type": "text/plain"})
    assert status == 422
    assert json.loads(body)["error"] == str(exc.value).replace(str(path), "Mine.txt")


def _api_message(p):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            whipple.parameters(p)
        except (ValueError, TypeError) as exc:
            return str(exc)
    raise AssertionError("the API accepted the parameters")


@pytest.mark.parametrize("change, names", [
    ({"mR": -1.0}, ["mR"]),
    ({"lam": 2.0}, ["lam"]),
    ({"IBxx": -2.0}, ["IBxx", "IByy", "IBzz", "IBxz"]),
    ({"IBxx": 0.1, "IBzz": 5.0}, ["IBxx", "IByy", "IBzz", "IBxz"]),     # triangle inequality
    ({"c": None}, ["c"]),
    ({"c": "0.08"}, ["c"]),
    ({"rake": 0.1}, []),
])
def test_invalid_parameters_get_the_api_message(server, change, names):
    p = dict(whipple.benchmark_parameters(), **change)
    want = _api_message(p)
    for kind in ("eig", "map", "sensitivity", "geometry", "release"):
        status, d = post(server, f"/api/{kind}", {"parameters": p})
        assert status == 422 and d["error"] == want and d["names"] == names, kind
    p = whipple.benchmark_parameters()
    del p["zH"]
    status, d = post(server, "/api/eig", {"parameters": p})
    assert status == 422 and d["error"] == _api_message(p) == "missing parameter(s): zH"


def test_a_warning_of_the_api_is_passed_on(server):
    p = dict(whipple.benchmark_parameters(), IBxx=9.2, IBzz=2.9, IByy=12.3)     # 1.7 % over
    with pytest.warns(UserWarning) as caught:
        whipple.parameters(p)
    status, d = post(server, "/api/eig", {"parameters": p})
    assert status == 200 and d["warnings"] == [str(w.message) for w in caught]


@pytest.mark.parametrize("path, body, status, message", [
    ("/api/eig", "{not json", 400, "request body is not valid JSON"),
    ("/api/eig", "[1, 2]", 400, "request: expected a JSON object"),
    ("/api/eig", {"parameters": [1, 2]}, 400, "parameters: expected an object"),
    ("/api/eig", {"speeds": [0, 10, 10**6]}, 400, "speeds: count must be between 2 and 20001"),
    ("/api/eig", {"speeds": [10, 0, 10]}, 400, "speeds: stop must exceed start"),
    ("/api/eig", {"speeds": "fast"}, 400, "speeds: expected [start, stop, count]"),
    ("/api/eig", {"model": "tandem"}, 404, "unknown model 'tandem'"),
    ("/api/map", {"x": "rake"}, 400, "x: unknown parameter 'rake'"),
    ("/api/map", {"x": "c", "y": "c"}, 400, "x and y: two different parameters"),
    ("/api/map", {"xs": [0, 1, 1000]}, 400, "xs: count must be between 2 and 500"),
    ("/api/release", {"duration": 1e9}, 400, "duration: must be in (0, 60] s"),
    ("/api/release", {"speed": "fast"}, 400, "speed: expected a finite number"),
    ("/api/sensitivity", {"by": "wobble"}, 400, "by: must be 'weave', 'capsize' or 'max'"),
    ("/api/eig", {"format": "xml"}, 400, "format: 'json' or 'csv'"),
    ("/api/wobble", {}, 404, "no figure 'wobble'"),
])
def test_malformed_requests_get_a_4xx_with_a_message(server, path, body, status, message):
    if isinstance(body, dict):
        body = dict({"parameters": whipple.benchmark_parameters()}, **body)
    got, _, data = fetch(server, "POST", path, body, {"Content-Type": "application/json"})
    assert got == status
    assert json.loads(data)["error"].startswith(message), json.loads(data)["error"]


def test_oversized_requests_are_refused(server):
    big = json.dumps({"parameters": whipple.benchmark_parameters(), "pad": "x" * 300_000})
    status, _, data = fetch(server, "POST", "/api/eig", big)
    assert status == 413 and "larger than" in json.loads(data)["error"]
    status, _, data = fetch(server, "POST", "/api/upload", b"c = 0.08\n" * 8000)
    assert status == 413
    assert fetch(server, "GET", "/api/eig")[0] == 405


def test_requests_from_other_host_names_are_refused(server):
    assert fetch(server, "GET", "/api/models", headers={"Host": "attacker.example"})[0] == 400
    assert fetch(server, "GET", "/api/models", headers={"Host": "localhost"})[0] == 200


def test_concurrent_clients_are_each_answered_correctly(server):
    p = whipple.benchmark_parameters()
    trails = np.linspace(0.02, 0.12, 20)
    results = [None] * 20

    def client(k):
        got = []
        for j in range(3):
            q = dict(p, c=float(trails[k]) + 1e-3 * j)
            got.append((q, post(server, "/api/eig", {"parameters": q, "speeds": [0, 10, 200]})))
        results[k] = got

    threads = [threading.Thread(target=client, args=(k,)) for k in range(20)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    for got in results:
        for q, (status, d) in got:
            assert status == 200
            assert np.array_equal(decode(d["re"]) + 1j * decode(d["im"]),
                                  whipple.modes(q, np.linspace(0, 10, 200))[0])


def test_every_linear_model_of_the_registry_is_served(server):
    """Whatever linear models the registry holds (any number of degrees of freedom), each one's
    nominal set is served and its eigenvalues and mode names equal its runtime's."""
    for name in api.linear_models():
        m = bikegen.model(name)
        bike = m.spec["nominal"] and next(iter(m.spec["nominal"]))
        p = json.loads(fetch(server, "GET", f"/api/bike?model={name}&name={bike}")[2])
        assert p["parameters"] == m.nominal(bike)
        status, d = post(server, "/api/eig", {"model": name, "parameters": p["parameters"],
                                              "speeds": [0.5, 8.0, 50]})
        assert status == 200 and len(d["modes"]) == 2 * m.dof
        want, names = m.modes(p["parameters"], np.linspace(0.5, 8.0, 50))
        assert np.array_equal(decode(d["re"]) + 1j * decode(d["im"]), want)
        assert d["modes"] == names and not any(n.startswith("mode ") for n in names)


def test_slider_ranges_hold_the_value_within_the_rules():
    assert api.slider_range(0.0, None, 0.08) == [0.0, 0.2]
    assert api.slider_range(None, None, 0.08) == [0.08 - 0.12, 0.08 + 0.12]
    assert api.slider_range(None, None, -0.9) == [-0.9 - 1.35, -0.9 + 1.35]
    assert api.slider_range(-1.5, 1.5, 0.3) == [0.3 - 1.5 * 0.3, 0.3 + 1.5 * 0.3]
    assert api.slider_range(-1.5, 1.5, 1.0) == [-0.5, 1.5]
    assert api.slider_range(0.0, None, 0.0) == [0.0, 1.0]


# -- the command -------------------------------------------------------------------------------
def test_the_command_binds_to_localhost_by_default():
    from bikegen import cli
    args = cli.build_parser().parse_args(["explore", "--no-browser"])
    assert (args.host, args.port, args.no_browser) == ("127.0.0.1", 8050, True)
    sock = explore.bind(args.host, 0)
    try:
        assert sock.getsockname()[0] == "127.0.0.1"
    finally:
        sock.close()


def _start(*extra):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "bikegen.cli", "explore", "--no-browser",
                             "--port", "0", *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    line = proc.stdout.readline()
    assert line.startswith("bikegen explore: http://127.0.0.1:"), line
    port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
    return proc, ("127.0.0.1", port)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_the_command_serves_and_stops_cleanly(sig):
    proc, addr = _start()
    try:
        status, _, body = fetch(addr, "GET", "/api/models")
        assert status == 200 and b"whipple" in body
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "stopped" in err


def test_the_command_reports_a_busy_port_in_one_line():
    proc, (_, port) = _start()
    try:
        res = subprocess.run([sys.executable, "-m", "bikegen.cli", "explore", "--no-browser",
                              "--port", str(port)], capture_output=True, text=True, timeout=60,
                             cwd=ROOT)
        assert res.returncode == 2
        assert res.stderr.startswith("bikegen explore: error: cannot listen on 127.0.0.1:")
        assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
        res = subprocess.run([sys.executable, "-m", "bikegen.cli", "explore", "--port",
                              "70000"], capture_output=True, text=True, timeout=60, cwd=ROOT)
        assert res.returncode == 2 and "--port must be between 0 and 65535" in res.stderr
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=20)
