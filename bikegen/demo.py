"""``make demo``: the benchmark bicycle end to end -- weave and capsize speeds, the stable
range, and the eigenvalues-versus-speed figure in out/."""

import argparse
import pathlib
import sys

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", help="folder for the figures (default: out)")
    args = ap.parse_args(argv)
    from bikegen import whipple
    from . import plots

    p = whipple.benchmark_parameters()
    b = whipple.boundaries(p)
    print("Benchmark bicycle (Meijaard et al. 2007), linearized Whipple model")
    print(f"  kernels: {whipple.backend()} backend")
    print(f"  weave speed   {b['weave'][0]:.6f} m/s")
    print(f"  capsize speed {b['capsize'][0]:.6f} m/s")
    for lo, hi in b["stable"]:
        print(f"  self-stable for {lo:.6f} < v < {hi:.6f} m/s")
    speeds = np.linspace(0, 10, 1001)
    eig, names = whipple.modes(p, speeds)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "benchmark_eigenvalues.png"
    plots.eigenvalues_vs_speed(speeds, eig, b, title="Benchmark bicycle: eigenvalues vs speed",
                               path=path, names=names)
    print(f"  figure: {path}")

    from . import whipple_nonlinear
    path = out / "benchmark_release.png"
    runs = whipple_nonlinear.release((5.0, 3.0), roll_rate=0.5, duration=10.0)
    whipple_nonlinear.release_figure(path, speeds=tuple(runs), trajectories=runs)
    print("Nonlinear model: released with a roll-rate perturbation of 0.5 rad/s")
    for v, traj in runs.items():
        print(f"  at {v:g} m/s: " + (traj.fall.describe() if traj.fall else
                                     f"upright after {traj.t[-1]:g} s"))
    print(f"  figure: {path}")

    from . import rocking
    path = out / "rocking.png"
    result = rocking.rocking_figure(path)
    print("Controller plant (Chidzonga & Eitelberg): rocking at zero speed, Sec. 4 loops")
    print(f"  loses stability at a speed-reference amplitude of {result['instability']:.3f} m/s")
    print(f"  figure: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
