"""`make bench`, work-precision part: the time of one nonlinear Whipple simulation against its
error, for bikegen's integrators and for the pydy peer's, over tolerances 1e-3 ... 1e-12 (1e-12
so that every path reaches the accuracy 1e-10). Numbers only; nothing is asserted.

Cases (:data:`CASES`), the benchmark bicycle upright and straight at 5 m/s (rear wheel rate
u6 = -v / rR), 10 s, 101 equally spaced output times:

- the benchmark release of ``whipple_nonlinear.release``: roll rate 0.5 rad/s, no torques;
- a turn entry: the same release with a constant steer torque T7 = -0.23 N m over the whole run.
  The bicycle leans into a turn that tightens (a slow spiral): the roll passes 0.5 rad at about
  9.3 s and is 0.59 rad at 10 s, below the fall limit (60 deg), which the bench checks with
  the runtime's fall event on the reference run (a fall would be printed).

Error of a run: the largest absolute difference, over the 101 output times, of roll and steer
(rad) and of their rates (rad/s) from the reference solution (:func:`state_error`). The
reference is bikegen's rk45 at rtol = atol = 1e-13; it is checked against a second solution by
a different method and right-hand side, scipy's DOP853 at rtol = atol = 1e-13 on pydy's
right-hand side, and their agreement is printed (it bounds the smallest error that means
anything).

Paths, one simulation per timing, one thread (BIKEGEN_NUM_THREADS=1, OPENBLAS_NUM_THREADS=1 in
the environment of `make bench`):

- ours: every method of ``whipple_nonlinear.METHODS`` (rk45 and rk4 where that tuple does not
  exist yet) through ``whipple_nonlinear.simulate`` with the 101 output times. Adaptive methods
  take rtol = tol and atol = ATOL_FACTOR * tol. A fixed-step method (one that asks for ``dt``)
  gets the step dt = 0.1 s / n, n = ceil(0.1 s / (RK4_STEP_SCALE * tol ** (1/4))) (the output
  spacing divided evenly; the classical RK4's global error goes as dt^4, and the scale puts
  its error near tol on the benchmark release).
- pydy: the Cython right-hand side of bench/nonlinear.py (its build and cache) through
  scipy.integrate.odeint the way pydy's ``System.integrate`` calls it (``odeint(rhs, x0,
  times, args=(specifieds, constants), **solver_kwargs)``: here array arguments and
  rtol = tol, atol = ATOL_FACTOR * tol as keywords), and through ``solve_ivp`` with LSODA,
  DOP853 and RK45 (t_eval the 101 output times).

Beside each run's error: its right-hand-side evaluations, the largest constraint residuals over
its outputs (holonomic h(q), m; non-holonomic A(q) u, m/s, with the rear contact speeds u1, u2
of a pydy state solved from the rear contact rows, which pydy's model satisfies by
construction) and its energy drift (the largest |E(t) - E(0) - W(t)|, J, W = T7 (q7(t) - q7(0))
the steer torque's work). pydy integrates the pitch q5 from u5 and the dependent speeds u3, u5,
u8 as states (10 states), so its constraint residuals drift with the integration error; ours
re-solves the pitch and the dependent speeds at every evaluation.

Ratios: for each accuracy 1e-3 ... 1e-10 the time each path needs to reach it
(:func:`cost_at`: the cheapest measured run whose error is at or below it, or a log-log
interpolation of time in error between two runs at adjacent tolerances that bracket it; never an
extrapolation), then our fastest path against the fastest peer path. The goal row (state error
<= 1e-8 on the benchmark release in <= 1 ms) takes measured runs only.

Times: the CPU time of one simulation (every path is single-threaded: on an idle machine it is
the wall time; on the shared host it leaves out the time the neighbours held the CPU, which the
wall time of a long run always includes there), over ROUNDS interleaved rounds (every run once
per round, so that a noisy spell falls on every path alike); the table shows the median, min and
max, the ranking and the goals use the best (min) times, and a note gives the wall-clock times'
excess over them (a measure of the host's load during the run).
"""

import functools
import math
import os
import pathlib
import sys
import typing

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import nonlinear as _peer  # noqa: E402  (the pydy build, cache and state map)

