"""The ``bikegen`` command line.

    bikegen boundaries --bike NAME_OR_FILE
    bikegen eig --bike NAME_OR_FILE --speeds 0:10:1001 [--plot out.png] [--csv out.csv]
    bikegen bikes

Ranges are ``start:stop:count``. User mistakes give a one-line error and exit status 2.
"""

import argparse
import sys

import numpy as np


class UserError(Exception):
    """A mistake in the command line or its inputs: printed as one line, no traceback."""


def parse_range(text):
    """``start:stop:count`` -> numpy array (count >= 1)."""
    try:
        start, stop, count = text.split(":")
        start, stop, count = float(start), float(stop), int(count)
    except ValueError:
        raise UserError(f"bad range {text!r}: expected start:stop:count, e.g. 0:10:101") from None
    if count < 1:
        raise UserError(f"bad range {text!r}: count must be at least 1")
    return np.linspace(start, stop, count)


def _bike(name):
    from . import bicycles
    try:
        return bicycles.load(name)
    except (ValueError, OSError) as exc:
        raise UserError(str(exc)) from None


def cmd_bikes(args):
    from . import bicycles
    print("\n".join(bicycles.names()))


def cmd_boundaries(args):
    from generated import whipple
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
    from generated import whipple
    from . import modes
    p = _bike(args.bike)
    speeds = parse_range(args.speeds)
    eig = modes.track(whipple.eigenvalues(p, speeds))
    names = modes.label(eig)
    if args.csv:
        header = ["v"] + [f"{n}_{k}_{part}" for k, n in enumerate(names) for part in ("re", "im")]
        cols = [speeds] + [f(eig[:, k]) for k in range(4) for f in (np.real, np.imag)]
        np.savetxt(args.csv, np.column_stack(cols), delimiter=",", header=",".join(header),
                   comments="")
        print(f"wrote {args.csv}")
    if args.plot:
        from . import plots
        plots.eigenvalues_vs_speed(speeds, eig, whipple.boundaries(p), title=f"{args.bike}",
                                   path=args.plot)
        print(f"wrote {args.plot}")
    if not args.csv and not args.plot:
        for v, row in zip(speeds, eig):
            print(f"{v:9.4f}  " + "  ".join(f"{z.real:+.6f}{z.imag:+.6f}j" for z in row))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="bikegen", description="bicycle dynamics kernels")
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("bikes", help="list the bicycles known by name")
    s.set_defaults(func=cmd_bikes)
    s = sub.add_parser("boundaries", help="weave and capsize speeds and the stable range")
    s.add_argument("--bike", default="benchmark")
    s.set_defaults(func=cmd_boundaries)
    s = sub.add_parser("eig", help="eigenvalues versus speed")
    s.add_argument("--bike", default="benchmark")
    s.add_argument("--speeds", default="0:10:101")
    s.add_argument("--plot")
    s.add_argument("--csv")
    s.set_defaults(func=cmd_eig)
    args = ap.parse_args(argv)
    try:
        args.func(args)
    except UserError as exc:
        print(f"bikegen: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, TypeError) as exc:   # invalid parameter values in a file
        print(f"bikegen: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
