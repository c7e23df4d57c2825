"""Tests of the finite-element contact model (fem/contact.py, fem/__init__.py).

Expected values come from Hertz theory (filters.hertz, seed Eqs 1-3), not from the FE
code. Tolerances: the default-run tests use coarse meshes (resolution 4, measured force
error ~0.15 %, semi-length ~0.2 %), so they assert 0.5 % and 1 %; the slow studies
assert the issue's targets on finer meshes.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from numpy.testing import assert_allclose

import fem
from filters import Scene
from filters.errors import ContactEdgeError, ConvergenceError, ResolutionError

pytestmark = pytest.mark.fem

SCENE = Scene(approach=40e-6)
COARSE = {"resolution": 4.0}


@pytest.fixture(scope="module")
def hertz_model():
    model = fem.build_model(SCENE, **COARSE)
    res = model.solve_approach(SCENE.approach, 0.0)
    yield model, res
    model.close()


def test_hertz_force_and_semi_length(hertz_model):
    """The smooth half-space at 40 um shall give the Hertz force within 0.5 % and a within 1 %."""
    _, res = hertz_model
    h = SCENE.hertz
    assert_allclose(res.force, h.load, rtol=5e-3, err_msg="force vs Hertz")
    assert_allclose(res.patch.semi_length, h.semi_length, rtol=1e-2, err_msg="a from 2nd moment")
    assert_allclose(res.patch.semi_width, h.semi_width, rtol=1e-2, err_msg="b from 2nd moment")
    # the node-based extent is biased by up to one element
    assert abs(res.patch.extent_x / 2 - h.semi_length) <= res.mesh.h_contact


def test_centre_line_pressure_is_hertzian(hertz_model):
    """The centre-line pressure shall peak near p0 = 3P/(2 pi a^2) at the centre."""
    _, res = hertz_model
    p0 = SCENE.peak_pressure
    inside = res.patch.line_x < 0.5 * SCENE.semi_length
    assert_allclose(res.patch.line_p[inside].max(), p0, rtol=0.1, err_msg="peak pressure")


def test_fields_written_for_pyvista(hertz_model, tmp_path):
    """write_fields shall produce a file pyvista reads with displacement and pressure."""
    import pyvista

    model, res = hertz_model
    path = fem.write_fields(model, tmp_path / "hertz.vtu")
    grid = pyvista.read(path)
    assert grid.n_points > 0
    u = grid.point_data["displacement"]
    assert_allclose(
        -u[:, 2].min(),
        SCENE.approach,
        rtol=1e-2,
        err_msg="largest settlement = approach (rigid wheel at the centre)",
    )
    assert grid.point_data["contact_pressure"].max() > 0.5 * SCENE.peak_pressure


def test_effective_modulus_equivalence():
    """Only E/(1-nu^2) shall matter: a block with another nu and the same contact modulus
    gives the same force, equal to Hertz with E*/2."""
    nu2 = 0.1
    e2 = SCENE.youngs_modulus * (1 - nu2**2) / (1 - SCENE.poisson_ratio**2)
    other = Scene(youngs_modulus=e2, poisson_ratio=nu2, approach=40e-6)
    assert_allclose(other.contact_modulus, SCENE.contact_modulus, rtol=1e-12)
    r1 = fem.solve(SCENE, resolution=3)
    r2 = fem.solve(other, resolution=3)
    assert_allclose(r2.force, r1.force, rtol=3e-3, err_msg="same contact modulus, same force")
    assert_allclose(r2.force, SCENE.hertz.load, rtol=1e-2, err_msg="and both are Hertz")


def test_penalty_agrees_with_active_set(hertz_model):
    """Penalty (factor 1e3) and active-set shall agree within 0.3 % on the same mesh size."""
    _, ref = hertz_model
    pen = fem.solve(SCENE, method="penalty", **COARSE)
    assert_allclose(pen.force, ref.force, rtol=3e-3, err_msg="penalty vs active-set")
    assert pen.solver.method == "penalty"


def test_quarter_and_half_models_agree(hertz_model):
    """The half model (y >= 0) shall reproduce the quarter model within 0.5 %."""
    _, quarter = hertz_model
    half = fem.solve(SCENE, symmetry="half", **COARSE)
    assert half.dofs > 1.5 * quarter.dofs
    assert_allclose(half.force, quarter.force, rtol=5e-3, err_msg="half vs quarter")
    assert_allclose(half.patch.centroid, 0.0, atol=0.02 * SCENE.semi_length, err_msg="centroid")


def test_load_control():
    """At constant load 50 kN the force shall be the load to 1e-4 and a Hertz's within 1 %."""
    sc = Scene(load=50e3)
    res = fem.solve(sc, mode="load", resolution=3)
    assert_allclose(res.force, 50e3, rtol=1.01e-4, err_msg="load balance")
    assert_allclose(res.patch.semi_length, sc.semi_length, rtol=1e-2, err_msg="a at 50 kN")


