#!/usr/bin/env python
"""Generate ``bicycleparameters_reference.json``: an independent reference
computed by the BicycleParameters package itself (not by bikegen).

For every ``<Name>Benchmark.txt`` file in ``bikegen/data/bicycles/`` (copied
unchanged from BicycleParameters, see ``bikegen/data/bicycles/SOURCE.md``) this
script records, using the nominal parameter values (uncertainties dropped):

- the parameter values used,
- the canonical matrices M, C1, K0, K2 of the linear Carvallo-Whipple model
  ``M q'' + v C1 q' + (g K0 + v**2 K2) q = f`` with ``q = [roll, steer]``
  from ``bicycleparameters.bicycle.benchmark_par_to_canonical``,
- the eigenvalues at v = 0, 0.5, ..., 10 m/s from
  ``bicycleparameters.main.Bicycle.eig`` (BicycleParameters' own eigenvalue
  computation), cross-checked against
  ``bicycleparameters.models.Meijaard2007Model.calc_eigen``.

``BenchmarkBenchmark.txt`` is the Meijaard et al. (2007) benchmark parameter
set (Table 1 of the paper, which includes a rigid rider in body B).

Run it from the repository root, in an environment where BicycleParameters is
installed (it was generated with bicycleparameters 1.5.2)::

    python tests/data/make_bicycleparameters_reference.py

This script imports nothing from bikegen. The JSON is written next to it.
"""
import contextlib
import datetime
import hashlib
import io as _stdio
import json
import math
import os
import platform
import shutil
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import scipy
import uncertainties

import bicycleparameters
from bicycleparameters import io as bpio
from bicycleparameters.bicycle import benchmark_par_to_canonical, sort_eigenmodes
from bicycleparameters.main import Bicycle
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent
DATA_DIR = REPO_ROOT / 'bikegen' / 'data' / 'bicycles'
OUT_FILE = HERE / 'bicycleparameters_reference.json'
COMMAND = 'python tests/data/make_bicycleparameters_reference.py'

# The 26 parameters of Meijaard et al. (2007) (including g), in the order the
# paper's Table 1 lists them.
BENCHMARK_NAMES = ['w', 'c', 'lam', 'g',
                   'rR', 'mR', 'IRxx', 'IRyy',
                   'xB', 'zB', 'mB', 'IBxx', 'IByy', 'IBzz', 'IBxz',
                   'xH', 'zH', 'mH', 'IHxx', 'IHyy', 'IHzz', 'IHxz',
                   'rF', 'mF', 'IFxx', 'IFyy']

# Only the Meijaard 2007 benchmark set lumps a rider into body B; the other
# BicycleParameters files describe the bicycle alone (the BicycleParameters
# web app labels them "(no rider)").
INCLUDES_RIDER = {'Benchmark': True}

# v = 0, 0.5, ..., 10 m/s, exact binary values.
SPEEDS = np.arange(21) * 0.5


def f17(x):
    """A float rounded to 17 significant digits (i.e. the exact binary64
    value), or None for NaN/inf (JSON has no NaN)."""
    x = float(x)
    if not math.isfinite(x):
        return None
    return float('{:.17g}'.format(x))


def matrix(a):
    return [[f17(v) for v in row] for row in np.asarray(a, dtype=float)]


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def load_nominal(path):
    """Parameter dictionary (nominal values, floats) via BicycleParameters'
    own parser."""
    with warnings.catch_warnings():
        # "+/-0.0" gives UFloats with std_dev == 0, which uncertainties warns
        # about; irrelevant here because the uncertainties are dropped.
        warnings.simplefilter('ignore', UserWarning)
        par = bpio.remove_uncertainties(bpio.load_parameter_text_file(path))
    # Values are kept as BicycleParameters returns them: Python float for
    # "value+/-unc" lines, numpy.float64 for plain "value" lines (its parser
    # averages with numpy.mean). This matters for 0/0 (NaN vs. exception).
    return par


def bicycle_eig(name, path, speeds, overrides=None):
    """Eigenvalues from ``bicycleparameters.Bicycle.eig``. ``Bicycle`` needs
    BicycleParameters' ``<data>/bicycles/<Name>/Parameters/`` layout, so the
    file is placed in that layout in a temporary directory."""
    with tempfile.TemporaryDirectory() as tmp:
        pdir = Path(tmp) / 'bicycles' / name / 'Parameters'
        pdir.mkdir(parents=True)
        shutil.copyfile(path, pdir / path.name)
        with contextlib.redirect_stdout(_stdio.StringIO()), \
                warnings.catch_warnings():
            warnings.simplefilter('ignore', UserWarning)
            bike = Bicycle(name, pathToData=tmp)
        bike.parameters['Benchmark'].update(overrides or {})
        bike_par = bpio.remove_uncertainties(bike.parameters['Benchmark'])
        evals, evecs = bike.eig(speeds)
    return bike_par, evals, evecs


