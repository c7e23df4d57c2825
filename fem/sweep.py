"""Solves at many wheel positions, and the two questions of every contact model.

:func:`sweep` groups the positions (:mod:`fem.grouping`), builds one mesh per group
(:mod:`fem.build`), predicts each constant-load approach from the positions before it
(:mod:`fem.predictor`) and collects the results; :func:`equivalent_roughness` and
:func:`blocked_force` answer the two questions of :mod:`filters.models` with it.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from filters.scene import Scene

from .build import model_for
from .checks import Profile, Target, check_scene, profile_inputs, target
from .costs import LEDGER
from .grouping import MeshGroup, group_positions, plan_meshes
from .options import Options
from .predictor import SolvedPosition, first_touch, predict_approach

__all__ = [
    "SweepResult",
    "sweep",
    "solve",
    "equivalent_roughness",
    "blocked_force",
    "write_fields",
]


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Solves at several wheel positions on one mesh or a few.

    Attributes
    ----------
    positions : ndarray
        Wheel-centre x_c [m].
    force, approach : ndarray
        Total force [N] and approach [m] at each position (relative to the smooth solve
        with ``smooth_offset``, :func:`sweep`).
    results : tuple of ContactResult
    setup_time : float
        Mesh and set-up wall time [s].
    wall_time, cpu_time : float
        Total of the solves [s].
    dofs : int
        Largest number of degrees of freedom of the meshes used.
    meshes : int
        Number of meshes built (groups of positions; one factorisation each on the
        condensed path).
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


def _solve_one(m, xc: float, goal: Target, history, lift: float, scene: Scene, load_rtol: float):
    """One solve: constant load from the predicted approach, or imposed approach."""
    if goal.mode == "approach":
        return m.solve_approach(goal.approach, xc)
    guess = predict_approach(history, xc, lift, scene.with_load(goal.load).approach)
    return m.solve_load(
        goal.load,
        xc,
        approach_guess=guess,
        stiffness_guess=history[-1].stiffness if history else None,
        load_rtol=load_rtol,
    )


class _Run:
    """The state of one sweep: results per position, totals and the progress bar."""

    def __init__(self, scene: Scene, profile: Profile, opts: Options, goal: Target, bar):
        self.scene, self.profile, self.opts, self.goal, self.bar = scene, profile, opts, goal, bar
        n = profile.positions.size
        self.results: list = [None] * n
        self.smooth: list = [None] * n
        self.wall = self.cpu = self.setup = 0.0
        self.dofs = 0

    def group(self, group: MeshGroup, model=None) -> None:
        """Solve the positions of ``group`` on ``model`` (None: build one, close it after)."""
        t0 = time.perf_counter()
        m = model
        idx = group.indices
        if model is None:
            approach = self.goal.approach if self.goal.mode == "approach" else None
            sub = self.profile._replace(positions=self.profile.positions[idx])
            m = model_for(self.scene, sub, self.opts, approach, translated=group.translated)
        self.setup += time.perf_counter() - t0
        self.dofs = max(self.dofs, m.dofs)
        # a translated group solves every member at the first one's position
        at = float(self.profile.positions[idx[0]]) if group.translated else None
        self._smooth_of_group = None
        try:
            rough: list[SolvedPosition] = []  # what the rough solves tell the next one
            smooth: list[SolvedPosition] = []  # the same for the smooth solves
            for i in idx:
                self.position(m, int(i), rough, smooth, at)
        finally:
            if model is None:  # collective clean-up of the PETSc objects (every rank)
                LEDGER.add(self.opts, m.statistics())
                m.close()

    def position(self, m, i: int, rough: list, smooth: list, at: float | None) -> None:
        """Solve position ``i`` (and its smooth twin with ``smooth_offset``); with ``at``
        [m], on the roughness shifted so that x_c = ``at`` on the mesh is x_c on the rail."""
        scene, goal, rtol = self.scene, self.goal, self.opts.load_rtol
        xc = float(self.profile.positions[i])
        lift = first_touch(m.surface, xc, scene) if goal.mode == "load" else 0.0
        solve_at = xc if at is None else at
        if at is not None:
            m.shift_surface(xc - at)
        hint = rough
        solved = []
        if self.opts.smooth_offset:
            # on a translated mesh every member's smooth problem is the same: solve it once
            s_res = self._smooth_of_group if at is not None else None
            if s_res is None:
                m.use_roughness(False)
                s_res = _solve_one(m, solve_at, goal, smooth, 0.0, scene, rtol)
                m.use_roughness(True)
                solved.append(s_res)
                self._smooth_of_group = s_res
            self.smooth[i] = _moved(s_res, xc - solve_at)
            smooth.append(SolvedPosition(solve_at, s_res.approach, 0.0, s_res.stiffness))
            hint = smooth[-1:]  # the rough solve starts from the smooth one, lifted
        res = _solve_one(m, solve_at, goal, hint, lift, scene, rtol)
        rough.append(SolvedPosition(solve_at, res.approach, lift, res.stiffness))
        self.results[i] = _moved(res, xc - solve_at)
        for done in [*solved, res]:
            self.wall += done.solver.wall_time
            self.cpu += done.solver.cpu_time
        self.bar.update()
        self.bar.set_postfix(F=f"{res.force:.4g}", delta=f"{res.approach:.4g}")

    def result(self, meshes: int) -> SweepResult:
        force = np.array([q.force for q in self.results])
        delta = np.array([q.approach for q in self.results])
        goal, scene = self.goal, self.scene
        if self.opts.smooth_offset:  # remove the discretisation's own smooth error
            if goal.mode == "load":
                smooth = np.array([q.approach for q in self.smooth])
                delta = delta - smooth + scene.with_load(goal.load).approach
            else:
                smooth = np.array([q.force for q in self.smooth])
                force = force - smooth + scene.with_approach(goal.approach).load
        return SweepResult(
            positions=self.profile.positions,
            force=force,
            approach=delta,
            results=tuple(self.results),
            smooth=tuple(self.smooth) if self.opts.smooth_offset else None,
            setup_time=self.setup,
            wall_time=self.wall,
            cpu_time=self.cpu,
            dofs=self.dofs,
            meshes=meshes,
        )


def _moved(res, shift: float):
    """``res`` (solved at x_c on a translated mesh) reported at x_c + shift [m]."""
    if shift == 0.0:
        return res
    patch = dataclasses.replace(
        res.patch, centroid=res.patch.centroid + shift, line_x=res.patch.line_x + shift
    )
    return dataclasses.replace(res, position=res.position + shift, patch=patch)


def _rank(model) -> int:
    if model is not None:
        return model.comm.rank
    from mpi4py import MPI

    return MPI.COMM_WORLD.rank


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
    **options,
) -> SweepResult:
    """Solve at several wheel positions, reusing each mesh and the previous solution.

    Consecutive positions within ``group_span`` contact semi-lengths of the first of their
    group share one mesh (refined over the group only), its compiled forms and the
    previous solution as the starting guess; a lone position gets the smallest model its
    symmetry allows (a quarter model on a crest or trough), and the lone positions that get
    quarter models share ONE mesh, the roughness moved under the wheel instead of the wheel
    over it (:func:`fem.grouping.plan_meshes`; their smooth-surface problem is then the
    same, solved once). With the condensed method (the default) a mesh is factorised
    once for all its positions (:mod:`fem.condensed`). At constant load the approach
    of each position is predicted from the previous ones of its group (the extrapolated
    elastic part minus the lift of the wheel on the local surface) and the load balance
    starts from the previous position's measured contact stiffness.

    With ``smooth_offset=True`` the smooth surface is also solved on the same mesh at each
    position and the rough answer is reported relative to it: delta - delta_smooth +
    delta_Hertz at constant load, F - F_smooth + P_Hertz at imposed approach. The
    discretisation error of the smooth contact (about 1e-3 of delta0 at resolution 4)
    then cancels, which the small-amplitude cosines of Fig. 6 need (q of a few nm); it
    doubles the cost.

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
        Lateral positions [m] of the columns of a 2-D ``r``.
    progress : bool
        Show a tqdm bar on stderr (rank 0).
    model : ContactModel or None
        Reuse a model built by :func:`fem.build_model` for these positions (one group).
    **options
        :class:`fem.Options` fields (method, resolution, group_span, load_rtol,
        smooth_offset, ...).

    Returns
    -------
    SweepResult
    """
    opts = Options.from_keywords(options)
    scene = check_scene(scene)
    goal = target(scene, mode, load, approach)
    profile = profile_inputs(scene, x, r, lateral, positions)
    pos = profile.positions
    if model is not None:
        groups = [MeshGroup(np.arange(pos.size))]
    else:
        runs = group_positions(pos, opts.group_span * scene.semi_length)
        groups = plan_meshes(runs, profile, opts.symmetry, opts.geometry, scene.semi_length)
    from tqdm import tqdm

    bar = tqdm(
        total=pos.size,
        desc=f"fem sweep ({mode})",
        unit="pos",
        file=sys.stderr,
        disable=not progress or _rank(model) != 0,
    )
    run = _Run(scene, profile, opts, goal, bar)
    try:
        for idx in groups:
            run.group(idx, model)
    finally:
        bar.close()
    return run.result(len(groups))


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
        Lateral positions [m] of the columns of a 2-D ``r``.
    **options
        :class:`fem.Options` fields.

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
    scene: Scene, x, r, *, positions=None, lateral=None, progress: bool = True, **options
) -> np.ndarray:
    """Equivalent roughness at constant load, q(x_c) = delta0 - delta(x_c) [m].

    Sign (README, Definitions): q follows r at long wavelengths (the seed stores
    delta - delta0). delta0 is the scene's Hertz approach; delta is measured from the
    mean plane r = 0, at the scene's load P0.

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
        Show a progress bar on stderr.
    **options
        :class:`fem.Options` fields (method, resolution, block_size, ...).

    Returns
    -------
    ndarray
        One q [m] per wheel position, in the order given.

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
    sw = _answer("load", scene, x, r, positions, lateral, progress, options)
    return scene.approach - sw.approach


def blocked_force(
    scene: Scene, x, r, *, positions=None, lateral=None, progress: bool = True, **options
) -> np.ndarray:
    """Blocked force F(x_c) [N]: total force with the wheel held at delta0.

    The arguments are those of :func:`equivalent_roughness`; the scene gives the nominal
    approach delta0 [m] (from the mean plane r = 0). The equivalent roughness of the
    result is (F - P0) / K. Where the wheel held at delta0 touches nothing the force is
    exactly 0 N (loss of contact, the contract of :mod:`filters.models`), not an error.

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
    return _answer("approach", scene, x, r, positions, lateral, progress, options).force


def _answer(mode, scene, x, r, positions, lateral, progress, options) -> SweepResult:
    return sweep(
        scene, x, r, positions=positions, mode=mode, lateral=lateral, progress=progress, **options
    )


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
