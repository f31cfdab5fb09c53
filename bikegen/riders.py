"""Riders as rigid bodies on the Whipple bicycle.

A rider is one rigid body in the benchmark's form (Meijaard et al. 2007): mass ``mB`` (kg),
mass centre ``xB``, ``zB`` (m, SAE axes with the origin at the rear contact point, x forward,
z down) and inertia tensor about its own mass centre ``IBxx``, ``IByy``, ``IBzz``, ``IBxz``
(kg m^2; ``IBxz`` is the tensor component, minus the product of inertia, as for the
bicycle's body B). These are the names of body B among the Whipple parameters
(:data:`PARAMETERS`), because a rider rides fixed to the rear frame B, and this is the form
of BicycleParameters' rider files (``<Rider><Bicycle>Benchmark.txt``; the ones it publishes
ship in bikegen/data/riders, BSD-2-Clause, see SOURCE.md there).

:func:`with_rider` merges the rider into body B: with bodies i = bicycle B and rider of mass
m_i, mass centre (x_i, z_i) and inertia I_i about it,

    m   = sum m_i
    x   = sum m_i x_i / m,      z = sum m_i z_i / m
    dx_i = x_i - x,             dz_i = z_i - z
    Ixx = sum Ixx_i + m_i dz_i^2
    Iyy = sum Iyy_i + m_i (dx_i^2 + dz_i^2)
    Izz = sum Izz_i + m_i dx_i^2
    Ixz = sum Ixz_i - m_i dx_i dz_i

(the parallel-axis theorem, I_G = sum I_i + m_i (|d_i|^2 E - d_i d_i^T), both bodies in the
plane y = 0). It does what BicycleParameters' ``Bicycle.add_rider`` does with its
precomputed rider files.

:func:`combine_uncertainties` carries the files' standard deviations through these formulas
(first order, independent inputs; ``with_rider(p, rider, uncertainties=(bicycle's, rider's))``
and ``bicycle_with_rider(..., uncertainties=True)``), in the form ``bikegen.uncertainty``
takes.

A bicycle whose body B already includes a rider (the benchmark set does: its B is the rear
frame with a rigid rider) gets a second one from :func:`with_rider`, which sees only numbers
and cannot tell; :func:`bicycle_with_rider`, which takes bicycles by name or file, refuses
the shipped ones that include a rider (:data:`BICYCLES_WITH_RIDER`).
"""

import pathlib
import re

import numpy as np

from . import bicycles as _bicycles
from . import params as _params
from . import spec as _spec

DATA = pathlib.Path(__file__).resolve().parent / "data" / "riders"
SUFFIX = "Benchmark.txt"

#: Shipped bicycles (names of :func:`bikegen.bicycles.names`) whose body B already includes a
#: rider (bikegen/data/bicycles/SOURCE.md).
BICYCLES_WITH_RIDER = ("benchmark",)
#: A rider file's lateral mass-centre offset ``yB`` (m) within this is ignored (the Whipple
#: model is symmetric about its x-z plane); a larger one is an error.
LATERAL_TOLERANCE = 1e-6
LATERAL = "yB"

_BODY = "B"
#: A benchmark name of a body's mass, mass-centre coordinate or inertia component: the
#: quantity, the body's letter, the axes of an inertia component (mB, xB, zB, IBxx, IBxz).
_BODY_NAME = re.compile(r"(?:[mxz]|I(?=[A-Z](?:xx|yy|zz|xz)$))(?P<body>[A-Z])(?:xx|yy|zz|xz)?")


def _of_body(name, body=_BODY):
    m = _BODY_NAME.fullmatch(name)
    return m is not None and m.group("body") == body


def _whipple_spec():
    return _spec.model("whipple")


#: The rider's parameters: body B's among the Whipple parameters, in kernel order.
PARAMETERS = tuple(n for n in _spec.parameter_names(_whipple_spec()) if _of_body(n))


def _rider_rules(spec):
    """The spec's validity rules restricted to body B's parameters, labelled for the rider."""
    rules = []
    for rule in spec["rules"]:
        if rule["rule"] in ("positive", "nonnegative"):
            names = [n for n in rule["names"] if n in PARAMETERS]
            if names:
                rules.append(dict(rule, names=names))
        elif rule["rule"] == "inertia" and set(c for c in rule["components"] if c) \
                <= set(PARAMETERS):
            rules.append(dict(rule, body="rider"))
    return rules


_CHECKS = _params.rule_checks(_rider_rules(_whipple_spec()))


# --- shipped riders ------------------------------------------------------------------------

def _split(stem):
    """(rider, bicycle) of a file stem such as 'JasonBrowser': the bicycle is the longest
    shipped bicycle name that ends the stem (None if none does)."""
    low = stem.lower()
    found = [b for b in _bicycles.names() if low.endswith(b) and len(b) < len(low)]
    if not found:
        return low, None
    bike = max(found, key=len)
    return low[: -len(bike)], bike


