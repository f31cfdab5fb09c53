"""Propagation of measured parameter uncertainties to the weave and capsize speeds and the
stable speed range of the linearized Whipple bicycle.

Input: ``(values, uncertainties)`` as returned by
``whipple.load_parameters(path, uncertainties=True)`` (a BicycleParameters file's
``value+/-u`` lines; u = 0 where none is given), each u read as the standard deviation of an
independent normal distribution (the files give no correlations, so none are modelled; a real
measurement correlates e.g. a frame's inertia components).

Two estimates, both returned by :func:`propagate`:

- linear (first-order, "delta method"): sigma_v^2 = sum_k (dv/dp_k u_k)^2 with the exact
  gradients of :mod:`bikegen.sensitivity` (CasADi AD + implicit differentiation), mean = the
  nominal speed;
- Monte Carlo: n samples p = values + u z, z ~ N(0, 1) independently per parameter, evaluated
  with the batch kernels (closed-form boundaries and the Lienard-Chipart test). Samples that
  are not a valid bicycle -- the checks of ``whipple.parameters`` (a length or frame mass
  <= 0, a negative wheel mass or inertia, |lam| >= pi/2, an inertia tensor with a negative
  principal moment or breaking the triangle inequality by more than
  ``bikegen.params.TRIANGLE_TOLERANCE``) or det M <= 0 -- are rejected and replaced by further
  draws, i.e. the distribution is the normal truncated to the valid set (the rejection rate is
  reported). The random stream is numpy's PCG64 from ``seed``, drawn in fixed-size blocks, so
  the output is a function of (values, uncertainties, n, seed) only -- not of the thread count.

The stable range of a design is taken as (v_w, v_c): from the lowest weave speed v_w to the
capsize speed v_c (the structure of every measured bicycle and of the benchmark, where
``whipple.boundaries(p)["stable"] == [(v_w, v_c)]``). For each sample the Monte Carlo also
checks it: the range exists when both speeds exist and v_w < v_c, and it is confirmed when the
bicycle is stable (Lienard-Chipart) at the midpoint (v_w + v_c) / 2. Samples where a boundary
disappears (NaN), or the range is empty or not stable, are counted, not averaged.
"""

import math
import time
import warnings

import numpy as np

from . import params as _params

#: Quantities reported: the lowest weave speed, the capsize speed and the stable width (m/s).
QUANTITIES = ("weave", "capsize", "width")

_BLOCK = 1 << 17


def _whipple():
    from bikegen import whipple
    return whipple


def valid_mask(table, names):
    """Boolean mask (n,) of the rows of ``table`` (n, 26) that pass the validity rules of
    ``whipple.parameters`` (the model spec's rules, vectorized, without raising; det M is
    checked separately)."""
    return _params.rule_mask(table, names, _whipple()._MODEL.spec["rules"])


def _evaluate(table, names, backend):
    """Speeds of validated sample rows: dict of (m,) arrays weave, capsize, width, exists,
    confirmed; and the number of rows rejected for det M <= 0."""
    wh = _whipple()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")           # triangle-inequality warnings of samples
        P = wh.parameters({n: table[:, k] for k, n in enumerate(names)})
    M = wh.canonical(P, backend=backend)[0]
    detM = M[..., 0, 0] * M[..., 1, 1] - M[..., 0, 1] * M[..., 1, 0]
    good = detM > 0
    if not good.all():
        return _evaluate(table[good], names, backend)[0], int((~good).sum())
    b = wh.boundaries(P, backend=backend)
    vw, vc = b["weave"][:, 0], b["capsize"][:, 0]
    exists = np.isfinite(vw) & np.isfinite(vc) & (vw < vc)
    mid = np.where(exists, 0.5 * (vw + vc), 1.0)
    confirmed = exists & wh.is_stable(P, mid, backend=backend)
    return {"weave": vw, "capsize": vc, "width": vc - vw, "exists": exists,
            "confirmed": confirmed}, 0