def model_eig(par, includes_rider, speeds):
    """Cross-check: eigenvalues from ``Meijaard2007Model.calc_eigen``."""
    p = dict(par)
    p['v'] = 0.0
    pset = Meijaard2007ParameterSet(p, includes_rider)
    model = Meijaard2007Model(pset)
    evals, _ = model.calc_eigen(v=np.asarray(speeds))
    return evals


def same_multiset(a, b, rtol=1e-12, atol=1e-12):
    """True if every row of a and b hold the same eigenvalues (any order)."""
    for ra, rb in zip(a, b):
        ra = sorted(ra, key=lambda z: (round(z.real, 9), round(z.imag, 9)))
        rb = sorted(rb, key=lambda z: (round(z.real, 9), round(z.imag, 9)))
        if not np.allclose(ra, rb, rtol=rtol, atol=atol):
            return False
    return True


def compute(name, path, par, notes=None, overrides=None):
    entry = {'file': path.name,
             'file_sha256': sha256(path),
             'includes_rider': INCLUDES_RIDER.get(name, False)}
    if notes:
        entry['notes'] = notes
    missing = [k for k in BENCHMARK_NAMES if k not in par]
    extra = [k for k in par if k not in BENCHMARK_NAMES]
    entry['parameters'] = {k: f17(par[k]) for k in BENCHMARK_NAMES if k in par}
    if missing:
        entry['missing_parameters'] = missing
    if extra:
        # Present in the file but not used by the Carvallo-Whipple model
        # (benchmark_par_to_canonical overwrites IRzz/IFzz with IRxx/IFxx).
        entry['extra_parameters_not_used'] = {k: f17(par[k]) for k in extra}

    caught = []
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter('always')
        # benchmark_par_to_canonical adds IRzz/IFzz to its argument: copy.
        try:
            M, C1, K0, K2 = benchmark_par_to_canonical(dict(par))
        except ZeroDivisionError as exc:  # plain Python floats, e.g. rR = 0
            entry['error'] = ('benchmark_par_to_canonical raised '
                              'ZeroDivisionError: {}'.format(exc))
            return entry
        caught.extend(str(x.message) for x in w)
    entry['M'] = matrix(M)
    entry['C1'] = matrix(C1)
    entry['K0'] = matrix(K0)
    entry['K2'] = matrix(K2)
    entry['speeds'] = [f17(v) for v in SPEEDS]

    finite = all(np.all(np.isfinite(np.asarray(X, dtype=float)))
                 for X in (M, C1, K0, K2))
    if not finite:
        entry['eigenvalues_real'] = None
        entry['eigenvalues_imag'] = None
        entry['error'] = ('BicycleParameters gives NaN in the canonical '
                          'matrices (0/0 in IRyy/rR and/or IFyy/rF), so no '
                          'eigenvalues can be computed (numpy.linalg.eig '
                          'rejects NaN).')
        if caught:
            entry['warnings'] = sorted(set(caught))
        return entry

    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter('always')
        bike_par, evals, evecs = bicycle_eig(name, path, SPEEDS, overrides)
        caught.extend(str(x.message) for x in w
                      if not issubclass(x.category, UserWarning))
    # Bicycle read the same file: its parameters must match ours.
    assert {k: float(v) for k, v in bike_par.items()
            if k in BENCHMARK_NAMES} == \
        {k: float(par[k]) for k in BENCHMARK_NAMES}, name
    model_evals = model_eig(par, entry['includes_rider'], SPEEDS)
    if not same_multiset(evals, model_evals):
        raise RuntimeError('Bicycle.eig and Meijaard2007Model.calc_eigen '
                           'disagree for ' + name)
    tracked, _ = sort_eigenmodes(evals, evecs)

    # Order within a row as returned by numpy.linalg.eig (arbitrary):
    # compare as unordered sets.
    entry['eigenvalues_real'] = [[f17(z.real) for z in row] for row in evals]
    entry['eigenvalues_imag'] = [[f17(z.imag) for z in row] for row in evals]
    # Same values, columns re-ordered by sort_eigenmodes (nearest-neighbour
    # tracking from one speed to the next, starting from the v=0 order).
    entry['eigenvalues_tracked_real'] = [[f17(z.real) for z in row]
                                         for row in tracked]
    entry['eigenvalues_tracked_imag'] = [[f17(z.imag) for z in row]
                                         for row in tracked]
    if caught:
        entry['warnings'] = sorted(set(caught))
    return entry


