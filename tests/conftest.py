"""Shared fixtures of every test folder: the two checks of the layering tests.

Layers depend one way: filters <- meshes <- fem <- validation <- reports (README, Layout).
``tests/filters/test_layering.py`` and ``tests/validation/test_layering.py`` check it
for their package with the same two tools: a static scan of the import statements (also
inside functions and through ``importlib``) and an import of every module of the package
in a fresh interpreter in which the forbidden packages cannot be imported.
"""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Run in a fresh interpreter: argv[1] the forbidden top-level packages, argv[2] the
#: modules to import, argv[3] the package whose ``__file__`` is reported.
_BLOCKED_CHILD = r"""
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
report["loaded"] = sorted(m for m in sys.modules if m.split(".")[0] in BLOCKED)
report["package"] = getattr(sys.modules.get(sys.argv[3]), "__file__", None)
print(json.dumps(report))
"""


def _module_names(package: str) -> list[str]:
    """Every module of ``package`` (a folder under the repository root), from its files."""
    out = []
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        out.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return out


def _imported_names(source: str, filename: str = "<source>") -> list[tuple[int, str]]:
    """(line, absolute dotted name) of every import in ``source``: import statements
    anywhere (module level or inside functions) and calls of ``import_module`` /
    ``__import__`` with a literal name; relative imports stay inside the package and are
    left out."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
        elif isinstance(node, ast.Call) and node.args:
            f = node.func
            called = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            arg = node.args[0]
            if (
                called in ("import_module", "__import__")
                and isinstance(arg, ast.Constant)
                and isinstance(arg.value, str)
            ):
                found.append((node.lineno, arg.value))
    return found


def _import_with_blocked(package: str, blocked: tuple[str, ...]) -> dict:
    """Import every module of ``package`` in a fresh interpreter (run from the repository
    root) in which importing any of ``blocked`` raises; return the child's report.

    The report holds ``blocker_works`` (importing matplotlib raised: list it in
    ``blocked``), ``failed`` (module -> error), ``loaded`` (blocked modules present at the
    end), ``package`` (the ``__file__`` of the package imported) and ``modules`` (those
    tried, from the package's files).
    """
    names = _module_names(package)
    proc = subprocess.run(
        [sys.executable, "-c", _BLOCKED_CHILD, ",".join(blocked), ",".join(names), package],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    report["modules"] = names
    return report


@pytest.fixture
def module_names():
    """:func:`_module_names`: the modules of a package of the repository, from its files."""
    return _module_names


@pytest.fixture
def imported_names():
    """:func:`_imported_names`: the static import scan of one source."""
    return _imported_names


@pytest.fixture
def import_with_blocked():
    """:func:`_import_with_blocked`: every module of a package imported with some
    packages blocked."""
    return _import_with_blocked
