"""One-third-octave band analysis of roughness profiles and filter curves.

Bands are base-10 (IEC 61260-1:2014, section 5.2): the exact centre of band
``n`` is ``10^(n/10)`` in the variable being banded and its edges are
``centre x 10^(-1/20)`` and ``centre x 10^(+1/20)``, so adjacent bands share an
edge and together tile the axis. The variable is one of (README, Definitions):

``"wavelength"``
    lambda [m];
``"frequency"``
    f = V / lambda [Hz] at train speed V [m/s];
``"f_nd"``
    the dimensionless frequency f_ND = 2 a / lambda (seed, after Eq. 13), with a
    the nominal Hertz semi-length [m].

Band levels of roughness are in dB re 1 um: ``L = 10 log10(ms / (1e-6 m)^2)``,
with ``ms`` the band mean square [m^2].

How a band level of a profile is computed (:func:`band_levels`)
-------------------------------------------------------------
The whole profile of N samples at spacing dx is taken as one period of length
``L = N dx``. Its mean is removed and no window is applied (rectangular window),
so that Parseval's theorem holds exactly: with ``X = rfft(r - mean(r))`` the
one-sided periodogram

    P_k = 2 |X_k|^2 / N^2   (0 < k < N/2),     P_{N/2} = |X_{N/2}|^2 / N^2  (N even)

sums to the variance of the profile. Bin k has wavenumber k / L [1/m], i.e.
wavelength L / k. The mean square of a band is the sum of P_k over the bins whose
value in the banded variable lies in ``[lower edge, upper edge)``; the band mean
squares of contiguous bands therefore add up to the variance of the profile
carried by the bins they cover. A cosine whose wavelength is L / k for an integer
k puts all its mean square A^2 / 2 in one bin; other wavelengths leak into
neighbouring bins (rectangular window), so choose the profile length to hold a
whole number of the wavelengths that matter.

References
----------
IEC 61260-1:2014, Electroacoustics - Octave-band and fractional-octave-band
filters, Part 1: Specifications (base-10 band centres and edges).
EN ISO 3095:2013, Annex on roughness: one-third-octave roughness levels in dB re 1 um.
Seed paper, section 5.2 (filter effect of a profile from the Fourier transforms
of the input and filtered profiles, converted into one-third-octave bands).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from . import _validate as v

__all__ = [
    "AXES",
    "REFERENCE_ROUGHNESS",
    "band_centres",
    "band_edges",
    "nominal_centres",
    "band_mean_squares",
    "band_levels",
    "filter_effect",
    "smooth_filter",
    "cosine_filter_effect",
]

#: Variables a profile can be banded in.
AXES: tuple[str, ...] = ("wavelength", "frequency", "f_nd")

#: Reference of roughness levels, 1 um [m] (EN ISO 3095).
REFERENCE_ROUGHNESS = 1e-6

#: Half a band in decades: edges are centre x 10^(+-1/20) (IEC 61260-1, base 10).
_HALF_BAND = 1.0 / 20.0

#: IEC 61260-1 nominal mid-band values of one decade (the R10 preferred numbers).
_NOMINAL = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)

#: Relative tolerance used to decide that a value is an exact base-10 centre.
_CENTRE_RTOL = 1e-9


def _band_index(c: np.ndarray) -> np.ndarray:
    """Band numbers n of exact base-10 centres (10^(n/10)); used for nominal values."""
    return np.rint(10.0 * np.log10(c)).astype(int)


def band_centres(lo: float, hi: float) -> np.ndarray:
    """Exact base-10 one-third-octave centres ``10^(n/10)`` with lo <= centre <= hi.

    Parameters
    ----------
    lo, hi : float
        Range of the banded variable (any unit: m, Hz, or dimensionless), 0 < lo <= hi.
        A centre within a relative 1 % of either end counts as inside, so that the
        IEC nominal values can be used as ends (e.g. 20 for 19.95).

    Returns
    -------
    ndarray
        Centres in ascending order (possibly empty if no centre lies in the range).

    References
    ----------
    IEC 61260-1:2014, section 5.2 (base-10 system).

    Examples
    --------
    >>> band_centres(0.9, 11.0).round(4).tolist()
    [1.0, 1.2589, 1.5849, 1.9953, 2.5119, 3.1623, 3.9811, 5.0119, 6.3096, 7.9433, 10.0]
    """
    lo = v.positive("lo", lo)
    hi = v.positive("hi", hi)
    if hi < lo:
        raise ValueError(f"hi must be >= lo, got lo={lo!r}, hi={hi!r}")
    tol = 10.0 * math.log10(1.01)  # 1 % in band numbers; nominal values differ by < 1 %
    n_lo = math.ceil(10.0 * math.log10(lo) - tol)
    n_hi = math.floor(10.0 * math.log10(hi) + tol)
    return 10.0 ** (np.arange(n_lo, n_hi + 1) / 10.0)


def band_edges(centres: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper edges ``centre x 10^(-+1/20)`` of one-third-octave bands.

    Parameters
    ----------
    centres : array_like
        Band centres (any unit), each > 0.

    Returns
    -------
    lower, upper : ndarray
        Edges in the unit of ``centres``.

    References
    ----------
    IEC 61260-1:2014, Eqs (3)-(4) with G = 10 and b = 3.

    Examples
    --------
    >>> lo, hi = band_edges([1000.0])
    >>> round(float(lo[0]), 2), round(float(hi[0]), 2)
    (891.25, 1122.02)
    """
    c = _check_centres(centres)
    return c * 10.0**-_HALF_BAND, c * 10.0**_HALF_BAND