# 1e-3 ... 1e-12: the 1e-3 ... 1e-11 and one more, so that every path's runs reach the
# accuracy 1e-10 (a tolerance of 1e-11 gives some peers an error of 2e-10)
TOLERANCES = tuple(10.0 ** -k for k in range(3, 13))
QUICK_TOLERANCES = (1e-3, 1e-6, 1e-9)
ACCURACIES = tuple(10.0 ** -k for k in range(3, 11))           # 1e-3 ... 1e-10
REFERENCE_TOL = 1e-13
OUTPUTS = 101
ATOL_FACTOR = 1.0
RK4_STEP_SCALE = 0.3         # s: dt = RK4_STEP_SCALE * tol ** (1/4) before dividing evenly
ROUNDS, QUICK_ROUNDS = 7, 1  # interleaved timing rounds (timed_rounds)
ODEINT_DEFAULT_TOL = 1.49012e-8     # scipy.integrate.odeint's rtol and atol when not given
RATIO_GOAL = 5.0             # our fastest path vs the fastest peer path, at every accuracy
GOAL_ERROR, GOAL_TIME = 1e-8, 1e-3
PEER_METHODS = ("odeint", "LSODA", "DOP853", "RK45")           # pydy + scipy paths
FALLBACK_METHODS = ("rk45", "rk4")
FIGURE = ROOT / "bench" / "workprecision.png"


class Case(typing.NamedTuple):
    key: str
    title: str
    speed: float             # m/s
    roll_rate: float         # rad/s
    steer_torque: float      # N m, constant over the run
    duration: float          # s


CASES = (
    Case("release", "benchmark release, 5 m/s, roll rate 0.5 rad/s", 5.0, 0.5, 0.0, 10.0),
    Case("turn", "turn entry, 5 m/s, roll rate 0.5 rad/s, steer torque -0.23 N m", 5.0, 0.5,
         -0.23, 10.0),
)


class Run(typing.NamedTuple):
    path: str
    tol: float
    setting: str             # what the tolerance became: "rtol 1e-06 atol 1e-06", "dt 2.5 ms"
    time: tuple              # (median, min, max) CPU s
    error: float             # rad, rad/s
    evaluations: int
    holonomic: float         # m
    nonholonomic: float      # m/s
    energy: float            # J
    fell: bool
    wall: tuple = (math.nan,) * 3        # (median, min, max) wall-clock s


# -- what the comparison computes -----------------------------------------------------------
def state_error(x, ref):
    """The largest absolute difference between two trajectories of (roll, steer, roll rate,
    steer rate) at the same output times, each (n, 4); inf when ``x`` has fewer rows (the run
    stopped) or is not finite."""
    x, ref = np.asarray(x, dtype=float), np.asarray(ref, dtype=float)
    if x.shape != ref.shape or not np.isfinite(x).all():
        return math.inf
    return float(np.max(np.abs(x - ref)))


def cost_at(points, accuracy, by=1):
    """The time a path needs for an error at or below ``accuracy``, from its measured points
    [(tol, error, (median, min, max))]: the least (by element ``by`` of the times: 1, the
    best) of the times of the runs that reach it and of the log-log interpolations (each of the
    three times, log time linear in log error) between runs at adjacent tolerances whose errors
    bracket it. Returns (times, how) or None when no run reaches it; ``how`` names the run(s)
    used."""
    pts = sorted(points, key=lambda pt: -pt[0])                # coarse to tight
    best = None
    for tol, err, times in pts:
        if err <= accuracy and (best is None or times[by] < best[0][by]):
            best = (tuple(times), f"tol {tol:.0e}")
    for (t0, e0, s0), (t1, e1, s1) in zip(pts, pts[1:]):
        if not (0 < min(e0, e1) and max(e0, e1) < math.inf):
            continue
        if (e0 - accuracy) * (e1 - accuracy) >= 0:             # not bracketing
            continue
        w = (math.log(accuracy) - math.log(e0)) / (math.log(e1) - math.log(e0))
        times = tuple(math.exp((1 - w) * math.log(a) + w * math.log(b)) for a, b in zip(s0, s1))
        if best is None or times[by] < best[0][by]:
            best = (times, f"tol {t0:.0e}..{t1:.0e}")
    return best


