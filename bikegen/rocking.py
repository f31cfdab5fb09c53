"""Closed loops of Chidzonga & Eitelberg on the generated plant kernels (bikegen.plant): the
procedures of bikegen.numerics.loops (the Sec. 4 rocking design at zero speed, Fig. 8; the
Sec. 5 tilt controller, eq. (27), Fig. 10; their linearizations and closed-loop poles) with the
plant's nominal parameters, its RK4 step and its Jacobians as defaults, and the rocking figure.
See bikegen.numerics.loops for the wiring chosen where the paper gives no formulas.

numpy only (plus python-control for the pole functions and matplotlib for the figure, imported
lazily).
"""

import numpy as np

from .numerics import loops as _loops

SEC4, FIG8, SEC5_GAIN = _loops.SEC4, _loops.FIG8, _loops.SEC5_GAIN
square_wave = _loops.square_wave


def _default_parameters(p):
    if p is None:
        from . import plant
        return plant.nominal_parameters()
    return dict(p)


def plant_stepper(p=None, backend=None):
    """step(x, u, dt) of the generated plant (RK4, u held) with parameters ``p``."""
    from . import plant
    P = plant.parameters(_default_parameters(p))

    def step(x, u, dt):
        return plant.rk4_step(x, u, P, dt, backend=backend)
    return step


def _jacobians(jacobians):
    if jacobians is not None:
        return jacobians
    from . import plant
    return plant.jacobians


def simulate_rocking(amplitude, p=None, *, step=None, **kw):
    """:func:`bikegen.numerics.loops.simulate_rocking` on the generated plant (``step``
    defaults to its RK4 kernels, ``p`` to its nominal parameters)."""
    p = _default_parameters(p)
    return _loops.simulate_rocking(amplitude, p, step or plant_stepper(p), **kw)


def instability_amplitude(p=None, lo=0.0, hi=1.0, tol=1e-4, points=9, step=None, **kw):
    """:func:`bikegen.numerics.loops.instability_amplitude` on the generated plant: the
    smallest speed-reference amplitude (m/s) at which the Sec. 4 loop falls."""
    p = _default_parameters(p)
    return _loops.instability_amplitude(p, step or plant_stepper(p), lo=lo, hi=hi, tol=tol,
                                        points=points, **kw)


def simulate_sec5(v, p=None, *, step=None, **kw):
    """:func:`bikegen.numerics.loops.simulate_sec5` on the generated plant."""
    p = _default_parameters(p)
    return _loops.simulate_sec5(v, p, step or plant_stepper(p), **kw)


def rocking_closed_loop(p=None, jacobians=None, **kw):
    """:func:`bikegen.numerics.loops.rocking_closed_loop` with the generated Jacobians."""
    from . import plant
    return _loops.rocking_closed_loop(_default_parameters(p), _jacobians(jacobians),
                                      plant.STATE, **kw)


def sec5_closed_loop(v, p=None, k=SEC5_GAIN, jacobians=None):
    """:func:`bikegen.numerics.loops.sec5_closed_loop` with the generated Jacobians."""
    return _loops.sec5_closed_loop(v, _default_parameters(p), _jacobians(jacobians), k)


def sec5_margin(v, p=None, k=SEC5_GAIN, jacobians=None):
    """Largest real part of the poles of the linearized Sec. 5 loop at speed v (1/s)."""
    return _loops.sec5_margin(v, _default_parameters(p), _jacobians(jacobians), k)


def sec5_stable_speeds(p=None, k=SEC5_GAIN, jacobians=None, **kw):
    """:func:`bikegen.numerics.loops.sec5_stable_speeds` with the generated Jacobians."""
    return _loops.sec5_stable_speeds(_default_parameters(p), _jacobians(jacobians), k, **kw)


# -- figure -----------------------------------------------------------------------------------

def rocking_figure(path, p=None, amplitudes=None, **kw):
    """Fig. 8 re-done on the nonlinear plant: tilt and speed against time for speed-reference
    amplitudes (default: 0.05 m/s, the paper's, and just below and above the measured loss
    of stability, which the title then gives). The tilt axis is fitted to the responses, the
    speed references are drawn dotted. Writes ``path`` (any matplotlib format); returns the
    amplitudes drawn and the measured instability amplitude (None when ``amplitudes`` are
    given: it is not computed)."""
    from matplotlib.lines import Line2D
    from . import plots
    plt = plots._pyplot()
    a_star = None
    if amplitudes is None:
        a_star = instability_amplitude(p, lo=0.0, hi=1.0, tol=1e-3)
        amplitudes = (FIG8["amplitude"], round(0.95 * a_star, 3), round(1.05 * a_star, 3))
    res = simulate_rocking(np.asarray(amplitudes, dtype=float), p, **kw)
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    tilt_max, speed_max = 0.0, 0.0
    for j, amp in enumerate(res["amplitude"]):
        label = f"A = {amp:.3f} m/s" + ("" if res["stable"][j] else
                                         f" (falls at t = {res['t_fall'][j]:.1f} s)")
        after = res["t"] > res["t_fall"][j]              # the plant is frozen once fallen
        theta = np.where(after, np.nan, res["x"][:, j, 0])
        speed = np.where(after, np.nan, res["x"][:, j, 3])
        tilt_max = max(tilt_max, float(np.nanmax(np.abs(np.degrees(theta)))))
        speed_max = max(speed_max, float(np.nanmax(np.abs(speed))), float(abs(amp)))
        ax1.plot(res["t"], np.degrees(theta), label=label)
        ax2.plot(res["t"], speed, label=label)
        ax2.plot(res["t"], res["r"][:, j], ":", color=ax2.lines[-1].get_color(), lw=0.8)
    ax1.set_ylabel("tilt theta (deg)")
    ax1.set_ylim(-1.1 * tilt_max or -1.0, 1.1 * tilt_max or 1.0)
    ax2.set_ylabel("speed v_r (m/s)")
    ax2.set_ylim(-1.15 * speed_max or -1.0, 1.15 * speed_max or 1.0)
    ax2.set_xlabel("time (s)")
    title = "Rocking at v_re = 0, phi_e = pi/4 (Chidzonga & Eitelberg, Fig. 8)"
    if a_star is not None:
        title += f"; loss of stability at A = {a_star:.3f} m/s"
    ax1.set_title(title, fontsize=9)
    ax1.legend(fontsize=8)
    ax2.legend(handles=[Line2D([], [], color="0.3", lw=1.2, label="speed v_r"),
                        Line2D([], [], color="0.3", lw=0.8, ls=":",
                               label="speed reference (square wave, +-A)")], fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return {"amplitudes": tuple(float(a) for a in res["amplitude"]), "instability": a_star}
