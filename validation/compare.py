"""Comparisons of every model with the reference, computed from the stored data files.

Importable functions return numbers (tests and the report use them); plotting functions
draw the seed's figure analogues from the same numbers, matplotlib imported inside.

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
    "unconverged_fem_bands",
    "BandComparison",
    "fig6_comparison",
    "fig8_comparison",
    "fig5_comparison",
    "hertz_errors",
    "accuracy_table",
    "plot_fig5",
    "plot_fig6",
    "plot_fig8",
]

#: Reference models in order of preference: (model, level).
REFERENCES: tuple[tuple[str, str], ...] = (("fem", "fine"), ("boussinesq", "fine"))
#: Models compared with the reference, with the level of their stored output.
MODELS: dict[str, str] = {
    "mattress": "default",
    "window": "default",
    "remington": "default",
    "boussinesq": "fine",
    "fem": "fine",
}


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


def unconverged_fem_bands(case: str, centres) -> np.ndarray:
    """Mask of the band ``centres`` in which the FE reference of ``case`` is not converged
    (:data:`validation.cases.FEM_UNCONVERGED_BANDS`)."""
    c = np.asarray(centres, dtype=float)
    bad = list(cases.FEM_UNCONVERGED_BANDS.get(case, {}))
    return np.array([any(np.isclose(ci, b, rtol=0.03) for b in bad) for ci in c], dtype=bool)


def _fig6_levels(cols, centres=None) -> tuple[np.ndarray, np.ndarray]:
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
    same way from the same f_ND samples (|H|^2 averaged over each band, README, Definitions), over
    the bands both cover (with the finite elements on either side, not the bands of
    :data:`validation.cases.FEM_UNCONVERGED_BANDS`)."""
    case = f"fig6_cr{curvature_ratio_tag}"
    ref = reference or reference_for(case, directory=directory, exclude=model)
    rcols, _ = cases.load(case, *ref, directory=directory)
    mcols, _ = cases.load(case, model, MODELS[model], directory=directory)
    c = np.intersect1d(_fig6_levels(rcols)[0], _fig6_levels(mcols)[0])  # bands both cover
    if "fem" in (ref[0], model):  # not the bands where the FE is not converged
        c = c[~unconverged_fem_bands(case, c)]
    _, lr = _fig6_levels(rcols, c)
    _, lm = _fig6_levels(mcols, c)
    return BandComparison(case, model, "/".join(ref), c, lm, lr)


def _dipped_levels(cols, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    x, r, q = cols["x_c_m"], cols["r_m"], cols["q_m"]
    centres = bands.band_centres(0.1, 4.0)
    return bands.filter_effect(x, r, q, axis="f_nd", semi_length=scene.semi_length, centres=centres)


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
    scene = Scene(wheel_radius=0.46, load=load_kN * 1e3)
    ref = reference or reference_for(case, directory=directory, exclude=model, complete=True)
    rcols, _ = cases.load(case, *ref, directory=directory)
    mcols, _ = cases.load(case, model, MODELS[model], directory=directory)
    c, lr = _dipped_levels(rcols, scene)
    _, lm = _dipped_levels(mcols, scene)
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


def _band_cases():
    """(case, comparison factory(model, directory, reference), positions per stored point,
    needs the whole profile) of the banded cases."""
    out = [
        (
            f"fig6_cr{t}",
            lambda m, d, ref, t=t: fig6_comparison(t, m, directory=d, reference=ref),
            2,
            False,
        )
        for t in ("10", "1", "0p3")
    ]
    out += [
        (
            f"dipped_{ld}kN",
            lambda m, d, ref, ld=ld: fig8_comparison(ld, m, directory=d, reference=ref),
            1,
            True,
        )
        for ld in (25, 50, 100)
    ]
    return out


def accuracy_table(*, directory: Path = store.REFERENCE_DIR) -> list[dict]:
    """One row per (model, case, reference) with max and RMS band error [dB], the force
    error [%] (Fig. 5) or the largest q error [um] at the reference's positions (a
    dipped-joint reference covering part of the profile), and the time per position [s],
    from whatever is stored. Every stored reference of a case gets its rows."""
    rows = []

    def add(
        model,
        level,
        case,
        reference,
        per_point,
        *,
        max_db=np.nan,
        rms_db=np.nan,
        force_pct=np.nan,
        q_um=np.nan,
    ):
        cols, _ = cases.load(case, model, level, directory=directory)
        rows.append(
            {
                "model": model,
                "case": case,
                "reference": reference,
                "max_dB": max_db,
                "rms_dB": rms_db,
                "force_error_pct": force_pct,
                "max_q_error_um": q_um,
                "seconds_per_position": float(np.mean(cols["wall_time_s"]) / per_point),
            }
        )

    for model, level in MODELS.items():
        for case, comparison, per_point, whole in _band_cases():
            if not available(case, model, level, directory=directory):
                continue
            for ref in references_for(case, directory=directory, exclude=model):
                if not whole or (covers(case, ref[0]) and covers(case, model)):
                    c = comparison(model, directory, ref)
                    add(
                        model,
                        level,
                        case,
                        c.reference,
                        per_point,
                        max_db=c.max_error_dB,
                        rms_db=c.rms_error_dB,
                    )
                else:
                    load_kn = int(case.split("_")[1][:-2])
                    d = dipped_point_comparison(load_kn, model, directory=directory, reference=ref)
                    add(model, level, case, d["reference"], per_point, q_um=1e6 * d["max_error_m"])
        case = "fig5_load_amplitude"
        if not available(case, model, level, directory=directory):
            continue
        for ref in references_for(case, directory=directory, exclude=model):
            d = fig5_comparison(model, directory=directory, reference=ref)
            err = np.concatenate([d["crest_error"], d["trough_error"]])
            add(
                model, level, case, d["reference"], 2, force_pct=float(100 * np.nanmax(np.abs(err)))
            )
    return rows


# --- figures ---------------------------------------------------------------------------
def _plt():
    from reports.figures import _pyplot

    return _pyplot()


def plot_fig5(path: Path, *, directory: Path = store.REFERENCE_DIR) -> Path:
    """Seed Fig. 5 analogue from the stored data."""
    from reports.figures import _save

    plt = _plt()
    fig, ax = plt.subplots()
    ref = None
    for model in MODELS:
        if not available("fig5_load_amplitude", model, MODELS[model], directory=directory):
            continue
        c, _ = cases.load("fig5_load_amplitude", model, MODELS[model], directory=directory)
        amp = c["amplitude_m"] * 1e6
        (ln,) = ax.plot(amp, c["F_crest_N"] / 1e3, "-^", ms=3, label=f"{model} crest")
        ax.plot(
            amp, c["F_trough_N"] / 1e3, "--v", ms=3, color=ln.get_color(), label=f"{model} trough"
        )
        ref = c
    if ref is not None:
        s = cases.S40
        amp = ref["amplitude_m"]
        ax.plot(
            amp * 1e6,
            (s.load + s.stiffness * amp) / 1e3,
            ":",
            color="k",
            label="no filter (linearised Hertz)",
        )
        ax.plot(amp * 1e6, (s.load - s.stiffness * amp) / 1e3, ":", color="k")
        ax.axhline(s.load / 1e3, color="grey", lw=0.8, label="contact with plane")
    ax.set_xlabel("cosine amplitude [um]")
    ax.set_ylabel("contact force at delta0 = 40 um [kN]")
    ax.set_title("Load versus amplitude, wavelength 3a (seed Fig. 5 analogue)")
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, path)


