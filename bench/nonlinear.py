"""`make bench`, nonlinear part: bikegen's nonlinear Whipple kernels (whipple_nonlinear) against
a pydy model of the same bicycle, in the same run on the same states. Numbers only.

Peer: the Carvallo-Whipple bicycle written with sympy.physics.mechanics and pydy's public API the
way pydy's Carvallo-Whipple example does it (Moore's coordinates and parameters; KanesMethod with
q5 dependent through the holonomic constraint, u3, u5, u8 dependent through the three velocity
constraints of the front contact, the rear contact built in by giving it zero velocity; then
pydy.system.System and generate_ode_function with generator='cython'), with the benchmark
parameters converted by ``whipple_nonlinear.moore_parameters``. Its right-hand side is pydy's
generated function rhs(x, t, r, p) (one state per call; M and F in Cython, numpy.linalg.solve in
Python), called from Python; integrated by scipy.integrate.solve_ivp.

One deviation from the example, measured: KanesMethod(..., constraint_solver='CRAMER'). With the
default symbolic LU solve of the velocity constraints (the example as written) the generated
right-hand side is wrong by O(1) in double precision at generic states (LU pivots on entries that
are zero only in exact arithmetic, e.g. d(front contact speed along A.z)/du3 and /du6, so
0/0-like cancellations appear; the same expressions evaluated with 30-digit mpmath agree with
bikegen to 1e-15). The LU variant is built too and only cross-checked, so the output shows it.

State mapping (no sign conversions needed: both use Moore's frames N, A, B, C, D, E, F with
u_i = dq_i/dt for i = 3, 4, 5, 7 and the wheel rates u6 = rate of D about C.y, u8 = rate of F
about E.y, negative when rolling forward; torques T4 on C about A.x, T6 on D about C.y and T7 on
E about C.z, each reacted by the rear frame (T4 by the ground)):

    pydy x    = (q3, q4, q7, q5, u4, u6, u7, u3, u5, u8)        (kane.q[:] + kane.u[:])
    bikegen   = (q[2], q[3], q[6], q[4], u[3], u[5], u[6], u[2], u[4], u[7])
    pydy x'   <-> (qdot[2], qdot[3], qdot[6], qdot[4], udot[3], udot[5], udot[6], udot[2],
                   udot[4], udot[7])  of whipple_nonlinear.state_derivatives

q1, q2 (rear contact position), q6, q8 (wheel angles) and u1, u2 do not appear in the pydy model
(ignorable). pydy's state carries the dependent speeds u3, u5, u8; they are set from
whipple_nonlinear.dependent_speeds (the same five constraints). pydy's pitch q5 is integrated from
u5 and drifts off the holonomic constraint (pydy does not enforce it; bikegen re-solves q5 at
every evaluation) -- the simulation block prints that drift.

The pydy build (derivation + cse + C + Cython compile, ~15 s) is cached in build/bench-pydy/,
keyed by the model's source and the sympy / pydy / Cython / numpy versions; it runs in a child
process (``python -m bench.nonlinear --build-pydy``), which in --quick mode is stopped after
PYDY_QUICK_TIMEOUT s (pydy then skipped, said in the output). Delete build/bench-pydy/ to
re-measure the derivation and compile times.
"""

import datetime
import hashlib
import importlib
import inspect
import json
import os
import pathlib
import platform
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

CACHE = ROOT / "build" / "bench-pydy"
PYDY_QUICK_TIMEOUT = 180.0
VARIANTS = {"cramer": "CRAMER", "lu": "LU"}     # KanesMethod constraint_solver
# bikegen indices of pydy's state x = (q3, q4, q7, q5 | u4, u6, u7, u3, u5, u8)
Q_OF_X = (2, 3, 6, 4)
U_OF_X = (3, 5, 6, 2, 4, 7)
RTOL, ATOL, DURATION = 1e-9, 1e-12, 10.0


def _timeit():
    from bench.run import timeit
    return timeit


