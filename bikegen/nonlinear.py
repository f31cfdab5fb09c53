"""Run-time logic of the nonlinear Whipple kernels (``generated/whipple_nonlinear.py``):
validation, broadcasting, the choice of backend, the numpy mirror of the C solves, the Python
integration driver, steady turns and the release figure (numpy only).

Equations (derive/whipple.py; Moore 2012, Sec. 2.3 coordinates): M(q) u' = F(q, u, T) for all
eight speeds, A(q) u = 0 (5 velocity constraints), A u' + (dA/dt) u = 0, h(q) = 0. With
T_n = [I; -A_dep^-1 A_ind] (8 x 3) and c = [0; -A_dep^-1 (dA/dt) u] (ordered as u),

    (T_n^T M T_n) u_ind' = T_n^T (F - M c),    u' = T_n u_ind' + c,

the constrained equations T_n^T (M u' - F) = 0 (Kane's equations with u4, u6, u7 independent).
The C kernels solve these by LU with partial pivoting (bikegen_whipple_nonlinear.c); the numpy
backend below uses numpy.linalg.solve, with the same singularity test in spirit (a matrix
whose condition number exceeds 1 / (n eps) is singular).

Integration: state y = (q1..q8, u4, u6, u7); every right-hand-side evaluation first re-solves
the pitch q5 from (q4, q7) by Newton's method (started at y[4]), so h(q) = 0 holds to machine
precision and y[4] only carries the Newton start. Dormand & Prince (1980) 5(4) with the error
norm and step control of Hairer, Norsett & Wanner (1993), Sec. II.4 (starting step, facmax 10,
facmin 0.2, safety 0.9), steps ending exactly on the output times; or classical RK4 with each
output interval cut into ceil(interval / dt) equal steps. :func:`_integrate` mirrors the C
integrator statement for statement.
"""

import ctypes
import math
import typing

import numpy as np

from . import _clib, _parallel
from . import params as _params

IND = (3, 5, 6)
DEP = (0, 1, 2, 4, 7)
METHODS = {"rk45": 0, "rk4": 1}
_EPS = np.finfo(float).eps

#: Points per chunk of a threaded batch (about 1 us each: a chunk is 2-16 ms of work, far
#: more than waking a thread costs).
BATCH_MIN_CHUNK = 1 << 11
BATCH_CHUNK = 1 << 14

ERRORS = {
    1: "a required pointer is NULL",
    2: "a count is negative, or the rows of p / torques do not match",
    3: "an input is NaN or infinite",
    4: "a result is not finite (input outside the model's domain)",
    6: "a linear system is singular to working precision",
    7: "Newton's method on the pitch did not converge",
    8: "bad method, tolerance, step or time grid",
    9: "the integrator needed more than max_steps steps",
    10: "the step size fell below the resolution of t",
}

#: The kernels' code for a NaN or infinite input (ERRORS[3]).
ERR_NONFINITE = 3

# Pointers are passed as addresses (c_void_p: cheaper than ctypes pointer objects); every array
# passed is bound to a name for the duration of the call.
_d = ctypes.c_void_p
_i64 = ctypes.c_int64
_pi64 = ctypes.c_void_p
_dbl = ctypes.c_double
SIGNATURES = {
    "constraint": [_i64, _d, _i64, _d, _d],
    "eom": [_i64, _d, _d, _i64, _d, _i64, _d, _d, _d, _d],
    "holonomic": [_i64, _d, _i64, _d, _d],
    "energy": [_i64, _d, _d, _i64, _d, _d],
    "pitch": [_i64, _d, _d, _i64, _d, _d],
    "dependent_speeds": [_i64, _d, _d, _i64, _d, _d],
    "state_derivatives": [_i64, _d, _d, _i64, _d, _i64, _d, _d, _d],
    "simulate": [_d, _d, _d, _d, ctypes.c_int, _i64, _d, _dbl, _dbl, _dbl, _dbl, _i64, _d, _d,
                 _pi64],
}


class BatchTrajectory(typing.NamedTuple):
    """Result of :meth:`NonlinearModel.simulate_many` for a batch of shape S: t (nt,) s,
    q (S + (nt, 8)), u (S + (nt, 8)); stats: dict of arrays of shape S (accepted, rejected,
    evaluations, rows = output rows computed); status (S): 0, or the error code of a trajectory
    that failed (its rows from ``rows`` on are NaN)."""

    t: np.ndarray
    q: np.ndarray
    u: np.ndarray
    stats: dict
    status: np.ndarray


class KernelError(RuntimeError):
    """A kernel failed on valid input (singular system, no convergence, step size).
    From :meth:`NonlinearModel.simulate`, ``trajectory`` holds the output rows computed before
    the failure (a :class:`Trajectory`, possibly empty), e.g. up to a bicycle's fall."""

    trajectory = None


class Trajectory(typing.NamedTuple):
    """Result of :meth:`NonlinearModel.simulate`: t (nt,) s, q (nt, 8), u (nt, 8) (all eight
    speeds), stats: dict with accepted, rejected, evaluations."""

    t: np.ndarray
    q: np.ndarray
    u: np.ndarray
    stats: dict


_p = _clib.address


# -- argument checks ------------------------------------------------------------------------
def _array(name, x, width=None):
    """Real finite float64 array; with ``width``, the last axis must have that length."""
    if x is None:
        raise TypeError(f"{name}: expected an array, got None")
    arr = _params._as_real_array(name, x)
    if width is not None and (arr.ndim == 0 or arr.shape[-1] != width):
        raise ValueError(f"{name}: expected shape (..., {width}), got {arr.shape}")
    return arr


def _broadcast(*named):
    try:
        return np.broadcast_shapes(*(s for _, s in named))
    except ValueError:
        desc = ", ".join(f"{n} {s}" for n, s in named)
        raise ValueError(f"shapes do not broadcast: {desc}") from None


def _rows(x, shape, width):
    """(n, width) contiguous rows of x broadcast to shape + (width,)."""
    return np.ascontiguousarray(np.broadcast_to(x, tuple(shape) + (width,)),
                                dtype=np.float64).reshape(-1, width)


def _vector(x, width):
    """True when x is a C-contiguous float64 vector of ``width`` entries (finiteness is left
    to the kernel, which checks every input)."""
    return (type(x) is np.ndarray and x.shape == (width,) and x.dtype == np.float64
            and x.flags.c_contiguous)


def _finite_vector(x, width):
    return _vector(x, width) and bool(np.isfinite(x).all())


def _single_rows(arrays):
    """(1, width) rows of the named (array, width) inputs when each is None or a C-contiguous
    float64 vector of exactly that width with finite entries (one state: the single-call
    fast path); None otherwise (the general path then validates and reports)."""
    rows = {}
    for name, (x, width) in arrays.items():
        if x is None:
            rows[name] = None
        elif width and _finite_vector(x, width):
            rows[name] = x.reshape(1, width)
        else:
            return None
    return rows


def _positive(name, value, allow_inf=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number, got {value!r}") from None
    if math.isnan(x) or x <= 0 or (math.isinf(x) and not allow_inf):
        raise ValueError(f"{name}: must be positive{'' if allow_inf else ' and finite'}, "
                         f"got {value!r}")
    return x


def _integrator_options(t, method, rtol, atol, max_step, first_step, dt, max_steps):
    """Checked output times (float64, strictly increasing) and the integrator's options
    (method code, rtol, atol, max_step or dt, first_step, max_steps) in the C kernel's order."""
    t = np.ascontiguousarray(_array("t", t))
    if t.ndim != 1 or t.size < 1:
        raise ValueError(f"t: expected a 1-d array of output times, got shape {t.shape}")
    if t.size > 1 and not (np.diff(t) > 0).all():
        k = int(np.argmax(~(np.diff(t) > 0)))
        raise ValueError(f"t: output times must be strictly increasing (t[{k}] = {t[k]!r}, "
                         f"t[{k + 1}] = {t[k + 1]!r})")
    if method not in METHODS:
        raise ValueError(f"method: expected one of {sorted(METHODS)}, got {method!r}")
    if method == "rk4":
        if dt is None:
            raise ValueError("dt: the fixed step is required for method='rk4'")
        step = _positive("dt", dt)
        rtol_, atol_, first = 1.0, 1.0, 0.0
    else:
        if dt is not None:
            raise ValueError("dt: only for method='rk4' (use max_step / first_step)")
        rtol_ = _positive("rtol", rtol)
        atol_ = _positive("atol", atol)
        step = _positive("max_step", max_step, allow_inf=True)
        first = 0.0 if first_step is None else _positive("first_step", first_step)
    if isinstance(max_steps, bool) or int(max_steps) != max_steps or max_steps < 1:
        raise ValueError(f"max_steps: must be a positive integer, got {max_steps!r}")
    return t, (METHODS[method], rtol_, atol_, step, first, int(max_steps))


class NonlinearModel:
    """Kernels of the nonlinear Whipple model; see ``generated/whipple_nonlinear.py`` for the
    public API. ``numpy_kernels``: dict name -> printed numpy function (constraint, eom,
    holonomic, energy); ``validate``: p -> validated parameters (bikegen.params.Parameters)."""

    def __init__(self, prefix, validate, numpy_kernels):
        self.prefix = prefix
        self._validate = validate
        self._np = dict(numpy_kernels)
        # codes 1, 2, 3, 8 are bad input (ValueError); the others a kernel failing on valid input
        self.kernels = _clib.Kernels(prefix, SIGNATURES, ERRORS, input_codes=(1, 2, 3, 8),
                                     failure=KernelError, probe="state_derivatives")
        self.backend = self.kernels.backend
        self._c = self.kernels.function
        self._check = self.kernels.check

    # -- per-point kernels on (n, k) rows ---------------------------------------------------
    def _p_rows(self, P, shape):
        if P.table.shape[0] == 1:
            return P.table
        return _rows(P.table.reshape(P.shape + (P.table.shape[1],)), shape, P.table.shape[1])

    def _numpy(self, name, n, *tables):
        outs = self._np[name](*[t.T for t in tables])
        return tuple(np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,))
                               for c in out], axis=-1) for out in outs)

    def _batch(self, name, rows, pt, tt, widths):
        """C kernel ``name`` at the n points of ``rows`` (per-point inputs, (n, k) or (n,), in
        the kernel's order) with parameter rows ``pt`` (1 or n) and torque rows ``tt`` (None for
        kernels without torques, else 0, 1 or n rows), all C-contiguous float64; returns new
        outputs of shape (n, w) for each w in ``widths`` ((n,) for None). Large batches run in
        chunks on the thread pool (the kernels keep no state and ctypes releases the GIL)."""
        n = rows[0].shape[0]
        outs = [np.empty(n if w is None else (n, w)) for w in widths]
        fn = self._c(name)
        if n < 2 * BATCH_MIN_CHUNK:                     # one call, no slicing
            args = [n]
            args += [_p(r) for r in rows]
            args += [pt.shape[0], _p(pt)]
            if tt is not None:                          # no torque rows: NULL
                args += [tt.shape[0], _p(tt) if tt.shape[0] else None]
            args += [_p(o) for o in outs]
            rc = fn(*args)
            if rc:
                self._check(rc, name)
            return outs

        def work(start, stop):
            args = [stop - start, *(_p(r[start:stop]) for r in rows)]
            p = pt if pt.shape[0] == 1 else pt[start:stop]
            args += [p.shape[0], _p(p)]
            if tt is not None:
                t = tt if tt.shape[0] <= 1 else tt[start:stop]
                args += [t.shape[0], _p(t) if t.shape[0] else None]
            args += [_p(o[start:stop]) for o in outs]
            self._check(fn(*args), name)

        _parallel.run(n, work, max_chunk=BATCH_CHUNK, min_chunk=BATCH_MIN_CHUNK)
        return outs

    def _constraint(self, q, pt, backend):
        n = q.shape[0]
        if backend == "c":
            (A,) = self._batch("constraint", [q], pt, None, [40])
            return A
        (A,) = self._numpy("constraint", n, q, pt)
        return A

    def _eom(self, q, u, pt, tt, backend):
        n = q.shape[0]
        if backend == "c":
            M, F, Adu = self._batch("eom", [q, u], pt, tt, [64, 8, 5])
            return M, F, Adu
        return self._numpy("eom", n, q, u, pt, tt if tt.shape[0] else np.zeros((1, 3)))

    def _holonomic(self, q, pt, backend):
        n = q.shape[0]
        if backend == "c":
            (out,) = self._batch("holonomic", [q], pt, None, [2])
            return out
        (out,) = self._numpy("holonomic", n, q, pt)
        return out

    def _energy(self, q, u, pt, backend):
        n = q.shape[0]
        if backend == "c":
            (out,) = self._batch("energy", [q, u], pt, None, [2])
            return out
        (out,) = self._numpy("energy", n, q, u, pt)
        return out

    def _newton(self, q, pt, backend):
        """q with q[:, 4] solving h = 0, by Newton from q[:, 4] (the C rule: stop when
        |step| <= 8 eps (1 + |q5|), at most 50 iterations)."""
        q = q.copy()
        active = np.ones(q.shape[0], dtype=bool)
        for _ in range(50):
            idx = np.flatnonzero(active)
            pa = pt if pt.shape[0] == 1 else pt[idx]
            hh = self._holonomic(np.ascontiguousarray(q[idx]), np.ascontiguousarray(pa), backend)
            if not np.isfinite(hh).all():
                raise KernelError("pitch: a result is not finite (input outside the model's domain)")
            if (hh[:, 1] == 0).any():
                raise KernelError("pitch: dh/dq5 = 0 (singular Newton step)")
            step = hh[:, 0] / hh[:, 1]
            q[idx, 4] -= step
            done = np.abs(step) <= 8.0 * _EPS * (1.0 + np.abs(q[idx, 4]))
            active[idx[done]] = False
            if not active.any():
                return q
        raise KernelError("pitch: Newton's method did not converge in 50 iterations")

    @staticmethod
    def _solve(a, b, what):
        """np.linalg.solve on stacks, with the singularity test of the module docstring."""
        n = a.shape[-1]
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(a)
        if not (cond * n * _EPS < 1).all():
            raise KernelError(f"state_derivatives: {what} is singular to working precision")
        return np.linalg.solve(a, b)

    def _speeds_numpy(self, q, u_ind, pt):
        n = q.shape[0]
        A = self._constraint(q, pt, "numpy").reshape(n, 5, 8)
        Ad, Ai = A[:, :, list(DEP)], A[:, :, list(IND)]
        u = np.empty((n, 8))
        u[:, list(IND)] = u_ind
        u[:, list(DEP)] = -self._solve(Ad, (Ai @ u_ind[:, :, None]), "A_dep")[:, :, 0]
        return A, u

    def _point(self, q, u_ind, pt, tt, backend):
        """(u, udot), each (n, 8), at n points."""
        n = q.shape[0]
        if backend == "c":
            u, udot = self._batch("state_derivatives", [q, u_ind], pt, tt, [8, 8])
            return u, udot
        A, u = self._speeds_numpy(q, u_ind, pt)
        Ad, Ai = A[:, :, list(DEP)], A[:, :, list(IND)]
        M, F, Adu = self._eom(q, u, pt, tt, "numpy")
        M = M.reshape(n, 8, 8)
        X = self._solve(Ad, Ai, "A_dep")
        c = -self._solve(Ad, Adu[:, :, None], "A_dep")[:, :, 0]
        Tn = np.zeros((n, 8, 3))
        Tn[:, list(IND), [0, 1, 2]] = 1.0
        Tn[:, list(DEP), :] = -X
        cf = np.zeros((n, 8))
        cf[:, list(DEP)] = c
        TnT = np.swapaxes(Tn, 1, 2)
        R = TnT @ M @ Tn
        r = TnT @ (F - (M @ cf[:, :, None])[:, :, 0])[:, :, None]
        a = self._solve(R, r, "T_n^T M T_n")
        udot = (Tn @ a)[:, :, 0] + cf
        if not (np.isfinite(u).all() and np.isfinite(udot).all()):
            raise KernelError("state_derivatives: a result is not finite "
                              "(input outside the model's domain)")
        return u, udot

    # -- public API (see generated/whipple_nonlinear.py) ------------------------------------
    def _setup(self, p, backend, **arrays):
        """Validate p and the named (array, width) inputs; return backend, parameter rows,
        rows of each array and the broadcast shape."""
        backend = self.backend(backend)
        P = self._validate(p)
        if P.shape == ():
            rows = _single_rows(arrays)
            if rows is not None:      # one design, one state: no broadcasting needed
                return backend, P, P.table, rows, ()
        checked = {}
        shapes = [("parameters", P.shape)]
        for name, (x, width) in arrays.items():
            if x is None:
                checked[name] = None
                continue
            arr = _array(name, x, width)
            checked[name] = arr
            shapes.append((name, arr.shape[:-1] if width else arr.shape))
        shape = _broadcast(*shapes)
        rows = {}
        for name, (x, width) in arrays.items():
            arr = checked[name]
            if arr is None:
                rows[name] = None
            elif width:
                rows[name] = _rows(arr, shape, width)
            else:
                rows[name] = np.ascontiguousarray(np.broadcast_to(arr, shape),
                                                  dtype=np.float64).ravel()
        return backend, P, self._p_rows(P, shape), rows, tuple(shape)

    @staticmethod
    def _torque_rows(t):
        return np.zeros((0, 3)) if t is None else t

    def pitch(self, p, roll, steer, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, roll=(roll, None),
                                               steer=(steer, None))
        n = r["roll"].size
        if backend == "c":
            (out,) = self._batch("pitch", [r["roll"], r["steer"]], pt, None, [None])
        else:
            q = np.zeros((n, 8))
            q[:, 3], q[:, 6] = r["roll"], r["steer"]
            q[:, 4] = pt[:, 2]          # lam
            out = self._newton(q, pt, "numpy")[:, 4]
        out = out.reshape(shape)
        return float(out) if out.ndim == 0 else out

    def configuration(self, p, roll=0.0, steer=0.0, backend=None):
        roll_, steer_ = _array("roll", roll), _array("steer", steer)
        pitch = np.asarray(self.pitch(p, roll_, steer_, backend))
        shape = pitch.shape
        q = np.zeros(shape + (8,))
        q[..., 3] = np.broadcast_to(roll_, shape)
        q[..., 4] = pitch
        q[..., 6] = np.broadcast_to(steer_, shape)
        return q

    def dependent_speeds(self, p, q, u_ind, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8), u_ind=(u_ind, 3))
        qq, ui = r["q"], r["u_ind"]
        return self._dependent(qq, ui, pt, backend).reshape(shape + (8,))

    def _one_state_derivatives(self, P, q, u_ind, torques):
        """state_derivatives of one design at one state given as float64 vectors (None when
        the inputs are anything else, or not finite: the general path then says which): the
        single-call path, one C call into one buffer."""
        if not (_vector(q, 8) and _vector(u_ind, 3)):
            return None
        if torques is None:
            nt, tt = 0, None
        elif _vector(torques, 3):
            nt, tt = 1, _p(torques)
        else:
            return None
        out = np.empty(16)                              # u, then udot
        at = _p(out)
        rc = self._c("state_derivatives")(1, _p(q), _p(u_ind), 1, _p(P.table), nt, tt, at,
                                          at + 64)
        if rc == ERR_NONFINITE:
            return None
        if rc:
            self._check(rc, "state_derivatives")
        return out[:8], out[8:]

    def state_derivatives(self, p, q, u_ind, torques=None, backend=None):
        if backend != "numpy":
            p = self._validate(p)                       # once: _setup takes it as it is
            if p.shape == () and self.backend(backend) == "c":
                one = self._one_state_derivatives(p, q, u_ind, torques)
                if one is not None:
                    return one
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8), u_ind=(u_ind, 3),
                                               torques=(torques, 3))
        tt = self._torque_rows(r["torques"])
        u, udot = self._point(r["q"], r["u_ind"], pt, tt, backend)
        return u.reshape(shape + (8,)), udot.reshape(shape + (8,))

    def rhs(self, p, torques=None):
        """A fast single-state right-hand side for loops (controllers, custom integrators):
        returns ``f(q, u_ind) -> (qdot, udot)`` for one design and constant torques, with the
        parameters validated once and the C buffers allocated once (C backend only)."""
        if self.backend(None) != "c":
            raise RuntimeError("rhs() needs the compiled kernels; use state_derivatives()")
        P = self._validate(p)
        if P.shape != ():
            raise ValueError(f"parameters: rhs() takes one design, got shape {P.shape}")
        pt = np.ascontiguousarray(P.table, dtype=np.float64)
        tt = (np.zeros((0, 3)) if torques is None
              else np.ascontiguousarray(_array("torques", torques, 3).reshape(1, 3)))
        q_buf, ui_buf = np.zeros(8), np.zeros(3)
        u_out, ud_out = np.empty(8), np.empty(8)
        fn = self._c("state_derivatives")
        args = (_p(q_buf), _p(ui_buf), 1, _p(pt), tt.shape[0], _p(tt), _p(u_out), _p(ud_out))
        check = self._check
        copyto = np.copyto

        def f(q, u_ind):
            copyto(q_buf, q)
            copyto(ui_buf, u_ind)
            rc = fn(1, *args)
            if rc:
                check(rc, "state_derivatives")
            return u_out.copy(), ud_out.copy()

        f.parameters, f.torques = P, tt      # keep the buffers' owners alive
        return f

    def equations(self, p, q, u, torques=None, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8), u=(u, 8),
                                               torques=(torques, 3))
        tt = self._torque_rows(r["torques"])
        M, F, Adu = self._eom(r["q"], r["u"], pt, tt, backend)
        A = self._constraint(r["q"], pt, backend)
        return {"M": M.reshape(shape + (8, 8)), "F": F.reshape(shape + (8,)),
                "A": A.reshape(shape + (5, 8)), "Adu": Adu.reshape(shape + (5,))}

    def holonomic(self, p, q, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8))
        out = self._holonomic(r["q"], pt, backend).reshape(shape + (2,))
        return out[..., 0], out[..., 1]

    def nonholonomic(self, p, q, u, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8), u=(u, 8))
        A = self._constraint(r["q"], pt, backend).reshape(-1, 5, 8)
        return (A @ r["u"][:, :, None])[:, :, 0].reshape(shape + (5,))

    def energy(self, p, q, u, backend=None):
        backend, P, pt, r, shape = self._setup(p, backend, q=(q, 8), u=(u, 8))
        out = self._energy(r["q"], r["u"], pt, backend).reshape(shape + (2,))
        return out[..., 0], out[..., 1]

    # -- simulation -------------------------------------------------------------------------
    def simulate(self, p, q0, u_ind0, t, torques=None, method="rk45", rtol=1e-9, atol=1e-12,
                 max_step=np.inf, first_step=None, dt=None, max_steps=1000000, backend=None):
        backend = self.backend(backend)
        P = self._validate(p)
        if P.shape != ():
            raise ValueError(f"parameters: simulate takes one design, got shape {P.shape}")
        q0 = _array("q0", q0, 8)
        u_ind0 = _array("u_ind0", u_ind0, 3)
        if q0.shape != (8,):
            raise ValueError(f"q0: expected shape (8,), got {q0.shape}")
        if u_ind0.shape != (3,):
            raise ValueError(f"u_ind0: expected shape (3,), got {u_ind0.shape}")
        t, options = _integrator_options(t, method, rtol, atol, max_step, first_step, dt,
                                         max_steps)
        constant = None
        if torques is None:
            constant = np.zeros(3)
        elif not callable(torques):
            constant = _array("torques", torques, 3)
            if constant.shape != (3,):
                raise ValueError(f"torques: expected shape (3,) or a callable, got "
                                 f"{constant.shape}")
        pt = np.ascontiguousarray(P.table[:1])
        nt = t.size
        if constant is not None and backend == "c":
            q = np.empty((nt, 8))
            u = np.empty((nt, 8))
            stats = np.zeros(4, dtype=np.int64)
            t_c, q0_c, u0_c = (np.ascontiguousarray(x) for x in (t, q0, u_ind0))
            torques_c = np.ascontiguousarray(constant)
            rc = self._c("simulate")(
                _p(pt), _p(q0_c), _p(u0_c), _p(torques_c), options[0], nt, _p(t_c),
                *options[1:], _p(q), _p(u), _p(stats))
            info = {"accepted": int(stats[0]), "rejected": int(stats[1]),
                    "evaluations": int(stats[2])}
            if rc != 0:
                rows = int(stats[3])
                reached = f" (integrated up to t = {float(t[rows - 1])!r})" if rows else ""
                try:
                    self._check(rc, "simulate" + reached)
                except KernelError as exc:
                    exc.trajectory = Trajectory(t[:rows].copy(), q[:rows], u[:rows], info)
                    raise
            return Trajectory(t.copy(), q, u, info)
        rhs = self._rhs(pt, backend, constant if constant is not None else torques)
        q, u = np.empty((nt, 8)), np.empty((nt, 8))
        progress = {"rows": 0, "accepted": 0, "rejected": 0, "evaluations": 0}
        try:
            _integrate(rhs, np.concatenate([q0, u_ind0]), t, *options, q, u, progress)
        except KernelError as exc:
            rows = progress.pop("rows")
            exc.trajectory = Trajectory(t[:rows].copy(), q[:rows], u[:rows], progress)
            raise
        progress.pop("rows")
        return Trajectory(t.copy(), q, u, progress)

    def simulate_many(self, p, q0, u_ind0, t, torques=None, method="rk45", rtol=1e-9,
                      atol=1e-12, max_step=np.inf, first_step=None, dt=None, max_steps=1000000,
                      on_error="raise", backend=None):
        if self.backend(backend) != "c":
            raise RuntimeError("simulate_many() needs the compiled kernels; loop over "
                               "simulate() with the numpy backend instead")
        if on_error not in ("raise", "nan"):
            raise ValueError(f"on_error: expected 'raise' or 'nan', got {on_error!r}")
        if callable(torques):
            raise TypeError("torques: simulate_many takes constant torques (..., 3); use "
                            "simulate() for torques that depend on t, q, u")
        backend, P, pt, r, shape = self._setup(p, backend, q0=(q0, 8), u_ind0=(u_ind0, 3),
                                               torques=(torques, 3))
        t, options = _integrator_options(t, method, rtol, atol, max_step, first_step, dt,
                                         max_steps)
        n, nt = int(np.prod(shape, dtype=np.int64)), t.size
        q0s, u0s = r["q0"], r["u_ind0"]
        tq = np.zeros((1, 3)) if r["torques"] is None else r["torques"]
        q, u = np.full((n, nt, 8), np.nan), np.full((n, nt, 8), np.nan)
        stats = np.zeros((n, 4), dtype=np.int64)
        status = np.zeros(n, dtype=np.int64)
        fn = self._c("simulate")

        def work(start, stop):
            for i in range(start, stop):
                pi = pt[i if pt.shape[0] > 1 else 0]
                ti = tq[i if tq.shape[0] > 1 else 0]
                status[i] = fn(_p(pi), _p(q0s[i]), _p(u0s[i]), _p(ti), options[0], nt, _p(t),
                               *options[1:], _p(q[i]), _p(u[i]), _p(stats[i]))
                q[i, stats[i, 3]:] = np.nan          # rows past a failure stay NaN
                u[i, stats[i, 3]:] = np.nan

        # one trajectory is milliseconds of work: chunks of a few trajectories per thread
        _parallel.run(n, work, max_chunk=64, min_chunk=1)
        result = BatchTrajectory(
            t.copy(), q.reshape(shape + (nt, 8)), u.reshape(shape + (nt, 8)),
            {"accepted": stats[:, 0].reshape(shape), "rejected": stats[:, 1].reshape(shape),
             "evaluations": stats[:, 2].reshape(shape), "rows": stats[:, 3].reshape(shape)},
            status.reshape(shape))
        bad = np.flatnonzero(status)
        if bad.size and on_error == "raise":
            i = int(bad[0])
            where = np.unravel_index(i, shape) if shape else ()
            try:
                self._check(int(status[i]), f"simulate_many: trajectory {tuple(int(k) for k in where)}"
                            f" ({bad.size} of {n} failed)")
            except (KernelError, ValueError) as exc:
                exc.batch = result
                raise
        return result

    def _rhs(self, pt, backend, torques):
        """f(t, y) -> (y', q, u) for the integrator (module docstring)."""
        tconst = None if callable(torques) else np.ascontiguousarray(torques.reshape(1, 3))

        def f(tc, y):
            q = self._newton(np.ascontiguousarray(y[None, :8]), pt, backend)
            ui = np.ascontiguousarray(y[None, 8:])
            if tconst is None:
                uu = self._dependent(q, ui, pt, backend)
                tq = _array("torques(t, q, u)", torques(tc, q[0].copy(), uu[0].copy()), 3)
                if tq.shape != (3,):
                    raise ValueError(f"torques(t, q, u): expected shape (3,), got {tq.shape}")
                tt = np.ascontiguousarray(tq.reshape(1, 3))
            else:
                tt = tconst
            u, udot = self._point(q, ui, pt, tt, backend)
            return np.concatenate([u[0], udot[0, list(IND)]]), q[0], u[0]
        return f

    def _dependent(self, q, ui, pt, backend):
        """All eight speeds u (n, 8) from the independent ones ui (n, 3) at configurations q."""
        if backend == "c":
            (u,) = self._batch("dependent_speeds", [q, ui], pt, None, [8])
            return u
        return self._speeds_numpy(q, ui, pt)[1]

    # -- steady turns -----------------------------------------------------------------------
    def steady_turn(self, p, roll, v, steer=None, backend=None):
        backend = self.backend(backend)
        P = self._validate(p)
        if P.shape != ():
            raise ValueError(f"parameters: steady_turn takes one design, got shape {P.shape}")
        roll = float(_array("roll", roll))
        v = float(_array("v", v))
        pt = np.ascontiguousarray(P.table[:1])
        if steer is None:
            from generated import whipple
            M, C1, K0, K2 = whipple.canonical(P, backend=backend)
            K = float(P["g"]) * K0 + v * v * K2
            steer = -K[0, 0] / K[0, 1] * roll if K[0, 1] != 0 else 0.0
        steer = float(_array("steer", steer))

        def evaluate(delta):
            q = np.zeros((1, 8))
            q[0, 3], q[0, 4], q[0, 6] = roll, pt[0, 2], delta
            q = self._newton(q, pt, backend)
            unit = self._dependent(q, np.array([[0.0, -1.0, 0.0]]), pt, backend)
            speed = math.hypot(unit[0, 0], unit[0, 1])
            if not speed > 0:
                raise KernelError("steady_turn: the rear contact does not move")
            ui = np.array([[0.0, -v / speed, 0.0]])
            qq = np.repeat(q, 3, axis=0)
            uu = np.repeat(ui, 3, axis=0)
            tt = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
            u, udot = self._point(qq, uu, pt, tt, backend)
            base = udot[0, list(IND)]
            B = (udot[1:, list(IND)] - base).T          # columns: per unit T6, T7
            tq = np.linalg.solve(B[1:, :], -base[1:])    # rows u6', u7' vanish
            residual = base[0] + B[0, :] @ tq
            return residual, tq, q[0], ui[0], u[0]

        d0 = steer
        r0 = evaluate(d0)[0]
        d1 = d0 + 1e-6 * (1.0 + abs(d0)) if d0 == 0 else d0 * (1.0 + 1e-6)
        r1 = evaluate(d1)[0]
        for _ in range(60):
            if r1 == r0:
                break
            d2 = d1 - r1 * (d1 - d0) / (r1 - r0)
            d0, r0 = d1, r1
            d1 = d2
            r1 = evaluate(d1)[0]
            if abs(d1 - d0) <= 4 * _EPS * (1.0 + abs(d1)) or r1 == 0:
                break
        else:
            raise KernelError("steady_turn: the secant method did not converge")
        residual, tq, q, ui, u = evaluate(d1)
        yaw = float(u[2])
        return {"steer": float(d1), "torques": np.array([0.0, tq[0], tq[1]]), "q": q,
                "u_ind": ui, "u": u, "yaw_rate": yaw,
                "radius": abs(v / yaw) if yaw != 0 else math.inf}


