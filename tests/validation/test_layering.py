"""Validation holds numbers only: no validation module imports the report, matplotlib or
pyvista (README, Layout: filters <- meshes <- fem <- validation <- reports)."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VALIDATION = ROOT / "validation"
#: Packages no validation module may import, at the top or inside a function.
FORBIDDEN = ("reports", "matplotlib", "pyvista")

#: Run in a fresh interpreter: a meta-path finder refuses FORBIDDEN (and submodules),
#: then every module of the validation package is imported.
_BLOCKED_IMPORT = """
import importlib, json, pkgutil, sys

FORBIDDEN = {forbidden!r}


class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in FORBIDDEN:
            raise ImportError(f"blocked import of {{name}}")
        return None


sys.meta_path.insert(0, Blocker())
try:
    import matplotlib  # noqa: F401
    blocks = False
except ImportError:
    blocks = True
import validation

mods = ["validation"] + [
    m.name for m in pkgutil.walk_packages(validation.__path__, "validation.")
]
failed = {{}}
for name in mods:
    try:
        importlib.import_module(name)
    except ImportError as exc:
        failed[name] = str(exc)
leaked = sorted(m for m in sys.modules if m.split(".")[0] in FORBIDDEN)
print(json.dumps({{"blocks": blocks, "modules": mods, "failed": failed, "leaked": leaked}}))
"""


def forbidden_imports(source: str, filename: str = "<source>") -> list[str]:
    """``module (line)`` of every import of a FORBIDDEN package in ``source``: import
    statements anywhere (module level or inside functions) and calls of
    ``importlib.import_module``/``__import__`` with a literal name."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Call) and node.args:
            f = node.func
            called = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            arg = node.args[0]
            if called in ("import_module", "__import__") and isinstance(arg, ast.Constant):
                names = [str(arg.value)]
        found += [f"{n} (line {node.lineno})" for n in names if n.split(".")[0] in FORBIDDEN]
    return found


def test_scan_finds_a_lazy_import():
    """The scan shall catch a forbidden import inside a function and through importlib,
    so the layering test below can fail."""
    src = (
        "import numpy\n"
        "def f():\n"
        "    from reports.figures import plot_fig5\n"
        "    import importlib\n"
        "    return importlib.import_module('pyvista')\n"
    )
    assert forbidden_imports(src) == ["reports.figures (line 3)", "pyvista (line 5)"]


@pytest.mark.parametrize(
    "path", sorted(VALIDATION.rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT))
)
def test_no_validation_source_imports_plotting_or_the_report(path):
    """No validation source shall import reports, matplotlib or pyvista, not even
    lazily inside a function."""
    assert forbidden_imports(path.read_text(), str(path)) == []


def test_every_validation_module_imports_with_plotting_blocked():
    """Every validation module shall import in a fresh interpreter in which reports,
    matplotlib and pyvista cannot be imported, and none of them shall be loaded."""
    script = _BLOCKED_IMPORT.format(forbidden=FORBIDDEN)
    run = subprocess.run(
        [sys.executable, "-c", script],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    res = json.loads(run.stdout.strip().splitlines()[-1])
    assert res["blocks"], "the blocker did not refuse matplotlib"
    expected = {
        "validation." + ".".join(p.relative_to(VALIDATION).with_suffix("").parts)
        for p in VALIDATION.rglob("*.py")
        if p.name != "__init__.py"
    }
    assert expected <= set(res["modules"]), expected - set(res["modules"])
    assert res["failed"] == {}, res["failed"]
    assert res["leaked"] == [], res["leaked"]
