"""Speed against accuracy: every model at several resolutions (issue 5, item 4).

For each model and resolution setting the cosine filter effect at curvature ratio 10
(seed Fig. 6 conditions: delta0 = 40 um, f_ND over the bands 0.1 ... 5) is computed
through the shared interface and compared with the stored converged reference of
``fig6_cr10`` (:func:`validation.compare.reference_for`): max and RMS band error [dB];
the smooth-Hertz load error at the Hertz approach [%]; and the wall time per wheel
position [s]. Settings:

- sampled line models (mattress, window): profile samples per contact length 2a
  (with samples per wavelength = that / 5, at least 8);
- Remington: the same sampling (its transfer function is exact; only the FFT
  application depends on it);
- Boussinesq: cells per Hertz semi-axis (``resolution``);
- FE: elements per contact semi-length (``resolution``), when requested live (slow);
  by default its rows come from the stored ``fig6_cr10`` finite-element levels (coarse,
  fine; not the finer level, run in two bands only), over the bands they cover (f_ND
  0.1 ... 1.25), with the wall time per position the generation recorded (two
  generations sharing the two cores).

By default every registered model with settings here runs live when its registry cost
per position is at most :data:`LIVE_COST_S`, and the dearer ones (the finite elements)
give their stored rows.

The reference is the first stored that covers every band (``complete=True``: the
Boussinesq solver at its fine level, itself checked against the finite elements where they
are stored, ``validation/test_reference.py``).

``run()`` returns the table and ``store_results()`` writes it to
``validation/reference/speed_accuracy.csv`` (with provenance); the report draws the chart
(:func:`reports.figures.plot_speed_accuracy`).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from filters import analysis, bands, roughness
from filters.models import get_model, info, names

from . import cases, compare, store

__all__ = ["SETTINGS", "LIVE_COST_S", "run", "store_results", "load", "STEM"]

STEM = "speed_accuracy"
#: Stored numeric columns, in order.
COLUMNS = (
    "model_index",
    "setting_index",
    "max_error_dB",
    "rms_error_dB",
    "hertz_load_error_pct",
    "seconds_per_position",
)

#: model -> list of (setting label, profile samples per 2a, model options)
SETTINGS: dict[str, list[tuple[str, int, dict]]] = {
    "window": [(f"{n} samples/2a", n, {}) for n in (20, 40, 80, 160)],
    "mattress": [(f"{n} samples/2a", n, {}) for n in (20, 40, 80, 160, 320)],
    "remington": [(f"{n} samples/2a", n, {}) for n in (20, 40, 80, 160)],
    "boussinesq": [(f"resolution {r:g}", 160, {"resolution": r}) for r in (4.0, 8.0, 16.0, 32.0)],
    "fem": [(f"resolution {r:g}", 160, {"resolution": r}) for r in (3.0, 5.0, 8.0)],
}
#: Largest registry cost per wheel position [s] of a model run live by default.
LIVE_COST_S = 1.0


#: f_ND samples: one log-equal step per band edge set (bands 0.1 ... 5), 3 per band.
def _f_nd() -> np.ndarray:
    return cases.fig6_f_nd()


def _hertz_load_error(model: str, n: int, options: dict) -> float:
    s = cases.S40
    dx = 2 * s.semi_length / n
    m = math.ceil(8 * s.semi_length / dx)
    x = np.arange(-m, m + 1) * dx
    options = cases.run_options(model, options)
    f = get_model(model).blocked_force(s, x, np.zeros_like(x), positions=[0.0], **options)
    return float(f[0] / s.load - 1)


def _filter_effect(model: str, n: int, options: dict) -> tuple[np.ndarray, float, int]:
    s = cases.S40
    mod = get_model(model)
    options = cases.run_options(model, options)
    f = _f_nd()
    h = np.empty_like(f)
    t = 0.0
    for i, fi in enumerate(np.concatenate([f[:1], f])):  # the first solve warms caches
        i -= 1
        lam = 2 * s.semi_length / fi
        amp = roughness.amplitude_for_curvature_ratio(
            wavelength=lam, curvature_ratio=10.0, wheel_radius=s.wheel_radius
        )
        x, r = analysis.cosine_profile(
            s,
            wavelength=lam,
            amplitude=amp,
            samples_per_contact=n,
            samples_per_wavelength=max(8, n // 5),
        )
        t0 = time.perf_counter()
        q = mod.equivalent_roughness(s, x, r, positions=[0.0, lam / 2], **options)
        if i >= 0:
            t += time.perf_counter() - t0
            h[i] = (q[0] - q[1]) / (2 * amp)
    return h, t, 2 * f.size


def _stored_rows(model: str, lref: np.ndarray, centres: np.ndarray, directory: Path):
    """Rows of ``model`` from its stored fig6_cr10 levels: (label, max, rms, Hertz %, s/pos)."""
    rows = []
    for level, opts in cases.LEVELS[model].items():
        if not compare.available("fig6_cr10", model, level, directory=directory):
            continue
        if cases.CASES["fig6_cr10"].partial_level(model, level):
            continue  # a level run only in a few bands (FE finer): no row of its own
        cols, meta = cases.load("fig6_cr10", model, level, directory=directory)
        c, lv = compare.fig6_levels(cols)
        keep = np.isin(np.round(centres, 9), np.round(c, 9))
        err = lv - lref[keep]
        try:
            he = compare.hertz_errors(model, level, directory=directory)
            hz = 100 * float(he["load_error"][0])
        except (store.ReferenceDataError, FileNotFoundError):
            hz = np.nan
        label = ", ".join(f"{k} {v:g}" for k, v in opts.items())
        rows.append(
            (
                f"{model}: {label} (stored, bands to {c[-1]:.3g})",
                float(np.max(np.abs(err))),
                float(np.sqrt(np.mean(err**2))),
                hz,
                float(np.mean(cols["wall_time_s"])) / 2,
            )
        )
    return sorted(rows, key=lambda row: row[-1])  # cheapest first, as the live settings


def _live(model: str) -> bool:
    return info(model).cost <= LIVE_COST_S


def run(
    models=None,
    *,
    stored=None,
    directory: Path = store.REFERENCE_DIR,
    progress: bool = True,
) -> dict[str, np.ndarray]:
    """Compute the speed-accuracy table for ``models`` (see the module docstring).

    ``models`` (run live) default to the registered models of :data:`SETTINGS` whose
    cost is at most :data:`LIVE_COST_S`; ``stored`` (rows from their stored levels) to
    the dearer registered ones.

    Returns
    -------
    dict
        Columns: ``model_index`` (index into ``models``), ``setting_index``,
        ``max_error_dB``, ``rms_error_dB``, ``hertz_load_error_pct``,
        ``seconds_per_position``; plus ``labels`` (list of "model: setting") and
        ``reference`` ("model/level").
    """
    if models is None:
        models = tuple(m for m in names() if m in SETTINGS and _live(m))
    if stored is None:
        stored = tuple(m for m in names() if not _live(m))
    ref = compare.reference_for("fig6_cr10", directory=directory, complete=True)
    rcols, _ = cases.load("fig6_cr10", *ref, directory=directory)
    centres = bands.band_centres(0.1, 5.0)
    _, lref = bands.smooth_filter(rcols["f_nd"], rcols["H"], centres=centres)
    out = {k: [] for k in COLUMNS}
    labels = []
    from tqdm import tqdm

    total = sum(len(SETTINGS[m]) for m in models)
    with tqdm(total=total, desc="speed-accuracy", file=sys.stderr, disable=not progress) as bar:
        for mi, model in enumerate(models):
            for si, (label, n, opts) in enumerate(SETTINGS[model]):
                h, t, npos = _filter_effect(model, n, opts)
                _, lv = bands.smooth_filter(_f_nd(), h, centres=centres)
                err = lv - lref
                out["model_index"].append(mi)
                out["setting_index"].append(si)
                out["max_error_dB"].append(float(np.max(np.abs(err))))
                out["rms_error_dB"].append(float(np.sqrt(np.mean(err**2))))
                out["hertz_load_error_pct"].append(100 * _hertz_load_error(model, n, opts))
                out["seconds_per_position"].append(t / npos)
                labels.append(f"{model}: {label}")
                bar.update()
    all_models = list(models)
    for model in stored:
        if model in all_models or model == ref[0]:
            continue
        rows = _stored_rows(model, lref, centres, Path(directory))
        if not rows:
            continue
        mi = len(all_models)
        all_models.append(model)
        for si, (label, mx, rms, hz, t) in enumerate(rows):
            out["model_index"].append(mi)
            out["setting_index"].append(si)
            out["max_error_dB"].append(mx)
            out["rms_error_dB"].append(rms)
            out["hertz_load_error_pct"].append(hz)
            out["seconds_per_position"].append(t)
            labels.append(label)
    res = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    res["labels"] = labels
    res["reference"] = "/".join(ref)
    res["models"] = all_models
    return res


def store_results(
    res: dict, *, directory: Path = store.REFERENCE_DIR, wall_time_s: float = 0.0
) -> Path:
    """Write the table of :func:`run` to ``speed_accuracy.csv`` (provenance sidecar)."""
    cols = {k: res[k] for k in COLUMNS}
    return store.write(
        STEM,
        cols,
        description="speed against accuracy, cosine CR 10 "
        f"filter effect against {res['reference']}",
        parameters={
            "models": res["models"],
            "labels": res["labels"],
            "reference": res["reference"],
            "settings": {
                m: [
                    lab
                    for lab, mi in zip(res["labels"], res["model_index"], strict=True)
                    if int(mi) == i
                ]
                for i, m in enumerate(res["models"])
            },
        },
        wall_time_s=wall_time_s,
        directory=directory,
    )


def load(*, directory: Path = store.REFERENCE_DIR) -> dict:
    """Read the stored table back in the form :func:`run` returns."""
    cols, meta = store.read(STEM, directory=directory)
    res = dict(cols)
    res["labels"] = meta["parameters"]["labels"]
    res["models"] = meta["parameters"]["models"]
    res["reference"] = meta["parameters"]["reference"]
    return res


if __name__ == "__main__":
    t0 = time.perf_counter()
    res = run()
    print(store_results(res, wall_time_s=time.perf_counter() - t0))
    for lab, e, r, h, t in zip(
        res["labels"],
        res["max_error_dB"],
        res["rms_error_dB"],
        res["hertz_load_error_pct"],
        res["seconds_per_position"],
        strict=True,
    ):
        print(f"{lab:32s} max {e:7.3f} dB  rms {r:7.3f} dB  Hertz {h:+8.4f} %  {t:.2e} s/pos")
    print("the chart is drawn by 'contact-filters report' (section: Speed against accuracy)")
