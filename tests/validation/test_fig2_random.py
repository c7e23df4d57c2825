"""Tests of validation.fig2_random (the seed Fig. 2 analogue) and its stored results."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal, assert_equal

from filters import Scene, random_field
from filters.roughness import load_spectrum
from validation import fig2_random as fig2
from validation import store

SMALL = dict(realisations=2, lines=5, length=0.25, f_lo=400.0, f_hi=5000.0, seed=4)


@pytest.fixture(scope="module")
def small():
    return fig2.compute(models=("mattress", "dprs", "window"), **SMALL)


def test_window_curve_equals_band_average_of_sinc_squared(small):
    """On the periodic realisations the window's filter effect shall equal the band average
    of sinc^2(2a/lambda) weighted by the input periodogram (an independent computation
    from the generated lines), within 0.05 dB: the window averages the linear interpolant of
    the samples, a relative amplitude error ~ (2 pi dx / lambda)^2 / 12 = 0.3 % at 4 kHz,
    larger in dB in the bands next to a zero of the sinc."""
    scene = Scene(wheel_radius=0.46, load=50e3)
    dx = 0.2e-3
    n = int(round(SMALL["length"] / dx))
    x = np.arange(n) * dx
    lam, lev = load_spectrum("wheel_cast_iron_block")
    v = fig2.SPEED
    keep = (lam >= v / SMALL["f_hi"] * 10**-0.1 * (1 - 1e-9)) & (
        lam <= v / SMALL["f_lo"] * 10**0.1 * (1 + 1e-9)
    )
    y = np.linspace(-9e-3, 9e-3, 5)
    rough = random_field.realisations(
        2, x, y, spectrum=(lam[keep], lev[keep]), alpha=fig2.ALPHA, seed=SMALL["seed"]
    )
    kappa = np.arange(1, n // 2) / (n * dx)
    f = v * kappa
    h2 = np.sinc(2 * scene.semi_length * kappa) ** 2
    for i in range(2):
        p = np.abs(np.fft.rfft(rough[i][:, 2]))[1 : n // 2] ** 2
        for j, c in enumerate(small.frequency):
            sel = (f >= c * 10**-0.05) & (f < c * 10**0.05)
            expect = 10 * np.log10(np.sum(h2[sel] * p[sel]) / np.sum(p[sel]))
            assert_allclose(
                small.effect["window"][i, j],
                expect,
                atol=0.05,
                err_msg=f"realisation {i}, band {c:.0f} Hz",
            )


def test_two_and_three_d_agree_at_long_wavelength(small):
    """Below 1 kHz (f_ND < 0.4) the mattress and the DPRS shall agree within 0.6 dB (both
    filters are within a few tenths of a dB of 1 there)."""
    lo = small.frequency < 1000
    assert_allclose(small.mean("mattress")[lo], small.mean("dprs")[lo], atol=0.6)


def test_store_and_load_round_trip(small, tmp_path):
    """Stored results shall read back bit for bit, each file with a sidecar carrying the
    parameters, the provenance and a checksum that validation.store verifies."""
    paths = fig2.store(small, tmp_path)
    assert {p.name for p in paths} == {"mattress.csv", "dprs.csv", "window.csv", "summary.csv"}
    back = fig2.load(tmp_path, models=("mattress", "dprs", "window"))
    assert_array_equal(back.frequency, small.frequency)
    for m in ("mattress", "dprs", "window"):
        assert_array_equal(back.effect[m], small.effect[m], err_msg=m)
    assert back.parameters["load_N"] == 50000.0
    assert "git_revision" in back.provenance
    assert store.check(directory=tmp_path) == []
    cols, div = fig2.load_summary(tmp_path)
    assert_array_equal(cols["mattress_minus_dprs_dB"], small.mean("mattress") - small.mean("dprs"))
    assert_equal(div, fig2.divergence(small))
    rows = [dict(alpha=0.5, lines=7.0, spacing_m=3e-3, **div)]
    fig2.store_sensitivity(rows, tmp_path)
    assert fig2.load_sensitivity(tmp_path)["max_dB"][0] == div["max_dB"]


def test_stored_files_are_sound():
    """Every stored Fig. 2 file shall match its sidecar's checksum and columns."""
    assert store.check(directory=fig2.REFERENCE_DIR) == []
    names = {p.stem for p in fig2.REFERENCE_DIR.glob("*.json")}
    assert names == {*fig2.MODELS, "summary", "sensitivity", "fem_bands"}


def test_stored_reference_shows_the_documented_divergence():
    """The stored Fig. 2 analogue shall hold every model and show what the note states:
    2-D and 3-D within 1.3 dB up to 1.6 kHz, the 2-D curve above the 3-D one by more than
    4 dB in the 6.3-10 kHz bands."""
    res = fig2.load()
    assert set(fig2.MODELS) <= set(res.effect)
    assert all(e.shape[0] == 6 for e in res.effect.values())
    d = res.mean("mattress") - res.mean("dprs")
    assert np.all(np.abs(d[res.frequency <= 1600]) <= 1.3)
    assert np.all(d[res.frequency >= 6000] > 4.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"lines": 6}, "lines must be odd"),
        ({"lines": 1}, "lines must be >= 3"),
        ({"samples": 224, "position_step": 15}, "position_step must divide samples"),
        ({"half_width": -9e-3}, "half_width must be > 0"),
        ({"speed": float("nan")}, "speed must be finite"),
        ({"alpha": 0.0}, "alpha must be > 0"),
        ({"bands_hz": (2500.0, -1.0)}, "bands_hz must be > 0"),
        ({"wavelengths_per_period": 0}, "wavelengths_per_period must be >= 1"),
        ({"fem_resolutions": (0.0,)}, "fem_resolutions must be > 0"),
    ],
)
def test_fem_bands_rejects_bad_arguments(kwargs, match):
    """Bad arguments to the FE band check raise, naming the parameter, before any solve."""
    with pytest.raises(ValueError, match=match):
        fig2.compute_fem_bands(**kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"lines": 3}, "lines must be >= 5"),
        ({"realisations": 0}, "realisations must be >= 1"),
        ({"f_lo": 6000.0, "f_hi": 5000.0}, "f_lo must be in"),
        ({"dx": 0.0}, "dx must be > 0"),
    ],
)
def test_compute_rejects_bad_arguments(kwargs, match):
    """Bad arguments to the Fig. 2 analogue raise, naming the parameter."""
    with pytest.raises(ValueError, match=match):
        fig2.compute(**{**SMALL, **kwargs})
