"""The HTML report: one static page built from the stored reference data.

``build()`` writes ``index.html`` and its PNG files into one folder (default
``reports/out/``); every asset is a local file beside the page, so it opens from the
file system with no server and no network, and the page holds no script. Figures are
drawn from the stored data files (the same files the tests check), so the report
cannot drift from the validated numbers; a figure is redrawn when it is missing or
older than its data. The default build runs no solver: renders come from the stored
field files (:mod:`reports.renders`). ``refresh=True`` also regenerates what is stale:
the render fields (small FE and Boussinesq solves) and the Fig. 9 analogue data when
missing, and every figure and render.

A section whose data are not stored yet shows "not generated yet: run <command>"
instead of failing the build.

Run ``contact-filters report [--out PATH] [--refresh]`` (:mod:`reports.cli`).
"""

from __future__ import annotations

import html
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["DEFAULT_OUT", "FIG9_DIR", "SECTIONS", "build", "store_fig9", "load_fig9", "fig9_status"]

#: Default page.
DEFAULT_OUT = Path("reports/out/index.html")
_ROOT = Path(__file__).resolve().parents[1]
#: Stored Fig. 9 analogue (interaction model) results.
FIG9_DIR = _ROOT / "validation" / "reference" / "fig9_interaction"

#: Section ids and titles, in page order.
SECTIONS: tuple[tuple[str, str], ...] = (
    ("summary", "Summary: accuracy and cost of every model"),
    ("renders", "Scenes: pyvista renders of the contact"),
    ("fig5", "Fig. 5 analogue: load against amplitude"),
    ("fig6", "Fig. 6 analogues: cosine filter effect per curvature ratio"),
    ("fig8", "Fig. 8 analogues: dipped rail joint"),
    ("fig2", "Fig. 2 analogue: random roughness, 2-D against 3-D"),
    ("fig9", "Fig. 9 analogue: filter from the time-domain interaction model"),
    ("speed", "Speed against accuracy"),
    ("stability", "Stability map"),
    ("provenance", "Provenance of the reference data"),
    ("definitions", "Definitions"),
)

_CMD_REFERENCE = "contact-filters reference generate --case {case}"
_CMD_REFRESH = "contact-filters report --refresh"


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _missing(what: str, command: str) -> str:
    return f'<p class="missing">{_e(what)}: not generated yet: run <code>{_e(command)}</code></p>'


def _failed(what: str, exc: BaseException) -> str:
    return (
        f'<p class="missing">{_e(what)} could not be drawn: {_e(type(exc).__name__)}: {_e(exc)}</p>'
    )


def _num(v, fmt: str = ".2f") -> str:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return _e(v)
    return "&ndash;" if not math.isfinite(f) else format(f, fmt)


def _table(head: Iterable[str], rows: Iterable[Iterable[str]], cls: str = "") -> str:
    h = "".join(f"<th>{c}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>\n" for r in rows)
    return f'<table class="{cls}"><thead><tr>{h}</tr></thead><tbody>\n{body}</tbody></table>'


@dataclass
class _Ctx:
    out_dir: Path
    directory: Path
    fields_dir: Path
    refresh: bool
    notes: list[str] = field(default_factory=list)

    def figure(
        self,
        name: str,
        draw: Callable[[Path], object],
        inputs: Iterable[Path],
        caption: str,
        *,
        what: str,
        cls: str = "fig",
    ) -> str:
        """Draw ``name`` when missing, older than an input, or on refresh; return HTML."""
        path = self.out_dir / name
        inputs = [Path(p) for p in inputs if Path(p).exists()]
        newest = max((p.stat().st_mtime for p in inputs), default=0.0)
        try:
            if self.refresh or not path.exists() or path.stat().st_mtime < newest:
                draw(path)
        except Exception as exc:  # noqa: BLE001 - one broken figure must not stop the page
            path.unlink(missing_ok=True)
            self.notes.append(f"{what}: {type(exc).__name__}: {exc}")
            return _failed(what, exc)
        return _img(name, caption, cls)


def _img(name: str, caption: str, cls: str = "fig") -> str:
    return (
        f'<figure class="{cls}"><img src="{_e(name)}" alt="{_e(caption)}" '
        f'loading="eager"><figcaption>{_e(caption)}</figcaption></figure>'
    )


def _src(module: str) -> Path:
    return _ROOT / Path(*module.split(".")).with_suffix(".py")


