"""Tests of filters.table: contact-filter tables per CNOSSOS-EU / EN ISO 3095 wavelength band."""

import csv
import math
import sys
import types

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from filters import ResolutionError, models, table

#: Nominal labels [mm] of the CNOSSOS-EU / EN ISO 3095 list, 2000 mm first (the data file's).
LABELS = (
    "2000 1600 1250 1000 800 630 500 400 315 250 200 160 125 100 80 63 50 40 31.5 25 20 16 "
    "12.5 10 8 6.3 5 4 3.15 2.5 2 1.6 1.25 1 0.8"
).split()


def _edges(label: str) -> tuple[float, float]:
    """Lower and upper wavelength edges [m] of a band: 10^(n/10) mm x 10^(-+1/20)."""
    n = round(10.0 * math.log10(float(label)))
    c = 10.0 ** (n / 10.0) * 1e-3
    return c * 10.0**-0.05, c * 10.0**0.05


def _window_exact(a: float, label: str) -> float:
    """Band average of |sinc(2 a kappa)|^2 over the band's wavenumbers [dB], by quadrature.

    The realisations carry a constant spectral density in wavenumber within each band, so
    the expected filter effect of a linear filter is the band average of |H|^2 uniform in
    kappa = 1 / lambda (README, Definitions: "Filter effect").
    """
    lo, hi = _edges(label)
    k0, k1 = 1.0 / hi, 1.0 / lo
    notches = [n / (2.0 * a) for n in range(1, 400) if k0 < n / (2.0 * a) < k1]
    val, err = integrate.quad(
        lambda k: np.sinc(2.0 * a * k) ** 2, k0, k1, points=notches or None, limit=500
    )
    assert err < 1e-6 * val
    return 10.0 * math.log10(val / (k1 - k0))


@pytest.fixture(scope="module")
def window_table():
    """The default-grid window table for two diameters and two loads."""
    return table.contact_filter_table(
        wheel_diameters=[0.6, 0.92], loads=[25e3, 100e3], model="window"
    )


# --- known answer -------------------------------------------------------------------------


def test_window_matches_band_averaged_sinc(window_table):
    """The window table shall match the band average of sinc^2(2a/lambda) within 0.5 dB in
    every band of the list, for every (diameter, load) pair (issue 14, "done when").

    0.5 dB is the issue's requirement. What remains is deterministic (the realisations
    have fixed band amplitudes and the periodic analysis no leakage): the window sees the
    sampled roughness interpolated linearly, which at 8 samples per wavelength costs up to
    0.36 dB in the 0.8 mm band (module notes of filters.table).
    """
    t = window_table
    assert t.labels == tuple(LABELS)
    assert t.effect.shape == (4, 35)
    for j, scene in enumerate(t.plan.scenes):
        a = scene.semi_length
        exact = np.array([_window_exact(a, lab) for lab in LABELS])
        assert np.all(np.isfinite(t.effect[j])), f"pair {j}: every band has content"
        assert_allclose(
            t.effect[j], exact, rtol=0, atol=0.5, err_msg=f"window, pair {j}, a = {a:.4g} m"
        )
        # the check reaches into deep attenuation (beyond 25 dB, issue 14 item 1)
        assert exact.min() < -30.0


def test_window_spread_is_zero(window_table):
    """A linear line model shall give the same effect in every realisation (the
    realisations differ only in phase): spread 0 to rounding, min = max = mean."""
    t = window_table
    assert t.realisations == table.DEFAULT_REALISATIONS
    assert_allclose(t.spread, 0.0, rtol=0, atol=1e-6, err_msg="spread")
    assert_allclose(t.minimum, t.effect, rtol=0, atol=1e-6, err_msg="minimum")
    assert_allclose(t.maximum, t.effect, rtol=0, atol=1e-6, err_msg="maximum")


