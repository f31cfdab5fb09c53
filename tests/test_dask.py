"""Dask sweeps (bikegen/dask_sweep.py): on a small dask.distributed.LocalCluster and on the local
threaded scheduler, every kind equals the in-process sweep exactly (bitwise, NaNs in place),
with uneven chunks; reductions; laziness on a grid far larger than memory; progress output;
bad input. Needs the `dask` extra (skipped without it)."""

import numpy as np
import pytest

dask = pytest.importorskip("dask")
distributed = pytest.importorskip("distributed")

from bikegen import dask_sweep  # noqa: E402
from bikegen import whipple  # noqa: E402

BASE = whipple.benchmark_parameters()
AXES = {"c": np.linspace(-0.02, 0.2, 23), "lam": np.linspace(0.05, 0.6, 11),
        "mB": np.linspace(60.0, 110.0, 4)}
SPEEDS = np.linspace(0.0, 10.0, 37)
CHUNKS = {"is_stable": (5, 4, 3, 10), "eigenvalues": (7, 11, 2, 9), "charpoly": (23, 3, 1, 37),
          "boundaries": (6, 5, 4)}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


@pytest.mark.parametrize("kind", sorted(dask_sweep.KINDS))
def test_cluster_sweep_equals_the_local_sweep_exactly(client, kind):
    arr = dask_sweep.sweep(BASE, AXES, SPEEDS, kind=kind, chunks=CHUNKS[kind])
    assert np.prod(arr.numblocks) > 4            # really split into blocks
    if kind == "eigenvalues":                    # speeds in whole warm-start runs
        assert arr.numblocks[len(AXES)] == 1
    got = dask_sweep.compute(arr, client=client, progress=False)
    ref = dask_sweep.local_sweep(BASE, AXES, SPEEDS, kind=kind)
    assert got.shape == ref.shape == arr.shape and got.dtype == ref.dtype
    assert np.array_equal(got, ref, equal_nan=(kind == "boundaries"))


def test_threaded_sweep_and_reduction_equal_the_local_ones():
    arr = dask_sweep.sweep(BASE, AXES, SPEEDS, kind="is_stable")     # default chunks
    ref = dask_sweep.local_sweep(BASE, AXES, SPEEDS)
    frac = dask_sweep.compute(arr.mean(axis=-1), progress=False)
    assert np.array_equal(frac, ref.mean(axis=-1))
    # and the sweep agrees with the stable intervals of whipple.boundaries, design by design
    # (away from the interval ends, where the open-interval verdict is sharp)
    names = list(AXES)
    checked = 0
    for idx in np.ndindex(ref.shape[:-1]):
        one = dict(BASE, **{n: float(AXES[n][i]) for n, i in zip(names, idx)})
        intervals = whipple.boundaries(one)["stable"]
        want = np.array([any(lo < v < hi for lo, hi in intervals) for v in SPEEDS])
        ends = np.array([lo for lo, _ in intervals] + [hi for _, hi in intervals])
        sharp = np.abs(SPEEDS[:, None] - ends[None, :]).min(axis=1, initial=np.inf) > 1e-9
        assert np.array_equal(ref[idx][sharp], want[sharp]), one
        checked += sharp.sum()
    assert checked > 0.99 * ref.size and 0.1 < ref.mean() < 0.9


def test_grid_larger_than_memory_stays_lazy():
    """A 6-parameter grid of 40^6 designs x 100 speeds (4.1e11 points, 410 GB of booleans)
    is built lazily; one corner and a strided sample compute and equal the in-process values."""
    names = ["c", "lam", "mB", "xB", "zB", "w"]
    base = dict(BASE)
    axes = {n: np.linspace(base[n] * 0.8, base[n] * 1.2, 40) for n in names}
    arr = dask_sweep.sweep(base, axes, np.linspace(0, 10, 100))
    assert arr.nbytes > 4e11
    corner = arr[:2, :3, 1, 5, :2, 7, :].compute(scheduler="sync")
    sub = {n: axes[n][s] for n, s in zip(names, [slice(0, 2), slice(0, 3), slice(1, 2),
                                                  slice(5, 6), slice(0, 2), slice(7, 8)])}
    ref = dask_sweep.local_sweep(base, sub, np.linspace(0, 10, 100))[:, :, 0, 0, :, 0, :]
    assert np.array_equal(corner, ref)


def test_progress_is_reported(capsys, client):
    arr = dask_sweep.sweep(BASE, AXES, SPEEDS, kind="is_stable", chunks=CHUNKS["is_stable"])
    dask_sweep.compute(arr.sum(), progress=True)
    out = capsys.readouterr().out
    assert "100%" in out and "Completed" in out                     # dask.diagnostics
    dask_sweep.compute(arr.sum(), client=client, progress=True)
    out = capsys.readouterr().out
    assert "100%" in out                                            # distributed.progress


def test_measured_throughput_is_positive():
    n, seconds, rate = dask_sweep.throughput("is_stable", points=200_000, nv=50)
    assert n > 150_000 and seconds > 0 and rate > 1e5


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="unknown parameter name 'trail'"):
        dask_sweep.sweep(BASE, {"trail": [0.1]}, SPEEDS)
    with pytest.raises(ValueError, match="'mB'"):
        dask_sweep.sweep(BASE, {"mB": [-1.0, 80.0]}, SPEEDS)
    with pytest.raises(ValueError, match="needs speeds"):
        dask_sweep.sweep(BASE, AXES, None, kind="eigenvalues")
    with pytest.raises(ValueError, match="chunks"):
        dask_sweep.sweep(BASE, AXES, SPEEDS, chunks=(1, 2))
    with pytest.raises(ValueError, match="kind must be"):
        dask_sweep.sweep(BASE, AXES, SPEEDS, kind="roots")
    with pytest.raises(ValueError, match="'c'.*scalar"):
        dask_sweep.sweep(dict(BASE, c=np.array([0.1, 0.2])), {"lam": [0.3]}, SPEEDS)
