"""Compiled (numba) time-domain law of the elastic line.

The kernel of :func:`filters.elastic_line.time_domain_law`.

The law gives the contact force F(x_c, delta) of the elastic line model (the strips of
:mod:`filters._elastic_line_kernels`, solved at imposed approach, moving with the wheel:
centres x_c + (j - J) h, the roughness linearly interpolated there) at every force
evaluation of the time stepping, four per step, in pairs at the same x_c (the RK4 stages
at t + dt/2, and t + dt with the next step's first). Each evaluation continues from the
previous one's solution z = (w, kap) of the strips in contact. Between the pairs the wheel
moves by V dt / 2 (0.35 mm at 100 km/h and 40 kHz: 0.7 strip lengths at 25 kN, N = 8),
so the strips sample new roughness and on rough profiles the active set changes there;
within a pair only the approach changes (by up to some per cent of delta0). The steps:

1. a *linear predictor*: the stored factorisation M = L L^T of the Newton matrix (the
   Hessian of the energy (K1) in (w, kap), Jacobi-scaled) applied to the change of the
   data, z1 = z + M^-1 [e' - e + delta' - delta; 0] (the gradient (K2) depends on the
   strip gaps e and on delta only through -e_i - delta);
2. *simplified Newton corrections* z_(k+1) = z_k - M^-1 G(z_k) with the exact gradient G
   of (K2, K3) at the data of this evaluation, evaluated from *cached influence
   coefficients*: for every pair of strips in contact the energy coefficient E(k, beta_i,
   beta_j) and its first and second derivatives in the two widths at the widths of the
   last refresh (the B-spline tables read once), so that the gradient is their
   second-order Taylor expansion (widths within RHO = 2 % of the cached ones: the
   truncation is (2e-2)^3 / 6 of the coefficient's scale, about 1e-6) and the self
   coefficient its regular part expanded the same way plus the exact logarithm;
3. the *error check*: the change d = h sum (|dw| + w |dkap| / kap) of a correction
   measures the force error of the state it corrects (the sum of the absolute changes:
   a correction that moves load between strips changes the total little while the
   state is still far from the solution; a relative change of kap counts as the same
   relative change of the load, both entering through the width); the corrected
   state's error is then about d theta / (1 - theta) for a contraction theta per
   correction (Hairer and Wanner, section IV.8), theta = d_k / d_(k-1) measured on the
   current factorisation, or THETA_FIRST = 0.9 assumed for its first correction (the
   one after the predictor then passes when d <= force_tol / 9: a smooth profile). The
   state is accepted when d and that estimate are within SAFETY = 1/2 of ``force_tol``
   (P0 ``force_tol``, N) and the widths are within RHO_ACCEPT = 0.5 % of the cached
   ones (the cached first derivatives in the widths are exact to first order: the (K3)
   residual errs by the square of the offset; else the coefficients are refreshed there
   and the corrections go on). Strips whose load
   turns negative leave, strips whose centre-line gap (the cached influence of the
   loaded strips at zero test width) closes enter (the exact solver's rule), and the
   factorisation and the coefficients are refreshed at the current state (the exact
   Hessian there), as they are when the widths leave their 2 % or the corrections
   contract by less than 4 per step;
4. the *fall-back*: when the corrections do not meet the check within MAX_CORRECTIONS
   (after a refresh), or the wheel has moved by more than a quarter strip since the
   last evaluation and the last such attempt failed (the next SKIP_AFTER_FAIL new
   positions then skip the attempt: on rough profiles the active set changes at every
   new position), the evaluation is solved afresh by the exact solver
   (:func:`filters._elastic_line_kernels.solve_strips`, Newton with line search and
   active-set updates to 1e-8 delta0), warm-started from the previous solution, then
   refactorised (a width beyond the tables at an intermediate iterate is no failure:
   the refresh evaluates the coordinates at the converged state and fails only there).
   The first evaluation, and the first after a loss of contact, are such full solves
   (from the Hertz line load of the local interpenetration).

So the force returned is the exact per-step solution's within the check's bound.
Measured against a cold-started exact solve at the same (x_c, delta), every evaluation
of 2000-step runs (8040 evaluations each, the static bisection's included) of the seed's
Fig. 9 scenes: at most 1.1e-6 P0 on Fig. 9a (block-braked wheel, 100 km/h), 3.2e-7 P0
on Fig. 9b (corrugated rail, 140 km/h), 6.5e-8 P0 on the dipped joint, under force_tol
= 1e-5 (``tests/filters/test_elastic_line_law.py`` checks 600-step runs).

Cost (``validation/benchmarks/bench_elastic_line.py``, 25 kN, 40 kHz, one core of a
loaded 2-core machine, the interaction's strips, a' = 4 a0: 69 strips): 28 us per
evaluation on the dipped joint, 98 us on the corrugated rail, 185 us on the
block-braked wheel roughness, 0.22, 0.064 and 0.034 times real time. On the rough
profiles the contact is in three to seven patches of one to three strips and half the
evaluations, those at a new x_c, go to the exact solve (about 300 us there, 9 Newton
iterations on average, up to 29, with active-set changes); those at the same x_c cost
20 to 30 us. The exact solve warm-started from the previous evaluation alone
(:func:`filters._elastic_line_kernels.force_at`) costs 53, 95 and 178 us per
evaluation: the law gains on smooth profiles only. The counters (:data:`COUNTERS`) say
which step the time goes to.

Layout: ``grid`` the roughness r [m] on spacing dx; ``params`` the header below, then the
coefficient tables of :mod:`filters.elastic_line` (tab, tabz, selft, flattened); ``work``
zeroed at the start of a run (a zero validity flag means "no previous state") and kept
between evaluations (:mod:`filters._time_domain`), see :func:`layout`. The kernel returns
(F [N], flag), flag bit 1: the contact reaches the end of the strips (widen the window),
bit 2: no solution (the exact solver did not converge, or the widths left the tables).

References
----------
E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, Springer 1996,
section IV.8 (simplified Newton iterations: one factorisation kept over many steps, the
contraction estimate and when to refactorise).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _elastic_line_kernels as _k
from ._time_domain import LAW_SIGNATURE

__all__ = ["elastic_line_force", "layout", "HEADER", "COUNTERS", "counters"]

# --- params header ---------------------------------------------------------------------------
P_DX, P_J, P_N = 0, 1, 2
P_GEO = 3  # 7 entries: the kernels' geo vector
P_GRID = 10  # 5 entries: the kernels' grid vector
P_TOL, P_MAXIT, P_FTOL = 15, 16, 17
P_TAB = 18  # offset, d0, d1, d2
P_TABZ = 22  # offset, d0, d1
P_SELF = 25  # offset, length
#: Floats before the tables in ``params``.
HEADER = 32

#: Largest relative change of a strip width before the cached coefficients are refreshed.
RHO = 0.02
#: Largest relative width offset from the cached coefficients at an accepted state: the
#: cached first width derivatives are exact to first order only, so the gradient's
#: (K3) part errs by O(offset^2) there (measured: 7e-5 delta0 at 2 %, a 1.1e-5 P0 force
#: error on the corrugated rail).
RHO_ACCEPT = 0.005
#: Simplified Newton corrections allowed per evaluation before the exact solve.
MAX_CORRECTIONS = 6
#: Contraction per correction beyond which the factorisation is refreshed.
THETA = 0.25
#: The check's estimates must be within SAFETY force_tol (a margin: they assume a steady
#: contraction).
SAFETY = 0.5
#: The contraction assumed for the first correction on a factorisation (not yet
#: measured): its force change must be within force_tol (1 - THETA_FIRST) / THETA_FIRST.
THETA_FIRST = 0.9
#: After an attempt at a new wheel position (moved by more than a quarter strip) fell
#: back to the exact solve, the next SKIP_AFTER_FAIL new positions go to it at once.
SKIP_AFTER_FAIL = 8
#: Active-set changes handled per evaluation before the exact solve.
MAX_EVENTS = 3

# --- work scalars ----------------------------------------------------------------------------
W_VALID, W_DELTA, W_NA, W_NZ, W_XC, W_SKIP = 0, 1, 2, 3, 4, 5
#: Counters kept in ``work`` (index: meaning), read by the benchmark and the tests.
COUNTERS = {
    8: "evaluations",
    9: "accepted without refresh",
    10: "refreshes",
    11: "exact solves",
    12: "corrections",
    13: "active-set changes",
    14: "largest accepted correction [N]",
    15: "failures",
    16: "fallback: active-set changes (leave)",
    17: "fallback: active-set changes (enter)",
    18: "fallback: refresh failed",
    19: "fallback: correction cap",
    20: "fallback: diverging",
    21: "exact solves at once (a new position after a failed attempt at one)",
}
N_SCALARS = 32
_FLAG_EDGE = 1
_FLAG_FAIL = 2


@njit(cache=True)
def layout(n):
    """Offsets of the arrays in ``work`` for ``n`` strips (the last entry is its size)."""
    sizes = (
        N_SCALARS,  # 0 scalars
        n,  # 1 w
        n,  # 2 kap
        n,  # 3 e at the state
        n,  # 4 e now
        n,  # 5 active list (int)
        n,  # 6 cached inactive list (int)
        n,  # 7 mark: 1 in contact, 2 cached inactive
        n,  # 8 cached widths beta^
        n,  # 9 width offsets
        n,  # 10 g sums / g
        n,  # 11 l sums / l
        2 * n,  # 12 gradient in (w, kap)
        2 * n,  # 13 step
        2 * n,  # 14 Jacobi scaling
        4 * n * n,  # 15 Cholesky factor
        6 * n * n,  # 16 pair coefficients C[6, n, n]
        3 * n,  # 17 self coefficient (regular part) and derivatives S[3, n]
        3 * n * n,  # 18 inactive coefficients Z[3, n, n]
        n,  # 19 w at entry
        n,  # 20 kap at entry
        # the exact solver's workspace (filters._elastic_line_kernels.workspace)
        n,  # 21 ws0 g
        n,  # 22 ws1 l
        4 * n * n,  # 23 ws2 H
        n,  # 24 ws3 mrow (int)
        4 * n,  # 25 ws4
        4 * n,  # 26 ws5
        4 * n,  # 27 ws6
        3 * n,  # 28 ws7
        n,  # 29 ws8 (int)
        n,  # 30 ws9
        n,  # 31 ws10
        n,  # 32 ws11 beta
        2 * n + 1,  # 33 ws12
        2 * n + 1,  # 34 ws13
        2 * n,  # 35 ws14
        4 * n * n,  # 36 ws15
        n,  # 37 ws16 (int)
        2 * n + 1,  # 38 ws17
        2 * n,  # 39 ws18
        n,  # 40 ws19
        2,  # 41 ws20 (int)
    )
    off = np.zeros(len(sizes) + 1, dtype=np.int64)
    for i in range(len(sizes)):
        off[i + 1] = off[i] + sizes[i]
    return off


@njit(cache=True)
def _ws(work, off, n):
    """The exact solver's workspace tuple as views of ``work``."""

    def a(i):
        return work[int(off[i]) : int(off[i + 1])]

    return (
        a(21),
        a(22),
        a(23).reshape((2 * n, 2 * n)),
        a(24).view(np.int64),
        a(25).reshape((n, 4)),
        a(26).reshape((n, 4)),
        a(27).reshape((n, 4)),
        a(28).reshape((n, 3)),
        a(29).view(np.int64),
        a(30),
        a(31),
        a(32),
        a(33),
        a(34),
        a(35),
        a(36).reshape((2 * n, 2 * n)),
        a(37).view(np.int64),
        a(38),
        a(39),
        a(40),
        a(41).view(np.int64),
    )


