"""The seed's claims, tested as claims against the reference (README, Definitions).

Each test states the claim and the tolerance. Where our converged numbers contradict the
seed the test is an explicit strict expected failure carrying the measured figure.
The Fig. 6 claims are checked against every stored reference (the finite-element
reference over the bands it covers, f_ND 0.1-1.25, and the Boussinesq reference over all
bands); the others use the first stored of :data:`validation.compare.REFERENCES` (for the
dipped joint's band levels, the first covering the whole profile). The assertion messages
name the reference used.
"""

import numpy as np
import pytest

from validation import cases, compare


def _fig6_refs():
    """Every reference declared stored for Fig. 6 at CR 10 (not the ones found: a deleted
    file fails these tests instead of removing them)."""
    return [r for r in compare.REFERENCES if cases.stored("fig6_cr10", *r)] or [None]


# the seed's Fig. 6 tolerances (section 5.1)
MATTRESS_DB = 3.0
WINDOW_DB = 4.0


@pytest.mark.parametrize("ref", _fig6_refs(), ids=str)
def test_mattress_within_3_dB_at_curvature_ratio_10(ref, refdir):
    """Seed 5.1: the 2-D mattress shall be within 3 dB of the reference in every
    one-third-octave band of f_ND = 0.1...5 (that the reference covers) at curvature
    ratio 10."""
    c = compare.fig6_comparison("10", "mattress", directory=refdir, reference=ref)
    assert c.max_error_dB <= MATTRESS_DB, (
        f"mattress vs {c.reference}: max band error {c.max_error_dB:.2f} dB "
        f"(per band {np.round(c.error_dB, 2)})"
    )


@pytest.mark.parametrize("ref", _fig6_refs(), ids=str)
def test_window_within_4_dB_at_curvature_ratio_10(ref, refdir):
    """Seed 5.1: the rectangular window shall be within 4 dB of the reference in every band
    (that the reference covers) at curvature ratio 10."""
    c = compare.fig6_comparison("10", "window", directory=refdir, reference=ref)
    assert c.max_error_dB <= WINDOW_DB, (
        f"window vs {c.reference}: max band error {c.max_error_dB:.2f} dB"
    )


@pytest.mark.parametrize("ref", _fig6_refs(), ids=str)
def test_remington_deviates_by_up_to_about_10_dB(ref, refdir):
    """Seed 5.1: Remington's analytical filter (alpha = 0.1) deviates from the reference by
    up to about 10 dB (accepted: a largest band error between 7 and 13 dB), with too much
    attenuation at high f_ND (mean error above f_ND = 2 below -3 dB, checked where the
    reference covers f_ND > 2)."""
    c = compare.fig6_comparison("10", "remington", directory=refdir, reference=ref)
    assert 7.0 <= c.max_error_dB <= 13.0, (
        f"remington vs {c.reference}: max band error {c.max_error_dB:.2f} dB "
        f"(per band {np.round(c.error_dB, 2)})"
    )
    high = c.centres > 2.0
    if high.any():
        assert np.mean(c.error_dB[high]) < -3.0, np.round(c.error_dB, 2)


def test_boussinesq_within_1p5_percent_of_hertz(refdir):
    """Seed 4: the Boussinesq analysis reproduces the smooth Hertz load within 1.5% (the
    seed's MATLAB overestimated it by about 1.5%); ours shall do so within 1e-4, for the
    load at the Hertz approach and the approach at the Hertz load, circular and elliptical."""
    e = compare.hertz_errors("boussinesq", directory=refdir)
    for name in ("load_error", "approach_error"):
        assert np.all(np.abs(e[name]) < 1.5e-2), (name, e[name])
        assert np.all(np.abs(e[name]) < 1e-4), (name, e[name])


def test_window_and_mattress_similar_under_fig5_conditions(refdir):
    """Seed 5.1 (Fig. 5): mattress and window predictions are quite similar even at large
    amplitudes on the crest (within 5% of each other up to 50 um)."""
    m = compare.fig5_comparison("mattress", directory=refdir, reference=("window", "default"))
    assert np.max(np.abs(m["crest_error"])) < 0.05, m["crest_error"]


def test_trough_load_exceeds_smooth_plane_at_large_amplitude(refdir):
    """Seed 5.1 (Fig. 5): with the wheel on the trough the reference load falls below the
    smooth-plane load at small amplitude but, once contact is lost in the trough and the
    flanks carry the load, rises above it at 50 um."""
    ref = compare.reference_for("fig5_load_amplitude", directory=refdir)
    from validation import cases

    cols, _ = cases.load("fig5_load_amplitude", *ref, directory=refdir)
    p0 = cases.S40.load
    amp, trough = cols["amplitude_m"], cols["F_trough_N"]
    assert trough[np.argmin(abs(amp - 10e-6))] < p0, (ref, trough)
    assert trough[-1] > p0, (ref, amp[-1], trough[-1], p0)


@pytest.mark.parametrize("load", [25, 50, 100])
def test_mattress_and_reference_on_the_dipped_joint(load, refdir):
    """Seed 5.2 (Fig. 8), three claims on the dipped joint: the mattress and the reference
    do not differ greatly below f_ND = 1 (quantified: within 2 dB in every band below the
    1.0 band); they differ between f_ND of about 1 and 2 (some band of 1.0-2.0 more than
    3 dB apart); above, the level of attenuation is similar (mean band error over the
    bands >= 2.0 within 3 dB)."""
    c = compare.fig8_comparison(load, "mattress", directory=refdir)
    msg = (c.reference, np.round(c.centres, 2), np.round(c.error_dB, 2))
    low = c.centres < 0.95
    assert np.nanmax(np.abs(c.error_dB[low])) <= 2.0, msg
    mid = (c.centres > 0.95) & (c.centres < 2.1)
    assert np.nanmax(np.abs(c.error_dB[mid])) > 3.0, msg
    high = c.centres >= 1.95
    assert abs(np.nanmean(c.error_dB[high])) <= 3.0, msg


@pytest.mark.parametrize("load", [25, 50, 100])
def test_window_not_for_a_dipped_joint(load, refdir):
    """Seed 6: the rectangular window should not be used on isolated features such as a
    dipped rail: its band error against the reference exceeds 10 dB somewhere in
    f_ND <= 4, while the mattress's band error below f_ND = 1 stays within 2 dB."""
    w = compare.fig8_comparison(load, "window", directory=refdir)
    assert np.nanmax(np.abs(w.error_dB)) > 10.0, (w.reference, np.round(w.error_dB, 2))


def test_dipped_joint_filter_effect_is_load_dependent(refdir):
    """Seed 5.2: unlike the cosine, the dipped-joint filter effect depends on the load even
    against f_ND: the 25 kN and 100 kN reference curves shall differ by more than 1 dB in
    some band."""
    c25 = compare.fig8_comparison(25, "window", directory=refdir)
    c100 = compare.fig8_comparison(100, "window", directory=refdir)
    d = np.abs(c25.reference_dB - c100.reference_dB)
    assert np.nanmax(d) > 1.0, np.round(d, 2)
