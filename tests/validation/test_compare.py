"""The per-case reference and the comparisons (validation/compare.py), on synthetic
reference folders built in tmp_path from the stored fast-model files: a reference that
covers part of a case (the finite elements today) and one that covers more (the finite
elements once more is stored). The files posing as references are copies of other
models' outputs, so every expected number is computed here independently from those
copies."""

import shutil

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import bands
from validation import cases, compare, speed_accuracy, stability, store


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


def _fe_rows_dipped(case):
    """Rows of the stored dipped-joint profile at the finite-element positions."""
    cols, _ = cases.load(case, "mattress", "default")
    fe_x = cases.dipped_fem_positions(cases.CASES[case].scene)
    return np.flatnonzero(np.isclose(cols["x_c_m"][:, None], fe_x[None, :], atol=1e-12).any(1))


def _folder(tmp_path, name):
    d = tmp_path / name
    d.mkdir()
    for p in store.REFERENCE_DIR.glob("*__*__default.*"):
        shutil.copy(p, d / p.name)
    return d


@pytest.fixture
def stored_coverage(monkeypatch):
    """fig6_cr10 declared with the stored (partial) finite-element coverage, as CR 1 and
    0.3 still are: the FE to f_ND = 1.41 (the 0.1-1.25 bands), the 1.0 band declared
    unconverged by 0.632 dB (validation/cases.py). The tests below build their own
    reference folders from it, so they keep testing a partial FE coverage and a declared
    gap whatever the stored coverage of CR 10."""
    monkeypatch.setattr(cases, "FULL_FEM_CASES", frozenset())
    monkeypatch.setitem(cases.CASES, "fig6_cr10", cases._fig6_case(10.0))
    monkeypatch.setattr(cases, "UNCONVERGED_BANDS", {"fem": {"fig6_cr10": {1.0: 0.632}}})
    assert len(cases.CASES["fig6_cr10"].keys_for("fem")) == 37


@pytest.fixture
def partial_ref(tmp_path, stored_coverage):
    """The fast models' stored files; the window's posing as a complete Boussinesq
    reference; the mattress's, restricted to the finite-element points, as the FE."""
    d = _folder(tmp_path, "partial")
    for case in ("fig6_cr10", "dipped_50kN", "fig5_load_amplitude"):
        _copy_as("window", "default", "boussinesq", "fine", case, d)
    n = len(cases.CASES["fig6_cr10"].keys_for("fem"))
    _copy_as("mattress", "default", "fem", "fine", "fig6_cr10", d, rows=slice(0, n))
    rows = _fe_rows_dipped("dipped_50kN")
    assert rows.size == 25
    _copy_as("mattress", "default", "fem", "fine", "dipped_50kN", d, rows=rows)
    _copy_as("mattress", "default", "fem", "fine", "fig5_load_amplitude", d, rows=slice(0, 6))
    return d


@pytest.fixture
def fuller_ref(tmp_path, stored_coverage):
    """As ``partial_ref`` but the FE stand-in covers every key of fig6_cr10 and every
    position of dipped_50kN (the coverage the FE generation is extending to)."""
    d = _folder(tmp_path, "fuller")
    for case in ("fig6_cr10", "dipped_50kN"):
        _copy_as("window", "default", "boussinesq", "fine", case, d)
        _copy_as("mattress", "default", "fem", "fine", case, d)
    return d


def _levels(model, case, centres):
    cols, _ = cases.load(case, model, "default")
    return bands.smooth_filter(cols["f_nd"], cols["H"], centres=centres)[1]


