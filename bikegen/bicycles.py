"""Bicycles by name: the benchmark (embedded) and the measured bicycles BicycleParameters
publishes (shipped in bikegen/data/bicycles, BSD-2-Clause, see SOURCE.md there), or a file."""

import pathlib

DATA = pathlib.Path(__file__).resolve().parent / "data" / "bicycles"


def names():
    """Lower-case names of the shipped bicycles ('benchmark' first)."""
    found = sorted(p.name[: -len("Benchmark.txt")].lower() for p in DATA.glob("*Benchmark.txt"))
    return ["benchmark"] + [n for n in found if n != "benchmark"]


def path(name):
    """The parameter file of a shipped bicycle."""
    for p in DATA.glob("*Benchmark.txt"):
        if p.name[: -len("Benchmark.txt")].lower() == name.lower():
            return p
    raise ValueError(f"unknown bicycle {name!r}; known: {', '.join(names())} (or give a file)")


def load(name_or_file):
    """Benchmark parameters of a bicycle given by name or by the path of a parameter file."""
    from bikegen import whipple
    if str(name_or_file).lower() == "benchmark":
        return whipple.benchmark_parameters()
    candidate = pathlib.Path(name_or_file)
    if candidate.is_file():
        return whipple.load_parameters(candidate)
    return whipple.load_parameters(path(str(name_or_file)))
