"""Speed against accuracy, per case: every model at several resolutions (issue 13, item 5).

For each case of :data:`CASES` (the seed's Fig. 6 cosine at curvature ratio 10, 1 and
0.3, the dipped joint at 50 kN, the Fig. 5 load against amplitude) every model runs at
several settings and is compared with the case's reference as stored
(:func:`validation.compare.case_reference`: the finite elements wherever they are stored
and converged, the Boussinesq solver only in the declared gaps):

- a cosine case: the largest and the RMS one-third-octave band error [dB] of the filter
  effect, and the largest |q - q_ref| / A [%];
- the dipped joint: the band errors [dB] of the whole profile and the largest
  |q - q_ref| [um] over its positions;
- Fig. 5: the largest |F / F_ref - 1| [%] of the blocked force on crest and trough;

and the wall time per wheel position [s]. Settings come from each model's typed options
(:func:`filters.models.options`), with no model named here:

- a model with a numeric ``resolution`` option: 1/8, 1/4, 1/2 and 1 times its default (the
  Boussinesq solver: 4, 8, 16, 32 cells per Hertz semi-axis), on profiles of 160
  samples per contact length 2a;
- any other model: profile samples per contact length 2a, :data:`SAMPLES_PER_CONTACT`
  (cosines: at least 8 samples per wavelength, 1/5 of that number).

The models whose registry cost per position is at most :data:`LIVE_COST_S` run live;
the dearer ones (the finite elements) give their stored levels, each judged against the
finest level stored above it (:func:`validation.compare.level_reference`: its own
convergence), with the wall time per position the generation recorded. A model's
one-time set-up per process (:func:`filters.models.prepare`: the elastic line's
coefficient tables) is done before its timing and any extension of it during a timed
call is taken out (:func:`filters.models.setup_seconds`), as in the reference
generation. The chart
(:func:`reports.figures.plot_speed_accuracy`, one panel per case) shows where each fast
model stops being good enough: its error stops falling with resolution at the model's
own error, above or below the tolerances :data:`TOLERANCES`.

``run()`` returns the table and ``store_results()`` writes it to
``validation/reference/speed_accuracy.csv`` (with provenance); ``python -m
validation.speed_accuracy`` does both (a few minutes).
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

from filters import analysis, roughness
from filters.errors import ContactFilterError
from filters.models import get_model, info, names, prepare, timed

from . import cases, compare, store

__all__ = [
    "CASES",
    "COLUMNS",
    "LIVE_COST_S",
    "METRICS",
    "SAMPLES_PER_CONTACT",
    "STEM",
    "TOLERANCES",
    "EXTRA_PANELS",
    "panels",
    "settings",
    "run",
    "store_results",
    "load",
    "verdicts",
]

STEM = "speed_accuracy"
#: The cases of the chart, in panel order.
CASES: tuple[str, ...] = (
    "fig6_cr10",
    "fig6_cr1",
    "fig6_cr0p3",
    "dipped_50kN",
    "fig5_load_amplitude",
)
#: Stored numeric columns, in order.
COLUMNS = (
    "case_index",
    "model_index",
    "setting_index",
    "max_error_dB",
    "rms_error_dB",
    "max_q_error_um",
    "q_error_of_amplitude_pct",
    "max_force_error_pct",
    "hertz_load_error_pct",
    "seconds_per_position",
)
#: The error each case kind is judged by on the chart: (column, axis label).
METRICS: dict[str, tuple[str, str]] = {
    "cosine": ("max_error_dB", "max one-third-octave band error [dB]"),
    "profile": ("max_error_dB", "max one-third-octave band error [dB]"),
    "amplitude": ("max_force_error_pct", "max |F/F_ref - 1| [%]"),
}
#: Tolerances drawn on the chart and used by :func:`verdicts`, per metric column: band
#: errors 1 dB (the stability map's "ok") and 3 dB (the seed's claim for the mattress,
#: section 5.1); the Fig. 5 force 1 % and 5 % (the seed's "quite similar", 5.1).
TOLERANCES: dict[str, tuple[float, ...]] = {
    "max_error_dB": (1.0, 3.0),
    "max_force_error_pct": (1.0, 5.0),
}
#: Further panels of a case kind beyond its :data:`METRICS` one (the dipped joint's q
#: error, which the finite-element levels have at their positions) with their lines: 3 um
#: is the tolerance the reference itself meets (0.1 % of the depth h,
#: ``validation/test_reference.py``).
EXTRA_PANELS: dict[str, tuple[tuple[str, str, tuple[float, ...]], ...]] = {
    "profile": (("max_q_error_um", "max |q - q_ref| [um]", (3.0,)),),
}
#: Profile samples per contact length 2a of the settings of a model without a
#: ``resolution`` option.
SAMPLES_PER_CONTACT = (20, 40, 80, 160, 320)
#: Fractions of the default ``resolution`` of the settings of a model that has one.
RESOLUTION_FRACTIONS = (0.125, 0.25, 0.5, 1.0)
#: Largest registry cost per wheel position [s] of a model run live.
LIVE_COST_S = 1.0


def settings(model: str) -> list[tuple[str, int, dict]]:
    """(label, profile samples per 2a, model options) of each setting of ``model``, from
    its typed options record (module docstring).

    >>> [s[0] for s in settings("boussinesq")]
    ['resolution 4', 'resolution 8', 'resolution 16', 'resolution 32']
    >>> [s[0] for s in settings("elastic_line")]  # resolution >= 4 (its Options)
    ['resolution 4', 'resolution 8']
    >>> settings("window")[0]
    ('20 samples/2a', 20, {})
    """
    opts = get_model(model).Options()
    res = getattr(opts, "resolution", None) if dataclasses.is_dataclass(opts) else None
    if isinstance(res, int | float) and not isinstance(res, bool) and res > 0:
        return [
            (f"resolution {f * res:g}", 160, {"resolution": f * res})
            for f in RESOLUTION_FRACTIONS
            if _accepted(opts, f * res)
        ]
    return [(f"{n} samples/2a", n, {}) for n in SAMPLES_PER_CONTACT]


def _accepted(opts, resolution: float) -> bool:
    """True when the model's options record takes ``resolution`` (a fraction of the
    default below the model's allowed range is left out, not run)."""
    try:
        dataclasses.replace(opts, resolution=resolution)
    except ValueError:
        return False
    return True