def nominal_centres(centres: ArrayLike) -> np.ndarray:
    """IEC 61260-1 nominal values (..., 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, ...).

    Parameters
    ----------
    centres : array_like
        Exact base-10 centres ``10^(n/10)`` (relative tolerance 1e-9), each > 0.

    Returns
    -------
    ndarray
        The nominal (labelling) value of each band, in the unit of ``centres``.

    References
    ----------
    IEC 61260-1:2014, Annex E (nominal mid-band frequencies).

    Examples
    --------
    >>> nominal_centres(band_centres(20.0, 50.0)).tolist()
    [20.0, 25.0, 31.5, 40.0, 50.0]
    """
    c = _check_centres(centres)
    n = _band_index(c)
    if not np.allclose(c, 10.0 ** (n / 10.0), rtol=_CENTRE_RTOL, atol=0.0):
        i = int(np.flatnonzero(~np.isclose(c, 10.0 ** (n / 10.0), rtol=_CENTRE_RTOL))[0])
        raise ValueError(
            f"centres[{i}] = {c[i]!r} is not an exact base-10 centre 10^(n/10); "
            "use band_centres(lo, hi)"
        )
    decade, step = np.divmod(n, 10)
    return np.array(_NOMINAL)[step] * 10.0 ** decade.astype(float)


def _check_centres(centres) -> np.ndarray:
    c = v.finite_array("centres", np.atleast_1d(np.asarray(centres, dtype=float)))
    if np.any(c <= 0):
        i = int(np.flatnonzero(c <= 0)[0])
        raise ValueError(f"centres must be > 0; centres[{i}] = {c[i]!r}")
    if c.size > 1:
        ratio = c[1:] / c[:-1]
        # Bands of width 10^(1/10) must not overlap: successive centres at least one band apart.
        if np.any(ratio < 10.0**0.1 * (1.0 - 1e-9)):
            i = int(np.flatnonzero(ratio < 10.0**0.1 * (1.0 - 1e-9))[0])
            raise ValueError(
                "centres must be ascending and at least one one-third-octave apart "
                f"(ratio >= 10^0.1); centres[{i}] = {c[i]!r}, centres[{i + 1}] = {c[i + 1]!r}"
            )
    return c


