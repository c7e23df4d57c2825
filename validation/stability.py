"""Stability map: where each model fails over curvature ratio and f_ND (issue 5, item 5).

Over a grid of curvature ratio CR (A = lambda^2 / (4 pi^2 R CR), README, Definitions) and
one-third-octave bands of f_ND = 2a/lambda (0.1 ... 5), at the seed's Fig. 6 conditions
(delta0 = 40 um, constant load), each model's banded cosine filter effect is compared with
the reference. In the rows of a stored Fig. 6 case (CR 10, 1, 0.3) the reference is that
case's stored reference (:func:`validation.compare.case_reference`: the finite elements in
every band where they are stored and converged, the Boussinesq solver at its fine level in
the declared gaps); in the other rows, and in any band the stored reference does not hold,
the Boussinesq solver run live at :data:`REFERENCE_OPTIONS` (the finite elements are too
expensive for ~600 cosine solves; :mod:`validation.test_reference` shows the two agree
where both exist). Every cell records the reference it used (``reference``). Each cell
gets, per model, one status:

``ok``        band error <= 1 dB
``1dB``       1 dB < error <= 3 dB
``3dB``       error > 3 dB
``error``     the model raised (its own domain check: contact beyond its window, no
              convergence) -- the exception type is recorded
``noref``     the reference itself could not be computed in that cell

and two regime flags taken from the reference solution with the wheel on the trough:
``trough_lost`` (no pressure at the trough centre: the wheel bears on the flanks) and
``patches`` (number of separate contact patches along the centre line).

The models are the registry's fast models and the live reference is its cheapest
reference model (:mod:`filters.models`). ``run()`` returns the map; ``store_results()``
writes ``stability_map.csv``; the report draws it (:func:`reports.figures.plot_stability_map`).

Per case (:func:`case_map`), from the stored data alone: the status of every stored model
in every band of a Fig. 6 case or of the dipped joint, or at every amplitude of Fig. 5
(crest and trough, force error classes 1 % and 5 %), against the case's reference, with
the reference of each cell.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from filters import analysis, bands, boussinesq, roughness
from filters.errors import ContactFilterError
from filters.models import cheapest_first, info, names

from . import cases, compare, store

__all__ = [
    "CURVATURE_RATIOS",
    "MODELS",
    "STATUS",
    "THRESHOLDS",
    "run",
    "store_results",
    "load",
    "STEM",
    "trough_regime",
    "stored_references",
    "case_map",
    "case_maps",
]

STEM = "stability_map"
CURVATURE_RATIOS = (30.0, 10.0, 3.0, 1.0, 0.3, 0.1)
#: The mapped models: the registry's fast models.
MODELS: tuple[str, ...] = names(fast=True)
#: status codes stored in the CSV
STATUS = {0: "ok", 1: "1dB", 2: "3dB", 3: "error", 4: "noref"}
#: The reference: the cheapest reference model of the registry (the Boussinesq solver),
#: with the options below.
REFERENCE: str = cheapest_first(names(reference=True))[0]
REFERENCE_OPTIONS = {"resolution": 16.0}
#: Name of the live reference in the cells that use it.
LIVE_REFERENCE = f"{REFERENCE}/resolution {REFERENCE_OPTIONS['resolution']:g} (live)"
#: Status thresholds per error unit: band errors [dB] (1 and 3 dB, the classes above) and
#: the Fig. 5 force error [%] (1 % and 5 %, the seed's "quite similar", section 5.1).
THRESHOLDS: dict[str, tuple[float, float]] = {"dB": (1.0, 3.0), "pct": (1.0, 5.0)}


def _status(e: float, unit: str = "dB") -> int:
    lo, hi = THRESHOLDS[unit]
    return 0 if e <= lo else 1 if e <= hi else 2


def stored_references(
    curvature_ratios, f: np.ndarray, *, directory: Path = store.REFERENCE_DIR
) -> dict[float, compare.CaseReference]:
    """The stored reference of each curvature ratio that has a stored Fig. 6 case at the
    map's scene and f_ND samples ``f`` (:func:`validation.compare.case_reference`)."""
    out = {}
    for case, c in cases.CASES.items():
        if compare.kind(case) != "cosine" or c.scene != cases.S40:
            continue
        cr = float(c.parameters.get("curvature_ratio", np.nan))
        if cr not in [float(v) for v in curvature_ratios]:
            continue
        try:
            ref = compare.case_reference(case, directory=directory)
        except store.ReferenceDataError:
            continue
        if ref.points.size == f.size and np.allclose(ref.points, f, rtol=1e-9):
            out[cr] = ref
    return out