def fastest(paths, accuracy, by=1):
    """The fastest of ``paths`` ({name: points}) at ``accuracy`` (:func:`cost_at`):
    (times, name, how) or None."""
    best = None
    for name, points in paths.items():
        c = cost_at(points, accuracy, by)
        if c is not None and (best is None or c[0][by] < best[0][by]):
            best = (c[0], name, c[1])
    return best


def cheapest_measured(points, accuracy, by=1):
    """The cheapest measured run reaching ``accuracy``: (tol, error, times) or None."""
    ok = [pt for pt in points if pt[1] <= accuracy]
    return min(ok, key=lambda pt: pt[2][by]) if ok else None


def rk4_step(tol, spacing):
    """The fixed step for tolerance ``tol``: ``spacing`` (the output interval, s) divided
    evenly into steps no longer than RK4_STEP_SCALE * tol ** (1/4)."""
    return spacing / math.ceil(spacing / (RK4_STEP_SCALE * tol ** 0.25) - 1e-9)


# -- the runs ---------------------------------------------------------------------------------
def methods(wnl):
    """Our integrators: ``whipple_nonlinear.METHODS`` (or rk45, rk4 before it exists)."""
    return tuple(getattr(wnl, "METHODS", FALLBACK_METHODS))


def fixed_step(wnl, P, q0, method):
    """True when ``method`` takes a fixed step ``dt`` (simulate asks for it) rather than rtol and
    atol."""
    try:
        wnl.simulate(P, q0, [0.0, -1.0, 0.0], [0.0, 1e-3], method=method, rtol=1e-3, atol=1e-3)
    except ValueError as exc:
        if str(exc).startswith("dt:"):
            return True
        raise
    return False


def timed_rounds(fns, rounds):
    """CPU seconds per call of each of ``fns`` ({key: fn}) as (median, min, max) over
    ``rounds`` interleaved rounds (each round calls every fn once, after one warm-up call of
    each), and the wall-clock seconds the same way: (cpu, wall), each {key: (median, min, max)}.

    CPU time (time.process_time: every thread of this process) is what a single-thread run
    costs; on an idle machine it equals the wall time, on a shared host it leaves out the time
    other processes held the CPU (measured here under load: a 13 ms pydy run took 45 ms of wall
    time at best, a 1.4 ms run of ours 1.4 ms: short runs slip between the neighbours' time
    slices, long ones do not)."""
    import statistics
    import time
    for fn in fns.values():
        fn()
    cpu = {key: [] for key in fns}
    wall = {key: [] for key in fns}
    for _ in range(rounds):
        for key, fn in fns.items():
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            c1, t1 = time.process_time(), time.perf_counter()
            cpu[key].append(c1 - c0)
            wall[key].append(t1 - t0)
    stats = lambda ts: (statistics.median(ts), min(ts), max(ts))     # noqa: E731
    return ({key: stats(ts) for key, ts in cpu.items()},
            {key: stats(ts) for key, ts in wall.items()})


