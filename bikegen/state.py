"""The state analysis at run time (x' = f(x, u, p), a controller plant), for any model whose
spec declares it: validation (parameters by the spec's rules, the state by its
``state_bounds``), broadcasting, and the choice between the compiled (C) and numpy backends.
numpy only (python-control for :meth:`StateModel.statespace`, imported lazily).
"""

import numpy as np

from . import _clib, _parallel, spec as _spec
from . import params as _params


def _as_vectors(name, value, size):
    arr = _params.as_speeds(value, name)
    if arr.ndim == 0 or arr.shape[-1] != size:
        raise ValueError(f"{name!r}: expected an array of shape (..., {size}), got shape "
                         f"{arr.shape}")
    return arr


_address = _clib.address


class StateModel(_spec.ModelParameters):
    """The state analysis of one model, bound to its spec and generated kernels."""

    def __init__(self, model):
        self.spec, part, self._np = _spec.analysis(model, "state")
        super().__init__(self.spec)
        self.name = model
        self.state_names = tuple(part["state"])
        self.input_names = tuple(part["input"])
        self.nx, self.nu = len(self.state_names), len(self.input_names)
        self._bounds = tuple((b["index"], b["magnitude_below"], b["text"], b["interval"])
                             for b in part["state_bounds"])
        self.kernels = _clib.Kernels.from_spec(part, probe="f")
        self._nonfinite = self.kernels.code("NONFINITE")
        self._domain = self.kernels.errors[self.kernels.code("DOMAIN")]
        self.backend = self.kernels.backend
        self._c = self.kernels.function
        self._check = self.kernels.check
        self._numpy_names = {"rk4_step": "rk4"}    # C entry point -> numpy kernel

    # -- validation and broadcasting -------------------------------------------------------
    def _check_bounds(self, X):
        for k, limit, text, interval in self._bounds:
            bad = ~(np.abs(X[:, k]) < limit)
            if bad.any():
                i = int(np.argmax(bad))
                raise ValueError(f"'x': {text} = {X[i, k]!r} outside {interval} (point {i} of "
                                 "the flattened batch)")

    def _one_state(self, x, u):
        """True when x and u are one state and one input as C-contiguous float64 vectors inside
        the state bounds (the single-call path; the kernel checks finiteness); False otherwise
        (the general path then validates and reports)."""
        if not (type(x) is np.ndarray and type(u) is np.ndarray and x.shape == (self.nx,)
                and u.shape == (self.nu,) and x.dtype == np.float64 and u.dtype == np.float64
                and x.flags.c_contiguous and u.flags.c_contiguous):
            return False
        for k, limit, _, _ in self._bounds:
            if not abs(x[k]) < limit:
                return False
        return True

    def _prepare(self, x, u, p):
        P = self.validate(p)
        nx, nu = self.nx, self.nu
        x = _as_vectors("x", x, nx)
        u = _as_vectors("u", u, nu)
        try:
            shape = np.broadcast_shapes(x.shape[:-1], u.shape[:-1], P.shape)
        except ValueError:
            raise ValueError(f"x {x.shape}, u {u.shape} and parameters {P.shape} do not "
                             f"broadcast (x is (..., {nx}), u is (..., {nu}))") from None
        n = int(np.prod(shape, dtype=np.int64))
        X = np.ascontiguousarray(np.broadcast_to(x, shape + (nx,)).reshape(n, nx))
        U = np.ascontiguousarray(np.broadcast_to(u, shape + (nu,)).reshape(n, nu))
        if P.table.shape[0] == 1:
            table = P.table
        else:
            table = np.ascontiguousarray(np.broadcast_to(
                P.table.reshape(P.shape + (len(self.names),)),
                shape + (len(self.names),)).reshape(n, len(self.names)))
        self._check_bounds(X)
        return X, U, table, shape

    @staticmethod
    def _stack(cols, n):
        return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in cols],
                        axis=-1)

    def _finite(self, out, name):
        if not np.isfinite(out).all():
            raise ValueError(f"{name}: {self._domain}")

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
        cols = getattr(self._np, self._numpy_names.get(name, name))(X.T, U.T, T.T, *extra)
        outs = [self._stack(c, n) for c in cols]
        for o in outs:
            self._finite(o, name)
        return outs

    def _run(self, name, x, u, p, backend, widths, *extra):
        """Kernel ``name`` at (x, u, p): its outputs (n, w) and the batch shape. One design at
        one state as float64 vectors (a control loop) is one C call; anything else, or a
        non-finite input (so that the general path's message names it), is broadcast."""
        backend = self.backend(backend)
        if backend == "c" and self._one_state(x, u):
            p = self.validate(p)                        # once: _prepare takes it as it is
            if p.shape == ():
                outs = [np.empty((1, w)) for w in widths]
                rc = self._c(name)(1, _address(x), _address(u), 1, _address(p.table), *extra,
                                   *[_address(o) for o in outs])
                if rc != self._nonfinite:
                    if rc:
                        self._check(rc, name)
                    return outs, ()
        X, U, T, shape = self._prepare(x, u, p)
        return self._kernel(name, backend, X, U, T, widths, *extra), shape

    def f(self, x, u, p, backend=None):
        """x' = f(x, u, p), shape (..., n_x)."""
        (out,), shape = self._run("f", x, u, p, backend, (self.nx,))
        return out.reshape(shape + (self.nx,))

    def jacobians(self, x, u, p, backend=None):
        """(A, B) = (df/dx, df/du) at (x, u), shapes (..., n_x, n_x) and (..., n_x, n_u)
        (CasADi AD)."""
        nx, nu = self.nx, self.nu
        (A, B), shape = self._run("jacobians", x, u, p, backend, (nx * nx, nx * nu))
        return A.reshape(shape + (nx, nx)), B.reshape(shape + (nx, nu))

    def rk4_step(self, x, u, p, dt, backend=None):
        """x after one classical Runge-Kutta step of length dt > 0 (s), u held over the step."""
        if type(dt) is float:                           # the common case, checked on floats
            dt = _params._scalar("dt", dt)
        else:
            dt = float(_params.as_speeds(dt, "dt"))
        if not dt > 0:
            raise ValueError(f"'dt': the step must be positive, got {dt!r}")
        (out,), shape = self._run("rk4_step", x, u, p, backend, (self.nx,), dt)
        return out.reshape(shape + (self.nx,))

    def statespace(self, x_e, u_e, p, outputs="state", backend=None):
        """The linearization at (x_e, u_e) as a python-control ``StateSpace`` (requires the
        ``control`` package): the spec's states and inputs; outputs the full state
        (``outputs="state"``) or one state by name (e.g. ``outputs="theta"``). (x_e, u_e) need
        not be an equilibrium; the model is then the Jacobian pair only."""
        import control
        A, B = self.jacobians(x_e, u_e, p, backend)
        nx = self.nx
        if A.shape != (nx, nx):
            raise ValueError("statespace: x_e, u_e and p must describe one operating point, "
                             f"got a batch of shape {A.shape[:-2]}")
        if outputs == "state":
            C, names = np.eye(nx), list(self.state_names)
        elif outputs in self.state_names:
            C, names = np.eye(nx)[[self.state_names.index(outputs)]], [outputs]
        else:
            raise ValueError(f"outputs must be 'state' or a state name "
                             f"({', '.join(self.state_names)}), got {outputs!r}")
        D = np.zeros((C.shape[0], self.nu))
        return control.ss(A, B, C, D, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=names,
                          name=self.name)
