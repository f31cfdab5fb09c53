"""The linear analysis at run time, for any model whose spec declares it: validation,
broadcasting of designs against speeds, the per-design coefficient cache, the choice between
the compiled (C) and numpy backends, and the public API of a linear model (canonical matrices,
characteristic polynomial, eigenvalues, stability and its closed-form boundaries).

Everything model-specific comes from the model's spec (``bikegen.spec``: parameter names and
rules, coordinates, the coefficient layout, C entry points and error codes) and its generated
numpy kernels. Equation references are to Meijaard et al. (2007) for the model
M q'' + (C0 + v C1) q' + (g K0 + v^2 K2) q = f (C0 = 0 for the Whipple) and to Pozza (2009),
ch. 3 and App. B, for the polynomial and the Lienard-Chipart conditions. For two degrees of
freedom the per-design coefficients are a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 (the spec's ``coefficients``):

    det(M s^2 + v C1 s + g K0 + v^2 K2) = a0 s^4 + b1 v s^3 + (c0 + c2 v^2) s^2
                                          + (d1 v + d3 v^3) s + (e0 + e2 v^2),
    Delta3 = v^2 (r4 v^4 + r2 v^2 + r0).
"""

import math

import numpy as np

from . import _clib, _parallel, modes as _modes, spec as _spec
from . import stability as _stability
from . import params as _params

#: Speeds taking the single-call path: plain and numpy real scalars (not bool).
_SCALARS = (float, int, np.floating, np.integer)


