"""Figures (matplotlib, optional: ``pip install bikegen[figures]``)."""

import numpy as np

from . import modes

#: A released bicycle has fallen once |roll| exceeds this (deg) or |steer| FALL_STEER_DEG.
FALL_ROLL_DEG = 60.0
FALL_STEER_DEG = 90.0


def _pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise RuntimeError("figures need matplotlib: pip install 'bikegen[figures]'") from exc
    return plt


def eigenvalues_vs_speed(speeds, eig, boundaries=None, title=None, path=None):
    """Real parts (solid) and imaginary parts (dashed) of the eigenvalues versus speed, modes
    named and followed continuously, stable range shaded -- like Meijaard et al. (2007), Fig. 3.
    Returns the matplotlib Figure (saved to ``path`` when given)."""
    plt = _pyplot()
    tracked = modes.track(eig)
    names = modes.label(tracked)
    colours = {"weave": "tab:blue", "capsize": "tab:red", "castering": "tab:green"}
    fig, ax = plt.subplots(figsize=(7.5, 5))
    done = set()
    for k in range(4):
        colour = colours.get(names[k], "tab:gray")
        lab = names[k] if names[k] not in done else None
        done.add(names[k])
        ax.plot(speeds, tracked[:, k].real, color=colour, lw=1.8, label=lab)
        im = np.abs(tracked[:, k].imag)
        if (im > 0).any():
            ax.plot(speeds, np.where(im > 0, im, np.nan), color=colour, lw=1.2, ls="--")
    ax.set_ylim(-10, 10)
    if boundaries is not None:
        for lo, hi in boundaries.get("stable", []):
            ax.axvspan(lo, min(hi, speeds[-1]), color="0.9", zorder=0,
                       label="stable" if "stable" not in done else None)
            done.add("stable")
        for v in np.ravel(boundaries["weave"]):
            if np.isfinite(v):
                ax.axvline(v, color="tab:blue", lw=0.8, ls=":")
                ax.annotate(f"weave {v:.3f}", (v, -9.5), rotation=90, fontsize=8,
                            va="bottom", ha="right")
        for v in np.ravel(boundaries["capsize"]):
            if np.isfinite(v):
                ax.axvline(v, color="tab:red", lw=0.8, ls=":")
                ax.annotate(f"capsize {v:.3f}", (v, -9.5), rotation=90, fontsize=8,
                            va="bottom", ha="right")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlim(speeds[0], speeds[-1])
    ax.set_xlabel("speed v [m/s]")
    ax.set_ylabel("eigenvalue [1/s]: real (solid), |imaginary| (dashed)")
    ax.set_title(title or "Eigenvalues of the linearized Whipple bicycle")
    ax.legend(loc="lower left", fontsize=9)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def stability_map(xs, ys, width, xname, yname, vmax, path=None, mark=None, title=None):
    """Image of the stable-speed-range width over two parameters (closed-form boundaries)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 5.5))
    im = ax.pcolormesh(xs, ys, width, shading="auto", cmap="viridis", vmin=0, vmax=vmax)
    fig.colorbar(im, ax=ax, label=f"width of the stable speed range in (0, {vmax:g}) m/s")
    if (width > 0).any() and (width == 0).any():
        ax.contour(xs, ys, (width > 0).astype(float), levels=[0.5], colors="w", linewidths=0.8)
    if mark is not None:
        ax.plot(*mark, "r+", ms=12, mew=2, label="this bicycle")
        ax.legend(loc="upper right", fontsize=9)
    ax.set_xlabel(xname)
    ax.set_ylabel(yname)
    ax.set_title(title or "stability map")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def roll_steer(t, roll, steer, title=None, path=None):
    """Roll and steer angles (degrees) versus time."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 5))
    a1.plot(t, np.degrees(roll))
    a2.plot(t, np.degrees(steer))
    a1.set_ylabel("roll (deg)")
    a2.set_ylabel("steer (deg)")
    a2.set_xlabel("time (s)")
    a1.set_title(title or "")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def release_figure(path=None, speeds=(5.0, 3.0), roll_rate=0.5, duration=10.0, backend=None):
    """The benchmark bicycle (Meijaard et al. 2007) released upright and straight at each speed
    in ``speeds`` (m/s, rear wheel rate u6 = -v / rR) with roll rate ``roll_rate`` (rad/s), no
    torques, simulated for ``duration`` s by the nonlinear model (rk45, rtol 1e-10, atol 1e-12,
    outputs every 10 ms): roll and steer angle (deg) versus time. At 5 m/s the benchmark is
    self-stable (between the weave speed 4.29 and the capsize speed 6.02 m/s) and the motion
    decays; at 3 m/s the weave mode is unstable (eigenvalues 1.71 +- 2.32i 1/s) and the bicycle
    falls: that curve ends, marked with a cross, where |roll| exceeds 60 deg or |steer| 90 deg
    (or where the integration stops: near the ground the pitch has no solution).

    Returns the matplotlib Figure, saved to ``path`` when given.
    """
    from . import whipple_nonlinear as wnl
    from .nonlinear import KernelError
    plt = _pyplot()
    p = wnl.benchmark_parameters()
    t = np.linspace(0.0, float(duration), int(round(float(duration) * 100)) + 1)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    for v in speeds:
        q0 = wnl.configuration(p)
        u0 = np.array([roll_rate, -float(v) / p["rR"], 0.0])
        try:
            traj = wnl.simulate(p, q0, u0, t, rtol=1e-10, atol=1e-12, backend=backend)
        except KernelError as exc:
            traj = exc.trajectory
        keep = (np.abs(traj.q[:, 3]) <= np.radians(FALL_ROLL_DEG)) & \
            (np.abs(traj.q[:, 6]) <= np.radians(FALL_STEER_DEG))
        n = int(np.argmin(keep)) if not keep.all() else keep.size
        tt, roll, steer = traj.t[:n], np.degrees(traj.q[:n, 3]), np.degrees(traj.q[:n, 6])
        fell = n < t.size
        lab = f"v = {v:g} m/s" + (f" (falls, t = {tt[-1]:.2f} s)" if fell and n else "")
        line = axes[0].plot(tt, roll, lw=1.5, label=lab)[0]
        axes[1].plot(tt, steer, lw=1.5, color=line.get_color(), label=lab)
        if fell and n:
            axes[0].plot(tt[-1], roll[-1], "x", color=line.get_color())
            axes[1].plot(tt[-1], steer[-1], "x", color=line.get_color())
    axes[0].set_ylabel("roll q4 (deg)")
    axes[1].set_ylabel("steer q7 (deg)")
    axes[1].set_xlabel("time (s)")
    axes[1].set_xlim(0.0, float(duration))
    for ax in axes:
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="upper right", fontsize=9)
    axes[0].set_title(f"Benchmark bicycle released with roll rate {roll_rate:g} rad/s "
                      "(nonlinear Whipple model)", fontsize=10)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig
