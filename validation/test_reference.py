"""The reference itself: stored for every case, every declared file present and sound,
and converged.

The tests are parametrised over the declared files (:data:`validation.cases.STORED`),
not over the files found, so a deleted reference file fails them (and
:func:`test_declared_files_are_present_and_sound` names it) instead of removing tests.

Convergence: every case stored at two accuracy levels of a reference model shall agree
within the tolerance the comparisons need. The comparisons judge fast models at 1-3 dB
per band and at percent level in force, so the reference must be converged an order of
magnitude better: banded filter effects within 0.3 dB (0.5 dB in the bands of a filter
dip, where the band level is below -15 dB and small absolute errors are large in dB),
blocked forces within 0.2 %, smooth-Hertz load and approach within 1e-3 relative, and
dipped-joint q within 3 um (0.1 % of the depth h = 3 mm) with its band filter effect
within 0.5 dB (the band level needs the whole profile: checked where the reference
covers every position, not for a finite-element reference stored at the 25 positions
across the cusp only).

The second reference (Boussinesq) shall agree with the first (finite elements) on every
point the finite elements cover, to the same tolerances: this is the evidence that the
Boussinesq reference can stand in where the finite elements are not stored (a case
declared with the stored coverage, :func:`validation.cases.fem_coverage`: the dipped
joint away from the cusp).
"""

import numpy as np
import pytest

from filters import bands
from filters.models import names
from validation import cases, compare, manifest
from validation.compare import dipped_levels, fig6_levels

REFERENCE_MODELS = names(reference=True)
#: The first reference (the finite elements) and the second that stands in for it where
#: the first is not affordable (the Boussinesq solver), (model, level) each.
FIRST, SECOND = compare.REFERENCES[:2]


def _fig6_partner_levels(case, model, refdir, others=("finer", "coarse"), fine=None):
    """Fig. 6 band levels of ``fine`` (default: ``model``'s fine level), and per band
    those of the first of ``model``'s ``others`` levels stored that holds every sample of
    ``fine`` in that band (a partial level covers a few bands).

    Returns (centres, fine levels, partner levels (NaN: none), partner level names)."""
    if fine is None:
        fine, _ = cases.load(case, model, "fine", directory=refdir)
    c, lf = fig6_levels(fine)
    lo, hi = bands.band_edges(c)
    ff = np.asarray(fine["f_nd"], dtype=float)
    lp = np.full_like(lf, np.nan)
    used = np.full(c.shape, "", dtype=object)
    for other in others:
        if not cases.stored(case, model, other):
            continue
        cols, _ = cases.load(case, model, other, directory=refdir)
        fo = np.round(np.asarray(cols["f_nd"], dtype=float), 9)
        has = np.array(
            [
                np.isin(np.round(ff[(ff >= a * (1 - 1e-9)) & (ff <= b * (1 + 1e-9))], 9), fo).all()
                for a, b in zip(lo, hi, strict=True)
            ]
        )
        sel = has & np.isnan(lp)
        if sel.any():
            lp[sel] = fig6_levels(cols, c[sel])[1]
            used[sel] = other
    return c, lf, lp, used


def _dipped_band_difference(case, a, b):
    """Per band, the dipped-joint filter effect of the columns ``a`` minus that of ``b``
    [dB] (:func:`validation.compare.dipped_levels`, the whole profile)."""
    scene = cases.CASES[case].scene
    return dipped_levels(a, scene)[1] - dipped_levels(b, scene)[1]


def _fig6_tol(level):
    """Band tolerance [dB]: 0.3 dB, 0.5 dB in dip bands (``level`` below -15 dB)."""
    return np.where(np.asarray(level) < -15.0, 0.5, 0.3)


def _fig6_within(case, model, c, level, other):
    """Per band: |level - other| within :func:`_fig6_tol`, or a band declared
    FE-unconverged (checked by its own expected failure) when FE is involved."""
    ok = np.abs(level - other) <= _fig6_tol(level)
    return ok | compare.unconverged_bands(case, c, model)


def test_every_case_has_a_reference():
    """Every reference case shall be declared stored for at least one reference model at
    its fine level."""
    missing = [
        case
        for case in cases.CASES
        if not any(cases.stored(case, m, cases.stored_level(m)) for m in REFERENCE_MODELS)
    ]
    assert not missing, f"no reference declared for {missing}"


def test_declared_files_are_present_and_sound(refdir):
    """Every declared reference file shall be present, no undeclared one, and every stored
    file shall match its checksums (data and sidecar), columns and schema
    (:func:`validation.manifest.check`)."""
    result = manifest.check(refdir)
    assert result.ok, "\n".join(result.problems)


def _pairs():
    """(model, case, other level) for every reference model and case declared at fine:
    the fine level is checked against the finer level when declared (the direct evidence
    that fine is converged), else against the coarse one."""
    out = []
    for model in REFERENCE_MODELS:
        for case in cases.CASES:
            if not cases.stored(case, model, "fine"):
                continue
            for other in ("finer", "coarse"):
                if cases.stored(case, model, other):
                    out.append((model, case, other))
                    break
    return out