def trough_regime(wavelength: float, amplitude: float) -> tuple[bool, int]:
    """(trough centre out of contact, number of contact patches on the centre line) of the
    Boussinesq solution with the wheel on a cosine trough at the Fig. 6 conditions."""
    s = cases.S40
    x, r = analysis.cosine_profile(s, wavelength=wavelength, amplitude=amplitude)
    sol = boussinesq.solve(s, x, r, position=wavelength / 2, mode="load", **REFERENCE_OPTIONS)
    j = int(np.argmin(np.abs(sol.y)))
    line = sol.pressure[:, j] > 0
    i = int(np.argmin(np.abs(sol.x - wavelength / 2)))
    patches = int(np.count_nonzero(np.diff(line.astype(int)) == 1) + (1 if line[0] else 0))
    return (not bool(line[i])), patches


def _h(model: str, options: dict, f: float, cr: float) -> float:
    s = cases.S40
    lam = 2 * s.semi_length / f
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=cr, wheel_radius=s.wheel_radius
    )
    crest, trough = analysis.cosine_response(
        s, model, wavelength=lam, amplitude=amp, options=options
    )
    return (crest - trough) / (2 * amp)


def run(
    *,
    models=MODELS,
    curvature_ratios=CURVATURE_RATIOS,
    points_per_band: int = 3,
    progress: bool = True,
    directory: Path = store.REFERENCE_DIR,
) -> dict:
    """Compute the map (see the module docstring).

    Returns
    -------
    dict
        ``cr`` and ``f_nd`` (band centre) per cell, ``error_dB`` and ``status`` of shape
        (cells, models), ``error_type`` (cells x models list of exception names or ""),
        ``trough_lost`` and ``patches`` per cell, ``reference`` (per cell the index into
        ``references``, the names of the references used), ``models``.
    """
    centres = bands.band_centres(0.1, 5.0)
    lo, hi = bands.band_edges(centres)
    f = np.geomspace(lo[0], hi[-1], points_per_band * centres.size + 1)
    stored = stored_references(curvature_ratios, f, directory=directory)
    references: list[str] = [LIVE_REFERENCE]
    from tqdm import tqdm

    rows = {"cr": [], "f_nd": [], "trough_lost": [], "patches": [], "reference": []}
    err = []
    status = []
    etype = []
    allm = (REFERENCE, *models)
    with tqdm(
        total=len(curvature_ratios) * f.size,
        desc="stability map",
        file=sys.stderr,
        disable=not progress,
    ) as bar:
        for cr in curvature_ratios:
            h = {m: np.full(f.size, np.nan) for m in allm}
            exc = {m: [""] * f.size for m in allm}
            for i, fi in enumerate(f):
                for m in allm:
                    opts = REFERENCE_OPTIONS if m == REFERENCE else {}
                    try:
                        h[m][i] = _h(m, opts, float(fi), cr)
                    except ContactFilterError as e:
                        exc[m][i] = type(e).__name__
                bar.update()
            for b, c in enumerate(centres):
                sel = (f >= lo[b] * (1 - 1e-12)) & (f <= hi[b] * (1 + 1e-12))
                lam = 2 * cases.S40.semi_length / c
                amp = roughness.amplitude_for_curvature_ratio(
                    wavelength=lam, curvature_ratio=cr, wheel_radius=cases.S40.wheel_radius
                )
                try:
                    lost, patches = trough_regime(lam, amp)
                except ContactFilterError:
                    lost, patches = False, -1
                rows["cr"].append(cr)
                rows["f_nd"].append(c)
                rows["trough_lost"].append(float(lost))
                rows["patches"].append(float(patches))
                ref_ok = np.all(np.isfinite(h[REFERENCE][sel]))
                lref = (
                    bands.smooth_filter(f[sel], h[REFERENCE][sel], centres=[c])[1][0]
                    if ref_ok
                    else np.nan
                )
                name = LIVE_REFERENCE
                if cr in stored and stored[cr].source_of_band(c):
                    ref = stored[cr]
                    name = ref.source_of_band(c)
                    lref = float(ref.levels[np.isclose(ref.centres, c, rtol=0.03)][0])
                    ref_ok = True
                if name not in references:
                    references.append(name)
                rows["reference"].append(float(references.index(name)))
                e_row, s_row, t_row = [], [], []
                for m in models:
                    bad = [t for t in np.asarray(exc[m], dtype=object)[sel] if t]
                    if bad:
                        e_row.append(np.nan)
                        s_row.append(3)
                        t_row.append(bad[0])
                        continue
                    if not ref_ok:
                        e_row.append(np.nan)
                        s_row.append(4)
                        t_row.append("")
                        continue
                    lm = bands.smooth_filter(f[sel], h[m][sel], centres=[c])[1][0]
                    e = float(abs(lm - lref))
                    e_row.append(e)
                    s_row.append(_status(e))
                    t_row.append("")
                err.append(e_row)
                status.append(s_row)
                etype.append(t_row)
    res = {k: np.asarray(v, dtype=float) for k, v in rows.items()}
    res["error_dB"] = np.asarray(err, dtype=float)
    res["status"] = np.asarray(status, dtype=int)
    res["error_type"] = etype
    res["models"] = list(models)
    res["references"] = references
    res["first_reference"] = "/".join(compare.REFERENCES[0])
    return res


