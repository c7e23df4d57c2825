"""Comparisons of every model with the reference, computed from the stored data files.

Every function returns numbers (tests and the report use them): the per-case reference,
the comparisons, the accuracy tables and the curves of the seed's figure analogues
(:func:`fig5_curves`, :func:`fig6_curves`, :func:`fig8_curves`), which the report draws
(:mod:`reports.figures`). The models are those of the registry (:mod:`filters.models`),
each at the levels of :data:`validation.cases.LEVELS` that are stored.

The reference of a case (:func:`case_reference`) is assembled from what is stored, in
the order of :data:`REFERENCES` (the finite elements at their fine level first, then the
Boussinesq solver at its fine level):

- a cosine case (first column ``f_nd``, seed Fig. 6): per one-third-octave band, the
  first reference that holds every f_ND sample of the band (edges included) and whose
  fine level is not declared unconverged there
  (:data:`validation.cases.UNCONVERGED_BANDS`);
- a profile case (first column ``x_c_m``, the dipped joint, seed Fig. 8): per wheel
  position, the first reference stored there; the band levels of the profile are those
  of this composite q (the finite elements where they are stored, the Boussinesq solver
  elsewhere);
- an amplitude case (first column ``amplitude_m``, seed Fig. 5): per amplitude, the
  first reference stored there.

So the finite elements are the reference wherever they are stored and converged, and the
Boussinesq solver stands in only in the declared gaps; every gap (:class:`Gap`) carries
its measured figure (the stand-in against the finite elements where both are stored, the
stand-in's own convergence in the gap, or the declared non-convergence). Every
comparison names the reference it used per band or point, so when more finite-element
data are stored the comparisons use them with no change here.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from filters import bands
from filters.models import cheapest_first, info, names
from filters.scene import Scene

from . import cases, store

__all__ = [
    "REFERENCES",
    "MODELS",
    "KINDS",
    "kind",
    "reference_for",
    "references_for",
    "covers",
    "available",
    "stored_levels",
    "finest_first",
    "unconverged_bands",
    "Gap",
    "CaseReference",
    "case_reference",
    "level_reference",
    "BandComparison",
    "band_comparison",
    "point_errors",
    "case_rows",
    "accuracy_table",
    "gaps",
    "fig6_levels",
    "dipped_levels",
    "fig6_comparison",
    "fig8_comparison",
    "fig5_comparison",
    "dipped_point_comparison",
    "hertz_errors",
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

#: Case kind by the case's first column: the point coordinate of its rows.
KINDS: dict[str, str] = {"f_nd": "cosine", "x_c_m": "profile", "amplitude_m": "amplitude"}
#: Matching of point coordinates between files (the same formula makes them: rounding).
_RTOL = 1e-9


def kind(case: str) -> str:
    """ "cosine", "profile", "amplitude" (:data:`KINDS`, by the case's first column) or
    "other" (the smooth Hertz case, compared with the analytic solution)."""
    return KINDS.get(cases.CASES[case].columns[0], "other")


def available(case: str, model: str, level: str, *, directory: Path = store.REFERENCE_DIR) -> bool:
    """True when ``<case>__<model>__<level>`` is stored."""
    stem = cases.file_stem(case, model, level)
    return (Path(directory) / f"{stem}.csv").exists() and (
        Path(directory) / f"{stem}.json"
    ).exists()


def covers(case: str, model: str) -> bool:
    """True when ``model`` is declared to compute every point of ``case`` (no declared
    subset, :attr:`validation.cases.Case.subsets`). The comparisons use what is stored
    instead (:func:`case_reference`)."""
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

    ``complete``: only references declared to cover every point of the case
    (:func:`covers`).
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
    """(model, level) of the first stored of REFERENCES for ``case`` (covering every point
    of the case when ``complete``)."""
    refs = references_for(case, directory=directory, exclude=exclude, complete=complete)
    if refs:
        return refs[0]
    raise store.ReferenceDataError(
        f"no reference stored for case {case!r} (looked for {REFERENCES}"
        f"{', covering every point' if complete else ''}); generate it with "
        f"'contact-filters reference generate --case {case}'"
    )


def finest_first(model: str) -> tuple[str, ...]:
    """The levels of ``model`` (:data:`validation.cases.LEVELS`), finest first (largest
    ``resolution`` option; a level without one counts as the coarsest)."""
    levels = cases.LEVELS.get(model, {"default": {}})
    return tuple(sorted(levels, key=lambda lv: -float(levels[lv].get("resolution", 0.0))))


def stored_levels(case: str, model: str, *, directory: Path = store.REFERENCE_DIR) -> tuple:
    """The stored levels of ``model`` for ``case``, finest first."""
    return tuple(
        lv for lv in finest_first(model) if available(case, model, lv, directory=directory)
    )


def unconverged_bands(case: str, centres, *models: str) -> np.ndarray:
    """Mask of the band ``centres`` in which the fine level of any of ``models`` is
    declared not converged for ``case`` (:data:`validation.cases.UNCONVERGED_BANDS`)."""
    c = np.asarray(centres, dtype=float)
    bad = [b for m in models for b in cases.UNCONVERGED_BANDS.get(m, {}).get(case, {})]
    return np.array([any(np.isclose(ci, b, rtol=0.03) for b in bad) for ci in c], dtype=bool)


def _declared(case: str, model: str, centre: float) -> float:
    """The declared non-convergence [dB] of ``model``'s fine level in the band ``centre``."""
    for b, d in cases.UNCONVERGED_BANDS.get(model, {}).get(case, {}).items():
        if np.isclose(centre, b, rtol=0.03):
            return float(d)
    return float("nan")


# --- stored data -----------------------------------------------------------------------------
_CACHE: dict[tuple, tuple[dict, dict]] = {}


def _load(case: str, model: str, level: str, directory: Path):
    """``cases.load`` with a cache keyed by the file's path, size and modification time."""
    path = Path(directory) / f"{cases.file_stem(case, model, level)}.csv"
    st = os.stat(path) if path.exists() else None
    key = (str(path), st.st_mtime_ns if st else None, st.st_size if st else None)
    if key not in _CACHE:
        _CACHE[key] = cases.load(case, model, level, directory=directory)
    return _CACHE[key]


def _name(ref: tuple[str, str]) -> str:
    return "/".join(ref)


def _match(have: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Index into ``have`` of each value of ``want`` (-1 where absent); both 1-D."""
    have = np.asarray(have, dtype=float)
    want = np.asarray(want, dtype=float)
    if have.size == 0:
        return np.full(want.shape, -1)
    order = np.argsort(have)
    hs = have[order]
    i = np.clip(np.searchsorted(hs, want), 0, hs.size - 1)
    out = np.full(want.shape, -1)
    for shift in (0, -1):
        j = np.clip(i + shift, 0, hs.size - 1)
        ok = np.abs(hs[j] - want) <= _RTOL * np.maximum(np.abs(want), 1e-3)
        out = np.where((out < 0) & ok, order[j], out)
    return out


def _unique(values: np.ndarray) -> np.ndarray:
    """Sorted values, those within the matching tolerance of the previous one dropped (the
    first occurrence of a value is kept, so put the stored points first)."""
    v = np.asarray(values, dtype=float)
    order = np.argsort(v, kind="stable")
    s = v[order]
    keep = np.r_[True, np.diff(s) > _RTOL * np.maximum(np.abs(s[1:]), 1e-3)]
    return s[keep]


def _band_members(case: str, points=()) -> tuple[np.ndarray, list[np.ndarray]]:
    """The one-third-octave bands (f_ND) lying inside the range of the cosine case's
    points (its keys and the stored ``points``) and, per band, the points on or inside
    its edges."""
    keys = np.array([float(k) for k in cases.CASES[case].keys])
    f = _unique(np.concatenate([np.asarray(points, dtype=float), keys]))
    c = bands.band_centres(f[0], f[-1])
    lo, hi = bands.band_edges(c)
    eps = 1e-9
    keep = (lo >= f[0] * (1 - eps)) & (hi <= f[-1] * (1 + eps))
    c, lo, hi = c[keep], lo[keep], hi[keep]
    return c, [f[(f >= a * (1 - eps)) & (f <= b * (1 + eps))] for a, b in zip(lo, hi, strict=True)]


def _band_level(cols, fs: np.ndarray, centre: float) -> float:
    """Band level [dB] of a stored cosine curve in the band ``centre`` from its samples
    ``fs`` (NaN unless it holds every one)."""
    idx = _match(cols["f_nd"], fs)
    if fs.size < 4 or (idx < 0).any():  # the edges and at least two samples inside
        return float("nan")
    return float(bands.smooth_filter(cols["f_nd"][idx], cols["H"][idx], centres=[centre])[1][0])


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


def _profile_levels(case: str, cols) -> tuple[np.ndarray, np.ndarray]:
    """:func:`dipped_levels` of a profile holding every position of the case (the count
    in the case's parameters, ``positions``), else empty arrays: the band levels need the
    whole profile (a reference stored across the cusp only has none)."""
    whole = cases.CASES[case].parameters.get("positions", np.asarray(cols["x_c_m"]).size)
    if np.asarray(cols["x_c_m"]).size != whole:
        return np.empty(0), np.empty(0)
    return dipped_levels(cols, cases.CASES[case].scene)


# --- the reference of a case -----------------------------------------------------------------
@dataclass(frozen=True)
class Gap:
    """Where the first reference of a case is not used, and what stands in.

    Attributes
    ----------
    case : str
        Name of the case (a key of :data:`validation.cases.CASES`).
    reference : str
        The reference not used there ("model/level", the finite elements).
    reason : str
        "not stored" (no file holds those bands or points) or "not converged" (its fine
        level is declared unconverged in that band).
    where : str
        The bands or points, in words.
    stand_in : str
        The reference used instead ("model/level"), or "none".
    figure : str
        The measured figure(s) of the gap, one sentence.
    values : dict
        The same figures as numbers (keys end in their unit: ``_dB``, ``_um``, ``_pct``).
    """

    case: str
    reference: str
    reason: str
    where: str
    stand_in: str
    figure: str
    values: dict = field(default_factory=dict)


@dataclass(frozen=True)
class CaseReference:
    """The reference of a case, assembled per band or point from the stored references.

    Attributes
    ----------
    case, kind : str
    candidates : tuple of (model, level)
        The references it was assembled from, in order of preference.
    points : ndarray
        Point coordinates (f_ND, x_c [m] or amplitude [m]), ascending.
    columns : dict
        The case's columns at ``points`` from the reference used there.
    point_sources : ndarray of str
        "model/level" used at each point ("" where none holds it).
    centres, levels : ndarray
        Band centres (f_ND) and reference band levels [dB] (cosine: per band; profile:
        of the composite q; empty for an amplitude case).
    band_sources : ndarray of str
        Per band, the reference used (a profile's bands: every source of the profile).
    gaps : tuple of Gap
    """

    case: str
    kind: str
    candidates: tuple
    points: np.ndarray
    columns: dict
    point_sources: np.ndarray
    centres: np.ndarray
    levels: np.ndarray
    band_sources: np.ndarray
    gaps: tuple = ()

    @property
    def summary(self) -> str:
        """The references used and on how many bands (cosine) or points, e.g.
        "fem/fine: 11 bands; boussinesq/fine: 7 bands"."""
        src, unit = (
            (self.band_sources, "bands") if self.kind == "cosine" else (self.point_sources, "")
        )
        unit = unit or {"profile": "positions", "amplitude": "amplitudes"}.get(self.kind, "points")
        parts = []
        for name in (_name(r) for r in self.candidates):
            if np.any(src == name):
                parts.append(f"{name}: {int(np.sum(src == name))} {unit}")
        return "; ".join(parts) or "none"

    def source_of_band(self, centre: float) -> str:
        """The reference used in the band ``centre`` ("" where none)."""
        i = np.flatnonzero(np.isclose(self.centres, centre, rtol=0.03))
        return str(self.band_sources[i[0]]) if i.size else ""


def _candidates(case, directory, exclude) -> list[tuple[str, str]]:
    refs = [r for r in references_for(case, directory=directory) if r[0] not in exclude]
    if not refs:
        raise store.ReferenceDataError(
            f"no reference stored for case {case!r} (looked for {REFERENCES}, less "
            f"{sorted(exclude)}); generate it with 'contact-filters reference generate "
            f"--case {case}'"
        )
    return refs


def case_reference(
    case: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    exclude=(),
    candidates=None,
    skip_unconverged: bool = True,
) -> CaseReference:
    """The reference of ``case`` assembled from the stored references (module docstring).

    Parameters
    ----------
    case : str
        A case of :data:`validation.cases.CASES` (cosine, profile or amplitude kind).
    directory : path
        Stored reference data.
    exclude : iterable of str
        Reference models not to use (the model being compared, when it is one).
    candidates : sequence of (model, level), optional
        Use these (in this order) instead of the stored :data:`REFERENCES`.
    skip_unconverged : bool
        Skip a reference in the bands where its fine level is declared unconverged.

    Returns
    -------
    CaseReference

    Raises
    ------
    validation.store.ReferenceDataError
        When no reference is stored for the case.
    """
    k = kind(case)
    if k == "other":
        raise ValueError(f"case {case!r} is compared with the analytic solution (hertz_errors)")
    exclude = set(exclude)
    refs = (
        [tuple(r) for r in candidates]
        if candidates is not None
        else _candidates(case, Path(directory), exclude)
    )
    data = {r: _load(case, *r, directory)[0] for r in refs}
    col0 = cases.CASES[case].columns[0]
    columns = cases.CASES[case].columns
    points = _unique(np.concatenate([np.asarray(d[col0], dtype=float) for d in data.values()]))
    src = np.full(points.shape, "", dtype=object)
    comp = {c: np.full(points.shape, np.nan) for c in columns}
    centres, levels, bsrc = np.empty(0), np.empty(0), np.empty(0, dtype=object)

    def take(ref, idx_points):
        d = data[ref]
        j = _match(d[col0], points[idx_points])
        ok = j >= 0
        sel = idx_points[ok]
        for c in columns:
            comp[c][sel] = np.asarray(d[c], dtype=float)[j[ok]]
        src[sel] = _name(ref)

    if k == "cosine":
        centres, members = _band_members(case, points)
        levels = np.full(centres.shape, np.nan)
        bsrc = np.full(centres.shape, "", dtype=object)
        for b, (c, fs) in enumerate(zip(centres, members, strict=True)):
            for ref in refs:
                if skip_unconverged and unconverged_bands(case, [c], ref[0])[0]:
                    continue
                lv = _band_level(data[ref], fs, c)
                if np.isfinite(lv):
                    levels[b], bsrc[b] = lv, _name(ref)
                    idx = np.flatnonzero(np.isin(np.round(points, 12), np.round(fs, 12)))
                    take(ref, idx[src[idx] == ""])
                    break
        rest = np.flatnonzero(src == "")  # points in no complete band: first holder
        for ref in refs:
            take(ref, rest[src[rest] == ""])
    else:
        for ref in refs:
            take(ref, np.flatnonzero(src == ""))
        if k == "profile":
            composite = {c: comp[c] for c in columns}
            centres, levels = _profile_levels(case, composite)
            used = [_name(r) for r in refs if np.any(src == _name(r))]
            bsrc = np.full(centres.shape, "+".join(used), dtype=object)
    ref = CaseReference(case, k, tuple(refs), points, comp, src, centres, levels, bsrc)
    return _with_gaps(ref, data, directory)


def level_reference(
    case: str, model: str, level: str, *, directory: Path = store.REFERENCE_DIR
) -> CaseReference | None:
    """The reference of one level of ``model`` against its own finer levels: per band or
    point the finest stored level finer than ``level`` (None when ``level`` is the finest
    stored). This is how a reference model's own levels are judged (their convergence)."""
    order = stored_levels(case, model, directory=directory)
    finer = order[: order.index(level)] if level in order else ()
    if not finer:
        return None
    return case_reference(
        case,
        directory=directory,
        candidates=[(model, lv) for lv in finer],
        skip_unconverged=False,
    )


def _where_bands(c: np.ndarray) -> str:
    n = c.size
    return f"band{'s' if n > 1 else ''} {c[0]:.2g}" + (f"-{c[-1]:.2g} ({n} bands)" if n > 1 else "")


def _where_points(k: str, sel: np.ndarray, held: np.ndarray, points, holder: str) -> str:
    """The gap points in words: how many, and where the first reference's points are."""
    unit = {"profile": "positions", "amplitude": "amplitudes"}.get(k, "points")
    text = f"{int(sel.sum())} of {points.size} {unit}"
    if held.any():
        scale, u = (1e3, "mm") if k == "profile" else (1e6, "um")
        lo, hi = points[held].min() * scale, points[held].max() * scale
        text += f"; {holder} holds {int(held.sum())} in {lo:.3g} ... {hi:.3g} {u}"
    return text


def _finer_of(case, ref, directory) -> tuple[str, str] | None:
    """The next finer stored level of a reference (model, level), or None."""
    order = stored_levels(case, ref[0], directory=directory)
    i = order.index(ref[1]) if ref[1] in order else 0
    return (ref[0], order[i - 1]) if i > 0 else None


def _with_gaps(ref: CaseReference, data: dict, directory) -> CaseReference:
    """``ref`` with its :class:`Gap` records (where its first candidate is not used)."""
    first = ref.candidates[0]
    fname = _name(first)
    out = []
    if ref.kind == "cosine":
        _, members = _band_members(ref.case, ref.points)
        used = ref.band_sources == fname
        groups: list[list[int]] = []
        for b in np.flatnonzero(~used):
            held = np.isfinite(_band_level(data[first], members[b], ref.centres[b]))
            key = ("not converged" if held else "not stored", ref.band_sources[b])
            if groups and groups[-1][0] == key and groups[-1][-1] == b - 1:
                groups[-1].append(b)
            else:
                groups.append([key, b])
        for key, *idx in groups:
            idx = np.array(idx)
            reason, stand = key
            out.append(_cosine_gap(ref, data, first, idx, reason, stand or "none", directory))
    else:
        sel = ref.point_sources != fname
        if sel.any():
            stands = [s for s in dict.fromkeys(ref.point_sources[sel]) if s] or ["none"]
            out.append(_point_gap(ref, data, first, sel, "+".join(stands), directory))
    return dataclasses.replace(ref, gaps=tuple(out))


def _band_difference(a, b, members, centres, idx) -> float:
    """Largest |level(a) - level(b)| [dB] over the bands ``idx`` both hold (NaN if none);
    ``b`` may be an array of band levels instead of a stored curve."""
    d = [
        abs(
            _band_level(a, members[i], centres[i])
            - (b[i] if isinstance(b, np.ndarray) else _band_level(b, members[i], centres[i]))
        )
        for i in idx
    ]
    return float(np.nanmax(d)) if np.any(np.isfinite(d)) else float("nan")


def _cosine_gap(ref, data, first, idx, reason, stand, directory) -> Gap:
    c = ref.centres[idx]
    _, members = _band_members(ref.case, ref.points)
    fname = _name(first)
    values: dict = {}
    parts = []
    sref = tuple(stand.split("/")) if stand != "none" else None
    scols = _load(ref.case, *sref, directory)[0] if sref is not None else None

    def put(key, a, b, bands_, text):
        v = _band_difference(a, b, members, ref.centres, bands_)
        if np.isfinite(v):
            values[key] = v
            parts.append(text.format(v=v))

    if reason == "not converged":
        values["declared_dB"] = float(np.nanmax([_declared(ref.case, first[0], ci) for ci in c]))
        parts.append(f"{fname} declared unconverged by {values['declared_dB']:.3g} dB ")
        finer = _finer_of(ref.case, first, directory)
        if finer is not None:
            fcols = _load(ref.case, *finer, directory)[0]
            put(
                "fine_vs_finer_dB",
                data[first],
                fcols,
                idx,
                f"(stored: {{v:.3g}} dB against {_name(finer)})",
            )
            if scols is not None:
                put(
                    "stand_in_vs_finer_dB",
                    scols,
                    fcols,
                    idx,
                    f"; {stand} is within {{v:.3g}} dB of {_name(finer)} there",
                )
    elif scols is not None:
        parts.append(f"{fname} not stored there")
        both = np.flatnonzero(ref.band_sources == fname)
        put(
            "stand_in_vs_reference_dB",
            scols,
            ref.levels,
            both,
            f"; {stand} agrees with it within {{v:.3g}} dB over the {len(both)} bands "
            f"{fname} holds",
        )
        finer = _finer_of(ref.case, sref, directory)
        if finer is not None:
            fcols = _load(ref.case, *finer, directory)[0]
            put(
                "stand_in_convergence_dB",
                scols,
                fcols,
                idx,
                f" and is converged to {{v:.3g}} dB against {_name(finer)} in the gap",
            )
    else:
        parts.append(f"{fname} not stored there and no other reference holds these bands")
    return Gap(ref.case, fname, reason, _where_bands(c), stand, "".join(parts), values)


def _point_gap(ref, data, first, sel, stand, directory) -> Gap:
    fname = _name(first)
    col0 = cases.CASES[ref.case].columns[0]
    held = ref.point_sources == fname
    where = _where_points(ref.kind, sel, held, ref.points, fname)
    values: dict = {}
    parts = [f"{fname} not stored there"]
    sref = tuple(stand.split("/")) if "/" in stand and "+" not in stand else None
    if sref is not None:
        scols = _load(ref.case, *sref, directory)[0]
        fcols = data[first]
        j = _match(scols[col0], fcols[col0])
        ok = j >= 0
        if ok.any():
            if ref.kind == "profile":
                d = np.abs(scols["q_m"][j[ok]] - fcols["q_m"][ok])
                values["stand_in_vs_reference_um"] = 1e6 * float(d.max())
                parts.append(
                    f"; {stand} agrees with it within "
                    f"{values['stand_in_vs_reference_um']:.3g} um in q at the {int(ok.sum())} "
                    "positions both hold"
                )
            else:
                d = [
                    np.abs(scols[c][j[ok]] / fcols[c][ok] - 1)
                    for c in cases.CASES[ref.case].columns[1:]
                ]
                values["stand_in_vs_reference_pct"] = 100 * float(np.max(d))
                parts.append(
                    f"; {stand} agrees with it within "
                    f"{values['stand_in_vs_reference_pct']:.3g} % at the {int(ok.sum())} points "
                    "both hold"
                )
        finer = _finer_of(ref.case, sref, directory)
        if finer is not None and ref.kind == "profile":
            fc = _load(ref.case, *finer, directory)[0]
            j = _match(fc[col0], ref.points[sel])
            ok = j >= 0
            if ok.any():
                d = np.abs(fc["q_m"][j[ok]] - ref.columns["q_m"][sel][ok])
                values["stand_in_convergence_um"] = 1e6 * float(d.max())
                parts.append(
                    f" and is converged to {values['stand_in_convergence_um']:.3g} um against "
                    f"{_name(finer)} in the gap"
                )
        if ref.kind == "profile" and ref.levels.size:
            _, ls = _profile_levels(ref.case, scols)
            if ls.size == ref.levels.size:
                values["band_effect_dB"] = float(np.nanmax(np.abs(ls - ref.levels)))
                parts.append(
                    f"; the {fname} positions move the band levels by at most "
                    f"{values['band_effect_dB']:.2g} dB from {stand} alone"
                )
    return Gap(ref.case, fname, "not stored", where, stand, "".join(parts), values)


def gaps(*, directory: Path = store.REFERENCE_DIR) -> list[Gap]:
    """Every gap of every compared case's reference (:func:`case_reference`)."""
    out = []
    for case in cases.CASES:
        if kind(case) == "other":
            continue
        try:
            out += list(case_reference(case, directory=directory).gaps)
        except store.ReferenceDataError:
            continue
    return out


# --- comparisons -----------------------------------------------------------------------------
@dataclass(frozen=True)
class BandComparison:
    """A model's banded filter effect against the reference's.

    Attributes
    ----------
    case, model, reference : str
        Case, compared model and reference (the references used and on how many bands,
        :attr:`CaseReference.summary`).
    centres : ndarray
        Band centres (f_ND).
    model_dB, reference_dB : ndarray
        Band filter effects [dB].
    sources : ndarray of str
        The reference ("model/level") used in each band.
    """

    case: str
    model: str
    reference: str
    centres: np.ndarray
    model_dB: np.ndarray
    reference_dB: np.ndarray
    sources: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object))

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


def _explicit(case, reference, directory) -> CaseReference:
    return case_reference(case, directory=directory, candidates=[tuple(reference)])


def _resolve(case, model, directory, reference) -> CaseReference:
    """``reference`` as a :class:`CaseReference`: as given, a (model, level) alone, or by
    default every stored reference but ``model`` itself."""
    if isinstance(reference, CaseReference):
        return reference
    if reference is not None:
        return _explicit(case, reference, directory)
    return case_reference(case, directory=directory, exclude={model})


def _reference_of(case, model, level, directory, reference) -> CaseReference | None:
    """The reference a (model, level) is judged against: ``reference`` when given; the
    model's own finer levels for the first reference model; else every stored reference
    but the model itself."""
    if reference is not None:
        return _explicit(case, reference, directory)
    if model == REFERENCES[0][0] and info(model).reference:
        return level_reference(case, model, level, directory=directory)
    return case_reference(case, directory=directory, exclude={model})


def band_comparison(
    case: str,
    model: str,
    level: str | None = None,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: CaseReference | tuple[str, str] | None = None,
) -> BandComparison:
    """Banded filter effect of ``model`` at ``level`` (default: its stored level) against
    a reference (default: :func:`case_reference` without the model itself), over the bands
    both hold, less the bands where the model's own fine level is declared unconverged.

    A cosine case compares the band levels smoothed from the same f_ND samples (|H|^2
    averaged over each band, README, Definitions); a profile case the band level of q
    minus that of r over the whole profile (NaN bands where the reference does not hold
    the whole profile)."""
    level = level or MODELS[model]
    ref = _resolve(case, model, directory, reference)
    mcols, _ = _load(case, model, level, directory)
    if ref.kind == "cosine":
        _, members = _band_members(ref.case, ref.points)
        lm = np.array(
            [_band_level(mcols, fs, c) for c, fs in zip(ref.centres, members, strict=True)]
        )
        keep = np.isfinite(lm) & np.isfinite(ref.levels)
        # not where the model's own stored level is declared unconverged against another
        # reference (its convergence against its own finer level is compared there)
        own = np.array([s.split("/")[0] == model for s in ref.band_sources], dtype=bool)
        declared = unconverged_bands(case, ref.centres, model) & (level == MODELS[model])
        keep &= ~(declared & ~own)
        c, lr, src = ref.centres[keep], ref.levels[keep], ref.band_sources[keep]
        lm = lm[keep]
    elif ref.kind == "profile":
        c, lm = _profile_levels(case, mcols)
        if ref.levels.size == lm.size and ref.levels.size:
            lr, src = ref.levels, ref.band_sources
        else:
            lr, src = np.full(lm.shape, np.nan), np.full(lm.shape, "", dtype=object)
    else:
        raise ValueError(f"case {case!r} has no bands (kind {ref.kind!r})")
    return BandComparison(case, model, ref.summary, c, lm, lr, src)


def point_errors(
    case: str,
    model: str,
    level: str | None = None,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: CaseReference | tuple[str, str] | None = None,
) -> dict:
    """Pointwise errors of ``model`` against a reference (default as in
    :func:`band_comparison`) at the points both hold.

    Returns
    -------
    dict
        ``points`` (coordinates), ``sources`` (reference per point), ``reference``
        (summary); for a cosine or profile case ``error_m`` (model - reference q [m]; a
        cosine takes the larger of crest and trough) and ``max_error_m``; for an
        amplitude case ``crest_error``, ``trough_error`` (F_model / F_reference - 1) and
        ``max_error`` [-]; a cosine case also ``max_relative_error``, the largest
        |q - q_ref| / A [-] (A the cosine amplitude).
    """
    level = level or MODELS[model]
    ref = _resolve(case, model, directory, reference)
    mcols, _ = _load(case, model, level, directory)
    col0 = cases.CASES[case].columns[0]
    j = _match(ref.points, mcols[col0])
    ok = (j >= 0) & (ref.point_sources[np.maximum(j, 0)] != "")
    jj = j[ok]
    out = {"points": ref.points[jj], "sources": ref.point_sources[jj], "reference": ref.summary}
    if ref.kind == "amplitude":
        for side in ("crest", "trough"):
            c = f"F_{side}_N"
            out[f"{side}_error"] = mcols[c][ok] / ref.columns[c][jj] - 1
        both = np.abs(np.concatenate([out["crest_error"], out["trough_error"]]))
        out["max_error"] = float(np.max(both)) if both.size else float("nan")
        return out
    qcols = ("q_crest_m", "q_trough_m") if ref.kind == "cosine" else ("q_m",)
    err = np.array([mcols[c][ok] - ref.columns[c][jj] for c in qcols])
    k = np.argmax(np.abs(err), axis=0)
    out["error_m"] = err[k, np.arange(err.shape[1])] if err.size else np.empty(0)
    out["max_error_m"] = float(np.max(np.abs(err))) if err.size else float("nan")
    if ref.kind == "cosine":
        amp = ref.columns["amplitude_m"][jj]
        out["max_relative_error"] = (
            float(np.max(np.abs(out["error_m"]) / amp)) if amp.size else np.nan
        )
    out["q_m"] = mcols[qcols[0]][ok]
    out["ref_q_m"] = ref.columns[qcols[0]][jj]
    return out


def _seconds_per_position(case: str, cols) -> float:
    """Mean wall time per wheel position [s] of a stored file (a cosine or amplitude point
    is two positions: crest and trough; smooth Hertz two solves)."""
    per_point = 1 if kind(case) == "profile" else 2
    return float(np.mean(cols["wall_time_s"]) / per_point)


def _role(model: str) -> str:
    if model == REFERENCES[0][0] and info(model).reference:
        return "reference: own levels"
    return "reference model" if info(model).reference else "model"


def case_rows(case: str, *, directory: Path = store.REFERENCE_DIR) -> list[dict]:
    """The accuracy table of one case: one row per stored (model, level).

    Each registered model is judged at each stored level: a model that is not a reference
    against the case's reference (:func:`case_reference`); a reference model against the
    other references (the Boussinesq solver against the finite elements where they are
    stored); the first reference model (the finite elements) against its own finest
    stored level per band or point (its convergence: coarse and fine against finer where
    stored; the finest level gets no error).

    Returns
    -------
    list of dict
        ``case``, ``model``, ``level``, ``role``, ``reference`` (the references used and
        on how many bands or points), ``compared`` (bands or points compared),
        ``max_dB``, ``rms_dB`` (band error), ``max_q_error_um`` (largest |q - q_ref|
        [um] at the points compared), ``q_error_of_amplitude_pct`` (a cosine case: the
        largest |q - q_ref| / A [%]), ``force_error_pct`` (largest |F/F_ref - 1| [%]),
        ``seconds_per_position`` [s]; NaN where not applicable.
    """
    k = kind(case)
    rows = []
    for model in names():
        for level in stored_levels(case, model, directory=directory):
            cols, _ = _load(case, model, level, directory)
            row = {
                "case": case,
                "model": model,
                "level": level,
                "role": _role(model),
                "reference": "",
                "compared": "",
                "max_dB": np.nan,
                "rms_dB": np.nan,
                "max_q_error_um": np.nan,
                "q_error_of_amplitude_pct": np.nan,
                "force_error_pct": np.nan,
                "seconds_per_position": _seconds_per_position(case, cols),
            }
            try:
                ref = _reference_of(case, model, level, directory, None)
            except store.ReferenceDataError:
                ref = None
            if ref is None:
                row["reference"] = "none (finest level stored)" if info(model).reference else "none"
                rows.append(row)
                continue
            p = point_errors(case, model, level, directory=directory, reference=ref)
            row["reference"] = ref.summary
            if k == "amplitude":
                row["force_error_pct"] = 100 * p["max_error"]
                row["compared"] = f"{p['points'].size} amplitudes"
            else:
                row["max_q_error_um"] = 1e6 * p["max_error_m"]
                row["q_error_of_amplitude_pct"] = 100 * p.get("max_relative_error", np.nan)
                b = band_comparison(case, model, level, directory=directory, reference=ref)
                n = int(np.sum(np.isfinite(b.error_dB)))
                if n:
                    row["max_dB"], row["rms_dB"] = b.max_error_dB, b.rms_error_dB
                unit = "positions" if k == "profile" else "f_ND points"
                row["compared"] = f"{n} bands, {p['points'].size} {unit}"
            rows.append(row)
    return rows


def accuracy_table(*, directory: Path = store.REFERENCE_DIR) -> list[dict]:
    """:func:`case_rows` of every case with a stored reference (the smooth Hertz case is
    compared with the analytic solution: :func:`hertz_errors`)."""
    rows = []
    for case in cases.CASES:
        if kind(case) == "other":
            continue
        try:
            case_reference(case, directory=directory)
        except store.ReferenceDataError:
            continue
        rows += case_rows(case, directory=directory)
    return rows


# --- the seed's figure comparisons -------------------------------------------------------------
def fig6_comparison(
    curvature_ratio_tag: str,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
) -> BandComparison:
    """Seed Fig. 6 analogue: one-third-octave cosine filter effect of ``model`` against the
    reference at a curvature ratio (tag "10", "1" or "0p3"): :func:`band_comparison`
    (default reference: :func:`case_reference`; ``reference`` (model, level) uses that one
    alone, less the bands where it is declared unconverged)."""
    return band_comparison(
        f"fig6_cr{curvature_ratio_tag}", model, directory=directory, reference=reference
    )


def fig8_comparison(
    load_kN: float,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
) -> BandComparison:
    """Seed Fig. 8 analogue: dipped-joint filter effect (band level of q minus that of r over
    the whole profile) of ``model`` against the reference at 25, 50 or 100 kN
    (:func:`band_comparison`; by default the composite q of :func:`case_reference`)."""
    return band_comparison(f"dipped_{load_kN:g}kN", model, directory=directory, reference=reference)


def dipped_point_comparison(
    load_kN: float,
    model: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    reference: tuple[str, str] | None = None,
    level: str | None = None,
) -> dict:
    """Equivalent roughness of ``model`` against the reference at the positions both hold
    (``reference`` (model, level): that one alone, e.g. the finite elements at their
    positions; default: the composite of :func:`case_reference`).

    Returns
    -------
    dict
        ``x_c_m``, ``q_m`` (model), ``ref_q_m``, ``error_m`` (model - reference) [m],
        ``max_error_m`` [m], ``sources`` (reference per position) and ``reference``.
    """
    case = f"dipped_{load_kN:g}kN"
    p = point_errors(case, model, level, directory=directory, reference=reference)
    return {
        "x_c_m": p["points"],
        "q_m": p["q_m"],
        "ref_q_m": p["ref_q_m"],
        "error_m": p["error_m"],
        "max_error_m": p["max_error_m"],
        "sources": p["sources"],
        "reference": p["reference"],
    }


def fig5_comparison(
    model: str, *, directory: Path = store.REFERENCE_DIR, reference: tuple[str, str] | None = None
) -> dict[str, np.ndarray]:
    """Seed Fig. 5 analogue: blocked force on crest and trough against amplitude, with the
    relative force error of ``model`` against the reference [-] (default: per amplitude
    the first stored reference, :func:`case_reference`)."""
    case = "fig5_load_amplitude"
    p = point_errors(case, model, directory=directory, reference=reference)
    ref = _resolve(case, model, directory, reference)
    j = _match(ref.points, p["points"])
    mc, _ = _load(case, model, MODELS[model], directory)
    i = _match(mc["amplitude_m"], p["points"])
    return {
        "amplitude_m": p["points"],
        "reference": p["reference"],
        "sources": p["sources"],
        "F_crest_N": mc["F_crest_N"][i],
        "F_trough_N": mc["F_trough_N"][i],
        "ref_F_crest_N": ref.columns["F_crest_N"][j],
        "ref_F_trough_N": ref.columns["F_trough_N"][j],
        "crest_error": p["crest_error"],
        "trough_error": p["trough_error"],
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


# --- curves of the figure analogues --------------------------------------------------------
def _stored(case: str, directory: Path):
    """(model, columns) of every model stored for ``case`` at its level, registry order."""
    for model, level in MODELS.items():
        if available(case, model, level, directory=directory):
            yield model, _load(case, model, level, directory)[0]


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
        holding the whole profile (:func:`dipped_levels`); ``cosine``: (reference, centres,
        levels) of the CR 10 cosine reference (:func:`case_reference`), or None; ``cusp``:
        where a reference is stored at part of the profile only (the finite elements
        across the cusp), {``reference``, ``semi_length_m``, ``models``: model -> (x_c [m],
        q - r [m]) at that reference's positions}, else None.
    """
    case = f"dipped_{load_kN:g}kN"
    out: dict = {"levels": {}, "cosine": None, "cusp": None}
    for model, c in _stored(case, directory):
        c_, lv = _profile_levels(case, c)
        if lv.size:
            out["levels"][model] = (c_, lv)
    try:
        ref = case_reference("fig6_cr10", directory=directory)
        out["cosine"] = (ref.summary, ref.centres, ref.levels)
    except store.ReferenceDataError:
        pass
    partial = [r for r in references_for(case, directory=directory) if r[0] not in out["levels"]]
    if partial:
        rc, _ = _load(case, *partial[0], directory)
        cusp = {}
        for model, cols in _stored(case, directory):
            j = _match(cols["x_c_m"], rc["x_c_m"])
            ok = j >= 0
            cusp[model] = (rc["x_c_m"][ok], cols["q_m"][j[ok]] - rc["r_m"][ok])
        out["cusp"] = {
            "reference": _name(partial[0]),
            "semi_length_m": cases.CASES[case].scene.semi_length,
            "models": cusp,
        }
    return out


if __name__ == "__main__":
    for row in accuracy_table():
        print(row)
    for g in gaps():
        print(g)
    print("the figure analogues are drawn by 'contact-filters report'")
