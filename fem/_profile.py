"""Profile helpers of the FE model (numpy only): surface callable, symmetry, zone sizes."""

from __future__ import annotations

import math

import numpy as np

from filters.scene import Scene


def surface_function(x: np.ndarray | None, r: np.ndarray | None, lateral: np.ndarray | None):
    """Return ``surface(xq, yq) -> r`` [m]: linear interpolation of the samples.

    Line roughness is uniform in y; 2-D roughness is interpolated bilinearly in
    (x, lateral), held constant beyond the sampled range.
    """
    if x is None:
        return lambda xq, yq: np.zeros_like(np.asarray(xq, dtype=float))
    if lateral is None:
        return lambda xq, yq: np.interp(xq, x, r)
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((x, lateral), r, bounds_error=False, fill_value=None)

    def surface(xq, yq):
        xq = np.clip(np.asarray(xq, dtype=float), x[0], x[-1])
        yq = np.clip(np.asarray(yq, dtype=float), lateral[0], lateral[-1])
        return f(np.column_stack([xq, yq]))

    return surface


#: Zero-padding factor of the spectrum of :func:`shortest_wavelength`.
PAD = 8
#: Reach of a Hann window's leakage above the 1e-2 level, in bins of the record: its
#: main lobe ends 2 bins from a tone, its first side lobe (-31.5 dB) peaks at 2.5 and the
#: second (-41 dB, below 1e-2) at 3.5.
LEAKAGE_BINS = 3.5
#: Fall from a peak to the level crossing above it, at most, for the crossing to count
#: as the peak's leakage: a Hann window's main lobe falls to 0.21 of its tone 1.5 bins
#: off and its side lobes lie below 0.03, while a smooth 1/k^2 spectrum falls by less
#: than 0.42 over 3.5 bins from the tenth bin on.
LEAKAGE_FALL = 0.25


