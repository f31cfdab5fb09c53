"""The explorer's lane change (bikegen explore, a real server on 127.0.0.1 and a real HTTP
client): the optimum of bikegen.optimal.lane_change for the design shown (with its rider) or a
chosen parameter set, equal to the Python API's bit for bit; its tracking cost recomputed from
the returned path; a failed solve is a result; without CasADi the page is told how to install
it; a solve runs on a worker of its own and never holds up the other figures; too many waiting
solves are refused with a message. The published problem at full size is marked slow."""

import json
import sys
import threading
import time

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")
pytest.importorskip("plotly")

from bikegen import bicycles, explore, riders, whipple  # noqa: E402
from bikegen.explore import api  # noqa: E402
from test_explore import decode, fetch, post, server  # noqa: E402,F401  (the fixture)

pytestmark = pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")
#: The lane change on a coarse grid (the same problem shape as the paper's, as
#: tests/test_optimal.py's fixture): 40 nodes, 2 s, 8 m.
COARSE = {"nodes": 40, "duration": 2.0, "length": 8.0, "straight": 2.5}
#: Stienstra, Brockie & Moore (2023), Optimization #1 (Browser): cost.
PAPER_COST = 1.579e-3


def _optimal():
    return pytest.importorskip("casadi") and __import__("bikegen.optimal").optimal


def _same(d, r):
    """The server's lane change ``d`` equals the Python API's ``r`` bit for bit."""
    sol = r.solution
    assert np.array_equal(decode(d["t"]), sol.t)
    assert np.array_equal(decode(d["q1"]), sol.q[:, 0])
    assert np.array_equal(decode(d["q2"]), sol.q[:, 1])
    assert np.array_equal(decode(d["roll"]), sol.q[:, 3])
    assert np.array_equal(decode(d["steer"]), sol.q[:, 6])
    assert sorted(d["torques"]) == ["T7", "Tp"]
    for n, arr in d["torques"].items():
        assert np.array_equal(decode(arr), sol.torques[:, sol.torque_names.index(n)]), n
    for k in ("cost", "tracking_cost", "input_cost", "mean_tracking_error", "iterations",
              "status", "success"):
        assert d[k] == getattr(r, k), k


def test_the_lane_change_equals_the_python_api(server):
    optimal = _optimal()
    p = bicycles.load("browser")
    status, d = post(server, "/api/lane", dict(COARSE, parameters=p))
    assert status == 200 and d["for"] == "this design"
    r = optimal.lane_change(p, **COARSE)
    assert r.success and d["success"]
    _same(d, r)
    lane = d["lane"]
    q1, q2 = decode(d["q1"]), decode(d["q2"])
    target = optimal.lane_target(q1, lane["offset"], lane["length"], lane["straight"])
    assert np.array_equal(decode(d["target"]), target)
    # the tracking cost recomputed from the path shown: h sum over the nodes (q2 - target)^2
    h = lane["duration"] / (lane["nodes"] - 1)
    assert abs(h * np.sum((q2 - target) ** 2) - d["tracking_cost"]) <= 1e-12 * d["tracking_cost"]
    assert d["mean_tracking_error"] == np.sqrt(d["tracking_cost"] / lane["duration"])
    # the ends of the path: from the start to the final point of the problem (IPOPT's 1e-8)
    assert abs(q1[-1] - lane["length"]) < 1e-8 and abs(q2[-1] - lane["offset"]) < 1e-8
    assert max(np.abs(decode(a)).max() for a in d["torques"].values()) <= lane["torque_bound"]
    # its CSV holds the same numbers (the kept result: no second solve)
    t0 = time.perf_counter()
    status, _, text = fetch(server, "POST", "/api/lane", dict(COARSE, parameters=p, format="csv"))
    assert status == 200 and time.perf_counter() - t0 < 5
    table = np.loadtxt(text.decode().splitlines(), delimiter=",", skiprows=1)
    header = text.decode().splitlines()[0].split(",")
    assert header == ["t", "q1", "q2", "target_q2", "roll", "steer", "Tp", "T7"]
    for k, key in enumerate(("t", "q1", "q2", "target", "roll", "steer")):
        assert np.array_equal(table[:, k], decode(d[key])), key
    assert np.array_equal(table[:, 6], decode(d["torques"]["Tp"]))


def test_the_lane_change_of_the_bicycle_with_its_rider_and_of_a_chosen_set(server):
    optimal = _optimal()
    p, r = bicycles.load("browser"), riders.load("jason-browser")
    status, d = post(server, "/api/lane", dict(COARSE, parameters=p, rider=r, bike="browser"))
    assert status == 200
    _same(d, optimal.lane_change(riders.bicycle_with_rider("browser", "jason-browser"),
                                 **COARSE))
    # a chosen parameter set, whatever the design shown
    status, d = post(server, "/api/lane", dict(COARSE, parameters=p, set="pista"))
    assert status == 200 and d["for"] == "pista"
    _same(d, optimal.lane_change(bicycles.load("pista"), **COARSE))


def test_a_failed_solve_is_a_result(server):
    """18 m in 3.6 s needs 5 m/s; 60 m cannot be covered with u1 <= 10 m/s (as
    tests/test_optimal.py): IPOPT's status, shown as the result."""
    optimal = _optimal()
    p = bicycles.load("browser")
    req = {"nodes": 30, "duration": 3.6, "length": 60.0, "straight": 20.0}
    status, d = post(server, "/api/lane", dict(req, parameters=p, max_iter=200))
    assert status == 200 and d["success"] is False and d["status"] != "Solve_Succeeded"
    _same(d, optimal.lane_change(p, options={"max_iter": 200}, **req))


