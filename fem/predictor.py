"""Starting approach of a constant-load solve from the positions solved before it (numpy only)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from filters.scene import Scene

from ._profile import search_offsets, touch_height

__all__ = ["SolvedPosition", "first_touch", "predict_approach"]


class SolvedPosition(NamedTuple):
    """What a solved position tells the next one of its group.

    Attributes
    ----------
    position : float
        Wheel-centre x_c [m].
    approach : float
        Approach delta [m] from the mean plane of the roughness.
    lift : float
        Height [m] at which the wheel first touches the rigid surface there.
    stiffness : float
        Contact stiffness dF/d delta [N/m] (NaN at imposed approach).
    """

    position: float
    approach: float
    lift: float
    stiffness: float


def first_touch(surface: Callable, xc: float, scene: Scene) -> float:
    """Height [m] at which the wheel at x_c [m] first touches the rigid ``surface(x, y)``."""
    s = search_offsets(scene.semi_length)
    return touch_height(s, surface(xc + s, np.zeros_like(s)), scene.wheel_radius)


def predict_approach(
    history: Sequence[SolvedPosition], xc: float, lift: float, hertz_approach: float
) -> float:
    """Approach guess [m] at ``xc`` [m] from the previous positions of the group.

    delta = e - lift: the wheel rests on the local surface (``lift`` [m], the height at
    which it first touches, raises it) and sinks by the elastic part e = delta + lift,
    which is extrapolated linearly from the last two positions (held from the last one,
    or the Hertz approach ``hertz_approach`` [m] for the first).

    Examples
    --------
    >>> h = [SolvedPosition(0.0, 40e-6, 0.0, 1e9), SolvedPosition(1e-3, 41e-6, 0.0, 1e9)]
    >>> round(predict_approach(h, 2e-3, 0.0, 40e-6) * 1e6, 9)
    42.0
    """
    if not history:
        return hertz_approach - lift
    last = history[-1]
    elastic = last.approach + last.lift
    if len(history) >= 2:
        before = history[-2]
        if last.position != before.position:
            rise = elastic - (before.approach + before.lift)
            elastic = elastic + rise * (xc - last.position) / (last.position - before.position)
    return elastic - lift