def main():
    files = sorted(DATA_DIR.glob('*Benchmark.txt'))
    if not files:
        sys.exit('no *Benchmark.txt files in {}'.format(DATA_DIR))

    bicycles = {}
    for path in files:
        name = path.name[:-len('Benchmark.txt')]
        par = load_nominal(path)
        bicycles[name] = compute(name, path, par)

        # A wheel-less bicycle (e.g. Tms, the two-mass-skate) has
        # rR = IRyy = mR = 0 and rF = IFyy = mF = 0: 0/0 in
        # benchmark_par_to_canonical. With mR = mF = 0 the radii enter the
        # model only through IRyy/rR and IFyy/rF, so any non-zero radius gives
        # the same (zero-gyroscopic) model; also record that result.
        zero_wheels = all(par.get(k) == 0.0 for k in
                          ('rR', 'IRyy', 'mR', 'rF', 'IFyy', 'mF'))
        if zero_wheels:
            overrides = {'rR': 1.0, 'rF': 1.0}
            bicycles[name + '_rR_rF_substituted'] = compute(
                name, path, dict(par, **overrides), overrides=overrides,
                notes=('rR_rF_substituted: {0}Benchmark.txt with rR and rF '
                       'set to 1.0 m (file has 0.0). Exactly equivalent to '
                       'the limit IRyy/rR = IFyy/rF = 0 because mR = mF = 0; '
                       'not a BicycleParameters data set.'.format(name)))

    # Consistency check of the benchmark file against BicycleParameters' own
    # copy of the Meijaard 2007 values (shipped with its tests).
    yml = (Path(bicycleparameters.__file__).parent / 'tests' /
           'parameter_sets' / 'benchmark-benchmark.yml')
    bench_check = None
    if 'Benchmark' in bicycles and yml.exists():
        pset = Meijaard2007ParameterSet._from_yaml(str(yml))
        bench_check = all(
            float(pset.parameters[k]) == bicycles['Benchmark']['parameters'][k]
            for k in BENCHMARK_NAMES)

    out = {
        'description': (
            'Reference computed by BicycleParameters itself (not bikegen) '
            'from the nominal values in bikegen/data/bicycles/'
            '<Name>Benchmark.txt. Canonical matrices from '
            'bicycleparameters.bicycle.benchmark_par_to_canonical for '
            'M q\'\' + v C1 q\' + (g K0 + v^2 K2) q = [T_phi, T_delta], '
            'q = [phi (roll), delta (steer)]; eigenvalues of the state '
            'matrix for x = [phi, delta, phidot, deltadot] from '
            'bicycleparameters.main.Bicycle.eig (cross-checked against '
            'bicycleparameters.models.Meijaard2007Model.calc_eigen). '
            'Eigenvalue rows correspond to "speeds"; the order within a row '
            'is numpy.linalg.eig\'s (compare as sets); the *_tracked_* '
            'fields re-order the columns with '
            'bicycleparameters.bicycle.sort_eigenmodes. Floats are exact '
            'binary64 values (<= 17 significant digits); null means NaN.'),
        'metadata': {
            'bicycleparameters_version': bicycleparameters.__version__,
            'numpy_version': np.__version__,
            'scipy_version': scipy.__version__,
            'uncertainties_version': uncertainties.__version__,
            'python_version': platform.python_version(),
            'date': datetime.datetime.now(datetime.timezone.utc).isoformat(
                timespec='seconds'),
            'command': COMMAND,
            'command_cwd': 'repository root',
            'data_dir': 'bikegen/data/bicycles',
            'benchmark_file_matches_bicycleparameters_tests_yml': bench_check,
            'functions_used': [
                'bicycleparameters.io.load_parameter_text_file',
                'bicycleparameters.io.remove_uncertainties',
                'bicycleparameters.bicycle.benchmark_par_to_canonical',
                'bicycleparameters.main.Bicycle (constructor, .eig)',
                'bicycleparameters.models.Meijaard2007Model.calc_eigen',
                'bicycleparameters.bicycle.sort_eigenmodes',
            ],
        },
        'bicycles': bicycles,
    }
    text = json.dumps(out, indent=1, allow_nan=False)
    OUT_FILE.write_text(text + '\n')
    print('wrote {} ({} bytes, {} entries)'.format(
        os.path.relpath(OUT_FILE, REPO_ROOT), len(text) + 1, len(bicycles)))


if __name__ == '__main__':
    main()
