"""Loading the compiled kernels (``bikegen/_kernels*.so``, built by ``pip install``).

ctypes releases the GIL around every foreign call, so batch kernels called from several
Python threads run concurrently. When the library is missing (no C compiler at install) or
``BIKEGEN_BACKEND=numpy`` is set, the generated numpy kernels are used instead; a missing
library is reported once with a warning.
"""

import ctypes
import importlib.machinery
import os
import pathlib
import warnings


_LIB = None
_TRIED = False
_WHY = None

# Arrays are passed to the kernels as addresses (:func:`address`), declared ``c_void_p``: a
# ctypes pointer object (``arr.ctypes.data_as``) costs about 3 us to build, an address 0.5 us.
# The caller keeps every array it passes alive for the duration of the call.
#: ctypes of the argument types named in a spec's ``entry_points``.
CTYPES = {"ptr": ctypes.c_void_p, "i64": ctypes.c_int64, "f64": ctypes.c_double,
          "int": ctypes.c_int}


def library_path():
    """Path of the compiled library next to this package, or None."""
    here = pathlib.Path(__file__).resolve().parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        cand = here / f"_kernels{suffix}"
        if cand.exists():
            return cand
    return None


def load():
    """The ctypes library, or None (with one warning saying why) when unavailable."""
    global _LIB, _TRIED, _WHY
    if _TRIED:
        return _LIB
    _TRIED = True
    if os.environ.get("BIKEGEN_BACKEND", "").lower() == "numpy":
        _WHY = "BIKEGEN_BACKEND=numpy"
        return None
    path = library_path()
    if path is None:
        _WHY = "compiled kernels not found (was bikegen installed without a C compiler?)"
    else:
        try:
            _LIB = ctypes.CDLL(str(path))
        except OSError as exc:
            _WHY = f"compiled kernels at {path} could not be loaded: {exc}"
    if _LIB is None:
        warnings.warn(f"bikegen: {_WHY}; using the numpy kernels", RuntimeWarning, stacklevel=3)
    return _LIB


def _declare(lib, name, argtypes, restype=ctypes.c_int):
    fn = getattr(lib, name)
    fn.argtypes = argtypes
    fn.restype = restype
    return fn


def function(name, argtypes, restype=ctypes.c_int):
    """A C entry point of the library with its signature set; None without the library or
    when the library (built from an older generated/) lacks it."""
    lib = load()
    if lib is None:
        return None
    try:
        return _declare(lib, name, argtypes, restype)
    except AttributeError:
        return None


class Kernels:
    """The C entry points ``<prefix>_<name>`` of one generated module: their signatures
    (declared once, on first use), the backend choice, and the translation of the module's
    error codes into exceptions. Shared by every analysis's runtime; built from the model's
    spec (:meth:`from_spec`).

    ``errors`` maps codes to messages; codes in ``input_codes`` (all codes when None) mean bad
    input and raise ValueError, the others raise ``failure`` (a kernel that failed on valid
    input). ``probe`` names the entry point whose presence means the library has this module.
    """

    def __init__(self, prefix, signatures, errors, input_codes=None, failure=ValueError,
                 probe=None):
        self.prefix = prefix
        self.signatures = dict(signatures)
        self.errors = dict(errors)
        self.input_codes = None if input_codes is None else frozenset(input_codes)
        self.failure = failure
        self.probe = probe or next(iter(self.signatures), None)
        self._fns, self._lib = {}, None
        self.names = {}

    @classmethod
    def from_spec(cls, part, failure=ValueError, probe=None):
        """The kernels of one analysis of a model spec (``prefix``, ``entry_points``,
        ``errors``; codes not marked ``input`` raise ``failure``)."""
        signatures = {name: [CTYPES[t] for t in types]
                      for name, types in part["entry_points"].items()}
        errors = {int(code): e["message"] for code, e in part["errors"].items()}
        inputs = [int(code) for code, e in part["errors"].items() if e["input"]]
        input_codes = None if len(inputs) == len(errors) else inputs
        kernels = cls(part["prefix"], signatures, errors, input_codes, failure, probe)
        kernels.names = {e["name"]: int(code) for code, e in part["errors"].items()}
        return kernels

    def code(self, name):
        """The error code named ``name`` (e.g. 'NONFINITE') in the spec's table."""
        return self.names[name]

    def function(self, name):
        """The entry point ``name`` (None when the C kernels are not available, or the spec
        declares no such entry point: a model whose analysis has numpy kernels only)."""
        lib = load()
        if lib is not self._lib:            # first use, or the library was (re)loaded
            self._fns, self._lib = {}, lib
        try:
            return self._fns[name]
        except KeyError:
            types = self.signatures.get(name)
            fn = self._fns[name] = (None if types is None else
                                    function(f"{self.prefix}_{name}", types))
            return fn

    def available(self):
        return self.function(self.probe) is not None

    def backend(self, backend=None):
        """'c' or 'numpy': the requested backend, or the best available one."""
        if backend is None:
            return "c" if self.available() else "numpy"
        if backend not in ("c", "numpy"):
            raise ValueError(f"backend must be 'c' or 'numpy', got {backend!r}")
        if backend == "c" and not self.available():
            why = (why_not() or (f"the library lacks the {self.prefix} kernels (rebuild it)"
                                 if self.signatures else
                                 f"{self.prefix}: this analysis has no C kernels"))
            raise RuntimeError(f"the C backend is not available: {why}")
        return backend

    def check(self, rc, name):
        """Raise for a non-zero return code of entry point ``name``."""
        if rc == 0:
            return
        msg = f"{name}: {self.errors.get(rc, f'error code {rc}')}"
        if self.input_codes is None or rc in self.input_codes:
            raise ValueError(msg)
        raise self.failure(msg)


def why_not():
    """Why the compiled kernels are not in use (None when they are)."""
    return None if load() is not None else _WHY


def address(arr):
    """Address of a C-contiguous array, for arguments declared ``c_void_p`` (cheaper than a
    ctypes pointer object: the buffer-protocol route serves writeable, non-empty arrays;
    read-only or empty ones go through ``ctypes.data``). The caller keeps ``arr`` alive."""
    try:
        return ctypes.addressof(ctypes.c_char.from_buffer(arr))
    except (TypeError, ValueError):
        return arr.ctypes.data
