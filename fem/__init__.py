"""The finite-element reference: DOLFINx contact of the wheel on a rough half-space.

The wheel is rigid and the block carries the combined compliance of both steel
bodies (E_eff = E/2, nu_eff = nu, so E_eff / (1 - nu_eff^2) = E*/2 =
``scene.contact_modulus``; :mod:`fem.contact`). The block is truncated with
Boussinesq far-field displacements so it behaves as a half-space; the roughness
enters the contact gap on a flat-topped block (``geometry="flat"``, one mesh for every
wheel position) or is meshed as the top face (``geometry="rough"``).

Answers the two questions of every contact model (:mod:`filters.models`):

- :func:`equivalent_roughness` -> q(x_c) = delta0 - delta(x_c) [m] at constant load P0
  (sign: q follows r at long wavelengths; the seed stores delta - delta0);
- :func:`blocked_force` -> F(x_c) [N] at the nominal approach delta0,

plus :func:`solve` (one position, the full :class:`fem.contact.ContactResult`) and
:func:`sweep` (many positions reusing the mesh, the compiled forms and the previous
solution). ``import fem`` is cheap: dolfinx is imported inside the functions.

Options shared by every call (keyword-only)
-------------------------------------------
method : {"active-set", "penalty"}
    SNES variational inequality (``vinewtonrsls``) or penalty + Newton.
resolution : float
    Elements per ``min(a, b, lambda_min/2)`` on the contact face, >= 2 (the one
    mesh knob; :func:`meshes.block.block_layout`).
block_size : float
    Block extent beyond the refined zone, in contact semi-lengths a, >= 4.
symmetry : {"auto", "quarter", "half", "full"}
    ``"auto"``: quarter for one position with roughness even about it, half for line
    roughness, full otherwise.
geometry : {"flat", "rough"}
    Roughness in the gap, or meshed as the top face.
penalty : float
    Penalty factor (kappa = penalty E_eff / h_c), > 0; penalty method only.
growth : float or None
    Element-size growth rate away from the contact, in (0, 1); None: 1.2 / resolution
    (clipped to [0.05, 0.6]), so the one resolution knob also refines the graded bulk,
    whose P2 error scales as growth^2 (measured: growth 0.4 costs 0.2 % in force).
zone_margin : float
    Refined zone = margin x estimated contact extent, >= 1.
element_size : float or None
    Explicit element size on the contact face [m] (overrides ``resolution``).
degree : int
    Lagrange degree, 1 or 2.
petsc_options : dict or None
    Extra SNES/KSP options.
far_field : {"boussinesq", "fixed"}
    Boussinesq displacements on the far faces (half-space), or fixed faces.
comm : MPI communicator or None
    None: MPI.COMM_WORLD.
progress : bool
    tqdm progress bar on stderr for sweeps.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from filters import _validate as v
from filters.models import ModelInfo, register
from filters.scene import Scene

from ._profile import (
    SEARCH_HALF_WIDTH,
    contact_zone,
    is_even_about,
    is_even_in_y,
    search_offsets,
    shortest_wavelength,
    touch_height,
)
from ._profile import surface_function as _surface_function

__all__ = [
    "equivalent_roughness",
    "blocked_force",
    "solve",
    "sweep",
    "build_model",
    "SweepResult",
    "write_fields",
]

#: The finite-element model's registry entry (importing ``fem`` registers it).
MODEL_INFO = register(
    ModelInfo("fem", "fem", "finite elements", False, "several", True, False, 30.0)
)

#: Profile half-window needed around each wheel position, in semi-lengths a.
HALF_WINDOW = 3.0


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Solves at several wheel positions on one mesh.

    Attributes
    ----------
    positions : ndarray
        Wheel-centre x_c [m].
    force, approach : ndarray
        Total force [N] and approach [m] at each position.
    results : tuple of ContactResult
    setup_time : float
        Mesh and set-up wall time [s].
    wall_time, cpu_time : float
        Total of the solves [s].
    dofs : int
        Largest number of degrees of freedom of the meshes used.
    meshes : int
        Number of meshes built (groups of positions).
    smooth : tuple of ContactResult or None
        The smooth-surface solves on the same meshes (``smooth_offset=True``).
    """

    positions: np.ndarray
    force: np.ndarray
    approach: np.ndarray
    results: tuple = field(repr=False)
    setup_time: float
    wall_time: float
    cpu_time: float
    dofs: int
    meshes: int = 1
    smooth: tuple | None = field(default=None, repr=False)


