"""Figures (matplotlib, optional: the ``figures`` extra, see :func:`figures_hint`)."""

import math

import numpy as np

from . import modes


class FiguresUnavailable(RuntimeError):
    """matplotlib is not installed."""


def figures_requirement():
    """The ``figures`` extra's requirement (e.g. 'matplotlib>=3.6'), from the installed
    package's metadata (pyproject.toml is its one source)."""
    try:
        from importlib import metadata
        for req in metadata.requires("bikegen") or ():
            name, _, marker = req.partition(";")
            if "extra" in marker and "figures" in marker:
                return name.strip()
    except Exception:       # pragma: no cover - metadata missing (not installed)
        pass
    return "matplotlib"


def figures_hint():
    """The command that installs what figures need, for this interpreter: it works from a
    checkout and from a wheel alike (``bikegen[figures]`` names the extra of a package that is
    not on an index)."""
    import shlex
    import sys
    return f"{shlex.quote(sys.executable)} -m pip install {shlex.quote(figures_requirement())}"


def available():
    """True when matplotlib can be imported."""
    import importlib.util
    return importlib.util.find_spec("matplotlib") is not None


def _pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - depends on the environment
        raise FiguresUnavailable(f"figures need matplotlib: {figures_hint()}") from None
    return plt


#: Colours of the eigenvalue figure's modes, in the order of their columns (bikegen.modes.follow
#: puts the named modes in their declared order: the Whipple's weave, capsize, castering).
MODE_COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown",
                "tab:olive", "tab:cyan", "tab:pink", "k")
#: The eigenvalue figure's vertical range (1/s) when the curves go beyond it.
EIG_FRAME = (-10.0, 10.0)


def eigenvalues_vs_speed(speeds, eig, boundaries=None, title=None, path=None, names=None):
    """Real parts (solid) and imaginary parts (dashed) of the eigenvalues versus speed, modes named
    and followed continuously, stable range shaded -- like Meijaard et al. (2007), Fig. 3.
    ``eig`` as :func:`bikegen.modes.follow` (a linear model's ``modes``) returns it with its
    ``names``, or raw (then tracked here, its columns called 'mode k'). The vertical range fits
    the curves within EIG_FRAME; a curve that leaves it is marked where it leaves, with its value
    at the end of the sweep. Returns the matplotlib Figure (saved to ``path`` when given)."""
    plt = _pyplot()
    speeds = np.asarray(speeds, dtype=float)
    if names is None:
        tracked = modes.track(eig)
        names = modes.label(tracked)
    else:
        tracked = np.asarray(eig, dtype=complex)
    back = speeds < 0
    cut = np.flatnonzero(back[:-1] != back[1:]) + 1            # no line across v = 0: the
    if cut.size:                                               # modes there run backward
        speeds = np.insert(speeds, cut, np.nan)
        tracked = np.insert(tracked, cut, np.nan, axis=0)
    fig, ax = plt.subplots(figsize=(8.5, 5))
    values = np.concatenate([tracked.real.ravel(), np.abs(tracked.imag).ravel()])
    lo = max(EIG_FRAME[0], float(np.nanmin(values)))
    hi = min(EIG_FRAME[1], float(np.nanmax(values)))
    pad = 0.05 * max(hi - lo, 1.0)
    lo, hi = lo - pad, hi + pad
    done = set()
    palette = iter(MODE_COLOURS)
    colours = {}
    for name in names:                     # a colour per mode, in the order of the columns
        if name not in colours:
            colours[name] = next(palette, "tab:gray")
    for k in range(tracked.shape[1]):
        colour = colours[names[k]]
        lab = names[k] if names[k] not in done else None
        done.add(names[k])
        re = tracked[:, k].real
        ax.plot(speeds, re, color=colour, lw=1.8, label=lab)
        im = np.abs(tracked[:, k].imag)
        if (im > 0).any():
            ax.plot(speeds, np.where(im > 0, im, np.nan), color=colour, lw=1.2, ls="--")
        outside = (re < lo) | (re > hi)
        if outside.any() and not outside.all() and (names[k], "out") not in done:
            done.add((names[k], "out"))
            i = int(np.argmax(outside))
            edge = lo if re[i] < lo else hi
            ax.annotate(f"{names[k]} leaves the frame at {speeds[i]:.2f} m/s\n"
                        f"({re[-1]:.1f} 1/s at {speeds[-1]:g} m/s)", (speeds[i], edge),
                        xytext=(6, 8 if edge == lo else -22), textcoords="offset points",
                        fontsize=8, color=colour)
        elif outside.all() and (names[k], "out") not in done:
            done.add((names[k], "out"))
            ax.annotate(f"{names[k]} outside the frame ({re.min():.1f} to {re.max():.1f} 1/s)",
                        (speeds[0], lo), xytext=(6, 8), textcoords="offset points",
                        fontsize=8, color=colour)
    ax.set_ylim(lo, hi)
    vmin, vmax = float(np.nanmin(speeds)), float(np.nanmax(speeds))
    if boundaries is not None:
        for a, b in boundaries.get("stable", []):
            if b > vmin and a < vmax:
                ax.axvspan(max(a, vmin), min(b, vmax), color="0.9", zorder=0,
                           label="stable" if "stable" not in done else None)
                done.add("stable")
        for mode, colour in (("weave", "tab:blue"), ("capsize", "tab:red")):
            for v in np.ravel(boundaries[mode]):
                if np.isfinite(v) and vmin <= v <= vmax:
                    ax.axvline(v, color=colour, lw=0.8, ls=":")
                    ax.annotate(f"{mode} speed {v:.3f} m/s", (v, lo), rotation=90, fontsize=8,
                                xytext=(-2, 4), textcoords="offset points", va="bottom",
                                ha="right")
    ax.axhline(0, color="k", lw=0.6)
    if vmax > vmin:
        ax.set_xlim(vmin, vmax)
    ax.set_xlabel("speed v (m/s)")
    ax.set_ylabel("eigenvalue (1/s): real (solid), |imaginary| (dashed)")
    ax.set_title(title or "Eigenvalues of the linearized Whipple bicycle")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, borderaxespad=0.0)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130, bbox_inches="tight")
    return fig


