"""Progress reporting for long derivation steps: each step prints its name and duration."""

import contextlib
import sys
import time

_T0 = time.perf_counter()


@contextlib.contextmanager
def step(name, stream=None):
    """Context manager printing ``[  12.3 s] name ... done (4.5 s)`` around a derivation step."""
    out = stream if stream is not None else sys.stderr
    start = time.perf_counter()
    print(f"[{start - _T0:7.1f} s] {name} ...", file=out, flush=True)
    yield
    stop = time.perf_counter()
    print(f"[{stop - _T0:7.1f} s] {name} done ({stop - start:.1f} s)", file=out, flush=True)
