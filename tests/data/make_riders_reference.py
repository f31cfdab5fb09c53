#!/usr/bin/env python
"""Generate ``bicycleparameters_riders_reference.json``: BicycleParameters' own
combination of each shipped rider with the bicycle it was measured on, and the
stability of the combined bicycle, computed by BicycleParameters (not bikegen).

For every ``<Rider><Bicycle>Benchmark.txt`` in ``bikegen/data/riders/`` (copied
unchanged from BicycleParameters, see ``bikegen/data/riders/SOURCE.md``) whose
``<Bicycle>Benchmark.txt`` is in ``bikegen/data/bicycles/``, this script lays
the two files out in BicycleParameters' data layout in a temporary directory
and records, with nominal values (uncertainties dropped) unless said:

- the rider's and the bicycle's parameters as ``bicycleparameters.io`` reads them,
- the combined benchmark parameters from ``Bicycle(<Bicycle>, pathToData=...)``
  followed by ``.add_rider(<Rider>)`` (cross-checked equal to
  ``bicycleparameters.inertia.combine_bike_rider`` called directly),
- the standard deviations of the two files' parameters and of the combined ones as
  BicycleParameters carries them through ``add_rider`` (the ``uncertainties``
  package),
- the eigenvalues of the combined bicycle at v = 0, 0.5, ..., 10 m/s from
  ``Bicycle.eig``,
- the stable speed intervals of the combined bicycle in 0..V_MAX m/s: the sign
  changes of the largest real part of ``Bicycle.eig`` on a grid of GRID_STEP,
  each bisected with ``Bicycle.eig`` to BISECT_TOL m/s, and for each end the
  kind of eigenvalue that crosses the imaginary axis there (a complex pair:
  "oscillatory", the weave; a real one: "real", the capsize).

Run it from the repository root, in an environment with BicycleParameters
(generated with bicycleparameters 1.5.2)::

    python tests/data/make_riders_reference.py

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
import tempfile
import warnings
from pathlib import Path

import numpy as np

import bicycleparameters
from bicycleparameters import io as bpio
from bicycleparameters.inertia import combine_bike_rider
from bicycleparameters.main import Bicycle

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent
BICYCLES = REPO_ROOT / 'bikegen' / 'data' / 'bicycles'
RIDERS = REPO_ROOT / 'bikegen' / 'data' / 'riders'
OUT_FILE = HERE / 'bicycleparameters_riders_reference.json'
COMMAND = 'python tests/data/make_riders_reference.py'

BODY_B = ['mB', 'xB', 'yB', 'zB', 'IBxx', 'IByy', 'IBzz', 'IBxz']
SPEEDS = np.arange(21) * 0.5          # exact binary values
V_MAX = 20.0
GRID_STEP = 0.01
BISECT_TOL = 1e-12
COMPLEX_TOL = 1e-6                     # |Im| above this at a crossing: a complex pair


def f17(x):
    x = float(x)
    return float('{:.17g}'.format(x)) if math.isfinite(x) else None


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def std_devs(par):
    """The standard deviations BicycleParameters carries (the ``uncertainties`` package's
    first-order propagation, correlations included); 0 for plain numbers."""
    return {k: float(getattr(v, 'std_dev', 0.0)) for k, v in par.items()}


def nominal(par):
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)   # "+/-0.0" std_dev warnings
        return {k: float(v) for k, v in bpio.remove_uncertainties(par).items()}


def combined_bicycle(tmp, bike, rider):
    """Bicycle(bike).add_rider(rider) in the layout under ``tmp``."""
    with contextlib.redirect_stdout(_stdio.StringIO()), warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)
        bicycle = Bicycle(bike, pathToData=str(tmp))
        bicycle.add_rider(rider)
    return bicycle


def max_real(bicycle, v):
    evals, _ = bicycle.eig(np.atleast_1d(v))
    return evals.real.max(axis=1)


def stable_intervals(bicycle):
    grid = np.arange(0.0, V_MAX + GRID_STEP / 2, GRID_STEP)
    top = max_real(bicycle, grid)
    ends = []
    for k in np.nonzero(np.sign(top[:-1]) != np.sign(top[1:]))[0]:
        lo, hi = grid[k], grid[k + 1]
        flo = top[k]
        while hi - lo > BISECT_TOL:
            mid = 0.5 * (lo + hi)
            fmid = max_real(bicycle, mid)[0]
            if np.sign(fmid) == np.sign(flo):
                lo, flo = mid, fmid
            else:
                hi = mid
        v = 0.5 * (lo + hi)
        evals, _ = bicycle.eig(np.array([v]))
        crossing = evals[0][np.argmax(evals[0].real)]
        ends.append({'speed': f17(v),
                     'becomes': 'stable' if top[k] > 0 else 'unstable',
                     'kind': 'oscillatory' if abs(crossing.imag) > COMPLEX_TOL
                     else 'real',
                     'frequency': f17(abs(crossing.imag))})
    intervals, start = [], None
    for end in ends:
        if end['becomes'] == 'stable':
            start = end
        elif start is not None:
            intervals.append([start, end])
            start = None
    if start is not None:
        intervals.append([start, None])   # stable up to V_MAX
    return intervals


def main():
    bikes = {p.name[:-len('Benchmark.txt')]: p
             for p in BICYCLES.glob('*Benchmark.txt')}
    entries = {}
    for rpath in sorted(RIDERS.glob('*Benchmark.txt')):
        stem = rpath.name[:-len('Benchmark.txt')]
        match = [b for b in bikes if stem.endswith(b) and len(b) < len(stem)]
        if not match:
            continue
        bike = max(match, key=len)
        rider = stem[:-len(bike)]
        bpath = bikes[bike]
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            bdir = tmp / 'bicycles' / bike / 'Parameters'
            rdir = tmp / 'riders' / rider / 'Parameters'
            bdir.mkdir(parents=True)
            rdir.mkdir(parents=True)
            shutil.copyfile(bpath, bdir / bpath.name)
            shutil.copyfile(rpath, rdir / rpath.name)
            bicycle = combined_bicycle(tmp, bike, rider)
            bike_par = nominal(bpio.load_parameter_text_file(str(bpath)))
            rider_par = nominal(bpio.load_parameter_text_file(str(rpath)))
            combined = nominal(bicycle.parameters['Benchmark'])
            combined_std = std_devs(bicycle.parameters['Benchmark'])
            bike_std = std_devs(bpio.load_parameter_text_file(str(bpath)))
            rider_std = std_devs(bpio.load_parameter_text_file(str(rpath)))
            direct = combine_bike_rider(dict(bike_par), dict(rider_par))
            if any(float(direct[k]) != combined[k] for k in combined):
                raise RuntimeError('add_rider and combine_bike_rider disagree: '
                                   + stem)
            evals, _ = bicycle.eig(SPEEDS)
            entries[stem] = {
                'rider': rider, 'bicycle': bike,
                'rider_file': rpath.name, 'rider_file_sha256': sha256(rpath),
                'bicycle_file': bpath.name,
                'bicycle_file_sha256': sha256(bpath),
                'rider_parameters': {k: f17(v) for k, v in rider_par.items()},
                'bicycle_parameters': {k: f17(v) for k, v in bike_par.items()},
                'combined_parameters': {k: f17(v)
                                        for k, v in combined.items()},
                'rider_std_devs': {k: f17(v) for k, v in rider_std.items()},
                'bicycle_std_devs': {k: f17(v) for k, v in bike_std.items()},
                'combined_std_devs': {k: f17(v)
                                      for k, v in combined_std.items()},
                'speeds': [f17(v) for v in SPEEDS],
                'eigenvalues_real': [[f17(z.real) for z in row]
                                     for row in evals],
                'eigenvalues_imag': [[f17(z.imag) for z in row]
                                     for row in evals],
                'stable_intervals': stable_intervals(bicycle),
            }
    out = {
        'description': (
            'Reference computed by BicycleParameters itself (not bikegen): '
            'each rider file of bikegen/data/riders combined with the bicycle '
            'it was measured on by Bicycle.add_rider, nominal values. '
            '"combined_parameters" are the benchmark parameters after '
            'add_rider; "*_std_devs" the standard deviations of the files\' '
            'value+/-u and of the combined parameters as BicycleParameters '
            'propagates them (the uncertainties package, first order, '
            'correlations included); eigenvalues of the combined bicycle at "speeds" from '
            'Bicycle.eig (order within a row is numpy.linalg.eig\'s; compare '
            'as sets); "stable_intervals": [start, end] of each speed '
            'interval in 0..v_max where every eigenvalue of Bicycle.eig has '
            'a negative real part, each end found by bisection of the '
            'largest real part, with the kind of the eigenvalue crossing '
            'there (oscillatory: a complex pair, the weave; real: the '
            'capsize); null end: stable up to v_max.'),
        'metadata': {
            'bicycleparameters_version': bicycleparameters.__version__,
            'numpy_version': np.__version__,
            'python_version': platform.python_version(),
            'date': datetime.datetime.now(datetime.timezone.utc).isoformat(
                timespec='seconds'),
            'command': COMMAND,
            'command_cwd': 'repository root',
            'v_max': V_MAX, 'grid_step': GRID_STEP,
            'bisection_tolerance': BISECT_TOL,
            'complex_tolerance': COMPLEX_TOL,
            'functions_used': [
                'bicycleparameters.io.load_parameter_text_file',
                'bicycleparameters.io.remove_uncertainties',
                'bicycleparameters.main.Bicycle (constructor, .add_rider, '
                '.eig)',
                'bicycleparameters.inertia.combine_bike_rider',
            ],
        },
        'riders': entries,
    }
    text = json.dumps(out, indent=1, allow_nan=False)
    OUT_FILE.write_text(text + '\n')
    print('wrote {} ({} bytes, {} entries)'.format(
        os.path.relpath(OUT_FILE, REPO_ROOT), len(text) + 1, len(entries)))


if __name__ == '__main__':
    main()
