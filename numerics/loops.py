"""Closed loops of Chidzonga & Eitelberg on the nonlinear plant, as numerical procedures that
take the plant from their caller: the Sec. 4 rocking design at zero speed (Fig. 8), the Sec. 5
nonlinear tilt controller (eq. (27), Fig. 10), their linearizations and closed-loop poles
(python-control, imported lazily).

This module imports nothing of bikegen or derive: the claims ledger (derive/claims/paper)
runs it on the plant derived there, the runtime (bikegen.rocking) on the generated kernels, so
the loops are written once and the flow derive -> generated -> bikegen stays one-way. It is
installed as ``bikegen.numerics.loops``.

Choices (the paper's Figs. 6 and 9 wiring diagrams give no formulas):

- Sec. 4 (Fig. 6): speed-motor voltage v_m2 = G_v (r_v - v_r) - G_2theta theta (negative
  feedback of tilt, theta_ref = 0, and of speed), G_2theta = k (1 + omega_c / s), k = 31,
  omega_c = 3 (eq. (22)), G_v = k_v (1 + omega_cv / s), k_v = -1/(3 c2), omega_cv = 6 (eq. (24));
  steering held: v_m1 = phi_e / c1 with the bicycle starting at phi = phi_e = pi/4, upright and
  at rest. The speed reference r_v is a square wave, +A for ``half_period`` seconds, then -A,
  ... (Fig. 8: A = 0.05 m/s; the period is not given, 10 s chosen).
- Sec. 5 (Fig. 9): u3 = G_phi(s) theta with G_phi = -k (1 + s/3)/(1 + s/30), k = 2.3 (eq. (27)),
  mapped to the steering command by phi_cmd = atan(u3 / v_r) (u3 = v_r tan(phi), eq. (25)),
  v_m1 = phi_cmd / c1; speed held at v_r by v_m2 = v_r / c2.
- Controllers run at the integration step dt with u held over the step (forward-Euler
  integrators), "fallen" means |theta| >= theta_fall (0.5 rad).

The plant is passed in: ``p`` its parameters (a dict with c1, c2, b, g), ``step(x, u, dt)`` one
integration step of rows of x (n, 4) and u (n, 2), ``jacobians(x, u, p)`` -> (A, B).
"""


import math

import numpy as np

#: Sec. 4 design: eq. (22) and eq. (24).
SEC4 = {"k": 31.0, "omega_c": 3.0, "omega_cv": 6.0}
#: Fig. 8 scenario and the simulation settings chosen.
FIG8 = {"phi_e": math.pi / 4, "amplitude": 0.05, "half_period": 5.0, "t_end": 30.0,
        "dt": 0.005, "theta_fall": 0.5}
#: Sec. 5: the gain of eq. (27).
SEC5_GAIN = 2.3


def square_wave(t, amplitude, half_period):
    """+amplitude on [0, T/2), -amplitude on [T/2, T), ... (T = 2 half_period)."""
    sign = np.where(np.floor(t / half_period) % 2 == 0, 1.0, -1.0)
    return sign * np.asarray(amplitude, dtype=float)


def simulate_rocking(amplitude, p, step, *, half_period=FIG8["half_period"],
                     t_end=FIG8["t_end"], dt=FIG8["dt"], phi_e=FIG8["phi_e"], k=SEC4["k"],
                     omega_c=SEC4["omega_c"], omega_cv=SEC4["omega_cv"], k_v=None,
                     theta_fall=FIG8["theta_fall"], record=True):
    """The Sec. 4 rocking loop on the nonlinear plant, for each speed-reference amplitude.

    ``amplitude``: array (n,) of A (m/s); returns a dict with ``stable`` (n,) bool (never
    fallen), ``t_fall`` (n,) (inf when not fallen), ``peak`` (n,) max |theta|, and when
    ``record``: ``t`` (T,), ``x`` (T, n, 4), ``u`` (T, n, 2), ``r`` (T, n). ``p``: the plant's
    parameters (a dict); ``step(x, u, dt)`` advances the plant (rows of x and u)."""
    A = np.atleast_1d(np.asarray(amplitude, dtype=float))
    n = A.size
    c1, c2 = float(p["c1"]), float(p["c2"])
    k_v = -1.0 / (3.0 * c2) if k_v is None else k_v
    nsteps = int(round(t_end / dt))
    x = np.zeros((n, 4))
    x[:, 2] = phi_e
    xi_theta = np.zeros(n)
    xi_v = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    t_fall = np.full(n, np.inf)
    peak = np.zeros(n)
    um1 = np.full(n, phi_e / c1)
    if record:
        ts = np.arange(nsteps + 1) * dt
        X = np.empty((nsteps + 1, n, 4))
        U = np.empty((nsteps + 1, n, 2))
        R = np.empty((nsteps + 1, n))
    for i in range(nsteps + 1):
        t = i * dt
        r = square_wave(t, A, half_period)
        e_v = r - x[:, 3]
        um2 = k_v * (e_v + omega_cv * xi_v) - k * (x[:, 0] + omega_c * xi_theta)
        u = np.stack([um1, um2], axis=-1)
        if record:
            X[i], U[i], R[i] = x, u, r
        if i == nsteps:
            break
        xi_v = xi_v + dt * e_v
        xi_theta = xi_theta + dt * x[:, 0]
        if alive.any():
            x[alive] = step(x[alive], u[alive], dt)
        th = np.abs(x[:, 0])
        peak = np.where(alive, np.maximum(peak, th), peak)
        fell = alive & ~(th < theta_fall)
        t_fall[fell] = t + dt
        alive &= ~fell
    out = {"stable": alive.copy(), "t_fall": t_fall, "peak": peak, "amplitude": A}
    if record:
        out.update(t=ts, x=X, u=U, r=R)
    return out


