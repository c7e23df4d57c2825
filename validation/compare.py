"""Comparisons of every model with the reference, computed from the stored data files.

Every function returns numbers (tests and the report use them): the comparisons, the
accuracy table and the curves of the seed's figure analogues (:func:`fig5_curves`,
:func:`fig6_curves`, :func:`fig8_curves`), which the report draws
(:mod:`reports.figures`). The models are those of the registry (:mod:`filters.models`),
each at its stored level (:func:`validation.cases.stored_level`).

The reference of a case is the first stored of :data:`REFERENCES` (the finite-element
model at its fine level, else the Boussinesq solver at its fine level); every function
says which one it used. The finite-element reference covers part of some cases (the
Fig. 6 bands up to f_ND = 1.25, the 25 dipped-joint positions across the cusp;
:attr:`validation.cases.Case.subsets`): band comparisons against it use the bands it
covers, and a comparison that needs the whole profile (the dipped joint's band levels)
takes the first reference that covers every point (``complete=True``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from filters import bands
from filters.models import cheapest_first, names
from filters.scene import Scene

from . import cases, store

__all__ = [
    "REFERENCES",
    "MODELS",
    "reference_for",
    "references_for",
    "covers",
    "available",
    "dipped_point_comparison",
    "unconverged_bands",
    "fig6_levels",
    "dipped_levels",
    "BandComparison",
    "fig6_comparison",
    "fig8_comparison",
    "fig5_comparison",
    "hertz_errors",
    "accuracy_table",
    "fig5_curves",
    "fig6_curves",
    "fig8_curves",
]

#: Reference models in order of preference, (model, level): the registry's reference
#: models, dearest (the most complete physics, the finite elements) first, at their fine
#: level.
REFERENCES: tuple[tuple[str, str], ...] = tuple(
    (m, cases.stored_level(m)) for m in reversed(cheapest_first(names(reference=True)))
)
#: Every registered model with the level of its stored output (compared where stored).
MODELS: dict[str, str] = {m: cases.stored_level(m) for m in names()}


def available(case: str, model: str, level: str, *, directory: Path = store.REFERENCE_DIR) -> bool:
    """True when ``<case>__<model>__<level>`` is stored."""
    stem = cases.file_stem(case, model, level)
    return (Path(directory) / f"{stem}.csv").exists() and (
        Path(directory) / f"{stem}.json"
    ).exists()


def covers(case: str, model: str) -> bool:
    """True when ``model`` computes every point of ``case`` (no declared subset)."""
    c = cases.CASES[case]
    return set(c.keys_for(model)) == set(c.keys)


def references_for(
    case: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    exclude: str | None = None,
    complete: bool = False,
) -> list[tuple[str, str]]:
    """Every stored reference (model, level) of ``case``, in the order of REFERENCES.

    ``complete``: only references covering every point of the case (:func:`covers`).
    """
    return [
        (model, level)
        for model, level in REFERENCES
        if model != exclude
        and (not complete or covers(case, model))
        and available(case, model, level, directory=directory)
    ]


def reference_for(
    case: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    exclude: str | None = None,
    complete: bool = False,
) -> tuple[str, str]:
    """(model, level) of the reference used for ``case``: the first stored of REFERENCES
    (covering every point of the case when ``complete``)."""
    refs = references_for(case, directory=directory, exclude=exclude, complete=complete)
    if refs:
        return refs[0]
    raise store.ReferenceDataError(
        f"no reference stored for case {case!r} (looked for {REFERENCES}"
        f"{', covering every point' if complete else ''}); generate it with "
        f"'contact-filters reference generate --case {case}'"
    )


@dataclass(frozen=True)
class BandComparison:
    """A model's banded filter effect against the reference's.

    Attributes
    ----------
    case, model, reference : str
        Case, compared model and reference ("model/level").
    centres : ndarray
        Band centres (f_ND).
    model_dB, reference_dB : ndarray
        Band filter effects [dB].
    """

    case: str
    model: str
    reference: str
    centres: np.ndarray
    model_dB: np.ndarray
    reference_dB: np.ndarray

    @property
    def error_dB(self) -> np.ndarray:
        """model - reference per band [dB]."""
        return self.model_dB - self.reference_dB

    @property
    def max_error_dB(self) -> float:
        """Largest |model - reference| over the bands [dB]."""
        return float(np.nanmax(np.abs(self.error_dB)))

    @property
    def rms_error_dB(self) -> float:
        """RMS of model - reference over the bands [dB]."""
        return float(np.sqrt(np.nanmean(self.error_dB**2)))


def unconverged_bands(case: str, centres, *models: str) -> np.ndarray:
    """Mask of the band ``centres`` in which the fine level of any of ``models`` is not
    converged for ``case`` (:data:`validation.cases.UNCONVERGED_BANDS`)."""
    c = np.asarray(centres, dtype=float)
    bad = [b for m in models for b in cases.UNCONVERGED_BANDS.get(m, {}).get(case, {})]
    return np.array([any(np.isclose(ci, b, rtol=0.03) for b in bad) for ci in c], dtype=bool)


def fig6_levels(cols, centres=None) -> tuple[np.ndarray, np.ndarray]:
    """Band levels [dB] of a stored Fig. 6 curve: every band of 0.1 ... 5 inside the
    stored f_ND range (a partial reference covers fewer), or the ``centres`` given."""
    f = np.asarray(cols["f_nd"], dtype=float)
    if centres is None:
        c = bands.band_centres(0.1, 5.0)
        lo, hi = bands.band_edges(c)
        eps = 1e-9
        centres = c[(lo >= f.min() * (1 - eps)) & (hi <= f.max() * (1 + eps))]
    return bands.smooth_filter(f, cols["H"], centres=centres)


def fig6_comparison(
    curvature_ratio_tag: str,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
) -> BandComparison:
    """Seed Fig. 6 analogue: one-third-octave cosine filter effect of ``model`` against the
    reference at a curvature ratio (tag "10", "1" or "0p3"). Both curves are smoothed the
    same way from the same f_ND samples (|H|^2 averaged over each band, README,
    Definitions), over the bands both cover, less the bands where either model's fine level
    is not converged (:data:`validation.cases.UNCONVERGED_BANDS`)."""
    case = f"fig6_cr{curvature_ratio_tag}"
    ref = reference or reference_for(case, directory=directory, exclude=model)
    rcols, _ = cases.load(case, *ref, directory=directory)
    mcols, _ = cases.load(case, model, MODELS[model], directory=directory)
    c = np.intersect1d(fig6_levels(rcols)[0], fig6_levels(mcols)[0])  # bands both cover
    c = c[~unconverged_bands(case, c, ref[0], model)]  # not where either is unconverged
    _, lr = fig6_levels(rcols, c)
    _, lm = fig6_levels(mcols, c)
    return BandComparison(case, model, "/".join(ref), c, lm, lr)


def dipped_levels(cols, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """Band centres (f_ND) and filter effect [dB] of a stored dipped-joint profile: the
    band level of q minus that of r over the whole profile (README, Definitions)."""
    x, r, q = cols["x_c_m"], cols["r_m"], cols["q_m"]
    centres = bands.band_centres(0.1, 4.0)
    return bands.filter_effect(
        x,
        r,
        q,
        axis="f_nd",
        semi_length=scene.semi_length,
        centres=centres,
        method="periodic",
        dynamic_range=None,
    )


def fig8_comparison(
    load_kN: int,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
) -> BandComparison:
    """Seed Fig. 8 analogue: dipped-joint filter effect (band level of q minus that of r over
    the whole profile) of ``model`` against the first reference covering the whole
    profile, at 25, 50 or 100 kN."""
    case = f"dipped_{load_kN:g}kN"
    scene = cases.CASES[case].scene
    ref = reference or reference_for(case, directory=directory, exclude=model, complete=True)
    rcols, _ = cases.load(case, *ref, directory=directory)
    mcols, _ = cases.load(case, model, MODELS[model], directory=directory)
    c, lr = dipped_levels(rcols, scene)
    _, lm = dipped_levels(mcols, scene)
    return BandComparison(case, model, "/".join(ref), c, lm, lr)


def dipped_point_comparison(
    load_kN: int,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
    level: str | None = None,
) -> dict:
    """Equivalent roughness of ``model`` against the reference at the positions both hold
    (those of the one covering fewer: the finite-element positions across the cusp).

    Returns
    -------
    dict
        ``x_c_m``, ``q_m`` (model), ``ref_q_m``, ``error_m`` (model - reference) [m],
        ``max_error_m`` [m] and ``reference`` ("model/level").
    """
    case = f"dipped_{load_kN:g}kN"
    ref = reference or reference_for(case, directory=directory, exclude=model)
    rc, _ = cases.load(case, *ref, directory=directory)
    mc, _ = cases.load(case, model, level or MODELS[model], directory=directory)
    few, many = (rc, mc) if rc["x_c_m"].size <= mc["x_c_m"].size else (mc, rc)
    idx = np.clip(np.searchsorted(many["x_c_m"], few["x_c_m"]), 0, many["x_c_m"].size - 1)
    tol = 1e-9 * max(1.0, float(np.max(np.abs(few["x_c_m"]))))
    if not np.allclose(many["x_c_m"][idx], few["x_c_m"], rtol=0.0, atol=tol):
        raise store.ReferenceDataError(
            f"{case}: the {model} and {'/'.join(ref)} positions are not on one grid"
        )
    q_few, q_many = few["q_m"], many["q_m"][idx]
    q_model, q_ref = (q_many, q_few) if few is rc else (q_few, q_many)
    err = q_model - q_ref
    return {
        "x_c_m": few["x_c_m"],
        "q_m": q_model,
        "ref_q_m": q_ref,
        "error_m": err,
        "max_error_m": float(np.max(np.abs(err))),
        "reference": "/".join(ref),
    }


def fig5_comparison(
    model: str, *, directory: Path = store.REFERENCE_DIR, reference: tuple[str, str] | None = None
) -> dict[str, np.ndarray]:
    """Seed Fig. 5 analogue: blocked force on crest and trough against amplitude, with the
    relative force error of ``model`` against the reference [-]."""
    case = "fig5_load_amplitude"
    ref = reference or reference_for(case, directory=directory, exclude=model)
    rc, _ = cases.load(case, *ref, directory=directory)
    mc, _ = cases.load(case, model, MODELS[model], directory=directory)
    return {
        "amplitude_m": rc["amplitude_m"],
        "reference": "/".join(ref),
        "F_crest_N": mc["F_crest_N"],
        "F_trough_N": mc["F_trough_N"],
        "ref_F_crest_N": rc["F_crest_N"],
        "ref_F_trough_N": rc["F_trough_N"],
        "crest_error": mc["F_crest_N"] / rc["F_crest_N"] - 1,
        "trough_error": mc["F_trough_N"] / rc["F_trough_N"] - 1,
    }


def hertz_errors(
    model: str, level: str | None = None, *, directory: Path = store.REFERENCE_DIR
) -> dict[str, np.ndarray]:
    """Relative errors of a model against Hertz on the smooth rail: load at the Hertz
    approach and approach at the Hertz load, per scene of ``hertz_smooth``."""
    cols, _ = cases.load("hertz_smooth", model, level or MODELS[model], directory=directory)
    return {
        "rail_radius_m": cols["rail_radius_m"],
        "load_error": cols["F_at_delta0_N"] / cols["P0_N"] - 1,
        "approach_error": cols["delta_at_P0_m"] / cols["delta0_m"] - 1,
    }


def _band_cases() -> list[tuple[str, str, int]]:
    """(case, kind "fig6" or "dipped", positions per stored point) of the banded cases."""
    return [
        (name, kind, 2 if kind == "fig6" else 1)
        for name in cases.CASES
        for kind in ("fig6", "dipped")
        if name.startswith(kind)
    ]


def _band_comparison(case: str, kind: str, model: str, directory: Path, ref) -> BandComparison:
    if kind == "fig6":
        tag = case.removeprefix("fig6_cr")
        return fig6_comparison(tag, model, directory=directory, reference=ref)
    return fig8_comparison(_load_kN(case), model, directory=directory, reference=ref)


def _load_kN(case: str) -> float:
    """Nominal load [kN] of a one-scene case (its :attr:`validation.cases.Case.scene`)."""
    return cases.CASES[case].scene.load / 1e3


def accuracy_table(*, directory: Path = store.REFERENCE_DIR) -> list[dict]:
    """One row per (model, case, reference) with max and RMS band error [dB], the force
    error [%] (Fig. 5) or the largest q error [um] at the reference's positions (a
    dipped-joint reference covering part of the profile), and the time per position [s],
    from whatever is stored. Every stored reference of a case gets its rows."""
    rows = []

    def add(model, level, case, reference, per_point, **errors):
        cols, _ = cases.load(case, model, level, directory=directory)
        rows.append(
            {
                "model": model,
                "case": case,
                "reference": reference,
                "max_dB": errors.get("max_dB", np.nan),
                "rms_dB": errors.get("rms_dB", np.nan),
                "force_error_pct": errors.get("force_error_pct", np.nan),
                "max_q_error_um": errors.get("max_q_error_um", np.nan),
                "seconds_per_position": float(np.mean(cols["wall_time_s"]) / per_point),
            }
        )

    for model, level in MODELS.items():
        for case, kind, per_point in _band_cases():
            if not available(case, model, level, directory=directory):
                continue
            for ref in references_for(case, directory=directory, exclude=model):
                if kind == "fig6" or (covers(case, ref[0]) and covers(case, model)):
                    c = _band_comparison(case, kind, model, directory, ref)
                    add(
                        model,
                        level,
                        case,
                        c.reference,
                        per_point,
                        max_dB=c.max_error_dB,
                        rms_dB=c.rms_error_dB,
                    )
                else:
                    d = dipped_point_comparison(
                        _load_kN(case), model, directory=directory, reference=ref
                    )
                    q_um = 1e6 * d["max_error_m"]
                    add(model, level, case, d["reference"], per_point, max_q_error_um=q_um)
        case = "fig5_load_amplitude"
        if not available(case, model, level, directory=directory):
            continue
        for ref in references_for(case, directory=directory, exclude=model):
            d = fig5_comparison(model, directory=directory, reference=ref)
            err = np.concatenate([d["crest_error"], d["trough_error"]])
            pct = float(100 * np.nanmax(np.abs(err)))
            add(model, level, case, d["reference"], 2, force_error_pct=pct)
    return rows


# --- curves of the figure analogues --------------------------------------------------------
def _stored(case: str, directory: Path, *, complete: bool = False):
    """(model, columns) of every model stored for ``case`` at its level (covering every
    point of the case when ``complete``), in registry order."""
    for model, level in MODELS.items():
        if available(case, model, level, directory=directory) and (
            not complete or covers(case, model)
        ):
            yield model, cases.load(case, model, level, directory=directory)[0]


def fig5_curves(*, directory: Path = store.REFERENCE_DIR) -> dict:
    """Seed Fig. 5 analogue: blocked force on crest and trough against amplitude, every
    stored model.

    Returns
    -------
    dict
        ``models``: model -> {``amplitude_m``, ``F_crest_N``, ``F_trough_N``}; and, where
        any model is stored, the linearised Hertz force without filtering
        ``no_filter_crest_N``/``no_filter_trough_N`` (P0 +- K A) at ``amplitude_m``,
        and the load on a plane ``P0_N`` [N].
    """
    case = "fig5_load_amplitude"
    out: dict = {"models": {}}
    for model, c in _stored(case, directory):
        out["models"][model] = {k: c[k] for k in ("amplitude_m", "F_crest_N", "F_trough_N")}
    if out["models"]:
        s = cases.CASES[case].scene
        amp = next(reversed(out["models"].values()))["amplitude_m"]
        out.update(
            amplitude_m=amp,
            no_filter_crest_N=s.load + s.stiffness * amp,
            no_filter_trough_N=s.load - s.stiffness * amp,
            P0_N=s.load,
        )
    return out


def fig6_curves(tag: str, *, directory: Path = store.REFERENCE_DIR) -> dict[str, tuple]:
    """Seed Fig. 6 analogue at one curvature ratio (tag "10", "1" or "0p3"): model ->
    (band centres f_ND, filter effect [dB]) of every stored model (:func:`fig6_levels`)."""
    return {m: fig6_levels(c) for m, c in _stored(f"fig6_cr{tag}", directory)}


def fig8_curves(load_kN: float, *, directory: Path = store.REFERENCE_DIR) -> dict:
    """Seed Fig. 8 analogue at one load (25, 50 or 100 kN).

    Returns
    -------
    dict
        ``levels``: model -> (band centres f_ND, filter effect [dB]) of every stored model
        covering the whole profile (:func:`dipped_levels`); ``cosine``: (reference
        "model/level", centres, levels) of the CR 10 cosine (the seed's comparison), or
        None; ``cusp``: where a reference covers only the cusp (the finite elements),
        {``reference``, ``semi_length_m``, ``models``: model -> (x_c [m], q - r [m]) at
        that reference's positions}, else None.
    """
    case = f"dipped_{load_kN:g}kN"
    scene = cases.CASES[case].scene
    out: dict = {
        "levels": {m: dipped_levels(c, scene) for m, c in _stored(case, directory, complete=True)},
        "cosine": None,
        "cusp": None,
    }
    try:
        ref = reference_for("fig6_cr10", directory=directory, complete=True)
        cols, _ = cases.load("fig6_cr10", *ref, directory=directory)
        out["cosine"] = ("/".join(ref), *fig6_levels(cols))
    except store.ReferenceDataError:
        pass
    partial = [ref for ref in references_for(case, directory=directory) if not covers(case, ref[0])]
    if partial:
        rc, _ = cases.load(case, *partial[0], directory=directory)
        cusp = {}
        for model, _cols in _stored(case, directory):
            if model == partial[0][0]:
                cusp[model] = (rc["x_c_m"], rc["q_m"] - rc["r_m"])
                continue
            d = dipped_point_comparison(load_kN, model, directory=directory, reference=partial[0])
            cusp[model] = (d["x_c_m"], d["q_m"] - rc["r_m"])
        out["cusp"] = {
            "reference": "/".join(partial[0]),
            "semi_length_m": scene.semi_length,
            "models": cusp,
        }
    return out


if __name__ == "__main__":
    for row in accuracy_table():
        print(row)
    print("the figure analogues are drawn by 'contact-filters report'")
