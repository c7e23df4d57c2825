"""Stability map and model selection: stored map sound, each failure mode reproduced live.

Failure modes (validation/stability.py): loss of contact in the trough, several contact
patches, a model's own domain error (contact beyond its window), band error above 1 and
3 dB. Each is reproduced here by a live computation at one cell.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import Scene, analysis, roughness
from filters.errors import ContactEdgeError
from validation import cases, select, stability


@pytest.fixture(scope="module")
def stored(refdir):
    return stability.load(directory=refdir)


def _cell(m, cr, f):
    k = np.flatnonzero((m["cr"] == cr) & np.isclose(m["f_nd"], f, rtol=1e-6))
    assert k.size == 1, (cr, f)
    return int(k[0])


def test_trough_loses_contact_and_splits_at_low_curvature_ratio():
    """At CR 0.3 and f_ND 0.5 the wheel on the trough shall bear on two flank patches with
    no pressure at the trough centre; at CR 10 it shall keep one patch through the centre."""
    a = cases.S40.semi_length
    lam = 2 * a / 0.5
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=0.3, wheel_radius=0.46
    )
    assert stability.trough_regime(lam, amp) == (True, 2)
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=10, wheel_radius=0.46
    )
    assert stability.trough_regime(lam, amp) == (False, 1)


def test_mattress_raises_when_the_contact_leaves_its_window():
    """A profile that stops short of where the trough contact spreads (the flanks towards
    the crests) shall make the mattress raise ContactEdgeError (its own domain check)
    instead of returning a number."""
    s = cases.S40
    lam = 2 * s.semi_length / 0.3
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=0.3, wheel_radius=0.46
    )
    x, r = analysis.cosine_profile(s, wavelength=lam, amplitude=amp, margin=0.0)
    keep = np.abs(x - lam / 2) <= 1.6 * s.semi_length  # the profile stops short of the crests
    x, r = x[keep], r[keep]
    from filters import mattress

    with pytest.raises(ContactEdgeError, match="window"):
        mattress.equivalent_roughness(s, x, r, positions=[lam / 2])


def test_stored_map_matches_a_live_cell(stored):
    """One stored cell (CR 0.3, f_ND 0.5) shall be reproduced live: the mattress error
    above 3 dB there, the window's too, within 0.01 dB of the stored figures."""
    k = _cell(stored, 0.3, 0.501187)
    live = stability.run(curvature_ratios=(0.3,), models=stored["models"], progress=False)
    kl = _cell(live, 0.3, 0.501187)
    assert_allclose(live["error_dB"][kl], stored["error_dB"][k], atol=0.01)
    assert np.all(live["status"][kl] == stored["status"][k])
    assert live["trough_lost"][kl] == 1.0 and live["patches"][kl] == 2.0


def test_map_shows_every_error_class(stored):
    """The stored map shall hold cells of each class: <= 1 dB, 1-3 dB and > 3 dB."""
    st = stored["status"]
    for code in (0, 1, 2):
        assert np.any(st == code), stability.STATUS[code]


def test_selection_picks_the_window_for_gentle_long_roughness(refdir):
    """A gentle long-wavelength cosine shall be given the cheapest model, the window."""
    s = Scene(approach=40e-6)
    x = np.arange(20000) * 5e-5
    r = roughness.cosine(x, amplitude=2e-6, wavelength=0.04)
    rec = select.recommend(s, x, r, tolerance_dB=1.0, directory=refdir)
    assert rec.model == "window", rec.reason


def test_selection_refuses_models_that_miss_the_lift_on_a_dipped_joint(refdir):
    """On the dipped joint (3 mm, 0.5 m, 50 kN; its band CRs are all >= 7, where the
    cosine map calls the window exact) the window, Remington and the mattress miss the
    wheel's geometric lift on the slopes (32, 33 and 16 um below the FE, band levels
    8-21 dB off it: the accuracy tables of validation/test_elastic_line.py) and shall not
    be recommended at 1 dB; the pick shall be the elastic line (0.03 dB against the FE
    there), and the reason shall name the lift."""
    s = Scene(wheel_radius=0.46, load=50e3)
    x, r, _ = cases.dipped_profile(s)
    rec = select.recommend(s, x, r, tolerance_dB=1.0, directory=refdir)
    assert rec.model == "elastic_line", rec.reason
    assert set(rec.lift_excluded) == {"window", "remington", "mattress"}, rec
    # R s^2 / 2 with the joint's largest slope 2 h / l (seed Eq. 16), within 2 %: the
    # slope falls by s R / l = 1 % between the cusp and where the wheel touches
    assert rec.clearance == pytest.approx(0.46 * (2 * 3e-3 / 0.5) ** 2 / 2, rel=0.02)
    assert "geometric lift" in rec.reason and "mattress misses" in rec.reason


def test_rigid_clearance_on_a_slope_and_a_gentle_cosine():
    """The rigid wheel's clearance shall be R s^2 / 2 on a constant slope s (to the
    sampling, dx^2 / (2R)) and 0 on a cosine whose curvature ratio exceeds 1 at the
    crests and troughs (to rounding)."""
    s = Scene(wheel_radius=0.46, load=50e3)
    dx = s.semi_length / 80
    x = np.arange(6000) * dx
    for slope in (0.002, 0.01, 0.02):
        b = select.rigid_clearance(s, x, slope * x)
        assert_allclose(b, 0.46 * slope**2 / 2, rtol=0, atol=dx**2 / (2 * 0.46))
    lam = 6 * s.semi_length
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=10.0, wheel_radius=0.46
    )
    b = select.rigid_clearance(s, x, roughness.cosine(x, amplitude=amp, wavelength=lam))
    crest = np.isclose(np.cos(2 * np.pi * x[240:-240] / lam), 1.0, atol=1e-6)
    assert crest.any() and np.all(np.abs(b[crest]) <= 1e-15)


def test_selection_refuses_fast_models_where_the_trough_is_lost(refdir):
    """A steep cosine (CR about 0.3 at f_ND 0.5) shall not be given one of the seed's fast
    filters (window, mattress, Remington: 3-5 dB off the FE there, stability map) at a
    1 dB tolerance, and the reason shall say why; the pick shall be a model whose mapped
    error there meets the tolerance (the elastic line, 0.003 dB against the FE, issue 17)."""
    s = Scene(approach=40e-6)
    lam = 2 * s.semi_length / 0.5
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=0.35, wheel_radius=0.46
    )
    x = np.arange(40000) * 2.5e-5
    r = roughness.cosine(x, amplitude=amp, wavelength=lam)
    rec = select.recommend(s, x, r, tolerance_dB=1.0, directory=refdir)
    assert rec.model not in ("window", "mattress", "remington"), rec
    assert rec.errors_dB[rec.model] <= 1.0, rec
    for seed in ("window", "mattress", "remington"):
        assert rec.errors_dB[seed] > 1.0 and f"{seed} " in rec.reason, rec
    # a tolerance no fast model meets there: a reference model, and the reason says so
    strict = select.recommend(s, x, r, tolerance_dB=0.001, directory=refdir)
    assert strict.model in ("boussinesq", "fem"), strict
    assert "no mapped fast model meets the tolerance" in strict.reason, strict
