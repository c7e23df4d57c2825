"""Validation holds numbers only: no validation module imports the report, matplotlib or
pyvista (README, Layout: filters <- meshes <- fem <- validation <- reports). The scan and
the blocked import are the fixtures of ``tests/conftest.py``."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VALIDATION = ROOT / "validation"
#: Packages no validation module may import, at the top or inside a function.
FORBIDDEN = ("reports", "matplotlib", "pyvista")


def forbidden_imports(imported_names, source: str, filename: str = "<source>") -> list[str]:
    """``module (line)`` of every import of a FORBIDDEN package in ``source``."""
    return [
        f"{name} (line {line})"
        for line, name in imported_names(source, filename)
        if name.split(".")[0] in FORBIDDEN
    ]


def test_scan_finds_a_lazy_import(imported_names):
    """The scan shall catch a forbidden import inside a function and through importlib,
    so the layering test below can fail."""
    src = (
        "import numpy\n"
        "def f():\n"
        "    from reports.figures import plot_fig5\n"
        "    import importlib\n"
        "    return importlib.import_module('pyvista')\n"
    )
    assert forbidden_imports(imported_names, src) == [
        "reports.figures (line 3)",
        "pyvista (line 5)",
    ]


@pytest.mark.parametrize(
    "path", sorted(VALIDATION.rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT))
)
def test_no_validation_source_imports_plotting_or_the_report(imported_names, path):
    """No validation source shall import reports, matplotlib or pyvista, not even
    lazily inside a function."""
    assert forbidden_imports(imported_names, path.read_text(), str(path)) == []


def test_every_validation_module_imports_with_plotting_blocked(import_with_blocked):
    """Every validation module shall import in a fresh interpreter in which reports,
    matplotlib and pyvista cannot be imported, and none of them shall be loaded."""
    res = import_with_blocked("validation", FORBIDDEN)
    assert res["blocker_works"], "the blocker did not refuse matplotlib"
    assert Path(res["package"]) == VALIDATION / "__init__.py", res["package"]
    # the modules come from the files: a broken glob would pass the checks below vacuously
    tried = set(res["modules"])
    assert {"validation", "validation.store", "validation.benchmarks.bench_mattress"} <= tried
    assert len(tried) >= 20, sorted(tried)
    assert res["failed"] == {}, res["failed"]
    assert res["loaded"] == [], res["loaded"]
