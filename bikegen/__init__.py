"""bikegen run-time support: parameter validation and files, the compiled-kernel loader, the
batch logic the generated modules share, figures and the command line.

The kernels themselves are generated: ``from generated import whipple``.
"""

__version__ = "0.1.0"