class Setup:
    """One case: the parameters, initial state, output times, reference and the pydy peer."""

    def __init__(self, wnl, case, pydy):
        self.wnl, self.case = wnl, case
        p = wnl.benchmark_parameters()
        self.P = wnl.parameters(p)
        self.q0 = wnl.configuration(self.P)
        self.ui0 = np.array([case.roll_rate, -case.speed / float(self.P["rR"]), 0.0])
        self.torques = np.array([0.0, 0.0, case.steer_torque])
        self.t = np.linspace(0.0, case.duration, OUTPUTS)
        self.pydy = pydy
        self.skipped = {}            # what could not be run: why
        if pydy is not None:
            rhs, meta = pydy
            mp = wnl.moore_parameters(p)
            self.pv = np.array([mp[name] for name in meta["constants"]])
            self.r = np.array([self.torques[("T4", "T6", "T7").index(name)]
                               for name in meta["specifieds"]])
            self.x0 = _peer._to_pydy(self.q0, wnl.dependent_speeds(self.P, self.q0, self.ui0))
        self.columns = [wnl.ROLL, wnl.STEER]          # q and u indices of roll, steer
        self.xcols = ([_peer.Q_OF_X.index(i) for i in self.columns]
                      + [4 + _peer.U_OF_X.index(i) for i in self.columns])

    # trajectories as (q (n, 8), u (n, 8))
    def ours(self, method, **options):
        tr = self.wnl.simulate(self.P, self.q0, self.ui0, self.t, torques=self.torques,
                               method=method, **options)
        return tr

    def pydy_run(self, method, rtol, atol):
        """(y (n, 10) at the output times, fewer rows when the integration failed; rhs
        evaluations)."""
        from scipy.integrate import odeint
        if method == "odeint":
            y, info = odeint(self.pydy[0], self.x0, self.t, args=(self.r, self.pv),
                             full_output=True, **_tolerances(rtol, atol))
            ok = info["message"] == "Integration successful."
            return (y if ok else y[:0]), int(info["nfe"][-1])
        sol = self.pydy_timed(method, rtol, atol)()
        return sol.y.T, int(sol.nfev)

    def _f(self, tt, y):
        # pydy returns one preallocated array for every call: copy it (solve_ivp keeps f)
        return self.pydy[0](np.ascontiguousarray(y), tt, self.r, self.pv).copy()

    def pydy_timed(self, method, rtol, atol):
        """The call to time. odeint as pydy's System.integrate(**solver_kwargs) makes it:
        odeint(rhs, x0, times, args=(specifieds, constants), **solver_kwargs), the tolerances
        (when given) as keywords; solve_ivp with the 101 output times as t_eval."""
        from scipy.integrate import odeint, solve_ivp
        rhs, kw = self.pydy[0], _tolerances(rtol, atol)
        if method == "odeint":
            return lambda: odeint(rhs, self.x0, self.t, args=(self.r, self.pv), **kw)
        return lambda: solve_ivp(self._f, (self.t[0], self.t[-1]), self.x0, method=method,
                                 t_eval=self.t, **kw)

    def pydy_state(self, y):
        """bikegen (q, u) of pydy states y (n, 10): q1, q2, q6, q8 zero (they do not enter),
        u1, u2 from the rear contact rows of A(q) u = 0."""
        n = y.shape[0]
        q = np.zeros((n, 8))
        q[:, _peer.Q_OF_X] = y[:, :4]
        u = np.zeros((n, 8))
        u[:, _peer.U_OF_X] = y[:, 4:]
        A = self.wnl.equations(self.P, q, u)["A"]
        u[:, :2] = np.linalg.solve(A[:, :2, :2], -(A[:, :2, 2:] @ u[:, 2:, None]))[..., 0]
        return q, u

    def signals(self, q, u):
        return np.column_stack([q[:, self.columns], u[:, self.columns]])

    def drifts(self, q, u):
        """(holonomic m, non-holonomic m/s, energy J) largest over the rows."""
        if q.shape[0] == 0:
            return (math.nan,) * 3
        h, _ = self.wnl.holonomic(self.P, q)
        a = self.wnl.nonholonomic(self.P, q, u)
        K, V = self.wnl.energy(self.P, q, u)
        work = self.case.steer_torque * (q[:, self.wnl.STEER] - q[0, self.wnl.STEER])
        e = K + V - work
        return (float(np.max(np.abs(h))), float(np.max(np.abs(a))),
                float(np.max(np.abs(e - e[0]))))


def _tolerances(rtol, atol):
    return {k: v for k, v in (("rtol", rtol), ("atol", atol)) if v is not None}


def _fmt_setting(rtol=None, atol=None, dt=None):
    if dt is not None:
        return f"dt {dt * 1e3:.3g} ms"
    return f"rtol {rtol:.0e} atol {atol:.0e}"


class Pending(typing.NamedTuple):
    """A run measured but not yet timed: ``call`` repeats it exactly."""
    path: str
    tol: float
    setting: str
    error: float
    evaluations: int
    drifts: tuple
    fell: bool
    call: typing.Callable