@njit(cache=True)
def _tables(params):
    """The coefficient tables (tab, tabz, selft) as views of ``params``."""
    o, d0, d1 = int(params[P_TAB]), int(params[P_TAB + 1]), int(params[P_TAB + 2])
    d2 = int(params[P_TAB + 3])
    tab = params[o : o + d0 * d1 * d2].reshape((d0, d1, d2))
    o, d0, d1 = int(params[P_TABZ]), int(params[P_TABZ + 1]), int(params[P_TABZ + 2])
    tabz = params[o : o + d0 * d1].reshape((d0, d1))
    o, d0 = int(params[P_SELF]), int(params[P_SELF + 1])
    return tab, tabz, params[o : o + d0]


@njit(cache=True)
def _active_list(w, act, n):
    """The strips in contact (w > 0) into ``act``; returns their number."""
    na = 0
    for i in range(n):
        if w[i] > 0.0:
            act[na] = i
            na += 1
    return na


@njit(cache=True, inline="always")
def _weighted(wv, wd, wdd, j, c):
    """The four table coefficients ``c`` weighted by the value, first and second width
    derivative weights of strip ``j``: (sum wv[j] c, sum wd[j] c, sum wdd[j] c), summed in
    the order of ``c``."""
    r = 0.0
    s = 0.0
    t = 0.0
    for b in range(4):
        r += wv[j, b] * c[b]
        s += wd[j, b] * c[b]
        t += wdd[j, b] * c[b]
    return r, s, t


