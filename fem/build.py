"""Mesh the block for a set of wheel positions and set up its solver."""

from __future__ import annotations

from filters import _validate as v
from filters.scene import Scene

from ._profile import contact_zone, shortest_wavelength, surface_function
from .checks import Profile, check_scene, profile_inputs
from .grouping import choose_symmetry
from .options import Options

__all__ = ["build_model", "model_for"]

#: The options :class:`fem.contact.ContactModel` takes (the others size the mesh).
MODEL_OPTIONS = ("method", "geometry", "degree", "penalty", "petsc_options", "far_field")


def build_model(
    scene: Scene,
    x=None,
    r=None,
    *,
    positions=(0.0,),
    lateral=None,
    approach: float | None = None,
    **options,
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
        Approach used to size the refined zone [m], > 0; None: the scene's delta0, with
        the wheel resting on the local surface (constant load).
    **options
        :class:`fem.Options` fields (method, resolution, block_size, ...).

    Returns
    -------
    fem.contact.ContactModel
        Call its ``close()`` on every rank when done.
    """
    opts = Options.from_keywords(options)
    scene = check_scene(scene)
    profile = profile_inputs(scene, x, r, lateral, positions)
    return model_for(scene, profile, opts, approach)


def model_for(
    scene: Scene,
    profile: Profile,
    opts: Options,
    approach: float | None,
    *,
    translated: bool = False,
):
    """:func:`build_model` on checked inputs (a :class:`fem.checks.Profile`).

    With ``translated`` the positions are the members of a translated quarter model
    (:class:`fem.grouping.MeshGroup`): the block is built at the first one with a refined
    zone that holds each member's contact relative to its own position.
    """
    from mpi4py import MPI

    from meshes.block import block_layout

    from .contact import ContactModel

    x, r, lateral, pos = profile
    comm = MPI.COMM_WORLD if opts.comm is None else opts.comm
    surface = surface_function(x, r, lateral)
    # at constant load the wheel rests on the local surface: size the zone for an
    # overlap of delta0 below the highest point under the wheel
    d_est = scene.approach if approach is None else v.positive("approach", approach)

    def zone_of(points):
        return contact_zone(
            scene, surface, points, d_est, margin=opts.zone_margin, constant_load=approach is None
        )

    if translated:
        x0 = float(pos[0])
        parts = [zone_of(pos[i : i + 1]) for i in range(pos.size)]
        lo = x0 + min(z[0] - p for (z, _), p in zip(parts, pos, strict=True))
        hi = x0 + max(z[1] - p for (z, _), p in zip(parts, pos, strict=True))
        zone, width, x_range = (lo, hi), max(w for _, w in parts), (x0, x0)
        symmetry = "quarter"
    else:
        symmetry = choose_symmetry(opts.symmetry, profile, scene.semi_length)
        zone, width = zone_of(pos)
        x_range = (float(pos.min()), float(pos.max()))
    layout = block_layout(
        scene,
        resolution=opts.resolution,
        block_size=opts.block_size,
        symmetry=symmetry,
        x_range=x_range,
        zone=zone,
        zone_width=width,
        shortest_wavelength=shortest_wavelength(x, r),
        growth=opts.mesh_growth,
        element_size=opts.element_size,
        per_wavelength=opts.per_wavelength,
        wave_depth=opts.wave_depth,
    )
    solver = {k: getattr(opts, k) for k in MODEL_OPTIONS}
    return ContactModel(scene, layout, surface, comm=comm, **solver)