# --- summary -------------------------------------------------------------------------------
def _range_from_stability(directory: Path) -> dict[str, str]:
    """Recommended range of use per model from the stored stability map (<= 1 dB cells)."""
    try:
        from validation import stability
    except ImportError:
        return {}
    try:
        res = stability.load(directory=directory)
    except Exception:  # noqa: BLE001 - not stored (or unreadable): no range from it
        return {}
    out = {}
    crs = np.unique(res["cr"])[::-1]
    for j, m in enumerate(res["models"]):
        parts = []
        for cr in crs:
            sel = res["cr"] == cr
            f, st = res["f_nd"][sel], res["status"][sel, j]
            order = np.argsort(f)
            f, st = f[order], st[order]
            bad = np.flatnonzero(st != 0)
            if bad.size == 0:
                parts.append(f"CR {cr:g}: all f_ND to {f[-1]:.2g}")
            elif bad[0] > 0:
                parts.append(f"CR {cr:g}: f_ND &le; {f[bad[0] - 1]:.2g}")
            else:
                parts.append(f"CR {cr:g}: none")
        out[m] = "cosine (stability map), within 1 dB at " + "; ".join(parts)
    return out


def _summary(ctx: _Ctx) -> str:
    from validation import compare

    rows = []
    try:
        acc = compare.accuracy_table(directory=ctx.directory)
    except Exception as exc:  # noqa: BLE001
        acc = []
        ctx.notes.append(f"accuracy table: {type(exc).__name__}: {exc}")
    ranges = _range_from_stability(ctx.directory)
    by_model: dict[str, list[dict]] = {}
    for r in acc:
        by_model.setdefault(r["model"], []).append(r)
    parts = []
    if acc:
        for r in acc:
            rows.append(
                [
                    _e(r["model"]),
                    _e(r["case"]),
                    _e(r["reference"]),
                    _num(r["max_dB"]),
                    _num(r["rms_dB"]),
                    _num(r["force_error_pct"]),
                    _num(r["max_q_error_um"]),
                    _num(r["seconds_per_position"], ".2e"),
                ]
            )
        parts.append(
            "<h3>Accuracy against the reference, per case</h3>"
            + _table(
                [
                    "model",
                    "case",
                    "reference",
                    "max band error [dB]",
                    "RMS band error [dB]",
                    "max force error [%]",
                    "max q error at the reference positions [um]",
                    "time per position [s]",
                ],
                rows,
                "num",
            )
        )
    else:
        parts.append(
            _missing(
                "Accuracy against the reference (needs a Boussinesq-fine or FE-fine reference "
                "per case)",
                "contact-filters reference generate --model boussinesq --level fine",
            )
        )
    # per model: Hertz check (analytic reference), time per position, range of use
    srows = []
    for model, level in compare.MODELS.items():
        stored = sorted(p.stem for p in ctx.directory.glob(f"*__{model}__{level}.csv"))
        if not stored:
            continue
        try:
            he = compare.hertz_errors(model, directory=ctx.directory)
            hertz = (
                f"{100 * np.max(np.abs(he['load_error'])):.3f} / "
                f"{100 * np.max(np.abs(he['approach_error'])):.3f}"
            )
        except Exception:  # noqa: BLE001 - hertz_smooth not stored for this model
            hertz = "&ndash;"
        mine = by_model.get(model, [])
        t = [r["seconds_per_position"] for r in mine]
        if not t:
            t = _times_from_files(ctx.directory, model, level)
        worst = max((r["max_dB"] for r in mine if math.isfinite(r["max_dB"])), default=None)
        if model in ranges:
            rng = ranges[model]
        elif mine:
            ok1 = [r["case"] for r in mine if r["max_dB"] <= 1.0]
            ok3 = [r["case"] for r in mine if 1.0 < r["max_dB"] <= 3.0]
            rng = (
                "within 1 dB: "
                + (", ".join(ok1) or "none")
                + "; within 3 dB: "
                + (", ".join(ok3) or "none")
            )
        elif any(r["reference"] == f"{model}/{level}" for r in acc):
            rng = "the reference of the rows above (no finer reference stored to check it)"
        else:
            rng = "not measured yet (no reference stored)"
        srows.append(
            [
                f"<b>{_e(model)}</b>",
                _e(level),
                str(len(stored)),
                hertz,
                _num(worst) if worst is not None else "&ndash;",
                _num(np.median(t), ".2e") if len(t) else "&ndash;",
                rng,
            ]
        )
    parts.append(
        "<h3>Per model</h3>"
        + _table(
            [
                "model",
                "level",
                "stored cases",
                "smooth rail vs Hertz: load / approach error [%]",
                "worst max band error [dB]",
                "median time per position [s]",
                "recommended range of use",
            ],
            srows,
            "num",
        )
        + '<p class="small">The recommended range comes from the stability map (cells '
        "within 1 dB of the reference) when it is stored, otherwise from the per-case "
        "errors above. Time per position: wall time of one wheel position of the stored "
        "runs on the machine that made them (provenance below).</p>"
    )
    return "\n".join(parts)


