"""The ``bikegen`` command line.

    bikegen bikes
    bikegen boundaries --bike NAME_OR_FILE
    bikegen eig --bike NAME_OR_FILE --speeds 0:10:1001 [--plot out.png] [--csv out.csv]
    bikegen sensitivity --bike NAME_OR_FILE [--by weave|capsize|max] [--top N]
    bikegen map --bike NAME_OR_FILE --vary c=-0.05:0.2:200 --vary lam=0:0.6:200 [--vmax 10] --plot map.png
    bikegen simulate --bike NAME_OR_FILE --speed 5 --roll-rate 0.5 --duration 10 [--plot] [--csv]
    bikegen simulate --model rocking --amplitude 0.05 [--plot]
    bikegen claims
    bikegen explore [--port N] [--no-browser] [--host H]

Ranges are ``start:stop:count``. User mistakes give a one-line error and exit status 2.
"""

import argparse
import json
import pathlib
import sys

import numpy as np


class UserError(Exception):
    """A mistake in the command line or its inputs: printed as one line, no traceback."""


def parse_range(text, what="range"):
    """``start:stop:count`` -> numpy array (count >= 1)."""
    try:
        start, stop, count = text.split(":")
        start, stop, count = float(start), float(stop), int(count)
    except ValueError:
        raise UserError(f"bad {what} {text!r}: expected start:stop:count, e.g. 0:10:101") from None
    if count < 1:
        raise UserError(f"bad {what} {text!r}: count must be at least 1")
    if not (np.isfinite(start) and np.isfinite(stop)):
        raise UserError(f"bad {what} {text!r}: start and stop must be finite")
    return np.linspace(start, stop, count)


def progress(done, total, label, stream=None):
    """A one-line progress indicator on stderr."""
    stream = stream if stream is not None else sys.stderr
    if stream.isatty() or done == total:
        stream.write(f"\r{label}: {done}/{total}" + ("\n" if done == total else ""))
        stream.flush()


def _bike(name):
    from . import bicycles
    try:
        return bicycles.load(name)
    except (ValueError, OSError) as exc:
        raise UserError(str(exc)) from None


def cmd_bikes(args):
    """List the bicycles known by name."""
    from . import bicycles
    print("\n".join(bicycles.names()))


def cmd_boundaries(args):
    """Closed-form weave and capsize speeds and the stable intervals (m/s)."""
    from bikegen import whipple
    b = whipple.boundaries(_bike(args.bike))
    weave = [v for v in b["weave"] if np.isfinite(v)]
    print("weave speed(s):   " + (", ".join(f"{v:.6f}" for v in weave) or "none") + " m/s")
    cap = b["capsize"][0]
    print("capsize speed:    " + (f"{cap:.6f} m/s" if np.isfinite(cap) else "none"))
    if b["stable"]:
        for lo, hi in b["stable"]:
            print(f"stable for        {lo:.6f} < v < {hi:.6f} m/s")
    else:
        print("stable for        no speed v > 0")


def cmd_eig(args):
    """Eigenvalues (1/s) versus speed, modes followed and named; optional mode shapes, CSV, figure."""
    from bikegen import whipple
    from . import modes
    p = _bike(args.bike)
    speeds = parse_range(args.speeds, "--speeds")
    eig = modes.track(whipple.eigenvalues(p, speeds))
    names = modes.label(eig)
    vectors = modes.eigenvectors(whipple.state_space(p, speeds)[0], eig) if args.vectors else None
    if args.csv:
        header = ["v"] + [f"{n}_{k}_{part}" for k, n in enumerate(names) for part in ("re", "im")]
        cols = [speeds] + [f(eig[:, k]) for k in range(4) for f in (np.real, np.imag)]
        if vectors is not None:
            header += [f"{n}_{k}_{dof}_{part}" for k, n in enumerate(names)
                       for dof in ("roll", "steer") for part in ("re", "im")]
            cols += [f(vectors[:, k, j]) for k in range(4) for j in range(2)
                     for f in (np.real, np.imag)]
        np.savetxt(args.csv, np.column_stack(cols), delimiter=",", header=",".join(header),
                   comments="")
        print(f"wrote {args.csv}")
    if args.plot:
        from . import plots
        plots.eigenvalues_vs_speed(speeds, eig, whipple.boundaries(p), title=f"{args.bike}",
                                   path=args.plot)
        print(f"wrote {args.plot}")
    if not args.csv and not args.plot:
        print(f"{'v':>9}  " + "  ".join(f"{n:>22}" for n in names))
        for i, (v, row) in enumerate(zip(speeds, eig)):
            print(f"{v:9.4f}  " + "  ".join(f"{z.real:+.6f}{z.imag:+.6f}j".rjust(22) for z in row))
            if vectors is not None:
                print(f"{'':9}  " + "  ".join(
                    f"steer/roll {vectors[i, k, 1] / vectors[i, k, 0]:+.3f}".rjust(22)
                    if abs(vectors[i, k, 0]) > 1e-12 else "roll 0".rjust(22) for k in range(4)))


