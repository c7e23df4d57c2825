"""Seed Fig. 2 analogue: filter effect of random block-braked wheel roughness, 2-D vs 3-D.

The seed (section 2.5, Fig. 2) filters six measured wheel roughness sets (R = 0.46 m,
P = 50 kN) with its 2-D mattress (centre line only) and Remington and Webb's 3-D DPRS
(several parallel lines) and finds them similar up to about 2.5 kHz at 100 km/h
(wavelengths down to about 11 mm), the 2-D model a few dB higher above, differences up
to 5 dB, the band-average difference below 2 dB. Here the measured sets are replaced by
seeded synthetic realisations (:mod:`filters.random_field`): the cast-iron block braked
wheel spectrum along x on every line and Remington's lateral coherence
sin(alpha k dy)/(alpha k dy) across, and every model of the suite that a whole
realisation affords (:data:`MODELS`) is run on them:

- ``mattress``  2-D mattress on the centre line (y = 0);
- ``dprs``      3-D DPRS on all lines (:mod:`filters.dprs`);
- ``boussinesq`` Boussinesq half-space on the 2-D map of all lines (linear interpolation
  across y, :mod:`filters.boussinesq`); the most expensive, so evaluated every
  ``boussinesq_step``-th sample (its band analysis then stops at that sub-grid's Nyquist
  wavenumber, still far above the highest band);
- ``window``    rectangular window on the centre line;
- ``remington`` Remington's analytical filter with the generator's alpha, centre line.

The models come from the registry (:mod:`filters.models`): line models take the centre
line, the others the 2-D map; a model taking the lateral coherence ``alpha`` gets the
generator's; the reference model among them (the Boussinesq solver) is evaluated every
``boussinesq_step``-th sample at ``boussinesq_resolution``.

Method. Each realisation is one period of length ``length`` (periodic by construction),
extended periodically by a margin for the models' windows; every model is evaluated at
the wheel positions covering exactly one period, so q is periodic too and the band
analysis (:func:`filters.bands.filter_effect`, rectangular window over one period) has
no leakage. The filter effect per band is the band level of q minus that of the centre
line (every line has the same band levels by construction). All models answer the
constant-load question (q = delta0 - delta), as the seed's section 2.4. The "average"
curve is the mean of the per-realisation dB values.

Finite-element rows where affordable (:func:`compute_fem_bands`): the FE needs about a
minute per wheel position on a random 2-D map, so a whole 0.5 m realisation (2500
positions) is out of reach; instead a short periodic realisation carrying only the bands
2.5-4 kHz (where the seed finds 2-D and 3-D diverge) is filtered by every model and by
the FE at two mesh resolutions, wheel positions covering exactly one period (no leakage),
so the FE arbitrates between the 2-D and 3-D answers in those bands.

Results go to ``validation/reference/fig2_random/`` through the data layer
(:func:`validation.store.write`: full precision, a sidecar with parameters, provenance
and checksum): one table per model with every realisation and the mean, ``summary``
with the 2-D/3-D differences, ``sensitivity`` and ``fem_bands``. The report draws the
figure from those files (:func:`reports.figures.plot_fig2`).

Run ``python -m validation.fig2_random`` to recompute and store (``... fem`` for the
finite-element band check).

References
----------
Seed section 2.5 and Fig. 2; Remington and Webb, J. Sound Vib. 193 (1996) 83-102.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from filters import Scene, _validate, bands, random_field
from filters.models import get_model, info, names
from filters.roughness import load_spectrum

from . import cases
from . import store as _store

__all__ = [
    "MODELS",
    "REFERENCE_DIR",
    "Fig2Result",
    "compute",
    "store",
    "load",
    "load_summary",
    "divergence",
    "sensitivity",
    "store_sensitivity",
    "load_sensitivity",
    "compute_fem_bands",
    "store_fem_bands",
    "load_fem_bands",
]

#: Largest registry cost per wheel position [s] of a model run on the whole realisations
#: (2500 positions each): every model but the finite elements (30 s per position).
MAX_COST_S = 1.0
#: Models of the figure, in registry order.
MODELS: tuple[str, ...] = tuple(m for m in names() if info(m).cost <= MAX_COST_S)

#: Where the reference results live.
REFERENCE_DIR = _store.REFERENCE_DIR / "fig2_random"
#: The command that regenerates them.
COMMAND = "python -m validation.fig2_random"

#: Seed Fig. 2 scene: R = 0.46 m (wheel and rail), P = 50 kN; 100 km/h.
WHEEL_RADIUS = 0.46
LOAD = 50e3
SPEED = 100.0 / 3.6

#: Lateral coherence parameter of the generated roughness (and of Remington's filter).
#: The seed gives no value for measured wheels (its Fig. 3 uses 0.1 for "high
#: correlation"); 0.5 makes the coherence of a 5 mm wavelength fall to 0.64 over 3 mm
#: (one line spacing here) and to 0 over 10 mm (the contact width): partly correlated.
ALPHA = 0.5


@dataclass
class Fig2Result:
    """Filter effects per model, band and realisation.

    Attributes
    ----------
    frequency : ndarray
        Band centre frequencies at ``speed`` [Hz].
    effect : dict[str, ndarray]
        Model name -> filter effect [dB], shape (realisations, bands).
    parameters : dict
        Scene, generator and numerical parameters (stored in the sidecars).
    timings : dict[str, float]
        Wall time per model [s].
    provenance : dict
        Of the stored files read back (:func:`validation.store.provenance`); empty for
        a fresh computation.
    """

    frequency: np.ndarray
    effect: dict[str, np.ndarray]
    parameters: dict
    timings: dict[str, float] = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)

    def mean(self, model: str) -> np.ndarray:
        """Mean over realisations of the filter effect [dB] per band."""
        return self.effect[model].mean(axis=0)


def _equivalent_roughness(model, scene, xe, re, y, pos, kw) -> np.ndarray:
    """q [m] of ``model`` at ``pos``: the centre line for a line model (registry tag),
    else the 2-D map of every line."""
    mod = get_model(model)
    if info(model).lines == "one":
        return mod.equivalent_roughness(scene, xe, re[:, y.size // 2].copy(), positions=pos, **kw)
    return mod.equivalent_roughness(scene, xe, re, positions=pos, lateral=y, **kw)


def _filter_effect(xe, r, q, pos, speed, centres) -> np.ndarray:
    """L_q - L_r [dB] per frequency band ``centres`` [Hz] at ``speed`` [m/s] of ``q`` at
    ``pos`` on the periodic extension ``xe``, ``r`` (centre line): the periodic band
    method, no dynamic-range floor (:func:`filters.bands.filter_effect`)."""
    return bands.filter_effect(
        xe,
        r,
        q,
        positions=pos,
        axis="frequency",
        speed=speed,
        centres=centres,
        method="periodic",
        dynamic_range=None,
    )[1]


def _options(model: str, alpha: float, boussinesq_resolution: float, **run) -> dict:
    """Options of ``model`` in the figure: the generator's ``alpha`` where the model takes
    it, ``boussinesq_resolution`` for a reference model, and the run options."""
    kw: dict = {}
    if cases.accepts(model, "alpha"):
        kw["alpha"] = alpha
    if info(model).reference:
        kw["resolution"] = boussinesq_resolution
    return cases.run_options(model, kw, **run)


def compute(
    *,
    realisations: int = 6,
    lines: int = 7,
    half_width: float = 9e-3,
    length: float = 0.5,
    dx: float = 0.2e-3,
    alpha: float = ALPHA,
    coherence_model: str = "remington",
    seed: int = 2,
    speed: float = SPEED,
    f_lo: float = 200.0,
    f_hi: float = 10e3,
    models=MODELS,
    boussinesq_step: int = 5,
    boussinesq_resolution: float = 16.0,
    progress: bool = False,
) -> Fig2Result:
    """Compute the Fig. 2 analogue (module docstring).

    Parameters
    ----------
    realisations : int, default 6
        Number of roughness realisations (the seed had six measured sets).
    lines : int, default 7
        Lateral lines per realisation, odd (a line at y = 0 for the line models), >= 5.
    half_width : float, default 9e-3
        Lines span [-half_width, half_width] [m]; must exceed the contact semi-width
        b = 5.3 mm with room for the contact's spread on rough surfaces.
    length : float, default 0.5
        Period (profile length) [m]; its lowest bin 1/length must lie below the band of
        ``f_lo``.
    dx : float, default 0.2e-3
        Sample spacing [m] (53 samples per contact length).
    alpha : float, default 0.5
        Lateral coherence parameter (:mod:`filters.random_field`), also Remington's alpha.
    coherence_model : str, default "remington"
        Lateral coherence model.
    seed : int, default 2
        Root seed of the realisations.
    speed : float, default 100/3.6
        Train speed [m/s].
    f_lo, f_hi : float, default 200, 10e3
        Band range [Hz].
    models : sequence of str
        Models to run (keys of :data:`filters.models.MODELS`).
    boussinesq_step : int, default 5
        Boussinesq evaluated every this many samples (1 mm: its Nyquist wavelength 2 mm is
        below the 10 kHz band's lower edge, 2.5 mm at 100 km/h).
    boussinesq_resolution : float, default 16
        Boussinesq cells per Hertz semi-axis (Hertz load error ~ 0.075/16^2 = 3e-4).
    progress : bool, default False
        Print one line per model and realisation.

    Returns
    -------
    Fig2Result
    """
    _check_common(lines, 5, half_width, alpha, speed, boussinesq_resolution)
    realisations = _validate.integer("realisations", realisations, 1)
    _validate.positive("length", length)
    _validate.positive("dx", dx)
    _validate.in_range("f_lo", f_lo, 0.0, _validate.positive("f_hi", f_hi))
    boussinesq_step = _validate.integer("boussinesq_step", boussinesq_step, 1)
    scene = Scene(wheel_radius=WHEEL_RADIUS, rail_radius=WHEEL_RADIUS, load=LOAD)
    a = scene.semi_length
    n = int(round(length / dx))
    x = np.arange(n) * dx
    y = np.linspace(-half_width, half_width, lines)
    centre = lines // 2
    centres = bands.band_centres(f_lo, f_hi)
    # The roughness carries the bands that are plotted plus one band beyond each end:
    # shorter wavelengths are filtered by > 30 dB and would only force a finer
    # Boussinesq grid (its cells must resolve the shortest wavelength present).
    lam, lev = load_spectrum("wheel_cast_iron_block")
    keep = (lam >= speed / f_hi * 10**-0.1 * (1 - 1e-9)) & (
        lam <= speed / f_lo * 10**0.1 * (1 + 1e-9)
    )
    rough = random_field.realisations(
        realisations,
        x,
        y,
        spectrum=(lam[keep], lev[keep]),
        alpha=alpha,
        coherence_model=coherence_model,
        seed=seed,
    )
    margin = 12.0 * a  # room for every model's window, widened
    effect = {m: np.empty((realisations, centres.size)) for m in models}
    timings = dict.fromkeys(models, 0.0)
    for i in range(realisations):
        xe, re = random_field.extend_periodic(x, rough[i], margin=margin)
        for name in models:
            step = boussinesq_step if info(name).reference else 1
            pos = x[::step]
            kw = _options(name, alpha, boussinesq_resolution)
            t0 = time.perf_counter()
            q = _equivalent_roughness(name, scene, xe, re, y, pos, kw)
            timings[name] += time.perf_counter() - t0
            eff = _filter_effect(xe, re[:, centre], q, pos, speed, centres)
            effect[name][i] = eff
            if progress:
                print(
                    f"realisation {i + 1}/{realisations} {name}: {time.perf_counter() - t0:.1f} s",
                    flush=True,
                )
    params = dict(
        wheel_radius_m=WHEEL_RADIUS,
        rail_radius_m=WHEEL_RADIUS,
        load_N=LOAD,
        semi_length_m=a,
        approach_m=scene.approach,
        speed_m_per_s=speed,
        spectrum="wheel_cast_iron_block (bands f_lo/1.26 .. f_hi*1.26 only)",
        realisations=realisations,
        lines=lines,
        lateral_m=" ".join(f"{v:.6g}" for v in y),
        length_m=length,
        dx_m=dx,
        alpha=alpha,
        coherence_model=coherence_model,
        seed=seed,
        boussinesq_step=boussinesq_step,
        boussinesq_resolution=boussinesq_resolution,
        question="constant load, q = delta0 - delta",
        average="mean of dB over realisations",
    )
    return Fig2Result(centres, effect, params, timings)


#: Bands [Hz] of the finite-element check (the seed's 2-D/3-D divergence region).
FEM_BANDS_HZ = (2500.0, 3150.0, 4000.0)
#: The model of that check (its columns are ``fem_res<N>_dB``).
FEM = "fem"


def _check_common(lines, min_lines, half_width, alpha, speed, boussinesq_resolution) -> None:
    """Check the arguments :func:`compute` and :func:`compute_fem_bands` share."""
    if _validate.integer("lines", lines, min_lines) % 2 == 0:
        raise ValueError(f"lines must be odd (a line on the centre y = 0), got {lines}")
    _validate.positive("half_width", half_width)
    _validate.positive("alpha", alpha)
    _validate.positive("speed", speed)
    _validate.positive("boussinesq_resolution", boussinesq_resolution)


def compute_fem_bands(
    *,
    bands_hz=FEM_BANDS_HZ,
    wavelengths_per_period: int = 4,
    samples: int = 224,
    position_step: int = 14,
    lines: int = 7,
    half_width: float = 9e-3,
    alpha: float = ALPHA,
    seed: int = 2,
    speed: float = SPEED,
    fem_resolutions=(3.0, 4.0),
    models=MODELS,
    boussinesq_resolution: float = 16.0,
    progress: bool = False,
) -> Fig2Result:
    """Filter effect of every model and of the FE on a short periodic random realisation.

    The realisation has the block-braked wheel spectrum in ``bands_hz`` only (at
    ``speed``), Remington's lateral coherence (``alpha``) across ``lines`` lines on
    [-half_width, half_width] [m], and a period of ``wavelengths_per_period`` times the
    longest band wavelength. Every model answers the constant-load question at the
    wheel positions ``x[::position_step]`` covering one period (16 positions 2.8 mm apart
    by default: their Nyquist wavelength 5.5 mm stays below the 4 kHz band's shortest,
    6.2 mm, at 100 km/h); the filter effect per band is the band level of q minus
    that of the centre line (:func:`filters.bands.filter_effect`).

    Returns
    -------
    Fig2Result
        ``effect`` has one row per model and, for the FE, ``fem_res<N>`` per resolution.
    """
    bands_hz = _validate.finite_array("bands_hz", bands_hz)
    for f in bands_hz:
        _validate.positive("bands_hz", f)
    wavelengths_per_period = _validate.integer("wavelengths_per_period", wavelengths_per_period, 1)
    samples = _validate.integer("samples", samples, 16)
    position_step = _validate.integer("position_step", position_step, 1)
    if samples % position_step:
        raise ValueError(
            f"position_step must divide samples ({samples}) so the positions cover one period "
            f"evenly, got {position_step}"
        )
    _check_common(lines, 3, half_width, alpha, speed, boussinesq_resolution)
    for r in fem_resolutions:
        _validate.positive("fem_resolutions", r)
    scene = Scene(wheel_radius=WHEEL_RADIUS, rail_radius=WHEEL_RADIUS, load=LOAD)
    a = scene.semi_length
    centres = bands.band_centres(min(bands_hz), max(bands_hz))
    lam_bands = speed / centres
    period = wavelengths_per_period * float(lam_bands.max())
    dx = period / samples
    x = np.arange(samples) * dx
    y = np.linspace(-half_width, half_width, lines)
    centre = lines // 2
    lam, lev = load_spectrum("wheel_cast_iron_block")
    # the wavelength bands of the table that overlap the frequency bands at this speed
    lo, hi = lam_bands.min() * 10**-0.05, lam_bands.max() * 10**0.05
    keep = (lam * 10**0.05 > lo) & (lam * 10**-0.05 < hi)
    rough = random_field.realisations(
        1, x, y, spectrum=(lam[keep], lev[keep]), alpha=alpha, seed=seed
    )[0]
    # the period is shorter than the models' windows: tile it (periodic by construction)
    reps = int(np.ceil(12.0 * a / period))
    xe = np.arange(-reps * samples, (reps + 1) * samples) * dx
    re = np.tile(rough, (2 * reps + 1, 1))
    pos = x[::position_step]
    runs = [(m, m, _options(m, alpha, boussinesq_resolution)) for m in models]
    runs += [
        (f"{FEM}_res{r:g}", FEM, cases.run_options(FEM, {"resolution": r}, progress=progress))
        for r in fem_resolutions
    ]
    effect, timings = {}, {}
    for name, model, kw in runs:
        t0 = time.perf_counter()
        q = _equivalent_roughness(model, scene, xe, re, y, pos, kw)
        timings[name] = time.perf_counter() - t0
        eff = _filter_effect(xe, re[:, centre], q, pos, speed, centres)
        effect[name] = eff[None, :]
        if progress:
            print(f"fem bands {name}: {timings[name]:.1f} s", flush=True)
    params = dict(
        wheel_radius_m=WHEEL_RADIUS,
        load_N=LOAD,
        semi_length_m=a,
        speed_m_per_s=speed,
        spectrum="wheel_cast_iron_block, bands " + " ".join(f"{f:g}" for f in centres) + " Hz",
        period_m=period,
        dx_m=dx,
        positions=int(pos.size),
        position_spacing_m=float(position_step * dx),
        lines=lines,
        lateral_m=" ".join(f"{v:.6g}" for v in y),
        alpha=alpha,
        seed=seed,
        fem_resolutions=" ".join(f"{r:g}" for r in fem_resolutions),
        boussinesq_resolution=boussinesq_resolution,
        question="constant load, q = delta0 - delta",
    )
    return Fig2Result(centres, effect, params, timings)


def _write(stem, columns, result: Fig2Result, description, directory, **kw) -> Path:
    return _store.write(
        stem,
        columns,
        description=description,
        parameters=result.parameters,
        directory=directory,
        **kw,
    )


def _read(stem: str, directory: Path, command: str = COMMAND):
    return _store.read(stem, directory=Path(directory), hint=command)


def store_fem_bands(result: Fig2Result, directory: Path = REFERENCE_DIR) -> Path:
    """Write :func:`compute_fem_bands` to ``fem_bands.csv`` with its sidecar
    (:func:`validation.store.write`)."""
    cols = {"frequency_Hz": result.frequency}
    cols.update({f"{m}_dB": eff[0] for m, eff in result.effect.items()})
    return _write(
        "fem_bands",
        cols,
        result,
        "Seed Fig. 2 analogue, finite-element band check: filter effect [dB] per band of "
        "every model and of the FE at two resolutions on a short periodic realisation "
        "(validation.fig2_random.compute_fem_bands)",
        directory,
        statistics={f"time_{k}_s": v for k, v in result.timings.items()},
        wall_time_s=sum(result.timings.values()),
    )


def load_fem_bands(directory: Path = REFERENCE_DIR) -> dict[str, np.ndarray]:
    """Read ``fem_bands``: column name -> values (``frequency_Hz``, ``<model>_dB``)."""
    return _read("fem_bands", directory, f"{COMMAND} fem")[0]


def divergence(
    result: Fig2Result,
    *,
    threshold: float = 1.0,
    model_2d: str = "mattress",
    model_3d: str = "dprs",
) -> dict:
    """Where the mean 2-D and 3-D curves diverge.

    Parameters
    ----------
    result : Fig2Result
        Computed or loaded results.
    threshold : float, default 1.0
        Difference [dB] that counts as divergence.
    model_2d, model_3d : str
        The two models compared.

    Returns
    -------
    dict
        ``first_Hz``: lowest band with |2-D - 3-D| >= threshold (nan if none);
        ``onset_Hz``: lowest band from which |2-D - 3-D| stays >= threshold up to the
        highest band (nan if never); ``max_dB`` and ``max_at_Hz``: largest |difference|
        (signed, 2-D minus 3-D); ``mean_abs_dB``: mean |difference| over all bands;
        ``mean_dB``: mean signed difference (2-D minus 3-D).
    """
    d = result.mean(model_2d) - result.mean(model_3d)
    f = result.frequency
    big = np.abs(d) >= threshold
    onset = np.nan
    for j in range(f.size):
        if big[j:].all():
            onset = float(f[j])
            break
    first = float(f[np.flatnonzero(big)[0]]) if big.any() else np.nan
    k = int(np.argmax(np.abs(d)))
    return dict(
        first_Hz=first,
        onset_Hz=onset,
        max_dB=float(d[k]),
        max_at_Hz=float(f[k]),
        mean_abs_dB=float(np.mean(np.abs(d))),
        mean_dB=float(np.mean(d)),
    )


def sensitivity(*, alphas=(0.1, 0.5, 1.0), line_counts=(7, 13), **kwargs) -> list[dict]:
    """2-D versus 3-D divergence for other lateral coherences and line spacings.

    Runs only the mattress and the DPRS (cheap) for every alpha and number of lines
    (the same span +-9 mm, so 13 lines halve the spacing to 1.5 mm), otherwise as
    :func:`compute` (``kwargs`` are passed on).

    Returns
    -------
    list of dict
        One row per case: alpha, lines, spacing_m and the :func:`divergence` figures.
    """
    rows = []
    for alpha in alphas:
        for nl in line_counts:
            res = compute(alpha=alpha, lines=nl, models=("mattress", "dprs"), **kwargs)
            span = 2 * kwargs.get("half_width", 9e-3)
            rows.append(dict(alpha=alpha, lines=nl, spacing_m=span / (nl - 1), **divergence(res)))
    return rows


def store_sensitivity(
    rows: list[dict], directory: Path = REFERENCE_DIR, *, wall_time_s: float = 0.0
) -> Path:
    """Write :func:`sensitivity` rows to ``sensitivity.csv`` with its sidecar."""
    return _store.write(
        "sensitivity",
        {k: np.array([r[k] for r in rows], dtype=float) for k in rows[0]},
        description="2-D mattress vs 3-D DPRS divergence (threshold 1 dB) for other lateral "
        "coherences alpha and line spacings; otherwise as the Fig. 2 analogue "
        "(validation.fig2_random.sensitivity)",
        parameters={"alphas": sorted({r["alpha"] for r in rows}), "threshold_dB": 1.0},
        wall_time_s=wall_time_s,
        directory=directory,
    )


def load_sensitivity(directory: Path = REFERENCE_DIR) -> dict[str, np.ndarray]:
    """Read ``sensitivity``: column name -> values (one row per case)."""
    return _read("sensitivity", directory)[0]


def store(result: Fig2Result, directory: Path = REFERENCE_DIR) -> list[Path]:
    """Write one table per model (``<model>.csv``: every realisation and the mean) and
    ``summary.csv`` (the means and the 2-D/3-D difference), each with its sidecar.

    Returns
    -------
    list of Path
        The CSV files written.
    """
    written = []
    for name, eff in result.effect.items():
        cols = {"frequency_Hz": result.frequency}
        cols.update({f"realisation_{i + 1}_dB": row for i, row in enumerate(eff)})
        cols["mean_dB"] = eff.mean(axis=0)
        written.append(
            _write(
                name,
                cols,
                result,
                f"Seed Fig. 2 analogue: filter effect [dB] of random block-braked wheel "
                f"roughness, model {name} (validation.fig2_random.compute)",
                directory,
                wall_time_s=result.timings.get(name, 0.0),
            )
        )
    if {"mattress", "dprs"} <= set(result.effect):
        cols = {"frequency_Hz": result.frequency}
        cols.update({f"{m}_mean_dB": result.mean(m) for m in result.effect})
        cols["mattress_minus_dprs_dB"] = result.mean("mattress") - result.mean("dprs")
        written.append(
            _write(
                "summary",
                cols,
                result,
                "Seed Fig. 2 analogue: mean filter effect [dB] per model and the 2-D "
                "mattress minus 3-D DPRS difference (validation.fig2_random.compute)",
                directory,
                statistics={f"divergence_{k}": v for k, v in divergence(result).items()},
                wall_time_s=sum(result.timings.values()),
            )
        )
    return written


def load(directory: Path = REFERENCE_DIR, models=MODELS) -> Fig2Result:
    """Read stored results back (the models whose files exist)."""
    directory = Path(directory)
    effect, freq, params, timings, prov = {}, None, {}, {}, {}
    for name in models:
        if _store.status(name, directory=directory) == "missing":
            continue
        cols, meta = _read(name, directory)
        freq = cols["frequency_Hz"]
        effect[name] = np.array([v for k, v in cols.items() if k.startswith("realisation_")])
        params, prov = meta["parameters"], meta["provenance"]
        timings[name] = meta["wall_time_s"]
    if not effect:
        raise FileNotFoundError(f"no Fig. 2 results in {directory}: run {COMMAND}")
    return Fig2Result(freq, effect, params, timings, prov)


def load_summary(directory: Path = REFERENCE_DIR) -> tuple[dict[str, np.ndarray], dict]:
    """Read ``summary``: (column name -> values, divergence figures of :func:`divergence`)."""
    cols, meta = _read("summary", directory)
    div = {
        k.removeprefix("divergence_"): v
        for k, v in meta["statistics"].items()
        if k.startswith("divergence_")
    }
    return cols, div


def main(argv=None) -> int:
    """Recompute and store (``python -m validation.fig2_random [--out DIR]``, default
    :data:`REFERENCE_DIR`); with the argument ``fem`` only the finite-element band check
    (:func:`compute_fem_bands`)."""
    from ._main import output_dir, parser

    p = parser("validation.fig2_random", __doc__, out=REFERENCE_DIR)
    p.add_argument(
        "part",
        nargs="?",
        choices=["fem"],
        help="fem: only the finite-element band check (default: everything else)",
    )
    args = p.parse_args(argv)
    out = output_dir(p, args.out)
    if args.part == "fem":
        res = compute_fem_bands(progress=True)
        print("wrote", store_fem_bands(res, out))
        for name, eff in res.effect.items():
            print(f"{name:12s}", np.round(eff[0], 2), f"{res.timings[name]:.1f} s")
        return 0
    result = compute(progress=True)
    for path in store(result, out):
        print("wrote", path)
    print("divergence:", divergence(result))
    print("timings [s]:", {k: round(v, 2) for k, v in result.timings.items()})
    t0 = time.perf_counter()
    rows = sensitivity()
    print("wrote", store_sensitivity(rows, out, wall_time_s=time.perf_counter() - t0))
    for r in rows:
        print({k: round(v, 3) for k, v in r.items()})
    print("the figure is drawn by 'contact-filters report' (section: Fig. 2 analogue)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