class LinearModel(_spec.ModelParameters):
    """The linear analysis of one model, bound to its spec and generated kernels."""

    def __init__(self, model, closed_form=None):
        self.spec, part, self._np = _spec.analysis(model, "linear")
        super().__init__(self.spec)
        self.name = model
        self.coefficient_names = tuple(part["coefficients"])
        self.index = {name: k for k, name in enumerate(self.coefficient_names)}
        self.dof = int(part["dof"])
        self.coordinates = tuple(part["coordinates"])
        self.layout = part["stability"]                 # the n-DOF table (bikegen.stability)
        self.boundary_names = dict(part["boundary_names"])
        # the modes of motion by name (bikegen.modes), from the model's declaration
        self.declared_modes = _modes.Mode.declared(part)
        self.gravity = part["gravity"]                  # the parameter that is g, or None
        # the canonical matrices in kernel order: M, C1, K0, K2, with C0 (speed-independent
        # damping) after M for a model that has it
        self.matrices = tuple(part.get("matrices", ("M", "C1", "K0", "K2")))
        quartic = bool(part["closed_form"])
        # two degrees of freedom: the closed-form C kernels (quartic roots, warm starts,
        # closed-form boundaries); otherwise, or on request, the generic n-DOF path
        self.closed_form = quartic if closed_form is None else bool(closed_form)
        if self.closed_form and not quartic:
            raise ValueError(f"model {model!r}: no closed-form kernels for {self.dof} degrees "
                             f"of freedom with coefficients {' '.join(self.coefficient_names)}")
        self.degree = 2 * self.dof
        self.kernels = _clib.Kernels.from_spec(part, probe="coefficients")
        self.warm_run = int(part["warm_run"])  # the C grid kernel's cold-restart period

    # -- backends and parameters -----------------------------------------------------------
    def backend(self, backend=None):
        """The backend in use ('c' or 'numpy'), or check that ``backend`` is available."""
        return self.kernels.backend(backend)

    def _c(self, name):
        return self.kernels.function(name)

    # -- per design ------------------------------------------------------------------------
    def _numpy_columns(self, P):
        return [P.table[:, k] for k in range(len(self.names))]

    def _design_table(self, name, width, P, backend):
        """Per-design kernel ``name`` over the designs of P: (n, width)."""
        n = P.table.shape[0]
        if backend == "c":
            out = np.empty((n, width))
            self.kernels.check(self._c(name)(n, _clib.address(P.table), _clib.address(out)), name)
            return out
        (cols,) = getattr(self._np, name)(self._numpy_columns(P))
        return np.stack([np.broadcast_to(c, (n,)) for c in cols], axis=-1)

    def canonical_table(self, P, backend):
        return self._design_table("canonical", len(self.matrices) * self.dof * self.dof, P,
                                  backend)

    def coefficient_table(self, P, backend):
        key = ("coefficients", backend)
        hit = P._cache.get(key)
        if hit is not None:
            return hit
        out = self._design_table("coefficients", len(self.coefficient_names), P, backend)
        if backend == "numpy" and not (out[:, 0] > 0).all():
            raise ValueError("coefficients: det M <= 0 (mass matrix not positive definite)")
        out.setflags(write=False)
        P._cache[key] = out
        return out

    def canonical(self, p, backend=None):
        """The canonical matrices (the spec's ``matrices``: M, C1, K0, K2, or M, C0, C1, K0, K2
        for a model with speed-independent damping), each of shape p.shape + (n, n);
        rows/columns the coordinates.

        Units (coordinates in rad, inputs in N m): M kg m^2, C0 kg m^2/s, C1 kg m^2 (per m/s of
        speed), K0 kg m (per m/s^2 of g; a model without a ``gravity`` parameter: kg m^2/s^2,
        the whole stiffness at rest), K2 kg (per (m/s)^2). Meijaard et al. (2007), eq. (2.1).
        """
        P = self.parameters(p)
        n = self.dof
        k = len(self.matrices)
        table = self.canonical_table(P, self.backend(backend)).reshape(P.shape + (k, n, n))
        return tuple(table[..., j, :, :] for j in range(k))

    def coefficients(self, p, backend=None):
        """Speed-independent coefficients (the spec's ``coefficients``), shape p.shape + (k,).

        Two degrees of freedom: a0 = det M, b1 = M*C1, c0 = g M*K0, c2 = M*K2 + det C1,
        d1 = g C1*K0, d3 = C1*K2, e0 = g^2 det K0, e2 = g K0*K2 (Pozza 2009, App. B, with * the
        bilinear operator of ch. 3); r0, r2, r4 with Delta3 = v^2 (r4 v^4 + r2 v^2 + r0).
        """
        P = self.parameters(p)
        table = self.coefficient_table(P, self.backend(backend))
        return table.reshape(P.shape + (len(self.coefficient_names),)).copy()

    # -- per point -------------------------------------------------------------------------
    def _layout(self, p, v):
        """Validated designs, speeds and the output shape; ``grid`` when the broadcast is an
        outer product (design axes before speed axes), so point j is (j // nv, j % nv)."""
        P = self.validate(p)
        v = _params.as_speeds(v)
        try:
            shape = np.broadcast_shapes(P.shape, v.shape)
        except ValueError:
            raise ValueError(f"speeds v of shape {v.shape} do not broadcast with parameters "
                             f"of shape {P.shape}") from None
        nd_axes = len(shape)
        sp = (1,) * (nd_axes - len(P.shape)) + P.shape
        sv = (1,) * (nd_axes - len(v.shape)) + v.shape
        kinds = [("p" if a > 1 else "") + ("v" if b > 1 else "") for a, b in zip(sp, sv)]
        kinds = [k for k in kinds if k]
        grid = "pv" not in kinds and kinds == sorted(kinds, key=lambda k: k == "v")
        return P, v, shape, grid

    def _points(self, P, v, shape, grid, start, stop, vflat=None):
        """(design index, speed) arrays of the flat points [start, stop); the grid layout reads
        the speeds from ``vflat`` (v flattened, computed once per call by the caller)."""
        if grid:
            j = np.arange(start, stop, dtype=np.int64)
            return j // vflat.size, vflat[j % vflat.size]
        ids = np.arange(P.table.shape[0], dtype=np.int64).reshape(P.shape)
        design = np.ascontiguousarray(np.broadcast_to(ids, shape).flat[start:stop])
        speed = np.ascontiguousarray(np.broadcast_to(v, shape).flat[start:stop], dtype=np.float64)
        return design, speed

    def _coefficient_address(self, P):
        """Address of P's (read-only, cached) C coefficient table, cached beside it (reading
        the address of a read-only array costs more than the single-call kernel itself)."""
        key = ("coefficients-address", "c")
        addr = P._cache.get(key)
        if addr is None:
            addr = P._cache[key] = self.coefficient_table(P, "c").ctypes.data
        return addr

    def _one_point(self, kind, P, v, backend):
        """One design at one speed (a float) through the C grid kernel: the single-call path,
        without the broadcasting and chunking machinery of :meth:`_per_point`."""
        if not math.isfinite(v):
            raise ValueError(f"parameter 'v': value is {v} (must be finite)")
        coef = self._coefficient_address(P)
        speed = np.array([v])
        if kind == "is_stable":
            out = np.empty(1, dtype=np.uint8)
        elif kind == "eigenvalues":
            out = np.empty(self.degree, dtype=np.complex128)
        else:
            out = np.empty(self.degree + 1)
        rc = self._c(kind + "_grid")(1, coef, 1, _clib.address(speed), 0, 1, _clib.address(out))
        if rc:
            self.kernels.check(rc, kind)
        return out.view(bool).reshape(()) if kind == "is_stable" else out

    def _checked_out(self, out, kind, shape, width, dtype):
        """``out`` as a (total, width) view of its dtype, after checking it."""
        want = shape if kind == "is_stable" else shape + (width,)
        want_dtype = np.dtype(bool) if kind == "is_stable" else np.dtype(dtype)
        if not isinstance(out, np.ndarray) or out.shape != want or out.dtype != want_dtype \
                or not out.flags.c_contiguous or not out.flags.writeable:
            raise ValueError(f"out: expected a writeable C-contiguous {want_dtype} array of "
                             f"shape {want}, got "
                             + (f"{out.dtype} {out.shape}" if isinstance(out, np.ndarray)
                                else type(out).__name__))
        total = int(np.prod(shape, dtype=np.int64))
        return out.view(np.uint8 if kind == "is_stable" else dtype).reshape(total, width)

    def _generic_per_point(self, kind, p, v, backend, out):
        """charpoly, eigenvalues or is_stable by the n-DOF path (bikegen.stability) on the
        per-design table (C or numpy coefficients, the rest numpy)."""
        P, v, shape, _ = self._layout(p, v)
        coef = self.coefficient_table(P, backend)
        ids = np.arange(coef.shape[0], dtype=np.int64).reshape(P.shape)
        rows = coef[np.broadcast_to(ids, shape).ravel()]
        speeds = np.broadcast_to(v, shape).ravel().astype(np.float64)
        N = self.degree
        if kind == "is_stable":
            res = _stability.is_stable(rows, self.layout, speeds).reshape(shape)
        else:
            poly = _stability.polynomial(rows, self.layout, speeds)
            res = (poly if kind == "charpoly" else _stability.roots(poly)).reshape(
                shape + (N + 1 if kind == "charpoly" else N,))
        if out is None:
            return res
        width, dtype = {"charpoly": (N + 1, np.float64), "eigenvalues": (N, np.complex128),
                        "is_stable": (1, np.uint8)}[kind]
        flat = self._checked_out(out, kind, shape, width, dtype)
        flat[...] = res.reshape(flat.shape)
        return out

    def _generic_boundaries(self, P, backend):
        coef = self.coefficient_table(P, backend)
        b = _stability.boundaries(coef, self.layout)
        names = self.boundary_names
        result = {names["oscillatory"]: b["oscillatory"].reshape(P.shape + (-1,)),
                  names["divergence"]: b["divergence"].reshape(P.shape + (-1,))}
        if P.shape == ():
            result["stable"] = self.stable_intervals(coef[0])
        return result

    def _per_point(self, kind, p, v, backend, out=None):
        backend = self.backend(backend)
        if not self.closed_form and (backend != "c" or self._c(kind) is None):
            # numpy (bikegen.stability) on the per-design table
            return self._generic_per_point(kind, p, v, backend, out)
        if (out is None and backend == "c" and isinstance(v, _SCALARS)
                and not isinstance(v, bool)):
            p = self.validate(p)
            if p.shape == ():
                return self._one_point(kind, p, float(v), backend)
        P, v, shape, grid = self._layout(p, v)
        coef = self.coefficient_table(P, backend)
        total = int(np.prod(shape, dtype=np.int64))
        width, dtype = {"charpoly": (self.degree + 1, np.float64),
                        "eigenvalues": (self.degree, np.complex128),
                        "is_stable": (1, np.uint8)}[kind]
        if total == 0 and out is None:                  # nothing to compute
            return (np.empty(shape, dtype=bool) if kind == "is_stable"
                    else np.empty(shape + (width,), dtype=dtype))
        result = out
        if out is None:
            out = np.empty((total, width), dtype=dtype)
        else:
            out = self._checked_out(out, kind, shape, width, dtype)
        vflat = np.ascontiguousarray(v, dtype=np.float64).ravel()
        nd = coef.shape[0]

        if backend == "c":
            coef_at = self._coefficient_address(P)
            raw = out.view(np.uint8 if kind == "is_stable" else np.float64).reshape(total, -1)

            def work(start, stop):
                dst = raw[start:stop]
                if grid:
                    rc = self._c(kind + "_grid")(nd, coef_at, vflat.size, _clib.address(vflat),
                                                 start, stop - start, _clib.address(dst))
                else:
                    design, speed = self._points(P, v, shape, grid, start, stop, vflat)
                    rc = self._c(kind)(stop - start, nd, coef_at,
                                       _clib.address(design), _clib.address(speed),
                                       _clib.address(dst))
                self.kernels.check(rc, kind)
        else:
            def work(start, stop):
                design, speed = self._points(P, v, shape, grid, start, stop, vflat)
                c = coef[design]
                if kind == "charpoly":
                    out[start:stop] = polynomial(c, speed, self.index)
                elif kind == "eigenvalues":
                    out[start:stop] = polynomial_roots(polynomial(c, speed, self.index))
                else:
                    out[start:stop, 0] = lienard_chipart(c, speed, self.index)

        if kind == "eigenvalues" and backend == "c" and grid:
            # chunks start at cold-restart speeds (multiples of warm_run within a row), so the
            # warm-started roots do not depend on the number of threads
            nv = vflat.size
            run = self.warm_run
            per_row = -(-nv // run)

            def segment_start(s):
                d, piece = divmod(s, per_row)
                return d * nv + min(piece * run, nv)

            def segments(s0, s1):
                work(segment_start(s0), segment_start(s1))

            nseg = nd * per_row
            seg_len = max(1, total // max(nseg, 1))
            _parallel.run(nseg, segments, max_chunk=max(1, (1 << 20) // seg_len),
                          min_chunk=max(1, _parallel.MIN_CHUNK // seg_len))
        elif kind == "eigenvalues":
            _parallel.run(total, work)
        else:
            # a few ns per point: threads pay off only for very large batches (waking a thread
            # costs about as much as a million points), one chunk per thread
            _parallel.run(total, work, max_chunk=1 << 24, per_thread=1, min_chunk=1 << 22)
        if result is not None:
            return result
        if kind == "is_stable":
            return out.view(bool).reshape(shape)
        return out.reshape(shape + (width,))

    def charpoly(self, p, v, backend=None, out=None):
        """Coefficients of s^N ... s^0 of det(M s^2 + v C1 s + g K0 + v^2 K2) at speeds v (m/s),
        shape (..., N + 1), not normalized (the s^N coefficient is det M). ``out``: an optional
        float64 array of that shape to write into (reused buffers avoid page faults in large
        sweeps)."""
        return self._per_point("charpoly", p, v, backend, out)

    def eigenvalues(self, p, v, backend=None, out=None):
        """Eigenvalues (1/s) at speeds v (m/s): complex, shape (..., N), sorted by real part,
        then imaginary part (the roots of :meth:`charpoly`). ``out``: an optional complex128
        array of that shape to write into."""
        return self._per_point("eigenvalues", p, v, backend, out)

    def is_stable(self, p, v, backend=None, out=None):
        """True where every eigenvalue has negative real part (Lienard-Chipart, Pozza 2009,
        eqs. 3.8-3.12), shape (...). Boundary speeds (a root on the imaginary axis) and v = 0
        are not stable. ``out``: an optional bool array of that shape to write into."""
        return self._per_point("is_stable", p, v, backend, out)

    def boundaries(self, p, backend=None):
        """Closed-form stability boundaries on v > 0 (m/s), named as the spec's
        ``boundary_names`` (the Whipple: weave, capsize).

        Returns a dict: the oscillatory boundary (Whipple ``weave``, (..., k)) -- speeds where a
        pair crosses the imaginary axis (two degrees of freedom: roots of r4 x^2 + r2 x + r0 in
        x = v^2 with a1 a3 > 0; otherwise roots of Delta_{N-1} where the pair is +-i omega),
        ascending, NaN-padded; the divergence boundary (``capsize``, (..., k)) -- positive
        roots of a_N (e0 + e2 v^2), or NaN; and, for a single design, ``stable`` -- the open
        intervals (low, high) of asymptotic stability (high may be inf).
        """
        backend = self.backend(backend)
        P = self.validate(p)
        if not self.closed_form:
            return self._generic_boundaries(P, backend)
        coef = self.coefficient_table(P, backend)
        n = coef.shape[0]
        if backend == "c":
            weave = np.empty((n, 2))
            capsize = np.empty(n)
            rc = self._c("boundaries")(n, self._coefficient_address(P), _clib.address(weave),
                                       _clib.address(capsize))
            self.kernels.check(rc, "boundaries")
        else:
            weave, capsize = boundary_speeds(coef, self.index)
        names = self.boundary_names
        result = {names["oscillatory"]: weave.reshape(P.shape + (2,)),
                  names["divergence"]: capsize.reshape(P.shape + (1,))}
        if P.shape == ():
            result["stable"] = self.stable_intervals(coef[0])
        return result

    def state_space(self, p, v, backend=None):
        """(A, B) of x' = A x + B f, x = [coordinates, their rates], f = the inputs; A of shape
        (..., 2n, 2n), B of shape (..., 2n, n)."""
        backend = self.backend(backend)
        P = self.validate(p)
        v = _params.as_speeds(v)
        shape = np.broadcast_shapes(P.shape, v.shape)
        n = self.dof
        can = self.canonical_table(P, backend).reshape(P.shape + (len(self.matrices), n, n))
        mats = {name: can[..., k, :, :] for k, name in enumerate(self.matrices)}
        M, C1, K0, K2 = mats["M"], mats["C1"], mats["K0"], mats["K2"]
        g = P[self.gravity][..., None, None] if self.gravity else 1.0
        vv = v[..., None, None]
        Minv = inverse2(M) if n == 2 else np.linalg.inv(M)
        K = g * K0 + vv**2 * K2
        C = vv * C1 + mats["C0"] if "C0" in mats else vv * C1
        A = np.zeros(shape + (2 * n, 2 * n))
        A[..., 0:n, n:] = np.eye(n)
        A[..., n:, 0:n] = -Minv @ K
        A[..., n:, n:] = -Minv @ C
        B = np.zeros(shape + (2 * n, n))
        B[..., n:, :] = np.broadcast_to(Minv, shape + (n, n))
        return A, B

    def modes(self, p, speeds):
        """The eigenvalues (m, N) of one design at ``speeds`` (m,), followed across speed and
        named by the model's modes, with the names of the columns: ``bikegen.modes.follow``
        (the same names and column order on any grid of speeds)."""
        P = self.parameters(p)
        if P.shape != ():
            raise ValueError(f"modes: one design at a time, got parameters of shape {P.shape}")
        return _modes.follow(lambda v: self.eigenvalues(P, v), speeds,
                             lambda v: self.state_space(P, v)[0], self.declared_modes)

    def stable_width(self, coef, vmax):
        """Total length of the speed intervals in (0, vmax) where each design (rows of the
        coefficient table ``coef``) is asymptotically stable (see :func:`stable_width`)."""
        if self.closed_form:
            return stable_width(coef, vmax, self.index)
        return _stability.stable_width(coef, self.layout, vmax)

    def stable_intervals(self, coef):
        """Open speed intervals of asymptotic stability of one design's coefficient row."""
        if self.closed_form:
            return stable_intervals(coef, self.index)
        return _stability.stable_intervals(coef, self.layout)


# -- numpy mirrors of the two-degree-of-freedom C kernels; I: coefficient name -> column ------
def polynomial(coef, v, I):
    """a0..a4 at speeds v: a0, b1 v, c0 + c2 v^2, (d1 + d3 v^2) v, e0 + e2 v^2."""
    c = coef
    v2 = v * v
    return np.stack([c[..., I["a0"]] + 0 * v, c[..., I["b1"]] * v,
                     c[..., I["c0"]] + c[..., I["c2"]] * v2,
                     (c[..., I["d1"]] + c[..., I["d3"]] * v2) * v,
                     c[..., I["e0"]] + c[..., I["e2"]] * v2], axis=-1)


def polynomial_roots(a):
    """Roots of a0 s^4 + ... + a4 for each row (companion matrices, numpy's eigvals), sorted by
    real part, then imaginary part."""
    a = np.asarray(a, dtype=np.float64)
    n = a.shape[:-1]
    comp = np.zeros(n + (4, 4))
    comp[..., 0, :] = -a[..., 1:] / a[..., :1]
    comp[..., 1, 0] = comp[..., 2, 1] = comp[..., 3, 2] = 1.0
    roots = np.linalg.eigvals(comp).astype(np.complex128)
    return np.sort(roots, axis=-1)


def lienard_chipart(coef, v, I):
    """Pozza (2009) eqs. (3.8)-(3.12): a4 > 0, a3 > 0, a1 > 0 and Delta3 > 0."""
    c = coef
    v2 = v * v
    a1 = c[..., I["b1"]] * v
    a3 = (c[..., I["d1"]] + c[..., I["d3"]] * v2) * v
    a4 = c[..., I["e0"]] + c[..., I["e2"]] * v2
    d3 = v2 * (c[..., I["r0"]] + v2 * (c[..., I["r2"]] + v2 * c[..., I["r4"]]))
    return (a1 > 0) & (a3 > 0) & (a4 > 0) & (d3 > 0)


def _quadratic_roots(A, B, C):
    """Real roots of A x^2 + B x + C (NaN where absent), without cancellation."""
    A, B, C = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (A, B, C)))
    x1 = np.full(A.shape, np.nan)
    x2 = np.full(A.shape, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        lin = (A == 0) & (B != 0)
        x1[lin] = -C[lin] / B[lin]
        disc = B * B - 4 * A * C
        quad = (A != 0) & (disc >= 0)
        q = -0.5 * (B + np.copysign(np.sqrt(np.where(quad, disc, 0.0)), B))
        qz = quad & (q == 0)
        qn = quad & (q != 0)
        x1[qn] = q[qn] / A[qn]
        x2[qn] = C[qn] / q[qn]
        x1[qz] = 0.0
    lo = np.fmin(x1, x2)                      # the one root where only one exists
    hi = np.where(np.isnan(x1) | np.isnan(x2), np.nan, np.fmax(x1, x2))
    return lo, hi


def _squared_cuts(c, I):
    """Candidate v^2 (rows of ``c`` (n, 11), each (n,), NaN where absent): the two roots of
    r4 x^2 + r2 x + r0 (Delta3 = 0), the root of d1 + d3 x (a3 = 0) and of e0 + e2 x (a4 = 0)."""
    x1, x2 = _quadratic_roots(c[:, I["r4"]], c[:, I["r2"]], c[:, I["r0"]])
    with np.errstate(divide="ignore", invalid="ignore"):
        x3 = np.where(c[:, I["d3"]] != 0, -c[:, I["d1"]] / c[:, I["d3"]], np.nan)
        x4 = np.where(c[:, I["e2"]] != 0, -c[:, I["e0"]] / c[:, I["e2"]], np.nan)
    return x1, x2, x3, x4


def _positive_sqrt(x):
    """sqrt(x) where x > 0, NaN elsewhere."""
    with np.errstate(invalid="ignore"):
        return np.where(x > 0, np.sqrt(np.where(x > 0, x, 0.0)), np.nan)


def boundary_speeds(coef, I):
    """Weave speeds (n, 2) and capsize speeds (n,) from coefficient rows (see the C header)."""
    c = np.atleast_2d(coef)
    x1, x2, _, xc = _squared_cuts(c, I)
    capsize = _positive_sqrt(xc)
    weave = np.full((c.shape[0], 2), np.nan)
    b1, d1, d3 = c[:, I["b1"]], c[:, I["d1"]], c[:, I["d3"]]
    for x in (x1, x2):
        ok = (x > 0) & (b1 * (d1 + d3 * x) > 0)
        speed = np.where(ok, np.sqrt(np.where(ok, x, 0.0)), np.nan)
        first_free = np.isnan(weave[:, 0])
        weave[:, 0] = np.where(first_free & ok, speed, weave[:, 0])
        weave[:, 1] = np.where(~first_free & ok, speed, weave[:, 1])
    return weave, capsize


def stable_intervals(coef, I):
    """Open speed intervals (low, high) on v > 0 where the bicycle is asymptotically stable.

    The Lienard-Chipart quantities change sign only at v = 0, the capsize speed, the roots of
    d1 + d3 v^2 and of r4 v^4 + r2 v^2 + r0; between consecutive such speeds the verdict is
    constant, so one test point per gap decides it. Boundary speeds themselves are marginal,
    not stable, so two stable gaps meeting at a speed stay two intervals. ``high`` may be inf.
    """
    c = dict(zip(I, (float(x) for x in np.asarray(coef, dtype=np.float64))))
    cuts = [0.0] + sorted({math.sqrt(x) for x in _squared_cuts_one(c)
                           if x > 0 and math.isfinite(x)})
    tests = [0.5 * (a + b) for a, b in zip(cuts[:-1], cuts[1:])] + [2.0 * cuts[-1] + 1.0]
    highs = cuts[1:] + [math.inf]
    return [(lo, hi) for lo, hi, v in zip(cuts, highs, tests) if _lienard_chipart_one(c, v)]


def _squared_cuts_one(c):
    """:func:`_squared_cuts` of one design (``c``: name -> float), as a list of the candidate
    v^2 that exist (the same operations on floats)."""
    out = []
    A, B, C = c["r4"], c["r2"], c["r0"]
    if A == 0.0:
        if B != 0.0:
            out.append(-C / B)
    else:
        disc = B * B - 4.0 * A * C
        if disc >= 0.0:
            q = -0.5 * (B + math.copysign(math.sqrt(disc), B))
            out.extend([q / A, C / q] if q != 0.0 else [0.0])
    if c["d3"] != 0.0:
        out.append(-c["d1"] / c["d3"])
    if c["e2"] != 0.0:
        out.append(-c["e0"] / c["e2"])
    return out


def _lienard_chipart_one(c, v):
    """:func:`lienard_chipart` of one design at one speed, on floats."""
    v2 = v * v
    a1 = c["b1"] * v
    a3 = (c["d1"] + c["d3"] * v2) * v
    a4 = c["e0"] + c["e2"] * v2
    d3 = v2 * (c["r0"] + v2 * (c["r2"] + v2 * c["r4"]))
    return a1 > 0 and a3 > 0 and a4 > 0 and d3 > 0


def stable_width(coef, vmax, I):
    """Total length of the speed intervals in (0, vmax) where each design (rows of ``coef``) is
    asymptotically stable -- the closed-form cut points of :func:`stable_intervals`,
    vectorized over designs."""
    c = np.atleast_2d(np.asarray(coef, dtype=np.float64))
    n = c.shape[0]
    cuts = _positive_sqrt(np.stack(_squared_cuts(c, I), axis=1))
    cuts = np.where(cuts < vmax, cuts, np.nan)
    cuts = np.concatenate([np.zeros((n, 1)), np.sort(cuts, axis=1), np.full((n, 1), float(vmax))],
                          axis=1)
    cuts = np.sort(np.where(np.isnan(cuts), vmax, cuts), axis=1)   # NaN -> empty gaps at vmax
    lo, hi = cuts[:, :-1], cuts[:, 1:]
    mid = 0.5 * (lo + hi)
    ok = lienard_chipart(c[:, None, :], mid, I) & (hi > lo)
    return np.sum(np.where(ok, hi - lo, 0.0), axis=1)


def inverse2(M):
    """Inverse of (..., 2, 2) matrices in closed form."""
    det = M[..., 0, 0] * M[..., 1, 1] - M[..., 0, 1] * M[..., 1, 0]
    inv = np.empty_like(M)
    inv[..., 0, 0] = M[..., 1, 1] / det
    inv[..., 1, 1] = M[..., 0, 0] / det
    inv[..., 0, 1] = -M[..., 0, 1] / det
    inv[..., 1, 0] = -M[..., 1, 0] / det
    return inv