def measure(setup, tolerances, ref_signals, atol_factor=ATOL_FACTOR):
    """Every path at every tolerance, run once for its error, evaluations and drifts:
    [Pending]."""
    wnl = setup.wnl
    out = []
    spacing = float(setup.t[1] - setup.t[0])
    for method in methods(wnl):
        try:
            fixed = fixed_step(wnl, setup.P, setup.q0, method)
        except Exception as exc:    # a method this bench does not know how to call: say so
            setup.skipped[method] = f"{type(exc).__name__}: {exc}"
            continue
        for tol in tolerances:
            if fixed:
                opts = {"dt": rk4_step(tol, spacing)}
                setting = _fmt_setting(dt=opts["dt"])
            else:
                opts = {"rtol": tol, "atol": atol_factor * tol}
                setting = _fmt_setting(tol, atol_factor * tol)
            try:
                tr = setup.ours(method, **opts)
            except Exception as exc:     # e.g. a KernelError: the run is reported as failed
                setup.skipped[f"{method} at {setting}"] = f"{type(exc).__name__}: {exc}"
                continue
            err = (state_error(setup.signals(tr.q, tr.u), ref_signals) if tr.fall is None
                   else math.inf)
            out.append(Pending(f"ours {method}", tol, setting, err, tr.stats["evaluations"],
                               setup.drifts(tr.q, tr.u), tr.fall is not None,
                               functools.partial(setup.ours, method, **opts)))
    if setup.pydy is None:
        return out
    for method in PEER_METHODS:
        for tol in tolerances:
            rtol, atol = tol, atol_factor * tol
            y, nfev = setup.pydy_run(method, rtol, atol)
            ok = y.shape[0] == setup.t.size and np.isfinite(y).all()
            q, u = setup.pydy_state(y) if ok else (np.zeros((0, 8)),) * 2
            err = state_error(setup.signals(q, u), ref_signals) if ok else math.inf
            out.append(Pending(peer_name(method), tol, _fmt_setting(rtol, atol), err, nfev,
                               setup.drifts(q, u), False, setup.pydy_timed(method, rtol, atol)))
    return out


def peer_name(method):
    return f"pydy {method}" if method == "odeint" else f"pydy solve_ivp {method}"


def timed(pending, rounds):
    """{path: [Run]} of the pending runs timed in interleaved rounds."""
    times, wall = timed_rounds({k: pd.call for k, pd in enumerate(pending)}, rounds)
    runs = {}
    for k, pd in enumerate(pending):
        runs.setdefault(pd.path, []).append(Run(pd.path, pd.tol, pd.setting, times[k], pd.error,
                                                pd.evaluations, *pd.drifts, pd.fell, wall[k]))
    return runs


def atol_study(setup, tolerances, ref_signals, factors=(1.0, 1e-1, 1e-2, 1e-3)):
    """For each adaptive path, its right-hand-side evaluations at each accuracy with
    atol = f * rtol for each factor f (counts, not times: free of the host's noise): a note."""
    counts = {}
    for f in factors:
        for pd in measure(setup, tolerances, ref_signals, atol_factor=f):
            if pd.setting.startswith("rtol"):
                counts.setdefault(pd.path, {}).setdefault(f, []).append(
                    (pd.tol, pd.error, (pd.evaluations,) * 3))
    parts = []
    for path, by in counts.items():
        cells = []
        for f in factors:
            ratios = []
            for acc in ACCURACIES:
                base, other = cost_at(by[factors[0]], acc), cost_at(by[f], acc)
                if base is not None and other is not None:
                    ratios.append(other[0][0] / base[0][0])
            cells.append(f"{f:g}: {np.median(ratios):.2f}" if ratios else f"{f:g}: -")
        reach = [f for f in factors if cost_at(by[f], ACCURACIES[-1]) is not None]
        parts.append(f"{path} ({', '.join(cells)}; reaching {ACCURACIES[-1]:g} with "
                     f"{'/'.join(f'{f:g}' for f in reach) or 'none'})")
    return (f"work-precision, atol study ({setup.case.title}; rtol = tol, atol = f tol): the "
            f"median over the accuracies {ACCURACIES[0]:g} ... {ACCURACIES[-1]:g} of each "
            f"path's rhs evaluations to reach an accuracy with factor f, relative to f = "
            f"{factors[0]:g} (below 1: f is cheaper): " + "; ".join(parts))