def _check_common(scene, method, symmetry, geometry, mode=None):
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a filters.Scene, got {type(scene).__name__}")
    if method not in ("active-set", "penalty"):
        raise ValueError(f"method must be 'active-set' or 'penalty', got {method!r}")
    if symmetry not in ("auto", "quarter", "half", "full"):
        raise ValueError(f"symmetry must be 'auto', 'quarter', 'half' or 'full', got {symmetry!r}")
    if geometry not in ("flat", "rough"):
        raise ValueError(f"geometry must be 'flat' or 'rough', got {geometry!r}")
    if mode is not None and mode not in ("load", "approach"):
        raise ValueError(f"mode must be 'load' or 'approach', got {mode!r}")


def _check_profile(scene, x, r, lateral, positions):
    """Validate (x, r, lateral, positions); return arrays (x may be None: smooth)."""
    a = scene.semi_length
    if x is None and r is None:
        if positions is None:
            positions = [0.0]
        p = v.finite_array("positions", np.atleast_1d(np.asarray(positions, dtype=float)))
        return None, None, None, p
    if x is None or r is None:
        raise ValueError("give both x [m] and r [m], or neither (smooth surface)")
    x, r, dx = v.profile(x, r, lateral=lateral)
    if lateral is not None:
        lateral, _ = v.uniform_grid("lateral", lateral)
    v.sampling(dx, a)
    if positions is None:
        lo, hi = x[0] + HALF_WINDOW * a, x[-1] - HALF_WINDOW * a
        positions = x[(x >= lo) & (x <= hi)]
    p = v.positions(positions, x, HALF_WINDOW * a)
    return x, r, lateral, p


def build_model(
    scene: Scene,
    x=None,
    r=None,
    *,
    positions=(0.0,),
    lateral=None,
    approach: float | None = None,
    method: str = "active-set",
    resolution: float = 6.0,
    block_size: float = 20.0,
    symmetry: str = "auto",
    geometry: str = "flat",
    penalty: float = 1e3,
    growth: float | None = None,
    zone_margin: float = 1.15,
    element_size: float | None = None,
    degree: int = 2,
    petsc_options: dict | None = None,
    far_field: str = "boussinesq",
    comm=None,
):
    """Mesh the block for these positions and set up the solver (a ContactModel).

    Parameters
    ----------
    scene : Scene
    x, r : array_like or None
        Profile grid [m] and roughness [m]; None for a smooth surface.
    positions : array_like
        Wheel-centre positions the mesh must serve [m].
    lateral : array_like or None
        Lateral positions [m] of the columns of a 2-D ``r``.
    approach : float or None
        Approach used to size the refined zone [m]; None: the scene's delta0.
    method, resolution, block_size, symmetry, geometry, penalty, growth, zone_margin,
    element_size, degree, petsc_options, far_field, comm
        See the module docstring.

    Returns
    -------
    fem.contact.ContactModel
    """
    _check_common(scene, method, symmetry, geometry)
    x, r, lateral, pos = _check_profile(scene, x, r, lateral, positions)
    zone_margin = v.positive("zone_margin", zone_margin)
    if zone_margin < 1.0:
        raise ValueError(f"zone_margin must be >= 1, got {zone_margin!r}")
    from mpi4py import MPI

    from meshes.block import block_layout

    from .contact import ContactModel

    comm = MPI.COMM_WORLD if comm is None else comm
    a = scene.semi_length
    surface = _surface_function(x, r, lateral)
    if symmetry == "auto":
        if not is_even_in_y(r, lateral):
            symmetry = "full"
        elif pos.size == 1 and is_even_about(x, r, float(pos[0]), SEARCH_HALF_WIDTH * a, lateral):
            symmetry = "quarter"
        else:
            symmetry = "half"
    elif symmetry == "quarter" and (
        pos.size != 1 or not is_even_about(x, r, float(pos[0]), SEARCH_HALF_WIDTH * a, lateral)
    ):
        raise ValueError("symmetry='quarter' needs one position with roughness even about it")
    elif symmetry in ("quarter", "half") and not is_even_in_y(r, lateral):
        raise ValueError(f"symmetry={symmetry!r} needs roughness even in y")
    # at constant load the wheel rests on the local surface: size the zone for an
    # overlap of delta0 below the highest point under the wheel
    d_est = scene.approach if approach is None else v.positive("approach", approach)
    zone, width = contact_zone(
        scene, surface, pos, d_est, margin=zone_margin, constant_load=approach is None
    )
    if growth is None:
        growth = min(max(1.2 / v.positive("resolution", resolution), 0.05), 0.6)
    lam = shortest_wavelength(x, r)
    layout = block_layout(
        scene,
        resolution=resolution,
        block_size=block_size,
        symmetry=symmetry,
        x_range=(float(pos.min()), float(pos.max())),
        zone=zone,
        zone_width=width,
        shortest_wavelength=lam,
        growth=growth,
        element_size=element_size,
    )
    return ContactModel(
        scene,
        layout,
        surface,
        method=method,
        geometry=geometry,
        degree=degree,
        penalty=penalty,
        petsc_options=petsc_options,
        far_field=far_field,
        comm=comm,
    )


