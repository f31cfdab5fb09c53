"""`make bench`, explorer part: the goals of the design explorer (bikegen explore), measured
with a real HTTP client (http.client, keep-alive connections as a browser holds them) against
the explorer served by its own command in another process. Numbers only.

- A slider move redraws the eigenvalue plot (1000 speeds): one POST /api/eig with a new trail
  each time, the round trip including the decoding of the arrays; goal < 50 ms.
- A 200 x 200 stability map: POST /api/map; goal < 300 ms.
- 20 concurrent clients moving sliders: each of 20 threads (one keep-alive connection each)
  makes slider moves back to back, redrawing the eigenvalue plot alone, then sending what the
  page sends on a move (eigenvalues 1000 speeds, 200 x 200 map, sensitivities, side view, a
  5 s nonlinear release); every eigenvalue answer is checked equal to whipple.eigenvalues bit
  for bit; goal: none above 1 s (the slowest request is judged).
- The same 20 clients sending the whole page while another client keeps the lane change
  solving (the published problem, a new design each time, so that no kept result answers it;
  needs CasADi): the solves run on the explorer's own worker thread; the same goal.
- The lane change's round trip (the published problem, Browser, a new design each time).

Run alone: ``python bench/explore.py [--quick]`` (``make bench`` runs it with the rest).
"""

