"""numpy-facing ctypes calls of the polynomial root finder in csrc/bg_polyroots.c (compiled
into the installed kernels library), for tests/test_polyroots.py and bench/polyroots.py. Not a
public API. The status codes are read from csrc/bg_status.h."""

import ctypes
import pathlib
import re

import numpy as np

from bikegen import _clib

ROOT = pathlib.Path(__file__).resolve().parent.parent
#: BG_STATUS_* name (without the prefix) -> value, from csrc/bg_status.h.
STATUS = {m.group(1): int(m.group(2)) for m in re.finditer(
    r"#define BG_STATUS_(\w+) (\d+)", (ROOT / "csrc" / "bg_status.h").read_text())}
#: BG_POLY_MAX_DEGREE from csrc/bg_polyroots.h.
MAX_DEGREE = int(re.search(r"#define BG_POLY_MAX_DEGREE (\d+)",
                           (ROOT / "csrc" / "bg_polyroots.h").read_text()).group(1))

_P, _I, _I64 = ctypes.c_void_p, ctypes.c_int, ctypes.c_int64
_SIGNATURES = {
    "bg_poly_roots": [_I, _P, _P, _P],
    "bg_poly_roots_warm": [_I, _P, _P, _P, _P, _P, _P],
    "bg_poly_roots_many": [_I64, _I, _P, _P, _P],
    "bg_poly_roots_sweep": [_I64, _I, _P, _P, _P, _P],
    "bg_poly_backward_error": [_I, _P, _I, _P, _P, _P],
}


def functions():
    """{name: ctypes function} of the library, or None without the compiled kernels."""
    fns = {name: _clib.function(name, types) for name, types in _SIGNATURES.items()}
    return None if any(f is None for f in fns.values()) else fns


_FNS = functions()


def _coefficients(a):
    a = np.ascontiguousarray(a, dtype=np.float64)
    return a if a.ndim == 2 else a[None, :]


def roots(a):
    """Roots of each row of a (n, N + 1) or (N + 1,), highest power first, by
    bg_poly_roots_many: (roots complex (n, N), status int (n,)); 1-D input gives 1-D roots."""
    a2 = _coefficients(a)
    n, width = a2.shape
    z = np.empty((n, width - 1), dtype=np.complex128)
    status = np.empty(n, dtype=np.intc)
    _FNS["bg_poly_roots_many"](n, width - 1, _clib.address(a2), _clib.address(z),
                               _clib.address(status))
    return (z[0], status[0]) if np.ndim(a) == 1 else (z, status)


def sweep(a):
    """Rows of a along a sweep by bg_poly_roots_sweep: (roots (n, N), status (n,), number of
    rows whose warm start was accepted)."""
    a2 = _coefficients(a)
    n, width = a2.shape
    z = np.empty((n, width - 1), dtype=np.complex128)
    status = np.empty(n, dtype=np.intc)
    n_warm = ctypes.c_int64(0)
    _FNS["bg_poly_roots_sweep"](n, width - 1, _clib.address(a2), _clib.address(z),
                                _clib.address(status), ctypes.addressof(n_warm))
    return z, status, n_warm.value


def roots_warm(a, start):
    """bg_poly_roots_warm of one polynomial a from the roots start: (roots, status, warm)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    start = np.asarray(start, dtype=np.complex128)
    re0, im0 = np.ascontiguousarray(start.real), np.ascontiguousarray(start.imag)
    n = a.size - 1
    re, im = np.empty(max(n, 1)), np.empty(max(n, 1))
    warm = ctypes.c_int(-1)
    rc = _FNS["bg_poly_roots_warm"](n, _clib.address(a), _clib.address(re0),
                                    _clib.address(im0), _clib.address(re), _clib.address(im),
                                    ctypes.addressof(warm))
    return re[:n] + 1j * im[:n], rc, warm.value


def roots_one(a):
    """bg_poly_roots of one polynomial (degree taken from a.size - 1): (roots, status)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    n = a.size - 1
    re, im = np.full(max(n, 1), 7.0), np.full(max(n, 1), 7.0)
    rc = _FNS["bg_poly_roots"](n, _clib.address(a), _clib.address(re), _clib.address(im))
    return re[:n] + 1j * im[:n], rc


def backward_error(a, z):
    """bg_poly_backward_error of the roots z of a: (berr (len(z),), status)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    z = np.asarray(z, dtype=np.complex128).ravel()
    re, im = np.ascontiguousarray(z.real), np.ascontiguousarray(z.imag)
    berr = np.empty(max(z.size, 1))
    rc = _FNS["bg_poly_backward_error"](a.size - 1, _clib.address(a), z.size,
                                        _clib.address(re), _clib.address(im),
                                        _clib.address(berr))
    return berr[:z.size], rc
