"""Run-time logic of the generated plant kernels (``generated/plant.py``): validation,
broadcasting, and the choice between the compiled (C) and numpy backends. numpy only.

The model is the controller plant of Chidzonga & Eitelberg (an inverted pendulum on a kinematic
bicycle with steering and speed motors); see ``generated/plant.py`` for the equations.
"""

import ctypes
import math

import numpy as np

from . import _clib, _parallel
from . import params as _params

#: Messages of the BG_PLANT_* error codes (generated/c/bikegen_plant.h).
ERRORS = {
    1: "a required pointer is NULL",
    2: "a count is negative, or the number of parameter sets is neither 1 nor n",
    3: "an input is NaN or infinite",
    4: "input outside the model's domain (a parameter, |phi| >= pi/2, dt <= 0) or a "
       "non-finite result",
}

#: The kernels' code for a NaN or infinite input.
ERR_NONFINITE = 3

N_STATE, N_INPUT = 4, 2
STATE_NAMES = ("theta", "theta_d", "phi", "v_r")
INPUT_NAMES = ("v_m1", "v_m2")

_d = ctypes.c_void_p                  # arrays are passed as addresses (_clib.address)
_i64 = ctypes.c_int64
SIGNATURES = {
    "f": [_i64, _d, _d, _i64, _d, _d],
    "jacobians": [_i64, _d, _d, _i64, _d, _d, _d],
    "rk4_step": [_i64, _d, _d, _i64, _d, ctypes.c_double, _d],
}


def checks(a):
    """Physical checks of a parameter set (each error names the parameter)."""
    _params.check_positive(a, ("M", "b", "l", "J", "tau1", "tau2"))
    _params.check_positive(a, ("a", "g"), strict=False)


def _as_vectors(name, value, size):
    arr = _params.as_speeds(value, name)
    if arr.ndim == 0 or arr.shape[-1] != size:
        raise ValueError(f"{name!r}: expected an array of shape (..., {size}), got shape "
                         f"{arr.shape}")
    return arr


def _check_steer(X):
    bad = ~(np.abs(X[:, 2]) < math.pi / 2)
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"'x': steering angle phi = x[..., 2] = {X[i, 2]!r} outside "
                         f"(-pi/2, pi/2) (point {i} of the flattened batch)")


_address = _clib.address


def _one_state(x, u):
    """True when x and u are one state and one input as C-contiguous float64 vectors with
    |phi| < pi/2 (the single-call path; the kernel checks finiteness); False otherwise (the
    general path then validates and reports)."""
    return (type(x) is np.ndarray and type(u) is np.ndarray and x.shape == (N_STATE,)
            and u.shape == (N_INPUT,) and x.dtype == np.float64 and u.dtype == np.float64
            and x.flags.c_contiguous and u.flags.c_contiguous and abs(x[2]) < math.pi / 2)