def _solve_one(m, mode, xc, load, approach, history, lift, scene, load_rtol):
    """One solve of a sweep: constant load with the predicted approach, or imposed approach."""
    if mode == "approach":
        return m.solve_approach(approach, xc)
    guess = _predict(history, xc, lift, scene.with_load(load).approach)
    return m.solve_load(
        load,
        xc,
        approach_guess=guess,
        stiffness_guess=history[-1][3] if history else None,
        load_rtol=load_rtol,
    )


def _rank() -> int:
    from mpi4py import MPI

    return MPI.COMM_WORLD.rank


def _predict(history, xc: float, lift: float, hertz_approach: float) -> float:
    """Approach guess [m] at ``xc`` from the previous positions of the group.

    delta = e - lift: the wheel rests on the local surface (``lift``, the height [m] at
    which it first touches, raises it) and sinks by the elastic part e, which is
    extrapolated linearly from the last two positions (held from the last one, or the
    Hertz approach for the first).
    """
    if not history:
        return hertz_approach - lift
    x1, d1, h1 = history[-1][:3]
    e1 = d1 + h1
    if len(history) >= 2:
        x0, d0, h0 = history[-2][:3]
        if x1 != x0:
            e1 = e1 + (e1 - (d0 + h0)) * (xc - x1) / (x1 - x0)
    return e1 - lift


def _lift(surface, xc: float, scene: Scene) -> float:
    """Height [m] at which the wheel at x_c first touches the rigid surface."""
    s = search_offsets(scene.semi_length)
    return touch_height(s, surface(xc + s, np.zeros_like(s)), scene.wheel_radius)