def _times_from_files(directory: Path, model: str, level: str) -> list[float]:
    from validation import store

    out = []
    for p in sorted(directory.glob(f"*__{model}__{level}.csv")):
        try:
            cols, _ = store.read(p.stem, directory=directory)
        except Exception:  # noqa: BLE001
            continue
        if "wall_time_s" in cols and cols["wall_time_s"].size:
            out.append(float(np.mean(cols["wall_time_s"])))
    return out


# --- figure sections ---------------------------------------------------------------------
def _case_inputs(directory: Path, case: str) -> list[Path]:
    return [*directory.glob(f"{case}__*.csv"), _src("validation.compare")]


def _has_case(directory: Path, case: str) -> bool:
    return any(directory.glob(f"{case}__*.csv"))


def _fig5(ctx: _Ctx) -> str:
    from validation import compare

    case = "fig5_load_amplitude"
    if not _has_case(ctx.directory, case):
        return _missing("Fig. 5 analogue", _CMD_REFERENCE.format(case=case))
    return ctx.figure(
        "fig5.png",
        lambda p: compare.plot_fig5(p, directory=ctx.directory),
        _case_inputs(ctx.directory, case),
        "Blocked force on crest and trough of a cosine of wavelength 3a at "
        "delta0 = 40 um against its amplitude, every stored model.",
        what="Fig. 5 analogue",
    )


def _fig6(ctx: _Ctx) -> str:
    from validation import compare

    out = []
    for tag in ("10", "1", "0p3"):
        case = f"fig6_cr{tag}"
        cr = tag.replace("p", ".")
        if not _has_case(ctx.directory, case):
            out.append(_missing(f"Fig. 6 analogue, CR {cr}", _CMD_REFERENCE.format(case=case)))
            continue
        out.append(
            ctx.figure(
                f"fig6_cr{tag}.png",
                lambda p, t=tag: compare.plot_fig6(p, t, directory=ctx.directory),
                _case_inputs(ctx.directory, case),
                f"One-third-octave filter effect of a cosine at curvature ratio {cr} "
                "(delta0 = 40 um) against f_ND = 2a/lambda.",
                what=f"Fig. 6 analogue CR {cr}",
            )
        )
    return '<div class="grid">' + "\n".join(out) + "</div>"


def _fig8(ctx: _Ctx) -> str:
    from validation import compare

    out = []
    for load in (25, 50, 100):
        case = f"dipped_{load}kN"
        if not _has_case(ctx.directory, case):
            out.append(_missing(f"Fig. 8 analogue, {load} kN", _CMD_REFERENCE.format(case=case)))
            continue
        out.append(
            ctx.figure(
                f"fig8_{load}kN.png",
                lambda p, ld=load: compare.plot_fig8(p, ld, directory=ctx.directory),
                [*_case_inputs(ctx.directory, case), *_case_inputs(ctx.directory, "fig6_cr10")],
                f"Filter effect of the dipped joint (Eq. 16, h = 3 mm, l = 0.5 m) at {load} kN "
                "constant load: band level of q minus that of r; dotted: the CR 10 cosine.",
                what=f"Fig. 8 analogue {load} kN",
            )
        )
    return '<div class="grid">' + "\n".join(out) + "</div>"


def _fig2(ctx: _Ctx) -> str:
    from validation import fig2_random

    d = ctx.directory / "fig2_random"
    csvs = sorted(d.glob("*.csv"))
    if not csvs:
        return _missing("Fig. 2 analogue", "python -m validation.fig2_random")

    def draw(path):
        from reports.figures import _save

        _save(fig2_random.plot(fig2_random.load(d)), path)

    body = ctx.figure(
        "fig2_random.png",
        draw,
        [*csvs, _src("validation.fig2_random")],
        "Filter effect of seeded random block-braked wheel roughness at "
        "100 km/h, 50 kN: realisations (dotted) and means of the 2-D mattress "
        "and the 3-D DPRS, with the other models.",
        what="Fig. 2 analogue",
    )
    summary = d / "summary.csv"
    if summary.exists():
        from reports.figures import read_csv

        try:
            cols = read_csv(summary)
            rows = [[_num(v, ".4g") for v in row] for row in zip(*cols.values(), strict=True)]
            body += "<h3>2-D against 3-D divergence (summary.csv)</h3>" + _table(
                [_e(k) for k in cols], rows, "num"
            )
        except Exception as exc:  # noqa: BLE001
            body += _failed("Fig. 2 summary table", exc)
    if (d / "fem_bands.csv").exists():
        try:
            fb = fig2_random.load_fem_bands(d)
            rows = [[_num(v, ".2f") for v in row] for row in zip(*fb.values(), strict=True)]
            body += (
                "<h3>Finite-element band check (fem_bands.csv)</h3><p>A short periodic "
                "realisation carrying only the 2.5-4 kHz bands (same spectrum and lateral "
                "coherence, 7 lines), filtered by every model and by the FE at two mesh "
                "resolutions at 16 wheel positions covering one period: filter effect [dB] "
                "per band.</p>" + _table([_e(k) for k in fb], rows, "num")
            )
        except Exception as exc:  # noqa: BLE001
            body += _failed("Fig. 2 FE band check", exc)
    return body


