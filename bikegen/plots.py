"""Figures (matplotlib, optional: ``pip install bikegen[figures]``)."""

import numpy as np

from . import modes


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