import base64
import http.client
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _start():
    proc = subprocess.Popen([sys.executable, "-m", "bikegen.cli", "explore", "--no-browser",
                             "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT, env=dict(os.environ, PYTHONUNBUFFERED="1"))
    line = proc.stdout.readline()
    if "http://" not in line:
        proc.kill()
        raise RuntimeError(f"the explorer did not start: {line!r} {proc.stderr.read()[-300:]}")
    host, port = line.split("http://")[1].split("/")[0].rsplit(":", 1)
    return proc, (host, int(port))


def _stop(proc):
    proc.terminate()
    try:
        proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()


class Client:
    """One keep-alive HTTP connection; post() returns (seconds, status, decoded JSON)."""

    def __init__(self, addr):
        self.conn = http.client.HTTPConnection(*addr, timeout=60)

    def post(self, path, body):
        t0 = time.perf_counter()
        self.conn.request("POST", path, body=json.dumps(body),
                          headers={"Content-Type": "application/json"})
        res = self.conn.getresponse()
        data = json.loads(res.read())
        for value in data.values():                    # the arrays, as the page decodes them
            if isinstance(value, dict) and "bdata" in value:
                np.frombuffer(base64.b64decode(value["bdata"]), dtype="<f8")
        return time.perf_counter() - t0, res.status, data

    def close(self):
        self.conn.close()


def _decode(obj):
    return np.frombuffer(base64.b64decode(obj["bdata"]), dtype="<f8").reshape(
        tuple(int(n) for n in obj["shape"].split(",")))


def _stats(times):
    return float(np.median(times)), float(min(times)), float(max(times))


def _page_requests(p):
    """What the page sends on one slider move."""
    return [("/api/eig", {"parameters": p, "speeds": [0.0, 10.0, 1000]}),
            ("/api/map", {"parameters": p, "x": "c", "y": "lam", "xs": [-0.05, 0.2, 200],
                          "ys": [0.0, 0.6, 200], "vmax": 10.0}),
            ("/api/sensitivity", {"parameters": p, "by": "max"}),
            ("/api/geometry", {"parameters": p}),
            ("/api/release", {"parameters": p, "speed": 5.0, "roll_rate": 0.5, "duration": 5.0})]


def run(table, quick):
    from bikegen import whipple
    try:
        import starlette  # noqa: F401
        import uvicorn  # noqa: F401
    except ImportError as exc:
        table.note(f"explorer not measured: {exc} (pip install '.[explore]')")
        return
    proc, addr = _start()
    try:
        _run(table, quick, addr, whipple)
    finally:
        _stop(proc)


def _run(table, quick, addr, whipple):
    group = "explorer (bikegen explore), real HTTP client on 127.0.0.1, server in its own process"
    base = whipple.benchmark_parameters()
    client = Client(addr)
    n = 30 if quick else 100
    trails = np.linspace(0.02, 0.14, n)
    speeds = np.linspace(0.0, 10.0, 1000)

    def sweep(path, body_of, count):
        times = []
        for k in range(count):
            dt, status, _ = client.post(path, body_of(k))
            if status != 200:
                raise RuntimeError(f"{path}: HTTP {status}")
            times.append(dt)
        return times

    for _ in range(3):                                     # warm up (first requests, caches)
        client.post("/api/eig", {"parameters": base, "speeds": [0.0, 10.0, 1000]})
    eig = sweep("/api/eig", lambda k: {"parameters": dict(base, c=float(trails[k])),
                                       "speeds": [0.0, 10.0, 1000]}, n)
    table.add(group, "slider move -> eigenvalue plot, 1000 speeds", "per request", _stats(eig),
              1, ref=0, goal=("time", 50e-3))
    m = 10 if quick else 30
    grid = sweep("/api/map", lambda k: {"parameters": dict(base, w=1.0 + 0.005 * k), "x": "c",
                                        "y": "lam", "xs": [-0.05, 0.2, 200],
                                        "ys": [0.0, 0.6, 200], "vmax": 10.0}, m)
    table.add(group, "stability map 200 x 200", "per request", _stats(grid), 1, ref=0,
              goal=("time", 300e-3))
    for path, body in _page_requests(base)[2:]:
        name = path.rsplit("/", 1)[1]
        times = sweep(path, lambda k, body=body: dict(body, parameters=dict(
            base, c=float(trails[k % n]))), 10 if quick else 30)
        table.add(group, f"{name}", "per request", _stats(times), 1, ref=0)
    client.close()

    # 20 concurrent clients, each moving a slider: first redrawing the eigenvalue plot alone,
    # then sending every request of the page
    for label, scope in (("the eigenvalue plot", 1), ("the whole page (5 requests)", 5)):
        _concurrent(table, group, addr, base, speeds, whipple, label, scope, quick)
    try:
        import casadi  # noqa: F401
    except ImportError:
        table.note("explorer: lane change not measured (pip install '.[optimal]')")
        return
    from bikegen import bicycles
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        browser = bicycles.load("browser")
    lane = Client(addr)
    lane.post("/api/lane", {"parameters": browser})         # warm up (loads the kernels)
    times, iterations = [], []
    for k in range(2 if quick else 5):
        dt, status, data = lane.post("/api/lane", {"parameters": dict(
            browser, c=browser["c"] + 1e-4 * (k + 1))})
        if status != 200 or not data["success"]:
            raise RuntimeError(f"/api/lane: HTTP {status} {data.get('status')}")
        times.append(dt)
        iterations.append(data["iterations"])
    lane.close()
    table.add(group, "lane change (published problem, Browser), round trip", "per request",
              _stats(times), 1, ref=0)
    table.note(f"explorer, lane change: IPOPT iterations {min(iterations)}-{max(iterations)}")
    _concurrent(table, group, addr, base, speeds, whipple,
                "the whole page (5 requests) while lane changes are solved", 5, quick,
                solving=browser)


def _solver(addr, p, stop, out):
    """Keeps the lane change solving until ``stop``: a new design each time."""
    c = Client(addr)
    k = 0
    try:
        while not stop.is_set():
            k += 1
            dt, status, data = c.post("/api/lane", {"parameters": dict(p, c=p["c"] - 1e-4 * k)})
            out.append((dt, status, data.get("success")))
    finally:
        c.close()


def _concurrent(table, group, addr, base, speeds, whipple, label, scope, quick,
                solving=None):
    clients, moves = 20, (3 if quick else 10) if scope == 1 else (2 if quick else 5)
    latencies, wrong, failures = [], [], []
    lock = threading.Lock()

    def person(k):
        c = Client(addr)
        try:
            for j in range(moves):
                p = dict(base, c=0.02 + 0.005 * k + 0.001 * j)
                for path, body in _page_requests(p)[:scope]:
                    dt, status, data = c.post(path, body)
                    ok = status == 200
                    if ok and path == "/api/eig":
                        want = whipple.modes(p, speeds)[0]     # the columns served
                        ok = np.array_equal(_decode(data["re"]) + 1j * _decode(data["im"]), want)
                    with lock:
                        latencies.append(dt)
                        if not ok:
                            wrong.append((path, status))
        except Exception as exc:                           # reported, not raised
            with lock:
                failures.append(repr(exc))
        finally:
            c.close()

    threads = [threading.Thread(target=person, args=(k,)) for k in range(clients)]
    stop, solves = threading.Event(), []
    solver = None
    if solving is not None:
        solver = threading.Thread(target=_solver, args=(addr, solving, stop, solves))
        solver.start()
        time.sleep(0.2)                                    # the first solve under way
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    if solver is not None:
        stop.set()
        solver.join()
    total = clients * moves * scope
    table.add(group, f"{clients} concurrent clients moving a slider: {label}", "per request",
              _stats(latencies), 1, ref=0,
              goal=("max-time", 1.0, len(wrong) + total - len(latencies)))
    table.note(f"explorer, {clients} clients x {moves} slider moves redrawing {label}: {total} "
               f"requests in {wall:.2f} s; answered {len(latencies)}, wrong or refused "
               f"{len(wrong)}, failed {len(failures)}"
               + (f" ({failures[0]})" if failures else "")
               + "; eigenvalue answers checked equal to whipple.modes (the eigenvalues in the "
                 "columns of the named modes) bit for bit"
               + ("" if solving is None else
                  f"; meanwhile {len(solves)} lane changes answered (each "
                  f"{min(s[0] for s in solves):.2f}-{max(s[0] for s in solves):.2f} s, "
                  f"{sum(1 for s in solves if s[1] == 200 and s[2])} solved)"))


def main(argv=None):
    import argparse
    sys.path.insert(0, ROOT)
    from bench.run import Table
    ap = argparse.ArgumentParser(description="the explorer's goals alone (bench/explore.py)")
    ap.add_argument("--quick", action="store_true", help="fewer requests (a smoke run)")
    args = ap.parse_args(argv)
    table = Table()
    run(table, args.quick)
    table.show()
    return 0


if __name__ == "__main__":
    sys.exit(main())
