"""The condensed contact solver (fem/condensed.py) solves the SNES variational inequality's
discrete problem: same mesh, same answer.

The reference is the SNES VI path (``method="active-set"``) on the same mesh, an
independent solver of the same equations (Newton on the full displacement, refactorising
at every step). Tolerances: 1e-6 relative on forces and 1e-3 nm on q (the issue's), well
above what both solvers leave: SNES stops at a relative residual of 1e-10, and the VI's
load balance is run to load_rtol = 1e-10 (approach error ~ 1e-10 P / K ~ 3e-15 m) so that
its own tolerance does not enter the comparison; the condensed path meets the load
exactly. Coarse meshes (resolution 3) keep the VI runs short; the equations are the same
at every resolution.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import fem
from fem.checks import Profile
from fem.grouping import choose_symmetry
from filters import Scene, analysis, roughness
from filters.errors import ConvergenceError

pytestmark = pytest.mark.fem

S40 = Scene(wheel_radius=0.46, approach=40e-6)
COARSE = {"resolution": 3.0, "progress": False}
VI = {"method": "active-set", "load_rtol": 1e-10}
CONDENSED = {"method": "condensed"}
Q_ATOL = 1e-12  # 1e-3 nm


def _cr10_cosine(f_nd: float = 1.04):
    """The Fig. 6 cosine at curvature ratio 10 (validation/cases.py), f_ND = 2a / lambda."""
    lam = 2 * S40.semi_length / f_nd
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=10.0, wheel_radius=S40.wheel_radius
    )
    x, r = analysis.cosine_profile(S40, wavelength=lam, amplitude=amp)
    return lam, x, r


def test_smooth_hertz_equals_the_vi():
    """On the smooth quarter model the condensed solver shall give the VI's force at delta0
    and its approach at P0 within 1e-6 relative."""
    for mode in ("approach", "load"):
        vi = fem.solve(S40, mode=mode, **VI, resolution=3.0)
        co = fem.solve(S40, mode=mode, **CONDENSED, resolution=3.0)
        assert co.dofs == vi.dofs
        assert_allclose(co.force, vi.force, rtol=1e-6, err_msg=f"force ({mode})")
        assert_allclose(co.approach, vi.approach, rtol=1e-6, err_msg=f"approach ({mode})")
        assert_allclose(co.patch.semi_length, vi.patch.semi_length, rtol=1e-6)
    assert co.solver.method == "condensed" and co.solver.factorisations == 0
    assert co.solver.active_set_iterations >= 1 and co.solver.rhs_solves >= 1


def test_cosine_crest_and_trough_equal_the_vi():
    """On the CR 10 cosine at f_ND = 1.04 (Fig. 6, smooth offset as the reference cases) the
    condensed q on the crest and the trough shall equal the VI's within 1e-3 nm, and the
    blocked forces within 1e-6 relative; crest and trough share one quarter mesh."""
    lam, x, r = _cr10_cosine()
    pos = [0.0, lam / 2]
    opts = {**COARSE, "smooth_offset": True}
    q_vi = fem.equivalent_roughness(S40, x, r, positions=pos, **opts, **VI)
    q_co = fem.equivalent_roughness(S40, x, r, positions=pos, **opts, **CONDENSED)
    assert_allclose(q_co, q_vi, rtol=0, atol=Q_ATOL, err_msg="q crest, trough")
    assert abs(q_vi[0] - q_vi[1]) > 1e3 * Q_ATOL  # the comparison is not of two zeros
    f_vi = fem.blocked_force(S40, x, r, positions=pos, **COARSE, **VI)
    f_co = fem.blocked_force(S40, x, r, positions=pos, **COARSE, **CONDENSED)
    assert_allclose(f_co, f_vi, rtol=1e-6, err_msg="blocked force crest, trough")
    sw = fem.sweep(S40, x, r, positions=pos, **COARSE, **CONDENSED)
    assert sw.meshes == 1 and {q.position for q in sw.results} == set(pos)


def test_dipped_joint_positions_equal_the_vi():
    """At 50 kN on the dipped joint (seed Eq. 16), two positions beside the cusp on one half
    mesh shall give the VI's q within 1e-3 nm."""
    s = Scene(wheel_radius=0.46, load=50e3)
    a = s.semi_length
    x = np.arange(-2400, 2401) * (a / 80)
    r = roughness.dipped_joint(x, depth=3e-3, half_length=0.5)
    pos = [-0.5 * a, 0.25 * a]
    opts = {**COARSE, "group_span": 1.0}
    q_vi = fem.equivalent_roughness(s, x, r, positions=pos, **opts, **VI)
    q_co = fem.equivalent_roughness(s, x, r, positions=pos, **opts, **CONDENSED)
    assert_allclose(q_co, q_vi, rtol=0, atol=Q_ATOL, err_msg="q beside the cusp")