def store_results(
    res: dict, *, directory: Path = store.REFERENCE_DIR, wall_time_s: float = 0.0
) -> Path:
    """Write the map to ``stability_map.csv`` (one row per cell) with provenance; the
    sidecar's ``sources`` are the code that computes the map (the import closure of this
    module and of every mapped model's, :func:`validation.store.code_version`), so
    :func:`validation.store.status` says ``"outdated"`` once that code changed."""
    cols = {
        "curvature_ratio": res["cr"],
        "f_nd": res["f_nd"],
        "trough_lost": res["trough_lost"],
        "patches": res["patches"],
        "reference_index": res.get("reference", np.zeros(np.asarray(res["cr"]).size)),
    }
    for j, m in enumerate(res["models"]):
        cols[f"error_{m}_dB"] = res["error_dB"][:, j]
        cols[f"status_{m}"] = res["status"][:, j].astype(float)
    return store.write(
        STEM,
        cols,
        description="stability map: band error of each model "
        "against the reference (per cell: reference_index into parameters.references) "
        f"over curvature ratio and f_ND (status codes {STATUS})",
        parameters={
            "models": res["models"],
            "references": res.get("references", [LIVE_REFERENCE]),
            "reference": REFERENCE,
            "reference_options": REFERENCE_OPTIONS,
            "error_type": res["error_type"],
            "status_codes": STATUS,
        },
        wall_time_s=wall_time_s,
        directory=directory,
        sources=list(
            store.code_version(
                ["validation.stability", *(info(m).module for m in (*res["models"], REFERENCE))]
            )["files"]
        ),
    )


def load(*, directory: Path = store.REFERENCE_DIR) -> dict:
    """Read the stored map in the form :func:`run` returns."""
    cols, meta = store.read(STEM, directory=directory)
    models = meta["parameters"]["models"]
    return {
        "cr": cols["curvature_ratio"],
        "f_nd": cols["f_nd"],
        "trough_lost": cols["trough_lost"],
        "patches": cols["patches"],
        "reference": cols.get("reference_index", np.zeros(cols["f_nd"].size)),
        "references": meta["parameters"].get("references", [LIVE_REFERENCE]),
        "first_reference": "/".join(compare.REFERENCES[0]),
        "error_dB": np.column_stack([cols[f"error_{m}_dB"] for m in models]),
        "status": np.column_stack([cols[f"status_{m}"] for m in models]).astype(int),
        "error_type": meta["parameters"]["error_type"],
        "models": models,
    }


