"""The wheel/rail scene every contact model takes (README, Definitions: "Scene")."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from . import _validate as v
from .hertz import HertzSolution, hertz_elliptical

__all__ = ["Scene", "STEEL_E", "STEEL_NU"]

#: Young's modulus of rail/wheel steel [Pa] (README, Definitions).
STEEL_E = 210e9
#: Poisson's ratio of steel (README, Definitions).
STEEL_NU = 0.3


@dataclass(frozen=True)
class Scene:
    """Geometry, materials and nominal load (or approach) of a wheel on a rail.

    Give exactly one of ``load`` or ``approach``; the other follows from Hertz
    (seed Eqs 1-3; the general elliptical solution when the radii differ,
    :func:`filters.hertz.hertz_elliptical`).

    Parameters
    ----------
    wheel_radius : float
        Wheel rolling radius R [m], > 0.
    rail_radius : float
        Rail transverse (head) radius R_t [m], > 0. Equal radii give a circular contact.
    youngs_modulus : float
        E of both bodies [Pa], > 0.
    poisson_ratio : float
        nu of both bodies, 0 < nu < 0.5.
    load : float or None
        Nominal wheel load P0 [N], > 0.
    approach : float or None
        Nominal approach delta0 [m], > 0.

    Raises
    ------
    TypeError, ValueError
        A value of the wrong kind or out of its range (the message names it); also a
        load or approach whose Hertz contact is not small against the radii, a/R or
        b/R_t > 0.1 (the Hertz small-contact assumption; :mod:`filters._validate`), e.g.
        ``load=1e12`` (a = 1.44 m on a 0.46 m wheel).

    Attributes
    ----------
    semi_length : float
        Hertz semi-axis a in the rolling direction [m].
    semi_width : float
        Hertz semi-axis b across the rail [m].
    approach, load : float
        delta0 [m] and P0 [N].
    stiffness : float
        Linearised contact stiffness K = dP/d delta = 3 P0 / (2 delta0) [N/m].
    peak_pressure : float
        Hertz peak pressure p0 [Pa].
    plane_strain_modulus : float
        E* = E / (1 - nu^2) of ONE body [Pa] (seed Eq. 3 notation).
    contact_modulus : float
        Hertz contact modulus of the pair, E*/2 [Pa].

    Notes
    -----
    What the line (2-D) models preserve when the contact is elliptical
    (R_t != R; seed, end of section 2.3): the rectangular window and the
    mattress keep the Hertz semi-length ``a`` in the rolling direction and the
    approach ``delta0``; the mattress also keeps the load ``P0`` (its radius
    R_m = a^2 / (2 delta0) and line stiffness k = 3 P0 R_m / (2 a^3) are chosen
    for that), so it keeps the linearised stiffness K as well. Neither keeps
    the contact width 2b or the pressure distribution. Remington's filter uses
    a circle of radius ``a``.

    Examples
    --------
    >>> s = Scene(wheel_radius=0.46, load=50e3)
    >>> round(s.semi_length * 1e3, 3), round(s.approach * 1e6, 1)
    (5.307, 61.2)
    >>> s = Scene(wheel_radius=0.46, approach=40e-6)
    >>> round(s.semi_length * 1e3, 3), round(s.load / 1e3, 2)
    (4.29, 26.4)
    """

    wheel_radius: float = 0.46
    rail_radius: float = 0.46
    youngs_modulus: float = STEEL_E
    poisson_ratio: float = STEEL_NU
    load: float | None = None
    approach: float | None = None
    _hertz: HertzSolution = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v.positive("wheel_radius", self.wheel_radius)
        v.positive("rail_radius", self.rail_radius)
        v.positive("youngs_modulus", self.youngs_modulus)
        v.in_range("poisson_ratio", self.poisson_ratio, 0.0, 0.5)
        if (self.load is None) == (self.approach is None):
            raise ValueError(
                "Scene needs exactly one of load [N] or approach [m], got "
                f"load={self.load!r}, approach={self.approach!r}"
            )
        if self.load is not None:
            v.positive("load", self.load)
        else:
            v.positive("approach", self.approach)
        h = hertz_elliptical(
            radius_x=self.wheel_radius,
            radius_y=self.rail_radius,
            plane_strain_modulus=self.plane_strain_modulus,
            load=self.load,
            approach=self.approach,
        )
        if not (h.load > 0 and h.approach > 0 and h.semi_length > 0 and h.semi_width > 0):
            given = (
                f"load = {self.load!r} N"
                if self.load is not None
                else f"approach = {self.approach!r} m"
            )
            raise ValueError(
                f"{given} is too small for floating point: its Hertz solution underflows to "
                f"load {h.load:.3g} N, approach {h.approach:.3g} m, a = {h.semi_length:.3g} m "
                "(load in N, approach in m)"
            )
        v.hertz_small(h, self.wheel_radius, self.rail_radius, by_load=self.load is not None)
        object.__setattr__(self, "_hertz", h)
        object.__setattr__(self, "load", h.load)
        object.__setattr__(self, "approach", h.approach)

    # --- materials -------------------------------------------------------------
    @property
    def plane_strain_modulus(self) -> float:
        """E* = E / (1 - nu^2) of one body [Pa]."""
        return self.youngs_modulus / (1.0 - self.poisson_ratio**2)

    @property
    def contact_modulus(self) -> float:
        """Hertz contact modulus of the steel pair, E*/2 [Pa]."""
        return 0.5 * self.plane_strain_modulus

    # --- Hertz -----------------------------------------------------------------
    @property
    def hertz(self) -> HertzSolution:
        """The smooth-surface Hertz solution of this scene."""
        return self._hertz

    @property
    def semi_length(self) -> float:
        """Hertz semi-axis a in the rolling direction [m]."""
        return self._hertz.semi_length

    @property
    def semi_width(self) -> float:
        """Hertz semi-axis b across the rail [m]."""
        return self._hertz.semi_width

    @property
    def stiffness(self) -> float:
        """Linearised contact stiffness K = 3 P0 / (2 delta0) [N/m]."""
        return self._hertz.stiffness

    @property
    def peak_pressure(self) -> float:
        """Hertz peak pressure p0 [Pa]."""
        return self._hertz.peak_pressure

    @property
    def is_circular(self) -> bool:
        """True when wheel and rail radii are equal (circular contact)."""
        return math.isclose(self.wheel_radius, self.rail_radius, rel_tol=1e-12)

    def with_load(self, load: float) -> Scene:
        """The same geometry and materials at another nominal load [N]."""
        return dataclasses.replace(self, load=load, approach=None)

    def with_approach(self, approach: float) -> Scene:
        """The same geometry and materials at another nominal approach [m]."""
        return dataclasses.replace(self, load=None, approach=approach)

    def as_dict(self) -> dict[str, float]:
        """The scene as a flat mapping, units in the keys (file headers and sidecars).

        Radii [m], E [Pa], nu, the nominal load P0 [N] and approach delta0 [m], and the
        Hertz semi-axes a, b [m].

        Examples
        --------
        >>> d = Scene(load=50e3).as_dict()
        >>> list(d)[:4], d["load_N"]
        (['wheel_radius_m', 'rail_radius_m', 'youngs_modulus_Pa', 'poisson_ratio'], 50000.0)
        """
        return {
            "wheel_radius_m": self.wheel_radius,
            "rail_radius_m": self.rail_radius,
            "youngs_modulus_Pa": self.youngs_modulus,
            "poisson_ratio": self.poisson_ratio,
            "load_N": self.load,
            "approach_m": self.approach,
            "semi_length_m": self.semi_length,
            "semi_width_m": self.semi_width,
        }