def test_fig6_reference_is_the_fe_wherever_it_is_stored(partial_ref):
    """At CR 10 the reference shall be the FE in every band its stored samples cover
    (0.1-1.25) but the one declared unconverged (1.0), and the Boussinesq solver in the
    other 7 bands; each band's level shall be that of the file it names (smoothed from
    the same samples), and the gaps shall say why with their measured figures."""
    ref = compare.case_reference("fig6_cr10", directory=partial_ref)
    allc = bands.band_centres(0.1, 5.0)
    assert_allclose(ref.centres, allc)
    fe_bands = (allc < 1.3) & ~compare.unconverged_bands("fig6_cr10", allc, "fem")
    assert list(ref.band_sources) == ["fem/fine" if b else "boussinesq/fine" for b in fe_bands]
    assert ref.summary == "fem/fine: 11 bands; boussinesq/fine: 7 bands"
    assert_allclose(ref.levels[fe_bands], _levels("mattress", "fig6_cr10", allc[fe_bands]))
    assert_allclose(ref.levels[~fe_bands], _levels("window", "fig6_cr10", allc[~fe_bands]))
    reasons = {g.reason: g for g in ref.gaps}
    assert set(reasons) == {"not converged", "not stored"}
    g = reasons["not converged"]
    assert g.where == "band 1" and g.values["declared_dB"] == pytest.approx(0.632)
    g = reasons["not stored"]
    assert g.where == "bands 1.6-5 (6 bands)" and g.stand_in == "boussinesq/fine"
    lw = _levels("window", "fig6_cr10", allc[fe_bands])
    lm = _levels("mattress", "fig6_cr10", allc[fe_bands])
    assert g.values["stand_in_vs_reference_dB"] == pytest.approx(np.max(np.abs(lw - lm)))


def test_fig6_comparison_against_the_composite_reference(partial_ref):
    """The window against the composite reference shall differ by window - mattress in
    the FE bands and by zero in the Boussinesq bands (the window's own copy), each band
    naming its reference; against one named reference the comparison uses that one
    alone, less the bands where it is declared unconverged."""
    w = compare.fig6_comparison("10", "window", directory=partial_ref)
    fe = w.sources == "fem/fine"
    assert w.centres.size == 18 and fe.sum() == 11
    lw = _levels("window", "fig6_cr10", w.centres)
    lm = _levels("mattress", "fig6_cr10", w.centres)
    assert_allclose(w.error_dB[fe], (lw - lm)[fe], atol=1e-9)
    assert_allclose(w.error_dB[~fe], 0.0, atol=1e-12)
    only = compare.fig6_comparison("10", "window", directory=partial_ref, reference=("fem", "fine"))
    assert only.centres.size == 11 and set(only.sources) == {"fem/fine"}


def test_a_fuller_fe_coverage_fills_in(fuller_ref):
    """With the FE stored at every key and position the reference shall be the FE in
    every band but the one declared unconverged, the dipped joint's band levels shall be
    the FE's own (no gap, no cusp-only panel), with no change of code."""
    ref = compare.case_reference("fig6_cr10", directory=fuller_ref)
    assert ref.summary == "fem/fine: 17 bands; boussinesq/fine: 1 bands"
    assert [g.reason for g in ref.gaps] == ["not converged"]
    d = compare.case_reference("dipped_50kN", directory=fuller_ref)
    assert d.summary == "fem/fine: 1659 positions" and d.gaps == ()
    mc, _ = cases.load("dipped_50kN", "mattress", "default")
    _, lm = compare.dipped_levels(mc, cases.CASES["dipped_50kN"].scene)
    assert_allclose(d.levels, lm)
    curves = compare.fig8_curves(50, directory=fuller_ref)
    assert curves["cusp"] is None and "fem" in curves["levels"]
    w = compare.fig8_comparison(50, "window", directory=fuller_ref)
    wc, _ = cases.load("dipped_50kN", "window", "default")
    _, lw = compare.dipped_levels(wc, cases.CASES["dipped_50kN"].scene)
    assert_allclose(w.error_dB, lw - lm, atol=1e-12)


