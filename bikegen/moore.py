"""The benchmark parameters (Meijaard et al. 2007, Table 1) converted to the parameters of
Moore (2012), Sec. 2.3, the parametrization of the nonlinear model in Moore's coordinates.

Frames (Moore 2012; derive/models/whipple.py): C the rear frame, pitched by q5 so that C.z is the
steer axis (pointing down), D the rear wheel, E the front frame, F the front wheel. Upright,
C and E are the benchmark axes turned by the steer axis tilt lam about y, so that

- d1 (m): distance of the steer axis from the rear wheel centre, along C.x;
- d2 (m): along the steer axis, from the foot of d1 to the foot of d3;
- d3 (m): distance of the front wheel centre from the steer axis, along E.x;
- l1, l2 (m): rear frame mass centre from the rear wheel centre, along C.x and C.z;
- l3, l4 (m): front frame mass centre from the front wheel centre, along E.x and E.z;
- rf, rr (m): wheel radii; mc, md, me, mf (kg): masses of C, D, E, F;
- ic11, ic22, ic33, ic31 (kg m^2): rear frame inertia tensor components in C, about its mass
  centre (ic31 = C.z . I . C.x, a tensor component, like the benchmark's IBxz);
- id11, id22 and if11, if22 (kg m^2): wheel inertias about a diameter and the spin axis;
- ie11, ie22, ie33, ie31 (kg m^2): front frame inertia tensor components in E;
- g (m/s^2).

With s = sin lam, c = cos lam: d1 = c (w + c_t - rR tan lam), d3 = -c (c_t - rF tan lam),
d2 = w s + (rR - rF) c (c_t the trail); l1 = xB c - (zB + rR) s, l2 = xB s + (zB + rR) c;
l3 = (xH - w) c - (zH + rF) s, l4 = (xH - w) s + (zH + rF) c; and the inertia I' = R I R^T
with R the rotation by lam about y, e.g. ic11 = c^2 IBxx + s^2 IBzz - 2 s c IBxz,
ic33 = s^2 IBxx + c^2 IBzz + 2 s c IBxz, ic31 = s c (IBxx - IBzz) + (c^2 - s^2) IBxz. These are
the vectors of derive/models/whipple.py written in C and E (e.g. so - do = (w + c_t) C0.x + rR C0.z,
whose C.x component is d1), and agree with DynamicistToolKit's ``benchmark_to_moore`` (the
conversion BicycleParameters uses; tests/data/make_moore_reference.py).
"""

import numpy as np

from . import spec as _spec

def _rotated(ixx, iyy, izz, ixz, s, c):
    """Components (11, 22, 33, 31) of the tensor [[ixx, 0, ixz], [0, iyy, 0], [ixz, 0, izz]]
    in axes turned by lam about y (x' = c x - s z, z' = s x + c z)."""
    i11 = c * c * ixx + s * s * izz - 2.0 * s * c * ixz
    i33 = s * s * ixx + c * c * izz + 2.0 * s * c * ixz
    i31 = s * c * (ixx - izz) + (c * c - s * s) * ixz
    return i11, iyy, i33, i31


def moore_parameters(p):
    """Moore (2012) parameters of benchmark parameters ``p`` (a mapping of the 26 names of
    ``bikegen.whipple.PARAMETERS`` to floats or arrays, or a validated Parameters object).

    Returns a dict name -> float (one design) or array (broadcast shape of ``p``), the 26
    parameters of the module docstring in the order of the leaning-rider model's parameters
    (BicycleParameters' names, which Moore's Whipple parameters are: the leaning rider's
    without its upper body and lean joint); units in the module docstring.
    """
    from bikegen import whipple   # the 26 names and their validation
    P = whipple.parameters(p)
    a = {name: P[name] for name in P.names}
    lam = a["lam"]
    s, c = np.sin(lam), np.cos(lam)
    trail = a["c"]
    out = {
        "rf": a["rF"], "rr": a["rR"],
        "d1": c * (trail + a["w"] - a["rR"] * np.tan(lam)),
        "d2": a["w"] * s + (a["rR"] - a["rF"]) * c,
        "d3": -c * (trail - a["rF"] * np.tan(lam)),
        "l1": a["xB"] * c - (a["zB"] + a["rR"]) * s,
        "l2": a["xB"] * s + (a["zB"] + a["rR"]) * c,
        "l3": (a["xH"] - a["w"]) * c - (a["zH"] + a["rF"]) * s,
        "l4": (a["xH"] - a["w"]) * s + (a["zH"] + a["rF"]) * c,
        "mc": a["mB"], "md": a["mR"], "me": a["mH"], "mf": a["mF"],
        "id11": a["IRxx"], "id22": a["IRyy"], "if11": a["IFxx"], "if22": a["IFyy"],
        "g": a["g"],
    }
    out["ic11"], out["ic22"], out["ic33"], out["ic31"] = _rotated(
        a["IBxx"], a["IByy"], a["IBzz"], a["IBxz"], s, c)
    out["ie11"], out["ie22"], out["ie33"], out["ie31"] = _rotated(
        a["IHxx"], a["IHyy"], a["IHzz"], a["IHxz"], s, c)
    scalar = P.shape == ()
    order = [name for name in _spec.parameter_names(_spec.model("whipple_rider_lean"))
             if name in out]
    assert len(order) == len(out)
    return {name: (float(out[name]) if scalar else np.array(out[name], dtype=float))
            for name in order}
