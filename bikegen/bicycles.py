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


def title(name_or_file):
    """A bicycle's name for titles: 'benchmark', 'browser', or a file's stem without
    'Benchmark' (``.../MyBikeBenchmark.txt`` -> 'MyBike')."""
    text = str(name_or_file)
    if text.lower() in names():
        return text.lower()
    stem = pathlib.Path(text).stem
    return stem[: -len("Benchmark")] if stem.endswith("Benchmark") and stem != "Benchmark" else stem


def _looks_like_a_path(text):
    return any(sep in text for sep in ("/", "\\")) or pathlib.Path(text).suffix != ""


def load(name_or_file, check=False, uncertainties=False):
    """Benchmark parameters of a bicycle given by name or by the path of a parameter file
    (FileNotFoundError for a path that does not exist, ValueError for an unknown name); with
    ``check``, validated (an invalid value names the file and line); with ``uncertainties``,
    (values, uncertainties) as ``whipple.load_parameters`` gives them (the benchmark's are
    exact: 0)."""
    from bikegen import whipple
    text = str(name_or_file)
    if text.lower() == "benchmark":
        values = whipple.benchmark_parameters()
        return (values, {n: 0.0 for n in values}) if uncertainties else values
    candidate = pathlib.Path(text)
    if candidate.is_file():
        return whipple.load_parameters(candidate, uncertainties=uncertainties, check=check)
    if candidate.is_dir():
        raise IsADirectoryError(21, "is a directory", text)
    if _looks_like_a_path(text):
        raise FileNotFoundError(2, "no such file", text)
    return whipple.load_parameters(path(text), uncertainties=uncertainties, check=check)
