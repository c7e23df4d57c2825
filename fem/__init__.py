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
solution). Every call takes the keyword options of :class:`Options`. ``import fem`` is
cheap: dolfinx is imported inside the functions.

Layout
------
:mod:`fem.options` (the options record), :mod:`fem.checks` (input checks),
:mod:`fem.grouping` (positions sharing a mesh, symmetry), :mod:`fem.predictor`
(starting approach of the next position), :mod:`fem.build` (mesh and model),
:mod:`fem.sweep` (many positions and the two questions), :mod:`fem.contact` (the
DOLFINx/PETSc model and its SNES paths), :mod:`fem.condensed` (the block factorised once,
the contact on its face) and :mod:`fem.complementarity` (the face problem),
:mod:`fem.costs` (:func:`statistics`: solver path and factorisation counts),
:mod:`fem.farfield` and :mod:`fem._profile` (numpy helpers).
"""

from __future__ import annotations

from filters.models import ModelInfo, register

from .build import build_model
from .checks import HALF_WINDOW
from .costs import statistics
from .options import Options
from .sweep import SweepResult, blocked_force, equivalent_roughness, solve, sweep, write_fields

__all__ = [
    "Options",
    "equivalent_roughness",
    "blocked_force",
    "solve",
    "sweep",
    "build_model",
    "SweepResult",
    "write_fields",
    "HALF_WINDOW",
    "statistics",
]

#: The finite-element model's registry entry (importing ``fem`` registers it).
MODEL_INFO = register(
    ModelInfo("fem", "fem", "finite elements", False, "several", True, False, 30.0)
)
