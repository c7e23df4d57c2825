"""Compiled (numba) kernels of the elastic line model (:mod:`filters.elastic_line`).

The unknowns of one wheel position are, for the strips j = 0..n-1 (length h [m],
centres x'_j = (j - J) h from the wheel centre, n = 2J + 1), the line load w_j >= 0
[N/m] and the half-width b_j = beta_j h [m] of the semi-elliptical lateral pressure

    p_j(y) = w_j (2 / (pi b_j^2)) sqrt(b_j^2 - y^2),     b_j^2 = kap_j w_j.

They minimise the discrete complementary energy (per unit strip length)

    Pi = 1/2 sum_i sum_j w_i w_j E_ij / c - sum_i w_i (e_i + delta)
         + sum_i w_i beta_i^2 h^2 / (8 R_t),                                       (K1)

c = pi E', e_i = r_i - x'_i^2 / (2R), E_ij = E(|i - j|, beta_i, beta_j) the energy
coefficient of two strips and E_ii = S(beta_i) the self coefficient (module docstring
of :mod:`filters.elastic_line`, Eq. 6). Its gradient is

    g_i = sum_j E_ij w_j / c - e_i - delta + beta_i^2 h^2 / (8 R_t)               (K2)
    l_i = sum_{j != i} w_j dE_ij/dbeta_i / c + w_i S'(beta_i) / (2c)
          + beta_i h^2 / (4 R_t)                                                   (K3)

(dPi/dw_i = g_i, dPi/dbeta_i = w_i l_i): the model's equations are g_i = 0 and l_i = 0
where w_i > 0, and g_i >= 0 where w_i = 0 (there beta = 0 and g_i is the gap on the
centre line). Under load control h sum_j w_j = P and delta is the multiplier.

Tables (built by :mod:`filters.elastic_line`): cubic B-spline coefficients of E(k, ., .)
for k >= 1 on the grid s = asinh(beta / beta_c) / ds (``tab[g, l, k]``, the strip offset
k last so that neighbouring strips read neighbouring memory; g = 0 is the mirror of
s = ds, E being even in both widths); ``tabz[l, k]`` the coefficients at zero test
width (the centre line); ``selft`` those of S~(beta) = S(beta) + log(beta^2 /
(beta^2 + beta_c^2)) (S has the thin-strip singularity -2 log beta). The splines are
C2, so the Hessian used below is the exact derivative of the gradient solved.

Solver (:func:`solve_strips`): Newton's method on (K1) in the variables (w, kap) of the
strips in contact (kap = b^2 / w keeps b -> 0 as w -> 0 at the contact edges), the
Hessian by the chain rule from (w, beta), Jacobi-scaled Cholesky with a Levenberg shift
while it is not positive definite, and an Armijo back-tracking line search on the
energy (on the load constraint under load control). Strips enter where the centre line
penetrates, once the others are nearly balanced, and leave where their load would turn
negative. Only the strips that can touch are assembled: the elastic displacement is
positive, so a strip with e_j + delta <= 0 cannot be in contact; the range [lo, hi]
spans those (plus one strip each side) and is re-checked after convergence. Converged:
the KKT residual within ``tol`` delta_ref; at the rounding floor (a Newton step whose
predicted energy decrease is below FLOOR_EPS |Pi| and that no back-tracking makes
halve the residual) within FLOOR_TOL ``tol`` delta_ref.

Stable API (float64 arrays; all ``@njit(cache=True)``):

``solve_strips(e, w, kap, delta, load_mode, load, geo, tab, tabz, selft, grid, tol, max_iter, ws)``
    One wheel position: updates ``w`` and ``kap`` in place (their entry values are the
    first guess; strips with w > 0 start in contact; kap <= 0 means kappa); returns
    (delta, force [N], iterations, flags).
``force_at(r, dx, xc, delta, J, w, kap, geo, tab, tabz, selft, grid, tol, max_iter, ws)``
    The contact force [N] at approach ``delta`` [m] with the wheel centre at ``xc`` [m]
    measured from the first roughness sample, from the raw roughness ``r`` (spacing
    ``dx``) under the wheel, linearly interpolated at the strip centres, which move
    with the wheel; ``w`` and ``kap`` hold the previous evaluation's solution (warm
    start) and are updated. Returns (force, flags).
``workspace(n)``
    The scratch arrays ``ws`` for n = 2J + 1 strips.

``geo`` = [h, 1/(2R), kappa, 1/c, h^2/(8 R_t), delta_ref, w_ref] (kappa = 4 a b^2 /
(3 P0): the Hertz relation b^2 = kappa w of the smooth contact gives first guesses);
``grid`` = [1/ds, beta_c, 1/ds_self, last stencil row, last self stencil row].
``flags`` bits: 1 a strip at the end of the range can touch (widen: the contact may
reach beyond the strips), 2 a width of the final state beyond the tables (rebuild them
wider; an intermediate Newton iterate beyond them is clamped at their end and not
flagged), 4 the iteration cap was hit, 8 no descent step was found.

References
----------
See :mod:`filters.elastic_line`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["workspace", "solve_strips", "sweep", "force_at"]

FLAG_EDGE = 1
FLAG_TABLE = 2
FLAG_CAP = 4
FLAG_STALL = 8

_FAST = {"reassoc", "nsz", "arcp", "contract"}

#: Strips enter the contact once the residual of those in contact is below GATE delta_ref.
GATE = 1e-3
#: Largest factor by which kap may change in one Newton iteration.
KAP_STEP = 2.0
#: The rounding floor: when the Newton step's predicted energy decrease is below
#: FLOOR_EPS |Pi| (64 eps: no floating-point comparison of energies can confirm it) and
#: no step halves the KKT residual, the state is accepted if that residual is within
#: FLOOR_TOL times the tolerance (measured: 2.7 tol at the position of the block-braked
#: wheel roughness where the sweep stopped with "no descent step", N = 24, 73 strips in
#: range; FLOOR_TOL tol delta_ref is then 3.9e-12 m at 25 kN, tol = 1e-8).
FLOOR_EPS = 64.0 * 2.220446049250313e-16
FLOOR_TOL = 10.0


@njit(cache=True)
def workspace(n):
    """Scratch arrays for ``n`` strips."""
    return (
        np.empty(n),  # 0 g (K2)
        np.empty(n),  # 1 l (K3)
        np.empty((2 * n, 2 * n)),  # 2 Hessian on the active unknowns
        np.empty(n, dtype=np.int64),  # 3 stencil row per strip
        np.empty((n, 4)),  # 4 value weights
        np.empty((n, 4)),  # 5 first-derivative weights (per unit beta)
        np.empty((n, 4)),  # 6 second-derivative weights (per unit beta^2)
        np.empty((n, 3)),  # 7 self S, S', S''
        np.empty(n, dtype=np.int64),  # 8 active list
        np.empty(n),  # 9 e
        np.empty(n),  # 10 previous w (line search)
        np.empty(n),  # 11 beta
        np.empty(2 * n + 1),  # 12 rhs / step
        np.empty(2 * n + 1),  # 13 second rhs (load mode)
        np.empty(2 * n),  # 14 Jacobi scaling
        np.empty((2 * n, 2 * n)),  # 15 Cholesky factor
        np.empty(n, dtype=np.int64),  # 16 the step's active list
        np.empty(2 * n + 1),  # 17 the step
        np.empty(2 * n),  # 18 gradient in (w, kap)
        np.empty(n),  # 19 previous kap
        np.zeros(2, dtype=np.int64),  # 20 strip range [lo, hi]
    )


@njit(cache=True)
def _bspline(s, m, wv, wd, wdd, g1, g2):
    """Cubic B-spline weights at s (row m = floor(s)): value, d/dbeta and d2/dbeta2
    (chain factors g1 = ds/dbeta, g2 = d2s/dbeta2)."""
    f = s - m
    u = 1.0 - f
    f2 = f * f
    f3 = f2 * f
    wv[0] = u * u * u / 6.0
    wv[1] = (3.0 * f3 - 6.0 * f2 + 4.0) / 6.0
    wv[2] = (-3.0 * f3 + 3.0 * f2 + 3.0 * f + 1.0) / 6.0
    wv[3] = f3 / 6.0
    d0 = -0.5 * u * u
    d1 = 0.5 * (3.0 * f2 - 4.0 * f)
    d2 = 0.5 * (-3.0 * f2 + 2.0 * f + 1.0)
    d3 = 0.5 * f2
    gg = g1 * g1
    wd[0] = d0 * g1
    wd[1] = d1 * g1
    wd[2] = d2 * g1
    wd[3] = d3 * g1
    wdd[0] = u * gg + d0 * g2
    wdd[1] = (3.0 * f - 2.0) * gg + d1 * g2
    wdd[2] = (1.0 - 3.0 * f) * gg + d2 * g2
    wdd[3] = f * gg + d3 * g2


@njit(cache=True)
def _self_terms(beta, selft, inv_ds1, bc, nmax1, out):
    """S(beta), S'(beta), S''(beta) of the self coefficient (beta > 0) into ``out``;
    True when beta is beyond the table."""
    s = math.asinh(beta / bc) * inv_ds1
    m = int(s)
    over = m > nmax1
    if over:
        m = nmax1
        s = float(nmax1)
    b2 = beta * beta + bc * bc
    rb = math.sqrt(b2)
    g1 = inv_ds1 / rb
    g2 = -beta * inv_ds1 / (b2 * rb)
    f = s - m
    u = 1.0 - f
    f2 = f * f
    f3 = f2 * f
    c0, c1, c2, c3 = selft[m], selft[m + 1], selft[m + 2], selft[m + 3]
    v = (u * u * u * c0 + (3.0 * f3 - 6.0 * f2 + 4.0) * c1) / 6.0
    v += ((-3.0 * f3 + 3.0 * f2 + 3.0 * f + 1.0) * c2 + f3 * c3) / 6.0
    ds_ = 0.5 * (-u * u * c0 + (3.0 * f2 - 4.0 * f) * c1)
    ds_ += 0.5 * ((-3.0 * f2 + 2.0 * f + 1.0) * c2 + f2 * c3)
    dss = u * c0 + (3.0 * f - 2.0) * c1 + (1.0 - 3.0 * f) * c2 + f * c3
    d = ds_ * g1
    dd = dss * g1 * g1 + ds_ * g2
    # S = S~ - L, L = log(beta^2 / (beta^2 + bc^2))
    out[0] = v - math.log(beta * beta / b2)
    out[1] = d - (2.0 / beta - 2.0 * beta / b2)
    out[2] = dd + 2.0 / (beta * beta) + 2.0 * (bc * bc - beta * beta) / (b2 * b2)
    return over


@njit(cache=True)
def _coordinates(w, kap, lo, hi, geo, grid, selft, ws):
    """Widths (b^2 = kap w), stencil rows and weights, self terms of the strips
    lo..hi; returns the table flag."""
    beta, mrow, wv, wd, wdd, sv = ws[11], ws[3], ws[4], ws[5], ws[6], ws[7]
    h = geo[0]
    inv_ds, bc, inv_ds1 = grid[0], grid[1], grid[2]
    nmax, nmax1 = int(grid[3]), int(grid[4])
    flags = 0
    for i in range(lo, hi + 1):
        if w[i] > 0.0:
            b = math.sqrt(kap[i] * w[i]) / h
        else:
            b = 0.0
        beta[i] = b
        s = math.asinh(b / bc) * inv_ds
        m = int(s)
        if m > nmax:
            m = nmax
            s = float(nmax)
            flags |= FLAG_TABLE
        mrow[i] = m
        b2 = b * b + bc * bc
        rb = math.sqrt(b2)
        _bspline(s, m, wv[i], wd[i], wdd[i], inv_ds / rb, -b * inv_ds / (b2 * rb))
        if b > 0.0:
            if _self_terms(b, selft, inv_ds1, bc, nmax1, sv[i]):
                flags |= FLAG_TABLE
        else:
            sv[i, 0] = 0.0
            sv[i, 1] = 0.0
            sv[i, 2] = 0.0
    return flags


@njit(cache=True, fastmath=_FAST)
def _assemble(w, lo, hi, e, delta, geo, tab, tabz, ws, hessian, inactive):
    """Gradient (K2), (K3) of the strips in contact in lo..hi; with ``inactive`` the
    centre-line gap g of the others; with ``hessian`` the Hessian of (K1) in (w, beta)
    on the strips in contact (unknowns 0..na-1 their w in the order of ws[8], na..2na-1
    their beta). Returns na."""
    g, lt, H, mrow, wv, wd, wdd, sv, act, beta = (
        ws[0],
        ws[1],
        ws[2],
        ws[3],
        ws[4],
        ws[5],
        ws[6],
        ws[7],
        ws[8],
        ws[11],
    )
    inv_c, lat = geo[3], geo[4]  # lat = h^2 / (8 R_t)
    na = 0
    for j in range(lo, hi + 1):
        if w[j] > 0.0:
            act[na] = j
            na += 1
    for p in range(na):
        i = act[p]
        b = beta[i]
        g[i] = sv[i, 0] * w[i] * inv_c - e[i] - delta + lat * b * b
        lt[i] = 0.5 * w[i] * sv[i, 1] * inv_c + 2.0 * lat * b
    if hessian:
        m2 = 2 * na
        for p in range(m2):
            for q in range(m2):
                H[p, q] = 0.0
    for p in range(na):
        i = act[p]
        mi = mrow[i]
        wi = w[i]
        vi0, vi1, vi2, vi3 = wv[i, 0], wv[i, 1], wv[i, 2], wv[i, 3]
        di0, di1, di2, di3 = wd[i, 0], wd[i, 1], wd[i, 2], wd[i, 3]
        gi = 0.0
        li = 0.0
        hbi = 0.0
        for q in range(p + 1, na):
            j = act[q]
            k = j - i
            mj = mrow[j]
            wj = w[j]
            r0 = 0.0
            r1 = 0.0
            r2 = 0.0
            r3 = 0.0
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            s3 = 0.0
            t0 = 0.0
            t1 = 0.0
            t2 = 0.0
            t3 = 0.0
            for b in range(4):
                vj = wv[j, b]
                dj = wd[j, b]
                c0 = tab[mi, mj + b, k]
                c1 = tab[mi + 1, mj + b, k]
                c2 = tab[mi + 2, mj + b, k]
                c3 = tab[mi + 3, mj + b, k]
                r0 += vj * c0
                r1 += vj * c1
                r2 += vj * c2
                r3 += vj * c3
                s0 += dj * c0
                s1 += dj * c1
                s2 += dj * c2
                s3 += dj * c3
                if hessian:
                    ddj = wdd[j, b]
                    t0 += ddj * c0
                    t1 += ddj * c1
                    t2 += ddj * c2
                    t3 += ddj * c3
            ev = vi0 * r0 + vi1 * r1 + vi2 * r2 + vi3 * r3
            e_i = di0 * r0 + di1 * r1 + di2 * r2 + di3 * r3
            e_j = vi0 * s0 + vi1 * s1 + vi2 * s2 + vi3 * s3
            gi += ev * wj
            g[j] += ev * wi * inv_c
            li += e_i * wj
            lt[j] += e_j * wi * inv_c
            if hessian:
                e_ii = wdd[i, 0] * r0 + wdd[i, 1] * r1 + wdd[i, 2] * r2 + wdd[i, 3] * r3
                e_ij = di0 * s0 + di1 * s1 + di2 * s2 + di3 * s3
                e_jj = vi0 * t0 + vi1 * t1 + vi2 * t2 + vi3 * t3
                pb = na + p
                qb = na + q
                H[p, q] = ev * inv_c
                H[q, p] = ev * inv_c
                H[p, qb] = wj * e_j * inv_c  # d g_i / d beta_j
                H[qb, p] = wj * e_j * inv_c
                H[q, pb] = wi * e_i * inv_c  # d g_j / d beta_i
                H[pb, q] = wi * e_i * inv_c
                H[pb, qb] = wi * wj * e_ij * inv_c
                H[qb, pb] = wi * wj * e_ij * inv_c
                hbi += wj * e_ii
                H[qb, qb] += wi * wj * e_jj * inv_c
        g[i] += gi * inv_c
        lt[i] += li * inv_c
        if hessian:
            H[na + p, na + p] += wi * hbi * inv_c
    if inactive:
        for i in range(lo, hi + 1):
            if w[i] > 0.0:
                continue
            u = 0.0
            for q in range(na):
                j = act[q]
                k = j - i if j > i else i - j
                mj = mrow[j]
                u += w[j] * (
                    wv[j, 0] * tabz[mj, k]
                    + wv[j, 1] * tabz[mj + 1, k]
                    + wv[j, 2] * tabz[mj + 2, k]
                    + wv[j, 3] * tabz[mj + 3, k]
                )
            g[i] = u * inv_c - e[i] - delta
    if hessian:
        for p in range(na):
            i = act[p]
            wi = w[i]
            pb = na + p
            H[p, p] = sv[i, 0] * inv_c
            # d g_i / d beta_i = l_i + w_i S' / (2c)
            H[p, pb] = lt[i] + 0.5 * wi * sv[i, 1] * inv_c
            H[pb, p] = H[p, pb]
            H[pb, pb] += 0.5 * wi * wi * sv[i, 2] * inv_c + 2.0 * lat * wi
    return na


@njit(cache=True)
def _energy(w, lo, hi, e, delta, load_mode, geo, ws):
    """The energy to decrease: Pi of (K1) (approach) or Pi + delta sum w (load control,
    at fixed sum w), from the gradient: sum_j E_ij w_j / c = g_i + e_i + delta - lat b^2."""
    g, beta = ws[0], ws[11]
    lat = geo[4]
    pi = 0.0
    for i in range(lo, hi + 1):
        if w[i] > 0.0:
            b2 = lat * beta[i] * beta[i]
            u = g[i] + e[i] + delta - b2
            pi += w[i] * (0.5 * u - e[i] + b2)
            if not load_mode:
                pi -= w[i] * delta
    return pi


@njit(cache=True)
def _cholesky_back(L, m, rhs):
    """Solve L L^T x = rhs with the lower factor L (rhs overwritten)."""
    for i in range(m):
        s = rhs[i]
        for k in range(i):
            s -= L[i, k] * rhs[k]
        rhs[i] = s / L[i, i]
    for i in range(m - 1, -1, -1):
        s = rhs[i]
        for k in range(i + 1, m):
            s -= L[k, i] * rhs[k]
        rhs[i] = s / L[i, i]


@njit(cache=True, fastmath=_FAST)
def _factor(H, dsc, mu, L, m):
    """Cholesky factor of the Jacobi-scaled, shifted D H D + mu I into L; False if not
    positive definite."""
    for j in range(m):
        s = H[j, j] * dsc[j] * dsc[j] + mu
        for k in range(j):
            s -= L[j, k] * L[j, k]
        if not (s > 0.0) or not math.isfinite(s):
            return False
        dj = math.sqrt(s)
        L[j, j] = dj
        inv = 1.0 / dj
        for i in range(j + 1, m):
            s = H[i, j] * dsc[i] * dsc[j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s * inv
    return True


@njit(cache=True)
def _chain_rule(H, w, kap, act, na, beta, lt, by_strip):
    """The Hessian H (2 na x 2 na) of the energy in (w, beta) of the strips in contact
    ``act[:na]``, transformed in place to (w, kap) by the chain rule: beta = sqrt(kap w)/h,
    dbeta/dw = beta/(2w), dbeta/dkap = beta/(2 kap), plus the gradient dPi/dbeta =
    w lt times the second derivatives of beta. ``beta`` and ``lt`` are indexed by strip
    (``by_strip``: entry act[p]) or by position p in the active set."""
    m2 = 2 * na
    for p in range(na):
        i = act[p]
        j = i if by_strip else p
        b = beta[j]
        ap = b / (2.0 * w[i])
        cp = b / (2.0 * kap[i])
        pb = na + p
        for q in range(m2):
            H[p, q] += ap * H[pb, q]
        for q in range(m2):
            H[q, p] += ap * H[q, pb]
        for q in range(m2):
            H[pb, q] *= cp
        for q in range(m2):
            H[q, pb] *= cp
        gb = w[i] * lt[j]  # dPi/dbeta
        H[p, p] -= gb * b / (4.0 * w[i] * w[i])
        cross = gb * b / (4.0 * w[i] * kap[i])
        H[p, pb] += cross
        H[pb, p] += cross
        H[pb, pb] -= gb * b / (4.0 * kap[i] * kap[i])


@njit(cache=True)
def _newton_step(w, kap, na, load_mode, load, geo, ws):
    """Newton step of (K1) in (w, kap) of the strips in contact into ws[17]:
    [dw (na), dkap (na), ddelta]. Returns the directional derivative of the energy
    along it (< 0: descent), or +inf when no factorisation was found.

    The (w, beta) Hessian of :func:`_assemble` is transformed in place by the chain rule
    (beta = sqrt(kap w)/h: dbeta/dw = beta/(2w), dbeta/dkap = beta/(2 kap), plus the
    gradient times the second derivatives of beta). Under load control the step keeps
    h sum w = P (the bordered system by its Schur complement).
    """
    g, lt, H, act, beta = ws[0], ws[1], ws[2], ws[8], ws[11]
    rhs, rhs2, dsc, L, step, gv = ws[12], ws[13], ws[14], ws[15], ws[17], ws[18]
    h = geo[0]
    m2 = 2 * na
    _chain_rule(H, w, kap, act, na, beta, lt, True)
    for p in range(na):
        i = act[p]
        gb = w[i] * lt[i]  # dPi/dbeta
        gv[p] = g[i] + gb * beta[i] / (2.0 * w[i])  # dPi/dw at fixed kap
        gv[na + p] = gb * beta[i] / (2.0 * kap[i])  # dPi/dkap
    for p in range(m2):
        d = H[p, p]
        dsc[p] = 1.0 / math.sqrt(d) if d > 0.0 else 1.0
    mu = 0.0
    ok = _factor(H, dsc, mu, L, m2)
    tries = 0
    while not ok:
        tries += 1
        if tries > 14:
            return np.inf
        mu = 1e-8 if mu == 0.0 else 10.0 * mu
        ok = _factor(H, dsc, mu, L, m2)
    for p in range(m2):
        rhs[p] = -gv[p] * dsc[p]
    _cholesky_back(L, m2, rhs)
    dd = 0.0
    if load_mode:
        tot = 0.0
        for p in range(na):
            tot += w[act[p]]
            rhs2[p] = dsc[p]  # d(dPi/dw)/d delta = -1: the multiplier's column
        for p in range(na, m2):
            rhs2[p] = 0.0
        _cholesky_back(L, m2, rhs2)
        num = load / h - tot
        den = 0.0
        for p in range(na):
            num -= dsc[p] * rhs[p]
            den += dsc[p] * rhs2[p]
        dd = num / den if den != 0.0 else 0.0
        for p in range(m2):
            rhs[p] += dd * rhs2[p]
    slope = 0.0
    for p in range(m2):
        step[p] = rhs[p] * dsc[p]
        slope += gv[p] * step[p]
    step[m2] = dd
    return slope


@njit(cache=True)
def _kkt(w, lo, hi, ws, penetration=True):
    """Largest KKT residual [m]: g and l beta in contact, and (with ``penetration``) the
    penetration -g elsewhere."""
    g, lt, beta = ws[0], ws[1], ws[11]
    worst = 0.0
    for i in range(lo, hi + 1):
        if w[i] > 0.0:
            a = max(abs(g[i]), abs(lt[i]) * beta[i])
        elif penetration and g[i] < 0.0:
            a = -g[i]
        else:
            a = 0.0
        if a > worst:
            worst = a
    return worst


@njit(cache=True)
def _enter(w, kap, i, g_i, lo, hi, geo, grid, selft, ws):
    """A strip whose centre line penetrates (g_i < 0) enters with the load that closes
    its own gap, w = -g c / S(beta) (a few fixed-point steps), and the kap of its
    nearest neighbour in contact (kappa without one)."""
    h, kappa, inv_c, w_ref = geo[0], geo[2], geo[3], geo[6]
    kn = kappa
    for d in range(1, hi - lo + 1):
        if i - d >= lo and w[i - d] > 0.0:
            kn = kap[i - d]
            break
        if i + d <= hi and w[i + d] > 0.0:
            kn = kap[i + d]
            break
    kap[i] = kn
    wi = 1e-3 * w_ref
    tmp = ws[7][i]
    for _ in range(4):
        _self_terms(math.sqrt(kn * wi) / h, selft, grid[2], grid[1], int(grid[4]), tmp)
        wi = -g_i / (tmp[0] * inv_c)
    w[i] = min(wi, w_ref)


@njit(cache=True)
def _range(e, w, delta, lo, hi, n):
    """The strip range: lo..hi extended to every strip that can touch (e + delta > 0,
    or in contact) plus one each side; returns (lo, hi, changed, at the end)."""
    a = n
    b = -1
    for i in range(n):
        if w[i] > 0.0 or e[i] + delta > 0.0:
            if i < a:
                a = i
            b = i
    if b < 0:
        return lo, hi, False, False
    a = max(a - 1, 0)
    b = min(b + 1, n - 1)
    nlo = min(lo, a)
    nhi = max(hi, b)
    at_end = (a == 0) or (b == n - 1)
    return nlo, nhi, (nlo != lo) or (nhi != hi), at_end


@njit(cache=True)
def _deepest(e):
    k = 0
    for i in range(e.size):
        if e[i] > e[k]:
            k = i
    return k


@njit(cache=True)
def _rescale(w, lo, hi, load, h):
    tot = 0.0
    for i in range(lo, hi + 1):
        tot += w[i]
    if tot > 0.0:
        c = load / (h * tot)
        for i in range(lo, hi + 1):
            w[i] *= c
    return tot > 0.0


@njit(cache=True)
def solve_strips(e, w, kap, delta, load_mode, load, geo, tab, tabz, selft, grid, tol, max_iter, ws):
    """Contact of one wheel position on the strips (module docstring).

    ``e``: e_i = r_i - x'_i^2 / (2R) [m] (n = 2J + 1 strips); ``w`` [N/m] and ``kap``
    (b^2 = kap w [m^3/N]) are the first guess on entry (strips with w > 0 in contact;
    kap <= 0: kappa) and the solution on exit; ``delta`` [m] imposed (approach mode) or
    first guess (load mode); ``load`` P [N]; ``tol`` relative to delta_ref = geo[5].
    Returns (delta, force [N], iterations, flags).
    """
    n = e.size
    h, kappa, d_ref, w_ref = geo[0], geo[2], geo[5], geo[6]
    tol_abs = tol * d_ref
    w_prev, k_prev, step_act, step = ws[10], ws[19], ws[16], ws[17]
    act = ws[8]
    g = ws[0]
    flags = 0
    for i in range(n):
        if not (kap[i] > 0.0):
            kap[i] = kappa
    # strip range: the previous contact and every strip that can touch
    lo = n
    hi = -1
    for i in range(n):
        if w[i] > 0.0:
            lo = min(lo, i)
            hi = max(hi, i)
    if not load_mode:
        lo, hi, _, end = _range(e, w, delta, lo if hi >= 0 else n - 1, hi if hi >= 0 else 0, n)
        if hi < lo:
            for i in range(n):
                w[i] = 0.0
            return delta, 0.0, 0, 0
    if hi < 0:
        k = _deepest(e)
        w[k] = load / h if load_mode else 1e-3 * w_ref
        lo = k
        hi = k
    if load_mode:
        lo, hi, _, end = _range(e, w, delta, lo, hi, n)
        _rescale(w, lo, hi, load, h)
    for i in range(n):
        if i < lo or i > hi:
            w[i] = 0.0
    it = 0
    converged = False
    fresh = False  # the gradient and Hessian at the current point are in ws
    # the table flag of the last evaluated coordinates: an intermediate iterate whose
    # widths leave the tables (clamped at their end) is no failure when the final state
    # is inside them
    table = 0
    floor = False  # the last line search ended at the rounding floor (FLOOR_EPS)
    while it <= max_iter:
        if not fresh:
            table = _coordinates(w, kap, lo, hi, geo, grid, selft, ws)
            na = _assemble(w, lo, hi, e, delta, geo, tab, tabz, ws, True, True)
        fresh = False
        worst = _kkt(w, lo, hi, ws)
        pen = False
        for i in range(lo, hi + 1):
            if w[i] <= 0.0 and g[i] < -tol_abs:
                pen = True
                break
        if (worst <= tol_abs or (floor and worst <= FLOOR_TOL * tol_abs)) and not pen:
            # converged on this range: can the contact reach beyond it?
            lo2, hi2, changed, end = _range(e, w, delta, lo, hi, n)
            if end:
                flags |= FLAG_EDGE
            if not changed:
                converged = True
                break
            lo, hi = lo2, hi2
            floor = False
            continue
        floor = False
        if pen and (na == 0 or _kkt(w, lo, hi, ws, False) <= GATE * d_ref):
            for i in range(lo, hi + 1):
                if w[i] <= 0.0 and g[i] < -tol_abs:
                    _enter(w, kap, i, g[i], lo, hi, geo, grid, selft, ws)
            if load_mode:
                _rescale(w, lo, hi, load, h)
            continue
        if na == 0:
            converged = True  # approach mode: the contact is lost entirely (F = 0)
            break
        it += 1
        pi0 = _energy(w, lo, hi, e, delta, load_mode, geo, ws)
        slope = _newton_step(w, kap, na, load_mode, load, geo, ws)
        if not (slope < 0.0):
            flags |= FLAG_STALL
            break
        for i in range(lo, hi + 1):
            w_prev[i] = w[i]
            k_prev[i] = kap[i]
        d_prev = delta
        n_step = na
        for p in range(na):
            step_act[p] = act[p]
        alpha = 1.0
        accepted = False
        for _ in range(30):
            for p in range(n_step):
                j = step_act[p]
                v = w_prev[j] + alpha * step[p]
                w[j] = v if v > 0.0 else 0.0
                # kap moves by at most a factor KAP_STEP per iteration (its Newton step is
                # wild for strips that have just entered with little load)
                kj = k_prev[j] + alpha * step[n_step + p]
                kap[j] = min(max(kj, k_prev[j] / KAP_STEP), k_prev[j] * KAP_STEP)
            delta = d_prev + alpha * step[2 * n_step]
            if load_mode and not _rescale(w, lo, hi, load, h):
                alpha *= 0.5
                continue
            table = _coordinates(w, kap, lo, hi, geo, grid, selft, ws)
            na = _assemble(w, lo, hi, e, delta, geo, tab, tabz, ws, True, True)
            pi1 = _energy(w, lo, hi, e, delta, load_mode, geo, ws)
            if pi1 <= pi0 + 1e-4 * alpha * slope:
                accepted = True
                break
            # near the solution the energy change drowns in rounding: accept a step that
            # does not raise it beyond that and halves the KKT residual
            if pi1 - pi0 <= 1e-12 * (abs(pi0) + abs(pi1)) and _kkt(w, lo, hi, ws) < 0.5 * worst:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            for i in range(lo, hi + 1):
                w[i] = w_prev[i]
                kap[i] = k_prev[i]
            delta = d_prev
            if -slope <= FLOOR_EPS * abs(pi0) and worst <= FLOOR_TOL * tol_abs:
                floor = True  # back at the last state: checked again at FLOOR_TOL
                continue
            flags |= FLAG_STALL
            break
        fresh = True
    if not converged and not (flags & FLAG_STALL):
        flags |= FLAG_CAP
    flags |= table
    tot = 0.0
    for i in range(n):
        tot += w[i]
    ws[20][0] = lo
    ws[20][1] = hi
    return delta, h * tot, it, flags


@njit(cache=True)
def _strip_gaps(r, dx, xc, J, geo, e):
    """e_q = r(xc + x'_q) - x'_q^2 / (2R), x'_q = (q - J) h (r linearly interpolated);
    returns max e."""
    h, inv_2r = geo[0], geo[1]
    nr = r.size
    emax = -1e300
    for q in range(2 * J + 1):
        x = (q - J) * h
        t = (xc + x) / dx
        if t <= 0.0:
            v = r[0]
        elif t >= nr - 1:
            v = r[nr - 1]
        else:
            i = int(t)
            f = t - i
            v = r[i] * (1.0 - f) + r[i + 1] * f
        v -= x * x * inv_2r
        e[q] = v
        if v > emax:
            emax = v
    return emax


@njit(cache=True)
def _cold_start(e, w, kap, delta, load_mode, load, geo):
    """First guess without a previous solution: the Hertz line load of the local
    interpenetration, w = w_ref max(0, 2 (e + delta) / delta_ref - 1), with the Hertz
    widths (kap = kappa); scaled to the load under load control."""
    n = e.size
    h, kappa, d_ref, w_ref = geo[0], geo[2], geo[5], geo[6]
    tot = 0.0
    for q in range(n):
        v = 2.0 * (e[q] + delta) / d_ref - 1.0
        w[q] = w_ref * v if v > 0.0 else 0.0
        tot += w[q]
        kap[q] = kappa
    if load_mode and tot > 0.0:
        c = load / (h * tot)
        for q in range(n):
            w[q] *= c


@njit(cache=True, nogil=True)
def sweep(r, dx, centres, J, load_mode, load, delta0, geo, tab, tabz, selft, grid, tol, max_iter):
    """Solve every wheel-centre position (``centres`` [m] from the first roughness sample).

    Warm start: each position starts from the previous one's loads, kap (on the strips,
    which move with the wheel) and approach; the first position, any more than J/4
    strips from the previous one, and any whose warm start fails, start from the Hertz
    line load of the local interpenetration. Returns per position delta [m], force [N],
    iterations, flags, and the first and last contacting strip offsets j (first > last
    without contact).
    """
    npos = centres.size
    n = 2 * J + 1
    ws = workspace(n)
    e = ws[9]
    w = np.zeros(n)
    kap = np.full(n, geo[2])
    delta_out = np.empty(npos)
    force_out = np.empty(npos)
    iters = np.zeros(npos, dtype=np.int64)
    flags = np.zeros(npos, dtype=np.int64)
    first = np.full(npos, n, dtype=np.int64)
    last = np.full(npos, -n, dtype=np.int64)
    h = geo[0]
    delta = delta0
    for p in range(npos):
        xc = centres[p]
        emax = _strip_gaps(r, dx, xc, J, geo, e)
        cold = p == 0 or abs(xc - centres[p - 1]) > 0.25 * J * h
        it = 0
        for _ in range(2):  # the warm start, and the cold start if that fails
            if cold:
                if load_mode:
                    delta = delta0 - emax
                _cold_start(e, w, kap, delta if load_mode else delta0, load_mode, load, geo)
            d, f, it1, fl = solve_strips(
                e,
                w,
                kap,
                delta if load_mode else delta0,
                load_mode,
                load,
                geo,
                tab,
                tabz,
                selft,
                grid,
                tol,
                max_iter,
                ws,
            )
            it += it1
            if cold or not (fl & (FLAG_STALL | FLAG_CAP)):
                break
            cold = True
        if load_mode:
            delta = d
        delta_out[p] = d
        force_out[p] = f
        iters[p] = it
        flags[p] = fl
        for q in range(n):
            if w[q] > 0.0:
                if first[p] == n:
                    first[p] = q - J
                last[p] = q - J
    return delta_out, force_out, iters, flags, first, last


@njit(cache=True)
def force_at(r, dx, xc, delta, J, w, kap, geo, tab, tabz, selft, grid, tol, max_iter, ws):
    """Contact force [N] at approach ``delta`` [m], wheel centre ``xc`` [m] from r[0].

    The strips move with the wheel (centres xc + j h, j = -J..J); ``w``, ``kap`` (2J + 1
    each) are the previous evaluation's solution on entry (warm start) and this one's on
    exit. Returns (force, flags); force 0 without contact.
    """
    e = ws[9]
    _strip_gaps(r, dx, xc, J, geo, e)
    anyw = False
    for i in range(2 * J + 1):
        if w[i] > 0.0:
            anyw = True
            break
    if not anyw:  # first call, or after a loss of contact
        _cold_start(e, w, kap, delta, False, 0.0, geo)
    _, f, _, fl = solve_strips(
        e, w, kap, delta, False, 0.0, geo, tab, tabz, selft, grid, tol, max_iter, ws
    )
    return f, fl
