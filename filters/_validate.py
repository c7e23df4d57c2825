"""Input checks at the API boundary, shared by every model.

Every check names the parameter, the value it got and the allowed range.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from .errors import ResolutionError

#: Samples per nominal contact length 2a required by the sampled models.
MIN_SAMPLES_PER_CONTACT = 20

#: Relative tolerance on the spacing of a "uniform" grid.
UNIFORM_RTOL = 1e-6


def scene(value, name: str = "scene"):
    """Return ``value`` after checking it is a :class:`filters.Scene` (TypeError otherwise)."""
    from .scene import Scene  # scene.py imports this module: import on use

    if not isinstance(value, Scene):
        raise TypeError(f"{name} must be a filters.Scene, got {type(value).__name__}")
    return value


def choice(name: str, value, choices) -> str:
    """Return ``value`` after checking it is one of the strings ``choices`` (listed in the
    message in their order)."""
    allowed = list(choices)
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, one of {allowed}, got {type(value).__name__}")
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def positive(name: str, value, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float after checking it is a finite real > 0."""
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    if v < 0 or (v == 0 and not allow_zero):
        rng = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be {rng}, got {v!r}")
    return v


def integer(name: str, value, minimum: int) -> int:
    """Return ``value`` as int after checking it is an integer (not bool) >= ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


def in_range(name: str, value, lo: float, hi: float, *, closed: bool = False) -> float:
    """Return ``value`` as float after checking lo < value < hi (or <= when closed)."""
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    v = float(value)
    ok = (lo <= v <= hi) if closed else (lo < v < hi)
    if not (math.isfinite(v) and ok):
        b = "[]" if closed else "()"
        raise ValueError(f"{name} must be in {b[0]}{lo}, {hi}{b[1]}, got {v!r}")
    return v


def finite_array(name: str, value, *, ndim: int | None = 1) -> np.ndarray:
    """Return a float64 array after checking kind, dimension and finiteness."""
    if isinstance(value, str | bytes) or value is None:
        raise TypeError(f"{name} must be an array of numbers, got {type(value).__name__}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of numbers: {exc}") from None
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(f"{name} must be finite; element {i} is {arr.ravel()[i]!r}")
    return arr


def increasing(name: str, x: np.ndarray) -> np.ndarray:
    """Return the differences of the 1-D array ``x`` after checking they are all > 0."""
    d = np.diff(x)
    if not np.all(d > 0):
        i = int(np.flatnonzero(d <= 0)[0])
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i + 1}] = {x[i + 1]!r} <= "
            f"{name}[{i}] = {x[i]!r}"
        )
    return d


def uniform_grid(name: str, x) -> tuple[np.ndarray, float]:
    """Check a strictly increasing, uniformly spaced 1-D grid; return (x, dx)."""
    x = finite_array(name, x)
    if x.size < 2:
        raise ValueError(f"{name} needs at least 2 samples, got {x.size}")
    d = increasing(name, x)
    dx = (x[-1] - x[0]) / (x.size - 1)
    dev = np.max(np.abs(d - dx))
    if dev > UNIFORM_RTOL * dx + 1e-15:
        raise ValueError(
            f"{name} must be uniformly spaced (relative deviation <= {UNIFORM_RTOL:g}); "
            f"spacing varies by {dev:.3e} m about dx = {dx:.6e} m: resample onto a uniform grid"
        )
    return x, float(dx)


def profile(x, r, *, lateral=None) -> tuple[np.ndarray, np.ndarray, float]:
    """Check a roughness profile ``r`` on grid ``x``; return (x, r, dx).

    ``r`` is 1-D (``len(x)``) for line roughness, or 2-D (``len(x), len(lateral)``)
    for several lateral lines.
    """
    x, dx = uniform_grid("x", x)
    r = finite_array("r", r, ndim=None)
    if lateral is None:
        if r.ndim != 1:
            raise ValueError(
                f"r must be 1-D for line roughness (got shape {r.shape}); "
                "pass lateral=... for several lines"
            )
    elif r.ndim != 2:
        raise ValueError(f"r must be 2-D (len(x), len(lateral)), got shape {r.shape}")
    if r.shape[0] != x.size:
        raise ValueError(f"x and r must have the same length, got {x.size} and {r.shape[0]}")
    return x, r, dx


def sampling(dx: float, semi_length: float, *, minimum: int = MIN_SAMPLES_PER_CONTACT) -> None:
    """Raise :class:`ResolutionError` when dx gives fewer than ``minimum`` samples per 2a."""
    n = 2.0 * semi_length / dx
    if n < minimum * (1.0 - 1e-9):  # tolerance for grids built by np.arange
        raise ResolutionError(
            f"sampling too coarse for the contact: dx = {dx:.4g} m gives {n:.1f} samples per "
            f"contact length 2a = {2 * semi_length:.4g} m; at least {minimum} are required "
            f"(dx <= {2 * semi_length / minimum:.4g} m)"
        )


def default_positions(x: np.ndarray, half_window: float, *, note: str = "") -> np.ndarray:
    """Every sample of ``x`` at least ``half_window`` [m] inside the profile ends.

    ValueError ("profile too short for the contact") when there is none; ``note`` is
    inserted after "integration window" in that message (e.g. the window option).
    """
    tol = 1e-9 * max(1.0, abs(x[-1]))
    keep = (x >= x[0] + half_window - tol) & (x <= x[-1] - half_window + tol)
    if not keep.any():
        raise ValueError(
            f"profile too short for the contact: length {x[-1] - x[0]:.4g} m, but the "
            f"integration window{note} needs {2 * half_window:.4g} m"
        )
    return x[keep]


def positions(positions, x: np.ndarray, half_window: float) -> np.ndarray:
    """Check wheel-centre positions lie at least ``half_window`` inside the profile ends."""
    p = finite_array("positions", np.atleast_1d(np.asarray(positions, dtype=float)))
    lo, hi = x[0] + half_window, x[-1] - half_window
    if lo > hi:
        raise ValueError(
            f"profile too short for the contact: length {x[-1] - x[0]:.4g} m, but the "
            f"integration window needs {2 * half_window:.4g} m"
        )
    tol = 1e-9 * max(1.0, abs(x[-1]))
    bad = (p < lo - tol) | (p > hi + tol)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"positions[{i}] = {p[i]!r} m is outside the allowed range [{lo:.6g}, {hi:.6g}] m "
            f"(the profile less a half window of {half_window:.4g} m at each end)"
        )
    return p