def test_dipped_reference_takes_the_fe_at_its_positions(partial_ref):
    """On the dipped joint the reference q shall be the FE's at its 25 positions and the
    Boussinesq solver's elsewhere; the band levels those of that composite profile; a
    model's q error the difference with it at every position; the gap shall give the
    stand-in's agreement with the FE where both are stored."""
    case = "dipped_50kN"
    scene = cases.CASES[case].scene
    ref = compare.case_reference(case, directory=partial_ref)
    wc, _ = cases.load(case, "window", "default")
    mc, _ = cases.load(case, "mattress", "default")
    rows = _fe_rows_dipped(case)
    q = wc["q_m"].copy()
    q[rows] = mc["q_m"][rows]
    assert_allclose(ref.columns["q_m"], q, rtol=0, atol=0)
    assert (ref.point_sources[rows] == "fem/fine").all()
    assert ref.summary == "fem/fine: 25 positions; boussinesq/fine: 1634 positions"
    _, lv = compare.dipped_levels({**wc, "q_m": q}, scene)
    assert_allclose(ref.levels, lv)
    p = compare.point_errors(case, "window", directory=partial_ref)
    assert p["max_error_m"] == pytest.approx(np.max(np.abs(wc["q_m"][rows] - mc["q_m"][rows])))
    (g,) = ref.gaps
    assert g.reason == "not stored" and g.where.startswith("1634 of 1659 positions")
    d = 1e6 * np.max(np.abs(wc["q_m"][rows] - mc["q_m"][rows]))
    assert g.values["stand_in_vs_reference_um"] == pytest.approx(d)
    pinned = compare.dipped_point_comparison(
        50, "window", directory=partial_ref, reference=("fem", "fine")
    )
    assert pinned["x_c_m"].size == 25 and pinned["reference"] == "fem/fine: 25 positions"


def test_fig5_reference_per_amplitude(partial_ref):
    """On Fig. 5 the reference shall be the FE at the amplitudes it holds and the
    Boussinesq solver at the others, a model's force error relative to that."""
    ref = compare.case_reference("fig5_load_amplitude", directory=partial_ref)
    assert ref.summary == "fem/fine: 6 amplitudes; boussinesq/fine: 5 amplitudes"
    d = compare.fig5_comparison("window", directory=partial_ref)
    wc, _ = cases.load("fig5_load_amplitude", "window", "default")
    mc, _ = cases.load("fig5_load_amplitude", "mattress", "default")
    assert_allclose(d["crest_error"][:6], wc["F_crest_N"][:6] / mc["F_crest_N"][:6] - 1)
    assert_allclose(d["crest_error"][6:], 0.0, atol=1e-15)
    assert list(d["sources"]) == ["fem/fine"] * 6 + ["boussinesq/fine"] * 5


def test_case_rows_judge_each_level_against_the_right_reference(partial_ref):
    """The table of a case shall judge a fast model against the composite reference, the
    Boussinesq levels against the FE alone, and the FE levels against the FE's own finest
    stored level (the finest against none)."""
    _copy_as("remington", "default", "fem", "coarse", "fig6_cr10", partial_ref, rows=slice(0, 37))
    rows = {
        (r["model"], r["level"]): r for r in compare.case_rows("fig6_cr10", directory=partial_ref)
    }
    assert rows[("window", "default")]["reference"].startswith("fem/fine: 11 bands")
    assert rows[("boussinesq", "fine")]["reference"] == "fem/fine: 11 bands"
    assert rows[("fem", "fine")]["reference"] == "none (finest level stored)"
    coarse = rows[("fem", "coarse")]
    assert coarse["reference"] == "fem/fine: 12 bands"  # its own finer level, 1.0 band too
    c = bands.band_centres(0.1, 1.25)
    err = _levels("remington", "fig6_cr10", c) - _levels("mattress", "fig6_cr10", c)
    assert coarse["max_dB"] == pytest.approx(np.max(np.abs(err)))


def test_fem_finer_level_takes_the_f_nd_of_its_two_bands():
    """The FE finer level at curvature ratio 10 shall compute exactly the f_ND samples on
    or inside the edges of the 0.63 and 1.0 bands: 10^(-0.25) ... 10^(-0.15) and
    10^(-0.05) ... 10^(0.05), with three log-equal steps per band (4 samples each)."""
    c = cases.CASES["fig6_cr10"]
    got = np.array([float(k) for k in c.keys_for("fem", "finer")])
    want = 10.0 ** (np.r_[np.arange(-0.25, -0.149, 1 / 30), np.arange(-0.05, 0.051, 1 / 30)])
    assert_allclose(got, want, rtol=1e-9)
    assert c.partial_level("fem", "finer") and not c.partial_level("fem", "fine")
    assert len(c.keys_for("fem", "fine")) == len(c.keys_for("fem")) == 55  # the full coverage