def _vary(spec, names):
    if "=" not in spec:
        raise UserError(f"bad --vary {spec!r}: expected NAME=start:stop:count")
    name, rng = spec.split("=", 1)
    if name not in names:
        raise UserError(f"bad --vary {spec!r}: unknown parameter {name!r}")
    return name, parse_range(rng, f"--vary {name}")


def stability_map(p, xname, xs, yname, ys, vmax, chunk=20000, report=None):
    """Width (m/s) of the stable speed range in (0, vmax) over a grid of two parameters:
    array (len(ys), len(xs)), from the closed-form boundaries."""
    from bikegen import whipple
    X, Y = np.meshgrid(xs, ys)
    flat = X.size
    width = np.empty(flat)
    for start in range(0, flat, chunk):
        stop = min(start + chunk, flat)
        q = dict(p)
        q[xname] = X.ravel()[start:stop]
        q[yname] = Y.ravel()[start:stop]
        coef = whipple.coefficients(q)
        width[start:stop] = whipple.stable_width(coef, vmax)
        if report:
            report(stop, flat)
    return width.reshape(X.shape)


def cmd_map(args):
    """Width of the stable speed range over a grid of two parameters, as an image (and CSV)."""
    from bikegen import whipple
    p = _bike(args.bike)
    if len(args.vary) != 2:
        raise UserError("map needs exactly two --vary NAME=start:stop:count")
    (xn, xs), (yn, ys) = (_vary(s, whipple.PARAMETERS) for s in args.vary)
    width = stability_map(p, xn, xs, yn, ys, args.vmax,
                          report=lambda d, t: progress(d, t, "designs"))
    if args.csv:
        np.savetxt(args.csv, width, delimiter=",",
                   header=f"rows {yn} {ys[0]}:{ys[-1]}:{ys.size}; cols {xn} {xs[0]}:{xs[-1]}:{xs.size}")
        print(f"wrote {args.csv}")
    from . import plots
    path = args.plot or "stability_map.png"
    plots.stability_map(xs, ys, width, xn, yn, args.vmax, path=path,
                        mark=(p[xn], p[yn]), title=f"{args.bike}: width of the stable speed range")
    print(f"wrote {path}")
    print(f"stable somewhere below {args.vmax:g} m/s for {np.mean(width > 0):.1%} of the designs")


def cmd_simulate(args):
    """Simulate the nonlinear Whipple model (or the rocking plant loops) and report/plot roll and steer."""
    if args.model == "rocking":
        from . import rocking
        res = rocking.simulate_rocking(args.amplitude)
        print(f"rocking at v_re = 0 with speed reference +-{args.amplitude} m/s: "
              + ("stable" if res.get("stable", False) else "loses stability"))
        if args.plot:
            rocking.rocking_figure(args.plot, amplitudes=[args.amplitude])
            print(f"wrote {args.plot}")
        return
    from bikegen import whipple_nonlinear as wn
    p = wn.parameters(_bike(args.bike))
    if args.duration <= 0:
        raise UserError("--duration must be positive")
    t = np.linspace(0.0, args.duration, int(round(args.duration * 100)) + 1)
    q0 = wn.configuration(p, roll=args.roll, steer=0.0)
    rR = float(p["rR"])
    traj = wn.simulate(p, q0, [args.roll_rate, -args.speed / rR, 0.0], t)
    roll, steer = traj.q[:, 3], traj.q[:, 6]
    print(f"final roll {np.degrees(roll[-1]):+.3f} deg, steer {np.degrees(steer[-1]):+.3f} deg "
          f"after {traj.t[-1]:.2f} s; max |roll| {np.degrees(np.abs(roll).max()):.3f} deg")
    if args.csv:
        np.savetxt(args.csv, np.column_stack([traj.t, traj.q, traj.u]), delimiter=",",
                   header="t," + ",".join(f"q{k}" for k in range(1, 9)) + ","
                   + ",".join(f"u{k}" for k in range(1, 9)), comments="")
        print(f"wrote {args.csv}")
    if args.plot:
        from . import plots
        plots.roll_steer(traj.t, roll, steer, title=f"{args.bike} at {args.speed:g} m/s",
                         path=args.plot)
        print(f"wrote {args.plot}")


