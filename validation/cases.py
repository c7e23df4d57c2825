"""The reference cases, model-independent: each is a list of points answered through the
shared interface (:mod:`filters.models`), so any model can generate any case.

Cases (issue 5; seed Figs 5, 6, 8):

``hertz_smooth``
    Smooth rail, circular (R = R_t = 0.46 m) at delta0 = 40 um and at P0 = 50 kN, and one
    elliptical scene (R_t = 0.3 m) at 50 kN: blocked force at delta0 and approach at P0.
``fig5_load_amplitude``
    Cosine, wavelength 3a, nominal approach 40 um, wheel on crest and trough, amplitudes
    0 to 50 um (11 values): blocked force.
``fig6_cr10``, ``fig6_cr1``, ``fig6_cr0p3``
    Cosine at constant curvature ratio 10 (seed Fig. 6), 1 and 0.3, delta0 = 40 um,
    f_ND from the lower edge of the 0.1 band to the upper edge of the 5 band, three
    log-equal steps per one-third-octave band (55 values): q on crest and trough at
    constant load, H = (q_crest - q_trough)/(2A). The finite-element reference takes
    every value at CR 10, 1 and 0.3 (the full coverage, :data:`FULL_FEM_CASES`: meshes
    that follow the wavelength, :data:`FEM_LEVELS`), with its smooth solve on the same
    mesh subtracted; at CR 10 its finer level takes only the 8 values in the 0.63 and 1.0
    bands, where it converges slowest (:data:`FIG6_FEM_FINER_BANDS`).
``dipped_25kN``, ``dipped_50kN``, ``dipped_100kN``
    Dipped joint (Eq. 16, h = 3 mm, l = 0.5 m) at constant load: q across the whole
    profile, |x_c| <= 0.55 m, spacing a/8. The finite-element reference takes every
    position at the loads stored with the full coverage (:data:`FULL_FEM_CASES`: all
    three), else the 25 positions across the cusp, every a/4 with |x_c| <= 3a; at 100 kN
    also at the finer level, since its fine and coarse levels differ by 0.83 dB in the
    3.98 band (more than the 0.5 dB of ``validation/test_reference.py``); fine and finer
    agree within 0.12 dB.

The finite-element coverage is declared twice, per case (:func:`fem_coverage`):
``"stored"``, the subsets above, and ``"full"``, the generation plan of issue 13: every key
of every Fig. 6 band at the levels of :data:`FEM_LEVELS` (per contact semi-axis and per
wavelength; the finer level in the same two bands at CR 10), and every dipped-joint
position. A case is declared with the full coverage once its full files are stored
(:data:`FULL_FEM_CASES`), so the full files land case by case; the generation of the
others runs with ``CONTACT_FILTERS_FEM_COVERAGE=full``.

Model options per accuracy level are in :data:`LEVELS` (every registered model of
:mod:`filters.models`; the ones without a resolution knob have the single level
"default"), and :func:`stored_level` names the level a model's stored output is compared
at; the reference files are ``validation/reference/<case>__<model>__<level>.{csv,json}``
(:mod:`validation.store`). Which of them are kept is declared here: every case at every
level of every model of :data:`LEVELS` except the combinations :data:`NOT_STORED` lists
with its reason (:data:`STORED`, :func:`stored`); :mod:`validation.manifest` checks the
stored files against that list.
"""

from __future__ import annotations

import contextlib
import dataclasses
import inspect
import math
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from filters import analysis, bands, roughness
from filters.models import get_model, info, names, prepare, timed
from filters.scene import Scene

from . import store

__all__ = [
    "Case",
    "CASES",
    "LEVELS",
    "RUN_OPTIONS",
    "UNCONVERGED_BANDS",
    "FEM_COVERAGE",
    "FULL_FEM_CASES",
    "fem_coverage",
    "level_options",
    "declared_options",
    "NOT_STORED",
    "STORED",
    "stored",
    "not_stored_reason",
    "code_modules",
    "generate",
    "file_stem",
    "load",
    "schema",
    "stored_level",
    "accepts",
    "run_options",
    "scene_record",
]

#: The finite-element coverages (module docstring). The environment variable
#: ``CONTACT_FILTERS_FEM_COVERAGE`` is read at import: "stored" (default) declares every
#: case as its files are stored (:func:`fem_coverage`), "full" declares every case with
#: the full coverage (the generation of the issue-13 files).
FEM_COVERAGES = ("stored", "full")
FEM_COVERAGE = os.environ.get("CONTACT_FILTERS_FEM_COVERAGE", "stored")
if FEM_COVERAGE not in FEM_COVERAGES:
    raise ValueError(
        f"CONTACT_FILTERS_FEM_COVERAGE must be one of {FEM_COVERAGES}, got {FEM_COVERAGE!r}"
    )

#: The cases whose finite-element files of the full coverage are stored (every level the
#: manifest declares for them): these are declared with the full coverage by default.
FULL_FEM_CASES: frozenset[str] = frozenset(
    {"fig6_cr10", "fig6_cr1", "fig6_cr0p3", "dipped_25kN", "dipped_50kN", "dipped_100kN"}
)


