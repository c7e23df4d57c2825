"""The filters package is the base layer: it imports no layer above it and no plotting.

Layers depend one way: filters <- meshes <- fem <- validation <- reports (the command line,
:func:`reports.cli.main`, sits on top). Nothing under ``filters/`` may import the packages
in :data:`BLOCKED`, at module level or lazily inside a function. The scan and the blocked
import are the fixtures of ``tests/conftest.py``.
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "filters"

#: Top-level packages no filters module may import.
BLOCKED = ("reports", "validation", "fem", "matplotlib", "pyvista", "dolfinx", "gmsh")


def test_the_module_list_is_complete(module_names):
    """The scan shall see the package's modules, its sub-package included (a broken glob
    would make the other tests pass vacuously)."""
    names = module_names("filters")
    assert {"filters", "filters.cli", "filters.models", "filters.interaction.simulate"} <= set(
        names
    )
    assert len(names) >= 25


def test_no_filters_module_imports_a_higher_layer_or_plotting(imported_names):
    """No statement in any filters/*.py shall import reports, validation, fem, matplotlib,
    pyvista, dolfinx or gmsh, at module level or inside a function."""
    bad = [
        f"{path.relative_to(ROOT)}:{line}: imports {name}"
        for path in sorted(PACKAGE.rglob("*.py"))
        for line, name in imported_names(path.read_text(), str(path))
        if name.split(".")[0] in BLOCKED
    ]
    assert not bad, "\n".join(bad)


def test_the_static_scan_sees_lazy_imports(imported_names):
    """The scan shall find an import inside a function and an importlib call (so that the
    test above can fail)."""
    src = (
        "import numpy\n"
        "def f():\n"
        "    from matplotlib import pyplot\n"
        "    import importlib\n"
        "    return importlib.import_module('reports.figures')\n"
    )
    assert [n for _, n in imported_names(src)] == [
        "numpy",
        "matplotlib",
        "importlib",
        "reports.figures",
    ]


def test_every_filters_module_imports_with_higher_layers_blocked(import_with_blocked):
    """Every filters module shall import in a fresh interpreter in which importing reports,
    validation, fem, matplotlib, pyvista, dolfinx or gmsh raises; none of them shall be
    loaded afterwards."""
    report = import_with_blocked("filters", BLOCKED)
    assert report["blocker_works"], "the import blocker did not block matplotlib"
    assert Path(report["package"]) == PACKAGE / "__init__.py", report["package"]
    assert not report["failed"], report["failed"]
    assert report["loaded"] == [], report["loaded"]