def _as_vector(mapping, names, what):
    if not hasattr(mapping, "keys"):
        raise TypeError(f"{what} must be a mapping of parameter name -> value")
    missing = [n for n in names if n not in mapping]
    if missing:
        raise ValueError(f"{what}: missing parameter(s): " + ", ".join(missing))
    unknown = [k for k in mapping if k not in names]
    if unknown:
        raise ValueError(f"{what}: unknown parameter name(s): " + ", ".join(map(repr, unknown)))
    out = np.empty(len(names))
    for k, n in enumerate(names):
        x = mapping[n]
        try:
            out[k] = float(x)
        except (TypeError, ValueError):
            raise TypeError(f"{what}: parameter {n!r} must be a number, got {x!r}") from None
        if not math.isfinite(out[k]):
            raise ValueError(f"{what}: parameter {n!r} is {out[k]} (must be finite)")
    return out


def linear(values, uncertainties, backend=None):
    """First-order propagation: dict quantity -> {'mean', 'std', 'gradient' (26,),
    'contributions' [(name, share of the variance)] sorted descending}; NaN when the nominal
    design lacks the boundary. Assumes independent parameters."""
    wh = _whipple()
    names = wh.PARAMETERS
    mu = _as_vector(values, names, "values")
    u = _as_vector(uncertainties, names, "uncertainties")
    if (u < 0).any():
        raise ValueError(f"uncertainties: parameter {names[int(np.argmax(u < 0))]!r} is negative")
    s = wh.sensitivities(dict(zip(names, mu)), backend=backend)
    grads = {"weave": s["weave"][0], "capsize": s["capsize"][0]}
    grads["width"] = grads["capsize"] - grads["weave"]
    speeds = {"weave": s["weave_speed"][0], "capsize": s["capsize_speed"][0]}
    speeds["width"] = speeds["capsize"] - speeds["weave"]
    out = {}
    for q in QUANTITIES:
        terms = (grads[q] * u) ** 2
        var = float(terms.sum())
        shares = terms / var if var > 0 else np.zeros_like(terms)
        order = np.argsort(-np.nan_to_num(shares), kind="stable")
        out[q] = {"mean": float(speeds[q]), "std": math.sqrt(var), "gradient": grads[q].copy(),
                  "contributions": [(names[j], float(shares[j])) for j in order]}
    return out


def monte_carlo(values, uncertainties, n=10**6, seed=0, backend=None, max_draws=None):
    """Monte Carlo propagation with ``n`` accepted samples (see the module docstring).

    Returns dict: per quantity {'mean', 'std', 'quantiles' (2.5 %, 50 %, 97.5 %), 'missing'
    (fraction of samples without it)} over the samples where it exists; 'n', 'drawn',
    'rejected' (invalid bicycles), 'range_exists', 'range_confirmed' (fractions), 'seconds',
    'samples_per_second'. ``max_draws`` (default 10 n) bounds the rejection loop.
    """
    wh = _whipple()
    names = wh.PARAMETERS
    if int(n) != n or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    n = int(n)
    mu = _as_vector(values, names, "values")
    u = _as_vector(uncertainties, names, "uncertainties")
    if (u < 0).any():
        raise ValueError(f"uncertainties: parameter {names[int(np.argmax(u < 0))]!r} is negative")
    if not valid_mask(mu[None, :], names)[0]:
        wh.parameters(dict(zip(names, mu)))        # raises naming the parameter
    max_draws = 10 * n if max_draws is None else max_draws
    backend = wh.backend(backend)
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    parts, have, drawn, rejected = [], 0, 0, 0
    while have < n:
        if drawn >= max_draws:
            raise RuntimeError(f"monte_carlo: only {have} of {n} samples valid after {drawn} "
                               "draws; the uncertainties reach far outside the valid set")
        z = rng.standard_normal((_BLOCK, len(names)))
        table = mu + u * z
        drawn += _BLOCK
        ok = valid_mask(table, names)
        rejected += int((~ok).sum())
        table = np.ascontiguousarray(table[ok][: n - have])
        if table.shape[0] == 0:
            continue
        res, bad = _evaluate(table, names, backend)
        rejected += bad
        parts.append(res)
        have += res["weave"].shape[0]
    seconds = time.perf_counter() - t0
    res = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    out = {"n": n, "drawn": drawn, "rejected": rejected, "seed": seed,
           "range_exists": float(res["exists"].mean()),
           "range_confirmed": float(res["confirmed"].mean()),
           "seconds": seconds, "samples_per_second": n / seconds}
    for q in QUANTITIES:
        x = res[q]
        finite = np.isfinite(x) if q != "width" else res["exists"]
        xs = x[finite]
        out[q] = {"mean": float(xs.mean()) if xs.size else math.nan,
                  "std": float(xs.std(ddof=1)) if xs.size > 1 else math.nan,
                  "quantiles": (tuple(float(t) for t in np.quantile(xs, [0.025, 0.5, 0.975]))
                                if xs.size else (math.nan,) * 3),
                  "missing": float(1.0 - finite.mean())}
    return out


