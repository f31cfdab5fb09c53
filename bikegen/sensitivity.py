"""Parameter sensitivities of the linearized Whipple bicycle: gradients of the weave and capsize
speeds and of the eigenvalues with respect to the 26 benchmark parameters, and elasticities.

Method (exact up to rounding, branch-free). CasADi's AD gives the Jacobian of the per-design
coefficients a0 b1 c0 c2 d1 d3 e0 e2 r0 r2 r4 (Pozza 2009, App. B) with respect to the
parameters (derive/analyses/sensitivity.py -> the generated sensitivity kernels, C and numpy). Implicit differentiation then gives

- boundary speeds, F(v*, p) = 0:  dv*/dp = -(dF/dp) / (dF/dv), with
  weave   F_w = r4 v^4 + r2 v^2 + r0  (Delta3 = v^2 F_w, Pozza 2009 eq. 3.12 and App. B),
  capsize F_c = e0 + e2 v^2           (the constant coefficient a4 of the polynomial);
- a simple eigenvalue s of P(s) = sum_i a_i(p, v) s^(4-i):
  ds/dp = -(sum_i (da_i/dp) s^(4-i)) / P'(s).

At a double root (a weave speed where the two roots of F_w merge, an eigenvalue where a complex
pair splits into two real ones) the quantity is not differentiable and the gradient is +-inf or
NaN.

Elasticity: E = (p / v) dv/dp = d ln v / d ln |p|, i.e. scaling parameter p by (1 + eps) changes
the speed by the factor (1 + E eps) to first order. This is defined for negative parameters as
well (zB, zH, IBxz, IHxz, a negative trail c: scaling them by 1 + eps moves them further from
zero, e.g. raises a mass centre) and keeps its sign convention; for a parameter that is exactly
zero it is 0 (scaling zero changes nothing) -- the gradient dv/dp itself is still reported.

The runtime is model-independent: :class:`Sensitivity` binds it to a model's linear analysis
(bikegen.linear.LinearModel) and the model's ``sensitivity`` spec; the public entry points are
``bikegen.whipple.sensitivities``, ``eigenvalue_sensitivities`` and ``coefficient_jacobian``.
"""

import numpy as np

from . import _clib, _parallel, spec as _spec

