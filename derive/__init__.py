"""Symbolic derivations and the code generator of bikegen.

The pipeline (data flows one way: derive -> generated -> bikegen):

- ``derive.models``      one module per model (``whipple``: Kane's method in Moore's
                          coordinates with the 26 benchmark parameters; ``plant``: the
                          Chidzonga & Eitelberg controller plant), each declaring itself as
                          ``MODEL`` (``derive.modelspec``), and the registry;
- ``derive.analyses``    analyses run on every model that declares them: ``linear``
                          (``derive.linearize``, the coefficient table), ``stability`` (the n-DOF
                          characteristic polynomial and Lienard-Chipart conditions),
                          ``sensitivity``, ``nonlinear``, ``state``;
- ``derive.charpoly``     the 2-DOF characteristic polynomial through the bilinear operator
                          ``*``, the Lienard-Chipart conditions and the boundary polynomials;
- ``derive.identities``   exact identity checks (trigonometric reduction, rational points);
- ``derive.references``   expressions transcribed from the literature, to be checked, never used
                          to build kernels;
- ``derive.claims``       the claims ledger: every printed equation of the documents, checked;
- ``derive.sx``           SymPy -> CasADi SX;
- ``derive.printer``      CasADi SX algorithm -> C99 and numpy statements;
- ``derive.codegen``      the driver behind ``make derive``: renders ``templates/`` into
                          ``generated/`` (kernels and each model's spec), atomically.

Only this package needs sympy, casadi and jinja2; the generated kernels need numpy alone.
"""