def fem_coverage(case: str) -> str:
    """The finite-element coverage declared for ``case``: "full" when the switch says so
    or the case's full files are stored (:data:`FULL_FEM_CASES`), else "stored".

    >>> fem_coverage("fig6_cr10") in FEM_COVERAGES
    True
    """
    return "full" if FEM_COVERAGE == "full" or case in FULL_FEM_CASES else "stored"


#: Finite-element levels per coverage. "full" (issue 13 pilots, CR 10): elements per
#: min(a, b) and per shortest wavelength on the contact face, the wavelength's size down
#: to half a wavelength, the graded bulk's growth per level (:mod:`meshes.block`). In the
#: 1.0 (notch) band at CR 10 the three differ by 0.11 and 0.14 dB (band levels -22.87,
#: -22.76, -22.90 dB; Boussinesq -22.82); at f_ND = 5.62, 205-270 thousand DOFs, 9.5 GB at
#: the fine level.
FEM_LEVELS: dict[str, dict[str, dict]] = {
    "stored": {
        "fine": {"resolution": 6.0},
        "coarse": {"resolution": 4.0},
        "finer": {"resolution": 8.0},
    },
    "full": {
        "fine": {"resolution": 8.0, "per_wavelength": 8.0, "growth": 0.2, "wave_depth": 0.5},
        "coarse": {"resolution": 6.0, "per_wavelength": 6.0, "growth": 0.3, "wave_depth": 0.5},
        "finer": {
            "resolution": 10.0,
            "per_wavelength": 10.0,
            "growth": 0.15,
            "wave_depth": 0.5,
        },
    },
}

#: Accuracy levels of the models with a resolution knob. "fine" is the reference;
#: "finer" (where affordable) and "coarse" show its convergence.
_RESOLUTION_LEVELS: dict[str, dict[str, dict]] = {
    "boussinesq": {
        "fine": {"resolution": 32.0},
        "coarse": {"resolution": 16.0},
        "finer": {"resolution": 64.0},
    },
    "fem": FEM_LEVELS["stored"],  # per case: Case.level_options, :func:`level_options`
}

#: Model options per accuracy level, for every registered model (``validation`` imports
#: ``fem`` first, so the finite elements are registered): the resolution levels above,
#: else the single level "default" (the model's own defaults).
LEVELS: dict[str, dict[str, dict]] = {
    m: _RESOLUTION_LEVELS.get(m, {"default": {}}) for m in names()
}

#: Options that steer how a model runs, not what it computes, set for every model whose
#: calls take them (:func:`run_options`) and kept out of the stored parameters.
RUN_OPTIONS: dict[str, object] = {"progress": False}


def stored_level(model: str) -> str:
    """The level a model's stored output is compared at: "fine" for a reference model
    (registry tag), else "default"."""
    return "fine" if info(model).reference else "default"


def accepts(model: str, option: str) -> bool:
    """True when the calls of ``model`` take the keyword ``option``: a field of the
    model's typed options record ``Options`` (:func:`filters.models.options`), or a named
    keyword of its ``equivalent_roughness`` (a ``**options`` catch-all does not count).

    >>> accepts("boussinesq", "resolution"), accepts("window", "comm")
    (True, False)
    """
    mod = get_model(model)
    record = getattr(mod, "Options", None)
    if dataclasses.is_dataclass(record) and option in {f.name for f in dataclasses.fields(record)}:
        return True
    named = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    params = inspect.signature(mod.equivalent_roughness).parameters
    return option in params and params[option].kind in named


def run_options(model: str, options: Mapping | None = None, **run) -> dict:
    """``options`` plus the :data:`RUN_OPTIONS` (updated by ``run``) that ``model`` takes.

    >>> run_options("window", {})
    {}
    """
    values = {**RUN_OPTIONS, **run}
    return {**(options or {}), **{k: v for k, v in values.items() if accepts(model, k)}}


def file_stem(case: str, model: str, level: str) -> str:
    """Reference file stem ``<case>__<model>__<level>``."""
    return f"{case}__{model}__{level}"


