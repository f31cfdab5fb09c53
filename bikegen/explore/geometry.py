"""The side view of a bicycle from its benchmark parameters (Meijaard et al. 2007, Fig. 1), as
BicycleParameters draws it: the wheels, the steer axis, the fork offset, the trail and the
mass centres, sized by mass. Coordinates in the plane of the bicycle: x forward from the rear
contact point, height h = -z up (m).
"""

import math

#: The benchmark parameters that fix the side view (wheelbase, trail, steer axis tilt, wheel
#: radii); mass centres are drawn for every body with mass m<X> at (x<X>, z<X>).
REQUIRED = frozenset(("w", "c", "lam", "rR", "rF"))


def supported(names):
    """True when a model's parameters include the benchmark geometry."""
    return REQUIRED <= set(names)


def _bodies(p, meanings):
    """(label, x, height, mass) of every mass centre: the wheels at their hubs, each body X
    with parameters mX, xX, zX at (xX, -zX), labelled by the meaning of mX less 'mass'."""
    out = [("rear wheel", 0.0, p["rR"], p.get("mR")), ("front wheel", p["w"], p["rF"], p.get("mF"))]
    for name in sorted(p):
        if name.startswith("m") and len(name) > 1:
            body = name[1:]
            if f"x{body}" in p and f"z{body}" in p:
                label = meanings.get(name, body).replace("mass", "").strip() or body
                out.append((label, p[f"x{body}"], -p[f"z{body}"], p[name]))
    return [b for b in out if b[3] is not None]


def side_view(p, meanings=None):
    """The drawing's elements for one design ``p`` (a dict of floats; ``meanings``: parameter
    name -> meaning, for the bodies' labels):

    - ``wheels``: [{body, x, h, r}] (hub position and radius, m);
    - ``steer_axis``: [[x, h], [x, h]], from the ground to above the highest point drawn;
    - ``fork_offset``: [[x, h] of the front hub, [x, h] of its foot on the steer axis] and
      ``offset`` (m), positive ahead of the axis: d = rF sin(lam) - c cos(lam);
    - ``trail``: [[w, 0], [w + c, 0]] (the front contact and the steer axis' ground point);
    - ``mass_centres``: [{body, x, h, mass, relative}] (relative = mass / the largest mass)
      and ``total``: {x, h, mass}, the whole bicycle's mass centre.
    """
    w, c, lam, rR, rF = (float(p[k]) for k in ("w", "c", "lam", "rR", "rF"))
    bodies = _bodies(p, meanings or {})
    top = max([2.0 * rR, 2.0 * rF] + [h for _, _, h, _ in bodies]) * 1.15
    ground = (w + c, 0.0)
    axis = (-math.sin(lam), math.cos(lam))              # along the steer axis, upwards
    s_top = top / axis[1] if axis[1] > 0 else top
    hub = (w, rF)
    s_foot = (hub[0] - ground[0]) * axis[0] + (hub[1] - ground[1]) * axis[1]
    foot = (ground[0] + s_foot * axis[0], ground[1] + s_foot * axis[1])
    heaviest = max((m for *_, m in bodies), default=0.0)
    total_mass = sum(m for *_, m in bodies)
    centres = [{"body": b, "x": float(x), "h": float(h), "mass": float(m),
                "relative": float(m / heaviest) if heaviest > 0 else 0.0}
               for b, x, h, m in bodies]
    total = {"x": sum(m * x for _, x, _, m in bodies) / total_mass if total_mass > 0 else None,
             "h": sum(m * h for _, _, h, m in bodies) / total_mass if total_mass > 0 else None,
             "mass": total_mass}
    return {"wheels": [{"body": "rear wheel", "x": 0.0, "h": rR, "r": rR},
                       {"body": "front wheel", "x": w, "h": rF, "r": rF}],
            "steer_axis": [list(ground), [ground[0] + s_top * axis[0], s_top * axis[1]]],
            "fork_offset": [list(hub), list(foot)],
            "offset": rF * math.sin(lam) - c * math.cos(lam),
            "trail": [[w, 0.0], [w + c, 0.0]],
            "mass_centres": centres, "total": total}
