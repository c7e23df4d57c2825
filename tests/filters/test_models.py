"""Tests of filters.models (the registry of contact models)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_unknown_fem_says_how_to_register_it():
    """Asked for 'fem' before the fem package is imported (a fresh interpreter), the
    registry shall say that the finite elements register with `import fem`, not only
    that the model is unknown."""
    code = (
        "from filters import models\n"
        "try:\n"
        "    models.get_model('fem')\n"
        "except ValueError as e:\n"
        "    print(e)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    res = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
        timeout=120, check=True,
    )  # fmt: skip
    assert "unknown model 'fem'" in res.stdout, res.stdout + res.stderr
    assert "with `import fem`" in res.stdout, res.stdout
