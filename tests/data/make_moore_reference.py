#!/usr/bin/env python
"""Generate ``moore_reference.json``: Moore (2012) parameters of the bicycles in
``bikegen/data/bicycles/`` computed by DynamicistToolKit's
``dtk.bicycle.benchmark_to_moore`` (the conversion BicycleParameters uses for its
``Moore2012`` parameter set, ``Meijaard2007ParameterSet.to_parameterization``), an
independent implementation (not bikegen).

For each ``<Name>Benchmark.txt`` file (nominal values, uncertainties dropped,
parsed by BicycleParameters' own reader) the JSON records the 26 benchmark
parameters and the Moore parameters rf, rr, d1, d2, d3, l1, l2, l3, l4 (l3, l4
with respect to the front wheel centre, ``oldMassCenter=False``), mc, md, me, mf,
ic11, ic22, ic33, ic31, id11, id22, ie11, ie22, ie33, ie31, if11, if22, g.

Run from the repository root in an environment with bicycleparameters 1.5.2
(which installs dynamicisttoolkit 0.7.0)::

    python tests/data/make_moore_reference.py

This script imports nothing from bikegen. The JSON is written next to it.
"""
import json
import math
import warnings
from pathlib import Path

import bicycleparameters
import dtk
from bicycleparameters import io as bpio
from dtk.bicycle import benchmark_to_moore

HERE = Path(__file__).resolve().parent
DATA_DIR = HERE.parent.parent / 'bikegen' / 'data' / 'bicycles'
OUT_FILE = HERE / 'moore_reference.json'

BENCHMARK_NAMES = ['w', 'c', 'lam', 'g', 'rR', 'mR', 'IRxx', 'IRyy',
                   'xB', 'zB', 'mB', 'IBxx', 'IByy', 'IBzz', 'IBxz',
                   'xH', 'zH', 'mH', 'IHxx', 'IHyy', 'IHzz', 'IHxz',
                   'rF', 'mF', 'IFxx', 'IFyy']
MOORE_NAMES = ['rf', 'rr', 'd1', 'd2', 'd3', 'l1', 'l2', 'l3', 'l4',
               'mc', 'md', 'me', 'mf', 'ic11', 'ic22', 'ic33', 'ic31',
               'id11', 'id22', 'ie11', 'ie22', 'ie33', 'ie31', 'if11', 'if22',
               'g']


def f17(x):
    x = float(x)
    return float('{:.17g}'.format(x)) if math.isfinite(x) else None


def main():
    out = {'generator': 'tests/data/make_moore_reference.py',
           'bicycleparameters': bicycleparameters.__version__,
           'dynamicisttoolkit': dtk.__version__,
           'function': 'dtk.bicycle.benchmark_to_moore(par, oldMassCenter=False)',
           'bicycles': {}}
    for path in sorted(DATA_DIR.glob('*Benchmark.txt')):
        name = path.name[:-len('Benchmark.txt')]
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', UserWarning)
            par = bpio.remove_uncertainties(bpio.load_parameter_text_file(path))
        if any(k not in par for k in BENCHMARK_NAMES):
            continue
        par = {k: float(par[k]) for k in BENCHMARK_NAMES}
        moore = benchmark_to_moore(dict(par), oldMassCenter=False)
        out['bicycles'][name] = {
            'parameters': {k: f17(par[k]) for k in BENCHMARK_NAMES},
            'moore': {k: f17(moore[k]) for k in MOORE_NAMES},
        }
    OUT_FILE.write_text(json.dumps(out, indent=1, sort_keys=True) + '\n')
    print('wrote', OUT_FILE, len(out['bicycles']), 'bicycles')


if __name__ == '__main__':
    main()