def test_forced_non_convergence_raises():
    """One Newton iteration is not enough: the solve shall raise ConvergenceError with reason."""
    with pytest.raises(ConvergenceError) as info:
        fem.solve(SCENE, resolution=3, method="active-set", petsc_options={"snes_max_it": 1})
    err = info.value
    assert err.reason is not None and err.iterations is not None and err.residual is not None


@pytest.mark.parametrize("method", ["active-set", "penalty"])
def test_loose_petsc_tolerances_are_detected(method):
    """petsc_options that let the SNES stop early (snes_atol = 1e4 N: +18 % in force on a
    smooth rail before, with a converged reason) shall raise ConvergenceError naming
    petsc_options and the residual left, rather than return the loose force; the default
    options leave a residual far below the 1e-6 P0 bound."""
    with pytest.raises(ConvergenceError, match="petsc_options") as info:
        fem.solve(SCENE, resolution=2, method=method, petsc_options={"snes_atol": 1e4})
    assert info.value.residual > 1e-6 * SCENE.load
    ok = fem.solve(SCENE, resolution=2, method=method)
    assert ok.solver.residual < 1e-9 * SCENE.load


def test_contact_reaching_zone_edge_raises():
    """A refined zone narrower than the contact shall raise ContactEdgeError with the remedy."""
    from fem.contact import ContactModel
    from meshes.block import block_layout

    lay = block_layout(SCENE, resolution=3, zone=(0.0, 0.7 * SCENE.semi_length))
    model = ContactModel(SCENE, lay)
    with pytest.raises(ContactEdgeError, match="enlarge"):
        model.solve_approach(SCENE.approach, 0.0)
    model.close()


@pytest.mark.parametrize(
    ("kwargs", "exc"),
    [
        ({"method": "lagrange"}, ValueError),
        ({"mode": "force"}, ValueError),
        ({"symmetry": "octant"}, ValueError),
        ({"resolution": 1.0}, ResolutionError),
        ({"block_size": 2.0}, ContactEdgeError),
    ],
)
def test_bad_inputs_raise(kwargs, exc):
    """Bad options shall raise before any solve (mesh too coarse, block too small, ...)."""
    with pytest.raises(exc):
        fem.solve(SCENE, **kwargs)