# -- the pydy model ---------------------------------------------------------------------------
def _pydy_model(constraint_solver="CRAMER"):
    """The Carvallo-Whipple bicycle with sympy.physics.mechanics, Moore's (2012) coordinates and
    parameters, three dependent speeds (u3, u5, u8) and the pitch q5 dependent. Returns the
    KanesMethod object (equations formed)."""
    import sympy as sm
    import sympy.physics.mechanics as mech

    q3, q4, q5, q7 = mech.dynamicsymbols("q3 q4 q5 q7")        # yaw, roll, pitch, steer
    u3, u4, u5, u6, u7, u8 = mech.dynamicsymbols("u3:9")
    T4, T6, T7 = mech.dynamicsymbols("T4 T6 T7")               # roll, rear wheel, steer torques
    rf, rr, d1, d2, d3, g = sm.symbols("rf rr d1 d2 d3 g")
    l1, l2, l3, l4 = sm.symbols("l1:5")
    m_c, m_d, m_e, m_f = sm.symbols("mc md me mf")
    ic11, ic22, ic33, ic31 = sm.symbols("ic11 ic22 ic33 ic31")
    ie11, ie22, ie33, ie31 = sm.symbols("ie11 ie22 ie33 ie31")
    id11, id22, if11, if22 = sm.symbols("id11 id22 if11 if22")

    # frames: yaw A, roll B, rear frame C (pitch), front frame E (steer about C.z), wheels D, F
    N = mech.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q3, N.z))
    B = A.orientnew("B", "Axis", (q4, A.x))
    C = B.orientnew("C", "Axis", (q5, B.y))
    E = C.orientnew("E", "Axis", (q7, C.z))
    D, F = mech.ReferenceFrame("D"), mech.ReferenceFrame("F")   # wheel angles are ignorable
    for frame, parent, rate, axis in ((A, N, u3, N.z), (B, A, u4, A.x), (C, B, u5, B.y),
                                      (E, C, u7, C.z), (D, C, u6, C.y), (F, E, u8, E.y)):
        frame.set_ang_vel(parent, rate * axis)

    # points; the rear contact's material point is at rest (rolling), so it is the origin here
    rear_contact = mech.Point("rear_contact")
    rear_contact.set_vel(N, 0)
    rear_hub = rear_contact.locatenew("rear_hub", -rr * B.z)
    rear_hub.v2pt_theory(rear_contact, N, D)
    rear_cm = rear_hub.locatenew("rear_cm", l1 * C.x + l2 * C.z)
    rear_cm.v2pt_theory(rear_hub, N, C)
    steer_pt = rear_hub.locatenew("steer_pt", d1 * C.x)
    steer_pt.v2pt_theory(rear_hub, N, C)
    front_hub = steer_pt.locatenew("front_hub", d3 * E.x + d2 * E.z)
    front_hub.v2pt_theory(steer_pt, N, E)
    front_cm = front_hub.locatenew("front_cm", l3 * E.x + l4 * E.z)
    front_cm.v2pt_theory(front_hub, N, E)
    to_ground = E.y.cross(A.z.cross(E.y)).normalize()         # in the wheel plane, downwards
    front_contact = front_hub.locatenew("front_contact", rf * to_ground)
    front_contact.v2pt_theory(front_hub, N, F)

    holonomic = front_contact.pos_from(rear_contact).dot(A.z)
    nonholonomic = [front_contact.vel(N).dot(axis) for axis in (A.x, A.y, A.z)]

    bodies = [
        mech.RigidBody("rear_frame", rear_cm, C, m_c,
                       (mech.inertia(C, ic11, ic22, ic33, 0, 0, ic31), rear_cm)),
        mech.RigidBody("rear_wheel", rear_hub, D, m_d,
                       (mech.inertia(C, id11, id22, id11), rear_hub)),
        mech.RigidBody("front_frame", front_cm, E, m_e,
                       (mech.inertia(E, ie11, ie22, ie33, 0, 0, ie31), front_cm)),
        mech.RigidBody("front_wheel", front_hub, F, m_f,
                       (mech.inertia(E, if11, if22, if11), front_hub)),
    ]
    loads = [(body.masscenter, body.mass * g * A.z) for body in bodies]      # z is down
    loads += [(C, T4 * A.x - T6 * C.y - T7 * C.z), (D, T6 * C.y), (E, T7 * C.z)]

    kane = mech.KanesMethod(
        N, q_ind=[q3, q4, q7], u_ind=[u4, u6, u7],
        kd_eqs=[q3.diff() - u3, q4.diff() - u4, q5.diff() - u5, q7.diff() - u7],
        q_dependent=[q5], configuration_constraints=[holonomic],
        u_dependent=[u3, u5, u8], velocity_constraints=nonholonomic,
        constraint_solver=constraint_solver)
    kane.kanes_equations(bodies, loads)
    return kane


