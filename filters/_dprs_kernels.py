"""Compiled (numba) kernels of the 3-D DPRS model (private to :mod:`filters.dprs`).

The springs sit on a grid over the integration area: columns are the profile samples
x_i (spacing dx) inside the window |x_i - x_c| <= a', rows are lateral positions y_j
(spacing dy). The gap of spring (i, j) with the wheel at approach 0 is

    s_ij = (x_i - x_c)^2 / (2 R_x') + y_j^2 / (2 R_y') - r(x_i, y_j)       [m],

with r(x_i, y_j) interpolated linearly between the two measured lines that bracket y_j
(``line[j]`` and ``line[j] + 1`` with weight ``frac[j]`` on the second). Each spring
carries ``k dA w_j max(0, delta - s_ij)`` [N], where ``w_j`` is 1, or 2 for a row that
stands for itself and its mirror image (identical lines folded about y = 0). The total
force F(delta) is convex, non-decreasing and piecewise linear in delta; its root for a
given load is found exactly by Newton's method on the active set (the argument of
:mod:`filters._mattress_kernels` carries over unchanged to positive weights: after the
first step every iterate lies at or right of the root, the active sets are nested and
shrink, and a step that keeps the active weight unchanged lands on the root).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._mattress_kernels import count_iterations, window_indices

_FAST = {"reassoc", "nsz", "arcp", "contract"}


@njit(cache=True, fastmath=_FAST)
def _active(s, w, delta):
    """Active weight sum(w_i) and weighted gap sum(w_i s_i) over springs with delta > s_i."""
    n = 0.0
    total = 0.0
    for i in range(s.size):
        v = s[i]
        if delta > v:
            n += w[i]
            total += w[i] * v
    return n, total


@njit(cache=True)
def _solve_load(s, w, target, guess):
    """Exact delta with sum w_i max(0, delta - s_i) = target [m] > 0; (delta, iterations).

    ``iterations`` is negative when the cap was hit (non-finite input).
    """
    delta = guess
    n, total = _active(s, w, delta)
    it = 0
    cap = s.size + 3
    while it <= cap:
        if n == 0.0:
            # No spring in contact: jump to an upper bound of the root,
            # min(s) + target / w_min (there the lowest spring alone carries >= target).
            smin = s[0]
            wmin = w[0]
            for i in range(1, s.size):
                if s[i] < smin:
                    smin = s[i]
                if w[i] < wmin:
                    wmin = w[i]
            delta = smin + target / wmin
            n, total = _active(s, w, delta)
            it += 1
            continue
        new = (target + total) / n
        it += 1
        n2, total2 = _active(s, w, new)
        if n2 == n:
            return new, it
        delta = new
        n = n2
        total = total2
    return delta, -it


@njit(cache=True)
def sweep(
    r,
    line,
    frac,
    yrow,
    wrow,
    folded,
    dx,
    centres,
    half_window,
    inv_2rx,
    inv_2ry,
    k_da,
    load,
    delta0,
    mode_load,
    delta_start,
):
    """Solve the DPRS balance at every wheel-centre position.

    ``r``: roughness lines (n_x, n_lines) [m] on x_i = i dx; ``line``, ``frac``: per row
    the lower bracketing line and the interpolation weight of the upper one; ``yrow``
    rows' lateral positions [m]; ``wrow`` row weights (1 or 2); ``folded`` True when
    the rows are y_j >= 0 standing for both signs (row 0 at y = 0 is then no edge);
    ``centres`` wheel-centre
    positions relative to x[0] [m]; ``half_window`` a' [m]; ``inv_2rx`` = 1/(2 R_x'),
    ``inv_2ry`` = 1/(2 R_y') [1/m]; ``k_da`` = k dx dy [N/m]; ``load`` P0 [N];
    ``delta0`` imposed approach [m]; ``mode_load`` True for constant load.

    Returns per position: delta [m], force [N], iterations, contact cell count, flags
    (bit 1: a spring in the first or last window column is in contact; bit 2: the
    window was clipped by the profile end; bit 4: a spring in an outermost row is in
    contact; bit 8: iteration cap hit).
    """
    npos = centres.size
    nx = r.shape[0]
    ny = yrow.size
    delta_out = np.empty(npos)
    force_out = np.empty(npos)
    iters = np.zeros(npos, dtype=np.int64)
    ncontact = np.zeros(npos, dtype=np.int64)
    flags = np.zeros(npos, dtype=np.int64)
    wx = half_window / dx
    mmax = int(2.0 * wx) + 3
    s = np.empty(mmax * ny)
    wt = np.empty(mmax * ny)
    gy = np.empty(ny)
    for j in range(ny):
        gy[j] = yrow[j] * yrow[j] * inv_2ry
    guess = delta_start
    for p in range(npos):
        c = centres[p] / dx
        ilo, ihi, clipped = window_indices(c, wx, nx)
        m = ihi - ilo + 1
        k = 0
        for a in range(m):
            i = ilo + a
            t = (i - c) * dx
            gx = t * t * inv_2rx
            for j in range(ny):
                lo = line[j]
                f = frac[j]
                rij = r[i, lo] if f == 0.0 else (1.0 - f) * r[i, lo] + f * r[i, lo + 1]
                s[k] = gx + gy[j] - rij
                wt[k] = wrow[j]
                k += 1
        sv = s[:k]
        wv = wt[:k]
        if mode_load:
            delta, it = _solve_load(sv, wv, load / k_da, guess)
            count_iterations(iters, flags, p, it, 8)
            guess = delta
        else:
            delta = delta0
        n, total = _active(sv, wv, delta)
        force_out[p] = k_da * (n * delta - total)
        delta_out[p] = delta
        cnt = 0
        edge_x = False
        edge_y = False
        for a in range(m):
            for j in range(ny):
                if delta > sv[a * ny + j]:
                    cnt += 1
                    if a == 0 or a == m - 1:
                        edge_x = True
                    if j == ny - 1 or (j == 0 and not folded):
                        edge_y = True
        ncontact[p] = cnt
        if edge_x:
            flags[p] |= 1
            if clipped:
                flags[p] |= 2
        if edge_y:
            flags[p] |= 4
    return delta_out, force_out, iters, ncontact, flags