@pytest.mark.parametrize(("model", "case", "other"), _pairs())
def test_reference_converged(model, case, other, refdir):
    """The fine level of a reference model shall agree with its finer (else coarse) level
    within the stated tolerance (module docstring); a Fig. 6 band against the finest
    other level that covers it (the FE finer level covers two bands only)."""
    fine, _ = cases.load(case, model, "fine", directory=refdir)
    coarse, _ = cases.load(case, model, other, directory=refdir)
    if case == "hertz_smooth":
        for col in ("F_at_delta0_N", "delta_at_P0_m"):
            rel = np.abs(fine[col] / coarse[col] - 1)
            assert np.all(rel < 1e-3), (col, rel)
    elif case.startswith("fig5"):
        for col in ("F_crest_N", "F_trough_N"):
            rel = np.abs(fine[col] / coarse[col] - 1)
            assert np.all(rel < 2e-3), (col, rel)
    elif case.startswith("fig6"):
        c, lf, lp, used = _fig6_partner_levels(case, model, refdir)
        assert not np.isnan(lp).any(), ("bands no other level covers", c[np.isnan(lp)])
        ok = _fig6_within(case, model, c, lf, lp)
        assert np.all(ok), (np.round(c, 2), np.round(lf - lp, 3), used)
    else:
        dq = np.max(np.abs(fine["q_m"] - coarse["q_m"]))
        assert dq <= 3e-6, dq
        if not compare.covers(case, model):
            return
        d = _dipped_band_difference(case, fine, coarse)
        assert np.nanmax(np.abs(d)) <= 0.5, np.round(d, 3)


def _cross_cases():
    return [c for c in cases.CASES if cases.stored(c, *FIRST) and c != "hertz_smooth"]


@pytest.mark.parametrize("case", _cross_cases())
def test_boussinesq_agrees_with_the_finite_elements(case, refdir):
    """On every point the finite-element reference covers, the Boussinesq reference (fine)
    shall agree with it within the convergence tolerances (module docstring): forces
    within 0.2 % (the FE issue asks 0.5 % where the slopes are small), band levels within
    0.3 dB (0.5 dB in dip bands; against the finest FE level stored in the band),
    dipped-joint q within 3 um and, where the finite elements hold the whole profile,
    its band filter effect within 0.5 dB."""
    fe, _ = cases.load(case, *FIRST, directory=refdir)
    bq, _ = cases.load(case, *SECOND, directory=refdir)
    if case.startswith("fig5"):
        for col in ("F_crest_N", "F_trough_N"):
            rel = np.abs(bq[col] / fe[col] - 1)
            assert np.all(rel < 2e-3), (col, np.round(rel, 5))
    elif case.startswith("fig6"):
        # per band the finest FE level stored there (the finer level covers two bands)
        c, lb, lf, used = _fig6_partner_levels(case, FIRST[0], refdir, ("finer", "fine"), fine=bq)
        held = ~np.isnan(lf)
        assert held.sum() == fig6_levels(fe)[0].size  # every band the FE holds
        c, lb, lf, used = c[held], lb[held], lf[held], used[held]
        ok = np.abs(lf - lb) <= _fig6_tol(lf)
        # a band where the FE fine level is declared unconverged is only excused there
        ok |= compare.unconverged_bands(case, c, FIRST[0]) & (used == "fine")
        assert np.all(ok), (np.round(c, 2), np.round(lb - lf, 3), used)
    else:
        d = compare.dipped_point_comparison(
            cases.CASES[case].scene.load / 1e3,
            SECOND[0],
            directory=refdir,
            reference=FIRST,
        )
        assert d["max_error_m"] <= 3e-6, np.round(1e6 * d["error_m"], 3)
        if compare.covers(case, FIRST[0]):
            d = _dipped_band_difference(case, bq, fe)
            assert np.nanmax(np.abs(d)) <= 0.5, np.round(d, 3)


def _unconverged():
    return [
        pytest.param(
            model,
            case,
            band,
            marks=pytest.mark.xfail(
                strict=True,
                raises=AssertionError,  # a missing file is a failure, not the expected one
                reason=(
                    f"{model} fine differs from its finest partner level by {d} dB in the "
                    f"{band} band (measured)"
                ),
            ),
        )
        for model, by_case in cases.UNCONVERGED_BANDS.items()
        for case, bad in by_case.items()
        for band, d in bad.items()
    ]


@pytest.mark.parametrize(("model", "case", "band"), _unconverged())
def test_fem_converged_in_its_hardest_bands(model, case, band, refdir):
    """A reference model (the FE) shall also be converged (0.3 dB, 0.5 dB in dip bands,
    against the finest other level stored in the band) in the bands declared unconverged;
    a strict expected failure carrying the measured figure until a converged run is
    stored."""
    c, lf, lp, used = _fig6_partner_levels(case, model, refdir)
    i = int(np.argmin(np.abs(c - band)))
    assert abs(lf[i] - lp[i]) <= _fig6_tol(lf[i]), (c[i], used[i], lf[i] - lp[i])