# -- the integrator (mirrors bg_wnl_simulate) ---------------------------------------------------
_DP_A = (
    (),
    (0.2,),
    (3.0 / 40.0, 9.0 / 40.0),
    (44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0),
    (19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0),
    (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0),
    (35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0),
)
_DP_E = (71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
         22.0 / 525.0, -1.0 / 40.0)


def _norm(e, y0, y1, rtol, atol):
    sc = atol + rtol * np.maximum(np.abs(y0), np.abs(y1))
    return math.sqrt(float(np.mean((e / sc) ** 2)))


def _integrate(f, y0, t, method, rtol, atol, max_step, first_step, max_steps, qs, us, stats):
    """Integrate y' = f(t, y) (f returns (y', q, u)) and write q, u at the times t into the
    (nt, 8) arrays qs, us; see the module docstring and bg_wnl_simulate in the C header.
    ``stats`` (a dict) counts rows, accepted, rejected and evaluations as it goes."""
    nt = t.size
    y = np.array(y0, dtype=np.float64)

    def rhs(tc, yy):
        stats["evaluations"] += 1
        return f(tc, yy)

    def output(i, tc):
        _, q, u = rhs(tc, y)
        y[4] = q[4]
        qs[i], us[i] = q, u
        stats["rows"] = i + 1

    output(0, t[0])
    attempts = 0
    if method == METHODS["rk4"]:
        for i in range(1, nt):
            span = t[i] - t[i - 1]
            count = math.ceil(span / max_step - 1e-9)
            if count > max_steps - attempts:
                raise KernelError("simulate: the integrator needed more than max_steps steps "
                                  f"(integrated up to t = {float(t[i - 1])!r})")
            nsub = max(int(count), 1)
            h = span / nsub
            tc = t[i - 1]
            for sub in range(nsub):
                attempts += 1
                k1 = rhs(tc, y)[0]
                k2 = rhs(tc + 0.5 * h, y + 0.5 * h * k1)[0]
                k3 = rhs(tc + 0.5 * h, y + 0.5 * h * k2)[0]
                k4 = rhs(tc + h, y + h * k3)[0]
                y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
                tc = t[i - 1] + (sub + 1) * h
                stats["accepted"] += 1
            output(i, t[i])
        return
    k = [None] * 7
    k[0] = rhs(t[0], y)[0]
    h = 0.0
    if nt > 1:
        tspan = t[-1] - t[0]
        if first_step > 0:
            h = first_step
        else:
            sc = atol + rtol * np.abs(y)
            d0 = math.sqrt(float(np.mean((y / sc) ** 2)))
            d1 = math.sqrt(float(np.mean((k[0] / sc) ** 2)))
            h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
            h0 = min(h0, tspan)
            f1 = rhs(t[0] + h0, y + h0 * k[0])[0]
            d2 = math.sqrt(float(np.mean(((f1 - k[0]) / sc) ** 2))) / h0
            big = max(d1, d2)
            h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / big) ** 0.2
            h = min(100.0 * h0, h1)
        h = min(h, max_step)
    tc = t[0]
    last_rejected = False
    for i in range(1, nt):
        while tc < t[i]:
            attempts += 1
            if attempts > max_steps:
                raise KernelError("simulate: the integrator needed more than max_steps steps "
                                  f"(integrated up to t = {float(tc)!r})")
            hs = h
            hits = tc + 1.0001 * hs >= t[i]
            if hits:
                hs = t[i] - tc
            tn = t[i] if hits else tc + hs
            if not (hs > 16.0 * _EPS * abs(tc)) or not hs > 0:
                raise KernelError(f"simulate: the step size fell below the resolution of t "
                                  f"(at t = {tc!r})")
            for s in range(1, 7):
                acc = sum(a * k[m] for m, a in enumerate(_DP_A[s]))
                ys = y + hs * acc
                k[s] = rhs(tc + [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0][s] * hs, ys)[0]
            ynew = ys
            err = hs * sum(e * k[m] for m, e in enumerate(_DP_E))
            en = _norm(err, y, ynew, rtol, atol)
            if not math.isfinite(en):
                raise KernelError(f"simulate: the error estimate is not finite (at t = {float(tc)!r})")
            fac = 0.9 * en ** -0.2 if en > 0 else 10.0
            fac = min(max(fac, 0.2), 10.0)
            if en <= 1.0:
                if last_rejected:
                    fac = min(fac, 1.0)
                y = ynew.copy()
                k[0] = k[6]
                tc = tn
                stats["accepted"] += 1
                last_rejected = False
                h = max(hs * fac, h) if (hits and hs < h) else hs * fac
            else:
                stats["rejected"] += 1
                last_rejected = True
                h = hs * fac
            h = min(h, max_step)
        output(i, t[i])