def _shipped():
    """{name: (path, rider, bicycle)} of the shipped rider files, name 'rider-bicycle'."""
    out = {}
    for p in sorted(DATA.glob("*" + SUFFIX)):
        rider, bike = _split(p.name[: -len(SUFFIX)])
        out[f"{rider}-{bike}" if bike else rider] = (p, rider, bike)
    return out


def names():
    """Names of the shipped riders, 'rider-bicycle' (the rider seated on that bicycle), e.g.
    'jason-browser'."""
    return sorted(_shipped())


def bicycle_of(name):
    """The shipped bicycle a shipped rider was measured on (e.g. 'browser'), or None."""
    return _shipped()[_resolve(name)][2]


def _resolve(name, bicycle=None):
    """The shipped rider's name for ``name`` ('jason-browser', or 'jason' with the bicycle)."""
    shipped = _shipped()
    key = str(name).lower()
    if key in shipped:
        return key
    on = sorted(n for n, (_, rider, _) in shipped.items() if rider == key)
    if not on:
        raise ValueError(f"unknown rider {name!r}; known: {', '.join(names())} (or give a file)")
    if bicycle is not None:
        want = f"{key}-{str(bicycle).lower()}"
        if want in shipped:
            return want
        raise ValueError(f"rider {name!r} has no file for bicycle {bicycle!r}; it was measured "
                         f"on: {', '.join(on)} (name one to use it on another bicycle)")
    if len(on) == 1:
        return on[0]
    raise ValueError(f"rider {name!r} was measured on several bicycles: {', '.join(on)}; "
                     "name one")


def path(name, bicycle=None):
    """The file of a shipped rider: 'jason-browser', or 'jason' with ``bicycle='browser'``."""
    return _shipped()[_resolve(name, bicycle)][0]


# --- files and validation --------------------------------------------------------------------

def _located(path, entries, message):
    """``message`` prefixed with the file and the line(s) of the parameters it names."""
    named = [n for n in PARAMETERS if re.search(rf"\b{n}\b", message) and n in entries]
    if len(named) == 1:
        return f"{path}:{entries[named[0]][2]}: {message}"
    if named:
        lines = ", ".join(str(entries[n][2]) for n in named)
        return f"{path}: {message} (lines {lines})"
    return f"{path}: {message}"


def load(name_or_path, bicycle=None, uncertainties=False):
    """A rider as a dict of :data:`PARAMETERS` (floats), from a shipped name or a file.

    ``name_or_path``: a path of a BicycleParameters-style ``name = value[+/-u]`` file, or a
    shipped rider (:func:`names`): 'jason-browser', or 'jason' with ``bicycle='browser'`` (the
    file of that rider measured on that bicycle). Names other than :data:`PARAMETERS` and
    ``yB`` are ignored; ``yB`` must lie within :data:`LATERAL_TOLERANCE`. Errors are one line
    naming the file, the line and the parameter. With ``uncertainties=True`` returns (values,
    uncertainties), as ``whipple.load_parameters`` does.
    """
    candidate = pathlib.Path(name_or_path)
    if not candidate.is_file() and (candidate.suffix or len(candidate.parts) > 1):
        raise ValueError(f"rider file {str(name_or_path)!r} not found")
    file = candidate if candidate.is_file() else path(str(name_or_path), bicycle)
    entries = _params.read_parameter_file(file, PARAMETERS + (LATERAL,))
    return _from_entries(entries, file, uncertainties)


def parse(text, source="<text>", uncertainties=False):
    """:func:`load` of a rider file's text already in memory (a str or an iterable of lines);
    ``source`` is the name its errors give in place of a file's path (an uploaded file's
    name)."""
    entries = _params.parameter_entries(text, PARAMETERS + (LATERAL,), source)
    return _from_entries(entries, source, uncertainties)


def _from_entries(entries, file, uncertainties):
    """The rider of parsed entries (``params.parameter_entries``), checked; errors name
    ``file`` and the line."""
    missing = [n for n in PARAMETERS if n not in entries]
    if missing:
        raise ValueError(f"{file}: missing rider parameter(s): " + ", ".join(missing))
    if LATERAL in entries and not abs(entries[LATERAL][0]) <= LATERAL_TOLERANCE:
        raise ValueError(f"{file}:{entries[LATERAL][2]}: {LATERAL} = {entries[LATERAL][0]!r} m: "
                         f"the rider's mass centre must lie in the bicycle's plane of symmetry "
                         f"(|{LATERAL}| <= {LATERAL_TOLERANCE:g} m)")
    values = {n: entries[n][0] for n in PARAMETERS}
    try:
        rider_parameters(values)
    except ValueError as exc:
        raise ValueError(_located(file, entries, str(exc))) from None
    if uncertainties:
        return values, {n: entries[n][1] for n in PARAMETERS}
    return values


