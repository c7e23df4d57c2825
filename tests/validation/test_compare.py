"""Comparisons against a reference that covers part of a case (the finite elements)."""

import shutil

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import bands
from validation import cases, compare, store


def _copy_as(src_model, src_level, dst_model, dst_level, case, directory, rows=None):
    """Store ``case`` of (src_model, src_level) as (dst_model, dst_level), optionally only
    the given rows (a partial reference)."""
    cols, meta = cases.load(case, src_model, src_level)
    if rows is not None:
        cols = {k: np.asarray(v)[rows] for k, v in cols.items()}
    store.write(
        cases.file_stem(case, dst_model, dst_level),
        cols,
        description=meta["description"],
        parameters=meta["parameters"],
        wall_time_s=0.0,
        directory=directory,
    )


@pytest.fixture
def partial_ref(tmp_path):
    """The fast models' stored files, the window's posing as a complete Boussinesq
    reference and the mattress's, restricted to the finite-element points, as FE."""
    d = tmp_path / "ref"
    d.mkdir()
    for p in store.REFERENCE_DIR.glob("*__*__default.*"):
        shutil.copy(p, d / p.name)
    for case in ("fig6_cr10", "dipped_50kN"):
        _copy_as("window", "default", "boussinesq", "fine", case, d)
    c = cases.CASES["fig6_cr10"]
    n = len(c.keys_for("fem"))
    _copy_as("mattress", "default", "fem", "fine", "fig6_cr10", d, rows=slice(0, n))
    cols, _ = cases.load("dipped_50kN", "mattress", "default")
    fe_x = cases.dipped_fem_positions(cases.Scene(wheel_radius=0.46, load=50e3))
    rows = np.flatnonzero(np.isclose(cols["x_c_m"][:, None], fe_x[None, :], atol=1e-12).any(1))
    assert rows.size == fe_x.size == 25
    _copy_as("mattress", "default", "fem", "fine", "dipped_50kN", d, rows=rows)
    return d


def test_fig6_against_a_partial_reference_uses_its_bands(partial_ref):
    """Against a reference covering f_ND <= 1.41 the Fig. 6 comparison shall use the 12
    bands 0.1-1.25 only, less the bands where the FE is declared unconverged, with the
    reference's own band levels (zero error for the model it copies) and the other
    model's levels smoothed from the same samples."""
    assert not compare.covers("fig6_cr10", "fem")
    assert compare.reference_for("fig6_cr10", directory=partial_ref) == ("fem", "fine")
    m = compare.fig6_comparison("10", "mattress", directory=partial_ref)
    allc = bands.band_centres(0.1, 1.25)
    expected = allc[~compare.unconverged_bands("fig6_cr10", allc, "fem")]
    assert m.reference == "fem/fine"
    assert expected.size == 12 - len(cases.UNCONVERGED_BANDS["fem"]["fig6_cr10"])
    assert_allclose(m.centres, expected)
    assert_allclose(m.error_dB, 0.0, atol=1e-12)
    w = compare.fig6_comparison("10", "window", directory=partial_ref)
    wc, _ = cases.load("fig6_cr10", "window", "default")
    mc, _ = cases.load("fig6_cr10", "mattress", "default")
    _, lw = bands.smooth_filter(wc["f_nd"], wc["H"], centres=m.centres)
    _, lm = bands.smooth_filter(mc["f_nd"], mc["H"], centres=m.centres)
    assert_allclose(w.error_dB, lw - lm, atol=1e-9)
    full = compare.fig6_comparison(
        "10", "mattress", directory=partial_ref, reference=("boussinesq", "fine")
    )
    assert full.centres.size == 18


def test_dipped_points_and_whole_profile_references(partial_ref):
    """The dipped band levels shall come from the first reference covering the whole
    profile; the pointwise comparison shall give q(model) - q(reference) at the
    reference's 25 positions; the accuracy table shall carry a row for each reference."""
    c = compare.fig8_comparison(50, "mattress", directory=partial_ref)
    assert c.reference == "boussinesq/fine"
    d = compare.dipped_point_comparison(50, "window", directory=partial_ref)
    assert d["reference"] == "fem/fine" and d["x_c_m"].size == 25
    wc, _ = cases.load("dipped_50kN", "window", "default")
    mc, _ = cases.load("dipped_50kN", "mattress", "default")
    i = np.searchsorted(wc["x_c_m"], d["x_c_m"])
    assert_allclose(d["error_m"], wc["q_m"][i] - mc["q_m"][i], atol=1e-15)
    assert d["max_error_m"] == pytest.approx(np.max(np.abs(wc["q_m"][i] - mc["q_m"][i])))
    rows = compare.accuracy_table(directory=partial_ref)
    refs = {(r["model"], r["case"], r["reference"]) for r in rows}
    assert ("window", "dipped_50kN", "fem/fine") in refs
    assert ("window", "dipped_50kN", "boussinesq/fine") in refs
    assert ("window", "fig6_cr10", "fem/fine") in refs
    (row,) = [
        r
        for r in rows
        if r["model"] == "window" and r["reference"] == "fem/fine" and r["case"] == "dipped_50kN"
    ]
    assert row["max_q_error_um"] == pytest.approx(1e6 * d["max_error_m"])


def test_fem_finer_level_takes_the_f_nd_of_its_two_bands():
    """The FE finer level at curvature ratio 10 shall compute exactly the f_ND samples on
    or inside the edges of the 0.63 and 1.0 bands: 10^(-0.25) ... 10^(-0.15) and
    10^(-0.05) ... 10^(0.05), with three log-equal steps per band (4 samples each)."""
    c = cases.CASES["fig6_cr10"]
    got = np.array([float(k) for k in c.keys_for("fem", "finer")])
    want = 10.0 ** (np.r_[np.arange(-0.25, -0.149, 1 / 30), np.arange(-0.05, 0.051, 1 / 30)])
    assert_allclose(got, want, rtol=1e-9)
    assert c.partial_level("fem", "finer") and not c.partial_level("fem", "fine")
    assert len(c.keys_for("fem", "fine")) == len(c.keys_for("fem")) == 37