def test_speed_accuracy_rows_against_the_composite_reference(partial_ref):
    """A live speed-accuracy row at the stored sampling (160 samples per 2a) shall equal
    the stored comparison of that model: the band error at CR 10 and the q error on the
    dipped joint, against the same composite reference."""
    res = speed_accuracy.run(
        models=("window",),
        stored=(),
        case_names=("fig6_cr10", "dipped_50kN"),
        directory=partial_ref,
        progress=False,
    )
    i = res["labels"].index("window: 160 samples/2a")
    w = compare.fig6_comparison("10", "window", directory=partial_ref)
    assert res["max_error_dB"][i] == pytest.approx(w.max_error_dB, abs=1e-9)
    j = [k for k, lab in enumerate(res["labels"]) if lab == "window: 160 samples/2a"][1]
    p = compare.point_errors("dipped_50kN", "window", directory=partial_ref)
    assert res["max_q_error_um"][j] == pytest.approx(1e6 * p["max_error_m"], rel=1e-9)
    assert res["references"]["fig6_cr10"] == "fem/fine: 11 bands; boussinesq/fine: 7 bands"
    v = speed_accuracy.verdicts(res)
    last = res["labels"].index("window: 320 samples/2a")
    assert v[0]["best"]["window"] == pytest.approx(res["max_error_dB"][last])


def test_case_map_classes_and_sources(partial_ref):
    """The per-case map shall class each band error at 1 and 3 dB (each Fig. 5 cell at 1
    and 5 %) and carry each cell's reference."""
    m = stability.case_map("fig6_cr10", directory=partial_ref)
    i = m["models"].index("remington")
    r = compare.fig6_comparison("10", "remington", directory=partial_ref)
    e = np.abs(r.error_dB)
    assert_allclose(m["error"][i], e)
    assert list(m["status"][i]) == [0 if v <= 1 else 1 if v <= 3 else 2 for v in e]
    assert list(m["sources"][i]) == list(r.sources)
    f = stability.case_map("fig5_load_amplitude", directory=partial_ref)
    k = f["models"].index("mattress")
    assert f["cells"][:2] == ["0 um crest", "0 um trough"] and len(f["cells"]) == 22
    assert f["unit"] == "pct" and np.all(f["status"][k][:12] == 0)  # its own copy as FE


def test_stability_rows_use_the_stored_reference(partial_ref):
    """In the CR 10 row of the map the reference shall be the stored one per band (FE
    where stored): the window's error in an FE band is |window - mattress| there."""
    res = stability.run(
        curvature_ratios=(10.0,), models=("window",), progress=False, directory=partial_ref
    )
    names = [res["references"][int(k)] for k in res["reference"]]
    c = res["f_nd"]
    fe = np.array(names) == "fem/fine"
    assert fe.sum() == 11 and set(np.array(names)[~fe]) == {"boussinesq/fine"}
    lw = _levels("window", "fig6_cr10", c[fe])
    lm = _levels("mattress", "fig6_cr10", c[fe])
    assert_allclose(res["error_dB"][fe, 0], np.abs(lw - lm), atol=1e-9)


def test_verdicts_pick_the_cheapest_model_meeting_each_tolerance():
    """The verdicts shall give each model's error at its finest setting and, per
    tolerance, the model of least registry cost at its coarsest setting meeting it."""
    res = {
        "cases": ["fig6_cr10"],
        "kinds": ["cosine"],
        "models": ["boussinesq", "window"],
        "case_index": np.zeros(5),
        "model_index": np.array([0, 0, 1, 1, 1]),
        "setting_index": np.array([0, 1, 0, 1, 2]),
        "max_error_dB": np.array([2.0, 0.1, 4.0, 2.5, 2.6]),
        "seconds_per_position": np.array([0.01, 0.05, 1e-4, 2e-4, 1e-4]),
        "labels": ["b0", "b1", "w0", "w1", "w2"],
    }
    (v,) = speed_accuracy.verdicts(res)
    assert v["best"] == {"boussinesq": 0.1, "window": 2.6}
    assert v["within"][3.0][0] == "w1"  # window is cheaper than boussinesq; w0 misses 3 dB
    assert v["within"][1.0][0] == "b1"