def rider_parameters(rider):
    """Validate a rider (a mapping of :data:`PARAMETERS` to floats or arrays): finite numbers,
    positive mass, an inertia tensor with nonnegative principal moments obeying the triangle
    inequality (the rules of the Whipple spec for body B). Returns a validated
    ``bikegen.params.Parameters``; errors say 'rider:' and name the parameter."""
    if isinstance(rider, _params.Parameters):
        if rider.names == PARAMETERS:
            return rider
        raise ValueError("rider: Parameters object was validated for another model")
    if hasattr(rider, "keys") and LATERAL in rider:
        y = np.asarray(rider[LATERAL], dtype=float)
        if not (np.abs(y) <= LATERAL_TOLERANCE).all():
            raise ValueError(f"rider: parameter {LATERAL!r}: the mass centre must lie in the "
                             f"bicycle's plane of symmetry (|{LATERAL}| <= "
                             f"{LATERAL_TOLERANCE:g} m)")
        rider = {k: v for k, v in rider.items() if k != LATERAL}
    try:
        return _params.validate(rider, PARAMETERS, _CHECKS)
    except (TypeError, ValueError) as exc:
        text = str(exc)
        raise type(exc)(text if text.startswith("rider") else f"rider: {text}") from None


# --- the combination -------------------------------------------------------------------------

def combine(a, b):
    """Two rigid bodies in the x-z plane merged into one: ``a``, ``b`` map :data:`PARAMETERS`
    (mass, mass centre, inertia about it) to floats or arrays that broadcast; returns the same
    names for the combined body (see the module's formulas)."""
    ma, mb = a["mB"], b["mB"]
    m = ma + mb
    x = (ma * a["xB"] + mb * b["xB"]) / m
    z = (ma * a["zB"] + mb * b["zB"]) / m
    dxa, dza, dxb, dzb = a["xB"] - x, a["zB"] - z, b["xB"] - x, b["zB"] - z
    return {
        "mB": m, "xB": x, "zB": z,
        "IBxx": a["IBxx"] + b["IBxx"] + ma * dza * dza + mb * dzb * dzb,
        "IByy": a["IByy"] + b["IByy"] + ma * (dxa * dxa + dza * dza) + mb * (dxb * dxb + dzb * dzb),
        "IBzz": a["IBzz"] + b["IBzz"] + ma * dxa * dxa + mb * dxb * dxb,
        "IBxz": a["IBxz"] + b["IBxz"] - ma * dxa * dza - mb * dxb * dzb,
    }


#: Step of the complex-step derivatives of :func:`combine_uncertainties`, relative to
#: max(1, |x|) (any tiny step is exact: no difference is taken).
COMPLEX_STEP = 1e-30


def combine_uncertainties(a, ua, b, ub):
    """Standard deviations of :func:`combine`'s outputs from those of its inputs: ``a``, ``b``
    the two bodies (mappings of :data:`PARAMETERS`), ``ua``, ``ub`` their standard deviations
    (same names and units; floats or arrays that broadcast). First order, every input an
    independent normal (the convention of ``bikegen.uncertainty``): sigma_j^2 = sum_k
    (d out_j / d in_k sigma_k)^2, with the derivatives of the combination's formulas taken by
    the complex step (exact to rounding: the formulas are rational). The outputs are correlated
    (every one depends on both masses); these are their marginal standard deviations."""
    bodies = ({n: np.asarray(a[n], dtype=float) for n in PARAMETERS},
              {n: np.asarray(b[n], dtype=float) for n in PARAMETERS})
    sigmas = ({n: np.asarray(ua[n], dtype=float) for n in PARAMETERS},
              {n: np.asarray(ub[n], dtype=float) for n in PARAMETERS})
    var = {n: 0.0 for n in PARAMETERS}
    for side in (0, 1):
        for k in PARAMETERS:
            step = COMPLEX_STEP * np.maximum(1.0, np.abs(bodies[side][k]))
            moved = [dict(bodies[0]), dict(bodies[1])]
            moved[side][k] = bodies[side][k] + 1j * step
            out = combine(*moved)
            for n in PARAMETERS:
                var[n] = var[n] + (np.imag(out[n]) / step * sigmas[side][k]) ** 2
    return {n: np.sqrt(v) for n, v in var.items()}


def _sigmas(u, names, what):
    """A mapping of standard deviations for ``names``: all present, finite, nonnegative."""
    if not hasattr(u, "keys"):
        raise TypeError(f"{what} uncertainties must be a mapping of parameter name -> "
                        f"standard deviation")
    missing = [n for n in names if n not in u]
    if missing:
        raise ValueError(f"{what} uncertainties: missing parameter(s): " + ", ".join(missing))
    out = {}
    for n in names:
        x = np.asarray(u[n], dtype=float)
        if not (np.isfinite(x) & (x >= 0)).all():
            raise ValueError(f"{what} uncertainties: parameter {n!r} must be a finite "
                             f"standard deviation >= 0, got {u[n]!r}")
        out[n] = x
    return out


