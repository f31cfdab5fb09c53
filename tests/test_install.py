"""Installation and backends: the compiled kernels are used when built, the numpy kernels
otherwise (said once), and `pip install .` works outside the source tree."""

import os
import pathlib
import subprocess
import sys
import warnings

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_compiled_kernels_are_in_use():
    """`make test` builds them; CI must not silently test numpy twice."""
    from generated import whipple
    assert whipple.backend() == "c"


def test_fallback_to_numpy_warns_once(monkeypatch):
    """Without the compiled library, the numpy kernels answer and one warning says why."""
    from bikegen import _clib
    from generated import whipple
    monkeypatch.setattr(_clib, "_LIB", None)
    monkeypatch.setattr(_clib, "_TRIED", False)
    monkeypatch.setattr(_clib, "library_path", lambda: None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert whipple.backend() == "numpy"
        e1 = whipple.eigenvalues(whipple.benchmark_parameters(), 5.0)
        e2 = whipple.eigenvalues(whipple.benchmark_parameters(), 6.0)
    msgs = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert len(msgs) == 1 and "using the numpy kernels" in msgs[0]
    assert np.isfinite(e1).all() and np.isfinite(e2).all()
    with pytest.raises(RuntimeError, match="C backend is not available"):
        whipple.eigenvalues(whipple.benchmark_parameters(), 5.0, backend="c")


def test_environment_variable_selects_numpy():
    """BIKEGEN_BACKEND=numpy is a choice, not a failure: numpy kernels, no warning."""
    code = ("import warnings; warnings.simplefilter('error')\n"
            "from generated import whipple\n"
            "print(whipple.backend())\n")
    env = dict(os.environ, BIKEGEN_BACKEND="numpy")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "numpy"


@pytest.mark.slow
def test_pip_install_builds_the_kernels(tmp_path):
    """`pip install` of this tree into a fresh location compiles the kernels; imported from
    outside the source tree they use the C backend and reproduce the weave speed."""
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                    "--no-build-isolation", "--target", str(site), str(ROOT)],
                   check=True, cwd=tmp_path)
    code = ("from generated import whipple; import generated, sys\n"
            f"assert generated.__file__.startswith({str(site)!r}), generated.__file__\n"
            "p = whipple.benchmark_parameters()\n"
            "print(whipple.backend(), repr(float(whipple.boundaries(p)['weave'][0])))\n")
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                         capture_output=True, text=True, check=True)
    backend, weave = out.stdout.split()
    assert backend == "c"
    assert float(weave) == pytest.approx(4.29238253634111, rel=1e-12)
