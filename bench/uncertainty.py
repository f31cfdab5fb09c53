"""Uncertainty propagation (bikegen.uncertainty) on the Browser's measured uncertainties, beside
what a user would otherwise write: a plain numpy Monte Carlo (the same normal samples, the
canonical matrices from BicycleParameters' benchmark_par_to_canonical, one sample at a time,
the weave and capsize speeds located by a batched numpy eigvals scan over 0..10 m/s),
and first-order propagation with the ``uncertainties`` package (``uncertainties.wrap`` of that
scan for one design: numerical derivatives). Per sample (Monte Carlo) and per propagation
(linear); the peers' results are compared with bikegen's in the notes."""

import os
import warnings

import numpy as np

#: The peers' speed grid (m/s): 0.01 m/s steps, the boundaries interpolated between points.
SPEEDS = np.linspace(0.0, 10.0, 1001)


def _canonical(p):
    """(M, C1, K0, K2), each (n, 2, 2), from BicycleParameters (parameters as (n,) arrays; its
    function takes one design at a time, through uncertainties.umath)."""
    from bicycleparameters.bicycle import benchmark_par_to_canonical
    n = len(next(iter(p.values())))
    mats = [benchmark_par_to_canonical({k: float(x[i]) for k, x in p.items()}) for i in range(n)]
    return tuple(np.array([m[j] for m in mats], dtype=float) for j in range(4))


def _scan(p, g=9.81):
    """Weave and capsize speeds (n,) of the designs ``p`` (dict of (n,) arrays) by an
    eigenvalue scan: the first speed where the largest real part turns negative, and the
    next where it turns positive again, interpolated linearly (NaN where none)."""
    M, C1, K0, K2 = _canonical(p)
    n = M.shape[0]
    Minv = np.linalg.inv(M)[:, None]                                  # (n, 1, 2, 2)
    v = SPEEDS[None, :, None, None]
    K = g * K0[:, None] + v**2 * K2[:, None]
    A = np.zeros((n, SPEEDS.size, 4, 4))
    A[..., 0:2, 2:4] = np.eye(2)
    A[..., 2:4, 0:2] = -Minv @ K
    A[..., 2:4, 2:4] = -Minv @ (v * C1[:, None])
    re = np.linalg.eigvals(A).real.max(axis=-1)                        # (n, speeds)
    stable = re < 0
    rows, cols = np.arange(n), np.arange(SPEEDS.size - 1)
    enter = ~stable[:, :-1] & stable[:, 1:]
    kw = np.where(enter.any(axis=1), enter.argmax(axis=1), -1)
    leave = stable[:, :-1] & ~stable[:, 1:] & (cols[None, :] > kw[:, None]) & (kw[:, None] >= 0)
    kc = np.where(leave.any(axis=1), leave.argmax(axis=1), -1)

    def at(k):
        r0, r1 = re[rows, k], re[rows, k + 1]
        return np.where(k >= 0, SPEEDS[k] + (SPEEDS[1] - SPEEDS[0]) * r0 / (r0 - r1), np.nan)
    return at(kw), at(kc)


def run(table, quick):
    from bench.run import timeit
    from bikegen import bicycles, uncertainty, whipple
    values, sigma = whipple.load_parameters(bicycles.path("browser"), uncertainties=True)
    names = whipple.PARAMETERS
    ncpu = os.cpu_count() or 1
    n = 10**5 if quick else 10**6
    n_peer = 50 if quick else 200
    group = "uncertainty propagation, Monte Carlo: the Browser's measured uncertainties"
    # the peer: the same independent normals, the valid draws kept (as bikegen's rejection)
    rng = np.random.default_rng(0)
    mu = np.array([values[k] for k in names])
    u = np.array([sigma[k] for k in names])
    table_ = mu + u * rng.standard_normal((4 * n_peer, len(names)))
    table_ = table_[uncertainty.valid_mask(table_, names)][:n_peer]
    samples = {k: table_[:, j] for j, k in enumerate(names)}
    try:
        peer = timeit(lambda: _scan(samples), repeat=3)
        ref = table.add(group, "numpy Monte Carlo: BicycleParameters canonical matrices, eigvals "
                        f"scan of {SPEEDS.size} speeds, {n_peer} samples", "per sample", peer,
                        n_peer)
        vw, vc = _scan(samples)
    except Exception as exc:  # BicycleParameters not installed or its API differs: say so
        table.note(f"uncertainty: the numpy Monte Carlo peer not measured: "
                   f"{type(exc).__name__}: {exc}")
        ref, vw = None, None
    for threads in ("1", str(ncpu)):
        os.environ["BIKEGEN_NUM_THREADS"] = threads
        res = {}

        def mc():
            res.update(uncertainty.monte_carlo(values, sigma, n=n, seed=0))
        table.add(group, f"uncertainty.monte_carlo, n = {n:.0e}, BIKEGEN_NUM_THREADS={threads}",
                  "per sample", timeit(mc, repeat=3), n, ref=ref)
    os.environ["BIKEGEN_NUM_THREADS"] = "1"
    if vw is not None:
        table.note(
            "uncertainty, Monte Carlo cross-check: weave mean/std "
            f"{res['weave']['mean']:.4f}/{res['weave']['std']:.4f} m/s (bikegen, {n:.0e} "
            f"samples) vs {np.nanmean(vw):.4f}/{np.nanstd(vw, ddof=1):.4f} (numpy scan, "
            f"{n_peer} samples); capsize {res['capsize']['mean']:.4f}/"
            f"{res['capsize']['std']:.4f} vs {np.nanmean(vc):.4f}/{np.nanstd(vc, ddof=1):.4f} "
            f"m/s; {res['rejected']} invalid draws rejected")
    # first order
    group = "uncertainty propagation, linear (first order): the Browser"
    lin = {}
    try:
        import uncertainties

        def one(*args):
            return _scan({k: np.array([x]) for k, x in zip(names, args)})

        weave = uncertainties.wrap(lambda *a: float(one(*a)[0][0]))
        capsize = uncertainties.wrap(lambda *a: float(one(*a)[1][0]))
        uf = [uncertainties.ufloat(values[k], sigma[k]) for k in names]
        got = {}

        def peer_linear():
            got["weave"], got["capsize"] = weave(*uf), capsize(*uf)
        ref = table.add(group, "uncertainties.wrap of the numpy eigvals scan (numerical "
                        "derivatives), weave and capsize", "per propagation",
                        timeit(peer_linear, repeat=3), 1)
    except Exception as exc:
        table.note(f"uncertainty: the uncertainties peer not measured: {type(exc).__name__}: "
                   f"{exc}")
        ref, got = None, {}

    def ours():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")       # the Browser's triangle-inequality warning
            lin.update(uncertainty.linear(values, sigma))
    table.add(group, "uncertainty.linear (AD gradients), weave, capsize and width",
              "per propagation", timeit(ours, repeat=5, number=5), 1, ref=ref)
    if got:
        table.note(
            "uncertainty, linear cross-check: weave std "
            f"{lin['weave']['std']:.4f} m/s (bikegen) vs {got['weave'].std_dev:.4f} "
            f"(uncertainties), capsize {lin['capsize']['std']:.4f} vs "
            f"{got['capsize'].std_dev:.4f} m/s")