def sweep(
    scene: Scene,
    x=None,
    r=None,
    *,
    positions,
    mode: str = "load",
    load: float | None = None,
    approach: float | None = None,
    lateral=None,
    progress: bool = True,
    model=None,
    group_span: float = 0.5,
    load_rtol: float = 1e-6,
    smooth_offset: bool = False,
    **options,
):
    """Solve at several wheel positions, reusing each mesh and the previous solution.

    Consecutive positions within ``group_span`` contact semi-lengths of the first of their
    group share one mesh (refined over the group only), its compiled forms and the
    previous solution as the starting guess; a lone position gets the smallest model its
    symmetry allows (a quarter model on a crest or trough). At constant load the approach
    of each position is predicted from the previous ones of its group (the extrapolated
    elastic part minus the lift of the wheel on the local surface) and the load balance
    starts from the previous position's measured contact stiffness.

    Parameters
    ----------
    scene : Scene
    x, r : array_like or None
        Profile [m]; None for a smooth surface.
    positions : array_like
        Wheel-centre positions x_c [m], solved in the given order.
    mode : {"load", "approach"}
        Constant load (``load`` [N], default the scene's P0) or imposed approach
        (``approach`` [m], default the scene's delta0).
    lateral : array_like or None
    progress : bool
        Show a tqdm bar on stderr (rank 0).
    model : ContactModel or None
        Reuse a model built by :func:`build_model` for these positions (one group).
    group_span : float
        Largest spread of positions sharing a mesh, in contact semi-lengths a, > 0.
    load_rtol : float
        Relative load error [-] at which the load balance stops, in [1e-12, 1e-2]
        (constant load only). The approach error is about load_rtol P0 / K, i.e.
        0.03 nm at 1e-6 and delta0 = 40 um.
    smooth_offset : bool
        Also solve the smooth surface on the same mesh at each position and report the
        rough answer relative to it: delta - delta_smooth + delta_Hertz at constant
        load, F - F_smooth + P_Hertz at imposed approach. The discretisation error of the
        smooth contact (about 1e-3 of delta0 at resolution 4) then cancels, which the
        small-amplitude cosines of Fig. 6 need (q of a few nm); doubles the cost.
    **options
        :func:`build_model` keywords (module docstring).

    Returns
    -------
    SweepResult
    """
    _check_common(
        scene,
        options.get("method", "active-set"),
        options.get("symmetry", "auto"),
        options.get("geometry", "flat"),
        mode,
    )
    x, r, lateral, pos = _check_profile(scene, x, r, lateral, positions)
    load = scene.load if load is None else v.positive("load", load)
    approach = scene.approach if approach is None else v.positive("approach", approach)
    load_rtol = v.in_range("load_rtol", load_rtol, 1e-12, 1e-2)
    a = scene.semi_length
    if model is not None:
        groups = [np.arange(pos.size)]
    else:
        span = v.positive("group_span", group_span) * a
        groups, start = [], 0
        for i in range(1, pos.size + 1):
            if i == pos.size or abs(pos[i] - pos[start]) > span * (1 + 1e-9):
                groups.append(np.arange(start, i))
                start = i
    from tqdm import tqdm

    results: list = [None] * pos.size
    smooth: list = [None] * pos.size
    if smooth_offset and options.get("geometry", "flat") != "flat":
        raise ValueError("smooth_offset=True needs geometry='flat'")
    wall = cpu = setup = 0.0
    dofs = 0
    bar = tqdm(
        total=pos.size,
        desc=f"fem sweep ({mode})",
        unit="pos",
        file=sys.stderr,
        disable=not progress or (model.comm.rank if model is not None else _rank()) != 0,
    )
    try:
        for idx in groups:
            t0 = time.perf_counter()
            built = model is None
            m = model
            if built:
                m = build_model(
                    scene,
                    x,
                    r,
                    positions=pos[idx],
                    lateral=lateral,
                    approach=approach if mode == "approach" else None,
                    **options,
                )
            setup += time.perf_counter() - t0
            dofs = max(dofs, m.dofs)
            try:
                history: list[tuple] = []  # (x_c, delta, lift, stiffness) of rough solves
                smooth_hist: list[tuple] = []  # the same for the smooth solves
                for i in idx:
                    xc = float(pos[i])
                    h = _lift(m.surface, xc, scene) if mode == "load" else 0.0
                    if smooth_offset:
                        m.use_roughness(False)
                        s_res = _solve_one(
                            m, mode, xc, load, approach, smooth_hist, 0.0, scene, load_rtol
                        )
                        m.use_roughness(True)
                        smooth[i] = s_res
                        smooth_hist.append((xc, s_res.approach, 0.0, s_res.stiffness))
                        # the rough solve starts from the smooth one, lifted
                        hint = [(xc, s_res.approach, 0.0, s_res.stiffness)]
                        res = _solve_one(m, mode, xc, load, approach, hint, h, scene, load_rtol)
                    else:
                        res = _solve_one(m, mode, xc, load, approach, history, h, scene, load_rtol)
                    history.append((xc, res.approach, h, res.stiffness))
                    results[i] = res
                    for rr in (res, smooth[i]):
                        if rr is not None:
                            wall += rr.wall_time
                            cpu += rr.cpu_time
                    bar.update()
                    bar.set_postfix(F=f"{res.force:.4g}", delta=f"{res.approach:.4g}")
            finally:
                if built:  # collective clean-up of the PETSc objects (every rank gets here)
                    m.close()
    finally:
        bar.close()
    force = np.array([q.force for q in results])
    delta = np.array([q.approach for q in results])
    if smooth_offset:  # remove the discretisation's own smooth error (module docstring)
        if mode == "load":
            delta = delta - np.array([q.approach for q in smooth]) + scene.with_load(load).approach
        else:
            force = force - np.array([q.force for q in smooth]) + scene.with_approach(approach).load
    return SweepResult(
        positions=pos,
        force=force,
        approach=delta,
        results=tuple(results),
        smooth=tuple(smooth) if smooth_offset else None,
        setup_time=setup,
        wall_time=wall,
        cpu_time=cpu,
        dofs=dofs,
        meshes=len(groups),
    )


