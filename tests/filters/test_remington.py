"""Tests of filters.remington: Remington's analytical contact filter (seed Eq. 14)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate, special

from filters import bands, remington, roughness
from filters.errors import ResolutionError
from filters.scene import Scene

SCENE = Scene(wheel_radius=0.46, load=50e3)


def _eq14_direct(ka, alpha, n=2**18):
    """|H| from Eq. (14) as printed, composite Simpson in psi with n intervals."""
    psi = np.linspace(0.0, math.atan(alpha), n + 1)
    integral = integrate.simpson(special.j1(ka / np.cos(psi)) ** 2, x=psi)
    return math.sqrt(4.0 / alpha / ka**2 * integral)


def _disc_average(ka, alpha, n=2**18):
    """|H| as the disc-average transfer 2 J1(kappa a)/(kappa a) squared, averaged over lateral
    wavenumbers 0 <= k_y <= alpha k (composite Simpson in k_y, a = 1)."""
    ky = np.linspace(0.0, alpha * ka, n + 1)
    kappa = np.hypot(ka, ky)
    integral = integrate.simpson((2.0 * special.j1(kappa) / kappa) ** 2, x=ky)
    return math.sqrt(integral / (alpha * ka))


CASES = [
    (0.5, 0.1),
    (math.pi, 0.1),
    (5.0, 1.0),
    (50.0, 10.0),
    (300.0, 10.0),
    (1000.0, 0.1),
    (20.0, 100.0),
    (2.0, 1e-3),
]


@pytest.mark.parametrize(("ka", "alpha"), CASES)
def test_transfer_against_direct_quadrature(ka, alpha):
    """|H| shall match a fine composite Simpson rule of Eq. (14) in psi (error < 4e-9 for
    2^18 intervals at the most oscillatory case) and of the lateral-wavenumber average
    of the disc transfer, which derives Eq. (14), to 1e-11."""
    h = float(remington.transfer_ka(ka, alpha=alpha))
    assert_allclose(h, _eq14_direct(ka, alpha), rtol=1e-8, atol=0, err_msg="Eq. 14 in psi")
    assert_allclose(h, _disc_average(ka, alpha), rtol=1e-11, atol=0, err_msg="k_y average")


def test_long_wavelength_limit():
    """As ka -> 0, |H| shall tend to 1, with 1 - |H|^2 = (ka)^2 (1 + alpha^2 / 3) / 4 to
    leading order (from J1(z) ~ z/2 - z^3/16; next term relative (ka sec psi)^2 ~ 1e-4)."""
    for alpha in (1e-3, 0.1, 1.0, 30.0):
        ka = 1e-2 / math.sqrt(1.0 + alpha**2)
        h = float(remington.transfer_ka(ka, alpha=alpha))
        assert_allclose(
            1.0 - h**2,
            ka**2 * (1.0 + alpha**2 / 3.0) / 4.0,
            rtol=1e-3,
            atol=0,
            err_msg=f"alpha={alpha}",
        )
        assert_allclose(remington.transfer_ka(1e-8, alpha=alpha), 1.0, rtol=1e-14, atol=0)
    assert float(remington.transfer_ka(0.0)) == 1.0


def test_perfect_correlation_limit():
    """As alpha -> 0, |H| shall tend to 2 |J1(ka)| / (ka), the disc average of line roughness
    (relative deviation of order (alpha ka)^2, below 1e-9 here away from the zeros of J1)."""
    ka = np.linspace(0.1, 30.0, 300)
    ka = ka[np.abs(special.j1(ka)) > 1e-2]
    assert_allclose(
        remington.transfer_ka(ka, alpha=1e-6), 2 * np.abs(special.j1(ka)) / ka, rtol=1e-9, atol=0
    )


def test_transfer_uses_semi_length():
    """transfer(scene, lambda) shall be |H| at ka = 2 pi a / lambda, a the Hertz semi-length."""
    lam = np.geomspace(1e-3, 1.0, 7)
    ka = 2 * np.pi * SCENE.semi_length / lam
    assert_allclose(
        remington.transfer(SCENE, lam, alpha=0.3),
        remington.transfer_ka(ka, alpha=0.3),
        rtol=1e-15,
        atol=0,
    )
    assert remington.transfer(SCENE, lam).shape == lam.shape
    h = remington.transfer(SCENE, 2 * SCENE.semi_length)  # f_ND = 1, ka = pi
    assert_allclose(h, _eq14_direct(math.pi, remington.DEFAULT_ALPHA), rtol=1e-10, atol=0)


def test_transfer_bad_input():
    """alpha <= 0, wavelength <= 0, NaN and a non-Scene shall raise before any work."""
    with pytest.raises(ValueError, match="alpha must be > 0"):
        remington.transfer(SCENE, 0.01, alpha=0.0)
    with pytest.raises(ValueError, match="alpha must be > 0"):
        remington.transfer(SCENE, 0.01, alpha=-1.0)
    with pytest.raises(ValueError, match="alpha must be finite"):
        remington.transfer(SCENE, 0.01, alpha=np.nan)
    with pytest.raises(ValueError, match="wavelength must be > 0"):
        remington.transfer(SCENE, [0.01, 0.0])
    with pytest.raises(ValueError, match="wavelength must be finite"):
        remington.transfer(SCENE, [0.01, np.nan])
    with pytest.raises(TypeError, match="scene must be a filters.Scene"):
        remington.transfer(0.46, 0.01)
    with pytest.raises(ValueError, match="ka must be >= 0"):
        remington.transfer_ka(-1.0)


# --- filtering profiles --------------------------------------------------------------------


def _grid(n_per_a=10, n=8192):
    dx = SCENE.semi_length / n_per_a
    return np.arange(n) * dx, dx


def test_apply_periodic_cosine_is_scaled_exactly():
    """A periodic cosine holding whole periods shall come out scaled by |H(k)| (independent
    quadrature), in phase."""
    x, dx = _grid()
    length = x.size * dx
    for cycles, alpha in ((20, 0.1), (300, 1.0)):
        lam = length / cycles
        r = 1e-5 * np.cos(2 * np.pi * x / lam)
        q = remington.apply(SCENE, x, r, alpha=alpha, extension="periodic")
        h = _eq14_direct(2 * np.pi * SCENE.semi_length / lam, alpha)
        assert_allclose(q, h * r, rtol=0, atol=1e-12 * 1e-5, err_msg=f"cycles={cycles}")


@pytest.mark.parametrize(("extension", "tol"), [("edge", 1e-3), ("zero", 2e-3)])
def test_apply_padded_cosine_away_from_ends(extension, tol):
    """With padding, a cosine shall be scaled by |H| at positions more than 10 contact
    lengths from the ends (end effects of the padding decay within that distance:
    measured 1.7e-4 (edge) and 4.7e-4 (zero) of the amplitude at wavelength 3a)."""
    x, dx = _grid(n=16384)
    lam = 3 * SCENE.semi_length
    r = 1e-5 * np.cos(2 * np.pi * x / lam)
    q = remington.apply(SCENE, x, r, extension=extension)
    h = _eq14_direct(2 * np.pi / 3, remington.DEFAULT_ALPHA)
    inner = (x > x[0] + 10 * SCENE.semi_length) & (x < x[-1] - 10 * SCENE.semi_length)
    assert_allclose(q[inner], h * r[inner], rtol=0, atol=tol * 1e-5)


@pytest.mark.parametrize("extension", ["edge", "zero"])
def test_apply_padding_prevents_wrap_around(extension):
    """A bump near one end shall leave the far end untouched with padding, whereas the
    periodic transform wraps it around."""
    x, dx = _grid(n=4096)
    a = SCENE.semi_length
    r = 1e-5 * np.exp(-(((x - 2 * a) / a) ** 2))
    far = x > x[-1] - 4 * a
    padded = remington.apply(SCENE, x, r, extension=extension)
    wrapped = remington.apply(SCENE, x, r, extension="periodic")
    assert np.abs(wrapped[far]).max() > 1e-3 * 1e-5
    assert np.abs(padded[far]).max() < 0.2 * np.abs(wrapped[far]).max()


def test_edge_extension_continues_a_dipped_joint_flat():
    """Filtering a dipped joint cut 0.2 m beyond its dip shall match filtering a 10 m long
    flat continuation (edge extension; deviation < 1e-4 of the depth a contact length from
    the ends), and shall be closer to it than zero padding."""
    a = SCENE.semi_length
    dx = a / 12
    x_long = np.arange(-5.0, 5.0, dx)
    q_long = remington.apply(SCENE, x_long, roughness.dipped_joint(x_long))
    x = x_long[np.abs(x_long) < 0.7]
    ref = q_long[np.abs(x_long) < 0.7]
    inner = (x > x[0] + a) & (x < x[-1] - a)
    r = roughness.dipped_joint(x)
    err_edge = np.abs(remington.apply(SCENE, x, r)[inner] - ref[inner]).max()
    err_zero = np.abs(remington.apply(SCENE, x, r, extension="zero")[inner] - ref[inner]).max()
    assert err_edge < 1e-4 * 3e-3
    assert err_edge < 0.1 * err_zero


def test_apply_band_levels_follow_transfer():
    """On a periodic random profile, the filter effect in each f_ND band shall equal
    10 log10 of the energy-weighted band mean of |H|^2 over the band's Fourier bins."""
    x, dx = _grid(n=8000)
    r = roughness.random_from_spectrum(x, spectrum="wheel_cast_iron_block", seed=3)
    q = remington.apply(SCENE, x, r, extension="periodic")
    a = SCENE.semi_length
    c, effect = bands.filter_effect(
        x, r, q, axis="f_nd", semi_length=a, method="periodic", dynamic_range=None
    )
    n = x.size
    k = np.arange(1, n // 2 + 1)
    p = np.abs(np.fft.rfft(r)[1:]) ** 2
    fnd = 2 * a * k / (n * dx)
    # independent |H|^2 per bin: disc transfer averaged over k_y, Simpson with 512 intervals
    # (the k_y integrand is smooth for alpha = 0.1), vectorised over the bins
    ka = 2 * np.pi * a * k / (n * dx)
    ky = ka[:, None] * np.linspace(0.0, 0.1, 513)[None, :]
    kappa = np.hypot(ka[:, None], ky)
    h2 = integrate.simpson((2 * special.j1(kappa) / kappa) ** 2, x=ky, axis=1) / (0.1 * ka)
    lo, hi = bands.band_edges(c)
    inb = [(fnd >= u) & (fnd < w) for u, w in zip(lo, hi, strict=True)]
    energetic = np.array([p[m].sum() > 1e-12 * p.sum() for m in inb])  # target defined there
    assert energetic.sum() >= 15
    expected = np.array([10 * np.log10(np.sum((h2 * p)[m]) / np.sum(p[m])) for m in inb])
    assert_allclose(effect[energetic], expected[energetic], rtol=0, atol=1e-6)


def test_equivalent_roughness_and_blocked_force():
    """q shall be the filtered profile at the positions (at least a from the ends), follow a
    constant offset exactly, and F = P0 + K q."""
    x, dx = _grid(n=4096)
    a = SCENE.semi_length
    lam = x.size * dx / 40
    r = 1e-5 * np.cos(2 * np.pi * x / lam) + 2e-6
    q_all = remington.equivalent_roughness(SCENE, x, r, extension="periodic")
    keep = (x >= x[0] + a - 1e-12) & (x <= x[-1] - a + 1e-12)
    assert q_all.size == keep.sum()
    h = _eq14_direct(2 * np.pi * a / lam, remington.DEFAULT_ALPHA)
    assert_allclose(q_all, 1e-5 * h * np.cos(2 * np.pi * x[keep] / lam) + 2e-6, rtol=0, atol=1e-15)
    pos = np.array([x[100], 0.5 * (x[200] + x[201]), x[1000] + 0.3 * dx])
    q = remington.equivalent_roughness(SCENE, x, r, positions=pos, extension="periodic")
    # off-grid values from the cubic spline: error ~ (k dx)^4 / 384 of the amplitude
    assert_allclose(q, 1e-5 * h * np.cos(2 * np.pi * pos / lam) + 2e-6, rtol=0, atol=1e-5 * 1e-6)
    f = remington.blocked_force(SCENE, x, r, positions=pos, extension="periodic")
    assert_allclose(f, SCENE.load + SCENE.stiffness * q, rtol=1e-14, atol=0)


def test_lateral_lines_use_the_line_nearest_centre():
    """Given several lateral lines, the line nearest y = 0 shall be used."""
    x, dx = _grid(n=2048)
    r2 = np.column_stack([np.cos(x * 300) * (j + 1) * 1e-6 for j in range(3)])
    q2 = remington.equivalent_roughness(SCENE, x, r2, lateral=[-0.02, 0.001, 0.02])
    q1 = remington.equivalent_roughness(SCENE, x, r2[:, 1])
    assert_allclose(q2, q1, rtol=0, atol=0)


def test_profile_bad_input():
    """NaN, non-uniform grids, length mismatches, coarse sampling, positions too near the
    ends and a short profile shall raise before any work."""
    x, dx = _grid(n=512)
    r = np.zeros(x.size)
    bad = r.copy()
    bad[5] = np.nan
    with pytest.raises(ValueError, match="r must be finite"):
        remington.equivalent_roughness(SCENE, x, bad)
    with pytest.raises(ValueError, match="uniformly spaced"):
        remington.apply(SCENE, x**1.5, r)
    with pytest.raises(ValueError, match="same length"):
        remington.blocked_force(SCENE, x, r[:-1])
    with pytest.raises(ResolutionError, match="at least 20"):
        remington.apply(SCENE, x[::4], r[::4])
    with pytest.raises(ValueError, match="outside the allowed range"):
        remington.equivalent_roughness(SCENE, x, r, positions=[x[2]])
    with pytest.raises(ValueError, match="profile too short"):
        remington.equivalent_roughness(SCENE, x[:15], r[:15])
    with pytest.raises(ValueError, match="alpha must be > 0"):
        remington.equivalent_roughness(SCENE, x, r, alpha=0.0)
    with pytest.raises(ValueError, match="pass lateral"):
        remington.equivalent_roughness(SCENE, x, np.zeros((x.size, 2)))
    with pytest.raises(ValueError, match="len\\(lateral\\)"):
        remington.equivalent_roughness(SCENE, x, np.zeros((x.size, 2)), lateral=[0.0])
    with pytest.raises(TypeError, match="extension must be a str"):
        remington.apply(SCENE, x, r, extension=1)
    with pytest.raises(ValueError, match="extension must be one of"):
        remington.apply(SCENE, x, r, extension="reflect")
    with pytest.raises(TypeError, match="scene must be"):
        remington.blocked_force(None, x, r)


def test_chunked_quadrature_matches_unchunked(monkeypatch):
    """Evaluating many wavenumbers in memory-bounded chunks shall give the same |H| as one
    wavenumber at a time."""
    ka = np.concatenate((np.geomspace(1e-3, 400.0, 300), [0.0, 2.5]))
    one_by_one = np.array([float(remington.transfer_ka(z, alpha=2.0)) for z in ka])
    monkeypatch.setattr(remington, "_MAX_NODES", 2000)
    assert_allclose(remington.transfer_ka(ka, alpha=2.0), one_by_one, rtol=1e-14, atol=0)


def test_bands_of_smoothed_transfer_against_seed_fig3_shape():
    """Remington's filter shall attenuate more than the rectangular window at high f_ND
    (seed section 3.2, Fig. 3): smoothed into bands above f_ND = 3 it lies below
    sin(pi f_ND)/(pi f_ND)."""
    f = np.linspace(0.01, 12.0, 24001)
    c, h_rem = bands.smooth_filter(f, remington.transfer_ka(np.pi * f, alpha=0.1))
    _, h_win = bands.smooth_filter(f, np.sinc(f), centres=c)
    high = c >= 3.0
    assert high.sum() >= 5
    assert np.all(h_rem[high] < h_win[high])