def _axis_values(
    axis: str, wavenumber: np.ndarray, speed: float | None, semi_length: float | None
) -> np.ndarray:
    """Value of each wavenumber bin (cycles/m) in the banded variable."""
    if axis == "wavelength":
        with np.errstate(divide="ignore"):
            return 1.0 / wavenumber
    if axis == "frequency":
        return speed * wavenumber
    return 2.0 * semi_length * wavenumber


def _check_axis(axis, speed, semi_length) -> tuple[str, float | None, float | None]:
    if not isinstance(axis, str):
        raise TypeError(f"axis must be a str, one of {AXES}, got {type(axis).__name__}")
    if axis not in AXES:
        raise ValueError(f"axis must be one of {AXES}, got {axis!r}")
    if axis == "frequency":
        if speed is None:
            raise ValueError("axis='frequency' needs speed [m/s] > 0 (f = speed / wavelength)")
        speed = v.positive("speed", speed)
    elif speed is not None:
        raise ValueError(f"speed is only used with axis='frequency', got axis={axis!r}")
    if axis == "f_nd":
        if semi_length is None:
            raise ValueError("axis='f_nd' needs semi_length [m] > 0 (f_ND = 2 a / wavelength)")
        semi_length = v.positive("semi_length", semi_length)
    elif semi_length is not None:
        raise ValueError(f"semi_length is only used with axis='f_nd', got axis={axis!r}")
    return axis, speed, semi_length


