"""Profile helpers of the FE model: first touch and refined-zone sizing (numpy only)."""

import numpy as np
import pytest

from fem._profile import (
    contact_zone,
    search_offsets,
    shortest_wavelength,
    surface_function,
    touch_height,
)
from filters import Scene
from filters.errors import ContactEdgeError
from filters.roughness import amplitude_for_curvature_ratio


def _trough_case():
    """Wheel centred on the trough of a cosine at curvature ratio 0.3, f_ND = 0.089:
    the trough is tighter than the wheel, which bridges it and touches both flanks."""
    s = Scene(approach=40e-6)
    lam = 2 * s.semi_length / 0.0891
    amp = amplitude_for_curvature_ratio(wavelength=lam, curvature_ratio=0.3, wheel_radius=0.46)
    x = np.arange(-3 * lam, 3 * lam, lam / 2000)
    r = amp * np.cos(2 * np.pi * x / lam)
    return s, lam, x, r


def test_first_touch_on_the_flanks_of_a_tight_trough():
    """On a trough tighter than the wheel the first touch shall lie on the flanks, where
    the surface minus the wheel profile is highest (checked on a fine independent grid),
    beyond 6a from the wheel centre."""
    s, lam, x, r = _trough_case()
    xc = lam / 2
    surf = surface_function(x, r, None)
    off = search_offsets(s.semi_length)
    h = touch_height(off, surf(xc + off, np.zeros_like(off)), s.wheel_radius)
    fine = np.linspace(-0.5 * lam, 0.5 * lam, 200001)
    ref = np.max(np.interp(xc + fine, x, r) - fine**2 / (2 * s.wheel_radius))
    assert h == pytest.approx(ref, abs=1e-8)
    i = np.argmax(np.interp(xc + fine, x, r) - fine**2 / (2 * s.wheel_radius))
    assert abs(fine[i]) > 6 * s.semi_length


def test_zone_holds_both_flank_patches():
    """At constant load the refined zone on the bridged trough shall reach beyond the
    far edge of each flank overlap (the patch is centred on its overlap run)."""
    s, lam, x, r = _trough_case()
    xc = lam / 2
    surf = surface_function(x, r, None)
    (lo, hi), _ = contact_zone(s, surf, np.array([xc]), s.approach, margin=1.0, constant_load=True)
    off = search_offsets(s.semi_length)
    rx = surf(xc + off, np.zeros_like(off))
    over = s.approach + rx - off**2 / (2 * s.wheel_radius) - touch_height(off, rx, s.wheel_radius)
    far = off[over > 0].max()
    assert hi - xc > 0.95 * far and xc - lo > 0.95 * far


def test_touch_at_the_end_of_the_search_raises():
    """A surface rising faster than the wheel profile to the end of the search shall raise
    ContactEdgeError instead of returning the end value."""
    off = search_offsets(5e-3)
    with pytest.raises(ContactEdgeError, match="first touches"):
        touch_height(off, 1e-3 * off**2 / off.max() ** 2 + off**2, 0.46)


@pytest.mark.parametrize("periods", [4.0, 8.25, 40.0])
def test_shortest_wavelength_of_a_cosine_is_its_wavelength(periods):
    """The shortest wavelength of a cosine shall be its wavelength within 1 %, however
    few periods (>= 4, as the Fig. 6 profiles) the record holds (a Hann window's leakage
    read 25 % short over 8.25)."""
    lam = 8.26e-3
    x = np.linspace(0.0, periods * lam, 4001)
    r = 1e-6 * np.cos(2 * np.pi * x / lam + 0.3)
    assert shortest_wavelength(x, r) == pytest.approx(lam, rel=1e-2)


def test_shortest_wavelength_of_two_cosines_is_the_shorter():
    """With a second cosine at 10 % of the first's amplitude, the shorter wavelength shall
    be found (above the 1e-2 level) within 1 %; at 0.1 % (below the level) the longer."""
    x = np.linspace(0.0, 0.1, 8001)
    lam1, lam2 = 8.26e-3, 1.7e-3

    def r(weak):
        return np.cos(2 * np.pi * x / lam1) + weak * np.cos(2 * np.pi * x / lam2)

    assert shortest_wavelength(x, r(0.1)) == pytest.approx(lam2, rel=1e-2)
    assert shortest_wavelength(x, r(1e-3)) == pytest.approx(lam1, rel=1e-2)


def test_shortest_wavelength_of_a_broad_spectrum_is_the_level_crossing():
    """A spectrum that decays smoothly (a cusp: amplitude ~ 1/k^2) shall keep the highest
    frequency at 1e-2 of the largest, not a peak below it: its wavelength lies near
    the record length over sqrt(100) ~ 1/10 of it (a cusp's spectrum falls as 1/k^2)."""
    x = np.linspace(-0.5, 0.5, 20001)
    r = np.abs(x)  # a cusp, detrended to a tent
    lam = shortest_wavelength(x, r)
    assert 0.02 < lam < 0.2
    assert lam < shortest_wavelength(x, np.cos(2 * np.pi * x))  # far shorter than a tone's