def instability_amplitude(p, step, lo=0.0, hi=1.0, tol=1e-4, points=9, **kw):
    """The smallest speed-reference amplitude (m/s) at which the Sec. 4 loop falls, by
    multi-section of [lo, hi] (``points`` amplitudes simulated at once per round) to ``tol``.
    Requires lo stable (lo = 0 is: the bicycle then stays upright) and hi unstable."""
    kw.setdefault("record", False)
    res = simulate_rocking(np.array([max(lo, 1e-9), hi]), p, step, **kw)
    if not res["stable"][0]:
        raise ValueError(f"amplitude lo = {lo} already falls")
    if res["stable"][1]:
        raise ValueError(f"amplitude hi = {hi} does not fall")
    while hi - lo > tol:
        amps = np.linspace(lo, hi, points + 2)[1:-1]
        st = simulate_rocking(amps, p, step, **kw)["stable"]
        # the loss of stability is taken at the first falling amplitude
        bad = np.flatnonzero(~st)
        if bad.size == 0:
            lo = amps[-1]
        else:
            j = bad[0]
            hi = amps[j]
            lo = amps[j - 1] if j > 0 else lo
    return 0.5 * (lo + hi)


# -- Sec. 5 -----------------------------------------------------------------------------------

def simulate_sec5(v, p, step, *, k=SEC5_GAIN, theta0=0.05, t_end=20.0, dt=0.002,
                  phi_limit=math.pi / 4, theta_fall=FIG8["theta_fall"]):
    """Sec. 5 loop at constant speeds ``v`` (n,) from tilt theta0, upright steering; returns
    dict ``stable`` (not fallen and |theta(t_end)| < theta0 / 100), ``theta_end``, ``t_fall``.
    The steering command is limited to +-phi_limit (the paper's steering limits). ``p`` and
    ``step`` as in :func:`simulate_rocking`."""
    v = np.atleast_1d(np.asarray(v, dtype=float))
    n = v.size
    c1, c2 = float(p["c1"]), float(p["c2"])
    x = np.zeros((n, 4))
    x[:, 0] = theta0
    x[:, 3] = v
    z = np.zeros(n)                     # state of (1 + s/3)/(1 + s/30) = 10 - 9/(1 + s/30)
    alive = np.ones(n, dtype=bool)
    t_fall = np.full(n, np.inf)
    um2 = v / c2
    nsteps = int(round(t_end / dt))
    for i in range(nsteps):
        u3 = -k * (10.0 * x[:, 0] - 9.0 * z)
        phi_cmd = np.clip(np.arctan2(u3 * np.sign(x[:, 3]), np.abs(x[:, 3])), -phi_limit,
                          phi_limit)
        u = np.stack([phi_cmd / c1, um2], axis=-1)
        z = z + dt * 30.0 * (x[:, 0] - z)
        if alive.any():
            x[alive] = step(x[alive], u[alive], dt)
        fell = alive & ~(np.abs(x[:, 0]) < theta_fall)
        t_fall[fell] = (i + 1) * dt
        alive &= ~fell
    theta_end = np.where(alive, x[:, 0], np.nan)
    stable = alive & (np.abs(np.nan_to_num(theta_end, nan=np.inf)) < theta0 / 100)
    return {"stable": stable, "theta_end": theta_end, "t_fall": t_fall, "v": v}


# -- linear closed loops (python-control) -------------------------------------------------------

