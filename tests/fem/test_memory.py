"""The LU-memory guard of the finite elements (fem/memory.py).

The law is checked against the factor memory MUMPS reported for every stored mesh (the
sidecars' INFOG(22), independent of the law's code); the guard against a scene whose
mesh cannot fit; the out-of-memory message against a factorisation that reports it.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import pytest

import fem
from fem import condensed, memory
from filters import Scene
from filters.errors import ConvergenceError, ResolutionError

pytestmark = pytest.mark.fem

REFERENCE = Path(__file__).resolve().parents[2] / "validation" / "reference"


def _stored_meshes() -> list[tuple[int, int]]:
    found: list[tuple[int, int]] = []

    def walk(o):
        if isinstance(o, dict):
            if "dofs" in o and "factor_memory_mb" in o:
                found.append((int(o["dofs"]), int(o["factor_memory_mb"])))
            for v in o.values():
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)

    for path in sorted(REFERENCE.glob("*__fem__*.json")):
        walk(json.loads(path.read_text())["statistics"])
    return found


def test_law_errs_low_by_at_most_a_third_on_every_stored_mesh():
    """Every stored mesh's measured factor memory shall be 0.95 to 1.3 times the law (the
    law may err low, so the guard refuses only what cannot fit; module docstring: 0.98 to
    1.25 measured)."""
    meshes = _stored_meshes()
    assert len(meshes) >= 10
    for dofs, mb in meshes:
        assert 0.95 <= mb / memory.factor_memory_mb(dofs) <= 1.3, (dofs, mb)


def test_guard_refuses_a_mesh_beyond_the_memory(monkeypatch):
    """With 1 GB available, 1.7 million DOFs (75 GB by the law) shall be refused naming the
    DOFs, the estimate and the memory; 60 thousand DOFs (0.7 GB) pass; the environment
    variable turns the check off."""
    monkeypatch.setattr(memory, "available_memory_mb", lambda: 1024.0)
    with pytest.raises(ResolutionError, match=r"1686471 DOFs need about 74.9 GB.* 1 GB"):
        memory.check_factor_memory(1686471)
    memory.check_factor_memory(60000)
    monkeypatch.setenv(memory.SKIP_VARIABLE, "0")
    memory.check_factor_memory(1686471)
    with pytest.raises(ValueError, match="dofs must be >= 1"):
        memory.check_factor_memory(0)
    with pytest.raises(TypeError, match="dofs must be an integer"):
        memory.factor_memory_mb(1.5e5)


def test_fem_model_checks_its_mesh_before_factorising(monkeypatch):
    """A model whose mesh exceeds the available memory shall raise ResolutionError from the
    solve (the check is wired into the model build), naming the element size."""
    monkeypatch.setattr(memory, "available_memory_mb", lambda: 1.0)
    with pytest.raises(ResolutionError, match=r"DOFs need about .* mm on the contact face"):
        fem.solve(Scene(wheel_radius=0.46, approach=40e-6), mode="approach", resolution=2.0)


def test_out_of_memory_factorisation_is_named():
    """MUMPS INFOG(1) = -13 shall give a ConvergenceError that says out of memory and names
    the DOFs, not 'check the boundary conditions'."""
    factor = SimpleNamespace(getMumpsInfog=lambda i: condensed.MUMPS_ALLOCATION_FAILED)
    pc = SimpleNamespace(getFailedReason=lambda: 3, getFactorMatrix=lambda: factor)
    stub = SimpleNamespace(ksp=SimpleNamespace(getPC=lambda: pc), model=SimpleNamespace(dofs=10**6))
    with pytest.raises(ConvergenceError, match=r"1000000 DOFs.*out of memory") as err:
        condensed.CondensedContact._check_factor(stub)
    assert "INFOG(1) = -13" in str(err.value)