@pytest.mark.parametrize("body, status, message", [
    ({"nodes": 2}, 400, "nodes: must be between 3 and 400"),
    ({"duration": -1.0}, 400, "duration: must be in (0, 20] s"),
    ({"straight": 10.0}, 400, "straight: expected 0 <= 2 straight < length"),
    ({"weight": 2.0}, 400, "weight: expected a number in [0, 1]"),
    ({"max_iter": 0}, 400, "max_iter: must be between 1 and 3000"),
    ({"set": "tandem"}, 400, "unknown bicycle 'tandem'"),
    ({"model": "whipple_rider_lean"}, 400, "model 'whipple_rider_lean' has no lane change"),
    ({"parameters": dict(whipple.benchmark_parameters(), mR=-1.0)}, 422, "parameter 'mR'"),
])
def test_bad_lane_change_requests_get_a_message(server, body, status, message):
    _optimal()
    got, d = post(server, "/api/lane", dict({"parameters": whipple.benchmark_parameters()},
                                            **body))
    assert got == status and message in d["error"], d


def test_without_casadi_the_page_is_told_how_to_install_it(server, monkeypatch):
    from bikegen import optimal
    monkeypatch.setitem(sys.modules, "casadi", None)           # import casadi fails
    with pytest.raises(ImportError) as exc:
        optimal._casadi()
    assert "pip install 'bikegen[optimal]'" in str(exc.value)
    data = json.loads(fetch(server, "GET", "/api/models")[2])
    assert data["optimal"] == {"available": False, "message": str(exc.value)}
    whip = next(m for m in data["models"] if m["name"] == "whipple")
    assert whip["figures"]["lane"] is True                      # the model has it
    status, d = post(server, "/api/lane", dict(COARSE, parameters=bicycles.load("fisher")))
    assert status == 501 and d["error"] == str(exc.value)
    # every other figure still answers
    assert post(server, "/api/eig", {"parameters": bicycles.load("fisher")})[0] == 200


@pytest.fixture()
def own_server():
    """The explorer served in a thread, with its application object (for its slow worker)."""
    import uvicorn
    from bikegen.explore.app import create_app
    app = create_app()
    sock = explore.bind("127.0.0.1", 0)
    srv = uvicorn.Server(uvicorn.Config(app, log_level="warning"))
    thread = threading.Thread(target=srv.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not srv.started:
        thread.join(0.02)
        assert thread.is_alive()
    yield app, sock.getsockname()[:2]
    srv.should_exit = True
    thread.join(10)
    sock.close()


def test_solves_wait_on_their_own_worker_and_too_many_are_refused(own_server, monkeypatch):
    """A lane change held on the slow worker does not hold up the other figures; at most
    LIMITS['lane_queue'] wait, the next gets 503 with a message."""
    app, addr = own_server
    release, started = threading.Event(), threading.Event()

    def held(req):
        started.set()
        release.wait(60)
        return {"held": req["tag"]}

    monkeypatch.setitem(api.FIGURES, "lane", held)
    p = whipple.benchmark_parameters()
    answers = {}

    def ask(k):
        answers[k] = post(addr, "/api/lane", {"parameters": p, "tag": k})

    threads = [threading.Thread(target=ask, args=(k,)) for k in range(api.LIMITS["lane_queue"])]
    for t in threads:
        t.start()
    assert started.wait(30)
    deadline = time.monotonic() + 30
    while app.state.slow.waiting < api.LIMITS["lane_queue"] and time.monotonic() < deadline:
        time.sleep(0.01)
    assert app.state.slow.waiting == api.LIMITS["lane_queue"]
    status, d = post(addr, "/api/lane", {"parameters": p, "tag": "one too many"})
    assert status == 503 and d["error"].startswith("busy: ")
    # meanwhile the other figures are answered, and correctly
    v = np.linspace(0.0, 10.0, 1000)
    for c in (0.06, 0.08, 0.1):
        status, d = post(addr, "/api/eig", {"parameters": dict(p, c=c)})
        assert status == 200
        want = whipple.modes(dict(p, c=c), v)[0]
        assert np.array_equal(decode(d["re"]) + 1j * decode(d["im"]), want)
    assert not any(answers)                                   # the solves still wait
    release.set()
    for t in threads:
        t.join(30)
    assert sorted(d["held"] for _, d in answers.values()) == list(range(len(threads)))
    assert all(status == 200 for status, _ in answers.values())


@pytest.mark.slow
def test_the_published_lane_change_while_other_clients_are_answered(server):
    """Optimization #1 of the paper (Browser, 180 nodes) through the server: equal to the
    Python API's bit for bit and within 1 % of the paper's cost (README's table); eigenvalue
    requests made while it solves are answered before it is."""
    optimal = _optimal()
    p = bicycles.load("browser")
    done, order = threading.Event(), []

    def solve():
        order.append(("lane", post(server, "/api/lane", {"parameters": p})))
        done.set()

    thread = threading.Thread(target=solve)
    thread.start()
    time.sleep(0.05)
    while not done.is_set() and len(order) < 5:
        order.append(("eig", post(server, "/api/eig", {"parameters": p, "speeds": [0, 10, 100]})))
    thread.join(120)
    kinds = [k for k, _ in order]
    assert kinds.index("lane") >= 3, kinds              # answered while the solve ran
    status, d = dict(order)["lane"]
    assert status == 200 and d["success"]
    _same(d, optimal.lane_change(p))
    assert d["cost"] == pytest.approx(PAPER_COST, rel=1e-2)