@dataclass(frozen=True)
class Case:
    """A reference case: named points, each answered by ``compute(model, options, key)``.

    Attributes
    ----------
    name, description : str
    columns : tuple of str
        Output columns (units in the names), in order.
    keys : tuple of str
        Point keys (the checkpoint unit).
    compute : callable
        ``compute(model, options, key) -> dict`` of column values for that point.
    parameters : dict
        What defines the case (stored in the sidecar).
    subsets : dict
        Model name -> the keys that model computes, where it cannot afford all of them
        (the finite-element reference; each subset is stated in the case description).
    model_options : dict
        Model name -> options every level of that model uses for this case.
    level_subsets : dict
        (model, level) -> the keys that level computes, where a level is only run where
        it is needed (the finite elements at "finer": the bands the fine level
        converges slowest in, :data:`FIG6_FEM_FINER_BANDS`).
    level_options : dict
        (model, level) -> the options of that level for this case, in place of
        :data:`LEVELS` (the finite elements of a case with the full coverage,
        :data:`FEM_LEVELS`).
    scene : Scene or None
        The scene of every point, for a case with one scene (None: several).
    """

    name: str
    description: str
    columns: tuple[str, ...]
    keys: tuple[str, ...]
    compute: Callable[[str, dict, str], dict] = field(repr=False)
    parameters: dict = field(default_factory=dict)
    subsets: dict = field(default_factory=dict)
    model_options: dict = field(default_factory=dict)
    level_subsets: dict = field(default_factory=dict)
    level_options: dict = field(default_factory=dict)
    scene: Scene | None = None

    def keys_for(self, model: str, level: str | None = None) -> tuple[str, ...]:
        """The keys ``model`` computes at ``level`` (all of them unless a subset is
        declared for the model or for that level)."""
        if (model, level) in self.level_subsets:
            return tuple(self.level_subsets[(model, level)])
        return tuple(self.subsets.get(model, self.keys))

    def partial_level(self, model: str, level: str) -> bool:
        """True when ``level`` covers fewer keys than ``model``'s other levels."""
        return (model, level) in self.level_subsets


def _fem_level_options(coverage: str) -> dict:
    """Case.level_options of the finite elements for a coverage (none for "stored": the
    :data:`LEVELS` are its levels)."""
    if coverage == "stored":
        return {}
    return {("fem", level): dict(opts) for level, opts in FEM_LEVELS[coverage].items()}


def level_options(case: str, model: str, level: str) -> dict:
    """The options of ``model`` at ``level`` for ``case``: the case's own
    (``Case.level_options``) or else :data:`LEVELS`. An unknown case, model or level
    raises ValueError naming the allowed ones.

    >>> level_options("fig6_cr10", "boussinesq", "fine")
    {'resolution': 32.0}
    """
    _plan(case, model, level)  # ValueError naming an unknown case, model or level
    c = CASES[case]
    return dict(c.level_options.get((model, level), LEVELS[model][level]))


def declared_options(case: str, model: str, level: str) -> dict:
    """The options a file ``<case>__<model>__<level>`` is generated with (and records in
    its sidecar's parameters): the case's options for the model, then the level's
    (:func:`level_options`).

    >>> o = declared_options("fig6_cr1", "fem", "coarse")  # the case's, then the level's
    >>> [o[k] for k in ("smooth_offset", "load_rtol", "resolution", "per_wavelength")]
    [True, 1e-07, 6.0, 6.0]
    """
    return _plan(case, model, level)[1]


def scene_record(s: Scene) -> dict:
    """The scene as a JSON record (SI units in the keys), as stored in the sidecars."""
    return {
        "wheel_radius_m": s.wheel_radius,
        "rail_radius_m": s.rail_radius,
        "youngs_modulus_Pa": s.youngs_modulus,
        "poisson_ratio": s.poisson_ratio,
        "load_N": s.load,
        "approach_m": s.approach,
        "semi_length_m": s.semi_length,
        "semi_width_m": s.semi_width,
    }


# --- smooth Hertz ----------------------------------------------------------------------
HERTZ_SCENES = {
    "circular_40um": Scene(wheel_radius=0.46, rail_radius=0.46, approach=40e-6),
    "circular_50kN": Scene(wheel_radius=0.46, rail_radius=0.46, load=50e3),
    "elliptical_50kN": Scene(wheel_radius=0.46, rail_radius=0.3, load=50e3),
}


def _hertz_point(model: str, options: dict, key: str) -> dict:
    s = HERTZ_SCENES[key]
    mod = get_model(model)
    a = max(s.semi_length, s.semi_width)
    dx = s.semi_length / 80
    n = math.ceil(8 * a / dx)
    x = np.arange(-n, n + 1) * dx
    r = np.zeros_like(x)
    f = float(mod.blocked_force(s, x, r, positions=[0.0], **options)[0])
    q = float(mod.equivalent_roughness(s, x, r, positions=[0.0], **options)[0])
    return {
        "rail_radius_m": s.rail_radius,
        "P0_N": s.load,
        "delta0_m": s.approach,
        "F_at_delta0_N": f,
        "delta_at_P0_m": s.approach - q,
    }


def _hertz_case() -> Case:
    return Case(
        "hertz_smooth",
        "smooth rail: blocked force at the Hertz approach and approach at the Hertz load",
        ("rail_radius_m", "P0_N", "delta0_m", "F_at_delta0_N", "delta_at_P0_m"),
        tuple(HERTZ_SCENES),
        _hertz_point,
        {k: scene_record(s) for k, s in HERTZ_SCENES.items()},
    )


# --- Fig. 5 ----------------------------------------------------------------------------
S40 = Scene(wheel_radius=0.46, approach=40e-6)
FIG5_AMPLITUDES = np.linspace(0.0, 50e-6, 11)


