#!/usr/bin/env python
"""Generate ``rider_lean_reference.json``: an independent reference for the leaning-rider model
computed by BicycleParameters itself (not by bikegen).

BicycleParameters' ``MooreRiderLean2012Model`` is the linearization of Moore (2012)'s leaning
rider model extracted from the source code of the dissertation (Autolev-generated code). For
each parameter set below and each speed this script records the state and input matrices
``form_state_space_matrices`` returns (12 states q1 q2 q3 q4 q6 q7 q8 q9 u4 u6 u7 u9, inputs T4
T7 T9) reduced to the states [q4, q7, q9, u4, u7, u9] (rows and columns 3, 5, 7, 8, 10, 11; the
other states do not feed back into these: checked here, to 1e-12 of the largest entry).

Parameter sets: ``mooreriderlean2012_browser_jason`` (Jason on the Browser) as published, with
the lean joint's passive stiffness and damping of de Lorenzo (k9 = 128 N m/rad, c9 = 50 N m s/rad,
the values Moore 2012 quotes) and with a stiff joint; and random sets around it (every
parameter scaled by a factor in [0.8, 1.2], the products of inertia by the same factor as their
body's moments, the moments of a body by a common factor and within 5 % of it, so the tensors
stay physical; random k9 and c9; numpy's default_rng(2012)).

Run it from the repository root where BicycleParameters 1.5.2 is installed::

    python tests/data/make_rider_lean_reference.py

This script imports nothing from bikegen. The JSON is written next to it.
"""
import json
import math
from pathlib import Path

import numpy as np

import bicycleparameters
from bicycleparameters.models import MooreRiderLean2012Model
from bicycleparameters.parameter_dicts import mooreriderlean2012_browser_jason
from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet

HERE = Path(__file__).resolve().parent
OUT_FILE = HERE / "rider_lean_reference.json"
KEEP = [3, 5, 7, 8, 10, 11]
SPEEDS = [0.0, 0.5, 1.0, 2.0, 3.0, 4.5, 6.0, 8.0, 10.0, -2.0]
BODIES = {"c": ("ic11", "ic22", "ic31", "ic33"), "e": ("ie11", "ie22", "ie31", "ie33"),
          "g": ("ig11", "ig22", "ig31", "ig33"), "d": ("id11", "id22"), "f": ("if11", "if22")}


def f17(x):
    x = float(x)
    return float(repr(x)) if math.isfinite(x) else None


def parameter_sets():
    base = {k: v for k, v in mooreriderlean2012_browser_jason.items() if k != "v"}
    sets = [("browser-jason", dict(base)),
            ("browser-jason-lorenzo", dict(base, k9=128.0, c9=50.0)),
            ("browser-jason-stiff", dict(base, k9=2000.0, c9=5.0))]
    rng = np.random.default_rng(2012)
    for k in range(5):
        p = {}
        factors = {body: rng.uniform(0.8, 1.2) for body in BODIES}
        for name, value in base.items():
            body = next((b for b, names in BODIES.items() if name in names), None)
            if name == "g":
                p[name] = value
            elif body is not None:
                p[name] = value * factors[body] * (rng.uniform(0.95, 1.05)
                                                   if name[2:] in ("11", "22", "33") else 1.0)
            else:
                p[name] = value * rng.uniform(0.8, 1.2)
        p["k9"] = float(rng.uniform(0.0, 400.0))
        p["c9"] = float(rng.uniform(0.0, 60.0))
        sets.append((f"random-{k}", p))
    return sets


def main():
    out = {"generator": "tests/data/make_rider_lean_reference.py",
           "bicycleparameters": bicycleparameters.__version__,
           "states": ["q4", "q7", "q9", "u4", "u7", "u9"], "inputs": ["T4", "T7", "T9"],
           "speeds": SPEEDS, "sets": []}
    for name, p in parameter_sets():
        model = MooreRiderLean2012Model(MooreRiderLean2012ParameterSet(dict(p, v=1.0)))
        a_list, b_list = [], []
        for v in SPEEDS:
            A, B = model.form_state_space_matrices(v=v)
            others = [k for k in range(12) if k not in KEEP]
            leak = np.abs(A[np.ix_(KEEP, others)]).max()
            assert leak <= 1e-12 * np.abs(A).max(), f"reduced states are not closed ({leak})"
            a_list.append([[f17(x) for x in row] for row in A[np.ix_(KEEP, KEEP)]])
            b_list.append([[f17(x) for x in row] for row in B[KEEP]])
        out["sets"].append({"name": name, "parameters": {k: f17(x) for k, x in sorted(p.items())},
                            "A": a_list, "B": b_list})
    OUT_FILE.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {OUT_FILE}")


if __name__ == "__main__":
    main()
