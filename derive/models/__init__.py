"""The models of bikegen: one module per model, each declaring itself as ``MODEL``
(``derive.modelspec.Model``) beside its derivation with ``sympy.physics.mechanics``.

``make derive`` runs every analysis a model declares (``derive.analyses``) and renders the
results, with the declaration, into ``generated/`` (kernels and ``<model>.spec.json``). Adding a
model: a module here, its name in :data:`MODELS`, tests (docs/adding-a-model.md).
"""

import importlib

#: The registry, in generation order.
MODELS = ("whipple", "whipple_rider_lean", "plant")


def load(name):
    """The model module ``derive.models.<name>``."""
    if name not in MODELS:
        raise KeyError(f"unknown model {name!r}; known: {', '.join(MODELS)}")
    return importlib.import_module(f"{__name__}.{name}")