def _fig5_point(model: str, options: dict, key: str) -> dict:
    amp = float(key)
    crest, trough = analysis.cosine_response(
        S40,
        model,
        wavelength=3 * S40.semi_length,
        amplitude=amp,
        question="approach",
        options=options,
    )
    return {"amplitude_m": amp, "F_crest_N": crest, "F_trough_N": trough}


def _fig5_case() -> Case:
    return Case(
        "fig5_load_amplitude",
        "cosine, wavelength 3a, delta0 = 40 um: blocked force "
        "with the wheel on a crest and on a trough (seed Fig. 5)",
        ("amplitude_m", "F_crest_N", "F_trough_N"),
        tuple(repr(float(a)) for a in FIG5_AMPLITUDES),
        _fig5_point,
        {"scene": scene_record(S40), "wavelength_m": 3 * S40.semi_length},
        scene=S40,
    )


# --- Fig. 6 ----------------------------------------------------------------------------
def fig6_f_nd(points_per_band: int = 3) -> np.ndarray:
    """f_ND samples of the Fig. 6 cases: log-equal steps over the bands 0.1 ... 5."""

    c = bands.band_centres(0.1, 5.0)
    lo, hi = bands.band_edges(c)
    return np.geomspace(lo[0], hi[-1], points_per_band * c.size + 1)


def _fig6_point(cr: float) -> Callable[[str, dict, str], dict]:
    def point(model: str, options: dict, key: str) -> dict:
        f = float(key)
        lam = 2 * S40.semi_length / f
        amp = roughness.amplitude_for_curvature_ratio(
            wavelength=lam, curvature_ratio=cr, wheel_radius=S40.wheel_radius
        )
        crest, trough = analysis.cosine_response(
            S40, model, wavelength=lam, amplitude=amp, question="load", options=options
        )
        return {
            "f_nd": f,
            "wavelength_m": lam,
            "amplitude_m": amp,
            "q_crest_m": crest,
            "q_trough_m": trough,
            "H": (crest - trough) / (2 * amp),
        }

    return point


#: Highest f_ND of the finite-element Fig. 6 points per curvature ratio (an upper band
#: edge), per coverage. "stored": CR 10 (the seed's figure) to the 1.25 band; CR 1 and
#: 0.3 to the 0.63 band (28 values), which holds the lost trough contact of CR 0.3 (issue
#: 5: above it a point cost minutes on the SNES path). "full": every key, to the upper
#: edge of the 5 band (f_ND = 5.62, wavelength 0.36 a).
FIG6_FEM_MAX_F_ND = {
    "stored": {10.0: 1.42, 1.0: 0.71, 0.3: 0.71},
    "full": dict.fromkeys((10.0, 1.0, 0.3), 5.63),
}


#: Per reference model and case: the Fig. 6 bands (centre f_ND -> measured
#: |fine - partner| [dB], the partner being the finest other level of that model stored in
#: the band) in which the model's fine level is NOT converged to the tolerance of
#: ``validation/test_reference.py`` (0.3 dB, 0.5 dB in dip bands below -15 dB). Empty
#: since CR 10 is stored with the full coverage (:data:`FULL_FEM_CASES`). The entry it
#: had, kept for a case declared with the stored coverage, was the finite elements': in
#: the 1.0 band at CR 10 (the filter notch, -22 dB) resolutions 6 and 8 differ by
#: 0.632 dB (4 and 6 by 1.345 dB): H there is about
#: 0.04-0.12 and the FE resolves it to about 0.005-0.01. Resolution 8 agrees with the
#: Boussinesq reference within 0.02 dB in that band, and the comparisons use the
#: Boussinesq reference there; a strict expected failure in
#: ``validation/test_reference.py`` carries the figure, so a converged FE run shows up as
#: an unexpected pass. (The 0.63 band, 0.346 dB between resolutions 4 and 6, is
#: converged: 6 and 8 differ by 0.081 dB.) With the "full" coverage (:data:`FEM_LEVELS`)
#: none: in that band its three levels differ by 0.11 and 0.14 dB (issue 13 pilots). The
#: entry holds while the case is declared with the stored coverage (:func:`fem_coverage`).
UNCONVERGED_BANDS: dict[str, dict[str, dict[float, float]]] = {
    "fem": {
        case: by_band
        for case, by_band in {"fig6_cr10": {1.0: 0.632}}.items()
        if fem_coverage(case) == "stored"
    }
}


#: Fig. 6 bands (by curvature ratio) the finite elements also compute at the "finer"
#: level; only the f_ND points inside these bands (edges included) are computed at that
#: level: the bands where the coarse and fine levels differ most (the stored coverage:
#: resolutions 4 and 6; the full coverage's pilots, :data:`FEM_LEVELS`: the notch band).
#: Elsewhere the fine level is checked against the coarse one (``validation/
#: test_reference.py``); a band found not converged there gets its finer points here.
FIG6_FEM_FINER_BANDS: dict[float, tuple[float, ...]] = {10.0: (0.63, 1.0)}