def reference(setup):
    """(reference signals (101, 4), agreement with the second solution or None, note)."""
    wnl = setup.wnl
    tr = setup.ours("rk45", rtol=REFERENCE_TOL, atol=REFERENCE_TOL)
    sig = setup.signals(tr.q, tr.u)
    peak = np.abs(sig).max(axis=0)
    text = (f"{setup.case.title}: reference bikegen rk45 rtol = atol = {REFERENCE_TOL:g} "
            f"({tr.stats['evaluations']} rhs evaluations); "
            + (f"it FALLS ({tr.fall.describe()}); " if tr.fall is not None else "no fall; ")
            + f"largest |roll| {peak[0]:.3f} rad, |steer| {peak[1]:.3f} rad, |roll rate| "
              f"{peak[2]:.3f} rad/s, |steer rate| {peak[3]:.3f} rad/s")
    agree = None
    if setup.pydy is not None:
        y, nfev = setup.pydy_run("DOP853", REFERENCE_TOL, REFERENCE_TOL)
        if y.shape[0] == setup.t.size:
            q, u = setup.pydy_state(y)
            agree = state_error(setup.signals(q, u), sig)
            text += (f"; check: pydy rhs + scipy DOP853 rtol = atol = {REFERENCE_TOL:g} "
                     f"({nfev} evaluations) agrees to {agree:.1e} (state error)")
        else:
            text += "; check: pydy + DOP853 failed"
    del wnl
    return sig, agree, text


# -- the report -------------------------------------------------------------------------------
def _points(runs):
    return {name: [(r.tol, r.error, r.time) for r in rs] for name, rs in runs.items()}


def report(table, case, runs, agree):
    """Rows of the table (a group per case), the accuracy ratios and the goal row. Returns
    [(accuracy, ours (times, path, how) or None, peer (...) or None)]."""
    group = _group(case)
    for name, rs in runs.items():
        for r in rs:
            fell = "; FELL" if r.fell else ""
            table.add(group, f"{name}, tol {r.tol:.0e} ({r.setting}): error {r.error:.1e}, "
                      f"{r.evaluations} rhs, drift h {r.holonomic:.0e} m, A u "
                      f"{r.nonholonomic:.0e} m/s, E {r.energy:.0e} J{fell}", "per simulation",
                      r.time, 1, ref=0)
    pts = _points(runs)
    ours = {k: v for k, v in pts.items() if k.startswith("ours")}
    peers = {k: v for k, v in pts.items() if not k.startswith("ours")}
    g2 = f"work-precision ratios: {case.title}: our fastest path vs the fastest peer path"
    summary = []
    for acc in ACCURACIES:
        a = fastest(ours, acc)
        b = fastest(peers, acc) if peers else None
        summary.append((acc, a, b))
        if a is None:
            table.note(f"work-precision, {case.key}: accuracy {acc:g}: no run of ours reaches it")
        elif b is None:
            why = "no peer run reaches it" if peers else "pydy not measured"
            table.add(g2, f"accuracy {acc:.0e}: {a[1]} ({a[2]}); {why}", "per simulation",
                      a[0], 1, ref=0)
        else:
            table.add(g2, f"accuracy {acc:.0e}: {a[1]} ({a[2]}) vs {b[1]} ({b[2]}, "
                      f"{_ms(b[0][0])} median, {_ms(b[0][1])} best)", "per simulation", a[0], 1,
                      ref=b[0][0], goal=("best-ratio", RATIO_GOAL, b[0][1] / a[0][1]))
    if case.key == "release":
        best = None
        for name, points in ours.items():
            c = cheapest_measured(points, GOAL_ERROR)
            if c is not None and (best is None or c[2][1] < best[1][2][1]):
                best = (name, c)
        label = (f"{case.duration:g} s benchmark release, state error <= {GOAL_ERROR:g}: time "
                 "per simulation")
        if best is None:
            table.note(f"work-precision: {label}: no run of ours reaches it (goal <= "
                       f"{_ms(GOAL_TIME)}: MISSED)")
        else:
            name, (tol, err, times) = best
            table.add(g2, f"{label} ({name}, tol {tol:.0e}, error {err:.1e}; the cheapest "
                      "measured run)", "per simulation", times, 1, ref=0,
                      goal=("time", GOAL_TIME))
    return summary


