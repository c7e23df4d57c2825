"""Profile preparation shared by the line models (:mod:`filters.window`, :mod:`filters.mattress`).

A line model sees one roughness line. Given several lateral lines it takes the one
nearest y = 0 (:mod:`filters.models` convention). Internal to the package; the models
call these at their API boundary.
"""

from __future__ import annotations

import numpy as np

from . import _validate as v

__all__ = ["centre_line", "prepare"]


def centre_line(r: np.ndarray, lateral) -> np.ndarray:
    """The 1-D line of ``r`` nearest y = 0 (``r`` itself when ``lateral`` is None)."""
    if lateral is None:
        return r
    lat = v.finite_array("lateral", lateral)
    if lat.size != r.shape[1]:
        raise ValueError(
            f"lateral must have one entry per column of r: got {lat.size} positions for "
            f"r of shape {r.shape}"
        )
    return np.ascontiguousarray(r[:, int(np.argmin(np.abs(lat)))])


def prepare(scene, x, r, positions, lateral, half_window: float, *, note: str = ""):
    """Check a line-model call; return ``(x, r_line, dx, positions)``.

    ``r_line`` is C-contiguous; ``positions`` (None: every sample ``half_window`` [m]
    inside the ends, :func:`filters._validate.default_positions` with ``note``) are
    checked to lie ``half_window`` inside the profile ends; the sampling must give 20
    samples per contact length 2a.
    """
    x, r, dx = v.profile(x, r, lateral=lateral)
    r = centre_line(r, lateral)
    v.sampling(dx, scene.semi_length)
    if positions is None:
        positions = v.default_positions(x, half_window, note=note)
    pos = v.positions(positions, x, half_window)
    return x, np.ascontiguousarray(r), dx, pos