def store_fig9(
    results: dict[str, dict], *, wall_time_s: float, directory: Path = FIG9_DIR
) -> list[Path]:
    """Store :func:`validation.fig9_interaction.compute` results, one CSV per case with a
    provenance sidecar (:func:`validation.store.write`); returns the CSV paths."""
    from reports.renders import hash_sources
    from validation import store
    from validation.fig9_interaction import CASES

    written = []
    index = {}
    for i, (label, d) in enumerate(results.items()):
        stem = f"case{i}"
        cols = {
            "frequency_Hz": d["frequency"],
            "quasi_static_dB": d["quasi_static"],
            "force_dB": d["force"],
            "rail_dB": d["rail"],
            "wheel_dB": d["wheel"],
        }
        scalars = {
            k: float(v)
            for k, v in d.items()
            if k not in ("frequency", "quasi_static", "force", "rail", "wheel")
        }
        case = next((c for c in CASES if c[0] == label), None)
        written.append(
            store.write(
                stem,
                cols,
                description=f"Fig. 9 analogue: {label}",
                parameters={
                    "label": label,
                    "case": case[1] if case else None,
                    "speed_m_s": case[2] if case else None,
                    "load_N": case[3] if case else None,
                    "compute_defaults": "validation.fig9_interaction.compute()",
                    "source_sha256": hash_sources(FIG9_SOURCES),
                },
                statistics=scalars,
                wall_time_s=wall_time_s / max(len(results), 1),
                directory=directory,
            )
        )
        index[stem] = label
    from filters._io import write_atomic

    write_atomic(Path(directory) / "index.json", (json.dumps(index, indent=1) + "\n").encode())
    return written


def load_fig9(directory: Path = FIG9_DIR) -> dict[str, dict]:
    """Read results stored by :func:`store_fig9` back in the form ``compute`` returns."""
    from validation import store

    directory = Path(directory)
    index = json.loads((directory / "index.json").read_text())
    out = {}
    for stem, label in index.items():
        cols, meta = store.read(stem, directory=directory)
        out[label] = {
            "frequency": cols["frequency_Hz"],
            "quasi_static": cols["quasi_static_dB"],
            "force": cols["force_dB"],
            "rail": cols["rail_dB"],
            "wheel": cols["wheel_dB"],
            **meta.get("statistics", {}),
        }
    return out


#: Sources the Fig. 9 analogue data depend on (a change makes them stale).
FIG9_SOURCES = ("validation/fig9_interaction.py", "filters/interaction/*.py")


def fig9_status(directory: Path = FIG9_DIR) -> str:
    """``"ok"``, ``"missing"`` or ``"outdated"`` (sources changed since it was stored)."""
    from reports.renders import hash_sources

    directory = Path(directory)
    if not (directory / "index.json").exists():
        return "missing"
    try:
        meta = json.loads((directory / "case0.json").read_text())
    except (OSError, json.JSONDecodeError):
        return "missing"
    if meta.get("parameters", {}).get("source_sha256") != hash_sources(FIG9_SOURCES):
        return "outdated"
    return "ok"


def _fig9(ctx: _Ctx) -> str:
    d = ctx.directory / "fig9_interaction"
    status = fig9_status(d)
    if ctx.refresh and status != "ok":
        from validation import fig9_interaction

        t0 = time.perf_counter()
        res = fig9_interaction.compute()
        store_fig9(res, wall_time_s=time.perf_counter() - t0, directory=d)
        status = fig9_status(d)
    if status == "missing":
        return _missing(
            "Fig. 9 analogue", _CMD_REFRESH + "   (or python -m validation.fig9_interaction)"
        )
    note = ""
    if status == "outdated":
        note = (
            '<p class="missing">The interaction model changed since these data were '
            f"stored: run <code>{_CMD_REFRESH}</code></p>"
        )

    def draw(path):
        from reports.figures import _save
        from validation import fig9_interaction

        _save(fig9_interaction.plot(load_fig9(d)), path)

    return note + ctx.figure(
        "fig9_interaction.png",
        draw,
        [*d.glob("*.csv"), d / "index.json", _src("validation.fig9_interaction")],
        "Contact filter estimated from the time-domain interaction model "
        "(force, rail and wheel vibration) against the quasi-static filter "
        "effect, per case (seed Fig. 9).",
        what="Fig. 9 analogue",
        cls="wide",
    )