@njit(cache=True)
def _cache(w, kap, act, na, e, delta, geo, grd, tab, tabz, selft, ws, bh, cc, s3, zl, z3, mark):
    """Cache the influence coefficients at the current widths (module docstring, item 2):
    per pair of strips in contact E and its first and second width derivatives, per strip
    the self coefficient's regular part, and per inactive strip that may touch (within two
    strips of the contact, or within delta0/4 of touching) the centre-line influence of
    every loaded strip. Returns (number of inactive strips cached, table flags)."""
    n = w.size
    d_ref = geo[5]
    bc = grd[1]
    lo = n
    hi = -1
    for i in range(n):
        if w[i] > 0.0 or e[i] + delta > -0.25 * d_ref:
            lo = min(lo, i)
            hi = max(hi, i)
    lo = max(lo - 2, 0)
    hi = min(hi + 2, n - 1)
    for i in range(n):
        mark[i] = 0.0
    flags = _k._coordinates(w, kap, lo, hi, geo, grd, selft, ws)
    mrow, wv, wd, wdd, sv, beta = ws[3], ws[4], ws[5], ws[6], ws[7], ws[11]
    for p in range(na):
        i = act[p]
        mark[i] = 1.0
        b = beta[i]
        bh[p] = b
        b2 = b * b + bc * bc
        # S~ = S + log(b^2 / (b^2 + bc^2)), regular at b = 0, and its derivatives
        s3[0, p] = sv[i, 0] + math.log(b * b / b2)
        s3[1, p] = sv[i, 1] + (2.0 / b - 2.0 * b / b2)
        s3[2, p] = sv[i, 2] - (2.0 / (b * b) + 2.0 * (bc * bc - b * b) / (b2 * b2))
    for p in range(na):
        i = act[p]
        mi = mrow[i]
        for q in range(p + 1, na):
            j = act[q]
            k = j - i
            mj = mrow[j]
            ev = 0.0
            ei = 0.0
            ej = 0.0
            eii = 0.0
            eij = 0.0
            ejj = 0.0
            for a in range(4):
                r, s, t = _weighted(wv, wd, wdd, j, tab[mi + a, mj : mj + 4, k])
                ev += wv[i, a] * r
                ei += wd[i, a] * r
                ej += wv[i, a] * s
                eii += wdd[i, a] * r
                eij += wd[i, a] * s
                ejj += wv[i, a] * t
            cc[0, p, q] = ev
            cc[1, p, q] = ei
            cc[2, p, q] = ej
            cc[3, p, q] = eii
            cc[4, p, q] = eij
            cc[5, p, q] = ejj
    nz = 0
    for t_ in range(lo, hi + 1):
        if w[t_] > 0.0:
            continue
        mark[t_] = 2.0
        zl[nz] = t_
        for q in range(na):
            j = act[q]
            k = j - t_ if j > t_ else t_ - j
            mj = mrow[j]
            z0, z1, z2 = _weighted(wv, wd, wdd, j, tabz[mj : mj + 4, k])
            z3[0, nz, q] = z0
            z3[1, nz, q] = z1
            z3[2, nz, q] = z2
        nz += 1
    return nz, flags