def plot_fig6(path: Path, tag: str, *, directory: Path = store.REFERENCE_DIR) -> Path:
    """Seed Fig. 6 analogue (one curvature ratio) from the stored data."""
    from reports.figures import _save

    plt = _plt()
    fig, ax = plt.subplots()
    case = f"fig6_cr{tag}"
    for model, level in MODELS.items():
        if not available(case, model, level, directory=directory):
            continue
        cols, _ = cases.load(case, model, level, directory=directory)
        c, lv = _fig6_levels(cols)
        ax.semilogx(c, lv, marker="o", ms=3, label=model)
    ax.set_xlabel("f_ND = 2a/lambda")
    ax.set_ylabel("filter effect [dB]")
    ax.set_title(
        f"Cosine filter effect, curvature ratio {tag.replace('p', '.')} (seed Fig. 6 analogue)"
    )
    ax.legend(fontsize=8)
    return _save(fig, path)


def plot_fig8(path: Path, load_kN: int, *, directory: Path = store.REFERENCE_DIR) -> Path:
    """Seed Fig. 8 analogue (one load) from the stored data, with the CR = 10 cosine
    reference for comparison as in the seed; beside it, q - r across the cusp for every
    model at the positions of a reference covering only the cusp (the finite elements)."""
    from reports.figures import _save

    plt = _plt()
    case = f"dipped_{load_kN:g}kN"
    partial = [ref for ref in references_for(case, directory=directory) if not covers(case, ref[0])]
    fig, axes = plt.subplots(1, 2 if partial else 1, figsize=(11 if partial else 6.4, 4.8))
    axes = np.atleast_1d(axes)
    ax = axes[0]
    scene = Scene(wheel_radius=0.46, load=load_kN * 1e3)
    for model, level in MODELS.items():
        if not available(case, model, level, directory=directory) or not covers(case, model):
            continue
        cols, _ = cases.load(case, model, level, directory=directory)
        c, lv = _dipped_levels(cols, scene)
        ax.semilogx(c, lv, marker="o", ms=3, label=model)
    try:
        ref = reference_for("fig6_cr10", directory=directory, complete=True)
        cols, _ = cases.load("fig6_cr10", *ref, directory=directory)
        c, lv = _fig6_levels(cols)
        ax.semilogx(c, lv, ":", color="k", label=f"cosine CR 10 ({ref[0]})")
    except store.ReferenceDataError:
        pass
    ax.set_xlabel("f_ND = 2a/lambda (a on a flat rail)")
    ax.set_ylabel("filter effect [dB]")
    ax.set_title(f"Dipped joint filter effect, {load_kN:g} kN (seed Fig. 8 analogue)")
    ax.legend(fontsize=8)
    if partial:
        ax = axes[1]
        rc, _ = cases.load(case, *partial[0], directory=directory)
        a = scene.semi_length
        for model, level in MODELS.items():
            if not available(case, model, level, directory=directory):
                continue
            if model == partial[0][0]:
                ax.plot(rc["x_c_m"] / a, 1e6 * (rc["q_m"] - rc["r_m"]), "ko", ms=4, label=model)
                continue
            d = dipped_point_comparison(load_kN, model, directory=directory, reference=partial[0])
            ax.plot(d["x_c_m"] / a, 1e6 * (d["q_m"] - rc["r_m"]), "-", label=model)
        ax.set_xlabel("wheel position x_c / a")
        ax.set_ylabel("q - r [um]")
        ax.set_title(f"across the cusp ({'/'.join(partial[0])} positions)")
        ax.legend(fontsize=8)
    return _save(fig, path)


if __name__ == "__main__":
    import sys

    out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/compare")
    print(plot_fig5(out / "fig5.png"))
    for t in ("10", "1", "0p3"):
        print(plot_fig6(out / f"fig6_cr{t}.png", t))
    for ld in (25, 50, 100):
        print(plot_fig8(out / f"fig8_{ld}kN.png", ld))
    for row in accuracy_table():
        print(row)