def cmd_claims(args):
    """Summary of the claims ledger: verdict counts per document."""
    from bikegen import generated
    path = pathlib.Path(generated.__file__).resolve().parent / "claims.json"
    ledger = json.loads(path.read_text())
    data = ledger["claims"]
    sources = sorted({c["id"].split(":")[0] for c in data})
    verdicts = [v["verdict"] for v in ledger["verdicts"]]      # in ledger order
    print(f"{'document':<10}" + "".join(f"{v:>18}" for v in verdicts) + f"{'total':>8}")
    for s in sources:
        rows = [c for c in data if c["id"].startswith(s + ":")]
        print(f"{s:<10}" + "".join(f"{sum(c['verdict'] == v for c in rows):>18}" for v in verdicts)
              + f"{len(rows):>8}")
    if args.verdict:
        for c in data:
            if c["verdict"] == args.verdict:
                print(f"{c['id']}: {c['where']}")
    print(f"full ledger: {path.with_name('CLAIMS.md')}")


def build_parser():
    """The argparse parser of the ``bikegen`` command."""
    ap = argparse.ArgumentParser(prog="bikegen", description="bicycle dynamics kernels")
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("bikes", help="list the bicycles known by name")
    s.set_defaults(func=cmd_bikes)
    s = sub.add_parser("boundaries", help="weave and capsize speeds and the stable range")
    s.add_argument("--bike", default="benchmark")
    s.set_defaults(func=cmd_boundaries)
    s = sub.add_parser("eig", help="eigenvalues versus speed, modes followed and named")
    s.add_argument("--bike", default="benchmark")
    s.add_argument("--speeds", default="0:10:101")
    s.add_argument("--vectors", action="store_true",
                   help="also the eigenvectors' roll and steer components (mode shapes)")
    s.add_argument("--plot")
    s.add_argument("--csv")
    s.set_defaults(func=cmd_eig)
    s = sub.add_parser("sensitivity", help="ranked sensitivities of the weave and capsize speeds")
    s.add_argument("--bike", default="benchmark")
    s.add_argument("--by", choices=("weave", "capsize", "max"), default="weave")
    s.add_argument("--top", type=int)
    s.set_defaults(func=cmd_sensitivity)
    s = sub.add_parser("map", help="stability map over two parameters")
    s.add_argument("--bike", default="benchmark")
    s.add_argument("--vary", action="append", default=[], metavar="NAME=start:stop:count")
    s.add_argument("--vmax", type=float, default=10.0, help="speeds considered: 0 < v < vmax")
    s.add_argument("--plot")
    s.add_argument("--csv")
    s.set_defaults(func=cmd_map)
    s = sub.add_parser("simulate", help="the nonlinear bicycle, or the rocking plant loops")
    s.add_argument("--model", choices=("whipple", "rocking"), default="whipple")
    s.add_argument("--bike", default="benchmark")
    s.add_argument("--speed", type=float, default=5.0, help="forward speed, m/s")
    s.add_argument("--roll", type=float, default=0.0, help="initial roll, rad")
    s.add_argument("--roll-rate", type=float, default=0.5, help="initial roll rate, rad/s")
    s.add_argument("--duration", type=float, default=10.0, help="seconds")
    s.add_argument("--amplitude", type=float, default=0.05, help="rocking speed reference, m/s")
    s.add_argument("--plot")
    s.add_argument("--csv")
    s.set_defaults(func=cmd_simulate)
    s = sub.add_parser("claims", help="summary of the claims ledger")
    s.add_argument("--verdict", help="also list the claims with this verdict")
    s.set_defaults(func=cmd_claims)
    from . import explore          # the explorer's options and entry point live in its package
    s = sub.add_parser("explore", help=explore.HELP)
    explore.add_arguments(s)
    s.set_defaults(func=explore.command)
    return ap


def cmd_sensitivity(args):
    """Ranked sensitivities (elasticities) of the weave and capsize speeds."""
    from . import sensitivity, whipple
    rows = whipple.sensitivity_table(_bike(args.bike), by=args.by)
    if args.top is not None:
        if args.top < 1:
            raise UserError(f"--top must be at least 1, got {args.top}")
        rows = rows[:args.top]
    print(f"boundary-speed sensitivities of {args.bike}, ranked by |elasticity| ({args.by}); "
          "elasticity = (p / v) dv/dp")
    print("\n".join(sensitivity.format_table(rows)))


def main(argv=None):
    """Entry point of the ``bikegen`` console script; returns the exit status (2 for user mistakes)."""
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except UserError as exc:
        print(f"bikegen: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, TypeError) as exc:   # invalid parameter values, e.g. from a file
        print(f"bikegen: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
