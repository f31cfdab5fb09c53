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

import numpy as np

ERRORS = {
    1: "a required pointer is NULL",
    2: "a count is negative",
    3: "an input is NaN or infinite",
    4: "input outside the model's domain (det M <= 0 or no finite roots)",
    5: "a design index is out of range",
}

_LIB = None
_TRIED = False
_WHY = None

_d = ctypes.POINTER(ctypes.c_double)
_i64 = ctypes.c_int64
_pi64 = ctypes.POINTER(ctypes.c_int64)
_u8 = ctypes.POINTER(ctypes.c_ubyte)

SIGNATURES = {
    "bg_whipple_canonical": [_i64, _d, _d],
    "bg_whipple_coefficients": [_i64, _d, _d],
    "bg_whipple_charpoly": [_i64, _i64, _d, _pi64, _d, _d],
    "bg_whipple_eigenvalues": [_i64, _i64, _d, _pi64, _d, _d],
    "bg_whipple_is_stable": [_i64, _i64, _d, _pi64, _d, _u8],
    "bg_whipple_charpoly_grid": [_i64, _d, _i64, _d, _i64, _i64, _d],
    "bg_whipple_eigenvalues_grid": [_i64, _d, _i64, _d, _i64, _i64, _d],
    "bg_whipple_is_stable_grid": [_i64, _d, _i64, _d, _i64, _i64, _u8],
    "bg_whipple_boundaries": [_i64, _d, _d, _d],
}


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
            lib = ctypes.CDLL(str(path))
            for name, argtypes in SIGNATURES.items():
                _declare(lib, name, argtypes)
            _LIB = lib
        except (OSError, AttributeError) as exc:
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
    """A C entry point of the library with its signature set (None without the library).
    Generated modules other than whipple declare their functions through this."""
    lib = load()
    if lib is None:
        return None
    return _declare(lib, name, argtypes, restype)


def why_not():
    """Why the compiled kernels are not in use (None when they are)."""
    load()
    return _WHY


def ptr(arr, kind=_d):
    """ctypes pointer to a contiguous numpy array."""
    return arr.ctypes.data_as(kind)


def check(rc, name):
    """Turn a C error code into an exception."""
    if rc != 0:
        raise ValueError(f"{name}: {ERRORS.get(rc, f'error code {rc}')}")
