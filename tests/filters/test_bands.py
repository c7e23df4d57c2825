"""Tests of filters.bands: base-10 one-third-octave bands, band levels, filter effects."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import bands

REF = 1e-6  # dB re 1 um


def _grid(n=4000, dx=5e-4):
    return np.arange(n) * dx


# --- centres and edges --------------------------------------------------------------------


def test_centres_are_base10():
    """Band centres shall be 10^(n/10) exactly (IEC 61260-1 base 10), ascending."""
    c = bands.band_centres(1.0, 1000.0)
    assert_allclose(c, 10.0 ** (np.arange(0, 31) / 10.0), rtol=1e-15, atol=0, err_msg="centres")
    assert_allclose(c[1:] / c[:-1], 10.0**0.1, rtol=1e-14, atol=0, err_msg="band ratio")


def test_centres_accept_nominal_ends():
    """Nominal values (e.g. 20 for 19.95, 50 for 50.12) shall count as range ends."""
    c = bands.band_centres(20.0, 50.0)
    assert_allclose(c, 10.0 ** (np.arange(13, 18) / 10.0), rtol=1e-15, atol=0)


def test_edges_tile_the_axis():
    """Edges shall be centre x 10^(+-1/20), adjacent bands sharing an edge."""
    c = bands.band_centres(0.01, 10.0)
    lo, hi = bands.band_edges(c)
    assert_allclose(lo * hi, c**2, rtol=1e-14, atol=0, err_msg="geometric mean")
    assert_allclose(hi / lo, 10.0**0.1, rtol=1e-14, atol=0, err_msg="width")
    assert_allclose(hi[:-1], lo[1:], rtol=1e-14, atol=0, err_msg="contiguous")
    # IEC 61260-1 1 kHz band: 891.25 .. 1122.02 Hz
    lo, hi = bands.band_edges([1000.0])
    assert_allclose([lo[0], hi[0]], [891.2509, 1122.0185], rtol=1e-7, atol=0)


def test_nominal_values_match_iec_table():
    """Nominal labels shall be the IEC 61260-1 preferred values of each decade."""
    c = bands.band_centres(1.0, 10.0)
    nominal = [1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10]
    assert_allclose(bands.nominal_centres(c), nominal, rtol=1e-12, atol=0)
    assert_allclose(bands.nominal_centres(c * 1e-3), np.array(nominal) * 1e-3, rtol=1e-12, atol=0)


def test_centres_bad_input():
    """Bad centres shall raise ValueError naming the problem."""
    with pytest.raises(ValueError, match="lo must be > 0"):
        bands.band_centres(0.0, 1.0)
    with pytest.raises(ValueError, match="hi must be >= lo"):
        bands.band_centres(2.0, 1.0)
    with pytest.raises(ValueError, match="centres must be > 0"):
        bands.band_edges([-1.0])
    with pytest.raises(ValueError, match="one-third-octave apart"):
        bands.band_edges([1.0, 1.1])
    with pytest.raises(ValueError, match="finite"):
        bands.band_edges([np.nan])
    with pytest.raises(ValueError, match="not an exact base-10 centre"):
        bands.nominal_centres([1.1])


# --- band levels -----------------------------------------------------------------------------


def test_cosine_lands_in_its_band():
    """A cosine holding a whole number of periods shall put all its mean square A^2/2 in its
    band: level 20 log10(A / sqrt(2) / 1 um), nothing in the others."""
    x = _grid()
    length = x.size * (x[1] - x[0])
    lam = length / 50  # 40 mm: 50 whole periods
    amp = 7e-6
    r = amp * np.cos(2 * np.pi * x / lam + 0.3)
    c, level = bands.band_levels(x, r)
    i = int(np.argmin(np.abs(np.log10(c / lam))))
    assert_allclose(level[i], 20 * math.log10(amp / math.sqrt(2) / REF), rtol=0, atol=1e-9)
    others = np.delete(level, i)
    assert np.all(others < level[i] - 250), "energy leaked into other bands"


def test_band_mean_squares_add_up_to_variance():
    """Band mean squares of contiguous bands covering every bin shall add up to the
    profile's variance (Parseval, mean removed, no window)."""
    rng = np.random.default_rng(5)
    for n in (3000, 3001):
        x = _grid(n, 1e-3)
        r = 3e-6 + rng.normal(scale=2e-6, size=n)
        length = n * 1e-3
        # every band that holds a bin wavelength L / k, k = 1 .. n // 2
        lam = length / np.arange(1, n // 2 + 1)
        centres = 10.0 ** (np.unique(np.floor(10 * np.log10(lam) + 0.5)) / 10)
        _, ms = bands.band_mean_squares(x, r, centres=centres)
        assert_allclose(ms.sum(), np.var(r), rtol=1e-12, atol=0, err_msg=f"n={n}")


def test_default_bands_conserve_energy_of_covered_content():
    """With the default (fully resolved) bands, the band mean squares of a sum of cosines
    at bin wavelengths inside them shall add up to sum(A_i^2 / 2)."""
    n, dx = 8000, 2.5e-4
    x = _grid(n, dx)
    length = n * dx
    c_default, _ = bands.band_levels(x, np.cos(2 * np.pi * x / (length / 7)))
    lo, hi = bands.band_edges(c_default)
    rng = np.random.default_rng(11)
    kmin, kmax = math.ceil(length / hi.max()), math.floor(length / lo.min())
    ks = rng.choice(np.arange(kmin, kmax), size=25, replace=False)
    amps = rng.uniform(1e-6, 1e-5, size=ks.size)
    r = sum(
        a * np.cos(2 * np.pi * k * x / length + p)
        for a, k, p in zip(amps, ks, rng.uniform(0, 6.28, ks.size), strict=True)
    )
    c, ms = bands.band_mean_squares(x, r)
    assert_allclose(c, c_default, rtol=0, atol=0)
    assert_allclose(ms.sum(), np.sum(amps**2) / 2, rtol=1e-11, atol=0)


def test_default_bands_are_resolved():
    """Default bands shall lie wholly between the Nyquist wavelength 2 dx and the length."""
    n, dx = 5000, 1e-4
    c, _ = bands.band_levels(_grid(n, dx), np.sin(np.arange(n)))
    lo, hi = bands.band_edges(c)
    assert lo.min() >= 2 * dx and hi.max() <= n * dx
    lam = n * dx / np.arange(1, n // 2 + 1)
    held = [np.any((lam >= a) & (lam < b)) for a, b in zip(lo, hi, strict=True)]
    assert all(held), "a default band holds no Fourier bin"
    # every band between the limits that holds a bin is there
    n_bins = np.unique(np.floor(10 * np.log10(lam) + 0.5))
    inside = n_bins[
        (10 ** ((n_bins - 0.5) / 10) >= 2 * dx) & (10 ** ((n_bins + 0.5) / 10) <= n * dx)
    ]
    assert_allclose(c, 10 ** (inside / 10), rtol=1e-12, atol=0)


@pytest.mark.parametrize(
    ("axis", "kw", "value"),
    [
        ("frequency", {"speed": 100 / 3.6}, lambda lam: (100 / 3.6) / lam),
        ("f_nd", {"semi_length": 5e-3}, lambda lam: 2 * 5e-3 / lam),
    ],
)
def test_axes(axis, kw, value):
    """Banding in frequency f = V / lambda or f_ND = 2a / lambda shall put a cosine in the
    band holding its f or f_ND, at the same level."""
    x = _grid()
    length = x.size * (x[1] - x[0])
    lam = length / 60
    amp = 3e-6
    c, level = bands.band_levels(x, amp * np.cos(2 * np.pi * x / lam), axis=axis, **kw)
    assert np.all(np.diff(c) > 0)
    i = int(np.argmax(level))
    lo, hi = bands.band_edges(c[i : i + 1])
    assert lo[0] <= value(lam) < hi[0]
    assert_allclose(level[i], 20 * math.log10(amp / math.sqrt(2) / REF), rtol=0, atol=1e-9)


def test_band_levels_bad_input():
    """Bad profiles and axis options shall raise ValueError/TypeError before any work."""
    x = _grid(100)
    r = np.zeros(100)
    r_nan = r.copy()
    r_nan[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        bands.band_levels(x, r_nan)
    with pytest.raises(ValueError, match="same length"):
        bands.band_levels(x, r[:-1])
    with pytest.raises(ValueError, match="uniformly spaced"):
        bands.band_levels(x**2, r)
    with pytest.raises(ValueError, match="strictly increasing"):
        bands.band_levels(x[::-1], r)
    with pytest.raises(ValueError, match="axis must be one of"):
        bands.band_levels(x, r, axis="time")
    with pytest.raises(TypeError, match="axis must be a str"):
        bands.band_levels(x, r, axis=1)
    with pytest.raises(ValueError, match="needs speed"):
        bands.band_levels(x, r, axis="frequency")
    with pytest.raises(ValueError, match="speed must be > 0"):
        bands.band_levels(x, r, axis="frequency", speed=-1.0)
    with pytest.raises(ValueError, match="speed is only used"):
        bands.band_levels(x, r, speed=30.0)
    with pytest.raises(ValueError, match="needs semi_length"):
        bands.band_levels(x, r, axis="f_nd")
    with pytest.raises(ValueError, match="semi_length is only used"):
        bands.band_levels(x, r, semi_length=5e-3)
    with pytest.raises(ValueError, match="holds no Fourier bin"):
        bands.band_levels(x, r, centres=[1.0])  # profile is 50 mm long
    with pytest.raises(ValueError, match="at least 4 samples"):
        bands.band_levels(x[:3], r[:3])


# --- filter effect -------------------------------------------------------------------------


def test_filter_effect_of_a_gain():
    """Scaling a profile by g shall give a filter effect of 20 log10 g in every band."""
    rng = np.random.default_rng(2)
    x = _grid(2000, 1e-3)
    r = rng.normal(scale=1e-5, size=x.size)
    c, d = bands.filter_effect(x, r, 0.25 * r)
    assert c.size > 5
    assert_allclose(d, 20 * math.log10(0.25), rtol=0, atol=1e-9)


@pytest.mark.parametrize("step", [1, 2, 5])
def test_filter_effect_on_a_sub_grid(step):
    """q at a uniform sub-grid of positions shall be compared with r over the same span:
    a band-limited r sampled at the positions gives 0 dB."""
    dx = 1e-3
    x = _grid(3000, dx)
    i0, nq = 100, 400
    span = nq * step * dx
    r = sum(
        a * np.cos(2 * np.pi * k * (x - x[i0]) / span)
        for a, k in ((2e-6, 3), (1e-6, 11), (5e-7, 40))
    )
    pos = x[i0 : i0 + step * nq : step]
    c, d = bands.filter_effect(x, r, r[i0 : i0 + step * nq : step], positions=pos)
    lam = span / np.array([3, 11, 40])
    held = [int(np.argmin(np.abs(np.log10(c / w)))) for w in lam]
    assert_allclose(d[held], 0.0, rtol=0, atol=1e-9)


def test_filter_effect_bad_input():
    """Mismatched q, positions off the grid or non-uniform shall raise ValueError."""
    x = _grid(200, 1e-3)
    r = np.cos(x * 100)
    with pytest.raises(ValueError, match="length of x"):
        bands.filter_effect(x, r, r[:-1])
    with pytest.raises(ValueError, match="same length"):
        bands.filter_effect(x, r, r[:10], positions=x[:11])
    with pytest.raises(ValueError, match="must be samples of x"):
        bands.filter_effect(x, r, r[:10], positions=x[:10] + 3e-4)
    with pytest.raises(ValueError, match="uniform ascending sub-grid"):
        bands.filter_effect(x, r, r[[0, 1, 3, 4]], positions=x[[0, 1, 3, 4]])
    with pytest.raises(ValueError, match="does not extend"):
        bands.filter_effect(x, r, r[130::20], positions=x[130::20])
    q = r.copy()
    q[0] = np.inf
    with pytest.raises(ValueError, match="q must be finite"):
        bands.filter_effect(x, r, q)


# --- smoothing a filter curve -----------------------------------------------------------------


def test_smooth_constant_and_linear_curves():
    """Smoothing shall average |H|^2 over each band: constant |H| gives 20 log10 |H|, and
    |H| = f gives 10 log10((hi^3 - lo^3) / (3 (hi - lo))) (trapezoid error < 1e-6 dB)."""
    f = np.linspace(0.05, 12.0, 200001)
    c, level = bands.smooth_filter(f, np.full(f.size, 0.1))
    assert_allclose(level, -20.0, rtol=0, atol=1e-12)
    c, level = bands.smooth_filter(f, f)
    lo, hi = bands.band_edges(c)
    exact = 10 * np.log10((hi**3 - lo**3) / (3 * (hi - lo)))
    assert_allclose(level, exact, rtol=0, atol=1e-6)


def test_smooth_sinc_against_direct_quadrature():
    """The smoothed window transfer sin(pi f)/(pi f) shall match adaptive quadrature of the
    band mean of |H|^2 to 1e-4 dB."""
    from scipy import integrate

    f = np.linspace(0.01, 6.0, 60001)
    c, level = bands.smooth_filter(f, np.sinc(f), centres=[0.5, 1.0, 2.0, 3.981])
    lo, hi = bands.band_edges(c)
    ref = [
        10 * math.log10(integrate.quad(lambda t: np.sinc(t) ** 2, a, b, limit=200)[0] / (b - a))
        for a, b in zip(lo, hi, strict=True)
    ]
    assert_allclose(level, ref, rtol=0, atol=1e-4)


def test_smooth_bad_input():
    """Bad filter curves shall raise ValueError naming the parameter."""
    f = np.linspace(0.1, 10, 100)
    with pytest.raises(ValueError, match="same length"):
        bands.smooth_filter(f, f[:-1])
    with pytest.raises(ValueError, match="strictly increasing"):
        bands.smooth_filter(f[::-1], f)
    with pytest.raises(ValueError, match="f must be > 0"):
        bands.smooth_filter(f - 1, f)
    with pytest.raises(ValueError, match="H must be finite"):
        bands.smooth_filter(f, np.full(100, np.nan))
    with pytest.raises(ValueError, match="not inside the sampled range"):
        bands.smooth_filter(f, f, centres=[20.0])
    with pytest.raises(ValueError, match="fewer than 2 samples"):
        bands.smooth_filter(np.array([0.1, 10.0]), np.ones(2), centres=[1.0])


def test_cosine_filter_effect():
    """H = (q_peak - q_trough) / (2 A) and 20 log10 |H| (README, Definitions)."""
    h, level = bands.cosine_filter_effect(np.array([2e-6, 1e-5]), -2e-6, 1e-5)
    assert_allclose(h, [0.2, 0.6], rtol=1e-14, atol=0)
    assert_allclose(level, 20 * np.log10([0.2, 0.6]), rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="amplitude"):
        bands.cosine_filter_effect(1e-6, -1e-6, 0.0)
    with pytest.raises(ValueError, match="q_peak must be finite"):
        bands.cosine_filter_effect(np.nan, -1e-6, 1e-6)