def test_bad_profile_raises():
    """Profiles that are not uniform, too short or with NaN shall raise ValueError."""
    x = np.linspace(-0.05, 0.05, 1001)
    with pytest.raises(ValueError):
        fem.blocked_force(SCENE, x, np.full(1000, 0.0), positions=[0.0])
    with pytest.raises(ValueError, match="outside"):
        fem.blocked_force(SCENE, x, np.zeros_like(x), positions=[0.049])
    r = np.zeros_like(x)
    r[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        fem.equivalent_roughness(SCENE, x, r, positions=[0.0])
    with pytest.raises(TypeError):
        fem.solve("scene")


def test_uniform_offset_is_equivalent_roughness():
    """A uniform 5 um rise of the surface shall give q = 5 um at constant load (to 2 %)."""
    sc = Scene(load=50e3)
    x = np.linspace(-0.04, 0.04, 801)
    q0 = fem.equivalent_roughness(
        sc, x, np.zeros_like(x), positions=[0.0], resolution=3, progress=False
    )
    q = fem.equivalent_roughness(
        sc, x, np.full_like(x, 5e-6), positions=[0.0], resolution=3, progress=False
    )
    assert_allclose(q - q0, 5e-6, rtol=2e-2, err_msg="q follows a uniform offset")


def test_smooth_offset_cancels_the_discretisation_error():
    """With smooth_offset a uniform 5 um rise shall give q = 5 um within 1e-3 on a coarse
    mesh (the smooth solve on the same mesh cancels its 1e-3-of-delta0 error), and
    positions further apart than group_span shall get meshes of their own (half models:
    as quarter models, positions even about themselves share one translated mesh)."""
    sc = Scene(load=50e3)
    x = np.linspace(-0.05, 0.05, 1001)
    kw = {"positions": [0.0, 0.01], "resolution": 3, "progress": False, "smooth_offset": True}
    sw = fem.sweep(sc, x, np.full_like(x, 5e-6), symmetry="half", **kw)
    assert sw.meshes == 2 and len(sw.smooth) == 2
    assert_allclose(sc.approach - sw.approach, 5e-6, rtol=1e-3, err_msg="q of a uniform rise")
    sw = fem.sweep(sc, x, np.full_like(x, 5e-6), **kw)
    assert sw.meshes == 1 and sw.results[1].position == 0.01
    assert_allclose(sc.approach - sw.approach, 5e-6, rtol=1e-3, err_msg="q of a uniform rise")
    with pytest.raises(ValueError, match="load_rtol"):
        fem.sweep(sc, x, np.zeros_like(x), positions=[0.0], load_rtol=0.5, progress=False)


def test_sweep_reuses_one_mesh_and_is_shift_invariant():
    """On a smooth surface a sweep over three positions on one half mesh (warm starts) shall
    give the same approach at every position within 0.2 % and the Hertz approach within 1 %."""
    sc = Scene(load=50e3)
    x = np.linspace(-0.05, 0.05, 1001)
    pos = [-2e-3, 0.0, 3e-3]
    kw = {"resolution": 3, "progress": False, "group_span": 2.0, "symmetry": "half"}
    sw = fem.sweep(sc, x, np.zeros_like(x), positions=pos, **kw)
    assert sw.meshes == 1 and all(r.dofs == sw.dofs for r in sw.results)
    assert_allclose(sw.approach, sw.approach[1], rtol=2e-3, err_msg="shift invariance")
    assert_allclose(sw.approach, sc.approach, rtol=1e-2, err_msg="Hertz approach")
    assert_allclose(
        [r.patch.centroid for r in sw.results],
        pos,
        atol=0.02 * sc.semi_length,
        err_msg="pressure centroid follows the wheel",
    )
    # warm starts: later positions need no more iterations than the first
    its = [r.solver.newton_iterations + r.solver.active_set_iterations for r in sw.results]
    assert its[1] <= its[0] + 1


@pytest.mark.mpi
def test_two_ranks_give_the_serial_force(hertz_model, tmp_path):
    """Under mpiexec -n 2 the force shall equal the serial one within solver tolerance."""
    mpiexec = os.path.join(os.path.dirname(sys.executable), "mpiexec")
    if not os.path.exists(mpiexec):
        pytest.skip("mpiexec not found next to the interpreter")
    serial = fem.solve(SCENE, resolution=3)
    script = tmp_path / "run.py"
    script.write_text(
        textwrap.dedent(
            """
        import fem
        from mpi4py import MPI
        from filters import Scene
        m = fem.build_model(Scene(approach=40e-6), resolution=3)
        r = m.solve_approach(40e-6, 0.0)
        if MPI.COMM_WORLD.rank == 0:
            print(repr(r.force))
        m.close()
        """
        )
    )
    env = dict(
        os.environ,
        PYTHONPATH=os.getcwd() + os.pathsep + os.environ.get("PYTHONPATH", ""),
        OMP_NUM_THREADS="1",
    )
    out = subprocess.run(
        [mpiexec, "-n", "2", sys.executable, str(script)],
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
        check=False,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    force = float(out.stdout.strip().splitlines()[-1])
    assert_allclose(force, serial.force, rtol=1e-6, err_msg="2 ranks vs serial")


# ----------------------------------------------------------------------------- slow
@pytest.mark.slow
def test_hertz_mesh_convergence():
    """The force error shall fall with an observed order >= 1 over three refinements and the
    finest mesh shall meet the issue's targets (force 0.1 %, a 0.5 %)."""
    h = SCENE.hertz
    rows = []
    for n in (3.0, 4.5, 6.0):
        r = fem.solve(SCENE, resolution=n)
        rows.append(
            (
                r.mesh.h_contact,
                abs(r.force / h.load - 1),
                abs(r.patch.semi_length / h.semi_length - 1),
            )
        )
    hs, ef, ea = map(np.array, zip(*rows, strict=True))
    order = np.polyfit(np.log(hs), np.log(ef), 1)[0]
    assert order >= 1.0, f"observed order {order:.2f}, errors {ef}"
    assert ef[-1] < 1e-3 and ea[-1] < 5e-3, (ef, ea)


@pytest.mark.slow
def test_load_control_target():
    """At 50 kN the semi-length shall be within 0.1 % of Hertz's 5.307 mm (resolution 6)."""
    sc = Scene(load=50e3)
    res = fem.solve(sc, mode="load", resolution=6)
    assert_allclose(res.patch.semi_length, sc.semi_length, rtol=1e-3, err_msg="a at 50 kN")


@pytest.mark.slow
def test_cosine_penalty_vs_active_set_and_meshed_surface():
    """On a cosine (lambda = 3a, A = 10 um, crest) penalty and active-set shall agree within
    0.2 %, and the meshed rough surface shall agree with the flat gap within 0.5 %."""
    lam, amp = 3 * SCENE.semi_length, 10e-6
    x = np.linspace(-0.06, 0.06, 1201)
    r = amp * np.cos(2 * math.pi * x / lam)
    act = fem.solve(SCENE, x, r, resolution=4)
    pen = fem.solve(SCENE, x, r, resolution=4, method="penalty")
    rough = fem.solve(SCENE, x, r, resolution=4, geometry="rough")
    assert_allclose(pen.force, act.force, rtol=2e-3, err_msg="penalty vs active-set")
    assert_allclose(rough.force, act.force, rtol=5e-3, err_msg="meshed vs flat")
