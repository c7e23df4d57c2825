"""The filters package is the base layer: it imports no layer above it and no plotting.

Layers depend one way: filters <- meshes <- fem <- validation <- reports (the command line,
:func:`reports.cli.main`, sits on top). Nothing under ``filters/`` may import the packages
in :data:`BLOCKED`, at module level or lazily inside a function.
"""

import ast
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "filters"

#: Top-level packages no filters module may import.
BLOCKED = ("reports", "validation", "fem", "matplotlib", "pyvista", "dolfinx", "gmsh")


def module_names() -> list[str]:
    """Every module of the filters package, from its files."""
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        out.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return out


def imported_names(path: Path) -> list[tuple[int, str]]:
    """(line, absolute top-level name) of every import statement in ``path``, also inside
    functions; relative imports resolve inside filters and are left out."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name.split(".")[0]) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module.split(".")[0]))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute | ast.Name)
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            found.append((node.lineno, node.args[0].value.split(".")[0]))
    return found


def test_the_module_list_is_complete():
    """The scan shall see the package's modules, its sub-package included (a broken glob
    would make the other tests pass vacuously)."""
    names = module_names()
    assert {"filters", "filters.cli", "filters.models", "filters.interaction.simulate"} <= set(
        names
    )
    assert len(names) >= 25


def test_no_filters_module_imports_a_higher_layer_or_plotting():
    """No statement in any filters/*.py shall import reports, validation, fem, matplotlib,
    pyvista, dolfinx or gmsh, at module level or inside a function."""
    bad = [
        f"{path.relative_to(ROOT)}:{line}: imports {name}"
        for path in sorted(PACKAGE.rglob("*.py"))
        for line, name in imported_names(path)
        if name in BLOCKED
    ]
    assert not bad, "\n".join(bad)


def test_the_static_scan_sees_lazy_imports(tmp_path):
    """The scan shall find an import inside a function and an importlib call (so that the
    test above can fail)."""
    f = tmp_path / "m.py"
    f.write_text(
        "import numpy\n"
        "def f():\n"
        "    from matplotlib import pyplot\n"
        "    import importlib\n"
        "    return importlib.import_module('reports.figures')\n"
    )
    assert [n for _, n in imported_names(f)] == ["numpy", "matplotlib", "importlib", "reports"]


_CHILD = r"""
import importlib, json, sys

BLOCKED = set(sys.argv[1].split(","))


class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"blocked by the layering test: {name}")
        return None


sys.meta_path.insert(0, Blocker())
report = {"blocker_works": False, "failed": {}, "loaded": []}
try:
    import matplotlib  # noqa: F401
except ModuleNotFoundError:
    report["blocker_works"] = True
for name in sys.argv[2].split(","):
    try:
        importlib.import_module(name)
    except Exception as exc:  # noqa: BLE001 - reported to the test
        report["failed"][name] = f"{type(exc).__name__}: {exc}"
report["loaded"] = sorted({m.split(".")[0] for m in sys.modules} & BLOCKED)
report["package"] = getattr(sys.modules.get("filters"), "__file__", None)
print(json.dumps(report))
"""


def test_every_filters_module_imports_with_higher_layers_blocked():
    """Every filters module shall import in a fresh interpreter in which importing reports,
    validation, fem, matplotlib, pyvista, dolfinx or gmsh raises; none of them shall be
    loaded afterwards."""
    names = module_names()
    proc = subprocess.run(
        [sys.executable, "-c", _CHILD, ",".join(BLOCKED), ",".join(names)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report["blocker_works"], "the import blocker did not block matplotlib"
    assert Path(report["package"]) == PACKAGE / "__init__.py", report["package"]
    assert not report["failed"], report["failed"]
    assert report["loaded"] == [], report["loaded"]
