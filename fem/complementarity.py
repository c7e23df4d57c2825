"""Frictionless contact on the condensed contact face: a linear complementarity problem.

Numpy and scipy only. With the elastic block condensed onto n candidate DOFs of the
contact face (:mod:`fem.condensed`: compliance ``C`` [um/N], symmetric positive
definite), the nodal contact forces lambda [N] on the block and the gaps g [um] satisfy

    g = g0 - t 1 + C lambda,    lambda >= 0,    g >= 0,    lambda_i g_i = 0,

where ``g0`` [um] is the gap of the block deformed by its far-field condition alone and
``t`` [um] the approach added to the one ``g0`` was built with: t = 0 at imposed approach,
and at constant load t is the unknown that makes ``sum(lambda) = total``. Both are the
Karush-Kuhn-Tucker conditions of a strictly convex quadratic programme, so the solution
is unique; its contact stiffness is dW/dt = 1^T C_AA^{-1} 1 [N/um] on the active set A.

The solver is block principal pivoting (Judice and Pires 1994; Kim and Park 2011 for
the same problem written as non-negative least squares): solve on the current set,
exchange every infeasible index while their number falls, else at most three more
full exchanges, then exchange only the last infeasible index (Murty's rule, finite for
a positive definite C). If it does not settle, Lawson-Hanson non-negative least squares
(:func:`scipy.optimize.nnls`, finite) solves the problem at fixed t, and Brent's method
finds t at constant load (W(t) is continuous and increasing once in contact).

References
----------
J. J. Judice and F. M. Pires, Comput. Oper. Res. 21 (1994) 587-596;
J. Kim and H. Park, SIAM J. Sci. Comput. 33 (2011) 3261-3281;
C. L. Lawson and R. J. Hanson, *Solving Least Squares Problems*, SIAM 1995, ch. 23.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import linalg, optimize
from threadpoolctl import threadpool_limits

from filters.errors import ConvergenceError

__all__ = ["FaceSolution", "solve_face"]


@dataclass(frozen=True)
class FaceSolution:
    """The contact forces and gaps on the condensed face.

    Attributes
    ----------
    forces : ndarray
        Nodal contact forces lambda [N] (>= 0; zero off the active set).
    gaps : ndarray
        Gaps g [um] (zero on the active set).
    active : ndarray of bool
        The active set (the indices solved with g = 0).
    shift : float
        Approach t [um] added to the one ``g0`` was built with (0 at imposed approach).
    stiffness : float
        Contact stiffness dW/dt = 1^T C_AA^{-1} 1 [N/um] of the active set.
    iterations : int
        Active-set iterations (pivoting steps, or fallback solves).
    method : str
        ``"block pivoting"`` or ``"nnls"`` (the fallback).
    violation : float
        Largest violation of the conditions left: max(-lambda) [N] scaled by the largest
        force, and max(-g) [um] scaled by the gap tolerance, the larger of the two [-].
    """

    shift: float
    stiffness: float
    iterations: int
    method: str
    violation: float
    forces: np.ndarray = field(repr=False)
    gaps: np.ndarray = field(repr=False)
    active: np.ndarray = field(repr=False)


#: Full exchanges allowed after the number of infeasible indices stopped falling.
BACKUP_EXCHANGES = 3


def _on_set(c: np.ndarray, g0: np.ndarray, act: np.ndarray, total: float | None):
    """Forces, shift and stiffness with g = 0 on ``act`` and lambda = 0 off it."""
    lam = np.zeros_like(g0)
    idx = np.flatnonzero(act)
    if idx.size == 0:
        return lam, 0.0, 0.0
    fac = linalg.cho_factor(c[np.ix_(idx, idx)], overwrite_a=True, check_finite=False)
    sol = linalg.cho_solve(fac, np.column_stack([np.ones(idx.size), g0[idx]]), check_finite=False)
    a, b = sol[:, 0], sol[:, 1]  # C_AA^{-1} 1, C_AA^{-1} g0_A
    stiffness = float(a.sum())
    t = 0.0 if total is None else (total + float(b.sum())) / stiffness
    lam[idx] = t * a - b
    return lam, t, stiffness


def _violations(lam, g, act, force_tol, gap_tol) -> np.ndarray:
    return (act & (lam < -force_tol)) | (~act & (g < -gap_tol))


def _pivoting(c, g0, total, act, gap_tol, max_iterations):
    """Block principal pivoting; None when it does not settle."""
    best, backup = act.size + 1, BACKUP_EXCHANGES
    for it in range(1, max_iterations + 1):
        if total is not None and not act.any():
            act[np.argmin(g0)] = True  # a load needs a contact: start at the smallest gap
        lam, t, k = _on_set(c, g0, act, total)
        g = g0 - t + c @ lam
        g[act] = 0.0
        force_tol = 1e-9 * max(float(np.abs(lam).max()), 1e-300)
        bad = _violations(lam, g, act, force_tol, gap_tol)
        n_bad = int(bad.sum())
        if n_bad == 0:
            return np.maximum(lam, 0.0), np.maximum(g, 0.0), act, t, k, it
        if n_bad < best:
            best, backup = n_bad, BACKUP_EXCHANGES
            act = act ^ bad
        elif backup > 0:
            backup -= 1
            act = act ^ bad
        else:  # Murty's rule: exchange the last infeasible index only
            i = int(np.flatnonzero(bad)[-1])
            act = act.copy()
            act[i] = not act[i]
    return None


def _nnls_at(c_upper: np.ndarray, g0: np.ndarray, t: float) -> np.ndarray:
    """lambda >= 0 minimising 1/2 l^T C l + (g0 - t)^T l, as NNLS with C = U^T U."""
    d = -linalg.solve_triangular(c_upper, g0 - t, trans="T", check_finite=False)
    lam, _ = optimize.nnls(c_upper, d, maxiter=50 * g0.size)
    return lam


def _fallback(c, g0, total, gap_tol):
    """Lawson-Hanson NNLS at fixed t, Brent's method on t at constant load."""
    u = linalg.cholesky(c, lower=False, check_finite=False)
    calls = [0]

    def forces(t):
        calls[0] += 1
        return _nnls_at(u, g0, t)

    t = 0.0
    if total is not None:
        lo = float(g0.min())  # at t = min(g0) the first DOF touches: W = 0
        step = max(float(np.ptp(g0)), 1.0)
        hi = lo + step
        while forces(hi).sum() < total:
            hi, step = hi + 2.0 * step, 2.0 * step
        t = optimize.brentq(lambda s: forces(s).sum() - total, lo, hi, xtol=1e-14, rtol=1e-15)
    lam = forces(t)
    g = g0 - t + c @ lam
    act = lam > 0.0
    k = _on_set(c, g0, act, None)[2]
    return lam, np.maximum(g, 0.0), act | (g <= gap_tol), t, k, calls[0]


