"""The generated model specs (``bikegen/generated/<model>.spec.json``, rendered by ``make
derive`` from the model modules in derive/models/): the one source, at run time, of every
model's parameters (names, meanings, units, validity rules, nominal sets), of each analysis's
layouts (coordinates, speeds, coefficients, kernel inputs and outputs) and of its C entry
points and error codes.
"""

import functools
import importlib
import json
import pathlib


def _generated():
    return importlib.import_module("bikegen.generated")


def directory():
    """The directory of the generated kernels and specs."""
    return pathlib.Path(_generated().__file__).resolve().parent


@functools.lru_cache(maxsize=None)
def registry():
    """{model name: {"title", "analyses": {analysis: generated module name}}}."""
    with open(directory() / "models.json", encoding="utf-8") as fh:
        return json.load(fh)["models"]


@functools.lru_cache(maxsize=None)
def model(name):
    """The spec of model ``name`` (a dict; treat it as read-only)."""
    if name not in registry():
        raise KeyError(f"unknown model {name!r}; known: {', '.join(sorted(registry()))}")
    with open(directory() / f"{name}.spec.json", encoding="utf-8") as fh:
        return json.load(fh)


def analysis(name, which):
    """(model spec, analysis spec, generated numpy kernel module) of one model's analysis."""
    spec = model(name)
    try:
        part = spec["analyses"][which]
    except KeyError:
        raise KeyError(f"model {name!r} has no {which!r} analysis; it has "
                       f"{', '.join(spec['analyses'])}") from None
    kernels = importlib.import_module(f"bikegen.generated.{part['module']}")
    return spec, part, kernels


def parameter_names(spec):
    return tuple(p["name"] for p in spec["parameters"])
