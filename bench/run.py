"""`make bench`: bikegen's kernels and the peers a user would otherwise use, measured in the same
run on the same points; prints medians, min-max and ratios. No assertions: numbers only.

Peers (the optional `bench` extra): numpy (batched eigvals of prebuilt 4 x 4 state matrices),
BicycleParameters (its Meijaard2007Model), pydy (a Whipple model written with pydy's API, as in
its Carvallo-Whipple example, with pydy's Cython code generator) when the nonlinear kernels exist,
a numpy Monte Carlo and the ``uncertainties`` package for the uncertainty propagation
(bench/uncertainty.py).
"""

import argparse
import contextlib
import json
import os
import pathlib
import random
import statistics
import subprocess
import sys
import time
import tracemalloc

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from bicycles import random_bicycle, stack  # noqa: E402


@contextlib.contextmanager
def one_thread():
    """BIKEGEN_NUM_THREADS=1 inside the block, the caller's setting (or none) restored after."""
    threads = os.environ.get("BIKEGEN_NUM_THREADS")
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    try:
        yield
    finally:
        if threads is None:
            os.environ.pop("BIKEGEN_NUM_THREADS", None)
        else:
            os.environ["BIKEGEN_NUM_THREADS"] = threads


def timeit(fn, repeat=5, number=1):
    """Seconds per call: (median, min, max) over ``repeat`` runs of ``number`` calls."""
    fn()                                           # warm up (caches, thread pool, page faults)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times), min(times), max(times)


class Table:
    """Rows (median, min, max per unit; ratio against a reference), notes, and the goals of the
    performance issue: ``goal=("ratio", 30)`` means the ratio should be at least 30x,
    ``goal=("time", 20e-6)`` that the median should be under 20 us, ``goal=("max-time", 1.0)``
    that the slowest should be under 1 s, ``goal=("best-ratio", 1.8,
    r)`` that the ratio ``r`` of best times (computed by the caller) should be at least 1.8x.
    Goals are reported, never asserted."""

    def __init__(self):
        self.rows = []
        self.notes = []
        self.lines = []

    def add(self, group, name, per, stats, unit_count, ref=None, goal=None):
        med, lo, hi = (s / unit_count for s in stats)
        self.rows.append(dict(group=group, name=name, per=per, median=med, min=lo, max=hi, ref=ref,
                              goal=goal))
        return med

    def note(self, text):
        """A parenthesized note: printed now, kept for bench/results.md."""
        self.notes.append(text)
        print(f"({text})", flush=True)

    def line(self, text):
        """A result line printed after the table (memory, make derive)."""
        self.lines.append(text)
        print(text, flush=True)

    def _cells(self):
        base = {}
        for r in self.rows:
            if r["ref"] is None:
                base.setdefault(r["group"], r["median"])
        for r in self.rows:
            ref = base.get(r["group"]) if r["ref"] is None else r["ref"]
            ratio = None if ref in (None, 0) else ref / r["median"]
            shown = "" if ratio is None else f"{ratio:.2f}x" if ratio < 10 else f"{ratio:.1f}x"
            yield r, shown, _goal_text(r["goal"], ratio, r["median"], r["max"])

    def show(self):
        print(f"\n{'benchmark':<58} {'median':>10} {'min':>10} {'max':>10} {'ratio':>8}  goal")
        group = None
        for r, ratio, goal in self._cells():
            if r["group"] != group:
                group = r["group"]
                print(f"-- {group}")
            print(f"   {r['name'] + ' [' + r['per'] + ']':<55} {fmt(r['median']):>10} "
                  f"{fmt(r['min']):>10} {fmt(r['max']):>10} {ratio:>8}  {goal}")

    def markdown(self):
        out = ["| benchmark | median | min | max | ratio | goal |", "|---|---:|---:|---:|---:|---|"]
        group = None
        for r, ratio, goal in self._cells():
            if r["group"] != group:
                group = r["group"]
                out.append(f"| **{group}** | | | | | |")
            out.append(f"| {r['name']} [{r['per']}] | {fmt(r['median'])} | {fmt(r['min'])} | "
                       f"{fmt(r['max'])} | {ratio} | {goal} |")
        return "\n".join(out)