class Sensitivity:
    """Sensitivities of one model's linear analysis (``linear``: a bikegen.linear.LinearModel
    whose spec also declares the ``sensitivity`` analysis)."""

    def __init__(self, linear):
        self.linear = linear
        _, part, self._np = _spec.analysis(linear.name, "sensitivity")
        if tuple(part["coefficients"]) != linear.coefficient_names:
            raise ValueError(f"model {linear.name!r}: the sensitivity and linear analyses "
                             "disagree on the coefficient layout")
        self.kernels = _clib.Kernels.from_spec(part, probe="jacobian")
        self.index = linear.index

    def _backend(self, backend):
        return self.kernels.backend(backend)

    # -- the coefficient Jacobian ----------------------------------------------------------
    def jacobian_table(self, P, backend):
        """d coef_r / d p_k of the validated designs ``P``: array (n, n_coef, k), cached on
        ``P``."""
        key = ("coefficient_jacobian", backend)
        hit = P._cache.get(key)
        if hit is not None:
            return hit
        n, k = P.table.shape
        nc = len(self.index)
        if backend == "c":
            out = np.empty((n, nc * k))
            self.kernels.check(self.kernels.function("jacobian")(
                n, _clib.address(P.table), _clib.address(out)), "sensitivity jacobian")
        else:
            (cols,) = self._np.coefficient_jacobian([P.table[:, j] for j in range(k)])
            out = np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,))
                            for c in cols], axis=-1)
        out = np.ascontiguousarray(out.reshape(n, nc, k))
        out.setflags(write=False)
        P._cache[key] = out
        return out

    def coefficient_jacobian(self, p, backend=None):
        """Jacobian of the coefficients (the model's ``COEFFICIENTS``) with respect to the
        parameters (``PARAMETERS`` order): shape p.shape + (n_coef, k); entry [..., r, k] is
        d coef_r / d p_k in the units of coef_r per unit of p_k. CasADi AD of
        derive.charpoly."""
        backend = self._backend(backend)
        P = self.linear.parameters(p)
        return self.jacobian_table(P, backend).reshape(
            P.shape + (len(self.index), len(P.names))).copy()

    def sensitivities(self, p, backend=None):
        """Gradients of the boundary speeds with respect to the 26 parameters.

        Returns a dict with

        - ``weave`` (..., 2, 26): dv/dp_k of the weave speeds of ``whipple.boundaries(p)["weave"]``
          ((m/s) per unit of p_k: per m, rad, kg, kg m^2, m/s^2), NaN where the speed is NaN;
        - ``capsize`` (..., 1, 26): the same for the capsize speed;
        - ``weave_elasticity`` (..., 2, 26), ``capsize_elasticity`` (..., 1, 26): (p / v) dv/dp,
          dimensionless (see the module docstring for zero and negative parameters);
        - ``weave_speed`` (..., 2), ``capsize_speed`` (..., 1): the speeds differentiated (m/s);
        - ``parameters``: the 26 names, the order of the last axis.

        Implicit differentiation of F_w = r4 v^4 + r2 v^2 + r0 and F_c = e0 + e2 v^2 (module
        docstring), with the coefficient Jacobian from CasADi AD.
        """
        model = self.linear
        backend = self._backend(backend)
        P = model.parameters(p)
        coef = model.coefficient_table(P, backend)
        jac = self.jacobian_table(P, backend)
        b = model.boundaries(P, backend=backend)
        n, k = P.table.shape
        weave = np.ascontiguousarray(b["weave"], dtype=np.float64).reshape(n, 2)
        capsize = np.ascontiguousarray(b["capsize"], dtype=np.float64).reshape(n)
        if backend == "c":
            dweave = np.empty((n, 2, k))
            dcap = np.empty((n, k))
            at = _clib.address
            self.kernels.check(self.kernels.function("boundaries")(
                n, model._coefficient_address(P), at(jac), at(weave), at(capsize), at(dweave),
                at(dcap)), "sensitivity boundaries")
        else:
            dweave, dcap = boundary_gradients(coef, jac, weave, capsize, self.index)
        dcap = dcap[:, None, :]
        ew = _elasticity(P.table, weave, dweave)
        ec = _elasticity(P.table, capsize[:, None], dcap)
        shape = P.shape
        return {
            "weave": dweave.reshape(shape + (2, k)),
            "capsize": dcap.reshape(shape + (1, k)),
            "weave_elasticity": ew.reshape(shape + (2, k)),
            "capsize_elasticity": ec.reshape(shape + (1, k)),
            "weave_speed": weave.reshape(shape + (2,)),
            "capsize_speed": capsize.reshape(shape + (1,)),
            "parameters": tuple(P.names),
        }


    def eigenvalue_sensitivities(self, p, v, backend=None):
        """ds/dp_k of the eigenvalues of ``whipple.eigenvalues(p, v)``: complex, shape (..., 4, 26)
        ((1/s) per unit of p_k), eigenvalues in the order of ``whipple.eigenvalues``, parameters in
        ``whipple.PARAMETERS`` order. ``p`` and ``v`` broadcast as in ``whipple.eigenvalues``.

        ds/dp = -(sum_i (da_i/dp) s^(4-i)) / P'(s) (implicit differentiation of P(s; p, v) = 0);
        inf or NaN at a multiple eigenvalue, where the eigenvalue is not differentiable.
        """
        model = self.linear
        backend = self._backend(backend)
        P, vv, shape, _ = model._layout(p, v)
        coef = model.coefficient_table(P, backend)
        jac = self.jacobian_table(P, backend)
        eig = np.ascontiguousarray(model.eigenvalues(P, vv, backend=backend).reshape(-1, 4))
        total = eig.shape[0]
        k = P.table.shape[1]
        out = np.empty((total, 4, k), dtype=np.complex128)
        nd = coef.shape[0]
        coef_at = model._coefficient_address(P) if backend == "c" else None

        def work(start, stop):
            design, speed = model._points(P, vv, shape, False, start, stop)
            if backend == "c":
                e = np.ascontiguousarray(eig[start:stop]).view(np.float64)
                dst = out[start:stop].view(np.float64)
                at = _clib.address
                self.kernels.check(self.kernels.function("eigenvalues")(
                    stop - start, nd, coef_at, at(jac), at(design), at(speed), at(e), at(dst)),
                    "sensitivity eigenvalues")
            else:
                out[start:stop] = _eigen_gradients_numpy(coef[design], jac[design], speed,
                                                         eig[start:stop], self.index)

        _parallel.run(total, work, max_chunk=1 << 14)
        return out.reshape(shape + (4, k))


    def table(self, p, by="weave", backend=None):
        """Parameters ranked by the size of their elasticity, for one design.

        Returns a list of rows ``(name, dv_weave/dp, elasticity_weave, dv_capsize/dp,
        elasticity_capsize)`` (floats; NaN where the bicycle has no such speed), sorted by
        decreasing |elasticity| of ``by``: 'weave' (the lowest weave speed, the lower end of the
        usual stable range), 'capsize', or 'max' (the larger of the two). Gradients in (m/s) per
        unit of the parameter; elasticities (p / v) dv/dp, dimensionless.
        """
        if by not in ("weave", "capsize", "max"):
            raise ValueError(f"by must be 'weave', 'capsize' or 'max', got {by!r}")
        s = self.sensitivities(p, backend=backend)
        if s["weave"].ndim != 2:
            raise ValueError("table: expects one design (scalar parameters), got parameters of "
                             f"shape {s['weave'].shape[:-2]}")
        dw, ew = s["weave"][0], s["weave_elasticity"][0]
        dc, ec = s["capsize"][0], s["capsize_elasticity"][0]
        rows = [(name, float(dw[j]), float(ew[j]), float(dc[j]), float(ec[j]))
                for j, name in enumerate(s["parameters"])]

        def size(row):
            w, c = abs(row[2]), abs(row[4])
            w, c = (0.0 if np.isnan(w) else w), (0.0 if np.isnan(c) else c)
            return {"weave": w, "capsize": c, "max": max(w, c)}[by]

        return sorted(rows, key=lambda r: -size(r))