def stability_map(xs, ys, width, xname, yname, vmax, path=None, mark=None, title=None,
                  units=None):
    """Image of the stable-speed-range width (m/s) over two parameters (closed-form
    boundaries), the colour scale fitted to the widths found; the edge of the region with a
    stable speed drawn in white. ``units``: {parameter: unit} for the axis labels."""
    from matplotlib.lines import Line2D
    plt = _pyplot()
    units = units or {}
    fig, ax = plt.subplots(figsize=(7, 5.5))
    top = float(np.max(width)) if np.size(width) else 0.0
    im = ax.pcolormesh(xs, ys, width, shading="auto", cmap="viridis", vmin=0,
                       vmax=top if top > 0 else 1.0)
    fig.colorbar(im, ax=ax, label=f"width of the stable speed range (m/s), speeds 0 < v < {vmax:g} m/s")
    handles = []
    if (width > 0).any() and (width == 0).any() and len(xs) > 1 and len(ys) > 1:
        ax.contour(xs, ys, (width > 0).astype(float), levels=[0.5], colors="w", linewidths=0.8)
        handles.append(Line2D([], [], color="w", lw=0.8,
                              label=f"edge of the designs stable at some v < {vmax:g} m/s"))
    if mark is not None:
        handles += ax.plot(*mark, "r+", ms=12, mew=2, label="this bicycle")
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=8, facecolor="0.5",
                  framealpha=0.6)
    ax.set_xlabel(f"{xname} ({units.get(xname, '-')})")
    ax.set_ylabel(f"{yname} ({units.get(yname, '-')})")
    ax.set_title(title or "stability map")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def roll_steer(t, roll, steer, title=None, path=None, fall=None):
    """Roll and steer angles (rad, drawn in degrees) versus time (s); ``fall``: a
    bikegen.nonlinear.Fall, drawn as the curves' last point, marked and named."""
    plt = _pyplot()
    t, roll, steer = (np.asarray(x, dtype=float) for x in (t, roll, steer))
    label = None
    if fall is not None:
        from . import whipple_nonlinear as wnl
        t = np.append(t, fall.t)
        roll = np.append(roll, fall.q[wnl.ROLL])
        steer = np.append(steer, fall.q[wnl.STEER])
        label = fall.describe()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 5))
    a1.plot(t, np.degrees(roll))
    a2.plot(t, np.degrees(steer))
    if fall is not None:
        a1.plot(t[-1], np.degrees(roll[-1]), "x", color="tab:red", label=label)
        a2.plot(t[-1], np.degrees(steer[-1]), "x", color="tab:red", label=label)
        a1.legend(loc="best", fontsize=8)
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


def release_figure(path=None, speeds=(5.0, 3.0), roll_rate=0.5, duration=10.0, backend=None,
                   trajectories=None):
    """The benchmark bicycle (Meijaard et al. 2007) released upright and straight at each speed
    in ``speeds`` (m/s, rear wheel rate u6 = -v / rR) with roll rate ``roll_rate`` (rad/s), no
    torques, simulated for ``duration`` s by the nonlinear model
    (:func:`bikegen.whipple_nonlinear.release`): roll and steer angle (deg) versus time. At
    5 m/s the benchmark is self-stable (between the weave speed 4.29 and the capsize speed
    6.02 m/s) and the motion decays; at 3 m/s the weave mode is unstable (eigenvalues
    1.71 +- 2.32i 1/s) and the bicycle falls: that curve ends at the fall
    (bikegen.nonlinear.FALL_LIMITS), marked with a cross. ``trajectories``: the result of
    release() with these arguments, when already computed.

    Returns the matplotlib Figure, saved to ``path`` when given.
    """
    from . import whipple_nonlinear as wnl
    plt = _pyplot()
    if trajectories is None:
        trajectories = wnl.release(speeds, roll_rate, duration, backend=backend)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    for v, traj in trajectories.items():
        tt, roll, steer = traj.t, traj.q[:, wnl.ROLL], traj.q[:, wnl.STEER]
        fall = traj.fall
        if fall is not None:
            tt = np.append(tt, fall.t)
            roll = np.append(roll, fall.q[wnl.ROLL])
            steer = np.append(steer, fall.q[wnl.STEER])
        lab = f"v = {v:g} m/s" + (f" ({fall.describe().split(' (')[0]})" if fall else "")
        line = axes[0].plot(tt, np.degrees(roll), lw=1.5, label=lab)[0]
        axes[1].plot(tt, np.degrees(steer), lw=1.5, color=line.get_color(), label=lab)
        if fall is not None:
            axes[0].plot(tt[-1], math.degrees(roll[-1]), "x", color=line.get_color())
            axes[1].plot(tt[-1], math.degrees(steer[-1]), "x", color=line.get_color())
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