class PlantModel:
    """Kernels of the plant; ``generated/plant.py`` holds the public API and the docs."""

    def __init__(self, prefix, names, numpy_f, numpy_jacobians, numpy_rk4):
        self.prefix = prefix
        self.names = tuple(names)
        self._np = {"f": numpy_f, "jacobians": numpy_jacobians, "rk4_step": numpy_rk4}
        self.kernels = _clib.Kernels(prefix, SIGNATURES, ERRORS, probe="f")
        self.backend = self.kernels.backend
        self._c = self.kernels.function
        self._check = self.kernels.check

    # -- validation and broadcasting -------------------------------------------------------
    def validate(self, p):
        return _params.validate(p, self.names, checks)

    def _prepare(self, x, u, p):
        P = self.validate(p)
        x = _as_vectors("x", x, N_STATE)
        u = _as_vectors("u", u, N_INPUT)
        try:
            shape = np.broadcast_shapes(x.shape[:-1], u.shape[:-1], P.shape)
        except ValueError:
            raise ValueError(f"x {x.shape}, u {u.shape} and parameters {P.shape} do not "
                             f"broadcast (x is (..., 4), u is (..., 2))") from None
        n = int(np.prod(shape, dtype=np.int64))
        X = np.ascontiguousarray(np.broadcast_to(x, shape + (N_STATE,)).reshape(n, N_STATE))
        U = np.ascontiguousarray(np.broadcast_to(u, shape + (N_INPUT,)).reshape(n, N_INPUT))
        if P.table.shape[0] == 1:
            table = P.table
        else:
            table = np.ascontiguousarray(np.broadcast_to(
                P.table.reshape(P.shape + (len(self.names),)),
                shape + (len(self.names),)).reshape(n, len(self.names)))
        _check_steer(X)
        return X, U, table, shape

    @staticmethod
    def _stack(cols, n):
        return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in cols],
                        axis=-1)

    @staticmethod
    def _finite(out, name):
        if not np.isfinite(out).all():
            raise ValueError(f"{name}: {ERRORS[4]}")

    # -- kernels ---------------------------------------------------------------------------
    def _kernel(self, name, backend, X, U, T, widths, *extra):
        """Run kernel ``name`` on n rows: outputs of shape (n, w) for w in ``widths``. The C
        entry points take (n, x, u, n_p, p, *extra, *outputs); the numpy kernels (x, u, p,
        *extra) as columns, one list per output."""
        n = X.shape[0]
        if backend == "c":
            outs = [np.empty((n, w)) for w in widths]
            fn = self._c(name)

            def work(start, stop):
                p = T if T.shape[0] == 1 else T[start:stop]
                self._check(fn(stop - start, _address(X[start:stop]), _address(U[start:stop]),
                               p.shape[0], _address(p), *extra,
                               *(_address(o[start:stop]) for o in outs)), name)

            # a few hundred ns per point: threads only for large batches
            _parallel.run(n, work)
            return outs
        cols = self._np[name](X.T, U.T, T.T, *extra)
        outs = [self._stack(c, n) for c in (cols if len(widths) > 1 else [cols])]
        for o in outs:
            self._finite(o, name)
        return outs

    def _run(self, name, x, u, p, backend, widths, *extra):
        """Kernel ``name`` at (x, u, p): its outputs (n, w) and the batch shape. One design at
        one state as float64 vectors (a control loop) is one C call; anything else, or a
        non-finite input (so that the general path's message names it), is broadcast."""
        backend = self.backend(backend)
        if backend == "c" and _one_state(x, u):
            p = self.validate(p)                        # once: _prepare takes it as it is
            if p.shape == ():
                outs = [np.empty((1, w)) for w in widths]
                rc = self._c(name)(1, _address(x), _address(u), 1, _address(p.table), *extra,
                                   *[_address(o) for o in outs])
                if rc != ERR_NONFINITE:
                    if rc:
                        self._check(rc, name)
                    return outs, ()
        X, U, T, shape = self._prepare(x, u, p)
        return self._kernel(name, backend, X, U, T, widths, *extra), shape

    def f(self, x, u, p, backend=None):
        (out,), shape = self._run("f", x, u, p, backend, (N_STATE,))
        return out.reshape(shape + (N_STATE,))

    def jacobians(self, x, u, p, backend=None):
        (A, B), shape = self._run("jacobians", x, u, p, backend, (16, 8))
        return A.reshape(shape + (4, 4)), B.reshape(shape + (4, 2))

    def rk4_step(self, x, u, p, dt, backend=None):
        if type(dt) is float:                           # the common case, checked on floats
            dt = _params._scalar("dt", dt)
        else:
            dt = float(_params.as_speeds(dt, "dt"))
        if not dt > 0:
            raise ValueError(f"'dt': the step must be positive, got {dt!r}")
        (out,), shape = self._run("rk4_step", x, u, p, backend, (N_STATE,), dt)
        return out.reshape(shape + (N_STATE,))

    def statespace(self, x_e, u_e, p, outputs="state", backend=None):
        import control
        A, B = self.jacobians(x_e, u_e, p, backend)
        if A.shape != (4, 4):
            raise ValueError("statespace: x_e, u_e and p must describe one operating point, "
                             f"got a batch of shape {A.shape[:-2]}")
        if outputs == "state":
            C, names = np.eye(4), list(STATE_NAMES)
        elif outputs == "theta":
            C, names = np.array([[1.0, 0.0, 0.0, 0.0]]), ["theta"]
        else:
            raise ValueError(f"outputs must be 'state' or 'theta', got {outputs!r}")
        D = np.zeros((C.shape[0], 2))
        return control.ss(A, B, C, D, states=list(STATE_NAMES), inputs=list(INPUT_NAMES),
                          outputs=names, name="bicycle_plant")
