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

from . import params as _params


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


class ModelParameters:
    """A model's parameters as its spec declares them, shared by the runtimes of its analyses:
    the names in kernel order, validation by the spec's rules, the nominal sets, parameter
    files."""

    def __init__(self, spec):
        self.names = parameter_names(spec)
        #: {parameter: unit}, e.g. {'c': 'm', 'lam': 'rad', ...}
        self.units = {p["name"]: p["unit"] for p in spec["parameters"]}
        self._checks = _params.rule_checks(spec["rules"])
        self._nominal = {k: dict(v) for k, v in spec["nominal"].items()}

    def parameters(self, p):
        """Validate ``p`` once; the returned object can be passed to every function here."""
        return _params.validate(p, self.names, self._checks)

    validate = parameters

    def nominal(self, name=None):
        """A nominal parameter set of the spec (the first one when ``name`` is None), as a
        dict."""
        return dict(self._nominal[name or next(iter(self._nominal))])

    def load_parameters(self, path, uncertainties=False, check=False):
        """Parameters from a BicycleParameters-style ``name = value[+/-uncertainty]`` file.

        Names that are not parameters of this model are ignored (with a warning naming
        them), missing ones are an error naming the file. With ``check=True`` the values are
        validated too, an invalid one naming the file and line (otherwise that is left to
        their use). With ``uncertainties=True`` returns (values, uncertainties).
        """
        return _params.load_parameters(path, self.names, uncertainties=uncertainties,
                                       checks=self._checks if check else None)

    def parse_parameters(self, text, source, uncertainties=False, check=False):
        """:meth:`load_parameters` of a file's text already in memory (e.g. an upload);
        errors name ``source`` and the line."""
        return _params.parse_parameters(text, self.names, source, uncertainties=uncertainties,
                                        checks=self._checks if check else None)

    def format_parameters(self, p):
        """The BicycleParameters-style file text of one design ``p`` (values written exactly)."""
        return _params.format_parameters(p, self.names)