def _versions():
    import Cython
    import pydy
    import sympy
    return {"sympy": sympy.__version__, "pydy": pydy.__version__, "Cython": Cython.__version__,
            "numpy": np.__version__, "python": platform.python_version()}


def _key(variant):
    text = json.dumps([inspect.getsource(_pydy_model), variant, _versions()], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _meta_path(variant):
    return CACHE / f"{variant}.json"


def _cached(variant):
    """The cache record of ``variant`` if it is current and its module is present, else None."""
    path = _meta_path(variant)
    if not path.exists():
        return None
    try:
        meta = json.loads(path.read_text())
    except ValueError:
        return None
    d = CACHE / meta.get("dir", "?")
    if meta.get("key") != _key(variant) or not any(d.glob(meta.get("module", "?") + ".*")):
        return None
    return meta


def _build(variant):
    """Derive and compile ``variant`` with pydy (System + generate_ode_function, Cython) and
    write its cache record. Runs in the child process."""
    from pydy.codegen.ode_function_generators import CythonODEFunctionGenerator
    from pydy.system import System

    key = _key(variant)
    sub = f"{variant}-{key}"
    for old in CACHE.glob(f"{variant}-*"):
        if old.name != sub and old.is_dir():
            shutil.rmtree(old)
    record = {}

    class Recording(CythonODEFunctionGenerator):
        """pydy's Cython generator, noting the argument order and the compiled module's name."""

        def generate(self):
            record["constants"] = [str(c) for c in self.constants]
            record["specifieds"] = [str(s.func) for s in self.specifieds]
            record["coordinates"] = [str(c.func) for c in self.coordinates]
            record["speeds"] = [str(s.func) for s in self.speeds]
            return super().generate()

        def _cythonize(self, outputs, inputs):
            fn = super()._cythonize(outputs, inputs)
            record["module"] = fn.__module__
            return fn

    t0 = time.perf_counter()
    kane = _pydy_model(VARIANTS[variant])
    t_derive = time.perf_counter() - t0
    t0 = time.perf_counter()
    system = System(kane)
    system.generate_ode_function(generator=Recording, prefix=f"bikegen_bench_{variant}",
                                 tmp_dir=str(CACHE / sub), constants_arg_type="array",
                                 specifieds_arg_type="array")
    t_generate = time.perf_counter() - t0
    record.update(key=key, dir=sub, variant=variant, versions=_versions(), derive_s=t_derive,
                  generate_s=t_generate, mass_matrix_shape=list(kane.mass_matrix.shape),
                  built=datetime.datetime.now().isoformat(timespec="seconds"))
    _meta_path(variant).write_text(json.dumps(record, indent=1))
    print(f"built pydy {variant}: derive {t_derive:.1f} s, generate + compile {t_generate:.1f} s")


def _ensure_built(variants, timeout):
    """Build the missing variants in a child process. Returns (built_now, note): note is None
    on success, else why pydy is not measured."""
    missing = [v for v in variants if _cached(v) is None]
    if not missing:
        return [], None
    CACHE.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "bench.nonlinear", "--build-pydy", *missing]
    print(f"(building the pydy model{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
          f"in {CACHE.relative_to(ROOT)}/; cached for later runs)", flush=True)
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)          # the child and its compiler processes
        proc.communicate()
        return missing, (f"pydy skipped in --quick mode: deriving and compiling took more than "
                         f"{timeout:.0f} s; run `make bench` without --quick once to cache it")
    if proc.returncode != 0:
        tail = "\n".join(out.strip().splitlines()[-8:])
        return missing, f"pydy not measured: its build failed:\n{tail}"
    return missing, None


