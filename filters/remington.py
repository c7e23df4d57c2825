"""Remington's analytical contact filter (seed section 3.2, Eq. 14).

For a circular contact patch of radius a the filter weighting of the roughness
amplitude at wavenumber k = 2 pi / lambda is

    |H(k)|^2 = (4 / alpha) (1 / (ka)^2) int_0^{atan alpha} J1^2(ka sec psi) dpsi.   (Eq. 14)

What alpha means
----------------
``2 J1(kappa a) / (kappa a)`` is the transfer function of a *uniform average
over a disc* of radius a for a plane-wave roughness of wavevector
(k, k_y), kappa = sqrt(k^2 + k_y^2) = k sec psi, tan psi = k_y / k. Remington
assumes that the roughness at longitudinal wavenumber k has its lateral
wavenumbers spread uniformly over |k_y| <= alpha k. Averaging the disc's
|transfer|^2 over that spread (k_y = k tan psi) gives exactly Eq. (14):

    |H|^2 = (1 / (alpha k)) int_0^{alpha k} [2 J1(a kappa) / (a kappa)]^2 dk_y,
    kappa = sqrt(k^2 + k_y^2).

So alpha is the ratio of the lateral to the longitudinal wavenumber bandwidth of
the roughness, a measure of how *poorly* the roughness is correlated across the
contact width (lateral correlation length ~ 1 / (alpha k)). As alpha -> 0 the
roughness is perfectly correlated across the width (line roughness) and
|H| -> 2 |J1(ka)| / (ka), the disc average of a line roughness. As ka -> 0,
|H| -> 1 for every alpha.

Default alpha = 0.1. The project's line roughness is uniform across the width
(README, Definitions), i.e. highly correlated, which calls for a small alpha; the seed
uses 0.1 for its Fig. 3 ("corresponding to high correlation across the contact
width"), and its comparisons (Fig. 6) are with that curve, so the default keeps
those results reproducible. Remington's paper gives no value (seed section 3.2).
The average spans ka (sqrt(1 + alpha^2) - 1) ~ ka alpha^2 / 2 of the Bessel
argument: while that is well below pi (at alpha = 0.1, ka << 600, f_ND << 200)
the curve follows 2 |J1(ka)| / (ka) with its zeros filled in; beyond, it tends
to the average of J1^2 over its oscillations.

Quadrature
----------
With ``u = ka cosh s`` (so sec psi = cosh s, tan psi = sinh s, d psi = ds / cosh s)

    |H|^2 = (4 / alpha) int_0^{asinh alpha} (J1(u) / u)^2 cosh s ds,

whose integrand is smooth (no end-point singularity). The range is split into
panels of at most pi in u (about one oscillation of J1^2, whose asymptotic period
is pi) and at most 0.5 in s, and each panel is integrated by 20-point
Gauss-Legendre. Against adaptive Gauss-Kronrod quadrature of Eq. (14) in psi
(scipy.integrate.quad, epsrel 1e-13) the relative error was below 3e-14 for ka
from 0.5 to 1000 and alpha from 0.1 to 100 (2e-11 next to a zero of J1 at
alpha = 1e-3, ka = 3.8317, where |H| ~ 1e-6); the tests check it against fine
composite Simpson rules of Eq. (14) in psi and of its k_y form (1e-8, 1e-11). The cost
per wavenumber grows like ka (sqrt(1 + alpha^2) - 1) / pi panels.

Range of alpha: 0 < alpha <= 100 (:data:`MAX_ALPHA`), the range the quadrature is
verified over; a call whose quadrature would need more than 1.5e8 Gauss nodes (about a
minute; :data:`MAX_NODES_TOTAL`), or more than 4e6 for one wavenumber, is refused before
any work (ValueError naming alpha), instead of running out of memory: at the default
alpha = 0.1 a 2^20-sample profile needs 6.3e7.

Remington's |H| is a magnitude (an energy weighting of the amplitude); it defines
no phase. :func:`apply` therefore uses it as a zero-phase real gain: band levels
of the output are exact, but beyond the first zero of J1 (ka > 3.83) the sign of
the response differs from a true disc average.

The model is linear, so both questions reduce to the transfer function:
q = the filtered roughness (q follows r at long wavelength, the README's Definitions), and the
blocked force is F = max(0, P0 + K q): where P0 + K q <= 0 the linear spring would pull,
so the wheel held at delta0 has lost contact and F = 0 exactly (the loss of contact of a
linear filter, as the window's; :mod:`filters.models`).

References
----------
Seed paper, section 3.2, Eq. (14) and Fig. 3. P. J. Remington, "Wheel/rail rolling
noise, I: Theoretical analysis", J. Acoust. Soc. Am. 81 (1987) 1805-1823.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import fft as sfft
from scipy import special
from scipy.interpolate import CubicSpline

from . import _lines
from . import _validate as v
from ._calls import same_call_as
from .scene import Scene

__all__ = [
    "GEOMETRIC_LIFT_MISSED",
    "DEFAULT_ALPHA",
    "MAX_ALPHA",
    "Options",
    "transfer",
    "transfer_ka",
    "apply",
    "equivalent_roughness",
    "blocked_force",
]

#: Fraction of the wheel's geometric lift the model misses (a linear filter of r under the
#: wheel centre, as the window: all of R s^2 / 2 on a slope s, 33 um on the dipped joint's
#: slopes against the FE); read by :mod:`validation.select`.
GEOMETRIC_LIFT_MISSED = 1.0

#: Default lateral decorrelation parameter (seed Fig. 3); see the module notes.
DEFAULT_ALPHA = 0.1

_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)
_MAX_DS = 0.5
_MAX_NODES = 4_000_000  # nodes evaluated at once (memory ~ 100 MB of temporaries)
#: Largest alpha: the quadrature is verified up to it (module notes, tests).
MAX_ALPHA = 100.0
#: Most Gauss nodes of one call (~ 2.4e6 nodes/s on one core: about a minute).
MAX_NODES_TOTAL = 150_000_000
_MAX_NODES_ONE = 4_000_000  # nodes of one wavenumber (its panels are built at once)


def _acosh1p(e: np.ndarray) -> np.ndarray:
    """acosh(1 + e), accurate for small e >= 0."""
    return np.log1p(e + np.sqrt(e * (2.0 + e)))


def _h2(z: np.ndarray, alpha: float) -> np.ndarray:
    """|H|^2 of Eq. (14) at ka = z > 0 (1-D array), by panelled Gauss-Legendre."""
    c1 = alpha * alpha / (math.sqrt(1.0 + alpha * alpha) + 1.0)  # sqrt(1 + alpha^2) - 1
    s_end = math.asinh(alpha)
    out = np.empty(z.size)
    n_u = np.maximum(1, np.ceil(z * c1 / math.pi)).astype(np.int64)
    # Chunk the wavenumbers so that about _MAX_NODES nodes at most are built at once.
    cum = np.cumsum(n_u + math.ceil(s_end / _MAX_DS) + 1)
    budget = _MAX_NODES // _GL_X.size
    cuts = np.searchsorted(cum, np.arange(budget, cum[-1], budget), side="right")
    edges = np.unique(np.concatenate(([0], cuts, [z.size])))
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        if hi > lo:
            out[lo:hi] = _h2_chunk(z[lo:hi], n_u[lo:hi], c1, s_end, alpha)
    return out


def _h2_chunk(z, n, c1, s_end, alpha) -> np.ndarray:
    nz = z.size
    owner = np.repeat(np.arange(nz), n)
    start = np.repeat(np.cumsum(n) - n, n)
    j = np.arange(owner.size) - start
    nn = n[owner]
    s_a = _acosh1p(j / nn * c1)
    s_b = np.where(j + 1 == nn, s_end, _acosh1p((j + 1) / nn * c1))
    m = np.maximum(1, np.ceil((s_b - s_a) / _MAX_DS)).astype(np.int64)
    owner2 = np.repeat(owner, m)
    first = np.repeat(np.cumsum(m) - m, m)
    jj = np.arange(owner2.size) - first
    width = np.repeat((s_b - s_a) / m, m)
    a = np.repeat(s_a, m) + jj * width
    half = 0.5 * width
    s = (a + half)[:, None] + half[:, None] * _GL_X[None, :]
    ch = np.cosh(s)
    u = z[owner2][:, None] * ch
    f = (special.j1(u) / u) ** 2 * ch
    panel = half * (f @ _GL_W)
    integral = np.bincount(owner2, weights=panel, minlength=nz)
    return (4.0 / alpha) * integral


def _check_alpha(alpha) -> float:
    a = v.positive("alpha", alpha)
    if a > MAX_ALPHA:
        raise ValueError(
            f"alpha must be in (0, {MAX_ALPHA:g}] (the range the quadrature is verified over; "
            f"its cost grows as ka alpha), got {a!r}"
        )
    return a


def _check_budget(z: np.ndarray, alpha: float) -> None:
    """Refuse, before any work, a quadrature of more than :data:`MAX_NODES_TOTAL` nodes
    (or of more than ``_MAX_NODES`` for one wavenumber, which cannot be chunked)."""
    c1 = alpha * alpha / (math.sqrt(1.0 + alpha * alpha) + 1.0)
    per_s = math.ceil(math.asinh(alpha) / _MAX_DS) + 1
    n_u = np.maximum(1.0, np.ceil(z * c1 / math.pi))
    nodes = float(np.sum(n_u + per_s)) * _GL_X.size
    worst = (float(n_u.max()) + per_s) * _GL_X.size
    if nodes > MAX_NODES_TOTAL or worst > _MAX_NODES_ONE:
        raise ValueError(
            f"alpha = {alpha:g} with ka up to {float(z.max()):.4g} ({z.size} wavenumbers) "
            f"needs {nodes:.3g} quadrature nodes of Eq. 14 (the cost grows as ka alpha); at "
            f"most {MAX_NODES_TOTAL:.1e} in all and {_MAX_NODES_ONE:.0e} for one wavenumber: "
            "lower alpha, or the largest ka (longer wavelengths, coarser sampling, a "
            "shorter profile)"
        )


def transfer_ka(ka: ArrayLike, *, alpha: float = DEFAULT_ALPHA) -> np.ndarray:
    """Remington's |H| (Eq. 14) as a function of the dimensionless wavenumber ka.

    Parameters
    ----------
    ka : float or array_like
        k a = 2 pi a / lambda = pi f_ND (dimensionless), finite, >= 0 (ka = 0 gives 1).
    alpha : float
        Lateral decorrelation parameter, 0 < alpha <= 100 (:data:`MAX_ALPHA`; module
        notes; default 0.1, seed Fig. 3).

    Returns
    -------
    ndarray
        |H| (dimensionless, in [0, 1]), the shape of ``ka``.

    References
    ----------
    Seed paper, Eq. (14); Remington (1987).

    Examples
    --------
    Long wavelengths pass unchanged; small alpha approaches 2 J1(ka) / (ka):

    >>> round(float(transfer_ka(1e-6)), 12)
    1.0
    >>> from scipy.special import j1
    >>> round(float(transfer_ka(2.0, alpha=1e-4)), 6), round(float(2 * j1(2.0) / 2.0), 6)
    (0.576725, 0.576725)
    """
    alpha = _check_alpha(alpha)
    z = v.finite_array("ka", ka, ndim=None)
    if np.any(z < 0):
        raise ValueError(f"ka must be >= 0, got {z.min()!r}")
    flat = z.ravel()
    h2 = np.ones(flat.size)
    pos = flat > 0
    if pos.any():
        _check_budget(flat[pos], alpha)
        h2[pos] = _h2(flat[pos], alpha)
    return np.sqrt(h2).reshape(z.shape)


def transfer(scene: Scene, wavelength: ArrayLike, *, alpha: float = DEFAULT_ALPHA) -> np.ndarray:
    """Remington's analytical filter |H(k)| at roughness wavelength lambda (Eq. 14).

    Parameters
    ----------
    scene : Scene
        The wheel/rail scene; its Hertz semi-length a [m] is the radius of the
        contact circle (for an elliptical contact, the rolling-direction semi-axis).
    wavelength : float or array_like
        Roughness wavelength lambda [m], finite, > 0.
    alpha : float
        Lateral decorrelation parameter, 0 < alpha <= 100 (:data:`MAX_ALPHA`; module
        notes; default 0.1, seed Fig. 3).

    Returns
    -------
    ndarray
        |H| (dimensionless), the shape of ``wavelength``.

    References
    ----------
    Seed paper, section 3.2, Eq. (14) and Fig. 3; Remington (1987).

    Examples
    --------
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> round(float(transfer(s, 10.0)), 5)                  # 10 m >> a = 5.3 mm
    1.0
    >>> round(float(transfer(s, 2 * s.semi_length)), 4)     # f_ND = 1
    0.1796
    """
    scene = v.scene(scene)
    alpha = _check_alpha(alpha)
    lam = v.finite_array("wavelength", wavelength, ndim=None)
    if np.any(lam <= 0):
        raise ValueError(f"wavelength must be > 0 [m], got {lam.min()!r}")
    return transfer_ka(2.0 * math.pi * scene.semi_length / lam, alpha=alpha)


def _check_r(x, r) -> tuple[np.ndarray, np.ndarray, float]:
    x, dx = v.uniform_grid("x", x)
    r = v.finite_array("r", r, ndim=None)
    if r.ndim not in (1, 2):
        raise ValueError(f"r must be 1-D or 2-D (len(x), n_lines), got shape {r.shape}")
    if r.shape[0] != x.size:
        raise ValueError(f"x and r must have the same length, got {x.size} and {r.shape[0]}")
    return x, r, dx


def apply(
    scene: Scene,
    x: ArrayLike,
    r: ArrayLike,
    *,
    alpha: float = DEFAULT_ALPHA,
    extension: str = "edge",
) -> np.ndarray:
    """Filter a roughness profile with Remington's |H| in the wavenumber domain.

    The profile is padded to at least twice its length (next fast FFT size), so that
    the response of one end cannot wrap around onto the other end, transformed,
    multiplied by |H(k)| bin by bin (zero phase; |H(0)| = 1 keeps the mean),
    transformed back and cropped. What lies beyond the ends is unknown; the
    padding decides it (``extension``):

    ``"edge"`` (default)
        each end value continues, constant, over half of the padding (the jump
        between the two end values lies in the middle of the padding, half a
        profile length from either end). No step at the ends: a dipped joint, flat
        beyond its dip, is filtered as if the rail continued flat.
    ``"zero"``
        the mean is removed and zeros are appended (the classic zero padding),
        i.e. the profile continues at its mean level: a step at each end where the
        end value differs from the mean.
    ``"periodic"``
        no padding: the profile is one period of a periodic roughness (e.g.
        :func:`filters.roughness.random_from_spectrum` output); the output's Fourier
        bins are then exactly |H(k)| times the input's.

    Near the ends the output depends on that choice. For a unit cosine with the
    default alpha and a = 5.3 mm, the largest deviation from |H| cos over the
    positions at least d from the ends was (``"edge"`` / ``"zero"``): wavelength
    3a: 9e-3 / 2e-2 at d = a, 6e-4 / 1.6e-3 at d = 5a; wavelength 0.3 m: 5e-5 /
    1.6e-2 at d = a.

    Parameters
    ----------
    scene : Scene
        Scene; a = ``scene.semi_length`` [m].
    x : array_like
        Uniform ascending grid [m], at least 20 samples per contact length 2a.
    r : array_like
        Roughness [m], finite; 1-D (``len(x)``) or 2-D (``len(x), n_lines``), each
        column filtered independently.
    alpha : float
        Lateral decorrelation parameter, 0 < alpha <= 100 (:data:`MAX_ALPHA`; default
        0.1, seed Fig. 3).
    extension : {"edge", "zero", "periodic"}
        How the profile is continued beyond its ends (see above).

    Returns
    -------
    ndarray
        Filtered roughness [m], the shape of ``r``.

    Raises
    ------
    ResolutionError
        Fewer than 20 samples per contact length.

    References
    ----------
    Seed paper, Eq. (14); Remington (1987).

    Examples
    --------
    A cosine of 20 contact lengths passes almost unchanged:

    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> lam = 40 * s.semi_length
    >>> x = np.arange(8000) * lam / 800                      # 10 periods, 800 samples each
    >>> q = apply(s, x, 1e-5 * np.cos(2 * np.pi * x / lam), extension="periodic")
    >>> round(float(q[0]) / 1e-5, 6) == round(float(transfer(s, lam)), 6)
    True
    """
    scene = v.scene(scene)
    alpha = _check_alpha(alpha)
    x, r, dx = _check_r(x, r)
    v.roughness_scale(scene, r)
    extension = _check_extension(extension)
    a = scene.semi_length
    v.sampling(dx, a)
    n = x.size
    if extension == "periodic":
        nfft, offset, padded = n, 0.0, r
    else:
        nfft = sfft.next_fast_len(2 * n, real=True)
        pad = nfft - n
        if extension == "zero":
            offset = r.mean(axis=0)
            padded = np.concatenate((r - offset, np.zeros((pad,) + r.shape[1:])), axis=0)
        else:
            offset = 0.0
            h = pad // 2
            padded = np.concatenate(
                (r, np.repeat(r[-1:], h, axis=0), np.repeat(r[:1], pad - h, axis=0)), axis=0
            )
    spec = sfft.rfft(padded, axis=0)
    ka = 2.0 * math.pi * a * np.arange(spec.shape[0]) / (nfft * dx)
    gain = transfer_ka(ka, alpha=alpha)
    if r.ndim == 2:
        gain = gain[:, None]
    q = sfft.irfft(spec * gain, n=nfft, axis=0)[:n]
    return q + offset


_EXTENSIONS = ("edge", "zero", "periodic")


def _check_extension(extension) -> str:
    return v.choice("extension", extension, _EXTENSIONS)


@dataclass(frozen=True)
class Options:
    """Keyword options of :func:`equivalent_roughness` and :func:`blocked_force`.

    Attributes
    ----------
    alpha : float, default 0.1
        Lateral decorrelation parameter, 0 < alpha <= 100 (:data:`DEFAULT_ALPHA`, seed
        Fig. 3; :data:`MAX_ALPHA`).
    extension : {"edge", "zero", "periodic"}, default "edge"
        How the profile is continued beyond its ends (:func:`apply`).

    Examples
    --------
    >>> Options(alpha=1)
    Options(alpha=1.0, extension='edge')
    """

    alpha: float = DEFAULT_ALPHA
    extension: str = "edge"

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", _check_alpha(self.alpha))
        _check_extension(self.extension)


def _line(scene: Scene, r: np.ndarray, lateral) -> np.ndarray:
    if lateral is None:
        if r.ndim != 1:
            raise ValueError(
                f"r must be 1-D for line roughness (got shape {r.shape}); pass lateral=..."
            )
        return r
    if r.ndim != 2:
        raise ValueError(f"r must be 2-D (len(x), len(lateral)), got shape {r.shape}")
    return _lines.centre_line(scene, r, lateral)


def equivalent_roughness(
    scene: Scene,
    x: ArrayLike,
    r: ArrayLike,
    *,
    positions: ArrayLike | None = None,
    lateral: ArrayLike | None = None,
    alpha: float = DEFAULT_ALPHA,
    extension: str = "edge",
) -> np.ndarray:
    """Equivalent roughness q(x_c) [m] at constant load from Remington's filter.

    q = delta0 - delta(x_c): the model is linear, so q is the roughness filtered by
    |H| (:func:`apply`), and q follows r at long wavelength (README, Definitions).

    Parameters
    ----------
    scene : Scene
        Scene; a = ``scene.semi_length`` [m].
    x : array_like
        Uniform ascending grid [m], at least 20 samples per contact length 2a.
    r : array_like
        Roughness [m], positive for an asperity; 1-D, or 2-D (``len(x), len(lateral)``).
    positions : array_like or None
        Wheel-centre positions x_c [m], each at least a from the ends of ``x``.
        None: every sample at least a from the ends. Positions on samples of ``x``
        take the filtered value there; others are interpolated by a cubic spline
        of the filtered profile (relative error ~ (k dx)^4 / 384, below 3e-5 for
        components at wavelengths >= 2a with 20 samples per 2a).
    lateral : array_like or None
        Lateral positions of the columns of a 2-D ``r`` [m]; Remington's filter is a
        line model with alpha standing for the lateral decorrelation, so the line
        nearest y = 0 is used (filters.models convention).
    alpha : float
        Lateral decorrelation parameter, 0 < alpha <= 100 (:data:`MAX_ALPHA`; default
        0.1, seed Fig. 3).
    extension : {"edge", "zero", "periodic"}
        How the profile is continued beyond its ends (see :func:`apply`); positions
        within a few contact lengths of the ends depend on it.

    Returns
    -------
    ndarray
        q [m] at each position.

    References
    ----------
    Seed paper, section 3.2, Eq. (14); README, Definitions: "Roughness and the two questions".

    Examples
    --------
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, approach=40e-6)
    >>> x = np.arange(2000) * 1e-4
    >>> q = equivalent_roughness(s, x, np.full(x.size, 5e-6))  # a constant offset passes
    >>> bool(np.allclose(q, 5e-6, rtol=1e-12, atol=0))
    True
    """
    scene = v.scene(scene)
    alpha = _check_alpha(alpha)
    x, r_all, dx = _check_r(x, r)
    line = v.roughness_scale(scene, _line(scene, r_all, lateral))
    a = scene.semi_length
    v.sampling(dx, a)
    if positions is None:
        tol = 1e-9 * dx
        keep = (x >= x[0] + a - tol) & (x <= x[-1] - a + tol)
        if not keep.any():
            v.positions(np.array([x[0]]), x, a)  # raises "profile too short"
        q_full = apply(scene, x, line, alpha=alpha, extension=extension)
        return q_full[keep]
    p = v.positions(positions, x, a)
    q_full = apply(scene, x, line, alpha=alpha, extension=extension)
    idx_f = (p - x[0]) / dx
    idx = np.rint(idx_f).astype(np.int64)
    on = np.abs(idx_f - idx) <= 1e-9
    out = np.empty(p.size)
    out[on] = q_full[np.clip(idx[on], 0, x.size - 1)]
    if not on.all():
        out[~on] = CubicSpline(x, q_full)(p[~on])
    return out


@same_call_as(equivalent_roughness)
def blocked_force(scene: Scene, x: ArrayLike, r: ArrayLike, **keywords) -> np.ndarray:
    """Blocked force F(x_c) [N] at the nominal approach from Remington's filter.

    The model is linear: ``F = max(0, P0 + K q)`` with q from
    :func:`equivalent_roughness` and K = 3 P0 / (2 delta0) the linearised Hertz stiffness
    (:func:`filters._lines.linear_force`): exactly 0 N where P0 + K q <= 0, the loss of
    contact of a linear filter (:mod:`filters.models`).

    Parameters
    ----------
    scene, x, r, positions, lateral, alpha, extension
        As in :func:`equivalent_roughness`.

    Returns
    -------
    ndarray
        F [N] at each position, >= 0: exactly 0 where q <= -P0/K (loss of contact).

    References
    ----------
    Seed paper, section 3.2; README, Definitions: "Roughness and the two questions".

    Examples
    --------
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> x = np.arange(2000) * 1e-4
    >>> F = blocked_force(s, x, np.zeros(x.size))
    >>> bool(np.allclose(F, 50e3, rtol=1e-12, atol=0))
    True
    """
    scene = v.scene(scene)
    q = equivalent_roughness(scene, x, r, **keywords)
    return _lines.linear_force(scene, q)