def _live(model: str) -> bool:
    return info(model).cost <= LIVE_COST_S


def _hertz_load_error(model: str, n: int, options: dict) -> float:
    """Relative error of the blocked force at the Hertz approach on a smooth rail [-]."""
    s = cases.S40
    dx = 2 * s.semi_length / n
    m = math.ceil(8 * s.semi_length / dx)
    x = np.arange(-m, m + 1) * dx
    f = get_model(model).blocked_force(s, x, np.zeros_like(x), positions=[0.0], **options)
    return float(f[0] / s.load - 1)


def _cosine(case: str, model: str, n: int, options: dict, ref) -> dict:
    """A cosine case at one setting: band errors against ``ref`` and |q - q_ref| / A."""
    c = cases.CASES[case]
    s, cr = c.scene, float(c.parameters["curvature_ratio"])
    mod = get_model(model)
    prepare(model, s, options)
    f = ref.points
    crest, trough, amp = np.empty_like(f), np.empty_like(f), np.empty_like(f)
    t = 0.0
    for i, fi in enumerate(np.concatenate([f[:1], f])):  # the first solve warms caches
        lam = 2 * s.semi_length / fi
        a = roughness.amplitude_for_curvature_ratio(
            wavelength=lam, curvature_ratio=cr, wheel_radius=s.wheel_radius
        )
        x, r = analysis.cosine_profile(
            s,
            wavelength=lam,
            amplitude=a,
            samples_per_contact=n,
            samples_per_wavelength=max(8, n // 5),
        )
        q, dt, _ = timed(
            model, mod.equivalent_roughness, s, x, r, positions=[0.0, lam / 2], **options
        )
        if i > 0:
            t += dt
            crest[i - 1], trough[i - 1], amp[i - 1] = q[0], q[1], a
    cols = {"f_nd": f, "q_crest_m": crest, "q_trough_m": trough, "H": (crest - trough) / (2 * amp)}
    cols["amplitude_m"] = amp
    return {**_band_errors(case, cols, ref), "seconds_per_position": t / (2 * f.size)}


def _band_errors(case: str, cols: dict, ref) -> dict:
    """Band and q errors of a cosine curve ``cols`` (at the reference's points) against
    the reference."""
    _, members = compare._band_members(case, ref.points)
    lm = np.array(
        [compare._band_level(cols, fs, c) for c, fs in zip(ref.centres, members, strict=True)]
    )
    err = lm - ref.levels
    err = err[np.isfinite(err)]
    has = ref.point_sources != ""
    dq = np.maximum(
        np.abs(cols["q_crest_m"] - ref.columns["q_crest_m"]),
        np.abs(cols["q_trough_m"] - ref.columns["q_trough_m"]),
    )[has]
    return {
        "max_error_dB": float(np.max(np.abs(err))) if err.size else np.nan,
        "rms_error_dB": float(np.sqrt(np.mean(err**2))) if err.size else np.nan,
        "q_error_of_amplitude_pct": float(100 * np.max(dq / ref.columns["amplitude_m"][has])),
    }


def _profile(case: str, model: str, n: int, options: dict, ref) -> dict:
    """The dipped joint (seed Eq. 16 with the case's depth and half-length) sampled at
    ``n`` samples per 2a, q at the reference's positions: band and q errors."""
    c = cases.CASES[case]
    s = c.scene
    a = s.semi_length
    dx = 2 * a / n
    m = math.ceil((float(np.max(np.abs(ref.points))) + 12 * a) / dx)
    x = np.arange(-m, m + 1) * dx
    r = roughness.dipped_joint(
        x, depth=c.parameters["depth_m"], half_length=c.parameters["half_length_m"]
    )
    mod = get_model(model)
    prepare(model, s, options)
    mod.equivalent_roughness(s, x, r, positions=ref.points[:1], **options)  # warm caches
    q, t, _ = timed(model, mod.equivalent_roughness, s, x, r, positions=ref.points, **options)
    q = np.asarray(q)
    cols = {"x_c_m": ref.points, "r_m": ref.columns["r_m"], "q_m": q}
    _, lm = compare._profile_levels(case, cols)
    err = lm - ref.levels if lm.size == ref.levels.size else np.empty(0)
    err = err[np.isfinite(err)]
    return {
        "max_error_dB": float(np.max(np.abs(err))) if err.size else np.nan,
        "rms_error_dB": float(np.sqrt(np.mean(err**2))) if err.size else np.nan,
        "max_q_error_um": 1e6 * float(np.max(np.abs(q - ref.columns["q_m"]))),
        "seconds_per_position": t / ref.points.size,
    }


def _amplitude(case: str, model: str, n: int, options: dict, ref) -> dict:
    """The Fig. 5 blocked force on crest and trough at each amplitude: force error."""
    c = cases.CASES[case]
    s, lam = c.scene, float(c.parameters["wavelength_m"])
    mod = get_model(model)
    prepare(model, s, options)
    err = []
    t = 0.0
    for i, amp in enumerate(np.concatenate([ref.points[:1], ref.points])):
        x, r = analysis.cosine_profile(s, wavelength=lam, amplitude=amp, samples_per_contact=n)
        f, dt, _ = timed(model, mod.blocked_force, s, x, r, positions=[0.0, lam / 2], **options)
        if i > 0:
            t += dt
            j = i - 1
            err += [f[0] / ref.columns["F_crest_N"][j] - 1, f[1] / ref.columns["F_trough_N"][j] - 1]
    return {
        "max_force_error_pct": 100 * float(np.max(np.abs(err))),
        "seconds_per_position": t / (2 * ref.points.size),
    }


_RUNNERS = {"cosine": _cosine, "profile": _profile, "amplitude": _amplitude}


def _stored_rows(case: str, model: str, directory: Path) -> list[dict]:
    """Rows of ``model``'s stored levels of ``case``, each against the finest level
    stored above it (none for the finest), cheapest first."""
    rows = []
    for row in compare.case_rows(case, directory=directory):
        if row["model"] != model:
            continue
        opts = cases.level_options(case, model, row["level"])
        label = ", ".join(f"{k} {v:g}" for k, v in opts.items()) or row["level"]
        rows.append(
            {
                "label": f"{model}: {label} (stored {row['level']}, against {row['reference']})",
                "max_error_dB": row["max_dB"],
                "rms_error_dB": row["rms_dB"],
                "max_q_error_um": row["max_q_error_um"],
                "q_error_of_amplitude_pct": row["q_error_of_amplitude_pct"],
                "max_force_error_pct": row["force_error_pct"],
                "seconds_per_position": row["seconds_per_position"],
            }
        )
    return sorted(rows, key=lambda r: r["seconds_per_position"])


def run(
    models=None,
    *,
    stored=None,
    case_names=CASES,
    directory: Path = store.REFERENCE_DIR,
    progress: bool = True,
) -> dict:
    """Compute the speed-accuracy table (module docstring).

    Parameters
    ----------
    models : sequence of str, optional
        Models run live (default: every registered model whose cost per position is at
        most :data:`LIVE_COST_S`).
    stored : sequence of str, optional
        Models whose stored levels give their rows (default: the dearer ones).
    case_names : sequence of str
        Cases (each with a stored reference).
    directory : path
        Stored reference data.
    progress : bool
        tqdm progress bar on stderr.

    Returns
    -------
    dict
        The columns of :data:`COLUMNS` (one entry per row); ``labels`` ("model: setting"
        per row), ``errors`` (the exception of a setting that raised, else ""), ``cases``,
        ``kinds``, ``models`` and ``references`` (per case, the references used).
    """
    if models is None:
        models = tuple(m for m in names() if _live(m))
    if stored is None:
        stored = tuple(m for m in names() if not _live(m))
    all_models = list(dict.fromkeys([*models, *stored]))
    refs = {c: compare.case_reference(c, directory=directory) for c in case_names}
    out: dict = {k: [] for k in COLUMNS}
    labels, errors = [], []
    hertz = {
        (m, i): 100 * _hertz_load_error(m, n, cases.run_options(m, o))
        for m in models
        for i, (_, n, o) in enumerate(settings(m))
    }
    from tqdm import tqdm

    total = len(case_names) * sum(len(settings(m)) for m in models)
    bar = tqdm(total=total, desc="speed-accuracy", file=sys.stderr, disable=not progress)

    def add(ci, mi, si, label, values, error=""):
        for k in COLUMNS[3:]:
            out[k].append(float(values.get(k, np.nan)))
        out["case_index"].append(ci)
        out["model_index"].append(mi)
        out["setting_index"].append(si)
        labels.append(label)
        errors.append(error)

    for ci, case in enumerate(case_names):
        ref = refs[case]
        runner = _RUNNERS[ref.kind]
        for model in models:
            mi = all_models.index(model)
            for si, (label, n, opts) in enumerate(settings(model)):
                try:
                    values = runner(case, model, n, cases.run_options(model, opts), ref)
                    err = ""
                except ContactFilterError as exc:  # the model's own domain check
                    values, err = {}, f"{type(exc).__name__}: {exc}"
                values["hertz_load_error_pct"] = hertz[(model, si)]
                add(ci, mi, si, f"{model}: {label}", values, err)
                bar.update()
        for model in stored:
            mi = all_models.index(model)
            for si, row in enumerate(_stored_rows(case, model, Path(directory))):
                add(ci, mi, si, row.pop("label"), row)
    bar.close()
    res = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    res.update(
        labels=labels,
        errors=errors,
        cases=list(case_names),
        kinds=[refs[c].kind for c in case_names],
        models=all_models,
        references={c: refs[c].summary for c in case_names},
    )
    return res


def store_results(
    res: dict, *, directory: Path = store.REFERENCE_DIR, wall_time_s: float = 0.0
) -> Path:
    """Write the table of :func:`run` to ``speed_accuracy.csv`` (provenance sidecar).

    Long layout, finite values only: one line per (row, metric) that has a value
    (``row_index``, ``metric_index``, ``value``); the rows (case, model, setting, label,
    error) and the metric names are in the sidecar's parameters. :func:`load` rebuilds
    the table of :func:`run` (NaN where a metric does not apply). The sidecar's
    ``sources`` are the code that computes the table (the import closure of this module
    and of every model's, :func:`validation.store.code_version`), so
    :func:`validation.store.status` says ``"outdated"`` once that code changed."""
    metrics = list(COLUMNS[3:])
    n = len(res["labels"])
    ri, mi, val = [], [], []
    for i in range(n):
        for j, m in enumerate(metrics):
            v = float(res[m][i])
            if np.isfinite(v):
                ri.append(i)
                mi.append(j)
                val.append(v)
    rows = [
        {
            "case_index": int(res["case_index"][i]),
            "model_index": int(res["model_index"][i]),
            "setting_index": int(res["setting_index"][i]),
            "label": res["labels"][i],
            "error": res["errors"][i],
        }
        for i in range(n)
    ]
    return store.write(
        STEM,
        {"row_index": np.array(ri), "metric_index": np.array(mi), "value": np.array(val)},
        description="speed against accuracy per case, every model at several settings "
        "against the case's reference (validation.speed_accuracy); long layout: row, metric, "
        "value",
        parameters={
            "metrics": metrics,
            "rows": rows,
            **{k: res[k] for k in ("cases", "kinds", "models", "references")},
        },
        wall_time_s=wall_time_s,
        directory=directory,
        sources=list(
            store.code_version(
                ["validation.speed_accuracy", *(info(m).module for m in res["models"])]
            )["files"]
        ),
    )


def load(*, directory: Path = store.REFERENCE_DIR) -> dict:
    """Read the stored table back in the form :func:`run` returns."""
    cols, meta = store.read(STEM, directory=directory, hint="python -m validation.speed_accuracy")
    p = meta["parameters"]
    if "rows" not in p:
        raise store.ReferenceDataError(
            f"{STEM} predates the per-case layout: run 'python -m validation.speed_accuracy'"
        )
    n = len(p["rows"])
    res: dict = {k: np.array([r[k] for r in p["rows"]], dtype=float) for k in COLUMNS[:3]}
    for m in p["metrics"]:
        res[m] = np.full(n, np.nan)
    for i, j, v in zip(cols["row_index"], cols["metric_index"], cols["value"], strict=True):
        res[p["metrics"][int(j)]][int(i)] = v
    res["labels"] = [r["label"] for r in p["rows"]]
    res["errors"] = [r["error"] for r in p["rows"]]
    for k in ("cases", "kinds", "models", "references"):
        res[k] = p[k]
    return res


def panels(res: dict) -> list[tuple[str, str, str, tuple[float, ...]]]:
    """The chart's panels of a :func:`run` table: (case, metric column, axis label,
    tolerance lines) per case, then the :data:`EXTRA_PANELS` of its kind."""
    out = []
    for case, k in zip(res["cases"], res["kinds"], strict=True):
        metric, label = METRICS[k]
        out.append((case, metric, label, TOLERANCES.get(metric, ())))
        out += [(case, *extra) for extra in EXTRA_PANELS.get(k, ())]
    return out


def verdicts(res: dict) -> list[dict]:
    """Where each model stops being good enough, per case of a :func:`run` table.

    Returns
    -------
    list of dict
        One per case: ``case``, ``metric`` (column), ``best`` (model -> its error at its
        finest setting that has one: the model's own error once it no longer falls with
        resolution), ``setting`` (model -> the label of that setting), and per tolerance
        of :data:`TOLERANCES` ``within`` (tolerance -> the cheapest row meeting it, the
        model of least registry cost at its coarsest such setting: (label, error,
        measured seconds per position), or None).
    """
    out = []
    for ci, case in enumerate(res["cases"]):
        metric = METRICS[res["kinds"][ci]][0]
        sel = np.flatnonzero(res["case_index"] == ci)
        err = res[metric][sel]
        best, setting = {}, {}
        for mi, model in enumerate(res["models"]):
            rows = sel[(res["model_index"][sel] == mi) & np.isfinite(res[metric][sel])]
            if rows.size:  # the finest setting with an error: the model's own error
                k = rows[np.argmax(res["setting_index"][rows])]
                best[model], setting[model] = float(res[metric][k]), res["labels"][k]
        within = {}
        for tol in TOLERANCES[metric]:
            ok = sel[np.isfinite(err) & (err <= tol)]
            if ok.size:
                # cheapest: the model of least registry cost, at its coarsest such setting
                # (measured times of sub-millisecond solves are noise)
                k = min(
                    ok,
                    key=lambda i: (
                        info(res["models"][int(res["model_index"][i])]).cost,
                        res["setting_index"][i],
                    ),
                )
                within[tol] = (
                    res["labels"][k],
                    float(res[metric][k]),
                    float(res["seconds_per_position"][k]),
                )
            else:
                within[tol] = None
        out.append(
            {"case": case, "metric": metric, "best": best, "setting": setting, "within": within}
        )
    return out


def main(argv=None) -> int:
    """``python -m validation.speed_accuracy [--out DIR]``: compute the table against the
    stored references, write it to ``DIR`` (default the stored data folder) and print it."""
    from ._main import output_dir, parser

    p = parser("validation.speed_accuracy", __doc__, out=store.REFERENCE_DIR)
    out = output_dir(p, p.parse_args(argv).out)
    t0 = time.perf_counter()
    res = run()
    print(store_results(res, wall_time_s=time.perf_counter() - t0, directory=out))
    for i, lab in enumerate(res["labels"]):
        case = res["cases"][int(res["case_index"][i])]
        print(
            f"{case:20s} {lab:60.60s} band {res['max_error_dB'][i]:7.3f} dB  "
            f"q {res['max_q_error_um'][i]:7.3g} um / {res['q_error_of_amplitude_pct'][i]:7.3g} %A"
            f"  F {res['max_force_error_pct'][i]:7.3g} %  {res['seconds_per_position'][i]:.2e} s"
            + (f"  {res['errors'][i]}" if res["errors"][i] else "")
        )
    for v in verdicts(res):
        print(v)
    print("the chart is drawn by 'contact-filters report' (section: Speed against accuracy)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
