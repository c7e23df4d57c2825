"""Which wheel positions share a mesh, and which symmetry each mesh may use (numpy only)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._profile import SEARCH_HALF_WIDTH, is_even_about, is_even_in_y
from .checks import Profile

__all__ = ["MeshGroup", "group_positions", "choose_symmetry", "plan_meshes"]


class MeshGroup(NamedTuple):
    """Positions that share one mesh.

    Attributes
    ----------
    indices : ndarray
        Indices of the positions (into the sweep's positions, in solve order).
    translated : bool
        True for a quarter model built at the first position and reused at the others
        by moving the roughness under the wheel instead of the wheel over it (each
        position is even about itself; the flat-topped block does not change).
    """

    indices: np.ndarray
    translated: bool = False


def group_positions(positions: np.ndarray, span: float) -> list[np.ndarray]:
    """Split positions [m], in their given order, into runs that share one mesh.

    A run starts at a position and takes the following ones while they lie within
    ``span`` [m] (> 0) of its first position.

    Returns
    -------
    list of ndarray
        The indices into ``positions`` of each run.

    Examples
    --------
    >>> [g.tolist() for g in group_positions(np.array([0.0, 1.0, 2.5, 3.0]), 2.0)]
    [[0, 1], [2, 3]]
    """
    groups, start = [], 0
    for i in range(1, positions.size + 1):
        if i == positions.size or abs(positions[i] - positions[start]) > span * (1 + 1e-9):
            groups.append(np.arange(start, i))
            start = i
    return groups


def choose_symmetry(requested: str, profile: Profile, semi_length: float) -> str:
    """The symmetry of the block for ``profile.positions`` (:mod:`meshes.block`).

    ``"auto"`` gives a quarter model for one position whose roughness is even about it
    (within +-12 a, :data:`fem._profile.SEARCH_HALF_WIDTH`) and even in y, a half model
    for roughness even in y, a full model otherwise. An explicit choice is checked.

    Raises
    ------
    ValueError
        When the roughness does not allow the requested symmetry.
    """
    x, r, lateral, pos = profile
    even_y = is_even_in_y(r, lateral)

    def even_about_the_position() -> bool:
        half = SEARCH_HALF_WIDTH * semi_length
        return pos.size == 1 and is_even_about(x, r, float(pos[0]), half, lateral)

    if requested == "auto":
        if not even_y:
            return "full"
        return "quarter" if even_about_the_position() else "half"
    if requested == "quarter" and not even_about_the_position():
        raise ValueError("symmetry='quarter' needs one position with roughness even about it")
    if requested in ("quarter", "half") and not even_y:
        raise ValueError(f"symmetry={requested!r} needs roughness even in y")
    return requested


def plan_meshes(
    groups: list[np.ndarray], profile: Profile, symmetry: str, geometry: str, semi_length: float
) -> list[MeshGroup]:
    """The meshes of a sweep: the runs of :func:`group_positions`, with every lone position
    that gets a quarter model (a crest or a trough, a smooth surface) gathered into ONE
    translated quarter model (:class:`MeshGroup`), so that one mesh and one factorisation
    serve them all (flat-topped block only: a meshed rough surface is not translatable).

    Examples
    --------
    Crest and trough of a cosine share one quarter mesh; a position between them gets
    its own (half) mesh:

    >>> from fem.checks import Profile
    >>> x = np.linspace(-0.06, 0.06, 2401)
    >>> lam = 0.0128
    >>> r = 5e-6 * np.cos(2 * np.pi * x / lam)
    >>> pos = np.array([0.0, lam / 2, lam / 8])
    >>> runs = [np.array([0]), np.array([1]), np.array([2])]
    >>> plan = plan_meshes(runs, Profile(x, r, None, pos), "auto", "flat", 4.29e-3)
    >>> [(g.indices.tolist(), g.translated) for g in plan]
    [([0, 1], True), ([2], False)]
    """
    if geometry != "flat" or symmetry not in ("auto", "quarter"):
        return [MeshGroup(g) for g in groups]
    plan: list[MeshGroup] = []
    quarter: list[int] = []
    slot = None
    for g in groups:
        one = profile._replace(positions=profile.positions[g])
        if g.size == 1 and choose_symmetry("auto", one, semi_length) == "quarter":
            if slot is None:
                slot = len(plan)
                plan.append(MeshGroup(g))  # placeholder, replaced below
            quarter.append(int(g[0]))
        else:
            plan.append(MeshGroup(g))
    if slot is not None:
        plan[slot] = MeshGroup(np.array(quarter), translated=len(quarter) > 1)
    return plan
