"""Design-space sweeps beyond one machine's memory or patience, on Dask.

A sweep is a Cartesian grid over some of the 26 parameters (``axes``: name -> 1-D values, the
others fixed at ``base``) by speeds; every point is an independent call of the batch kernels, so
the grid is a lazy ``dask.array`` whose blocks are built on the workers from the axis values and
evaluated with ``whipple.is_stable`` / ``eigenvalues`` / ``charpoly`` / ``boundaries``
(``dask.array.map_blocks``). Each block is a grid (design axes before the speed axis), the fast
path of the kernels, and no block depends on another; the results are exactly (bitwise) those
of the in-process call on the whole grid (:func:`local_sweep`), because each point is computed
by the same deterministic kernel whichever block it falls in.

Nothing is materialized until computed: reduce (``.mean(axis=-1)``: the fraction of stable
speeds per design), select, or store (``.to_zarr``) a grid far larger than memory.

Local (threads, ``dask.diagnostics.ProgressBar``)::

    from bikegen import dask_sweep
    st = dask_sweep.sweep(base, {"c": np.linspace(0, .2, 200), "lam": ..., "mB": ...},
                          speeds=np.linspace(0, 10, 101))
    frac = dask_sweep.compute(st.mean(axis=-1))

A cluster (``pip install 'bikegen[dask]'`` on every machine, the same bikegen version; start
``dask scheduler`` on one host and ``dask worker tcp://HOST:8786 --nthreads 1 --nworkers N``
on each, with ``BIKEGEN_NUM_THREADS=1`` so that Dask, not bikegen, owns the cores)::

    from distributed import Client
    client = Client("tcp://HOST:8786")                 # the scheduler address
    frac = dask_sweep.compute(st.mean(axis=-1), client=client)   # distributed progress bar

Requires the ``dask`` extra (``dask[array]``, ``distributed``); bikegen itself does not.
"""

import functools
import math

import numpy as np

#: Kinds of sweep: (dtype, trailing output shape, uses speeds).
KINDS = {
    "is_stable": (np.bool_, (), True),
    "eigenvalues": (np.complex128, (4,), True),
    "charpoly": (np.float64, (5,), True),
    "boundaries": (np.float64, (3,), False),     # weave[0], weave[1], capsize (m/s)
}

#: Default number of points per block (about 8 MB of eigenvalues, 1 MB of booleans).
BLOCK_POINTS = 1 << 19


def _whipple():
    from bikegen import whipple
    return whipple


def _check(base, axes, speeds, kind):
    wh = _whipple()
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {sorted(KINDS)}, got {kind!r}")
    if not hasattr(axes, "keys") or not axes:
        raise ValueError("axes must be a non-empty mapping of parameter name -> 1-D values")
    for name, vals in axes.items():
        if name not in wh.PARAMETERS:
            raise ValueError(f"axes: unknown parameter name {name!r}")
        if np.ndim(vals) != 1 or len(vals) == 0:
            raise ValueError(f"axes: parameter {name!r} needs a non-empty 1-D array of values")
    fixed = {k: v for k, v in base.items() if k not in axes}
    missing = [n for n in wh.PARAMETERS if n not in base and n not in axes]
    if missing:
        raise ValueError("base: missing parameter(s): " + ", ".join(missing))
    for k, v in fixed.items():
        if np.ndim(v) != 0:
            raise ValueError(f"base: parameter {k!r} must be a scalar (sweep it as an axis)")
    first = {k: float(np.asarray(v, dtype=float)[0]) for k, v in axes.items()}
    for name, vals in axes.items():          # each axis over its range, the others at their
        wh.parameters({**fixed, **first, name: np.asarray(vals, dtype=float)})   # first value
    if KINDS[kind][2]:
        if speeds is None or np.ndim(speeds) != 1 or len(speeds) == 0:
            raise ValueError(f"kind {kind!r} needs speeds: a non-empty 1-D array (m/s)")
    return {k: float(v) for k, v in fixed.items()}


def _block(*blocks, fixed, names, kind, backend, with_speeds):
    """Evaluate one block on a worker (a module-level function: picklable for a cluster).
    ``blocks``: the axis values, each shaped to broadcast along its own grid axis, then the
    speeds (shape (1, ..., 1, b_v)) when the kind has a speed axis."""
    wh = _whipple()
    if with_speeds:
        *axis_blocks, v = blocks
        p = {**fixed, **dict(zip(names, axis_blocks))}        # shape (b_1, ..., b_k, 1)
        return getattr(wh, kind)(p, v.reshape(-1), backend=backend)
    p = {**fixed, **dict(zip(names, blocks))}
    b = wh.boundaries(p, backend=backend)
    return np.concatenate([b["weave"], b["capsize"]], axis=-1)