def _optional_module_figure(
    ctx: _Ctx, module: str, stem: str, png: str, caption: str, what: str, cls: str = "fig"
) -> str:
    cmd = f"python -m validation.{module}"
    try:
        mod = __import__(f"validation.{module}", fromlist=["load", "plot"])
    except ImportError:
        return _missing(what, cmd)
    if not (ctx.directory / f"{stem}.csv").exists():
        return _missing(what, cmd)
    return ctx.figure(
        png,
        lambda p: mod.plot(p, mod.load(directory=ctx.directory)),
        [ctx.directory / f"{stem}.csv", _src(f"validation.{module}")],
        caption,
        what=what,
        cls=cls,
    )


def _speed(ctx: _Ctx) -> str:
    return _optional_module_figure(
        ctx,
        "speed_accuracy",
        "speed_accuracy",
        "speed_accuracy.png",
        "Wall time per wheel position against the largest one-third-octave band error of "
        "the cosine CR 10 filter effect, each model at several resolutions.",
        "Speed-accuracy chart",
    )


def _stability(ctx: _Ctx) -> str:
    return _optional_module_figure(
        ctx,
        "stability",
        "stability_map",
        "stability_map.png",
        "Band error of each model against the reference over curvature ratio and f_ND "
        "band: green within 1 dB, yellow within 3 dB, red beyond.",
        "Stability map",
        cls="wide",
    )


# --- renders ---------------------------------------------------------------------------------
def _renders(ctx: _Ctx, progress: bool) -> str:
    from reports import renders

    if ctx.refresh:
        res = renders.generate_fields(ctx.fields_dir, progress=progress)
        for k, v in res.items():
            if v.startswith("failed"):
                ctx.notes.append(f"render field {k}: {v}")
    status = renders.render_all(
        ctx.out_dir, directory=ctx.fields_dir, progress=progress, force=ctx.refresh
    )
    out = []
    groups = [
        (
            "Deformed FE mesh (half block) coloured by contact pressure",
            [f"fe_{n}.png" for n in renders.SCENES],
        ),
        (
            "Contact pressure maps: FE beside Boussinesq",
            [f"pressure_{n}.png" for n in renders.SCENES],
        ),
        ("Roughness surface with the wheel", ["roughness_wheel.png"]),
    ]
    for title, names in groups:
        items = []
        for name in names:
            st = status.get(name, "not rendered")
            cap = renders.RENDERS[name]
            if st.startswith("ok"):
                items.append(_img(name, cap + ("" if st == "ok" else f" [{st[3:]}]"), cls="render"))
            else:
                items.append(
                    f'<div class="render"><p class="missing">{_e(cap)}: {_e(st)}</p></div>'
                )
        out.append(f"<h3>{_e(title)}</h3><div class='grid'>{''.join(items)}</div>")
    fstat = renders.field_status(ctx.fields_dir)
    old = sorted(k for k, v in fstat.items() if v in ("stale", "outdated"))
    if old:
        out.insert(
            0,
            '<p class="missing">Render fields made before the latest change of their '
            f"solver or scene ({_e(', '.join(old))}): run <code>{_CMD_REFRESH}</code></p>",
        )
    meta_p = ctx.fields_dir / renders.SIDECAR
    if meta_p.exists():
        meta = json.loads(meta_p.read_text())["fields"]
        rows = []
        for key, m in sorted(meta.items()):
            st = m.get("statistics", {})
            rows.append(
                [
                    _e(key),
                    _e(m["spec"]["description"]),
                    _e(", ".join(f"{k}={v}" for k, v in m["spec"][f"{m['kind']}_options"].items())),
                    _num(st.get("force_N", float("nan")) / 1e3, ".3f"),
                    _num(st.get("approach_m", float("nan")) * 1e6, ".2f"),
                    _num(m.get("wall_time_s"), ".2f"),
                    _e(st.get("pressure_source", "")),
                ]
            )
        out.append(
            "<h3>Render fields</h3>"
            + _table(
                [
                    "field",
                    "scene",
                    "options",
                    "force [kN]",
                    "approach [um]",
                    "wall time [s]",
                    "note",
                ],
                rows,
                "num small",
            )
            + '<p class="small">Small solves for pictures (validation/reference/fields/, '
            f"regenerated by <code>{_CMD_REFRESH}</code>), not the reference numbers of the "
            "tables above. Symmetric FE blocks are mirrored for display.</p>"
        )
    else:
        out.append(_missing("Render fields", _CMD_REFRESH))
    return "\n".join(out)


# --- provenance ------------------------------------------------------------------------------
def _one_scene(sc: dict) -> str:
    bits = [
        f"R={sc.get('wheel_radius_m', float('nan')):.3g} m",
        f"Rt={sc.get('rail_radius_m', float('nan')):.3g} m",
    ]
    if sc.get("load_N") is not None:
        bits.append(f"P0={sc['load_N'] / 1e3:.2f} kN")
    if sc.get("approach_m") is not None:
        bits.append(f"delta0={sc['approach_m'] * 1e6:.1f} um")
    return ", ".join(bits)


