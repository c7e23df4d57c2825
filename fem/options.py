"""The finite-element model's keyword options as one typed, validated record.

Every public call of :mod:`fem` (:func:`fem.equivalent_roughness`, :func:`fem.blocked_force`,
:func:`fem.solve`, :func:`fem.sweep`, :func:`fem.build_model`) takes these options as
keywords and validates them through :class:`Options` before any work;
``filters.models.options("fem", {...})`` builds the same record from a mapping.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from filters import _validate as v
from filters.errors import ResolutionError
from meshes.block import MIN_ELEMENTS_PER_WAVELENGTH, check_block_size

__all__ = [
    "Options",
    "METHODS",
    "SYMMETRIES",
    "GEOMETRIES",
    "FAR_FIELDS",
    "MIN_RESOLUTION",
    "MIN_PER_WAVELENGTH",
]

#: Contact methods: the condensed face problem on one factorisation (:mod:`fem.condensed`),
#: the SNES variational inequality (reduced-space active set), penalty + Newton.
METHODS = ("condensed", "active-set", "penalty")
#: Symmetry choices of the block (``"auto"``: the smallest the roughness allows).
SYMMETRIES = ("auto", "quarter", "half", "full")
#: Roughness in the contact gap on a flat-topped block, or meshed as the top face.
GEOMETRIES = ("flat", "rough")
#: Far-face conditions: Boussinesq half-space displacements, or fixed faces.
FAR_FIELDS = ("boussinesq", "fixed")
#: Fewest elements per ``min(a, b, lambda_min / 2)`` (a P2 mesh needs >= 2 per a and >= 4
#: per shortest wavelength, :func:`meshes.block.block_layout`).
MIN_RESOLUTION = 2.0
#: Fewest elements per shortest wavelength (:data:`meshes.block.MIN_ELEMENTS_PER_WAVELENGTH`).
MIN_PER_WAVELENGTH = MIN_ELEMENTS_PER_WAVELENGTH


def _choice(name: str, value, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


@dataclass(frozen=True)
class Options:
    """Keyword options of the finite-element model (all keyword-only in the calls).

    Attributes
    ----------
    method : {"condensed", "active-set", "penalty"}
        The elastic block factorised once and the contact solved on its face
        (:mod:`fem.condensed`; the same discrete problem as ``"active-set"``), the SNES
        variational inequality (``vinewtonrsls``, refactorising at every Newton step), or
        penalty + Newton (:mod:`fem.contact`).
    resolution : float
        Elements per ``min(a, b)`` on the contact face, >= 2 (and per half shortest
        wavelength unless ``per_wavelength`` is given; :func:`meshes.block.block_layout`).
    per_wavelength : float or None
        Elements per shortest wavelength on the contact face, >= 4
        (:class:`filters.errors.ResolutionError` below); None: ``2 resolution``.
    wave_depth : float or None
        Depth of the layer at the wavelength's element size, in shortest wavelengths,
        > 0; below it the refined zone has the contact's size ``min(a, b) / resolution``
        (:mod:`meshes.block`); None: the whole refined zone at the wavelength's size.
    block_size : float
        Block extent beyond the refined zone, in contact semi-lengths a, >= 4.
    symmetry : {"auto", "quarter", "half", "full"}
        ``"auto"``: quarter for one position with roughness even about it, half for line
        roughness, full otherwise.
    geometry : {"flat", "rough"}
        Roughness in the gap, or meshed as the top face.
    penalty : float
        Penalty factor (kappa = penalty E_eff / h_c) [-], > 0; penalty method only.
    growth : float or None
        Element-size growth rate away from the contact [-], in (0, 1); None: 1.2 /
        resolution (clipped to [0.05, 0.6]), so the one resolution knob also refines the
        graded bulk, whose P2 error scales as growth^2 (measured: growth 0.4 costs 0.2 %
        in force).
    zone_margin : float
        Refined zone = margin x estimated contact extent [-], >= 1.
    element_size : float or None
        Explicit element size on the contact face [m], > 0 (overrides ``resolution``).
    degree : int
        Lagrange degree of the displacement, 1 or 2.
    petsc_options : dict or None
        Extra PETSc options (names without prefix): SNES/KSP ones for the SNES paths,
        ``mat_mumps_*`` ones for the factorisation of the condensed path. Options that
        stop a solve early (an equilibrium residual above 1e-6 P0 left, e.g. a loose
        ``snes_atol``) raise :class:`filters.errors.ConvergenceError`
        (:data:`fem.contact.RESIDUAL_BOUND`).
    far_field : {"boussinesq", "fixed"}
        Boussinesq displacements on the far faces (half-space), or fixed faces.
    comm : MPI communicator or None
        None: ``MPI.COMM_WORLD``.
    group_span : float
        Largest spread of the positions of a sweep that share a mesh, in contact
        semi-lengths a, > 0.
    load_rtol : float
        Relative load error [-] at which the load balance of a constant-load solve stops,
        in (1e-12, 1e-2). The approach error is about load_rtol P0 / K, i.e. 0.03 nm at
        1e-6 and delta0 = 40 um.
    smooth_offset : bool
        Also solve the smooth surface on the same mesh at each position and report the
        rough answer relative to it (:func:`fem.sweep`); needs ``geometry="flat"``.

    Raises
    ------
    TypeError
        On a value of the wrong kind.
    ValueError
        On a value out of its range (the message names the parameter and the range);
        :class:`filters.errors.ResolutionError` for ``resolution < 2`` and
        :class:`filters.errors.ContactEdgeError` for ``block_size < 4``.

    Examples
    --------
    >>> Options().resolution, Options(resolution=8).resolution
    (6.0, 8.0)
    >>> Options(zone_margin=0.5)
    Traceback (most recent call last):
    ...
    ValueError: zone_margin must be >= 1, got 0.5
    """

    method: str = "condensed"
    resolution: float = 6.0
    per_wavelength: float | None = None
    wave_depth: float | None = None
    block_size: float = 20.0
    symmetry: str = "auto"
    geometry: str = "flat"
    penalty: float = 1e3
    growth: float | None = None
    zone_margin: float = 1.15
    element_size: float | None = None
    degree: int = 2
    petsc_options: dict | None = None
    far_field: str = "boussinesq"
    comm: Any = None
    group_span: float = 0.5
    load_rtol: float = 1e-6
    smooth_offset: bool = False

    def __post_init__(self) -> None:
        checked = {
            "method": _choice("method", self.method, METHODS),
            "resolution": v.positive("resolution", self.resolution),
            "block_size": check_block_size(self.block_size),
            "symmetry": _choice("symmetry", self.symmetry, SYMMETRIES),
            "geometry": _choice("geometry", self.geometry, GEOMETRIES),
            "penalty": v.positive("penalty", self.penalty),
            "zone_margin": v.positive("zone_margin", self.zone_margin),
            "degree": v.integer("degree", self.degree, 1),
            "far_field": _choice("far_field", self.far_field, FAR_FIELDS),
            "group_span": v.positive("group_span", self.group_span),
            "load_rtol": v.in_range("load_rtol", self.load_rtol, 1e-12, 1e-2),
        }
        if self.element_size is None and checked["resolution"] < MIN_RESOLUTION:
            raise ResolutionError(
                f"resolution must be >= {MIN_RESOLUTION:g} elements per min(a, b, "
                f"lambda_min/2), got {checked['resolution']!r}: raise resolution"
            )
        if checked["zone_margin"] < 1.0:
            raise ValueError(f"zone_margin must be >= 1, got {checked['zone_margin']!r}")
        if checked["degree"] > 2:
            raise ValueError(f"degree must be 1 or 2, got {checked['degree']!r}")
        if self.growth is not None:
            checked["growth"] = v.in_range("growth", self.growth, 0.0, 1.0)
        if self.per_wavelength is not None:
            checked["per_wavelength"] = v.positive("per_wavelength", self.per_wavelength)
            if checked["per_wavelength"] < MIN_PER_WAVELENGTH:
                raise ResolutionError(
                    f"per_wavelength must be >= {MIN_PER_WAVELENGTH:g} elements per shortest "
                    f"wavelength, got {checked['per_wavelength']!r}: raise per_wavelength"
                )
        if self.wave_depth is not None:
            checked["wave_depth"] = v.positive("wave_depth", self.wave_depth)
        if self.element_size is not None:
            checked["element_size"] = v.positive("element_size", self.element_size)
        if self.petsc_options is not None and not isinstance(self.petsc_options, Mapping):
            raise TypeError(
                f"petsc_options must be a dict or None, got {type(self.petsc_options).__name__}"
            )
        if not isinstance(self.smooth_offset, bool):
            raise TypeError(
                f"smooth_offset must be a bool, got {type(self.smooth_offset).__name__}"
            )
        if self.smooth_offset and self.geometry != "flat":
            raise ValueError("smooth_offset=True needs geometry='flat'")
        if self.comm is not None and not all(hasattr(self.comm, k) for k in ("rank", "size")):
            raise TypeError(
                f"comm must be an MPI communicator or None, got {type(self.comm).__name__}"
            )
        for name, value in checked.items():  # store the checked (float/int) values
            object.__setattr__(self, name, value)

    @classmethod
    def from_keywords(cls, values: Mapping[str, Any]) -> Options:
        """The record from keyword options (:func:`filters.models.options`: ValueError
        naming the unknown ones and listing the options).

        Examples
        --------
        >>> Options.from_keywords({"resolution": 4}).resolution
        4.0
        """
        from filters.models import options

        return options("fem", values)

    @property
    def mesh_growth(self) -> float:
        """The growth rate used [-]: ``growth``, or 1.2 / resolution clipped to [0.05, 0.6]."""
        if self.growth is not None:
            return self.growth
        return min(max(1.2 / self.resolution, 0.05), 0.6)

    def replace(self, **changes) -> Options:
        """A copy with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)