def _plain(value):
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def with_rider(p, rider, uncertainties=None):
    """Benchmark parameters of bicycle ``p`` with ``rider`` fixed to its rear frame B.

    ``p``: the 26 Whipple parameters (a mapping or a validated ``whipple.parameters``
    object); ``rider``: a mapping of :data:`PARAMETERS` (e.g. from :func:`load`). Both are
    validated. Arrays broadcast with each other by numpy's rules (n bicycles of shape (n, 1)
    by m riders of shape (1, m) give (n, m) designs). Returns a dict of the 26 parameters:
    body B's replaced by the combination (mass, mass centre, and inertia by the parallel-axis
    theorem, see the module), the others as ``p`` gives them (floats for scalars).

    If ``p``'s body B already includes a rider (the benchmark set's does), the result has both.

    ``uncertainties``: (the bicycle's, the rider's) standard deviations, mappings of the 26
    parameters and of :data:`PARAMETERS` (the second item of ``whipple.load_parameters(path,
    uncertainties=True)`` and of ``load(name, uncertainties=True)``); then returns (values,
    uncertainties) in the form ``bikegen.uncertainty.propagate`` takes: body B's by
    :func:`combine_uncertainties` (first order, independent inputs), the others the
    bicycle's. The combined body's parameters are correlated and are propagated as
    independent by ``bikegen.uncertainty``, as every file's are.
    """
    from . import whipple

    bike = whipple.parameters(p)
    body = rider_parameters(rider)
    out = bike.as_dict()
    a, b = {n: bike[n] for n in PARAMETERS}, {n: body[n] for n in PARAMETERS}
    merged = combine(a, b)
    out.update({n: _plain(v) for n, v in merged.items()})
    if uncertainties is None:
        return out
    if not isinstance(uncertainties, (tuple, list)) or len(uncertainties) != 2:
        raise TypeError("uncertainties must be (bicycle's, rider's) standard deviations")
    ub = _sigmas(uncertainties[0], bike.names, "bicycle")
    ur = _sigmas(uncertainties[1], PARAMETERS, "rider")
    sigma = {n: _plain(ub[n]) for n in bike.names}
    sigma.update({n: _plain(v) for n, v in combine_uncertainties(a, ub, b, ur).items()})
    return out, sigma


def _shipped_bicycle(bike):
    """The shipped bicycle's name for a name or a shipped-style file, else None."""
    text = str(bike)
    if text.lower() in _bicycles.names():
        return text.lower()
    name = pathlib.Path(text).name
    if name.endswith(SUFFIX) and name[: -len(SUFFIX)].lower() in _bicycles.names():
        return name[: -len(SUFFIX)].lower()
    return None


def check_without_rider(bike):
    """ValueError if ``bike`` (a name or a file, as ``bicycles.load`` takes) is a shipped
    bicycle whose body B already includes a rider (:data:`BICYCLES_WITH_RIDER`); otherwise
    the shipped bicycle's name, or None for another file."""
    shipped = _shipped_bicycle(bike)
    if shipped in BICYCLES_WITH_RIDER:
        seats = sorted({b for _, _, b in _shipped().values() if b})
        raise ValueError(f"bicycle {bike!r} already includes a rider in its rear frame B; put "
                         f"the rider on a bicycle without one (the shipped riders were "
                         f"measured on {', '.join(seats)})")
    return shipped


def bicycle_with_rider(bike, rider, uncertainties=False):
    """Benchmark parameters of a bicycle given by name or file (as ``bicycles.load``) with a
    rider given by name or file (as :func:`load`; a rider named without its bicycle, e.g.
    'jason', takes the file measured on this bicycle). The entry point of ``--rider``.

    A shipped bicycle that already includes a rider (:data:`BICYCLES_WITH_RIDER`) is refused
    with a ValueError; for any other bicycle file it is the caller's claim that it holds no
    rider. With ``uncertainties=True`` returns (values, uncertainties) from both files'
    ``value+/-u`` (:func:`with_rider`)."""
    shipped = check_without_rider(bike)
    candidate = pathlib.Path(str(rider))
    hint = None if candidate.is_file() or str(rider).lower() in _shipped() else shipped
    if not uncertainties:
        return with_rider(_bicycles.load(bike), load(rider, bicycle=hint))
    values, sigma = _bicycles.load(bike, uncertainties=True)
    rider_values, rider_sigma = load(rider, bicycle=hint, uncertainties=True)
    return with_rider(values, rider_values, uncertainties=(sigma, rider_sigma))
