"""bikegen: checked bicycle equations and fast kernels generated from them.

The public API, one module per model's facade::

    from bikegen import whipple, whipple_nonlinear, plant

Underneath, data flows one way: derive/ (SymPy models and analyses) -> generated/ (pure C and
numpy kernels and each model's spec, installed as ``bikegen.generated``) -> this package, one
model-independent runtime that reads the specs: bikegen.linear, bikegen.sensitivity,
bikegen.nonlinear and bikegen.state (validation, backends, batching, threads, eigenvalues,
stability, simulation), plus the command line, figures and analyses on top. A model with no
facade module is still usable through :func:`model`.
"""

__version__ = "0.1.0"

#: The runtime class of each analysis (module, class name).
_RUNTIMES = {"linear": ("linear", "LinearModel"), "nonlinear": ("nonlinear", "NonlinearModel"),
             "state": ("state", "StateModel")}


def models():
    """{model name: its analyses}, from the generated registry."""
    from . import spec
    return {name: tuple(d["analyses"]) for name, d in sorted(spec.registry().items())}


def model(name, analysis=None):
    """The runtime bound to one analysis of a generated model (its first analysis when
    ``analysis`` is None): a bikegen.linear.LinearModel, nonlinear.NonlinearModel or
    state.StateModel, whose methods are the facade modules' functions."""
    import importlib
    from . import spec
    analyses = spec.model(name)["analyses"]
    analysis = analysis or next(iter(analyses))
    if analysis not in _RUNTIMES or analysis not in analyses:
        raise KeyError(f"model {name!r}: no runtime for analysis {analysis!r}; it has "
                       f"{', '.join(a for a in analyses if a in _RUNTIMES)}")
    module, cls = _RUNTIMES[analysis]
    return getattr(importlib.import_module(f"{__name__}.{module}"), cls)(name)
