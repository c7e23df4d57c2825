"""Hertz solutions (filters/hertz.py) and the Scene built on them."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from filters import Scene
from filters.hertz import hertz_circular, hertz_elliptical

ES = 210e9 / (1 - 0.3**2)


def test_design_check_values():
    """The scene shall reproduce the README's Hertz check values (Definitions) to the digits."""
    s = Scene(wheel_radius=0.46, load=50e3)
    assert_allclose(s.semi_length, 5.307e-3, atol=0.5e-6, err_msg="a at 50 kN")
    assert_allclose(s.approach, 61.2e-6, atol=0.05e-6, err_msg="delta0 at 50 kN")
    s = Scene(wheel_radius=0.46, approach=40e-6)
    assert_allclose(s.semi_length, 4.290e-3, atol=0.5e-6, err_msg="a at 40 um")
    assert_allclose(s.load, 26.40e3, atol=5.0, err_msg="P at 40 um")


def test_circular_formulas_seed_eqs_1_to_3():
    """The circular solution shall satisfy seed Eqs (1) and (3) and K = 3P/(2 delta) exactly."""
    s = hertz_circular(radius=0.46, plane_strain_modulus=ES, load=50e3)
    assert_allclose(s.semi_length**2, 0.46 * s.approach, rtol=1e-14, err_msg="Eq. 1")
    assert_allclose(
        s.load, (2 / 3) * ES * math.sqrt(0.46) * s.approach**1.5, rtol=1e-13, err_msg="Eq. 3"
    )
    assert_allclose(
        s.load,
        (2 / 3) * s.peak_pressure * math.pi * s.semi_length**2,
        rtol=1e-13,
        err_msg="P = 2/3 p0 pi a^2",
    )
    assert_allclose(s.stiffness, 1.5 * s.load / s.approach, rtol=1e-14, err_msg="K")


@pytest.mark.parametrize("load", [1e3, 26.4e3, 50e3, 150e3])
def test_load_approach_round_trip(load):
    """A scene given its own Hertz approach shall return the load it came from within 1e-12."""
    for rt in (0.46, 0.3, 0.8):
        a = Scene(wheel_radius=0.46, rail_radius=rt, load=load)
        b = Scene(wheel_radius=0.46, rail_radius=rt, approach=a.approach)
        assert_allclose(b.load, load, rtol=1e-12, err_msg=f"R_t={rt}")
        assert_allclose(b.semi_length, a.semi_length, rtol=1e-12)
        assert_allclose(b.semi_width, a.semi_width, rtol=1e-12)


def _ellipse_radius(theta, a, b):
    return 1.0 / np.sqrt((np.cos(theta) / a) ** 2 + (np.sin(theta) / b) ** 2)


def _displacement(x0, a, b, p0, ec):
    """Boussinesq surface displacement at (x0, 0) under p0 sqrt(1 - x^2/a^2 - y^2/b^2).

    Independent quadrature in polar coordinates about the field point (removes the 1/rho
    singularity): u = 1/(pi E_c) int dtheta int ds p(x0 + s cos, s sin).
    Along a ray, 1 - (x/a)^2 - (y/b)^2 = c0 + c1 s - c2 s^2 and int_0^{s1} sqrt(...) ds is
    evaluated in closed form.
    """

    def ray(theta):
        c, s = np.cos(theta), np.sin(theta)
        c2 = (c / a) ** 2 + (s / b) ** 2
        c1 = -2 * x0 * c / a**2
        c0 = 1 - (x0 / a) ** 2
        # int_0^{s1} sqrt(c0 + c1 t - c2 t^2) dt, s1 the positive root
        disc = c1**2 + 4 * c2 * c0
        s1 = (c1 + math.sqrt(disc)) / (2 * c2)
        m = c1 / (2 * c2)  # centre of the quadratic
        rr = math.sqrt(disc) / (2 * c2)  # half-width: quad = c2 (rr^2 - (t - m)^2)

        def prim(t):
            u = t - m
            return 0.5 * (
                u * math.sqrt(max(rr**2 - u**2, 0.0))
                + rr**2 * math.asin(max(-1.0, min(1.0, u / rr)))
            )

        return math.sqrt(c2) * (prim(s1) - prim(0.0))

    val, _ = integrate.quad(ray, 0, 2 * math.pi, epsabs=0, epsrel=1e-11, limit=400)
    return p0 * val / (math.pi * ec)


@pytest.mark.parametrize("rail_radius", [0.3, 0.8, 0.1])
def test_elliptical_against_boussinesq_quadrature(rail_radius):
    """The elliptical Hertz solution shall satisfy the contact condition u = delta - x^2/(2R)
    of an independent Boussinesq quadrature of its own pressure within 1e-9."""
    s = hertz_elliptical(radius_x=0.46, radius_y=rail_radius, plane_strain_modulus=ES, load=50e3)
    ec = ES / 2
    a, b, p0 = s.semi_length, s.semi_width, s.peak_pressure
    assert_allclose(s.load, 2 / 3 * math.pi * a * b * p0, rtol=1e-13, err_msg="load integral")
    u0 = _displacement(0.0, a, b, p0, ec)
    assert_allclose(u0, s.approach, rtol=1e-9, err_msg="u(0,0) = delta")
    for frac in (0.3, 0.7):
        x0 = frac * a
        u = _displacement(x0, a, b, p0, ec)
        assert_allclose(
            u,
            s.approach - x0**2 / (2 * 0.46),
            rtol=1e-9,
            err_msg=f"u({frac}a, 0) = delta - x^2/(2R)",
        )
    # across the rail: swap roles by symmetry of the problem (a <-> b, R <-> R_t)
    t = hertz_elliptical(radius_x=rail_radius, radius_y=0.46, plane_strain_modulus=ES, load=50e3)
    assert_allclose(
        [t.semi_length, t.semi_width, t.approach],
        [b, a, s.approach],
        rtol=1e-10,
        err_msg="axis swap symmetry",
    )


def test_elliptical_tends_to_circular():
    """As R_t -> R the elliptical solution shall tend to the circular one (error ~ |R_t/R - 1|)."""
    c = hertz_circular(radius=0.46, plane_strain_modulus=ES, load=50e3)
    e = hertz_elliptical(
        radius_x=0.46, radius_y=0.46 * (1 + 1e-6), plane_strain_modulus=ES, load=50e3
    )
    assert_allclose(
        [e.semi_length, e.semi_width, e.approach],
        [c.semi_length, c.semi_length, c.approach],
        rtol=2e-6,
    )


def test_elongated_along_the_flatter_direction():
    """A rail radius smaller than the wheel radius shall give a > b (contact longer along x)."""
    s = Scene(wheel_radius=0.46, rail_radius=0.3, load=50e3)
    assert s.semi_length > s.semi_width
    s = Scene(wheel_radius=0.46, rail_radius=0.8, load=50e3)
    assert s.semi_length < s.semi_width


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"load": 0.0}, "load"),
        ({"load": -1.0}, "load"),
        ({"load": float("nan")}, "load"),
        ({"approach": -1e-6}, "approach"),
        ({"approach": float("inf")}, "approach"),
        ({"load": 5e4, "wheel_radius": 0.0}, "wheel_radius"),
        ({"load": 5e4, "rail_radius": -0.1}, "rail_radius"),
        ({"load": 5e4, "youngs_modulus": 0.0}, "youngs_modulus"),
        ({"load": 5e4, "poisson_ratio": 0.5}, "poisson_ratio"),
        ({"load": 5e4, "poisson_ratio": 0.0}, "poisson_ratio"),
    ],
)
def test_scene_bad_values(kwargs, name):
    """Every non-physical scene parameter shall raise ValueError naming the parameter."""
    with pytest.raises(ValueError, match=name):
        Scene(**kwargs)


def test_scene_needs_exactly_one_of_load_or_approach():
    """Giving both or neither of load and approach shall raise ValueError."""
    with pytest.raises(ValueError, match="exactly one"):
        Scene(wheel_radius=0.46)
    with pytest.raises(ValueError, match="exactly one"):
        Scene(wheel_radius=0.46, load=5e4, approach=4e-5)


def test_scene_wrong_type():
    """A non-numeric parameter shall raise TypeError naming it."""
    with pytest.raises(TypeError, match="load"):
        Scene(load="50 kN")


def test_scene_is_frozen_and_derives():
    """Scenes are immutable; with_load/with_approach keep geometry and materials."""
    s = Scene(wheel_radius=0.46, rail_radius=0.3, load=50e3)
    with pytest.raises(AttributeError):
        s.load = 1.0  # type: ignore[misc]
    t = s.with_approach(40e-6)
    assert t.rail_radius == 0.3 and t.approach == 40e-6
    assert_allclose(s.contact_modulus, 0.5 * 210e9 / (1 - 0.09), rtol=1e-15)


def test_time_domain_law_is_the_point_hertz_spring():
    """The Hertz time-domain law shall give C_H (delta + q(x_c))^(3/2), C_H = P0/delta0^1.5
    (seed Eq. 3), with q linearly interpolated between its samples, and 0 N without
    contact."""
    from filters.hertz import time_domain_law

    s = Scene(load=25e3)
    x = np.arange(200) * 2e-4
    q = 1e-6 * np.cos(2 * np.pi * x / 0.01)
    law = time_domain_law(s, x, q)
    c_h = s.load / s.approach**1.5
    xc = 57.3 * 2e-4
    qi = np.interp(xc, x, q)
    assert_allclose(law.force(xc, s.approach), c_h * (s.approach + qi) ** 1.5, rtol=1e-13)
    assert law.force(xc, -1e-5) == 0.0