def _keys_in_bands(keys: tuple[str, ...], nominal) -> tuple[str, ...]:
    """The keys (f_ND) inside the one-third-octave bands of the ``nominal`` centres,
    band edges included (the band average uses the samples on its edges)."""
    exact = bands.band_centres(0.1, 5.0)
    exact = exact[[np.argmin(np.abs(np.log(exact / c))) for c in nominal]]
    lo, hi = bands.band_edges(exact)
    eps = 1e-9
    return tuple(
        k for k in keys if np.any((lo * (1 - eps) <= float(k)) & (float(k) <= hi * (1 + eps)))
    )


def _fig6_case(cr: float) -> Case:
    name = f"fig6_cr{cr:g}".replace(".", "p")
    coverage = fem_coverage(name)
    f_max = FIG6_FEM_MAX_F_ND[coverage][cr]
    keys = tuple(repr(float(f)) for f in fig6_f_nd())
    finer = FIG6_FEM_FINER_BANDS.get(cr)
    return Case(
        name,
        f"cosine at curvature ratio {cr:g}, delta0 = 40 um: q at "
        "constant load on crest and trough, H = (q_crest - q_trough)/(2A) "
        "(seed Fig. 6)",
        ("f_nd", "wavelength_m", "amplitude_m", "q_crest_m", "q_trough_m", "H"),
        keys,
        _fig6_point(cr),
        {"scene": scene_record(S40), "curvature_ratio": cr, "fem_max_f_nd": f_max},
        subsets={"fem": tuple(k for k in keys if float(k) <= f_max)},
        # q of a few nm: the smooth solve on the same mesh cancels the discretisation's
        # smooth error, and the load balance must fix the approach to 0.01 nm
        model_options={"fem": {"smooth_offset": True, "load_rtol": 1e-7}},
        level_subsets={("fem", "finer"): _keys_in_bands(keys, finer)} if finer else {},
        level_options=_fem_level_options(coverage),
        scene=S40,
    )


# --- Fig. 8 ----------------------------------------------------------------------------
DIPPED_LOADS = (25e3, 50e3, 100e3)
DIPPED_EXTENT = 0.55  # |x_c| <= this [m]
DIPPED_CHUNK = 40  # positions per checkpointed sweep
#: Finite-element positions of the dipped cases: every a/4 across the cusp, |x_c| <= 3a,
#: in sweeps of DIPPED_FEM_CHUNK positions (the FE costs 10-60 s per position).
DIPPED_FEM_EXTENT = 3.0
DIPPED_FEM_CHUNK = 5
#: The finite-element coverage of the dipped cases (:data:`FEM_COVERAGE`): its keys
#: (None: every chunk of DIPPED_CHUNK positions, the whole profile) and the positions
#: sharing one mesh (group_span, in contact semi-lengths a). "stored": the cusp chunks, one
#: mesh per chunk of 5; "full": every position, one mesh per chunk of 40 (39 a / 8 wide).
DIPPED_FEM = {
    "stored": {"keys": "cusp", "group_span": 1.0, "positions": "every a/4 with |x_c| <= 3a"},
    "full": {"keys": None, "group_span": 5.0, "positions": "every position"},
}