def _load(variant):
    """pydy's rhs(x, t, r, p) for the cached build of ``variant``, made by pydy's
    generate_ode_function with the Cython generator bound to the cached compiled module (the
    symbolic matrices are only needed to generate that module; pydy's wrapper needs their shapes
    only). Returns (rhs, meta)."""
    import sympy as sm
    import sympy.physics.mechanics as mech
    from pydy.codegen.ode_function_generators import (CythonODEFunctionGenerator,
                                                      generate_ode_function)
    meta = _cached(variant)
    path = str(CACHE / meta["dir"])
    if path not in sys.path:
        sys.path.append(path)
    module = importlib.import_module(meta["module"])

    class Cached(CythonODEFunctionGenerator):
        def _cythonize(self, outputs, inputs):
            return module.eval

    n_u = len(meta["speeds"])
    rhs = generate_ode_function(
        sm.zeros(n_u, 1), [mech.dynamicsymbols(n) for n in meta["coordinates"]],
        [mech.dynamicsymbols(n) for n in meta["speeds"]], [sm.Symbol(n) for n in meta["constants"]],
        mass_matrix=sm.zeros(n_u, n_u),
        coordinate_derivatives=sm.zeros(len(meta["coordinates"]), 1),
        specifieds=[mech.dynamicsymbols(n) for n in meta["specifieds"]], generator=Cached,
        constants_arg_type="array", specifieds_arg_type="array")
    return rhs, meta


# -- the states -------------------------------------------------------------------------------
def _states(wnl, P, p, n, seed=7):
    """n random near-upright states of the benchmark bicycle: yaw in [-pi, pi], roll within
    +-0.2 rad, steer within +-0.3 rad, pitch on the ground, roll and steer rates within +-1
    rad/s, rear contact speed 1..10 m/s forward; q1, q2, q6, q8 random (they do not enter)."""
    rng = np.random.default_rng(seed)
    q = np.empty((n, 8))
    q[:, 0:2] = rng.uniform(-10.0, 10.0, (n, 2))
    q[:, 2] = rng.uniform(-np.pi, np.pi, n)
    q[:, 3] = rng.uniform(-0.2, 0.2, n)
    q[:, 5] = rng.uniform(0.0, 2 * np.pi, n)
    q[:, 6] = rng.uniform(-0.3, 0.3, n)
    q[:, 7] = rng.uniform(0.0, 2 * np.pi, n)
    q[:, 4] = wnl.pitch(P, q[:, 3], q[:, 6])
    ui = np.column_stack([rng.uniform(-1.0, 1.0, n), -rng.uniform(1.0, 10.0, n) / p["rR"],
                          rng.uniform(-1.0, 1.0, n)])
    return q, ui


def _to_pydy(q, u):
    """pydy states (..., 10) from bikegen q (..., 8) and all eight speeds u (..., 8)."""
    return np.ascontiguousarray(np.concatenate([q[..., Q_OF_X], u[..., U_OF_X]], axis=-1))


def _from_ours(qdot, udot):
    return np.concatenate([qdot[..., Q_OF_X], udot[..., U_OF_X]], axis=-1)


def _cross_check(wnl, P, rhs, pv, order, q, ui, torques):
    """Per state, max |x'_pydy - x'_ours| (inf where pydy's x' is not finite), and max |x'_ours|
    over the states."""
    qd, ud = wnl.state_derivatives(P, q, ui, torques)
    x = _to_pydy(q, qd)
    ours = _from_ours(qd, ud)
    errs = []
    for k in range(q.shape[0]):
        r = np.array([torques[k][("T4", "T6", "T7").index(name)] for name in order])
        with np.errstate(all="ignore"):
            d = np.max(np.abs(rhs(x[k], 0.0, r, pv) - ours[k]))
        errs.append(float(d) if np.isfinite(d) else np.inf)
    return np.array(errs), float(np.max(np.abs(ours)))


def _ref(t):
    """Table ref: a pydy time, or 0 (no ratio) when pydy was not measured."""
    return 0 if t is None else t


# -- the benchmark ------------------------------------------------------------------------------
def run(table, quick):
    from bikegen import whipple_nonlinear as wnl
    timeit = _timeit()
    from bench.run import one_thread
    with one_thread():
        _run(table, quick, wnl, timeit)