def _group(case):
    return (f"work-precision: {case.title}, {case.duration:g} s, {OUTPUTS} outputs, 1 thread, "
            "CPU time")


def _ms(seconds):
    return f"{seconds * 1e3:.3g} ms"


def figure(results, path, quick):
    """Best time against error, log-log, a line per path (a point per tolerance), a panel per
    case; the reference check's agreement as a dotted line, the goal as a star."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(results), figsize=(6.2 * len(results), 5.0), squeeze=False)
    styles = {}
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (case, runs, agree, default) in zip(axes[0], results):
        for name, rs in runs.items():
            if name not in styles:
                styles[name] = (palette[len(styles) % len(palette)],
                                "-" if name.startswith("ours") else "--",
                                "o" if name.startswith("ours") else "s")
            color, ls, marker = styles[name]
            ok = [r for r in rs if math.isfinite(r.error) and r.error > 0]
            ax.plot([r.error for r in ok], [r.time[1] for r in ok], ls=ls, marker=marker,
                    color=color, ms=4, label=name)
        if agree is not None and agree > 0:
            ax.axvline(agree, color="0.6", lw=0.8, ls=":")
            ax.annotate("reference check", (agree, 0.02), xycoords=("data", "axes fraction"),
                        rotation=90, fontsize=7, color="0.4", ha="right", va="bottom")
        if default is not None:
            ax.plot([default.error], [default.time[1]], marker="x", ms=9, color="k", ls="none",
                    label="pydy System.integrate, odeint's default tolerances")
        if case.key == "release":
            ax.plot([GOAL_ERROR], [GOAL_TIME], marker="*", ms=12, color="k", ls="none",
                    label=f"goal: error {GOAL_ERROR:g} in {GOAL_TIME * 1e3:g} ms")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.invert_xaxis()
        ax.set_xlabel("state error: max |roll, steer| (rad), |their rates| (rad/s)")
        ax.set_ylabel("CPU time per simulation, best of the rounds (s)")
        ax.set_title(case.title + (" (quick run)" if quick else ""), fontsize=9)
        ax.grid(True, which="major", lw=0.4, alpha=0.5)
        ax.legend(fontsize=7)
    tols = [r.tol for rs in results[0][1].values() for r in rs]
    fig.suptitle(f"Work-precision, nonlinear Whipple bicycle, {results[0][0].duration:g} s, "
                 f"{OUTPUTS} outputs, one thread (tolerances {max(tols):g} ... {min(tols):g})",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _load_pydy(quick):
    """(rhs, meta) of the cached CRAMER build (built if missing), or (None, why)."""
    try:
        import pydy  # noqa: F401
        _, why = _peer._ensure_built(["cramer"], _peer.PYDY_QUICK_TIMEOUT if quick else None)
        if why is not None:
            return None, why
        return _peer._load("cramer"), None
    except Exception as exc:       # pydy / Cython missing or API differs: say so
        return None, f"pydy not measured: {type(exc).__name__}: {exc}"


def run(table, quick, figure_path=FIGURE):
    """The work-precision part of make bench (one thread); ``figure_path`` '' or None: no
    figure."""
    from bikegen import whipple_nonlinear as wnl
    from bench.run import one_thread
    with one_thread():
        return _run(table, quick, wnl, figure_path)


def _run(table, quick, wnl, figure_path):
    if os.environ.get("OPENBLAS_NUM_THREADS") != "1":
        table.note("work-precision: OPENBLAS_NUM_THREADS is not 1 (set it before numpy loads, "
                   "as make bench does); pydy's numpy.linalg.solve may use several threads")
    pydy, why = _load_pydy(quick)
    if why is not None:
        table.note(why)
    tolerances = QUICK_TOLERANCES if quick else TOLERANCES
    rounds = QUICK_ROUNDS if quick else ROUNDS
    results = []
    for case in CASES:
        setup = Setup(wnl, case, pydy)
        sig, agree, text = reference(setup)
        table.note(f"work-precision, {text}")
        pending = measure(setup, tolerances, sig)
        default = default_run = None
        if case.key == "release" and pydy is not None:
            # pydy's System.integrate as a user runs it: odeint at its default tolerances
            y, nfev = setup.pydy_run("odeint", None, None)
            q, u = setup.pydy_state(y)
            default = Pending("pydy odeint, default tolerances", ODEINT_DEFAULT_TOL,
                              "rtol = atol = 1.49012e-8, odeint's default", state_error(
                                  setup.signals(q, u), sig), nfev, setup.drifts(q, u), False,
                              setup.pydy_timed("odeint", None, None))
        runs = timed(pending + ([default] if default else []), rounds)
        if default is not None:
            r = default_run = runs.pop(default.path)[0]
            table.add(_group(case), f"{r.path} ({r.setting}): error {r.error:.1e}, "
                      f"{r.evaluations} rhs, drift h {r.holonomic:.0e} m, A u "
                      f"{r.nonholonomic:.0e} m/s, E {r.energy:.0e} J", "per simulation",
                      r.time, 1, ref=0)
        if not quick and case.key == "release":
            table.note(atol_study(setup, tolerances, sig))
        for what, why in setup.skipped.items():
            table.note(f"work-precision, {case.key}: ours {what} not measured: {why}")
        results.append((case, runs, agree, default_run))
    for case, runs, agree, _ in results:
        summary = report(table, case, runs, agree)
        table.note(summary_note(case, summary, agree))
    slow = [r.wall[1] / r.time[1] for _, runs, _, _ in results for rs in runs.values()
            for r in rs if r.time[1] > 0]
    table.note(f"work-precision: the host's load during the timing: best wall-clock time / best "
               f"CPU time of the same run, median {np.median(slow):.2f}, largest "
               f"{max(slow):.2f} (1.00 on an idle machine)" if slow else
               "work-precision: no run timed")
    table.note(f"work-precision: each time is the CPU time of one simulation; median, min and "
               f"max over {rounds} interleaved rounds (every run once per round, after one warm-up "
               f"call each); adaptive paths rtol = tol, atol = {ATOL_FACTOR:g} tol; fixed-step "
               f"paths dt = 0.1 s / ceil(0.1 s / ({RK4_STEP_SCALE:g} s tol^(1/4))); ratio rows: "
               "the fastest peer path's time over our fastest path's at the accuracy, each "
               "path's time there the cheapest run reaching it or a log-log interpolation "
               "between its runs at the two adjacent tolerances around it; the paths are ranked "
               "and the goal judged on the best times (the median column and ratio shown too)")
    if figure_path:
        try:
            figure(results, figure_path, quick)
            table.note(f"work-precision figure: {pathlib.Path(figure_path).name}")
        except ImportError as exc:
            table.note(f"work-precision figure not drawn: {exc}")
    return results


def summary_note(case, summary, agree):
    """One line per case for the report: accuracy -> our best time, the best peer time and
    path (best times)."""
    cells = []
    for acc, a, b in summary:
        ours = "-" if a is None else f"{_ms(a[0][1])} {a[1].split()[-1]}"
        peer = "-" if b is None else f"{_ms(b[0][1])} {b[1]}"
        ratio = "" if a is None or b is None else f" ({b[0][1] / a[0][1]:.2f}x)"
        cells.append(f"{acc:.0e}: ours {ours} vs {peer}{ratio}")
    check = "" if agree is None else f"; reference check agreement {agree:.1e}"
    return f"work-precision summary, {case.key} (best times){check}: " + "; ".join(cells)


def main(argv=None):
    import argparse
    from bench.run import Table
    ap = argparse.ArgumentParser(description="the work-precision part of make bench alone")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--figure", default=str(FIGURE), help="'' for none")
    args = ap.parse_args(argv)
    table = Table()
    run(table, args.quick, args.figure or None)
    table.show()
    return 0


if __name__ == "__main__":
    sys.exit(main())