def case_map(case: str, *, directory: Path = store.REFERENCE_DIR) -> dict:
    """The status of every stored model of ``case`` per cell against the case's
    reference, from the stored data (:func:`validation.compare.band_comparison`,
    :func:`validation.compare.point_errors`).

    Cells: the bands of a cosine or profile case (band error [dB], classes 1 and 3 dB);
    crest and trough at each amplitude of an amplitude case (force error [%], classes 1 %
    and 5 %, :data:`THRESHOLDS`). The models are every registered model stored for the
    case but the first reference (the finite elements: the reference itself).

    Returns
    -------
    dict
        ``case``, ``kind``, ``unit`` ("dB" or "pct"), ``cells`` (labels), ``models``,
        ``error`` and ``status`` (models x cells; status 4 where no reference holds the
        cell), ``sources`` (per model and cell the reference used, "" where none),
        ``reference`` (the case reference's summary) and ``first`` (the first reference,
        "model/level").
    """
    ref = compare.case_reference(case, directory=directory)
    first = "/".join(ref.candidates[0])
    models = [
        m
        for m in names()
        if m != compare.REFERENCES[0][0]
        and compare.available(case, m, compare.MODELS[m], directory=directory)
    ]
    unit = "pct" if ref.kind == "amplitude" else "dB"
    if ref.kind == "amplitude":
        cells = [f"{1e6 * a:g} um {side}" for a in ref.points for side in ("crest", "trough")]
    else:
        cells = [f"{c:.2g}" for c in ref.centres]
    err = np.full((len(models), len(cells)), np.nan)
    src = np.full((len(models), len(cells)), "", dtype=object)
    for i, m in enumerate(models):
        if ref.kind == "amplitude":
            p = compare.point_errors(case, m, directory=directory)
            j = compare._match(ref.points, p["points"])
            e = 100 * np.abs(np.column_stack([p["crest_error"], p["trough_error"]]))
            for k, jj in enumerate(j):
                err[i, 2 * jj : 2 * jj + 2] = e[k]
                src[i, 2 * jj : 2 * jj + 2] = p["sources"][k]
        else:
            b = compare.band_comparison(case, m, directory=directory)
            j = compare._match(ref.centres, b.centres)
            ok = j >= 0
            err[i, j[ok]] = np.abs(b.error_dB[ok])
            src[i, j[ok]] = b.sources[ok]
    status = np.full(err.shape, 4, dtype=int)
    fin = np.isfinite(err)
    status[fin] = [_status(e, unit) for e in err[fin]]
    return {
        "case": case,
        "kind": ref.kind,
        "unit": unit,
        "cells": cells,
        "models": models,
        "error": err,
        "status": status,
        "sources": src,
        "reference": ref.summary,
        "first": first,
    }


def case_maps(case_names=None, *, directory: Path = store.REFERENCE_DIR) -> list[dict]:
    """:func:`case_map` of each case (default: every compared case with a stored
    reference, in the order of :data:`validation.cases.CASES`)."""
    if case_names is None:
        case_names = [c for c in cases.CASES if compare.kind(c) != "other"]
    out = []
    for case in case_names:
        try:
            out.append(case_map(case, directory=directory))
        except store.ReferenceDataError:
            continue
    return out


def main(argv=None) -> int:
    """``python -m validation.stability [--out DIR]``: compute the map from the stored
    references and write it to ``DIR`` (default the stored data folder)."""
    from ._main import output_dir, parser

    p = parser("validation.stability", __doc__, out=store.REFERENCE_DIR)
    out = output_dir(p, p.parse_args(argv).out)
    t0 = time.perf_counter()
    res = run()
    print(store_results(res, wall_time_s=time.perf_counter() - t0, directory=out))
    print("the map is drawn by 'contact-filters report' (section: Stability map)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