def rocking_closed_loop(p, jacobians, states, v_re=0.0, phi_e=FIG8["phi_e"], k=SEC4["k"],
                        omega_c=SEC4["omega_c"], omega_cv=SEC4["omega_cv"], k_v=None):
    """The Sec. 4 loop linearized at (theta, theta', phi, v_r) = (theta_e, 0, phi_e, v_re):
    a python-control StateSpace from the speed reference r_v to (theta, v_r), states: the
    plant's four (named ``states``) and the two controller integrators. ``jacobians(x, u, p)``
    -> (A, B) of the plant."""
    import control
    c1, c2 = float(p["c1"]), float(p["c2"])
    k_v = -1.0 / (3.0 * c2) if k_v is None else k_v
    theta_e = -math.atan(v_re**2 * math.tan(phi_e) / (p["b"] * p["g"]))
    x_e = np.array([theta_e, 0.0, phi_e, v_re])
    u_e = np.array([phi_e / c1, v_re / c2])
    A, B = jacobians(x_e, u_e, p)
    # closed-loop state z = (dx (4), xi_theta, xi_v); du2 = k_v (r - v + omega_cv xi_v)
    #                                                     - k (theta + omega_c xi_theta)
    b2 = B[:, 1]
    Acl = np.zeros((6, 6))
    Acl[:4, :4] = A
    Acl[:4, :4] += np.outer(b2, np.array([-k, 0.0, 0.0, -k_v]))
    Acl[:4, 4] = -k * omega_c * b2
    Acl[:4, 5] = k_v * omega_cv * b2
    Acl[4, 0] = 1.0
    Acl[5, 3] = -1.0
    Bcl = np.zeros((6, 1))
    Bcl[:4, 0] = k_v * b2
    Bcl[5, 0] = 1.0
    Ccl = np.zeros((2, 6))
    Ccl[0, 0] = 1.0
    Ccl[1, 3] = 1.0
    return control.ss(Acl, Bcl, Ccl, np.zeros((2, 1)), inputs=["r_v"], outputs=["theta", "v_r"],
                      states=list(states) + ["xi_theta", "xi_v"],
                      name="rocking_loop")


def sec5_closed_loop(v, p, jacobians, k=SEC5_GAIN):
    """The Sec. 5 loop linearized at upright straight motion at speed v != 0: a python-control
    StateSpace (input: a disturbance at the steering-motor voltage, output theta) whose poles
    decide stability. ``p`` and ``jacobians`` as in :func:`rocking_closed_loop`."""
    import control
    c1, c2 = float(p["c1"]), float(p["c2"])
    if v == 0:
        raise ValueError("'v': the Sec. 5 mapping phi = atan(u3 / v_r) needs v_r != 0")
    A, B = jacobians(np.array([0.0, 0.0, 0.0, v]), np.array([0.0, v / c2]), p)
    G = control.ss(A, B[:, :1], np.array([[1.0, 0.0, 0.0, 0.0]]), np.zeros((1, 1)))
    s = control.tf("s")
    K = control.ss(-k * (1 + s / 3) / (1 + s / 30) / (v * c1))   # theta -> v_m1
    return control.feedback(G, K, sign=+1)


def sec5_margin(v, p, jacobians, k=SEC5_GAIN):
    """Largest real part of the poles of the linearized Sec. 5 loop at speed v (1/s)."""
    return float(np.max(sec5_closed_loop(v, p, jacobians, k).poles().real))


def sec5_stable_speeds(p, jacobians, k=SEC5_GAIN, v_min=1e-3, v_max=200.0, n=120, tol=1e-7):
    """Speed intervals (lo, hi), ascending, within v_min <= |v| <= v_max where the linearized
    Sec. 5 loop is asymptotically stable; edges inside the range refined by bisection (to
    ``tol`` relative), edges at the ends of the range reported as +-v_min, +-v_max."""
    def stable(v):
        return sec5_margin(v, p, jacobians, k) < 0
    grid = np.concatenate([-np.geomspace(v_max, v_min, n), np.geomspace(v_min, v_max, n)])
    st = [stable(v) for v in grid]
    intervals, start = [], None
    for i, v in enumerate(grid):
        if st[i] and start is None:
            start = v
            if i > 0 and grid[i - 1] * v > 0:
                start = _edge(stable, grid[i - 1], v, tol)
        last = i + 1 == len(grid) or grid[i + 1] * v < 0
        if start is not None and (last or not st[i + 1]):
            end = v if last else _edge(stable, v, grid[i + 1], tol)
            intervals.append((float(start), float(end)))
            start = None
    return intervals


def _edge(stable, a, b, tol):
    """Bisection for the speed between a and b where stable() changes."""
    sa = stable(a)
    while abs(b - a) > tol * max(1.0, abs(b)):
        m = 0.5 * (a + b)
        if stable(m) == sa:
            a = m
        else:
            b = m
    return 0.5 * (a + b)
