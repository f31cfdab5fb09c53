"""How a model module in ``derive/models/`` declares itself.

A model module defines ``MODEL = Model(...)``: its name, title and reference, its parameters
(name, meaning, unit, in kernel order), the validity rules of a parameter set, named nominal
parameter sets, and the analyses that apply to it (``derive.analyses``), each with the
model-specific facts that analysis needs (coordinates, speeds, inputs, ...). The code generator
renders the declaration, with what every analysis adds, into ``generated/<model>.spec.json``,
which the runtime (``bikegen``) reads: the declaration here is the one source of those facts.

Rules (checked by ``bikegen.params``; every error names the parameter):

- ``positive(*names)``: > 0; ``nonnegative(*names)``: >= 0;
- ``magnitude_below(name, limit, message)``: |value| < limit;
- ``inertia(body, ixx, iyy, izz, ixz=None, strict=True)``: the tensor with these components
  (``ixz`` the only product of inertia) is positive definite (``strict``) or semidefinite, and
  its principal moments satisfy the triangle inequality (small violations of measured data
  warn, larger ones are errors).
"""

import dataclasses


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One model parameter: its kernel name, what it is, and its unit."""

    name: str
    meaning: str
    unit: str


def positive(*names):
    return {"rule": "positive", "names": list(names)}


def nonnegative(*names):
    return {"rule": "nonnegative", "names": list(names)}


def magnitude_below(name, limit, message):
    return {"rule": "magnitude_below", "name": name, "limit": float(limit), "message": message}


def inertia(body, ixx, iyy, izz, ixz=None, strict=True):
    return {"rule": "inertia", "body": body, "components": [ixx, iyy, izz, ixz],
            "strict": bool(strict)}


@dataclasses.dataclass(frozen=True)
class Model:
    """The declaration of one model (see the module docstring).

    ``nominal`` maps a set's name to {parameter name: exact SymPy number}; ``analyses`` maps an
    analysis of ``derive.analyses`` to the facts it needs from this model; ``notes`` are
    model-level remarks carried into the spec (e.g. choices made where the source is silent).
    """

    name: str
    title: str
    reference: str
    parameters: tuple
    rules: tuple
    nominal: dict
    analyses: dict
    notes: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        names = self.names
        if len(set(names)) != len(names):
            raise ValueError(f"model {self.name}: duplicate parameter names")
        for rule in self.rules:
            if "components" in rule:
                used = [c for c in rule["components"] if c is not None]
            else:
                used = rule["names"] if "names" in rule else [rule["name"]]
            unknown = [n for n in used if n not in names]
            if unknown:
                raise ValueError(f"model {self.name}: rule {rule['rule']} names unknown "
                                 f"parameter(s) {unknown}")
        for set_name, values in self.nominal.items():
            if tuple(values) != names:
                raise ValueError(f"model {self.name}: nominal set {set_name!r} must give every "
                                 "parameter, in kernel order")

    @property
    def names(self):
        return tuple(p.name for p in self.parameters)

    def output_name(self, analysis):
        """Base name of an analysis's generated files: the model's name for its first
        analysis, ``<model>_<analysis>`` for the others."""
        first = next(iter(self.analyses))
        return self.name if analysis == first else f"{self.name}_{analysis}"

    def spec(self):
        """The model-level part of ``generated/<model>.spec.json`` (JSON-able)."""
        return {
            "name": self.name,
            "title": self.title,
            "reference": self.reference,
            "parameters": [{"name": p.name, "meaning": p.meaning, "unit": p.unit}
                           for p in self.parameters],
            "rules": [dict(r) for r in self.rules],
            "nominal": {k: {n: float(v) for n, v in vals.items()}
                        for k, vals in self.nominal.items()},
            "notes": dict(self.notes),
            "analyses": {a: {"module": self.output_name(a)} for a in self.analyses},
        }
