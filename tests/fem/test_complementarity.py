"""The contact problem on the condensed face (fem/complementarity.py, numpy only).

Expected solutions come from enumerating every active set of small problems (the unique
set whose forces and gaps are both non-negative), independent of the pivoting; larger
problems are checked on the complementarity conditions themselves and against the NNLS
fallback. Tolerances are round-off ones (1e-9 relative) since all are exact methods.
"""

import itertools

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fem.complementarity import solve_face


def _compliance(n: int, rng) -> np.ndarray:
    """A dense positive compliance like a half-space's: exp(-distance), plus a diagonal."""
    p = rng.uniform(0.0, 1.0, size=(n, 2))
    d = np.linalg.norm(p[:, None] - p[None], axis=-1)
    return np.exp(-d / 0.3) + 0.5 * np.eye(n)


def _enumerate(c, g0, total=None):
    """The solution by trying every active set (n <= 10)."""
    n = g0.size
    for k in range(0 if total is None else 1, n + 1):
        for act in itertools.combinations(range(n), k):
            a = list(act)
            lam = np.zeros(n)
            t = 0.0
            if a:
                ca = c[np.ix_(a, a)]
                if total is None:
                    lam[a] = np.linalg.solve(ca, -g0[a])
                else:
                    m = np.block([[ca, -np.ones((k, 1))], [np.ones((1, k)), np.zeros((1, 1))]])
                    sol = np.linalg.solve(m, np.concatenate([-g0[a], [total]]))
                    lam[a], t = sol[:k], sol[k]
            g = g0 - t + c @ lam
            if lam.min() >= -1e-12 and np.delete(g, a).min(initial=0.0) >= -1e-12:
                return lam, t
    raise AssertionError("no feasible active set")


@pytest.mark.parametrize("seed", range(6))
def test_small_problems_match_enumeration(seed):
    """On random 8-DOF problems the pivoting shall give the enumerated solution, at imposed
    approach and at a given total."""
    rng = np.random.default_rng(seed)
    c = _compliance(8, rng)
    g0 = rng.uniform(-1.0, 1.0, 8)
    lam, _ = _enumerate(c, g0)
    sol = solve_face(c, g0, gap_tol=1e-12)
    assert_allclose(sol.forces, lam, rtol=1e-9, atol=1e-12)
    lam, t = _enumerate(c, g0, total=2.0)
    sol = solve_face(c, g0, total=2.0, gap_tol=1e-12)
    assert_allclose(sol.forces, lam, rtol=1e-9, atol=1e-12)
    assert_allclose(sol.shift, t, rtol=1e-9, atol=1e-12)
    assert_allclose(sol.forces.sum(), 2.0, rtol=1e-12)


def test_large_problem_meets_the_conditions_and_the_fallback():
    """On a 300-DOF Hertz-like overlap the pivoting shall meet lambda >= 0, g >= 0,
    lambda g = 0 and the total, and agree with the NNLS fallback (forced by allowing no
    pivoting step)."""
    rng = np.random.default_rng(7)
    n = 300
    c = _compliance(n, rng)
    g0 = np.linspace(-1.0, 3.0, n) + 0.1 * rng.standard_normal(n)
    sol = solve_face(c, g0, total=50.0, gap_tol=1e-10)
    g = g0 - sol.shift + c @ sol.forces
    assert sol.method == "block pivoting" and sol.violation <= 1.0
    assert sol.forces.min() >= 0 and g.min() >= -1e-10
    assert np.abs(sol.forces * g).max() < 1e-8
    assert_allclose(sol.forces.sum(), 50.0, rtol=1e-12)
    fb = solve_face(c, g0, total=50.0, gap_tol=1e-10, max_iterations=0)
    assert fb.method == "nnls"
    assert_allclose(fb.forces, sol.forces, rtol=0, atol=1e-8 * sol.forces.max())
    assert_allclose(fb.shift, sol.shift, rtol=1e-8)
    # the stiffness dW/dt: a small change of the total moves t by d(total) / stiffness
    sol2 = solve_face(c, g0, total=50.0 + 1e-6, gap_tol=1e-10, active=sol.active)
    assert_allclose((sol2.shift - sol.shift) * sol.stiffness, 1e-6, rtol=1e-4)


def test_open_face_has_no_force():
    """With every gap open at imposed approach the forces shall be zero."""
    sol = solve_face(np.eye(3), np.array([0.5, 1.0, 2.0]), gap_tol=1e-12)
    assert sol.forces.tolist() == [0.0, 0.0, 0.0] and not sol.active.any()


def test_bad_shapes_raise():
    """A compliance of the wrong shape or a non-positive total shall raise ValueError."""
    with pytest.raises(ValueError, match="compliance"):
        solve_face(np.eye(2), np.zeros(3), gap_tol=1e-12)
    with pytest.raises(ValueError, match="total"):
        solve_face(np.eye(2), np.zeros(2), total=0.0, gap_tol=1e-12)
