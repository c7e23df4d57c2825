"""3-D distributed point reacting springs (DPRS): Remington and Webb's Winkler contact.

The contact is a bed of independent linear springs over an area of the rail plane
(a Winkler foundation, stiffness ``k`` per unit area [N/m^3]), pressed by the wheel
whose smooth-surface gap is

    g(x, y) = x^2 / (2 R_x') + y^2 / (2 R_y')                                [m],

with adjusted radii R_x', R_y'. Roughness r(x, y) [m] (positive for an asperity) is
given on several parallel lines along the rolling direction x at lateral positions
y_l [m]; the spring at (x_i, y_j) sees r interpolated **linearly in y between the two
lines that bracket y_j** (along x the springs sit on the profile samples, so no
interpolation there). With the wheel centred at x_c and approach delta the pressure is

    p(x, y) = k max(0, delta - g(x - x_c, y) + r(x, y))                      [Pa]

and the total force is its sum over the spring grid (rectangle rule, spacing dx by dy).
That sum is convex and piecewise linear in delta, so the constant-load balance
F(delta) = P0 is solved **exactly** (Newton on the active set, warm-started from the
previous position, compiled with numba); the imposed-approach force is a direct sum.

Matching the smooth-surface Hertz contact
-----------------------------------------
For a smooth surface the Winkler bed touches over the ellipse with semi-axes
a_W^2 = 2 R_x' delta, b_W^2 = 2 R_y' delta, and carries P_W = pi k a_W b_W delta / 2 =
pi k sqrt(R_x' R_y') delta^2. We choose (for circular and elliptical contacts alike,
a, b, delta0, P0 from the general Hertz solution of the scene)

    R_x' = a^2 / (2 delta0),   R_y' = b^2 / (2 delta0),   k = 2 P0 / (pi a b delta0).

For the circular contact a^2 = R delta0, so R_x' = R_y' = R/2 (the seed's Eq. 10) and
k = 4 E* / (3 pi a) (k depends on the load, unlike the 2-D mattress's k = E*/2).

Matched exactly at the nominal point: load P0, approach delta0, semi-axes a and b (so
the contact area pi a b and the mean pressure). Matched at every approach: the contact
size a(delta) = a sqrt(delta/delta0) (Hertz also has a^2 proportional to delta), and
the axis ratio b/a. **Not matched** (a Winkler bed's load grows as delta^2, Hertz's as
delta^(3/2)):

- the load-approach law away from nominal: P_W / P_Hertz = (delta/delta0)^(1/2) at equal
  approach; at equal load delta_W / delta_Hertz = (P/P0)^(-1/6) (-3.0 % at 1.2 P0) and
  a_W / a_Hertz = (P/P0)^(-1/12) (-1.5 % at 1.2 P0);
- the linearised stiffness: dP/d delta = 2 P0/delta0 = (4/3) K, 33 % above Hertz's
  K = 3 P0/(2 delta0) (:attr:`WinklerBed.linearised_stiffness`);
- the pressure distribution: paraboloidal, peak k delta0 = (4/3) p0 instead of the
  Hertz ellipsoid.

Consequences for the two questions. At constant load a small roughness moves the
approach by minus its **uniform mean over the contact ellipse** (the bed's stiffness
drops out), so q has unit gain at long wavelengths. At imposed approach the force
change is k times the integral of r over the ellipse, i.e. (4/3) K times that mean:
the blocked force of this bed, converted with the Hertz K as the README (Definitions) does,
(F - P0)/K, has a long-wavelength gain of 4/3 (+2.5 dB); divide by
``bed(scene).linearised_stiffness`` instead for unit gain.

Identical lines against the 2-D mattress
----------------------------------------
With the same roughness on every line the y-integral is analytic: a column with local
interference h = delta - x^2/(2 R_x') + r(x) > 0 carries (4/3) k sqrt(2 R_y') h^(3/2)
per unit length, a line model with *nonlinear* springs (h^(3/2)) where the mattress has
linear ones. Linearised, the DPRS weights the roughness under the contact by the chord
width 2 b sqrt(1 - x^2/a^2), giving the transfer function 2 J1(ka)/(ka) of a uniform
disc (ellipse) instead of the mattress's uniform line weight sin(ka)/(ka) (seed
Eq. 13): the two agree at long wavelength, the DPRS's first dip moves from
f_ND = 2a/lambda = 1 to 1.22 and its high-frequency envelope falls as f_ND^(-3/2)
instead of f_ND^(-1). That is the whole difference their geometry explains.

References
----------
R. J. Remington, J. Webb, "Estimation of wheel/rail interaction forces in the contact
area due to roughness", J. Sound Vib. 193(1) (1996) 83-102 (the DPRS model).
D. J. Thompson, *Railway Noise and Vibration*, Elsevier 2009, chapter 5.
The seed ("Simplified contact filters in wheel/rail noise
prediction"), Eqs 4-12 (the 2-D version) and section 2.5 (its refs [2], [3]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as v
from ._calls import same_call_as
from ._dprs_kernels import sweep as _sweep
from .errors import ContactEdgeError, ResolutionError, raise_unterminated
from .scene import Scene

__all__ = [
    "Options",
    "WinklerBed",
    "bed",
    "DPRSResult",
    "solve",
    "equivalent_roughness",
    "blocked_force",
    "DEFAULT_WINDOW",
]

#: Default half-size of the integration area in units of the Hertz semi-axes
#: (a' = 1.5 a, b' = 1.5 b): room for asperities up to 1.25 delta0 at the contact edge
#: (a point at x = 1.5 a touches when r > 1.25 delta0). Widened automatically.
DEFAULT_WINDOW = 1.5
_WIDEN = 1.5
_MAX_WIDEN = 4


@dataclass(frozen=True)
class Options:
    """Keyword options of :func:`solve`, :func:`equivalent_roughness` and :func:`blocked_force`.

    Attributes
    ----------
    window : float, default 1.5
        Half-size of the integration area in Hertz semi-axes, >= 1.05
        (:data:`DEFAULT_WINDOW`; widened automatically, :func:`solve`).
    lateral_step : float or None, default None
        Spring row spacing dy [m], > 0; None gives dy = dx b / a.

    Examples
    --------
    >>> Options(lateral_step=2e-4)
    Options(window=1.5, lateral_step=0.0002)
    """

    window: float = DEFAULT_WINDOW
    lateral_step: float | None = None

    def __post_init__(self) -> None:
        window = v.positive("window", self.window)
        if window < 1.05:
            raise ValueError(f"window must be >= 1.05 (Hertz semi-axes), got {window!r}")
        object.__setattr__(self, "window", window)
        if self.lateral_step is not None:
            object.__setattr__(self, "lateral_step", v.positive("lateral_step", self.lateral_step))


@dataclass(frozen=True)
class WinklerBed:
    """Parameters of the Winkler (DPRS) bed matched to a scene's Hertz contact.

    Attributes
    ----------
    radius_x, radius_y : float
        Adjusted radii R_x' = a^2/(2 delta0), R_y' = b^2/(2 delta0) [m].
    stiffness : float
        Spring stiffness per unit area k = 2 P0 / (pi a b delta0) [N/m^3].
    load, approach : float
        Matched nominal load P0 [N] and approach delta0 [m].
    semi_length, semi_width : float
        Matched contact semi-axes a, b [m].
    linearised_stiffness : float
        dP/d delta of the bed at delta0, 2 P0 / delta0 [N/m] (= 4/3 of Hertz's K).
    peak_pressure : float
        k delta0 [Pa] (= 4/3 of the Hertz peak pressure).
    """

    radius_x: float
    radius_y: float
    stiffness: float
    load: float
    approach: float
    semi_length: float
    semi_width: float
    linearised_stiffness: float
    peak_pressure: float

    def smooth_load(self, approach: float) -> float:
        """Load of the continuous bed on a smooth surface, pi k sqrt(R_x' R_y') delta^2 [N]."""
        d = v.positive("approach", approach, allow_zero=True)
        return math.pi * self.stiffness * math.sqrt(self.radius_x * self.radius_y) * d * d

    def smooth_semi_axes(self, approach: float) -> tuple[float, float]:
        """Contact semi-axes (sqrt(2 R_x' delta), sqrt(2 R_y' delta)) [m] at approach [m]."""
        d = v.positive("approach", approach, allow_zero=True)
        return math.sqrt(2.0 * self.radius_x * d), math.sqrt(2.0 * self.radius_y * d)


def bed(scene: Scene) -> WinklerBed:
    """The Winkler bed matched to the scene's smooth Hertz contact (module docstring).

    Parameters
    ----------
    scene : Scene
        Wheel/rail scene; a, b, delta0, P0 from its (general) Hertz solution.

    Returns
    -------
    WinklerBed
        Radii, stiffness per unit area and derived quantities.

    References
    ----------
    Remington and Webb (1996); seed Eqs 5, 10 (R_m = R/2 in 2-D).

    Examples
    --------
    The circular scene gets half radii, as the seed's mattress:

    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> w = bed(s)
    >>> round(w.radius_x, 6), round(w.radius_y, 6)
    (0.23, 0.23)
    >>> round(w.smooth_load(s.approach) / s.load, 12)
    1.0
    >>> round(w.linearised_stiffness / s.stiffness, 6)
    1.333333
    """
    v.scene(scene)
    a, b, d0, p0 = scene.semi_length, scene.semi_width, scene.approach, scene.load
    k = 2.0 * p0 / (math.pi * a * b * d0)
    return WinklerBed(
        radius_x=a * a / (2.0 * d0),
        radius_y=b * b / (2.0 * d0),
        stiffness=k,
        load=p0,
        approach=d0,
        semi_length=a,
        semi_width=b,
        linearised_stiffness=2.0 * p0 / d0,
        peak_pressure=k * d0,
    )


@dataclass(frozen=True)
class DPRSResult:
    """Result of a DPRS sweep along a profile.

    Attributes
    ----------
    positions : ndarray
        Wheel-centre positions x_c [m].
    approach : ndarray
        delta(x_c) [m]: solved (constant load) or the imposed delta0.
    force : ndarray
        Total contact force [N] (P0 to rounding at constant load).
    iterations : ndarray
        Newton steps per position (0 at imposed approach).
    contact_cells : ndarray
        Springs in contact per position (folded rows count once).
    half_window : ndarray
        Integration half-length a' used per position [m] (after any widening).
    lateral_half_width : float
        Largest |y| of the spring rows [m].
    lateral_step : float
        Spring row spacing dy [m].
    success : bool
        Always True for a returned result (failures raise).
    message : str
        What was done (e.g. how many positions were widened).
    """

    positions: np.ndarray
    approach: np.ndarray
    force: np.ndarray
    iterations: np.ndarray
    contact_cells: np.ndarray
    half_window: np.ndarray
    lateral_half_width: float
    lateral_step: float
    success: bool
    message: str


def _check_lines(r: np.ndarray, lateral) -> tuple[np.ndarray, np.ndarray | None]:
    """Return r as (n_x, n_lines) C-contiguous and the checked lateral positions."""
    if lateral is None:
        return np.ascontiguousarray(r.reshape(-1, 1)), None
    lat = v.finite_array("lateral", lateral)
    if lat.size != r.shape[1]:
        raise ValueError(
            f"lateral must have one entry per column of r: got {lat.size} positions for "
            f"r of shape {r.shape}"
        )
    if lat.size < 2:
        raise ValueError(
            f"lateral needs at least 2 lines for a 2-D r, got {lat.size}; pass r as 1-D "
            "(lateral=None) for roughness uniform across the width"
        )
    v.increasing("lateral", lat)
    return np.ascontiguousarray(r), lat


def _rows(lat: np.ndarray | None, half_width: float, dy: float):
    """Spring rows: (y_j, weight, bracketing line, interpolation weight, folded)."""
    if lat is None:
        n = int(math.ceil(half_width / dy - 1e-9))
        y = np.arange(n + 1) * dy
        w = np.full(n + 1, 2.0)
        w[0] = 1.0
        z = np.zeros(n + 1, dtype=np.int64)
        return y, w, z, np.zeros(n + 1), True
    lo = max(lat[0], -half_width)
    hi = min(lat[-1], half_width)
    jlo = int(math.ceil(lo / dy - 1e-9))
    jhi = int(math.floor(hi / dy + 1e-9))
    y = np.arange(jlo, jhi + 1) * dy
    y = np.clip(y, lat[0], lat[-1])
    line = np.clip(np.searchsorted(lat, y, side="right") - 1, 0, lat.size - 2)
    frac = (y - lat[line]) / (lat[line + 1] - lat[line])
    return y, np.ones(y.size), line.astype(np.int64), np.clip(frac, 0.0, 1.0), False


def solve(
    scene: Scene,
    x,
    r,
    *,
    positions=None,
    lateral=None,
    mode: str = "load",
    window: float = DEFAULT_WINDOW,
    lateral_step: float | None = None,
) -> DPRSResult:
    """Run the DPRS contact along a profile at constant load or imposed approach.

    Parameters
    ----------
    scene : Scene
        Wheel/rail scene (circular or elliptical); the bed is :func:`bed` (scene).
    x : array_like
        Uniform, strictly increasing sample positions along the rolling direction [m];
        at least 20 samples per contact length 2a.
    r : array_like
        Roughness [m], positive for an asperity: 1-D ``(len(x),)`` for roughness uniform
        across the width (identical lines; the y-symmetry is used), or 2-D
        ``(len(x), len(lateral))``, one column per measured line.
    positions : array_like or None, default None
        Wheel-centre positions x_c [m], each at least ``window * a`` inside the profile
        ends; None means every such sample of ``x``.
    lateral : array_like or None, default None
        Lateral positions y_l of the columns of a 2-D ``r`` [m], strictly increasing, the
        wheel centre at y = 0; they must span at least the nominal contact width
        [-b, b] (and every point in contact).
    mode : {"load", "approach"}, default "load"
        Constant load P0 (solve for delta) or imposed approach delta0 (sum the force).
    window : float, default 1.5
        Half-size of the integration area in Hertz semi-axes (a' = window a,
        b' = window b), >= 1.05. Where a spring in the first or last column (row) of
        the area is in contact the area is widened by 1.5x (up to 4 times) and the
        position solved again; beyond, or past the profile end or the outermost line,
        ContactEdgeError. (A contact patch detached from the area's edge, e.g. a tall
        asperity wholly outside it, is not detected, as in :mod:`filters.mattress`.)
    lateral_step : float or None, default None
        Spring row spacing dy [m], > 0; None gives dy = dx b / a (the same number of
        springs across 2b as along 2a). At least 20 rows per 2b are required.

    Returns
    -------
    DPRSResult
        Approach, force, iterations, contact cells and the windows used.

    Raises
    ------
    TypeError, ValueError
        Bad input (the message names the parameter, value and range).
    ResolutionError
        Fewer than 20 samples (or rows) per contact length (width).
    ContactEdgeError
        The lateral lines do not span the nominal contact width, or the contact reaches
        the outermost line, or the profile end, even after widening.
    ConvergenceError
        The exact Newton iteration hit its cap (only possible with non-finite data).

    References
    ----------
    Remington and Webb (1996); seed Eq. 12 (the 2-D analogue).

    Examples
    --------
    A smooth surface at the nominal approach carries the Hertz load (0.1 % with the
    default sampling):

    >>> import numpy as np
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> x = np.arange(-400, 401) * 0.2e-3
    >>> res = solve(s, x, np.zeros_like(x), positions=[0.0], mode="approach")
    >>> bool(abs(res.force[0] / 50e3 - 1) < 1e-3)
    True
    """
    v.scene(scene)
    if mode not in ("load", "approach"):
        raise ValueError(f"mode must be 'load' or 'approach', got {mode!r}")
    opts = Options(window=window, lateral_step=lateral_step)
    window = opts.window
    x, r, dx = v.profile(x, r, lateral=lateral)
    r2, lat = _check_lines(r, lateral)
    v.roughness_scale(scene, r2)
    w = bed(scene)
    a, b = w.semi_length, w.semi_width
    v.sampling(dx, a)
    dy = dx * b / a if opts.lateral_step is None else opts.lateral_step
    if 2.0 * b / dy < v.MIN_SAMPLES_PER_CONTACT:
        raise ResolutionError(
            f"lateral_step = {dy:.4g} m gives {2 * b / dy:.1f} spring rows per contact width "
            f"2b = {2 * b:.4g} m; at least {v.MIN_SAMPLES_PER_CONTACT} are required "
            f"(lateral_step <= {2 * b / v.MIN_SAMPLES_PER_CONTACT:.4g} m)"
        )
    if lat is not None:  # plausible positions that bracket the nominal width [-b, b]
        v.lateral_lines(scene, lat, lat.size, several=True)
    half = window * a
    if positions is None:
        pos = v.default_positions(x, half)
    else:
        pos = v.positions(positions, x, half)
    mode_load = mode == "load"

    bw = window * b
    lat_reach = np.inf if lat is None else min(-lat[0], lat[-1])
    y_widen = 0
    while True:
        rows = _rows(lat, bw, dy)
        out = _run(w, r2, rows, dx, pos - x[0], np.full(pos.size, half), mode_load)
        flags = out[4]
        if not np.any(flags & 4):
            break
        if bw >= lat_reach * (1 - 1e-12) or y_widen >= _MAX_WIDEN:
            i = int(np.flatnonzero(flags & 4)[0])
            raise ContactEdgeError(
                f"the contact reaches the outermost spring row (|y| = {min(bw, lat_reach):.4g} "
                f"m) at x_c = {pos[i]:.6g} m: "
                + (
                    "the lateral lines end there; measure lines further out across the running band"
                    if bw >= lat_reach * (1 - 1e-12)
                    else "pass a larger window"
                )
            )
        bw = min(bw * _WIDEN, lat_reach)
        y_widen += 1

    delta, force, iters, cells, flags = out
    halves = np.full(pos.size, half)
    nwide = 0
    for _ in range(_MAX_WIDEN):
        bad = np.flatnonzero(flags & 1)
        if bad.size == 0:
            break
        nwide += bad.size
        halves[bad] *= _WIDEN
        lo, hi = x[0] + halves[bad], x[-1] - halves[bad]
        outside = (pos[bad] < lo) | (pos[bad] > hi)
        if np.any(outside):
            i = int(bad[np.flatnonzero(outside)[0]])
            raise ContactEdgeError(
                f"the contact at x_c = {pos[i]:.6g} m reaches the end of the integration "
                f"window a' = {halves[i] / _WIDEN:.4g} m, and the wider window "
                f"{halves[i]:.4g} m does not fit in the profile: move the position further "
                "from the profile ends or give a longer profile"
            )
        sub = _run(w, r2, rows, dx, pos[bad] - x[0], halves[bad], mode_load, start=delta[bad])
        for arr, new in zip((delta, force, iters, cells, flags), sub, strict=True):
            arr[bad] = new
        if np.any(flags & 4):
            i = int(np.flatnonzero(flags & 4)[0])
            raise ContactEdgeError(
                f"the contact reaches the outermost spring row at x_c = {pos[i]:.6g} m after "
                "widening along x: pass a larger window or lines further out"
            )
    else:
        if np.any(flags & 1):
            i = int(np.flatnonzero(flags & 1)[0])
            raise ContactEdgeError(
                f"the contact at x_c = {pos[i]:.6g} m still reaches the end of the "
                f"integration window a' = {halves[i]:.4g} m after {_MAX_WIDEN} widenings: "
                "the roughness is far larger than the approach; pass a larger window"
            )
    raise_unterminated(
        flags & 8, pos, iters, what="DPRS load balance", reason="iteration cap (non-finite data?)"
    )
    msg = (
        f"{pos.size} positions, {nwide} widened along x, lateral half-width "
        f"{rows[0].max() if lat is None else max(-rows[0][0], rows[0][-1]):.4g} m"
    )
    return DPRSResult(
        positions=pos,
        approach=delta,
        force=force,
        iterations=iters,
        contact_cells=cells,
        half_window=halves,
        lateral_half_width=float(np.max(np.abs(rows[0]))),
        lateral_step=float(dy),
        success=True,
        message=msg,
    )


def _run(w: WinklerBed, r2, rows, dx, centres, halves, mode_load, start=None):
    """Run the kernel, grouping positions by half-window (each group one compiled sweep)."""
    y, wrow, line, frac, folded = rows
    dy = (y[1] - y[0]) if y.size > 1 else dx
    k_da = w.stiffness * dx * dy
    n = centres.size
    res = (
        np.empty(n),
        np.empty(n),
        np.zeros(n, np.int64),
        np.zeros(n, np.int64),
        np.zeros(n, np.int64),
    )
    for h in np.unique(halves):
        idx = np.flatnonzero(halves == h)
        guess = w.approach if start is None else float(start[idx[0]])
        out = _sweep(
            r2,
            line,
            frac,
            y,
            wrow,
            folded,
            dx,
            np.ascontiguousarray(centres[idx]),
            float(h),
            0.5 / w.radius_x,
            0.5 / w.radius_y,
            k_da,
            w.load,
            w.approach,
            mode_load,
            guess,
        )
        for arr, o in zip(res, out, strict=True):
            arr[idx] = o
    return res


def equivalent_roughness(
    scene: Scene,
    x,
    r,
    *,
    positions=None,
    lateral=None,
    window: float = DEFAULT_WINDOW,
    lateral_step: float | None = None,
) -> np.ndarray:
    """Equivalent roughness of the 3-D DPRS at constant load, q = delta0 - delta [m].

    Parameters
    ----------
    scene, x, r, positions, lateral, window, lateral_step
        As :func:`solve` (``r`` 1-D for identical lines or 2-D with ``lateral``).

    Returns
    -------
    ndarray
        q(x_c) [m], one per position. Sign: q follows r at long wavelengths (the seed
        stores delta - delta0; we flip it).

    Raises
    ------
    As :func:`solve`.

    References
    ----------
    Remington and Webb (1996); seed section 2.4 (the constant-load question).

    Examples
    --------
    A uniform asperity of 10 um under the whole contact is followed exactly (q is
    measured from delta0; the sampled smooth bed's own approach differs from delta0 by
    a few parts in 10^4, the same offset at every position):

    >>> import numpy as np
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> x = np.arange(-200, 201) * 0.25e-3
    >>> y = np.linspace(-10e-3, 10e-3, 5)
    >>> q1 = equivalent_roughness(s, x, np.full((x.size, 5), 1e-5), positions=[0.0], lateral=y)
    >>> q0 = equivalent_roughness(s, x, np.zeros((x.size, 5)), positions=[0.0], lateral=y)
    >>> round(float(q1[0] - q0[0]) * 1e6, 9)
    10.0
    """
    res = solve(
        scene,
        x,
        r,
        positions=positions,
        lateral=lateral,
        mode="load",
        window=window,
        lateral_step=lateral_step,
    )
    return scene.approach - res.approach


@same_call_as(equivalent_roughness)
def blocked_force(scene: Scene, x, r, **keywords) -> np.ndarray:
    """Blocked force of the 3-D DPRS: total force [N] with the wheel held at delta0.

    Note the bed's linearised stiffness is (4/3) K (module docstring): (F - P0)/K has a
    long-wavelength gain of 4/3; (F - P0) / ``bed(scene).linearised_stiffness`` has 1.

    Parameters
    ----------
    scene, x, r, positions, lateral, window, lateral_step
        As :func:`solve`.

    Returns
    -------
    ndarray
        F(x_c) [N], one per position, >= 0; exactly 0 where the roughness leaves the
        wheel out of contact (loss of contact, :mod:`filters.models`), not an error.

    Raises
    ------
    As :func:`solve`.

    References
    ----------
    Remington and Webb (1996) (the blocked force of the DPRS); seed section 1, ref. [3].

    Examples
    --------
    A uniform 1 um asperity raises the force by the bed's linearised stiffness times
    1 um, to first order (pi k a b * 1 um plus a second-order term):

    >>> import numpy as np
    >>> from filters import Scene
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> x = np.arange(-200, 201) * 0.25e-3
    >>> f = blocked_force(s, x, np.full(x.size, 1e-6), positions=[0.0])
    >>> w = bed(s)
    >>> bool(abs((f[0] - 50e3) / (w.linearised_stiffness * 1e-6) - 1) < 0.03)
    True
    """
    return solve(scene, x, r, mode="approach", **keywords).force