def _default_chunks(sizes, block_points):
    """Chunk sizes: the trailing axes whole as far as they fit in ``block_points``, the
    leading axes split."""
    chunks, budget = [], block_points
    for n in reversed(sizes):
        c = max(1, min(n, budget))
        chunks.append(c)
        budget = max(1, budget // c)
    return tuple(reversed(chunks))


def sweep(base, axes, speeds=None, kind="is_stable", chunks=None, backend=None,
          block_points=BLOCK_POINTS):
    """A lazy Dask array of the kernels over the grid ``axes`` (x ``speeds``).

    ``base``: the 26 parameters (the swept ones may be omitted); ``axes``: ordered mapping
    name -> 1-D values, giving grid axes 0 .. k-1 in that order; ``speeds``: 1-D (m/s), the last
    grid axis, for kind 'is_stable' (bool, shape (n_1, ..., n_k, n_v)), 'eigenvalues' (complex,
    (..., n_v, 4), 1/s), 'charpoly' (float, (..., n_v, 5)); kind 'boundaries' has no speed axis:
    (n_1, ..., n_k, 3) = weave[0], weave[1], capsize (m/s, NaN where absent). ``chunks``: chunk
    sizes of the grid axes (design axes, then speeds), default about ``block_points`` points per
    block; for 'eigenvalues' the speed block is rounded up to whole runs of
    ``whipple.WARM_RUN`` speeds (the kernel's warm-start runs). Values equal
    ``local_sweep(base, axes, speeds, kind)`` exactly.
    """
    import dask.array as da
    fixed = _check(base, axes, speeds, kind)
    dtype, tail, with_speeds = KINDS[kind]
    names = list(axes)
    k = len(names)
    sizes = [len(axes[n]) for n in names] + ([len(speeds)] if with_speeds else [])
    if chunks is None:
        chunks = _default_chunks(sizes, block_points)
    if len(chunks) != len(sizes):
        raise ValueError(f"chunks: expected {len(sizes)} sizes (one per grid axis), got "
                         f"{len(chunks)}")
    if kind == "eigenvalues":
        # the grid eigenvalue kernel warm-starts along each row of speeds and restarts cold
        # every WARM_RUN speeds: speed blocks hold whole runs, so blocks equal the local sweep
        run = _whipple().WARM_RUN
        cv = chunks[k]
        if not isinstance(cv, (int, np.integer)):
            raise ValueError("chunks: the speed axis of an eigenvalue sweep takes one block size")
        chunks = tuple(chunks[:k]) + (min(sizes[k], -(-int(cv) // run) * run),)
    nd = len(sizes)
    args = []
    for i, n in enumerate(names):
        vals = np.asarray(axes[n], dtype=np.float64)
        shape = [1] * nd
        shape[i] = vals.size
        args.append(da.from_array(vals, chunks=chunks[i]).reshape(shape))
    if with_speeds:
        v = np.asarray(speeds, dtype=np.float64)
        args.append(da.from_array(v, chunks=chunks[k]).reshape([1] * k + [v.size]))
    grid_chunks = tuple(a.chunks[i] for i, a in enumerate(args))
    fn = functools.partial(_block, fixed=fixed, names=names, kind=kind, backend=backend,
                           with_speeds=with_speeds)
    # output chunks given explicitly: blockwise's own inference takes a broadcast axis's
    # chunks from the first argument, which is 1 wide when an axis is a single block
    kwargs = dict(chunks=grid_chunks)
    if tail:
        kwargs = dict(new_axis=nd, chunks=grid_chunks + tuple((t,) for t in tail))
    return da.map_blocks(fn, *args, dtype=dtype, name=f"bikegen-{kind}", **kwargs)


def local_sweep(base, axes, speeds=None, kind="is_stable", backend=None):
    """The same grid computed in-process in one call of the kernels (the reference for
    :func:`sweep`; needs the whole result in memory)."""
    wh = _whipple()
    fixed = _check(base, axes, speeds, kind)
    names = list(axes)
    k = len(names)
    _, _, with_speeds = KINDS[kind]
    nd = k + (1 if with_speeds else 0)
    p = dict(fixed)
    for i, n in enumerate(names):
        shape = [1] * nd
        shape[i] = len(axes[n])
        p[n] = np.asarray(axes[n], dtype=np.float64).reshape(shape)
    if with_speeds:
        return getattr(wh, kind)(p, np.asarray(speeds, dtype=np.float64), backend=backend)
    b = wh.boundaries(p, backend=backend)
    return np.concatenate([b["weave"], b["capsize"]], axis=-1)


def compute(arr, client=None, progress=True, scheduler="threads"):
    """Compute a Dask array (or a reduction of one) with progress reporting.

    Without ``client``: the local ``scheduler`` ('threads' by default) with
    ``dask.diagnostics.ProgressBar``. With a ``distributed.Client`` (e.g.
    ``Client("tcp://scheduler:8786")``, or one of a ``LocalCluster``): submitted to its
    cluster, with ``distributed.progress`` (a text bar in a terminal, a widget in a notebook).
    """
    if client is None:
        if progress:
            from dask.diagnostics import ProgressBar
            with ProgressBar():
                return arr.compute(scheduler=scheduler)
        return arr.compute(scheduler=scheduler)
    future = client.compute(arr)
    if progress:
        from distributed import progress as _progress
        _progress(future)
    return future.result()


def throughput(kind="is_stable", points=4_000_000, client=None, nv=100, repeat=1):
    """Measured points per second of a benchmark-centred sweep of ``points`` points (about; the
    grid is trail x tilt x ``nv`` speeds) on ``client`` (or the local threaded scheduler), after
    one warm-up run. Returns (points, seconds, points per second)."""
    import time
    wh = _whipple()
    base = wh.benchmark_parameters()
    side = max(1, int(math.sqrt(points / nv)))
    axes = {"c": np.linspace(0.0, 0.2, side), "lam": np.linspace(0.05, 0.6, side)}
    speeds = np.linspace(0.0, 10.0, nv)
    arr = sweep(base, axes, speeds, kind=kind)
    red = arr.sum() if kind == "is_stable" else (arr.real.max(axis=-1) < 0).sum()
    compute(red, client=client, progress=False)
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        compute(red, client=client, progress=False)
        best = min(best, time.perf_counter() - t0)
    n = side * side * nv
    return n, best, n / best