# -- boundary speeds ---------------------------------------------------------------------------
def boundary_gradients(coef, jac, weave, capsize, I):
    """numpy mirror of ``bg_whipple_sensitivity_boundaries``: (dweave (n, 2, k), dcapsize (n, k))
    from coef (n, 11), jac (n, 11, k), weave (n, 2), capsize (n,); NaN where the speed is NaN;
    ``I``: coefficient name -> column."""
    c, J = np.asarray(coef), np.asarray(jac)
    v = np.asarray(weave)
    v2 = (v * v)[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        dfdv = 2.0 * v * (2.0 * c[:, None, I["r4"]] * v * v + c[:, None, I["r2"]])
        dF = J[:, None, I["r0"]] + v2 * (J[:, None, I["r2"]] + v2 * J[:, None, I["r4"]])
        dweave = -dF / dfdv[..., None]
        vc = np.asarray(capsize).reshape(-1)
        vc2 = (vc * vc)[:, None]
        dcap = -(J[:, I["e0"]] + vc2 * J[:, I["e2"]]) / (2.0 * c[:, I["e2"]] * vc)[:, None]
    dweave[np.isnan(v)] = np.nan
    dcap[np.isnan(vc)] = np.nan
    return dweave, dcap


def _elasticity(values, speeds, grad):
    """(p / v) dv/dp with p (n, k), v (n, m), grad (n, m, k); 0 where p == 0, NaN where v is."""
    with np.errstate(divide="ignore", invalid="ignore"):
        e = values[:, None, :] * grad / speeds[..., None]
    e[np.broadcast_to(values[:, None, :] == 0, e.shape) & ~np.isnan(speeds)[..., None]] = 0.0
    return e


# -- eigenvalues -------------------------------------------------------------------------------
def _eigen_gradients_numpy(coef, jac, v, eig, I):
    """numpy mirror of ``bg_whipple_sensitivity_eigenvalues`` for points: coef (n, 11),
    jac (n, 11, k), v (n,), eig (n, 4) complex -> (n, 4, k) complex."""
    c, J = coef, jac
    s, s2 = v[:, None], (v * v)[:, None]
    a0 = c[:, I["a0"]][:, None]
    a1 = c[:, I["b1"]][:, None] * v[:, None]
    a2 = c[:, I["c0"]][:, None] + c[:, I["c2"]][:, None] * s2
    a3 = (c[:, I["d1"]][:, None] + c[:, I["d3"]][:, None] * s2) * s
    da0 = J[:, I["a0"]]
    da1 = J[:, I["b1"]] * s
    da2 = J[:, I["c0"]] + J[:, I["c2"]] * s2
    da3 = (J[:, I["d1"]] + J[:, I["d3"]] * s2) * s
    da4 = J[:, I["e0"]] + J[:, I["e2"]] * s2
    z = eig
    z2 = z * z
    z3 = z2 * z
    z4 = z3 * z
    dP = 4.0 * a0 * z3 + 3.0 * a1 * z2 + 2.0 * a2 * z + a3                   # (n, 4)
    num = (da0[:, None] * z4[..., None] + da1[:, None] * z3[..., None]
           + da2[:, None] * z2[..., None] + da3[:, None] * z[..., None] + da4[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        return -num / dP[..., None]


# -- ranked table ------------------------------------------------------------------------------
def format_table(rows):
    """The rows of :func:`table` as aligned text lines."""
    lines = [f"{'parameter':9s} {'dv_weave/dp':>14s} {'elasticity':>11s} "
             f"{'dv_capsize/dp':>14s} {'elasticity':>11s}"]
    for name, dw, ew, dc, ec in rows:
        lines.append(f"{name:9s} {dw:14.6g} {ew:11.5f} {dc:14.6g} {ec:11.5f}")
    return lines