def test_columns_are_diameter_major(window_table):
    """Pairs shall be every diameter with every load, diameter-major, and column() finds them."""
    t = window_table
    assert t.wheel_diameters.tolist() == [0.6, 0.6, 0.92, 0.92]
    assert t.loads.tolist() == [25e3, 100e3, 25e3, 100e3]
    assert t.column(0.92, 25e3) == 2
    for s, d, p in zip(t.plan.scenes, t.wheel_diameters, t.loads, strict=True):
        assert s.wheel_radius == d / 2 and s.load == pytest.approx(p, rel=1e-12)
        assert s.rail_radius == table.DEFAULT_RAIL_RADIUS
    with pytest.raises(ValueError, match="no column"):
        t.column(0.8, 25e3)


# --- grid rules ---------------------------------------------------------------------------


def test_plan_grid_rules():
    """The automatic grid shall take dx = min(2 a_min / 20, 0.708 mm / 8) and a period in
    which every band of the list holds at least one Fourier bin."""
    p = table.plan_table(wheel_diameters=[0.3, 1.2], loads=[2e3, 200e3], model="mattress")
    a_min = min(s.semi_length for s in p.scenes)
    lo_08, _ = _edges("0.8")
    assert p.dx == pytest.approx(min(2 * a_min / 20, lo_08 / 8), rel=1e-12)
    lo, hi = _edges("2000")
    assert p.length >= 1.0 / (1.0 / lo - 1.0 / hi)
    n = p.samples
    for lab in LABELS:
        lo, hi = _edges(lab)
        bins = [m for m in range(1, n // 2) if lo <= p.length / m < hi]
        assert bins, f"band {lab} mm holds no bin of L = {p.length} m"
    assert p.lateral.tolist() == [0.0]
    assert p.estimated_seconds == pytest.approx(
        models.info("mattress").cost * n * p.realisations * 4, rel=1e-12
    )
    assert any("dx =" in line for line in p.describe())


def test_plan_several_lines_default_lateral():
    """A model taking several lines shall get 9 lines over +-2 b_max, one at y = 0."""
    p = table.plan_table(wheel_diameters=[0.6, 0.92], loads=[50e3], model="dprs")
    b_max = max(s.semi_width for s in p.scenes)
    assert_allclose(p.lateral, np.linspace(-2 * b_max, 2 * b_max, 9), rtol=1e-12, atol=0)
    a_max = max(s.semi_length for s in p.scenes)
    assert p.margin == pytest.approx(25 * a_max, rel=1e-12)


# --- empty bands ---------------------------------------------------------------------------


def test_nan_where_the_record_holds_no_bin():
    """A band shall be NaN exactly when the period holds no Fourier bin in it."""
    length, dx = 1.0, 1e-4
    t = table.contact_filter_table(
        wheel_diameters=0.92, loads=50e3, model="window", realisations=1, length=length, dx=dx
    )
    n = round(length / dx)
    for k, lab in enumerate(LABELS):
        lo, hi = _edges(lab)
        has_bin = any(lo <= length / m < hi for m in range(1, n // 2))
        assert np.isfinite(t.effect[0, k]) == has_bin, f"band {lab} mm"
    assert np.isfinite(t.effect[0, LABELS.index("1000")]), "L / 1 = 1 m lies in the 1000 band"
    assert np.isnan(t.effect[0, LABELS.index("2000")]), "no bin longer than the record"


def test_nan_below_four_samples_per_wavelength():
    """With a given dx, bands whose lower wavelength edge holds fewer than 4 samples shall
    be NaN (0.8 and 1 mm at dx = 0.25 mm: edges 0.708 and 0.891 mm < 1 mm)."""
    t = table.contact_filter_table(
        wheel_diameters=0.92, loads=50e3, model="window", realisations=1, length=0.5, dx=0.25e-3
    )
    e = dict(zip(t.labels, t.effect[0], strict=True))
    assert np.isnan(e["0.8"]) and np.isnan(e["1"])
    assert np.isfinite(e["1.25"]) and np.isfinite(e["10"])


def test_nan_where_the_spectrum_has_no_energy():
    """Bands outside a given spectrum shall be NaN; the given bands keep the known answer
    within 0.5 dB (the issue's tolerance: a 1 m record holds 23 bins in the 10 mm band,
    whose sum differs from the band integral by about 0.13 dB)."""
    lam = 10.0 ** (np.array([10, 17]) / 10.0) * 1e-3  # the 10 mm and 50 mm bands [m]
    t = table.contact_filter_table(
        wheel_diameters=0.92,
        loads=50e3,
        model="window",
        spectrum=(lam, [0.0, 6.0]),
        realisations=1,
        length=1.0,
    )
    finite = [lab for lab, e in zip(t.labels, t.effect[0], strict=True) if np.isfinite(e)]
    assert finite == ["50", "10"]
    a = t.plan.scenes[0].semi_length
    for lab in finite:
        got = t.effect[0, t.labels.index(lab)]
        assert abs(got - _window_exact(a, lab)) < 0.5, lab
    assert "given one-third-octave levels" in t.spectrum


# --- several pairs, determinism -------------------------------------------------------------


def _mattress(**kw):
    args = dict(
        wheel_diameters=[0.6, 0.92],
        loads=[30e3, 90e3],
        model="mattress",
        realisations=2,
        seed=5,
        length=0.3,
        dx=0.1e-3,
    )
    args.update(kw)
    return table.contact_filter_table(**args)


def test_several_pairs_equal_single_pair_tables():
    """A table of several (diameter, load) pairs shall hold, column by column, the tables
    of each pair alone on the same grid and seed (one set of realisations for all)."""
    t = _mattress()
    assert t.per_realisation.shape == (4, 2, 35)
    for j, (d, p) in enumerate(zip(t.wheel_diameters, t.loads, strict=True)):
        one = _mattress(wheel_diameters=d, loads=p)
        assert_allclose(
            t.per_realisation[j], one.per_realisation[0], rtol=0, atol=1e-9, err_msg=f"{d} {p}"
        )
        assert_allclose(t.spread[j], one.spread[0], rtol=0, atol=1e-9)
    # a nonlinear model depends on the phases: some spread, and the mean lies in [min, max]
    ok = np.isfinite(t.effect)
    assert np.nanmax(t.spread) > 1e-4
    assert np.all(t.minimum[ok] <= t.effect[ok] + 1e-9)
    assert np.all(t.effect[ok] <= t.maximum[ok] + 1e-9)


def test_determinism_by_seed():
    """The same seed shall give the same table; another seed other realisations; realisation
    i shall not depend on the number of realisations."""
    kw = dict(wheel_diameters=0.92, loads=50e3)
    t1, t2 = _mattress(**kw), _mattress(**kw)
    assert_allclose(t1.per_realisation, t2.per_realisation, rtol=0, atol=0)
    t3 = _mattress(seed=6, **kw)
    ok = np.isfinite(t1.per_realisation)
    assert np.max(np.abs(t3.per_realisation[ok] - t1.per_realisation[ok])) > 1e-4
    t4 = _mattress(realisations=1, **kw)
    assert_allclose(t4.per_realisation[0, 0], t1.per_realisation[0, 0], rtol=0, atol=0)
    assert np.all(np.isnan(t4.spread)), "one realisation has no spread"


def test_progress_reports_every_run():
    """progress shall be called once per model run, counting up to realisations x pairs."""
    seen = []
    _mattress(length=0.1, progress=lambda done, total, msg: seen.append((done, total, msg)))
    assert [s[0] for s in seen] == [1, 2, 3, 4, 5, 6, 7, 8]
    assert all(s[1] == 8 for s in seen)
    assert "realisation 2/2" in seen[-1][2]


# --- the model interface -------------------------------------------------------------------


def _fake_model(monkeypatch, lines: str):
    """Register a linear model that returns gain x the mean over the lines it gets."""
    calls = []

    def equivalent_roughness(scene, x, r, *, positions=None, lateral=None, gain=1.0):
        calls.append((np.asarray(r).shape, None if lateral is None else np.array(lateral)))
        idx = np.rint((np.asarray(positions) - x[0]) / (x[1] - x[0])).astype(int)
        return gain * np.asarray(r)[idx].mean(axis=1)

    mod = types.ModuleType("fake_lines_model")
    mod.equivalent_roughness = equivalent_roughness
    monkeypatch.setitem(sys.modules, "fake_lines_model", mod)
    entry = models.ModelInfo("fake", "fake_lines_model", "fake", True, lines, False, True, 1e-7)
    monkeypatch.setitem(models.MODELS, "fake", entry)
    return calls


def test_several_line_model_gets_coherent_lines(monkeypatch):
    """A model tagged lines="several" shall get the lateral lines (9 by default) and its
    options; fully coherent lines (alpha -> 0) are identical, so gain g gives 20 log10 g."""
    calls = _fake_model(monkeypatch, "several")
    t = table.contact_filter_table(
        wheel_diameters=0.92,
        loads=50e3,
        model="fake",
        realisations=1,
        length=0.2,
        alpha=1e-9,
        model_options={"gain": 0.5},
    )
    shape, lat = calls[0]
    assert shape[1] == 9 and lat.size == 9 and 0.0 in lat
    ok = np.isfinite(t.effect[0])
    assert ok.sum() > 10
    assert_allclose(t.effect[0, ok], 20 * math.log10(0.5), rtol=0, atol=1e-6)
    assert t.model_options == {"gain": 0.5}


def test_partly_coherent_lines_average_down(monkeypatch):
    """Partly coherent lines (alpha = 0.5) shall differ across the width: their lateral mean
    has less power than one line at short wavelengths, the same at long ones."""
    _fake_model(monkeypatch, "several")
    t = table.contact_filter_table(
        wheel_diameters=0.92, loads=50e3, model="fake", realisations=1, length=0.2
    )
    e = dict(zip(t.labels, t.effect[0], strict=True))
    assert e["1"] < -3.0, "1 mm: lines 1.1 mm apart nearly incoherent"
    assert abs(e["100"]) < 0.1, "100 mm: coherent over the 17 mm span"


def test_one_line_model_gets_one_line(monkeypatch):
    """A model tagged lines="one" shall get a single line at y = 0."""
    calls = _fake_model(monkeypatch, "one")
    table.contact_filter_table(
        wheel_diameters=0.92, loads=50e3, model="fake", realisations=1, length=0.1
    )
    shape, lat = calls[0]
    assert shape[1] == 1 and lat.tolist() == [0.0]


def test_dprs_runs_on_lines():
    """The 3-D DPRS shall run on the table's lines; at 50 mm and longer (2a/lambda < 0.25)
    it passes the roughness within 1 dB, as every model does there (seed Fig. 2)."""
    t = table.contact_filter_table(
        wheel_diameters=0.92, loads=50e3, model="dprs", realisations=1, length=0.1
    )
    e = dict(zip(t.labels, t.effect[0], strict=True))
    assert np.isfinite(e["50"]) and abs(e["50"]) < 1.0
    assert e["2"] < -20.0, "short wavelengths are filtered"


# --- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, match",
    [
        (dict(wheel_diameters=920), ValueError, r"wheel_diameters\[0\] = 920 m .*920 mm = 0.92 m"),
        (dict(wheel_diameters=0.1), ValueError, r"plausible range 0.2 - 1.5 m"),
        (dict(wheel_diameters=[0.9, 0.9]), ValueError, "must not repeat"),
        (dict(wheel_diameters=-0.9), ValueError, r"wheel_diameters\[0\] must be > 0"),
        (dict(wheel_diameters="0.92"), TypeError, "wheel_diameters"),
        (dict(wheel_diameters=[]), ValueError, "at least one"),
        (dict(loads=50), ValueError, r"loads\[0\] = 50 N .*50 kN = 50000 N"),
        (dict(loads=0.0), ValueError, r"loads\[0\] must be > 0"),
        (dict(loads=[50e3, 1e7]), ValueError, r"loads\[1\] .* 1000 - 500000 N"),
        (dict(rail_radius=300.0), ValueError, r"rail_radius .*300 mm = 0.3 m"),
        (dict(realisations=0), ValueError, "realisations must be >= 1"),
        (dict(realisations=2.0), TypeError, "realisations must be an integer"),
        (dict(realisations=True), TypeError, "realisations must be an integer"),
        (dict(seed=-1), ValueError, "seed must be >= 0"),
        (dict(model="nope"), ValueError, "unknown model 'nope'"),
        (dict(spectrum="nope"), ValueError, "unknown spectrum 'nope'"),
        (dict(lateral=[-0.01, 0.0, 0.01]), ValueError, "lateral is only used"),
        (dict(dx=1e-3), ResolutionError, "dx = 0.001 m"),
        (dict(dx=-1e-4), ValueError, "dx must be > 0"),
        (dict(length=2e-4, dx=1e-4), ValueError, "at least 8"),
        (dict(spectrum=([0.011], [0.0])), ValueError, "band centres of the list"),
        (dict(spectrum=([0.01, 0.02], [0.0])), ValueError, "same length"),
        (dict(coherence_model="gauss"), ValueError, "coherence_model must be one of"),
        (dict(alpha=0.0), ValueError, "alpha must be > 0"),
        (dict(model_options={"gain": 2}), ValueError, "takes no option 'gain'"),
        (dict(model_options={"positions": [0.0]}), ValueError, "the table sets it"),
        (dict(model_options=[1]), TypeError, "model_options must be a mapping"),
        (dict(progress=3), TypeError, "progress must be callable"),
    ],
)
def test_bad_input(kw, exc, match):
    """Bad input shall raise naming the parameter and the allowed range (with a unit hint)."""
    args = dict(wheel_diameters=0.92, loads=50e3, model="window", realisations=1, length=0.1)
    args.update(kw)
    with pytest.raises(exc, match=match):
        table.contact_filter_table(**args)


def test_bad_lateral_for_several_lines():
    """A lateral of fewer than 2 or unordered positions shall be refused."""
    with pytest.raises(ValueError, match="strictly increasing"):
        table.plan_table(wheel_diameters=0.92, loads=50e3, model="dprs", lateral=[0.01, 0.0])


# --- the CSV --------------------------------------------------------------------------------


def test_csv_columns_and_header(tmp_path):
    """to_csv shall write one row per band (label, centre [m], per pair effect and spread
    [dB]) with a header stating model, spectrum, realisations, seed and method."""
    t = _mattress(length=0.2)
    path = t.to_csv(tmp_path / "table.csv")
    text = path.read_text()
    comments = [ln[2:] for ln in text.splitlines() if ln.startswith("# ")]
    head = "\n".join(comments)
    assert "model: mattress" in head and "spectrum: cnossos_rail_average_network" in head
    assert "realisations: 2, seed: 5" in head and f"method: {table.METHOD}" in head
    assert "dx = 0.0001 m (given)" in head
    rows = list(csv.reader(ln for ln in text.splitlines() if not ln.startswith("#")))
    assert rows[0][:4] == [
        "band_nominal_mm",
        "wavelength_m",
        "effect_dB_D600mm_P30kN",
        "spread_dB_D600mm_P30kN",
    ]
    assert rows[0][-1] == "spread_dB_D920mm_P90kN"
    body = np.array([[float(s) for s in r] for r in rows[1:]])
    assert body.shape == (35, 2 + 2 * 4)
    assert [f"{v:g}" for v in body[:, 0]] == LABELS
    assert_allclose(body[:, 1], t.wavelength, rtol=1e-9, atol=0)
    for j in range(4):
        assert_allclose(body[:, 2 + 2 * j], t.effect[j], rtol=1e-9, atol=1e-12, equal_nan=True)
        assert_allclose(body[:, 3 + 2 * j], t.spread[j], rtol=1e-9, atol=1e-12, equal_nan=True)
    assert np.isnan(body[0, 2]), "2000 mm holds no bin of a 0.2 m record"