def propagate(values, uncertainties, n=10**6, seed=0, backend=None, std_tolerance=0.2,
              bias_tolerance=0.2):
    """Linear and Monte Carlo propagation of parameter uncertainties, and where they disagree.

    ``values``, ``uncertainties``: mappings of the 26 parameters (``whipple.load_parameters(path,
    uncertainties=True)``), uncertainties as standard deviations (same units as the values).
    Returns dict with 'nominal' ({'weave', 'capsize', 'width', 'stable'} of the nominal design,
    m/s), 'linear' (:func:`linear`), 'monte_carlo' (:func:`monte_carlo`) and 'disagreements':
    a list of strings, one per finding --

    - the relative difference of the standard deviations |s_mc - s_lin| / s_mc exceeds
      ``std_tolerance`` (default 20 %);
    - the Monte Carlo mean is further than ``bias_tolerance`` standard deviations from the
      nominal speed (a second-order bias the linear estimate cannot see);
    - some samples lose a boundary (NaN) or the stable range (empty or not stable), which the
      linear estimate cannot represent;
    - the nominal stable set is not the single interval (v_w, v_c).
    """
    wh = _whipple()
    names = wh.PARAMETERS
    mu = _as_vector(values, names, "values")
    b = wh.boundaries(dict(zip(names, mu)), backend=backend)
    nominal = {"weave": float(b["weave"][0]), "capsize": float(b["capsize"][0]),
               "stable": b["stable"]}
    nominal["width"] = nominal["capsize"] - nominal["weave"]
    lin = linear(values, uncertainties, backend=backend)
    mc = monte_carlo(values, uncertainties, n=n, seed=seed, backend=backend)
    notes = []
    if not (len(b["stable"]) == 1 and b["stable"][0][0] == nominal["weave"]
            and b["stable"][0][1] == nominal["capsize"]):
        notes.append(f"nominal stable set {b['stable']} is not the single interval "
                     f"(weave, capsize) = ({nominal['weave']}, {nominal['capsize']}); "
                     "the stable-range statistics do not describe it")
    for q in QUANTITIES:
        sl, sm = lin[q]["std"], mc[q]["std"]
        if math.isfinite(sl) and math.isfinite(sm) and sm > 0:
            rel = abs(sm - sl) / sm
            if rel > std_tolerance:
                notes.append(f"{q}: standard deviations differ by {rel:.0%} "
                             f"(linear {sl:.4g}, Monte Carlo {sm:.4g} m/s)")
            bias = (mc[q]["mean"] - nominal[q]) / sm
            if abs(bias) > bias_tolerance:
                notes.append(f"{q}: Monte Carlo mean {mc[q]['mean']:.4g} m/s is {bias:+.2f} "
                             f"standard deviations from the nominal {nominal[q]:.4g} m/s")
        if mc[q]["missing"] > 0:
            notes.append(f"{q}: missing in {mc[q]['missing']:.3%} of the samples "
                         "(a boundary disappears or the range is empty)")
    if mc["range_confirmed"] < mc["range_exists"]:
        notes.append(f"stable range: (weave, capsize) exists in {mc['range_exists']:.3%} of "
                     f"the samples but is stable at its midpoint in only "
                     f"{mc['range_confirmed']:.3%}")
    return {"nominal": nominal, "linear": lin, "monte_carlo": mc, "disagreements": notes}