# -- figure ---------------------------------------------------------------------------------------
def release_figure(path=None, speeds=(5.0, 3.0), roll_rate=0.5, duration=10.0, backend=None):
    """The benchmark bicycle (Meijaard et al. 2007) released upright and straight at each speed
    in ``speeds`` (m/s, rear wheel rate u6 = -v / rR) with roll rate ``roll_rate`` (rad/s), no
    torques, simulated for ``duration`` s by the nonlinear model (rk45, rtol 1e-10, atol 1e-12,
    outputs every 10 ms): roll and steer angle (deg) versus time. At 5 m/s the benchmark is
    self-stable (between the weave speed 4.29 and the capsize speed 6.02 m/s) and the motion
    decays; at 3 m/s the weave mode is unstable (eigenvalues 1.71 +- 2.32i 1/s) and the bicycle
    falls: that curve ends, marked with a cross, where |roll| exceeds 60 deg or |steer| 90 deg
    (or where the integration stops: near the ground the pitch has no solution).

    Returns the matplotlib Figure, saved to ``path`` when given.
    """
    from generated import whipple_nonlinear as wnl
    from .plots import _pyplot
    plt = _pyplot()
    p = wnl.benchmark_parameters()
    t = np.linspace(0.0, float(duration), int(round(float(duration) * 100)) + 1)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    for v in speeds:
        q0 = wnl.configuration(p)
        u0 = np.array([roll_rate, -float(v) / p["rR"], 0.0])
        try:
            traj = wnl.simulate(p, q0, u0, t, rtol=1e-10, atol=1e-12, backend=backend)
        except KernelError as exc:
            traj = exc.trajectory
        keep = (np.abs(traj.q[:, 3]) <= np.radians(60.0)) & (np.abs(traj.q[:, 6]) <= np.radians(90.0))
        n = int(np.argmin(keep)) if not keep.all() else keep.size
        tt, roll, steer = traj.t[:n], np.degrees(traj.q[:n, 3]), np.degrees(traj.q[:n, 6])
        fell = n < t.size
        lab = f"v = {v:g} m/s" + (f" (falls, t = {tt[-1]:.2f} s)" if fell and n else "")
        line = axes[0].plot(tt, roll, lw=1.5, label=lab)[0]
        axes[1].plot(tt, steer, lw=1.5, color=line.get_color(), label=lab)
        if fell and n:
            axes[0].plot(tt[-1], roll[-1], "x", color=line.get_color())
            axes[1].plot(tt[-1], steer[-1], "x", color=line.get_color())
    axes[0].set_ylabel("roll q4 (deg)")
    axes[1].set_ylabel("steer q7 (deg)")
    axes[1].set_xlabel("time (s)")
    axes[1].set_xlim(0.0, float(duration))
    for ax in axes:
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="upper right", fontsize=9)
    axes[0].set_title(f"Benchmark bicycle released with roll rate {roll_rate:g} rad/s "
                      "(nonlinear Whipple model)", fontsize=10)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig
