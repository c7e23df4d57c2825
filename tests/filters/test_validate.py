"""Tests of filters._validate (the input checks every model shares)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import Scene, bands, models, roughness
from filters import _validate as v

SCENE = Scene(load=50e3)
A = SCENE.semi_length


def test_float32_grid_is_accepted_as_the_uniform_grid_it_stores():
    """A uniform grid passed as float32 shall be accepted (its spacing varies only by the
    float32 rounding) and returned as the exact float64 grid through its ends."""
    x64 = np.arange(-400, 401) * (A / 20)  # 0.27 mm over +-0.11 m: rounding 2e-5 of dx
    x, dx = v.uniform_grid("x", x64.astype(np.float32))
    assert x.dtype == np.float64
    assert_allclose(np.diff(x), dx, rtol=1e-12, atol=0.0, err_msg="not snapped onto the grid")
    assert_allclose(x, x64, rtol=0.0, atol=1e-8, err_msg="grid moved beyond float32 rounding")


def test_float32_grid_too_coarse_for_its_values_is_refused_naming_the_precision():
    """A float32 grid whose rounding exceeds 1 % of its spacing (400000 samples of 50 um:
    4.8 um) shall be refused with a message naming the precision and float64."""
    x = (np.arange(400000) * 5e-5).astype(np.float32)
    with pytest.raises(ValueError, match=r"x holds 400000 samples .* pass x as float64"):
        v.uniform_grid("x", x)


def test_float64_non_uniform_grid_is_still_refused():
    """A float64 grid varying by more than UNIFORM_RTOL of dx shall still be refused (the
    float32 allowance shall not apply to it)."""
    x = np.arange(801) * 2.6e-4
    x[400] += 1e-9  # 4e-6 of dx
    with pytest.raises(ValueError, match="x must be uniformly spaced"):
        v.uniform_grid("x", x)


@pytest.mark.parametrize("name", ["window", "mattress", "remington", "elastic_line"])
def test_models_on_a_float32_profile_match_float64(name):
    """Every line model given x, r and positions as float32 shall give the float64 answer
    within the float32 rounding of r (1e-7 relative of 2 um: 2e-13 m, allowed 1e-12 m)."""
    x = np.arange(-400, 401) * (A / 20)
    r = roughness.cosine(x, amplitude=2e-6, wavelength=6 * A)
    pos = x[np.abs(x) < 5 * A]
    mod = models.get_model(name)
    q64 = mod.equivalent_roughness(SCENE, x, r, positions=pos)
    f32 = np.float32
    q32 = mod.equivalent_roughness(SCENE, x.astype(f32), r.astype(f32), positions=pos.astype(f32))
    assert_allclose(q32, q64, rtol=0.0, atol=1e-12, err_msg=f"{name}: float32 input")


def test_filter_effect_with_float32_positions():
    """filter_effect shall take float32 x and positions of q (samples of x to float32
    rounding) and give the float64 answer (q = r: 0 dB, to 1e-6 dB)."""
    x = np.arange(20000) * 1e-4
    r = roughness.random_from_spectrum(x, spectrum="cnossos_rail_average_network", seed=1)
    keep = slice(100, -100)
    c, d = bands.filter_effect(
        x.astype(np.float32), r, r[keep], positions=x[keep].astype(np.float32), centres=[0.01]
    )
    assert_allclose(d, [0.0], rtol=0.0, atol=1e-6, err_msg="q = r gives 0 dB")
