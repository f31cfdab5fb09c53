"""The one-way flow derive -> generated -> bikegen: generated modules import nothing of ours
(numpy only), every per-model fact the runtime uses comes from the generated spec, and the C
headers agree with it."""

import ast
import json
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"


def _imports(path):
    tree = ast.parse(path.read_text(), str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            out.add("." if node.level else node.module.split(".")[0])
    return out


@pytest.mark.parametrize("path", sorted(GENERATED.glob("*.py")), ids=lambda p: p.name)
def test_generated_modules_import_only_numpy(path):
    assert _imports(path) <= {"numpy"}, path


def test_generated_kernels_load_without_bikegen():
    """Each generated kernel module loads by file path in a process where importing bikegen
    fails, and its kernels run."""
    code = """
import importlib.util, sys, json, pathlib
sys.modules["bikegen"] = None          # any import of bikegen now raises ImportError
base = pathlib.Path(sys.argv[1])
for path in sorted(base.glob("*.py")):
    spec = importlib.util.spec_from_file_location("k_" + path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
nominal = json.loads((base / "whipple.spec.json").read_text())["nominal"]["benchmark"]
spec = importlib.util.spec_from_file_location("w", base / "whipple.py")
w = importlib.util.module_from_spec(spec); spec.loader.exec_module(w)
(coef,) = w.coefficients(list(nominal.values()))
print(len(coef))
"""
    out = subprocess.run([sys.executable, "-c", code, str(GENERATED)], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "11"


def test_every_model_in_the_registry_has_a_spec_and_its_kernels():
    from derive import models
    registry = json.loads((GENERATED / "models.json").read_text())["models"]
    assert set(registry) == set(models.MODELS)
    for name, entry in registry.items():
        spec = json.loads((GENERATED / f"{name}.spec.json").read_text())
        assert spec["name"] == name and list(spec["analyses"]) == list(entry["analyses"])
        for analysis, module in entry["analyses"].items():
            assert (GENERATED / f"{module}.py").is_file()
            assert spec["analyses"][analysis]["module"] == module


def _c_analyses():
    registry = json.loads((GENERATED / "models.json").read_text())["models"]
    for name, entry in registry.items():
        spec = json.loads((GENERATED / f"{name}.spec.json").read_text())
        for analysis, module in entry["analyses"].items():
            if spec["analyses"][analysis]["entry_points"]:
                yield name, analysis, f"bikegen_{module}.h"


def _header_text(header):
    """The header and the project headers it includes."""
    text = (GENERATED / "c" / header).read_text()
    for inc in re.findall(r'#include "([^"]+)"', text):
        if (GENERATED / "c" / inc).is_file():
            text += _header_text(inc)
    return text


@pytest.mark.parametrize("model, analysis, header", list(_c_analyses()))
def test_c_headers_declare_the_spec_entry_points_and_error_codes(model, analysis, header):
    """The header's error codes are the spec's (code and name), and it declares every entry
    point the runtime binds, with as many arguments as the spec's signature."""
    spec = json.loads((GENERATED / f"{model}.spec.json").read_text())["analyses"][analysis]
    text = _header_text(header)
    prefix = spec["prefix"]
    codes = {int(code): name for name, code in
             re.findall(r"#define BG_(?:[A-Z0-9_]+?_)?ERR_([A-Z_]+) (\d+)", text)}
    assert codes == {int(k): e["name"] for k, e in spec["errors"].items()}
    for name, types in spec["entry_points"].items():
        m = re.search(rf"\bint {prefix}_{name}\(([^)]*)\)", text)
        assert m, f"{prefix}_{name} not declared in {header}"
        assert len(m.group(1).split(",")) == len(types), name


def _spec_name_lists():
    """Every list of names a spec holds (parameters, states, inputs, coordinates, coefficients,
    q, u, torques, modes)."""
    lists = []
    for path in sorted(GENERATED.glob("*.spec.json")):
        spec = json.loads(path.read_text())
        lists.append([p["name"] for p in spec["parameters"]])
        for part in spec["analyses"].values():
            for key in ("state", "input", "coordinates", "coefficients", "q", "u", "torques"):
                if isinstance(part.get(key), list):
                    lists.append(part[key])
            if isinstance(part.get("modes"), list):          # the modes' names
                lists.append([m["name"] for m in part["modes"]])
    return [set(x) for x in lists if len(x) >= 3]


def test_runtime_types_no_per_model_table():
    """No tuple, list or set literal in bikegen/ is mostly (three or more, over half its words)
    names of one of the specs' name lists (parameters, states, coefficients, ...): the runtime
    and the facades read them from the specs; formulas may still use single names."""
    lists = _spec_name_lists()
    for path in sorted((ROOT / "bikegen").glob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
                words = {e.value for e in node.elts
                         if isinstance(e, ast.Constant) and isinstance(e.value, str)}
                for names in lists:
                    common = words & names     # a table: mostly one spec list's names
                    assert not (len(common) >= 3 and 2 * len(common) > len(words)), \
                        f"{path.name}:{node.lineno} types {sorted(common)}"


def test_derive_imports_nothing_of_the_runtime():
    """derive/ reaches no module of bikegen/ or generated/ through its imports (followed
    transitively, also inside functions); it may use the shared procedures of numerics/, which
    import neither derive nor bikegen."""
    from derive import codegen
    reached = codegen.imported_project_files()
    assert all(p.relative_to(ROOT).parts[0] == "numerics" for p in reached), reached
    assert ROOT / "numerics" / "loops.py" in reached
    for path in sorted((ROOT / "numerics").glob("*.py")):
        assert _imports(path) <= {"math", "numpy", "control"}, path


def test_a_model_without_a_facade_is_usable_from_its_spec():
    """bikegen.model(name) binds the runtime to any generated model: the same results as the
    facade (bit for bit), and clear errors for unknown models and analyses."""
    import numpy as np
    import bikegen
    from bikegen import plant, whipple
    from derive import models
    assert bikegen.models() == {name: tuple(models.load(name).MODEL.analyses)
                                for name in sorted(models.MODELS)}
    m = bikegen.model("whipple")
    p = m.nominal("benchmark")
    assert p == whipple.benchmark_parameters()
    assert np.array_equal(m.eigenvalues(p, [3.0, 5.0]), whipple.eigenvalues(p, [3.0, 5.0]))
    s = bikegen.model("plant")
    x, u = np.array([0.1, 0.0, 0.2, 1.0]), np.array([0.5, 0.2])
    assert np.array_equal(s.f(x, u, s.nominal()), plant.f(x, u, plant.nominal_parameters()))
    with pytest.raises(KeyError, match="unknown model 'tandem'"):
        bikegen.model("tandem")
    with pytest.raises(KeyError, match="no runtime for analysis 'sensitivity'"):
        bikegen.model("whipple", "sensitivity")
