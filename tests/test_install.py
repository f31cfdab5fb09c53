"""Installation and backends: the compiled kernels are used when built, the numpy kernels
otherwise (said once), and `pip install .` works outside the source tree."""

import os
import pathlib
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_compiled_kernels_are_in_use():
    """`make test` builds them; CI must not silently test numpy twice."""
    from bikegen import whipple
    assert whipple.backend() == "c"


def test_fallback_to_numpy_warns_once(monkeypatch):
    """Without the compiled library, the numpy kernels answer and one warning says why."""
    from bikegen import _clib
    from bikegen import whipple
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
            "from bikegen import whipple\n"
            "print(whipple.backend())\n")
    env = dict(os.environ, BIKEGEN_BACKEND="numpy")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "numpy"


def _clean_copy(dest):
    """The tracked files of the repository (a clean checkout: no build/ left-overs)."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                           check=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = ROOT / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    return dest


@pytest.mark.slow
def test_pip_install_builds_the_kernels(tmp_path):
    """`pip install` of a clean copy of this tree into a fresh location compiles the kernels
    and adds one top-level name, ``bikegen`` (the generated kernels are bikegen.generated);
    imported from outside the source tree, even beside a folder of its own called
    ``generated``, they use the C backend and reproduce the weave speed."""
    src = _clean_copy(tmp_path / "src")
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                    "--no-build-isolation", "--target", str(site), str(src)],
                   check=True, cwd=tmp_path)
    packages = sorted(p.name for p in site.iterdir()
                      if p.name not in ("bin", "__pycache__") and not p.name.endswith(".dist-info"))
    assert packages == ["bikegen"]
    # the explorer's page, script and style are installed with it (package data)
    static = site / "bikegen" / "explore" / "static"
    assert sorted(p.name for p in static.iterdir()) == sorted(
        p.name for p in (ROOT / "bikegen" / "explore" / "static").iterdir())
    work = tmp_path / "work"
    (work / "generated").mkdir(parents=True)
    (work / "generated" / "__init__.py").write_text("raise ImportError('not ours')\n")
    code = ("from bikegen import whipple; import bikegen.generated as g, sys\n"
            f"assert g.__file__.startswith({str(site)!r}), g.__file__\n"
            "p = whipple.benchmark_parameters()\n"
            "print(whipple.backend(), repr(float(whipple.boundaries(p)['weave'][0])))\n")
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", code], cwd=work, env=env,
                         capture_output=True, text=True, check=True)
    backend, weave = out.stdout.split()
    assert backend == "c"
    assert float(weave) == pytest.approx(4.29238253634111, rel=1e-12)
