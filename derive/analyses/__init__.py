"""Analyses that apply to any model declaring them (``derive.modelspec.Model.analyses``).

Each analysis module has ``derive(module) -> Output`` (the files it renders into ``generated/``
and its part of the model's spec) and ``sources(module)`` (the derivation modules it reads, for
the generated files' banners):

- ``linear``: canonical matrices M, C1, K0, K2 of M q'' + v C1 q' + (g K0 + v^2 K2) q = f, the
  characteristic polynomial's per-design coefficients, stability and its boundaries;
- ``sensitivity``: the Jacobian of those coefficients with respect to the parameters (AD);
- ``nonlinear``: Kane's equations with velocity and holonomic constraints, energies;
- ``state``: a first-order state model x' = f(x, u, p), its Jacobians and an RK4 step.
"""

import dataclasses
import importlib

from ..printer import program

#: The analyses, in the order their outputs are listed.
ANALYSES = ("linear", "sensitivity", "nonlinear", "state")


@dataclasses.dataclass
class Output:
    """What one analysis of one model produces: ``files`` maps a path relative to generated/
    to (template relative to templates/, context); ``spec`` is the analysis's part of the
    model's spec (JSON-able); ``sources`` names the derivation modules read (banners)."""

    files: dict
    spec: dict
    sources: list


def load(name):
    if name not in ANALYSES:
        raise KeyError(f"unknown analysis {name!r}; known: {', '.join(ANALYSES)}")
    return importlib.import_module(f"{__name__}.{name}")


def source_of(module):
    """The repository path of a derivation module (for banners), e.g. derive/models/whipple.py."""
    return module.__name__.replace(".", "/") + ".py"


def parameter_lines(model):
    """' k name  meaning [unit]' lines of a model's parameters (generated headers, docs)."""
    return [f"{k:2d} {p.name:5s} {p.meaning} [{p.unit}]" for k, p in enumerate(model.parameters)]


def kernel_layout(fns):
    """{kernel: {"inputs": [[name, size]], "outputs": [[name, size]]}} of CasADi functions."""
    return {f.name(): {"inputs": [[f.name_in(i), f.nnz_in(i)] for i in range(f.n_in())],
                       "outputs": [[f.name_out(i), f.nnz_out(i)] for i in range(f.n_out())]}
            for f in fns}


def error_table(errors, input_codes=None):
    """The spec's error table: {code: {"name", "message", "input"}} (``input``: the code means
    bad input rather than a kernel failing on valid input; all codes when ``input_codes`` is
    None)."""
    return {str(code): {"name": name, "message": message,
                        "input": input_codes is None or code in input_codes}
            for code, name, message in errors}


def kernels_context(model, analysis, fns, docs, description):
    """Context of templates/python/kernels.py.j2: the numpy programs of ``fns``, each reading
    its inputs and writing its outputs by their CasADi names (size-1 inputs as plain names)."""
    progs = []
    for f in fns:
        ins = [f.name_in(i) if f.nnz_in(i) == 1 else f"{f.name_in(i)}[{{k}}]"
               for i in range(f.n_in())]
        outs = [f"{f.name_out(i)}[{{k}}]" for i in range(f.n_out())]
        prog = program(f, "numpy", docs[f.name()], inputs=ins, outputs=outs)
        prog.signature = ", ".join(f.name_in(i) for i in range(f.n_in()))
        progs.append(prog)
    return dict(model_title=model.title, analysis=analysis, model_name=model.name,
                description=description.strip(), programs=progs)
