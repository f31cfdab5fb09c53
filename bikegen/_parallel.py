"""Chunked, multi-threaded execution of batch kernels.

The C kernels run without the GIL (ctypes releases it), so a large batch is split into chunks
run on a shared thread pool. ``BIKEGEN_NUM_THREADS`` sets the number of threads (default: the
number of CPUs); batches below ``MIN_CHUNK`` points per thread run on the calling thread.
Chunks also bound the temporaries of the general (non-grid) path.
"""

import concurrent.futures
import os
import threading

MIN_CHUNK = 1 << 15
_CPUS = os.cpu_count() or 1          # read once: os.cpu_count() costs microseconds per call
_POOL = None
_POOL_SIZE = 0
_LOCK = threading.Lock()


def num_threads():
    """Threads used for large batches: ``BIKEGEN_NUM_THREADS`` or the CPU count."""
    text = os.environ.get("BIKEGEN_NUM_THREADS", "").strip()
    if text:
        try:
            n = int(text)
        except ValueError:
            raise ValueError(f"BIKEGEN_NUM_THREADS must be a positive integer, got {text!r}") from None
        if n < 1:
            raise ValueError(f"BIKEGEN_NUM_THREADS must be a positive integer, got {text!r}")
        return n
    return _CPUS


def _pool(n):
    global _POOL, _POOL_SIZE
    with _LOCK:
        if _POOL is None or _POOL_SIZE != n:
            if _POOL is not None:
                _POOL.shutdown(wait=False)
            _POOL = concurrent.futures.ThreadPoolExecutor(max_workers=n,
                                                          thread_name_prefix="bikegen")
            _POOL_SIZE = n
        return _POOL


def run(total, fn, max_chunk=1 << 20, per_thread=4, min_chunk=MIN_CHUNK):
    """Call ``fn(start, stop)`` over [0, total) in chunks, on several threads when large.

    ``per_thread`` chunks per thread balance uneven work; cheap kernels (a few ns per point)
    use one, so that dispatch costs stay small against the work."""
    if total <= 0:
        return
    n = num_threads()
    if n == 1 or total < 2 * min_chunk:
        for start in range(0, total, max_chunk):
            fn(start, min(start + max_chunk, total))
        return
    chunk = min(max_chunk, max(min_chunk, -(-total // (per_thread * n))))
    starts = iter(range(0, total, chunk))
    lock = threading.Lock()

    def drain():
        while True:
            with lock:
                start = next(starts, None)
            if start is None:
                return
            fn(start, min(start + chunk, total))

    # n - 1 pool threads and the calling thread take chunks from one queue: the caller starts
    # at once instead of waiting for a woken thread
    futures = [_pool(n - 1).submit(drain) for _ in range(n - 1)]
    error = None
    try:
        drain()
    except BaseException as exc:  # finish the others before raising
        error = exc
    for f in futures:
        try:
            f.result()
        except BaseException as exc:
            error = error or exc
    if error is not None:
        raise error