def dipped_profile(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Grid, roughness and wheel positions of a dipped-joint case."""
    a = scene.semi_length
    dx = 2 * a / 160
    n = math.ceil((DIPPED_EXTENT + 12 * a) / dx)
    x = np.arange(-n, n + 1) * dx
    r = roughness.dipped_joint(x, depth=3e-3, half_length=0.5)
    step = 10  # positions every 10 samples = a/8 (dx = a/80)
    m = math.floor(DIPPED_EXTENT / (step * dx))
    positions = np.arange(-m, m + 1) * step * dx
    return x, r, positions


def dipped_fem_positions(scene: Scene) -> np.ndarray:
    """Wheel positions [m] of the finite-element dipped points: every a/4, |x_c| <= 3a."""
    a = scene.semi_length
    _, _, positions = dipped_profile(scene)
    keep = np.abs(positions) <= DIPPED_FEM_EXTENT * a * (1 + 1e-9)
    return positions[keep][::2]


def _dipped_point(load: float) -> Callable[[str, dict, str], dict]:
    scene = Scene(wheel_radius=0.46, load=load)

    def point(model: str, options: dict, key: str) -> dict:
        x, r, positions = dipped_profile(scene)
        if key.startswith("cusp"):
            i = int(key[4:])
            pos = dipped_fem_positions(scene)[i * DIPPED_FEM_CHUNK : (i + 1) * DIPPED_FEM_CHUNK]
        else:
            i = int(key)
            pos = positions[i * DIPPED_CHUNK : (i + 1) * DIPPED_CHUNK]
        q = get_model(model).equivalent_roughness(scene, x, r, positions=pos, **options)
        return {
            "x_c_m": pos.tolist(),
            "r_m": np.interp(pos, x, r).tolist(),
            "q_m": np.asarray(q, dtype=float).tolist(),
        }

    return point


def _dipped_case(load: float) -> Case:
    scene = Scene(wheel_radius=0.46, load=load)
    _, _, positions = dipped_profile(scene)
    chunks = math.ceil(positions.size / DIPPED_CHUNK)
    n_fem = math.ceil(dipped_fem_positions(scene).size / DIPPED_FEM_CHUNK)
    name = f"dipped_{load / 1e3:g}kN"
    coverage = fem_coverage(name)
    plan = DIPPED_FEM[coverage]
    fem_keys = {"fem": tuple(f"cusp{i}" for i in range(n_fem))} if plan["keys"] else {}
    return Case(
        name,
        f"dipped joint (Eq. 16, h = 3 mm, l = 0.5 m) at "
        f"constant load {load / 1e3:g} kN: equivalent roughness across the profile "
        "(seed Fig. 8)",
        ("x_c_m", "r_m", "q_m"),
        tuple(str(i) for i in range(chunks)),
        _dipped_point(load),
        {
            "scene": scene_record(scene),
            "depth_m": 3e-3,
            "half_length_m": 0.5,
            "extent_m": DIPPED_EXTENT,
            "positions": int(positions.size),
            "fem_positions": plan["positions"],
        },
        subsets=fem_keys,
        model_options={"fem": {"group_span": plan["group_span"]}},
        level_options=_fem_level_options(coverage),
        scene=scene,
    )


def _build() -> dict[str, Case]:
    cases = [_hertz_case(), _fig5_case()] + [_fig6_case(c) for c in (10.0, 1.0, 0.3)]
    cases += [_dipped_case(p) for p in DIPPED_LOADS]
    return {c.name: c for c in cases}


#: Every reference case by name.
CASES: dict[str, Case] = _build()


#: Why a combination of case, model and level is not stored: a model name (no case at
#: any level), or (case, model, level). Every other combination of :data:`CASES` and
#: :data:`LEVELS` is stored (:data:`STORED`).
NOT_STORED: dict[str | tuple[str, str, str], str] = {
    "dprs": (
        "the 3-D DPRS is compared on 3-D roughness (the Fig. 2 analogue, "
        "validation/fig2_random.py); these cases have one roughness line, on which it "
        "reduces to a line model with h^(3/2) springs (filters/dprs.py)"
    ),
    ("fig5_load_amplitude", "fem", "coarse"): (
        "the fine level is checked against the finer one (resolution 8), which "
        "validation/test_reference.py takes before the coarse one"
    ),
    **{
        (case, "fem", "finer"): (
            "the fine level agrees with the coarse one within the convergence tolerances "
            "of validation/test_reference.py in every band, so it is checked against the "
            "coarse one (a finer level costs 3-4 times the fine one: 3.3 h against 0.95 h "
            "of point wall time for the dipped joint at 100 kN)"
        )
        for case in ("fig6_cr1", "fig6_cr0p3", "dipped_25kN", "dipped_50kN")
    },
}


def not_stored_reason(case: str, model: str, level: str) -> str | None:
    """Why ``<case>__<model>__<level>`` is not stored (:data:`NOT_STORED`), or None when
    it is declared stored.

    >>> not_stored_reason("fig6_cr10", "fem", "fine") is None
    True
    >>> not_stored_reason("fig6_cr10", "dprs", "default").startswith("the 3-D DPRS")
    True
    """
    return NOT_STORED.get(model, NOT_STORED.get((case, model, level)))


#: Every stored reference file as (case, model, level): each case at each level of each
#: model of :data:`LEVELS`, except :data:`NOT_STORED` (the manifest,
#: :mod:`validation.manifest`).
STORED: tuple[tuple[str, str, str], ...] = tuple(
    (case, model, level)
    for case in CASES
    for model in LEVELS
    for level in LEVELS[model]
    if not_stored_reason(case, model, level) is None
)


def stored(case: str, model: str, level: str) -> bool:
    """True when ``<case>__<model>__<level>`` is declared stored (:data:`STORED`)."""
    return (case, model, level) in STORED


def schema(case: str) -> tuple[str, ...]:
    """The stored columns of ``case`` (its outputs, then the per-point wall time)."""
    return (*CASES[case].columns, "wall_time_s")


def code_modules(model: str) -> tuple[str, str]:
    """The modules whose code a generation with ``model`` runs: the model's module
    (registry) and this one. Their static import closure
    (:func:`validation.store.import_closure`) is the code version a checkpoint and a
    stored file record (:func:`generate`)."""
    return (info(model).module, __name__)


def _plan(case: str, model: str, level: str) -> tuple[Case, dict, tuple[str, ...], str, dict]:
    """(case, stored options, keys, file stem, stored parameters) of a generation."""
    if case not in CASES:
        raise ValueError(f"unknown case {case!r}; choose from {sorted(CASES)}")
    info(model)  # ValueError naming the registered models
    levels = LEVELS.get(model, {"default": {}})  # a model registered after this import
    if level not in levels:
        raise ValueError(f"unknown level {level!r} for {model}; choose from {sorted(levels)}")
    c = CASES[case]
    options = {
        **c.model_options.get(model, {}),
        **c.level_options.get((model, level), levels[level]),
    }
    params = {"case": c.parameters, "model": model, "level": level, "options": options}
    return c, options, c.keys_for(model, level), file_stem(case, model, level), params


def _on_root(comm, task):
    """``task()`` on rank 0, its result on every rank; an exception on rank 0 is raised
    on every rank (the others get a :class:`validation.parallel.PointError` naming it)."""
    from .parallel import PointError

    result, error = None, None
    if comm.rank == 0:
        try:
            result = task()
        except Exception as exc:
            error = exc
    failed = comm.bcast(None if error is None else f"{type(error).__name__}: {error}", root=0)
    if error is not None:
        raise error
    if failed is not None:
        raise PointError(f"rank 0: {failed}")
    return comm.bcast(result, root=0)


def _columns(c: Case, keys: tuple[str, ...], cp: store.Checkpoint) -> dict[str, np.ndarray]:
    """The stored table of ``keys`` from the checkpoint rows, in key order; a row's wall
    time is shared among the values of a vector point."""
    cols: dict[str, list] = {name: [] for name in schema(c.name)}
    for key in keys:
        row = cp[key]
        vec = isinstance(row[c.columns[0]], list)
        for name in c.columns:
            cols[name] += row[name] if vec else [row[name]]
        n = len(row[c.columns[0]]) if vec else 1
        cols["wall_time_s"] += [row["wall_time_s"] / n] * n
    return {k: np.asarray(v, dtype=float) for k, v in cols.items()}


def generate(
    case: str,
    model: str,
    level: str,
    *,
    directory: Path = store.REFERENCE_DIR,
    progress: bool = True,
    comm=None,
    ranks_per_point: int = 1,
    restart: bool = False,
) -> Path:
    """Compute ``case`` with ``model`` at accuracy ``level`` and store it atomically.

    Every point is checkpointed as soon as it is computed, so an interrupted run resumes
    where it stopped (:class:`validation.store.Checkpoint`); the final files are written
    only when every point is done.

    The checkpoint and the stored sidecar record the code version: the static import
    closure of the model's module and of this module (:func:`code_modules`,
    :func:`validation.store.code_version`; every repository module their import
    statements reach, e.g. for the finite elements ``fem/``, ``meshes/``, the
    ``filters`` modules they use and ``validation/cases.py``/``store.py``, but not
    ``reports/`` nor another model). A resume after a change of any of those files is
    refused with a :class:`validation.store.CheckpointError` naming the changed files,
    unless ``restart``; edits elsewhere leave the checkpoint usable.

    Under MPI (``comm``, e.g. ``MPI.COMM_WORLD`` of ``mpiexec -n N``, every rank calling
    with the same arguments) the points are shared among N / ``ranks_per_point`` groups
    of ranks (:mod:`validation.parallel`): each group takes its next point from a shared
    counter; a model that takes the option ``comm`` (:func:`accepts`) solves it on the
    group's communicator, any other on the group's first rank. Every group appends to
    the one checkpoint; rank 0 writes the files once all points are done, and every rank
    returns the same path. The stored numbers are those of a serial run (each point is
    computed alone, from its key, and read back from the checkpoint), except that a
    model solving on a group of several ranks partitions its problem differently. The
    sidecar's statistics add ``parallel`` (ranks, ranks per point, points computed per
    group) and, for a model that offers ``statistics(**options)`` (its cost ledger), that
    record (a list of one per group when there are several groups). A model with a
    one-time set-up per process (:func:`filters.models.prepare`: the elastic line's
    coefficient tables) does it before the first point, and the set-up a point still had
    to extend (:func:`filters.models.setup_seconds`) is taken out of its wall time, so
    the points' wall times are the cost per point; the sidecar records the set-up as
    ``setup_time_s``.

    Parameters
    ----------
    case, model, level : str
        What to compute (:data:`CASES`, a registered model, a level of :data:`LEVELS`).
        Into the reference folder only a combination declared stored
        (:func:`stored`) is generated.
    directory : Path
        Output folder (default ``validation/reference``); checkpoints in its ``.partial``.
    progress : bool
        Progress bar on stderr (rank 0).
    comm : mpi4py communicator or None
        The ranks sharing the points (None: this process alone).
    ranks_per_point : int
        Ranks per group, >= 1, dividing the number of ranks.
    restart : bool
        Set aside a checkpoint made by other code and start afresh.

    Returns
    -------
    Path
        The CSV written.

    Raises
    ------
    ValueError
        On an unknown case, model or level, an undeclared combination in the reference
        folder, or a ``ranks_per_point`` that does not divide the ranks.
    validation.store.CheckpointError
        On a checkpoint made by other code (without ``restart``), a checkpoint row that
        fails its checksum, or another generation of the same file running.
    """
    from tqdm import tqdm

    from . import parallel

    c, stored_options, keys, stem, params = _plan(case, model, level)
    directory = Path(directory)
    why = not_stored_reason(case, model, level)
    if why is not None and directory.resolve() == store.REFERENCE_DIR.resolve():
        raise ValueError(
            f"{stem} is not declared stored (validation/cases.py, NOT_STORED: {why}); "
            "generate it into another directory, or declare it stored first"
        )
    world = parallel.SerialComm() if comm is None else comm
    group, _, n_groups = parallel.split(world, ranks_per_point)
    options = run_options(model, stored_options)
    computes = group.rank == 0
    if comm is not None and accepts(model, "comm"):
        options = run_options(model, stored_options, comm=group)
        computes = True
    code = store.code_version(code_modules(model))
    partial = directory / ".partial"
    fp = store.fingerprint(params)
    counter = parallel.WorkCounter(partial / f"{stem}.{fp[:12]}.counter")
    t_all = time.perf_counter()
    with contextlib.ExitStack() as held:

        def open_checkpoint():
            held.enter_context(store.Checkpoint(stem, fp, partial, load=False).lock())
            cp = store.Checkpoint(stem, fp, partial, code=code, restart=restart)
            cp.create()
            counter.reset()
            todo = [k for k in keys if k not in cp]
            return todo, None if cp.superseded is None else str(cp.superseded)

        todo, superseded = _on_root(world, open_checkpoint)
        if superseded is not None and world.rank == 0:
            print(
                f"{stem}: checkpoint made by other code set aside as {superseded}; starting afresh",
                file=sys.stderr,
            )
        cp = store.Checkpoint(stem, fp, partial, code=code, load=False)
        # the model's one-time set-up (the elastic line's tables) kept out of the points'
        # wall times: they are the cost per point (filters.models.prepare)
        setup_s = prepare(model, c.scene, options) if computes and c.scene is not None else 0.0
        done, failure = 0, None
        with tqdm(
            total=len(todo),
            desc=stem if n_groups == 1 else f"{stem} (group 1 of {n_groups})",
            file=sys.stderr,
            disable=not progress or world.rank != 0,
        ) as bar:
            while True:
                claim = None
                if group.rank == 0:
                    try:
                        claim = counter.claim()
                    except Exception as exc:  # the group stops, the others finish
                        claim, failure = -1, ("(work counter)", exc)
                i = group.bcast(claim, root=0)
                if not 0 <= i < len(todo):
                    break
                try:
                    if computes:
                        # the wall time less the set-up a point had to extend
                        row, wall, grown = timed(model, c.compute, model, options, todo[i])
                        setup_s += grown
                        row["wall_time_s"] = wall
                        if group.rank == 0:
                            cp.record(todo[i], row)
                except Exception as exc:
                    failure = (todo[i], exc)
                if not all(group.allgather(failure is None)):
                    break
                done += 1
                bar.update()
        failures = world.allgather(
            None if failure is None else f"key {failure[0]!r}: {failure[1]!r}"
        )
        if failure is not None:
            raise failure[1]
        bad = [(r, f) for r, f in enumerate(failures) if f is not None]
        if bad:
            raise parallel.PointError(f"{stem}: a point failed on rank {bad[0][0]}, {bad[0][1]}")
        leaders = range(0, world.size, ranks_per_point)
        done_by_rank = world.allgather(done)
        per_group = [done_by_rank[r] for r in leaders]
        mod = get_model(model)
        # the model's own account of what this run cost (its meshes, factorisations): per
        # process, so every group's, gathered
        own = None
        if hasattr(mod, "statistics") and group.rank == 0:
            own = mod.statistics(**run_options(model, stored_options))
        costs_by_rank = world.allgather(own)
        costs = [costs_by_rank[r] for r in leaders]
        setup_s = max(world.allgather(setup_s))

        def write():
            cp.refresh()
            lost = [k for k in keys if k not in cp]
            if lost:
                raise store.CheckpointError(f"{stem}: points {lost} are missing in {cp.path}")
            stats = {
                "points": len(keys),
                "point_wall_time_s_total": float(sum(cp[k]["wall_time_s"] for k in keys)),
                "resumed_points": len(keys) - len(todo),
                "parallel": {
                    "ranks": world.size,
                    "ranks_per_point": ranks_per_point,
                    "points_per_group": per_group,
                },
            }
            if hasattr(mod, "statistics"):
                stats["model"] = costs[0] if n_groups == 1 else costs
            if setup_s > 0.0:
                stats["setup_time_s"] = float(setup_s)
            path = store.write(
                stem,
                _columns(c, keys, cp),
                description=c.description,
                parameters=params,
                statistics=stats,
                wall_time_s=time.perf_counter() - t_all,
                directory=directory,
                sources=list(code["files"]),
            )
            cp.discard()
            counter.remove()
            return path

        return _on_root(world, write)


def load(case: str, model: str, level: str, *, directory: Path = store.REFERENCE_DIR):
    """Read a stored reference: (columns, sidecar)."""
    return store.read(file_stem(case, model, level), directory=directory)