@njit(cache=True, fastmath={"reassoc", "nsz", "arcp", "contract"})
def _gradient(w, kap, act, na, e, delta, geo, grd, bh, db, cc, s3, gs, ls, gv):
    """The gradient (K2, K3) of the strips in contact from the cached coefficients (module
    docstring, item 2): g into ``gs``, l into ``ls``, the (w, kap) gradient into ``gv``;
    returns the largest relative width offset |beta - beta^| / beta^."""
    h, inv_c, lat = geo[0], geo[3], geo[4]
    bc = grd[1]
    drift = 0.0
    for p in range(na):
        i = act[p]
        b = math.sqrt(kap[i] * w[i]) / h
        d = b - bh[p]
        db[p] = d
        a = abs(d) / bh[p]
        if a > drift:
            drift = a
        gs[p] = 0.0
        ls[p] = 0.0
    for p in range(na):
        wi = w[act[p]]
        dp = db[p]
        gp = 0.0
        lp = 0.0
        for q in range(p + 1, na):
            dq = db[q]
            wj = w[act[q]]
            c1 = cc[1, p, q]
            c2 = cc[2, p, q]
            c4 = cc[4, p, q]
            ep = c1 + cc[3, p, q] * dp + c4 * dq
            eq = c2 + c4 * dp + cc[5, p, q] * dq
            ev = cc[0, p, q] + 0.5 * (c1 + ep) * dp + 0.5 * (c2 + eq) * dq
            gp += ev * wj
            gs[q] += ev * wi
            lp += ep * wj
            ls[q] += eq * wi
        gs[p] += gp
        ls[p] += lp
    for p in range(na):
        i = act[p]
        wi = w[i]
        d = db[p]
        b = bh[p] + d
        b2 = b * b + bc * bc
        s0 = s3[0, p] + (s3[1, p] + 0.5 * s3[2, p] * d) * d - math.log(b * b / b2)
        s1 = s3[1, p] + s3[2, p] * d - (2.0 / b - 2.0 * b / b2)
        g = (gs[p] + s0 * wi) * inv_c - e[i] - delta + lat * b * b
        lt = (ls[p] + 0.5 * wi * s1) * inv_c + 2.0 * lat * b
        gs[p] = g
        ls[p] = lt
        gb = wi * lt
        gv[p] = g + gb * b / (2.0 * wi)
        gv[na + p] = gb * b / (2.0 * kap[i])
    return drift