def _goal_text(goal, ratio, median, worst=None):
    if goal is None:
        return ""
    kind, value = goal[:2]
    if kind == "max-time":            # judged on the slowest of the measurements, and on
        bad = goal[2] if len(goal) > 2 else None     # how many answers were wrong, when given
        if bad is None:
            return f"all < {fmt(value)}: " + ("met" if worst is not None and worst < value
                                               else "MISSED")
        ok = worst is not None and worst < value and bad == 0
        return (f"all < {fmt(value)} and correct: " + ("met" if ok else "MISSED")
                + (f" ({bad} wrong, refused or failed)" if bad else ""))
    if kind == "best-ratio":          # judged on a ratio the caller computed from best times
        best = goal[2]
        host = (f"; the host's own ceiling in this run {goal[3]:.2f}x"
                if len(goal) > 3 and isinstance(goal[3], float) else "")
        return (f">= {value:g}x on the best times ({best:.2f}x{host}): "
                + ("met" if best >= value else "MISSED"))
    if kind == "ratio":
        return f">= {value:g}x: " + ("met" if ratio is not None and ratio >= value else "MISSED")
    return f"< {fmt(value)}: " + ("met" if median < value else "MISSED")


def fmt(seconds):
    for unit, scale in (("s", 1), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def sweep(table, n_designs, n_speeds, quick):
    from bikegen import whipple
    rng = random.Random(1)
    designs = stack([random_bicycle(rng) for _ in range(n_designs)], (n_designs, 1))
    v = np.linspace(0.0, 10.0, n_speeds)[None, :]
    npts = n_designs * n_speeds
    group = f"stability sweep {n_designs} designs x {n_speeds} speeds, 1 thread"
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    P = whipple.parameters(designs)
    # numpy: eigvals of prebuilt state matrices (building them is not timed), on a subset
    sub = min(npts, 100_000 if not quick else 20_000)
    A, _ = whipple.state_space(designs, v)
    A = np.ascontiguousarray(A.reshape(-1, 4, 4)[:sub])
    t_np = table.add(group, "numpy.linalg.eigvals, prebuilt (N,4,4)", "per point",
                     timeit(lambda: np.linalg.eigvals(A), repeat=3), sub)
    eig_buf = np.empty((n_designs, n_speeds, 4), dtype=complex)
    ok_buf = np.empty((n_designs, n_speeds), dtype=bool)
    table.add(group, "whipple.eigenvalues (C), out= buffer reused", "per point",
              timeit(lambda: whipple.eigenvalues(P, v, out=eig_buf), repeat=5), npts, ref=t_np,
              goal=("ratio", 30))
    table.add(group, "whipple.eigenvalues (C), new output array", "per point",
              timeit(lambda: whipple.eigenvalues(P, v), repeat=3), npts, ref=t_np)
    table.add(group, "whipple.is_stable (C), out= buffer reused", "per point",
              timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts, ref=t_np,
              goal=("ratio", 300))
    table.add(group, "whipple.is_stable (C), new output array", "per point",
              timeit(lambda: whipple.is_stable(P, v), repeat=5), npts, ref=t_np)
    table.add(group, "whipple.eigenvalues incl. validation + coefficients", "per point",
              timeit(lambda: whipple.eigenvalues(designs, v), repeat=3), npts, ref=t_np)
    table.add(group, "whipple.eigenvalues (numpy backend)", "per point",
              timeit(lambda: whipple.eigenvalues(P, v[:, :50], backend="numpy"), repeat=3),
              n_designs * 50, ref=t_np)
    # BicycleParameters on a subset
    try:
        from bicycleparameters.models import Meijaard2007Model
        from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
        nd_bp, nv_bp = 5, 100
        speeds = np.linspace(0.0, 10.0, nv_bp)
        models = []
        for k in range(nd_bp):
            par = {name: float(np.ravel(designs[name])[k]) for name in whipple.PARAMETERS}
            par["v"] = 0.0
            models.append(Meijaard2007Model(Meijaard2007ParameterSet(par, True)))

        def bp():
            for m in models:
                m.calc_eigen(v=speeds)
        table.add(group, "BicycleParameters Meijaard2007Model.calc_eigen", "per point",
                  timeit(bp, repeat=3), nd_bp * nv_bp, ref=t_np)
    except Exception as exc:  # not installed or API differs: say so
        table.note(f"BicycleParameters not measured: {type(exc).__name__}: {exc}")

    multicore(table, P, v, eig_buf, ok_buf, quick)

    # boundaries: locating them by an eigenvalue scan versus the closed form
    group3 = f"stability boundaries of {n_designs} designs"
    scan_v = np.linspace(0.0, 10.0, 1000)[None, :]

    def scan():
        maxre = whipple.eigenvalues(P, scan_v).real.max(axis=-1)
        return np.diff(np.sign(maxre), axis=-1) != 0
    t_scan = table.add(group3, "eigenvalue scan, 1000 speeds (C kernels)", "per design",
                       timeit(scan, repeat=3), n_designs)
    table.add(group3, "whipple.boundaries (closed form)", "per design",
              timeit(lambda: whipple.boundaries(P), repeat=15, number=20), n_designs, ref=t_scan)
    table.note("time units: per point / per design; ratios: reference time / this time")


def rider_lean_sweep(table, quick):
    """The leaning rider (6 states, degree-6 polynomial): eigenvalues per point beside numpy's
    eigvals of the same prebuilt 6 x 6 state matrices and BicycleParameters' calc_eigen."""
    from bikegen import whipple_rider_lean as wrl
    rng = np.random.default_rng(4)
    n_designs, n_speeds = (20, 200) if quick else (100, 1000)
    base = wrl.browser_jason_parameters()
    designs = {k: (val * rng.uniform(0.9, 1.1, (n_designs, 1)) if k in ("mg", "l6", "d4", "mc")
                   else val) for k, val in base.items()}
    designs["k9"] = rng.uniform(0.0, 400.0, (n_designs, 1))
    designs["c9"] = rng.uniform(0.0, 60.0, (n_designs, 1))
    v = np.linspace(0.0, 10.0, n_speeds)[None, :]
    npts = n_designs * n_speeds
    group = f"leaning rider (6 states), {n_designs} designs x {n_speeds} speeds, 1 thread"
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    P = wrl.parameters(designs)
    A, _ = wrl.state_space(P, v)
    A = np.ascontiguousarray(A.reshape(-1, 6, 6))
    sub = min(npts, 20_000)
    t_np = table.add(group, "numpy.linalg.eigvals, prebuilt (N,6,6)", "per point",
                     timeit(lambda: np.linalg.eigvals(A[:sub]), repeat=3), sub)
    # equal accuracy: every eigenvalue of ours within 1e-9 of the spectral radius of numpy's
    ours = wrl.eigenvalues(P, v).reshape(-1, 6)
    ref = np.linalg.eigvals(A[:sub])
    dist = np.abs(ours[:sub, :, None] - ref[:, None, :]).min(axis=-1).max(axis=-1)
    worst = float((dist / np.maximum(1.0, np.abs(ref).max(axis=-1))).max())
    table.note(f"leaning rider: largest eigenvalue difference from numpy's eigvals, relative to "
               f"the spectral radius: {worst:.1e} (over {sub} points)")
    buf = np.empty((n_designs, n_speeds, 6), dtype=complex)
    table.add(group, "whipple_rider_lean.eigenvalues (C), out= buffer reused", "per point",
              timeit(lambda: wrl.eigenvalues(P, v, out=buf), repeat=5), npts, ref=t_np,
              goal=("ratio", 20))
    table.add(group, "whipple_rider_lean.eigenvalues (numpy backend)", "per point",
              timeit(lambda: wrl.eigenvalues(P, v[:, :50], backend="numpy"), repeat=3),
              n_designs * 50, ref=t_np)
    ok = np.empty((n_designs, n_speeds), dtype=bool)
    table.add(group, "whipple_rider_lean.is_stable (C), out= buffer reused", "per point",
              timeit(lambda: wrl.is_stable(P, v, out=ok), repeat=5), npts, ref=t_np)
    try:
        from bicycleparameters.models import MooreRiderLean2012Model
        from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet
        speeds = np.linspace(0.0, 10.0, 100)
        model = MooreRiderLean2012Model(MooreRiderLean2012ParameterSet(dict(base, v=0.0)))
        table.add(group, "BicycleParameters MooreRiderLean2012Model.calc_eigen", "per point",
                  timeit(lambda: model.calc_eigen(v=speeds), repeat=3), speeds.size, ref=t_np)
    except Exception as exc:  # not installed or API differs: say so
        table.note(f"BicycleParameters (rider lean) not measured: {type(exc).__name__}: {exc}")
    table.add(f"leaning rider boundaries of {n_designs} designs",
              "whipple_rider_lean.boundaries (Hurwitz polynomials)", "per design",
              timeit(lambda: wrl.boundaries(P), repeat=3), n_designs)


def _cpu_time():
    return time.process_time()


def multicore(table, P, v, eig_buf, ok_buf, quick):
    """1 thread against all CPUs on the same sweep, measured in interleaved rounds (so that a
    noisy spell of the host hits both), with the CPU time the threads got, and in the same
    rounds the machine's own ceiling for this kernel: as many independent single-thread
    processes at once as there are CPUs, against one of them alone (no shared pool, no shared
    memory)."""
    from bikegen import whipple
    npts = P.table.shape[0] * v.size
    ncpu = os.cpu_count() or 1
    group = f"multi-core: whipple.eigenvalues, {npts} points"
    rounds = 5 if quick else 21
    one, many, util = [], [], []
    for threads in ("1", str(ncpu)):                      # warm both (pool, caches)
        os.environ["BIKEGEN_NUM_THREADS"] = threads
        whipple.eigenvalues(P, v, out=eig_buf)
    # each multi-thread timing follows a short untimed multi-thread call (a fifth of the sweep),
    # as in a loop of sweeps: right after a one-thread run the host wakes the idle CPU slowly
    # (seen here: the first multi-thread call after it up to 10 ms slower)
    rows = max(1, P.table.shape[0] // 5)
    P_wake = whipple.parameters({name: P[name][:rows] for name in whipple.PARAMETERS})
    wake_buf = np.empty((rows, v.size, 4), dtype=complex)
    workers = _Workers(ncpu, P.table.shape[0]) if ncpu > 1 else None
    alone, together = [], []
    try:
        for _ in range(rounds):
            for threads, bucket in (("1", one), (str(ncpu), many)):
                os.environ["BIKEGEN_NUM_THREADS"] = threads
                if bucket is many:
                    whipple.eigenvalues(P_wake, v, out=wake_buf)
                c0, t0 = _cpu_time(), time.perf_counter()
                whipple.eigenvalues(P, v, out=eig_buf)
                dt = time.perf_counter() - t0
                bucket.append(dt)
                if bucket is many:
                    util.append((_cpu_time() - c0) / dt)
            if workers is not None and workers.error is None:
                a = workers.sweep(1)
                workers.sweep(ncpu)         # wakes the other CPUs, as the untimed call above
                b = workers.sweep(ncpu)
                if a is not None and b is not None:
                    alone.append(a)
                    together.append(b)
    finally:
        if workers is not None:
            workers.close()
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    stats = lambda xs: (statistics.median(xs), min(xs), max(xs))   # noqa: E731
    t1 = table.add(group, "eigenvalues, BIKEGEN_NUM_THREADS=1, out= reused", "per point",
                   stats(one), npts)
    # the goal is judged on the best times: on a shared host a neighbour's burst slows a
    # two-thread run more than a one-thread run, which the medians mix in; the host's own
    # ceiling over the same rounds is printed beside it
    best = min(one) / min(many)
    if workers is None:
        ceiling = "not measured (1 CPU)"
    elif workers.error is not None or not together:
        ceiling = f"not measured ({workers.error})"
    else:
        ceiling = ncpu * min(alone) / min(together)
    table.add(group, f"eigenvalues, BIKEGEN_NUM_THREADS={ncpu}, out= reused", "per point",
              stats(many), npts, ref=t1,
              goal=("best-ratio", 1.8, best, ceiling) if ncpu == 2 and not quick else None)
    os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
    table.add(group, f"eigenvalues, BIKEGEN_NUM_THREADS={ncpu}, new output array", "per point",
              timeit(lambda: whipple.eigenvalues(P, v), repeat=3), npts, ref=t1)
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    group = f"multi-core: whipple.is_stable, {npts} points"
    t1s = table.add(group, "is_stable, BIKEGEN_NUM_THREADS=1, out= reused", "per point",
                    timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts)
    os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
    table.add(group, f"is_stable, BIKEGEN_NUM_THREADS={ncpu}, out= reused (one thread "
              "below 8M points)", "per point",
              timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts, ref=t1s)
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    paired = statistics.median(a / b for a, b in zip(one, many))
    text = (f"multi-core, {rounds} interleaved rounds of 1 and {ncpu} threads: median of the "
            f"paired ratios {paired:.2f}x, ratio of the best times {best:.2f}x; CPU time / wall "
            f"time of the {ncpu}-thread runs: median {statistics.median(util):.2f} (ideal "
            f"{ncpu}); the machine's own ceiling for this kernel in the same rounds ({ncpu} "
            f"independent single-thread processes at once vs one alone, best times): ")
    if isinstance(ceiling, float):
        host = [ncpu * a / b for a, b in zip(alone, together)]
        share = statistics.median((a / b) / h for a, b, h in zip(one, many, host))
        text += (f"{ceiling:.2f}x (per round: median {statistics.median(host):.2f}x, "
                 f"{min(host):.2f}x to {max(host):.2f}x); per round, the threads reached a "
                 f"median {share:.0%} of that round's ceiling")
    else:
        text += ceiling
    table.note(text)


_WORKER = """
import os, sys, time, random
os.environ["BIKEGEN_NUM_THREADS"] = "1"
sys.path[:0] = [{root!r}, {tests!r}]
import numpy as np
from bikegen import whipple
from bicycles import random_bicycle, stack
rng = random.Random(1)
P = whipple.parameters(stack([random_bicycle(rng) for _ in range({n})], ({n}, 1)))
v = np.linspace(0.0, 10.0, {n})[None, :]
buf = np.empty(({n}, {n}, 4), dtype=complex)
whipple.eigenvalues(P, v, out=buf)
sys.stdout.write("ready\\n"); sys.stdout.flush()
for line in sys.stdin:
    if line.strip() != "go":
        break
    t0 = time.perf_counter()
    whipple.eigenvalues(P, v, out=buf)
    sys.stdout.write(f"{{time.perf_counter() - t0!r}}\\n"); sys.stdout.flush()
"""


class _Workers:
    """``nproc`` single-thread processes holding the sweep, each timing one sweep per "go"
    (idle, they block on stdin): :meth:`sweep` runs it on ``k`` of them at the same moment and
    returns the slowest time. A failure to start is kept in ``error``, not raised."""

    def __init__(self, nproc, n):
        code = _WORKER.format(root=str(ROOT), tests=str(ROOT / "tests"), n=n)
        self.error, self.procs = None, []
        try:
            self.procs = [subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE,
                                           stdout=subprocess.PIPE, text=True)
                          for _ in range(nproc)]
            for p in self.procs:
                if p.stdout.readline().strip() != "ready":
                    raise RuntimeError("a worker process did not start")
        except (OSError, RuntimeError) as exc:
            self.error = f"{type(exc).__name__}: {exc}"

    def sweep(self, k):
        try:
            for p in self.procs[:k]:
                p.stdin.write("go\n")
                p.stdin.flush()
            return max(float(p.stdout.readline()) for p in self.procs[:k])
        except (OSError, ValueError) as exc:
            self.error = f"{type(exc).__name__}: {exc}"
            return None

    def close(self):
        for p in self.procs:
            try:
                p.communicate("quit\n", timeout=30)
            except (OSError, ValueError, subprocess.TimeoutExpired):
                p.kill()


def calls(table):
    """Single-point call overhead (the goal: < 20 us with validated parameters, < 50 us from a
    plain dict), against numpy and BicycleParameters doing the same one point."""
    from bikegen import whipple
    group = "single calls: one design at one speed, 1 thread"
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    p = whipple.benchmark_parameters()
    P = whipple.parameters(p)
    A, _ = whipple.state_space(P, 5.0)
    t_np = table.add(group, "numpy.linalg.eigvals of one prebuilt 4 x 4", "per call",
                     timeit(lambda: np.linalg.eigvals(A), repeat=5, number=2000), 1)
    for name, fn, args, goal in (
            ("whipple.eigenvalues(P, 5.0), P = parameters(p)", whipple.eigenvalues, (P, 5.0),
             20e-6),
            ("whipple.is_stable(P, 5.0)", whipple.is_stable, (P, 5.0), 20e-6),
            ("whipple.eigenvalues(p, 5.0), p a plain dict", whipple.eigenvalues, (p, 5.0), 50e-6),
            ("whipple.is_stable(p, 5.0), p a plain dict", whipple.is_stable, (p, 5.0), 50e-6),
            ("whipple.boundaries(P)", whipple.boundaries, (P,), None),
            ("whipple.parameters(p) (validation alone)", whipple.parameters, (p,), None)):
        table.add(group, name, "per call",
                  timeit(lambda: fn(*args), repeat=5, number=2000 if goal != 50e-6 else 500), 1,
                  ref=t_np, goal=None if goal is None else ("time", goal))
    try:
        from bicycleparameters.models import Meijaard2007Model
        from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
        model = Meijaard2007Model(Meijaard2007ParameterSet(dict(p, v=0.0), True))
        table.add(group, "BicycleParameters calc_eigen(v=5.0)", "per call",
                  timeit(lambda: model.calc_eigen(v=5.0), repeat=5, number=200), 1, ref=t_np)
    except Exception as exc:
        table.note(f"BicycleParameters single call not measured: {type(exc).__name__}: {exc}")


def plant_calls(table):
    """The controller plant (Chidzonga & Eitelberg) one state at a time, as in a control loop:
    the C kernels against the generated numpy kernels."""
    from bikegen import plant
    group = "controller plant: one state per call (a control loop), 1 thread"
    P = plant.parameters(plant.nominal_parameters())
    x, u = np.array([0.05, 0.0, 0.2, 0.5]), np.array([0.1, -0.2])
    for name, fn, extra in (("f", plant.f, ()), ("jacobians", plant.jacobians, ()),
                            ("rk4_step", plant.rk4_step, (0.01,))):
        ref = table.add(group, f"plant.{name}, numpy backend", "per call",
                        timeit(lambda: fn(x, u, P, *extra, backend="numpy"), repeat=5,
                               number=500), 1, ref=0)
        if plant.backend() == "c":
            table.add(group, f"plant.{name}, C, P = parameters(p)", "per call",
                      timeit(lambda: fn(x, u, P, *extra), repeat=5, number=2000), 1, ref=ref,
                      goal=("time", 20e-6))


def memory(table, npts):
    """Peak memory beyond the output array for a large is_stable and eigenvalues sweep."""
    from bikegen import whipple
    rng = random.Random(2)
    n = 1000
    designs = whipple.parameters(stack([random_bicycle(rng) for _ in range(n)], (n, 1)))
    v = np.linspace(0.0, 10.0, npts // n)[None, :]
    os.environ["BIKEGEN_NUM_THREADS"] = str(os.cpu_count() or 1)
    for name, fn, per_point in (("is_stable", whipple.is_stable, 1),
                                ("eigenvalues", whipple.eigenvalues, 64)):
        tracemalloc.start()
        t0 = time.perf_counter()
        out = fn(designs, v)
        dt = time.perf_counter() - t0
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        extra = peak - out.nbytes
        table.line(f"memory: {name} over {out.shape[0] * out.shape[1]:.3g} points: output "
                   f"{out.nbytes / 2**20:.0f} MiB, peak beyond output {extra / 2**20:.1f} MiB "
                   f"(goal < 200 MB: {'met' if extra < 200e6 else 'MISSED'}), {dt:.2f} s")
        del out


def _timed(cmd, env):
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, check=False, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {proc.stderr[-500:]}")
    return time.perf_counter() - t0


def derive_times(table):
    """make derive: from scratch, a template edited (render + the one C file), a no-op; and the
    C library rebuilt from scratch. The edited template is restored (and re-rendered) after."""
    env = dict(os.environ, PYTHONHASHSEED="0")
    make = ["make", "-s", "derive"]
    cold = _timed([sys.executable, "-m", "derive.codegen", "--check", "--no-cache"], env)
    _timed(make, env)                        # fill the expression cache, bring stamps up to date
    template = ROOT / "templates" / "c" / "bikegen_plant.c.j2"
    original = template.read_bytes()
    try:
        template.write_bytes(original + b"/* bench: a template edit */\n")
        edited = _timed(make, env)
    finally:
        template.write_bytes(original)
    restored = _timed(make, env)
    noop = _timed(make, env)
    lib = _timed([sys.executable, "setup.py", "-q", "build_ext", "--inplace", "--force"], env)
    ok = lambda t, goal: "met" if t <= goal else "MISSED"     # noqa: E731
    table.line(f"make derive: cold (full derivation and render, no cache) {cold:.1f} s "
               f"(goal <= 90 s: {ok(cold, 90)}); one template edited {edited:.2f} s, and restored "
               f"{restored:.2f} s (goal <= 5 s: {ok(max(edited, restored), 5)}); no-op "
               f"{noop:.2f} s (goal <= 2 s: {ok(noop, 2)}); C library rebuilt from scratch "
               f"{lib:.1f} s")


def machine():
    model = "unknown CPU"
    try:
        for text in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if text.startswith("model name"):
                model = text.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return model


def write_results(table, path, header):
    text = "\n".join([
        "# `make bench` results",
        "",
        "Written by `bench/run.py` (see bench/README.md for how to read it); numbers from one run.",
        "",
        *[f"- {h}" for h in header],
        "",
        table.markdown(),
        "",
        "Notes:",
        "",
        *[f"- {n}" for n in table.notes],
        "",
        *[f"- {line}" for line in table.lines],
        "",
    ])
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    ap.add_argument("--no-derive", action="store_true")
    ap.add_argument("--json", help="also write the rows to this file")
    ap.add_argument("--results", default=str(ROOT / "bench" / "results.md"),
                    help="markdown copy of the results (default bench/results.md; '' for none)")
    args = ap.parse_args(argv)
    from bikegen import whipple
    import datetime
    load = (" (load average {:.1f} {:.1f} {:.1f} at the start)".format(*os.getloadavg())
            if hasattr(os, "getloadavg") else "")
    header = [f"{datetime.date.today().isoformat()}, {machine()}, {os.cpu_count()} CPUs{load}",
              f"bikegen backend {whipple.backend()}; Python {sys.version.split()[0]}, "
              f"numpy {np.__version__}" + ("; --quick sizes" if args.quick else "")]
    print("bikegen bench: " + "; ".join(header))
    table = Table()
    n = 200 if args.quick else 1000
    sweep(table, n, n, args.quick)
    rider_lean_sweep(table, args.quick)
    calls(table)
    plant_calls(table)
    extra = [m for m in ("nonlinear", "workprecision", "polyroots", "uncertainty", "explore")
             if (ROOT / "bench" / f"{m}.py").exists()]
    for name in extra:
        # the work-precision figure goes beside the results file (none without one)
        kw = ({"figure_path": pathlib.Path(args.results).parent / "workprecision.png"
               if args.results else None} if name == "workprecision" else {})
        __import__(f"bench.{name}", fromlist=["run"]).run(table, args.quick, **kw)
    table.show()
    memory(table, 10**6 if args.quick else 10**7)
    if not args.no_derive:
        derive_times(table)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(table.rows, indent=1))
    if args.results:
        write_results(table, pathlib.Path(args.results), header)
        print(f"written to {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