def solve_face(
    compliance: np.ndarray,
    g0: np.ndarray,
    *,
    total: float | None = None,
    active: np.ndarray | None = None,
    shift_guess: float = 0.0,
    gap_tol: float,
    max_iterations: int = 200,
) -> FaceSolution:
    """Solve the contact conditions on the condensed face (module docstring).

    Parameters
    ----------
    compliance : ndarray, shape (n, n)
        C [um/N], symmetric positive definite.
    g0 : ndarray, shape (n,)
        Gaps [um] of the block under its far-field condition alone.
    total : float or None
        Total of the nodal forces [N] (constant load, t unknown), > 0; None: t = 0.
    active : ndarray of bool or None
        Starting active set (the previous solution's); None: the DOFs with
        ``g0 - shift_guess < 0``.
    shift_guess : float
        Guess of t [um] for the starting set.
    gap_tol : float
        Gap [um] below which a negative gap is accepted as contact, > 0.
    max_iterations : int
        Pivoting steps before the fallback.

    Returns
    -------
    FaceSolution

    Raises
    ------
    ConvergenceError
        When neither the pivoting nor the fallback meets the conditions.

    Examples
    --------
    Two DOFs, uncoupled (C = I um/N): the first overlaps by 1 um, the second is open:

    >>> sol = solve_face(np.eye(2), np.array([-1.0, 2.0]), gap_tol=1e-12)
    >>> sol.forces.tolist(), sol.gaps.tolist(), sol.active.tolist()
    ([1.0, 0.0], [0.0, 2.0], [True, False])

    Under a total of 5 N both touch: l = t - g0 = (t + 1, t - 2) sums to 5 at t = 3:

    >>> sol = solve_face(np.eye(2), np.array([-1.0, 2.0]), total=5.0, gap_tol=1e-12)
    >>> sol.forces.round(12).tolist(), round(sol.shift, 12), sol.stiffness
    ([4.0, 1.0], 3.0, 2.0)
    """
    c = np.asarray(compliance, dtype=float)
    g0 = np.asarray(g0, dtype=float)
    n = g0.size
    if c.shape != (n, n):
        raise ValueError(f"compliance must be ({n}, {n}) to match g0, got {c.shape}")
    if total is not None and not total > 0:
        raise ValueError(f"total must be > 0 [N], got {total!r}")
    act = np.asarray(active, dtype=bool).copy() if active is not None else g0 - shift_guess < 0
    if act.shape != (n,):
        raise ValueError(f"active must have shape ({n},), got {act.shape}")
    # the dense algebra is small: threads of a multi-threaded BLAS only contend (measured
    # on 2 busy cores: a 254 x 254 Cholesky factorisation takes 0.28 s on 2 threads,
    # 2 ms on 1)
    with threadpool_limits(limits=1, user_api="blas"):
        return _solve(c, g0, total, act, gap_tol, max_iterations)


def _solve(c, g0, total, act, gap_tol, max_iterations) -> FaceSolution:
    out = _pivoting(c, g0, total, act, gap_tol, max_iterations)
    method = "block pivoting"
    if out is None:
        try:
            out = _fallback(c, g0, total, gap_tol)
        except (RuntimeError, ValueError) as exc:
            raise ConvergenceError(
                f"contact active set did not settle (block pivoting, then NNLS: {exc})",
                reason="active-set",
                iterations=max_iterations,
            ) from None
        method = "nnls"
        iterations = max_iterations + out[5]
    else:
        iterations = out[5]
    lam, g, act, t, k, _ = out
    scale = max(float(lam.max()), 1e-300)
    g_full = g0 - t + c @ lam
    violation = max(
        float(np.max(-np.minimum(lam, 0.0))) / scale,
        float(np.max(-np.minimum(g_full, 0.0))) / gap_tol,
        float(np.max(np.abs(g_full[act]), initial=0.0)) / gap_tol,
    )
    if violation > 1.0 + 1e-9 and method == "nnls":
        raise ConvergenceError(
            "contact conditions violated after the NNLS fallback",
            reason="active-set",
            iterations=iterations,
            residual=violation,
        )
    return FaceSolution(float(t), float(k), int(iterations), method, violation, lam, g, act)