@njit(cache=True)
def _factorise(w, kap, act, na, geo, grd, bh, cc, s3, gs, ls, hh, dsc, fac):
    """The Newton matrix of (K1) in (w, kap) at the cached widths (the exact Hessian of
    :func:`filters._elastic_line_kernels._assemble`, then the chain rule of
    :func:`~filters._elastic_line_kernels._newton_step`), Jacobi-scaled, into its
    Cholesky factor ``fac`` (a Levenberg shift where it is not positive definite);
    False when no factor is found. ``gs``, ``ls``: g and l at this state."""
    inv_c, lat = geo[3], geo[4]
    bc = grd[1]
    m2 = 2 * na
    for p in range(m2):
        for q in range(m2):
            hh[p, q] = 0.0
    for p in range(na):
        wi = w[act[p]]
        pb = na + p
        for q in range(p + 1, na):
            wj = w[act[q]]
            qb = na + q
            v = cc[0, p, q] * inv_c
            hh[p, q] = v
            hh[q, p] = v
            v = wj * cc[2, p, q] * inv_c
            hh[p, qb] = v
            hh[qb, p] = v
            v = wi * cc[1, p, q] * inv_c
            hh[q, pb] = v
            hh[pb, q] = v
            v = wi * wj * cc[4, p, q] * inv_c
            hh[pb, qb] = v
            hh[qb, pb] = v
            hh[pb, pb] += wi * wj * cc[3, p, q] * inv_c
            hh[qb, qb] += wi * wj * cc[5, p, q] * inv_c
    for p in range(na):
        i = act[p]
        wi = w[i]
        b = bh[p]
        pb = na + p
        b2 = b * b + bc * bc
        s0 = s3[0, p] - math.log(b * b / b2)
        s1 = s3[1, p] - (2.0 / b - 2.0 * b / b2)
        s2 = s3[2, p] + (2.0 / (b * b) + 2.0 * (bc * bc - b * b) / (b2 * b2))
        hh[p, p] = s0 * inv_c
        v = ls[p] + 0.5 * wi * s1 * inv_c
        hh[p, pb] = v
        hh[pb, p] = v
        hh[pb, pb] += 0.5 * wi * wi * s2 * inv_c + 2.0 * lat * wi
    _k._chain_rule(hh, w, kap, act, na, bh, ls, False)  # to (w, kap)
    for p in range(m2):
        d = hh[p, p]
        dsc[p] = 1.0 / math.sqrt(d) if d > 0.0 else 1.0
    mu = 0.0
    tries = 0
    while not _k._factor(hh, dsc, mu, fac, m2):
        tries += 1
        if tries > 14:
            return False
        mu = 1e-8 if mu == 0.0 else 10.0 * mu
    return True