def _scene_text(p: dict) -> str:
    """Scene(s) of a sidecar's parameters, compactly."""
    case = p.get("case") if isinstance(p.get("case"), dict) else {}
    sc = case.get("scene") or p.get("scene")
    if isinstance(sc, dict):
        return _e(_one_scene(sc))
    named = {k: v for k, v in case.items() if isinstance(v, dict) and "wheel_radius_m" in v}
    if named:
        return "<br>".join(f"{_e(k)}: {_e(_one_scene(v))}" for k, v in named.items())
    flat = {k: v for k, v in case.items() if not isinstance(v, list | dict)}
    return _e(", ".join(f"{k}={v}" for k, v in flat.items())) or "&ndash;"


def _revision(rev: str) -> str:
    rev = str(rev)
    return _e(rev[:12] + ("-dirty" if rev.endswith("-dirty") else ""))


def _provenance(ctx: _Ctx) -> str:
    from validation import store

    rows = []
    problems = {}
    for msg in store.check(directory=ctx.directory):
        problems.setdefault(msg.split(":", 1)[0], []).append(msg)
    for js in sorted(ctx.directory.glob("*.json")):
        try:
            meta = json.loads(js.read_text())
        except json.JSONDecodeError as exc:
            rows.append([_e(js.stem), "", "", "", "", "", "", "", "", _e(exc)])
            continue
        parts = js.stem.split("__")
        case, model, level = (parts + ["", "", ""])[:3] if len(parts) == 3 else (js.stem, "", "")
        p = meta.get("parameters", {})
        opts = p.get("options")
        res = (
            ", ".join(f"{k}={v}" for k, v in opts.items())
            if isinstance(opts, dict) and opts
            else ("defaults" if isinstance(opts, dict) else "&ndash;")
        )
        prov = meta.get("provenance", {})
        pk = prov.get("packages", {})
        vers = ", ".join(f"{k} {v}" for k, v in pk.items())
        ok = "ok" if js.stem not in problems else "; ".join(problems[js.stem])
        rows.append(
            [
                _e(case),
                _e(model),
                _e(level),
                _scene_text(p),
                _e(res) if res != "&ndash;" else res,
                f'<span class="small">{_e(vers)}</span>',
                _revision(prov.get("git_revision", "?")),
                _e(prov.get("date_utc", "?")),
                _num(meta.get("wall_time_s"), ".2f"),
                _e(ok),
            ]
        )
    out = []
    if rows:
        out.append(
            _table(
                [
                    "case",
                    "model",
                    "level",
                    "scene",
                    "resolution / options",
                    "versions",
                    "git revision",
                    "date (UTC)",
                    "wall time [s]",
                    "checksum",
                ],
                rows,
                "small",
            )
        )
    else:
        out.append(_missing("Reference files", "contact-filters reference generate"))
    # other stored data with their own provenance headers or sidecars
    extra = []
    for sub in ("fig2_random", "fig9_interaction"):
        d = ctx.directory / sub
        for f in sorted(d.glob("*.csv")):
            head = [ln[2:] for ln in f.read_text().splitlines()[:12] if ln.startswith("# ")]
            j = f.with_suffix(".json")
            if j.exists():
                m = json.loads(j.read_text())
                pr = m.get("provenance", {})
                head = [
                    m.get("description", ""),
                    f"git_revision: {pr.get('git_revision')}",
                    f"date_utc: {pr.get('date_utc')}",
                    f"wall_time_s: {m.get('wall_time_s', 0):.2f}",
                ]
            extra.append([_e(f"{sub}/{f.name}"), "<br>".join(_e(h) for h in head)])
    fmeta = ctx.fields_dir / "fields.json"
    if fmeta.exists():
        for _key, m in sorted(json.loads(fmeta.read_text())["fields"].items()):
            pr = m["provenance"]
            extra.append(
                [
                    _e(f"fields/{m['file']}"),
                    _e(
                        f"{m['spec']['description']}; git_revision: {pr['git_revision']}; "
                        f"date_utc: {pr['date_utc']}; wall_time_s: {m['wall_time_s']:.2f}; "
                        + ", ".join(f"{k} {v}" for k, v in pr["packages"].items())
                    ),
                ]
            )
    if extra:
        out.append("<h3>Other stored data</h3>" + _table(["file", "provenance"], extra, "small"))
    return "\n".join(out)