def _run(table, quick, wnl, timeit):
    notes = []
    p = wnl.benchmark_parameters()
    P = wnl.parameters(p)
    n = 10**4 if quick else 10**5
    q, ui = _states(wnl, P, p, n)
    u = wnl.dependent_speeds(P, q, ui)
    backend = wnl.backend()

    # pydy: build (or load) the two variants
    pydy = {}
    try:
        import pydy as _  # noqa: F401
        built_now, why = _ensure_built(list(VARIANTS), PYDY_QUICK_TIMEOUT if quick else None)
        if why is not None:
            notes.append(why)
        else:
            for variant in VARIANTS:
                t0 = time.perf_counter()
                rhs, meta = _load(variant)
                pydy[variant] = (rhs, meta, time.perf_counter() - t0, variant in built_now)
    except Exception as exc:       # pydy / Cython missing or API differs: say so
        notes.append(f"pydy not measured: {type(exc).__name__}: {exc}")
        pydy = {}

    mp = wnl.moore_parameters(p)
    if pydy:
        rhs, meta, t_load, fresh = pydy["cramer"]
        pv = np.array([mp[name] for name in meta["constants"]])
        r0 = np.zeros(len(meta["specifieds"]))
        g0 = "pydy model of the benchmark bicycle: one-off costs (build/bench-pydy/)"
        when = "" if fresh else f" (cached {meta['built'][:10]})"
        table.add(g0, f"sympy KanesMethod derivation{when}", "per model",
                  (meta["derive_s"],) * 3, 1, ref=0)
        table.add(g0, f"pydy generate_ode_function cython{when}", "per model",
                  (meta["generate_s"],) * 3, 1, ref=0)
        table.add(g0, "import pydy, load the cached rhs (this run)", "per model",
                  (t_load,) * 3, 1, ref=0)
        lu = pydy["lu"][1]
        notes.append(f"pydy build times: CRAMER variant derivation {meta['derive_s']:.1f} s, "
                     f"generate + Cython compile {meta['generate_s']:.1f} s; LU variant (the "
                     f"example as written) {lu['derive_s']:.1f} s + {lu['generate_s']:.1f} s"
                     f"{'' if fresh else '; recorded when built on ' + meta['built']}")

    # 1, 2: the right-hand side per state
    g1 = f"nonlinear Whipple RHS, benchmark bicycle, {n} states, 1 thread"
    Q0, U0 = np.ascontiguousarray(q[0]), np.ascontiguousarray(ui[0])
    t_loop = t_single = None
    if pydy:
        X = _to_pydy(q, u)
        x0 = X[0]

        def pydy_loop():
            for x in X:
                rhs(x, 0.0, r0, pv)
        t_loop = table.add(g1, "pydy rhs (cython), Python loop over the states", "per state",
                           timeit(pydy_loop, repeat=3), n)
        t_single = table.add(g1, "pydy rhs (cython), single call", "per call",
                             timeit(lambda: rhs(x0, 0.0, r0, pv), repeat=5, number=2000), 1)
    t_batch = table.add(g1, f"whipple_nonlinear.state_derivatives, batched ({backend})",
                        "per state", timeit(lambda: wnl.state_derivatives(P, q, ui), repeat=5),
                        n, ref=_ref(t_loop), goal=("ratio", 5) if t_loop else None)
    ncpu = os.cpu_count() or 1
    if backend == "c" and ncpu > 1:
        os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
        table.add(g1, f"state_derivatives, batched, BIKEGEN_NUM_THREADS={ncpu} (ratio: vs 1 "
                  "thread)", "per state", timeit(lambda: wnl.state_derivatives(P, q, ui),
                                                 repeat=5), n, ref=t_batch)
        os.environ["BIKEGEN_NUM_THREADS"] = "1"
    table.add(g1, f"state_derivatives, single call, parameters(p) ({backend})", "per call",
              timeit(lambda: wnl.state_derivatives(P, Q0, U0), repeat=5, number=2000), 1,
              ref=_ref(t_single), goal=("time", 20e-6))
    if backend == "c":
        fast = wnl.rhs(P)
        table.add(g1, "whipple_nonlinear.rhs(p), single call (C)", "per call",
                  timeit(lambda: fast(Q0, U0), repeat=5, number=5000), 1, ref=_ref(t_single))
    table.add(g1, "state_derivatives, single call, p a dict", "per call",
              timeit(lambda: wnl.state_derivatives(p, Q0, U0), repeat=5, number=500), 1,
              ref=_ref(t_single), goal=("time", 50e-6))
    sub = min(n, 10**4)
    qs, us = q[:sub], ui[:sub]
    table.add(g1, "state_derivatives, batched (numpy backend)", "per state",
              timeit(lambda: wnl.state_derivatives(P, qs, us, backend="numpy"), repeat=3), sub,
              ref=_ref(t_loop))

    # 4: cross-check of the right-hand sides
    if pydy:
        rng = np.random.default_rng(11)
        k = 6
        qc = np.vstack([wnl.configuration(P)[None, :], q[1:k]])
        uc = np.vstack([[0.5, -5.0 / p["rR"], 0.0], ui[1:k]])
        tc = np.vstack([np.zeros((3, 3)), rng.normal(0.0, 2.0, (k - 3, 3))])
        for variant, label in (("cramer", "pydy, constraint_solver='CRAMER' (measured)"),
                               ("lu", "pydy example as written (LU constraint solve)")):
            r_, meta_, _, _ = pydy[variant]
            pv_ = np.array([mp[name] for name in meta_["constants"]])
            errs, scale = _cross_check(wnl, P, r_, pv_, meta_["specifieds"], qc, uc, tc)
            fin = np.isfinite(errs)
            msg = (f"max |x' diff| {errs[fin].max():.3g} (relative to max |x'|: "
                   f"{errs[fin].max() / scale:.2g})" if fin.any() else "no finite x'")
            if not fin.all():
                msg += (f"; x' not finite at {int((~fin).sum())} state(s)"
                        + (" incl. the upright release state (0/0)" if not fin[0] else ""))
            notes.append(f"cross-check (not asserted), {label} vs bikegen on {k} states (the "
                         f"release state, 5 random; 3 with random torques): {msg}")

    # 3: 10 s simulation from the release state
    g2 = (f"{DURATION:g} s simulation, benchmark 5 m/s, roll rate 0.5 rad/s, rtol {RTOL:g} "
          f"atol {ATOL:g}")
    t = np.linspace(0.0, DURATION, int(DURATION * 100) + 1)
    q0 = wnl.configuration(P)
    ui0 = np.array([0.5, -5.0 / p["rR"], 0.0])
    t_ivp = None
    sols = {}
    if pydy:
        from scipy.integrate import solve_ivp
        xs0 = _to_pydy(q0, wnl.dependent_speeds(P, q0, ui0))

        def f(tt, y):
            # pydy returns one preallocated array for every call: copy it (solve_ivp keeps f)
            return rhs(np.ascontiguousarray(y), tt, r0, pv).copy()

        for method in ("RK45", "DOP853"):
            def sim(method=method):
                sols[method] = solve_ivp(f, (0.0, DURATION), xs0, method=method, t_eval=t,
                                         rtol=RTOL, atol=ATOL)
            tm = table.add(g2, f"pydy rhs + scipy solve_ivp {method}", "per simulation",
                           timeit(sim, repeat=3), 1, ref=t_ivp)
            t_ivp = tm if t_ivp is None else t_ivp
    traj = {}

    def ours():
        traj["rk45"] = wnl.simulate(P, q0, ui0, t, rtol=RTOL, atol=ATOL)
    table.add(g2, f"whipple_nonlinear.simulate rk45 ({backend})", "per simulation",
              timeit(ours, repeat=5), 1, ref=_ref(t_ivp))
    t_ends = np.array([0.0, DURATION])

    def ours_ends():
        traj["ends"] = wnl.simulate(P, q0, ui0, t_ends, rtol=RTOL, atol=ATOL)
    table.add(g2, "simulate rk45, outputs at t = 0 and 10 s only", "per simulation",
              timeit(ours_ends, repeat=5), 1, ref=_ref(t_ivp))
    if backend == "c":
        # a batch of 32 such simulations (roll rates spread), one thread and all CPUs
        nb = 8 if quick else 32
        ui_b = np.repeat(ui0[None, :], nb, axis=0)
        ui_b[:, 0] = np.linspace(0.1, 0.9, nb)
        ncpu = os.cpu_count() or 1

        def batch():
            wnl.simulate_many(P, q0, ui_b, t, rtol=RTOL, atol=ATOL)
        t_one = table.add(g2, f"simulate_many, {nb} simulations, 1 thread", "per simulation",
                          timeit(batch, repeat=3), nb, ref=_ref(t_ivp))
        if ncpu > 1:
            os.environ["BIKEGEN_NUM_THREADS"] = str(ncpu)
            table.add(g2, f"simulate_many, {nb} simulations, BIKEGEN_NUM_THREADS={ncpu} "
                      "(ratio: vs 1 thread)", "per simulation", timeit(batch, repeat=3), nb,
                      ref=t_one)
            os.environ["BIKEGEN_NUM_THREADS"] = "1"
    tr = traj["rk45"]
    te = traj["ends"]
    K0, V0 = wnl.energy(P, tr.q[0], tr.u[0])
    K1, V1 = wnl.energy(P, tr.q[-1], tr.u[-1])
    notes.append(f"simulation, ours: {tr.stats['evaluations']} rhs evaluations "
                 f"({tr.stats['accepted']} steps, {tr.stats['rejected']} rejected; steps end on "
                 f"the {t.size} output times), roll {tr.q[-1, 3]:+.6e} rad, steer "
                 f"{tr.q[-1, 6]:+.6e} rad at t = {DURATION:g} s, energy change "
                 f"{(K1 + V1) - (K0 + V0):+.2e} J; with outputs at t = 0, {DURATION:g} s only: "
                 f"{te.stats['evaluations']} evaluations, {te.stats['accepted']} steps, roll "
                 f"{te.q[-1, 3]:+.6e}, steer {te.q[-1, 6]:+.6e}")
    for method, sol in sols.items():
        if not sol.success:
            notes.append(f"simulation, pydy + {method}: failed: {sol.message}")
            continue
        y = sol.y.T
        qp = np.zeros((y.shape[0], 8))
        qp[:, Q_OF_X] = y[:, :4]
        up = np.zeros((y.shape[0], 8))
        up[:, U_OF_X] = y[:, 4:]
        h, _ = wnl.holonomic(P, qp[-1])
        u_dep = wnl.dependent_speeds(P, qp[-1], y[-1, 4:7])
        Kp, Vp = wnl.energy(P, qp[-1], u_dep)
        d_roll = np.max(np.abs(y[:, 1] - tr.q[:, 3]))
        d_steer = np.max(np.abs(y[:, 2] - tr.q[:, 6]))
        notes.append(f"simulation, pydy + {method}: {sol.nfev} rhs evaluations, roll "
                     f"{y[-1, 1]:+.6e}, steer {y[-1, 2]:+.6e} at t = {DURATION:g} s; vs ours max "
                     f"|roll diff| {d_roll:.2g} rad, |steer diff| {d_steer:.2g} rad over the "
                     f"trajectory; at the end the front contact is {h:+.1e} m off the ground "
                     f"(pitch drift), u3, u5, u8 off the constraints by "
                     f"{np.max(np.abs(u_dep[[2, 4, 7]] - y[-1, 7:])):.1e}, energy change "
                     f"{(Kp + Vp) - (K0 + V0):+.2e} J")
    for note in notes:
        table.note(note)
    if pydy:
        table.note("nonlinear: ratios are the pydy row's time / this row's time: batched rows "
                   "against the pydy loop, single calls against the pydy single call, "
                   "simulations against pydy + RK45")


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description="build the pydy peer of bench/nonlinear.py")
    ap.add_argument("--build-pydy", nargs="+", choices=sorted(VARIANTS), required=True)
    args = ap.parse_args(argv)
    CACHE.mkdir(parents=True, exist_ok=True)
    for variant in args.build_pydy:
        _build(variant)
    return 0


if __name__ == "__main__":
    sys.exit(main())