@njit(cache=True)
def _apply(fac, dsc, m2, v):
    """v <- M^-1 v with the stored factor (M = D^-1 L L^T D^-1)."""
    for p in range(m2):
        v[p] *= dsc[p]
    _k._cholesky_back(fac, m2, v)
    for p in range(m2):
        v[p] *= dsc[p]


@njit(cache=True)
def _move(w, kap, act, na, step, h):
    """Add ``step`` (dw, dkap) to the strips in contact (kap by at most a factor
    KAP_STEP); returns (the size of the change, h sum (|dw| + w |dkap| / kap) [N], True
    if a load turned negative: those strips are set to 0). The sum of the absolute
    changes, not of the changes: a correction that moves load between strips changes
    the total little while the state is still far from the solution; a relative change
    of kap counts as the same relative change of the strip's load (both enter through
    the width, b^2 = kap w), so that a width still moving is not taken for converged."""
    df = 0.0
    left = False
    for p in range(na):
        i = act[p]
        wi = w[i]
        v = wi + step[p]
        if v > 0.0:
            w[i] = v
        else:
            w[i] = 0.0
            left = True
        k0 = kap[i]
        kk = k0 + step[na + p]
        kap[i] = min(max(kk, k0 / _k.KAP_STEP), k0 * _k.KAP_STEP)
        df += abs(step[p]) + wi * abs(kap[i] - k0) / k0
    return h * df, left


@njit(cache=True)
def _drift(w, kap, act, na, bh, h):
    """The largest relative offset |beta - beta^| / beta^ of the widths of the strips in
    contact from those of the cached coefficients."""
    out = 0.0
    for p in range(na):
        i = act[p]
        a = abs(math.sqrt(kap[i] * w[i]) / h - bh[p]) / bh[p]
        if a > out:
            out = a
    return out


@njit(cache=True)
def _penetration(w, kap, act, na, e, delta, geo, bh, zl, nz, z3, mark, ptol):
    """Strips out of contact whose centre line penetrates by more than ``ptol`` [m]:
    returns (the deepest cached one or -1, its gap g [m], True when a strip not cached
    can touch)."""
    h, inv_c = geo[0], geo[3]
    n = w.size
    worst = -ptol
    who = -1
    for t in range(nz):
        i = int(zl[t])
        u = 0.0
        for q in range(na):
            j = act[q]
            d = math.sqrt(kap[j] * w[j]) / h - bh[q]
            u += w[j] * (z3[0, t, q] + (z3[1, t, q] + 0.5 * z3[2, t, q] * d) * d)
        g = u * inv_c - e[i] - delta
        if g < worst:
            worst = g
            who = i
    other = False
    for i in range(n):
        if mark[i] == 0.0 and e[i] + delta > 0.0:
            other = True
            break
    return who, worst, other


@njit(cache=True)
def _refresh(
    w,
    kap,
    e,
    delta,
    geo,
    grd,
    tab,
    tabz,
    selft,
    ws,
    act,
    zl,
    mark,
    bh,
    db,
    cc,
    s3,
    z3,
    gs,
    ls,
    gv,
    hh,
    dsc,
    fac,
):
    """List the strips in contact, cache their coefficients, factorise the Newton matrix
    at the current state. Returns (na, nz, ok, table flags)."""
    na = _active_list(w, act, w.size)
    if na == 0:
        return 0, 0, True, 0
    nz, fl = _cache(
        w, kap, act, na, e, delta, geo, grd, tab, tabz, selft, ws, bh, cc, s3, zl, z3, mark
    )
    _gradient(w, kap, act, na, e, delta, geo, grd, bh, db, cc, s3, gs, ls, gv)
    ok = _factorise(w, kap, act, na, geo, grd, bh, cc, s3, gs, ls, hh, dsc, fac)
    return na, nz, ok, fl