# --- definitions -----------------------------------------------------------------------------
DEFINITIONS = """
<dl>
<dt>Units</dt><dd>SI everywhere: m, N, Pa, s; roughness band levels in dB re 1 um.</dd>
<dt>Scene</dt><dd>Wheel rolling radius R and rail transverse radius R<sub>t</sub>
(default both 0.46 m: a circular Hertz contact, the seed's case); steel, E = 210 GPa,
nu = 0.3; E* = E/(1 - nu<sup>2</sup>) is the plane-strain modulus of one body (seed
Eq. 3; the pair's contact modulus is E*/2). A scene is fixed by the geometry, the
materials and either the nominal load P<sub>0</sub> or the nominal approach
delta<sub>0</sub> (one gives the other through Hertz, Eqs 1-3: P = (2/3) E*
R<sup>1/2</sup> delta<sup>3/2</sup>, a<sup>2</sup> = R delta; P = 50 kN gives a =
5.307 mm, delta<sub>0</sub> = 61.2 um; delta<sub>0</sub> = 40 um gives a = 4.290 mm,
P = 26.40 kN). Where R<sub>t</sub> differs from R the contact is elliptical (general
Hertz solution). Linearised contact stiffness K = dP/d delta = (3/2)
P<sub>0</sub>/delta<sub>0</sub>.</dd>
<dt>Roughness r(x)</dt><dd>Along the rolling direction, positive for an asperity, on a
uniform ascending grid.</dd>
<dt>Equivalent roughness q (sign of q)</dt><dd>The wheel centred at x<sub>c</sub>
carries the nominal load P<sub>0</sub>; q(x<sub>c</sub>) = delta<sub>0</sub> -
delta(x<sub>c</sub>). The seed stores delta - delta<sub>0</sub>; the sign is flipped
here so that q follows r at long wavelengths (a filtered roughness).</dd>
<dt>Blocked force F</dt><dd>The wheel held at the nominal approach delta<sub>0</sub>;
F(x<sub>c</sub>) is the total contact force. Its equivalent roughness is
(F - P<sub>0</sub>)/K.</dd>
<dt>Filter effect</dt><dd>Cosine input r = A cos(2 pi x / lambda): H =
(q<sub>peak</sub> - q<sub>trough</sub>)/(2A), q with the wheel centred on a peak and on a
trough (seed Fig. 5); in dB, 20 log<sub>10</sub>|H|. Profiles (dipped joint, random or
measured roughness): the filter effect in a band is the band level of q minus the band
level of r, from their Fourier transforms over the whole profile.</dd>
<dt>f<sub>ND</sub></dt><dd>Dimensionless frequency f<sub>ND</sub> = 2a/lambda, a the
nominal (smooth surface) Hertz semi-length in the rolling direction. Frequency at train
speed V: f = V/lambda (100 km/h is the seed's default).</dd>
<dt>Curvature ratio CR</dt><dd>Radius of curvature of the roughness at its trough
divided by the wheel radius (seed section 5.1): CR = 1/(A k<sup>2</sup> R), k = 2
pi/lambda; at constant CR, A = lambda<sup>2</sup>/(4 pi<sup>2</sup> R CR). The seed's
Fig. 6 uses CR = 10.</dd>
<dt>Bands</dt><dd>One-third-octave bands, base 10 (IEC 61260-1): centres
10<sup>n/10</sup> in the banded variable (wavelength, f<sub>ND</sub> or frequency),
edges at centre x 10<sup>&plusmn;1/20</sup>. Smoothing a filter curve into bands
averages |H|<sup>2</sup> over the band, then takes 10 log<sub>10</sub>.</dd>
<dt>Band errors in the tables</dt><dd>Model minus reference per band [dB]; "max" is the
largest absolute value over the bands, "RMS" the root mean square. Force error: largest
|F<sub>model</sub>/F<sub>reference</sub> - 1| over the Fig. 5 points [%]. The reference
of a case is the finite-element model at its fine level where stored, else the
Boussinesq solver at its fine level (the table says which).</dd>
<dt>Dipped rail joint</dt><dd>Seed Eq. 16: r(x) = 2h|x|/l - h (x/l)<sup>2</sup> for
|x| &le; l, h = 3 mm, l = 0.5 m, flat at r = h beyond.</dd>
<dt>Model no more than a scene needs</dt><dd>Use every symmetry of the scene, truncate
and refine no further than the answer needs (shown by a convergence study), reuse what
does not change between positions, and pick the cheapest model that meets the accuracy
the scene asks for.</dd>
</dl>
"""

