"""Symbolic derivations and the code generator of bikegen.

The pipeline, one module per stage:

- ``derive.parameters``   the 26 benchmark parameters of Meijaard et al. (2007) as SymPy symbols;
- ``derive.whipple``      the nonlinear constrained Whipple model by Kane's method;
- ``derive.linearize``    its linearization about upright straight-ahead motion (M, C1, K0, K2);
- ``derive.charpoly``     the characteristic polynomial through the bilinear operator ``*``,
                          the Lienard-Chipart conditions and the boundary polynomials;
- ``derive.identities``   exact identity checks (trigonometric reduction, rational points);
- ``derive.references``   expressions transcribed from the literature, to be checked, never used
                          to build kernels;
- ``derive.sx``           SymPy -> CasADi SX;
- ``derive.printer``      CasADi SX algorithm -> C99 and numpy statements;
- ``derive.codegen``      the driver behind ``make derive``: renders ``templates/`` into
                          ``generated/``, atomically.

Only this package needs sympy, casadi and jinja2; the generated kernels need numpy alone.
"""
