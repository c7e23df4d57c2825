"""Tests of filters.window (rectangular window, seed section 3.1, Eq. 13)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from filters import ResolutionError, Scene, window

SCENE = Scene(wheel_radius=0.46, load=50e3)
A_SEMI = SCENE.semi_length  # 5.307 mm
DX = 5e-5


def grid(n: int = 2001, dx: float = DX) -> np.ndarray:
    return np.arange(n) * dx


def cosine_mean(amplitude, wavelength, xc, a):
    """Closed form of (1/2a) * integral_{xc-a}^{xc+a} A cos(2 pi x / lambda) dx."""
    k = 2 * np.pi / wavelength
    return amplitude * (np.sin(k * (xc + a)) - np.sin(k * (xc - a))) / (2 * a * k)


def test_transfer_matches_closed_form_moving_average():
    """|G| of Eq. 13 shall equal the exact moving average of a unit cosine at its peak."""
    lam = np.geomspace(0.2 * A_SEMI, 100 * A_SEMI, 200)
    expected = np.abs(cosine_mean(1.0, lam, 0.0, A_SEMI))
    assert_allclose(
        window.transfer(SCENE, lam),
        expected,
        rtol=1e-12,
        atol=1e-15,
        err_msg="|G| differs from the closed-form moving average of a cosine",
    )
    signed = window.transfer(SCENE, lam, signed=True)
    assert_allclose(
        signed,
        cosine_mean(1.0, lam, 0.0, A_SEMI),
        rtol=1e-12,
        atol=1e-15,
        err_msg="signed G differs from the closed form",
    )
    assert np.any(signed < 0), "signed G must be negative between f_ND = 1 and 2"


def test_transfer_dips_at_integer_fnd():
    """The window transfer shall vanish at f_ND = 2a / lambda = 1, 2, 3 (seed, after Eq. 13)."""
    f_nd = np.array([1.0, 2.0, 3.0])
    g = window.transfer(SCENE, 2 * A_SEMI / f_nd)
    assert_allclose(g, 0.0, atol=1e-15, err_msg="transfer not zero at integer f_ND")
    assert isinstance(window.transfer(SCENE, 0.1), float)


@pytest.mark.parametrize("wavelength_factor", [1.5, 3.0, 7.0, 40.0])
def test_equivalent_roughness_of_sampled_cosine(wavelength_factor):
    """The window q of a sampled cosine shall match the exact moving average within the
    linear-interpolation bound A (k dx)^2 / 8, at on- and off-grid wheel positions."""
    lam = wavelength_factor * A_SEMI
    amp = 10e-6
    x = grid(4001)
    r = amp * np.cos(2 * np.pi * x / lam)
    rng = np.random.default_rng(1)
    xc = np.concatenate([x[400:3600:97], rng.uniform(x[0] + A_SEMI, x[-1] - A_SEMI, 40)])
    q = window.equivalent_roughness(SCENE, x, r, positions=xc)
    bound = amp * (2 * np.pi * DX / lam) ** 2 / 8
    assert_allclose(
        q,
        cosine_mean(amp, lam, xc, A_SEMI),
        rtol=0,
        atol=bound + 1e-18,
        err_msg="window average of a cosine differs from the closed form",
    )


def test_equivalent_roughness_exact_on_linear_roughness():
    """The window shall average a piecewise-linear (here linear) profile exactly,
    fractional end cells included."""
    x = grid(1001)
    r = 3e-6 + 2e-4 * (x - 0.02)
    xc = np.array([0.0100001, 0.0123456789, 0.02, 0.0333333])
    q = window.equivalent_roughness(SCENE, x, r, positions=xc)
    assert_allclose(
        q,
        3e-6 + 2e-4 * (xc - 0.02),
        rtol=0,
        atol=1e-18,
        err_msg="mean of a ramp over a symmetric window is its centre value",
    )


def test_equivalent_roughness_exact_on_triangle():
    """The window shall integrate a triangular bump exactly (independent closed form)."""
    x = grid(1001)
    h, half = 5e-6, 4 * DX  # bump of height h and half-base 4 samples at x = 0.025
    r = np.maximum(0.0, h * (1 - np.abs(x - 0.025) / half))
    # whole bump inside the window: integral h * half -> mean h * half / (2a)
    xc = np.array([0.025, 0.025 + 0.3 * A_SEMI, 0.025 - 0.5 * A_SEMI])
    q = window.equivalent_roughness(SCENE, x, r, positions=xc)
    assert_allclose(q, h * half / (2 * A_SEMI), rtol=1e-12, err_msg="bump fully inside the window")


def test_default_positions_are_admissible_samples():
    """positions=None shall give every sample at least a inside the profile ends."""
    x = grid(1001)
    q = window.equivalent_roughness(SCENE, x, np.zeros_like(x))
    expected = np.count_nonzero((x >= x[0] + A_SEMI) & (x <= x[-1] - A_SEMI))
    assert q.shape == (expected,)


def test_blocked_force_is_load_plus_stiffness_times_mean():
    """The window blocked force shall be P0 + K times the exact mean (seed 3.1)."""
    x = grid(4001)
    lam, amp = 3 * A_SEMI, 5e-6
    r = amp * np.cos(2 * np.pi * x / lam)
    xc = x[500:3500:50]
    f = window.blocked_force(SCENE, x, r, positions=xc)
    k_lin = 1.5 * SCENE.load / SCENE.approach
    expected = SCENE.load + k_lin * cosine_mean(amp, lam, xc, A_SEMI)
    bound = k_lin * amp * (2 * np.pi * DX / lam) ** 2 / 8
    assert_allclose(f, expected, rtol=0, atol=bound + 1e-9, err_msg="F != P0 + K q")


def test_lateral_uses_line_nearest_centre():
    """Given several lateral lines, the window shall use the one nearest y = 0."""
    x = grid(1001)
    lines = np.stack([np.full_like(x, v) for v in (1e-6, 2e-6, 3e-6)], axis=1)
    q = window.equivalent_roughness(
        SCENE, x, lines, lateral=[-0.01, 0.002, 0.005], positions=[0.025]
    )
    assert_allclose(q, [2e-6], rtol=1e-12, err_msg="wrong lateral line used")


@settings(max_examples=25, deadline=None)
@given(alpha=st.floats(-3, 3), beta=st.floats(-3, 3), seed=st.integers(0, 2**16))
def test_linearity(alpha, beta, seed):
    """The window shall be linear in the roughness: q(alpha r1 + beta r2) = alpha q1 + beta q2."""
    rng = np.random.default_rng(seed)
    x = grid(401)
    r1, r2 = rng.normal(0, 1e-6, (2, x.size))
    xc = rng.uniform(x[0] + A_SEMI, x[-1] - A_SEMI, 7)
    q = window.equivalent_roughness(SCENE, x, alpha * r1 + beta * r2, positions=xc)
    q1 = window.equivalent_roughness(SCENE, x, r1, positions=xc)
    q2 = window.equivalent_roughness(SCENE, x, r2, positions=xc)
    assert_allclose(q, alpha * q1 + beta * q2, rtol=0, atol=1e-19, err_msg="not linear")


X = grid(1001)
R0 = np.zeros(X.size)


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"x": X * (1 + 0.1 * (np.arange(X.size) % 2))}, ValueError, "x must be"),
        ({"positions": [X[-1] - 0.5 * A_SEMI]}, ValueError, "positions"),
        ({"positions": [np.nan]}, ValueError, "positions"),
        ({"x": np.arange(1001) * 1e-3, "positions": [0.5]}, ResolutionError, "samples per"),
        ({"x": X[:150], "r": R0[:150], "positions": None}, ValueError, "too short"),
        ({"lateral": [0.0, 0.1]}, ValueError, "r must be 2-D"),
        ({"r": np.zeros((X.size, 3)), "lateral": [0.0, 0.1]}, ValueError, "lateral"),
        ({"scene": "scene"}, TypeError, "scene"),
    ],
)
def test_bad_input_raises_naming_parameter(kwargs, exc, match):
    """Every bad input shall raise before any work, naming the parameter (the checks every
    model shares, of x, r, positions and the scene: validation/test_contract.py)."""
    call = {"scene": SCENE, "x": X, "r": R0, "positions": [0.025]} | kwargs
    scene, x, r = call.pop("scene"), call.pop("x"), call.pop("r")
    with pytest.raises(exc, match=match):
        window.equivalent_roughness(scene, x, r, **call)
    with pytest.raises(exc, match=match):
        window.blocked_force(scene, x, r, **call)


@pytest.mark.parametrize("bad", [0.0, -1e-3, np.nan, np.inf, [1e-3, -1.0]])
def test_transfer_bad_wavelength(bad):
    """A non-positive or non-finite wavelength shall raise ValueError naming it."""
    with pytest.raises(ValueError, match="wavelength"):
        window.transfer(SCENE, bad)


def test_non_positive_load_rejected_by_scene():
    """A non-positive load shall raise when the scene is built, naming the load."""
    with pytest.raises(ValueError, match="load"):
        Scene(wheel_radius=0.46, load=-5e3)
    with pytest.raises(ValueError, match="load"):
        Scene(wheel_radius=0.46, load=0.0)


def test_semi_length_used_is_the_scene_hertz_length():
    """The window length shall be the scene's Hertz 2a (check value a = 5.307 mm at 50 kN)."""
    assert math.isclose(A_SEMI, 5.307e-3, rel_tol=2e-4)
    g = window.transfer(SCENE, 4 * 5.307e-3)
    assert math.isclose(g, 2 / math.pi, rel_tol=1e-3)


def test_time_domain_law_on_a_uniform_lift_is_hertz():
    """The window's time-domain law shall give the Hertz law P0 ((delta0 + h)/delta0)^(3/2)
    (seed Eq. 3) on a rail lifted uniformly by h, at any wheel position, to 1e-12, and 0 N
    once the rail is lower than the approach."""
    x = grid(2001)
    d0, p0 = SCENE.approach, SCENE.load
    for h in (0.0, 1e-6, -5e-6):
        law = window.time_domain_law(SCENE, x, np.full(x.size, h), half_window=4 * A_SEMI)
        for xc in (0.03, 0.0312345):
            want = p0 * ((d0 + h) / d0) ** 1.5
            assert_allclose(law.force(xc, d0), want, rtol=1e-12, atol=0, err_msg=f"{h}, {xc}")
    law = window.time_domain_law(SCENE, x, np.full(x.size, -2 * d0), half_window=4 * A_SEMI)
    assert law.force(0.03, d0) == 0.0