def solve(
    scene: Scene,
    x=None,
    r=None,
    *,
    position: float = 0.0,
    mode: str = "approach",
    load: float | None = None,
    approach: float | None = None,
    lateral=None,
    **options,
):
    """One finite-element contact solve with the full result.

    Parameters
    ----------
    scene : Scene
    x, r : array_like or None
        Profile grid [m] and roughness [m] (positive for an asperity); None: smooth.
    position : float
        Wheel-centre x_c [m].
    mode : {"approach", "load"}
        Imposed approach (``approach`` [m], default the scene's delta0) or constant
        load (``load`` [N], default the scene's P0).
    lateral : array_like or None
    **options
        :func:`build_model` keywords (module docstring).

    Returns
    -------
    fem.contact.ContactResult

    Examples
    --------
    Smooth half-space at delta = 40 um (Hertz: 26.40 kN, a = 4.290 mm):

    >>> from filters import Scene
    >>> res = solve(Scene(approach=40e-6), resolution=4)    # doctest: +SKIP
    >>> abs(res.force / 26.40e3 - 1) < 0.01                   # doctest: +SKIP
    True
    """
    sw = sweep(
        scene,
        x,
        r,
        positions=[position],
        mode=mode,
        load=load,
        approach=approach,
        lateral=lateral,
        progress=False,
        **options,
    )
    return sw.results[0]


def equivalent_roughness(
    scene: Scene,
    x,
    r,
    *,
    positions=None,
    lateral=None,
    progress: bool = True,
    **options,
) -> np.ndarray:
    """Equivalent roughness at constant load, q(x_c) = delta0 - delta(x_c) [m].

    Sign (README, Definitions): q follows r at long wavelengths (the seed stores delta - delta0).
    delta0 is the scene's Hertz approach; delta is from the mean plane r = 0.

    Parameters
    ----------
    scene : Scene
        Gives the nominal load P0 [N] and delta0 [m].
    x : array_like
        Uniform ascending grid [m].
    r : array_like
        Roughness [m], 1-D (line) or 2-D (len(x), len(lateral)).
    positions : array_like or None
        Wheel-centre x_c [m]; None: every sample at least 3a from the ends.
    lateral : array_like or None
        Lateral positions [m] of the columns of a 2-D r.
    progress : bool
    **options
        Keywords of the module docstring (method, resolution, block_size, ...).

    Returns
    -------
    ndarray
        q [m] at each position.

    References
    ----------
    Seed paper, Eqs (1)-(3) and section 3 (equivalent roughness at constant load).

    Examples
    --------
    A uniform step of the surface by 1 um shifts q by 1 um:

    >>> import numpy as np
    >>> from filters import Scene
    >>> x = np.linspace(-0.05, 0.05, 1001)
    >>> q = equivalent_roughness(Scene(load=50e3), x, np.full_like(x, 1e-6),
    ...                          positions=[0.0], resolution=3)   # doctest: +SKIP
    >>> bool(abs(q[0] - 1e-6) < 1e-7)                             # doctest: +SKIP
    True
    """
    sw = sweep(
        scene,
        x,
        r,
        positions=positions,
        mode="load",
        lateral=lateral,
        progress=progress,
        **options,
    )
    return scene.approach - sw.approach


def blocked_force(
    scene: Scene,
    x,
    r,
    *,
    positions=None,
    lateral=None,
    progress: bool = True,
    **options,
) -> np.ndarray:
    """Blocked force F(x_c) [N]: total force with the wheel held at delta0.

    Parameters
    ----------
    scene : Scene
        Gives the nominal approach delta0 [m] (from the mean plane r = 0).
    x, r, positions, lateral, progress, **options
        As :func:`equivalent_roughness`.

    Returns
    -------
    ndarray
        F [N] at each position; its equivalent roughness is (F - P0) / K.

    Examples
    --------
    >>> import numpy as np
    >>> from filters import Scene
    >>> x = np.linspace(-0.05, 0.05, 1001)
    >>> F = blocked_force(Scene(approach=40e-6), x, np.zeros_like(x),
    ...                   positions=[0.0], resolution=4)   # doctest: +SKIP
    >>> bool(abs(F[0] / 26.40e3 - 1) < 0.01)                 # doctest: +SKIP
    True
    """
    sw = sweep(
        scene,
        x,
        r,
        positions=positions,
        mode="approach",
        lateral=lateral,
        progress=progress,
        **options,
    )
    return sw.force


def write_fields(model, path) -> str:
    """Write the model's current displacement [m] and contact pressure [Pa] for pyvista.

    Parameters
    ----------
    model : fem.contact.ContactModel
        After a solve.
    path : str or path-like
        Target ``.vtu`` file (a rank suffix is added under MPI).

    Returns
    -------
    str
        A path ``pyvista.read`` opens.
    """
    return model.write_vtu(path)
