"""Fast wheel/rail contact filters and the definitions every model shares.

The base layer (filters <- meshes <- fem <- validation <- reports): nothing in this package
imports reports, validation, fem, matplotlib, pyvista, dolfinx or gmsh, not even inside a
function (``tests/filters/test_layering.py``).

Every contact model is a module offering the same calls (README, Definitions):

- ``equivalent_roughness(scene, x, r, *, positions, ...)`` -> q [m] at constant load
  (q = delta0 - delta, positive where the wheel rides on an asperity);
- ``blocked_force(scene, x, r, *, positions, ...)`` -> F [N] at imposed approach.

See :mod:`filters.models` for the registry that validation loops over.
"""

from .errors import (
    ContactEdgeError,
    ContactFilterError,
    ContactLostError,
    ConvergenceError,
    ResolutionError,
)
from .scene import Scene

__all__ = [
    "Scene",
    "ContactFilterError",
    "ContactEdgeError",
    "ContactLostError",
    "ConvergenceError",
    "ResolutionError",
]