def test_trough_gets_a_quarter_model():
    """The trough of the CR 10 cosine lies nearer the profile's end than 12a on one side:
    the symmetry test shall cover the sampled profile only, so it gets a quarter model."""
    lam, x, r = _cr10_cosine()
    prof = Profile(x, r, None, np.array([lam / 2]))
    assert x[-1] - lam / 2 < 12 * S40.semi_length
    assert choose_symmetry("auto", prof, S40.semi_length) == "quarter"
    half = Profile(x, r, None, np.array([lam / 4]))
    assert choose_symmetry("auto", half, S40.semi_length) == "half"


def test_schur_and_column_compliance_agree():
    """The compliance from the MUMPS Schur complement shall equal the one from
    multi-right-hand-side solves (the path used under MPI) to 1e-9 relative."""
    from fem.condensed import CondensedContact

    m = fem.build_model(S40, method="condensed", resolution=3.0)
    try:
        cols = CondensedContact(m, strategy="columns")
        try:
            c_s, c_c = m._condensed.compliance, cols.compliance
            assert m._condensed.stats.strategy == "schur"
            assert_allclose(c_c, c_s, rtol=0, atol=1e-9 * np.abs(c_s).max())
            assert cols.rhs_solves == cols.n_zone
        finally:
            cols.close()
    finally:
        m.close()


def test_statistics_report_the_factorisation():
    """fem.statistics shall report the solver path and the one factorisation per mesh of
    the condensed solves since its last call."""
    fem.statistics(method="condensed", resolution=3.0)  # forget earlier runs
    fem.solve(S40, **CONDENSED, resolution=3.0)
    st = fem.statistics(method="condensed", resolution=3.0, progress=False)
    assert st["method"] == "condensed" and "MUMPS" in st["solver"]
    assert st["meshes"] == 1 and st["factorisations"] == 1 and st["compliance"] == ["schur"]
    assert st["factor_nnz"] > st["dofs"] > st["zone_dofs"] > 0 and st["factor_time_s"] > 0
    assert fem.statistics(method="condensed", resolution=3.0)["meshes"] == 0


def test_failed_factorisation_raises_with_the_mumps_reason():
    """A MUMPS factorisation that fails (1 MB of working memory) shall raise
    ConvergenceError carrying MUMPS's INFOG(1)."""
    with pytest.raises(ConvergenceError, match="INFOG") as info:
        fem.solve(S40, resolution=3.0, **CONDENSED, petsc_options={"mat_mumps_icntl_23": 1})
    assert "MUMPS" in str(info.value)


def test_fields_of_the_condensed_solution(tmp_path):
    """write_fields after a condensed solve shall write the recovered displacement: the
    largest settlement is the approach (rigid wheel at the centre) within 1 %."""
    import pyvista

    m = fem.build_model(S40, method="condensed", resolution=3.0)
    try:
        m.solve_approach(S40.approach, 0.0)
        grid = pyvista.read(fem.write_fields(m, tmp_path / "hertz.vtu"))
    finally:
        m.close()
    u = grid.point_data["displacement"]
    assert_allclose(-u[:, 2].min(), S40.approach, rtol=1e-2)
    assert grid.point_data["contact_pressure"].max() > 0.5 * S40.peak_pressure


@pytest.mark.parametrize("n", [1, 7, 1300])  # 1300 > 2 blocks of the triangle copies
def test_spd_inverse_is_the_inverse_of_the_symmetric_part(n):
    """spd_inverse shall return the inverse of (S + S^T)/2 of a positive definite S to
    1e-12 relative (a condition number ~ 10: round-off ~ n eps), exactly symmetric, in
    the array it was given; and refuse a matrix that is not positive definite."""
    from fem.condensed import spd_inverse

    rng = np.random.default_rng(7)
    m = rng.standard_normal((n, n))
    s = m @ m.T / n + np.eye(n)
    s[0, -1] += 1e-9  # a slightly unsymmetric Schur complement, as MUMPS returns
    want = np.linalg.inv(0.5 * (s + s.T))
    a = np.asfortranarray(s)
    got = spd_inverse(a)
    assert got is a
    assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())
    assert np.array_equal(got, got.T)
    bad = np.asfortranarray(np.diag(np.r_[np.ones(n - 1), -1.0]))
    with pytest.raises(ConvergenceError, match="positive definite"):
        spd_inverse(bad)
    with pytest.raises(ValueError, match="Fortran"):
        spd_inverse(np.ascontiguousarray(np.ones((3, 2))))