_CSS = """
body{font-family:system-ui,Arial,sans-serif;margin:0 auto;max-width:1250px;padding:1em 2em;
color:#222;line-height:1.4}
h1{font-size:1.6em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:2em}
nav ol{columns:2}table{border-collapse:collapse;margin:.5em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.2em .5em;vertical-align:top}th{background:#f0f0f0}
table.num td{text-align:right}table.num td:first-child,table.num td:nth-child(2),
table.num td:nth-child(3){text-align:left}.small{font-size:.8em}
.missing{background:#fff3cd;border-left:4px solid #e0a800;padding:.4em .8em}
.grid{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}figure.fig img{width:570px;
max-width:100%}figure.render img{width:570px;max-width:100%}
figure.wide img{width:1100px;max-width:100%}
figcaption{font-size:.85em;max-width:570px;color:#444}dt{font-weight:bold;margin-top:.5em}
code{background:#f4f4f4;padding:0 .2em}
"""


def _page(sections: dict[str, str], notes: list[str], stamp: str) -> str:
    nav = "".join(f'<li><a href="#{sid}">{_e(t)}</a></li>' for sid, t in SECTIONS)
    body = "".join(
        f'<section id="{sid}"><h2>{_e(t)}</h2>\n{sections[sid]}\n</section>\n'
        for sid, t in SECTIONS
    )
    note_html = ""
    if notes:
        note_html = (
            '<div class="missing"><b>Build notes</b><ul>'
            + "".join(f"<li>{_e(n)}</li>" for n in notes)
            + "</ul></div>"
        )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Wheel/rail contact filters: validation report</title>
<link rel="icon" href="data:,">
<style>{_CSS}</style></head>
<body>
<h1>Wheel/rail contact filters: validation report</h1>
<p>Every simplified contact filter (window, 2-D mattress, Remington, ...) against the
Boussinesq and finite-element references, drawn from the stored reference data in
<code>validation/reference/</code>. Built {_e(stamp)}. Numbers are defined in
<a href="#definitions">Definitions</a>; where each one came from is in
<a href="#provenance">Provenance</a>.</p>
{note_html}
<nav><ol>{nav}</ol></nav>
{body}
</body></html>
"""


def _atomic_write_text(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with tmp.open("w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    tmp.replace(path)


def build(
    out: Path = DEFAULT_OUT,
    *,
    refresh: bool = False,
    progress: bool = True,
    directory: Path | None = None,
    fields_dir: Path | None = None,
) -> Path:
    """Build the report page and its figures; return the path of the page.

    Parameters
    ----------
    out : path
        The HTML file to write; its PNG files go beside it. Written atomically.
    refresh : bool
        Regenerate what is stale: the render fields (small FE and Boussinesq solves)
        that are missing or whose specification changed, the Fig. 9 analogue data when
        missing, and every figure and render. False: no solver runs; figures are drawn
        only when missing or older than their data.
    progress : bool
        tqdm progress bar on stderr.
    directory : path or None
        Stored reference data; None: ``validation/reference/``.
    fields_dir : path or None
        Stored render fields; None: ``validation/reference/fields/``.

    Returns
    -------
    Path
        ``out``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> page = build(pathlib.Path(tempfile.mkdtemp()) / "index.html",
    ...              progress=False)  # doctest: +SKIP
    >>> page.name  # doctest: +SKIP
    'index.html'
    """
    from tqdm import tqdm

    from reports import renders
    from validation import store

    out = Path(out)
    if out.suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"out must be an .html file path, got {str(out)!r}")
    ctx = _Ctx(
        out_dir=out.parent,
        directory=Path(directory or store.REFERENCE_DIR),
        fields_dir=Path(fields_dir or renders.FIELDS_DIR),
        refresh=refresh,
    )
    ctx.out_dir.mkdir(parents=True, exist_ok=True)
    steps: list[tuple[str, Callable[[], str]]] = [
        ("summary", lambda: _summary(ctx)),
        ("renders", lambda: _renders(ctx, progress)),
        ("fig5", lambda: _fig5(ctx)),
        ("fig6", lambda: _fig6(ctx)),
        ("fig8", lambda: _fig8(ctx)),
        ("fig2", lambda: _fig2(ctx)),
        ("fig9", lambda: _fig9(ctx)),
        ("speed", lambda: _speed(ctx)),
        ("stability", lambda: _stability(ctx)),
        ("provenance", lambda: _provenance(ctx)),
        ("definitions", lambda: DEFINITIONS),
    ]
    sections: dict[str, str] = {}
    bar = tqdm(steps, desc="report", disable=not progress, file=sys.stderr)
    for sid, make in bar:
        bar.set_postfix_str(sid)
        try:
            sections[sid] = make()
        except Exception as exc:  # noqa: BLE001 - a section that fails must not stop the page
            ctx.notes.append(f"section {sid}: {type(exc).__name__}: {exc}")
            sections[sid] = _failed(f"Section {sid}", exc)
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    _atomic_write_text(out, _page(sections, ctx.notes, stamp))
    return out


if __name__ == "__main__":
    print(build(refresh="--refresh" in sys.argv[1:]))