def _periodogram(r: np.ndarray, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Wavenumbers k / (N dx) [1/m] and one-sided periodogram P_k [m^2], k = 1..N//2."""
    n = r.shape[0]
    spec = np.fft.rfft(r - r.mean(axis=0), axis=0)
    p = 2.0 * np.abs(spec) ** 2 / n**2
    if n % 2 == 0:
        p[-1] *= 0.5  # the Nyquist bin appears once in the two-sided sum
    kappa = np.arange(spec.shape[0]) / (n * dx)
    return kappa[1:], p[1:]


def _resolved_range(n: int, dx: float) -> tuple[float, float]:
    """Lowest and highest bin wavenumber [1/m] of a profile of n samples at spacing dx."""
    return 1.0 / (n * dx), (n // 2) / (n * dx)


def _band_slices(values: np.ndarray, centres: np.ndarray) -> list[np.ndarray]:
    """Indices of the bins whose value lies in [lower, upper) of each band."""
    lower, upper = band_edges(centres)
    return [
        np.flatnonzero((values >= lo) & (values < hi)) for lo, hi in zip(lower, upper, strict=True)
    ]


def _default_centres(
    axis: str, n: int, dx: float, speed: float | None, semi_length: float | None
) -> np.ndarray:
    """Bands wholly inside the resolved wavenumber range that hold at least one bin."""
    k_lo, k_hi = _resolved_range(n, dx)
    ends = _axis_values(axis, np.array([k_lo, k_hi]), speed, semi_length)
    lo, hi = float(ends.min()), float(ends.max())
    # Bands n whose edges 10^((n -+ 1/2) / 10) both lie within [lo, hi] (1e-9 for round-off).
    n_lo = math.ceil(10.0 * math.log10(lo) + 0.5 - 1e-9)
    n_hi = math.floor(10.0 * math.log10(hi) - 0.5 + 1e-9)
    if n_hi < n_lo:
        return np.empty(0)
    c = 10.0 ** (np.arange(n_lo, n_hi + 1) / 10.0)
    kappa = np.arange(1, n // 2 + 1) / (n * dx)
    vals = _axis_values(axis, kappa, speed, semi_length)
    keep = np.array([s.size > 0 for s in _band_slices(vals, c)])
    return c[keep]


def _level(ms: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(ms / REFERENCE_ROUGHNESS**2)


def band_mean_squares(
    x: ArrayLike,
    r: ArrayLike,
    *,
    axis: str = "wavelength",
    speed: float | None = None,
    semi_length: float | None = None,
    centres: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Band mean squares [m^2] of a profile; see :func:`band_levels` for the parameters.

    Returns
    -------
    centres : ndarray
        Band centres in the chosen variable, ascending.
    mean_square : ndarray
        Mean square of the profile in each band [m^2].

    Examples
    --------
    >>> x = np.arange(1000) * 1e-3                 # 1 m at 1 mm
    >>> r = 1e-5 * np.cos(2 * np.pi * x / 0.1)     # 10 cycles of 100 mm
    >>> c, ms = band_mean_squares(x, r, centres=[0.1])
    >>> round(float(ms[0]) / (1e-5**2 / 2), 12)
    1.0
    """
    x, r, dx = v.profile(x, r)
    axis, speed, semi_length = _check_axis(axis, speed, semi_length)
    n = x.size
    if n < 4:
        raise ValueError(f"x needs at least 4 samples for a band analysis, got {n}")
    kappa, p = _periodogram(r, dx)
    vals = _axis_values(axis, kappa, speed, semi_length)
    if centres is None:
        c = _default_centres(axis, n, dx, speed, semi_length)
        if c.size == 0:
            raise ValueError(
                f"the profile (length {n * dx:.4g} m, dx = {dx:.4g} m) resolves no complete "
                "one-third-octave band: use a longer profile"
            )
    else:
        c = _check_centres(centres)
    slices = _band_slices(vals, c)
    empty = [i for i, s in enumerate(slices) if s.size == 0]
    if empty:
        i = empty[0]
        k_lo, k_hi = _resolved_range(n, dx)
        ends = np.sort(_axis_values(axis, np.array([k_lo, k_hi]), speed, semi_length))
        raise ValueError(
            f"band centred at {c[i]:.6g} ({axis}) holds no Fourier bin of the profile "
            f"(length {n * dx:.4g} m, dx = {dx:.4g} m resolve {axis} from {ends[0]:.4g} to "
            f"{ends[1]:.4g}): drop it, or lengthen / refine the profile"
        )
    ms = np.array([p[s].sum() for s in slices])
    return c, ms


def band_levels(
    x: ArrayLike,
    r: ArrayLike,
    *,
    axis: str = "wavelength",
    speed: float | None = None,
    semi_length: float | None = None,
    centres: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave band levels of a roughness profile [dB re 1 um].

    The profile is Fourier transformed over its whole length (mean removed, no
    window; see the module notes), and the one-sided periodogram is summed over
    the bins in each band.

    Parameters
    ----------
    x : array_like
        Uniform ascending grid [m], at least 4 samples.
    r : array_like
        Roughness (or equivalent roughness) on ``x`` [m], finite, 1-D.
    axis : {"wavelength", "frequency", "f_nd"}
        Variable the bands are centred in: wavelength [m], frequency f = speed /
        wavelength [Hz], or f_ND = 2 semi_length / wavelength.
    speed : float or None
        Train speed V [m/s] > 0; required for, and only for, ``axis="frequency"``.
    semi_length : float or None
        Nominal Hertz semi-length a [m] > 0; required for, and only for, ``axis="f_nd"``.
    centres : array_like or None
        Band centres in the chosen variable, ascending, at least one band apart
        (normally :func:`band_centres`); each band must hold at least one Fourier
        bin. None chooses every base-10 band wholly inside the wavenumbers the
        profile resolves (from 1 / (N dx) to the Nyquist wavenumber 1 / (2 dx))
        that holds at least one bin.

    Returns
    -------
    centres : ndarray
        Band centres in the chosen variable, ascending.
    level : ndarray
        Band level [dB re 1 um] (``-inf`` for a band with no energy).

    Raises
    ------
    ValueError
        Bad grid or profile, unknown axis, missing or extra ``speed``/``semi_length``,
        a band with no Fourier bin.

    References
    ----------
    IEC 61260-1:2014 (bands); EN ISO 3095:2013 (dB re 1 um); seed paper, section 5.2.

    Examples
    --------
    A cosine of amplitude 10 um lands in its band with level 20 log10(10 / sqrt 2) dB:

    >>> import math
    >>> x = np.arange(1000) * 1e-3
    >>> r = 10e-6 * np.cos(2 * np.pi * x / 0.1)
    >>> c, level = band_levels(x, r, centres=[0.1])
    >>> round(float(level[0]), 3), round(20 * math.log10(10 / math.sqrt(2)), 3)
    (16.99, 16.99)
    """
    c, ms = band_mean_squares(
        x, r, axis=axis, speed=speed, semi_length=semi_length, centres=centres
    )
    return c, _level(ms)


def _sub_grid(x: np.ndarray, dx: float, positions) -> tuple[int, int, int]:
    """Start index, step and count of ``positions`` as a uniform sub-grid of ``x``."""
    p = v.finite_array("positions", positions)
    if p.size < 4:
        raise ValueError(f"positions needs at least 4 values for a band analysis, got {p.size}")
    idx_f = (p - x[0]) / dx
    idx = np.rint(idx_f).astype(np.int64)
    if np.any(np.abs(idx_f - idx) > 1e-6) or idx[0] < 0 or idx[-1] >= x.size:
        i = int(np.flatnonzero((np.abs(idx_f - idx) > 1e-6) | (idx < 0) | (idx >= x.size))[0])
        raise ValueError(
            f"positions must be samples of x; positions[{i}] = {p[i]!r} m is not "
            f"(x from {x[0]:.6g} to {x[-1]:.6g} m, dx = {dx:.6g} m)"
        )
    step = np.diff(idx)
    if np.any(step <= 0) or np.any(step != step[0]):
        raise ValueError(
            "positions must be a uniform ascending sub-grid of x (constant whole number of "
            f"samples apart); got steps from {int(step.min())} to {int(step.max())} samples"
        )
    return int(idx[0]), int(step[0]), int(p.size)


def filter_effect(
    x: ArrayLike,
    r: ArrayLike,
    q: ArrayLike,
    *,
    positions: ArrayLike | None = None,
    axis: str = "wavelength",
    speed: float | None = None,
    semi_length: float | None = None,
    centres: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Filter effect L_q - L_r [dB] of a model output q against its input r, in bands.

    Both band spectra are computed over the same span and the same Fourier bins
    (README, Definitions: "Filter effect": the band level of q minus the band level of r,
    from their Fourier transforms over the whole profile).

    Parameters
    ----------
    x : array_like
        Uniform ascending grid of the input profile [m].
    r : array_like
        Input roughness on ``x`` [m], 1-D.
    q : array_like
        Model output [m] (equivalent roughness, or (F - P0)/K), 1-D: either on
        ``x`` (``len(q) == len(x)``, ``positions=None``) or at ``positions``.
    positions : array_like or None
        Wheel-centre positions of ``q`` [m]: a uniform ascending sub-grid of
        ``x`` (samples of ``x``, a constant number m >= 1 of samples apart), at
        least 4 of them. The input is then taken over the same span: the
        ``m len(q)`` samples of ``r`` starting at ``positions[0]`` (period
        ``len(q) m dx``, the period of q's transform), so both transforms share their
        bins up to q's Nyquist wavenumber.
    axis, speed, semi_length, centres
        As in :func:`band_levels`; the default centres are the bands the span of
        ``q`` resolves.

    Returns
    -------
    centres : ndarray
        Band centres in the chosen variable, ascending.
    effect : ndarray
        L_q - L_r [dB] per band (``nan`` where the input has no energy in a band).

    References
    ----------
    Seed paper, section 5.2 and Fig. 8; README, Definitions: "Filter effect".

    Examples
    --------
    Halving a profile lowers every band by 20 log10(2) = 6.02 dB:

    >>> x = np.arange(2000) * 1e-3
    >>> r = 1e-5 * np.cos(2 * np.pi * x / 0.05) + 2e-5 * np.cos(2 * np.pi * x / 0.2)
    >>> c, d = filter_effect(x, r, 0.5 * r, centres=[0.05, 0.2])
    >>> np.round(d, 2).tolist()
    [-6.02, -6.02]
    """
    x, r, dx = v.profile(x, r)
    q = v.finite_array("q", q)
    if positions is None:
        if q.size != x.size:
            raise ValueError(
                f"q must have the length of x ({x.size}) when positions is None, got {q.size}; "
                "pass positions=... for q at a sub-grid of wheel-centre positions"
            )
        r_span, x_span = r, x
        q_grid = x
    else:
        p = v.finite_array("positions", positions)
        if p.size != q.size:
            raise ValueError(
                f"q and positions must have the same length, got {q.size} and {p.size}"
            )
        i0, m, nq = _sub_grid(x, dx, p)
        if i0 + m * nq > x.size:
            raise ValueError(
                f"the input r does not extend over the span of q: q at {nq} positions "
                f"{m} samples apart from x[{i0}] needs samples up to x[{i0 + m * nq - 1}], "
                f"but x has {x.size}; drop the last position(s)"
            )
        r_span = r[i0 : i0 + m * nq]
        x_span = x[i0 : i0 + m * nq]
        q_grid = x[i0 : i0 + m * nq : m]
    kw = dict(axis=axis, speed=speed, semi_length=semi_length)
    c, ms_q = band_mean_squares(q_grid, q, centres=centres, **kw)
    _, ms_r = band_mean_squares(x_span, r_span, centres=c, **kw)
    with np.errstate(divide="ignore", invalid="ignore"):
        effect = np.where(ms_r > 0, _level(ms_q) - _level(ms_r), np.nan)
    return c, effect


def smooth_filter(
    f: ArrayLike, H: ArrayLike, centres: ArrayLike | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Smooth a densely sampled filter curve |H|(f) into one-third-octave bands [dB].

    In each band the mean of |H|^2 over the band, ``(1 / (f_hi - f_lo))
    int_{f_lo}^{f_hi} |H|^2 df`` (trapezoidal rule on the samples, |H|^2 linearly
    interpolated at the band edges), is converted to ``10 log10`` (README, Definitions). The
    average is uniform in ``f``, i.e. it is the band level change that a
    roughness with constant spectral density within the band would see.

    Parameters
    ----------
    f : array_like
        Banded variable (f_ND, frequency [Hz] or wavelength [m]) of the samples,
        strictly increasing, > 0, at least 2 values.
    H : array_like
        Filter curve at ``f`` (|H| or a signed/complex H; only |H|^2 is used),
        finite, same length as ``f``.
    centres : array_like or None
        Band centres in the unit of ``f``; each band must lie within [f[0], f[-1]]
        and hold at least 2 samples. None: every base-10 band inside that range
        with at least 2 samples.

    Returns
    -------
    centres : ndarray
        Band centres, ascending.
    level : ndarray
        10 log10(band mean of |H|^2) [dB] (``-inf`` where |H| is zero on the whole band).

    References
    ----------
    README, Definitions: "Filter effect"; seed paper, Fig. 6 (curves smoothed into bands).

    Examples
    --------
    A constant |H| = 0.5 gives -6.02 dB in every band:

    >>> c, level = smooth_filter(np.linspace(0.1, 10.0, 2000), np.full(2000, 0.5))
    >>> len(c), np.round(level[[0, -1]], 2).tolist()
    (19, [-6.02, -6.02])
    """
    f = v.finite_array("f", f)
    Hc = np.asarray(H)
    if np.iscomplexobj(Hc):
        if not np.all(np.isfinite(Hc)):
            raise ValueError("H must be finite")
        h2 = np.abs(Hc) ** 2
    else:
        h2 = v.finite_array("H", Hc) ** 2
    if h2.ndim != 1:
        raise ValueError(f"H must be 1-D, got shape {h2.shape}")
    if h2.size != f.size:
        raise ValueError(f"f and H must have the same length, got {f.size} and {h2.size}")
    if f.size < 2:
        raise ValueError(f"f needs at least 2 samples, got {f.size}")
    if np.any(f <= 0):
        raise ValueError(f"f must be > 0; f[0] = {f[0]!r}")
    if not np.all(np.diff(f) > 0):
        i = int(np.flatnonzero(np.diff(f) <= 0)[0])
        raise ValueError(f"f must be strictly increasing; f[{i + 1}] = {f[i + 1]!r} <= f[{i}]")
    if centres is None:
        c = band_centres(f[0] * 10.0**_HALF_BAND, f[-1] * 10.0**-_HALF_BAND)
        if c.size:
            lo, hi = band_edges(c)
            inside = np.array(
                [np.count_nonzero((f >= a) & (f < b)) for a, b in zip(lo, hi, strict=True)]
            )
            c = c[inside >= 2]
        if c.size == 0:
            raise ValueError(
                f"f from {f[0]:.4g} to {f[-1]:.4g} covers no complete one-third-octave band "
                "with 2 samples: sample a wider range more densely"
            )
    else:
        c = _check_centres(centres)
    lo, hi = band_edges(c)
    out = np.empty(c.size)
    for i, (a, b) in enumerate(zip(lo, hi, strict=True)):
        if a < f[0] * (1 - 1e-12) or b > f[-1] * (1 + 1e-12):
            raise ValueError(
                f"band centred at {c[i]:.6g} (edges {a:.6g}..{b:.6g}) is not inside the "
                f"sampled range f = {f[0]:.6g}..{f[-1]:.6g}"
            )
        inner = (f > a) & (f < b)
        if np.count_nonzero(inner) < 2:
            raise ValueError(
                f"band centred at {c[i]:.6g} holds fewer than 2 samples of f: sample densely"
            )
        fs = np.concatenate(([a], f[inner], [b]))
        hs = np.concatenate(([np.interp(a, f, h2)], h2[inner], [np.interp(b, f, h2)]))
        out[i] = np.trapezoid(hs, fs) / (b - a)
    with np.errstate(divide="ignore"):
        return c, 10.0 * np.log10(out)


def cosine_filter_effect(
    q_peak: ArrayLike, q_trough: ArrayLike, amplitude: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Filter effect of a cosine roughness from q on a peak and on a trough.

    ``H = (q_peak - q_trough) / (2 A)`` and ``20 log10 |H|`` (README, Definitions; seed Fig. 5).

    Parameters
    ----------
    q_peak, q_trough : float or array_like
        Equivalent roughness [m] with the wheel centred on a peak and on a trough
        (broadcast together), finite.
    amplitude : float or array_like
        Cosine amplitude A [m], > 0.

    Returns
    -------
    H : ndarray
        Filter effect (dimensionless).
    level : ndarray
        20 log10 |H| [dB] (``-inf`` where H = 0).

    References
    ----------
    README, Definitions: "Filter effect"; seed paper, section 5.1 and Fig. 5.

    Examples
    --------
    >>> H, level = cosine_filter_effect(5e-6, -5e-6, 10e-6)
    >>> float(H), round(float(level), 6)
    (0.5, -6.0206)
    """
    qp = v.finite_array("q_peak", q_peak, ndim=None)
    qt = v.finite_array("q_trough", q_trough, ndim=None)
    a = v.finite_array("amplitude", amplitude, ndim=None)
    if np.any(a <= 0):
        raise ValueError(f"amplitude [m] must be > 0, got {a.min()!r}")
    try:
        h = (qp - qt) / (2.0 * a)
    except ValueError as exc:
        raise ValueError(f"q_peak, q_trough and amplitude must broadcast: {exc}") from None
    with np.errstate(divide="ignore"):
        return h, 20.0 * np.log10(np.abs(h))