def shortest_wavelength(x: np.ndarray | None, r: np.ndarray | None, *, level: float = 1e-2):
    """Shortest wavelength [m] whose Fourier amplitude is >= ``level`` x the largest.

    The profile (line nearest y = 0 for 2-D input) is detrended, Hann-windowed and
    zero-padded (x :data:`PAD`) before the FFT. The highest frequency whose amplitude
    reaches ``level`` of the largest is the answer, unless it lies within the window's
    leakage (:data:`LEAKAGE_BINS` bins of the record) above a spectral peak that reaches
    the level by :data:`LEAKAGE_FALL` of itself or more: then it is that
    peak's leakage and the peak's frequency is the answer (a cosine of wavelength lambda
    over 8 periods would otherwise read 25 % short). A broad spectrum, nearly level over
    the leakage's reach, keeps the highest frequency. inf for a smooth (all-zero) profile.

    Examples
    --------
    >>> x = np.linspace(-0.04, 0.04, 2001)
    >>> lam = 8.26e-3
    >>> round(shortest_wavelength(x, 1e-6 * np.cos(2 * np.pi * x / lam)) / lam, 2)
    1.0
    """
    if x is None:
        return math.inf
    rr = np.asarray(r, dtype=float)
    if rr.ndim == 2:
        rr = rr[:, rr.shape[1] // 2]
    n = rr.size
    t = np.arange(n)
    scale = float(np.max(np.abs(rr)))
    rr = rr - np.polyval(np.polyfit(t, rr, 1), t)
    if not np.max(np.abs(rr)) > 1e-9 * scale:  # constant or linear: nothing to resolve
        return math.inf
    spec = np.abs(np.fft.rfft(rr * np.hanning(n), n=PAD * n))
    spec[0] = 0.0
    if spec.max() <= 0:
        return math.inf
    above = spec >= level * spec.max()
    k = int(np.flatnonzero(above).max())
    peaks = np.flatnonzero((spec[1:-1] >= spec[:-2]) & (spec[1:-1] >= spec[2:])) + 1
    peaks = peaks[(peaks <= k) & (peaks >= k - LEAKAGE_BINS * PAD)]
    if peaks.size:
        p = int(peaks[np.argmax(spec[peaks])])
        if spec[k] <= LEAKAGE_FALL * spec[p]:  # the crossing is that peak's leakage
            k = p
    dx = (x[-1] - x[0]) / (n - 1)
    return float(PAD * n * dx / k)


def is_even_about(x, r, centre: float, half_window: float, lateral=None) -> bool:
    """True when r(centre + s) == r(centre - s) for |s| <= half_window (to 2e-3 of max|r|).

    Only the sampled profile is tested: s stops at the nearer end of ``x``. Beyond the
    ends the surface is held at its end values (:func:`surface_function`), which is not
    even about a trough near the middle of a profile; the contact never gets there (the
    positions lie at least 3a inside the ends, and a contact reaching the refined zone's
    edge is refused).
    """
    if x is None:
        return True
    reach = min(float(half_window), centre - float(x[0]), float(x[-1]) - centre)
    if reach <= 0.0:
        return False
    s = np.linspace(0.0, reach, 201)
    rr = np.asarray(r, dtype=float)
    lines = [rr] if rr.ndim == 1 else [rr[:, j] for j in range(rr.shape[1])]
    scale = max(float(np.max(np.abs(rr))), 1e-300)
    for line in lines:
        d = np.interp(centre + s, x, line) - np.interp(centre - s, x, line)
        # 2e-3: linear interpolation of a cosine sampled at lambda/64 off its symmetry point
        if np.max(np.abs(d)) > 2e-3 * scale:
            return False
    return True


def is_even_in_y(r, lateral) -> bool:
    """True for line roughness, or 2-D roughness even about y = 0."""
    if lateral is None:
        return True
    lat = np.asarray(lateral, dtype=float)
    if not np.allclose(lat, -lat[::-1], rtol=0, atol=1e-12 * max(1.0, np.abs(lat).max())):
        return False
    rr = np.asarray(r, dtype=float)
    return bool(np.allclose(rr, rr[:, ::-1], rtol=0, atol=1e-9 * np.abs(rr).max()))


#: Half-width of the search for the first touch of the wheel, in contact semi-lengths: a
#: wheel bridging a tight trough touches its flanks up to about 7a from its centre.
SEARCH_HALF_WIDTH = 12.0


def search_offsets(a: float) -> np.ndarray:
    """Offsets s [m] from the wheel centre searched for the first touch (+-12a)."""
    return np.linspace(-SEARCH_HALF_WIDTH * a, SEARCH_HALF_WIDTH * a, 4801)


def touch_height(s: np.ndarray, rx: np.ndarray, wheel_radius: float) -> float:
    """Height [m] at which the wheel first touches the surface ``rx`` at offsets ``s``.

    Raises ContactEdgeError when the first touch lies at the end of the searched range.
    """
    from filters.errors import ContactEdgeError

    h = rx - s**2 / (2.0 * wheel_radius)
    i = int(np.argmax(h))
    if i in (0, s.size - 1):
        raise ContactEdgeError(
            f"the wheel first touches the surface {s[i]:.4g} m from its centre, at the end "
            f"of the searched +-{SEARCH_HALF_WIDTH:g} a: the roughness is too steep or "
            "too deep for this wheel"
        )
    return float(h[i])


def contact_zone(
    scene: Scene,
    surface,
    positions: np.ndarray,
    approach: float,
    *,
    margin: float,
    constant_load: bool = False,
) -> tuple[tuple[float, float], float]:
    """Refined zone along x and half-width in y [m] that holds every contact.

    The contact is estimated as 0.8 x the rigid-overlap region of the wheel and the
    surface at approach ``approach`` [m] (for Hertz the contact radius is 1/sqrt(2) of
    the overlap radius), no smaller than the Hertz semi-axes, times ``margin``. With
    ``constant_load`` the approach at each position is taken so that the deepest
    overlap is ``approach`` (the wheel rests on the local surface as on a flat one).
    """
    a, b = scene.semi_length, scene.semi_width
    rw, rt = scene.wheel_radius, scene.rail_radius
    lo, hi, yw = math.inf, -math.inf, b
    for xc in positions:
        s = search_offsets(a)
        rx = surface(xc + s, np.zeros_like(s))
        lift = touch_height(s, rx, rw) if constant_load else 0.0
        over = approach + rx - s**2 / (2.0 * rw) - lift
        ov = over > 0
        if ov.any():
            # each overlap run is a contact patch about 0.8 of its length (Hertz: the
            # contact radius is 1/sqrt(2) of the overlap radius), centred on the run: a
            # wheel bridging a trough has two runs far from its centre
            edges = np.flatnonzero(np.diff(np.concatenate([[0], ov.astype(np.int8), [0]])))
            runs = edges.reshape(-1, 2)  # [start, stop) of each run
            mid = 0.5 * (s[runs[:, 0]] + s[runs[:, 1] - 1])
            half = 0.5 * (s[runs[:, 1] - 1] - s[runs[:, 0]])
            left = float(-(mid - 0.8 * half).min())  # contact extents from x_c
            right = float((mid + 0.8 * half).max())
            i = int(np.argmax(over))
            ymax = math.sqrt(2.0 * rt * float(over[i]))
            # local Hertz half-width across the rail where the overlap is deepest
            q = 0.25 * a  # stencil of the curvature, coarser than the profile sampling
            xi = xc + s[i] + np.array([-q, 0.0, q])
            ri = surface(xi, np.zeros(3))
            curv = 1.0 / rw - (ri[2] - 2.0 * ri[1] + ri[0]) / q**2
            if curv > 0:
                from filters.hertz import hertz_elliptical

                h = hertz_elliptical(
                    radius_x=1.0 / curv,
                    radius_y=rt,
                    plane_strain_modulus=scene.plane_strain_modulus,
                    approach=float(over[i]),
                )
                ymax = h.semi_width / 0.8
        else:
            left = right = ymax = 0.0
        left = margin * max(a, left)
        right = margin * max(a, right)
        lo, hi = min(lo, xc - left), max(hi, xc + right)
        yw = max(yw, 0.8 * ymax)
    return (lo, hi), margin * max(b, yw)