@njit(cache=True)
def _evaluate(xc, delta, r, params, work):
    """The force [N] and flags at wheel centre ``xc`` [m] (from r[0]) and approach
    ``delta`` [m] (module docstring)."""
    n = int(params[P_N])
    jj = int(params[P_J])
    dx = params[P_DX]
    geo = params[P_GEO : P_GEO + 7]
    grd = params[P_GRID : P_GRID + 5]
    tol = params[P_TOL]
    max_iter = int(params[P_MAXIT])
    ftol = params[P_FTOL]
    fchk = SAFETY * ftol  # what the estimates of the check must meet
    tab, tabz, selft = _tables(params)
    off = params[HEADER : HEADER + 43]

    def a(i):
        return work[int(off[i]) : int(off[i + 1])]

    sc = a(0)
    w, kap, es, e = a(1), a(2), a(3), a(4)
    act, zl, mark = a(5).view(np.int64), a(6), a(7)
    bh, db, gs, ls, gv, st, dsc = a(8), a(9), a(10), a(11), a(12), a(13), a(14)
    fac = a(15).reshape((2 * n, 2 * n))
    cc = a(16).reshape((6, n, n))
    s3 = a(17).reshape((3, n))
    z3 = a(18).reshape((3, n, n))
    w0, k0 = a(19), a(20)
    ws = _ws(work, off, n)
    hh = ws[2]
    h = geo[0]
    # the force a strip penetrating by ptol could take is below ftol / 4 (its stiffness
    # is below h c, c = pi E': S > 1 for a strip of vanishing width)
    ptol = 0.25 * ftol * geo[3] / h

    def refresh():  # every refactorisation is counted in sc[10]
        sc[10] += 1.0
        return _refresh(
            w, kap, e, delta, geo, grd, tab, tabz, selft, ws, act, zl, mark, bh, db, cc, s3,
            z3, gs, ls, gv, hh, dsc, fac,
        )  # fmt: skip

    sc[8] += 1.0
    emax = _k._strip_gaps(r, dx, xc, jj, geo, e)
    flag = 0
    if e[0] + delta > 0.0 or e[n - 1] + delta > 0.0:
        flag |= _FLAG_EDGE
    if emax + delta <= 0.0:  # no strip can touch: contact lost
        for i in range(n):
            w[i] = 0.0
        sc[W_VALID] = 0.0
        return 0.0, flag
    na = int(sc[W_NA])
    nz = int(sc[W_NZ])
    ok = False
    moved = abs(xc - sc[W_XC]) > 0.25 * h
    skip = moved and sc[W_SKIP] > 0.0
    if skip:
        sc[W_SKIP] -= 1.0
        sc[21] += 1.0
    if sc[W_VALID] > 0.0 and na > 0 and not skip:
        for i in range(n):
            w0[i] = w[i]
            k0[i] = kap[i]
        # 1. linear predictor
        dd = delta - sc[W_DELTA]
        for p in range(na):
            i = act[p]
            st[p] = e[i] - es[i] + dd
            st[na + p] = 0.0
        _apply(fac, dsc, 2 * na, st)
        _, left = _move(w, kap, act, na, st, h)
        events = 0
        corrections = 0
        refreshed = False
        prev = math.inf
        fresh = False
        restart = False  # refactorise at this state and start the corrections afresh
        while True:
            if left or restart:
                if left:
                    events += 1
                    if events > MAX_EVENTS:
                        sc[16] += 1.0
                        break
                na, nz, fok, fl = refresh()
                if left:
                    sc[13] += 1.0
                if fl or not fok or na == 0:
                    sc[18] += 1.0
                    break
                refreshed = True
                fresh = True
                prev = math.inf
                left = False
                restart = False
            # 2. a simplified Newton correction with the exact gradient
            if not fresh:
                drift = _gradient(w, kap, act, na, e, delta, geo, grd, bh, db, cc, s3, gs, ls, gv)
                if drift > RHO:  # the widths left the cached coefficients: refresh here
                    na, nz, fok, fl = refresh()
                    if fl or not fok:
                        sc[18] += 1.0
                        break
                    refreshed = True
                    prev = math.inf
            fresh = False
            for p in range(2 * na):
                st[p] = -gv[p]
            _apply(fac, dsc, 2 * na, st)
            df, left = _move(w, kap, act, na, st, h)
            corrections += 1
            sc[12] += 1.0
            adf = abs(df)
            if left:
                continue
            # the force error left after this correction, adf theta / (1 - theta), with the
            # contraction theta = adf / prev measured on this factorisation, or THETA_FIRST
            # for its first correction
            theta = adf / prev if prev < math.inf else THETA_FIRST
            if adf <= fchk and theta < 1.0 and adf * theta <= fchk * (1.0 - theta):
                if _drift(w, kap, act, na, bh, h) > RHO_ACCEPT:
                    # the corrected widths left the cached coefficients: refresh there
                    restart = True
                    continue
                # 3. the check passed: does a strip out of contact now penetrate?
                who, g_who, other = _penetration(
                    w, kap, act, na, e, delta, geo, bh, zl, nz, z3, mark, ptol
                )
                if who < 0 and not other:
                    ok = True
                    if adf > sc[14]:
                        sc[14] = adf
                    if not refreshed and events == 0:
                        sc[9] += 1.0
                    break
                events += 1
                if events > MAX_EVENTS:
                    sc[17] += 1.0
                    break
                if who >= 0:
                    _k._enter(w, kap, who, g_who, 0, n - 1, geo, grd, selft, ws)
                    sc[13] += 1.0
                left = True  # refresh with the new strip (or the newly cached ones)
                continue
            if corrections >= MAX_CORRECTIONS:
                sc[19] += 1.0
                break
            if adf > THETA * prev:  # slow contraction: refactorise at this state
                if refreshed and adf > prev:
                    sc[20] += 1.0
                    break
                restart = True
                continue
            prev = adf
        if not ok:
            for i in range(n):
                w[i] = w0[i]
                kap[i] = k0[i]
        if moved:
            sc[W_SKIP] = 0.0 if ok else float(SKIP_AFTER_FAIL)
    if not ok:
        # 4. the exact solve, warm-started (cold after a loss of contact)
        sc[11] += 1.0
        if sc[W_VALID] == 0.0 or int(sc[W_NA]) == 0:
            _k._cold_start(e, w, kap, delta, False, 0.0, geo)
        _, _, _, fl = _k.solve_strips(
            e, w, kap, delta, False, 0.0, geo, tab, tabz, selft, grd, tol, max_iter, ws
        )
        if fl & (_k.FLAG_STALL | _k.FLAG_CAP):
            _k._cold_start(e, w, kap, delta, False, 0.0, geo)
            _, _, _, fl = _k.solve_strips(
                e, w, kap, delta, False, 0.0, geo, tab, tabz, selft, grd, tol, max_iter, ws
            )
        if fl & _k.FLAG_EDGE:
            flag |= _FLAG_EDGE
        # FLAG_TABLE (the final state's widths beyond the tables) is checked by the
        # refresh below, which evaluates the coordinates at the converged state (fl2)
        fail = fl & (_k.FLAG_STALL | _k.FLAG_CAP) != 0
        na, nz, fok, fl2 = refresh()
        if fail or fl2 or not fok:
            sc[15] += 1.0
            sc[W_VALID] = 0.0
            flag |= _FLAG_FAIL
        else:
            sc[W_VALID] = 1.0
    sc[W_NA] = na
    sc[W_NZ] = nz
    sc[W_DELTA] = delta
    sc[W_XC] = xc
    tot = 0.0
    for i in range(n):
        es[i] = e[i]
        tot += w[i]
    if na > 0 and (mark[0] == 1.0 or mark[n - 1] == 1.0):
        flag |= _FLAG_EDGE
    return h * tot, flag


@njit(LAW_SIGNATURE, cache=True)
def elastic_line_force(xc, delta, grid, params, work):
    """Force [N] of the elastic line law at ``xc`` [m] (from the grid start) and ``delta``
    [m] (module docstring); ``grid`` the roughness [m], ``params`` and ``work`` as
    :func:`layout` and :func:`filters.elastic_line.time_domain_law` lay them out."""
    return _evaluate(xc, delta, grid, params, work)


def counters(work: np.ndarray) -> dict:
    """The law's counters (:data:`COUNTERS`) from its ``work`` array after a run."""
    return {name: float(work[i]) for i, name in COUNTERS.items()}
