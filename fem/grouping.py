"""Which wheel positions share a mesh, and which symmetry each mesh may use (numpy only)."""

from __future__ import annotations

import numpy as np

from ._profile import SEARCH_HALF_WIDTH, is_even_about, is_even_in_y
from .checks import Profile

__all__ = ["group_positions", "choose_symmetry"]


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
