"""Shared fixtures: the reference data, and the symbolic derivation (computed once per run)."""

import json
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = pathlib.Path(__file__).resolve().parent / "data"
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session")
def benchmark_reference():
    """Meijaard et al. (2007): parameters, matrices, speeds, Table 2 (tests/data copy)."""
    return json.loads((DATA / "meijaard2007_benchmark.json").read_text())


@pytest.fixture(scope="session")
def bicycleparameters_reference():
    """Canonical matrices and eigenvalues computed by BicycleParameters 1.5.2 (an independent
    implementation) for its measured bicycles; see tests/data/make_bicycleparameters_reference.py."""
    return json.loads((DATA / "bicycleparameters_reference.json").read_text())


@pytest.fixture(scope="session")
def linearized():
    """derive.linearize.linearize() -- the Kane's-method derivation and its linearization."""
    pytest.importorskip("sympy")
    from derive import linearize
    return linearize.cached()
