"""`make bench`: bikegen's kernels and the peers a user would otherwise use, measured in the same
run on the same points; prints medians, min-max and ratios. No assertions: numbers only.

Peers (the optional `bench` extra): numpy (batched eigvals of prebuilt 4 x 4 state matrices),
BicycleParameters (its Meijaard2007Model), pydy (a Whipple model written with pydy's API, as in
its Carvallo-Whipple example, with pydy's Cython code generator) when the nonlinear kernels exist.
"""

import argparse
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
    def __init__(self):
        self.rows = []

    def add(self, group, name, per, stats, unit_count, ref=None):
        med, lo, hi = (s / unit_count for s in stats)
        self.rows.append(dict(group=group, name=name, per=per, median=med, min=lo, max=hi, ref=ref))
        return med

    def show(self):
        base = {}
        for r in self.rows:
            if r["ref"] is None:
                base.setdefault(r["group"], r["median"])
        print(f"\n{'benchmark':<58} {'median':>11} {'min':>11} {'max':>11} {'ratio':>9}")
        group = None
        for r in self.rows:
            if r["group"] != group:
                group = r["group"]
                print(f"-- {group}")
            ref = base.get(r["group"]) if r["ref"] is None else r["ref"]
            ratio = "" if ref in (None, 0) else f"{ref / r['median']:8.1f}x"
            print(f"   {r['name'] + ' [' + r['per'] + ']':<55} {fmt(r['median']):>11} "
                  f"{fmt(r['min']):>11} {fmt(r['max']):>11} {ratio:>9}")


def fmt(seconds):
    for unit, scale in (("s", 1), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def sweep(table, n_designs, n_speeds, quick):
    from generated import whipple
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
              timeit(lambda: whipple.eigenvalues(P, v, out=eig_buf), repeat=5), npts, ref=t_np)
    table.add(group, "whipple.eigenvalues (C), new output array", "per point",
              timeit(lambda: whipple.eigenvalues(P, v), repeat=3), npts, ref=t_np)
    table.add(group, "whipple.is_stable (C), out= buffer reused", "per point",
              timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts, ref=t_np)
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
        print(f"(BicycleParameters not measured: {type(exc).__name__}: {exc})")

    # multi-core
    group2 = f"multi-core: whipple.eigenvalues, {npts} points"
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    t1 = table.add(group2, "eigenvalues, BIKEGEN_NUM_THREADS=1, out= reused", "per point",
                   timeit(lambda: whipple.eigenvalues(P, v, out=eig_buf), repeat=11), npts)
    ncpu = os.cpu_count() or 1
    os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
    table.add(group2, f"eigenvalues, BIKEGEN_NUM_THREADS={ncpu}, out= reused", "per point",
              timeit(lambda: whipple.eigenvalues(P, v, out=eig_buf), repeat=11), npts, ref=t1)
    table.add(group2, f"eigenvalues, BIKEGEN_NUM_THREADS={ncpu}, new output array", "per point",
              timeit(lambda: whipple.eigenvalues(P, v), repeat=3), npts, ref=t1)
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    t1s = table.add(group2, "is_stable, BIKEGEN_NUM_THREADS=1, out= reused", "per point",
                    timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts)
    os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
    table.add(group2, f"is_stable, BIKEGEN_NUM_THREADS={ncpu}, out= reused", "per point",
              timeit(lambda: whipple.is_stable(P, v, out=ok_buf), repeat=5), npts, ref=t1s)
    os.environ["BIKEGEN_NUM_THREADS"] = "1"

    # boundaries: locating them by an eigenvalue scan versus the closed form
    group3 = f"stability boundaries of {n_designs} designs"
    scan_v = np.linspace(0.0, 10.0, 1000)[None, :]

    def scan():
        maxre = whipple.eigenvalues(P, scan_v).real.max(axis=-1)
        return np.diff(np.sign(maxre), axis=-1) != 0
    t_scan = table.add(group3, "eigenvalue scan, 1000 speeds (C kernels)", "per design",
                       timeit(scan, repeat=3), n_designs)
    table.add(group3, "whipple.boundaries (closed form)", "per design",
              timeit(lambda: whipple.boundaries(P), repeat=5), n_designs, ref=t_scan)
    print(f"(time units: per point / per design; ratios: reference time / this time)")


def memory(table, npts):
    """Peak memory beyond the output array for a large is_stable and eigenvalues sweep."""
    from generated import whipple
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
        print(f"memory: {name} over {out.shape[0] * out.shape[1]:.3g} points: output "
              f"{out.nbytes / 2**20:.0f} MiB, peak beyond output {extra / 2**20:.1f} MiB, "
              f"{dt:.2f} s")
        del out


def derive_times():
    env = dict(os.environ, PYTHONHASHSEED="0")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "derive.codegen", "--check"], cwd=ROOT, env=env,
                   check=False, capture_output=True)
    cold = time.perf_counter() - t0
    subprocess.run(["make", "-s", "derive"], cwd=ROOT, env=env, check=False, capture_output=True)
    t0 = time.perf_counter()       # second run: nothing changed since the first
    subprocess.run(["make", "-s", "derive"], cwd=ROOT, env=env, check=False, capture_output=True)
    noop = time.perf_counter() - t0
    print(f"make derive: cold (full derivation and render) {cold:.1f} s; "
          f"no-op (nothing changed) {noop:.2f} s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    ap.add_argument("--no-derive", action="store_true")
    ap.add_argument("--json", help="also write the rows to this file")
    args = ap.parse_args(argv)
    from generated import whipple
    print(f"bikegen bench: backend {whipple.backend()}, {os.cpu_count()} CPUs, numpy {np.__version__}")
    table = Table()
    n = 200 if args.quick else 1000
    sweep(table, n, n, args.quick)
    extra = [m for m in ("nonlinear",) if (ROOT / "bench" / f"{m}.py").exists()]
    for name in extra:
        __import__(f"bench.{name}", fromlist=["run"]).run(table, args.quick)
    table.show()
    memory(table, 10**6 if args.quick else 10**7)
    if not args.no_derive:
        derive_times()
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(table.rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
