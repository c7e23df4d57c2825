"""Numerical core of the Boussinesq half-space contact solver (private).

Everything here works on a regular grid of rectangular cells with a given
initial gap; :mod:`filters.boussinesq` builds that gap from a scene and a
roughness profile.

* :func:`love_kernel` -- exact surface deflection of the half-space under a
  uniformly loaded rectangle (Love 1929; Johnson 1985, Eq. 3.25), per unit
  pressure, for every cell offset of the grid.
* :class:`Convolver` -- the non-periodic convolution u = K * p on the grid:
  zero-padded real-to-complex FFTs along axes without symmetry, and the
  symmetric convolution of Martucci (DCT-II / DCT-I / DCT-III) along an axis
  that is a plane of symmetry, so that only half the grid is stored.
* :func:`polonsky_keer` -- the constrained conjugate gradient of Polonsky and
  Keer (1999) under load control (mean-pressure projection) or displacement
  control (Rey, Anciaux and Molinari 2017), stopped on the complementarity
  residual. Two accelerations of our own: the search direction is preconditioned
  by the inverse of the padded circulant operator (about half the iterations),
  and when the projection changes only a few cells the deflection is updated
  linearly plus a direct sum over those cells, so most iterations cost one
  convolution; the final residual is always checked on a fresh convolution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from scipy import fft as sfft

__all__ = ["love_kernel", "love_rectangle", "Convolver", "PKResult", "polonsky_keer"]


def _primitive(xi: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """G = xi asinh(eta/|xi|) + eta asinh(xi/|eta|): d2G/(dxi deta) = 1/sqrt(xi^2 + eta^2)."""
    axi, aeta = np.abs(xi), np.abs(eta)
    t1 = np.where(axi > 0.0, xi * np.arcsinh(eta / np.where(axi > 0, axi, 1.0)), 0.0)
    t2 = np.where(aeta > 0.0, eta * np.arcsinh(xi / np.where(aeta > 0, aeta, 1.0)), 0.0)
    return t1 + t2


def love_rectangle(x: np.ndarray, y: np.ndarray, hx: float, hy: float) -> np.ndarray:
    """Integral of 1/rho over the rectangle |xi| <= hx/2, |eta| <= hy/2 seen from (x, y) [m].

    The surface deflection of a half-space of contact modulus E' under a
    uniform pressure p on that rectangle is ``p / (pi E') * love_rectangle``
    (Love 1929; Johnson 1985, Eq. 3.25).
    """
    ax, ay = 0.5 * hx, 0.5 * hy
    return (
        _primitive(x + ax, y + ay)
        - _primitive(x + ax, y - ay)
        - _primitive(x - ax, y + ay)
        + _primitive(x - ax, y - ay)
    )


def love_kernel(nx: int, ny: int, hx: float, hy: float, modulus: float) -> np.ndarray:
    """Influence coefficients K[i, j] [m/Pa] for offsets i = 0..nx-1, j = 0..ny-1 (one quadrant).

    ``K[i, j]`` is the combined deflection at the centre of a cell (i, j) cells
    away from a cell carrying unit pressure, for contact modulus ``modulus``
    = E' (E*/2 for two equal steel bodies). The kernel is even in i and j.
    """
    i = np.arange(nx)[:, None] * hx
    j = np.arange(ny)[None, :] * hy
    return love_rectangle(i, j, hx, hy) / (math.pi * modulus)


class Convolver:
    """Non-periodic convolution u = K * p on a grid of cells.

    Parameters
    ----------
    nx, ny : int
        Cells stored along x and y.
    hx, hy : float
        Cell sizes [m].
    modulus : float
        Contact modulus E' of the pair [Pa].
    sym_x, sym_y : {"plain", "hs", "ws"}
        Symmetry of the problem about the plane x = 0 (resp. y = 0):
        ``"plain"`` none (cell k at k h, zero-padded real FFT); ``"hs"`` the plane is a
        cell boundary, cell k has its centre at (k + 1/2) h and stands for its mirror
        image too (DCT-II / DCT-I / DCT-III symmetric convolution); ``"ws"`` the plane
        passes through the centre of cell 0, cell k is at k h (DCT-I throughout).
    workers : int or None
        Threads for :mod:`scipy.fft`.

    References
    ----------
    S. A. Martucci, IEEE Trans. Signal Process. 42 (1994) 1038-1051 (symmetric
    convolution by trigonometric transforms).
    """

    def __init__(
        self,
        nx: int,
        ny: int,
        hx: float,
        hy: float,
        modulus: float,
        *,
        sym_x: str = "plain",
        sym_y: str = "plain",
        workers: int | None = None,
    ):
        for name, mode in (("sym_x", sym_x), ("sym_y", sym_y)):
            if mode not in ("plain", "hs", "ws"):
                raise ValueError(f"{name} must be 'plain', 'hs' or 'ws', got {mode!r}")
        self.shape = (int(nx), int(ny))
        self.sym = (sym_x, sym_y)
        self.workers = workers
        # Transform lengths: a padded period >= 2n - 1 (plain), DCT lengths N >= 2n
        # (symmetric: the stored cells, their mirror images, and room before the next
        # image), each rounded up to a fast FFT size.
        lens = []
        for n, mode in zip(self.shape, self.sym, strict=True):
            if mode == "plain":
                lens.append(sfft.next_fast_len(2 * n - 1, real=True))
            else:
                lens.append(sfft.next_fast_len(2 * n, real=True))
        need = [
            n if m == "plain" else lk for n, m, lk in zip(self.shape, self.sym, lens, strict=True)
        ]
        k = love_kernel(need[0] + 1, need[1] + 1, hx, hy, modulus)
        self.quadrant = k  # real-space kernel for offsets 0..need (sparse updates)
        self._codes = np.array([{"plain": 0, "hs": 1, "ws": 2}[m] for m in self.sym])
        self._len = lens
        for axis, (n, mode) in enumerate(zip(self.shape, self.sym, strict=True)):
            length = lens[axis]
            if mode == "plain":
                kc = np.zeros_like(np.take(k, np.zeros(length, dtype=int), axis=axis))
                sl = [slice(None)] * 2
                sl[axis] = slice(0, n)
                src = [slice(None)] * 2
                src[axis] = slice(0, n)
                kc[tuple(sl)] = k[tuple(src)]
                sl[axis] = slice(length - n + 1, length)
                src[axis] = slice(n - 1, 0, -1)
                kc[tuple(sl)] = k[tuple(src)]
                k = kc
            elif mode == "hs":
                k = sfft.dct(np.take(k, np.arange(length + 1), axis=axis), type=1, axis=axis)
                k = np.take(k, np.arange(length), axis=axis)
            else:  # ws: DCT-I on N + 1 points (period 2N)
                k = sfft.dct(np.take(k, np.arange(length + 1), axis=axis), type=1, axis=axis)
                self._len[axis] = length + 1
        self._plain = [ax for ax in (0, 1) if self.sym[ax] == "plain"]
        if self._plain:
            k = sfft.rfftn(k, axes=self._plain).real  # even kernel: real spectrum
        self.kernel_hat = np.ascontiguousarray(k)

    def __call__(self, p: np.ndarray) -> np.ndarray:
        """Deflection u [m] at the stored cell centres under the cell pressures p [Pa]."""
        nx, ny = self.shape
        w = self.workers
        a = p
        for axis in (0, 1):
            mode = self.sym[axis]
            if mode == "hs":
                a = sfft.dct(a, type=2, n=self._len[axis], axis=axis, workers=w)
            elif mode == "ws":
                a = sfft.dct(a, type=1, n=self._len[axis], axis=axis, workers=w)
        if self._plain:
            s = [self._len[ax] for ax in self._plain]
            a = sfft.rfftn(a, s=s, axes=self._plain, workers=w)
            a *= self.kernel_hat
            a = sfft.irfftn(a, s=s, axes=self._plain, workers=w)
            a = a[:nx] if self._plain == [0] else (a[:, :ny] if self._plain == [1] else a)
        else:
            a = a * self.kernel_hat
        for axis in (0, 1):
            mode = self.sym[axis]
            if mode == "hs":
                a = sfft.idct(a, type=2, axis=axis, workers=w)
            elif mode == "ws":
                a = sfft.idct(a, type=1, axis=axis, workers=w)
            a = a[:nx] if axis == 0 else a[:, :ny]
        return a

    def add_cells(self, u: np.ndarray, idx: np.ndarray, val: np.ndarray, m: int) -> None:
        """u += K * (pressure val[k] on stored cell idx[k], k < m), by direct summation."""
        _add_cells(u, self.quadrant, idx, val, m, self._codes[0], self._codes[1])

    def inverse(self, g: np.ndarray) -> np.ndarray:
        """Apply the inverse of the padded (circulant) operator: a preconditioner [Pa/m]."""
        if not hasattr(self, "_inv_hat"):
            kh = self.kernel_hat
            self._inv_hat = 1.0 / np.maximum(kh, 1e-3 * float(np.max(kh)))
        saved = self.kernel_hat
        self.kernel_hat = self._inv_hat
        try:
            return self(g)
        finally:
            self.kernel_hat = saved

    def weights(self) -> np.ndarray:
        """Multiplicity of each stored cell (itself plus its mirror images) [-]."""
        wts = []
        for n, mode in zip(self.shape, self.sym, strict=True):
            w = np.ones(n)
            if mode == "hs":
                w[:] = 2.0
            elif mode == "ws":
                w[1:] = 2.0
            wts.append(w)
        return wts[0][:, None] * wts[1][None, :]


@dataclass(frozen=True)
class PKResult:
    """Outcome of :func:`polonsky_keer` (all on the stored grid)."""

    pressure: np.ndarray
    displacement: np.ndarray
    gap: np.ndarray
    approach: float
    load: float
    iterations: int
    residual: float
    success: bool
    message: str


def polonsky_keer(
    conv: Convolver,
    h: np.ndarray,
    weights: np.ndarray,
    cell_area: float,
    *,
    load: float | None = None,
    approach: float | None = None,
    p_init: np.ndarray | None = None,
    tol: float = 1e-8,
    max_iter: int = 1000,
    g_scale: float | None = None,
    approach_guess: float | None = None,
    history: list | None = None,
    precondition: bool = True,
) -> PKResult:
    """Constrained conjugate gradient for frictionless normal contact on a half-space.

    Solves p >= 0, g = h + K*p - delta >= 0, p g = 0 with either the total load
    ``sum(weights * p) * cell_area = load`` (delta unknown; Polonsky and Keer's
    mean-gap projection) or the approach ``delta`` given.

    Parameters
    ----------
    conv : Convolver
        Influence operator on the stored grid.
    h : ndarray
        Initial gap (separation of the undeformed surfaces) at the cell centres [m].
    weights : ndarray
        Multiplicity of each stored cell (1, or 2/4 for cells standing for their
        mirror images) [-]; the load and means are weighted by it.
    cell_area : float
        Area of one cell [m^2].
    load, approach : float
        Exactly one: total load [N] or approach [m].
    p_init : ndarray, optional
        First guess of the pressure [Pa] (e.g. the previous position's).
    tol : float
        Stop when the complementarity residual max|min(p/p_max, g/g_scale)| <= tol,
        and (load control) the relative load residual <= tol.
    max_iter : int
        Iterations allowed.
    g_scale : float, optional
        Gap scale [m] of the residual; default the largest deflection.
    approach_guess : float, optional
        Rigid interference [m] of the cold start under load control.
    history : list, optional
        When given, (residual, cells in contact, overlap re-entered) is appended at
        every iteration.
    precondition : bool
        Precondition the conjugate gradient with the inverse of the padded
        (circulant) influence operator restricted to the contact, projected onto
        zero mean under load control; about halves the iterations.

    References
    ----------
    I. A. Polonsky and L. M. Keer, Wear 231 (1999) 206-219.
    V. Rey, G. Anciaux and J.-F. Molinari, Comput. Mech. 60 (2017) 69-81.
    """
    load_control = load is not None
    delta = 0.0 if load_control else float(approach)
    wa = weights * cell_area
    if not load_control and not np.any(h < delta):
        # The undeformed surfaces do not overlap: the exact solution is no contact.
        z = np.zeros_like(h)
        return PKResult(
            z,
            z.copy(),
            h - delta,
            delta,
            0.0,
            0,
            0.0,
            True,
            "no overlap at this approach: contact lost, zero force",
        )
    p = None if p_init is None else np.maximum(np.asarray(p_init, dtype=float), 0.0)
    if p is None or not np.any(p > 0):
        # Cold start: pressure shaped like the square root of the rigid interference.
        if load_control:
            d0 = float(np.min(h)) + (
                approach_guess if approach_guess is not None else 0.2 * float(np.max(h) - np.min(h))
            )
        else:
            d0 = delta
        p = np.sqrt(np.maximum(d0 - h, 0.0))
        if not np.any(p > 0):
            p = (h <= np.min(h)).astype(float)
    else:
        p = p.copy()
    u = conv(p)
    if load_control:
        c = load / float(np.sum(wa * p))
    else:
        # Best multiple of the guess: minimum of the complementary energy along p.
        num = float(np.sum(weights * p * (delta - h)))
        den = float(np.sum(weights * p * u))
        c = max(num / den, 0.0) if den > 0 else 0.0
        if c == 0.0:
            p = np.sqrt(np.maximum(delta - h, 0.0))
            u = conv(p)
            c = float(np.sum(weights * p * (delta - h))) / float(np.sum(weights * p * u))
    p *= c
    u *= c
    p = np.ascontiguousarray(p)
    u = np.ascontiguousarray(u)
    h = np.ascontiguousarray(h, dtype=float)
    w = np.ascontiguousarray(weights, dtype=float)
    t = np.zeros_like(p)
    g = np.empty_like(p)
    dp_idx = np.empty(p.size, dtype=np.int64)
    dp_val = np.empty(p.size)
    # Direct summation of m kernel columns costs about m N; an FFT pair ~ N log N.
    sparse_limit = int(2 * math.log2(4 * p.size))
    g_old = 1.0
    conj = False
    fresh = True  # u was computed by a full convolution of p
    since_full = 0
    residual = math.inf
    stalled = False
    it = 0
    for it in range(1, max_iter + 1):
        u_max = 1.0 if g_scale is not None else max(float(np.max(np.abs(u))), 1e-300)
        delta, gg, residual = _gap_stats(
            h, u, p, w, g, load_control, delta, g_scale if g_scale is not None else u_max
        )
        if math.isnan(delta):
            raise _lost(it)
        if load_control:
            residual = max(residual, abs(float(np.sum(w * p)) * cell_area / load - 1.0))
        if history is not None:
            history.append((residual, int(np.count_nonzero(p)), not conj))
        if residual <= tol:
            if fresh:
                break
            u = conv(p)  # confirm on a fresh convolution, free of accumulated rounding
            fresh, since_full = True, 0
            continue
        if precondition:
            gm = np.where(p > 0, g, 0.0)
            z = conv.inverse(gm)
            z[p <= 0] = 0.0
            if load_control:
                cm = p > 0
                z[cm] -= float(np.sum(w[cm] * z[cm]) / np.sum(w[cm]))
            gz = float(np.sum(w * gm * z))
            _direction(z, p, t, gz / g_old if conj else 0.0)
            g_old = gz
        else:
            _direction(g, p, t, gg / g_old if conj else 0.0)
            g_old = gg
        r = conv(t)
        r_mean, num, den = _project(r, t, g, p, w, load_control)
        if den <= 0.0:
            # No descent direction on the contact: under load control a contact of one
            # stored cell has nothing left after the zero-mean projection. The cells
            # that penetrate outside it enter with the local compliance step -g / K_00,
            # the load is restored, and the conjugate gradient restarts from a fresh
            # convolution; with none penetrating the state stands as it is.
            entering = (p <= 0.0) & (g < 0.0)
            if not np.any(entering):
                stalled = True
                break
            p[entering] = -g[entering] / float(conv.quadrant[0, 0])
            if load_control:
                p *= load / (float(np.sum(w * p)) * cell_area)
            u = conv(p)
            fresh, since_full, conj = True, 0, False
            continue
        tau = num / den
        n_changed, overlap = _update(p, t, g, tau, dp_idx, dp_val)
        changed = n_changed > 0
        conj = not overlap
        c = load / (float(np.sum(w * p)) * cell_area) if load_control else 1.0
        if c != 1.0:
            p *= c
        since_full += 1
        if n_changed > sparse_limit or since_full >= 25:
            u = conv(p)
            fresh, since_full = True, 0
        else:
            # K*p_new = c (u - tau K*t + K*dp): the linear step with the unshifted K*t,
            # plus the few cells the projection clipped or re-entered, summed directly.
            u = u - tau * (r + r_mean)
            if changed:
                conv.add_cells(u, dp_idx, dp_val, n_changed)
            if c != 1.0:
                u *= c
            fresh = False
    else:
        it = max_iter + 1
    success = residual <= tol and fresh
    total = float(np.sum(w * p)) * cell_area
    msg = (
        f"converged in {it} iterations, residual {residual:.3e} <= {tol:g}"
        if success
        else f"{'stalled (no descent direction on the contact)' if stalled else 'not converged'}"
        f" after {min(it, max_iter)} iterations: residual {residual:.3e} > tolerance {tol:g}"
    )
    return PKResult(p, u, g, delta, total, min(it, max_iter), residual, success, msg)


@numba.njit(cache=True)
def _gap_stats(h, u, p, w, g, load_control, delta, g_scale):  # pragma: no cover - jitted
    """Fill g = h + u - delta; return (delta, sum w g^2 on contact, KKT residual).

    Under load control delta is the weighted mean of h + u over the contact.
    delta is NaN when there is no contact.
    """
    hf, uf, pf, wf, gf = h.ravel(), u.ravel(), p.ravel(), w.ravel(), g.ravel()
    n = hf.size
    p_max = 0.0
    if load_control:
        sw = 0.0
        sg = 0.0
        for i in range(n):
            if pf[i] > 0.0:
                sw += wf[i]
                sg += wf[i] * (hf[i] + uf[i])
        if sw == 0.0:
            return np.nan, 0.0, np.inf
        delta = sg / sw
    gg = 0.0
    for i in range(n):
        gi = hf[i] + uf[i] - delta
        gf[i] = gi
        if pf[i] > 0.0:
            gg += wf[i] * gi * gi
            if pf[i] > p_max:
                p_max = pf[i]
    if p_max == 0.0:
        return np.nan, 0.0, np.inf
    res = 0.0
    for i in range(n):
        m = min(pf[i] / p_max, gf[i] / g_scale)
        if abs(m) > res:
            res = abs(m)
    return delta, gg, res


@numba.njit(cache=True)
def _direction(g, p, t, beta):  # pragma: no cover - jitted
    """t = g + beta t on the contact (p > 0), 0 elsewhere."""
    gf, pf, tf = g.ravel(), p.ravel(), t.ravel()
    for i in range(gf.size):
        tf[i] = gf[i] + beta * tf[i] if pf[i] > 0.0 else 0.0


@numba.njit(cache=True)
def _project(r, t, g, p, w, load_control):  # pragma: no cover - jitted
    """Shift r by its mean over the contact (load control); return (mean, g.t, r.t)."""
    rf, tf, gf, pf, wf = r.ravel(), t.ravel(), g.ravel(), p.ravel(), w.ravel()
    r_mean = 0.0
    if load_control:
        sw = 0.0
        sr = 0.0
        for i in range(rf.size):
            if pf[i] > 0.0:
                sw += wf[i]
                sr += wf[i] * rf[i]
        r_mean = sr / sw
        for i in range(rf.size):
            rf[i] -= r_mean
    num = 0.0
    den = 0.0
    for i in range(rf.size):
        if pf[i] > 0.0:
            num += wf[i] * gf[i] * tf[i]
            den += wf[i] * rf[i] * tf[i]
    return r_mean, num, den


@numba.njit(cache=True)
def _update(p, t, g, tau, dp_idx, dp_val):  # pragma: no cover - jitted
    """p -= tau t, clip at 0, re-enter overlapping points.

    Returns (number of cells whose change departs from -tau t, overlap flag); those
    cells and departures are written to dp_idx, dp_val.
    """
    pf, tf, gf = p.ravel(), t.ravel(), g.ravel()
    m = 0
    overlap = False
    for i in range(pf.size):
        if pf[i] > 0.0:
            v = pf[i] - tau * tf[i]
            if v <= 0.0:
                dp_idx[m] = i
                dp_val[m] = -v
                m += 1
                v = 0.0
            pf[i] = v
        elif gf[i] < 0.0:
            pf[i] = -tau * gf[i]
            dp_idx[m] = i
            dp_val[m] = pf[i] + tau * tf[i]
            m += 1
            overlap = True
    return m, overlap


@numba.njit(cache=True, inline="always")
def _mirror(i, i0, mode):  # pragma: no cover - jitted
    """Index distance from cell i to the mirror image of cell i0 (-1: no image).

    ``mode`` 0 plain (no image), 1 "hs" (plane on the boundary before cell 0),
    2 "ws" (plane through cell 0, which is its own image).
    """
    if mode == 1:
        return i + i0 + 1
    if mode == 2 and i0 > 0:
        return i + i0
    return -1


@numba.njit(cache=True)
def _add_cells(u, quad, idx, val, m, mode_x, mode_y):  # pragma: no cover - jitted
    """u += sum_k val[k] K(., cell idx[k]), mirror images per axis mode (0 plain, 1 hs, 2 ws)."""
    nx, ny = u.shape
    for k in range(m):
        i0 = idx[k] // ny
        j0 = idx[k] % ny
        v = val[k]
        for i in range(nx):
            di = abs(i - i0)
            ei = _mirror(i, i0, mode_x)
            for j in range(ny):
                dj = abs(j - j0)
                ej = _mirror(j, j0, mode_y)
                s = quad[di, dj]
                if ej >= 0:
                    s += quad[di, ej]
                if ei >= 0:
                    s += quad[ei, dj]
                    if ej >= 0:
                        s += quad[ei, ej]
                u[i, j] += v * s


def _lost(it: int) -> Exception:
    from .errors import ContactLostError

    return ContactLostError(
        f"the surfaces separated everywhere after {it} iterations: no contact at this "
        "approach; increase the approach or check the sign of the roughness"
    )
