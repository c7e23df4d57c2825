"""Model selection: the cheapest model whose measured error meets a tolerance
("model no more than a scene needs", the README's Definitions; issue 5, item 6).

The roughness is described by its one-third-octave content against f_ND = 2a/lambda:
in each band with significant energy (within ``dynamic_range_dB`` of the strongest
band) its curvature ratio CR = 1/(A k^2 R) is estimated from the band amplitude
A = sqrt(2) x band rms. The stability map (:mod:`validation.stability`) gives each
model's measured band error at the nearest stored (CR, f_ND) cell, taking the
smaller stored CR when between two (the conservative side: errors grow as CR falls).
Each map cell names the reference it was measured against (the finite elements where
a stored Fig. 6 case holds them, :mod:`validation.stability`); the recommendation names
the references behind each model's worst cell. The recommended model is the cheapest
(registry cost per position, :func:`filters.models.cheapest_first`) whose error in every
significant band is within the tolerance; if none of the mapped fast models meets it,
the cheapest reference model is recommended (the Boussinesq solver: its agreement with
the FE reference is checked in ``pytest validation/``), and the dearest reference model
(the finite elements) for scenes beyond the map.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from filters import _validate as v
from filters import bands
from filters.models import cheapest_first, info, names
from filters.scene import Scene

from . import stability, store

__all__ = ["Recommendation", "recommend", "roughness_regime"]


@dataclass(frozen=True)
class Recommendation:
    """The model picked for a scene and roughness, and why.

    Attributes
    ----------
    model : str
        Registered name of the recommended model.
    reason : str
        One sentence per decision: which bands mattered and each cheaper model's error.
    errors_dB : dict
        Largest mapped band error of each mapped model over the significant bands [dB]
        (NaN where the map has no value).
    bands : ndarray
        Significant band centres (f_ND) and ``curvature_ratios`` their estimated CR.
    references : dict
        Per mapped model, the reference of the map cell that gave its largest error ("" if
        none).
    """

    model: str
    reason: str
    errors_dB: dict
    bands: np.ndarray
    curvature_ratios: np.ndarray
    references: dict = field(default_factory=dict)


def roughness_regime(
    scene: Scene, x, r, *, dynamic_range_dB: float = 20.0
) -> tuple[np.ndarray, np.ndarray]:
    """Significant f_ND bands of a profile and their curvature ratio estimates.

    Returns
    -------
    centres : ndarray
        f_ND band centres within ``dynamic_range_dB`` of the strongest band in 0.1 ... 5.
    cr : ndarray
        CR = 1/(A k^2 R) with A = sqrt(2) x band rms and k = 2 pi / lambda at the centre.
    """
    x, r, _ = v.profile(x, r)
    c, lv = bands.band_levels(x, r, axis="f_nd", semi_length=scene.semi_length)
    keep = (c >= 0.1 * 10**-0.05) & (c <= 5.0 * 10**0.05) & np.isfinite(lv)
    c, lv = c[keep], lv[keep]
    if c.size == 0:
        raise ValueError("the profile resolves no band of f_ND in 0.1 ... 5: lengthen or refine it")
    sig = lv >= lv.max() - dynamic_range_dB
    amp = np.sqrt(2.0) * 1e-6 * 10 ** (lv[sig] / 20)
    k = 2 * np.pi * c[sig] / (2 * scene.semi_length)
    return c[sig], 1.0 / (amp * k**2 * scene.wheel_radius)


def recommend(
    scene: Scene, x, r, *, tolerance_dB: float, directory: Path = store.REFERENCE_DIR
) -> Recommendation:
    """Recommend the cheapest model whose mapped error meets ``tolerance_dB`` [dB] > 0.

    Examples
    --------
    A long, gentle cosine is handled by the window within 1 dB:

    >>> import numpy as np
    >>> from filters import Scene, roughness
    >>> s = Scene(approach=40e-6)
    >>> x = np.arange(20000) * 5e-5
    >>> r = roughness.cosine(x, amplitude=2e-6, wavelength=0.04)
    >>> recommend(s, x, r, tolerance_dB=1.0).model
    'window'
    """
    tol = v.positive("tolerance_dB", tolerance_dB)
    centres, crs = roughness_regime(scene, x, r)
    m = stability.load(directory=directory)
    map_crs = np.unique(m["cr"])
    map_fs = np.unique(m["f_nd"])
    errors, refs = {}, {}
    for j, model in enumerate(m["models"]):
        worst, refs[model] = 0.0, ""
        for c, cr in zip(centres, crs, strict=True):
            below = map_crs[map_crs <= cr]
            cr_cell = below.max() if below.size else map_crs.min()
            f_cell = map_fs[np.argmin(np.abs(np.log(map_fs / c)))]
            k = np.flatnonzero((m["cr"] == cr_cell) & (m["f_nd"] == f_cell))[0]
            e = m["error_dB"][k, j] if m["status"][k, j] < 3 else np.inf
            if cr < map_crs.min() or not np.isfinite(e):
                e = np.inf
            if float(e) >= worst:
                refs[model] = m["references"][int(m["reference"][k])]
            worst = max(worst, float(e))
        errors[model] = worst
    order = cheapest_first(names())
    for model in order:
        if model in errors and errors[model] <= tol:
            cheaper = ", ".join(
                f"{mm} {errors[mm]:.2g} dB" for mm in order[: order.index(model)] if mm in errors
            )
            reason = (
                f"{model}: its largest mapped band error over the significant bands "
                f"(f_ND {centres.min():.2g}-{centres.max():.2g}, CR down to "
                f"{crs.min():.2g}) is {errors[model]:.2g} dB <= {tol:g} dB (against "
                f"{refs[model] or 'the map reference'})"
                + (
                    f"; cheaper models exceed it ({cheaper})"
                    if cheaper
                    else "; it is the cheapest model"
                )
            )
            return Recommendation(model, reason, errors, centres, crs, refs)
    references = cheapest_first(names(reference=True))
    if crs.min() < map_crs.min():
        model = references[-1]
        reason = (
            f"the roughness reaches CR {crs.min():.2g}, below the map's smallest "
            f"{map_crs.min():g}: outside the mapped range, use model {model!r} "
            f"({info(model).title})"
        )
    else:
        model = references[0]
        reason = (
            "no mapped fast model meets the tolerance ("
            + ", ".join(f"{mm} {e:.2g} dB" for mm, e in errors.items())
            + f"): use model {model!r} ({info(model).title})"
        )
    return Recommendation(model, reason, errors, centres, crs, refs)
